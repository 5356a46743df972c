/* optim — public part: L-BFGS-B and the Newton solver for equilibria.
   Included by inflatable.h; do not include directly. */

/* L-BFGS-B: minimize f(x) subject to lower <= x <= upper (either bound may be
   -INFINITY / INFINITY; lower/upper NULL = unbounded). fn returns f and writes the gradient. */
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
} infl_lbfgsb_result;
void infl_lbfgsb_defaults(infl_lbfgsb_opts *opts);
infl_status infl_lbfgsb(infl_ctx *ctx, int n, double *x, const double *lower, const double *upper,
                        infl_objective_fn fn, void *user, const infl_lbfgsb_opts *opts,
                        infl_lbfgsb_result *result);

/* Newton solver for equilibria (draft interface; see optim/newton.c). */
typedef struct infl_newton_problem {
    int32_t num_vars;
    /* Energy at x; writes the gradient when grad != NULL. Return NaN or Inf for
       an x outside the energy's domain (the step is rejected). */
    double (*energy)(void *user, const double *x, double *grad);
    /* Write the Hessian at x into H, whose pattern is hessian_pattern's. */
    infl_status (*hessian)(void *user, const double *x, infl_sparse *hessian);
    const infl_sparse *hessian_pattern; /* symmetric (lower) pattern, num_vars x num_vars */
    const uint8_t *fixed;               /* num_vars flags (1 = held at its value), may be NULL */
    void *user;
} infl_newton_problem;
