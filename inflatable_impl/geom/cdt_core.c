/* geom/cdt_core.c — the triangulation data structure (as in Triangle: per triangle
   three vertices CCW, three twin-edge references 3*t+i, per-edge constraint marks),
   vertex and triangle storage, point location by a randomized visibility walk,
   1->3 and 2->4 splits, edge flips and Lawson legalization with exact incircle. */
#include <math.h>
#include <string.h>

#define INFL__CDT_NEXT(i) ((i) == 2 ? 0 : (i) + 1)
#define INFL__CDT_PREV(i) ((i) == 0 ? 2 : (i) - 1)
#define INFL__CDT_XY(c, v) ((c)->xy + 2 * (size_t)(v))

static int infl__cdt_reserve_v(infl__cdt *c, size_t need) {
    size_t cap = c->cap_v;
    if (need <= cap) return 1;
    if (!infl__grow(c->ctx, (void **)&c->xy, 2 * sizeof(double), &cap, need)) return 0;
    cap = c->cap_v;
    if (!infl__grow(c->ctx, (void **)&c->vtype, 1, &cap, need)) return 0;
    cap = c->cap_v;
    if (!infl__grow(c->ctx, (void **)&c->vtri, sizeof(int32_t), &cap, need)) return 0;
    cap = c->cap_v;
    if (!infl__grow(c->ctx, (void **)&c->vseg, sizeof(int32_t), &cap, need)) return 0;
    cap = c->cap_v;
    if (!infl__grow(c->ctx, (void **)&c->vdeg, sizeof(int32_t), &cap, need)) return 0;
    if (c->periodic) {
        cap = c->cap_v;
        if (!infl__grow(c->ctx, (void **)&c->vpx, sizeof(int32_t), &cap, need)) return 0;
        cap = c->cap_v;
        if (!infl__grow(c->ctx, (void **)&c->vpy, sizeof(int32_t), &cap, need)) return 0;
    }
    c->cap_v = cap;
    return 1;
}

/* new vertex, or -1 when out of memory */
static int32_t infl__cdt_add_vertex(infl__cdt *c, double x, double y, int type) {
    int32_t v;
    if (c->nv >= INT32_MAX - 4 || !infl__cdt_reserve_v(c, (size_t)c->nv + 1)) return -1;
    v = c->nv++;
    c->xy[2 * v] = x;
    c->xy[2 * v + 1] = y;
    c->vtype[v] = (uint8_t)type;
    c->vtri[v] = -1;
    c->vseg[v] = -1;
    c->vdeg[v] = 0;
    if (c->periodic) { c->vpx[v] = -1; c->vpy[v] = -1; }
    return v;
}

static int infl__cdt_reserve_t(infl__cdt *c, size_t need) {
    if (need > c->cap_t) {
        size_t cap = c->cap_t;
        if (!infl__grow(c->ctx, (void **)&c->tv, 3 * sizeof(int32_t), &cap, need)) return -1;
        cap = c->cap_t;
        if (!infl__grow(c->ctx, (void **)&c->tn, 3 * sizeof(int32_t), &cap, need)) return -1;
        cap = c->cap_t;
        if (!infl__grow(c->ctx, (void **)&c->tc, 3 * sizeof(int32_t), &cap, need)) return -1;
        cap = c->cap_t;
        if (!infl__grow(c->ctx, (void **)&c->tdead, 1, &cap, need)) return -1;
        cap = c->cap_t;
        if (!infl__grow(c->ctx, (void **)&c->tstamp, sizeof(int32_t), &cap, need)) return -1;
        c->cap_t = cap;
    }
    return 1;
}

static int32_t infl__cdt_new_tri(infl__cdt *c) {
    int32_t t;
    if (c->nt >= (INT32_MAX - 8) / 3) return -1;
    if ((size_t)c->nt + 1 > c->cap_t && infl__cdt_reserve_t(c, (size_t)c->nt + 1) != 1) return -1;
    t = c->nt++;
    c->tdead[t] = 0;
    c->tstamp[t] = 0;
    return t;
}

static inline void infl__cdt_set_tri(infl__cdt *c, int32_t t, int32_t a, int32_t b, int32_t d) {
    c->tv[3 * t] = a;
    c->tv[3 * t + 1] = b;
    c->tv[3 * t + 2] = d;
    c->vtri[a] = t;
    c->vtri[b] = t;
    c->vtri[d] = t;
}
/* edge slot e gets twin f and constraint mark k (both directions) */
static inline void infl__cdt_link(infl__cdt *c, int32_t e, int32_t f, int32_t k) {
    c->tn[e] = f;
    c->tc[e] = k;
    if (f >= 0) { c->tn[f] = e; c->tc[f] = k; }
}

void infl__cdt_free(infl__cdt *c) {
    infl_ctx *ctx = c->ctx;
    if (!ctx) return;
    infl__free(ctx, c->xy); infl__free(ctx, c->vtype); infl__free(ctx, c->vtri);
    infl__free(ctx, c->vseg); infl__free(ctx, c->vdeg); infl__free(ctx, c->vpx); infl__free(ctx, c->vpy);
    infl__free(ctx, c->tv); infl__free(ctx, c->tn); infl__free(ctx, c->tc); infl__free(ctx, c->tdead);
    infl__free(ctx, c->tstamp); infl__free(ctx, c->seg); infl__free(ctx, c->seg_side);
    memset(c, 0, sizeof *c);
}

static inline uint32_t infl__cdt_rand(infl__cdt *c) {
    c->rng ^= c->rng << 13;
    c->rng ^= c->rng >> 7;
    c->rng ^= c->rng << 17;
    return (uint32_t)(c->rng >> 32);
}

/* Location result */
enum { INFL__LOC_INSIDE = 0, INFL__LOC_EDGE = 1, INFL__LOC_VERTEX = 2, INFL__LOC_BLOCKED = 3, INFL__LOC_FAIL = 4 };

/* Walk from triangle t toward p. When stop_at_constraints, crossing a constrained
   edge stops the walk with INFL__LOC_BLOCKED and *where = that edge slot.
   Otherwise *where = triangle; for EDGE, *edge = edge index; for VERTEX, *edge = corner. */
static int infl__cdt_locate(infl__cdt *c, int32_t t, const double *p, int stop_at_constraints, int32_t *where,
                            int32_t *edge) {
    int64_t steps = 0, cap = 4 * (int64_t)c->nt + 64;
    int32_t prev_edge = -1;
    if (t < 0 || t >= c->nt) t = c->nt - 1;
    for (;;) {
        uint32_t r = infl__cdt_rand(c) % 3;
        int k, moved = 0;
        double o[3];
        if (++steps > cap) break;
        for (k = 0; k < 3; k++) {
            int i = (int)((r + (uint32_t)k) % 3);
            int32_t e = 3 * t + i;
            const double *a = INFL__CDT_XY(c, c->tv[3 * t + INFL__CDT_NEXT(i)]);
            const double *b = INFL__CDT_XY(c, c->tv[3 * t + INFL__CDT_PREV(i)]);
            if (e == prev_edge) { o[i] = 1.0; continue; }
            o[i] = infl__orient2d(a, b, p);
            if (o[i] < 0.0) {
                if (stop_at_constraints && c->tc[e]) { *where = e; return INFL__LOC_BLOCKED; }
                if (c->tn[e] < 0) { *where = t; return INFL__LOC_FAIL; }
                prev_edge = c->tn[e];
                t = c->tn[e] / 3;
                moved = 1;
                break;
            }
        }
        if (moved) continue;
        /* inside or on the boundary: recompute the skipped orientation */
        {
            int i, zeros = 0, zi = -1;
            for (i = 0; i < 3; i++) {
                const double *a = INFL__CDT_XY(c, c->tv[3 * t + INFL__CDT_NEXT(i)]);
                const double *b = INFL__CDT_XY(c, c->tv[3 * t + INFL__CDT_PREV(i)]);
                o[i] = infl__orient2d(a, b, p);
                if (o[i] == 0.0) { zeros++; zi = i; }
            }
            *where = t;
            if (zeros == 0) return INFL__LOC_INSIDE;
            if (zeros == 1) { *edge = zi; return INFL__LOC_EDGE; }
            for (i = 0; i < 3; i++)
                if (o[i] != 0.0) { *edge = i; return INFL__LOC_VERTEX; }
            return INFL__LOC_FAIL;
        }
    }
    /* walk did not finish (cannot happen in a valid triangulation): scan */
    {
        int32_t s;
        for (s = 0; s < c->nt; s++) {
            int i, neg = 0, zeros = 0, zi = -1;
            double o[3];
            if (stop_at_constraints && c->tdead[s]) continue;
            for (i = 0; i < 3; i++) {
                o[i] = infl__orient2d(INFL__CDT_XY(c, c->tv[3 * s + INFL__CDT_NEXT(i)]),
                                      INFL__CDT_XY(c, c->tv[3 * s + INFL__CDT_PREV(i)]), p);
                if (o[i] < 0.0) neg = 1;
                if (o[i] == 0.0) { zeros++; zi = i; }
            }
            if (neg) continue;
            *where = s;
            if (zeros == 0) return INFL__LOC_INSIDE;
            if (zeros == 1) { *edge = zi; return INFL__LOC_EDGE; }
            for (i = 0; i < 3; i++)
                if (o[i] != 0.0) { *edge = i; return INFL__LOC_VERTEX; }
        }
    }
    return INFL__LOC_FAIL;
}

/* Flip edge i of triangle t (twin must exist). Afterwards t = (a, b, d) and
   u = (d, c, a) where a was t's corner i and d the opposite apex. */
static void infl__cdt_flip(infl__cdt *c, int32_t t, int i) {
    int32_t e = 3 * t + i, f = c->tn[e], u = f / 3;
    int j = f % 3;
    int32_t a = c->tv[3 * t + i], b = c->tv[3 * t + INFL__CDT_NEXT(i)], cc = c->tv[3 * t + INFL__CDT_PREV(i)];
    int32_t d = c->tv[3 * u + j];
    int32_t nca = c->tn[3 * t + INFL__CDT_NEXT(i)], kca = c->tc[3 * t + INFL__CDT_NEXT(i)];
    int32_t nab = c->tn[3 * t + INFL__CDT_PREV(i)], kab = c->tc[3 * t + INFL__CDT_PREV(i)];
    int32_t nbd = c->tn[3 * u + INFL__CDT_NEXT(j)], kbd = c->tc[3 * u + INFL__CDT_NEXT(j)];
    int32_t ndc = c->tn[3 * u + INFL__CDT_PREV(j)], kdc = c->tc[3 * u + INFL__CDT_PREV(j)];
    infl__cdt_set_tri(c, t, a, b, d);
    infl__cdt_set_tri(c, u, d, cc, a);
    infl__cdt_link(c, 3 * t + 0, nbd, kbd);
    infl__cdt_link(c, 3 * t + 1, 3 * u + 1, 0);
    infl__cdt_link(c, 3 * t + 2, nab, kab);
    infl__cdt_link(c, 3 * u + 0, nca, kca);
    infl__cdt_link(c, 3 * u + 2, ndc, kdc);
}

/* Lawson legalization from a stack of (triangle, corner of the new vertex);
   constrained edges are never flipped. The stack is c-owned scratch. */
typedef struct infl__cdt_stack {
    int32_t *a;
    size_t n, cap;
} infl__cdt_stack;

static int infl__cdt_push(infl_ctx *ctx, infl__cdt_stack *s, int32_t v) {
    if (s->n + 1 > s->cap && !infl__grow(ctx, (void **)&s->a, sizeof(int32_t), &s->cap, s->n + 1)) return 0;
    s->a[s->n++] = v;
    return 1;
}

/* optional observer of triangles touched (refinement re-tests them) */
typedef void (*infl__cdt_touch_fn)(void *user, int32_t t);

static int infl__cdt_legalize(infl__cdt *c, infl__cdt_stack *st, infl__cdt_touch_fn touch, void *user) {
    while (st->n > 0) {
        int32_t code = st->a[--st->n], t = code >> 2;
        int k = code & 3;
        int32_t e = 3 * t + k, f = c->tn[e];
        if (f >= 0 && !c->tc[e]) {
            int32_t u = f / 3, d = c->tv[f];
            const int32_t *tv = c->tv + 3 * t;
            if (infl__incircle(INFL__CDT_XY(c, tv[0]), INFL__CDT_XY(c, tv[1]), INFL__CDT_XY(c, tv[2]),
                               INFL__CDT_XY(c, d)) > 0.0) {
                /* rotate so that the flip puts the new vertex (corner k) at corner 0 of t */
                infl__cdt_flip(c, t, k);
                if (!infl__cdt_push(c->ctx, st, (t << 2) | 0)) return 0;
                if (!infl__cdt_push(c->ctx, st, (u << 2) | 2)) return 0;
                continue;
            }
        }
        if (touch) touch(user, t);
    }
    return 1;
}

/* Insert vertex p (already added) strictly inside triangle t; pushes the three
   new triangles for legalization. */
static int infl__cdt_split_tri(infl__cdt *c, int32_t t, int32_t p, infl__cdt_stack *st) {
    int32_t t1 = infl__cdt_new_tri(c), t2;
    int32_t a, b, d, n0, n1, n2, k0, k1, k2;
    uint8_t dead;
    if (t1 < 0) return 0;
    t2 = infl__cdt_new_tri(c);
    if (t2 < 0) return 0;
    a = c->tv[3 * t]; b = c->tv[3 * t + 1]; d = c->tv[3 * t + 2];
    n0 = c->tn[3 * t]; n1 = c->tn[3 * t + 1]; n2 = c->tn[3 * t + 2];
    k0 = c->tc[3 * t]; k1 = c->tc[3 * t + 1]; k2 = c->tc[3 * t + 2];
    dead = c->tdead[t];
    c->tdead[t1] = dead;
    c->tdead[t2] = dead;
    infl__cdt_set_tri(c, t, p, b, d);
    infl__cdt_set_tri(c, t1, p, d, a);
    infl__cdt_set_tri(c, t2, p, a, b);
    infl__cdt_link(c, 3 * t + 0, n0, k0);
    infl__cdt_link(c, 3 * t1 + 0, n1, k1);
    infl__cdt_link(c, 3 * t2 + 0, n2, k2);
    infl__cdt_link(c, 3 * t + 1, 3 * t1 + 2, 0);
    infl__cdt_link(c, 3 * t1 + 1, 3 * t2 + 2, 0);
    infl__cdt_link(c, 3 * t2 + 1, 3 * t + 2, 0);
    c->vtri[p] = t;
    c->last_tri = t;
    return infl__cdt_push(c->ctx, st, (t << 2)) && infl__cdt_push(c->ctx, st, (t1 << 2)) &&
           infl__cdt_push(c->ctx, st, (t2 << 2));
}

/* Insert vertex p on edge i of triangle t (and its twin); a constrained edge stays
   constrained on both halves. */
static int infl__cdt_split_edge(infl__cdt *c, int32_t t, int i, int32_t p, infl__cdt_stack *st) {
    int32_t f = c->tn[3 * t + i], u = f >= 0 ? f / 3 : -1;
    int j = f >= 0 ? f % 3 : 0;
    int32_t a = c->tv[3 * t + i], b = c->tv[3 * t + INFL__CDT_NEXT(i)], cc = c->tv[3 * t + INFL__CDT_PREV(i)];
    int32_t k = c->tc[3 * t + i];
    int32_t nca = c->tn[3 * t + INFL__CDT_NEXT(i)], kca = c->tc[3 * t + INFL__CDT_NEXT(i)];
    int32_t nab = c->tn[3 * t + INFL__CDT_PREV(i)], kab = c->tc[3 * t + INFL__CDT_PREV(i)];
    int32_t t1 = infl__cdt_new_tri(c), t3 = -1;
    if (t1 < 0) return 0;
    c->tdead[t1] = c->tdead[t];
    if (u >= 0) {
        int32_t d = c->tv[3 * u + j];
        int32_t nbd = c->tn[3 * u + INFL__CDT_NEXT(j)], kbd = c->tc[3 * u + INFL__CDT_NEXT(j)];
        int32_t ndc = c->tn[3 * u + INFL__CDT_PREV(j)], kdc = c->tc[3 * u + INFL__CDT_PREV(j)];
        t3 = infl__cdt_new_tri(c);
        if (t3 < 0) return 0;
        c->tdead[t3] = c->tdead[u];
        infl__cdt_set_tri(c, u, p, b, d);
        infl__cdt_set_tri(c, t3, p, d, cc);
        infl__cdt_link(c, 3 * u + 0, nbd, kbd);
        infl__cdt_link(c, 3 * t3 + 0, ndc, kdc);
        infl__cdt_link(c, 3 * u + 1, 3 * t3 + 2, 0);
    }
    infl__cdt_set_tri(c, t, p, cc, a);
    infl__cdt_set_tri(c, t1, p, a, b);
    infl__cdt_link(c, 3 * t + 0, nca, kca);
    infl__cdt_link(c, 3 * t1 + 0, nab, kab);
    infl__cdt_link(c, 3 * t + 1, 3 * t1 + 2, 0);
    if (u >= 0) {
        infl__cdt_link(c, 3 * t1 + 1, 3 * u + 2, k);
        infl__cdt_link(c, 3 * t3 + 1, 3 * t + 2, k);
    } else {
        infl__cdt_link(c, 3 * t1 + 1, -1, k);
        infl__cdt_link(c, 3 * t + 2, -1, k);
    }
    c->vtri[p] = t;
    c->last_tri = t;
    if (!infl__cdt_push(c->ctx, st, t << 2) || !infl__cdt_push(c->ctx, st, t1 << 2)) return 0;
    if (u >= 0 && (!infl__cdt_push(c->ctx, st, u << 2) || !infl__cdt_push(c->ctx, st, t3 << 2))) return 0;
    return 1;
}

/* Triangle t and edge index i with edge i running u -> v (v follows u CCW in t:
   u = corner i+1, v = corner i+2). 1 if found. */
int infl__cdt_find_edge(const infl__cdt *c, int32_t u, int32_t v, int32_t *tout, int32_t *iout) {
    int32_t t0 = c->vtri[u], t = t0;
    int guard = 0;
    if (t0 < 0) return 0;
    /* rotate around u in both directions (the star may be open at the super-triangle) */
    do {
        int k;
        for (k = 0; k < 3; k++)
            if (c->tv[3 * t + k] == u) break;
        if (k == 3) return 0;
        if (c->tv[3 * t + INFL__CDT_NEXT(k)] == v) { *tout = t; *iout = INFL__CDT_PREV(k); return 1; }
        if (c->tv[3 * t + INFL__CDT_PREV(k)] == v) {
            /* edge v -> u in t: the twin runs u -> v */
            int32_t f = c->tn[3 * t + INFL__CDT_NEXT(k)];
            if (f < 0) return 0;
            *tout = f / 3;
            *iout = f % 3;
            return 1;
        }
        {   /* next triangle CCW around u: across edge (u, corner PREV) = edge NEXT(k) */
            int32_t f = c->tn[3 * t + INFL__CDT_NEXT(k)];
            if (f < 0) break;
            t = f / 3;
        }
    } while (t != t0 && ++guard < 100000);
    /* open star: go clockwise from t0 */
    t = t0;
    guard = 0;
    while (++guard < 100000) {
        int k;
        int32_t f;
        for (k = 0; k < 3; k++)
            if (c->tv[3 * t + k] == u) break;
        if (k == 3) return 0;
        f = c->tn[3 * t + INFL__CDT_PREV(k)];
        if (f < 0) return 0;
        t = f / 3;
        for (k = 0; k < 3; k++)
            if (c->tv[3 * t + k] == u) break;
        if (k == 3) return 0;
        if (c->tv[3 * t + INFL__CDT_NEXT(k)] == v) { *tout = t; *iout = INFL__CDT_PREV(k); return 1; }
        if (t == t0) return 0;
    }
    return 0;
}

/* Insert a point into the triangulation (no constraint blocking) starting from the
   last triangle. Returns the vertex (existing one if it coincides), -1 no memory. */
static int32_t infl__cdt_insert_point(infl__cdt *c, double x, double y, int type, infl__cdt_stack *st,
                                      int *existing) {
    double p[2];
    int32_t where = -1, edge = 0, v;
    int loc;
    p[0] = x;
    p[1] = y;
    *existing = 0;
    loc = infl__cdt_locate(c, c->last_tri, p, 0, &where, &edge);
    if (loc == INFL__LOC_VERTEX) { *existing = 1; return c->tv[3 * where + edge]; }
    if (loc == INFL__LOC_FAIL) return -3;
    v = infl__cdt_add_vertex(c, x, y, type);
    if (v < 0) return -1;
    if (loc == INFL__LOC_INSIDE) {
        if (!infl__cdt_split_tri(c, where, v, st)) return -1;
    } else {
        if (!infl__cdt_split_edge(c, where, edge, v, st)) return -1;
    }
    if (!infl__cdt_legalize(c, st, NULL, NULL)) return -1;
    return v;
}
