/* geom — OFF reader (Geomview object file format, ascii): "OFF" (or COFF, NOFF,
   CNOFF, STOFF...: the letters before OFF only add values after x y z, which are
   skipped), optional counts on the same line, '#' comments, blank lines, then one vertex
   per line and one face per line ("n i1 ... in", extra values such as colours skipped). */
#include "geom_mesh.h"
#include <string.h>

typedef struct infl__off_lines {
    const char *p, *end;
    int64_t line;
} infl__off_lines;

/* next line with content (comments stripped) into [*s, *e); 0 at the end of the file */
static int infl__off_next(infl__off_lines *L, const char **s, const char **e) {
    while (L->p < L->end) {
        const char *a = L->p, *eol = (const char *)memchr(a, '\n', (size_t)(L->end - a)), *hash, *z;
        if (!eol) eol = L->end;
        L->p = eol < L->end ? eol + 1 : L->end;
        L->line++;
        hash = (const char *)memchr(a, '#', (size_t)(eol - a));
        z = hash ? hash : eol;
        while (a < z && (*a == ' ' || *a == '\t' || *a == '\r' || *a == '\v' || *a == '\f')) a++;
        while (z > a && (z[-1] == ' ' || z[-1] == '\t' || z[-1] == '\r' || z[-1] == '\v' || z[-1] == '\f')) z--;
        if (z > a) {
            *s = a;
            *e = z;
            return 1;
        }
    }
    return 0;
}

static int infl__off_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/* n integers of the line into v; returns how many were read; *p advanced */
static int infl__off_ints(const char **p, const char *e, int64_t *v, int n) {
    int k = 0;
    while (k < n) {
        size_t m;
        while (*p < e && infl__off_space(**p)) (*p)++;
        if (*p >= e) break;
        m = infl__parse_int64(*p, e, &v[k]);
        if (m == 0 || (*p + m < e && !infl__off_space((*p)[m]))) break;
        *p += m;
        k++;
    }
    return k;
}

static infl_status infl__off_read(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                  const infl_mesh_read_opts *opts, infl_mesh *out) {
    infl__mesh_builder b;
    infl__off_lines L;
    const char *s, *e, *q;
    int64_t counts[3] = {0, 0, 0}, i;
    int got;
    infl_status st = INFL_OK;
    infl__mb_init(&b, ctx, name, opts);
    L.p = data;
    L.end = data + size;
    L.line = 0;
    if (memchr(data, 0, size)) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s: byte offset %zu: binary data (NUL byte); binary OFF is not supported", name,
                         (size_t)((const char *)memchr(data, 0, size) - data));
        goto done;
    }
    if (!infl__off_next(&L, &s, &e)) { st = infl__error(ctx, INFL_ERR_PARSE, "%s: empty file", name); goto done; }
    q = s;
    while (q < e && !infl__off_space(*q)) q++;
    if (q - s < 3 || memcmp(q - 3, "OFF", 3) != 0) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: not an OFF file (no OFF keyword)", name, (long long)L.line);
        goto done;
    }
    if (q - s >= 4 && (q[-4] == '4' || q[-4] == 'n')) { /* 4OFF, nOFF: other dimensions */
        st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "%s:%lld: OFF of a dimension other than 3 is not supported", name, (long long)L.line);
        goto done;
    }
    got = infl__off_ints(&q, e, counts, 3);
    if (got == 0) {
        if (!infl__off_next(&L, &s, &e)) { st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: file ends before the counts", name, (long long)L.line); goto done; }
        q = s;
        got = infl__off_ints(&q, e, counts, 3);
    }
    if (got < 2 || counts[0] < 0 || counts[1] < 0) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: expected vertex and face counts", name, (long long)L.line);
        goto done;
    }
    /* a vertex line has at least 5 characters and a newline, a face line 7 and a newline */
    if (counts[0] > (int64_t)(L.end - L.p) / 6 + 1 || counts[1] > (int64_t)(L.end - L.p) / 8 + 1 ||
        6 * counts[0] + 8 * counts[1] > (int64_t)(L.end - L.p) + 2) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: header says %lld vertices and %lld faces, but only %lld bytes follow", name,
                         (long long)L.line, (long long)counts[0], (long long)counts[1], (long long)(L.end - L.p));
        goto done;
    }
    if ((st = infl__mb_reserve_vertices(&b, (size_t)counts[0])) != INFL_OK) goto done;
    for (i = 0; i < counts[0]; i++) {
        double v[3];
        int k;
        if (!infl__off_next(&L, &s, &e)) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: file ends after %lld of %lld vertices", name, (long long)L.line, (long long)i, (long long)counts[0]);
            goto done;
        }
        for (k = 0, q = s; k < 3; k++) {
            size_t m;
            while (q < e && infl__off_space(*q)) q++;
            m = infl__parse_double(q, e, &v[k]);
            if (m == 0 || (q + m < e && !infl__off_space(q[m]))) {
                st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: vertex %lld: coordinate %d is not a number", name, (long long)L.line, (long long)i, k + 1);
                goto done;
            }
            q += m;
        }
        if ((st = infl__mb_vertex(&b, v[0], v[1], v[2], L.line)) != INFL_OK) goto done;
    }
    for (i = 0; i < counts[1]; i++) {
        int64_t n = 0, k, index;
        if (!infl__off_next(&L, &s, &e)) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: file ends after %lld of %lld faces", name, (long long)L.line, (long long)i, (long long)counts[1]);
            goto done;
        }
        q = s;
        if (infl__off_ints(&q, e, &n, 1) != 1 || n < 3 || n > (int64_t)(e - s)) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: face %lld: bad corner count", name, (long long)L.line, (long long)i);
            goto done;
        }
        if ((st = infl__mb_begin_polygon(&b, L.line)) != INFL_OK) goto done;
        for (k = 0; k < n; k++) {
            if (infl__off_ints(&q, e, &index, 1) != 1 || index < 0 || index > INT32_MAX) {
                st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: face %lld: corner %lld: missing or bad vertex index", name,
                                 (long long)L.line, (long long)i, (long long)k + 1);
                goto done;
            }
            if ((st = infl__mb_index(&b, (int32_t)index)) != INFL_OK) goto done;
        }
        if ((st = infl__mb_end_polygon(&b)) != INFL_OK) goto done;
    }
    st = infl__mb_finish(&b, out);
done:
    infl__mb_free(&b);
    return st;
}
