/* Finite tiling (paper Fig. 4): N x N tilings of a cell simulated by the forward model
   (sim) approach the periodic contraction in their centre cell as N grows; cosine and
   elliptic-hole cells, N = 2..4 (bench/bench_homog_tiling goes to N = 8). */
#include "../harness.h"
#include "homog_tiling.h"

static void run_family(const char *family, const double *params, double res, double tol4) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh cell;
    infl_homog_opts o;
    infl_homog_result r;
    const infl_pattern_family *f = infl_pattern_family_find(family);
    double err[5] = {0, 0, 0, 0, 0};
    int n;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    CHECK_OK(infl_pattern_cell_mesh(ctx, f, params, 5.0, res, &cell));
    infl_homog_opts_defaults(&o);
    o.compute_stiffness = 0;
    CHECK_OK(infl_homogenize_mesh(ctx, &cell, &o, &r));
    for (n = 2; n <= 4; n++) {
        infl_mesh sheet;
        infl_sim_opts so;
        infl_sim_result sr;
        double s[2];
        REQUIRE(homog_tiling_build(ctx, &cell, n, &sheet));
        infl_sim_defaults(&so);
        so.pressure_kpa = r.pressure_kpa;
        so.planar_fused = 1;
        CHECK_OK(infl_sheet_simulate(ctx, &sheet, &so, &sr));
        homog_tiling_centre_contraction(&cell, n, &sheet, sr.top, sr.bottom, s);
        err[n] = fmax(fabs(s[0] - r.s[0]), fabs(s[1] - r.s[1]));
        printf("    %s N=%d (%d vertices): centre s = (%.5f, %.5f), periodic (%.5f, %.5f), error %.2e\n", family, n,
               (int)sheet.num_vertices, s[0], s[1], r.s[0], r.s[1], err[n]);
        infl_sim_result_free(ctx, &sr);
        infl_mesh_free(ctx, &sheet);
    }
    CHECK(err[3] < err[2] && err[4] < err[3]);
    CHECK(err[4] < tol4);
    infl_cell_mesh_free(ctx, &cell);
    infl_ctx_destroy(ctx);
}

static void test_tiling_cosine(void) {
    double p[3] = {0.3, 0, 0};
    run_family("cosine", p, 1.0 / 8, 3e-3);
}
static void test_tiling_elliptic_holes(void) {
    double p[3] = {36, 0.1, 0.32};
    run_family("elliptic_holes", p, 1.0 / 8, 3e-3);
}

static const infl_test TESTS[] = {
    TEST(test_tiling_cosine),
    TEST(test_tiling_elliptic_holes),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
