/* bench_homog_tiling: finite N x N tilings simulated by the forward model (sim) against
   the periodic homogenization (paper Fig. 4): centre-cell contraction for N = 2..NMAX.
   One JSON object per line. Usage: bench_homog_tiling [--nmax 8] [--resolution 8] */
#include "../inflatable.h"
#include "../tests/homog/homog_tiling.h"
#include <stdio.h>

static void run(const char *family, const double *params, double res, int nmax) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh cell;
    infl_homog_opts o;
    infl_homog_result r;
    int n;
    if (infl_ctx_create(&ctx, NULL)) return;
    if (infl_pattern_cell_mesh(ctx, infl_pattern_family_find(family), params, 5.0, res, &cell)) goto done;
    infl_homog_opts_defaults(&o);
    o.compute_stiffness = 0;
    if (infl_homogenize_mesh(ctx, &cell, &o, &r)) goto done;
    for (n = 2; n <= nmax; n++) {
        infl_mesh sheet;
        infl_sim_opts so;
        infl_sim_result sr;
        double s[2];
        if (!homog_tiling_build(ctx, &cell, n, &sheet)) break;
        infl_sim_defaults(&so);
        so.pressure_kpa = r.pressure_kpa;
        so.planar_fused = 1;
        so.max_iter = 400;
        if (infl_sheet_simulate(ctx, &sheet, &so, &sr) == INFL_OK || sr.top) {
            homog_tiling_centre_contraction(&cell, n, &sheet, sr.top, sr.bottom, s);
            printf("{\"bench\":\"homog_tiling\",\"case\":\"%s\",\"n\":%d,\"vertices\":%d,\"centre_s\":[%.6f,%.6f],"
                   "\"periodic_s\":[%.6f,%.6f],\"error\":%.3e,\"converged\":%d,\"seconds\":%.2f}\n",
                   family, n, (int)sheet.num_vertices, s[0], s[1], r.s[0], r.s[1],
                   fmax(fabs(s[0] - r.s[0]), fabs(s[1] - r.s[1])), sr.converged, sr.seconds);
            fflush(stdout);
            infl_sim_result_free(ctx, &sr);
        }
        infl_mesh_free(ctx, &sheet);
    }
    infl_cell_mesh_free(ctx, &cell);
done:
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    int nmax = 8, i;
    double res = 1.0 / 8;
    double cosine[3] = {0.3, 0, 0}, ell[3] = {36, 0.1, 0.32};
    for (i = 1; i + 1 < argc; i++) {
        if (!strcmp(argv[i], "--nmax")) nmax = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--resolution")) res = 1.0 / atof(argv[++i]);
    }
    run("cosine", cosine, res, nmax);
    run("elliptic_holes", ell, res, nmax);
    return 0;
}
