/* sim — the sheet model (paper §4; inverse-design-reference §1.1): one planar
   rest mesh used twice (top and bottom sheet). Fused vertices (fusing curves,
   hole rims, and every mesh-boundary vertex so that the surface is closed) share
   one set of variables between the sheets: reduced vertices are numbered along a
   Z-order (Morton) curve of the rest positions, the top copy first, the bottom copy
   next unless fused, so that neighbouring vertices have nearby variables whatever
   the input's vertex order (the element pass, the gathers and the matrix-vector
   products then read nearby memory. The mesher's own order is already local; on the
   128k channel sheet with its vertices shuffled, one Hessian + gradient pass took
   0.44-0.46 s on one core, 0.26 s with this numbering, as unshuffled). Triangles are
   kept in the order of their first reduced vertex (triangle_index maps them back to the
   caller's numbering), so the element pass also walks x in order. A triangle whose three
   vertices are fused is a wall (fused region): no air volume. */
#include "sim.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int infl__sim_edge_cmp(const void *pa, const void *pb) {
    const int64_t *a = (const int64_t *)pa, *b = (const int64_t *)pb;
    return (*a > *b) - (*a < *b);
}

uint8_t *infl__sim_mesh_fused_flags(infl_ctx *ctx, const infl_mesh *mesh, int *found) {
    *found = 0;
    if (!mesh->attributes || mesh->num_attributes <= 0 || mesh->num_vertices <= 0) return NULL;
    uint8_t *flags = NULL;
    for (int32_t a = 0; a < mesh->num_attributes; a++) {
        const infl_mesh_attribute *at = &mesh->attributes[a];
        if (at->domain != INFL_ATTR_VERTEX || at->components < 1 || !at->values) continue;
        if (strcmp(at->name, "fused") != 0 && strcmp(at->name, "hole_rim") != 0) continue;
        if (!flags) {
            flags = INFL__NEW(ctx, uint8_t, mesh->num_vertices);
            if (!flags) return NULL;
        }
        *found = 1;
        for (int32_t v = 0; v < mesh->num_vertices; v++)
            if (at->values[(int64_t)v * at->components] != 0) flags[v] = 1;
    }
    return flags;
}

typedef struct infl__sim_zkey {
    uint64_t key;
    int32_t vertex;
} infl__sim_zkey;

static int infl__sim_zkey_cmp(const void *pa, const void *pb) {
    const infl__sim_zkey *a = (const infl__sim_zkey *)pa, *b = (const infl__sim_zkey *)pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return (a->vertex > b->vertex) - (a->vertex < b->vertex);
}

/* the 32 bits of v spread to the even bit positions of the result (bit i -> bit 2i) */
static uint64_t infl__sim_spread_bits(uint32_t v) {
    uint64_t x = v;
    x = (x | x << 16) & 0x0000ffff0000ffffull;
    x = (x | x << 8) & 0x00ff00ff00ff00ffull;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0full;
    x = (x | x << 2) & 0x3333333333333333ull;
    x = (x | x << 1) & 0x5555555555555555ull;
    return x;
}

/* order[i] = the vertex visited i-th along the Z-order curve of the rest xy (2 per vertex) */
static infl_status infl__sim_spatial_order(infl_ctx *ctx, int32_t nv, const double *rest, int32_t *order) {
    infl__sim_zkey *keys = INFL__NEW(ctx, infl__sim_zkey, (size_t)nv);
    if (!keys) return infl__no_memory(ctx, "sheet model");
    double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
    for (int32_t v = 0; v < nv; v++)
        for (int c = 0; c < 2; c++) {
            lo[c] = fmin(lo[c], rest[2 * v + c]);
            hi[c] = fmax(hi[c], rest[2 * v + c]);
        }
    double span = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    double scale = span > 0 ? 2097151.0 / span : 0;
    for (int32_t v = 0; v < nv; v++) {
        uint32_t qx = (uint32_t)((rest[2 * v] - lo[0]) * scale), qy = (uint32_t)((rest[2 * v + 1] - lo[1]) * scale);
        keys[v].key = infl__sim_spread_bits(qx) | infl__sim_spread_bits(qy) << 1;
        keys[v].vertex = v;
    }
    qsort(keys, (size_t)nv, sizeof *keys, infl__sim_zkey_cmp);
    for (int32_t i = 0; i < nv; i++) order[i] = keys[i].vertex;
    infl__free(ctx, keys);
    return INFL_OK;
}

/* a triangle's smallest reduced (top) vertex */
static int32_t infl__sim_triangle_key(const infl__sim_sheet *s, const int32_t *v) {
    int32_t key = s->reduced[0][v[0]];
    if (s->reduced[0][v[1]] < key) key = s->reduced[0][v[1]];
    if (s->reduced[0][v[2]] < key) key = s->reduced[0][v[2]];
    return key;
}

/* Renumber the triangles of s (triangles, grad_lambda, area filled in the caller's order)
   by their smallest reduced vertex, stably; triangle_index[new] = the caller's index. */
static infl_status infl__sim_triangle_order(infl_ctx *ctx, infl__sim_sheet *s) {
    int32_t nt = s->num_triangles, nr = s->num_reduced;
    int32_t *first = INFL__NEW(ctx, int32_t, (size_t)nr + 1);
    int32_t *tri = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    double *grad = INFL__NEW(ctx, double, 6 * (size_t)nt), *area = INFL__NEW(ctx, double, (size_t)nt);
    s->triangle_index = INFL__NEW(ctx, int32_t, (size_t)nt);
    if (!first || !tri || !grad || !area || !s->triangle_index) {
        infl__free(ctx, first);
        infl__free(ctx, tri);
        infl__free(ctx, grad);
        infl__free(ctx, area);
        return infl__no_memory(ctx, "sheet model");
    }
    for (int32_t t = 0; t < nt; t++) first[infl__sim_triangle_key(s, s->triangles + 3 * (int64_t)t) + 1]++;
    for (int32_t r = 0; r < nr; r++) first[r + 1] += first[r];
    for (int32_t t = 0; t < nt; t++) {
        const int32_t *v = s->triangles + 3 * (int64_t)t;
        int32_t u = first[infl__sim_triangle_key(s, v)]++;
        s->triangle_index[u] = t;
        memcpy(tri + 3 * (int64_t)u, v, 3 * sizeof(int32_t));
        memcpy(grad + 6 * (int64_t)u, s->grad_lambda + 6 * (int64_t)t, 6 * sizeof(double));
        area[u] = s->area[t];
    }
    infl__free(ctx, first);
    infl__free(ctx, s->triangles);
    infl__free(ctx, s->grad_lambda);
    infl__free(ctx, s->area);
    s->triangles = tri;
    s->grad_lambda = grad;
    s->area = area;
    return INFL_OK;
}

void infl__sim_sheet_free(infl_ctx *ctx, infl__sim_sheet *s) {
    infl__free(ctx, s->rest);
    infl__free(ctx, s->triangles);
    infl__free(ctx, s->fused);
    infl__free(ctx, s->boundary);
    infl__free(ctx, s->wall);
    infl__free(ctx, s->reduced[0]);
    infl__free(ctx, s->reduced[1]);
    infl__free(ctx, s->grad_lambda);
    infl__free(ctx, s->triangle_index);
    infl__free(ctx, s->area);
    memset(s, 0, sizeof *s);
}

infl_status infl__sim_sheet_create(infl_ctx *ctx, int32_t nv, const double *xyz, int32_t nt,
                                   const int32_t *tris, const uint8_t *fused, infl__sim_sheet *out) {
    memset(out, 0, sizeof *out);
    if (nv < 3 || nt < 1 || !xyz || !tris)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet: empty rest mesh (%d vertices, %d triangles)",
                           (int)nv, (int)nt);
    if (nv > (INT32_MAX - 8) / 6 || nt > (INT32_MAX - 8) / 9)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet: mesh too large (%d vertices)", (int)nv);
    infl__sim_sheet s;
    memset(&s, 0, sizeof s);
    s.num_vertices = nv;
    s.num_triangles = nt;
    s.rest = INFL__NEW(ctx, double, 2 * (size_t)nv);
    s.triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    s.fused = INFL__NEW(ctx, uint8_t, nv);
    s.boundary = INFL__NEW(ctx, uint8_t, nv);
    s.wall = INFL__NEW(ctx, uint8_t, nt);
    s.reduced[0] = INFL__NEW(ctx, int32_t, nv);
    s.reduced[1] = INFL__NEW(ctx, int32_t, nv);
    s.grad_lambda = INFL__NEW(ctx, double, 6 * (size_t)nt);
    s.area = INFL__NEW(ctx, double, nt);
    int64_t *edges = INFL__NEW(ctx, int64_t, 3 * (size_t)nt);
    infl_status st = INFL_OK;
    if (!s.rest || !s.triangles || !s.fused || !s.boundary || !s.wall || !s.reduced[0] || !s.reduced[1] ||
        !s.grad_lambda || !s.area || !edges) {
        st = infl__no_memory(ctx, "sheet model");
        goto done;
    }
    double zmin = INFINITY, zmax = -INFINITY, extent = 0;
    for (int32_t v = 0; v < nv; v++) {
        double x = xyz[3 * v], y = xyz[3 * v + 1], z = xyz[3 * v + 2];
        if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet: vertex %d has a non-finite coordinate", (int)v);
            goto done;
        }
        s.rest[2 * v] = x;
        s.rest[2 * v + 1] = y;
        zmin = fmin(zmin, z);
        zmax = fmax(zmax, z);
        extent = fmax(extent, fmax(fabs(x), fabs(y)));
    }
    if (zmax - zmin > 1e-9 * fmax(extent, 1.0)) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                         "sheet: the rest mesh must be planar (z = const); z spans [%g, %g]", zmin, zmax);
        goto done;
    }
    for (int32_t t = 0; t < nt; t++) {
        int32_t a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
        if (a < 0 || b < 0 || c < 0 || a >= nv || b >= nv || c >= nv || a == b || b == c || a == c) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet: triangle %d has invalid vertices (%d %d %d)",
                             (int)t, (int)a, (int)b, (int)c);
            goto done;
        }
        s.triangles[3 * t] = a;
        s.triangles[3 * t + 1] = b;
        s.triangles[3 * t + 2] = c;
        double area = infl__sim_rest_gradients(s.rest + 2 * a, s.rest + 2 * b, s.rest + 2 * c, s.grad_lambda + 6 * t);
        if (!(area > 0)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                             "sheet: triangle %d (%d %d %d) is degenerate or clockwise (area %g)", (int)t, (int)a,
                             (int)b, (int)c, area);
            goto done;
        }
        s.area[t] = area;
        s.total_area += area;
        for (int i = 0; i < 3; i++) {
            int64_t u = tris[3 * t + i], w = tris[3 * t + (i + 1) % 3];
            int64_t lo = u < w ? u : w, hi = u < w ? w : u;
            edges[3 * t + i] = lo * nv + hi;
        }
    }
    /* boundary edges appear once */
    qsort(edges, 3 * (size_t)nt, sizeof(int64_t), infl__sim_edge_cmp);
    for (int64_t i = 0; i < 3 * (int64_t)nt;) {
        int64_t j = i;
        while (j < 3 * (int64_t)nt && edges[j] == edges[i]) j++;
        if (j - i == 1) {
            s.boundary[edges[i] / nv] = 1;
            s.boundary[edges[i] % nv] = 1;
        } else if (j - i > 2) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet: edge (%d, %d) is shared by %d triangles",
                             (int)(edges[i] / nv), (int)(edges[i] % nv), (int)(j - i));
            goto done;
        }
        i = j;
    }
    for (int32_t v = 0; v < nv; v++) s.fused[v] = (uint8_t)((fused && fused[v]) || s.boundary[v]);
    {
        int32_t *order = INFL__NEW(ctx, int32_t, (size_t)nv);
        if (!order) { st = infl__no_memory(ctx, "sheet model"); goto done; }
        st = infl__sim_spatial_order(ctx, nv, s.rest, order);
        int32_t r = 0;
        for (int32_t i = 0; i < nv && st == INFL_OK; i++) {
            int32_t v = order[i];
            s.reduced[0][v] = r++;
            s.reduced[1][v] = s.fused[v] ? s.reduced[0][v] : r++;
        }
        infl__free(ctx, order);
        if (st != INFL_OK) goto done;
        s.num_reduced = r;
    }
    st = infl__sim_triangle_order(ctx, &s);
    if (st != INFL_OK) goto done;
    for (int32_t t = 0; t < nt; t++) {
        const int32_t *v = s.triangles + 3 * (int64_t)t;
        s.wall[t] = (uint8_t)(s.fused[v[0]] && s.fused[v[1]] && s.fused[v[2]]);
    }
done:
    infl__free(ctx, edges);
    if (st != INFL_OK) infl__sim_sheet_free(ctx, &s);
    else *out = s;
    return st;
}

void infl__sim_sheet_gather(const infl__sim_sheet *s, const double *top, const double *bottom, double *x) {
    for (int32_t v = 0; v < s->num_vertices; v++)
        for (int c = 0; c < 3; c++) {
            x[3 * (int64_t)s->reduced[1][v] + c] = bottom[3 * (int64_t)v + c];
            x[3 * (int64_t)s->reduced[0][v] + c] = top[3 * (int64_t)v + c]; /* fused: the top wins */
        }
}

void infl__sim_sheet_scatter(const infl__sim_sheet *s, const double *x, double *top, double *bottom) {
    for (int32_t v = 0; v < s->num_vertices; v++)
        for (int c = 0; c < 3; c++) {
            if (top) top[3 * (int64_t)v + c] = x[3 * (int64_t)s->reduced[0][v] + c];
            if (bottom) bottom[3 * (int64_t)v + c] = x[3 * (int64_t)s->reduced[1][v] + c];
        }
}
