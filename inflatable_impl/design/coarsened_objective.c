/* design — the coarsened objective and its exact gradient (paper eq. 9–12):
     E_fit  = 1/(2|M|) sum_T A_T [(sigma1 - 1/s1(p_T))^2 + (sigma2 - 1/s2(p_T))^2]      (10)
     E_bend = 1/|M|    sum_T A_T sum_i q_i(p_T) g_i(S_T, V_T)   (scaled dimensionless) (11)
     E_reg  = w_phi/4 sum_(T,U) w_TU |c_T - c_U|^2 + w_s/2 sum_(T,U) w_TU |p_T - p_U|^2 (12)
   with c = (cos 2phi, sin 2phi) and p in units of the usable box. The weights w_TU
   discretize int |grad .|^2 dA: by default the cotangent weights of the intrinsic
   Delaunay triangulation of the barycentric dual mesh (infl__coarse_dual_edges_idt;
   T, U need not be adjacent), optionally |shared edge| / |barycentre distance| over
   adjacent triangles (infl__coarse_dual_edges).
   Near isotropic J the frame c is undefined and its derivative ~ 1/mu blows up, which
   stalls L-BFGS-B (seen on domes with the cosine family, whose stretches cross); so
   the orientation term compares m c with m = mu^2/(mu^2 + eps^2), mu = (sigma1-sigma2)/2
   (our change: the frame of a nearly isotropic stretch is weighted down). */
#include "design.h"
#include "coarsened.h"
#include <math.h>
#include <string.h>

/* m = mu^2/(mu^2 + eps^2) of the orientation term and dm/dmu */
static double infl__coarse_frame_mass(const infl__coarse_problem *pb, const infl__coarse_jterms *jt, double *dm) {
    double mu = 0.5 * (jt->sigma[0] - jt->sigma[1]), e2 = pb->frame_eps * pb->frame_eps, den;
    *dm = 0;
    if (!(e2 > 0)) return 1.0;
    den = mu * mu + e2;
    *dm = 2 * mu * e2 / (den * den);
    return mu * mu / den;
}

double infl__coarse_objective(void *user, const double *x, double *grad) {
    infl__coarse_problem *pb = (infl__coarse_problem *)user;
    const double *uv = pb->optimize_uv ? x : pb->fixed_uv;
    const double *p = pb->optimize_uv ? x + 2 * (size_t)pb->nv : x;
    double *guv = (grad && pb->optimize_uv) ? grad : NULL;
    double *gp = grad ? (pb->optimize_uv ? grad + 2 * (size_t)pb->nv : grad) : NULL;
    double fit = 0, bend = 0, reg_phi = 0, reg_p = 0, inv_area = 1.0 / pb->total_area;
    int32_t t, e;
    int np = pb->np, k;
    size_t nvar = (size_t)np * (size_t)pb->nt + (pb->optimize_uv ? 2 * (size_t)pb->nv : 0);
    if (grad) memset(grad, 0, sizeof(double) * nvar);
    /* pass 1: Jacobian terms of every triangle */
    for (t = 0; t < pb->nt; t++) {
        double j[4];
        infl__design_triangle_jacobian(uv, pb->target->triangles, t, pb->grad_basis + 6 * t, j);
        infl__coarse_jacobian_terms(j, &pb->scratch_terms[t]);
        pb->scratch_dframe[2 * t] = pb->scratch_dframe[2 * t + 1] = 0;
        {
            double vals[9];
            infl_material_model_eval(pb->model, p + (size_t)t * pb->np, vals, NULL, NULL);
            pb->scratch_swap[t] = (uint8_t)(1.0 / vals[0] < 1.0 / vals[1]);
        }
    }
    /* pass 2: orientation and parameter smoothness over dual edges */
    for (e = 0; e < pb->num_dual_edges; e++) {
        int32_t a = pb->dual_edges[2 * e], b = pb->dual_edges[2 * e + 1];
        double w = pb->dual_weight[e];
        const double *fa = pb->scratch_terms[a].frame, *fb = pb->scratch_terms[b].frame;
        double dm, sa = pb->scratch_swap[a] ? -1.0 : 1.0, sb = pb->scratch_swap[b] ? -1.0 : 1.0;
        double ma = infl__coarse_frame_mass(pb, &pb->scratch_terms[a], &dm);
        double mb = infl__coarse_frame_mass(pb, &pb->scratch_terms[b], &dm);
        double d0 = sa * ma * fa[0] - sb * mb * fb[0], d1 = sa * ma * fa[1] - sb * mb * fb[1];
        reg_phi += 0.25 * pb->w_phi * w * (d0 * d0 + d1 * d1);
        pb->scratch_dframe[2 * a] += 0.5 * pb->w_phi * w * d0 * sa;
        pb->scratch_dframe[2 * a + 1] += 0.5 * pb->w_phi * w * d1 * sa;
        pb->scratch_dframe[2 * b] -= 0.5 * pb->w_phi * w * d0 * sb;
        pb->scratch_dframe[2 * b + 1] -= 0.5 * pb->w_phi * w * d1 * sb;
        for (k = 0; k < np; k++) {
            double dp = (p[(size_t)a * np + k] - p[(size_t)b * np + k]) * pb->param_scale[k];
            reg_p += 0.5 * pb->w_s * w * dp * dp;
            if (gp) {
                gp[(size_t)a * np + k] += pb->w_s * w * dp * pb->param_scale[k];
                gp[(size_t)b * np + k] -= pb->w_s * w * dp * pb->param_scale[k];
            }
        }
    }
    /* pass 3: fit and bending per triangle, chained to uv */
    for (t = 0; t < pb->nt; t++) {
        const infl__coarse_jterms *jt = &pb->scratch_terms[t];
        double values[9], vgrad[27], r[2], dr[2][3], q5[5], dq5[5][3], g[5], dg[5][2];
        double dJ[4] = {0, 0, 0, 0}, drot[2] = {0, 0}, a = pb->area[t];
        const double *pt = p + (size_t)t * np;
        int i, c;
        infl_material_model_eval(pb->model, pt, values, vgrad, NULL);
        /* pattern axis 1 goes to the larger singular direction when 1/s1 >= 1/s2, else to
           the smaller one (the cell turned by 90 degrees): sigma1 >= sigma2 fit the larger
           and the smaller reciprocal stretch */
        {
            int swap = 1.0 / values[0] < 1.0 / values[1];
            pb->scratch_swap[t] = (uint8_t)swap;
            for (i = 0; i < 2; i++) {
                int src = swap ? 1 - i : i;
                double sv = values[src];
                r[i] = 1.0 / sv;
                for (k = 0; k < np; k++) dr[i][k] = -vgrad[src * np + k] / (sv * sv);
            }
            /* q0..q4 = (q0, 0, q2, 0, q4) in the frame of sigma1; turned: q0 and q4 trade */
            memset(q5, 0, sizeof q5);
            memset(dq5, 0, sizeof dq5);
            for (k = 0; k < np; k++) {
                dq5[swap ? 4 : 0][k] = vgrad[6 * np + k];
                dq5[2][k] = vgrad[7 * np + k];
                dq5[swap ? 0 : 4][k] = vgrad[8 * np + k];
            }
            q5[swap ? 4 : 0] = values[6];
            q5[2] = values[7];
            q5[swap ? 0 : 4] = values[8];
        }
        for (i = 0; i < 2; i++) {
            double res = jt->sigma[i] - r[i];
            fit += 0.5 * inv_area * a * res * res;
            for (c = 0; c < 4; c++) dJ[c] += inv_area * a * res * jt->d[i][c];
            if (gp)
                for (k = 0; k < np; k++) gp[(size_t)t * np + k] -= inv_area * a * res * dr[i][k];
        }
        if (pb->w_bend > 0) {
            double scale = pb->w_bend * pb->bend_scale * inv_area * a, sum = 0;
            infl__coarse_bend_basis(pb->shape + 4 * t, jt->rot, g, dg);
            for (i = 0; i < 5; i++) {
                sum += q5[i] * g[i];
                drot[0] += scale * q5[i] * dg[i][0];
                drot[1] += scale * q5[i] * dg[i][1];
                if (gp)
                    for (k = 0; k < np; k++) gp[(size_t)t * np + k] += scale * dq5[i][k] * g[i];
            }
            bend += scale * sum;
        }
        if (guv) {
            const int32_t *tri = pb->target->triangles + 3 * t;
            const double *gb = pb->grad_basis + 6 * t;
            double dm, m = infl__coarse_frame_mass(pb, jt, &dm);
            /* scratch_dframe holds dE/d(sign m c) * sign (sign^2 = 1): chain through m and c */
            for (c = 0; c < 4; c++) {
                double dmu = 0.5 * (jt->d[0][c] - jt->d[1][c]);
                dJ[c] += pb->scratch_dframe[2 * t] * (m * jt->d[2][c] + dm * dmu * jt->frame[0]) +
                         pb->scratch_dframe[2 * t + 1] * (m * jt->d[3][c] + dm * dmu * jt->frame[1]) +
                         drot[0] * jt->d[4][c] + drot[1] * jt->d[5][c];
            }
            /* J[row][col] = sum_k uv[tri[k]][row] * gb[3*col + k] */
            for (k = 0; k < 3; k++) {
                guv[2 * (size_t)tri[k]] += dJ[0] * gb[k] + dJ[1] * gb[3 + k];
                guv[2 * (size_t)tri[k] + 1] += dJ[2] * gb[k] + dJ[3] * gb[3 + k];
            }
        }
    }
    pb->last_fit = fit;
    pb->last_bend = bend;
    pb->last_reg = reg_phi + reg_p;
    return fit + bend + reg_phi + reg_p;
}
