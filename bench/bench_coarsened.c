/* bench_coarsened — the full coarsened design stage (paper §8.1: local-global
   flattening, L-BFGS-B on the parameters, then jointly, with continuation) with the
   built-in cosine family's material model, on a dome and a saddle of about 1.5k and
   4k vertices (mm). One JSON line per case.
   Usage: bench_coarsened [threads] [bend_weight orientation_weight smoothness_weight] */
#include "../inflatable.h"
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

/* n x n grid on [-150, 150]^2 mm: kind 0 dome (elliptic paraboloid, 60 mm high at the
   centre, 0 at the corners), 1 saddle z = (x^2 - y^2) / 600 */
static void bench_target(infl_ctx *ctx, int n, int kind, infl_mesh *m) {
    int i, j, t = 0;
    double a = 150;
    memset(m, 0, sizeof *m);
    m->num_vertices = (n + 1) * (n + 1);
    m->num_triangles = 2 * n * n;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double x = -a + 2 * a * i / n, y = -a + 2 * a * j / n, *p = m->vertices + 3 * (j * (n + 1) + i);
            p[0] = x;
            p[1] = y;
            p[2] = kind == 0 ? 60 * (1 - 0.5 * (x * x + y * y) / (a * a)) : (x * x - y * y) / 600.0;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int32_t v0 = j * (n + 1) + i, v1 = v0 + 1, v2 = v0 + n + 1, v3 = v2 + 1, *q = m->triangles + 3 * t;
            if ((i + j) % 2 == 0) { q[0] = v0; q[1] = v1; q[2] = v3; q[3] = v0; q[4] = v3; q[5] = v2; }
            else { q[0] = v0; q[1] = v1; q[2] = v2; q[3] = v1; q[4] = v3; q[5] = v2; }
            t += 2;
        }
}

int main(int argc, char **argv) {
    static const char *kinds[2] = {"dome", "saddle"};
    static const int sizes[2] = {38, 62}; /* 1521 and 3969 vertices */
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_material_model *model = NULL;
    infl_coarsened_opts opts;
    const infl_database *db = infl_database_builtin("cosine");
    int s, k;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = argc > 1 ? atoi(argv[1]) : 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    if (!db || infl_material_model_create(ctx, db, &model) != INFL_OK) {
        fprintf(stderr, "bench_coarsened: no cosine model\n");
        return 1;
    }
    infl_coarsened_defaults(&opts);
    if (argc > 4) {
        opts.bend_weight = atof(argv[2]);
        opts.orientation_weight = atof(argv[3]);
        opts.smoothness_weight = atof(argv[4]);
    }
    for (s = 0; s < 2; s++)
        for (k = 0; k < 2; k++) {
            infl_mesh target;
            infl_coarsened_result r;
            infl_status st;
            double t0;
            bench_target(ctx, sizes[s], k, &target);
            t0 = bench_now();
            st = infl_coarsened_design(ctx, &target, model, &opts, &r);
            if (st != INFL_OK) {
                fprintf(stderr, "bench_coarsened: %s: %s\n", kinds[k], infl_ctx_message(ctx));
                infl_mesh_free(ctx, &target);
                continue;
            }
            printf("{\"bench\":\"coarsened\",\"case\":\"%s\",\"n\":%d,\"triangles\":%d,\"threads\":%d,\"seconds\":%.3f,"
                   "\"flatten_s\":%.3f,\"iterations\":%d,\"evaluations\":%d,\"fit_energy\":%.4g,\"fit_energy_initial\":%.4g,"
                   "\"fit_energy_local_global\":%.4g,\"bend_energy\":%.4g,\"reg_energy\":%.4g,\"fit_error_rms\":%.5f,"
                   "\"overlapping\":%d}\n",
                   kinds[k], (int)target.num_vertices, (int)target.num_triangles, cfg.num_threads, bench_now() - t0,
                   r.seconds_flatten, r.iterations, r.evaluations, r.fit_energy, r.fit_energy_initial,
                   r.fit_energy_local_global, r.bend_energy, r.reg_energy, r.fit_error_rms, r.overlap.overlapping);
            fflush(stdout);
            infl_coarsened_result_free(ctx, &r);
            infl_mesh_free(ctx, &target);
        }
    infl_material_model_free(ctx, model);
    infl_ctx_destroy(ctx);
    return 0;
}
