/* core — internal interface used by every module: allocation through the
   context's hooks, error messages, progress and cancellation, the thread pool,
   locale-independent numbers, whole-file reading, growable text buffers, timers,
   random numbers. Private names start with infl__. */
#ifndef INFL_CORE_H
#define INFL_CORE_H

#include "../../inflatable.h"
#include <stdarg.h>
#include <stdio.h>

#if defined(__GNUC__)
#define INFL__PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define INFL__PRINTF(a, b)
#endif

/* ---- allocation (all through the context hooks) */
void *infl__alloc(infl_ctx *ctx, size_t size);
void *infl__calloc(infl_ctx *ctx, size_t count, size_t size);  /* zeroed, overflow-checked */
void *infl__realloc(infl_ctx *ctx, void *ptr, size_t size);
void infl__free(infl_ctx *ctx, void *ptr);
/* Array of n elements of type T, zeroed; NULL on overflow or no memory. */
#define INFL__NEW(ctx, T, n) ((T *)infl__calloc((ctx), (size_t)(n), sizeof(T)))
/* Grow *array (capacity *cap elements of elem size) to hold at least need. */
int infl__grow(infl_ctx *ctx, void **array, size_t elem, size_t *cap, size_t need);

/* ---- messages: set the context message and return the status */
infl_status infl__error(infl_ctx *ctx, infl_status status, const char *fmt, ...) INFL__PRINTF(3, 4);
infl_status infl__verror(infl_ctx *ctx, infl_status status, const char *fmt, va_list ap);
void infl__clear_message(infl_ctx *ctx);
/* Convenience for out-of-memory */
infl_status infl__no_memory(infl_ctx *ctx, const char *what);

/* ---- progress: returns INFL_ERR_CANCELLED (with a message) when the callback asks */
infl_status infl__progress(infl_ctx *ctx, const char *stage, double fraction);

/* ---- thread pool */
/* Calls fn(user, begin, end, worker) over [0, n) in chunks of at least grain,
   on up to the context's thread count (worker in [0, num_threads)). Runs inline
   when nested inside another parallel region of the same context or when n is small. */
typedef void (*infl__range_fn)(void *user, int64_t begin, int64_t end, int worker);
void infl__parallel_for(infl_ctx *ctx, int64_t n, int64_t grain, infl__range_fn fn, void *user);
/* Run task(user, i) for i in [0, count) as independent tasks (dynamic scheduling). */
typedef void (*infl__task_fn)(void *user, int64_t index, int worker);
void infl__parallel_tasks(infl_ctx *ctx, int64_t count, infl__task_fn task, void *user);
int infl__num_threads(const infl_ctx *ctx);
/* A single-threaded context sharing ctx's allocator (no progress callback), for
   independent work items run in parallel, each with its own messages. */
infl_status infl__ctx_create_child(infl_ctx *ctx, infl_ctx **child);

/* ---- numbers, independent of the C locale */
/* Parse a decimal floating-point number starting at s (no leading spaces skipped),
   stopping at end (or at a NUL if end == NULL). Accepts [+-]digits[.digits][(e|E)[+-]digits],
   ".5", "5.", and inf/infinity/nan (case-insensitive). Returns the number of characters
   consumed, 0 if no number. */
size_t infl__parse_double(const char *s, const char *end, double *out);
/* Parse a decimal integer (optional sign); 0 if none or if it overflows int64. */
size_t infl__parse_int64(const char *s, const char *end, int64_t *out);
/* Shortest round-trip representation ("%.17g"-like but minimal digits, '.' always). Returns length. */
int infl__format_double(char *buf, size_t cap, double value);
/* Fixed decimals (G-code, SVG): rounds half away from zero; "-0.000" prints as "0.000";
   trailing zeros kept. Returns length, or -1 if it does not fit. */
int infl__format_fixed(char *buf, size_t cap, double value, int decimals);

/* ---- growable text buffer (writers) */
typedef struct infl__buf {
    infl_ctx *ctx;
    char *data;
    size_t len, cap;
    int failed;          /* an allocation failed; further appends are ignored */
} infl__buf;
void infl__buf_init(infl__buf *b, infl_ctx *ctx);
void infl__buf_free(infl__buf *b);
void infl__buf_append(infl__buf *b, const char *s, size_t n);
void infl__buf_puts(infl__buf *b, const char *s);
void infl__buf_printf(infl__buf *b, const char *fmt, ...) INFL__PRINTF(2, 3); /* no %f/%g: not locale-safe */
void infl__buf_double(infl__buf *b, double v);              /* round-trip */
void infl__buf_fixed(infl__buf *b, double v, int decimals);
/* Write the buffer to path atomically (temp file + rename): on failure the old file stays. */
infl_status infl__buf_write_file(infl__buf *b, const char *path);

/* ---- files */
/* Read a whole file; refuses files above max_bytes (0: 2 GiB). *data is NUL-terminated. */
infl_status infl__read_file(infl_ctx *ctx, const char *path, size_t max_bytes, char **data, size_t *size);
/* Write bytes atomically (temp file + rename). */
infl_status infl__write_file(infl_ctx *ctx, const char *path, const void *data, size_t size);
/* File extension in lower case into ext (without dot); "" if none. */
void infl__file_extension(const char *path, char *ext, size_t cap);

/* ---- time and random numbers */
double infl__seconds(void); /* monotonic */
typedef struct infl__rng { uint64_t s[4]; } infl__rng;
void infl__rng_seed(infl__rng *r, uint64_t seed);
uint64_t infl__rng_next(infl__rng *r);
double infl__rng_uniform(infl__rng *r);  /* [0, 1) */
double infl__rng_normal(infl__rng *r);

#endif
