/* linalg — the large fronts of the Cholesky on all threads.

   The top of the elimination tree (the separators of the first dissection levels) runs
   after the subtree tasks, one front at a time: on the 128k channel sheet's Hessian
   (377k unknowns) about 0.12 s of a 0.24 s two-thread factorization. Within a large
   front the two dense steps split into independent parts:
   - the panel's 64-column block updates by row chunks (multiples of 8 rows),
   - the update matrix U -= L21 L21^T by column chunks (multiples of the kernels' column
     block),
   both aligned with the bundled kernels' tiles, so the parts compute exactly what the
   whole call computes: the factor is bitwise the same for every thread count. Inside a
   subtree task (a nested parallel call) the parts run inline. */
#include "sparse.h"

#if !(defined(INFL_USE_BLAS) && INFL_USE_BLAS) /* with BLAS the large panels go to LAPACK */
typedef struct infl__cholpar_gemm {
    int m, n, k, lda, ldb, ldc;
    const double *a, *b;
    double *c;
} infl__cholpar_gemm;

static void infl__cholpar_gemm_task(void *user, int64_t index, int worker) {
    (void)worker;
    const infl__cholpar_gemm *g = (const infl__cholpar_gemm *)user;
    int i0 = (int)index * INFL__CHOLPAR_ROWS, mb = g->m - i0 < INFL__CHOLPAR_ROWS ? g->m - i0 : INFL__CHOLPAR_ROWS;
    infl__dense_gemm_nt(mb, g->n, g->k, g->a + i0, g->lda, g->b, g->ldb, g->c + i0, g->ldc);
}

/* block_gemm of infl__dense_potrf_panel_hook: user is the context */
static void infl__cholpar_block_gemm(void *user, int m, int n, int k, const double *a, int lda, const double *b,
                                     int ldb, double *c, int ldc) {
    if (2.0 * m * n * k < INFL__CHOLPAR_MIN_FLOPS || m <= INFL__CHOLPAR_ROWS) {
        infl__dense_gemm_nt(m, n, k, a, lda, b, ldb, c, ldc);
        return;
    }
    infl__cholpar_gemm g = { m, n, k, lda, ldb, ldc, a, b, c };
    infl__parallel_tasks((infl_ctx *)user, (m + INFL__CHOLPAR_ROWS - 1) / INFL__CHOLPAR_ROWS, infl__cholpar_gemm_task,
                         &g);
}

#endif

/* panel Cholesky of a front (m x n, lda) */
static int infl__cholpar_potrf(infl_ctx *ctx, int m, int n, double *a, int lda) {
#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
    (void)ctx;
    return infl__dense_potrf_panel(m, n, a, lda);
#else
    return infl__dense_potrf_panel_hook(m, n, a, lda, infl__cholpar_block_gemm, ctx);
#endif
}

typedef struct infl__cholpar_syrk {
    int n, k, lda;
    const double *a;
    double *c;
} infl__cholpar_syrk;

static void infl__cholpar_syrk_task(void *user, int64_t index, int worker) {
    (void)worker;
    const infl__cholpar_syrk *t = (const infl__cholpar_syrk *)user;
    int jlo = (int)index * INFL__DENSE_SYRK_CHUNK;
    int jhi = t->n - jlo < INFL__DENSE_SYRK_CHUNK ? t->n : jlo + INFL__DENSE_SYRK_CHUNK;
    (void)infl__dense_syrk_ln_cols(t->n, t->k, t->a, t->lda, t->c, 0, jlo, jhi);
}

/* packed update c (n x n) -= a a^T, a n x k (lda) */
static void infl__cholpar_syrk_packed(infl_ctx *ctx, int n, int k, const double *a, int lda, double *c) {
    if ((double)n * n * k < INFL__CHOLPAR_MIN_FLOPS || n <= INFL__DENSE_SYRK_CHUNK) {
        infl__dense_syrk_ln(n, k, a, lda, c, 0);
        return;
    }
    infl__cholpar_syrk t = { n, k, lda, a, c };
    infl__parallel_tasks(ctx, (n + INFL__DENSE_SYRK_CHUNK - 1) / INFL__DENSE_SYRK_CHUNK, infl__cholpar_syrk_task, &t);
}
