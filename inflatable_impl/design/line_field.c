/* design — smoothest line field (Knöppel, Crane, Pinkall, Schröder 2013, n = 2):
   z_v = e^{2 i phi_v}, energy sum_edges w_ij |z_j - e^{2 i rho_ij} z_i|^2 (cotangent
   weights). With boundary alignment, boundary vertices hold the boundary tangent and
   the interior solves one Dirichlet problem; otherwise the smallest eigenvector. */
#include "design.h"

void infl_line_field_defaults(infl_line_field_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->align_boundary = 1;
    opts->max_iterations = 300;
    opts->tolerance = 1e-7;
    opts->seed = 1234567;
}

/* Edge weight 1/2 (cot a + cot b) with cot clamped to >= 0 (positive connection Laplacian). */
static double infl__design_edge_weight(const infl__design_connection *c, int32_t e, const int32_t *skip_face) {
    double w = 0;
    int s;
    for (s = 0; s < 2; s++) {
        int32_t h = c->topo.edge_halfedge[2 * e + s];
        if (h < 0 || (skip_face && skip_face[h / 3])) continue;
        w += 0.5 * fmax(c->cot[h], 1e-7);
    }
    return w;
}

infl_status infl_line_field_smoothest(infl_ctx *ctx, const infl_mesh *mesh, const infl_line_field_opts *opts,
                                      double *vertex_vectors) {
    infl_line_field_opts o;
    infl__design_connection c;
    infl_status st;
    int32_t nv, e, v, n, *dof = NULL, *rows = NULL, *cols = NULL;
    double *vals = NULL, *z = NULL, *rhs = NULL, *mass = NULL;
    int64_t count = 0;
    int fixed_boundary;
    infl_sparse a;
    const int32_t *tri;
    memset(&a, 0, sizeof a);
    if (!vertex_vectors) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "line field: output is NULL");
    if (opts) o = *opts;
    else infl_line_field_defaults(&o);
    st = infl__design_connection_build(ctx, mesh, &c);
    if (st != INFL_OK) return st;
    nv = mesh->num_vertices;
    tri = mesh->triangles;
    fixed_boundary = o.align_boundary && c.topo.num_boundary_loops > 0;
    dof = INFL__NEW(ctx, int32_t, nv);
    z = INFL__NEW(ctx, double, 2 * (size_t)nv);
    rhs = INFL__NEW(ctx, double, 2 * (size_t)nv);
    mass = INFL__NEW(ctx, double, 2 * (size_t)nv);
    rows = INFL__NEW(ctx, int32_t, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    cols = INFL__NEW(ctx, int32_t, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    vals = INFL__NEW(ctx, double, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    if (!dof || !z || !rhs || !mass || !rows || !cols || !vals) { st = infl__no_memory(ctx, "line field"); goto done; }
    n = 0;
    for (v = 0; v < nv; v++) {
        if (fixed_boundary && c.topo.vertex_on_boundary[v]) {
            double ang = c.angle_sum[v] - INFL__DESIGN_PI; /* 2 x tangent angle (Theta - pi) / 2 */
            dof[v] = -1;
            z[2 * v] = cos(ang);
            z[2 * v + 1] = sin(ang);
        } else {
            dof[v] = n++;
        }
    }
    if (n == 0) goto write_out;
    for (v = 0; v < nv; v++)
        if (dof[v] >= 0) {
            mass[2 * dof[v]] = mass[2 * dof[v] + 1] = c.vertex_area[v];
        }
    for (e = 0; e < c.topo.num_edges; e++) {
        int32_t h = c.topo.edge_halfedge[2 * e], i = tri[h], j = infl__design_head(tri, h);
        double w = infl__design_edge_weight(&c, e, NULL), cs = cos(2 * c.rho[h]), sn = sin(2 * c.rho[h]);
        double m[4] = {cs, -sn, sn, cs}; /* z_j ~ R z_i */
        int r, q;
        for (q = 0; q < 2; q++) {
            int32_t vv = q == 0 ? i : j;
            if (dof[vv] < 0) continue;
            for (r = 0; r < 2; r++) {
                rows[count] = 2 * dof[vv] + r; cols[count] = 2 * dof[vv] + r; vals[count] = w; count++;
            }
        }
        /* off-diagonal block A[j][i] = -w M */
        for (r = 0; r < 2; r++)
            for (q = 0; q < 2; q++) {
                double val = -w * m[2 * r + q];
                if (dof[i] >= 0 && dof[j] >= 0) {
                    int32_t rr = 2 * dof[j] + r, cc = 2 * dof[i] + q;
                    if (rr >= cc) { rows[count] = rr; cols[count] = cc; }
                    else { rows[count] = cc; cols[count] = rr; }
                    vals[count] = val;
                    count++;
                } else if (dof[j] >= 0) {
                    rhs[2 * dof[j] + r] -= val * z[2 * i + q];
                } else if (dof[i] >= 0) {
                    rhs[2 * dof[i] + q] -= val * z[2 * j + r];
                }
            }
    }
    if (!fixed_boundary) {
        /* shift by 1e-8 of the spectral scale times the mass: same eigenvectors, definite */
        double sc = 0;
        int64_t k;
        for (k = 0; k < count; k++)
            if (rows[k] == cols[k]) sc = fmax(sc, vals[k] / mass[rows[k]]);
        for (v = 0; v < 2 * n; v++) {
            rows[count] = v; cols[count] = v; vals[count] = 1e-8 * sc * mass[v]; count++;
        }
    }
    st = infl_sparse_from_triplets(ctx, 2 * n, 2 * n, count, rows, cols, vals, 1, &a);
    if (st != INFL_OK) goto done;
    if (fixed_boundary) {
        infl_cholesky *chol = NULL;
        st = infl__design_factor(ctx, &a, 0.0, &chol);
        if (st == INFL_OK) st = infl_cholesky_solve(ctx, chol, 1, rhs, rhs);
        infl_cholesky_free(ctx, chol);
        if (st != INFL_OK) goto done;
    } else {
        infl__design_eigen_result er;
        st = infl__design_smallest_eigen(ctx, &a, mass, o.max_iterations, o.tolerance, o.seed, rhs, &er);
        if (st != INFL_OK) goto done;
    }
    for (v = 0; v < nv; v++)
        if (dof[v] >= 0) { z[2 * v] = rhs[2 * dof[v]]; z[2 * v + 1] = rhs[2 * dof[v] + 1]; }
write_out:
    /* angle coordinate -> 3D vector: direction at coordinate a interpolated inside its wedge */
    for (v = 0; v < nv; v++) {
        double ang = 0.5 * atan2(z[2 * v + 1], z[2 * v]), *out = vertex_vectors + 3 * v;
        int32_t start = c.topo.vertex_halfedge[v], h = start;
        const double *p = mesh->vertices + 3 * v;
        out[0] = out[1] = out[2] = 0;
        if (start < 0) continue;
        if (ang < 0) ang += INFL__DESIGN_PI;
        for (int pass = 0; pass < 2; pass++, ang += INFL__DESIGN_PI) {
            int done_v = 0;
            h = start;
            for (;;) {
                int32_t nxt = c.topo.twin[infl__design_prev(h)];
                double a0 = c.angle_tail[h], a1 = nxt >= 0 ? c.angle_tail[nxt] : c.angle_head[infl__design_prev(h)];
                if (nxt == start) a1 = 2 * INFL__DESIGN_PI;
                if (ang >= a0 && ang <= a1 && a1 > a0) {
                    /* rotate the edge direction within the triangle's plane */
                    const double *q0 = mesh->vertices + 3 * infl__design_head(tri, h),
                                 *q1 = mesh->vertices + 3 * tri[infl__design_prev(h)];
                    double d0[3] = {q0[0] - p[0], q0[1] - p[1], q0[2] - p[2]}, d1[3] = {q1[0] - p[0], q1[1] - p[1], q1[2] - p[2]};
                    double l0 = sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2]), b[3], bl, cor, f, th;
                    double dd = 0;
                    int k;
                    for (k = 0; k < 3; k++) { d0[k] /= l0; dd += d0[k] * d1[k]; }
                    for (k = 0; k < 3; k++) b[k] = d1[k] - dd * d0[k];
                    bl = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
                    for (k = 0; k < 3; k++) b[k] /= bl;
                    cor = atan2(bl, dd);
                    f = (ang - a0) / (a1 - a0);
                    th = f * cor;
                    for (k = 0; k < 3; k++) out[k] = cos(th) * d0[k] + sin(th) * b[k];
                    done_v = 1;
                    break;
                }
                if (nxt < 0 || nxt == start) break;
                h = nxt;
            }
            if (done_v) break;
        }
        if (out[0] == 0 && out[1] == 0 && out[2] == 0) {
            /* boundary vertex, direction outside its fan: the vertex tangent plane, true angles */
            const double *nrm = c.vertex_normal + 3 * v, *q = mesh->vertices + 3 * infl__design_head(tri, start);
            double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, dn = d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2], e1[3], len;
            int k;
            ang -= 2 * INFL__DESIGN_PI; /* undo the two passes */
            for (k = 0; k < 3; k++) d[k] -= dn * nrm[k];
            len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (k = 0; k < 3; k++) d[k] /= len;
            e1[0] = nrm[1] * d[2] - nrm[2] * d[1];
            e1[1] = nrm[2] * d[0] - nrm[0] * d[2];
            e1[2] = nrm[0] * d[1] - nrm[1] * d[0];
            for (k = 0; k < 3; k++) out[k] = cos(ang) * d[k] + sin(ang) * e1[k];
        }
    }
done:
    infl_sparse_free(ctx, &a);
    infl__free(ctx, dof);
    infl__free(ctx, z);
    infl__free(ctx, rhs);
    infl__free(ctx, mass);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__design_connection_free(ctx, &c);
    return st;
}
