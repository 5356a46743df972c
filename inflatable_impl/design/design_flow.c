/* design — the design flow (paper §8): coarsened design, dehomogenization, sheet
   mesh, inflation started from the target shape, rigid alignment of the inflated
   fusing curves to their target points and the shape error. */
#include "design.h"
#include <math.h>
#include <string.h>

void infl_design_defaults(infl_design_opts *opts) {
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    opts->family = "cosine";
    opts->young_mpa = 300;
    opts->thickness_mm = 0.075;
    opts->mesh_edge_fraction = 0.1; /* 1/6 fitted the mesh: a re-mesh of its curves moved the free shape 2.3x more (doc/design.md) */
    opts->start_offset_fraction = 0.15;
    opts->fit_weight_rel = 1e-2;
    opts->shape_opt_iterations = 40;
    opts->shape_opt_rounds = 3;
    opts->shape_opt_weight_decay = 0.1;
    opts->release_springs = 1;
    opts->release_max_iter = 400;
    opts->remesh_check = 1;
    opts->flat_start_check = 1;
    opts->flat_start_max_iter = 600;
    infl_coarsened_defaults(&opts->coarsened);
    infl_dehom_defaults(&opts->dehom);
    infl_sim_defaults(&opts->sim);
    /* a design's equilibrium is used for its shape: a relative gradient of 1e-6 leaves
       positions converged far below the shape tolerance */
    opts->sim.tolerance = 1e-6;
    opts->sim.max_iter = 150;
}

void infl_design_result_free(infl_ctx *ctx, infl_design_result *r) {
    if (!ctx || !r) return;
    infl_coarsened_result_free(ctx, &r->coarsened);
    infl_mesh_free(ctx, &r->flat);
    infl_curve_set_free(ctx, &r->curves);
    infl_mesh_free(ctx, &r->sheet);
    infl_sim_result_free(ctx, &r->sim);
    infl__free(ctx, r->inflated_top);
    infl__free(ctx, r->inflated_bottom);
    memset(r, 0, sizeof *r);
}

/* Translate the sheet (curves, rest mesh, flattening) so that the curves start at 5 mm
   from the origin: the SVG sheet writer's viewBox begins at 0 0, so curves at negative
   coordinates (the flattening is centred on the origin) would lie outside it in a viewer.
   The inflated states do not depend on the rest translation. */
static void infl__flow_place_sheet(infl_design_result *out) {
    double lo[2] = {INFINITY, INFINITY}, d[2];
    int32_t c, i, v;
    for (c = 0; c < out->curves.num_curves; c++)
        for (i = 0; i < out->curves.curves[c].num_points; i++)
            for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], out->curves.curves[c].points[2 * (size_t)i + k]);
    if (!isfinite(lo[0]) || !isfinite(lo[1])) return;
    d[0] = 5 - lo[0];
    d[1] = 5 - lo[1];
    for (c = 0; c < out->curves.num_curves; c++)
        for (i = 0; i < out->curves.curves[c].num_points; i++)
            for (int k = 0; k < 2; k++) out->curves.curves[c].points[2 * (size_t)i + k] += d[k];
    for (v = 0; v < out->sheet.num_vertices; v++)
        for (int k = 0; k < 2; k++) out->sheet.vertices[3 * (size_t)v + k] += d[k];
    for (v = 0; v < out->flat.num_vertices; v++)
        for (int k = 0; k < 2; k++) out->flat.vertices[3 * (size_t)v + k] += d[k];
    if (out->coarsened.flat_positions)
        for (v = 0; v < out->coarsened.num_vertices; v++)
            for (int k = 0; k < 2; k++) out->coarsened.flat_positions[2 * (size_t)v + k] += d[k];
}

/* The inflated sheet in the target's frame (identity with target springs, which hold the
   frame; otherwise the rigid fit of the fused points to their target points, refined by
   closest points) and the shape error: the fused vertices' distance to the target over
   the bbox diagonal. */
static infl_status infl__flow_measure(infl_ctx *ctx, const infl_mesh_bvh *target_bvh, const double *fused, int32_t nfused,
                                      const double *fused_target, int held_frame, double *fused_sim,
                                      infl_design_result *out) {
    double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0, 0, 0};
    int32_t nv = out->sheet.num_vertices;
    (void)infl__flow_gather_fused(nv, fused, out->sim.top, fused_sim);
    if (!out->inflated_top) out->inflated_top = INFL__NEW(ctx, double, 3 * (size_t)nv);
    if (!out->inflated_bottom) out->inflated_bottom = INFL__NEW(ctx, double, 3 * (size_t)nv);
    if (!out->inflated_top || !out->inflated_bottom) return infl__no_memory(ctx, "design");
    if (!held_frame && nfused >= 3) {
        /* the free equilibrium's frame is arbitrary: fit it to the fused vertices' own
           target points, refined by closest points */
        infl_status st = infl__flow_align(ctx, target_bvh, nfused, fused_sim, fused_target, 8, r, t);
        if (st != INFL_OK) return st;
    }
    infl__flow_apply(r, t, nv, out->sim.top, out->inflated_top);
    infl__flow_apply(r, t, nv, out->sim.bottom, out->inflated_bottom);
    infl__flow_error(target_bvh, nv, fused, out->inflated_top, out->bbox_diagonal_mm, &out->shape_error_mean_rel,
                     &out->shape_error_max_rel);
    return INFL_OK;
}

infl_status infl_design(infl_ctx *ctx, const infl_mesh *target, const infl_design_opts *opts, infl_design_result *out) {
    infl_design_opts defaults;
    const infl_pattern_family *family;
    const infl_database *db;
    infl_material_model *model = NULL;
    infl_mesh_bvh *flat_bvh = NULL, *target_bvh = NULL;
    infl_dehom_opts dopts;
    infl_sheet_mesh_opts mopts;
    infl_sim_opts sopts;
    double *start_top = NULL, *start_bottom = NULL, *fused_sim = NULL, *fused_target = NULL, *anchors = NULL;
    double *fused_held = NULL;
    double lo[3], hi[3], t0;
    int32_t v, nfused = 0;
    const double *fused;
    infl_status st;
    int k;
    if (!ctx || !target || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (!opts) {
        infl_design_defaults(&defaults);
        opts = &defaults;
    }
    family = infl_pattern_family_find(opts->family ? opts->family : "cosine");
    if (!family) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: unknown pattern family '%s'", opts->family);
    db = opts->database ? opts->database : infl_database_builtin(family->name);
    if (!db)
        return infl__error(ctx, INFL_ERR_UNSUPPORTED,
                           "design: no built-in material database for family '%s'; make one with 'inflatable database "
                           "--family %s' and pass it (--db FILE)", family->name, family->name);
    if (strcmp(db->family, family->name) != 0)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: the database is for family '%s', not '%s'", db->family,
                           family->name);
    snprintf(out->family, sizeof out->family, "%s", family->name);
    /* the cell size and the pressure that keeps the database's Pi */
    lo[0] = lo[1] = lo[2] = INFINITY;
    hi[0] = hi[1] = hi[2] = -INFINITY;
    for (v = 0; v < target->num_vertices; v++)
        for (k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], target->vertices[3 * (size_t)v + k]);
            hi[k] = fmax(hi[k], target->vertices[3 * (size_t)v + k]);
        }
    out->bbox_diagonal_mm = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                 (hi[2] - lo[2]) * (hi[2] - lo[2]));
    out->cell_size_mm = opts->cell_size_mm > 0 ? opts->cell_size_mm : out->bbox_diagonal_mm / 24.0;
    out->pi = db->pi;
    out->pressure_kpa = infl_database_pressure_for_cell_size(db, out->cell_size_mm, opts->young_mpa, opts->thickness_mm);
    if (opts->pressure_kpa > 0) {
        st = infl_database_check_scaling(ctx, db, out->cell_size_mm, opts->pressure_kpa, opts->young_mpa,
                                         opts->thickness_mm, 1e-6);
        if (st != INFL_OK) return st;
        out->pressure_kpa = opts->pressure_kpa;
    }
    st = infl_material_model_create(ctx, db, &model);
    if (st != INFL_OK) return st;

    /* (i) coarsened design */
    st = infl_coarsened_design(ctx, target, model, &opts->coarsened, &out->coarsened);
    if (st != INFL_OK) goto done;
    out->seconds.flatten = out->coarsened.seconds_flatten;
    out->seconds.coarsened = out->coarsened.seconds_optimize;
    st = infl_coarsened_flat_mesh(ctx, target, &out->coarsened, &out->flat);
    if (st != INFL_OK) goto done;

    /* (ii) dehomogenization and the sheet mesh */
    dopts = opts->dehom;
    dopts.cell_size_mm = out->cell_size_mm;
    st = infl_dehomogenize(ctx, &out->flat, out->coarsened.vertex_params, out->coarsened.vertex_frame_angle, family,
                           &dopts, &out->curves, &out->dehom);
    if (st != INFL_OK) goto done;
    out->seconds.stripes = out->dehom.seconds_stripes;
    out->seconds.extract = out->dehom.seconds_extract;
    t0 = infl__seconds();
    infl_sheet_mesh_defaults(&mopts);
    mopts.max_edge_length = out->cell_size_mm * opts->mesh_edge_fraction;
    mopts.merge_tol = 0.03 * out->cell_size_mm; /* sub-millimetre gaps would give tiny, stiff pockets */
    out->mesh_max_edge_mm = mopts.max_edge_length;
    out->mesh_merge_tol_mm = mopts.merge_tol;
    st = infl_sheet_mesh(ctx, &out->curves, &mopts, &out->sheet);
    out->seconds.mesh = infl__seconds() - t0;
    if (st != INFL_OK) goto done;
    st = infl__progress(ctx, "mesh", 1.0);
    if (st != INFL_OK) goto done;

    /* (iii) inflation, started from the target: each sheet point at its target point,
       the two sheets offset along the target normal away from fused points */
    t0 = infl__seconds();
    fused = infl__design_vertex_attribute(&out->sheet, "fused");
    start_top = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    start_bottom = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    fused_sim = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    fused_target = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    anchors = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    fused_held = INFL__NEW(ctx, double, 3 * (size_t)out->sheet.num_vertices);
    if (!start_top || !start_bottom || !fused_sim || !fused_target || !anchors || !fused_held) {
        st = infl__no_memory(ctx, "design");
        goto done;
    }
    st = infl_mesh_bvh_build(ctx, &out->flat, &flat_bvh);
    if (st != INFL_OK) goto done;
    for (v = 0; v < out->sheet.num_vertices; v++) {
        double q[3] = {out->sheet.vertices[3 * (size_t)v], out->sheet.vertices[3 * (size_t)v + 1], 0}, x[3] = {0, 0, 0};
        double e1[3], e2[3], n[3], len, off = opts->start_offset_fraction * out->cell_size_mm;
        infl_closest_point cp;
        const int32_t *tri;
        int a;
        infl_mesh_bvh_closest(flat_bvh, q, &cp);
        tri = target->triangles + 3 * (size_t)cp.face;
        for (a = 0; a < 3; a++) {
            x[a] = cp.bary[0] * target->vertices[3 * (size_t)tri[0] + a] + cp.bary[1] * target->vertices[3 * (size_t)tri[1] + a] +
                   cp.bary[2] * target->vertices[3 * (size_t)tri[2] + a];
            e1[a] = target->vertices[3 * (size_t)tri[1] + a] - target->vertices[3 * (size_t)tri[0] + a];
            e2[a] = target->vertices[3 * (size_t)tri[2] + a] - target->vertices[3 * (size_t)tri[0] + a];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (fused && fused[v] != 0) off = 0;
        memcpy(anchors + 3 * (size_t)v, x, sizeof x);
        for (a = 0; a < 3; a++) {
            double nn = len > 0 ? n[a] / len : (a == 2);
            start_top[3 * (size_t)v + a] = x[a] + off * nn;
            start_bottom[3 * (size_t)v + a] = x[a] - off * nn;
        }
        if (fused && fused[v] != 0) {
            memcpy(fused_target + 3 * (size_t)nfused, x, sizeof x);
            nfused++;
        }
    }
    {
        double weight = opts->sim.fit_weight;
        const double *targets = opts->sim.fit_targets;
        if (opts->fit_weight_rel > 0) { /* target springs relative to the membrane stiffness per area at the cell scale */
            weight = opts->fit_weight_rel * opts->young_mpa * opts->thickness_mm / (out->cell_size_mm * out->cell_size_mm);
            targets = anchors;
        }
        infl__flow_sim_opts(opts, out, start_top, start_bottom, weight, targets, 0, &sopts);
    }
    st = infl_sheet_simulate(ctx, &out->sheet, &sopts, &out->sim);
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK; /* reported through sim.converged */
    if (st != INFL_OK) goto done;
    out->seconds.simulate = infl__seconds() - t0;

    st = infl_mesh_bvh_build(ctx, target, &target_bvh);
    if (st != INFL_OK) goto done;
    st = infl__flow_measure(ctx, target_bvh, fused, nfused, fused_target, sopts.fit_weight > 0, fused_sim, out);
    if (st != INFL_OK) goto done;
    out->shape_error_mean_rel_before = out->shape_error_mean_rel;
    out->shape_error_max_rel_before = out->shape_error_max_rel;
    st = infl__progress(ctx, "simulate", 1.0);
    if (st != INFL_OK) goto done;

    /* (iv) full-scale shape optimization (needs the target springs: they hold the frame) */
    if (opts->shape_opt_iterations > 0 && sopts.fit_weight > 0) {
        t0 = infl__seconds();
        st = infl__flow_shape_optimize(ctx, target, target_bvh, opts, sopts.fit_weight, fused, out);
        if (st != INFL_OK) goto done;
        out->seconds.shape_opt = infl__seconds() - t0;
        st = infl__flow_measure(ctx, target_bvh, fused, nfused, fused_target, 1, fused_sim, out);
        if (st != INFL_OK) goto done;
    }

    /* (v) release the springs: the free equilibrium (rigid-motion pins only) from the
       attracted one. It is what re-simulating curves.svg gives, so its error is the one
       reported; the attracted equilibrium's error is kept beside it. */
    out->shape_error_mean_rel_attracted = out->shape_error_mean_rel;
    out->shape_error_max_rel_attracted = out->shape_error_max_rel;
    if (opts->release_springs && sopts.fit_weight > 0) {
        t0 = infl__seconds();
        out->attracted_iterations = out->sim.iterations;
        out->attracted_gradient_rel = out->sim.gradient_rel;
        /* the attracted fused positions (target frame), to measure how far the release moves them */
        (void)infl__flow_gather_fused(out->sheet.num_vertices, fused, out->inflated_top, fused_held);
        st = infl__flow_equilibrium(ctx, &out->sheet, opts, out, 0, NULL, opts->release_max_iter, 0);
        if (st != INFL_OK) goto done;
        out->released = 1;
        st = infl__flow_measure(ctx, target_bvh, fused, nfused, fused_target, 0, fused_sim, out);
        if (st != INFL_OK) goto done;
        out->release_shift_mean_rel = infl__flow_shift(out->sheet.num_vertices, fused, fused_held, out->inflated_top) /
                                      out->bbox_diagonal_mm;
        out->seconds.release = infl__seconds() - t0;
    }
    infl__flow_place_sheet(out);

    /* (vi) the re-simulation check: curves.svg re-meshed as `inflatable simulate` meshes it */
    if (opts->remesh_check && out->released) {
        t0 = infl__seconds();
        st = infl__flow_remesh_check(ctx, target_bvh, opts, out);
        if (st == INFL_ERR_CANCELLED || st == INFL_ERR_NO_MEMORY) goto done;
        st = INFL_OK; /* a check that could not run (remeshed stays 0) does not undo the design */
        out->seconds.remesh_check = infl__seconds() - t0;
        st = infl__progress(ctx, "remesh check", 1.0);
        if (st != INFL_OK) goto done;
    }
done:
    if (st != INFL_OK) infl_design_result_free(ctx, out);
    infl_material_model_free(ctx, model);
    infl_mesh_bvh_free(ctx, flat_bvh);
    infl_mesh_bvh_free(ctx, target_bvh);
    infl__free(ctx, start_top);
    infl__free(ctx, start_bottom);
    infl__free(ctx, fused_sim);
    infl__free(ctx, fused_target);
    infl__free(ctx, anchors);
    infl__free(ctx, fused_held);
    return st;
}
