/* Periodic cells: identical opposite layouts, identification map, mirror and 2x2. */
#include "test_cdt_check.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    infl_ctx_create(&ctx, &cfg);
    return ctx;
}

static int cmp_d(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
/* sorted coordinates of the vertices on the side coord[axis] == value */
static int side_layout(const infl__mesh2d *m, int axis, double value, double *out) {
    int n = 0, i;
    for (i = 0; i < m->num_vertices; i++)
        if (m->xy[2 * i + axis] == value) out[n++] = m->xy[2 * i + 1 - axis];
    qsort(out, (size_t)n, sizeof(double), cmp_d);
    return n;
}
static void check_periodic(const infl__mesh2d *m, double x0, double y0, double x1, double y1) {
    double *a = (double *)malloc(sizeof(double) * (size_t)m->num_vertices), *b = (double *)malloc(sizeof(double) * (size_t)m->num_vertices);
    int na, nb, i;
    na = side_layout(m, 0, x0, a);
    nb = side_layout(m, 0, x1, b);
    CHECK(na == nb && na >= 2);
    for (i = 0; i < na && i < nb; i++) CHECK(a[i] == b[i]);
    na = side_layout(m, 1, y0, a);
    nb = side_layout(m, 1, y1, b);
    CHECK(na == nb && na >= 2);
    for (i = 0; i < na && i < nb; i++) CHECK(a[i] == b[i]);
    /* the map identifies (x0, y) with (x1, y) */
    REQUIRE(m->periodic != NULL);
    for (i = 0; i < m->num_vertices; i++) {
        int32_t r = m->periodic[i];
        CHECK(r <= i);
        if (r != i) {
            const double *p = m->xy + 2 * i, *q = m->xy + 2 * r;
            CHECK((p[0] == q[0] || (fabs(p[0] - q[0]) == x1 - x0)) && (p[1] == q[1] || fabs(p[1] - q[1]) == y1 - y0));
        }
    }
    free(a);
    free(b);
}

static void test_cell_with_fuse_and_hole(void) {
    infl_ctx *ctx = ctx_new();
    infl__cell_mesh_opts o;
    infl__mesh2d m;
    /* a wavy fusing line crossing the cell left to right, a diagonal one, a hole */
    double wave[2 * 21], diag[] = {-2.5, -1.3, 0.7, 2.5}, hole[2 * 16];
    infl__polyline fuse[2], holes[1];
    int i, fused = 0, rim = 0;
    for (i = 0; i <= 20; i++) { wave[2 * i] = -2.5 + 0.25 * i; wave[2 * i + 1] = 1.2 + 0.4 * sin(0.3 * i); }
    for (i = 0; i < 16; i++) { hole[2 * i] = 1.2 + 0.5 * cos(6.2831853 * i / 16); hole[2 * i + 1] = -1.0 + 0.5 * sin(6.2831853 * i / 16); }
    fuse[0].num_points = 21; fuse[0].xy = wave; fuse[0].closed = 0;
    fuse[1].num_points = 2; fuse[1].xy = diag; fuse[1].closed = 0;
    holes[0].num_points = 16; holes[0].xy = hole; holes[0].closed = 1;
    infl__cell_mesh_defaults(&o);
    o.x0 = -2.5; o.x1 = 2.5; o.y0 = -2.5; o.y1 = 2.5;
    o.target_edge = 0.15;
    o.fuse = fuse; o.num_fuse = 2;
    o.holes = holes; o.num_holes = 1;
    CHECK_OK(infl__cell_mesh(ctx, &o, &m));
    if (m.num_triangles > 0) {
        cdt_check_result r = cdt_check_mesh(&m);
        CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
        CHECK(r.min_angle >= 28 - 1e-9);
        CHECK_REL(r.area, 25.0 - fabs(infl__polygon_signed_area(16, hole)), 1e-9);
        check_periodic(&m, -2.5, -2.5, 2.5, 2.5);
        for (i = 0; i < m.num_vertices; i++) {
            fused += (m.vflags[i] & INFL__M2_FUSE_CURVE) != 0;
            rim += (m.vflags[i] & INFL__M2_HOLE_RIM) != 0;
        }
        CHECK(fused > 30);
        CHECK(rim >= 16);
        /* mirror across x = 2.5 then y = 2.5: layouts still match, area 4x */
        {
            infl__mesh2d a, b;
            CHECK_OK(infl__mesh2d_mirror(ctx, &m, 0, 2.5, &a));
            CHECK_OK(infl__mesh2d_mirror(ctx, &a, 1, 2.5, &b));
            {
                cdt_check_result rb = cdt_check_mesh(&b);
                CHECK(rb.ccw_ok && rb.manifold_ok);
                CHECK_REL(rb.area, 4 * r.area, 1e-12);
                CHECK(b.num_vertices < 4 * m.num_vertices);
                CHECK(rb.euler == 1 - 4 + 0 * 0 || rb.euler == -3);
            }
            CHECK_OK(infl__mesh2d_periodic_map(ctx, &b, -2.5, -2.5, 7.5, 7.5));
            check_periodic(&b, -2.5, -2.5, 7.5, 7.5);
            infl__mesh2d_free(ctx, &a);
            infl__mesh2d_free(ctx, &b);
        }
        {
            infl__mesh2d s;
            CHECK_OK(infl__mesh2d_supercell(ctx, &m, -2.5, -2.5, 2.5, 2.5, &s));
            {
                cdt_check_result rs = cdt_check_mesh(&s);
                CHECK(rs.ccw_ok && rs.manifold_ok);
                CHECK_REL(rs.area, 4 * r.area, 1e-12);
                CHECK(rs.euler == -3);
            }
            check_periodic(&s, -2.5, -2.5, 7.5, 7.5);
            infl__mesh2d_free(ctx, &s);
        }
    }
    infl__mesh2d_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* a quadrant mirrored into a symmetric cell is periodic */
static void test_quadrant_mirror(void) {
    infl_ctx *ctx = ctx_new();
    infl__cell_mesh_opts o;
    infl__mesh2d q, a, b;
    double arc[2 * 9];
    infl__polyline f[1];
    int i;
    for (i = 0; i < 9; i++) { double t = 1.5707963 * i / 8; arc[2 * i] = 1.5 * cos(t); arc[2 * i + 1] = 1.5 * sin(t); }
    arc[0] = 1.5; arc[1] = 0; arc[16] = 0; arc[17] = 1.5;
    f[0].num_points = 9; f[0].xy = arc; f[0].closed = 0;
    infl__cell_mesh_defaults(&o);
    o.x0 = 0; o.x1 = 2.5; o.y0 = 0; o.y1 = 2.5;
    o.target_edge = 0.2;
    o.fuse = f; o.num_fuse = 1;
    CHECK_OK(infl__cell_mesh(ctx, &o, &q));
    CHECK_OK(infl__mesh2d_mirror(ctx, &q, 0, 0.0, &a));
    CHECK_OK(infl__mesh2d_mirror(ctx, &a, 1, 0.0, &b));
    CHECK_OK(infl__mesh2d_periodic_map(ctx, &b, -2.5, -2.5, 2.5, 2.5));
    check_periodic(&b, -2.5, -2.5, 2.5, 2.5);
    {
        cdt_check_result r = cdt_check_mesh(&b);
        CHECK(r.ccw_ok && r.manifold_ok);
        CHECK_REL(r.area, 25.0, 1e-12);
        CHECK(r.euler == 1);
    }
    infl__mesh2d_free(ctx, &q);
    infl__mesh2d_free(ctx, &a);
    infl__mesh2d_free(ctx, &b);
    infl_ctx_destroy(ctx);
}

static void test_bad_cells(void) {
    infl_ctx *ctx = ctx_new();
    infl__cell_mesh_opts o;
    infl__mesh2d m;
    double h[] = {0.5, 0.5, 3, 0.5, 0.5, 1};
    infl__polyline hl = {3, h, 1};
    infl__cell_mesh_defaults(&o);
    o.x1 = 0;
    CHECK_STATUS(infl__cell_mesh(ctx, &o, &m), INFL_ERR_INVALID_ARGUMENT);
    infl__cell_mesh_defaults(&o);
    o.holes = &hl; o.num_holes = 1;
    CHECK_STATUS(infl__cell_mesh(ctx, &o, &m), INFL_ERR_INVALID_ARGUMENT);
    infl__cell_mesh_defaults(&o);
    o.target_edge = 1e-9;
    CHECK_STATUS(infl__cell_mesh(ctx, &o, &m), INFL_ERR_INVALID_ARGUMENT);
    CHECK(m.num_vertices == 0);
    infl_ctx_destroy(ctx);
}


/* fusing curves along the sides (a grid pattern) and through the corners */
static void test_fuse_along_sides(void) {
    infl_ctx *ctx = ctx_new();
    infl__cell_mesh_opts o;
    infl__mesh2d m;
    double left[] = {0, 0, 0, 0.7, 0, 2}, top[] = {0.3, 2, 2, 2}, cross[] = {0, 1.1, 2, 0.4}, diag[] = {0, 0, 2, 2};
    infl__polyline f[4] = {{3, left, 0}, {2, top, 0}, {2, cross, 0}, {2, diag, 0}};
    infl__cell_mesh_defaults(&o);
    o.x0 = 0; o.x1 = 2; o.y0 = 0; o.y1 = 2;
    o.target_edge = 0.13;
    o.fuse = f; o.num_fuse = 4;
    CHECK_OK(infl__cell_mesh(ctx, &o, &m));
    if (m.num_triangles > 0) {
        cdt_check_result r = cdt_check_mesh(&m);
        CHECK(r.ccw_ok && r.manifold_ok && r.delaunay_ok);
        CHECK_REL(r.area, 4.0, 1e-12);
        check_periodic(&m, 0, 0, 2, 2);
    }
    infl__mesh2d_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


/* non-periodic quadrant with an arm along a mirror line, mirrored into a periodic cell */
static void test_nonperiodic_quadrant(void) {
    infl_ctx *ctx = ctx_new();
    infl__cell_mesh_opts o;
    infl__mesh2d q, a, b;
    double arm[] = {-2.5, 0, -1.0, 0}, diag[] = {-2.5, -2.5, -0.4, -0.9};
    infl__polyline f[2] = {{2, arm, 0}, {2, diag, 0}};
    double lay[4096];
    int n, i, on_left = 0;
    infl__cell_mesh_defaults(&o);
    o.x0 = -2.5; o.x1 = 0; o.y0 = -2.5; o.y1 = 0;
    o.target_edge = 0.17;
    o.fuse = f; o.num_fuse = 2;
    o.non_periodic = 1;
    CHECK_OK(infl__cell_mesh(ctx, &o, &q));
    CHECK(q.periodic == NULL);
    /* the arm's points on y = 0 are not copied to y = -2.5 */
    n = side_layout(&q, 1, -2.5, lay);
    for (i = 0; i < q.num_vertices; i++) on_left += q.xy[2 * i + 1] == 0.0;
    CHECK(n > 2 && on_left > n);
    CHECK_OK(infl__mesh2d_mirror(ctx, &q, 0, 0.0, &a));
    CHECK_OK(infl__mesh2d_mirror(ctx, &a, 1, 0.0, &b));
    CHECK_OK(infl__mesh2d_periodic_map(ctx, &b, -2.5, -2.5, 2.5, 2.5));
    check_periodic(&b, -2.5, -2.5, 2.5, 2.5);
    {
        cdt_check_result r = cdt_check_mesh(&b);
        CHECK(r.ccw_ok && r.manifold_ok);
        CHECK_REL(r.area, 25.0, 1e-12);
        CHECK(r.min_angle >= 28 - 1e-9);
    }
    infl__mesh2d_free(ctx, &q);
    infl__mesh2d_free(ctx, &a);
    infl__mesh2d_free(ctx, &b);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_nonperiodic_quadrant),
    TEST(test_fuse_along_sides),
    TEST(test_cell_with_fuse_and_hole),
    TEST(test_quadrant_mirror),
    TEST(test_bad_cells),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
