/* fab — small polyline helpers (lengths, points at arclength, sub-polylines,
   segment distance) and the growable arrays of paths and points. */
#include "fab.h"
#include <math.h>
#include <string.h>

double infl__fab_hypot(double dx, double dy) { return sqrt(dx * dx + dy * dy); }

double infl__fab_length(const double *xy, int32_t n, int closed) {
    double s = 0.0;
    int32_t k;
    for (k = 0; k + 1 < n; k++) s += infl__fab_hypot(xy[2 * k + 2] - xy[2 * k], xy[2 * k + 3] - xy[2 * k + 1]);
    if (closed && n > 1) s += infl__fab_hypot(xy[0] - xy[2 * n - 2], xy[1] - xy[2 * n - 1]);
    return s;
}

void infl__fab_paths_free(infl_ctx *ctx, infl__fab_paths *ps) {
    int32_t k;
    for (k = 0; k < ps->n; k++) infl__free(ctx, ps->p[k].xy);
    infl__free(ctx, ps->p);
    memset(ps, 0, sizeof *ps);
}

infl_status infl__fab_paths_push(infl_ctx *ctx, infl__fab_paths *ps, int32_t kind, int32_t source, int32_t closed,
                                 const double *xy, int32_t n) {
    infl__fab_path *p;
    if (!infl__grow(ctx, (void **)&ps->p, sizeof *ps->p, &ps->cap, (size_t)ps->n + 1))
        return infl__no_memory(ctx, "toolpath curves");
    p = &ps->p[ps->n];
    p->xy = INFL__NEW(ctx, double, 2 * (size_t)(n > 0 ? n : 1));
    if (!p->xy) return infl__no_memory(ctx, "toolpath curve points");
    if (n > 0) memcpy(p->xy, xy, sizeof(double) * 2 * (size_t)n);
    p->kind = kind;
    p->source = source;
    p->closed = closed;
    p->n = n;
    ps->n++;
    return INFL_OK;
}

infl_status infl__fab_points_push(infl_ctx *ctx, infl__fab_points *pts, double x, double y) {
    if (!infl__grow(ctx, (void **)&pts->xy, 2 * sizeof(double), &pts->cap, (size_t)pts->n + 1))
        return infl__no_memory(ctx, "toolpath report");
    pts->xy[2 * pts->n] = x;
    pts->xy[2 * pts->n + 1] = y;
    pts->n++;
    return INFL_OK;
}

double infl__fab_seg_dist(const double *p, const double *a, const double *b, double *t) {
    double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy, u = 0.0, c;
    if (l2 > 0.0) u = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2;
    if (t) *t = u;
    c = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    return infl__fab_hypot(p[0] - (a[0] + c * dx), p[1] - (a[1] + c * dy));
}

void infl__fab_point_at(const double *xy, int32_t n, int closed, double s, double *p) {
    int32_t segs = closed ? n : n - 1, k;
    double acc = 0.0;
    if (n <= 0) { p[0] = p[1] = 0.0; return; }
    if (s < 0.0) s = 0.0;
    for (k = 0; k < segs; k++) {
        const double *a = xy + 2 * k, *b = xy + 2 * ((k + 1) % n);
        double l = infl__fab_hypot(b[0] - a[0], b[1] - a[1]);
        if (acc + l >= s && l > 0.0) {
            double t = (s - acc) / l;
            p[0] = a[0] + t * (b[0] - a[0]);
            p[1] = a[1] + t * (b[1] - a[1]);
            return;
        }
        acc += l;
    }
    p[0] = xy[closed ? 0 : 2 * n - 2];
    p[1] = xy[closed ? 1 : 2 * n - 1];
}

/* Walks the polyline (twice around when closed, for wrapping) and keeps the piece
   between s0 and s1: interpolated end points and every vertex strictly between. */
infl_status infl__fab_extract(infl_ctx *ctx, const double *xy, int32_t n, int closed, double s0, double s1,
                              double **out, int32_t *out_n) {
    int32_t segs = closed ? 2 * n : n - 1, k, m = 0;
    double acc = 0.0, *o;
    *out = NULL;
    *out_n = 0;
    if (n < 2 || !(s1 > s0)) return infl__error(ctx, INFL_ERR_INTERNAL, "fab: empty piece %g..%g", s0, s1);
    o = INFL__NEW(ctx, double, 2 * ((size_t)segs + 3));
    if (!o) return infl__no_memory(ctx, "toolpath piece");
    infl__fab_point_at(xy, n, closed, s0, o);
    if (closed) { /* s0 in [0, L) so that the doubled walk reaches s1 */
        double L = infl__fab_length(xy, n, 1);
        if (L > 0.0 && s0 >= L) { s1 -= L * floor(s0 / L); s0 -= L * floor(s0 / L); infl__fab_point_at(xy, n, 1, s0, o); }
    }
    m = 1;
    for (k = 0; k < segs; k++) {
        const double *a = xy + 2 * (k % n), *b = xy + 2 * ((k + 1) % n);
        double l = infl__fab_hypot(b[0] - a[0], b[1] - a[1]);
        double sb = acc + l; /* arclength of vertex b */
        if (sb > s0 && sb < s1) {
            o[2 * m] = b[0];
            o[2 * m + 1] = b[1];
            m++;
        }
        if (sb >= s1) {
            double t = l > 0.0 ? (s1 - acc) / l : 0.0;
            o[2 * m] = a[0] + t * (b[0] - a[0]);
            o[2 * m + 1] = a[1] + t * (b[1] - a[1]);
            m++;
            break;
        }
        acc = sb; /* s1 past the end: the piece ends at the last vertex (added above) */
    }
    *out = o;
    *out_n = m;
    return INFL_OK;
}
