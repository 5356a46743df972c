/* bench_homog: one cell per family at the reference resolution (mesh edge h/25):
   mesh + equilibrium + full stiffness on one thread. One JSON object per line;
   "cpu_seconds" is the process CPU time (clock()) of the best run, "seconds" its wall time
   (the machine may be shared, so CPU time is the figure to compare).
   Usage: bench_homog [--family F] [--params a,b,c] [--resolution R] [--repeat N] */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void bench_homog_num(double v, const char *after) {
    if (isfinite(v)) printf("%.6g%s", v, after);
    else printf("null%s", after);
}
static int g_stable = 1; /* --stable 0: keep unstable planar equilibria (opts.stable_equilibrium) */
static void run(const char *family, const double *params, double resolution, int repeat) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_homog_opts o;
    infl_homog_result r;
    const infl_pattern_family *f = infl_pattern_family_find(family);
    double best = 1e300, best_cpu = 1e300, mesh_cpu = -1.0;
    int k;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (!f || infl_ctx_create(&ctx, &cfg) != INFL_OK) return;
    infl_homog_opts_defaults(&o);
    o.resolution = resolution;
    o.stable_equilibrium = g_stable;
    {
        /* the meshing phase alone (patterns: curves, periodic CDT, mirroring) */
        infl_cell_mesh mesh;
        clock_t c0 = clock();
        if (infl_pattern_cell_mesh(ctx, f, params, o.cell_size_mm, resolution, &mesh) == INFL_OK) {
            mesh_cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
            infl_cell_mesh_free(ctx, &mesh);
        }
    }
    for (k = 0; k < repeat; k++) {
        clock_t c0 = clock();
        infl_status st = infl_homogenize_cell(ctx, f, params, &o, &r);
        double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
        if (cpu < best_cpu) best_cpu = cpu;
        if (st) {
            printf("{\"bench\":\"homog\",\"case\":\"%s\",\"error\":\"%s\"}\n", family, infl_ctx_message(ctx));
            infl_ctx_destroy(ctx);
            return;
        }
        if (r.seconds < best) best = r.seconds;
    }
    printf("{\"bench\":\"homog\",\"case\":\"%s\",\"params\":[%.6g,%.6g,%.6g],\"n\":%d,\"resolution\":%.6g,"
           "\"seconds\":%.4f,\"cpu_seconds\":%.4f,\"mesh_cpu_seconds\":%.4f,\"newton_iterations\":%d,\"s\":[%.7f,%.7f],\"s3\":%.3g,",
           family, params[0], f->num_params > 1 ? params[1] : 0.0, f->num_params > 2 ? params[2] : 0.0,
           (int)r.num_vertices, resolution, best, best_cpu, mesh_cpu, (int)r.newton_iterations, r.s[0], r.s[1], r.s3);
    /* stiffnesses are NaN for a buckled cell: JSON null */
    fputs("\"Cs\":[", stdout);
    for (k = 0; k < 9; k++) bench_homog_num(r.Cs[k], k < 8 ? "," : "],\"q\":[");
    for (k = 0; k < 5; k++) bench_homog_num(r.q[k], k < 4 ? "," : "],\"kb_min\":");
    bench_homog_num(r.kb_min, ",\"kb_max\":");
    bench_homog_num(r.kb_max, ",\"ks_min\":");
    bench_homog_num(r.ks_min, ",\"ks_max\":");
    bench_homog_num(r.ks_max, "");
    printf(",\"planar\":%d,\"restarted\":%d,\"shifted\":%d,\"escaped\":%d,\"min_eigenvalue\":%.3g}\n", (int)r.planar,
           (int)r.restarted, (int)r.shifted, (int)r.escaped, r.min_eigenvalue);
    fflush(stdout);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    const char *family = NULL;
    double params[3] = {0, 0, 0}, resolution = 1.0 / 25.0;
    int repeat = 1, i;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--family") == 0 && i + 1 < argc) family = argv[++i];
        else if (strcmp(argv[i], "--params") == 0 && i + 1 < argc) {
            char *s = argv[++i];
            int k = 0;
            while (k < 3 && *s) {
                size_t used = infl_parse_double(s, &params[k++]);
                if (!used) break;
                s += used;
                if (*s == ',') s++;
            }
        } else if (strcmp(argv[i], "--resolution") == 0 && i + 1 < argc) resolution = 1.0 / atof(argv[++i]);
        else if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = atoi(argv[++i]);
        else if (strcmp(argv[i], "--stable") == 0 && i + 1 < argc) g_stable = atoi(argv[++i]);
    }
    if (family) {
        run(family, params, resolution, repeat);
        return 0;
    }
    {
        double cosine[3] = {0.18367346938775508, 0, 0}, ell[3] = {36, 0.1, 0.32}, dash[3] = {0.4, 0.6, 0};
        double tubes[3] = {0, 0, 0}, vor[3] = {1, 0, 0}, star[3] = {0.3, 0, 0};
        run("cosine", cosine, resolution, repeat);
        run("tubes", tubes, resolution, repeat);
        run("dash", dash, resolution, repeat);
        run("elliptic_holes", ell, resolution, repeat);
        run("voronoi", vor, resolution, repeat);
        run("three_star", star, resolution, repeat);
    }
    return 0;
}
