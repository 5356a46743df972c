/* The assembled inflation potential on hand-made sheets: variable map, volume of
   known closed shapes, gradient and Hessian against finite differences (with
   pressure, weight, wall triangles, all tension states), rigid-motion invariance. */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

static infl_ctx *test_se_ctx(void) {
    infl_ctx *ctx = NULL;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return NULL;
    return ctx;
}

static void test_variable_map(void) {
    infl_ctx *ctx = test_se_ctx();
    REQUIRE(ctx);
    test_grid g = test_grid_make(0, 0, 4, 3, 4, 3);
    /* fuse the column x = 2 (interior), plus the boundary automatically */
    for (int v = 0; v < g.nv; v++) if (fabs(g.xyz[3 * v] - 2) < 1e-12) g.fused[v] = 1;
    infl__sim_sheet s;
    CHECK_OK(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, g.fused, &s));
    int nfused = 0;
    for (int v = 0; v < g.nv; v++) nfused += s.fused[v];
    /* boundary of a 5x4-vertex grid: 14 vertices, plus 2 interior on x = 2 */
    CHECK(nfused == 16);
    CHECK(s.num_reduced == 2 * g.nv - nfused);
    for (int v = 0; v < g.nv; v++) {
        if (s.fused[v]) CHECK(s.reduced[0][v] == s.reduced[1][v]);
        else CHECK(s.reduced[0][v] != s.reduced[1][v]);
    }
    /* every reduced vertex is used */
    int *used = calloc((size_t)s.num_reduced, sizeof(int));
    for (int v = 0; v < g.nv; v++) { used[s.reduced[0][v]]++; used[s.reduced[1][v]]++; }
    for (int r = 0; r < s.num_reduced; r++) CHECK(used[r] >= 1);
    free(used);
    /* walls: triangles with three fused vertices exist only along the boundary corners here */
    int walls = 0;
    for (int t = 0; t < g.nt; t++) walls += s.wall[t];
    CHECK(walls >= 1);
    CHECK_NEAR(s.total_area, 12, 1e-12);
    infl__sim_sheet_free(ctx, &s);
    /* bad input: clockwise triangle, out-of-range index */
    int32_t tmp = g.tris[1];
    g.tris[1] = g.tris[2];
    g.tris[2] = tmp;
    CHECK_STATUS(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, g.fused, &s), INFL_ERR_INVALID_ARGUMENT);
    g.tris[2] = g.tris[1];
    g.tris[1] = tmp;
    g.tris[4] = 999;
    CHECK_STATUS(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, g.fused, &s), INFL_ERR_INVALID_ARGUMENT);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

/* diamond (|x| + |y| <= 1) with its centre lifted to +1 (top) and -1 (bottom): a regular
   octahedron of volume 4/3; graph surfaces: V = sum A_T (mean z_top - mean z_bottom). */
static void test_volume_known_shapes(void) {
    infl_ctx *ctx = test_se_ctx();
    REQUIRE(ctx);
    double xyz[15] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0 };
    int32_t tris[12] = { 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1 };
    infl__sim_sheet s;
    REQUIRE(infl__sim_sheet_create(ctx, 5, xyz, 4, tris, NULL, &s) == INFL_OK);
    CHECK(s.num_reduced == 6);
    double top[15], bot[15];
    memcpy(top, xyz, sizeof top);
    memcpy(bot, xyz, sizeof bot);
    top[2] = 1;
    bot[2] = -1;
    double x[18];
    infl__sim_sheet_gather(&s, top, bot, x);
    CHECK_NEAR(infl__sim_volume(&s, x), 4.0 / 3.0, 1e-15);
    /* translated and rotated: the same volume (closed surface) */
    double ca = cos(0.7), sa = sin(0.7);
    for (int i = 0; i < 6; i++) {
        double px = x[3 * i], py = x[3 * i + 1], pz = x[3 * i + 2];
        x[3 * i] = ca * px - sa * pz + 3;
        x[3 * i + 1] = py - 2;
        x[3 * i + 2] = sa * px + ca * pz + 5;
    }
    CHECK_NEAR(infl__sim_volume(&s, x), 4.0 / 3.0, 1e-14);
    infl__sim_sheet_free(ctx, &s);

    test_grid g = test_grid_make(-1, -1, 2, 2, 8, 8);
    REQUIRE(infl__sim_sheet_create(ctx, g.nv, g.xyz, g.nt, g.tris, NULL, &s) == INFL_OK);
    double *tp = malloc(sizeof(double) * 3 * g.nv), *bp = malloc(sizeof(double) * 3 * g.nv);
    double *xv = malloc(sizeof(double) * 3 * s.num_reduced);
    for (int v = 0; v < g.nv; v++) {
        double X = g.xyz[3 * v], Y = g.xyz[3 * v + 1];
        double f = s.fused[v] ? 0 : (1 - X * X) * (1 - Y * Y) * (1 + 0.3 * X);
        double h = s.fused[v] ? 0 : 0.5 * (1 - X * X) * (1 - Y * Y);
        tp[3 * v] = X; tp[3 * v + 1] = Y; tp[3 * v + 2] = f;
        bp[3 * v] = X; bp[3 * v + 1] = Y; bp[3 * v + 2] = -h;
    }
    infl__sim_sheet_gather(&s, tp, bp, xv);
    double expect = 0;
    for (int t = 0; t < g.nt; t++) {
        double mean = 0;
        for (int a = 0; a < 3; a++) {
            int v = g.tris[3 * t + a];
            mean += (tp[3 * v + 2] - bp[3 * v + 2]) / 3;
        }
        expect += s.area[t] * mean;
    }
    CHECK_NEAR(infl__sim_volume(&s, xv), expect, 1e-14);
    CHECK(expect > 0.5);
    free(tp); free(bp); free(xv);
    infl__sim_sheet_free(ctx, &s);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static void test_tet_volume_fd(void) {
    double x[9] = { 0.3, -0.2, 0.5, 1.1, 0.4, -0.3, -0.2, 0.9, 0.7 }, g[9], h[81];
    infl__sim_tet_volume(x, g, h);
    double eps = 1e-6;
    for (int i = 0; i < 9; i++) {
        double xp[9], xm[9], gp[9], gm[9];
        memcpy(xp, x, sizeof xp); memcpy(xm, x, sizeof xm);
        xp[i] += eps; xm[i] -= eps;
        double vp = infl__sim_tet_volume(xp, gp, NULL), vm = infl__sim_tet_volume(xm, gm, NULL);
        CHECK_NEAR((vp - vm) / (2 * eps), g[i], 1e-9);
        for (int j = 0; j < 9; j++) CHECK_NEAR((gp[j] - gm[j]) / (2 * eps), h[9 * j + i], 1e-9);
    }
}

/* A bumped grid sheet with an interior fused strip (wall triangles), pressure and weight. */
typedef struct test_se_problem {
    infl_ctx *ctx;
    test_grid g;
    infl__sim_sheet s;
    infl__sim_energy e;
    double *x;
} test_se_problem;

static int test_se_setup(test_se_problem *p, double pressure, const double gravity[3], uint64_t seed) {
    memset(p, 0, sizeof *p);
    p->ctx = test_se_ctx();
    if (!p->ctx) return 0;
    p->g = test_grid_make(0, 0, 6, 4, 6, 4);
    for (int v = 0; v < p->g.nv; v++)
        if (p->g.xyz[3 * v] >= 2.9 && p->g.xyz[3 * v] <= 4.1) p->g.fused[v] = 1; /* strip x in [3,4] */
    if (infl__sim_sheet_create(p->ctx, p->g.nv, p->g.xyz, p->g.nt, p->g.tris, p->g.fused, &p->s) != INFL_OK) return 0;
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.pressure = pressure;
    for (int c = 0; c < 3; c++) par.gravity[c] = gravity[c];
    if (infl__sim_energy_init(p->ctx, &p->e, &p->s, &par, NULL) != INFL_OK) return 0;
    int64_t n = 3 * (int64_t)p->s.num_reduced;
    p->x = calloc((size_t)n, sizeof(double));
    if (infl__sim_initial_bump(p->ctx, &p->s, 0.7, 0, p->x, NULL) != INFL_OK) return 0;
    infl__rng rng;
    infl__rng_seed(&rng, seed);
    /* random in-plane squeeze / stretch so that all three states occur */
    for (int64_t i = 0; i < n; i++) p->x[i] *= 1 + 0.15 * (infl__rng_uniform(&rng) - 0.5) * (i % 3 == 2 ? 1 : 0.5);
    return 1;
}

static void test_se_teardown(test_se_problem *p) {
    free(p->x);
    infl__sim_energy_free(&p->e);
    infl__sim_sheet_free(p->ctx, &p->s);
    test_grid_free(&p->g);
    infl_ctx_destroy(p->ctx);
}

static void test_assembled_gradient_hessian_fd(void) {
    double grav[3] = { 0.001, -0.002, -0.01 };
    test_se_problem p;
    REQUIRE(test_se_setup(&p, 0.05, grav, 7));
    int64_t n = 3 * (int64_t)p.s.num_reduced;
    double *g = calloc((size_t)n, sizeof(double)), *gp = calloc((size_t)n, sizeof(double));
    double *gm = calloc((size_t)n, sizeof(double)), *xp = calloc((size_t)n, sizeof(double));
    double *dir = calloc((size_t)n, sizeof(double)), *hv = calloc((size_t)n, sizeof(double));
    /* target springs (fit_weight) on the fused vertices, anchors off the current positions */
    double *coef = calloc((size_t)p.s.num_reduced, sizeof(double)), *anchor = calloc((size_t)n, sizeof(double));
    double *targets = calloc(3 * (size_t)p.g.nv, sizeof(double));
    for (int v = 0; v < p.g.nv; v++)
        for (int c = 0; c < 3; c++) targets[3 * v + c] = p.g.xyz[3 * v + c] + 0.3 * sin(1.3 * v + c);
    infl__sim_fit_springs(&p.s, 2.0, targets, coef, anchor);
    int springs = 0;
    for (int32_t r = 0; r < p.s.num_reduced; r++) springs += coef[r] > 0;
    CHECK(springs > 0);
    p.e.fit_coef = coef;
    p.e.fit_target = anchor;
    infl__sim_energy_eval(&p.e, p.x, g);
    CHECK(p.e.fit_energy > 0);
    int states[3] = { 0, 0, 0 };
    for (int64_t el = 0; el < p.e.num_elements; el++) states[p.e.elem_state[el]]++;
    CHECK_MSG(states[0] > 0 && states[1] > 0 && states[2] > 0, "states %d %d %d", states[0], states[1], states[2]);
    double h = 1e-6, gmax = 0;
    for (int64_t i = 0; i < n; i++) gmax = fmax(gmax, fabs(g[i]));
    for (int64_t i = 0; i < n; i++) {
        memcpy(xp, p.x, sizeof(double) * (size_t)n);
        xp[i] += h;
        double ep = infl__sim_energy_eval(&p.e, xp, NULL);
        xp[i] -= 2 * h;
        double em = infl__sim_energy_eval(&p.e, xp, NULL);
        CHECK_NEAR((ep - em) / (2 * h), g[i], 1e-6 * (1 + gmax));
    }
    /* Hessian times random directions vs central difference of the gradient */
    REQUIRE(infl__sim_energy_hessian(&p.e, p.x) == INFL_OK);
    infl__rng rng;
    infl__rng_seed(&rng, 3);
    for (int rep = 0; rep < 3; rep++) {
        for (int64_t i = 0; i < n; i++) dir[i] = infl__rng_uniform(&rng) - 0.5;
        infl_sparse_matvec(&p.e.hessian, dir, hv);
        for (int64_t i = 0; i < n; i++) xp[i] = p.x[i] + h * dir[i];
        infl__sim_energy_eval(&p.e, xp, gp);
        for (int64_t i = 0; i < n; i++) xp[i] = p.x[i] - h * dir[i];
        infl__sim_energy_eval(&p.e, xp, gm);
        double hmax = 0;
        for (int64_t i = 0; i < n; i++) hmax = fmax(hmax, fabs(hv[i]));
        for (int64_t i = 0; i < n; i++) CHECK_NEAR((gp[i] - gm[i]) / (2 * h), hv[i], 1e-6 * (1 + hmax));
    }
    free(g); free(gp); free(gm); free(xp); free(dir); free(hv);
    free(coef); free(anchor); free(targets);
    test_se_teardown(&p);
}

static void test_assembled_rigid_invariance(void) {
    double nograv[3] = { 0, 0, 0 };
    test_se_problem p;
    REQUIRE(test_se_setup(&p, 0.05, nograv, 9));
    int64_t n = 3 * (int64_t)p.s.num_reduced;
    double *y = calloc((size_t)n, sizeof(double)), *g = calloc((size_t)n, sizeof(double));
    double e0 = infl__sim_energy_eval(&p.e, p.x, g);
    double v0 = p.e.volume;
    /* net force and torque of the total potential's gradient vanish (closed surface) */
    double f[3] = { 0, 0, 0 }, m[3] = { 0, 0, 0 }, gs = 0;
    for (int64_t i = 0; i < n / 3; i++) {
        const double *q = g + 3 * i, *r = p.x + 3 * i;
        for (int c = 0; c < 3; c++) { f[c] += q[c]; gs = fmax(gs, fabs(q[c])); }
        m[0] += r[1] * q[2] - r[2] * q[1];
        m[1] += r[2] * q[0] - r[0] * q[2];
        m[2] += r[0] * q[1] - r[1] * q[0];
    }
    for (int c = 0; c < 3; c++) { CHECK_NEAR(f[c], 0, 1e-12 * (1 + gs)); CHECK_NEAR(m[c], 0, 1e-11 * (1 + gs)); }
    double a = 0.9, b = -0.4;
    for (int64_t i = 0; i < n / 3; i++) {
        double px = p.x[3 * i], py = p.x[3 * i + 1], pz = p.x[3 * i + 2];
        double qx = cos(a) * px - sin(a) * py, qy = sin(a) * px + cos(a) * py;
        y[3 * i] = cos(b) * qx + sin(b) * pz + 10;
        y[3 * i + 1] = qy - 7;
        y[3 * i + 2] = -sin(b) * qx + cos(b) * pz + 3;
    }
    double e1 = infl__sim_energy_eval(&p.e, y, NULL);
    CHECK_NEAR(e1, e0, 1e-12 * (1 + fabs(e0)));
    CHECK_NEAR(p.e.volume, v0, 1e-12 * (1 + fabs(v0)));
    free(y); free(g);
    test_se_teardown(&p);
}

static const infl_test TESTS[] = {
    TEST(test_variable_map),
    TEST(test_volume_known_shapes),
    TEST(test_tet_volume_fd),
    TEST(test_assembled_gradient_hessian_fd),
    TEST(test_assembled_rigid_invariance),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
