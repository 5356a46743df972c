/* fab — G-code for the laser bed (DESIGN §5; ecosystem notes §2). Program shape:
     comments (generator, dialect, bounds, statistics; no $ settings)
     G21 G90 G17 G94 (one word per line), M5, S0, F<feed>, [M8]
     per weld: M5, G0 to its entry, laser on (grbl M4 S / linuxcnc, marlin M3 S),
               G1 through its points (F on the first)
     M5, G0 X0 Y0, [M9], M2
   Numbers are fixed-decimal through infl__format_fixed (never printf %f), so a comma
   locale cannot change the file; every line is checked to be at most 80 characters
   (Grbl's LINE_BUFFER_SIZE). Points outside the bed fail before anything is written. */
#include "fab.h"
#include <math.h>
#include <string.h>

#define INFL__FAB_LINE_MAX 80

double infl__fab_s_value(const infl_toolpath_opts *o) {
    double s_max = o->s_max > 0.0 ? o->s_max : (o->dialect == INFL_GCODE_MARLIN ? 255.0 : 1000.0);
    double s = s_max * o->power_w / o->max_power_w;
    /* whole S values when the scale has at least 100 steps (firmware PWM is coarser),
       else three decimals (Smoothie-like 0..1 scales) */
    return s_max >= 100.0 ? floor(s + 0.5) : floor(s * 1000.0 + 0.5) / 1000.0;
}

typedef struct infl__fab_gw {
    infl__buf buf;
    int dialect, decimals;
    int too_long;
} infl__fab_gw;

static void infl__fab_gline(infl__fab_gw *w, const char *line) {
    size_t n = strlen(line);
    if (n > INFL__FAB_LINE_MAX) { /* never silently: writers below keep lines short */
        w->too_long = 1;
        n = INFL__FAB_LINE_MAX;
    }
    infl__buf_append(&w->buf, line, n);
    infl__buf_append(&w->buf, "\n", 1);
}

/* comment line in the dialect's syntax, cut to the line limit; no parentheses inside */
static void infl__fab_gcomment(infl__fab_gw *w, const char *text) {
    char line[INFL__FAB_LINE_MAX + 1];
    size_t k, n = 0, room = INFL__FAB_LINE_MAX - (w->dialect == INFL_GCODE_LINUXCNC ? 2 : 2);
    line[n++] = w->dialect == INFL_GCODE_LINUXCNC ? '(' : ';';
    if (w->dialect != INFL_GCODE_LINUXCNC) line[n++] = ' ';
    for (k = 0; text[k] && n < room; k++) {
        char c = text[k];
        if (c == '(' || c == ')' || (unsigned char)c >= 0x7f || (unsigned char)c < 0x20) c = ' ';
        if (c == ',') c = ';'; /* no commas anywhere: naive parsers take them for decimal commas */
        line[n++] = c;
    }
    if (w->dialect == INFL_GCODE_LINUXCNC) line[n++] = ')';
    line[n] = 0;
    infl__fab_gline(w, line);
}

static void infl__fab_fix(char *out, size_t cap, double v, int decimals) {
    if (infl__format_fixed(out, cap, v, decimals) < 0) out[0] = 0;
}

static void infl__fab_s_text(char *out, size_t cap, double s) {
    infl__fab_fix(out, cap, s, fabs(s - floor(s + 0.5)) < 1e-9 ? 0 : 3);
}

static void infl__fab_header(infl__fab_gw *w, const infl_toolpath *tp) {
    const infl_toolpath_opts *o = &tp->opts;
    static const char *names[3] = {"grbl", "linuxcnc", "marlin"};
    char a[40], b[40], c[40], d[40], e[40], line[200];
    int32_t k, counts[3] = {0, 0, 0};
    for (k = 0; k < tp->num_paths; k++)
        if (tp->paths[k].kind >= 0 && tp->paths[k].kind <= 2) counts[tp->paths[k].kind]++;
    snprintf(line, sizeof line, "inflatable %s laser welding program, dialect %s", infl_version_string(), names[w->dialect]);
    infl__fab_gcomment(w, line);
    infl__fab_s_text(a, sizeof a, infl__fab_s_value(o));
    infl__fab_fix(b, sizeof b, o->power_w, 3);
    infl__fab_fix(c, sizeof c, o->max_power_w, 3);
    if (w->dialect == INFL_GCODE_GRBL) {
        infl__fab_gcomment(w, "Grbl 1.1 laser mode expected: set $32=1 on the machine, M4 dynamic power");
        infl__fab_s_text(d, sizeof d, o->s_max > 0.0 ? o->s_max : 1000.0);
        snprintf(line, sizeof line, "power S%s = %s W of %s W; $30 must be %s", a, b, c, d);
    } else if (w->dialect == INFL_GCODE_LINUXCNC) {
        infl__fab_gcomment(w, "LinuxCNC: laser on the spindle output, M3 on, M5 off");
        snprintf(line, sizeof line, "power S%s = %s W of %s W", a, b, c);
    } else {
        infl__fab_gcomment(w, "Marlin LASER_FEATURE: M3 on, M5 off; G17 G94 M2 may be reported unknown");
        snprintf(line, sizeof line, "power S%s = %s W of %s W", a, b, c);
    }
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, o->bed_width_mm, 3);
    infl__fab_fix(b, sizeof b, o->bed_height_mm, 3);
    infl__fab_fix(c, sizeof c, o->margin_mm, 3);
    snprintf(line, sizeof line, "units mm, absolute; bed %s x %s mm from X0 Y0; margin %s mm", a, b, c);
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, tp->bounds_mm[0], w->decimals);
    infl__fab_fix(b, sizeof b, tp->bounds_mm[2], w->decimals);
    infl__fab_fix(c, sizeof c, tp->bounds_mm[1], w->decimals);
    infl__fab_fix(d, sizeof d, tp->bounds_mm[3], w->decimals);
    snprintf(line, sizeof line, "bounds X%s..%s Y%s..%s", a, b, c, d);
    infl__fab_gcomment(w, line);
    snprintf(line, sizeof line, "welds %d: outline %d, fuse %d, hole %d; teardrops %d, inlet gaps %d", (int)tp->num_paths,
             (int)counts[0], (int)counts[1], (int)counts[2], (int)tp->num_teardrops, (int)tp->num_inlet_gaps);
    infl__fab_gcomment(w, line);
    snprintf(line, sizeof line, "pruned %d short curves; merged %d pieces; locations: see the report", (int)tp->num_pruned,
             (int)tp->num_merged);
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, tp->weld_length_mm, 1);
    infl__fab_fix(b, sizeof b, tp->travel_length_mm, 1);
    infl__fab_fix(c, sizeof c, tp->estimated_seconds, 1);
    infl__fab_fix(d, sizeof d, o->feed_mm_min, 0);
    infl__fab_fix(e, sizeof e, o->rapid_mm_min, 0);
    snprintf(line, sizeof line, "weld %s mm at F%s, travel %s mm at %s mm/min", a, d, b, e);
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, tp->estimated_seconds / 60.0, 1);
    infl__fab_fix(d, sizeof d, o->weld_width_mm, 3);
    snprintf(line, sizeof line, "estimated %s s = %s min; weld width %s mm", c, a, d);
    infl__fab_gcomment(w, line);
    infl__fab_fix(a, sizeof a, tp->rotation_deg, 3);
    infl__fab_fix(b, sizeof b, tp->offset_mm[0], 3);
    infl__fab_fix(c, sizeof c, tp->offset_mm[1], 3);
    snprintf(line, sizeof line, "placement: sheet rotated %s deg, then moved X%s Y%s", a, b, c);
    infl__fab_gcomment(w, line);
    infl__fab_gline(w, "G21");
    infl__fab_gline(w, "G90");
    infl__fab_gline(w, "G17");
    infl__fab_gline(w, "G94");
    infl__fab_gline(w, "M5");
    infl__fab_gline(w, "S0");
    infl__fab_fix(a, sizeof a, o->feed_mm_min, 0);
    snprintf(line, sizeof line, "F%s", a);
    infl__fab_gline(w, line);
    if (o->air_assist) infl__fab_gline(w, "M8");
}

static void infl__fab_xy(char *line, size_t cap, const char *word, double x, double y, int decimals, const char *tail) {
    char a[40], b[40];
    infl__fab_fix(a, sizeof a, x, decimals);
    infl__fab_fix(b, sizeof b, y, decimals);
    snprintf(line, cap, "%s X%s Y%s%s", word, a, b, tail);
}

static infl_status infl__fab_gcode_build(infl_ctx *ctx, const infl_toolpath *tp, infl__fab_gw *w) {
    const infl_toolpath_opts *o;
    static const char *kinds[3] = {"outline", "fuse", "hole"};
    char line[200], s_text[40], f_text[40], last[96];
    int32_t k, j;
    if (!tp) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "gcode: toolpath is NULL");
    o = &tp->opts;
    if (o->dialect < 0 || o->dialect > 2) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "gcode: dialect %d", o->dialect);
    if (!(o->max_power_w > 0.0) || !(o->power_w >= 0.0) || o->power_w > o->max_power_w || !(o->feed_mm_min > 0.0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "gcode: power %g W of %g W, feed %g mm/min", o->power_w,
                           o->max_power_w, o->feed_mm_min);
    for (k = 0; k < tp->num_paths; k++)
        for (j = 0; j < tp->paths[k].num_points; j++) {
            const double *q = tp->paths[k].points + 2 * j;
            if (!(q[0] >= 0.0 && q[0] <= o->bed_width_mm && q[1] >= 0.0 && q[1] <= o->bed_height_mm))
                return infl__error(ctx, INFL_ERR_OUT_OF_BOUNDS, "gcode: weld %d point %d (%g, %g) is outside the %g x %g mm bed",
                                   (int)k, (int)j, q[0], q[1], o->bed_width_mm, o->bed_height_mm);
        }
    memset(w, 0, sizeof *w);
    infl__buf_init(&w->buf, ctx);
    w->dialect = o->dialect;
    w->decimals = o->decimals >= 0 && o->decimals <= 6 ? o->decimals : 3;
    infl__fab_header(w, tp);
    infl__fab_s_text(s_text, sizeof s_text, infl__fab_s_value(o));
    infl__fab_fix(f_text, sizeof f_text, o->feed_mm_min, 0);
    for (k = 0; k < tp->num_paths; k++) {
        const infl_weld_path *p = &tp->paths[k];
        char a[40];
        int first = 1;
        if (p->num_points < 1) continue;
        infl__fab_fix(a, sizeof a, infl__fab_length(p->points, p->num_points, 0), 1);
        snprintf(line, sizeof line, "weld %d/%d: %s%s, %s mm", (int)(k + 1), (int)tp->num_paths,
                 p->kind >= 0 && p->kind <= 2 ? kinds[p->kind] : "curve", p->closed ? " loop" : "", a);
        infl__fab_gcomment(w, line);
        infl__fab_gline(w, "M5");
        infl__fab_xy(last, sizeof last, "", p->points[0], p->points[1], w->decimals, ""); /* " X.. Y.." */
        snprintf(line, sizeof line, "G0%s", last);
        infl__fab_gline(w, line);
        snprintf(line, sizeof line, "%s S%s", w->dialect == INFL_GCODE_GRBL ? "M4" : "M3", s_text);
        infl__fab_gline(w, line);
        for (j = 1; j < p->num_points; j++) {
            char coords[96];
            infl__fab_xy(coords, sizeof coords, "", p->points[2 * j], p->points[2 * j + 1], w->decimals, "");
            if (strcmp(coords, last) == 0) continue; /* rounds to the current position */
            strcpy(last, coords);
            snprintf(line, sizeof line, "G1%s%s%s", coords, first ? " F" : "", first ? f_text : "");
            infl__fab_gline(w, line);
            first = 0;
        }
    }
    if (tp->num_paths == 0) infl__fab_gcomment(w, "no welds");
    infl__fab_gline(w, "M5");
    infl__fab_xy(line, sizeof line, "G0", 0.0, 0.0, w->decimals, "");
    infl__fab_gline(w, line);
    if (o->air_assist) infl__fab_gline(w, "M9");
    infl__fab_gline(w, "M2");
    if (w->buf.failed) {
        infl__buf_free(&w->buf);
        return infl__no_memory(ctx, "gcode");
    }
    if (w->too_long) {
        infl__buf_free(&w->buf);
        return infl__error(ctx, INFL_ERR_INTERNAL, "gcode: a line exceeded %d characters", INFL__FAB_LINE_MAX);
    }
    return INFL_OK;
}

infl_status infl_toolpath_write_gcode_to(infl_ctx *ctx, const infl_toolpath *tp, infl_write_fn write, void *user) {
    infl__fab_gw w;
    infl_status st;
    if (!write) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "gcode: write callback is NULL");
    if ((st = infl__fab_gcode_build(ctx, tp, &w)) != INFL_OK) return st;
    if (write(user, w.buf.data, w.buf.len) != 0) st = infl__error(ctx, INFL_ERR_IO, "gcode: the write callback failed");
    infl__buf_free(&w.buf);
    return st;
}

infl_status infl_toolpath_write_gcode(infl_ctx *ctx, const char *path, const infl_toolpath *tp) {
    infl__fab_gw w;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "gcode: path is NULL");
    if ((st = infl__fab_gcode_build(ctx, tp, &w)) != INFL_OK) return st;
    st = infl__buf_write_file(&w.buf, path);
    infl__buf_free(&w.buf);
    return st;
}
