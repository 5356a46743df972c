/* optim — every file of the module (one translation unit per module). */
#include "optim.h"
#include "lbfgsb.c"
#include "newton.c"
