/* db — every file of the module (one translation unit per module). */
#include "db.h"
