/* geom — infl_mesh_check: what is wrong with a mesh (degenerate faces, non-manifold
   edges and vertices, orientation flips), and its boundary loops, components and
   Euler characteristic. */
#include "geom_mesh.h"
#include <string.h>

infl_status infl_mesh_check(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh_report *report) {
    infl__mesh_topology t;
    infl_mesh_report r;
    infl_status s;
    int32_t f;
    if (!report) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_check: no report");
    memset(report, 0, sizeof *report);
    s = infl__mesh_topology_build(ctx, mesh, &t);
    if (s) return s;
    memset(&r, 0, sizeof r);
    r.num_vertices = mesh->num_vertices;
    r.num_triangles = mesh->num_triangles;
    r.num_edges = t.num_edges;
    r.num_unused_vertices = mesh->num_vertices - t.num_used_vertices;
    r.first_degenerate_face = -1;
    for (f = 0; f < mesh->num_triangles; f++)
        if (infl__mesh_face_is_degenerate(mesh, f) && r.num_degenerate_faces++ == 0) r.first_degenerate_face = f;
    r.num_nonmanifold_edges = t.num_nonmanifold_edges;
    r.nonmanifold_edge[0] = r.nonmanifold_edge[1] = -1;
    if (t.first_nonmanifold_edge >= 0) {
        r.nonmanifold_edge[0] = t.edge_vertices[2 * t.first_nonmanifold_edge];
        r.nonmanifold_edge[1] = t.edge_vertices[2 * t.first_nonmanifold_edge + 1];
    }
    r.num_nonmanifold_vertices = t.num_nonmanifold_vertices;
    r.nonmanifold_vertex = t.first_nonmanifold_vertex;
    r.num_orientation_flips = t.num_orientation_flips;
    r.flipped_edge[0] = r.flipped_edge[1] = -1;
    if (t.first_flipped_edge >= 0) {
        r.flipped_edge[0] = t.edge_vertices[2 * t.first_flipped_edge];
        r.flipped_edge[1] = t.edge_vertices[2 * t.first_flipped_edge + 1];
    }
    r.num_boundary_edges = t.num_boundary_edges;
    r.num_boundary_loops = t.num_boundary_loops;
    r.num_components = t.num_components;
    r.euler_characteristic = infl__mesh_euler_characteristic(&t);
    r.is_closed_manifold = mesh->num_triangles > 0 && r.num_boundary_edges == 0 && r.num_nonmanifold_edges == 0 &&
                           r.num_nonmanifold_vertices == 0 && r.num_orientation_flips == 0 && r.num_degenerate_faces == 0;
    infl__mesh_topology_free(ctx, &t);
    *report = r;
    return INFL_OK;
}

int infl_mesh_report_format(const infl_mesh_report *r, char *buf, size_t cap) {
    int n;
    if (!r || !buf || cap == 0) return 0;
    n = snprintf(buf, cap,
                 "%d vertices (%d unused), %d triangles, %d edges\n"
                 "%d degenerate faces (first %d)\n"
                 "%d non-manifold edges (first %d-%d)\n"
                 "%d non-manifold vertices (first %d)\n"
                 "%d orientation flips (first edge %d-%d)\n"
                 "%d boundary edges in %d loops\n"
                 "%d components, Euler characteristic %d%s\n",
                 r->num_vertices, r->num_unused_vertices, r->num_triangles, r->num_edges, r->num_degenerate_faces,
                 r->first_degenerate_face, r->num_nonmanifold_edges, r->nonmanifold_edge[0], r->nonmanifold_edge[1],
                 r->num_nonmanifold_vertices, r->nonmanifold_vertex, r->num_orientation_flips, r->flipped_edge[0],
                 r->flipped_edge[1], r->num_boundary_edges, r->num_boundary_loops, r->num_components,
                 r->euler_characteristic, r->is_closed_manifold ? ", closed manifold" : "");
    if (n < 0) return 0;
    return (size_t)n >= cap ? (int)cap - 1 : n;
}
