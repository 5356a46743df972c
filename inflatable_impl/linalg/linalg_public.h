/* linalg — public part: sparse matrices and the supernodal Cholesky.
   Included by inflatable.h; do not include directly. */

/* Compressed sparse column matrix. With symmetric = 1 only the lower triangle
   (row >= col) is stored and the matrix means its symmetric completion.
   Row indices are sorted within each column, no duplicates. */
typedef struct infl_sparse {
    int32_t num_rows, num_cols;
    int64_t *col_ptr;    /* num_cols + 1 */
    int32_t *row_index;  /* col_ptr[num_cols] */
    double *values;      /* col_ptr[num_cols] */
    int32_t symmetric;
} infl_sparse;

/* Triplet assembly; duplicates are summed. With symmetric = 1, an entry (i, j)
   with i < j is stored as (j, i). */
infl_status infl_sparse_from_triplets(infl_ctx *ctx, int32_t num_rows, int32_t num_cols,
                                      int64_t count, const int32_t *rows, const int32_t *cols,
                                      const double *values, int symmetric, infl_sparse *out);
/* Pattern only (values zero) plus, for each triplet k, the index slot[k] into
   out->values where its value goes: re-assembly of new values into the fixed
   pattern is values[slot[k]] += v_k (see infl_sparse_assemble). */
infl_status infl_sparse_pattern_from_triplets(infl_ctx *ctx, int32_t num_rows, int32_t num_cols,
                                              int64_t count, const int32_t *rows,
                                              const int32_t *cols, int symmetric,
                                              infl_sparse *out, int64_t *slot);
/* Zero the values of a, then add triplet values through the slot map. */
void infl_sparse_assemble(infl_sparse *a, int64_t count, const int64_t *slot, const double *values);
void infl_sparse_free(infl_ctx *ctx, infl_sparse *a);
/* y = A x (symmetric matrices multiply by their full completion). */
void infl_sparse_matvec(const infl_sparse *a, const double *x, double *y);

/* Sparse Cholesky factorization A + shift I = L L^T of a symmetric positive
   definite matrix: analysis (ordering, symbolic) once, numeric factorization
   repeatedly with new values in the same pattern. */
typedef enum infl_ordering {
    INFL_ORDER_AUTO = 0,   /* fewer predicted flops of AMD and nested dissection */
    INFL_ORDER_AMD,
    INFL_ORDER_NESTED_DISSECTION,
    INFL_ORDER_NATURAL,
    INFL_ORDER_GIVEN       /* opts.permutation */
} infl_ordering;

typedef struct infl_cholesky_opts {
    int ordering;                  /* infl_ordering, default AUTO */
    const int32_t *permutation;    /* INFL_ORDER_GIVEN: perm[k] = row of A eliminated k-th */
    int num_threads;               /* 0: the context's thread count */
} infl_cholesky_opts;
void infl_cholesky_defaults(infl_cholesky_opts *opts);

typedef struct infl_cholesky infl_cholesky; /* opaque */

typedef struct infl_cholesky_stats {
    int32_t n;
    int64_t nnz_a;          /* stored (lower) entries of A */
    int64_t nnz_l;          /* entries of L incl. the diagonal */
    int32_t supernodes;
    double flops;           /* predicted flops of the numeric factorization */
    int ordering_used;      /* infl_ordering */
    double order_seconds, symbolic_seconds, factor_seconds;
    int32_t failed_column;  /* -1, or the column of A whose pivot was not positive */
} infl_cholesky_stats;

infl_status infl_cholesky_analyze(infl_ctx *ctx, const infl_sparse *a,
                                  const infl_cholesky_opts *opts /* NULL: defaults */,
                                  infl_cholesky **out);
/* Numeric factorization of A + shift I; A has the pattern given to analyze.
   INFL_ERR_NOT_POSITIVE_DEFINITE names the column in the context message and stats. */
infl_status infl_cholesky_factor(infl_ctx *ctx, infl_cholesky *chol, const infl_sparse *a, double shift);
/* Solve (A + shift I) X = B for nrhs right-hand sides, column-major n x nrhs; x may equal b. */
infl_status infl_cholesky_solve(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs,
                                const double *b, double *x);
void infl_cholesky_get_stats(const infl_cholesky *chol, infl_cholesky_stats *stats);
void infl_cholesky_free(infl_ctx *ctx, infl_cholesky *chol);
