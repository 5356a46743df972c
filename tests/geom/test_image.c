/* Raster images and the PNG encoder: coverage of the rasterizer against exact areas,
   CRC-32 / Adler-32 against published check values, stored-block PNGs decoded by
   hand (pixels compared), fixed-Huffman PNGs decoded by python3's zlib. */
#include "../harness.h"
#include "geom/geom.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

static uint32_t be32(const uint8_t *p) {
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

static void test_checksums(void) {
    const uint8_t *s = (const uint8_t *)"123456789";
    /* check values: CRC-32/ISO-HDLC 0xCBF43926; Adler-32 of "Wikipedia" 0x11E60398 */
    CHECK(infl__png_crc32(0, s, 9) == 0xCBF43926u);
    CHECK(infl__png_crc32(infl__png_crc32(0, s, 4), s + 4, 5) == 0xCBF43926u);
    CHECK(infl__png_adler32(1, (const uint8_t *)"Wikipedia", 9) == 0x11E60398u);
    CHECK(infl__png_adler32(1, NULL, 0) == 1u);
}

static double sum_alpha(const infl_image *img) {
    double s = 0;
    int32_t k;
    for (k = 0; k < img->width * img->height; k++) s += img->pixels[4 * k + 3] / 255.0;
    return s;
}

static void test_raster_areas(void) {
    infl_ctx *ctx = new_ctx();
    infl_image img;
    double tri[6] = {10.0, 10.0, 90.0, 10.0, 10.0, 70.0};
    REQUIRE(ctx);
    CHECK_OK(infl_image_create(ctx, 100, 80, 0x00000000u, &img));
    /* a rectangle with fractional borders: alpha sum = exact area */
    infl_image_fill_rect(&img, 10.25, 20.5, 60.75, 30.0, 0x000000ffu);
    CHECK_NEAR(sum_alpha(&img), 50.5 * 9.5, 0.3); /* per-pixel alpha rounds to 1/255 */
    infl_image_fill(&img, 0x00000000u);
    infl_image_fill_triangle(&img, tri, 0xff0000ffu);
    CHECK_NEAR(sum_alpha(&img), 0.5 * 80 * 60, 0.01 * 2400 + 3.0);
    CHECK(img.pixels[4 * (30 * 100 + 20) + 0] == 255 && img.pixels[4 * (30 * 100 + 20) + 3] == 255);
    CHECK(img.pixels[4 * (60 * 100 + 80) + 3] == 0);
    infl_image_fill(&img, 0x00000000u);
    /* horizontal capsule: area = length*w + pi (w/2)^2 */
    infl_image_draw_line(&img, 20.0, 40.0, 80.0, 40.0, 4.0, 0x0000ffffu);
    CHECK_NEAR(sum_alpha(&img), 60 * 4 + 3.14159265 * 4, 1.5);
    /* out of the image and NaN: no crash, no change */
    infl_image_fill(&img, 0x00000000u);
    infl_image_draw_line(&img, -1e9, -5.0, -2e9, 3.0, 3.0, 0xffffffffu);
    infl_image_draw_line(&img, NAN, 1.0, 3.0, 3.0, 3.0, 0xffffffffu);
    CHECK(sum_alpha(&img) == 0.0);
    infl_image_free(ctx, &img);
    CHECK_STATUS(infl_image_create(ctx, 0, 10, 0, &img), INFL_ERR_INVALID_ARGUMENT);
    CHECK(img.pixels == NULL);
    CHECK_OK(infl_image_create(ctx, 100, 80, 0x00000000u, &img));
    infl_image_free(ctx, &img);
    infl_ctx_destroy(ctx);
}

static void fill_test_image(infl_image *img) {
    double xy[8] = {5, 5, 60, 20, 30, 45, 70, 44};
    double tri[6] = {3, 40, 20, 28, 25, 47};
    infl_image_fill(img, 0xffffffffu);
    infl_image_draw_polyline(img, xy, 4, 1, 2.3, 0xc0302aff);
    infl_image_draw_line(img, 0, 0, 79, 49, 0.6, 0x2a70c080u);
    infl_image_fill_triangle(img, tri, 0x20a040ffu);
}

/* PNG chunk walk: signature, CRCs, IHDR; returns the concatenated IDAT bytes. */
static uint8_t *png_idat(const uint8_t *png, size_t n, int32_t *w, int32_t *h, size_t *zn) {
    static const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    size_t pos = 8;
    uint8_t *z = malloc(n);
    *zn = 0;
    if (n < 8 || memcmp(png, sig, 8) != 0) { free(z); return NULL; }
    while (pos + 12 <= n) {
        uint32_t len = be32(png + pos);
        const uint8_t *type = png + pos + 4;
        if (pos + 12 + len > n) break;
        CHECK(infl__png_crc32(0, type, 4 + len) == be32(png + pos + 8 + len));
        if (!memcmp(type, "IHDR", 4)) {
            *w = (int32_t)be32(type + 4);
            *h = (int32_t)be32(type + 8);
            CHECK(type[12] == 8 && type[13] == 6);
        }
        if (!memcmp(type, "IDAT", 4)) { memcpy(z + *zn, type + 4, len); *zn += len; }
        if (!memcmp(type, "IEND", 4)) { CHECK(pos + 12 == n); return z; }
        pos += 12 + len;
    }
    free(z);
    return NULL;
}

static void unfilter(uint8_t *rows, int32_t w, int32_t h, uint8_t *out) {
    size_t stride = 4u * (size_t)w, y, x;
    for (y = 0; y < (size_t)h; y++) {
        const uint8_t *r = rows + y * (stride + 1);
        uint8_t *o = out + y * stride, *up = y ? o - stride : NULL;
        for (x = 0; x < stride; x++) {
            int a = x >= 4 ? o[x - 4] : 0, b = up ? up[x] : 0, c = (up && x >= 4) ? up[x - 4] : 0, pred = 0;
            if (r[0] == 1) pred = a;
            else if (r[0] == 2) pred = b;
            else if (r[0] == 3) pred = (a + b) / 2;
            else if (r[0] == 4) {
                int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
                pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
            }
            o[x] = (uint8_t)(r[1 + x] + pred);
        }
    }
}

static void test_png_stored_pixels(void) {
    infl_ctx *ctx = new_ctx();
    infl_image img;
    uint8_t *png = NULL, *z, *rows, *pix;
    size_t n = 0, zn = 0, pos = 2, got = 0, raw;
    int32_t w = 0, h = 0;
    REQUIRE(ctx);
    CHECK_OK(infl_image_create(ctx, 80, 50, 0xffffffffu, &img));
    fill_test_image(&img);
    CHECK_OK(infl_image_encode_png(ctx, &img, 0, &png, &n));
    z = png_idat(png, n, &w, &h, &zn);
    REQUIRE(z && w == 80 && h == 50);
    raw = (size_t)h * (1 + 4 * (size_t)w);
    rows = malloc(raw);
    pix = malloc(4 * (size_t)w * (size_t)h);
    CHECK(z[0] == 0x78 && ((z[0] << 8) | z[1]) % 31 == 0);
    for (;;) { /* stored blocks */
        int final = z[pos] & 1;
        size_t len = (size_t)z[pos + 1] | ((size_t)z[pos + 2] << 8), nlen = (size_t)z[pos + 3] | ((size_t)z[pos + 4] << 8);
        CHECK((z[pos] >> 1) == 0);
        CHECK((len ^ nlen) == 0xffff);
        REQUIRE(got + len <= raw);
        memcpy(rows + got, z + pos + 5, len);
        got += len;
        pos += 5 + len;
        if (final) break;
    }
    CHECK(got == raw);
    CHECK(be32(z + pos) == infl__png_adler32(1, rows, raw));
    unfilter(rows, w, h, pix);
    CHECK(memcmp(pix, img.pixels, 4 * (size_t)w * (size_t)h) == 0);
    free(rows);
    free(pix);
    free(z);
    infl_free(ctx, png);
    infl_image_free(ctx, &img);
    infl_ctx_destroy(ctx);
}

static int count_bytes(void *user, const void *data, size_t size) {
    (void)data;
    *(size_t *)user += size;
    return 0;
}
static int refuse(void *user, const void *data, size_t size) {
    (void)user; (void)data; (void)size;
    return 1;
}

static void test_png_deflate_python(void) {
    infl_ctx *ctx = new_ctx();
    infl_image img;
    char png_path[512], raw_path[512], py_path[512], cmd[2048];
    uint8_t *a = NULL, *b = NULL;
    size_t na = 0, nb = 0, counted = 0;
    FILE *f;
    REQUIRE(ctx);
    CHECK_OK(infl_image_create(ctx, 300, 200, 0xffffffffu, &img));
    fill_test_image(&img);
    infl_image_draw_line(&img, 10, 190, 290, 150, 7.0, 0x101010ffu);
    infl_test_path(png_path, sizeof png_path, "image_fixed.png");
    infl_test_path(raw_path, sizeof raw_path, "image_fixed.rgba");
    infl_test_path(py_path, sizeof py_path, "image_check.py");
    CHECK_OK(infl_image_write_png(ctx, png_path, &img));
    CHECK_OK(infl_image_write_png_to(ctx, &img, 1, count_bytes, &counted));
    CHECK_STATUS(infl_image_write_png_to(ctx, &img, 1, refuse, NULL), INFL_ERR_IO);
    /* deterministic, and compressed far below the stored size */
    CHECK_OK(infl_image_encode_png(ctx, &img, 1, &a, &na));
    CHECK_OK(infl_image_encode_png(ctx, &img, 1, &b, &nb));
    CHECK(na == nb && na == counted && memcmp(a, b, na) == 0);
    CHECK(na < 300 * 200 * 4 / 8);
    f = fopen(raw_path, "wb");
    REQUIRE(f);
    fwrite(img.pixels, 1, 4 * 300 * 200, f);
    fclose(f);
    f = fopen(py_path, "w");
    REQUIRE(f);
    fputs("import sys, zlib, struct\n"
          "png = open(sys.argv[1], 'rb').read(); raw = open(sys.argv[2], 'rb').read()\n"
          "assert png[:8] == b'\\x89PNG\\r\\n\\x1a\\n'\n"
          "pos = 8; idat = b''\n"
          "while pos < len(png):\n"
          "    n, t = struct.unpack('>I4s', png[pos:pos+8]); d = png[pos+8:pos+8+n]\n"
          "    assert struct.unpack('>I', png[pos+8+n:pos+12+n])[0] == zlib.crc32(t + d)\n"
          "    if t == b'IHDR': w, h = struct.unpack('>II', d[:8])\n"
          "    if t == b'IDAT': idat += d\n"
          "    pos += 12 + n\n"
          "rows = zlib.decompress(idat); s = 4 * w; out = bytearray()\n"
          "prev = bytearray(s)\n"
          "for y in range(h):\n"
          "    f = rows[y*(s+1)]; r = bytearray(rows[y*(s+1)+1:(y+1)*(s+1)])\n"
          "    for x in range(s):\n"
          "        a = r[x-4] if x >= 4 else 0; b = prev[x]; c = prev[x-4] if x >= 4 else 0\n"
          "        if f == 1: r[x] = (r[x] + a) & 255\n"
          "        elif f == 2: r[x] = (r[x] + b) & 255\n"
          "        elif f == 3: r[x] = (r[x] + (a + b) // 2) & 255\n"
          "        elif f == 4:\n"
          "            p = a + b - c; pa, pb, pc = abs(p-a), abs(p-b), abs(p-c)\n"
          "            r[x] = (r[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255\n"
          "    out += r; prev = r\n"
          "assert bytes(out) == raw, 'pixels differ'\n"
          "print('png ok', w, h, len(png))\n",
          f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "python3 %s %s %s", py_path, png_path, raw_path);
    CHECK_MSG(system(cmd) == 0, "python3 zlib decode of our PNG failed: %s", cmd);
    infl_free(ctx, a);
    infl_free(ctx, b);
    infl_image_free(ctx, &img);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_checksums), TEST(test_raster_areas), TEST(test_png_stored_pixels), TEST(test_png_deflate_python),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
