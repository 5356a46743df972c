/* db — tensor-product cubic splines with analytic first and second derivatives.

   Along one axis (unit spacing), the spline slopes m solve
       m[i-1] + 4 m[i] + m[i+1] = 3 (f[i+1] - f[i-1])        (C² continuity)
   with not-a-knot ends (third derivative continuous at the second and the
   second-to-last node):  m[0] - m[2] = 4 f[1] - 2 f[0] - 2 f[2]  and its mirror.
   So m = D f for a fixed n x n matrix D. The tensor-product spline's mixed
   derivatives at the nodes are the D's applied along the axes of the mix, and each
   cell is the tensor-product cubic Hermite patch of those node data. */
#include "db.h"
#include <math.h>
#include <string.h>

/* D (n x n, row-major): node slopes from node values, unit spacing. */
static infl_status infl__db_slope_operator(infl_ctx *ctx, int32_t n, double *d) {
    double *a, *b;
    int32_t i, j, k;
    memset(d, 0, sizeof(double) * (size_t)n * (size_t)n);
    if (n == 1) return INFL_OK;
    if (n == 2) {
        d[0] = -1; d[1] = 1; d[2] = -1; d[3] = 1;
        return INFL_OK;
    }
    if (n == 3) { /* slopes of the interpolating parabola */
        static const double parabola[9] = {-1.5, 2, -0.5, -0.5, 0, 0.5, 0.5, -2, 1.5};
        memcpy(d, parabola, sizeof parabola);
        return INFL_OK;
    }
    a = INFL__NEW(ctx, double, (size_t)n * (size_t)n);
    b = INFL__NEW(ctx, double, (size_t)n * (size_t)n);
    if (!a || !b) {
        infl__free(ctx, a);
        infl__free(ctx, b);
        return infl__no_memory(ctx, "spline");
    }
    /* rows: A m = B f */
    a[0 * n + 0] = 1; a[0 * n + 2] = -1;
    b[0 * n + 0] = -2; b[0 * n + 1] = 4; b[0 * n + 2] = -2;
    for (i = 1; i < n - 1; i++) {
        a[i * n + i - 1] = 1; a[i * n + i] = 4; a[i * n + i + 1] = 1;
        b[i * n + i - 1] = -3; b[i * n + i + 1] = 3;
    }
    a[(n - 1) * n + n - 3] = 1; a[(n - 1) * n + n - 1] = -1;
    b[(n - 1) * n + n - 3] = -2; b[(n - 1) * n + n - 2] = 4; b[(n - 1) * n + n - 1] = -2;
    /* Gaussian elimination with partial pivoting on [A | B] */
    for (k = 0; k < n; k++) {
        int32_t piv = k;
        for (i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > fabs(a[piv * n + k])) piv = i;
        if (piv != k)
            for (j = 0; j < n; j++) {
                double t = a[k * n + j]; a[k * n + j] = a[piv * n + j]; a[piv * n + j] = t;
                t = b[k * n + j]; b[k * n + j] = b[piv * n + j]; b[piv * n + j] = t;
            }
        for (i = k + 1; i < n; i++) {
            double f = a[i * n + k] / a[k * n + k];
            if (f == 0) continue;
            for (j = k; j < n; j++) a[i * n + j] -= f * a[k * n + j];
            for (j = 0; j < n; j++) b[i * n + j] -= f * b[k * n + j];
        }
    }
    for (k = n - 1; k >= 0; k--)
        for (j = 0; j < n; j++) {
            double s = b[k * n + j];
            for (i = k + 1; i < n; i++) s -= a[k * n + i] * d[i * n + j];
            d[k * n + j] = s / a[k * n + k];
        }
    infl__free(ctx, a);
    infl__free(ctx, b);
    return INFL_OK;
}

infl_status infl__db_spline_fit(infl_ctx *ctx, int32_t dims, const int32_t *counts, const double *lower,
                                const double *upper, int32_t num_values, const double *values,
                                infl__db_spline *out) {
    int32_t k, masks, mask, c;
    int64_t nodes = 1, node;
    size_t stride;
    double *ops[3] = {NULL, NULL, NULL};
    infl_status st = INFL_OK;
    memset(out, 0, sizeof *out);
    if (dims < 1 || dims > 3 || num_values < 1) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "spline: bad dimensions");
    for (k = 0; k < dims; k++) {
        if (counts[k] < 1) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "spline: empty axis");
        nodes *= counts[k];
    }
    masks = 1 << dims;
    stride = (size_t)masks * (size_t)num_values;
    out->node_data = INFL__NEW(ctx, double, (size_t)nodes * stride);
    if (!out->node_data) return infl__no_memory(ctx, "spline");
    out->dims = dims;
    out->num_values = num_values;
    for (k = 0; k < 3; k++) {
        out->counts[k] = k < dims ? counts[k] : 1;
        out->lower[k] = k < dims ? lower[k] : 0;
        out->step[k] = (k < dims && counts[k] > 1) ? (upper[k] - lower[k]) / (double)(counts[k] - 1) : 1.0;
    }
    for (k = 0; k < dims; k++) {
        ops[k] = INFL__NEW(ctx, double, (size_t)counts[k] * (size_t)counts[k]);
        if (!ops[k]) { st = infl__no_memory(ctx, "spline"); goto done; }
        st = infl__db_slope_operator(ctx, counts[k], ops[k]);
        if (st != INFL_OK) goto done;
    }
    for (node = 0; node < nodes; node++)
        for (c = 0; c < num_values; c++) out->node_data[(size_t)node * stride + (size_t)c] = values[node * num_values + c];
    /* data[mask] = D_k along axis k applied to data[mask minus bit k], k its highest bit */
    for (mask = 1; mask < masks; mask++) {
        int32_t axis = 0, from;
        int64_t axis_stride = 1;
        for (k = 0; k < dims; k++)
            if (mask & (1 << k)) axis = k;
        from = mask & ~(1 << axis);
        for (k = 0; k < axis; k++) axis_stride *= out->counts[k];
        for (node = 0; node < nodes; node++) {
            int64_t i = (node / axis_stride) % out->counts[axis], base = node - i * axis_stride, j;
            const double *drow = ops[axis] + (size_t)i * (size_t)out->counts[axis];
            for (c = 0; c < num_values; c++) {
                double s = 0;
                for (j = 0; j < out->counts[axis]; j++)
                    s += drow[j] * out->node_data[(size_t)(base + j * axis_stride) * stride + (size_t)from * (size_t)num_values + (size_t)c];
                out->node_data[(size_t)node * stride + (size_t)mask * (size_t)num_values + (size_t)c] = s;
            }
        }
    }
done:
    for (k = 0; k < 3; k++) infl__free(ctx, ops[k]);
    if (st != INFL_OK) infl__db_spline_free(ctx, out);
    return st;
}

void infl__db_spline_free(infl_ctx *ctx, infl__db_spline *s) {
    if (!s) return;
    infl__free(ctx, s->node_data);
    memset(s, 0, sizeof *s);
}

/* Cubic Hermite basis on [0,1] and its first two t-derivatives:
   basis[corner][kind][order], kind 0 = value weight, 1 = slope weight. */
static void infl__db_hermite(double t, double basis[2][2][3]) {
    double t2 = t * t, t3 = t2 * t;
    basis[0][0][0] = 2 * t3 - 3 * t2 + 1; basis[0][0][1] = 6 * t2 - 6 * t; basis[0][0][2] = 12 * t - 6;
    basis[0][1][0] = t3 - 2 * t2 + t;     basis[0][1][1] = 3 * t2 - 4 * t + 1; basis[0][1][2] = 6 * t - 4;
    basis[1][0][0] = -2 * t3 + 3 * t2;    basis[1][0][1] = -6 * t2 + 6 * t; basis[1][0][2] = -12 * t + 6;
    basis[1][1][0] = t3 - t2;             basis[1][1][1] = 3 * t2 - 2 * t; basis[1][1][2] = 6 * t - 2;
}

void infl__db_spline_eval(const infl__db_spline *s, const double *p, double *values, double *grad, double *hess) {
    double basis[3][2][2][3];
    int32_t cell[3], k, l, c, corner, mask;
    int32_t d = s->dims, masks = 1 << s->dims, nv = s->num_values;
    size_t stride = (size_t)masks * (size_t)nv;
    for (k = 0; k < 3; k++) {
        double t = 0;
        cell[k] = 0;
        if (k < d && s->counts[k] > 1) {
            double x = (p[k] - s->lower[k]) / s->step[k];
            int32_t ci = (int32_t)floor(x);
            if (ci < 0) ci = 0;
            if (ci > s->counts[k] - 2) ci = s->counts[k] - 2;
            cell[k] = ci;
            t = x - ci;
            infl__db_hermite(t, basis[k]);
        } else {
            /* single node (or unused axis): constant along it */
            memset(basis[k], 0, sizeof basis[k]);
            basis[k][0][0][0] = 1;
        }
    }
    for (c = 0; c < nv; c++) values[c] = 0;
    if (grad) memset(grad, 0, sizeof(double) * (size_t)nv * (size_t)d);
    if (hess) memset(hess, 0, sizeof(double) * (size_t)nv * (size_t)d * (size_t)d);
    for (corner = 0; corner < masks; corner++) {
        int64_t node = 0, mul = 1;
        int skip = 0;
        for (k = 0; k < d; k++) {
            int32_t e = (corner >> k) & 1;
            if (e && s->counts[k] == 1) skip = 1;
            node += (int64_t)(cell[k] + e) * mul;
            mul *= s->counts[k];
        }
        if (skip) continue;
        for (mask = 0; mask < masks; mask++) {
            double f[3][3];
            const double *data = s->node_data + (size_t)node * stride + (size_t)mask * (size_t)nv;
            double w, wg[3], wh[3][3]; /* data are per unit index: wg, wh convert by the step */
            for (k = 0; k < 3; k++) {
                int32_t e = k < d ? (corner >> k) & 1 : 0, m = k < d ? (mask >> k) & 1 : 0;
                f[k][0] = basis[k][e][m][0];
                f[k][1] = basis[k][e][m][1];
                f[k][2] = basis[k][e][m][2];
            }
            w = f[0][0] * f[1][0] * f[2][0];
            if (w == 0 && !grad && !hess) continue;
            for (k = 0; k < d; k++) {
                double prod = 1;
                for (l = 0; l < 3; l++) prod *= (l == k) ? f[l][1] : f[l][0];
                wg[k] = prod / s->step[k];
                for (l = 0; l < d; l++) {
                    int32_t j;
                    double pr = 1;
                    for (j = 0; j < 3; j++) {
                        int order = (j == k) + (j == l);
                        pr *= f[j][order];
                    }
                    wh[k][l] = pr / (s->step[k] * s->step[l]);
                }
            }
            for (c = 0; c < nv; c++) {
                double v = data[c];
                if (v == 0) continue;
                values[c] += w * v;
                if (grad)
                    for (k = 0; k < d; k++) grad[c * d + k] += wg[k] * v;
                if (hess)
                    for (k = 0; k < d; k++)
                        for (l = 0; l < d; l++) hess[(c * d + k) * d + l] += wh[k][l] * v;
            }
        }
    }
}
