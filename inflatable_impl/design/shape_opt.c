/* design — full-scale shape optimization (paper §8.3; inverse-design-reference §4):
   the design variables are the rest positions X_b of the fused vertices; the other
   rest vertices follow harmonically (L_ii X_i = -L_ib X_b, L the P1 cotangent
   Laplacian of the initial rest mesh). For each design the target-attracted
   equilibrium x*(X) is solved (warm-started from the best design so far) and
     J(X) = 1/(2 L) sum_b l_b |x*_b - P_b|^2              (fit of the fused curves: l_b the
                                                           vertex's share of their rest length L)
          + mu_c / A sum_T A0_T c(det F_T)                 (collapse barrier, F = dX/dX0)
          + mu_s / (2 A) sum_T A0_T |grad (X - X0)|^2      (smoothness of the change)
   with P_b the closest target points (held fixed during one optimization round),
   c(d) = ln^2(d / a) / 2 for d < a, a = 0.5, infinite for d <= 0. The gradient is
   adjoint: H lambda = dJ/dx at x*, dJ/dX = dJ_explicit/dX - lambda^T d(grad_x E)/dX, the
   mixed derivative per membrane element (energy A psi(F), F = sum_a x_a G_a^T) being
     d g_a / d X_{b,c} = -H_ab F e_c + (G_b)_c g_a - (G_a)_c g_b
   (from dF = -F e_c G_b^T, dA = A (G_b)_c, dG_a = -G_b (G_a)_c; H_ab the element
   Hessian block, g the element gradient). L-BFGS-B minimizes J. */
#include "design.h"
#include "../sim/sim.h"
#include <math.h>
#include <string.h>

#define INFL__SOPT_COLLAPSE_A 0.5

struct infl__sopt {
    infl_ctx *ctx;
    infl__sim_sheet sheet;       /* rest positions change with the design */
    infl__sim_energy energy;
    double *rest0;               /* initial rest positions, 2 per vertex */
    double *grad0, *area0;       /* initial rest gradients / areas per triangle */
    int32_t num_design;          /* fused vertices */
    int32_t *design_vertex;      /* design index -> vertex */
    int32_t *interior_index;     /* vertex -> interior (non-fused) index or -1 */
    int32_t num_interior;
    infl_sparse lap_ii;          /* Laplacian on interior vertices */
    infl_cholesky *lap_chol;
    int64_t *lib_ptr;            /* per interior vertex: coupling entries to fused vertices */
    int32_t *lib_vertex;
    double *lib_value;
    double *fit_coef, *fit_target;  /* per reduced vertex (springs of the equilibrium) */
    double *line_coef;           /* per reduced vertex: its share of the fusing curves' rest length (the
                                    objective weighs vertex r by line_coef[r] / line_total) */
    double line_total;
    double sheet_area;
    double design_scale;         /* mm per unit design variable */
    double mu_collapse, mu_smooth;
    double *x_best, *x;          /* equilibrium of the best design so far / the current one */
    double j_best;
    int have_best;
    int newton_max_iter;
    double newton_tol;
    int evaluations, equilibrium_failures, newton_iterations;
    double *work_rest;           /* 2 per vertex */
};

/* Harmonic interpolation: rest positions of all vertices from the fused ones. */
static infl_status infl__sopt_interpolate(infl__sopt *o, const double *xb, double *rest) {
    int32_t nv = o->sheet.num_vertices, ni = o->num_interior;
    /* in displacement form, so that the initial design maps to the initial mesh */
    for (int32_t d = 0; d < o->num_design; d++) {
        rest[2 * o->design_vertex[d]] = xb[2 * d];
        rest[2 * o->design_vertex[d] + 1] = xb[2 * d + 1];
    }
    if (ni == 0) return INFL_OK;
    double *rhs = INFL__NEW(o->ctx, double, 2 * (size_t)ni);
    if (!rhs) return infl__no_memory(o->ctx, "shape optimization");
    for (int32_t i = 0; i < ni; i++)
        for (int64_t k = o->lib_ptr[i]; k < o->lib_ptr[i + 1]; k++)
            for (int c = 0; c < 2; c++) {
                int32_t b = o->lib_vertex[k];
                rhs[c * (int64_t)ni + i] -= o->lib_value[k] * (rest[2 * b + c] - o->rest0[2 * b + c]);
            }
    infl_status st = infl_cholesky_solve(o->ctx, o->lap_chol, 2, rhs, rhs);
    if (st == INFL_OK)
        for (int32_t v = 0; v < nv; v++) {
            int32_t i = o->interior_index[v];
            if (i >= 0) {
                rest[2 * v] = o->rest0[2 * v] + rhs[i];
                rest[2 * v + 1] = o->rest0[2 * v + 1] + rhs[ni + i];
            }
        }
    infl__free(o->ctx, rhs);
    return st;
}

/* Gradient wrt all rest positions -> gradient wrt the fused ones (adjoint of the
   interpolation): g_b - L_bi L_ii^-1 g_i. */
static infl_status infl__sopt_reduce_gradient(infl__sopt *o, const double *g_all, double *g_design) {
    int32_t ni = o->num_interior;
    double *y = ni > 0 ? INFL__NEW(o->ctx, double, 2 * (size_t)ni) : NULL;
    if (ni > 0 && !y) return infl__no_memory(o->ctx, "shape optimization");
    double *g_fused = INFL__NEW(o->ctx, double, 2 * (size_t)o->sheet.num_vertices);
    if (!g_fused) { infl__free(o->ctx, y); return infl__no_memory(o->ctx, "shape optimization"); }
    memcpy(g_fused, g_all, 2 * sizeof(double) * (size_t)o->sheet.num_vertices);
    infl_status st = INFL_OK;
    if (ni > 0) {
        for (int32_t v = 0; v < o->sheet.num_vertices; v++) {
            int32_t i = o->interior_index[v];
            if (i >= 0) {
                y[i] = g_all[2 * v];
                y[ni + i] = g_all[2 * v + 1];
            }
        }
        st = infl_cholesky_solve(o->ctx, o->lap_chol, 2, y, y);
        if (st == INFL_OK)
            for (int32_t i = 0; i < ni; i++)
                for (int64_t k = o->lib_ptr[i]; k < o->lib_ptr[i + 1]; k++)
                    for (int c = 0; c < 2; c++) g_fused[2 * o->lib_vertex[k] + c] -= o->lib_value[k] * y[c * (int64_t)ni + i];
    }
    for (int32_t d = 0; d < o->num_design; d++) {
        g_design[2 * d] = g_fused[2 * o->design_vertex[d]];
        g_design[2 * d + 1] = g_fused[2 * o->design_vertex[d] + 1];
    }
    infl__free(o->ctx, y);
    infl__free(o->ctx, g_fused);
    return st;
}

/* Rest-shape terms: collapse barrier and smoothness, with their gradient wrt every rest
   position (accumulated into g, 2 per vertex). Returns INFINITY on a collapsed triangle. */
static double infl__sopt_rest_terms(const infl__sopt *o, const double *rest, double *g) {
    const infl__sim_sheet *s = &o->sheet;
    double total = 0;
    for (int32_t t = 0; t < s->num_triangles; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        const double *g0 = o->grad0 + 6 * t;
        double a0 = o->area0[t];
        /* F = dX/dX0 = sum_a X_a G0_a^T (2x2), u = X - X0 */
        double f[4] = { 0, 0, 0, 0 }, du[4] = { 0, 0, 0, 0 };
        for (int a = 0; a < 3; a++)
            for (int r = 0; r < 2; r++) {
                double xr = rest[2 * tri[a] + r], ur = xr - o->rest0[2 * tri[a] + r];
                f[2 * r] += xr * g0[a];
                f[2 * r + 1] += xr * g0[3 + a];
                du[2 * r] += ur * g0[a];
                du[2 * r + 1] += ur * g0[3 + a];
            }
        double det = f[0] * f[3] - f[1] * f[2];
        if (!(det > 0)) return INFINITY;
        double wc = o->mu_collapse * a0 / o->sheet_area, ws = o->mu_smooth * a0 / o->sheet_area;
        double ddet = 0;
        if (det < INFL__SOPT_COLLAPSE_A) {
            double l = log(det / INFL__SOPT_COLLAPSE_A);
            total += wc * 0.5 * l * l;
            ddet = wc * l / det;
        }
        total += ws * 0.5 * (du[0] * du[0] + du[1] * du[1] + du[2] * du[2] + du[3] * du[3]);
        if (g) {
            /* d det / dF = cof F = [[f3, -f2], [-f1, f0]];  dF_{r,j} / dX_{a,r} = G0_a[j] */
            double cof[4] = { f[3], -f[2], -f[1], f[0] };
            for (int a = 0; a < 3; a++)
                for (int r = 0; r < 2; r++) {
                    double gj0 = g0[a], gj1 = g0[3 + a];
                    g[2 * tri[a] + r] += ddet * (cof[2 * r] * gj0 + cof[2 * r + 1] * gj1) +
                                         ws * (du[2 * r] * gj0 + du[2 * r + 1] * gj1);
                }
        }
    }
    return total;
}

/* the sheet's rest geometry from rest positions; 0 when a triangle is inverted */
static int infl__sopt_set_rest(infl__sopt *o, const double *rest) {
    infl__sim_sheet *s = &o->sheet;
    memcpy(s->rest, rest, 2 * sizeof(double) * (size_t)s->num_vertices);
    s->total_area = 0;
    for (int32_t t = 0; t < s->num_triangles; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        double area = infl__sim_rest_gradients(rest + 2 * tri[0], rest + 2 * tri[1], rest + 2 * tri[2], s->grad_lambda + 6 * t);
        if (!(area > 0)) return 0;
        s->area[t] = area;
        s->total_area += area;
    }
    return 1;
}

/* fit term of the objective at equilibrium x, and its gradient wrt x (3 per reduced) */
static double infl__sopt_fit(const infl__sopt *o, const double *x, double *gx) {
    const infl__sim_sheet *s = &o->sheet;
    double total = 0;
    if (gx) memset(gx, 0, 3 * sizeof(double) * (size_t)s->num_reduced);
    for (int32_t r = 0; r < s->num_reduced; r++) {
        if (!(o->fit_coef[r] > 0) || !(o->line_coef[r] > 0)) continue;
        double w = o->line_coef[r] / o->line_total;
        for (int c = 0; c < 3; c++) {
            double d = x[3 * (int64_t)r + c] - o->fit_target[3 * (int64_t)r + c];
            total += 0.5 * w * d * d;
            if (gx) gx[3 * (int64_t)r + c] += w * d;
        }
    }
    return total;
}

/* Line-integral weights of the fit (the "line integral of squared distance of
   the inflated fused curves"): every rest edge joining two fused vertices on a triangle
   with air (a zero-width curve, the outline, a hole rim or the rim of a fused region)
   gives half its length to each end; edges inside fused regions give nothing. */
static infl_status infl__sopt_line_weights(infl__sopt *o, const infl_mesh *rest) {
    const infl__sim_sheet *s = &o->sheet;
    infl__design_topology topo;
    infl_status st = infl__design_topology_build(o->ctx, rest, &topo);
    if (st != INFL_OK) return st;
    for (int32_t e = 0; e < topo.num_edges; e++) {
        int32_t a = topo.edge_vertices[2 * e], b = topo.edge_vertices[2 * e + 1];
        int32_t h0 = topo.edge_halfedge[2 * e], h1 = topo.edge_halfedge[2 * e + 1];
        if (!s->fused[a] || !s->fused[b]) continue;
        if (!((h0 >= 0 && !s->wall[h0 / 3]) || (h1 >= 0 && !s->wall[h1 / 3]))) continue;
        double half = 0.5 * hypot(s->rest[2 * a] - s->rest[2 * b], s->rest[2 * a + 1] - s->rest[2 * b + 1]);
        o->line_coef[s->reduced[0][a]] += half;
        o->line_coef[s->reduced[0][b]] += half;
    }
    infl__design_topology_free(o->ctx, &topo);
    o->line_total = 0;
    for (int32_t r = 0; r < s->num_reduced; r++)
        if (o->fit_coef[r] > 0) o->line_total += o->line_coef[r];
    return INFL_OK;
}

/* lambda^T d(grad_x E_membrane)/dX, accumulated with a minus sign into g (2 per vertex) */
static void infl__sopt_mixed_term(const infl__sopt *o, const double *x, const double *lambda, double *g) {
    const infl__sim_sheet *s = &o->sheet;
    const infl__sim_params *par = &o->energy.params;
    for (int64_t el = 0; el < 2 * (int64_t)s->num_triangles; el++) {
        int64_t t = el >> 1;
        int sheet = (int)(el & 1);
        const int32_t *tri = s->triangles + 3 * t;
        double xl[9], lam[9], ge[9], he[81];
        int any = 0;
        for (int a = 0; a < 3; a++) {
            int64_t r = s->reduced[sheet][tri[a]];
            for (int c = 0; c < 3; c++) {
                xl[3 * a + c] = x[3 * r + c];
                lam[3 * a + c] = lambda[3 * r + c];
                any |= lam[3 * a + c] != 0;
            }
        }
        if (!any) continue;
        int state;
        double strain;
        int relaxed = par->tension_field && (par->wall_tension_field || !s->wall[t]);
        const double *G = s->grad_lambda + 6 * t;
        (void)infl__sim_membrane_triangle(xl, G, s->area[t], par->k, 0.0, relaxed, ge, he, &state, &strain);
        for (int c = 0; c < 2; c++) {
            double fc[3] = { 0, 0, 0 }; /* column c of F */
            for (int d = 0; d < 3; d++)
                for (int i = 0; i < 3; i++) fc[i] += xl[3 * d + i] * G[3 * c + d];
            for (int b = 0; b < 3; b++) {
                double val = 0, gbc = G[3 * c + b];
                for (int a = 0; a < 3; a++) {
                    double gac = G[3 * c + a];
                    for (int i = 0; i < 3; i++) {
                        double hf = 0;
                        for (int j = 0; j < 3; j++) hf += he[(3 * a + i) * 9 + 3 * b + j] * fc[j];
                        val += lam[3 * a + i] * (-hf + gbc * ge[3 * a + i] - gac * ge[3 * b + i]);
                    }
                }
                g[2 * tri[b] + c] -= val;
            }
        }
    }
}

/* J and dJ/d(design) at scaled design variables z (X_b = z * design_scale). */
double infl__sopt_evaluate(infl__sopt *o, const double *z, double *grad) {
    infl_ctx *ctx = o->ctx;
    const infl__sim_sheet *s = &o->sheet;
    int32_t nv = s->num_vertices;
    int64_t nvar = 3 * (int64_t)s->num_reduced;
    double *xb = INFL__NEW(ctx, double, 2 * (size_t)o->num_design);
    double *g_all = INFL__NEW(ctx, double, 2 * (size_t)nv);
    double *gx = INFL__NEW(ctx, double, (size_t)nvar);
    double *lam = INFL__NEW(ctx, double, (size_t)(o->energy.num_free > 0 ? o->energy.num_free : 1));
    double *lam_full = INFL__NEW(ctx, double, (size_t)nvar);
    double j = INFINITY;
    o->evaluations++;
    if (!xb || !g_all || !gx || !lam || !lam_full) goto done;
    for (int32_t d = 0; d < 2 * o->num_design; d++) xb[d] = z[d] * o->design_scale;
    if (infl__sopt_interpolate(o, xb, o->work_rest) != INFL_OK) goto done;
    double rest_terms = infl__sopt_rest_terms(o, o->work_rest, g_all);
    if (!isfinite(rest_terms)) goto done; /* collapse: the line search backtracks */
    if (o->have_best && rest_terms > 1.0001 * o->j_best) goto done; /* bail out early: cannot improve */
    if (!infl__sopt_set_rest(o, o->work_rest)) goto done;
    /* equilibrium of this design, from the best one's */
    memcpy(o->x, o->x_best, sizeof(double) * (size_t)nvar);
    infl__sim_newton_opts nopts = { o->newton_max_iter, o->newton_tol, 0, 1, 0 };
#ifdef INFL__SIM_TRACE
    nopts.verbose = 1;
#endif
    infl__sim_newton_stats stats;
    if (infl__sim_newton(&o->energy, o->x, &nopts, &stats) != INFL_OK) goto done;
    if (!stats.converged) o->equilibrium_failures++;
    o->newton_iterations += stats.iterations;
    j = rest_terms + infl__sopt_fit(o, o->x, gx);
    if (o->have_best && !(j < o->j_best) && !grad) goto done;
    if (grad) {
        /* adjoint: H lambda = dJ/dx on the free variables */
        if (infl__sim_energy_hessian(&o->energy, o->x) != INFL_OK) { j = INFINITY; goto done; }
        /* the Newton solves' analysis of this pattern (kept with the energy; made here when
           Newton converged without a factorization) */
        if (!o->energy.chol && infl_cholesky_analyze(ctx, &o->energy.hessian, NULL, &o->energy.chol) != INFL_OK) {
            j = INFINITY;
            goto done;
        }
        infl_cholesky *hess_chol = o->energy.chol;
        double shift = 0, dmean = 0;
        int32_t nf = o->energy.num_free;
        for (int32_t c = 0; c < nf; c++) dmean += fabs(o->energy.hessian.values[o->energy.hessian.col_ptr[c]]) / nf;
        for (;;) {
            infl_status fs = infl_cholesky_factor(ctx, hess_chol, &o->energy.hessian, shift * dmean);
            if (fs == INFL_OK) break;
            if (fs != INFL_ERR_NOT_POSITIVE_DEFINITE || shift > 1) { j = INFINITY; goto done; }
            shift = shift > 0 ? 4 * shift : 1e-10;
        }
        for (int64_t i = 0; i < nvar; i++)
            if (o->energy.free_index[i] >= 0) lam[o->energy.free_index[i]] = gx[i];
        if (infl_cholesky_solve(ctx, hess_chol, 1, lam, lam) != INFL_OK) { j = INFINITY; goto done; }
        for (int64_t i = 0; i < nvar; i++) lam_full[i] = o->energy.free_index[i] >= 0 ? lam[o->energy.free_index[i]] : 0;
        infl__sopt_mixed_term(o, o->x, lam_full, g_all);
        if (infl__sopt_reduce_gradient(o, g_all, grad) != INFL_OK) { j = INFINITY; goto done; }
        for (int32_t d = 0; d < 2 * o->num_design; d++) grad[d] *= o->design_scale;
    }
    if (!o->have_best || j < o->j_best) {
        o->j_best = j;
        o->have_best = 1;
        memcpy(o->x_best, o->x, sizeof(double) * (size_t)nvar);
    }
done:
    infl__free(ctx, xb);
    infl__free(ctx, g_all);
    infl__free(ctx, gx);
    infl__free(ctx, lam);
    infl__free(ctx, lam_full);
    if (!isfinite(j) && grad)
        for (int32_t d = 0; d < 2 * o->num_design; d++) grad[d] = 0;
    return j;
}

void infl__sopt_free(infl__sopt *o) {
    if (!o) return;
    infl_ctx *ctx = o->ctx;
    infl__sim_energy_free(&o->energy);
    infl__sim_sheet_free(ctx, &o->sheet);
    infl__free(ctx, o->rest0);
    infl__free(ctx, o->grad0);
    infl__free(ctx, o->area0);
    infl__free(ctx, o->design_vertex);
    infl__free(ctx, o->interior_index);
    infl_sparse_free(ctx, &o->lap_ii);
    if (o->lap_chol) infl_cholesky_free(ctx, o->lap_chol);
    infl__free(ctx, o->lib_ptr);
    infl__free(ctx, o->lib_vertex);
    infl__free(ctx, o->lib_value);
    infl__free(ctx, o->fit_coef);
    infl__free(ctx, o->line_coef);
    infl__free(ctx, o->fit_target);
    infl__free(ctx, o->x_best);
    infl__free(ctx, o->x);
    infl__free(ctx, o->work_rest);
    infl__free(ctx, o);
}

/* cotangent Laplacian split into interior block (factored) and interior-fused coupling */
static infl_status infl__sopt_build_laplacian(infl__sopt *o) {
    infl_ctx *ctx = o->ctx;
    const infl__sim_sheet *s = &o->sheet;
    int32_t nt = s->num_triangles, ni = o->num_interior;
    if (ni == 0) return INFL_OK;
    int64_t cap = 9 * (int64_t)nt;
    int32_t *rows = INFL__NEW(ctx, int32_t, (size_t)cap), *cols = INFL__NEW(ctx, int32_t, (size_t)cap);
    double *vals = INFL__NEW(ctx, double, (size_t)cap);
    int32_t *brow = INFL__NEW(ctx, int32_t, (size_t)cap), *bcol = INFL__NEW(ctx, int32_t, (size_t)cap);
    double *bval = INFL__NEW(ctx, double, (size_t)cap);
    infl_status st = INFL_OK;
    int64_t n = 0, nb = 0;
    if (!rows || !cols || !vals || !brow || !bcol || !bval) { st = infl__no_memory(ctx, "shape optimization"); goto done; }
    for (int32_t t = 0; t < nt; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        const double *g = o->grad0 + 6 * t;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                double v = o->area0[t] * (g[a] * g[b] + g[3 + a] * g[3 + b]); /* stiffness = cotangent weights */
                int32_t ia = o->interior_index[tri[a]], ib = o->interior_index[tri[b]];
                if (ia < 0) continue;
                if (ib >= 0) {
                    if (ia >= ib) { rows[n] = ia; cols[n] = ib; vals[n] = v; n++; }
                } else {
                    brow[nb] = ia; bcol[nb] = tri[b]; bval[nb] = v; nb++;
                }
            }
    }
    st = infl_sparse_from_triplets(ctx, ni, ni, n, rows, cols, vals, 1, &o->lap_ii);
    if (st != INFL_OK) goto done;
    st = infl_cholesky_analyze(ctx, &o->lap_ii, NULL, &o->lap_chol);
    if (st == INFL_OK) st = infl_cholesky_factor(ctx, o->lap_chol, &o->lap_ii, 0);
    if (st != INFL_OK) goto done;
    o->lib_ptr = INFL__NEW(ctx, int64_t, (size_t)ni + 1);
    o->lib_vertex = INFL__NEW(ctx, int32_t, (size_t)(nb > 0 ? nb : 1));
    o->lib_value = INFL__NEW(ctx, double, (size_t)(nb > 0 ? nb : 1));
    if (!o->lib_ptr || !o->lib_vertex || !o->lib_value) { st = infl__no_memory(ctx, "shape optimization"); goto done; }
    for (int64_t k = 0; k < nb; k++) o->lib_ptr[brow[k] + 1]++;
    for (int32_t i = 0; i < ni; i++) o->lib_ptr[i + 1] += o->lib_ptr[i];
    {
        int64_t *cur = INFL__NEW(ctx, int64_t, (size_t)ni);
        if (!cur) { st = infl__no_memory(ctx, "shape optimization"); goto done; }
        memcpy(cur, o->lib_ptr, sizeof(int64_t) * (size_t)ni);
        for (int64_t k = 0; k < nb; k++) {
            int64_t at = cur[brow[k]]++;
            o->lib_vertex[at] = bcol[k];
            o->lib_value[at] = bval[k];
        }
        infl__free(ctx, cur);
    }
done:
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__free(ctx, brow);
    infl__free(ctx, bcol);
    infl__free(ctx, bval);
    return st;
}

infl_status infl__sopt_create(infl_ctx *ctx, const infl_mesh *rest, const infl__sopt_params *p, const double *start_top,
                              const double *start_bottom, const double *targets, infl__sopt **out) {
    *out = NULL;
    infl__sopt *o = INFL__NEW(ctx, infl__sopt, 1);
    if (!o) return infl__no_memory(ctx, "shape optimization");
    memset(o, 0, sizeof *o);
    o->ctx = ctx;
    int found = 0;
    uint8_t *fused = infl__sim_mesh_fused_flags(ctx, rest, &found);
    infl_status st = infl__sim_sheet_create(ctx, rest->num_vertices, rest->vertices, rest->num_triangles, rest->triangles,
                                            fused, &o->sheet);
    infl__free(ctx, fused);
    if (st != INFL_OK) { infl__free(ctx, o); return st; }
    infl__sim_sheet *s = &o->sheet;
    int32_t nv = s->num_vertices, nt = s->num_triangles;
    int64_t nvar = 3 * (int64_t)s->num_reduced;
    o->rest0 = INFL__NEW(ctx, double, 2 * (size_t)nv);
    o->work_rest = INFL__NEW(ctx, double, 2 * (size_t)nv);
    o->grad0 = INFL__NEW(ctx, double, 6 * (size_t)nt);
    o->area0 = INFL__NEW(ctx, double, (size_t)nt);
    o->design_vertex = INFL__NEW(ctx, int32_t, (size_t)nv);
    o->interior_index = INFL__NEW(ctx, int32_t, (size_t)nv);
    o->fit_coef = INFL__NEW(ctx, double, (size_t)s->num_reduced);
    o->line_coef = INFL__NEW(ctx, double, (size_t)s->num_reduced);
    o->fit_target = INFL__NEW(ctx, double, 3 * (size_t)s->num_reduced);
    o->x = INFL__NEW(ctx, double, (size_t)nvar);
    o->x_best = INFL__NEW(ctx, double, (size_t)nvar);
    if (!o->rest0 || !o->work_rest || !o->grad0 || !o->area0 || !o->design_vertex || !o->interior_index || !o->fit_coef || !o->line_coef ||
        !o->fit_target || !o->x || !o->x_best) {
        infl__sopt_free(o);
        return infl__no_memory(ctx, "shape optimization");
    }
    memcpy(o->rest0, s->rest, 2 * sizeof(double) * (size_t)nv);
    memcpy(o->grad0, s->grad_lambda, 6 * sizeof(double) * (size_t)nt);
    memcpy(o->area0, s->area, sizeof(double) * (size_t)nt);
    o->sheet_area = s->total_area;
    for (int32_t v = 0; v < nv; v++) {
        if (s->fused[v]) {
            o->interior_index[v] = -1;
            o->design_vertex[o->num_design++] = v;
        } else {
            o->interior_index[v] = o->num_interior++;
        }
    }
    infl__sim_fit_springs(s, p->fit_weight, targets, o->fit_coef, o->fit_target);
    st = infl__sopt_line_weights(o, rest);
    if (st != INFL_OK) { infl__sopt_free(o); return st; }
    if (!(o->line_total > 0)) {
        infl__sopt_free(o);
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "shape optimization: needs fit_weight > 0 and a finite target point for some fused vertex");
    }
    o->design_scale = p->design_scale;
    o->mu_collapse = p->mu_collapse;
    o->mu_smooth = p->mu_smooth;
    o->newton_max_iter = p->newton_max_iter;
    o->newton_tol = p->newton_tolerance;
    infl__sim_params par;
    infl__sim_params_defaults(&par);
    par.k = p->young_mpa * p->thickness_mm / 6.0;
    par.pressure = p->pressure_kpa * 1e-3;
    st = infl__sim_energy_init(ctx, &o->energy, s, &par, NULL);
    if (st == INFL_OK) st = infl__sopt_build_laplacian(o);
    if (st != INFL_OK) { infl__sopt_free(o); return st; }
    o->energy.fit_coef = o->fit_coef;
    o->energy.fit_target = o->fit_target;
    infl__sim_sheet_gather(s, start_top, start_bottom, o->x_best);
    *out = o;
    return INFL_OK;
}

int32_t infl__sopt_num_variables(const infl__sopt *o) { return 2 * o->num_design; }

/* scaled design variables of the initial design */
void infl__sopt_initial(const infl__sopt *o, double *z) {
    for (int32_t d = 0; d < o->num_design; d++)
        for (int c = 0; c < 2; c++) z[2 * d + c] = o->rest0[2 * o->design_vertex[d] + c] / o->design_scale;
}

/* best design's rest positions (2 per vertex) and equilibrium (3 per vertex per sheet) */
infl_status infl__sopt_best(infl__sopt *o, const double *z, double *rest_xy, double *top, double *bottom) {
    double *xb = INFL__NEW(o->ctx, double, 2 * (size_t)o->num_design);
    if (!xb) return infl__no_memory(o->ctx, "shape optimization");
    for (int32_t d = 0; d < 2 * o->num_design; d++) xb[d] = z[d] * o->design_scale;
    infl_status st = infl__sopt_interpolate(o, xb, rest_xy);
    infl__free(o->ctx, xb);
    if (st == INFL_OK) infl__sim_sheet_scatter(&o->sheet, o->x_best, top, bottom);
    return st;
}

void infl__sopt_stats(const infl__sopt *o, int *evaluations, int *equilibrium_failures, int *newton_iterations) {
    *evaluations = o->evaluations;
    *equilibrium_failures = o->equilibrium_failures;
    *newton_iterations = o->newton_iterations;
}
