/* Straight channels (DESIGN §7): parallel fusing lines spaced w inflate to circular
   tubes; in the middle of a long sheet spacing and height -> (2/pi) w as
   Pi = p w / (E t) -> 0; at finite pressure the exact relations
     (l1 - l1^-3 l2^-2) / l2 = 3 Pi l1 / pi,  (l2 - l1^-2 l2^-3) / l1 = 3 Pi l1 / (2 pi),
   s_perp = 2 l1 / pi hold, with the first-order form s = (2/pi)(1 + 0.75 Pi / pi); the
   discretization error falls at second order; fused strips of width fraction f
   contract to f + (2/pi)(1 - f). The sheets run with planar_fused (mirror-symmetric
   solution; long fusing lines otherwise fold freely). */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

#define TEST_CH_W 10.0
static const double TEST_CH_ET = 300 * 0.075;

/* exact tube stretches for Pi (2x2 Newton on the relations above) */
static void test_ch_exact(double pi_, double *l1, double *l2) {
    double a = 1, b = 1;
    for (int it = 0; it < 100; it++) {
        double f1 = (a - pow(a, -3) * pow(b, -2)) / b - 3 * pi_ * a / M_PI;
        double f2 = (b - pow(a, -2) * pow(b, -3)) / a - 3 * pi_ * a / (2 * M_PI);
        double h = 1e-7;
        double f1a = ((a + h - pow(a + h, -3) * pow(b, -2)) / b - 3 * pi_ * (a + h) / M_PI - f1) / h;
        double f1b = ((a - pow(a, -3) * pow(b + h, -2)) / (b + h) - 3 * pi_ * a / M_PI - f1) / h;
        double f2a = ((b - pow(a + h, -2) * pow(b, -3)) / (a + h) - 3 * pi_ * (a + h) / (2 * M_PI) - f2) / h;
        double f2b = ((b + h - pow(a, -2) * pow(b + h, -3)) / a - 3 * pi_ * a / (2 * M_PI) - f2) / h;
        double det = f1a * f2b - f1b * f2a;
        double da = (f1 * f2b - f1b * f2) / det, db = (f1a * f2 - f2a * f1) / det;
        a -= da;
        b -= db;
        if (fabs(da) + fabs(db) < 1e-15) break;
    }
    *l1 = a;
    *l2 = b;
}

typedef struct test_ch_run {
    double spacing, height, gradient_rel;
    int converged, iterations, finite;
} test_ch_run;

static double test_ch_dist(const double *a, const double *b) {
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* two channels of flat width w (plus fused strips of width f w centred on the lines),
   length len * w, per cells across one period; measure at mid-length. */
static test_ch_run test_ch_simulate(int per, int per_y, double len, double pressure_kpa, double f, int wall_tft) {
    test_ch_run out;
    memset(&out, 0, sizeof out);
    int nch = 2, nx = nch * per, ny = (int)(len * per_y);
    test_grid g = test_grid_make_pattern(0, 0, nch * TEST_CH_W, len * TEST_CH_W, nx, ny, 0);
    double *fv = calloc((size_t)g.nv, sizeof(double));
    int strip_cells = (int)lround(f * per / 2); /* half-strip cells on each side of a line */
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            int k = i % per, dist = k < per - k ? k : per - k;
            if (dist <= strip_cells) fv[j * (nx + 1) + i] = 1;
        }
    infl_mesh_attribute at;
    infl_mesh m = test_grid_mesh(&g, fv, &at);
    infl_ctx *ctx = NULL;
    infl_ctx_create(&ctx, NULL);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = pressure_kpa;
    o.planar_fused = 1;
    o.wall_tension_field = wall_tft;
    o.max_iter = 400;
    infl_sim_result r;
    infl_status st = infl_sheet_simulate(ctx, &m, &o, &r);
    if (st != INFL_OK) fprintf(stderr, "    simulate: %s: %s\n", infl_status_string(st), infl_ctx_message(ctx));
    if (r.top) {
        int jm = ny / 2;
        int v0 = jm * (nx + 1), v1 = v0 + per, v2 = v0 + 2 * per;
        out.spacing = 0.5 * (test_ch_dist(r.top + 3 * v0, r.top + 3 * v1) + test_ch_dist(r.top + 3 * v1, r.top + 3 * v2)) / TEST_CH_W;
        int vm = v0 + per / 2;
        out.height = test_ch_dist(r.top + 3 * vm, r.bottom + 3 * vm) / TEST_CH_W;
        out.converged = r.converged;
        out.iterations = r.iterations;
        out.gradient_rel = r.gradient_rel;
        out.finite = 1;
        for (int i = 0; i < 3 * g.nv; i++)
            if (!isfinite(r.top[i]) || !isfinite(r.bottom[i])) out.finite = 0;
        infl_sim_result_free(ctx, &r);
    }
    free(fv);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
    return out;
}

static void test_exact_relations_reference(void) {
    /* DESIGN §7: Pi = 0.0667 gives s_perp = 0.647119, s_par = 1.000180 */
    double l1, l2;
    test_ch_exact(0.0667, &l1, &l2);
    CHECK_NEAR(2 * l1 / M_PI, 0.647119, 1e-5);
    CHECK_NEAR(l2, 1.000180, 2e-6);
    /* first-order expansion agrees to O(Pi^2) */
    test_ch_exact(0.001, &l1, &l2);
    CHECK_NEAR(2 * l1 / M_PI, 2 / M_PI * (1 + 0.75 * 0.001 / M_PI), 1e-6);
}

static void test_channels_low_pressure_limit(void) {
    double p = 2.0; /* kPa: Pi = 8.9e-4 */
    double pi_ = p * 1e-3 * TEST_CH_W / TEST_CH_ET;
    test_ch_run r = test_ch_simulate(12, 4, 12, p, 0, 1);
    REQUIRE(r.finite);
    CHECK_MSG(r.converged && r.gradient_rel <= 1e-9, "converged %d, gradient %.3g after %d iterations",
              r.converged, r.gradient_rel, r.iterations);
    double limit = 2 / M_PI;
    printf("    low pressure Pi %.2e: spacing %.6f height %.6f (2/pi = %.6f), %d iterations\n", pi_, r.spacing,
           r.height, limit, r.iterations);
    /* within the O(h^2) polygon error of 12 segments per half circle (+0.3%) and O(Pi) */
    CHECK_NEAR(r.spacing, limit, 0.006 * limit);
    CHECK_NEAR(r.height, limit, 0.006 * limit);
}

static void test_channels_finite_pressure_second_order(void) {
    double p = 100.0; /* kPa: Pi = 0.0444 */
    double pi_ = p * 1e-3 * TEST_CH_W / TEST_CH_ET, l1, l2;
    test_ch_exact(pi_, &l1, &l2);
    double exact = 2 * l1 / M_PI, first = 2 / M_PI * (1 + 0.75 * pi_ / M_PI);
    int res[3] = { 4, 8, 16 };
    double err[3];
    for (int k = 0; k < 3; k++) {
        test_ch_run r = test_ch_simulate(res[k], 4, 12, p, 0, 1);
        REQUIRE(r.finite);
        CHECK_MSG(r.converged && r.gradient_rel <= 1e-9, "n=%d: converged %d, gradient %.3g after %d iterations",
                  res[k], r.converged, r.gradient_rel, r.iterations);
        err[k] = r.spacing - exact;
        printf("    Pi %.4f n %2d: spacing %.6f height %.6f exact %.6f first-order %.6f error %.2e (%d it)\n", pi_,
               res[k], r.spacing, r.height, exact, first, err[k], r.iterations);
    }
    /* second order: the error falls by ~4 per halving of h */
    CHECK_MSG(fabs(err[0]) > 3 * fabs(err[1]) && fabs(err[1]) > 3 * fabs(err[2]), "errors %.3g %.3g %.3g", err[0],
              err[1], err[2]);
    /* Richardson extrapolation meets the exact relation and the first-order formula */
    double extrapolated = exact + err[2] + (err[2] - err[1]) / 3;
    CHECK_NEAR(extrapolated, exact, 5e-4);
    CHECK_NEAR(extrapolated, first, 2e-3);
}

/* the strips are plain neo-Hookean (wall_tension_field = 0): with the relaxation they would
   carry no compression and shrink freely (the contraction is then only bounded above) */
static void test_fused_strips_contraction(void) {
    double p = 20.0, f = 0.25; /* Pi = 0.0089: first-order tube correction +0.2% */
    double pi_ = p * 1e-3 * TEST_CH_W * (1 - f) / TEST_CH_ET;
    test_ch_run r = test_ch_simulate(8, 4, 12, p, f, 0);
    REQUIRE(r.finite);
    CHECK_MSG(r.converged && r.gradient_rel <= 1e-9, "converged %d gradient %.3g", r.converged, r.gradient_rel);
    double expect = f + (2 / M_PI) * (1 - f) * (1 + 0.75 * pi_ / M_PI);
    printf("    strips f = %.2f: contraction %.6f expected %.6f (%d iterations)\n", f, r.spacing, expect, r.iterations);
    CHECK_NEAR(r.spacing, expect, 0.006 * expect);
}

/* Load continuation: 19 fusing lines 10 mm apart on a 200 x 125 mm sheet (11k vertices) at
   3 kPa (Pi = 1.3e-3). From the tube start Newton stalled there (|g|/F 3.7e-2 after 200
   steps, doc/simulation.md); the rule first solves at Pi = 0.02 for the mean channel width
   (about 10 mm here) and then converges at 3 kPa. A given start is never continued. */
/* A width x height mm SVG sheet (read by the SVG parser, meshed by the sheet mesher with
   this longest edge) with fusing lines every 10 mm across it, ending 10 mm short of the
   outline so that the channels connect */
static infl_status test_ch_svg_sheet(infl_ctx *ctx, int width, int height, double max_edge, infl_mesh *m) {
    char svg[8192];
    int n = snprintf(svg, sizeof svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %d %d\">"
                     "<polygon class=\"outline\" points=\"0,0 %d,0 %d,%d 0,%d\"/>", width, height, width, width, height, height);
    for (int x = 10; x < width && n < (int)sizeof svg - 100; x += 10)
        n += snprintf(svg + n, sizeof svg - (size_t)n, "<polyline class=\"fuse\" points=\"%d,10 %d,%d\"/>", x, x,
                      height - 10);
    n += snprintf(svg + n, sizeof svg - (size_t)n, "</svg>");
    infl_curve_set cs;
    infl_status st = infl_sheet_svg_parse(ctx, svg, (size_t)n, &cs);
    if (st != INFL_OK) return st;
    infl_sheet_mesh_opts mo;
    infl_sheet_mesh_defaults(&mo);
    mo.max_edge_length = max_edge;
    st = infl_sheet_mesh(ctx, &cs, &mo, m);
    infl_curve_set_free(ctx, &cs);
    return st;
}

static void test_load_continuation_low_pressure_sheet(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_mesh m;
    REQUIRE(test_ch_svg_sheet(ctx, 200, 125, 2.4, &m) == INFL_OK);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 3;
    o.planar_fused = 1;
    o.max_iter = 150;
    infl_sim_result r;
    infl_status st = infl_sheet_simulate(ctx, &m, &o, &r);
    CHECK_MSG(st == INFL_OK, "%s", infl_ctx_message(ctx));
    if (r.top) {
        double et = 300 * 0.075, w = 0.02 * et / (r.continuation_pressure_kpa * 1e-3);
        printf("    %d vertices: continued from %.1f kPa (mean width %.2f mm, %d iterations), %d in all, gradient %.2e\n",
               (int)m.num_vertices, r.continuation_pressure_kpa, w, r.continuation_iterations, r.iterations,
               r.gradient_rel);
        CHECK(r.converged && r.gradient_rel <= 1e-9);
        CHECK_MSG(w > 8 && w < 13, "mean channel width %g mm", w);
        CHECK(r.continuation_iterations > 0 && r.continuation_iterations < r.iterations);
        /* from that equilibrium as a given start: no continuation, already converged */
        infl_sim_opts o2 = o;
        o2.start_top = r.top;
        o2.start_bottom = r.bottom;
        infl_sim_result r2;
        CHECK_OK(infl_sheet_simulate(ctx, &m, &o2, &r2));
        CHECK(r2.continuation_pressure_kpa == 0 && r2.continuation_iterations == 0 && r2.iterations <= 1);
        CHECK_REL(r2.energy, r.energy, 1e-12);
        infl_sim_result_free(ctx, &r2);
        infl_sim_result_free(ctx, &r);
    }
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* The mirror-symmetric state of a free channel sheet is a saddle of the two-sheet model: its
   gradient vanishes, so the gradient test alone accepts it (0 iterations without the
   negative-curvature option), but the sheet rolls up about the channels' axis to a lower
   potential. With the saddle check Newton leaves it along negative curvature and converges to
   a rolled state, which a re-solve then confirms as a minimum (its Hessian factors unshifted). */
static void test_free_sheet_leaves_the_mirror_saddle(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_mesh m;
    REQUIRE(test_ch_svg_sheet(ctx, 160, 100, 5, &m) == INFL_OK);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 50;
    o.planar_fused = 1;
    infl_sim_result rm, rs, rf, rc;
    CHECK_OK(infl_sheet_simulate(ctx, &m, &o, &rm));
    REQUIRE(rm.top && rm.converged);
    infl_sim_opts of = o;
    of.planar_fused = 0;
    of.start_top = rm.top;
    of.start_bottom = rm.bottom;
    of.max_iter = 600;
    of.negative_curvature = 0; /* the gradient test alone: the saddle is returned */
    CHECK_OK(infl_sheet_simulate(ctx, &m, &of, &rs));
    CHECK(rs.converged && rs.iterations == 0 && rs.saddle_escapes == 0);
    CHECK_REL(rs.energy, rm.energy, 1e-12);
    of.negative_curvature = 1;
    infl_status st = infl_sheet_simulate(ctx, &m, &of, &rf);
    CHECK_MSG(st == INFL_OK, "%s", infl_ctx_message(ctx));
    REQUIRE(rf.top);
    double zlo = INFINITY, zhi = -INFINITY;
    for (int32_t v = 0; v < m.num_vertices; v++) {
        double mid = 0.5 * (rf.top[3 * v + 2] + rf.bottom[3 * v + 2]);
        zlo = fmin(zlo, mid);
        zhi = fmax(zhi, mid);
    }
    printf("    %d vertices: mirror state %.6f N mm; left it %d time(s), %d iterations: %.6f N mm, mid-surface z span "
           "%.1f mm\n",
           (int)m.num_vertices, rm.energy, rf.saddle_escapes, rf.iterations, rf.energy, zhi - zlo);
    CHECK(rf.converged && rf.gradient_rel <= 1e-9 && rf.saddle_escapes >= 1);
    CHECK(rf.energy < rm.energy - 0.005 * fabs(rm.energy));
    CHECK_MSG(zhi - zlo > 10, "mid-surface z span %.3g mm: still flat", zhi - zlo);
    CHECK(rf.factorizations == rf.iterations + rf.failed_factorizations + rf.check_factorizations);
    /* the rolled state: a minimum */
    of.start_top = rf.top;
    of.start_bottom = rf.bottom;
    CHECK_OK(infl_sheet_simulate(ctx, &m, &of, &rc));
    CHECK(rc.converged && rc.iterations == 0 && rc.saddle_escapes == 0 && rc.check_factorizations == 1);
    infl_sim_result_free(ctx, &rm);
    infl_sim_result_free(ctx, &rs);
    infl_sim_result_free(ctx, &rf);
    infl_sim_result_free(ctx, &rc);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* Above the limit pressure (Pi = 1.5; the 10 mm channel sheet still has an equilibrium at
   Pi = 0.56, none at 0.67) the potential is unbounded below: Newton stops once the volume
   passes the bound, with a message that says so, long before its step budget. */
static void test_unbounded_above_limit_pressure(void) {
    test_grid g = test_grid_make_pattern(0, 0, 2 * TEST_CH_W, 6 * TEST_CH_W, 12, 24, 0);
    double *fv = calloc((size_t)g.nv, sizeof(double));
    for (int j = 0; j <= 24; j++)
        for (int i = 0; i <= 12; i++) fv[j * 13 + i] = (i % 6 == 0 || j == 0 || j == 24) ? 1 : 0;
    infl_mesh_attribute at;
    infl_mesh m = test_grid_mesh(&g, fv, &at);
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 1.5 * TEST_CH_ET / TEST_CH_W * 1e3;
    o.planar_fused = 1;
    o.max_iter = 400;
    infl_sim_result r;
    CHECK_STATUS(infl_sheet_simulate(ctx, &m, &o, &r), INFL_ERR_NOT_CONVERGED);
    CHECK(strstr(infl_ctx_message(ctx), "without bound") != NULL);
    CHECK(r.top != NULL && !r.converged && r.iterations < 100);
    printf("    Pi 1.5: stopped after %d iterations, volume %.3g mm^3\n", r.iterations, r.volume);
    infl_sim_result_free(ctx, &r);
    o.pressure_kpa = 0.5 * TEST_CH_ET / TEST_CH_W * 1e3; /* below the limit: an equilibrium */
    CHECK_OK(infl_sheet_simulate(ctx, &m, &o, &r));
    printf("    Pi 0.5: %d iterations, converged %d, max strain %.3f\n", r.iterations, r.converged, r.max_strain);
    CHECK(r.converged && r.max_strain > 0.1 && r.max_strain < 3);
    infl_sim_result_free(ctx, &r);
    infl_ctx_destroy(ctx);
    free(fv);
    test_grid_free(&g);
}

static const infl_test TESTS[] = {
    TEST(test_exact_relations_reference),
    TEST(test_channels_low_pressure_limit),
    TEST(test_channels_finite_pressure_second_order),
    TEST(test_fused_strips_contraction),
    TEST(test_load_continuation_low_pressure_sheet),
    TEST(test_unbounded_above_limit_pressure),
    TEST(test_free_sheet_leaves_the_mirror_saddle),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
