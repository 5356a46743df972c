/* fab — internal interface other modules may use. */
#ifndef INFL_FAB_H
#define INFL_FAB_H
#include "../core/core.h"
#endif
