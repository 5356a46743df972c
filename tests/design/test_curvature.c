/* tests of design/curvature.c on surfaces with known curvature: sphere, cylinder,
   saddle and an elliptic paraboloid (closed-form principal curvatures of a graph). */
#include "../harness.h"
#include "design/design.h"
#include "design_test_meshes.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

static void test_sphere(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_curvature c;
    double radius = 2.0, max_err = 0;
    int32_t t;
    REQUIRE(ctx);
    REQUIRE(tm_icosphere(ctx, 4, radius, &m));
    CHECK_OK(infl_curvature_compute(ctx, &m, NULL, &c));
    for (t = 0; t < m.num_triangles; t++) {
        max_err = fmax(max_err, fabs(c.triangle_k[2 * t] - 1 / radius));
        max_err = fmax(max_err, fabs(c.triangle_k[2 * t + 1] - 1 / radius));
    }
    CHECK_MSG(max_err < 0.01 / radius, "sphere curvature error %g", max_err);
    /* normals point outward */
    CHECK(c.vertex_normal[0] * m.vertices[0] + c.vertex_normal[1] * m.vertices[1] + c.vertex_normal[2] * m.vertices[2] > 0);
    infl_curvature_free(ctx, &c);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_cylinder(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_curvature c;
    double radius = 1.5, max_k1 = 0, max_k2 = 0, max_dir = 0;
    int32_t t;
    REQUIRE(ctx);
    REQUIRE(tm_cylinder_patch(ctx, 30, 1.2, radius, &m));
    CHECK_OK(infl_curvature_compute(ctx, &m, NULL, &c));
    for (t = 0; t < m.num_triangles; t++) {
        /* the grid's normals point to +z at the apex, i.e. away from the axis: k = +1/R */
        max_k1 = fmax(max_k1, fabs(c.triangle_k[2 * t] - 1 / radius));
        max_k2 = fmax(max_k2, fabs(c.triangle_k[2 * t + 1]));
        max_dir = fmax(max_dir, fabs(c.triangle_dir[6 * t + 1])); /* d1 has no axial (y) part */
    }
    CHECK_MSG(max_k1 < 0.01 / radius, "k1 error %g", max_k1);
    CHECK_MSG(max_k2 < 0.01 / radius, "k2 error %g", max_k2);
    CHECK_MSG(max_dir < 1e-3, "direction error %g", max_dir);
    infl_curvature_free(ctx, &c);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* principal curvatures of z = (kx x^2 + ky y^2)/2 at (x, y), in the module's sign
   (positive bending away from the upward normal) */
static void graph_curvatures(double kx, double ky, double x, double y, double k[2]) {
    double fx = kx * x, fy = ky * y, w = sqrt(1 + fx * fx + fy * fy);
    double E = 1 + fx * fx, F = fx * fy, G = 1 + fy * fy, L = kx / w, M = 0, N = ky / w;
    double K = (L * N - M * M) / (E * G - F * F), H = (E * N - 2 * F * M + G * L) / (2 * (E * G - F * F));
    double d = sqrt(fmax(H * H - K, 0));
    k[0] = -(H - d);
    k[1] = -(H + d);
}

static void check_graph(double kx, double ky, double tol) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_curvature c;
    double max_err = 0;
    int32_t t;
    REQUIRE(ctx);
    REQUIRE(tm_paraboloid(ctx, 40, 1.0, kx, ky, &m));
    CHECK_OK(infl_curvature_compute(ctx, &m, NULL, &c));
    for (t = 0; t < m.num_triangles; t++) {
        double x = 0, y = 0, k[2];
        int j;
        for (j = 0; j < 3; j++) {
            x += m.vertices[3 * m.triangles[3 * t + j]] / 3;
            y += m.vertices[3 * m.triangles[3 * t + j] + 1] / 3;
        }
        if (fabs(x) > 0.85 || fabs(y) > 0.85) continue; /* boundary fits are one-sided */
        graph_curvatures(kx, ky, x, y, k);
        max_err = fmax(max_err, fabs(c.triangle_k[2 * t] - k[0]));
        max_err = fmax(max_err, fabs(c.triangle_k[2 * t + 1] - k[1]));
    }
    CHECK_MSG(max_err < tol, "graph (%g, %g): curvature error %g", kx, ky, max_err);
    infl_curvature_free(ctx, &c);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_saddle(void) { check_graph(0.8, -0.8, 0.01); }
static void test_elliptic_paraboloid(void) { check_graph(0.6, 0.3, 0.01); }

static void test_bad_options(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_curvature c;
    infl_curvature_opts o;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 3, 3, 0, 1, 0, 1, &m));
    infl_curvature_defaults(&o);
    o.rings = 0;
    CHECK_STATUS(infl_curvature_compute(ctx, &m, &o, &c), INFL_ERR_INVALID_ARGUMENT);
    CHECK(c.triangle_k == NULL);
    CHECK_OK(infl_curvature_compute(ctx, &m, NULL, &c));
    CHECK_NEAR(c.triangle_k[0], 0, 1e-12); /* plane */
    infl_curvature_free(ctx, &c);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_sphere),
    TEST(test_cylinder),
    TEST(test_saddle),
    TEST(test_elliptic_paraboloid),
    TEST(test_bad_options),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
