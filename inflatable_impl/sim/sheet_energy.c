/* sim — the inflation potential of a sheet (paper eq. (1)):
     E(x) = sum_sheets sum_T A_T psi(C_T) - p V(x) - sum_i f_i . x_i
   with V the enclosed volume (signed tetrahedra of the air triangles of both
   sheets, volume.c) and f the optional weight (per rest area, split evenly
   between the sheets). Elements are (triangle, sheet) pairs evaluated in
   parallel; gradients and Hessian blocks are gathered per vertex / per vertex
   block from fixed source lists (sheet_assembly.c: deterministic, no atomics),
   with compensated sums. */
#include "sim.h"
#include <math.h>
#include <string.h>

void infl__sim_params_defaults(infl__sim_params *p) {
    memset(p, 0, sizeof *p);
    p->k = 300 * 0.075 / 6;
    p->eps = 1e-8;
    p->tension_field = 1;
    p->wall_tension_field = 1;
}

typedef struct infl__sim_elem_job {
    infl__sim_energy *e;
    const double *x;
    int want_grad, want_hess;
} infl__sim_elem_job;

static void infl__sim_elem_range(void *user, int64_t begin, int64_t end, int worker) {
    (void)worker;
    infl__sim_elem_job *job = (infl__sim_elem_job *)user;
    infl__sim_energy *e = job->e;
    const infl__sim_sheet *s = e->sheet;
    const infl__sim_params *par = &e->params;
    double mult = par->mirror ? 2.0 : 1.0; /* mirror: the bottom element equals the top one */
    for (int64_t el = begin; el < end; el++) {
        int64_t t = par->mirror ? el : el >> 1;
        int sheet = par->mirror ? 0 : (int)(el & 1);
        const int32_t *tri = s->triangles + 3 * t;
        double xl[9];
        for (int a = 0; a < 3; a++)
            for (int c = 0; c < 3; c++) xl[3 * a + c] = job->x[3 * (int64_t)s->reduced[sheet][tri[a]] + c];
        double grad[9], hess[81], vgrad[9];
        int state;
        double strain;
        double area = s->area[t];
        int relaxed = par->tension_field && (par->wall_tension_field || !s->wall[t]);
        double energy = infl__sim_membrane_triangle_lower(xl, s->grad_lambda + 6 * t, area, par->k, par->eps,
                                                          relaxed, job->want_grad ? grad : NULL,
                                                          job->want_hess ? hess : NULL, &state, &strain);
        e->elem_state[el] = (int8_t)state;
        e->elem_strain[el] = strain;
        double vol = 0;
        double sign = sheet == 0 ? 1.0 : -1.0;
        int air = !s->wall[t];
        if (air) vol = sign * infl__sim_tet_volume(xl, job->want_grad ? vgrad : NULL, NULL);
        double wscale = area / 6.0; /* A/3 per vertex, half per sheet */
        double gw = wscale * (par->gravity[0] * (xl[0] + xl[3] + xl[6]) + par->gravity[1] * (xl[1] + xl[4] + xl[7]) +
                              par->gravity[2] * (xl[2] + xl[5] + xl[8]));
        e->elem_energy[el] = mult * (energy - par->pressure * vol - gw);
        e->elem_volume[el] = mult * vol;
        if (job->want_grad) {
            double *g = e->elem_grad + 9 * el;
            for (int i = 0; i < 9; i++) {
                g[i] = grad[i] - wscale * par->gravity[i % 3];
                if (air) g[i] -= par->pressure * sign * vgrad[i];
                g[i] *= mult;
            }
        }
        if (job->want_hess) infl__simasm_pack_element(hess, xl, air, par->pressure * sign, mult, e->elem_hess + 45 * el);
    }
}

void infl__sim_energy_free(infl__sim_energy *e) {
    if (!e->ctx) return;
    infl_ctx *ctx = e->ctx;
    infl__free(ctx, e->elem_energy);
    infl__free(ctx, e->elem_volume);
    infl__free(ctx, e->elem_grad);
    infl__free(ctx, e->elem_hess);
    infl__free(ctx, e->elem_state);
    infl__free(ctx, e->elem_strain);
    infl__free(ctx, e->grad_ptr);
    infl__free(ctx, e->grad_src);
    infl__free(ctx, e->free_index);
    infl__free(ctx, e->free_var);
    infl__free(ctx, e->hess_ptr);
    infl__free(ctx, e->hess_src);
    infl__free(ctx, e->hess_out);
    infl__free(ctx, e->hess_orphan);
    infl__free(ctx, e->norm_weight);
    if (e->chol) infl_cholesky_free(ctx, e->chol);
    if (e->have_pattern) infl_sparse_free(ctx, &e->hessian);
    memset(e, 0, sizeof *e);
}

infl_status infl__sim_energy_init(infl_ctx *ctx, infl__sim_energy *e, const infl__sim_sheet *s,
                                  const infl__sim_params *params, const uint8_t *fixed) {
    memset(e, 0, sizeof *e);
    e->ctx = ctx;
    e->sheet = s;
    e->params = *params;
    e->num_elements = (params->mirror ? 1 : 2) * (int64_t)s->num_triangles;
    int64_t ne = e->num_elements, nvar = 3 * (int64_t)s->num_reduced;
    e->elem_energy = INFL__NEW(ctx, double, (size_t)ne);
    e->elem_volume = INFL__NEW(ctx, double, (size_t)ne);
    e->elem_grad = INFL__NEW(ctx, double, 9 * (size_t)ne);
    e->elem_state = INFL__NEW(ctx, int8_t, (size_t)ne);
    e->elem_strain = INFL__NEW(ctx, double, (size_t)ne);
    e->free_index = INFL__NEW(ctx, int32_t, (size_t)nvar);
    if (!e->elem_energy || !e->elem_volume || !e->elem_grad || !e->elem_state || !e->elem_strain || !e->free_index) {
        infl__sim_energy_free(e);
        return infl__no_memory(ctx, "sheet energy");
    }
    infl_status st = infl__simasm_build_gradient(e);
    if (st != INFL_OK) {
        infl__sim_energy_free(e);
        return st;
    }
    int32_t nf = 0;
    for (int64_t i = 0; i < nvar; i++) e->free_index[i] = (fixed && fixed[i]) || (params->mirror && e->grad_ptr[i / 3 + 1] == e->grad_ptr[i / 3]) ? -1 : nf++;
    e->num_free = nf;
    e->free_var = INFL__NEW(ctx, int64_t, (size_t)nf + 1);
    if (!e->free_var) { infl__sim_energy_free(e); return infl__no_memory(ctx, "sheet energy"); }
    for (int64_t i = 0; i < nvar; i++)
        if (e->free_index[i] >= 0) e->free_var[e->free_index[i]] = i;
    if (params->mirror) {
        /* only the top copies carry elements (bottom copies of non-fused vertices have none and
           are fixed above); norm weights: a non-fused top variable stands for itself and its
           mirror image, whose full-model gradients are each half of the doubled one */
        e->norm_weight = INFL__NEW(ctx, double, (size_t)nvar);
        if (!e->norm_weight) { infl__sim_energy_free(e); return infl__no_memory(ctx, "sheet energy"); }
        for (int32_t v = 0; v < s->num_vertices; v++)
            for (int c = 0; c < 3; c++) e->norm_weight[3 * (int64_t)s->reduced[0][v] + c] = s->fused[v] ? 1.0 : 0.5;
    }
    return INFL_OK;
}

static infl_status infl__sim_ensure_hessian(infl__sim_energy *e) {
    if (e->have_pattern) return INFL_OK;
    if (!e->elem_hess) {
        e->elem_hess = INFL__NEW(e->ctx, double, 45 * (size_t)e->num_elements);
        if (!e->elem_hess) return infl__no_memory(e->ctx, "element Hessians");
    }
    return infl__simasm_build_hessian(e);
}

/* sums of the element pass: energy, volume, gathered gradient (grad may be NULL), springs */
static double infl__sim_energy_finish(infl__sim_energy *e, const double *x, double *grad) {
    infl__sd_ksum total = { 0, 0 }, vol = { 0, 0 };
    for (int64_t el = 0; el < e->num_elements; el++) {
        infl__sd_ksum_add(&total, e->elem_energy[el]);
        infl__sd_ksum_add(&vol, e->elem_volume[el]);
    }
    e->volume = infl__sd_ksum_value(&vol);
    if (grad) {
        infl__simasm_gather_gradient(e, grad);
    }
    e->fit_energy = 0;
    if (e->fit_coef) {
        infl__sd_ksum fit = { 0, 0 };
        for (int32_t r = 0; r < e->sheet->num_reduced; r++) {
            double c = e->fit_coef[r];
            if (c == 0) continue;
            const double *xr = x + 3 * (int64_t)r, *pr = e->fit_target + 3 * (int64_t)r;
            double d[3] = { xr[0] - pr[0], xr[1] - pr[1], xr[2] - pr[2] };
            infl__sd_ksum_add(&fit, 0.5 * c * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
            if (grad)
                for (int k = 0; k < 3; k++) grad[3 * (int64_t)r + k] += c * d[k];
        }
        e->fit_energy = infl__sd_ksum_value(&fit);
        infl__sd_ksum_add(&total, e->fit_energy);
    }
    double value = infl__sd_ksum_value(&total);
    return isfinite(value) ? value : INFINITY;
}

#ifdef INFL__SIM_TRACE
double infl__sim_trace_eval_seconds;
long infl__sim_trace_evals;
#endif
double infl__sim_energy_eval(infl__sim_energy *e, const double *x, double *grad) {
#ifdef INFL__SIM_TRACE
    double t0 = infl__seconds();
#endif
    infl__sim_elem_job job = { e, x, grad != NULL, 0 };
    infl__parallel_for(e->ctx, e->num_elements, 512, infl__sim_elem_range, &job);
    double v = infl__sim_energy_finish(e, x, grad);
#ifdef INFL__SIM_TRACE
    infl__sim_trace_eval_seconds += infl__seconds() - t0;
    infl__sim_trace_evals++;
#endif
    return v;
}

static void infl__sim_hessian_gather(infl__sim_energy *e) {
    infl__simasm_gather_hessian(e);
    if (e->fit_coef) /* the springs' Hessian: c_i I on the diagonal (stored first in each column) */
        for (int64_t i = 0; i < 3 * (int64_t)e->sheet->num_reduced; i++) {
            int32_t j = e->free_index[i];
            if (j >= 0) e->hessian.values[e->hessian.col_ptr[j]] += e->fit_coef[i / 3];
        }
}

/* Hessian values (free variables) at x; returns non-OK only on allocation failure */
infl_status infl__sim_energy_hessian(infl__sim_energy *e, const double *x) {
    infl_status st = infl__sim_ensure_hessian(e);
    if (st != INFL_OK) return st;
    infl__sim_elem_job job = { e, x, 1, 1 };
    infl__parallel_for(e->ctx, e->num_elements, 512, infl__sim_elem_range, &job);
    infl__sim_hessian_gather(e);
    return INFL_OK;
}

/* The Hessian, the potential (*value) and its gradient from one element pass (the same
   numbers as infl__sim_energy_eval and infl__sim_energy_hessian) */
infl_status infl__sim_energy_hessian_grad(infl__sim_energy *e, const double *x, double *grad, double *value) {
    infl_status st = infl__sim_energy_hessian(e, x);
    if (st != INFL_OK) return st;
    *value = infl__sim_energy_finish(e, x, grad);
    return INFL_OK;
}

void infl__sim_mirror_bottom(const infl__sim_sheet *s, double *x) {
    for (int32_t v = 0; v < s->num_vertices; v++) {
        if (s->fused[v]) continue;
        const double *a = x + 3 * (int64_t)s->reduced[0][v];
        double *b = x + 3 * (int64_t)s->reduced[1][v];
        b[0] = a[0];
        b[1] = a[1];
        b[2] = -a[2];
    }
}

double infl__sim_volume(const infl__sim_sheet *s, const double *x) {
    infl__sd_ksum vol = { 0, 0 };
    for (int32_t t = 0; t < s->num_triangles; t++) {
        if (s->wall[t]) continue;
        for (int sheet = 0; sheet < 2; sheet++) {
            double xl[9];
            for (int a = 0; a < 3; a++)
                for (int c = 0; c < 3; c++) xl[3 * a + c] = x[3 * (int64_t)s->reduced[sheet][s->triangles[3 * t + a]] + c];
            infl__sd_ksum_add(&vol, (sheet == 0 ? 1.0 : -1.0) * infl__sim_tet_volume(xl, NULL, NULL));
        }
    }
    return infl__sd_ksum_value(&vol);
}
