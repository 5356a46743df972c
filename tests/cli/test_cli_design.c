/* `inflatable design`: runs the built tool (BUILD/inflatable) on a small canopy target
   (cell 100 mm, one shape-optimization iteration) and checks the files of DESIGN §4, the
   report's fields against the written inflated sheet, and that an existing output
   directory is left alone without --force. */
#include "../harness.h"
#include "../../inflatable.h"
#include "cli_tool.h"
#include <sys/stat.h>

static void test_design_writes_the_contract_files(void) {
    char target_path[512], dir[512], path[1024], args[2048], stdout_path[512];
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_mesh target;
    CHECK_OK(infl_demo_target(ctx, 12, 8, &target));
    infl_test_path(target_path, sizeof target_path, "cli_design_canopy.obj");
    CHECK_OK(infl_mesh_write(ctx, target_path, &target));
    infl_test_path(dir, sizeof dir, "cli_design_out");
    infl_test_path(stdout_path, sizeof stdout_path, "cli_design_stdout.json");
    snprintf(args, sizeof args, "%s --cell-size 100 --mesh-edge 0.1667 --shape-opt-iterations 1 --json --force -o %s",
             target_path, dir);
    CHECK(cli_tool_run("design", args, stdout_path) == 0);
    const char *files[] = {"target.obj", "curves.svg", "design.gcode", "sheet.obj", "inflated.obj", "flat.obj",
                           "preview.png", "report.json"};
    for (int k = 0; k < 8; k++) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", dir, files[k]);
        CHECK_MSG(stat(path, &sb) == 0 && sb.st_size > 0, "%s missing or empty", path);
    }
    snprintf(path, sizeof path, "%s/report.json", dir);
    char *report = cli_slurp(path), *printed = cli_slurp(stdout_path);
    REQUIRE(report && printed);
    CHECK_MSG(strcmp(report, printed) == 0, "--json prints report.json");
    const char *keys[] = {"shape_error_mean_rel", "shape_error_max_rel", "shape_error_mean_rel_before_shape_opt",
                          "shape_error_max_rel_before_shape_opt", "shape_error_mean_rel_attracted",
                          "release_shift_mean_rel"};
    for (int k = 0; k < 6; k++) {
        double v = cli_json_number(report, keys[k], 0);
        CHECK_MSG(isfinite(v) && v >= 0 && v < 0.2, "%s = %g", keys[k], v);
    }
    CHECK(strstr(report, "\"shape_warning\":\"") != NULL);
    CHECK(strstr(report, "\"remesh_check\":{") != NULL);
    CHECK(strstr(report, "\"flat_start_check\":{") != NULL);
    CHECK(strstr(report, "\"seconds\":{") != NULL);
    /* inflated.obj: both sheets, sheet.obj's vertex count each; the reported mean error is
       that of its top sheet's fused vertices */
    infl_mesh sheet, inflated;
    snprintf(path, sizeof path, "%s/sheet.obj", dir);
    REQUIRE(infl_mesh_read(ctx, path, &sheet) == INFL_OK);
    snprintf(path, sizeof path, "%s/inflated.obj", dir);
    REQUIRE(infl_mesh_read(ctx, path, &inflated) == INFL_OK);
    CHECK(inflated.num_vertices == 2 * sheet.num_vertices);
    int fused = -1;
    for (int k = 0; k < sheet.num_attributes; k++)
        if (!strcmp(sheet.attributes[k].name, "fused")) fused = k;
    REQUIRE(fused >= 0);
    infl_mesh_bvh *bvh = NULL;
    CHECK_OK(infl_mesh_bvh_build(ctx, &target, &bvh));
    double sum = 0, diag = cli_json_number(report, "bbox_diagonal_mm", 0);
    int32_t n = 0;
    for (int32_t v = 0; v < sheet.num_vertices; v++) {
        if (sheet.attributes[fused].values[v] == 0) continue;
        infl_closest_point cp;
        infl_mesh_bvh_closest(bvh, inflated.vertices + 3 * (size_t)v, &cp);
        sum += cp.distance;
        n++;
    }
    REQUIRE(n > 0 && diag > 0);
    /* OBJ decimals round the positions: agreement to 1e-6 of the diagonal */
    CHECK_MSG(fabs(sum / n / diag - cli_json_number(report, "shape_error_mean_rel", 0)) < 1e-6, "%g vs %g",
              sum / n / diag, cli_json_number(report, "shape_error_mean_rel", 0));
    infl_mesh_bvh_free(ctx, bvh);
    /* an existing directory without --force: an error, and report.json untouched */
    snprintf(args, sizeof args, "%s --cell-size 100 --shape-opt-iterations 1 -o %s", target_path, dir);
    CHECK(cli_tool_run("design", args, NULL) == 1);
    snprintf(path, sizeof path, "%s/report.json", dir);
    char *again = cli_slurp(path);
    CHECK(again && strcmp(again, report) == 0);
    free(again);
    free(report);
    free(printed);
    infl_mesh_free(ctx, &sheet);
    infl_mesh_free(ctx, &inflated);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

static void test_design_usage_errors(void) {
    char out[512], args[1024];
    infl_test_path(out, sizeof out, "cli_design_bad");
    CHECK(cli_tool_run("design", "--help", NULL) == 0);
    CHECK(cli_tool_run("design", "", NULL) == 2); /* no target */
    snprintf(args, sizeof args, "tests/cli/data/does_not_exist.obj --force -o %s", out);
    CHECK(cli_tool_run("design", args, NULL) == 1);
    snprintf(args, sizeof args, "tests/cli/data/does_not_exist.obj --cell-size -4 --force -o %s", out);
    CHECK(cli_tool_run("design", args, NULL) == 2);
}

static const infl_test TESTS[] = {
    TEST(test_design_writes_the_contract_files),
    TEST(test_design_usage_errors),
};
int main(int argc, char **argv) {
    cli_tool_locate(argv[0]);
    return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS));
}
