/* design — validation of a design target: an oriented 2-manifold with boundary,
   connected, genus 0 (disk or disk with holes). Messages name the element. */
#include "design.h"

infl_status infl_target_check(infl_ctx *ctx, const infl_mesh *target, infl_target_info *info) {
    infl__design_topology topo;
    infl_target_info r;
    infl_status st;
    int32_t v, t, loop;
    double lo[3], hi[3], longest = -1, total_area = 0;
    if (info) memset(info, 0, sizeof *info);
    st = infl__design_topology_build(ctx, target, &topo);
    if (st != INFL_OK) return st;
    memset(&r, 0, sizeof r);
    r.num_vertices = target->num_vertices;
    r.num_triangles = target->num_triangles;
    r.num_edges = topo.num_edges;
    r.num_boundary_loops = topo.num_boundary_loops;
    r.num_boundary_edges = topo.loop_start[topo.num_boundary_loops];
    r.euler_characteristic = r.num_vertices - r.num_edges + r.num_triangles;
    r.outer_loop = -1;
    for (v = 0; v < target->num_vertices; v++)
        if (topo.vertex_halfedge[v] < 0) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design target: vertex %d is not used by any triangle", v);
            goto done;
        }
    for (t = 0; t < target->num_triangles; t++) {
        double basis[6], grad[6];
        double area = infl__design_triangle_frame(target->vertices, target->triangles, t, basis, grad);
        const int32_t *c = target->triangles + 3 * t;
        /* zero area relative to the triangle's own size (1e-14 of its longest edge squared) */
        double e = 0;
        int k;
        for (k = 0; k < 3; k++) {
            const double *a = target->vertices + 3 * c[k], *b = target->vertices + 3 * c[(k + 1) % 3];
            double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
            if (d2 > e) e = d2;
        }
        if (!(area > 1e-14 * e) || !isfinite(area)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                             "design target: triangle %d (vertices %d, %d, %d) has zero area", t, c[0], c[1], c[2]);
            goto done;
        }
        total_area += area;
    }
    if (topo.num_components != 1) {
        int32_t first_other = -1;
        for (t = 0; t < target->num_triangles; t++)
            if (topo.triangle_component[t] != 0) { first_other = t; break; }
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                         "design target: %d connected components (triangle 0 and triangle %d are not connected); "
                         "the design needs one surface", topo.num_components, first_other);
        goto done;
    }
    if (topo.num_boundary_loops == 0) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                         "design target: closed surface (no boundary edge; Euler characteristic %d); "
                         "a sheet needs a disk-like target, possibly with holes", r.euler_characteristic);
        goto done;
    }
    r.genus = (2 - r.euler_characteristic - r.num_boundary_loops) / 2;
    if (r.genus != 0) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                         "design target: genus %d surface with %d boundary loops (Euler characteristic %d); "
                         "only disks with holes can be flattened without cuts",
                         r.genus, r.num_boundary_loops, r.euler_characteristic);
        goto done;
    }
    for (loop = 0; loop < topo.num_boundary_loops; loop++) {
        double len = 0;
        int32_t i;
        for (i = topo.loop_start[loop]; i < topo.loop_start[loop + 1]; i++) {
            int32_t h = topo.loop_halfedges[i];
            const double *a = target->vertices + 3 * infl__design_tail(target->triangles, h);
            const double *b = target->vertices + 3 * infl__design_head(target->triangles, h);
            len += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        }
        if (len > longest) { longest = len; r.outer_loop = loop; }
    }
    for (v = 0; v < 3; v++) lo[v] = hi[v] = target->vertices[v];
    for (v = 0; v < 3 * target->num_vertices; v++) {
        double x = target->vertices[v];
        if (x < lo[v % 3]) lo[v % 3] = x;
        if (x > hi[v % 3]) hi[v % 3] = x;
    }
    r.bbox_diagonal = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
    r.area = total_area;
    if (info) *info = r;
done:
    infl__design_topology_free(ctx, &topo);
    return st;
}
