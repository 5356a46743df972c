/* design — the points the shape optimization fits the fused vertices to: the closest
   target point, except on the sheet's outline, whose vertices go to the closest point of
   the target's boundary (inverse-design-reference §4.2: closest point on the target
   boundary polyline for wall vertices on the sheet boundary). A rim point could otherwise
   overshoot the target's edge, or stay inside it, at no cost. */
#include "design.h"
#include "../geom/geom.h"
#include <math.h>
#include <string.h>

/* the target's boundary edges (halfedges without a twin) as segments, 6 doubles each */
infl_status infl__fit_targets_init(infl_ctx *ctx, const infl_mesh *target, const infl_mesh_bvh *bvh, infl__fit_targets *f) {
    infl__design_topology topo;
    memset(f, 0, sizeof *f);
    f->bvh = bvh;
    infl_status st = infl__design_topology_build(ctx, target, &topo);
    if (st != INFL_OK) return st;
    int32_t n = 0;
    for (int32_t h = 0; h < 3 * topo.num_triangles; h++) n += topo.twin[h] < 0;
    if (n > 0) {
        f->rim = INFL__NEW(ctx, double, 6 * (size_t)n);
        if (!f->rim) {
            infl__design_topology_free(ctx, &topo);
            return infl__no_memory(ctx, "shape optimization");
        }
        for (int32_t h = 0; h < 3 * topo.num_triangles; h++) {
            if (topo.twin[h] >= 0) continue;
            double *seg = f->rim + 6 * (size_t)f->num_rim++;
            memcpy(seg, target->vertices + 3 * (size_t)infl__design_tail(target->triangles, h), 3 * sizeof(double));
            memcpy(seg + 3, target->vertices + 3 * (size_t)infl__design_head(target->triangles, h), 3 * sizeof(double));
        }
    }
    infl__design_topology_free(ctx, &topo);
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
        double p[3];
        (void)infl__closest_point_segment(q, f->rim + 6 * (size_t)i, f->rim + 6 * (size_t)i + 3, p);
        double dist = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
        if (dist < best) {
            best = dist;
            memcpy(out, p, sizeof p);
        }
    }
}
