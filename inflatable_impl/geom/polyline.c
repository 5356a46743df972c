/* geom/polyline.c — polyline toolkit: lengths, signed area, point in polygon,
   segment intersection (exact predicates), resampling at a spacing, Douglas-Peucker
   simplification, clipping against a convex polygon (triangles included), merging
   end points into networks. */
#include <math.h>
#include <string.h>

double infl__polyline_length(int32_t n, const double *xy, int closed) {
    double L = 0;
    int32_t i;
    for (i = 0; i + 1 < n; i++) L += hypot(xy[2 * i + 2] - xy[2 * i], xy[2 * i + 3] - xy[2 * i + 1]);
    if (closed && n > 2) L += hypot(xy[0] - xy[2 * n - 2], xy[1] - xy[2 * n - 1]);
    return L;
}

double infl__polygon_signed_area(int32_t n, const double *xy) {
    double A = 0;
    int32_t i;
    if (n < 3) return 0;
    for (i = 0; i < n; i++) {
        int32_t j = i + 1 == n ? 0 : i + 1;
        /* relative to the first point for accuracy */
        A += (xy[2 * i] - xy[0]) * (xy[2 * j + 1] - xy[1]) - (xy[2 * j] - xy[0]) * (xy[2 * i + 1] - xy[1]);
    }
    return 0.5 * A;
}

int infl__point_in_polygon(int32_t n, const double *xy, double x, double y) {
    int32_t i, j;
    int in = 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        double xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
        if ((yi > y) != (yj > y)) {
            double p[2] = {x, y}, lo[2], hi[2];
            /* orientation of the point against the edge taken upward */
            if (yi < yj) { lo[0] = xi; lo[1] = yi; hi[0] = xj; hi[1] = yj; }
            else { lo[0] = xj; lo[1] = yj; hi[0] = xi; hi[1] = yi; }
            if (infl__orient2d(lo, hi, p) > 0) in = !in;
        }
    }
    return in;
}

int infl__segment_intersect(const double *a, const double *b, const double *c, const double *d, double *xy) {
    double o1 = infl__orient2d(a, b, c), o2 = infl__orient2d(a, b, d);
    double o3 = infl__orient2d(c, d, a), o4 = infl__orient2d(c, d, b);
    if (o1 == 0 && o2 == 0) {
        /* collinear: overlap of the projections */
        double dx = b[0] - a[0], dy = b[1] - a[1];
        double tc = (c[0] - a[0]) * dx + (c[1] - a[1]) * dy, td = (d[0] - a[0]) * dx + (d[1] - a[1]) * dy;
        double L2 = dx * dx + dy * dy, lo = fmin(tc, td), hi = fmax(tc, td);
        if (hi < 0 || lo > L2) return 0;
        if (hi == 0 || lo == L2) {
            if (xy) { const double *p = hi == 0 ? a : b; xy[0] = p[0]; xy[1] = p[1]; }
            return 1;
        }
        return 2;
    }
    if ((o1 > 0 && o2 > 0) || (o1 < 0 && o2 < 0) || (o3 > 0 && o4 > 0) || (o3 < 0 && o4 < 0)) return 0;
    if (xy) {
        double s = o3 / (o3 - o4);
        if (o3 == o4) s = 0;
        xy[0] = a[0] + s * (b[0] - a[0]);
        xy[1] = a[1] + s * (b[1] - a[1]);
        if (o3 == 0) { xy[0] = a[0]; xy[1] = a[1]; }
        if (o4 == 0) { xy[0] = b[0]; xy[1] = b[1]; }
        if (o1 == 0) { xy[0] = c[0]; xy[1] = c[1]; }
        if (o2 == 0) { xy[0] = d[0]; xy[1] = d[1]; }
    }
    return 1;
}

static double infl__pl_turn_deg(const double *p, const double *q, const double *r) {
    double ux = q[0] - p[0], uy = q[1] - p[1], vx = r[0] - q[0], vy = r[1] - q[1];
    return fabs(atan2(ux * vy - uy * vx, ux * vx + uy * vy)) * 180.0 / 3.14159265358979323846;
}

infl_status infl__polyline_resample(infl_ctx *ctx, int32_t n, const double *xy, int closed, double spacing,
                                    double corner_deg, int32_t *out_n, double **out_xy) {
    int32_t m = closed ? n + 1 : n, i, cnt = 0, start = 0;
    size_t cap = 0;
    double *out = NULL, total;
    *out_n = 0;
    *out_xy = NULL;
    if (n < 1 || !(spacing > 0)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "resample: need points and a spacing > 0");
    total = infl__polyline_length(n, xy, closed);
    if (total / spacing > 1e8) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "resample: spacing %g gives too many points", spacing);
    if (!infl__grow(ctx, (void **)&out, 2 * sizeof(double), &cap, 1)) goto nomem;
    out[0] = xy[0];
    out[1] = xy[1];
    cnt = 1;
    /* runs between kept corners; each run split into equal pieces <= spacing */
    for (i = 1; i < m; i++) {
        int32_t j, pieces, k;
        double L = 0, step, acc = 0;
        if (i < m - 1 && !(corner_deg > 0 && infl__pl_turn_deg(xy + 2 * ((i - 1) % n), xy + 2 * (i % n),
                                                                xy + 2 * ((i + 1) % n)) > corner_deg))
            continue;
        for (j = start; j < i; j++)
            L += hypot(xy[2 * ((j + 1) % n)] - xy[2 * (j % n)], xy[2 * ((j + 1) % n) + 1] - xy[2 * (j % n) + 1]);
        pieces = (int32_t)ceil(L / spacing - 1e-9);
        if (pieces < 1) pieces = 1;
        step = L / pieces;
        if (!infl__grow(ctx, (void **)&out, 2 * sizeof(double), &cap, (size_t)cnt + (size_t)pieces + 1)) goto nomem;
        j = start;
        for (k = 1; k < pieces; k++) {
            double want = k * step, sl;
            const double *p, *q;
            for (;;) {
                p = xy + 2 * (j % n);
                q = xy + 2 * ((j + 1) % n);
                sl = hypot(q[0] - p[0], q[1] - p[1]);
                if (acc + sl >= want || j + 1 >= i) break;
                acc += sl;
                j++;
            }
            {
                double f = sl > 0 ? (want - acc) / sl : 0;
                if (f > 1) f = 1;
                if (f < 0) f = 0;
                out[2 * cnt] = p[0] + f * (q[0] - p[0]);
                out[2 * cnt + 1] = p[1] + f * (q[1] - p[1]);
                cnt++;
            }
        }
        out[2 * cnt] = xy[2 * (i % n)];
        out[2 * cnt + 1] = xy[2 * (i % n) + 1];
        cnt++;
        start = i;
    }
    if (closed && cnt > 1) cnt--; /* the last repeats the first */
    *out_n = cnt;
    *out_xy = out;
    return INFL_OK;
nomem:
    infl__free(ctx, out);
    return infl__no_memory(ctx, "resample");
}

infl_status infl__polyline_simplify(infl_ctx *ctx, int32_t n, const double *xy, double tol, uint8_t *keep) {
    int32_t *stack, sp = 0, i;
    if (n <= 0) return INFL_OK;
    for (i = 0; i < n; i++) keep[i] = 0;
    keep[0] = keep[n - 1] = 1;
    if (n <= 2) return INFL_OK;
    stack = INFL__NEW(ctx, int32_t, 2 * (size_t)n);
    if (!stack) return infl__no_memory(ctx, "simplify");
    stack[sp++] = 0;
    stack[sp++] = n - 1;
    while (sp > 0) {
        int32_t b = stack[--sp], a = stack[--sp], best = -1;
        double dmax = -1, dx = xy[2 * b] - xy[2 * a], dy = xy[2 * b + 1] - xy[2 * a + 1], L = hypot(dx, dy);
        for (i = a + 1; i < b; i++) {
            double px = xy[2 * i] - xy[2 * a], py = xy[2 * i + 1] - xy[2 * a + 1];
            double d = L > 0 ? fabs(px * dy - py * dx) / L : hypot(px, py);
            if (d > dmax) { dmax = d; best = i; }
        }
        if (best >= 0 && dmax > tol) {
            keep[best] = 1;
            stack[sp++] = a; stack[sp++] = best;
            stack[sp++] = best; stack[sp++] = b;
        }
    }
    infl__free(ctx, stack);
    return INFL_OK;
}

void infl__polyline_set_free(infl_ctx *ctx, infl__polyline_set *s) {
    infl__free(ctx, s->start);
    infl__free(ctx, s->xy);
    memset(s, 0, sizeof *s);
}

static int infl__pl_set_point(infl_ctx *ctx, infl__polyline_set *s, int32_t *npts, double x, double y) {
    if (!infl__grow(ctx, (void **)&s->xy, 2 * sizeof(double), &s->cap_pts, (size_t)*npts + 1)) return 0;
    s->xy[2 * *npts] = x;
    s->xy[2 * *npts + 1] = y;
    (*npts)++;
    return 1;
}

/* Cyrus-Beck clip of segment p->q against convex CCW polygon: [t0, t1] inside */
static int infl__pl_clip_segment(const double *p, const double *q, int32_t m, const double *poly, double *t0, double *t1) {
    int32_t i;
    double a = 0, b = 1;
    for (i = 0; i < m; i++) {
        const double *u = poly + 2 * i, *w = poly + 2 * ((i + 1) % m);
        double ex = w[0] - u[0], ey = w[1] - u[1];
        /* inside: cross(e, x - u) >= 0 */
        double fp = ex * (p[1] - u[1]) - ey * (p[0] - u[0]), fq = ex * (q[1] - u[1]) - ey * (q[0] - u[0]);
        if (fp < 0 && fq < 0) return 0;
        if (fp >= 0 && fq >= 0) continue;
        {
            double t = fp / (fp - fq);
            if (fp < 0) { if (t > a) a = t; }
            else if (t < b) b = t;
        }
        if (a > b) return 0;
    }
    *t0 = a;
    *t1 = b;
    return 1;
}

infl_status infl__polyline_clip_convex(infl_ctx *ctx, int32_t n, const double *xy, int closed, int32_t m,
                                       const double *poly, infl__polyline_set *s) {
    int32_t nseg = closed ? n : n - 1, i, npts, open = 0;
    if (m < 3 || n < 2) return INFL_OK;
    if (!s->start) {
        if (!infl__grow(ctx, (void **)&s->start, sizeof(int32_t), &s->cap_lines, 1)) return infl__no_memory(ctx, "clip");
        s->start[0] = 0;
        s->num = 0;
    }
    npts = s->start[s->num];
    for (i = 0; i < nseg; i++) {
        const double *p = xy + 2 * i, *q = xy + 2 * ((i + 1) % n);
        double t0, t1;
        if (!infl__pl_clip_segment(p, q, m, poly, &t0, &t1)) { if (open) { open = 0; } continue; }
        if (!open || t0 > 0) {
            if (open) open = 0;
            /* close the previous piece and begin a new one */
            if (npts > s->start[s->num]) {
                if (!infl__grow(ctx, (void **)&s->start, sizeof(int32_t), &s->cap_lines, (size_t)s->num + 2)) goto nomem;
                s->num++;
                s->start[s->num] = npts;
            }
            if (!infl__pl_set_point(ctx, s, &npts, p[0] + t0 * (q[0] - p[0]), p[1] + t0 * (q[1] - p[1]))) goto nomem;
        }
        if (!infl__pl_set_point(ctx, s, &npts, p[0] + t1 * (q[0] - p[0]), p[1] + t1 * (q[1] - p[1]))) goto nomem;
        open = t1 >= 1.0;
        if (!open) {
            if (!infl__grow(ctx, (void **)&s->start, sizeof(int32_t), &s->cap_lines, (size_t)s->num + 2)) goto nomem;
            s->num++;
            s->start[s->num] = npts;
        }
    }
    if (npts > s->start[s->num]) {
        if (!infl__grow(ctx, (void **)&s->start, sizeof(int32_t), &s->cap_lines, (size_t)s->num + 2)) goto nomem;
        s->num++;
        s->start[s->num] = npts;
    }
    return INFL_OK;
nomem:
    return infl__no_memory(ctx, "clip");
}

infl_status infl__polyline_network(infl_ctx *ctx, int32_t num, const infl__polyline *lines, double tol,
                                   int32_t *node, int32_t *num_nodes, double **nodes) {
    int32_t ne = 2 * num, i, j, nn = 0, *rep = INFL__NEW(ctx, int32_t, ne ? ne : 1), *cnt;
    double *pos = INFL__NEW(ctx, double, 2 * (size_t)(ne ? ne : 1));
    *num_nodes = 0;
    *nodes = NULL;
    if (!rep || !pos) { infl__free(ctx, rep); infl__free(ctx, pos); return infl__no_memory(ctx, "network"); }
    for (i = 0; i < num; i++) {
        const infl__polyline *l = lines + i;
        int32_t last = l->num_points > 0 ? l->num_points - 1 : 0;
        pos[4 * i] = l->num_points ? l->xy[0] : 0;
        pos[4 * i + 1] = l->num_points ? l->xy[1] : 0;
        pos[4 * i + 2] = l->num_points ? l->xy[2 * last] : 0;
        pos[4 * i + 3] = l->num_points ? l->xy[2 * last + 1] : 0;
    }
    /* union-find over end points closer than tol (quadratic in ends; networks are small) */
    for (i = 0; i < ne; i++) rep[i] = i;
    for (i = 0; i < ne; i++)
        for (j = i + 1; j < ne; j++) {
            double dx = pos[2 * i] - pos[2 * j], dy = pos[2 * i + 1] - pos[2 * j + 1];
            if (dx * dx + dy * dy <= tol * tol) {
                int32_t a = i, b = j;
                while (rep[a] != a) a = rep[a];
                while (rep[b] != b) b = rep[b];
                if (a != b) rep[b < a ? a : b] = b < a ? b : a;
            }
        }
    cnt = INFL__NEW(ctx, int32_t, ne ? ne : 1);
    *nodes = INFL__NEW(ctx, double, 2 * (size_t)(ne ? ne : 1));
    if (!cnt || !*nodes) { infl__free(ctx, rep); infl__free(ctx, pos); infl__free(ctx, cnt); infl__free(ctx, *nodes); *nodes = NULL; return infl__no_memory(ctx, "network"); }
    for (i = 0; i < ne; i++) {
        int32_t a = i;
        while (rep[a] != a) a = rep[a];
        if (a == i) { node[i] = nn++; }
        else node[i] = node[a];
        (*nodes)[2 * node[i]] += pos[2 * i];
        (*nodes)[2 * node[i] + 1] += pos[2 * i + 1];
        cnt[node[i]]++;
    }
    for (i = 0; i < nn; i++) { (*nodes)[2 * i] /= cnt[i]; (*nodes)[2 * i + 1] /= cnt[i]; }
    *num_nodes = nn;
    infl__free(ctx, rep); infl__free(ctx, pos); infl__free(ctx, cnt);
    return INFL_OK;
}
