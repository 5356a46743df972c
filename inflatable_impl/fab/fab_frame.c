/* fab — the frame program: the head traces the bounding box of the welds with the
   laser off (rapid moves only), so that the operator can check the placement on the
   sheet before welding (the "frame" of laser software; ecosystem notes §5.5). The
   976 nm laser is invisible, so nothing is fired. Same header rules as the weld
   program: G21 G90 G17 G94, M5 before every rapid, home at the end, M2. */
#include "fab.h"
#include <string.h>

static infl_status infl__fab_frame_build(infl_ctx *ctx, const infl_toolpath *tp, infl__fab_gw *w) {
    const infl_toolpath_opts *o;
    char line[200], a[40], b[40], c[40], d[40];
    double corner[5][2];
    int k;
    if (!tp) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "frame: toolpath is NULL");
    o = &tp->opts;
    if (o->dialect < 0 || o->dialect > 2) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "frame: dialect %d", o->dialect);
    if (tp->num_paths > 0 && !(tp->bounds_mm[0] >= 0.0 && tp->bounds_mm[1] >= 0.0 && tp->bounds_mm[2] <= o->bed_width_mm &&
                               tp->bounds_mm[3] <= o->bed_height_mm && tp->bounds_mm[0] <= tp->bounds_mm[2] &&
                               tp->bounds_mm[1] <= tp->bounds_mm[3]))
        return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "frame: bounds %g..%g x %g..%g mm are not inside the %g x %g mm bed",
                           tp->bounds_mm[0], tp->bounds_mm[2], tp->bounds_mm[1], tp->bounds_mm[3], o->bed_width_mm,
                           o->bed_height_mm);
    memset(w, 0, sizeof *w);
    infl__buf_init(&w->buf, ctx);
    w->dialect = o->dialect;
    w->decimals = o->decimals >= 0 && o->decimals <= 6 ? o->decimals : 3;
    snprintf(line, sizeof line, "inflatable %s frame program: the welds' bounding box, laser off", infl_version_string());
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, tp->bounds_mm[0], w->decimals);
    infl__fab_fix(b, sizeof b, tp->bounds_mm[2], w->decimals);
    infl__fab_fix(c, sizeof c, tp->bounds_mm[1], w->decimals);
    infl__fab_fix(d, sizeof d, tp->bounds_mm[3], w->decimals);
    snprintf(line, sizeof line, "bounds X%s..%s Y%s..%s; rapid moves only", a, b, c, d);
    infl__fab_gcomment(w, line);
    infl__fab_gline(w, "G21");
    infl__fab_gline(w, "G90");
    infl__fab_gline(w, "G17");
    infl__fab_gline(w, "G94");
    infl__fab_gline(w, "M5");
    infl__fab_gline(w, "S0");
    if (tp->num_paths > 0) {
        corner[0][0] = tp->bounds_mm[0]; corner[0][1] = tp->bounds_mm[1];
        corner[1][0] = tp->bounds_mm[2]; corner[1][1] = tp->bounds_mm[1];
        corner[2][0] = tp->bounds_mm[2]; corner[2][1] = tp->bounds_mm[3];
        corner[3][0] = tp->bounds_mm[0]; corner[3][1] = tp->bounds_mm[3];
        corner[4][0] = tp->bounds_mm[0]; corner[4][1] = tp->bounds_mm[1];
        for (k = 0; k < 5; k++) {
            infl__fab_gline(w, "M5");
            infl__fab_xy(line, sizeof line, "G0", corner[k][0], corner[k][1], w->decimals, "");
            infl__fab_gline(w, line);
        }
    } else {
        infl__fab_gcomment(w, "no welds");
    }
    infl__fab_gline(w, "M5");
    infl__fab_xy(line, sizeof line, "G0", 0.0, 0.0, w->decimals, "");
    infl__fab_gline(w, line);
    infl__fab_gline(w, "M2");
    if (w->buf.failed) {
        infl__buf_free(&w->buf);
        return infl__no_memory(ctx, "frame");
    }
    return INFL_OK;
}

infl_status infl_toolpath_write_frame_gcode_to(infl_ctx *ctx, const infl_toolpath *tp, infl_write_fn write, void *user) {
    infl__fab_gw w;
    infl_status st;
    if (!write) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "frame: write callback is NULL");
    if ((st = infl__fab_frame_build(ctx, tp, &w)) != INFL_OK) return st;
    if (write(user, w.buf.data, w.buf.len) != 0) st = infl__error(ctx, INFL_ERR_IO, "frame: the write callback failed");
    infl__buf_free(&w.buf);
    return st;
}

infl_status infl_toolpath_write_frame_gcode(infl_ctx *ctx, const char *path, const infl_toolpath *tp) {
    infl__fab_gw w;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "frame: path is NULL");
    if ((st = infl__fab_frame_build(ctx, tp, &w)) != INFL_OK) return st;
    st = infl__buf_write_file(&w.buf, path);
    infl__buf_free(&w.buf);
    return st;
}
