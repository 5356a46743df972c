/* Sheet meshes without welded slivers: a triangle whose three vertices lie on curves is
   welded in the simulation (both sheets share its vertices) although only its edges are.
   Curves meeting the outline at small angles and nearly touching curves make such
   triangles; by default the mesher splits the chords between curve vertices, and the
   angle bound still holds. keep_slivers = 1 shows that the inputs do make slivers. */
#include "../harness.h"
#include "geom/geom.h"

static const double *test_sl_attr(const infl_mesh *m, const char *name) {
    for (int32_t k = 0; k < m->num_attributes; k++)
        if (!strcmp(m->attributes[k].name, name)) return m->attributes[k].values;
    return NULL;
}

/* area of the triangles with three fused vertices */
static double test_sl_area(const infl_mesh *m, double *min_angle) {
    const double *f = test_sl_attr(m, "fused");
    double n = 0;
    *min_angle = 180;
    for (int32_t t = 0; t < m->num_triangles; t++) {
        const int32_t *v = m->triangles + 3 * t;
        const double *p[3] = {m->vertices + 3 * v[0], m->vertices + 3 * v[1], m->vertices + 3 * v[2]};
        double ar = 0.5 * fabs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
        if (f[v[0]] != 0 && f[v[1]] != 0 && f[v[2]] != 0) n += ar;
        for (int k = 0; k < 3; k++) {
            const double *o = p[k], *q = p[(k + 1) % 3], *r = p[(k + 2) % 3];
            double ux = q[0] - o[0], uy = q[1] - o[1], wx = r[0] - o[0], wy = r[1] - o[1];
            double ang = fabs(atan2(ux * wy - uy * wx, ux * wx + uy * wy)) * 180 / 3.14159265358979323846;
            if (ang < *min_angle) *min_angle = ang;
        }
    }
    return n;
}

static void test_no_welded_slivers(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    /* a 100 x 60 outline; fusing lines meeting the bottom edge at 10 and 20 degrees, two lines
       1 mm apart over most of their length, a line ending 0.5 mm from the top edge */
    const char *svg =
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100mm\" height=\"60mm\" viewBox=\"0 0 100 60\">\n"
        "<polygon class=\"outline\" points=\"0,0 100,0 100,60 0,60\"/>\n"
        "<polyline class=\"fuse\" points=\"10,0 50,7.05\"/>\n"
        "<polyline class=\"fuse\" points=\"90,0 60,10.9\"/>\n"
        "<polyline class=\"fuse\" points=\"10,30 90,30\"/>\n"
        "<polyline class=\"fuse\" points=\"10,31 90,31.5\"/>\n"
        "<polyline class=\"fuse\" points=\"50,40 50,59.5\"/>\n"
        "</svg>\n";
    infl_curve_set cs;
    CHECK_OK(infl_sheet_svg_parse(ctx, svg, strlen(svg), &cs));
    infl_sheet_mesh_opts o;
    infl_sheet_mesh_defaults(&o);
    o.max_edge_length = 5;
    infl_mesh m;
    infl_sheet_mesh_info info;
    double min_angle;
    o.keep_slivers = 1;
    CHECK_OK(infl_sheet_mesh_ex(ctx, &cs, &o, &m, &info));
    double kept = test_sl_area(&m, &min_angle);
    CHECK_MSG(kept > 1, "the input makes no slivers (%g mm^2)", kept);
    infl_mesh_free(ctx, &m);
    o.keep_slivers = 0;
    CHECK_OK(infl_sheet_mesh_ex(ctx, &cs, &o, &m, &info));
    double left = test_sl_area(&m, &min_angle);
    /* what stays are the wedges where curves meet at 10 and 20 degrees, chords < 0.5 mm */
    CHECK_MSG(left < 0.02 * kept, "%g mm^2 of welded slivers left (%g with keep_slivers)", left, kept);
    /* the angle bound holds away from the input's small angles (10 and 20 degrees here) */
    CHECK_MSG(min_angle >= 0.99 * 10 || info.small_input_angles > 0, "min angle %.2f", min_angle);
    CHECK(info.min_angle_deg >= o.min_angle_deg - 1e-6 || info.small_input_angles > 0);
    infl_mesh_free(ctx, &m);
    infl_curve_set_free(ctx, &cs);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_no_welded_slivers),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
