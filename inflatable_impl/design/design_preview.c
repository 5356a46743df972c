/* design — preview.png: the inflated mid-surface in an oblique view, coloured by
   distance to the target (blue 0 ... red at 1% of the bounding-box diagonal, as the
   paper's Fig. 16/20 colour-code), beside the welding toolpath. Own rasterizer. */
#include "design.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct infl__preview_tri {
    double depth;
    int32_t index;
} infl__preview_tri;

static int infl__preview_cmp(const void *a, const void *b) {
    double x = ((const infl__preview_tri *)a)->depth, y = ((const infl__preview_tri *)b)->depth;
    return x < y ? -1 : x > y;
}

/* blue -> cyan -> green -> yellow -> red */
static void infl__preview_colour(double t, double *rgb) {
    static const double stops[5][3] = {{0.17, 0.32, 0.78}, {0.2, 0.75, 0.85}, {0.3, 0.8, 0.3}, {0.95, 0.85, 0.2}, {0.85, 0.15, 0.1}};
    int k;
    double f;
    if (!(t >= 0)) t = 0;
    if (t > 1) t = 1;
    k = (int)(t * 4);
    if (k > 3) k = 3;
    f = t * 4 - k;
    rgb[0] = stops[k][0] + f * (stops[k + 1][0] - stops[k][0]);
    rgb[1] = stops[k][1] + f * (stops[k + 1][1] - stops[k][1]);
    rgb[2] = stops[k][2] + f * (stops[k + 1][2] - stops[k][2]);
}

static void infl__preview_surface(infl_ctx *ctx, infl_image *img, int32_t x0, int32_t w, int32_t h, const infl_mesh *sheet,
                                  const double *pos, const double *dist, double scale_dist) {
    const double az = 0.6, el = 0.75;
    double rot[9], lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, s, light[3] = {0.3, -0.4, 0.87};
    infl__preview_tri *order;
    double *view;
    int32_t v, t, n = sheet->num_vertices;
    /* rotate about z by az, then tilt about x by el */
    rot[0] = cos(az); rot[1] = -sin(az); rot[2] = 0;
    rot[3] = sin(az) * cos(el); rot[4] = cos(az) * cos(el); rot[5] = -sin(el);
    rot[6] = sin(az) * sin(el); rot[7] = cos(az) * sin(el); rot[8] = cos(el);
    view = (double *)infl__alloc(ctx, sizeof(double) * 3 * (size_t)n);
    order = (infl__preview_tri *)infl__alloc(ctx, sizeof(infl__preview_tri) * (size_t)sheet->num_triangles);
    if (!view || !order) { infl__free(ctx, view); infl__free(ctx, order); return; }
    for (v = 0; v < n; v++) {
        int a;
        for (a = 0; a < 3; a++)
            view[3 * v + a] = rot[3 * a] * pos[3 * v] + rot[3 * a + 1] * pos[3 * v + 1] + rot[3 * a + 2] * pos[3 * v + 2];
        lo[0] = fmin(lo[0], view[3 * v]); hi[0] = fmax(hi[0], view[3 * v]);
        lo[1] = fmin(lo[1], view[3 * v + 1]); hi[1] = fmax(hi[1], view[3 * v + 1]);
    }
    s = 0.9 * fmin(w / (hi[0] - lo[0] + 1e-9), h / (hi[1] - lo[1] + 1e-9));
    for (t = 0; t < sheet->num_triangles; t++) {
        const int32_t *tri = sheet->triangles + 3 * (size_t)t;
        order[t].index = t;
        order[t].depth = -(view[3 * tri[0] + 2] + view[3 * tri[1] + 2] + view[3 * tri[2] + 2]);
    }
    qsort(order, (size_t)sheet->num_triangles, sizeof *order, infl__preview_cmp);
    {
        double ln = sqrt(light[0] * light[0] + light[1] * light[1] + light[2] * light[2]);
        light[0] /= ln; light[1] /= ln; light[2] /= ln;
    }
    for (t = 0; t < sheet->num_triangles; t++) {
        const int32_t *tri = sheet->triangles + 3 * (size_t)order[t].index;
        double xy[6], e1[3], e2[3], nrm[3], len, shade, rgb[3], d;
        int k, a;
        for (k = 0; k < 3; k++) {
            xy[2 * k] = x0 + 0.5 * w + s * (view[3 * tri[k]] - 0.5 * (lo[0] + hi[0]));
            xy[2 * k + 1] = 0.5 * h - s * (view[3 * tri[k] + 1] - 0.5 * (lo[1] + hi[1]));
        }
        for (a = 0; a < 3; a++) {
            e1[a] = view[3 * tri[1] + a] - view[3 * tri[0] + a];
            e2[a] = view[3 * tri[2] + a] - view[3 * tri[0] + a];
        }
        nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
        nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
        nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
        len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        shade = len > 0 ? fabs(nrm[0] * light[0] + nrm[1] * light[1] + nrm[2] * light[2]) / len : 1;
        shade = 0.35 + 0.65 * shade;
        d = (dist[tri[0]] + dist[tri[1]] + dist[tri[2]]) / 3.0;
        infl__preview_colour(scale_dist > 0 ? d / scale_dist : 0, rgb);
        infl_image_fill_triangle(img, xy,
                                 ((uint32_t)(255 * rgb[0] * shade) << 24) | ((uint32_t)(255 * rgb[1] * shade) << 16) |
                                     ((uint32_t)(255 * rgb[2] * shade) << 8) | 0xFFu);
    }
    infl__free(ctx, view);
    infl__free(ctx, order);
}

infl_status infl_design_write_preview_png(infl_ctx *ctx, const char *path, const infl_mesh *target,
                                          const infl_design_result *r, const infl_image *beside) {
    infl_image img;
    infl_mesh_bvh *bvh = NULL;
    double *dist, *mid;
    int32_t v, x, y;
    infl_status st;
    const int32_t w = 1400, h = 700;
    if (!ctx || !path || !target || !r || !r->inflated_top) return INFL_ERR_INVALID_ARGUMENT;
    /* the mid-surface of the two sheets (fused points lie on it) */
    dist = INFL__NEW(ctx, double, 4 * (size_t)r->sheet.num_vertices);
    if (!dist) return infl__no_memory(ctx, path);
    mid = dist + r->sheet.num_vertices;
    for (v = 0; v < 3 * r->sheet.num_vertices; v++) mid[v] = 0.5 * (r->inflated_top[v] + r->inflated_bottom[v]);
    st = infl_mesh_bvh_build(ctx, target, &bvh);
    if (st != INFL_OK) { infl__free(ctx, dist); return st; }
    for (v = 0; v < r->sheet.num_vertices; v++) {
        infl_closest_point cp;
        infl_mesh_bvh_closest(bvh, mid + 3 * (size_t)v, &cp);
        dist[v] = cp.distance;
    }
    infl_mesh_bvh_free(ctx, bvh);
    st = infl_image_create(ctx, w, h, 0xFFFFFFFFu, &img);
    if (st != INFL_OK) { infl__free(ctx, dist); return st; }
    infl__preview_surface(ctx, &img, 0, w / 2, h, &r->sheet, mid, dist, 0.01 * r->bbox_diagonal_mm);
    infl__free(ctx, dist);
    if (beside && beside->pixels) {
        int32_t ox = w / 2 + (w / 2 - beside->width) / 2, oy = (h - beside->height) / 2;
        for (y = 0; y < beside->height; y++)
            for (x = 0; x < beside->width; x++) {
                int32_t X = ox + x, Y = oy + y;
                if (X < 0 || Y < 0 || X >= w || Y >= h) continue;
                memcpy(img.pixels + 4 * ((size_t)Y * (size_t)w + (size_t)X),
                       beside->pixels + 4 * ((size_t)y * (size_t)beside->width + (size_t)x), 4);
            }
    }
    st = infl_image_write_png(ctx, path, &img);
    infl_image_free(ctx, &img);
    return st;
}
