/* db — the family-specific part of sampling: parameter names and bounds from the
   pattern family, each sample through the homogenization of that family's cell. */
#include "db.h"

infl_status infl__db_sample_family(infl_ctx *ctx, const char *family, const infl_db_sample_opts *opts,
                                   infl_database *out) {
    (void)opts;
    (void)out;
    return infl__error(ctx, INFL_ERR_UNSUPPORTED,
                       "database: sampling family '%s' needs the pattern families of the homogenization stage, "
                       "which are not in this build yet", family);
}
