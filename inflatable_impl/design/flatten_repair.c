/* design — repair of an overlapping flattening (placeholder: reports only). */
#include "design.h"

void infl_repair_defaults(infl_repair_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->max_iterations = 500;
    opts->separation = 0.25;
}

infl_status infl_flat_repair(infl_ctx *ctx, const infl_mesh *target, const infl_stretch_hull *hull,
                             const infl_repair_opts *opts, double *uv, infl_overlap_report *after) {
    (void)hull;
    (void)opts;
    return infl_flat_overlap_check(ctx, target, uv, after);
}
