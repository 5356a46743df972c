/* geom — public part: raster images and PNG files (previews, plots).
   Included by inflatable.h; do not include directly. */
