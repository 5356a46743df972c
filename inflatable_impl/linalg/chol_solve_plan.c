/* linalg — the triangular solves' task split (analysis). The elimination tree is cut
   into subtrees ("solve tasks") below a top part. The forward solve runs the subtrees
   in parallel: a subtree's updates of its own rows stay private, its updates of the top
   part's rows go to the task's own accumulator, and the accumulators are subtracted in
   task order before the top part is solved. The backward solve does the top part first,
   then the subtrees in parallel (they only read the top's rows). The split depends on
   the factor's structure alone, never on the thread count, so the solves give the same
   bits on any number of threads. */
#include "sparse.h"
#include <string.h>

/* solves below this many factor entries stay serial (no split) */
#define INFL__CHOL_SOLVE_MIN_NNZ 200000
/* split the largest subtree while it holds more than 1/INFL__CHOL_SOLVE_PARTS of the
   factor and there are at most this many tasks */
#define INFL__CHOL_SOLVE_PARTS 16
#define INFL__CHOL_SOLVE_MAX_TASKS 64

static infl_status infl__chol_solve_plan(infl_ctx *ctx, infl_cholesky *c) {
    int32_t ns = c->nsuper, n = c->n, s, ncand = 0;
    c->solve_ntasks = 0;
    c->solve_top_cols = 0;
    if (ns < 2) return INFL_OK;
    double *work = INFL__NEW(ctx, double, (size_t)ns); /* entries of L (exact in a double) */
    int32_t *cand = INFL__NEW(ctx, int32_t, (size_t)ns);
    int32_t *lo = INFL__NEW(ctx, int32_t, (size_t)ns);
    char *top = INFL__NEW(ctx, char, (size_t)ns);
    infl_status st = INFL_OK;
    if (!work || !cand || !lo || !top) { st = infl__no_memory(ctx, "cholesky solve plan"); goto done; }
    double total = 0;
    for (s = 0; s < ns; s++) lo[s] = s;
    for (s = 0; s < ns; s++) {
        double nc = (double)(c->super_first[s + 1] - c->super_first[s]);
        double nr = (double)(c->super_rowptr[s + 1] - c->super_rowptr[s]);
        work[s] += nc * nr;
        total += nc * nr;
        int32_t p = c->super_parent[s];
        if (p != -1) {
            work[p] += work[s];
            if (lo[s] < lo[p]) lo[p] = lo[s];
        }
    }
    if (total < INFL__CHOL_SOLVE_MIN_NNZ) goto done;
    ncand = infl__chol_split_tree(c, work, total / INFL__CHOL_SOLVE_PARTS, INFL__CHOL_SOLVE_MAX_TASKS, cand, top);
    if (ncand < 2) goto done;
    /* tasks in postorder of their roots (a subtree is the range [lo[root], root]) */
    for (int32_t a = 1; a < ncand; a++) {
        int32_t v = cand[a], b;
        for (b = a; b > 0 && cand[b - 1] > v; b--) cand[b] = cand[b - 1];
        cand[b] = v;
    }
    int32_t ntop = 0, cols = 0;
    for (s = 0; s < ns; s++)
        if (top[s]) {
            ntop++;
            cols += c->super_first[s + 1] - c->super_first[s];
        }
    c->solve_lo = INFL__NEW(ctx, int32_t, (size_t)ncand);
    c->solve_root = INFL__NEW(ctx, int32_t, (size_t)ncand);
    c->solve_top = INFL__NEW(ctx, int32_t, (size_t)ntop + 1);
    c->solve_top_col = INFL__NEW(ctx, int32_t, (size_t)cols + 1);
    c->solve_slot = INFL__NEW(ctx, int32_t, (size_t)n);
    if (!c->solve_lo || !c->solve_root || !c->solve_top || !c->solve_top_col || !c->solve_slot) {
        st = infl__no_memory(ctx, "cholesky solve plan");
        goto done;
    }
    for (int32_t k = 0; k < ncand; k++) {
        c->solve_root[k] = cand[k];
        c->solve_lo[k] = lo[cand[k]];
    }
    for (int32_t j = 0; j < n; j++) c->solve_slot[j] = -1;
    ntop = cols = 0;
    for (s = 0; s < ns; s++)
        if (top[s]) {
            c->solve_top[ntop++] = s;
            for (int32_t j = c->super_first[s]; j < c->super_first[s + 1]; j++) {
                c->solve_slot[j] = cols;
                c->solve_top_col[cols++] = j;
            }
        }
    c->solve_ntasks = ncand;
    c->solve_ntop = ntop;
    c->solve_top_cols = cols;
done:
    infl__free(ctx, work);
    infl__free(ctx, cand);
    infl__free(ctx, lo);
    infl__free(ctx, top);
    return st;
}
