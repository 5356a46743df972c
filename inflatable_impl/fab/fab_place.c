/* fab — placing the sheet on the bed: the convex hull of every weld point is rotated
   through rotation_steps angles in [0, 180 deg) (the bounding box of a rotation by
   a + 180 deg has the same size), and the sheet is translated so that its bounding
   box starts at (margin, margin). The input orientation is kept when it fits; else
   the angle with the largest slack is used; when none fits the error says how much
   room the best angle would need. */
#include "fab.h"
#include <math.h>
#include <string.h>

static int infl__fab_cmp_xy(const double *a, const double *b) {
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
    return 0;
}

static void infl__fab_sort_xy(double *p, double *tmp, size_t n) { /* merge sort of points */
    size_t width, i;
    for (width = 1; width < n; width *= 2) {
        for (i = 0; i < n; i += 2 * width) {
            size_t a = i, am = i + width < n ? i + width : n, b = am, bm = i + 2 * width < n ? i + 2 * width : n, o = i;
            while (a < am && b < bm) {
                const double *src = infl__fab_cmp_xy(p + 2 * b, p + 2 * a) < 0 ? p + 2 * (b++) : p + 2 * (a++);
                tmp[2 * o] = src[0];
                tmp[2 * o + 1] = src[1];
                o++;
            }
            while (a < am) { tmp[2 * o] = p[2 * a]; tmp[2 * o + 1] = p[2 * a + 1]; o++; a++; }
            while (b < bm) { tmp[2 * o] = p[2 * b]; tmp[2 * o + 1] = p[2 * b + 1]; o++; b++; }
        }
        memcpy(p, tmp, sizeof(double) * 2 * n);
    }
}

static double infl__fab_cross(const double *o, const double *a, const double *b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Andrew's monotone chain; hull written to h (capacity 2n+2 points), returns its size. */
static size_t infl__fab_hull(const double *p, size_t n, double *h) {
    size_t k = 0, i, t;
    if (n < 3) {
        memcpy(h, p, sizeof(double) * 2 * n);
        return n;
    }
    for (i = 0; i < n; i++) {
        while (k >= 2 && infl__fab_cross(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0) k--;
        h[2 * k] = p[2 * i];
        h[2 * k + 1] = p[2 * i + 1];
        k++;
    }
    for (i = n - 1, t = k + 1; i-- > 0;) {
        while (k >= t && infl__fab_cross(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0) k--;
        h[2 * k] = p[2 * i];
        h[2 * k + 1] = p[2 * i + 1];
        k++;
    }
    return k > 1 ? k - 1 : k;
}

static void infl__fab_rotated_box(const double *h, size_t n, double c, double s, double *box) {
    size_t i;
    box[0] = box[1] = 1e300;
    box[2] = box[3] = -1e300;
    for (i = 0; i < n; i++) {
        double x = c * h[2 * i] - s * h[2 * i + 1], y = s * h[2 * i] + c * h[2 * i + 1];
        if (x < box[0]) box[0] = x;
        if (y < box[1]) box[1] = y;
        if (x > box[2]) box[2] = x;
        if (y > box[3]) box[3] = y;
    }
}

infl_status infl__fab_place(infl_ctx *ctx, infl__fab_paths *ps, const infl_toolpath_opts *o, double *rotation_deg,
                            double *offset) {
    size_t total = 0, n = 0, nh, k;
    double *pts, *tmp, avail_w = o->bed_width_mm - 2.0 * o->margin_mm, avail_h = o->bed_height_mm - 2.0 * o->margin_mm;
    double best_angle = 0.0, best_slack = -1e300, box[4], best_box[4] = {0, 0, 0, 0};
    double deg = 3.14159265358979323846 / 180.0;
    int32_t i, steps = o->rotate ? (o->rotation_steps > 0 ? o->rotation_steps : 1) : 1, a;
    int fits = 0;
    *rotation_deg = 0.0;
    offset[0] = offset[1] = 0.0;
    for (i = 0; i < ps->n; i++) total += (size_t)ps->p[i].n;
    if (o->mirror_y)
        for (i = 0; i < ps->n; i++)
            for (k = 0; k < (size_t)ps->p[i].n; k++) ps->p[i].xy[2 * k + 1] = -ps->p[i].xy[2 * k + 1];
    if (total == 0) {
        offset[0] = offset[1] = o->margin_mm;
        return INFL_OK;
    }
    pts = INFL__NEW(ctx, double, 2 * total);
    tmp = INFL__NEW(ctx, double, 2 * (2 * total + 2));
    if (!pts || !tmp) {
        infl__free(ctx, pts);
        infl__free(ctx, tmp);
        return infl__no_memory(ctx, "toolpath placement");
    }
    for (i = 0; i < ps->n; i++) {
        memcpy(pts + 2 * n, ps->p[i].xy, sizeof(double) * 2 * (size_t)ps->p[i].n);
        n += (size_t)ps->p[i].n;
    }
    infl__fab_sort_xy(pts, tmp, n);
    nh = infl__fab_hull(pts, n, tmp);
    for (a = 0; a < steps; a++) {
        double ang = 180.0 * a / steps, w, h, slack;
        infl__fab_rotated_box(tmp, nh, cos(ang * deg), sin(ang * deg), box);
        w = box[2] - box[0];
        h = box[3] - box[1];
        slack = (avail_w - w) < (avail_h - h) ? (avail_w - w) : (avail_h - h);
        if (a == 0 && slack >= 0.0) { /* the sheet's own orientation fits: keep it */
            best_angle = 0.0;
            memcpy(best_box, box, sizeof box);
            fits = 1;
            break;
        }
        if (slack > best_slack + 1e-9) {
            best_slack = slack;
            best_angle = ang;
            memcpy(best_box, box, sizeof box);
        }
    }
    if (!fits && best_slack >= 0.0) fits = 1;
    infl__free(ctx, pts);
    infl__free(ctx, tmp);
    if (!fits) {
        double w = best_box[2] - best_box[0], h = best_box[3] - best_box[1];
        double ox = w - avail_w > 0 ? w - avail_w : 0, oy = h - avail_h > 0 ? h - avail_h : 0;
        return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS,
                           "toolpath: the welds need %.1f x %.1f mm (best of %d angles: %.2f deg) plus a %.1f mm margin; "
                           "the bed is %.1f x %.1f mm, so they are too large by %.1f mm in X and %.1f mm in Y",
                           w, h, (int)steps, best_angle, o->margin_mm, o->bed_width_mm, o->bed_height_mm, ox, oy);
    }
    {
        double c = cos(best_angle * deg), s = sin(best_angle * deg);
        if (best_angle == 0.0) { c = 1.0; s = 0.0; }
        offset[0] = o->margin_mm - best_box[0];
        offset[1] = o->margin_mm - best_box[1];
        for (i = 0; i < ps->n; i++)
            for (k = 0; k < (size_t)ps->p[i].n; k++) {
                double *q = ps->p[i].xy + 2 * k, x = q[0], y = q[1];
                q[0] = c * x - s * y + offset[0];
                q[1] = s * x + c * y + offset[1];
            }
        *rotation_deg = best_angle;
    }
    return INFL_OK;
}
