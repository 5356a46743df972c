/* geom — planar part: list of files */
#include "predicates.c"
#include "cdt_core.c"
#include "cdt_build.c"
#include "cdt_extract.c"
#include "refine.c"
#include "polyline.c"
#include "periodic.c"
