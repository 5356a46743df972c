/* tests of homog on straight channels (tubes, strips): the exact finite-pressure
   relations of DESIGN §7, the Pi -> 0 limits 2/pi and f + (2/pi)(1 - f), the
   anisotropy of the stiffness and the symmetries of mirrored cells. */
#include "../harness.h"
#include "homog/homog.h"
#include "homog_test_mesh.h"
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* exact periodic tubes (DESIGN §7): (l1 - l1^-3 l2^-2)/l2 = 3 Pi l1/pi, (l2 - l1^-2 l2^-3)/l1 = 3 Pi l1 / (2 pi) */
static void tubes_exact(double pi_, double *sperp, double *spar) {
    double l1 = 1.0, l2 = 1.0;
    int it;
    for (it = 0; it < 100; it++) {
        double f1 = (l1 - pow(l1, -3) * pow(l2, -2)) / l2 - 3 * pi_ * l1 / M_PI;
        double f2 = (l2 - pow(l1, -2) * pow(l2, -3)) / l1 - 3 * pi_ * l1 / (2 * M_PI);
        double e = 1e-7, j11, j12, j21, j22, det;
        j11 = ((l1 + e - pow(l1 + e, -3) * pow(l2, -2)) / l2 - 3 * pi_ * (l1 + e) / M_PI - f1) / e;
        j12 = ((l1 - pow(l1, -3) * pow(l2 + e, -2)) / (l2 + e) - 3 * pi_ * l1 / M_PI - f1) / e;
        j21 = ((l2 - pow(l1 + e, -2) * pow(l2, -3)) / (l1 + e) - 3 * pi_ * (l1 + e) / (2 * M_PI) - f2) / e;
        j22 = ((l2 + e - pow(l1, -2) * pow(l2 + e, -3)) / l1 - 3 * pi_ * l1 / (2 * M_PI) - f2) / e;
        det = j11 * j22 - j12 * j21;
        l1 -= (j22 * f1 - j12 * f2) / det;
        l2 -= (-j21 * f1 + j11 * f2) / det;
    }
    *sperp = 2 * l1 / M_PI;
    *spar = l2;
}

/* 2h x 2h cell [-h, h]^2, lines (or strips of width f h) at x = -h/2 and x = h/2 */
static void tubes_mesh(infl_ctx *ctx, infl_cell_mesh *m, double h, int nx, int ny, double f) {
    uint8_t *cols = calloc((size_t)nx + 1, 1);
    int i;
    for (i = 0; i <= nx; i++) {
        double xx = -h + 2 * h * i / nx;
        if (fabs(fabs(xx) - h / 2) <= 0.5 * f * h + 1e-9) cols[i] = 1;
    }
    homog_test_grid(ctx, m, -h, -h, 2 * h, 2 * h, nx, ny, cols);
    free(cols);
}

static void run_tubes(int nx, double f, double pi_, infl_homog_result *r) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh m;
    infl_homog_opts o;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    tubes_mesh(ctx, &m, 5.0, nx, 4, f);
    infl_homog_opts_defaults(&o);
    o.pi = pi_;
    CHECK_OK(infl_homogenize_mesh(ctx, &m, &o, r));
    if (r->newton_iterations == 0) fprintf(stderr, "%s\n", infl_ctx_message(ctx));
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_tubes_finite_pressure_exact(void) {
    infl_homog_result r32, r64;
    double sperp, spar, ext;
    tubes_exact(1.0 / 15, &sperp, &spar);
    CHECK_NEAR(sperp, 0.647119, 2e-6);
    CHECK_NEAR(spar, 1.000180, 2e-6);
    run_tubes(64, 0.0, 1.0 / 15, &r32);
    run_tubes(128, 0.0, 1.0 / 15, &r64);
    printf("    tubes Pi=0.0667: s = %.6f %.6f (N=32/channel), %.6f %.6f (N=64), exact %.6f %.6f, iters %d, %.3fs\n",
           r32.s[0], r32.s[1], r64.s[0], r64.s[1], sperp, spar, r64.newton_iterations, r64.seconds);
    /* polygonal arcs: error ~ N^-2, Richardson */
    ext = (4 * r64.s[0] - r32.s[0]) / 3;
    CHECK_NEAR(r64.s[0], sperp, 3e-4);
    CHECK_NEAR(ext, sperp, 2e-5);
    CHECK_NEAR(r64.s[1], spar, 2e-5);
    CHECK(r64.planar == 1);
    CHECK_NEAR(r64.s3, 0.0, 1e-10);
}

static const infl_test TESTS[] = {
    TEST(test_tubes_finite_pressure_exact),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
