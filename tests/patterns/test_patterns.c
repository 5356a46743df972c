/* tests of patterns: the family table, the curves of one cell (each family's
   defining formula), the mirrored 2x2 cell, the Voronoi construction, the
   periodic cell meshes. */
#include "../harness.h"
#include "patterns/patterns.h"
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double seg_dist(const double *p, const double *a, const double *b) {
    double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy, t;
    t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    return hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}
/* distance from p to the curves of kinds FUSE/HOLE/FUSED_REGION */
static double curves_dist(const infl_curve_set *cs, const double *p) {
    double best = INFINITY;
    int k, i;
    for (k = 1; k < cs->num_curves; k++) {
        const infl_curve *c = &cs->curves[k];
        int n = c->closed ? c->num_points : c->num_points - 1;
        for (i = 0; i < n; i++) {
            double d = seg_dist(p, c->points + 2 * i, c->points + 2 * ((i + 1) % c->num_points));
            if (d < best) best = d;
        }
    }
    return best;
}

static void test_family_table(void) {
    const char *names[] = {"tubes", "cosine", "dash", "elliptic_holes", "voronoi", "three_star"};
    int i;
    CHECK(infl_pattern_family_count() == 6);
    for (i = 0; i < 6; i++) {
        const infl_pattern_family *f = infl_pattern_family_find(names[i]);
        REQUIRE(f != NULL);
        CHECK(strcmp(f->name, names[i]) == 0);
        CHECK(f->num_params >= 1 && f->num_params <= 3);
    }
    CHECK(infl_pattern_family_find("nonsense") == NULL);
    CHECK_NEAR(infl_pattern_family_find("cosine")->upper[0], 0.9, 0);
    CHECK_NEAR(infl_pattern_family_find("dash")->upper[0], M_PI / 4, 1e-15);
    CHECK_NEAR(infl_pattern_family_find("elliptic_holes")->lower[1], 0.02, 0);
    CHECK_NEAR(infl_pattern_family_find("three_star")->aspect, sqrt(3.0), 1e-15);
}

static void test_params_checked(void) {
    infl_ctx *ctx = NULL;
    infl_curve_set cs;
    double bad[3] = {0.95, 0, 0}, nan_[3] = {NAN, 0, 0};
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    CHECK_STATUS(infl_pattern_cell_curves(ctx, infl_pattern_family_find("cosine"), bad, 5, 0, &cs), INFL_ERR_OUT_OF_BOUNDS);
    CHECK(strstr(infl_ctx_message(ctx), "A") != NULL);
    CHECK(cs.num_curves == 0);
    CHECK_STATUS(infl_pattern_cell_curves(ctx, infl_pattern_family_find("cosine"), nan_, 5, 0, &cs), INFL_ERR_OUT_OF_BOUNDS);
    bad[0] = 1.5;
    CHECK_STATUS(infl_pattern_cell_curves(ctx, infl_pattern_family_find("voronoi"), bad, 5, 0, &cs), INFL_ERR_OUT_OF_BOUNDS);
    infl_ctx_destroy(ctx);
}

static void test_cell_curve_formulas(void) {
    infl_ctx *ctx = NULL;
    infl_curve_set cs;
    double h = 5.0, p[3];
    int i;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    /* cosine: x = (A h/2) cos(2 pi y / h), ends on the top and bottom sides */
    p[0] = 0.6;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("cosine"), p, h, 0.1, &cs));
    REQUIRE(cs.num_curves == 2);
    CHECK(cs.curves[0].kind == INFL_CURVE_OUTLINE && cs.curves[0].num_points == 4);
    CHECK(cs.curves[1].kind == INFL_CURVE_FUSE && cs.curves[1].num_points > 40);
    for (i = 0; i < cs.curves[1].num_points; i++) {
        double x = cs.curves[1].points[2 * i], y = cs.curves[1].points[2 * i + 1];
        CHECK_NEAR(x, 0.5 * 0.6 * h * cos(2 * M_PI * y / h), 1e-12);
    }
    CHECK_NEAR(cs.curves[1].points[1], -2.5, 0);
    CHECK_NEAR(cs.curves[1].points[2 * cs.curves[1].num_points - 1], 2.5, 0);
    infl_curve_set_free(ctx, &cs);
    /* dash: length l h at angle alpha through the centre */
    p[0] = 0.5; p[1] = 0.7;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("dash"), p, h, 0, &cs));
    REQUIRE(cs.num_curves == 2);
    {
        const double *q = cs.curves[1].points;
        CHECK_NEAR(hypot(q[2] - q[0], q[3] - q[1]), 0.7 * h, 1e-12);
        CHECK_NEAR(atan2(q[3] - q[1], q[2] - q[0]), 0.5, 1e-12);
        CHECK_NEAR(q[0] + q[2], 0.0, 1e-12);
    }
    infl_curve_set_free(ctx, &cs);
    /* elliptic hole: points on the rotated ellipse */
    p[0] = 30; p[1] = 0.1; p[2] = 0.3;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("elliptic_holes"), p, h, 0, &cs));
    REQUIRE(cs.num_curves == 2);
    CHECK(cs.curves[1].kind == INFL_CURVE_HOLE && cs.curves[1].closed);
    for (i = 0; i < cs.curves[1].num_points; i++) {
        double x = cs.curves[1].points[2 * i], y = cs.curves[1].points[2 * i + 1], c = cos(M_PI / 6), s = sin(M_PI / 6);
        double ex = c * x + s * y, ey = -s * x + c * y;
        CHECK_NEAR(ex * ex / (0.5 * 0.5) + ey * ey / (1.5 * 1.5), 1.0, 1e-12);
    }
    infl_curve_set_free(ctx, &cs);
    /* tubes with strips: a fused region of width f h */
    p[0] = 0.2;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("tubes"), p, h, 0, &cs));
    REQUIRE(cs.num_curves == 2);
    CHECK(cs.curves[1].kind == INFL_CURVE_FUSED_REGION);
    CHECK_NEAR(cs.curves[1].points[2] - cs.curves[1].points[0], 1.0, 1e-12);
    infl_curve_set_free(ctx, &cs);
    /* three-star: four arms of equal length arm * h, at 120 degrees at each vertex */
    p[0] = 0.3;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("three_star"), p, h, 0, &cs));
    REQUIRE(cs.num_curves == 5);
    CHECK_NEAR(cs.curves[0].points[5] - cs.curves[0].points[1], sqrt(3.0) * h, 1e-12);
    for (i = 1; i < 5; i++) {
        const double *q = cs.curves[i].points;
        CHECK_NEAR(hypot(q[2] - q[0], q[3] - q[1]), 0.3 * h, 1e-12);
    }
    infl_curve_set_free(ctx, &cs);
    infl_ctx_destroy(ctx);
}

/* the 2x2 cell is reflection symmetric across x = 0 and y = 0; curves inside the rectangle */
static void test_supercell_mirror_symmetric(void) {
    infl_ctx *ctx = NULL;
    double h = 5.0;
    int fi;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    for (fi = 0; fi < infl_pattern_family_count(); fi++) {
        const infl_pattern_family *f = infl_pattern_family_at(fi);
        infl_curve_set cs;
        int k, i, sx;
        double maxd = 0;
        CHECK_OK(infl_pattern_supercell_curves(ctx, f, f->defaults, h, 0.1, &cs));
        REQUIRE(cs.num_curves >= 2);
        for (k = 1; k < cs.num_curves; k++)
            for (i = 0; i < cs.curves[k].num_points; i++) {
                const double *q = cs.curves[k].points + 2 * i;
                CHECK(fabs(q[0]) <= h + 1e-12 && fabs(q[1]) <= f->aspect * h + 1e-12);
                for (sx = 0; sx < 2; sx++) {
                    double m[2] = {sx ? -q[0] : q[0], sx ? q[1] : -q[1]}, d = curves_dist(&cs, m);
                    if (d > maxd) maxd = d;
                }
            }
        CHECK_MSG(maxd < 1e-9, "family %s: mirror image off the curves by %g", f->name, maxd);
        infl_curve_set_free(ctx, &cs);
    }
    infl_ctx_destroy(ctx);
}

/* Voronoi: every point of every piece is equidistant from its two nearest sites (periodic);
   total length is 1/3 of the diagram's; same seed same curves */
static void test_voronoi(void) {
    infl_ctx *ctx = NULL;
    infl_curve_set a, b;
    double h = 5.0, seed[1] = {42}, sites[10], len = 0;
    infl__rng rng;
    int k, i, j, s;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("voronoi"), seed, h, 0, &a));
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("voronoi"), seed, h, 0, &b));
    REQUIRE(a.num_curves == b.num_curves && a.num_curves > 3);
    for (k = 0; k < a.num_curves; k++)
        CHECK(memcmp(a.curves[k].points, b.curves[k].points, sizeof(double) * 2 * a.curves[k].num_points) == 0);
    infl__rng_seed(&rng, 42);
    for (i = 0; i < 5; i++) {
        sites[2 * i] = (infl__rng_uniform(&rng) - 0.5) * h;
        sites[2 * i + 1] = (infl__rng_uniform(&rng) - 0.5) * h;
    }
    for (k = 1; k < a.num_curves; k++) {
        const double *q = a.curves[k].points;
        len += hypot(q[2] - q[0], q[3] - q[1]);
        for (s = 0; s <= 4; s++) {
            double p[2] = {q[0] + (q[2] - q[0]) * s / 4.0, q[1] + (q[3] - q[1]) * s / 4.0}, d1 = INFINITY, d2 = INFINITY;
            for (i = 0; i < 5; i++)
                for (j = 0; j < 9; j++) {
                    double d = hypot(p[0] - sites[2 * i] - (j % 3 - 1) * h, p[1] - sites[2 * i + 1] - (j / 3 - 1) * h);
                    if (d < d1) { d2 = d1; d1 = d; }
                    else if (d < d2) d2 = d;
                }
            CHECK_NEAR(d1, d2, 1e-9);
        }
    }
    /* a periodic Voronoi diagram of 5 sites has 15 edges (Euler on the torus: V - E + F = 0, F = 5,
       degree-3 vertices: E = 3F); the pieces add up to a third of its length: only bounds here */
    CHECK(len > 0.3 * h && len < 5 * h);
    infl_curve_set_free(ctx, &a);
    infl_curve_set_free(ctx, &b);
    seed[0] = 43;
    CHECK_OK(infl_pattern_cell_curves(ctx, infl_pattern_family_find("voronoi"), seed, h, 0, &b));
    CHECK(b.num_curves > 1);
    infl_curve_set_free(ctx, &b);
    infl_ctx_destroy(ctx);
}

static void test_cell_meshes_periodic(void) {
    infl_ctx *ctx = NULL;
    int fi;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    for (fi = 0; fi < infl_pattern_family_count(); fi++) {
        const infl_pattern_family *f = infl_pattern_family_at(fi);
        infl_cell_mesh m;
        infl__homog_cell cell;
        infl_curve_set cs;
        double area = 0, hole = 0, h = 5.0, maxd = 0;
        int32_t t, v, nf = 0;
        infl_status st = infl_pattern_cell_mesh(ctx, f, f->defaults, h, 1.0 / 12, &m);
        CHECK_MSG(st == INFL_OK, "family %s: %s", f->name, infl_ctx_message(ctx));
        if (st) continue;
        for (t = 0; t < m.num_triangles; t++) {
            const double *a = m.rest_positions + 2 * m.triangles[3 * t], *b = m.rest_positions + 2 * m.triangles[3 * t + 1],
                         *c = m.rest_positions + 2 * m.triangles[3 * t + 2];
            double ar = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
            CHECK(ar > 0);
            area += ar;
        }
        if (strcmp(f->name, "elliptic_holes") == 0) hole = 4 * M_PI * f->defaults[1] * f->defaults[2] * h * h;
        CHECK_REL(area, 4 * f->aspect * h * h - hole, hole > 0 ? 2e-2 : 1e-9);
        CHECK_OK(infl_pattern_supercell_curves(ctx, f, f->defaults, h, 0.05, &cs));
        for (v = 0; v < m.num_vertices; v++)
            if (m.fused[v]) {
                /* three_star is meshed in a window shifted by h/2 in x (arms on the mirror lines) */
                double pv[2] = {m.rest_positions[2 * v], m.rest_positions[2 * v + 1]}, d;
                if (strcmp(f->name, "three_star") == 0) {
                    pv[0] -= 0.5 * h;
                    if (pv[0] < -h) pv[0] += 2 * h;
                }
                d = curves_dist(&cs, pv);
                nf++;
                if (strcmp(f->name, "tubes") != 0 && d > maxd) maxd = d;
            }
        CHECK(nf > 0);
        CHECK_MSG(maxd < 0.02 * h, "family %s: fused vertex %g from the curves", f->name, maxd);
        CHECK_MSG(infl__homog_cell_init(ctx, &cell, &m, h, 0.4) == INFL_OK, "family %s: %s", f->name, infl_ctx_message(ctx));
        infl__homog_cell_free(ctx, &cell);
        infl_curve_set_free(ctx, &cs);
        infl_cell_mesh_free(ctx, &m);
    }
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_family_table),
    TEST(test_params_checked),
    TEST(test_cell_curve_formulas),
    TEST(test_supercell_mirror_symmetric),
    TEST(test_voronoi),
    TEST(test_cell_meshes_periodic),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
