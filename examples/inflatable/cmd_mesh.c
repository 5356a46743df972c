/* inflatable mesh SHEET.svg [--min-angle 28] [--max-area MM2] [--max-edge MM] [--json] -o OUT.obj
   Quality triangle mesh of a sheet conforming to its outline, fusing curves and
   holes; writes OBJ or PLY (by extension) with the per-vertex marks "fused",
   "hole_rim", "boundary" and "curve" as mesh attributes. */
#include "cli.h"
#include <string.h>

static void infl_cmd_mesh_help(FILE *out) {
    fprintf(out,
            "usage: inflatable mesh SHEET.svg [--min-angle DEG] [--max-area MM2] [--max-edge MM] [--json] [-q] -o OUT.obj\n"
            "\n"
            "Quality triangle mesh of a sheet (SVG in mm: class=\"outline\", \"fuse\", \"hole\") that\n"
            "conforms to the outline, the fusing curves and the hole outlines.\n"
            "\n"
            "  --min-angle DEG   smallest triangle angle, at most 34 (default 28)\n"
            "  --max-area MM2    largest triangle area (default: none)\n"
            "  --max-edge MM     longest edge; the curves are also resampled at it (default: none)\n"
            "  --json            print a JSON summary on stdout\n"
            "  -q                no progress bar\n"
            "  -o OUT            output mesh, .obj or .ply, with vertex attributes fused, hole_rim,\n"
            "                    boundary, curve (OBJ: '# attr' comment blocks; PLY: vertex properties)\n"
            "\n"
            "Exit status: 0 success, 1 error (message names the file and place), 2 bad usage.\n");
}

int infl_cmd_mesh(int argc, char **argv) {
    const char *in = NULL, *outp = NULL, *v;
    int i, json = 0, quiet = 0;
    infl_sheet_mesh_opts o;
    infl_sheet_mesh_info info;
    infl_curve_set cs;
    infl_mesh mesh;
    infl_ctx *ctx;
    infl_status st;
    infl_sheet_mesh_defaults(&o);
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { infl_cmd_mesh_help(stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "--min-angle", &v)) {
            if (!infl_cli_parse_double(v, &o.min_angle_deg) || o.min_angle_deg < 0 || o.min_angle_deg > 34)
                return infl_cli_usage_error("mesh", "--min-angle wants degrees in [0, 34], not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--max-area", &v)) {
            if (!infl_cli_parse_double(v, &o.max_area) || !(o.max_area > 0))
                return infl_cli_usage_error("mesh", "--max-area wants a positive area in mm^2, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--max-edge", &v)) {
            if (!infl_cli_parse_double(v, &o.max_edge_length) || !(o.max_edge_length > 0))
                return infl_cli_usage_error("mesh", "--max-edge wants a positive length in mm, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "-o", &v)) {
            outp = v;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "-q")) {
            quiet = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return infl_cli_usage_error("mesh", "unknown or incomplete option '%s'", argv[i]);
        } else if (!in) {
            in = argv[i];
        } else {
            return infl_cli_usage_error("mesh", "more than one input file ('%s', '%s')", in, argv[i]);
        }
    }
    if (!in) return infl_cli_usage_error("mesh", "no input SHEET.svg");
    if (!outp) return infl_cli_usage_error("mesh", "no output file (-o OUT.obj)");
    ctx = infl_cli_context(quiet || json, 1);
    if (!ctx) return INFL_CLI_ERROR;
    st = infl_sheet_svg_read(ctx, in, &cs);
    if (st) {
        int r = infl_cli_fail("mesh", ctx, st);
        infl_ctx_destroy(ctx);
        return r;
    }
    st = infl_sheet_mesh_ex(ctx, &cs, &o, &mesh, &info);
    infl_curve_set_free(ctx, &cs);
    if (!st) st = infl_mesh_write(ctx, outp, &mesh);
    infl_cli_progress_done();
    if (st) {
        int r = infl_cli_fail("mesh", ctx, st);
        infl_mesh_free(ctx, &mesh);
        infl_ctx_destroy(ctx);
        return r;
    }
    if (json) {
        infl_cli_json j;
        infl_cli_json_begin(&j, stdout);
        infl_cli_json_string(&j, "output", outp);
        infl_cli_json_int(&j, "vertices", mesh.num_vertices);
        infl_cli_json_int(&j, "triangles", mesh.num_triangles);
        infl_cli_json_number(&j, "min_angle_deg", info.min_angle_deg);
        infl_cli_json_number(&j, "mean_min_angle_deg", info.mean_min_angle_deg);
        infl_cli_json_int(&j, "small_input_angles", info.small_input_angles);
        infl_cli_json_int(&j, "crossings", info.crossings);
        infl_cli_json_int(&j, "split_at_vertex", info.split_at_vertex);
        infl_cli_json_int(&j, "merged_points", info.merged_points);
        infl_cli_json_int(&j, "steiner", info.steiner);
        infl_cli_json_number(&j, "seconds", info.seconds);
        infl_cli_json_end(&j);
    } else {
        printf("%s: %d vertices, %d triangles, min angle %.2f deg (mean of minima %.2f)", outp, (int)mesh.num_vertices,
               (int)mesh.num_triangles, info.min_angle_deg, info.mean_min_angle_deg);
        if (info.small_input_angles) printf(", %d triangles at sharp input corners", (int)info.small_input_angles);
        if (info.crossings) printf(", %d curve crossings split", (int)info.crossings);
        printf("\n");
    }
    infl_mesh_free(ctx, &mesh);
    infl_ctx_destroy(ctx);
    return INFL_CLI_OK;
}
