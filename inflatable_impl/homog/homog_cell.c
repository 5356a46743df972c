/* homog — the periodic cell: variables, periodic identification, the pin, the
   periodic end caps, and the cell energy (paper eq. 5) with its exact gradient
   and Hessian in all variables (S, kappa, alpha, u).

   Flat map (eq. 2): x_i = S X_i + u_n(i), S = [s1 s3; s3 s2], the third row of
   the macro deformation zero; then the bending map xhat(x, kappa, alpha) (eq. 4).
   Top and bottom copies of a vertex share one node where fused; vertices
   identified across opposite sides share one node (u periodic).
   Volume (§5.2): the sheets plus end caps over every boundary edge of the rest
   mesh (quads between the top and bottom copies of the edge) form a closed
   polyhedron per cell whose caps on opposite sides are images of each other
   under the tiling's motion, so by the paper's proof it is the periodic volume. */
#include "homog.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int32_t infl__hcell_find(int32_t *parent, int32_t i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}
static void infl__hcell_union(int32_t *parent, int32_t a, int32_t b) {
    a = infl__hcell_find(parent, a);
    b = infl__hcell_find(parent, b);
    if (a < b) parent[b] = a;
    else if (b < a) parent[a] = b;
}

typedef struct infl__hcell_key { double coord; int32_t vertex; } infl__hcell_key;
static int infl__hcell_key_cmp(const void *pa, const void *pb) {
    const infl__hcell_key *a = (const infl__hcell_key *)pa, *b = (const infl__hcell_key *)pb;
    return a->coord < b->coord ? -1 : a->coord > b->coord ? 1 : (a->vertex - b->vertex);
}

/* match vertices on side lo (coordinate axis == lo) with side hi by the other coordinate */
static infl_status infl__hcell_match(infl_ctx *ctx, const double *rest, int32_t nv, int axis, double lo, double hi,
                                     double eps, int32_t *parent, infl__hcell_key *ka, infl__hcell_key *kb) {
    int32_t na = 0, nb = 0, i;
    int other = 1 - axis;
    for (i = 0; i < nv; i++) {
        double c = rest[2 * i + axis];
        if (fabs(c - lo) <= eps) { ka[na].coord = rest[2 * i + other]; ka[na++].vertex = i; }
        else if (fabs(c - hi) <= eps) { kb[nb].coord = rest[2 * i + other]; kb[nb++].vertex = i; }
    }
    if (na != nb)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "cell mesh is not periodic: %d vertices on the %s side, %d on the opposite side", (int)na,
                           axis == 0 ? "left" : "bottom", (int)nb);
    qsort(ka, (size_t)na, sizeof *ka, infl__hcell_key_cmp);
    qsort(kb, (size_t)nb, sizeof *kb, infl__hcell_key_cmp);
    for (i = 0; i < na; i++) {
        if (fabs(ka[i].coord - kb[i].coord) > eps)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "cell mesh is not periodic: boundary vertex %d (side %s, offset %g) has no partner "
                               "(nearest %g)",
                               (int)ka[i].vertex, axis == 0 ? "left" : "bottom", ka[i].coord, kb[i].coord);
        infl__hcell_union(parent, ka[i].vertex, kb[i].vertex);
    }
    return INFL_OK;
}

/* A mesh of another fundamental domain of the rectangular lattice, reaching past the rectangle
   (e.g. zigzag sides following the edges of a triangular grid, as a mesh with a three-fold
   symmetry needs): every boundary vertex is identified with the boundary vertices at its images
   under the 8 lattice translations (+-Lx, 0), (0, +-Ly), (+-Lx, +-Ly); a boundary vertex outside
   the rectangle must have one. bnd: the boundary vertices; keys: scratch of that size. */
static infl_status infl__hcell_match_translations(infl_ctx *ctx, const double *rest, const int32_t *bnd, int32_t nb,
                                                  const double size[2], double eps, double h_mm, int32_t *parent,
                                                  infl__hcell_key *keys) {
    int32_t i, t;
    for (i = 0; i < nb; i++) { keys[i].coord = rest[2 * bnd[i]]; keys[i].vertex = bnd[i]; }
    qsort(keys, (size_t)nb, sizeof *keys, infl__hcell_key_cmp);
    for (i = 0; i < nb; i++) {
        int32_t v = bnd[i];
        int found = 0;
        for (t = 0; t < 9; t++) {
            double tx = (t % 3 - 1) * size[0], ty = (t / 3 - 1) * size[1], px, py;
            int32_t lo = 0, hi = nb, k;
            if (t == 4) continue;
            px = rest[2 * v] + tx;
            py = rest[2 * v + 1] + ty;
            while (lo < hi) { /* first key with coord >= px - eps */
                int32_t mid = lo + (hi - lo) / 2;
                if (keys[mid].coord < px - eps) lo = mid + 1;
                else hi = mid;
            }
            for (k = lo; k < nb && keys[k].coord <= px + eps; k++)
                if (fabs(rest[2 * keys[k].vertex + 1] - py) <= eps) {
                    infl__hcell_union(parent, v, keys[k].vertex);
                    found = 1;
                }
        }
        /* a vertex outside the rectangle must have an image (inside); others may be hole rims */
        if (!found && (fabs(rest[2 * v]) > 0.5 * size[0] + eps || fabs(rest[2 * v + 1]) > 0.5 * size[1] + eps))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "cell mesh is not periodic: boundary vertex %d at (%g, %g) mm (from the cell centre) "
                               "has no image under the cell's periods",
                               (int)v, rest[2 * v] * h_mm, rest[2 * v + 1] * h_mm);
    }
    return INFL_OK;
}

typedef struct infl__hcell_edge { int32_t a, b, lo, hi; } infl__hcell_edge;
static int infl__hcell_edge_cmp(const void *pa, const void *pb) {
    const infl__hcell_edge *a = (const infl__hcell_edge *)pa, *b = (const infl__hcell_edge *)pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return 0;
}

/* element e: number of sheet vertices and their list */
static int infl__hcell_element(const infl__homog_cell *c, int64_t e, int32_t sv[3]) {
    int64_t nt = c->nt;
    if (e < nt) { sv[0] = c->tris[3 * e]; sv[1] = c->tris[3 * e + 1]; sv[2] = c->tris[3 * e + 2]; return 3; }
    e -= nt;
    if (e < nt) {
        sv[0] = c->nv + c->tris[3 * e]; sv[1] = c->nv + c->tris[3 * e + 1]; sv[2] = c->nv + c->tris[3 * e + 2];
        return 3;
    }
    e -= nt;
    if (e < c->num_caps) { sv[0] = c->caps[3 * e]; sv[1] = c->caps[3 * e + 1]; sv[2] = c->caps[3 * e + 2]; return 3; }
    e -= c->num_caps;
    if (e < 2 * (int64_t)c->nv) {
        sv[0] = (int32_t)e;
        return 1;
    }
    /* top/bottom pair of a mesh vertex (the symmetry penalty of the solver) */
    e -= 2 * (int64_t)c->nv;
    sv[0] = (int32_t)e;
    sv[1] = c->nv + (int32_t)e;
    return 2;
}
static int64_t infl__hcell_num_elements(const infl__homog_cell *c) {
    return 2 * (int64_t)c->nt + c->num_caps + 3 * (int64_t)c->nv;
}

void infl__homog_cell_free(infl_ctx *ctx, infl__homog_cell *c) {
    infl__free(ctx, c->rest);
    infl__free(ctx, c->tris);
    infl__free(ctx, c->tri_dinv);
    infl__free(ctx, c->tri_area);
    infl__free(ctx, c->fused);
    infl__free(ctx, c->node_of);
    infl__free(ctx, c->caps);
    infl_sparse_free(ctx, &c->huu);
    infl__free(ctx, c->slot);
    infl__free(ctx, c->elem_trip);
    infl__free(ctx, c->xhat);
    infl__free(ctx, c->jac);
    infl__free(ctx, c->bhess);
    infl__free(ctx, c->vgrad);
    infl__free(ctx, c->trip_val);
    infl__free(ctx, c->hum_buf);
    if (c->chol) infl_cholesky_free(ctx, c->chol);
    {
        int k;
        for (k = 0; k < 3; k++) {
            infl__free(ctx, c->tfix[k].u);
            infl__free(ctx, c->tfix[k].z);
        }
    }
    infl__homog_reduced_free(ctx, &c->reduced[0]);
    infl__homog_reduced_free(ctx, &c->reduced[1]);
    memset(c, 0, sizeof *c);
}

infl_status infl__homog_cell_init(infl_ctx *ctx, infl__homog_cell *c, const infl_cell_mesh *mesh, double h_mm,
                                  double pressure_nd) {
    int32_t nv, nt, i, *parent = NULL, *topn = NULL, *botn = NULL, nu = 0;
    double cx, cy, eps, best;
    infl__hcell_key *ka = NULL, *kb = NULL;
    infl__hcell_edge *edges = NULL;
    int32_t *ti = NULL, *tj = NULL;
    infl_status st = INFL_OK;
    int64_t ne, e, nk;
    memset(c, 0, sizeof *c);
    if (!mesh || mesh->num_vertices < 3 || mesh->num_triangles < 1 || !mesh->rest_positions || !mesh->triangles)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: empty");
    if (!(h_mm > 0) || !(mesh->rect[2] > mesh->rect[0]) || !(mesh->rect[3] > mesh->rect[1]))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: rectangle [%g %g %g %g] or cell size %g invalid",
                           mesh->rect[0], mesh->rect[1], mesh->rect[2], mesh->rect[3], h_mm);
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    c->nv = nv;
    c->nt = nt;
    c->h_mm = h_mm;
    c->pressure = pressure_nd;
    c->wall_tension_field = 1;
    c->shift_modulo_translations = 1;
    c->size[0] = (mesh->rect[2] - mesh->rect[0]) / h_mm;
    c->size[1] = (mesh->rect[3] - mesh->rect[1]) / h_mm;
    c->area0 = c->size[0] * c->size[1];
    cx = 0.5 * (mesh->rect[0] + mesh->rect[2]);
    cy = 0.5 * (mesh->rect[1] + mesh->rect[3]);
    c->rest = INFL__NEW(ctx, double, 2 * (size_t)nv);
    c->tris = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    c->tri_dinv = INFL__NEW(ctx, double, 4 * (size_t)nt);
    c->tri_area = INFL__NEW(ctx, double, nt);
    c->fused = INFL__NEW(ctx, uint8_t, nv);
    c->node_of = INFL__NEW(ctx, int32_t, 2 * (size_t)nv);
    parent = INFL__NEW(ctx, int32_t, nv);
    topn = INFL__NEW(ctx, int32_t, nv);
    botn = INFL__NEW(ctx, int32_t, nv);
    ka = INFL__NEW(ctx, infl__hcell_key, nv);
    kb = INFL__NEW(ctx, infl__hcell_key, nv);
    edges = INFL__NEW(ctx, infl__hcell_edge, 3 * (size_t)nt);
    if (!c->rest || !c->tris || !c->tri_dinv || !c->tri_area || !c->fused || !c->node_of || !parent || !topn ||
        !botn || !ka || !kb || !edges) {
        st = infl__no_memory(ctx, "homogenization cell");
        goto done;
    }
    eps = 1e-7 * (c->size[0] > c->size[1] ? c->size[0] : c->size[1]);
    for (i = 0; i < nv; i++) {
        double x = mesh->rest_positions[2 * i], y = mesh->rest_positions[2 * i + 1];
        /* a fundamental domain other than the rectangle may reach past its sides (by less than a period) */
        if (!isfinite(x) || !isfinite(y) || fabs(x - cx) > (mesh->rect[2] - mesh->rect[0]) ||
            fabs(y - cy) > (mesh->rect[3] - mesh->rect[1])) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: vertex %d at (%g, %g) outside the cell",
                             (int)i, x, y);
            goto done;
        }
        c->rest[2 * i] = (x - cx) / h_mm;
        c->rest[2 * i + 1] = (y - cy) / h_mm;
        c->fused[i] = mesh->fused ? (mesh->fused[i] != 0) : 0;
        parent[i] = i;
    }
    for (i = 0; i < nt; i++) {
        int32_t a = mesh->triangles[3 * i], b = mesh->triangles[3 * i + 1], d = mesh->triangles[3 * i + 2];
        double e1x, e1y, e2x, e2y, det;
        if (a < 0 || b < 0 || d < 0 || a >= nv || b >= nv || d >= nv) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: triangle %d has a vertex index out of range",
                             (int)i);
            goto done;
        }
        c->tris[3 * i] = a; c->tris[3 * i + 1] = b; c->tris[3 * i + 2] = d;
        e1x = c->rest[2 * b] - c->rest[2 * a]; e1y = c->rest[2 * b + 1] - c->rest[2 * a + 1];
        e2x = c->rest[2 * d] - c->rest[2 * a]; e2y = c->rest[2 * d + 1] - c->rest[2 * a + 1];
        det = e1x * e2y - e2x * e1y;
        if (!(det > 1e-14 * c->area0)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                             "cell mesh: triangle %d is degenerate or clockwise (signed area %g mm^2)", (int)i,
                             0.5 * det * h_mm * h_mm);
            goto done;
        }
        c->tri_area[i] = 0.5 * det;
        c->tri_dinv[4 * i] = e2y / det; c->tri_dinv[4 * i + 1] = -e2x / det;
        c->tri_dinv[4 * i + 2] = -e1y / det; c->tri_dinv[4 * i + 3] = e1x / det;
    }
    /* boundary edges of the rest mesh (also the end caps below) */
    for (i = 0; i < nt; i++) {
        int k;
        for (k = 0; k < 3; k++) {
            int32_t a = c->tris[3 * i + k], b = c->tris[3 * i + (k + 1) % 3];
            edges[3 * i + k].a = a; edges[3 * i + k].b = b;
            edges[3 * i + k].lo = a < b ? a : b; edges[3 * i + k].hi = a < b ? b : a;
        }
    }
    qsort(edges, 3 * (size_t)nt, sizeof *edges, infl__hcell_edge_cmp);
    {
        /* periodic identification (corners end up in one class of four). The mesh of the
           rectangle itself: match the sides; another fundamental domain: match by translations */
        size_t k = 0, m = 3 * (size_t)nt;
        int32_t nb = 0;
        int on_sides = 1;
        memset(topn, 0, sizeof(int32_t) * (size_t)nv);
        while (k < m) {
            size_t j = k + 1;
            while (j < m && edges[j].lo == edges[k].lo && edges[j].hi == edges[k].hi) j++;
            if (j - k == 1) topn[edges[k].a] = topn[edges[k].b] = 1;
            k = j;
        }
        for (i = 0; i < nv; i++) {
            double x = c->rest[2 * i], y = c->rest[2 * i + 1];
            if (fabs(x) > 0.5 * c->size[0] + eps || fabs(y) > 0.5 * c->size[1] + eps) on_sides = 0;
            if (topn[i]) botn[nb++] = i;
        }
        if (on_sides) {
            st = infl__hcell_match(ctx, c->rest, nv, 0, -0.5 * c->size[0], 0.5 * c->size[0], eps, parent, ka, kb);
            if (st) goto done;
            st = infl__hcell_match(ctx, c->rest, nv, 1, -0.5 * c->size[1], 0.5 * c->size[1], eps, parent, ka, kb);
        } else {
            /* at most one period (less with holes) */
            double area = 0.0;
            for (i = 0; i < nt; i++) area += c->tri_area[i];
            if (area > c->area0 * (1.0 + 1e-6)) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                 "cell mesh: its area %g mm^2 exceeds the cell's %g mm^2 (more than one period)",
                                 area * h_mm * h_mm, c->area0 * h_mm * h_mm);
                goto done;
            }
            st = infl__hcell_match_translations(ctx, c->rest, botn, nb, c->size, eps, h_mm, parent, ka);
        }
        if (st) goto done;
    }
    for (i = 0; i < nv; i++)
        if (c->fused[i]) c->fused[infl__hcell_find(parent, i)] = 1;
    for (i = 0; i < nv; i++) c->fused[i] = c->fused[infl__hcell_find(parent, i)];
    for (i = 0; i < nv; i++) topn[i] = botn[i] = -1;
    for (i = 0; i < nv; i++) {
        int32_t r = infl__hcell_find(parent, i);
        if (topn[r] < 0) {
            topn[r] = nu++;
            botn[r] = c->fused[r] ? topn[r] : nu++;
        }
        c->node_of[i] = topn[r];
        c->node_of[nv + i] = botn[r];
    }
    c->nu = nu;
    c->nvars = 3 * nu + INFL__HOMOG_NM;
    /* boundary edges of the rest mesh -> end caps */
    {
        size_t k = 0, m = 3 * (size_t)nt, cap = 0;
        int32_t *caps = NULL;
        while (k < m) {
            size_t j = k + 1;
            while (j < m && edges[j].lo == edges[k].lo && edges[j].hi == edges[k].hi) j++;
            if (j - k > 2) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: edge (%d, %d) is shared by %d triangles",
                                 (int)edges[k].lo, (int)edges[k].hi, (int)(j - k));
                infl__free(ctx, caps);
                goto done;
            }
            if (j - k == 1) {
                int32_t v0 = edges[k].a, v1 = edges[k].b;
                if (!(c->fused[v0] && c->fused[v1])) {
                    if (!infl__grow(ctx, (void **)&caps, sizeof(int32_t), &cap, 3 * (size_t)c->num_caps + 6)) {
                        st = infl__no_memory(ctx, "end caps");
                        infl__free(ctx, caps);
                        goto done;
                    }
                    /* quad v1t -> v0t -> v0b -> v1b (outward normal), split along the diagonal from the
                       top copy of the vertex with the smaller node: the same rule on the opposite side
                       picks the image diagonal, so the caps of opposite sides are images of each other
                       (required by the proof of §5.2; with arbitrary diagonals non-planar quads change
                       the volume) */
                    int32_t *cp = caps + 3 * c->num_caps;
                    if (c->node_of[v1] < c->node_of[v0]) {
                        cp[0] = v1; cp[1] = v0; cp[2] = nv + v0;
                        cp[3] = v1; cp[4] = nv + v0; cp[5] = nv + v1;
                    } else {
                        cp[0] = v0; cp[1] = nv + v0; cp[2] = nv + v1;
                        cp[3] = nv + v1; cp[4] = v1; cp[5] = v0;
                    }
                    c->num_caps += 2;
                }
            }
            k = j;
        }
        c->caps = caps;
    }
    /* pin (rigid translation): the fused vertex nearest the vertex centroid; a fused vertex
       lies on the mid-plane of every state symmetric under the exchange of the sheets, so the
       pin does not conflict with that symmetry (the reference pins a non-fused top vertex;
       the choice is a gauge) */
    {
        double mx = 0, my = 0;
        int any_fused = 0, any_air = 0;
        for (i = 0; i < nv; i++) { mx += c->rest[2 * i]; my += c->rest[2 * i + 1]; any_fused |= c->fused[i]; any_air |= !c->fused[i]; }
        mx /= nv; my /= nv;
        best = INFINITY;
        c->pin_node = -1;
        for (i = 0; i < nv && any_air; i++) {
            double dx = c->rest[2 * i] - mx, dy = c->rest[2 * i + 1] - my;
            if ((c->fused[i] || !any_fused) && dx * dx + dy * dy < best) { best = dx * dx + dy * dy; c->pin_node = c->node_of[i]; }
        }
        if (c->pin_node < 0) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: every vertex is fused (no air channel)");
            goto done;
        }
    }
    /* Hessian pattern of the u block: every element's node pairs, plus the pin diagonal */
    ne = infl__hcell_num_elements(c);
    c->elem_trip = INFL__NEW(ctx, int64_t, ne + 1);
    if (!c->elem_trip) { st = infl__no_memory(ctx, "hessian pattern"); goto done; }
    nk = 0;
    for (e = 0; e < ne; e++) {
        int32_t sv[3];
        int m = infl__hcell_element(c, e, sv), p, q, ci, cj;
        c->elem_trip[e] = nk;
        for (p = 0; p < m; p++)
            for (ci = 0; ci < 3; ci++)
                for (q = 0; q < m; q++)
                    for (cj = 0; cj < 3; cj++)
                        if (3 * c->node_of[sv[p]] + ci >= 3 * c->node_of[sv[q]] + cj) nk++;
    }
    c->elem_trip[ne] = nk;
    c->num_trip = nk + 3;
    ti = INFL__NEW(ctx, int32_t, c->num_trip);
    tj = INFL__NEW(ctx, int32_t, c->num_trip);
    c->slot = INFL__NEW(ctx, int64_t, c->num_trip);
    c->trip_val = INFL__NEW(ctx, double, c->num_trip);
    c->xhat = INFL__NEW(ctx, double, 6 * (size_t)nv);
    c->jac = INFL__NEW(ctx, double, 48 * (size_t)nv);
    c->bhess = INFL__NEW(ctx, double, 150 * (size_t)nv);
    c->vgrad = INFL__NEW(ctx, double, 6 * (size_t)nv);
    c->hum_buf = INFL__NEW(ctx, double, (size_t)nu * 3 * INFL__HOMOG_NM);
    if (!ti || !tj || !c->slot || !c->trip_val || !c->xhat || !c->jac || !c->bhess || !c->vgrad || !c->hum_buf) {
        st = infl__no_memory(ctx, "hessian pattern");
        goto done;
    }
    nk = 0;
    for (e = 0; e < ne; e++) {
        int32_t sv[3];
        int m = infl__hcell_element(c, e, sv), p, q, ci, cj;
        for (p = 0; p < m; p++)
            for (ci = 0; ci < 3; ci++)
                for (q = 0; q < m; q++)
                    for (cj = 0; cj < 3; cj++) {
                        int32_t ga = 3 * c->node_of[sv[p]] + ci, gb = 3 * c->node_of[sv[q]] + cj;
                        if (ga >= gb) { ti[nk] = ga; tj[nk] = gb; nk++; }
                    }
    }
    for (i = 0; i < 3; i++) { ti[nk + i] = 3 * c->pin_node + i; tj[nk + i] = 3 * c->pin_node + i; }
    st = infl_sparse_pattern_from_triplets(ctx, 3 * nu, 3 * nu, c->num_trip, ti, tj, 1, &c->huu, c->slot);
    if (st == INFL_OK) {
        /* the blocks of the sheet exchange (the pin must be fused: on the mid-plane) */
        int pin_fused = 0;
        for (i = 0; i < nv; i++)
            if (c->node_of[i] == c->pin_node && c->node_of[nv + i] == c->pin_node) pin_fused = 1;
        if (pin_fused) {
            st = infl__homog_reduced_init(ctx, c, 0);
            if (st == INFL_OK) st = infl__homog_reduced_init(ctx, c, 1);
            c->has_reduced = st == INFL_OK;
        }
    }
done:
    infl__free(ctx, parent);
    infl__free(ctx, topn);
    infl__free(ctx, botn);
    infl__free(ctx, ka);
    infl__free(ctx, kb);
    infl__free(ctx, edges);
    infl__free(ctx, ti);
    infl__free(ctx, tj);
    if (st) infl__homog_cell_free(ctx, c);
    return st;
}

void infl__homog_cell_start(const infl__homog_cell *c, double *x) {
    memset(x, 0, sizeof(double) * (size_t)c->nvars);
    x[3 * c->nu + INFL__HOMOG_S1] = 1.0;
    x[3 * c->nu + INFL__HOMOG_S2] = 1.0;
}

/* Inflated start: heights +-slope * (distance to the nearest fused vertex), by
   Bellman-Ford sweeps over the triangle edges (periodic through the nodes). */
infl_status infl__homog_cell_start_inflated(infl_ctx *ctx, const infl__homog_cell *c, double *x, double slope) {
    double *dist = INFL__NEW(ctx, double, c->nu);
    int32_t i, t, sweep;
    int changed = 1;
    infl__homog_cell_start(c, x);
    if (!dist) return infl__no_memory(ctx, "start");
    for (i = 0; i < c->nu; i++) dist[i] = INFINITY;
    for (i = 0; i < c->nv; i++)
        if (c->fused[i]) dist[c->node_of[i]] = 0.0;
    for (sweep = 0; sweep < 10000 && changed; sweep++) {
        changed = 0;
        for (t = 0; t < c->nt; t++) {
            int k;
            for (k = 0; k < 3; k++) {
                int32_t a = c->tris[3 * t + k], b = c->tris[3 * t + (k + 1) % 3];
                double l = hypot(c->rest[2 * a] - c->rest[2 * b], c->rest[2 * a + 1] - c->rest[2 * b + 1]);
                int sh;
                for (sh = 0; sh < 2; sh++) {
                    int32_t na = c->node_of[sh * c->nv + a], nb = c->node_of[sh * c->nv + b];
                    if (dist[na] + l < dist[nb]) { dist[nb] = dist[na] + l; changed = 1; }
                    if (dist[nb] + l < dist[na]) { dist[na] = dist[nb] + l; changed = 1; }
                }
            }
        }
    }
    for (i = 0; i < c->nv; i++) {
        int32_t nt_ = c->node_of[i], nb = c->node_of[c->nv + i];
        double d = isfinite(dist[nt_]) ? dist[nt_] : 0.0;
        if (nt_ == nb) continue;
        x[3 * nt_ + 2] = slope * d;
        x[3 * nb + 2] = -slope * d;
    }
    /* a contracted start (the tent's sheets are shorter in projection) */
    x[3 * c->nu + INFL__HOMOG_S1] = x[3 * c->nu + INFL__HOMOG_S2] = 0.9;
    infl__free(ctx, dist);
    return INFL_OK;
}

/* positions (and with jac, Jacobians d xhat / d(u, s, kappa, alpha) 3x8 and bending Hessians) */
static void infl__hcell_positions(infl__homog_cell *c, const double *x, int derivs) {
    const double *m = x + 3 * c->nu;
    int32_t i, nsv = 2 * c->nv;
    for (i = 0; i < nsv; i++) {
        const double *X = c->rest + 2 * (i % c->nv);
        const double *u = x + 3 * c->node_of[i];
        double v[5], jb[15];
        v[0] = m[0] * X[0] + m[2] * X[1] + u[0];
        v[1] = m[2] * X[0] + m[1] * X[1] + u[1];
        v[2] = u[2];
        v[3] = m[3];
        v[4] = m[4];
        if (!derivs) {
            infl__homog_bend(v, c->xhat + 3 * i, NULL, NULL);
            continue;
        }
        infl__homog_bend(v, c->xhat + 3 * i, jb, derivs > 1 ? c->bhess + 75 * i : NULL);
        {
            /* J = Jb M, M: (x,y,h,kappa,alpha) <- (u3, s1, s2, s3, kappa, alpha) */
            double *j = c->jac + 24 * i;
            int k;
            for (k = 0; k < 3; k++) {
                const double *r = jb + 5 * k;
                double *o = j + 8 * k;
                o[0] = r[0]; o[1] = r[1]; o[2] = r[2];
                o[3] = r[0] * X[0];
                o[4] = r[1] * X[1];
                o[5] = r[0] * X[1] + r[1] * X[0];
                o[6] = r[3]; o[7] = r[4];
            }
        }
    }
}

static double infl__hcell_det3(const double *a, const double *b, const double *d) {
    return a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0]);
}

double infl__homog_cell_volume(infl__homog_cell *c, const double *x) {
    int64_t e, ne = 2 * (int64_t)c->nt + c->num_caps;
    infl__sd_ksum sum = {0, 0};
    infl__hcell_positions(c, x, 0);
    for (e = 0; e < ne; e++) {
        int32_t sv[3];
        infl__hcell_element(c, e, sv);
        infl__sd_ksum_add(&sum, (e >= c->nt && e < 2 * (int64_t)c->nt ? -1.0 : 1.0) / 6.0 *
                                    infl__hcell_det3(c->xhat + 3 * sv[0], c->xhat + 3 * sv[1], c->xhat + 3 * sv[2]));
    }
    return infl__sd_ksum_value(&sum);
}

/* add the pressure potential -p sgn det / 6 of a triangle (and derivatives) */
static double infl__hcell_pressure(const double *xa, const double *xb, const double *xd, double coef, double *g,
                                   double *h) {
    const double *p[3] = {xa, xb, xd};
    int k, l, i, j;
    if (g)
        for (k = 0; k < 3; k++) {
            const double *b = p[(k + 1) % 3], *d = p[(k + 2) % 3];
            g[3 * k] += coef * (b[1] * d[2] - b[2] * d[1]);
            g[3 * k + 1] += coef * (b[2] * d[0] - b[0] * d[2]);
            g[3 * k + 2] += coef * (b[0] * d[1] - b[1] * d[0]);
        }
    if (h)
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++) {
                const double *r;
                double sg;
                if (k == l) continue;
                r = p[3 - k - l];
                sg = ((l - k + 3) % 3 == 1) ? 1.0 : -1.0; /* (k, l, r) cyclic */
                /* d2 det / dx_k,i dx_l,j = sg * eps_ijm r_m */
                for (i = 0; i < 3; i++)
                    for (j = 0; j < 3; j++) {
                        int mm = 3 - i - j;
                        double eps3;
                        if (i == j) continue;
                        eps3 = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
                        h[9 * (3 * k + i) + 3 * l + j] += coef * sg * eps3 * r[mm];
                    }
            }
    return coef * infl__hcell_det3(xa, xb, xd);
}

static double infl__hcell_energy(infl__homog_cell *c, const double *x, double *grad, infl__homog_hess *hess) {
    int64_t e, ne = 2 * (int64_t)c->nt + c->num_caps, nel = infl__hcell_num_elements(c);
    int32_t nsv = 2 * c->nv, i;
    int derivs = hess ? 2 : (grad ? 1 : 0);
    double inv_a0 = 1.0 / c->area0, pc = -c->pressure / 6.0;
    infl__sd_ksum sum = {0, 0};
    int nu3 = 3 * c->nu;
    infl__hcell_positions(c, x, derivs);
    if (derivs) memset(c->vgrad, 0, sizeof(double) * 3 * (size_t)nsv);
    if (hess) {
        memset(hess->hum, 0, sizeof(double) * (size_t)nu3 * INFL__HOMOG_NM);
        memset(hess->hmm, 0, sizeof hess->hmm);
        memset(c->trip_val, 0, sizeof(double) * (size_t)c->num_trip);
    }
    for (e = 0; e < ne; e++) {
        int32_t sv[3];
        double xe[9], ge[9], he[81], en;
        int k, j;
        infl__hcell_element(c, e, sv);
        for (k = 0; k < 3; k++)
            for (j = 0; j < 3; j++) xe[3 * k + j] = c->xhat[3 * sv[k] + j];
        if (e < 2 * (int64_t)c->nt) {
            int64_t t = e < c->nt ? e : e - c->nt;
            int wall = c->fused[c->tris[3 * t]] && c->fused[c->tris[3 * t + 1]] && c->fused[c->tris[3 * t + 2]];
            en = infl__homog_triangle_energy_ex(xe, c->tri_dinv + 4 * t, c->tri_area[t],
                                                !(wall && !c->wall_tension_field), derivs ? ge : NULL,
                                                hess ? he : NULL);
            if (!derivs) memset(ge, 0, sizeof ge);
            if (!hess) memset(he, 0, sizeof he);
        } else {
            en = 0.0;
            memset(ge, 0, sizeof ge);
            memset(he, 0, sizeof he);
        }
        en += infl__hcell_pressure(xe, xe + 3, xe + 6, (e >= c->nt && e < 2 * (int64_t)c->nt) ? -pc : pc,
                                   derivs ? ge : NULL, hess ? he : NULL);
        infl__sd_ksum_add(&sum, en);
        if (!derivs) continue;
        for (k = 0; k < 3; k++)
            for (j = 0; j < 3; j++) c->vgrad[3 * sv[k] + j] += ge[3 * k + j];
        if (hess) {
            /* J_p^T He_pq J_q */
            int64_t tk = c->elem_trip[e];
            int p, q, ci, cj, r;
            double z[3][3][64];
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++) {
                    const double *jp = c->jac + 24 * sv[p], *jq = c->jac + 24 * sv[q];
                    double y[24];
                    int a, b;
                    for (a = 0; a < 3; a++)
                        for (b = 0; b < 8; b++)
                            y[8 * a + b] = he[9 * (3 * p + a) + 3 * q] * jq[b] + he[9 * (3 * p + a) + 3 * q + 1] * jq[8 + b] +
                                           he[9 * (3 * p + a) + 3 * q + 2] * jq[16 + b];
                    for (a = 0; a < 8; a++)
                        for (b = 0; b < 8; b++)
                            z[p][q][8 * a + b] = jp[a] * y[b] + jp[8 + a] * y[8 + b] + jp[16 + a] * y[16 + b];
                }
            for (p = 0; p < 3; p++)
                for (ci = 0; ci < 3; ci++)
                    for (q = 0; q < 3; q++)
                        for (cj = 0; cj < 3; cj++) {
                            int32_t ga = 3 * c->node_of[sv[p]] + ci, gb = 3 * c->node_of[sv[q]] + cj;
                            if (ga >= gb) c->trip_val[tk++] = z[p][q][8 * ci + cj];
                        }
            for (p = 0; p < 3; p++) {
                int32_t n = c->node_of[sv[p]];
                for (q = 0; q < 3; q++)
                    for (ci = 0; ci < 3; ci++)
                        for (r = 0; r < INFL__HOMOG_NM; r++) hess->hum[(size_t)r * nu3 + 3 * n + ci] += z[p][q][8 * ci + 3 + r];
                for (q = 0; q < 3; q++)
                    for (ci = 0; ci < INFL__HOMOG_NM; ci++)
                        for (r = 0; r < INFL__HOMOG_NM; r++) hess->hmm[5 * ci + r] += z[p][q][8 * (3 + ci) + 3 + r];
            }
        }
    }
    if (grad) {
        memset(grad, 0, sizeof(double) * (size_t)c->nvars);
        for (i = 0; i < nsv; i++) {
            const double *j = c->jac + 24 * i, *g = c->vgrad + 3 * i;
            double *gu = grad + 3 * c->node_of[i], *gm = grad + nu3;
            int b;
            for (b = 0; b < 3; b++) gu[b] += (j[b] * g[0] + j[8 + b] * g[1] + j[16 + b] * g[2]) * inv_a0;
            for (b = 0; b < INFL__HOMOG_NM; b++) gm[b] += (j[3 + b] * g[0] + j[11 + b] * g[1] + j[19 + b] * g[2]) * inv_a0;
        }
    }
    if (hess) {
        /* per sheet vertex: sum_k g_k M^T Hb_k M (curvature of the bending map) */
        for (i = 0; i < nsv; i++) {
            const double *X = c->rest + 2 * (i % c->nv), *g = c->vgrad + 3 * i, *hb = c->bhess + 75 * i;
            double hv[25], mm[40], t8[64];
            int a, b, k;
            int32_t n = c->node_of[i];
            int64_t tk = c->elem_trip[ne + i];
            for (a = 0; a < 25; a++) hv[a] = g[0] * hb[a] + g[1] * hb[25 + a] + g[2] * hb[50 + a];
            memset(mm, 0, sizeof mm);
            /* M (5x8) */
            mm[0] = 1; mm[3] = X[0]; mm[5] = X[1];
            mm[8 + 1] = 1; mm[8 + 4] = X[1]; mm[8 + 5] = X[0];
            mm[16 + 2] = 1;
            mm[24 + 6] = 1;
            mm[32 + 7] = 1;
            for (a = 0; a < 8; a++)
                for (b = 0; b < 8; b++) {
                    double s = 0;
                    int l;
                    for (k = 0; k < 5; k++) {
                        if (mm[8 * k + a] == 0.0) continue;
                        for (l = 0; l < 5; l++) s += mm[8 * k + a] * hv[5 * k + l] * mm[8 * l + b];
                    }
                    t8[8 * a + b] = s;
                }
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++)
                    if (a >= b) c->trip_val[tk++] = t8[8 * a + b];
            for (a = 0; a < 3; a++)
                for (b = 0; b < INFL__HOMOG_NM; b++) hess->hum[(size_t)b * nu3 + 3 * n + a] += t8[8 * a + 3 + b];
            for (a = 0; a < INFL__HOMOG_NM; a++)
                for (b = 0; b < INFL__HOMOG_NM; b++) hess->hmm[5 * a + b] += t8[8 * (3 + a) + 3 + b];
        }
        for (e = 0; e < c->num_trip; e++) c->trip_val[e] *= inv_a0;
        if (c->sym_penalty > 0) {
            /* mu/2 [(dx_t - dx_b)^2 + (dy_t - dy_b)^2 + (dz_t + dz_b)^2]; fused: mu/2 (2 dz)^2 */
            for (i = 0; i < c->nv; i++) {
                int64_t tk = c->elem_trip[ne + 2 * (int64_t)c->nv + i];
                int32_t sv2[2] = {i, c->nv + i};
                int p, q, ci, cj;
                for (p = 0; p < 2; p++)
                    for (ci = 0; ci < 3; ci++)
                        for (q = 0; q < 2; q++)
                            for (cj = 0; cj < 3; cj++) {
                                int32_t ga = 3 * c->node_of[sv2[p]] + ci, gb = 3 * c->node_of[sv2[q]] + cj;
                                double v = 0.0;
                                if (ga < gb) continue;
                                if (ci == cj) v = (p == q) ? 1.0 : (ci == 2 ? 1.0 : -1.0);
                                c->trip_val[tk++] = c->sym_penalty * v;
                            }
            }
        }
        for (e = 0; e < (int64_t)nu3 * INFL__HOMOG_NM; e++) hess->hum[e] *= inv_a0;
        for (e = 0; e < 25; e++) hess->hmm[e] *= inv_a0;
        (void)nel;
        infl_sparse_assemble(&c->huu, c->num_trip, c->slot, c->trip_val);
    }
    return infl__sd_ksum_value(&sum) * inv_a0;
}

double infl__homog_cpu_seconds(void) { return (double)clock() / CLOCKS_PER_SEC; }

double infl__homog_cell_energy(infl__homog_cell *c, const double *x, double *grad, infl__homog_hess *hess) {
    double t0 = infl__homog_cpu_seconds(), e = infl__hcell_energy(c, x, grad, hess);
    if (hess || grad) { c->prof.assemble_s += infl__homog_cpu_seconds() - t0; c->prof.assemblies++; }
    else { c->prof.energy_s += infl__homog_cpu_seconds() - t0; c->prof.energies++; }
    return e;
}

infl_status infl__homog_cell_dense_hessian(infl_ctx *ctx, infl__homog_cell *c, const double *x, double *h) {
    infl__homog_hess hs;
    int n = c->nvars, nu3 = 3 * c->nu, j, a, b;
    int64_t k;
    hs.hum = INFL__NEW(ctx, double, (size_t)nu3 * INFL__HOMOG_NM);
    if (!hs.hum) return infl__no_memory(ctx, "dense hessian");
    infl__homog_cell_energy(c, x, NULL, &hs);
    memset(h, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (j = 0; j < nu3; j++)
        for (k = c->huu.col_ptr[j]; k < c->huu.col_ptr[j + 1]; k++) {
            int32_t i = c->huu.row_index[k];
            h[(size_t)i * n + j] = c->huu.values[k];
            h[(size_t)j * n + i] = c->huu.values[k];
        }
    for (a = 0; a < nu3; a++)
        for (b = 0; b < INFL__HOMOG_NM; b++) {
            h[(size_t)a * n + nu3 + b] = hs.hum[(size_t)b * nu3 + a];
            h[(size_t)(nu3 + b) * n + a] = hs.hum[(size_t)b * nu3 + a];
        }
    for (a = 0; a < INFL__HOMOG_NM; a++)
        for (b = 0; b < INFL__HOMOG_NM; b++) h[(size_t)(nu3 + a) * n + nu3 + b] = hs.hmm[5 * a + b];
    infl__free(ctx, hs.hum);
    return INFL_OK;
}
