/* geom/predicates.c — robust adaptive orient2d and incircle after Shewchuk,
   "Adaptive precision floating-point arithmetic and fast robust geometric
   predicates" (1997). Own code: expansions (non-overlapping sums of doubles),
   error-free transformations (two_sum, two_product with Dekker's split), and the
   published error bounds (eps = 2^-53):
     orient2d:  A = (3+16eps)eps, B = (2+12eps)eps, C = (9+64eps)eps^2
     incircle:  A = (10+96eps)eps
     result:    (3+8eps)eps
   orient2d goes through all four stages (float filter, rounded-difference
   expansion, tail correction, exact); incircle has the float filter and then an
   exact evaluation on expansions (the exact path is rare). Requires IEEE double
   arithmetic with round-to-nearest and no contraction into FMA (C11 mode of GCC
   does not contract). */
#include <math.h>

#define INFL__PRED_EPS 1.1102230246251565e-16 /* 2^-53 */
#define INFL__PRED_SPLITTER 134217729.0        /* 2^27 + 1 */
#define INFL__PRED_CCW_A ((3.0 + 16.0 * INFL__PRED_EPS) * INFL__PRED_EPS)
#define INFL__PRED_CCW_B ((2.0 + 12.0 * INFL__PRED_EPS) * INFL__PRED_EPS)
#define INFL__PRED_CCW_C ((9.0 + 64.0 * INFL__PRED_EPS) * INFL__PRED_EPS * INFL__PRED_EPS)
#define INFL__PRED_ICC_A ((10.0 + 96.0 * INFL__PRED_EPS) * INFL__PRED_EPS)
#define INFL__PRED_RESULT ((3.0 + 8.0 * INFL__PRED_EPS) * INFL__PRED_EPS)

/* x + y = a + b exactly */
static inline void infl__pred_two_sum(double a, double b, double *x, double *y) {
    double s = a + b, bv = s - a, av = s - bv;
    *x = s;
    *y = (a - av) + (b - bv);
}
/* x + y = a - b exactly */
static inline void infl__pred_two_diff(double a, double b, double *x, double *y) {
    double s = a - b, bv = a - s, av = s + bv;
    *x = s;
    *y = (a - av) + (bv - b);
}
static inline double infl__pred_diff_tail(double a, double b, double s) {
    double bv = a - s, av = s + bv;
    return (a - av) + (bv - b);
}
static inline void infl__pred_split(double a, double *hi, double *lo) {
    double c = INFL__PRED_SPLITTER * a, big = c - a;
    *hi = c - big;
    *lo = a - *hi;
}
/* x + y = a * b exactly (Dekker / Veltkamp) */
static inline void infl__pred_two_product(double a, double b, double *x, double *y) {
    double p = a * b, ahi, alo, bhi, blo, e1, e2, e3;
    infl__pred_split(a, &ahi, &alo);
    infl__pred_split(b, &bhi, &blo);
    e1 = p - ahi * bhi;
    e2 = e1 - alo * bhi;
    e3 = e2 - ahi * blo;
    *x = p;
    *y = alo * blo - e3;
}

/* h = e + f (both non-overlapping, increasing magnitude); zero components dropped.
   h must have room for elen + flen. Returns the length of h. */
static int infl__pred_sum(int elen, const double *e, int flen, const double *f, double *h) {
    double q, qnew, hh, enow, fnow;
    int ei = 0, fi = 0, hi = 0;
    if (elen == 0) { int i; for (i = 0; i < flen; i++) h[i] = f[i]; return flen; }
    if (flen == 0) { int i; for (i = 0; i < elen; i++) h[i] = e[i]; return elen; }
    enow = e[0];
    fnow = f[0];
    if ((fnow > enow) == (fnow > -enow)) { q = enow; ei++; }
    else { q = fnow; fi++; }
    if (ei < elen && fi < flen) {
        enow = e[ei];
        fnow = f[fi];
        if ((fnow > enow) == (fnow > -enow)) {
            /* fast two sum q + enow */
            qnew = enow + q; hh = q - (qnew - enow); ei++;
        } else {
            qnew = fnow + q; hh = q - (qnew - fnow); fi++;
        }
        q = qnew;
        if (hh != 0.0) h[hi++] = hh;
        while (ei < elen && fi < flen) {
            enow = e[ei];
            fnow = f[fi];
            if ((fnow > enow) == (fnow > -enow)) { infl__pred_two_sum(q, enow, &qnew, &hh); ei++; }
            else { infl__pred_two_sum(q, fnow, &qnew, &hh); fi++; }
            q = qnew;
            if (hh != 0.0) h[hi++] = hh;
        }
    }
    while (ei < elen) {
        infl__pred_two_sum(q, e[ei++], &qnew, &hh);
        q = qnew;
        if (hh != 0.0) h[hi++] = hh;
    }
    while (fi < flen) {
        infl__pred_two_sum(q, f[fi++], &qnew, &hh);
        q = qnew;
        if (hh != 0.0) h[hi++] = hh;
    }
    if (q != 0.0 || hi == 0) h[hi++] = q;
    return hi;
}

/* h = b * e; h has room for 2 * elen. Returns length. */
static int infl__pred_scale(int elen, const double *e, double b, double *h) {
    double q, sum, hh, p1, p0;
    int i, hi = 0;
    if (elen == 0) return 0;
    infl__pred_two_product(e[0], b, &q, &hh);
    if (hh != 0.0) h[hi++] = hh;
    for (i = 1; i < elen; i++) {
        infl__pred_two_product(e[i], b, &p1, &p0);
        infl__pred_two_sum(q, p0, &sum, &hh);
        if (hh != 0.0) h[hi++] = hh;
        /* fast two sum p1 + sum (|p1| >= |sum|) */
        q = p1 + sum;
        hh = sum - (q - p1);
        if (hh != 0.0) h[hi++] = hh;
    }
    if (q != 0.0 || hi == 0) h[hi++] = q;
    return hi;
}

/* h = e * f; tmp and h need room for 2*elen*flen. Returns length. */
static int infl__pred_mul(int elen, const double *e, int flen, const double *f, double *h, double *tmp, double *tmp2) {
    int i, hlen = 0;
    for (i = 0; i < flen; i++) {
        int tl = infl__pred_scale(elen, e, f[i], tmp), j, nl;
        nl = infl__pred_sum(hlen, h, tl, tmp, tmp2);
        for (j = 0; j < nl; j++) h[j] = tmp2[j];
        hlen = nl;
    }
    if (hlen == 0) { h[0] = 0.0; hlen = 1; }
    return hlen;
}

static double infl__pred_estimate(int elen, const double *e) {
    double s = 0.0;
    int i;
    for (i = 0; i < elen; i++) s += e[i];
    return s;
}

static double infl__orient2d_adapt(const double *pa, const double *pb, const double *pc, double detsum) {
    double acx = pa[0] - pc[0], bcx = pb[0] - pc[0], acy = pa[1] - pc[1], bcy = pb[1] - pc[1];
    double l1, l0, r1, r0, B[4], u[4], C1[8], C2[12], D[16], s1, s0, t1, t0;
    double det, errbound, acxt, acyt, bcxt, bcyt;
    int blen, c1len, c2len, dlen;
    infl__pred_two_product(acx, bcy, &l1, &l0);
    infl__pred_two_product(acy, bcx, &r1, &r0);
    {
        double e[2] = {l0, l1}, f[2] = {-r0, -r1};
        blen = infl__pred_sum(2, e, 2, f, B);
    }
    det = infl__pred_estimate(blen, B);
    errbound = INFL__PRED_CCW_B * detsum;
    if (det >= errbound || -det >= errbound) return det;
    acxt = infl__pred_diff_tail(pa[0], pc[0], acx);
    bcxt = infl__pred_diff_tail(pb[0], pc[0], bcx);
    acyt = infl__pred_diff_tail(pa[1], pc[1], acy);
    bcyt = infl__pred_diff_tail(pb[1], pc[1], bcy);
    if (acxt == 0.0 && acyt == 0.0 && bcxt == 0.0 && bcyt == 0.0) return det;
    errbound = INFL__PRED_CCW_C * detsum + INFL__PRED_RESULT * fabs(det);
    det += (acx * bcyt + bcy * acxt) - (acy * bcxt + bcx * acyt);
    if (det >= errbound || -det >= errbound) return det;
    /* exact: B + (acxt*bcy - acyt*bcx) + (acx*bcyt - acy*bcxt) + (acxt*bcyt - acyt*bcxt) */
    infl__pred_two_product(acxt, bcy, &s1, &s0);
    infl__pred_two_product(acyt, bcx, &t1, &t0);
    { double e[2] = {s0, s1}, f[2] = {-t0, -t1}; int ul = infl__pred_sum(2, e, 2, f, u); c1len = infl__pred_sum(blen, B, ul, u, C1); }
    infl__pred_two_product(acx, bcyt, &s1, &s0);
    infl__pred_two_product(acy, bcxt, &t1, &t0);
    { double e[2] = {s0, s1}, f[2] = {-t0, -t1}; int ul = infl__pred_sum(2, e, 2, f, u); c2len = infl__pred_sum(c1len, C1, ul, u, C2); }
    infl__pred_two_product(acxt, bcyt, &s1, &s0);
    infl__pred_two_product(acyt, bcxt, &t1, &t0);
    { double e[2] = {s0, s1}, f[2] = {-t0, -t1}; int ul = infl__pred_sum(2, e, 2, f, u); dlen = infl__pred_sum(c2len, C2, ul, u, D); }
    return D[dlen - 1];
}

/* > 0 if a, b, c are counter-clockwise, < 0 clockwise, 0 collinear (exact sign). */
double infl__orient2d(const double *pa, const double *pb, const double *pc) {
    double detleft = (pa[0] - pc[0]) * (pb[1] - pc[1]);
    double detright = (pa[1] - pc[1]) * (pb[0] - pc[0]);
    double det = detleft - detright, detsum, errbound;
    if (detleft > 0.0) {
        if (detright <= 0.0) return det;
        detsum = detleft + detright;
    } else if (detleft < 0.0) {
        if (detright >= 0.0) return det;
        detsum = -detleft - detright;
    } else {
        return det;
    }
    errbound = INFL__PRED_CCW_A * detsum;
    if (det >= errbound || -det >= errbound) return det;
    return infl__orient2d_adapt(pa, pb, pc, detsum);
}

/* Exact incircle on expansions of the exact coordinate differences. */
static double infl__incircle_exact(const double *pa, const double *pb, const double *pc, const double *pd) {
    double ad[2][2], bd[2][2], cd[2][2]; /* [x|y][tail, head] */
    double m1[8], m2[8], cr[3][16], lf[3][16], t1[8], t2[8];
    double prod[512], tmp[512], tmp2[1024], acc[1536], acc2[1536];
    int crl[3], lfl[3], accl = 0, k;
    const double *P[3] = {pa, pb, pc};
    double (*D[3])[2] = {ad, bd, cd};
    for (k = 0; k < 3; k++) {
        infl__pred_two_diff(P[k][0], pd[0], &D[k][0][1], &D[k][0][0]);
        infl__pred_two_diff(P[k][1], pd[1], &D[k][1][1], &D[k][1][0]);
    }
    /* cross terms: cr[0] = bx*cy - cx*by, cr[1] = cx*ay - ax*cy, cr[2] = ax*by - bx*ay */
    for (k = 0; k < 3; k++) {
        double (*U)[2] = D[(k + 1) % 3], (*V)[2] = D[(k + 2) % 3];
        double neg[2];
        int l1, l2;
        l1 = infl__pred_mul(2, U[0], 2, V[1], m1, tmp, tmp2);
        neg[0] = -V[0][0];
        neg[1] = -V[0][1];
        l2 = infl__pred_mul(2, neg, 2, U[1], m2, tmp, tmp2);
        crl[k] = infl__pred_sum(l1, m1, l2, m2, cr[k]);
        /* lift of point k */
        l1 = infl__pred_mul(2, D[k][0], 2, D[k][0], t1, tmp, tmp2);
        l2 = infl__pred_mul(2, D[k][1], 2, D[k][1], t2, tmp, tmp2);
        lfl[k] = infl__pred_sum(l1, t1, l2, t2, lf[k]);
    }
    for (k = 0; k < 3; k++) {
        int pl = infl__pred_mul(lfl[k], lf[k], crl[k], cr[k], prod, tmp, tmp2), j;
        int nl = infl__pred_sum(accl, acc, pl, prod, acc2);
        for (j = 0; j < nl; j++) acc[j] = acc2[j];
        accl = nl;
    }
    return acc[accl - 1];
}

/* > 0 if d lies inside the circle through a, b, c (a, b, c counter-clockwise),
   < 0 outside, 0 on it (exact sign). */
double infl__incircle(const double *pa, const double *pb, const double *pc, const double *pd) {
    double adx = pa[0] - pd[0], bdx = pb[0] - pd[0], cdx = pc[0] - pd[0];
    double ady = pa[1] - pd[1], bdy = pb[1] - pd[1], cdy = pc[1] - pd[1];
    double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, alift = adx * adx + ady * ady;
    double cdxady = cdx * ady, adxcdy = adx * cdy, blift = bdx * bdx + bdy * bdy;
    double adxbdy = adx * bdy, bdxady = bdx * ady, clift = cdx * cdx + cdy * cdy;
    double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    double permanent = (fabs(bdxcdy) + fabs(cdxbdy)) * alift + (fabs(cdxady) + fabs(adxcdy)) * blift +
                       (fabs(adxbdy) + fabs(bdxady)) * clift;
    double errbound = INFL__PRED_ICC_A * permanent;
    if (det > errbound || -det > errbound) return det;
    return infl__incircle_exact(pa, pb, pc, pd);
}

/* Exact sign of orient2d as -1, 0, +1 */
int infl__orient2d_sign(const double *pa, const double *pb, const double *pc) {
    double d = infl__orient2d(pa, pb, pc);
    return (d > 0.0) - (d < 0.0);
}
