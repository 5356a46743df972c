/* fab — the SVG sheet writer (DESIGN §4 sheet files): width/height in mm and a viewBox
   in mm, so one user unit is one millimetre; one <polygon> (closed) or <polyline>
   (open) per curve with class="outline" | "fuse" | "hole", fill none, a stroke colour
   per class. Coordinates are the curves' own (shortest round-trip decimals, '.' in
   every locale); the viewBox is "0 0 W H" with W, H the largest x, y plus 5 mm, so
   that reading the file back gives the same numbers (curves at negative coordinates
   are kept in the file but fall outside the viewBox). */
#include "fab.h"
#include <math.h>
#include <string.h>

static void infl__fab_svg_build(const infl_curve_set *curves, const infl_sheet_info *info, infl__buf *b) {
    static const char *cls[3] = {"outline", "fuse", "hole"};
    static const char *colour[3] = {"#000000", "#d62728", "#1f77b4"};
    double box[4] = {1e300, 1e300, -1e300, -1e300};
    int32_t c, k;
    for (c = 0; c < curves->num_curves; c++)
        for (k = 0; k < curves->curves[c].num_points; k++) {
            const double *q = curves->curves[c].points + 2 * k;
            if (q[0] < box[0]) box[0] = q[0];
            if (q[1] < box[1]) box[1] = q[1];
            if (q[0] > box[2]) box[2] = q[0];
            if (q[1] > box[3]) box[3] = q[1];
        }
    if (box[0] > box[2]) box[0] = box[1] = box[2] = box[3] = 0.0;
    /* the viewBox starts at 0 0, so viewport millimetres are the curves' own
       coordinates (readers map the viewBox origin to the viewport's) */
    box[0] = box[1] = 0.0;
    box[2] = box[2] + 5.0 > 1.0 ? box[2] + 5.0 : 1.0;
    box[3] = box[3] + 5.0 > 1.0 ? box[3] + 5.0 : 1.0;
    infl__buf_puts(b, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    infl__buf_puts(b, "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"");
    infl__buf_fixed(b, box[2] - box[0], 3);
    infl__buf_puts(b, "mm\" height=\"");
    infl__buf_fixed(b, box[3] - box[1], 3);
    infl__buf_puts(b, "mm\" viewBox=\"");
    infl__buf_fixed(b, box[0], 3);
    infl__buf_puts(b, " ");
    infl__buf_fixed(b, box[1], 3);
    infl__buf_puts(b, " ");
    infl__buf_fixed(b, box[2] - box[0], 3);
    infl__buf_puts(b, " ");
    infl__buf_fixed(b, box[3] - box[1], 3);
    infl__buf_puts(b, "\"");
    if (info) {
        /* simulation hints, the positive ones (infl_sheet_info) */
        static const char *const hint[3] = {" data-max-edge-mm=\"", " data-merge-tol-mm=\"", " data-pressure-kpa=\""};
        const double value[3] = {info->max_edge_mm, info->merge_tol_mm, info->pressure_kpa};
        for (k = 0; k < 3; k++) {
            if (!(value[k] > 0 && isfinite(value[k]))) continue;
            infl__buf_puts(b, hint[k]);
            infl__buf_double(b, value[k]);
            infl__buf_puts(b, "\"");
        }
    }
    infl__buf_puts(b, ">\n");
    infl__buf_printf(b, "<!-- inflatable %s sheet curves, mm: outline, fuse, hole -->\n", infl_version_string());
    for (c = 0; c < curves->num_curves; c++) {
        const infl_curve *cv = &curves->curves[c];
        int kind = cv->kind >= 0 && cv->kind <= 2 ? (int)cv->kind : 1;
        if (cv->num_points < 1) continue;
        infl__buf_printf(b, "<%s class=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1\" points=\"",
                         cv->closed ? "polygon" : "polyline", cls[kind], colour[kind]);
        for (k = 0; k < cv->num_points; k++) {
            if (k) infl__buf_puts(b, k % 8 ? " " : "\n");
            infl__buf_double(b, cv->points[2 * k]);
            infl__buf_puts(b, ",");
            infl__buf_double(b, cv->points[2 * k + 1]);
        }
        infl__buf_puts(b, "\"/>\n");
    }
    infl__buf_puts(b, "</svg>\n");
}

static infl_status infl__fab_check_curves(infl_ctx *ctx, const infl_curve_set *curves, const char *what) {
    int32_t c;
    if (!curves || curves->num_curves < 0 || (curves->num_curves > 0 && !curves->curves))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: curve set is NULL or malformed", what);
    for (c = 0; c < curves->num_curves; c++)
        if (curves->curves[c].num_points < 0 || (curves->curves[c].num_points > 0 && !curves->curves[c].points))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: curve %d has no points array", what, (int)c);
    return INFL_OK;
}

infl_status infl_sheet_svg_write_to(infl_ctx *ctx, const infl_curve_set *curves, infl_write_fn write, void *user) {
    infl__buf b;
    infl_status st;
    if (!write) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "svg: write callback is NULL");
    if ((st = infl__fab_check_curves(ctx, curves, "svg")) != INFL_OK) return st;
    infl__buf_init(&b, ctx);
    infl__fab_svg_build(curves, NULL, &b);
    if (b.failed) st = infl__no_memory(ctx, "svg");
    else if (write(user, b.data, b.len) != 0) st = infl__error(ctx, INFL_ERR_IO, "svg: the write callback failed");
    infl__buf_free(&b);
    return st;
}

infl_status infl_sheet_svg_write_info(infl_ctx *ctx, const char *path, const infl_curve_set *curves,
                                      const infl_sheet_info *info) {
    infl__buf b;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "svg: path is NULL");
    if ((st = infl__fab_check_curves(ctx, curves, "svg")) != INFL_OK) return st;
    infl__buf_init(&b, ctx);
    infl__fab_svg_build(curves, info, &b);
    st = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return st;
}

infl_status infl_sheet_svg_write(infl_ctx *ctx, const char *path, const infl_curve_set *curves) {
    return infl_sheet_svg_write_info(ctx, path, curves, NULL);
}
