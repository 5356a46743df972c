/* db — the family-specific part of sampling: parameter names and bounds from the
   pattern family, each sample through the homogenization of that family's cell. */
#include "db.h"
#include <math.h>
#include <string.h>

typedef struct infl__db_family_job {
    const infl_pattern_family *family;
    infl_homog_opts homog;
} infl__db_family_job;

static infl_status infl__db_homog_sampler(void *user, infl_ctx *ctx, const double *params, infl_db_sample *out) {
    infl__db_family_job *job = (infl__db_family_job *)user;
    infl_homog_result r;
    infl_status st = infl_homogenize_cell(ctx, job->family, params, &job->homog, &r);
    if (st != INFL_OK) return st;
    out->s[0] = r.s[0];
    out->s[1] = r.s[1];
    out->cs[0] = r.Cs[0];
    out->cs[1] = r.Cs[4];
    out->cs[2] = r.Cs[1];
    out->cs[3] = r.Cs[8];
    out->q[0] = r.q[0];
    out->q[1] = r.q[2];
    out->q[2] = r.q[4];
    out->flags = (r.planar ? INFL_DB_PLANAR : 0) | (r.restarted ? INFL_DB_RESTARTED : 0);
    if (r.planar) { /* a planar sample must have finite properties; otherwise it failed */
        int k;
        for (k = 0; k < 2; k++)
            if (!isfinite(out->s[k]) || !(out->s[k] > 0)) out->flags = INFL_DB_FAILED;
        for (k = 0; k < 4; k++)
            if (!isfinite(out->cs[k])) out->flags = INFL_DB_FAILED;
        for (k = 0; k < 3; k++)
            if (!isfinite(out->q[k])) out->flags = INFL_DB_FAILED;
    }
    out->newton_iterations = r.newton_iterations;
    out->seconds = r.seconds;
    return INFL_OK;
}

infl_status infl__db_sample_family(infl_ctx *ctx, const char *family, const infl_db_sample_opts *opts,
                                   infl_database *out) {
    infl__db_family_job job;
    infl_database db;
    infl_status st;
    int k;
    double total = 1;
    memset(&job, 0, sizeof job);
    memset(&db, 0, sizeof db);
    job.family = infl_pattern_family_find(family);
    if (!job.family) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: unknown pattern family '%s'", family);
    if (job.family->integer_params)
        return infl__error(ctx, INFL_ERR_UNSUPPORTED,
                           "database: family '%s' has an integer (seed) parameter; it has no smooth property model",
                           family);
    infl_homog_opts_defaults(&job.homog);
    job.homog.cell_size_mm = opts->cell_size_mm;
    job.homog.pressure_kpa = opts->pressure_kpa;
    job.homog.young_mpa = opts->young_mpa;
    job.homog.thickness_mm = opts->thickness_mm;
    if (opts->resolution > 0) job.homog.resolution = 1.0 / opts->resolution;
    snprintf(db.family, sizeof db.family, "%s", job.family->name);
    db.num_params = job.family->num_params;
    for (k = 0; k < db.num_params; k++) {
        snprintf(db.param_names[k], sizeof db.param_names[k], "%s", job.family->param_names[k]);
        db.lower[k] = isnan(opts->lower[k]) ? job.family->lower[k] : opts->lower[k];
        db.upper[k] = isnan(opts->upper[k]) ? job.family->upper[k] : opts->upper[k];
        db.counts[k] = opts->counts[k] > 0 ? opts->counts[k] : 10;
        if (!(db.lower[k] >= job.family->lower[k] && db.upper[k] <= job.family->upper[k] && db.lower[k] <= db.upper[k]))
            return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "database: bounds of '%s' must lie in [%g, %g]",
                               job.family->param_names[k], job.family->lower[k], job.family->upper[k]);
        if (db.counts[k] > 1 && !(db.upper[k] > db.lower[k]))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: a grid of %d points needs lower < upper",
                               (int)db.counts[k]);
        total *= db.counts[k];
    }
    if (total > 1e7) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: grid of %.0f samples is too large", total);
    db.num_samples = (int64_t)total;
    db.young_mpa = opts->young_mpa;
    db.thickness_mm = opts->thickness_mm;
    db.cell_size_mm = opts->cell_size_mm;
    db.pressure_kpa = opts->pressure_kpa;
    db.pi = opts->pressure_kpa * 1e-3 * opts->cell_size_mm / (opts->young_mpa * opts->thickness_mm);
    db.shard_index = opts->shard_index;
    db.shard_count = opts->shard_count;
    db.samples = INFL__NEW(ctx, infl_db_sample, db.num_samples);
    if (!db.samples) return infl__no_memory(ctx, "database");
    st = infl__db_sample_grid(ctx, &db, opts->num_threads, infl__db_homog_sampler, &job);
    if (st != INFL_OK) {
        infl__free(ctx, db.samples);
        return st;
    }
    *out = db;
    return INFL_OK;
}
