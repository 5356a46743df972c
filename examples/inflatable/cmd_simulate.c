/* inflatable simulate SHEET [--pressure KPA] [--young MPA] [--thickness MM]
                             [--gravity N_PER_MM2] [--fix-outline] [--planar-fused]
                             [--rest REST.obj] [--json] -o OUT.obj
   Inflation equilibrium of a sheet (paper §4). SHEET is an SVG sheet (outline,
   fusing curves, holes; meshed here) or a mesh (OBJ/PLY/...) with a per-vertex
   "fused" attribute. OUT.obj holds the groups `g top` and `g bottom`, each with
   the rest mesh's vertex count and order (the rest mesh is written by --rest). */
#include "cli.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define INFL_CMD_SIMULATE_COARSE_MIN_VERTICES 60000
#define INFL_CMD_SIMULATE_MAX_ITER 1000
#define INFL_CMD_SIMULATE_COARSE_MAX_ITER 300

static void infl_cmd_simulate_help(FILE *out) {
    fprintf(out,
            "usage: inflatable simulate SHEET [options] -o OUT.obj\n"
            "\n"
            "Inflate a sheet: two copies welded along the fusing curves, the outline and the hole\n"
            "rims (incompressible neo-Hookean membrane with tension-field relaxation, Newton).\n"
            "SHEET is an SVG sheet (mm; class=\"outline\", \"fuse\", \"hole\"), meshed here, or a\n"
            "mesh file (.obj/.ply/.off/.stl, z = 0) with a per-vertex \"fused\" attribute.\n"
            "\n"
            "  --pressure KPA      inflation pressure (default: the SVG's data-pressure-kpa, else 50)\n"
            "  --young MPA         Young's modulus (default 300)\n"
            "  --thickness MM      sheet thickness (default 0.075)\n"
            "  --gravity N_PER_MM2 weight per rest sheet area, acting along -z (default 0)\n"
            "  --fix-outline       hold the outline at its rest position (default: rigid-motion pins)\n"
            "  --planar-fused      hold every fused vertex at z = 0: the top/bottom mirror-symmetric\n"
            "                      equilibrium of a sheet that stays flat (straight channels, studies\n"
            "                      of cross-sections), solved for the top sheet only (much faster on\n"
            "                      large sheets); not for designs, whose curves leave the plane.\n"
            "                      An SVG sheet of 60k or more vertices is first solved at twice\n"
            "                      the edge length and its state carried over (coarse-to-fine)\n"
            "  --coarse-start      SVG input: that coarse-to-fine start for any sheet\n"
            "  --no-coarse-start   never\n"
            "  --no-continuation   from the automatic start at a low load (p w / (E t) < 0.01, w the mean\n"
            "                      channel width), Newton first solves at twice that threshold and then\n"
            "                      lowers the pressure; this turns that off\n"
            "  --max-iter N        Newton iterations (default 1000; a design's curves.svg re-meshed\n"
            "                      and inflated from flat takes 200-400)\n"
            "  --tolerance T       relative gradient tolerance (default 1e-9)\n"
            "  --max-edge MM       SVG input: longest mesh edge (default: the SVG's data-max-edge-mm,\n"
            "                      which a design's curves.svg carries, else bounding box / 60)\n"
            "  --rest REST.obj     also write the rest mesh (vertex i = vertex i of both groups)\n"
            "  --start IN.obj      start from an inflated state of this rest mesh (e.g. a design's\n"
            "                      inflated.obj with its sheet.obj as SHEET; default: automatic start)\n"
            "  --json              print energy, volume, iterations, max strain, seconds as JSON\n"
            "  -j T                threads (default: all)\n"
            "  -q                  no progress bar\n"
            "  -o OUT.obj          inflated sheets: groups `g top` and `g bottom`\n"
            "\n"
            "Exit status: 0 success, 1 error or no convergence (OUT is still written), 2 bad usage.\n");
}

static int infl_cmd_simulate_is_svg(const char *path) {
    size_t n = strlen(path);
    return n >= 4 && (!strcmp(path + n - 4, ".svg") || !strcmp(path + n - 4, ".SVG"));
}

/* mesh an SVG sheet: at --max-edge, else at the file's data-max-edge-mm hint (a design's
   curves.svg records its mesh size), else at a default resolution; *pressure (< 0: not
   given) takes the file's data-pressure-kpa hint */
static infl_status infl_cmd_simulate_mesh_svg(infl_ctx *ctx, const char *path, double *max_edge_io, double *pressure,
                                              infl_mesh *out, int coarse_min_vertices, infl_mesh *coarse) {
    infl_curve_set cs;
    infl_sheet_info info;
    infl_status st = infl_sheet_svg_read_info(ctx, path, &cs, &info);
    double max_edge = *max_edge_io;
    if (st) return st;
    if (!(max_edge > 0)) max_edge = info.max_edge_mm;
    if (*pressure < 0 && info.pressure_kpa > 0) *pressure = info.pressure_kpa;
    if (!(max_edge > 0)) {
        double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
        for (int32_t c = 0; c < cs.num_curves; c++)
            for (int32_t k = 0; k < cs.curves[c].num_points; k++)
                for (int d = 0; d < 2; d++) {
                    double v = cs.curves[c].points[2 * k + d];
                    lo[d] = v < lo[d] ? v : lo[d];
                    hi[d] = v > hi[d] ? v : hi[d];
                }
        double diag = hypot(hi[0] - lo[0], hi[1] - lo[1]);
        max_edge = isfinite(diag) && diag > 0 ? diag / 60 : 1;
    }
    infl_sheet_mesh_opts mo;
    infl_sheet_mesh_defaults(&mo);
    mo.max_edge_length = max_edge;
    if (info.merge_tol_mm > 0) mo.merge_tol = info.merge_tol_mm;
    *max_edge_io = max_edge;
    st = infl_sheet_mesh(ctx, &cs, &mo, out);
    if (!st && coarse_min_vertices > 0 && out->num_vertices >= coarse_min_vertices) {
        /* the coarse level of a coarse-to-fine start: the same curves at twice the edge (a
           coarse mesh that fails only drops the coarse start) */
        mo.max_edge_length = 2 * max_edge;
        if (infl_sheet_mesh(ctx, &cs, &mo, coarse) != INFL_OK) infl_mesh_free(ctx, coarse);
    }
    infl_curve_set_free(ctx, &cs);
    return st;
}

/* Coarse-to-fine start (doc/simulation.md): the coarse sheet solved to 1e-6 and its state
   carried over to the fine one (infl_sim_transfer). 0 on success; a coarse solve that fails
   leaves no start (the fine solve then starts as usual). */
static int infl_cmd_simulate_coarse_start(infl_ctx *ctx, const infl_mesh *coarse, const infl_mesh *fine,
                                          const infl_sim_opts *fine_opts, double *start, int *iterations,
                                          int *ordering) {
    infl_sim_opts co = *fine_opts;
    co.tolerance = fmax(fine_opts->tolerance, 1e-6);
    /* a coarse level that does not converge only drops the coarse start: it gets a smaller budget
       (the channel sheets' coarse levels took 51-107 steps) */
    if (co.max_iter > INFL_CMD_SIMULATE_COARSE_MAX_ITER) co.max_iter = INFL_CMD_SIMULATE_COARSE_MAX_ITER;
    infl_sim_result cr;
    infl_status st = infl_sheet_simulate(ctx, coarse, &co, &cr);
    if (st != INFL_OK) {
        if (st == INFL_ERR_NOT_CONVERGED) infl_sim_result_free(ctx, &cr);
        return 1;
    }
    *iterations = cr.iterations;
    *ordering = cr.ordering_used; /* the fine level orders its Hessian the same way (no second AUTO trial) */
    st = infl_sim_transfer(ctx, coarse, cr.top, cr.bottom, fine, start, start + 3 * (size_t)fine->num_vertices);
    infl_sim_result_free(ctx, &cr);
    return st != INFL_OK;
}

int infl_cmd_simulate(int argc, char **argv) {
    const char *in = NULL, *outp = NULL, *restp = NULL, *startp = NULL, *v;
    int json = 0, quiet = 0, threads = 0, coarse_start = -1; /* -1 auto, 0 off, 1 on */
    double max_edge = 0;
    infl_sim_opts o;
    infl_sim_defaults(&o);
    /* the command's budget is larger than the library's 200: a design's curves.svg inflated
       from flat needs 215 (demo canopy) to 376 (saddle) steps (doc/design.md) */
    o.max_iter = INFL_CMD_SIMULATE_MAX_ITER;
    double default_pressure = o.pressure_kpa;
    o.pressure_kpa = -1; /* not given */
    for (int i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { infl_cmd_simulate_help(stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "--pressure", &v)) {
            if (!infl_cli_parse_double(v, &o.pressure_kpa) || !(o.pressure_kpa >= 0) || !isfinite(o.pressure_kpa))
                return infl_cli_usage_error("simulate", "--pressure wants kPa >= 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--young", &v)) {
            if (!infl_cli_parse_double(v, &o.young_mpa) || !(o.young_mpa > 0) || !isfinite(o.young_mpa))
                return infl_cli_usage_error("simulate", "--young wants MPa > 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--thickness", &v)) {
            if (!infl_cli_parse_double(v, &o.thickness_mm) || !(o.thickness_mm > 0) || !isfinite(o.thickness_mm))
                return infl_cli_usage_error("simulate", "--thickness wants mm > 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--gravity", &v)) {
            if (!infl_cli_parse_double(v, &o.gravity) || !isfinite(o.gravity))
                return infl_cli_usage_error("simulate", "--gravity wants N/mm^2, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--max-iter", &v)) {
            if (!infl_cli_parse_int(v, &o.max_iter) || o.max_iter < 0)
                return infl_cli_usage_error("simulate", "--max-iter wants an integer >= 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--tolerance", &v)) {
            if (!infl_cli_parse_double(v, &o.tolerance) || !(o.tolerance > 0))
                return infl_cli_usage_error("simulate", "--tolerance wants a number > 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--max-edge", &v)) {
            if (!infl_cli_parse_double(v, &max_edge) || !(max_edge > 0))
                return infl_cli_usage_error("simulate", "--max-edge wants mm > 0, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "-j", &v)) {
            if (!infl_cli_parse_int(v, &threads) || threads < 1)
                return infl_cli_usage_error("simulate", "-j wants a thread count >= 1, not '%s'", v);
        } else if (infl_cli_opt(argc, argv, &i, "--rest", &v)) {
            restp = v;
        } else if (infl_cli_opt(argc, argv, &i, "--start", &v)) {
            startp = v;
        } else if (infl_cli_opt(argc, argv, &i, "-o", &v)) {
            outp = v;
        } else if (!strcmp(argv[i], "--fix-outline")) {
            o.fix_outline = 1;
        } else if (!strcmp(argv[i], "--planar-fused")) {
            o.planar_fused = 1;
        } else if (!strcmp(argv[i], "--no-coarse-start")) {
            coarse_start = 0;
        } else if (!strcmp(argv[i], "--no-continuation")) {
            o.load_continuation = 0;
        } else if (!strcmp(argv[i], "--coarse-start")) {
            coarse_start = 1;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "-q")) {
            quiet = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return infl_cli_usage_error("simulate", "unknown or incomplete option '%s'", argv[i]);
        } else if (!in) {
            in = argv[i];
        } else {
            return infl_cli_usage_error("simulate", "more than one input file ('%s', '%s')", in, argv[i]);
        }
    }
    if (!in) return infl_cli_usage_error("simulate", "no input SHEET (.svg or a mesh with a \"fused\" attribute)");
    if (!outp) return infl_cli_usage_error("simulate", "no output file (-o OUT.obj)");
    infl_ctx *ctx = infl_cli_context(quiet || json, threads);
    if (!ctx) return INFL_CLI_ERROR;
    infl_mesh rest;
    memset(&rest, 0, sizeof rest);
    int svg = infl_cmd_simulate_is_svg(in);
    infl_mesh coarse;
    memset(&coarse, 0, sizeof coarse);
    /* coarse-to-fine for large flat (planar-fused) SVG sheets without --start: measured on the
       128k channel sheet 82 s wall against ~250 s for one level; on 28k sheets it did not pay */
    int coarse_min = 0;
    if (svg && !startp && coarse_start == 1) coarse_min = 1;
    else if (svg && !startp && coarse_start < 0 && o.planar_fused) coarse_min = INFL_CMD_SIMULATE_COARSE_MIN_VERTICES;
    infl_status st = svg ? infl_cmd_simulate_mesh_svg(ctx, in, &max_edge, &o.pressure_kpa, &rest, coarse_min, &coarse)
                         : infl_mesh_read(ctx, in, &rest);
    if (o.pressure_kpa < 0) o.pressure_kpa = default_pressure;
    if (!st && restp) st = infl_mesh_write(ctx, restp, &rest);
    if (st) {
        infl_cli_progress_done();
        int r = infl_cli_fail("simulate", ctx, st);
        infl_mesh_free(ctx, &rest);
        infl_mesh_free(ctx, &coarse);
        infl_ctx_destroy(ctx);
        return r;
    }
    infl_mesh start;
    memset(&start, 0, sizeof start);
    if (startp) {
        /* an inflated file of this rest mesh (groups top then bottom, 2n vertices) */
        st = infl_mesh_read(ctx, startp, &start);
        int mismatch = !st && start.num_vertices != 2 * rest.num_vertices;
        if (st || mismatch) {
            infl_cli_progress_done();
            int r = INFL_CLI_ERROR;
            if (mismatch)
                fprintf(stderr, "inflatable simulate: %s: %d vertices, but a start of this sheet has 2 x %d (groups top, bottom)\n",
                        startp, (int)start.num_vertices, (int)rest.num_vertices);
            else
                r = infl_cli_fail("simulate", ctx, st);
            infl_mesh_free(ctx, &start);
            infl_mesh_free(ctx, &rest);
            infl_ctx_destroy(ctx);
            return r;
        }
        o.start_top = start.vertices;
        o.start_bottom = start.vertices + 3 * (size_t)rest.num_vertices;
    }
    double *coarse_state = NULL;
    int coarse_iterations = 0, coarse_used = 0;
    double t_solve = infl_cli_now(), coarse_seconds = 0; /* JSON seconds: coarse level + fine solve */
    if (coarse.num_vertices > 0) {
        coarse_state = malloc(6 * sizeof(double) * (size_t)rest.num_vertices);
        int ordering = INFL_ORDER_AUTO;
        if (coarse_state &&
            !infl_cmd_simulate_coarse_start(ctx, &coarse, &rest, &o, coarse_state, &coarse_iterations, &ordering)) {
            o.ordering = ordering;
            o.start_top = coarse_state;
            o.start_bottom = coarse_state + 3 * (size_t)rest.num_vertices;
            coarse_used = 1;
        }
        coarse_seconds = infl_cli_now() - t_solve;
    }
    infl_sim_result res;
    st = infl_sheet_simulate(ctx, &rest, &o, &res);
    double seconds = infl_cli_now() - t_solve;
    o.start_top = o.start_bottom = NULL;
    free(coarse_state);
    infl_mesh_free(ctx, &start);
    infl_cli_progress_done();
    int code = INFL_CLI_OK;
    if (st != INFL_OK && st != INFL_ERR_NOT_CONVERGED) {
        code = infl_cli_fail("simulate", ctx, st);
        infl_mesh_free(ctx, &rest);
        infl_mesh_free(ctx, &coarse);
        infl_ctx_destroy(ctx);
        return code;
    }
    if (st == INFL_ERR_NOT_CONVERGED) {
        int unbounded = strstr(infl_ctx_message(ctx), "without bound") != NULL;
        code = infl_cli_fail("simulate", ctx, st);
        if (!unbounded && !o.planar_fused && !o.fix_outline && o.gravity == 0)
            fprintf(stderr, "inflatable simulate: if the sheet is meant to stay flat (e.g. parallel channels): its fusing "
                            "lines are free hinges in the two-sheet model, which keeps folding; --planar-fused solves "
                            "its mirror-symmetric equilibrium\n");
    }
    infl_status wst = infl_sim_write_obj(ctx, outp, &rest, &res);
    if (wst) code = infl_cli_fail("simulate", ctx, wst);
    if (json) {
        infl_cli_json j;
        infl_cli_json_begin(&j, stdout);
        infl_cli_json_string(&j, "output", outp);
        infl_cli_json_int(&j, "vertices", rest.num_vertices);
        infl_cli_json_int(&j, "triangles", rest.num_triangles);
        infl_cli_json_int(&j, "variables", res.num_variables);
        infl_cli_json_number(&j, "pressure_kpa", o.pressure_kpa);
        if (svg) infl_cli_json_number(&j, "max_edge_mm", max_edge);
        if (coarse_used) {
            infl_cli_json_int(&j, "coarse_vertices", coarse.num_vertices);
            infl_cli_json_int(&j, "coarse_iterations", coarse_iterations);
            infl_cli_json_number(&j, "coarse_seconds", coarse_seconds);
        }
        if (res.continuation_pressure_kpa > 0) {
            infl_cli_json_number(&j, "continuation_pressure_kpa", res.continuation_pressure_kpa);
            infl_cli_json_int(&j, "continuation_iterations", res.continuation_iterations);
        }
        if (res.saddle_escapes > 0) infl_cli_json_int(&j, "saddle_escapes", res.saddle_escapes);
        infl_cli_json_number(&j, "energy", res.energy);
        infl_cli_json_number(&j, "elastic_energy", res.elastic_energy);
        infl_cli_json_number(&j, "volume", res.volume);
        infl_cli_json_int(&j, "iterations", res.iterations);
        infl_cli_json_bool(&j, "converged", res.converged);
        infl_cli_json_number(&j, "gradient_rel", res.gradient_rel);
        infl_cli_json_number(&j, "max_strain", res.max_strain);
        infl_cli_json_number(&j, "seconds", seconds);
        infl_cli_json_number(&j, "assembly_seconds", res.assembly_seconds);
        infl_cli_json_number(&j, "factor_seconds", res.factor_seconds);
        infl_cli_json_end(&j);
    } else if (!wst) {
        printf("%s: %d vertices, volume %.6g mm^3, max strain %.4f, %d Newton iterations%s, %.2f s\n", outp,
               (int)rest.num_vertices, res.volume, res.max_strain, res.iterations,
               res.converged ? "" : " (not converged)", seconds);
    }
    infl_sim_result_free(ctx, &res);
    infl_mesh_free(ctx, &rest);
    infl_mesh_free(ctx, &coarse);
    infl_ctx_destroy(ctx);
    return code;
}
