/* tests of the stiffness analysis: C^s against finite differences of the relaxed
   energy E*(S), k_b from q against direct evaluation at other angles and against
   finite differences of E*(kappa), mirrored cells (s3 = 0, odd q vanish), shifted
   cell windows, strips, tubes anisotropy; the sheet-exchange blocks against the full u block;
   the stability analysis (eigenpair and FD curvature of the unstable mode) and the escape from
   the unstable planar state of the benchmark cosine cell (mirror oracle).
   Structured meshes (tests/homog), and the cosine family cell at h/25. */
#include "../harness.h"
#include "homog/homog.h"
#include "homog_test_mesh.h"
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* grid over [-h, h]^2 with fused vertices where fused_fn(i, j) */
typedef int (*fused_fn)(int i, int j, int n);
static void grid_mesh(infl_ctx *ctx, infl_cell_mesh *m, int n, fused_fn fn) {
    int i, j;
    homog_test_grid(ctx, m, -5, -5, 10, 10, n, n, NULL);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) m->fused[j * (n + 1) + i] = (uint8_t)fn(((i % n) + n) % n, ((j % n) + n) % n, n);
}
/* pillows: fused lines x = +-h/2 and y = +-h/2 (shifted by sx, sy grid steps) */
static int g_sx = 0, g_sy = 0;
static int pillows(int i, int j, int n) {
    int a = ((i - g_sx) % n + n) % n, b = ((j - g_sy) % n + n) % n;
    return a == n / 4 || a == 3 * n / 4 || b == n / 4 || b == 3 * n / 4;
}
/* diagonal channels plus one column: no mirror symmetry */
static int diagonal(int i, int j, int n) {
    i = ((i - g_sx) % n + n) % n;
    j = ((j - g_sy) % n + n) % n;
    return ((i - j) % (n / 2) + n) % (n / 2) == 0 || i == n / 8;
}

typedef struct cellrun {
    infl_ctx *ctx;
    infl_cell_mesh mesh;
    infl__homog_cell cell;
    double *x;
} cellrun;

/* planar equilibrium of a grid cell at Pi */
static void cell_solve(cellrun *r, int n, fused_fn fn, double pi_) {
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    CHECK_OK(infl_ctx_create(&r->ctx, NULL));
    grid_mesh(r->ctx, &r->mesh, n, fn);
    CHECK_OK(infl__homog_cell_init(r->ctx, &r->cell, &r->mesh, 5.0, 6 * pi_));
    r->x = calloc((size_t)r->cell.nvars, sizeof(double));
    CHECK_OK(infl__homog_cell_start_inflated(r->ctx, &r->cell, r->x, 0.5));
    memset(&so, 0, sizeof so);
    so.fixed_macro[INFL__HOMOG_KAPPA] = so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
    so.grad_tol = 1e-11;
    so.max_iterations = 300;
    CHECK_OK(infl__homog_solve(r->ctx, &r->cell, r->x, &so, &si));
    CHECK(si.converged);
}
static void cell_free(cellrun *r) {
    free(r->x);
    infl__homog_cell_free(r->ctx, &r->cell);
    infl_cell_mesh_free(r->ctx, &r->mesh);
    infl_ctx_destroy(r->ctx);
}

/* relaxed energy with the macro variables in mask held at the values of xm */
static double relaxed(cellrun *r, const double *xm, const uint8_t mask[5]) {
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    double *x = malloc(sizeof(double) * r->cell.nvars), e;
    memcpy(x, xm, sizeof(double) * r->cell.nvars);
    memset(&so, 0, sizeof so);
    memcpy(so.fixed_macro, mask, 5);
    so.grad_tol = 1e-12;
    so.max_iterations = 100;
    CHECK_OK(infl__homog_solve(r->ctx, &r->cell, x, &so, &si));
    e = infl__homog_cell_energy(&r->cell, x, NULL, NULL);
    free(x);
    return e;
}

static void test_stretch_tensor_vs_fd(void) {
    cellrun r;
    double c[9], det, dlt = 1e-4, *xp;
    int a, b, nu3;
    uint8_t mask[5] = {1, 1, 1, 1, 1};
    cell_solve(&r, 16, diagonal, 1.0 / 15);
    nu3 = 3 * r.cell.nu;
    det = r.x[nu3] * r.x[nu3 + 1] - r.x[nu3 + 2] * r.x[nu3 + 2];
    CHECK_OK(infl__homog_stretch_tensor(r.ctx, &r.cell, r.x, 0, c));
    xp = malloc(sizeof(double) * r.cell.nvars);
    for (a = 0; a < 3; a++)
        for (b = a; b < 3; b++) {
            double e[4], fd;
            int k;
            for (k = 0; k < 4; k++) {
                memcpy(xp, r.x, sizeof(double) * r.cell.nvars);
                xp[nu3 + a] += (k & 1 ? -dlt : dlt);
                xp[nu3 + b] += (k & 2 ? -dlt : dlt);
                e[k] = relaxed(&r, xp, mask);
            }
            fd = (e[0] - e[1] - e[2] + e[3]) / (4 * dlt * dlt) / det;
            CHECK_MSG(fabs(c[3 * a + b] - fd) <= 3e-4 * (fabs(c[0]) + fabs(c[4]) + fabs(c[8])) + 1e-6, "C[%d][%d] = %.10g, fd %.10g", a, b,
                      c[3 * a + b], fd);
            CHECK_NEAR(c[3 * a + b], c[3 * b + a], 1e-10 * fabs(c[0]));
        }
    CHECK(c[0] > 0 && c[4] > 0 && c[8] > 0);
    CHECK(fabs(c[2]) > 1e-4 * c[0]); /* no mirror symmetry: shear coupling present */
    free(xp);
    cell_free(&r);
}

/* The blocks of the sheet exchange (homog_symmetry.c) against the full u block: the planar
   Newton stage from the same start reaches the same state, and at a symmetric state the
   stretching tensor and the bending samples agree (for a cell without mirror symmetry, and for
   pillows, whose hinge mechanisms need a shifted stiffness). */
static void blocks_vs_full(fused_fn fn, int n) {
    cellrun r;
    infl__homog_solve_opts so;
    infl__homog_solve_info si, si_full;
    double *xf, cb[9], cf[9], alphas[5], kbb[5], kbf[5], shift_b, shift_f;
    int i, nu3;
    CHECK_OK(infl_ctx_create(&r.ctx, NULL));
    grid_mesh(r.ctx, &r.mesh, n, fn);
    CHECK_OK(infl__homog_cell_init(r.ctx, &r.cell, &r.mesh, 5.0, 6.0 / 15));
    REQUIRE(r.cell.has_reduced);
    nu3 = 3 * r.cell.nu;
    r.x = calloc((size_t)r.cell.nvars, sizeof(double));
    xf = calloc((size_t)r.cell.nvars, sizeof(double));
    CHECK_OK(infl__homog_cell_start_inflated(r.ctx, &r.cell, r.x, 0.5));
    memcpy(xf, r.x, sizeof(double) * r.cell.nvars);
    memset(&so, 0, sizeof so);
    so.fixed_macro[INFL__HOMOG_KAPPA] = so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
    so.top_bottom_symmetric = 1;
    so.grad_tol = 1e-11;
    so.max_iterations = 300;
    CHECK_OK(infl__homog_solve(r.ctx, &r.cell, r.x, &so, &si));
    r.cell.has_reduced = 0; /* the full (penalized) system */
    CHECK_OK(infl__homog_solve(r.ctx, &r.cell, xf, &so, &si_full));
    r.cell.has_reduced = 1;
    CHECK(si.converged && si_full.converged);
    CHECK_NEAR(r.x[nu3], xf[nu3], 1e-9);
    CHECK_NEAR(r.x[nu3 + 1], xf[nu3 + 1], 1e-9);
    CHECK_NEAR(r.x[nu3 + 2], xf[nu3 + 2], 1e-9);
    CHECK(infl__homog_is_symmetric(&r.cell, r.x));
    for (i = 0; i < 5; i++) alphas[i] = i * M_PI / 5;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kbb));
    CHECK(r.cell.stiff_blocks);
    shift_b = r.cell.last_stiffness_shift;
    CHECK_OK(infl__homog_stretch_tensor(r.ctx, &r.cell, r.x, 1, cb));
    r.cell.has_reduced = 0;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kbf));
    CHECK(!r.cell.stiff_blocks);
    shift_f = r.cell.last_stiffness_shift;
    CHECK_OK(infl__homog_stretch_tensor(r.ctx, &r.cell, r.x, 1, cf));
    r.cell.has_reduced = 1;
    CHECK(shift_b == shift_f);
    for (i = 0; i < 9; i++) CHECK_NEAR(cb[i], cf[i], 1e-9 * (fabs(cf[0]) + fabs(cf[4])));
    for (i = 0; i < 5; i++) CHECK_NEAR(kbb[i], kbf[i], 1e-8 * fabs(kbf[0]) + 1e-12);
    printf("    n %d: s %.9f %.9f (full %.9f %.9f), shift %g, k_b %.8g %.8g (full %.8g %.8g), C11 %.8g (full %.8g)\n", n,
           r.x[nu3], r.x[nu3 + 1], xf[nu3], xf[nu3 + 1], shift_b, kbb[0], kbb[2], kbf[0], kbf[2], cb[0], cf[0]);
    free(xf);
    cell_free(&r);
}
static void test_symmetry_blocks_equal_full(void) {
    blocks_vs_full(diagonal, 16);
    blocks_vs_full(pillows, 16);
}

static void test_bending_q_vs_direct_and_fd(void) {
    cellrun r;
    double a5[5], kb5[5], q[5], a7[7], kb7[7], det, dlt = 2e-3, e0, ep, em, fd;
    int i, nu3;
    uint8_t mask[5] = {0, 0, 0, 1, 1};
    cell_solve(&r, 16, diagonal, 1.0 / 15);
    nu3 = 3 * r.cell.nu;
    det = r.x[nu3] * r.x[nu3 + 1] - r.x[nu3 + 2] * r.x[nu3 + 2];
    for (i = 0; i < 5; i++) a5[i] = i * M_PI / 5;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, a5, kb5));
    REQUIRE(infl__homog_fit_q(a5, kb5, q));
    CHECK(fabs(q[1]) > 1e-3 * fabs(q[0]) && fabs(q[3]) > 1e-3 * fabs(q[0])); /* not mirror symmetric */
    for (i = 0; i < 7; i++) a7[i] = 0.1 + i * M_PI / 7.3;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 7, a7, kb7));
    for (i = 0; i < 7; i++) CHECK_NEAR(infl_homog_bending_stiffness(q, a7[i]), kb7[i], 1e-9 * fabs(q[0]) + 1e-12);
    /* k_b(alpha) = d2 E* / d kappa^2 (S and u relaxed, alpha held) / det S */
    {
        double *xp = malloc(sizeof(double) * r.cell.nvars);
        memcpy(xp, r.x, sizeof(double) * r.cell.nvars);
        xp[nu3 + INFL__HOMOG_ALPHA] = a7[2];
        e0 = relaxed(&r, xp, mask);
        xp[nu3 + INFL__HOMOG_KAPPA] = dlt;
        ep = relaxed(&r, xp, mask);
        xp[nu3 + INFL__HOMOG_KAPPA] = -dlt;
        em = relaxed(&r, xp, mask);
        fd = (ep - 2 * e0 + em) / (dlt * dlt) / det;
        CHECK_MSG(fabs(fd - kb7[2]) < 1e-3 * fabs(kb7[2]), "k_b %.10g, fd of E*(kappa) %.10g", kb7[2], fd);
        free(xp);
    }
    cell_free(&r);
}

static void run_grid_api(int n, fused_fn fn, double pi_, infl_homog_result *res) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh m;
    infl_homog_opts o;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    grid_mesh(ctx, &m, n, fn);
    infl_homog_opts_defaults(&o);
    o.pi = pi_;
    CHECK_OK(infl_homogenize_mesh(ctx, &m, &o, res));
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_mirrored_cell_symmetries(void) {
    infl_homog_result r;
    g_sx = g_sy = 0;
    run_grid_api(16, pillows, 1.0 / 15, &r);
    CHECK(r.planar);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    CHECK_NEAR(r.q[1], 0.0, 1e-7 * fabs(r.q[2]));
    CHECK_NEAR(r.q[3], 0.0, 1e-7 * fabs(r.q[2]));
    CHECK_NEAR(r.Cs[2], 0.0, 1e-7 * r.Cs[0]);
    CHECK_NEAR(r.Cs[5], 0.0, 1e-7 * r.Cs[0]);
    /* square symmetric: s1 = s2, q0 = q4 */
    CHECK_NEAR(r.s[0], r.s[1], 1e-9);
}

static void test_shifted_window_changes_nothing(void) {
    infl_homog_result r0, r1;
    g_sx = g_sy = 0;
    run_grid_api(16, diagonal, 1.0 / 15, &r0);
    g_sx = 3; g_sy = 5;
    run_grid_api(16, diagonal, 1.0 / 15, &r1);
    g_sx = g_sy = 0;
    CHECK_NEAR(r1.s[0], r0.s[0], 1e-9);
    CHECK_NEAR(r1.s[1], r0.s[1], 1e-9);
    CHECK_REL(r1.Cs[0], r0.Cs[0], 1e-6);
    CHECK_REL(r1.Cs[8], r0.Cs[8], 1e-6);
    CHECK_REL(r1.q[0], r0.q[0], 1e-6);
    CHECK_REL(r1.q[2], r0.q[2], 1e-6);
    CHECK_REL(r1.q[1], r0.q[1], 1e-6);
    CHECK_REL(r1.Cs[2], r0.Cs[2], 1e-6);
    CHECK_REL(r1.volume, r0.volume, 1e-9);
    CHECK_REL(r1.energy, r0.energy, 1e-9);
}

/* strips of width f h: s_perp -> f + (2/pi)(1 - f) as Pi -> 0 */
static double g_f = 0.25;
static int g_n = 160;
static int strips(int i, int j, int n) {
    double x = -1.0 + 2.0 * i / n; /* h units */
    (void)j;
    return fabs(fabs(x) - 0.5) <= 0.5 * g_f + 1e-9;
}
static void test_strips_limit(void) {
    infl_ctx *ctx = NULL;
    infl_cell_mesh m;
    infl_homog_opts o;
    infl_homog_result r;
    double expect;
    int i, j;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    homog_test_grid(ctx, &m, -5, -5, 10, 10, g_n, 4, NULL);
    for (j = 0; j <= 4; j++)
        for (i = 0; i <= g_n; i++) m.fused[j * (g_n + 1) + i] = (uint8_t)strips(i % g_n, j, g_n);
    infl_homog_opts_defaults(&o);
    o.pi = 1e-3;
    o.compute_stiffness = 0;
    o.wall_tension_field = 0; /* the strips resist compression (with TFT there they shrink freely) */
    CHECK_OK(infl_homogenize_mesh(ctx, &m, &o, &r));
    /* first order in Pi for the channel (width (1-f) h): (2/pi)(1-f)(1 + 0.75 Pi (1-f) / pi) */
    expect = g_f + (2 / M_PI) * (1 - g_f) * (1 + 0.75 * 1e-3 * (1 - g_f) / M_PI);
    printf("    strips f = %.2f, Pi = 1e-3: s_perp %.6f, limit %.6f\n", g_f, r.s[0], expect);
    CHECK_NEAR(r.s[0], expect, 2e-4);
    CHECK_NEAR(r.s[1], 1.0, 1e-4);
    infl_cell_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static int tubes_fn(int i, int j, int n) { (void)j; return i == n / 4 || i == 3 * n / 4; }
static void test_tubes_anisotropic(void) {
    infl_homog_result r;
    run_grid_api(32, tubes_fn, 1.0 / 15, &r);
    CHECK(r.planar);
    /* bending across the tubes (alpha = 0) is a mechanism of the hinged rings; along them it is stiff */
    CHECK(r.kb_max > 1e3 * fabs(r.kb_min));
    CHECK_NEAR(infl_homog_bending_stiffness(r.q, 0.5 * M_PI), r.kb_max, 1e-9 * r.kb_max);
    CHECK(r.ks_max > 5 * r.ks_min);
    CHECK(r.Cs[4] > 5 * r.Cs[0]);
}

/* The stability analysis (homog_stability.c): at the symmetric planar equilibrium of the pillow
   grid (hinge mechanisms: the u block is indefinite) the returned mode is an eigenvector of the
   pinned u block with the returned eigenvalue, and the energy's second difference along it equals
   that eigenvalue (FD oracle of the curvature, independent of the Hessian; a step of 1e-5 h: the
   tension-field energy is only C1 where elements change state, 1e-3 h is 25% off); at the diagonal cell
   (positive definite) no mode is returned. */
static void test_unstable_mode(void) {
    cellrun r;
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    double lambda, *mode, *hv, scale = 0.0, vv = 0.0, vhv = 0.0, res = 0.0, e0, ep, em, eps = 1e-5;
    int32_t nu3, i;
    CHECK_OK(infl_ctx_create(&r.ctx, NULL));
    g_sx = g_sy = 0;
    grid_mesh(r.ctx, &r.mesh, 16, pillows);
    CHECK_OK(infl__homog_cell_init(r.ctx, &r.cell, &r.mesh, 5.0, 6.0 / 15));
    nu3 = 3 * r.cell.nu;
    r.x = calloc((size_t)r.cell.nvars, sizeof(double));
    mode = calloc((size_t)r.cell.nvars, sizeof(double));
    hv = calloc((size_t)nu3, sizeof(double));
    CHECK_OK(infl__homog_cell_start_inflated(r.ctx, &r.cell, r.x, 0.5));
    memset(&so, 0, sizeof so);
    so.fixed_macro[INFL__HOMOG_KAPPA] = so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
    so.top_bottom_symmetric = 1;
    so.grad_tol = 1e-11;
    so.max_iterations = 300;
    CHECK_OK(infl__homog_solve(r.ctx, &r.cell, r.x, &so, &si));
    CHECK(si.converged);
    CHECK_OK(infl__homog_unstable_mode(r.ctx, &r.cell, r.x, &lambda, mode));
    CHECK(lambda < -1e-7);
    /* the u block (pinned) is left assembled at x */
    for (i = 0; i < nu3; i++) scale += fabs(r.cell.huu.values[r.cell.huu.col_ptr[i]]);
    scale /= nu3;
    infl_sparse_matvec(&r.cell.huu, mode, hv);
    for (i = 0; i < nu3; i++) { vv += mode[i] * mode[i]; vhv += mode[i] * hv[i]; }
    for (i = 0; i < nu3; i++) res += (hv[i] - lambda * scale * mode[i]) * (hv[i] - lambda * scale * mode[i]);
    CHECK_MSG(sqrt(res / vv) < 1e-3 * fabs(lambda) * scale, "eigen residual %g, lambda %g", sqrt(res / vv), lambda * scale);
    CHECK_REL(vhv / vv, lambda * scale, 1e-6);
    e0 = infl__homog_cell_energy(&r.cell, r.x, NULL, NULL);
    for (i = 0; i < nu3; i++) r.x[i] += eps * mode[i];
    ep = infl__homog_cell_energy(&r.cell, r.x, NULL, NULL);
    for (i = 0; i < nu3; i++) r.x[i] -= 2 * eps * mode[i];
    em = infl__homog_cell_energy(&r.cell, r.x, NULL, NULL);
    for (i = 0; i < nu3; i++) r.x[i] += eps * mode[i];
    printf("    pillows: lowest eigenvalue %.6g mean|diag|, second difference of E along it %.6g (v^T H v %.6g)\n", lambda,
           (ep + em - 2 * e0) / (eps * eps), vhv);
    CHECK_MSG(fabs((ep + em - 2 * e0) / (eps * eps) - vhv) < 1e-3 * fabs(vhv), "FD %g, v^T H v %g", (ep + em - 2 * e0) / (eps * eps), vhv);
    free(mode);
    free(hv);
    cell_free(&r);
    /* positive definite: no mode */
    cell_solve(&r, 16, diagonal, 1.0 / 15);
    mode = calloc((size_t)r.cell.nvars, sizeof(double));
    CHECK_OK(infl__homog_unstable_mode(r.ctx, &r.cell, r.x, &lambda, mode));
    CHECK(lambda == 0.0);
    for (i = 0; i < 3 * r.cell.nu; i++) CHECK(mode[i] == 0.0);
    free(mode);
    cell_free(&r);
}

/* The shifted stiffness does not depend on the gauge: at the pillow grid's saddle (shifted u block)
   the bending samples and the stretching tensor with the pin on another node (full u block) equal
   those with the original pin, to 1e-9 relative (the shift acts modulo translations); with the
   shift on the pinned unknowns (before) they differ by 3e-5. */
static void test_shifted_stiffness_gauge_invariant(void) {
    cellrun r;
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    double alphas[5], kb0[5], kb1[5], c0[9], c1[9];
    int32_t i, pin0, other = -1;
    CHECK_OK(infl_ctx_create(&r.ctx, NULL));
    g_sx = g_sy = 0;
    grid_mesh(r.ctx, &r.mesh, 16, pillows);
    CHECK_OK(infl__homog_cell_init(r.ctx, &r.cell, &r.mesh, 5.0, 6.0 / 15));
    r.x = calloc((size_t)r.cell.nvars, sizeof(double));
    CHECK_OK(infl__homog_cell_start_inflated(r.ctx, &r.cell, r.x, 0.5));
    memset(&so, 0, sizeof so);
    so.fixed_macro[INFL__HOMOG_KAPPA] = so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
    so.top_bottom_symmetric = 1;
    so.grad_tol = 1e-11;
    so.max_iterations = 300;
    CHECK_OK(infl__homog_solve(r.ctx, &r.cell, r.x, &so, &si));
    for (i = 0; i < 5; i++) alphas[i] = 0.3 + i * M_PI / 5;
    r.cell.has_reduced = 0;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kb0));
    CHECK(r.cell.last_stiffness_shift > 0);
    CHECK_OK(infl__homog_stretch_tensor(r.ctx, &r.cell, r.x, 1, c0));
    pin0 = r.cell.pin_node;
    /* another node: the top node of the last air vertex */
    for (i = r.cell.nv - 1; i >= 0 && other < 0; i--)
        if (!r.cell.fused[i]) other = r.cell.node_of[i];
    REQUIRE(other >= 0 && other != pin0);
    r.cell.pin_node = other;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kb1));
    CHECK_OK(infl__homog_stretch_tensor(r.ctx, &r.cell, r.x, 1, c1));
    printf("    pillows, shift %g: k_b(0.3) pin %d: %.12g, pin %d: %.12g\n", r.cell.last_stiffness_shift, (int)pin0, kb0[0],
           (int)other, kb1[0]);
    for (i = 0; i < 5; i++) CHECK_NEAR(kb1[i], kb0[i], 1e-9 * fabs(kb0[2]));
    for (i = 0; i < 9; i++) CHECK_NEAR(c1[i], c0[i], 1e-9 * (fabs(c0[0]) + fabs(c0[4])));
    /* the shift on the pinned unknowns (before): it depends on the pin */
    r.cell.shift_modulo_translations = 0;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kb1));
    r.cell.pin_node = pin0;
    CHECK_OK(infl__homog_bending_samples(r.ctx, &r.cell, r.x, 5, alphas, kb0));
    printf("    shift on the pinned unknowns: k_b(0.3) pin %d: %.12g, pin %d: %.12g\n", (int)pin0, kb0[0], (int)other, kb1[0]);
    CHECK(fabs(kb1[0] - kb0[0]) > 1e-6 * fabs(kb0[0]));
    r.cell.shift_modulo_translations = 1;
    r.cell.has_reduced = 1;
    cell_free(&r);
}

/* The benchmark cosine cell (A = 0.1837, h/25, the reference's demo sample): its planar equilibrium
   restricted to states symmetric under the exchange of the sheets is a saddle (a u block eigenvalue
   of -2.3e-5 mean|diag|); kept (stable_equilibrium = 0, the old behaviour) its stiffness needs a shift
   and breaks the mirror oracle (odd q -0.06 and -0.36 N mm against q0 = 2.89). Left along the mode to the stable
   planar equilibrium nearby (lower energy, positive definite u block, no shift), the mirror oracle
   holds: s3 = 0, q1 = q3 = 0, C13 = C23 = 0 (doc/homogenization.md). */
static void test_mirrored_cosine_benchmark_cell(void) {
    const infl_pattern_family *f = infl_pattern_family_find("cosine");
    double a = 0.18367346938775508;
    infl_ctx *ctx = NULL;
    infl_homog_opts o;
    infl_homog_result r, r0;
    REQUIRE(f != NULL);
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    infl_homog_opts_defaults(&o);
    CHECK(o.stable_equilibrium == 1);
    CHECK_OK(infl_homogenize_cell(ctx, f, &a, &o, &r));
    o.stable_equilibrium = 0;
    CHECK_OK(infl_homogenize_cell(ctx, f, &a, &o, &r0));
    printf("    cosine A = %.4f h/25: kept saddle: shifted %d, q = %.4f %.3g %.4f %.3g %.4f; stable (escaped %d, lowest eigenvalue "
           "%.3g): shifted %d, q = %.4f %.3g %.4f %.3g %.4f, energy %.10g -> %.10g N/mm\n",
           a, (int)r0.shifted, r0.q[0], r0.q[1], r0.q[2], r0.q[3], r0.q[4], (int)r.escaped, r.min_eigenvalue, (int)r.shifted,
           r.q[0], r.q[1], r.q[2], r.q[3], r.q[4], r0.energy, r.energy);
    CHECK(r.planar && r0.planar);
    /* the old behaviour: the saddle kept, its stiffness shifted in the gauge of the pinned node, breaks
       the oracle (a test that can fail) */
    CHECK(r0.shifted && r0.escaped == 0);
    CHECK(fabs(r0.q[3]) > 1e-2 * r0.kb_max);
    /* the escape: a lower, stable state; the mirror oracle */
    CHECK(r.escaped >= 1 && !r.shifted);
    CHECK(r.min_eigenvalue < -1e-6);
    CHECK(r.energy < r0.energy);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    CHECK_NEAR(r.q[1], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.q[3], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.Cs[2], 0.0, 1e-7 * r.ks_max);
    CHECK_NEAR(r.Cs[5], 0.0, 1e-7 * r.ks_max);
    CHECK(r.s[0] < r.s[1]);
    /* the stable state is near the saddle (a symmetry-breaking branch) */
    CHECK_NEAR(r.s[0], r0.s[0], 1e-3);
    CHECK_NEAR(r.s[1], r0.s[1], 1e-3);
    infl_ctx_destroy(ctx);
}

/* A small negative eigenvalue matters: cosine A = 0.3 at h/16 (u block eigenvalue -6.3e-7 mean|diag|,
   in the antisymmetric block with the kappa column). Kept, the shifted saddle's k_b is negative
   (down to -0.18 N mm), the §6.3 restarts return to the planar state and the solve fails; escaped,
   the stable state nearby has k_b > 0 everywhere and the mirror oracle holds. */
static void test_cosine_spurious_buckling(void) {
    const infl_pattern_family *f = infl_pattern_family_find("cosine");
    double a = 0.3;
    infl_ctx *ctx = NULL;
    infl_homog_opts o;
    infl_homog_result r;
    REQUIRE(f != NULL);
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    infl_homog_opts_defaults(&o);
    o.resolution = 1.0 / 16;
    CHECK_OK(infl_homogenize_cell(ctx, f, &a, &o, &r));
    printf("    cosine A = 0.3 h/16: escaped %d (lowest eigenvalue %.3g), k_b in [%.4f, %.4f] N mm, q1 %.2g, q3 %.2g\n",
           (int)r.escaped, r.min_eigenvalue, r.kb_min, r.kb_max, r.q[1], r.q[3]);
    CHECK(r.planar && r.escaped >= 1 && !r.shifted && !r.restarted);
    CHECK(r.min_eigenvalue < 0 && r.min_eigenvalue > -3e-6);
    CHECK(r.kb_min > 0);
    CHECK_NEAR(r.q[1], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.q[3], 0.0, 1e-7 * r.kb_max);
    CHECK_NEAR(r.s3, 0.0, 1e-9);
    o.stable_equilibrium = 0;
    CHECK_STATUS(infl_homogenize_cell(ctx, f, &a, &o, &r), INFL_ERR_NOT_CONVERGED);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_stretch_tensor_vs_fd),
    TEST(test_symmetry_blocks_equal_full),
    TEST(test_bending_q_vs_direct_and_fd),
    TEST(test_mirrored_cell_symmetries),
    TEST(test_shifted_window_changes_nothing),
    TEST(test_strips_limit),
    TEST(test_tubes_anisotropic),
    TEST(test_unstable_mode),
    TEST(test_shifted_stiffness_gauge_invariant),
    TEST(test_mirrored_cosine_benchmark_cell),
    TEST(test_cosine_spurious_buckling),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
