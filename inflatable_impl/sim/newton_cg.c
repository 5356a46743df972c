/* sim — the Newton direction by preconditioned conjugate gradients.

   The shifted Cholesky of Newton (equilibrium.c) factors H + tau s I with tau large
   enough for the factorization to succeed; its step (H + tau s I)^-1 (-g) covers only
   lambda / (lambda + tau s) of the Newton step along an eigenvector of eigenvalue
   lambda. On the channel sheets the in-plane contraction of the whole sheet is such a
   soft mode (lambda ~ 2e-6 s, tau ~ 1e-5..1e-4 while the compressed outline seam keeps
   the Hessian indefinite): the shifted steps crawl along it for tens of iterations.
   CG on (H + lm s I) d = -g (lm the damping level) preconditioned with the shifted factor
   recovers those modes in a few iterations: the preconditioned spectrum is
   (lambda + lm s) / (lambda + tau s), clustered at 1 except for the few soft modes.
   The same routine solves with a factor of an earlier iterate (factor reuse): then the
   spectrum is that of the Hessian change. CG stops at the first direction of
   non-positive curvature (truncated CG: every iterate before it lowers the quadratic
   model, so it is a descent direction), and at a radius: a multiple of the length of the
   preconditioned step M^-1 b (Steihaug's truncation at the trust-region boundary). Without
   the radius a 20-iteration CG on the 28k channel sheet stepped into the region where the
   potential is unbounded below (inflation beyond the neo-Hookean limit point; energy -> -1e93). */
#include "sim.h"
#include <math.h>
#include <string.h>

static double infl__simcg_dot(const double *a, const double *b, int32_t n) {
    double s = 0;
    for (int32_t i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* y = (H + shift I) x over the free variables (H: symmetric lower storage) */
static void infl__simcg_apply(const infl_sparse *h, double shift, const double *x, double *y) {
    infl_sparse_matvec(h, x, y);
    if (shift != 0)
        for (int32_t i = 0; i < h->num_rows; i++) y[i] += shift * x[i];
}

/* Solve (H + shift I) d = b by PCG from d = 0 with M = chol (a factor of some H' + shift' I).
   Stops when ||r|| <= rtol ||b||, after max_it iterations, or at non-positive curvature.
   work: 4 n doubles. Returns the outcome in *out_iters (iterations done) and *out_status
   (0 converged, 1 iteration limit, 2 non-positive curvature, 3 radius). d is the last iterate
   (on non-positive curvature in the first iteration: the preconditioned residual M^-1 b; at
   the radius: the point where the CG path leaves the ball ||d|| <= radius_factor ||M^-1 b||,
   radius_factor <= 0: no radius). */
infl_status infl__sim_pcg(infl_ctx *ctx, const infl_sparse *h, double shift, const infl_cholesky *chol,
                          const double *b, double rtol, int max_it, double radius_factor, double *d, double *work,
                          int *out_iters, int *out_status, double *out_rel) {
    int32_t n = h->num_rows;
    double *r = work, *z = work + n, *p = work + 2 * (int64_t)n, *q = work + 3 * (int64_t)n;
    memcpy(r, b, sizeof(double) * (size_t)n);
    memset(d, 0, sizeof(double) * (size_t)n);
    double bnorm = sqrt(infl__simcg_dot(b, b, n));
    *out_iters = 0;
    *out_status = 1;
    *out_rel = 1;
    if (!(bnorm > 0)) { *out_status = 0; *out_rel = 0; return INFL_OK; }
    infl_status st = infl_cholesky_solve(ctx, chol, 1, r, z);
    if (st != INFL_OK) return st;
    memcpy(p, z, sizeof(double) * (size_t)n);
    double rz = infl__simcg_dot(r, z, n);
    double radius = radius_factor > 0 ? radius_factor * sqrt(infl__simcg_dot(z, z, n)) : INFINITY;
    for (int k = 0; k < max_it; k++) {
        infl__simcg_apply(h, shift, p, q);
        double pq = infl__simcg_dot(p, q, n);
        if (!(pq > 0) || !(rz > 0)) {
            if (k == 0) memcpy(d, z, sizeof(double) * (size_t)n);
            *out_status = 2;
            return INFL_OK;
        }
        double a = rz / pq;
        if (isfinite(radius)) {
            /* ||d + a p|| > radius: stop on the sphere, d + s p with s in (0, a] */
            double dd = infl__simcg_dot(d, d, n), dp = infl__simcg_dot(d, p, n), pp = infl__simcg_dot(p, p, n);
            if (dd + 2 * a * dp + a * a * pp > radius * radius) {
                double disc = dp * dp + pp * (radius * radius - dd);
                double sp = (-dp + sqrt(fmax(disc, 0))) / pp;
                if (!(sp > 0) || sp > a) sp = a;
                for (int32_t i = 0; i < n; i++) d[i] += sp * p[i];
                *out_iters = k + 1;
                *out_status = 3;
                return INFL_OK;
            }
        }
        for (int32_t i = 0; i < n; i++) {
            d[i] += a * p[i];
            r[i] -= a * q[i];
        }
        *out_iters = k + 1;
        double rel = sqrt(infl__simcg_dot(r, r, n)) / bnorm;
        *out_rel = rel;
        if (rel <= rtol) { *out_status = 0; return INFL_OK; }
        if (k + 1 == max_it) break;
        st = infl_cholesky_solve(ctx, chol, 1, r, z);
        if (st != INFL_OK) return st;
        double rz_new = infl__simcg_dot(r, z, n);
        double beta = rz_new / rz;
        rz = rz_new;
        for (int32_t i = 0; i < n; i++) p[i] = z[i] + beta * p[i];
    }
    return INFL_OK;
}
