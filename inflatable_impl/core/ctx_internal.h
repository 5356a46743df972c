/* core — the context struct; visible to core files only. */
#ifndef INFL_CTX_INTERNAL_H
#define INFL_CTX_INTERNAL_H
#include "core.h"
#include <pthread.h>
#include <stdatomic.h>

typedef struct infl__pool {
    pthread_t *threads;
    int num_workers;               /* threads besides the caller */
    pthread_mutex_t mutex;
    pthread_cond_t wake, done;
    uint64_t generation;
    int shutdown;
    int active;                    /* workers still running the current job */
    infl__range_fn fn;
    void *user;
    int64_t n, chunk;
    atomic_llong next;
} infl__pool;

struct infl_ctx {
    void *(*malloc_fn)(void *user, size_t size);
    void *(*realloc_fn)(void *user, void *ptr, size_t size);
    void (*free_fn)(void *user, void *ptr);
    void *alloc_user;
    int num_threads;
    infl_progress_fn progress;
    void *progress_user;
    char message[2048];
    infl__pool *pool;              /* created on first parallel use */
    atomic_int in_parallel;        /* nesting guard */
    pthread_mutex_t message_mutex; /* workers may report errors */
};

void infl__pool_destroy(infl_ctx *ctx);
#endif
