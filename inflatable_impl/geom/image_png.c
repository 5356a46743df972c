/* geom — PNG encoder (PNG specification, 2nd ed., W3C/ISO 15948): signature, IHDR
   (8-bit RGBA, colour type 6, no interlace), one IDAT holding the zlib stream of the
   filtered rows, IEND. Each row's filter (None, Sub, Up, Paeth) is the one with the
   least sum of absolute signed residuals (the spec's suggested heuristic, §12.8). */
#include "geom_image.h"
#include <string.h>

static uint8_t infl__png_paeth(uint8_t a, uint8_t b, uint8_t c) {
    int p = (int)a + (int)b - (int)c, pa = p > a ? p - a : a - p, pb = p > b ? p - b : b - p, pc = p > c ? p - c : c - p;
    if (pa <= pb && pa <= pc) return a;
    return pb <= pc ? b : c;
}

/* filtered rows: (1 + 4w) bytes per row, filter byte first */
static uint8_t *infl__png_filter(infl_ctx *ctx, const infl_image *img, size_t *size) {
    size_t stride = 4u * (size_t)img->width, row_len = stride + 1, y, x;
    uint8_t *out = (uint8_t *)infl__alloc(ctx, row_len * (size_t)img->height), *trial;
    if (!out) return NULL;
    trial = (uint8_t *)infl__alloc(ctx, 4 * stride);
    if (!trial) {
        infl__free(ctx, out);
        return NULL;
    }
    for (y = 0; y < (size_t)img->height; y++) {
        const uint8_t *cur = img->pixels + y * stride, *up = y ? cur - stride : NULL;
        unsigned long best_cost = 0;
        int f, best = 0;
        for (f = 0; f < 4; f++) {
            uint8_t *t = trial + (size_t)f * stride;
            unsigned long cost = 0;
            for (x = 0; x < stride; x++) {
                uint8_t a = x >= 4 ? cur[x - 4] : 0, b = up ? up[x] : 0, c = (up && x >= 4) ? up[x - 4] : 0, pred;
                pred = f == 0 ? 0 : f == 1 ? a : f == 2 ? b : infl__png_paeth(a, b, c);
                t[x] = (uint8_t)(cur[x] - pred);
                cost += t[x] < 128 ? t[x] : 256u - t[x];
            }
            if (f == 0 || cost < best_cost) {
                best_cost = cost;
                best = f;
            }
        }
        out[y * row_len] = (uint8_t)(best == 3 ? 4 : best); /* PNG filter types: 0 None, 1 Sub, 2 Up, 4 Paeth */
        memcpy(out + y * row_len + 1, trial + (size_t)best * stride, stride);
    }
    infl__free(ctx, trial);
    *size = row_len * (size_t)img->height;
    return out;
}

static void infl__png_u32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void infl__png_chunk(infl__buf *b, const char *type, const uint8_t *data, size_t n) {
    uint8_t head[8], crc_bytes[4];
    uint32_t crc;
    infl__png_u32(head, (uint32_t)n);
    memcpy(head + 4, type, 4);
    infl__buf_append(b, (const char *)head, 8);
    if (n) infl__buf_append(b, (const char *)data, n);
    crc = infl__png_crc32(0u, head + 4, 4);
    crc = infl__png_crc32(crc, data, n);
    infl__png_u32(crc_bytes, crc);
    infl__buf_append(b, (const char *)crc_bytes, 4);
}

infl_status infl_image_encode_png(infl_ctx *ctx, const infl_image *image, int compression, uint8_t **data, size_t *size) {
    static const uint8_t signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    uint8_t ihdr[13], *filtered, *z = NULL;
    size_t filtered_size = 0, z_size = 0;
    infl__buf b;
    infl_status st;
    if (!data || !size) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "png: output is NULL");
    *data = NULL;
    *size = 0;
    if (!image || !image->pixels || image->width < 1 || image->height < 1 || image->width > INFL_IMAGE_MAX_SIDE ||
        image->height > INFL_IMAGE_MAX_SIDE)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "png: empty or oversized image");
    filtered = infl__png_filter(ctx, image, &filtered_size);
    if (!filtered) return infl__no_memory(ctx, "png rows");
    st = infl__zlib_compress(ctx, filtered, filtered_size, compression, &z, &z_size);
    infl__free(ctx, filtered);
    if (st != INFL_OK) return st;
    infl__png_u32(ihdr, (uint32_t)image->width);
    infl__png_u32(ihdr + 4, (uint32_t)image->height);
    ihdr[8] = 8;  /* bit depth */
    ihdr[9] = 6;  /* colour type: RGBA */
    ihdr[10] = 0; /* deflate */
    ihdr[11] = 0; /* adaptive filtering */
    ihdr[12] = 0; /* no interlace */
    infl__buf_init(&b, ctx);
    infl__buf_append(&b, (const char *)signature, 8);
    infl__png_chunk(&b, "IHDR", ihdr, 13);
    infl__png_chunk(&b, "IDAT", z, z_size);
    infl__png_chunk(&b, "IEND", NULL, 0);
    infl__free(ctx, z);
    if (b.failed) {
        infl__buf_free(&b);
        return infl__no_memory(ctx, "png file");
    }
    *data = (uint8_t *)b.data;
    *size = b.len;
    return INFL_OK;
}

infl_status infl_image_write_png_to(infl_ctx *ctx, const infl_image *image, int compression, infl_write_fn write,
                                    void *user) {
    uint8_t *png = NULL;
    size_t n = 0;
    infl_status st;
    if (!write) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "png: write callback is NULL");
    st = infl_image_encode_png(ctx, image, compression, &png, &n);
    if (st != INFL_OK) return st;
    if (write(user, png, n) != 0) st = infl__error(ctx, INFL_ERR_IO, "png: the write callback failed after %zu bytes", n);
    infl__free(ctx, png);
    return st;
}

infl_status infl_image_write_png(infl_ctx *ctx, const char *path, const infl_image *image) {
    uint8_t *png = NULL;
    size_t n = 0;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "png: path is NULL");
    st = infl_image_encode_png(ctx, image, 1, &png, &n);
    if (st != INFL_OK) return st;
    st = infl__write_file(ctx, path, png, n);
    infl__free(ctx, png);
    return st;
}
