/* design — halfedge topology of a triangle mesh (twins, edges, vertex fans,
   boundary loops, components) with the manifold and orientation checks the
   target validation reports. */
#include "design.h"
#include <stdlib.h>

typedef struct infl__design_hkey {
    int64_t key;   /* min * V + max */
    int32_t half;
} infl__design_hkey;

static int infl__design_hkey_cmp(const void *pa, const void *pb) {
    const infl__design_hkey *a = (const infl__design_hkey *)pa, *b = (const infl__design_hkey *)pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return (a->half > b->half) - (a->half < b->half);
}

const double *infl__design_vertex_attribute(const infl_mesh *mesh, const char *name) {
    for (int32_t k = 0; k < mesh->num_attributes; k++) {
        const infl_mesh_attribute *a = &mesh->attributes[k];
        if (strcmp(a->name, name) == 0 && a->domain == INFL_ATTR_VERTEX && a->components == 1) return a->values;
    }
    return NULL;
}

void infl__design_topology_free(infl_ctx *ctx, infl__design_topology *topo) {
    if (!topo) return;
    infl__free(ctx, topo->twin);
    infl__free(ctx, topo->edge_of);
    infl__free(ctx, topo->edge_vertices);
    infl__free(ctx, topo->edge_halfedge);
    infl__free(ctx, topo->vertex_halfedge);
    infl__free(ctx, topo->vertex_on_boundary);
    infl__free(ctx, topo->loop_start);
    infl__free(ctx, topo->loop_halfedges);
    infl__free(ctx, topo->triangle_component);
    memset(topo, 0, sizeof *topo);
}

static int32_t infl__design_uf_find(int32_t *parent, int32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

infl_status infl__design_topology_build(infl_ctx *ctx, const infl_mesh *mesh, infl__design_topology *topo) {
    int32_t nv, nt, nh, h, t, k, e, v;
    const int32_t *tri;
    infl__design_hkey *keys = NULL;
    int32_t *out_count = NULL, *parent = NULL, *comp_id = NULL;
    infl_status st = INFL_OK;
    memset(topo, 0, sizeof *topo);
    if (!mesh || mesh->num_vertices <= 0 || mesh->num_triangles <= 0 || !mesh->vertices || !mesh->triangles)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: empty mesh (%d vertices, %d triangles)",
                           mesh ? mesh->num_vertices : 0, mesh ? mesh->num_triangles : 0);
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    if (nt > INT32_MAX / 3)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: too many triangles (%d)", nt);
    nh = 3 * nt;
    tri = mesh->triangles;
    for (v = 0; v < 3 * nv; v++)
        if (!isfinite(mesh->vertices[v]))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: vertex %d has a non-finite coordinate", v / 3);
    for (t = 0; t < nt; t++) {
        const int32_t *c = tri + 3 * t;
        for (k = 0; k < 3; k++)
            if (c[k] < 0 || c[k] >= nv)
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "design: triangle %d refers to vertex %d (mesh has %d vertices)", t, c[k], nv);
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "design: triangle %d is degenerate (vertices %d, %d, %d)", t, c[0], c[1], c[2]);
    }
    topo->num_vertices = nv;
    topo->num_triangles = nt;
    topo->twin = INFL__NEW(ctx, int32_t, nh);
    topo->edge_of = INFL__NEW(ctx, int32_t, nh);
    topo->edge_vertices = INFL__NEW(ctx, int32_t, nh * 2);
    topo->edge_halfedge = INFL__NEW(ctx, int32_t, nh * 2);
    topo->vertex_halfedge = INFL__NEW(ctx, int32_t, nv);
    topo->vertex_on_boundary = INFL__NEW(ctx, uint8_t, nv);
    topo->triangle_component = INFL__NEW(ctx, int32_t, nt);
    keys = INFL__NEW(ctx, infl__design_hkey, nh);
    out_count = INFL__NEW(ctx, int32_t, nv);
    parent = INFL__NEW(ctx, int32_t, nt);
    comp_id = INFL__NEW(ctx, int32_t, nt);
    if (!topo->twin || !topo->edge_of || !topo->edge_vertices || !topo->edge_halfedge || !topo->vertex_halfedge ||
        !topo->vertex_on_boundary || !topo->triangle_component || !keys || !out_count || !parent || !comp_id) {
        st = infl__no_memory(ctx, "design topology");
        goto done;
    }
    for (h = 0; h < nh; h++) {
        int32_t a = tri[h], b = tri[infl__design_next(h)];
        int32_t lo = a < b ? a : b, hi = a < b ? b : a;
        keys[h].key = (int64_t)lo * nv + hi;
        keys[h].half = h;
        topo->twin[h] = -1;
    }
    qsort(keys, (size_t)nh, sizeof *keys, infl__design_hkey_cmp);
    e = 0;
    for (h = 0; h < nh;) {
        int32_t j = h, h0, h1;
        while (j < nh && keys[j].key == keys[h].key) j++;
        h0 = keys[h].half;
        if (j - h > 2) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                             "design: non-manifold edge (%d, %d) shared by %d triangles (%d, %d, %d, ...)",
                             tri[h0], tri[infl__design_next(h0)], j - h, h0 / 3, keys[h + 1].half / 3,
                             keys[h + 2].half / 3);
            goto done;
        }
        topo->edge_vertices[2 * e] = (int32_t)(keys[h].key / nv);
        topo->edge_vertices[2 * e + 1] = (int32_t)(keys[h].key % nv);
        topo->edge_halfedge[2 * e] = h0;
        topo->edge_halfedge[2 * e + 1] = -1;
        topo->edge_of[h0] = e;
        if (j - h == 2) {
            h1 = keys[h + 1].half;
            if (tri[h0] == tri[h1]) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                 "design: inconsistent orientation: triangles %d and %d both run edge %d -> %d "
                                 "(the surface is not oriented or not orientable)",
                                 h0 / 3, h1 / 3, tri[h0], tri[infl__design_next(h0)]);
                goto done;
            }
            topo->twin[h0] = h1;
            topo->twin[h1] = h0;
            topo->edge_halfedge[2 * e + 1] = h1;
            topo->edge_of[h1] = e;
        }
        e++;
        h = j;
    }
    topo->num_edges = e;
    /* vertex fans: the clockwise-most outgoing halfedge, then one walk must visit all */
    for (v = 0; v < nv; v++) topo->vertex_halfedge[v] = -1;
    for (h = 0; h < nh; h++) {
        v = tri[h];
        out_count[v]++;
        if (topo->twin[h] < 0) {
            if (topo->vertex_on_boundary[v]) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                 "design: non-manifold vertex %d (two boundary fans meet there, triangles %d and %d)",
                                 v, topo->vertex_halfedge[v] / 3, h / 3);
                goto done;
            }
            topo->vertex_on_boundary[v] = 1;
            topo->vertex_halfedge[v] = h;
        } else if (topo->vertex_halfedge[v] < 0) {
            topo->vertex_halfedge[v] = h;
        }
    }
    for (v = 0; v < nv; v++) {
        int32_t start = topo->vertex_halfedge[v], count = 0;
        if (start < 0) continue;
        h = start;
        do {
            int32_t p = topo->twin[infl__design_prev(h)];
            count++;
            if (p < 0 || count > out_count[v]) break;
            h = p;
        } while (h != start);
        if (count != out_count[v]) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                             "design: non-manifold vertex %d (its %d triangles form more than one fan; "
                             "one fan has %d)", v, out_count[v], count);
            goto done;
        }
    }
    /* boundary loops */
    {
        int32_t nb = 0, nloops = 0, pos = 0;
        uint8_t *seen;
        for (h = 0; h < nh; h++) nb += topo->twin[h] < 0;
        topo->loop_halfedges = INFL__NEW(ctx, int32_t, nb > 0 ? nb : 1);
        topo->loop_start = INFL__NEW(ctx, int32_t, nb + 1);
        seen = INFL__NEW(ctx, uint8_t, nh);
        if (!topo->loop_halfedges || !topo->loop_start || !seen) {
            infl__free(ctx, seen);
            st = infl__no_memory(ctx, "design boundary loops");
            goto done;
        }
        for (h = 0; h < nh; h++) {
            int32_t g, guard = 0;
            if (topo->twin[h] >= 0 || seen[h]) continue;
            topo->loop_start[nloops++] = pos;
            g = h;
            while (!seen[g] && guard++ <= nb) {
                seen[g] = 1;
                topo->loop_halfedges[pos++] = g;
                g = topo->vertex_halfedge[infl__design_head(tri, g)]; /* the boundary halfedge leaving the head */
            }
        }
        topo->loop_start[nloops] = pos;
        topo->num_boundary_loops = nloops;
        infl__free(ctx, seen);
    }
    /* components (union-find over twins) */
    for (t = 0; t < nt; t++) parent[t] = t;
    for (h = 0; h < nh; h++)
        if (topo->twin[h] >= 0) {
            int32_t a = infl__design_uf_find(parent, h / 3), b = infl__design_uf_find(parent, topo->twin[h] / 3);
            if (a != b) parent[a < b ? b : a] = a < b ? a : b;
        }
    for (t = 0; t < nt; t++) comp_id[t] = -1;
    topo->num_components = 0;
    for (t = 0; t < nt; t++) {
        int32_t r = infl__design_uf_find(parent, t);
        if (comp_id[r] < 0) comp_id[r] = topo->num_components++;
        topo->triangle_component[t] = comp_id[r];
    }
done:
    infl__free(ctx, keys);
    infl__free(ctx, out_count);
    infl__free(ctx, parent);
    infl__free(ctx, comp_id);
    if (st != INFL_OK) infl__design_topology_free(ctx, topo);
    return st;
}

double infl__design_triangle_frame(const double *vertices, const int32_t *tri, int32_t t,
                                   double basis[6], double grad[6]) {
    const double *p0 = vertices + 3 * tri[3 * t], *p1 = vertices + 3 * tri[3 * t + 1],
                 *p2 = vertices + 3 * tri[3 * t + 2];
    double e1[3], e2[3], n[3], len1, nlen, x1, x2, y2, area;
    int k;
    for (k = 0; k < 3; k++) {
        e1[k] = p1[k] - p0[k];
        e2[k] = p2[k] - p0[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    nlen = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    len1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    if (!(nlen > 0) || !(len1 > 0)) {
        for (k = 0; k < 6; k++) basis[k] = grad[k] = 0;
        return 0;
    }
    for (k = 0; k < 3; k++) {
        basis[k] = e1[k] / len1;
        n[k] /= nlen;
    }
    basis[3] = n[1] * basis[2] - n[2] * basis[1];
    basis[4] = n[2] * basis[0] - n[0] * basis[2];
    basis[5] = n[0] * basis[1] - n[1] * basis[0];
    x1 = len1;
    x2 = e2[0] * basis[0] + e2[1] * basis[1] + e2[2] * basis[2];
    y2 = e2[0] * basis[3] + e2[1] * basis[4] + e2[2] * basis[5];
    area = 0.5 * x1 * y2;
    /* corners (0,0), (x1,0), (x2,y2): grad lambda_i = perp(opposite edge) / (2A) */
    grad[0] = (0 - y2) / (2 * area);   /* d lambda0/dx = (y1 - y2)/(2A) */
    grad[1] = (y2 - 0) / (2 * area);
    grad[2] = 0;
    grad[3] = (x2 - x1) / (2 * area);  /* d lambda0/dy = (x2 - x1)/(2A) */
    grad[4] = (0 - x2) / (2 * area);
    grad[5] = (x1 - 0) / (2 * area);
    return area;
}

void infl__design_triangle_jacobian(const double *uv, const int32_t *tri, int32_t t,
                                    const double grad[6], double jac[4]) {
    int k, c;
    for (c = 0; c < 2; c++) {
        double gx = 0, gy = 0;
        for (k = 0; k < 3; k++) {
            double w = uv[2 * tri[3 * t + k] + c];
            gx += grad[k] * w;
            gy += grad[3 + k] * w;
        }
        jac[2 * c] = gx;
        jac[2 * c + 1] = gy;
    }
}

infl_status infl__design_factor(infl_ctx *ctx, const infl_sparse *a, double shift, infl_cholesky **out) {
    infl_status st;
    infl_cholesky_opts co;
    *out = NULL;
    /* meshes of up to some 1e5 vertices: AMD alone orders well and is much cheaper to
       compute than AUTO's nested dissection trial */
    infl_cholesky_defaults(&co);
    co.ordering = INFL_ORDER_AMD;
    st = infl_cholesky_analyze(ctx, a, &co, out);
    if (st != INFL_OK) return st;
    st = infl_cholesky_factor(ctx, *out, a, shift);
    if (st != INFL_OK) {
        infl_cholesky_free(ctx, *out);
        *out = NULL;
    }
    return st;
}
