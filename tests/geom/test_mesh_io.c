/* tests of the mesh readers and writers (geom/mesh_obj.c, mesh_ply.c, mesh_stl.c,
   mesh_off.c, mesh_io.c): every feature of each format, exact round trips with
   attributes and groups, bad input (status and message), the degenerate-face option. */
#include "../harness.h"
#include "geom/geom.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

static infl_status read_text(infl_ctx *ctx, const char *text, size_t len, const char *fmt, infl_mesh *m) {
    return infl_mesh_read_memory(ctx, text, len ? len : strlen(text), fmt, m);
}

static double polygon_area_z(const infl_mesh *m) { /* signed area of the projection on z = 0 */
    double a = 0;
    int32_t f;
    for (f = 0; f < m->num_triangles; f++) {
        const double *p = m->vertices + 3 * m->triangles[3 * f], *q = m->vertices + 3 * m->triangles[3 * f + 1],
                     *r = m->vertices + 3 * m->triangles[3 * f + 2];
        a += 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
    }
    return a;
}

static void test_obj_features(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    const char *text =
        "# a comment\r\n"
        "mtllib x.mtl\r\n"
        "v 0 0 0\r\nv 1 0 0 1.0\r\nv 1 1 0\r\nv 0 1 \\\r\n 0\r\n"
        "vt 0 0\nvt 1 0\nvn 0 0 1\n"
        "g first\n"
        "f 1/1/1 2/2/1 3//1\n"
        "usemtl m\ns off\n"
        "g second part\n"
        "f -4 -2 -1\n"
        "o third\n"
        "f 1 2 \\\n 3 4\n"
        "l 1 2\n";
    REQUIRE(ctx);
    CHECK_OK(read_text(ctx, text, 0, "obj", &m));
    CHECK(m.num_vertices == 4);
    CHECK(m.num_triangles == 4);
    CHECK(m.vertices[3 * 3 + 1] == 1.0 && m.vertices[3 * 3 + 2] == 0.0);
    CHECK(m.triangles[0] == 0 && m.triangles[1] == 1 && m.triangles[2] == 2);
    CHECK(m.triangles[3] == 0 && m.triangles[4] == 2 && m.triangles[5] == 3); /* -4 -2 -1 */
    REQUIRE(m.num_groups == 3 && m.face_group);
    CHECK(strcmp(m.group_names[0], "first") == 0);
    CHECK(strcmp(m.group_names[1], "second part") == 0);
    CHECK(strcmp(m.group_names[2], "third") == 0);
    CHECK(m.face_group[0] == 0 && m.face_group[1] == 1 && m.face_group[2] == 2 && m.face_group[3] == 2);
    infl_mesh_free(ctx, &m);
    /* faces before the first g go to "default"; no final newline */
    CHECK_OK(read_text(ctx, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng a\nf 1 3 2", 0, "obj", &m));
    CHECK(m.num_groups == 2 && m.face_group && m.face_group[0] == 1 && m.face_group[1] == 0);
    if (m.num_groups == 2) CHECK(strcmp(m.group_names[1], "default") == 0);
    infl_mesh_free(ctx, &m);
    /* no groups at all: no face_group */
    CHECK_OK(read_text(ctx, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 0, NULL, &m));
    CHECK(m.num_groups == 0 && m.face_group == NULL && m.num_triangles == 1);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_obj_ngons(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    int32_t f;
    /* a non-convex "arrow" (area 3) and a convex hexagon: ear clipping keeps the orientation */
    const char *text = "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 1 0.5 0\nv 0 2 0\n"
                       "f 1 2 3 4 5\n";
    REQUIRE(ctx);
    CHECK_OK(read_text(ctx, text, 0, "obj", &m));
    CHECK(m.num_triangles == 3);
    CHECK_NEAR(polygon_area_z(&m), 2.5, 1e-12); /* shoelace of the polygon */
    for (f = 0; f < m.num_triangles; f++) {
        const double *p = m.vertices + 3 * m.triangles[3 * f], *q = m.vertices + 3 * m.triangles[3 * f + 1],
                     *r = m.vertices + 3 * m.triangles[3 * f + 2];
        CHECK((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0);
    }
    infl_mesh_free(ctx, &m);
    CHECK_OK(read_text(ctx, "v 1 0 0\nv 0.5 0.8 0\nv -0.5 0.8 0\nv -1 0 0\nv -0.5 -0.8 0\nv 0.5 -0.8 0\nf 1 2 3 4 5 6\n", 0, "obj", &m));
    CHECK(m.num_triangles == 4);
    CHECK_NEAR(polygon_area_z(&m), 2 * 0.8 * 1.5, 1e-12);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* binary PLY with the given types (names as in the header), little or big endian */
static size_t make_binary_ply(unsigned char *buf, const char *vtype, const char *ctype, const char *itype, int big) {
    static const struct { const char *name; int size, is_float, is_signed; } T[] = {
        {"char", 1, 0, 1}, {"int8", 1, 0, 1}, {"uchar", 1, 0, 0}, {"uint8", 1, 0, 0}, {"short", 2, 0, 1},
        {"int16", 2, 0, 1}, {"ushort", 2, 0, 0}, {"uint16", 2, 0, 0}, {"int", 4, 0, 1}, {"int32", 4, 0, 1},
        {"uint", 4, 0, 0}, {"uint32", 4, 0, 0}, {"float", 4, 1, 1}, {"float32", 4, 1, 1}, {"double", 8, 1, 1},
        {"float64", 8, 1, 1}};
    int vt = 0, ct = 0, it = 0, k, v, c;
    size_t len;
    static const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}};
    static const int quad[4] = {0, 1, 2, 3};
    for (k = 0; k < 16; k++) {
        if (strcmp(T[k].name, vtype) == 0) vt = k;
        if (strcmp(T[k].name, ctype) == 0) ct = k;
        if (strcmp(T[k].name, itype) == 0) it = k;
    }
    len = (size_t)sprintf((char *)buf,
                          "ply\nformat %s 1.0\ncomment types %s %s %s\nelement vertex 4\nproperty %s x\nproperty %s y\n"
                          "property %s z\nproperty uchar extra\nproperty list uchar int skipped_list\n"
                          "element face 1\nproperty list %s %s vertex_indices\nelement other 2\nproperty double w\nend_header\n",
                          big ? "binary_big_endian" : "binary_little_endian", vtype, ctype, itype, vtype, vtype, vtype, ctype, itype);
#define PUT(value, ti) do { unsigned char b_[8]; int s_ = T[ti].size, j_; \
        if (T[ti].is_float && s_ == 4) { float f_ = (float)(value); memcpy(b_, &f_, 4); } \
        else if (T[ti].is_float) { double d_ = (double)(value); memcpy(b_, &d_, 8); } \
        else { int64_t i_ = (int64_t)(value); for (j_ = 0; j_ < s_; j_++) b_[j_] = (unsigned char)(i_ >> (8 * j_)); } \
        for (j_ = 0; j_ < s_; j_++) buf[len++] = b_[big ? s_ - 1 - j_ : j_]; } while (0)
    for (v = 0; v < 4; v++) {
        for (c = 0; c < 3; c++) PUT(xyz[v][c], vt);
        buf[len++] = 7;             /* extra */
        buf[len++] = 2;             /* skipped list: 2 ints */
        for (c = 0; c < 8; c++) buf[len++] = 0;
    }
    PUT(4, ct);
    for (c = 0; c < 4; c++) PUT(quad[c], it);
    for (c = 0; c < 16; c++) buf[len++] = 0x3f; /* two doubles of "other" */
#undef PUT
    return len;
}

static void test_ply_every_type(void) {
    static const char *all[] = {"char", "int8", "uchar", "uint8", "short", "int16", "ushort", "uint16",
                                "int", "int32", "uint", "uint32", "float", "float32", "double", "float64"};
    static const char *ints[] = {"char", "int8", "uchar", "uint8", "short", "int16", "ushort", "uint16",
                                 "int", "int32", "uint", "uint32"};
    static unsigned char buf[4096];
    infl_ctx *ctx = new_ctx();
    int a, big, failures = 0;
    REQUIRE(ctx);
    for (big = 0; big < 2; big++)
        for (a = 0; a < 16; a++) {
            infl_mesh m;
            size_t len = make_binary_ply(buf, all[a], ints[a % 12], all[(a * 5) % 16], big);
            infl_status s = infl_mesh_read_memory(ctx, buf, len, "ply", &m);
            if (s != INFL_OK || m.num_vertices != 4 || m.num_triangles != 2 || m.vertices[3 * 3 + 2] != 1.0 ||
                m.vertices[3 * 2 + 0] != 1.0 || m.triangles[3] != 0 || m.triangles[5] != 3 || m.num_attributes != 1 ||
                m.attributes[0].values[2] != 7.0 || strcmp(m.attributes[0].name, "extra") != 0) {
                if (failures++ < 4)
                    fprintf(stderr, "    %s endian, %s / list %s %s: %s\n", big ? "big" : "little", all[a], ints[a % 12],
                            all[(a * 5) % 16], s ? infl_ctx_message(ctx) : "wrong content");
            }
            if (s == INFL_OK) infl_mesh_free(ctx, &m);
        }
    CHECK(failures == 0);
    infl_ctx_destroy(ctx);
}

static void test_ply_ascii_and_crlf(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    const char *text = "ply\r\nformat ascii 1.0\r\ncomment hi\r\nobj_info x\r\nelement vertex 3\r\nproperty float x\r\n"
                       "property float y\r\nproperty float z\r\nproperty float nx\r\nelement face 1\r\n"
                       "property list uchar uint vertex_index\r\nend_header\r\n0 0 0 1\r\n1 0 0 2\r\n0 1 0 3\r\n3 0 1 2\r\n";
    REQUIRE(ctx);
    CHECK_OK(read_text(ctx, text, 0, "ply", &m));
    CHECK(m.num_vertices == 3 && m.num_triangles == 1 && m.num_attributes == 1);
    if (m.num_attributes == 1) CHECK(m.attributes[0].values[2] == 3.0 && m.attributes[0].domain == INFL_ATTR_VERTEX);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void put_u32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)v; p[1] = (unsigned char)(v >> 8); p[2] = (unsigned char)(v >> 16); p[3] = (unsigned char)(v >> 24);
}

static size_t make_binary_stl(unsigned char *buf, const char *header) {
    static const float tet[4][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                                       {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    size_t len = 84;
    int f;
    memset(buf, ' ', 80);
    memcpy(buf, header, strlen(header));
    put_u32(buf + 80, 4);
    for (f = 0; f < 4; f++) {
        memset(buf + len, 0, 12);
        memcpy(buf + len + 12, tet[f], 36);
        buf[len + 48] = buf[len + 49] = 0;
        len += 50;
    }
    return len;
}

static void test_stl(void) {
    static unsigned char buf[512];
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    size_t len;
    const char *ascii = "solid tet\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n"
                        "  endloop\n endfacet\n facet normal 0 -1 0\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 0 1\n"
                        " endloop\n endfacet\nfacet normal -1 0 0\nouter loop\nvertex -0 0 0\nvertex 0 0 1e0\nvertex 0 1 0\n"
                        "endloop\nendfacet\nfacet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\n"
                        "endfacet\nendsolid tet\n";
    REQUIRE(ctx);
    len = make_binary_stl(buf, "solid binary file that starts like ascii");
    CHECK_OK(infl_mesh_read_memory(ctx, buf, len, "stl", &m));
    CHECK(m.num_vertices == 4 && m.num_triangles == 4); /* welded */
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.is_closed_manifold && r.euler_characteristic == 2);
    infl_mesh_free(ctx, &m);
    CHECK_OK(infl_mesh_read_memory(ctx, buf, len, NULL, &m)); /* sniffed by size */
    CHECK(m.num_vertices == 4);
    infl_mesh_free(ctx, &m);
    CHECK_OK(read_text(ctx, ascii, 0, "stl", &m));
    CHECK(m.num_vertices == 4 && m.num_triangles == 4); /* -0 welds with 0 */
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.is_closed_manifold);
    infl_mesh_free(ctx, &m);
    CHECK_OK(read_text(ctx, ascii, 0, NULL, &m));
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_off(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    REQUIRE(ctx);
    CHECK_OK(read_text(ctx, "# c\nOFF\n# counts\n5 2 0\n0 0 0\n1 0 0 # x\n1 1 0\n0 1 0\n\n2 2 2 0.5 0.5 0.5 1\n4 0 1 2 3\n3 1 4 2 255 0 0\n", 0, "off", &m));
    CHECK(m.num_vertices == 5 && m.num_triangles == 3);
    infl_mesh_free(ctx, &m);
    CHECK_OK(read_text(ctx, "OFF 3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n", 0, NULL, &m));
    CHECK(m.num_triangles == 1 && m.triangles[2] == 2);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

/* a mesh with every optional part, for round trips */
static void make_full_mesh(infl_ctx *ctx, infl_mesh *m) {
    int32_t i, nv = 30, nt = 40;
    memset(m, 0, sizeof *m);
    m->num_vertices = nv;
    m->num_triangles = nt;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)nv);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)nt);
    for (i = 0; i < 3 * nv; i++) m->vertices[i] = (i % 7 == 0) ? 0.1 * i : (i % 5 == 0 ? -1e-300 * i : sin(i) * 1e3 / 3.0);
    m->vertices[4] = -0.0;
    for (i = 0; i < nt; i++) {
        m->triangles[3 * i] = i % nv;
        m->triangles[3 * i + 1] = (i + 1 + i / 7) % nv;
        m->triangles[3 * i + 2] = (i + 5 + i / 3) % nv;
    }
    m->num_attributes = 3;
    m->attributes = (infl_mesh_attribute *)infl_malloc(ctx, sizeof(infl_mesh_attribute) * 3);
    memset(m->attributes, 0, sizeof(infl_mesh_attribute) * 3);
    strcpy(m->attributes[0].name, "fused");
    m->attributes[0].domain = INFL_ATTR_VERTEX;
    m->attributes[0].components = 1;
    strcpy(m->attributes[1].name, "param");
    m->attributes[1].domain = INFL_ATTR_VERTEX;
    m->attributes[1].components = 3;
    strcpy(m->attributes[2].name, "stretch");
    m->attributes[2].domain = INFL_ATTR_FACE;
    m->attributes[2].components = 2;
    m->attributes[0].values = (double *)infl_malloc(ctx, sizeof(double) * (size_t)nv);
    m->attributes[1].values = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)nv);
    m->attributes[2].values = (double *)infl_malloc(ctx, sizeof(double) * 2 * (size_t)nt);
    for (i = 0; i < nv; i++) m->attributes[0].values[i] = i % 3 == 0;
    for (i = 0; i < 3 * nv; i++) m->attributes[1].values[i] = 1.0 / (i + 1);
    for (i = 0; i < 2 * nt; i++) m->attributes[2].values[i] = exp(-i) * 1e10;
    m->num_groups = 3;
    m->group_names = (char **)infl_malloc(ctx, sizeof(char *) * 3);
    m->group_names[0] = (char *)infl_malloc(ctx, 8);
    strcpy(m->group_names[0], "top");
    m->group_names[1] = (char *)infl_malloc(ctx, 8);
    strcpy(m->group_names[1], "bottom");
    m->group_names[2] = (char *)infl_malloc(ctx, 8);
    strcpy(m->group_names[2], "unused");
    m->face_group = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * (size_t)nt);
    for (i = 0; i < nt; i++) m->face_group[i] = (i / 5) % 2 == 0 ? 1 : 0; /* starts with "bottom" */
}

static int meshes_identical(const infl_mesh *a, const infl_mesh *b) {
    int32_t i;
    if (a->num_vertices != b->num_vertices || a->num_triangles != b->num_triangles) return 0;
    if (memcmp(a->vertices, b->vertices, sizeof(double) * 3 * (size_t)a->num_vertices)) return 0;
    if (memcmp(a->triangles, b->triangles, sizeof(int32_t) * 3 * (size_t)a->num_triangles)) return 0;
    if (a->num_attributes != b->num_attributes || a->num_groups != b->num_groups) return 0;
    for (i = 0; i < a->num_attributes; i++) {
        const infl_mesh_attribute *x = &a->attributes[i], *y = &b->attributes[i];
        size_t n = (size_t)x->components * (size_t)(x->domain == INFL_ATTR_VERTEX ? a->num_vertices : a->num_triangles);
        if (strcmp(x->name, y->name) || x->domain != y->domain || x->components != y->components) return 0;
        if (memcmp(x->values, y->values, n * sizeof(double))) return 0;
    }
    for (i = 0; i < a->num_groups; i++)
        if (strcmp(a->group_names[i], b->group_names[i])) return 0;
    if (!a->face_group != !b->face_group) return 0;
    if (a->face_group && memcmp(a->face_group, b->face_group, sizeof(int32_t) * (size_t)a->num_triangles)) return 0;
    return 1;
}

static void test_round_trips(void) {
    static const char *names[] = {"mesh_rt.obj", "mesh_rt.ply"};
    infl_ctx *ctx = new_ctx();
    infl_mesh m, back, again;
    char path[512];
    int k;
    REQUIRE(ctx);
    make_full_mesh(ctx, &m);
    for (k = 0; k < 2; k++) {
        infl_test_path(path, sizeof path, names[k]);
        CHECK_OK(infl_mesh_write(ctx, path, &m));
        CHECK_OK(infl_mesh_read(ctx, path, &back));
        CHECK_MSG(meshes_identical(&m, &back), "%s: read back differs", names[k]);
        /* and a second generation is identical too */
        CHECK_OK(infl_mesh_write(ctx, path, &back));
        CHECK_OK(infl_mesh_read(ctx, path, &again));
        CHECK(meshes_identical(&back, &again));
        infl_mesh_free(ctx, &back);
        infl_mesh_free(ctx, &again);
    }
    /* a copy is identical; the unknown extension is refused */
    CHECK_OK(infl_mesh_copy(ctx, &m, &back));
    CHECK(meshes_identical(&m, &back));
    infl_mesh_free(ctx, &back);
    infl_test_path(path, sizeof path, "mesh_rt.xyz");
    CHECK_STATUS(infl_mesh_write(ctx, path, &m), INFL_ERR_UNSUPPORTED);
    /* a bad mesh is refused by the writers, naming the triangle */
    m.triangles[7] = 99;
    infl_test_path(path, sizeof path, "mesh_bad.obj");
    CHECK_STATUS(infl_mesh_write(ctx, path, &m), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "triangle 2") != NULL);
    m.triangles[7] = 1;
    infl_mesh_free(ctx, &m);
    CHECK(m.vertices == NULL && m.num_vertices == 0);
    infl_ctx_destroy(ctx);
}

typedef struct bad_case {
    const char *format, *text;
    size_t len;          /* 0: strlen */
    const char *message; /* must occur in the context message */
} bad_case;

static void test_bad_input(void) {
    static unsigned char stl[512], garbage[300];
    static const bad_case cases[] = {
        {"obj", "", 0, "empty file"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 0, ":4: face 1: vertex index 4 out of range (1..3)"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 0, ":4: face corner 1: vertex index 0"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", 0, ":4: face corner 1: relative index -4"},
        {"obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", 0, ":2: vertex 2 has a non-finite coordinate"},
        {"obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", 0, ":2: vertex 2 has a non-finite coordinate"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1", 0, ":3: vertex with 2 coordinates"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 0, ":4: face with 2 vertices"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", 0, ":4: face corner 3: unexpected character 'x'"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", 0, "no faces"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n# attr a vertex 1\n#a 1\n", 0, "attribute 'a' has 1 values, expected 3"},
        {"obj", "v 0 0 0\nv 1,5 0 0\n", 0, ":2: number 1: cannot read '1,5"},
        {"ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 0,
         "face 0: vertex index 3 out of range (0..2)"},
        {"ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\nabcdefgh", 0,
         "header says 100000000 vertex items, but only 8 bytes follow the header"},
        {"ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", 0,
         "file ends inside face 0"},
        {"ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", 0,
         "vertex element has no property 'z'"},
        {"ply", "ply\nformat ascii 2.0\nelement vertex 1\nproperty flot x\n", 0, ":4: unknown property type 'flot'"},
        {"ply", "ply\nformat ascii 1.0\n", 0, "header ends without end_header"},
        {"ply", "plyx\n", 0, "not a PLY file"},
        {"ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", 0,
         ":11: vertex 1 has a non-finite coordinate"},
        {"stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n", 0, ":2: facet with 2 vertices"},
        {"stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", 0, "file ends inside a facet"},
        {"stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n", 0, ":4: vertex coordinate 2: not a number"},
        {"stl", "tiny", 0, "too short for a binary STL"},
        {"off", "OFF\n1000000 1 0\n0 0 0\n", 0, "header says 1000000 vertices and 1 faces, but only"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", 0, ":6: face 0: vertex index 7 out of range (0..2)"},
        {"off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 0, "header says 3 vertices and 2 faces"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", 0, ":6: face 0: corner 3: missing or bad vertex index"},
        {"off", "OBJ\n", 0, "not an OFF file"},
    };
    infl_ctx *ctx = new_ctx();
    size_t k;
    REQUIRE(ctx);
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        infl_mesh m;
        infl_status s = read_text(ctx, cases[k].text, cases[k].len, cases[k].format, &m);
        CHECK_MSG(s == INFL_ERR_PARSE, "case %zu (%s): status %s (%s)", k, cases[k].format, infl_status_string(s), infl_ctx_message(ctx));
        CHECK_MSG(strstr(infl_ctx_message(ctx), cases[k].message) != NULL, "case %zu: message '%s' lacks '%s'", k,
                  infl_ctx_message(ctx), cases[k].message);
        CHECK(m.vertices == NULL && m.triangles == NULL && m.num_vertices == 0); /* left empty */
        if (s == INFL_OK) infl_mesh_free(ctx, &m);
    }
    {
        /* binary: truncated STL, STL with a count larger than the file, NaN in binary, garbage */
        infl_mesh m;
        size_t len = make_binary_stl(stl, "binary");
        float nan_value = NAN;
        int i;
        CHECK_STATUS(infl_mesh_read_memory(ctx, stl, len - 7, "stl", &m), INFL_ERR_PARSE);
        CHECK(strstr(infl_ctx_message(ctx), "byte offset 80: binary STL header says 4 triangles") != NULL);
        put_u32(stl + 80, 0xffffffffu);
        CHECK_STATUS(infl_mesh_read_memory(ctx, stl, len, "stl", &m), INFL_ERR_PARSE);
        put_u32(stl + 80, 4);
        memcpy(stl + 84 + 50 + 12 + 4, &nan_value, 4);
        CHECK_STATUS(infl_mesh_read_memory(ctx, stl, len, "stl", &m), INFL_ERR_PARSE);
        CHECK(strstr(infl_ctx_message(ctx), "byte offset 146: vertex") != NULL);
        for (i = 0; i < 300; i++) garbage[i] = (unsigned char)(i * 37 + 11);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, "obj", &m), INFL_ERR_PARSE);
        CHECK(strstr(infl_ctx_message(ctx), "binary data") != NULL);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, "ply", &m), INFL_ERR_PARSE);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, "off", &m), INFL_ERR_PARSE);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, "stl", &m), INFL_ERR_PARSE);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, NULL, &m), INFL_ERR_PARSE);
        CHECK_STATUS(infl_mesh_read_memory(ctx, garbage, sizeof garbage, "dxf", &m), INFL_ERR_UNSUPPORTED);
        CHECK_STATUS(infl_mesh_read(ctx, "/nonexistent/mesh.obj", &m), INFL_ERR_IO);
        CHECK(strstr(infl_ctx_message(ctx), "/nonexistent/mesh.obj") != NULL);
    }
    infl_ctx_destroy(ctx);
}

static void test_degenerate_faces_reported_and_dropped(void) {
    infl_ctx *ctx = new_ctx();
    infl_mesh m;
    infl_mesh_report r;
    infl_mesh_read_opts opts;
    const char *text = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 1 1 4\nf 2 3 4\n";
    REQUIRE(ctx);
    CHECK_OK(read_text(ctx, text, 0, "obj", &m));
    CHECK(m.num_triangles == 4);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_degenerate_faces == 2 && r.first_degenerate_face == 0);
    infl_mesh_free(ctx, &m);
    infl_mesh_read_opts_defaults(&opts);
    opts.drop_degenerate = 1;
    CHECK_OK(infl_mesh_read_memory_ex(ctx, text, strlen(text), "obj", &opts, &m));
    CHECK(m.num_triangles == 2);
    CHECK(m.triangles[0] == 0 && m.triangles[1] == 1 && m.triangles[2] == 3);
    CHECK_OK(infl_mesh_check(ctx, &m, &r));
    CHECK(r.num_degenerate_faces == 0);
    infl_mesh_free(ctx, &m);
    text = "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
    CHECK_STATUS(infl_mesh_read_memory_ex(ctx, text, strlen(text), "obj", &opts, &m), INFL_ERR_PARSE);
    CHECK(strstr(infl_ctx_message(ctx), "every face is degenerate") != NULL);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_obj_features), TEST(test_obj_ngons), TEST(test_ply_every_type), TEST(test_ply_ascii_and_crlf),
        TEST(test_stl), TEST(test_off), TEST(test_round_trips), TEST(test_bad_input),
        TEST(test_degenerate_faces_reported_and_dropped),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
