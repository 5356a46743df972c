/* bench_flatten — anisotropic local-global flattening (LSCM start, hull projection,
   prefactored Poisson steps) on synthetic targets of about 1.5k and 4k vertices:
   a dome (spherical cap), a saddle and a wavy dome, in mm. One JSON line per case. */
#include "../inflatable.h"
#include "bench_grid.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double bench_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* n x n grid on [-a, a]^2 (mm), lifted by kind: 0 dome (sphere radius R), 1 saddle, 2 wavy dome */
static void bench_target(infl_ctx *ctx, int n, int kind, infl_mesh *m) {
    double radius = 250;
    if (!bench_grid(ctx, n, 150, m)) return;
    for (int32_t v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v, x = p[0], y = p[1];
        if (kind == 0) {
            double len = sqrt(x * x + y * y + radius * radius);
            p[0] = radius * x / len; p[1] = radius * y / len; p[2] = radius * radius / len;
        } else if (kind == 1) {
            p[2] = (x * x - y * y) / (2 * 300.0);
        } else {
            p[2] = 60 * exp(-(x * x + y * y) / (2 * 80.0 * 80.0)) + 8 * sin(x / 25) * cos(y / 30);
        }
    }
}

int main(int argc, char **argv) {
    static const char *kinds[3] = {"dome", "saddle", "wavy"};
    static const int sizes[2] = {38, 62}; /* 1521 and 3969 vertices */
    double hull_pts[10] = {1, 1, 1.55, 1, 1.55, 1.1, 1.1, 1.55, 1, 1.55};
    infl_stretch_hull hull = {5, hull_pts};
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    int s, k, rep;
    (void)argv;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = argc > 1 ? atoi(argv[1]) : 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    for (s = 0; s < 2; s++)
        for (k = 0; k < 3; k++) {
            infl_mesh m;
            infl_flatten_result r;
            infl_flatten_opts o;
            double best = 1e300, lscm_s = 1e300, t0, *uv;
            int iters = 0, conv = 0;
            double efit = 0, e0 = 0;
            int flipped = 0, crossings = 0;
            bench_target(ctx, sizes[s], k, &m);
            uv = (double *)malloc(sizeof(double) * 2 * (size_t)m.num_vertices);
            for (rep = 0; rep < 3; rep++) {
                t0 = bench_now();
                if (infl_lscm(ctx, &m, NULL, uv) != INFL_OK) { fprintf(stderr, "%s\n", infl_ctx_message(ctx)); return 1; }
                lscm_s = fmin(lscm_s, bench_now() - t0);
                infl_flatten_defaults(&o);
                t0 = bench_now();
                if (infl_flatten(ctx, &m, &hull, &o, &r) != INFL_OK) { fprintf(stderr, "%s\n", infl_ctx_message(ctx)); return 1; }
                best = fmin(best, bench_now() - t0);
                iters = r.iterations;
                conv = r.converged;
                efit = r.fit_energy;
                e0 = r.fit_energy_initial;
                flipped = r.overlap_after.flipped_triangles;
                crossings = r.overlap_after.boundary_intersections;
                infl_flatten_result_free(ctx, &r);
            }
            printf("{\"bench\": \"flatten\", \"case\": \"%s\", \"n\": %d, \"triangles\": %d, \"seconds\": %.4f, "
                   "\"lscm_seconds\": %.4f, \"iterations\": %d, \"converged\": %d, \"fit_energy\": %.3e, "
                   "\"fit_energy_lscm\": %.3e, \"flipped\": %d, \"boundary_crossings\": %d, \"threads\": %d}\n",
                   kinds[k], m.num_vertices, m.num_triangles, best, lscm_s, iters, conv, efit, e0, flipped, crossings,
                   cfg.num_threads);
            fflush(stdout);
            free(uv);
            infl_mesh_free(ctx, &m);
        }
    infl_ctx_destroy(ctx);
    return 0;
}
