/* geom/cdt_sheet.c — infl_sheet_mesh: the sheet's curves (outline, fusing curves,
   holes) as a planar straight-line graph, constrained Delaunay, refinement, and
   the result as an infl_mesh with vertex marks. */
#include <math.h>
#include <string.h>

void infl_sheet_mesh_defaults(infl_sheet_mesh_opts *o) {
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->min_angle_deg = 28.0;
    o->merge_tol = 1e-6;
    o->max_steiner = 20000000;
}

typedef struct infl__sh_dom { const infl_curve_set *cs; } infl__sh_dom;
static int infl__sh_inside(void *user, double x, double y) {
    const infl_curve_set *cs = ((const infl__sh_dom *)user)->cs;
    int32_t k;
    int in = 0;
    for (k = 0; k < cs->num_curves; k++)
        if (cs->curves[k].kind == INFL_CURVE_OUTLINE && infl__point_in_polygon(cs->curves[k].num_points, cs->curves[k].points, x, y))
            in = !in;
    if (!in) return 0;
    for (k = 0; k < cs->num_curves; k++)
        if (cs->curves[k].kind == INFL_CURVE_HOLE && infl__point_in_polygon(cs->curves[k].num_points, cs->curves[k].points, x, y))
            return 0;
    return 1;
}
static uint8_t infl__sh_flags(void *user, int32_t id) {
    const infl_curve_set *cs = ((const infl__sh_dom *)user)->cs;
    int kind = id >= 0 && id < cs->num_curves ? cs->curves[id].kind : -1;
    if (kind == INFL_CURVE_OUTLINE) return INFL__M2_FUSED | INFL__M2_BOUNDARY;
    if (kind == INFL_CURVE_HOLE) return INFL__M2_FUSED | INFL__M2_HOLE_RIM;
    if (kind == INFL_CURVE_FUSE) return INFL__M2_FUSED | INFL__M2_FUSE_CURVE;
    return 0;
}

/* A triangle whose three vertices lie on curves is welded in the simulation (both sheets
   share its vertices) although only its edges are welded: a sliver where a curve meets the
   outline or another curve at a small angle, whose area changes with the triangulation.
   Each unconstrained edge between two curve vertices (a chord) longer than min_len is split
   at its midpoint by a free vertex. Legalizing only makes edges at the new vertex, so no new
   chord appears and the loop ends. Returns 0 when out of memory. */
static int infl__sh_on_curve(const infl__cdt *c, int32_t v) {
    return c->vtype[v] == INFL__CDT_V_SEGMENT || (c->vtype[v] == INFL__CDT_V_INPUT && c->vdeg[v] > 0);
}
static int infl__sh_split_chords(infl__cdt *c, double min_len, int32_t *split) {
    infl__cdt_stack st;
    int32_t t;
    int k, ok = 1;
    memset(&st, 0, sizeof st);
    *split = 0;
    for (t = 0; t < c->nt && ok; t++) {
        if (c->tdead[t]) continue;
        for (k = 0; k < 3; k++) {
            int32_t e = 3 * t + k, a = c->tv[3 * t + (k + 1) % 3], b = c->tv[3 * t + (k + 2) % 3], x;
            const double *pa = c->xy + 2 * a, *pb = c->xy + 2 * b;
            if (c->tc[e] || c->tn[e] < 0 || c->tdead[c->tn[e] / 3] || !infl__sh_on_curve(c, a) || !infl__sh_on_curve(c, b))
                continue;
            if (hypot(pb[0] - pa[0], pb[1] - pa[1]) < min_len) continue;
            x = infl__cdt_add_vertex(c, 0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), INFL__CDT_V_FREE);
            if (x < 0 || !infl__cdt_split_edge(c, t, k, x, &st) || !infl__cdt_legalize(c, &st, NULL, NULL)) {
                ok = 0;
                break;
            }
            ++*split;
            t--; /* t changed: look at it again */
            break;
        }
    }
    infl__free(c->ctx, st.a);
    return ok;
}

static int infl__sh_attr(infl_ctx *ctx, infl_mesh_attribute *a, const char *name, int32_t nv) {
    memset(a, 0, sizeof *a);
    strncpy(a->name, name, sizeof a->name - 1);
    a->domain = INFL_ATTR_VERTEX;
    a->components = 1;
    a->values = INFL__NEW(ctx, double, nv ? nv : 1);
    return a->values != NULL;
}

infl_status infl_sheet_mesh_ex(infl_ctx *ctx, const infl_curve_set *cs, const infl_sheet_mesh_opts *opts,
                               infl_mesh *out, infl_sheet_mesh_info *info) {
    infl_sheet_mesh_opts def;
    infl__pslg in;
    infl__cdt c;
    infl__refine_opts ro;
    infl__mesh2d m;
    infl__sh_dom dom;
    double *pts = NULL, t0 = infl__seconds();
    int32_t *segs = NULL, *ids = NULL, np = 0, ns = 0, k, outlines = 0;
    size_t cap_p = 0, cap_s = 0, cap_i = 0;
    infl_status st = INFL_OK;
    if (out) memset(out, 0, sizeof *out);
    if (info) memset(info, 0, sizeof *info);
    if (!ctx) return INFL_ERR_INVALID_ARGUMENT;
    if (!cs || !out || cs->num_curves < 0 || (cs->num_curves && !cs->curves))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet mesh: no curves or no output");
    if (!opts) { infl_sheet_mesh_defaults(&def); opts = &def; }
    memset(&c, 0, sizeof c);
    memset(&m, 0, sizeof m);
    st = infl__sheet_check(ctx, cs, "sheet", NULL);
    if (st) return st;
    for (k = 0; k < cs->num_curves; k++) outlines += cs->curves[k].kind == INFL_CURVE_OUTLINE;
    if (!outlines) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet mesh: the sheet has no outline curve");
    if (!(opts->max_edge_length >= 0) || !(opts->max_area >= 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "sheet mesh: max_edge_length and max_area must be >= 0");
    /* curves as segment chains (resampled at the edge length when one is given) */
    for (k = 0; k < cs->num_curves; k++) {
        const infl_curve *cv = cs->curves + k;
        int closed = cv->closed && cv->num_points >= 3;
        int32_t n = cv->num_points, j, first = np;
        double *rxy = NULL;
        const double *src = cv->points;
        if (opts->max_edge_length > 0) {
            st = infl__polyline_resample(ctx, cv->num_points, cv->points, closed, opts->max_edge_length, 1e-9, &n, &rxy);
            if (st) goto done;
            src = rxy;
        }
        if (!infl__grow(ctx, (void **)&pts, 2 * sizeof(double), &cap_p, (size_t)np + (size_t)n) ||
            !infl__grow(ctx, (void **)&segs, 2 * sizeof(int32_t), &cap_s, (size_t)ns + (size_t)n) ||
            !infl__grow(ctx, (void **)&ids, sizeof(int32_t), &cap_i, (size_t)ns + (size_t)n)) {
            infl__free(ctx, rxy);
            st = infl__no_memory(ctx, "sheet mesh");
            goto done;
        }
        for (j = 0; j < n; j++) {
            pts[2 * np] = src[2 * j];
            pts[2 * np + 1] = src[2 * j + 1];
            if (j > 0) { segs[2 * ns] = np - 1; segs[2 * ns + 1] = np; ids[ns] = k; ns++; }
            np++;
        }
        if (closed && n >= 3) { segs[2 * ns] = np - 1; segs[2 * ns + 1] = first; ids[ns] = k; ns++; }
        infl__free(ctx, rxy);
    }
    memset(&in, 0, sizeof in);
    in.num_points = np;
    in.points = pts;
    in.num_segments = ns;
    in.segments = segs;
    in.segment_ids = ids;
    dom.cs = cs;
    in.inside = infl__sh_inside;
    in.inside_user = &dom;
    in.merge_tol = opts->merge_tol > 0 ? opts->merge_tol : 1e-6;
    st = infl__cdt_build(ctx, &in, &c);
    if (st) goto done;
    infl__refine_defaults(&ro);
    ro.min_angle_deg = opts->min_angle_deg;
    ro.max_area = opts->max_area;
    ro.max_edge = opts->max_edge_length;
    ro.max_steiner = opts->max_steiner > 0 ? opts->max_steiner : 20000000;
    st = infl__cdt_refine(&c, &ro);
    if (st) goto done;
    /* no welded slivers; refining again restores the angle bound, and the segment splits
       of that refinement can make new chords. Where two curves meet at a small angle every
       round makes shorter ones: chords under a tenth of the edge length (or 1e-3 of the
       sheet without one) stay, so a few rounds end it */
    double min_len = fmax(c.tol, opts->max_edge_length > 0 ? 0.1 * opts->max_edge_length
                                                          : 1e-3 * fmax(c.bbox[2] - c.bbox[0], c.bbox[3] - c.bbox[1]));
    for (k = 0; !opts->keep_slivers && k < 12; k++) {
        int32_t split;
        if (!infl__sh_split_chords(&c, min_len, &split)) goto nomem;
        if (!split) break;
        c.report.steiner += split;
        st = infl__cdt_refine(&c, &ro);
        if (st) goto done;
    }
    st = infl__cdt_extract(&c, infl__sh_flags, &dom, &m);
    if (st) goto done;
    /* into an infl_mesh */
    out->vertices = INFL__NEW(ctx, double, 3 * (size_t)(m.num_vertices ? m.num_vertices : 1));
    out->triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)(m.num_triangles ? m.num_triangles : 1));
    out->attributes = INFL__NEW(ctx, infl_mesh_attribute, 4);
    if (!out->vertices || !out->triangles || !out->attributes) goto nomem;
    out->num_attributes = 4;
    if (!infl__sh_attr(ctx, &out->attributes[0], "fused", m.num_vertices) ||
        !infl__sh_attr(ctx, &out->attributes[1], "hole_rim", m.num_vertices) ||
        !infl__sh_attr(ctx, &out->attributes[2], "boundary", m.num_vertices) ||
        !infl__sh_attr(ctx, &out->attributes[3], "curve", m.num_vertices))
        goto nomem;
    out->num_vertices = m.num_vertices;
    out->num_triangles = m.num_triangles;
    for (k = 0; k < m.num_vertices; k++) {
        out->vertices[3 * k] = m.xy[2 * k];
        out->vertices[3 * k + 1] = m.xy[2 * k + 1];
        out->vertices[3 * k + 2] = 0.0;
        out->attributes[0].values[k] = (m.vflags[k] & INFL__M2_FUSED) ? 1.0 : 0.0;
        out->attributes[1].values[k] = (m.vflags[k] & INFL__M2_HOLE_RIM) ? 1.0 : 0.0;
        out->attributes[2].values[k] = (m.vflags[k] & INFL__M2_BOUNDARY) ? 1.0 : 0.0;
        out->attributes[3].values[k] = (double)m.vcurve[k];
    }
    memcpy(out->triangles, m.tri, 3 * (size_t)m.num_triangles * sizeof(int32_t));
    if (info) {
        info->merged_points = c.report.merged_points;
        info->split_at_vertex = c.report.split_at_vertex;
        info->crossings = c.report.crossings;
        info->small_input_angles = c.report.small_input_angles;
        info->steiner = c.report.steiner;
        info->min_angle_deg = c.report.min_angle_deg;
        info->mean_min_angle_deg = c.report.mean_min_angle_deg;
        info->seconds = infl__seconds() - t0;
    }
    goto done;
nomem:
    st = infl__no_memory(ctx, "sheet mesh");
done:
    if (st && out) infl_mesh_free(ctx, out);
    infl__mesh2d_free(ctx, &m);
    infl__cdt_free(&c);
    infl__free(ctx, pts);
    infl__free(ctx, segs);
    infl__free(ctx, ids);
    return st;
}

infl_status infl_sheet_mesh(infl_ctx *ctx, const infl_curve_set *curves, const infl_sheet_mesh_opts *opts, infl_mesh *out) {
    return infl_sheet_mesh_ex(ctx, curves, opts, out, NULL);
}
