/* homog — stability of a planar equilibrium: the most negative eigenpair of the pinned
   u block (kappa, alpha and S held), and the escape from a saddle to a stable planar
   state nearby (infl__homog_stabilize; the option stable_equilibrium); the mean height
   reparametrization.

   The planar Newton stage is restricted to states symmetric under the exchange of the
   sheets. Such a state can be a saddle of the full cell problem: the mirrored cosine cell
   at h/25 has a u block eigenvalue of -2.3e-5 mean|diag| in a mode that is antisymmetric
   under the exchange (95% relative in-plane sliding of the sheets, 5% common height, in
   wrinkled regions; odd under one mirror); the energy falls along it at second order and an
   unrestricted Newton solve
   from the perturbed state ends in a lower, stable state. The stiffness of the saddle
   (eq. 7) would need a shifted u block, whose inverse depends on the gauge (the pinned
   node, not fixed by the mirrors; homog_stiffness.c now shifts modulo translations) and
   amplifies it by the nearly cancelled eigenvalue: odd q of the mirrored cell of -0.06 and
   -0.36 N mm instead of 0, and q0, q4 9% and 32% below the stable state's. See
   doc/homogenization.md ("The benchmark cosine cell"; bench_homog_symmetry).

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

/* mean height of the inflated sheets (lumped area weights, both sheets) -> 0 (§5.1.3; at kappa = 0
   the reparametrization only shifts u3) */
void infl__homog_center_height(const infl__homog_cell *c, double *x) {
    double num = 0.0, den = 0.0;
    int32_t t, i;
    for (t = 0; t < c->nt; t++)
        for (i = 0; i < 3; i++) {
            int32_t v = c->tris[3 * t + i];
            num += c->tri_area[t] * (x[3 * c->node_of[v] + 2] + x[3 * c->node_of[c->nv + v] + 2]);
            den += 2.0 * c->tri_area[t];
        }
    if (den > 0)
        for (i = 0; i < c->nu; i++) x[3 * i + 2] -= num / den;
}

/* a u block eigenvalue below -1e-7 mean|diag| is taken as an unstable planar equilibrium and an
   escape is tried; above, round-off or a mechanism (straight tubes -2e-10). Small negative
   eigenvalues matter: cosine A = 0.3 at h/16 has -6.3e-7, and its shifted saddle stiffness gave
   k_b down to -0.18 N mm (a spurious buckling restart that failed); its escape (12 Newton
   iterations, s moved by 2e-4) gives a stable state with k_b >= 0.005. Mechanisms (dashes along
   y -1e-7 ... -4e-7, pillow grids -9e-7) collapse when followed and are rejected by the 1e-2
   bound on s, stopping early. */
#define INFL__HSTAB_UNSTABLE_REL 1e-7
/* the step along the unstable mode (max displacement, h units) */
#define INFL__HSTAB_ESCAPE_STEP 1e-3
/* the largest change of s1, s2, s3 accepted from an escape (a nearby stable state; the dash
   cell (0.436, 0.9) at h/25 moves by 2.1e-3 to a lower, mirror-symmetric state) */
#define INFL__HSTAB_ESCAPE_DS 1e-2
/* Newton iterations of one escape (the mirrored cosine cells at h/25: 6 at A = 0.184, 49 at A = 0.331) */
#define INFL__HSTAB_ESCAPE_ITERATIONS 100

/* A planar equilibrium that is a saddle (homog_stability.c): follow its most negative mode with an
   unrestricted Newton solve (kappa, alpha held) while that lowers the energy, at most 3 times.
   *lambda0: the lowest relative eigenvalue at the first state. */
infl_status infl__homog_stabilize(infl_ctx *ctx, infl__homog_cell *c, double *x, const infl__homog_solve_opts *base,
                                  double *lambda0, int32_t *escapes, int32_t *iterations) {
    int32_t nu3 = 3 * c->nu, i;
    double *mode = INFL__NEW(ctx, double, nu3), *xt = INFL__NEW(ctx, double, c->nvars);
    infl_status st = INFL_OK;
    int round;
    if (!mode || !xt) { st = infl__no_memory(ctx, "homogenize"); goto done; }
    for (round = 0; round < 3; round++) {
        double lambda, e0, e1;
        infl__homog_solve_opts so = *base;
        infl__homog_solve_info si;
        double t_mode = infl__homog_cpu_seconds(), t_solve;
        if ((st = infl__homog_unstable_mode(ctx, c, x, &lambda, mode))) goto done;
        t_mode = infl__homog_cpu_seconds() - t_mode;
        if (round == 0) *lambda0 = lambda;
        if (!(lambda < -INFL__HSTAB_UNSTABLE_REL)) break;
        e0 = infl__homog_cell_energy(c, x, NULL, NULL);
        {
            /* the step along the mode: doubled from INFL__HSTAB_ESCAPE_STEP while the energy falls
               (energy evaluations only; Newton then starts near the stable state) */
            double step = INFL__HSTAB_ESCAPE_STEP, ebest = INFINITY, sbest = step;
            for (; step <= 0.1; step *= 2.0) {
                double et;
                memcpy(xt, x, sizeof(double) * (size_t)c->nvars);
                for (i = 0; i < nu3; i++) xt[i] += step * mode[i];
                et = infl__homog_cell_energy(c, xt, NULL, NULL);
                if (!(et < ebest)) break;
                ebest = et;
                sbest = step;
            }
            memcpy(xt, x, sizeof(double) * (size_t)c->nvars);
            for (i = 0; i < nu3; i++) xt[i] += sbest * mode[i];
            if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "homog escape: step %g along the mode, E %.15g\n", sbest, ebest);
        }
        so.fixed_macro[INFL__HOMOG_KAPPA] = 1;
        so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
        so.top_bottom_symmetric = 0;
        if (so.max_iterations > INFL__HSTAB_ESCAPE_ITERATIONS) so.max_iterations = INFL__HSTAB_ESCAPE_ITERATIONS;
        so.max_stretch_change = INFL__HSTAB_ESCAPE_DS; /* a collapse along a mechanism: stop early */
        t_solve = infl__homog_cpu_seconds();
        st = infl__homog_solve(ctx, c, xt, &so, &si);
        t_solve = infl__homog_cpu_seconds() - t_solve;
        *iterations += si.iterations;
        if (st == INFL_ERR_NO_MEMORY || st == INFL_ERR_CANCELLED) goto done;
        if (st) {
            /* the escape failed (e.g. a non-finite energy on the way): keep the saddle */
            infl__clear_message(ctx);
            st = INFL_OK;
            break;
        }
        e1 = infl__homog_cell_energy(c, xt, NULL, NULL);
        if (getenv("INFL_HOMOG_DEBUG"))
            fprintf(stderr, "homog escape %d: lambda %g, E %.15g -> %.15g (%.3e), s %.9f %.9f %.3g -> %.9f %.9f %.3g, converged %d in %d; cpu mode %.3f s, newton %.3f s\n",
                    round, lambda, e0, e1, e1 - e0, x[nu3], x[nu3 + 1], x[nu3 + 2], xt[nu3], xt[nu3 + 1], xt[nu3 + 2], si.converged, si.iterations, t_mode, t_solve);
        /* a stable state near the saddle (a symmetry-breaking branch: the mirrored cosine cell moves
           s by 5e-5) is taken; a distant one is not (pillow grids collapse along their hinge mechanism
           to s1 = 0, the Voronoi seed-1 cell moves s by 0.05 and then buckles): the saddle is kept then */
        if (!si.converged || !(e1 < e0 - 1e-12 * fabs(e0))) break;
        if (fabs(xt[nu3] - x[nu3]) > INFL__HSTAB_ESCAPE_DS || fabs(xt[nu3 + 1] - x[nu3 + 1]) > INFL__HSTAB_ESCAPE_DS ||
            fabs(xt[nu3 + 2] - x[nu3 + 2]) > INFL__HSTAB_ESCAPE_DS)
            break;
        memcpy(x, xt, sizeof(double) * (size_t)c->nvars);
        infl__homog_center_height(c, x);
        (*escapes)++;
    }
done:
    infl__free(ctx, mode);
    infl__free(ctx, xt);
    return st;
}
