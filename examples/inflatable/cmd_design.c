/* inflatable design / demo — a target surface to fabrication files (DESIGN §4):
   target.obj, curves.svg, design.gcode, sheet.obj, inflated.obj, flat.obj,
   preview.png, report.json in the output directory. */
#include "cli.h"
#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char *infl_cli_design_usage =
    "usage: inflatable design TARGET [--family F] [--db FILE] [--cell-size MM] [--pressure KPA]\n"
    "                         [--young MPA] [--thickness MM] [--mesh-edge FRACTION]\n"
    "                         [--shape-opt-iterations N] [-j T]\n"
    "                         [--quiet] [--json] [--force] [-o DIR]\n"
    "       inflatable demo [-o DIR] [--force] [--quiet] [--json]\n"
    "\n"
    "TARGET is a triangle mesh (OBJ, PLY, STL, OFF; mm): a manifold, oriented surface with\n"
    "boundary. The flow: flattening and pattern fields (coarsened design), fusing curves\n"
    "(dehomogenization), sheet mesh, inflation, full-scale shape optimization (N L-BFGS-B\n"
    "iterations, default 40; 0 skips it); then the welding program. Defaults: family\n"
    "cosine with its built-in database, cell size = bounding-box diagonal / 24, pressure from\n"
    "the database's dimensionless pressure at that cell size, sheet mesh edges h/10\n"
    "(--mesh-edge). report.json's remesh_check is the shape error of curves.svg re-meshed\n"
    "as `inflatable simulate` meshes it and inflated from the design's state, its\n"
    "flat_start_check the same inflated from flat. DIR (default inflatable-design/,\n"
    "for demo inflatable-demo/) must not exist unless --force.\n"
    "Writes: target.obj curves.svg design.gcode sheet.obj inflated.obj flat.obj preview.png\n"
    "report.json\n";

typedef struct infl_cli_design_args {
    const char *target, *family, *db_path, *out_dir;
    int force, quiet, json, threads, demo, shape_opt_iterations;
    double cell, pressure, young, thickness, mesh_edge;
} infl_cli_design_args;

static int infl_cli_design_parse(int argc, char **argv, int demo, infl_cli_design_args *a) {
    const char *cmd = demo ? "demo" : "design", *v;
    int i;
    memset(a, 0, sizeof *a);
    a->demo = demo;
    a->family = "cosine";
    a->out_dir = demo ? "inflatable-demo" : "inflatable-design";
    a->shape_opt_iterations = -1;
    for (i = 1; i < argc; i++) {
        double *target_value = NULL;
        if (infl_cli_is_help(argv[i])) { fputs(infl_cli_design_usage, stdout); return -1; }
        if (infl_cli_opt(argc, argv, &i, "-o", &a->out_dir)) continue;
        if (strcmp(argv[i], "--force") == 0) { a->force = 1; continue; }
        if (strcmp(argv[i], "--quiet") == 0) { a->quiet = 1; continue; }
        if (strcmp(argv[i], "--json") == 0) { a->json = 1; continue; }
        if (!demo && infl_cli_opt(argc, argv, &i, "--family", &a->family)) continue;
        if (!demo && infl_cli_opt(argc, argv, &i, "--db", &a->db_path)) continue;
        if (infl_cli_opt(argc, argv, &i, "-j", &v)) {
            if (!infl_cli_parse_int(v, &a->threads) || a->threads < 1) return infl_cli_usage_error(cmd, "bad -j '%s'", v);
            continue;
        }
        if (!demo && infl_cli_opt(argc, argv, &i, "--shape-opt-iterations", &v)) {
            if (!infl_cli_parse_int(v, &a->shape_opt_iterations) || a->shape_opt_iterations < 0)
                return infl_cli_usage_error(cmd, "bad --shape-opt-iterations '%s'", v);
            continue;
        }
        if (!demo && infl_cli_opt(argc, argv, &i, "--cell-size", &v)) target_value = &a->cell;
        else if (!demo && infl_cli_opt(argc, argv, &i, "--pressure", &v)) target_value = &a->pressure;
        else if (!demo && infl_cli_opt(argc, argv, &i, "--young", &v)) target_value = &a->young;
        else if (!demo && infl_cli_opt(argc, argv, &i, "--thickness", &v)) target_value = &a->thickness;
        else if (!demo && infl_cli_opt(argc, argv, &i, "--mesh-edge", &v)) target_value = &a->mesh_edge;
        if (target_value) {
            if (!infl_cli_parse_double(v, target_value) || !(*target_value > 0))
                return infl_cli_usage_error(cmd, "'%s' is not a positive number", v);
            continue;
        }
        if (argv[i][0] == '-' || demo || a->target) return infl_cli_usage_error(cmd, "unexpected argument '%s'", argv[i]);
        a->target = argv[i];
    }
    if (!demo && !a->target) return infl_cli_usage_error(cmd, "give the target surface (OBJ, PLY, STL, OFF)");
    return 0;
}

static void infl_cli_path(char *buf, size_t cap, const char *dir, const char *name) {
    snprintf(buf, cap, "%s/%s", dir, name);
}

/* Width and height (mm) of the sheet: the bounding box of its outline curves. */
static void infl_cli_sheet_size(const infl_curve_set *curves, double size[2]) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    int32_t k, v;
    int c;
    for (k = 0; k < curves->num_curves; k++)
        if (curves->curves[k].kind == INFL_CURVE_OUTLINE)
            for (v = 0; v < curves->curves[k].num_points; v++)
                for (c = 0; c < 2; c++) {
                    double x = curves->curves[k].points[2 * v + c];
                    if (x < lo[c]) lo[c] = x;
                    if (x > hi[c]) hi[c] = x;
                }
    size[0] = hi[0] > lo[0] ? hi[0] - lo[0] : 0;
    size[1] = hi[1] > lo[1] ? hi[1] - lo[1] : 0;
}

/* The design's shape warning ("" when none): the free equilibrium, or the re-meshed
   curves.svg's (the re-simulation check), more than 4 times the tolerances (mean
   0.25%, max 1% of the diagonal) away from the target. It says why when the release moved
   far (the springs held a shape the curves do not) or only the re-mesh misses (the design's
   shape is one of several equilibria of its curves). */
static const char *infl_cli_shape_warning(const infl_design_result *r, char *buf, size_t size) {
    buf[0] = 0;
    if (!r->released) return buf;
    if (r->shape_error_mean_rel > 0.01 || r->shape_error_max_rel > 0.04) {
        snprintf(buf, size,
                 "the free equilibrium misses the target: mean %.2f%%, max %.2f%% of the diagonal (held by the "
                 "target springs %.2f%%, %.2f%%)%s",
                 100 * r->shape_error_mean_rel, 100 * r->shape_error_max_rel, 100 * r->shape_error_mean_rel_attracted,
                 100 * r->shape_error_max_rel_attracted,
                 r->release_shift_mean_rel > 2 * r->shape_error_mean_rel_attracted
                     ? "; releasing the springs moved the fusing curves far, so the curve layout does not hold this "
                       "shape on its own (weakly curved targets do this: doc/design.md)"
                     : "");
    } else if (r->remeshed && (r->shape_error_mean_rel_remeshed > 0.01 || r->shape_error_max_rel_remeshed > 0.04)) {
        snprintf(buf, size,
                 "curves.svg re-meshed inflates far from the target: mean %.2f%%, max %.2f%% of the diagonal (the "
                 "design's own mesh %.2f%%, %.2f%%); the designed shape is one of several equilibria of these curves "
                 "and a fabricated sheet may inflate to another (weakly curved targets do this: doc/design.md)",
                 100 * r->shape_error_mean_rel_remeshed, 100 * r->shape_error_max_rel_remeshed,
                 100 * r->shape_error_mean_rel, 100 * r->shape_error_max_rel);
    } else if (r->flat_started &&
               (r->shape_error_mean_rel_flat_start > 0.01 || r->shape_error_max_rel_flat_start > 0.04)) {
        snprintf(buf, size,
                 "curves.svg inflated from flat reaches another shape: mean %.2f%%, max %.2f%% of the diagonal (from "
                 "the design's state %.2f%%, %.2f%%); a fabricated sheet inflates from flat (weakly curved targets do "
                 "this: doc/design.md)",
                 100 * r->shape_error_mean_rel_flat_start, 100 * r->shape_error_max_rel_flat_start,
                 100 * r->shape_error_mean_rel_remeshed, 100 * r->shape_error_max_rel_remeshed);
    }
    return buf;
}

static infl_status infl_cli_write_report(const char *path, const infl_cli_design_args *a, const infl_mesh *target,
                                         const infl_design_result *r, const infl_toolpath *tp, double total) {
    FILE *f = fopen(path, "w");
    infl_cli_json j;
    double size[2];
    char warning[512];
    if (!f) return INFL_ERR_IO;
    infl_cli_sheet_size(&r->curves, size);
    infl_cli_json_begin(&j, f);
    infl_cli_json_string(&j, "family", r->family);
    infl_cli_json_int(&j, "target_vertices", target->num_vertices);
    infl_cli_json_int(&j, "target_triangles", target->num_triangles);
    infl_cli_json_int(&j, "sheet_vertices", r->sheet.num_vertices);
    infl_cli_json_int(&j, "sheet_triangles", r->sheet.num_triangles);
    infl_cli_json_array(&j, "sheet_size_mm", size, 2);
    infl_cli_json_number(&j, "weld_length_mm", tp->weld_length_mm);
    infl_cli_json_number(&j, "travel_length_mm", tp->travel_length_mm);
    infl_cli_json_number(&j, "weld_time_estimate_s", tp->estimated_seconds);
    infl_cli_json_number(&j, "shape_error_mean_rel", r->shape_error_mean_rel);
    infl_cli_json_number(&j, "shape_error_max_rel", r->shape_error_max_rel);
    infl_cli_json_number(&j, "shape_error_mean_rel_before_shape_opt", r->shape_error_mean_rel_before);
    infl_cli_json_number(&j, "shape_error_max_rel_before_shape_opt", r->shape_error_max_rel_before);
    infl_cli_json_int(&j, "shape_opt_iterations", r->shape_opt_iterations);
    infl_cli_json_int(&j, "shape_opt_evaluations", r->shape_opt_evaluations);
    infl_cli_json_int(&j, "shape_opt_newton_iterations", r->shape_opt_newton_iterations);
    infl_cli_json_int(&j, "shape_opt_unconverged_equilibria", r->shape_opt_unconverged);
    infl_cli_json_int(&j, "released", r->released);
    infl_cli_json_number(&j, "shape_error_mean_rel_attracted", r->shape_error_mean_rel_attracted);
    infl_cli_json_number(&j, "shape_error_max_rel_attracted", r->shape_error_max_rel_attracted);
    infl_cli_json_number(&j, "release_shift_mean_rel", r->release_shift_mean_rel);
    infl_cli_json_string(&j, "shape_warning", infl_cli_shape_warning(r, warning, sizeof warning));
    if (r->remeshed) {
        /* stage (vi): what re-simulating curves.svg gives (its mesh, from the design's state) */
        infl_cli_json_object_begin(&j, "remesh_check");
        infl_cli_json_number(&j, "shape_error_mean_rel", r->shape_error_mean_rel_remeshed);
        infl_cli_json_number(&j, "shape_error_max_rel", r->shape_error_max_rel_remeshed);
        infl_cli_json_int(&j, "vertices", r->remeshed_vertices);
        infl_cli_json_int(&j, "iterations", r->remeshed_iterations);
        infl_cli_json_bool(&j, "converged", r->remeshed_converged);
        infl_cli_json_object_end(&j);
    }
    if (r->flat_started) {
        /* the same mesh inflated from flat, as `inflatable simulate curves.svg` does */
        infl_cli_json_object_begin(&j, "flat_start_check");
        infl_cli_json_number(&j, "shape_error_mean_rel", r->shape_error_mean_rel_flat_start);
        infl_cli_json_number(&j, "shape_error_max_rel", r->shape_error_max_rel_flat_start);
        infl_cli_json_int(&j, "iterations", r->flat_start_iterations);
        infl_cli_json_bool(&j, "converged", r->flat_start_converged);
        infl_cli_json_bool(&j, "mirrored", r->flat_start_mirrored);
        infl_cli_json_object_end(&j);
    }
    infl_cli_json_number(&j, "bbox_diagonal_mm", r->bbox_diagonal_mm);
    infl_cli_json_number(&j, "cell_size_mm", r->cell_size_mm);
    infl_cli_json_number(&j, "pressure_kpa", r->pressure_kpa);
    infl_cli_json_number(&j, "pi", r->pi);
    infl_cli_json_object_begin(&j, "coarsened");
    infl_cli_json_number(&j, "fit_energy", r->coarsened.fit_energy);
    infl_cli_json_number(&j, "fit_energy_initial", r->coarsened.fit_energy_initial);
    infl_cli_json_number(&j, "fit_error_rms", r->coarsened.fit_error_rms);
    infl_cli_json_number(&j, "bend_energy", r->coarsened.bend_energy);
    infl_cli_json_number(&j, "reg_energy", r->coarsened.reg_energy);
    infl_cli_json_int(&j, "iterations", r->coarsened.iterations);
    infl_cli_json_bool(&j, "overlapping", r->coarsened.overlap.overlapping);
    infl_cli_json_object_end(&j);
    infl_cli_json_object_begin(&j, "dehomogenization");
    infl_cli_json_int(&j, "fuse_curves", r->dehom.fuse_curves);
    infl_cli_json_int(&j, "hole_curves", r->dehom.hole_curves);
    infl_cli_json_int(&j, "triangles_skipped", r->dehom.triangles_skipped);
    infl_cli_json_number(&j, "fuse_length_mm", r->dehom.fuse_length_mm);
    infl_cli_json_object_end(&j);
    infl_cli_json_object_begin(&j, "simulation");
    infl_cli_json_int(&j, "iterations", r->sim.iterations);
    infl_cli_json_bool(&j, "converged", r->sim.converged);
    infl_cli_json_number(&j, "gradient_rel", r->sim.gradient_rel);
    infl_cli_json_number(&j, "max_strain", r->sim.max_strain);
    infl_cli_json_number(&j, "volume_mm3", r->sim.volume);
    infl_cli_json_object_end(&j);
    infl_cli_json_object_begin(&j, "toolpath");
    infl_cli_json_int(&j, "paths", tp->num_paths);
    infl_cli_json_int(&j, "pruned", tp->num_pruned);
    infl_cli_json_int(&j, "merged", tp->num_merged);
    infl_cli_json_int(&j, "teardrops", tp->num_teardrops);
    infl_cli_json_number(&j, "rotation_deg", tp->rotation_deg);
    infl_cli_json_object_end(&j);
    infl_cli_json_object_begin(&j, "seconds");
    infl_cli_json_number(&j, "flatten", r->seconds.flatten);
    infl_cli_json_number(&j, "coarsened", r->seconds.coarsened);
    infl_cli_json_number(&j, "stripes", r->seconds.stripes);
    infl_cli_json_number(&j, "extract", r->seconds.extract);
    infl_cli_json_number(&j, "mesh", r->seconds.mesh);
    infl_cli_json_number(&j, "simulate", r->seconds.simulate);
    infl_cli_json_number(&j, "shape_opt", r->seconds.shape_opt);
    infl_cli_json_number(&j, "release", r->seconds.release);
    infl_cli_json_number(&j, "remesh_check", r->seconds.remesh_check);
    infl_cli_json_number(&j, "toolpath", r->seconds.toolpath);
    infl_cli_json_number(&j, "total", total);
    infl_cli_json_object_end(&j);
    (void)a;
    infl_cli_json_end(&j);
    return fclose(f) == 0 ? INFL_OK : INFL_ERR_IO;
}

/* inflated.obj: the top and bottom sheets in the target's frame */
static infl_status infl_cli_write_inflated(infl_ctx *ctx, const char *path, const infl_design_result *r) {
    infl_sim_result aligned = r->sim;
    aligned.top = r->inflated_top;
    aligned.bottom = r->inflated_bottom;
    return infl_sim_write_obj(ctx, path, &r->sheet, &aligned);
}

static int infl_cli_design_run(int argc, char **argv, int demo) {
    const char *cmd = demo ? "demo" : "design";
    infl_cli_design_args a;
    infl_ctx *ctx;
    infl_mesh target;
    infl_database db;
    int have_db = 0, rc = INFL_CLI_OK, parsed = infl_cli_design_parse(argc, argv, demo, &a);
    infl_design_opts opts;
    infl_design_result r;
    infl_toolpath tp;
    infl_toolpath_opts topts;
    infl_status st;
    char path[4096], warning[512];
    struct stat sb;
    double t0;
    if (parsed < 0) return INFL_CLI_OK;
    if (parsed > 0) return parsed;
    if (stat(a.out_dir, &sb) == 0 && !a.force) {
        fprintf(stderr, "inflatable %s: %s exists; use --force to overwrite its files\n", cmd, a.out_dir);
        return INFL_CLI_ERROR;
    }
    ctx = infl_cli_context(a.quiet, a.threads);
    if (!ctx) return INFL_CLI_ERROR;
    memset(&target, 0, sizeof target);
    memset(&r, 0, sizeof r);
    memset(&tp, 0, sizeof tp);
    t0 = infl_cli_now();
    st = demo ? infl_demo_target(ctx, 40, 28, &target) : infl_mesh_read(ctx, a.target, &target);
    if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; }
    infl_design_defaults(&opts);
    opts.family = a.family;
    if (a.db_path) {
        st = infl_database_read(ctx, a.db_path, &db);
        if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; }
        have_db = 1;
        opts.database = &db;
    }
    if (a.cell > 0) opts.cell_size_mm = a.cell;
    if (a.pressure > 0) opts.pressure_kpa = a.pressure;
    if (a.young > 0) opts.young_mpa = a.young;
    if (a.thickness > 0) opts.thickness_mm = a.thickness;
    if (demo) {
        /* the demo favours a short run: a coarser sheet mesh (edges h/3.3) */
        opts.mesh_edge_fraction = 0.3;
        /* and 15 shape-optimization iterations (in the default 3 rounds of weaker springs) */
        opts.shape_opt_iterations = 15;
    }
    if (a.shape_opt_iterations >= 0) opts.shape_opt_iterations = a.shape_opt_iterations;
    if (a.mesh_edge > 0) opts.mesh_edge_fraction = a.mesh_edge;
    st = infl_design(ctx, &target, &opts, &r);
    if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; }
    {
        double t1 = infl_cli_now();
        infl_toolpath_defaults(&topts);
        st = infl_toolpath_plan(ctx, &r.curves, &topts, &tp);
        r.seconds.toolpath = infl_cli_now() - t1;
        if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; }
    }
    if (mkdir(a.out_dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "inflatable %s: cannot create %s: %s\n", cmd, a.out_dir, strerror(errno));
        rc = INFL_CLI_ERROR;
        goto done;
    }
#define INFL_CLI_WRITE(name, call)                                   \
    do {                                                             \
        infl_cli_path(path, sizeof path, a.out_dir, name);           \
        st = (call);                                                 \
        if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; } \
    } while (0)
    INFL_CLI_WRITE("target.obj", infl_mesh_write(ctx, path, &target));
    {
        /* the mesh options and pressure of the design's simulation, so that
           `inflatable simulate curves.svg` re-simulates it as designed */
        infl_sheet_info info;
        info.max_edge_mm = r.mesh_max_edge_mm;
        info.merge_tol_mm = r.mesh_merge_tol_mm;
        info.pressure_kpa = r.pressure_kpa;
        INFL_CLI_WRITE("curves.svg", infl_sheet_svg_write_info(ctx, path, &r.curves, &info));
    }
    INFL_CLI_WRITE("design.gcode", infl_toolpath_write_gcode(ctx, path, &tp));
    INFL_CLI_WRITE("sheet.obj", infl_mesh_write(ctx, path, &r.sheet));
    INFL_CLI_WRITE("inflated.obj", infl_cli_write_inflated(ctx, path, &r));
    INFL_CLI_WRITE("flat.obj", infl_mesh_write(ctx, path, &r.flat));
    {
        infl_image side;
        memset(&side, 0, sizeof side);
        if (infl_toolpath_render(ctx, &tp, 660, &side) != INFL_OK) memset(&side, 0, sizeof side);
        infl_cli_path(path, sizeof path, a.out_dir, "preview.png");
        st = infl_design_write_preview_png(ctx, path, &target, &r, &side);
        infl_image_free(ctx, &side);
        if (st != INFL_OK) { rc = infl_cli_fail(cmd, ctx, st); goto done; }
    }
    {
        infl_cli_path(path, sizeof path, a.out_dir, "report.json");
        st = infl_cli_write_report(path, &a, &target, &r, &tp, infl_cli_now() - t0);
        if (st != INFL_OK) {
            fprintf(stderr, "inflatable %s: cannot write %s\n", cmd, path);
            rc = INFL_CLI_ERROR;
            goto done;
        }
    }
#undef INFL_CLI_WRITE
    infl_cli_progress_done();
    if (a.json) {
        infl_cli_path(path, sizeof path, a.out_dir, "report.json");
        {
            FILE *f = fopen(path, "r");
            int c;
            if (f) {
                while ((c = fgetc(f)) != EOF) putchar(c);
                fclose(f);
            }
        }
    } else if (!a.quiet) {
        printf("%s: %s pattern, cell %.1f mm, inflate to %.1f kPa\n", a.out_dir, r.family, r.cell_size_mm, r.pressure_kpa);
        double size[2];
        infl_cli_sheet_size(&r.curves, size);
        printf("  sheet %.0f x %.0f mm, %d mesh vertices, %d fusing curves, weld %.0f mm (about %.0f min on the bed)\n",
               size[0], size[1], r.sheet.num_vertices, r.dehom.fuse_curves, tp.weld_length_mm,
               tp.estimated_seconds / 60.0);
        printf("  shape error (fused curves to target / bbox diagonal): mean %.3f%%, max %.3f%%%s (target-attracted "
               "%.3f%%, %.3f%%; before shape optimization %.3f%%, %.3f%%)\n",
               100 * r.shape_error_mean_rel, 100 * r.shape_error_max_rel, r.released ? " free" : "",
               100 * r.shape_error_mean_rel_attracted, 100 * r.shape_error_max_rel_attracted,
               100 * r.shape_error_mean_rel_before, 100 * r.shape_error_max_rel_before);
        if (r.remeshed)
            printf("  re-simulation check (curves.svg re-meshed, %d vertices): mean %.3f%%, max %.3f%% (%s after %d Newton "
                   "steps)\n",
                   (int)r.remeshed_vertices, 100 * r.shape_error_mean_rel_remeshed, 100 * r.shape_error_max_rel_remeshed,
                   r.remeshed_converged ? "converged" : "not converged", r.remeshed_iterations);
        if (r.flat_started)
            printf("  the same from flat (as `inflatable simulate curves.svg`): mean %.3f%%, max %.3f%%%s (%s after %d "
                   "Newton steps)\n",
                   100 * r.shape_error_mean_rel_flat_start, 100 * r.shape_error_max_rel_flat_start,
                   r.flat_start_mirrored ? ", mirror image" : "", r.flat_start_converged ? "converged" : "not converged",
                   r.flat_start_iterations);
        printf("  time: coarsened %.1f s, extraction %.1f s, meshing %.1f s, inflation %.1f s, shape optimization %.1f s "
               "(%d iterations), free equilibrium %.1f s; equilibrium %s after %d Newton steps (relative gradient %.1e)\n",
               r.seconds.flatten + r.seconds.coarsened, r.seconds.stripes + r.seconds.extract, r.seconds.mesh,
               r.seconds.simulate, r.seconds.shape_opt, r.shape_opt_iterations, r.seconds.release,
               r.sim.converged ? "converged" : "not converged", r.sim.iterations, r.sim.gradient_rel);
    }
    if (!a.json && infl_cli_shape_warning(&r, warning, sizeof warning)[0])
        fprintf(stderr, "inflatable %s: warning: %s\n", cmd, warning);
done:
    infl_toolpath_free(ctx, &tp);
    infl_design_result_free(ctx, &r);
    infl_mesh_free(ctx, &target);
    if (have_db) infl_database_free(ctx, &db);
    infl_ctx_destroy(ctx);
    return rc;
}

int infl_cmd_design(int argc, char **argv) { return infl_cli_design_run(argc, argv, 0); }
int infl_cmd_demo(int argc, char **argv) { return infl_cli_design_run(argc, argv, 1); }
