/* geom/periodic.c — periodic meshing of a rectangular cell (identical vertex
   layouts on opposite sides: the side points are laid out once and copied, and
   refinement mirrors every side split), the periodic identification map, mirror
   construction and 2x2 supercells with exact vertex matching. */
#include <math.h>
#include <string.h>

void infl__cell_mesh_defaults(infl__cell_mesh_opts *o) {
    memset(o, 0, sizeof *o);
    o->x0 = 0; o->y0 = 0; o->x1 = 1; o->y1 = 1;
    o->min_angle_deg = 28.0;
    o->max_steiner = 20000000;
}

typedef struct infl__pc_build {
    infl_ctx *ctx;
    double *pts; size_t cap_pts; int32_t np;
    int32_t *segs; size_t cap_segs; int32_t ns;
    int32_t *ids; size_t cap_ids;
} infl__pc_build;

static int32_t infl__pc_point(infl__pc_build *b, double x, double y) {
    if (!infl__grow(b->ctx, (void **)&b->pts, 2 * sizeof(double), &b->cap_pts, (size_t)b->np + 1)) return -1;
    b->pts[2 * b->np] = x;
    b->pts[2 * b->np + 1] = y;
    return b->np++;
}
static int infl__pc_seg(infl__pc_build *b, int32_t p, int32_t q, int32_t id) {
    size_t c2 = b->cap_ids;
    if (!infl__grow(b->ctx, (void **)&b->segs, 2 * sizeof(int32_t), &b->cap_segs, (size_t)b->ns + 1)) return 0;
    if (!infl__grow(b->ctx, (void **)&b->ids, sizeof(int32_t), &c2, (size_t)b->ns + 1)) return 0;
    b->cap_ids = c2;
    b->segs[2 * b->ns] = p;
    b->segs[2 * b->ns + 1] = q;
    b->ids[b->ns] = id;
    b->ns++;
    return 1;
}

static int infl__pc_cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct infl__pc_inside {
    const infl__cell_mesh_opts *o;
} infl__pc_inside;
static int infl__pc_inside_fn(void *user, double x, double y) {
    const infl__cell_mesh_opts *o = ((const infl__pc_inside *)user)->o;
    int32_t k;
    if (x < o->x0 || x > o->x1 || y < o->y0 || y > o->y1) return 0;
    for (k = 0; k < o->num_holes; k++)
        if (infl__point_in_polygon(o->holes[k].num_points, o->holes[k].xy, x, y)) return 0;
    return 1;
}

typedef struct infl__pc_flags { int32_t nfuse, nholes; } infl__pc_flags;
static uint8_t infl__pc_flags_of(void *user, int32_t id) {
    const infl__pc_flags *f = (const infl__pc_flags *)user;
    if (id < f->nfuse) return INFL__M2_FUSED | INFL__M2_FUSE_CURVE;
    if (id < f->nfuse + f->nholes) return INFL__M2_FUSED | INFL__M2_HOLE_RIM;
    return INFL__M2_BOUNDARY;
}

/* side values: sorted unique coordinates along a pair of opposite sides */
typedef struct infl__pc_vals { double *v; size_t n, cap; } infl__pc_vals;
static int infl__pc_val(infl_ctx *ctx, infl__pc_vals *s, double v) {
    if (!infl__grow(ctx, (void **)&s->v, sizeof(double), &s->cap, s->n + 1)) return 0;
    s->v[s->n++] = v;
    return 1;
}

infl_status infl__cell_mesh(infl_ctx *ctx, const infl__cell_mesh_opts *o, infl__mesh2d *out) {
    infl__pc_build b;
    infl__pc_vals vy = {0}, vx = {0}, vyr = {0}, vxt = {0};
    int periodic = !o->non_periodic;
    infl__polyline_set pieces = {0};
    infl__pslg in;
    infl__cdt c;
    infl__refine_opts ro;
    infl__pc_inside ins;
    infl__pc_flags fl;
    int32_t *pv = NULL, *left = NULL, *right = NULL, *bottom = NULL, *top = NULL, k, side_base;
    double w = o->x1 - o->x0, hgt = o->y1 - o->y0, he, tol;
    infl_status st = INFL_OK;
    size_t i;
    memset(out, 0, sizeof *out);
    memset(&b, 0, sizeof b);
    memset(&c, 0, sizeof c);
    b.ctx = ctx;
    if (!(w > 0) || !(hgt > 0) || !isfinite(w) || !isfinite(hgt))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: cell [%g,%g]x[%g,%g] is empty", o->x0, o->x1, o->y0, o->y1);
    he = o->target_edge > 0 ? o->target_edge : fmin(w, hgt) / 20.0;
    if (fmax(w, hgt) / he > 1e5 || (w / he) * (hgt / he) > 5e7)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: target edge %g is too small for the cell", he);
    tol = o->merge_tol > 0 ? o->merge_tol : 1e-9 * fmax(w, hgt);
    side_base = o->num_fuse + o->num_holes;
    /* fusing curves clipped to the cell and resampled; ends on a side snapped onto it */
    {
        double rect[8];
        rect[0] = o->x0; rect[1] = o->y0; rect[2] = o->x1; rect[3] = o->y0;
        rect[4] = o->x1; rect[5] = o->y1; rect[6] = o->x0; rect[7] = o->y1;
        if (!infl__pc_val(ctx, &vy, o->y0) || !infl__pc_val(ctx, &vy, o->y1) || !infl__pc_val(ctx, &vx, o->x0) ||
            !infl__pc_val(ctx, &vx, o->x1) || !infl__pc_val(ctx, &vyr, o->y0) || !infl__pc_val(ctx, &vyr, o->y1) ||
            !infl__pc_val(ctx, &vxt, o->x0) || !infl__pc_val(ctx, &vxt, o->x1))
            goto nomem;
        for (k = 0; k < o->num_fuse; k++) {
            const infl__polyline *l = o->fuse + k;
            int32_t first = pieces.num, pc;
            if (l->num_points < 2 || !l->xy) continue;
            st = infl__polyline_clip_convex(ctx, l->num_points, l->xy, l->closed, 4, rect, &pieces);
            if (st) goto done;
            for (pc = first; pc < pieces.num; pc++) {
                int32_t s0 = pieces.start[pc], n = pieces.start[pc + 1] - s0, rn, j, prev = -1;
                double *rxy = NULL;
                int closed = l->closed && pieces.num - first == 1 && n == l->num_points + 1;
                if (n < 2) continue;
                for (j = 0; j < n; j += n - 1) {
                    double *p = pieces.xy + 2 * (s0 + j);
                    if (fabs(p[0] - o->x0) <= tol) p[0] = o->x0;
                    if (fabs(p[0] - o->x1) <= tol) p[0] = o->x1;
                    if (fabs(p[1] - o->y0) <= tol) p[1] = o->y0;
                    if (fabs(p[1] - o->y1) <= tol) p[1] = o->y1;
                    if ((p[0] == o->x0 || (periodic && p[0] == o->x1)) && !infl__pc_val(ctx, &vy, p[1])) goto nomem;
                    if ((p[0] == o->x1 || (periodic && p[0] == o->x0)) && !infl__pc_val(ctx, &vyr, p[1])) goto nomem;
                    if ((p[1] == o->y0 || (periodic && p[1] == o->y1)) && !infl__pc_val(ctx, &vx, p[0])) goto nomem;
                    if ((p[1] == o->y1 || (periodic && p[1] == o->y0)) && !infl__pc_val(ctx, &vxt, p[0])) goto nomem;
                    if (n == 1) break;
                }
                st = infl__polyline_resample(ctx, closed ? n - 1 : n, pieces.xy + 2 * s0, closed, he, 1e-9, &rn, &rxy);
                if (st) goto done;
                {
                    int32_t p0 = -1;
                    for (j = 0; j < rn; j++) {
                        int32_t p;
                        double *q = rxy + 2 * j;
                        /* points on a side (a curve along a side) join the side layouts */
                        if (fabs(q[0] - o->x0) <= tol) q[0] = o->x0;
                        if (fabs(q[0] - o->x1) <= tol) q[0] = o->x1;
                        if (fabs(q[1] - o->y0) <= tol) q[1] = o->y0;
                        if (fabs(q[1] - o->y1) <= tol) q[1] = o->y1;
                        if (((q[0] == o->x0 || (periodic && q[0] == o->x1)) && !infl__pc_val(ctx, &vy, q[1])) ||
                            ((q[0] == o->x1 || (periodic && q[0] == o->x0)) && !infl__pc_val(ctx, &vyr, q[1])) ||
                            ((q[1] == o->y0 || (periodic && q[1] == o->y1)) && !infl__pc_val(ctx, &vx, q[0])) ||
                            ((q[1] == o->y1 || (periodic && q[1] == o->y0)) && !infl__pc_val(ctx, &vxt, q[0]))) {
                            infl__free(ctx, rxy);
                            goto nomem;
                        }
                        p = infl__pc_point(&b, q[0], q[1]);
                        if (p < 0) { infl__free(ctx, rxy); goto nomem; }
                        if (j == 0) p0 = p;
                        if (prev >= 0 && !infl__pc_seg(&b, prev, p, k)) { infl__free(ctx, rxy); goto nomem; }
                        prev = p;
                    }
                    if (closed && rn > 2 && !infl__pc_seg(&b, prev, p0, k)) { infl__free(ctx, rxy); goto nomem; }
                }
                infl__free(ctx, rxy);
            }
        }
    }
    /* holes: closed polygons strictly inside the cell */
    for (k = 0; k < o->num_holes; k++) {
        const infl__polyline *l = o->holes + k;
        int32_t rn, j, p0 = -1, prev = -1;
        double *rxy = NULL;
        if (l->num_points < 3 || !l->xy)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: hole %d has fewer than 3 points", (int)k);
        for (j = 0; j < l->num_points; j++) {
            double x = l->xy[2 * j], y = l->xy[2 * j + 1];
            if (!(x > o->x0 && x < o->x1 && y > o->y0 && y < o->y1)) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: hole %d point %d (%g, %g) is not inside the cell",
                                 (int)k, (int)j, x, y);
                goto done;
            }
        }
        st = infl__polyline_resample(ctx, l->num_points, l->xy, 1, he, 1e-9, &rn, &rxy);
        if (st) goto done;
        for (j = 0; j < rn; j++) {
            int32_t p = infl__pc_point(&b, rxy[2 * j], rxy[2 * j + 1]);
            if (p < 0) { infl__free(ctx, rxy); goto nomem; }
            if (j == 0) p0 = p;
            if (prev >= 0 && !infl__pc_seg(&b, prev, p, o->num_fuse + k)) { infl__free(ctx, rxy); goto nomem; }
            prev = p;
        }
        if (!infl__pc_seg(&b, prev, p0, o->num_fuse + k)) { infl__free(ctx, rxy); goto nomem; }
        infl__free(ctx, rxy);
    }
    /* side layouts: the union of special values, gaps split evenly (<= he) */
    {
        infl__pc_vals *S[4] = {&vy, &vx, &vyr, &vxt};
        int q;
        for (q = 0; q < 4; q++) {
            infl__pc_vals *s = S[q], full = {0};
            size_t u = 0;
            qsort(s->v, s->n, sizeof(double), infl__pc_cmp_double);
            for (i = 0; i < s->n; i++)
                if (u == 0 || s->v[i] - s->v[u - 1] > tol) s->v[u++] = s->v[i];
                else if (i == s->n - 1) s->v[u - 1] = s->v[i]; /* keep the exact end */
            s->n = u;
            for (i = 0; i + 1 < s->n; i++) {
                double a = s->v[i], z = s->v[i + 1];
                int32_t pcs = (int32_t)ceil((z - a) / he - 1e-9), j;
                if (pcs < 1) pcs = 1;
                for (j = 0; j < pcs; j++)
                    if (!infl__pc_val(ctx, &full, j == 0 ? a : a + (z - a) * j / pcs)) { infl__free(ctx, full.v); goto nomem; }
            }
            if (!infl__pc_val(ctx, &full, s->v[s->n - 1])) { infl__free(ctx, full.v); goto nomem; }
            infl__free(ctx, s->v);
            *s = full;
        }
    }
    /* periodic: the sets of opposite sides hold the same values (identical layouts) */
    if (periodic && (vy.n != vyr.n || vx.n != vxt.n)) {
        st = infl__error(ctx, INFL_ERR_INTERNAL, "cell mesh: opposite side layouts differ");
        goto done;
    }
    left = INFL__NEW(ctx, int32_t, vy.n);
    right = INFL__NEW(ctx, int32_t, vyr.n);
    bottom = INFL__NEW(ctx, int32_t, vx.n);
    top = INFL__NEW(ctx, int32_t, vxt.n);
    if (!left || !right || !bottom || !top) goto nomem;
    for (i = 0; i < vy.n; i++)
        if ((left[i] = infl__pc_point(&b, o->x0, vy.v[i])) < 0) goto nomem;
    for (i = 0; i < vyr.n; i++)
        if ((right[i] = infl__pc_point(&b, o->x1, vyr.v[i])) < 0) goto nomem;
    bottom[0] = left[0];
    top[0] = left[vy.n - 1];
    bottom[vx.n - 1] = right[0];
    top[vxt.n - 1] = right[vyr.n - 1];
    for (i = 1; i + 1 < vx.n; i++)
        if ((bottom[i] = infl__pc_point(&b, vx.v[i], o->y0)) < 0) goto nomem;
    for (i = 1; i + 1 < vxt.n; i++)
        if ((top[i] = infl__pc_point(&b, vxt.v[i], o->y1)) < 0) goto nomem;
    for (i = 0; i + 1 < vy.n; i++)
        if (!infl__pc_seg(&b, left[i], left[i + 1], side_base + 0)) goto nomem;
    for (i = 0; i + 1 < vyr.n; i++)
        if (!infl__pc_seg(&b, right[i], right[i + 1], side_base + 1)) goto nomem;
    for (i = 0; i + 1 < vx.n; i++)
        if (!infl__pc_seg(&b, bottom[i], bottom[i + 1], side_base + 2)) goto nomem;
    for (i = 0; i + 1 < vxt.n; i++)
        if (!infl__pc_seg(&b, top[i], top[i + 1], side_base + 3)) goto nomem;
    /* triangulate */
    pv = INFL__NEW(ctx, int32_t, b.np ? b.np : 1);
    if (!pv) goto nomem;
    memset(&in, 0, sizeof in);
    in.num_points = b.np;
    in.points = b.pts;
    in.num_segments = b.ns;
    in.segments = b.segs;
    in.segment_ids = b.ids;
    ins.o = o;
    in.inside = infl__pc_inside_fn;
    in.inside_user = &ins;
    in.merge_tol = tol;
    in.point_vertex = pv;
    c.periodic = periodic;
    c.cell[0] = o->x0; c.cell[1] = o->y0; c.cell[2] = o->x1; c.cell[3] = o->y1;
    st = infl__cdt_build(ctx, &in, &c);
    if (st) goto done;
    for (k = 0; k < c.nseg; k++) {
        int32_t id = c.seg[3 * k + 2];
        c.seg_side[k] = id >= side_base ? id - side_base : -1;
    }
    for (i = 0; periodic && i < vy.n; i++) {
        int32_t l = pv[left[i]], r = pv[right[i]];
        c.vpx[l] = r;
        c.vpx[r] = l;
    }
    for (i = 0; periodic && i < vx.n; i++) {
        int32_t l = pv[bottom[i]], r = pv[top[i]];
        c.vpy[l] = r;
        c.vpy[r] = l;
    }
    infl__refine_defaults(&ro);
    ro.min_angle_deg = o->min_angle_deg;
    ro.max_edge = he;
    ro.max_steiner = o->max_steiner > 0 ? o->max_steiner : 20000000;
    st = infl__cdt_refine(&c, &ro);
    if (st) goto done;
    fl.nfuse = o->num_fuse;
    fl.nholes = o->num_holes;
    st = infl__cdt_extract(&c, infl__pc_flags_of, &fl, out);
    /* identification by exact coordinates (also verifies identical layouts) */
    if (!st && periodic) st = infl__mesh2d_periodic_map(ctx, out, o->x0, o->y0, o->x1, o->y1);
done:
    infl__cdt_free(&c);
    infl__free(ctx, b.pts); infl__free(ctx, b.segs); infl__free(ctx, b.ids);
    infl__free(ctx, vx.v); infl__free(ctx, vy.v); infl__free(ctx, vxt.v); infl__free(ctx, vyr.v);
    infl__free(ctx, left); infl__free(ctx, right); infl__free(ctx, bottom); infl__free(ctx, top); infl__free(ctx, pv);
    infl__polyline_set_free(ctx, &pieces);
    if (st) infl__mesh2d_free(ctx, out);
    return st;
nomem:
    st = infl__no_memory(ctx, "cell mesh");
    goto done;
}

/* ---- exact welding, mirror, supercell */
typedef struct infl__pc_key { double x, y; int32_t i; } infl__pc_key;
static int infl__pc_cmp_key(const void *a, const void *b) {
    const infl__pc_key *p = (const infl__pc_key *)a, *q = (const infl__pc_key *)b;
    if (p->x != q->x) return p->x < q->x ? -1 : 1;
    if (p->y != q->y) return p->y < q->y ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* Merge vertices with identical coordinates; triangles renumbered; per-vertex data
   taken from the first copy (flags OR-ed). */
static infl_status infl__pc_weld(infl_ctx *ctx, infl__mesh2d *m) {
    int32_t n = m->num_vertices, i, u = 0;
    infl__pc_key *k = INFL__NEW(ctx, infl__pc_key, n ? n : 1);
    int32_t *map = INFL__NEW(ctx, int32_t, n ? n : 1);
    double *xy = INFL__NEW(ctx, double, 2 * (size_t)(n ? n : 1));
    uint8_t *fl = INFL__NEW(ctx, uint8_t, n ? n : 1);
    int32_t *vc = INFL__NEW(ctx, int32_t, n ? n : 1);
    if (!k || !map || !xy || !fl || !vc) {
        infl__free(ctx, k); infl__free(ctx, map); infl__free(ctx, xy); infl__free(ctx, fl); infl__free(ctx, vc);
        return infl__no_memory(ctx, "weld");
    }
    for (i = 0; i < n; i++) { k[i].x = m->xy[2 * i]; k[i].y = m->xy[2 * i + 1]; k[i].i = i; }
    qsort(k, (size_t)n, sizeof *k, infl__pc_cmp_key);
    /* keep the original order of first appearances: assign by smallest index */
    for (i = 0; i < n; i++) map[i] = -1;
    {
        int32_t j = 0;
        while (j < n) {
            int32_t e = j, first = k[j].i;
            while (e < n && k[e].x == k[j].x && k[e].y == k[j].y) { if (k[e].i < first) first = k[e].i; e++; }
            for (i = j; i < e; i++) map[k[i].i] = first;
            j = e;
        }
    }
    {
        int32_t *nid = INFL__NEW(ctx, int32_t, n ? n : 1);
        if (!nid) { infl__free(ctx, k); infl__free(ctx, map); infl__free(ctx, xy); infl__free(ctx, fl); infl__free(ctx, vc); return infl__no_memory(ctx, "weld"); }
        for (i = 0; i < n; i++) nid[i] = -1;
        for (i = 0; i < n; i++)
            if (map[i] == i) {
                nid[i] = u;
                xy[2 * u] = m->xy[2 * i];
                xy[2 * u + 1] = m->xy[2 * i + 1];
                fl[u] = 0;
                vc[u] = m->vcurve ? m->vcurve[i] : -1;
                u++;
            }
        for (i = 0; i < n; i++) {
            map[i] = nid[map[i]];
            if (m->vflags) fl[map[i]] |= m->vflags[i];
        }
        infl__free(ctx, nid);
    }
    for (i = 0; i < 3 * m->num_triangles; i++) m->tri[i] = map[m->tri[i]];
    for (i = 0; i < 2 * m->num_edges; i++) m->edges[i] = map[m->edges[i]];
    infl__free(ctx, m->xy); infl__free(ctx, m->vflags); infl__free(ctx, m->vcurve); infl__free(ctx, m->periodic);
    m->periodic = NULL;
    m->xy = xy;
    m->vflags = fl;
    m->vcurve = vc;
    m->num_vertices = u;
    infl__free(ctx, k);
    infl__free(ctx, map);
    return INFL_OK;
}

/* copies of m transformed by x' = sx*x + tx, y' = sy*y + ty, concatenated */
static infl_status infl__pc_concat(infl_ctx *ctx, const infl__mesh2d *m, int copies, const double *tf, infl__mesh2d *out) {
    int32_t nv = m->num_vertices, nt = m->num_triangles, ne = m->num_edges, i;
    int q;
    memset(out, 0, sizeof *out);
    if ((int64_t)nv * copies > INT32_MAX / 2 || (int64_t)nt * copies > INT32_MAX / 4)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mirror: mesh too large");
    out->xy = INFL__NEW(ctx, double, 2 * (size_t)nv * copies + 2);
    out->tri = INFL__NEW(ctx, int32_t, 3 * (size_t)nt * copies + 3);
    out->vflags = INFL__NEW(ctx, uint8_t, (size_t)nv * copies + 1);
    out->vcurve = INFL__NEW(ctx, int32_t, (size_t)nv * copies + 1);
    out->edges = INFL__NEW(ctx, int32_t, 2 * (size_t)ne * copies + 2);
    out->edge_curve = INFL__NEW(ctx, int32_t, (size_t)ne * copies + 1);
    if (!out->xy || !out->tri || !out->vflags || !out->vcurve || !out->edges || !out->edge_curve) {
        infl__mesh2d_free(ctx, out);
        return infl__no_memory(ctx, "mirror");
    }
    for (q = 0; q < copies; q++) {
        const double *T = tf + 4 * q;
        int flip = (T[0] < 0) != (T[2] < 0);
        for (i = 0; i < nv; i++) {
            int32_t j = q * nv + i;
            out->xy[2 * j] = T[0] * m->xy[2 * i] + T[1];
            out->xy[2 * j + 1] = T[2] * m->xy[2 * i + 1] + T[3];
            out->vflags[j] = m->vflags ? m->vflags[i] : 0;
            out->vcurve[j] = m->vcurve ? m->vcurve[i] : -1;
        }
        for (i = 0; i < nt; i++) {
            int32_t *d = out->tri + 3 * ((size_t)q * nt + i);
            const int32_t *s = m->tri + 3 * i;
            d[0] = s[0] + q * nv;
            d[1] = (flip ? s[2] : s[1]) + q * nv;
            d[2] = (flip ? s[1] : s[2]) + q * nv;
        }
        for (i = 0; i < ne; i++) {
            out->edges[2 * ((size_t)q * ne + i)] = m->edges[2 * i] + q * nv;
            out->edges[2 * ((size_t)q * ne + i) + 1] = m->edges[2 * i + 1] + q * nv;
            out->edge_curve[(size_t)q * ne + i] = m->edge_curve[i];
        }
    }
    out->num_vertices = nv * copies;
    out->num_triangles = nt * copies;
    out->num_edges = ne * copies;
    return infl__pc_weld(ctx, out);
}

infl_status infl__mesh2d_mirror(infl_ctx *ctx, const infl__mesh2d *m, int axis, double c, infl__mesh2d *out) {
    double tf[8] = {1, 0, 1, 0, 1, 0, 1, 0};
    if (axis == 0) { tf[4] = -1; tf[5] = 2 * c; }
    else { tf[6] = -1; tf[7] = 2 * c; }
    return infl__pc_concat(ctx, m, 2, tf, out);
}

infl_status infl__mesh2d_supercell(infl_ctx *ctx, const infl__mesh2d *m, double x0, double y0, double x1, double y1,
                                   infl__mesh2d *out) {
    double w = x1 - x0, h = y1 - y0;
    double tf[16] = {1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0};
    infl_status st;
    tf[5] = w;
    tf[11] = h;
    tf[13] = w;
    tf[15] = h;
    st = infl__pc_concat(ctx, m, 4, tf, out);
    if (!st) st = infl__mesh2d_periodic_map(ctx, out, x0, y0, x0 + 2 * w, y0 + 2 * h);
    return st;
}

infl_status infl__mesh2d_periodic_map(infl_ctx *ctx, infl__mesh2d *m, double x0, double y0, double x1, double y1) {
    int32_t n = m->num_vertices, i, *rep = INFL__NEW(ctx, int32_t, n ? n : 1);
    infl__pc_key *k = INFL__NEW(ctx, infl__pc_key, 2 * (size_t)(n ? n : 1));
    int32_t nk = 0, j;
    if (!rep || !k) { infl__free(ctx, rep); infl__free(ctx, k); return infl__no_memory(ctx, "periodic map"); }
    for (i = 0; i < n; i++) rep[i] = i;
    /* keys: side vertices translated onto the left / bottom side */
    for (i = 0; i < n; i++) {
        double x = m->xy[2 * i], y = m->xy[2 * i + 1];
        if (x == x0 || x == x1) { k[nk].x = -1e300; k[nk].y = y; k[nk].i = i; nk++; }
        if (y == y0 || y == y1) { k[nk].x = -2e300; k[nk].y = x; k[nk].i = i; nk++; }
    }
    qsort(k, (size_t)nk, sizeof *k, infl__pc_cmp_key);
    /* union over equal keys (two members per key unless a layout differs) */
    for (i = 0; i < nk; i = j) {
        int32_t cnt = 0;
        for (j = i; j < nk && k[j].x == k[i].x && k[j].y == k[i].y; j++) cnt++;
        if (cnt != 2) {
            infl__free(ctx, rep);
            infl__free(ctx, k);
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "periodic map: the side vertex at %s = %g has no partner",
                               k[i].x == -1e300 ? "y" : "x", k[i].y);
        }
        {
            int32_t a = k[i].i, b = k[i + 1].i;
            while (rep[a] != a) a = rep[a];
            while (rep[b] != b) b = rep[b];
            if (a != b) { if (a < b) rep[b] = a; else rep[a] = b; }
        }
    }
    for (i = 0; i < n; i++) {
        int32_t a = i;
        while (rep[a] != a) a = rep[a];
        rep[i] = a;
    }
    infl__free(ctx, k);
    infl__free(ctx, m->periodic);
    m->periodic = rep;
    return INFL_OK;
}
