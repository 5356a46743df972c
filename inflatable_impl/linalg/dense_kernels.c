/* linalg — dense kernels of the supernodal Cholesky (column-major):
     panel potrf: Cholesky of the leading n columns of an m x n panel
                  [L11; L21] (L11 := chol, L21 := L21 L11^-T), blocked left-looking;
     syrk (lower) and gemm (A B^T) updates.
   Register-blocked 8x4 / 4x4 micro-kernels with AVX2+FMA intrinsics, and 8x8 ones
   with AVX-512 for the gemm and syrk updates, chosen at run time
   (__builtin_cpu_supports; the rest of the library is built for the baseline ISA),
   portable C otherwise. Every vector path sums each entry the same way (the same
   results bit for bit). With INFL_USE_BLAS large blocks go to BLAS/LAPACK. */
#include "sparse.h"
#include <math.h>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define INFL__DK_X86 1
#include <immintrin.h>
#define INFL__DK_AVX2 __attribute__((target("avx2,fma")))
#else
#define INFL__DK_X86 0
#endif

#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
/* Fortran BLAS/LAPACK (LP64), declared here so that no header is needed. */
void dgemm_(const char *ta, const char *tb, const int *m, const int *n, const int *k, const double *alpha,
            const double *a, const int *lda, const double *b, const int *ldb, const double *beta, double *c,
            const int *ldc);
void dsyrk_(const char *uplo, const char *trans, const int *n, const int *k, const double *alpha, const double *a,
            const int *lda, const double *beta, double *c, const int *ldc);
void dtrsm_(const char *side, const char *uplo, const char *transa, const char *diag, const int *m, const int *n,
            const double *alpha, const double *a, const int *lda, double *b, const int *ldb);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
#define INFL__DK_BLAS_MIN 48 /* blocks with fewer columns stay in the bundled kernels */
#endif

/* start of column j of an n x n lower matrix: square (ldc) or packed (ldc = 0) */
static double *infl__dk_col(double *c, int n, int ldc, int j) {
    return ldc > 0 ? c + (size_t)j * ldc : c + (size_t)j * (size_t)(2 * n - j - 1) / 2;
}

/* ---- portable micro-kernel: C (mb x nb) -= A (mb x k) B (nb x k)^T, mb <= 8, nb <= 4 */
static void infl__dk_tile_c(int mb, int nb, int k, const double *a, int lda, const double *b, int ldb,
                            double *const *cp) {
    double acc[4][8] = {{0}};
    int p, i, j;
    for (p = 0; p < k; p++) {
        const double *ap = a + (size_t)p * lda, *bp = b + (size_t)p * ldb;
        for (j = 0; j < nb; j++) {
            double bj = bp[j];
            for (i = 0; i < mb; i++) acc[j][i] += ap[i] * bj;
        }
    }
    for (j = 0; j < nb; j++)
        for (i = 0; i < mb; i++) cp[j][i] -= acc[j][i];
}

#if INFL__DK_X86
INFL__DK_AVX2 static void infl__dk_tile8x4_avx2(int k, const double *a, int lda, const double *b, int ldb,
                                                double *const *cp) {
    __m256d c00 = _mm256_setzero_pd(), c01 = c00, c02 = c00, c03 = c00;
    __m256d c10 = c00, c11 = c00, c12 = c00, c13 = c00;
    int p;
    for (p = 0; p < k; p++) {
        const double *ap = a + (size_t)p * lda, *bp = b + (size_t)p * ldb;
        __m256d a0 = _mm256_loadu_pd(ap), a1 = _mm256_loadu_pd(ap + 4), bv;
        bv = _mm256_broadcast_sd(bp);
        c00 = _mm256_fmadd_pd(a0, bv, c00);
        c10 = _mm256_fmadd_pd(a1, bv, c10);
        bv = _mm256_broadcast_sd(bp + 1);
        c01 = _mm256_fmadd_pd(a0, bv, c01);
        c11 = _mm256_fmadd_pd(a1, bv, c11);
        bv = _mm256_broadcast_sd(bp + 2);
        c02 = _mm256_fmadd_pd(a0, bv, c02);
        c12 = _mm256_fmadd_pd(a1, bv, c12);
        bv = _mm256_broadcast_sd(bp + 3);
        c03 = _mm256_fmadd_pd(a0, bv, c03);
        c13 = _mm256_fmadd_pd(a1, bv, c13);
    }
#define INFL__DK_STORE(col, lo, hi)                                                     \
    do {                                                                                \
        double *cc = cp[col];                                                           \
        _mm256_storeu_pd(cc, _mm256_sub_pd(_mm256_loadu_pd(cc), lo));                   \
        _mm256_storeu_pd(cc + 4, _mm256_sub_pd(_mm256_loadu_pd(cc + 4), hi));           \
    } while (0)
    INFL__DK_STORE(0, c00, c10);
    INFL__DK_STORE(1, c01, c11);
    INFL__DK_STORE(2, c02, c12);
    INFL__DK_STORE(3, c03, c13);
#undef INFL__DK_STORE
}

INFL__DK_AVX2 static void infl__dk_tile4x4_avx2(int k, const double *a, int lda, const double *b, int ldb,
                                                double *const *cp) {
    __m256d c0 = _mm256_setzero_pd(), c1 = c0, c2 = c0, c3 = c0;
    int p;
    for (p = 0; p < k; p++) {
        const double *bp = b + (size_t)p * ldb;
        __m256d a0 = _mm256_loadu_pd(a + (size_t)p * lda);
        c0 = _mm256_fmadd_pd(a0, _mm256_broadcast_sd(bp), c0);
        c1 = _mm256_fmadd_pd(a0, _mm256_broadcast_sd(bp + 1), c1);
        c2 = _mm256_fmadd_pd(a0, _mm256_broadcast_sd(bp + 2), c2);
        c3 = _mm256_fmadd_pd(a0, _mm256_broadcast_sd(bp + 3), c3);
    }
    _mm256_storeu_pd(cp[0], _mm256_sub_pd(_mm256_loadu_pd(cp[0]), c0));
    _mm256_storeu_pd(cp[1], _mm256_sub_pd(_mm256_loadu_pd(cp[1]), c1));
    _mm256_storeu_pd(cp[2], _mm256_sub_pd(_mm256_loadu_pd(cp[2]), c2));
    _mm256_storeu_pd(cp[3], _mm256_sub_pd(_mm256_loadu_pd(cp[3]), c3));
}

/* 8 x nb and 4 x nb tiles with nb < 4 */
INFL__DK_AVX2 static void infl__dk_tile8xn_avx2(int nb, int k, const double *a, int lda, const double *b, int ldb,
                                                double *const *cp) {
    __m256d lo[3], hi[3];
    int p, j;
    for (j = 0; j < 3; j++) lo[j] = hi[j] = _mm256_setzero_pd();
    for (p = 0; p < k; p++) {
        const double *ap = a + (size_t)p * lda, *bp = b + (size_t)p * ldb;
        __m256d a0 = _mm256_loadu_pd(ap), a1 = _mm256_loadu_pd(ap + 4);
        for (j = 0; j < nb; j++) {
            __m256d bv = _mm256_broadcast_sd(bp + j);
            lo[j] = _mm256_fmadd_pd(a0, bv, lo[j]);
            hi[j] = _mm256_fmadd_pd(a1, bv, hi[j]);
        }
    }
    for (j = 0; j < nb; j++) {
        double *cc = cp[j];
        _mm256_storeu_pd(cc, _mm256_sub_pd(_mm256_loadu_pd(cc), lo[j]));
        _mm256_storeu_pd(cc + 4, _mm256_sub_pd(_mm256_loadu_pd(cc + 4), hi[j]));
    }
}

/* mb x nb tiles with mb < 8 (rows by masked loads and stores: nothing outside the tile
   is read or written), nb <= 4; the edge tiles of the small fronts of 2D meshes */
INFL__DK_AVX2 static void infl__dk_tile_mask_avx2(int mb, int nb, int k, const double *a, int lda, const double *b,
                                                  int ldb, double *const *cp) {
    __m256i m0 = _mm256_setr_epi64x(mb > 0 ? -1 : 0, mb > 1 ? -1 : 0, mb > 2 ? -1 : 0, mb > 3 ? -1 : 0);
    __m256i m1 = _mm256_setr_epi64x(mb > 4 ? -1 : 0, mb > 5 ? -1 : 0, mb > 6 ? -1 : 0, mb > 7 ? -1 : 0);
    __m256d lo[4], hi[4];
    int p, j;
    for (j = 0; j < 4; j++) lo[j] = hi[j] = _mm256_setzero_pd();
    if (mb > 4) {
        for (p = 0; p < k; p++) {
            const double *ap = a + (size_t)p * lda, *bp = b + (size_t)p * ldb;
            __m256d a0 = _mm256_loadu_pd(ap), a1 = _mm256_maskload_pd(ap + 4, m1);
            for (j = 0; j < nb; j++) {
                __m256d bv = _mm256_broadcast_sd(bp + j);
                lo[j] = _mm256_fmadd_pd(a0, bv, lo[j]);
                hi[j] = _mm256_fmadd_pd(a1, bv, hi[j]);
            }
        }
    } else {
        for (p = 0; p < k; p++) {
            const double *bp = b + (size_t)p * ldb;
            __m256d a0 = _mm256_maskload_pd(a + (size_t)p * lda, m0);
            for (j = 0; j < nb; j++) lo[j] = _mm256_fmadd_pd(a0, _mm256_broadcast_sd(bp + j), lo[j]);
        }
    }
    for (j = 0; j < nb; j++) {
        double *cc = cp[j];
        _mm256_maskstore_pd(cc, m0, _mm256_sub_pd(_mm256_maskload_pd(cc, m0), lo[j]));
        if (mb > 4) _mm256_maskstore_pd(cc + 4, m1, _mm256_sub_pd(_mm256_maskload_pd(cc + 4, m1), hi[j]));
    }
}

/* one tile C(i0.., j0..) -= A(i0.., :) B(j0.., :)^T with column pointers cp */
INFL__DK_AVX2 static void infl__dk_tile_avx2(int mb, int nb, int k, const double *ai, int lda, const double *bj,
                                             int ldb, double *const *cp) {
    if (mb == 8 && nb == 4) infl__dk_tile8x4_avx2(k, ai, lda, bj, ldb, cp);
    else if (mb == 8) infl__dk_tile8xn_avx2(nb, k, ai, lda, bj, ldb, cp);
    else if (mb == 4 && nb == 4) infl__dk_tile4x4_avx2(k, ai, lda, bj, ldb, cp);
    else infl__dk_tile_mask_avx2(mb, nb, k, ai, lda, bj, ldb, cp);
}

/* Cache blocking: a KC x NC block of B stays in L2 while 8-row strips of A
   (8 x KC, in L1) sweep over it; no packing (the blocks are read in place). */
#define INFL__DK_KC 256
#define INFL__DK_NC INFL__DENSE_SYRK_CHUNK /* column blocks; also the syrk column-range unit */

/* The tile loops of the gemm and syrk updates, for tiles of up to 8 rows and W = 4 (AVX2)
   or 8 (AVX-512) columns; a last block of fewer than W columns goes by 4-column tiles.
   Always inlined into each instruction set's wrapper below, so the loops are compiled for
   the wrapper's instruction set and tile is called directly. */
typedef void (*infl__dk_tile_fn)(int mb, int nb, int k, const double *a, int lda, const double *b, int ldb,
                                 double *const *cp);
static inline int infl__dk_tile_cols(int w, int left) {
    int nb = left < w ? left : w;
    return nb < w && nb > 4 ? 4 : nb;
}

/* C (m x n) -= A B^T by tiles */
static inline __attribute__((always_inline)) void infl__dk_gemm_tiles(int w, infl__dk_tile_fn tile, int m, int n,
                                                                      int k, const double *a, int lda,
                                                                      const double *b, int ldb, double *c, int ldc) {
    int i0, j0, j, jc, pc;
    for (jc = 0; jc < n; jc += INFL__DK_NC) {
        int jn = n - jc < INFL__DK_NC ? n - jc : INFL__DK_NC;
        for (pc = 0; pc < k; pc += INFL__DK_KC) {
            int kb = k - pc < INFL__DK_KC ? k - pc : INFL__DK_KC;
            const double *ap = a + (size_t)pc * lda, *bp = b + (size_t)pc * ldb;
            for (i0 = 0; i0 < m; i0 += 8) {
                int mb = m - i0 < 8 ? m - i0 : 8;
                for (j0 = jc; j0 < jc + jn;) {
                    int nb = infl__dk_tile_cols(w, jc + jn - j0);
                    double *cp[8];
                    for (j = 0; j < nb; j++) cp[j] = c + (size_t)(j0 + j) * ldc + i0;
                    tile(mb, nb, kb, ap + i0, lda, bp + j0, ldb, cp);
                    j0 += nb;
                }
            }
        }
    }
}

/* lower C (n x n) -= A A^T, columns [jlo, jhi) (jlo a multiple of INFL__DK_NC: the same
   tiles as the whole call): tiles below the diagonal as gemm, diagonal tiles through a
   scratch tile of which only i >= j is added */
static inline __attribute__((always_inline)) void infl__dk_syrk_tiles(int w, infl__dk_tile_fn tile, int n, int k,
                                                                      const double *a, int lda, double *c, int ldc,
                                                                      int jlo, int jhi) {
    int i0, j0, i, j, jc, pc;
    for (jc = jlo; jc < jhi; jc += INFL__DK_NC) {
        int jn = jhi - jc < INFL__DK_NC ? jhi - jc : INFL__DK_NC;
        for (pc = 0; pc < k; pc += INFL__DK_KC) {
            int kb = k - pc < INFL__DK_KC ? k - pc : INFL__DK_KC;
            const double *ap = a + (size_t)pc * lda;
            for (i0 = (jc / 8) * 8; i0 < n; i0 += 8) {
                int mb = n - i0 < 8 ? n - i0 : 8;
                for (j0 = jc; j0 < jc + jn && j0 < i0 + mb;) {
                    int nb = infl__dk_tile_cols(w, jc + jn - j0);
                    const double *ai = ap + i0, *bj = ap + j0;
                    double *cp[8];
                    for (j = 0; j < nb; j++) cp[j] = infl__dk_col(c, n, ldc, j0 + j) + i0;
                    if (j0 + nb - 1 <= i0) { /* tile entirely on or below the diagonal */
                        tile(mb, nb, kb, ai, lda, bj, lda, cp);
                    } else {
                        double t[64], *tp[8];
                        for (i = 0; i < 8 * w; i++) t[i] = 0.0;
                        for (j = 0; j < w; j++) tp[j] = t + 8 * j;
                        tile(mb, nb, kb, ai, lda, bj, lda, tp);
                        for (j = 0; j < nb; j++)
                            for (i = 0; i < mb; i++)
                                if (i0 + i >= j0 + j) cp[j][i] += t[j * 8 + i];
                    }
                    j0 += nb;
                }
            }
        }
    }
}

INFL__DK_AVX2 static void infl__dk_gemm_avx2(int m, int n, int k, const double *a, int lda, const double *b, int ldb,
                                             double *c, int ldc) {
    infl__dk_gemm_tiles(4, infl__dk_tile_avx2, m, n, k, a, lda, b, ldb, c, ldc);
}

INFL__DK_AVX2 static void infl__dk_syrk_avx2(int n, int k, const double *a, int lda, double *c, int ldc, int jlo,
                                             int jhi) {
    infl__dk_syrk_tiles(4, infl__dk_tile_avx2, n, k, a, lda, c, ldc, jlo, jhi);
}

/* unblocked panel: columns j0 .. j0+jb-1 of the m-row panel, updated by the
   earlier columns of the same block; returns -1 or the failing column */
INFL__DK_AVX2 static int infl__dk_panel_avx2(int m, int j0, int jb, double *a, int lda) {
    int j, kk, i;
    for (j = j0; j < j0 + jb; j++) {
        double *cj = a + (size_t)j * lda, d, inv;
        __m256d vinv;
        for (kk = j0; kk < j; kk++) {
            const double *ck = a + (size_t)kk * lda;
            double l = ck[j];
            __m256d lv = _mm256_set1_pd(l);
            i = j;
            for (; i + 4 <= m; i += 4)
                _mm256_storeu_pd(cj + i, _mm256_fnmadd_pd(_mm256_loadu_pd(ck + i), lv, _mm256_loadu_pd(cj + i)));
            for (; i < m; i++) cj[i] -= ck[i] * l;
        }
        d = cj[j];
        if (!(d > 0.0) || !isfinite(d)) return j;
        d = sqrt(d);
        inv = 1.0 / d;
        vinv = _mm256_set1_pd(inv);
        i = j + 1;
        for (; i + 4 <= m; i += 4) _mm256_storeu_pd(cj + i, _mm256_mul_pd(_mm256_loadu_pd(cj + i), vinv));
        for (; i < m; i++) cj[i] *= inv;
        cj[j] = d;
    }
    return -1;
}


/* y (m) += A x, A m x n (lda) */
INFL__DK_AVX2 static void infl__dk_gemv_n_avx2(int m, int n, const double *a, int lda, const double *x, double *y) {
    int j = 0, i;
    for (; j + 4 <= n; j += 4) {
        const double *a0 = a + (size_t)j * lda, *a1 = a0 + lda, *a2 = a1 + lda, *a3 = a2 + lda;
        __m256d x0 = _mm256_set1_pd(x[j]), x1 = _mm256_set1_pd(x[j + 1]), x2 = _mm256_set1_pd(x[j + 2]),
                x3 = _mm256_set1_pd(x[j + 3]);
        for (i = 0; i + 4 <= m; i += 4) {
            __m256d acc = _mm256_loadu_pd(y + i);
            acc = _mm256_fmadd_pd(_mm256_loadu_pd(a0 + i), x0, acc);
            acc = _mm256_fmadd_pd(_mm256_loadu_pd(a1 + i), x1, acc);
            acc = _mm256_fmadd_pd(_mm256_loadu_pd(a2 + i), x2, acc);
            acc = _mm256_fmadd_pd(_mm256_loadu_pd(a3 + i), x3, acc);
            _mm256_storeu_pd(y + i, acc);
        }
        for (; i < m; i++) y[i] += a0[i] * x[j] + a1[i] * x[j + 1] + a2[i] * x[j + 2] + a3[i] * x[j + 3];
    }
    for (; j < n; j++) {
        const double *a0 = a + (size_t)j * lda;
        __m256d x0 = _mm256_set1_pd(x[j]);
        for (i = 0; i + 4 <= m; i += 4)
            _mm256_storeu_pd(y + i, _mm256_fmadd_pd(_mm256_loadu_pd(a0 + i), x0, _mm256_loadu_pd(y + i)));
        for (; i < m; i++) y[i] += a0[i] * x[j];
    }
}

/* y (n) -= A^T x, A m x n (lda); four columns share each load of x */
INFL__DK_AVX2 static void infl__dk_gemv_t_avx2(int m, int n, const double *a, int lda, const double *x, double *y) {
    int j = 0, i;
    for (; j + 4 <= n; j += 4) {
        const double *a0 = a + (size_t)j * lda, *a1 = a0 + lda, *a2 = a1 + lda, *a3 = a2 + lda;
        __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0, h01, h23, sum;
        double t[4];
        for (i = 0; i + 4 <= m; i += 4) {
            __m256d xv = _mm256_loadu_pd(x + i);
            s0 = _mm256_fmadd_pd(_mm256_loadu_pd(a0 + i), xv, s0);
            s1 = _mm256_fmadd_pd(_mm256_loadu_pd(a1 + i), xv, s1);
            s2 = _mm256_fmadd_pd(_mm256_loadu_pd(a2 + i), xv, s2);
            s3 = _mm256_fmadd_pd(_mm256_loadu_pd(a3 + i), xv, s3);
        }
        h01 = _mm256_hadd_pd(s0, s1); /* s0[0]+s0[1], s1[0]+s1[1], s0[2]+s0[3], s1[2]+s1[3] */
        h23 = _mm256_hadd_pd(s2, s3);
        sum = _mm256_add_pd(_mm256_permute2f128_pd(h01, h23, 0x20), _mm256_permute2f128_pd(h01, h23, 0x31));
        _mm256_storeu_pd(t, sum);
        for (; i < m; i++) {
            t[0] += a0[i] * x[i];
            t[1] += a1[i] * x[i];
            t[2] += a2[i] * x[i];
            t[3] += a3[i] * x[i];
        }
        y[j] -= t[0];
        y[j + 1] -= t[1];
        y[j + 2] -= t[2];
        y[j + 3] -= t[3];
    }
    for (; j < n; j++) {
        const double *a0 = a + (size_t)j * lda;
        __m256d acc = _mm256_setzero_pd();
        double s, t[4];
        for (i = 0; i + 4 <= m; i += 4) acc = _mm256_fmadd_pd(_mm256_loadu_pd(a0 + i), _mm256_loadu_pd(x + i), acc);
        _mm256_storeu_pd(t, acc);
        s = (t[0] + t[1]) + (t[2] + t[3]);
        for (; i < m; i++) s += a0[i] * x[i];
        y[j] -= s;
    }
}

static int infl__dk_have_avx2(void) {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

/* ---- AVX-512: 8 x 8 tiles (one register per column, eight accumulators), rows by a
   mask when mb < 8. Every entry is summed as in the 8 x 4 tiles (FMA over p in order,
   then subtracted from C), so the results are the same bit for bit. */
#define INFL__DK_AVX512 __attribute__((target("avx512f,avx2,fma")))
INFL__DK_AVX512 static void infl__dk_tile8x8_avx512(int mb, int k, const double *a, int lda, const double *b, int ldb,
                                                    double *const *cp) {
    __mmask8 m = (__mmask8)(mb >= 8 ? 0xff : (1u << mb) - 1u);
    __m512d c0 = _mm512_setzero_pd(), c1 = c0, c2 = c0, c3 = c0, c4 = c0, c5 = c0, c6 = c0, c7 = c0;
    int p;
    for (p = 0; p < k; p++) {
        const double *bp = b + (size_t)p * ldb;
        __m512d a0 = _mm512_maskz_loadu_pd(m, a + (size_t)p * lda);
        c0 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[0]), c0);
        c1 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[1]), c1);
        c2 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[2]), c2);
        c3 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[3]), c3);
        c4 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[4]), c4);
        c5 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[5]), c5);
        c6 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[6]), c6);
        c7 = _mm512_fmadd_pd(a0, _mm512_set1_pd(bp[7]), c7);
    }
#define INFL__DK_STORE8(col, acc) \
    _mm512_mask_storeu_pd(cp[col], m, _mm512_sub_pd(_mm512_maskz_loadu_pd(m, cp[col]), acc))
    INFL__DK_STORE8(0, c0);
    INFL__DK_STORE8(1, c1);
    INFL__DK_STORE8(2, c2);
    INFL__DK_STORE8(3, c3);
    INFL__DK_STORE8(4, c4);
    INFL__DK_STORE8(5, c5);
    INFL__DK_STORE8(6, c6);
    INFL__DK_STORE8(7, c7);
#undef INFL__DK_STORE8
}

/* an AVX-512 tile: 8 x 8, or by the AVX2 tiles for fewer columns */
INFL__DK_AVX512 static void infl__dk_tile_avx512(int mb, int nb, int k, const double *ai, int lda, const double *bj,
                                                 int ldb, double *const *cp) {
    if (nb == 8) infl__dk_tile8x8_avx512(mb, k, ai, lda, bj, ldb, cp);
    else infl__dk_tile_avx2(mb, nb, k, ai, lda, bj, ldb, cp);
}

INFL__DK_AVX512 static void infl__dk_gemm_avx512(int m, int n, int k, const double *a, int lda, const double *b,
                                                 int ldb, double *c, int ldc) {
    infl__dk_gemm_tiles(8, infl__dk_tile_avx512, m, n, k, a, lda, b, ldb, c, ldc);
}

INFL__DK_AVX512 static void infl__dk_syrk_avx512(int n, int k, const double *a, int lda, double *c, int ldc, int jlo,
                                                 int jhi) {
    infl__dk_syrk_tiles(8, infl__dk_tile_avx512, n, k, a, lda, c, ldc, jlo, jhi);
}

static int infl__dk_have_avx512(void) {
    return __builtin_cpu_supports("avx512f") && infl__dk_have_avx2();
}
#endif /* INFL__DK_X86 */

/* ---- portable versions */
static void infl__dk_gemm_c(int m, int n, int k, const double *a, int lda, const double *b, int ldb, double *c,
                            int ldc) {
    int i0, j0, j;
    for (i0 = 0; i0 < m; i0 += 8)
        for (j0 = 0; j0 < n; j0 += 4) {
            double *cp[4];
            int nb = n - j0 < 4 ? n - j0 : 4;
            for (j = 0; j < nb; j++) cp[j] = c + (size_t)(j0 + j) * ldc + i0;
            infl__dk_tile_c(m - i0 < 8 ? m - i0 : 8, nb, k, a + i0, lda, b + j0, ldb, cp);
        }
}

static void infl__dk_syrk_c(int n, int k, const double *a, int lda, double *c, int ldc, int jlo, int jhi) {
    int j, p, i;
    for (j = jlo; j < jhi; j++) {
        double *cj = infl__dk_col(c, n, ldc, j);
        for (p = 0; p < k; p++) {
            const double *ap = a + (size_t)p * lda;
            double ajp = ap[j];
            for (i = j; i < n; i++) cj[i] -= ap[i] * ajp;
        }
    }
}

static int infl__dk_panel_c(int m, int j0, int jb, double *a, int lda) {
    int j, kk, i;
    for (j = j0; j < j0 + jb; j++) {
        double *cj = a + (size_t)j * lda, d, inv;
        for (kk = j0; kk < j; kk++) {
            const double *ck = a + (size_t)kk * lda;
            double l = ck[j];
            for (i = j; i < m; i++) cj[i] -= ck[i] * l;
        }
        d = cj[j];
        if (!(d > 0.0) || !isfinite(d)) return j;
        d = sqrt(d);
        cj[j] = d;
        inv = 1.0 / d;
        for (i = j + 1; i < m; i++) cj[i] *= inv;
    }
    return -1;
}

void infl__dense_gemm_nt(int m, int n, int k, const double *a, int lda, const double *b, int ldb, double *c,
                         int ldc) {
    if (m <= 0 || n <= 0 || k <= 0) return;
#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
    if (k >= INFL__DK_BLAS_MIN && n >= INFL__DK_BLAS_MIN) {
        double mone = -1.0, one = 1.0;
        dgemm_("N", "T", &m, &n, &k, &mone, a, &lda, b, &ldb, &one, c, &ldc);
        return;
    }
#endif
#if INFL__DK_X86
    if (infl__dk_have_avx512()) {
        infl__dk_gemm_avx512(m, n, k, a, lda, b, ldb, c, ldc);
        return;
    }
    if (infl__dk_have_avx2()) {
        infl__dk_gemm_avx2(m, n, k, a, lda, b, ldb, c, ldc);
        return;
    }
#endif
    infl__dk_gemm_c(m, n, k, a, lda, b, ldb, c, ldc);
}

void infl__dense_syrk_ln(int n, int k, const double *a, int lda, double *c, int ldc) {
    if (n <= 0 || k <= 0) return;
#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
    if (ldc > 0 && k >= INFL__DK_BLAS_MIN && n >= INFL__DK_BLAS_MIN) {
        double mone = -1.0, one = 1.0;
        dsyrk_("L", "N", &n, &k, &mone, a, &lda, &one, c, &ldc);
        return;
    }
#endif
#if INFL__DK_X86
    if (infl__dk_have_avx512()) {
        infl__dk_syrk_avx512(n, k, a, lda, c, ldc, 0, n);
        return;
    }
    if (infl__dk_have_avx2()) {
        infl__dk_syrk_avx2(n, k, a, lda, c, ldc, 0, n);
        return;
    }
#endif
    infl__dk_syrk_c(n, k, a, lda, c, ldc, 0, n);
}

int infl__dense_syrk_ln_cols(int n, int k, const double *a, int lda, double *c, int ldc, int jlo, int jhi) {
    if (jlo % INFL__DENSE_SYRK_CHUNK != 0 || jlo < 0 || jhi > n || jlo >= jhi) return 0;
    if (k <= 0) return 1;
#if INFL__DK_X86
    if (infl__dk_have_avx512()) {
        infl__dk_syrk_avx512(n, k, a, lda, c, ldc, jlo, jhi);
        return 1;
    }
    if (infl__dk_have_avx2()) {
        infl__dk_syrk_avx2(n, k, a, lda, c, ldc, jlo, jhi);
        return 1;
    }
#endif
    infl__dk_syrk_c(n, k, a, lda, c, ldc, jlo, jhi);
    return 1;
}

/* Panel Cholesky: a is m x n (lda), m >= n. Left-looking by blocks of 64
   columns (gemm from all earlier columns), inside a block by 4 columns. */
int infl__dense_potrf_panel(int m, int n, double *a, int lda) {
    return infl__dense_potrf_panel_hook(m, n, a, lda, NULL, NULL);
}

int infl__dense_potrf_panel_hook(int m, int n, double *a, int lda, infl__dense_gemm_fn block_gemm, void *user) {
    int J0, j0, fail;
#if INFL__DK_X86
    int avx2 = infl__dk_have_avx2();
#endif
    if (n <= 0) return -1;
#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
    if (n >= INFL__DK_BLAS_MIN) {
        int info = 0, mr = m - n;
        dpotrf_("L", &n, a, &lda, &info);
        if (info > 0) return info - 1;
        if (mr > 0) {
            double one = 1.0;
            dtrsm_("R", "L", "T", "N", &mr, &n, &one, a, &lda, a + n, &lda);
        }
        return -1;
    }
#endif
    for (J0 = 0; J0 < n; J0 += 64) {
        int JB = n - J0 < 64 ? n - J0 : 64;
        /* columns J0..J0+JB-1 (rows J0..m-1) -= earlier columns; the upper part of
           the diagonal block is scratch (never read) */
        if (block_gemm) block_gemm(user, m - J0, JB, J0, a + J0, lda, a + J0, lda, a + (size_t)J0 * lda + J0, lda);
        else infl__dense_gemm_nt(m - J0, JB, J0, a + J0, lda, a + J0, lda, a + (size_t)J0 * lda + J0, lda);
        for (j0 = J0; j0 < J0 + JB; j0 += 4) {
            int jb = J0 + JB - j0 < 4 ? J0 + JB - j0 : 4;
            if (j0 > J0)
                infl__dense_gemm_nt(m - j0, jb, j0 - J0, a + (size_t)J0 * lda + j0, lda, a + (size_t)J0 * lda + j0, lda,
                                    a + (size_t)j0 * lda + j0, lda);
#if INFL__DK_X86
            if (avx2) fail = infl__dk_panel_avx2(m, j0, jb, a, lda);
            else
#endif
                fail = infl__dk_panel_c(m, j0, jb, a, lda);
            if (fail >= 0) return fail;
        }
    }
    return -1;
}

void infl__dense_gemv_n(int m, int n, const double *a, int lda, const double *x, double *y) {
    int i, j;
    if (m <= 0 || n <= 0) return;
#if INFL__DK_X86
    if (infl__dk_have_avx2()) {
        infl__dk_gemv_n_avx2(m, n, a, lda, x, y);
        return;
    }
#endif
    for (j = 0; j < n; j++)
        for (i = 0; i < m; i++) y[i] += a[(size_t)j * lda + i] * x[j];
}

void infl__dense_gemv_t(int m, int n, const double *a, int lda, const double *x, double *y) {
    int i, j;
    if (m <= 0 || n <= 0) return;
#if INFL__DK_X86
    if (infl__dk_have_avx2()) {
        infl__dk_gemv_t_avx2(m, n, a, lda, x, y);
        return;
    }
#endif
    for (j = 0; j < n; j++) {
        double s = 0.0;
        for (i = 0; i < m; i++) s += a[(size_t)j * lda + i] * x[i];
        y[j] -= s;
    }
}

/* x := L^-1 x and x := L^-T x for the n x n lower triangle (lda): blocks of 4
   solved by scalar code, the rest by gemv */
void infl__dense_trsv_ln(int n, const double *l, int lda, double *x) {
    int j0, j, i;
    for (j0 = 0; j0 < n; j0 += 4) {
        int jb = n - j0 < 4 ? n - j0 : 4;
        double neg[4];
        for (j = j0; j < j0 + jb; j++) {
            const double *lj = l + (size_t)j * lda;
            double v = x[j] / lj[j];
            x[j] = v;
            for (i = j + 1; i < j0 + jb; i++) x[i] -= lj[i] * v;
        }
        if (j0 + jb < n) {
            for (j = 0; j < jb; j++) neg[j] = -x[j0 + j];
            infl__dense_gemv_n(n - j0 - jb, jb, l + (size_t)j0 * lda + j0 + jb, lda, neg, x + j0 + jb);
        }
    }
}

void infl__dense_trsv_lt(int n, const double *l, int lda, double *x) {
    int j0, j, i;
    for (j0 = ((n - 1) / 4) * 4; j0 >= 0; j0 -= 4) {
        int jb = n - j0 < 4 ? n - j0 : 4;
        if (j0 + jb < n) infl__dense_gemv_t(n - j0 - jb, jb, l + (size_t)j0 * lda + j0 + jb, lda, x + j0 + jb, x + j0);
        for (j = j0 + jb - 1; j >= j0; j--) {
            const double *lj = l + (size_t)j * lda;
            double v = x[j];
            for (i = j + 1; i < j0 + jb; i++) v -= lj[i] * x[i];
            x[j] = v / lj[j];
        }
    }
}

int infl__dense_potrf(int n, double *a, int lda) { return infl__dense_potrf_panel(n, n, a, lda); }

void infl__dense_trsm_rlt(int m, int n, const double *l, int lda, double *b, int ldb) {
    int j, k, i;
    for (j = 0; j < n; j++) {
        double *bj = b + (size_t)j * ldb;
        double inv;
        for (k = 0; k < j; k++) {
            const double *bk = b + (size_t)k * ldb;
            double ljk = l[(size_t)k * lda + j];
            for (i = 0; i < m; i++) bj[i] -= bk[i] * ljk;
        }
        inv = 1.0 / l[(size_t)j * lda + j];
        for (i = 0; i < m; i++) bj[i] *= inv;
    }
}

/* One instruction set's gemm / syrk, for the tests (0 portable C, 1 AVX2+FMA, 2 AVX-512);
   0 when this processor or build lacks it */
int infl__dense_gemm_nt_isa(int isa, int m, int n, int k, const double *a, int lda, const double *b, int ldb,
                            double *c, int ldc) {
    if (m <= 0 || n <= 0 || k <= 0) return isa >= 0 && isa <= 2;
    if (isa == 0) infl__dk_gemm_c(m, n, k, a, lda, b, ldb, c, ldc);
#if INFL__DK_X86
    else if (isa == 1 && infl__dk_have_avx2()) infl__dk_gemm_avx2(m, n, k, a, lda, b, ldb, c, ldc);
    else if (isa == 2 && infl__dk_have_avx512()) infl__dk_gemm_avx512(m, n, k, a, lda, b, ldb, c, ldc);
#endif
    else return 0;
    return 1;
}

int infl__dense_syrk_ln_isa(int isa, int n, int k, const double *a, int lda, double *c, int ldc) {
    if (n <= 0 || k <= 0) return isa >= 0 && isa <= 2;
    if (isa == 0) infl__dk_syrk_c(n, k, a, lda, c, ldc, 0, n);
#if INFL__DK_X86
    else if (isa == 1 && infl__dk_have_avx2()) infl__dk_syrk_avx2(n, k, a, lda, c, ldc, 0, n);
    else if (isa == 2 && infl__dk_have_avx512()) infl__dk_syrk_avx512(n, k, a, lda, c, ldc, 0, n);
#endif
    else return 0;
    return 1;
}
