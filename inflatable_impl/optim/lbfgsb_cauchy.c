/* L-BFGS-B: the generalized Cauchy point (BLNZ 1995 §4, Algorithm CP): the first local
   minimizer of the quadratic model along the projected steepest-descent path
   x(t) = P[x - t g]. Breakpoints t_i (where variable i reaches its bound) are taken in
   increasing order (a heap for a few, a radix sort for many); on each segment the model's first and second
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

/* Sort h[0..size) by t: LSD radix sort (4 digits of 11 bits: the 44 bits below the
   common prefix of the keys, a t >= 0 compared as its bit pattern), ping-ponging with the
   scratch arrays st/sv (size entries each), then an insertion pass for keys that agree in
   those bits. Returns -1 (h then holds the same nodes, in some order) if the insertion
   pass would be long, so the caller heaps them instead. cnt: 4 * 2048 counters. */
#define INFL__LB_RADIX 11
static int infl__lb_sort_nodes(infl__lb_node *h, int size, double *st, int32_t *sv, uint32_t *cnt) {
    uint64_t kmin = UINT64_MAX, kmax = 0, span;
    int i, p, shift = 0, top = 0, moves = 0, limit = 8 * size + 4096;
    const int nb = 1 << INFL__LB_RADIX;
    for (i = 0; i < size; i++) {
        uint64_t k;
        memcpy(&k, &h[i].t, sizeof k);
        if (k < kmin) kmin = k;
        if (k > kmax) kmax = k;
    }
    span = kmax - kmin;
    while (top < 64 && (span >> top) != 0) top++;   /* bits that differ */
    if (top > 4 * INFL__LB_RADIX) shift = top - 4 * INFL__LB_RADIX;
    memset(cnt, 0, sizeof(uint32_t) * 4 * (size_t)nb);
    for (i = 0; i < size; i++) {
        uint64_t k;
        memcpy(&k, &h[i].t, sizeof k);
        k = (k - kmin) >> shift;
        for (p = 0; p < 4; p++) cnt[p * nb + (int)((k >> (p * INFL__LB_RADIX)) & (uint64_t)(nb - 1))]++;
    }
    for (p = 0; p < 4; p++) {
        uint32_t *c = cnt + p * nb, sum = 0;
        int b, sh = shift + p * INFL__LB_RADIX;
        for (b = 0; b < nb; b++) { uint32_t t = c[b]; c[b] = sum; sum += t; }
        if (p % 2 == 0) {   /* nodes -> scratch */
            for (i = 0; i < size; i++) {
                uint64_t k;
                uint32_t at;
                memcpy(&k, &h[i].t, sizeof k);
                at = c[(int)(((k - kmin) >> sh) & (uint64_t)(nb - 1))]++;
                st[at] = h[i].t;
                sv[at] = h[i].var;
            }
        } else {            /* scratch -> nodes */
            for (i = 0; i < size; i++) {
                uint64_t k;
                uint32_t at;
                memcpy(&k, &st[i], sizeof k);
                at = c[(int)(((k - kmin) >> sh) & (uint64_t)(nb - 1))]++;
                h[at].t = st[i];
                h[at].var = sv[i];
                h[at].pad = 0;
            }
        }
    }
    if (shift == 0) return 0;
    for (i = 1; i < size; i++) {
        infl__lb_node x = h[i];
        int j = i;
        while (j > 0 && x.t < h[j - 1].t) { h[j] = h[j - 1]; j--; }
        h[j] = x;
        moves += i - j;
        if (moves > limit) return -1;
    }
    return 0;
}
#define INFL__LB_SORT_MIN 16384   /* windows with at least this many breakpoints are sorted */
#define INFL__LB_AHEAD 16         /* prefetch distance in a sorted window */

/* Chronological 2col vector from slot sums: [Y^T v ; theta S^T v]. */
static void infl__lb_gather(const infl__lb *lb, const double *slotsum, double *out) {
    int k, col = lb->col, ms = lb->ms;
    for (k = 0; k < col; k++) {
        out[k] = slotsum[lb->slot[k]];
        out[col + k] = lb->theta * slotsum[ms + lb->slot[k]];
    }
}

/* The Cauchy point z (x moved by tsum along dc, breakpoint variables on their bounds;
   moved = 0: z = x) and, in the same pass, the free set at z (lb->ind; variables that
   changed sides move between the Gram blocks) and (z - x)^T g over the variables fixed at
   z (the subspace step adds the free ones for its descent test). */
static void infl__lb_cauchy_finish(infl__lb *lb, const double *x, double tsum, int moved) {
    int n = lb->n, i, nfree = 0;
    const double *lo = lb->lower, *hi = lb->upper, *dc = lb->d, *g = lb->g;
    double *z = lb->z, ddp = 0.0;
    const int8_t *wh = lb->iwhere;
    for (i = 0; i < n; i++) {
        int w = wh[i], is_free = w <= 0, nb = lb->nbd[i];
        double xi = x[i], zi = xi;
        if (moved) {   /* selects on the side, branches on the bound type only */
            zi += tsum * dc[i];
            if (nb == 2) zi = infl__lb_sel(w == 1, lo[i], infl__lb_sel(w == 2, hi[i], zi));
            else if (nb == 1) zi = infl__lb_sel(w == 1, lo[i], zi);
            else if (nb == 3) zi = infl__lb_sel(w == 2, hi[i], zi);
        }
        z[i] = zi;
        lb->ind[nfree] = i;
        nfree += is_free;
        {
            double t = (zi - xi) * g[i];
            ddp += infl__lb_sel(is_free, 0.0, t);
        }
        if (is_free != lb->zflag[i]) {
            if (lb->col > 0) infl__lb_move_variable(lb, i, is_free);
            else lb->zflag[i] = (uint8_t)is_free;
        }
    }
    lb->nfree = nfree;
    lb->ddp_fixed = ddp;
}

/* Computes the Cauchy point into lb->z, c = W^T (z - x) into lb->c, the new iwhere,
   the free set at z, the path parameter lb->tsum of the Cauchy point and
   p = -What^T g (free variables). Returns 0, or -1 if the model's curvature is not
   finite (refresh the memory). */
static int infl__lb_cauchy(infl__lb *lb, const double *x, double sbgnrm) {
    int n = lb->n, ms = lb->ms, m2 = 2 * lb->ms, col = lb->col, col2 = 2 * lb->col, i, j;
    const double *lo = lb->lower, *hi = lb->upper, *g = lb->g;
    double *dc = lb->d, *bt = lb->rz + 8, *p = lb->p, *c = lb->c, *v = lb->v, *wb = lb->wb;
    double *ps = lb->slotv;
    int32_t *bi = lb->brk;
    /* the heap lives in lb->t and lb->gold (2n doubles, unused until the line search),
       shifted so that node 1 starts a cache line; the slack reaches into lb->rz[0..6]
       (the breakpoint list starts at lb->rz + 8) */
    infl__lb_node *heap = (infl__lb_node *)(void *)lb->t;
    struct infl__lb_cset cs;
    int nbreak = 0, ibkmin = 0, nfree_dir = 0, bnded = 1, nleft, iter, hsize = 0, npool = 0, sorted = 0, spos = 0;
    double window = 0.0, qt[INFL__LB_LANES];
    int32_t qv[INFL__LB_LANES];
    int flen = 0, fpos = 0, qlane = -1;
    double bkmin = 0.0, f1 = 0.0, f2, f2_org, dtm, tsum, tj, tj0, dt;
    lb->nseg = 0;
    lb->tsum = 0.0;
    {
        uintptr_t addr = ((uintptr_t)(void *)lb->t + 15u) & ~(uintptr_t)15u;
        while ((addr + sizeof(infl__lb_node)) % 64 != 0) addr += sizeof(infl__lb_node);
        heap = (infl__lb_node *)addr;
    }
    for (j = 0; j < col2; j++) c[j] = 0.0;
    if (sbgnrm <= 0.0) { infl__lb_cauchy_finish(lb, x, 0.0, 0); return 0; }
    memset(ps, 0, sizeof(double) * (size_t)m2);
    {
        /* W^T d_c was formed with the last pair when possible (no pass over W here) */
        int need_w = col > 0 && !lb->pnext_valid;
        if (col > 0 && lb->pnext_valid) memcpy(ps, lb->pnext, sizeof(double) * (size_t)m2);
        if (lb->setup_valid) {
            cs = lb->cs;   /* the first pass ran with the pair update */
        } else {
            infl__lb_cview cv = infl__lb_view(lb);
            infl__lb_cset_init(&cs);
            for (i = 0; i < n; i++) {
                double di = infl__lb_cauchy_var(&cv, &cs, i, x[i], g[i]);
                if (need_w && di != 0.0) {
                    const double *wi = lb->w + (size_t)i * (size_t)m2;
                    for (j = 0; j < m2; j++) ps[j] += wi[j] * di;
                }
            }
        }
        f1 = cs.f1;
        nbreak = cs.nbreak;
        nfree_dir = cs.nfree_dir;
        bnded = cs.bnded;
        /* the smallest breakpoint, the first one among equal values */
        if (nbreak > 0) {
            bkmin = bt[0];
            ibkmin = 0;
            for (i = 1; i < nbreak; i++)
                if (bt[i] < bkmin) { bkmin = bt[i]; ibkmin = i; }
        }
    }
    infl__lb_gather(lb, ps, p);
    if (nbreak == 0 && nfree_dir == 0) { infl__lb_cauchy_finish(lb, x, 0.0, 0); return 0; } /* the path is the point x */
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
            qlane = -1;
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
                if (fpos >= flen) {   /* the queue is empty */
                if (hsize == 0) {
                    /* take the pooled breakpoints t <= window (all later ones are larger), so
                       that breakpoints beyond the Cauchy point are never ordered */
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
                    /* many: sort them (the pool's free tail is the scratch); few: heap */
                    sorted = hsize >= INFL__LB_SORT_MIN &&
                             infl__lb_sort_nodes(heap, hsize, bt + npool, bi + npool, lb->hist) == 0;
                    spos = 0;
                    if (!sorted) infl__lb_heap_build(heap, hsize);
                    window = 2.0 * window;   /* small heaps stay in cache */
                }
                /* the next (up to) INFL__LB_LANES breakpoints of the window go into a queue
                   and their M-products are formed together (independent of the segments
                   before them: M and W stay fixed during the search) */
                flen = hsize < INFL__LB_LANES ? hsize : INFL__LB_LANES;
                for (fpos = 0; fpos < flen; fpos++) {
                    if (sorted) {
                        qt[fpos] = heap[spos].t;
                        qv[fpos] = heap[spos].var;
                        if (spos + INFL__LB_AHEAD < spos + hsize) {
                            int32_t va = heap[spos + INFL__LB_AHEAD].var;
                            INFL__LB_PREFETCH(dc + va);
                            INFL__LB_PREFETCH(x + va);
                            if (lo) INFL__LB_PREFETCH(lo + va);
                            if (hi) INFL__LB_PREFETCH(hi + va);
                            if (col > 0) {
                                INFL__LB_PREFETCH(lb->w + (size_t)va * (size_t)m2);
                                INFL__LB_PREFETCH(lb->w + (size_t)va * (size_t)m2 + 8);
                                INFL__LB_PREFETCH(lb->w + (size_t)va * (size_t)m2 + 2 * ms - 1);
                            }
                        }
                        spos++;
                    } else {
                        infl__lb_heap_pop(heap, hsize, &qt[fpos], &qv[fpos]);
                    }
                    hsize--;
                }
                if (col > 0) {
                    int l;
                    double *lwb = lb->lanes, *lv = lwb + (size_t)col2 * INFL__LB_LANES;
                    for (l = 0; l < INFL__LB_LANES; l++) {
                        const double *wi = lb->w + (size_t)qv[l < flen ? l : 0] * (size_t)m2;
                        for (j = 0; j < col; j++) {
                            lwb[j * INFL__LB_LANES + l] = wi[lb->slot[j]];
                            lwb[(col + j) * INFL__LB_LANES + l] = lb->theta * wi[ms + lb->slot[j]];
                        }
                    }
                    infl__lb_bmv_lanes(lb, lwb, lv);
                }
                fpos = 0;
                }
                tj = qt[fpos];
                ibp = qv[fpos];
                qlane = fpos++;
            }
            dt = tj - tj0;
            if (dtm < dt) break;  /* the minimizer lies inside this segment */
            /* move to the breakpoint and fix variable ibp on its bound */
            tsum += dt;
            nleft--;
            iter++;
            dibp = dc[ibp];   /* (dc[ibp] is not reset: z of a variable on a bound comes from iwhere) */
            if (dibp > 0.0) { zibp = hi[ibp] - x[ibp]; lb->iwhere[ibp] = 2; }
            else { zibp = lo[ibp] - x[ibp]; lb->iwhere[ibp] = 1; }
            if (nleft == 0 && nbreak == n) {
                /* every variable is on a bound */
                for (j = 0; j < col2; j++) c[j] += dt * p[j];
                lb->tsum = tsum;
                infl__lb_cauchy_finish(lb, x, tsum, 1);
                return 0;
            }
            lb->nseg++;
            dibp2 = dibp * dibp;
            f1 = f1 + dt * f2 + dibp2 - lb->theta * dibp * zibp;
            f2 -= lb->theta * dibp2;
            if (col > 0) {
                double wmc = 0.0, wmp = 0.0, wmw = 0.0;
                for (j = 0; j < col2; j++) c[j] += dt * p[j];
                if (qlane >= 0) {   /* formed with the queue */
                    const double *lwb = lb->lanes + qlane, *lv = lwb + (size_t)col2 * INFL__LB_LANES;
                    for (j = 0; j < col2; j++) {
                        wb[j] = lwb[j * INFL__LB_LANES];
                        v[j] = lv[j * INFL__LB_LANES];
                    }
                } else {
                    const double *wi = lb->w + (size_t)ibp * (size_t)m2;
                    for (j = 0; j < col; j++) {
                        wb[j] = wi[lb->slot[j]];
                        wb[col + j] = lb->theta * wi[ms + lb->slot[j]];
                    }
                    infl__lb_bmv(lb, wb, v);
                }
                for (j = 0; j < col2; j++) { wmc += c[j] * v[j]; wmp += p[j] * v[j]; wmw += wb[j] * v[j]; }
                for (j = 0; j < col2; j++) p[j] -= dibp * wb[j];
                f1 += dibp * wmc;
                f2 += 2.0 * dibp * wmp - dibp2 * wmw;
            }
            {   /* f2 = max(eps f2_org, f2), as a comparison (fmax is a library call at -O2) */
                double f2min = INFL__LB_EPS * f2_org;
                f2 = f2 > f2min ? f2 : f2min;
            }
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
    for (j = 0; j < col2; j++) c[j] += dtm * p[j];
    lb->tsum = tsum;
    infl__lb_cauchy_finish(lb, x, tsum, 1);
    /* here p = -What^T g over the variables that are free at the Cauchy point (each fixed
       breakpoint variable was subtracted), which the subspace step reuses */
    return 0;
}
