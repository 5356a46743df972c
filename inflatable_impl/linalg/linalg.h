/* linalg — internal interface other modules may use. */
#ifndef INFL_LINALG_H
#define INFL_LINALG_H
#include "../core/core.h"
#endif
