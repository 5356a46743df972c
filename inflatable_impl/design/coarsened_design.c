/* design — the coarsened design driver (paper §8.1.1): local-global flattening
   against the family's hull, per-triangle initial parameters, L-BFGS-B on the
   parameters with the flattening fixed, then on both, with the regularization
   weights decreased by 10 per continuation stage; then per-vertex fields. */
#include "design.h"
#include "coarsened.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

void infl_coarsened_defaults(infl_coarsened_opts *opts) {
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    opts->bend_weight = 1e-5;
    opts->orientation_weight = 1e-6;
    opts->smoothness_weight = 1e-6;
    opts->continuation_steps = 2;
    opts->max_iterations = 300;
    opts->init_grid = 24;
    opts->dual_weights = 0;
    opts->frame_isotropy = 0.02;
    infl_flatten_defaults(&opts->flatten);
}

void infl_coarsened_result_free(infl_ctx *ctx, infl_coarsened_result *r) {
    if (!ctx || !r) return;
    infl__free(ctx, r->flat_positions);
    infl__free(ctx, r->triangle_params);
    infl__free(ctx, r->triangle_frame_angle);
    infl__free(ctx, r->vertex_params);
    infl__free(ctx, r->vertex_frame_angle);
    memset(r, 0, sizeof *r);
}

typedef struct infl__coarse_edge {
    int32_t a, b, tri;
} infl__coarse_edge;

static int infl__coarse_edge_cmp(const void *x, const void *y) {
    const infl__coarse_edge *e = (const infl__coarse_edge *)x, *f = (const infl__coarse_edge *)y;
    if (e->a != f->a) return e->a < f->a ? -1 : 1;
    if (e->b != f->b) return e->b < f->b ? -1 : 1;
    return e->tri < f->tri ? -1 : e->tri > f->tri;
}

/* Pairs of triangles sharing an edge, weighted |edge| / |barycentre distance|. */
infl_status infl__coarse_dual_edges(infl_ctx *ctx, const infl_mesh *m, int32_t **edges, double **weights,
                                           int32_t *count) {
    int32_t nt = m->num_triangles, t, k, n = 0;
    infl__coarse_edge *all = INFL__NEW(ctx, infl__coarse_edge, 3 * (size_t)nt);
    *edges = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    *weights = INFL__NEW(ctx, double, 3 * (size_t)nt / 2 + 1);
    if (!all || !*edges || !*weights) {
        infl__free(ctx, all);
        return infl__no_memory(ctx, "coarsened design: dual edges");
    }
    for (t = 0; t < nt; t++)
        for (k = 0; k < 3; k++) {
            int32_t i = m->triangles[3 * t + k], j = m->triangles[3 * t + (k + 1) % 3];
            all[3 * t + k].a = i < j ? i : j;
            all[3 * t + k].b = i < j ? j : i;
            all[3 * t + k].tri = t;
        }
    qsort(all, 3 * (size_t)nt, sizeof *all, infl__coarse_edge_cmp);
    for (k = 0; k + 1 < 3 * nt; k++) {
        if (all[k].a == all[k + 1].a && all[k].b == all[k + 1].b) {
            const double *va = m->vertices + 3 * (size_t)all[k].a, *vb = m->vertices + 3 * (size_t)all[k].b;
            double ca[3] = {0, 0, 0}, cb[3] = {0, 0, 0}, len = 0, dist = 0;
            int c, v;
            for (v = 0; v < 3; v++)
                for (c = 0; c < 3; c++) {
                    ca[c] += m->vertices[3 * (size_t)m->triangles[3 * all[k].tri + v] + c] / 3.0;
                    cb[c] += m->vertices[3 * (size_t)m->triangles[3 * all[k + 1].tri + v] + c] / 3.0;
                }
            for (c = 0; c < 3; c++) {
                len += (va[c] - vb[c]) * (va[c] - vb[c]);
                dist += (ca[c] - cb[c]) * (ca[c] - cb[c]);
            }
            (*edges)[2 * n] = all[k].tri;
            (*edges)[2 * n + 1] = all[k + 1].tri;
            (*weights)[n] = dist > 0 ? sqrt(len / dist) : 0;
            n++;
            k++;
        }
    }
    infl__free(ctx, all);
    *count = n;
    return INFL_OK;
}

/* Nearest grid sample of the model (in reciprocal stretches) for each triangle. */
static infl_status infl__coarse_initial_params(infl_ctx *ctx, const infl_material_model *model, int grid,
                                               const double *target_sigma, int32_t nt, double *params) {
    int np = infl_material_model_num_params(model), k;
    double lo[3], hi[3];
    int64_t count = 1, g;
    double *table;
    int32_t t;
    infl_material_model_bounds(model, lo, hi);
    if (grid < 2) grid = 2;
    for (k = 0; k < np; k++) count *= grid;
    table = INFL__NEW(ctx, double, (size_t)count * (2 + (size_t)np));
    if (!table) return infl__no_memory(ctx, "coarsened design: initial parameters");
    for (g = 0; g < count; g++) {
        double *row = table + g * (2 + np), v[9];
        int64_t r = g;
        for (k = 0; k < np; k++) {
            row[2 + k] = lo[k] + (hi[k] - lo[k]) * (double)(r % grid) / (grid - 1);
            r /= grid;
        }
        infl_material_model_eval(model, row + 2, v, NULL, NULL);
        row[0] = fmax(1.0 / v[0], 1.0 / v[1]); /* the larger one fits sigma1 (the cell may be turned) */
        row[1] = fmin(1.0 / v[0], 1.0 / v[1]);
    }
    for (t = 0; t < nt; t++) {
        double t1 = fmax(target_sigma[2 * t], target_sigma[2 * t + 1]);
        double t2 = fmin(target_sigma[2 * t], target_sigma[2 * t + 1]), best = INFINITY;
        int64_t best_g = 0;
        for (g = 0; g < count; g++) {
            const double *row = table + g * (2 + np);
            double d = (row[0] - t1) * (row[0] - t1) + (row[1] - t2) * (row[1] - t2);
            if (d < best) { best = d; best_g = g; }
        }
        for (k = 0; k < np; k++) params[(size_t)t * np + k] = table[best_g * (2 + np) + 2 + k];
    }
    infl__free(ctx, table);
    return INFL_OK;
}

static infl_status infl__coarse_run(infl_ctx *ctx, infl__coarse_problem *pb, double *x, const double *lower,
                                    const double *upper, int max_iter, int *iters, int *evals) {
    infl_lbfgsb_opts lo;
    infl_lbfgsb_result res;
    infl_status st;
    int n = pb->np * pb->nt + (pb->optimize_uv ? 2 * pb->nv : 0);
    infl_lbfgsb_defaults(&lo);
    lo.max_iter = max_iter;
    lo.factr = 1e5;
    lo.pgtol = 1e-9;
    st = infl_lbfgsb(ctx, n, x, lower, upper, infl__coarse_objective, pb, &lo, &res);
    *iters += res.iterations;
    *evals += res.evaluations;
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK; /* the iteration cap of a stage is fine */
    return st;
}

infl_status infl_coarsened_design(infl_ctx *ctx, const infl_mesh *target, const infl_material_model *model,
                                  const infl_coarsened_opts *opts, infl_coarsened_result *out) {
    infl_coarsened_opts defaults;
    infl_target_info info;
    infl_curvature curv;
    infl_flatten_result fr;
    infl_stretch_hull hull;
    infl__coarse_problem pb;
    int32_t *dual = NULL, nt, nv, t, v, stage;
    double *dual_w = NULL, *x = NULL, *lower = NULL, *upper = NULL, lo[3], hi[3], t0 = infl__seconds();
    int np, k;
    infl_status st;
    size_t nx;
    if (!ctx || !target || !model || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    memset(&curv, 0, sizeof curv);
    memset(&fr, 0, sizeof fr);
    memset(&pb, 0, sizeof pb);
    if (!opts) {
        infl_coarsened_defaults(&defaults);
        opts = &defaults;
    }
    st = infl_target_check(ctx, target, &info);
    if (st != INFL_OK) return st;
    nt = target->num_triangles;
    nv = target->num_vertices;
    np = infl_material_model_num_params(model);
    st = infl_curvature_compute(ctx, target, NULL, &curv);
    if (st != INFL_OK) goto done;
    hull.num_points = infl_material_model_hull(model, &hull.points);
    st = infl_flatten(ctx, target, &hull, &opts->flatten, &fr);
    if (st != INFL_OK) goto done;
    out->seconds_flatten = infl__seconds() - t0;
    out->fit_energy_local_global = fr.fit_energy;
    st = infl__progress(ctx, "coarsened", 0.05);
    if (st != INFL_OK) goto done;

    /* the problem */
    pb.target = target;
    pb.nv = nv;
    pb.nt = nt;
    pb.np = np;
    pb.area = fr.frames.area;
    pb.grad_basis = fr.frames.grad_basis;
    pb.shape = curv.triangle_shape_operator;
    pb.model = model;
    for (t = 0; t < nt; t++) pb.total_area += fr.frames.area[t];
    infl_material_model_bounds(model, lo, hi);
    for (k = 0; k < np; k++) pb.param_scale[k] = hi[k] > lo[k] ? 1.0 / (hi[k] - lo[k]) : 1.0;
    {
        double mid[3], vals[9], kappa2 = 0, qref;
        /* q_ref of the box centre makes E_bend dimensionless */
        for (k = 0; k < np; k++) mid[k] = 0.5 * (lo[k] + hi[k]);
        infl_material_model_eval(model, mid, vals, NULL, NULL);
        qref = fmax(fabs(vals[6]), fmax(fabs(vals[7]), fabs(vals[8])));
        for (t = 0; t < nt; t++)
            kappa2 += fr.frames.area[t] * 0.5 *
                      (curv.triangle_k[2 * t] * curv.triangle_k[2 * t] + curv.triangle_k[2 * t + 1] * curv.triangle_k[2 * t + 1]);
        kappa2 /= pb.total_area;
        pb.bend_scale = (qref > 0 && kappa2 > 0) ? 1.0 / (2 * 3.14159265358979323846 * qref * kappa2) : 0;
    }
    st = opts->dual_weights == 1 ? infl__coarse_dual_edges(ctx, target, &dual, &dual_w, &pb.num_dual_edges)
                                 : infl__coarse_dual_edges_idt(ctx, target, &dual, &dual_w, &pb.num_dual_edges);
    if (st != INFL_OK) goto done;
    pb.dual_edges = dual;
    pb.dual_weight = dual_w;
    pb.w_bend = opts->bend_weight;
    pb.frame_eps = opts->frame_isotropy;
    pb.scratch_terms = INFL__NEW(ctx, infl__coarse_jterms, nt);
    pb.scratch_dframe = INFL__NEW(ctx, double, 2 * (size_t)nt);
    pb.scratch_swap = INFL__NEW(ctx, uint8_t, nt);
    nx = 2 * (size_t)nv + (size_t)np * (size_t)nt;
    x = INFL__NEW(ctx, double, nx);
    lower = INFL__NEW(ctx, double, nx);
    upper = INFL__NEW(ctx, double, nx);
    if (!pb.scratch_terms || !pb.scratch_dframe || !pb.scratch_swap || !x || !lower || !upper) {
        st = infl__no_memory(ctx, "coarsened design");
        goto done;
    }
    memcpy(x, fr.flat_positions, sizeof(double) * 2 * (size_t)nv);
    for (v = 0; v < 2 * nv; v++) {
        lower[v] = -INFINITY;
        upper[v] = INFINITY;
    }
    for (t = 0; t < nt; t++)
        for (k = 0; k < np; k++) {
            lower[2 * (size_t)nv + (size_t)t * np + k] = lo[k];
            upper[2 * (size_t)nv + (size_t)t * np + k] = hi[k];
        }
    st = infl__coarse_initial_params(ctx, model, opts->init_grid, fr.frames.target_sigma, nt,
                                     x + 2 * (size_t)nv);
    if (st != INFL_OK) goto done;
    pb.optimize_uv = 1;
    pb.w_phi = pb.w_s = 0;
    infl__coarse_objective(&pb, x, NULL);
    out->fit_energy_initial = pb.last_fit;

    /* stage A: parameters with the flattening fixed; stage B: jointly, with continuation */
    for (stage = opts->continuation_steps; stage >= 0; stage--) {
        double factor = pow(10.0, stage);
        pb.w_phi = opts->orientation_weight * factor;
        pb.w_s = opts->smoothness_weight * factor;
        if (stage == opts->continuation_steps) {
            pb.optimize_uv = 0;
            pb.fixed_uv = x;
            st = infl__coarse_run(ctx, &pb, x + 2 * (size_t)nv, lower + 2 * (size_t)nv, upper + 2 * (size_t)nv,
                                  opts->max_iterations, &out->iterations, &out->evaluations);
            if (st != INFL_OK) goto done;
        }
        pb.optimize_uv = 1;
        st = infl__coarse_run(ctx, &pb, x, lower, upper, opts->max_iterations, &out->iterations, &out->evaluations);
        if (st != INFL_OK) goto done;
        st = infl__progress(ctx, "coarsened", 0.1 + 0.85 * (double)(opts->continuation_steps - stage + 1) /
                                                    (double)(opts->continuation_steps + 1));
        if (st != INFL_OK) goto done;
    }
    pb.optimize_uv = 1;
    infl__coarse_objective(&pb, x, NULL);

    /* results */
    out->num_vertices = nv;
    out->num_triangles = nt;
    out->num_params = np;
    out->flat_positions = INFL__NEW(ctx, double, 2 * (size_t)nv);
    out->triangle_params = INFL__NEW(ctx, double, (size_t)np * nt);
    out->triangle_frame_angle = INFL__NEW(ctx, double, nt);
    out->vertex_params = INFL__NEW(ctx, double, (size_t)np * nv);
    out->vertex_frame_angle = INFL__NEW(ctx, double, nv);
    {
        double *wsum = INFL__NEW(ctx, double, 3 * (size_t)nv);
        if (!out->flat_positions || !out->triangle_params || !out->triangle_frame_angle || !out->vertex_params ||
            !out->vertex_frame_angle || !wsum) {
            infl__free(ctx, wsum);
            st = infl__no_memory(ctx, "coarsened design result");
            goto done;
        }
        memcpy(out->flat_positions, x, sizeof(double) * 2 * (size_t)nv);
        memcpy(out->triangle_params, x + 2 * (size_t)nv, sizeof(double) * (size_t)np * nt);
        for (t = 0; t < nt; t++) {
            const infl__coarse_jterms *jt = &pb.scratch_terms[t];
            double ang = 0.5 * atan2(jt->frame[1], jt->frame[0]), a = fr.frames.area[t];
            if (pb.scratch_swap[t]) ang += 0.5 * 3.14159265358979323846;
            if (ang > 0.5 * 3.14159265358979323846) ang -= 3.14159265358979323846;
            out->triangle_frame_angle[t] = ang;
            for (k = 0; k < 3; k++) {
                int32_t vi = target->triangles[3 * t + k];
                int j;
                wsum[3 * (size_t)vi] += a;
                wsum[3 * (size_t)vi + 1] += a * cos(2 * ang);
                wsum[3 * (size_t)vi + 2] += a * sin(2 * ang);
                for (j = 0; j < np; j++) out->vertex_params[(size_t)vi * np + j] += a * out->triangle_params[(size_t)t * np + j];
            }
        }
        for (v = 0; v < nv; v++) {
            double w = wsum[3 * (size_t)v];
            int j;
            for (j = 0; j < np; j++) out->vertex_params[(size_t)v * np + j] = w > 0 ? out->vertex_params[(size_t)v * np + j] / w : lo[j];
            out->vertex_frame_angle[v] = 0.5 * atan2(wsum[3 * (size_t)v + 2], wsum[3 * (size_t)v + 1]);
        }
        infl__free(ctx, wsum);
    }
    out->fit_energy = pb.last_fit;
    out->bend_energy = pb.last_bend;
    out->reg_energy = pb.last_reg;
    out->fit_error_rms = sqrt(2 * pb.last_fit);
    st = infl_flat_overlap_check(ctx, target, out->flat_positions, &out->overlap);
    out->seconds_optimize = infl__seconds() - t0 - out->seconds_flatten;
    if (st == INFL_OK) st = infl__progress(ctx, "coarsened", 1.0);
done:
    if (st != INFL_OK) infl_coarsened_result_free(ctx, out);
    infl__free(ctx, dual);
    infl__free(ctx, dual_w);
    infl__free(ctx, x);
    infl__free(ctx, lower);
    infl__free(ctx, upper);
    infl__free(ctx, pb.scratch_terms);
    infl__free(ctx, pb.scratch_dframe);
    infl__free(ctx, pb.scratch_swap);
    infl_curvature_free(ctx, &curv);
    infl_flatten_result_free(ctx, &fr);
    return st;
}

infl_status infl_coarsened_flat_mesh(infl_ctx *ctx, const infl_mesh *target, const infl_coarsened_result *r,
                                     infl_mesh *out) {
    int32_t v, nv = r->num_vertices;
    int np = r->num_params;
    if (!ctx || !target || !r || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->vertices = INFL__NEW(ctx, double, 3 * (size_t)nv);
    out->triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)r->num_triangles);
    out->attributes = INFL__NEW(ctx, infl_mesh_attribute, 2);
    if (out->attributes) {
        out->attributes[0].values = INFL__NEW(ctx, double, (size_t)np * nv);
        out->attributes[1].values = INFL__NEW(ctx, double, nv);
    }
    if (!out->vertices || !out->triangles || !out->attributes || !out->attributes[0].values ||
        !out->attributes[1].values) {
        if (out->attributes) {
            infl__free(ctx, out->attributes[0].values);
            infl__free(ctx, out->attributes[1].values);
        }
        infl__free(ctx, out->attributes);
        infl__free(ctx, out->vertices);
        infl__free(ctx, out->triangles);
        memset(out, 0, sizeof *out);
        return infl__no_memory(ctx, "flat mesh");
    }
    out->num_vertices = nv;
    out->num_triangles = r->num_triangles;
    for (v = 0; v < nv; v++) {
        out->vertices[3 * (size_t)v] = r->flat_positions[2 * (size_t)v];
        out->vertices[3 * (size_t)v + 1] = r->flat_positions[2 * (size_t)v + 1];
        out->vertices[3 * (size_t)v + 2] = 0;
    }
    memcpy(out->triangles, target->triangles, sizeof(int32_t) * 3 * (size_t)r->num_triangles);
    out->num_attributes = 2;
    snprintf(out->attributes[0].name, sizeof out->attributes[0].name, "param");
    out->attributes[0].domain = INFL_ATTR_VERTEX;
    out->attributes[0].components = np;
    memcpy(out->attributes[0].values, r->vertex_params, sizeof(double) * (size_t)np * nv);
    snprintf(out->attributes[1].name, sizeof out->attributes[1].name, "frame_angle");
    out->attributes[1].domain = INFL_ATTR_VERTEX;
    out->attributes[1].components = 1;
    memcpy(out->attributes[1].values, r->vertex_frame_angle, sizeof(double) * nv);
    return INFL_OK;
}
