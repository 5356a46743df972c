/* bench_design — the whole design flow (coarsened design, stripes, extraction, sheet
   mesh, inflation, full-scale shape optimization) on a dome and a saddle target of
   1.5k vertices (300 x 300 mm), built-in cosine database. One JSON line per case with
   the shape errors before and after the shape optimization (after: of the free equilibrium,
   springs released, and of the target-attracted one) and the stage times.
   Usage: bench_design [cell_mm] [shape_opt_iterations] [threads] [rounds] [weight_decay] */
#include "../inflatable.h"
#include "bench_grid.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double bench_design_cpu(void) { return (double)clock() / CLOCKS_PER_SEC; }

int main(int argc, char **argv) {
    static const char *kinds[2] = {"dome", "saddle"};
    double cell = argc > 1 ? atof(argv[1]) : 0;
    int iterations = argc > 2 ? atoi(argv[2]) : 40;
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = argc > 3 ? atoi(argv[3]) : 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    for (int k = 0; k < 2; k++) {
        infl_mesh target;
        infl_design_opts opts;
        infl_design_result r;
        if (!bench_dome_saddle(ctx, 38, k, &target)) return 1;
        infl_design_defaults(&opts);
        opts.cell_size_mm = cell;
        opts.shape_opt_iterations = iterations;
        if (argc > 4) opts.shape_opt_rounds = atoi(argv[4]);
        if (argc > 5) opts.shape_opt_weight_decay = atof(argv[5]);
        double c0 = bench_design_cpu();
        infl_status st = infl_design(ctx, &target, &opts, &r);
        double cpu = bench_design_cpu() - c0;
        if (st != INFL_OK) {
            printf("{\"bench\":\"design\",\"case\":\"%s\",\"error\":\"%s\"}\n", kinds[k], infl_ctx_message(ctx));
        } else {
            printf("{\"bench\":\"design\",\"case\":\"%s\",\"n\":%d,\"sheet_vertices\":%d,\"cell_mm\":%.2f,"
                   "\"shape_error_mean_rel_before\":%.5f,\"shape_error_max_rel_before\":%.5f,"
                   "\"shape_error_mean_rel\":%.5f,\"shape_error_max_rel\":%.5f,\"shape_opt_iterations\":%d,"
                   "\"shape_opt_evaluations\":%d,\"shape_opt_newton_iterations\":%d,\"equilibrium_converged\":%d,"
                   "\"seconds_coarsened\":%.2f,\"seconds_stripes_extract_mesh\":%.2f,\"seconds_inflation\":%.2f,"
                   "\"seconds_shape_opt\":%.2f,\"released\":%d,\"shape_error_mean_rel_attracted\":%.5f,"
                   "\"shape_error_max_rel_attracted\":%.5f,\"release_newton_iterations\":%d,"
                   "\"release_gradient_rel\":%.3g,\"seconds_release\":%.2f,\"shape_error_mean_rel_remeshed\":%.5f,"
                   "\"shape_error_max_rel_remeshed\":%.5f,\"remeshed_vertices\":%d,\"remeshed_iterations\":%d,"
                   "\"remeshed_converged\":%d,\"seconds_remesh_check\":%.2f,\"cpu_seconds\":%.2f}\n",
                   kinds[k], target.num_vertices, r.sheet.num_vertices, r.cell_size_mm, r.shape_error_mean_rel_before,
                   r.shape_error_max_rel_before, r.shape_error_mean_rel, r.shape_error_max_rel, r.shape_opt_iterations,
                   r.shape_opt_evaluations, r.shape_opt_newton_iterations, r.sim.converged,
                   r.seconds.flatten + r.seconds.coarsened, r.seconds.stripes + r.seconds.extract + r.seconds.mesh,
                   r.seconds.simulate, r.seconds.shape_opt, r.released, r.shape_error_mean_rel_attracted,
                   r.shape_error_max_rel_attracted, r.released ? r.sim.iterations : 0, r.sim.gradient_rel,
                   r.seconds.release, r.shape_error_mean_rel_remeshed, r.shape_error_max_rel_remeshed,
                   (int)r.remeshed_vertices, r.remeshed_iterations, r.remeshed_converged, r.seconds.remesh_check, cpu);
            infl_design_result_free(ctx, &r);
        }
        fflush(stdout);
        infl_mesh_free(ctx, &target);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
