/* geom — public part. Included by inflatable.h; do not include directly. */
#include "geom_mesh_public.h"   /* meshes, file formats, closest points */
#include "geom_plane_public.h"  /* polylines, sheet curves, 2D meshing */
#include "geom_image_public.h"  /* raster images, PNG */
