/* tests of geom/mesh_topology.c and mesh_check.c: half-edge pairing, boundary loops
   (ordered), components, Euler characteristic of known surfaces (disk 1, sphere 2,
   torus 0, annulus 0), non-manifold edges and vertices, orientation flips, one-rings,
   normals and areas. */
#include "../harness.h"
#include "geom/geom.h"

#define TEST_PI 3.14159265358979323846

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    return infl_ctx_create(&ctx, &cfg) == INFL_OK ? ctx : NULL;
}

/* n x n grid of quads on [0,1]^2 (2 n^2 triangles, counter-clockwise seen from +z);
   torus = 1 wraps both directions (vertices of the last row/column identified), embedded in 3D */
static void make_grid(infl_ctx *ctx, int n, int torus, infl_mesh *m) {
    int nv = torus ? n * n : (n + 1) * (n + 1), i, j, k = 0, w = torus ? n : n + 1;
    memset(m, 0, sizeof *m);
    m->num_vertices = nv;
    m->num_triangles = 2 * n * n;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)nv);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 6 * (size_t)n * (size_t)n);
    for (j = 0; j < w; j++)
        for (i = 0; i < w; i++) {
            double *p = m->vertices + 3 * (j * w + i);
            if (torus) {
                double u = 2 * TEST_PI * i / n, v = 2 * TEST_PI * j / n;
                p[0] = (2 + cos(v)) * cos(u);
                p[1] = (2 + cos(v)) * sin(u);
                p[2] = sin(v);
            } else {
                p[0] = (double)i / n;
                p[1] = (double)j / n;
                p[2] = 0;
            }
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * w + i, b = j * w + (i + 1) % w, c = ((j + 1) % w) * w + (i + 1) % w, d = ((j + 1) % w) * w + i;
            int32_t *t = m->triangles + 6 * k++;
            t[0] = a; t[1] = b; t[2] = c;
            t[3] = a; t[4] = c; t[5] = d;
        }
}

static void make_tris(infl_ctx *ctx, infl_mesh *m, int nv, const double *xyz, int nt, const int32_t *tris) {
    memset(m, 0, sizeof *m);
    m->num_vertices = nv;
    m->num_triangles = nt;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)nv);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)nt);
    memcpy(m->vertices, xyz, sizeof(double) * 3 * (size_t)nv);
    memcpy(m->triangles, tris, sizeof(int32_t) * 3 * (size_t)nt);
}

static void test_grid_disk(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl__mesh_topology t;
    int32_t h, k, ring[16], n;
    REQUIRE(ctx);
    make_grid(ctx, 6, 0, &m);
    CHECK_OK(infl__mesh_topology_build(ctx, &m, &t));
    CHECK(t.num_edges == 2 * 6 * 7 + 36);
    CHECK(infl__mesh_euler_characteristic(&t) == 1);
    CHECK(t.num_boundary_edges == 24 && t.num_boundary_loops == 1 && t.num_components == 1);
    CHECK(t.num_nonmanifold_edges == 0 && t.num_orientation_flips == 0 && t.num_nonmanifold_vertices == 0);
    /* opposites are involutions between oppositely directed half-edges */
    for (h = 0; h < 3 * m.num_triangles; h++)
        if (t.opposite[h] >= 0) {
            CHECK(t.opposite[t.opposite[h]] == h);
            CHECK(infl__he_from(&m, h) == infl__he_to(&m, t.opposite[h]));
        }
    /* the loop is ordered and closed, and runs counter-clockwise (positive area) */
    {
        double area = 0;
        int32_t a = t.loop_offsets[0], b = t.loop_offsets[1];
        CHECK(b - a == 24);
        for (k = a; k < b; k++) {
            int32_t he = t.loop_halfedges[k], nx = t.loop_halfedges[k + 1 < b ? k + 1 : a];
            const double *p = m.vertices + 3 * infl__he_from(&m, he), *q = m.vertices + 3 * infl__he_to(&m, he);
            CHECK(infl__he_to(&m, he) == infl__he_from(&m, nx));
            CHECK(t.opposite[he] < 0);
            area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
        }
        CHECK_NEAR(area, 1.0, 1e-12);
    }
    /* interior vertex (3,3) = 24: six neighbours, counter-clockwise */
    n = infl__mesh_vertex_ring(&t, &m, 24, ring, 16);
    CHECK(n == 6);
    for (k = 0; k < n && n == 6; k++) {
        const double *c = m.vertices + 3 * 24, *p = m.vertices + 3 * ring[k], *q = m.vertices + 3 * ring[(k + 1) % n];
        CHECK((p[0] - c[0]) * (q[1] - c[1]) - (p[1] - c[1]) * (q[0] - c[0]) > 0);
    }
    /* boundary vertex (3,0) = 3: ring from one boundary neighbour to the other */
    n = infl__mesh_vertex_ring(&t, &m, 3, ring, 16);
    CHECK(n == 4);
    if (n == 4) CHECK((ring[0] == 4 && ring[3] == 2) || (ring[0] == 2 && ring[3] == 4));
    CHECK(t.vertex_flags[3] & INFL__VERTEX_BOUNDARY);
    CHECK(!(t.vertex_flags[24] & INFL__VERTEX_BOUNDARY));
    /* normals (+z) and areas (1/72 each) */
    {
        double *normals = (double *)malloc(sizeof(double) * 3 * (size_t)m.num_triangles),
               *areas = (double *)malloc(sizeof(double) * (size_t)m.num_triangles);
        infl__mesh_face_normals(&m, normals, areas);
        for (k = 0; k < m.num_triangles; k++) {
            CHECK_NEAR(normals[3 * k + 2], 1.0, 1e-15);
            CHECK_NEAR(areas[k], 1.0 / 72, 1e-15);
        }
        free(normals);
        free(areas);
    }
    infl__mesh_topology_free(ctx, &t);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_closed_surfaces(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    static const double cube_xyz[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const int32_t cube_tris[] = {0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                        1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    REQUIRE(ctx);
    make_tris(ctx, &m, 8, cube_xyz, 12, cube_tris);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.euler_characteristic == 2 && r.num_boundary_loops == 0 && r.num_components == 1 && r.is_closed_manifold);
    CHECK(r.num_edges == 18);
    infl_mesh_free(ctx, &m);
    make_grid(ctx, 8, 1, &m);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.euler_characteristic == 0 && r.num_boundary_loops == 0 && r.is_closed_manifold);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_annulus_and_components(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    int32_t i, n = 12;
    double xyz[2 * 12 * 3 + 9];
    int32_t tris[2 * 12 * 3 + 3];
    REQUIRE(ctx);
    for (i = 0; i < n; i++) { /* inner ring 0..n-1, outer ring n..2n-1 */
        double a = 2 * TEST_PI * i / n;
        xyz[3 * i] = cos(a); xyz[3 * i + 1] = sin(a); xyz[3 * i + 2] = 0;
        xyz[3 * (n + i)] = 2 * cos(a); xyz[3 * (n + i) + 1] = 2 * sin(a); xyz[3 * (n + i) + 2] = 0;
    }
    for (i = 0; i < n; i++) {
        int32_t a = i, b = (i + 1) % n, c = n + (i + 1) % n, d = n + i;
        tris[6 * i] = a; tris[6 * i + 1] = d; tris[6 * i + 2] = c;
        tris[6 * i + 3] = a; tris[6 * i + 4] = c; tris[6 * i + 5] = b;
    }
    /* plus a separate triangle and an unused vertex */
    xyz[6 * n] = 5; xyz[6 * n + 1] = 5; xyz[6 * n + 2] = 0;
    xyz[6 * n + 3] = 6; xyz[6 * n + 4] = 5; xyz[6 * n + 5] = 0;
    xyz[6 * n + 6] = 5; xyz[6 * n + 7] = 6; xyz[6 * n + 8] = 0;
    tris[6 * n] = 2 * n; tris[6 * n + 1] = 2 * n + 1; tris[6 * n + 2] = 2 * n + 2;
    make_tris(ctx, &m, 2 * n + 3, xyz, 2 * n + 1, tris);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_boundary_loops == 3);
    CHECK(r.num_components == 2);
    CHECK(r.euler_characteristic == 0 + 1);
    CHECK(r.num_unused_vertices == 0);
    infl_mesh_free(ctx, &m);
    make_tris(ctx, &m, 2 * n + 3, xyz, 2 * n, tris); /* without the extra triangle: 3 unused vertices */
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_unused_vertices == 3 && r.num_components == 1 && r.euler_characteristic == 0 && r.num_boundary_loops == 2);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_defects_reported(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    char text[1024];
    static const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 2, 2, 0, 3, 2, 0, 2, 3, 0};
    static const int32_t fin[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};            /* edge 0-1 in three triangles */
    static const int32_t flip[] = {0, 1, 2, 0, 1, 3};                    /* both run 0 -> 1 */
    static const int32_t bowtie[] = {0, 1, 2, 2, 5, 6, 2, 6, 7};          /* fans meet at vertex 2 only */
    static const int32_t degenerate[] = {0, 1, 2, 1, 1, 2};
    REQUIRE(ctx);
    make_tris(ctx, &m, 8, xyz, 3, fin);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_nonmanifold_edges == 1 && r.nonmanifold_edge[0] == 0 && r.nonmanifold_edge[1] == 1);
    CHECK(r.num_nonmanifold_vertices == 2 && !r.is_closed_manifold);
    infl_mesh_report_format(&r, text, sizeof text);
    CHECK(strstr(text, "1 non-manifold edges (first 0-1)") != NULL);
    infl_mesh_free(ctx, &m);
    make_tris(ctx, &m, 8, xyz, 2, flip);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_orientation_flips == 1 && r.flipped_edge[0] == 0 && r.flipped_edge[1] == 1);
    CHECK(r.num_nonmanifold_edges == 0 && r.num_nonmanifold_vertices == 0);
    infl_mesh_free(ctx, &m);
    make_tris(ctx, &m, 8, xyz, 3, bowtie);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_nonmanifold_vertices == 1 && r.nonmanifold_vertex == 2 && r.num_nonmanifold_edges == 0);
    CHECK(r.num_components == 1);
    infl_mesh_free(ctx, &m);
    make_tris(ctx, &m, 8, xyz, 2, degenerate);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_degenerate_faces == 1 && r.first_degenerate_face == 1);
    m.triangles[4] = 8; /* out of range */
    CHECK_STATUS(infl_mesh_check(ctx, &m, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "triangle 1") != NULL);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* 10^5 triangles sharing only vertex 0: 10^5 boundary loops through one vertex, a
   bowtie of 10^5 fans (linear time: a quadratic walk would not finish) */
static void test_star_of_separate_triangles(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    int32_t i, n = 100000;
    REQUIRE(ctx);
    memset(&m, 0, sizeof m);
    m.num_vertices = 2 * n + 1;
    m.num_triangles = n;
    m.vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m.num_vertices);
    m.triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)n);
    m.vertices[0] = m.vertices[1] = m.vertices[2] = 0;
    for (i = 0; i < n; i++) {
        double a = 2 * TEST_PI * i / n, b = 2 * TEST_PI * (i + 0.5) / n;
        double *p = m.vertices + 3 * (2 * i + 1);
        p[0] = cos(a); p[1] = sin(a); p[2] = 0;
        p[3] = cos(b); p[4] = sin(b); p[5] = 0;
        m.triangles[3 * i] = 0;
        m.triangles[3 * i + 1] = 2 * i + 1;
        m.triangles[3 * i + 2] = 2 * i + 2;
    }
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_boundary_loops == n && r.num_boundary_edges == 3 * n);
    CHECK(r.num_nonmanifold_vertices == 1 && r.nonmanifold_vertex == 0 && r.num_components == 1);
    CHECK(r.euler_characteristic == 2 * n + 1 - 3 * n + n);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_grid_disk), TEST(test_closed_surfaces), TEST(test_annulus_and_components), TEST(test_defects_reported),
        TEST(test_star_of_separate_triangles),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
