/* linalg — small dense matrices (2x2, 3x3): SVD, symmetric eigen, inverses. */
#include "small_dense.h"
