/* linalg — sparse part: internal interface (orderings, symbolic analysis, dense
   kernels) used by the Cholesky files and by the tests. */
#ifndef INFL_LINALG_SPARSE_H
#define INFL_LINALG_SPARSE_H
#include "../core/core.h"

/* Symmetric adjacency graph without self-loops, CSR-like (xadj has n+1 entries). */
typedef struct infl__graph {
    int32_t n;
    int64_t *xadj;
    int32_t *adj;
} infl__graph;
void infl__graph_free(infl_ctx *ctx, infl__graph *g);
/* Graph of A + A^T minus the diagonal (A lower symmetric or general square). */
infl_status infl__graph_from_sparse(infl_ctx *ctx, const infl_sparse *a, infl__graph *g);

/* Fill-reducing orderings: perm[k] = vertex eliminated k-th. */
infl_status infl__order_amd(infl_ctx *ctx, const infl__graph *g, int32_t *perm);
/* AMD with vertex weights (NULL: 1) and constrained vertices halo[v] != 0 that
   are never eliminated (they are ordered later by the caller) and left out of
   perm; *count receives the number of ordered vertices. */
infl_status infl__order_amd_ex(infl_ctx *ctx, const infl__graph *g, const int32_t *weight, const char *halo,
                               int32_t *perm, int32_t *count);
infl_status infl__order_nd(infl_ctx *ctx, const infl__graph *g, int32_t *perm);
/* The same, freeing g (infl__graph_free) as soon as it is not needed. */
infl_status infl__order_nd_consume(infl_ctx *ctx, infl__graph *g, int32_t *perm);

/* Symbolic kernels on the permuted pattern C = P A P^T, given as the upper
   pattern by columns (column k holds rows i < k; cptr/crow). */
void infl__chol_etree(int32_t n, const int64_t *cptr, const int32_t *crow, int32_t *parent,
                      int32_t *ancestor_work);
/* post[k] = k-th node of a depth-first postorder of the forest (children in
   increasing order). work: 3n ints. */
void infl__chol_postorder(int32_t n, const int32_t *parent, int32_t *post, int32_t *work);
/* Column counts of L (diagonal included) for a postordered etree (parent[j] > j),
   Gilbert–Ng–Peyton via the skeleton and least common ancestors. Needs the
   lower pattern by columns (column j holds rows i > j; lptr/lrow). work: 5n+1 ints. */
void infl__chol_colcounts(int32_t n, const int64_t *lptr, const int32_t *lrow, const int32_t *parent,
                          int32_t *count, int32_t *work);

/* Dense kernels (column-major). All "lower": only i >= j of the square parts. */
/* Cholesky of the n x n lower block a (lda); returns -1 or the failing column. */
int infl__dense_potrf(int n, double *a, int lda);
/* Panel Cholesky of an m x n panel [L11; L21] (m >= n): L11 := chol(L11),
   L21 := L21 L11^-T; the strict upper part of L11 is scratch. Returns -1 or the
   failing column. */
int infl__dense_potrf_panel(int m, int n, double *a, int lda);
/* The same with the 64-column block updates (c -= a b^T, c m x n) done by block_gemm
   (NULL: infl__dense_gemm_nt); a block_gemm that splits the rows at multiples of 8 and
   calls infl__dense_gemm_nt on the parts gives the same result bit for bit. */
typedef void (*infl__dense_gemm_fn)(void *user, int m, int n, int k, const double *a, int lda, const double *b,
                                    int ldb, double *c, int ldc);
int infl__dense_potrf_panel_hook(int m, int n, double *a, int lda, infl__dense_gemm_fn block_gemm, void *user);
/* b (m x n, ldb) := b * L^-T with L = lower n x n (lda). */
void infl__dense_trsm_rlt(int m, int n, const double *l, int lda, double *b, int ldb);
/* c (n x n lower, ldc) -= a a^T, a n x k (lda); ldc = 0: c is packed by columns
   (column j holds rows j..n-1 and starts at j (2n - j - 1) / 2). */
void infl__dense_syrk_ln(int n, int k, const double *a, int lda, double *c, int ldc);
/* Only columns [jlo, jhi) of that update, with the bundled kernels; jlo a multiple of
   INFL__DENSE_SYRK_CHUNK (then the same result bit for bit as the whole call's columns,
   without BLAS). Returns 0 (nothing done) when jlo is not such a multiple. */
#define INFL__DENSE_SYRK_CHUNK 192
/* chol_parallel.c: rows per panel task (a multiple of 8); fronts' steps below this many
   flops stay in one call */
#define INFL__CHOLPAR_ROWS 256
#define INFL__CHOLPAR_MIN_FLOPS 2.0e6
int infl__dense_syrk_ln_cols(int n, int k, const double *a, int lda, double *c, int ldc, int jlo, int jhi);
/* y (m) += A x and y (n) -= A^T x, A m x n (lda) */
void infl__dense_gemv_n(int m, int n, const double *a, int lda, const double *x, double *y);
void infl__dense_gemv_t(int m, int n, const double *a, int lda, const double *x, double *y);
/* x := L^-1 x, x := L^-T x (n x n lower, lda) */
void infl__dense_trsv_ln(int n, const double *l, int lda, double *x);
void infl__dense_trsv_lt(int n, const double *l, int lda, double *x);
/* c (m x n, ldc) -= a b^T, a m x k (lda), b n x k (ldb). */
void infl__dense_gemm_nt(int m, int n, int k, const double *a, int lda, const double *b, int ldb,
                         double *c, int ldc);
/* The same gemm and syrk by one instruction set's kernels, for the tests: isa 0 portable
   C, 1 AVX2+FMA, 2 AVX-512 (8x8 tiles); return 0 when this processor or build lacks it.
   The vector paths give the same results bit for bit. */
int infl__dense_gemm_nt_isa(int isa, int m, int n, int k, const double *a, int lda, const double *b, int ldb,
                            double *c, int ldc);
int infl__dense_syrk_ln_isa(int isa, int n, int k, const double *a, int lda, double *c, int ldc);

/* Assembly map of A's entries into the factor's storage (analysis; wide = 1:
   64-bit positions even when 32 bits would do, for the tests). */
infl_status infl__chol_build_amap(infl_ctx *ctx, infl_cholesky *c, const infl_sparse *a, int wide);

/* Update matrices are packed lower triangles: size and start of column j. */
#define INFL__CHOL_PACKED(nu) ((size_t)(nu) * ((size_t)(nu) + 1) / 2)
#define INFL__CHOL_PCOL(nu, j) ((size_t)(j) * (size_t)(2 * (nu) - (j) - 1) / 2)

/* The analysis and factor (opaque in the public header). Columns are in the
   elimination order (fill-reducing ordering composed with the etree postorder);
   supernode s holds columns super_first[s] .. super_first[s+1]-1 and rows
   rows[super_rowptr[s] .. super_rowptr[s+1]) (its own columns first, all sorted);
   its values are a column-major nrows x ncols block at values + super_valptr[s]. */
struct infl_cholesky {
    int32_t n;
    int64_t nnz_a;          /* col_ptr[n] of the analysed matrix */
    int32_t a_symmetric;
    int32_t *perm, *pinv;   /* perm[k] = column of A eliminated k-th */
    int32_t *parent;        /* etree of the permuted matrix (parent[k] > k or -1) */
    int32_t *colcount;      /* nnz of column k of L, diagonal included */
    int32_t nsuper;
    int32_t *super_first;   /* nsuper + 1 */
    int32_t *super_of_col;  /* n */
    int32_t *super_parent;  /* nsuper */
    int32_t *child_ptr, *child_list; /* children of each supernode, increasing */
    int64_t *super_rowptr;  /* nsuper + 1 */
    int32_t *rows;
    int64_t *super_valptr;  /* nsuper + 1 */
    double *values;
    /* A entry -> position in values, -1 when unused (upper entry); 32-bit when
       the factor has fewer than 2^31 entries (amap32), else 64-bit (amap) */
    int32_t *amap32;
    int64_t *amap;
    int64_t *diag_pos;      /* position of L(k,k) in values */
    /* A's stored lower entries grouped by the supernode they land in: aent[aent_ptr[s] ..)
       (indices into A's values), so that each front zeroes and fills its own block when it
       starts; NULL (then one pass over all of values) when A has 2^31 entries or more */
    int64_t *aent_ptr;
    int32_t *aent;
    int32_t max_nu;         /* largest update (nrows - ncols) */
    /* parallel plan: task_of[s] = subtree index or -1 for the serial top */
    int32_t ntasks;
    int32_t *task_of;
    int32_t *task_root;     /* ntasks, sorted by decreasing work */
    int64_t *stack_size;    /* ntasks + 1 (last: the top part) */
    int64_t *uoffset;       /* per supernode: offset of its update matrix in its stack */
    int64_t *utemp;         /* per supernode: where the update is computed before moving down */
    char *eager;            /* per supernode: U allocated before its subtree, children add to it at once (chol_plan.c) */
    int32_t *begin_ptr, *begin_list; /* eager supernodes zeroed just before supernode s: begin_list[begin_ptr[s] ..) */
    int32_t *order;         /* processing order: tasks' subtrees, then the top */
    int32_t *order_start;   /* ntasks + 2 offsets into order */
    /* the solves' split (chol_solve_plan.c; 0 tasks: serial): subtree k is the supernodes
       solve_lo[k] .. solve_root[k]; the top part's supernodes (increasing) and columns;
       solve_slot[j] = index of column j among the top's columns, -1 in a subtree */
    int32_t solve_ntasks, solve_ntop, solve_top_cols;
    int32_t *solve_lo, *solve_root, *solve_top, *solve_top_col, *solve_slot;
    /* the factorization's update stacks (ntasks + 1) and per-worker index rows, kept
       between factorizations: fresh large allocations cost their page faults every time */
    double **work_stacks;
    int32_t **work_relpos, **work_loc;
    int work_workers;
    int num_threads;
    int factored;
    double shift;
    infl_cholesky_stats stats;
};
#endif
