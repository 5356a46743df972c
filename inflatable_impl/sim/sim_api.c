/* sim — public API: options, infl_sheet_simulate, results, the inflated OBJ. */
#include "sim.h"
#include <math.h>
#include <string.h>

void infl_sim_defaults(infl_sim_opts *o) {
    memset(o, 0, sizeof *o);
    o->pressure_kpa = 50;
    o->young_mpa = 300;
    o->thickness_mm = 0.075;
    o->gravity = 0;
    o->gravity_direction[2] = -1;
    o->fix_outline = 0;
    o->max_iter = 200;
    o->tolerance = 1e-9;
    o->tension_field = 1;
    o->relaxed_stiffness_eps = 1e-8;
    o->start_bump = 1.0;
    o->start_contract = 1;
    o->wall_tension_field = 1;
    o->negative_curvature = 1;
    o->mirror_solve = 1;
    o->newton_cg_iter = -1;
    o->factor_reuse_iter = 0;
    o->patch_solves = -1;
    o->load_continuation = -1;
}

void infl_sim_result_free(infl_ctx *ctx, infl_sim_result *r) {
    if (!r) return;
    infl__free(ctx, r->top);
    infl__free(ctx, r->bottom);
    infl__free(ctx, r->strain_top);
    infl__free(ctx, r->strain_bottom);
    infl__free(ctx, r->tension_top);
    infl__free(ctx, r->tension_bottom);
    memset(r, 0, sizeof *r);
}

static infl_status infl__sim_check_opts(infl_ctx *ctx, const infl_sim_opts *o) {
    if (!isfinite(o->pressure_kpa) || o->pressure_kpa < 0)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: pressure %g kPa must be finite and >= 0", o->pressure_kpa);
    if (!isfinite(o->young_mpa) || !(o->young_mpa > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: Young's modulus %g MPa must be > 0", o->young_mpa);
    if (!isfinite(o->thickness_mm) || !(o->thickness_mm > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: thickness %g mm must be > 0", o->thickness_mm);
    if (!isfinite(o->gravity))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: gravity %g N/mm^2 is not finite", o->gravity);
    double gd = sqrt(o->gravity_direction[0] * o->gravity_direction[0] + o->gravity_direction[1] * o->gravity_direction[1] +
                     o->gravity_direction[2] * o->gravity_direction[2]);
    if (o->gravity != 0 && !(gd > 0 && isfinite(gd)))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: gravity direction is zero or not finite");
    if (o->max_iter < 0 || !(o->tolerance > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: max_iter %d / tolerance %g invalid", o->max_iter, o->tolerance);
    if (!(o->relaxed_stiffness_eps >= 0) || !isfinite(o->start_bump))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: relaxed_stiffness_eps / start_bump invalid");
    if (!(o->fit_weight >= 0) || !isfinite(o->fit_weight) || (o->fit_weight > 0 && !o->fit_targets))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: fit_weight %g must be finite and >= 0, with fit_targets",
                           o->fit_weight);
    if (o->start_top && !o->start_bottom)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: start_top given without start_bottom");
    if (o->ordering != INFL_ORDER_AUTO && o->ordering != INFL_ORDER_AMD && o->ordering != INFL_ORDER_NESTED_DISSECTION)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: ordering %d is not AUTO, AMD or NESTED_DISSECTION",
                           o->ordering);
    return INFL_OK;
}

/* Spring coefficients fit_weight * A_i (barycentric rest area) and anchors for the fused
   vertices with finite targets; the others get 0. */
void infl__sim_fit_springs(const infl__sim_sheet *s, double fit_weight, const double *targets, double *coef,
                           double *anchor) {
    memset(coef, 0, sizeof(double) * (size_t)s->num_reduced);
    memset(anchor, 0, 3 * sizeof(double) * (size_t)s->num_reduced);
    for (int32_t t = 0; t < s->num_triangles; t++)
        for (int a = 0; a < 3; a++) {
            int32_t v = s->triangles[3 * t + a];
            if (s->fused[v]) coef[s->reduced[0][v]] += fit_weight * s->area[t] / 3;
        }
    for (int32_t v = 0; v < s->num_vertices; v++) {
        int32_t r = s->reduced[0][v];
        if (!s->fused[v]) continue;
        const double *p = targets + 3 * (int64_t)v;
        if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]))) { coef[r] = 0; continue; }
        memcpy(anchor + 3 * (int64_t)r, p, 3 * sizeof(double));
    }
}

static infl_status infl__sim_sheet_from_mesh(infl_ctx *ctx, const infl_mesh *rest, infl__sim_sheet *sheet) {
    if (!rest || rest->num_vertices < 3 || rest->num_triangles < 1 || !rest->vertices || !rest->triangles)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: empty rest mesh");
    int found = 0;
    uint8_t *fused = infl__sim_mesh_fused_flags(ctx, rest, &found);
    if (found && !fused) return infl__no_memory(ctx, "fused flags");
    infl_status st = infl__sim_sheet_create(ctx, rest->num_vertices, rest->vertices, rest->num_triangles,
                                            rest->triangles, fused, sheet);
    infl__free(ctx, fused);
    return st;
}

/* The load continuation's first pressure (load_continuation), 0 for none: Pi = p w / (E t)
   below 0.01 starts at Pi = 0.02. w = 0 (a given start) or no pressure: none. */
#define INFL__SIM_CONTINUATION_BELOW 0.01
#define INFL__SIM_CONTINUATION_FIRST 0.02
static double infl__sim_continuation_pressure(const infl_sim_opts *o, double mean_width) {
    if (o->load_continuation == 0 || o->start_top || o->fit_weight > 0 || !(mean_width > 0) || !(o->pressure_kpa > 0))
        return 0;
    double et = o->young_mpa * o->thickness_mm; /* N/mm */
    double load = o->pressure_kpa * 1e-3 * mean_width / et;
    if (!(load < INFL__SIM_CONTINUATION_BELOW)) return 0;
    return INFL__SIM_CONTINUATION_FIRST * et / mean_width * 1e3;
}

/* the Newton work of a continuation's first level added to the final one's */
static void infl__sim_stats_add(infl__sim_newton_stats *s, const infl__sim_newton_stats *a) {
    s->iterations += a->iterations;
    s->failed_factorizations += a->failed_factorizations;
    s->curvature_steps += a->curvature_steps;
    s->saddle_escapes += a->saddle_escapes;
    s->check_factorizations += a->check_factorizations;
    s->factorizations += a->factorizations;
    s->assembly_seconds += a->assembly_seconds;
    s->factor_seconds += a->factor_seconds;
    s->solve_seconds += a->solve_seconds;
    s->cg_iterations += a->cg_iterations;
    s->reused_factors += a->reused_factors;
    s->patch_solves += a->patch_solves;
    s->patch_iterations += a->patch_iterations;
    s->patch_factorizations += a->patch_factorizations;
}

infl_status infl_sheet_simulate(infl_ctx *ctx, const infl_mesh *rest, const infl_sim_opts *opts_in,
                                infl_sim_result *result) {
    double t_start = infl__seconds();
    if (!result) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: result is NULL");
    memset(result, 0, sizeof *result);
    infl_sim_opts opts;
    if (opts_in) opts = *opts_in;
    else infl_sim_defaults(&opts);
    infl_status st = infl__sim_check_opts(ctx, &opts);
    if (st != INFL_OK) return st;
    infl__sim_sheet sheet;
    st = infl__sim_sheet_from_mesh(ctx, rest, &sheet);
    if (st != INFL_OK) return st;
    int64_t nvar = 3 * (int64_t)sheet.num_reduced;
    double *x = INFL__NEW(ctx, double, (size_t)nvar);
    uint8_t *fixed = INFL__NEW(ctx, uint8_t, (size_t)nvar);
    double *fit_coef = NULL, *fit_target = NULL;
    infl__sim_energy energy;
    memset(&energy, 0, sizeof energy);
    infl_sim_result r;
    memset(&r, 0, sizeof r);
    double mean_width = 0; /* of the automatic start (0: a given start) */
    if (!x || !fixed) { st = infl__no_memory(ctx, "simulate"); goto done; }
    if (opts.start_top) {
        infl__sim_sheet_gather(&sheet, opts.start_top, opts.start_bottom, x);
        for (int64_t i = 0; i < nvar; i++)
            if (!isfinite(x[i])) { st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: start position %lld is not finite", (long long)(i / 3)); goto done; }
    } else {
        /* held vertices stay at rest: no in-plane contraction of the start then */
        int holds = opts.fix_outline || opts.fixed_vertices;
        st = infl__sim_initial_bump(ctx, &sheet, opts.start_bump, opts.start_contract && !holds, x, &mean_width);
        if (st != INFL_OK) goto done;
        for (int32_t v = 0; v < sheet.num_vertices; v++) {
            if (!((opts.fix_outline && sheet.boundary[v]) || (opts.fixed_vertices && opts.fixed_vertices[v]))) continue;
            for (int sh = 0; sh < 2; sh++) {
                double *p = x + 3 * (int64_t)sheet.reduced[sh][v];
                p[0] = rest->vertices[3 * (int64_t)v];
                p[1] = rest->vertices[3 * (int64_t)v + 1];
                p[2] = rest->vertices[3 * (int64_t)v + 2];
            }
        }
    }
    int any_fixed = 0;
    for (int32_t v = 0; v < sheet.num_vertices; v++) {
        int hold = (opts.fix_outline && sheet.boundary[v]) || (opts.fixed_vertices && opts.fixed_vertices[v]);
        if (!hold) continue;
        any_fixed = 1;
        for (int s = 0; s < 2; s++)
            for (int c = 0; c < 3; c++) fixed[3 * (int64_t)sheet.reduced[s][v] + c] = 1;
    }
    if (opts.planar_fused) {
        /* z of fused vertices held: removes the rotations about x and y and translation in z;
           pin the in-plane rigid motions (a vertex in x, y; a far one in y) */
        for (int32_t v = 0; v < sheet.num_vertices; v++)
            if (sheet.fused[v]) fixed[3 * (int64_t)sheet.reduced[0][v] + 2] = 1;
        if (!any_fixed) {
            uint8_t *pins = INFL__NEW(ctx, uint8_t, (size_t)nvar);
            if (!pins) { st = infl__no_memory(ctx, "simulate"); goto done; }
            infl__sim_rigid_pins(&sheet, x, pins);
            for (int64_t i = 0; i < nvar; i++)
                if (pins[i] && i % 3 != 2) fixed[i] = 1;
            infl__free(ctx, pins);
        }
    } else if (!any_fixed && !(opts.fit_weight > 0)) {
        infl__sim_rigid_pins(&sheet, x, fixed);
    }
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.k = opts.young_mpa * opts.thickness_mm / 6.0;
    par.eps = opts.relaxed_stiffness_eps;
    par.tension_field = opts.tension_field;
    par.wall_tension_field = opts.wall_tension_field;
    par.pressure = opts.pressure_kpa * 1e-3;
    if (opts.gravity != 0) {
        double gd = sqrt(opts.gravity_direction[0] * opts.gravity_direction[0] +
                         opts.gravity_direction[1] * opts.gravity_direction[1] +
                         opts.gravity_direction[2] * opts.gravity_direction[2]);
        for (int c = 0; c < 3; c++) par.gravity[c] = opts.gravity * opts.gravity_direction[c] / gd;
    }
    /* mirror-symmetric solve: the top sheet only (see mirror_solve); a given start must be
       symmetric itself */
    par.mirror = opts.planar_fused && opts.mirror_solve && !(opts.fit_weight > 0) && par.gravity[2] == 0;
    if (par.mirror && opts.start_top) {
        double scale = 0, asym = 0;
        for (int32_t v = 0; v < sheet.num_vertices; v++) {
            const double *a = opts.start_top + 3 * (int64_t)v, *b = opts.start_bottom + 3 * (int64_t)v;
            scale = fmax(scale, fmax(fabs(a[0]), fabs(a[1])));
            if (!sheet.fused[v]) asym = fmax(asym, fmax(fmax(fabs(a[0] - b[0]), fabs(a[1] - b[1])), fabs(a[2] + b[2])));
        }
        if (asym > 1e-12 * fmax(scale, 1.0)) par.mirror = 0;
    }
    st = infl__sim_energy_init(ctx, &energy, &sheet, &par, fixed);
    if (st != INFL_OK) goto done;
    if (opts.fit_weight > 0) {
        fit_coef = INFL__NEW(ctx, double, (size_t)sheet.num_reduced);
        fit_target = INFL__NEW(ctx, double, 3 * (size_t)sheet.num_reduced);
        if (!fit_coef || !fit_target) { st = infl__no_memory(ctx, "simulate"); goto done; }
        infl__sim_fit_springs(&sheet, opts.fit_weight, opts.fit_targets, fit_coef, fit_target);
        energy.fit_coef = fit_coef;
        energy.fit_target = fit_target;
    }
    infl__sim_newton_opts nopts = { opts.max_iter, opts.tolerance, 0, opts.negative_curvature, opts.negative_curvature };
    /* CG direction and patch solves: by default (-1) in mirror solves, where they were measured
       (doc/simulation.md: 28k channel sheet 80 -> 33 iterations); off elsewhere (the design flow's
       free sheets with target springs keep the plain shifted Newton) */
    int cg_iter = opts.newton_cg_iter < 0 ? (par.mirror ? 10 : 0) : opts.newton_cg_iter;
    int patches = opts.patch_solves < 0 ? par.mirror : opts.patch_solves > 0;
    infl__sim_newton_cg_opts cgopts = { cg_iter, opts.factor_reuse_iter > 0 ? opts.factor_reuse_iter : 0, 0, 0, 0, NULL, 1,
                                        opts.ordering };
    /* patches: the vertices carrying 99% of |g|^2 grown by 3 rings, at most 20% of the sheet
       (else 90%, at most 10%), solved to 5% of the current force norm, when 1e-3 <= |g|/F < 0.1 */
    infl__sim_local_opts lopts = { 0.1, 1e-3, 0.99, 0.9, 3, 0.2, 0.1, 0.05, 50, cg_iter, opts.negative_curvature };
    if (patches) cgopts.local = &lopts;
#ifdef INFL__SIM_TRACE
    nopts.verbose = 1;
#endif
    infl__sim_newton_stats stats, cstats;
    memset(&cstats, 0, sizeof cstats);
    double p_first = infl__sim_continuation_pressure(&opts, mean_width);
    if (p_first > 0) {
        /* load continuation (see load_continuation): the equilibrium at the higher load first */
        double p0 = energy.params.pressure, g0[3], scale = p_first / opts.pressure_kpa;
        infl__sim_newton_opts first = nopts;
        first.tolerance = fmax(opts.tolerance, 1e-6);
        for (int c = 0; c < 3; c++) g0[c] = energy.params.gravity[c];
        energy.params.pressure = p0 * scale;
        for (int c = 0; c < 3; c++) energy.params.gravity[c] = g0[c] * scale;
        st = infl__sim_newton_cg(&energy, x, &first, &cgopts, &cstats);
        energy.params.pressure = p0;
        for (int c = 0; c < 3; c++) energy.params.gravity[c] = g0[c];
        if (st != INFL_OK) goto done;
        cgopts.ordering = cstats.ordering_used; /* the same pattern: no second AUTO trial */
        r.continuation_pressure_kpa = p_first;
        r.continuation_iterations = cstats.iterations;
    }
    st = infl__sim_newton_cg(&energy, x, &nopts, &cgopts, &stats);
    if (st != INFL_OK) goto done;
    infl__sim_stats_add(&stats, &cstats);
    if (par.mirror) {
        /* back to the two-sheet model for the result (states and strains of both sheets) */
        infl__sim_mirror_bottom(&sheet, x);
        infl__sim_energy_free(&energy);
        par.mirror = 0;
        st = infl__sim_energy_init(ctx, &energy, &sheet, &par, fixed);
        if (st != INFL_OK) goto done;
        (void)infl__sim_energy_eval(&energy, x, NULL);
    }
    /* fill the result */
    int32_t nv = sheet.num_vertices, nt = sheet.num_triangles;
    r.num_vertices = nv;
    r.num_triangles = nt;
    r.num_variables = (int32_t)nvar;
    r.top = INFL__NEW(ctx, double, 3 * (size_t)nv);
    r.bottom = INFL__NEW(ctx, double, 3 * (size_t)nv);
    r.strain_top = INFL__NEW(ctx, double, nt);
    r.strain_bottom = INFL__NEW(ctx, double, nt);
    r.tension_top = INFL__NEW(ctx, int8_t, nt);
    r.tension_bottom = INFL__NEW(ctx, int8_t, nt);
    if (!r.top || !r.bottom || !r.strain_top || !r.strain_bottom || !r.tension_top || !r.tension_bottom) {
        st = infl__no_memory(ctx, "simulation result");
        goto done;
    }
    infl__sim_sheet_scatter(&sheet, x, r.top, r.bottom);
    r.max_strain = -INFINITY;
    infl__sd_ksum elastic = { 0, 0 };
    for (int32_t t = 0; t < nt; t++) {
        int32_t u = sheet.triangle_index[t]; /* the caller's numbering */
        r.strain_top[u] = energy.elem_strain[2 * t];
        r.strain_bottom[u] = energy.elem_strain[2 * t + 1];
        r.tension_top[u] = energy.elem_state[2 * t];
        r.tension_bottom[u] = energy.elem_state[2 * t + 1];
        r.max_strain = fmax(r.max_strain, fmax(r.strain_top[u], r.strain_bottom[u]));
    }
    {
        /* elastic part: the potential without pressure and weight */
        infl__sim_energy el = energy;
        el.params.pressure = 0;
        el.params.gravity[0] = el.params.gravity[1] = el.params.gravity[2] = 0;
        el.fit_coef = NULL;
        infl__sd_ksum_add(&elastic, infl__sim_energy_eval(&el, x, NULL));
        r.elastic_energy = infl__sd_ksum_value(&elastic);
        (void)infl__sim_energy_eval(&energy, x, NULL);
    }
    r.energy = stats.energy;
    r.volume = energy.volume;
    r.fit_energy = energy.fit_energy;
    r.iterations = stats.iterations;
    r.converged = stats.converged;
    r.gradient_rel = stats.gradient_rel;
    r.assembly_seconds = stats.assembly_seconds;
    r.factor_seconds = stats.factor_seconds;
    r.solve_seconds = stats.solve_seconds;
    r.factorizations = stats.factorizations;
    r.failed_factorizations = stats.failed_factorizations;
    r.cg_iterations = stats.cg_iterations;
    r.reused_factors = stats.reused_factors;
    r.saddle_escapes = stats.saddle_escapes;
    r.check_factorizations = stats.check_factorizations;
    r.patch_solves = stats.patch_solves;
    r.patch_iterations = stats.patch_iterations;
    r.patch_factorizations = stats.patch_factorizations;
    r.ordering_used = stats.ordering_used;
    r.seconds = infl__seconds() - t_start;
    if (stats.unbounded)
        st = infl__error(ctx, INFL_ERR_NOT_CONVERGED,
                         "simulate: the sheet inflates without bound (volume %.3g mm^3 after %d iterations, more than a "
                         "sphere of 100 times the sheets' area): no equilibrium at %g kPa, which is above the membrane's "
                         "limit pressure (channels of width w: about p w / (E t) = 0.6)",
                         r.volume, r.iterations, opts.pressure_kpa);
    else if (!r.converged)
        st = infl__error(ctx, INFL_ERR_NOT_CONVERGED,
                         "simulate: Newton stopped after %d iterations with relative gradient %.3g (tolerance %.3g)",
                         r.iterations, r.gradient_rel, opts.tolerance);
done:
    infl__sim_energy_free(&energy);
    infl__free(ctx, x);
    infl__free(ctx, fixed);
    infl__free(ctx, fit_coef);
    infl__free(ctx, fit_target);
    infl__sim_sheet_free(ctx, &sheet);
    if (st == INFL_OK || (st == INFL_ERR_NOT_CONVERGED && r.top)) *result = r;
    else infl_sim_result_free(ctx, &r);
    return st;
}

infl_status infl_sheet_volume(infl_ctx *ctx, const infl_mesh *rest, const double *top, const double *bottom,
                              double *volume) {
    if (!top || !bottom || !volume) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "volume: NULL positions");
    infl__sim_sheet sheet;
    infl_status st = infl__sim_sheet_from_mesh(ctx, rest, &sheet);
    if (st != INFL_OK) return st;
    double *x = INFL__NEW(ctx, double, 3 * (size_t)sheet.num_reduced);
    if (!x) { infl__sim_sheet_free(ctx, &sheet); return infl__no_memory(ctx, "volume"); }
    infl__sim_sheet_gather(&sheet, top, bottom, x);
    *volume = infl__sim_volume(&sheet, x);
    infl__free(ctx, x);
    infl__sim_sheet_free(ctx, &sheet);
    return INFL_OK;
}

infl_status infl_sim_write_obj(infl_ctx *ctx, const char *path, const infl_mesh *rest, const infl_sim_result *r) {
    if (!path || !rest || !r || !r->top || !r->bottom || r->num_vertices != rest->num_vertices ||
        r->num_triangles != rest->num_triangles)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: result does not match the rest mesh");
    infl__buf b;
    infl__buf_init(&b, ctx);
    infl__buf_puts(&b, "# inflatable: inflated sheet; groups top and bottom share the rest mesh's vertex order\n");
    int32_t nv = rest->num_vertices, nt = rest->num_triangles;
    for (int sheet = 0; sheet < 2; sheet++) {
        const double *p = sheet == 0 ? r->top : r->bottom;
        infl__buf_puts(&b, sheet == 0 ? "g top\n" : "g bottom\n");
        for (int32_t v = 0; v < nv; v++) {
            infl__buf_puts(&b, "v ");
            infl__buf_double(&b, p[3 * v]);
            infl__buf_puts(&b, " ");
            infl__buf_double(&b, p[3 * v + 1]);
            infl__buf_puts(&b, " ");
            infl__buf_double(&b, p[3 * v + 2]);
            infl__buf_puts(&b, "\n");
        }
        long long off = sheet == 0 ? 1 : 1 + (long long)nv;
        for (int32_t t = 0; t < nt; t++) {
            long long a = rest->triangles[3 * t] + off, bb = rest->triangles[3 * t + 1] + off,
                      c = rest->triangles[3 * t + 2] + off;
            if (sheet == 0) infl__buf_printf(&b, "f %lld %lld %lld\n", a, bb, c);
            else infl__buf_printf(&b, "f %lld %lld %lld\n", a, c, bb);
        }
    }
    if (b.failed) { infl__buf_free(&b); return infl__no_memory(ctx, "OBJ text"); }
    infl_status st = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return st;
}
