/* geom/svg_read.c — the SVG sheet reader (DESIGN §4): millimetres, viewBox in mm
   (unitless = mm; width/height in mm, cm, in, pt, pc, px rescale the viewBox);
   <polyline>, <polygon>, <path> (M L H V Z absolute and relative; C S Q T curves
   flattened; A is refused with an error naming the element), <line>, <rect>,
   <circle>, <ellipse>; transforms (matrix, translate, scale, rotate, skewX, skewY)
   on elements and nested groups; class="outline" | "fuse" | "hole" (other
   elements are ignored). Coordinates are kept as written (SVG's y-down frame).
   Outlines and holes must be closed, non-degenerate and not self-intersecting
   (INFL_ERR_PARSE naming the file, line and element). */
#include <math.h>
#include <string.h>

#define INFL__SVG_MAX_POINTS 20000000
#define INFL__SVG_MAX_DEPTH 256
#define INFL__SVG_CURVE_STEPS 16

typedef struct infl__svg {
    infl_ctx *ctx;
    const char *text, *end, *name;
    const char *p;
    int line;
    /* output */
    infl_curve *curves;
    size_t cap_curves;
    int32_t num_curves;
    int32_t *lines;
    size_t cap_lines;
    int64_t total_points;
    /* current element */
    const char *elem;
    int elem_line;
    char elem_buf[40];
    /* current curve points */
    double *pts;
    size_t cap_pts, npts;
    /* simulation hints of the root element (infl_sheet_info) */
    infl_sheet_info info;
} infl__svg;

typedef struct infl__svg_attr { const char *name, *value; size_t nlen, vlen; } infl__svg_attr;

static infl_status infl__svg_err(infl__svg *s, const char *msg, const char *detail) {
    return infl__error(s->ctx, INFL_ERR_PARSE, "%s:%d: <%s>: %s%s%s", s->name, s->elem_line, s->elem ? s->elem : "svg",
                       msg, detail ? " " : "", detail ? detail : "");
}

static void infl__svg_mat_mul(const double *a, const double *b, double *out) {
    /* [a0 a2 a4; a1 a3 a5] * [b...] */
    double r[6];
    r[0] = a[0] * b[0] + a[2] * b[1];
    r[1] = a[1] * b[0] + a[3] * b[1];
    r[2] = a[0] * b[2] + a[2] * b[3];
    r[3] = a[1] * b[2] + a[3] * b[3];
    r[4] = a[0] * b[4] + a[2] * b[5] + a[4];
    r[5] = a[1] * b[4] + a[3] * b[5] + a[5];
    memcpy(out, r, sizeof r);
}

static const char *infl__svg_skip_sep(const char *p, const char *e) {
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == ',')) p++;
    return p;
}

/* parse up to max numbers; returns count, or -1 on junk */
static int infl__svg_numbers(const char **pp, const char *e, double *out, int max) {
    int n = 0;
    const char *p = *pp;
    while (n < max) {
        size_t k;
        p = infl__svg_skip_sep(p, e);
        if (p >= e) break;
        k = infl__parse_double(p, e, out + n);
        if (k == 0) break;
        if (!isfinite(out[n])) return -1;
        p += k;
        n++;
    }
    *pp = p;
    return n;
}

static infl_status infl__svg_transform(infl__svg *s, const char *v, size_t len, double *m) {
    const char *p = v, *e = v + len;
    for (;;) {
        const char *nm;
        size_t nl;
        double a[6], t[6] = {1, 0, 0, 1, 0, 0};
        int n;
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == ',')) p++;
        if (p >= e) return INFL_OK;
        nm = p;
        while (p < e && ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z'))) p++;
        nl = (size_t)(p - nm);
        while (p < e && (*p == ' ' || *p == '\t')) p++;
        if (p >= e || *p != '(') return infl__svg_err(s, "bad transform attribute", NULL);
        p++;
        n = infl__svg_numbers(&p, e, a, 6);
        p = infl__svg_skip_sep(p, e);
        if (n < 0 || p >= e || *p != ')') return infl__svg_err(s, "bad transform arguments", NULL);
        p++;
        if (nl == 6 && !strncmp(nm, "matrix", 6) && n == 6) memcpy(t, a, sizeof t);
        else if (nl == 9 && !strncmp(nm, "translate", 9) && (n == 1 || n == 2)) { t[4] = a[0]; t[5] = n == 2 ? a[1] : 0; }
        else if (nl == 5 && !strncmp(nm, "scale", 5) && (n == 1 || n == 2)) { t[0] = a[0]; t[3] = n == 2 ? a[1] : a[0]; }
        else if (nl == 6 && !strncmp(nm, "rotate", 6) && (n == 1 || n == 3)) {
            double r = a[0] * 3.14159265358979323846 / 180.0, c = cos(r), sn = sin(r);
            double cx = n == 3 ? a[1] : 0, cy = n == 3 ? a[2] : 0;
            t[0] = c; t[1] = sn; t[2] = -sn; t[3] = c;
            t[4] = cx - c * cx + sn * cy;
            t[5] = cy - sn * cx - c * cy;
        } else if (nl == 5 && !strncmp(nm, "skewX", 5) && n == 1) t[2] = tan(a[0] * 3.14159265358979323846 / 180.0);
        else if (nl == 5 && !strncmp(nm, "skewY", 5) && n == 1) t[1] = tan(a[0] * 3.14159265358979323846 / 180.0);
        else return infl__svg_err(s, "unknown transform or wrong argument count", NULL);
        infl__svg_mat_mul(m, t, m);
    }
}

static int infl__svg_add_point(infl__svg *s, const double *m, double x, double y) {
    double X = m[0] * x + m[2] * y + m[4], Y = m[1] * x + m[3] * y + m[5];
    if (!isfinite(X) || !isfinite(Y) || fabs(X) > 1e12 || fabs(Y) > 1e12) return -1;
    if (s->total_points >= INFL__SVG_MAX_POINTS) return -2;
    if (!infl__grow(s->ctx, (void **)&s->pts, 2 * sizeof(double), &s->cap_pts, s->npts + 1)) return 0;
    s->pts[2 * s->npts] = X;
    s->pts[2 * s->npts + 1] = Y;
    s->npts++;
    s->total_points++;
    return 1;
}

static infl_status infl__svg_point(infl__svg *s, const double *m, double x, double y) {
    int r = infl__svg_add_point(s, m, x, y);
    if (r == 1) return INFL_OK;
    if (r == 0) return infl__no_memory(s->ctx, "SVG points");
    if (r == -2) return infl__svg_err(s, "too many points in the file", NULL);
    return infl__svg_err(s, "coordinate out of range", NULL);
}

/* finish the current point list as a curve */
static infl_status infl__svg_emit(infl__svg *s, int kind, int closed) {
    infl_curve *c;
    size_t n = s->npts;
    if (n == 0) return INFL_OK;
    /* drop consecutive repeated points */
    {
        size_t i, u = 1;
        for (i = 1; i < n; i++)
            if (s->pts[2 * i] != s->pts[2 * u - 2] || s->pts[2 * i + 1] != s->pts[2 * u - 1]) {
                s->pts[2 * u] = s->pts[2 * i];
                s->pts[2 * u + 1] = s->pts[2 * i + 1];
                u++;
            }
        n = u;
    }
    /* closed: drop a repeated last point */
    if (n >= 3 && s->pts[2 * n - 2] == s->pts[0] && s->pts[2 * n - 1] == s->pts[1]) {
        n--;
        closed = 1;
    }
    if ((size_t)s->num_curves + 1 > s->cap_curves) {
        size_t cap = s->cap_curves;
        if (!infl__grow(s->ctx, (void **)&s->curves, sizeof(infl_curve), &cap, (size_t)s->num_curves + 1))
            return infl__no_memory(s->ctx, "SVG curves");
        s->cap_curves = cap;
    }
    if (!infl__grow(s->ctx, (void **)&s->lines, sizeof(int32_t), &s->cap_lines, (size_t)s->num_curves + 1))
        return infl__no_memory(s->ctx, "SVG curves");
    c = s->curves + s->num_curves;
    memset(c, 0, sizeof *c);
    c->kind = kind;
    c->closed = closed;
    c->num_points = (int32_t)n;
    c->points = INFL__NEW(s->ctx, double, 2 * n);
    if (!c->points) return infl__no_memory(s->ctx, "SVG curves");
    memcpy(c->points, s->pts, 2 * n * sizeof(double));
    s->lines[s->num_curves] = s->elem_line;
    s->num_curves++;
    s->npts = 0;
    return INFL_OK;
}

static infl_status infl__svg_points_attr(infl__svg *s, const infl__svg_attr *a, const double *m, int kind, int closed) {
    const char *p = a->value, *e = a->value + a->vlen;
    double xy[2];
    infl_status st;
    s->npts = 0;
    for (;;) {
        int n = infl__svg_numbers(&p, e, xy, 2);
        if (n < 0) return infl__svg_err(s, "bad number in points", NULL);
        if (n == 0) break;
        if (n == 1) return infl__svg_err(s, "odd number of coordinates in points", NULL);
        st = infl__svg_point(s, m, xy[0], xy[1]);
        if (st) return st;
    }
    p = infl__svg_skip_sep(p, e);
    if (p < e) return infl__svg_err(s, "unexpected character in points:", NULL);
    return infl__svg_emit(s, kind, closed);
}

static infl_status infl__svg_path(infl__svg *s, const infl__svg_attr *a, const double *m, int kind) {
    const char *p = a->value, *e = a->value + a->vlen;
    double cx = 0, cy = 0, sx = 0, sy = 0, lcx = 0, lcy = 0; /* current, subpath start, last control */
    char cmd = 0, prev = 0;
    infl_status st;
    int have = 0;
    s->npts = 0;
    for (;;) {
        double v[6];
        int need, n, rel, k;
        char c0;
        p = infl__svg_skip_sep(p, e);
        if (p >= e) break;
        if ((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z')) {
            cmd = *p++;
            if (cmd == 'Z' || cmd == 'z') {
                if (have) {
                    st = infl__svg_emit(s, kind, 1);
                    if (st) return st;
                }
                have = 0;
                cx = sx;
                cy = sy;
                prev = 'Z';
                continue;
            }
        } else if (!cmd) {
            return infl__svg_err(s, "path data must begin with a command", NULL);
        }
        rel = cmd >= 'a';
        c0 = (char)(cmd | 32);
        switch (cmd | 32) {
        case 'm': case 'l': case 't': need = 2; break;
        case 'h': case 'v': need = 1; break;
        case 'c': need = 6; break;
        case 's': case 'q': need = 4; break;
        case 'a': return infl__svg_err(s, "path arc command A is not supported (convert arcs to lines or curves)", NULL);
        default: {
            char d[2] = {cmd, 0};
            return infl__svg_err(s, "unknown path command", d);
        }
        }
        n = infl__svg_numbers(&p, e, v, need);
        if (n < 0 || n != need) return infl__svg_err(s, "wrong number of path coordinates", NULL);
        if (rel) {
            switch (cmd | 32) {
            case 'h': v[0] += cx; break;
            case 'v': v[0] += cy; break;
            default: for (k = 0; k < need; k += 2) { v[k] += cx; v[k + 1] += cy; }
            }
        }
        switch (cmd | 32) {
        case 'm':
            if (have && s->npts > 0) { st = infl__svg_emit(s, kind, 0); if (st) return st; }
            s->npts = 0;
            cx = sx = v[0];
            cy = sy = v[1];
            st = infl__svg_point(s, m, cx, cy);
            if (st) return st;
            have = 1;
            cmd = rel ? 'l' : 'L'; /* further pairs are line-tos */
            break;
        case 'l': cx = v[0]; cy = v[1]; break;
        case 'h': cx = v[0]; break;
        case 'v': cy = v[0]; break;
        default: {
            /* Bezier curves, flattened in INFL__SVG_CURVE_STEPS pieces */
            double P0x = cx, P0y = cy, c1x, c1y, c2x, c2y, ex, ey;
            int cubic = (cmd | 32) == 'c' || (cmd | 32) == 's', j;
            char pl = (char)(prev | 32);
            if ((cmd | 32) == 'c') { c1x = v[0]; c1y = v[1]; c2x = v[2]; c2y = v[3]; ex = v[4]; ey = v[5]; }
            else if ((cmd | 32) == 's') {
                c1x = (pl == 'c' || pl == 's') ? 2 * cx - lcx : cx;
                c1y = (pl == 'c' || pl == 's') ? 2 * cy - lcy : cy;
                c2x = v[0]; c2y = v[1]; ex = v[2]; ey = v[3];
            } else if ((cmd | 32) == 'q') { c1x = v[0]; c1y = v[1]; c2x = c1x; c2y = c1y; ex = v[2]; ey = v[3]; }
            else {
                c1x = (pl == 'q' || pl == 't') ? 2 * cx - lcx : cx;
                c1y = (pl == 'q' || pl == 't') ? 2 * cy - lcy : cy;
                c2x = c1x; c2y = c1y; ex = v[0]; ey = v[1];
            }
            if (!have) { st = infl__svg_point(s, m, cx, cy); if (st) return st; have = 1; }
            for (j = 1; j <= INFL__SVG_CURVE_STEPS; j++) {
                double t = (double)j / INFL__SVG_CURVE_STEPS, u = 1 - t, x, y;
                if (cubic) {
                    x = u * u * u * P0x + 3 * u * u * t * c1x + 3 * u * t * t * c2x + t * t * t * ex;
                    y = u * u * u * P0y + 3 * u * u * t * c1y + 3 * u * t * t * c2y + t * t * t * ey;
                } else {
                    x = u * u * P0x + 2 * u * t * c1x + t * t * ex;
                    y = u * u * P0y + 2 * u * t * c1y + t * t * ey;
                }
                if (j == INFL__SVG_CURVE_STEPS) { x = ex; y = ey; }
                st = infl__svg_point(s, m, x, y);
                if (st) return st;
            }
            lcx = c2x;
            lcy = c2y;
            cx = ex;
            cy = ey;
            prev = cmd;
            continue;
        }
        }
        if (c0 == 'l' || c0 == 'h' || c0 == 'v') {
            if (!have) { st = infl__svg_point(s, m, sx, sy); if (st) return st; have = 1; }
            st = infl__svg_point(s, m, cx, cy);
            if (st) return st;
        }
        prev = cmd;
        lcx = cx;
        lcy = cy;
    }
    if (have && s->npts > 0) return infl__svg_emit(s, kind, 0);
    return INFL_OK;
}

static int infl__svg_attr_is(const infl__svg_attr *a, const char *name) {
    return a->nlen == strlen(name) && !strncmp(a->name, name, a->nlen);
}
static const infl__svg_attr *infl__svg_find(const infl__svg_attr *at, int n, const char *name) {
    int i;
    for (i = 0; i < n; i++)
        if (infl__svg_attr_is(at + i, name)) return at + i;
    return NULL;
}
static int infl__svg_num_attr(const infl__svg_attr *a, double *v) {
    const char *p;
    if (!a) return 0;
    p = a->value;
    return infl__svg_numbers(&p, a->value + a->vlen, v, 1) == 1;
}
/* length with unit, in mm; 0 if absent/unparseable */
static double infl__svg_length_mm(const infl__svg_attr *a) {
    double v;
    const char *p, *e;
    size_t k;
    if (!a) return 0;
    p = infl__svg_skip_sep(a->value, a->value + a->vlen);
    e = a->value + a->vlen;
    k = infl__parse_double(p, e, &v);
    if (!k || !isfinite(v) || v <= 0) return 0;
    p += k;
    if (p + 2 <= e && !strncmp(p, "mm", 2)) return v;
    if (p + 2 <= e && !strncmp(p, "cm", 2)) return 10 * v;
    if (p + 2 <= e && !strncmp(p, "in", 2)) return 25.4 * v;
    if (p + 2 <= e && !strncmp(p, "pt", 2)) return 25.4 / 72 * v;
    if (p + 2 <= e && !strncmp(p, "pc", 2)) return 25.4 / 6 * v;
    if (p + 2 <= e && !strncmp(p, "px", 2)) return 25.4 / 96 * v;
    if (p + 1 <= e && *p == '%') return 0;
    return v; /* unitless = mm */
}

static int infl__svg_class_kind(const infl__svg_attr *a) {
    const char *p, *e;
    if (!a) return -1;
    p = a->value;
    e = a->value + a->vlen;
    while (p < e) {
        const char *w;
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) p++;
        w = p;
        while (p < e && !(*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) p++;
        if (p - w == 7 && !strncmp(w, "outline", 7)) return INFL_CURVE_OUTLINE;
        if (p - w == 4 && !strncmp(w, "fuse", 4)) return INFL_CURVE_FUSE;
        if (p - w == 4 && !strncmp(w, "hole", 4)) return INFL_CURVE_HOLE;
    }
    return -1;
}

static infl_status infl__svg_shape(infl__svg *s, const char *nm, size_t nl, const infl__svg_attr *at, int na,
                                   const double *m) {
    int kind = infl__svg_class_kind(infl__svg_find(at, na, "class"));
    infl_status st;
    double mm[6];
    const infl__svg_attr *tr = infl__svg_find(at, na, "transform");
    if (kind < 0) return INFL_OK;
    memcpy(mm, m, sizeof mm);
    if (tr && (st = infl__svg_transform(s, tr->value, tr->vlen, mm)) != INFL_OK) return st;
    if ((nl == 8 && !strncmp(nm, "polyline", 8)) || (nl == 7 && !strncmp(nm, "polygon", 7))) {
        const infl__svg_attr *pa = infl__svg_find(at, na, "points");
        if (!pa) return infl__svg_err(s, "missing points attribute", NULL);
        return infl__svg_points_attr(s, pa, mm, kind, nl == 7);
    }
    if (nl == 4 && !strncmp(nm, "path", 4)) {
        const infl__svg_attr *d = infl__svg_find(at, na, "d");
        if (!d) return infl__svg_err(s, "missing d attribute", NULL);
        return infl__svg_path(s, d, mm, kind);
    }
    if (nl == 4 && !strncmp(nm, "line", 4)) {
        double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
        infl__svg_num_attr(infl__svg_find(at, na, "x1"), &x1);
        infl__svg_num_attr(infl__svg_find(at, na, "y1"), &y1);
        infl__svg_num_attr(infl__svg_find(at, na, "x2"), &x2);
        infl__svg_num_attr(infl__svg_find(at, na, "y2"), &y2);
        s->npts = 0;
        if ((st = infl__svg_point(s, mm, x1, y1)) || (st = infl__svg_point(s, mm, x2, y2))) return st;
        return infl__svg_emit(s, kind, 0);
    }
    if (nl == 4 && !strncmp(nm, "rect", 4)) {
        double x = 0, y = 0, w = 0, h = 0;
        infl__svg_num_attr(infl__svg_find(at, na, "x"), &x);
        infl__svg_num_attr(infl__svg_find(at, na, "y"), &y);
        if (!infl__svg_num_attr(infl__svg_find(at, na, "width"), &w) || !infl__svg_num_attr(infl__svg_find(at, na, "height"), &h) ||
            !(w > 0) || !(h > 0))
            return infl__svg_err(s, "rect needs positive width and height", NULL);
        s->npts = 0;
        if ((st = infl__svg_point(s, mm, x, y)) || (st = infl__svg_point(s, mm, x + w, y)) ||
            (st = infl__svg_point(s, mm, x + w, y + h)) || (st = infl__svg_point(s, mm, x, y + h)))
            return st;
        return infl__svg_emit(s, kind, 1);
    }
    if ((nl == 6 && !strncmp(nm, "circle", 6)) || (nl == 7 && !strncmp(nm, "ellipse", 7))) {
        double cx = 0, cy = 0, rx = 0, ry = 0;
        int i, n;
        infl__svg_num_attr(infl__svg_find(at, na, "cx"), &cx);
        infl__svg_num_attr(infl__svg_find(at, na, "cy"), &cy);
        if (nl == 6) { infl__svg_num_attr(infl__svg_find(at, na, "r"), &rx); ry = rx; }
        else { infl__svg_num_attr(infl__svg_find(at, na, "rx"), &rx); infl__svg_num_attr(infl__svg_find(at, na, "ry"), &ry); }
        if (!(rx > 0) || !(ry > 0) || rx > 1e9 || ry > 1e9) return infl__svg_err(s, "circle/ellipse needs a positive radius", NULL);
        n = 64;
        s->npts = 0;
        for (i = 0; i < n; i++) {
            double t = 6.283185307179586 * i / n;
            if ((st = infl__svg_point(s, mm, cx + rx * cos(t), cy + ry * sin(t)))) return st;
        }
        return infl__svg_emit(s, kind, 1);
    }
    return infl__svg_err(s, "class outline/fuse/hole on an element that is not a shape", NULL);
}

/* tokenizer */
static infl_status infl__svg_run(infl__svg *s) {
    double stack[INFL__SVG_MAX_DEPTH][6];
    int depth = 0, seen_svg = 0;
    infl__svg_attr at[64];
    const char *p = s->text, *e = s->end;
    stack[0][0] = 1; stack[0][1] = 0; stack[0][2] = 0; stack[0][3] = 1; stack[0][4] = 0; stack[0][5] = 0;
    s->line = 1;
    while (p < e) {
        const char *nm;
        size_t nl;
        int na = 0, closing = 0, selfclose = 0;
        if (*p != '<') { if (*p == '\n') s->line++; p++; continue; }
        s->elem = NULL;
        s->elem_line = s->line;
        if (p + 4 <= e && !strncmp(p, "<!--", 4)) {
            const char *q = p + 4;
            while (q + 3 <= e && strncmp(q, "-->", 3)) { if (*q == '\n') s->line++; q++; }
            if (q + 3 > e) return infl__svg_err(s, "unterminated comment", NULL);
            p = q + 3;
            continue;
        }
        if (p + 2 <= e && (p[1] == '?' || p[1] == '!')) {
            const char *q = p + 2;
            if (p + 9 <= e && !strncmp(p, "<![CDATA[", 9)) {
                while (q + 3 <= e && strncmp(q, "]]>", 3)) { if (*q == '\n') s->line++; q++; }
                if (q + 3 > e) return infl__svg_err(s, "unterminated CDATA", NULL);
                p = q + 3;
                continue;
            }
            while (q < e && *q != '>') { if (*q == '\n') s->line++; q++; }
            if (q >= e) return infl__svg_err(s, "unterminated declaration", NULL);
            p = q + 1;
            continue;
        }
        p++;
        if (p < e && *p == '/') { closing = 1; p++; }
        nm = p;
        while (p < e && (((*p | 32) >= 'a' && (*p | 32) <= 'z') || (*p >= '0' && *p <= '9') || *p == ':' || *p == '-' || *p == '_' || *p == '.')) p++;
        nl = (size_t)(p - nm);
        if (nl == 0) return infl__svg_err(s, "malformed tag", NULL);
        {
            size_t cl = nl < sizeof s->elem_buf - 1 ? nl : sizeof s->elem_buf - 1;
            memcpy(s->elem_buf, nm, cl);
            s->elem_buf[cl] = 0;
            s->elem = s->elem_buf;
        }
        /* attributes */
        for (;;) {
            const char *an;
            char q;
            while (p < e && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) { if (*p == '\n') s->line++; p++; }
            if (p >= e) return infl__svg_err(s, "unterminated tag", NULL);
            if (*p == '>') { p++; break; }
            if (*p == '/' && p + 1 < e && p[1] == '>') { selfclose = 1; p += 2; break; }
            an = p;
            while (p < e && *p != '=' && *p != ' ' && *p != '>' && *p != '/' && *p != '\t' && *p != '\n' && *p != '\r') p++;
            if (p == an) return infl__svg_err(s, "malformed attribute", NULL);
            if (na < 64) { at[na].name = an; at[na].nlen = (size_t)(p - an); }
            while (p < e && (*p == ' ' || *p == '\t')) p++;
            if (p >= e || *p != '=') return infl__svg_err(s, "attribute without a value", NULL);
            p++;
            while (p < e && (*p == ' ' || *p == '\t')) p++;
            if (p >= e || (*p != '"' && *p != '\'')) return infl__svg_err(s, "attribute value not quoted", NULL);
            q = *p++;
            if (na < 64) at[na].value = p;
            while (p < e && *p != q) { if (*p == '\n') s->line++; p++; }
            if (p >= e) return infl__svg_err(s, "unterminated attribute value", NULL);
            if (na < 64) { at[na].vlen = (size_t)(p - at[na].value); na++; }
            p++;
        }
        if (closing) {
            if ((nl == 1 && *nm == 'g') || (nl == 1 && *nm == 'a') || (nl == 3 && !strncmp(nm, "svg", 3))) {
                if (depth > 0) depth--;
            }
            continue;
        }
        if (nl == 3 && !strncmp(nm, "svg", 3) && !seen_svg) {
            /* root viewport: width/height in mm over the viewBox */
            const infl__svg_attr *vb = infl__svg_find(at, na, "viewBox");
            double v[4], W = infl__svg_length_mm(infl__svg_find(at, na, "width")),
                         H = infl__svg_length_mm(infl__svg_find(at, na, "height"));
            double m[6] = {1, 0, 0, 1, 0, 0};
            seen_svg = 1;
            {
                /* simulation hints (positive numbers) */
                static const char *const hint[3] = {"data-max-edge-mm", "data-merge-tol-mm", "data-pressure-kpa"};
                double *slot[3] = {&s->info.max_edge_mm, &s->info.merge_tol_mm, &s->info.pressure_kpa};
                for (int k = 0; k < 3; k++) {
                    const infl__svg_attr *ha = infl__svg_find(at, na, hint[k]);
                    if (!ha) continue;
                    if (!infl__svg_num_attr(ha, slot[k]) || !(*slot[k] > 0) || !isfinite(*slot[k]))
                        return infl__svg_err(s, "attribute wants a positive number:", hint[k]);
                }
            }
            if (vb) {
                const char *q = vb->value;
                if (infl__svg_numbers(&q, vb->value + vb->vlen, v, 4) != 4 || !(v[2] > 0) || !(v[3] > 0))
                    return infl__svg_err(s, "bad viewBox", NULL);
                if (W > 0) { m[0] = W / v[2]; m[3] = H > 0 ? H / v[3] : m[0]; }
                m[4] = -v[0] * m[0];
                m[5] = -v[1] * m[3];
            }
            if (depth + 1 >= INFL__SVG_MAX_DEPTH) return infl__svg_err(s, "nesting too deep", NULL);
            infl__svg_mat_mul(stack[depth], m, stack[depth + 1]);
            if (!selfclose) depth++;
            continue;
        }
        if ((nl == 1 && (*nm == 'g' || *nm == 'a')) || (nl == 3 && !strncmp(nm, "svg", 3))) {
            const infl__svg_attr *tr = infl__svg_find(at, na, "transform");
            infl_status st;
            if (selfclose) continue;
            if (depth + 1 >= INFL__SVG_MAX_DEPTH) return infl__svg_err(s, "nesting too deep", NULL);
            memcpy(stack[depth + 1], stack[depth], sizeof stack[0]);
            if (tr && (st = infl__svg_transform(s, tr->value, tr->vlen, stack[depth + 1])) != INFL_OK) return st;
            depth++;
            continue;
        }
        {
            infl_status st = infl__svg_shape(s, nm, nl, at, na, stack[depth]);
            if (st) return st;
        }
    }
    if (!seen_svg) {
        s->elem = NULL;
        s->elem_line = s->line;
        return infl__error(s->ctx, INFL_ERR_PARSE, "%s: no <svg> element", s->name);
    }
    return INFL_OK;
}

/* self-intersection of closed curve c (sweep over x-sorted segments) */
typedef struct infl__svg_seg { double x0, x1; int32_t i; } infl__svg_seg;
static int infl__svg_cmp_seg(const void *a, const void *b) {
    double x = ((const infl__svg_seg *)a)->x0, y = ((const infl__svg_seg *)b)->x0;
    return x < y ? -1 : x > y;
}
static int infl__svg_self_intersects(infl_ctx *ctx, const infl_curve *c, int32_t *where) {
    int32_t n = c->num_points, i, j;
    int64_t work = 0;
    infl__svg_seg *S = INFL__NEW(ctx, infl__svg_seg, n);
    if (!S) return -1;
    for (i = 0; i < n; i++) {
        const double *a = c->points + 2 * i, *b = c->points + 2 * ((i + 1) % n);
        S[i].x0 = fmin(a[0], b[0]);
        S[i].x1 = fmax(a[0], b[0]);
        S[i].i = i;
    }
    qsort(S, (size_t)n, sizeof *S, infl__svg_cmp_seg);
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n && S[j].x0 <= S[i].x1; j++) {
            /* bounded work: pathological curves (all edges overlapping in x) are not fully checked */
            if (++work > 50000000) { infl__free(ctx, S); return 0; }
            int32_t p = S[i].i, q = S[j].i, r;
            const double *a = c->points + 2 * p, *b = c->points + 2 * ((p + 1) % n);
            const double *d = c->points + 2 * q, *f = c->points + 2 * ((q + 1) % n);
            r = infl__segment_intersect(a, b, d, f, NULL);
            if (!r) continue;
            if ((q + 1) % n == p || (p + 1) % n == q) {
                /* neighbours share an end point: only a collinear fold-back counts */
                if (r == 2) { *where = p < q ? p : q; infl__free(ctx, S); return 1; }
                continue;
            }
            *where = p < q ? p : q;
            infl__free(ctx, S);
            return 1;
        }
    infl__free(ctx, S);
    return 0;
}

infl_status infl__sheet_check(infl_ctx *ctx, const infl_curve_set *cs, const char *name, const int32_t *lines) {
    int32_t k;
    for (k = 0; k < cs->num_curves; k++) {
        const infl_curve *c = cs->curves + k;
        int line = lines ? lines[k] : 0;
        const char *what = c->kind == INFL_CURVE_OUTLINE ? "outline" : c->kind == INFL_CURVE_HOLE ? "hole" : "fuse";
        int32_t where = 0, i;
        for (i = 0; i < 2 * c->num_points; i++)
            if (!isfinite(c->points[i]))
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: %s curve %d has a non-finite coordinate", name, line, what, (int)k);
        if (c->kind == INFL_CURVE_FUSE) {
            if (c->num_points < 2)
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: fuse curve %d has fewer than 2 points", name, line, (int)k);
            continue;
        }
        if (c->kind != INFL_CURVE_OUTLINE && c->kind != INFL_CURVE_HOLE)
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: curve %d has unknown kind %d", name, line, (int)k, (int)c->kind);
        if (!c->closed)
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: %s curve %d is not closed (use <polygon> or a path ending in Z)",
                               name, line, what, (int)k);
        if (c->num_points < 3)
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: %s curve %d has fewer than 3 points", name, line, what, (int)k);
        {
            int r = infl__svg_self_intersects(ctx, c, &where);
            if (r < 0) return infl__no_memory(ctx, "sheet check");
            if (r)
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: %s curve %d intersects itself near point %d (%g, %g)", name,
                                   line, what, (int)k, (int)where, c->points[2 * where], c->points[2 * where + 1]);
        }
        if (infl__polygon_signed_area(c->num_points, c->points) == 0.0)
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%d: %s curve %d is degenerate (fewer than 3 points or zero area)",
                               name, line, what, (int)k);
    }
    return INFL_OK;
}

void infl_curve_set_free(infl_ctx *ctx, infl_curve_set *cs) {
    int32_t k;
    if (!cs) return;
    for (k = 0; k < cs->num_curves; k++) infl__free(ctx, cs->curves[k].points);
    infl__free(ctx, cs->curves);
    cs->curves = NULL;
    cs->num_curves = 0;
}

infl_status infl__sheet_svg_parse(infl_ctx *ctx, const char *text, size_t size, const char *name, infl_curve_set *out,
                                  infl_sheet_info *info) {
    infl__svg s;
    infl_status st;
    memset(&s, 0, sizeof s);
    memset(out, 0, sizeof *out);
    if (info) memset(info, 0, sizeof *info);
    s.ctx = ctx;
    s.text = text;
    s.end = text + size;
    s.name = name ? name : "<memory>";
    st = infl__svg_run(&s);
    if (!st) {
        infl_curve_set cs;
        cs.num_curves = s.num_curves;
        cs.curves = s.curves;
        st = infl__sheet_check(ctx, &cs, s.name, s.lines);
    }
    infl__free(ctx, s.pts);
    infl__free(ctx, s.lines);
    if (st) {
        infl_curve_set cs;
        cs.num_curves = s.num_curves;
        cs.curves = s.curves;
        infl_curve_set_free(ctx, &cs);
        return st;
    }
    out->num_curves = s.num_curves;
    out->curves = s.curves;
    if (info) *info = s.info;
    return INFL_OK;
}

infl_status infl_sheet_svg_read_info(infl_ctx *ctx, const char *path, infl_curve_set *out, infl_sheet_info *info) {
    char *data = NULL;
    size_t size = 0;
    infl_status st;
    if (out) memset(out, 0, sizeof *out);
    if (info) memset(info, 0, sizeof *info);
    if (!ctx || !path || !out) return ctx ? infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "svg read: NULL argument") : INFL_ERR_INVALID_ARGUMENT;
    st = infl__read_file(ctx, path, (size_t)512 << 20, &data, &size);
    if (st) return st;
    st = infl__sheet_svg_parse(ctx, data, size, path, out, info);
    infl__free(ctx, data);
    return st;
}

infl_status infl_sheet_svg_read(infl_ctx *ctx, const char *path, infl_curve_set *out) {
    return infl_sheet_svg_read_info(ctx, path, out, NULL);
}

infl_status infl_sheet_svg_parse(infl_ctx *ctx, const char *text, size_t size, infl_curve_set *out) {
    if (out) memset(out, 0, sizeof *out);
    if (!ctx || (!text && size) || !out) return ctx ? infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "svg parse: NULL argument") : INFL_ERR_INVALID_ARGUMENT;
    return infl__sheet_svg_parse(ctx, text ? text : "", size, "<memory>", out, NULL);
}
