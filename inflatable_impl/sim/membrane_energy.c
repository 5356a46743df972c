/* sim — incompressible neo-Hookean membrane with tension-field relaxation
   (paper §4; Skouras et al. 2014; homogenization-reference §1):
     psi(C) = k (tr C + 1/det C - 3),  k = E t / 6,
   relaxed with lambda1 >= lambda2 the eigenvalues of C (squared stretches):
     slack    (lambda1 < 1)                 psi = 0
     wrinkled (lambda2 < lambda1^(-1/2))    psi = k (lambda1 + 2 lambda1^(-1/2) - 3)
     taut     (otherwise)                   psi = k (tr C + 1/det C - 3)
   Hessian-only regularization eps*k in the slack and wrinkled states. */
#include "sim.h"
#include <math.h>

void infl__sim_psi_eval(const double c[3], double k, double eps, int tension_field, infl__sim_psi *out) {
    double lam[2], q[4];
    double gap = infl__sd_sym2_eigen(c[0], c[1], c[2], lam, q);
    out->lambda[0] = lam[0];
    out->lambda[1] = lam[1];
    for (int i = 0; i < 4; i++) out->q[i] = q[i];
    out->gap = gap;
    out->k = k;
    out->eps = eps;
    double det = c[0] * c[2] - c[1] * c[1];
    out->det = det;
    int state = INFL_SIM_TAUT;
    if (tension_field) {
        if (lam[0] < 1) state = INFL_SIM_SLACK;
        else if (lam[1] < 1 / sqrt(lam[0])) state = INFL_SIM_WRINKLED;
    }
    out->state = state;
    if (state == INFL_SIM_SLACK) {
        out->psi = 0;
        out->dpsi[0] = out->dpsi[1] = out->dpsi[2] = 0;
    } else if (state == INFL_SIM_WRINKLED) {
        double r = 1 / sqrt(lam[0]);               /* lambda1^(-1/2) */
        out->psi = k * (lam[0] + 2 * r - 3);
        double coef = k * (1 - r * r * r);          /* k (1 - lambda1^(-3/2)) */
        out->dpsi[0] = coef * q[0] * q[0];
        out->dpsi[1] = coef * q[0] * q[2];
        out->dpsi[2] = coef * q[2] * q[2];
    } else {
        if (!(det > 0)) {
            out->psi = INFINITY;
            out->dpsi[0] = out->dpsi[1] = out->dpsi[2] = NAN;
            return;
        }
        out->psi = k * (c[0] + c[2] + 1 / det - 3);
        double inv_det2 = 1 / (det * det);
        /* d psi / dC = k (I - adj(C) / det^2), adj C = [[c22, -c12], [-c12, c11]] */
        out->dpsi[0] = k * (1 - c[2] * inv_det2);
        out->dpsi[1] = k * (c[1] * inv_det2);
        out->dpsi[2] = k * (1 - c[0] * inv_det2);
    }
}

/* d^2 psi / dC^2 : dC, both as symmetric 2x2 (xx, xy, yy) */
void infl__sim_psi_hessian_apply(const infl__sim_psi *p, const double c[3], const double dc[3], double out[3]) {
    double k = p->k;
    if (p->state == INFL_SIM_SLACK) {
        /* eps k (tr(dC) I + dC): eps times the Hessian at C = I */
        double tr = dc[0] + dc[2];
        out[0] = p->eps * k * (tr + dc[0]);
        out[1] = p->eps * k * dc[1];
        out[2] = p->eps * k * (tr + dc[2]);
    } else if (p->state == INFL_SIM_WRINKLED) {
        const double *q = p->q; /* q0 = (q[0], q[2]), q1 = (q[1], q[3]) */
        double q0x = q[0], q0y = q[2], q1x = q[1], q1y = q[3];
        double l1 = p->lambda[0];
        double r = 1 / sqrt(l1);
        double a00 = q0x * (dc[0] * q0x + dc[1] * q0y) + q0y * (dc[1] * q0x + dc[2] * q0y); /* q0.dC q0 */
        double a01 = q0x * (dc[0] * q1x + dc[1] * q1y) + q0y * (dc[1] * q1x + dc[2] * q1y); /* q0.dC q1 */
        double a11 = q1x * (dc[0] * q1x + dc[1] * q1y) + q1y * (dc[1] * q1x + dc[2] * q1y); /* q1.dC q1 */
        double c1 = 1 - r * r * r, c2 = 1.5 * r * r * r * r * r;
        double m = (p->gap > 1e-14) ? 2 * a01 / p->gap : 0;  /* d(q0 q0^T) = m sym(q0 q1^T) */
        out[0] = k * (c1 * m * q0x * q1x + c2 * a00 * q0x * q0x) + p->eps * k * a11 * q1x * q1x;
        out[1] = k * (c1 * m * 0.5 * (q0x * q1y + q1x * q0y) + c2 * a00 * q0x * q0y) + p->eps * k * a11 * q1x * q1y;
        out[2] = k * (c1 * m * q0y * q1y + c2 * a00 * q0y * q0y) + p->eps * k * a11 * q1y * q1y;
    } else {
        /* (2k / det^3)(adj C : dC) adj C - (k / det^2) adj(dC) */
        double det = p->det;
        double adj[3] = { c[2], -c[1], c[0] };
        double contr = adj[0] * dc[0] + 2 * adj[1] * dc[1] + adj[2] * dc[2];
        double f1 = 2 * k / (det * det * det) * contr, f2 = k / (det * det);
        out[0] = f1 * adj[0] - f2 * dc[2];
        out[1] = f1 * adj[1] + f2 * dc[1];
        out[2] = f1 * adj[2] - f2 * dc[0];
    }
}

/* One membrane triangle: energy area * psi(F^T F) with F = X G^T (3x2), and its
   gradient (9, vertex-major xyz) and Hessian (9x9, row-major; NULL to skip; lower:
   only the entries with row >= column, the others are left as they were). */
static inline double infl__sim_membrane_core(const double x[9], const double g[6], double area, double k, double eps,
                                             int tension_field, double grad[9], double *hess, int *state,
                                             double *strain, int lower) {
    double f[6];
    for (int r = 0; r < 3; r++)
        for (int col = 0; col < 2; col++)
            f[2 * r + col] = x[r] * g[3 * col] + x[3 + r] * g[3 * col + 1] + x[6 + r] * g[3 * col + 2];
    double c[3];
    c[0] = f[0] * f[0] + f[2] * f[2] + f[4] * f[4];
    c[1] = f[0] * f[1] + f[2] * f[3] + f[4] * f[5];
    c[2] = f[1] * f[1] + f[3] * f[3] + f[5] * f[5];
    infl__sim_psi p;
    infl__sim_psi_eval(c, k, eps, tension_field, &p);
    if (state) *state = p.state;
    if (strain) *strain = sqrt(fmax(p.lambda[0], 0)) - 1;
    if (grad || hess) {
        /* S = 2 dpsi/dC; P = F S; grad_a = area * P G_a */
        double s[3] = { 2 * p.dpsi[0], 2 * p.dpsi[1], 2 * p.dpsi[2] };
        double pk[6];
        for (int r = 0; r < 3; r++) {
            pk[2 * r] = f[2 * r] * s[0] + f[2 * r + 1] * s[1];
            pk[2 * r + 1] = f[2 * r] * s[1] + f[2 * r + 1] * s[2];
        }
        if (grad)
            for (int a = 0; a < 3; a++)
                for (int r = 0; r < 3; r++) grad[3 * a + r] = area * (pk[2 * r] * g[a] + pk[2 * r + 1] * g[3 + a]);
        if (hess) {
            for (int b = 0; b < 3; b++) {
                double gb0 = g[b], gb1 = g[3 + b];
                /* G_b^T S */
                double gs0 = gb0 * s[0] + gb1 * s[1], gs1 = gb0 * s[1] + gb1 * s[2];
                for (int d = 0; d < 3; d++) {
                    /* dF = e_d G_b^T; dC = F^T dF + dF^T F */
                    double dc[3];
                    dc[0] = 2 * f[2 * d] * gb0;
                    dc[1] = f[2 * d] * gb1 + gb0 * f[2 * d + 1];
                    dc[2] = 2 * f[2 * d + 1] * gb1;
                    double dpsi[3];
                    infl__sim_psi_hessian_apply(&p, c, dc, dpsi);
                    double ds[3] = { 2 * dpsi[0], 2 * dpsi[1], 2 * dpsi[2] };
                    int column = 3 * b + d;
                    for (int r = 0; r < 3; r++) {
                        double dp0 = f[2 * r] * ds[0] + f[2 * r + 1] * ds[1];
                        double dp1 = f[2 * r] * ds[1] + f[2 * r + 1] * ds[2];
                        if (r == d) { dp0 += gs0; dp1 += gs1; }
                        for (int a = lower ? (r >= d ? b : b + 1) : 0; a < 3; a++)
                            hess[(3 * a + r) * 9 + column] = area * (dp0 * g[a] + dp1 * g[3 + a]);
                    }
                }
            }
        }
    }
    return area * p.psi;
}

double infl__sim_membrane_triangle(const double x[9], const double g[6], double area, double k, double eps,
                                   int tension_field, double grad[9], double *hess, int *state, double *strain) {
    return infl__sim_membrane_core(x, g, area, k, eps, tension_field, grad, hess, state, strain, 0);
}

double infl__sim_membrane_triangle_lower(const double x[9], const double g[6], double area, double k, double eps,
                                         int tension_field, double grad[9], double *hess, int *state,
                                         double *strain) {
    return infl__sim_membrane_core(x, g, area, k, eps, tension_field, grad, hess, state, strain, 1);
}

/* Rest-shape data of a planar triangle: area and barycentric gradients G (2x3, row-major).
   Returns the signed area (<= 0 for degenerate or clockwise triangles). */
double infl__sim_rest_gradients(const double p0[2], const double p1[2], const double p2[2], double g[6]) {
    double e1x = p1[0] - p0[0], e1y = p1[1] - p0[1];
    double e2x = p2[0] - p0[0], e2y = p2[1] - p0[1];
    double det = e1x * e2y - e1y * e2x;
    double area = 0.5 * det;
    if (det == 0) { for (int i = 0; i < 6; i++) g[i] = 0; return 0; }
    /* grad lambda_1 = (e2y, -e2x)/det, grad lambda_2 = (-e1y, e1x)/det */
    double l1x = e2y / det, l1y = -e2x / det, l2x = -e1y / det, l2y = e1x / det;
    g[0] = -l1x - l2x; g[1] = l1x; g[2] = l2x;
    g[3] = -l1y - l2y; g[4] = l1y; g[5] = l2y;
    return area;
}
