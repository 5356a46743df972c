/* Fuzz target: the material database reader (in memory). */
#include "../../inflatable.h"
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    infl_ctx *ctx = NULL;
    infl_database db;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 0;
    if (infl_database_read_memory(ctx, (const char *)data, size, "fuzz.db", &db) == INFL_OK) {
        infl_material_model *m = NULL;
        if (infl_material_model_create(ctx, &db, &m) == INFL_OK) {
            double p[3] = {db.lower[0], db.num_params > 1 ? db.lower[1] : 0, db.num_params > 2 ? db.lower[2] : 0};
            double v[9];
            infl_material_model_eval(m, p, v, NULL, NULL);
            infl_material_model_free(ctx, m);
        }
        infl_database_free(ctx, &db);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
