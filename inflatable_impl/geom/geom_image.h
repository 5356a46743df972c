/* geom — raster images and PNG (internal). */
#ifndef INFL_GEOM_IMAGE_H
#define INFL_GEOM_IMAGE_H
#include "../core/core.h"

/* Checksums of the PNG/zlib formats (exposed for tests and other writers). */
uint32_t infl__png_crc32(uint32_t crc, const uint8_t *data, size_t n); /* start with crc = 0 */
uint32_t infl__png_adler32(uint32_t adler, const uint8_t *data, size_t n); /* start with adler = 1 */
/* zlib stream (RFC 1950) of data: compression 0 = stored, 1 = fixed Huffman (RFC 1951 §3.2.6). */
infl_status infl__zlib_compress(infl_ctx *ctx, const uint8_t *data, size_t n, int compression,
                                uint8_t **out, size_t *out_size);
/* Blend one pixel with coverage in [0, 1] (no bounds check). */
void infl__image_blend(infl_image *image, int32_t x, int32_t y, uint32_t rgba, double coverage);
#endif
