/* Polyline toolkit: lengths, areas, point in polygon, intersections, resampling,
   simplification, clipping, networks. */
#include "../harness.h"
#include "geom/geom.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_create(&ctx, NULL);
    return ctx;
}

static void test_length_area_inside(void) {
    double sq[] = {0, 0, 2, 0, 2, 2, 0, 2}, cw[] = {0, 0, 0, 2, 2, 2, 2, 0};
    CHECK_NEAR(infl__polyline_length(4, sq, 0), 6.0, 1e-15);
    CHECK_NEAR(infl__polyline_length(4, sq, 1), 8.0, 1e-15);
    CHECK_NEAR(infl__polygon_signed_area(4, sq), 4.0, 1e-15);
    CHECK_NEAR(infl__polygon_signed_area(4, cw), -4.0, 1e-15);
    CHECK(infl__point_in_polygon(4, sq, 1, 1));
    CHECK(!infl__point_in_polygon(4, sq, 3, 1));
    CHECK(!infl__point_in_polygon(4, sq, -1e-300, 1));
    CHECK(infl__point_in_polygon(4, cw, 1.999999, 0.000001));
}

static void test_segment_intersection(void) {
    double a[2] = {0, 0}, b[2] = {2, 2}, c[2] = {0, 2}, d[2] = {2, 0}, x[2];
    double e[2] = {1, 1}, f[2] = {3, 3}, g[2] = {3, 0}, h[2] = {4, 1};
    CHECK(infl__segment_intersect(a, b, c, d, x) == 1);
    CHECK_NEAR(x[0], 1.0, 1e-15);
    CHECK_NEAR(x[1], 1.0, 1e-15);
    CHECK(infl__segment_intersect(a, b, e, f, x) == 2); /* collinear overlap */
    CHECK(infl__segment_intersect(a, b, g, h, x) == 0);
    CHECK(infl__segment_intersect(a, e, e, f, x) == 1); /* touching end to end */
    CHECK(x[0] == 1 && x[1] == 1);
}

static void test_resample_and_simplify(void) {
    infl_ctx *ctx = ctx_new();
    double line[] = {0, 0, 10, 0, 10, 3}, *out = NULL;
    int32_t n = 0, i;
    uint8_t keep[64];
    CHECK_OK(infl__polyline_resample(ctx, 3, line, 0, 1.0, 30.0, &n, &out));
    CHECK(n == 14); /* 10 pieces, corner kept, 3 pieces */
    for (i = 0; i + 1 < n; i++) CHECK(hypot(out[2 * i + 2] - out[2 * i], out[2 * i + 3] - out[2 * i + 1]) <= 1.0 + 1e-12);
    CHECK(out[2 * 10] == 10 && out[2 * 10 + 1] == 0);
    CHECK(out[2 * 13] == 10 && out[2 * 13 + 1] == 3);
    /* simplify the resampled line back to its three corners */
    CHECK_OK(infl__polyline_simplify(ctx, n, out, 1e-9, keep));
    {
        int kept = 0;
        for (i = 0; i < n; i++) kept += keep[i];
        CHECK(kept == 3 && keep[0] && keep[10] && keep[13]);
    }
    infl__free(ctx, out);
    /* closed: a square of side 4 at spacing 1.5 -> 3 pieces per side */
    {
        double sq[] = {0, 0, 4, 0, 4, 4, 0, 4};
        CHECK_OK(infl__polyline_resample(ctx, 4, sq, 1, 1.5, 30.0, &n, &out));
        CHECK(n == 12);
        CHECK_NEAR(infl__polyline_length(n, out, 1), 16.0, 1e-12);
        infl__free(ctx, out);
    }
    CHECK_STATUS(infl__polyline_resample(ctx, 3, line, 0, 0.0, 0, &n, &out), INFL_ERR_INVALID_ARGUMENT);
    infl_ctx_destroy(ctx);
}

static void test_clip(void) {
    infl_ctx *ctx = ctx_new();
    double tri[] = {0, 0, 4, 0, 0, 4};
    double zig[] = {-1, 1, 1, 1, 1, 5, 2, 1, 5, 1};
    infl__polyline_set s = {0};
    CHECK_OK(infl__polyline_clip_convex(ctx, 5, zig, 0, 3, tri, &s));
    /* pieces: (0,1)-(1,1)-(1,3) and (5/3,7/3)-(2,1)-(3,1) */
    REQUIRE(s.num == 2);
    CHECK(s.start[1] - s.start[0] == 3);
    CHECK_NEAR(s.xy[0], 0.0, 1e-12);
    CHECK_NEAR(s.xy[2 * 2 + 1], 3.0, 1e-12);
    CHECK(s.start[2] - s.start[1] == 3);
    CHECK_NEAR(s.xy[2 * s.start[1]], 5.0 / 3.0, 1e-12);
    CHECK_NEAR(s.xy[2 * s.start[1] + 1], 7.0 / 3.0, 1e-12);
    CHECK_NEAR(s.xy[2 * (s.start[2] - 1)], 3.0, 1e-12);
    infl__polyline_set_free(ctx, &s);
    infl_ctx_destroy(ctx);
}

static void test_network(void) {
    infl_ctx *ctx = ctx_new();
    double l0[] = {0, 0, 1, 0}, l1[] = {1 + 1e-9, 0, 1, 1}, l2[] = {1, 1 - 1e-9, 0, 0.0000000001};
    infl__polyline ls[3] = {{2, l0, 0}, {2, l1, 0}, {2, l2, 0}};
    int32_t node[6], nn = 0;
    double *nodes = NULL;
    CHECK_OK(infl__polyline_network(ctx, 3, ls, 1e-6, node, &nn, &nodes));
    CHECK(nn == 3);
    CHECK(node[1] == node[2] && node[3] == node[4] && node[5] == node[0]);
    CHECK(node[0] != node[1] && node[1] != node[3]);
    infl__free(ctx, nodes);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_length_area_inside), TEST(test_segment_intersection), TEST(test_resample_and_simplify),
    TEST(test_clip), TEST(test_network),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
