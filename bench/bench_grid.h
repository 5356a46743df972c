/* Shared by the design benchmarks: an n x n grid on [-a, a]^2 (mm, z = 0), cells split
   along alternating diagonals; the caller lifts z. Returns 0 when out of memory. */
#ifndef INFL_BENCH_GRID_H
#define INFL_BENCH_GRID_H
#include "../inflatable.h"
#include <string.h>

static inline int bench_grid(infl_ctx *ctx, int n, double a, infl_mesh *m) {
    int i, j, t = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = (n + 1) * (n + 1);
    m->num_triangles = 2 * n * n;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    if (!m->vertices || !m->triangles) return 0;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double *p = m->vertices + 3 * (j * (n + 1) + i);
            p[0] = -a + 2 * a * i / n;
            p[1] = -a + 2 * a * j / n;
            p[2] = 0;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int32_t v0 = j * (n + 1) + i, v1 = v0 + 1, v2 = v0 + n + 1, v3 = v2 + 1, *q = m->triangles + 3 * t;
            if ((i + j) % 2 == 0) { q[0] = v0; q[1] = v1; q[2] = v3; q[3] = v0; q[4] = v3; q[5] = v2; }
            else { q[0] = v0; q[1] = v1; q[2] = v2; q[3] = v1; q[4] = v3; q[5] = v2; }
            t += 2;
        }
    return 1;
}

/* the dome and saddle targets of bench_coarsened / bench_design on [-150, 150]^2: kind 0
   elliptic paraboloid 60 mm high at the centre, 0 at the corners; 1 z = (x^2 - y^2) / 600 */
static inline int bench_dome_saddle(infl_ctx *ctx, int n, int kind, infl_mesh *m) {
    double a = 150;
    if (!bench_grid(ctx, n, a, m)) return 0;
    for (int32_t v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v, x = p[0], y = p[1];
        p[2] = kind == 0 ? 60 * (1 - 0.5 * (x * x + y * y) / (a * a)) : (x * x - y * y) / 600.0;
    }
    return 1;
}
#endif
