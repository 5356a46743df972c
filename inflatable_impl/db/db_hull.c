/* db — planar convex hull and projection onto a convex polygon (for the hull of
   achievable reciprocal stretches used by the local-global flattening, §7, §8.1.1). */
#include "db.h"
#include <math.h>
#include <string.h>

static double infl__db_cross(const double *o, const double *a, const double *b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int infl__db_point_less(const double *a, const double *b) {
    return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
}

/* insertion-free sort of point indices (heap sort: no allocation beyond the index array) */
static void infl__db_sift(const double *xy, int32_t *idx, int32_t start, int32_t end) {
    int32_t root = start;
    while (2 * root + 1 <= end) {
        int32_t child = 2 * root + 1, sw = root;
        if (infl__db_point_less(xy + 2 * idx[sw], xy + 2 * idx[child])) sw = child;
        if (child + 1 <= end && infl__db_point_less(xy + 2 * idx[sw], xy + 2 * idx[child + 1])) sw = child + 1;
        if (sw == root) return;
        { int32_t t = idx[root]; idx[root] = idx[sw]; idx[sw] = t; }
        root = sw;
    }
}

int32_t infl_convex_hull_2d(infl_ctx *ctx, const double *xy, int32_t n, double *hull_xy) {
    int32_t *idx, *h, i, k = 0, t;
    if (n <= 0 || !ctx || !xy || !hull_xy) return 0;
    idx = INFL__NEW(ctx, int32_t, (size_t)n * 3);
    if (!idx) return -1;
    h = idx + n;
    for (i = 0; i < n; i++) idx[i] = i;
    for (i = n / 2 - 1; i >= 0; i--) infl__db_sift(xy, idx, i, n - 1);
    for (i = n - 1; i > 0; i--) {
        int32_t tmp = idx[0]; idx[0] = idx[i]; idx[i] = tmp;
        infl__db_sift(xy, idx, 0, i - 1);
    }
    /* Andrew's monotone chain; collinear points dropped */
    for (i = 0; i < n; i++) {
        while (k >= 2 && infl__db_cross(xy + 2 * h[k - 2], xy + 2 * h[k - 1], xy + 2 * idx[i]) <= 0) k--;
        h[k++] = idx[i];
    }
    for (i = n - 2, t = k + 1; i >= 0; i--) {
        while (k >= t && infl__db_cross(xy + 2 * h[k - 2], xy + 2 * h[k - 1], xy + 2 * idx[i]) <= 0) k--;
        h[k++] = idx[i];
    }
    if (k > 1) k--; /* the last point repeats the first */
    /* drop exact duplicates (all points equal) */
    if (k == 2 && xy[2 * h[0]] == xy[2 * h[1]] && xy[2 * h[0] + 1] == xy[2 * h[1] + 1]) k = 1;
    for (i = 0; i < k; i++) {
        hull_xy[2 * i] = xy[2 * h[i]];
        hull_xy[2 * i + 1] = xy[2 * h[i] + 1];
    }
    infl__free(ctx, idx);
    return k;
}

int infl_convex_polygon_project(const double *poly, int32_t m, double x, double y, double *px, double *py) {
    int32_t i;
    int inside = 1;
    double best = INFINITY, bx = x, by = y;
    if (m <= 0) { *px = x; *py = y; return 0; }
    if (m == 1) { *px = poly[0]; *py = poly[1]; return poly[0] == x && poly[1] == y; }
    for (i = 0; i < m; i++) {
        const double *a = poly + 2 * i, *b = poly + 2 * ((i + 1) % m);
        double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey, t, cx, cy, d2;
        if (ex * (y - a[1]) - ey * (x - a[0]) < 0) inside = 0;
        t = len2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / len2 : 0;
        if (t < 0) t = 0;
        if (t > 1) t = 1;
        cx = a[0] + t * ex;
        cy = a[1] + t * ey;
        d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        if (d2 < best) { best = d2; bx = cx; by = cy; }
    }
    if (inside && m >= 3) { *px = x; *py = y; return 1; }
    *px = bx;
    *py = by;
    return 0;
}
