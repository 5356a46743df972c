/* db — internal interface other modules may use. */
#ifndef INFL_DB_H
#define INFL_DB_H
#include "../core/core.h"
#endif
