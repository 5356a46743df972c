/* The embedding examples of examples/ are built by make and run here. */
#include "../harness.h"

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

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_cholesky_example), TEST(test_homogenize_example),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
