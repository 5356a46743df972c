/* Embedding example: factor a sparse SPD matrix (Matrix Market) with the library's
   supernodal Cholesky and solve A x = 1.
     cholesky_solve MATRIX.mtx */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    infl_ctx *ctx = NULL;
    infl_sparse a;
    infl_cholesky *chol = NULL;
    infl_cholesky_stats stats;
    infl_status st;
    double *b, *x, *ax, num = 0, den = 0;
    int32_t i;
    if (argc < 2) { fprintf(stderr, "usage: %s MATRIX.mtx\n", argv[0]); return 2; }
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    st = infl_sparse_read_mtx(ctx, argv[1], &a);
    if (st == INFL_OK) {
        st = infl_cholesky_analyze(ctx, &a, NULL, &chol);            /* ordering + symbolic, once */
        if (st == INFL_OK) st = infl_cholesky_factor(ctx, chol, &a, 0.0); /* numeric, per new values */
        if (st == INFL_OK) {
            b = malloc(sizeof(double) * (size_t)a.num_rows);
            x = malloc(sizeof(double) * (size_t)a.num_rows);
            ax = malloc(sizeof(double) * (size_t)a.num_rows);
            for (i = 0; i < a.num_rows; i++) b[i] = 1.0;
            st = infl_cholesky_solve(ctx, chol, 1, b, x);
            infl_sparse_matvec(&a, x, ax);
            for (i = 0; i < a.num_rows; i++) { num += (ax[i] - b[i]) * (ax[i] - b[i]); den += b[i] * b[i]; }
            infl_cholesky_get_stats(chol, &stats);
            printf("n %d, nnz(L) %lld, %d supernodes, residual %.3g\n", (int)stats.n, (long long)stats.nnz_l,
                   (int)stats.supernodes, sqrt(num / den));
            free(b); free(x); free(ax);
        }
        infl_cholesky_free(ctx, chol);
        infl_sparse_free(ctx, &a);
    }
    if (st != INFL_OK) fprintf(stderr, "%s: %s\n", infl_status_string(st), infl_ctx_message(ctx));
    infl_ctx_destroy(ctx);
    return st == INFL_OK ? 0 : 1;
}
