/* `inflatable homogenize`: runs the built tool (BUILD/inflatable, found next to this
   test's BUILD/tests/cli/ directory); checks the JSON fields of DESIGN §4 and the
   exit statuses. */
#include "../harness.h"
#include "../../inflatable.h"
#include <sys/wait.h>

static char tool[1024] = "build/inflatable";

static int run(const char *args, const char *outfile, const char *errfile) {
    char cmd[4096];
    int rc;
    snprintf(cmd, sizeof cmd, "%s homogenize %s >%s 2>%s", tool, args, outfile ? outfile : "/dev/null",
             errfile ? errfile : "/dev/null");
    rc = system(cmd);
    if (rc == -1 || !WIFEXITED(rc)) return -1;
    return WEXITSTATUS(rc);
}

static char *slurp(const char *path) {
    static char buf[65536];
    size_t n;
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return buf;
}

/* the number after "key": (first element for arrays) */
static double json_num(const char *text, const char *key, int index) {
    char pat[64];
    const char *p;
    double v = NAN;
    int k;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    p = strstr(text, pat);
    if (!p) return NAN;
    p += strlen(pat);
    while (*p == '[') p++;
    for (k = 0; k < index; k++) {
        while (*p && *p != ',') p++;
        if (*p) p++;
        while (*p == '[') p++;
    }
    if (!infl_parse_double(p, &v)) return NAN;
    return v;
}

static void test_homogenize_json_fields(void) {
    char out[512], args[1024], *text;
    const char *keys[] = {"s", "s3", "Cs", "q", "kb_min", "kb_max", "ks_min", "ks_max", "volume",
                          "newton_iterations", "seconds", "energy", "pi", "planar"};
    int k;
    infl_test_path(out, sizeof out, "homogenize_tubes.json");
    snprintf(args, sizeof args, "--family tubes --params 0 --resolution 8 --json");
    CHECK(run(args, out, NULL) == 0);
    text = slurp(out);
    REQUIRE(text != NULL);
    for (k = 0; k < (int)(sizeof keys / sizeof keys[0]); k++) {
        char pat[64];
        snprintf(pat, sizeof pat, "\"%s\":", keys[k]);
        CHECK_MSG(strstr(text, pat) != NULL, "missing %s in %s", keys[k], text);
    }
    /* tubes at Pi = 1/15 (defaults: 300 kPa, h 5, E 300, t 0.075): s_perp 0.647119, s_par 1.000180
       (DESIGN §7), within the discretization error of an unstructured mesh with 8 edges per channel width */
    CHECK_NEAR(json_num(text, "s", 0), 0.647119, 0.008);
    CHECK_NEAR(json_num(text, "s", 1), 1.000180, 3e-3);
    CHECK_NEAR(json_num(text, "pi", 0), 1.0 / 15, 1e-12);
    CHECK(strstr(text, "\"planar\":true") != NULL);
    CHECK(json_num(text, "Cs", 4) > 0);  /* C_yy (along the tubes) */
    CHECK(json_num(text, "kb_max", 0) > 100 * fabs(json_num(text, "kb_min", 0)));
    /* the same cell at twice the size and the same Pi: same s, stiffness per area unchanged, kb x 4 */
    infl_test_path(out, sizeof out, "homogenize_tubes10.json");
    {
        double s0 = json_num(text, "s", 0), kb = json_num(text, "kb_max", 0), c11 = json_num(text, "Cs", 4), e;
        CHECK(run("--family tubes --params 0 --resolution 8 --json --cell-size 10 --pressure 150", out, NULL) == 0);
        text = slurp(out);
        REQUIRE(text != NULL);
        CHECK_NEAR(json_num(text, "s", 0), s0, 1e-9);
        CHECK_REL(json_num(text, "Cs", 4), c11, 1e-7);
        e = json_num(text, "kb_max", 0);
        CHECK_REL(e, 4 * kb, 1e-6);
    }
}

static void test_homogenize_errors(void) {
    char err[512], *text;
    infl_test_path(err, sizeof err, "homogenize_err.txt");
    CHECK(run("--family cosine --params 2 --resolution 8", NULL, err) == 1);
    text = slurp(err);
    CHECK(text && strstr(text, "A") && strstr(text, "0.9"));
    CHECK(run("--family nosuch", NULL, NULL) == 2);
    CHECK(run("--params 0.1", NULL, NULL) == 2);
    CHECK(run("--family dash --params 0.1", NULL, NULL) == 2);
    CHECK(run("--family cosine --params 0.1 --pressure -3", NULL, NULL) == 2);
    CHECK(run("--help", NULL, NULL) == 0);
}

static const infl_test TESTS[] = {
    TEST(test_homogenize_json_fields),
    TEST(test_homogenize_errors),
};
int main(int argc, char **argv) {
    const char *p = strstr(argv[0], "/tests/cli/");
    if (p) snprintf(tool, sizeof tool, "%.*s/inflatable", (int)(p - argv[0]), argv[0]);
    return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS));
}
