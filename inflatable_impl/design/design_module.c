/* design — every file of the module (one translation unit per module). */
#include "design.h"
#include "design_topology.c"        /* halfedges, boundary loops, triangle frames */
#include "target_check.c"           /* target validation */
#include "curvature.c"               /* shape operator, principal curvatures */
#include "lscm.c"                    /* least-squares conformal map */
#include "flatten_local_global.c"    /* hull projection, frames, local-global flattening */
#include "flatten_overlap.c"         /* flips and boundary crossings of a flattening */
#include "flatten_repair.c"          /* injective repair of an overlapping flattening */
#include "connection.c"             /* angular coordinates, transport, inverse iteration */
#include "line_field.c"             /* smoothest line fields */
#include "stripes.c"                /* stripe patterns, texture coordinates */
#include "coarsened_terms.c"          /* coarsened design: Jacobian terms, bending integral (lead) */
#include "coarsened_objective.c"      /* coarsened design: objective and gradient (lead) */
#include "coarsened_design.c"         /* coarsened design: driver (lead) */
#include "dehom_extract.c"             /* dehomogenization: curves from stripes and cells (lead) */
#include "fit_targets.c"               /* fit points: closest target point, outline to the target rim (lead) */
#include "shape_opt.c"                 /* full-scale shape optimization (lead) */
#include "curve_follow.c"              /* the curves after the shape optimization (lead) */
#include "flow_fit.c"                  /* design flow: rigid alignment to the target, shape error (lead) */
#include "flow_remesh_check.c"         /* design flow stage (vi): re-simulation check (lead) */
#include "flow_shape_opt.c"            /* design flow stage (iv): shape optimization (lead) */
#include "design_flow.c"               /* the design flow (lead) */
#include "demo_target.c"               /* the built-in demo target (lead) */
#include "design_preview.c"            /* preview.png of a design (lead) */
