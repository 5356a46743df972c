/* Membrane energy (tension-field neo-Hookean): closed forms, the tension states,
   C^1 continuity across the state boundaries, gradient and Hessian of the
   triangle element against central finite differences in every state and on
   both sides of every boundary, rigid-motion invariance. */
#include "../harness.h"
#include "sim/sim.h"
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double TEST_K = 3.75;

/* deformed triangle x = R * diag(s1, s2) applied to the rest points, R a 3D rotation
   (3x2 columns of a random orthonormal frame), plus a translation */
static void test_mem_deform(const double rest[6], double s1, double s2, double angle, int seed, double x[9]) {
    infl__rng rng;
    infl__rng_seed(&rng, (uint64_t)seed);
    double a = 2 * M_PI * infl__rng_uniform(&rng), b = M_PI * infl__rng_uniform(&rng), c = 2 * M_PI * infl__rng_uniform(&rng);
    /* Euler z-x-z rotation */
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double r[9] = { ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb, sa * cc + ca * cb * sc,
                    -sa * sc + ca * cb * cc, -ca * sb, sb * sc, sb * cc, cb };
    double ct = cos(angle), st = sin(angle);
    for (int v = 0; v < 3; v++) {
        /* stretch along the direction at `angle` in the rest plane */
        double X = rest[2 * v], Y = rest[2 * v + 1];
        double u = ct * X + st * Y, w = -st * X + ct * Y;
        u *= s1;
        w *= s2;
        double px = ct * u - st * w, py = st * u + ct * w;
        for (int i = 0; i < 3; i++) x[3 * v + i] = r[3 * i] * px + r[3 * i + 1] * py + 0.3 * (i + 1);
    }
}

static const double TEST_REST[6] = { 0.1, 0.2, 1.3, 0.0, 0.4, 1.1 };

static void test_psi_closed_forms(void) {
    infl__sim_psi p;
    double id[3] = { 1, 0, 1 };
    infl__sim_psi_eval(id, TEST_K, 1e-8, 1, &p);
    CHECK(p.state == INFL_SIM_TAUT);
    CHECK_NEAR(p.psi, 0, 1e-15);
    CHECK_NEAR(p.dpsi[0], 0, 1e-15);
    /* taut: psi = k (l1 + l2 + 1/(l1 l2) - 3) */
    double c[3] = { 1.44, 0, 1.0 };
    infl__sim_psi_eval(c, TEST_K, 1e-8, 1, &p);
    CHECK(p.state == INFL_SIM_TAUT);
    CHECK_REL(p.psi, TEST_K * (1.44 + 1 + 1 / 1.44 - 3), 1e-14);
    /* wrinkled: psi equals the NH energy minimized over lambda2 (grid search oracle) */
    double cw[3] = { 1.44, 0, 0.5 };
    infl__sim_psi_eval(cw, TEST_K, 1e-8, 1, &p);
    CHECK(p.state == INFL_SIM_WRINKLED);
    double best = INFINITY;
    for (int i = 1; i <= 200000; i++) {
        double l2 = 2.0 * i / 200000;
        best = fmin(best, TEST_K * (1.44 + l2 + 1 / (1.44 * l2) - 3));
    }
    CHECK_REL(p.psi, best, 1e-9);
    /* rotated C: same energy */
    double th = 0.7, l1 = 1.44, l2 = 0.5;
    double cr[3] = { l1 * cos(th) * cos(th) + l2 * sin(th) * sin(th), (l1 - l2) * cos(th) * sin(th),
                     l1 * sin(th) * sin(th) + l2 * cos(th) * cos(th) };
    infl__sim_psi q;
    infl__sim_psi_eval(cr, TEST_K, 1e-8, 1, &q);
    CHECK_REL(q.psi, p.psi, 1e-13);
    /* slack */
    double cs[3] = { 0.9, 0.1, 0.8 };
    infl__sim_psi_eval(cs, TEST_K, 1e-8, 1, &p);
    CHECK(p.state == INFL_SIM_SLACK);
    CHECK(p.psi == 0);
    /* without tension field, compressed C has positive NH energy */
    infl__sim_psi_eval(cs, TEST_K, 1e-8, 0, &p);
    CHECK(p.state == INFL_SIM_TAUT && p.psi > 0);
}

/* central-difference check of the element gradient and Hessian at x */
static void test_mem_fd_check(const double x[9], int expect_state, int tension_field) {
    double g[6];
    double area = infl__sim_rest_gradients(TEST_REST, TEST_REST + 2, TEST_REST + 4, g);
    REQUIRE(area > 0);
    double grad[9], hess[81];
    int state;
    double e0 = infl__sim_membrane_triangle(x, g, area, TEST_K, 1e-8, tension_field, grad, hess, &state, NULL);
    CHECK_MSG(state == expect_state, "state %d, expected %d", state, expect_state);
    CHECK(isfinite(e0));
    double gscale = 0, hscale = 0;
    for (int i = 0; i < 9; i++) gscale = fmax(gscale, fabs(grad[i]));
    for (int i = 0; i < 81; i++) hscale = fmax(hscale, fabs(hess[i]));
    double h = 1e-6;
    for (int i = 0; i < 9; i++) {
        double xp[9], xm[9], gp[9], gm[9];
        memcpy(xp, x, sizeof xp);
        memcpy(xm, x, sizeof xm);
        xp[i] += h;
        xm[i] -= h;
        double ep = infl__sim_membrane_triangle(xp, g, area, TEST_K, 1e-8, tension_field, gp, NULL, NULL, NULL);
        double em = infl__sim_membrane_triangle(xm, g, area, TEST_K, 1e-8, tension_field, gm, NULL, NULL, NULL);
        CHECK_NEAR((ep - em) / (2 * h), grad[i], 1e-7 * (1 + gscale));
        for (int j = 0; j < 9; j++)
            CHECK_NEAR((gp[j] - gm[j]) / (2 * h), hess[9 * j + i], 1e-6 * (1 + hscale));
    }
    /* symmetry */
    for (int i = 0; i < 9; i++)
        for (int j = 0; j < 9; j++) CHECK_NEAR(hess[9 * i + j], hess[9 * j + i], 1e-12 * (1 + hscale));
}

static void test_element_fd_states(void) {
    double x[9];
    for (int seed = 1; seed <= 4; seed++) {
        double ang = 0.3 * seed;
        test_mem_deform(TEST_REST, 1.2, 1.0, ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_TAUT, 1);
        test_mem_deform(TEST_REST, 1.2, 0.8, ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_WRINKLED, 1);
        test_mem_deform(TEST_REST, 1.25, 0.6, ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_WRINKLED, 1);
        test_mem_deform(TEST_REST, 0.95, 0.7, ang, seed, x);
        /* slack: energy 0, gradient 0; Hessian is the eps regularization (not an FD quantity) */
        double g[6], grad[9], hess[81];
        int state;
        double area = infl__sim_rest_gradients(TEST_REST, TEST_REST + 2, TEST_REST + 4, g);
        double e = infl__sim_membrane_triangle(x, g, area, TEST_K, 1e-8, 1, grad, hess, &state, NULL);
        CHECK(state == INFL_SIM_SLACK && e == 0);
        double hn = 0;
        for (int i = 0; i < 9; i++) CHECK(grad[i] == 0);
        for (int i = 0; i < 81; i++) hn = fmax(hn, fabs(hess[i]));
        CHECK(hn > 0 && hn < 1e-6 * TEST_K * 10);
        /* the eps regularization is eps times the full Hessian at the identity: compare at x = rest */
        double xr[9], gr[9], hr[81], he[81];
        test_mem_deform(TEST_REST, 1.0, 1.0, ang, seed, xr);
        infl__sim_membrane_triangle(xr, g, area, TEST_K, 1e-8, 0, gr, hr, NULL, NULL);
        /* slack at a tiny compression: Hessian -> eps * (NH Hessian at the rest state, same frame) */
        double xs[9];
        test_mem_deform(TEST_REST, 1.0 - 1e-9, 1.0 - 1e-9, ang, seed, xs);
        infl__sim_membrane_triangle(xs, g, area, TEST_K, 1e-8, 1, gr, he, &state, NULL);
        CHECK(state == INFL_SIM_SLACK);
        for (int i = 0; i < 81; i++) CHECK_NEAR(he[i], 1e-8 * hr[i], 1e-14 + 1e-6 * 1e-8 * fabs(hr[i]));
        /* no tension field: full NH in compression, FD holds */
        test_mem_deform(TEST_REST, 0.9, 0.8, ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_TAUT, 0);
    }
}

/* both sides of the boundaries, delta = 1e-3 away (the FD stencil stays inside a state) */
static void test_element_fd_boundaries(void) {
    double x[9];
    double d = 1e-3;
    for (int seed = 5; seed <= 7; seed++) {
        double ang = 0.5 * seed;
        /* slack | wrinkled at lambda1 = 1 */
        test_mem_deform(TEST_REST, 1 + d, 0.8, ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_WRINKLED, 1);
        /* wrinkled | taut at lambda2 = lambda1^(-1/2), i.e. s2 = s1^(-1/2) */
        double s1 = 1.3, s2 = 1 / sqrt(s1);
        test_mem_deform(TEST_REST, s1, s2 * (1 - d), ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_WRINKLED, 1);
        test_mem_deform(TEST_REST, s1, s2 * (1 + d), ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_TAUT, 1);
        /* near-repeated eigenvalues in the taut state */
        test_mem_deform(TEST_REST, 1.1, 1.1 * (1 - 1e-4), ang, seed, x);
        test_mem_fd_check(x, INFL_SIM_TAUT, 1);
    }
}

/* C^1: energy and gradient continuous across both boundaries */
static void test_element_c1_across_boundaries(void) {
    double g[6];
    double area = infl__sim_rest_gradients(TEST_REST, TEST_REST + 2, TEST_REST + 4, g);
    double d = 1e-8;
    struct { double s1m, s2m, s1p, s2p; int sm, sp; } cases[2] = {
        { 1 - d, 0.8, 1 + d, 0.8, INFL_SIM_SLACK, INFL_SIM_WRINKLED },
        { 1.3, (1 - d) / sqrt(1.3), 1.3, (1 + d) / sqrt(1.3), INFL_SIM_WRINKLED, INFL_SIM_TAUT },
    };
    for (int c = 0; c < 2; c++) {
        double xm[9], xp[9], gm[9], gp[9];
        int stm, stp;
        test_mem_deform(TEST_REST, cases[c].s1m, cases[c].s2m, 0.4, 11, xm);
        test_mem_deform(TEST_REST, cases[c].s1p, cases[c].s2p, 0.4, 11, xp);
        double em = infl__sim_membrane_triangle(xm, g, area, TEST_K, 1e-8, 1, gm, NULL, &stm, NULL);
        double ep = infl__sim_membrane_triangle(xp, g, area, TEST_K, 1e-8, 1, gp, NULL, &stp, NULL);
        CHECK(stm == cases[c].sm && stp == cases[c].sp);
        CHECK_NEAR(em, ep, 1e-6 * area * TEST_K);
        for (int i = 0; i < 9; i++) CHECK_NEAR(gm[i], gp[i], 1e-6 * TEST_K);
    }
}

static void test_element_rigid_invariance(void) {
    double g[6];
    double area = infl__sim_rest_gradients(TEST_REST, TEST_REST + 2, TEST_REST + 4, g);
    double x[9], y[9];
    for (int seed = 20; seed < 25; seed++) {
        test_mem_deform(TEST_REST, 1.3, 0.9, 0.2, seed, x);
        test_mem_deform(TEST_REST, 1.3, 0.9, 0.2, seed + 100, y); /* same stretch, other rotation */
        double gx[9], gy[9];
        double ex = infl__sim_membrane_triangle(x, g, area, TEST_K, 1e-8, 1, gx, NULL, NULL, NULL);
        double ey = infl__sim_membrane_triangle(y, g, area, TEST_K, 1e-8, 1, gy, NULL, NULL, NULL);
        CHECK_REL(ex, ey, 1e-12);
        /* net force and net torque of the membrane forces vanish */
        double f[3] = { 0, 0, 0 }, m[3] = { 0, 0, 0 };
        for (int a = 0; a < 3; a++) {
            const double *p = x + 3 * a, *q = gx + 3 * a;
            for (int i = 0; i < 3; i++) f[i] += q[i];
            m[0] += p[1] * q[2] - p[2] * q[1];
            m[1] += p[2] * q[0] - p[0] * q[2];
            m[2] += p[0] * q[1] - p[1] * q[0];
        }
        for (int i = 0; i < 3; i++) {
            CHECK_NEAR(f[i], 0, 1e-12);
            CHECK_NEAR(m[i], 0, 1e-12);
        }
    }
}

static const infl_test TESTS[] = {
    TEST(test_psi_closed_forms),
    TEST(test_element_fd_states),
    TEST(test_element_fd_boundaries),
    TEST(test_element_c1_across_boundaries),
    TEST(test_element_rigid_invariance),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
