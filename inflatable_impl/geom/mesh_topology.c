/* geom — mesh topology: half-edge pairing (corner table with opposites), edges,
   boundary and non-manifold edges, orientation flips, vertex fans, ordered boundary
   loops, connected components, one-rings, face normals and areas. */
#include "geom_mesh.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

void infl__mesh_topology_free(infl_ctx *ctx, infl__mesh_topology *t) {
    if (!t) return;
    infl__free(ctx, t->opposite);
    infl__free(ctx, t->mate);
    infl__free(ctx, t->halfedge_edge);
    infl__free(ctx, t->edge_vertices);
    infl__free(ctx, t->edge_count);
    infl__free(ctx, t->edge_halfedge);
    infl__free(ctx, t->vertex_corner_offsets);
    infl__free(ctx, t->vertex_corners);
    infl__free(ctx, t->vertex_flags);
    infl__free(ctx, t->loop_offsets);
    infl__free(ctx, t->loop_halfedges);
    infl__free(ctx, t->face_component);
    infl__free(ctx, t->vertex_component);
    memset(t, 0, sizeof *t);
}

static int infl__topo_cmp64(const void *a, const void *b) {
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return x < y ? -1 : x > y;
}

static int32_t infl__topo_find(int32_t *parent, int32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/* walk the fan of vertex v from corner k out through half-edge exit_h, marking corners */
static void infl__topo_fan_walk(const infl_mesh *m, const int32_t *mate, uint8_t *visited, int32_t v, int32_t exit_h) {
    for (;;) {
        int32_t mh = mate[exit_h], kk;
        if (mh < 0) return;
        kk = m->triangles[mh] == v ? mh : infl__he_next(mh);
        if (m->triangles[kk] != v || visited[kk]) return;
        visited[kk] = 1;
        exit_h = mh == kk ? infl__he_prev(kk) : kk;
    }
}

infl_status infl__mesh_topology_build(infl_ctx *ctx, const infl_mesh *m, infl__mesh_topology *t) {
    int32_t V, F, H, v, h, e, i;
    int32_t *bucket_off = NULL, *fill = NULL, *parent = NULL, *bstart = NULL, *bhe = NULL;
    int64_t *keys = NULL;
    uint8_t *visited = NULL;
    infl_status s = infl__mesh_validate_arrays(ctx, m, "mesh topology");
    memset(t, 0, sizeof *t);
    if (s) return s;
    V = m->num_vertices;
    F = m->num_triangles;
    H = 3 * F;
    t->num_vertices = V;
    t->num_faces = F;
    t->first_nonmanifold_edge = t->first_flipped_edge = t->first_nonmanifold_vertex = -1;
    t->opposite = INFL__NEW(ctx, int32_t, H + 1);
    t->mate = INFL__NEW(ctx, int32_t, H + 1);
    t->halfedge_edge = INFL__NEW(ctx, int32_t, H + 1);
    t->vertex_corner_offsets = INFL__NEW(ctx, int32_t, V + 1);
    t->vertex_corners = INFL__NEW(ctx, int32_t, H + 1);
    t->vertex_flags = INFL__NEW(ctx, uint8_t, V + 1);
    t->face_component = INFL__NEW(ctx, int32_t, F + 1);
    t->vertex_component = INFL__NEW(ctx, int32_t, V + 1);
    bucket_off = INFL__NEW(ctx, int32_t, V + 1);
    fill = INFL__NEW(ctx, int32_t, V + 1);
    keys = INFL__NEW(ctx, int64_t, H + 1);
    visited = INFL__NEW(ctx, uint8_t, H + 1);
    parent = INFL__NEW(ctx, int32_t, V + 1);
    if (!t->opposite || !t->mate || !t->halfedge_edge || !t->vertex_corner_offsets || !t->vertex_corners ||
        !t->vertex_flags || !t->face_component || !t->vertex_component || !bucket_off || !fill || !keys || !visited || !parent)
        goto oom;
    /* corners per vertex (CSR) */
    for (h = 0; h < H; h++) t->vertex_corner_offsets[m->triangles[h] + 1]++;
    for (v = 0; v < V; v++) t->vertex_corner_offsets[v + 1] += t->vertex_corner_offsets[v];
    memcpy(fill, t->vertex_corner_offsets, (size_t)V * sizeof(int32_t));
    for (h = 0; h < H; h++) t->vertex_corners[fill[m->triangles[h]]++] = h;
    /* half-edges bucketed by their smaller vertex, sorted by the larger one */
    for (h = 0; h < H; h++) {
        int32_t a = infl__he_from(m, h), b = infl__he_to(m, h);
        bucket_off[(a < b ? a : b) + 1]++;
    }
    for (v = 0; v < V; v++) bucket_off[v + 1] += bucket_off[v];
    memcpy(fill, bucket_off, (size_t)V * sizeof(int32_t));
    for (h = 0; h < H; h++) {
        int32_t a = infl__he_from(m, h), b = infl__he_to(m, h);
        int32_t lo = a < b ? a : b, hi = a < b ? b : a;
        keys[fill[lo]++] = ((int64_t)hi << 32) | h;
    }
    for (v = 0; v < V; v++) {
        int32_t n = bucket_off[v + 1] - bucket_off[v];
        if (n > 1) qsort(keys + bucket_off[v], (size_t)n, sizeof(int64_t), infl__topo_cmp64);
    }
    /* edges: runs of equal (lo, hi) */
    t->edge_vertices = INFL__NEW(ctx, int32_t, 2 * (size_t)H + 2);
    t->edge_count = INFL__NEW(ctx, int32_t, H + 1);
    t->edge_halfedge = INFL__NEW(ctx, int32_t, H + 1);
    if (!t->edge_vertices || !t->edge_count || !t->edge_halfedge) goto oom;
    for (h = 0; h < H; h++) t->opposite[h] = t->mate[h] = -1;
    e = 0;
    for (v = 0; v < V; v++) {
        int32_t k = bucket_off[v], end = bucket_off[v + 1];
        while (k < end) {
            int32_t hi = (int32_t)(keys[k] >> 32), r = k, c;
            while (r < end && (int32_t)(keys[r] >> 32) == hi) r++;
            c = r - k;
            t->edge_vertices[2 * e] = v;
            t->edge_vertices[2 * e + 1] = hi;
            t->edge_count[e] = c;
            t->edge_halfedge[e] = (int32_t)(keys[k] & 0xffffffff);
            for (i = k; i < r; i++) t->halfedge_edge[keys[i] & 0xffffffff] = e;
            if (c == 1) {
                t->num_boundary_edges++;
            } else if (c == 2) {
                int32_t h0 = (int32_t)(keys[k] & 0xffffffff), h1 = (int32_t)(keys[k + 1] & 0xffffffff);
                t->mate[h0] = h1;
                t->mate[h1] = h0;
                if (infl__he_from(m, h0) == infl__he_to(m, h1)) {
                    t->opposite[h0] = h1;
                    t->opposite[h1] = h0;
                } else {
                    if (t->num_orientation_flips++ == 0) t->first_flipped_edge = e;
                }
            } else {
                if (t->num_nonmanifold_edges++ == 0) t->first_nonmanifold_edge = e;
                t->vertex_flags[v] |= INFL__VERTEX_NONMANIFOLD;
                t->vertex_flags[hi] |= INFL__VERTEX_NONMANIFOLD;
            }
            if (c == 1) {
                t->vertex_flags[v] |= INFL__VERTEX_BOUNDARY;
                t->vertex_flags[hi] |= INFL__VERTEX_BOUNDARY;
            }
            e++;
            k = r;
        }
    }
    t->num_edges = e;
    /* fans around each vertex */
    for (v = 0; v < V; v++) {
        int32_t fans = 0, k;
        if (t->vertex_corner_offsets[v] == t->vertex_corner_offsets[v + 1]) {
            t->vertex_flags[v] |= INFL__VERTEX_UNUSED;
            continue;
        }
        t->num_used_vertices++;
        for (k = t->vertex_corner_offsets[v]; k < t->vertex_corner_offsets[v + 1]; k++) {
            int32_t c = t->vertex_corners[k];
            if (visited[c]) continue;
            visited[c] = 1;
            fans++;
            infl__topo_fan_walk(m, t->mate, visited, v, c);
            infl__topo_fan_walk(m, t->mate, visited, v, infl__he_prev(c));
        }
        if (fans > 1) t->vertex_flags[v] |= INFL__VERTEX_NONMANIFOLD;
        if (t->vertex_flags[v] & INFL__VERTEX_NONMANIFOLD)
            if (t->num_nonmanifold_vertices++ == 0) t->first_nonmanifold_vertex = v;
    }
    /* boundary loops: boundary half-edges by start vertex, then walk */
    {
        int32_t nb = t->num_boundary_edges, filled = 0, loops = 0;
        t->loop_halfedges = INFL__NEW(ctx, int32_t, nb + 1);
        t->loop_offsets = INFL__NEW(ctx, int32_t, nb + 2);
        bstart = INFL__NEW(ctx, int32_t, V + 1);
        bhe = INFL__NEW(ctx, int32_t, nb + 1);
        if (!t->loop_halfedges || !t->loop_offsets || !bstart || !bhe) goto oom;
        for (h = 0; h < H; h++)
            if (t->edge_count[t->halfedge_edge[h]] == 1) bstart[infl__he_from(m, h) + 1]++;
        for (v = 0; v < V; v++) bstart[v + 1] += bstart[v];
        memcpy(fill, bstart, (size_t)V * sizeof(int32_t));
        for (h = 0; h < H; h++)
            if (t->edge_count[t->halfedge_edge[h]] == 1) bhe[fill[infl__he_from(m, h)]++] = h;
        memset(visited, 0, (size_t)(uint32_t)H + 1);
        memcpy(fill, bstart, (size_t)V * sizeof(int32_t)); /* per vertex: first entry that may be unvisited */
        for (i = 0; i < nb; i++) {
            int32_t cur = bhe[i];
            if (visited[cur]) continue;
            t->loop_offsets[loops] = filled;
            for (;;) {
                int32_t b = infl__he_to(m, cur), nxt = -1;
                visited[cur] = 1;
                t->loop_halfedges[filled++] = cur;
                if (b == infl__he_from(m, t->loop_halfedges[t->loop_offsets[loops]])) break; /* closed */
                while (fill[b] < bstart[b + 1] && visited[bhe[fill[b]]]) fill[b]++; /* amortized O(1) */
                if (fill[b] < bstart[b + 1]) nxt = bhe[fill[b]];
                if (nxt < 0) break;
                cur = nxt;
            }
            loops++;
        }
        t->loop_offsets[loops] = filled;
        t->num_boundary_loops = loops;
    }
    /* components through shared vertices */
    for (v = 0; v < V; v++) parent[v] = v;
    for (h = 0; h < H; h++) {
        int32_t a = infl__topo_find(parent, infl__he_from(m, h)), b = infl__topo_find(parent, infl__he_to(m, h));
        if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
    for (v = 0; v < V; v++) t->vertex_component[v] = -1;
    {
        int32_t *label = fill; /* reuse: label per root */
        for (v = 0; v < V; v++) label[v] = -1;
        for (i = 0; i < F; i++) {
            int32_t r = infl__topo_find(parent, m->triangles[3 * i]);
            if (label[r] < 0) label[r] = t->num_components++;
            t->face_component[i] = label[r];
        }
        for (v = 0; v < V; v++)
            if (!(t->vertex_flags[v] & INFL__VERTEX_UNUSED)) t->vertex_component[v] = label[infl__topo_find(parent, v)];
    }
    s = INFL_OK;
    goto done;
oom:
    infl__mesh_topology_free(ctx, t);
    s = infl__no_memory(ctx, "mesh topology");
done:
    infl__free(ctx, bucket_off);
    infl__free(ctx, fill);
    infl__free(ctx, keys);
    infl__free(ctx, visited);
    infl__free(ctx, parent);
    infl__free(ctx, bstart);
    infl__free(ctx, bhe);
    return s;
}

int32_t infl__mesh_euler_characteristic(const infl__mesh_topology *t) {
    return t->num_used_vertices - t->num_edges + t->num_faces;
}

int32_t infl__mesh_vertex_ring(const infl__mesh_topology *t, const infl_mesh *m, int32_t v, int32_t *ring, int32_t cap) {
    int32_t first = t->vertex_corner_offsets[v], last = t->vertex_corner_offsets[v + 1], count = 0, k, c0 = -1, c, steps;
    if (first == last) return 0;
    if (!(t->vertex_flags[v] & INFL__VERTEX_NONMANIFOLD)) {
        c0 = t->vertex_corners[first];
        if (t->vertex_flags[v] & INFL__VERTEX_BOUNDARY) { /* start where the out-edge is on the boundary */
            c0 = -1;
            for (k = first; k < last; k++)
                if (t->opposite[t->vertex_corners[k]] < 0 && t->edge_count[t->halfedge_edge[t->vertex_corners[k]]] == 1) {
                    c0 = t->vertex_corners[k];
                    break;
                }
        }
    }
    if (c0 >= 0) { /* counter-clockwise: corner -> opposite of its in-edge */
        c = c0;
        steps = 0;
        for (;;) {
            if (count < cap) ring[count] = infl__he_to(m, c);
            count++;
            steps++;
            if (t->opposite[infl__he_prev(c)] < 0) {
                if (count < cap) ring[count] = infl__he_from(m, infl__he_prev(c));
                count++;
                break;
            }
            c = t->opposite[infl__he_prev(c)];
            if (c == c0 || steps > last - first) break;
        }
        if (steps == last - first) return count;
        count = 0; /* the walk missed corners (flipped orientation): unordered below */
    }
    for (k = first; k < last; k++) {
        int32_t cands[2], j, q;
        c = t->vertex_corners[k];
        cands[0] = infl__he_to(m, c);
        cands[1] = infl__he_from(m, infl__he_prev(c));
        for (j = 0; j < 2; j++) {
            int dup = 0;
            if (cands[j] == v) continue;
            for (q = 0; q < count && q < cap; q++)
                if (ring[q] == cands[j]) { dup = 1; break; }
            if (dup) continue;
            if (count < cap) ring[count] = cands[j];
            count++;
        }
    }
    return count;
}

void infl__mesh_face_normals(const infl_mesh *m, double *normals, double *areas) {
    int32_t f;
    for (f = 0; f < m->num_triangles; f++) {
        const double *a = m->vertices + 3 * (size_t)m->triangles[3 * f], *b = m->vertices + 3 * (size_t)m->triangles[3 * f + 1],
                     *c = m->vertices + 3 * (size_t)m->triangles[3 * f + 2];
        double u[3], w[3], n[3], len;
        int k;
        for (k = 0; k < 3; k++) {
            u[k] = b[k] - a[k];
            w[k] = c[k] - a[k];
        }
        n[0] = u[1] * w[2] - u[2] * w[1];
        n[1] = u[2] * w[0] - u[0] * w[2];
        n[2] = u[0] * w[1] - u[1] * w[0];
        len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (areas) areas[f] = 0.5 * len;
        if (normals) {
            for (k = 0; k < 3; k++) normals[3 * f + k] = len > 0 ? n[k] / len : 0.0;
        }
    }
}
