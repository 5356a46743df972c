/* design — the fusing curves after the shape optimization: every curve point moves with
   the rest deformation (piecewise linear on the sheet mesh it was optimized on), and the
   mesh vertices that split a curve segment (the mesher's Steiner points, each a design
   variable of its own) are inserted at their new positions. Without them curves.svg would
   keep only the extracted points and lose the optimization's detail between them, so it
   would describe a different sheet than sheet.obj. */
#include "design.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct infl__cf_hit { double t; int32_t vertex; } infl__cf_hit;

static int infl__cf_hit_cmp(const void *a, const void *b) {
    double x = ((const infl__cf_hit *)a)->t, y = ((const infl__cf_hit *)b)->t;
    return (x > y) - (x < y);
}

/* uniform grid over the fused vertices of the old mesh */
typedef struct infl__cf_grid {
    double x0, y0, cell;
    int32_t nx, ny;
    int32_t *start, *vertex;     /* bucket b holds vertex[start[b] .. start[b + 1]) */
} infl__cf_grid;

static int32_t infl__cf_cell(const infl__cf_grid *g, double v, double o, int32_t n) {
    double c = floor((v - o) / g->cell);
    return c < 0 ? 0 : c >= n ? n - 1 : (int32_t)c;
}

static infl_status infl__cf_grid_build(infl_ctx *ctx, const infl_mesh *m, const double *fused, double cell,
                                      infl__cf_grid *g) {
    int32_t nv = m->num_vertices;
    double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
    memset(g, 0, sizeof *g);
    for (int32_t v = 0; v < nv; v++)
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], m->vertices[3 * (size_t)v + k]);
            hi[k] = fmax(hi[k], m->vertices[3 * (size_t)v + k]);
        }
    double span = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    g->cell = fmax(cell, span / 2048); /* at most 2048^2 cells */
    if (!(g->cell > 0)) g->cell = 1;
    g->x0 = lo[0];
    g->y0 = lo[1];
    g->nx = (int32_t)((hi[0] - lo[0]) / g->cell) + 1;
    g->ny = (int32_t)((hi[1] - lo[1]) / g->cell) + 1;
    size_t nb = (size_t)g->nx * (size_t)g->ny;
    g->start = INFL__NEW(ctx, int32_t, nb + 1);
    g->vertex = INFL__NEW(ctx, int32_t, (size_t)(nv > 0 ? nv : 1));
    if (!g->start || !g->vertex) return infl__no_memory(ctx, "curves of the optimized sheet");
    memset(g->start, 0, sizeof(int32_t) * (nb + 1));
    for (int32_t pass = 0; pass < 2; pass++) {
        for (int32_t v = 0; v < nv; v++) {
            if (!(fused && fused[v] != 0)) continue;
            size_t b = (size_t)infl__cf_cell(g, m->vertices[3 * (size_t)v + 1], g->y0, g->ny) * (size_t)g->nx +
                       (size_t)infl__cf_cell(g, m->vertices[3 * (size_t)v], g->x0, g->nx);
            if (pass == 0) g->start[b + 1]++;
            else g->vertex[g->start[b]++] = v;
        }
        if (pass == 0)
            for (size_t b = 0; b < nb; b++) g->start[b + 1] += g->start[b];
        else
            for (size_t b = nb; b > 0; b--) g->start[b] = g->start[b - 1];
    }
    g->start[0] = 0;
    return INFL_OK;
}

/* fused vertices inside segment a-b, by parameter: those on it (to rounding), and those of
   the same curve within tol of it (the mesher merges points closer than its merge
   tolerance, which moves them off the segment); each vertex joins a curve once (taken) */
static infl_status infl__cf_segment_hits(infl_ctx *ctx, const infl_mesh *m, const infl__cf_grid *g, const double *curve_of,
                                        int32_t curve, const double *a, const double *b, double tol, int32_t *taken,
                                        infl__cf_hit **hits, int32_t *count, int32_t *cap) {
    double d[2] = { b[0] - a[0], b[1] - a[1] }, len2 = d[0] * d[0] + d[1] * d[1];
    *count = 0;
    if (!(len2 > 0)) return INFL_OK;
    double len = sqrt(len2);
    int32_t i0 = infl__cf_cell(g, fmin(a[0], b[0]) - tol, g->x0, g->nx), i1 = infl__cf_cell(g, fmax(a[0], b[0]) + tol, g->x0, g->nx);
    int32_t j0 = infl__cf_cell(g, fmin(a[1], b[1]) - tol, g->y0, g->ny), j1 = infl__cf_cell(g, fmax(a[1], b[1]) + tol, g->y0, g->ny);
    for (int32_t j = j0; j <= j1; j++)
        for (int32_t i = i0; i <= i1; i++) {
            size_t bk = (size_t)j * (size_t)g->nx + (size_t)i;
            for (int32_t k = g->start[bk]; k < g->start[bk + 1]; k++) {
                int32_t v = g->vertex[k];
                const double *p = m->vertices + 3 * (size_t)v;
                double t = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2;
                double off = fabs((p[0] - a[0]) * d[1] - (p[1] - a[1]) * d[0]) / len, eps = 1e-9 * (1 + len);
                int own = curve_of && curve_of[v] == (double)curve;
                if (!(t > 0 && t < 1) || t * len <= eps || (1 - t) * len <= eps) continue;
                if (!(off <= eps || (own && off <= tol)) || taken[v] == curve) continue;
                taken[v] = curve;
                if (*count == *cap) {
                    int32_t nc = *cap ? 2 * *cap : 16;
                    infl__cf_hit *nh = (infl__cf_hit *)infl__realloc(ctx, *hits, sizeof(infl__cf_hit) * (size_t)nc);
                    if (!nh) return infl__no_memory(ctx, "curves of the optimized sheet");
                    *hits = nh;
                    *cap = nc;
                }
                (*hits)[*count].t = t;
                (*hits)[(*count)++].vertex = v;
            }
        }
    qsort(*hits, (size_t)*count, sizeof **hits, infl__cf_hit_cmp);
    return INFL_OK;
}

infl_status infl__curves_follow(infl_ctx *ctx, const infl_mesh *old_sheet, const double *fused, const double *new_xy,
                                double cell, double tol, infl_curve_set *curves) {
    infl_mesh_bvh *bvh = NULL;
    infl__cf_grid g;
    infl__cf_hit *hits = NULL;
    int32_t nhits = 0, cap = 0;
    double *pts = NULL;
    int32_t *taken = INFL__NEW(ctx, int32_t, (size_t)(old_sheet->num_vertices > 0 ? old_sheet->num_vertices : 1));
    const double *curve_of = infl__design_vertex_attribute(old_sheet, "curve");
    if (!taken) return infl__no_memory(ctx, "curves of the optimized sheet");
    for (int32_t v = 0; v < old_sheet->num_vertices; v++) taken[v] = -1;
    infl_status st = infl_mesh_bvh_build(ctx, old_sheet, &bvh);
    memset(&g, 0, sizeof g);
    if (st == INFL_OK) st = infl__cf_grid_build(ctx, old_sheet, fused, cell, &g);
    for (int32_t c = 0; c < curves->num_curves && st == INFL_OK; c++) {
        infl_curve *cv = &curves->curves[c];
        int32_t np = cv->num_points, nseg = cv->closed ? np : np - 1, n = 0, room = np > 0 ? np : 1;
        pts = INFL__NEW(ctx, double, 2 * (size_t)room);
        if (!pts) { st = infl__no_memory(ctx, "curves of the optimized sheet"); break; }
        for (int32_t i = 0; i < np && st == INFL_OK; i++) {
            /* the point itself, through the old mesh's triangle that holds it */
            double q[3] = { cv->points[2 * (size_t)i], cv->points[2 * (size_t)i + 1], 0 }, p[2] = { q[0], q[1] };
            infl_closest_point cp;
            infl_mesh_bvh_closest(bvh, q, &cp);
            if (cp.face >= 0) {
                const int32_t *tri = old_sheet->triangles + 3 * (size_t)cp.face;
                p[0] = p[1] = 0;
                for (int a = 0; a < 3; a++)
                    for (int k = 0; k < 2; k++) p[k] += cp.bary[a] * new_xy[2 * (size_t)tri[a] + k];
            }
            nhits = 0;
            if (i < nseg)
                st = infl__cf_segment_hits(ctx, old_sheet, &g, curve_of, c, cv->points + 2 * (size_t)i,
                                           cv->points + 2 * (size_t)((i + 1) % np), tol, taken, &hits, &nhits, &cap);
            if (st != INFL_OK) break;
            if (n + 1 + nhits > room) {
                room = 2 * (n + 1 + nhits);
                double *np2 = (double *)infl__realloc(ctx, pts, sizeof(double) * 2 * (size_t)room);
                if (!np2) { st = infl__no_memory(ctx, "curves of the optimized sheet"); break; }
                pts = np2;
            }
            pts[2 * (size_t)n] = p[0];
            pts[2 * (size_t)n++ + 1] = p[1];
            for (int32_t h = 0; h < nhits; h++) {
                pts[2 * (size_t)n] = new_xy[2 * (size_t)hits[h].vertex];
                pts[2 * (size_t)n++ + 1] = new_xy[2 * (size_t)hits[h].vertex + 1];
            }
        }
        if (st != INFL_OK) break;
        infl__free(ctx, cv->points);
        cv->points = pts;
        cv->num_points = n;
        pts = NULL;
    }
    infl__free(ctx, pts);
    infl__free(ctx, taken);
    infl__free(ctx, hits);
    infl__free(ctx, g.start);
    infl__free(ctx, g.vertex);
    infl_mesh_bvh_free(ctx, bvh);
    return st;
}
