/* linalg — internal interface other modules may use. */
#ifndef INFL_LINALG_H
#define INFL_LINALG_H
#include "../core/core.h"
#include "small_dense.h"
#include "sparse.h"
#endif
