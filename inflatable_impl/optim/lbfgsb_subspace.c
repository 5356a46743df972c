/* L-BFGS-B: free/active sets at the Cauchy point and the direct primal subspace
   minimization (BLNZ 1995 §5.1) with the Morales–Nocedal (2011) change: the
   unconstrained subspace minimizer is projected onto the box and used unless that
   makes an ascent direction, in which case the step is truncated at the first bound
   (the 1995 rule). */

static double infl__lb_clamp(const infl__lb *lb, int i, double v) {
    int nb = lb->nbd[i];
    if ((nb == 1 || nb == 2) && v < lb->lower[i]) v = lb->lower[i];
    if (nb >= 2 && v > lb->upper[i]) v = lb->upper[i];
    return v;
}

/* Minimize the model over the free variables starting from the Cauchy point z (with
   c = W^T (z - x) from the Cauchy step); writes the result into lb->z. x is the iterate.
   Returns 0, or nonzero when the memory must be refreshed. */
#ifndef INFL__LB_SUB_AHEAD
#define INFL__LB_SUB_AHEAD 32   /* rows ahead prefetched by the subspace pass */
#endif
static int infl__lb_subspace(infl__lb *lb, const double *x) {
    int m = lb->m, ms = lb->ms, m2 = 2 * lb->ms, col = lb->col, col2 = 2 * col, nfree = lb->nfree, ii, j, k;
    double th = lb->theta, *z = lb->z, *rz = lb->rz, *sv = lb->slotv, *wv = lb->v;
    const double *g = lb->g;
    double *a = lb->acc, *bsl = lb->acc + 2 * m;   /* slot vectors (2 ms used) */
    int projected = 0, fused = !lb->constrained;
    double ddp = lb->ddp_fixed, dtd = 0.0, gd = 0.0;
    /* without bounds z = x (no Cauchy search): the base point is read from x, and the pass
       also does the line search's setup (d = z - x, d^T d, g^T d, the copies of x and g,
       in the same order as the driver's own loop) */
    const double *zb = fused ? x : z;   /* (z - x)^T g: the fixed variables' part from the Cauchy pass */
    /* With q = -g - theta (z - x) on Z, the negated reduced gradient is
       r = q + What a, a = M c (BLNZ eq. 5.4), and the step is
       d = (r + What u / theta) / theta, u = N^{-1} What^T r. What^T r is formed without a
       pass over the rows when the Cauchy step ran: on Z, z - x = -tsum g, so
       What^T q = (1 - theta tsum) p with p = -What^T g from the Cauchy search, and
       What^T What a comes from the Gram blocks. */
    for (j = 0; j < m2; j++) a[j] = 0.0;
    if (lb->constrained) {
        double *mc = lb->tmp, *p = lb->p, scale = 1.0 - th * lb->tsum;
        infl__lb_bmv(lb, lb->c, mc);
        for (k = 0; k < col; k++) {
            a[lb->slot[k]] = mc[k];
            a[ms + lb->slot[k]] = th * mc[col + k];
        }
        for (k = 0; k < col; k++) {
            double s1 = scale * p[k], s2 = scale * p[col + k];
            for (j = 0; j < col; j++) {
                double yy = k >= j ? lb->zyy[k * m + j] : lb->zyy[j * m + k];
                double ss = k >= j ? lb->ss[k * m + j] - lb->ass[k * m + j] : lb->ss[j * m + k] - lb->ass[j * m + k];
                /* What^T What = [[Y'ZZ'Y, theta Y'ZZ'S], [theta S'ZZ'Y, theta^2 S'ZZ'S]] */
                s1 += yy * mc[j] + th * lb->zsy[j * m + k] * mc[col + j];
                s2 += th * lb->zsy[k * m + j] * mc[j] + th * th * ss * mc[col + j];
            }
            wv[k] = s1;
            wv[col + k] = s2;
        }
    } else if (lb->pnext_valid) {
        infl__lb_gather(lb, lb->pnext, wv);   /* -W^T g, formed with the last pair */
    } else {
        memset(sv, 0, sizeof(double) * (size_t)m2);
        for (ii = 0; ii < nfree; ii++) {
            int i = lb->ind[ii];
            const double *wi = lb->w + (size_t)i * (size_t)m2;
            double r = -g[i];
            for (j = 0; j < m2; j++) sv[j] += wi[j] * r;
        }
        infl__lb_gather(lb, sv, wv);
    }
    infl__lb_ksolve(lb, wv);
    for (j = 0; j < m2; j++) bsl[j] = 0.0;
    for (k = 0; k < col; k++) {
        bsl[lb->slot[k]] = a[lb->slot[k]] + wv[k] / th;
        bsl[ms + lb->slot[k]] = a[ms + lb->slot[k]] + wv[col + k];
    }
    (void)col2;
    /* projected step; lb->d keeps the Cauchy point of the free variables. Eight rows at a
       time: their dot products with bsl are independent chains (each still summed in slot
       order), which hides the adder latency. */
    for (ii = 0; ii < nfree; ii += 8) {
        int cnt = nfree - ii < 8 ? nfree - ii : 8, q;
        int iv[8];
        double dk[8];
        for (q = 0; q < 8; q++) iv[q] = lb->ind[ii + (q < cnt ? q : 0)];
        if (ii + INFL__LB_SUB_AHEAD + 8 < nfree) {   /* fetch the rows of a later block */
            for (q = 0; q < 8; q++) {
                const char *pw = (const char *)(lb->w + (size_t)lb->ind[ii + INFL__LB_SUB_AHEAD + q] * (size_t)m2);
                INFL__LB_PREFETCH(pw);
                INFL__LB_PREFETCH(pw + 64);
                INFL__LB_PREFETCH(pw + 8 * m2 - 8);
            }
        }
        {
            const double *w0 = lb->w + (size_t)iv[0] * (size_t)m2, *w1 = lb->w + (size_t)iv[1] * (size_t)m2, *w2 = lb->w + (size_t)iv[2] * (size_t)m2, *w3 = lb->w + (size_t)iv[3] * (size_t)m2, *w4 = lb->w + (size_t)iv[4] * (size_t)m2, *w5 = lb->w + (size_t)iv[5] * (size_t)m2, *w6 = lb->w + (size_t)iv[6] * (size_t)m2, *w7 = lb->w + (size_t)iv[7] * (size_t)m2;
            double d0 = -g[iv[0]] - th * (zb[iv[0]] - x[iv[0]]);
            double d1 = -g[iv[1]] - th * (zb[iv[1]] - x[iv[1]]);
            double d2 = -g[iv[2]] - th * (zb[iv[2]] - x[iv[2]]);
            double d3 = -g[iv[3]] - th * (zb[iv[3]] - x[iv[3]]);
            double d4 = -g[iv[4]] - th * (zb[iv[4]] - x[iv[4]]);
            double d5 = -g[iv[5]] - th * (zb[iv[5]] - x[iv[5]]);
            double d6 = -g[iv[6]] - th * (zb[iv[6]] - x[iv[6]]);
            double d7 = -g[iv[7]] - th * (zb[iv[7]] - x[iv[7]]);
            if (col == ms) {
                for (j = 0; j < m2; j++) {
                    double b = bsl[j];
                    d0 += w0[j] * b;
                    d1 += w1[j] * b;
                    d2 += w2[j] * b;
                    d3 += w3[j] * b;
                    d4 += w4[j] * b;
                    d5 += w5[j] * b;
                    d6 += w6[j] * b;
                    d7 += w7[j] * b;
                }
            } else {   /* slots 0..col-1 only (head = 0); the others may hold stale values */
                for (j = 0; j < col; j++) {
                    double b = bsl[j], c2 = bsl[ms + j];
                    d0 += w0[j] * b + w0[ms + j] * c2;
                    d1 += w1[j] * b + w1[ms + j] * c2;
                    d2 += w2[j] * b + w2[ms + j] * c2;
                    d3 += w3[j] * b + w3[ms + j] * c2;
                    d4 += w4[j] * b + w4[ms + j] * c2;
                    d5 += w5[j] * b + w5[ms + j] * c2;
                    d6 += w6[j] * b + w6[ms + j] * c2;
                    d7 += w7[j] * b + w7[ms + j] * c2;
                }
            }
            dk[0] = d0 / th;
            dk[1] = d1 / th;
            dk[2] = d2 / th;
            dk[3] = d3 / th;
            dk[4] = d4 / th;
            dk[5] = d5 / th;
            dk[6] = d6 / th;
            dk[7] = d7 / th;
        }
        if (fused) {
            for (q = 0; q < cnt; q++) {
                int i = iv[q];
                double xi = x[i], gi = g[i], zk = xi + dk[q], di;
                if (!isfinite(dk[q])) return -3;
                z[i] = zk;
                di = zk - xi;
                lb->d[i] = di;
                dtd += di * di;
                gd += gi * di;
                lb->t[i] = xi;
                lb->gold[i] = gi;
            }
            continue;
        }
        for (q = 0; q < cnt; q++) {
            int i = iv[q], nb = lb->nbd[i];
            double zi = z[i], zk;
            if (!isfinite(dk[q])) return -3;
            rz[ii + q] = dk[q];
            lb->d[i] = zi;
            zk = zi + dk[q];
            if (nb != 0) {   /* clamp by selects; projected if the result lies on a bound */
                if (nb == 2) {
                    double l = lb->lower[i], u = lb->upper[i];
                    zk = zk < l ? l : zk;
                    zk = zk > u ? u : zk;
                    projected |= (zk == l) | (zk == u);
                } else if (nb == 1) {
                    double l = lb->lower[i];
                    zk = zk < l ? l : zk;
                    projected |= zk == l;
                } else {
                    double u = lb->upper[i];
                    zk = zk > u ? u : zk;
                    projected |= zk == u;
                }
            }
            z[i] = zk;
            ddp += (zk - x[i]) * g[i];
        }
    }
    lb->fused = fused;
    lb->fused_dtd = dtd;
    lb->fused_gd = gd;
    if (projected) {
        /* is the projected point still a descent direction from x? */
        if (ddp > 0.0) {
            /* no: back to the Cauchy point and truncate the step at the first bound */
            double alpha = 1.0, temp1 = 1.0;
            int ibd = -1;
            for (ii = 0; ii < nfree; ii++) {
                int iv = lb->ind[ii], nb = lb->nbd[iv];
                double dk = rz[ii], xc = lb->d[iv];
                z[iv] = xc;
                if (nb == 0) continue;
                if (dk < 0.0 && nb <= 2) {
                    double t2 = lb->lower[iv] - xc;
                    if (t2 >= 0.0) temp1 = 0.0;
                    else if (dk * alpha < t2) temp1 = t2 / dk;
                } else if (dk > 0.0 && nb >= 2) {
                    double t2 = lb->upper[iv] - xc;
                    if (t2 <= 0.0) temp1 = 0.0;
                    else if (dk * alpha > t2) temp1 = t2 / dk;
                }
                if (temp1 < alpha) { alpha = temp1; ibd = ii; }
            }
            if (alpha < 1.0 && ibd >= 0) {
                int iv = lb->ind[ibd];
                double dk = rz[ibd];
                if (dk > 0.0) { z[iv] = lb->upper[iv]; rz[ibd] = 0.0; }
                else if (dk < 0.0) { z[iv] = lb->lower[iv]; rz[ibd] = 0.0; }
            }
            for (ii = 0; ii < nfree; ii++) {
                int iv = lb->ind[ii];
                z[iv] += alpha * rz[ii];
            }
        }
    }
    return 0;
}
