/* Robust predicates: exact signs against 128-bit integer arithmetic on inputs that
   are integers times a power of two (so the oracle is exact), on degenerate and
   nearly degenerate configurations where plain floating point fails. */
#include "../harness.h"
#include "geom/geom.h"

__extension__ typedef __int128 i128;

static int sign128(i128 v) { return (v > 0) - (v < 0); }
static int sgn(double v) { return (v > 0) - (v < 0); }

/* exact orient2d of integer points */
static int orient_exact(const long long *a, const long long *b, const long long *c) {
    i128 d = (i128)(a[0] - c[0]) * (b[1] - c[1]) - (i128)(a[1] - c[1]) * (b[0] - c[0]);
    return sign128(d);
}
static int incircle_exact(const long long *a, const long long *b, const long long *c, const long long *d) {
    i128 adx = a[0] - d[0], ady = a[1] - d[1], bdx = b[0] - d[0], bdy = b[1] - d[1], cdx = c[0] - d[0], cdy = c[1] - d[1];
    i128 al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
    i128 v = al * (bdx * cdy - cdx * bdy) + bl * (cdx * ady - adx * cdy) + cl * (adx * bdy - bdx * ady);
    return sign128(v);
}

/* the classic failure: points near (0.5, 0.5) on a grid of ulps (Kettner et al.) */
static void test_orient_ulp_grid(void) {
    double b[2] = {12, 12}, c[2] = {24, 24}, a[2];
    const double u = ldexp(1.0, -53);
    int i, j, wrong_naive = 0;
    for (i = 0; i < 64; i++)
        for (j = 0; j < 64; j++) {
            long long A[2], B[2], C[2];
            double naive;
            a[0] = 0.5 + i * u;
            a[1] = 0.5 + j * u;
            /* scaled by 2^53: all integers */
            A[0] = (1LL << 52) + i; A[1] = (1LL << 52) + j;
            B[0] = 12LL << 53; B[1] = 12LL << 53;
            C[0] = 24LL << 53; C[1] = 24LL << 53;
            CHECK(sgn(infl__orient2d(a, b, c)) == orient_exact(A, B, C));
            CHECK(infl__orient2d_sign(a, b, c) == orient_exact(A, B, C));
            naive = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
            wrong_naive += sgn(naive) != orient_exact(A, B, C);
        }
    CHECK(wrong_naive > 0); /* the test input does defeat plain arithmetic */
}

static void test_orient_random_near_collinear(void) {
    infl__rng r;
    int k;
    infl__rng_seed(&r, 3);
    for (k = 0; k < 20000; k++) {
        long long A[2], B[2], C[2];
        double a[2], b[2], c[2];
        long long m = (long long)(infl__rng_next(&r) % 1000) - 500;
        int e;
        for (e = 0; e < 2; e++) {
            A[e] = (long long)(infl__rng_next(&r) >> 14) - (1LL << 49);
            B[e] = (long long)(infl__rng_next(&r) >> 14) - (1LL << 49);
        }
        /* C = A + m (B - A) / 1024 rounded, then perturbed by -1..1 */
        for (e = 0; e < 2; e++) C[e] = A[e] + (long long)((double)m * (double)(B[e] - A[e]) / 1024.0) + (long long)(infl__rng_next(&r) % 3) - 1;
        if (k % 3 == 0) { C[0] = 2 * B[0] - A[0]; C[1] = 2 * B[1] - A[1]; } /* exactly collinear */
        for (e = 0; e < 2; e++) {
            a[e] = ldexp((double)A[e], -30);
            b[e] = ldexp((double)B[e], -30);
            c[e] = ldexp((double)C[e], -30);
        }
        if (fabs((double)C[0]) >= 9e15 || fabs((double)C[1]) >= 9e15) continue;
        CHECK(sgn(infl__orient2d(a, b, c)) == orient_exact(A, B, C));
        CHECK(sgn(infl__orient2d(b, c, a)) == orient_exact(A, B, C));
        CHECK(sgn(infl__orient2d(b, a, c)) == -orient_exact(A, B, C));
    }
}

static void test_incircle_cocircular(void) {
    /* integer points on x^2 + y^2 = 25 m^2 (translated): exactly cocircular */
    static const int P[12][2] = {{5, 0}, {4, 3}, {3, 4}, {0, 5}, {-3, 4}, {-4, 3}, {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
    infl__rng r;
    int k, wrong_naive = 0;
    infl__rng_seed(&r, 5);
    for (k = 0; k < 20000; k++) {
        long long m = 1 + (long long)(infl__rng_next(&r) % 4000), ox = (long long)(infl__rng_next(&r) % (1u << 20)) - (1 << 19);
        long long oy = (long long)(infl__rng_next(&r) % (1u << 20)) - (1 << 19);
        int i0 = (int)(infl__rng_next(&r) % 12), i1, i2, i3, e;
        long long Q[4][2];
        double q[4][2], naive;
        do i1 = (int)(infl__rng_next(&r) % 12); while (i1 == i0);
        do i2 = (int)(infl__rng_next(&r) % 12); while (i2 == i0 || i2 == i1);
        do i3 = (int)(infl__rng_next(&r) % 12); while (i3 == i0 || i3 == i1 || i3 == i2);
        {
            int idx[4] = {i0, i1, i2, i3}, j;
            for (j = 0; j < 4; j++) {
                Q[j][0] = ox + m * P[idx[j]][0];
                Q[j][1] = oy + m * P[idx[j]][1];
            }
        }
        if (k % 2) { Q[3][0] += (long long)(infl__rng_next(&r) % 3) - 1; Q[3][1] += (long long)(infl__rng_next(&r) % 3) - 1; }
        /* orient a, b, c counter-clockwise */
        if (orient_exact(Q[0], Q[1], Q[2]) < 0)
            for (e = 0; e < 2; e++) { long long t = Q[1][e]; Q[1][e] = Q[2][e]; Q[2][e] = t; }
        for (e = 0; e < 4; e++) { q[e][0] = ldexp((double)Q[e][0], -7) + 1024.0; q[e][1] = ldexp((double)Q[e][1], -7) - 512.0; }
        /* the +1024 / -512 offsets are exact at this scale: shift the oracle equally */
        CHECK(sgn(infl__incircle(q[0], q[1], q[2], q[3])) == incircle_exact(Q[0], Q[1], Q[2], Q[3]));
        {
            double adx = q[0][0] - q[3][0], ady = q[0][1] - q[3][1], bdx = q[1][0] - q[3][0], bdy = q[1][1] - q[3][1];
            double cdx = q[2][0] - q[3][0], cdy = q[2][1] - q[3][1];
            naive = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                    (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
            wrong_naive += sgn(naive) != incircle_exact(Q[0], Q[1], Q[2], Q[3]);
        }
    }
    CHECK(wrong_naive > 0);
}

static void test_incircle_simple(void) {
    double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, in[2] = {0.5, 0.5}, on[2] = {1, 1}, out[2] = {2, 2};
    CHECK(infl__incircle(a, b, c, in) > 0);
    CHECK(infl__incircle(a, b, c, on) == 0);
    CHECK(infl__incircle(a, b, c, out) < 0);
    CHECK(infl__orient2d(a, b, c) > 0);
    CHECK(infl__orient2d(a, c, b) < 0);
    CHECK(infl__orient2d(a, b, b) == 0);
}

static const infl_test TESTS[] = {
    TEST(test_orient_ulp_grid),
    TEST(test_orient_random_near_collinear),
    TEST(test_incircle_cocircular),
    TEST(test_incircle_simple),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
