/* geom — RGBA raster images and an anti-aliased rasterizer (lines as capsules,
   triangles, rectangles). Coverage is computed analytically from the distance of the
   pixel centre to the shape's border (a one-pixel-wide linear ramp), which is exact
   for straight borders and close enough at corners for previews and plots. */
#include "geom_image.h"
#include <math.h>
#include <string.h>

infl_status infl_image_create(infl_ctx *ctx, int32_t width, int32_t height, uint32_t background, infl_image *out) {
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "image: output is NULL");
    memset(out, 0, sizeof *out);
    if (width < 1 || height < 1 || width > INFL_IMAGE_MAX_SIDE || height > INFL_IMAGE_MAX_SIDE)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "image: size %dx%d outside 1..%d", (int)width, (int)height,
                           INFL_IMAGE_MAX_SIDE);
    out->pixels = (uint8_t *)infl__alloc(ctx, (size_t)width * (size_t)height * 4u);
    if (!out->pixels) return infl__no_memory(ctx, "image pixels");
    out->width = width;
    out->height = height;
    infl_image_fill(out, background);
    return INFL_OK;
}

void infl_image_free(infl_ctx *ctx, infl_image *image) {
    if (!image) return;
    infl__free(ctx, image->pixels);
    memset(image, 0, sizeof *image);
}

void infl_image_fill(infl_image *image, uint32_t rgba) {
    size_t k, n;
    uint8_t c[4];
    if (!image || !image->pixels) return;
    c[0] = (uint8_t)(rgba >> 24);
    c[1] = (uint8_t)(rgba >> 16);
    c[2] = (uint8_t)(rgba >> 8);
    c[3] = (uint8_t)rgba;
    n = (size_t)image->width * (size_t)image->height;
    for (k = 0; k < n; k++) memcpy(image->pixels + 4 * k, c, 4);
}

/* Porter-Duff "over" of colour rgba scaled by coverage onto a non-premultiplied pixel. */
void infl__image_blend(infl_image *image, int32_t x, int32_t y, uint32_t rgba, double coverage) {
    uint8_t *p = image->pixels + 4 * ((size_t)y * (size_t)image->width + (size_t)x);
    double sa = coverage * (double)(rgba & 0xffu) / 255.0, da = p[3] / 255.0, oa, k;
    double src[3];
    if (sa <= 0.0) return;
    if (sa > 1.0) sa = 1.0;
    src[0] = (double)((rgba >> 24) & 0xffu);
    src[1] = (double)((rgba >> 16) & 0xffu);
    src[2] = (double)((rgba >> 8) & 0xffu);
    oa = sa + da * (1.0 - sa);
    if (oa <= 0.0) return;
    for (k = 0; k < 3; k++) {
        int c = (int)k;
        double v = (src[c] * sa + (double)p[c] * da * (1.0 - sa)) / oa;
        p[c] = (uint8_t)(v + 0.5 > 255.0 ? 255.0 : v + 0.5);
    }
    p[3] = (uint8_t)(oa * 255.0 + 0.5);
}

static int32_t infl__raster_floor_clamp(double v, int32_t lo, int32_t hi) {
    double f;
    if (!(v == v)) return lo;
    f = floor(v);
    if (f < (double)lo) return lo;
    if (f > (double)hi) return hi;
    return (int32_t)f;
}

static int infl__raster_finite(double v) { return v == v && v < 1e15 && v > -1e15; }

void infl_image_draw_line(infl_image *image, double x0, double y0, double x1, double y1, double width, uint32_t rgba) {
    double r, dx, dy, len2, scale = 1.0;
    int32_t ia, ib, ja, jb, i, j;
    if (!image || !image->pixels) return;
    if (!infl__raster_finite(x0) || !infl__raster_finite(y0) || !infl__raster_finite(x1) || !infl__raster_finite(y1) ||
        !(width >= 0.0) || !infl__raster_finite(width))
        return;
    if (width < 1.0) { /* thin lines: one pixel wide, fainter */
        scale = width;
        width = 1.0;
    }
    r = 0.5 * width;
    ia = infl__raster_floor_clamp((x0 < x1 ? x0 : x1) - r - 1.0, 0, image->width - 1);
    ib = infl__raster_floor_clamp((x0 > x1 ? x0 : x1) + r + 1.0, 0, image->width - 1);
    ja = infl__raster_floor_clamp((y0 < y1 ? y0 : y1) - r - 1.0, 0, image->height - 1);
    jb = infl__raster_floor_clamp((y0 > y1 ? y0 : y1) + r + 1.0, 0, image->height - 1);
    if ((x0 < x1 ? x0 : x1) - r - 1.0 > (double)image->width || (x0 > x1 ? x0 : x1) + r + 1.0 < 0.0 ||
        (y0 < y1 ? y0 : y1) - r - 1.0 > (double)image->height || (y0 > y1 ? y0 : y1) + r + 1.0 < 0.0)
        return;
    dx = x1 - x0;
    dy = y1 - y0;
    len2 = dx * dx + dy * dy;
    for (j = ja; j <= jb; j++) {
        double py = (double)j + 0.5;
        for (i = ia; i <= ib; i++) {
            double px = (double)i + 0.5, t = 0.0, ex, ey, d, cov;
            if (len2 > 0.0) {
                t = ((px - x0) * dx + (py - y0) * dy) / len2;
                t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
            }
            ex = px - (x0 + t * dx);
            ey = py - (y0 + t * dy);
            d = sqrt(ex * ex + ey * ey);
            cov = r + 0.5 - d;
            if (cov <= 0.0) continue;
            if (cov > 1.0) cov = 1.0;
            infl__image_blend(image, i, j, rgba, cov * scale);
        }
    }
}

void infl_image_draw_polyline(infl_image *image, const double *xy, int32_t n, int closed, double width, uint32_t rgba) {
    int32_t k;
    if (!image || !xy || n < 1) return;
    if (n == 1) {
        infl_image_draw_line(image, xy[0], xy[1], xy[0], xy[1], width, rgba);
        return;
    }
    for (k = 0; k + 1 < n; k++) infl_image_draw_line(image, xy[2 * k], xy[2 * k + 1], xy[2 * k + 2], xy[2 * k + 3], width, rgba);
    if (closed && n > 2) infl_image_draw_line(image, xy[2 * n - 2], xy[2 * n - 1], xy[0], xy[1], width, rgba);
}

void infl_image_fill_triangle(infl_image *image, const double *xy, uint32_t rgba) {
    double nx[3], ny[3], c[3], area, xmin, xmax, ymin, ymax;
    int32_t ia, ib, ja, jb, i, j, e;
    if (!image || !image->pixels || !xy) return;
    for (e = 0; e < 6; e++)
        if (!infl__raster_finite(xy[e])) return;
    area = (xy[2] - xy[0]) * (xy[5] - xy[1]) - (xy[3] - xy[1]) * (xy[4] - xy[0]);
    if (area == 0.0) return;
    /* inward unit normals of the edges: signed distance of p to edge e is nx*px + ny*py + c */
    for (e = 0; e < 3; e++) {
        double ax = xy[2 * e], ay = xy[2 * e + 1], bx = xy[2 * ((e + 1) % 3)], by = xy[2 * ((e + 1) % 3) + 1];
        double ex = bx - ax, ey = by - ay, len = sqrt(ex * ex + ey * ey), s = area > 0.0 ? 1.0 : -1.0;
        if (len == 0.0) return;
        nx[e] = -s * ey / len;
        ny[e] = s * ex / len;
        c[e] = -(nx[e] * ax + ny[e] * ay);
    }
    xmin = xmax = xy[0];
    ymin = ymax = xy[1];
    for (e = 1; e < 3; e++) {
        if (xy[2 * e] < xmin) xmin = xy[2 * e];
        if (xy[2 * e] > xmax) xmax = xy[2 * e];
        if (xy[2 * e + 1] < ymin) ymin = xy[2 * e + 1];
        if (xy[2 * e + 1] > ymax) ymax = xy[2 * e + 1];
    }
    if (xmin > (double)image->width || xmax < 0.0 || ymin > (double)image->height || ymax < 0.0) return;
    ia = infl__raster_floor_clamp(xmin - 1.0, 0, image->width - 1);
    ib = infl__raster_floor_clamp(xmax + 1.0, 0, image->width - 1);
    ja = infl__raster_floor_clamp(ymin - 1.0, 0, image->height - 1);
    jb = infl__raster_floor_clamp(ymax + 1.0, 0, image->height - 1);
    for (j = ja; j <= jb; j++) {
        double py = (double)j + 0.5;
        for (i = ia; i <= ib; i++) {
            double px = (double)i + 0.5, cov = 1.0;
            for (e = 0; e < 3; e++) {
                double d = nx[e] * px + ny[e] * py + c[e] + 0.5;
                if (d < cov) cov = d;
            }
            if (cov <= 0.0) continue;
            infl__image_blend(image, i, j, rgba, cov);
        }
    }
}

void infl_image_fill_rect(infl_image *image, double x0, double y0, double x1, double y1, uint32_t rgba) {
    int32_t ia, ib, ja, jb, i, j;
    if (!image || !image->pixels) return;
    if (!infl__raster_finite(x0) || !infl__raster_finite(y0) || !infl__raster_finite(x1) || !infl__raster_finite(y1)) return;
    if (x1 < x0) { double t = x0; x0 = x1; x1 = t; }
    if (y1 < y0) { double t = y0; y0 = y1; y1 = t; }
    if (x0 >= (double)image->width || x1 <= 0.0 || y0 >= (double)image->height || y1 <= 0.0) return;
    ia = infl__raster_floor_clamp(x0, 0, image->width - 1);
    ib = infl__raster_floor_clamp(x1, 0, image->width - 1);
    ja = infl__raster_floor_clamp(y0, 0, image->height - 1);
    jb = infl__raster_floor_clamp(y1, 0, image->height - 1);
    for (j = ja; j <= jb; j++) {
        /* exact area coverage of the pixel square by the rectangle */
        double cy = (y1 < (double)j + 1.0 ? y1 : (double)j + 1.0) - (y0 > (double)j ? y0 : (double)j);
        if (cy <= 0.0) continue;
        for (i = ia; i <= ib; i++) {
            double cx = (x1 < (double)i + 1.0 ? x1 : (double)i + 1.0) - (x0 > (double)i ? x0 : (double)i);
            if (cx <= 0.0) continue;
            infl__image_blend(image, i, j, rgba, cx * cy);
        }
    }
}
