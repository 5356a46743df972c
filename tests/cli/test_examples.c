/* The embedding examples of examples/ are built by make and run here. */
#include "../harness.h"
#include "../../inflatable.h"

static const char *build_dir(void) {
    const char *b = getenv("INFL_BUILD");
    return b && *b ? b : "build";
}

static int run(const char *fmt, const char *arg) {
    char cmd[2048];
    int rc;
    snprintf(cmd, sizeof cmd, fmt, build_dir(), arg);
    rc = system(cmd);
    if (rc != 0) fprintf(stderr, "    command failed (%d): %s\n", rc, cmd);
    return rc;
}

static void test_cholesky_example(void) {
    CHECK(run("%s/examples/cholesky_solve tests/data/grid_laplacian_12x12.mtx > %s/ex_chol.txt", "build/test-tmp") == 0);
    {
        FILE *f = fopen("build/test-tmp/ex_chol.txt", "r");
        char line[256] = "";
        double res = 1;
        REQUIRE(f != NULL);
        if (fgets(line, sizeof line, f)) {
            const char *p = strstr(line, "residual ");
            if (p) res = atof(p + 9);
        }
        fclose(f);
        CHECK_MSG(res < 1e-12, "residual in '%s'", line);
    }
    CHECK(run("%s/examples/cholesky_solve %s 2> /dev/null", "/nonexistent.mtx") != 0);
}

static void test_homogenize_example(void) {
    CHECK(run("%s/examples/homogenize_cell cosine 0 > %s/ex_homog.txt", "build/test-tmp") == 0);
    {
        FILE *f = fopen("build/test-tmp/ex_homog.txt", "r");
        char line[512] = "";
        double s1 = 0, s2 = 0;
        REQUIRE(f != NULL);
        if (fgets(line, sizeof line, f)) {
            const char *p = strstr(line, "s = (");
            if (p) sscanf(p, "s = (%lf, %lf)", &s1, &s2);
        }
        fclose(f);
        /* straight tubes: s_perp = 0.647 at Pi = 0.0667 (DESIGN §7), s_par = 1 */
        CHECK_MSG(fabs(s1 - 0.6471) < 0.01 && fabs(s2 - 1.0) < 0.01, "'%s'", line);
    }
}

/* target OBJ to G-code (the whole flow, coarse: a 600 x 400 mm canopy at cell size 130 mm,
   2 shape-optimization iterations to keep the test short) */
static void test_design_to_gcode_example(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    FILE *f;
    char line[512] = "";
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    CHECK_OK(infl_demo_target(ctx, 12, 8, &target));
    CHECK_OK(infl_mesh_write(ctx, "build/test-tmp/ex_canopy.obj", &target));
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
    CHECK(run("%s/examples/design_to_gcode build/test-tmp/ex_canopy.obj %s/ex_canopy.gcode 130 2 > build/test-tmp/ex_design.txt",
              "build/test-tmp") == 0);
    f = fopen("build/test-tmp/ex_design.txt", "r");
    REQUIRE(f != NULL);
    if (!fgets(line, sizeof line, f)) line[0] = 0;
    fclose(f);
    CHECK_MSG(strstr(line, "weld") != NULL && strstr(line, "kPa") != NULL, "'%s'", line);
    f = fopen("build/test-tmp/ex_canopy.gcode", "r");
    REQUIRE(f != NULL);
    {
        int g1 = 0, m2 = 0;
        while (fgets(line, sizeof line, f)) {
            if (strncmp(line, "G1 ", 3) == 0) g1++;
            if (strncmp(line, "M2", 2) == 0) m2++;
        }
        CHECK(g1 > 100);
        CHECK(m2 == 1);
    }
    fclose(f);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_cholesky_example), TEST(test_homogenize_example), TEST(test_design_to_gcode_example),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
