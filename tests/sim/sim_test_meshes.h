/* Hand-made rest meshes for the sim tests (structured grids, fused lines). */
#ifndef INFL_SIM_TEST_MESHES_H
#define INFL_SIM_TEST_MESHES_H
#include <math.h>
#include <stdlib.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Grid [x0, x0 + w] x [y0, y0 + h] with nx x ny cells, crossed diagonals
   alternating; vertices row-major (3 per vertex, z = 0). Caller frees. */
typedef struct test_grid {
    int nv, nt;
    double *xyz;
    int32_t *tris;
    uint8_t *fused;
} test_grid;

static inline test_grid test_grid_make_pattern(double x0, double y0, double w, double h, int nx, int ny, int alternate);
static inline test_grid test_grid_make(double x0, double y0, double w, double h, int nx, int ny) {
    return test_grid_make_pattern(x0, y0, w, h, nx, ny, 1);
}
/* alternate = 0: every cell split along the same diagonal (all interior vertices of valence 6,
   equal lumped areas) */
static inline test_grid test_grid_make_pattern(double x0, double y0, double w, double h, int nx, int ny, int alternate) {
    test_grid g;
    g.nv = (nx + 1) * (ny + 1);
    g.nt = 2 * nx * ny;
    g.xyz = (double *)calloc(3 * (size_t)g.nv, sizeof(double));
    g.tris = (int32_t *)calloc(3 * (size_t)g.nt, sizeof(int32_t));
    g.fused = (uint8_t *)calloc((size_t)g.nv, 1);
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            int v = j * (nx + 1) + i;
            g.xyz[3 * v] = x0 + w * i / nx;
            g.xyz[3 * v + 1] = y0 + h * j / ny;
        }
    int t = 0;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            if (!alternate || (i + j) % 2 == 0) {
                g.tris[3 * t] = a; g.tris[3 * t + 1] = b; g.tris[3 * t + 2] = d; t++;
                g.tris[3 * t] = a; g.tris[3 * t + 1] = d; g.tris[3 * t + 2] = c; t++;
            } else {
                g.tris[3 * t] = a; g.tris[3 * t + 1] = b; g.tris[3 * t + 2] = c; t++;
                g.tris[3 * t] = b; g.tris[3 * t + 1] = d; g.tris[3 * t + 2] = c; t++;
            }
        }
    return g;
}

static inline void test_grid_free(test_grid *g) {
    free(g->xyz);
    free(g->tris);
    free(g->fused);
}

/* Polar disc mesh of radius r: rings ring = 1..nr with 6*ring vertices (center vertex 0). */
static inline test_grid test_disc_make(double r, int nr) {
    test_grid g;
    g.nv = 1 + 3 * nr * (nr + 1);
    g.nt = 6 * nr * nr;
    g.xyz = (double *)calloc(3 * (size_t)g.nv, sizeof(double));
    g.tris = (int32_t *)calloc(3 * (size_t)g.nt, sizeof(int32_t));
    g.fused = (uint8_t *)calloc((size_t)g.nv, 1);
    int v = 1;
    for (int k = 1; k <= nr; k++)
        for (int i = 0; i < 6 * k; i++, v++) {
            double a = 2 * M_PI * i / (6 * k);
            g.xyz[3 * v] = r * k / nr * cos(a);
            g.xyz[3 * v + 1] = r * k / nr * sin(a);
        }
    int t = 0;
    for (int k = 1; k <= nr; k++) {
        int inner0 = k == 1 ? 0 : 1 + 3 * (k - 1) * (k - 2), outer0 = 1 + 3 * k * (k - 1);
        int ni = 6 * (k - 1), no = 6 * k;
        /* walk the outer ring; each sextant has k outer edges and k-1 inner edges */
        for (int s = 0; s < 6; s++)
            for (int j = 0; j < k; j++) {
                int o = s * k + j;
                int o1 = (o + 1) % no;
                int in = k == 1 ? 0 : inner0 + (s * (k - 1) + j) % ni;
                g.tris[3 * t] = outer0 + o; g.tris[3 * t + 1] = outer0 + o1; g.tris[3 * t + 2] = in; t++;
                if (j < k - 1) {
                    int in1 = inner0 + (s * (k - 1) + j + 1) % ni;
                    g.tris[3 * t] = in; g.tris[3 * t + 1] = outer0 + o1; g.tris[3 * t + 2] = in1; t++;
                }
            }
    }
    g.nt = t;
    return g;
}

/* the grid as a rest mesh; with fused_vals (one per vertex) also the "fused" vertex attribute,
   stored in at (NULL: no attribute) */
static inline infl_mesh test_grid_mesh(const test_grid *g, double *fused_vals, infl_mesh_attribute *at) {
    infl_mesh m;
    memset(&m, 0, sizeof m);
    m.num_vertices = g->nv;
    m.num_triangles = g->nt;
    m.vertices = g->xyz;
    m.triangles = g->tris;
    if (fused_vals && at) {
        memset(at, 0, sizeof *at);
        strcpy(at->name, "fused");
        at->domain = INFL_ATTR_VERTEX;
        at->components = 1;
        at->values = fused_vals;
        m.num_attributes = 1;
        m.attributes = at;
    }
    return m;
}

/* a 2-channel pillow: a 30 x 20 mm grid of nx x ny cells, the middle column fused from row 2
   to ny - 2 (the channels connect at both ends); fused_vals (one per vertex) backs the
   "fused" attribute at */
static inline void test_center_line_grid(test_grid *g, infl_mesh *m, infl_mesh_attribute *at, double *fused_vals, int nx, int ny) {
    *g = test_grid_make(0, 0, 30, 20, nx, ny);
    for (int v = 0; v < g->nv; v++) {
        int i = v % (nx + 1), j = v / (nx + 1);
        fused_vals[v] = (i == nx / 2 && j >= 2 && j <= ny - 2) ? 1 : 0;
        g->fused[v] = (uint8_t)fused_vals[v];
    }
    *m = test_grid_mesh(g, fused_vals, at);
}

#endif
