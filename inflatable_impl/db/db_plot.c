/* db — the paper's Fig. 9 panels for one database, as a PNG: reciprocal stretch
   factors (1/s1, 1/s2) with their hull, minimal vs maximal bending stiffness, and
   minimal vs maximal stretching stiffness; points coloured by minimal bending
   stiffness (darker = stiffer), as in the paper. */
#include "db.h"
#include <math.h>
#include <string.h>

#define INFL__DB_PANEL 360
#define INFL__DB_MARGIN 56

typedef struct infl__db_point {
    double x[3], y[3]; /* per panel */
    double shade;      /* minimal bending stiffness */
} infl__db_point;

/* three significant digits, fixed notation for moderate magnitudes */
static void infl__db_label_number(char *buf, size_t cap, double v) {
    double a = fabs(v);
    int decimals;
    if (!isfinite(v)) {
        snprintf(buf, cap, "%s", v != v ? "nan" : v > 0 ? "inf" : "-inf");
        return;
    }
    if (a != 0 && (a < 1e-3 || a >= 1e5)) {
        int e = (int)floor(log10(a));
        char mant[32];
        infl__format_fixed(mant, sizeof mant, v / pow(10.0, e), 2);
        snprintf(buf, cap, "%se%d", mant, e);
        return;
    }
    decimals = a == 0 ? 0 : 2 - (int)floor(log10(a));
    if (decimals < 0) decimals = 0;
    if (decimals > 6) decimals = 6;
    infl__format_fixed(buf, cap, v, decimals);
}

static void infl__db_panel(infl_image *img, int panel, const infl__db_point *pts, int64_t n, const double *hull,
                           int32_t hull_n, const char *xlabel, const char *ylabel, double shade_max) {
    double x0 = INFL__DB_MARGIN + panel * (INFL__DB_PANEL + INFL__DB_MARGIN), y0 = 30;
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY, pad;
    int64_t k;
    char buf[64];
    for (k = 0; k < n; k++) {
        xmin = fmin(xmin, pts[k].x[panel]); xmax = fmax(xmax, pts[k].x[panel]);
        ymin = fmin(ymin, pts[k].y[panel]); ymax = fmax(ymax, pts[k].y[panel]);
    }
    if (hull)
        for (k = 0; k < hull_n; k++) {
            xmin = fmin(xmin, hull[2 * k]); xmax = fmax(xmax, hull[2 * k]);
            ymin = fmin(ymin, hull[2 * k + 1]); ymax = fmax(ymax, hull[2 * k + 1]);
        }
    if (!(xmax > xmin)) { xmin -= 0.5 * fmax(fabs(xmin), 1e-9); xmax += 0.5 * fmax(fabs(xmax), 1e-9) + 1e-12; }
    if (!(ymax > ymin)) { ymin -= 0.5 * fmax(fabs(ymin), 1e-9); ymax += 0.5 * fmax(fabs(ymax), 1e-9) + 1e-12; }
    pad = 0.06;
    { double dx = xmax - xmin, dy = ymax - ymin; xmin -= pad * dx; xmax += pad * dx; ymin -= pad * dy; ymax += pad * dy; }
#define INFL__DB_PX(v) (x0 + ((v) - xmin) / (xmax - xmin) * INFL__DB_PANEL)
#define INFL__DB_PY(v) (y0 + INFL__DB_PANEL - ((v) - ymin) / (ymax - ymin) * INFL__DB_PANEL)
    infl_image_fill_rect(img, x0, y0, x0 + INFL__DB_PANEL, y0 + INFL__DB_PANEL, 0xF7F7F7FFu);
    if (hull && hull_n >= 2) {
        double poly[2 * 256];
        int32_t m = hull_n > 256 ? 256 : hull_n;
        for (k = 0; k < m; k++) { poly[2 * k] = INFL__DB_PX(hull[2 * k]); poly[2 * k + 1] = INFL__DB_PY(hull[2 * k + 1]); }
        for (k = 1; k + 1 < m; k++) {
            double tri[6] = {poly[0], poly[1], poly[2 * k], poly[2 * k + 1], poly[2 * k + 2], poly[2 * k + 3]};
            infl_image_fill_triangle(img, tri, 0xFFD9A040u);
        }
        infl_image_draw_polyline(img, poly, m, 1, 1.5, 0xE08020FFu);
    }
    for (k = 0; k < n; k++) {
        double t = shade_max > 0 ? pts[k].shade / shade_max : 0;
        uint32_t r, g, b;
        if (!(t >= 0)) t = 0;
        if (t > 1) t = 1;
        r = (uint32_t)(200 - 180 * t);
        g = (uint32_t)(215 - 160 * t);
        b = (uint32_t)(255 - 120 * t);
        {
            double cx = INFL__DB_PX(pts[k].x[panel]), cy = INFL__DB_PY(pts[k].y[panel]);
            infl_image_draw_line(img, cx, cy, cx, cy, 6.0, (r << 24) | (g << 16) | (b << 8) | 0xFFu);
        }
    }
    {
        double frame[8] = {x0, y0, x0 + INFL__DB_PANEL, y0, x0 + INFL__DB_PANEL, y0 + INFL__DB_PANEL, x0, y0 + INFL__DB_PANEL};
        infl_image_draw_polyline(img, frame, 4, 1, 1.2, 0x303030FFu);
    }
    infl__db_label_number(buf, sizeof buf, xmin);
    infl__db_draw_text(img, x0, y0 + INFL__DB_PANEL + 6, buf, 1.6, 0x303030FFu);
    infl__db_label_number(buf, sizeof buf, xmax);
    infl__db_draw_text(img, x0 + INFL__DB_PANEL - 9.6 * (double)strlen(buf), y0 + INFL__DB_PANEL + 6, buf, 1.6, 0x303030FFu);
    infl__db_draw_text(img, x0 + INFL__DB_PANEL / 2.0 - 4.8 * (double)strlen(xlabel), y0 + INFL__DB_PANEL + 24, xlabel, 2.0, 0x101010FFu);
    infl__db_label_number(buf, sizeof buf, ymin);
    infl__db_draw_text(img, x0 - 9.6 * (double)strlen(buf) - 4, y0 + INFL__DB_PANEL - 12, buf, 1.6, 0x303030FFu);
    infl__db_label_number(buf, sizeof buf, ymax);
    infl__db_draw_text(img, x0 - 9.6 * (double)strlen(buf) - 4, y0, buf, 1.6, 0x303030FFu);
    infl__db_draw_text(img, x0 + 6, y0 + 6, ylabel, 2.0, 0x101010FFu);
#undef INFL__DB_PX
#undef INFL__DB_PY
}

infl_status infl_database_plot(infl_ctx *ctx, const infl_database *db, const char *png_path) {
    infl__db_point *pts;
    double *hull_in, *hull;
    int64_t k, n = 0;
    int32_t hull_n;
    double shade_max = 0;
    infl_image img;
    infl_status st;
    if (!ctx || !db || !png_path || !db->samples) return INFL_ERR_INVALID_ARGUMENT;
    pts = INFL__NEW(ctx, infl__db_point, db->num_samples);
    hull_in = INFL__NEW(ctx, double, 2 * (size_t)db->num_samples);
    hull = INFL__NEW(ctx, double, 2 * (size_t)db->num_samples);
    if (!pts || !hull_in || !hull) {
        st = infl__no_memory(ctx, png_path);
        goto done;
    }
    for (k = 0; k < db->num_samples; k++) {
        const infl_db_sample *s = &db->samples[k];
        double q5[5], cs9[9], kbmin = INFINITY, kbmax = -INFINITY, ksmin = INFINITY, ksmax = -INFINITY;
        int a;
        /* usable samples only: non-planar ones may have no stiffnesses (NaN), and the
           design uses neither (as the material model) */
        if ((s->flags & (INFL_DB_FAILED | INFL_DB_MISSING)) || !(s->flags & INFL_DB_PLANAR)) continue;
        q5[0] = s->q[0]; q5[1] = 0; q5[2] = s->q[1]; q5[3] = 0; q5[4] = s->q[2];
        memset(cs9, 0, sizeof cs9);
        cs9[0] = s->cs[0]; cs9[4] = s->cs[1]; cs9[1] = cs9[3] = s->cs[2]; cs9[8] = s->cs[3];
        for (a = 0; a < 360; a++) {
            double ang = 3.141592653589793 * a / 360.0;
            double kb = infl_homog_bending_stiffness(q5, ang), ks = infl_homog_stretching_stiffness(cs9, ang);
            kbmin = fmin(kbmin, kb); kbmax = fmax(kbmax, kb);
            ksmin = fmin(ksmin, ks); ksmax = fmax(ksmax, ks);
        }
        if (!(isfinite(kbmin) && isfinite(kbmax) && isfinite(ksmin) && isfinite(ksmax) && s->s[0] > 0 &&
              s->s[1] > 0))
            continue;
        pts[n].x[0] = 1.0 / s->s[0]; pts[n].y[0] = 1.0 / s->s[1];
        pts[n].x[1] = kbmin; pts[n].y[1] = kbmax;
        pts[n].x[2] = ksmin; pts[n].y[2] = ksmax;
        pts[n].shade = kbmin;
        hull_in[2 * n] = pts[n].x[0];
        hull_in[2 * n + 1] = pts[n].y[0];
        if (kbmin > shade_max) shade_max = kbmin;
        n++;
    }
    if (n == 0) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database plot: '%s' has no solved planar sample",
                         db->family);
        goto done;
    }
    hull_n = infl_convex_hull_2d(ctx, hull_in, (int32_t)n, hull);
    st = infl_image_create(ctx, 3 * (INFL__DB_PANEL + INFL__DB_MARGIN) + 20, INFL__DB_PANEL + 90, 0xFFFFFFFFu, &img);
    if (st != INFL_OK) goto done;
    infl__db_panel(&img, 0, pts, n, hull, hull_n > 0 ? hull_n : 0, "1/s1", "1/s2", shade_max);
    infl__db_panel(&img, 1, pts, n, NULL, 0, "min kb", "max kb", shade_max);
    infl__db_panel(&img, 2, pts, n, NULL, 0, "min ks", "max ks", shade_max);
    {
        char title[96];
        snprintf(title, sizeof title, "%s: %lld of %lld samples planar", db->family, (long long)n,
                 (long long)db->num_samples);
        infl__db_draw_text(&img, INFL__DB_MARGIN, 8, title, 2.0, 0x101010FFu);
    }
    st = infl_image_write_png(ctx, png_path, &img);
    infl_image_free(ctx, &img);
done:
    infl__free(ctx, pts);
    infl__free(ctx, hull_in);
    infl__free(ctx, hull);
    return st;
}
