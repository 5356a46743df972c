/* design — anisotropic local-global flattening (paper §8.1.1, after Aharoni et al.
   2018 and Panetta et al. 2021 §2.2 of the reference notes):
     min_f sum_t A_t || J_t - U_t diag(proj_H(sigma_t)) V_t^T ||_F^2
   local step: per-triangle SVD J = U diag(sigma) V^T (rotations), sigma projected onto
   the convex hull H of admissible reciprocal stretches (1/s1, 1/s2), rotations kept;
   global step: two Poisson solves L u = b with one prefactored cotangent Laplacian
   (vertex of the first pin held). */
#include "design.h"

/* ---- the hull */
static infl_status infl__design_hull_check(infl_ctx *ctx, const infl_stretch_hull *hull) {
    int32_t i, n;
    double turn_sign = 0;
    if (!hull || hull->num_points < 1 || !hull->points)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flatten: the stretch hull is empty");
    n = hull->num_points;
    if (n > 1000000) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flatten: hull has %d points", n);
    for (i = 0; i < 2 * n; i++)
        if (!isfinite(hull->points[i]) || !(hull->points[i] > 0))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "flatten: hull point %d has coordinate %d = %g (reciprocal stretches must be > 0)",
                               i / 2, i % 2, hull->points[i]);
    if (n < 3) return INFL_OK;
    for (i = 0; i < n; i++) {
        const double *a = hull->points + 2 * i, *b = hull->points + 2 * ((i + 1) % n),
                     *c = hull->points + 2 * ((i + 2) % n);
        double cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        double scale = fabs(b[0] - a[0]) + fabs(b[1] - a[1]) + fabs(c[0] - b[0]) + fabs(c[1] - b[1]);
        if (fabs(cr) <= 1e-12 * scale * scale) continue;
        if (turn_sign == 0) turn_sign = cr > 0 ? 1 : -1;
        else if ((cr > 0 ? 1 : -1) != turn_sign)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "flatten: the stretch hull is not convex (turn at point %d)", (i + 1) % n);
    }
    return INFL_OK;
}

static void infl__design_segment_closest(const double a[2], const double b[2], const double p[2], double out[2]) {
    double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy, s = 0;
    if (len2 > 0) {
        s = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2;
        s = s < 0 ? 0 : (s > 1 ? 1 : s);
    }
    out[0] = a[0] + s * dx;
    out[1] = a[1] + s * dy;
}

void infl__design_hull_project(const double *points, int32_t n, const double p[2], double out[2]) {
    int32_t i;
    double best = INFINITY, area2 = 0;
    int inside = 1;
    if (n == 1) { out[0] = points[0]; out[1] = points[1]; return; }
    if (n >= 3) {
        for (i = 0; i < n; i++) {
            const double *a = points + 2 * i, *b = points + 2 * ((i + 1) % n);
            area2 += a[0] * b[1] - a[1] * b[0];
        }
        for (i = 0; i < n && inside; i++) {
            const double *a = points + 2 * i, *b = points + 2 * ((i + 1) % n);
            double cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
            if ((area2 > 0 && cr < 0) || (area2 < 0 && cr > 0)) inside = 0;
        }
        if (inside && area2 != 0) { out[0] = p[0]; out[1] = p[1]; return; }
    }
    for (i = 0; i < (n == 2 ? 1 : n); i++) {
        double q[2], d;
        infl__design_segment_closest(points + 2 * i, points + 2 * ((i + 1) % n), p, q);
        d = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]);
        if (d < best) { best = d; out[0] = q[0]; out[1] = q[1]; }
    }
}

infl_status infl_stretch_hull_project(infl_ctx *ctx, const infl_stretch_hull *hull, const double p[2],
                                      double out[2]) {
    infl_status st = infl__design_hull_check(ctx, hull);
    if (st != INFL_OK) return st;
    infl__design_hull_project(hull->points, hull->num_points, p, out);
    return INFL_OK;
}

/* ---- per-triangle local step */
typedef struct infl__design_local {
    double u[4], v[4], sigma[2], target[2];
} infl__design_local;

/* Signed SVD of a 2x2 J = U diag(s) V^T with rotations U, V (s[1] < 0 when det J < 0),
   without trigonometry: J = Q R(a2) + R_ diag(1,-1) R(-a1) splits into its conformal and
   anticonformal parts; U = R((a1 + a2) / 2), V = R(-a2) U. */
void infl__design_svd2_rot(const double j[4], double u[4], double s[2], double v[4]) {
    double e = 0.5 * (j[0] + j[3]), f = 0.5 * (j[0] - j[3]), g = 0.5 * (j[2] + j[1]), h = 0.5 * (j[2] - j[1]);
    double q = sqrt(e * e + h * h), r = sqrt(f * f + g * g), c2, s2, cu, su;
    if (!(q > 0)) { infl__sd_svd2_signed(j, u, s, v); return; }
    s[0] = q + r;
    s[1] = q - r;
    c2 = e / q;
    s2 = h / q;
    if (r > 1e-300) {
        double c1 = f / r, s1 = g / r, zx = c1 * c2 - s1 * s2, zy = s1 * c2 + c1 * s2; /* e^{i(a1 + a2)} */
        cu = sqrt(fmax(0.5 * (1 + zx), 0));
        su = sqrt(fmax(0.5 * (1 - zx), 0));
        if (zy < 0) su = -su;
    } else {
        cu = 1;
        su = 0;
    }
    u[0] = cu; u[1] = -su; u[2] = su; u[3] = cu;
    /* V = R(-a2) U = R((a1 - a2) / 2) */
    {
        double cv = c2 * cu + s2 * su, sv = c2 * su - s2 * cu;
        v[0] = cv; v[1] = -sv; v[2] = sv; v[3] = cv;
    }
}

/* SVD with rotations U, V (sigma[1] < 0 when flipped), optional axis swap, projection. */
static void infl__design_local_step(const double jac[4], const infl_stretch_hull *hull, int allow_swap,
                                    infl__design_local *out) {
    double u[4], v[4], s[2], t[2], t2[2], s2[2];
    infl__design_svd2_rot(jac, u, s, v);
    if (!hull) {
        t[0] = s[0]; t[1] = s[1];
    } else {
        infl__design_hull_project(hull->points, hull->num_points, s, t);
    }
    memcpy(out->u, u, sizeof u);
    memcpy(out->v, v, sizeof v);
    out->sigma[0] = s[0]; out->sigma[1] = s[1];
    out->target[0] = t[0]; out->target[1] = t[1];
    if (hull && allow_swap && (t[0] != s[0] || t[1] != s[1])) {
        double d1 = (s[0] - t[0]) * (s[0] - t[0]) + (s[1] - t[1]) * (s[1] - t[1]), d2;
        s2[0] = s[1]; s2[1] = s[0];
        infl__design_hull_project(hull->points, hull->num_points, s2, t2);
        d2 = (s2[0] - t2[0]) * (s2[0] - t2[0]) + (s2[1] - t2[1]) * (s2[1] - t2[1]);
        if (d2 < d1 * (1 - 1e-12)) {
            /* U' = U Rot90, V' = V Rot90: columns (e1, -e0); J = U' diag(s1, s0) V'^T */
            out->u[0] = u[1]; out->u[1] = -u[0]; out->u[2] = u[3]; out->u[3] = -u[2];
            out->v[0] = v[1]; out->v[1] = -v[0]; out->v[2] = v[3]; out->v[3] = -v[2];
            out->sigma[0] = s2[0]; out->sigma[1] = s2[1];
            out->target[0] = t2[0]; out->target[1] = t2[1];
        }
    }
}

/* M = U diag(t) V^T */
static void infl__design_local_target(const infl__design_local *l, double m[4]) {
    int r, c;
    for (r = 0; r < 2; r++)
        for (c = 0; c < 2; c++)
            m[2 * r + c] = l->u[2 * r] * l->target[0] * l->v[2 * c] + l->u[2 * r + 1] * l->target[1] * l->v[2 * c + 1];
}

void infl_flat_frames_free(infl_ctx *ctx, infl_flat_frames *f) {
    if (!f) return;
    infl__free(ctx, f->area);
    infl__free(ctx, f->basis);
    infl__free(ctx, f->grad_basis);
    infl__free(ctx, f->jacobian);
    infl__free(ctx, f->u);
    infl__free(ctx, f->v);
    infl__free(ctx, f->sigma);
    infl__free(ctx, f->target_sigma);
    infl__free(ctx, f->frame_angle);
    infl__free(ctx, f->surface_dir);
    infl__free(ctx, f->fit_error);
    memset(f, 0, sizeof *f);
}

static infl_status infl__design_frames_alloc(infl_ctx *ctx, int32_t nt, infl_flat_frames *f) {
    size_t n = (size_t)nt;
    memset(f, 0, sizeof *f);
    f->num_triangles = nt;
    f->area = INFL__NEW(ctx, double, n);
    f->basis = INFL__NEW(ctx, double, 6 * n);
    f->grad_basis = INFL__NEW(ctx, double, 6 * n);
    f->jacobian = INFL__NEW(ctx, double, 4 * n);
    f->u = INFL__NEW(ctx, double, 4 * n);
    f->v = INFL__NEW(ctx, double, 4 * n);
    f->sigma = INFL__NEW(ctx, double, 2 * n);
    f->target_sigma = INFL__NEW(ctx, double, 2 * n);
    f->frame_angle = INFL__NEW(ctx, double, n);
    f->surface_dir = INFL__NEW(ctx, double, 3 * n);
    f->fit_error = INFL__NEW(ctx, double, n);
    if (!f->area || !f->basis || !f->grad_basis || !f->jacobian || !f->u || !f->v || !f->sigma ||
        !f->target_sigma || !f->frame_angle || !f->surface_dir || !f->fit_error) {
        infl_flat_frames_free(ctx, f);
        return infl__no_memory(ctx, "flat frames");
    }
    return INFL_OK;
}

/* Fill the local-step part of the frames from uv (area/basis/grad already set); with
   full = 1 also the frame angles and surface directions. */
typedef struct infl__design_frames_job {
    const infl_mesh *target;
    const double *uv;
    const infl_stretch_hull *hull;
    int allow_swap, full;
    infl_flat_frames *f;
} infl__design_frames_job;

static void infl__design_frames_range(void *user, int64_t begin, int64_t end, int worker) {
    const infl__design_frames_job *job = (const infl__design_frames_job *)user;
    infl_flat_frames *f = job->f;
    int64_t t;
    (void)worker;
    for (t = begin; t < end; t++) {
        infl__design_local l;
        double *b = f->basis + 6 * t;
        int k;
        infl__design_triangle_jacobian(job->uv, job->target->triangles, (int32_t)t, f->grad_basis + 6 * t,
                                       f->jacobian + 4 * t);
        infl__design_local_step(f->jacobian + 4 * t, job->hull, job->allow_swap, &l);
        memcpy(f->u + 4 * t, l.u, sizeof l.u);
        memcpy(f->v + 4 * t, l.v, sizeof l.v);
        f->sigma[2 * t] = l.sigma[0];
        f->sigma[2 * t + 1] = l.sigma[1];
        f->target_sigma[2 * t] = l.target[0];
        f->target_sigma[2 * t + 1] = l.target[1];
        f->fit_error[t] = (l.sigma[0] - l.target[0]) * (l.sigma[0] - l.target[0]) +
                          (l.sigma[1] - l.target[1]) * (l.sigma[1] - l.target[1]);
        if (job->full) {
            double ang = atan2(l.u[2], l.u[0]);
            if (ang > INFL__DESIGN_PI / 2) ang -= INFL__DESIGN_PI;
            if (ang <= -INFL__DESIGN_PI / 2) ang += INFL__DESIGN_PI;
            f->frame_angle[t] = ang;
            for (k = 0; k < 3; k++) f->surface_dir[3 * t + k] = l.v[0] * b[k] + l.v[2] * b[3 + k];
        }
    }
}

static double infl__design_frames_update(infl_ctx *ctx, const infl_mesh *target, const double *uv,
                                         const infl_stretch_hull *hull, int allow_swap, int full,
                                         infl_flat_frames *f) {
    infl__design_frames_job job;
    int32_t t;
    double total = 0, area = 0;
    job.target = target;
    job.uv = uv;
    job.hull = hull;
    job.allow_swap = allow_swap;
    job.full = full;
    job.f = f;
    infl__parallel_for(ctx, f->num_triangles, 2048, infl__design_frames_range, &job);
    for (t = 0; t < f->num_triangles; t++) {
        total += f->area[t] * f->fit_error[t];
        area += f->area[t];
    }
    return area > 0 ? total / (2 * area) : 0; /* paper eq. (10) */
}

infl_status infl_flat_frames_compute(infl_ctx *ctx, const infl_mesh *target, const double *uv,
                                     const infl_stretch_hull *hull, int allow_axis_swap,
                                     infl_flat_frames *out, double *fit_energy) {
    infl_status st;
    int32_t t;
    double e;
    memset(out, 0, sizeof *out);
    if (!target || !uv || target->num_triangles <= 0 || !target->triangles || !target->vertices)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flat frames: empty input");
    if (hull && (st = infl__design_hull_check(ctx, hull)) != INFL_OK) return st;
    for (t = 0; t < 3 * target->num_triangles; t++)
        if (target->triangles[t] < 0 || target->triangles[t] >= target->num_vertices)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flat frames: triangle %d refers to vertex %d",
                               t / 3, target->triangles[t]);
    st = infl__design_frames_alloc(ctx, target->num_triangles, out);
    if (st != INFL_OK) return st;
    for (t = 0; t < target->num_triangles; t++)
        out->area[t] = infl__design_triangle_frame(target->vertices, target->triangles, t, out->basis + 6 * t,
                                                   out->grad_basis + 6 * t);
    e = infl__design_frames_update(ctx, target, uv, hull, allow_axis_swap, 1, out);
    if (fit_energy) *fit_energy = e;
    return INFL_OK;
}

/* ---- driver */
void infl_flatten_defaults(infl_flatten_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->max_iterations = 1000;
    opts->tolerance = 1e-9;
    infl_lscm_defaults(&opts->lscm);
    opts->allow_axis_swap = 1;
    opts->check_overlap = 1;
    opts->repair_overlap = 1;
    opts->anderson_memory = 5;
}

void infl_flatten_result_free(infl_ctx *ctx, infl_flatten_result *r) {
    if (!r) return;
    infl__free(ctx, r->flat_positions);
    infl_flat_frames_free(ctx, &r->frames);
    memset(r, 0, sizeof *r);
}

infl_status infl_flatten(infl_ctx *ctx, const infl_mesh *target, const infl_stretch_hull *hull,
                         const infl_flatten_opts *opts, infl_flatten_result *out) {
    infl_flatten_opts o;
    infl_flatten_result r;
    infl_status st;
    infl_target_info info;
    int32_t nv, nt, t, v, pinned, *free_index = NULL, *rows = NULL, *cols = NULL, nfree;
    double *vals = NULL, *rhs = NULL, *uv = NULL, energy, prev_energy, total_area = 0;
    double *aa_g = NULL, *aa_f = NULL, *aa_fprev = NULL, *aa_gprev = NULL, *aa_df = NULL, *aa_dg = NULL;
    int aa_m = 0, aa_count = 0;
    int64_t count = 0;
    infl_sparse lap;
    infl_cholesky *chol = NULL;
    const int32_t *tri;
    double t0 = infl__seconds();
    memset(out, 0, sizeof *out);
    memset(&r, 0, sizeof r);
    memset(&lap, 0, sizeof lap);
    if (opts) o = *opts;
    else infl_flatten_defaults(&o);
    if (o.max_iterations < 0 || !(o.tolerance >= 0) || o.anderson_memory < 0 || o.anderson_memory > 8)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flatten: max_iterations %d, tolerance %g, anderson_memory %d (0 ... 8)",
                           o.max_iterations, o.tolerance, o.anderson_memory);
    st = infl__design_hull_check(ctx, hull);
    if (st != INFL_OK) return st;
    st = infl_target_check(ctx, target, &info);
    if (st != INFL_OK) return st;
    nv = target->num_vertices;
    nt = target->num_triangles;
    tri = target->triangles;
    r.num_vertices = nv;
    r.num_triangles = nt;
    uv = INFL__NEW(ctx, double, 2 * (size_t)nv);
    free_index = INFL__NEW(ctx, int32_t, nv);
    rows = INFL__NEW(ctx, int32_t, 9 * (size_t)nt);
    cols = INFL__NEW(ctx, int32_t, 9 * (size_t)nt);
    vals = INFL__NEW(ctx, double, 9 * (size_t)nt);
    rhs = INFL__NEW(ctx, double, 2 * (size_t)nv);
    aa_m = o.anderson_memory;
    aa_g = INFL__NEW(ctx, double, 2 * (size_t)nv);
    if (aa_m > 0) {
        aa_f = INFL__NEW(ctx, double, 2 * (size_t)nv);
        aa_fprev = INFL__NEW(ctx, double, 2 * (size_t)nv);
        aa_gprev = INFL__NEW(ctx, double, 2 * (size_t)nv);
        aa_df = INFL__NEW(ctx, double, 2 * (size_t)nv * (size_t)aa_m);
        aa_dg = INFL__NEW(ctx, double, 2 * (size_t)nv * (size_t)aa_m);
    }
    if (!uv || !free_index || !rows || !cols || !vals || !rhs || !aa_g ||
        (aa_m > 0 && (!aa_f || !aa_fprev || !aa_gprev || !aa_df || !aa_dg))) {
        st = infl__no_memory(ctx, "flatten");
        goto done;
    }
    if (o.initial_uv) {
        for (v = 0; v < 2 * nv; v++)
            if (!isfinite(o.initial_uv[v])) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "flatten: initial uv of vertex %d is not finite", v / 2);
                goto done;
            }
        memcpy(uv, o.initial_uv, 2 * (size_t)nv * sizeof(double));
    } else {
        st = infl_lscm(ctx, target, &o.lscm, uv);
        if (st != INFL_OK) goto done;
    }
    st = infl__design_frames_alloc(ctx, nt, &r.frames);
    if (st != INFL_OK) goto done;
    for (t = 0; t < nt; t++) {
        r.frames.area[t] = infl__design_triangle_frame(target->vertices, tri, t, r.frames.basis + 6 * t,
                                                       r.frames.grad_basis + 6 * t);
        total_area += r.frames.area[t];
    }
    /* cotangent Laplacian L = sum_t A_t G_t^T G_t with one vertex held */
    pinned = tri[0];
    nfree = 0;
    for (v = 0; v < nv; v++) free_index[v] = v == pinned ? -1 : nfree++;
    for (t = 0; t < nt; t++) {
        const double *g = r.frames.grad_basis + 6 * t;
        int a, b;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                int32_t fa = free_index[tri[3 * t + a]], fb = free_index[tri[3 * t + b]];
                if (fa < 0 || fb < 0 || fa < fb) continue;
                rows[count] = fa;
                cols[count] = fb;
                vals[count] = r.frames.area[t] * (g[a] * g[b] + g[3 + a] * g[3 + b]);
                count++;
            }
    }
    st = infl_sparse_from_triplets(ctx, nfree, nfree, count, rows, cols, vals, 1, &lap);
    if (st != INFL_OK) goto done;
    st = infl__design_factor(ctx, &lap, 0.0, &chol);
    if (st != INFL_OK) goto done;
    energy = infl__design_frames_update(ctx, target, uv, hull, o.allow_axis_swap, 0, &r.frames);
    r.fit_energy_initial = energy;
    prev_energy = energy;
    for (r.iterations = 0; r.iterations < o.max_iterations;) {
        /* global step: L u_c = sum_t A_t (gx m_c0 + gy m_c1) - L_{., pinned} u_pinned */
        memset(rhs, 0, 2 * (size_t)nv * sizeof(double));
        for (t = 0; t < nt; t++) {
            const double *g = r.frames.grad_basis + 6 * t;
            infl__design_local l;
            double m[4], a = r.frames.area[t];
            int k, c;
            memcpy(l.u, r.frames.u + 4 * t, sizeof l.u);
            memcpy(l.v, r.frames.v + 4 * t, sizeof l.v);
            l.target[0] = r.frames.target_sigma[2 * t];
            l.target[1] = r.frames.target_sigma[2 * t + 1];
            infl__design_local_target(&l, m);
            for (k = 0; k < 3; k++) {
                int32_t fk = free_index[tri[3 * t + k]];
                if (fk < 0) continue;
                for (c = 0; c < 2; c++) {
                    double contrib = a * (g[k] * m[2 * c] + g[3 + k] * m[2 * c + 1]);
                    int j;
                    /* move the held vertex's column to the right-hand side */
                    for (j = 0; j < 3; j++)
                        if (tri[3 * t + j] == pinned)
                            contrib -= a * (g[k] * g[j] + g[3 + k] * g[3 + j]) * uv[2 * pinned + c];
                    rhs[(size_t)c * nfree + fk] += contrib;
                }
            }
        }
        st = infl_cholesky_solve(ctx, chol, 2, rhs, rhs);
        if (st != INFL_OK) goto done;
        /* g = G(x): the local-global map applied to the current uv */
        memcpy(aa_g, uv, 2 * (size_t)nv * sizeof(double));
        for (v = 0; v < nv; v++)
            if (free_index[v] >= 0) {
                aa_g[2 * v] = rhs[free_index[v]];
                aa_g[2 * v + 1] = rhs[(size_t)nfree + free_index[v]];
            }
        r.iterations++;
        if (aa_m > 0) {
            /* Anderson acceleration of the fixed-point map (type II, memory aa_m), guarded:
               the accelerated point is kept only when it lowers the energy */
            int32_t n2 = 2 * nv, i;
            int cols_used, a_i, b_i, slot = aa_count % aa_m;
            double gamma[8], mm[64];
            for (i = 0; i < n2; i++) aa_f[i] = aa_g[i] - uv[i];
            if (aa_count > 0) {
                for (i = 0; i < n2; i++) {
                    aa_df[(size_t)slot * n2 + i] = aa_f[i] - aa_fprev[i];
                    aa_dg[(size_t)slot * n2 + i] = aa_g[i] - aa_gprev[i];
                }
            }
            memcpy(aa_fprev, aa_f, (size_t)n2 * sizeof(double));
            memcpy(aa_gprev, aa_g, (size_t)n2 * sizeof(double));
            cols_used = aa_count < aa_m ? aa_count : aa_m;
            aa_count++;
            memcpy(uv, aa_g, (size_t)n2 * sizeof(double));
            if (cols_used > 0) {
                double tr = 0;
                for (a_i = 0; a_i < cols_used; a_i++) {
                    double rr = 0;
                    for (b_i = 0; b_i < cols_used; b_i++) {
                        double dot = 0;
                        for (i = 0; i < n2; i++) dot += aa_df[(size_t)a_i * n2 + i] * aa_df[(size_t)b_i * n2 + i];
                        mm[a_i * cols_used + b_i] = dot;
                    }
                    for (i = 0; i < n2; i++) rr += aa_df[(size_t)a_i * n2 + i] * aa_f[i];
                    gamma[a_i] = rr;
                    tr += mm[a_i * cols_used + a_i];
                }
                for (a_i = 0; a_i < cols_used; a_i++) mm[a_i * cols_used + a_i] += 1e-10 * tr + 1e-300;
                if (infl__design_dense_solve(cols_used, mm, gamma)) {
                    double e_acc;
                    for (i = 0; i < n2; i++) {
                        double sacc = aa_g[i];
                        for (a_i = 0; a_i < cols_used; a_i++) sacc -= gamma[a_i] * aa_dg[(size_t)a_i * n2 + i];
                        uv[i] = sacc;
                    }
                    e_acc = infl__design_frames_update(ctx, target, uv, hull, o.allow_axis_swap, 0, &r.frames);
                    if (e_acc <= prev_energy && isfinite(e_acc)) {
                        energy = e_acc;
                        goto accepted;
                    }
                    aa_count = 0; /* rejected: restart the history from the plain step */
                    memcpy(uv, aa_g, (size_t)n2 * sizeof(double));
                }
            }
        } else {
            memcpy(uv, aa_g, 2 * (size_t)nv * sizeof(double));
        }
        energy = infl__design_frames_update(ctx, target, uv, hull, o.allow_axis_swap, 0, &r.frames);
    accepted:
        if ((r.iterations & 15) == 0) {
            st = infl__progress(ctx, "flatten", (double)r.iterations / (double)o.max_iterations);
            if (st != INFL_OK) goto done;
        }
        if (prev_energy - energy <= o.tolerance * energy + 1e-15 && prev_energy - energy >= -1e-12 * prev_energy) {
            r.converged = 1;
            break;
        }
        prev_energy = energy;
    }
    if (o.max_iterations == 0) r.converged = 1;
    r.fit_energy = energy;
    if (o.check_overlap) {
        st = infl_flat_overlap_check(ctx, target, uv, &r.overlap_before);
        if (st != INFL_OK) goto done;
        r.overlap_after = r.overlap_before;
        if (r.overlap_before.overlapping && o.repair_overlap) {
            infl_repair_opts ro;
            infl_repair_defaults(&ro);
            st = infl_flat_repair(ctx, target, hull, &ro, uv, &r.overlap_after);
            if (st != INFL_OK) goto done;
            r.repaired = 1;
            r.fit_energy = infl__design_frames_update(ctx, target, uv, hull, o.allow_axis_swap, 0, &r.frames);
        }
    }
    r.fit_energy = infl__design_frames_update(ctx, target, uv, hull, o.allow_axis_swap, 1, &r.frames);
    r.flat_positions = uv;
    uv = NULL;
    r.seconds = infl__seconds() - t0;
    *out = r;
    memset(&r, 0, sizeof r);
done:
    infl_flatten_result_free(ctx, &r);
    infl_cholesky_free(ctx, chol);
    infl_sparse_free(ctx, &lap);
    infl__free(ctx, uv);
    infl__free(ctx, free_index);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__free(ctx, rhs);
    infl__free(ctx, aa_g);
    infl__free(ctx, aa_f);
    infl__free(ctx, aa_fprev);
    infl__free(ctx, aa_gprev);
    infl__free(ctx, aa_df);
    infl__free(ctx, aa_dg);
    return st;
}
