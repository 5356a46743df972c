/* Newton's CG direction and patch solves (newton_cg.c, local_solve.c).
   Oracles: PCG with the factor of a shifted matrix solves the unshifted system to the
   direct solution; it stops on the trust-region sphere at the asked radius and at negative
   curvature with a direction that lowers the quadratic model; Newton with CG and patch
   solves reaches the equilibrium of plain Newton (energy, volume, positions) on a sheet
   with one equilibrium; a patch solve around a local perturbation of an equilibrium
   returns to that equilibrium. */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

/* 1D Laplacian (n x n) + diag, symmetric lower storage */
static void test_cg_laplacian(infl_ctx *ctx, int32_t n, double diag, infl_sparse *a) {
    int32_t *r = calloc(2 * (size_t)n, sizeof(int32_t)), *c = calloc(2 * (size_t)n, sizeof(int32_t));
    double *v = calloc(2 * (size_t)n, sizeof(double));
    REQUIRE(r && c && v);
    int64_t k = 0;
    for (int32_t i = 0; i < n; i++) {
        r[k] = c[k] = i;
        v[k++] = 2 + diag;
        if (i + 1 < n) {
            r[k] = i + 1;
            c[k] = i;
            v[k++] = -1;
        }
    }
    REQUIRE(infl_sparse_from_triplets(ctx, n, n, k, r, c, v, 1, a) == INFL_OK);
    free(r);
    free(c);
    free(v);
}

static double test_cg_norm(const double *a, int32_t n) {
    double s = 0;
    for (int32_t i = 0; i < n; i++) s += a[i] * a[i];
    return sqrt(s);
}

static void test_pcg_shifted_factor(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    const int32_t n = 60;
    infl_sparse a;
    test_cg_laplacian(ctx, n, 1e-3, &a);
    infl_cholesky *chol = NULL, *exact = NULL;
    REQUIRE(infl_cholesky_analyze(ctx, &a, NULL, &chol) == INFL_OK);
    REQUIRE(infl_cholesky_analyze(ctx, &a, NULL, &exact) == INFL_OK);
    CHECK_OK(infl_cholesky_factor(ctx, chol, &a, 0.05)); /* the preconditioner: A + 0.05 I */
    CHECK_OK(infl_cholesky_factor(ctx, exact, &a, 0));
    double *b = calloc((size_t)n, sizeof(double)), *d = calloc((size_t)n, sizeof(double));
    double *ref = calloc((size_t)n, sizeof(double)), *z = calloc((size_t)n, sizeof(double));
    double *work = calloc(4 * (size_t)n, sizeof(double));
    REQUIRE(b && d && ref && z && work);
    for (int32_t i = 0; i < n; i++) b[i] = sin(0.37 * i) + 0.2;
    CHECK_OK(infl_cholesky_solve(ctx, exact, 1, b, ref));
    int its = 0, status = -1;
    double rel = 1;
    /* the unshifted system, no radius */
    CHECK_OK(infl__sim_pcg(ctx, &a, 0, chol, b, 1e-12, 200, 0, d, work, &its, &status, &rel));
    CHECK(status == 0 && rel <= 1e-12);
    double err = 0;
    for (int32_t i = 0; i < n; i++) err = fmax(err, fabs(d[i] - ref[i]));
    CHECK_MSG(err <= 1e-9 * test_cg_norm(ref, n), "PCG vs direct: %.3e (%d iterations)", err, its);
    /* the shift removed: the exact solution is much longer than the shifted step */
    CHECK_OK(infl_cholesky_solve(ctx, chol, 1, b, z));
    CHECK(test_cg_norm(ref, n) > 3 * test_cg_norm(z, n));
    /* radius 2: stops on the sphere ||d|| = 2 ||M^-1 b||, lowering the model -b.d + d.A d / 2 */
    CHECK_OK(infl__sim_pcg(ctx, &a, 0, chol, b, 1e-12, 200, 2.0, d, work, &its, &status, &rel));
    CHECK(status == 3);
    CHECK_REL(test_cg_norm(d, n), 2 * test_cg_norm(z, n), 1e-10);
    {
        double *ad = work; /* reuse as scratch */
        infl_sparse_matvec(&a, d, ad);
        double q = 0;
        for (int32_t i = 0; i < n; i++) q += -b[i] * d[i] + 0.5 * d[i] * ad[i];
        CHECK(q < 0);
    }
    /* an indefinite system (A - 0.02 I): negative curvature is met; the returned iterate
       lowers the model */
    CHECK_OK(infl__sim_pcg(ctx, &a, -0.02, chol, b, 1e-12, 200, 0, d, work, &its, &status, &rel));
    CHECK(status == 2);
    {
        double *ad = calloc((size_t)n, sizeof(double));
        REQUIRE(ad);
        infl_sparse_matvec(&a, d, ad);
        double q = 0;
        for (int32_t i = 0; i < n; i++) q += -b[i] * d[i] + 0.5 * d[i] * (ad[i] - 0.02 * d[i]);
        CHECK_MSG(q < 0, "model change %.3e", q);
        free(ad);
    }
    free(b);
    free(d);
    free(ref);
    free(z);
    free(work);
    infl_cholesky_free(ctx, chol);
    infl_cholesky_free(ctx, exact);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

static void test_cg_and_patches_same_equilibrium(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g;
    infl_mesh m;
    infl_mesh_attribute at;
    double fv[21 * 15];
    test_center_line_grid(&g, &m, &at, fv, 20, 14);
    for (int mirror = 0; mirror < 2; mirror++) {
        infl_sim_opts o;
        infl_sim_defaults(&o);
        o.pressure_kpa = 30;
        o.planar_fused = 1;
        o.mirror_solve = mirror;
        o.fix_outline = 1; /* taut everywhere: one equilibrium (free outlines wrinkle, and wrinkled
                              states have nearby equilibria 1e-6..1e-3 apart in energy) */
        o.newton_cg_iter = 0;
        o.patch_solves = 0;
        infl_sim_result plain, fast;
        infl_status st = infl_sheet_simulate(ctx, &m, &o, &plain);
        CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
        REQUIRE(plain.top);
        CHECK(plain.cg_iterations == 0 && plain.patch_solves == 0);
        for (int variant = 0; variant < 2; variant++) {
            o.newton_cg_iter = 10;
            o.patch_solves = 1;
            o.factor_reuse_iter = variant ? 5 : 0; /* variant 1: also CG with the previous factor */
            st = infl_sheet_simulate(ctx, &m, &o, &fast);
            CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
            REQUIRE(fast.top);
            CHECK(fast.converged && fast.gradient_rel <= 1e-9);
            CHECK(fast.cg_iterations > 0);
            CHECK_REL(fast.energy, plain.energy, 1e-9);
            CHECK_REL(fast.volume, plain.volume, 1e-7);
            double dx = 0;
            for (int v = 0; v < g.nv; v++)
                for (int c = 0; c < 3; c++)
                    dx = fmax(dx, fmax(fabs(fast.top[3 * v + c] - plain.top[3 * v + c]),
                                       fabs(fast.bottom[3 * v + c] - plain.bottom[3 * v + c])));
            CHECK_MSG(dx <= 1e-5, "positions differ by %.3e mm", dx);
            /* bookkeeping of the main driver: one factorization per step not solved with an
               earlier factor, plus the failed ones and those of a saddle check */
            CHECK(fast.factorizations ==
                  fast.iterations - fast.reused_factors + fast.failed_factorizations + fast.check_factorizations);
            printf("    %s%s: plain %d iterations / %d factorizations; CG %d / %d, %d CG iterations, %d steps with the "
                   "previous factor, %d patch solves; energy %.12g vs %.12g\n", mirror ? "mirror" : "two-sheet",
                   variant ? " + reuse" : "", plain.iterations, plain.factorizations, fast.iterations, fast.factorizations,
                   fast.cg_iterations, fast.reused_factors, fast.patch_solves, plain.energy, fast.energy);
            infl_sim_result_free(ctx, &fast);
        }
        infl_sim_result_free(ctx, &plain);
    }
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_patch_returns_to_equilibrium(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g;
    infl_mesh m;
    infl_mesh_attribute at;
    double fv[31 * 21];
    test_center_line_grid(&g, &m, &at, fv, 30, 20);
    infl__sim_sheet s;
    REQUIRE(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, g.fused, &s) == INFL_OK);
    int64_t n = 3 * (int64_t)s.num_reduced;
    double *x = calloc((size_t)n, sizeof(double)), *xs = calloc((size_t)n, sizeof(double));
    double *gr = calloc((size_t)n, sizeof(double));
    uint8_t *fixed = calloc((size_t)n, 1);
    REQUIRE(x && xs && gr && fixed);
    REQUIRE(infl__sim_initial_bump(ctx, &s, 1.0, 1, x, NULL) == INFL_OK);
    for (int32_t v = 0; v < s.num_vertices; v++)
        if (s.fused[v]) fixed[3 * (int64_t)s.reduced[0][v] + 2] = 1;
    uint8_t *pins = calloc((size_t)n, 1);
    REQUIRE(pins);
    infl__sim_rigid_pins(&s, x, pins);
    for (int64_t i = 0; i < n; i++)
        if (pins[i] && i % 3 != 2) fixed[i] = 1;
    free(pins);
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.pressure = 0.03;
    par.mirror = 1;
    infl__sim_energy e;
    REQUIRE(infl__sim_energy_init(ctx, &e, &s, &par, fixed) == INFL_OK);
    infl__sim_newton_opts no = { 200, 1e-10, 0, 1, 0 };
    infl__sim_newton_stats ns;
    CHECK_OK(infl__sim_newton(&e, x, &no, &ns));
    CHECK(ns.converged);
    double e_star = infl__sim_energy_eval(&e, x, gr);
    memcpy(xs, x, sizeof(double) * (size_t)n);
    /* perturb the free variables of the vertices within 2 mm of (7.5, 10) (a channel middle) */
    int moved = 0;
    for (int32_t v = 0; v < s.num_vertices; v++) {
        if (hypot(s.rest[2 * v] - 7.5, s.rest[2 * v + 1] - 10) > 2) continue;
        for (int c = 0; c < 3; c++) {
            int64_t i = 3 * (int64_t)s.reduced[0][v] + c;
            if (e.free_index[i] >= 0) x[i] += 0.05 * (c == 2 ? 1 : -0.5);
        }
        moved++;
    }
    CHECK(moved >= 5);
    double e_pert = infl__sim_energy_eval(&e, x, gr);
    CHECK(e_pert > e_star);
    infl__sim_local_opts lo = { 1.0, 0, 0.999, 0, 2, 0.5, 0, 1e-9, 50, 10, 1 };
    infl__sim_newton_stats ps;
    int32_t patch_vertices = 0;
    int did = 0;
    double gn = 0;
    for (int64_t i = 0; i < n; i++)
        if (e.free_index[i] >= 0) gn += e.norm_weight[i] * gr[i] * gr[i];
    CHECK_OK(infl__sim_local_solve(&e, x, gr, &lo, 1e-9 * sqrt(gn), &ps, &patch_vertices, &did));
    CHECK(did == 1);
    CHECK_MSG(patch_vertices >= moved && patch_vertices < s.num_vertices / 2, "patch of %d vertices (%d moved, %d in all)",
              (int)patch_vertices, moved, (int)s.num_vertices);
    CHECK(ps.converged);
    double e_back = infl__sim_energy_eval(&e, x, gr);
    CHECK_REL(e_back, e_star, 1e-12);
    double dx = 0;
    for (int64_t i = 0; i < n; i++) dx = fmax(dx, fabs(x[i] - xs[i]));
    CHECK_MSG(dx <= 1e-6, "patch solve ends %.3e mm from the equilibrium", dx);
    printf("    patch of %d of %d vertices: %d iterations, energy %.12g (equilibrium %.12g)\n", (int)patch_vertices,
           (int)s.num_vertices, ps.iterations, e_back, e_star);
    /* a spread residual: no patch */
    infl__sim_local_opts narrow = lo;
    narrow.max_fraction = 1e-3;
    CHECK_OK(infl__sim_local_solve(&e, x, gr, &narrow, 1e-12, &ps, &patch_vertices, &did));
    CHECK(did == 0);
    infl__sim_energy_free(&e);
    infl__sim_sheet_free(ctx, &s);
    free(x);
    free(xs);
    free(gr);
    free(fixed);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_pcg_shifted_factor),
    TEST(test_cg_and_patches_same_equilibrium),
    TEST(test_patch_returns_to_equilibrium),
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
