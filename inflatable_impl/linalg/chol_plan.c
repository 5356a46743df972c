/* linalg — Cholesky plan: subtree tasks for threads, the processing order of the
   supernodes and the layout of the update-matrix stacks.

   Supernode s hands its update matrix U_s (packed lower triangle of order
   nu_s = nrows - ncols, P_s entries) to its parent p on the stack of its task.
   Two ways to assemble p (chosen per supernode, bottom-up):
   - lazy: the children's updates wait on the stack until p is processed; they
     are then extend-added into L_p (the factor's storage) and U_p, which is
     computed above them and moved down over them. Peak of p's subtree with the
     children in the order c_1..c_k:
         max( max_i (sum_{j<i} P_cj + peak_ci),  sum_j P_cj + P_p ),
     smallest when the children are sorted by decreasing peak_c - P_c (Liu 1986).
   - eager: U_p is zeroed on the stack before p's first descendant is processed,
     and every child extend-adds its update into L_p and U_p as soon as it is
     computed, then drops it. Peak: P_p + max_i peak_ci.
   A child's best choice does not depend on its parent's, so taking the smaller
   peak at every supernode gives the smallest peak of the two schemes. Eager wins
   at the top of a nested-dissection tree, where the separators' updates are
   larger than their parent's (a root has P = 0). Both do the same additions in
   the same order, so the factor does not depend on the choice. A supernode whose
   subtree spans several tasks stays lazy (its children live on other stacks);
   the modes and child orders are computed for one thread first, so the factor
   is bitwise the same for every thread count. */
#include "sparse.h"
#include <stdlib.h>
#include <string.h>

typedef struct infl__chol_key {
    int64_t key;
    int32_t id;
} infl__chol_key;

static int infl__chol_cmp_key_desc(const void *x, const void *y) {
    const infl__chol_key *a = (const infl__chol_key *)x, *b = (const infl__chol_key *)y;
    if (a->key != b->key) return a->key > b->key ? -1 : 1;
    return (a->id > b->id) - (a->id < b->id);
}

static int64_t infl__chol_update_entries(const infl_cholesky *c, int32_t s) {
    int64_t nu = (c->super_rowptr[s + 1] - c->super_rowptr[s]) - (c->super_first[s + 1] - c->super_first[s]);
    return (int64_t)INFL__CHOL_PACKED(nu);
}

/* Children sorted for a small stack and the lazy/eager choice of every
   supernode (one thread); the factor's storage does not depend on either. */
static infl_status infl__chol_sort_children(infl_ctx *ctx, infl_cholesky *c) {
    int32_t ns = c->nsuper, s, k;
    int64_t *peak = (int64_t *)infl__alloc(ctx, sizeof(int64_t) * ((size_t)ns + 1));
    infl__chol_key *tmp = (infl__chol_key *)infl__alloc(ctx, sizeof(infl__chol_key) * ((size_t)ns + 1));
    if (!peak || !tmp) {
        infl__free(ctx, peak);
        infl__free(ctx, tmp);
        return infl__no_memory(ctx, "cholesky plan");
    }
    for (s = 0; s < ns; s++) { /* children have smaller indices */
        int32_t nk = c->child_ptr[s + 1] - c->child_ptr[s];
        int64_t acc = 0, lazy = 0, eager = 0;
        for (k = 0; k < nk; k++) {
            int32_t ch = c->child_list[c->child_ptr[s] + k];
            tmp[k].key = peak[ch] - infl__chol_update_entries(c, ch);
            tmp[k].id = ch;
        }
        if (nk > 1) qsort(tmp, (size_t)nk, sizeof *tmp, infl__chol_cmp_key_desc);
        for (k = 0; k < nk; k++) {
            int32_t ch = tmp[k].id;
            c->child_list[c->child_ptr[s] + k] = ch;
            if (acc + peak[ch] > lazy) lazy = acc + peak[ch];
            if (peak[ch] > eager) eager = peak[ch];
            acc += infl__chol_update_entries(c, ch);
        }
        if (acc + infl__chol_update_entries(c, s) > lazy) lazy = acc + infl__chol_update_entries(c, s);
        eager += infl__chol_update_entries(c, s);
        c->eager[s] = (char)(nk > 0 && eager < lazy);
        peak[s] = c->eager[s] ? eager : lazy;
    }
    infl__free(ctx, peak);
    infl__free(ctx, tmp);
    return INFL_OK;
}

/* Depth-first postorder from root along child_list, not entering nodes of
   other tasks (when task >= -1 is given, only nodes with task_of == task). */
static int32_t infl__chol_dfs(const infl_cholesky *c, int32_t root, int32_t task, int32_t *out, int32_t *stack,
                              int32_t *next_child) {
    int32_t top = 0, cnt = 0;
    stack[0] = root;
    next_child[root] = c->child_ptr[root];
    while (top >= 0) {
        int32_t v = stack[top];
        if (next_child[v] < c->child_ptr[v + 1]) {
            int32_t ch = c->child_list[next_child[v]++];
            if (c->task_of[ch] != task) continue;
            stack[++top] = ch;
            next_child[ch] = c->child_ptr[ch];
        } else {
            out[cnt++] = v;
            top--;
        }
    }
    return cnt;
}

/* Eager supernodes whose update is zeroed just before supernode s is processed
   (s = the first supernode of their subtree): begin_ptr/begin_list, outermost
   first. Eager needs the whole subtree in one task. first: ns + 1 ints of work. */
static infl_status infl__chol_begin_lists(infl_ctx *ctx, infl_cholesky *c, int32_t *first) {
    int32_t ns = c->nsuper, s, k;
    for (s = 0; s < ns; s++) { /* first[s] = -1: the subtree spans tasks */
        int32_t nk = c->child_ptr[s + 1] - c->child_ptr[s];
        first[s] = nk > 0 ? first[c->child_list[c->child_ptr[s]]] : s;
        for (k = c->child_ptr[s]; k < c->child_ptr[s + 1]; k++) {
            int32_t ch = c->child_list[k];
            if (first[ch] < 0 || c->task_of[ch] != c->task_of[s]) first[s] = -1;
        }
        if (first[s] < 0) c->eager[s] = 0;
    }
    c->begin_ptr = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    if (!c->begin_ptr) return infl__no_memory(ctx, "cholesky plan");
    for (s = 0; s < ns; s++)
        if (c->eager[s]) c->begin_ptr[first[s] + 1]++;
    for (s = 0; s < ns; s++) c->begin_ptr[s + 1] += c->begin_ptr[s];
    c->begin_list = INFL__NEW(ctx, int32_t, (size_t)c->begin_ptr[ns] + 1);
    if (!c->begin_list) return infl__no_memory(ctx, "cholesky plan");
    for (s = 0; s < ns; s++) first[s] = c->eager[s] ? first[s] : -1;
    {
        int32_t *fill = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * ((size_t)ns + 1));
        if (!fill) return infl__no_memory(ctx, "cholesky plan");
        memcpy(fill, c->begin_ptr, sizeof(int32_t) * (size_t)ns);
        for (s = ns - 1; s >= 0; s--) /* ancestors have larger indices: outermost first */
            if (first[s] >= 0) c->begin_list[fill[first[s]]++] = s;
        infl__free(ctx, fill);
    }
    return INFL_OK;
}

/* Cut the elimination tree into subtrees (for the factorization's and the solves' tasks):
   from the roots on, the heaviest candidate (work summed over its subtree) is replaced by
   its children while it has more than limit work and children, and there are at most
   max_cand candidates. Returns the number of subtree roots in cand; split[s] = 1 marks the
   supernodes replaced (the top part), when split is not NULL. */
static int32_t infl__chol_split_tree(const infl_cholesky *c, const double *work, double limit, int32_t max_cand,
                                     int32_t *cand, char *split) {
    int32_t ncand = 0, s;
    for (s = 0; s < c->nsuper; s++)
        if (c->super_parent[s] == -1) cand[ncand++] = s;
    for (;;) {
        int32_t best = -1, k, q;
        for (k = 0; k < ncand; k++)
            if (best < 0 || work[cand[k]] > work[cand[best]]) best = k;
        if (best < 0 || work[cand[best]] <= limit || ncand > max_cand) break;
        q = cand[best];
        if (c->child_ptr[q + 1] == c->child_ptr[q]) break;
        if (split) split[q] = 1;
        cand[best] = cand[--ncand];
        for (k = c->child_ptr[q]; k < c->child_ptr[q + 1]; k++) cand[ncand++] = c->child_list[k];
    }
    return ncand;
}

/* Subtree tasks for threads: split the heaviest subtree until every task has at
   most total/(4T) work or there are enough tasks. */
static infl_status infl__chol_plan(infl_ctx *ctx, infl_cholesky *c, int threads) {
    int32_t ns = c->nsuper, s, ncand = 0;
    double *work = INFL__NEW(ctx, double, (size_t)ns + 1), total = 0.0;
    int32_t *cand = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    infl_status st = INFL_OK;
    int32_t *lo = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    c->task_of = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    if (!work || !cand || !lo || !c->task_of) { st = infl__no_memory(ctx, "cholesky plan"); goto done; }
    for (s = 0; s < ns; s++) lo[s] = s;
    for (s = 0; s < ns; s++) /* smallest supernode of each subtree */
        if (c->super_parent[s] != -1 && lo[s] < lo[c->super_parent[s]]) lo[c->super_parent[s]] = lo[s];
    for (s = 0; s < ns; s++) {
        double nc = (double)(c->super_first[s + 1] - c->super_first[s]);
        double nr = (double)(c->super_rowptr[s + 1] - c->super_rowptr[s]);
        work[s] += nc * nr * nr + 4.0 * nr;
        total += nc * nr * nr + 4.0 * nr;
        if (c->super_parent[s] != -1) work[c->super_parent[s]] += work[s];
    }
    for (s = 0; s < ns; s++) c->task_of[s] = -1;
    c->ntasks = 0;
    if (threads > 1 && ns > 1) {
        double limit = total / (4.0 * threads);
        ncand = infl__chol_split_tree(c, work, limit, 16 * threads, cand, NULL);
        /* sort by decreasing work (insertion sort; few tasks) */
        {
            int32_t a, b;
            for (a = 1; a < ncand; a++) {
                int32_t v = cand[a];
                for (b = a; b > 0 && work[cand[b - 1]] < work[v]; b--) cand[b] = cand[b - 1];
                cand[b] = v;
            }
        }
        if (ncand >= 2) {
            c->ntasks = ncand;
            for (s = 0; s < ncand; s++) {
                /* a subtree is contiguous in postorder: [root - size + 1, root] */
                int32_t r = cand[s], x;
                for (x = lo[r]; x <= r; x++) c->task_of[x] = s;
            }
        }
    }
    c->task_root = INFL__NEW(ctx, int32_t, (size_t)c->ntasks + 1);
    c->stack_size = INFL__NEW(ctx, int64_t, (size_t)c->ntasks + 1);
    c->uoffset = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
    c->utemp = INFL__NEW(ctx, int64_t, (size_t)ns + 1);
    c->order = INFL__NEW(ctx, int32_t, (size_t)ns + 1);
    c->order_start = INFL__NEW(ctx, int32_t, (size_t)c->ntasks + 2);
    c->eager = INFL__NEW(ctx, char, (size_t)ns + 1);
    if (!c->task_root || !c->stack_size || !c->uoffset || !c->utemp || !c->order || !c->order_start || !c->eager) {
        st = infl__no_memory(ctx, "cholesky plan");
        goto done;
    }
    for (s = 0; s < c->ntasks; s++) c->task_root[s] = cand[s];
    /* processing orders: each task's subtree, then the top (roots in order) */
    st = infl__chol_sort_children(ctx, c);
    if (st != INFL_OK) goto done;
    {
        int32_t *next_child = lo, *stk = cand, pos = 0, t;
        for (t = 0; t < c->ntasks; t++) {
            c->order_start[t] = pos;
            pos += infl__chol_dfs(c, c->task_root[t], t, c->order + pos, stk, next_child);
        }
        c->order_start[c->ntasks] = pos;
        for (s = 0; s < ns; s++)
            if (c->super_parent[s] == -1 && c->task_of[s] == -1) pos += infl__chol_dfs(c, s, -1, c->order + pos, stk, next_child);
        c->order_start[c->ntasks + 1] = pos;
        if (pos != ns) { st = infl__error(ctx, INFL_ERR_INTERNAL, "cholesky plan: %d of %d supernodes ordered", (int)pos, (int)ns); goto done; }
    }
    st = infl__chol_begin_lists(ctx, c, lo);
    if (st != INFL_OK) goto done;
    /* stack simulation per task (index ntasks: the serial top) in processing order */
    {
        int64_t *top = INFL__NEW(ctx, int64_t, (size_t)c->ntasks + 1);
        int32_t q;
        if (!top) { st = infl__no_memory(ctx, "cholesky plan"); goto done; }
        for (q = 0; q < ns; q++) {
            int32_t t, k, p;
            int64_t pu, base;
            s = c->order[q];
            t = c->task_of[s] < 0 ? c->ntasks : c->task_of[s];
            p = c->super_parent[s];
            for (k = c->begin_ptr[s]; k < c->begin_ptr[s + 1]; k++) { /* eager ancestors start here */
                int32_t e = c->begin_list[k];
                c->uoffset[e] = c->utemp[e] = top[t];
                top[t] += infl__chol_update_entries(c, e);
                if (top[t] > c->stack_size[t]) c->stack_size[t] = top[t];
            }
            pu = infl__chol_update_entries(c, s);
            if (c->eager[s]) { /* U_s is in place, the children have added to it */
                if (p >= 0 && c->eager[p]) top[t] = c->uoffset[s];
                continue;
            }
            base = top[t];
            for (k = c->child_ptr[s]; k < c->child_ptr[s + 1]; k++) {
                int32_t ch = c->child_list[k];
                int32_t tc = c->task_of[ch] < 0 ? c->ntasks : c->task_of[ch];
                if (tc == t && c->uoffset[ch] < base) base = c->uoffset[ch];
            }
            if (top[t] + pu > c->stack_size[t]) c->stack_size[t] = top[t] + pu;
            c->utemp[s] = top[t];   /* where U_s is computed */
            if (p >= 0 && c->eager[p]) { /* handed to the parent at once */
                c->uoffset[s] = c->utemp[s];
                top[t] = base;
            } else {
                c->uoffset[s] = base; /* where it waits after the move down */
                top[t] = base + pu;
            }
        }
        infl__free(ctx, top);
    }
    c->stats.update_stack_entries = 0;
    for (s = 0; s <= c->ntasks; s++) c->stats.update_stack_entries += c->stack_size[s];
done:
    infl__free(ctx, work);
    infl__free(ctx, cand);
    infl__free(ctx, lo);
    return st;
}

