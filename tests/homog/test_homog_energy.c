/* tests of homog: the membrane element, the bending map and the cell energy
   against finite differences (kappa = 0 and != 0), the periodic volume. */
#include "../harness.h"
#include "homog/homog.h"
#include "homog_test_mesh.h"

static double fd_h(double x) { return 1e-6 * (fabs(x) > 1 ? fabs(x) : 1); }

static void check_triangle(const double x[9], const double dinv[4], double area, double tol) {
    double g[9], h[81], gp[9], gm[9];
    int i, j;
    infl__homog_triangle_energy(x, dinv, area, g, h);
    for (i = 0; i < 9; i++) {
        double xp[9], xm[9], e = fd_h(x[i]), ep, em;
        memcpy(xp, x, sizeof xp); memcpy(xm, x, sizeof xm);
        xp[i] += e; xm[i] -= e;
        ep = infl__homog_triangle_energy(xp, dinv, area, gp, NULL);
        em = infl__homog_triangle_energy(xm, dinv, area, gm, NULL);
        CHECK_NEAR(g[i], (ep - em) / (2 * e), tol);
        for (j = 0; j < 9; j++) CHECK_NEAR(h[9 * j + i], (gp[j] - gm[j]) / (2 * e), tol);
    }
}

static void test_triangle_fd_all_states(void) {
    /* rest triangle (0,0) (1,0) (0.3,0.8) */
    double X[6] = {0, 0, 1, 0, 0.3, 0.8}, dinv[4], det;
    double e1x = X[2] - X[0], e1y = X[3] - X[1], e2x = X[4] - X[0], e2y = X[5] - X[1];
    infl__rng rng;
    int trial, states[3] = {0, 0, 0};
    det = e1x * e2y - e2x * e1y;
    dinv[0] = e2y / det; dinv[1] = -e2x / det; dinv[2] = -e1y / det; dinv[3] = e1x / det;
    infl__rng_seed(&rng, 7);
    for (trial = 0; trial < 60; trial++) {
        /* random deformation gradient scaled to visit slack / wrinkled / taut */
        double f[6], x[9], c[3], sc = 0.6 + 0.9 * infl__rng_uniform(&rng);
        int i, st;
        for (i = 0; i < 6; i++) f[i] = 0.3 * (infl__rng_uniform(&rng) - 0.5);
        f[0] += sc; f[3] += sc * (0.5 + infl__rng_uniform(&rng));
        for (i = 0; i < 3; i++) {
            x[i] = 0.1 * i;
            x[3 + i] = x[i] + f[2 * i] * e1x + f[2 * i + 1] * e1y;
            x[6 + i] = x[i] + f[2 * i] * e2x + f[2 * i + 1] * e2y;
        }
        c[0] = f[0] * f[0] + f[2] * f[2] + f[4] * f[4];
        c[1] = f[0] * f[1] + f[2] * f[3] + f[4] * f[5];
        c[2] = f[1] * f[1] + f[3] * f[3] + f[5] * f[5];
        infl__homog_psi(c, NULL, &st);
        states[st]++;
        check_triangle(x, dinv, 0.4, 2e-5);
    }
    CHECK(states[0] > 0 && states[1] > 0 && states[2] > 0);
}

static void test_psi_values(void) {
    /* taut: C = diag(a, b) -> a + b + 1/(ab) - 3; wrinkled: l1 + 2/sqrt(l1) - 3; slack 0 */
    double c[3] = {1.44, 0.0, 1.21};
    int st;
    CHECK_NEAR(infl__homog_psi(c, NULL, &st), 1.44 + 1.21 + 1 / (1.44 * 1.21) - 3, 1e-14);
    CHECK(st == 2);
    c[2] = 0.5;
    CHECK_NEAR(infl__homog_psi(c, NULL, &st), 1.44 + 2 / 1.2 - 3, 1e-14);
    CHECK(st == 1);
    c[0] = 0.9; c[2] = 0.8;
    CHECK_NEAR(infl__homog_psi(c, NULL, &st), 0.0, 0);
    CHECK(st == 0);
}

static void check_bend(const double v[5], double tol) {
    double xh[3], j[15], h[75];
    int i, k, l;
    infl__homog_bend(v, xh, j, h);
    for (i = 0; i < 5; i++) {
        double vp[5], vm[5], xp[3], xm[3], jp[15], jm[15], e = 1e-6;
        memcpy(vp, v, sizeof vp); memcpy(vm, v, sizeof vm);
        vp[i] += e; vm[i] -= e;
        infl__homog_bend(vp, xp, jp, NULL);
        infl__homog_bend(vm, xm, jm, NULL);
        for (k = 0; k < 3; k++) {
            CHECK_NEAR(j[5 * k + i], (xp[k] - xm[k]) / (2 * e), tol);
            for (l = 0; l < 5; l++) CHECK_NEAR(h[25 * k + 5 * l + i], (jp[5 * k + l] - jm[5 * k + l]) / (2 * e), tol);
        }
    }
}

static void test_bend_map_fd_and_closed_form(void) {
    double vs[6][5] = {{0.3, -0.2, 0.05, 0.0, 0.4},   {0.3, -0.2, 0.05, 1e-9, 1.1}, {0.7, 0.4, -0.1, 0.8, 0.3},
                       {-0.5, 0.9, 0.2, -2.5, 2.0},   {0.2, 0.1, 0.0, 3e-3, -0.7}, {1.0, -1.0, 0.1, 1.3, 0.0}};
    int i;
    for (i = 0; i < 6; i++) check_bend(vs[i], 2e-7);
    /* closed form of the notes (axis a_perp): a point on the plane maps onto the cylinder of radius 1/kappa
       through the origin with centre (0, 0, 1/kappa): |xhat - axis| = 1/kappa - h */
    {
        double v[5] = {0.7, 0.4, -0.1, 0.8, 0.3}, xh[3], dx, dz, t, s;
        double ca = cos(v[4]), sa = sin(v[4]);
        infl__homog_bend(v, xh, NULL, NULL);
        t = ca * xh[0] + sa * xh[1];
        s = -sa * xh[0] + ca * xh[1];
        dx = t; dz = xh[2] - 1 / v[3];
        CHECK_NEAR(sqrt(dx * dx + dz * dz), 1 / v[3] - v[2], 1e-12);
        CHECK_NEAR(s, -sa * v[0] + ca * v[1], 1e-12);               /* axis coordinate unchanged */
        CHECK_NEAR(atan2(dx, -dz), v[3] * (ca * v[0] + sa * v[1]), 1e-12); /* arc length = t */
    }
    /* kappa = 0: identity for every alpha */
    {
        double v[5] = {0.3, -0.6, 0.2, 0.0, 1.7}, xh[3];
        infl__homog_bend(v, xh, NULL, NULL);
        CHECK_NEAR(xh[0], 0.3, 0); CHECK_NEAR(xh[1], -0.6, 0); CHECK_NEAR(xh[2], 0.2, 0);
    }
}

/* a small cell with one fused column; random state near the identity */
static void make_cell(infl_ctx *ctx, infl__homog_cell *cell, infl_cell_mesh *m) {
    uint8_t cols[6] = {0, 0, 1, 0, 0, 0};
    homog_test_grid(ctx, m, -5, -5, 10, 10, 5, 4, cols);
    CHECK_OK(infl__homog_cell_init(ctx, cell, m, 5.0, 0.4));
}

static void random_state(const infl__homog_cell *cell, double *x, double kappa, uint64_t seed) {
    infl__rng rng;
    int i;
    infl__rng_seed(&rng, seed);
    infl__homog_cell_start(cell, x);
    for (i = 0; i < 3 * cell->nu; i++) x[i] = 0.15 * (infl__rng_uniform(&rng) - 0.5) + (i % 3 == 2 ? 0.1 : 0);
    x[3 * cell->nu + 0] = 0.85;
    x[3 * cell->nu + 1] = 0.97;
    x[3 * cell->nu + 2] = 0.04;
    x[3 * cell->nu + 3] = kappa;
    x[3 * cell->nu + 4] = 0.6;
}

static void check_cell_fd(double kappa) {
    infl_ctx *ctx = NULL;
    infl__homog_cell cell;
    infl_cell_mesh m;
    double *x, *g, *gp, *gm, *h;
    int n, i, j, bad = 0;
    double maxerr = 0;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    make_cell(ctx, &cell, &m);
    n = cell.nvars;
    x = malloc(sizeof(double) * n); g = malloc(sizeof(double) * n);
    gp = malloc(sizeof(double) * n); gm = malloc(sizeof(double) * n);
    h = malloc(sizeof(double) * n * n);
    random_state(&cell, x, kappa, 11);
    infl__homog_cell_energy(&cell, x, g, NULL);
    CHECK_OK(infl__homog_cell_dense_hessian(ctx, &cell, x, h));
    for (i = 0; i < n; i++) {
        double xi = x[i], e = 1e-6, ep, em;
        x[i] = xi + e; ep = infl__homog_cell_energy(&cell, x, gp, NULL);
        x[i] = xi - e; em = infl__homog_cell_energy(&cell, x, gm, NULL);
        x[i] = xi;
        if (fabs(g[i] - (ep - em) / (2 * e)) > 1e-7) bad++;
        CHECK_NEAR(g[i], (ep - em) / (2 * e), 1e-7);
        for (j = 0; j < n; j++) {
            double d = fabs(h[(size_t)j * n + i] - (gp[j] - gm[j]) / (2 * e));
            if (d > maxerr) maxerr = d;
        }
    }
    CHECK_MSG(maxerr < 1e-6, "hessian fd max error %g (kappa %g)", maxerr, kappa);
    CHECK(bad == 0);
    free(x); free(g); free(gp); free(gm); free(h);
    infl__homog_cell_free(ctx, &cell);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}
static void test_cell_fd_planar(void) { check_cell_fd(0.0); }
static void test_cell_fd_bent(void) { check_cell_fd(0.7); }

static void test_cell_volume_box_and_invariance(void) {
    infl_ctx *ctx = NULL;
    infl__homog_cell cell;
    infl_cell_mesh m;
    double *x, v0, v1, v2;
    int i;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    homog_test_grid(ctx, &m, 0, 0, 10, 10, 4, 4, NULL);
    CHECK_OK(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4));
    x = calloc((size_t)cell.nvars, sizeof(double));
    infl__homog_cell_start(&cell, x);
    /* top at +H, bottom at -H, S = diag(0.8, 0.9): a box of 2H * 0.72 * area */
    for (i = 0; i < cell.nv; i++) {
        x[3 * cell.node_of[i] + 2] = 0.1;
        x[3 * cell.node_of[cell.nv + i] + 2] = -0.1;
    }
    x[3 * cell.nu] = 0.8; x[3 * cell.nu + 1] = 0.9;
    v0 = infl__homog_cell_volume(&cell, x);
    CHECK_NEAR(v0, 0.2 * 0.72 * 4.0, 1e-13);
    /* translation invariance of the closed polyhedron: shift every node */
    for (i = 0; i < cell.nu; i++) { x[3 * i] += 0.3; x[3 * i + 1] -= 0.2; x[3 * i + 2] += 0.05; }
    v1 = infl__homog_cell_volume(&cell, x);
    CHECK_NEAR(v1, v0, 1e-13);
    /* bent: volume of a cylindrical shell sector between radii 1/k - H..1/k + H, not translation dependent */
    x[3 * cell.nu + 3] = 0.5; x[3 * cell.nu + 4] = 0.3;
    v1 = infl__homog_cell_volume(&cell, x);
    for (i = 0; i < cell.nu; i++) x[3 * i] += 0.1;
    v2 = infl__homog_cell_volume(&cell, x);
    CHECK_NEAR(v1, v2, 1e-12);
    free(x);
    infl__homog_cell_free(ctx, &cell);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_cell_rejects_bad_mesh(void) {
    infl_ctx *ctx = NULL;
    infl__homog_cell cell;
    infl_cell_mesh m;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    homog_test_grid(ctx, &m, 0, 0, 10, 10, 4, 4, NULL);
    m.rest_positions[2 * 5 + 1] += 0.0; /* interior ok; move a right-side vertex */
    m.rest_positions[2 * (2 * 5 + 4) + 1] += 0.3;
    CHECK_STATUS(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "periodic") != NULL);
    m.rest_positions[2 * (2 * 5 + 4) + 1] -= 0.3;
    m.triangles[0] = 99;
    CHECK_STATUS(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4), INFL_ERR_INVALID_ARGUMENT);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_psi_values),
    TEST(test_triangle_fd_all_states),
    TEST(test_bend_map_fd_and_closed_form),
    TEST(test_cell_fd_planar),
    TEST(test_cell_fd_bent),
    TEST(test_cell_volume_box_and_invariance),
    TEST(test_cell_rejects_bad_mesh),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
