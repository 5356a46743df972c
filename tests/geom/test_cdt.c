/* Constrained Delaunay triangulation: validity on regular and degenerate inputs. */
#include "test_cdt_check.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    infl_ctx_create(&ctx, &cfg);
    return ctx;
}

typedef struct poly_domain { int n_outer; const double *outer; int nh; const double *const *holes; const int *hn; } poly_domain;
static int inside_domain(void *user, double x, double y) {
    const poly_domain *d = (const poly_domain *)user;
    int k;
    if (!infl__point_in_polygon(d->n_outer, d->outer, x, y)) return 0;
    for (k = 0; k < d->nh; k++)
        if (infl__point_in_polygon(d->hn[k], d->holes[k], x, y)) return 0;
    return 1;
}

/* random points: every edge locally Delaunay */
static void test_random_points_delaunay(void) {
    infl_ctx *ctx = ctx_new();
    infl__rng rng;
    int n = 20000, i;
    double *pts = (double *)malloc(sizeof(double) * 2 * (size_t)n);
    infl__pslg in;
    infl__cdt c;
    infl__mesh2d m;
    cdt_check_result r;
    infl__rng_seed(&rng, 7);
    for (i = 0; i < 2 * n; i++) pts[i] = infl__rng_uniform(&rng);
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = n;
    in.points = pts;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    r = cdt_check_mesh(&m);
    CHECK(r.ccw_ok);
    CHECK(r.manifold_ok);
    CHECK(r.delaunay_ok);
    CHECK(m.num_vertices == n);
    CHECK(r.euler == 1);
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    free(pts);
    infl_ctx_destroy(ctx);
}

/* lattice (co-circular everywhere), duplicates and near duplicates */
static void test_lattice_duplicates(void) {
    infl_ctx *ctx = ctx_new();
    int n = 60, i, j, k = 0;
    double *pts = (double *)malloc(sizeof(double) * 2 * (size_t)(n * n * 3));
    infl__pslg in;
    infl__cdt c;
    infl__mesh2d m;
    cdt_check_result r;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            pts[2 * k] = i; pts[2 * k + 1] = j; k++;
            pts[2 * k] = i; pts[2 * k + 1] = j; k++;               /* exact duplicate */
            pts[2 * k] = i + 1e-12; pts[2 * k + 1] = j - 1e-12; k++; /* near duplicate */
        }
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = k;
    in.points = pts;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK(c.report.merged_points == 2 * n * n);
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    r = cdt_check_mesh(&m);
    CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
    CHECK(m.num_vertices == n * n);
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    free(pts);
    infl_ctx_destroy(ctx);
}

/* square with a square hole, crossing diagonals, a segment through vertices */
static void test_constraints_and_holes(void) {
    infl_ctx *ctx = ctx_new();
    double pts[] = {0, 0, 10, 0, 10, 10, 0, 10,     /* outline 0..3 */
                    4, 4, 6, 4, 6, 6, 4, 6,         /* hole 4..7 */
                    1, 1, 9, 9, 1, 9, 9, 1,         /* two crossing segments 8..11 (pass the hole) */
                    1, 5, 2, 5, 3, 5, 0.5, 2};      /* collinear run 12..14, point 15 */
    int32_t segs[] = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4, 8, 9, 10, 11, 12, 14};
    const double *holes[1] = {pts + 8};
    int hn[1] = {4};
    poly_domain dom = {4, pts, 1, holes, hn};
    infl__pslg in;
    infl__cdt c;
    infl__mesh2d m;
    cdt_check_result r;
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = 16;
    in.points = pts;
    in.num_segments = 11;
    in.segments = segs;
    in.inside = inside_domain;
    in.inside_user = &dom;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK(c.report.crossings >= 1);     /* the diagonals cross the hole edges */
    CHECK(c.report.split_at_vertex >= 1); /* 12-14 passes through 13 */
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    r = cdt_check_mesh(&m);
    CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok && r.constrained_boundary_ok);
    CHECK_REL(r.area, 100.0 - 4.0, 1e-12);
    CHECK_MSG(r.euler == 0, "euler %lld", r.euler);
    {
        int s;
        for (s = 0; s < 11; s++) {
            if (s == 8 || s == 9) continue; /* diagonals: covered in pieces outside the hole only */
            CHECK(cdt_check_segment_covered(&m, pts + 2 * segs[2 * s], pts + 2 * segs[2 * s + 1]));
        }
    }
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    infl_ctx_destroy(ctx);
}

/* many random segments inside a box: crossings everywhere */
static void test_random_segments(void) {
    infl_ctx *ctx = ctx_new();
    infl__rng rng;
    int ns = 3000, i;
    double *pts = (double *)malloc(sizeof(double) * 2 * (size_t)(2 * ns + 4));
    int32_t *segs = (int32_t *)malloc(sizeof(int32_t) * 2 * (size_t)(ns + 4));
    infl__pslg in;
    infl__cdt c;
    infl__mesh2d m;
    cdt_check_result r;
    infl__rng_seed(&rng, 11);
    for (i = 0; i < ns; i++) {
        double x = infl__rng_uniform(&rng), y = infl__rng_uniform(&rng), a = 6.283 * infl__rng_uniform(&rng);
        double l = 0.05 * infl__rng_uniform(&rng);
        pts[4 * i] = x; pts[4 * i + 1] = y;
        pts[4 * i + 2] = x + l * cos(a); pts[4 * i + 3] = y + l * sin(a);
        segs[2 * i] = 2 * i; segs[2 * i + 1] = 2 * i + 1;
    }
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = 2 * ns;
    in.points = pts;
    in.num_segments = ns;
    in.segments = segs;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK(c.report.crossings > 100);
    /* keep every triangle not touching the super-triangle for the check */
    {
        int32_t t;
        for (t = 0; t < c.nt; t++) {
            const int32_t *v = c.tv + 3 * t;
            c.tdead[t] = (uint8_t)(v[0] < 3 || v[1] < 3 || v[2] < 3);
        }
    }
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    r = cdt_check_mesh(&m);
    CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
    for (i = 0; i < ns; i += 7) CHECK(cdt_check_segment_covered(&m, pts + 4 * i, pts + 4 * i + 2));
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    free(pts);
    free(segs);
    infl_ctx_destroy(ctx);
}


/* 10^5 random short segments (about 10^5 crossings) */
static void test_1e5_random_segments(void) {
    infl_ctx *ctx = ctx_new();
    infl__rng rng;
    int ns = 100000, i;
    double *pts = (double *)malloc(sizeof(double) * 4 * (size_t)ns);
    int32_t *segs = (int32_t *)malloc(sizeof(int32_t) * 2 * (size_t)ns);
    infl__pslg in;
    infl__cdt c;
    infl__mesh2d m;
    cdt_check_result r;
    infl__rng_seed(&rng, 12);
    for (i = 0; i < ns; i++) {
        double x = infl__rng_uniform(&rng), y = infl__rng_uniform(&rng), a = 6.283 * infl__rng_uniform(&rng);
        double l = 0.01 * infl__rng_uniform(&rng);
        pts[4 * i] = x; pts[4 * i + 1] = y;
        pts[4 * i + 2] = x + l * cos(a); pts[4 * i + 3] = y + l * sin(a);
        segs[2 * i] = 2 * i; segs[2 * i + 1] = 2 * i + 1;
    }
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = 2 * ns;
    in.points = pts;
    in.num_segments = ns;
    in.segments = segs;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK(c.report.crossings > 10000);
    {
        int32_t t;
        for (t = 0; t < c.nt; t++) {
            const int32_t *v = c.tv + 3 * t;
            c.tdead[t] = (uint8_t)(v[0] < 3 || v[1] < 3 || v[2] < 3);
        }
    }
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    r = cdt_check_mesh(&m);
    CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    free(pts);
    free(segs);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_1e5_random_segments),
    TEST(test_random_points_delaunay),
    TEST(test_lattice_duplicates),
    TEST(test_constraints_and_holes),
    TEST(test_random_segments),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
