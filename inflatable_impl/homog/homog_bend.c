/* homog — the bending map of the cell (paper eq. 3-4), in closed form.

   A flat point x = (x, y, h) (h = x3 = u3, the offset from the plane) is wrapped
   onto the cylinder of curvature kappa whose principal curvature direction is
   d = (cos a, sin a) (the paper's convention: a is the curvature direction, the
   axis is d_perp). Integrating the rotation field of eq. (3) along the geodesic
   from c = 0 gives, with t = d . (x, y) and phi = kappa t,
       xhat = (x, y, 0) + D d + Q e_z,
       D = t (sin(phi)/phi - 1) - h sin(phi),   Q = (1 - cos(phi))/kappa + h cos(phi),
   which is eq. (4): the point at height h moves along the rotated normal.
   Written as t E(phi) and t G(phi) with E = sin(phi)/phi - 1, G = (1 - cos phi)/phi,
   both evaluated by their Taylor series for |phi| < 1, so kappa = 0 is regular:
   there xhat = x for every a. */
#include "homog.h"
#include <math.h>

/* f, f', f'' of E(phi) = sin(phi)/phi - 1 (which = 0) and G(phi) = (1 - cos phi)/phi (which = 1) */
static void infl__bend_aux(int which, double phi, double f[3]) {
    if (fabs(phi) < 1.0) {
        double p2 = phi * phi, fact, pw;
        int k;
        f[0] = f[1] = f[2] = 0.0;
        if (which == 0) {
            /* E = sum_{k>=1} (-1)^k phi^(2k) / (2k+1)! */
            fact = 6.0; /* (2k+1)! for k = 1 */
            pw = 1.0;   /* phi^(2k-2) */
            for (k = 1; k <= 11; k++) {
                double sg = (k % 2) ? -1.0 : 1.0, n = 2.0 * k;
                f[0] += sg * pw * p2 / fact;
                f[1] += sg * n * pw * phi / fact;
                f[2] += sg * n * (n - 1.0) * pw / fact;
                pw *= p2;
                fact *= (n + 2.0) * (n + 3.0);
            }
        } else {
            /* G = sum_{k>=1} (-1)^(k+1) phi^(2k-1) / (2k)! */
            fact = 2.0; /* (2k)! for k = 1 */
            pw = 1.0;   /* phi^(2k-2) */
            for (k = 1; k <= 11; k++) {
                double sg = (k % 2) ? 1.0 : -1.0, n = 2.0 * k - 1.0;
                f[0] += sg * pw * phi / fact;
                f[1] += sg * n * pw / fact;
                pw *= p2;
                fact *= (2.0 * k + 1.0) * (2.0 * k + 2.0);
            }
            /* f'' = sum_{k>=2} (-1)^(k+1) (2k-1)(2k-2) phi^(2k-3) / (2k)!, recomputed without the division */
            {
                double s = 0.0, pk = phi, fk = 24.0;
                for (k = 2; k <= 12; k++) {
                    double sg = (k % 2) ? 1.0 : -1.0, n = 2.0 * k - 1.0;
                    s += sg * n * (n - 1.0) * pk / fk;
                    pk *= p2;
                    fk *= (2.0 * k + 1.0) * (2.0 * k + 2.0);
                }
                f[2] = s;
            }
        }
        return;
    }
    {
        double sn = sin(phi), cs = cos(phi), p2 = phi * phi, p3 = p2 * phi;
        if (which == 0) {
            f[0] = sn / phi - 1.0;
            f[1] = (phi * cs - sn) / p2;
            f[2] = (-p2 * sn - 2.0 * phi * cs + 2.0 * sn) / p3;
        } else {
            f[0] = (1.0 - cs) / phi;
            f[1] = (phi * sn - 1.0 + cs) / p2;
            f[2] = (p2 * cs - 2.0 * phi * sn + 2.0 - 2.0 * cs) / p3;
        }
    }
}

/* value, gradient (3) and Hessian (3x3) in w = (t, h, kappa) of t f(kappa t) */
static void infl__bend_tf(int which, double t, double kappa, double *val, double g[3], double hw[9]) {
    double f[3], phi = kappa * t, m;
    infl__bend_aux(which, phi, f);
    m = 2.0 * f[1] + phi * f[2];
    *val = t * f[0];
    g[0] = f[0] + phi * f[1];
    g[1] = 0.0;
    g[2] = t * t * f[1];
    hw[0] = kappa * m; hw[1] = 0.0; hw[2] = t * m;
    hw[3] = 0.0; hw[4] = 0.0; hw[5] = 0.0;
    hw[6] = t * m; hw[7] = 0.0; hw[8] = t * t * t * f[2];
}

void infl__homog_bend(const double v[5], double xhat[3], double *jac, double *hess) {
    double x = v[0], y = v[1], h = v[2], kappa = v[3], alpha = v[4];
    double ca = cos(alpha), sa = sin(alpha);
    double t = ca * x + sa * y, s = -sa * x + ca * y, phi = kappa * t;
    double sp = sin(phi), cp = cos(phi);
    double dv, qv, gd[3], gq[3], hd[9], hq[9];
    double d[3] = {ca, sa, 0.0}, a[3] = {-sa, ca, 0.0};
    int k, i, j;
    infl__bend_tf(0, t, kappa, &dv, gd, hd);
    infl__bend_tf(1, t, kappa, &qv, gq, hq);
    /* D = t E - h sin(phi) */
    dv -= h * sp;
    gd[0] -= h * kappa * cp; gd[1] = -sp; gd[2] -= h * t * cp;
    hd[0] += h * kappa * kappa * sp;
    hd[1] = hd[3] = -kappa * cp;
    hd[2] -= h * (cp - phi * sp); hd[6] = hd[2];
    hd[5] = hd[7] = -t * cp;
    hd[8] += h * t * t * sp;
    /* Q = t G + h cos(phi) */
    qv += h * cp;
    gq[0] -= h * kappa * sp; gq[1] = cp; gq[2] -= h * t * sp;
    hq[0] -= h * kappa * kappa * cp;
    hq[1] = hq[3] = -kappa * sp;
    hq[2] -= h * (sp + phi * cp); hq[6] = hq[2];
    hq[5] = hq[7] = -t * sp;
    hq[8] -= h * t * t * cp;
    xhat[0] = x + dv * d[0];
    xhat[1] = y + dv * d[1];
    xhat[2] = qv;
    if (!jac && !hess) return;
    {
        /* T = d w / d v (3x5) */
        double tm[15] = {ca, sa, 0, 0, s, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0};
        double nd[5], nq[5], h2d[25], h2q[25];
        for (i = 0; i < 5; i++) {
            nd[i] = gd[0] * tm[i] + gd[1] * tm[5 + i] + gd[2] * tm[10 + i];
            nq[i] = gq[0] * tm[i] + gq[1] * tm[5 + i] + gq[2] * tm[10 + i];
        }
        if (jac) {
            for (k = 0; k < 3; k++)
                for (i = 0; i < 5; i++) {
                    double val = d[k] * nd[i] + (k == 2 ? nq[i] : 0.0);
                    if (i == k && k < 2) val += 1.0;
                    if (i == 4) val += dv * a[k];
                    jac[5 * k + i] = val;
                }
        }
        if (!hess) return;
        for (i = 0; i < 5; i++)
            for (j = 0; j < 5; j++) {
                double sd = 0.0, sq = 0.0;
                int p, r;
                for (p = 0; p < 3; p++)
                    for (r = 0; r < 3; r++) {
                        sd += tm[5 * p + i] * hd[3 * p + r] * tm[5 * r + j];
                        sq += tm[5 * p + i] * hq[3 * p + r] * tm[5 * r + j];
                    }
                h2d[5 * i + j] = sd;
                h2q[5 * i + j] = sq;
            }
        /* + D_t * hess(t): (x,alpha) = -sin a, (y,alpha) = cos a, (alpha,alpha) = -t */
        h2d[4] += gd[0] * -sa; h2d[20] += gd[0] * -sa;
        h2d[9] += gd[0] * ca; h2d[21] += gd[0] * ca;
        h2d[24] += gd[0] * -t;
        h2q[4] += gq[0] * -sa; h2q[20] += gq[0] * -sa;
        h2q[9] += gq[0] * ca; h2q[21] += gq[0] * ca;
        h2q[24] += gq[0] * -t;
        for (k = 0; k < 3; k++) {
            double *hk = hess + 25 * k;
            for (i = 0; i < 25; i++) hk[i] = d[k] * h2d[i] + (k == 2 ? h2q[i] : 0.0);
            for (i = 0; i < 5; i++) {
                hk[5 * i + 4] += a[k] * nd[i];
                hk[20 + i] += a[k] * nd[i];
            }
            hk[24] -= dv * d[k];
        }
    }
}
