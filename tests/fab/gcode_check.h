/* The tests' own G-code checker (a mini-interpreter, independent of the writer):
   parses a program back and reports every broken rule of DESIGN §5 through CHECK_MSG.
   Include after harness.h. */
#ifndef INFL_TEST_GCODE_CHECK_H
#define INFL_TEST_GCODE_CHECK_H
#include <ctype.h>

typedef struct gcheck {
    int lines, g0, g1, errors;
    double weld, travel, x, y;
    double expect_s, expect_f, bed_w, bed_h, margin;
    int dialect, air;
} gcheck;

#define GFAIL(...) do { CHECK_MSG(0, __VA_ARGS__); c->errors++; } while (0)

static void check_program(gcheck *c, const char *text) {
    int units = 0, absolute = 0, plane = 0, feedmode = 0, laser = 0, ended = 0, feed_set = 0, m8 = 0, m9 = 0;
    int last_cmd_m5 = 0, lineno = 0;
    double s = 0, f = 0;
    const char *p = text;
    c->x = c->y = 0;
    while (*p) {
        char line[256], code[256];
        const char *e = strchr(p, '\n');
        size_t n = e ? (size_t)(e - p) : strlen(p), k, m = 0;
        int incomment = 0, has_g = -1, has_m = -1, has_xy = 0;
        double nx = c->x, ny = c->y;
        lineno++;
        if (!e) GFAIL("line %d: no final newline", lineno);
        if (n > 80) GFAIL("line %d: %zu characters", lineno, n);
        if (n >= sizeof line) n = sizeof line - 1;
        memcpy(line, p, n);
        line[n] = 0;
        p += n + (e ? 1 : 0);
        for (k = 0; k < n; k++) {
            unsigned char ch = (unsigned char)line[k];
            if (ch < 0x20 || ch > 0x7e) GFAIL("line %d: byte %d", lineno, ch);
            if (ch == ',') GFAIL("line %d: comma", lineno);
        }
        /* strip comments */
        for (k = 0; k < n; k++) {
            if (line[k] == ';') break;
            if (line[k] == '(') { incomment = 1; continue; }
            if (line[k] == ')') { incomment = 0; continue; }
            if (!incomment && line[k] != ' ') code[m++] = (char)toupper((unsigned char)line[k]);
        }
        code[m] = 0;
        if (m == 0) continue;
        if (ended) GFAIL("line %d: '%s' after M2", lineno, line);
        c->lines++;
        for (k = 0; k < m;) {
            char w = code[k];
            size_t q = k + 1, digits = 0;
            double v;
            /* plain decimal only: [+-]digits[.digits] (no exponent, no hex) */
            if (code[q] == '-' || code[q] == '+') q++;
            while (isdigit((unsigned char)code[q])) { q++; digits++; }
            if (code[q] == '.') { q++; while (isdigit((unsigned char)code[q])) { q++; digits++; } }
            if (!digits) { GFAIL("line %d: word %c without number", lineno, w); break; }
            {
                char num[64];
                size_t len = q - (k + 1) < 63 ? q - (k + 1) : 63;
                memcpy(num, code + k + 1, len);
                num[len] = 0;
                v = strtod(num, NULL);
            }
            k = q;
            if (w == 'G') {
                if (v == 21) units = 1;
                else if (v == 20) GFAIL("line %d: inches", lineno);
                else if (v == 90) absolute = 1;
                else if (v == 91) GFAIL("line %d: relative", lineno);
                else if (v == 17) plane = 1;
                else if (v == 94) feedmode = 1;
                else if (v == 0 || v == 1) has_g = (int)v;
                else GFAIL("line %d: unexpected G%g", lineno, v);
            } else if (w == 'M') {
                has_m = (int)v;
                if (v == 3 || v == 4) {
                    if ((c->dialect == INFL_GCODE_GRBL) != (v == 4)) GFAIL("line %d: M%g in this dialect", lineno, v);
                    laser = 1;
                } else if (v == 5) laser = 0;
                else if (v == 8) m8 = 1;
                else if (v == 9) m9 = 1;
                else if (v == 2) { ended = 1; if (laser) GFAIL("line %d: M2 with the laser on", lineno); }
                else GFAIL("line %d: unexpected M%g", lineno, v);
            } else if (w == 'S') s = v;
            else if (w == 'F') { f = v; feed_set = 1; }
            else if (w == 'X') { nx = v; has_xy = 1; }
            else if (w == 'Y') { ny = v; has_xy = 1; }
            else GFAIL("line %d: unexpected word %c", lineno, w);
        }
        if (has_g >= 0) {
            double d = hypot(nx - c->x, ny - c->y);
            if (!has_xy) GFAIL("line %d: motion without axis words", lineno);
            if (!units || !absolute || !plane || !feedmode) GFAIL("line %d: motion before G21 G90 G17 G94", lineno);
            if (!(nx >= 0 && nx <= c->bed_w && ny >= 0 && ny <= c->bed_h)) GFAIL("line %d: (%g, %g) outside the bed", lineno, nx, ny);
            if (has_g == 0) {
                if (laser) GFAIL("line %d: rapid with the laser on", lineno);
                if (!last_cmd_m5) GFAIL("line %d: rapid not preceded by M5", lineno);
                c->g0++;
                c->travel += d;
            } else {
                if (!laser) GFAIL("line %d: feed move with the laser off", lineno);
                if (!feed_set || fabs(f - c->expect_f) > 1e-9) GFAIL("line %d: feed %g", lineno, f);
                if (fabs(s - c->expect_s) > 1e-9) GFAIL("line %d: power S%g, expected S%g", lineno, s, c->expect_s);
                if (!(nx >= c->margin - 1e-3 && nx <= c->bed_w - c->margin + 1e-3 && ny >= c->margin - 1e-3 &&
                      ny <= c->bed_h - c->margin + 1e-3))
                    GFAIL("line %d: weld point (%g, %g) inside the margin", lineno, nx, ny);
                c->g1++;
                c->weld += d;
            }
            c->x = nx;
            c->y = ny;
        }
        last_cmd_m5 = has_m == 5;
    }
    if (!ended) GFAIL("no M2 at the end");
    if (laser) GFAIL("laser on at the end");
    if (c->air && (!m8 || !m9)) GFAIL("air assist M8/M9 missing");
    if (!c->air && (m8 || m9)) GFAIL("air assist without the option");
}

#endif
