/* geom/cdt_build.c — constrained Delaunay triangulation of a planar straight-line
   graph: near-duplicate merging (hash grid), Hilbert-ordered incremental insertion
   into a super-triangle, segment insertion by Sloan's flipping (segments through
   vertices and crossing segments are split and counted), then region
   classification (flood fill between constrained edges; seeds; inside test). */
#include <math.h>
#include <string.h>

/* ---- Hilbert order */
static uint32_t infl__cdt_hilbert(uint32_t x, uint32_t y) {
    const uint32_t n = 65536u;
    uint32_t d = 0, s, rx, ry;
    for (s = n / 2; s > 0; s /= 2) {
        rx = (x & s) > 0;
        ry = (y & s) > 0;
        d += s * s * ((3 * rx) ^ ry);
        if (ry == 0) {
            uint32_t t;
            if (rx == 1) { x = n - 1 - x; y = n - 1 - y; }
            t = x; x = y; y = t;
        }
    }
    return d;
}

/* LSD radix sort of (key, index) pairs by key */
static int infl__cdt_radix(infl_ctx *ctx, uint64_t *a, size_t n) {
    uint64_t *b = (uint64_t *)infl__alloc(ctx, (n ? n : 1) * sizeof(uint64_t)), *src = a, *dst = b;
    int pass;
    if (!b) return 0;
    for (pass = 0; pass < 4; pass++) {
        size_t cnt[257] = {0}, i;
        int sh = 32 + 8 * pass;
        uint64_t *t;
        for (i = 0; i < n; i++) cnt[((src[i] >> sh) & 255) + 1]++;
        for (i = 1; i < 257; i++) cnt[i] += cnt[i - 1];
        for (i = 0; i < n; i++) dst[cnt[(src[i] >> sh) & 255]++] = src[i];
        t = src; src = dst; dst = t;
    }
    /* after an even number of passes the result is back in a */
    infl__free(ctx, b);
    return 1;
}

/* ---- near-duplicate merge: map[i] = representative input index */
static size_t infl__cdt_hslot(int64_t cx, int64_t cy, size_t mask) {
    uint64_t k = (uint64_t)cx * 0x9E3779B97F4A7C15ull ^ ((uint64_t)cy + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    return (size_t)(k ^ (k >> 29)) & mask;
}

/* cells of size 2 tol: the tol-disk around a point meets at most 2x2 cells */
static infl_status infl__cdt_merge(infl_ctx *ctx, int32_t n, const double *pts, double tol, const double *bb,
                                   int32_t *map, int32_t *merged) {
    size_t hcap = 16, i, mask;
    int64_t *kx, *ky;
    int32_t *head, *next;
    double cell = 2.0 * (tol > 0 ? tol : 1e-300);
    while (hcap < 4 * (size_t)n) hcap <<= 1;
    mask = hcap - 1;
    kx = (int64_t *)infl__alloc(ctx, hcap * sizeof(int64_t));
    ky = (int64_t *)infl__alloc(ctx, hcap * sizeof(int64_t));
    head = (int32_t *)infl__alloc(ctx, hcap * sizeof(int32_t));
    next = (int32_t *)infl__alloc(ctx, (n ? (size_t)n : 1) * sizeof(int32_t));
    if (!kx || !ky || !head || !next) {
        infl__free(ctx, kx); infl__free(ctx, ky); infl__free(ctx, head); infl__free(ctx, next);
        return infl__no_memory(ctx, "CDT merge table");
    }
    for (i = 0; i < hcap; i++) head[i] = -1;
    *merged = 0;
    for (i = 0; i < (size_t)n; i++) {
        double x = pts[2 * i], y = pts[2 * i + 1], fx = (x - bb[0]) / cell, fy = (y - bb[1]) / cell;
        int64_t cx = (int64_t)floor(fx), cy = (int64_t)floor(fy);
        int64_t ox = fx - (double)cx < 0.5 ? -1 : 1, oy = fy - (double)cy < 0.5 ? -1 : 1;
        int q;
        int32_t found = -1;
        map[i] = (int32_t)i;
        for (q = 0; q < 4 && found < 0; q++) {
            int64_t ax = cx + ((q & 1) ? ox : 0), ay = cy + ((q & 2) ? oy : 0);
            size_t h = infl__cdt_hslot(ax, ay, mask);
            while (head[h] >= 0) {
                if (kx[h] == ax && ky[h] == ay) {
                    int32_t j;
                    for (j = head[h]; j >= 0; j = next[j]) {
                        double ex = pts[2 * j] - x, ey = pts[2 * j + 1] - y;
                        if (ex * ex + ey * ey <= tol * tol) { found = j; break; }
                    }
                    break;
                }
                h = (h + 1) & mask;
            }
        }
        if (found >= 0) {
            map[i] = found;
            (*merged)++;
            continue;
        }
        {
            size_t h = infl__cdt_hslot(cx, cy, mask);
            while (head[h] >= 0 && !(kx[h] == cx && ky[h] == cy)) h = (h + 1) & mask;
            kx[h] = cx;
            ky[h] = cy;
            next[i] = head[h];
            head[h] = (int32_t)i;
        }
    }
    infl__free(ctx, kx); infl__free(ctx, ky); infl__free(ctx, head); infl__free(ctx, next);
    return INFL_OK;
}

/* ---- segment insertion */
typedef struct infl__cdt_pairs {
    int32_t *a;
    size_t n, cap;
} infl__cdt_pairs;
static int infl__cdt_pair_push(infl_ctx *ctx, infl__cdt_pairs *p, int32_t u, int32_t v) {
    if (p->n + 2 > p->cap && !infl__grow(ctx, (void **)&p->a, sizeof(int32_t), &p->cap, p->n + 2)) return 0;
    p->a[p->n++] = u;
    p->a[p->n++] = v;
    return 1;
}

/* |distance of r from line ab| <= tol and r strictly between a and b */
static int infl__cdt_on_segment(const infl__cdt *c, int32_t a, int32_t b, int32_t r, double o) {
    const double *pa = c->xy + 2 * a, *pb = c->xy + 2 * b, *pr = c->xy + 2 * r;
    double dx = pb[0] - pa[0], dy = pb[1] - pa[1], L2 = dx * dx + dy * dy;
    double t = (pr[0] - pa[0]) * dx + (pr[1] - pa[1]) * dy;
    if (c->vtype[r] == INFL__CDT_V_SUPER) return 0;
    if (o != 0.0 && o * o > c->tol * c->tol * L2) return 0;
    return t > 0.0 && t < L2;
}

static void infl__cdt_mark(infl__cdt *c, int32_t t, int32_t i, int32_t mark) {
    int32_t e = 3 * t + i;
    if (c->tc[e]) return; /* already constrained (overlapping segments): keep the first */
    c->tc[e] = mark;
    if (c->tn[e] >= 0) c->tc[c->tn[e]] = mark;
}

static infl_status infl__cdt_insert_segment(infl__cdt *c, int32_t a0, int32_t b0, int32_t segidx,
                                            infl__cdt_stack *st, infl__cdt_pairs *work, infl__cdt_pairs *L,
                                            infl__cdt_pairs *N) {
    int64_t guard = 0;
    work->n = 0;
    if (!infl__cdt_pair_push(c->ctx, work, a0, b0)) return infl__no_memory(c->ctx, "CDT segments");
    while (work->n > 0) {
        int32_t b = work->a[--work->n], a = work->a[--work->n], t, i, p = -1, q = -1, restart = 0;
        const double *pa, *pb;
        if (++guard > 10000000) return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: segment insertion does not finish");
        if (a == b) continue;
        if (infl__cdt_find_edge(c, a, b, &t, &i)) { infl__cdt_mark(c, t, i, segidx + 1); continue; }
        pa = c->xy + 2 * a;
        pb = c->xy + 2 * b;
        /* the triangle around a whose wedge holds the direction to b */
        {
            int32_t t0 = c->vtri[a], k;
            int rot = 0;
            t = t0;
            for (;;) {
                double op, oq;
                for (k = 0; k < 3; k++)
                    if (c->tv[3 * t + k] == a) break;
                p = c->tv[3 * t + INFL__CDT_NEXT(k)];
                q = c->tv[3 * t + INFL__CDT_PREV(k)];
                op = infl__orient2d(pa, pb, c->xy + 2 * p);
                oq = infl__orient2d(pa, pb, c->xy + 2 * q);
                if (infl__cdt_on_segment(c, a, b, p, op)) {
                    c->report.split_at_vertex++;
                    if (!infl__cdt_pair_push(c->ctx, work, p, b) || !infl__cdt_pair_push(c->ctx, work, a, p))
                        return infl__no_memory(c->ctx, "CDT segments");
                    restart = 1;
                    break;
                }
                if (infl__cdt_on_segment(c, a, b, q, oq)) {
                    c->report.split_at_vertex++;
                    if (!infl__cdt_pair_push(c->ctx, work, q, b) || !infl__cdt_pair_push(c->ctx, work, a, q))
                        return infl__no_memory(c->ctx, "CDT segments");
                    restart = 1;
                    break;
                }
                if (op < 0.0 && oq > 0.0) { i = k; break; }
                {
                    int32_t f = c->tn[3 * t + INFL__CDT_NEXT(k)];
                    t = f >= 0 ? f / 3 : t0;
                }
                if (t == t0 || ++rot > 1000000)
                    return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: no triangle around vertex %d toward %d", (int)a,
                                       (int)b);
            }
        }
        if (restart) continue;
        /* walk the crossed edges; edge i of t runs p -> q, p right of ab, q left */
        L->n = 0;
        for (;;) {
            int32_t e = 3 * t + i, f, u, r;
            double orr;
            if (c->tc[e]) {
                /* crossing an earlier segment: split both at the intersection */
                const double *pp = c->xy + 2 * p, *pq = c->xy + 2 * q;
                double oa = infl__orient2d(pp, pq, pa), ob = infl__orient2d(pp, pq, pb), s = oa / (oa - ob);
                double X[2], d2p, d2q, d2a, d2b, tol2 = c->tol * c->tol;
                int32_t x;
                X[0] = pa[0] + s * (pb[0] - pa[0]);
                X[1] = pa[1] + s * (pb[1] - pa[1]);
                d2p = (X[0] - pp[0]) * (X[0] - pp[0]) + (X[1] - pp[1]) * (X[1] - pp[1]);
                d2q = (X[0] - pq[0]) * (X[0] - pq[0]) + (X[1] - pq[1]) * (X[1] - pq[1]);
                d2a = (X[0] - pa[0]) * (X[0] - pa[0]) + (X[1] - pa[1]) * (X[1] - pa[1]);
                d2b = (X[0] - pb[0]) * (X[0] - pb[0]) + (X[1] - pb[1]) * (X[1] - pb[1]);
                if (d2p <= tol2 || d2q <= tol2) {
                    int32_t v = d2p <= d2q ? p : q;
                    c->report.split_at_vertex++;
                    if (!infl__cdt_pair_push(c->ctx, work, v, b) || !infl__cdt_pair_push(c->ctx, work, a, v))
                        return infl__no_memory(c->ctx, "CDT segments");
                } else if (d2a <= tol2 || d2b <= tol2) {
                    c->report.unsplittable++; /* the earlier segment passes within tol of an end: give up this piece */
                } else {
                    x = infl__cdt_add_vertex(c, X[0], X[1], INFL__CDT_V_INPUT);
                    if (x < 0 || !infl__cdt_split_edge(c, t, i, x, st) || !infl__cdt_legalize(c, st, NULL, NULL))
                        return infl__no_memory(c->ctx, "CDT segments");
                    c->vdeg[x] = 4;
                    c->report.crossings++;
                    if (!infl__cdt_pair_push(c->ctx, work, x, b) || !infl__cdt_pair_push(c->ctx, work, a, x))
                        return infl__no_memory(c->ctx, "CDT segments");
                }
                restart = 1;
                break;
            }
            if (!infl__cdt_pair_push(c->ctx, L, p, q)) return infl__no_memory(c->ctx, "CDT segments");
            f = c->tn[e];
            if (f < 0) return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: segment leaves the triangulation");
            u = f / 3;
            r = c->tv[f];
            if (r == b) break;
            orr = infl__orient2d(pa, pb, c->xy + 2 * r);
            if (infl__cdt_on_segment(c, a, b, r, orr)) {
                c->report.split_at_vertex++;
                if (!infl__cdt_pair_push(c->ctx, work, r, b) || !infl__cdt_pair_push(c->ctx, work, a, r))
                    return infl__no_memory(c->ctx, "CDT segments");
                restart = 1;
                break;
            }
            /* u = (r, q, p) from corner f%3: edges (r,q) opposite p and (p,r) opposite q */
            if (orr < 0.0) p = r;
            else q = r;
            /* edge i of u must run p -> q */
            t = u;
            {
                int k;
                for (k = 0; k < 3; k++)
                    if (c->tv[3 * t + INFL__CDT_NEXT(k)] == p && c->tv[3 * t + INFL__CDT_PREV(k)] == q) { i = k; break; }
                if (k == 3) return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: lost the segment walk");
            }
        }
        if (restart) continue;
        /* Sloan: flip the crossed edges away */
        {
            size_t head = 0;
            int64_t iter = 0, cap = 64 + 4 * (int64_t)(L->n / 2) * (int64_t)(L->n / 2) + 4 * (int64_t)L->n;
            N->n = 0;
            while (head < L->n) {
                int32_t u = L->a[head], v = L->a[head + 1], x, y, tt, ii;
                double ox, oy;
                head += 2;
                if (++iter > cap) return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: segment recovery does not finish");
                if (!infl__cdt_find_edge(c, u, v, &tt, &ii)) continue; /* already gone */
                x = c->tv[3 * tt + ii];
                y = c->tv[c->tn[3 * tt + ii]];
                ox = infl__orient2d(c->xy + 2 * x, c->xy + 2 * y, c->xy + 2 * u);
                oy = infl__orient2d(c->xy + 2 * x, c->xy + 2 * y, c->xy + 2 * v);
                if ((ox > 0.0 && oy < 0.0) || (ox < 0.0 && oy > 0.0)) {
                    double sx, sy;
                    infl__cdt_flip(c, tt, ii);
                    sx = infl__orient2d(pa, pb, c->xy + 2 * x);
                    sy = infl__orient2d(pa, pb, c->xy + 2 * y);
                    if ((sx > 0.0 && sy < 0.0) || (sx < 0.0 && sy > 0.0)) {
                        if (!infl__cdt_pair_push(c->ctx, L, x, y)) return infl__no_memory(c->ctx, "CDT segments");
                    } else if (!((x == a && y == b) || (x == b && y == a))) {
                        if (!infl__cdt_pair_push(c->ctx, N, x, y)) return infl__no_memory(c->ctx, "CDT segments");
                    }
                } else {
                    if (!infl__cdt_pair_push(c->ctx, L, u, v)) return infl__no_memory(c->ctx, "CDT segments");
                }
                /* compact the queue now and then */
                if (head > 4096 && head * 2 > L->n) {
                    memmove(L->a, L->a + head, (L->n - head) * sizeof(int32_t));
                    L->n -= head;
                    head = 0;
                }
            }
            if (!infl__cdt_find_edge(c, a, b, &t, &i))
                return infl__error(c->ctx, INFL_ERR_INTERNAL, "CDT: segment %d-%d not recovered", (int)a, (int)b);
            infl__cdt_mark(c, t, i, segidx + 1);
            /* restore the Delaunay property on the new edges */
            {
                int changed = 1, passes = 0;
                while (changed && passes++ < 1000) {
                    size_t k;
                    changed = 0;
                    for (k = 0; k < N->n; k += 2) {
                        int32_t tt, ii, e, f;
                        if (!infl__cdt_find_edge(c, N->a[k], N->a[k + 1], &tt, &ii)) continue;
                        e = 3 * tt + ii;
                        f = c->tn[e];
                        if (f < 0 || c->tc[e]) continue;
                        if (infl__incircle(c->xy + 2 * c->tv[3 * tt], c->xy + 2 * c->tv[3 * tt + 1],
                                           c->xy + 2 * c->tv[3 * tt + 2], c->xy + 2 * c->tv[f]) > 0.0) {
                            int32_t x = c->tv[e], y = c->tv[f];
                            infl__cdt_flip(c, tt, ii);
                            N->a[k] = x;
                            N->a[k + 1] = y;
                            changed = 1;
                        }
                    }
                }
            }
        }
    }
    return INFL_OK;
}

static int infl__cdt_push_seg(infl__cdt *c, int32_t a, int32_t b, int32_t id) {
    size_t cap = c->cap_seg;
    if ((size_t)c->nseg + 1 > cap) {
        if (!infl__grow(c->ctx, (void **)&c->seg, 3 * sizeof(int32_t), &cap, (size_t)c->nseg + 1)) return 0;
        cap = c->cap_seg;
        if (!infl__grow(c->ctx, (void **)&c->seg_side, sizeof(int32_t), &cap, (size_t)c->nseg + 1)) return 0;
        c->cap_seg = cap;
    }
    c->seg[3 * c->nseg] = a;
    c->seg[3 * c->nseg + 1] = b;
    c->seg[3 * c->nseg + 2] = id;
    c->seg_side[c->nseg] = -1;
    c->nseg++;
    return 1;
}

/* ---- regions */
static infl_status infl__cdt_classify(infl__cdt *c, const infl__pslg *in) {
    int32_t *region = INFL__NEW(c->ctx, int32_t, c->nt), *queue = INFL__NEW(c->ctx, int32_t, c->nt);
    int32_t nreg = 0, t, *rep = NULL;
    uint8_t *kill = NULL;
    size_t rcap = 0;
    double *repa = NULL;
    if (!region || !queue) goto nomem;
    for (t = 0; t < c->nt; t++) region[t] = -1;
    for (t = 0; t < c->nt; t++) {
        int32_t qh = 0, qt = 0;
        uint8_t super = 0;
        if (region[t] >= 0) continue;
        if ((size_t)nreg + 1 > rcap) {
            size_t cap = rcap;
            if (!infl__grow(c->ctx, (void **)&rep, sizeof(int32_t), &cap, (size_t)nreg + 1)) goto nomem;
            cap = rcap;
            if (!infl__grow(c->ctx, (void **)&kill, 1, &cap, (size_t)nreg + 1)) goto nomem;
            cap = rcap;
            if (!infl__grow(c->ctx, (void **)&repa, sizeof(double), &cap, (size_t)nreg + 1)) goto nomem;
            rcap = cap;
        }
        rep[nreg] = t;
        repa[nreg] = -1.0;
        region[t] = nreg;
        queue[qt++] = t;
        while (qh < qt) {
            int32_t s = queue[qh++];
            int k;
            const int32_t *v = c->tv + 3 * s;
            if (c->vtype[v[0]] == INFL__CDT_V_SUPER || c->vtype[v[1]] == INFL__CDT_V_SUPER ||
                c->vtype[v[2]] == INFL__CDT_V_SUPER)
                super = 1;
            else {
                double area = infl__orient2d(c->xy + 2 * v[0], c->xy + 2 * v[1], c->xy + 2 * v[2]);
                if (area > repa[nreg]) { repa[nreg] = area; rep[nreg] = s; }
            }
            for (k = 0; k < 3; k++) {
                int32_t f = c->tn[3 * s + k];
                if (f < 0 || c->tc[3 * s + k]) continue;
                if (region[f / 3] < 0) { region[f / 3] = nreg; queue[qt++] = f / 3; }
            }
        }
        if (super && (in->inside == NULL && in->num_segments == 0)) kill[nreg] = 2; /* only super triangles */
        else if (super) kill[nreg] = 1;
        else if (in->inside) {
            const int32_t *v = c->tv + 3 * rep[nreg];
            double x = (c->xy[2 * v[0]] + c->xy[2 * v[1]] + c->xy[2 * v[2]]) / 3.0;
            double y = (c->xy[2 * v[0] + 1] + c->xy[2 * v[1] + 1] + c->xy[2 * v[2] + 1]) / 3.0;
            kill[nreg] = in->inside(in->inside_user, x, y) ? 0 : 1;
        } else
            kill[nreg] = 0;
        nreg++;
    }
    {
        int32_t s;
        for (s = 0; s < in->num_seeds; s++) {
            int32_t where = -1, edge = 0;
            int loc = infl__cdt_locate(c, c->last_tri, in->seeds + 2 * s, 0, &where, &edge);
            if (loc != INFL__LOC_FAIL && where >= 0) kill[region[where]] = 1;
        }
    }
    for (t = 0; t < c->nt; t++) {
        uint8_t k = kill[region[t]];
        const int32_t *v = c->tv + 3 * t;
        int sup = c->vtype[v[0]] == INFL__CDT_V_SUPER || c->vtype[v[1]] == INFL__CDT_V_SUPER ||
                  c->vtype[v[2]] == INFL__CDT_V_SUPER;
        c->tdead[t] = (uint8_t)(k == 1 || sup);
    }
    infl__free(c->ctx, region); infl__free(c->ctx, queue); infl__free(c->ctx, rep); infl__free(c->ctx, kill);
    infl__free(c->ctx, repa);
    return INFL_OK;
nomem:
    infl__free(c->ctx, region); infl__free(c->ctx, queue); infl__free(c->ctx, rep); infl__free(c->ctx, kill);
    infl__free(c->ctx, repa);
    return infl__no_memory(c->ctx, "CDT regions");
}

infl_status infl__cdt_build(infl_ctx *ctx, const infl__pslg *in, infl__cdt *c) {
    int32_t n = in->num_points, i, *map = NULL, *vid = NULL;
    uint64_t *order = NULL;
    double bb[4], S, cx, cy, t0 = infl__seconds();
    infl__cdt_stack st = {0};
    infl__cdt_pairs work = {0}, L = {0}, N = {0};
    infl_status status = INFL_OK;
    int periodic = c->periodic;
    double cell[4];
    memcpy(cell, c->cell, sizeof cell);
    memset(c, 0, sizeof *c);
    c->ctx = ctx;
    c->periodic = periodic;
    memcpy(c->cell, cell, sizeof cell);
    c->rng = 0x9E3779B97F4A7C15ull;
    if (n < 0 || in->num_segments < 0 || (n > 0 && !in->points) || (in->num_segments > 0 && !in->segments))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "CDT: bad input counts or pointers");
    if (n < 3 && in->num_segments == 0 && n > 0) {
        /* nothing to triangulate but still a valid (empty) triangulation */
    }
    if (n > 100000000) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "CDT: %d points is too many", (int)n);
    bb[0] = bb[1] = INFINITY;
    bb[2] = bb[3] = -INFINITY;
    for (i = 0; i < n; i++) {
        double x = in->points[2 * i], y = in->points[2 * i + 1];
        if (!isfinite(x) || !isfinite(y) || fabs(x) > 1e150 || fabs(y) > 1e150)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "CDT: point %d is not finite or out of range", (int)i);
        if (x < bb[0]) bb[0] = x;
        if (y < bb[1]) bb[1] = y;
        if (x > bb[2]) bb[2] = x;
        if (y > bb[3]) bb[3] = y;
    }
    for (i = 0; i < 2 * in->num_segments; i++)
        if (in->segments[i] < 0 || in->segments[i] >= n)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "CDT: segment %d refers to point %d of %d", (int)(i / 2),
                               (int)in->segments[i], (int)n);
    if (n == 0) { bb[0] = bb[1] = 0; bb[2] = bb[3] = 1; }
    memcpy(c->bbox, bb, sizeof bb);
    S = fmax(bb[2] - bb[0], bb[3] - bb[1]);
    if (S <= 0) S = fmax(1.0, fmax(fabs(bb[0]), fabs(bb[1])));
    c->tol = in->merge_tol > 0 ? in->merge_tol : 1e-10 * S;
    if (c->tol < 1e-14 * S) c->tol = 1e-14 * S;
    cx = 0.5 * (bb[0] + bb[2]);
    cy = 0.5 * (bb[1] + bb[3]);
    map = INFL__NEW(ctx, int32_t, n ? n : 1);
    vid = INFL__NEW(ctx, int32_t, n ? n : 1);
    order = INFL__NEW(ctx, uint64_t, n ? n : 1);
    if (!map || !vid || !order || !infl__cdt_reserve_v(c, (size_t)n + 3) || infl__cdt_reserve_t(c, 2 * (size_t)n + 8) != 1) { status = infl__no_memory(ctx, "CDT"); goto done; }
    status = infl__cdt_merge(ctx, n, in->points, c->tol, bb, map, &c->report.merged_points);
    if (status) goto done;
    /* super-triangle */
    {
        double R = 100.0 * S;
        int32_t t;
        infl__cdt_add_vertex(c, cx - R, cy - R, INFL__CDT_V_SUPER);
        infl__cdt_add_vertex(c, cx + R, cy - R, INFL__CDT_V_SUPER);
        infl__cdt_add_vertex(c, cx, cy + R, INFL__CDT_V_SUPER);
        t = infl__cdt_new_tri(c);
        if (t < 0) { status = infl__no_memory(ctx, "CDT"); goto done; }
        infl__cdt_set_tri(c, t, 0, 1, 2);
        c->tn[0] = c->tn[1] = c->tn[2] = -1;
        c->tc[0] = c->tc[1] = c->tc[2] = 0;
        c->last_tri = t;
    }
    /* Hilbert order of the distinct points */
    {
        int32_t m = 0;
        double sc = 65535.0 / S;
        for (i = 0; i < n; i++) {
            uint32_t hx, hy;
            if (map[i] != i) continue;
            hx = (uint32_t)fmin(65535.0, fmax(0.0, (in->points[2 * i] - bb[0]) * sc));
            hy = (uint32_t)fmin(65535.0, fmax(0.0, (in->points[2 * i + 1] - bb[1]) * sc));
            order[m++] = ((uint64_t)infl__cdt_hilbert(hx, hy) << 32) | (uint32_t)i;
        }
        if (!infl__cdt_radix(ctx, order, (size_t)m)) { status = infl__no_memory(ctx, "CDT"); goto done; }
        for (i = 0; i < m; i++) {
            int32_t p = (int32_t)(order[i] & 0xffffffffu), v;
            int existing;
#if defined(__GNUC__)
            if (i + 16 < m) __builtin_prefetch(in->points + 2 * (order[i + 16] & 0xffffffffu));
#endif
            v = infl__cdt_insert_point(c, in->points[2 * p], in->points[2 * p + 1], INFL__CDT_V_INPUT, &st, &existing);
            if (v == -1) { status = infl__no_memory(ctx, "CDT points"); goto done; }
            if (v < 0) { status = infl__error(ctx, INFL_ERR_INTERNAL, "CDT: point %d could not be located", (int)p); goto done; }
            vid[p] = v;
            if ((i & 0xffff) == 0xffff) {
                status = infl__progress(ctx, "triangulate", 0.5 * (double)i / (double)m);
                if (status) goto done;
            }
        }
        for (i = 0; i < n; i++) vid[i] = vid[map[i]];
        if (in->point_vertex) memcpy(in->point_vertex, vid, (size_t)n * sizeof(int32_t));
    }
    /* segments */
    for (i = 0; i < in->num_segments; i++) {
        int32_t a = vid[in->segments[2 * i]], b = vid[in->segments[2 * i + 1]];
        int32_t id = in->segment_ids ? in->segment_ids[i] : i;
        if (a == b) continue;
        if (!infl__cdt_push_seg(c, a, b, id)) { status = infl__no_memory(ctx, "CDT segments"); goto done; }
        c->vdeg[a]++;
        c->vdeg[b]++;
        status = infl__cdt_insert_segment(c, a, b, c->nseg - 1, &st, &work, &L, &N);
        if (status) goto done;
        if ((i & 0xfff) == 0xfff) {
            status = infl__progress(ctx, "triangulate", 0.5 + 0.5 * (double)i / (double)in->num_segments);
            if (status) goto done;
        }
    }
    status = infl__cdt_classify(c, in);
done:
    infl__free(ctx, map); infl__free(ctx, vid); infl__free(ctx, order);
    infl__free(ctx, st.a); infl__free(ctx, work.a); infl__free(ctx, L.a); infl__free(ctx, N.a);
    c->report.seconds_build = infl__seconds() - t0;
    if (status) infl__cdt_free(c);
    return status;
}
