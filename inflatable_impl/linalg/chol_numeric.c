/* linalg — numeric supernodal Cholesky, multifrontal: each supernode's front
   is its block of L (assembled from A and the children's update matrices by
   extend-add) plus its own update matrix U = -L21 L21^T kept on a stack until
   the parent consumes it. Independent subtrees run as tasks on the context's
   threads, each with its own stack; the top of the tree runs after them.
   Why multifrontal (doc/cholesky.md): one dense syrk per supernode instead of one
   small gemm per (descendant, ancestor) pair, which matters for the 5-8 column
   supernodes of 2D meshes. */
#include "sparse.h"
#include <string.h>

typedef struct infl__chol_run {
    infl_cholesky *c;
    const infl_sparse *a;   /* the matrix being factored, and the shift of its diagonal */
    double shift;
    infl_ctx *ctx;          /* large fronts split over the threads (chol_parallel.c); NULL: one thread */
    double **stacks;        /* ntasks + 1 */
    int32_t **relpos;       /* per worker: n */
    int32_t **loc;          /* per worker: max_nu */
    int32_t *task_fail;     /* per task: first failing step or -1 */
} infl__chol_run;

typedef struct infl__chol_scatter_job {
    infl_cholesky *c;
    const infl_sparse *a;
} infl__chol_scatter_job;

static void infl__chol_zero_range(void *user, int64_t begin, int64_t end, int worker) {
    infl__chol_scatter_job *j = (infl__chol_scatter_job *)user;
    (void)worker;
    memset(j->c->values + begin, 0, sizeof(double) * (size_t)(end - begin));
}

static void infl__chol_scatter_range(void *user, int64_t begin, int64_t end, int worker) {
    infl__chol_scatter_job *j = (infl__chol_scatter_job *)user;
    double *v = j->c->values;
    const double *av = j->a->values;
    (void)worker;
    if (j->c->amap32) {
        const int32_t *m = j->c->amap32;
        for (int64_t p = begin; p < end; p++)
            if (m[p] >= 0) v[m[p]] += av[p];
    } else {
        const int64_t *m = j->c->amap;
        for (int64_t p = begin; p < end; p++)
            if (m[p] >= 0) v[m[p]] += av[p];
    }
}

/* Zero supernode s's block and put A's entries of it there (+ shift on the diagonal),
   just before its first use: the block is then in cache for the extend-adds and the
   factorization instead of being zeroed and filled in a pass over the whole factor. */
static void infl__chol_init_block(infl__chol_run *r, int32_t s) {
    infl_cholesky *c = r->c;
    double *v = c->values;
    const double *av = r->a->values;
    int64_t q, q1 = c->aent_ptr[s + 1];
    int32_t j;
    memset(v + c->super_valptr[s], 0, sizeof(double) * (size_t)(c->super_valptr[s + 1] - c->super_valptr[s]));
    if (c->amap32)
        for (q = c->aent_ptr[s]; q < q1; q++) v[c->amap32[c->aent[q]]] += av[c->aent[q]];
    else
        for (q = c->aent_ptr[s]; q < q1; q++) v[c->amap[c->aent[q]]] += av[c->aent[q]];
    if (r->shift != 0.0)
        for (j = c->super_first[s]; j < c->super_first[s + 1]; j++) v[c->diag_pos[j]] += r->shift;
}

static double *infl__chol_update_of(infl__chol_run *r, int32_t s) {
    const infl_cholesky *c = r->c;
    int32_t t = c->task_of[s] < 0 ? c->ntasks : c->task_of[s];
    return r->stacks[t] + c->uoffset[s];
}

/* Extend-add the packed update cu (order cnu) of a child into the front of its
   parent: loc[i] = position of the child's update row i among the parent's nr
   rows; columns below nc go to the parent's block ls (nr x nc), the others to
   its packed update u (order nr - nc). */
static void infl__chol_extend_add(const double *cu, int32_t cnu, const int32_t *loc, int32_t nc, int32_t nr,
                                  double *ls, double *u) {
    int32_t jj, ii, nu = nr - nc;
    for (jj = 0; jj < cnu; jj++) {
        const double *src = cu + INFL__CHOL_PCOL(cnu, jj); /* packed column jj, indexed by row */
        int32_t tj = loc[jj];
        if (tj < nc) {
            double *dst = ls + (size_t)tj * nr;
            for (ii = jj; ii < cnu; ii++) dst[loc[ii]] += src[ii];
        } else {
            double *dst = u + INFL__CHOL_PCOL(nu, tj - nc) - nc;
            for (ii = jj; ii < cnu; ii++) dst[loc[ii]] += src[ii];
        }
    }
}

/* loc[i] = position of rows[i] (sorted, a subset of prow) in prow (sorted, np). */
static void infl__chol_locate_rows(const int32_t *rows, int32_t cnt, const int32_t *prow, int32_t np, int32_t *loc) {
    int32_t i, k = 0;
    if (np > 16 * cnt) { /* few rows into a long list: binary search in what is left */
        for (i = 0; i < cnt; i++) {
            int32_t lo = k, hi = np - 1;
            while (lo < hi) {
                int32_t mid = lo + (hi - lo) / 2;
                if (prow[mid] < rows[i]) lo = mid + 1;
                else hi = mid;
            }
            loc[i] = k = lo;
        }
    } else {
        for (i = 0; i < cnt; i++) {
            while (prow[k] < rows[i]) k++;
            loc[i] = k;
        }
    }
}

/* Factor supernode s (its stack is that of its task); returns -1 or the failing
   step. Lazy s (chol_plan.c) extend-adds its children's waiting updates first;
   eager s already holds them. When the parent is eager, U_s goes into it at once. */
static int32_t infl__chol_front(infl__chol_run *r, int32_t s, int worker) {
    infl_cholesky *c = r->c;
    int32_t t = c->task_of[s] < 0 ? c->ntasks : c->task_of[s];
    int32_t f = c->super_first[s], nc = c->super_first[s + 1] - f;
    int32_t nr = (int32_t)(c->super_rowptr[s + 1] - c->super_rowptr[s]), nu = nr - nc;
    int32_t p = c->super_parent[s];
    const int32_t *rows = c->rows + c->super_rowptr[s];
    double *ls = c->values + c->super_valptr[s];
    double *stack = r->stacks[t];
    int64_t top = c->utemp[s], base = c->uoffset[s];
    double *u = stack + top;
    int32_t *relpos = r->relpos[worker], *loc = r->loc[worker];
    int32_t k, q, fail;
    for (q = c->begin_ptr[s]; q < c->begin_ptr[s + 1]; q++) { /* eager ancestors start here */
        int32_t e = c->begin_list[q];
        int64_t enu = (c->super_rowptr[e + 1] - c->super_rowptr[e]) - (c->super_first[e + 1] - c->super_first[e]);
        memset(stack + c->uoffset[e], 0, sizeof(double) * INFL__CHOL_PACKED(enu));
        if (c->aent) infl__chol_init_block(r, e); /* its children add to its block too */
    }
    if (!c->eager[s]) {
        if (c->aent) infl__chol_init_block(r, s);
        for (k = 0; k < nr; k++) relpos[rows[k]] = k;
        memset(u, 0, sizeof(double) * INFL__CHOL_PACKED(nu));
        for (q = c->child_ptr[s]; q < c->child_ptr[s + 1]; q++) {
            int32_t ch = c->child_list[q];
            int32_t cnc = c->super_first[ch + 1] - c->super_first[ch];
            int32_t cnu = (int32_t)(c->super_rowptr[ch + 1] - c->super_rowptr[ch]) - cnc;
            const int32_t *crows = c->rows + c->super_rowptr[ch] + cnc;
            int32_t ii;
            for (ii = 0; ii < cnu; ii++) loc[ii] = relpos[crows[ii]];
            infl__chol_extend_add(infl__chol_update_of(r, ch), cnu, loc, nc, nr, ls, u);
        }
    }
    fail = r->ctx ? infl__cholpar_potrf(r->ctx, nr, nc, ls, nr) : infl__dense_potrf_panel(nr, nc, ls, nr);
    if (fail >= 0) return f + fail;
    if (nu > 0) {
        if (r->ctx) infl__cholpar_syrk_packed(r->ctx, nu, nc, ls + nc, nr, u);
        else infl__dense_syrk_ln(nu, nc, ls + nc, nr, u, 0);
        if (p >= 0 && c->eager[p]) {
            int32_t pnc = c->super_first[p + 1] - c->super_first[p];
            int32_t pnr = (int32_t)(c->super_rowptr[p + 1] - c->super_rowptr[p]);
            infl__chol_locate_rows(rows + nc, nu, c->rows + c->super_rowptr[p], pnr, loc);
            infl__chol_extend_add(u, nu, loc, pnc, pnr, c->values + c->super_valptr[p], stack + c->uoffset[p]);
        } else if (base != top) {
            memmove(stack + base, u, sizeof(double) * INFL__CHOL_PACKED(nu));
        }
    }
    return -1;
}

static void infl__chol_task(void *user, int64_t index, int worker) {
    infl__chol_run *r = (infl__chol_run *)user;
    infl_cholesky *c = r->c;
    int32_t q, fail = -1;
    /* after a failure only supernodes before it in elimination order go on,
       so that the first failing step is found as in a serial run */
    for (q = c->order_start[index]; q < c->order_start[index + 1]; q++) {
        int32_t s = c->order[q], f;
        if (fail >= 0 && c->super_first[s] >= fail) continue;
        f = infl__chol_front(r, s, worker);
        if (f >= 0 && (fail < 0 || f < fail)) fail = f;
    }
    r->task_fail[index] = fail;
}

infl_status infl_cholesky_factor(infl_ctx *ctx, infl_cholesky *c, const infl_sparse *a, double shift) {
    infl__chol_run run;
    int32_t n, s, t, w, nworkers, fail = -1;
    int64_t nv;
    infl_status st = INFL_OK;
    double t0 = infl__seconds();
    if (!c || !a) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky_factor: no analysis or matrix");
    n = c->n;
    if (a->num_cols != n || a->num_rows != n || !a->col_ptr || a->col_ptr[n] != c->nnz_a)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "cholesky_factor: matrix (%d x %d, %lld entries) does not have the analysed pattern (%d, %lld)",
                           (int)a->num_rows, (int)a->num_cols, a->col_ptr ? (long long)a->col_ptr[a->num_cols] : -1LL,
                           (int)n, (long long)c->nnz_a);
    c->factored = 0;
    c->stats.failed_column = -1;
    c->stats.failed_step = -1;
    memset(&run, 0, sizeof run);
    run.c = c;
    run.a = a;
    run.shift = shift;
    if (!c->aent) {
        /* no per-supernode entry lists: scatter A (+ shift on the diagonal) into all the
           blocks now, on all threads (each stored entry of A has its own position) */
        infl__chol_scatter_job job = { c, a };
        nv = c->super_valptr[c->nsuper];
        infl__parallel_for(ctx, nv, 1 << 16, infl__chol_zero_range, &job);
        infl__parallel_for(ctx, c->nnz_a, 1 << 15, infl__chol_scatter_range, &job);
        if (shift != 0.0)
            for (s = 0; s < n; s++) c->values[c->diag_pos[s]] += shift;
    }
    run.ctx = c->num_threads > 1 && infl__num_threads(ctx) > 1 ? ctx : NULL;
    nworkers = c->ntasks > 0 ? infl__num_threads(ctx) : 1;
    if (nworkers < 1) nworkers = 1;
    run.task_fail = INFL__NEW(ctx, int32_t, (size_t)c->ntasks + 1);
    if (!run.task_fail) { st = infl__no_memory(ctx, "cholesky"); goto done; }
    if (c->work_workers < nworkers) infl__chol_free_work(ctx, c);
    if (!c->work_stacks) {
        c->work_stacks = INFL__NEW(ctx, double *, (size_t)c->ntasks + 1);
        c->work_relpos = INFL__NEW(ctx, int32_t *, (size_t)nworkers);
        c->work_loc = INFL__NEW(ctx, int32_t *, (size_t)nworkers);
        if (!c->work_stacks || !c->work_relpos || !c->work_loc) {
            infl__chol_free_work(ctx, c);
            st = infl__no_memory(ctx, "cholesky");
            goto done;
        }
        c->work_workers = nworkers;
        int bad = 0;
        for (t = 0; t <= c->ntasks; t++) {
            c->work_stacks[t] = (double *)infl__alloc(ctx, sizeof(double) * (size_t)(c->stack_size[t] > 0 ? c->stack_size[t] : 1));
            if (!c->work_stacks[t]) bad = 1;
        }
        for (w = 0; w < nworkers; w++) {
            c->work_relpos[w] = INFL__NEW(ctx, int32_t, (size_t)n + 1);
            c->work_loc[w] = INFL__NEW(ctx, int32_t, (size_t)c->max_nu + 1);
            if (!c->work_relpos[w] || !c->work_loc[w]) bad = 1;
        }
        if (bad) {
            infl__chol_free_work(ctx, c);
            st = infl__no_memory(ctx, "cholesky update stacks");
            goto done;
        }
    }
    run.stacks = c->work_stacks;
    run.relpos = c->work_relpos;
    run.loc = c->work_loc;
    if (c->ntasks > 0) {
        infl__parallel_tasks(ctx, c->ntasks, infl__chol_task, &run);
        for (t = 0; t < c->ntasks; t++)
            if (run.task_fail[t] >= 0 && (fail < 0 || run.task_fail[t] < fail)) fail = run.task_fail[t];
    }
    /* the serial top (everything when there are no tasks); stop at a failure
       so that the reported step is the first one in elimination order */
    for (t = c->order_start[c->ntasks]; t < c->order_start[c->ntasks + 1]; t++) {
        int32_t f;
        s = c->order[t];
        if (fail >= 0 && c->super_first[s] >= fail) continue;
        f = infl__chol_front(&run, s, 0);
        if (f >= 0 && (fail < 0 || f < fail)) fail = f;
    }
    if (fail >= 0) {
        c->stats.failed_step = fail;
        c->stats.failed_column = c->perm[fail];
        st = infl__error(ctx, INFL_ERR_NOT_POSITIVE_DEFINITE,
                         "cholesky: matrix is not positive definite: pivot of column %d (elimination step %d of %d) is not positive",
                         (int)c->perm[fail], (int)fail, (int)n);
        goto done;
    }
    c->factored = 1;
    c->shift = shift;
done:
    infl__free(ctx, run.task_fail);
    c->stats.factor_seconds = infl__seconds() - t0;
    return st;
}
