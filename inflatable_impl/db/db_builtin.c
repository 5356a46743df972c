/* db — the built-in databases (generated C arrays, see db_builtin_*.c and
   `make builtin-db`). */
#include "db.h"
#include <math.h>
#include <string.h>

#include "db_builtin_data.h"

const infl_database *infl_database_builtin(const char *family) {
    size_t k;
    if (!family) return NULL;
    for (k = 0; k < sizeof infl__db_builtins / sizeof infl__db_builtins[0]; k++)
        if (infl__db_builtins[k] && strcmp(infl__db_builtins[k]->family, family) == 0) return infl__db_builtins[k];
    return NULL;
}
