/* tests of geom/bvh.c and bvh_closest.c: the closest point on a triangle against dense
   sampling; BVH queries against brute force over every triangle (10^4 random queries on a
   bumpy open surface with holes and on a closed one); boundary flags; polylines against
   brute force; empty inputs and bad input. */
#include "../harness.h"
#include "geom/geom.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    return infl_ctx_create(&ctx, &cfg) == INFL_OK ? ctx : NULL;
}

static double dist3(const double *a, const double *b) {
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

static void test_triangle_kernel_against_sampling(void) {
    infl__rng rng;
    int k, bad = 0;
    infl__rng_seed(&rng, 3);
    for (k = 0; k < 300; k++) {
        double a[3], b[3], c[3], p[3], q[3], bary[3], best = INFINITY, recon[3];
        int i, j, region;
        for (i = 0; i < 3; i++) {
            a[i] = infl__rng_normal(&rng);
            b[i] = infl__rng_normal(&rng);
            c[i] = infl__rng_normal(&rng);
            p[i] = 2 * infl__rng_normal(&rng);
        }
        region = infl__closest_point_triangle(p, a, b, c, q, bary);
        for (i = 0; i <= 200; i++)
            for (j = 0; i + j <= 200; j++) {
                double u = i / 200.0, v = j / 200.0, s[3], d;
                int t;
                for (t = 0; t < 3; t++) s[t] = a[t] + u * (b[t] - a[t]) + v * (c[t] - a[t]);
                d = dist3(s, p);
                if (d < best) best = d;
            }
        for (i = 0; i < 3; i++) recon[i] = bary[0] * a[i] + bary[1] * b[i] + bary[2] * c[i];
        /* never farther than a sample; never closer than the sampling resolution allows */
        if (!(dist3(q, p) <= best + 1e-12 && dist3(q, p) >= best - 0.05) || dist3(recon, q) > 1e-12 ||
            bary[0] < -1e-12 || bary[1] < -1e-12 || bary[2] < -1e-12 || fabs(bary[0] + bary[1] + bary[2] - 1) > 1e-12)
            bad++;
        if (region >= 1 && region <= 3) CHECK(bary[region - 1] == 1.0);
        if (region >= 4) CHECK(bary[(region - 4 + 2) % 3] == 0.0);
    }
    CHECK_MSG(bad == 0, "%d of 300 triangles: kernel disagrees with sampling", bad);
    {
        /* degenerate triangles: a segment and a point */
        double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {2, 0, 0}, p[3] = {0.5, 1, 0}, q[3], bary[3];
        infl__closest_point_triangle(p, a, b, c, q, bary);
        CHECK_NEAR(q[0], 0.5, 1e-15);
        CHECK_NEAR(q[1], 0, 1e-15);
        infl__closest_point_triangle(p, a, a, a, q, bary);
        CHECK(q[0] == 0 && q[1] == 0);
    }
}

/* bumpy height field over an n x n grid with the cells in `holes` removed */
static void make_surface(infl_ctx *ctx, int n, int with_holes, infl_mesh *m) {
    int i, j, k = 0, w = n + 1;
    memset(m, 0, sizeof *m);
    m->num_vertices = w * w;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)(w * w));
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 6 * (size_t)(n * n));
    for (j = 0; j < w; j++)
        for (i = 0; i < w; i++) {
            double *p = m->vertices + 3 * (j * w + i), x = (double)i / n, y = (double)j / n;
            p[0] = x + 0.01 * sin(37 * y);
            p[1] = y;
            p[2] = 0.2 * sin(6 * x) * cos(5 * y);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * w + i, b = a + 1, c = a + w + 1, d = a + w;
            int32_t *t;
            if (with_holes && ((i / 4) % 3 == 1) && ((j / 4) % 3 == 1)) continue;
            t = m->triangles + 6 * k++;
            t[0] = a; t[1] = b; t[2] = c;
            t[3] = a; t[4] = c; t[5] = d;
        }
    m->num_triangles = 2 * k;
}

typedef struct brute_result { double d; int32_t face; int on_boundary; } brute_result;

static brute_result brute_closest(const infl_mesh *m, const uint8_t *edge_boundary_bits, const uint8_t *vertex_boundary,
                                  const double *q) {
    brute_result r = {INFINITY, -1, 0};
    int32_t f;
    for (f = 0; f < m->num_triangles; f++) {
        const int32_t *t = m->triangles + 3 * f;
        double pt[3], bary[3], d;
        int region = infl__closest_point_triangle(q, m->vertices + 3 * t[0], m->vertices + 3 * t[1], m->vertices + 3 * t[2], pt, bary);
        d = dist3(pt, q);
        if (d < r.d) {
            r.d = d;
            r.face = f;
            r.on_boundary = region >= 1 && region <= 3 ? vertex_boundary[t[region - 1]]
                                                        : (region >= 4 ? (edge_boundary_bits[f] >> (region - 4)) & 1 : 0);
        }
    }
    return r;
}

static void check_against_brute_force(infl_ctx *ctx, const infl_mesh *m, int queries, uint64_t seed) {
    infl_mesh_bvh *bvh = NULL;
    infl__mesh_topology t;
    uint8_t *ebits, *vb;
    infl__rng rng;
    int k, bad_d = 0, bad_b = 0, bad_p = 0, boundary_hits = 0;
    int32_t f, v;
    REQUIRE(infl_mesh_bvh_build(ctx, m, &bvh) == INFL_OK);
    REQUIRE(infl__mesh_topology_build(ctx, m, &t) == INFL_OK);
    ebits = (uint8_t *)calloc((size_t)m->num_triangles + 1, 1);
    vb = (uint8_t *)calloc((size_t)m->num_vertices + 1, 1);
    for (f = 0; f < m->num_triangles; f++) /* boundary edges from the half-edge counts (independent of the tree's flags) */
        for (v = 0; v < 3; v++)
            if (t.edge_count[t.halfedge_edge[3 * f + v]] == 1) {
                ebits[f] |= (uint8_t)(1u << v);
                vb[m->triangles[3 * f + v]] = 1;
                vb[m->triangles[3 * f + (v + 1) % 3]] = 1;
            }
    infl__rng_seed(&rng, seed);
    for (k = 0; k < queries; k++) {
        double q[3], recon[3];
        infl_closest_point cp;
        brute_result br;
        int i;
        q[0] = -0.3 + 1.6 * infl__rng_uniform(&rng);
        q[1] = -0.3 + 1.6 * infl__rng_uniform(&rng);
        q[2] = -0.6 + 1.2 * infl__rng_uniform(&rng);
        infl_mesh_bvh_closest(bvh, q, &cp);
        br = brute_closest(m, ebits, vb, q);
        if (fabs(cp.distance - br.d) > 1e-14 * (1 + br.d)) bad_d++;
        for (i = 0; i < 3; i++)
            recon[i] = cp.bary[0] * m->vertices[3 * m->triangles[3 * cp.face] + i] +
                       cp.bary[1] * m->vertices[3 * m->triangles[3 * cp.face + 1] + i] +
                       cp.bary[2] * m->vertices[3 * m->triangles[3 * cp.face + 2] + i];
        if (dist3(recon, cp.point) > 1e-12 || fabs(dist3(cp.point, q) - cp.distance) > 1e-12) bad_p++;
        if (cp.on_boundary != br.on_boundary) bad_b++;
        boundary_hits += cp.on_boundary;
    }
    CHECK_MSG(bad_d == 0, "%d of %d distances differ from brute force", bad_d, queries);
    CHECK_MSG(bad_p == 0, "%d of %d points or barycentrics inconsistent", bad_p, queries);
    CHECK_MSG(bad_b == 0, "%d of %d boundary flags differ from brute force", bad_b, queries);
    if (t.num_boundary_edges > 0) CHECK(boundary_hits > queries / 20); /* the test exercises boundaries */
    free(ebits);
    free(vb);
    infl__mesh_topology_free(ctx, &t);
    infl_mesh_bvh_free(ctx, bvh);
}

static void test_bvh_against_brute_force_open(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    REQUIRE(ctx);
    make_surface(ctx, 36, 1, &m);
    check_against_brute_force(ctx, &m, 10000, 11);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_bvh_against_brute_force_closed(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    int32_t i, j, n = 30, k = 0;
    REQUIRE(ctx);
    /* a UV sphere-like closed surface: two caps joined (poles are vertices 0 and 1) */
    memset(&m, 0, sizeof m);
    m.num_vertices = 2 + n * (n - 1);
    m.vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m.num_vertices);
    m.triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)(2 * n * (n - 1)));
    m.vertices[0] = 0.5; m.vertices[1] = 0.5; m.vertices[2] = 0.5;
    m.vertices[3] = 0.5; m.vertices[4] = 0.5; m.vertices[5] = -0.5;
    for (j = 1; j < n; j++)
        for (i = 0; i < n; i++) {
            double th = 3.14159265358979 * j / n, ph = 2 * 3.14159265358979 * i / n, *p = m.vertices + 3 * (2 + (j - 1) * n + i);
            p[0] = 0.5 + 0.5 * sin(th) * cos(ph);
            p[1] = 0.5 + 0.5 * sin(th) * sin(ph);
            p[2] = 0.5 * cos(th) * (1 + 0.1 * sin(3 * ph));
        }
    for (i = 0; i < n; i++) {
        int32_t a = 2 + i, b = 2 + (i + 1) % n, c = 2 + (n - 2) * n + i, d = 2 + (n - 2) * n + (i + 1) % n;
        int32_t *t = m.triangles + 3 * k;
        t[0] = 0; t[1] = a; t[2] = b;
        t[3] = 1; t[4] = d; t[5] = c;
        k += 2;
        for (j = 1; j < n - 1; j++) {
            int32_t p00 = 2 + (j - 1) * n + i, p01 = 2 + (j - 1) * n + (i + 1) % n, p10 = 2 + j * n + i, p11 = 2 + j * n + (i + 1) % n;
            t = m.triangles + 3 * k;
            t[0] = p00; t[1] = p10; t[2] = p11;
            t[3] = p00; t[4] = p11; t[5] = p01;
            k += 2;
        }
    }
    m.num_triangles = k;
    {
        infl_mesh_report r;
        CHECK_OK(infl_mesh_check(ctx, &m, &r));
        CHECK(r.is_closed_manifold && r.euler_characteristic == 2);
    }
    check_against_brute_force(ctx, &m, 10000, 12);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_bvh_boundary_flags(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_bvh *bvh = NULL;
    infl_closest_point cp;
    double q1[3] = {0.6, -1, 0.3}, q2[3] = {-1, -1, 0}, q3[3] = {0.6, 0.4, 1}, q4[3] = {0.26, 0.24, 0.0};
    REQUIRE(ctx);
    make_surface(ctx, 4, 0, &m);
    {
        int32_t i;
        for (i = 0; i < m.num_vertices; i++) { m.vertices[3 * i] = (i % 5) / 4.0; m.vertices[3 * i + 2] = 0; } /* flat */
    }
    CHECK_OK(infl_mesh_bvh_build(ctx, &m, &bvh));
    infl_mesh_bvh_closest(bvh, q1, &cp); /* below the edge y = 0: on a boundary edge */
    CHECK(cp.on_boundary == 1 && cp.edge[0] >= 0 && cp.vertex == -1);
    CHECK_NEAR(cp.point[1], 0, 1e-15);
    CHECK_NEAR(cp.distance, sqrt(1 + 0.09), 1e-14);
    infl_mesh_bvh_closest(bvh, q2, &cp); /* nearest the corner vertex 0 */
    CHECK(cp.on_boundary == 1 && cp.vertex == 0);
    infl_mesh_bvh_closest(bvh, q3, &cp); /* above the interior */
    CHECK(cp.on_boundary == 0 && cp.vertex == -1 && cp.edge[0] == -1);
    CHECK_NEAR(cp.distance, 1, 1e-14);
    infl_mesh_bvh_closest(bvh, q4, &cp); /* on an interior vertex (0.25, 0.25) */
    CHECK(cp.on_boundary == 0);
    infl_mesh_bvh_free(ctx, bvh);
    /* bad input: NaN vertex, index out of range; empty mesh answers "none" */
    m.vertices[5] = NAN;
    CHECK_STATUS(infl_mesh_bvh_build(ctx, &m, &bvh), INFL_ERR_INVALID_ARGUMENT);
    CHECK(bvh == NULL);
    m.vertices[5] = 0;
    m.triangles[0] = -1;
    CHECK_STATUS(infl_mesh_bvh_build(ctx, &m, &bvh), INFL_ERR_INVALID_ARGUMENT);
    m.triangles[0] = 0;
    m.num_triangles = 0;
    CHECK_OK(infl_mesh_bvh_build(ctx, &m, &bvh));
    infl_mesh_bvh_closest(bvh, q1, &cp);
    CHECK(cp.face == -1 && isinf(cp.distance));
    infl_mesh_bvh_free(ctx, bvh);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_polylines_against_brute_force(void) {
    infl_ctx *ctx = new_ctx();
    infl_polyline_bvh *bvh = NULL;
    infl__rng rng;
    int32_t offsets[41], closed[40], k, npts = 0, bad = 0, bad_param = 0;
    double *points;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 21);
    points = (double *)malloc(sizeof(double) * 3 * 40 * 60);
    offsets[0] = 0;
    for (k = 0; k < 40; k++) { /* random walks of 0..59 points, some closed */
        int32_t n = k == 3 ? 0 : (k == 4 ? 1 : 1 + (int32_t)(infl__rng_next(&rng) % 59)), i;
        double p[3] = {infl__rng_uniform(&rng), infl__rng_uniform(&rng), infl__rng_uniform(&rng)};
        for (i = 0; i < n; i++, npts++) {
            int c;
            for (c = 0; c < 3; c++) {
                p[c] += 0.05 * infl__rng_normal(&rng);
                points[3 * npts + c] = p[c];
            }
        }
        offsets[k + 1] = npts;
        closed[k] = k % 3 == 0;
    }
    REQUIRE(infl_polyline_bvh_build(ctx, 40, offsets, points, closed, &bvh) == INFL_OK);
    for (k = 0; k < 10000; k++) {
        double q[3] = {-0.5 + 2 * infl__rng_uniform(&rng), -0.5 + 2 * infl__rng_uniform(&rng), -0.5 + 2 * infl__rng_uniform(&rng)};
        double best = INFINITY, recon[3];
        infl_polyline_closest cp;
        int32_t l, i, c;
        for (l = 0; l < 40; l++) {
            int32_t n = offsets[l + 1] - offsets[l], segs = n == 1 ? 1 : n - 1 + (closed[l] && n >= 3);
            for (i = 0; i < segs && n > 0; i++) {
                double pt[3];
                const double *a = points + 3 * (offsets[l] + i), *b = points + 3 * (offsets[l] + (n == 1 ? 0 : (i + 1) % n));
                infl__closest_point_segment(q, a, b, pt);
                if (dist3(pt, q) < best) best = dist3(pt, q);
            }
        }
        infl_polyline_bvh_closest(bvh, q, &cp);
        if (fabs(cp.distance - best) > 1e-14) bad++;
        {
            int32_t n = offsets[cp.polyline + 1] - offsets[cp.polyline];
            const double *a = points + 3 * (offsets[cp.polyline] + cp.segment),
                         *b = points + 3 * (offsets[cp.polyline] + (n == 1 ? 0 : (cp.segment + 1) % n));
            for (c = 0; c < 3; c++) recon[c] = (1 - cp.t) * a[c] + cp.t * b[c];
            if (dist3(recon, cp.point) > 1e-12 || cp.t < 0 || cp.t > 1) bad_param++;
        }
    }
    CHECK_MSG(bad == 0, "%d of 10^4 polyline distances differ from brute force", bad);
    CHECK_MSG(bad_param == 0, "%d of 10^4 polyline parameters inconsistent", bad_param);
    infl_polyline_bvh_free(ctx, bvh);
    offsets[5] = offsets[4] - 1; /* decreasing offsets are refused */
    CHECK_STATUS(infl_polyline_bvh_build(ctx, 40, offsets, points, closed, &bvh), INFL_ERR_INVALID_ARGUMENT);
    CHECK_OK(infl_polyline_bvh_build(ctx, 0, offsets, NULL, NULL, &bvh));
    {
        double q[3] = {0, 0, 0};
        infl_polyline_closest cp;
        infl_polyline_bvh_closest(bvh, q, &cp);
        CHECK(cp.polyline == -1 && isinf(cp.distance));
    }
    infl_polyline_bvh_free(ctx, bvh);
    free(points);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_triangle_kernel_against_sampling), TEST(test_bvh_against_brute_force_open),
        TEST(test_bvh_against_brute_force_closed), TEST(test_bvh_boundary_flags), TEST(test_polylines_against_brute_force),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
