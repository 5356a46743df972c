/* Full-scale shape optimization: the adjoint gradient of J(X) = fit(x*(X)) + barrier +
   smoothness against central finite differences (each J re-solves the equilibrium), and
   L-BFGS-B on J decreasing it. Small sheet: 3 channels with fused lines, outline fused. */
#include "../harness.h"
#include "design/design.h"
#include "../sim/sim_test_meshes.h"
#include <string.h>

typedef struct test_so_sheet {
    test_grid g;
    double *fv;
    infl_mesh_attribute at;
    infl_mesh mesh;
} test_so_sheet;

static void test_so_make(test_so_sheet *s, int nx, int ny) {
    s->g = test_grid_make(0, 0, 30, 20, nx, ny);
    s->fv = calloc((size_t)s->g.nv, sizeof(double));
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++)
            if (i % (nx / 3) == 0 || j == 0 || j == ny) s->fv[j * (nx + 1) + i] = 1;
    memset(&s->at, 0, sizeof s->at);
    strcpy(s->at.name, "fused");
    s->at.domain = INFL_ATTR_VERTEX;
    s->at.components = 1;
    s->at.values = s->fv;
    memset(&s->mesh, 0, sizeof s->mesh);
    s->mesh.num_vertices = s->g.nv;
    s->mesh.num_triangles = s->g.nt;
    s->mesh.vertices = s->g.xyz;
    s->mesh.triangles = s->g.tris;
    s->mesh.num_attributes = 1;
    s->mesh.attributes = &s->at;
}

static void test_so_free(test_so_sheet *s) {
    free(s->fv);
    test_grid_free(&s->g);
}

/* an inflated equilibrium of the sheet and target points: the fused vertices' inflated
   positions, pushed along z by a smooth bump so the fit is not at its optimum */
static infl__sopt *test_so_setup(infl_ctx *ctx, test_so_sheet *s, double fit_weight, double tol) {
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = 20;
    o.max_iter = 300;
    o.fix_outline = 1; /* free, the parallel channels would fold about their fused lines */
    infl_sim_result r;
    infl_status st = infl_sheet_simulate(ctx, &s->mesh, &o, &r);
    if (st != INFL_OK) printf("    simulate: %s\n", infl_ctx_message(ctx));
    REQUIRE(st == INFL_OK);
    double *targets = calloc(3 * (size_t)s->g.nv, sizeof(double));
    for (int v = 0; v < s->g.nv; v++) {
        double x = s->g.xyz[3 * v], y = s->g.xyz[3 * v + 1];
        memcpy(targets + 3 * v, r.top + 3 * v, 3 * sizeof(double));
        targets[3 * v + 2] += 0.4 * sin(M_PI * x / 30) * sin(M_PI * y / 20);
    }
    infl__sopt_params p;
    memset(&p, 0, sizeof p);
    p.young_mpa = o.young_mpa;
    p.thickness_mm = o.thickness_mm;
    p.pressure_kpa = o.pressure_kpa;
    p.fit_weight = fit_weight;
    p.design_scale = 0.5;
    p.mu_collapse = 1;
    p.mu_smooth = 0.05;
    p.newton_max_iter = 200;
    p.newton_tolerance = tol;
    infl__sopt *so = NULL;
    CHECK_OK(infl__sopt_create(ctx, &s->mesh, &p, r.top, r.bottom, targets, &so));
    infl_sim_result_free(ctx, &r);
    free(targets);
    return so;
}

static void test_adjoint_gradient_fd(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_so_sheet s;
    test_so_make(&s, 12, 8);
    infl__sopt *so = test_so_setup(ctx, &s, 1e-3, 1e-12);
    REQUIRE(so != NULL);
    int n = infl__sopt_num_variables(so);
    double *z = calloc((size_t)n, sizeof(double)), *g = calloc((size_t)n, sizeof(double));
    infl__sopt_initial(so, z);
    /* move the design a little so that the barrier and smoothness are active too */
    for (int i = 0; i < n; i++) z[i] += 0.05 * sin(1.7 * i);
    double j0 = infl__sopt_evaluate(so, z, g);
    CHECK(isfinite(j0));
    double gmax = 0;
    for (int i = 0; i < n; i++) gmax = fmax(gmax, fabs(g[i]));
    CHECK(gmax > 0);
    int checked = 0;
    double worst = 0;
    for (int i = 0; i < n; i += 5) {
        if (fabs(g[i]) < 1e-3 * gmax) continue;
        double h = 1e-4, zi = z[i];
        z[i] = zi + h;
        double jp = infl__sopt_evaluate(so, z, NULL);
        z[i] = zi - h;
        double jm = infl__sopt_evaluate(so, z, NULL);
        z[i] = zi;
        double fd = (jp - jm) / (2 * h);
        double rel = fabs(fd - g[i]) / fmax(fabs(g[i]), 1e-2 * gmax);
        worst = fmax(worst, rel);
        checked++;
    }
    printf("    adjoint vs FD: %d components, worst relative error %.2e (|g|max %.3e)\n", checked, worst, gmax);
    CHECK(checked >= 5);
    CHECK(worst < 1e-4);
    free(z);
    free(g);
    infl__sopt_free(so);
    test_so_free(&s);
    infl_ctx_destroy(ctx);
}

typedef struct test_so_run { infl__sopt *so; double last_best; int increases; } test_so_run;
static double test_so_fn(void *user, const double *z, double *grad) {
    test_so_run *r = (test_so_run *)user;
    return infl__sopt_evaluate(r->so, z, grad);
}

static void test_optimization_decreases(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_so_sheet s;
    test_so_make(&s, 12, 8);
    infl__sopt *so = test_so_setup(ctx, &s, 1e-3, 1e-9);
    REQUIRE(so != NULL);
    int n = infl__sopt_num_variables(so);
    double *z = calloc((size_t)n, sizeof(double));
    infl__sopt_initial(so, z);
    double j0 = infl__sopt_evaluate(so, z, NULL);
    test_so_run run = { so, j0, 0 };
    infl_lbfgsb_opts lo;
    infl_lbfgsb_defaults(&lo);
    lo.max_iter = 15;
    infl_lbfgsb_result lr;
    CHECK_OK(infl_lbfgsb(ctx, n, z, NULL, NULL, test_so_fn, &run, &lo, &lr));
    printf("    J: %.6e -> %.6e in %d iterations, %d evaluations\n", j0, lr.f, lr.iterations, lr.evaluations);
    CHECK(lr.f < 0.5 * j0);
    free(z);
    infl__sopt_free(so);
    test_so_free(&s);
    infl_ctx_destroy(ctx);
}

/* committed steps decrease J: the result after k L-BFGS-B iterations (fresh start each
   time, so each run is the prefix of the same deterministic trajectory) never increases */
static void test_committed_steps_monotone(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    test_so_sheet s;
    test_so_make(&s, 12, 8);
    double prev = INFINITY, first = 0;
    for (int k = 0; k <= 6; k++) {
        infl__sopt *so = test_so_setup(ctx, &s, 1e-3, 1e-9);
        REQUIRE(so != NULL);
        int n = infl__sopt_num_variables(so);
        double *z = calloc((size_t)n, sizeof(double));
        infl__sopt_initial(so, z);
        double f;
        if (k == 0) {
            f = first = infl__sopt_evaluate(so, z, NULL);
        } else {
            test_so_run run = { so, 0, 0 };
            infl_lbfgsb_opts lo;
            infl_lbfgsb_defaults(&lo);
            lo.max_iter = k;
            infl_lbfgsb_result lr;
            CHECK_OK(infl_lbfgsb(ctx, n, z, NULL, NULL, test_so_fn, &run, &lo, &lr));
            f = lr.f;
        }
        CHECK_MSG(f <= prev, "J after %d iterations %.9e > %.9e after %d", k, f, prev, k - 1);
        prev = f;
        free(z);
        infl__sopt_free(so);
    }
    printf("    J: %.6e -> %.6e after 6 committed steps, never increasing\n", first, prev);
    CHECK(prev < 0.9 * first);
    test_so_free(&s);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_committed_steps_monotone),
    TEST(test_adjoint_gradient_fd),
    TEST(test_optimization_decreases),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
