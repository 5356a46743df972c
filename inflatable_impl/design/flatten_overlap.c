/* design — global self-overlap of a flattening (beyond the paper, its §9.2
   limitation): flipped triangles and crossings of the flat boundary. For a disk with
   holes, a map without flips whose boundary loops do not cross is globally injective
   (every point of the plane is covered by the winding number of the boundary, 0 or 1). */
#include "design.h"
#include <stdlib.h>

static double infl__design_orient2(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Closed segments ab and cd intersect (touching counts). */
static int infl__design_segments_cross(const double *a, const double *b, const double *c, const double *d) {
    double o1 = infl__design_orient2(a, b, c), o2 = infl__design_orient2(a, b, d);
    double o3 = infl__design_orient2(c, d, a), o4 = infl__design_orient2(c, d, b);
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 1;
#define INFL__DESIGN_ON_SEG(p, q, r) (fmin((p)[0], (q)[0]) <= (r)[0] && (r)[0] <= fmax((p)[0], (q)[0]) && \
                                      fmin((p)[1], (q)[1]) <= (r)[1] && (r)[1] <= fmax((p)[1], (q)[1]))
    if (o1 == 0 && INFL__DESIGN_ON_SEG(a, b, c)) return 1;
    if (o2 == 0 && INFL__DESIGN_ON_SEG(a, b, d)) return 1;
    if (o3 == 0 && INFL__DESIGN_ON_SEG(c, d, a)) return 1;
    if (o4 == 0 && INFL__DESIGN_ON_SEG(c, d, b)) return 1;
#undef INFL__DESIGN_ON_SEG
    return 0;
}

/* Counts crossing pairs among segments (endpoints given by vertex index into uv);
   pairs sharing a vertex are skipped. first[2] receives one pair (segment ids). */
int64_t infl__design_count_crossings(infl_ctx *ctx, const double *uv, int32_t nseg, const int32_t *seg_vertices,
                                     int32_t first[2], infl_status *status);
int64_t infl__design_count_crossings(infl_ctx *ctx, const double *uv, int32_t nseg, const int32_t *seg_vertices,
                                     int32_t first[2], infl_status *status) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, mean = 0, cell;
    int32_t i, gx, gy, *cell_start = NULL, *cell_items = NULL, *fill = NULL;
    int64_t crossings = 0, ncells, total = 0, c;
    *status = INFL_OK;
    first[0] = first[1] = -1;
    if (nseg < 2) return 0;
    for (i = 0; i < nseg; i++) {
        const double *a = uv + 2 * seg_vertices[2 * i], *b = uv + 2 * seg_vertices[2 * i + 1];
        int k;
        for (k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], fmin(a[k], b[k]));
            hi[k] = fmax(hi[k], fmax(a[k], b[k]));
        }
        mean += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
    }
    mean /= nseg;
    cell = 2 * mean;
    if (!(cell > 0) || !isfinite(cell)) cell = 1;
    {
        double ex = (hi[0] - lo[0]) / cell + 1, ey = (hi[1] - lo[1]) / cell + 1, limit = 4.0 * nseg + 16;
        if (ex * ey > limit) {
            double f = sqrt(ex * ey / limit);
            cell *= f;
        }
        gx = (int32_t)((hi[0] - lo[0]) / cell) + 1;
        gy = (int32_t)((hi[1] - lo[1]) / cell) + 1;
    }
    ncells = (int64_t)gx * gy;
    cell_start = INFL__NEW(ctx, int32_t, ncells + 1);
    fill = INFL__NEW(ctx, int32_t, ncells + 1);
    if (!cell_start || !fill) goto oom;
    /* two passes: count, then fill */
    for (int pass = 0; pass < 2; pass++) {
        for (i = 0; i < nseg; i++) {
            const double *a = uv + 2 * seg_vertices[2 * i], *b = uv + 2 * seg_vertices[2 * i + 1];
            int32_t x0 = (int32_t)((fmin(a[0], b[0]) - lo[0]) / cell), x1 = (int32_t)((fmax(a[0], b[0]) - lo[0]) / cell);
            int32_t y0 = (int32_t)((fmin(a[1], b[1]) - lo[1]) / cell), y1 = (int32_t)((fmax(a[1], b[1]) - lo[1]) / cell);
            int32_t x, y;
            if (x1 >= gx) x1 = gx - 1;
            if (y1 >= gy) y1 = gy - 1;
            for (y = y0; y <= y1; y++)
                for (x = x0; x <= x1; x++) {
                    int64_t id = (int64_t)y * gx + x;
                    if (pass == 0) cell_start[id + 1]++;
                    else cell_items[fill[id]++] = i;
                }
        }
        if (pass == 0) {
            for (c = 0; c < ncells; c++) cell_start[c + 1] += cell_start[c];
            total = cell_start[ncells];
            cell_items = INFL__NEW(ctx, int32_t, total > 0 ? total : 1);
            if (!cell_items) goto oom;
            for (c = 0; c < ncells; c++) fill[c] = cell_start[c];
        }
    }
    for (c = 0; c < ncells; c++) {
        int32_t p, q;
        int32_t cx = (int32_t)(c % gx), cy = (int32_t)(c / gx);
        for (p = cell_start[c]; p < cell_start[c + 1]; p++)
            for (q = p + 1; q < cell_start[c + 1]; q++) {
                int32_t s = cell_items[p], u = cell_items[q];
                const int32_t *sv = seg_vertices + 2 * s, *uvv = seg_vertices + 2 * u;
                const double *a, *b, *d, *e;
                double mx, my;
                if (sv[0] == uvv[0] || sv[0] == uvv[1] || sv[1] == uvv[0] || sv[1] == uvv[1]) continue;
                a = uv + 2 * sv[0]; b = uv + 2 * sv[1]; d = uv + 2 * uvv[0]; e = uv + 2 * uvv[1];
                /* count the pair once: in the cell holding the low corner of the bbox overlap */
                mx = fmax(fmin(a[0], b[0]), fmin(d[0], e[0]));
                my = fmax(fmin(a[1], b[1]), fmin(d[1], e[1]));
                if ((int32_t)((mx - lo[0]) / cell) != cx && !((int32_t)((mx - lo[0]) / cell) >= gx && cx == gx - 1)) continue;
                if ((int32_t)((my - lo[1]) / cell) != cy && !((int32_t)((my - lo[1]) / cell) >= gy && cy == gy - 1)) continue;
                if (infl__design_segments_cross(a, b, d, e)) {
                    if (crossings == 0) { first[0] = s < u ? s : u; first[1] = s < u ? u : s; }
                    crossings++;
                }
            }
    }
    infl__free(ctx, cell_start);
    infl__free(ctx, cell_items);
    infl__free(ctx, fill);
    return crossings;
oom:
    infl__free(ctx, cell_start);
    infl__free(ctx, cell_items);
    infl__free(ctx, fill);
    *status = infl__no_memory(ctx, "overlap check");
    return 0;
}

infl_status infl_flat_overlap_check(infl_ctx *ctx, const infl_mesh *target, const double *uv,
                                    infl_overlap_report *report) {
    infl__design_topology topo;
    infl_overlap_report r;
    infl_status st;
    int32_t t, nb, i, *segs = NULL, first[2];
    const int32_t *tri;
    memset(report, 0, sizeof *report);
    if (!uv) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "overlap check: uv is NULL");
    st = infl__design_topology_build(ctx, target, &topo);
    if (st != INFL_OK) return st;
    tri = target->triangles;
    memset(&r, 0, sizeof r);
    r.first_flipped = -1;
    r.first_crossing[0] = r.first_crossing[1] = -1;
    for (t = 0; t < target->num_triangles; t++) {
        const double *a = uv + 2 * tri[3 * t], *b = uv + 2 * tri[3 * t + 1], *c = uv + 2 * tri[3 * t + 2];
        if (!(infl__design_orient2(a, b, c) > 0)) {
            if (r.first_flipped < 0) r.first_flipped = t;
            r.flipped_triangles++;
        }
    }
    nb = topo.loop_start[topo.num_boundary_loops];
    segs = INFL__NEW(ctx, int32_t, 2 * (size_t)(nb > 0 ? nb : 1));
    if (!segs) { st = infl__no_memory(ctx, "overlap check"); goto done; }
    for (i = 0; i < nb; i++) {
        int32_t h = topo.loop_halfedges[i];
        segs[2 * i] = infl__design_tail(tri, h);
        segs[2 * i + 1] = infl__design_head(tri, h);
    }
    {
        int64_t n = infl__design_count_crossings(ctx, uv, nb, segs, first, &st);
        if (st != INFL_OK) goto done;
        r.boundary_intersections = n > INT32_MAX ? INT32_MAX : (int32_t)n;
        if (first[0] >= 0) {
            r.first_crossing[0] = topo.loop_halfedges[first[0]];
            r.first_crossing[1] = topo.loop_halfedges[first[1]];
        }
    }
    r.overlapping = r.flipped_triangles > 0 || r.boundary_intersections > 0;
    *report = r;
done:
    infl__free(ctx, segs);
    infl__design_topology_free(ctx, &topo);
    return st;
}
