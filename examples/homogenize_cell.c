/* Embedding example: homogenized properties of one cell of a pattern family.
     homogenize_cell [FAMILY] [PARAM...]      (default: cosine 0.3) */
#include "../inflatable.h"
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    infl_ctx *ctx = NULL;
    const infl_pattern_family *family = infl_pattern_family_find(argc > 1 ? argv[1] : "cosine");
    double params[INFL_PATTERN_MAX_PARAMS];
    infl_homog_opts opts;
    infl_homog_result r;
    infl_status st;
    int k;
    if (!family) { fprintf(stderr, "unknown family\n"); return 2; }
    for (k = 0; k < family->num_params; k++) params[k] = argc > 2 + k ? atof(argv[2 + k]) : family->defaults[k];
    if (argc <= 1) params[0] = 0.3;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    infl_homog_opts_defaults(&opts);   /* h = 5 mm, 300 kPa, E = 300 MPa, t = 0.075 mm */
    opts.resolution = 1.0 / 16;        /* a coarser mesh than the default h/25, for speed */
    st = infl_homogenize_cell(ctx, family, params, &opts, &r);
    if (st == INFL_OK)
        printf("%s: s = (%.4f, %.4f), bending %.3g..%.3g N mm, stretching %.3g..%.3g N/mm, planar %d\n",
               family->name, r.s[0], r.s[1], r.kb_min, r.kb_max, r.ks_min, r.ks_max, r.planar);
    else
        fprintf(stderr, "%s: %s\n", infl_status_string(st), infl_ctx_message(ctx));
    infl_ctx_destroy(ctx);
    return st == INFL_OK ? 0 : 1;
}
