/* optim — internal interface other modules may use. */
#ifndef INFL_OPTIM_H
#define INFL_OPTIM_H
#include "../core/core.h"
#include <math.h>
#include <string.h>
#endif
