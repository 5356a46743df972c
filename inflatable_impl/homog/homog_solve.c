/* homog — Newton's method for the cell problem (paper eq. 5).

   The cell Hessian is a sparse u block plus up to five dense macro rows
   (s1 s2 s3 kappa alpha). Each step eliminates u with the sparse Cholesky of
   the (pinned) u block and solves the small Schur system for the free macro
   variables, so the dense rows never enter the sparse factor (the same
   factorization then serves the stiffness analysis, eq. 7). An indefinite
   Hessian gets the shift tau * mean|diag| on the whole system, raised until
   both factorizations succeed (notes §4); backtracking Armijo line search with
   a cap on the step length. In the planar stage (states symmetric under the
   exchange of the sheets) only the symmetric block of the u block is factored
   (homog_symmetry.c): the same step at a third of the cost. */
#include "homog.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef INFL__HSOLVE_GROW
#define INFL__HSOLVE_GROW 4.0
#endif

void infl__homog_apply_pin(infl__homog_cell *c, infl__homog_hess *hess) {
    int32_t j, p0 = 3 * c->pin_node, nu3 = 3 * c->nu;
    int r;
    for (j = 0; j < nu3; j++) {
        int64_t k;
        for (k = c->huu.col_ptr[j]; k < c->huu.col_ptr[j + 1]; k++) {
            int32_t i = c->huu.row_index[k];
            int pin_i = i >= p0 && i < p0 + 3, pin_j = j >= p0 && j < p0 + 3;
            if (pin_i || pin_j) c->huu.values[k] = (i == j) ? 1.0 : 0.0;
        }
    }
    if (hess)
        for (r = 0; r < INFL__HOMOG_NM; r++) {
            hess->hum[(size_t)r * nu3 + p0] = 0.0;
            hess->hum[(size_t)r * nu3 + p0 + 1] = 0.0;
            hess->hum[(size_t)r * nu3 + p0 + 2] = 0.0;
        }
}

void infl__homog_symmetrize(const infl__homog_cell *c, double *x) {
    double zc = 0.0, pin_old[3], d[3];
    int32_t i, k, count = 0;
    const int32_t *nt = c->node_of, *nb = c->node_of + c->nv;
    for (k = 0; k < 3; k++) pin_old[k] = x[3 * c->pin_node + k];
    /* mid-plane height: mean of (z_top + z_bot) / 2 */
    for (i = 0; i < c->nv; i++) {
        zc += 0.5 * (x[3 * nt[i] + 2] + x[3 * nb[i] + 2]);
        count++;
    }
    zc /= count;
    for (i = 0; i < c->nv; i++) {
        double *a = x + 3 * nt[i], *b = x + 3 * nb[i];
        if (nt[i] == nb[i]) {
            a[2] = zc;
        } else {
            double mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]), hz = 0.5 * (a[2] - b[2]);
            a[0] = b[0] = mx;
            a[1] = b[1] = my;
            a[2] = zc + hz;
            b[2] = zc - hz;
        }
    }
    for (k = 0; k < 3; k++) d[k] = pin_old[k] - x[3 * c->pin_node + k];
    for (i = 0; i < c->nu; i++)
        for (k = 0; k < 3; k++) x[3 * i + k] += d[k];
}

int infl__homog_is_symmetric(const infl__homog_cell *c, const double *x) {
    /* the mid-plane of the pair heights and fused heights; pairs mirror about it */
    double zc = 0.0;
    int32_t i, count = 0;
    const int32_t *nt = c->node_of, *nb = c->node_of + c->nv;
    for (i = 0; i < c->nv; i++)
        if (nt[i] == nb[i]) { zc += x[3 * nt[i] + 2]; count++; }
    if (count == 0) return 0;
    zc /= count;
    for (i = 0; i < c->nv; i++) {
        const double *a = x + 3 * nt[i], *b = x + 3 * nb[i];
        double tol = 1e-12 * (1.0 + fabs(a[2]) + fabs(b[2]));
        if (fabs(a[0] - b[0]) > tol || fabs(a[1] - b[1]) > tol || fabs(a[2] + b[2] - 2.0 * zc) > tol) return 0;
    }
    return 1;
}

infl_status infl__homog_factor(infl_ctx *ctx, infl__homog_cell *c, double shift) {
    infl_status st;
    if (!c->chol) {
        double ta = infl__homog_cpu_seconds();
        st = infl_cholesky_analyze(ctx, &c->huu, NULL, &c->chol);
        if (getenv("INFL_HOMOG_DEBUG") && st == INFL_OK) {
            infl_cholesky_stats cs;
            infl_cholesky_get_stats(c->chol, &cs);
            fprintf(stderr, "homog: analysis of the u block %.3f s (order %.3f, symbolic %.3f; n %d, nnz L %lld, flops %.3g, ordering %d)\n",
                    infl__homog_cpu_seconds() - ta, cs.order_seconds, cs.symbolic_seconds, (int)cs.n, (long long)cs.nnz_l, cs.flops, cs.ordering_used);
        }
        if (st) return st;
    }
    {
        double t0 = infl__homog_cpu_seconds();
        st = infl_cholesky_factor(ctx, c->chol, &c->huu, shift);
        c->prof.factor_s += infl__homog_cpu_seconds() - t0;
        c->prof.factorizations++;
        if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) c->prof.failed_factorizations++;
    }
    return st;
}

infl_status infl__homog_chol_solve(infl_ctx *ctx, infl__homog_cell *c, int nrhs, const double *b, double *x) {
    double t0 = infl__homog_cpu_seconds();
    infl_status st = infl_cholesky_solve(ctx, c->chol, nrhs, b, x);
    c->prof.solve_s += infl__homog_cpu_seconds() - t0;
    c->prof.solves += nrhs;
    return st;
}

/* dense Cholesky of the n x n (row-major, n <= 5) matrix in place; 0 if not PD */
static int infl__hsolve_potrf(int n, double *a) {
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = a[n * j + j];
        for (k = 0; k < j; k++) d -= a[n * j + k] * a[n * j + k];
        if (!(d > 0)) return 0;
        d = sqrt(d);
        a[n * j + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = a[n * i + j];
            for (k = 0; k < j; k++) s -= a[n * i + k] * a[n * j + k];
            a[n * i + j] = s / d;
        }
    }
    return 1;
}
static void infl__hsolve_potrs(int n, const double *l, double *b) {
    int i, k;
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++) s -= l[n * i + k] * b[k];
        b[i] = s / l[n * i + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (k = i + 1; k < n; k++) s -= l[n * k + i] * b[k];
        b[i] = s / l[n * i + i];
    }
}

infl_status infl__homog_solve(infl_ctx *ctx, infl__homog_cell *c, double *x, const infl__homog_solve_opts *opts,
                              infl__homog_solve_info *info) {
    int n = c->nvars, nu3 = 3 * c->nu, nf = 0, fm[INFL__HOMOG_NM], it, i, k;
    double *g = NULL, *rhs = NULL, *d = NULL, *xt = NULL, *d2 = NULL, tau = 0.0, tau_failed = 0.0, e, gnorm = INFINITY, diag_scale = 1.0;
    int fails_this = 0, stalls = 0, use_reduced = 0;
    double *red_rhs = NULL, *red_y = NULL, *red_hum = NULL, s_start[3];
    infl__homog_hess hs;
    infl_status st = INFL_OK;
    memset(info, 0, sizeof *info);
    c->stiff_factor_ready = 0; /* the factorizations below replace the stiffness's */
    for (i = 0; i < INFL__HOMOG_NM; i++)
        if (!opts->fixed_macro[i]) fm[nf++] = i;
    hs.hum = c->hum_buf;
    g = INFL__NEW(ctx, double, n);
    rhs = INFL__NEW(ctx, double, (size_t)nu3 * (1 + INFL__HOMOG_NM));
    d = INFL__NEW(ctx, double, n);
    xt = INFL__NEW(ctx, double, n);
    d2 = INFL__NEW(ctx, double, n);
    if (!g || !rhs || !d || !xt || !d2) { st = infl__no_memory(ctx, "homogenization newton"); goto done; }
    if (c->has_reduced) {
        size_t nr = (size_t)c->reduced[0].n;
        red_rhs = INFL__NEW(ctx, double, nr * (1 + INFL__HOMOG_NM));
        red_y = INFL__NEW(ctx, double, nr * (1 + INFL__HOMOG_NM));
        red_hum = INFL__NEW(ctx, double, nr * INFL__HOMOG_NM);
        if (!red_rhs || !red_y || !red_hum) { st = infl__no_memory(ctx, "homogenization newton"); goto done; }
    }
    if (opts->top_bottom_symmetric) infl__homog_symmetrize(c, x);
    for (i = 0; i < 3; i++) s_start[i] = x[nu3 + i];
    for (it = 0; it < opts->max_iterations; it++) {
        double gd, step, dmax, sch[25], r[INFL__HOMOG_NM];
        int ok = 0, tries, stalled = 0;
        fails_this = 0;
        /* in the symmetric stage the antisymmetric directions get a penalty: the Newton step
           from a symmetric iterate is then the step of the symmetric subspace (the energy is
           invariant under the exchange of the sheets), which is positive definite even where
           antisymmetric (hinge) modes are unstable */
        c->sym_penalty = opts->top_bottom_symmetric ? 1.0 : 0.0;
        e = infl__homog_cell_energy(c, x, g, &hs);
        c->sym_penalty = 0.0;
        if (!isfinite(e)) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "homogenization: energy not finite"); goto done; }
        for (k = 0; k < 3; k++) g[3 * c->pin_node + k] = 0.0;
        for (i = 0; i < INFL__HOMOG_NM; i++)
            if (opts->fixed_macro[i]) g[nu3 + i] = 0.0;
        gnorm = 0.0;
        for (i = 0; i < n; i++) gnorm += g[i] * g[i];
        gnorm = sqrt(gnorm);
        info->energy = e;
        info->grad_norm = gnorm;
        if (gnorm <= opts->grad_tol) { info->converged = 1; break; }
        if ((st = infl__progress(ctx, "homogenize", (double)it / opts->max_iterations))) goto done;
        infl__homog_apply_pin(c, &hs);
        {
            double s = 0.0;
            for (i = 0; i < nu3; i++) {
                int64_t kk = c->huu.col_ptr[i]; /* the diagonal is the first (sorted, lower) entry */
                s += fabs(c->huu.values[kk]);
            }
            diag_scale = s / nu3;
        }
        /* at a symmetric planar state the step lies in the symmetric space: solve with that block
           of the u block only (homog_symmetry.c; the same step as the penalized full system) */
        use_reduced = opts->top_bottom_symmetric && c->has_reduced && opts->fixed_macro[INFL__HOMOG_KAPPA] &&
                      x[nu3 + INFL__HOMOG_KAPPA] == 0.0;
        if (use_reduced) {
            int a;
            int32_t nr = c->reduced[0].n;
            infl__homog_reduced_assemble(c, 0);
            memcpy(rhs, g, sizeof(double) * (size_t)nu3);
            for (a = 0; a < nf; a++) memcpy(rhs + (size_t)(1 + a) * nu3, hs.hum + (size_t)fm[a] * nu3, sizeof(double) * (size_t)nu3);
            infl__homog_reduced_project(c, 0, 1 + nf, rhs, red_rhs);
            memcpy(red_hum, red_rhs + nr, sizeof(double) * (size_t)nr * (size_t)nf);
        }
        for (tries = 0; tries < 60 && !ok && use_reduced; tries++) {
            double shift = tau * diag_scale;
            int a, b;
            int32_t nr = c->reduced[0].n;
            st = infl__homog_reduced_factor(ctx, c, 0, shift);
            info->factorizations++;
            if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) {
                tau_failed = tau;
                fails_this++;
                if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "  symmetric block not PD at tau %g\n", tau);
                tau = tau > 0 ? INFL__HSOLVE_GROW * tau : 1e-4;
                st = INFL_OK;
                continue;
            }
            if (st) goto done;
            if ((st = infl__homog_reduced_solve(ctx, c, 0, 1 + nf, red_rhs, red_y))) goto done;
            for (a = 0; a < nf; a++) {
                double ra = g[nu3 + fm[a]];
                const double *ya = red_hum + (size_t)a * nr;
                for (i = 0; i < nr; i++) ra -= ya[i] * red_y[i];
                r[a] = ra;
                for (b = 0; b < nf; b++) {
                    double sv = hs.hmm[5 * fm[a] + fm[b]] + (a == b ? shift : 0.0);
                    const double *yb = red_y + (size_t)(1 + b) * nr;
                    for (i = 0; i < nr; i++) sv -= ya[i] * yb[i];
                    sch[nf * a + b] = sv;
                }
            }
            for (a = 0; a < nf; a++)
                for (b = 0; b < a; b++) sch[nf * a + b] = sch[nf * b + a] = 0.5 * (sch[nf * a + b] + sch[nf * b + a]);
            if (nf > 0 && !infl__hsolve_potrf(nf, sch)) {
                tau_failed = tau;
                fails_this++;
                if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "  schur not PD at tau %g (nf %d)\n", tau, nf);
                tau = tau > 0 ? INFL__HSOLVE_GROW * tau : 1e-4;
                continue;
            }
            if (nf > 0) infl__hsolve_potrs(nf, sch, r);
            memset(d, 0, sizeof(double) * (size_t)n);
            for (a = 0; a < nf; a++) d[nu3 + fm[a]] = -r[a];
            for (i = 0; i < nr; i++) {
                double sv = -red_y[i];
                for (a = 0; a < nf; a++) sv += r[a] * red_y[(size_t)(1 + a) * nr + i];
                red_y[i] = sv;
            }
            infl__homog_reduced_expand_add(c, 0, red_y, d);
            for (k = 0; k < 3; k++) d[3 * c->pin_node + k] = 0.0;
            ok = 1;
        }
        for (tries = 0; tries < 60 && !ok && !use_reduced; tries++) {
            double shift = tau * diag_scale;
            int a, b;
            st = infl__homog_factor(ctx, c, shift);
            info->factorizations++;
            if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) {
                tau_failed = tau;
                fails_this++;
                if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "  huu not PD at tau %g\n", tau);
                tau = tau > 0 ? INFL__HSOLVE_GROW * tau : 1e-4;
                st = INFL_OK;
                continue;
            }
            if (st) goto done;
            /* rhs = [g_u | hum columns of the free macros] */
            memcpy(rhs, g, sizeof(double) * (size_t)nu3);
            for (a = 0; a < nf; a++) memcpy(rhs + (size_t)(1 + a) * nu3, hs.hum + (size_t)fm[a] * nu3, sizeof(double) * (size_t)nu3);
            if ((st = infl__homog_chol_solve(ctx, c, 1 + nf, rhs, rhs))) goto done;
            for (a = 0; a < nf; a++) {
                double ra = g[nu3 + fm[a]];
                for (i = 0; i < nu3; i++) ra -= hs.hum[(size_t)fm[a] * nu3 + i] * rhs[i];
                r[a] = ra;
                for (b = 0; b < nf; b++) {
                    double s = hs.hmm[5 * fm[a] + fm[b]] + (a == b ? shift : 0.0);
                    const double *ya = hs.hum + (size_t)fm[a] * nu3, *yb = rhs + (size_t)(1 + b) * nu3;
                    for (i = 0; i < nu3; i++) s -= ya[i] * yb[i];
                    sch[nf * a + b] = s;
                }
            }
            /* symmetrize (round-off) */
            for (a = 0; a < nf; a++)
                for (b = 0; b < a; b++) sch[nf * a + b] = sch[nf * b + a] = 0.5 * (sch[nf * a + b] + sch[nf * b + a]);
            if (nf > 0 && !infl__hsolve_potrf(nf, sch)) {
                tau_failed = tau;
                fails_this++;
                if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "  schur not PD at tau %g (nf %d) diag %g %g %g\n", tau, nf, sch[0], nf > 1 ? sch[nf + 1] : 0.0, nf > 2 ? sch[2 * nf + 2] : 0.0);
                tau = tau > 0 ? INFL__HSOLVE_GROW * tau : 1e-4;
                continue;
            }
            if (nf > 0) infl__hsolve_potrs(nf, sch, r);
            memset(d, 0, sizeof(double) * (size_t)n);
            for (a = 0; a < nf; a++) d[nu3 + fm[a]] = -r[a];
            for (i = 0; i < nu3; i++) {
                double s = -rhs[i];
                for (a = 0; a < nf; a++) s += r[a] * rhs[(size_t)(1 + a) * nu3 + i];
                d[i] = s;
            }
            for (k = 0; k < 3; k++) d[3 * c->pin_node + k] = 0.0;
            ok = 1;
        }
        if (!ok) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "homogenization: Hessian modification failed"); goto done; }
        gd = 0.0;
        dmax = 0.0;
        for (i = 0; i < n; i++) {
            gd += g[i] * d[i];
            if (i != nu3 + INFL__HOMOG_ALPHA && fabs(d[i]) > dmax) dmax = fabs(d[i]);
        }
        if (!(gd < 0)) {
            /* not a descent direction (numerically): steepest descent */
            for (i = 0; i < n; i++) d[i] = -g[i];
            gd = -gnorm * gnorm;
            dmax = 0.0;
            for (i = 0; i < n; i++)
                if (fabs(d[i]) > dmax) dmax = fabs(d[i]);
        }
        step = dmax > 0.25 ? 0.25 / dmax : 1.0;
        if (-gd < 1e-28 && gnorm < 1e3 * opts->grad_tol) { info->converged = 1; break; }
        for (k = 0; k < 50; k++) {
            double et;
            for (i = 0; i < n; i++) xt[i] = x[i] + step * d[i];
            et = infl__homog_cell_energy(c, xt, NULL, NULL);
            if (isfinite(et) && et <= e + 1e-4 * step * gd) break;
            if (k == 0 && isfinite(et) && fabs(et - e) <= 1e-12 * fabs(e) && -gd <= 1e-12 * fabs(e)) {
                /* the predicted decrease is at the round-off of the energy, which cannot tell a
                   descent any more: accept the full (Newton) step if it halves the gradient */
                double gt = 0.0;
                infl__homog_cell_energy(c, xt, d2, NULL);
                for (i = 0; i < 3; i++) d2[3 * c->pin_node + i] = 0.0;
                for (i = 0; i < INFL__HOMOG_NM; i++)
                    if (opts->fixed_macro[i]) d2[nu3 + i] = 0.0;
                for (i = 0; i < n; i++) gt += d2[i] * d2[i];
                if (sqrt(gt) < 0.5 * gnorm) break;
            }
            if (isfinite(et) && fabs(et - e) <= 1e-15 * fabs(e) && step * dmax < 1e-12) { stalled = 1; break; }
            step *= 0.5;
        }
        if (stalled) {
            /* round-off level: no step changes the energy */
            if (gnorm < 1e4 * opts->grad_tol) { info->converged = 1; break; }
            if (++stalls >= 3) break;
        }
        if (k == 50) {
            /* no decrease possible: at round-off level */
            if (gnorm < 1e4 * opts->grad_tol) { info->converged = 1; break; }
            tau = tau > 0 ? 4.0 * tau : 1e-6;
            continue;
        }
        if (k == 0 && tau > 0) {
            /* shifted (indefinite) step accepted in full: expand along it while the energy keeps
               falling, to leave saddles along their negative curvature quickly */
            double ebest = infl__homog_cell_energy(c, xt, NULL, NULL);
            while (2.0 * step * dmax <= 0.25) {
                double et;
                for (i = 0; i < n; i++) d2[i] = x[i] + 2.0 * step * d[i];
                et = infl__homog_cell_energy(c, d2, NULL, NULL);
                if (!(isfinite(et) && et < ebest)) break;
                ebest = et;
                step *= 2.0;
                memcpy(xt, d2, sizeof(double) * (size_t)n);
            }
        }
        if (getenv("INFL_HOMOG_DEBUG"))
            fprintf(stderr, "homog newton %d: E %.15g |g| %.3e step %.3e tau %.2e dmax %.3e ls %d\n", it, e, gnorm, step, tau, dmax, (int)k);
        memcpy(x, xt, sizeof(double) * (size_t)n);
        if (opts->top_bottom_symmetric) infl__homog_symmetrize(c, x);
        info->iterations++;
        if (opts->max_stretch_change > 0) {
            int m, far = 0;
            for (m = 0; m < 3; m++) far |= fabs(x[nu3 + m] - s_start[m]) > opts->max_stretch_change;
            if (far) break;
        }
        /* lower the shift for the next iteration unless the lower value just failed */
        if (fails_this == 0 || tau / INFL__HSOLVE_GROW > tau_failed * 1.01)
            tau = tau > 1e-8 ? tau / (k == 0 ? 16.0 : INFL__HSOLVE_GROW) : 0.0;
        else
            tau_failed *= 0.5; /* retry lower after one more iteration */
        fails_this = 0;
    }
    if (!info->converged && it >= opts->max_iterations) {
        e = infl__homog_cell_energy(c, x, g, NULL);
        for (k = 0; k < 3; k++) g[3 * c->pin_node + k] = 0.0;
        for (i = 0; i < INFL__HOMOG_NM; i++)
            if (opts->fixed_macro[i]) g[nu3 + i] = 0.0;
        gnorm = 0.0;
        for (i = 0; i < n; i++) gnorm += g[i] * g[i];
        info->grad_norm = sqrt(gnorm);
        info->energy = e;
    }
done:
    infl__free(ctx, g);
    infl__free(ctx, rhs);
    infl__free(ctx, d);
    infl__free(ctx, xt);
    infl__free(ctx, d2);
    infl__free(ctx, red_rhs);
    infl__free(ctx, red_y);
    infl__free(ctx, red_hum);
    return st;
}
