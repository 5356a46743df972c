/* design — rigid alignment of an inflated sheet to the target: the free equilibrium's
   frame is arbitrary, so its shape error is measured after the rigid motion that best
   fits the fused vertices to seed points (their target points), refined by closest
   points on the target (ICP). Used by the flow's measurement and its re-mesh check. */
#include "design.h"
#include <math.h>
#include <string.h>

/* Rotation R and translation t minimizing sum |R p_i + t - q_i|^2 (Kabsch, proper). */
void infl__flow_rigid_fit(int32_t n, const double *p, const double *q, double r[9], double t[3]) {
    double pc[3] = {0, 0, 0}, qc[3] = {0, 0, 0}, h[9] = {0}, hth[9], lam[3], vec[9], v[3][3], u[3][3];
    int32_t i;
    int a, b, c, order[3] = {0, 1, 2};
    for (i = 0; i < n; i++)
        for (a = 0; a < 3; a++) {
            pc[a] += p[3 * (size_t)i + a] / n;
            qc[a] += q[3 * (size_t)i + a] / n;
        }
    for (i = 0; i < n; i++)
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) h[3 * a + b] += (p[3 * (size_t)i + a] - pc[a]) * (q[3 * (size_t)i + b] - qc[b]);
    /* H = U S V'^T in the convention p -> q: R = sum_k w_k z_k^T with H^T H eigenvectors */
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double s = 0;
            for (c = 0; c < 3; c++) s += h[3 * c + a] * h[3 * c + b];
            hth[3 * a + b] = s;
        }
    infl__sd_sym3_eigen(hth, lam, vec);
    /* sort eigenpairs descending */
    for (a = 0; a < 3; a++)
        for (b = a + 1; b < 3; b++)
            if (lam[order[b]] > lam[order[a]]) { c = order[a]; order[a] = order[b]; order[b] = c; }
    /* vec columns are eigenvectors (q[3*row + col]) */
    for (a = 0; a < 2; a++) {
        double s = sqrt(fmax(lam[order[a]], 0)), norm = 0;
        for (b = 0; b < 3; b++) v[a][b] = vec[3 * b + order[a]];
        for (b = 0; b < 3; b++) {
            double sum = 0;
            for (c = 0; c < 3; c++) sum += h[3 * b + c] * v[a][c];
            u[a][b] = s > 0 ? sum / s : (b == a);
            norm += u[a][b] * u[a][b];
        }
        norm = sqrt(norm);
        for (b = 0; b < 3; b++) u[a][b] = norm > 0 ? u[a][b] / norm : (b == a);
    }
    /* right-handed completion: proper rotation */
    v[2][0] = v[0][1] * v[1][2] - v[0][2] * v[1][1];
    v[2][1] = v[0][2] * v[1][0] - v[0][0] * v[1][2];
    v[2][2] = v[0][0] * v[1][1] - v[0][1] * v[1][0];
    u[2][0] = u[0][1] * u[1][2] - u[0][2] * u[1][1];
    u[2][1] = u[0][2] * u[1][0] - u[0][0] * u[1][2];
    u[2][2] = u[0][0] * u[1][1] - u[0][1] * u[1][0];
    /* H maps q-directions v_k to p-directions u_k: R = sum_k v_k u_k^T sends u_k to v_k */
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) r[3 * a + b] = v[0][a] * u[0][b] + v[1][a] * u[1][b] + v[2][a] * u[2][b];
    for (a = 0; a < 3; a++) t[a] = qc[a] - (r[3 * a] * pc[0] + r[3 * a + 1] * pc[1] + r[3 * a + 2] * pc[2]);
}

void infl__flow_apply(const double r[9], const double t[3], int32_t n, const double *in, double *out) {
    int32_t i;
    for (i = 0; i < n; i++) {
        const double *x = in + 3 * (size_t)i;
        double y[3];
        int a;
        for (a = 0; a < 3; a++) y[a] = r[3 * a] * x[0] + r[3 * a + 1] * x[1] + r[3 * a + 2] * x[2] + t[a];
        memcpy(out + 3 * (size_t)i, y, sizeof y);
    }
}

/* R, t fitting the n points p (3 each) to the seeds q, then `rounds` closest-point
   refinements on the target */
infl_status infl__flow_align(infl_ctx *ctx, const infl_mesh_bvh *target_bvh, int32_t n, const double *p, const double *q,
                             int rounds, double r[9], double t[3]) {
    double *moved = INFL__NEW(ctx, double, 6 * (size_t)(n > 0 ? n : 1)), *closest;
    int32_t i;
    if (!moved) return infl__no_memory(ctx, "design");
    closest = moved + 3 * (size_t)n;
    infl__flow_rigid_fit(n, p, q, r, t);
    for (int icp = 0; icp < rounds; icp++) {
        infl__flow_apply(r, t, n, p, moved);
        for (i = 0; i < n; i++) {
            infl_closest_point cp;
            infl_mesh_bvh_closest(target_bvh, moved + 3 * (size_t)i, &cp);
            memcpy(closest + 3 * (size_t)i, cp.point, 3 * sizeof(double));
        }
        infl__flow_rigid_fit(n, p, closest, r, t);
    }
    infl__free(ctx, moved);
    return INFL_OK;
}

/* the positions (3 per vertex) of the fused vertices, in vertex order, packed into out;
   returns their count */
int32_t infl__flow_gather_fused(int32_t nv, const double *fused, const double *pos, double *out) {
    int32_t n = 0;
    for (int32_t v = 0; v < nv; v++)
        if (fused && fused[v] != 0) memcpy(out + 3 * (size_t)n++, pos + 3 * (size_t)v, 3 * sizeof(double));
    return n;
}

/* mean and max distance of the fused vertices of `top` (already in the target's frame)
   to the target, over the bbox diagonal */
void infl__flow_error(const infl_mesh_bvh *target_bvh, int32_t nv, const double *fused, const double *top, double diagonal,
                      double *mean_rel, double *max_rel) {
    double sum = 0, mx = 0;
    int32_t n = 0;
    for (int32_t v = 0; v < nv; v++) {
        infl_closest_point cp;
        if (!(fused && fused[v] != 0)) continue;
        infl_mesh_bvh_closest(target_bvh, top + 3 * (size_t)v, &cp);
        sum += cp.distance;
        mx = fmax(mx, cp.distance);
        n++;
    }
    *mean_rel = n ? sum / n / diagonal : 0;
    *max_rel = mx / diagonal;
}

/* mean distance between the fused vertices packed in `held` (infl__flow_gather_fused's
   order) and the same vertices of `pos` (3 per vertex) */
double infl__flow_shift(int32_t nv, const double *fused, const double *held, const double *pos) {
    double sum = 0;
    int32_t n = 0;
    for (int32_t v = 0; v < nv; v++) {
        const double *a, *b;
        if (!(fused && fused[v] != 0)) continue;
        a = held + 3 * (size_t)n++;
        b = pos + 3 * (size_t)v;
        sum += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
    return n ? sum / n : 0;
}
