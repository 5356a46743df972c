/* homog — every file of the module (one translation unit per module). */
#include "homog.h"
#include "homog_membrane.c"
#include "homog_bend.c"
#include "homog_cell.c"
#include "homog_symmetry.c"
#include "homog_solve.c"
#include "homog_stiffness.c"
#include "homog_api.c"
