/* SVG sheet reader and sheet meshing through the public API. */
#include "../harness.h"
#include "geom/geom.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    infl_ctx_create(&ctx, &cfg);
    return ctx;
}

static infl_status parse(infl_ctx *ctx, const char *text, infl_curve_set *cs) {
    return infl_sheet_svg_parse(ctx, text, strlen(text), cs);
}

static void test_basic_elements(void) {
    infl_ctx *ctx = ctx_new();
    infl_curve_set cs;
    const char *svg =
        "<?xml version=\"1.0\"?>\n<!-- a sheet -->\n"
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100mm\" height=\"50mm\" viewBox=\"0 0 200 100\">\n"
        "  <polygon class=\"outline\" points=\"0,0 200,0 200,100 0,100\"/>\n"
        "  <polyline class=\"fuse\" points=\"20 50, 180 50\"/>\n"
        "  <path class=\"hole\" d=\"M 40 20 h 20 v 20 h -20 z\"/>\n"
        "  <g transform=\"translate(100,0) scale(2)\"><path class=\"fuse thick\" d=\"m 10 10 l 5 0 L 20 20\"/></g>\n"
        "  <rect x=\"1\" y=\"1\" width=\"3\" height=\"3\"/>\n"
        "</svg>\n";
    CHECK_OK(parse(ctx, svg, &cs));
    REQUIRE(cs.num_curves == 4);
    CHECK(cs.curves[0].kind == INFL_CURVE_OUTLINE && cs.curves[0].closed && cs.curves[0].num_points == 4);
    CHECK_NEAR(cs.curves[0].points[2], 100.0, 1e-12); /* 200 user units = 100 mm */
    CHECK_NEAR(cs.curves[0].points[5], 50.0, 1e-12);
    CHECK(cs.curves[1].kind == INFL_CURVE_FUSE && !cs.curves[1].closed && cs.curves[1].num_points == 2);
    CHECK(cs.curves[2].kind == INFL_CURVE_HOLE && cs.curves[2].closed && cs.curves[2].num_points == 4);
    CHECK_NEAR(cs.curves[2].points[2], 30.0, 1e-12);
    /* translate(100,0) scale(2) then viewBox scale 0.5: (10,10) -> (120, 20) -> (60, 10) */
    CHECK_NEAR(cs.curves[3].points[0], 60.0, 1e-12);
    CHECK_NEAR(cs.curves[3].points[1], 10.0, 1e-12);
    CHECK_NEAR(cs.curves[3].points[4], 70.0, 1e-12);
    CHECK_NEAR(cs.curves[3].points[5], 20.0, 1e-12);
    infl_curve_set_free(ctx, &cs);
    infl_ctx_destroy(ctx);
}

static void test_transforms_and_curves(void) {
    infl_ctx *ctx = ctx_new();
    infl_curve_set cs;
    const char *svg =
        "<svg viewBox=\"0 0 10 10\">"
        "<g transform=\"rotate(90)\"><g transform=\"matrix(1 0 0 1 1 2)\">"
        "<polyline class=\"fuse\" points=\"1,0 2,0\" transform=\"skewX(0)\"/></g></g>"
        "<path class=\"fuse\" d=\"M0 0C1 1 2 1 3 0\"/>"
        "<path class=\"fuse\" d=\"M0 0Q1 1 2 0T4 0\"/>"
        "<circle class=\"hole\" cx=\"5\" cy=\"5\" r=\"1\"/>"
        "</svg>";
    CHECK_OK(parse(ctx, svg, &cs));
    REQUIRE(cs.num_curves == 4);
    /* rotate(90): (x, y) -> (-y, x); inner translate first: (1,0) -> (2,2) -> (-2, 2) */
    CHECK_NEAR(cs.curves[0].points[0], -2.0, 1e-12);
    CHECK_NEAR(cs.curves[0].points[1], 2.0, 1e-12);
    CHECK(cs.curves[1].num_points == 17);
    CHECK_NEAR(cs.curves[1].points[2 * 8], 1.5, 1e-12);   /* cubic midpoint x */
    CHECK_NEAR(cs.curves[1].points[2 * 8 + 1], 0.75, 1e-12);
    CHECK(cs.curves[2].num_points == 33);
    CHECK_NEAR(cs.curves[2].points[2 * 24 + 1], -0.5, 1e-12); /* reflected control: T arc goes down */
    CHECK(cs.curves[3].closed && cs.curves[3].num_points == 64);
    infl_curve_set_free(ctx, &cs);
    infl_ctx_destroy(ctx);
}

static void test_errors(void) {
    infl_ctx *ctx = ctx_new();
    infl_curve_set cs;
    const char *bowtie = "<svg>\n\n<polygon class=\"outline\" points=\"0,0 10,10 10,0 0,10\"/></svg>";
    const char *arc = "<svg>\n<path class=\"fuse\" d=\"M0 0 A 5 5 0 0 1 10 0\"/></svg>";
    const char *open_outline = "<svg><polyline class=\"outline\" points=\"0,0 10,0 10,10\"/></svg>";
    const char *junk = "<svg><polygon class=\"outline\" points=\"0,0 10,x\"/></svg>";
    const char *unterminated = "<svg><polygon class=\"outline\" points=\"0,0 10,0";
    CHECK_STATUS(parse(ctx, bowtie, &cs), INFL_ERR_PARSE);
    CHECK(strstr(infl_ctx_message(ctx), ":3:") && strstr(infl_ctx_message(ctx), "intersects itself"));
    CHECK(cs.num_curves == 0 && cs.curves == NULL);
    CHECK_STATUS(parse(ctx, arc, &cs), INFL_ERR_PARSE);
    CHECK(strstr(infl_ctx_message(ctx), "<path>") && strstr(infl_ctx_message(ctx), ":2:"));
    CHECK_STATUS(parse(ctx, open_outline, &cs), INFL_ERR_PARSE);
    CHECK(strstr(infl_ctx_message(ctx), "not closed") != NULL);
    CHECK_STATUS(parse(ctx, junk, &cs), INFL_ERR_PARSE);
    CHECK_STATUS(parse(ctx, unterminated, &cs), INFL_ERR_PARSE);
    CHECK_STATUS(parse(ctx, "no svg here", &cs), INFL_ERR_PARSE);
    CHECK_STATUS(infl_sheet_svg_read(ctx, "/nonexistent/sheet.svg", &cs), INFL_ERR_IO);
    infl_ctx_destroy(ctx);
}

static int attr_index(const infl_mesh *m, const char *name) {
    int i;
    for (i = 0; i < m->num_attributes; i++)
        if (!strcmp(m->attributes[i].name, name)) return i;
    return -1;
}

static void test_sheet_mesh(void) {
    infl_ctx *ctx = ctx_new();
    infl_curve_set cs;
    infl_mesh m;
    infl_sheet_mesh_opts o;
    infl_sheet_mesh_info info;
    const char *svg =
        "<svg viewBox=\"0 0 100 60\">"
        "<polygon class=\"outline\" points=\"0,0 100,0 100,60 0,60\"/>"
        "<polyline class=\"fuse\" points=\"10,30 90,30\"/>"
        "<polyline class=\"fuse\" points=\"50,5 50,55\"/>"   /* crosses the first */
        "<polygon class=\"hole\" points=\"20,10 30,10 30,20 20,20\"/>"
        "</svg>";
    int fi, hi, bi, i, nf = 0, nh = 0;
    double area = 0;
    CHECK_OK(parse(ctx, svg, &cs));
    infl_sheet_mesh_defaults(&o);
    o.max_area = 4.0;
    CHECK_OK(infl_sheet_mesh_ex(ctx, &cs, &o, &m, &info));
    CHECK(info.crossings == 1);
    CHECK(info.min_angle_deg >= 28 - 1e-9);
    fi = attr_index(&m, "fused");
    hi = attr_index(&m, "hole_rim");
    bi = attr_index(&m, "boundary");
    REQUIRE(fi >= 0 && hi >= 0 && bi >= 0);
    for (i = 0; i < m.num_triangles; i++) {
        const int32_t *t = m.triangles + 3 * i;
        const double *a = m.vertices + 3 * t[0], *b = m.vertices + 3 * t[1], *c = m.vertices + 3 * t[2];
        double A = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        CHECK(A > 0 && A <= 4.0);
        area += A;
    }
    CHECK_REL(area, 6000.0 - 100.0, 1e-12);
    for (i = 0; i < m.num_vertices; i++) {
        double x = m.vertices[3 * i], y = m.vertices[3 * i + 1];
        int on_fuse = (fabs(y - 30) < 1e-12 && x >= 10 && x <= 90) || (fabs(x - 50) < 1e-12 && y >= 5 && y <= 55);
        int on_hole = (x >= 20 && x <= 30 && y >= 10 && y <= 20) && (x == 20 || x == 30 || y == 10 || y == 20);
        int on_out = x == 0 || x == 100 || y == 0 || y == 60;
        CHECK(m.vertices[3 * i + 2] == 0.0);
        CHECK((m.attributes[fi].values[i] == 1.0) == (on_fuse || on_hole || on_out));
        CHECK((m.attributes[hi].values[i] == 1.0) == on_hole);
        CHECK((m.attributes[bi].values[i] == 1.0) == on_out);
        nf += on_fuse;
        nh += on_hole;
    }
    CHECK(nf > 20 && nh >= 8);
    infl_mesh_free(ctx, &m);
    /* no outline: an error, output empty */
    {
        infl_curve_set one = cs;
        one.curves = cs.curves + 1;
        one.num_curves = 1;
        CHECK_STATUS(infl_sheet_mesh(ctx, &one, NULL, &m), INFL_ERR_INVALID_ARGUMENT);
        CHECK(m.num_vertices == 0 && m.vertices == NULL);
    }
    infl_curve_set_free(ctx, &cs);
    infl_ctx_destroy(ctx);
}


/* resampling at max_edge_length keeps every input vertex (gentle corners too) */
static void test_sheet_mesh_keeps_geometry(void) {
    infl_ctx *ctx = ctx_new();
    double circle[2 * 50], *pts = circle;
    infl_curve c[2];
    infl_curve_set cs;
    infl_mesh m;
    infl_sheet_mesh_opts o;
    double fuse[] = {-10, -3, 0, 4, 12, 2};
    int i;
    double area = 0;
    for (i = 0; i < 50; i++) { pts[2 * i] = 20 * cos(6.283185307179586 * i / 50); pts[2 * i + 1] = 15 * sin(6.283185307179586 * i / 50); }
    c[0].kind = INFL_CURVE_OUTLINE; c[0].closed = 1; c[0].num_points = 50; c[0].points = circle;
    c[1].kind = INFL_CURVE_FUSE; c[1].closed = 0; c[1].num_points = 3; c[1].points = fuse;
    cs.num_curves = 2;
    cs.curves = c;
    infl_sheet_mesh_defaults(&o);
    o.max_edge_length = 1.5;
    o.min_angle_deg = 30;
    CHECK_OK(infl_sheet_mesh(ctx, &cs, &o, &m));
    for (i = 0; i < m.num_triangles; i++) {
        const int32_t *t = m.triangles + 3 * i;
        const double *a = m.vertices + 3 * t[0], *b = m.vertices + 3 * t[1], *d = m.vertices + 3 * t[2];
        area += 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
    }
    CHECK_REL(area, infl__polygon_signed_area(50, circle), 1e-12);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


/* random star-shaped sheets with random fusing polylines (some leaving the outline,
   nearly repeated points) and random quality settings: valid CCW meshes, area kept */
static void test_sheet_mesh_random(void) {
    infl_ctx *ctx = ctx_new();
    infl__rng r;
    int tr;
    infl__rng_seed(&r, 21);
    for (tr = 0; tr < 40; tr++) {
        infl_curve c[12];
        double buf[12][2 * 64];
        int nc = 0, n = 5 + (int)(infl__rng_next(&r) % 50), i, k, nf = (int)(infl__rng_next(&r) % 10);
        infl_curve_set cs;
        infl_sheet_mesh_opts o;
        infl_sheet_mesh_info info;
        infl_mesh m;
        for (i = 0; i < n; i++) {
            double a = 6.2831853 * i / n, rr = 40 + 30 * infl__rng_uniform(&r);
            buf[0][2 * i] = rr * cos(a);
            buf[0][2 * i + 1] = rr * sin(a);
        }
        c[nc].kind = INFL_CURVE_OUTLINE; c[nc].closed = 1; c[nc].num_points = n; c[nc].points = buf[0]; nc++;
        for (k = 0; k < nf; k++) {
            int mm = 2 + (int)(infl__rng_next(&r) % 8);
            double x = -60 + 120 * infl__rng_uniform(&r), y = -60 + 120 * infl__rng_uniform(&r);
            for (i = 0; i < mm; i++) {
                buf[nc][2 * i] = x;
                buf[nc][2 * i + 1] = y;
                if (i > 0 && infl__rng_next(&r) % 5 == 0) buf[nc][2 * i] = buf[nc][2 * i - 2] + 1e-9;
                x += -15 + 30 * infl__rng_uniform(&r);
                y += -15 + 30 * infl__rng_uniform(&r);
            }
            c[nc].kind = INFL_CURVE_FUSE; c[nc].closed = mm >= 3 && infl__rng_next(&r) % 4 == 0;
            c[nc].num_points = mm; c[nc].points = buf[nc]; nc++;
        }
        cs.num_curves = nc;
        cs.curves = c;
        infl_sheet_mesh_defaults(&o);
        o.min_angle_deg = 20 + 13 * infl__rng_uniform(&r);
        if (infl__rng_next(&r) % 2) o.max_area = 4 + 20 * infl__rng_uniform(&r);
        else o.max_edge_length = 2 + 5 * infl__rng_uniform(&r);
        CHECK_OK(infl_sheet_mesh_ex(ctx, &cs, &o, &m, &info));
        if (m.num_triangles) {
            double area = 0;
            int bad = 0;
            for (i = 0; i < m.num_triangles; i++) {
                const int32_t *t = m.triangles + 3 * i;
                double A = infl__orient2d(m.vertices + 3 * t[0], m.vertices + 3 * t[1], m.vertices + 3 * t[2]);
                /* orient2d reads x, y of the xyz rows */
                if (!(A > 0)) bad++;
                area += 0.5 * A;
            }
            CHECK(bad == 0);
            CHECK_REL(area, infl__polygon_signed_area(n, buf[0]), 1e-9);
            CHECK(info.min_angle_deg >= o.min_angle_deg - 1e-6 || info.small_input_angles > 0);
        }
        infl_mesh_free(ctx, &m);
    }
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_sheet_mesh_random),
    TEST(test_sheet_mesh_keeps_geometry),
    TEST(test_basic_elements),
    TEST(test_transforms_and_curves),
    TEST(test_errors),
    TEST(test_sheet_mesh),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
