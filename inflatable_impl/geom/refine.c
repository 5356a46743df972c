/* geom/refine.c — Delaunay refinement (Ruppert; Chew's off-centre variant after
   Ungor, as in Shewchuk's Triangle 1.6):
   - subsegments (constrained edges) encroached when a visible apex sees them at an
     angle > 180 - 2*theta (diametral lens: (a.b)^2 >= (2cos^2 theta - 1)^2 |a|^2|b|^2,
     a.b < 0); split at the midpoint, or on a concentric shell (distance a power of two
     from an input vertex where segments meet) — splits before bad triangles;
   - bad triangles (min angle < theta, area > max, longest edge > max or > h(x, y))
     in a bucket queue by quality, worst first; the off-centre is placed on the
     bisector of the shortest edge at 0.475 cot(theta/2) |pq| from its midpoint
     when closer than the circumcentre; a point that would encroach a subsegment
     (tested on the boundary of its Delaunay cavity) or falls beyond a segment is
     rejected and that subsegment is split instead;
   - angles between input segments below theta (and triangles whose shortest edge
     joins the same shell of two segments at a common apex) are left alone;
   - periodic cells: a split of a side subsegment is mirrored on the opposite side;
   - a cap on Steiner points returns INFL_ERR_NOT_CONVERGED instead of running on. */
#include <math.h>
#include <string.h>

#define INFL__RF_NB 64

typedef struct infl__rf_entry { int32_t t, v0, v1, v2; } infl__rf_entry;
typedef struct infl__rf_bucket { infl__rf_entry *e; size_t head, n, cap; } infl__rf_bucket;

typedef struct infl__rf {
    infl__cdt *c;
    const infl__refine_opts *o;
    double sin2, lens, offc, max_area, max_edge2, minlen;
    int lens_mode;
    infl__rf_bucket b[INFL__RF_NB + 1];
    infl__cdt_pairs enc;
    infl__cdt_stack st, cav;
    int32_t *touched;
    size_t ntouched, cap_touched;
    int32_t *bnd, *fan;
    size_t cap_bnd, cap_fan;
    int failed;
} infl__rf;

void infl__refine_defaults(infl__refine_opts *o) {
    memset(o, 0, sizeof *o);
    o->min_angle_deg = 28.0;
    o->max_steiner = 50000000;
    o->offcenters = 1;
}

static void infl__rf_touch(void *user, int32_t t) {
    infl__rf *r = (infl__rf *)user;
    if (r->ntouched + 1 > r->cap_touched &&
        !infl__grow(r->c->ctx, (void **)&r->touched, sizeof(int32_t), &r->cap_touched, r->ntouched + 1)) {
        r->failed = 1;
        return;
    }
    r->touched[r->ntouched++] = t;
}

static int infl__rf_encroaches(const infl__rf *r, const double *p, const double *a, const double *b) {
    double ax = a[0] - p[0], ay = a[1] - p[1], bx = b[0] - p[0], by = b[1] - p[1];
    double dot = ax * bx + ay * by;
    if (dot >= 0.0) return 0;
    if (!r->lens_mode) return 1;
    return dot * dot >= r->lens * (ax * ax + ay * ay) * (bx * bx + by * by);
}

static void infl__rf_push_enc(infl__rf *r, int32_t u, int32_t v) {
    if (!infl__cdt_pair_push(r->c->ctx, &r->enc, u, v)) r->failed = 1;
}

/* MPW: shortest edge joining the same shell of two segments with a common apex */
static int infl__rf_same_shell(const infl__cdt *c, int32_t u, int32_t w) {
    int32_t su = c->vseg[u], sw = c->vseg[w], k, l;
    if (c->vtype[u] != INFL__CDT_V_SEGMENT || c->vtype[w] != INFL__CDT_V_SEGMENT || su < 0 || sw < 0 || su == sw) return 0;
    for (k = 0; k < 2; k++)
        for (l = 0; l < 2; l++) {
            int32_t A = c->seg[3 * su + k];
            if (A == c->seg[3 * sw + l]) {
                const double *pa = c->xy + 2 * A, *pu = c->xy + 2 * u, *pw = c->xy + 2 * w;
                double du = (pu[0] - pa[0]) * (pu[0] - pa[0]) + (pu[1] - pa[1]) * (pu[1] - pa[1]);
                double dw = (pw[0] - pa[0]) * (pw[0] - pa[0]) + (pw[1] - pa[1]) * (pw[1] - pa[1]);
                if (fabs(du - dw) <= 1e-6 * du) return 1;
            }
        }
    return 0;
}

static void infl__rf_test_tri(infl__rf *r, int32_t t) {
    infl__cdt *c = r->c;
    const int32_t *v = c->tv + 3 * t;
    const double *p0 = c->xy + 2 * v[0], *p1 = c->xy + 2 * v[1], *p2 = c->xy + 2 * v[2];
    double l[3], cr, q2 = 1.0, lmax;
    int s, bad_angle = 0, bad_size = 0, bucket;
    if (c->tdead[t]) return;
    l[0] = (p1[0] - p2[0]) * (p1[0] - p2[0]) + (p1[1] - p2[1]) * (p1[1] - p2[1]);
    l[1] = (p2[0] - p0[0]) * (p2[0] - p0[0]) + (p2[1] - p0[1]) * (p2[1] - p0[1]);
    l[2] = (p0[0] - p1[0]) * (p0[0] - p1[0]) + (p0[1] - p1[1]) * (p0[1] - p1[1]);
    s = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    lmax = fmax(l[0], fmax(l[1], l[2]));
    cr = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    if (r->sin2 > 0.0) {
        q2 = cr * cr / (l[(s + 1) % 3] * l[(s + 2) % 3]);
        if (q2 < r->sin2) {
            bad_angle = 1;
            /* input angle: both edges at the small corner are constrained */
            if (c->tc[3 * t + (s + 1) % 3] && c->tc[3 * t + (s + 2) % 3]) bad_angle = 0;
            else if (infl__rf_same_shell(c, v[(s + 1) % 3], v[(s + 2) % 3])) bad_angle = 0;
        }
    }
    if (r->max_area > 0.0 && 0.5 * cr > r->max_area) bad_size = 1;
    if (r->max_edge2 > 0.0 && lmax > r->max_edge2) bad_size = 1;
    if (!bad_size && r->o->size) {
        double h = r->o->size(r->o->size_user, (p0[0] + p1[0] + p2[0]) / 3.0, (p0[1] + p1[1] + p2[1]) / 3.0);
        if (h > 0.0 && lmax > h * h) bad_size = 1;
    }
    if (!bad_angle && !bad_size) return;
    if (bad_angle) {
        double q = sqrt(q2 / r->sin2);
        bucket = (int)(q * (INFL__RF_NB - 1));
        if (bucket < 0) bucket = 0;
        if (bucket > INFL__RF_NB - 1) bucket = INFL__RF_NB - 1;
    } else
        bucket = INFL__RF_NB;
    {
        infl__rf_bucket *B = &r->b[bucket];
        if (B->head == B->n) B->head = B->n = 0;
        if (B->n + 1 > B->cap && !infl__grow(c->ctx, (void **)&B->e, sizeof(infl__rf_entry), &B->cap, B->n + 1)) {
            r->failed = 1;
            return;
        }
        B->e[B->n].t = t;
        B->e[B->n].v0 = v[0];
        B->e[B->n].v1 = v[1];
        B->e[B->n].v2 = v[2];
        B->n++;
    }
}

/* After inserting vertex x: test the subsegments in its star (opposite edges by x,
   incident ones by their apices) and collect triangles for quality tests. */
static void infl__rf_check_star(infl__rf *r, int32_t x) {
    infl__cdt *c = r->c;
    int32_t t0 = c->vtri[x], t = t0;
    int guard = 0;
    /* go clockwise to the start of an open star (cannot be open here, but be safe) */
    do {
        int k, kk;
        int32_t f;
        for (k = 0; k < 3; k++)
            if (c->tv[3 * t + k] == x) break;
        if (k == 3) return;
        if (!c->tdead[t]) {
            int32_t p = c->tv[3 * t + (k + 1) % 3], q = c->tv[3 * t + (k + 2) % 3];
            if (c->tc[3 * t + k] && infl__rf_encroaches(r, c->xy + 2 * x, c->xy + 2 * p, c->xy + 2 * q))
                infl__rf_push_enc(r, p, q);
            for (kk = 1; kk <= 2; kk++) {
                int32_t e = 3 * t + (k + kk) % 3;
                if (c->tc[e]) {
                    int32_t apex = c->tv[e], a = c->tv[3 * t + (k + kk + 1) % 3], b = c->tv[3 * t + (k + kk + 2) % 3];
                    if (infl__rf_encroaches(r, c->xy + 2 * apex, c->xy + 2 * a, c->xy + 2 * b)) infl__rf_push_enc(r, a, b);
                }
            }
        }
        f = c->tn[3 * t + (k + 1) % 3];
        if (f < 0) break;
        t = f / 3;
    } while (t != t0 && ++guard < 100000);
}

static void infl__rf_flush_touched(infl__rf *r) {
    size_t i;
    for (i = 0; i < r->ntouched; i++) infl__rf_test_tri(r, r->touched[i]);
    r->ntouched = 0;
}

/* split the subsegment u-v (if it still exists); returns the new vertex or -1 */
static int32_t infl__rf_split_at(infl__rf *r, int32_t t, int32_t i, const double *X) {
    infl__cdt *c = r->c;
    int32_t s = c->tc[3 * t + i] - 1, x = infl__cdt_add_vertex(c, X[0], X[1], INFL__CDT_V_SEGMENT);
    if (x < 0) { r->failed = 1; return -1; }
    c->vseg[x] = s;
    if (!infl__cdt_split_edge(c, t, i, x, &r->st) || !infl__cdt_legalize(c, &r->st, infl__rf_touch, r)) {
        r->failed = 1;
        return -1;
    }
    c->report.steiner++;
    infl__rf_check_star(r, x);
    return x;
}

static void infl__rf_split_subsegment(infl__rf *r, int32_t u, int32_t v) {
    infl__cdt *c = r->c;
    int32_t t, i, x;
    const double *pu, *pv;
    double L, X[2];
    int ju, jv, side;
    if (!infl__cdt_find_edge(c, u, v, &t, &i) || !c->tc[3 * t + i]) return;
    pu = c->xy + 2 * u;
    pv = c->xy + 2 * v;
    L = hypot(pv[0] - pu[0], pv[1] - pu[1]);
    if (L <= r->minlen) { c->report.unsplittable++; return; }
    ju = c->vtype[u] == INFL__CDT_V_INPUT && c->vdeg[u] >= 2;
    jv = c->vtype[v] == INFL__CDT_V_INPUT && c->vdeg[v] >= 2;
    if (ju != jv) {
        const double *A = ju ? pu : pv, *B = ju ? pv : pu;
        double d = ldexp(1.0, (int)ceil(log2(L / 3.0))), f;
        if (d > 2.0 * L / 3.0 || d < L / 3.0) d = 0.5 * L;
        f = d / L;
        X[0] = A[0] + (B[0] - A[0]) * f;
        X[1] = A[1] + (B[1] - A[1]) * f;
    } else {
        X[0] = 0.5 * (pu[0] + pv[0]);
        X[1] = 0.5 * (pu[1] + pv[1]);
    }
    /* cell side by position (a fusing curve may run along a side) */
    side = -1;
    if (c->periodic) {
        if (pu[0] == c->cell[0] && pv[0] == c->cell[0]) side = 0;
        else if (pu[0] == c->cell[2] && pv[0] == c->cell[2]) side = 1;
        else if (pu[1] == c->cell[1] && pv[1] == c->cell[1]) side = 2;
        else if (pu[1] == c->cell[3] && pv[1] == c->cell[3]) side = 3;
    }
    if (side >= 0) {
        if (side == 0) X[0] = c->cell[0];
        if (side == 1) X[0] = c->cell[2];
        if (side == 2) X[1] = c->cell[1];
        if (side == 3) X[1] = c->cell[3];
    }
    if ((X[0] == pu[0] && X[1] == pu[1]) || (X[0] == pv[0] && X[1] == pv[1])) { c->report.unsplittable++; return; }
    x = infl__rf_split_at(r, t, i, X);
    if (x < 0) return;
    if (side >= 0) {
        int32_t *P = side <= 1 ? c->vpx : c->vpy;
        int32_t pu2 = P[u], pv2 = P[v], t2, i2, x2;
        double Y[2];
        Y[0] = X[0];
        Y[1] = X[1];
        if (side == 0) Y[0] = c->cell[2];
        if (side == 1) Y[0] = c->cell[0];
        if (side == 2) Y[1] = c->cell[3];
        if (side == 3) Y[1] = c->cell[1];
        if (pu2 < 0 || pv2 < 0 ||
            !(infl__cdt_find_edge(c, pu2, pv2, &t2, &i2) || infl__cdt_find_edge(c, pv2, pu2, &t2, &i2)) ||
            !c->tc[3 * t2 + i2]) {
            r->failed = 2;
            return;
        }
        x2 = infl__rf_split_at(r, t2, i2, Y);
        if (x2 < 0) return;
        P = side <= 1 ? c->vpx : c->vpy; /* the vertex arrays may have moved */
        P[x] = x2;
        P[x2] = x;
    }
}

/* circumcentre or off-centre of triangle t */
static void infl__rf_steiner_point(const infl__rf *r, int32_t t, double *P) {
    const infl__cdt *c = r->c;
    const int32_t *v = c->tv + 3 * t;
    const double *a = c->xy + 2 * v[0], *b = c->xy + 2 * v[1], *d = c->xy + 2 * v[2];
    double bx = b[0] - a[0], by = b[1] - a[1], dx = d[0] - a[0], dy = d[1] - a[1];
    double bl = bx * bx + by * by, dl = dx * dx + dy * dy, den = 2.0 * (bx * dy - by * dx);
    double ux = (dy * bl - by * dl) / den, uy = (bx * dl - dx * bl) / den;
    P[0] = a[0] + ux;
    P[1] = a[1] + uy;
    if (r->o->offcenters && r->sin2 > 0.0) {
        double l[3];
        const double *q[3] = {a, b, d};
        int s, k;
        for (k = 0; k < 3; k++) {
            const double *e0 = q[(k + 1) % 3], *e1 = q[(k + 2) % 3];
            l[k] = (e0[0] - e1[0]) * (e0[0] - e1[0]) + (e0[1] - e1[1]) * (e0[1] - e1[1]);
        }
        s = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
        {
            const double *e0 = q[(s + 1) % 3], *e1 = q[(s + 2) % 3];
            double mx = 0.5 * (e0[0] + e1[0]), my = 0.5 * (e0[1] + e1[1]);
            double dist = hypot(P[0] - mx, P[1] - my), want = r->offc * sqrt(l[s]);
            if (dist > want && dist > 0.0) {
                P[0] = mx + (P[0] - mx) * (want / dist);
                P[1] = my + (P[1] - my) * (want / dist);
            }
        }
    }
}

static int infl__rf_pop(infl__rf *r, infl__rf_entry *out) {
    int k;
    for (k = 0; k <= INFL__RF_NB; k++) {
        infl__rf_bucket *B = &r->b[k];
        while (B->head < B->n) {
            infl__rf_entry e = B->e[B->head++];
            const int32_t *v = r->c->tv + 3 * e.t;
            if (!r->c->tdead[e.t] && v[0] == e.v0 && v[1] == e.v1 && v[2] == e.v2) { *out = e; return 1; }
        }
        B->head = B->n = 0;
    }
    return 0;
}

/* The cavity (r->cav, stamped) replaced by triangles (P, a, b) over its boundary
   edges a->b. Returns 1 done, 0 not applicable (caller inserts by flips), -1 no memory. */
static int infl__rf_bowyer_watson(infl__rf *r, const double *P) {
    infl__cdt *c = r->c;
    size_t ncav = r->cav.n, nb = 0, e, j;
    int32_t x, *T;
    if (ncav == 0 || ncav > 200) return 0;
    if (r->cap_bnd < 5 * (ncav + 2) &&
        !infl__grow(c->ctx, (void **)&r->bnd, sizeof(int32_t), &r->cap_bnd, 5 * (ncav + 2) + 8))
        return -1;
    if (r->cap_fan < ncav + 2 && !infl__grow(c->ctx, (void **)&r->fan, sizeof(int32_t), &r->cap_fan, ncav + 10)) return -1;
    for (e = 0; e < ncav; e++) {
        int32_t s = r->cav.a[e];
        int k;
        for (k = 0; k < 3; k++) {
            int32_t slot = 3 * s + k, f = c->tn[slot];
            int inside = f >= 0 && c->tstamp[f / 3] == c->stamp;
            if (inside && !c->tc[slot]) continue;
            if (inside) return 0; /* a constrained slit inside the cavity */
            if (nb + 1 > ncav + 2) return 0;
            r->bnd[5 * nb] = c->tv[3 * s + (k + 1) % 3];
            r->bnd[5 * nb + 1] = c->tv[3 * s + (k + 2) % 3];
            r->bnd[5 * nb + 2] = f;
            r->bnd[5 * nb + 3] = c->tc[slot];
            if (infl__orient2d(c->xy + 2 * r->bnd[5 * nb], c->xy + 2 * r->bnd[5 * nb + 1], P) <= 0.0) return 0;
            nb++;
        }
    }
    if (nb != ncav + 2) return 0;
    for (e = 0; e < nb; e++) {
        int32_t b = r->bnd[5 * e + 1], found = -1;
        for (j = 0; j < nb; j++) {
            if (j > e && r->bnd[5 * e] == r->bnd[5 * j]) return 0; /* pinched boundary */
            if (r->bnd[5 * j] == b) found = (int32_t)j;
        }
        if (found < 0) return 0;
        r->bnd[5 * e + 4] = found;
    }
    x = infl__cdt_add_vertex(c, P[0], P[1], INFL__CDT_V_FREE);
    if (x < 0) return -1;
    T = r->fan;
    for (e = 0; e < ncav; e++) T[e] = r->cav.a[e];
    for (e = ncav; e < nb; e++) {
        T[e] = infl__cdt_new_tri(c);
        if (T[e] < 0) return -1;
    }
    for (e = 0; e < nb; e++) {
        infl__cdt_set_tri(c, T[e], x, r->bnd[5 * e], r->bnd[5 * e + 1]);
        c->tdead[T[e]] = 0;
        infl__cdt_link(c, 3 * T[e], r->bnd[5 * e + 2], r->bnd[5 * e + 3]);
    }
    for (e = 0; e < nb; e++) infl__cdt_link(c, 3 * T[e] + 1, 3 * T[r->bnd[5 * e + 4]] + 2, 0);
    c->vtri[x] = T[0];
    c->last_tri = T[0];
    for (e = 0; e < nb; e++) infl__rf_touch(r, T[e]);
    return 1;
}

/* 1 inserted, 0 rejected (subsegments queued or nothing to do) */
static int infl__rf_insert_steiner(infl__rf *r, int32_t t0) {
    infl__cdt *c = r->c;
    double P[2];
    int32_t where = -1, edge = 0, x;
    int loc, rejected = 0;
    infl__rf_steiner_point(r, t0, P);
    if (!isfinite(P[0]) || !isfinite(P[1])) { c->report.unsplittable++; return 0; }
    loc = infl__cdt_locate(c, t0, P, 1, &where, &edge);
    if (loc == INFL__LOC_BLOCKED) {
        infl__rf_push_enc(r, c->tv[3 * (where / 3) + (where % 3 + 1) % 3], c->tv[3 * (where / 3) + (where % 3 + 2) % 3]);
        return 0;
    }
    if (loc == INFL__LOC_VERTEX || loc == INFL__LOC_FAIL || c->tdead[where]) { c->report.unsplittable++; return 0; }
    /* cavity: triangles whose circumcircle holds P, bounded by constrained edges */
    {
        size_t qh = 0;
        c->stamp++;
        if (c->stamp == INT32_MAX) { int32_t s; for (s = 0; s < c->nt; s++) c->tstamp[s] = 0; c->stamp = 1; }
        r->cav.n = 0;
        c->tstamp[where] = c->stamp;
        if (!infl__cdt_push(c->ctx, &r->cav, where)) { r->failed = 1; return 0; }
        if (loc == INFL__LOC_EDGE) {
            int32_t f = c->tn[3 * where + edge];
            if (c->tc[3 * where + edge]) {
                int32_t a = c->tv[3 * where + (edge + 1) % 3], b = c->tv[3 * where + (edge + 2) % 3];
                infl__rf_push_enc(r, a, b);
                return 0;
            }
            if (f >= 0) {
                c->tstamp[f / 3] = c->stamp;
                if (!infl__cdt_push(c->ctx, &r->cav, f / 3)) { r->failed = 1; return 0; }
            }
        }
        while (qh < r->cav.n) {
            int32_t s = r->cav.a[qh++];
            int k;
            for (k = 0; k < 3; k++) {
                int32_t e = 3 * s + k, f = c->tn[e];
                if (c->tc[e]) {
                    int32_t a = c->tv[3 * s + (k + 1) % 3], b = c->tv[3 * s + (k + 2) % 3];
                    if (infl__rf_encroaches(r, P, c->xy + 2 * a, c->xy + 2 * b)) {
                        infl__rf_push_enc(r, a, b);
                        rejected = 1;
                    }
                    continue;
                }
                if (f < 0 || c->tstamp[f / 3] == c->stamp || c->tdead[f / 3]) continue;
                {
                    const int32_t *v = c->tv + 3 * (f / 3);
                    if (infl__incircle(c->xy + 2 * v[0], c->xy + 2 * v[1], c->xy + 2 * v[2], P) > 0.0) {
                        c->tstamp[f / 3] = c->stamp;
                        if (!infl__cdt_push(c->ctx, &r->cav, f / 3)) { r->failed = 1; return 0; }
                    }
                }
            }
        }
        if (rejected) { r->cav.n = 0; return 0; }
    }
    /* Bowyer-Watson: replace the cavity by the fan from P (falls back to flips on
       any irregular cavity) */
    {
        int bw = infl__rf_bowyer_watson(r, P);
        r->cav.n = 0;
        if (bw < 0) { r->failed = 1; return 0; }
        if (bw > 0) { c->report.steiner++; return 1; }
    }
    x = infl__cdt_add_vertex(c, P[0], P[1], INFL__CDT_V_FREE);
    if (x < 0) { r->failed = 1; return 0; }
    if (loc == INFL__LOC_INSIDE) {
        if (!infl__cdt_split_tri(c, where, x, &r->st)) { r->failed = 1; return 0; }
    } else if (!infl__cdt_split_edge(c, where, edge, x, &r->st)) {
        r->failed = 1;
        return 0;
    }
    if (!infl__cdt_legalize(c, &r->st, infl__rf_touch, r)) { r->failed = 1; return 0; }
    c->report.steiner++;
    return 1;
}

infl_status infl__cdt_refine(infl__cdt *c, const infl__refine_opts *opts) {
    infl__rf r;
    infl__refine_opts def;
    infl_status status = INFL_OK;
    double theta, t0 = infl__seconds(), S;
    int32_t t;
    int64_t steps = 0;
    int k;
    if (!opts) { infl__refine_defaults(&def); opts = &def; }
    theta = opts->min_angle_deg;
    if (!(theta >= 0.0) || theta > 34.0)
        return infl__error(c->ctx, INFL_ERR_INVALID_ARGUMENT, "refine: minimum angle %g degrees outside [0, 34]", theta);
    if (!(opts->max_area >= 0.0) || !(opts->max_edge >= 0.0))
        return infl__error(c->ctx, INFL_ERR_INVALID_ARGUMENT, "refine: max area / edge must be >= 0");
    memset(&r, 0, sizeof r);
    r.c = c;
    r.o = opts;
    {
        double th = theta * 3.14159265358979323846 / 180.0, cs = cos(th);
        r.sin2 = theta > 0 ? sin(th) * sin(th) : 0.0;
        r.lens_mode = theta > 0;
        r.lens = (2.0 * cs * cs - 1.0) * (2.0 * cs * cs - 1.0);
        r.offc = theta > 0 ? 0.475 * sqrt((1.0 + cs) / (1.0 - cs)) : 0.0;
    }
    r.max_area = opts->max_area;
    r.max_edge2 = opts->max_edge * opts->max_edge;
    S = fmax(c->bbox[2] - c->bbox[0], c->bbox[3] - c->bbox[1]);
    r.minlen = fmax(4.0 * c->tol, 1e-13 * fmax(S, fmax(fabs(c->bbox[0]), fabs(c->bbox[1]))));
    /* initial queues */
    for (t = 0; t < c->nt; t++) {
        if (c->tdead[t]) continue;
        for (k = 0; k < 3; k++) {
            int32_t e = 3 * t + k;
            if (c->tc[e]) {
                int32_t a = c->tv[3 * t + (k + 1) % 3], b = c->tv[3 * t + (k + 2) % 3];
                if (infl__rf_encroaches(&r, c->xy + 2 * c->tv[e], c->xy + 2 * a, c->xy + 2 * b)) infl__rf_push_enc(&r, a, b);
            }
        }
        infl__rf_test_tri(&r, t);
    }
    for (;;) {
        infl__rf_entry e;
        if (r.failed) break;
        if (c->report.steiner > opts->max_steiner) {
            status = infl__error(c->ctx, INFL_ERR_NOT_CONVERGED,
                                 "refine: more than %lld Steiner points (cap); the angle bound %g or the size is too strict",
                                 (long long)opts->max_steiner, theta);
            break;
        }
        if ((++steps & 0xffff) == 0) {
            status = infl__progress(c->ctx, "refine", 0.0);
            if (status) break;
        }
        if (r.enc.n > 0) {
            int32_t v = r.enc.a[--r.enc.n], u = r.enc.a[--r.enc.n];
            infl__rf_split_subsegment(&r, u, v);
            infl__rf_flush_touched(&r);
            continue;
        }
        if (!infl__rf_pop(&r, &e)) break;
        if (!infl__rf_insert_steiner(&r, e.t)) {
            /* rejected: split the subsegments it encroaches, then retry the triangle
               only if that inserted something (no cycling on unsplittable ones) */
            int64_t before = c->report.steiner;
            while (r.enc.n > 0 && !r.failed) {
                int32_t v = r.enc.a[--r.enc.n], u = r.enc.a[--r.enc.n];
                infl__rf_split_subsegment(&r, u, v);
                infl__rf_flush_touched(&r);
            }
            if (c->report.steiner > before) infl__rf_test_tri(&r, e.t);
        }
        infl__rf_flush_touched(&r);
    }
    if (!status && r.failed == 1) status = infl__no_memory(c->ctx, "refinement");
    if (!status && r.failed == 2)
        status = infl__error(c->ctx, INFL_ERR_INTERNAL, "refine: periodic partner of a side subsegment is missing");
    /* report triangles left below the bound (input angles): sin^2 of the smallest angle */
    if (!status && theta > 0) {
        int32_t small = 0;
        double lim = r.sin2 * (1.0 - 1e-9);
        for (t = 0; t < c->nt; t++) {
            const int32_t *v = c->tv + 3 * t;
            const double *p0, *p1, *p2;
            double l0, l1, l2, cr, q2;
            if (c->tdead[t]) continue;
            p0 = c->xy + 2 * v[0]; p1 = c->xy + 2 * v[1]; p2 = c->xy + 2 * v[2];
            l0 = (p1[0] - p2[0]) * (p1[0] - p2[0]) + (p1[1] - p2[1]) * (p1[1] - p2[1]);
            l1 = (p2[0] - p0[0]) * (p2[0] - p0[0]) + (p2[1] - p0[1]) * (p2[1] - p0[1]);
            l2 = (p0[0] - p1[0]) * (p0[0] - p1[0]) + (p0[1] - p1[1]) * (p0[1] - p1[1]);
            cr = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
            q2 = cr * cr / (l0 * l1 * l2 / fmin(l0, fmin(l1, l2)));
            if (q2 < lim) small++;
        }
        c->report.small_input_angles = small;
    }
    for (k = 0; k <= INFL__RF_NB; k++) infl__free(c->ctx, r.b[k].e);
    infl__free(c->ctx, r.enc.a);
    infl__free(c->ctx, r.st.a);
    infl__free(c->ctx, r.cav.a);
    infl__free(c->ctx, r.bnd);
    infl__free(c->ctx, r.fan);
    infl__free(c->ctx, r.touched);
    c->report.seconds_refine = infl__seconds() - t0;
    return status;
}
