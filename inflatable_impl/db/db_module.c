/* db — every file of the module (one translation unit per module). */
#include "db.h"
#include "db_file.c"
#include "db_spline.c"
#include "db_hull.c"
#include "db_model.c"
#include "db_sample_grid.c"
