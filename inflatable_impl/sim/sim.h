/* sim — internal interface other modules may use. */
#ifndef INFL_SIM_H
#define INFL_SIM_H
#include "../core/core.h"
#endif
