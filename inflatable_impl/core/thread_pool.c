/* core — a small persistent thread pool per context (pthreads), created on first
   use. Work is a range [0, n) handed out in chunks through an atomic counter. */
#include "ctx_internal.h"
#include <string.h>

typedef struct infl__worker_arg {
    infl_ctx *ctx;
    int index;
} infl__worker_arg;

static void infl__pool_run_chunks(infl__pool *pool, int worker) {
    for (;;) {
        int64_t begin = (int64_t)atomic_fetch_add(&pool->next, (long long)pool->chunk);
        int64_t end;
        if (begin >= pool->n) break;
        end = begin + pool->chunk;
        if (end > pool->n) end = pool->n;
        pool->fn(pool->user, begin, end, worker);
    }
}

static void *infl__pool_worker(void *arg) {
    infl__pool *pool;
    int index;
    uint64_t seen = 0;
    {
        infl__worker_arg *wa = (infl__worker_arg *)arg;
        pool = wa->ctx->pool;
        index = wa->index;
    }
    for (;;) {
        pthread_mutex_lock(&pool->mutex);
        while (!pool->shutdown && pool->generation == seen) pthread_cond_wait(&pool->wake, &pool->mutex);
        if (pool->shutdown) {
            pthread_mutex_unlock(&pool->mutex);
            break;
        }
        seen = pool->generation;
        pthread_mutex_unlock(&pool->mutex);
        infl__pool_run_chunks(pool, index);
        pthread_mutex_lock(&pool->mutex);
        if (--pool->active == 0) pthread_cond_signal(&pool->done);
        pthread_mutex_unlock(&pool->mutex);
    }
    return NULL;
}

static int infl__pool_create(infl_ctx *ctx) {
    infl__pool *pool;
    infl__worker_arg *args;
    int i, want = ctx->num_threads - 1;
    if (want <= 0) return 0;
    pool = INFL__NEW(ctx, infl__pool, 1);
    if (!pool) return 0;
    pool->threads = INFL__NEW(ctx, pthread_t, want);
    args = INFL__NEW(ctx, infl__worker_arg, want);
    if (!pool->threads || !args) {
        infl__free(ctx, pool->threads);
        infl__free(ctx, args);
        infl__free(ctx, pool);
        return 0;
    }
    pthread_mutex_init(&pool->mutex, NULL);
    pthread_cond_init(&pool->wake, NULL);
    pthread_cond_init(&pool->done, NULL);
    atomic_init(&pool->next, 0);
    ctx->pool = pool;
    for (i = 0; i < want; i++) {
        args[i].ctx = ctx;
        args[i].index = i + 1;
        if (pthread_create(&pool->threads[i], NULL, infl__pool_worker, &args[i]) != 0) break;
        pool->num_workers++;
    }
    /* The workers copied their arguments before the first wait only if they ran;
       wait until every started worker has read its argument by a barrier job. */
    if (pool->num_workers > 0) {
        pthread_mutex_lock(&pool->mutex);
        pool->n = 0;
        pool->chunk = 1;
        pool->fn = NULL;
        atomic_store(&pool->next, 0);
        pool->active = pool->num_workers;
        pool->generation++;
        pthread_cond_broadcast(&pool->wake);
        while (pool->active > 0) pthread_cond_wait(&pool->done, &pool->mutex);
        pthread_mutex_unlock(&pool->mutex);
    }
    infl__free(ctx, args);
    if (pool->num_workers == 0) {
        infl__pool_destroy(ctx);
        return 0;
    }
    return 1;
}

void infl__pool_destroy(infl_ctx *ctx) {
    infl__pool *pool = ctx->pool;
    int i;
    if (!pool) return;
    pthread_mutex_lock(&pool->mutex);
    pool->shutdown = 1;
    pthread_cond_broadcast(&pool->wake);
    pthread_mutex_unlock(&pool->mutex);
    for (i = 0; i < pool->num_workers; i++) pthread_join(pool->threads[i], NULL);
    pthread_mutex_destroy(&pool->mutex);
    pthread_cond_destroy(&pool->wake);
    pthread_cond_destroy(&pool->done);
    infl__free(ctx, pool->threads);
    infl__free(ctx, pool);
    ctx->pool = NULL;
}

/* Run fn over [0, n) in chunks of `chunk` (0: balanced, at least grain) on the pool,
   or inline when single-threaded, nested, or the pool cannot start. */
static void infl__dispatch(infl_ctx *ctx, int64_t n, int64_t grain, int64_t chunk,
                           infl__range_fn fn, void *user) {
    infl__pool *pool;
    int expected = 0;
    if (n <= 0) return;
    if (grain < 1) grain = 1;
    if (ctx->num_threads <= 1 || n <= grain ||
        !atomic_compare_exchange_strong(&ctx->in_parallel, &expected, 1)) {
        fn(user, 0, n, 0);
        return;
    }
    if (!ctx->pool && !infl__pool_create(ctx)) {
        atomic_store(&ctx->in_parallel, 0);
        fn(user, 0, n, 0);
        return;
    }
    pool = ctx->pool;
    if (chunk <= 0) {
        /* about 4 chunks per thread for balance, never below grain */
        chunk = n / (int64_t)(4 * (pool->num_workers + 1));
        if (chunk < grain) chunk = grain;
    }
    pthread_mutex_lock(&pool->mutex);
    pool->fn = fn;
    pool->user = user;
    pool->n = n;
    pool->chunk = chunk;
    atomic_store(&pool->next, 0);
    pool->active = pool->num_workers;
    pool->generation++;
    pthread_cond_broadcast(&pool->wake);
    pthread_mutex_unlock(&pool->mutex);
    infl__pool_run_chunks(pool, 0);
    pthread_mutex_lock(&pool->mutex);
    while (pool->active > 0) pthread_cond_wait(&pool->done, &pool->mutex);
    pthread_mutex_unlock(&pool->mutex);
    atomic_store(&ctx->in_parallel, 0);
}

void infl__parallel_for(infl_ctx *ctx, int64_t n, int64_t grain, infl__range_fn fn, void *user) {
    infl__dispatch(ctx, n, grain, 0, fn, user);
}

typedef struct infl__task_adapter {
    infl__task_fn task;
    void *user;
} infl__task_adapter;

static void infl__run_task_range(void *user, int64_t begin, int64_t end, int worker) {
    infl__task_adapter *a = (infl__task_adapter *)user;
    int64_t i;
    for (i = begin; i < end; i++) a->task(a->user, i, worker);
}

void infl__parallel_tasks(infl_ctx *ctx, int64_t count, infl__task_fn task, void *user) {
    infl__task_adapter a;
    a.task = task;
    a.user = user;
    infl__dispatch(ctx, count, 1, 1, infl__run_task_range, &a);
}
