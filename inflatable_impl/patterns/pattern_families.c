/* patterns — the families of DESIGN §6 (parameters, bounds) and the curves of
   one cell (the quadrant, centred at the origin) at given parameters. */
#include "patterns.h"
#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const infl_pattern_family infl__pat_families[] = {
    {"tubes", 1, {"f", NULL, NULL}, {0.0, 0, 0}, {0.5, 0, 0}, {0.0, 0, 0}, 1.0, 0,
     "straight fusing lines along y through the cell centre; f > 0: fused strips of width f h"},
    {"cosine", 1, {"A", NULL, NULL}, {0.0, 0, 0}, {0.9, 0, 0}, {0.2, 0, 0}, 1.0, 0,
     "x = (A h / 2) cos(2 pi y / h), y in [-h/2, h/2]; A = 0 are tubes"},
    {"dash", 2, {"alpha", "l", NULL}, {0.0, 0.2, 0}, {M_PI / 4, 1.0, 0}, {M_PI / 8, 0.6, 0}, 1.0, 0,
     "one segment of length l h at angle alpha (rad) through the cell centre"},
    {"elliptic_holes", 3, {"theta_deg", "a", "b"}, {6.0, 0.02, 0.26}, {45.0, 0.18, 0.36}, {36.0, 0.1, 0.32}, 1.0, 0,
     "ellipse with semi-axes a h (x), b h (y) rotated by theta degrees, cut out at the cell centre, rim fused"},
    {"voronoi", 1, {"seed", NULL, NULL}, {0.0, 0, 0}, {4294967295.0, 0, 0}, {1.0, 0, 0}, 1.0, 1,
     "periodic Voronoi diagram of 5 random points (seed), edges shrunk to 1/3 about their midpoints"},
    {"three_star", 1, {"arm", NULL, NULL}, {0.1, 0, 0}, {0.5, 0, 0}, {0.3, 0, 0}, 1.7320508075688772, 0,
     "three arms at 120 degrees (length arm * h) at the vertices of a honeycomb; cell h x sqrt(3) h"},
};
#define INFL__PAT_NFAM ((int)(sizeof infl__pat_families / sizeof infl__pat_families[0]))

int infl_pattern_family_count(void) { return INFL__PAT_NFAM; }
const infl_pattern_family *infl_pattern_family_at(int index) {
    return index >= 0 && index < INFL__PAT_NFAM ? &infl__pat_families[index] : NULL;
}
const infl_pattern_family *infl_pattern_family_find(const char *name) {
    int i;
    if (!name) return NULL;
    for (i = 0; i < INFL__PAT_NFAM; i++)
        if (strcmp(infl__pat_families[i].name, name) == 0) return &infl__pat_families[i];
    /* aliases */
    if (strcmp(name, "elliptic") == 0 || strcmp(name, "ellipse") == 0) return &infl__pat_families[3];
    if (strcmp(name, "3star") == 0 || strcmp(name, "3-star") == 0) return &infl__pat_families[5];
    return NULL;
}

infl_status infl_pattern_check_params(infl_ctx *ctx, const infl_pattern_family *f, const double *p) {
    int i;
    if (!f) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern family is NULL");
    if (!p) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern %s: parameters are NULL", f->name);
    for (i = 0; i < f->num_params; i++) {
        double tol = 1e-9 * (fabs(f->upper[i]) + fabs(f->lower[i]) + 1.0);
        if (!isfinite(p[i]) || p[i] < f->lower[i] - tol || p[i] > f->upper[i] + tol)
            return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "pattern %s: parameter %d (%s) = %g outside [%g, %g]",
                               f->name, i + 1, f->param_names[i], p[i], f->lower[i], f->upper[i]);
        if (f->integer_params && p[i] != floor(p[i]))
            return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "pattern %s: parameter %d (%s) = %g is not an integer",
                               f->name, i + 1, f->param_names[i], p[i]);
    }
    return INFL_OK;
}

int infl__pat_add(infl__pat_curves *b, int kind, int closed, int32_t n, const double *xy) {
    infl_curve *c;
    if (b->failed) return 0;
    if (!infl__grow(b->ctx, (void **)&b->set->curves, sizeof(infl_curve), &b->cap, (size_t)b->set->num_curves + 1)) {
        b->failed = 1;
        return 0;
    }
    c = &b->set->curves[b->set->num_curves];
    memset(c, 0, sizeof *c);
    c->points = INFL__NEW(b->ctx, double, 2 * (size_t)n);
    if (!c->points) { b->failed = 1; return 0; }
    memcpy(c->points, xy, sizeof(double) * 2 * (size_t)n);
    c->kind = kind;
    c->closed = closed;
    c->num_points = n;
    b->set->num_curves++;
    return 1;
}

/* Liang-Barsky */
int infl__pat_add_clipped_segment(infl__pat_curves *b, const double *p, const double *q, const double *r) {
    double t0 = 0.0, t1 = 1.0, dx = q[0] - p[0], dy = q[1] - p[1], pp[4], qq[4], seg[4];
    int i;
    pp[0] = -dx; qq[0] = p[0] - r[0];
    pp[1] = dx;  qq[1] = r[2] - p[0];
    pp[2] = -dy; qq[2] = p[1] - r[1];
    pp[3] = dy;  qq[3] = r[3] - p[1];
    for (i = 0; i < 4; i++) {
        if (pp[i] == 0.0) {
            if (qq[i] < 0) return 1;
        } else {
            double t = qq[i] / pp[i];
            if (pp[i] < 0) { if (t > t0) t0 = t; }
            else if (t < t1) t1 = t;
        }
    }
    if (t1 - t0 <= 1e-9) return 1;
    seg[0] = p[0] + t0 * dx; seg[1] = p[1] + t0 * dy;
    seg[2] = p[0] + t1 * dx; seg[3] = p[1] + t1 * dy;
    /* snap to the sides (exact side coordinates help the periodic mesher) */
    for (i = 0; i < 2; i++) {
        double *pt = seg + 2 * i, eps = 1e-12 * (r[2] - r[0]);
        if (fabs(pt[0] - r[0]) < eps) pt[0] = r[0];
        if (fabs(pt[0] - r[2]) < eps) pt[0] = r[2];
        if (fabs(pt[1] - r[1]) < eps) pt[1] = r[1];
        if (fabs(pt[1] - r[3]) < eps) pt[1] = r[3];
    }
    return infl__pat_add(b, INFL_CURVE_FUSE, 0, 2, seg);
}

static int infl__pat_segments(double length, double seg, int min) {
    double n = ceil(length / seg);
    if (!(n >= min)) n = min;
    if (n > 100000) n = 100000;
    return (int)n;
}

/* curves of one cell in centred coordinates; the first curve is the rectangle */
static infl_status infl__pat_cell(infl__pat_curves *b, const infl_pattern_family *f, const double *p, double h,
                                  double seg) {
    double w = h, hh = f->aspect * h, rect[4] = {-0.5 * w, -0.5 * hh, 0.5 * w, 0.5 * hh};
    double outline[8] = {rect[0], rect[1], rect[2], rect[1], rect[2], rect[3], rect[0], rect[3]};
    infl__pat_add(b, INFL_CURVE_OUTLINE, 1, 4, outline);
    if (strcmp(f->name, "tubes") == 0) {
        if (p[0] <= 0.0) {
            double line[4] = {0.0, rect[1], 0.0, rect[3]};
            infl__pat_add(b, INFL_CURVE_FUSE, 0, 2, line);
        } else {
            double a = 0.5 * p[0] * h, strip[8] = {-a, rect[1], a, rect[1], a, rect[3], -a, rect[3]};
            infl__pat_add(b, INFL_CURVE_FUSED_REGION, 1, 4, strip);
        }
    } else if (strcmp(f->name, "cosine") == 0) {
        double amp = 0.5 * p[0] * h, len = h * (1.0 + 2.0 * p[0]);
        int n = infl__pat_segments(len, seg, 8), i;
        double *xy = INFL__NEW(b->ctx, double, 2 * (size_t)(n + 1));
        if (!xy) return infl__no_memory(b->ctx, "pattern curves");
        for (i = 0; i <= n; i++) {
            double y = -0.5 * h + h * i / n;
            xy[2 * i] = amp * cos(2.0 * M_PI * y / h);
            xy[2 * i + 1] = y;
        }
        xy[1] = rect[1];
        xy[2 * n + 1] = rect[3];
        infl__pat_add(b, INFL_CURVE_FUSE, 0, n + 1, xy);
        infl__free(b->ctx, xy);
    } else if (strcmp(f->name, "dash") == 0) {
        double l = 0.5 * p[1] * h, c = cos(p[0]), s = sin(p[0]);
        double a[2] = {-l * c, -l * s}, q[2] = {l * c, l * s};
        infl__pat_add_clipped_segment(b, a, q, rect);
    } else if (strcmp(f->name, "elliptic_holes") == 0) {
        double th = p[0] * M_PI / 180.0, a = p[1] * h, bb = p[2] * h, c = cos(th), s = sin(th);
        double per = M_PI * (3.0 * (a + bb) - sqrt((3.0 * a + bb) * (a + 3.0 * bb)));
        int n = infl__pat_segments(per, seg, 24), i;
        double *xy = INFL__NEW(b->ctx, double, 2 * (size_t)n);
        if (!xy) return infl__no_memory(b->ctx, "pattern curves");
        for (i = 0; i < n; i++) {
            double t = 2.0 * M_PI * i / n, ex = a * cos(t), ey = bb * sin(t);
            xy[2 * i] = c * ex - s * ey;
            xy[2 * i + 1] = s * ex + c * ey;
        }
        infl__pat_add(b, INFL_CURVE_HOLE, 1, n, xy);
        infl__free(b->ctx, xy);
    } else if (strcmp(f->name, "voronoi") == 0) {
        if (!infl__pat_voronoi(b, (uint64_t)p[0], h)) b->failed = 1;
    } else if (strcmp(f->name, "three_star") == 0) {
        /* honeycomb of edge e with vertical edges: the quadrant [0,w] x [0, 3e/2] (w = sqrt(3) e / 2)
           holds the vertices (0, e/2) and (w, e); arms along the honeycomb edges */
        double e = 2.0 * w / sqrt(3.0), arm = p[0] * h, ox = -0.5 * w, oy = -0.5 * hh;
        double v0[2] = {ox, oy + 0.5 * e}, v1[2] = {ox + w, oy + e};
        double c30 = 0.5 * sqrt(3.0);
        double a0[2] = {v0[0], v0[1] - arm}, a1[2] = {v0[0] + c30 * arm, v0[1] + 0.5 * arm};
        double b0[2] = {v1[0], v1[1] + arm}, b1[2] = {v1[0] - c30 * arm, v1[1] - 0.5 * arm};
        /* one curve per arm, so an arm on a mirror line is recognized as its own image */
        double arms[16] = {v0[0], v0[1], a0[0], a0[1], v0[0], v0[1], a1[0], a1[1],
                           v1[0], v1[1], b0[0], b0[1], v1[0], v1[1], b1[0], b1[1]};
        int k;
        for (k = 0; k < 4; k++) infl__pat_add(b, INFL_CURVE_FUSE, 0, 2, arms + 4 * k);
    } else {
        return infl__error(b->ctx, INFL_ERR_UNSUPPORTED, "pattern family %s has no geometry", f->name);
    }
    return b->failed ? infl__no_memory(b->ctx, "pattern curves") : INFL_OK;
}

static double infl__pat_seg(double h, double seg) { return seg > 0 ? seg : h / 25.0; }

infl_status infl_pattern_cell_curves(infl_ctx *ctx, const infl_pattern_family *f, const double *params, double h,
                                     double segment_length, infl_curve_set *out) {
    infl__pat_curves b;
    infl_status st;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern curves: out is NULL");
    memset(out, 0, sizeof *out);
    if ((st = infl_pattern_check_params(ctx, f, params))) return st;
    if (!(h > 0) || !isfinite(h)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern %s: cell size %g", f->name, h);
    b.ctx = ctx; b.set = out; b.cap = 0; b.failed = 0;
    st = infl__pat_cell(&b, f, params, h, infl__pat_seg(h, segment_length));
    if (st) infl_curve_set_free(ctx, out);
    return st;
}

/* does every point of curve c lie on the line coordinate[axis] == v? */
static int infl__pat_on_line(const infl_curve *c, int axis, double v, double tol) {
    int32_t i;
    for (i = 0; i < c->num_points; i++)
        if (fabs(c->points[2 * i + axis] - v) > tol) return 0;
    return 1;
}

infl_status infl_pattern_supercell_curves(infl_ctx *ctx, const infl_pattern_family *f, const double *params,
                                          double h, double segment_length, infl_curve_set *out) {
    infl_curve_set q;
    infl__pat_curves b;
    infl_status st;
    double w = h, hh, outline[8];
    int32_t k, i;
    int m;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern curves: out is NULL");
    memset(out, 0, sizeof *out);
    if ((st = infl_pattern_cell_curves(ctx, f, params, h, segment_length, &q))) return st;
    hh = f->aspect * h;
    b.ctx = ctx; b.set = out; b.cap = 0; b.failed = 0;
    outline[0] = -w; outline[1] = -hh; outline[2] = w; outline[3] = -hh;
    outline[4] = w; outline[5] = hh; outline[6] = -w; outline[7] = hh;
    infl__pat_add(&b, INFL_CURVE_OUTLINE, 1, 4, outline);
    for (m = 0; m < 4; m++) {
        double sx = (m & 1) ? -1.0 : 1.0, sy = (m & 2) ? -1.0 : 1.0;
        for (k = 1; k < q.num_curves; k++) {
            const infl_curve *c = &q.curves[k];
            double *xy = INFL__NEW(ctx, double, 2 * (size_t)c->num_points);
            if (!xy) { b.failed = 1; break; }
            for (i = 0; i < c->num_points; i++) {
                int32_t j = (sx * sy < 0 && c->closed) ? c->num_points - 1 - i : i; /* keep orientation */
                xy[2 * i] = sx * (c->points[2 * j] - 0.5 * w);
                xy[2 * i + 1] = sy * (c->points[2 * j + 1] - 0.5 * hh);
            }
            /* a curve on the internal mirror line is its own image: once */
            if (!((sx < 0 && infl__pat_on_line(c, 0, 0.5 * w, 1e-12 * w)) ||
                  (sy < 0 && infl__pat_on_line(c, 1, 0.5 * hh, 1e-12 * w))))
                infl__pat_add(&b, c->kind, c->closed, c->num_points, xy);
            infl__free(ctx, xy);
        }
    }
    infl_curve_set_free(ctx, &q);
    if (b.failed) {
        infl_curve_set_free(ctx, out);
        return infl__no_memory(ctx, "pattern curves");
    }
    return INFL_OK;
}
