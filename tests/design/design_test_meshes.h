/* Test meshes for the design tests: grids mapped onto cylinders, caps, saddles;
   icospheres; planar disks with holes. Arrays through the context allocator so
   infl_mesh_free releases them. */
#ifndef INFL_DESIGN_TEST_MESHES_H
#define INFL_DESIGN_TEST_MESHES_H
#include "../../inflatable.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* (nx+1) x (ny+1) vertices on [x0,x1] x [y0,y1] (z = 0), CCW triangles, alternating diagonals. */
static inline int tm_grid(infl_ctx *ctx, int nx, int ny, double x0, double x1, double y0, double y1, infl_mesh *m) {
    int i, j, t = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = (nx + 1) * (ny + 1);
    m->num_triangles = 2 * nx * ny;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    if (!m->vertices || !m->triangles) return 0;
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            double *p = m->vertices + 3 * (j * (nx + 1) + i);
            p[0] = x0 + (x1 - x0) * i / nx;
            p[1] = y0 + (y1 - y0) * j / ny;
            p[2] = 0;
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            int32_t *q = m->triangles + 3 * t;
            if ((i + j) % 2 == 0) {
                q[0] = a; q[1] = b; q[2] = d; q[3] = a; q[4] = d; q[5] = c;
            } else {
                q[0] = a; q[1] = b; q[2] = c; q[3] = b; q[4] = d; q[5] = c;
            }
            t += 2;
        }
    return 1;
}

/* Keep only triangles with keep[t] != 0 and drop unused vertices. */
static inline void tm_filter(infl_ctx *ctx, infl_mesh *m, const unsigned char *keep) {
    int32_t *map = (int32_t *)calloc((size_t)m->num_vertices, sizeof(int32_t));
    int32_t t, nt = 0, v, nv = 0;
    for (v = 0; v < m->num_vertices; v++) map[v] = -1;
    for (t = 0; t < m->num_triangles; t++) {
        int k;
        if (!keep[t]) continue;
        for (k = 0; k < 3; k++) m->triangles[3 * nt + k] = m->triangles[3 * t + k];
        nt++;
    }
    m->num_triangles = nt;
    for (t = 0; t < 3 * nt; t++) {
        v = m->triangles[t];
        if (map[v] < 0) {
            map[v] = nv;
            nv++;
        }
    }
    {
        double *nvtx = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)(nv > 0 ? nv : 1));
        for (v = 0; v < m->num_vertices; v++)
            if (map[v] >= 0) memcpy(nvtx + 3 * map[v], m->vertices + 3 * v, 3 * sizeof(double));
        infl_free(ctx, m->vertices);
        m->vertices = nvtx;
    }
    for (t = 0; t < 3 * nt; t++) m->triangles[t] = map[m->triangles[t]];
    m->num_vertices = nv;
    free(map);
}

/* Unit-square grid with circular holes (centres cx, cy, radii r) removed. */
static inline int tm_disk_with_holes(infl_ctx *ctx, int n, int holes, const double *cx, const double *cy, const double *r,
                              infl_mesh *m) {
    unsigned char *keep;
    int32_t t;
    if (!tm_grid(ctx, n, n, 0, 1, 0, 1, m)) return 0;
    keep = (unsigned char *)calloc((size_t)m->num_triangles, 1);
    for (t = 0; t < m->num_triangles; t++) {
        double x = 0, y = 0;
        int k, h;
        for (k = 0; k < 3; k++) {
            x += m->vertices[3 * m->triangles[3 * t + k]] / 3;
            y += m->vertices[3 * m->triangles[3 * t + k] + 1] / 3;
        }
        keep[t] = 1;
        for (h = 0; h < holes; h++)
            if ((x - cx[h]) * (x - cx[h]) + (y - cy[h]) * (y - cy[h]) < r[h] * r[h]) keep[t] = 0;
    }
    tm_filter(ctx, m, keep);
    free(keep);
    return 1;
}

/* Icosphere of radius R with `levels` subdivisions (outward normals). */
static inline int tm_icosphere(infl_ctx *ctx, int levels, double radius, infl_mesh *m) {
    static const double base_v[12][3] = {{-1, 1.618033988749895, 0}, {1, 1.618033988749895, 0},
        {-1, -1.618033988749895, 0}, {1, -1.618033988749895, 0}, {0, -1, 1.618033988749895},
        {0, 1, 1.618033988749895}, {0, -1, -1.618033988749895}, {0, 1, -1.618033988749895},
        {1.618033988749895, 0, -1}, {1.618033988749895, 0, 1}, {-1.618033988749895, 0, -1},
        {-1.618033988749895, 0, 1}};
    static const int base_f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9},
        {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
        {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    int nv = 12, nf = 20, l, i, maxv = 12, maxf = 20;
    double *v;
    int32_t *f;
    for (l = 0; l < levels; l++) { maxv += maxf * 3 / 2; maxf *= 4; }
    v = (double *)malloc(sizeof(double) * 3 * (size_t)maxv);
    f = (int32_t *)malloc(sizeof(int32_t) * 3 * (size_t)maxf);
    for (i = 0; i < 12; i++) memcpy(v + 3 * i, base_v[i], sizeof base_v[i]);
    for (i = 0; i < 20; i++) { f[3 * i] = base_f[i][0]; f[3 * i + 1] = base_f[i][1]; f[3 * i + 2] = base_f[i][2]; }
    for (l = 0; l < levels; l++) {
        /* midpoint per edge via a simple hash of (min,max) -> vertex, linear probing */
        int cap = nf * 4 + 7, e;
        int64_t *keys = (int64_t *)malloc(sizeof(int64_t) * (size_t)cap);
        int32_t *vals = (int32_t *)malloc(sizeof(int32_t) * (size_t)cap);
        int32_t *nfc = (int32_t *)malloc(sizeof(int32_t) * 12 * (size_t)nf);
        for (e = 0; e < cap; e++) keys[e] = -1;
        for (i = 0; i < nf; i++) {
            int32_t mid[3];
            int k;
            for (k = 0; k < 3; k++) {
                int32_t a = f[3 * i + k], b = f[3 * i + (k + 1) % 3];
                int64_t key = a < b ? (int64_t)a * 1000000 + b : (int64_t)b * 1000000 + a;
                int64_t slot = key % cap;
                while (keys[slot] != -1 && keys[slot] != key) slot = (slot + 1) % cap;
                if (keys[slot] == -1) {
                    keys[slot] = key;
                    vals[slot] = nv;
                    v[3 * nv] = 0.5 * (v[3 * a] + v[3 * b]);
                    v[3 * nv + 1] = 0.5 * (v[3 * a + 1] + v[3 * b + 1]);
                    v[3 * nv + 2] = 0.5 * (v[3 * a + 2] + v[3 * b + 2]);
                    nv++;
                }
                mid[k] = vals[slot];
            }
            {
                int32_t a = f[3 * i], b = f[3 * i + 1], c = f[3 * i + 2];
                int32_t q[12] = {a, mid[0], mid[2], b, mid[1], mid[0], c, mid[2], mid[1], mid[0], mid[1], mid[2]};
                memcpy(nfc + 12 * i, q, sizeof q);
            }
        }
        nf *= 4;
        memcpy(f, nfc, sizeof(int32_t) * 3 * (size_t)nf);
        free(keys); free(vals); free(nfc);
    }
    for (i = 0; i < nv; i++) {
        double *p = v + 3 * i, len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        p[0] *= radius / len; p[1] *= radius / len; p[2] *= radius / len;
    }
    memset(m, 0, sizeof *m);
    m->num_vertices = nv;
    m->num_triangles = nf;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)nv);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)nf);
    memcpy(m->vertices, v, sizeof(double) * 3 * (size_t)nv);
    memcpy(m->triangles, f, sizeof(int32_t) * 3 * (size_t)nf);
    free(v); free(f);
    return 1;
}

/* Grid on [-a,a]^2 mapped onto a cylinder of radius R around the y axis (x -> arc length). */
static inline int tm_cylinder_patch(infl_ctx *ctx, int n, double a, double radius, infl_mesh *m) {
    int32_t v;
    if (!tm_grid(ctx, n, n, -a, a, -a, a, m)) return 0;
    for (v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v, x = p[0];
        p[0] = radius * sin(x / radius);
        p[2] = radius * cos(x / radius) - radius;
    }
    return 1;
}

/* Grid on [-a,a]^2 lifted to z = (kx x^2 + ky y^2) / 2 (kx = ky > 0: cap-like, kx = -ky: saddle). */
static inline int tm_paraboloid(infl_ctx *ctx, int n, double a, double kx, double ky, infl_mesh *m) {
    int32_t v;
    if (!tm_grid(ctx, n, n, -a, a, -a, a, m)) return 0;
    for (v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v;
        p[2] = 0.5 * (kx * p[0] * p[0] + ky * p[1] * p[1]);
    }
    return 1;
}

/* Grid on [-a,a]^2 projected onto the sphere of radius R (cap around +z). */
static inline int tm_spherical_cap(infl_ctx *ctx, int n, double a, double radius, infl_mesh *m) {
    int32_t v;
    if (!tm_grid(ctx, n, n, -a, a, -a, a, m)) return 0;
    for (v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v, q[3] = {p[0], p[1], radius}, len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        p[0] = radius * q[0] / len;
        p[1] = radius * q[1] / len;
        p[2] = radius * q[2] / len;
    }
    return 1;
}
#endif
