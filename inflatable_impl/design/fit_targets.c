/* design — the points the shape optimization fits the fused vertices to: the closest
   target point, except on the sheet's outline, whose vertices go to the closest point of
   the target's boundary (inverse-design-reference §4.2: closest point on the target
   boundary polyline for wall vertices on the sheet boundary). A rim point could otherwise
   overshoot the target's edge, or stay inside it, at no cost. */
#include "design.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int infl__fit_key_cmp(const void *a, const void *b) {
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* the target's boundary edges (used by one triangle only) as segments, 6 doubles each */
infl_status infl__fit_targets_init(infl_ctx *ctx, const infl_mesh *target, const infl_mesh_bvh *bvh, infl__fit_targets *f) {
    int64_t ne = 3 * (int64_t)target->num_triangles, nv = target->num_vertices;
    memset(f, 0, sizeof *f);
    f->bvh = bvh;
    int64_t *key = INFL__NEW(ctx, int64_t, (size_t)(ne > 0 ? ne : 1));
    if (!key) return infl__no_memory(ctx, "shape optimization");
    for (int64_t e = 0; e < ne; e++) {
        int64_t a = target->triangles[e], b = target->triangles[e % 3 == 2 ? e - 2 : e + 1];
        key[e] = a < b ? a * nv + b : b * nv + a;
    }
    qsort(key, (size_t)ne, sizeof *key, infl__fit_key_cmp);
    int32_t n = 0;
    for (int64_t e = 0; e < ne;) {
        int64_t g = e;
        while (g < ne && key[g] == key[e]) g++;
        if (g - e == 1) key[n++] = key[e];
        e = g;
    }
    if (n > 0) {
        f->rim = INFL__NEW(ctx, double, 6 * (size_t)n);
        if (!f->rim) { infl__free(ctx, key); return infl__no_memory(ctx, "shape optimization"); }
        for (int32_t i = 0; i < n; i++) {
            memcpy(f->rim + 6 * (size_t)i, target->vertices + 3 * (key[i] / nv), 3 * sizeof(double));
            memcpy(f->rim + 6 * (size_t)i + 3, target->vertices + 3 * (key[i] % nv), 3 * sizeof(double));
        }
        f->num_rim = n;
    }
    infl__free(ctx, key);
    return INFL_OK;
}

void infl__fit_targets_free(infl_ctx *ctx, infl__fit_targets *f) {
    infl__free(ctx, f->rim);
    memset(f, 0, sizeof *f);
}

/* the fit point of q: on the target's boundary when on_outline (and the target has one),
   else the closest target point */
void infl__fit_targets_point(const infl__fit_targets *f, int on_outline, const double q[3], double out[3]) {
    if (!on_outline || f->num_rim == 0) {
        infl_closest_point cp;
        infl_mesh_bvh_closest(f->bvh, q, &cp);
        memcpy(out, cp.point, 3 * sizeof(double));
        return;
    }
    double best = INFINITY;
    for (int32_t i = 0; i < f->num_rim; i++) {
        const double *a = f->rim + 6 * (size_t)i, *b = a + 3;
        double d[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        double t = dd > 0 ? ((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1] + (q[2] - a[2]) * d[2]) / dd : 0;
        t = fmin(1, fmax(0, t));
        double p[3] = { a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2] };
        double dist = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
        if (dist < best) {
            best = dist;
            memcpy(out, p, sizeof p);
        }
    }
}
