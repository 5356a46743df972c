/* inflatable gcode — sheet curves (SVG sheet file) to a laser welding program, with
   optional DXF / SVG of the placed welds and a PNG preview (DESIGN §4, §5). */
#include "cli.h"
#include <stdlib.h>
#include <string.h>

static void infl_cmd_gcode_help(FILE *out) {
    fprintf(out,
            "usage: inflatable gcode CURVES.svg [options] -o OUT.gcode\n"
            "\n"
            "Welding program for the laser bed from sheet curves (outline, fusing curves, holes; mm).\n"
            "Short curves are pruned, pieces running alongside another weld closer than the weld\n"
            "width are merged, free open ends get teardrops, the sheet is placed (rotated if needed)\n"
            "on the bed and the welding order keeps travel short.\n"
            "\n"
            "options:\n"
            "  -o OUT.gcode          program to write (required)\n"
            "  --dialect D           grbl (default), linuxcnc or marlin\n"
            "  --feed MM_MIN         welding feed (2000)\n"
            "  --power W             welding power (18)\n"
            "  --max-power W         laser power at the full S value (18)\n"
            "  --s-max S             S value of the maximum power (grbl, linuxcnc 1000; marlin 255)\n"
            "  --bed WxH             bed size in mm (1560x2487)\n"
            "  --margin MM           free band along the bed's edges (10)\n"
            "  --weld-width MM       width of a weld (2.3)\n"
            "  --min-length MM       prune shorter curves (3 x weld width)\n"
            "  --merge MM            merge parallel pieces closer than this (weld width; 0: off)\n"
            "  --teardrop MM         teardrop centre-line width (weld width: a filled drop)\n"
            "  --no-teardrops        no teardrops at open curve ends\n"
            "  --inlet MM[@F]        leave an inlet gap of MM in the outline seam, centred at the\n"
            "                        fraction F of the outline's length (0)\n"
            "  --no-rotate           keep the sheet's orientation (fail if it does not fit)\n"
            "  --mirror              mirror y first: a sheet drawn in an SVG editor (y down) is\n"
            "                        welded as it looks on screen (default: coordinates as written)\n"
            "  --keep-order          weld in the file's order and directions\n"
            "  --air                 air assist on (M8) during the program\n"
            "  --rapid MM_MIN        rapid speed for the time estimate (6000)\n"
            "  --dxf OUT.dxf         the placed welds as DXF (mm)\n"
            "  --svg OUT.svg         the placed welds as an SVG sheet file\n"
            "  --frame OUT.gcode     frame program: the welds' bounding box traced, laser off\n"
            "  --preview OUT.png     picture of welds (red) and travel moves (blue)\n"
            "  --preview-size PX     larger side of the preview (1024)\n"
            "  --json                statistics as JSON on stdout\n"
            "  --quiet               no progress bar\n"
            "\n"
            "exit status: 0 written, 1 error (message on stderr), 2 bad usage\n");
}

static int infl_cmd_gcode_bed(const char *s, double *w, double *h) {
    char a[64];
    const char *x = strchr(s, 'x');
    size_t n;
    if (!x) x = strchr(s, 'X');
    if (!x || (size_t)(x - s) >= sizeof a) return 0;
    n = (size_t)(x - s);
    memcpy(a, s, n);
    a[n] = 0;
    return infl_cli_parse_double(a, w) && infl_cli_parse_double(x + 1, h) && *w > 0 && *h > 0;
}

static int infl_cmd_gcode_inlet(const char *s, double *gap, double *where) {
    char a[64];
    const char *at = strchr(s, '@');
    size_t n = at ? (size_t)(at - s) : strlen(s);
    if (n >= sizeof a) return 0;
    memcpy(a, s, n);
    a[n] = 0;
    *where = 0.0;
    if (!infl_cli_parse_double(a, gap) || *gap < 0) return 0;
    return !at || infl_cli_parse_double(at + 1, where);
}

static void infl_cmd_gcode_json(const infl_toolpath *tp, const char *out_path) {
    infl_cli_json j;
    int32_t k, counts[3] = {0, 0, 0};
    static const char *names[3] = {"grbl", "linuxcnc", "marlin"};
    for (k = 0; k < tp->num_paths; k++)
        if (tp->paths[k].kind >= 0 && tp->paths[k].kind <= 2) counts[tp->paths[k].kind]++;
    infl_cli_json_begin(&j, stdout);
    infl_cli_json_string(&j, "gcode", out_path);
    infl_cli_json_string(&j, "dialect", names[tp->opts.dialect]);
    infl_cli_json_int(&j, "welds", tp->num_paths);
    infl_cli_json_int(&j, "outline_welds", counts[0]);
    infl_cli_json_int(&j, "fuse_welds", counts[1]);
    infl_cli_json_int(&j, "hole_welds", counts[2]);
    infl_cli_json_number(&j, "weld_length_mm", tp->weld_length_mm);
    infl_cli_json_number(&j, "travel_length_mm", tp->travel_length_mm);
    infl_cli_json_number(&j, "nearest_neighbour_travel_mm", tp->nearest_neighbour_travel_mm);
    infl_cli_json_number(&j, "estimated_seconds", tp->estimated_seconds);
    infl_cli_json_int(&j, "pruned", tp->num_pruned);
    infl_cli_json_array(&j, "pruned_locations_mm", tp->pruned_locations, 2 * tp->num_pruned);
    infl_cli_json_int(&j, "merged", tp->num_merged);
    infl_cli_json_array(&j, "merged_locations_mm", tp->merged_locations, 2 * tp->num_merged);
    infl_cli_json_int(&j, "teardrops", tp->num_teardrops);
    infl_cli_json_int(&j, "inlet_gaps", tp->num_inlet_gaps);
    infl_cli_json_number(&j, "rotation_deg", tp->rotation_deg);
    infl_cli_json_array(&j, "offset_mm", tp->offset_mm, 2);
    infl_cli_json_array(&j, "bounds_mm", tp->bounds_mm, 4);
    {
        double bed[2];
        bed[0] = tp->opts.bed_width_mm;
        bed[1] = tp->opts.bed_height_mm;
        infl_cli_json_array(&j, "bed_mm", bed, 2);
    }
    infl_cli_json_end(&j);
}

static void infl_cmd_gcode_summary(const infl_toolpath *tp, const char *out_path) {
    char a[64], b[64], c[64], d[64];
    infl_format_double(a, sizeof a, (double)(long long)(tp->weld_length_mm * 10.0 + 0.5) / 10.0);
    infl_format_double(b, sizeof b, (double)(long long)(tp->travel_length_mm * 10.0 + 0.5) / 10.0);
    infl_format_double(c, sizeof c, (double)(long long)(tp->estimated_seconds / 6.0 + 0.5) / 10.0);
    infl_format_double(d, sizeof d, (double)(long long)(tp->rotation_deg * 100.0 + 0.5) / 100.0);
    printf("%s: %d welds, weld %s mm, travel %s mm, about %s min\n", out_path, (int)tp->num_paths, a, b, c);
    printf("  pruned %d, merged %d, teardrops %d, inlet gaps %d, rotated %s deg\n", (int)tp->num_pruned,
           (int)tp->num_merged, (int)tp->num_teardrops, (int)tp->num_inlet_gaps, d);
}

int infl_cmd_gcode(int argc, char **argv) {
    const char *cmd = "gcode", *input = NULL, *out = NULL, *dxf = NULL, *svg = NULL, *preview = NULL, *frame = NULL, *v;
    int i, json = 0, quiet = 0, preview_px = 1024, rc = INFL_CLI_OK;
    infl_toolpath_opts o;
    infl_curve_set curves;
    infl_toolpath tp;
    infl_ctx *ctx;
    infl_status st;
    infl_toolpath_defaults(&o);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        double x;
        if (infl_cli_is_help(a)) {
            infl_cmd_gcode_help(stdout);
            return INFL_CLI_OK;
        } else if (infl_cli_opt(argc, argv, &i, "-o", &v)) out = v;
        else if (infl_cli_opt(argc, argv, &i, "--dxf", &v)) dxf = v;
        else if (infl_cli_opt(argc, argv, &i, "--svg", &v)) svg = v;
        else if (infl_cli_opt(argc, argv, &i, "--frame", &v)) frame = v;
        else if (infl_cli_opt(argc, argv, &i, "--preview", &v)) preview = v;
        else if (infl_cli_opt(argc, argv, &i, "--preview-size", &v)) {
            if (!infl_cli_parse_int(v, &preview_px) || preview_px < 16 || preview_px > INFL_IMAGE_MAX_SIDE)
                return infl_cli_usage_error(cmd, "--preview-size %s: expected 16 .. %d pixels", v, INFL_IMAGE_MAX_SIDE);
        } else if (infl_cli_opt(argc, argv, &i, "--dialect", &v)) {
            if (!strcmp(v, "grbl")) o.dialect = INFL_GCODE_GRBL;
            else if (!strcmp(v, "linuxcnc")) o.dialect = INFL_GCODE_LINUXCNC;
            else if (!strcmp(v, "marlin")) o.dialect = INFL_GCODE_MARLIN;
            else return infl_cli_usage_error(cmd, "--dialect %s: expected grbl, linuxcnc or marlin", v);
        } else if (infl_cli_opt(argc, argv, &i, "--bed", &v)) {
            if (!infl_cmd_gcode_bed(v, &o.bed_width_mm, &o.bed_height_mm))
                return infl_cli_usage_error(cmd, "--bed %s: expected WIDTHxHEIGHT in mm, e.g. 1560x2487", v);
        } else if (infl_cli_opt(argc, argv, &i, "--inlet", &v)) {
            if (!infl_cmd_gcode_inlet(v, &o.inlet_gap_mm, &o.inlet_position))
                return infl_cli_usage_error(cmd, "--inlet %s: expected MM or MM@FRACTION", v);
        }
#define INFL_CMD_GCODE_NUM(flag, field, lo)                                                                    \
    else if (infl_cli_opt(argc, argv, &i, flag, &v)) {                                                         \
        if (!infl_cli_parse_double(v, &x) || !(x >= (lo))) return infl_cli_usage_error(cmd, flag " %s: expected a number >= %g", v, (double)(lo)); \
        o.field = x;                                                                                           \
    }
        INFL_CMD_GCODE_NUM("--feed", feed_mm_min, 1e-3)
        INFL_CMD_GCODE_NUM("--power", power_w, 0.0)
        INFL_CMD_GCODE_NUM("--max-power", max_power_w, 1e-9)
        INFL_CMD_GCODE_NUM("--s-max", s_max, 1e-9)
        INFL_CMD_GCODE_NUM("--margin", margin_mm, 0.0)
        INFL_CMD_GCODE_NUM("--weld-width", weld_width_mm, 1e-3)
        INFL_CMD_GCODE_NUM("--min-length", min_curve_length_mm, 0.0)
        INFL_CMD_GCODE_NUM("--merge", merge_distance_mm, 0.0)
        INFL_CMD_GCODE_NUM("--teardrop", teardrop_size_mm, 0.0)
        INFL_CMD_GCODE_NUM("--rapid", rapid_mm_min, 1e-3)
#undef INFL_CMD_GCODE_NUM
        else if (!strcmp(a, "--no-teardrops")) o.teardrops = 0;
        else if (!strcmp(a, "--no-rotate")) o.rotate = 0;
        else if (!strcmp(a, "--mirror")) o.mirror_y = 1;
        else if (!strcmp(a, "--keep-order")) o.optimize_order = 0;
        else if (!strcmp(a, "--air")) o.air_assist = 1;
        else if (!strcmp(a, "--json")) json = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) quiet = 1;
        else if (a[0] == '-' && a[1]) return infl_cli_usage_error(cmd, "unknown option or missing value: %s", a);
        else if (!input) input = a;
        else return infl_cli_usage_error(cmd, "more than one input file: %s", a);
    }
    if (!input) return infl_cli_usage_error(cmd, "no input file (CURVES.svg)");
    if (!out) return infl_cli_usage_error(cmd, "no output file (-o OUT.gcode)");
    if (o.power_w > o.max_power_w)
        return infl_cli_usage_error(cmd, "--power is above --max-power (the laser's power at the full S value)");
    ctx = infl_cli_context(quiet || json, 0);
    if (!ctx) return INFL_CLI_ERROR;
    memset(&curves, 0, sizeof curves);
    memset(&tp, 0, sizeof tp);
    st = infl_sheet_svg_read(ctx, input, &curves);
    if (st == INFL_OK) st = infl_toolpath_plan(ctx, &curves, &o, &tp);
    if (st == INFL_OK) st = infl_toolpath_write_gcode(ctx, out, &tp);
    if (st == INFL_OK && (dxf || svg)) {
        infl_curve_set placed;
        st = infl_toolpath_curves(ctx, &tp, &placed);
        if (st == INFL_OK && dxf) st = infl_sheet_dxf_write(ctx, dxf, &placed);
        if (st == INFL_OK && svg) st = infl_sheet_svg_write(ctx, svg, &placed);
        if (placed.curves) {
            int32_t k;
            for (k = 0; k < placed.num_curves; k++) infl_free(ctx, placed.curves[k].points);
            infl_free(ctx, placed.curves);
        }
    }
    if (st == INFL_OK && preview) st = infl_toolpath_write_preview_png(ctx, preview, &tp, preview_px);
    if (st == INFL_OK && frame) st = infl_toolpath_write_frame_gcode(ctx, frame, &tp);
    infl_cli_progress_done();
    if (st != INFL_OK) rc = infl_cli_fail(cmd, ctx, st);
    else if (json) infl_cmd_gcode_json(&tp, out);
    else infl_cmd_gcode_summary(&tp, out);
    infl_toolpath_free(ctx, &tp);
    infl_curve_set_free(ctx, &curves);
    infl_ctx_destroy(ctx);
    return rc;
}
