/* patterns — from a family and parameters to the periodic mesh of the mirrored
   2x2 cell, and infl_homogenize_cell (mesh + homog). The quadrant is meshed in
   [-h, 0] x [-aspect h, 0] conforming to its curves (the geom cell mesher), then
   reflected across x = 0 and y = 0; opposite sides of the result match because
   each is the mirror image of one quadrant side. */
#include "patterns.h"
#include <math.h>
#include <string.h>

static infl_status infl__patc_to_cell_mesh(infl_ctx *ctx, const infl__mesh2d *m, const infl_curve_set *q, double w,
                                           double hh, infl_cell_mesh *out) {
    int32_t i, k;
    memset(out, 0, sizeof *out);
    out->num_vertices = m->num_vertices;
    out->num_triangles = m->num_triangles;
    out->rest_positions = INFL__NEW(ctx, double, 2 * (size_t)m->num_vertices);
    out->triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)m->num_triangles);
    out->fused = INFL__NEW(ctx, uint8_t, m->num_vertices);
    if (!out->rest_positions || !out->triangles || !out->fused) {
        infl_cell_mesh_free(ctx, out);
        return infl__no_memory(ctx, "cell mesh");
    }
    memcpy(out->rest_positions, m->xy, sizeof(double) * 2 * (size_t)m->num_vertices);
    memcpy(out->triangles, m->tri, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    for (i = 0; i < m->num_vertices; i++) {
        double x = m->xy[2 * i], y = m->xy[2 * i + 1];
        out->fused[i] = (m->vflags[i] & (INFL__M2_FUSE_CURVE | INFL__M2_HOLE_RIM)) ? 1 : 0;
        /* fused regions (given in quadrant coordinates): fold the point back into the quadrant */
        for (k = 1; k < q->num_curves && !out->fused[i]; k++) {
            const infl_curve *c = &q->curves[k];
            double qx = -fabs(x) + 0.5 * w, qy = -fabs(y) + 0.5 * hh;
            if (c->kind != INFL_CURVE_FUSED_REGION) continue;
            if (infl__point_in_polygon(c->num_points, c->points, qx, qy)) out->fused[i] = 1;
        }
    }
    out->rect[0] = -w; out->rect[1] = -hh; out->rect[2] = w; out->rect[3] = hh;
    return INFL_OK;
}

infl_status infl_pattern_cell_mesh(infl_ctx *ctx, const infl_pattern_family *f, const double *params, double h,
                                   double resolution, infl_cell_mesh *out) {
    infl_curve_set q;
    infl__cell_mesh_opts o;
    infl__polyline *fuse = NULL, *holes = NULL;
    double **shifted = NULL, *extra[64];
    size_t fuse_cap = 0;
    int num_extra = 0;
    infl__mesh2d quad, half, full;
    int32_t k, i, nf = 0, nh = 0;
    double w = h, hh, edge;
    infl_status st;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern mesh: out is NULL");
    memset(out, 0, sizeof *out);
    memset(&quad, 0, sizeof quad);
    memset(&half, 0, sizeof half);
    memset(&full, 0, sizeof full);
    if (!(resolution > 0)) resolution = 1.0 / 25.0;
    if (resolution < 1e-3 || resolution > 0.5)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "pattern mesh: resolution %g (fraction of the cell size) outside [0.001, 0.5]", resolution);
    edge = resolution * h;
    if ((st = infl_pattern_cell_curves(ctx, f, params, h, edge, &q))) return st;
    hh = f->aspect * h;
    holes = INFL__NEW(ctx, infl__polyline, q.num_curves);
    shifted = INFL__NEW(ctx, double *, q.num_curves);
    if (!holes || !shifted) { st = infl__no_memory(ctx, "pattern mesh"); goto done; }
    for (k = 1; k < q.num_curves; k++) {
        const infl_curve *c = &q.curves[k];
        infl__polyline *pl;
        shifted[k] = INFL__NEW(ctx, double, 2 * (size_t)c->num_points);
        if (!shifted[k]) { st = infl__no_memory(ctx, "pattern mesh"); goto done; }
        for (i = 0; i < c->num_points; i++) {
            double x = c->points[2 * i] - 0.5 * w, y = c->points[2 * i + 1] - 0.5 * hh;
            /* exact side coordinates */
            if (fabs(x) < 1e-12 * w) x = 0.0;
            if (fabs(x + w) < 1e-12 * w) x = -w;
            if (fabs(y) < 1e-12 * w) y = 0.0;
            if (fabs(y + hh) < 1e-12 * w) y = -hh;
            shifted[k][2 * i] = x;
            shifted[k][2 * i + 1] = y;
        }
        if (c->kind == INFL_CURVE_FUSED_REGION) {
            /* its edges are fusing lines, except those on a cell side */
            for (i = 0; i < c->num_points; i++) {
                const double *a = shifted[k] + 2 * i, *b = shifted[k] + 2 * ((i + 1) % c->num_points);
                if ((a[0] == b[0] && (a[0] == 0.0 || a[0] == -w)) || (a[1] == b[1] && (a[1] == 0.0 || a[1] == -hh)))
                    continue;
                if (!infl__grow(ctx, (void **)&fuse, sizeof *fuse, &fuse_cap, (size_t)nf + 1)) {
                    st = infl__no_memory(ctx, "pattern mesh");
                    goto done;
                }
                fuse[nf].num_points = 2;
                fuse[nf].xy = shifted[k] + 2 * i;
                fuse[nf].closed = 0;
                if (i == c->num_points - 1) {
                    /* the closing edge: needs its two points contiguous */
                    double *seg2 = INFL__NEW(ctx, double, 4);
                    if (!seg2 || num_extra >= 64) { infl__free(ctx, seg2); st = infl__no_memory(ctx, "pattern mesh"); goto done; }
                    memcpy(seg2, a, 2 * sizeof(double));
                    memcpy(seg2 + 2, b, 2 * sizeof(double));
                    extra[num_extra++] = seg2;
                    fuse[nf].xy = seg2;
                }
                nf++;
            }
            continue;
        }
        if (c->kind == INFL_CURVE_HOLE) {
            pl = &holes[nh++];
        } else {
            if (!infl__grow(ctx, (void **)&fuse, sizeof *fuse, &fuse_cap, (size_t)nf + 1)) {
                st = infl__no_memory(ctx, "pattern mesh");
                goto done;
            }
            pl = &fuse[nf++];
        }
        pl->num_points = c->num_points;
        pl->xy = shifted[k];
        pl->closed = c->closed;
    }
    infl__cell_mesh_defaults(&o);
    o.x0 = -w; o.y0 = -hh; o.x1 = 0.0; o.y1 = 0.0;
    /* the geom mesher keeps edges below its target; 1.5x gives a mean edge close to the
       resolution (h/25: ~3k vertices per sheet for the 2h x 2h cell, as the reference meshes) */
    o.target_edge = 1.5 * edge;
    o.fuse = fuse; o.num_fuse = nf;
    o.holes = holes; o.num_holes = nh;
    if ((st = infl__cell_mesh(ctx, &o, &quad))) goto done;
    if ((st = infl__mesh2d_mirror(ctx, &quad, 0, 0.0, &half))) goto done;
    if ((st = infl__mesh2d_mirror(ctx, &half, 1, 0.0, &full))) goto done;
    st = infl__patc_to_cell_mesh(ctx, &full, &q, w, hh, out);
done:
    if (shifted)
        for (k = 0; k < q.num_curves; k++) infl__free(ctx, shifted[k]);
    infl__free(ctx, shifted);
    for (k = 0; k < num_extra; k++) infl__free(ctx, extra[k]);
    infl__free(ctx, fuse);
    infl__free(ctx, holes);
    infl__mesh2d_free(ctx, &quad);
    infl__mesh2d_free(ctx, &half);
    infl__mesh2d_free(ctx, &full);
    infl_curve_set_free(ctx, &q);
    return st;
}

infl_status infl_homogenize_cell(infl_ctx *ctx, const infl_pattern_family *f, const double *params,
                                 const infl_homog_opts *opts_in, infl_homog_result *result) {
    infl_homog_opts opts;
    infl_cell_mesh mesh;
    infl_status st;
    double t0 = infl__seconds();
    if (!result) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "homogenize: result is NULL");
    memset(result, 0, sizeof *result);
    if (opts_in) opts = *opts_in;
    else infl_homog_opts_defaults(&opts);
    if (!(opts.cell_size_mm > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "homogenize: cell size %g mm", opts.cell_size_mm);
    st = infl_pattern_cell_mesh(ctx, f, params, opts.cell_size_mm, opts.resolution, &mesh);
    if (st) return st;
    st = infl_homogenize_mesh(ctx, &mesh, &opts, result);
    if (st == INFL_OK) result->seconds = infl__seconds() - t0;
    infl_cell_mesh_free(ctx, &mesh);
    return st;
}
