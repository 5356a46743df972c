/* Delaunay refinement: angle bound, area bound, conformity, degenerate inputs, cap. */
#include "test_cdt_check.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    infl_ctx_create(&ctx, &cfg);
    return ctx;
}

typedef struct dom { int32_t nloops; const int32_t *start; const double *pts; } dom;
/* loop 0 = outline, others holes */
static int dom_inside(void *user, double x, double y) {
    const dom *d = (const dom *)user;
    int32_t k;
    if (!infl__point_in_polygon(d->start[1] - d->start[0], d->pts + 2 * d->start[0], x, y)) return 0;
    for (k = 1; k < d->nloops; k++)
        if (infl__point_in_polygon(d->start[k + 1] - d->start[k], d->pts + 2 * d->start[k], x, y)) return 0;
    return 1;
}

typedef struct geo {
    double *pts;
    int32_t *segs;
    int32_t np, ns, nloops;
    int32_t start[256];
} geo;
static void geo_loop(geo *g, int n, const double *xy) {
    int i;
    g->start[g->nloops++] = g->np;
    for (i = 0; i < n; i++) {
        g->pts[2 * (g->np + i)] = xy[2 * i];
        g->pts[2 * (g->np + i) + 1] = xy[2 * i + 1];
        g->segs[2 * g->ns] = g->np + i;
        g->segs[2 * g->ns + 1] = g->np + (i + 1) % n;
        g->ns++;
    }
    g->np += n;
    g->start[g->nloops] = g->np;
}
static void geo_circle(geo *g, double cx, double cy, double r, int n, int cw) {
    double *xy = (double *)malloc(sizeof(double) * 2 * (size_t)n);
    int i;
    for (i = 0; i < n; i++) {
        double a = (cw ? -1 : 1) * 6.283185307179586 * i / n;
        xy[2 * i] = cx + r * cos(a);
        xy[2 * i + 1] = cy + r * sin(a);
    }
    geo_loop(g, n, xy);
    free(xy);
}

typedef struct run_out { infl__mesh2d m; infl__cdt_report rep; infl_status st; } run_out;
static run_out run(infl_ctx *ctx, geo *g, double theta, double area) {
    run_out o;
    infl__pslg in;
    infl__cdt c;
    infl__refine_opts ro;
    dom d;
    memset(&o, 0, sizeof o);
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    d.nloops = g->nloops;
    d.start = g->start;
    d.pts = g->pts;
    in.num_points = g->np;
    in.points = g->pts;
    in.num_segments = g->ns;
    in.segments = g->segs;
    in.inside = dom_inside;
    in.inside_user = &d;
    o.st = infl__cdt_build(ctx, &in, &c);
    if (o.st) return o;
    infl__refine_defaults(&ro);
    ro.min_angle_deg = theta;
    ro.max_area = area;
    ro.max_steiner = 3000000;
    o.st = infl__cdt_refine(&c, &ro);
    if (!o.st) o.st = infl__cdt_extract(&c, NULL, NULL, &o.m);
    o.rep = c.report;
    infl__cdt_free(&c);
    return o;
}

static void check_valid(const run_out *o, const geo *g, double area_expected, long long euler) {
    cdt_check_result r = cdt_check_mesh(&o->m);
    int s;
    CHECK(r.ccw_ok);
    CHECK(r.manifold_ok);
    CHECK_MSG(r.delaunay_ok, "%d non-Delaunay edges", r.non_delaunay);
    CHECK(r.constrained_boundary_ok);
    CHECK_REL(r.area, area_expected, 1e-12);
    CHECK_MSG(r.euler == euler, "euler %lld, expected %lld", r.euler, euler);
    for (s = 0; s < g->ns; s += (g->ns > 400 ? 7 : 1))
        CHECK(cdt_check_segment_covered(&o->m, g->pts + 2 * g->segs[2 * s], g->pts + 2 * g->segs[2 * s + 1]));
}

static void test_square_circle_hole(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 1, 0, 1, 1, 0, 1};
    double thetas[] = {20, 25, 28, 30, 33};
    int k;
    for (k = 0; k < 5; k++) {
        geo g;
        run_out o;
        double hole_area;
        memset(&g, 0, sizeof g);
        g.pts = (double *)malloc(sizeof(double) * 2 * 300);
        g.segs = (int32_t *)malloc(sizeof(int32_t) * 2 * 300);
        geo_loop(&g, 4, sq);
        geo_circle(&g, 0.5, 0.5, 0.25, 100, 1);
        hole_area = fabs(infl__polygon_signed_area(100, g.pts + 8));
        o = run(ctx, &g, thetas[k], 1e-3);
        CHECK_OK(o.st);
        if (!o.st) {
            cdt_check_result r = cdt_check_mesh(&o.m);
            int32_t t;
            double amax = 0;
            check_valid(&o, &g, 1.0 - hole_area, 0);
            CHECK_MSG(r.min_angle >= thetas[k] - 1e-9, "theta %g: min angle %g", thetas[k], r.min_angle);
            for (t = 0; t < o.m.num_triangles; t++) {
                const int32_t *v = o.m.tri + 3 * t;
                const double *a = o.m.xy + 2 * v[0], *b = o.m.xy + 2 * v[1], *c = o.m.xy + 2 * v[2];
                double A = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
                if (A > amax) amax = A;
            }
            CHECK(amax <= 1e-3);
            /* no triangle in the hole */
            for (t = 0; t < o.m.num_triangles; t++) {
                const int32_t *v = o.m.tri + 3 * t;
                double cx = (o.m.xy[2 * v[0]] + o.m.xy[2 * v[1]] + o.m.xy[2 * v[2]]) / 3;
                double cy = (o.m.xy[2 * v[0] + 1] + o.m.xy[2 * v[1] + 1] + o.m.xy[2 * v[2] + 1]) / 3;
                if (infl__point_in_polygon(100, g.pts + 8, cx, cy)) { CHECK(!"triangle in hole"); break; }
            }
        }
        infl__mesh2d_free(ctx, &o.m);
        free(g.pts);
        free(g.segs);
    }
    infl_ctx_destroy(ctx);
}

/* thin wedges (1 and 5 degrees): terminates, small angles only at the tip */
static void test_small_angle_wedges(void) {
    infl_ctx *ctx = ctx_new();
    double degs[] = {1, 5};
    int k;
    for (k = 0; k < 2; k++) {
        geo g;
        run_out o;
        double a = degs[k] * 3.14159265358979 / 180, wedge[6];
        memset(&g, 0, sizeof g);
        g.pts = (double *)malloc(sizeof(double) * 2 * 16);
        g.segs = (int32_t *)malloc(sizeof(int32_t) * 2 * 16);
        wedge[0] = 0; wedge[1] = 0; wedge[2] = 1; wedge[3] = 0; wedge[4] = cos(a); wedge[5] = sin(a);
        geo_loop(&g, 3, wedge);
        o = run(ctx, &g, 30, 0);
        CHECK_OK(o.st);
        if (!o.st) {
            check_valid(&o, &g, 0.5 * sin(a), 1);
            CHECK(o.rep.small_input_angles >= 1);
        }
        infl__mesh2d_free(ctx, &o.m);
        free(g.pts);
        free(g.segs);
    }
    infl_ctx_destroy(ctx);
}

/* 100 holes in a square */
static void test_hundred_holes(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 10, 0, 10, 10, 0, 10};
    geo g;
    run_out o;
    int i, j;
    double holes = 0;
    memset(&g, 0, sizeof g);
    g.pts = (double *)malloc(sizeof(double) * 2 * 2000);
    g.segs = (int32_t *)malloc(sizeof(int32_t) * 2 * 2000);
    geo_loop(&g, 4, sq);
    for (i = 0; i < 10; i++)
        for (j = 0; j < 10; j++) {
            geo_circle(&g, 0.5 + i, 0.5 + j, 0.2 + 0.02 * ((i + j) % 5), 12, 0);
            holes += fabs(infl__polygon_signed_area(12, g.pts + 2 * g.start[g.nloops - 1]));
        }
    o = run(ctx, &g, 28, 0);
    CHECK_OK(o.st);
    if (!o.st) {
        cdt_check_result r = cdt_check_mesh(&o.m);
        check_valid(&o, &g, 100 - holes, 1 - 100);
        CHECK(r.min_angle >= 28 - 1e-9);
    }
    infl__mesh2d_free(ctx, &o.m);
    free(g.pts);
    free(g.segs);
    infl_ctx_destroy(ctx);
}

/* nearly collinear overlapping segments, collinear runs and crossing fuse lines */
static void test_near_collinear_overlaps(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 4, 0, 4, 4, 0, 4};
    geo g;
    run_out o;
    int i;
    memset(&g, 0, sizeof g);
    g.pts = (double *)malloc(sizeof(double) * 2 * 200);
    g.segs = (int32_t *)malloc(sizeof(int32_t) * 2 * 200);
    geo_loop(&g, 4, sq);
    /* segments along y = 2 with tiny offsets, overlapping */
    for (i = 0; i < 6; i++) {
        double y = 2 + (i % 3) * 1e-13, x0 = 0.3 + 0.4 * i, x1 = x0 + 1.0;
        g.pts[2 * g.np] = x0; g.pts[2 * g.np + 1] = y;
        g.pts[2 * g.np + 2] = x1 > 3.9 ? 3.9 : x1; g.pts[2 * g.np + 3] = y + 1e-14 * i;
        g.segs[2 * g.ns] = g.np; g.segs[2 * g.ns + 1] = g.np + 1;
        g.np += 2;
        g.ns++;
    }
    /* collinear run of points on x = 1 with a segment over them */
    for (i = 0; i < 5; i++) { g.pts[2 * g.np] = 1; g.pts[2 * g.np + 1] = 0.5 + 0.25 * i; g.np++; }
    g.segs[2 * g.ns] = g.np - 5; g.segs[2 * g.ns + 1] = g.np - 1; g.ns++;
    o = run(ctx, &g, 28, 0.05);
    CHECK_OK(o.st);
    if (!o.st) {
        cdt_check_result r = cdt_check_mesh(&o.m);
        CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
        CHECK_REL(r.area, 16.0, 1e-12);
    }
    infl__mesh2d_free(ctx, &o.m);
    free(g.pts);
    free(g.segs);
    infl_ctx_destroy(ctx);
}

/* the Steiner cap returns an error instead of running on */
static void test_steiner_cap(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 1, 0, 1, 1, 0, 1};
    infl__pslg in;
    infl__cdt c;
    infl__refine_opts ro;
    int32_t segs[] = {0, 1, 1, 2, 2, 3, 3, 0};
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = 4;
    in.points = sq;
    in.num_segments = 4;
    in.segments = segs;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    infl__refine_defaults(&ro);
    ro.max_area = 1e-7;
    ro.max_steiner = 1000;
    CHECK_STATUS(infl__cdt_refine(&c, &ro), INFL_ERR_NOT_CONVERGED);
    CHECK(strstr(infl_ctx_message(ctx), "Steiner") != NULL);
    infl__cdt_free(&c);
    ro.min_angle_deg = 40;
    memset(&c, 0, sizeof c);
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    CHECK_STATUS(infl__cdt_refine(&c, &ro), INFL_ERR_INVALID_ARGUMENT);
    infl__cdt_free(&c);
    infl_ctx_destroy(ctx);
}

/* sizing callback: edges shorter than h(x, y) */
static double size_grad(void *user, double x, double y) { (void)user; (void)y; return 0.02 + 0.2 * x; }
static void test_size_function(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 1, 0, 1, 1, 0, 1};
    int32_t segs[] = {0, 1, 1, 2, 2, 3, 3, 0};
    infl__pslg in;
    infl__cdt c;
    infl__refine_opts ro;
    infl__mesh2d m;
    int32_t t, bad = 0;
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = 4; in.points = sq; in.num_segments = 4; in.segments = segs;
    CHECK_OK(infl__cdt_build(ctx, &in, &c));
    infl__refine_defaults(&ro);
    ro.size = size_grad;
    CHECK_OK(infl__cdt_refine(&c, &ro));
    CHECK_OK(infl__cdt_extract(&c, NULL, NULL, &m));
    for (t = 0; t < m.num_triangles; t++) {
        const int32_t *v = m.tri + 3 * t;
        int k;
        double cx = 0, cy = 0, lmax = 0;
        for (k = 0; k < 3; k++) {
            const double *p = m.xy + 2 * v[k], *q = m.xy + 2 * v[(k + 1) % 3];
            lmax = fmax(lmax, hypot(q[0] - p[0], q[1] - p[1]));
            cx += p[0] / 3; cy += p[1] / 3;
        }
        if (lmax > size_grad(NULL, cx, cy) * (1 + 1e-12)) bad++;
    }
    CHECK(bad == 0);
    CHECK(m.num_triangles > 500);
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    infl_ctx_destroy(ctx);
}


/* random crossing segments inside a square, a point lattice, a tiny 6-point knot:
   refinement terminates with a valid mesh */
static void test_degenerate_refine(void) {
    infl_ctx *ctx = ctx_new();
    double sq[] = {0, 0, 1, 0, 1, 1, 0, 1};
    geo g;
    run_out o;
    infl__rng rng;
    int i, j;
    memset(&g, 0, sizeof g);
    g.pts = (double *)malloc(sizeof(double) * 2 * 2000);
    g.segs = (int32_t *)malloc(sizeof(int32_t) * 2 * 2000);
    geo_loop(&g, 4, sq);
    infl__rng_seed(&rng, 99);
    for (i = 0; i < 150; i++) {
        double x = 0.05 + 0.9 * infl__rng_uniform(&rng), y = 0.05 + 0.9 * infl__rng_uniform(&rng);
        double a = 6.283 * infl__rng_uniform(&rng), l = 0.2 * infl__rng_uniform(&rng);
        double x2 = fmin(0.99, fmax(0.01, x + l * cos(a))), y2 = fmin(0.99, fmax(0.01, y + l * sin(a)));
        g.pts[2 * g.np] = x; g.pts[2 * g.np + 1] = y; g.pts[2 * g.np + 2] = x2; g.pts[2 * g.np + 3] = y2;
        g.segs[2 * g.ns] = g.np; g.segs[2 * g.ns + 1] = g.np + 1;
        g.np += 2; g.ns++;
    }
    for (i = 1; i < 20; i++)
        for (j = 1; j < 20; j++) { g.pts[2 * g.np] = i / 20.0; g.pts[2 * g.np + 1] = j / 20.0; g.np++; }
    /* six points: nearly collinear triple, two crossing segments meeting near a vertex */
    {
        double six[] = {0.3, 0.3, 0.7, 0.3000000000001, 0.5, 0.29999999999995, 0.5, 0.1, 0.5, 0.5, 0.50000000001, 0.3};
        int32_t b = g.np;
        for (i = 0; i < 6; i++) { g.pts[2 * g.np] = six[2 * i]; g.pts[2 * g.np + 1] = six[2 * i + 1]; g.np++; }
        g.segs[2 * g.ns] = b; g.segs[2 * g.ns + 1] = b + 1; g.ns++;
        g.segs[2 * g.ns] = b + 3; g.segs[2 * g.ns + 1] = b + 4; g.ns++;
        g.segs[2 * g.ns] = b + 2; g.segs[2 * g.ns + 1] = b + 5; g.ns++;
    }
    o = run(ctx, &g, 28, 0);
    CHECK_OK(o.st);
    if (!o.st) {
        cdt_check_result r = cdt_check_mesh(&o.m);
        CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok && r.constrained_boundary_ok);
        CHECK_REL(r.area, 1.0, 1e-12);
        CHECK(o.rep.crossings > 10);
        CHECK(r.min_angle >= 28 - 1e-9 || o.rep.small_input_angles > 0);
    }
    infl__mesh2d_free(ctx, &o.m);
    free(g.pts);
    free(g.segs);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_degenerate_refine),
    TEST(test_square_circle_hole),
    TEST(test_small_angle_wedges),
    TEST(test_hundred_holes),
    TEST(test_near_collinear_overlaps),
    TEST(test_steiner_cap),
    TEST(test_size_function),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
