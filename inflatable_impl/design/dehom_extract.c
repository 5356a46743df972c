/* design — dehomogenization (paper §8.2): stripe texture coordinates into the
   family's mirrored cell, per-triangle clipping of the cell's curves, merging of the
   pieces into the fusing-curve network, the sheet outline and holes. */
#include "design.h"
#include "../geom/geom.h"
#include "../patterns/patterns.h"
#include <math.h>
#include <string.h>

void infl_dehom_defaults(infl_dehom_opts *opts) {
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    opts->cell_size_mm = 0;
    opts->merge_tolerance = 0.04;
    opts->segment_fraction = 1.0 / 25.0;
    opts->min_length_fraction = 0.1;
    infl_stripe_defaults(&opts->stripes);
    opts->curve_spacing_fraction = 0.1;
}

/* ---- growable piece store */
typedef struct infl__dehom_pieces {
    infl_ctx *ctx;
    double *xy;
    size_t num_points, cap_points;
    int32_t *start;             /* num + 1 */
    int32_t *kind;
    size_t num, cap;
} infl__dehom_pieces;

static int infl__dehom_add_piece(infl__dehom_pieces *p, const double *xy, int32_t n, int32_t kind) {
    if (!infl__grow(p->ctx, (void **)&p->xy, 2 * sizeof(double), &p->cap_points, p->num_points + (size_t)n)) return 0;
    if (!infl__grow(p->ctx, (void **)&p->kind, sizeof(int32_t), &p->cap, p->num + 2)) return 0;
    {
        size_t cap2 = p->cap; /* start needs num + 2 entries; grow alongside kind */
        if (!p->start) {
            p->start = INFL__NEW(p->ctx, int32_t, cap2 + 1);
            if (!p->start) return 0;
            p->start[0] = 0;
        } else {
            int32_t *ns = (int32_t *)infl__realloc(p->ctx, p->start, sizeof(int32_t) * (cap2 + 1));
            if (!ns) return 0;
            p->start = ns;
        }
    }
    memcpy(p->xy + 2 * p->num_points, xy, sizeof(double) * 2 * (size_t)n);
    p->num_points += (size_t)n;
    p->kind[p->num] = kind;
    p->num++;
    p->start[p->num] = (int32_t)p->num_points;
    return 1;
}

static void infl__dehom_pieces_free(infl__dehom_pieces *p) {
    infl__free(p->ctx, p->xy);
    infl__free(p->ctx, p->start);
    infl__free(p->ctx, p->kind);
    memset(p, 0, sizeof *p);
}

/* ---- curve set builder */
static infl_status infl__dehom_add_curve(infl_ctx *ctx, infl_curve_set *cs, size_t *cap, int32_t kind, int closed,
                                         const double *xy, int32_t n) {
    infl_curve *c;
    if (!infl__grow(ctx, (void **)&cs->curves, sizeof(infl_curve), cap, (size_t)cs->num_curves + 1))
        return infl__no_memory(ctx, "dehomogenization curves");
    c = &cs->curves[cs->num_curves];
    memset(c, 0, sizeof *c);
    c->points = INFL__NEW(ctx, double, 2 * (size_t)n);
    if (!c->points) return infl__no_memory(ctx, "dehomogenization curves");
    memcpy(c->points, xy, sizeof(double) * 2 * (size_t)n);
    c->kind = kind;
    c->closed = closed;
    c->num_points = n;
    cs->num_curves++;
    return INFL_OK;
}

/* ---- merging end points (grid hash, greedy clustering) and chaining */
typedef struct infl__dehom_net {
    int32_t num_nodes;
    double *node_xy;
    int32_t *end_node;          /* 2 per piece */
    int32_t *inc_offsets;       /* nodes + 1 */
    int32_t *inc;               /* piece end ids (2 * piece + end) */
} infl__dehom_net;

static infl_status infl__dehom_network(infl_ctx *ctx, const infl__dehom_pieces *p, int32_t kind, double tol,
                                       infl__dehom_net *net) {
    size_t nends = 2 * p->num, k, hash_size = 1;
    int32_t *head, *next, *cnt, *fill, *node_cnt;
    double *sum;
    memset(net, 0, sizeof *net);
    while (hash_size < 2 * nends + 16) hash_size *= 2;
    head = INFL__NEW(ctx, int32_t, hash_size);
    next = INFL__NEW(ctx, int32_t, nends + 1);
    net->end_node = INFL__NEW(ctx, int32_t, nends + 1);
    net->node_xy = INFL__NEW(ctx, double, 2 * nends + 2);
    sum = INFL__NEW(ctx, double, 2 * nends + 2);
    node_cnt = INFL__NEW(ctx, int32_t, nends + 1);
    if (!head || !next || !net->end_node || !net->node_xy || !sum || !node_cnt) {
        infl__free(ctx, head); infl__free(ctx, next); infl__free(ctx, sum); infl__free(ctx, node_cnt);
        return infl__no_memory(ctx, "dehomogenization network");
    }
    for (k = 0; k < hash_size; k++) head[k] = -1;
    for (k = 0; k < nends; k++) {
        size_t piece = k / 2;
        const double *pt;
        int64_t gx, gy, dx, dy;
        int32_t found = -1;
        net->end_node[k] = -1;
        if (p->kind[piece] != kind) continue;
        pt = p->xy + 2 * (size_t)(k % 2 ? p->start[piece + 1] - 1 : p->start[piece]);
        gx = (int64_t)floor(pt[0] / tol);
        gy = (int64_t)floor(pt[1] / tol);
        for (dx = -1; dx <= 1 && found < 0; dx++)
            for (dy = -1; dy <= 1 && found < 0; dy++) {
                uint64_t h = ((uint64_t)(gx + dx) * 73856093u) ^ ((uint64_t)(gy + dy) * 19349663u);
                int32_t e = head[h & (hash_size - 1)];
                for (; e >= 0; e = next[e]) {
                    const double *q = net->node_xy + 2 * (size_t)e;
                    if ((q[0] - pt[0]) * (q[0] - pt[0]) + (q[1] - pt[1]) * (q[1] - pt[1]) <= tol * tol) {
                        found = e;
                        break;
                    }
                }
            }
        if (found < 0) {
            uint64_t h = ((uint64_t)gx * 73856093u) ^ ((uint64_t)gy * 19349663u);
            found = net->num_nodes++;
            net->node_xy[2 * (size_t)found] = pt[0];
            net->node_xy[2 * (size_t)found + 1] = pt[1];
            next[found] = head[h & (hash_size - 1)];
            head[h & (hash_size - 1)] = found;
        }
        net->end_node[k] = found;
        sum[2 * (size_t)found] += pt[0];
        sum[2 * (size_t)found + 1] += pt[1];
        node_cnt[found]++;
    }
    for (k = 0; k < (size_t)net->num_nodes; k++) {
        net->node_xy[2 * k] = sum[2 * k] / node_cnt[k];
        net->node_xy[2 * k + 1] = sum[2 * k + 1] / node_cnt[k];
    }
    infl__free(ctx, head);
    infl__free(ctx, next);
    infl__free(ctx, sum);
    cnt = node_cnt; /* reuse as degree */
    net->inc_offsets = INFL__NEW(ctx, int32_t, (size_t)net->num_nodes + 1);
    net->inc = INFL__NEW(ctx, int32_t, nends + 1);
    fill = INFL__NEW(ctx, int32_t, (size_t)net->num_nodes + 1);
    if (!net->inc_offsets || !net->inc || !fill) {
        infl__free(ctx, cnt);
        infl__free(ctx, fill);
        return infl__no_memory(ctx, "dehomogenization network");
    }
    for (k = 0; k < (size_t)net->num_nodes; k++) net->inc_offsets[k + 1] = net->inc_offsets[k] + cnt[k];
    for (k = 0; k < nends; k++)
        if (net->end_node[k] >= 0) {
            int32_t nd = net->end_node[k];
            net->inc[net->inc_offsets[nd] + fill[nd]++] = (int32_t)k;
        }
    infl__free(ctx, cnt);
    infl__free(ctx, fill);
    return INFL_OK;
}

static void infl__dehom_net_free(infl_ctx *ctx, infl__dehom_net *net) {
    infl__free(ctx, net->node_xy);
    infl__free(ctx, net->end_node);
    infl__free(ctx, net->inc_offsets);
    infl__free(ctx, net->inc);
    memset(net, 0, sizeof *net);
}

/* Append a piece's interior points (endpoints replaced by node positions) in the
   direction leaving `from_end`. */
static int infl__dehom_append(infl_ctx *ctx, double **buf, size_t *cap, size_t *n, const double *xy) {
    if (*n > 0) {
        const double *last = *buf + 2 * (*n - 1);
        if (last[0] == xy[0] && last[1] == xy[1]) return 1;
    }
    if (!infl__grow(ctx, (void **)buf, 2 * sizeof(double), cap, *n + 1)) return 0;
    (*buf)[2 * *n] = xy[0];
    (*buf)[2 * *n + 1] = xy[1];
    (*n)++;
    return 1;
}

/* Uniform arc-length resampling of a polyline at about `spacing` (ends kept; a closed
   curve keeps its first point). Writes into out (capacity: see the caller); returns
   the point count. */
static int32_t infl__dehom_resample(const double *xy, int32_t n, int closed, double spacing, double *out,
                                    int32_t cap) {
    double length = 0, step, next, walked = 0;
    int32_t i, m = 0, segments, count;
    for (i = 0; i + 1 < n + (closed ? 1 : 0); i++) {
        const double *a = xy + 2 * (size_t)i, *b = xy + 2 * (size_t)((i + 1) % n);
        length += hypot(b[0] - a[0], b[1] - a[1]);
    }
    segments = (int32_t)ceil(length / spacing);
    if (segments < (closed ? 3 : 1)) segments = closed ? 3 : 1;
    if (segments > cap - 1) segments = cap - 1;
    step = length / segments;
    count = closed ? segments : segments + 1;
    out[m * 2] = xy[0];
    out[m * 2 + 1] = xy[1];
    m++;
    next = step;
    for (i = 0; i + 1 < n + (closed ? 1 : 0) && m < count; i++) {
        const double *a = xy + 2 * (size_t)i, *b = xy + 2 * (size_t)((i + 1) % n);
        double len = hypot(b[0] - a[0], b[1] - a[1]);
        while (len > 0 && next <= walked + len + 1e-12 * length && m < count) {
            double t = (next - walked) / len;
            if (t > 1) t = 1;
            out[2 * m] = a[0] + t * (b[0] - a[0]);
            out[2 * m + 1] = a[1] + t * (b[1] - a[1]);
            m++;
            next += step;
        }
        walked += len;
    }
    if (!closed) { /* the last point exactly at the end */
        out[2 * (count - 1)] = xy[2 * (size_t)(n - 1)];
        out[2 * (count - 1) + 1] = xy[2 * (size_t)(n - 1) + 1];
        m = count;
    }
    return m;
}

static infl_status infl__dehom_chains(infl_ctx *ctx, const infl__dehom_pieces *p, int32_t kind, double tol,
                                      double min_open_length, double spacing, infl_curve_set *cs, size_t *cap, int32_t *num_closed,
                                      int32_t *num_open, int32_t *num_short) {
    infl__dehom_net net;
    uint8_t *used;
    double *buf = NULL;
    size_t bcap = 0;
    infl_status st = infl__dehom_network(ctx, p, kind, tol, &net);
    int pass;
    if (st != INFL_OK) return st;
    used = INFL__NEW(ctx, uint8_t, p->num + 1);
    if (!used) {
        infl__dehom_net_free(ctx, &net);
        return infl__no_memory(ctx, "dehomogenization chains");
    }
    /* pass 0: chains from nodes of degree != 2; pass 1: the remaining cycles */
    for (pass = 0; pass < 2 && st == INFL_OK; pass++) {
        int32_t nd;
        for (nd = 0; nd < net.num_nodes && st == INFL_OK; nd++) {
            int32_t deg = net.inc_offsets[nd + 1] - net.inc_offsets[nd], j;
            if (pass == 0 && deg == 2) continue;
            for (j = net.inc_offsets[nd]; j < net.inc_offsets[nd + 1] && st == INFL_OK; j++) {
                int32_t end = net.inc[j], node = nd, closed = 0;
                size_t n = 0;
                double length = 0;
                if (used[end / 2]) continue;
                for (;;) {
                    int32_t piece = end / 2, a = p->start[piece], b = p->start[piece + 1], q, far, fnode, k2;
                    used[piece] = 1;
                    if (!infl__dehom_append(ctx, &buf, &bcap, &n, net.node_xy + 2 * (size_t)node)) { st = INFL_ERR_NO_MEMORY; break; }
                    if (end % 2 == 0)
                        for (q = a + 1; q < b - 1; q++) {
                            if (!infl__dehom_append(ctx, &buf, &bcap, &n, p->xy + 2 * (size_t)q)) { st = INFL_ERR_NO_MEMORY; break; }
                        }
                    else
                        for (q = b - 2; q > a; q--) {
                            if (!infl__dehom_append(ctx, &buf, &bcap, &n, p->xy + 2 * (size_t)q)) { st = INFL_ERR_NO_MEMORY; break; }
                        }
                    far = end ^ 1;
                    fnode = net.end_node[far];
                    node = fnode;
                    if (fnode == nd && (pass == 1 || deg == 2)) {
                        closed = 1;
                        break;
                    }
                    if (net.inc_offsets[fnode + 1] - net.inc_offsets[fnode] != 2) break;
                    /* continue with the other piece at a degree-2 node */
                    k2 = net.inc[net.inc_offsets[fnode]] == far ? net.inc[net.inc_offsets[fnode] + 1] : net.inc[net.inc_offsets[fnode]];
                    if (used[k2 / 2]) break;
                    end = k2;
                }
                if (st != INFL_OK) break;
                if (!closed && !infl__dehom_append(ctx, &buf, &bcap, &n, net.node_xy + 2 * (size_t)node)) { st = INFL_ERR_NO_MEMORY; break; }
                if (closed && n >= 2 && buf[0] == buf[2 * (n - 1)] && buf[1] == buf[2 * (n - 1) + 1]) n--;
                {
                    size_t i;
                    for (i = 1; i < n; i++) length += hypot(buf[2 * i] - buf[2 * i - 2], buf[2 * i + 1] - buf[2 * i - 1]);
                }
                if (closed ? n < 3 : n < 2) continue;
                if (kind == INFL_CURVE_HOLE && !closed) { (*num_open)++; continue; }
                if (!closed && length < min_open_length) { (*num_short)++; continue; }
                if (spacing > 0) {
                    int32_t rcap = (int32_t)(length / spacing) + 8, rn;
                    double *rs = INFL__NEW(ctx, double, 2 * (size_t)rcap);
                    if (!rs) { st = infl__no_memory(ctx, "dehomogenization"); break; }
                    rn = infl__dehom_resample(buf, (int32_t)n, closed, spacing, rs, rcap);
                    st = infl__dehom_add_curve(ctx, cs, cap, kind == INFL_CURVE_HOLE ? INFL_CURVE_HOLE : INFL_CURVE_FUSE,
                                               closed, rs, rn);
                    infl__free(ctx, rs);
                } else
                    st = infl__dehom_add_curve(ctx, cs, cap, kind == INFL_CURVE_HOLE ? INFL_CURVE_HOLE : INFL_CURVE_FUSE,
                                               closed, buf, (int32_t)n);
                if (closed) (*num_closed)++;
            }
        }
    }
    if (st == INFL_ERR_NO_MEMORY) st = infl__no_memory(ctx, "dehomogenization chains");
    infl__free(ctx, buf);
    infl__free(ctx, used);
    infl__dehom_net_free(ctx, &net);
    return st;
}

/* Boundary loops of the flat mesh: the outer one (largest area) as the outline, CCW. */
static infl_status infl__dehom_boundary(infl_ctx *ctx, const infl_mesh *flat, infl_curve_set *cs, size_t *cap) {
    infl__mesh_topology topo;
    infl_status st = infl__mesh_topology_build(ctx, flat, &topo);
    int32_t l, outer = -1;
    double best = -1;
    double *buf = NULL;
    if (st != INFL_OK) return st;
    if (topo.num_boundary_loops < 1) {
        infl__mesh_topology_free(ctx, &topo);
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "dehomogenization: the flat sheet has no boundary");
    }
    buf = INFL__NEW(ctx, double, 2 * (size_t)topo.num_boundary_edges + 2);
    if (!buf) st = infl__no_memory(ctx, "outline");
    for (l = 0; l < topo.num_boundary_loops && st == INFL_OK; l++) {
        int32_t a = topo.loop_offsets[l], b = topo.loop_offsets[l + 1], k;
        double area;
        for (k = a; k < b; k++) {
            int32_t v = flat->triangles[topo.loop_halfedges[k]];
            buf[2 * (k - a)] = flat->vertices[3 * (size_t)v];
            buf[2 * (k - a) + 1] = flat->vertices[3 * (size_t)v + 1];
        }
        area = fabs(infl__polygon_signed_area(b - a, buf));
        if (area > best) { best = area; outer = l; }
    }
    for (l = 0; l < topo.num_boundary_loops && st == INFL_OK; l++) {
        int32_t a = topo.loop_offsets[l], b = topo.loop_offsets[l + 1], k, n = b - a;
        for (k = a; k < b; k++) {
            int32_t v = flat->triangles[topo.loop_halfedges[k]];
            buf[2 * (k - a)] = flat->vertices[3 * (size_t)v];
            buf[2 * (k - a) + 1] = flat->vertices[3 * (size_t)v + 1];
        }
        if (l == outer && infl__polygon_signed_area(n, buf) < 0)
            for (k = 0; k < n / 2; k++) {
                double tx = buf[2 * k], ty = buf[2 * k + 1];
                buf[2 * k] = buf[2 * (n - 1 - k)]; buf[2 * k + 1] = buf[2 * (n - 1 - k) + 1];
                buf[2 * (n - 1 - k)] = tx; buf[2 * (n - 1 - k) + 1] = ty;
            }
        st = infl__dehom_add_curve(ctx, cs, cap, l == outer ? INFL_CURVE_OUTLINE : INFL_CURVE_HOLE, 1, buf, n);
    }
    infl__free(ctx, buf);
    infl__mesh_topology_free(ctx, &topo);
    return st;
}

infl_status infl_dehomogenize(infl_ctx *ctx, const infl_mesh *flat, const double *vertex_params,
                              const double *vertex_frame_angle, const infl_pattern_family *family,
                              const infl_dehom_opts *opts, infl_curve_set *out, infl_dehom_info *info) {
    infl_dehom_opts defaults;
    infl_dehom_info inf;
    infl_stripe_result su, sv;
    infl_stripe_opts so;
    infl__dehom_pieces pieces;
    infl_curve_set cs;
    size_t cap = 0;
    double h, ah, t0 = infl__seconds(), tol;
    int32_t t, np;
    infl_status st;
    if (!ctx || !flat || !vertex_params || !vertex_frame_angle || !family || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    memset(&inf, 0, sizeof inf);
    memset(&su, 0, sizeof su);
    memset(&sv, 0, sizeof sv);
    memset(&cs, 0, sizeof cs);
    memset(&pieces, 0, sizeof pieces);
    pieces.ctx = ctx;
    if (!opts) {
        infl_dehom_defaults(&defaults);
        opts = &defaults;
    }
    h = opts->cell_size_mm;
    if (!(h > 0)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "dehomogenization: the cell size must be positive");
    ah = h * family->aspect;
    tol = opts->merge_tolerance * h;
    np = family->num_params;
    /* texture coordinates: pattern axis 1 along the frame, axis 2 across (periods 2h, 2ah) */
    so = opts->stripes;
    so.field_kind = INFL_FIELD_VERTEX_ANGLE;
    so.rotate = 0;
    st = infl_stripes(ctx, flat, vertex_frame_angle, 1.0 / (2 * h), &so, &su);
    if (st == INFL_OK) {
        so.rotate = 0.5 * 3.14159265358979323846;
        st = infl_stripes(ctx, flat, vertex_frame_angle, 1.0 / (2 * ah), &so, &sv);
    }
    if (st != INFL_OK) goto done;
    inf.seconds_stripes = infl__seconds() - t0;
    st = infl__progress(ctx, "stripes", 1.0);
    if (st != INFL_OK) goto done;

    for (t = 0; t < flat->num_triangles && st == INFL_OK; t++) {
        double tex[6], pos[6], params[INFL_PATTERN_MAX_PARAMS] = {0, 0, 0}, xmin, xmax, ymin, ymax, det;
        infl_curve_set cell;
        int k, c;
        int64_t i0, i1, j0, j1, i, j;
        if (su.triangle_branch[t] || sv.triangle_branch[t] || su.triangle_zero[t] || sv.triangle_zero[t]) {
            inf.triangles_skipped++;
            continue;
        }
        for (k = 0; k < 3; k++) {
            int32_t v = flat->triangles[3 * t + k];
            tex[2 * k] = su.corner_coords[3 * t + k] * h / 3.14159265358979323846;
            tex[2 * k + 1] = sv.corner_coords[3 * t + k] * ah / 3.14159265358979323846;
            pos[2 * k] = flat->vertices[3 * (size_t)v];
            pos[2 * k + 1] = flat->vertices[3 * (size_t)v + 1];
            for (c = 0; c < np; c++) params[c] += vertex_params[(size_t)v * np + c] / 3.0;
        }
        for (c = 0; c < np; c++) {
            if (params[c] < family->lower[c]) params[c] = family->lower[c];
            if (params[c] > family->upper[c]) params[c] = family->upper[c];
        }
        det = (tex[2] - tex[0]) * (tex[5] - tex[1]) - (tex[4] - tex[0]) * (tex[3] - tex[1]);
        if (!(fabs(det) > 1e-12 * h * h)) {
            inf.triangles_skipped++;
            continue;
        }
        if (det < 0) { /* clip polygons are counter-clockwise */
            double tx = tex[2], ty = tex[3], px = pos[2], py = pos[3];
            tex[2] = tex[4]; tex[3] = tex[5]; tex[4] = tx; tex[5] = ty;
            pos[2] = pos[4]; pos[3] = pos[5]; pos[4] = px; pos[5] = py;
            det = -det;
        }
        inf.triangles_used++;
        st = infl_pattern_supercell_curves(ctx, family, params, h, opts->segment_fraction * h, &cell);
        if (st != INFL_OK) break;
        xmin = fmin(tex[0], fmin(tex[2], tex[4])); xmax = fmax(tex[0], fmax(tex[2], tex[4]));
        ymin = fmin(tex[1], fmin(tex[3], tex[5])); ymax = fmax(tex[1], fmax(tex[3], tex[5]));
        i0 = (int64_t)floor((xmin + h) / (2 * h)); i1 = (int64_t)floor((xmax + h) / (2 * h));
        j0 = (int64_t)floor((ymin + ah) / (2 * ah)); j1 = (int64_t)floor((ymax + ah) / (2 * ah));
        for (i = i0; i <= i1 && st == INFL_OK; i++)
            for (j = j0; j <= j1 && st == INFL_OK; j++) {
                double local[6];
                for (k = 0; k < 3; k++) {
                    local[2 * k] = tex[2 * k] - 2 * h * (double)i;
                    local[2 * k + 1] = tex[2 * k + 1] - 2 * ah * (double)j;
                }
                for (c = 1; c < cell.num_curves && st == INFL_OK; c++) {
                    const infl_curve *cv = &cell.curves[c];
                    infl__polyline_set set;
                    int32_t q;
                    int32_t kind = cv->kind == INFL_CURVE_HOLE ? INFL_CURVE_HOLE : INFL_CURVE_FUSE;
                    memset(&set, 0, sizeof set);
                    st = infl__polyline_clip_convex(ctx, cv->num_points, cv->points, cv->closed, 3, local, &set);
                    for (q = 0; q < set.num && st == INFL_OK; q++) {
                        int32_t a = set.start[q], b = set.start[q + 1], m;
                        double mapped[2 * 512], *dst = mapped;
                        double *heap = NULL;
                        if (b - a < 2) continue;
                        if (b - a > 512) {
                            heap = INFL__NEW(ctx, double, 2 * (size_t)(b - a));
                            if (!heap) { st = infl__no_memory(ctx, "dehomogenization"); break; }
                            dst = heap;
                        }
                        for (m = a; m < b; m++) {
                            /* barycentric coordinates in the texture triangle, same in the sheet */
                            double x = set.xy[2 * (size_t)m] - local[0], y = set.xy[2 * (size_t)m + 1] - local[1];
                            double l1 = (x * (local[5] - local[1]) - y * (local[4] - local[0])) / det;
                            double l2 = ((local[2] - local[0]) * y - (local[3] - local[1]) * x) / det, l0 = 1 - l1 - l2;
                            dst[2 * (m - a)] = l0 * pos[0] + l1 * pos[2] + l2 * pos[4];
                            dst[2 * (m - a) + 1] = l0 * pos[1] + l1 * pos[3] + l2 * pos[5];
                        }
                        if (!infl__dehom_add_piece(&pieces, dst, b - a, kind)) st = infl__no_memory(ctx, "dehomogenization");
                        infl__free(ctx, heap);
                    }
                    infl__polyline_set_free(ctx, &set);
                }
            }
        infl_curve_set_free(ctx, &cell);
        if (st == INFL_OK && (t & 255) == 0) st = infl__progress(ctx, "extract", (double)t / flat->num_triangles);
    }
    if (st != INFL_OK) goto done;
    inf.pieces = (int32_t)pieces.num;
    st = infl__dehom_boundary(ctx, flat, &cs, &cap);
    if (st != INFL_OK) goto done;
    {
        int32_t closed = 0, open_holes = 0, shorts = 0, dummy = 0, k;
        int32_t before = cs.num_curves;
        st = infl__dehom_chains(ctx, &pieces, INFL_CURVE_FUSE, tol, opts->min_length_fraction * h,
                                opts->curve_spacing_fraction * h, &cs, &cap, &dummy,
                                &open_holes, &shorts);
        if (st != INFL_OK) goto done;
        inf.fuse_curves = cs.num_curves - before;
        inf.short_curves_dropped = shorts;
        before = cs.num_curves;
        st = infl__dehom_chains(ctx, &pieces, INFL_CURVE_HOLE, tol, 0, opts->curve_spacing_fraction * h, &cs, &cap,
                                &closed, &open_holes, &shorts);
        if (st != INFL_OK) goto done;
        inf.hole_curves = cs.num_curves - before;
        inf.open_hole_pieces_dropped = open_holes;
        for (k = 0; k < cs.num_curves; k++)
            if (cs.curves[k].kind == INFL_CURVE_FUSE)
                inf.fuse_length_mm += infl__polyline_length(cs.curves[k].num_points, cs.curves[k].points, cs.curves[k].closed);
    }
    inf.seconds_extract = infl__seconds() - t0 - inf.seconds_stripes;
    *out = cs;
    memset(&cs, 0, sizeof cs);
    if (info) *info = inf;
    st = infl__progress(ctx, "extract", 1.0);
done:
    infl_curve_set_free(ctx, &cs);
    infl__dehom_pieces_free(&pieces);
    infl_stripe_result_free(ctx, &su);
    infl_stripe_result_free(ctx, &sv);
    return st;
}
