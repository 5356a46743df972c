/* Newton's method for equilibria (placeholder until the implementation lands). */
void infl_newton_defaults(infl_newton_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->max_iter = 100;
    opts->grad_tol = 1e-8;
    opts->beta = 1e-4;
    opts->armijo_c1 = 1e-2;
    opts->max_backtrack = 25;
    opts->gd_fallback_steps = 3;
    opts->stage = "newton";
}
infl_status infl_newton(infl_ctx *ctx, const infl_newton_problem *problem, double *x,
                        const infl_newton_opts *opts, infl_newton_result *result) {
    (void)problem; (void)x; (void)opts; (void)result;
    return infl__error(ctx, INFL_ERR_UNSUPPORTED, "newton: not implemented yet");
}
