/* design — stage (iv) of the design flow: full-scale shape optimization of the sheet
   (shape_opt.c) from the target-attracted inflation, in rounds; each round holds the
   closest target points of the current fused vertices fixed (reference §4.2
   holdClosestPointsFixed) and runs L-BFGS-B on the fused rest positions. The optimized
   rest mesh replaces the sheet, the fusing curves follow the rest deformation
   (piecewise linear on the initial sheet mesh), the equilibrium replaces the inflation. */
#include "design.h"
#include <math.h>
#include <string.h>
#ifdef INFL__DESIGN_TRACE
#include <stdio.h>
#endif

typedef struct infl__flow_so_user { infl__sopt *so; } infl__flow_so_user;

static double infl__flow_so_fn(void *user, const double *z, double *grad) {
    return infl__sopt_evaluate(((infl__flow_so_user *)user)->so, z, grad);
}

/* the equilibrium of the sheet with springs of this weight toward targets (weight 0: free,
   rigid-motion pins), from out->sim's state, to the full tolerance within max_iter Newton
   steps (0: opts->sim's); it replaces out->sim, whose Newton steps are added to the new
   count when accumulate is set. Not converging is reported through sim.converged. */
void infl__flow_sim_opts(const infl_design_opts *opts, const infl_design_result *out, const double *start_top,
                         const double *start_bottom, double weight, const double *targets, int max_iter,
                         infl_sim_opts *so) {
    *so = opts->sim;
    if (max_iter > 0) so->max_iter = max_iter;
    so->pressure_kpa = out->pressure_kpa;
    so->young_mpa = opts->young_mpa;
    so->thickness_mm = opts->thickness_mm;
    so->start_top = start_top;
    so->start_bottom = start_bottom;
    so->fit_weight = weight;
    so->fit_targets = targets;
}

static infl_status infl__flow_equilibrium(infl_ctx *ctx, const infl_mesh *sheet, const infl_design_opts *opts,
                                         infl_design_result *out, double weight, const double *targets, int max_iter,
                                         int accumulate) {
    infl_sim_opts sopts;
    infl_sim_result r;
    infl__flow_sim_opts(opts, out, out->sim.top, out->sim.bottom, weight, targets, max_iter, &sopts);
    infl_status st = infl_sheet_simulate(ctx, sheet, &sopts, &r);
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK;
    if (st != INFL_OK) return st;
    if (accumulate) r.iterations += out->sim.iterations;
    infl_sim_result_free(ctx, &out->sim);
    out->sim = r;
    return INFL_OK;
}

infl_status infl__flow_shape_optimize(infl_ctx *ctx, const infl_mesh *target, const infl_mesh_bvh *target_bvh,
                                      const infl_design_opts *opts, double fit_weight, const double *fused,
                                      infl_design_result *out) {
    infl_mesh *sheet = &out->sheet;
    int32_t nv = sheet->num_vertices;
    const double *outline = infl__design_vertex_attribute(sheet, "boundary");
    infl__fit_targets fit;
    memset(&fit, 0, sizeof fit);
    double h = out->cell_size_mm;
    double *targets = INFL__NEW(ctx, double, 3 * (size_t)nv);
    double *rest_xy = INFL__NEW(ctx, double, 2 * (size_t)nv);
    double *z = NULL;
    infl_mesh old;
    memset(&old, 0, sizeof old);
    infl__sopt *so = NULL;
    infl_status st = INFL_OK;
    int rounds = opts->shape_opt_rounds > 0 ? opts->shape_opt_rounds : 1;
    double decay = opts->shape_opt_weight_decay > 0 && opts->shape_opt_weight_decay <= 1 ? opts->shape_opt_weight_decay : 1;
    if (!targets || !rest_xy) { st = infl__no_memory(ctx, "shape optimization"); goto done; }
    st = infl_mesh_copy(ctx, sheet, &old);
    if (st == INFL_OK) st = infl__fit_targets_init(ctx, target, target_bvh, &fit);
    if (st != INFL_OK) goto done;
    double weight = fit_weight;
    for (int round = 0; round < rounds; round++, weight *= decay) {
        for (int32_t v = 0; v < nv; v++) {
            double *tp = targets + 3 * (size_t)v;
            if (!(fused && fused[v] != 0)) { tp[0] = tp[1] = tp[2] = NAN; continue; }
            infl__fit_targets_point(&fit, outline && outline[v] != 0, out->sim.top + 3 * (size_t)v, tp);
        }
        if (round > 0 && decay < 1) {
            /* the weaker springs move the equilibrium: solve it before optimizing */
            st = infl__flow_equilibrium(ctx, sheet, opts, out, weight, targets, 0, 1);
            if (st != INFL_OK) goto done;
        }
        infl__sopt_params p;
        memset(&p, 0, sizeof p);
        p.young_mpa = opts->young_mpa;
        p.thickness_mm = opts->thickness_mm;
        p.pressure_kpa = out->pressure_kpa;
        p.fit_weight = weight;
        p.design_scale = 0.05 * h;   /* a unit step moves a fusing curve by h/20 */
        p.mu_collapse = h * h;
        p.mu_smooth = 0.01 * h * h;
        /* the equilibria of the line search stop early: near equilibrium the tension-field
           states chatter and Newton creeps (relative gradients 1e-4..1e-3 for tens of steps);
           the final design's equilibrium below is solved to the full tolerance. At 1e-4 the
           objective's noise stopped L-BFGS-B after 2 iterations in the weak-spring rounds
           (saddle, 60 iterations); 1e-5 within 40 steps lets them run */
        p.newton_max_iter = 40;
        p.newton_tolerance = fmax(opts->sim.tolerance, 1e-5);
        st = infl__sopt_create(ctx, sheet, &p, out->sim.top, out->sim.bottom, targets, &so);
        if (st != INFL_OK) goto done;
        int32_t n = infl__sopt_num_variables(so);
        infl__free(ctx, z);
        z = INFL__NEW(ctx, double, (size_t)n);
        if (!z) { st = infl__no_memory(ctx, "shape optimization"); goto done; }
        infl__sopt_initial(so, z);
        infl_lbfgsb_opts lo;
        infl_lbfgsb_defaults(&lo);
        lo.max_iter = (opts->shape_opt_iterations + rounds - 1) / rounds;
        lo.pgtol = 0;
        lo.factr = 1e5;
        infl_lbfgsb_result lr;
        infl__flow_so_user user = { so };
        st = infl_lbfgsb(ctx, n, z, NULL, NULL, infl__flow_so_fn, &user, &lo, &lr);
        if (st != INFL_OK) goto done;
        out->shape_opt_iterations += lr.iterations;
        {
            int ev, fails, newton;
            infl__sopt_stats(so, &ev, &fails, &newton);
            out->shape_opt_evaluations += ev;
            out->shape_opt_newton_iterations += newton;
            out->shape_opt_unconverged += fails;
#ifdef INFL__DESIGN_TRACE
            fprintf(stderr, "round %d weight %.3e: J %.6e after %d iterations, %d evaluations (%d unconverged, %d Newton), stop %d\n",
                    round, weight, lr.f, lr.iterations, lr.evaluations, fails, newton, lr.stop_reason);
#endif
        }
        /* the best design: rest mesh, its equilibrium */
        st = infl__sopt_best(so, z, rest_xy, out->sim.top, out->sim.bottom);
        if (st != INFL_OK) goto done;
        for (int32_t v = 0; v < nv; v++) {
            sheet->vertices[3 * (size_t)v] = rest_xy[2 * (size_t)v];
            sheet->vertices[3 * (size_t)v + 1] = rest_xy[2 * (size_t)v + 1];
        }
        infl__sopt_free(so);
        so = NULL;
    }
    /* equilibrium of the final design: warm start, no evaluation cap */
    st = infl__flow_equilibrium(ctx, sheet, opts, out, weight / decay /* the last round's */, targets, 0, 1);
    if (st != INFL_OK) goto done;
    st = infl__curves_follow(ctx, &old, fused, rest_xy, out->mesh_max_edge_mm,
                             fmax(2 * out->mesh_merge_tol_mm, 1e-6), &out->curves);
done:
    if (so) infl__sopt_free(so);
    infl_mesh_free(ctx, &old);
    infl__free(ctx, targets);
    infl__fit_targets_free(ctx, &fit);
    infl__free(ctx, rest_xy);
    infl__free(ctx, z);
    return st;
}
