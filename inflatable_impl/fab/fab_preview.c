/* fab — PNG preview of a toolpath: the bed seen from above (bed origin bottom left),
   the margin band grey, welds at their width (outline dark grey, fusing curves red,
   hole rims violet), travel moves (laser off, from home through every weld back home)
   as thin blue lines drawn over them. */
#include "fab.h"
#include <math.h>
#include <string.h>

infl_status infl_toolpath_render(infl_ctx *ctx, const infl_toolpath *tp, int max_side_px, infl_image *out) {
    const infl_toolpath_opts *o;
    double s, W, H, m, cur[2] = {0.0, 0.0}, weld_px;
    int32_t w, h, k;
    infl_status st;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "preview: output is NULL");
    memset(out, 0, sizeof *out);
    if (!tp) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "preview: toolpath is NULL");
    o = &tp->opts;
    if (max_side_px <= 0) max_side_px = 1024;
    if (max_side_px > INFL_IMAGE_MAX_SIDE) max_side_px = INFL_IMAGE_MAX_SIDE;
    W = o->bed_width_mm;
    H = o->bed_height_mm;
    if (!(W > 0.0) || !(H > 0.0)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "preview: bed %g x %g mm", W, H);
    s = (double)max_side_px / (W > H ? W : H);
    w = (int32_t)ceil(W * s);
    h = (int32_t)ceil(H * s);
    if (w < 1) w = 1;
    if (h < 1) h = 1;
    if ((st = infl_image_create(ctx, w, h, 0xe6e6e6ffu, out)) != INFL_OK) return st;
    m = o->margin_mm * s;
    infl_image_fill_rect(out, m, m, W * s - m, H * s - m, 0xffffffffu);
    weld_px = o->weld_width_mm * s;
    if (weld_px < 1.5) weld_px = 1.5; /* keep welds visible on small previews */
#define INFL__FAB_PX(p) ((p)[0] * s), ((H - (p)[1]) * s)
    for (k = 0; k < tp->num_paths; k++) {
        const infl_weld_path *p = &tp->paths[k];
        int32_t j;
        uint32_t colour = p->kind == INFL_CURVE_OUTLINE ? 0x202020ffu : (p->kind == INFL_CURVE_HOLE ? 0x8a2be2ffu : 0xd02020ffu);
        for (j = 0; j + 1 < p->num_points; j++)
            infl_image_draw_line(out, INFL__FAB_PX(p->points + 2 * j), INFL__FAB_PX(p->points + 2 * j + 2), weld_px, colour);
        if (p->num_points == 1) infl_image_draw_line(out, INFL__FAB_PX(p->points), INFL__FAB_PX(p->points), weld_px, colour);
    }
    for (k = 0; k < tp->num_paths; k++) {
        const infl_weld_path *p = &tp->paths[k];
        if (p->num_points < 1) continue;
        infl_image_draw_line(out, INFL__FAB_PX(cur), INFL__FAB_PX(p->points), 1.0, 0x1f6fe0ffu);
        cur[0] = p->points[2 * (p->num_points - 1)];
        cur[1] = p->points[2 * (p->num_points - 1) + 1];
    }
    {
        double home[2] = {0.0, 0.0};
        infl_image_draw_line(out, INFL__FAB_PX(cur), INFL__FAB_PX(home), 1.0, 0x1f6fe0ffu);
    }
#undef INFL__FAB_PX
    return INFL_OK;
}

infl_status infl_toolpath_write_preview_png(infl_ctx *ctx, const char *path, const infl_toolpath *tp, int max_side_px) {
    infl_image img;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "preview: path is NULL");
    if ((st = infl_toolpath_render(ctx, tp, max_side_px, &img)) != INFL_OK) return st;
    st = infl_image_write_png(ctx, path, &img);
    infl_image_free(ctx, &img);
    return st;
}
