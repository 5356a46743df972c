/* db — the sampling driver: every grid sample of one shard, as independent tasks
   on the context's threads (each with its own single-threaded child context),
   with progress on the caller's thread and cancellation. */
#include "db.h"
#include <stdatomic.h>
#include <string.h>

typedef struct infl__db_grid_job {
    infl_ctx *ctx;
    infl_database *db;
    infl__db_sampler_fn sampler;
    void *user;
    int64_t *todo;             /* sample indices of this shard */
    int64_t num_todo;
    infl_ctx **children;       /* one per worker */
    atomic_llong done;
    atomic_int cancelled;
    atomic_int failed_hard;    /* out of memory etc.: stop */
    infl_status hard_status;
    char hard_message[512];
} infl__db_grid_job;

static void infl__db_grid_task(void *user, int64_t t, int worker) {
    infl__db_grid_job *job = (infl__db_grid_job *)user;
    infl_database *db = job->db;
    int64_t index = job->todo[t], r = index;
    double params[INFL_DB_MAX_PARAMS] = {0, 0, 0};
    infl_db_sample sample;
    infl_status st;
    int k;
    if (atomic_load(&job->cancelled) || atomic_load(&job->failed_hard)) return;
    for (k = 0; k < db->num_params; k++) {
        params[k] = infl_database_param_value(db, k, (int32_t)(r % db->counts[k]));
        r /= db->counts[k];
    }
    memset(&sample, 0, sizeof sample);
    st = job->sampler(job->user, job->children[worker], params, &sample);
    if (st == INFL_ERR_NO_MEMORY || st == INFL_ERR_CANCELLED) {
        if (!atomic_exchange(&job->failed_hard, 1)) {
            job->hard_status = st;
            snprintf(job->hard_message, sizeof job->hard_message, "%s", infl_ctx_message(job->children[worker]));
        }
        return;
    }
    if (st != INFL_OK) {
        /* a cell that cannot be solved is data, not an error: flag it */
        memset(&sample, 0, sizeof sample);
        sample.flags = INFL_DB_FAILED;
    }
    sample.flags &= ~INFL_DB_MISSING;
    db->samples[index] = sample;
    atomic_fetch_add(&job->done, 1);
    if (worker == 0 && job->ctx) {
        double fraction = (double)atomic_load(&job->done) / (double)job->num_todo;
        if (infl__progress(job->ctx, "database", fraction) != INFL_OK) atomic_store(&job->cancelled, 1);
    }
}

infl_status infl__db_sample_grid(infl_ctx *ctx, infl_database *db, int num_threads, infl__db_sampler_fn sampler,
                                 void *user) {
    infl__db_grid_job job;
    infl_status st = INFL_OK;
    int64_t k;
    int w, workers = infl__num_threads(ctx); /* worker indices of the pool */
    (void)num_threads;
    memset(&job, 0, sizeof job);
    job.ctx = ctx;
    job.db = db;
    job.sampler = sampler;
    job.user = user;
    atomic_init(&job.done, 0);
    atomic_init(&job.cancelled, 0);
    atomic_init(&job.failed_hard, 0);
    job.todo = INFL__NEW(ctx, int64_t, db->num_samples);
    job.children = INFL__NEW(ctx, infl_ctx *, workers);
    if (!job.todo || !job.children) {
        st = infl__no_memory(ctx, "database sampling");
        goto done;
    }
    for (k = 0; k < db->num_samples; k++) {
        db->samples[k].flags = INFL_DB_MISSING;
        if (k % db->shard_count == db->shard_index) job.todo[job.num_todo++] = k;
    }
    for (w = 0; w < workers; w++) {
        st = infl__ctx_create_child(ctx, &job.children[w]);
        if (st != INFL_OK) goto done;
    }
    st = infl__progress(ctx, "database", 0.0);
    if (st != INFL_OK) goto done;
    infl__parallel_tasks(ctx, job.num_todo, infl__db_grid_task, &job);
    if (atomic_load(&job.failed_hard)) {
        st = infl__error(ctx, job.hard_status, "database sampling stopped: %s", job.hard_message);
    } else if (atomic_load(&job.cancelled)) {
        st = infl__error(ctx, INFL_ERR_CANCELLED, "database: cancelled by the progress callback");
    } else {
        st = infl__progress(ctx, "database", 1.0);
    }
done:
    if (job.children)
        for (w = 0; w < workers; w++) infl_ctx_destroy(job.children[w]);
    infl__free(ctx, job.children);
    infl__free(ctx, job.todo);
    return st;
}
