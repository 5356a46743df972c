/* design — every file of the module (one translation unit per module). */
#include "design.h"
#include "design_topology.c"        /* halfedges, boundary loops, triangle frames */
#include "target_check.c"           /* target validation */
