/* linalg — small dense matrices (internal): 2x2 and 3x3 determinants and
   inverses, symmetric eigen-decompositions, SVD of 2x2 and 3x2 matrices and the
   first and second derivatives of singular values.

   Conventions: matrices are row-major arrays (a 2x2 M is {m00, m01, m10, m11};
   a 3x2 F is {f00, f01, f10, f11, f20, f21}). Eigen/singular values are sorted
   in decreasing order; vectors are the COLUMNS of the returned matrices. */
#ifndef INFL_SMALL_DENSE_H
#define INFL_SMALL_DENSE_H
#include "../core/core.h"

/* ---- determinants and inverses; the inverse returns 0 when |det| <= tiny*scale */
double infl__sd_det2(const double m[4]);
double infl__sd_det3(const double m[9]);
int infl__sd_inverse2(const double m[4], double inv[4]);
int infl__sd_inverse3(const double m[9], double inv[9]);
/* c = a * b (2x2, 3x3); c may not alias a or b */
void infl__sd_mul2(const double a[4], const double b[4], double c[4]);
void infl__sd_mul3(const double a[9], const double b[9], double c[9]);

/* ---- symmetric 2x2 [[a, b], [b, c]]: lambda[0] >= lambda[1], q = [q0 q1] (columns,
   right-handed rotation). Closed form: lambda = (a+c)/2 +- sqrt(((a-c)/2)^2 + b^2).
   Returns the gap sqrt((a-c)^2 + 4 b^2) = lambda[0] - lambda[1]. */
double infl__sd_sym2_eigen(double a, double b, double c, double lambda[2], double q[4]);

/* ---- symmetric 3x3 (row-major, only symmetric part used): cyclic Jacobi,
   lambda[0] >= lambda[1] >= lambda[2], q orthonormal columns (det +1). */
void infl__sd_sym3_eigen(const double m[9], double lambda[3], double q[9]);

/* ---- SVD of a 2x2 F = U diag(sigma) V^T.
   Unsigned: sigma[0] >= sigma[1] >= 0, U and V orthogonal (det U * det V = sign det F).
   Signed ("rotation-variant"): U and V are rotations (det +1), sigma[0] >= |sigma[1]|,
   sigma[1] < 0 exactly when det F < 0 (the form used for inversion-aware energies). */
void infl__sd_svd2(const double f[4], double u[4], double sigma[2], double v[4]);
void infl__sd_svd2_signed(const double f[4], double u[4], double sigma[2], double v[4]);
/* d sigma_i / d F (row-major 2x2 each): dsigma[4*i + 2*r + c] = U[r][i] V[c][i]. */
void infl__sd_svd2_gradient(const double u[4], const double v[4], double dsigma[8]);
/* Hessians d^2 sigma_i / dF^2 as 4x4 matrices over the row-major entries of F
   (hess[16*i + 4*p + q]). Valid for either SVD form when sigma[0] != +-sigma[1];
   returns 0 (and writes zeros) when sigma[0]^2 - sigma[1]^2 <= 1e-14 * sigma[0]^2. */
int infl__sd_svd2_hessian(const double u[4], const double sigma[2], const double v[4], double hess[32]);

/* ---- SVD of a 3x2 F = U diag(sigma) V^T (thin): U 3x2 row-major with orthonormal
   columns, sigma[0] >= sigma[1] >= 0, V 2x2 rotation. normal = u0 x u1 (unit).
   Computed from the eigen-decomposition of F^T F; for sigma[1] == 0 u1 is
   completed orthogonally. */
void infl__sd_svd32(const double f[6], double u[6], double sigma[2], double v[4], double normal[3]);
/* d sigma_i / dF as 3x2 row-major (dsigma[6*i + 2*r + c] = U[r][i] V[c][i]). */
void infl__sd_svd32_gradient(const double u[6], const double v[4], double dsigma[12]);
/* Hessians d^2 sigma_i / dF^2 (6x6 over the row-major entries, hess[36*i + 6*p + q]).
   Needs sigma[1] > 0 and distinct singular values; returns 0 (zeros written) otherwise. */
int infl__sd_svd32_hessian(const double u[6], const double sigma[2], const double v[4],
                           const double normal[3], double hess[72]);

/* Neumaier compensated summation */
typedef struct infl__sd_ksum { double sum, comp; } infl__sd_ksum;
static inline void infl__sd_ksum_add(infl__sd_ksum *s, double x) {
    double t = s->sum + x;
    if ((s->sum >= 0 ? s->sum : -s->sum) >= (x >= 0 ? x : -x)) s->comp += (s->sum - t) + x;
    else s->comp += (x - t) + s->sum;
    s->sum = t;
}
static inline double infl__sd_ksum_value(const infl__sd_ksum *s) { return s->sum + s->comp; }

#endif
