/* design — least-squares conformal map (Lévy, Petitjean, Ray, Maillot 2002), the
   initialization of the flattening (paper §8.1.1). Per triangle the residual
   r = grad u - R grad v (R the rotation by -90 degrees) vanishes exactly for
   orientation-preserving conformal maps; E = sum_t A_t |r_t|^2 is minimized with
   two vertices pinned (which leaves the rest of the boundary free), solved with one
   sparse Cholesky factorization. */
#include "design.h"

void infl_lscm_defaults(infl_lscm_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->pin[0] = opts->pin[1] = -1;
    opts->rescale_area = 1;
}

static double infl__design_dist3(const double *a, const double *b) {
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Two boundary vertices far apart: the farthest from the first boundary vertex, then
   the farthest from that one (3D distances). */
static void infl__design_lscm_auto_pins(const infl_mesh *mesh, const infl__design_topology *topo, int32_t pin[2]) {
    int32_t nb = topo->loop_start[topo->num_boundary_loops], i, a, b;
    double best = -1;
    const int32_t *tri = mesh->triangles;
    if (nb == 0) { pin[0] = 0; pin[1] = mesh->num_vertices > 1 ? 1 : 0; return; }
    a = infl__design_tail(tri, topo->loop_halfedges[0]);
    b = a;
    for (i = 0; i < nb; i++) {
        int32_t v = infl__design_tail(tri, topo->loop_halfedges[i]);
        double d = infl__design_dist3(mesh->vertices + 3 * a, mesh->vertices + 3 * v);
        if (d > best) { best = d; b = v; }
    }
    a = b;
    best = -1;
    for (i = 0; i < nb; i++) {
        int32_t v = infl__design_tail(tri, topo->loop_halfedges[i]);
        double d = infl__design_dist3(mesh->vertices + 3 * a, mesh->vertices + 3 * v);
        if (d > best) { best = d; b = v; }
    }
    pin[0] = a < b ? a : b;
    pin[1] = a < b ? b : a;
}

infl_status infl_lscm(infl_ctx *ctx, const infl_mesh *mesh, const infl_lscm_opts *opts, double *uv) {
    infl_lscm_opts o;
    infl__design_topology topo;
    infl_status st;
    int32_t nv, nt, t, pin[2], *free_index = NULL, *rows = NULL, *cols = NULL, nfree, d;
    double *vals = NULL, *rhs = NULL, *xfull = NULL;
    int64_t count = 0;
    infl_sparse k_ff;
    infl_cholesky *chol = NULL;
    const int32_t *tri;
    memset(&k_ff, 0, sizeof k_ff);
    if (!uv) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lscm: uv output is NULL");
    if (opts) o = *opts;
    else infl_lscm_defaults(&o);
    st = infl__design_topology_build(ctx, mesh, &topo);
    if (st != INFL_OK) return st;
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    tri = mesh->triangles;
    if (topo.num_components != 1) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lscm: mesh has %d components (needs 1)", topo.num_components);
        goto done;
    }
    if (o.pin[0] < 0 || o.pin[1] < 0) infl__design_lscm_auto_pins(mesh, &topo, pin);
    else { pin[0] = o.pin[0]; pin[1] = o.pin[1]; }
    if (pin[0] >= nv || pin[1] >= nv || pin[0] == pin[1] ||
        !(infl__design_dist3(mesh->vertices + 3 * pin[0], mesh->vertices + 3 * pin[1]) > 0)) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lscm: pinned vertices %d and %d must be distinct points",
                         pin[0], pin[1]);
        goto done;
    }
    free_index = INFL__NEW(ctx, int32_t, 2 * (size_t)nv);
    xfull = INFL__NEW(ctx, double, 2 * (size_t)nv);
    rows = INFL__NEW(ctx, int32_t, 36 * (size_t)nt);
    cols = INFL__NEW(ctx, int32_t, 36 * (size_t)nt);
    vals = INFL__NEW(ctx, double, 36 * (size_t)nt);
    rhs = INFL__NEW(ctx, double, 2 * (size_t)nv);
    if (!free_index || !xfull || !rows || !cols || !vals || !rhs) { st = infl__no_memory(ctx, "lscm"); goto done; }
    nfree = 0;
    for (d = 0; d < 2 * nv; d++) {
        int32_t v = d % nv;
        free_index[d] = (v == pin[0] || v == pin[1]) ? -1 : nfree++;
    }
    /* x layout: u_v = x[v], v_v = x[nv + v] */
    xfull[pin[0]] = 0;
    xfull[nv + pin[0]] = 0;
    xfull[pin[1]] = infl__design_dist3(mesh->vertices + 3 * pin[0], mesh->vertices + 3 * pin[1]);
    xfull[nv + pin[1]] = 0;
    for (t = 0; t < nt; t++) {
        double basis[6], grad[6], c[12], area;
        int32_t dof[6];
        int a, b, k;
        area = infl__design_triangle_frame(mesh->vertices, tri, t, basis, grad);
        if (!(area > 0)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lscm: triangle %d has zero area", t);
            goto done;
        }
        /* residual rows: r0 = gx.u - gy.v, r1 = gy.u + gx.v */
        for (k = 0; k < 3; k++) {
            c[k] = grad[k];            c[3 + k] = -grad[3 + k];
            c[6 + k] = grad[3 + k];    c[9 + k] = grad[k];
            dof[k] = tri[3 * t + k];
            dof[3 + k] = nv + tri[3 * t + k];
        }
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) {
                int32_t fa = free_index[dof[a]], fb = free_index[dof[b]];
                double q = area * (c[a] * c[b] + c[6 + a] * c[6 + b]);
                if (fa >= 0 && fb >= 0) {
                    if (fa >= fb) {
                        rows[count] = fa;
                        cols[count] = fb;
                        vals[count] = q;
                        count++;
                    }
                } else if (fa >= 0) {
                    rhs[fa] -= q * xfull[dof[b]];
                }
            }
    }
    st = infl_sparse_from_triplets(ctx, nfree, nfree, count, rows, cols, vals, 1, &k_ff);
    if (st != INFL_OK) goto done;
    st = infl__design_factor(ctx, &k_ff, 0.0, &chol);
    if (st != INFL_OK) {
        st = infl__error(ctx, st, "lscm: the conformal system is singular (%s)", infl_ctx_message(ctx));
        goto done;
    }
    st = infl_cholesky_solve(ctx, chol, 1, rhs, rhs);
    if (st != INFL_OK) goto done;
    for (d = 0; d < 2 * nv; d++)
        if (free_index[d] >= 0) xfull[d] = rhs[free_index[d]];
    {
        double scale = 1, cx = 0, cy = 0;
        int32_t v;
        if (o.rescale_area) {
            double num = 0, den = 0;
            for (t = 0; t < nt; t++) {
                double basis[6], grad[6], area = infl__design_triangle_frame(mesh->vertices, tri, t, basis, grad);
                const int32_t *cc = tri + 3 * t;
                double x0 = xfull[cc[0]], y0 = xfull[nv + cc[0]];
                double fa = 0.5 * ((xfull[cc[1]] - x0) * (xfull[nv + cc[2]] - y0) -
                                   (xfull[cc[2]] - x0) * (xfull[nv + cc[1]] - y0));
                num += fa * area;
                den += fa * fa;
            }
            if (num > 0 && den > 0) scale = sqrt(num / den);
            for (v = 0; v < nv; v++) { cx += xfull[v]; cy += xfull[nv + v]; }
            cx /= nv;
            cy /= nv;
        }
        for (v = 0; v < nv; v++) {
            uv[2 * v] = scale * (xfull[v] - cx);
            uv[2 * v + 1] = scale * (xfull[nv + v] - cy);
        }
    }
done:
    infl_cholesky_free(ctx, chol);
    infl_sparse_free(ctx, &k_ff);
    infl__free(ctx, free_index);
    infl__free(ctx, xfull);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__free(ctx, rhs);
    infl__design_topology_free(ctx, &topo);
    return st;
}
