/* Newton's method for equilibria with a sparse Hessian (the reference codes' MeshFEM
   NewtonOptimizer settings, notes/homogenization-reference.md §4 and
   inverse-design-reference.md §1.5): Cholesky of H + tau s I with the tau / beta
   schedule, backtracking Armijo line search with a gradient-descent fallback, fixed
   variables eliminated (identity rows), convergence on the free-gradient norm with a
   positive definite Hessian, optional negative-curvature step. */

void infl_newton_defaults(infl_newton_opts *opts) {
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    opts->max_iter = 100;
    opts->grad_tol = 1e-8;
    opts->grad_tol_rel = 0.0;
    opts->beta = 1e-4;
    opts->beta_min = 0.0;
    opts->armijo_c1 = 1e-2;
    opts->max_backtrack = 25;
    opts->gd_fallback_steps = 3;
    opts->negative_curvature = 0;
    opts->stage = "newton";
    opts->ordering = INFL_ORDER_AUTO;
}

#define INFL__NT_TAU_MAX 1e80

typedef struct infl__nt {
    int32_t n;
    const uint8_t *fixed;
    infl_sparse huser;     /* the problem's pattern (own copy) with the values the callback writes */
    infl_sparse hfull;     /* the same plus every diagonal entry; what is factored */
    int64_t *user_to_full; /* NULL when the pattern already has every diagonal (hfull = huser) */
    int64_t *diag;         /* position of (j, j) in hfull */
    double *g, *gt, *xt, *d, *dn, *v;
    infl_cholesky *chol;
} infl__nt;

static void infl__nt_free(infl_ctx *ctx, infl__nt *nt) {
    infl__free(ctx, nt->huser.col_ptr);
    infl__free(ctx, nt->huser.row_index);
    infl__free(ctx, nt->huser.values);
    if (nt->user_to_full) {
        infl__free(ctx, nt->hfull.col_ptr);
        infl__free(ctx, nt->hfull.row_index);
        infl__free(ctx, nt->hfull.values);
        infl__free(ctx, nt->user_to_full);
    }
    infl__free(ctx, nt->diag);
    infl__free(ctx, nt->g);
    infl_cholesky_free(ctx, nt->chol);
}

static infl_status infl__nt_check_problem(infl_ctx *ctx, const infl_newton_problem *pr, const double *x) {
    const infl_sparse *h;
    int32_t n, j;
    int64_t p;
    if (!pr || !x) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: no problem or x");
    if (!pr->energy || !pr->hessian || !pr->hessian_pattern)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: energy, hessian and hessian_pattern are required");
    n = pr->num_vars;
    h = pr->hessian_pattern;
    if (n < 1) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: num_vars = %d", (int)n);
    if (h->num_rows != n || h->num_cols != n || !h->symmetric || !h->col_ptr || (h->col_ptr[n] > 0 && !h->row_index))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "newton: hessian_pattern must be a symmetric (lower) %d x %d matrix (got %d x %d, symmetric = %d)",
                           (int)n, (int)n, (int)h->num_rows, (int)h->num_cols, (int)h->symmetric);
    if (h->col_ptr[0] != 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: hessian_pattern col_ptr[0] != 0");
    for (j = 0; j < n; j++) {
        if (h->col_ptr[j + 1] < h->col_ptr[j])
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: hessian_pattern col_ptr decreases at column %d", (int)j);
        for (p = h->col_ptr[j]; p < h->col_ptr[j + 1]; p++) {
            int32_t i = h->row_index[p];
            if (i < j || i >= n || (p > h->col_ptr[j] && i <= h->row_index[p - 1]))
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "newton: hessian_pattern entry %lld (row %d, column %d) is not a sorted lower-triangle index",
                                   (long long)p, (int)i, (int)j);
        }
    }
    for (j = 0; j < n; j++)
        if (!isfinite(x[j])) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: x[%d] = %g is not finite", (int)j, x[j]);
    return INFL_OK;
}

/* Copy the pattern; add missing diagonal entries in a second matrix if needed. */
static infl_status infl__nt_setup(infl_ctx *ctx, infl__nt *nt, const infl_sparse *h) {
    int32_t n = nt->n, j;
    int64_t nnz = h->col_ptr[n], p, q, missing = 0;
    nt->huser.num_rows = nt->huser.num_cols = n;
    nt->huser.symmetric = 1;
    nt->huser.col_ptr = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    nt->huser.row_index = INFL__NEW(ctx, int32_t, (size_t)(nnz > 0 ? nnz : 1));
    nt->huser.values = INFL__NEW(ctx, double, (size_t)(nnz > 0 ? nnz : 1));
    nt->diag = INFL__NEW(ctx, int64_t, (size_t)n);
    nt->g = INFL__NEW(ctx, double, 6 * (size_t)n);
    if (!nt->huser.col_ptr || !nt->huser.row_index || !nt->huser.values || !nt->diag || !nt->g)
        return infl__no_memory(ctx, "newton");
    nt->gt = nt->g + n;
    nt->xt = nt->gt + n;
    nt->d = nt->xt + n;
    nt->dn = nt->d + n;
    nt->v = nt->dn + n;
    memcpy(nt->huser.col_ptr, h->col_ptr, sizeof(int64_t) * ((size_t)n + 1));
    if (nnz > 0) memcpy(nt->huser.row_index, h->row_index, sizeof(int32_t) * (size_t)nnz);
    for (j = 0; j < n; j++)
        if (h->col_ptr[j + 1] == h->col_ptr[j] || h->row_index[h->col_ptr[j]] != j) missing++;
    if (missing == 0) {
        nt->hfull = nt->huser;
        for (j = 0; j < n; j++) nt->diag[j] = h->col_ptr[j];
        return INFL_OK;
    }
    nt->hfull.num_rows = nt->hfull.num_cols = n;
    nt->hfull.symmetric = 1;
    nt->hfull.col_ptr = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    nt->hfull.row_index = INFL__NEW(ctx, int32_t, (size_t)(nnz + missing));
    nt->hfull.values = INFL__NEW(ctx, double, (size_t)(nnz + missing));
    nt->user_to_full = INFL__NEW(ctx, int64_t, (size_t)(nnz > 0 ? nnz : 1));
    if (!nt->hfull.col_ptr || !nt->hfull.row_index || !nt->hfull.values || !nt->user_to_full)
        return infl__no_memory(ctx, "newton");
    q = 0;
    for (j = 0; j < n; j++) {
        nt->hfull.col_ptr[j] = q;
        p = h->col_ptr[j];
        if (p == h->col_ptr[j + 1] || h->row_index[p] != j) nt->hfull.row_index[q++] = j;
        for (; p < h->col_ptr[j + 1]; p++) {
            nt->user_to_full[p] = q;
            nt->hfull.row_index[q++] = h->row_index[p];
        }
        nt->diag[j] = nt->hfull.col_ptr[j];
    }
    nt->hfull.col_ptr[n] = q;
    return INFL_OK;
}

/* Hessian at x into hfull with fixed rows/columns replaced by the identity; returns the
   scale s = mean |H_jj| over free variables (1 if zero). */
static infl_status infl__nt_assemble(infl_ctx *ctx, infl__nt *nt, const infl_newton_problem *pr,
                                     const double *x, double *scale) {
    int32_t n = nt->n, j;
    int64_t p, nnz = nt->huser.col_ptr[n];
    double sum = 0.0;
    int32_t nfree = 0;
    infl_status st;
    memset(nt->huser.values, 0, sizeof(double) * (size_t)(nnz > 0 ? nnz : 1));
    st = pr->hessian(pr->user, x, &nt->huser);
    if (st) return st;
    if (nt->user_to_full) {
        memset(nt->hfull.values, 0, sizeof(double) * (size_t)nt->hfull.col_ptr[n]);
        for (p = 0; p < nnz; p++) nt->hfull.values[nt->user_to_full[p]] = nt->huser.values[p];
    }
    for (j = 0; j < n; j++) {
        for (p = nt->hfull.col_ptr[j]; p < nt->hfull.col_ptr[j + 1]; p++) {
            int32_t i = nt->hfull.row_index[p];
            double hv = nt->hfull.values[p];
            if (!isfinite(hv))
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: Hessian entry (%d, %d) = %g is not finite",
                                   (int)i, (int)j, hv);
            if (nt->fixed && (nt->fixed[i] || nt->fixed[j])) nt->hfull.values[p] = i == j ? 1.0 : 0.0;
        }
        if (!nt->fixed || !nt->fixed[j]) {
            sum += fabs(nt->hfull.values[nt->diag[j]]);
            nfree++;
        }
    }
    *scale = (nfree > 0 && sum > 0.0 && isfinite(sum)) ? sum / nfree : 1.0;
    return INFL_OK;
}

static double infl__nt_free_norm(const infl__nt *nt, double *g) {
    int32_t j;
    double s = 0.0;
    for (j = 0; j < nt->n; j++) {
        if (nt->fixed && nt->fixed[j]) g[j] = 0.0;
        s += g[j] * g[j];
    }
    return sqrt(s);
}

static double infl__nt_energy(const infl_newton_problem *pr, const double *x, double *g,
                              infl_newton_result *res) {
    double t0 = infl__seconds(), e = pr->energy(pr->user, x, g);
    res->energy_seconds += infl__seconds() - t0;
    res->energy_evals++;
    return e;
}

/* Direction of most negative curvature by inverse iteration with the shifted factor
   (converges to the eigenvector of the smallest eigenvalue of H + tau s I, the most
   negative one of H). Returns its Rayleigh quotient v^T H v (v unit, in nt->v). */
static infl_status infl__nt_negative_curvature(infl_ctx *ctx, infl__nt *nt, double *lambda) {
    int32_t n = nt->n, j;
    int it;
    double prev = 0.0, lam = 0.0;
    infl_status st;
    for (j = 0; j < n; j++) nt->v[j] = (nt->fixed && nt->fixed[j]) ? 0.0 : 1.0 + 0.1 * (double)(j % 7);
    for (it = 0; it < 50; it++) {
        double norm = 0.0;
        st = infl_cholesky_solve(ctx, nt->chol, 1, nt->v, nt->v);
        if (st) return st;
        for (j = 0; j < n; j++) {
            if (nt->fixed && nt->fixed[j]) nt->v[j] = 0.0;
            norm += nt->v[j] * nt->v[j];
        }
        norm = sqrt(norm);
        if (!(norm > 0.0) || !isfinite(norm)) break;
        for (j = 0; j < n; j++) nt->v[j] /= norm;
        infl_sparse_matvec(&nt->hfull, nt->v, nt->gt);
        lam = 0.0;
        for (j = 0; j < n; j++) lam += nt->v[j] * nt->gt[j];
        if (it > 0 && fabs(lam - prev) <= 1e-6 * fabs(lam)) break;
        prev = lam;
    }
    *lambda = lam;
    return INFL_OK;
}

infl_status infl_newton(infl_ctx *ctx, const infl_newton_problem *problem, double *x,
                        const infl_newton_opts *opts, infl_newton_result *result) {
    infl_newton_opts o;
    infl_newton_result res;
    infl__nt nt;
    infl_status st;
    infl_cholesky_opts copts;
    double t_start = infl__seconds(), energy, gnorm, tol, beta, beta_min, scale = 1.0, tau = 0.0, t0;
    int32_t n, j;
    int gd_run = 0, reason = -1;
    memset(&res, 0, sizeof res);
    memset(&nt, 0, sizeof nt);
    if (result) memset(result, 0, sizeof *result);
    if (opts) o = *opts;
    else infl_newton_defaults(&o);
    if (!o.stage) o.stage = "newton";
    st = infl__nt_check_problem(ctx, problem, x);
    if (st) return st;
    if (o.max_iter < 0 || !(o.grad_tol >= 0.0) || !(o.grad_tol_rel >= 0.0) || !(o.beta > 0.0) ||
        !(o.armijo_c1 > 0.0 && o.armijo_c1 < 1.0) || o.max_backtrack < 1 || o.gd_fallback_steps < 0)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "newton: bad options (max_iter %d, grad_tol %g, beta %g, c1 %g, max_backtrack %d)",
                           o.max_iter, o.grad_tol, o.beta, o.armijo_c1, o.max_backtrack);
    n = problem->num_vars;
    nt.n = n;
    nt.fixed = problem->fixed;
    st = infl__nt_setup(ctx, &nt, problem->hessian_pattern);
    if (st) { infl__nt_free(ctx, &nt); return st; }
    energy = infl__nt_energy(problem, x, nt.g, &res);
    gnorm = infl__nt_free_norm(&nt, nt.g);
    if (!isfinite(energy) || !isfinite(gnorm)) {
        infl__nt_free(ctx, &nt);
        if (result) { res.reason = INFL_NEWTON_ENERGY_NOT_FINITE; res.energy = energy; *result = res; }
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "newton: energy (%g) or gradient not finite at the start", energy);
    }
    res.grad_norm_initial = gnorm;
    tol = fmax(o.grad_tol, o.grad_tol_rel * gnorm);
    beta = o.beta;
    beta_min = o.beta_min > 0.0 ? o.beta_min : fmin(beta, 1e-10);
    infl_cholesky_defaults(&copts);
    copts.ordering = o.ordering;
    for (;;) {
        double gd, dnorm, alpha;
        int accepted = 0, k, use_gd;
        st = infl__progress(ctx, o.stage, o.max_iter > 0 ? (double)res.iterations / o.max_iter : 1.0);
        if (st) { reason = INFL_NEWTON_CANCELLED; break; }
        /* ---- Hessian and its (shifted) factorization */
        t0 = infl__seconds();
        st = infl__nt_assemble(ctx, &nt, problem, x, &scale);
        res.assembly_seconds += infl__seconds() - t0;
        res.hessian_evals++;
        if (st) { reason = INFL_NEWTON_ERROR; break; }
        t0 = infl__seconds();
        if (!nt.chol) st = infl_cholesky_analyze(ctx, &nt.hfull, &copts, &nt.chol);
        tau = 0.0;
        while (st == INFL_OK) {
            st = infl_cholesky_factor(ctx, nt.chol, &nt.hfull, tau * scale);
            res.factorizations++;
            if (st != INFL_ERR_NOT_POSITIVE_DEFINITE) break;
            res.failed_factorizations++;
            tau = fmax(4.0 * tau, beta);
            beta = fmax(tau / 2.0, beta_min);
            if (tau > INFL__NT_TAU_MAX) break;
            st = INFL_OK;
        }
        res.factor_seconds += infl__seconds() - t0;
        if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) { reason = INFL_NEWTON_NOT_POSITIVE_DEFINITE; st = INFL_OK; break; }
        if (st) { reason = INFL_NEWTON_ERROR; break; }
        res.hessian_positive_definite = tau == 0.0;
        res.tau = tau;
        if (tau == 0.0 && gnorm <= tol) { reason = INFL_NEWTON_CONVERGED; break; }
        if (res.iterations >= o.max_iter) { reason = INFL_NEWTON_ITERATION_LIMIT; break; }
        /* ---- Newton step (H + tau s I) d = -g, d = 0 on fixed variables */
        t0 = infl__seconds();
        for (j = 0; j < n; j++) nt.d[j] = -nt.g[j];
        st = infl_cholesky_solve(ctx, nt.chol, 1, nt.d, nt.d);
        res.solve_seconds += infl__seconds() - t0;
        if (st) { reason = INFL_NEWTON_ERROR; break; }
        dnorm = 0.0;
        for (j = 0; j < n; j++) {
            if (nt.fixed && nt.fixed[j]) nt.d[j] = 0.0;
            dnorm += nt.d[j] * nt.d[j];
        }
        dnorm = sqrt(dnorm);
        if (o.negative_curvature && tau > 0.0 && gnorm < 100.0 * o.grad_tol) {
            double lambda = 0.0, vg = 0.0, len;
            t0 = infl__seconds();
            st = infl__nt_negative_curvature(ctx, &nt, &lambda);
            res.solve_seconds += infl__seconds() - t0;
            if (st) { reason = INFL_NEWTON_ERROR; break; }
            if (lambda < 0.0) {
                for (j = 0; j < n; j++) vg += nt.v[j] * nt.g[j];
                len = dnorm > 0.0 ? dnorm : 1.0;
                if (vg > 0.0) len = -len;
                for (j = 0; j < n; j++) nt.d[j] += len * nt.v[j];
                res.negative_curvature_steps++;
                dnorm = 0.0;
                for (j = 0; j < n; j++) dnorm += nt.d[j] * nt.d[j];
                dnorm = sqrt(dnorm);
            }
        }
        /* ---- backtracking Armijo; gradient descent of the same length if it fails */
        for (use_gd = 0; use_gd <= 1 && !accepted; use_gd++) {
            if (use_gd) {
                if (gd_run >= o.gd_fallback_steps || !(gnorm > 0.0)) break;
                for (j = 0; j < n; j++) nt.d[j] = -nt.g[j] * (dnorm > 0.0 && isfinite(dnorm) ? dnorm / gnorm : 1.0);
            }
            gd = 0.0;
            for (j = 0; j < n; j++) gd += nt.g[j] * nt.d[j];
            if (!(gd < 0.0)) continue;   /* not a descent direction: try the gradient */
            alpha = 1.0;
            for (k = 0; k < o.max_backtrack; k++, alpha *= 0.5) {
                double et;
                for (j = 0; j < n; j++) nt.xt[j] = x[j] + alpha * nt.d[j];
                et = infl__nt_energy(problem, nt.xt, nt.gt, &res);
                if (!isfinite(et)) continue;  /* outside the energy's domain: rejected */
                if (et <= energy + o.armijo_c1 * alpha * gd ||
                    (fabs(o.armijo_c1 * alpha * gd) < 1e-8 * fabs(energy) && et - energy < 1e-10 * fabs(energy))) {
                    double gtn;
                    memcpy(nt.dn, nt.gt, sizeof(double) * (size_t)n);
                    gtn = infl__nt_free_norm(&nt, nt.dn);
                    if (!isfinite(gtn)) continue;
                    accepted = 1;
                    memcpy(x, nt.xt, sizeof(double) * (size_t)n);
                    memcpy(nt.g, nt.dn, sizeof(double) * (size_t)n);
                    energy = et;
                    gnorm = gtn;
                    break;
                }
            }
            if (accepted) {
                if (use_gd) { gd_run++; res.gd_steps++; }
                else gd_run = 0;
            }
        }
        if (!accepted) { reason = INFL_NEWTON_LINE_SEARCH_FAILED; break; }
        res.iterations++;
        if (o.callback && o.callback(o.callback_user, res.iterations, x, energy, gnorm)) {
            reason = INFL_NEWTON_CANCELLED;
            st = INFL_ERR_CANCELLED;
            break;
        }
    }
    res.reason = reason;
    res.energy = energy;
    res.grad_norm = gnorm;
    res.beta = beta;
    infl__nt_free(ctx, &nt);
    res.total_seconds = infl__seconds() - t_start;
    if (result) *result = res;
    if (reason == INFL_NEWTON_CONVERGED) return INFL_OK;
    if (reason == INFL_NEWTON_CANCELLED) return st ? st : INFL_ERR_CANCELLED;
    if (reason == INFL_NEWTON_ERROR) return st;
    return infl__error(ctx, INFL_ERR_NOT_CONVERGED,
                       "newton: %s after %d iterations (|g_free| = %g, tolerance %g, tau = %g)",
                       reason == INFL_NEWTON_ITERATION_LIMIT ? "iteration limit" :
                       reason == INFL_NEWTON_LINE_SEARCH_FAILED ? "line search failed" : "Hessian shift overflow",
                       res.iterations, gnorm, tol, tau);
}
