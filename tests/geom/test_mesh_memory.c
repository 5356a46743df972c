/* tests of the mesh code's use of memory and of the C locale: every allocation of the
   readers, writers, checker and BVH goes through the context's allocator (no leak, no
   foreign free, also on failed reads and when allocations fail), and a comma
   LC_NUMERIC locale changes neither the files written nor the values read. */
#include "../harness.h"
#include "geom/geom.h"
#include <locale.h>

/* ---- a counting allocator that knows every live block (open addressing on the pointer) */
#define TRACK_CAP 65536
typedef struct counting_alloc {
    void *blocks[TRACK_CAP];
    long live, mallocs, frees, foreign;
    long fail_after;   /* allocations allowed before failing; < 0: never fail */
} counting_alloc;

static size_t track_slot(counting_alloc *a, void *p, int insert) {
    size_t h = ((uintptr_t)p >> 4) * 11400714819323198485ull % TRACK_CAP;
    while (a->blocks[h] && a->blocks[h] != p) h = (h + 1) % TRACK_CAP;
    (void)insert;
    return h;
}
static void track_remove(counting_alloc *a, size_t h) { /* backward-shift deletion */
    size_t j = h;
    a->blocks[h] = NULL;
    for (;;) {
        size_t home;
        j = (j + 1) % TRACK_CAP;
        if (!a->blocks[j]) return;
        home = ((uintptr_t)a->blocks[j] >> 4) * 11400714819323198485ull % TRACK_CAP;
        if ((j > h && (home <= h || home > j)) || (j < h && (home <= h && home > j))) {
            a->blocks[h] = a->blocks[j];
            a->blocks[j] = NULL;
            h = j;
        }
    }
}
static void *count_malloc(void *user, size_t size) {
    counting_alloc *a = (counting_alloc *)user;
    void *p;
    if (a->fail_after >= 0 && a->mallocs >= a->fail_after) return NULL;
    if (a->live >= TRACK_CAP / 2) return NULL;
    p = malloc(size ? size : 1);
    if (!p) return NULL;
    a->blocks[track_slot(a, p, 1)] = p;
    a->mallocs++;
    a->live++;
    return p;
}
static void *count_realloc(void *user, void *ptr, size_t size) {
    counting_alloc *a = (counting_alloc *)user;
    size_t h;
    void *p;
    if (!ptr) return count_malloc(user, size);
    h = track_slot(a, ptr, 0);
    if (a->blocks[h] != ptr) { a->foreign++; return NULL; }
    if (a->fail_after >= 0 && a->mallocs >= a->fail_after) return NULL;
    p = realloc(ptr, size ? size : 1);
    if (!p) return NULL;
    a->mallocs++; /* counts as an allocation event for fail_after */
    a->frees++;
    track_remove(a, h);
    a->blocks[track_slot(a, p, 1)] = p;
    return p;
}
static void count_free(void *user, void *ptr) {
    counting_alloc *a = (counting_alloc *)user;
    size_t h;
    if (!ptr) return;
    h = track_slot(a, ptr, 0);
    if (a->blocks[h] != ptr) { a->foreign++; return; }
    free(ptr);
    track_remove(a, h);
    a->frees++;
    a->live--;
}

static infl_ctx *counting_ctx(counting_alloc *a) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_ctx_config_defaults(&cfg);
    cfg.malloc_fn = count_malloc;
    cfg.realloc_fn = count_realloc;
    cfg.free_fn = count_free;
    cfg.alloc_user = a;
    cfg.num_threads = 2;
    return infl_ctx_create(&ctx, &cfg) == INFL_OK ? ctx : NULL;
}

static const char *OBJ_TEXT =
    "#g top\n#g bottom\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.5\nv 0.5 0.5 1\ng top\nf 1 2 3 4\ng bottom\nf 1 2 5\nf 2 3 5 \\\n\n"
    "# attr fused vertex 1\n#a 1\n#a 0\n#a 0\n#a 1\n#a 0.25\n# attr w face 2\n#a 1 2\n#a 3 4\n#a 5 6\n"; /* per face of the file */
static const char *PLY_TEXT =
    "ply\nformat ascii 1.0\ncomment group a\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property double k_0\nproperty double k_1\nelement face 2\nproperty list uchar int vertex_indices\nproperty int face_group\n"
    "property float q\nend_header\n0 0 0 1 2\n1 0 0 3 4\n1 1 0 5 6\n0 1 0 7 8\n3 0 1 2 0 0.5\n3 0 2 3 0 1.5\n";
static const char *OFF_TEXT = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n";
static const char *STL_TEXT = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
                              "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";

static void exercise(infl_ctx *ctx, int *failures) {
    static const struct { const char *fmt; const char **text; } inputs[] = {
        {"obj", &OBJ_TEXT}, {"ply", &PLY_TEXT}, {"off", &OFF_TEXT}, {"stl", &STL_TEXT}};
    static const char *bad[] = {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "v 0 0 0\nf 1 1\n", "ply\nformat ascii 1.0\nelement vertex 99\n"};
    size_t k;
    char path[512];
    for (k = 0; k < 4; k++) {
        infl_mesh m, back;
        infl_mesh_report r;
        infl_mesh_bvh *bvh = NULL;
        infl_status s = infl_mesh_read_memory(ctx, *inputs[k].text, strlen(*inputs[k].text), inputs[k].fmt, &m);
        if (s != INFL_OK) { (*failures)++; continue; }
        if (infl_mesh_check(ctx, &m, &r) != INFL_OK) (*failures)++;
        if (infl_mesh_bvh_build(ctx, &m, &bvh) == INFL_OK) {
            double q[3] = {0.2, 0.3, 0.4};
            infl_closest_point cp;
            infl_mesh_bvh_closest(bvh, q, &cp);
            infl_mesh_bvh_free(ctx, bvh);
        } else {
            (*failures)++;
        }
        infl_test_path(path, sizeof path, k % 2 ? "mesh_memory.ply" : "mesh_memory.obj");
        if (infl_mesh_write(ctx, path, &m) != INFL_OK || infl_mesh_read(ctx, path, &back) != INFL_OK) (*failures)++;
        else infl_mesh_free(ctx, &back);
        if (infl_mesh_copy(ctx, &m, &back) == INFL_OK) infl_mesh_free(ctx, &back);
        infl_mesh_free(ctx, &m);
    }
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        infl_mesh m;
        if (infl_mesh_read_memory(ctx, bad[k], strlen(bad[k]), NULL, &m) == INFL_OK) {
            (*failures)++;
            infl_mesh_free(ctx, &m);
        }
    }
}

static void test_counting_allocator_sees_everything(void) {
    static counting_alloc a;
    infl_ctx *ctx;
    int failures = 0;
    memset(&a, 0, sizeof a);
    a.fail_after = -1;
    ctx = counting_ctx(&a);
    REQUIRE(ctx);
    exercise(ctx, &failures);
    CHECK(failures == 0);
    infl_ctx_destroy(ctx);
    CHECK_MSG(a.live == 0, "%ld blocks leaked", a.live);
    CHECK_MSG(a.foreign == 0, "%ld frees or reallocs of blocks not ours", a.foreign);
    CHECK(a.mallocs > 50);
}

/* every allocation may fail: the readers return INFL_ERR_NO_MEMORY (never crash, never leak) */
static void test_allocation_failures(void) {
    static counting_alloc a;
    long n;
    int leaks = 0, foreign = 0, no_memory = 0;
    for (n = 0; n < 400; n += 3) {
        infl_ctx_config cfg;
        infl_ctx *ctx = NULL;
        int k;
        memset(&a, 0, sizeof a);
        a.fail_after = -1;
        infl_ctx_config_defaults(&cfg);
        cfg.malloc_fn = count_malloc;
        cfg.realloc_fn = count_realloc;
        cfg.free_fn = count_free;
        cfg.alloc_user = &a;
        cfg.num_threads = 1;
        if (infl_ctx_create(&ctx, &cfg) != INFL_OK) continue;
        a.fail_after = a.mallocs + n;
        for (k = 0; k < 4; k++) {
            static const char *fmts[] = {"obj", "ply", "off", "stl"};
            const char *texts[] = {OBJ_TEXT, PLY_TEXT, OFF_TEXT, STL_TEXT};
            infl_mesh m;
            infl_mesh_report r;
            infl_status s = infl_mesh_read_memory(ctx, texts[k], strlen(texts[k]), fmts[k], &m);
            if (s == INFL_ERR_NO_MEMORY) no_memory++;
            if (s == INFL_OK) {
                infl_mesh_check(ctx, &m, &r);
                infl_mesh_free(ctx, &m);
            }
        }
        a.fail_after = -1;
        infl_ctx_destroy(ctx);
        leaks += a.live != 0;
        foreign += a.foreign != 0;
    }
    CHECK_MSG(leaks == 0, "%d runs leaked", leaks);
    CHECK(foreign == 0);
    CHECK(no_memory > 10);
}

static int write_and_load(infl_ctx *ctx, const infl_mesh *m, const char *name, char **bytes, size_t *size) {
    char path[512];
    infl_test_path(path, sizeof path, name);
    if (infl_mesh_write(ctx, path, m) != INFL_OK) return 0;
    return infl__read_file(ctx, path, 0, bytes, size) == INFL_OK;
}

static void test_comma_locale(void) {
    static const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "nl_NL.UTF-8"};
    infl_ctx *ctx = NULL;
    infl_mesh m, back;
    char *c_bytes[2] = {NULL, NULL}, *comma_bytes[2] = {NULL, NULL};
    size_t c_size[2], comma_size[2], k;
    const char *got = NULL;
    const char *ci = getenv("CI");
    static const char *files[] = {"mesh_locale.obj", "mesh_locale.ply"};
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    REQUIRE(infl_mesh_read_memory(ctx, OBJ_TEXT, strlen(OBJ_TEXT), "obj", &m) == INFL_OK);
    for (k = 0; k < 2; k++) CHECK(write_and_load(ctx, &m, files[k], &c_bytes[k], &c_size[k]));
    for (k = 0; k < sizeof names / sizeof names[0] && !got; k++)
        if (setlocale(LC_NUMERIC, names[k]) && strcmp(localeconv()->decimal_point, ",") == 0) got = names[k];
    if (!got) {
        setlocale(LC_NUMERIC, "C");
        if (ci && strcmp(ci, "true") == 0) CHECK_MSG(0, "no comma locale installed (CI needs de_DE.UTF-8: .ci/install.d/mesh.sh)");
        else printf("    note: no comma locale (de_DE.UTF-8) installed; locale test skipped\n");
        for (k = 0; k < 2; k++) infl__free(ctx, c_bytes[k]);
        infl_mesh_free(ctx, &m);
        infl_ctx_destroy(ctx);
        return;
    }
    {
        char probe[32];
        snprintf(probe, sizeof probe, "%.1f", 0.5);
        CHECK(strcmp(probe, "0,5") == 0); /* the locale really is active */
    }
    for (k = 0; k < 2; k++) {
        CHECK(write_and_load(ctx, &m, files[k], &comma_bytes[k], &comma_size[k]));
        CHECK_MSG(comma_bytes[k] && c_bytes[k] && comma_size[k] == c_size[k] && memcmp(comma_bytes[k], c_bytes[k], c_size[k]) == 0,
                  "%s differs under %s", files[k], got);
        {
            char path[512];
            infl_test_path(path, sizeof path, files[k]);
            CHECK_OK(infl_mesh_read(ctx, path, &back));
            CHECK(back.num_vertices == 5 && back.vertices[3 * 3 + 2] == 0.5 && back.vertices[3 * 4] == 0.5);
            if (back.num_attributes > 0) CHECK(back.attributes[0].values[4] == 0.25);
            infl_mesh_free(ctx, &back);
        }
        infl__free(ctx, c_bytes[k]);
        infl__free(ctx, comma_bytes[k]);
    }
    setlocale(LC_NUMERIC, "C");
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_counting_allocator_sees_everything), TEST(test_allocation_failures), TEST(test_comma_locale),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
