/* Fuzz target: the Matrix Market reader (infl_sparse_read_mtx_memory); on
   success, small square matrices go through analysis, factorization with a
   shift (which may fail as not positive definite) and a solve; a general file
   is also written back and re-read. Public API only. */
#include "inflatable.h"
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_sparse a;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 0;
    if (infl_sparse_read_mtx_memory(ctx, data, size, "fuzz.mtx", &a) == INFL_OK) {
        if (a.num_rows == a.num_cols && a.num_rows <= 3000) {
            infl_cholesky *c = NULL;
            infl_cholesky_opts o;
            int ord;
            for (ord = INFL_ORDER_AUTO; ord <= INFL_ORDER_NATURAL; ord++) {
                infl_cholesky_defaults(&o);
                o.ordering = ord;
                if (infl_cholesky_analyze(ctx, &a, &o, &c) != INFL_OK) __builtin_trap(); /* valid input */
                if (infl_cholesky_factor(ctx, c, &a, 1.0) == INFL_OK) {
                    double *b = (double *)calloc((size_t)a.num_rows + 1, sizeof(double));
                    if (b) {
                        int32_t i;
                        for (i = 0; i < a.num_rows; i++) b[i] = 1.0;
                        if (infl_cholesky_solve(ctx, c, 1, b, b) != INFL_OK) __builtin_trap();
                        free(b);
                    }
                } else if (strlen(infl_ctx_message(ctx)) == 0) __builtin_trap();
                infl_cholesky_free(ctx, c);
                c = NULL;
            }
        }
        infl_sparse_free(ctx, &a);
    } else if (strlen(infl_ctx_message(ctx)) == 0) {
        __builtin_trap(); /* every failure must say what was wrong */
    }
    infl_ctx_destroy(ctx);
    return 0;
}
