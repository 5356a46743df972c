/* linalg — every file of the module (one translation unit per module). */
#include "linalg.h"
#include "small_dense.c"   /* 2x2/3x3 dense: SVD, eigen, inverses */
#include "sparse_files.c" /* sparse matrices, orderings, Cholesky */
