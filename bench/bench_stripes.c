/* bench_stripes — two orthogonal stripe patterns (Knöppel et al. 2015) on the
   flattening of a synthetic 1.5k- and 4k-vertex target (a wavy dome, mm), aligned with
   the flattening's frame (per-triangle frame angles averaged to vertices as a line
   field), at a frequency giving about 30 periods across the sheet. One JSON line per case. */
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

static void bench_target(infl_ctx *ctx, int n, infl_mesh *m) {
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
            p[2] = 60 * exp(-(x * x + y * y) / (2 * 80.0 * 80.0)) + 8 * sin(x / 25) * cos(y / 30);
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
    static const int sizes[2] = {38, 62};
    double hull_pts[10] = {1, 1, 1.55, 1, 1.55, 1.1, 1.1, 1.55, 1, 1.55};
    infl_stretch_hull hull = {5, hull_pts};
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    int s, rep;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = argc > 1 ? atoi(argv[1]) : 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    for (s = 0; s < 2; s++) {
        infl_mesh target, flat;
        infl_flatten_result fr;
        infl_stripe_result a, b;
        double *angle, *acc, best = 1e300, t0, lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, freq;
        int32_t v, t, zeros = 0, branches = 0;
        int iters_a = 0, iters_b = 0;
        double res_a = 0;
        bench_target(ctx, sizes[s], &target);
        if (infl_flatten(ctx, &target, &hull, NULL, &fr) != INFL_OK) { fprintf(stderr, "%s\n", infl_ctx_message(ctx)); return 1; }
        flat = target;
        flat.vertices = (double *)malloc(sizeof(double) * 3 * (size_t)target.num_vertices);
        for (v = 0; v < target.num_vertices; v++) {
            flat.vertices[3 * v] = fr.flat_positions[2 * v];
            flat.vertices[3 * v + 1] = fr.flat_positions[2 * v + 1];
            flat.vertices[3 * v + 2] = 0;
            lo[0] = fmin(lo[0], flat.vertices[3 * v]); hi[0] = fmax(hi[0], flat.vertices[3 * v]);
            lo[1] = fmin(lo[1], flat.vertices[3 * v + 1]); hi[1] = fmax(hi[1], flat.vertices[3 * v + 1]);
        }
        /* per-vertex frame angle: half the circular mean of the doubled triangle angles */
        angle = (double *)malloc(sizeof(double) * (size_t)target.num_vertices);
        acc = (double *)calloc(2 * (size_t)target.num_vertices, sizeof(double));
        for (t = 0; t < target.num_triangles; t++) {
            int k;
            for (k = 0; k < 3; k++) {
                v = target.triangles[3 * t + k];
                acc[2 * v] += cos(2 * fr.frames.frame_angle[t]);
                acc[2 * v + 1] += sin(2 * fr.frames.frame_angle[t]);
            }
        }
        for (v = 0; v < target.num_vertices; v++) angle[v] = 0.5 * atan2(acc[2 * v + 1], acc[2 * v]);
        freq = 30.0 / fmax(hi[0] - lo[0], hi[1] - lo[1]);
        for (rep = 0; rep < 3; rep++) {
            t0 = bench_now();
            if (infl_stripes_pair(ctx, &flat, angle, freq, NULL, &a, &b) != INFL_OK) {
                fprintf(stderr, "%s\n", infl_ctx_message(ctx));
                return 1;
            }
            best = fmin(best, bench_now() - t0);
            iters_a = a.iterations;
            iters_b = b.iterations;
            res_a = fmax(a.residual, b.residual);
            zeros = branches = 0;
            for (t = 0; t < a.num_singularities; t++) {
                zeros += a.singularities[t].kind == INFL_SINGULARITY_ZERO;
                branches += a.singularities[t].kind == INFL_SINGULARITY_BRANCH;
            }
            for (t = 0; t < b.num_singularities; t++) {
                zeros += b.singularities[t].kind == INFL_SINGULARITY_ZERO;
                branches += b.singularities[t].kind == INFL_SINGULARITY_BRANCH;
            }
            infl_stripe_result_free(ctx, &a);
            infl_stripe_result_free(ctx, &b);
        }
        printf("{\"bench\": \"stripes\", \"case\": \"wavy_dome_pair\", \"n\": %d, \"triangles\": %d, \"seconds\": %.4f, "
               "\"frequency_per_mm\": %.5f, \"iterations\": [%d, %d], \"residual\": %.2e, \"zeros\": %d, \"branches\": %d, "
               "\"flatten_seconds\": %.4f, \"threads\": %d}\n",
               target.num_vertices, target.num_triangles, best, freq, iters_a, iters_b, res_a, zeros, branches,
               fr.seconds, cfg.num_threads);
        fflush(stdout);
        free(flat.vertices);
        free(angle);
        free(acc);
        infl_flatten_result_free(ctx, &fr);
        infl_mesh_free(ctx, &target);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
