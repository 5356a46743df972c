/* `inflatable homogenize`: runs the built tool (cli_tool.h); checks the JSON fields of
   DESIGN §4 and the exit statuses. */
#include "../harness.h"
#include "../../inflatable.h"
#include "cli_tool.h"

static void test_homogenize_json_fields(void) {
    char out[512], args[1024], *text;
    const char *keys[] = {"s", "s3", "Cs", "q", "kb_min", "kb_max", "ks_min", "ks_max", "volume",
                          "newton_iterations", "seconds", "energy", "pi", "planar"};
    int k;
    infl_test_path(out, sizeof out, "homogenize_tubes.json");
    snprintf(args, sizeof args, "--family tubes --params 0 --resolution 8 --json");
    CHECK(cli_tool_run_err("homogenize", args, out, NULL) == 0);
    text = cli_slurp(out);
    REQUIRE(text != NULL);
    for (k = 0; k < (int)(sizeof keys / sizeof keys[0]); k++) {
        char pat[64];
        snprintf(pat, sizeof pat, "\"%s\":", keys[k]);
        CHECK_MSG(strstr(text, pat) != NULL, "missing %s in %s", keys[k], text);
    }
    /* tubes at Pi = 1/15 (defaults: 300 kPa, h 5, E 300, t 0.075): s_perp 0.647119, s_par 1.000180
       (DESIGN §7), within the discretization error of an unstructured mesh with 8 edges per channel width */
    CHECK_NEAR(cli_json_number(text, "s", 0), 0.647119, 0.008);
    CHECK_NEAR(cli_json_number(text, "s", 1), 1.000180, 3e-3);
    CHECK_NEAR(cli_json_number(text, "pi", 0), 1.0 / 15, 1e-12);
    CHECK(strstr(text, "\"planar\":true") != NULL);
    CHECK(cli_json_number(text, "Cs", 4) > 0);  /* C_yy (along the tubes) */
    CHECK(cli_json_number(text, "kb_max", 0) > 100 * fabs(cli_json_number(text, "kb_min", 0)));
    /* the same cell at twice the size and the same Pi: same s, stiffness per area unchanged, kb x 4 */
    infl_test_path(out, sizeof out, "homogenize_tubes10.json");
    {
        double s0 = cli_json_number(text, "s", 0), kb = cli_json_number(text, "kb_max", 0), c11 = cli_json_number(text, "Cs", 4), e;
        CHECK(cli_tool_run_err("homogenize", "--family tubes --params 0 --resolution 8 --json --cell-size 10 --pressure 150",
                               out, NULL) == 0);
        free(text);
        text = cli_slurp(out);
        REQUIRE(text != NULL);
        CHECK_NEAR(cli_json_number(text, "s", 0), s0, 1e-9);
        CHECK_REL(cli_json_number(text, "Cs", 4), c11, 1e-7);
        e = cli_json_number(text, "kb_max", 0);
        CHECK_REL(e, 4 * kb, 1e-6);
    }
    free(text);
}

static void test_homogenize_errors(void) {
    char err[512], *text;
    infl_test_path(err, sizeof err, "homogenize_err.txt");
    CHECK(cli_tool_run_err("homogenize", "--family cosine --params 2 --resolution 8", NULL, err) == 1);
    text = cli_slurp(err);
    CHECK(text && strstr(text, "A") && strstr(text, "0.9"));
    free(text);
    CHECK(cli_tool_run_err("homogenize", "--family nosuch", NULL, NULL) == 2);
    CHECK(cli_tool_run_err("homogenize", "--params 0.1", NULL, NULL) == 2);
    CHECK(cli_tool_run_err("homogenize", "--family dash --params 0.1", NULL, NULL) == 2);
    CHECK(cli_tool_run_err("homogenize", "--family cosine --params 0.1 --pressure -3", NULL, NULL) == 2);
    CHECK(cli_tool_run_err("homogenize", "--help", NULL, NULL) == 0);
}

static const infl_test TESTS[] = {
    TEST(test_homogenize_json_fields),
    TEST(test_homogenize_errors),
};
int main(int argc, char **argv) {
    cli_tool_locate(argv[0]);
    return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS));
}
