/* fab — every file of the module (one translation unit per module). */
#include "fab.h"
#include "fab_geom.c"    /* polyline helpers */
#include "fab_grid.c"    /* segment grid for proximity queries */
#include "fab_prepare.c" /* load, inlet gap, prune, merge, teardrops */
#include "fab_place.c"   /* rotation search and placement on the bed */
#include "fab_order.c"   /* greedy + 2-opt + Or-opt welding order */
#include "fab_plan.c"    /* infl_toolpath_plan: the stages above */
#include "fab_gcode.c"   /* G-code dialects */
#include "fab_frame.c"   /* frame program: bounding box traced with the laser off */
#include "fab_svg.c"     /* SVG sheet writer */
#include "fab_dxf.c"     /* DXF writer */
#include "fab_preview.c" /* PNG preview */
