/* inflatable.h — design surface-based inflatables: from a target surface to the
 * fusing curves of two welded sheets, checked by simulation, written as G-code.
 *
 * The public API, all of it. Use:
 *     #include "inflatable.h"                 (declarations only, anywhere)
 *     #define INFLATABLE_IMPLEMENTATION       (in exactly one C file)
 *     #include "inflatable.h"                 (compiles the library into that file)
 * or link build/libinflatable.a (make). C11, libc, libm and pthreads.
 *
 * Conventions (see README "API conventions"):
 *  - every fallible function returns infl_status (INFL_OK = 0); infl_ctx_message()
 *    gives the detailed message (file, line, element, value) of the last failure;
 *  - outputs are caller-owned structs released by their infl_*_free; inputs are const;
 *    on failure outputs are left empty and nothing the caller passed is modified;
 *  - options structs have an infl_*_defaults() function;
 *  - units at the API: millimetres, kilopascals, megapascals, seconds, mm/min, watts.
 *
 * MIT licence (see LICENSE). */
#ifndef INFLATABLE_H
#define INFLATABLE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define INFL_VERSION_MAJOR 0
#define INFL_VERSION_MINOR 1
#define INFL_VERSION_PATCH 0

/* ------------------------------------------------------------------ core */

typedef enum infl_status {
    INFL_OK = 0,
    INFL_ERR_INVALID_ARGUMENT,
    INFL_ERR_PARSE,
    INFL_ERR_IO,
    INFL_ERR_NO_MEMORY,
    INFL_ERR_NOT_CONVERGED,
    INFL_ERR_NOT_POSITIVE_DEFINITE,
    INFL_ERR_CANCELLED,
    INFL_ERR_OUT_OF_BOUNDS,
    INFL_ERR_UNSUPPORTED,
    INFL_ERR_INTERNAL
} infl_status;

/* Short name of a status ("ok", "parse error", ...); never NULL. */
const char *infl_status_string(infl_status status);
/* "MAJOR.MINOR.PATCH" */
const char *infl_version_string(void);

typedef struct infl_ctx infl_ctx; /* opaque; one per thread of use */

/* Progress: called with a stage name and a fraction in [0,1]; a non-zero return
   cancels the running operation, which then returns INFL_ERR_CANCELLED. */
typedef int (*infl_progress_fn)(void *user, const char *stage, double fraction);

typedef struct infl_ctx_config {
    /* Allocator hooks: all three or none (NULL: libc). Every allocation of the
       library goes through them. realloc_fn(user, NULL, n) must act as malloc. */
    void *(*malloc_fn)(void *user, size_t size);
    void *(*realloc_fn)(void *user, void *ptr, size_t size);
    void (*free_fn)(void *user, void *ptr);
    void *alloc_user;
    int num_threads;            /* worker threads incl. the caller; 0 = number of cores */
    infl_progress_fn progress;  /* may be NULL */
    void *progress_user;
} infl_ctx_config;

void infl_ctx_config_defaults(infl_ctx_config *config);
infl_status infl_ctx_create(infl_ctx **out, const infl_ctx_config *config /* NULL: defaults */);
void infl_ctx_destroy(infl_ctx *ctx);
/* Message of the last failure on this context ("" if none). Valid until the next call. */
const char *infl_ctx_message(const infl_ctx *ctx);
int infl_ctx_num_threads(const infl_ctx *ctx);
void infl_ctx_set_progress(infl_ctx *ctx, infl_progress_fn progress, void *user);

/* The context's allocator, for memory handed to or received from the library
   (e.g. arrays of an infl_mesh built by the caller and released by infl_mesh_free). */
void *infl_malloc(infl_ctx *ctx, size_t size);
void *infl_realloc(infl_ctx *ctx, void *ptr, size_t size);
void infl_free(infl_ctx *ctx, void *ptr);

/* Locale-independent numbers (a comma locale never changes a file we write).
   infl_format_double: shortest round-trip text, '.' decimal point; returns the length
   or -1 if cap is too small. infl_parse_double: characters consumed, 0 if none. */
int infl_format_double(char *buf, size_t cap, double value);
size_t infl_parse_double(const char *text, double *out);

/* ------------------------------------------------------------------ stages
 * Each stage's public declarations live in inflatable_impl/<stage>/<stage>_public.h
 * and are part of this header. */
#include "inflatable_impl/linalg/linalg_public.h"
#include "inflatable_impl/optim/optim_public.h"
#include "inflatable_impl/geom/geom_public.h"
#include "inflatable_impl/sim/sim_public.h"
#include "inflatable_impl/homog/homog_public.h"
#include "inflatable_impl/patterns/patterns_public.h"
#include "inflatable_impl/db/db_public.h"
#include "inflatable_impl/design/design_public.h"
#include "inflatable_impl/fab/fab_public.h"

#ifdef __cplusplus
}
#endif

#endif /* INFLATABLE_H */

#ifdef INFLATABLE_IMPLEMENTATION
#ifndef INFLATABLE_IMPLEMENTATION_INCLUDED
#define INFLATABLE_IMPLEMENTATION_INCLUDED
#include "inflatable_impl/inflatable_impl.c"
#endif
#endif
