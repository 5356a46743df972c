/* bench_coarsened — the full coarsened design stage (paper §8.1: local-global
   flattening, L-BFGS-B on the parameters, then jointly, with continuation) with the
   built-in cosine family's material model, on a dome and a saddle of about 1.5k and
   4k vertices (mm). One JSON line per case.
   Usage: bench_coarsened [threads] [bend_weight orientation_weight smoothness_weight] */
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
            if (!bench_dome_saddle(ctx, sizes[s], k, &target)) return 1;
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
