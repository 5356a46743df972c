/* design — internal interface other modules may use. */
#ifndef INFL_DESIGN_H
#define INFL_DESIGN_H
#include "../core/core.h"
#endif
