/* homog — stability of a planar equilibrium: the most negative eigenpair of the pinned
   u block (kappa, alpha and S held).

   The planar Newton stage is restricted to states symmetric under the exchange of the
   sheets. Such a state can be a saddle of the full cell problem: the mirrored cosine cell
   at h/25 has a u block eigenvalue of -2.3e-5 mean|diag| in a mode that is antisymmetric
   under the exchange (a common-height corrugation of the wrinkled regions, odd under
   one mirror); the energy falls along it at second order and an unrestricted Newton solve
   from the perturbed state ends in a lower, stable state. The stiffness of the saddle
   (eq. 7) would need a shifted u block, whose inverse depends on the gauge (the pinned
   node, not fixed by the mirrors) and amplifies it by the nearly cancelled eigenvalue:
   odd q of the mirrored cell of -0.06 and -0.36 N mm instead of 0, and q0, q4 off by 10%
   and 30%. See doc/homogenization.md (Known limitations, measurements).

   The mode comes from inverse iteration with the factorization at the smallest positive
   shift (infl__hstiff_factor), which converges to the eigenvalue nearest -shift, the most
   negative one; at a state symmetric under the exchange the two blocks are iterated
   separately (each holds its own modes). */
#include "homog.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Inverse iteration on one symmetric matrix a (lower storage) given its factored a + shift I:
   v <- (a + shift I)^-1 v, normalized; returns the Rayleigh quotient of the final v. */
static infl_status infl__hstab_inverse_iteration(infl_ctx *ctx, infl__homog_cell *c, int which, const infl_sparse *a,
                                                 int32_t n, double *v, double *w, double *rho_out) {
    double rho = INFINITY, prev = INFINITY, nn;
    int32_t i;
    int it;
    uint64_t seed = 0x9E3779B97F4A7C15ull;
    infl_status st;
    for (i = 0; i < n; i++) {
        /* fixed pseudo-random start (xorshift): no global state */
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        v[i] = (double)(seed >> 11) / 9007199254740992.0 - 0.5;
    }
    for (it = 0; it < 80; it++) {
        nn = 0.0;
        for (i = 0; i < n; i++) nn += v[i] * v[i];
        nn = sqrt(nn);
        if (!(nn > 0)) break;
        for (i = 0; i < n; i++) v[i] /= nn;
        infl_sparse_matvec(a, v, w);
        prev = rho;
        rho = 0.0;
        for (i = 0; i < n; i++) rho += v[i] * w[i];
        if (it > 3 && fabs(rho - prev) <= 1e-8 * fabs(rho)) break;
        /* only negative eigenvalues matter: a block whose lowest one is settling above 0 is stable */
        if (it > 3 && rho > 0 && fabs(rho - prev) <= 1e-2 * rho) break;
        if (which < 0) st = infl__homog_chol_solve(ctx, c, 1, v, v);
        else st = infl__homog_reduced_solve(ctx, c, which, 1, v, v);
        if (st) return st;
        if (which < 0)
            for (i = 3 * c->pin_node; i < 3 * c->pin_node + 3; i++) v[i] = 0.0;
    }
    *rho_out = rho;
    if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "homog stability: block %d, %d inverse iterations, rho %g\n", which, it, rho);
    return INFL_OK;
}

infl_status infl__homog_unstable_mode(infl_ctx *ctx, infl__homog_cell *c, const double *x, double *lambda,
                                      double *mode) {
    infl__homog_hess hs;
    int32_t nu3 = 3 * c->nu, i, j;
    double shift = 0.0, scale = 0.0, best = INFINITY, *v = NULL, *w = NULL;
    infl_status st;
    int blk;
    hs.hum = c->hum_buf;
    *lambda = 0.0;
    memset(mode, 0, sizeof(double) * (size_t)nu3);
    infl__homog_cell_energy(c, x, NULL, &hs);
    infl__homog_apply_pin(c, &hs);
    for (j = 0; j < nu3; j++) scale += fabs(c->huu.values[c->huu.col_ptr[j]]);
    scale /= nu3;
    c->stiff_blocks = c->has_reduced && x[nu3 + INFL__HOMOG_KAPPA] == 0.0 && infl__homog_is_symmetric(c, x);
    c->stiff_factor_ready = 0;
    if ((st = infl__hstiff_factor(ctx, c, &shift))) return st;
    c->stiff_factor_ready = 1; /* the bending samples at this state reuse it */
    if (shift == 0.0) return INFL_OK; /* positive definite: stable */
    v = INFL__NEW(ctx, double, nu3);
    w = INFL__NEW(ctx, double, nu3);
    if (!v || !w) { st = infl__no_memory(ctx, "stability"); goto done; }
    if (!c->stiff_blocks) {
        if ((st = infl__hstab_inverse_iteration(ctx, c, -1, &c->huu, nu3, v, w, &best))) goto done;
        memcpy(mode, v, sizeof(double) * (size_t)nu3);
    } else {
        for (blk = 0; blk < 2; blk++) {
            double rho;
            int32_t n = c->reduced[blk].n;
            if ((st = infl__hstab_inverse_iteration(ctx, c, blk, &c->reduced[blk].a, n, v, w, &rho))) goto done;
            if (rho < best) {
                best = rho;
                memset(mode, 0, sizeof(double) * (size_t)nu3);
                infl__homog_reduced_expand_add(c, blk, v, mode);
            }
        }
    }
    {
        double m = 0.0;
        for (i = 0; i < nu3; i++)
            if (fabs(mode[i]) > m) m = fabs(mode[i]);
        if (m > 0)
            for (i = 0; i < nu3; i++) mode[i] /= m;
    }
    *lambda = best / scale;
    if (getenv("INFL_HOMOG_DEBUG"))
        fprintf(stderr, "homog stability: shift %g, lowest eigenvalue %g (relative to mean|diag| %g)\n", shift, *lambda,
                scale);
done:
    infl__free(ctx, v);
    infl__free(ctx, w);
    return st;
}
