/* homog — stiffness analysis at a planar equilibrium (paper §6).

   Stretching (eq. 7 with y_bar = S): d2E* / dS2 = H_SS - H_Su H_uu^-1 H_uS, with the
   pinned u block factored once and the Schur complement formed as A_bb - W^T W.
   Bending (eq. 7 with y_bar = kappa, §6.3): at kappa = 0 the u and S blocks do
   not depend on alpha, so one factorization serves every direction; for each
   alpha_i only the kappa column changes: Schur over u of the columns (s1, s2, s3,
   kappa), then the 3x3 S part is eliminated (S relaxes during bending).
   Both are divided by det S (normalization per unit inflated area; the energy
   is already per unit rest area). The two inconsistencies of the reference code
   (notes §6, §10) are avoided: the stretching Schur complement uses the same
   unscaled H in both terms, and the Schur complements are formed on the free
   variables explicitly. */
#include "homog.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static double infl__hstiff_det_s(const infl__homog_cell *c, const double *x) {
    const double *m = x + 3 * c->nu;
    return m[0] * m[1] - m[2] * m[2];
}

/* Factor the pinned u block; if it is not positive definite (a mechanism of
   the cell, e.g. the counter-rotating rings of straight tubes, whose stiffness
   is ~0 and may be slightly negative) use the smallest shift of the grid
   tau_0 = 0, tau_k = 1e-10 * 4^(k-1) (k = 1..29), times mean|diag|, that is.
   Positive definiteness is monotone in the shift, so the grid point is found by
   bisection (at most 6 factorizations instead of a linear scan of up to 30);
   the factor left in the cell is the one at that shift. Returns the shift used. */
static double infl__hstiff_tau(int k) { return k == 0 ? 0.0 : 1e-10 * pow(4.0, (double)(k - 1)); }
/* solve with the plain factor A of space sp (0 full, 1 + blk a block) */
static infl_status infl__hstiff_solve_a(infl_ctx *ctx, infl__homog_cell *c, int sp, int nrhs, const double *b, double *x) {
    return sp == 0 ? infl__homog_chol_solve(ctx, c, nrhs, b, x) : infl__homog_reduced_solve(ctx, c, sp - 1, nrhs, b, x);
}

/* The gauge-invariant shift (homog.h, infl__homog_transfix): a shift on the pinned unknowns penalizes
   a motion by its norm in the gauge of the pinned node, which the cell's symmetries do not fix; near a
   cancelled eigenvalue that breaks e.g. the mirror oracle (the benchmark cosine cell's saddle: odd q
   -0.06, -0.36 N mm). shift (I - T T^T) penalizes the motion modulo rigid translations instead. The
   translations x, y lie in the symmetric block of the sheet exchange, z in the antisymmetric one.
   Returns INFL_ERR_NOT_POSITIVE_DEFINITE when B = A - U U^T is not (K not positive definite). */
static infl_status infl__hstiff_tfix_build(infl_ctx *ctx, infl__homog_cell *c, int sp, double shift) {
    infl__homog_transfix *t = &c->tfix[sp];
    int32_t nu3 = 3 * c->nu, n = sp == 0 ? nu3 : c->reduced[sp - 1].n, i;
    double *full = NULL, w = sqrt(shift / c->nu);
    int d, a, b, k = 0;
    infl_status st = INFL_OK;
    t->k = 0;
    if (!(shift > 0) || !c->shift_modulo_translations) return INFL_OK;
    if (t->n != n || !t->u) {
        infl__free(ctx, t->u);
        infl__free(ctx, t->z);
        t->u = INFL__NEW(ctx, double, 3 * (size_t)n);
        t->z = INFL__NEW(ctx, double, 3 * (size_t)n);
        t->n = n;
        if (!t->u || !t->z) return infl__no_memory(ctx, "stiffness shift");
    }
    full = INFL__NEW(ctx, double, nu3);
    if (!full) return infl__no_memory(ctx, "stiffness shift");
    for (d = 0; d < 3; d++) {
        double nn = 0.0, *col = t->u + (size_t)k * n;
        for (i = 0; i < nu3; i++) full[i] = (i % 3 == d && i / 3 != c->pin_node) ? w : 0.0;
        if (sp == 0) memcpy(col, full, sizeof(double) * (size_t)n);
        else infl__homog_reduced_project(c, sp - 1, 1, full, col);
        for (i = 0; i < n; i++) nn += col[i] * col[i];
        if (nn > 1e-12 * shift) k++; /* this translation lies in the space */
    }
    infl__free(ctx, full);
    if (k == 0) return INFL_OK;
    if ((st = infl__hstiff_solve_a(ctx, c, sp, k, t->u, t->z))) return st;
    for (a = 0; a < k; a++)
        for (b = 0; b < k; b++) {
            double v = a == b ? 1.0 : 0.0;
            for (i = 0; i < n; i++) v -= t->u[(size_t)a * n + i] * t->z[(size_t)b * n + i];
            t->kl[k * a + b] = v;
        }
    for (a = 0; a < k; a++)
        for (b = 0; b < a; b++) t->kl[k * a + b] = t->kl[k * b + a] = 0.5 * (t->kl[k * a + b] + t->kl[k * b + a]);
    if (!infl__hsolve_potrf(k, t->kl)) return INFL_ERR_NOT_POSITIVE_DEFINITE;
    t->k = k;
    return INFL_OK;
}

/* x = B^-1 b = A^-1 b + Z K^-1 U^T A^-1 b (x may equal b) */
static infl_status infl__hstiff_solve(infl_ctx *ctx, infl__homog_cell *c, int sp, int nrhs, const double *b, double *x) {
    const infl__homog_transfix *t = &c->tfix[sp];
    int32_t i, n = t->n;
    int j, a;
    infl_status st = infl__hstiff_solve_a(ctx, c, sp, nrhs, b, x);
    if (st || t->k == 0) return st;
    for (j = 0; j < nrhs; j++) {
        double r[3], *xj = x + (size_t)j * n;
        for (a = 0; a < t->k; a++) {
            double v = 0.0;
            for (i = 0; i < n; i++) v += t->u[(size_t)a * n + i] * xj[i];
            r[a] = v;
        }
        infl__hsolve_potrs(t->k, t->kl, r);
        for (a = 0; a < t->k; a++)
            for (i = 0; i < n; i++) xj[i] += t->z[(size_t)a * n + i] * r[a];
    }
    return INFL_OK;
}

/* u block + shift (I - T T^T); with c->stiff_blocks its two diagonal blocks of the sheet exchange,
   which is positive definite exactly when both are (the antisymmetric one, holding the hinge-like
   mechanisms, is tried first) */
static infl_status infl__hstiff_factor_at(infl_ctx *ctx, infl__homog_cell *c, double shift) {
    infl_status st;
    c->tfix[0].k = c->tfix[1].k = c->tfix[2].k = 0;
    if (!c->stiff_blocks) {
        st = infl__homog_factor(ctx, c, shift);
        if (st == INFL_OK) st = infl__hstiff_tfix_build(ctx, c, 0, shift);
        return st;
    }
    st = infl__homog_reduced_factor(ctx, c, 1, shift);
    if (st == INFL_OK) st = infl__hstiff_tfix_build(ctx, c, 2, shift);
    if (st == INFL_OK) st = infl__homog_reduced_factor(ctx, c, 0, shift);
    if (st == INFL_OK) st = infl__hstiff_tfix_build(ctx, c, 1, shift);
    return st;
}
static infl_status infl__hstiff_factor(infl_ctx *ctx, infl__homog_cell *c, double *shift_used) {
    double scale = 0.0, tau = 0.0;
    int32_t j;
    int lo, hi, last;
    infl_status st;
    for (j = 0; j < c->huu.num_cols; j++) scale += fabs(c->huu.values[c->huu.col_ptr[j]]);
    scale /= c->huu.num_cols;
    if (c->stiff_blocks) {
        infl__homog_reduced_assemble(c, 0);
        infl__homog_reduced_assemble(c, 1);
    }
    st = infl__hstiff_factor_at(ctx, c, 0.0);
    if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) {
        /* invariant: tau_lo fails, tau_hi succeeds (or hi = 30: none tried succeeds) */
        lo = 0;
        hi = 30;
        last = 0;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            st = infl__hstiff_factor_at(ctx, c, infl__hstiff_tau(mid) * scale);
            last = mid;
            if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) lo = mid;
            else if (st) return st;
            else hi = mid;
        }
        if (hi == 30) return infl__error(ctx, INFL_ERR_NOT_POSITIVE_DEFINITE, "homogenization stiffness: the u block "
                                         "is not positive definite for any shift up to %g", infl__hstiff_tau(29) * scale);
        tau = infl__hstiff_tau(hi);
        st = last == hi ? INFL_OK : infl__hstiff_factor_at(ctx, c, tau * scale);
    }
    if (st == INFL_OK) infl__clear_message(ctx);
    *shift_used = tau * scale;
    c->last_stiffness_shift = tau * scale;
    if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "homog stiffness: u block shift tau %g (scale %g)\n", tau, scale);
    return st;
}

/* Schur complement S = A_bb - A_ub^T A_uu^-1 A_ub (k columns of hum) with the
   factor of A_uu + shift I and iterative refinement towards the unshifted A_uu. */
static infl_status infl__hstiff_schur_blocks(infl_ctx *ctx, infl__homog_cell *c, const infl__homog_hess *hs, int k,
                                             double shift, double *s);
static infl_status infl__hstiff_schur(infl_ctx *ctx, infl__homog_cell *c, const infl__homog_hess *hs, int k,
                                      double shift, double *s /* k x k column-major */) {
    int32_t nu3 = 3 * c->nu;
    double *y = INFL__NEW(ctx, double, (size_t)nu3 * k), *r = INFL__NEW(ctx, double, (size_t)nu3 * k);
    infl_status st = INFL_OK;
    int a, b, it;
    int32_t i;
    if (c->stiff_blocks) {
        infl__free(ctx, y);
        infl__free(ctx, r);
        return infl__hstiff_schur_blocks(ctx, c, hs, k, shift, s);
    }
    if (!y || !r) { st = infl__no_memory(ctx, "stiffness"); goto done; }
    if ((st = infl__hstiff_solve(ctx, c, 0, k, hs->hum, y))) goto done;
    {
        /* refinement converges when every eigenvalue l of A_uu has |shift / (l + shift)| < 1; with a
           negative eigenvalue (an unstable mechanism) it diverges: stop as soon as the residual grows
           and keep the shifted solution (the reference code's sigma-regularization) */
        double last = INFINITY;
        for (it = 0; shift > 0 && it < 6; it++) {
            double rn = 0.0;
            for (a = 0; a < k; a++) {
                infl_sparse_matvec(&c->huu, y + (size_t)a * nu3, r + (size_t)a * nu3);
                for (i = 0; i < nu3; i++) {
                    double v = hs->hum[(size_t)a * nu3 + i] - r[(size_t)a * nu3 + i];
                    r[(size_t)a * nu3 + i] = v;
                    rn += v * v;
                }
            }
            if (!(rn < 0.25 * last)) break;
            last = rn;
            if ((st = infl__hstiff_solve(ctx, c, 0, k, r, r))) goto done;
            for (i = 0; i < nu3 * k; i++) y[i] += r[i];
        }
    }
    for (a = 0; a < k; a++)
        for (b = 0; b < k; b++) {
            double v = hs->hmm[5 * a + b];
            for (i = 0; i < nu3; i++) v -= hs->hum[(size_t)a * nu3 + i] * y[(size_t)b * nu3 + i];
            s[k * b + a] = v;
        }
    for (a = 0; a < k; a++)
        for (b = 0; b < a; b++) s[k * b + a] = s[k * a + b] = 0.5 * (s[k * b + a] + s[k * a + b]);
done:
    infl__free(ctx, y);
    infl__free(ctx, r);
    return st;
}

/* The same on the two blocks of the sheet exchange: A_ub^T A_uu^-1 A_ub is the sum over the
   blocks of (P^T A_ub)^T A_blk^-1 (P^T A_ub); the refinement and its stopping rule act on the
   residual of both blocks together (the full residual in exact arithmetic). */
static infl_status infl__hstiff_schur_blocks(infl_ctx *ctx, infl__homog_cell *c, const infl__homog_hess *hs, int k,
                                             double shift, double *s) {
    int32_t n0 = c->reduced[0].n, n1 = c->reduced[1].n, nt = n0 + n1, i;
    double *b = INFL__NEW(ctx, double, (size_t)nt * k), *y = INFL__NEW(ctx, double, (size_t)nt * k);
    double *r = INFL__NEW(ctx, double, (size_t)nt * k);
    infl_status st = INFL_OK;
    int a, bb, it, blk;
    /* layout: block 0 (k columns of n0), then block 1 (k columns of n1) */
    if (!b || !y || !r) { st = infl__no_memory(ctx, "stiffness"); goto done; }
    infl__homog_reduced_project(c, 0, k, hs->hum, b);
    infl__homog_reduced_project(c, 1, k, hs->hum, b + (size_t)n0 * k);
    if ((st = infl__hstiff_solve(ctx, c, 1, k, b, y))) goto done;
    if ((st = infl__hstiff_solve(ctx, c, 2, k, b + (size_t)n0 * k, y + (size_t)n0 * k))) goto done;
    {
        double last = INFINITY;
        for (it = 0; shift > 0 && it < 6; it++) {
            double rn = 0.0;
            for (blk = 0; blk < 2; blk++) {
                int32_t nb = blk ? n1 : n0;
                size_t off = blk ? (size_t)n0 * k : 0;
                for (a = 0; a < k; a++) {
                    double *rc = r + off + (size_t)a * nb;
                    const double *bc = b + off + (size_t)a * nb;
                    infl_sparse_matvec(&c->reduced[blk].a, y + off + (size_t)a * nb, rc);
                    for (i = 0; i < nb; i++) {
                        double v = bc[i] - rc[i];
                        rc[i] = v;
                        rn += v * v;
                    }
                }
            }
            if (!(rn < 0.25 * last)) break;
            last = rn;
            if ((st = infl__hstiff_solve(ctx, c, 1, k, r, r))) goto done;
            if ((st = infl__hstiff_solve(ctx, c, 2, k, r + (size_t)n0 * k, r + (size_t)n0 * k))) goto done;
            for (i = 0; i < nt * k; i++) y[i] += r[i];
        }
    }
    for (a = 0; a < k; a++)
        for (bb = 0; bb < k; bb++) {
            double v = hs->hmm[5 * a + bb];
            for (blk = 0; blk < 2; blk++) {
                int32_t nb = blk ? n1 : n0;
                size_t off = blk ? (size_t)n0 * k : 0;
                const double *ba = b + off + (size_t)a * nb, *yb = y + off + (size_t)bb * nb;
                for (i = 0; i < nb; i++) v -= ba[i] * yb[i];
            }
            s[k * bb + a] = v;
        }
    for (a = 0; a < k; a++)
        for (bb = 0; bb < a; bb++) s[k * bb + a] = s[k * a + bb] = 0.5 * (s[k * bb + a] + s[k * a + bb]);
done:
    infl__free(ctx, b);
    infl__free(ctx, y);
    infl__free(ctx, r);
    return st;
}

infl_status infl__homog_stretch_tensor(infl_ctx *ctx, infl__homog_cell *c, const double *x, int reuse_factor,
                                       double out[9]) {
    infl__homog_hess hs;
    double s[9], det = infl__hstiff_det_s(c, x), shift = c->last_stiffness_shift;
    int i;
    infl_status st;
    hs.hum = c->hum_buf;
    infl__homog_cell_energy(c, x, NULL, &hs);
    infl__homog_apply_pin(c, &hs);
    /* the u block at kappa = 0 does not depend on alpha: the bending factorization serves */
    if (!reuse_factor) {
        c->stiff_factor_ready = 0;
        c->stiff_blocks = c->has_reduced && x[3 * c->nu + INFL__HOMOG_KAPPA] == 0.0 && infl__homog_is_symmetric(c, x);
        if ((st = infl__hstiff_factor(ctx, c, &shift))) return st;
    }
    if ((st = infl__hstiff_schur(ctx, c, &hs, 3, shift, s))) return st;
    for (i = 0; i < 9; i++) out[i] = s[i] / det;
    return INFL_OK;
}

infl_status infl__homog_bending_samples(infl_ctx *ctx, infl__homog_cell *c, const double *x0, int count,
                                        const double *alphas, double *kb) {
    infl__homog_hess hs;
    int nu3 = 3 * c->nu, i, a, b, n = c->nvars;
    double *x = INFL__NEW(ctx, double, n);
    double det = infl__hstiff_det_s(c, x0), shift = 0.0;
    infl_status st = INFL_OK;
    if (!x) { st = infl__no_memory(ctx, "bending stiffness"); goto done; }
    memcpy(x, x0, sizeof(double) * (size_t)n);
    x[nu3 + INFL__HOMOG_KAPPA] = 0.0;
    hs.hum = c->hum_buf;
    for (i = 0; i < count; i++) {
        double s4[16], l[9], r[3], k;
        x[nu3 + INFL__HOMOG_ALPHA] = alphas[i];
        infl__homog_cell_energy(c, x, NULL, &hs);
        infl__homog_apply_pin(c, &hs);
        /* one factorization for every direction (the u block does not depend on alpha at kappa = 0) */
        if (i == 0 && c->stiff_factor_ready && c->stiff_blocks == (c->has_reduced && infl__homog_is_symmetric(c, x))) {
            /* the stability check factored this u block already */
            shift = c->last_stiffness_shift;
        } else if (i == 0) {
            c->stiff_blocks = c->has_reduced && infl__homog_is_symmetric(c, x);
            if ((st = infl__hstiff_factor(ctx, c, &shift))) goto done;
        }
        /* Schur over u of the columns s1 s2 s3 kappa */
        if ((st = infl__hstiff_schur(ctx, c, &hs, 4, shift, s4))) goto done;
        /* eliminate S: k = S4_kk - S4_ks S4_ss^-1 S4_sk (dense 3x3 Cholesky) */
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) l[3 * a + b] = s4[4 * b + a];
        if (!infl__hsolve_potrf(3, l)) {
            st = infl__error(ctx, INFL_ERR_NOT_POSITIVE_DEFINITE,
                             "homogenization: relaxed stretching block not positive definite (unstable equilibrium)");
            goto done;
        }
        for (a = 0; a < 3; a++) r[a] = s4[4 * 3 + a];
        infl__hsolve_potrs(3, l, r);
        k = s4[15];
        for (a = 0; a < 3; a++) k -= s4[4 * 3 + a] * r[a];
        kb[i] = k / det;
    }
done:
    infl__free(ctx, x);
    return st;
}

/* Solve the 5x5 system A q = kb, A_ij = cos^(4-j) sin^j (alpha_i) (paper eq. 8), partial pivoting. */
int infl__homog_fit_q(const double *alphas, const double *kb, double q[5]) {
    double a[5][6];
    int i, j, k;
    for (i = 0; i < 5; i++) {
        double c = cos(alphas[i]), s = sin(alphas[i]);
        for (j = 0; j < 5; j++) a[i][j] = pow(c, 4 - j) * pow(s, j);
        a[i][5] = kb[i];
    }
    for (k = 0; k < 5; k++) {
        int p = k;
        for (i = k + 1; i < 5; i++)
            if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
        if (fabs(a[p][k]) < 1e-12) return 0;
        if (p != k)
            for (j = 0; j < 6; j++) { double t = a[k][j]; a[k][j] = a[p][j]; a[p][j] = t; }
        for (i = k + 1; i < 5; i++) {
            double f = a[i][k] / a[k][k];
            for (j = k; j < 6; j++) a[i][j] -= f * a[k][j];
        }
    }
    for (i = 4; i >= 0; i--) {
        double s = a[i][5];
        for (j = i + 1; j < 5; j++) s -= a[i][j] * q[j];
        q[i] = s / a[i][i];
    }
    return 1;
}
