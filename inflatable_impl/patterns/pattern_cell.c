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

static infl_status infl__patc_mesh_supercell(infl_ctx *ctx, const infl_pattern_family *f, const double *params,
                                             double h, double edge, infl__mesh2d *out) {
    infl_curve_set sc;
    infl__cell_mesh_opts o;
    infl__polyline *fuse = NULL, *holes = NULL;
    int32_t k, nf = 0, nh = 0;
    double hh = f->aspect * h;
    infl_status st = infl_pattern_supercell_curves(ctx, f, params, h, edge, &sc);
    if (st) return st;
    fuse = INFL__NEW(ctx, infl__polyline, sc.num_curves);
    holes = INFL__NEW(ctx, infl__polyline, sc.num_curves);
    if (!fuse || !holes) { st = infl__no_memory(ctx, "pattern mesh"); goto done; }
    /* shift the window by h/2 in x (homogenization is invariant to it) so that curves on the
       mirror lines x = 0, +-h move off the periodic sides; wrap into [-h, h], drop duplicates */
    for (k = 1; k < sc.num_curves; k++) {
        infl_curve *c = &sc.curves[k];
        int32_t i, j;
        int wrapped = 0;
        for (i = 0; i < c->num_points; i++) {
            c->points[2 * i] += 0.5 * h;
            if (c->points[2 * i] > h + 1e-12 * h) wrapped++;
        }
        if (wrapped == c->num_points)
            for (i = 0; i < c->num_points; i++) c->points[2 * i] -= 2.0 * h;
        else if (wrapped) {
            st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "pattern %s: a curve crosses the shifted cell side", f->name);
            goto done;
        }
        for (j = 1; j < k; j++) {
            const infl_curve *o2 = &sc.curves[j];
            int same = o2->num_points == c->num_points && o2->num_points > 0;
            for (i = 0; same && i < c->num_points; i++)
                if (fabs(o2->points[2 * i] - c->points[2 * i]) > 1e-9 * h || fabs(o2->points[2 * i + 1] - c->points[2 * i + 1]) > 1e-9 * h) same = 0;
            if (same) { c->num_points = 0; break; }
        }
    }
    for (k = 1; k < sc.num_curves; k++) {
        const infl_curve *c = &sc.curves[k];
        infl__polyline *pl;
        if (c->num_points == 0) continue;
        if (c->kind == INFL_CURVE_FUSED_REGION) {
            st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "pattern %s: fused regions need the mirrored mesh", f->name);
            goto done;
        }
        pl = c->kind == INFL_CURVE_HOLE ? &holes[nh++] : &fuse[nf++];
        pl->num_points = c->num_points;
        pl->xy = c->points;
        pl->closed = c->closed;
    }
    infl__cell_mesh_defaults(&o);
    o.x0 = -h; o.y0 = -hh; o.x1 = h; o.y1 = hh;
    o.target_edge = 1.5 * edge;
    o.fuse = fuse; o.num_fuse = nf;
    o.holes = holes; o.num_holes = nh;
    infl__clear_message(ctx);
    st = infl__cell_mesh(ctx, &o, out);
done:
    infl__free(ctx, fuse);
    infl__free(ctx, holes);
    infl_curve_set_free(ctx, &sc);
    return st;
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
    /* a curve piece along a quadrant side would be copied to the opposite side by the periodic
       mesher: such patterns (three_star) are meshed as the 2x2 cell directly */
    {
        int on_side = 0;
        for (k = 1; k < q.num_curves && !on_side; k++) {
            const infl_curve *c = &q.curves[k];
            for (i = 0; i + 1 < c->num_points && !on_side; i++) {
                const double *a = c->points + 2 * i, *b = a + 2;
                double t = 1e-9 * w;
                if ((fabs(fabs(a[0]) - 0.5 * w) < t && fabs(b[0] - a[0]) < t) ||
                    (fabs(fabs(a[1]) - 0.5 * hh) < t && fabs(b[1] - a[1]) < t))
                    on_side = 1;
            }
        }
        st = on_side ? INFL_ERR_UNSUPPORTED : infl__cell_mesh(ctx, &o, &quad);
    }
    if (st == INFL_OK) {
        if ((st = infl__mesh2d_mirror(ctx, &quad, 0, 0.0, &half))) goto done;
        if ((st = infl__mesh2d_mirror(ctx, &half, 1, 0.0, &full))) goto done;
    } else if (st != INFL_ERR_NO_MEMORY && st != INFL_ERR_CANCELLED) {
        /* curves along a side of the quadrant without a partner on the opposite side (three_star:
           the arms on the mirror lines) do not suit the periodic mesher: mesh the 2x2 cell itself,
           whose sides are partners by construction (the mesh is then only approximately mirror
           symmetric) */
        st = infl__patc_mesh_supercell(ctx, f, params, h, edge, &full);
        if (st) goto done;
    } else {
        goto done;
    }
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
