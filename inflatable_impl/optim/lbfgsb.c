/* L-BFGS-B driver (Byrd, Lu, Nocedal, Zhu 1995; Morales, Nocedal 2011): each iteration
   finds the generalized Cauchy point, minimizes the model over the free variables,
   and searches along the resulting direction with the Moré–Thuente line search;
   the limited-memory matrix is then updated unless the curvature test fails.
   Memory: one block of (2m + 6) n doubles + 2n ints + 3n bytes + O(m^2), allocated
   once through the context. */

void infl_lbfgsb_defaults(infl_lbfgsb_opts *opts) {
    if (!opts) return;
    opts->m = 10;
    opts->factr = 1e7;
    opts->pgtol = 1e-5;
    opts->max_iter = 15000;
    opts->max_eval = 15000;
}


/* Phase timers for profiling (build with -DINFL__LB_PROFILE; prints CPU seconds per
   phase to stderr when the environment variable INFL_LBFGSB_PROFILE is set). */
#ifdef INFL__LB_PROFILE
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double infl__lb_prof_acc[16], infl__lb_prof_t0;
static double infl__lb_prof_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#define INFL__LB_PROF_START() (memset(infl__lb_prof_acc, 0, sizeof infl__lb_prof_acc), infl__lb_prof_t0 = infl__lb_prof_now())
#define INFL__LB_PROF_LAP(k) do { double t1_ = infl__lb_prof_now(); infl__lb_prof_acc[k] += t1_ - infl__lb_prof_t0; infl__lb_prof_t0 = t1_; } while (0)
static void infl__lb_prof_print(int iter) {
    static const char *const names[16] = {"setup", "cauchy", "", "subspace", "direction", "ls-x", "ls-gdot", "ls-rest",
                                          "projgr", "upd-scale", "addpair", "formt", "final", "free", "", "fn"};
    int k;
    if (!getenv("INFL_LBFGSB_PROFILE")) return;
    for (k = 0; k < 16; k++)
        if (infl__lb_prof_acc[k] > 0)
            fprintf(stderr, "  %-10s %9.4f s %8.3f ms/it\n", names[k], infl__lb_prof_acc[k], 1e3 * infl__lb_prof_acc[k] / (iter ? iter : 1));
}
#else
#define INFL__LB_PROF_START() ((void)0)
#define INFL__LB_PROF_LAP(k) ((void)0)
#define infl__lb_prof_print(iter) ((void)0)
#endif

#define INFL__LB_FTOL 1e-3
#define INFL__LB_GTOL 0.9
#define INFL__LB_XTOL 0.1
#define INFL__LB_MAX_LS 20
#define INFL__LB_BIG 1e10

/* max_i |P[x - g] - x|_i */
static double infl__lb_projgr(const infl__lb *lb, const double *x) {
    int i;
    double norm = 0.0;
    for (i = 0; i < lb->n; i++) {
        double gi = lb->g[i];
        int nb = lb->nbd[i];
        if (nb != 0) {   /* (comparisons, not fmax/fmin: those are library calls at -O2) */
            if (gi < 0.0) { if (nb >= 2) { double t = x[i] - lb->upper[i]; if (t > gi) gi = t; } }
            else { if (nb <= 2) { double t = x[i] - lb->lower[i]; if (t < gi) gi = t; } }
        }
        if (!(fabs(gi) <= norm)) norm = fabs(gi); /* NaN propagates */
    }
    return norm;
}

typedef struct infl__lb_mem {
    void *block;
} infl__lb_mem;

/* Large workspaces are asked to live on transparent huge pages (Linux, THP mode
   "madvise"): in this VM a first touch of a 4 KiB page costs about 12 us, so touching the
   (2m + 6) n doubles once in 4 KiB pages would cost as much as the whole solve of a
   short run (n = 1e6, m = 10: 0.47 s for the pair storage alone); with 2 MiB pages the
   fault cost is that of zeroing the memory. The advice is only a hint (ignored where it
   does not apply); numpy does the same for its large arrays. */
#if defined(__linux__)
extern int madvise(void *addr, size_t length, int advice);
#define INFL__LB_MADV_HUGEPAGE 14   /* <linux/mman.h> value, the same on every architecture */
#endif
#define INFL__LB_HUGE ((size_t)2 << 20)

static infl_status infl__lb_alloc(infl_ctx *ctx, infl__lb *lb, int n, int m, void **block) {
    size_t nn = (size_t)n, mm = (size_t)m;
    size_t nd = nn * (2 * mm + 6) + 8 + 10 * mm * mm + 7 * 2 * mm + 8 * mm + 3 * 2 * mm * INFL__LB_LANES;
    size_t bytes, ni = 2 * nn + mm + 4 * 2048, nb = 3 * nn + 64, slack = 0;
    double *dp;
    int32_t *ip;
    int8_t *bp;
    if (nn > ((size_t)-1 / 16) / (2 * mm + 8)) return infl__error(ctx, INFL_ERR_NO_MEMORY, "lbfgsb: n = %d, m = %d too large", n, m);
    bytes = nd * sizeof(double) + ni * sizeof(int32_t) + nb + 16;
    if (bytes >= 8 * INFL__LB_HUGE) slack = INFL__LB_HUGE;   /* room to start on a 2 MiB boundary */
    *block = infl__alloc(ctx, bytes + slack);   /* not zeroed: stale pair slots are never used */
    if (!*block) return infl__no_memory(ctx, "lbfgsb workspace");
    dp = (double *)*block;
    if (slack) {
        uintptr_t a = ((uintptr_t)*block + INFL__LB_HUGE - 1) & ~(uintptr_t)(INFL__LB_HUGE - 1);
        dp = (double *)(void *)a;
#if defined(__linux__)
        (void)madvise((void *)a, bytes & ~(INFL__LB_HUGE - 1), INFL__LB_MADV_HUGEPAGE);
#endif
    }
    lb->w = dp; dp += nn * 2 * mm;
    lb->g = dp; dp += nn;
    lb->d = dp; dp += nn;
    lb->z = dp; dp += nn;
    lb->t = dp; dp += nn;
    lb->gold = dp; dp += nn;
    lb->rz = dp; dp += nn + 8;   /* + slack of the Cauchy heap (see lbfgsb_cauchy.c) */
    lb->sy = dp; dp += mm * mm;
    lb->ss = dp; dp += mm * mm;
    lb->zyy = dp; dp += mm * mm;
    lb->zsy = dp; dp += mm * mm;
    lb->ass = dp; dp += mm * mm;
    lb->asy = dp; dp += mm * mm;
    lb->jt = dp; dp += mm * mm;
    lb->k1 = dp; dp += mm * mm;
    lb->kf = dp; dp += mm * mm;
    lb->k2 = dp; dp += mm * mm;
    lb->p = dp; dp += 2 * mm;
    lb->c = dp; dp += 2 * mm;
    lb->v = dp; dp += 2 * mm;
    lb->wb = dp; dp += 2 * mm;
    lb->slotv = dp; dp += 2 * mm;
    lb->tmp = dp; dp += 2 * mm;
    lb->pnext = dp; dp += 2 * mm;
    lb->acc = dp; dp += 8 * mm;
    lb->lanes = dp; dp += 3 * 2 * mm * INFL__LB_LANES;
    ip = (int32_t *)dp;
    lb->ind = ip; ip += nn;
    lb->brk = ip; ip += nn;
    lb->slot = (int *)ip; ip += mm;
    lb->hist = (uint32_t *)ip; ip += 4 * 2048;
    bp = (int8_t *)ip;
    lb->nbd = bp; bp += nn;
    lb->iwhere = bp; bp += nn;
    lb->zflag = (uint8_t *)bp;
    return INFL_OK;
}

static infl_status infl__lb_validate(infl_ctx *ctx, int n, const double *x, const double *lower,
                                     const double *upper, infl_objective_fn fn, const infl_lbfgsb_opts *o) {
    int i;
    if (n < 1) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: n = %d (must be >= 1)", n);
    if (!x || !fn) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: %s is NULL", x ? "fn" : "x");
    if (o->m < 1 || o->m > 1000) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: m = %d (must be 1..1000)", o->m);
    if (!(o->factr >= 0.0) || !(o->pgtol >= 0.0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: factr and pgtol must be >= 0");
    if (o->max_iter < 0 || o->max_eval < 1)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: max_iter = %d, max_eval = %d", o->max_iter, o->max_eval);
    for (i = 0; i < n; i++) {
        double l = lower ? lower[i] : -INFINITY, u = upper ? upper[i] : INFINITY;
        if (isnan(x[i])) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: x[%d] is NaN", i);
        if (isnan(l) || isnan(u)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: bound %d is NaN", i);
        if (l > u) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: lower[%d] = %g > upper[%d] = %g (no feasible point)", i, l, i, u);
        if (l == INFINITY || u == -INFINITY)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "lbfgsb: bounds of variable %d [%g, %g] admit no finite value", i, l, u);
    }
    return INFL_OK;
}

/* Evaluate at x (already in the box); times the call. */
static double infl__lb_eval(infl__lb *lb, infl_objective_fn fn, void *user, const double *x,
                            infl_lbfgsb_result *res) {
    double t0 = infl__seconds(), f = fn(user, x, lb->g);
    res->fn_seconds += infl__seconds() - t0;
    res->evaluations++;
    return f;
}

infl_status infl_lbfgsb(infl_ctx *ctx, int n, double *x, const double *lower, const double *upper,
                        infl_objective_fn fn, void *user, const infl_lbfgsb_opts *opts,
                        infl_lbfgsb_result *result) {
    infl_lbfgsb_opts o;
    infl_lbfgsb_result res;
    infl__lb lb;
    infl__ls ls;
    void *block = NULL;
    infl_status st;
    double t_start = infl__seconds(), f, fold = 0.0, sbgnrm, tol;
    int i, iter = 0, updatd = 0;
    memset(&res, 0, sizeof res);
    if (result) memset(result, 0, sizeof *result);
    if (opts) o = *opts;
    else infl_lbfgsb_defaults(&o);
    INFL__LB_PROF_START();
    st = infl__lb_validate(ctx, n, x, lower, upper, fn, &o);
    if (st) return st;
    memset(&lb, 0, sizeof lb);
    lb.n = n;
    lb.m = o.m;
    st = infl__lb_alloc(ctx, &lb, n, o.m, &block);
    if (st) return st;
    tol = o.factr * INFL__LB_EPS;
    lb.theta = 1.0;
    lb.ms = o.m < 2 ? o.m : 2;
    lb.boxed = 1;
#if INFL__LB_AVX
    lb.use_avx = infl__lb_have_avx();
#endif
    /* bound types, projection of x0 (BLNZ: the start is projected onto the box) */
    {
        /* keep infinite bounds readable through lb.lower/upper: point at the caller's
           arrays; variables without a finite bound never read them */
        lb.lower = lower;
        lb.upper = upper;
        memcpy(lb.t, x, sizeof(double) * (size_t)n); /* the caller's x, restored on failure */
        for (i = 0; i < n; i++) {
            int hl = lower && isfinite(lower[i]), hu = upper && isfinite(upper[i]);
            int nb = hl ? (hu ? 2 : 1) : (hu ? 3 : 0);
            lb.nbd[i] = (int8_t)nb;
            if (nb != 2) lb.boxed = 0;
            if (nb == 0) {
                lb.iwhere[i] = -1;
            } else {
                lb.constrained = 1;
                if (hl && x[i] < lower[i]) x[i] = lower[i];
                if (hu && x[i] > upper[i]) x[i] = upper[i];
                lb.iwhere[i] = (int8_t)((nb == 2 && upper[i] - lower[i] <= 0.0) ? 3 : 0);
            }
            lb.zflag[i] = 1;
        }
    }
    INFL__LB_PROF_LAP(0);
    f = infl__lb_eval(&lb, fn, user, x, &res);
    INFL__LB_PROF_LAP(15);
    {
        double gsum = 0.0;
        for (i = 0; i < n; i++) gsum += lb.g[i] * 0.0;
        if (!isfinite(f) || gsum != 0.0) {
            memcpy(x, lb.t, sizeof(double) * (size_t)n);
            infl__free(ctx, block);
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                               "lbfgsb: the objective or its gradient is not finite at the start point (f = %g)", f);
        }
    }
    if (!lb.constrained) {
        for (i = 0; i < n; i++) lb.ind[i] = i;
        lb.nfree = n;
    }
    sbgnrm = infl__lb_projgr(&lb, x);
    res.stop_reason = -1;
    if (sbgnrm <= o.pgtol) res.stop_reason = INFL_LBFGSB_PGTOL;
    else if (o.max_iter == 0) res.stop_reason = INFL_LBFGSB_MAX_ITER;
    while (res.stop_reason < 0) {
        double dtd = 0.0, gd, gdold, stp, stpmx, rr = 0.0, pgnew = 0.0;
        int ls_status, trials, failed;
        st = infl__progress(ctx, "lbfgsb", o.max_iter > 0 ? (double)iter / o.max_iter : 0.0);
        if (st) { res.stop_reason = INFL_LBFGSB_CANCELLED; break; }
        /* ---- Cauchy point and free set (skipped without bounds: z = x) */
        lb.fused = 0;
        if (!lb.constrained && lb.col > 0) {
            /* z = x: the subspace step reads x */
        } else {
            if (infl__lb_cauchy(&lb, x, sbgnrm)) {
                if (lb.col == 0) { res.stop_reason = INFL_LBFGSB_LINE_SEARCH; break; }
                infl__lb_reset_memory(&lb);
                res.restarts++;
                updatd = 0;
                continue;
            }
            res.cauchy_segments += lb.nseg;
#ifdef INFL__LB_PROFILE
            if (getenv("INFL_LBFGSB_PROFILE") && getenv("INFL_LBFGSB_PROFILE")[0] == '2')
                fprintf(stderr, "cauchy %d: %.4f s, %d segments\n", iter, infl__lb_prof_now() - infl__lb_prof_t0, lb.nseg);
#endif
            INFL__LB_PROF_LAP(1);
        }
        /* ---- subspace minimization */
        if (lb.nfree > 0 && lb.col > 0) {
            if ((!lb.kvalid && infl__lb_formk(&lb)) || infl__lb_subspace(&lb, x)) {
                infl__lb_reset_memory(&lb);
                res.restarts++;
                updatd = 0;
                continue;
            }
        }
        INFL__LB_PROF_LAP(3);
        /* ---- line search along d = z - x */
        /* one pass: d, d^T d, g^T d, the largest feasible step, and the copies of x and g
           that the line search restores on failure */
        gd = 0.0;
        stpmx = lb.constrained && iter == 0 ? 1.0 : INFL__LB_BIG;
        if (lb.fused) {   /* done in the subspace pass */
            dtd = lb.fused_dtd;
            gd = lb.fused_gd;
        } else {
            int find_max = lb.constrained && iter > 0;
            for (i = 0; i < n; i++) {
                double xi = x[i], gi = lb.g[i], di = lb.z[i] - xi;
                lb.d[i] = di;
                dtd += di * di;
                gd += gi * di;
                lb.t[i] = xi;
                lb.gold[i] = gi;
                if (find_max) {
                    /* di < 0 towards a lower bound: a2 = l - x; a2 >= 0 -> no step, else
                       di stpmx < a2 -> stpmx = a2 / di (mirrored for di > 0); the sign tests
                       are selects, only the rare updates branch */
                    int nb = lb.nbd[i], neg = di < 0.0, has;
                    double a2, bd, pr;
                    if (nb == 0) continue;
                    if (nb == 2) { bd = neg ? lower[i] : upper[i]; has = 1; }
                    else if (nb == 1) { bd = lower[i]; has = neg; }
                    else { bd = upper[i]; has = !neg; }
                    has &= di != 0.0;
                    a2 = bd - xi;
                    pr = di * stpmx;
                    if (has & (neg ? a2 >= 0.0 : a2 <= 0.0)) stpmx = 0.0;
                    else if (has & (neg ? pr < a2 : pr > a2)) stpmx = a2 / di;
                }
            }
        }
        stp = (iter == 0 && !lb.boxed) ? fmin(1.0 / sqrt(dtd), stpmx) : 1.0;
        if (stp > stpmx) stp = stpmx;
        INFL__LB_PROF_LAP(4);
        lb.pnext_valid = lb.setup_valid = 0;   /* x and g change */
        fold = f;
        gdold = gd;
        ls.ftol = INFL__LB_FTOL;
        ls.gtol = INFL__LB_GTOL;
        ls.xtol = INFL__LB_XTOL;
        ls.stpmin = 0.0;
        ls.stpmax = stpmx;
        failed = 0;
        trials = 0;
        ls_status = (isfinite(gd) && dtd > 0.0) ? infl__ls_start(&ls, f, gd, stp) : INFL__LS_ERROR;
        if (ls_status != INFL__LS_EVALUATE) failed = 1;
        while (!failed) {
            double yy = 0.0, sb = 0.0, pg = 0.0;
            if (trials >= INFL__LB_MAX_LS) { failed = 1; break; }
            if (res.evaluations >= o.max_eval) { failed = 2; break; }
            if (stp == 1.0) memcpy(x, lb.z, sizeof(double) * (size_t)n);
            else
                for (i = 0; i < n; i++) x[i] = infl__lb_clamp(&lb, i, lb.t[i] + stp * lb.d[i]);
            INFL__LB_PROF_LAP(5);
            f = infl__lb_eval(&lb, fn, user, x, &res);
            INFL__LB_PROF_LAP(15);
            trials++;
            gd = 0.0;
            /* g^T d, |y|^2, the gradient's finiteness and (for the stopping test if this
               trial is accepted) max |P[x - g] - x| in one pass */
            for (i = 0; i < n; i++) {
                double gi = lb.g[i], yi = gi - lb.gold[i], pgi = gi;
                int nb = lb.nbd[i];
                gd += gi * lb.d[i];
                yy += yi * yi;
                sb += gi * 0.0;
                if (nb != 0) {   /* x is feasible: tl >= 0 >= tu, so this is the projection */
                    double tl = nb <= 2 ? x[i] - lower[i] : INFINITY, tu = nb >= 2 ? x[i] - upper[i] : -INFINITY;
                    pgi = tl < pgi ? tl : pgi;
                    pgi = tu > pgi ? tu : pgi;
                }
                pgi = fabs(pgi);
                pg = pg > pgi ? pg : pgi;   /* maxsd; NaN in pgi propagates */
            }
            if (!isfinite(f) || !isfinite(gd) || sb != 0.0) {
                infl__ls_reject(&ls, &stp);
                continue;
            }
            INFL__LB_PROF_LAP(6);
            rr = yy;
            pgnew = pg;
            ls_status = infl__ls_next(&ls, f, gd, &stp);
            if (ls_status == INFL__LS_CONVERGED || ls_status == INFL__LS_WARNING) break;
            if (ls_status == INFL__LS_ERROR) { failed = 1; break; }
        }
        if (failed) {
            /* restore the iterate */
            memcpy(x, lb.t, sizeof(double) * (size_t)n);
            memcpy(lb.g, lb.gold, sizeof(double) * (size_t)n);
            f = fold;
            if (failed == 2) { res.stop_reason = INFL_LBFGSB_MAX_EVAL; break; }
            if (lb.col == 0) {
                iter++;
                res.stop_reason = INFL_LBFGSB_LINE_SEARCH;
                break;
            }
            infl__lb_reset_memory(&lb);
            res.restarts++;
            updatd = 0;
            continue;
        }
        /* ---- new iterate */
        iter++;
        INFL__LB_PROF_LAP(7);
        sbgnrm = pgnew;
        INFL__LB_PROF_LAP(8);
        if (sbgnrm <= o.pgtol) { res.stop_reason = INFL_LBFGSB_PGTOL; break; }
        if (fold - f <= tol * fmax(fmax(fabs(fold), fabs(f)), 1.0)) { res.stop_reason = INFL_LBFGSB_FACTR; break; }
        /* ---- limited-memory update with s = stp d, y = g - gold */
        {
            double dr = (gd - gdold) * stp, ddum = -gdold * stp;
            if (dr <= INFL__LB_EPS * ddum || dr <= INFL__LB_EPS * rr) {
                res.skipped_updates++;
                updatd = 0;
            } else {
                INFL__LB_PROF_LAP(9);
                infl__lb_add_pair(&lb, x, stp, dr, stp * stp * dtd);
                INFL__LB_PROF_LAP(10);
                lb.theta = rr / dr;
                updatd = 1;
                if (infl__lb_formt(&lb)) {
                    infl__lb_reset_memory(&lb);
                    res.restarts++;
                    updatd = 0;
                }
            }
        }
        INFL__LB_PROF_LAP(11);
        if (iter >= o.max_iter) { res.stop_reason = INFL_LBFGSB_MAX_ITER; break; }
        if (res.evaluations >= o.max_eval) { res.stop_reason = INFL_LBFGSB_MAX_EVAL; break; }
    }
    (void)updatd;
    res.f = f;
    res.proj_grad_norm = infl__lb_projgr(&lb, x);
    res.iterations = iter;
    res.converged = res.stop_reason == INFL_LBFGSB_PGTOL || res.stop_reason == INFL_LBFGSB_FACTR;
    INFL__LB_PROF_LAP(12);
    infl__free(ctx, block);
    INFL__LB_PROF_LAP(13);
    infl__lb_prof_print(iter);
    res.total_seconds = infl__seconds() - t_start;
    if (result) *result = res;
    return res.stop_reason == INFL_LBFGSB_CANCELLED ? INFL_ERR_CANCELLED : INFL_OK;
}

infl_status infl_check_gradient(infl_ctx *ctx, int n, const double *x, infl_objective_fn fn,
                                void *user, double h, double *max_rel_err, int *worst_index) {
    double *xx, *g, *gt, gmax = 0.0, worst = 0.0;
    int i, iw = -1;
    if (max_rel_err) *max_rel_err = 0.0;
    if (worst_index) *worst_index = -1;
    if (n < 1 || !x || !fn || !max_rel_err)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "check_gradient: n = %d, x/fn/max_rel_err must be given", n);
    xx = INFL__NEW(ctx, double, 3 * (size_t)n);
    if (!xx) return infl__no_memory(ctx, "check_gradient");
    g = xx + n;
    gt = g + n;
    memcpy(xx, x, sizeof(double) * (size_t)n);
    (void)fn(user, xx, g);
    for (i = 0; i < n; i++) gmax = fmax(gmax, fabs(g[i]));
    for (i = 0; i < n; i++) {
        double hi = h > 0.0 ? h : 1e-6 * fmax(1.0, fabs(x[i])), fp, fm, fd, err, scale;
        xx[i] = x[i] + hi;
        fp = fn(user, xx, gt);
        xx[i] = x[i] - hi;
        fm = fn(user, xx, gt);
        xx[i] = x[i];
        fd = (fp - fm) / (2.0 * hi);
        scale = fmax(fmax(fabs(g[i]), fabs(fd)), fmax(1e-3 * gmax, 1e-12));
        err = fabs(g[i] - fd) / scale;
        if (!(err <= worst)) { worst = err; iw = i; }   /* NaN counts as worst */
        if (isnan(err)) break;
    }
    infl__free(ctx, xx);
    *max_rel_err = worst;
    if (worst_index) *worst_index = iw;
    return INFL_OK;
}
