/* homog — the u block split by the exchange of the sheets.

   Every cell problem is invariant under the exchange T of the top and bottom sheets
   (a reflection about the mid-plane; homog_cell.c makes the volume exactly invariant).
   At a state symmetric under T with kappa = 0 the Hessian commutes with T, so the
   u block is block diagonal in the eigenspaces of T:
     symmetric (+1):     mean in-plane motion (dx_t = dx_b) and half height (dz_t = -dz_b)
                         of a top/bottom pair; in-plane motion of a fused node;
     antisymmetric (-1): relative in-plane motion (dx_t = -dx_b) and common height
                         (dz_t = dz_b) of a pair; height of a fused node.
   With the orthonormal bases P_s, P_a of the two spaces (weights 1/sqrt(2) on pairs),
   P_s^T (H + shift I) P_s and P_a^T (H + shift I) P_a are the two diagonal blocks;
   each has about half the unknowns of the u block and a third to a quarter of its
   factorization work. The planar Newton stage (whose steps stay symmetric) needs only
   the symmetric block; the stretching columns (s1 s2 s3) lie in the symmetric space, the
   kappa column in the antisymmetric one. The pinned node (a fused vertex, on the
   mid-plane) has no reduced unknowns. Used only when the pin is fused. */
#include "homog.h"
#include <math.h>
#include <string.h>

#define INFL__HSYM_R2 0.70710678118654752440

void infl__homog_reduced_free(infl_ctx *ctx, infl__homog_reduced *r) {
    infl__free(ctx, r->dof);
    infl__free(ctx, r->coef);
    infl__free(ctx, r->slot);
    infl__free(ctx, r->tcoef);
    infl_sparse_free(ctx, &r->a);
    if (r->chol) infl_cholesky_free(ctx, r->chol);
    memset(r, 0, sizeof *r);
}

/* which 0: symmetric space, 1: antisymmetric. The block's pattern and weights come from the
   entries of the assembled u block (c->huu, lower): (P^T H P)_ab = sum c_g c_g' H_gg'; a stored
   lower entry (g > g') stands for both (g, g') and (g', g), so it counts twice when both map to
   one reduced unknown. Pin rows map to nothing. */
infl_status infl__homog_reduced_init(infl_ctx *ctx, infl__homog_cell *c, int which) {
    infl__homog_reduced *r = &c->reduced[which];
    int32_t nu3 = 3 * c->nu, i, j, n, next = 0, *kind = NULL, *partner = NULL, *ri = NULL, *rj = NULL;
    int64_t p, m = 0, nnz = c->huu.col_ptr[c->huu.num_cols];
    infl_status st = INFL_OK;
    memset(r, 0, sizeof *r);
    r->dof = INFL__NEW(ctx, int32_t, nu3);
    r->coef = INFL__NEW(ctx, double, nu3);
    r->slot = INFL__NEW(ctx, int64_t, nnz);
    r->tcoef = INFL__NEW(ctx, double, nnz);
    kind = INFL__NEW(ctx, int32_t, c->nu);
    partner = INFL__NEW(ctx, int32_t, c->nu);
    ri = INFL__NEW(ctx, int32_t, nnz);
    rj = INFL__NEW(ctx, int32_t, nnz);
    if (!r->dof || !r->coef || !r->slot || !r->tcoef || !kind || !partner || !ri || !rj) {
        st = infl__no_memory(ctx, "symmetry blocks");
        goto done;
    }
    for (i = 0; i < c->nv; i++) {
        int32_t t = c->node_of[i], b = c->node_of[c->nv + i];
        kind[t] = t == b ? 0 : 1;
        kind[b] = t == b ? 0 : 2;
        partner[t] = b;
        partner[b] = t;
    }
    for (i = 0; i < nu3; i++) { r->dof[i] = -1; r->coef[i] = 0.0; }
    for (n = 0; n < c->nu; n++) {
        int d;
        if (n == c->pin_node || kind[n] == 2) continue;
        if (kind[n] == 0) {
            if (which == 0) {
                r->dof[3 * n] = next++; r->coef[3 * n] = 1.0;
                r->dof[3 * n + 1] = next++; r->coef[3 * n + 1] = 1.0;
            } else {
                r->dof[3 * n + 2] = next++; r->coef[3 * n + 2] = 1.0;
            }
            continue;
        }
        for (d = 0; d < 3; d++) {
            int32_t b = partner[n];
            /* symmetric: (1, 1) in x, y and (1, -1) in z; antisymmetric: (1, -1) in x, y and (1, 1) in z */
            double sb = (which == 0) == (d < 2) ? 1.0 : -1.0;
            r->dof[3 * n + d] = next;
            r->coef[3 * n + d] = INFL__HSYM_R2;
            r->dof[3 * b + d] = next++;
            r->coef[3 * b + d] = sb * INFL__HSYM_R2;
        }
    }
    r->n = next;
    if (next == 0) { st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "cell mesh: no free unknowns"); goto done; }
    for (j = 0; j < c->huu.num_cols; j++)
        for (p = c->huu.col_ptr[j]; p < c->huu.col_ptr[j + 1]; p++) {
            int32_t g = c->huu.row_index[p], a = r->dof[g], b = r->dof[j];
            double w;
            r->slot[p] = -1;
            r->tcoef[p] = 0.0;
            if (a < 0 || b < 0) continue;
            /* 1/sqrt(2)^2 = 1/2 exactly, so that the penalty of the antisymmetric space cancels exactly */
            w = (fabs(r->coef[g]) < 1.0 && fabs(r->coef[j]) < 1.0) ? 0.5 : fabs(r->coef[g] * r->coef[j]);
            if ((r->coef[g] < 0) != (r->coef[j] < 0)) w = -w;
            if (a == b && g != j) w *= 2.0;
            r->tcoef[p] = w;
            ri[m] = a > b ? a : b;
            rj[m] = a > b ? b : a;
            r->slot[p] = m++; /* index into the compact list for now */
        }
    {
        int64_t *cslot = INFL__NEW(ctx, int64_t, m > 0 ? m : 1);
        if (!cslot) { st = infl__no_memory(ctx, "symmetry blocks"); goto done; }
        st = infl_sparse_pattern_from_triplets(ctx, r->n, r->n, m, ri, rj, 1, &r->a, cslot);
        if (st == INFL_OK)
            for (p = 0; p < nnz; p++)
                if (r->slot[p] >= 0) r->slot[p] = cslot[r->slot[p]];
        infl__free(ctx, cslot);
    }
done:
    infl__free(ctx, kind);
    infl__free(ctx, partner);
    infl__free(ctx, ri);
    infl__free(ctx, rj);
    if (st) infl__homog_reduced_free(ctx, r);
    return st;
}

/* values of the block from the assembled u block (c->huu) */
void infl__homog_reduced_assemble(infl__homog_cell *c, int which) {
    infl__homog_reduced *r = &c->reduced[which];
    int64_t p, nnz = r->a.col_ptr[r->a.num_cols], nfull = c->huu.col_ptr[c->huu.num_cols];
    memset(r->a.values, 0, sizeof(double) * (size_t)nnz);
    for (p = 0; p < nfull; p++)
        if (r->slot[p] >= 0) r->a.values[r->slot[p]] += r->tcoef[p] * c->huu.values[p];
}

/* y (r->n x ncols) = P^T x (3nu x ncols), column-major */
void infl__homog_reduced_project(const infl__homog_cell *c, int which, int ncols, const double *x, double *y) {
    const infl__homog_reduced *r = &c->reduced[which];
    int32_t nu3 = 3 * c->nu, g;
    int j;
    for (j = 0; j < ncols; j++) {
        const double *xc = x + (size_t)j * nu3;
        double *yc = y + (size_t)j * r->n;
        memset(yc, 0, sizeof(double) * (size_t)r->n);
        for (g = 0; g < nu3; g++)
            if (r->dof[g] >= 0) yc[r->dof[g]] += r->coef[g] * xc[g];
    }
}

/* x (3nu) += P y (r->n) */
void infl__homog_reduced_expand_add(const infl__homog_cell *c, int which, const double *y, double *x) {
    const infl__homog_reduced *r = &c->reduced[which];
    int32_t nu3 = 3 * c->nu, g;
    for (g = 0; g < nu3; g++)
        if (r->dof[g] >= 0) x[g] += r->coef[g] * y[r->dof[g]];
}

infl_status infl__homog_reduced_factor(infl_ctx *ctx, infl__homog_cell *c, int which, double shift) {
    infl__homog_reduced *r = &c->reduced[which];
    infl_status st;
    double t0;
    if (!r->chol) {
        st = infl_cholesky_analyze(ctx, &r->a, NULL, &r->chol);
        if (st) return st;
    }
    t0 = infl__homog_cpu_seconds();
    st = infl_cholesky_factor(ctx, r->chol, &r->a, shift);
    c->prof.factor_s += infl__homog_cpu_seconds() - t0;
    c->prof.factorizations++;
    if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) c->prof.failed_factorizations++;
    return st;
}

infl_status infl__homog_reduced_solve(infl_ctx *ctx, infl__homog_cell *c, int which, int nrhs, const double *b,
                                      double *x) {
    double t0 = infl__homog_cpu_seconds();
    infl_status st = infl_cholesky_solve(ctx, c->reduced[which].chol, nrhs, b, x);
    c->prof.solve_s += infl__homog_cpu_seconds() - t0;
    c->prof.solves += nrhs;
    return st;
}
