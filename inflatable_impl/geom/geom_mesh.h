/* geom — meshes, adjacency, file formats, BVH closest points (internal).
   Other modules use this: topology (half-edges, boundary loops, components, one-rings),
   per-face normals and areas, and closest-point trees over meshes and polylines.
   The public part is geom_mesh_public.h (infl_mesh, read/write, check, public BVH). */
#ifndef INFL_GEOM_MESH_H
#define INFL_GEOM_MESH_H
#include "../core/core.h"

/* ---------------------------------------------------------------- half-edges
   Half-edge h = 3f + i of triangle f runs from triangles[h] to triangles[3f + (i+1)%3]
   (the corner table: corner h is also "vertex triangles[h] in face f"). */
static inline int32_t infl__he_face(int32_t h) { return h / 3; }
static inline int32_t infl__he_next(int32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
static inline int32_t infl__he_prev(int32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
static inline int32_t infl__he_from(const infl_mesh *m, int32_t h) { return m->triangles[h]; }
static inline int32_t infl__he_to(const infl_mesh *m, int32_t h) { return m->triangles[infl__he_next(h)]; }

enum {
    INFL__VERTEX_BOUNDARY = 1,     /* on a boundary edge */
    INFL__VERTEX_NONMANIFOLD = 2,  /* its triangles form more than one fan, or it is on a non-manifold edge */
    INFL__VERTEX_UNUSED = 4        /* referenced by no triangle */
};

typedef struct infl__mesh_topology {
    int32_t num_vertices, num_faces, num_edges;
    int32_t *opposite;        /* 3F: the half-edge of the same edge running the other way when the edge
                                 has exactly two half-edges and they run opposite ways; else -1 */
    int32_t *mate;            /* 3F: the other half-edge of an edge with exactly two (either direction); else -1 */
    int32_t *halfedge_edge;   /* 3F: undirected edge index */
    int32_t *edge_vertices;   /* 2E: smaller vertex, larger vertex */
    int32_t *edge_count;      /* E: half-edges on the edge (1 boundary, 2 interior, > 2 non-manifold) */
    int32_t *edge_halfedge;   /* E: the first half-edge of the edge */
    int32_t *vertex_corner_offsets; /* V+1: CSR of corners (half-edges leaving the vertex) */
    int32_t *vertex_corners;  /* 3F */
    uint8_t *vertex_flags;    /* V: INFL__VERTEX_* bits */
    int32_t num_boundary_edges, num_nonmanifold_edges, num_orientation_flips, num_nonmanifold_vertices;
    int32_t first_nonmanifold_edge, first_flipped_edge, first_nonmanifold_vertex; /* -1 if none */
    /* boundary loops: loop k is the half-edges loop_halfedges[loop_offsets[k] .. loop_offsets[k+1]),
       each starting where the previous ends; a loop closes as soon as it returns to its first
       vertex (so a boundary through a non-manifold vertex is split there), and a loop that
       meets an orientation flip may stay open */
    int32_t num_boundary_loops;
    int32_t *loop_offsets;    /* loops + 1 */
    int32_t *loop_halfedges;  /* num_boundary_edges */
    /* connected components through shared vertices */
    int32_t num_components;
    int32_t *face_component;  /* F */
    int32_t *vertex_component;/* V, -1 for unused vertices */
    int32_t num_used_vertices;
} infl__mesh_topology;

/* Builds everything above. Fails (INFL_ERR_INVALID_ARGUMENT, naming the triangle) on indices out of range. */
infl_status infl__mesh_topology_build(infl_ctx *ctx, const infl_mesh *mesh, infl__mesh_topology *topo);
void infl__mesh_topology_free(infl_ctx *ctx, infl__mesh_topology *topo);
/* V - E + F over used vertices */
int32_t infl__mesh_euler_characteristic(const infl__mesh_topology *topo);
/* Neighbours of vertex v into ring (capacity cap); returns their number (may exceed cap: then
   only cap are written). For a manifold vertex they are in counter-clockwise order (seen from
   the side the normals point to); on the boundary the ring starts and ends at the boundary
   neighbours. For a non-manifold vertex: each neighbour once, unordered. */
int32_t infl__mesh_vertex_ring(const infl__mesh_topology *topo, const infl_mesh *mesh, int32_t v,
                               int32_t *ring, int32_t cap);
/* Unit normal (zero for a degenerate face) and area of each triangle; either output may be NULL. */
void infl__mesh_face_normals(const infl_mesh *mesh, double *normals, double *areas);
/* Repeated index, or area <= 1e-14 * (longest edge)^2 (also catches non-finite positions). */
int infl__mesh_face_is_degenerate(const infl_mesh *mesh, int32_t f);
/* Checks counts, arrays and index ranges of a caller-built mesh (message names the triangle). */
infl_status infl__mesh_validate_arrays(infl_ctx *ctx, const infl_mesh *mesh, const char *what);

/* ---------------------------------------------------------------- BVH over boxes
   Median split on the longest axis of the centroids; leaves hold up to 4 primitives. */
typedef struct infl__bvh_node {
    double lo[3], hi[3];
    int32_t left;    /* inner: index of the left child (right = left + 1); leaf: -1 */
    int32_t first;   /* leaf: first index into prims */
    int32_t count;   /* leaf: number of prims */
    int32_t pad;
} infl__bvh_node;
typedef struct infl__bvh {
    int32_t num_nodes, num_prims;
    infl__bvh_node *nodes;
    int32_t *prims;  /* primitive ids in leaf order */
} infl__bvh;
/* boxes: 6 per primitive (lo xyz, hi xyz) */
infl_status infl__bvh_build(infl_ctx *ctx, int32_t num_prims, const double *boxes, infl__bvh *out);
void infl__bvh_free(infl_ctx *ctx, infl__bvh *bvh);
/* squared distance from p to the node's box */
double infl__bvh_box_dist2(const infl__bvh_node *node, const double p[3]);

/* Closest point of triangle (a, b, c) to p: writes the point and barycentrics (of a, b, c);
   returns the region: 0 interior, 1..3 vertex a, b, c, 4..6 edge ab, bc, ca. */
int infl__closest_point_triangle(const double p[3], const double a[3], const double b[3], const double c[3],
                                 double point[3], double bary[3]);
/* Closest point of segment (a, b): returns t in [0, 1]. */
double infl__closest_point_segment(const double p[3], const double a[3], const double b[3], double point[3]);

/* Closest-point tree over a mesh the caller keeps alive and unchanged (no copy). */
typedef struct infl__mesh_closest_tree {
    infl__bvh bvh;
    const infl_mesh *mesh;
    uint8_t *face_boundary;   /* F: bit i: edge i (corner i to i+1) on the boundary; bit 3+i: vertex i on the boundary */
    double *leaf_corners;     /* 9 per triangle in the BVH's leaf order (a copy, for memory locality) */
} infl__mesh_closest_tree;
infl_status infl__mesh_closest_tree_build(infl_ctx *ctx, const infl_mesh *mesh, infl__mesh_closest_tree *tree);
void infl__mesh_closest_tree_free(infl_ctx *ctx, infl__mesh_closest_tree *tree);
void infl__mesh_closest_tree_query(const infl__mesh_closest_tree *tree, const double query[3],
                                   infl_closest_point *out);

/* Closest-point tree over polylines the caller keeps alive (arguments as infl_polyline_bvh_build). */
typedef struct infl__polyline_tree {
    infl__bvh bvh;
    int32_t num_polylines;
    const int32_t *offsets;
    const double *points;
    int32_t *segment_polyline; /* per segment */
    int32_t *segment_start;    /* per segment: index of its first point (global) */
    int32_t *segment_end;      /* per segment: index of its second point (global) */
} infl__polyline_tree;
infl_status infl__polyline_tree_build(infl_ctx *ctx, int32_t num_polylines, const int32_t *offsets,
                                      const double *points, const int32_t *closed, infl__polyline_tree *tree);
void infl__polyline_tree_free(infl_ctx *ctx, infl__polyline_tree *tree);
void infl__polyline_tree_query(const infl__polyline_tree *tree, const double query[3], infl_polyline_closest *out);

/* ---------------------------------------------------------------- file formats (mesh_*.c) */
/* Writers into a text buffer (infl_mesh_write picks one by extension). */
infl_status infl__mesh_write_obj(infl_ctx *ctx, const infl_mesh *mesh, infl__buf *out);
infl_status infl__mesh_write_ply(infl_ctx *ctx, const infl_mesh *mesh, infl__buf *out);

#endif
