/* tests/homog: structured periodic cell meshes (grid, alternating diagonals) with
   fused columns, for tests that must not depend on the 2D mesher. */
#ifndef HOMOG_TEST_MESH_H
#define HOMOG_TEST_MESH_H
#include "../../inflatable.h"
#include <stdlib.h>
#include <string.h>

/* Grid of nx x ny squares over [x0, x0+w] x [y0, y0+hgt]; vertex column i is fused when
   fused_cols[i] (array of nx+1, may be NULL). */
static inline void homog_test_grid(infl_ctx *ctx, infl_cell_mesh *m, double x0, double y0, double w, double hgt,
                                   int nx, int ny, const uint8_t *fused_cols) {
    int i, j, t = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = (nx + 1) * (ny + 1);
    m->num_triangles = 2 * nx * ny;
    m->rest_positions = (double *)infl_malloc(ctx, sizeof(double) * 2 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    m->fused = (uint8_t *)infl_malloc(ctx, (size_t)m->num_vertices);
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            int v = j * (nx + 1) + i;
            m->rest_positions[2 * v] = x0 + w * i / nx;
            m->rest_positions[2 * v + 1] = y0 + hgt * j / ny;
            m->fused[v] = fused_cols ? fused_cols[i] : 0;
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            if ((i + j) % 2 == 0) {
                int32_t tri[6] = {a, b, d, a, d, c};
                memcpy(m->triangles + 3 * t, tri, sizeof tri);
            } else {
                int32_t tri[6] = {a, b, c, b, d, c};
                memcpy(m->triangles + 3 * t, tri, sizeof tri);
            }
            t += 2;
        }
    m->rect[0] = x0; m->rect[1] = y0; m->rect[2] = x0 + w; m->rect[3] = y0 + hgt;
}
/* Three-star cell with an exactly three-fold symmetric periodic mesh: the triangular grid of
   spacing a = e / n with vertical edges (directions 90, 30, 150 degrees), nodes k b2 + m b1,
   b1 = (0, a), b2 = (sqrt(3) a / 2, a / 2). Honeycomb of edge e with vertical edges: vertices
   A = 0 and B = (0, e) plus the lattice a1 = (sqrt(3) e, 0), a2 = (sqrt(3) e / 2, 3 e / 2);
   three arms of arm_steps grid edges along the honeycomb edges at every vertex are fused.
   The rectangular period sqrt(3) e x 3 e (the three_star family's 2x2 cell, h = sqrt(3) e / 2)
   is meshed as a fundamental domain of whole grid triangles: 2n strips of 3n parallelograms,
   with zigzag top and bottom sides. A 120-degree rotation about A maps grid, pattern and
   lattice to themselves, so every homogenized quantity must be isotropic. */
static inline int homog_test_star_fused(int n, int arm_steps, int k, int m) {
    /* arm nodes relative to A (0, 0) and B (0, n) */
    int j, v, s;
    for (v = 0; v < 2; v++)
        for (j = 0; j <= arm_steps; j++) {
            int dk[3], dm[3];
            if (v == 0) { dk[0] = 0; dm[0] = j; dk[1] = j; dm[1] = -j; dk[2] = -j; dm[2] = 0; }
            else { dk[0] = 0; dm[0] = n - j; dk[1] = j; dm[1] = n; dk[2] = -j; dm[2] = n + j; }
            for (s = 0; s < 3; s++) {
                int kk = k - dk[s], mm = m - dm[s];
                /* in the lattice {p (2n, -n) + q (n, n)}: kk, mm multiples of n and (kk - mm) / n = 3p */
                if (((kk % n) + n) % n == 0 && ((mm % n) + n) % n == 0 && (((kk / n - mm / n) % 3) + 3) % 3 == 0)
                    return 1;
            }
        }
    return 0;
}
static inline void homog_test_star_mesh(infl_ctx *ctx, infl_cell_mesh *m, double e_mm, int n, int arm_steps) {
    int k, j, nt = 0, nvx = 0, mmin = -n - 1, mmax = 3 * n + 1, span = mmax - mmin + 1;
    int *index = (int *)calloc((size_t)(2 * n + 1) * (size_t)span, sizeof(int));
    double a = e_mm / n, c30 = 0.8660254037844386;
    memset(m, 0, sizeof *m);
    m->num_triangles = 2 * (2 * n) * (3 * n);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    m->rest_positions = (double *)infl_malloc(ctx, sizeof(double) * 2 * (size_t)(2 * n + 1) * (size_t)span);
    m->fused = (uint8_t *)infl_malloc(ctx, (size_t)(2 * n + 1) * (size_t)span);
#define HOMOG_TEST_NODE(kk, mm) \
    (index[(kk) * span + (mm) - mmin] ? index[(kk) * span + (mm) - mmin] - 1 : \
     (m->rest_positions[2 * nvx] = (kk) * c30 * a, m->rest_positions[2 * nvx + 1] = (0.5 * (kk) + (mm)) * a, \
      m->fused[nvx] = (uint8_t)homog_test_star_fused(n, arm_steps, kk, mm), index[(kk) * span + (mm) - mmin] = ++nvx, \
      nvx - 1))
    for (k = 0; k < 2 * n; k++) {
        int m0 = -(k / 2);
        for (j = m0; j < m0 + 3 * n; j++) {
            int32_t p00 = HOMOG_TEST_NODE(k, j), p10 = HOMOG_TEST_NODE(k + 1, j), p01 = HOMOG_TEST_NODE(k, j + 1),
                    p11 = HOMOG_TEST_NODE(k + 1, j + 1);
            int32_t tri[6] = {p00, p10, p01, p10, p11, p01};
            memcpy(m->triangles + 3 * nt, tri, sizeof tri);
            nt += 2;
        }
    }
#undef HOMOG_TEST_NODE
    m->num_vertices = nvx;
    m->rect[0] = 0.0; m->rect[1] = 0.0; m->rect[2] = 2.0 * n * c30 * a; m->rect[3] = 3.0 * n * a;
    free(index);
}
#endif
