/* optim — public part: L-BFGS-B and the Newton solver for equilibria.
   Included by inflatable.h; do not include directly. See doc/optim.md. */

/* ---------------------------------------------------------------- L-BFGS-B
   Minimize f(x) subject to lower <= x <= upper (either bound may be
   -INFINITY / INFINITY; lower/upper NULL = unbounded; lower[i] == upper[i] fixes x[i]).
   fn returns f and writes the gradient. Byrd, Lu, Nocedal, Zhu (1995) with the
   Morales-Nocedal (2011) subspace step. x is the start (projected onto the box when
   outside it) and receives the best point found. Every x given to fn lies in the box.
   fn may return NaN/Inf (or a non-finite gradient): the trial step is rejected and the
   line search backtracks.
   Returns INFL_OK when it stopped (converged, or an iteration/evaluation limit, or the
   line search could not improve any more: result->converged tells which), INFL_ERR_CANCELLED
   when the context's progress callback cancels (x = best point so far),
   INFL_ERR_INVALID_ARGUMENT for n < 1, NULL x/fn, lower > upper, NaN start or bounds,
   or a non-finite f at the start (x untouched), INFL_ERR_NO_MEMORY. */
typedef double (*infl_objective_fn)(void *user, const double *x, double *grad);
typedef struct {
    int m;            /* memory, default 10 */
    double factr;     /* stop when (f_k - f_{k+1}) / max(|f_k|,|f_{k+1}|,1) <= factr * eps, default 1e7 */
    double pgtol;     /* stop when max |projected gradient| <= pgtol, default 1e-5 */
    int max_iter;     /* default 15000 */
    int max_eval;     /* default 15000 */
} infl_lbfgsb_opts;
typedef struct {
    double f, proj_grad_norm;
    int iterations, evaluations;
    int converged;    /* 1 when a stopping test (factr or pgtol) held */
    /* added fields */
    int stop_reason;  /* infl_lbfgsb_stop */
    int restarts;     /* memory refreshed after a line-search failure or a singular matrix */
    int skipped_updates; /* pairs skipped by the curvature test */
    int cauchy_segments; /* segments explored by the Cauchy point searches, summed */
    double fn_seconds;   /* time inside fn */
    double total_seconds;/* time of the whole call; total - fn = the solver's own work */
} infl_lbfgsb_result;
typedef enum infl_lbfgsb_stop {
    INFL_LBFGSB_PGTOL = 0,    /* max |projected gradient| <= pgtol */
    INFL_LBFGSB_FACTR,        /* relative reduction of f <= factr * eps */
    INFL_LBFGSB_MAX_ITER,
    INFL_LBFGSB_MAX_EVAL,
    INFL_LBFGSB_LINE_SEARCH,  /* the line search failed with a fresh memory (no progress possible) */
    INFL_LBFGSB_CANCELLED
} infl_lbfgsb_stop;
void infl_lbfgsb_defaults(infl_lbfgsb_opts *opts);
infl_status infl_lbfgsb(infl_ctx *ctx, int n, double *x, const double *lower, const double *upper,
                        infl_objective_fn fn, void *user, const infl_lbfgsb_opts *opts,
                        infl_lbfgsb_result *result);

/* Finite-difference gradient check for users of L-BFGS-B and Newton: compares fn's
   gradient at x with central differences of step h (h <= 0: 1e-6 * max(1, |x_i|)) in every
   coordinate. *max_rel_err = max_i |g_i - fd_i| / max(|g_i|, |fd_i|, 1e-3 * ||g||_inf, 1e-12);
   if worst_index != NULL it receives the worst coordinate. x is not modified.
   Costs 2n + 1 evaluations. */
infl_status infl_check_gradient(infl_ctx *ctx, int n, const double *x, infl_objective_fn fn,
                                void *user, double h, double *max_rel_err, int *worst_index);

/* ---------------------------------------------------------------- Newton
   Newton's method for equilibria (minimizers of an energy) with a sparse Hessian:
   each iteration factors H + tau * s * I (s = mean |diagonal of H| over free variables,
   1 if zero) with the supernodal Cholesky (analysis once), tau = 0 first; when the
   factorization fails tau <- max(4 tau, beta), beta <- max(tau / 2, beta_min) (beta
   persists across iterations, so it decays after successes). Backtracking Armijo line
   search (c1, halving, max_backtrack tries); if it fails, a gradient-descent step of the
   same length (at most gd_fallback_steps in a row). Fixed variables keep their value:
   their Hessian rows and columns are replaced by the identity and their step is 0.
   Converged when ||g_free||_2 <= max(grad_tol, grad_tol_rel * ||g_free(x0)||_2) and the
   Hessian at that point factored with tau = 0 (positive definite). */
typedef struct infl_newton_problem {
    int32_t num_vars;
    /* Energy at x; writes the gradient (num_vars values, the fixed ones are ignored)
       when grad != NULL. Return NaN or Inf for an x outside the energy's domain (the
       step is rejected). */
    double (*energy)(void *user, const double *x, double *grad);
    /* Write the Hessian at x into hessian, which has hessian_pattern's pattern
       (col_ptr / row_index identical; the values are zeroed before the call, so
       infl_sparse_assemble or "values[k] += ..." both work). Called at the current
       iterate (energy may have been called at other points in between). A status
       other than INFL_OK stops the solve and is returned. */
    infl_status (*hessian)(void *user, const double *x, infl_sparse *hessian);
    /* Symmetric lower pattern (symmetric = 1, row >= col), num_vars x num_vars. Missing
       diagonal entries are allowed (the solver adds them internally). */
    const infl_sparse *hessian_pattern;
    const uint8_t *fixed;               /* num_vars flags (nonzero = held at its value), may be NULL */
    void *user;
} infl_newton_problem;

typedef enum infl_newton_reason {
    INFL_NEWTON_CONVERGED = 0,          /* gradient test held with a positive definite Hessian */
    INFL_NEWTON_ITERATION_LIMIT,        /* max_iter iterations done */
    INFL_NEWTON_LINE_SEARCH_FAILED,     /* neither the Newton nor the gradient step decreased the energy */
    INFL_NEWTON_NOT_POSITIVE_DEFINITE,  /* tau exceeded 1e80 (Hessian not finite?) */
    INFL_NEWTON_CANCELLED,              /* progress callback (or opts.callback) asked to stop */
    INFL_NEWTON_ENERGY_NOT_FINITE,      /* the energy or gradient at the start is NaN / Inf */
    INFL_NEWTON_ERROR                   /* hessian callback or the Cholesky failed (see status) */
} infl_newton_reason;

typedef struct infl_newton_opts {
    int max_iter;             /* default 100 */
    double grad_tol;          /* absolute tolerance on ||g_free||_2, default 1e-8 */
    double grad_tol_rel;      /* relative to ||g_free(x0)||_2; 0 = off (default) */
    double beta;              /* initial shift (relative to s), default 1e-4 */
    double beta_min;          /* smallest beta, default min(beta, 1e-10) when <= 0 */
    double armijo_c1;         /* default 1e-2 */
    int max_backtrack;        /* default 25 */
    int gd_fallback_steps;    /* consecutive gradient-descent fallbacks allowed, default 3 */
    int negative_curvature;   /* 1: when the Hessian was indefinite and ||g_free|| < 100 grad_tol,
                                 add a negative-curvature direction (inverse iteration) to the
                                 step; default 0 */
    const char *stage;        /* progress stage name, default "newton" */
    int ordering;             /* infl_ordering for the Cholesky analysis, default INFL_ORDER_AUTO */
    /* Optional: called after every accepted step; nonzero return stops (reason CANCELLED). */
    int (*callback)(void *callback_user, int iteration, const double *x, double energy,
                    double grad_norm);
    void *callback_user;
} infl_newton_opts;

typedef struct infl_newton_result {
    int reason;                   /* infl_newton_reason */
    int iterations;               /* accepted steps */
    double energy;                /* at the returned x */
    double grad_norm;             /* ||g_free||_2 at the returned x */
    double grad_norm_initial;     /* ||g_free||_2 at x0 */
    double tau;                   /* last shift used (0: positive definite) */
    double beta;                  /* beta at the end (may be fed back as opts.beta when resuming) */
    int hessian_positive_definite;/* last factorization succeeded with tau = 0 */
    int energy_evals, hessian_evals, factorizations, failed_factorizations;
    int gd_steps;                 /* gradient-descent fallback steps taken */
    int negative_curvature_steps;
    double energy_seconds;        /* in problem->energy */
    double assembly_seconds;      /* in problem->hessian (+ fixing rows) */
    double factor_seconds;        /* analysis + numeric factorizations */
    double solve_seconds;         /* triangular solves */
    double total_seconds;
} infl_newton_result;

void infl_newton_defaults(infl_newton_opts *opts);
/* x: num_vars values, the start; receives the last accepted iterate (the energy never
   increases), also when it did not converge. Returns INFL_OK when converged,
   INFL_ERR_NOT_CONVERGED for the iteration limit / line-search failure / tau overflow
   (result->reason says which; x and result valid), INFL_ERR_CANCELLED, the hessian
   callback's or the Cholesky's error, INFL_ERR_INVALID_ARGUMENT (bad problem or a
   non-finite energy at the start; x untouched). result may be NULL. */
infl_status infl_newton(infl_ctx *ctx, const infl_newton_problem *problem, double *x,
                        const infl_newton_opts *opts, infl_newton_result *result);
