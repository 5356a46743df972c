/* geom — meshes, adjacency, file formats, BVH closest points (internal). */
#ifndef INFL_GEOM_MESH_H
#define INFL_GEOM_MESH_H
#include "../core/core.h"
#endif
