/* Isotropy oracle (issue 7): a three-fold symmetric cell has isotropic stretching and bending
   stiffness. On an exactly three-fold symmetric periodic mesh (homog_test_star_mesh: the
   triangular grid, a fundamental domain with zigzag sides) the discrete problem itself is
   symmetric, so k_s(beta) and k_b(alpha) must be constant to solver tolerance -- this separates
   the method (bending probe, Schur complements, normalization) from the mesh.
   STAR_N and STAR_L in the environment override the grid (n steps per honeycomb edge) and
   the arm length (steps) of the first test; doc/homogenization.md has the table. */
#include "../harness.h"
#include "homog/homog.h"
#include "homog_test_mesh.h"

static void star(int n, int arm_steps, infl_homog_result *r) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh m;
    infl_homog_opts o;
    const double h = 5.0, e = 2.0 * h / 1.7320508075688772;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    homog_test_star_mesh(ctx, &m, e, n, arm_steps);
    infl_homog_opts_defaults(&o);
    o.cell_size_mm = h;
    CHECK_OK(infl_homogenize_mesh(ctx, &m, &o, r));
    printf("    star n=%d arm=%d (%d vertices): s %.8f %.8f s3 %.2e; k_s [%.6f, %.6f]; k_b [%.6f, %.6f]; q %.5f %.5f %.5f %.5f %.5f; shifted %d\n",
           n, arm_steps, (int)m.num_vertices, r->s[0], r->s[1], r->s3, r->ks_min, r->ks_max, r->kb_min, r->kb_max,
           r->q[0], r->q[1], r->q[2], r->q[3], r->q[4], (int)r->shifted);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* n = 16 grid steps per honeycomb edge (1632 vertices): the equilibrium is the symmetric one and
   k_b, k_s agree in every direction to round-off. MEASURED: on coarser grids (n = 8, 12) Newton
   leaves the symmetric state (a saddle of the discrete tension-field problem) for an equilibrium
   with s1 != s2 (1e-4, 1e-5) and k_b anisotropic by 25%, 7% -- the anisotropy of the three_star
   family's (non-symmetric) meshes is a discretization effect, not the bending probe. */
static void test_symmetric_star_mesh_isotropic(void) {
    infl_homog_result r;
    star(getenv("STAR_N") ? atoi(getenv("STAR_N")) : 16, getenv("STAR_L") ? atoi(getenv("STAR_L")) : 4, &r);
    CHECK(r.planar);
    CHECK_NEAR(r.s[0], r.s[1], 1e-9);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    CHECK_MSG(r.ks_max - r.ks_min < 1e-6 * r.ks_max, "k_s in [%g, %g]", r.ks_min, r.ks_max);
    CHECK_MSG(r.kb_max - r.kb_min < 1e-6 * r.kb_max, "k_b in [%g, %g]", r.kb_min, r.kb_max);
    /* isotropic bending: k_b(a) = q0 (c^2 + s^2)^2, i.e. q2 = 2 q0 = 2 q4 */
    CHECK_REL(r.q[2], 2.0 * r.q[0], 1e-6);
    CHECK_REL(r.q[4], r.q[0], 1e-6);
}

/* the zigzag fundamental domain path: a vertex outside the rectangle without a periodic image,
   and an area above one period, are rejected with a message */
static void test_zigzag_domain_rejects_bad_mesh(void) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh m;
    infl__homog_cell cell;
    int32_t i, top = -1;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    homog_test_star_mesh(ctx, &m, 5.0, 4, 1);
    CHECK_OK(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4));
    CHECK(cell.nu > 0 && cell.num_caps > 0);
    infl__homog_cell_free(ctx, &cell);
    for (i = 0; i < m.num_vertices; i++)
        if (m.rest_positions[2 * i + 1] > m.rect[3] + 0.1 && m.rest_positions[2 * i] > 0.1 &&
            m.rest_positions[2 * i] < m.rect[2] - 0.1)
            top = i;
    REQUIRE(top >= 0);
    m.rest_positions[2 * top] += 0.05;
    CHECK_STATUS(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "periodic") != NULL);
    m.rest_positions[2 * top] -= 0.05;
    m.rect[3] -= 1.0; /* the same mesh is now more than one period */
    CHECK_STATUS(infl__homog_cell_init(ctx, &cell, &m, 5.0, 0.4), INFL_ERR_INVALID_ARGUMENT);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_symmetric_star_mesh_isotropic),
    TEST(test_zigzag_domain_rejects_bad_mesh),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
