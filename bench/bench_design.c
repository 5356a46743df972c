/* bench_design — the whole design flow (coarsened design, stripes, extraction, sheet
   mesh, inflation, full-scale shape optimization) on a dome and a saddle target of
   1.5k vertices (300 x 300 mm), built-in cosine database. One JSON line per case with
   the shape errors before and after the shape optimization and the stage times.
   Usage: bench_design [cell_mm] [shape_opt_iterations] [threads] */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double bench_design_cpu(void) { return (double)clock() / CLOCKS_PER_SEC; }

/* n x n grid on [-150, 150]^2 mm: kind 0 dome (elliptic paraboloid, 60 mm high at the
   centre, 0 at the corners), 1 saddle z = (x^2 - y^2) / 600 */
static int bench_design_target(infl_ctx *ctx, int n, int kind, infl_mesh *m) {
    int i, j, t = 0;
    double a = 150;
    memset(m, 0, sizeof *m);
    m->num_vertices = (n + 1) * (n + 1);
    m->num_triangles = 2 * n * n;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    if (!m->vertices || !m->triangles) return 0;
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
    return 1;
}

int main(int argc, char **argv) {
    static const char *kinds[2] = {"dome", "saddle"};
    double cell = argc > 1 ? atof(argv[1]) : 0;
    int iterations = argc > 2 ? atoi(argv[2]) : 20;
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = argc > 3 ? atoi(argv[3]) : 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    for (int k = 0; k < 2; k++) {
        infl_mesh target;
        infl_design_opts opts;
        infl_design_result r;
        if (!bench_design_target(ctx, 38, k, &target)) return 1;
        infl_design_defaults(&opts);
        opts.cell_size_mm = cell;
        opts.shape_opt_iterations = iterations;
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
                   "\"seconds_shape_opt\":%.2f,\"cpu_seconds\":%.2f}\n",
                   kinds[k], target.num_vertices, r.sheet.num_vertices, r.cell_size_mm, r.shape_error_mean_rel_before,
                   r.shape_error_max_rel_before, r.shape_error_mean_rel, r.shape_error_max_rel, r.shape_opt_iterations,
                   r.shape_opt_evaluations, r.shape_opt_newton_iterations, r.sim.converged,
                   r.seconds.flatten + r.seconds.coarsened, r.seconds.stripes + r.seconds.extract + r.seconds.mesh,
                   r.seconds.simulate, r.seconds.shape_opt, cpu);
            infl_design_result_free(ctx, &r);
        }
        fflush(stdout);
        infl_mesh_free(ctx, &target);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
