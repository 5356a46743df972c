/* geom — internal interface other modules may use. */
#ifndef INFL_GEOM_H
#define INFL_GEOM_H
#include "../core/core.h"
#include "geom_mesh.h"   /* meshes, adjacency, file formats, BVH */
#include "geom_plane.h"  /* predicates, CDT, refinement, polylines, SVG sheets */
#include "geom_image.h"  /* raster images, PNG */
#endif
