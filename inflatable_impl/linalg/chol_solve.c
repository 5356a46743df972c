/* linalg — triangular solves with the supernodal factor (one or many
   right-hand sides), partial solves with L and L^T, and the Schur complement
   of a few dense columns. A + shift I = P^T L L^T P. */
#include "sparse.h"
#include <string.h>

/* Forward step of supernode s on one right-hand side x: the dense triangle on its own
   rows, then t = L21 x_s subtracted from the rows below. With acc (a solve task of the
   split, chol_solve_plan.c) the top part's rows collect into acc instead. */
static void infl__chol_forward_super(const infl_cholesky *c, int32_t s, double *x, double *t, double *acc) {
    int32_t f = c->super_first[s], nc = c->super_first[s + 1] - f;
    int32_t nr = (int32_t)(c->super_rowptr[s + 1] - c->super_rowptr[s]), nu = nr - nc, i;
    const int32_t *rows = c->rows + c->super_rowptr[s] + nc;
    const double *l = c->values + c->super_valptr[s];
    infl__dense_trsv_ln(nc, l, nr, x + f);
    if (nu == 0) return;
    for (i = 0; i < nu; i++) t[i] = 0.0;
    infl__dense_gemv_n(nu, nc, l + nc, nr, x + f, t);
    if (!acc) {
        for (i = 0; i < nu; i++) x[rows[i]] -= t[i];
        return;
    }
    for (i = 0; i < nu; i++) {
        int32_t slot = c->solve_slot[rows[i]];
        if (slot >= 0) acc[slot] += t[i];
        else x[rows[i]] -= t[i];
    }
}

/* Backward step of supernode s: gather the rows below, x_s -= L21^T x_below, dense triangle */
static void infl__chol_backward_super(const infl_cholesky *c, int32_t s, double *x, double *t) {
    int32_t f = c->super_first[s], nc = c->super_first[s + 1] - f;
    int32_t nr = (int32_t)(c->super_rowptr[s + 1] - c->super_rowptr[s]), nu = nr - nc, i;
    const int32_t *rows = c->rows + c->super_rowptr[s] + nc;
    const double *l = c->values + c->super_valptr[s];
    if (nu > 0) {
        for (i = 0; i < nu; i++) t[i] = x[rows[i]];
        infl__dense_gemv_t(nu, nc, l + nc, nr, t, x + f);
    }
    infl__dense_trsv_lt(nc, l, nr, x + f);
}

/* y := L^-1 y (serial; nrhs columns of length n, t: max_nu doubles) */
static void infl__chol_forward(const infl_cholesky *c, int32_t nrhs, double *y, double *t) {
    for (int32_t s = 0; s < c->nsuper; s++)
        for (int32_t r = 0; r < nrhs; r++) infl__chol_forward_super(c, s, y + (size_t)r * c->n, t, NULL);
}

/* y := L^-T y (serial) */
static void infl__chol_backward(const infl_cholesky *c, int32_t nrhs, double *y, double *t) {
    for (int32_t s = c->nsuper - 1; s >= 0; s--)
        for (int32_t r = 0; r < nrhs; r++) infl__chol_backward_super(c, s, y + (size_t)r * c->n, t);
}

/* the split solves (chol_solve_plan.c) on one right-hand side */
typedef struct infl__chol_split_job {
    const infl_cholesky *c;
    double *x, *acc, *t; /* acc: solve_ntasks x solve_top_cols; t: max_nu per worker */
} infl__chol_split_job;

static void infl__chol_forward_task(void *user, int64_t k, int worker) {
    infl__chol_split_job *j = (infl__chol_split_job *)user;
    double *t = j->t + (size_t)worker * (size_t)(j->c->max_nu + 1);
    double *acc = j->acc + (size_t)k * (size_t)j->c->solve_top_cols;
    for (int32_t s = j->c->solve_lo[k]; s <= j->c->solve_root[k]; s++) infl__chol_forward_super(j->c, s, j->x, t, acc);
}

static void infl__chol_backward_task(void *user, int64_t k, int worker) {
    infl__chol_split_job *j = (infl__chol_split_job *)user;
    double *t = j->t + (size_t)worker * (size_t)(j->c->max_nu + 1);
    for (int32_t s = j->c->solve_root[k]; s >= j->c->solve_lo[k]; s--) infl__chol_backward_super(j->c, s, j->x, t);
}

static void infl__chol_split_solve(infl_ctx *ctx, const infl_cholesky *c, double *x, double *acc, double *t,
                                   int forward, int backward) {
    infl__chol_split_job job = { c, x, acc, t };
    int32_t k, j, q;
    if (forward) {
        memset(acc, 0, sizeof(double) * (size_t)c->solve_ntasks * (size_t)c->solve_top_cols);
        infl__parallel_tasks(ctx, c->solve_ntasks, infl__chol_forward_task, &job);
        for (k = 0; k < c->solve_ntasks; k++) /* in task order: the same sums on any thread count */
            for (j = 0; j < c->solve_top_cols; j++) x[c->solve_top_col[j]] -= acc[(size_t)k * c->solve_top_cols + j];
        for (q = 0; q < c->solve_ntop; q++) infl__chol_forward_super(c, c->solve_top[q], x, t, NULL);
    }
    if (backward) {
        for (q = c->solve_ntop - 1; q >= 0; q--) infl__chol_backward_super(c, c->solve_top[q], x, t);
        infl__parallel_tasks(ctx, c->solve_ntasks, infl__chol_backward_task, &job);
    }
}

static infl_status infl__chol_solve_check(infl_ctx *ctx, const infl_cholesky *c, int32_t nrhs, const void *b,
                                          const void *x) {
    if (!c || !b || !x || nrhs < 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky_solve: bad arguments");
    if (!c->factored) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky_solve: no successful factorization");
    return INFL_OK;
}

/* mode 0: full solve, 1: L only, 2: L^T only */
static infl_status infl__chol_solve_mode(infl_ctx *ctx, const infl_cholesky *c, int32_t nrhs, const double *b,
                                         double *x, int mode) {
    int32_t n, r, k;
    double *y, *t;
    infl_status st = infl__chol_solve_check(ctx, c, nrhs, b, x);
    if (st != INFL_OK) return st;
    n = c->n;
    if (n == 0 || nrhs == 0) return INFL_OK;
    /* the split solves: a work row per worker and the tasks' accumulators */
    size_t workers = c->solve_ntasks > 0 ? (size_t)infl__num_threads(ctx) : 1;
    size_t accn = c->solve_ntasks > 0 ? (size_t)c->solve_ntasks * (size_t)c->solve_top_cols : 0;
    y = (double *)infl__alloc(ctx, sizeof(double) * ((size_t)n * (size_t)nrhs + workers * ((size_t)c->max_nu + 1) + accn));
    if (!y) return infl__no_memory(ctx, "cholesky solve");
    t = y + (size_t)n * (size_t)nrhs;
    for (r = 0; r < nrhs; r++) {
        const double *br = b + (size_t)r * n;
        double *yr = y + (size_t)r * n;
        if (mode == 2) memcpy(yr, br, sizeof(double) * (size_t)n);
        else
            for (k = 0; k < n; k++) yr[k] = br[c->perm[k]];
    }
    if (c->solve_ntasks > 0) {
        for (r = 0; r < nrhs; r++)
            infl__chol_split_solve(ctx, c, y + (size_t)r * n, t + workers * ((size_t)c->max_nu + 1), t, mode != 2, mode != 1);
    } else {
        if (mode != 2) infl__chol_forward(c, nrhs, y, t);
        if (mode != 1) infl__chol_backward(c, nrhs, y, t);
    }
    for (r = 0; r < nrhs; r++) {
        double *xr = x + (size_t)r * n;
        const double *yr = y + (size_t)r * n;
        if (mode == 1) memcpy(xr, yr, sizeof(double) * (size_t)n);
        else
            for (k = 0; k < n; k++) xr[c->perm[k]] = yr[k];
    }
    infl__free(ctx, y);
    return INFL_OK;
}

infl_status infl_cholesky_solve(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs, const double *b, double *x) {
    return infl__chol_solve_mode(ctx, chol, nrhs, b, x, 0);
}
infl_status infl_cholesky_solve_L(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs, const double *b, double *y) {
    return infl__chol_solve_mode(ctx, chol, nrhs, b, y, 1);
}
infl_status infl_cholesky_solve_Lt(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs, const double *y,
                                   double *x) {
    return infl__chol_solve_mode(ctx, chol, nrhs, y, x, 2);
}

infl_status infl_cholesky_schur(infl_ctx *ctx, const infl_cholesky *chol, int32_t k, const double *a_ub,
                                const double *a_bb, double *s) {
    int32_t n, i, j;
    int64_t p;
    double *w;
    infl_status st;
    if (!chol || k < 0 || (k > 0 && (!a_bb || !s)) || (k > 0 && chol->n > 0 && !a_ub))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky_schur: bad arguments");
    if (k == 0) return INFL_OK;
    n = chol->n;
    w = INFL__NEW(ctx, double, (size_t)n * (size_t)k + 1);
    if (!w) return infl__no_memory(ctx, "cholesky schur");
    st = infl_cholesky_solve_L(ctx, chol, k, a_ub, w);
    if (st != INFL_OK) {
        infl__free(ctx, w);
        return st;
    }
    for (j = 0; j < k; j++)
        for (i = j; i < k; i++) {
            double d = 0.0;
            for (p = 0; p < n; p++) d += w[(size_t)i * n + p] * w[(size_t)j * n + p];
            /* symmetrize A_bb from both triangles */
            s[(size_t)j * k + i] = 0.5 * (a_bb[(size_t)j * k + i] + a_bb[(size_t)i * k + j]) - d;
            s[(size_t)i * k + j] = s[(size_t)j * k + i];
        }
    infl__free(ctx, w);
    return INFL_OK;
}
