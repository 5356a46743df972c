/* tests of design/fit_targets.c: the shape optimization's fit points. Interior fused
   vertices go to the closest target point, outline vertices to the closest point of the
   target's boundary (inside, outside and beyond a corner); a closed target has no
   boundary and falls back to the surface. */
#include "../harness.h"
#include "design/design.h"
#include "design_test_meshes.h"

static void test_square_target_rim(void) {
    infl_ctx *ctx = NULL;
    infl_mesh m;
    infl_mesh_bvh *bvh = NULL;
    infl__fit_targets f;
    double p[3];
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    REQUIRE(tm_grid(ctx, 4, 4, 0, 1, 0, 1, &m));
    REQUIRE(infl_mesh_bvh_build(ctx, &m, &bvh) == INFL_OK);
    CHECK_OK(infl__fit_targets_init(ctx, &m, bvh, &f));
    CHECK(f.num_rim == 16); /* 4 x 4 cells: 16 boundary edges */
    {
        const double q[3] = {0.3, 0.4, 0.5};
        infl__fit_targets_point(&f, 0, q, p); /* interior vertex: straight down */
        CHECK_NEAR(p[0], 0.3, 1e-12);
        CHECK_NEAR(p[1], 0.4, 1e-12);
        CHECK_NEAR(p[2], 0.0, 1e-12);
        infl__fit_targets_point(&f, 1, q, p); /* outline vertex inside the target: to the nearest edge x = 0 */
        CHECK_NEAR(p[0], 0.0, 1e-12);
        CHECK_NEAR(p[1], 0.4, 1e-12);
        CHECK_NEAR(p[2], 0.0, 1e-12);
    }
    {
        const double q[3] = {1.2, -0.1, 0.05}; /* beyond the corner (1, 0) */
        infl__fit_targets_point(&f, 1, q, p);
        CHECK_NEAR(p[0], 1.0, 1e-12);
        CHECK_NEAR(p[1], 0.0, 1e-12);
        CHECK_NEAR(p[2], 0.0, 1e-12);
    }
    {
        const double q[3] = {0.55, 1.3, -0.2}; /* outside the edge y = 1 */
        infl__fit_targets_point(&f, 1, q, p);
        CHECK_NEAR(p[0], 0.55, 1e-12);
        CHECK_NEAR(p[1], 1.0, 1e-12);
    }
    infl__fit_targets_free(ctx, &f);
    CHECK(f.rim == NULL && f.num_rim == 0);
    infl_mesh_bvh_free(ctx, bvh);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_closed_target_uses_surface(void) {
    infl_ctx *ctx = NULL;
    infl_mesh m;
    infl_mesh_bvh *bvh = NULL;
    infl__fit_targets f;
    double p[3];
    const double q[3] = {0, 0, 3};
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    REQUIRE(tm_icosphere(ctx, 2, 1.0, &m));
    REQUIRE(infl_mesh_bvh_build(ctx, &m, &bvh) == INFL_OK);
    CHECK_OK(infl__fit_targets_init(ctx, &m, bvh, &f));
    CHECK(f.num_rim == 0);
    infl__fit_targets_point(&f, 1, q, p);
    CHECK(fabs(p[2]) > 0.9 && fabs(p[2]) <= 1.0 + 1e-12); /* on the sphere's top, not a rim */
    infl__fit_targets_free(ctx, &f);
    infl_mesh_bvh_free(ctx, bvh);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    {"square target: surface and rim fit points", test_square_target_rim},
    {"closed target: no rim, the surface", test_closed_target_uses_surface},
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
