/* patterns — every file of the module (one translation unit per module). */
#include "patterns.h"
#include "pattern_families.c"
#include "pattern_voronoi.c"
#include "pattern_cell.c"
