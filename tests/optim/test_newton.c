/* tests of optim/newton: convex quadratic (one step, exact solution), the chained
   Rosenbrock energy (indefinite Hessians on the way, shift schedule), a non-convex spring
   network with fixed nodes, fixed variables against the reduced solve, NaN energies,
   a pattern without diagonal entries, the negative-curvature step at a saddle, invalid
   input, cancellation and the iteration limit. Every test energy's gradient and Hessian
   are checked against finite differences. */
#include "../harness.h"
#include "optim/optim.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_create(&ctx, NULL);
    return ctx;
}

/* ---- test energies with a triplet Hessian (rows, cols fixed; values per call) */
typedef struct energy {
    int n, kind;          /* 0 quadratic, 1 Rosenbrock chain, 2 springs, 3 barrier, 4 saddle */
    int ntrip;
    int32_t *ti, *tj;
    int64_t *slot;
    double *tv;
    /* springs */
    int nsprings;
    const int *ends;
    const double *rest;
    int calls, nans;
} energy;

/* lower triangle only: the symmetric assembly would add an (i, j), i < j, onto (j, i) */
static void add_t(energy *e, int *k, int i, int j, double v) {
    if (i < j) return;
    e->ti[*k] = i; e->tj[*k] = j; e->tv[*k] = v; (*k)++;
}
/* triplets of the Hessian (values), pattern identical for every x */
static void hess_triplets(energy *e, const double *x) {
    int k = 0, i, n = e->n;
    switch (e->kind) {
    case 0: /* f = 1/2 x^T A x - b^T x, A = tridiag(-1, 2 + 0.1 i, -1), b_i = 1 */
        for (i = 0; i < n; i++) {
            add_t(e, &k, i, i, 2.0 + 0.1 * i);
            if (i + 1 < n) add_t(e, &k, i + 1, i, -1.0);
        }
        break;
    case 1: /* f = sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2 */
        for (i = 0; i < n; i++) {
            double h = 0.0;
            if (i + 1 < n) h += 1200.0 * x[i] * x[i] - 400.0 * x[i + 1] + 2.0;
            if (i > 0) h += 200.0;
            add_t(e, &k, i, i, h);
            if (i + 1 < n) add_t(e, &k, i + 1, i, -400.0 * x[i]);
        }
        break;
    case 2: { /* springs in 2D: sum (|p_a - p_b| - L)^2 */
        int s, a, b, c, d;
        for (s = 0; s < e->nsprings; s++) {
            double dx[2], len, t, L = e->rest[s];
            a = e->ends[2 * s]; b = e->ends[2 * s + 1];
            dx[0] = x[2 * a] - x[2 * b]; dx[1] = x[2 * a + 1] - x[2 * b + 1];
            len = sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
            t = len - L;
            /* H_aa = 2 [u u^T + t/len (I - u u^T)] */
            for (c = 0; c < 2; c++)
                for (d = 0; d < 2; d++) {
                    double uu = dx[c] * dx[d] / (len * len);
                    double h = 2.0 * (uu + t / len * ((c == d) - uu));
                    add_t(e, &k, 2 * a + c, 2 * a + d, h);
                    add_t(e, &k, 2 * b + c, 2 * b + d, h);
                    add_t(e, &k, 2 * a + c, 2 * b + d, -h);
                    add_t(e, &k, 2 * b + c, 2 * a + d, -h);
                }
        }
        break;
    }
    case 3: /* f = sum (1 + i) (x_i - log x_i), NaN for x_i <= 0 */
        for (i = 0; i < n; i++) add_t(e, &k, i, i, (1 + i) / (x[i] * x[i]));
        break;
    case 4: /* f = x^2 - y^2 + y^4 */
        add_t(e, &k, 0, 0, 2.0);
        add_t(e, &k, 1, 1, -2.0 + 12.0 * x[1] * x[1]);
        add_t(e, &k, 1, 0, 0.0);
        break;
    }
    e->ntrip = k;
}
static double energy_fn(void *user, const double *x, double *g) {
    energy *e = (energy *)user;
    int i, n = e->n;
    double f = 0.0;
    e->calls++;
    if (g) memset(g, 0, sizeof(double) * (size_t)n);
    switch (e->kind) {
    case 0:
        for (i = 0; i < n; i++) {
            double ax = (2.0 + 0.1 * i) * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n ? x[i + 1] : 0.0);
            f += 0.5 * x[i] * ax - x[i];
            if (g) g[i] = ax - 1.0;
        }
        break;
    case 1:
        for (i = 0; i + 1 < n; i++) {
            double t = x[i + 1] - x[i] * x[i], u = 1.0 - x[i];
            f += 100.0 * t * t + u * u;
            if (g) { g[i] += -400.0 * x[i] * t - 2.0 * u; g[i + 1] += 200.0 * t; }
        }
        break;
    case 2: {
        int s;
        for (s = 0; s < e->nsprings; s++) {
            int a = e->ends[2 * s], b = e->ends[2 * s + 1], c;
            double dx[2], len, t;
            dx[0] = x[2 * a] - x[2 * b]; dx[1] = x[2 * a + 1] - x[2 * b + 1];
            len = sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
            t = len - e->rest[s];
            f += t * t;
            if (g)
                for (c = 0; c < 2; c++) { g[2 * a + c] += 2.0 * t * dx[c] / len; g[2 * b + c] -= 2.0 * t * dx[c] / len; }
        }
        break;
    }
    case 3:
        for (i = 0; i < n; i++) {
            if (!(x[i] > 0.0)) { e->nans++; return NAN; }
            f += (1 + i) * (x[i] - log(x[i]));
            if (g) g[i] = (1 + i) * (1.0 - 1.0 / x[i]);
        }
        break;
    case 4:
        f = x[0] * x[0] - x[1] * x[1] + x[1] * x[1] * x[1] * x[1];
        if (g) { g[0] = 2.0 * x[0]; g[1] = -2.0 * x[1] + 4.0 * x[1] * x[1] * x[1]; }
        break;
    }
    return f;
}
static infl_status hessian_fn(void *user, const double *x, infl_sparse *h) {
    energy *e = (energy *)user;
    hess_triplets(e, x);
    infl_sparse_assemble(h, e->ntrip, e->slot, e->tv);
    return INFL_OK;
}

static void energy_init(energy *e, int n, int kind, const double *x_any) {
    memset(e, 0, sizeof *e);
    e->n = n;
    e->kind = kind;
    e->ti = (int32_t *)malloc(sizeof(int32_t) * 64 * (size_t)n + 64);
    e->tj = (int32_t *)malloc(sizeof(int32_t) * 64 * (size_t)n + 64);
    e->tv = (double *)malloc(sizeof(double) * 64 * (size_t)n + 64);
    e->slot = (int64_t *)malloc(sizeof(int64_t) * 64 * (size_t)n + 64);
    (void)x_any;
}
static void energy_free(energy *e) { free(e->ti); free(e->tj); free(e->tv); free(e->slot); }

/* builds the pattern from the triplets at x (the pattern does not depend on x) */
static void make_problem(infl_ctx *ctx, energy *e, const double *x, infl_sparse *pattern, infl_newton_problem *pr) {
    hess_triplets(e, x);
    REQUIRE(infl_sparse_pattern_from_triplets(ctx, e->n, e->n, e->ntrip, e->ti, e->tj, 1, pattern, e->slot) == INFL_OK);
    memset(pr, 0, sizeof *pr);
    pr->num_vars = e->n;
    pr->energy = energy_fn;
    pr->hessian = hessian_fn;
    pr->hessian_pattern = pattern;
    pr->user = e;
}

/* finite-difference check of the gradient and of the Hessian (as dense columns) */
static void check_derivatives(infl_ctx *ctx, energy *e, const double *x0) {
    int n = e->n, i, j;
    double *x = (double *)malloc(sizeof(double) * (size_t)n), *gp = (double *)malloc(sizeof(double) * (size_t)n);
    double *gm = (double *)malloc(sizeof(double) * (size_t)n), *hd = (double *)calloc((size_t)n * (size_t)n, sizeof(double));
    double err = 1.0, worst = 0.0, scale = 0.0, h = 1e-6;
    int k;
    CHECK_OK(infl_check_gradient(ctx, n, x0, energy_fn, e, 0.0, &err, NULL));
    CHECK(err < 1e-5);
    hess_triplets(e, x0);
    for (k = 0; k < e->ntrip; k++) {
        hd[e->ti[k] * n + e->tj[k]] += e->tv[k];
        if (e->ti[k] != e->tj[k]) hd[e->tj[k] * n + e->ti[k]] += e->tv[k];
    }
    for (j = 0; j < n; j++) {
        memcpy(x, x0, sizeof(double) * (size_t)n);
        x[j] += h; energy_fn(e, x, gp);
        x[j] -= 2 * h; energy_fn(e, x, gm);
        for (i = 0; i < n; i++) {
            double fd = (gp[i] - gm[i]) / (2 * h);
            worst = fmax(worst, fabs(fd - hd[i * n + j]));
            scale = fmax(scale, fabs(fd));
        }
    }
    CHECK_MSG(worst <= 1e-5 * fmax(scale, 1.0), "Hessian vs finite differences: %g (scale %g)", worst, scale);
    free(x); free(gp); free(gm); free(hd);
}

static void test_convex_quadratic_one_step(void) {
    infl_ctx *ctx = new_ctx();
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_result r;
    double x[30] = {0}, g[30];
    int i;
    energy_init(&e, 30, 0, x);
    make_problem(ctx, &e, x, &pat, &pr);
    check_derivatives(ctx, &e, x);
    CHECK_OK(infl_newton(ctx, &pr, x, NULL, &r));
    CHECK(r.reason == INFL_NEWTON_CONVERGED);
    CHECK(r.iterations == 1);
    CHECK(r.hessian_positive_definite && r.tau == 0.0);
    energy_fn(&e, x, g);
    for (i = 0; i < 30; i++) CHECK_NEAR(g[i], 0.0, 1e-12);
    CHECK(r.grad_norm <= 1e-8);
    CHECK(r.factor_seconds >= 0.0 && r.assembly_seconds >= 0.0 && r.total_seconds >= r.factor_seconds);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

static void test_rosenbrock_chain(void) {
    infl_ctx *ctx = new_ctx();
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_opts o;
    infl_newton_result r;
    double x[20], e0;
    int i;
    for (i = 0; i < 20; i++) x[i] = i % 2 ? 1.0 : -1.2;
    energy_init(&e, 20, 1, x);
    make_problem(ctx, &e, x, &pat, &pr);
    check_derivatives(ctx, &e, x);
    e0 = energy_fn(&e, x, NULL);
    infl_newton_defaults(&o);
    o.grad_tol = 1e-10;
    o.max_iter = 200;
    CHECK_OK(infl_newton(ctx, &pr, x, &o, &r));
    CHECK(r.reason == INFL_NEWTON_CONVERGED);
    CHECK(r.failed_factorizations > 0);   /* the start has indefinite Hessians */
    CHECK(r.energy < e0);
    CHECK(r.grad_norm <= 1e-10);
    CHECK(r.hessian_positive_definite);
    /* the chain has a second local minimum near x_0 = -1; either is a valid answer */
    CHECK(fabs(x[0] - 1.0) < 1e-8 || fabs(x[0] + 0.99) < 0.01);
    for (i = 2; i < 20; i++) CHECK_NEAR(x[i], 1.0, 1e-2);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

/* a 5 x 5 grid of nodes with springs (edges and diagonals), rest lengths 1.3x the
   spacing (compressed start: non-convex), the left column fixed */
static void test_spring_network_fixed(void) {
    infl_ctx *ctx = new_ctx();
    enum { G = 5, NN = G * G };
    int ends[2 * 4 * NN], ns = 0, a, b, i, j;
    double rest[4 * NN], x[2 * NN], x0[2 * NN], g[2 * NN];
    uint8_t fixed[2 * NN];
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_opts o;
    infl_newton_result r;
    for (j = 0; j < G; j++)
        for (i = 0; i < G; i++) {
            a = j * G + i;
            x[2 * a] = i + 0.05 * sin(3.0 * a);
            x[2 * a + 1] = j + 0.05 * cos(5.0 * a);
            fixed[2 * a] = fixed[2 * a + 1] = i == 0;
            if (i + 1 < G) { b = a + 1; ends[2 * ns] = a; ends[2 * ns + 1] = b; rest[ns++] = 1.3; }
            if (j + 1 < G) { b = a + G; ends[2 * ns] = a; ends[2 * ns + 1] = b; rest[ns++] = 1.3; }
            if (i + 1 < G && j + 1 < G) { b = a + G + 1; ends[2 * ns] = a; ends[2 * ns + 1] = b; rest[ns++] = 1.3 * sqrt(2.0); }
        }
    energy_init(&e, 2 * NN, 2, x);
    e.nsprings = ns;
    e.ends = ends;
    e.rest = rest;
    make_problem(ctx, &e, x, &pat, &pr);
    check_derivatives(ctx, &e, x);
    memcpy(x0, x, sizeof x);
    pr.fixed = fixed;
    infl_newton_defaults(&o);
    o.grad_tol = 1e-9;
    o.max_iter = 200;
    CHECK_OK(infl_newton(ctx, &pr, x, &o, &r));
    CHECK_MSG(r.reason == INFL_NEWTON_CONVERGED, "reason %d after %d iterations, |g| %g, tau %g, gd %d", r.reason,
              r.iterations, r.grad_norm, r.tau, r.gd_steps);
    CHECK(r.hessian_positive_definite);
    for (i = 0; i < 2 * NN; i++)
        if (fixed[i]) CHECK(x[i] == x0[i]);
    energy_fn(&e, x, g);
    {
        double s = 0.0;
        for (i = 0; i < 2 * NN; i++) if (!fixed[i]) s += g[i] * g[i];
        CHECK(sqrt(s) <= 1e-9);
        CHECK_NEAR(sqrt(s), r.grad_norm, 1e-12);
    }
    /* the fixed column (spacing 1 < rest 1.3) keeps some springs compressed */
    CHECK(r.energy < energy_fn(&e, x0, NULL));
    CHECK(r.energy > 1e-3);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

/* fixed variables of the quadratic: the free part solves A_ff x_f = b_f - A_fc x_c */
static void test_fixed_variables_quadratic(void) {
    infl_ctx *ctx = new_ctx();
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_result r;
    double x[12], g[12];
    uint8_t fixed[12] = {1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1};
    int i;
    for (i = 0; i < 12; i++) x[i] = fixed[i] ? 5.0 - i : 0.0;
    energy_init(&e, 12, 0, x);
    make_problem(ctx, &e, x, &pat, &pr);
    pr.fixed = fixed;
    CHECK_OK(infl_newton(ctx, &pr, x, NULL, &r));
    CHECK(r.iterations == 1);
    energy_fn(&e, x, g);
    for (i = 0; i < 12; i++) {
        if (fixed[i]) CHECK(x[i] == 5.0 - i);
        else CHECK_NEAR(g[i], 0.0, 1e-12);
    }
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

/* NaN energies (x <= 0) are rejected steps; the pattern has no off-diagonal entries */
static void test_nan_energy_rejected(void) {
    infl_ctx *ctx = new_ctx();
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_result r;
    double x[8];
    int i;
    for (i = 0; i < 8; i++) x[i] = 10.0;   /* the first Newton step lands at x = -80 */
    energy_init(&e, 8, 3, x);
    make_problem(ctx, &e, x, &pat, &pr);
    check_derivatives(ctx, &e, x);
    CHECK_OK(infl_newton(ctx, &pr, x, NULL, &r));
    CHECK(e.nans > 0);
    CHECK(r.reason == INFL_NEWTON_CONVERGED);
    for (i = 0; i < 8; i++) CHECK_NEAR(x[i], 1.0, 1e-9);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

/* saddle of x^2 - y^2 + y^4 at the origin: plain Newton stops there, the
   negative-curvature step escapes to a minimum (0, +-1/sqrt 2). Also: a pattern that
   misses a diagonal entry is completed internally. */
static void test_negative_curvature_saddle(void) {
    infl_ctx *ctx = new_ctx();
    energy e;
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_opts o;
    infl_newton_result r;
    double x[2] = {1.0, 0.0};
    energy_init(&e, 2, 4, x);
    make_problem(ctx, &e, x, &pat, &pr);
    check_derivatives(ctx, &e, x);
    infl_newton_defaults(&o);
    CHECK_STATUS(infl_newton(ctx, &pr, x, &o, &r), INFL_ERR_NOT_CONVERGED);
    CHECK(r.reason == INFL_NEWTON_LINE_SEARCH_FAILED || r.reason == INFL_NEWTON_ITERATION_LIMIT);
    CHECK_NEAR(x[0], 0.0, 1e-12);
    CHECK(x[1] == 0.0);
    CHECK(!r.hessian_positive_definite);
    x[0] = 1.0; x[1] = 0.0;
    o.negative_curvature = 1;
    CHECK_OK(infl_newton(ctx, &pr, x, &o, &r));
    CHECK(r.reason == INFL_NEWTON_CONVERGED);
    CHECK(r.negative_curvature_steps >= 1);
    CHECK_NEAR(fabs(x[1]), sqrt(0.5), 1e-8);
    CHECK_NEAR(r.energy, -0.25, 1e-12);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

/* f = (x0 - x1)^2 + 0.5 x2^2 with x1 fixed; the pattern has no (1,1) entry and no
   column 2 at all: the solver completes the diagonal internally */
static double f_nodiag(void *u, const double *x, double *g) {
    (void)u;
    if (g) { g[0] = 2.0 * (x[0] - x[1]); g[1] = -2.0 * (x[0] - x[1]); g[2] = 0.0; }
    return (x[0] - x[1]) * (x[0] - x[1]);
}
static infl_status h_nodiag(void *u, const double *x, infl_sparse *h) {
    (void)u; (void)x;
    h->values[0] = 2.0;    /* (0,0) */
    h->values[1] = -2.0;   /* (1,0) */
    return INFL_OK;
}
static void test_missing_diagonal(void) {
    infl_ctx *ctx = new_ctx();
    int64_t cp[4] = {0, 2, 2, 2};
    int32_t ri[2] = {0, 1};
    double vals[2] = {0, 0}, x[3] = {5.0, 2.0, 7.0};
    uint8_t fixed[3] = {0, 1, 1};
    infl_sparse pat;
    infl_newton_problem pr;
    infl_newton_result r;
    pat.num_rows = pat.num_cols = 3; pat.col_ptr = cp; pat.row_index = ri; pat.values = vals; pat.symmetric = 1;
    memset(&pr, 0, sizeof pr);
    pr.num_vars = 3; pr.energy = f_nodiag; pr.hessian = h_nodiag; pr.hessian_pattern = &pat; pr.fixed = fixed;
    CHECK_OK(infl_newton(ctx, &pr, x, NULL, &r));
    CHECK_NEAR(x[0], 2.0, 1e-14);
    CHECK(x[1] == 2.0 && x[2] == 7.0);
    CHECK(r.iterations == 1);
    infl_ctx_destroy(ctx);
}

static double f_nan_start(void *u, const double *x, double *g) { (void)u; (void)x; if (g) g[0] = 0; return NAN; }
static infl_status h_one(void *u, const double *x, infl_sparse *h) { (void)u; (void)x; h->values[0] = 1.0; return INFL_OK; }
static int cancel_cb(void *user, const char *stage, double fraction) {
    int *calls = (int *)user;
    (void)fraction;
    if (!strcmp(stage, "newton")) (*calls)++;
    return *calls >= 3;
}
static void test_invalid_cancel_limit(void) {
    infl_ctx *ctx = new_ctx();
    infl_ctx_config cfg;
    infl_ctx *cctx = NULL;
    energy e;
    infl_sparse pat, bad;
    infl_newton_problem pr;
    infl_newton_opts o;
    infl_newton_result r;
    double x[20];
    int i, calls = 0;
    int64_t cp[2] = {0, 1};
    int32_t ri[1] = {0};
    double vv[1] = {0};
    for (i = 0; i < 20; i++) x[i] = i % 2 ? 1.0 : -1.2;
    energy_init(&e, 20, 1, x);
    make_problem(ctx, &e, x, &pat, &pr);
    CHECK_STATUS(infl_newton(ctx, NULL, x, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    bad = pat;
    bad.symmetric = 0;
    pr.hessian_pattern = &bad;
    CHECK_STATUS(infl_newton(ctx, &pr, x, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    pr.hessian_pattern = &pat;
    x[3] = NAN;
    CHECK_STATUS(infl_newton(ctx, &pr, x, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    x[3] = 1.0;
    /* energy NaN at the start: x untouched */
    {
        infl_sparse one;
        infl_newton_problem p1;
        double x1[1] = {2.0};
        one.num_rows = one.num_cols = 1; one.col_ptr = cp; one.row_index = ri; one.values = vv; one.symmetric = 1;
        memset(&p1, 0, sizeof p1);
        p1.num_vars = 1; p1.energy = f_nan_start; p1.hessian = h_one; p1.hessian_pattern = &one;
        CHECK_STATUS(infl_newton(ctx, &p1, x1, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
        CHECK(x1[0] == 2.0);
        CHECK(r.reason == INFL_NEWTON_ENERGY_NOT_FINITE);
    }
    /* iteration limit */
    infl_newton_defaults(&o);
    o.max_iter = 2;
    CHECK_STATUS(infl_newton(ctx, &pr, x, &o, &r), INFL_ERR_NOT_CONVERGED);
    CHECK(r.reason == INFL_NEWTON_ITERATION_LIMIT && r.iterations == 2);
    /* cancellation through the context */
    infl_ctx_config_defaults(&cfg);
    cfg.progress = cancel_cb;
    cfg.progress_user = &calls;
    REQUIRE(infl_ctx_create(&cctx, &cfg) == INFL_OK);
    for (i = 0; i < 20; i++) x[i] = i % 2 ? 1.0 : -1.2;
    CHECK_STATUS(infl_newton(cctx, &pr, x, NULL, &r), INFL_ERR_CANCELLED);
    CHECK(r.reason == INFL_NEWTON_CANCELLED && r.iterations == 2);
    infl_ctx_destroy(cctx);
    infl_sparse_free(ctx, &pat);
    energy_free(&e);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_convex_quadratic_one_step), TEST(test_rosenbrock_chain), TEST(test_spring_network_fixed),
    TEST(test_fixed_variables_quadratic), TEST(test_nan_energy_rejected), TEST(test_negative_curvature_saddle),
    TEST(test_invalid_cancel_limit), TEST(test_missing_diagonal),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
