/* design — removal of a self-overlapping flattening (beyond the paper; its §9.2 notes
   the flattening may overlap globally). From an injective start — the Tutte embedding
   of the target with every hole closed by a fan around a virtual vertex and the outer
   loop on a circle of the target's area — minimize
       E(x) = sum_t A_t [ dist^2(sigma_t, H) + w b(det J_t / (c det T_t)) ],
   b(y) = 1/2 ln^2 y for y < 1 (0 otherwise), T_t the hull projection (the local-global
   fit energy 2|M| E_fit plus a barrier against collapse), by L-BFGS whose backtracking
   rejects every step that flips a triangle (real or virtual) or makes boundary edges
   cross. The iterates stay injective; the result is the last accepted one. */
#include "design.h"

void infl_repair_defaults(infl_repair_opts *opts) {
    memset(opts, 0, sizeof *opts);
    opts->max_iterations = 500;
    opts->separation = 0.25;
}

int64_t infl__design_count_crossings(infl_ctx *ctx, const double *uv, int32_t nseg, const int32_t *seg_vertices,
                                     int32_t first[2], infl_status *status);

typedef struct infl__design_repair {
    infl_ctx *ctx;
    const infl_mesh *mesh;
    const infl_stretch_hull *hull;
    int32_t nv, nt, nvirt, nvt;  /* real vertices, real triangles, virtual vertices, virtual triangles */
    int32_t *vtri;               /* 3 nvt: hole fans */
    double *area, *grad;         /* per real triangle: area, barycentric gradients (6) */
    double *target_det;          /* per real triangle: det of the hull target at the start */
    int32_t nseg;
    int32_t *seg;                /* 2 nseg: all boundary edges */
    double barrier_weight, barrier_fraction;
    infl_cholesky *precond;      /* cotangent Laplacian (+ uniform on hole fans) + eps I: H0 of L-BFGS */
    double *work;                /* 2 (nv + nvirt) */
} infl__design_repair;

/* d <- L^-1 d (interleaved xy) */
static infl_status infl__design_repair_precondition(infl_ctx *ctx, infl__design_repair *rp, double *d) {
    int32_t n = rp->nv + rp->nvirt, i;
    infl_status st;
    for (i = 0; i < n; i++) { rp->work[i] = d[2 * i]; rp->work[n + i] = d[2 * i + 1]; }
    st = infl_cholesky_solve(ctx, rp->precond, 2, rp->work, rp->work);
    for (i = 0; i < n; i++) { d[2 * i] = rp->work[i]; d[2 * i + 1] = rp->work[n + i]; }
    return st;
}

static infl_status infl__design_repair_build_precond(infl_ctx *ctx, infl__design_repair *rp) {
    int32_t n = rp->nv + rp->nvirt, t, *rows = NULL, *cols = NULL;
    double *vals = NULL, maxdiag = 0;
    int64_t count = 0, cap = 9 * (int64_t)(rp->nt + rp->nvt) + n;
    infl_sparse a;
    infl_status st;
    const int32_t *tri = rp->mesh->triangles;
    memset(&a, 0, sizeof a);
    rows = INFL__NEW(ctx, int32_t, cap);
    cols = INFL__NEW(ctx, int32_t, cap);
    vals = INFL__NEW(ctx, double, cap);
    if (!rows || !cols || !vals) { st = infl__no_memory(ctx, "repair"); goto done; }
    for (t = 0; t < rp->nt; t++) {
        const double *g = rp->grad + 6 * t;
        int p, q;
        for (p = 0; p < 3; p++)
            for (q = 0; q < 3; q++) {
                int32_t a0 = tri[3 * t + p], b0 = tri[3 * t + q];
                if (a0 < b0) continue;
                rows[count] = a0; cols[count] = b0;
                vals[count++] = 2 * rp->area[t] * (g[p] * g[q] + g[3 + p] * g[3 + q]);
                if (a0 == b0) maxdiag = fmax(maxdiag, vals[count - 1]);
            }
    }
    for (t = 0; t < rp->nvt; t++) {
        int p;
        for (p = 0; p < 3; p++) {
            int32_t a0 = rp->vtri[3 * t + p], b0 = rp->vtri[3 * t + (p + 1) % 3];
            double w = 1e-2 * maxdiag;
            rows[count] = a0; cols[count] = a0; vals[count++] = w;
            rows[count] = b0; cols[count] = b0; vals[count++] = w;
            rows[count] = a0 > b0 ? a0 : b0; cols[count] = a0 > b0 ? b0 : a0; vals[count++] = -w;
        }
    }
    for (t = 0; t < n; t++) { rows[count] = t; cols[count] = t; vals[count++] = 1e-6 * maxdiag; }
    st = infl_sparse_from_triplets(ctx, n, n, count, rows, cols, vals, 1, &a);
    if (st == INFL_OK) st = infl__design_factor(ctx, &a, 0.0, &rp->precond);
done:
    infl_sparse_free(ctx, &a);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    return st;
}

static double infl__design_orient(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* 1 when every real and virtual triangle is positive and no boundary edges cross */
static int infl__design_repair_feasible(const infl__design_repair *rp, const double *x) {
    int32_t t, first[2];
    const int32_t *tri = rp->mesh->triangles;
    infl_status st;
    for (t = 0; t < rp->nt; t++)
        if (!(infl__design_orient(x + 2 * tri[3 * t], x + 2 * tri[3 * t + 1], x + 2 * tri[3 * t + 2]) > 0)) return 0;
    for (t = 0; t < rp->nvt; t++)
        if (!(infl__design_orient(x + 2 * rp->vtri[3 * t], x + 2 * rp->vtri[3 * t + 1], x + 2 * rp->vtri[3 * t + 2]) > 0))
            return 0;
    if (infl__design_count_crossings(rp->ctx, x, rp->nseg, rp->seg, first, &st) != 0 || st != INFL_OK) return 0;
    return 1;
}

/* E(x) = sum_t A_t [dist^2(sigma_t, H) + w b(det J_t / (c det_t))], gradient added into g
   (2 per vertex, zeroed first over 2 num_g entries). */
double infl__design_fit_barrier_energy(const infl_mesh *mesh, const double *area, const double *grad,
                                       const double *target_det, const infl_stretch_hull *hull,
                                       double barrier_weight, double barrier_fraction, const double *x,
                                       double *g, int32_t num_g) {
    const int32_t *tri = mesh->triangles;
    int32_t t;
    double e = 0;
    memset(g, 0, sizeof(double) * 2 * (size_t)num_g);
    for (t = 0; t < mesh->num_triangles; t++) {
        const double *gr = grad + 6 * t;
        double jac[4], u[4], s[2], v[4], p[2], ps[2], dj[4] = {0, 0, 0, 0}, sw[2], d1, d2, det, a = area[t];
        int k, swap = 0;
        infl__design_triangle_jacobian(x, tri, t, gr, jac);
        infl__sd_svd2_signed(jac, u, s, v);
        infl__design_hull_project(hull->points, hull->num_points, s, p);
        sw[0] = s[1]; sw[1] = s[0];
        infl__design_hull_project(hull->points, hull->num_points, sw, ps);
        d1 = (s[0] - p[0]) * (s[0] - p[0]) + (s[1] - p[1]) * (s[1] - p[1]);
        d2 = (sw[0] - ps[0]) * (sw[0] - ps[0]) + (sw[1] - ps[1]) * (sw[1] - ps[1]);
        if (d2 < d1 * (1 - 1e-12)) { swap = 1; d1 = d2; }
        e += a * d1;
        /* d dist^2 / d sigma_i = 2 (sigma_i - p_i) (in the chosen pairing); d sigma_i / dJ = u_i v_i^T */
        for (k = 0; k < 2; k++) {
            double coef = swap ? 2 * (s[k] - ps[1 - k]) : 2 * (s[k] - p[k]);
            dj[0] += a * coef * u[k] * v[k];
            dj[1] += a * coef * u[k] * v[2 + k];
            dj[2] += a * coef * u[2 + k] * v[k];
            dj[3] += a * coef * u[2 + k] * v[2 + k];
        }
        det = jac[0] * jac[3] - jac[1] * jac[2];
        if (det > 0) {
            double y = det / (barrier_fraction * target_det[t]);
            if (y < 1) {
                double ly = log(y), db;
                e += barrier_weight * a * 0.5 * ly * ly;
                db = barrier_weight * a * ly / det; /* d/d det */
                dj[0] += db * jac[3];
                dj[1] -= db * jac[2];
                dj[2] -= db * jac[1];
                dj[3] += db * jac[0];
            }
        } else {
            e = INFINITY;
        }
        for (k = 0; k < 3; k++) {
            int32_t vv = tri[3 * t + k];
            g[2 * vv] += dj[0] * gr[k] + dj[1] * gr[3 + k];
            g[2 * vv + 1] += dj[2] * gr[k] + dj[3] * gr[3 + k];
        }
    }
    return e;
}

static double infl__design_repair_energy(const infl__design_repair *rp, const double *x, double *g) {
    return infl__design_fit_barrier_energy(rp->mesh, rp->area, rp->grad, rp->target_det, rp->hull, rp->barrier_weight,
                                           rp->barrier_fraction, x, g, rp->nv + rp->nvirt);
}

/* Tutte embedding with holes closed by fans: x has 2 (nv + nvirt) entries */
static infl_status infl__design_repair_tutte(infl_ctx *ctx, const infl__design_topology *topo, infl__design_repair *rp,
                                             int32_t outer, double radius, double *x) {
    int32_t n = rp->nv + rp->nvirt, v, i, t, *dof = NULL, *rows = NULL, *cols = NULL, nfree = 0, h;
    double *vals = NULL, *rhs = NULL, total = 0, acc = 0;
    int64_t count = 0, cap;
    infl_sparse a;
    infl_cholesky *chol = NULL;
    infl_status st = INFL_OK;
    const int32_t *tri = rp->mesh->triangles;
    memset(&a, 0, sizeof a);
    cap = 12 * (int64_t)(rp->nt + rp->nvt) + n;
    dof = INFL__NEW(ctx, int32_t, n);
    rows = INFL__NEW(ctx, int32_t, cap);
    cols = INFL__NEW(ctx, int32_t, cap);
    vals = INFL__NEW(ctx, double, cap);
    rhs = INFL__NEW(ctx, double, 2 * (size_t)n);
    if (!dof || !rows || !cols || !vals || !rhs) { st = infl__no_memory(ctx, "repair"); goto done; }
    for (v = 0; v < n; v++) dof[v] = 0;
    /* outer loop on a circle by arc length */
    for (i = topo->loop_start[outer]; i < topo->loop_start[outer + 1]; i++) {
        h = topo->loop_halfedges[i];
        {
            const double *p = rp->mesh->vertices + 3 * infl__design_tail(tri, h), *q = rp->mesh->vertices + 3 * infl__design_head(tri, h);
            total += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        }
    }
    for (i = topo->loop_start[outer]; i < topo->loop_start[outer + 1]; i++) {
        int32_t vv;
        double ang;
        h = topo->loop_halfedges[i];
        vv = infl__design_tail(tri, h);
        ang = 2 * INFL__DESIGN_PI * acc / total;
        x[2 * vv] = radius * cos(ang);
        x[2 * vv + 1] = radius * sin(ang);
        dof[vv] = -1;
        {
            const double *p = rp->mesh->vertices + 3 * vv, *q = rp->mesh->vertices + 3 * infl__design_head(tri, h);
            acc += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        }
    }
    for (v = 0; v < n; v++) dof[v] = dof[v] < 0 ? -1 : nfree++;
    /* uniform graph Laplacian over the edges of real + virtual triangles (each interior edge
       is seen twice, boundary-of-outer edges once: weights 1 per triangle side) */
    for (t = 0; t < rp->nt + rp->nvt; t++) {
        const int32_t *c = t < rp->nt ? tri + 3 * t : rp->vtri + 3 * (t - rp->nt);
        int k;
        for (k = 0; k < 3; k++) {
            int32_t p = c[k], q = c[(k + 1) % 3], s;
            for (s = 0; s < 2; s++) {
                int32_t aa = s ? q : p, bb = s ? p : q;
                if (dof[aa] < 0) continue;
                rows[count] = dof[aa]; cols[count] = dof[aa]; vals[count++] = 1;
                if (dof[bb] >= 0) {
                    if (dof[aa] > dof[bb]) { rows[count] = dof[aa]; cols[count] = dof[bb]; vals[count++] = -1; }
                } else {
                    rhs[dof[aa]] += x[2 * bb];
                    rhs[(size_t)nfree + dof[aa]] += x[2 * bb + 1];
                }
            }
        }
    }
    st = infl_sparse_from_triplets(ctx, nfree, nfree, count, rows, cols, vals, 1, &a);
    if (st != INFL_OK) goto done;
    st = infl__design_factor(ctx, &a, 0.0, &chol);
    if (st != INFL_OK) goto done;
    st = infl_cholesky_solve(ctx, chol, 2, rhs, rhs);
    if (st != INFL_OK) goto done;
    for (v = 0; v < n; v++)
        if (dof[v] >= 0) {
            x[2 * v] = rhs[dof[v]];
            x[2 * v + 1] = rhs[(size_t)nfree + dof[v]];
        }
done:
    infl_cholesky_free(ctx, chol);
    infl_sparse_free(ctx, &a);
    infl__free(ctx, dof);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__free(ctx, rhs);
    return st;
}

#define INFL__DESIGN_LBFGS_M 8

infl_status infl_flat_repair(infl_ctx *ctx, const infl_mesh *target, const infl_stretch_hull *hull,
                             const infl_repair_opts *opts, double *uv, infl_overlap_report *after) {
    infl_repair_opts o;
    infl__design_topology topo;
    infl__design_repair rp;
    infl_target_info info;
    infl_status st;
    int32_t t, i, n, loop, nb;
    double *x = NULL, *g = NULL, *xn = NULL, *gn = NULL, *d = NULL, *s_hist = NULL, *y_hist = NULL, rho[INFL__DESIGN_LBFGS_M];
    double e, total_area = 0;
    int iter, mem = 0, head = 0;
    const int32_t *tri;
    memset(after, 0, sizeof *after);
    memset(&rp, 0, sizeof rp);
    if (opts) o = *opts;
    else infl_repair_defaults(&o);
    if (o.max_iterations < 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "repair: max_iterations %d", o.max_iterations);
    if (!uv) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "repair: uv is NULL");
    {
        double p0[2] = {1, 1}, q0[2];
        st = infl_stretch_hull_project(ctx, hull, p0, q0);
        if (st != INFL_OK) return st;
    }
    st = infl_target_check(ctx, target, &info);
    if (st != INFL_OK) return st;
    st = infl__design_topology_build(ctx, target, &topo);
    if (st != INFL_OK) return st;
    tri = target->triangles;
    rp.ctx = ctx;
    rp.mesh = target;
    rp.hull = hull;
    rp.nv = target->num_vertices;
    rp.nt = target->num_triangles;
    rp.nvirt = topo.num_boundary_loops - 1;
    nb = topo.loop_start[topo.num_boundary_loops];
    rp.nvt = nb - (topo.loop_start[info.outer_loop + 1] - topo.loop_start[info.outer_loop]);
    rp.barrier_weight = 1.0;
    rp.barrier_fraction = 0.5;
    n = 2 * (rp.nv + rp.nvirt);
    rp.vtri = INFL__NEW(ctx, int32_t, 3 * (size_t)(rp.nvt > 0 ? rp.nvt : 1));
    rp.area = INFL__NEW(ctx, double, rp.nt);
    rp.grad = INFL__NEW(ctx, double, 6 * (size_t)rp.nt);
    rp.target_det = INFL__NEW(ctx, double, rp.nt);
    rp.seg = INFL__NEW(ctx, int32_t, 2 * (size_t)nb);
    rp.nseg = nb;
    x = INFL__NEW(ctx, double, n);
    g = INFL__NEW(ctx, double, n);
    xn = INFL__NEW(ctx, double, n);
    gn = INFL__NEW(ctx, double, n);
    d = INFL__NEW(ctx, double, n);
    s_hist = INFL__NEW(ctx, double, (size_t)n * INFL__DESIGN_LBFGS_M);
    y_hist = INFL__NEW(ctx, double, (size_t)n * INFL__DESIGN_LBFGS_M);
    if (!rp.vtri || !rp.area || !rp.grad || !rp.target_det || !rp.seg || !x || !g || !xn || !gn || !d || !s_hist || !y_hist) {
        st = infl__no_memory(ctx, "repair");
        goto done;
    }
    /* hole fans (the hole loop runs clockwise in the plane; the fan closes it positively) */
    {
        int32_t vt = 0, virt = rp.nv;
        for (loop = 0; loop < topo.num_boundary_loops; loop++) {
            if (loop == info.outer_loop) continue;
            for (i = topo.loop_start[loop]; i < topo.loop_start[loop + 1]; i++) {
                int32_t h = topo.loop_halfedges[i];
                rp.vtri[3 * vt] = infl__design_head(tri, h);
                rp.vtri[3 * vt + 1] = infl__design_tail(tri, h);
                rp.vtri[3 * vt + 2] = virt;
                vt++;
            }
            virt++;
        }
    }
    for (i = 0; i < nb; i++) {
        rp.seg[2 * i] = infl__design_tail(tri, topo.loop_halfedges[i]);
        rp.seg[2 * i + 1] = infl__design_head(tri, topo.loop_halfedges[i]);
    }
    /* targets from the input map */
    for (t = 0; t < rp.nt; t++) {
        double basis[6], jac[4], u[4], s[2], v[4], p[2];
        rp.area[t] = infl__design_triangle_frame(target->vertices, tri, t, basis, rp.grad + 6 * t);
        total_area += rp.area[t];
        infl__design_triangle_jacobian(uv, tri, t, rp.grad + 6 * t, jac);
        infl__sd_svd2_signed(jac, u, s, v);
        infl__design_hull_project(hull->points, hull->num_points, s, p);
        rp.target_det[t] = p[0] * p[1];
    }
    {
        double mean_det = 0;
        for (t = 0; t < rp.nt; t++) mean_det += rp.area[t] * rp.target_det[t];
        mean_det /= total_area;
        st = infl__design_repair_tutte(ctx, &topo, &rp, info.outer_loop, sqrt(total_area * mean_det / INFL__DESIGN_PI), x);
        if (st != INFL_OK) goto done;
    }
    rp.work = INFL__NEW(ctx, double, n);
    if (!rp.work) { st = infl__no_memory(ctx, "repair"); goto done; }
    st = infl__design_repair_build_precond(ctx, &rp);
    if (st != INFL_OK) goto done;
    if (!infl__design_repair_feasible(&rp, x)) {
        st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "repair: the Tutte embedding of the target is not injective");
        goto done;
    }
    e = infl__design_repair_energy(&rp, x, g);
    for (iter = 0; iter < o.max_iterations; iter++) {
        double gd = 0, step = 1, en = INFINITY, gnorm = 0;
        int k, tries, accepted = 0;
        /* two-loop recursion */
        double alpha[INFL__DESIGN_LBFGS_M];
        for (i = 0; i < n; i++) d[i] = -g[i];
        for (k = 0; k < mem; k++) {
            int idx = (head - 1 - k + INFL__DESIGN_LBFGS_M) % INFL__DESIGN_LBFGS_M;
            double dot = 0;
            for (i = 0; i < n; i++) dot += s_hist[(size_t)idx * n + i] * d[i];
            alpha[k] = rho[idx] * dot;
            for (i = 0; i < n; i++) d[i] -= alpha[k] * y_hist[(size_t)idx * n + i];
        }
        st = infl__design_repair_precondition(ctx, &rp, d); /* H0 = L^-1 */
        if (st != INFL_OK) goto done;
        for (k = mem - 1; k >= 0; k--) {
            int idx = (head - 1 - k + INFL__DESIGN_LBFGS_M) % INFL__DESIGN_LBFGS_M;
            double dot = 0;
            for (i = 0; i < n; i++) dot += y_hist[(size_t)idx * n + i] * d[i];
            for (i = 0; i < n; i++) d[i] += s_hist[(size_t)idx * n + i] * (alpha[k] - rho[idx] * dot);
        }
        for (i = 0; i < n; i++) { gd += g[i] * d[i]; gnorm += g[i] * g[i]; }
        if (!(gd < 0)) { /* not a descent direction: restart with the preconditioned gradient */
            mem = 0;
            for (i = 0; i < n; i++) d[i] = -g[i];
            st = infl__design_repair_precondition(ctx, &rp, d);
            if (st != INFL_OK) goto done;
            gd = 0;
            for (i = 0; i < n; i++) gd += g[i] * d[i];
        }
        if (!(gnorm > 1e-28 * total_area)) break;
        for (tries = 0; tries < 40; tries++, step *= 0.5) {
            for (i = 0; i < n; i++) xn[i] = x[i] + step * d[i];
            if (!infl__design_repair_feasible(&rp, xn)) continue;
            en = infl__design_repair_energy(&rp, xn, gn);
            if (en <= e + 1e-4 * step * gd) { accepted = 1; break; }
        }
        if (!accepted) break; /* blocked: contact or a flat minimum */
        {
            double sy = 0;
            for (i = 0; i < n; i++) {
                s_hist[(size_t)head * n + i] = xn[i] - x[i];
                y_hist[(size_t)head * n + i] = gn[i] - g[i];
                sy += s_hist[(size_t)head * n + i] * y_hist[(size_t)head * n + i];
            }
            if (sy > 0) {
                rho[head] = 1 / sy;
                head = (head + 1) % INFL__DESIGN_LBFGS_M;
                if (mem < INFL__DESIGN_LBFGS_M) mem++;
            }
        }
        memcpy(x, xn, sizeof(double) * (size_t)n);
        memcpy(g, gn, sizeof(double) * (size_t)n);
        if (e - en <= 1e-12 * fabs(e)) { e = en; break; }
        e = en;
        if ((iter & 15) == 0) {
            st = infl__progress(ctx, "flatten repair", (double)iter / (o.max_iterations > 0 ? o.max_iterations : 1));
            if (st != INFL_OK) goto done;
        }
    }
    memcpy(uv, x, sizeof(double) * 2 * (size_t)rp.nv);
    st = infl_flat_overlap_check(ctx, target, uv, after);
done:
    infl__design_topology_free(ctx, &topo);
    infl_cholesky_free(ctx, rp.precond);
    infl__free(ctx, rp.work);
    infl__free(ctx, rp.vtri);
    infl__free(ctx, rp.area);
    infl__free(ctx, rp.grad);
    infl__free(ctx, rp.target_det);
    infl__free(ctx, rp.seg);
    infl__free(ctx, x);
    infl__free(ctx, g);
    infl__free(ctx, xn);
    infl__free(ctx, gn);
    infl__free(ctx, d);
    infl__free(ctx, s_hist);
    infl__free(ctx, y_hist);
    return st;
}
