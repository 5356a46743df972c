/* `inflatable mesh`: runs the built tool (BUILD/inflatable, found next to this
   test's BUILD/tests/cli/ directory) on sample sheets via system(). */
#include "../harness.h"
#include "../../inflatable.h"
#include <sys/wait.h>

static char tool[1024] = "build/inflatable";

static int run(const char *args, const char *errfile) {
    char cmd[4096];
    int rc;
    snprintf(cmd, sizeof cmd, "%s mesh %s >/dev/null 2>%s", tool, args, errfile ? errfile : "/dev/null");
    rc = system(cmd);
    if (rc == -1 || !WIFEXITED(rc)) return -1;
    return WEXITSTATUS(rc);
}

static int file_contains(const char *path, const char *needle) {
    char buf[8192];
    size_t n;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return strstr(buf, needle) != NULL;
}

static void test_mesh_sample(void) {
    char out[512], args[2048];
    infl_ctx *ctx = NULL;
    infl_mesh m;
    int k, fused = -1;
    infl_test_path(out, sizeof out, "mesh_sheet.obj");
    snprintf(args, sizeof args, "tests/cli/data/mesh_sheet.svg --min-angle 30 --max-area 4 -q -o %s", out);
    CHECK(run(args, NULL) == 0);
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    CHECK_OK(infl_mesh_read(ctx, out, &m));
    CHECK(m.num_vertices > 500 && m.num_triangles > 1000);
    for (k = 0; k < m.num_attributes; k++)
        if (!strcmp(m.attributes[k].name, "fused")) fused = k;
    CHECK(fused >= 0);
    if (fused >= 0) {
        int32_t i, nf = 0;
        for (i = 0; i < m.num_vertices; i++) nf += m.attributes[fused].values[i] == 1.0;
        CHECK(nf > 100 && nf < m.num_vertices);
    }
    for (k = 0; k < m.num_triangles; k++) {
        const int32_t *t = m.triangles + 3 * k;
        const double *a = m.vertices + 3 * t[0], *b = m.vertices + 3 * t[1], *c = m.vertices + 3 * t[2];
        double A = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        if (!(A > 0 && A <= 4.0 * (1 + 1e-9))) { CHECK(!"triangle not CCW or too large"); break; }
    }
    infl_mesh_free(ctx, &m);
    /* PLY output with the same marks */
    infl_test_path(out, sizeof out, "mesh_sheet.ply");
    snprintf(args, sizeof args, "tests/cli/data/mesh_sheet.svg -q -o %s --json", out);
    CHECK(run(args, NULL) == 0);
    CHECK(file_contains(out, "property double fused"));
    infl_ctx_destroy(ctx);
}

static void test_mesh_usage_and_errors(void) {
    char bad[512], err[512], args[2048], out[512];
    FILE *f;
    CHECK(run("--help", NULL) == 0);
    CHECK(run("", NULL) == 2);
    CHECK(run("tests/cli/data/mesh_sheet.svg", NULL) == 2);          /* no -o */
    CHECK(run("tests/cli/data/mesh_sheet.svg --min-angle 50 -o x.obj", NULL) == 2);
    CHECK(run("tests/cli/data/mesh_sheet.svg --bogus -o x.obj", NULL) == 2);
    infl_test_path(bad, sizeof bad, "bowtie.svg");
    infl_test_path(err, sizeof err, "bowtie.err");
    infl_test_path(out, sizeof out, "bowtie.obj");
    f = fopen(bad, "wb");
    REQUIRE(f != NULL);
    fputs("<svg viewBox=\"0 0 10 10\">\n<polygon class=\"outline\"\n points=\"0,0 10,10 10,0 0,10\"/>\n</svg>\n", f);
    fclose(f);
    snprintf(args, sizeof args, "%s -q -o %s", bad, out);
    CHECK(run(args, err) == 1);
    CHECK(file_contains(err, "bowtie.svg:2:"));
    CHECK(file_contains(err, "intersects itself"));
    snprintf(args, sizeof args, "/nonexistent/none.svg -q -o %s", out);
    CHECK(run(args, NULL) == 1);
}

static const infl_test TESTS[] = {
    TEST(test_mesh_sample),
    TEST(test_mesh_usage_and_errors),
};
int main(int argc, char **argv) {
    /* BUILD/tests/cli/test_cli_mesh -> BUILD/inflatable */
    const char *p = strstr(argv[0], "/tests/cli/");
    if (p) snprintf(tool, sizeof tool, "%.*s/inflatable", (int)(p - argv[0]), argv[0]);
    return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS));
}
