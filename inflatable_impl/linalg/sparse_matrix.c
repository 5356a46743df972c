/* linalg — compressed sparse column matrices: triplet assembly (duplicates
   summed), fixed-pattern re-assembly through a slot map, mat-vec, and the
   symmetric adjacency graph used by the orderings. */
#include "sparse.h"
#include <string.h>

void infl_sparse_free(infl_ctx *ctx, infl_sparse *a) {
    if (!a) return;
    infl__free(ctx, a->col_ptr);
    infl__free(ctx, a->row_index);
    infl__free(ctx, a->values);
    memset(a, 0, sizeof *a);
}

/* Sort triplets by (column, row) with two stable counting sorts, merge
   duplicates; slot[k] receives the position of triplet k. */
static infl_status infl__sparse_build(infl_ctx *ctx, int32_t num_rows, int32_t num_cols, int64_t count,
                                      const int32_t *rows, const int32_t *cols, const double *values,
                                      int symmetric, infl_sparse *out, int64_t *slot_out) {
    infl_sparse m;
    int64_t *by_row = NULL, *order = NULL, *start = NULL, *slot = slot_out;
    int64_t k, nnz;
    int32_t i, j;
    infl_status st = INFL_OK;
    memset(out, 0, sizeof *out);
    memset(&m, 0, sizeof m);
    if (!ctx) return INFL_ERR_INVALID_ARGUMENT;
    if (num_rows < 0 || num_cols < 0 || count < 0 || (count > 0 && (!rows || !cols)))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: bad sizes (%d x %d, %lld triplets)",
                           (int)num_rows, (int)num_cols, (long long)count);
    if (symmetric && num_rows != num_cols)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: symmetric matrix must be square (%d x %d)",
                           (int)num_rows, (int)num_cols);
    for (k = 0; k < count; k++) {
        if (rows[k] < 0 || rows[k] >= num_rows || cols[k] < 0 || cols[k] >= num_cols)
            return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "sparse: triplet %lld at (%d, %d) outside %d x %d",
                               (long long)k, (int)rows[k], (int)cols[k], (int)num_rows, (int)num_cols);
    }
    by_row = INFL__NEW(ctx, int64_t, count > 0 ? count : 1);
    order = INFL__NEW(ctx, int64_t, count > 0 ? count : 1);
    start = INFL__NEW(ctx, int64_t, (size_t)(num_rows > num_cols ? num_rows : num_cols) + 1);
    m.col_ptr = INFL__NEW(ctx, int64_t, (size_t)num_cols + 1);
    if (!slot) slot = INFL__NEW(ctx, int64_t, count > 0 ? count : 1);
    if (!by_row || !order || !start || !m.col_ptr || !slot) { st = infl__no_memory(ctx, "sparse triplets"); goto done; }
#define INFL__SP_ROW(k) (symmetric && rows[k] < cols[k] ? cols[k] : rows[k])
#define INFL__SP_COL(k) (symmetric && rows[k] < cols[k] ? rows[k] : cols[k])
    /* by row */
    memset(start, 0, sizeof(int64_t) * ((size_t)num_rows + 1));
    for (k = 0; k < count; k++) start[INFL__SP_ROW(k) + 1]++;
    for (i = 0; i < num_rows; i++) start[i + 1] += start[i];
    for (k = 0; k < count; k++) by_row[start[INFL__SP_ROW(k)]++] = k;
    /* stable by column */
    memset(start, 0, sizeof(int64_t) * ((size_t)num_cols + 1));
    for (k = 0; k < count; k++) start[INFL__SP_COL(k) + 1]++;
    for (j = 0; j < num_cols; j++) start[j + 1] += start[j];
    for (k = 0; k < count; k++) {
        int64_t t = by_row[k];
        order[start[INFL__SP_COL(t)]++] = t;
    }
    /* merge duplicates */
    nnz = 0;
    {
        int64_t p = 0;
        for (j = 0; j < num_cols; j++) {
            int32_t last = -1;
            int64_t end = start[j];
            m.col_ptr[j] = nnz;
            for (; p < end; p++) {
                int64_t t = order[p];
                int32_t r = INFL__SP_ROW(t);
                if (r != last) { nnz++; last = r; }
                slot[t] = nnz - 1;
            }
        }
        m.col_ptr[num_cols] = nnz;
    }
    m.row_index = INFL__NEW(ctx, int32_t, nnz > 0 ? nnz : 1);
    m.values = INFL__NEW(ctx, double, nnz > 0 ? nnz : 1);
    if (!m.row_index || !m.values) { st = infl__no_memory(ctx, "sparse matrix"); goto done; }
    for (k = 0; k < count; k++) m.row_index[slot[k]] = INFL__SP_ROW(k);
    if (values)
        for (k = 0; k < count; k++) m.values[slot[k]] += values[k];
#undef INFL__SP_ROW
#undef INFL__SP_COL
    m.num_rows = num_rows;
    m.num_cols = num_cols;
    m.symmetric = symmetric ? 1 : 0;
    *out = m;
    memset(&m, 0, sizeof m);
done:
    infl_sparse_free(ctx, &m);
    infl__free(ctx, by_row);
    infl__free(ctx, order);
    infl__free(ctx, start);
    if (slot != slot_out) infl__free(ctx, slot);
    return st;
}

infl_status infl_sparse_from_triplets(infl_ctx *ctx, int32_t num_rows, int32_t num_cols, int64_t count,
                                      const int32_t *rows, const int32_t *cols, const double *values,
                                      int symmetric, infl_sparse *out) {
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: no output");
    if (count > 0 && !values) {
        memset(out, 0, sizeof *out);
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: no values");
    }
    return infl__sparse_build(ctx, num_rows, num_cols, count, rows, cols, values, symmetric, out, NULL);
}

infl_status infl_sparse_pattern_from_triplets(infl_ctx *ctx, int32_t num_rows, int32_t num_cols, int64_t count,
                                              const int32_t *rows, const int32_t *cols, int symmetric,
                                              infl_sparse *out, int64_t *slot) {
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: no output");
    if (count > 0 && !slot) {
        memset(out, 0, sizeof *out);
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sparse: no slot array");
    }
    return infl__sparse_build(ctx, num_rows, num_cols, count, rows, cols, NULL, symmetric, out, slot);
}

void infl_sparse_assemble(infl_sparse *a, int64_t count, const int64_t *slot, const double *values) {
    int64_t k, nnz = a->col_ptr[a->num_cols];
    memset(a->values, 0, sizeof(double) * (size_t)nnz);
    for (k = 0; k < count; k++) a->values[slot[k]] += values[k];
}

void infl_sparse_matvec(const infl_sparse *a, const double *x, double *y) {
    int32_t j;
    int64_t p;
    memset(y, 0, sizeof(double) * (size_t)a->num_rows);
    for (j = 0; j < a->num_cols; j++) {
        double xj = x[j], yj = 0.0;
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            int32_t i = a->row_index[p];
            double v = a->values[p];
            y[i] += v * xj;
            if (a->symmetric && i != j) yj += v * x[i];
        }
        y[j] += yj;
    }
}

void infl__graph_free(infl_ctx *ctx, infl__graph *g) {
    if (!g) return;
    infl__free(ctx, g->xadj);
    infl__free(ctx, g->adj);
    memset(g, 0, sizeof *g);
}

/* Pattern of A + A^T without the diagonal, no duplicates. */
infl_status infl__graph_from_sparse(infl_ctx *ctx, const infl_sparse *a, infl__graph *g) {
    int32_t n = a->num_cols, j, i;
    int64_t p, *cnt;
    int32_t *mark;
    memset(g, 0, sizeof *g);
    cnt = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    mark = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    g->xadj = INFL__NEW(ctx, int64_t, (size_t)n + 1);
    if (!cnt || !mark || !g->xadj) goto oom;
    for (j = 0; j < n; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            i = a->row_index[p];
            if (i == j) continue;
            cnt[i]++;
            cnt[j]++;
        }
    for (j = 0; j < n; j++) g->xadj[j + 1] = g->xadj[j] + cnt[j];
    g->adj = INFL__NEW(ctx, int32_t, g->xadj[n] > 0 ? g->xadj[n] : 1);
    if (!g->adj) goto oom;
    for (j = 0; j < n; j++) cnt[j] = g->xadj[j];
    /* fill both halves, then drop duplicates of each list by a mark pass */
    for (j = 0; j < n; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            i = a->row_index[p];
            if (i == j) continue;
            g->adj[cnt[i]++] = j;
            g->adj[cnt[j]++] = i;
        }
    {
        int64_t w = 0, start;
        for (j = 0; j < n; j++) mark[j] = -1;
        for (j = 0; j < n; j++) {
            start = g->xadj[j];
            g->xadj[j] = w;
            for (p = start; p < cnt[j]; p++) {
                i = g->adj[p];
                if (mark[i] == j) continue;
                mark[i] = j;
                g->adj[w++] = i;
            }
        }
        g->xadj[n] = w;
    }
    g->n = n;
    infl__free(ctx, cnt);
    infl__free(ctx, mark);
    return INFL_OK;
oom:
    infl__free(ctx, cnt);
    infl__free(ctx, mark);
    infl__graph_free(ctx, g);
    return infl__no_memory(ctx, "ordering graph");
}
