/* infl_sheet_simulate: bad input is refused with a message (result left empty);
   weight with a fixed outline: the reactions at the held vertices balance the total
   weight (the pressure and membrane forces of a closed surface sum to zero) and the
   pillow sags; the rigid pins do not change the equilibrium's shape. */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

static void test_bad_input(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g = test_grid_make(0, 0, 10, 10, 4, 4);
    infl_mesh m = test_grid_mesh(&g, NULL, NULL);
    infl_sim_opts o;
    infl_sim_result r;
    infl_sim_defaults(&o);
    o.pressure_kpa = -1;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, &o, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(r.top == NULL && r.num_vertices == 0);
    infl_sim_defaults(&o);
    o.young_mpa = 0;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, &o, &r), INFL_ERR_INVALID_ARGUMENT);
    infl_sim_defaults(&o);
    o.tolerance = 0;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, &o, &r), INFL_ERR_INVALID_ARGUMENT);
    infl_sim_defaults(&o);
    o.ordering = INFL_ORDER_GIVEN; /* no permutation to give */
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, &o, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "ordering") != NULL);
    /* non-planar rest mesh */
    g.xyz[3 * 7 + 2] = 0.5;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "planar") != NULL);
    g.xyz[3 * 7 + 2] = NAN;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "vertex 7") != NULL);
    g.xyz[3 * 7 + 2] = 0;
    /* clockwise triangle */
    int32_t t = g.tris[4];
    g.tris[4] = g.tris[5];
    g.tris[5] = t;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "triangle 1") != NULL);
    g.tris[5] = g.tris[4];
    g.tris[4] = t;
    /* empty mesh, NULL result */
    infl_mesh empty;
    memset(&empty, 0, sizeof empty);
    CHECK_STATUS(infl_sheet_simulate(ctx, &empty, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, NULL, NULL), INFL_ERR_INVALID_ARGUMENT);
    /* writing a result that does not match the mesh */
    memset(&r, 0, sizeof r);
    char path[512];
    infl_test_path(path, sizeof path, "sim_api_bad.obj");
    CHECK_STATUS(infl_sim_write_obj(ctx, path, &m, &r), INFL_ERR_INVALID_ARGUMENT);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_gravity_fixed_outline_balance(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g = test_grid_make(0, 0, 30, 20, 15, 10);
    infl_mesh m = test_grid_mesh(&g, NULL, NULL);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 20;
    o.fix_outline = 1;
    o.gravity = 2e-4; /* N/mm^2 */
    infl_sim_result r;
    infl_status st = infl_sheet_simulate(ctx, &m, &o, &r);
    CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
    REQUIRE(r.top);
    CHECK(r.converged && r.gradient_rel <= 1e-9);
    /* outline held at rest */
    for (int v = 0; v < g.nv; v++) {
        int i = v % 16, j = v / 16;
        if (i == 0 || i == 15 || j == 0 || j == 10)
            for (int c = 0; c < 3; c++) CHECK(r.top[3 * v + c] == g.xyz[3 * v + c] && r.bottom[3 * v + c] == g.xyz[3 * v + c]);
    }
    /* reactions: gradient of the potential at the held vertices sums to the total weight */
    infl__sim_sheet s;
    REQUIRE(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, NULL, &s) == INFL_OK);
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.pressure = 0.02;
    par.gravity[2] = -2e-4;
    infl__sim_energy e;
    REQUIRE(infl__sim_energy_init(ctx, &e, &s, &par, NULL) == INFL_OK);
    int64_t n = 3 * (int64_t)s.num_reduced;
    double *x = calloc((size_t)n, sizeof(double)), *grad = calloc((size_t)n, sizeof(double));
    infl__sim_sheet_gather(&s, r.top, r.bottom, x);
    infl__sim_energy_eval(&e, x, grad);
    double react[3] = { 0, 0, 0 }, free_max = 0;
    for (int v = 0; v < g.nv; v++)
        for (int c = 0; c < 3; c++) {
            if (s.boundary[v]) react[c] += grad[3 * (int64_t)s.reduced[0][v] + c];
            else {
                free_max = fmax(free_max, fabs(grad[3 * (int64_t)s.reduced[0][v] + c]));
                free_max = fmax(free_max, fabs(grad[3 * (int64_t)s.reduced[1][v] + c]));
            }
        }
    double weight = 2e-4 * 600;
    CHECK_NEAR(react[2], weight, 1e-6 * weight);
    CHECK_NEAR(react[0], 0, 1e-6 * weight);
    CHECK_NEAR(react[1], 0, 1e-6 * weight);
    CHECK(free_max < 1e-9 * weight);
    /* it sags: the mid-surface at the centre is below the outline plane */
    int centre = 5 * 16 + 7;
    CHECK(0.5 * (r.top[3 * centre + 2] + r.bottom[3 * centre + 2]) < 0);
    free(x);
    free(grad);
    infl__sim_energy_free(&e);
    infl__sim_sheet_free(ctx, &s);
    infl_sim_result_free(ctx, &r);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_volume_api_and_obj(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g = test_grid_make(0, 0, 20, 20, 10, 10);
    infl_mesh m = test_grid_mesh(&g, NULL, NULL);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 30;
    infl_sim_result r;
    REQUIRE(infl_sheet_simulate(ctx, &m, &o, &r) == INFL_OK);
    double v = 0;
    CHECK_OK(infl_sheet_volume(ctx, &m, r.top, r.bottom, &v));
    CHECK_REL(v, r.volume, 1e-12);
    CHECK(r.elastic_energy > 0 && r.energy < 0);
    /* the OBJ round-trips through the mesh reader: 2n vertices, groups top and bottom */
    char path[512];
    infl_test_path(path, sizeof path, "sim_api.obj");
    CHECK_OK(infl_sim_write_obj(ctx, path, &m, &r));
    infl_mesh back;
    REQUIRE(infl_mesh_read(ctx, path, &back) == INFL_OK);
    CHECK(back.num_vertices == 2 * g.nv && back.num_triangles == 2 * g.nt);
    for (int i = 0; i < 3 * g.nv; i++) {
        CHECK(back.vertices[i] == r.top[i]);
        CHECK(back.vertices[3 * g.nv + i] == r.bottom[i]);
    }
    infl_mesh_free(ctx, &back);
    infl_sim_result_free(ctx, &r);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

/* strain of the top sheet's triangle t recomputed from the result's positions: sqrt of the
   largest eigenvalue of C = F^T F, minus 1 */
static double test_api_strain(const infl_mesh *m, const double *top, int32_t t) {
    const int32_t *v = m->triangles + 3 * t;
    double E[2][2], e[2][3];
    for (int k = 0; k < 2; k++) {
        for (int c = 0; c < 2; c++) E[c][k] = m->vertices[3 * v[k + 1] + c] - m->vertices[3 * v[0] + c];
        for (int c = 0; c < 3; c++) e[k][c] = top[3 * v[k + 1] + c] - top[3 * v[0] + c];
    }
    double det = E[0][0] * E[1][1] - E[0][1] * E[1][0];
    double inv[2][2] = { { E[1][1] / det, -E[0][1] / det }, { -E[1][0] / det, E[0][0] / det } };
    double F[3][2]; /* F = [e0 e1] E^-1 */
    for (int c = 0; c < 3; c++)
        for (int j = 0; j < 2; j++) F[c][j] = e[0][c] * inv[0][j] + e[1][c] * inv[1][j];
    double C[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) C[i][j] = F[0][i] * F[0][j] + F[1][i] * F[1][j] + F[2][i] * F[2][j];
    double tr = C[0][0] + C[1][1], dt = C[0][0] * C[1][1] - C[0][1] * C[1][0];
    return sqrt(0.5 * tr + sqrt(fmax(0.25 * tr * tr - dt, 0))) - 1;
}

/* the per-triangle results are in the caller's triangle numbering (the model renumbers its
   triangles internally): strains recomputed from the positions agree, also with the
   triangles given in a shuffled order */
static void test_triangle_results_order(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g = test_grid_make(0, 0, 20, 12, 10, 6);
    for (int32_t t = g.nt - 1; t > 0; t--) { /* a fixed pseudo-random shuffle */
        int32_t u = (int32_t)((t * 7919u + 13u) % (uint32_t)(t + 1));
        for (int a = 0; a < 3; a++) {
            int32_t tmp = g.tris[3 * t + a];
            g.tris[3 * t + a] = g.tris[3 * u + a];
            g.tris[3 * u + a] = tmp;
        }
    }
    infl_mesh m = test_grid_mesh(&g, NULL, NULL);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 20;
    infl_sim_result r;
    REQUIRE(infl_sheet_simulate(ctx, &m, &o, &r) == INFL_OK);
    double max_strain = 0;
    for (int32_t t = 0; t < g.nt; t++) {
        double s = test_api_strain(&m, r.top, t);
        CHECK_NEAR(r.strain_top[t], s, 1e-9);
        max_strain = fmax(max_strain, s);
    }
    CHECK(max_strain > 1e-3); /* a real deformation, not the flat sheet */
    /* the Hessian's ordering is reported, and a forced one reaches the same equilibrium */
    CHECK(r.ordering_used == INFL_ORDER_AMD || r.ordering_used == INFL_ORDER_NESTED_DISSECTION);
    for (int ord = INFL_ORDER_AMD; ord <= INFL_ORDER_NESTED_DISSECTION; ord++) {
        infl_sim_result q;
        o.ordering = ord;
        REQUIRE(infl_sheet_simulate(ctx, &m, &o, &q) == INFL_OK);
        CHECK(q.ordering_used == ord);
        CHECK_NEAR(q.energy, r.energy, 1e-9 * fabs(r.energy));
        infl_sim_result_free(ctx, &q);
    }
    infl_sim_result_free(ctx, &r);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_triangle_results_order),
    TEST(test_bad_input),
    TEST(test_gravity_fixed_outline_balance),
    TEST(test_volume_api_and_obj),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
