/* optim — every file of the module (one translation unit per module). */
#include "optim.h"
#include "lbfgsb_linesearch.c"
#include "lbfgsb_memory.c"
#include "lbfgsb_cauchy.c"
#include "lbfgsb_subspace.c"
#include "lbfgsb.c"
#include "newton.c"
