/* design — stripe patterns (Knöppel, Crane, Pinkall, Schröder 2015) on any triangle
   mesh with a line field X: a unit complex psi per vertex whose phase alpha has
   grad alpha ~ nu X (nu = 2 pi frequency). Per edge the target phase change
   omega_ij = (l_ij / 2) (nu_i cos(phi_i - theta_ij) - nu_j cos(phi_j - theta_ji))
   (eq. 7, with theta_ji the coordinate of j->i at j and phi_j the root aligned with
   the transported phi_i); energy sum_ij w_ij |psi_j - T_ij psi_i|^2 with
   T_ij = e^{i omega} or, where the roots disagree ("crossing sheets"), conjugation
   after it; cotangent weights zeroed in branch triangles. The smallest eigenvector of
   A psi = mu B psi (B lumped mass) by inverse iteration on one Cholesky factor;
   texture coordinates per corner with zeros of psi spread over the corners. */
#include "design.h"

void infl_stripe_defaults(infl_stripe_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->field_kind = INFL_FIELD_VERTEX_ANGLE;
    opts->rotate = 0;
    opts->max_iterations = 300;
    opts->tolerance = 1e-8;
    opts->seed = 1234567;
    opts->spread_zeros = 1;
}

void infl_stripe_result_free(infl_ctx *ctx, infl_stripe_result *r) {
    if (!r) return;
    infl__free(ctx, r->corner_coords);
    infl__free(ctx, r->triangle_branch);
    infl__free(ctx, r->triangle_zero);
    infl__free(ctx, r->singularities);
    infl__free(ctx, r->vertex_psi);
    memset(r, 0, sizeof *r);
}

/* omega along halfedge h for face-local root signs sa, sb (+1 canonical, -1 flipped) */
static double infl__design_stripe_omega(const infl__design_connection *c, int32_t h, const double *phi,
                                        const double *nu, const int32_t *tri, int sa, int sb) {
    int32_t a = tri[h], b = infl__design_head(tri, h);
    return 0.5 * c->length[h] *
           (sa * nu[a] * cos(phi[a] - c->angle_tail[h]) - sb * nu[b] * cos(phi[b] - c->angle_head[h]));
}

/* sign (+1/-1) aligning the canonical root at the head with the transported tail root */
static int infl__design_stripe_sheet(const infl__design_connection *c, int32_t h, const double *phi, const int32_t *tri) {
    int32_t a = tri[h], b = infl__design_head(tri, h);
    return cos(phi[b] - (phi[a] + c->rho[h])) >= 0 ? 1 : -1;
}

infl_status infl_stripes(infl_ctx *ctx, const infl_mesh *mesh, const double *field, double frequency,
                         const infl_stripe_opts *opts, infl_stripe_result *out) {
    infl_stripe_opts o;
    infl__design_connection c;
    infl_stripe_result r;
    infl_status st;
    int32_t nv, nt, e, v, t, *skip = NULL, *rows = NULL, *cols = NULL, nsing = 0;
    double *phi = NULL, *nu = NULL, *vals = NULL, *mass = NULL, *psi = NULL, diag_scale = 0;
    int64_t count = 0;
    infl_sparse a;
    infl__design_eigen_result er;
    const int32_t *tri;
    memset(out, 0, sizeof *out);
    memset(&r, 0, sizeof r);
    memset(&a, 0, sizeof a);
    if (opts) o = *opts;
    else infl_stripe_defaults(&o);
    if (!(frequency > 0) || !isfinite(frequency))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "stripes: frequency %g (must be > 0)", frequency);
    if (o.max_iterations < 1 || !(o.tolerance > 0) || !isfinite(o.rotate))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "stripes: max_iterations %d, tolerance %g, rotate %g",
                           o.max_iterations, o.tolerance, o.rotate);
    st = infl__design_connection_build(ctx, mesh, &c);
    if (st != INFL_OK) return st;
    nv = mesh->num_vertices;
    nt = mesh->num_triangles;
    tri = mesh->triangles;
    phi = INFL__NEW(ctx, double, nv);
    nu = INFL__NEW(ctx, double, nv);
    skip = INFL__NEW(ctx, int32_t, nt);
    mass = INFL__NEW(ctx, double, 2 * (size_t)nv);
    psi = INFL__NEW(ctx, double, 2 * (size_t)nv);
    rows = INFL__NEW(ctx, int32_t, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    cols = INFL__NEW(ctx, int32_t, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    vals = INFL__NEW(ctx, double, 8 * (size_t)c.topo.num_edges + 2 * (size_t)nv);
    r.num_triangles = nt;
    r.corner_coords = INFL__NEW(ctx, double, 3 * (size_t)nt);
    r.triangle_branch = INFL__NEW(ctx, int32_t, nt);
    r.triangle_zero = INFL__NEW(ctx, int32_t, nt);
    r.vertex_psi = INFL__NEW(ctx, double, 2 * (size_t)nv);
    if (!phi || !nu || !skip || !mass || !psi || !rows || !cols || !vals || !r.corner_coords ||
        !r.triangle_branch || !r.triangle_zero || !r.vertex_psi) {
        st = infl__no_memory(ctx, "stripes");
        goto done;
    }
    st = infl__design_field_to_vertex_angles(ctx, &c, mesh, o.field_kind, field, o.rotate, phi);
    if (st != INFL_OK) goto done;
    for (v = 0; v < nv; v++) {
        double f = o.vertex_frequency ? o.vertex_frequency[v] : frequency;
        if (!(f > 0) || !isfinite(f)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "stripes: frequency of vertex %d is %g", v, f);
            goto done;
        }
        nu[v] = 2 * INFL__DESIGN_PI * f;
        phi[v] = fmod(phi[v], INFL__DESIGN_PI);
        if (phi[v] < 0) phi[v] += INFL__DESIGN_PI;
        mass[2 * v] = mass[2 * v + 1] = c.vertex_area[v];
    }
    /* branch triangles of the line field */
    for (t = 0; t < nt; t++) {
        r.triangle_branch[t] = infl__design_line_field_branch(&c, tri, t, phi);
        skip[t] = r.triangle_branch[t] != 0;
        r.branch_index_sum += 0.5 * r.triangle_branch[t];
        if (r.triangle_branch[t]) nsing++;
    }
    /* energy matrix (real 2V x 2V, lower part) */
    for (e = 0; e < c.topo.num_edges; e++) {
        int32_t h = c.topo.edge_halfedge[2 * e], i = tri[h], j = infl__design_head(tri, h);
        int s = infl__design_stripe_sheet(&c, h, phi, tri), p, q;
        double w = 0, om = infl__design_stripe_omega(&c, h, phi, nu, tri, 1, s), cs = cos(om), sn = sin(om);
        double m[4];
        for (p = 0; p < 2; p++) {
            int32_t g = c.topo.edge_halfedge[2 * e + p];
            if (g >= 0 && !skip[g / 3]) w += 0.5 * fmax(c.cot[g], 1e-7);
        }
        if (s > 0) { m[0] = cs; m[1] = -sn; m[2] = sn; m[3] = cs; }      /* psi_j = e^{i om} psi_i */
        else { m[0] = cs; m[1] = -sn; m[2] = -sn; m[3] = -cs; }          /* psi_j = conj(e^{i om} psi_i) */
        for (p = 0; p < 2; p++) {
            rows[count] = 2 * i + p; cols[count] = 2 * i + p; vals[count++] = w;
            rows[count] = 2 * j + p; cols[count] = 2 * j + p; vals[count++] = w;
        }
        for (p = 0; p < 2; p++)
            for (q = 0; q < 2; q++) {
                int32_t rr = 2 * j + p, cc = 2 * i + q;
                if (rr < cc) { int32_t tmp = rr; rr = cc; cc = tmp; }
                rows[count] = rr; cols[count] = cc; vals[count++] = -w * m[2 * p + q];
            }
    }
    {
        /* definite shift eps B (eigenvectors unchanged): 1e-8 of the spectral scale */
        double *diag = psi; /* scratch */
        int64_t k;
        memset(diag, 0, 2 * (size_t)nv * sizeof(double));
        for (k = 0; k < count; k++)
            if (rows[k] == cols[k]) diag[rows[k]] += vals[k];
        for (v = 0; v < 2 * nv; v++) diag_scale = fmax(diag_scale, diag[v] / mass[v]);
        for (v = 0; v < 2 * nv; v++) { rows[count] = v; cols[count] = v; vals[count++] = 1e-8 * diag_scale * mass[v]; }
    }
    st = infl_sparse_from_triplets(ctx, 2 * nv, 2 * nv, count, rows, cols, vals, 1, &a);
    if (st != INFL_OK) goto done;
    st = infl__design_smallest_eigen(ctx, &a, mass, o.max_iterations, o.tolerance, o.seed, psi, &er);
    if (st != INFL_OK) goto done;
    r.eigenvalue = er.eigenvalue - 1e-8 * diag_scale;
    r.residual = er.residual;
    r.iterations = er.iterations;
    r.converged = er.converged;
    for (v = 0; v < nv; v++) {
        double len = sqrt(psi[2 * v] * psi[2 * v] + psi[2 * v + 1] * psi[2 * v + 1]);
        r.vertex_psi[2 * v] = len > 0 ? psi[2 * v] / len : 1;
        r.vertex_psi[2 * v + 1] = len > 0 ? psi[2 * v + 1] / len : 0;
    }
    /* texture coordinates */
    for (t = 0; t < nt; t++) {
        int sign[3], k;
        double alpha[4], arg[3];
        sign[0] = 1;
        for (k = 0; k < 2; k++) sign[k + 1] = sign[k] * infl__design_stripe_sheet(&c, 3 * t + k, phi, tri);
        for (k = 0; k < 3; k++) {
            int32_t vv = tri[3 * t + k];
            double im = r.vertex_psi[2 * vv + 1] * sign[k];
            arg[k] = atan2(im, r.vertex_psi[2 * vv]);
        }
        alpha[0] = arg[0];
        for (k = 0; k < 3; k++) {
            int32_t h = 3 * t + k;
            int ka = k, kb = (k + 1) % 3;
            int sb = sign[kb];
            double om, target_arg = arg[kb];
            if (k == 2 && sign[2] * infl__design_stripe_sheet(&c, h, phi, tri) != sign[0]) {
                /* branch triangle: the loop returns on the other sheet */
                sb = -sign[0];
                target_arg = -arg[0];
            }
            om = infl__design_stripe_omega(&c, h, phi, nu, tri, sign[ka], sb);
            alpha[k + 1] = alpha[k] + om - infl__design_wrap_pi(alpha[k] + om - target_arg);
        }
        if (r.triangle_branch[t] == 0) {
            int32_t n = (int32_t)lround((alpha[3] - alpha[0]) / (2 * INFL__DESIGN_PI));
            r.triangle_zero[t] = n;
            if (n != 0) {
                nsing++;
                if (o.spread_zeros) {
                    alpha[1] -= 2 * INFL__DESIGN_PI * n / 3.0;
                    alpha[2] -= 4 * INFL__DESIGN_PI * n / 3.0;
                }
            }
        }
        for (k = 0; k < 3; k++) r.corner_coords[3 * t + k] = alpha[k];
    }
    r.singularities = INFL__NEW(ctx, infl_singularity, nsing > 0 ? nsing : 1);
    if (!r.singularities) { st = infl__no_memory(ctx, "stripes"); goto done; }
    for (t = 0; t < nt; t++) {
        if (r.triangle_branch[t]) {
            r.singularities[r.num_singularities].triangle = t;
            r.singularities[r.num_singularities].kind = INFL_SINGULARITY_BRANCH;
            r.singularities[r.num_singularities++].index = 0.5 * r.triangle_branch[t];
        } else if (r.triangle_zero[t]) {
            r.singularities[r.num_singularities].triangle = t;
            r.singularities[r.num_singularities].kind = INFL_SINGULARITY_ZERO;
            r.singularities[r.num_singularities++].index = r.triangle_zero[t];
        }
    }
    *out = r;
    memset(&r, 0, sizeof r);
done:
    infl_stripe_result_free(ctx, &r);
    infl_sparse_free(ctx, &a);
    infl__free(ctx, phi);
    infl__free(ctx, nu);
    infl__free(ctx, skip);
    infl__free(ctx, mass);
    infl__free(ctx, psi);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__design_connection_free(ctx, &c);
    return st;
}

infl_status infl_stripes_pair(infl_ctx *ctx, const infl_mesh *mesh, const double *field, double frequency,
                              const infl_stripe_opts *opts, infl_stripe_result *first,
                              infl_stripe_result *second) {
    infl_stripe_opts o;
    infl_status st;
    memset(second, 0, sizeof *second);
    if (opts) o = *opts;
    else infl_stripe_defaults(&o);
    st = infl_stripes(ctx, mesh, field, frequency, &o, first);
    if (st != INFL_OK) return st;
    o.rotate += 0.5 * INFL__DESIGN_PI;
    st = infl_stripes(ctx, mesh, field, frequency, &o, second);
    if (st != INFL_OK) infl_stripe_result_free(ctx, first);
    return st;
}
