/* homog — the membrane energy of one triangle of one sheet: incompressible
   neo-Hookean psi = k (tr C + 1/det C - 3) relaxed by tension field theory
   (notes §1; DESIGN §7), with k = 1 (nondimensional). Exact gradient and Hessian;
   the Hessian carries the reference code's eps = 1e-8 regularization in the slack
   and wrinkled directions (energy and gradient do not). */
#include "homog.h"
#include <math.h>

#define INFL__HM_EPS 1e-8

typedef struct infl__hm_state {
    int state;            /* 0 slack, 1 wrinkled, 2 taut */
    double c[4];          /* C, full 2x2 row-major */
    double l1, l2;        /* eigenvalues, l1 >= l2 */
    double q1[2], q2[2];  /* eigenvectors */
    double det;
} infl__hm_state;

static void infl__hm_classify(const double c3[3], infl__hm_state *st) {
    double a = c3[0], b = c3[1], c = c3[2];
    double tr = a + c, d = sqrt((a - c) * (a - c) + 4.0 * b * b);
    double v1x = a - c + d, v1y = 2.0 * b, w1x = 2.0 * b, w1y = c - a + d, n;
    st->c[0] = a; st->c[1] = b; st->c[2] = b; st->c[3] = c;
    st->l1 = 0.5 * (tr + d);
    st->l2 = 0.5 * (tr - d);
    st->det = a * c - b * b;
    if (v1x * v1x + v1y * v1y < w1x * w1x + w1y * w1y) { v1x = w1x; v1y = w1y; }
    n = sqrt(v1x * v1x + v1y * v1y);
    if (n > 0) { st->q1[0] = v1x / n; st->q1[1] = v1y / n; }
    else { st->q1[0] = 1.0; st->q1[1] = 0.0; }
    st->q2[0] = -st->q1[1];
    st->q2[1] = st->q1[0];
    if (st->l1 < 1.0) st->state = 0;
    else if (st->l2 < 1.0 / sqrt(st->l1)) st->state = 1;
    else st->state = 2;
}

static double infl__hm_energy(const infl__hm_state *st, double s[4] /* dpsi/dC, may be NULL */) {
    if (st->state == 0) {
        if (s) s[0] = s[1] = s[2] = s[3] = 0.0;
        return 0.0;
    }
    if (st->state == 1) {
        double r = 1.0 / sqrt(st->l1);
        if (s) {
            double f = 1.0 - r * r * r;
            s[0] = f * st->q1[0] * st->q1[0];
            s[1] = s[2] = f * st->q1[0] * st->q1[1];
            s[3] = f * st->q1[1] * st->q1[1];
        }
        return st->l1 + 2.0 * r - 3.0;
    }
    if (s) {
        double i2 = 1.0 / (st->det * st->det);
        s[0] = 1.0 - st->c[3] * i2;
        s[1] = s[2] = st->c[1] * i2;
        s[3] = 1.0 - st->c[0] * i2;
    }
    return st->c[0] + st->c[3] + 1.0 / st->det - 3.0;
}

/* out = d2psi/dC2 : dc (full 2x2, dc symmetric) */
static void infl__hm_second(const infl__hm_state *st, const double dc[4], double out[4]) {
    int i;
    if (st->state == 0) {
        double tr = dc[0] + dc[3];
        for (i = 0; i < 4; i++) out[i] = INFL__HM_EPS * dc[i];
        out[0] += INFL__HM_EPS * tr;
        out[3] += INFL__HM_EPS * tr;
        return;
    }
    if (st->state == 1) {
        const double *q1 = st->q1, *q2 = st->q2;
        double r = 1.0 / sqrt(st->l1), gap = st->l1 - st->l2;
        double a11 = q1[0] * (dc[0] * q1[0] + dc[1] * q1[1]) + q1[1] * (dc[2] * q1[0] + dc[3] * q1[1]);
        double a12 = q1[0] * (dc[0] * q2[0] + dc[1] * q2[1]) + q1[1] * (dc[2] * q2[0] + dc[3] * q2[1]);
        double a22 = q2[0] * (dc[0] * q2[0] + dc[1] * q2[1]) + q2[1] * (dc[2] * q2[0] + dc[3] * q2[1]);
        double f = 1.0 - r * r * r, g = 1.5 * r * r * r * r * r;
        double cq = gap > 1e-14 ? f * 2.0 * a12 / gap : 0.0;
        int a, b;
        for (a = 0; a < 2; a++)
            for (b = 0; b < 2; b++)
                out[2 * a + b] = cq * 0.5 * (q1[a] * q2[b] + q2[a] * q1[b]) + g * a11 * q1[a] * q1[b] +
                                 INFL__HM_EPS * a22 * q2[a] * q2[b];
        return;
    }
    {
        const double *c = st->c;
        double adj[4] = {c[3], -c[1], -c[2], c[0]};
        double adjd[4] = {dc[3], -dc[1], -dc[2], dc[0]};
        double det = st->det, i2 = 1.0 / (det * det), i3 = i2 / det;
        double contr = adj[0] * dc[0] + adj[1] * dc[1] + adj[2] * dc[2] + adj[3] * dc[3];
        for (i = 0; i < 4; i++) out[i] = 2.0 * i3 * contr * adj[i] - i2 * adjd[i];
    }
}

double infl__homog_psi(const double c[3], double dpsi_dc[3], int *state) {
    infl__hm_state st;
    double s[4], e;
    infl__hm_classify(c, &st);
    e = infl__hm_energy(&st, s);
    if (dpsi_dc) { dpsi_dc[0] = s[0]; dpsi_dc[1] = s[1]; dpsi_dc[2] = s[3]; }
    if (state) *state = st.state;
    return e;
}

double infl__homog_triangle_energy(const double x[9], const double dinv[4], double area, double *grad,
                                   double *hess) {
    return infl__homog_triangle_energy_ex(x, dinv, area, 1, grad, hess);
}

double infl__homog_triangle_energy_ex(const double x[9], const double dinv[4], double area, int tension_field,
                                      double *grad, double *hess) {
    double f[6], c3[3], s[4], p[6], beta[6], e;
    int i, a, k;
    infl__hm_state st;
    /* F = [x1-x0, x2-x0] Dinv (3x2 row-major); beta[k][a] = d lambda_k / dX_a */
    for (i = 0; i < 3; i++) {
        double e1 = x[3 + i] - x[i], e2 = x[6 + i] - x[i];
        f[2 * i] = e1 * dinv[0] + e2 * dinv[2];
        f[2 * i + 1] = e1 * dinv[1] + e2 * dinv[3];
    }
    for (a = 0; a < 2; a++) {
        beta[2 + a] = dinv[a];
        beta[4 + a] = dinv[2 + a];
        beta[a] = -dinv[a] - dinv[2 + a];
    }
    c3[0] = f[0] * f[0] + f[2] * f[2] + f[4] * f[4];
    c3[1] = f[0] * f[1] + f[2] * f[3] + f[4] * f[5];
    c3[2] = f[1] * f[1] + f[3] * f[3] + f[5] * f[5];
    infl__hm_classify(c3, &st);
    if (!tension_field) {
        st.state = 2; /* plain neo-Hookean: compression resisted */
        if (!(st.det > 0)) return NAN;
    }
    e = area * infl__hm_energy(&st, s);
    if (!grad && !hess) return e;
    /* first Piola P = F (2 dpsi/dC) */
    for (i = 0; i < 3; i++)
        for (a = 0; a < 2; a++) p[2 * i + a] = 2.0 * (f[2 * i] * s[a] + f[2 * i + 1] * s[2 + a]);
    if (grad)
        for (k = 0; k < 3; k++)
            for (i = 0; i < 3; i++) grad[3 * k + i] = area * (p[2 * i] * beta[2 * k] + p[2 * i + 1] * beta[2 * k + 1]);
    if (hess) {
        double dpdf[36]; /* dpdf[6*(2j+b) + (2i+a)] = dP_ia / dF_jb */
        int jb, l, j;
        for (jb = 0; jb < 6; jb++) {
            double df[6] = {0, 0, 0, 0, 0, 0}, dc[4], ds[4];
            int jj = jb / 2;
            df[jb] = 1.0;
            /* dC = F^T dF + dF^T F */
            dc[0] = 2.0 * f[2 * jj] * df[2 * jj];
            dc[3] = 2.0 * f[2 * jj + 1] * df[2 * jj + 1];
            dc[1] = dc[2] = f[2 * jj] * df[2 * jj + 1] + f[2 * jj + 1] * df[2 * jj];
            infl__hm_second(&st, dc, ds);
            for (i = 0; i < 3; i++)
                for (a = 0; a < 2; a++)
                    dpdf[6 * jb + 2 * i + a] = 2.0 * (df[2 * i] * s[a] + df[2 * i + 1] * s[2 + a]) +
                                               2.0 * (f[2 * i] * ds[a] + f[2 * i + 1] * ds[2 + a]);
        }
        for (k = 0; k < 3; k++)
            for (i = 0; i < 3; i++)
                for (l = 0; l < 3; l++)
                    for (j = 0; j < 3; j++) {
                        double v = 0.0;
                        int b;
                        for (a = 0; a < 2; a++)
                            for (b = 0; b < 2; b++) v += dpdf[6 * (2 * j + b) + 2 * i + a] * beta[2 * k + a] * beta[2 * l + b];
                        hess[9 * (3 * k + i) + 3 * l + j] = area * v;
                    }
    }
    return e;
}
