/* tests of design/target_check.c: valid disks (with holes) and every rejection, with
   the element named in the message. */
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

static void test_disk_and_disk_with_holes(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_target_info info;
    double cx[2] = {0.3, 0.7}, cy[2] = {0.5, 0.5}, r[2] = {0.12, 0.12};
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 10, 8, 0, 2, 0, 1, &m));
    CHECK_OK(infl_target_check(ctx, &m, &info));
    CHECK(info.num_boundary_loops == 1);
    CHECK(info.euler_characteristic == 1);
    CHECK(info.genus == 0);
    CHECK(info.num_boundary_edges == 36);
    CHECK_NEAR(info.area, 2.0, 1e-12);
    CHECK_NEAR(info.bbox_diagonal, sqrt(5.0), 1e-12);
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_disk_with_holes(ctx, 30, 2, cx, cy, r, &m));
    CHECK_OK(infl_target_check(ctx, &m, &info));
    CHECK(info.num_boundary_loops == 3);
    CHECK(info.euler_characteristic == -1);
    CHECK(info.genus == 0);
    CHECK(info.outer_loop >= 0);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_closed_surface_rejected(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    REQUIRE(ctx);
    REQUIRE(tm_icosphere(ctx, 1, 1.0, &m));
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "closed surface") != NULL);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_non_manifold_and_orientation_rejected(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double v[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0.5, 0.5, 1};
    int32_t fan3[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4}; /* edge (0,1) in three triangles */
    int32_t flip[6] = {0, 1, 2, 0, 1, 3};         /* both run 0 -> 1 */
    double bow[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    int32_t bowtie[6] = {0, 1, 2, 0, 3, 4};        /* two fans at vertex 0 */
    int32_t bad_index[3] = {0, 1, 7};
    int32_t degenerate[3] = {0, 0, 1};
    REQUIRE(ctx);
    memset(&m, 0, sizeof m);
    m.vertices = v;
    m.num_vertices = 5;
    m.triangles = fan3;
    m.num_triangles = 3;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "non-manifold edge (0, 1)") != NULL);
    m.triangles = flip;
    m.num_triangles = 2;
    m.num_vertices = 4;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "orientation") != NULL);
    CHECK(strstr(infl_ctx_message(ctx), "triangles 0 and 1") != NULL);
    m.vertices = bow;
    m.num_vertices = 5;
    m.triangles = bowtie;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "non-manifold vertex 0") != NULL);
    m.triangles = bad_index;
    m.num_triangles = 1;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "triangle 0 refers to vertex 7") != NULL);
    m.triangles = degenerate;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "degenerate") != NULL);
    infl_ctx_destroy(ctx);
}

static void test_other_rejections(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double v[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 0, 6, 5, 0, 5, 6, 0};
    double flat[12] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 9, 9, 9};
    int32_t two[6] = {0, 1, 2, 3, 4, 5};
    int32_t line[3] = {0, 1, 2};
    REQUIRE(ctx);
    memset(&m, 0, sizeof m);
    m.vertices = v;
    m.num_vertices = 6;
    m.triangles = two;
    m.num_triangles = 2;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "2 connected components") != NULL);
    m.vertices = flat;
    m.num_vertices = 4;
    m.triangles = line;
    m.num_triangles = 1;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "vertex 3 is not used") != NULL);
    m.num_vertices = 3;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "zero area") != NULL);
    v[4] = NAN;
    m.vertices = v;
    m.triangles = two;
    m.num_vertices = 6;
    m.num_triangles = 2;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "vertex 1 has a non-finite") != NULL);
    m.num_triangles = 0;
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    infl_ctx_destroy(ctx);
}

static void test_genus_rejected(void) {
    /* an annulus glued into a torus-with-hole: grid periodic in x and y minus one quad */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    int n = 6, i, j, t = 0;
    REQUIRE(ctx);
    memset(&m, 0, sizeof m);
    m.num_vertices = n * n;
    m.num_triangles = 2 * n * n - 2;
    m.vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m.num_vertices);
    m.triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m.num_triangles);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            double u = 2 * 3.141592653589793 * i / n, w = 2 * 3.141592653589793 * j / n;
            double *p = m.vertices + 3 * (j * n + i);
            p[0] = (3 + cos(w)) * cos(u);
            p[1] = (3 + cos(w)) * sin(u);
            p[2] = sin(w);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int32_t a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % n) * n + i, d = ((j + 1) % n) * n + (i + 1) % n;
            if (i == 0 && j == 0) continue;
            m.triangles[3 * t] = a; m.triangles[3 * t + 1] = b; m.triangles[3 * t + 2] = d; t++;
            m.triangles[3 * t] = a; m.triangles[3 * t + 1] = d; m.triangles[3 * t + 2] = c; t++;
        }
    CHECK_STATUS(infl_target_check(ctx, &m, NULL), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "genus 1") != NULL);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


static void test_random_soups_do_not_crash(void) {
    /* random triangle soups: either accepted or rejected with a message, never a crash */
    infl_ctx *ctx = ctx_new();
    infl__rng rng;
    int trial, accepted = 0;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 3);
    for (trial = 0; trial < 300; trial++) {
        infl_mesh m;
        double v[3 * 12];
        int32_t tri[3 * 16];
        int i, nt = 1 + (int)(infl__rng_uniform(&rng) * 16), nv = 3 + (int)(infl__rng_uniform(&rng) * 10);
        infl_status st;
        for (i = 0; i < 3 * nv; i++) v[i] = infl__rng_uniform(&rng);
        for (i = 0; i < 3 * nt; i++) tri[i] = (int32_t)(infl__rng_uniform(&rng) * (nv + (trial % 10 == 0)));
        memset(&m, 0, sizeof m);
        m.vertices = v;
        m.num_vertices = nv;
        m.triangles = tri;
        m.num_triangles = nt;
        st = infl_target_check(ctx, &m, NULL);
        CHECK(st == INFL_OK || st == INFL_ERR_INVALID_ARGUMENT);
        if (st != INFL_OK) CHECK(strlen(infl_ctx_message(ctx)) > 10);
        accepted += st == INFL_OK;
    }
    CHECK(accepted < 300);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_disk_and_disk_with_holes),
    TEST(test_closed_surface_rejected),
    TEST(test_non_manifold_and_orientation_rejected),
    TEST(test_other_rejections),
    TEST(test_genus_rejected),
    TEST(test_random_soups_do_not_crash),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
