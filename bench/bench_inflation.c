/* Inflation benchmark: a sheet with parallel fusing curves (the channels of the
   paper's tube patterns; the curves end short of the outline so the channels
   connect) meshed by infl_sheet_mesh, inflated from flat at 50 kPa with the
   default options. One JSON object per case: n (vertices), variables, iterations,
   converged, relative gradient, seconds and the split (mesh, assembly,
   factorization, solve), peak RSS in MB.
   usage: bench_inflation [TARGET_VERTICES [SPACING_MM [PRESSURE_KPA [free|mirror]]]]
          (default 100000 10 50 mirror; "mirror" = planar_fused, the top/bottom mirror-symmetric
          equilibrium; "free" = no symmetry assumed, the flat state may buckle) */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>

static double bench_infl_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double bench_infl_cpu(void) { /* user + system CPU seconds of the process (all threads) */
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

static double bench_infl_peak_mb(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0; /* Linux: kilobytes */
}

int main(int argc, char **argv) {
    long target = argc > 1 ? atol(argv[1]) : 100000;
    double spacing = argc > 2 ? atof(argv[2]) : 10;
    double pressure = argc > 3 ? atof(argv[3]) : 50;
    int mirror = !(argc > 4 && !strcmp(argv[4], "free"));
    double W = 400, H = 250;
    int ncurves = (int)(W / spacing + 0.5) - 1;
    infl_ctx *ctx = NULL;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    infl_curve_set cs;
    cs.num_curves = ncurves + 1;
    cs.curves = calloc((size_t)cs.num_curves, sizeof(infl_curve));
    double outline[8] = { 0, 0, W, 0, W, H, 0, H };
    double *pts = calloc(4 * (size_t)ncurves, sizeof(double));
    if (!cs.curves || !pts) return 1;
    cs.curves[0].kind = INFL_CURVE_OUTLINE;
    cs.curves[0].closed = 1;
    cs.curves[0].num_points = 4;
    cs.curves[0].points = outline;
    for (int c = 0; c < ncurves; c++) {
        double x = spacing * (c + 1);
        pts[4 * c] = x;
        pts[4 * c + 1] = spacing;
        pts[4 * c + 2] = x;
        pts[4 * c + 3] = H - spacing;
        cs.curves[c + 1].kind = INFL_CURVE_FUSE;
        cs.curves[c + 1].num_points = 2;
        cs.curves[c + 1].points = pts + 4 * c;
    }
    infl_sheet_mesh_opts mo;
    infl_sheet_mesh_defaults(&mo);
    /* equilateral triangles of edge h: about 2 triangles of area sqrt(3)/4 h^2 per vertex;
       the refined mesh's edges average ~0.65 of the cap (measured: x1.35 gives about the target) */
    mo.max_edge_length = 1.35 * sqrt(W * H / (double)target * 2 / sqrt(3.0));
    infl_mesh rest;
    double t0 = bench_infl_now();
    infl_status st = infl_sheet_mesh(ctx, &cs, &mo, &rest);
    double mesh_s = bench_infl_now() - t0;
    if (st != INFL_OK) {
        fprintf(stderr, "bench_inflation: mesh: %s\n", infl_ctx_message(ctx));
        return 1;
    }
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = pressure;
    o.planar_fused = mirror;
    infl_sim_result r;
    double cpu0 = bench_infl_cpu();
    st = infl_sheet_simulate(ctx, &rest, &o, &r);
    double cpu_s = bench_infl_cpu() - cpu0;
    if (st != INFL_OK && st != INFL_ERR_NOT_CONVERGED) {
        fprintf(stderr, "bench_inflation: simulate: %s\n", infl_ctx_message(ctx));
        return 1;
    }
    printf("{\"bench\":\"inflation\",\"case\":\"parallel_curves_%gmm_%gkPa_%s\",\"n\":%d,\"triangles\":%d,"
           "\"variables\":%d,\"threads\":%d,\"iterations\":%d,\"factorizations\":%d,\"failed_factorizations\":%d,"
           "\"converged\":%s,\"gradient_rel\":%.3e,\"energy\":%.12e,\"cpu_seconds\":%.2f,\"seconds\":%.3f,\"mesh_seconds\":%.3f,\"assembly_seconds\":%.3f,\"factor_seconds\":%.3f,"
           "\"solve_seconds\":%.3f,\"volume_mm3\":%.6g,\"max_strain\":%.5f,\"peak_rss_mb\":%.1f}\n",
           spacing, pressure, mirror ? "mirror" : "free", (int)rest.num_vertices, (int)rest.num_triangles, (int)r.num_variables,
           infl_ctx_num_threads(ctx), r.iterations, r.factorizations, r.failed_factorizations, r.converged ? "true" : "false",
           r.gradient_rel, r.energy, cpu_s, r.seconds, mesh_s,
           r.assembly_seconds, r.factor_seconds, r.solve_seconds, r.volume, r.max_strain, bench_infl_peak_mb());
    infl_sim_result_free(ctx, &r);
    infl_mesh_free(ctx, &rest);
    free(pts);
    free(cs.curves);
    infl_ctx_destroy(ctx);
    return 0;
}
