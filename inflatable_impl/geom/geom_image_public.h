/* geom — public part: raster images and PNG files (previews, plots).
   Included by inflatable.h; do not include directly. */

/* Byte sink for writers (stb_image_write style): called with consecutive pieces of
   the output; return 0 to continue, non-zero to stop (the writer then fails with
   INFL_ERR_IO). */
#ifndef INFL_WRITE_FN_DEFINED
#define INFL_WRITE_FN_DEFINED
typedef int (*infl_write_fn)(void *user, const void *data, size_t size);
#endif

/* An RGBA raster: 8 bits per channel, rows top to bottom, 4*width bytes per row,
   non-premultiplied alpha. Pixel (i, j) covers [i, i+1) x [j, j+1); its centre is
   (i + 0.5, j + 0.5). Colours are 0xRRGGBBAA. */
typedef struct infl_image {
    int32_t width, height;
    uint8_t *pixels;
} infl_image;

/* Largest width or height accepted (larger requests are INFL_ERR_INVALID_ARGUMENT). */
#define INFL_IMAGE_MAX_SIDE 16384

/* New image filled with background (0xRRGGBBAA). */
infl_status infl_image_create(infl_ctx *ctx, int32_t width, int32_t height, uint32_t background, infl_image *out);
void infl_image_free(infl_ctx *ctx, infl_image *image);
void infl_image_fill(infl_image *image, uint32_t rgba);

/* Anti-aliased drawing, "over" compositing, coordinates in pixels (fractional allowed).
   Lines are capsules (round caps) of the given full width (>= 0; thinner than one pixel
   is drawn as a one-pixel line with proportionally lower coverage). */
void infl_image_draw_line(infl_image *image, double x0, double y0, double x1, double y1, double width, uint32_t rgba);
/* xy: n points (2n doubles); closed joins the last point to the first. */
void infl_image_draw_polyline(infl_image *image, const double *xy, int32_t n, int closed, double width, uint32_t rgba);
/* xy: the three corners (6 doubles), either orientation. */
void infl_image_fill_triangle(infl_image *image, const double *xy, uint32_t rgba);
/* Axis-aligned rectangle [x0, x1) x [y0, y1) with anti-aliased (fractional) borders. */
void infl_image_fill_rect(infl_image *image, double x0, double y0, double x1, double y1, uint32_t rgba);

/* PNG (8-bit RGBA, zlib stream of our own: compression 0 = stored blocks,
   1 = fixed-Huffman deflate with LZ77 matching). */
infl_status infl_image_write_png(infl_ctx *ctx, const char *path, const infl_image *image);
infl_status infl_image_write_png_to(infl_ctx *ctx, const infl_image *image, int compression,
                                    infl_write_fn write, void *user);
/* Encode into memory; *data is allocated with the context's allocator (infl_free). */
infl_status infl_image_encode_png(infl_ctx *ctx, const infl_image *image, int compression,
                                  uint8_t **data, size_t *size);
