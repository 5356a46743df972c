/* geom — every file of the module (one translation unit per module). */
#include "geom.h"
#include "geom_mesh_files.c"   /* meshes, file formats, BVH */
#include "geom_plane_files.c"  /* planar meshing, polylines, SVG */
#include "geom_image_files.c"  /* raster images, PNG */
