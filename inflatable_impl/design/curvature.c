/* design — per-triangle shape operator, principal curvatures and directions
   (paper §8.1.2): a per-vertex shape operator from a quadric fitted to the k-ring
   (after Panozzo, Puppo, Rocca 2010), averaged onto each triangle in the triangle's
   tangent basis, then eigen-decomposed. */
#include "design.h"

void infl_curvature_defaults(infl_curvature_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->rings = 2;
}

void infl_curvature_free(infl_ctx *ctx, infl_curvature *c) {
    if (!c) return;
    infl__free(ctx, c->vertex_normal);
    infl__free(ctx, c->vertex_k);
    infl__free(ctx, c->vertex_dir);
    infl__free(ctx, c->triangle_shape_operator);
    infl__free(ctx, c->triangle_k);
    infl__free(ctx, c->triangle_dir);
    memset(c, 0, sizeof *c);
}

/* Solve the n x n system m x = b (Gaussian elimination, partial pivoting); 0 if singular. */
static int infl__design_dense_solve(int n, double *m, double *b) {
    int i, j, k;
    double scale = 0;
    for (i = 0; i < n * n; i++) scale = fmax(scale, fabs(m[i]));
    if (!(scale > 0)) return 0;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++)
            if (fabs(m[i * n + k]) > fabs(m[p * n + k])) p = i;
        if (!(fabs(m[p * n + k]) > 1e-12 * scale)) return 0;
        if (p != k) {
            for (j = 0; j < n; j++) {
                double tmp = m[k * n + j];
                m[k * n + j] = m[p * n + j];
                m[p * n + j] = tmp;
            }
            { double tmp = b[k]; b[k] = b[p]; b[p] = tmp; }
        }
        for (i = k + 1; i < n; i++) {
            double f = m[i * n + k] / m[k * n + k];
            for (j = k; j < n; j++) m[i * n + j] -= f * m[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (j = k + 1; j < n; j++) s -= m[k * n + j] * b[j];
        b[k] = s / m[k * n + k];
    }
    return 1;
}

static void infl__design_perp_basis(const double n[3], double t1[3], double t2[3]) {
    double a[3] = {1, 0, 0}, d, len;
    int k;
    if (fabs(n[0]) > 0.6) { a[0] = 0; a[1] = 1; }
    d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    for (k = 0; k < 3; k++) t1[k] = a[k] - d * n[k];
    len = sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
    for (k = 0; k < 3; k++) t1[k] /= len;
    t2[0] = n[1] * t1[2] - n[2] * t1[1];
    t2[1] = n[2] * t1[0] - n[0] * t1[2];
    t2[2] = n[0] * t1[1] - n[1] * t1[0];
}

/* Fit z = a x^2 + b xy + c y^2 + d x + e y (through the vertex) in the frame (t1, t2, n)
   and return the shape operator as a symmetric 3x3 tensor in world coordinates,
   sign: positive where the surface bends away from the normal. normal_out: the fitted
   surface's normal. Returns 0 when the fit is singular. */
static int infl__design_quadric_shape(const double *p, const double *pts, int32_t count, const double n[3],
                                      double shape[9], double normal_out[3]) {
    double t1[3], t2[3], m[25], rhs[5], coef[5], radius = 0, w, ff[4], inv[4], sf[4], r[6], tmp[6];
    double s3[9], frame[9];
    int32_t i;
    int j, k, unknowns = 5;
    infl__design_perp_basis(n, t1, t2);
    for (i = 0; i < count; i++) {
        const double *q = pts + 3 * i;
        double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
        radius += sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (count < 3 || !(radius > 0)) return 0;
    radius /= (double)count;
    for (;;) {
        memset(m, 0, sizeof m);
        memset(rhs, 0, sizeof rhs);
        for (i = 0; i < count; i++) {
            const double *q = pts + 3 * i;
            double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
            double x = (d[0] * t1[0] + d[1] * t1[1] + d[2] * t1[2]) / radius;
            double y = (d[0] * t2[0] + d[1] * t2[1] + d[2] * t2[2]) / radius;
            double z = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / radius;
            double row[5] = {x * x, x * y, y * y, x, y};
            for (j = 0; j < unknowns; j++) {
                for (k = 0; k < unknowns; k++) m[j * unknowns + k] += row[j] * row[k];
                rhs[j] += row[j] * z;
            }
        }
        if (unknowns == 5 && count < 6) { unknowns = 3; continue; }
        if (infl__design_dense_solve(unknowns, m, rhs)) break;
        if (unknowns == 3) return 0;
        unknowns = 3;
    }
    for (j = 0; j < 5; j++) coef[j] = j < unknowns ? rhs[j] : 0;
    /* back to unscaled: z = a x^2 ... with a = a'/radius; d, e unchanged */
    {
        double a = coef[0] / radius, b = coef[1] / radius, c = coef[2] / radius, dd = coef[3], ee = coef[4];
        double ii[4];
        w = sqrt(1 + dd * dd + ee * ee);
        ff[0] = 1 + dd * dd; ff[1] = dd * ee; ff[2] = dd * ee; ff[3] = 1 + ee * ee;
        ii[0] = 2 * a / w; ii[1] = b / w; ii[2] = b / w; ii[3] = 2 * c / w;
        if (!infl__sd_inverse2(ff, inv)) return 0;
        /* S3 = -R I^-1 II I^-1 R^T, R = [r_x r_y] = [[1,0],[0,1],[d,e]] (local frame) */
        infl__sd_mul2(inv, ii, tmp);
        infl__sd_mul2(tmp, inv, sf);
        r[0] = 1; r[1] = 0; r[2] = 0; r[3] = 1; r[4] = dd; r[5] = ee;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double s = 0;
                int x, y;
                for (x = 0; x < 2; x++)
                    for (y = 0; y < 2; y++) s += r[2 * j + x] * sf[2 * x + y] * r[2 * k + y];
                s3[3 * j + k] = -s;
            }
        for (k = 0; k < 3; k++) {
            frame[3 * k + 0] = t1[k];
            frame[3 * k + 1] = t2[k];
            frame[3 * k + 2] = n[k];
        }
        /* world = F s3 F^T */
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double s = 0;
                int x, y;
                for (x = 0; x < 3; x++)
                    for (y = 0; y < 3; y++) s += frame[3 * j + x] * s3[3 * x + y] * frame[3 * k + y];
                shape[3 * j + k] = s;
            }
        for (k = 0; k < 3; k++) normal_out[k] = (-dd * t1[k] - ee * t2[k] + n[k]) / w;
    }
    return 1;
}

infl_status infl_curvature_compute(infl_ctx *ctx, const infl_mesh *mesh, const infl_curvature_opts *opts,
                                   infl_curvature *out) {
    infl_curvature_opts o;
    infl__design_topology topo;
    infl_curvature c;
    infl_status st;
    int32_t nv, nt, v, t, *stamp = NULL, *queue = NULL;
    double *shape = NULL, *pts = NULL;
    const int32_t *tri;
    memset(out, 0, sizeof *out);
    if (opts) o = *opts;
    else infl_curvature_defaults(&o);
    if (o.rings < 1 || o.rings > 10)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "curvature: rings = %d (1 ... 10)", o.rings);
    st = infl__design_topology_build(ctx, mesh, &topo);
    if (st != INFL_OK) return st;
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    tri = mesh->triangles;
    memset(&c, 0, sizeof c);
    c.num_vertices = nv;
    c.num_triangles = nt;
    c.vertex_normal = INFL__NEW(ctx, double, 3 * (size_t)nv);
    c.vertex_k = INFL__NEW(ctx, double, 2 * (size_t)nv);
    c.vertex_dir = INFL__NEW(ctx, double, 6 * (size_t)nv);
    c.triangle_shape_operator = INFL__NEW(ctx, double, 4 * (size_t)nt);
    c.triangle_k = INFL__NEW(ctx, double, 2 * (size_t)nt);
    c.triangle_dir = INFL__NEW(ctx, double, 6 * (size_t)nt);
    shape = INFL__NEW(ctx, double, 9 * (size_t)nv);
    stamp = INFL__NEW(ctx, int32_t, nv);
    queue = INFL__NEW(ctx, int32_t, nv);
    pts = INFL__NEW(ctx, double, 3 * (size_t)nv);
    if (!c.vertex_normal || !c.vertex_k || !c.vertex_dir || !c.triangle_shape_operator || !c.triangle_k ||
        !c.triangle_dir || !shape || !stamp || !queue || !pts) {
        st = infl__no_memory(ctx, "curvature");
        goto done;
    }
    /* area-weighted vertex normals */
    for (t = 0; t < nt; t++) {
        const double *p0 = mesh->vertices + 3 * tri[3 * t], *p1 = mesh->vertices + 3 * tri[3 * t + 1],
                     *p2 = mesh->vertices + 3 * tri[3 * t + 2];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        int k, j;
        for (k = 0; k < 3; k++)
            for (j = 0; j < 3; j++) c.vertex_normal[3 * tri[3 * t + k] + j] += nn[j];
    }
    for (v = 0; v < nv; v++) {
        double *n = c.vertex_normal + 3 * v, len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0) { n[0] /= len; n[1] /= len; n[2] /= len; }
        else n[2] = 1;
        stamp[v] = -1;
    }
    for (v = 0; v < nv; v++) {
        int32_t head = 0, tail = 0, ring_end, ring, count = 0, h0;
        int rings = o.rings;
        double fitted_n[3], g1[3], g2[3], s2[3], lambda[2], q[4];
        int j, k;
        if (topo.vertex_halfedge[v] < 0) continue;
        queue[tail++] = v;
        stamp[v] = v;
        for (ring = 0; ring < 10 && head < tail; ring++) {
            ring_end = tail;
            while (head < ring_end) {
                int32_t u = queue[head++], h;
                h0 = topo.vertex_halfedge[u];
                h = h0;
                do {
                    int32_t a = tri[infl__design_next(h)], b = tri[infl__design_prev(h)], p;
                    if (stamp[a] != v) { stamp[a] = v; queue[tail++] = a; }
                    if (stamp[b] != v) { stamp[b] = v; queue[tail++] = b; }
                    p = topo.twin[infl__design_prev(h)];
                    if (p < 0) break;
                    h = p;
                } while (h != h0);
            }
            if (ring + 1 >= rings && tail - 1 >= 8) break;
        }
        for (j = 1; j < tail; j++) {
            for (k = 0; k < 3; k++) pts[3 * count + k] = mesh->vertices[3 * queue[j] + k];
            count++;
        }
        if (!infl__design_quadric_shape(mesh->vertices + 3 * v, pts, count, c.vertex_normal + 3 * v,
                                        shape + 9 * v, fitted_n)) {
            memset(shape + 9 * v, 0, 9 * sizeof(double));
            memcpy(fitted_n, c.vertex_normal + 3 * v, sizeof fitted_n);
        }
        memcpy(c.vertex_normal + 3 * v, fitted_n, sizeof fitted_n);
        infl__design_perp_basis(fitted_n, g1, g2);
        {
            const double *S = shape + 9 * v;
            double Sg1[3], Sg2[3];
            for (j = 0; j < 3; j++) {
                Sg1[j] = S[3 * j] * g1[0] + S[3 * j + 1] * g1[1] + S[3 * j + 2] * g1[2];
                Sg2[j] = S[3 * j] * g2[0] + S[3 * j + 1] * g2[1] + S[3 * j + 2] * g2[2];
            }
            s2[0] = g1[0] * Sg1[0] + g1[1] * Sg1[1] + g1[2] * Sg1[2];
            s2[1] = g1[0] * Sg2[0] + g1[1] * Sg2[1] + g1[2] * Sg2[2];
            s2[2] = g2[0] * Sg2[0] + g2[1] * Sg2[1] + g2[2] * Sg2[2];
        }
        infl__sd_sym2_eigen(s2[0], s2[1], s2[2], lambda, q);
        c.vertex_k[2 * v] = lambda[0];
        c.vertex_k[2 * v + 1] = lambda[1];
        for (k = 0; k < 3; k++) {
            c.vertex_dir[6 * v + k] = q[0] * g1[k] + q[2] * g2[k];
            c.vertex_dir[6 * v + 3 + k] = q[1] * g1[k] + q[3] * g2[k];
        }
    }
    /* average onto triangles in their tangent basis */
    for (t = 0; t < nt; t++) {
        double basis[6], grad[6], s2[4] = {0, 0, 0, 0}, lambda[2], q[4];
        int corner, x, y, k;
        infl__design_triangle_frame(mesh->vertices, tri, t, basis, grad);
        for (corner = 0; corner < 3; corner++) {
            const double *S = shape + 9 * tri[3 * t + corner];
            for (x = 0; x < 2; x++)
                for (y = 0; y < 2; y++) {
                    double s = 0;
                    int j, l;
                    for (j = 0; j < 3; j++)
                        for (l = 0; l < 3; l++) s += basis[3 * x + j] * S[3 * j + l] * basis[3 * y + l];
                    s2[2 * x + y] += s / 3;
                }
        }
        s2[1] = s2[2] = 0.5 * (s2[1] + s2[2]);
        memcpy(c.triangle_shape_operator + 4 * t, s2, sizeof s2);
        infl__sd_sym2_eigen(s2[0], s2[1], s2[3], lambda, q);
        c.triangle_k[2 * t] = lambda[0];
        c.triangle_k[2 * t + 1] = lambda[1];
        for (k = 0; k < 3; k++) {
            c.triangle_dir[6 * t + k] = q[0] * basis[k] + q[2] * basis[3 + k];
            c.triangle_dir[6 * t + 3 + k] = q[1] * basis[k] + q[3] * basis[3 + k];
        }
    }
    *out = c;
    memset(&c, 0, sizeof c);
done:
    infl_curvature_free(ctx, &c);
    infl__free(ctx, shape);
    infl__free(ctx, stamp);
    infl__free(ctx, queue);
    infl__free(ctx, pts);
    infl__design_topology_free(ctx, &topo);
    return st;
}
