/* linalg — small dense matrices (internal). */
#ifndef INFL_SMALL_DENSE_H
#define INFL_SMALL_DENSE_H
#include "../core/core.h"
#endif
