/* geom — planar geometry: predicates, constrained Delaunay, refinement, polylines, SVG sheets (internal). */
#ifndef INFL_GEOM_PLANE_H
#define INFL_GEOM_PLANE_H
#include "../core/core.h"
#endif
