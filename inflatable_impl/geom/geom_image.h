/* geom — raster images and PNG (internal). */
#ifndef INFL_GEOM_IMAGE_H
#define INFL_GEOM_IMAGE_H
#include "../core/core.h"
#endif
