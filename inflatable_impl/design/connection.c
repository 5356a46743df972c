/* design — discrete Levi-Civita connection by angular coordinates (Knöppel, Crane,
   Pinkall, Schröder 2013 §5 and 2015 §4), cotangent weights, barycentric masses,
   conversion of vector/angle fields into per-vertex angular coordinates, line-field
   indices, and inverse iteration for the smallest eigenvector. */
#include "design.h"

double infl__design_wrap_pi(double a) {
    a = fmod(a, 2 * INFL__DESIGN_PI);
    if (a > INFL__DESIGN_PI) a -= 2 * INFL__DESIGN_PI;
    if (a <= -INFL__DESIGN_PI) a += 2 * INFL__DESIGN_PI;
    return a;
}

void infl__design_connection_free(infl_ctx *ctx, infl__design_connection *c) {
    if (!c) return;
    infl__design_topology_free(ctx, &c->topo);
    infl__free(ctx, c->angle_tail);
    infl__free(ctx, c->angle_head);
    infl__free(ctx, c->rho);
    infl__free(ctx, c->cot);
    infl__free(ctx, c->length);
    infl__free(ctx, c->vertex_area);
    infl__free(ctx, c->vertex_normal);
    infl__free(ctx, c->angle_sum);
    infl__free(ctx, c->holonomy);
    memset(c, 0, sizeof *c);
}

static double infl__design_corner_angle(const double *p, const double *a, const double *b) {
    double u[3] = {a[0] - p[0], a[1] - p[1], a[2] - p[2]}, w[3] = {b[0] - p[0], b[1] - p[1], b[2] - p[2]};
    double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    return atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
}

infl_status infl__design_connection_build(infl_ctx *ctx, const infl_mesh *mesh, infl__design_connection *c) {
    infl_status st;
    int32_t nv, nt, nh, h, v, t;
    const int32_t *tri;
    const double *x;
    memset(c, 0, sizeof *c);
    st = infl__design_topology_build(ctx, mesh, &c->topo);
    if (st != INFL_OK) return st;
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    nh = 3 * nt;
    tri = mesh->triangles;
    x = mesh->vertices;
    c->num_vertices = nv;
    c->num_triangles = nt;
    c->angle_tail = INFL__NEW(ctx, double, nh);
    c->angle_head = INFL__NEW(ctx, double, nh);
    c->rho = INFL__NEW(ctx, double, nh);
    c->cot = INFL__NEW(ctx, double, nh);
    c->length = INFL__NEW(ctx, double, nh);
    c->vertex_area = INFL__NEW(ctx, double, nv);
    c->vertex_normal = INFL__NEW(ctx, double, 3 * (size_t)nv);
    c->angle_sum = INFL__NEW(ctx, double, nv);
    c->holonomy = INFL__NEW(ctx, double, nt);
    if (!c->angle_tail || !c->angle_head || !c->rho || !c->cot || !c->length || !c->vertex_area ||
        !c->vertex_normal || !c->angle_sum || !c->holonomy) {
        infl__design_connection_free(ctx, c);
        return infl__no_memory(ctx, "connection");
    }
    for (t = 0; t < nt; t++) {
        const double *p0 = x + 3 * tri[3 * t], *p1 = x + 3 * tri[3 * t + 1], *p2 = x + 3 * tri[3 * t + 2];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        int k, j;
        for (k = 0; k < 3; k++) {
            int32_t a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3], o = tri[3 * t + (k + 2) % 3];
            const double *pa = x + 3 * a, *pb = x + 3 * b, *po = x + 3 * o;
            double u[3] = {pa[0] - po[0], pa[1] - po[1], pa[2] - po[2]}, w[3] = {pb[0] - po[0], pb[1] - po[1], pb[2] - po[2]};
            double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
            double crn = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
            c->cot[3 * t + k] = crn > 0 ? (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / crn : 0;
            c->length[3 * t + k] = sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                        (pa[2] - pb[2]) * (pa[2] - pb[2]));
            c->vertex_area[a] += area / 3;
            for (j = 0; j < 3; j++) c->vertex_normal[3 * a + j] += n[j];
        }
    }
    if (c->topo.num_components != 1) {
        int32_t other = 0, ncomp = c->topo.num_components;
        for (t = 0; t < nt; t++)
            if (c->topo.triangle_component[t] != 0) { other = t; break; }
        infl__design_connection_free(ctx, c);
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "mesh has %d connected components (triangles 0 and %d are not connected); "
                           "call once per component", ncomp, other);
    }
    for (v = 0; v < nv; v++)
        if (!(c->vertex_area[v] > 0)) {
            int unused = c->topo.vertex_halfedge[v] < 0;
            infl__design_connection_free(ctx, c);
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "vertex %d %s", v,
                               unused ? "is not used by any triangle" : "has zero area (only degenerate triangles)");
        }
    for (v = 0; v < nv; v++) {
        double *n = c->vertex_normal + 3 * v, len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0) { n[0] /= len; n[1] /= len; n[2] /= len; }
        else n[2] = 1;
    }
    /* angular coordinates: walk each fan counter-clockwise from the clockwise-most halfedge */
    for (v = 0; v < nv; v++) {
        int32_t start = c->topo.vertex_halfedge[v];
        double total = 0, scale;
        if (start < 0) continue;
        h = start;
        do {
            int32_t p = c->topo.twin[infl__design_prev(h)];
            c->angle_tail[h] = total;
            total += infl__design_corner_angle(x + 3 * v, x + 3 * infl__design_head(tri, h),
                                               x + 3 * tri[infl__design_prev(h)]);
            if (p < 0) break;
            h = p;
        } while (h != start);
        c->angle_sum[v] = total;
        scale = c->topo.vertex_on_boundary[v] ? 1.0 : (total > 0 ? 2 * INFL__DESIGN_PI / total : 1.0);
        if (scale != 1.0) {
            h = start;
            do {
                c->angle_tail[h] *= scale;
                h = c->topo.twin[infl__design_prev(h)];
            } while (h >= 0 && h != start);
        }
    }
    for (h = 0; h < nh; h++) {
        int32_t tw = c->topo.twin[h];
        if (tw >= 0) c->angle_head[h] = c->angle_tail[tw];
        else {
            int32_t hv = infl__design_head(tri, h), nx = infl__design_next(h);
            c->angle_head[h] = c->angle_tail[nx] + infl__design_corner_angle(x + 3 * hv, x + 3 * infl__design_head(tri, nx),
                                                                            x + 3 * tri[h]);
        }
        c->rho[h] = c->angle_head[h] + INFL__DESIGN_PI - c->angle_tail[h];
    }
    for (t = 0; t < nt; t++)
        c->holonomy[t] = infl__design_wrap_pi(c->rho[3 * t] + c->rho[3 * t + 1] + c->rho[3 * t + 2]);
    return INFL_OK;
}

/* Angle of the tangent projection of x relative to the fan of v, mapped piecewise
   linearly from true angles to angular coordinates. */
static int infl__design_direction_angle(const infl__design_connection *c, const infl_mesh *mesh, int32_t v,
                                        const double x[3], double *angle) {
    const double *n = c->vertex_normal + 3 * v, *p = mesh->vertices + 3 * v;
    const int32_t *tri = mesh->triangles;
    double e0[3], e1[3], len, xt[2], bx, prev_true = 0, prev_coord = 0;
    int32_t start = c->topo.vertex_halfedge[v], h, j;
    int boundary = c->topo.vertex_on_boundary[v];
    if (start < 0) return 0;
    {
        const double *q = mesh->vertices + 3 * infl__design_head(tri, start);
        double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        for (j = 0; j < 3; j++) e0[j] = d[j] - dn * n[j];
        len = sqrt(e0[0] * e0[0] + e0[1] * e0[1] + e0[2] * e0[2]);
        if (!(len > 0)) return 0;
        for (j = 0; j < 3; j++) e0[j] /= len;
        e1[0] = n[1] * e0[2] - n[2] * e0[1];
        e1[1] = n[2] * e0[0] - n[0] * e0[2];
        e1[2] = n[0] * e0[1] - n[1] * e0[0];
    }
    xt[0] = x[0] * e0[0] + x[1] * e0[1] + x[2] * e0[2];
    xt[1] = x[0] * e1[0] + x[1] * e1[1] + x[2] * e1[2];
    if (!(xt[0] * xt[0] + xt[1] * xt[1] > 0)) return 0;
    bx = atan2(xt[1], xt[0]);
    if (bx < 0) bx += 2 * INFL__DESIGN_PI;
    /* walk the fan: true (projected) angle of each next direction vs its coordinate */
    h = start;
    for (;;) {
        int32_t nxt = c->topo.twin[infl__design_prev(h)];
        const double *q = mesh->vertices + 3 * tri[infl__design_prev(h)];
        double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, tt, coord;
        tt = atan2(d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2], d[0] * e0[0] + d[1] * e0[1] + d[2] * e0[2]);
        if (tt < 0) tt += 2 * INFL__DESIGN_PI;
        if (nxt == start || (nxt < 0 && !boundary)) tt = 2 * INFL__DESIGN_PI;
        if (tt < prev_true) tt = prev_true; /* folded fans: keep monotone */
        coord = nxt >= 0 ? c->angle_tail[nxt] : c->angle_head[infl__design_prev(h)];
        if (nxt == start) coord = 2 * INFL__DESIGN_PI;
        if (bx <= tt) {
            double f = tt > prev_true ? (bx - prev_true) / (tt - prev_true) : 0;
            *angle = prev_coord + f * (coord - prev_coord);
            return 1;
        }
        prev_true = tt;
        prev_coord = coord;
        if (nxt < 0 || nxt == start) break;
        h = nxt;
    }
    /* outside the fan of a boundary vertex (whose coordinates are true angles): extrapolate
       from the nearer end of the fan */
    if (bx - prev_true < 2 * INFL__DESIGN_PI - bx) *angle = prev_coord + (bx - prev_true);
    else *angle = bx - 2 * INFL__DESIGN_PI;
    return 1;
}

int infl__design_line_angle_at_vertex(const infl__design_connection *c, const infl_mesh *mesh, int32_t v,
                                      const double x[3], double *angle) {
    double a;
    int r = infl__design_direction_angle(c, mesh, v, x, &a);
    if (r == 0) return 0;
    *angle = fmod(a, INFL__DESIGN_PI);
    if (*angle < 0) *angle += INFL__DESIGN_PI;
    return r;
}

infl_status infl__design_field_to_vertex_angles(infl_ctx *ctx, const infl__design_connection *c,
                                                const infl_mesh *mesh, int kind, const double *field,
                                                double rotate, double *angles) {
    int32_t v, t, nv = mesh->num_vertices, nt = mesh->num_triangles;
    const int32_t *tri = mesh->triangles;
    if (!field) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "field is NULL");
    if (kind == INFL_FIELD_VERTEX_ANGLE || kind == INFL_FIELD_VERTEX_VECTOR) {
        for (v = 0; v < nv; v++) {
            double x[3], a;
            if (kind == INFL_FIELD_VERTEX_ANGLE) {
                if (!isfinite(field[v]))
                    return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "field angle of vertex %d is not finite", v);
                x[0] = cos(field[v]); x[1] = sin(field[v]); x[2] = 0;
            } else {
                x[0] = field[3 * v]; x[1] = field[3 * v + 1]; x[2] = field[3 * v + 2];
                if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
                    return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "field vector of vertex %d is not finite", v);
            }
            if (!infl__design_line_angle_at_vertex(c, mesh, v, x, &a))
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "field at vertex %d has no component in the tangent plane", v);
            angles[v] = a + rotate;
        }
        return INFL_OK;
    }
    if (kind == INFL_FIELD_TRIANGLE_ANGLE || kind == INFL_FIELD_TRIANGLE_VECTOR) {
        double *acc = INFL__NEW(ctx, double, 2 * (size_t)nv);
        if (!acc) return infl__no_memory(ctx, "field");
        for (t = 0; t < nt; t++) {
            double x[3];
            int k;
            if (kind == INFL_FIELD_TRIANGLE_ANGLE) { x[0] = cos(field[t]); x[1] = sin(field[t]); x[2] = 0; }
            else { x[0] = field[3 * t]; x[1] = field[3 * t + 1]; x[2] = field[3 * t + 2]; }
            if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) {
                infl__free(ctx, acc);
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "field of triangle %d is not finite", t);
            }
            for (k = 0; k < 3; k++) {
                double a;
                v = tri[3 * t + k];
                if (infl__design_line_angle_at_vertex(c, mesh, v, x, &a)) {
                    acc[2 * v] += cos(2 * a);
                    acc[2 * v + 1] += sin(2 * a);
                }
            }
        }
        for (v = 0; v < nv; v++) {
            if (!(acc[2 * v] * acc[2 * v] + acc[2 * v + 1] * acc[2 * v + 1] > 0)) {
                infl__free(ctx, acc);
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "field: the triangle directions around vertex %d cancel", v);
            }
            angles[v] = 0.5 * atan2(acc[2 * v + 1], acc[2 * v]) + rotate;
        }
        infl__free(ctx, acc);
        return INFL_OK;
    }
    return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "unknown field kind %d", kind);
}

int32_t infl__design_line_field_branch(const infl__design_connection *c, const int32_t *tri, int32_t t,
                                       const double *angles) {
    double sum = 0;
    int k;
    for (k = 0; k < 3; k++) {
        int32_t h = 3 * t + k, a = tri[h], b = tri[infl__design_next(h)];
        sum += infl__design_wrap_pi(2 * angles[b] - 2 * angles[a] - 2 * c->rho[h]);
    }
    sum += 2 * c->holonomy[t];
    return (int32_t)lround(sum / (2 * INFL__DESIGN_PI));
}

/* Jacobi eigen-decomposition of a small symmetric k x k matrix h (destroyed): eigenvalues
   ascending in lam, eigenvectors the columns of w (row-major k x k). */
static void infl__design_small_eigen(int k, double *h, double *lam, double *w) {
    int i, j, p, q, sweep;
    for (i = 0; i < k * k; i++) w[i] = (i % (k + 1) == 0) ? 1 : 0;
    for (sweep = 0; sweep < 60; sweep++) {
        double off = 0, diag = 0;
        for (i = 0; i < k; i++)
            for (j = 0; j < k; j++) {
                if (i == j) diag += h[i * k + j] * h[i * k + j];
                else off += h[i * k + j] * h[i * k + j];
            }
        if (off <= 1e-32 * diag || off == 0) break;
        for (p = 0; p < k; p++)
            for (q = p + 1; q < k; q++) {
                double apq = h[p * k + q], theta, t, c, sn;
                if (apq == 0) continue;
                theta = (h[q * k + q] - h[p * k + p]) / (2 * apq);
                t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
                c = 1 / sqrt(t * t + 1);
                sn = t * c;
                for (i = 0; i < k; i++) { /* columns p, q */
                    double hip = h[i * k + p], hiq = h[i * k + q];
                    h[i * k + p] = c * hip - sn * hiq;
                    h[i * k + q] = sn * hip + c * hiq;
                }
                for (i = 0; i < k; i++) { /* rows p, q */
                    double hpi = h[p * k + i], hqi = h[q * k + i];
                    h[p * k + i] = c * hpi - sn * hqi;
                    h[q * k + i] = sn * hpi + c * hqi;
                }
                for (i = 0; i < k; i++) {
                    double wip = w[i * k + p], wiq = w[i * k + q];
                    w[i * k + p] = c * wip - sn * wiq;
                    w[i * k + q] = sn * wip + c * wiq;
                }
            }
    }
    for (i = 0; i < k; i++) lam[i] = h[i * k + i];
    for (i = 0; i < k; i++) { /* selection sort ascending, columns with them */
        int m = i;
        for (j = i + 1; j < k; j++)
            if (lam[j] < lam[m]) m = j;
        if (m != i) {
            double tmp = lam[i];
            lam[i] = lam[m];
            lam[m] = tmp;
            for (j = 0; j < k; j++) { tmp = w[j * k + i]; w[j * k + i] = w[j * k + m]; w[j * k + m] = tmp; }
        }
    }
}

#define INFL__DESIGN_BLOCK 4

/* Subspace (block inverse) iteration with Rayleigh-Ritz: the first Ritz vector converges
   at the rate mu_1 / mu_(block+1), so pairs of (near-)equal eigenvalues (the complex
   structure of a connection Laplacian) do not slow it down. */
infl_status infl__design_smallest_eigen(infl_ctx *ctx, const infl_sparse *a, const double *b, int max_iter,
                                        double tol, uint64_t seed, double *x, infl__design_eigen_result *res) {
    int32_t n = a->num_rows, i;
    int64_t p;
    int k = n >= 4 * INFL__DESIGN_BLOCK ? INFL__DESIGN_BLOCK : 1, c, d;
    double *y = NULL, *ay = NULL, *bx = NULL, scale = 0, mu = 0, rnorm = INFINITY;
    double h[INFL__DESIGN_BLOCK * INFL__DESIGN_BLOCK], w[INFL__DESIGN_BLOCK * INFL__DESIGN_BLOCK], lam[INFL__DESIGN_BLOCK];
    infl_cholesky *chol = NULL;
    infl__rng rng;
    infl_status st;
    memset(res, 0, sizeof *res);
    y = INFL__NEW(ctx, double, (size_t)n * k);
    ay = INFL__NEW(ctx, double, (size_t)n * k);
    bx = INFL__NEW(ctx, double, (size_t)n * k);
    if (!y || !ay || !bx) { st = infl__no_memory(ctx, "inverse iteration"); goto done; }
    for (i = 0; i < n; i++)
        for (p = a->col_ptr[i]; p < a->col_ptr[i + 1]; p++)
            if (a->row_index[p] == i) scale = fmax(scale, a->values[p] / b[i]);
    st = infl__design_factor(ctx, a, 0.0, &chol);
    if (st != INFL_OK) goto done;
    infl__rng_seed(&rng, seed);
    for (i = 0; i < n * k; i++) y[i] = infl__rng_uniform(&rng) - 0.5;
    for (res->iterations = 0; res->iterations < max_iter;) {
        double r2 = 0;
        for (c = 0; c < k; c++)
            for (i = 0; i < n; i++) bx[(size_t)c * n + i] = b[i] * y[(size_t)c * n + i];
        st = infl_cholesky_solve(ctx, chol, k, bx, y);
        if (st != INFL_OK) goto done;
        res->iterations++;
        /* B-orthonormalize the columns (modified Gram-Schmidt, twice) */
        for (c = 0; c < k; c++) {
            double *yc = y + (size_t)c * n, norm = 0;
            int pass;
            for (pass = 0; pass < 2; pass++)
                for (d = 0; d < c; d++) {
                    double *yd = y + (size_t)d * n, dot = 0;
                    for (i = 0; i < n; i++) dot += yd[i] * b[i] * yc[i];
                    for (i = 0; i < n; i++) yc[i] -= dot * yd[i];
                }
            for (i = 0; i < n; i++) norm += b[i] * yc[i] * yc[i];
            norm = sqrt(norm);
            if (!(norm > 0) || !isfinite(norm)) {
                if (c == 0) {
                    st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "inverse iteration broke down (norm %g)", norm);
                    goto done;
                }
                for (i = 0; i < n; i++) yc[i] = infl__rng_uniform(&rng) - 0.5; /* refresh a lost direction */
                c--;
                continue;
            }
            for (i = 0; i < n; i++) yc[i] /= norm;
        }
        /* Rayleigh-Ritz */
        for (c = 0; c < k; c++) infl_sparse_matvec(a, y + (size_t)c * n, ay + (size_t)c * n);
        for (c = 0; c < k; c++)
            for (d = 0; d < k; d++) {
                double dot = 0;
                for (i = 0; i < n; i++) dot += y[(size_t)c * n + i] * ay[(size_t)d * n + i];
                h[c * k + d] = dot;
            }
        for (c = 0; c < k; c++)
            for (d = c + 1; d < k; d++) h[c * k + d] = h[d * k + c] = 0.5 * (h[c * k + d] + h[d * k + c]);
        infl__design_small_eigen(k, h, lam, w);
        /* rotate the block (y <- y W) and its image (ay <- ay W) */
        for (i = 0; i < n; i++) {
            double row[INFL__DESIGN_BLOCK], arow[INFL__DESIGN_BLOCK];
            for (c = 0; c < k; c++) {
                double sy = 0, say = 0;
                for (d = 0; d < k; d++) {
                    sy += y[(size_t)d * n + i] * w[d * k + c];
                    say += ay[(size_t)d * n + i] * w[d * k + c];
                }
                row[c] = sy;
                arow[c] = say;
            }
            for (c = 0; c < k; c++) { y[(size_t)c * n + i] = row[c]; ay[(size_t)c * n + i] = arow[c]; }
        }
        mu = lam[0];
        for (i = 0; i < n; i++) {
            double r = ay[i] - mu * b[i] * y[i];
            r2 += r * r / b[i];
        }
        rnorm = sqrt(r2) / (scale > 0 ? scale : 1);
        if (rnorm <= tol) { res->converged = 1; break; }
        if ((res->iterations & 7) == 0) {
            st = infl__progress(ctx, "eigenvector", (double)res->iterations / max_iter);
            if (st != INFL_OK) goto done;
        }
    }
    memcpy(x, y, sizeof(double) * (size_t)n);
    res->eigenvalue = mu;
    res->residual = rnorm;
done:
    infl_cholesky_free(ctx, chol);
    infl__free(ctx, y);
    infl__free(ctx, ay);
    infl__free(ctx, bx);
    return st;
}
