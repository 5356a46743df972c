/* linalg — sparse part: list of files */
#include "sparse.h"
#include "sparse_matrix.c"  /* CSC, triplets, fixed-pattern assembly, mat-vec, graph */
#include "sparse_mtx.c"     /* Matrix Market read/write */
#include "order_amd.c"      /* approximate minimum degree */
#include "order_nd.c"       /* nested dissection */
#include "chol_symbolic.c"  /* etree, postorder, column counts */
#include "chol_plan.c"      /* thread tasks, processing order, update-stack layout */
#include "chol_solve_plan.c" /* the solves' subtree split */
#include "chol_analyze.c"   /* ordering choice, supernodes, structure, plan */
#include "dense_kernels.c"  /* potrf / trsm / syrk / gemm */
#include "chol_parallel.c"  /* a large front's panel and update split over the threads */
#include "chol_numeric.c"   /* multifrontal supernodal factorization */
#include "chol_solve.c"     /* solves, partial solves, Schur complement */
