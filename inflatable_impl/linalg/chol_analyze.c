/* linalg — Cholesky analysis: ordering choice, etree + postorder, column
   counts, fundamental supernodes, relaxed amalgamation, supernodal row
   structure, assembly map and the subtree plan for threads. */
#include "sparse.h"
#include <stdlib.h>
#include <string.h>

/* AUTO tries nested dissection only above this size (below, AMD is as good and faster) */
#define INFL__CHOL_ND_MIN 2000

void infl_cholesky_defaults(infl_cholesky_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->ordering = INFL_ORDER_AUTO;
    opts->nrelax[0] = 4;
    opts->nrelax[1] = 16;
    opts->nrelax[2] = 48;
    opts->zrelax[0] = 0.8;
    opts->zrelax[1] = 0.1;
    opts->zrelax[2] = 0.05;
}

static void infl__chol_free_work(infl_ctx *ctx, infl_cholesky *c) {
    if (c->work_stacks)
        for (int32_t t = 0; t <= c->ntasks; t++) infl__free(ctx, c->work_stacks[t]);
    for (int w = 0; w < c->work_workers; w++) {
        if (c->work_relpos) infl__free(ctx, c->work_relpos[w]);
        if (c->work_loc) infl__free(ctx, c->work_loc[w]);
    }
    infl__free(ctx, c->work_stacks);
    infl__free(ctx, c->work_relpos);
    infl__free(ctx, c->work_loc);
    c->work_stacks = NULL;
    c->work_relpos = c->work_loc = NULL;
    c->work_workers = 0;
}

void infl_cholesky_free(infl_ctx *ctx, infl_cholesky *c) {
    if (!c) return;
    infl__free(ctx, c->perm);
    infl__free(ctx, c->pinv);
    infl__free(ctx, c->parent);
    infl__free(ctx, c->colcount);
    infl__free(ctx, c->super_first);
    infl__free(ctx, c->super_of_col);
    infl__free(ctx, c->super_parent);
    infl__free(ctx, c->child_ptr);
    infl__free(ctx, c->child_list);
    infl__free(ctx, c->super_rowptr);
    infl__free(ctx, c->rows);
    infl__free(ctx, c->super_valptr);
    infl__free(ctx, c->values);
    infl__free(ctx, c->amap);
    infl__free(ctx, c->amap32);
    infl__free(ctx, c->eager);
    infl__free(ctx, c->begin_ptr);
    infl__free(ctx, c->begin_list);
    infl__free(ctx, c->diag_pos);
    infl__free(ctx, c->aent_ptr);
    infl__free(ctx, c->aent);
    infl__free(ctx, c->task_of);
    infl__free(ctx, c->task_root);
    infl__free(ctx, c->stack_size);
    infl__free(ctx, c->uoffset);
    infl__free(ctx, c->utemp);
    infl__free(ctx, c->order);
    infl__free(ctx, c->order_start);
    infl__free(ctx, c->solve_lo);
    infl__free(ctx, c->solve_root);
    infl__free(ctx, c->solve_top);
    infl__free(ctx, c->solve_top_col);
    infl__free(ctx, c->solve_slot);
    infl__chol_free_work(ctx, c);
    infl__free(ctx, c);
}

void infl_cholesky_get_stats(const infl_cholesky *chol, infl_cholesky_stats *stats) {
    if (!stats) return;
    if (!chol) {
        memset(stats, 0, sizeof *stats);
        stats->failed_column = -1;
        stats->failed_step = -1;
        return;
    }
    *stats = chol->stats;
}

static infl_status infl__chol_check_matrix(infl_ctx *ctx, const infl_sparse *a) {
    int32_t j, n;
    int64_t p;
    if (!a || !a->col_ptr || (a->num_cols > 0 && a->col_ptr[a->num_cols] > 0 && !a->row_index))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: no matrix");
    n = a->num_cols;
    if (a->num_rows != n || n < 0)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: matrix is %d x %d, not square",
                           (int)a->num_rows, (int)a->num_cols);
    if (a->col_ptr[0] != 0)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: col_ptr[0] = %lld", (long long)a->col_ptr[0]);
    for (j = 0; j < n; j++) {
        if (a->col_ptr[j + 1] < a->col_ptr[j])
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: col_ptr decreases at column %d", (int)j);
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            int32_t i = a->row_index[p];
            if (i < 0 || i >= n)
                return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "cholesky: entry %lld of column %d has row %d outside 0..%d",
                                   (long long)p, (int)j, (int)i, (int)n - 1);
            if (a->symmetric && i < j)
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "cholesky: symmetric matrix has an upper entry (%d, %d)", (int)i, (int)j);
        }
    }
    return INFL_OK;
}

/* Permuted pattern of the used (lower) entries: upper = 1 gives column max(pi,pj)
   with row min, upper = 0 the transpose (column min, row max). Diagonal skipped. */
static infl_status infl__chol_permuted_pattern(infl_ctx *ctx, const infl_sparse *a, const int32_t *pinv, int upper,
                                               int64_t **ptr_out, int32_t **row_out) {
    int32_t n = a->num_cols, j;
    int64_t p, *ptr = INFL__NEW(ctx, int64_t, (size_t)n + 1), *fill;
    int32_t *row;
    *ptr_out = NULL;
    *row_out = NULL;
    if (!ptr) return infl__no_memory(ctx, "cholesky pattern");
    for (j = 0; j < n; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            int32_t i = a->row_index[p], pi, pj;
            if (i <= j) continue;
            pi = pinv[i];
            pj = pinv[j];
            ptr[(upper ? (pi > pj ? pi : pj) : (pi < pj ? pi : pj)) + 1]++;
        }
    for (j = 0; j < n; j++) ptr[j + 1] += ptr[j];
    row = INFL__NEW(ctx, int32_t, ptr[n] > 0 ? ptr[n] : 1);
    fill = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    if (!row || !fill) {
        infl__free(ctx, ptr);
        infl__free(ctx, row);
        infl__free(ctx, fill);
        return infl__no_memory(ctx, "cholesky pattern");
    }
    memcpy(fill, ptr, sizeof(int64_t) * (size_t)n);
    for (j = 0; j < n; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            int32_t i = a->row_index[p], pi, pj, lo, hi;
            if (i <= j) continue;
            pi = pinv[i];
            pj = pinv[j];
            lo = pi < pj ? pi : pj;
            hi = pi < pj ? pj : pi;
            if (upper) row[fill[hi]++] = lo;
            else row[fill[lo]++] = hi;
        }
    infl__free(ctx, fill);
    *ptr_out = ptr;
    *row_out = row;
    return INFL_OK;
}

static int infl__chol_cmp_i32(const void *x, const void *y) {
    int32_t a = *(const int32_t *)x, b = *(const int32_t *)y;
    return (a > b) - (a < b);
}

/* Supernode partition: fundamental supernodes, then relaxed amalgamation of a
   supernode with its parent when the parent directly follows it. Writes
   super_first (nsuper + 1) and returns nsuper. */
static int32_t infl__chol_supernodes(int32_t n, const int32_t *parent, const int32_t *cc,
                                     const infl_cholesky_opts *o, int32_t *super_first, int32_t *work) {
    int32_t *nchild = work, *fsup_first = work + n, *fsup_parent = work + 2 * n + 1, *col_super = work + 3 * n + 1;
    int32_t j, nf = 0, s;
    for (j = 0; j < n; j++) nchild[j] = 0;
    for (j = 0; j < n; j++)
        if (parent[j] != -1) nchild[parent[j]]++;
    for (j = 0; j < n; j++) {
        if (j == 0 || !(parent[j - 1] == j && nchild[j] == 1 && cc[j - 1] == cc[j] + 1)) fsup_first[nf++] = j;
        col_super[j] = nf - 1;
    }
    fsup_first[nf] = n;
    for (s = 0; s < nf; s++) {
        int32_t last = fsup_first[s + 1] - 1;
        fsup_parent[s] = parent[last] == -1 ? -1 : col_super[parent[last]];
    }
    /* relaxed amalgamation, from the last supernode back: s merges into the
       (already merged) block that starts at s + 1 when s + 1 is its parent */
    {
        int32_t *bcols = nchild; /* columns of each fundamental supernode (reuses nchild) */
        for (s = 0; s < nf; s++) bcols[s] = fsup_first[s + 1] - fsup_first[s];
        /* merged flags: keep[s] = 1 when s starts a final supernode (col_super reused) */
        {
            int32_t *keep = col_super; /* keep[s] = 1: s starts a final supernode */
            for (s = 0; s < nf; s++) keep[s] = 1;
            /* running block state for the block starting at s+1 */
            {
                int32_t b_cols = 0, b_rows = 0;
                double b_true = 0.0, b_zero = 0.0;
                for (s = nf - 1; s >= 0; s--) {
                    int32_t nc = bcols[s], nr = cc[fsup_first[s]];
                    double t = 0.0, z = 0.0;
                    int32_t k;
                    for (k = 0; k < nc; k++) t += (double)cc[fsup_first[s] + k];
                    z = (double)nc * nr - (double)nc * (nc - 1) / 2.0 - t;
                    if (s < nf - 1 && fsup_parent[s] == s + 1) {
                        int32_t ns = nc + b_cols, nrw = nc + b_rows;
                        double stored = (double)ns * nrw - (double)ns * (ns - 1) / 2.0;
                        double tt = t + b_true, zz = stored - tt, frac = zz / stored;
                        int merge = ns <= o->nrelax[0] || zz <= z + b_zero ||
                                    (ns <= o->nrelax[1] && frac < o->zrelax[0]) ||
                                    (ns <= o->nrelax[2] && frac < o->zrelax[1]) || frac < o->zrelax[2];
                        if (merge) {
                            keep[s + 1] = 0;
                            b_cols = ns;
                            b_rows = nrw;
                            b_true = tt;
                            b_zero = zz;
                            continue;
                        }
                    }
                    b_cols = nc;
                    b_rows = nr;
                    b_true = t;
                    b_zero = z;
                }
            }
            {
                int32_t ns = 0;
                for (s = 0; s < nf; s++)
                    if (keep[s]) super_first[ns++] = fsup_first[s];
                super_first[ns] = n;
                return ns;
            }
        }
    }
}

/* Predicted flops (sum of squared column counts) of the factor of P A P^T. */
static infl_status infl__chol_predict(infl_ctx *ctx, const infl_sparse *a, const int32_t *perm, double *flops) {
    int32_t n = a->num_cols, k;
    int32_t *pinv = INFL__NEW(ctx, int32_t, (size_t)n + 1), *parent = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    int32_t *post = INFL__NEW(ctx, int32_t, (size_t)n + 1), *work = INFL__NEW(ctx, int32_t, 5 * (size_t)n + 2);
    int32_t *cc = INFL__NEW(ctx, int32_t, (size_t)n + 1), *np = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    int64_t *ptr = NULL;
    int32_t *row = NULL;
    infl_status st = INFL_OK;
    *flops = 0.0;
    if (!pinv || !parent || !post || !work || !cc || !np) { st = infl__no_memory(ctx, "cholesky prediction"); goto done; }
    for (k = 0; k < n; k++) pinv[perm[k]] = k;
    st = infl__chol_permuted_pattern(ctx, a, pinv, 1, &ptr, &row);
    if (st != INFL_OK) goto done;
    infl__chol_etree(n, ptr, row, parent, work);
    infl__chol_postorder(n, parent, post, work);
    infl__free(ctx, ptr);
    infl__free(ctx, row);
    ptr = NULL;
    row = NULL;
    /* relabel to the postorder */
    for (k = 0; k < n; k++) work[post[k]] = k;
    for (k = 0; k < n; k++) np[k] = parent[post[k]] == -1 ? -1 : work[parent[post[k]]];
    for (k = 0; k < n; k++) pinv[perm[post[k]]] = k;
    st = infl__chol_permuted_pattern(ctx, a, pinv, 0, &ptr, &row);
    if (st != INFL_OK) goto done;
    infl__chol_colcounts(n, ptr, row, np, cc, work);
    for (k = 0; k < n; k++) *flops += (double)cc[k] * (double)cc[k];
done:
    infl__free(ctx, pinv);
    infl__free(ctx, parent);
    infl__free(ctx, post);
    infl__free(ctx, work);
    infl__free(ctx, cc);
    infl__free(ctx, np);
    infl__free(ctx, ptr);
    infl__free(ctx, row);
    return st;
}

static infl_status infl__chol_order(infl_ctx *ctx, const infl_sparse *a, const infl_cholesky_opts *o, int32_t *perm,
                                    int *used) {
    int32_t n = a->num_cols, k;
    infl__graph g;
    infl_status st;
    if (o->ordering == INFL_ORDER_NATURAL) {
        for (k = 0; k < n; k++) perm[k] = k;
        *used = INFL_ORDER_NATURAL;
        return INFL_OK;
    }
    if (o->ordering == INFL_ORDER_GIVEN) {
        int32_t *seen;
        if (!o->permutation) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: ordering GIVEN without a permutation");
        seen = INFL__NEW(ctx, int32_t, (size_t)n + 1);
        if (!seen) return infl__no_memory(ctx, "cholesky permutation");
        for (k = 0; k < n; k++) {
            int32_t v = o->permutation[k];
            if (v < 0 || v >= n || seen[v]) {
                infl__free(ctx, seen);
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: permutation[%d] = %d is %s", (int)k, (int)v,
                                   (v < 0 || v >= n) ? "out of range" : "repeated");
            }
            seen[v] = 1;
            perm[k] = v;
        }
        infl__free(ctx, seen);
        *used = INFL_ORDER_GIVEN;
        return INFL_OK;
    }
    if (o->ordering < INFL_ORDER_AUTO || o->ordering > INFL_ORDER_GIVEN)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: unknown ordering %d", o->ordering);
    st = infl__graph_from_sparse(ctx, a, &g);
    if (st != INFL_OK) return st;
    if (o->ordering == INFL_ORDER_AMD) {
        st = infl__order_amd(ctx, &g, perm);
        *used = INFL_ORDER_AMD;
    } else if (o->ordering == INFL_ORDER_NESTED_DISSECTION) {
        st = infl__order_nd_consume(ctx, &g, perm);
        *used = INFL_ORDER_NESTED_DISSECTION;
    } else { /* AUTO: both, keep the one with fewer predicted flops */
        int32_t *perm2 = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(n > 0 ? n : 1));
        double fl_amd = 0.0, fl_nd = 0.0;
        if (!perm2) st = infl__no_memory(ctx, "cholesky ordering");
        if (st == INFL_OK) st = infl__order_amd(ctx, &g, perm);
        if (st == INFL_OK) st = infl__chol_predict(ctx, a, perm, &fl_amd);
        *used = INFL_ORDER_AMD;
        if (st == INFL_OK && n > INFL__CHOL_ND_MIN) {
            st = infl__order_nd_consume(ctx, &g, perm2);
            if (st == INFL_OK) st = infl__chol_predict(ctx, a, perm2, &fl_nd);
            if (st == INFL_OK && fl_nd < fl_amd) {
                memcpy(perm, perm2, sizeof(int32_t) * (size_t)n);
                *used = INFL_ORDER_NESTED_DISSECTION;
            }
        }
        infl__free(ctx, perm2);
    }
    infl__graph_free(ctx, &g);
    return st;
}

/* Position in the factor's storage of every stored entry of A (lower entries;
   upper ones of a general matrix get -1), so a refactorization is one scatter.
   32-bit positions while the factor has fewer than 2^31 entries. */
infl_status infl__chol_build_amap(infl_ctx *ctx, infl_cholesky *c, const infl_sparse *a, int wide) {
    int32_t n = c->n, j;
    int64_t count = c->nnz_a > 0 ? c->nnz_a : 1;
    infl__free(ctx, c->amap);
    infl__free(ctx, c->amap32);
    c->amap = NULL;
    c->amap32 = NULL;
    if (wide || c->super_valptr[c->nsuper] > INT32_MAX) c->amap = INFL__NEW(ctx, int64_t, count);
    else c->amap32 = INFL__NEW(ctx, int32_t, count);
    if (!c->amap && !c->amap32) return infl__no_memory(ctx, "cholesky assembly map");
    for (j = 0; j < n; j++) {
        int64_t p;
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            int32_t i = a->row_index[p], pi, pj, lo, hi, sidx, nr, nc0;
            const int32_t *r;
            int32_t L, R;
            int64_t pos = -1;
            if (i >= j) {
                pi = c->pinv[i];
                pj = c->pinv[j];
                lo = pi < pj ? pi : pj;
                hi = pi < pj ? pj : pi;
                sidx = c->super_of_col[lo];
                r = c->rows + c->super_rowptr[sidx];
                nr = (int32_t)(c->super_rowptr[sidx + 1] - c->super_rowptr[sidx]);
                nc0 = c->super_first[sidx];
                L = 0;
                R = nr - 1;
                while (L < R) {
                    int32_t mid = (L + R) / 2;
                    if (r[mid] < hi) L = mid + 1;
                    else R = mid;
                }
                pos = c->super_valptr[sidx] + (int64_t)(lo - nc0) * nr + L;
            }
            if (c->amap) c->amap[p] = pos;
            else c->amap32[p] = (int32_t)pos;
        }
    }
    /* the entries of each supernode (counting sort by the supernode of their position) */
    infl__free(ctx, c->aent_ptr);
    infl__free(ctx, c->aent);
    c->aent_ptr = NULL;
    c->aent = NULL;
    if (c->nnz_a <= INT32_MAX) {
        int32_t ns = c->nsuper, s;
        int64_t p, *fill;
        c->aent_ptr = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
        c->aent = INFL__NEW(ctx, int32_t, (size_t)count);
        fill = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
        if (!c->aent_ptr || !c->aent || !fill) {
            infl__free(ctx, fill);
            return infl__no_memory(ctx, "cholesky assembly map");
        }
        for (j = 0; j < n; j++) /* supernode of a position: that of its column */
            for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
                int64_t pos = c->amap ? c->amap[p] : c->amap32[p];
                if (pos >= 0) {
                    int32_t i = a->row_index[p];
                    int32_t lo = c->pinv[i] < c->pinv[j] ? c->pinv[i] : c->pinv[j];
                    c->aent_ptr[c->super_of_col[lo] + 1]++;
                }
            }
        for (s = 0; s < ns; s++) c->aent_ptr[s + 1] += c->aent_ptr[s];
        memcpy(fill, c->aent_ptr, sizeof(int64_t) * (size_t)ns);
        for (j = 0; j < n; j++)
            for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
                int64_t pos = c->amap ? c->amap[p] : c->amap32[p];
                if (pos >= 0) {
                    int32_t i = a->row_index[p];
                    int32_t lo = c->pinv[i] < c->pinv[j] ? c->pinv[i] : c->pinv[j];
                    c->aent[fill[c->super_of_col[lo]]++] = (int32_t)p;
                }
            }
        infl__free(ctx, fill);
    }
    return INFL_OK;
}

infl_status infl_cholesky_analyze(infl_ctx *ctx, const infl_sparse *a, const infl_cholesky_opts *opts,
                                  infl_cholesky **out) {
    infl_cholesky_opts o;
    infl_cholesky *c = NULL;
    int32_t n, j, k, s, ns;
    int32_t *perm0 = NULL, *iwork = NULL, *post = NULL;
    int64_t *uptr = NULL, *lptr = NULL;
    int32_t *urow = NULL, *lrow = NULL;
    infl_status st;
    double t0, t1;
    int used = 0;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cholesky: no output");
    *out = NULL;
    if (opts) o = *opts;
    else infl_cholesky_defaults(&o);
    st = infl__chol_check_matrix(ctx, a);
    if (st != INFL_OK) return st;
    n = a->num_cols;
    t0 = infl__seconds();
    c = INFL__NEW(ctx, infl_cholesky, 1);
    if (!c) return infl__no_memory(ctx, "cholesky");
    c->n = n;
    c->nnz_a = a->col_ptr[n];
    c->a_symmetric = a->symmetric;
    c->num_threads = o.num_threads > 0 ? o.num_threads : infl__num_threads(ctx);
    if (c->num_threads < 1) c->num_threads = 1;
    perm0 = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    iwork = INFL__NEW(ctx, int32_t, 5 * (size_t)n + 2);
    post = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    c->perm = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    c->pinv = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    c->parent = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    c->colcount = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    c->super_first = INFL__NEW(ctx, int32_t, (size_t)n + 2);
    c->super_of_col = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    if (!perm0 || !iwork || !post || !c->perm || !c->pinv || !c->parent || !c->colcount || !c->super_first ||
        !c->super_of_col) { st = infl__no_memory(ctx, "cholesky analysis"); goto fail; }
    st = infl__chol_order(ctx, a, &o, perm0, &used);
    if (st != INFL_OK) goto fail;
    t1 = infl__seconds();
    c->stats.order_seconds = t1 - t0;
    /* etree of P A P^T, postorder, final permutation */
    for (k = 0; k < n; k++) c->pinv[perm0[k]] = k;
    st = infl__chol_permuted_pattern(ctx, a, c->pinv, 1, &uptr, &urow);
    if (st != INFL_OK) goto fail;
    infl__chol_etree(n, uptr, urow, c->parent, iwork);
    infl__chol_postorder(n, c->parent, post, iwork);
    for (k = 0; k < n; k++) c->perm[k] = perm0[post[k]];
    for (k = 0; k < n; k++) iwork[post[k]] = k; /* old label -> new */
    for (k = 0; k < n; k++) {
        int32_t p = c->parent[post[k]];
        perm0[k] = p == -1 ? -1 : iwork[p];
    }
    memcpy(c->parent, perm0, sizeof(int32_t) * (size_t)n);
    for (k = 0; k < n; k++) c->pinv[c->perm[k]] = k;
    infl__free(ctx, uptr);
    infl__free(ctx, urow);
    uptr = NULL;
    urow = NULL;
    /* column counts on the postordered lower pattern */
    st = infl__chol_permuted_pattern(ctx, a, c->pinv, 0, &lptr, &lrow);
    if (st != INFL_OK) goto fail;
    infl__chol_colcounts(n, lptr, lrow, c->parent, c->colcount, iwork);
    /* supernodes */
    ns = infl__chol_supernodes(n, c->parent, c->colcount, &o, c->super_first, iwork);
    c->nsuper = ns;
    for (s = 0; s < ns; s++)
        for (j = c->super_first[s]; j < c->super_first[s + 1]; j++) c->super_of_col[j] = s;
    c->super_parent = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    c->child_ptr = INFL__NEW(ctx, int32_t, (size_t)ns + 2);
    c->child_list = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    c->super_rowptr = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
    c->super_valptr = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
    if (!c->super_parent || !c->child_ptr || !c->child_list || !c->super_rowptr || !c->super_valptr) {
        st = infl__no_memory(ctx, "cholesky supernodes");
        goto fail;
    }
    for (s = 0; s < ns; s++) {
        int32_t last = c->super_first[s + 1] - 1;
        c->super_parent[s] = c->parent[last] == -1 ? -1 : c->super_of_col[c->parent[last]];
        if (c->super_parent[s] != -1) c->child_ptr[c->super_parent[s] + 1]++;
    }
    for (s = 0; s < ns; s++) c->child_ptr[s + 1] += c->child_ptr[s];
    {
        int32_t *fill = iwork;
        for (s = 0; s < ns; s++) fill[s] = c->child_ptr[s];
        for (s = 0; s < ns; s++)
            if (c->super_parent[s] != -1) c->child_list[fill[c->super_parent[s]]++] = s;
    }
    /* row structure: own columns, rows of A below, rows of the children below */
    {
        int32_t *mark = iwork, *cnt = iwork + n;
        int64_t total = 0, pos = 0;
        int32_t *rows;
        for (j = 0; j < n; j++) mark[j] = -1;
        /* capacity guess: the structure of a block is that of its first column
           (grown below if amalgamation adds rows) */
        for (s = 0; s < ns; s++) total += c->colcount[c->super_first[s]];
        rows = INFL__NEW(ctx, int32_t, total + n + 1);
        if (!rows) { st = infl__no_memory(ctx, "cholesky rows"); goto fail; }
        /* build in order: children are done before parents */
        {
            int64_t cap = total + n + 1;
            for (s = 0; s < ns; s++) {
                int32_t f = c->super_first[s], l = c->super_first[s + 1] - 1, q;
                int64_t p, start = pos;
                if (pos + (l - f + 1) + n > cap) {
                    /* grow: worst case */
                    int64_t ncap = cap * 2 + n;
                    int32_t *nr = (int32_t *)infl__realloc(ctx, rows, sizeof(int32_t) * (size_t)ncap);
                    if (!nr) { infl__free(ctx, rows); st = infl__no_memory(ctx, "cholesky rows"); goto fail; }
                    rows = nr;
                    cap = ncap;
                }
                c->super_rowptr[s] = pos;
                for (j = f; j <= l; j++) { rows[pos++] = j; mark[j] = s; }
                for (j = f; j <= l; j++)
                    for (p = lptr[j]; p < lptr[j + 1]; p++) {
                        int32_t i = lrow[p];
                        if (mark[i] != s) { mark[i] = s; rows[pos++] = i; }
                    }
                for (q = c->child_ptr[s]; q < c->child_ptr[s + 1]; q++) {
                    int32_t ch = c->child_list[q];
                    for (p = c->super_rowptr[ch]; p < c->super_rowptr[ch] + (int64_t)cnt[ch]; p++) {
                        int32_t i = rows[p];
                        if (i > l && mark[i] != s) { mark[i] = s; rows[pos++] = i; }
                    }
                }
                cnt[s] = (int32_t)(pos - start);
                qsort(rows + start + (l - f + 1), (size_t)(pos - start - (l - f + 1)), sizeof(int32_t), infl__chol_cmp_i32);
            }
            c->super_rowptr[ns] = pos;
        }
        c->rows = (int32_t *)infl__realloc(ctx, rows, sizeof(int32_t) * (size_t)(pos > 0 ? pos : 1));
        if (!c->rows) c->rows = rows;
    }
    /* values layout, diagonal positions, update sizes */
    {
        int64_t v = 0;
        c->max_nu = 0;
        c->diag_pos = INFL__NEW(ctx, int64_t, (size_t)n + 1);
        if (!c->diag_pos) { st = infl__no_memory(ctx, "cholesky"); goto fail; }
        for (s = 0; s < ns; s++) {
            int32_t nc = c->super_first[s + 1] - c->super_first[s];
            int32_t nr = (int32_t)(c->super_rowptr[s + 1] - c->super_rowptr[s]);
            c->super_valptr[s] = v;
            for (k = 0; k < nc; k++) c->diag_pos[c->super_first[s] + k] = v + (int64_t)k * nr + k;
            v += (int64_t)nr * nc;
            if (nr - nc > c->max_nu) c->max_nu = nr - nc;
        }
        c->super_valptr[ns] = v;
        c->values = (double *)infl__alloc(ctx, sizeof(double) * (size_t)(v > 0 ? v : 1)); /* not zeroed: factor does */
        if (!c->values) { st = infl__no_memory(ctx, "cholesky factor values"); goto fail; }
    }
    st = infl__chol_build_amap(ctx, c, a, 0);
    if (st != INFL_OK) goto fail;
    st = infl__chol_plan(ctx, c, c->num_threads);
    if (st != INFL_OK) goto fail;
    st = infl__chol_solve_plan(ctx, c);
    if (st != INFL_OK) goto fail;
    /* statistics */
    {
        double fl = 0.0;
        int64_t lnz = 0;
        for (j = 0; j < n; j++) {
            lnz += c->colcount[j];
            fl += (double)c->colcount[j] * (double)c->colcount[j];
        }
        c->stats.n = n;
        c->stats.nnz_a = c->nnz_a;
        c->stats.nnz_l = lnz;
        c->stats.supernodes = ns;
        c->stats.flops = fl;
        c->stats.ordering_used = used;
        c->stats.failed_column = -1;
        c->stats.failed_step = -1;
        c->stats.nnz_l_stored = 0;
        for (s = 0; s < ns; s++) {
            int64_t nc = c->super_first[s + 1] - c->super_first[s];
            int64_t nr = c->super_rowptr[s + 1] - c->super_rowptr[s];
            c->stats.nnz_l_stored += nc * nr - nc * (nc - 1) / 2;
        }
        c->stats.num_threads = c->num_threads;
    }
    c->stats.symbolic_seconds = infl__seconds() - t1;
    infl__free(ctx, perm0);
    infl__free(ctx, iwork);
    infl__free(ctx, post);
    infl__free(ctx, lptr);
    infl__free(ctx, lrow);
    *out = c;
    return INFL_OK;
fail:
    infl__free(ctx, perm0);
    infl__free(ctx, iwork);
    infl__free(ctx, post);
    infl__free(ctx, uptr);
    infl__free(ctx, urow);
    infl__free(ctx, lptr);
    infl__free(ctx, lrow);
    infl_cholesky_free(ctx, c);
    return st;
}
