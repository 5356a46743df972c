/* geom/cdt_extract.c — live triangles of a triangulation into a compact 2D mesh
   (vertex renumbering, constrained edges with their curve ids, vertex flags), and
   angle statistics. */
#include <math.h>
#include <string.h>

double infl__tri_min_angle_deg(const double *a, const double *b, const double *c) {
    /* the smallest angle is opposite the shortest edge */
    const double *p[3] = {a, b, c};
    double l[3];
    int i, s;
    for (i = 0; i < 3; i++) {
        const double *u = p[(i + 1) % 3], *w = p[(i + 2) % 3];
        l[i] = (u[0] - w[0]) * (u[0] - w[0]) + (u[1] - w[1]) * (u[1] - w[1]);
    }
    s = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    {
        const double *o = p[s], *u = p[(s + 1) % 3], *w = p[(s + 2) % 3];
        double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
        return atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy) * (180.0 / 3.14159265358979323846);
    }
}

void infl__mesh2d_free(infl_ctx *ctx, infl__mesh2d *m) {
    if (!m) return;
    infl__free(ctx, m->xy); infl__free(ctx, m->tri); infl__free(ctx, m->vflags); infl__free(ctx, m->vcurve);
    infl__free(ctx, m->periodic); infl__free(ctx, m->edges); infl__free(ctx, m->edge_curve);
    memset(m, 0, sizeof *m);
}

infl_status infl__cdt_extract(infl__cdt *c, uint8_t (*flags_of)(void *user, int32_t id), void *user,
                              infl__mesh2d *m) {
    int32_t *newid = INFL__NEW(c->ctx, int32_t, c->nv ? c->nv : 1), nv = 0, nt = 0, ne = 0, t, v;
    double sum = 0, mn = 180;
    memset(m, 0, sizeof *m);
    if (!newid) return infl__no_memory(c->ctx, "mesh extraction");
    for (v = 0; v < c->nv; v++) newid[v] = -1;
    for (t = 0; t < c->nt; t++) {
        int k;
        if (c->tdead[t]) continue;
        nt++;
        for (k = 0; k < 3; k++) {
            int32_t e = 3 * t + k, f = c->tn[e];
            if (newid[c->tv[e]] < 0) newid[c->tv[e]] = nv++;
            if (c->tc[e] && (f < 0 || c->tdead[f / 3] || e < f)) ne++;
        }
    }
    m->xy = INFL__NEW(c->ctx, double, 2 * (size_t)(nv ? nv : 1));
    m->tri = INFL__NEW(c->ctx, int32_t, 3 * (size_t)(nt ? nt : 1));
    m->vflags = INFL__NEW(c->ctx, uint8_t, nv ? nv : 1);
    m->vcurve = INFL__NEW(c->ctx, int32_t, nv ? nv : 1);
    m->edges = INFL__NEW(c->ctx, int32_t, 2 * (size_t)(ne ? ne : 1));
    m->edge_curve = INFL__NEW(c->ctx, int32_t, ne ? ne : 1);
    if (!m->xy || !m->tri || !m->vflags || !m->vcurve || !m->edges || !m->edge_curve) {
        infl__free(c->ctx, newid);
        infl__mesh2d_free(c->ctx, m);
        return infl__no_memory(c->ctx, "mesh extraction");
    }
    m->num_vertices = nv;
    m->num_triangles = nt;
    m->num_edges = ne;
    for (v = 0; v < c->nv; v++)
        if (newid[v] >= 0) {
            m->xy[2 * newid[v]] = c->xy[2 * v];
            m->xy[2 * newid[v] + 1] = c->xy[2 * v + 1];
            m->vcurve[newid[v]] = -1;
        }
    nt = 0;
    ne = 0;
    for (t = 0; t < c->nt; t++) {
        int k;
        double ang;
        if (c->tdead[t]) continue;
        for (k = 0; k < 3; k++) {
            int32_t e = 3 * t + k, f = c->tn[e];
            m->tri[3 * nt + k] = newid[c->tv[e]];
            if (c->tc[e]) {
                int32_t id = c->seg[3 * (c->tc[e] - 1) + 2];
                int32_t a = newid[c->tv[3 * t + (k + 1) % 3]], b = newid[c->tv[3 * t + (k + 2) % 3]];
                uint8_t fl = flags_of ? flags_of(user, id) : 0;
                m->vflags[a] |= fl;
                m->vflags[b] |= fl;
                if (m->vcurve[a] < 0) m->vcurve[a] = id;
                if (m->vcurve[b] < 0) m->vcurve[b] = id;
                if (f < 0 || c->tdead[f / 3] || e < f) {
                    m->edges[2 * ne] = a;
                    m->edges[2 * ne + 1] = b;
                    m->edge_curve[ne] = id;
                    ne++;
                }
            }
        }
        ang = infl__tri_min_angle_deg(c->xy + 2 * c->tv[3 * t], c->xy + 2 * c->tv[3 * t + 1], c->xy + 2 * c->tv[3 * t + 2]);
        sum += ang;
        if (ang < mn) mn = ang;
        nt++;
    }
    c->report.min_angle_deg = nt ? mn : 0;
    c->report.mean_min_angle_deg = nt ? sum / nt : 0;
    if (c->periodic && c->vpx) {
        /* representative of each periodic class: smallest new index among partners */
        m->periodic = INFL__NEW(c->ctx, int32_t, nv ? nv : 1);
        if (!m->periodic) {
            infl__free(c->ctx, newid);
            infl__mesh2d_free(c->ctx, m);
            return infl__no_memory(c->ctx, "mesh extraction");
        }
        for (v = 0; v < nv; v++) m->periodic[v] = v;
        for (v = 0; v < c->nv; v++) {
            int32_t a = newid[v], best = a, w, guard;
            if (a < 0) continue;
            /* the class is closed under x- and y-partners (corners: 4 members) */
            for (guard = 0; guard < 2; guard++) {
                w = c->vpx[v];
                if (w >= 0 && newid[w] >= 0 && newid[w] < best) best = newid[w];
                w = c->vpy[v];
                if (w >= 0 && newid[w] >= 0 && newid[w] < best) best = newid[w];
                if (c->vpx[v] >= 0 && c->vpy[c->vpx[v]] >= 0) {
                    w = c->vpy[c->vpx[v]];
                    if (newid[w] >= 0 && newid[w] < best) best = newid[w];
                }
            }
            m->periodic[a] = best;
        }
    }
    infl__free(c->ctx, newid);
    return INFL_OK;
}
