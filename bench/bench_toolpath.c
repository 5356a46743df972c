/* Toolpath planning and G-code writing on dash patterns (paper Fig. 19 style: short
   fusing segments with teardrops) filling the paper's bed, plus an outline.
   Prints one JSON object per case: n (curves), plan_s, gcode_s, gcode_bytes,
   weld_m, travel_m, nn_travel_m, travel_vs_nn, estimated_h.
   usage: bench_toolpath [N ...]   (default 1000 10000 40000) */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int count_bytes(void *user, const void *data, size_t size) {
    (void)data;
    *(size_t *)user += size;
    return 0;
}

int main(int argc, char **argv) {
    int cases[16] = {1000, 10000, 40000}, ncases = 3, c;
    infl_ctx *ctx = NULL;
    if (argc > 1) {
        ncases = 0;
        for (c = 1; c < argc && ncases < 16; c++) cases[ncases++] = atoi(argv[c]);
    }
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    for (c = 0; c < ncases; c++) {
        int n = cases[c], k, side = (int)ceil(sqrt((double)n * 1500.0 / 2400.0));
        double pitch = 1500.0 / side, t0, t1, t2;
        infl_curve_set s;
        infl_toolpath_opts o;
        infl_toolpath tp;
        double outline[8] = {0, 0, 1500, 0, 1500, 2400, 0, 2400}, *seg;
        size_t bytes = 0;
        infl_status st;
        s.num_curves = n + 1;
        s.curves = calloc((size_t)n + 1, sizeof(infl_curve));
        seg = malloc(sizeof(double) * 4 * (size_t)n);
        s.curves[0].kind = INFL_CURVE_OUTLINE;
        s.curves[0].closed = 1;
        s.curves[0].num_points = 4;
        s.curves[0].points = outline;
        for (k = 0; k < n; k++) {
            /* dash of length 0.75 pitch at an angle varying over the sheet */
            int i = k % side, j = k / side;
            double cx = pitch * (i + 0.5), cy = pitch * (j + 0.5), a = 0.8 * sin(cx / 300.0) + 0.5 * cos(cy / 400.0);
            double h = 0.375 * pitch;
            if (cy > 2390) cy = 2390 - pitch * 0.5 * (k % 3);
            seg[4 * k] = cx - h * cos(a);
            seg[4 * k + 1] = cy - h * sin(a);
            seg[4 * k + 2] = cx + h * cos(a);
            seg[4 * k + 3] = cy + h * sin(a);
            s.curves[k + 1].kind = INFL_CURVE_FUSE;
            s.curves[k + 1].num_points = 2;
            s.curves[k + 1].points = seg + 4 * k;
        }
        infl_toolpath_defaults(&o);
        o.margin_mm = 5.0;
        t0 = now();
        st = infl_toolpath_plan(ctx, &s, &o, &tp);
        t1 = now();
        if (st != INFL_OK) {
            fprintf(stderr, "plan failed: %s\n", infl_ctx_message(ctx));
            return 1;
        }
        infl_toolpath_write_gcode_to(ctx, &tp, count_bytes, &bytes);
        t2 = now();
        printf("{\"bench\":\"toolpath\",\"case\":\"dashes\",\"n\":%d,\"welds\":%d,\"plan_s\":%.3f,\"gcode_s\":%.3f,"
               "\"gcode_bytes\":%zu,\"weld_m\":%.2f,\"travel_m\":%.2f,\"nn_travel_m\":%.2f,\"travel_vs_nn\":%.4f,"
               "\"pruned\":%d,\"merged\":%d,\"teardrops\":%d,\"estimated_h\":%.2f}\n",
               n + 1, (int)tp.num_paths, t1 - t0, t2 - t1, bytes, tp.weld_length_mm / 1000, tp.travel_length_mm / 1000,
               tp.nearest_neighbour_travel_mm / 1000, tp.travel_length_mm / tp.nearest_neighbour_travel_mm,
               (int)tp.num_pruned, (int)tp.num_merged, (int)tp.num_teardrops, tp.estimated_seconds / 3600);
        fflush(stdout);
        infl_toolpath_free(ctx, &tp);
        free(seg);
        free(s.curves);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
