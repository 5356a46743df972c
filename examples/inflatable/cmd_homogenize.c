/* inflatable homogenize --family F --params a[,b,c] [--json] [--cell-size MM] [--pressure KPA | --pi PI]
                         [--young MPA] [--thickness MM] [--resolution N]
   Periodic homogenization of one unit cell of a pattern family (DESIGN §4, §6). */
#include "cli.h"
#include <string.h>

static void infl_cmd_homogenize_help(FILE *out) {
    int i;
    fprintf(out,
            "usage: inflatable homogenize --family F --params a[,b,c] [--json] [--cell-size MM]\n"
            "                             [--pressure KPA | --pi PI] [--young MPA] [--thickness MM]\n"
            "                             [--resolution N] [-q]\n"
            "\n"
            "Inflate an infinite tiling of one cell of a pattern family (the cell of size h mirrored\n"
            "into its 2h x 2h reflection-symmetric cell) and report its contraction s = (s1, s2), s3,\n"
            "the stretching tensor Cs (N/mm, Voigt xx yy xy, engineering shear), the bending\n"
            "coefficients q (N mm, k_b(a) = sum q_i cos^(4-i) a sin^i a), the extreme directional\n"
            "bending and stretching stiffnesses, and the equilibrium energy per unit rest area (N/mm).\n"
            "\n"
            "  --family F        pattern family (below)\n"
            "  --params a,b,c    its parameters (below; default: the family's defaults)\n"
            "  --cell-size MM    h (default 5)\n"
            "  --pressure KPA    pressure (default 300)\n"
            "  --pi PI           dimensionless pressure p h / (E t) instead of --pressure\n"
            "  --young MPA       Young's modulus of the sheet (default 300)\n"
            "  --thickness MM    sheet thickness (default 0.075)\n"
            "  --resolution N    mesh edge length h / N (default 25)\n"
            "  --json            JSON on stdout\n"
            "  -q                no progress bar\n"
            "\n"
            "families:\n");
    for (i = 0; i < infl_pattern_family_count(); i++) {
        const infl_pattern_family *f = infl_pattern_family_at(i);
        int k;
        fprintf(out, "  %-15s", f->name);
        for (k = 0; k < f->num_params; k++) fprintf(out, " %s in [%g, %g]", f->param_names[k], f->lower[k], f->upper[k]);
        fprintf(out, "\n                  %s\n", f->description);
    }
    fprintf(out, "\nExit status: 0 success, 1 error, 2 bad usage.\n");
}

static void infl_cmd_homogenize_num(FILE *out, double v) {
    char buf[64];
    if (v != v || v > 1.7976931348623157e308 || v < -1.7976931348623157e308) { fputs("null", out); return; }
    infl_format_double(buf, sizeof buf, v);
    fputs(buf, out);
}
static void infl_cmd_homogenize_arr(FILE *out, const char *key, const double *v, int n) {
    int k;
    fprintf(out, "\"%s\":[", key);
    for (k = 0; k < n; k++) {
        if (k) fputc(',', out);
        infl_cmd_homogenize_num(out, v[k]);
    }
    fputc(']', out);
}

int infl_cmd_homogenize(int argc, char **argv) {
    const char *family = NULL, *params_text = NULL, *v;
    const infl_pattern_family *f;
    double params[3] = {0, 0, 0}, x;
    int i, json = 0, quiet = 0, np = 0;
    infl_homog_opts o;
    infl_homog_result r;
    infl_ctx *ctx;
    infl_status st;
    infl_homog_opts_defaults(&o);
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { infl_cmd_homogenize_help(stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "--family", &v)) family = v;
        else if (infl_cli_opt(argc, argv, &i, "--params", &v)) params_text = v;
        else if (infl_cli_opt(argc, argv, &i, "--cell-size", &v)) {
            if (!infl_cli_parse_double(v, &o.cell_size_mm) || !(o.cell_size_mm > 0))
                return infl_cli_usage_error("homogenize", "--cell-size wants a positive length in mm, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--pressure", &v)) {
            if (!infl_cli_parse_double(v, &o.pressure_kpa) || !(o.pressure_kpa > 0))
                return infl_cli_usage_error("homogenize", "--pressure wants a positive pressure in kPa, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--pi", &v)) {
            if (!infl_cli_parse_double(v, &o.pi) || !(o.pi > 0))
                return infl_cli_usage_error("homogenize", "--pi wants a positive number, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--young", &v)) {
            if (!infl_cli_parse_double(v, &o.young_mpa) || !(o.young_mpa > 0))
                return infl_cli_usage_error("homogenize", "--young wants a positive modulus in MPa, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--thickness", &v)) {
            if (!infl_cli_parse_double(v, &o.thickness_mm) || !(o.thickness_mm > 0))
                return infl_cli_usage_error("homogenize", "--thickness wants a positive length in mm, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--resolution", &v)) {
            if (!infl_cli_parse_double(v, &x) || !(x >= 2) || !(x <= 1000))
                return infl_cli_usage_error("homogenize", "--resolution wants N in [2, 1000] (edge h/N), not '%s'", v);
            o.resolution = 1.0 / x;
        } else if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "-q")) quiet = 1;
        else return infl_cli_usage_error("homogenize", "unknown or incomplete option '%s'", argv[i]);
    }
    if (!family) return infl_cli_usage_error("homogenize", "no --family (see --help)");
    f = infl_pattern_family_find(family);
    if (!f) return infl_cli_usage_error("homogenize", "unknown family '%s' (see --help)", family);
    for (i = 0; i < f->num_params; i++) params[i] = f->defaults[i];
    if (params_text) {
        const char *s = params_text;
        while (*s) {
            size_t used;
            if (np >= 3) return infl_cli_usage_error("homogenize", "--params: at most 3 numbers, got '%s'", params_text);
            used = infl_parse_double(s, &params[np]);
            if (!used) return infl_cli_usage_error("homogenize", "--params: '%s' is not a number list", params_text);
            np++;
            s += used;
            if (*s == ',') s++;
            else if (*s) return infl_cli_usage_error("homogenize", "--params: '%s' is not a number list", params_text);
        }
        if (np != f->num_params)
            return infl_cli_usage_error("homogenize", "family %s takes %d parameter(s), got %d", f->name, (int)f->num_params, np);
    }
    ctx = infl_cli_context(quiet || json, 1);
    if (!ctx) return INFL_CLI_ERROR;
    st = infl_homogenize_cell(ctx, f, params, &o, &r);
    infl_cli_progress_done();
    if (st) {
        int rc = infl_cli_fail("homogenize", ctx, st);
        infl_ctx_destroy(ctx);
        return rc;
    }
    if (json) {
        FILE *out = stdout;
        double rows[3];
        int k;
        fprintf(out, "{\"family\":\"%s\",", f->name);
        infl_cmd_homogenize_arr(out, "params", params, f->num_params);
        fputc(',', out);
        infl_cmd_homogenize_arr(out, "s", r.s, 2);
        fputs(",\"s3\":", out); infl_cmd_homogenize_num(out, r.s3);
        fputs(",\"Cs\":[", out);
        for (k = 0; k < 3; k++) {
            int c;
            for (c = 0; c < 3; c++) rows[c] = r.Cs[3 * k + c];
            if (k) fputc(',', out);
            fputc('[', out);
            for (c = 0; c < 3; c++) {
                if (c) fputc(',', out);
                infl_cmd_homogenize_num(out, rows[c]);
            }
            fputc(']', out);
        }
        fputs("],", out);
        infl_cmd_homogenize_arr(out, "q", r.q, 5);
        fputs(",\"kb_min\":", out); infl_cmd_homogenize_num(out, r.kb_min);
        fputs(",\"kb_max\":", out); infl_cmd_homogenize_num(out, r.kb_max);
        fputs(",\"ks_min\":", out); infl_cmd_homogenize_num(out, r.ks_min);
        fputs(",\"ks_max\":", out); infl_cmd_homogenize_num(out, r.ks_max);
        fputs(",\"volume\":", out); infl_cmd_homogenize_num(out, r.volume);
        fprintf(out, ",\"newton_iterations\":%d", (int)r.newton_iterations);
        fputs(",\"seconds\":", out); infl_cmd_homogenize_num(out, r.seconds);
        fputs(",\"energy\":", out); infl_cmd_homogenize_num(out, r.energy);
        fputs(",\"pi\":", out); infl_cmd_homogenize_num(out, r.pi);
        fprintf(out, ",\"planar\":%s", r.planar ? "true" : "false");
        fprintf(out, ",\"restarted\":%s", r.restarted ? "true" : "false");
        fprintf(out, ",\"shifted\":%s", r.shifted ? "true" : "false");
        fprintf(out, ",\"escaped\":%d", (int)r.escaped);
        fputs(",\"min_eigenvalue\":", out);
        infl_cmd_homogenize_num(out, r.min_eigenvalue);
        fputs(",\"kappa\":", out); infl_cmd_homogenize_num(out, r.kappa);
        fputs(",\"pressure_kpa\":", out); infl_cmd_homogenize_num(out, r.pressure_kpa);
        fputs(",\"cell_size_mm\":", out); infl_cmd_homogenize_num(out, o.cell_size_mm);
        fputs(",\"volume_per_area\":", out); infl_cmd_homogenize_num(out, r.volume_per_area);
        fprintf(out, ",\"vertices\":%d}\n", (int)r.num_vertices);
    } else {
        printf("family %s, %d vertices per sheet, Pi = p h/(E t) = %.5g (p = %.4g kPa)\n", f->name, (int)r.num_vertices,
               r.pi, r.pressure_kpa);
        printf("s = (%.6f, %.6f), s3 = %.3g, %s%s\n", r.s[0], r.s[1], r.s3, r.planar ? "planar" : "NOT planar (buckled)",
               r.restarted ? ", restarted along a negative bending stiffness" : "");
        printf("Cs (N/mm) = [%.5g %.5g %.5g; %.5g %.5g %.5g; %.5g %.5g %.5g]\n", r.Cs[0], r.Cs[1], r.Cs[2], r.Cs[3],
               r.Cs[4], r.Cs[5], r.Cs[6], r.Cs[7], r.Cs[8]);
        printf("q (N mm) = [%.5g %.5g %.5g %.5g %.5g]\n", r.q[0], r.q[1], r.q[2], r.q[3], r.q[4]);
        printf("k_b in [%.5g, %.5g] N mm, k_s in [%.5g, %.5g] N/mm\n", r.kb_min, r.kb_max, r.ks_min, r.ks_max);
        printf("volume %.5g mm^3, energy %.6g N/mm, %d Newton iterations, %.3f s\n", r.volume, r.energy,
               (int)r.newton_iterations, r.seconds);
    }
    infl_ctx_destroy(ctx);
    return INFL_CLI_OK;
}
