/* linalg — nested dissection ordering. The graph is first compressed
   (vertices with identical closed neighbourhoods, e.g. the 3 unknowns of a
   mesh vertex, become one weighted vertex). Then recursively: a multilevel
   bisection (heavy-edge matching down to ~100 vertices, greedy graph growing
   with several tries on the coarsest graph, Fiduccia–Mattheyses refinement of
   the edge cut on every level), a vertex separator from the cut edges as a
   minimum vertex cover of the bipartite boundary graph (König) improved by
   node-separator FM refinement, the two sides
   ordered first and the separator last. Leaves (<= 120 vertices) are ordered
   by minimum degree (AMD). Method as in Karypis & Kumar, SIAM J. Sci. Comput.
   20(1), 1998. */
#include "sparse.h"
#include <stdlib.h>
#include <string.h>

#ifndef INFL__ND_LEAF
#define INFL__ND_LEAF 120
#endif
#define INFL__ND_COARSEST 100
#ifndef INFL__ND_SEPS
#define INFL__ND_SEPS 2
#endif
#define INFL__ND_SEPS_MIN 1000
#ifndef INFL__ND_SEPS_TOP /* tries on the subgraphs above 1/16 of the graph */
#define INFL__ND_SEPS_TOP 8
#endif
#ifndef INFL__ND_SEPS_FRACTION
#define INFL__ND_SEPS_FRACTION 16
#endif
#ifndef INFL__ND_TRIES
#define INFL__ND_TRIES 10
#endif
#ifndef INFL__ND_FM_PASSES
#define INFL__ND_FM_PASSES 3
#endif
#define INFL__ND_FM_STALL 80
/* subgraphs of at least this many (compressed) vertices order their two sides as parallel tasks */
#ifndef INFL__ND_PARALLEL_MIN
#define INFL__ND_PARALLEL_MIN 4096
#endif
/* ... as tasks only in the first levels (each task's marks are a top-size array) */
#define INFL__ND_PARALLEL_DEPTH 3
#ifndef INFL__ND_IMBALANCE
#define INFL__ND_IMBALANCE 0.2
#endif

typedef struct infl__ndg {
    int32_t n;
    int64_t *xadj;
    int32_t *adj, *ewgt, *vwgt;
    int64_t total_w;
} infl__ndg;

typedef struct infl__nd {
    infl_ctx *ctx;
    infl__rng rng;
    int failed;              /* out of memory */
    const infl__ndg *top;    /* the compressed graph (labels are its vertices) */
    int32_t *gmark;          /* top->n entries, -1 between uses */
} infl__nd;

/* A graph is one allocation (xadj, adj, ewgt, vwgt in a row): a large one is
   then given back to the system when freed instead of staying in the heap. */
static void infl__ndg_free(infl_ctx *ctx, infl__ndg *g) {
    infl__free(ctx, g->xadj);
    memset(g, 0, sizeof *g);
}

static int infl__ndg_alloc(infl_ctx *ctx, infl__ndg *g, int32_t n, int64_t nnz) {
    size_t ne = (size_t)(nnz > 0 ? nnz : 1), nv = (size_t)(n > 0 ? n : 1);
    char *block;
    memset(g, 0, sizeof *g);
    g->n = n;
    block = (char *)infl__alloc(ctx, sizeof(int64_t) * ((size_t)n + 1) + sizeof(int32_t) * (2 * ne + nv));
    if (!block) return 0;
    g->xadj = (int64_t *)block;
    memset(g->xadj, 0, sizeof(int64_t) * ((size_t)n + 1));
    g->adj = (int32_t *)(block + sizeof(int64_t) * ((size_t)n + 1));
    g->ewgt = g->adj + ne;
    g->vwgt = g->ewgt + ne;
    return 1;
}

/* Give back the unused edge capacity of a graph filled with nnz edges. */
static void infl__ndg_shrink(infl_ctx *ctx, infl__ndg *g, int64_t cap, int64_t nnz) {
    size_t ne = (size_t)(nnz > 0 ? nnz : 1), nv = (size_t)(g->n > 0 ? g->n : 1), head = sizeof(int64_t) * ((size_t)g->n + 1);
    char *block;
    if (nnz >= cap) return;
    memmove(g->adj + ne, g->ewgt, sizeof(int32_t) * ne);
    memmove(g->adj + 2 * ne, g->vwgt, sizeof(int32_t) * nv);
    block = (char *)infl__realloc(ctx, g->xadj, head + sizeof(int32_t) * (2 * ne + nv));
    if (!block) block = (char *)g->xadj; /* keeping the larger block is fine */
    g->xadj = (int64_t *)block;
    g->adj = (int32_t *)(block + head);
    g->ewgt = g->adj + ne;
    g->vwgt = g->ewgt + ne;
}

/* ---- a max-heap of vertices keyed by gain (FM) */
typedef struct infl__ndheap {
    int32_t *heap, *pos;
    int64_t *key;
    int32_t size;
} infl__ndheap;

static void infl__ndheap_swap(infl__ndheap *h, int32_t a, int32_t b) {
    int32_t va = h->heap[a], vb = h->heap[b];
    h->heap[a] = vb;
    h->heap[b] = va;
    h->pos[vb] = a;
    h->pos[va] = b;
}
static void infl__ndheap_up(infl__ndheap *h, int32_t i) {
    while (i > 0) {
        int32_t p = (i - 1) / 2;
        if (h->key[h->heap[p]] >= h->key[h->heap[i]]) break;
        infl__ndheap_swap(h, p, i);
        i = p;
    }
}
static void infl__ndheap_down(infl__ndheap *h, int32_t i) {
    for (;;) {
        int32_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < h->size && h->key[h->heap[l]] > h->key[h->heap[m]]) m = l;
        if (r < h->size && h->key[h->heap[r]] > h->key[h->heap[m]]) m = r;
        if (m == i) break;
        infl__ndheap_swap(h, m, i);
        i = m;
    }
}
static void infl__ndheap_set(infl__ndheap *h, int32_t v, int64_t key) {
    if (h->pos[v] < 0) {
        h->key[v] = key;
        h->heap[h->size] = v;
        h->pos[v] = h->size++;
        infl__ndheap_up(h, h->pos[v]);
    } else {
        int64_t old = h->key[v];
        h->key[v] = key;
        if (key > old) infl__ndheap_up(h, h->pos[v]);
        else infl__ndheap_down(h, h->pos[v]);
    }
}
static void infl__ndheap_remove(infl__ndheap *h, int32_t v) {
    int32_t i = h->pos[v], last;
    if (i < 0) return;
    last = h->heap[--h->size];
    h->pos[v] = -1;
    if (i < h->size) {
        int64_t kl = h->key[last], kv = h->key[v];
        h->heap[i] = last;
        h->pos[last] = i;
        if (kl > kv) infl__ndheap_up(h, i);
        else infl__ndheap_down(h, i);
    }
}

/* ---- FM refinement of a 2-way edge partition under a balance limit */
static void infl__nd_fm(infl__nd *nd, const infl__ndg *g, int32_t *part) {
    infl_ctx *ctx = nd->ctx;
    int32_t n = g->n, v, pass;
    /* every array is initialised per pass: no zeroing */
    int64_t *gain = (int64_t *)infl__alloc(ctx, sizeof(int64_t) * ((size_t)n + 1)), w[2] = {0, 0}, maxw, cut = 0;
    int32_t *moves = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * ((size_t)n + 1));
    char *locked = (char *)infl__alloc(ctx, (size_t)n + 1);
    infl__ndheap h;
    h.heap = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * ((size_t)n + 1));
    h.pos = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * ((size_t)n + 1));
    h.key = (int64_t *)infl__alloc(ctx, sizeof(int64_t) * ((size_t)n + 1));
    h.size = 0;
    if (!gain || !moves || !locked || !h.heap || !h.pos || !h.key) {
        nd->failed = 1;
        goto done;
    }
    for (v = 0; v < n; v++) w[part[v]] += g->vwgt[v];
    maxw = (int64_t)((1.0 + INFL__ND_IMBALANCE) * (double)g->total_w / 2.0) + 1;
    {
        int32_t vmax = 0;
        for (v = 0; v < n; v++)
            if (g->vwgt[v] > vmax) vmax = g->vwgt[v];
        if (maxw < (g->total_w + 1) / 2 + vmax) maxw = (g->total_w + 1) / 2 + vmax;
    }
    for (pass = 0; pass < INFL__ND_FM_PASSES; pass++) {
        int64_t best_cut, cur;
        int32_t nmoves = 0, best_n = 0, since = 0;
        cut = 0;
        h.size = 0;
        for (v = 0; v < n; v++) {
            int64_t p, id = 0, ed = 0;
            for (p = g->xadj[v]; p < g->xadj[v + 1]; p++) {
                if (part[g->adj[p]] == part[v]) id += g->ewgt[p];
                else ed += g->ewgt[p];
            }
            gain[v] = ed - id;
            cut += ed;
            locked[v] = 0;
            h.pos[v] = -1;
        }
        cut /= 2;
        for (v = 0; v < n; v++) {
                int64_t p;
                int boundary = 0;
                for (p = g->xadj[v]; p < g->xadj[v + 1] && !boundary; p++) boundary = part[g->adj[p]] != part[v];
                if (boundary) infl__ndheap_set(&h, v, gain[v]);
        }
        best_cut = cur = cut;
        while (h.size > 0 && since < INFL__ND_FM_STALL) {
            int32_t u = h.heap[0], from = part[u], to = 1 - from;
            int64_t p;
            infl__ndheap_remove(&h, u);
            locked[u] = 1;
            if (w[to] + g->vwgt[u] > maxw) continue;
            part[u] = to;
            w[from] -= g->vwgt[u];
            w[to] += g->vwgt[u];
            cur -= gain[u];
            moves[nmoves++] = u;
            gain[u] = -gain[u];
            for (p = g->xadj[u]; p < g->xadj[u + 1]; p++) {
                int32_t x = g->adj[p];
                int64_t ew = g->ewgt[p];
                gain[x] += (part[x] == to) ? -2 * ew : 2 * ew;
                if (!locked[x]) infl__ndheap_set(&h, x, gain[x]);
            }
            if (cur < best_cut) {
                best_cut = cur;
                best_n = nmoves;
                since = 0;
            } else since++;
        }
        /* roll back to the best prefix */
        while (nmoves > best_n) {
            int32_t u = moves[--nmoves], from = part[u];
            part[u] = 1 - from;
            w[from] -= g->vwgt[u];
            w[1 - from] += g->vwgt[u];
        }
        if (best_cut >= cut) break;
    }
done:
    infl__free(ctx, gain);
    infl__free(ctx, moves);
    infl__free(ctx, locked);
    infl__free(ctx, h.heap);
    infl__free(ctx, h.pos);
    infl__free(ctx, h.key);
}

static int64_t infl__nd_cut(const infl__ndg *g, const int32_t *part) {
    int64_t cut = 0, p;
    int32_t v;
    for (v = 0; v < g->n; v++)
        for (p = g->xadj[v]; p < g->xadj[v + 1]; p++)
            if (part[g->adj[p]] != part[v]) cut += g->ewgt[p];
    return cut / 2;
}

/* greedy graph growing from a random seed (BFS), continuing in other
   components when one runs out, until half of the weight is in part 0 */
static void infl__nd_grow(infl__nd *nd, const infl__ndg *g, int32_t *part, int32_t *queue) {
    int32_t n = g->n, head = 0, tail = 0, v, next_seed = 0;
    int64_t w0 = 0, half = g->total_w / 2;
    for (v = 0; v < n; v++) part[v] = 1;
    v = (int32_t)(infl__rng_next(&nd->rng) % (uint64_t)n);
    part[v] = 0;
    queue[tail++] = v;
    w0 = g->vwgt[v];
    while (w0 < half) {
        int64_t p;
        if (head == tail) {
            while (next_seed < n && part[next_seed] == 0) next_seed++;
            if (next_seed >= n) break;
            part[next_seed] = 0;
            w0 += g->vwgt[next_seed];
            queue[tail++] = next_seed;
            continue;
        }
        v = queue[head++];
        for (p = g->xadj[v]; p < g->xadj[v + 1] && w0 < half; p++) {
            int32_t u = g->adj[p];
            if (part[u] == 0) continue;
            part[u] = 0;
            w0 += g->vwgt[u];
            queue[tail++] = u;
        }
    }
}

/* one level of heavy-edge matching; returns the coarse graph and cmap */
static int infl__nd_coarsen(infl__nd *nd, const infl__ndg *g, infl__ndg *cg, int32_t *cmap) {
    infl_ctx *ctx = nd->ctx;
    int32_t n = g->n, i, v, nc = 0;
    int32_t *match = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    int32_t *order = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    int32_t *mark = NULL, *first = NULL;
    int64_t maxvw = 1 + (int64_t)(1.5 * (double)g->total_w / INFL__ND_COARSEST), p, cnnz = 0;
    int ok = 0;
    if (!match || !order) goto done;
    for (i = 0; i < n; i++) {
        match[i] = -1;
        order[i] = i;
    }
    for (i = n - 1; i > 0; i--) {
        int32_t r = (int32_t)(infl__rng_next(&nd->rng) % (uint64_t)(i + 1)), t = order[i];
        order[i] = order[r];
        order[r] = t;
    }
    for (i = 0; i < n; i++) {
        int32_t best = -1, bw = -1;
        v = order[i];
        if (match[v] >= 0) continue;
        for (p = g->xadj[v]; p < g->xadj[v + 1]; p++) {
            int32_t u = g->adj[p];
            if (match[u] >= 0 || u == v) continue;
            if ((int64_t)g->vwgt[u] + g->vwgt[v] > maxvw) continue;
            if (g->ewgt[p] > bw) {
                bw = g->ewgt[p];
                best = u;
            }
        }
        if (best < 0) best = v;
        match[v] = best;
        match[best] = v;
        cmap[v] = cmap[best] = nc++;
    }
    if (!infl__ndg_alloc(ctx, cg, nc, g->xadj[n])) goto done;
    mark = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nc > 0 ? nc : 1));
    first = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nc > 0 ? nc : 1));
    if (!mark || !first) goto done;
    for (i = 0; i < nc; i++) mark[i] = -1;
    /* coarse vertices in the order of their first fine vertex */
    for (v = 0; v < n; v++) /* representative: the smaller index of the pair */
        if (match[v] >= v) first[cmap[v]] = v;
    cg->total_w = g->total_w;
    for (i = 0; i < nc; i++) {
        int32_t a = first[i], b = match[a], k;
        int64_t start = cnnz;
        cg->xadj[i] = cnnz;
        cg->vwgt[i] = g->vwgt[a] + (b != a ? g->vwgt[b] : 0);
        for (k = 0; k < (b != a ? 2 : 1); k++) {
            int32_t x = k == 0 ? a : b;
            for (p = g->xadj[x]; p < g->xadj[x + 1]; p++) {
                int32_t cu = cmap[g->adj[p]];
                if (cu == i) continue;
                if (mark[cu] >= start) cg->ewgt[mark[cu]] += g->ewgt[p];
                else {
                    mark[cu] = (int32_t)cnnz;
                    cg->adj[cnnz] = cu;
                    cg->ewgt[cnnz] = g->ewgt[p];
                    cnnz++;
                }
            }
        }
    }
    cg->xadj[nc] = cnnz;
    infl__ndg_shrink(ctx, cg, g->xadj[n], cnnz);
    ok = 1;
done:
    infl__free(ctx, match);
    infl__free(ctx, order);
    infl__free(ctx, mark);
    infl__free(ctx, first);
    if (!ok) {
        infl__ndg_free(ctx, cg);
        nd->failed = 1;
    }
    return ok;
}

/* multilevel bisection: part[v] in {0, 1} */
static void infl__nd_bisect(infl__nd *nd, const infl__ndg *g, int32_t *part) {
    infl_ctx *ctx = nd->ctx;
    infl__ndg levels[40];
    int32_t *cmaps[40];
    int nl = 0, l, t;
    const infl__ndg *cur = g;
    while (cur->n > INFL__ND_COARSEST && nl < 40) {
        cmaps[nl] = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)cur->n);
        if (!cmaps[nl] || !infl__nd_coarsen(nd, cur, &levels[nl], cmaps[nl])) {
            infl__free(ctx, cmaps[nl]);
            nd->failed = 1;
            break;
        }
        if (levels[nl].n > 0.9 * cur->n) { /* no longer shrinking */
            infl__ndg_free(ctx, &levels[nl]);
            infl__free(ctx, cmaps[nl]);
            break;
        }
        cur = &levels[nl];
        nl++;
    }
    {
        int32_t *best = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)cur->n + 1);
        int32_t *trial = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)cur->n + 1);
        int32_t *queue = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)cur->n + 1);
        int64_t best_cut = -1;
        int32_t *cpart;
        if (!best || !trial || !queue) {
            nd->failed = 1;
            infl__free(ctx, best);
            infl__free(ctx, trial);
            infl__free(ctx, queue);
            for (l = 0; l < nl; l++) {
                infl__ndg_free(ctx, &levels[l]);
                infl__free(ctx, cmaps[l]);
            }
            return;
        }
        for (t = 0; t < INFL__ND_TRIES; t++) {
            int64_t c;
            infl__nd_grow(nd, cur, trial, queue);
            infl__nd_fm(nd, cur, trial);
            c = infl__nd_cut(cur, trial);
            if (best_cut < 0 || c < best_cut) {
                best_cut = c;
                memcpy(best, trial, sizeof(int32_t) * (size_t)cur->n);
            }
        }
        infl__free(ctx, trial);
        infl__free(ctx, queue);
        cpart = best;
        /* project and refine back to the finest level */
        for (l = nl - 1; l >= 0; l--) {
            const infl__ndg *fine = l == 0 ? g : &levels[l - 1];
            int32_t *fpart = l == 0 ? part : (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)fine->n + 1);
            int32_t v;
            if (!fpart) {
                nd->failed = 1;
                break;
            }
            for (v = 0; v < fine->n; v++) fpart[v] = cpart[cmaps[l][v]];
            infl__free(ctx, cpart);
            cpart = fpart;
            infl__nd_fm(nd, fine, cpart);
            infl__ndg_free(ctx, &levels[l]);
            infl__free(ctx, cmaps[l]);
            if (l == 0) cpart = NULL;
        }
        if (nl == 0) {
            memcpy(part, cpart, sizeof(int32_t) * (size_t)g->n);
            infl__free(ctx, cpart);
        } else if (cpart && cpart != part) infl__free(ctx, cpart);
        for (; l >= 0; l--) { /* after a failure */
            infl__ndg_free(ctx, &levels[l]);
            infl__free(ctx, cmaps[l]);
        }
    }
}

/* vertex separator from the edge partition: minimum vertex cover of the cut
   edges (bipartite), by augmenting paths and König's theorem; part[v] = 2 */
static int infl__nd_augment(const infl__ndg *g, const int32_t *part, int32_t v, int32_t *mate, int32_t *seen,
                            int32_t stamp) {
    int64_t p;
    for (p = g->xadj[v]; p < g->xadj[v + 1]; p++) {
        int32_t u = g->adj[p];
        if (part[u] != 1 || seen[u] == stamp) continue;
        seen[u] = stamp;
        if (mate[u] < 0 || infl__nd_augment(g, part, mate[u], mate, seen, stamp)) {
            mate[u] = v;
            mate[v] = u;
            return 1;
        }
    }
    return 0;
}

static void infl__nd_separator(infl__nd *nd, const infl__ndg *g, int32_t *part) {
    infl_ctx *ctx = nd->ctx;
    int32_t n = g->n, v, stamp = 0, head = 0, tail = 0;
    int32_t *mate = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n + 1);
    int32_t *seen = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n + 1);
    int32_t *queue = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n + 1);
    char *z = INFL__NEW(ctx, char, (size_t)n + 1), *bnd = INFL__NEW(ctx, char, (size_t)n + 1);
    if (!mate || !seen || !queue || !z || !bnd) {
        nd->failed = 1;
        goto done;
    }
    for (v = 0; v < n; v++) {
        int64_t p;
        mate[v] = -1;
        seen[v] = 0;
        for (p = g->xadj[v]; p < g->xadj[v + 1]; p++)
            if (part[g->adj[p]] != part[v]) bnd[v] = 1;
    }
    for (v = 0; v < n; v++)
        if (part[v] == 0 && bnd[v]) infl__nd_augment(g, part, v, mate, seen, ++stamp);
    /* alternating BFS from the unmatched boundary vertices of side 0 */
    for (v = 0; v < n; v++)
        if (part[v] == 0 && bnd[v] && mate[v] < 0) {
            z[v] = 1;
            queue[tail++] = v;
        }
    while (head < tail) {
        int32_t x = queue[head++];
        int64_t p;
        if (part[x] == 0) {
            for (p = g->xadj[x]; p < g->xadj[x + 1]; p++) {
                int32_t u = g->adj[p];
                if (part[u] == 1 && !z[u] && mate[x] != u) {
                    z[u] = 1;
                    queue[tail++] = u;
                }
            }
        } else if (mate[x] >= 0 && !z[mate[x]]) {
            z[mate[x]] = 1;
            queue[tail++] = mate[x];
        }
    }
    /* cover = (boundary side 0 not in Z) + (boundary side 1 in Z) */
    for (v = 0; v < n; v++) {
        if (!bnd[v]) continue;
        if ((part[v] == 0 && !z[v]) || (part[v] == 1 && z[v])) seen[v] = -1;
    }
    for (v = 0; v < n; v++)
        if (seen[v] == -1) part[v] = 2;
done:
    infl__free(ctx, mate);
    infl__free(ctx, seen);
    infl__free(ctx, queue);
    infl__free(ctx, z);
    infl__free(ctx, bnd);
}

/* Node-separator FM refinement (part 2 = separator): moving separator vertex v
   to side s pulls its neighbours on the other side into the separator; the
   gain is w(v) - w(pulled). Best prefix of each pass is kept; balance holds. */
static int64_t infl__nd_node_gain(const infl__ndg *g, const int32_t *part, int32_t v, int32_t s) {
    int64_t p, gsum = g->vwgt[v];
    for (p = g->xadj[v]; p < g->xadj[v + 1]; p++)
        if (part[g->adj[p]] == 1 - s) gsum -= g->vwgt[g->adj[p]];
    return gsum;
}

static void infl__nd_node_fm(infl__nd *nd, const infl__ndg *g, int32_t *part) {
    infl_ctx *ctx = nd->ctx;
    int32_t n = g->n, v, pass, s;
    int64_t pw[3] = {0, 0, 0}, maxw;
    infl__ndheap h[2];
    int64_t log_cap = 4 * (int64_t)n + 16;
    int32_t *log = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)log_cap);
    char *locked = (char *)infl__alloc(ctx, (size_t)n + 1); /* set per pass */
    for (s = 0; s < 2; s++) {
        h[s].heap = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n + 1);
        h[s].pos = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n + 1);
        h[s].key = (int64_t *)infl__alloc(ctx, sizeof(int64_t) * (size_t)n + 1);
        h[s].size = 0;
    }
    if (!log || !locked || !h[0].heap || !h[0].pos || !h[0].key || !h[1].heap || !h[1].pos || !h[1].key) {
        nd->failed = 1;
        goto done;
    }
    for (v = 0; v < n; v++) pw[part[v]] += g->vwgt[v];
    maxw = (int64_t)((1.0 + INFL__ND_IMBALANCE) * (double)g->total_w / 2.0) + 1;
    for (pass = 0; pass < 4; pass++) {
        int64_t best = pw[2], best_imb, cur_imb;
        int32_t nlog = 0, best_log = 0, since = 0;
        for (v = 0; v < n; v++) {
            locked[v] = 0;
            h[0].pos[v] = h[1].pos[v] = -1;
        }
        h[0].size = h[1].size = 0;
        for (v = 0; v < n; v++)
            if (part[v] == 2)
                for (s = 0; s < 2; s++) infl__ndheap_set(&h[s], v, infl__nd_node_gain(g, part, v, s));
        best_imb = pw[0] > pw[1] ? pw[0] - pw[1] : pw[1] - pw[0];
        while ((h[0].size > 0 || h[1].size > 0) && since < INFL__ND_FM_STALL) {
            int32_t pick = -1, side = -1, q, x;
            int64_t p;
            /* the better valid top of the two heaps */
            for (s = 0; s < 2; s++) {
                while (h[s].size > 0) {
                    int32_t t = h[s].heap[0];
                    int64_t gain = h[s].key[t];
                    if (pw[s] + g->vwgt[t] <= maxw) {
                        if (pick < 0 || gain > h[side].key[pick] ||
                            (gain == h[side].key[pick] && pw[s] < pw[side])) {
                            pick = t;
                            side = s;
                        }
                        break;
                    }
                    infl__ndheap_remove(&h[s], t);
                }
            }
            if (pick < 0) break;
            if (nlog + 2 + (g->xadj[pick + 1] - g->xadj[pick]) > log_cap) break; /* move log full */
            /* apply: pick -> side, its neighbours on the other side -> separator */
            infl__ndheap_remove(&h[0], pick);
            infl__ndheap_remove(&h[1], pick);
            locked[pick] = 1;
            part[pick] = side;
            pw[2] -= g->vwgt[pick];
            pw[side] += g->vwgt[pick];
            log[nlog++] = pick;
            q = nlog++; /* slot for the count of pulled vertices */
            log[q] = 0;
            for (p = g->xadj[pick]; p < g->xadj[pick + 1]; p++) {
                x = g->adj[p];
                if (part[x] != 1 - side) continue;
                part[x] = 2;
                pw[1 - side] -= g->vwgt[x];
                pw[2] += g->vwgt[x];
                log[nlog++] = x;
                log[q]++;
            }
            /* gains of separator vertices near the change */
            for (p = g->xadj[pick]; p < g->xadj[pick + 1]; p++) {
                int64_t p2;
                x = g->adj[p];
                if (part[x] == 2 && !locked[x])
                    for (s = 0; s < 2; s++) infl__ndheap_set(&h[s], x, infl__nd_node_gain(g, part, x, s));
                if (part[x] != 2) continue;
                for (p2 = g->xadj[x]; p2 < g->xadj[x + 1]; p2++) {
                    int32_t y = g->adj[p2];
                    if (part[y] == 2 && !locked[y])
                        for (s = 0; s < 2; s++) infl__ndheap_set(&h[s], y, infl__nd_node_gain(g, part, y, s));
                }
            }
            cur_imb = pw[0] > pw[1] ? pw[0] - pw[1] : pw[1] - pw[0];
            if (pw[2] < best || (pw[2] == best && cur_imb < best_imb)) {
                best = pw[2];
                best_imb = cur_imb;
                best_log = nlog;
                since = 0;
            } else since++;
        }
        /* roll back to the best prefix (log entries: v, count, pulled...) */
        {
            int32_t *starts = h[0].heap; /* reuse as a stack of move starts */
            int32_t nm = 0, i2 = 0;
            while (i2 < nlog) {
                starts[nm++] = i2;
                i2 += 2 + log[i2 + 1];
            }
            while (nm > 0 && starts[nm - 1] >= best_log) {
                int32_t st0 = starts[--nm], mv = log[st0], c = log[st0 + 1], k2, sd = part[mv];
                for (k2 = 0; k2 < c; k2++) {
                    int32_t u = log[st0 + 2 + k2];
                    part[u] = 1 - sd;
                    pw[2] -= g->vwgt[u];
                    pw[1 - sd] += g->vwgt[u];
                }
                part[mv] = 2;
                pw[sd] -= g->vwgt[mv];
                pw[2] += g->vwgt[mv];
            }
        }
        if (best_log == 0) break;
    }
done:
    infl__free(ctx, log);
    infl__free(ctx, locked);
    for (s = 0; s < 2; s++) {
        infl__free(ctx, h[s].heap);
        infl__free(ctx, h[s].pos);
        infl__free(ctx, h[s].key);
    }
}

/* induced subgraph of the vertices with part[v] == side; map[v] = local id */
static int infl__nd_subgraph(infl_ctx *ctx, const infl__ndg *g, const int32_t *part, int32_t side, int32_t *map,
                             const int32_t *label, infl__ndg *sg, int32_t **sub_label) {
    int32_t n = g->n, v, ns = 0;
    int64_t p, nnz = 0;
    for (v = 0; v < n; v++)
        if (part[v] == side) {
            map[v] = ns++;
            for (p = g->xadj[v]; p < g->xadj[v + 1]; p++)
                if (part[g->adj[p]] == side) nnz++;
        }
    if (!infl__ndg_alloc(ctx, sg, ns, nnz)) return 0;
    *sub_label = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(ns > 0 ? ns : 1));
    if (!*sub_label) {
        infl__ndg_free(ctx, sg);
        return 0;
    }
    nnz = 0;
    sg->total_w = 0;
    for (v = 0; v < n; v++) {
        int32_t lv;
        if (part[v] != side) continue;
        lv = map[v];
        sg->xadj[lv] = nnz;
        sg->vwgt[lv] = g->vwgt[v];
        sg->total_w += g->vwgt[v];
        (*sub_label)[lv] = label[v];
        for (p = g->xadj[v]; p < g->xadj[v + 1]; p++) {
            int32_t u = g->adj[p];
            if (part[u] != side) continue;
            sg->adj[nnz] = map[u];
            sg->ewgt[nnz] = g->ewgt[p];
            nnz++;
        }
    }
    sg->xadj[ns] = nnz;
    return 1;
}

/* Leaf: constrained minimum degree on the leaf plus its halo (the neighbours
   outside the leaf, all in separators ordered later), so that the degrees see
   the separator connections; the halo itself is not ordered here. */
static void infl__nd_leaf(infl__nd *nd, const infl__ndg *g, const int32_t *label, int32_t *out) {
    infl_ctx *ctx = nd->ctx;
    const infl__ndg *top = nd->top;
    int32_t nl = g->n, nh = 0, i, cnt = 0, *gm = nd->gmark;
    int64_t p, nnz = 0, halo_edges = 0;
    int32_t *halo_list = NULL, *perm = NULL, *w = NULL, *fill = NULL;
    char *flag = NULL;
    infl__graph lg;
    memset(&lg, 0, sizeof lg);
    for (i = 0; i < nl; i++) gm[label[i]] = i;
    for (i = 0; i < nl; i++) {
        int32_t v = label[i];
        for (p = top->xadj[v]; p < top->xadj[v + 1]; p++)
            if (gm[top->adj[p]] < 0) {
                gm[top->adj[p]] = nl + nh;
                nh++;
            }
        nnz += top->xadj[v + 1] - top->xadj[v];
    }
    halo_list = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nh + 1));
    perm = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nl + nh + 1));
    w = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nl + nh + 1));
    flag = INFL__NEW(ctx, char, (size_t)(nl + nh + 1));
    lg.xadj = INFL__NEW(ctx, int64_t, (size_t)(nl + nh + 2));
    fill = INFL__NEW(ctx, int32_t, (size_t)(nl + nh + 1));
    if (!halo_list || !perm || !w || !flag || !lg.xadj || !fill) goto oom;
    for (i = 0; i < nl; i++) {
        int32_t v = label[i];
        w[i] = top->vwgt[v];
        for (p = top->xadj[v]; p < top->xadj[v + 1]; p++) {
            int32_t u = gm[top->adj[p]];
            if (u >= nl) {
                halo_list[u - nl] = top->adj[p];
                fill[u]++;
                halo_edges++;
            }
        }
    }
    for (i = 0; i < nh; i++) {
        w[nl + i] = top->vwgt[halo_list[i]];
        flag[nl + i] = 1;
    }
    /* leaf rows: their whole adjacency; halo rows: the leaf vertices they touch */
    lg.n = nl + nh;
    for (i = 0; i < nl; i++) lg.xadj[i + 1] = lg.xadj[i] + (top->xadj[label[i] + 1] - top->xadj[label[i]]);
    for (i = nl; i < nl + nh; i++) lg.xadj[i + 1] = lg.xadj[i] + fill[i];
    lg.adj = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nnz + halo_edges + 1));
    if (!lg.adj) goto oom;
    for (i = nl; i < nl + nh; i++) fill[i] = (int32_t)lg.xadj[i];
    for (i = 0; i < nl; i++) {
        int32_t v = label[i];
        int64_t q = lg.xadj[i];
        for (p = top->xadj[v]; p < top->xadj[v + 1]; p++) {
            int32_t u = gm[top->adj[p]];
            lg.adj[q++] = u;
            if (u >= nl) lg.adj[fill[u]++] = i;
        }
    }
    if (infl__order_amd_ex(ctx, &lg, w, flag, perm, &cnt) != INFL_OK || cnt != nl) goto oom;
    for (i = 0; i < nl; i++) out[i] = label[perm[i]];
    goto done;
oom:
    nd->failed = 1;
    for (i = 0; i < nl; i++) out[i] = label[i];
done:
    for (i = 0; i < nl; i++) gm[label[i]] = -1;
    if (halo_list)
        for (i = 0; i < nh; i++) gm[halo_list[i]] = -1;
    else { /* halo_list missing: clear by scanning the adjacency */
        for (i = 0; i < nl; i++)
            for (p = top->xadj[label[i]]; p < top->xadj[label[i] + 1]; p++) gm[top->adj[p]] = -1;
    }
    infl__free(ctx, halo_list);
    infl__free(ctx, perm);
    infl__free(ctx, w);
    infl__free(ctx, flag);
    infl__free(ctx, fill);
    infl__free(ctx, lg.xadj);
    infl__free(ctx, lg.adj);
}

/* free a recursion graph unless it is the shared top graph */
static void infl__nd_release(infl__nd *nd, infl__ndg *g) {
    if (g != nd->top) infl__ndg_free(nd->ctx, g);
}

/* one separator try: bisection, vertex separator, node FM; its weight */
typedef struct infl__nd_try {
    infl__nd nd;
    const infl__ndg *g;
    int32_t *part;
    int64_t weight;
} infl__nd_try;

static void infl__nd_try_task(void *user, int64_t index, int worker) {
    infl__nd_try *tr = (infl__nd_try *)user + index;
    (void)worker;
    infl__nd_bisect(&tr->nd, tr->g, tr->part);
    if (!tr->nd.failed) infl__nd_separator(&tr->nd, tr->g, tr->part);
    if (!tr->nd.failed) infl__nd_node_fm(&tr->nd, tr->g, tr->part);
    tr->weight = 0;
    if (tr->nd.failed) return;
    for (int32_t v = 0; v < tr->g->n; v++)
        if (tr->part[v] == 2) tr->weight += tr->g->vwgt[v];
}

static void infl__nd_rec(infl__nd *nd, infl__ndg *g, int32_t *label, int32_t *out, int depth);

/* one side of a large dissection, ordered as a task */
typedef struct infl__nd_branch {
    infl__nd nd;
    infl__ndg g;
    int32_t *label, *out;
    int depth;
} infl__nd_branch;

static void infl__nd_branch_task(void *user, int64_t index, int worker) {
    infl__nd_branch *b = (infl__nd_branch *)user + index;
    (void)worker;
    infl__nd_rec(&b->nd, &b->g, b->label, b->out, b->depth);
}

/* order g (takes ownership of g and label) into out[0 .. g->n) */
static void infl__nd_rec(infl__nd *nd, infl__ndg *g, int32_t *label, int32_t *out, int depth) {
    infl_ctx *ctx = nd->ctx;
    int32_t *part = NULL, *map = NULL, n = g->n, v, cnt[3] = {0, 0, 0};
    infl__ndg sub[2];
    int32_t *sub_label[2] = {NULL, NULL};
    if (nd->failed || n <= INFL__ND_LEAF || depth > 60) {
        if (!nd->failed) infl__nd_leaf(nd, g, label, out);
        else
            for (v = 0; v < n; v++) out[v] = label[v];
        infl__nd_release(nd, g);
        infl__free(ctx, label);
        return;
    }
    part = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    map = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    if (!part || !map) {
        nd->failed = 1;
        goto fallback;
    }
    {
        /* INFL__ND_SEPS tries on large graphs, run as parallel tasks, each with its own
           random stream drawn from nd's in order: keep the lightest separator (the
           first of equal ones), the same on any thread count */
        int tries = (int64_t)n * INFL__ND_SEPS_FRACTION > nd->top->n && n > INFL__ND_SEPS_MIN ? INFL__ND_SEPS_TOP
                    : n > INFL__ND_SEPS_MIN ? INFL__ND_SEPS : 1, t;
        infl__nd_try tr[INFL__ND_SEPS_TOP > INFL__ND_SEPS ? INFL__ND_SEPS_TOP : INFL__ND_SEPS];
        int32_t *trials = tries > 1 ? (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n * (size_t)tries) : part;
        if (!trials) {
            nd->failed = 1;
            goto fallback;
        }
        for (t = 0; t < tries; t++) {
            tr[t].nd = *nd;
            if (tries > 1) infl__rng_seed(&tr[t].nd.rng, infl__rng_next(&nd->rng));
            tr[t].g = g;
            tr[t].part = trials + (size_t)t * (size_t)(tries > 1 ? n : 0);
        }
        if (tries > 1) infl__parallel_tasks(ctx, tries, infl__nd_try_task, tr);
        else infl__nd_try_task(tr, 0, 0);
        if (tries == 1) nd->rng = tr[0].nd.rng;
        int best = -1;
        for (t = 0; t < tries; t++) {
            if (tr[t].nd.failed) nd->failed = 1;
            else if (best < 0 || tr[t].weight < tr[best].weight) best = t;
        }
        if (!nd->failed && tries > 1) memcpy(part, tr[best].part, sizeof(int32_t) * (size_t)n);
        if (trials != part) infl__free(ctx, trials);
        if (nd->failed) goto fallback;
    }
    for (v = 0; v < n; v++) cnt[part[v]]++;
    if (cnt[0] == 0 || cnt[1] == 0) goto fallback; /* no useful split */
    if (!infl__nd_subgraph(ctx, g, part, 0, map, label, &sub[0], &sub_label[0])) goto oom;
    if (!infl__nd_subgraph(ctx, g, part, 1, map, label, &sub[1], &sub_label[1])) {
        infl__ndg_free(ctx, &sub[0]);
        infl__free(ctx, sub_label[0]);
        goto oom;
    }
    {
        int32_t k = cnt[0] + cnt[1];
        for (v = 0; v < n; v++)
            if (part[v] == 2) out[k++] = label[v];
    }
    infl__free(ctx, part);
    infl__free(ctx, map);
    infl__nd_release(nd, g);
    infl__free(ctx, label);
    if (n >= INFL__ND_PARALLEL_MIN) {
        /* the two sides with their own random streams; near the top as parallel tasks (the
           second side with marks of its own), below that one after the other (the streams
           are drawn the same way, so the order does not depend on where the tasks run) */
        int par = depth < INFL__ND_PARALLEL_DEPTH;
        infl__nd_branch br[2];
        for (int b = 0; b < 2; b++) {
            br[b].nd = *nd;
            infl__rng_seed(&br[b].nd.rng, infl__rng_next(&nd->rng));
            br[b].g = sub[b];
            br[b].label = sub_label[b];
            br[b].out = out + (b ? cnt[0] : 0);
            br[b].depth = depth + 1;
        }
        int32_t *own = par ? (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)nd->top->n) : NULL;
        if (own) {
            for (v = 0; v < nd->top->n; v++) own[v] = -1;
            br[1].nd.gmark = own;
            infl__parallel_tasks(ctx, 2, infl__nd_branch_task, br);
        } else {
            infl__nd_branch_task(br, 0, 0);
            infl__nd_branch_task(br, 1, 0);
        }
        for (int b = 0; b < 2; b++)
            if (br[b].nd.failed) nd->failed = 1;
        infl__free(ctx, own);
        return;
    }
    infl__nd_rec(nd, &sub[0], sub_label[0], out, depth + 1);
    infl__nd_rec(nd, &sub[1], sub_label[1], out + cnt[0], depth + 1);
    return;
oom:
    nd->failed = 1;
fallback:
    infl__free(ctx, part);
    infl__free(ctx, map);
    if (!nd->failed) infl__nd_leaf(nd, g, label, out);
    else
        for (v = 0; v < n; v++) out[v] = label[v];
    infl__nd_release(nd, g);
    infl__free(ctx, label);
}

/* Compression: vertices with the same closed neighbourhood merge (hash, then
   exact comparison of the sorted lists). group[v] = compressed vertex. */
static int infl__cmp_i32_nd(const void *x, const void *y) {
    int32_t a = *(const int32_t *)x, b = *(const int32_t *)y;
    return (a > b) - (a < b);
}

static infl_status infl__order_nd_impl(infl_ctx *ctx, const infl__graph *g, infl__graph *owned, int32_t *perm) {
    int32_t n = g->n, v, nc = 0, i;
    int64_t p, nnz = g->xadj[n];
    int32_t *sorted = NULL, *group = NULL, *rep = NULL, *cperm = NULL, *label = NULL, *gstart = NULL, *members = NULL;
    uint64_t *hash = NULL;
    int32_t *bucket_head = NULL, *bucket_next = NULL;
    infl__ndg cg;
    infl__nd nd;
    infl_status st = INFL_OK;
    memset(&cg, 0, sizeof cg);
    if (n == 0) return INFL_OK;
    sorted = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)(nnz > 0 ? nnz : 1));
    group = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    rep = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    hash = (uint64_t *)infl__alloc(ctx, sizeof(uint64_t) * (size_t)n);
    bucket_head = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    bucket_next = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    if (!sorted || !group || !rep || !hash || !bucket_head || !bucket_next) goto oom;
    memcpy(sorted, g->adj, sizeof(int32_t) * (size_t)nnz);
    for (v = 0; v < n; v++) {
        uint64_t h = (uint64_t)v;
        qsort(sorted + g->xadj[v], (size_t)(g->xadj[v + 1] - g->xadj[v]), sizeof(int32_t), infl__cmp_i32_nd);
        for (p = g->xadj[v]; p < g->xadj[v + 1]; p++) h += (uint64_t)sorted[p];
        hash[v] = h;
        bucket_head[v] = -1;
        group[v] = -1;
    }
    for (v = n - 1; v >= 0; v--) {
        int32_t b = (int32_t)(hash[v] % (uint64_t)n);
        bucket_next[v] = bucket_head[b];
        bucket_head[b] = v;
    }
    /* closed neighbourhoods equal: same degree, u in N(v), and N(u)+u == N(v)+v */
    for (v = 0; v < n; v++) {
        int32_t u;
        if (group[v] >= 0) continue;
        group[v] = nc;
        rep[nc] = v;
        nc++;
        for (u = bucket_next[v]; u != -1; u = bucket_next[u]) {
            int64_t dv = g->xadj[v + 1] - g->xadj[v], a, b;
            int same = 1;
            if (group[u] >= 0 || hash[u] != hash[v] || g->xadj[u + 1] - g->xadj[u] != dv) continue;
            /* merge-compare N(v) + v with N(u) + u */
            a = g->xadj[v];
            b = g->xadj[u];
            {
                int32_t xa, xb;
                int usedv = 0, usedu = 0;
                while (same) {
                    int enda = a >= g->xadj[v + 1] && usedv, endb = b >= g->xadj[u + 1] && usedu;
                    if (enda || endb) {
                        same = enda && endb;
                        break;
                    }
                    /* next element of the closed list of v: insert v itself in order */
                    if (!usedv && (a >= g->xadj[v + 1] || v < sorted[a])) xa = v, usedv = 1;
                    else xa = sorted[a++];
                    if (!usedu && (b >= g->xadj[u + 1] || u < sorted[b])) xb = u, usedu = 1;
                    else xb = sorted[b++];
                    if (xa != xb) same = 0;
                }
            }
            if (same) group[u] = group[v];
        }
    }
    infl__free(ctx, sorted);
    infl__free(ctx, hash);
    sorted = NULL;
    hash = NULL;
    /* compressed graph */
    {
        int32_t *mark = bucket_head, *cnt_w = bucket_next;
        int64_t cnnz = 0;
        if (!infl__ndg_alloc(ctx, &cg, nc, nnz)) goto oom;
        for (i = 0; i < nc; i++) {
            mark[i] = -1;
            cnt_w[i] = 0;
        }
        for (v = 0; v < n; v++) cnt_w[group[v]]++;
        cg.total_w = n;
        for (i = 0; i < nc; i++) {
            int32_t r = rep[i];
            cg.xadj[i] = cnnz;
            cg.vwgt[i] = cnt_w[i];
            for (p = g->xadj[r]; p < g->xadj[r + 1]; p++) {
                int32_t cu = group[g->adj[p]];
                if (cu == i || mark[cu] == i) continue;
                mark[cu] = i;
                cg.adj[cnnz] = cu;
                cg.ewgt[cnnz] = 1;
                cnnz++;
            }
        }
        cg.xadj[nc] = cnnz;
        infl__ndg_shrink(ctx, &cg, nnz, cnnz);
    }
    if (owned) infl__graph_free(ctx, owned); /* not needed any more: less memory at the peak */
    cperm = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)nc);
    label = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)nc);
    if (!cperm || !label) goto oom;
    for (i = 0; i < nc; i++) label[i] = i;
    nd.ctx = ctx;
    nd.failed = 0;
    nd.top = &cg;
    nd.gmark = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)nc);
    if (!nd.gmark) goto oom;
    for (i = 0; i < nc; i++) nd.gmark[i] = -1;
    infl__rng_seed(&nd.rng, 20240611u);
    infl__nd_rec(&nd, &cg, label, cperm, 0); /* takes label, not cg */
    label = NULL;
    infl__free(ctx, nd.gmark);
    if (nd.failed) {
        st = infl__no_memory(ctx, "nested dissection");
        goto done;
    }
    /* expand: the members of each compressed vertex, consecutively */
    gstart = INFL__NEW(ctx, int32_t, (size_t)nc + 1);
    members = (int32_t *)infl__alloc(ctx, sizeof(int32_t) * (size_t)n);
    if (!gstart || !members) goto oom;
    for (v = 0; v < n; v++) gstart[group[v] + 1]++;
    for (i = 0; i < nc; i++) gstart[i + 1] += gstart[i];
    for (v = 0; v < n; v++) members[gstart[group[v]]++] = v;
    for (i = nc; i > 0; i--) gstart[i] = gstart[i - 1];
    gstart[0] = 0;
    {
        int32_t k = 0;
        for (i = 0; i < nc; i++) {
            int32_t c = cperm[i], q;
            for (q = gstart[c]; q < gstart[c + 1]; q++) perm[k++] = members[q];
        }
    }
    goto done;
oom:
    st = infl__no_memory(ctx, "nested dissection");
done:
    infl__ndg_free(ctx, &cg);
    infl__free(ctx, sorted);
    infl__free(ctx, group);
    infl__free(ctx, rep);
    infl__free(ctx, hash);
    infl__free(ctx, bucket_head);
    infl__free(ctx, bucket_next);
    infl__free(ctx, cperm);
    infl__free(ctx, label);
    infl__free(ctx, gstart);
    infl__free(ctx, members);
    return st;
}

infl_status infl__order_nd(infl_ctx *ctx, const infl__graph *g, int32_t *perm) {
    return infl__order_nd_impl(ctx, g, NULL, perm);
}

infl_status infl__order_nd_consume(infl_ctx *ctx, infl__graph *g, int32_t *perm) {
    infl_status st = infl__order_nd_impl(ctx, g, g, perm);
    infl__graph_free(ctx, g);
    return st;
}
