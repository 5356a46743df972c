/* db — internal interface: tensor-product splines and the sampling driver. */
#ifndef INFL_DB_H
#define INFL_DB_H
#include "../core/core.h"

/* Tensor-product cubic spline interpolant on a regular grid (not-a-knot ends;
   fewer than 4 points per axis: the interpolating polynomial). Stored as
   Hermite data per node: for every subset of axes, the mixed derivative of the
   spline there, so each cell is the tensor-product cubic Hermite patch. */
typedef struct infl__db_spline {
    int32_t dims;                     /* 1..3 */
    int32_t counts[3];
    double lower[3], step[3];         /* node i of axis k at lower[k] + i*step[k] */
    int32_t num_values;               /* values interpolated per node */
    double *node_data;                /* [node][mask 0..2^dims-1][value] */
} infl__db_spline;

/* values: node-major, values[node * num_values + c]; node = i0 + n0*(i1 + n1*i2). */
infl_status infl__db_spline_fit(infl_ctx *ctx, int32_t dims, const int32_t *counts, const double *lower,
                                const double *upper, int32_t num_values, const double *values,
                                infl__db_spline *out);
/* values[num_values]; grad[c*dims + k] and hess[(c*dims + k)*dims + l] if not NULL. */
void infl__db_spline_eval(const infl__db_spline *s, const double *p, double *values, double *grad, double *hess);
void infl__db_spline_free(infl_ctx *ctx, infl__db_spline *s);

/* Sampler used by the sampling driver: homogenize one parameter vector. */
typedef infl_status (*infl__db_sampler_fn)(void *user, infl_ctx *ctx, const double *params, infl_db_sample *out);
/* Fill every grid sample k of db (already sized, header set) with k % shard_count ==
   shard_index by calling sampler in parallel on the context's threads (num_threads is
   reserved; create the context with the thread count wanted); progress "database";
   cancellable. */
infl_status infl__db_sample_grid(infl_ctx *ctx, infl_database *db, int num_threads, infl__db_sampler_fn sampler,
                                 void *user);
#endif
