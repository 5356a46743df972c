/* Small dense 2x2/3x3 kernels: reconstruction, orthogonality, and derivatives of
   singular values against central finite differences. */
#include "../harness.h"
#include "linalg/small_dense.h"

static double test_sd_rand(infl__rng *r) { return 2 * infl__rng_uniform(r) - 1; }

static void test_det_inverse(void) {
    infl__rng rng;
    infl__rng_seed(&rng, 1);
    for (int t = 0; t < 100; t++) {
        double a[9], inv[9], prod[9], a2[4], inv2[4], prod2[4];
        for (int i = 0; i < 9; i++) a[i] = test_sd_rand(&rng);
        for (int i = 0; i < 4; i++) a2[i] = test_sd_rand(&rng);
        REQUIRE(infl__sd_inverse3(a, inv));
        infl__sd_mul3(a, inv, prod);
        double scale = 1.0 / fabs(infl__sd_det3(a));
        for (int i = 0; i < 9; i++) CHECK_NEAR(prod[i], (i % 4 == 0) ? 1.0 : 0.0, 1e-13 * (1 + scale));
        REQUIRE(infl__sd_inverse2(a2, inv2));
        infl__sd_mul2(inv2, a2, prod2);
        scale = 1.0 / fabs(infl__sd_det2(a2));
        for (int i = 0; i < 4; i++) CHECK_NEAR(prod2[i], (i % 3 == 0) ? 1.0 : 0.0, 1e-13 * (1 + scale));
        /* det(AB) = det A det B */
        double b[9], ab[9];
        for (int i = 0; i < 9; i++) b[i] = test_sd_rand(&rng);
        infl__sd_mul3(a, b, ab);
        CHECK_NEAR(infl__sd_det3(ab), infl__sd_det3(a) * infl__sd_det3(b), 1e-13);
    }
    double singular[4] = { 1, 2, 2, 4 }, inv[4];
    CHECK(!infl__sd_inverse2(singular, inv));
    double singular3[9] = { 1, 2, 3, 2, 4, 6, 0, 1, 1 }, inv3[9];
    CHECK(!infl__sd_inverse3(singular3, inv3));
}

static void test_sym2_eigen(void) {
    infl__rng rng;
    infl__rng_seed(&rng, 2);
    for (int t = 0; t < 200; t++) {
        double a = test_sd_rand(&rng), b = test_sd_rand(&rng), c = test_sd_rand(&rng);
        if (t == 0) { a = 1; b = 0; c = 1; }         /* repeated */
        if (t == 1) { a = 0.3; b = 0; c = 0.7; }     /* diagonal, swapped order */
        if (t == 2) { a = 2; b = 1e-17; c = 2; }
        double lam[2], q[4];
        double gap = infl__sd_sym2_eigen(a, b, c, lam, q);
        CHECK(lam[0] >= lam[1]);
        CHECK_NEAR(gap, lam[0] - lam[1], 1e-14);
        CHECK_NEAR(q[0] * q[0] + q[2] * q[2], 1, 1e-14);
        CHECK_NEAR(q[0] * q[1] + q[2] * q[3], 0, 1e-14);
        CHECK_NEAR(q[0] * q[3] - q[1] * q[2], 1, 1e-14);
        /* Q diag(lam) Q^T = M */
        double m00 = lam[0] * q[0] * q[0] + lam[1] * q[1] * q[1];
        double m01 = lam[0] * q[0] * q[2] + lam[1] * q[1] * q[3];
        double m11 = lam[0] * q[2] * q[2] + lam[1] * q[3] * q[3];
        CHECK_NEAR(m00, a, 1e-14);
        CHECK_NEAR(m01, b, 1e-14);
        CHECK_NEAR(m11, c, 1e-14);
    }
}

static void test_sym3_eigen(void) {
    infl__rng rng;
    infl__rng_seed(&rng, 3);
    for (int t = 0; t < 100; t++) {
        double m[9], lam[3], q[9];
        for (int i = 0; i < 3; i++)
            for (int j = i; j < 3; j++) m[3 * i + j] = m[3 * j + i] = test_sd_rand(&rng);
        if (t == 0) for (int i = 0; i < 9; i++) m[i] = (i % 4 == 0) ? 2.0 : 0.0;
        infl__sd_sym3_eigen(m, lam, q);
        CHECK(lam[0] >= lam[1] && lam[1] >= lam[2]);
        CHECK_NEAR(infl__sd_det3(q), 1, 1e-13);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double r = 0, o = 0;
                for (int k = 0; k < 3; k++) {
                    r += q[3 * i + k] * lam[k] * q[3 * j + k];
                    o += q[3 * k + i] * q[3 * k + j];
                }
                CHECK_NEAR(r, m[3 * i + j], 1e-13);
                CHECK_NEAR(o, i == j ? 1 : 0, 1e-13);
            }
    }
}

static void test_svd2_reconstruct(void) {
    infl__rng rng;
    infl__rng_seed(&rng, 4);
    for (int t = 0; t < 200; t++) {
        double f[4], u[4], s[2], v[4];
        for (int i = 0; i < 4; i++) f[i] = test_sd_rand(&rng);
        if (t == 0) { f[0] = 1; f[1] = 0; f[2] = 0; f[3] = -1; }
        if (t == 1) { f[0] = 0; f[1] = 0; f[2] = 0; f[3] = 0; }
        for (int signed_form = 0; signed_form < 2; signed_form++) {
            if (signed_form) infl__sd_svd2_signed(f, u, s, v);
            else infl__sd_svd2(f, u, s, v);
            for (int r = 0; r < 2; r++)
                for (int c = 0; c < 2; c++)
                    CHECK_NEAR(u[2 * r] * s[0] * v[2 * c] + u[2 * r + 1] * s[1] * v[2 * c + 1], f[2 * r + c], 1e-14);
            CHECK(s[0] >= fabs(s[1]));
            CHECK_NEAR(fabs(infl__sd_det2(u)), 1, 1e-14);
            CHECK_NEAR(fabs(infl__sd_det2(v)), 1, 1e-14);
            if (signed_form) {
                CHECK_NEAR(infl__sd_det2(u), 1, 1e-14);
                CHECK_NEAR(infl__sd_det2(v), 1, 1e-14);
                CHECK(s[1] * infl__sd_det2(f) >= 0);
            } else {
                CHECK(s[1] >= 0);
            }
        }
    }
}

/* gradient and Hessian of singular values against central differences */
static void test_svd2_derivatives(void) {
    infl__rng rng;
    int tested = 0;
    infl__rng_seed(&rng, 5);
    for (int t = 0; t < 50; t++) {
        double f[4];
        for (int i = 0; i < 4; i++) f[i] = test_sd_rand(&rng);
        for (int signed_form = 0; signed_form < 2; signed_form++) {
            double u[4], s[2], v[4], grad[8], hess[32];
            if (signed_form) infl__sd_svd2_signed(f, u, s, v);
            else infl__sd_svd2(f, u, s, v);
            if (s[0] - fabs(s[1]) < 0.05 || fabs(s[1]) < 0.05) continue;
            infl__sd_svd2_gradient(u, v, grad);
            REQUIRE(infl__sd_svd2_hessian(u, s, v, hess));
            tested++;
            double h = 1e-5;
            for (int p = 0; p < 4; p++) {
                double fp[4], fm[4], up[4], sp[2], vp[4], um[4], sm[2], vm[4], gp[8], gm[8];
                memcpy(fp, f, sizeof fp); memcpy(fm, f, sizeof fm);
                fp[p] += h; fm[p] -= h;
                if (signed_form) { infl__sd_svd2_signed(fp, up, sp, vp); infl__sd_svd2_signed(fm, um, sm, vm); }
                else { infl__sd_svd2(fp, up, sp, vp); infl__sd_svd2(fm, um, sm, vm); }
                infl__sd_svd2_gradient(up, vp, gp);
                infl__sd_svd2_gradient(um, vm, gm);
                for (int i = 0; i < 2; i++) {
                    CHECK_NEAR((sp[i] - sm[i]) / (2 * h), grad[4 * i + p], 1e-8);
                    for (int q = 0; q < 4; q++)
                        CHECK_NEAR((gp[4 * i + q] - gm[4 * i + q]) / (2 * h), hess[16 * i + 4 * p + q], 1e-6);
                }
            }
        }
    }
    CHECK(tested > 20);
    /* repeated singular values: Hessian refused */
    double u[4] = { 1, 0, 0, 1 }, s[2] = { 1, 1 }, v[4] = { 1, 0, 0, 1 }, hess[32];
    CHECK(!infl__sd_svd2_hessian(u, s, v, hess));
}

static void test_svd32(void) {
    infl__rng rng;
    int tested = 0;
    infl__rng_seed(&rng, 6);
    for (int t = 0; t < 50; t++) {
        double f[6], u[6], s[2], v[4], n[3], grad[12], hess[72];
        for (int i = 0; i < 6; i++) f[i] = test_sd_rand(&rng);
        if (t == 0) { f[0] = 1; f[1] = 2; f[2] = 2; f[3] = 4; f[4] = 0; f[5] = 0; } /* rank 1 */
        infl__sd_svd32(f, u, s, v, n);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 2; c++)
                CHECK_NEAR(u[2 * r] * s[0] * v[2 * c] + u[2 * r + 1] * s[1] * v[2 * c + 1], f[2 * r + c], 1e-13);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                double d = 0;
                for (int r = 0; r < 3; r++) d += u[2 * r + i] * u[2 * r + j];
                CHECK_NEAR(d, i == j ? 1 : 0, 1e-13);
            }
        CHECK_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1, 1e-13);
        if (t == 0 || s[0] - s[1] < 0.05 || s[1] < 0.05) continue;
        infl__sd_svd32_gradient(u, v, grad);
        REQUIRE(infl__sd_svd32_hessian(u, s, v, n, hess));
        tested++;
        double h = 1e-5;
        for (int p = 0; p < 6; p++) {
            double fp[6], fm[6], up[6], sp[2], vp[4], np[3], um[6], sm[2], vm[4], nm[3], gp[12], gm[12];
            memcpy(fp, f, sizeof fp); memcpy(fm, f, sizeof fm);
            fp[p] += h; fm[p] -= h;
            infl__sd_svd32(fp, up, sp, vp, np);
            infl__sd_svd32(fm, um, sm, vm, nm);
            infl__sd_svd32_gradient(up, vp, gp);
            infl__sd_svd32_gradient(um, vm, gm);
            for (int i = 0; i < 2; i++) {
                CHECK_NEAR((sp[i] - sm[i]) / (2 * h), grad[6 * i + p], 1e-8);
                for (int q = 0; q < 6; q++)
                    CHECK_NEAR((gp[6 * i + q] - gm[6 * i + q]) / (2 * h), hess[36 * i + 6 * p + q], 1e-6);
            }
        }
    }
    CHECK(tested > 10);
}

static void test_ksum(void) {
    infl__sd_ksum s = { 0, 0 };
    infl__sd_ksum_add(&s, 1.0);
    for (int i = 0; i < 1000; i++) infl__sd_ksum_add(&s, 1e-16);
    infl__sd_ksum_add(&s, -1.0);
    CHECK_REL(infl__sd_ksum_value(&s), 1e-13, 1e-10);
}

static const infl_test TESTS[] = {
    TEST(test_det_inverse), TEST(test_sym2_eigen), TEST(test_sym3_eigen), TEST(test_svd2_reconstruct),
    TEST(test_svd2_derivatives), TEST(test_svd32), TEST(test_ksum),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
