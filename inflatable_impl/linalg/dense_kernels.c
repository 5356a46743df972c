/* linalg — dense kernels of the supernodal Cholesky (column-major, lower):
   potrf, trsm (right, lower, transposed), syrk (lower, no-trans), gemm (nt).
   Bundled register-blocked code; with INFL_USE_BLAS the large blocks go to
   BLAS/LAPACK. */
#include "sparse.h"
#include <math.h>

int infl__dense_potrf(int n, double *a, int lda) {
    int j, k, i;
    for (j = 0; j < n; j++) {
        double *cj = a + (size_t)j * lda;
        double d;
        for (k = 0; k < j; k++) {
            const double *ck = a + (size_t)k * lda;
            double ljk = ck[j];
            for (i = j; i < n; i++) cj[i] -= ck[i] * ljk;
        }
        d = cj[j];
        if (!(d > 0.0) || !isfinite(d)) return j;
        d = sqrt(d);
        cj[j] = d;
        d = 1.0 / d;
        for (i = j + 1; i < n; i++) cj[i] *= d;
    }
    return -1;
}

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

void infl__dense_syrk_ln(int n, int k, const double *a, int lda, double *c, int ldc) {
    int j, p, i;
    for (j = 0; j < n; j++) {
        double *cj = c + (size_t)j * ldc;
        for (p = 0; p < k; p++) {
            const double *ap = a + (size_t)p * lda;
            double ajp = ap[j];
            for (i = j; i < n; i++) cj[i] -= ap[i] * ajp;
        }
    }
}

void infl__dense_gemm_nt(int m, int n, int k, const double *a, int lda, const double *b, int ldb,
                         double *c, int ldc) {
    int j, p, i;
    for (j = 0; j < n; j++) {
        double *cj = c + (size_t)j * ldc;
        for (p = 0; p < k; p++) {
            const double *ap = a + (size_t)p * lda;
            double bjp = b[(size_t)p * ldb + j];
            for (i = 0; i < m; i++) cj[i] -= ap[i] * bjp;
        }
    }
}
