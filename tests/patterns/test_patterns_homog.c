/* Homogenization of pattern cells (patterns -> mesh -> homog): mirrored cells have
   s3 = 0 and vanishing odd bending coefficients; the 3-star is isotropic; tubes are
   strongly anisotropic; reentrant use from two threads gives identical results. */
#include "../harness.h"
#include "patterns/patterns.h"
#include <pthread.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void homog(const char *family, const double *p, double res, infl_homog_result *r) {
    infl_ctx *ctx = NULL;
    infl_homog_opts o;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    infl_homog_opts_defaults(&o);
    o.resolution = res;
    CHECK_OK(infl_homogenize_cell(ctx, infl_pattern_family_find(family), p, &o, r));
    infl_ctx_destroy(ctx);
}

static void test_mirrored_cosine_and_ellipse(void) {
    double pc[3] = {0.4, 0, 0}, pe[3] = {36, 0.1, 0.32};
    infl_homog_result r;
    homog("cosine", pc, 1.0 / 8, &r);
    CHECK(r.planar);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    CHECK_NEAR(r.q[1], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.q[3], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.Cs[2], 0.0, 1e-7 * r.ks_max);
    CHECK_NEAR(r.Cs[5], 0.0, 1e-7 * r.ks_max);
    CHECK(r.s[0] < r.s[1]); /* contracts most across the fusing curves */
    homog("elliptic_holes", pe, 1.0 / 8, &r);
    CHECK(r.planar);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    CHECK_NEAR(r.q[1], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.q[3], 0.0, 1e-7 * r.kb_max);
}

/* three-fold symmetry: k_b(alpha) and k_s(beta) isotropic. MEASURED: the 2x2 cell is meshed
   directly (arms on the mirror lines), so the mesh is not symmetric: the anisotropy is a
   discretization error, 6% in k_b at h/8, below 2% from h/25 on (1.3% there); see
   doc/homogenization.md (on an exactly symmetric mesh: 7 digits, tests/homog) */
static void test_three_star_isotropic(void) {
    double p[3] = {0.3, 0, 0};
    infl_homog_result r;
    homog("three_star", p, 1.0 / 25, &r);
    CHECK(r.planar);
    CHECK_NEAR(r.s[0], r.s[1], 1e-3);
    CHECK_MSG((r.ks_max - r.ks_min) < 0.02 * r.ks_max, "k_s in [%g, %g]", r.ks_min, r.ks_max);
    CHECK_MSG((r.kb_max - r.kb_min) < 0.02 * r.kb_max, "k_b in [%g, %g]", r.kb_min, r.kb_max);
    printf("    three_star h/25: k_s in [%.4f, %.4f], k_b in [%.4f, %.4f]\n", r.ks_min, r.ks_max, r.kb_min, r.kb_max);
}

static void test_tubes_anisotropic(void) {
    double p[3] = {0, 0, 0};
    infl_homog_result r;
    homog("tubes", p, 1.0 / 8, &r);
    CHECK(r.planar);
    CHECK(r.kb_max > 100 * fabs(r.kb_min));
    CHECK(r.ks_max > 5 * r.ks_min);
}

typedef struct job { const char *family; double p[3]; infl_homog_result r; int status; } job;
static void *run_job(void *arg) {
    job *j = (job *)arg;
    infl_ctx *ctx = NULL;
    infl_homog_opts o;
    if (infl_ctx_create(&ctx, NULL)) { j->status = -1; return NULL; }
    infl_homog_opts_defaults(&o);
    o.resolution = 1.0 / 8;
    j->status = infl_homogenize_cell(ctx, infl_pattern_family_find(j->family), j->p, &o, &j->r);
    infl_ctx_destroy(ctx);
    return NULL;
}
static void test_reentrant_two_threads(void) {
    job a, b, c;
    pthread_t t1, t2;
    memset(&a, 0, sizeof a);
    a.family = "cosine"; a.p[0] = 0.3;
    b = a;
    memset(&c, 0, sizeof c);
    c.family = "dash"; c.p[0] = 0.5; c.p[1] = 0.6;
    run_job(&c);
    CHECK(pthread_create(&t1, NULL, run_job, &a) == 0);
    CHECK(pthread_create(&t2, NULL, run_job, &b) == 0);
    pthread_join(t1, NULL);
    pthread_join(t2, NULL);
    CHECK(a.status == 0 && b.status == 0 && c.status == 0);
    CHECK(a.r.s[0] == b.r.s[0] && a.r.s[1] == b.r.s[1] && a.r.q[2] == b.r.q[2] && a.r.Cs[0] == b.r.Cs[0]);
}

static const infl_test TESTS[] = {
    TEST(test_mirrored_cosine_and_ellipse),
    TEST(test_three_star_isotropic),
    TEST(test_tubes_anisotropic),
    TEST(test_reentrant_two_threads),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
