/* The whole implementation as one translation unit: inflatable.h includes this
   file when INFLATABLE_IMPLEMENTATION is defined. The Makefile instead compiles
   each <module>/<module>_module.c separately (same code, faster rebuilds). */
#if !defined(_POSIX_C_SOURCE) && !defined(_GNU_SOURCE)
#define _POSIX_C_SOURCE 200809L
#endif
#include "../inflatable.h"
#include "core/core_module.c"
#include "linalg/linalg_module.c"
#include "optim/optim_module.c"
#include "geom/geom_module.c"
#include "sim/sim_module.c"
#include "homog/homog_module.c"
#include "patterns/patterns_module.c"
#include "db/db_module.c"
#include "design/design_module.c"
#include "fab/fab_module.c"
