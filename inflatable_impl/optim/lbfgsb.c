/* L-BFGS-B (placeholder until the implementation lands). */
void infl_lbfgsb_defaults(infl_lbfgsb_opts *opts) {
    opts->m = 10; opts->factr = 1e7; opts->pgtol = 1e-5; opts->max_iter = 15000; opts->max_eval = 15000;
}
infl_status infl_lbfgsb(infl_ctx *ctx, int n, double *x, const double *lower, const double *upper,
                        infl_objective_fn fn, void *user, const infl_lbfgsb_opts *opts,
                        infl_lbfgsb_result *result) {
    (void)n; (void)x; (void)lower; (void)upper; (void)fn; (void)user; (void)opts; (void)result;
    return infl__error(ctx, INFL_ERR_UNSUPPORTED, "lbfgsb: not implemented yet");
}
infl_status infl_check_gradient(infl_ctx *ctx, int n, const double *x, infl_objective_fn fn,
                                void *user, double h, double *max_rel_err, int *worst_index) {
    (void)n; (void)x; (void)fn; (void)user; (void)h; (void)max_rel_err; (void)worst_index;
    return infl__error(ctx, INFL_ERR_UNSUPPORTED, "check_gradient: not implemented yet");
}
