/* linalg — small dense matrices (2x2, 3x3): determinants, inverses, symmetric
   eigen-decompositions, SVD of 2x2 / 3x2 and derivatives of singular values. */
#include "small_dense.h"
#include <math.h>

double infl__sd_det2(const double m[4]) { return m[0] * m[3] - m[1] * m[2]; }

double infl__sd_det3(const double m[9]) {
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

int infl__sd_inverse2(const double m[4], double inv[4]) {
    double det = infl__sd_det2(m), scale = 0;
    for (int i = 0; i < 4; i++) scale = fmax(scale, fabs(m[i]));
    if (!(fabs(det) > 1e-300 && fabs(det) > 1e-15 * scale * scale)) return 0;
    double r = 1.0 / det;
    double a = m[0], b = m[1], c = m[2], d = m[3];
    inv[0] = d * r; inv[1] = -b * r; inv[2] = -c * r; inv[3] = a * r;
    return 1;
}

int infl__sd_inverse3(const double m[9], double inv[9]) {
    double c[9], scale = 0;
    c[0] = m[4] * m[8] - m[5] * m[7]; c[1] = m[2] * m[7] - m[1] * m[8]; c[2] = m[1] * m[5] - m[2] * m[4];
    c[3] = m[5] * m[6] - m[3] * m[8]; c[4] = m[0] * m[8] - m[2] * m[6]; c[5] = m[2] * m[3] - m[0] * m[5];
    c[6] = m[3] * m[7] - m[4] * m[6]; c[7] = m[1] * m[6] - m[0] * m[7]; c[8] = m[0] * m[4] - m[1] * m[3];
    double det = m[0] * c[0] + m[1] * c[3] + m[2] * c[6];
    for (int i = 0; i < 9; i++) scale = fmax(scale, fabs(m[i]));
    if (!(fabs(det) > 1e-300 && fabs(det) > 1e-15 * scale * scale * scale)) return 0;
    double r = 1.0 / det;
    for (int i = 0; i < 9; i++) inv[i] = c[i] * r;
    return 1;
}

void infl__sd_mul2(const double a[4], const double b[4], double c[4]) {
    c[0] = a[0] * b[0] + a[1] * b[2]; c[1] = a[0] * b[1] + a[1] * b[3];
    c[2] = a[2] * b[0] + a[3] * b[2]; c[3] = a[2] * b[1] + a[3] * b[3];
}

void infl__sd_mul3(const double a[9], const double b[9], double c[9]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

double infl__sd_sym2_eigen(double a, double b, double c, double lambda[2], double q[4]) {
    double half_diff = 0.5 * (a - c);
    /* sqrt instead of hypot (a hot path of the membrane energy; libm's hypot was 4% of a
       Newton iteration): no overflow below |entries| ~ 1e150 */
    double radius = sqrt(half_diff * half_diff + b * b);
    double mean = 0.5 * (a + c);
    lambda[0] = mean + radius;
    lambda[1] = mean - radius;
    /* q0 is proportional to (a - c + sqrt(d), 2b) or, stabler when a < c, (2b, c - a + sqrt(d)) */
    double x, y;
    if (half_diff >= 0) { x = half_diff + radius; y = b; }
    else { x = b; y = radius - half_diff; }
    double len = sqrt(x * x + y * y);
    if (len > 0) { x /= len; y /= len; }
    else { x = 1; y = 0; }
    q[0] = x; q[1] = -y;
    q[2] = y; q[3] = x;
    return 2.0 * radius;
}

void infl__sd_sym3_eigen(const double m[9], double lambda[3], double q[9]) {
    double a[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) a[3 * i + j] = 0.5 * (m[3 * i + j] + m[3 * j + i]);
    for (int i = 0; i < 9; i++) q[i] = (i % 4 == 0) ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
        double diag = a[0] * a[0] + a[4] * a[4] + a[8] * a[8];
        if (off <= 1e-34 * diag || off == 0) break;
        for (int p = 0; p < 2; p++)
            for (int r = p + 1; r < 3; r++) {
                double apr = a[3 * p + r];
                if (apr == 0) continue;
                double theta = (a[3 * r + r] - a[3 * p + p]) / (2 * apr);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                double cs = 1 / sqrt(t * t + 1), sn = t * cs;
                /* A <- J^T A J with J the rotation in the (p, r) plane */
                for (int k = 0; k < 3; k++) {
                    double akp = a[3 * k + p], akr = a[3 * k + r];
                    a[3 * k + p] = cs * akp - sn * akr;
                    a[3 * k + r] = sn * akp + cs * akr;
                }
                for (int k = 0; k < 3; k++) {
                    double apk = a[3 * p + k], ark = a[3 * r + k];
                    a[3 * p + k] = cs * apk - sn * ark;
                    a[3 * r + k] = sn * apk + cs * ark;
                }
                for (int k = 0; k < 3; k++) {
                    double qkp = q[3 * k + p], qkr = q[3 * k + r];
                    q[3 * k + p] = cs * qkp - sn * qkr;
                    q[3 * k + r] = sn * qkp + cs * qkr;
                }
            }
    }
    double val[3] = { a[0], a[4], a[8] };
    int order[3] = { 0, 1, 2 };
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (val[order[j]] > val[order[i]]) { int t = order[i]; order[i] = order[j]; order[j] = t; }
    double qs[9];
    for (int j = 0; j < 3; j++) {
        lambda[j] = val[order[j]];
        for (int k = 0; k < 3; k++) qs[3 * k + j] = q[3 * k + order[j]];
    }
    if (infl__sd_det3(qs) < 0)
        for (int k = 0; k < 3; k++) qs[3 * k + 2] = -qs[3 * k + 2];
    for (int i = 0; i < 9; i++) q[i] = qs[i];
}

/* Closed-form 2x2 SVD with rotations: F = R(phi) diag(sx, sy) R(theta)^T. */
void infl__sd_svd2_signed(const double f[4], double u[4], double sigma[2], double v[4]) {
    double e = 0.5 * (f[0] + f[3]), fq = 0.5 * (f[0] - f[3]);
    double g = 0.5 * (f[2] + f[1]), h = 0.5 * (f[2] - f[1]);
    double qn = hypot(e, h), rn = hypot(fq, g);
    double a1 = atan2(g, fq), a2 = atan2(h, e);
    double phi = 0.5 * (a2 + a1), theta = 0.5 * (a2 - a1);
    sigma[0] = qn + rn;
    sigma[1] = qn - rn;
    double cp = cos(phi), sp = sin(phi), ct = cos(theta), st = sin(theta);
    u[0] = cp; u[1] = -sp; u[2] = sp; u[3] = cp;
    /* F = U S W with W = R(theta)-like [[ct, -st], [st, ct]]; V = W^T */
    v[0] = ct; v[1] = st; v[2] = -st; v[3] = ct;
}

void infl__sd_svd2(const double f[4], double u[4], double sigma[2], double v[4]) {
    infl__sd_svd2_signed(f, u, sigma, v);
    if (sigma[1] < 0) {
        sigma[1] = -sigma[1];
        u[1] = -u[1];
        u[3] = -u[3];
    }
}

void infl__sd_svd2_gradient(const double u[4], const double v[4], double dsigma[8]) {
    for (int i = 0; i < 2; i++)
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++) dsigma[4 * i + 2 * r + c] = u[2 * r + i] * v[2 * c + i];
}

/* d^2 sigma_0 = (s0 (a^2 + b^2) + 2 s1 a b) / (s0^2 - s1^2),
   d^2 sigma_1 = -(s1 (a^2 + b^2) + 2 s0 a b) / (s0^2 - s1^2),
   a = u0 . dF v1, b = u1 . dF v0 (rows of dF: m, columns: n). */
static int infl__sd_svd_pair_hessian(int rows, const double *u, const double sigma[2], const double v[4],
                                     double *hess) {
    int n = 2 * rows;
    double s0 = sigma[0], s1 = sigma[1];
    double gap = s0 * s0 - s1 * s1;
    for (int i = 0; i < 2 * n * n; i++) hess[i] = 0;
    if (!(gap > 1e-14 * s0 * s0) || !(s0 > 0)) return 0;
    double va[6], vb[6];
    for (int r = 0; r < rows; r++)
        for (int c = 0; c < 2; c++) {
            va[2 * r + c] = u[2 * r + 0] * v[2 * c + 1];
            vb[2 * r + c] = u[2 * r + 1] * v[2 * c + 0];
        }
    double inv = 1.0 / gap;
    for (int p = 0; p < n; p++)
        for (int q = 0; q < n; q++) {
            double sq = va[p] * va[q] + vb[p] * vb[q];
            double cross = va[p] * vb[q] + vb[p] * va[q];
            hess[p * n + q] = (s0 * sq + s1 * cross) * inv;
            hess[n * n + p * n + q] = -(s1 * sq + s0 * cross) * inv;
        }
    return 1;
}

int infl__sd_svd2_hessian(const double u[4], const double sigma[2], const double v[4], double hess[32]) {
    return infl__sd_svd_pair_hessian(2, u, sigma, v, hess);
}

void infl__sd_svd32(const double f[6], double u[6], double sigma[2], double v[4], double normal[3]) {
    /* F^T F = V diag(sigma^2) V^T */
    double a = f[0] * f[0] + f[2] * f[2] + f[4] * f[4];
    double b = f[0] * f[1] + f[2] * f[3] + f[4] * f[5];
    double c = f[1] * f[1] + f[3] * f[3] + f[5] * f[5];
    double lam[2];
    infl__sd_sym2_eigen(a, b, c, lam, v);
    sigma[0] = sqrt(fmax(lam[0], 0.0));
    sigma[1] = sqrt(fmax(lam[1], 0.0));
    double col[2][3];
    for (int i = 0; i < 2; i++)
        for (int r = 0; r < 3; r++) col[i][r] = f[2 * r] * v[i] + f[2 * r + 1] * v[2 + i];
    /* u0 = F v0 / s0; u1 from F v1 orthogonalized against u0 (stable for small s1) */
    double n0 = sqrt(col[0][0] * col[0][0] + col[0][1] * col[0][1] + col[0][2] * col[0][2]);
    double u0[3] = { 1, 0, 0 };
    if (n0 > 0) for (int r = 0; r < 3; r++) u0[r] = col[0][r] / n0;
    double d = col[1][0] * u0[0] + col[1][1] * u0[1] + col[1][2] * u0[2];
    double u1[3];
    for (int r = 0; r < 3; r++) u1[r] = col[1][r] - d * u0[r];
    double n1 = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
    if (n1 > 1e-300 && n1 > 1e-12 * n0) {
        for (int r = 0; r < 3; r++) u1[r] /= n1;
    } else {
        /* any unit vector orthogonal to u0 */
        int k = fabs(u0[0]) < 0.6 ? 0 : (fabs(u0[1]) < 0.6 ? 1 : 2);
        double e[3] = { 0, 0, 0 };
        e[k] = 1;
        double dk = u0[k];
        for (int r = 0; r < 3; r++) u1[r] = e[r] - dk * u0[r];
        double nn = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
        for (int r = 0; r < 3; r++) u1[r] /= nn;
    }
    for (int r = 0; r < 3; r++) { u[2 * r] = u0[r]; u[2 * r + 1] = u1[r]; }
    normal[0] = u0[1] * u1[2] - u0[2] * u1[1];
    normal[1] = u0[2] * u1[0] - u0[0] * u1[2];
    normal[2] = u0[0] * u1[1] - u0[1] * u1[0];
}

void infl__sd_svd32_gradient(const double u[6], const double v[4], double dsigma[12]) {
    for (int i = 0; i < 2; i++)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 2; c++) dsigma[6 * i + 2 * r + c] = u[2 * r + i] * v[2 * c + i];
}

/* 3x2: the pair terms of the 2x2 case plus (n . dF v_i)^2 / sigma_i (out-of-plane). */
int infl__sd_svd32_hessian(const double u[6], const double sigma[2], const double v[4],
                           const double normal[3], double hess[72]) {
    if (!infl__sd_svd_pair_hessian(3, u, sigma, v, hess) || !(sigma[1] > 0)) {
        for (int i = 0; i < 72; i++) hess[i] = 0;
        return 0;
    }
    for (int i = 0; i < 2; i++) {
        double w[6];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 2; c++) w[2 * r + c] = normal[r] * v[2 * c + i];
        double inv = 1.0 / sigma[i];
        for (int p = 0; p < 6; p++)
            for (int q = 0; q < 6; q++) hess[36 * i + 6 * p + q] += w[p] * w[q] * inv;
    }
    return 1;
}
