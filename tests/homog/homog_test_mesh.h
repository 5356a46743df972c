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
#endif
