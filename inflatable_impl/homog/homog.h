/* homog — internal interface other modules may use. */
#ifndef INFL_HOMOG_H
#define INFL_HOMOG_H
#include "../core/core.h"
#endif
