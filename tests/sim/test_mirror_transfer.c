/* Mirror-symmetric solve (planar_fused with mirror_solve) and infl_sim_transfer.
   Oracles: the mirror energy equals the two-sheet energy of the mirrored state and its
   gradient the symmetric sum of the two-sheet gradient (chain rule), its Hessian matches
   central differences of that gradient; the mirror equilibrium is an equilibrium of the
   two-sheet model (relative gradient <= 1e-9 there, exactly symmetric) with the energy of the
   two-sheet solve; the transfer reproduces affine fields exactly on any other mesh of the
   domain and keeps mirror symmetry bit for bit. */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

static void test_mirror_energy_chain_rule(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g;
    infl_mesh m;
    infl_mesh_attribute at;
    double fv[16 * 11];
    test_center_line_grid(&g, &m, &at, fv, 15, 10);
    infl__sim_sheet s;
    REQUIRE(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, g.fused, &s) == INFL_OK);
    int64_t n = 3 * (int64_t)s.num_reduced;
    double *x = calloc((size_t)n, sizeof(double)), *gf = calloc((size_t)n, sizeof(double));
    double *gm = calloc((size_t)n, sizeof(double)), *xp = calloc((size_t)n, sizeof(double));
    double *gp = calloc((size_t)n, sizeof(double)), *gq = calloc((size_t)n, sizeof(double));
    uint8_t *fixed = calloc((size_t)n, 1);
    REQUIRE(x && gf && gm && xp && gp && gq && fixed);
    /* a symmetric bumpy state with all three tension states */
    REQUIRE(infl__sim_initial_bump(ctx, &s, 1.0, 1, x, NULL) == INFL_OK);
    infl__rng rng;
    infl__rng_seed(&rng, 7);
    for (int32_t v = 0; v < s.num_vertices; v++) {
        double *t = x + 3 * (int64_t)s.reduced[0][v];
        for (int c = 0; c < 3; c++)
            if (!(s.fused[v] && c == 2)) t[c] += 0.3 * (infl__rng_uniform(&rng) - 0.5);
        if (s.fused[v]) t[2] = 0;
    }
    infl__sim_mirror_bottom(&s, x);
    for (int32_t v = 0; v < s.num_vertices; v++)
        if (s.fused[v]) fixed[3 * (int64_t)s.reduced[0][v] + 2] = 1;
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.pressure = 0.05;
    infl__sim_energy full, half;
    REQUIRE(infl__sim_energy_init(ctx, &full, &s, &par, fixed) == INFL_OK);
    par.mirror = 1;
    REQUIRE(infl__sim_energy_init(ctx, &half, &s, &par, fixed) == INFL_OK);
    double ef = infl__sim_energy_eval(&full, x, gf), em = infl__sim_energy_eval(&half, x, gm);
    CHECK_REL(em, ef, 1e-12);
    CHECK_REL(half.volume, full.volume, 1e-12);
    int states[3] = { 0, 0, 0 };
    for (int64_t el = 0; el < full.num_elements; el++) states[full.elem_state[el]]++;
    CHECK(states[0] > 0 && states[1] > 0 && states[2] > 0);
    double gscale = 0, err = 0;
    for (int32_t v = 0; v < s.num_vertices; v++) {
        const double *a = gf + 3 * (int64_t)s.reduced[0][v], *b = gf + 3 * (int64_t)s.reduced[1][v];
        const double *h = gm + 3 * (int64_t)s.reduced[0][v];
        for (int c = 0; c < (s.fused[v] ? 2 : 3); c++) { /* fused z is held (and is 0 in the two-sheet model) */
            double expect = s.fused[v] ? a[c] : a[c] + (c == 2 ? -b[c] : b[c]);
            gscale = fmax(gscale, fabs(expect));
            err = fmax(err, fabs(h[c] - expect));
        }
        if (!s.fused[v]) /* bottom copies carry no mirror elements: fixed */
            for (int c = 0; c < 3; c++) CHECK(half.free_index[3 * (int64_t)s.reduced[1][v] + c] < 0);
    }
    CHECK_MSG(err <= 1e-11 * gscale, "gradient chain rule %.3e of %.3e", err, gscale);
    /* the convergence norm equals the two-sheet one at a symmetric state */
    double nf = 0, nm = 0;
    for (int64_t i = 0; i < n; i++) {
        if (full.free_index[i] >= 0) nf += gf[i] * gf[i];
        if (half.free_index[i] >= 0) nm += half.norm_weight[i] * gm[i] * gm[i];
    }
    CHECK_REL(sqrt(nm), sqrt(nf), 1e-10);
    /* Hessian times a direction vs central differences of the mirror gradient */
    REQUIRE(infl__sim_energy_hessian(&half, x) == INFL_OK);
    int32_t nfree = half.num_free;
    double *d = calloc((size_t)nfree, sizeof(double)), *hd = calloc((size_t)nfree, sizeof(double));
    REQUIRE(d && hd);
    for (int32_t j = 0; j < nfree; j++) d[j] = infl__rng_uniform(&rng) - 0.5;
    infl_sparse_matvec(&half.hessian, d, hd);
    double step = 1e-6, herr = 0, hscale = 0;
    for (int sgn = 0; sgn < 2; sgn++) {
        for (int64_t i = 0; i < n; i++) xp[i] = x[i] + (half.free_index[i] >= 0 ? (sgn ? -step : step) * d[half.free_index[i]] : 0);
        (void)infl__sim_energy_eval(&half, xp, sgn ? gq : gp);
    }
    for (int64_t i = 0; i < n; i++) {
        int32_t j = half.free_index[i];
        if (j < 0) continue;
        double fd = (gp[i] - gq[i]) / (2 * step);
        herr = fmax(herr, fabs(fd - hd[j]));
        hscale = fmax(hscale, fabs(hd[j]));
    }
    CHECK_MSG(herr <= 1e-5 * hscale, "Hessian vs FD: %.3e of %.3e", herr, hscale);
    free(d);
    free(hd);
    infl__sim_energy_free(&full);
    infl__sim_energy_free(&half);
    infl__sim_sheet_free(ctx, &s);
    free(x); free(gf); free(gm); free(xp); free(gp); free(gq); free(fixed);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_mirror_solve_is_two_sheet_equilibrium(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid g;
    infl_mesh m;
    infl_mesh_attribute at;
    double fv[21 * 15];
    test_center_line_grid(&g, &m, &at, fv, 20, 14);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 30;
    o.planar_fused = 1;
    infl_sim_result rm, rf, rc;
    infl_status st = infl_sheet_simulate(ctx, &m, &o, &rm);
    CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
    REQUIRE(rm.top);
    CHECK(rm.converged && rm.gradient_rel <= 1e-9);
    /* exactly mirror-symmetric */
    int sym = 1;
    for (int v = 0; v < g.nv; v++)
        if (!(rm.top[3 * v] == rm.bottom[3 * v] && rm.top[3 * v + 1] == rm.bottom[3 * v + 1] &&
              rm.top[3 * v + 2] == -rm.bottom[3 * v + 2]))
            sym = 0;
    CHECK(sym);
    /* the two-sheet model at the mirror result: already converged (0 iterations) */
    infl_sim_opts oc = o;
    oc.mirror_solve = 0;
    oc.start_top = rm.top;
    oc.start_bottom = rm.bottom;
    oc.max_iter = 0;
    st = infl_sheet_simulate(ctx, &m, &oc, &rc);
    CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
    REQUIRE(rc.top);
    CHECK_MSG(rc.gradient_rel <= 1e-9, "two-sheet relative gradient %.3e", rc.gradient_rel);
    CHECK_REL(rc.energy, rm.energy, 1e-12);
    /* the two-sheet solve from flat reaches the same equilibrium */
    infl_sim_opts of = o;
    of.mirror_solve = 0;
    st = infl_sheet_simulate(ctx, &m, &of, &rf);
    CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
    REQUIRE(rf.top);
    CHECK_REL(rf.energy, rm.energy, 1e-9);
    CHECK_REL(rf.volume, rm.volume, 1e-7);
    CHECK(rm.num_variables == rf.num_variables);
    /* bookkeeping: one successful factorization per Newton step, plus the failed ones and
       those of the saddle check at the end */
    CHECK(rm.factorizations == rm.iterations + rm.failed_factorizations + rm.check_factorizations);
    CHECK(rf.factorizations == rf.iterations + rf.failed_factorizations + rf.check_factorizations);
    CHECK(rm.saddle_escapes == 0 && rf.saddle_escapes == 0);
    printf("    mirror %d iterations / %d factorizations, two-sheet %d / %d; energy %.12g vs %.12g\n",
                   rm.iterations, rm.factorizations, rf.iterations, rf.factorizations, rm.energy, rf.energy);
    infl_sim_result_free(ctx, &rm);
    infl_sim_result_free(ctx, &rf);
    infl_sim_result_free(ctx, &rc);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_transfer_affine_and_symmetry(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_grid a = test_grid_make(0, 0, 30, 20, 6, 4), b = test_grid_make_pattern(0, 0, 30, 20, 13, 7, 0);
    infl_mesh ma, mb;
    memset(&ma, 0, sizeof ma);
    memset(&mb, 0, sizeof mb);
    ma.num_vertices = a.nv; ma.num_triangles = a.nt; ma.vertices = a.xyz; ma.triangles = a.tris;
    mb.num_vertices = b.nv; mb.num_triangles = b.nt; mb.vertices = b.xyz; mb.triangles = b.tris;
    double *st = calloc(3 * (size_t)a.nv, sizeof(double)), *sb = calloc(3 * (size_t)a.nv, sizeof(double));
    double *dt = calloc(3 * (size_t)b.nv, sizeof(double)), *db = calloc(3 * (size_t)b.nv, sizeof(double));
    REQUIRE(st && sb && dt && db);
    /* affine fields: top = A p + c, bottom = its mirror image */
    for (int v = 0; v < a.nv; v++) {
        double X = a.xyz[3 * v], Y = a.xyz[3 * v + 1];
        st[3 * v] = 0.7 * X + 0.1 * Y + 3;
        st[3 * v + 1] = -0.2 * X + 0.9 * Y - 1;
        st[3 * v + 2] = 0.05 * X - 0.3 * Y + 2;
        sb[3 * v] = st[3 * v];
        sb[3 * v + 1] = st[3 * v + 1];
        sb[3 * v + 2] = -st[3 * v + 2];
    }
    CHECK_OK(infl_sim_transfer(ctx, &ma, st, sb, &mb, dt, db));
    double err = 0;
    int sym = 1;
    for (int v = 0; v < b.nv; v++) {
        double X = b.xyz[3 * v], Y = b.xyz[3 * v + 1];
        err = fmax(err, fabs(dt[3 * v] - (0.7 * X + 0.1 * Y + 3)));
        err = fmax(err, fabs(dt[3 * v + 1] - (-0.2 * X + 0.9 * Y - 1)));
        err = fmax(err, fabs(dt[3 * v + 2] - (0.05 * X - 0.3 * Y + 2)));
        if (!(db[3 * v] == dt[3 * v] && db[3 * v + 1] == dt[3 * v + 1] && db[3 * v + 2] == -dt[3 * v + 2])) sym = 0;
    }
    CHECK_MSG(err < 1e-12, "affine transfer error %.3e", err);
    CHECK(sym);
    /* a target vertex outside the source mesh takes the nearest triangle (clamped) */
    b.xyz[0] = -0.5;
    b.xyz[1] = -0.5;
    CHECK_OK(infl_sim_transfer(ctx, &ma, st, sb, &mb, dt, db));
    CHECK_NEAR(dt[0], st[0], 1e-12); /* source vertex 0 at the corner (0, 0) */
    CHECK_NEAR(dt[1], st[1], 1e-12);
    /* bad input */
    CHECK_STATUS(infl_sim_transfer(ctx, &ma, NULL, sb, &mb, dt, db), INFL_ERR_INVALID_ARGUMENT);
    a.tris[4] = a.nv + 3;
    CHECK_STATUS(infl_sim_transfer(ctx, &ma, st, sb, &mb, dt, db), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "triangle 1") != NULL);
    free(st); free(sb); free(dt); free(db);
    test_grid_free(&a);
    test_grid_free(&b);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_mirror_energy_chain_rule),
    TEST(test_mirror_solve_is_two_sheet_equilibrium),
    TEST(test_transfer_affine_and_symmetry),
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
