/* Finite N x N tilings of a periodic cell mesh simulated by the forward model
   (infl_sheet_simulate), and the contraction of their centre cell: the test of
   paper Fig. 4 (the centre of a growing tiling approaches the periodic result).
   Shared by tests/homog/test_homog_tiling.c and bench/bench_homog_tiling.c. */
#ifndef HOMOG_TILING_H
#define HOMOG_TILING_H
#include "../../inflatable.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct homog_tiling_key { long long ix, iy; int32_t v; } homog_tiling_key;
static int homog_tiling_cmp(const void *a, const void *b) {
    const homog_tiling_key *p = (const homog_tiling_key *)a, *q = (const homog_tiling_key *)b;
    if (p->ix != q->ix) return p->ix < q->ix ? -1 : 1;
    if (p->iy != q->iy) return p->iy < q->iy ? -1 : 1;
    return p->v - q->v;
}

/* Tile the cell N x N into a sheet mesh (z = 0) with a "fused" attribute (the outline is
   fused by the simulator). Returns 0 on failure. */
static int homog_tiling_build(infl_ctx *ctx, const infl_cell_mesh *cell, int n, infl_mesh *out) {
    double w = cell->rect[2] - cell->rect[0], hh = cell->rect[3] - cell->rect[1], q = 1e-7 * w;
    int32_t nv = cell->num_vertices, nt = cell->num_triangles, total = nv * n * n, i, t, k, u;
    homog_tiling_key *keys = (homog_tiling_key *)malloc(sizeof *keys * (size_t)total);
    int32_t *map = (int32_t *)malloc(sizeof(int32_t) * (size_t)total);
    double *pos = (double *)malloc(sizeof(double) * 2 * (size_t)total);
    if (!keys || !map || !pos) { free(keys); free(map); free(pos); return 0; }
    for (k = 0; k < n * n; k++)
        for (i = 0; i < nv; i++) {
            int32_t g = k * nv + i;
            pos[2 * g] = cell->rest_positions[2 * i] + w * (k % n);
            pos[2 * g + 1] = cell->rest_positions[2 * i + 1] + hh * (k / n);
            keys[g].ix = llround(pos[2 * g] / q);
            keys[g].iy = llround(pos[2 * g + 1] / q);
            keys[g].v = g;
        }
    qsort(keys, (size_t)total, sizeof *keys, homog_tiling_cmp);
    memset(out, 0, sizeof *out);
    out->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)total);
    u = 0;
    for (k = 0; k < total; k++) {
        if (k == 0 || keys[k].ix != keys[k - 1].ix || keys[k].iy != keys[k - 1].iy) {
            out->vertices[3 * u] = pos[2 * keys[k].v];
            out->vertices[3 * u + 1] = pos[2 * keys[k].v + 1];
            out->vertices[3 * u + 2] = 0.0;
            u++;
        }
        map[keys[k].v] = u - 1;
    }
    out->num_vertices = u;
    out->num_triangles = nt * n * n;
    out->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)out->num_triangles);
    for (k = 0; k < n * n; k++)
        for (t = 0; t < nt; t++)
            for (i = 0; i < 3; i++) out->triangles[3 * (k * nt + t) + i] = map[k * nv + cell->triangles[3 * t + i]];
    out->num_attributes = 1;
    out->attributes = (infl_mesh_attribute *)infl_malloc(ctx, sizeof(infl_mesh_attribute));
    memset(out->attributes, 0, sizeof(infl_mesh_attribute));
    strcpy(out->attributes[0].name, "fused");
    out->attributes[0].domain = INFL_ATTR_VERTEX;
    out->attributes[0].components = 1;
    out->attributes[0].values = (double *)infl_malloc(ctx, sizeof(double) * (size_t)u);
    for (k = 0; k < u; k++) out->attributes[0].values[k] = 0.0;
    for (k = 0; k < n * n; k++)
        for (i = 0; i < nv; i++)
            if (cell->fused && cell->fused[i]) out->attributes[0].values[map[k * nv + i]] = 1.0;
    free(keys);
    free(map);
    free(pos);
    return 1;
}

/* contraction of the centre cell (n odd: the middle tile; n even: the 2x2 cell around the
   centre, i.e. the tile window shifted by half a tile): mean deformed (mid-surface) distance
   between its left and right sides / rest width, and likewise bottom/top */
static void homog_tiling_centre_contraction(const infl_cell_mesh *cell, int n, const infl_mesh *sheet,
                                            const double *top, const double *bottom, double s[2]) {
    double w = cell->rect[2] - cell->rect[0], hh = cell->rect[3] - cell->rect[1];
    double x0 = cell->rect[0] + w * (n / 2) - (n % 2 ? 0.0 : 0.5 * w), y0 = cell->rect[1] + hh * (n / 2) - (n % 2 ? 0.0 : 0.5 * hh);
    double sum[4] = {0, 0, 0, 0};
    int cnt[4] = {0, 0, 0, 0}, axis;
    int32_t v;
    for (v = 0; v < sheet->num_vertices; v++) {
        double X = sheet->vertices[3 * v], Y = sheet->vertices[3 * v + 1], tol = 1e-6 * w;
        double mx = 0.5 * (top[3 * v] + bottom[3 * v]), my = 0.5 * (top[3 * v + 1] + bottom[3 * v + 1]);
        if (Y >= y0 - tol && Y <= y0 + hh + tol) {
            if (fabs(X - x0) < tol) { sum[0] += mx; cnt[0]++; }
            if (fabs(X - x0 - w) < tol) { sum[1] += mx; cnt[1]++; }
        }
        if (X >= x0 - tol && X <= x0 + w + tol) {
            if (fabs(Y - y0) < tol) { sum[2] += my; cnt[2]++; }
            if (fabs(Y - y0 - hh) < tol) { sum[3] += my; cnt[3]++; }
        }
    }
    for (axis = 0; axis < 2; axis++) {
        int a = 2 * axis, b = 2 * axis + 1;
        s[axis] = (cnt[a] && cnt[b]) ? (sum[b] / cnt[b] - sum[a] / cnt[a]) / (axis ? hh : w) : NAN;
    }
}
#endif
