/* tests of the sparse Cholesky: dense comparisons on random SPD matrices,
   symbolic analysis against brute force, failures at the right column,
   refactorization, many right-hand sides, partial solves, Schur complement,
   the update-stack plan. */
#include "../harness.h"
#include "linalg/linalg.h"
#include "linalg/sparse.h"

static infl_ctx *test_ctx(int threads) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    memset(&cfg, 0, sizeof cfg);
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return NULL;
    (void)threads;
    return ctx;
}

/* Random symmetric pattern with density d, values making it SPD (diagonally
   dominant) unless dominance = 0. Fills a dense n x n copy too. */
typedef struct test_mat {
    infl_sparse a;
    double *dense;
    int32_t n;
} test_mat;

static void test_mat_free(infl_ctx *ctx, test_mat *m) {
    infl_sparse_free(ctx, &m->a);
    free(m->dense);
}

static void random_spd(infl_ctx *ctx, infl__rng *rng, int32_t n, double density, int blocks, int empty_col,
                       test_mat *m) {
    int32_t i, j, cnt = 0;
    int64_t cap = (int64_t)n * (n + 1) / 2 + 1;
    int32_t *ri = malloc(sizeof(int32_t) * (size_t)cap), *ci = malloc(sizeof(int32_t) * (size_t)cap);
    double *v = malloc(sizeof(double) * (size_t)cap);
    m->n = n;
    m->dense = calloc((size_t)n * (size_t)n + 1, sizeof(double));
    for (j = 0; j < n; j++)
        for (i = j + 1; i < n; i++) {
            if (blocks > 1 && (i * blocks / n) != (j * blocks / n)) continue;
            if (i == empty_col || j == empty_col) continue;
            if (infl__rng_uniform(rng) < density) {
                double x = infl__rng_uniform(rng) * 2.0 - 1.0;
                ri[cnt] = i;
                ci[cnt] = j;
                v[cnt] = x;
                cnt++;
                m->dense[(size_t)j * n + i] += x;
                m->dense[(size_t)i * n + j] += x;
            }
        }
    for (j = 0; j < n; j++) {
        double rowsum = 0.0;
        for (i = 0; i < n; i++)
            if (i != j) rowsum += fabs(m->dense[(size_t)j * n + i]);
        if (j == empty_col) rowsum = 0.0;
        ri[cnt] = j;
        ci[cnt] = j;
        v[cnt] = rowsum + 0.5 + infl__rng_uniform(rng);
        m->dense[(size_t)j * n + j] = v[cnt];
        cnt++;
    }
    if (infl_sparse_from_triplets(ctx, n, n, cnt, ri, ci, v, 1, &m->a) != INFL_OK) memset(&m->a, 0, sizeof m->a);
    free(ri);
    free(ci);
    free(v);
}

/* dense Cholesky solve (for the oracle) */
static int dense_solve(int32_t n, const double *a, const double *b, double *x) {
    double *l = malloc(sizeof(double) * (size_t)n * (size_t)n + 8);
    int32_t i, j, k;
    memcpy(l, a, sizeof(double) * (size_t)n * (size_t)n);
    for (j = 0; j < n; j++) {
        double d = l[(size_t)j * n + j];
        for (k = 0; k < j; k++) d -= l[(size_t)k * n + j] * l[(size_t)k * n + j];
        if (!(d > 0)) { free(l); return j; }
        d = sqrt(d);
        l[(size_t)j * n + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = l[(size_t)j * n + i];
            for (k = 0; k < j; k++) s -= l[(size_t)k * n + i] * l[(size_t)k * n + j];
            l[(size_t)j * n + i] = s / d;
        }
    }
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++) s -= l[(size_t)k * n + i] * x[k];
        x[i] = s / l[(size_t)i * n + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (k = i + 1; k < n; k++) s -= l[(size_t)i * n + k] * x[k];
        x[i] = s / l[(size_t)i * n + i];
    }
    free(l);
    return -1;
}

/* brute-force symbolic factorization of the permuted pattern: column counts
   and etree must match the analysis */
static void check_symbolic(const infl_cholesky *c, const test_mat *m) {
    int32_t n = m->n, i, j, k;
    unsigned char *p = calloc((size_t)n * (size_t)n + 1, 1);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            if (m->dense[(size_t)c->perm[j] * n + c->perm[i]] != 0.0 || i == j) p[(size_t)j * n + i] = 1;
    for (k = 0; k < n; k++)
        for (j = k + 1; j < n; j++)
            if (p[(size_t)k * n + j])
                for (i = j; i < n; i++)
                    if (p[(size_t)k * n + i]) p[(size_t)j * n + i] = 1;
    for (j = 0; j < n; j++) {
        int32_t cnt = 0, par = -1;
        for (i = j; i < n; i++)
            if (p[(size_t)j * n + i]) {
                cnt++;
                if (i > j && par < 0) par = i;
            }
        CHECK_MSG(cnt == c->colcount[j], "colcount[%d] = %d, brute force %d (n %d)", (int)j, (int)c->colcount[j], (int)cnt, (int)n);
        CHECK_MSG(par == c->parent[j], "parent[%d] = %d, brute force %d", (int)j, (int)c->parent[j], (int)par);
    }
    free(p);
}

static void check_perm(const infl_cholesky *c) {
    int32_t n = c->n, k;
    char *seen = calloc((size_t)n + 1, 1);
    for (k = 0; k < n; k++) {
        CHECK(c->perm[k] >= 0 && c->perm[k] < n);
        if (c->perm[k] >= 0 && c->perm[k] < n) {
            CHECK(!seen[c->perm[k]]);
            seen[c->perm[k]] = 1;
        }
    }
    free(seen);
}

static void run_dense_comparison(int ordering) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    int32_t n;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 12345u + (uint64_t)ordering);
    for (n = 1; n <= 300; n += (n < 20 ? 1 : 37)) {
        int variant;
        for (variant = 0; variant < 4; variant++) {
            test_mat m;
            infl_cholesky *c = NULL;
            infl_cholesky_opts o;
            double density = variant == 0 ? 3.0 / n : variant == 1 ? 0.3 : variant == 2 ? 1.0 : 5.0 / n;
            int32_t i, nrhs = variant == 3 ? 3 : 1, r;
            double *b, *x, *xd;
            random_spd(ctx, &rng, n, density, variant == 3 ? 3 : 1, variant == 1 && n > 3 ? n / 2 : -1, &m);
            REQUIRE(m.a.col_ptr);
            infl_cholesky_defaults(&o);
            o.ordering = ordering;
            CHECK_OK(infl_cholesky_analyze(ctx, &m.a, &o, &c));
            REQUIRE(c);
            check_perm(c);
            check_symbolic(c, &m);
            CHECK_OK(infl_cholesky_factor(ctx, c, &m.a, 0.0));
            b = malloc(sizeof(double) * (size_t)n * (size_t)nrhs);
            x = malloc(sizeof(double) * (size_t)n * (size_t)nrhs);
            xd = malloc(sizeof(double) * (size_t)n);
            for (i = 0; i < n * nrhs; i++) b[i] = infl__rng_uniform(&rng) - 0.5;
            CHECK_OK(infl_cholesky_solve(ctx, c, nrhs, b, x));
            for (r = 0; r < nrhs; r++) {
                double err = 0.0, nx = 0.0;
                CHECK(dense_solve(n, m.dense, b + (size_t)r * n, xd) == -1);
                for (i = 0; i < n; i++) {
                    err = fmax(err, fabs(xd[i] - x[(size_t)r * n + i]));
                    nx = fmax(nx, fabs(xd[i]));
                }
                CHECK_MSG(err <= 1e-12 * (nx + 1.0), "n %d variant %d rhs %d: |x - x_dense| = %g", (int)n, variant, (int)r, err);
            }
            free(b);
            free(x);
            free(xd);
            infl_cholesky_free(ctx, c);
            test_mat_free(ctx, &m);
        }
    }
    infl_ctx_destroy(ctx);
}

static void test_dense_comparison_auto(void) { run_dense_comparison(INFL_ORDER_AUTO); }
static void test_dense_comparison_natural(void) { run_dense_comparison(INFL_ORDER_NATURAL); }
static void test_dense_comparison_amd(void) { run_dense_comparison(INFL_ORDER_AMD); }
static void test_dense_comparison_nd(void) { run_dense_comparison(INFL_ORDER_NESTED_DISSECTION); }

/* 1D Laplacian-like tridiagonal with one bad pivot: natural ordering fails at it */
static void test_not_positive_definite_column(void) {
    infl_ctx *ctx = test_ctx(1);
    int32_t n = 50, k, cnt = 0, bad;
    int32_t ri[200], ci[200];
    double v[200];
    infl_sparse a;
    infl_cholesky *c = NULL;
    infl_cholesky_opts o;
    infl_cholesky_stats st;
    REQUIRE(ctx);
    for (bad = 0; bad < n; bad += 7) {
        cnt = 0;
        for (k = 0; k < n; k++) {
            ri[cnt] = k; ci[cnt] = k; v[cnt] = k == bad ? 0.4 : 2.0; cnt++;
            if (k + 1 < n) { ri[cnt] = k + 1; ci[cnt] = k; v[cnt] = -1.0; cnt++; }
        }
        CHECK_OK(infl_sparse_from_triplets(ctx, n, n, cnt, ri, ci, v, 1, &a));
        infl_cholesky_defaults(&o);
        o.ordering = INFL_ORDER_NATURAL;
        CHECK_OK(infl_cholesky_analyze(ctx, &a, &o, &c));
        {
            /* pivots d_0 = 2, d_k = 2 - 1/d_(k-1) = (k+2)/(k+1); d_bad = 0.4 - bad/(bad+1) < 0
               for bad >= 1; for bad = 0, d_0 = 0.4 and d_1 = 2 - 2.5 < 0 */
            int32_t expect = bad == 0 ? 1 : bad;
            CHECK_STATUS(infl_cholesky_factor(ctx, c, &a, 0.0), INFL_ERR_NOT_POSITIVE_DEFINITE);
            infl_cholesky_get_stats(c, &st);
            CHECK_MSG(st.failed_column == expect, "failed column %d, expected %d", (int)st.failed_column, (int)expect);
            /* a shift makes it definite again without a new analysis */
            CHECK_OK(infl_cholesky_factor(ctx, c, &a, 2.0));
            infl_cholesky_get_stats(c, &st);
            CHECK(st.failed_column == -1);
        }
        infl_cholesky_free(ctx, c);
        infl_sparse_free(ctx, &a);
    }
    infl_ctx_destroy(ctx);
}

/* singular (zero row/column) and indefinite under a fill-reducing ordering:
   the failed column is the zero column */
static void test_singular_fails_at_zero_column(void) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    test_mat m;
    infl_cholesky *c = NULL;
    infl_cholesky_stats st;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 7);
    random_spd(ctx, &rng, 80, 0.05, 1, 33, &m);
    /* zero the diagonal of the empty column 33: it is then exactly singular */
    {
        int64_t p;
        for (p = m.a.col_ptr[33]; p < m.a.col_ptr[34]; p++)
            if (m.a.row_index[p] == 33) m.a.values[p] = 0.0;
    }
    CHECK_OK(infl_cholesky_analyze(ctx, &m.a, NULL, &c));
    CHECK_STATUS(infl_cholesky_factor(ctx, c, &m.a, 0.0), INFL_ERR_NOT_POSITIVE_DEFINITE);
    infl_cholesky_get_stats(c, &st);
    CHECK(st.failed_column == 33);
    CHECK(st.failed_step >= 0 && c->perm[st.failed_step] == 33);
    CHECK(strstr(infl_ctx_message(ctx), "33") != NULL);
    infl_cholesky_free(ctx, c);
    test_mat_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* value change in the same pattern, via the slot map; many RHS; partial solves */
static void test_refactor_and_partial_solves(void) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    test_mat m;
    infl_cholesky *c = NULL;
    int32_t n = 120, i, pass;
    double *b, *x, *y, *ax;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 99);
    random_spd(ctx, &rng, n, 0.04, 1, -1, &m);
    CHECK_OK(infl_cholesky_analyze(ctx, &m.a, NULL, &c));
    b = malloc(sizeof(double) * (size_t)n * 5);
    x = malloc(sizeof(double) * (size_t)n * 5);
    y = malloc(sizeof(double) * (size_t)n * 5);
    ax = malloc(sizeof(double) * (size_t)n);
    for (pass = 0; pass < 3; pass++) {
        int64_t p;
        double shift = pass == 2 ? 0.75 : 0.0;
        int32_t r;
        if (pass > 0)
            for (p = 0; p < m.a.col_ptr[n]; p++) m.a.values[p] *= (m.a.row_index[p] == 0 ? 1.0 : 1.0) * 1.5;
        CHECK_OK(infl_cholesky_factor(ctx, c, &m.a, shift));
        for (i = 0; i < 5 * n; i++) b[i] = infl__rng_normal(&rng);
        CHECK_OK(infl_cholesky_solve(ctx, c, 5, b, x));
        for (r = 0; r < 5; r++) {
            double res = 0.0, nb = 0.0;
            infl_sparse_matvec(&m.a, x + (size_t)r * n, ax);
            for (i = 0; i < n; i++) {
                double e = ax[i] + shift * x[(size_t)r * n + i] - b[(size_t)r * n + i];
                res += e * e;
                nb += b[(size_t)r * n + i] * b[(size_t)r * n + i];
            }
            CHECK_MSG(sqrt(res / nb) < 1e-13, "pass %d rhs %d residual %g", pass, (int)r, sqrt(res / nb));
        }
        /* solve_Lt(solve_L(b)) == solve(b), in place */
        memcpy(y, b, sizeof(double) * (size_t)n * 5);
        CHECK_OK(infl_cholesky_solve_L(ctx, c, 5, y, y));
        CHECK_OK(infl_cholesky_solve_Lt(ctx, c, 5, y, y));
        for (i = 0; i < 5 * n; i++) CHECK_NEAR(y[i], x[i], 1e-12 * (1 + fabs(x[i])));
    }
    free(b);
    free(x);
    free(y);
    free(ax);
    infl_cholesky_free(ctx, c);
    test_mat_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_schur_complement(void) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    test_mat m;
    infl_cholesky *c = NULL;
    int32_t n = 90, k = 3, i, j;
    double aub[90 * 3], abb[9], s[9], z[90];
    REQUIRE(ctx);
    infl__rng_seed(&rng, 5);
    random_spd(ctx, &rng, n, 0.05, 1, -1, &m);
    for (i = 0; i < n * k; i++) aub[i] = infl__rng_normal(&rng);
    for (i = 0; i < 9; i++) abb[i] = 0.0;
    for (i = 0; i < k; i++) abb[i * k + i] = 100.0;
    abb[1] = abb[3] = 2.0;
    CHECK_OK(infl_cholesky_analyze(ctx, &m.a, NULL, &c));
    CHECK_OK(infl_cholesky_factor(ctx, c, &m.a, 0.0));
    CHECK_OK(infl_cholesky_schur(ctx, c, k, aub, abb, s));
    for (j = 0; j < k; j++) {
        CHECK(dense_solve(n, m.dense, aub + (size_t)j * n, z) == -1);
        for (i = 0; i < k; i++) {
            double d = abb[j * k + i];
            int32_t p;
            for (p = 0; p < n; p++) d -= aub[(size_t)i * n + p] * z[p];
            CHECK_NEAR(s[j * k + i], d, 1e-11 * (1 + fabs(d)));
        }
    }
    CHECK(s[1] == s[3]);
    infl_cholesky_free(ctx, c);
    test_mat_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* 2D P1 Laplacian + mass on a grid with randomly permuted vertices */
static void test_fem_grid_residual(void) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    int32_t k = 60, nv = k * k, i, j, t, cnt = 0;
    int32_t *ri, *ci, *lab;
    double *v, *b, *x, *ax;
    infl_sparse a;
    infl_cholesky *c = NULL;
    infl_cholesky_stats st;
    int ord;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 3);
    lab = malloc(sizeof(int32_t) * (size_t)nv);
    for (i = 0; i < nv; i++) lab[i] = i;
    for (i = nv - 1; i > 0; i--) {
        int32_t r = (int32_t)(infl__rng_next(&rng) % (uint64_t)(i + 1)), tmp = lab[i];
        lab[i] = lab[r];
        lab[r] = tmp;
    }
    ri = malloc(sizeof(int32_t) * (size_t)nv * 20);
    ci = malloc(sizeof(int32_t) * (size_t)nv * 20);
    v = malloc(sizeof(double) * (size_t)nv * 20);
    for (j = 0; j + 1 < k; j++)
        for (i = 0; i + 1 < k; i++) {
            int32_t q[4] = {lab[j * k + i], lab[j * k + i + 1], lab[(j + 1) * k + i + 1], lab[(j + 1) * k + i]};
            int32_t tri[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
            for (t = 0; t < 2; t++) {
                /* right isoceles triangle: cotan weights 1/2 on legs, 0 on the hypotenuse */
                int32_t e;
                for (e = 0; e < 3; e++) {
                    int32_t a0 = tri[t][e], a1 = tri[t][(e + 1) % 3];
                    double w = (e == 1 && t == 0) || (e == 2 && t == 1) ? 0.0 : 0.5;
                    if (t == 0 && e == 2) w = 0.0, w = 0.0;
                    w = (e == 2) ? 0.0 : 0.5;
                    ri[cnt] = a0; ci[cnt] = a1; v[cnt] = -w; cnt++;
                    ri[cnt] = a0; ci[cnt] = a0; v[cnt] = w + 1e-3; cnt++;
                    ri[cnt] = a1; ci[cnt] = a1; v[cnt] = w; cnt++;
                }
            }
        }
    CHECK_OK(infl_sparse_from_triplets(ctx, nv, nv, cnt, ri, ci, v, 1, &a));
    b = malloc(sizeof(double) * (size_t)nv);
    x = malloc(sizeof(double) * (size_t)nv);
    ax = malloc(sizeof(double) * (size_t)nv);
    for (ord = INFL_ORDER_AUTO; ord <= INFL_ORDER_NATURAL; ord++) {
        infl_cholesky_opts o;
        double res = 0.0, nb = 0.0;
        infl_cholesky_defaults(&o);
        o.ordering = ord;
        CHECK_OK(infl_cholesky_analyze(ctx, &a, &o, &c));
        CHECK_OK(infl_cholesky_factor(ctx, c, &a, 0.0));
        for (i = 0; i < nv; i++) b[i] = 1.0;
        CHECK_OK(infl_cholesky_solve(ctx, c, 1, b, x));
        infl_sparse_matvec(&a, x, ax);
        for (i = 0; i < nv; i++) {
            res += (ax[i] - b[i]) * (ax[i] - b[i]);
            nb += b[i] * b[i];
        }
        infl_cholesky_get_stats(c, &st);
        CHECK_MSG(sqrt(res / nb) < 1e-12, "ordering %d residual %g", ord, sqrt(res / nb));
        if (ord == INFL_ORDER_AMD || ord == INFL_ORDER_NESTED_DISSECTION)
            CHECK_MSG(st.nnz_l < 30 * nv, "ordering %d: nnz(L) = %lld for %d vertices", ord, (long long)st.nnz_l, (int)nv);
        infl_cholesky_free(ctx, c);
    }
    free(lab); free(ri); free(ci); free(v); free(b); free(x); free(ax);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

/* 5-point Laplacian + shift on a k x k grid with randomly permuted labels;
   bad >= 0 makes that vertex's diagonal negative */
static void grid_matrix(infl_ctx *ctx, int32_t k, uint64_t seed, int32_t bad, infl_sparse *a) {
    infl__rng rng;
    int32_t nv = k * k, i, j, cnt = 0, *lab = malloc(sizeof(int32_t) * (size_t)nv);
    int32_t *ri = malloc(sizeof(int32_t) * (size_t)nv * 3), *ci = malloc(sizeof(int32_t) * (size_t)nv * 3);
    double *v = malloc(sizeof(double) * (size_t)nv * 3);
    infl__rng_seed(&rng, seed);
    for (i = 0; i < nv; i++) lab[i] = i;
    for (i = nv - 1; i > 0; i--) {
        int32_t r = (int32_t)(infl__rng_next(&rng) % (uint64_t)(i + 1)), t = lab[i];
        lab[i] = lab[r];
        lab[r] = t;
    }
    for (j = 0; j < k; j++)
        for (i = 0; i < k; i++) {
            int32_t id = lab[j * k + i];
            ri[cnt] = id; ci[cnt] = id; v[cnt] = id == bad ? -1.0 : 4.01; cnt++;
            if (i + 1 < k) { ri[cnt] = lab[j * k + i + 1]; ci[cnt] = id; v[cnt] = -1.0; cnt++; }
            if (j + 1 < k) { ri[cnt] = lab[(j + 1) * k + i]; ci[cnt] = id; v[cnt] = -1.0; cnt++; }
        }
    if (infl_sparse_from_triplets(ctx, nv, nv, cnt, ri, ci, v, 1, a) != INFL_OK) memset(a, 0, sizeof *a);
    free(lab); free(ri); free(ci); free(v);
}

/* 3 unknowns per vertex of a k x k grid, every unknown coupled to every unknown of the
   vertex and of its 8 neighbours (-0.1), diagonally dominant: large separator fronts */
static void grid3_matrix(infl_ctx *ctx, int32_t k, infl_sparse *a) {
    int32_t nv = k * k, n = 3 * nv, cnt = 0;
    size_t cap = (size_t)nv * 9 * 9;
    int32_t *ri = malloc(sizeof(int32_t) * cap), *ci = malloc(sizeof(int32_t) * cap);
    double *v = malloc(sizeof(double) * cap);
    for (int32_t j = 0; j < k; j++)
        for (int32_t i = 0; i < k; i++)
            for (int32_t dj = -1; dj <= 1; dj++)
                for (int32_t di = -1; di <= 1; di++) {
                    int32_t i2 = i + di, j2 = j + dj, p = j * k + i, q = j2 * k + i2;
                    if (i2 < 0 || j2 < 0 || i2 >= k || j2 >= k || q < p) continue;
                    for (int32_t c = 0; c < 3; c++)
                        for (int32_t d = 0; d < 3; d++) {
                            int32_t r = 3 * q + d, col = 3 * p + c;
                            if (r < col) continue;
                            ri[cnt] = r; ci[cnt] = col; v[cnt] = r == col ? 3.0 : -0.1; cnt++;
                        }
                }
    if (infl_sparse_from_triplets(ctx, n, n, cnt, ri, ci, v, 1, a) != INFL_OK) memset(a, 0, sizeof *a);
    free(ri); free(ci); free(v);
}

/* fronts of the top of the tree large enough to be split over the threads
   (chol_parallel.c): the same factor bit for bit as one thread */
static void test_large_fronts_threads_match_serial(void) {
    infl_ctx *c1 = NULL, *c2 = NULL;
    infl_ctx_config cfg;
    infl_sparse a;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    REQUIRE(infl_ctx_create(&c1, &cfg) == INFL_OK);
    cfg.num_threads = 2;
    REQUIRE(infl_ctx_create(&c2, &cfg) == INFL_OK);
    grid3_matrix(c1, 100, &a);
    REQUIRE(a.col_ptr);
    for (int ord = INFL_ORDER_AMD; ord <= INFL_ORDER_NESTED_DISSECTION; ord++) {
        infl_cholesky *f1 = NULL, *f2 = NULL;
        infl_cholesky_opts o;
        infl_cholesky_defaults(&o);
        o.ordering = ord;
        CHECK_OK(infl_cholesky_analyze(c1, &a, &o, &f1));
        CHECK_OK(infl_cholesky_analyze(c2, &a, &o, &f2));
        REQUIRE(f1 && f2);
        /* a top front (not in a subtree task) with an update matrix of more than one
           column chunk and enough work to be split */
        int split = 0;
        for (int32_t s = 0; s < f2->nsuper; s++) {
            int32_t nc = f2->super_first[s + 1] - f2->super_first[s];
            int32_t nu = (int32_t)(f2->super_rowptr[s + 1] - f2->super_rowptr[s]) - nc;
            if (f2->task_of[s] < 0 && nu > INFL__DENSE_SYRK_CHUNK && (double)nu * nu * nc >= INFL__CHOLPAR_MIN_FLOPS)
                split = 1;
        }
        CHECK(split);
        CHECK_OK(infl_cholesky_factor(c1, f1, &a, 0.0));
        CHECK_OK(infl_cholesky_factor(c2, f2, &a, 0.0));
        int64_t nv = f1->super_valptr[f1->nsuper];
        CHECK(nv == f2->super_valptr[f2->nsuper]);
        CHECK(memcmp(f1->values, f2->values, sizeof(double) * (size_t)nv) == 0);
        /* and the factor solves the system */
        int32_t n = a.num_rows;
        double *b = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * (size_t)n),
               *r = malloc(sizeof(double) * (size_t)n);
        for (int32_t i = 0; i < n; i++) b[i] = 1.0 + 0.001 * i;
        CHECK_OK(infl_cholesky_solve(c2, f2, 1, b, x));
        infl_sparse_matvec(&a, x, r);
        double e = 0, bn = 0;
        for (int32_t i = 0; i < n; i++) {
            e += (r[i] - b[i]) * (r[i] - b[i]);
            bn += b[i] * b[i];
        }
        CHECK(sqrt(e / bn) < 1e-12);
        /* the solves are split into subtree tasks (chol_solve_plan.c): the same bits on 1
           and 2 threads, for one and two right-hand sides and for L then L^T */
        CHECK(f1->solve_ntasks >= 2 && f1->solve_ntasks == f2->solve_ntasks && f2->solve_top_cols > 0);
        double *x1 = malloc(sizeof(double) * 2 * (size_t)n), *b2 = malloc(sizeof(double) * 2 * (size_t)n),
               *x2 = malloc(sizeof(double) * 2 * (size_t)n);
        CHECK_OK(infl_cholesky_solve(c1, f1, 1, b, x1));
        CHECK(memcmp(x, x1, sizeof(double) * (size_t)n) == 0);
        for (int32_t i = 0; i < n; i++) {
            b2[i] = b[i];
            b2[n + i] = cos(0.01 * i);
        }
        CHECK_OK(infl_cholesky_solve(c2, f2, 2, b2, x2));
        CHECK(memcmp(x2, x, sizeof(double) * (size_t)n) == 0);
        CHECK_OK(infl_cholesky_solve(c1, f1, 1, b2 + n, x1));
        CHECK(memcmp(x2 + n, x1, sizeof(double) * (size_t)n) == 0);
        CHECK_OK(infl_cholesky_solve_L(c2, f2, 1, b, x1));
        CHECK_OK(infl_cholesky_solve_Lt(c2, f2, 1, x1, x2));
        CHECK(memcmp(x2, x, sizeof(double) * (size_t)n) == 0);
        free(x1); free(b2); free(x2);
        free(b); free(x); free(r);
        infl_cholesky_free(c1, f1);
        infl_cholesky_free(c2, f2);
    }
    infl_sparse_free(c1, &a);
    infl_ctx_destroy(c1);
    infl_ctx_destroy(c2);
}

/* the subtree-parallel factorization gives the same factor as the serial one,
   and reports the same failing column */
static void test_threads_match_serial(void) {
    infl_ctx *c1 = NULL, *c2 = NULL;
    infl_ctx_config cfg;
    infl_sparse a;
    int ord;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    REQUIRE(infl_ctx_create(&c1, &cfg) == INFL_OK);
    cfg.num_threads = 3;
    REQUIRE(infl_ctx_create(&c2, &cfg) == INFL_OK);
    grid_matrix(c1, 90, 11, -1, &a);
    REQUIRE(a.col_ptr);
    for (ord = INFL_ORDER_AMD; ord <= INFL_ORDER_NESTED_DISSECTION; ord++) {
        infl_cholesky *f1 = NULL, *f2 = NULL;
        infl_cholesky_opts o;
        int32_t n = a.num_rows, i;
        double *b = malloc(sizeof(double) * (size_t)n), *x1 = malloc(sizeof(double) * (size_t)n),
               *x2 = malloc(sizeof(double) * (size_t)n);
        int64_t nv;
        infl_cholesky_defaults(&o);
        o.ordering = ord;
        CHECK_OK(infl_cholesky_analyze(c1, &a, &o, &f1));
        CHECK_OK(infl_cholesky_analyze(c2, &a, &o, &f2));
        REQUIRE(f1 && f2);
        CHECK(f2->ntasks >= 2);
        CHECK_OK(infl_cholesky_factor(c1, f1, &a, 0.0));
        CHECK_OK(infl_cholesky_factor(c2, f2, &a, 0.0));
        nv = f1->super_valptr[f1->nsuper];
        CHECK(nv == f2->super_valptr[f2->nsuper]);
        CHECK(memcmp(f1->values, f2->values, sizeof(double) * (size_t)nv) == 0);
        for (i = 0; i < n; i++) b[i] = 1.0 + 0.001 * i;
        CHECK_OK(infl_cholesky_solve(c2, f2, 1, b, x2));
        CHECK_OK(infl_cholesky_solve(c1, f1, 1, b, x1));
        for (i = 0; i < n; i++) CHECK(x1[i] == x2[i]);
        infl_cholesky_free(c1, f1);
        infl_cholesky_free(c2, f2);
        free(b); free(x1); free(x2);
    }
    infl_sparse_free(c1, &a);
    /* failures: several bad vertices, the first one in elimination order wins */
    {
        int32_t bad;
        for (bad = 0; bad < 8100; bad += 1013) {
            infl_cholesky *f1 = NULL, *f2 = NULL;
            infl_cholesky_stats s1, s2;
            grid_matrix(c1, 90, 11, bad, &a);
            CHECK_OK(infl_cholesky_analyze(c1, &a, NULL, &f1));
            CHECK_OK(infl_cholesky_analyze(c2, &a, NULL, &f2));
            CHECK_STATUS(infl_cholesky_factor(c1, f1, &a, 0.0), INFL_ERR_NOT_POSITIVE_DEFINITE);
            CHECK_STATUS(infl_cholesky_factor(c2, f2, &a, 0.0), INFL_ERR_NOT_POSITIVE_DEFINITE);
            infl_cholesky_get_stats(f1, &s1);
            infl_cholesky_get_stats(f2, &s2);
            CHECK(s1.failed_column == bad);
            CHECK(s2.failed_column == bad);
            CHECK(s1.failed_step == s2.failed_step);
            infl_cholesky_free(c1, f1);
            infl_cholesky_free(c2, f2);
            infl_sparse_free(c1, &a);
        }
    }
    infl_ctx_destroy(c1);
    infl_ctx_destroy(c2);
}

/* packed update entries of supernode s */
static int64_t plan_entries(const infl_cholesky *c, int32_t s) {
    int64_t nu = (c->super_rowptr[s + 1] - c->super_rowptr[s]) - (c->super_first[s + 1] - c->super_first[s]);
    return nu * (nu + 1) / 2;
}
static int plan_disjoint(const infl_cholesky *c, const char *live, int32_t t, int64_t at, int64_t len, int32_t except) {
    int32_t e;
    for (e = 0; e < c->nsuper; e++) {
        int32_t te = c->task_of[e] < 0 ? c->ntasks : c->task_of[e];
        if (!live[e] || te != t || e == except || plan_entries(c, e) == 0 || len == 0) continue;
        if (at < c->uoffset[e] + plan_entries(c, e) && c->uoffset[e] < at + len) return 0;
    }
    return 1;
}
/* Replays the plan of the update stacks: every update, while it is needed,
   owns its region alone and stays inside its stack; eager supernodes have all
   children on their stack. Returns the lazy-only peak (Liu's child order) of
   the one-task case for comparison. */
static int64_t check_stack_plan(const infl_cholesky *c) {
    int32_t ns = c->nsuper, q, s, k, bad = 0;
    char *live = calloc((size_t)ns + 1, 1);
    int64_t *peak = calloc((size_t)ns + 1, sizeof(int64_t)), lazy_peak = 0;
    for (q = 0; q < ns && !bad; q++) {
        int32_t t, p;
        s = c->order[q];
        t = c->task_of[s] < 0 ? c->ntasks : c->task_of[s];
        p = c->super_parent[s];
        for (k = c->begin_ptr[s]; k < c->begin_ptr[s + 1]; k++) {
            int32_t e = c->begin_list[k];
            if (!c->eager[e] || !plan_disjoint(c, live, t, c->uoffset[e], plan_entries(c, e), -1)) bad = 1;
            live[e] = 1;
        }
        if (c->eager[s]) {
            if (!live[s] && plan_entries(c, s) > 0) bad = 2;
            for (k = c->child_ptr[s]; k < c->child_ptr[s + 1]; k++)
                if (live[c->child_list[k]] || c->task_of[c->child_list[k]] != c->task_of[s]) bad = 3;
        } else {
            /* computed above everything that lives, children included */
            if (!plan_disjoint(c, live, t, c->utemp[s], plan_entries(c, s), -1)) bad = 4;
            if (c->utemp[s] + plan_entries(c, s) > c->stack_size[t]) bad = 5;
            for (k = c->child_ptr[s]; k < c->child_ptr[s + 1]; k++) {
                int32_t ch = c->child_list[k];
                if (!live[ch] && plan_entries(c, ch) > 0) bad = 6;
                live[ch] = 0;
            }
            if (p >= 0 && c->eager[p]) {
                if (c->uoffset[s] != c->utemp[s]) bad = 7;
            } else {
                if (!plan_disjoint(c, live, t, c->uoffset[s], plan_entries(c, s), -1)) bad = 8;
                live[s] = 1;
            }
        }
        if (c->uoffset[s] + plan_entries(c, s) > c->stack_size[t]) bad = 9;
        if (p >= 0 && c->eager[p]) {
            if (!live[p] && plan_entries(c, p) > 0) bad = 10;
            live[s] = 0;
        }
    }
    CHECK_MSG(bad == 0, "update stack plan: rule %d broken at supernode %d", (int)bad, (int)s);
    /* the lazy-only peak with Liu's order (children sorted by peak - entries) */
    for (s = 0; s < ns; s++) {
        int32_t nk = c->child_ptr[s + 1] - c->child_ptr[s], a, b;
        int32_t *ch = malloc(sizeof(int32_t) * ((size_t)nk + 1));
        int64_t acc = 0, pk = 0;
        for (a = 0; a < nk; a++) ch[a] = c->child_list[c->child_ptr[s] + a];
        for (a = 1; a < nk; a++) /* insertion sort by decreasing peak - entries */
            for (b = a; b > 0 && peak[ch[b - 1]] - plan_entries(c, ch[b - 1]) < peak[ch[b]] - plan_entries(c, ch[b]); b--) {
                int32_t tmp = ch[b];
                ch[b] = ch[b - 1];
                ch[b - 1] = tmp;
            }
        for (a = 0; a < nk; a++) {
            if (acc + peak[ch[a]] > pk) pk = acc + peak[ch[a]];
            acc += plan_entries(c, ch[a]);
        }
        if (acc + plan_entries(c, s) > pk) pk = acc + plan_entries(c, s);
        peak[s] = pk;
        if (c->super_parent[s] == -1 && pk > lazy_peak) lazy_peak = pk;
        free(ch);
    }
    free(live);
    free(peak);
    return lazy_peak;
}

/* The update stacks: the plan is valid (1 and 3 threads), eager assembly makes
   the stack smaller than the best lazy-only order on a nested-dissection grid,
   and the 32- and 64-bit assembly maps give the same factor. */
static void test_update_stack_plan(void) {
    infl_ctx *c1 = NULL, *c3 = NULL;
    infl_ctx_config cfg;
    infl_sparse a;
    infl_cholesky *f = NULL, *f3 = NULL;
    infl_cholesky_opts o;
    infl_cholesky_stats st;
    int64_t lazy, nv;
    int32_t s, neager = 0, n, i;
    double *v1, *b, *x, *ax, res = 0.0;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    REQUIRE(infl_ctx_create(&c1, &cfg) == INFL_OK);
    cfg.num_threads = 3;
    REQUIRE(infl_ctx_create(&c3, &cfg) == INFL_OK);
    grid_matrix(c1, 120, 5, -1, &a);
    REQUIRE(a.col_ptr);
    n = a.num_rows;
    infl_cholesky_defaults(&o);
    o.ordering = INFL_ORDER_NESTED_DISSECTION;
    CHECK_OK(infl_cholesky_analyze(c1, &a, &o, &f));
    REQUIRE(f);
    CHECK(f->ntasks == 0);
    for (s = 0; s < f->nsuper; s++) neager += f->eager[s];
    lazy = check_stack_plan(f);
    infl_cholesky_get_stats(f, &st);
    CHECK(st.update_stack_entries == f->stack_size[0]);
    CHECK_MSG(neager > 0 && f->stack_size[0] < lazy, "%d eager supernodes, stack %lld, lazy-only %lld", (int)neager,
              (long long)f->stack_size[0], (long long)lazy);
    CHECK_MSG(f->stack_size[0] <= (lazy * 9) / 10, "stack %lld, lazy-only %lld", (long long)f->stack_size[0], (long long)lazy);
    CHECK_OK(infl_cholesky_factor(c1, f, &a, 0.0));
    nv = f->super_valptr[f->nsuper];
    v1 = malloc(sizeof(double) * (size_t)nv);
    memcpy(v1, f->values, sizeof(double) * (size_t)nv);
    b = malloc(sizeof(double) * (size_t)n);
    x = malloc(sizeof(double) * (size_t)n);
    ax = malloc(sizeof(double) * (size_t)n);
    for (i = 0; i < n; i++) b[i] = 1.0 + 0.01 * (i % 7);
    CHECK_OK(infl_cholesky_solve(c1, f, 1, b, x));
    infl_sparse_matvec(&a, x, ax);
    for (i = 0; i < n; i++) res = fmax(res, fabs(ax[i] - b[i]));
    CHECK_MSG(res < 1e-12, "residual %g", res);
    /* 64-bit map: same factor */
    CHECK(f->amap32 != NULL && f->amap == NULL);
    CHECK_OK(infl__chol_build_amap(c1, f, &a, 1));
    CHECK(f->amap != NULL && f->amap32 == NULL);
    CHECK_OK(infl_cholesky_factor(c1, f, &a, 0.0));
    CHECK(memcmp(v1, f->values, sizeof(double) * (size_t)nv) == 0);
    /* each front filling its own block from A (the entry lists) and one pass over the whole
       factor first (what matrices with 2^31 entries get) give the same factor, shifted too */
    {
        double *v2 = malloc(sizeof(double) * (size_t)nv);
        CHECK(f->aent != NULL && f->aent_ptr != NULL);
        CHECK_OK(infl_cholesky_factor(c1, f, &a, 0.25));
        memcpy(v2, f->values, sizeof(double) * (size_t)nv);
        infl__free(c1, f->aent);
        f->aent = NULL;
        CHECK_OK(infl_cholesky_factor(c1, f, &a, 0.25));
        CHECK(memcmp(v2, f->values, sizeof(double) * (size_t)nv) == 0);
        CHECK_OK(infl_cholesky_factor(c1, f, &a, 0.0));
        CHECK(memcmp(v1, f->values, sizeof(double) * (size_t)nv) == 0);
        free(v2);
    }
    /* threads: a valid plan, eager only inside one task, same factor */
    CHECK_OK(infl_cholesky_analyze(c3, &a, &o, &f3));
    REQUIRE(f3);
    CHECK(f3->ntasks >= 2);
    (void)check_stack_plan(f3);
    CHECK_OK(infl_cholesky_factor(c3, f3, &a, 0.0));
    CHECK(memcmp(v1, f3->values, sizeof(double) * (size_t)nv) == 0);
    infl_cholesky_free(c1, f);
    infl_cholesky_free(c3, f3);
    infl_sparse_free(c1, &a);
    free(v1); free(b); free(x); free(ax);
    infl_ctx_destroy(c1);
    infl_ctx_destroy(c3);
}

/* a general (both triangles stored) matrix factors like its symmetric form;
   a given permutation is used as given (after the etree postorder) and a bad
   one is refused with its index */
static void test_general_storage_and_given_permutation(void) {
    infl_ctx *ctx = test_ctx(1);
    infl__rng rng;
    test_mat m;
    infl_sparse full;
    infl_cholesky *c1 = NULL, *c2 = NULL, *c3 = NULL;
    infl_cholesky_opts o;
    infl_cholesky_stats s1, s3;
    int32_t n = 150, i, j, cnt = 0, *ri, *ci, *perm;
    double *v, b[150], x1[150], x2[150];
    REQUIRE(ctx);
    infl__rng_seed(&rng, 77);
    random_spd(ctx, &rng, n, 0.05, 1, -1, &m);
    ri = malloc(sizeof(int32_t) * (size_t)n * (size_t)n);
    ci = malloc(sizeof(int32_t) * (size_t)n * (size_t)n);
    v = malloc(sizeof(double) * (size_t)n * (size_t)n);
    perm = malloc(sizeof(int32_t) * (size_t)n);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            if (m.dense[(size_t)j * n + i] != 0.0) {
                ri[cnt] = i; ci[cnt] = j; v[cnt] = m.dense[(size_t)j * n + i]; cnt++;
            }
    CHECK_OK(infl_sparse_from_triplets(ctx, n, n, cnt, ri, ci, v, 0, &full));
    CHECK_OK(infl_cholesky_analyze(ctx, &m.a, NULL, &c1));
    CHECK_OK(infl_cholesky_analyze(ctx, &full, NULL, &c2));
    CHECK_OK(infl_cholesky_factor(ctx, c1, &m.a, 0.0));
    CHECK_OK(infl_cholesky_factor(ctx, c2, &full, 0.0));
    for (i = 0; i < n; i++) b[i] = sin((double)i);
    CHECK_OK(infl_cholesky_solve(ctx, c1, 1, b, x1));
    CHECK_OK(infl_cholesky_solve(ctx, c2, 1, b, x2));
    for (i = 0; i < n; i++) CHECK_NEAR(x1[i], x2[i], 1e-13 * (1 + fabs(x1[i])));
    /* the analysis' own permutation, given back, reproduces the same factor size */
    infl_cholesky_get_stats(c1, &s1);
    memcpy(perm, c1->perm, sizeof(int32_t) * (size_t)n);
    infl_cholesky_defaults(&o);
    o.ordering = INFL_ORDER_GIVEN;
    o.permutation = perm;
    CHECK_OK(infl_cholesky_analyze(ctx, &m.a, &o, &c3));
    infl_cholesky_get_stats(c3, &s3);
    CHECK(s3.nnz_l == s1.nnz_l && s3.flops == s1.flops && s3.ordering_used == INFL_ORDER_GIVEN);
    infl_cholesky_free(ctx, c3);
    c3 = NULL;
    perm[5] = perm[6];
    CHECK_STATUS(infl_cholesky_analyze(ctx, &m.a, &o, &c3), INFL_ERR_INVALID_ARGUMENT);
    CHECK(c3 == NULL);
    CHECK(strstr(infl_ctx_message(ctx), "permutation[6]") != NULL);
    /* a matrix with another pattern size is refused by factor */
    CHECK_STATUS(infl_cholesky_factor(ctx, c1, &full, 0.0), INFL_ERR_INVALID_ARGUMENT);
    infl_cholesky_free(ctx, c1);
    infl_cholesky_free(ctx, c2);
    infl_sparse_free(ctx, &full);
    test_mat_free(ctx, &m);
    free(ri); free(ci); free(v); free(perm);
    infl_ctx_destroy(ctx);
}

/* dense kernels against naive loops, sizes across the register and cache
   blocks (8 x 4 tiles, KC = 256, NC = 192), square and packed syrk, panel potrf */
/* The AVX2 and AVX-512 kernels sum every entry the same way: the same gemm and syrk
   results bit for bit (all tile shapes: rows and columns not multiples of 8 or 4,
   k across the 256-step cache block); both agree with the portable kernels to rounding */
static void test_dense_kernel_isas_agree(void) {
    static const int ms[] = {1, 5, 8, 11, 16, 37, 200}, ns[] = {1, 3, 4, 7, 8, 9, 21, 200}, ks[] = {1, 6, 257};
    infl__rng rng;
    int have[3], mi, ni, ki, isa, compared = 0;
    infl__rng_seed(&rng, 11);
    for (isa = 0; isa < 3; isa++) {
        double c1 = 1.0, a1 = 1.0;
        have[isa] = infl__dense_gemm_nt_isa(isa, 1, 1, 1, &a1, 1, &a1, 1, &c1, 1);
        CHECK(have[isa] == infl__dense_syrk_ln_isa(isa, 1, 1, &a1, 1, &c1, 1));
    }
    CHECK(have[0]);
    for (mi = 0; mi < 7; mi++)
        for (ni = 0; ni < 8; ni++)
            for (ki = 0; ki < 3; ki++) {
                int m = ms[mi], n = ns[ni], k = ks[ki], i, lda = m + 5, ldb = n + 2, ldc = m + 1;
                size_t csz = (size_t)ldc * (size_t)n;
                double *a = malloc(sizeof(double) * (size_t)lda * (size_t)k);
                double *b = malloc(sizeof(double) * (size_t)ldb * (size_t)k);
                double *c[3], *s[3], err = 0.0;
                for (i = 0; i < lda * k; i++) a[i] = infl__rng_uniform(&rng) - 0.5;
                for (i = 0; i < ldb * k; i++) b[i] = infl__rng_uniform(&rng) - 0.5;
                for (isa = 0; isa < 3; isa++) {
                    c[isa] = malloc(sizeof(double) * csz);
                    s[isa] = malloc(sizeof(double) * (size_t)ldc * (size_t)m);
                }
                for (i = 0; i < (int)csz; i++) c[0][i] = infl__rng_uniform(&rng);
                for (i = 0; i < ldc * m; i++) s[0][i] = infl__rng_uniform(&rng);
                for (isa = 1; isa < 3; isa++) {
                    memcpy(c[isa], c[0], sizeof(double) * csz);
                    memcpy(s[isa], s[0], sizeof(double) * (size_t)ldc * (size_t)m);
                }
                for (isa = 0; isa < 3; isa++)
                    if (have[isa]) {
                        CHECK(infl__dense_gemm_nt_isa(isa, m, n, k, a, lda, b, ldb, c[isa], ldc));
                        CHECK(infl__dense_syrk_ln_isa(isa, m, k, a, lda, s[isa], ldc));
                    }
                if (have[1] && have[2]) {
                    CHECK_MSG(memcmp(c[1], c[2], sizeof(double) * csz) == 0, "gemm %d x %d x %d: AVX2 and AVX-512 differ", m, n, k);
                    CHECK_MSG(memcmp(s[1], s[2], sizeof(double) * (size_t)ldc * (size_t)m) == 0,
                              "syrk %d x %d: AVX2 and AVX-512 differ", m, k);
                    compared++;
                }
                for (isa = 1; isa < 3; isa++)
                    if (have[isa])
                        for (i = 0; i < (int)csz; i++) err = fmax(err, fabs(c[isa][i] - c[0][i]));
                CHECK_MSG(err < 1e-13 * (k + 1), "gemm %d x %d x %d: vector and portable kernels differ by %g", m, n, k, err);
                free(a);
                free(b);
                for (isa = 0; isa < 3; isa++) {
                    free(c[isa]);
                    free(s[isa]);
                }
            }
    if (have[1] && have[2]) CHECK(compared == 7 * 8 * 3);
}

static void test_dense_kernels(void) {
    static const int sizes[] = {1, 3, 8, 13, 200, 300, 530};
    infl__rng rng;
    int a_i, b_i, c_i;
    infl__rng_seed(&rng, 4);
    for (a_i = 0; a_i < 7; a_i++)
        for (b_i = 0; b_i < 7; b_i++)
            for (c_i = 0; c_i < 7; c_i += 2) {
                int m = sizes[a_i], n = sizes[b_i], k = sizes[c_i], i, j, p;
                int lda = m + 3, ldb = n + 1, ldc = m + 2;
                double *a, *b, *cc, *ref, *pk, err = 0.0;
                if ((double)m * n * k > 3e7) continue;
                a = malloc(sizeof(double) * (size_t)lda * (size_t)k);
                b = malloc(sizeof(double) * (size_t)ldb * (size_t)k);
                cc = malloc(sizeof(double) * (size_t)ldc * (size_t)n);
                ref = malloc(sizeof(double) * (size_t)ldc * (size_t)n);
                for (i = 0; i < lda * k; i++) a[i] = infl__rng_uniform(&rng) - 0.5;
                for (i = 0; i < ldb * k; i++) b[i] = infl__rng_uniform(&rng) - 0.5;
                for (i = 0; i < ldc * n; i++) cc[i] = ref[i] = infl__rng_uniform(&rng);
                infl__dense_gemm_nt(m, n, k, a, lda, b, ldb, cc, ldc);
                for (j = 0; j < n; j++)
                    for (i = 0; i < m; i++) {
                        double sum = 0.0;
                        for (p = 0; p < k; p++) sum += a[(size_t)p * lda + i] * b[(size_t)p * ldb + j];
                        err = fmax(err, fabs(ref[(size_t)j * ldc + i] - sum - cc[(size_t)j * ldc + i]));
                    }
                CHECK_MSG(err < 1e-12 * (k + 1), "gemm %d x %d x %d: error %g", m, n, k, err);
                if (m == n) { /* syrk, square and packed */
                    pk = malloc(sizeof(double) * ((size_t)n * (n + 1) / 2 + 1));
                    for (i = 0; i < ldc * n; i++) cc[i] = ref[i];
                    for (j = 0, p = 0; j < n; j++)
                        for (i = j; i < n; i++) pk[p++] = ref[(size_t)j * ldc + i];
                    infl__dense_syrk_ln(n, k, a, lda, cc, ldc);
                    infl__dense_syrk_ln(n, k, a, lda, pk, 0);
                    err = 0.0;
                    for (j = 0, p = 0; j < n; j++)
                        for (i = 0; i < n; i++) {
                            double sum = 0.0;
                            int q;
                            for (q = 0; q < k; q++) sum += a[(size_t)q * lda + i] * a[(size_t)q * lda + j];
                            if (i >= j) {
                                err = fmax(err, fabs(ref[(size_t)j * ldc + i] - sum - cc[(size_t)j * ldc + i]));
                                err = fmax(err, fabs(ref[(size_t)j * ldc + i] - sum - pk[p++]));
                            } else CHECK(cc[(size_t)j * ldc + i] == ref[(size_t)j * ldc + i]); /* upper untouched */
                        }
                    CHECK_MSG(err < 1e-12 * (k + 1), "syrk %d x %d: error %g", n, k, err);
                    free(pk);
                }
                free(a); free(b); free(cc); free(ref);
            }
    /* panel potrf of an m x n panel of an SPD matrix: L L^T reproduces it */
    {
        static const int ps[][2] = {{1, 1}, {9, 5}, {70, 70}, {300, 130}, {600, 290}};
        int t;
        for (t = 0; t < 5; t++) {
            int m = ps[t][0], n = ps[t][1], i, j, p, lda = m + 1;
            double *g = malloc(sizeof(double) * (size_t)m * (size_t)m), *f = malloc(sizeof(double) * (size_t)lda * (size_t)n);
            double err = 0.0;
            for (i = 0; i < m * m; i++) g[i] = 0.0;
            for (j = 0; j < m; j++)
                for (i = j; i < m; i++) {
                    double v = i == j ? m + 1.0 : infl__rng_uniform(&rng) - 0.5;
                    g[(size_t)j * m + i] = g[(size_t)i * m + j] = v;
                }
            for (j = 0; j < n; j++)
                for (i = 0; i < m; i++) f[(size_t)j * lda + i] = g[(size_t)j * m + i];
            CHECK(infl__dense_potrf_panel(m, n, f, lda) == -1);
            for (j = 0; j < n; j++)
                for (i = j; i < m; i++) {
                    double sum = 0.0;
                    for (p = 0; p <= j; p++) sum += f[(size_t)p * lda + i] * f[(size_t)p * lda + j];
                    err = fmax(err, fabs(sum - g[(size_t)j * m + i]));
                }
            CHECK_MSG(err < 1e-11 * m, "potrf panel %d x %d: error %g", m, n, err);
            free(g);
            free(f);
        }
    }
}

static const infl_test TESTS[] = {
    TEST(test_dense_kernels),
    TEST(test_dense_kernel_isas_agree),
    TEST(test_general_storage_and_given_permutation),
    TEST(test_threads_match_serial),
    TEST(test_large_fronts_threads_match_serial),
    TEST(test_update_stack_plan),
    TEST(test_dense_comparison_natural),
    TEST(test_dense_comparison_amd),
    TEST(test_dense_comparison_nd),
    TEST(test_dense_comparison_auto),
    TEST(test_not_positive_definite_column),
    TEST(test_singular_fails_at_zero_column),
    TEST(test_refactor_and_partial_solves),
    TEST(test_schur_complement),
    TEST(test_fem_grid_residual),
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
