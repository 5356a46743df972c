/* geom — image part: list of files */
#include "image_raster.c"  /* RGBA images, anti-aliased lines, triangles, rectangles */
#include "image_deflate.c" /* CRC32, Adler32, zlib stored / fixed-Huffman deflate */
#include "image_png.c"     /* PNG encoder */
