/* core — context lifetime, allocator hooks, messages, progress, status names. */
#include "ctx_internal.h"
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *infl_status_string(infl_status status) {
    switch (status) {
    case INFL_OK: return "ok";
    case INFL_ERR_INVALID_ARGUMENT: return "invalid argument";
    case INFL_ERR_PARSE: return "parse error";
    case INFL_ERR_IO: return "i/o error";
    case INFL_ERR_NO_MEMORY: return "out of memory";
    case INFL_ERR_NOT_CONVERGED: return "not converged";
    case INFL_ERR_NOT_POSITIVE_DEFINITE: return "not positive definite";
    case INFL_ERR_CANCELLED: return "cancelled";
    case INFL_ERR_OUT_OF_BOUNDS: return "out of bounds";
    case INFL_ERR_UNSUPPORTED: return "unsupported";
    case INFL_ERR_INTERNAL: return "internal error";
    }
    return "unknown status";
}

#define INFL__STR2(x) #x
#define INFL__STR(x) INFL__STR2(x)
const char *infl_version_string(void) {
    return INFL__STR(INFL_VERSION_MAJOR) "." INFL__STR(INFL_VERSION_MINOR) "." INFL__STR(INFL_VERSION_PATCH);
}

static void *infl__libc_malloc(void *user, size_t size) { (void)user; return malloc(size); }
static void *infl__libc_realloc(void *user, void *ptr, size_t size) { (void)user; return realloc(ptr, size); }
static void infl__libc_free(void *user, void *ptr) { (void)user; free(ptr); }

void infl_ctx_config_defaults(infl_ctx_config *config) {
    if (!config) return;
    memset(config, 0, sizeof *config);
    config->num_threads = 0;
}

static int infl__cores(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1) n = 1;
    if (n > 256) n = 256;
    return (int)n;
}

infl_status infl_ctx_create(infl_ctx **out, const infl_ctx_config *config) {
    infl_ctx_config defaults;
    infl_ctx *ctx;
    if (!out) return INFL_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!config) {
        infl_ctx_config_defaults(&defaults);
        config = &defaults;
    }
    {
        int hooks = (config->malloc_fn != NULL) + (config->realloc_fn != NULL) + (config->free_fn != NULL);
        if (hooks != 0 && hooks != 3) return INFL_ERR_INVALID_ARGUMENT;
        if (config->num_threads < 0 || config->num_threads > 1024) return INFL_ERR_INVALID_ARGUMENT;
        if (hooks == 3) ctx = (infl_ctx *)config->malloc_fn(config->alloc_user, sizeof *ctx);
        else ctx = (infl_ctx *)malloc(sizeof *ctx);
        if (!ctx) return INFL_ERR_NO_MEMORY;
        memset(ctx, 0, sizeof *ctx);
        if (hooks == 3) {
            ctx->malloc_fn = config->malloc_fn;
            ctx->realloc_fn = config->realloc_fn;
            ctx->free_fn = config->free_fn;
            ctx->alloc_user = config->alloc_user;
        } else {
            ctx->malloc_fn = infl__libc_malloc;
            ctx->realloc_fn = infl__libc_realloc;
            ctx->free_fn = infl__libc_free;
        }
    }
    ctx->num_threads = config->num_threads > 0 ? config->num_threads : infl__cores();
    ctx->progress = config->progress;
    ctx->progress_user = config->progress_user;
    atomic_init(&ctx->in_parallel, 0);
    pthread_mutex_init(&ctx->message_mutex, NULL);
    *out = ctx;
    return INFL_OK;
}

void infl_ctx_destroy(infl_ctx *ctx) {
    if (!ctx) return;
    infl__pool_destroy(ctx);
    pthread_mutex_destroy(&ctx->message_mutex);
    ctx->free_fn(ctx->alloc_user, ctx);
}

const char *infl_ctx_message(const infl_ctx *ctx) { return ctx ? ctx->message : ""; }
int infl_ctx_num_threads(const infl_ctx *ctx) { return ctx ? ctx->num_threads : 1; }
int infl__num_threads(const infl_ctx *ctx) { return ctx ? ctx->num_threads : 1; }

void infl_ctx_set_progress(infl_ctx *ctx, infl_progress_fn progress, void *user) {
    if (!ctx) return;
    ctx->progress = progress;
    ctx->progress_user = user;
}

void *infl__alloc(infl_ctx *ctx, size_t size) {
    if (size == 0) size = 1;
    return ctx->malloc_fn(ctx->alloc_user, size);
}
void *infl__calloc(infl_ctx *ctx, size_t count, size_t size) {
    void *p;
    if (size != 0 && count > ((size_t)-1) / 4 / size) return NULL;
    p = infl__alloc(ctx, count * size);
    if (p && count && size) memset(p, 0, count * size);
    return p;
}
void *infl__realloc(infl_ctx *ctx, void *ptr, size_t size) {
    if (size == 0) size = 1;
    return ctx->realloc_fn(ctx->alloc_user, ptr, size);
}
void infl__free(infl_ctx *ctx, void *ptr) {
    if (ptr) ctx->free_fn(ctx->alloc_user, ptr);
}
void *infl_malloc(infl_ctx *ctx, size_t size) { return ctx ? infl__alloc(ctx, size) : NULL; }
void *infl_realloc(infl_ctx *ctx, void *ptr, size_t size) { return ctx ? infl__realloc(ctx, ptr, size) : NULL; }
void infl_free(infl_ctx *ctx, void *ptr) { if (ctx) infl__free(ctx, ptr); }

int infl__grow(infl_ctx *ctx, void **array, size_t elem, size_t *cap, size_t need) {
    size_t new_cap;
    void *p;
    if (need <= *cap) return 1;
    new_cap = *cap ? *cap : 16;
    while (new_cap < need) {
        if (new_cap > ((size_t)-1) / 8 / (elem ? elem : 1)) return 0;
        new_cap *= 2;
    }
    p = infl__realloc(ctx, *array, new_cap * elem);
    if (!p) return 0;
    *array = p;
    *cap = new_cap;
    return 1;
}

infl_status infl__verror(infl_ctx *ctx, infl_status status, const char *fmt, va_list ap) {
    if (!ctx) return status;
    pthread_mutex_lock(&ctx->message_mutex);
    vsnprintf(ctx->message, sizeof ctx->message, fmt, ap);
    pthread_mutex_unlock(&ctx->message_mutex);
    return status;
}

infl_status infl__error(infl_ctx *ctx, infl_status status, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    infl__verror(ctx, status, fmt, ap);
    va_end(ap);
    return status;
}

void infl__clear_message(infl_ctx *ctx) {
    if (ctx) ctx->message[0] = 0;
}

infl_status infl__no_memory(infl_ctx *ctx, const char *what) {
    return infl__error(ctx, INFL_ERR_NO_MEMORY, "out of memory (%s)", what ? what : "allocation");
}

infl_status infl__progress(infl_ctx *ctx, const char *stage, double fraction) {
    if (!ctx || !ctx->progress) return INFL_OK;
    if (fraction < 0) fraction = 0;
    if (fraction > 1) fraction = 1;
    if (ctx->progress(ctx->progress_user, stage ? stage : "", fraction) != 0)
        return infl__error(ctx, INFL_ERR_CANCELLED, "%s: cancelled by the progress callback", stage ? stage : "");
    return INFL_OK;
}

infl_status infl__ctx_create_child(infl_ctx *ctx, infl_ctx **child) {
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.malloc_fn = ctx->malloc_fn;
    cfg.realloc_fn = ctx->realloc_fn;
    cfg.free_fn = ctx->free_fn;
    cfg.alloc_user = ctx->alloc_user;
    cfg.num_threads = 1;
    return infl_ctx_create(child, &cfg);
}
