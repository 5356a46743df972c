/* sim — transfer of an inflated state from one rest mesh to another of the same sheet
   (coarse-to-fine starts): every vertex of the target rest mesh is located in a triangle of
   the source rest mesh (uniform grid of triangle bounding boxes), and its top and bottom
   positions are the barycentric interpolation of that triangle's deformed corners. Both
   meshes conform to the same fusing curves, so a target triangle on one side of a curve
   lies in source triangles on the same side and fused vertices (on the curves) interpolate
   along fused source edges, where top and bottom agree. Points outside the source mesh
   (a curved outline discretized differently) take the nearest triangle, barycentrics
   clamped. Linear interpolation keeps the mirror symmetry of a mirror-symmetric state
   exactly (negation commutes with it). */
#include "sim.h"
#include <math.h>
#include <string.h>

/* barycentric coordinates of p in triangle (a, b, c); returns the smallest one (>= 0 inside) */
static double infl__xfer_bary(const double *a, const double *b, const double *c, const double *p, double w[3]) {
    double d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (!(fabs(d) > 0)) { w[0] = 1; w[1] = w[2] = 0; return -INFINITY; }
    w[1] = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / d;
    w[2] = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / d;
    w[0] = 1 - w[1] - w[2];
    return fmin(w[0], fmin(w[1], w[2]));
}

infl_status infl_sim_transfer(infl_ctx *ctx, const infl_mesh *src, const double *src_top, const double *src_bottom,
                              const infl_mesh *dst, double *dst_top, double *dst_bottom) {
    if (!src || !dst || !src_top || !src_bottom || !dst_top || !dst_bottom || src->num_triangles < 1 ||
        src->num_vertices < 3 || !src->vertices || !src->triangles || dst->num_vertices < 1 || !dst->vertices)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "transfer: empty mesh or NULL positions");
    int32_t nt = src->num_triangles, nv = src->num_vertices;
    for (int64_t k = 0; k < 3 * (int64_t)nt; k++)
        if (src->triangles[k] < 0 || src->triangles[k] >= nv)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "transfer: source triangle %lld has vertex %d out of range",
                               (long long)(k / 3), (int)src->triangles[k]);
    double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
    for (int32_t v = 0; v < nv; v++)
        for (int c = 0; c < 2; c++) {
            double x = src->vertices[3 * (int64_t)v + c];
            if (!isfinite(x)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "transfer: source vertex %d not finite", (int)v);
            lo[c] = fmin(lo[c], x);
            hi[c] = fmax(hi[c], x);
        }
    /* grid of about one triangle per cell */
    double ext[2] = { fmax(hi[0] - lo[0], 1e-12), fmax(hi[1] - lo[1], 1e-12) };
    double cell = sqrt(ext[0] * ext[1] / nt);
    if (!(cell > 0)) cell = fmax(ext[0], ext[1]);
    int32_t gx = (int32_t)fmin(4096, fmax(1, ceil(ext[0] / cell))), gy = (int32_t)fmin(4096, fmax(1, ceil(ext[1] / cell)));
    double cx = ext[0] / gx, cy = ext[1] / gy;
    int64_t ncell = (int64_t)gx * gy;
    int64_t *start = INFL__NEW(ctx, int64_t, (size_t)ncell + 1);
    int32_t *box = INFL__NEW(ctx, int32_t, 4 * (size_t)nt);
    int32_t *items = NULL;
    infl_status st = INFL_OK;
    if (!start || !box) { st = infl__no_memory(ctx, "transfer grid"); goto done; }
    for (int pass = 0; pass < 2; pass++) {
        for (int32_t t = 0; t < nt; t++) {
            int32_t *b = box + 4 * (int64_t)t;
            if (pass == 0) {
                double tl[2] = { INFINITY, INFINITY }, th[2] = { -INFINITY, -INFINITY };
                for (int a = 0; a < 3; a++)
                    for (int c = 0; c < 2; c++) {
                        double x = src->vertices[3 * (int64_t)src->triangles[3 * (int64_t)t + a] + c];
                        tl[c] = fmin(tl[c], x);
                        th[c] = fmax(th[c], x);
                    }
                b[0] = (int32_t)fmin(gx - 1, fmax(0, floor((tl[0] - lo[0]) / cx)));
                b[1] = (int32_t)fmin(gy - 1, fmax(0, floor((tl[1] - lo[1]) / cy)));
                b[2] = (int32_t)fmin(gx - 1, fmax(0, floor((th[0] - lo[0]) / cx)));
                b[3] = (int32_t)fmin(gy - 1, fmax(0, floor((th[1] - lo[1]) / cy)));
            }
            for (int32_t j = b[1]; j <= b[3]; j++)
                for (int32_t i = b[0]; i <= b[2]; i++) {
                    int64_t c = (int64_t)j * gx + i;
                    if (pass == 0) start[c + 1]++;
                    else items[start[c]++] = t;
                }
        }
        if (pass == 0) {
            for (int64_t c = 0; c < ncell; c++) start[c + 1] += start[c];
            items = INFL__NEW(ctx, int32_t, (size_t)(start[ncell] > 0 ? start[ncell] : 1));
            if (!items) { st = infl__no_memory(ctx, "transfer grid"); goto done; }
        } else {
            for (int64_t c = ncell; c > 0; c--) start[c] = start[c - 1]; /* undo the cursor shift */
            start[0] = 0;
        }
    }
    for (int32_t v = 0; v < dst->num_vertices; v++) {
        const double *p = dst->vertices + 3 * (int64_t)v;
        if (!isfinite(p[0]) || !isfinite(p[1])) { st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "transfer: target vertex %d not finite", (int)v); goto done; }
        int32_t ci = (int32_t)fmin(gx - 1, fmax(0, floor((p[0] - lo[0]) / cx)));
        int32_t cj = (int32_t)fmin(gy - 1, fmax(0, floor((p[1] - lo[1]) / cy)));
        double best = -INFINITY, bw[3] = { 1, 0, 0 };
        int32_t bt = -1;
        /* rings of cells until a containing triangle is found (or the whole grid was seen) */
        for (int32_t r = 0; r <= (gx > gy ? gx : gy); r++) {
            for (int32_t j = cj - r; j <= cj + r; j++) {
                if (j < 0 || j >= gy) continue;
                for (int32_t i = ci - r; i <= ci + r; i++) {
                    if (i < 0 || i >= gx || (r > 0 && j != cj - r && j != cj + r && i != ci - r && i != ci + r)) continue;
                    int64_t c = (int64_t)j * gx + i;
                    for (int64_t k = start[c]; k < start[c + 1]; k++) {
                        const int32_t *tri = src->triangles + 3 * (int64_t)items[k];
                        double w[3];
                        double m = infl__xfer_bary(src->vertices + 3 * (int64_t)tri[0], src->vertices + 3 * (int64_t)tri[1],
                                                   src->vertices + 3 * (int64_t)tri[2], p, w);
                        if (m > best) { best = m; bt = items[k]; memcpy(bw, w, sizeof bw); }
                    }
                }
            }
            if (best >= -1e-9 || (bt >= 0 && r >= 2)) break;
        }
        if (bt < 0) { st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "transfer: no source triangle near vertex %d", (int)v); goto done; }
        if (best < 0) { /* outside: clamp */
            double s = 0;
            for (int a = 0; a < 3; a++) { bw[a] = fmax(bw[a], 0); s += bw[a]; }
            for (int a = 0; a < 3; a++) bw[a] = s > 0 ? bw[a] / s : 1.0 / 3;
        }
        const int32_t *tri = src->triangles + 3 * (int64_t)bt;
        for (int c = 0; c < 3; c++) {
            double t = 0, b = 0;
            for (int a = 0; a < 3; a++) {
                t += bw[a] * src_top[3 * (int64_t)tri[a] + c];
                b += bw[a] * src_bottom[3 * (int64_t)tri[a] + c];
            }
            dst_top[3 * (int64_t)v + c] = t;
            dst_bottom[3 * (int64_t)v + c] = b;
        }
    }
done:
    infl__free(ctx, start);
    infl__free(ctx, box);
    infl__free(ctx, items);
    return st;
}
