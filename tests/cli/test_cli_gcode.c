/* `inflatable gcode`: help, exit statuses 0/1/2 (DESIGN §4), outputs written, JSON
   statistics, a sheet too large for the bed reported with the excess. The tool is
   found beside the tests: BUILD/inflatable for BUILD/tests/cli/test_cli_gcode. */
#include "../harness.h"
#include "../../inflatable.h"

static char tool[1024] = "build/inflatable";

static int run(const char *args, const char *out_name) {
    char cmd[4096], out[512];
    int rc;
    infl_test_path(out, sizeof out, out_name);
    snprintf(cmd, sizeof cmd, "%s gcode %s > %s 2>&1", tool, args, out);
    rc = system(cmd);
    if (rc == -1) return -1;
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static char *slurp(const char *name) {
    char path[512];
    FILE *f;
    long n;
    char *s;
    infl_test_path(path, sizeof path, name);
    f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    s = malloc((size_t)n + 1);
    if (fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

/* a sheet of w x h mm with fusing lines every 20 mm */
static void write_sheet(const char *name, double w, double h) {
    infl_ctx *ctx = NULL;
    infl_curve c[64];
    double outline[8] = {0, 0, w, 0, w, h, 0, h}, lines[64][4];
    infl_curve_set s;
    char path[512];
    int k, n = 0;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    c[n].kind = INFL_CURVE_OUTLINE; c[n].closed = 1; c[n].num_points = 4; c[n].points = outline; n++;
    for (k = 1; k < 40 && 20.0 * k < h - 10; k++) {
        lines[k][0] = 10; lines[k][1] = 20.0 * k; lines[k][2] = w - 10; lines[k][3] = 20.0 * k;
        c[n].kind = INFL_CURVE_FUSE; c[n].closed = 0; c[n].num_points = 2; c[n].points = lines[k]; n++;
    }
    s.num_curves = n;
    s.curves = c;
    infl_test_path(path, sizeof path, name);
    CHECK_OK(infl_sheet_svg_write(ctx, path, &s));
    infl_ctx_destroy(ctx);
}

static void test_help_and_usage(void) {
    char *o;
    CHECK(run("--help", "cli_help.txt") == 0);
    o = slurp("cli_help.txt");
    REQUIRE(o);
    CHECK(strstr(o, "usage: inflatable gcode") != NULL && strstr(o, "--dialect") != NULL);
    free(o);
    CHECK(run("", "cli_noargs.txt") == 2);
    CHECK(run("x.svg", "cli_noout.txt") == 2);
    CHECK(run("x.svg -o y.gcode --bogus", "cli_bogus.txt") == 2);
    CHECK(run("x.svg -o y.gcode --dialect fanuc", "cli_dialect.txt") == 2);
    CHECK(run("x.svg -o y.gcode --bed 1560by2487", "cli_bed.txt") == 2);
    CHECK(run("x.svg -o y.gcode --feed -3", "cli_feed.txt") == 2);
    o = slurp("cli_dialect.txt");
    REQUIRE(o);
    CHECK(strstr(o, "fanuc") != NULL);
    free(o);
}

static void test_writes_outputs(void) {
    char args[4096], g[512], d[512], p[512], sv[512], fr[512], in[512], *o, *json;
    write_sheet("cli_sheet.svg", 500, 300);
    infl_test_path(in, sizeof in, "cli_sheet.svg");
    infl_test_path(g, sizeof g, "cli_out.gcode");
    infl_test_path(d, sizeof d, "cli_out.dxf");
    infl_test_path(p, sizeof p, "cli_out.png");
    infl_test_path(sv, sizeof sv, "cli_out.svg");
    infl_test_path(fr, sizeof fr, "cli_frame.gcode");
    remove(g);
    snprintf(args, sizeof args, "%s --feed 1500 --power 9 --dialect linuxcnc --air --dxf %s --preview %s --svg %s --frame %s -o %s",
             in, d, p, sv, fr, g);
    CHECK(run(args, "cli_run.txt") == 0);
    o = slurp("cli_out.gcode");
    REQUIRE(o);
    CHECK(strstr(o, "\nG21\n") && strstr(o, "\nM3 S500\n") && strstr(o, "F1500\n") && strstr(o, "\nM8\n"));
    CHECK(strstr(o, "\nM2\n") != NULL && o[strlen(o) - 1] == '\n');
    free(o);
    o = slurp("cli_out.dxf");
    CHECK(o && strstr(o, "LWPOLYLINE"));
    free(o);
    o = slurp("cli_out.png");
    CHECK(o && memcmp(o, "\x89PNG", 4) == 0);
    free(o);
    o = slurp("cli_frame.gcode");
    CHECK(o && strstr(o, "(inflatable") == o && strstr(o, "\nG0 X") && strstr(o, "\nM2\n") && !strstr(o, "M3"));
    free(o);
    o = slurp("cli_out.svg");
    CHECK(o && strstr(o, "class=\"outline\""));
    free(o);
    o = slurp("cli_run.txt");
    CHECK(o && strstr(o, "welds") && strstr(o, "travel"));
    free(o);
    /* JSON statistics */
    snprintf(args, sizeof args, "%s --json --no-teardrops -o %s", in, g);
    CHECK(run(args, "cli_json.txt") == 0);
    json = slurp("cli_json.txt");
    REQUIRE(json);
    CHECK(json[0] == '{' && strstr(json, "\"weld_length_mm\":") && strstr(json, "\"travel_length_mm\":") &&
          strstr(json, "\"estimated_seconds\":") && strstr(json, "\"pruned\":0") && strstr(json, "\"merged\":0") && strstr(json, "\"teardrops\":0"));
    {
        /* weld length: outline 1600 + 14 lines of 480 */
        const char *w = strstr(json, "\"weld_length_mm\":");
        double v = 0;
        if (w) infl_parse_double(w + 17, &v);
        CHECK_NEAR(v, 1600 + 14 * 480, 1e-6);
    }
    free(json);
}

static void test_errors(void) {
    char args[2000], in[512], g[512], *o;
    infl_test_path(g, sizeof g, "cli_err.gcode");
    CHECK(run("does-not-exist.svg -o /dev/null", "cli_missing.txt") == 1);
    write_sheet("cli_big.svg", 2000, 3000);
    infl_test_path(in, sizeof in, "cli_big.svg");
    remove(g);
    snprintf(args, sizeof args, "%s -o %s", in, g);
    CHECK(run(args, "cli_big.txt") == 1);
    o = slurp("cli_big.txt");
    REQUIRE(o);
    CHECK_MSG(strstr(o, "too large by") != NULL && strstr(o, "out of bounds") != NULL, "stderr: %s", o);
    free(o);
    o = slurp("cli_err.gcode");
    CHECK(o == NULL); /* nothing written */
    free(o);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_help_and_usage),
        TEST(test_writes_outputs),
        TEST(test_errors),
    };
    /* BUILD/tests/cli/test_cli_gcode -> BUILD/inflatable */
    if (argc > 0 && argv[0]) {
        const char *cut = strstr(argv[0], "/tests/cli/");
        if (cut && (size_t)(cut - argv[0]) + 12 < sizeof tool) {
            memcpy(tool, argv[0], (size_t)(cut - argv[0]));
            strcpy(tool + (cut - argv[0]), "/inflatable");
        }
    }
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
