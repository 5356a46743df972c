/* `inflatable simulate`: runs the built tool (BUILD/inflatable) on a sample sheet
   (a pillow with a welded square inside) and checks the inflated OBJ groups, the
   rest mesh correspondence, the JSON report and the exit statuses. */
#include "../harness.h"
#include "../../inflatable.h"
#include "cli_tool.h"

static void test_simulate_svg(void) {
    char out[512], rest[512], json[512], args[2048];
    infl_test_path(out, sizeof out, "sim_inflated.obj");
    infl_test_path(rest, sizeof rest, "sim_rest.obj");
    infl_test_path(json, sizeof json, "sim_report.json");
    snprintf(args, sizeof args, "tests/cli/data/simulate_pillow.svg --pressure 30 --max-edge 1.5 --rest %s --json -o %s",
             rest, out);
    CHECK(cli_tool_run("simulate", args, json) == 0);
    char *report = cli_slurp(json);
    REQUIRE(report);
    const char *keys[] = { "\"energy\"", "\"volume\"", "\"iterations\"", "\"max_strain\"", "\"seconds\"", "\"converged\":true" };
    for (int k = 0; k < 6; k++) CHECK_MSG(strstr(report, keys[k]) != NULL, "JSON lacks %s: %s", keys[k], report);
    free(report);
    /* the inflated OBJ: g top, g bottom, each with the rest mesh's vertex count and order */
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_mesh rm, im;
    REQUIRE(infl_mesh_read(ctx, rest, &rm) == INFL_OK);
    REQUIRE(infl_mesh_read(ctx, out, &im) == INFL_OK);
    CHECK(im.num_vertices == 2 * rm.num_vertices);
    CHECK(im.num_triangles == 2 * rm.num_triangles);
    char *text = cli_slurp(out);
    REQUIRE(text);
    char *gt = strstr(text, "\ng top\n"), *gb = strstr(text, "\ng bottom\n");
    CHECK(gt && gb && gt < gb);
    free(text);
    int fused = -1;
    for (int k = 0; k < rm.num_attributes; k++)
        if (!strcmp(rm.attributes[k].name, "fused")) fused = k;
    REQUIRE(fused >= 0);
    int n = rm.num_vertices, nf = 0;
    double zmax = 0;
    for (int v = 0; v < n; v++) {
        const double *t = im.vertices + 3 * v, *b = im.vertices + 3 * (n + v);
        double d = fabs(t[0] - b[0]) + fabs(t[1] - b[1]) + fabs(t[2] - b[2]);
        if (rm.attributes[fused].values[v] != 0) { CHECK(d == 0); nf++; }
        zmax = fmax(zmax, t[2] - b[2]);
    }
    CHECK(nf > 20);
    CHECK(zmax > 1.0); /* inflated */
    /* the volume of the written surfaces is positive and matches infl_sheet_volume */
    double vol = 0;
    CHECK_OK(infl_sheet_volume(ctx, &rm, im.vertices, im.vertices + 3 * n, &vol));
    CHECK(vol > 100);
    infl_mesh_free(ctx, &rm);
    infl_mesh_free(ctx, &im);
    /* started from its own equilibrium (--start), the same sheet is at equilibrium at once */
    {
        char out2[512];
        infl_test_path(out2, sizeof out2, "sim_restart.obj");
        snprintf(args, sizeof args, "%s --pressure 30 --start %s --json -o %s", rest, out, out2);
        CHECK(cli_tool_run("simulate", args, json) == 0);
        report = cli_slurp(json);
        REQUIRE(report);
        const char *it = strstr(report, "\"iterations\":");
        CHECK_MSG(it && atoi(it + 13) <= 3, "%s", report);
        free(report);
        /* a start that is not an inflated file of this sheet is refused */
        snprintf(args, sizeof args, "%s --pressure 30 --start %s -q -o %s", rest, rest, out2);
        CHECK(cli_tool_run("simulate", args, NULL) == 1);
    }
    /* --planar-fused: every fused vertex stays at z = 0, the sheets mirror images (z -> -z),
       and the volume is close to the free two-sheet one (this pillow stays flat) */
    {
        char out3[512];
        infl_test_path(out3, sizeof out3, "sim_planar.obj");
        snprintf(args, sizeof args, "tests/cli/data/simulate_pillow.svg --pressure 30 --max-edge 1.5 --planar-fused -q -o %s", out3);
        CHECK(cli_tool_run("simulate", args, NULL) == 0);
        infl_mesh pm, rm2;
        REQUIRE(infl_mesh_read(ctx, out3, &pm) == INFL_OK);
        REQUIRE(infl_mesh_read(ctx, rest, &rm2) == INFL_OK);
        REQUIRE(pm.num_vertices == 2 * rm2.num_vertices);
        int fz = -1;
        for (int k = 0; k < rm2.num_attributes; k++)
            if (!strcmp(rm2.attributes[k].name, "fused")) fz = k;
        REQUIRE(fz >= 0);
        int m = rm2.num_vertices, ok_plane = 1, ok_mirror = 1;
        for (int v = 0; v < m; v++) {
            const double *t = pm.vertices + 3 * v, *b = pm.vertices + 3 * (m + v);
            if (rm2.attributes[fz].values[v] != 0 && t[2] != 0) ok_plane = 0;
            if (fabs(t[0] - b[0]) + fabs(t[1] - b[1]) + fabs(t[2] + b[2]) > 1e-9) ok_mirror = 0;
        }
        CHECK(ok_plane);
        CHECK(ok_mirror);
        double pvol = 0;
        CHECK_OK(infl_sheet_volume(ctx, &rm2, pm.vertices, pm.vertices + 3 * m, &pvol));
        CHECK_MSG(fabs(pvol - vol) < 0.02 * vol, "planar-fused volume %.6g against %.6g", pvol, vol);
        infl_mesh_free(ctx, &pm);
        infl_mesh_free(ctx, &rm2);
        /* the coarse-to-fine start (forced; automatic from 60k vertices) reaches the same
           equilibrium: converged, the coarse level reported, the same volume to 1e-3 */
        snprintf(args, sizeof args,
                 "tests/cli/data/simulate_pillow.svg --pressure 30 --max-edge 1.5 --planar-fused --coarse-start --json -o %s",
                 out3);
        CHECK(cli_tool_run("simulate", args, json) == 0);
        report = cli_slurp(json);
        REQUIRE(report);
        CHECK_MSG(strstr(report, "\"coarse_vertices\":") && strstr(report, "\"converged\":true"), "%s", report);
        free(report);
        REQUIRE(infl_mesh_read(ctx, out3, &pm) == INFL_OK);
        REQUIRE(infl_mesh_read(ctx, rest, &rm2) == INFL_OK);
        double cvol = 0;
        CHECK_OK(infl_sheet_volume(ctx, &rm2, pm.vertices, pm.vertices + 3 * m, &cvol));
        CHECK_MSG(fabs(cvol - pvol) < 1e-3 * pvol, "coarse-start volume %.8g against %.8g", cvol, pvol);
        infl_mesh_free(ctx, &pm);
        infl_mesh_free(ctx, &rm2);
    }
    /* a rest mesh with fused marks is accepted as SHEET too */
    snprintf(args, sizeof args, "%s --pressure 30 -q -o %s", rest, out);
    CHECK(cli_tool_run("simulate", args, NULL) == 0);
    infl_ctx_destroy(ctx);
}

/* a sheet file's simulation hints (data-max-edge-mm, data-pressure-kpa, as a design's
   curves.svg has) are the defaults; options given override them */
static void test_simulate_svg_hints(void) {
    char svg[512], out[512], json[512], args[2048];
    infl_test_path(svg, sizeof svg, "sim_hints.svg");
    infl_test_path(out, sizeof out, "sim_hints.obj");
    infl_test_path(json, sizeof json, "sim_hints.json");
    FILE *f = fopen(svg, "w");
    REQUIRE(f);
    fputs("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 30 20\" data-max-edge-mm=\"2.5\" "
          "data-pressure-kpa=\"20\">\n<polygon class=\"outline\" points=\"0,0 30,0 30,20 0,20\"/>\n"
          "<polygon class=\"fuse\" points=\"12,7 18,7 18,13 12,13\"/>\n</svg>\n", f);
    fclose(f);
    snprintf(args, sizeof args, "%s --json -o %s", svg, out);
    CHECK(cli_tool_run("simulate", args, json) == 0);
    char *report = cli_slurp(json);
    REQUIRE(report);
    CHECK_MSG(strstr(report, "\"pressure_kpa\":20,") && strstr(report, "\"max_edge_mm\":2.5,"), "%s", report);
    free(report);
    snprintf(args, sizeof args, "%s --pressure 30 --max-edge 3 --json -o %s", svg, out);
    CHECK(cli_tool_run("simulate", args, json) == 0);
    report = cli_slurp(json);
    REQUIRE(report);
    CHECK_MSG(strstr(report, "\"pressure_kpa\":30,") && strstr(report, "\"max_edge_mm\":3,"), "%s", report);
    free(report);
}

static void test_simulate_usage_and_errors(void) {
    char out[512], args[1024];
    infl_test_path(out, sizeof out, "sim_bad.obj");
    CHECK(cli_tool_run("simulate", "--help", NULL) == 0);
    CHECK(cli_tool_run("simulate", "", NULL) == 2);                                        /* no input */
    CHECK(cli_tool_run("simulate", "tests/cli/data/simulate_pillow.svg", NULL) == 2);      /* no -o */
    snprintf(args, sizeof args, "tests/cli/data/simulate_pillow.svg --pressure -3 -o %s", out);
    CHECK(cli_tool_run("simulate", args, NULL) == 2);
    snprintf(args, sizeof args, "tests/cli/data/simulate_pillow.svg --bogus -o %s", out);
    CHECK(cli_tool_run("simulate", args, NULL) == 2);
    snprintf(args, sizeof args, "tests/cli/data/does_not_exist.svg -o %s", out);
    CHECK(cli_tool_run("simulate", args, NULL) == 1);
}

static const infl_test TESTS[] = {
    TEST(test_simulate_svg), TEST(test_simulate_svg_hints),
    TEST(test_simulate_usage_and_errors),
};
int main(int argc, char **argv) {
    cli_tool_locate(argv[0]);
    return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS));
}
