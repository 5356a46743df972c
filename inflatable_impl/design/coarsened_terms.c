/* design — per-triangle terms of the coarsened objective (paper eq. 9–12) as
   explicit functions of the flattening Jacobian J (2x2, triangle tangent basis).

   Split J into its similarity and anti-similarity parts,
       a = (J11+J22)/2, b = (J21-J12)/2, c = (J11-J22)/2, d = (J12+J21)/2,
       rho = |(a,b)|, mu = |(c,d)|.
   With J = R(phi) diag(sigma1, sigma2) R(theta)^T (U = R(phi), V = R(theta)):
       sigma1 = rho + mu, sigma2 = rho - mu,
       (cos 2phi, sin 2phi)     = (a c - b d, b c + a d) / (rho mu),
       (cos 2theta, sin 2theta) = (a c + b d, a d - b c) / (rho mu).
   So every quantity of the objective is a rational function of J, singular only
   where mu = 0 (isotropic J: the frame is undefined) or rho = 0.

   Bending integral (eq. 11): in the pattern frame (v1, v2) = columns of V the normal
   curvature is kappa(alpha) = a_S + P cos 2alpha - Q sin 2alpha, with a_S = tr(S)/2,
       P =  P_S cos 2theta + Q_S sin 2theta,  Q = P_S sin 2theta - Q_S cos 2theta,
       P_S = (S11 - S22)/2, Q_S = S12   (S the shape operator in the same basis).
   Expanding k_b(alpha) = sum_i q_i cos^(4-i) sin^i (eq. 8) and kappa^2 in Fourier
   series, int_0^{2pi} kappa^2 k_b dalpha = sum_i q_i g_i with
       g_i = 2 pi C0_i (a_S^2 + (P^2+Q^2)/2) + 2 pi a_S (P C2c_i - Q C2s_i)
             + (pi/2) ((P^2 - Q^2) C4c_i - 2 P Q C4s_i),
   C.._i the Fourier coefficients of cos^(4-i) sin^i (our derivation; checked
   against quadrature in tests/design/test_coarsened.c). */
#include "design.h"
#include "coarsened.h"
#include <math.h>
#include <string.h>

/* Fourier coefficients of cos^(4-i) sin^i: constant, cos2, sin2, cos4, sin4 */
static const double infl__coarse_fourier[5][5] = {
    {0.375, 0.5, 0.0, 0.125, 0.0},    /* c^4 */
    {0.0, 0.0, 0.25, 0.0, 0.125},     /* c^3 s */
    {0.125, 0.0, 0.0, -0.125, 0.0},   /* c^2 s^2 */
    {0.0, 0.0, 0.25, 0.0, -0.125},    /* c s^3 */
    {0.375, -0.5, 0.0, 0.125, 0.0},   /* s^4 */
};

void infl__coarse_jacobian_terms(const double j[4], infl__coarse_jterms *t) {
    /* d(a,b,c,d)/dJ, J row-major (J11, J12, J21, J22) */
    static const double dabcd[4][4] = {{0.5, 0, 0, 0.5}, {0, -0.5, 0.5, 0}, {0.5, 0, 0, -0.5}, {0, 0.5, 0.5, 0}};
    double a = 0.5 * (j[0] + j[3]), b = 0.5 * (j[2] - j[1]), c = 0.5 * (j[0] - j[3]), d = 0.5 * (j[1] + j[2]);
    double rho = sqrt(a * a + b * b), mu = sqrt(c * c + d * d);
    double ah, bh, ch, dh, dah[4] = {0, 0, 0, 0}, dbh[4] = {0, 0, 0, 0}, dch[4] = {0, 0, 0, 0}, ddh[4] = {0, 0, 0, 0};
    double r_abcd[6][4]; /* outputs wrt (a,b,c,d) */
    int k, o;
    memset(t, 0, sizeof *t);
    t->sigma[0] = rho + mu;
    t->sigma[1] = rho - mu;
    t->isotropic = !(mu > 1e-12 * (rho > 0 ? rho : 1));
    if (rho > 0) {
        ah = a / rho;
        bh = b / rho;
        /* d(ah, bh)/d(a, b) */
        dah[0] = b * b / (rho * rho * rho); dah[1] = -a * b / (rho * rho * rho);
        dbh[0] = -a * b / (rho * rho * rho); dbh[1] = a * a / (rho * rho * rho);
    } else {
        ah = 1;
        bh = 0;
    }
    if (!t->isotropic) {
        ch = c / mu;
        dh = d / mu;
        dch[2] = d * d / (mu * mu * mu); dch[3] = -c * d / (mu * mu * mu);
        ddh[2] = -c * d / (mu * mu * mu); ddh[3] = c * c / (mu * mu * mu);
    } else {
        ch = 1;
        dh = 0;
    }
    t->frame[0] = ah * ch - bh * dh;   /* cos 2phi */
    t->frame[1] = bh * ch + ah * dh;   /* sin 2phi */
    t->rot[0] = ah * ch + bh * dh;     /* cos 2theta */
    t->rot[1] = ah * dh - bh * ch;     /* sin 2theta */
    for (k = 0; k < 4; k++) {
        r_abcd[0][k] = (rho > 0 ? (k == 0 ? ah : k == 1 ? bh : 0) : 0) + (!t->isotropic ? (k == 2 ? ch : k == 3 ? dh : 0) : 0);
        r_abcd[1][k] = (rho > 0 ? (k == 0 ? ah : k == 1 ? bh : 0) : 0) - (!t->isotropic ? (k == 2 ? ch : k == 3 ? dh : 0) : 0);
        r_abcd[2][k] = dah[k] * ch + ah * dch[k] - dbh[k] * dh - bh * ddh[k];
        r_abcd[3][k] = dbh[k] * ch + bh * dch[k] + dah[k] * dh + ah * ddh[k];
        r_abcd[4][k] = dah[k] * ch + ah * dch[k] + dbh[k] * dh + bh * ddh[k];
        r_abcd[5][k] = dah[k] * dh + ah * ddh[k] - dbh[k] * ch - bh * dch[k];
    }
    for (o = 0; o < 6; o++)
        for (k = 0; k < 4; k++) {
            double s = 0;
            int m;
            for (m = 0; m < 4; m++) s += r_abcd[o][m] * dabcd[m][k];
            t->d[o][k] = s;
        }
}

void infl__coarse_bend_basis(const double shape[4], const double rot[2], double g[5], double dg_drot[5][2]) {
    double as = 0.5 * (shape[0] + shape[3]), ps = 0.5 * (shape[0] - shape[3]), qs = 0.5 * (shape[1] + shape[2]);
    double P = ps * rot[0] + qs * rot[1], Q = ps * rot[1] - qs * rot[0];
    double dP[2] = {ps, qs}, dQ[2] = {-qs, ps};
    int i, k;
    const double pi = 3.14159265358979323846;
    for (i = 0; i < 5; i++) {
        const double *cf = infl__coarse_fourier[i];
        double gP, gQ;
        g[i] = 2 * pi * cf[0] * (as * as + 0.5 * (P * P + Q * Q)) + 2 * pi * as * (P * cf[1] - Q * cf[2]) +
               0.5 * pi * ((P * P - Q * Q) * cf[3] - 2 * P * Q * cf[4]);
        gP = 2 * pi * cf[0] * P + 2 * pi * as * cf[1] + 0.5 * pi * (2 * P * cf[3] - 2 * Q * cf[4]);
        gQ = 2 * pi * cf[0] * Q - 2 * pi * as * cf[2] + 0.5 * pi * (-2 * Q * cf[3] - 2 * P * cf[4]);
        if (dg_drot)
            for (k = 0; k < 2; k++) dg_drot[i][k] = gP * dP[k] + gQ * dQ[k];
    }
}
