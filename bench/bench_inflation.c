/* Inflation benchmark: a sheet with parallel fusing curves (the channels of the
   paper's tube patterns; the curves end short of the outline so the channels
   connect) meshed by infl_sheet_mesh, inflated from flat at 50 kPa with the
   default options. One JSON object per case: n (vertices), variables, iterations,
   converged, relative gradient, seconds and the split (mesh, assembly,
   factorization, solve), peak RSS in MB.
   usage: bench_inflation [TARGET_VERTICES [SPACING_MM [PRESSURE_KPA [free|mirror [LEVELS [COARSE_TOL]]]]]]
          (default 100000 10 50 mirror 0; "mirror" = planar_fused, the top/bottom mirror-symmetric
          equilibrium; "free" = no symmetry assumed, the flat state may buckle; LEVELS > 0:
          coarse-to-fine, LEVELS coarser meshes of 1/4, 1/16, ... the vertices solved first (the
          coarsest from flat, to relative gradient COARSE_TOL, default 1e-6), each transferred
          with infl_sim_transfer as the next level's start; the times include every level) */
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

typedef struct bench_infl_sheet {
    infl_curve_set cs;
    double outline[8];
    double *pts;
} bench_infl_sheet;

static int bench_infl_curves(bench_infl_sheet *b, double W, double H, double spacing) {
    int ncurves = (int)(W / spacing + 0.5) - 1;
    b->cs.num_curves = ncurves + 1;
    b->cs.curves = calloc((size_t)b->cs.num_curves, sizeof(infl_curve));
    double outline[8] = { 0, 0, W, 0, W, H, 0, H };
    memcpy(b->outline, outline, sizeof outline);
    b->pts = calloc(4 * (size_t)(ncurves > 0 ? ncurves : 1), sizeof(double));
    if (!b->cs.curves || !b->pts) return 0;
    b->cs.curves[0].kind = INFL_CURVE_OUTLINE;
    b->cs.curves[0].closed = 1;
    b->cs.curves[0].num_points = 4;
    b->cs.curves[0].points = b->outline;
    for (int c = 0; c < ncurves; c++) {
        double x = spacing * (c + 1);
        b->pts[4 * c] = x;
        b->pts[4 * c + 1] = spacing;
        b->pts[4 * c + 2] = x;
        b->pts[4 * c + 3] = H - spacing;
        b->cs.curves[c + 1].kind = INFL_CURVE_FUSE;
        b->cs.curves[c + 1].num_points = 2;
        b->cs.curves[c + 1].points = b->pts + 4 * c;
    }
    return 1;
}

int main(int argc, char **argv) {
    long target = argc > 1 ? atol(argv[1]) : 100000;
    double spacing = argc > 2 ? atof(argv[2]) : 10;
    double pressure = argc > 3 ? atof(argv[3]) : 50;
    int mirror = !(argc > 4 && !strcmp(argv[4], "free"));
    int levels = argc > 5 ? atoi(argv[5]) : 0;
    double coarse_tol = argc > 6 ? atof(argv[6]) : 1e-6;
    if (levels < 0 || levels > 6) levels = 0;
    double W = 400, H = 250;
    infl_ctx *ctx = NULL;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    bench_infl_sheet sheet;
    if (!bench_infl_curves(&sheet, W, H, spacing)) return 1;
    infl_mesh prev_rest;
    memset(&prev_rest, 0, sizeof prev_rest);
    infl_sim_result prev;
    memset(&prev, 0, sizeof prev);
    double mesh_s = 0, cpu_total = 0, wall_total = 0, asm_s = 0, fac_s = 0, sol_s = 0;
    int coarse_iterations = 0, coarse_factorizations = 0;
    for (int level = levels; level >= 0; level--) {
        double tgt = (double)target / pow(4.0, level);
        infl_sheet_mesh_opts mo;
        infl_sheet_mesh_defaults(&mo);
        /* equilateral triangles of edge h: about 2 triangles of area sqrt(3)/4 h^2 per vertex;
           the refined mesh's edges average ~0.65 of the cap (measured: x1.35 gives about the target) */
        mo.max_edge_length = 1.35 * sqrt(W * H / tgt * 2 / sqrt(3.0));
        infl_mesh rest;
        double cpu0 = bench_infl_cpu(), t0 = bench_infl_now();
        infl_status st = infl_sheet_mesh(ctx, &sheet.cs, &mo, &rest);
        mesh_s += bench_infl_now() - t0;
        if (st != INFL_OK) {
            fprintf(stderr, "bench_inflation: mesh: %s\n", infl_ctx_message(ctx));
            return 1;
        }
        infl_sim_opts o;
        infl_sim_defaults(&o);
        o.pressure_kpa = pressure;
        o.planar_fused = mirror;
        o.max_iter = 400; /* the library default is 200; the 100k sheet needs more */
        if (level > 0) o.tolerance = coarse_tol;
        /* solver experiments: INFL_BENCH_CG / _REUSE / _PATCH / _NC / _EPS override newton_cg_iter /
           factor_reuse_iter / patch_solves / negative_curvature / relaxed_stiffness_eps */
        if (getenv("INFL_BENCH_CG")) o.newton_cg_iter = atoi(getenv("INFL_BENCH_CG"));
        if (getenv("INFL_BENCH_REUSE")) o.factor_reuse_iter = atoi(getenv("INFL_BENCH_REUSE"));
        if (getenv("INFL_BENCH_PATCH")) o.patch_solves = atoi(getenv("INFL_BENCH_PATCH"));
        if (getenv("INFL_BENCH_NC")) o.negative_curvature = atoi(getenv("INFL_BENCH_NC"));
        if (getenv("INFL_BENCH_EPS")) o.relaxed_stiffness_eps = atof(getenv("INFL_BENCH_EPS"));
        double *start = NULL;
        if (prev.top) {
            o.ordering = prev.ordering_used; /* the coarse level's choice (no second AUTO trial) */
            start = malloc(6 * sizeof(double) * (size_t)rest.num_vertices);
            if (!start) return 1;
            st = infl_sim_transfer(ctx, &prev_rest, prev.top, prev.bottom, &rest, start, start + 3 * (size_t)rest.num_vertices);
            if (st != INFL_OK) {
                fprintf(stderr, "bench_inflation: transfer: %s\n", infl_ctx_message(ctx));
                return 1;
            }
            o.start_top = start;
            o.start_bottom = start + 3 * (size_t)rest.num_vertices;
            infl_sim_result_free(ctx, &prev);
            infl_mesh_free(ctx, &prev_rest);
        }
        infl_sim_result r;
        st = infl_sheet_simulate(ctx, &rest, &o, &r);
        free(start);
        double cpu_s = bench_infl_cpu() - cpu0;
        cpu_total += cpu_s;
        wall_total += bench_infl_now() - t0;
        if (st != INFL_OK && st != INFL_ERR_NOT_CONVERGED) {
            fprintf(stderr, "bench_inflation: simulate: %s\n", infl_ctx_message(ctx));
            return 1;
        }
        asm_s += r.assembly_seconds;
        fac_s += r.factor_seconds;
        sol_s += r.solve_seconds;
        if (level > 0) {
            coarse_iterations += r.iterations;
            coarse_factorizations += r.factorizations;
            printf("{\"bench\":\"inflation_level\",\"case\":\"parallel_curves_%gmm_%gkPa_%s\",\"level\":%d,\"n\":%d,"
                   "\"variables\":%d,\"iterations\":%d,\"factorizations\":%d,\"failed_factorizations\":%d,"
                   "\"converged\":%s,\"gradient_rel\":%.3e,\"energy\":%.12e,\"cpu_seconds\":%.2f}\n",
                   spacing, pressure, mirror ? "mirror" : "free", level, (int)rest.num_vertices, (int)r.num_variables,
                   r.iterations, r.factorizations, r.failed_factorizations, r.converged ? "true" : "false", r.gradient_rel,
                   r.energy, cpu_s);
            fflush(stdout);
            prev = r;
            prev_rest = rest;
            continue;
        }
        printf("{\"bench\":\"inflation\",\"case\":\"parallel_curves_%gmm_%gkPa_%s%s\",\"n\":%d,\"triangles\":%d,"
               "\"variables\":%d,\"threads\":%d,\"levels\":%d,\"iterations\":%d,\"factorizations\":%d,\"failed_factorizations\":%d,"
               "\"coarse_iterations\":%d,\"coarse_factorizations\":%d,"
               "\"cg_iterations\":%d,\"reused_factors\":%d,\"patch_solves\":%d,\"patch_iterations\":%d,\"patch_factorizations\":%d,\"newton_cg_iter\":%d,\"factor_reuse_iter\":%d,"
               "\"converged\":%s,\"gradient_rel\":%.3e,\"energy\":%.12e,\"cpu_seconds\":%.2f,\"seconds\":%.3f,"
               "\"mesh_seconds\":%.3f,\"assembly_seconds\":%.3f,\"factor_seconds\":%.3f,"
               "\"solve_seconds\":%.3f,\"volume_mm3\":%.6g,\"max_strain\":%.5f,\"peak_rss_mb\":%.1f}\n",
               spacing, pressure, mirror ? "mirror" : "free", levels ? "_multilevel" : "", (int)rest.num_vertices,
               (int)rest.num_triangles, (int)r.num_variables, infl_ctx_num_threads(ctx), levels, r.iterations,
               r.factorizations, r.failed_factorizations, coarse_iterations, coarse_factorizations, r.cg_iterations,
               r.reused_factors, r.patch_solves, r.patch_iterations, r.patch_factorizations, o.newton_cg_iter, o.factor_reuse_iter, r.converged ? "true" : "false", r.gradient_rel, r.energy, cpu_total, wall_total, mesh_s, asm_s, fac_s, sol_s,
               r.volume, r.max_strain, bench_infl_peak_mb());
        infl_sim_result_free(ctx, &r);
        infl_mesh_free(ctx, &rest);
    }
    free(sheet.pts);
    free(sheet.cs.curves);
    infl_ctx_destroy(ctx);
    return 0;
}
