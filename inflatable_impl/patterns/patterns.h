/* patterns — internal interface other modules may use. */
#ifndef INFL_PATTERNS_H
#define INFL_PATTERNS_H
#include "../core/core.h"
#endif
