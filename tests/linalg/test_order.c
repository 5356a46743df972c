/* tests of the fill-reducing orderings: valid permutations on awkward graphs,
   AMD fill against an exact minimum-degree oracle, nested dissection beats AMD
   on a large grid and keeps the unknowns of a vertex together, dense rows. */
#include "../harness.h"
#include "linalg/linalg.h"
#include "linalg/sparse.h"

static infl_ctx *ord_ctx(void) {
    infl_ctx *ctx = NULL;
    return infl_ctx_create(&ctx, NULL) == INFL_OK ? ctx : NULL;
}

/* symmetric matrix (lower) from an edge list, diagonal included */
static void edges_matrix(infl_ctx *ctx, int32_t n, int32_t ne, const int32_t *e, infl_sparse *a) {
    int32_t *r = malloc(sizeof(int32_t) * (size_t)(ne + n + 1)), *c = malloc(sizeof(int32_t) * (size_t)(ne + n + 1));
    double *v = malloc(sizeof(double) * (size_t)(ne + n + 1));
    int32_t k, cnt = 0;
    for (k = 0; k < n; k++) { r[cnt] = k; c[cnt] = k; v[cnt] = 1.0; cnt++; }
    for (k = 0; k < ne; k++) { r[cnt] = e[2 * k]; c[cnt] = e[2 * k + 1]; v[cnt] = 0.1; cnt++; }
    if (infl_sparse_from_triplets(ctx, n, n, cnt, r, c, v, 1, a) != INFL_OK) memset(a, 0, sizeof *a);
    free(r); free(c); free(v);
}

static int is_permutation(const int32_t *p, int32_t n) {
    char *seen = calloc((size_t)n + 1, 1);
    int32_t k, ok = 1;
    for (k = 0; k < n; k++) {
        if (p[k] < 0 || p[k] >= n || seen[p[k]]) ok = 0;
        else seen[p[k]] = 1;
    }
    free(seen);
    return ok;
}

static void check_orderings(infl_ctx *ctx, const infl_sparse *a, const char *what) {
    infl__graph g;
    int32_t *p = malloc(sizeof(int32_t) * (size_t)(a->num_rows + 1));
    CHECK_OK(infl__graph_from_sparse(ctx, a, &g));
    CHECK_OK(infl__order_amd(ctx, &g, p));
    CHECK_MSG(is_permutation(p, a->num_rows), "%s: AMD is not a permutation", what);
    CHECK_OK(infl__order_nd(ctx, &g, p));
    CHECK_MSG(is_permutation(p, a->num_rows), "%s: ND is not a permutation", what);
    infl__graph_free(ctx, &g);
    free(p);
}

static void test_awkward_graphs(void) {
    infl_ctx *ctx = ord_ctx();
    infl_sparse a;
    int32_t e[40000], n, k, ne;
    REQUIRE(ctx);
    memset(e, 0, sizeof e);
    /* empty, one vertex, no edges at all */
    edges_matrix(ctx, 0, 0, e, &a);
    check_orderings(ctx, &a, "n = 0");
    infl_sparse_free(ctx, &a);
    edges_matrix(ctx, 1, 0, e, &a);
    check_orderings(ctx, &a, "n = 1");
    infl_sparse_free(ctx, &a);
    edges_matrix(ctx, 500, 0, e, &a);
    check_orderings(ctx, &a, "diagonal");
    infl_sparse_free(ctx, &a);
    /* star (one dense row) + path, disconnected pieces, a clique */
    n = 3000;
    ne = 0;
    for (k = 1; k < 2000; k++) { e[2 * ne] = k; e[2 * ne + 1] = 0; ne++; }
    for (k = 2000; k + 1 < 2600; k++) { e[2 * ne] = k + 1; e[2 * ne + 1] = k; ne++; }
    for (k = 2600; k < 2660; k++) {
        int32_t j;
        for (j = 2600; j < k; j++) { e[2 * ne] = k; e[2 * ne + 1] = j; ne++; }
    }
    edges_matrix(ctx, n, ne, e, &a);
    check_orderings(ctx, &a, "star + path + clique + isolated");
    /* the dense row is ordered last by AMD */
    {
        infl__graph g;
        int32_t *p = malloc(sizeof(int32_t) * (size_t)n);
        CHECK_OK(infl__graph_from_sparse(ctx, &a, &g));
        CHECK_OK(infl__order_amd(ctx, &g, p));
        CHECK(p[n - 1] == 0);
        infl__graph_free(ctx, &g);
        free(p);
    }
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

/* exact minimum degree by explicit elimination (small n): nnz(L) oracle */
static long exact_md_nnz(const infl__graph *g) {
    int32_t n = g->n, s, i, j;
    unsigned char *adj = calloc((size_t)n * (size_t)n + 1, 1), *dead = calloc((size_t)n + 1, 1);
    long nnz = 0;
    int64_t p;
    for (i = 0; i < n; i++)
        for (p = g->xadj[i]; p < g->xadj[i + 1]; p++) adj[(size_t)i * n + g->adj[p]] = 1;
    for (s = 0; s < n; s++) {
        int32_t best = -1, bd = n + 1;
        for (i = 0; i < n; i++) {
            int32_t d = 0;
            if (dead[i]) continue;
            for (j = 0; j < n; j++) d += !dead[j] && adj[(size_t)i * n + j];
            if (d < bd) { bd = d; best = i; }
        }
        nnz += bd + 1;
        dead[best] = 1;
        for (i = 0; i < n; i++)
            if (!dead[i] && adj[(size_t)best * n + i])
                for (j = 0; j < n; j++)
                    if (j != i && !dead[j] && adj[(size_t)best * n + j]) adj[(size_t)i * n + j] = 1;
    }
    free(adj);
    free(dead);
    return nnz;
}

static void grid_edges(int32_t k, int32_t *e, int32_t *ne, int diag) {
    int32_t i, j;
    *ne = 0;
    for (j = 0; j < k; j++)
        for (i = 0; i < k; i++) {
            int32_t v = j * k + i;
            if (i + 1 < k) { e[2 * *ne] = v + 1; e[2 * *ne + 1] = v; (*ne)++; }
            if (j + 1 < k) { e[2 * *ne] = v + k; e[2 * *ne + 1] = v; (*ne)++; }
            if (diag && i + 1 < k && j + 1 < k) { e[2 * *ne] = v + k + 1; e[2 * *ne + 1] = v; (*ne)++; }
        }
}

static void test_amd_close_to_exact_minimum_degree(void) {
    infl_ctx *ctx = ord_ctx();
    int32_t k, ne, e[6000];
    REQUIRE(ctx);
    for (k = 4; k <= 24; k += 5) {
        infl_sparse a;
        infl__graph g;
        infl_cholesky *c = NULL;
        infl_cholesky_opts o;
        infl_cholesky_stats st;
        long exact;
        grid_edges(k, e, &ne, k % 2);
        edges_matrix(ctx, k * k, ne, e, &a);
        CHECK_OK(infl__graph_from_sparse(ctx, &a, &g));
        exact = exact_md_nnz(&g);
        infl_cholesky_defaults(&o);
        o.ordering = INFL_ORDER_AMD;
        CHECK_OK(infl_cholesky_analyze(ctx, &a, &o, &c));
        infl_cholesky_get_stats(c, &st);
        CHECK_MSG((double)st.nnz_l <= 1.10 * (double)exact, "k %d: AMD nnz(L) %lld, exact MD %ld", (int)k,
                  (long long)st.nnz_l, exact);
        infl_cholesky_free(ctx, c);
        infl__graph_free(ctx, &g);
        infl_sparse_free(ctx, &a);
    }
    infl_ctx_destroy(ctx);
}

/* 3 unknowns per vertex: ND orders the vertex graph (the 3 unknowns of a vertex
   stay consecutive) and on a 120 x 120 grid has less fill than AMD (flops) */
static void test_nd_blocks_and_quality(void) {
    infl_ctx *ctx = ord_ctx();
    int32_t k = 120, ne, nv = k * k, *e = malloc(sizeof(int32_t) * 2 * 3 * (size_t)nv);
    int32_t *eb = malloc(sizeof(int32_t) * 2 * (9 * 3 * (size_t)nv + 3 * (size_t)nv));
    infl_sparse a, b;
    infl_cholesky_opts o;
    infl_cholesky *c = NULL;
    infl_cholesky_stats s_amd, s_nd;
    int32_t q, x, y, nb = 0, i;
    REQUIRE(ctx);
    grid_edges(k, e, &ne, 1);
    edges_matrix(ctx, nv, ne, e, &a);
    infl_cholesky_defaults(&o);
    o.ordering = INFL_ORDER_AMD;
    CHECK_OK(infl_cholesky_analyze(ctx, &a, &o, &c));
    infl_cholesky_get_stats(c, &s_amd);
    infl_cholesky_free(ctx, c);
    o.ordering = INFL_ORDER_NESTED_DISSECTION;
    CHECK_OK(infl_cholesky_analyze(ctx, &a, &o, &c));
    infl_cholesky_get_stats(c, &s_nd);
    infl_cholesky_free(ctx, c);
    CHECK_MSG(s_nd.flops < 0.95 * s_amd.flops, "ND flops %g, AMD flops %g", s_nd.flops, s_amd.flops);
    /* block version on a smaller grid */
    k = 40;
    nv = k * k;
    grid_edges(k, e, &ne, 1);
    for (q = 0; q < ne; q++)
        for (x = 0; x < 3; x++)
            for (y = 0; y < 3; y++) {
                eb[2 * nb] = 3 * e[2 * q] + x;
                eb[2 * nb + 1] = 3 * e[2 * q + 1] + y;
                nb++;
            }
    for (q = 0; q < nv; q++) {
        eb[2 * nb] = 3 * q + 1; eb[2 * nb + 1] = 3 * q; nb++;
        eb[2 * nb] = 3 * q + 2; eb[2 * nb + 1] = 3 * q; nb++;
        eb[2 * nb] = 3 * q + 2; eb[2 * nb + 1] = 3 * q + 1; nb++;
    }
    edges_matrix(ctx, 3 * nv, nb, eb, &b);
    {
        infl__graph g;
        int32_t *p = malloc(sizeof(int32_t) * 3 * (size_t)nv);
        CHECK_OK(infl__graph_from_sparse(ctx, &b, &g));
        CHECK_OK(infl__order_nd(ctx, &g, p));
        CHECK(is_permutation(p, 3 * nv));
        for (i = 0; i < nv; i++) CHECK(p[3 * i] / 3 == p[3 * i + 1] / 3 && p[3 * i] / 3 == p[3 * i + 2] / 3);
        infl__graph_free(ctx, &g);
        free(p);
    }
    infl_sparse_free(ctx, &a);
    infl_sparse_free(ctx, &b);
    free(e);
    free(eb);
    infl_ctx_destroy(ctx);
}

/* nested dissection runs its separator tries and the two sides of large subgraphs as
   parallel tasks, each with a random stream drawn in a fixed order: the same
   permutation on 1 and 2 threads (a 150 x 150 grid: tries and parallel sides at the
   top levels) */
static void test_nd_same_on_any_thread_count(void) {
    infl_ctx *c1 = NULL, *c2 = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    REQUIRE(infl_ctx_create(&c1, &cfg) == INFL_OK);
    cfg.num_threads = 2;
    REQUIRE(infl_ctx_create(&c2, &cfg) == INFL_OK);
    int32_t k = 150, ne, nv = k * k, *e = malloc(sizeof(int32_t) * 2 * 3 * (size_t)nv);
    int32_t *p1 = malloc(sizeof(int32_t) * (size_t)nv), *p2 = malloc(sizeof(int32_t) * (size_t)nv);
    infl_sparse a;
    infl__graph g;
    grid_edges(k, e, &ne, 1);
    edges_matrix(c1, nv, ne, e, &a);
    REQUIRE(a.col_ptr);
    CHECK_OK(infl__graph_from_sparse(c1, &a, &g));
    CHECK_OK(infl__order_nd(c1, &g, p1));
    CHECK_OK(infl__order_nd(c2, &g, p2));
    CHECK(is_permutation(p1, nv));
    CHECK(memcmp(p1, p2, sizeof(int32_t) * (size_t)nv) == 0);
    infl__graph_free(c1, &g);
    infl_sparse_free(c1, &a);
    free(e); free(p1); free(p2);
    infl_ctx_destroy(c1);
    infl_ctx_destroy(c2);
}

/* tiny systems: n = 1 and n = 0 */
static void test_tiny_systems(void) {
    infl_ctx *ctx = ord_ctx();
    int32_t r = 0, c = 0;
    double v = 4.0, b = 2.0, x = 0.0;
    infl_sparse a;
    infl_cholesky *f = NULL;
    REQUIRE(ctx);
    CHECK_OK(infl_sparse_from_triplets(ctx, 1, 1, 1, &r, &c, &v, 1, &a));
    CHECK_OK(infl_cholesky_analyze(ctx, &a, NULL, &f));
    CHECK_OK(infl_cholesky_factor(ctx, f, &a, 0.0));
    CHECK_OK(infl_cholesky_solve(ctx, f, 1, &b, &x));
    CHECK_NEAR(x, 0.5, 1e-15);
    infl_cholesky_free(ctx, f);
    infl_sparse_free(ctx, &a);
    CHECK_OK(infl_sparse_from_triplets(ctx, 0, 0, 0, &r, &c, &v, 1, &a));
    CHECK_OK(infl_cholesky_analyze(ctx, &a, NULL, &f));
    CHECK_OK(infl_cholesky_factor(ctx, f, &a, 0.0));
    CHECK_OK(infl_cholesky_solve(ctx, f, 1, &b, &x));
    infl_cholesky_free(ctx, f);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_awkward_graphs),
    TEST(test_amd_close_to_exact_minimum_degree),
    TEST(test_nd_blocks_and_quality),
    TEST(test_nd_same_on_any_thread_count),
    TEST(test_tiny_systems),
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
