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
    /* relaxed supernode amalgamation (CHOLMOD's rule): merge a child into its
       parent when the merged supernode has <= nrelax[0] columns, or no new zeros,
       or <= nrelax[1] columns and a zero fraction < zrelax[0], or <= nrelax[2]
       and < zrelax[1], or a zero fraction < zrelax[2] */
    int32_t nrelax[3];
    double zrelax[3];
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
    int32_t failed_step;    /* -1, or the elimination step (column of the permuted matrix) */
    int64_t nnz_l_stored;   /* entries stored in the supernodes (with amalgamation zeros) */
    int32_t num_threads;    /* threads the factorization may use */
    int64_t update_stack_entries; /* doubles of the update-matrix stacks the factorization allocates */
} infl_cholesky_stats;

infl_status infl_cholesky_analyze(infl_ctx *ctx, const infl_sparse *a,
                                  const infl_cholesky_opts *opts /* NULL: defaults */,
                                  infl_cholesky **out);
/* Matrix Market coordinate files: real, integer or pattern (values 1);
   general or symmetric (stored as the lower triangle). Errors name the line. */
infl_status infl_sparse_read_mtx(infl_ctx *ctx, const char *path, infl_sparse *out);
/* The same from memory (size bytes, need not be NUL-terminated); name is used in messages. */
infl_status infl_sparse_read_mtx_memory(infl_ctx *ctx, const void *data, size_t size, const char *name,
                                        infl_sparse *out);
infl_status infl_sparse_write_mtx(infl_ctx *ctx, const char *path, const infl_sparse *a);

/* Analysis of a symmetric matrix: a->symmetric = 1 (lower triangle stored) or a
   general square matrix whose lower triangle (row >= col) is used. */
/* Numeric factorization of A + shift I; A has the pattern given to analyze.
   INFL_ERR_NOT_POSITIVE_DEFINITE names the column in the context message and stats. */
infl_status infl_cholesky_factor(infl_ctx *ctx, infl_cholesky *chol, const infl_sparse *a, double shift);
/* Solve (A + shift I) X = B for nrhs right-hand sides, column-major n x nrhs; x may equal b. */
infl_status infl_cholesky_solve(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs,
                                const double *b, double *x);
void infl_cholesky_get_stats(const infl_cholesky *chol, infl_cholesky_stats *stats);
void infl_cholesky_free(infl_ctx *ctx, infl_cholesky *chol);
/* Partial solves with the factor A + shift I = P^T L L^T P:
   solve_L: Y = L^-1 P B;  solve_Lt: X = P^T L^-T Y  (solve = solve_Lt o solve_L).
   n x nrhs column-major; the output may equal the input. */
infl_status infl_cholesky_solve_L(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs,
                                  const double *b, double *y);
infl_status infl_cholesky_solve_Lt(infl_ctx *ctx, const infl_cholesky *chol, int32_t nrhs,
                                   const double *y, double *x);
/* Schur complement S = A_bb - A_ub^T (A_uu + shift I)^-1 A_ub for k dense
   columns: chol factors A_uu (n x n); a_ub is n x k, a_bb and s are k x k,
   column-major. Computed as A_bb - W^T W with W = L^-1 P A_ub, so S is exactly
   symmetric. s may not alias a_ub. */
infl_status infl_cholesky_schur(infl_ctx *ctx, const infl_cholesky *chol, int32_t k,
                                const double *a_ub, const double *a_bb, double *s);
