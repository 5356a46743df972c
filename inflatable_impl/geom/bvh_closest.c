/* geom — closest points on a triangle mesh and on polylines through a BVH
   (branch and bound: nearer child first, subtrees farther than the best so far skipped),
   and the public wrappers that own a copy of their input. */
#include "geom_mesh.h"
#include <math.h>
#include <string.h>

#define INFL__BVH_STACK 128

void infl__mesh_closest_tree_free(infl_ctx *ctx, infl__mesh_closest_tree *tree) {
    if (!tree) return;
    infl__bvh_free(ctx, &tree->bvh);
    infl__free(ctx, tree->face_boundary);
    infl__free(ctx, tree->leaf_corners);
    memset(tree, 0, sizeof *tree);
}

infl_status infl__mesh_closest_tree_build(infl_ctx *ctx, const infl_mesh *mesh, infl__mesh_closest_tree *tree) {
    infl__mesh_topology topo;
    double *boxes;
    int32_t f, i;
    infl_status s;
    memset(tree, 0, sizeof *tree);
    s = infl__mesh_validate_arrays(ctx, mesh, "closest-point tree");
    if (s) return s;
    for (i = 0; i < 3 * mesh->num_vertices; i++)
        if (!isfinite(mesh->vertices[i]))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "closest-point tree: vertex %d has a non-finite coordinate", i / 3);
    s = infl__mesh_topology_build(ctx, mesh, &topo);
    if (s) return s;
    boxes = INFL__NEW(ctx, double, 6 * (size_t)mesh->num_triangles + 1);
    tree->face_boundary = INFL__NEW(ctx, uint8_t, (size_t)mesh->num_triangles + 1);
    if (!boxes || !tree->face_boundary) {
        infl__free(ctx, boxes);
        infl__mesh_topology_free(ctx, &topo);
        infl__mesh_closest_tree_free(ctx, tree);
        return infl__no_memory(ctx, "closest-point tree");
    }
    for (f = 0; f < mesh->num_triangles; f++) {
        double *b = boxes + 6 * (size_t)f;
        int c, k;
        uint8_t bits = 0;
        for (k = 0; k < 3; k++) {
            b[k] = INFINITY;
            b[3 + k] = -INFINITY;
        }
        for (c = 0; c < 3; c++) {
            int32_t v = mesh->triangles[3 * f + c];
            const double *p = mesh->vertices + 3 * (size_t)v;
            for (k = 0; k < 3; k++) {
                if (p[k] < b[k]) b[k] = p[k];
                if (p[k] > b[3 + k]) b[3 + k] = p[k];
            }
            if (topo.edge_count[topo.halfedge_edge[3 * f + c]] == 1) bits |= (uint8_t)(1u << c);
            if (topo.vertex_flags[v] & INFL__VERTEX_BOUNDARY) bits |= (uint8_t)(8u << c);
        }
        tree->face_boundary[f] = bits;
    }
    infl__mesh_topology_free(ctx, &topo);
    s = infl__bvh_build(ctx, mesh->num_triangles, boxes, &tree->bvh);
    infl__free(ctx, boxes);
    if (s) {
        infl__mesh_closest_tree_free(ctx, tree);
        return s;
    }
    tree->leaf_corners = INFL__NEW(ctx, double, 9 * (size_t)mesh->num_triangles + 1);
    if (!tree->leaf_corners) {
        infl__mesh_closest_tree_free(ctx, tree);
        return infl__no_memory(ctx, "closest-point tree");
    }
    for (i = 0; i < mesh->num_triangles; i++) {
        const int32_t *t = mesh->triangles + 3 * (size_t)tree->bvh.prims[i];
        int c;
        for (c = 0; c < 3; c++) memcpy(tree->leaf_corners + 9 * (size_t)i + 3 * c, mesh->vertices + 3 * (size_t)t[c], 3 * sizeof(double));
    }
    tree->mesh = mesh;
    return INFL_OK;
}

void infl__mesh_closest_tree_query(const infl__mesh_closest_tree *tree, const double q[3], infl_closest_point *out) {
    const infl__bvh *bvh = &tree->bvh;
    const infl_mesh *m = tree->mesh;
    int32_t stack[INFL__BVH_STACK], top = 0;
    double best = INFINITY;
    int best_region = -1;
    memset(out, 0, sizeof *out);
    out->face = -1;
    out->vertex = -1;
    out->edge[0] = out->edge[1] = -1;
    out->distance = INFINITY;
    if (bvh->num_prims == 0) return;
    stack[top++] = 0;
    while (top > 0) {
        const infl__bvh_node *node = &bvh->nodes[stack[--top]];
        if (infl__bvh_box_dist2(node, q) >= best) continue;
        if (node->left < 0) {
            int32_t i;
            for (i = node->first; i < node->first + node->count; i++) {
                int32_t f = bvh->prims[i];
                const double *abc = tree->leaf_corners + 9 * (size_t)i;
                double pt[3], bary[3], d[3], d2;
                int region = infl__closest_point_triangle(q, abc, abc + 3, abc + 6, pt, bary);
                d[0] = pt[0] - q[0];
                d[1] = pt[1] - q[1];
                d[2] = pt[2] - q[2];
                d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if (d2 < best) {
                    best = d2;
                    best_region = region;
                    out->face = f;
                    memcpy(out->point, pt, sizeof pt);
                    memcpy(out->bary, bary, sizeof bary);
                }
            }
        } else {
            const infl__bvh_node *l = &bvh->nodes[node->left], *r = &bvh->nodes[node->left + 1];
            double dl = infl__bvh_box_dist2(l, q), dr = infl__bvh_box_dist2(r, q);
            if (top + 2 > INFL__BVH_STACK) continue; /* cannot happen for a median-split tree (depth < 40) */
            if (dl < dr) {
                if (dr < best) stack[top++] = node->left + 1;
                if (dl < best) stack[top++] = node->left;
            } else {
                if (dl < best) stack[top++] = node->left;
                if (dr < best) stack[top++] = node->left + 1;
            }
        }
    }
    out->distance = sqrt(best);
    if (out->face >= 0) {
        const int32_t *t = m->triangles + 3 * (size_t)out->face;
        uint8_t bits = tree->face_boundary[out->face];
        if (best_region >= 1 && best_region <= 3) {
            out->vertex = t[best_region - 1];
            out->on_boundary = (bits >> (3 + best_region - 1)) & 1;
        } else if (best_region >= 4) {
            int e = best_region - 4; /* 0: corners 0-1, 1: 1-2, 2: 2-0 */
            out->edge[0] = t[e];
            out->edge[1] = t[(e + 1) % 3];
            out->on_boundary = (bits >> e) & 1;
        }
    }
}

/* ---- polylines */
void infl__polyline_tree_free(infl_ctx *ctx, infl__polyline_tree *tree) {
    if (!tree) return;
    infl__bvh_free(ctx, &tree->bvh);
    infl__free(ctx, tree->segment_polyline);
    infl__free(ctx, tree->segment_start);
    infl__free(ctx, tree->segment_end);
    memset(tree, 0, sizeof *tree);
}

infl_status infl__polyline_tree_build(infl_ctx *ctx, int32_t num_polylines, const int32_t *offsets, const double *points,
                                      const int32_t *closed, infl__polyline_tree *tree) {
    int32_t k, nseg = 0, s_i = 0;
    double *boxes;
    infl_status s;
    memset(tree, 0, sizeof *tree);
    if (num_polylines < 0 || (num_polylines > 0 && !offsets))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "polyline tree: bad polyline count or offsets");
    for (k = 0; k < num_polylines; k++) {
        int32_t n = offsets[k + 1] - offsets[k];
        if (offsets[k] < 0 || n < 0 || (offsets[k + 1] > offsets[0] && !points))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "polyline tree: polyline %d: bad offsets", k);
        if (n == 0) continue;
        nseg += n == 1 ? 1 : n - 1 + ((closed && closed[k] && n >= 3) ? 1 : 0);
        if (nseg < 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "polyline tree: too many segments");
    }
    if (num_polylines > 0)
        for (k = 0; k < 3 * offsets[num_polylines]; k++)
            if (k >= 3 * offsets[0] && !isfinite(points[k]))
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "polyline tree: point %d has a non-finite coordinate", k / 3);
    tree->segment_polyline = INFL__NEW(ctx, int32_t, (size_t)nseg + 1);
    tree->segment_start = INFL__NEW(ctx, int32_t, (size_t)nseg + 1);
    tree->segment_end = INFL__NEW(ctx, int32_t, (size_t)nseg + 1);
    boxes = INFL__NEW(ctx, double, 6 * (size_t)nseg + 1);
    if (!tree->segment_polyline || !tree->segment_start || !tree->segment_end || !boxes) {
        infl__free(ctx, boxes);
        infl__polyline_tree_free(ctx, tree);
        return infl__no_memory(ctx, "polyline tree");
    }
    for (k = 0; k < num_polylines; k++) {
        int32_t a = offsets[k], n = offsets[k + 1] - a, j, segs;
        if (n == 0) continue;
        segs = n == 1 ? 1 : n - 1 + ((closed && closed[k] && n >= 3) ? 1 : 0);
        for (j = 0; j < segs; j++, s_i++) {
            int32_t p0 = a + j, p1 = n == 1 ? a : a + (j + 1) % n, c;
            tree->segment_polyline[s_i] = k;
            tree->segment_start[s_i] = p0;
            tree->segment_end[s_i] = p1;
            for (c = 0; c < 3; c++) {
                double x0 = points[3 * (size_t)p0 + c], x1 = points[3 * (size_t)p1 + c];
                boxes[6 * (size_t)s_i + c] = x0 < x1 ? x0 : x1;
                boxes[6 * (size_t)s_i + 3 + c] = x0 < x1 ? x1 : x0;
            }
        }
    }
    s = infl__bvh_build(ctx, nseg, boxes, &tree->bvh);
    infl__free(ctx, boxes);
    if (s) {
        infl__polyline_tree_free(ctx, tree);
        return s;
    }
    tree->num_polylines = num_polylines;
    tree->offsets = offsets;
    tree->points = points;
    return INFL_OK;
}

void infl__polyline_tree_query(const infl__polyline_tree *tree, const double q[3], infl_polyline_closest *out) {
    const infl__bvh *bvh = &tree->bvh;
    int32_t stack[INFL__BVH_STACK], top = 0;
    double best = INFINITY;
    memset(out, 0, sizeof *out);
    out->polyline = -1;
    out->segment = -1;
    out->distance = INFINITY;
    if (bvh->num_prims == 0) return;
    stack[top++] = 0;
    while (top > 0) {
        const infl__bvh_node *node = &bvh->nodes[stack[--top]];
        if (infl__bvh_box_dist2(node, q) >= best) continue;
        if (node->left < 0) {
            int32_t i;
            for (i = node->first; i < node->first + node->count; i++) {
                int32_t sg = bvh->prims[i];
                double pt[3], d[3], d2, t;
                t = infl__closest_point_segment(q, tree->points + 3 * (size_t)tree->segment_start[sg],
                                                tree->points + 3 * (size_t)tree->segment_end[sg], pt);
                d[0] = pt[0] - q[0];
                d[1] = pt[1] - q[1];
                d[2] = pt[2] - q[2];
                d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if (d2 < best) {
                    best = d2;
                    out->polyline = tree->segment_polyline[sg];
                    out->segment = tree->segment_start[sg] - tree->offsets[out->polyline];
                    out->t = t;
                    memcpy(out->point, pt, sizeof pt);
                }
            }
        } else {
            double dl = infl__bvh_box_dist2(&bvh->nodes[node->left], q), dr = infl__bvh_box_dist2(&bvh->nodes[node->left + 1], q);
            if (top + 2 > INFL__BVH_STACK) continue;
            if (dl < dr) {
                if (dr < best) stack[top++] = node->left + 1;
                if (dl < best) stack[top++] = node->left;
            } else {
                if (dl < best) stack[top++] = node->left;
                if (dr < best) stack[top++] = node->left + 1;
            }
        }
    }
    out->distance = sqrt(best);
}

/* ---- public wrappers (own copies of their input) */
struct infl_mesh_bvh {
    infl_mesh mesh;
    infl__mesh_closest_tree tree;
};

infl_status infl_mesh_bvh_build(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh_bvh **out) {
    infl_mesh_bvh *b;
    infl_status s;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_bvh_build: no output");
    *out = NULL;
    s = infl__mesh_validate_arrays(ctx, mesh, "infl_mesh_bvh_build");
    if (s) return s;
    b = INFL__NEW(ctx, infl_mesh_bvh, 1);
    if (!b) return infl__no_memory(ctx, "mesh BVH");
    b->mesh.num_vertices = mesh->num_vertices;
    b->mesh.num_triangles = mesh->num_triangles;
    b->mesh.vertices = INFL__NEW(ctx, double, 3 * (size_t)mesh->num_vertices + 1);
    b->mesh.triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)mesh->num_triangles + 1);
    if (!b->mesh.vertices || !b->mesh.triangles) {
        infl_mesh_free(ctx, &b->mesh);
        infl__free(ctx, b);
        return infl__no_memory(ctx, "mesh BVH");
    }
    memcpy(b->mesh.vertices, mesh->vertices, 3 * (size_t)mesh->num_vertices * sizeof(double));
    memcpy(b->mesh.triangles, mesh->triangles, 3 * (size_t)mesh->num_triangles * sizeof(int32_t));
    s = infl__mesh_closest_tree_build(ctx, &b->mesh, &b->tree);
    if (s) {
        infl_mesh_free(ctx, &b->mesh);
        infl__free(ctx, b);
        return s;
    }
    *out = b;
    return INFL_OK;
}

void infl_mesh_bvh_free(infl_ctx *ctx, infl_mesh_bvh *bvh) {
    if (!bvh) return;
    infl__mesh_closest_tree_free(ctx, &bvh->tree);
    infl_mesh_free(ctx, &bvh->mesh);
    infl__free(ctx, bvh);
}

void infl_mesh_bvh_closest(const infl_mesh_bvh *bvh, const double query[3], infl_closest_point *out) {
    if (!out) return;
    if (!bvh || !query) {
        memset(out, 0, sizeof *out);
        out->face = out->vertex = out->edge[0] = out->edge[1] = -1;
        out->distance = INFINITY;
        return;
    }
    infl__mesh_closest_tree_query(&bvh->tree, query, out);
}

struct infl_polyline_bvh {
    int32_t *offsets;
    double *points;
    infl__polyline_tree tree;
};

infl_status infl_polyline_bvh_build(infl_ctx *ctx, int32_t num_polylines, const int32_t *offsets, const double *points,
                                    const int32_t *closed, infl_polyline_bvh **out) {
    infl_polyline_bvh *b;
    infl_status s;
    int32_t k, npts;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_polyline_bvh_build: no output");
    *out = NULL;
    if (num_polylines < 0 || (num_polylines > 0 && !offsets))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_polyline_bvh_build: bad polyline count or offsets");
    for (k = 0; k < num_polylines; k++)
        if (offsets[k] < 0 || offsets[k + 1] < offsets[k])
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_polyline_bvh_build: polyline %d: decreasing offsets", k);
    npts = num_polylines > 0 ? offsets[num_polylines] : 0;
    if (npts > 0 && !points) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_polyline_bvh_build: no points");
    b = INFL__NEW(ctx, infl_polyline_bvh, 1);
    if (!b) return infl__no_memory(ctx, "polyline BVH");
    b->offsets = INFL__NEW(ctx, int32_t, (size_t)num_polylines + 1);
    b->points = INFL__NEW(ctx, double, 3 * (size_t)npts + 1);
    if (!b->offsets || !b->points) {
        infl__free(ctx, b->offsets);
        infl__free(ctx, b->points);
        infl__free(ctx, b);
        return infl__no_memory(ctx, "polyline BVH");
    }
    if (num_polylines > 0) memcpy(b->offsets, offsets, ((size_t)num_polylines + 1) * sizeof(int32_t));
    if (npts > 0) memcpy(b->points, points, 3 * (size_t)npts * sizeof(double));
    s = infl__polyline_tree_build(ctx, num_polylines, b->offsets, b->points, closed, &b->tree);
    if (s) {
        infl__free(ctx, b->offsets);
        infl__free(ctx, b->points);
        infl__free(ctx, b);
        return s;
    }
    *out = b;
    return INFL_OK;
}

void infl_polyline_bvh_free(infl_ctx *ctx, infl_polyline_bvh *bvh) {
    if (!bvh) return;
    infl__polyline_tree_free(ctx, &bvh->tree);
    infl__free(ctx, bvh->offsets);
    infl__free(ctx, bvh->points);
    infl__free(ctx, bvh);
}

void infl_polyline_bvh_closest(const infl_polyline_bvh *bvh, const double query[3], infl_polyline_closest *out) {
    if (!out) return;
    if (!bvh || !query) {
        memset(out, 0, sizeof *out);
        out->polyline = out->segment = -1;
        out->distance = INFINITY;
        return;
    }
    infl__polyline_tree_query(&bvh->tree, query, out);
}
