/* L-BFGS-B: the limited-memory matrix in compact form (Byrd, Nocedal, Schnabel 1994;
   BLNZ 1995 §3):  B = theta I - W M W^T,  W = [Y, theta S],
   M = [[-D, L^T], [L, theta S^T S]]^{-1},  D = diag(s_i^T y_i), L = strictly lower part of S^T Y.
   Storage: the pairs live in W rows (variable i: y of every slot, then s of every slot;
   2m doubles per variable, so every O(mn) product is one pass over memory); the small
   matrices are kept in chronological order (index 0 = oldest pair). Besides S^T Y and
   S^T S we keep Gram blocks split by the free set Z / active set A used by the subspace
   step (Y^T ZZ^T Y, S^T ZZ^T Y, S^T AA^T S, S^T AA^T Y); they are updated
   incrementally when a pair is added and when variables change sides. */

typedef struct infl__lb {
    int n, m;
    const double *lower, *upper;  /* may be NULL */
    int8_t *nbd;         /* 0 free, 1 lower only, 2 both, 3 upper only */
    int8_t *iwhere;      /* -1 no bounds, 0 free, 1 at lower, 2 at upper, 3 fixed (l = u), -3 free with g = 0 */
    uint8_t *zflag;      /* side of each variable in the Z/A Gram blocks (1 = Z) */
    double *w;           /* n rows of 2 ms: y of every slot, then s of every slot */
    int ms;              /* slots laid out per row: grows 2, 4, ... m with the stored pairs, so
                            a short run touches only the memory it uses */
    double *g, *d, *z, *t, *gold, *rz;   /* n each */
    int32_t *ind;        /* free variables at the Cauchy point */
    int32_t *brk;        /* Cauchy breakpoint variables (heap) */
    int nfree;
    int col, head;       /* pairs stored; slot of the oldest */
    int constrained, boxed;
    double theta;
    /* chronological m x m (row-major) */
    double *sy, *ss, *zyy, *zsy, *ass, *asy;
    double *jt;          /* lower Cholesky factor J of T = theta S^T S + L D^{-1} L^T */
    double *k1, *kf, *k2;/* subspace matrix factors: L1, F, L2 (see infl__lb_formk) */
    int kvalid;          /* k1/kf/k2 match the current pairs and free set */
    /* 2m work vectors */
    double *p, *c, *v, *wb, *acc, *slotv, *tmp;
    double *lanes;       /* 3 x 2m x INFL__LB_LANES: batched M-products of the Cauchy search */
    int *slot;           /* slot of chronological k */
    int nseg;            /* Cauchy segments explored (statistics) */
    double *pnext;       /* 2m slot sums W^T d_c for the next Cauchy search (d_c = -g on
                            variables free to move), formed in the pass that adds a pair */
    int pnext_valid;
    int setup_valid;     /* iwhere, d = d_c, the breakpoint list and lb->cs for the next Cauchy
                            search were formed in that pass too */
    double tsum;         /* path parameter of the Cauchy point */
    double ddp_fixed;    /* (z - x)^T g over the variables fixed at the Cauchy point */
    int use_avx;         /* the processor has AVX (set by the driver) */
    int fused;           /* the subspace pass did the line search's setup (no bounds): */
    double fused_dtd, fused_gd;   /* its d^T d and g^T d */
    uint32_t *hist;      /* 4 x 2048 radix-sort counters (Cauchy breakpoints) */
    struct infl__lb_cset {
        double f1;          /* -d_c^T d_c */
        int nbreak, nfree_dir, bnded;
    } cs;                /* the Cauchy search's first pass (see infl__lb_cauchy_var) */
} infl__lb;

#define INFL__LB_EPS 2.220446049250313e-16

/* Software prefetch: in this VM the hardware prefetcher does not keep the streaming passes
   fed (the subspace pass over W ran at ~9 GB/s without it, about twice as fast with it). */
#if defined(__GNUC__)
#define INFL__LB_PREFETCH(p) __builtin_prefetch(p)
#else
#define INFL__LB_PREFETCH(p) ((void)0)
#endif
/* every cache line of [p, p + bytes) */
static inline void infl__lb_prefetch_range(const void *p, size_t bytes) {
    const char *c = (const char *)p;
    size_t o;
    for (o = 0; o < bytes; o += 64) INFL__LB_PREFETCH(c + o);
    if (bytes) INFL__LB_PREFETCH(c + bytes - 1);
}

/* ---- small dense kernels (row-major, leading dimension ld) */

/* In-place lower Cholesky of the n x n block a; 0 on success. */
static int infl__lb_chol(double *a, int ld, int n) {
    int i, j, k;
    for (j = 0; j < n; j++) {
        double djj = a[j * ld + j];
        for (k = 0; k < j; k++) djj -= a[j * ld + k] * a[j * ld + k];
        if (!(djj > 0.0) || !isfinite(djj)) return -1;
        djj = sqrt(djj);
        a[j * ld + j] = djj;
        for (i = j + 1; i < n; i++) {
            double s = a[i * ld + j];
            for (k = 0; k < j; k++) s -= a[i * ld + k] * a[j * ld + k];
            a[i * ld + j] = s / djj;
        }
    }
    return 0;
}
/* Solve L x = b in place (L lower). */
static void infl__lb_lsolve(const double *l, int ld, int n, double *b) {
    int i, k;
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++) s -= l[i * ld + k] * b[k];
        b[i] = s / l[i * ld + i];
    }
}
/* Solve L^T x = b in place (L lower). */
static void infl__lb_ltsolve(const double *l, int ld, int n, double *b) {
    int i, k;
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (k = i + 1; k < n; k++) s -= l[k * ld + i] * b[k];
        b[i] = s / l[i * ld + i];
    }
}

static void infl__lb_update_slots(infl__lb *lb) {
    int k;
    for (k = 0; k < lb->col; k++) lb->slot[k] = (lb->head + k) % lb->m;
}

/* Forget all pairs (B = I). While col < m the pairs are in slots 0..col-1 (head = 0);
   other slots hold stale values that no result depends on. */
static void infl__lb_reset_memory(infl__lb *lb) {
    lb->pnext_valid = 0;
    lb->setup_valid = 0;
    lb->col = 0;
    lb->head = 0;
    lb->theta = 1.0;
    lb->kvalid = 0;
}

/* T = theta S^T S + L D^{-1} L^T = J J^T (BLNZ eq. 3.4's middle matrix factorization). */
static int infl__lb_formt(infl__lb *lb) {
    int m = lb->m, col = lb->col, i, j, k;
    for (i = 0; i < col; i++)
        for (j = 0; j <= i; j++) {
            double s = lb->theta * lb->ss[i * m + j];
            for (k = 0; k < j; k++) s += lb->sy[i * m + k] * lb->sy[j * m + k] / lb->sy[k * m + k];
            lb->jt[i * m + j] = s;
        }
    return infl__lb_chol(lb->jt, m, col);
}

/* out = M v for chronological 2col vectors, using
   M^{-1} = [[D^{1/2}, 0], [-L D^{-1/2}, J]] diag(-I, I) [[D^{1/2}, -D^{-1/2} L^T], [0, J^T]]. */
static void infl__lb_bmv(const infl__lb *lb, const double *v, double *out) {
    int m = lb->m, col = lb->col, i, k;
    const double *sy = lb->sy;
    if (col == 0) return;
    for (i = 0; i < col; i++) {
        double s = v[col + i];
        for (k = 0; k < i; k++) s += sy[i * m + k] * v[k] / sy[k * m + k];
        out[col + i] = s;
    }
    infl__lb_lsolve(lb->jt, m, col, out + col);
    infl__lb_ltsolve(lb->jt, m, col, out + col);
    for (i = 0; i < col; i++) {
        double s = -v[i];
        for (k = i + 1; k < col; k++) s += sy[k * m + i] * out[col + k];
        out[i] = s / sy[i * m + i];
    }
}

/* infl__lb_bmv for INFL__LB_LANES vectors at once, stored lane-innermost (element j of
   vector l at v[j * L + l]): every vector gets exactly the operations of infl__lb_bmv in
   the same order, but the lanes' independent dependency chains overlap (the triangular
   solves and their divisions are latency-bound one vector at a time). out must not
   alias v. */
#define INFL__LB_LANES 4
static void infl__lb_bmv_lanes(const infl__lb *lb, const double *v, double *out) {
    enum { L = INFL__LB_LANES };
    int m = lb->m, col = lb->col, i, k, l;
    const double *sy = lb->sy, *jt = lb->jt;
    double *o2 = out + (size_t)col * L;
    if (col == 0) return;
    for (i = 0; i < col; i++) {
        double s[L];
        for (l = 0; l < L; l++) s[l] = v[(col + i) * L + l];
        for (k = 0; k < i; k++) {
            double a = sy[i * m + k], dk = sy[k * m + k];
            for (l = 0; l < L; l++) s[l] += a * v[k * L + l] / dk;
        }
        for (l = 0; l < L; l++) o2[i * L + l] = s[l];
    }
    /* infl__lb_lsolve(jt, m, col, out + col), lane by lane */
    for (i = 0; i < col; i++) {
        double s[L];
        for (l = 0; l < L; l++) s[l] = o2[i * L + l];
        for (k = 0; k < i; k++) {
            double a = jt[i * m + k];
            for (l = 0; l < L; l++) s[l] -= a * o2[k * L + l];
        }
        for (l = 0; l < L; l++) o2[i * L + l] = s[l] / jt[i * m + i];
    }
    /* infl__lb_ltsolve(jt, m, col, out + col) */
    for (i = col - 1; i >= 0; i--) {
        double s[L];
        for (l = 0; l < L; l++) s[l] = o2[i * L + l];
        for (k = i + 1; k < col; k++) {
            double a = jt[k * m + i];
            for (l = 0; l < L; l++) s[l] -= a * o2[k * L + l];
        }
        for (l = 0; l < L; l++) o2[i * L + l] = s[l] / jt[i * m + i];
    }
    for (i = 0; i < col; i++) {
        double s[L];
        for (l = 0; l < L; l++) s[l] = -v[i * L + l];
        for (k = i + 1; k < col; k++) {
            double a = sy[k * m + i];
            for (l = 0; l < L; l++) s[l] += a * o2[k * L + l];
        }
        for (l = 0; l < L; l++) out[i * L + l] = s[l] / sy[i * m + i];
    }
}

/* Drop row/column 0 of a chronological m x m matrix (the oldest pair leaves). */
static void infl__lb_shift(double *a, int m, int col) {
    int i, j;
    for (i = 1; i < col; i++)
        for (j = 1; j < col; j++) a[(i - 1) * m + (j - 1)] = a[i * m + j];
}

/* c ? a : b without a branch (the compiler turns some ternaries into jumps, which
   mispredict when the sides of the variables are random): a bitwise select, exact. */
static inline double infl__lb_sel(int c, double a, double b) {
    uint64_t ua, ub, mask = (uint64_t)0 - (uint64_t)(c != 0);
    memcpy(&ua, &a, sizeof ua);
    memcpy(&ub, &b, sizeof ub);
    ua = (ua & mask) | (ub & ~mask);
    memcpy(&a, &ua, sizeof a);
    return a;
}

/* What the Cauchy search's first pass reads and writes, copied into a local so that the
   compiler keeps the pointers and sums in registers (stores through the int8_t iwhere
   could otherwise alias them). */
typedef struct infl__lb_cview {
    const int8_t *nbd;
    int8_t *iwhere;
    const double *lower, *upper;
    double *d, *bt;
    int32_t *bi;
} infl__lb_cview;
static infl__lb_cview infl__lb_view(const infl__lb *lb) {
    infl__lb_cview v;
    v.nbd = lb->nbd;
    v.iwhere = lb->iwhere;
    v.lower = lb->lower;
    v.upper = lb->upper;
    v.d = lb->d;
    v.bt = lb->rz + 8;
    v.bi = lb->brk;
    return v;
}

/* The Cauchy search's first pass for variable i at (x_i, g_i): its new side
   (iwhere: 1 at lower and pushed down, 2 at upper and pushed up, -3 free with g = 0,
   0 free; -1 unbounded and 3 fixed stay), its steepest-descent component d_c (returned,
   also stored in d: -g_i if it may move, else 0), -d_c^2 added to cs->f1, and its
   breakpoint appended to (bt, bi) if it moves towards a bound: towards the lower bound
   (d_c < 0) at (x - l) / -d_c, towards the upper one at (u - x) / d_c. Written without
   data-dependent branches (the sign of g and the side are selects; only the bound type
   branches). */
#if defined(__GNUC__)
#define INFL__LB_INLINE inline __attribute__((always_inline))
#else
#define INFL__LB_INLINE inline
#endif
static INFL__LB_INLINE double infl__lb_cauchy_var(const infl__lb_cview *v, struct infl__lb_cset *cs, int i, double xi,
                                         double gi) {
    int nb = v->nbd[i], wh = v->iwhere[i], moves, brk = 0, fd;
    double neggi = -gi, di;
    if (wh != 3 && wh != -1) {
        int xlower = 0, xupper = 0;
        if (nb == 2) { xlower = xi - v->lower[i] <= 0.0; xupper = v->upper[i] - xi <= 0.0; }
        else if (nb == 1) xlower = xi - v->lower[i] <= 0.0;
        else xupper = v->upper[i] - xi <= 0.0;
        wh = (xlower & (neggi <= 0.0)) + 2 * ((xlower == 0) & xupper & (neggi >= 0.0)) -
             3 * ((xlower == 0) & (xupper == 0) & (neggi == 0.0));
    }
    moves = wh == 0 || wh == -1;
    di = infl__lb_sel(moves, neggi, 0.0);
    v->iwhere[i] = (int8_t)wh;
    v->d[i] = di;
    cs->f1 -= di * di;   /* (a fixed variable subtracts +0) */
    if (nb != 0) {
        int down = di < 0.0, k = cs->nbreak;
        double num, t;
        if (nb == 2) { num = infl__lb_sel(down, xi - v->lower[i], v->upper[i] - xi); brk = di != 0.0; }
        else if (nb == 1) { num = xi - v->lower[i]; brk = down; }
        else { num = v->upper[i] - xi; brk = di > 0.0; }
        t = num / infl__lb_sel(down, -di, di);
        v->bt[k] = t;
        v->bi[k] = i;
        cs->nbreak = k + brk;   /* (the smallest breakpoint is found afterwards: a running
                                   minimum here would chain every iteration to the last) */
    }
    fd = moves & (brk == 0);   /* moves without meeting a bound */
    cs->nfree_dir += fd;
    cs->bnded &= (fd & (fabs(di) > 0.0)) == 0;
    return di;
}

static void infl__lb_cset_init(struct infl__lb_cset *cs) {
    cs->f1 = 0.0;
    cs->nbreak = cs->nfree_dir = 0;
    cs->bnded = 1;
}

/* Double the slots per row (up to m), moving the rows in place from the last one. (The
   stride decides how the subspace step associates its dot products, so it is part of
   the trajectory's rounding.) */
static void infl__lb_grow_stride(infl__lb *lb) {
    int ms = lb->ms, nms = 2 * lb->ms < lb->m ? 2 * lb->ms : lb->m, i;
    for (i = lb->n - 1; i >= 0; i--) {
        double *from = lb->w + (size_t)i * (size_t)(2 * ms), *to = lb->w + (size_t)i * (size_t)(2 * nms);
        memmove(to + nms, from + ms, sizeof(double) * (size_t)ms);
        memmove(to, from, sizeof(double) * (size_t)ms);
    }
    lb->ms = nms;
}

/* Add the pair (s = stp d, y = g - gold) at the end of the memory: one pass over the rows
   writes it and forms the new rows/columns of every Gram block (and W^T d_c for the next
   Cauchy search). sty and sts are the pair's s^T y and s^T s as the line search computed
   them. The rows are taken in chunks of INFL__LB_CHUNK: the chunk's rows are sorted into
   lists (Z rows, A rows, rows that move along d_c), then for each slot the lists' sums run
   with their accumulators in registers. Every sum still adds its terms in row order (the
   same rounding as a plain row-by-row loop); rows of the other side add nothing. */
#define INFL__LB_CHUNK 64
#if defined(__SSE2__) && !defined(INFL__LB_NO_SSE2)
#include <emmintrin.h>
#define INFL__LB_SSE2 1
/* The pair update's sums for slots j .. j+3 of one chunk (w points at slot j of the chunk's
   first row): the same products and the same row order as the scalar loops below, so the
   same bits. acc holds the blocks zyy zss zsyr zsyc ass asyr asyc (m each). */
static void infl__lb_gram4(const double *w, int ms, int ms2, double *acc, int j, int m, double *pn,
                           const double *uy, const double *us, const double *ud, const int *zl, int nz,
                           const int *al, int na, const int *dl, int nd) {
    const double *ws = w + ms;
    __m128d a0, a1, b0, b1, c0, c1, e0, e1;
    int q;
    a0 = _mm_loadu_pd(acc + j); a1 = _mm_loadu_pd(acc + j + 2);                  /* zyy */
    b0 = _mm_loadu_pd(acc + m + j); b1 = _mm_loadu_pd(acc + m + j + 2);          /* zss */
    c0 = _mm_loadu_pd(acc + 2 * m + j); c1 = _mm_loadu_pd(acc + 2 * m + j + 2);  /* zsyr */
    e0 = _mm_loadu_pd(acc + 3 * m + j); e1 = _mm_loadu_pd(acc + 3 * m + j + 2);  /* zsyc */
    for (q = 0; q < nz; q++) {
        int rr = zl[q];
        const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
        __m128d y0 = _mm_loadu_pd(py), y1 = _mm_loadu_pd(py + 2), s0 = _mm_loadu_pd(ps), s1 = _mm_loadu_pd(ps + 2);
        __m128d u = _mm_set1_pd(uy[rr]), v = _mm_set1_pd(us[rr]);
        a0 = _mm_add_pd(a0, _mm_mul_pd(u, y0)); a1 = _mm_add_pd(a1, _mm_mul_pd(u, y1));
        b0 = _mm_add_pd(b0, _mm_mul_pd(v, s0)); b1 = _mm_add_pd(b1, _mm_mul_pd(v, s1));
        c0 = _mm_add_pd(c0, _mm_mul_pd(v, y0)); c1 = _mm_add_pd(c1, _mm_mul_pd(v, y1));
        e0 = _mm_add_pd(e0, _mm_mul_pd(u, s0)); e1 = _mm_add_pd(e1, _mm_mul_pd(u, s1));
    }
    _mm_storeu_pd(acc + j, a0); _mm_storeu_pd(acc + j + 2, a1);
    _mm_storeu_pd(acc + m + j, b0); _mm_storeu_pd(acc + m + j + 2, b1);
    _mm_storeu_pd(acc + 2 * m + j, c0); _mm_storeu_pd(acc + 2 * m + j + 2, c1);
    _mm_storeu_pd(acc + 3 * m + j, e0); _mm_storeu_pd(acc + 3 * m + j + 2, e1);
    if (na > 0) {
        a0 = _mm_loadu_pd(acc + 4 * m + j); a1 = _mm_loadu_pd(acc + 4 * m + j + 2);  /* ass */
        b0 = _mm_loadu_pd(acc + 5 * m + j); b1 = _mm_loadu_pd(acc + 5 * m + j + 2);  /* asyr */
        c0 = _mm_loadu_pd(acc + 6 * m + j); c1 = _mm_loadu_pd(acc + 6 * m + j + 2);  /* asyc */
        for (q = 0; q < na; q++) {
            int rr = al[q];
            const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
            __m128d y0 = _mm_loadu_pd(py), y1 = _mm_loadu_pd(py + 2), s0 = _mm_loadu_pd(ps), s1 = _mm_loadu_pd(ps + 2);
            __m128d u = _mm_set1_pd(uy[rr]), v = _mm_set1_pd(us[rr]);
            a0 = _mm_add_pd(a0, _mm_mul_pd(v, s0)); a1 = _mm_add_pd(a1, _mm_mul_pd(v, s1));
            b0 = _mm_add_pd(b0, _mm_mul_pd(v, y0)); b1 = _mm_add_pd(b1, _mm_mul_pd(v, y1));
            c0 = _mm_add_pd(c0, _mm_mul_pd(u, s0)); c1 = _mm_add_pd(c1, _mm_mul_pd(u, s1));
        }
        _mm_storeu_pd(acc + 4 * m + j, a0); _mm_storeu_pd(acc + 4 * m + j + 2, a1);
        _mm_storeu_pd(acc + 5 * m + j, b0); _mm_storeu_pd(acc + 5 * m + j + 2, b1);
        _mm_storeu_pd(acc + 6 * m + j, c0); _mm_storeu_pd(acc + 6 * m + j + 2, c1);
    }
    a0 = _mm_loadu_pd(pn + j); a1 = _mm_loadu_pd(pn + j + 2);
    b0 = _mm_loadu_pd(pn + ms + j); b1 = _mm_loadu_pd(pn + ms + j + 2);
    for (q = 0; q < nd; q++) {
        int rr = dl[q];
        const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
        __m128d u = _mm_set1_pd(ud[rr]);
        a0 = _mm_add_pd(a0, _mm_mul_pd(_mm_loadu_pd(py), u)); a1 = _mm_add_pd(a1, _mm_mul_pd(_mm_loadu_pd(py + 2), u));
        b0 = _mm_add_pd(b0, _mm_mul_pd(_mm_loadu_pd(ps), u)); b1 = _mm_add_pd(b1, _mm_mul_pd(_mm_loadu_pd(ps + 2), u));
    }
    _mm_storeu_pd(pn + j, a0); _mm_storeu_pd(pn + j + 2, a1);
    _mm_storeu_pd(pn + ms + j, b0); _mm_storeu_pd(pn + ms + j + 2, b1);
}
#else
#define INFL__LB_SSE2 0
#endif
#if INFL__LB_SSE2 && defined(__GNUC__) && defined(__x86_64__) && !defined(INFL__LB_NO_AVX)
#include <immintrin.h>
#define INFL__LB_AVX 1
/* The same sums for slots j .. j+7 in 4-wide registers (AVX without FMA: each lane rounds
   as the 2-wide code does), chosen at run time when the processor has AVX. */
__attribute__((target("avx"))) static void infl__lb_gram8(const double *w, int ms, int ms2, double *acc, int j, int m,
                                                           double *pn, const double *uy, const double *us,
                                                           const double *ud, const int *zl, int nz, const int *al,
                                                           int na, const int *dl, int nd) {
    const double *ws = w + ms;
    __m256d a0, a1, b0, b1, c0, c1, e0, e1;
    int q;
    a0 = _mm256_loadu_pd(acc + j); a1 = _mm256_loadu_pd(acc + j + 4);
    b0 = _mm256_loadu_pd(acc + m + j); b1 = _mm256_loadu_pd(acc + m + j + 4);
    c0 = _mm256_loadu_pd(acc + 2 * m + j); c1 = _mm256_loadu_pd(acc + 2 * m + j + 4);
    e0 = _mm256_loadu_pd(acc + 3 * m + j); e1 = _mm256_loadu_pd(acc + 3 * m + j + 4);
    for (q = 0; q < nz; q++) {
        int rr = zl[q];
        const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
        __m256d y0 = _mm256_loadu_pd(py), y1 = _mm256_loadu_pd(py + 4), s0 = _mm256_loadu_pd(ps), s1 = _mm256_loadu_pd(ps + 4);
        __m256d u = _mm256_broadcast_sd(uy + rr), v = _mm256_broadcast_sd(us + rr);
        a0 = _mm256_add_pd(a0, _mm256_mul_pd(u, y0)); a1 = _mm256_add_pd(a1, _mm256_mul_pd(u, y1));
        b0 = _mm256_add_pd(b0, _mm256_mul_pd(v, s0)); b1 = _mm256_add_pd(b1, _mm256_mul_pd(v, s1));
        c0 = _mm256_add_pd(c0, _mm256_mul_pd(v, y0)); c1 = _mm256_add_pd(c1, _mm256_mul_pd(v, y1));
        e0 = _mm256_add_pd(e0, _mm256_mul_pd(u, s0)); e1 = _mm256_add_pd(e1, _mm256_mul_pd(u, s1));
    }
    _mm256_storeu_pd(acc + j, a0); _mm256_storeu_pd(acc + j + 4, a1);
    _mm256_storeu_pd(acc + m + j, b0); _mm256_storeu_pd(acc + m + j + 4, b1);
    _mm256_storeu_pd(acc + 2 * m + j, c0); _mm256_storeu_pd(acc + 2 * m + j + 4, c1);
    _mm256_storeu_pd(acc + 3 * m + j, e0); _mm256_storeu_pd(acc + 3 * m + j + 4, e1);
    if (na > 0) {
        a0 = _mm256_loadu_pd(acc + 4 * m + j); a1 = _mm256_loadu_pd(acc + 4 * m + j + 4);
        b0 = _mm256_loadu_pd(acc + 5 * m + j); b1 = _mm256_loadu_pd(acc + 5 * m + j + 4);
        c0 = _mm256_loadu_pd(acc + 6 * m + j); c1 = _mm256_loadu_pd(acc + 6 * m + j + 4);
        for (q = 0; q < na; q++) {
            int rr = al[q];
            const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
            __m256d y0 = _mm256_loadu_pd(py), y1 = _mm256_loadu_pd(py + 4), s0 = _mm256_loadu_pd(ps), s1 = _mm256_loadu_pd(ps + 4);
            __m256d u = _mm256_broadcast_sd(uy + rr), v = _mm256_broadcast_sd(us + rr);
            a0 = _mm256_add_pd(a0, _mm256_mul_pd(v, s0)); a1 = _mm256_add_pd(a1, _mm256_mul_pd(v, s1));
            b0 = _mm256_add_pd(b0, _mm256_mul_pd(v, y0)); b1 = _mm256_add_pd(b1, _mm256_mul_pd(v, y1));
            c0 = _mm256_add_pd(c0, _mm256_mul_pd(u, s0)); c1 = _mm256_add_pd(c1, _mm256_mul_pd(u, s1));
        }
        _mm256_storeu_pd(acc + 4 * m + j, a0); _mm256_storeu_pd(acc + 4 * m + j + 4, a1);
        _mm256_storeu_pd(acc + 5 * m + j, b0); _mm256_storeu_pd(acc + 5 * m + j + 4, b1);
        _mm256_storeu_pd(acc + 6 * m + j, c0); _mm256_storeu_pd(acc + 6 * m + j + 4, c1);
    }
    a0 = _mm256_loadu_pd(pn + j); a1 = _mm256_loadu_pd(pn + j + 4);
    b0 = _mm256_loadu_pd(pn + ms + j); b1 = _mm256_loadu_pd(pn + ms + j + 4);
    for (q = 0; q < nd; q++) {
        int rr = dl[q];
        const double *py = w + (size_t)rr * (size_t)ms2, *ps = ws + (size_t)rr * (size_t)ms2;
        __m256d u = _mm256_broadcast_sd(ud + rr);
        a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_loadu_pd(py), u)); a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_loadu_pd(py + 4), u));
        b0 = _mm256_add_pd(b0, _mm256_mul_pd(_mm256_loadu_pd(ps), u)); b1 = _mm256_add_pd(b1, _mm256_mul_pd(_mm256_loadu_pd(ps + 4), u));
    }
    _mm256_storeu_pd(pn + j, a0); _mm256_storeu_pd(pn + j + 4, a1);
    _mm256_storeu_pd(pn + ms + j, b0); _mm256_storeu_pd(pn + ms + j + 4, b1);
}
static int infl__lb_have_avx(void) { return __builtin_cpu_supports("avx") != 0; }
#else
#define INFL__LB_AVX 0
#endif
static void infl__lb_add_pair(infl__lb *lb, const double *x, double stp, double sty, double sts) {
    int n = lb->n, m = lb->m, ms, ms2, i0, j, k, kn, slot;
    double *acc = lb->acc; /* 7 blocks of m: zyy zss zsyr zsyc ass asyr asyc */
    double *zyy = acc, *zss = acc + m, *zsyr = acc + 2 * m, *zsyc = acc + 3 * m;
    double *ass = acc + 4 * m, *asyr = acc + 5 * m, *asyc = acc + 6 * m;
    double *pn = lb->pnext;
    double uy[INFL__LB_CHUNK], us[INFL__LB_CHUNK], ud[INFL__LB_CHUNK];
    int zl[INFL__LB_CHUNK], al[INFL__LB_CHUNK], dl[INFL__LB_CHUNK], constrained = lb->constrained;
    infl__lb_cview cv = infl__lb_view(lb);
    struct infl__lb_cset cs;
#if INFL__LB_AVX
    int use_avx = lb->use_avx;
#endif
    if (lb->col == lb->ms && lb->ms < m) infl__lb_grow_stride(lb);
    ms = lb->ms;
    ms2 = 2 * ms;
    if (lb->col < m) {
        slot = (lb->head + lb->col) % m;
        lb->col++;
    } else {
        slot = lb->head;
        lb->head = (lb->head + 1) % m;
        infl__lb_shift(lb->sy, m, m); infl__lb_shift(lb->ss, m, m);
        infl__lb_shift(lb->zyy, m, m); infl__lb_shift(lb->zsy, m, m);
        infl__lb_shift(lb->ass, m, m); infl__lb_shift(lb->asy, m, m);
    }
    infl__lb_update_slots(lb);
    memset(acc, 0, sizeof(double) * (size_t)(7 * m));
    memset(pn, 0, sizeof(double) * (size_t)ms2);
    infl__lb_cset_init(&cs);
    for (i0 = 0; i0 < n; i0 += INFL__LB_CHUNK) {
        int cn = n - i0 < INFL__LB_CHUNK ? n - i0 : INFL__LB_CHUNK, nz = 0, na = 0, nd = 0, r;
        double *w0 = lb->w + (size_t)i0 * (size_t)ms2;
        for (r = 0; r < cn; r++) {
            int i = i0 + r;
            double *wi = w0 + (size_t)r * (size_t)ms2;
            double s = lb->d[i] * stp, y = lb->g[i] - lb->gold[i];
            /* (overwrites lb->d[i], already read) */
            double dci = constrained ? infl__lb_cauchy_var(&cv, &cs, i, x[i], lb->g[i]) : -lb->g[i];
            wi[slot] = y;
            wi[ms + slot] = s;
            uy[r] = y;
            us[r] = s;
            ud[r] = dci;
            {   /* branch-free list building (the sides are random in general) */
                int zf = lb->zflag[i] != 0;
                zl[nz] = r;
                al[na] = r;
                dl[nd] = r;
                nz += zf;
                na += 1 - zf;
                nd += dci != 0.0;
            }
        }
        j = 0;
#if INFL__LB_AVX
        if (use_avx)
            for (; j + 7 < ms; j += 8) infl__lb_gram8(w0 + j, ms, ms2, acc, j, m, pn, uy, us, ud, zl, nz, al, na, dl, nd);
#endif
#if INFL__LB_SSE2
        /* four slots at a time in 2-wide registers: eight independent sums per row hide
           the adder latency that two slots at a time were bound by */
        for (; j + 3 < ms; j += 4) infl__lb_gram4(w0 + j, ms, ms2, acc, j, m, pn, uy, us, ud, zl, nz, al, na, dl, nd);
#endif
        /* two slots at a time (the compiler pairs them into 2-wide vector operations);
           every sum still runs over the rows in order */
        for (; j + 1 < ms; j += 2) {
            const double *wy = w0 + j, *ws = w0 + ms + j;
            double a0, b0, a1, b1, a2, b2, a3, b3;
            int q;
            /* Z rows: y_new.y_j, s_new.s_j, s_new.y_j, y_new.s_j */
            a0 = zyy[j]; b0 = zyy[j + 1]; a1 = zss[j]; b1 = zss[j + 1];
            a2 = zsyr[j]; b2 = zsyr[j + 1]; a3 = zsyc[j]; b3 = zsyc[j + 1];
            for (q = 0; q < nz; q++) {
                int rr = zl[q];
                const double *py = wy + (size_t)rr * (size_t)ms2, *psv = ws + (size_t)rr * (size_t)ms2;
                double vy0 = py[0], vy1 = py[1], vs0 = psv[0], vs1 = psv[1], u = uy[rr], v = us[rr];
                a0 += u * vy0; b0 += u * vy1;
                a1 += v * vs0; b1 += v * vs1;
                a2 += v * vy0; b2 += v * vy1;
                a3 += u * vs0; b3 += u * vs1;
            }
            zyy[j] = a0; zyy[j + 1] = b0; zss[j] = a1; zss[j + 1] = b1;
            zsyr[j] = a2; zsyr[j + 1] = b2; zsyc[j] = a3; zsyc[j + 1] = b3;
            /* A rows: s_new.s_j, s_new.y_j, y_new.s_j */
            a0 = ass[j]; b0 = ass[j + 1]; a1 = asyr[j]; b1 = asyr[j + 1]; a2 = asyc[j]; b2 = asyc[j + 1];
            for (q = 0; q < na; q++) {
                int rr = al[q];
                const double *py = wy + (size_t)rr * (size_t)ms2, *psv = ws + (size_t)rr * (size_t)ms2;
                double vy0 = py[0], vy1 = py[1], vs0 = psv[0], vs1 = psv[1], u = uy[rr], v = us[rr];
                a0 += v * vs0; b0 += v * vs1;
                a1 += v * vy0; b1 += v * vy1;
                a2 += u * vs0; b2 += u * vs1;
            }
            ass[j] = a0; ass[j + 1] = b0; asyr[j] = a1; asyr[j + 1] = b1; asyc[j] = a2; asyc[j + 1] = b2;
            /* W^T d_c */
            a0 = pn[j]; b0 = pn[j + 1]; a1 = pn[ms + j]; b1 = pn[ms + j + 1];
            for (q = 0; q < nd; q++) {
                int rr = dl[q];
                const double *py = wy + (size_t)rr * (size_t)ms2, *psv = ws + (size_t)rr * (size_t)ms2;
                double u = ud[rr];
                a0 += py[0] * u; b0 += py[1] * u;
                a1 += psv[0] * u; b1 += psv[1] * u;
            }
            pn[j] = a0; pn[j + 1] = b0; pn[ms + j] = a1; pn[ms + j + 1] = b1;
        }
        for (; j < ms; j++) {   /* odd slot count */
            const double *wy = w0 + j, *ws = w0 + ms + j;
            double a0, a1, a2, a3;
            int q;
            a0 = zyy[j]; a1 = zss[j]; a2 = zsyr[j]; a3 = zsyc[j];
            for (q = 0; q < nz; q++) {
                int rr = zl[q];
                double vy = wy[(size_t)rr * (size_t)ms2], vs = ws[(size_t)rr * (size_t)ms2];
                a0 += uy[rr] * vy;
                a1 += us[rr] * vs;
                a2 += us[rr] * vy;
                a3 += uy[rr] * vs;
            }
            zyy[j] = a0; zss[j] = a1; zsyr[j] = a2; zsyc[j] = a3;
            a0 = ass[j]; a1 = asyr[j]; a2 = asyc[j];
            for (q = 0; q < na; q++) {
                int rr = al[q];
                double vy = wy[(size_t)rr * (size_t)ms2], vs = ws[(size_t)rr * (size_t)ms2];
                a0 += us[rr] * vs;
                a1 += us[rr] * vy;
                a2 += uy[rr] * vs;
            }
            ass[j] = a0; asyr[j] = a1; asyc[j] = a2;
            a0 = pn[j]; a1 = pn[ms + j];
            for (q = 0; q < nd; q++) {
                int rr = dl[q];
                a0 += wy[(size_t)rr * (size_t)ms2] * ud[rr];
                a1 += ws[(size_t)rr * (size_t)ms2] * ud[rr];
            }
            pn[j] = a0; pn[ms + j] = a1;
        }
    }
    kn = lb->col - 1;
    for (k = 0; k <= kn; k++) {
        int sk = lb->slot[k];
        lb->zyy[kn * m + k] = lb->zyy[k * m + kn] = zyy[sk];
        lb->ass[kn * m + k] = lb->ass[k * m + kn] = ass[sk];
        lb->zsy[kn * m + k] = zsyr[sk];   /* s_new . y_k over Z */
        lb->zsy[k * m + kn] = zsyc[sk];   /* s_k . y_new over Z */
        lb->asy[kn * m + k] = asyr[sk];
        lb->asy[k * m + kn] = asyc[sk];
        lb->sy[kn * m + k] = zsyr[sk] + asyr[sk];
        lb->sy[k * m + kn] = zsyc[sk] + asyc[sk];
        lb->ss[kn * m + k] = lb->ss[k * m + kn] = zss[sk] + ass[sk];
    }
    lb->sy[kn * m + kn] = sty;
    lb->ss[kn * m + kn] = sts;
    lb->kvalid = 0;
    lb->pnext_valid = 1;
    lb->setup_valid = constrained;
    lb->cs = cs;
}

/* Variable i moves between Z and A (to_free = 1: A -> Z): move its contribution
   between the Gram blocks. */
#if INFL__LB_AVX
/* The loop below over b in 4-wide registers (element-wise products and sums: the same bits). */
__attribute__((target("avx"))) static void infl__lb_move_avx(infl__lb *lb, const double *yv, const double *sv,
                                                              double sign) {
    int m = lb->m, col = lb->col, a, b;
    for (a = 0; a < col; a++) {
        double ya = sign * yv[a], sa = sign * sv[a];
        double *zyy = lb->zyy + a * m, *ass = lb->ass + a * m, *zsy = lb->zsy + a * m, *asy = lb->asy + a * m;
        __m256d vya = _mm256_set1_pd(ya), vsa = _mm256_set1_pd(sa);
        for (b = 0; b + 3 <= a; b += 4) {
            _mm256_storeu_pd(zyy + b, _mm256_add_pd(_mm256_loadu_pd(zyy + b), _mm256_mul_pd(vya, _mm256_loadu_pd(yv + b))));
            _mm256_storeu_pd(ass + b, _mm256_sub_pd(_mm256_loadu_pd(ass + b), _mm256_mul_pd(vsa, _mm256_loadu_pd(sv + b))));
        }
        for (; b <= a; b++) {
            zyy[b] += ya * yv[b];
            ass[b] -= sa * sv[b];
        }
        for (b = 0; b + 4 <= col; b += 4) {
            __m256d t = _mm256_mul_pd(vsa, _mm256_loadu_pd(yv + b));
            _mm256_storeu_pd(zsy + b, _mm256_add_pd(_mm256_loadu_pd(zsy + b), t));
            _mm256_storeu_pd(asy + b, _mm256_sub_pd(_mm256_loadu_pd(asy + b), t));
        }
        for (; b < col; b++) {
            double t = sa * yv[b];
            zsy[b] += t;
            asy[b] -= t;
        }
    }
}
#endif

static void infl__lb_move_variable(infl__lb *lb, int i, int to_free) {
    int m = lb->m, ms = lb->ms, col = lb->col, a, b;
    const double *wi = lb->w + (size_t)i * (size_t)(2 * ms);
    double sign = to_free ? 1.0 : -1.0, *yv = lb->wb, *sv = lb->wb + m;
    for (a = 0; a < col; a++) {
        yv[a] = wi[lb->slot[a]];
        sv[a] = wi[ms + lb->slot[a]];
    }
#if INFL__LB_AVX
    if (lb->use_avx) {
        infl__lb_move_avx(lb, yv, sv, sign);
        lb->zflag[i] = (uint8_t)to_free;
        lb->kvalid = 0;
        return;
    }
#endif
    for (a = 0; a < col; a++) {
        double ya = sign * yv[a], sa = sign * sv[a];
        double *zyy = lb->zyy + a * m, *ass = lb->ass + a * m, *zsy = lb->zsy + a * m, *asy = lb->asy + a * m;
        for (b = 0; b <= a; b++) {
            zyy[b] += ya * yv[b];
            ass[b] -= sa * sv[b];
        }
        for (b = 0; b < col; b++) {
            double t = sa * yv[b];
            zsy[b] += t;
            asy[b] -= t;
        }
    }
    lb->zflag[i] = (uint8_t)to_free;
    lb->kvalid = 0;
}

/* Factor the middle matrix of the reduced inverse (BLNZ §5.1, Sherman–Morrison–Woodbury):
   with What = Z^T W, the reduced Hessian is theta I - What M What^T and
   (theta I - What M What^T)^{-1} = I/theta + What N^{-1} What^T / theta^2,
   N = M^{-1} - What^T What / theta = [[-A, B^T], [B, C]],
   A = D + Y^T ZZ^T Y / theta,  B = L_a - R_z (L_a strictly lower part of S^T AA^T Y,
   R_z upper part with diagonal of S^T ZZ^T Y),  C = theta S^T AA^T S.
   N = [[L1, 0], [-F^T, L2]] diag(-I, I) [[L1^T, -F], [0, L2^T]] with A = L1 L1^T,
   F = L1^{-1} B^T, L2 L2^T = C + F^T F. */
static int infl__lb_formk(infl__lb *lb) {
    int m = lb->m, col = lb->col, i, j, k;
    double th = lb->theta;
    for (i = 0; i < col; i++)
        for (j = 0; j <= i; j++) lb->k1[i * m + j] = lb->zyy[i * m + j] / th + (i == j ? lb->sy[i * m + i] : 0.0);
    if (infl__lb_chol(lb->k1, m, col)) return -1;
    /* kf column j = L1^{-1} (row j of B)^T; B[i][j] = asy[i][j] (i > j), -zsy[i][j] (i <= j) */
    for (j = 0; j < col; j++) {
        double *colv = lb->tmp;
        /* colv[k] = B[j][k] */
        for (k = 0; k < col; k++) colv[k] = (j > k) ? lb->asy[j * m + k] : -lb->zsy[j * m + k];
        infl__lb_lsolve(lb->k1, m, col, colv);
        for (k = 0; k < col; k++) lb->kf[k * m + j] = colv[k];
    }
    for (i = 0; i < col; i++)
        for (j = 0; j <= i; j++) {
            double s = th * lb->ass[i * m + j];
            for (k = 0; k < col; k++) s += lb->kf[k * m + i] * lb->kf[k * m + j];
            lb->k2[i * m + j] = s;
        }
    if (infl__lb_chol(lb->k2, m, col)) return -2;
    lb->kvalid = 1;
    return 0;
}

/* u = N^{-1} v (2col), with the factors of infl__lb_formk. */
static void infl__lb_ksolve(const infl__lb *lb, double *v) {
    int m = lb->m, col = lb->col, i, k;
    double *v1 = v, *v2 = v + col;
    infl__lb_lsolve(lb->k1, m, col, v1);
    for (i = 0; i < col; i++) {
        double s = 0.0;
        for (k = 0; k < col; k++) s += lb->kf[k * m + i] * v1[k];
        v2[i] += s;
    }
    infl__lb_lsolve(lb->k2, m, col, v2);
    for (i = 0; i < col; i++) v1[i] = -v1[i];
    infl__lb_ltsolve(lb->k2, m, col, v2);
    for (i = 0; i < col; i++) {
        double s = 0.0;
        for (k = 0; k < col; k++) s += lb->kf[i * m + k] * v2[k];
        v1[i] += s;
    }
    infl__lb_ltsolve(lb->k1, m, col, v1);
}
