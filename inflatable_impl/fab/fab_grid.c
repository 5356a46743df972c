/* fab — a uniform grid of short segments (pieces no longer than one cell), for
   "is another weld within r of this point" queries during merging and teardrops. */
#include "fab.h"
#include <math.h>
#include <string.h>

#define INFL__FAB_GRID_MAX_CELLS 4000000

infl_status infl__fab_grid_init(infl__fab_grid *g, infl_ctx *ctx, const double *bbox, double cell) {
    double w = bbox[2] - bbox[0], h = bbox[3] - bbox[1];
    size_t cells, k;
    memset(g, 0, sizeof *g);
    g->ctx = ctx;
    if (!(cell > 0.0)) cell = 1.0;
    while ((w / cell + 1.0) * (h / cell + 1.0) > (double)INFL__FAB_GRID_MAX_CELLS) cell *= 2.0;
    g->cell = cell;
    g->x0 = bbox[0];
    g->y0 = bbox[1];
    g->nx = (int32_t)(w / cell) + 1;
    g->ny = (int32_t)(h / cell) + 1;
    cells = (size_t)g->nx * (size_t)g->ny;
    g->head = INFL__NEW(ctx, int32_t, cells);
    if (!g->head) return infl__no_memory(ctx, "toolpath grid");
    for (k = 0; k < cells; k++) g->head[k] = -1;
    return INFL_OK;
}

void infl__fab_grid_free(infl__fab_grid *g) {
    infl__free(g->ctx, g->head);
    infl__free(g->ctx, g->next);
    infl__free(g->ctx, g->seg);
    infl__free(g->ctx, g->owner);
    memset(g, 0, sizeof *g);
}

static int32_t infl__fab_grid_cx(const infl__fab_grid *g, double x) {
    double c = floor((x - g->x0) / g->cell);
    return c < 0.0 ? 0 : (c >= (double)g->nx ? g->nx - 1 : (int32_t)c);
}
static int32_t infl__fab_grid_cy(const infl__fab_grid *g, double y) {
    double c = floor((y - g->y0) / g->cell);
    return c < 0.0 ? 0 : (c >= (double)g->ny ? g->ny - 1 : (int32_t)c);
}

static infl_status infl__fab_grid_add_piece(infl__fab_grid *g, const double *a, const double *b, int32_t owner) {
    size_t e = g->count, cell;
    size_t cap_before = g->cap;
    if (g->count + 1 > g->cap) {
        size_t c1 = cap_before, c2 = cap_before, c3 = cap_before;
        if (!infl__grow(g->ctx, (void **)&g->next, sizeof(int32_t), &c1, g->count + 1) ||
            !infl__grow(g->ctx, (void **)&g->owner, sizeof(int32_t), &c2, g->count + 1) ||
            !infl__grow(g->ctx, (void **)&g->seg, 4 * sizeof(double), &c3, g->count + 1))
            return infl__no_memory(g->ctx, "toolpath grid");
        g->cap = c1 < c2 ? (c1 < c3 ? c1 : c3) : (c2 < c3 ? c2 : c3);
    }
    if (g->count >= (size_t)2147483647) return infl__error(g->ctx, INFL_ERR_INVALID_ARGUMENT, "fab: too many segments");
    g->seg[4 * e] = a[0];
    g->seg[4 * e + 1] = a[1];
    g->seg[4 * e + 2] = b[0];
    g->seg[4 * e + 3] = b[1];
    g->owner[e] = owner;
    /* a piece shorter than a cell is filed under the cell of its midpoint; queries
       look one cell further */
    cell = (size_t)infl__fab_grid_cy(g, 0.5 * (a[1] + b[1])) * (size_t)g->nx + (size_t)infl__fab_grid_cx(g, 0.5 * (a[0] + b[0]));
    g->next[e] = g->head[cell];
    g->head[cell] = (int32_t)e;
    g->count++;
    return INFL_OK;
}

infl_status infl__fab_grid_add_path(infl__fab_grid *g, const double *xy, int32_t n, int closed, int32_t owner) {
    int32_t segs = closed ? n : n - 1, k;
    infl_status st;
    if (n == 1) return infl__fab_grid_add_piece(g, xy, xy, owner);
    for (k = 0; k < segs; k++) {
        const double *a = xy + 2 * k, *b = xy + 2 * ((k + 1) % n);
        double l = infl__fab_hypot(b[0] - a[0], b[1] - a[1]);
        int32_t pieces = (int32_t)ceil(l / g->cell), j;
        if (pieces < 1) pieces = 1;
        if (pieces > 1000000) pieces = 1000000;
        for (j = 0; j < pieces; j++) {
            double p0[2], p1[2], t0 = (double)j / pieces, t1 = (double)(j + 1) / pieces;
            p0[0] = a[0] + t0 * (b[0] - a[0]);
            p0[1] = a[1] + t0 * (b[1] - a[1]);
            p1[0] = a[0] + t1 * (b[0] - a[0]);
            p1[1] = a[1] + t1 * (b[1] - a[1]);
            if ((st = infl__fab_grid_add_piece(g, p0, p1, owner)) != INFL_OK) return st;
        }
    }
    return INFL_OK;
}

int infl__fab_grid_near(const infl__fab_grid *g, const double *p, double r,
                        int (*fn)(void *user, const double *seg, int32_t owner), void *user) {
    /* a piece (at most one cell long) filed at its midpoint's cell reaches half a cell
       beyond it: widen the search by one cell */
    int32_t i0 = infl__fab_grid_cx(g, p[0] - r - g->cell), i1 = infl__fab_grid_cx(g, p[0] + r + g->cell);
    int32_t j0 = infl__fab_grid_cy(g, p[1] - r - g->cell), j1 = infl__fab_grid_cy(g, p[1] + r + g->cell);
    int32_t i, j, e;
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++)
            for (e = g->head[(size_t)j * (size_t)g->nx + (size_t)i]; e >= 0; e = g->next[e])
                if (fn(user, g->seg + 4 * (size_t)e, g->owner[e])) return 1;
    return 0;
}
