/* db — sampling a pattern family: the grid header from the family's parameters
   and bounds, then one homogenization per sample (paper §7). */
#include "db.h"
#include <math.h>
#include <string.h>

void infl_db_sample_defaults(infl_db_sample_opts *opts) {
    int k;
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    for (k = 0; k < INFL_DB_MAX_PARAMS; k++) {
        opts->lower[k] = NAN;
        opts->upper[k] = NAN;
    }
    opts->shard_index = 0;
    opts->shard_count = 1;
    opts->cell_size_mm = 5.0;
    opts->pressure_kpa = 300.0;
    opts->young_mpa = 300.0;
    opts->thickness_mm = 0.075;
    opts->resolution = 0;
}

/* Set by db_sample_family.c once the pattern families exist. */
infl_status infl__db_sample_family(infl_ctx *ctx, const char *family, const infl_db_sample_opts *opts,
                                   infl_database *out);

infl_status infl_database_sample(infl_ctx *ctx, const char *family, const infl_db_sample_opts *opts,
                                 infl_database *out) {
    infl_db_sample_opts defaults;
    if (!ctx || !family || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (!opts) {
        infl_db_sample_defaults(&defaults);
        opts = &defaults;
    }
    if (opts->shard_count < 1 || opts->shard_index < 0 || opts->shard_index >= opts->shard_count)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: shard %d/%d is not valid", (int)opts->shard_index,
                           (int)opts->shard_count);
    if (!(opts->cell_size_mm > 0 && opts->pressure_kpa > 0 && opts->young_mpa > 0 && opts->thickness_mm > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: cell size, pressure and material must be positive");
    return infl__db_sample_family(ctx, family, opts, out);
}
