/* L-BFGS-B: the generalized Cauchy point (BLNZ 1995 §4, Algorithm CP): the first local
   minimizer of the quadratic model along the projected steepest-descent path
   x(t) = P[x - t g]. Breakpoints t_i (where variable i reaches its bound) are taken in
   increasing order from a binary heap; on each segment the model's first and second
   derivatives f', f'' are updated in O(m^2) with p = W^T d and c = W^T (x(t) - x). */

/* Breakpoint min-heap: 4-ary, nodes of 16 bytes placed so that the four children of a
   node share one 64-byte cache line (one miss per level when popping from a large heap). */
typedef struct infl__lb_node {
    double t;
    int32_t var, pad;
} infl__lb_node;

static void infl__lb_heap_sift(infl__lb_node *h, int size, int i) {
    infl__lb_node x = h[i];
    for (;;) {
        int c = 4 * i + 1, k, best;
        double bt;
        if (c >= size) break;
        best = c;
        bt = h[c].t;
        for (k = c + 1; k < c + 4 && k < size; k++)
            if (h[k].t < bt) { bt = h[k].t; best = k; }
        if (!(bt < x.t)) break;
        h[i] = h[best];
        i = best;
    }
    h[i] = x;
}
static void infl__lb_heap_build(infl__lb_node *h, int size) {
    int i;
    for (i = (size - 2) / 4; i >= 0; i--) infl__lb_heap_sift(h, size, i);
}
/* Remove the minimum of a heap of size elements. */
static void infl__lb_heap_pop(infl__lb_node *h, int size, double *tmin, int32_t *vmin) {
    *tmin = h[0].t;
    *vmin = h[0].var;
    h[0] = h[size - 1];
    if (size > 1) infl__lb_heap_sift(h, size - 1, 0);
}

/* Chronological 2col vector from slot sums: [Y^T v ; theta S^T v]. */
static void infl__lb_gather(const infl__lb *lb, const double *slotsum, double *out) {
    int k, col = lb->col, ms = lb->ms;
    for (k = 0; k < col; k++) {
        out[k] = slotsum[lb->slot[k]];
        out[col + k] = lb->theta * slotsum[ms + lb->slot[k]];
    }
}

/* Computes the Cauchy point into lb->z, c = W^T (z - x) into lb->c, the new iwhere,
   the path parameter lb->tsum of the Cauchy point and p = -What^T g (free variables).
   Returns 0, or -1 if the model's curvature is not finite (refresh the memory). */
static int infl__lb_cauchy(infl__lb *lb, const double *x, double sbgnrm) {
    int n = lb->n, ms = lb->ms, m2 = 2 * lb->ms, col = lb->col, col2 = 2 * lb->col, i, j;
    const double *lo = lb->lower, *hi = lb->upper, *g = lb->g;
    double *xcp = lb->z, *dc = lb->d, *bt = lb->rz + 8, *p = lb->p, *c = lb->c, *v = lb->v, *wb = lb->wb;
    double *ps = lb->slotv;
    int32_t *bi = lb->brk;
    /* the heap lives in lb->t and lb->gold (2n doubles, unused until the line search),
       shifted so that node 1 starts a cache line; the slack reaches into lb->rz[0..6]
       (the breakpoint list starts at lb->rz + 8) */
    infl__lb_node *heap = (infl__lb_node *)(void *)lb->t;
    int nbreak = 0, ibkmin = 0, nfree_dir = 0, bnded = 1, nleft, iter, hsize = 0, npool = 0;
    double window = 0.0;
    double bkmin = 0.0, f1 = 0.0, f2, f2_org, dtm, tsum, tj, tj0, dt;
    memcpy(xcp, x, sizeof(double) * (size_t)n);
    lb->nseg = 0;
    lb->tsum = 0.0;
    {
        uintptr_t addr = ((uintptr_t)(void *)lb->t + 15u) & ~(uintptr_t)15u;
        while ((addr + sizeof(infl__lb_node)) % 64 != 0) addr += sizeof(infl__lb_node);
        heap = (infl__lb_node *)addr;
    }
    for (j = 0; j < col2; j++) c[j] = 0.0;
    if (sbgnrm <= 0.0) return 0;
    memset(ps, 0, sizeof(double) * (size_t)m2);
    {
        /* W^T d_c was formed with the last pair when possible (no pass over W here) */
        int need_w = col > 0 && !lb->pnext_valid;
        if (col > 0 && lb->pnext_valid) memcpy(ps, lb->pnext, sizeof(double) * (size_t)m2);
        for (i = 0; i < n; i++) {
            int nb = lb->nbd[i], wh;
            double neggi = infl__lb_cauchy_dir(lb, i, x[i], g[i], &wh);
            lb->iwhere[i] = (int8_t)wh;
            if (wh != 0 && wh != -1) {
                dc[i] = 0.0;
                continue;
            }
            dc[i] = neggi;
            f1 -= neggi * neggi;
            if (need_w) {
                const double *wi = lb->w + (size_t)i * (size_t)m2;
                for (j = 0; j < m2; j++) ps[j] += wi[j] * neggi;
            }
            if ((nb == 1 || nb == 2) && neggi < 0.0) {
                bt[nbreak] = (x[i] - lo[i]) / (-neggi);
                bi[nbreak] = i;
                if (nbreak == 0 || bt[nbreak] < bkmin) { bkmin = bt[nbreak]; ibkmin = nbreak; }
                nbreak++;
            } else if (nb >= 2 && neggi > 0.0) {
                bt[nbreak] = (hi[i] - x[i]) / neggi;
                bi[nbreak] = i;
                if (nbreak == 0 || bt[nbreak] < bkmin) { bkmin = bt[nbreak]; ibkmin = nbreak; }
                nbreak++;
            } else {
                nfree_dir++;
                if (fabs(neggi) > 0.0) bnded = 0;
            }
        }
    }
    infl__lb_gather(lb, ps, p);
    if (nbreak == 0 && nfree_dir == 0) return 0; /* the path is the point x */
    f2 = -lb->theta * f1;
    f2_org = f2;
    if (col > 0) {
        infl__lb_bmv(lb, p, v);
        for (j = 0; j < col2; j++) f2 -= v[j] * p[j];
    }
    if (!isfinite(f2) || !(f2 > 0.0)) return -1;
    dtm = -f1 / f2;
    tsum = 0.0;
    lb->nseg = 1;
    if (nbreak > 0) {
        nleft = nbreak;
        iter = 1;
        tj = 0.0;
        for (;;) {
            int32_t ibp;
            double dibp, dibp2, zibp;
            tj0 = tj;
            if (iter == 1) {
                tj = bkmin;
                ibp = bi[ibkmin];
            } else {
                if (iter == 2) {
                    /* the first breakpoint is used; the others wait in a pool */
                    if (ibkmin != nbreak - 1) { bt[ibkmin] = bt[nbreak - 1]; bi[ibkmin] = bi[nbreak - 1]; }
                    npool = nleft;
                    window = tj + fmax(dtm, 0.0);   /* the minimizer of the current segment's model */
                    if (!(window > tj)) window = 2.0 * tj;
                }
                if (hsize == 0) {
                    /* heap the pooled breakpoints t <= window (all later ones are larger), so
                       that breakpoints beyond the Cauchy point are never sorted */
                    for (;;) {
                        int b, keep = 0;
                        double pmin = INFINITY;
                        for (b = 0; b < npool; b++) {
                            if (bt[b] <= window) {
                                heap[hsize].t = bt[b];
                                heap[hsize].var = bi[b];
                                heap[hsize].pad = 0;
                                hsize++;
                            } else {
                                if (bt[b] < pmin) pmin = bt[b];
                                bt[keep] = bt[b];
                                bi[keep] = bi[b];
                                keep++;
                            }
                        }
                        npool = keep;
                        if (hsize > 0) break;
                        window = fmax(2.0 * window, pmin);
                    }
                    infl__lb_heap_build(heap, hsize);
                    window = 2.0 * window;   /* small heaps stay in cache */
                }
                infl__lb_heap_pop(heap, hsize, &tj, &ibp);
                hsize--;
            }
            dt = tj - tj0;
            if (dtm < dt) break;  /* the minimizer lies inside this segment */
            /* move to the breakpoint and fix variable ibp on its bound */
            tsum += dt;
            nleft--;
            iter++;
            dibp = dc[ibp];
            dc[ibp] = 0.0;
            if (dibp > 0.0) { zibp = hi[ibp] - x[ibp]; xcp[ibp] = hi[ibp]; lb->iwhere[ibp] = 2; }
            else { zibp = lo[ibp] - x[ibp]; xcp[ibp] = lo[ibp]; lb->iwhere[ibp] = 1; }
            if (nleft == 0 && nbreak == n) {
                /* every variable is on a bound */
                for (j = 0; j < col2; j++) c[j] += dt * p[j];
                lb->tsum = tsum;
                return 0;
            }
            lb->nseg++;
            dibp2 = dibp * dibp;
            f1 = f1 + dt * f2 + dibp2 - lb->theta * dibp * zibp;
            f2 -= lb->theta * dibp2;
            if (col > 0) {
                const double *wi = lb->w + (size_t)ibp * (size_t)m2;
                double wmc = 0.0, wmp = 0.0, wmw = 0.0;
                for (j = 0; j < col2; j++) c[j] += dt * p[j];
                for (j = 0; j < col; j++) {
                    wb[j] = wi[lb->slot[j]];
                    wb[col + j] = lb->theta * wi[ms + lb->slot[j]];
                }
                infl__lb_bmv(lb, wb, v);
                for (j = 0; j < col2; j++) { wmc += c[j] * v[j]; wmp += p[j] * v[j]; wmw += wb[j] * v[j]; }
                for (j = 0; j < col2; j++) p[j] -= dibp * wb[j];
                f1 += dibp * wmc;
                f2 += 2.0 * dibp * wmp - dibp2 * wmw;
            }
            f2 = fmax(INFL__LB_EPS * f2_org, f2);
            if (nleft > 0) {
                dtm = -f1 / f2;
                continue;
            }
            if (bnded) { f1 = 0.0; f2 = 0.0; dtm = 0.0; }
            else dtm = -f1 / f2;
            break;
        }
    }
    if (dtm <= 0.0) dtm = 0.0;
    tsum += dtm;
    for (i = 0; i < n; i++) xcp[i] += tsum * dc[i];
    for (j = 0; j < col2; j++) c[j] += dtm * p[j];
    lb->tsum = tsum;
    /* here p = -What^T g over the variables that are free at the Cauchy point (each fixed
       breakpoint variable was subtracted), which the subspace step reuses */
    return 0;
}
