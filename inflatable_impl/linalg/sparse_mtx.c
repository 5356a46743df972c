/* linalg — Matrix Market coordinate files (real / integer / pattern;
   general / symmetric). Errors name the line. */
#include "sparse.h"
#include <string.h>

static int infl__mtx_word_eq(const char *s, size_t n, const char *w) {
    size_t i;
    if (strlen(w) != n) return 0;
    for (i = 0; i < n; i++) {
        char c = s[i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != w[i]) return 0;
    }
    return 1;
}

typedef struct infl__mtx_cursor {
    const char *p, *end;
    int64_t line;
} infl__mtx_cursor;

static void infl__mtx_skip_blank(infl__mtx_cursor *c) {
    while (c->p < c->end && (*c->p == ' ' || *c->p == '\t' || *c->p == '\r')) c->p++;
}
/* Advance to the start of the next line. */
static void infl__mtx_next_line(infl__mtx_cursor *c) {
    while (c->p < c->end && *c->p != '\n') c->p++;
    if (c->p < c->end) c->p++;
    c->line++;
}
static int infl__mtx_at_eol(infl__mtx_cursor *c) {
    infl__mtx_skip_blank(c);
    return c->p >= c->end || *c->p == '\n';
}

static infl_status infl__mtx_read(infl_ctx *ctx, const char *text, size_t size, const char *path, infl_sparse *out,
                                  char **owned_text);

infl_status infl_sparse_read_mtx(infl_ctx *ctx, const char *path, infl_sparse *out) {
    char *text = NULL;
    size_t size = 0;
    infl_status st;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mtx: no output");
    memset(out, 0, sizeof *out);
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mtx: no path");
    st = infl__read_file(ctx, path, 0, &text, &size);
    if (st != INFL_OK) return st;
    st = infl__mtx_read(ctx, text, size, path, out, &text); /* frees the text before assembly */
    infl__free(ctx, text);
    return st;
}

infl_status infl_sparse_read_mtx_memory(infl_ctx *ctx, const void *data, size_t size, const char *name,
                                        infl_sparse *out) {
    return infl__mtx_read(ctx, (const char *)data, size, name ? name : "<memory>", out, NULL);
}

/* Parse, then assemble; *owned_text (if not NULL) is freed (and set to NULL)
   once the entries are parsed, to keep the peak memory down. */
static infl_status infl__mtx_read(infl_ctx *ctx, const char *text, size_t size, const char *path, infl_sparse *out,
                                  char **owned_text) {
    infl__mtx_cursor c;
    int is_pattern = 0, is_symmetric = 0, field_ok = 0;
    int64_t nrows = 0, ncols = 0, nnz = 0, k, consumed;
    int32_t *ri = NULL, *ci = NULL;
    double *vals = NULL;
    infl_status st = INFL_OK;
    const char *words[5];
    size_t lens[5];
    int nw = 0;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mtx: no output");
    memset(out, 0, sizeof *out);
    if (!text && size > 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mtx: no data");
    if (!text) text = "";
    c.p = text;
    c.end = text + size;
    c.line = 1;
    /* banner: %%MatrixMarket matrix coordinate <field> <symmetry> */
    if (size < 14 || memcmp(text, "%%MatrixMarket", 14) != 0) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:1: not a Matrix Market file (no %%%%MatrixMarket banner)", path);
        goto done;
    }
    c.p += 14;
    while (nw < 5 && !infl__mtx_at_eol(&c)) {
        const char *w = c.p;
        while (c.p < c.end && *c.p != ' ' && *c.p != '\t' && *c.p != '\r' && *c.p != '\n') c.p++;
        words[nw] = w;
        lens[nw] = (size_t)(c.p - w);
        nw++;
    }
    if (nw != 4 || !infl__mtx_at_eol(&c) || !infl__mtx_word_eq(words[0], lens[0], "matrix")) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:1: banner must be '%%%%MatrixMarket matrix coordinate FIELD SYMMETRY'", path);
        goto done;
    }
    if (!infl__mtx_word_eq(words[1], lens[1], "coordinate")) {
        st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "%s:1: only the coordinate format is supported (got '%.*s')", path,
                         (int)lens[1], words[1]);
        goto done;
    }
    if (infl__mtx_word_eq(words[2], lens[2], "real") || infl__mtx_word_eq(words[2], lens[2], "integer") ||
        infl__mtx_word_eq(words[2], lens[2], "double")) field_ok = 1;
    else if (infl__mtx_word_eq(words[2], lens[2], "pattern")) field_ok = is_pattern = 1;
    if (!field_ok) {
        st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "%s:1: field '%.*s' not supported (real, integer, pattern)", path,
                         (int)lens[2], words[2]);
        goto done;
    }
    if (infl__mtx_word_eq(words[3], lens[3], "symmetric")) is_symmetric = 1;
    else if (!infl__mtx_word_eq(words[3], lens[3], "general")) {
        st = infl__error(ctx, INFL_ERR_UNSUPPORTED, "%s:1: symmetry '%.*s' not supported (general, symmetric)", path,
                         (int)lens[3], words[3]);
        goto done;
    }
    infl__mtx_next_line(&c);
    /* comments and blank lines, then the size line */
    for (;;) {
        if (c.p >= c.end) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: missing size line", path, (long long)c.line);
            goto done;
        }
        if (*c.p == '%' || infl__mtx_at_eol(&c)) { infl__mtx_next_line(&c); continue; }
        break;
    }
    {
        int64_t *dst[3];
        int f;
        dst[0] = &nrows; dst[1] = &ncols; dst[2] = &nnz;
        for (f = 0; f < 3; f++) {
            infl__mtx_skip_blank(&c);
            consumed = (int64_t)infl__parse_int64(c.p, c.end, dst[f]);
            if (consumed == 0) {
                st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: size line must be 'ROWS COLS ENTRIES'", path, (long long)c.line);
                goto done;
            }
            c.p += consumed;
        }
        if (!infl__mtx_at_eol(&c)) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: extra text after the size line", path, (long long)c.line);
            goto done;
        }
    }
    if (nrows < 0 || ncols < 0 || nnz < 0 || nrows > INT32_MAX - 1 || ncols > INT32_MAX - 1) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: bad sizes %lld x %lld, %lld entries", path, (long long)c.line,
                         (long long)nrows, (long long)ncols, (long long)nnz);
        goto done;
    }
    if (is_symmetric && nrows != ncols) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: symmetric matrix is %lld x %lld", path, (long long)c.line,
                         (long long)nrows, (long long)ncols);
        goto done;
    }
    /* dimensions: refuse sizes that would need giant arrays for a small file */
    if (nrows > 16 * (int64_t)size + 1000000 || ncols > 16 * (int64_t)size + 1000000) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: %lld x %lld is too large for a file of %zu bytes", path,
                         (long long)c.line, (long long)nrows, (long long)ncols, size);
        goto done;
    }
    /* every entry takes at least 4 bytes: refuse counts the file cannot hold */
    if (nnz > (int64_t)(size / 4) + 1) {
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: %lld entries announced but the file has only %zu bytes", path,
                         (long long)c.line, (long long)nnz, size);
        goto done;
    }
    infl__mtx_next_line(&c);
    ri = INFL__NEW(ctx, int32_t, nnz > 0 ? nnz : 1);
    ci = INFL__NEW(ctx, int32_t, nnz > 0 ? nnz : 1);
    vals = INFL__NEW(ctx, double, nnz > 0 ? nnz : 1);
    if (!ri || !ci || !vals) { st = infl__no_memory(ctx, "mtx entries"); goto done; }
    for (k = 0; k < nnz;) {
        int64_t r, cc;
        double v = 1.0;
        if (c.p >= c.end) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: file ends after %lld of %lld entries", path, (long long)c.line,
                             (long long)k, (long long)nnz);
            goto done;
        }
        if (*c.p == '%' || infl__mtx_at_eol(&c)) { infl__mtx_next_line(&c); continue; }
        consumed = (int64_t)infl__parse_int64(c.p, c.end, &r);
        if (consumed == 0) goto bad_entry;
        c.p += consumed;
        infl__mtx_skip_blank(&c);
        consumed = (int64_t)infl__parse_int64(c.p, c.end, &cc);
        if (consumed == 0) goto bad_entry;
        c.p += consumed;
        if (!is_pattern) {
            infl__mtx_skip_blank(&c);
            consumed = (int64_t)infl__parse_double(c.p, c.end, &v);
            if (consumed == 0) goto bad_entry;
            c.p += consumed;
        }
        if (!infl__mtx_at_eol(&c)) goto bad_entry;
        if (r < 1 || r > nrows || cc < 1 || cc > ncols) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: entry (%lld, %lld) outside the %lld x %lld matrix", path,
                             (long long)c.line, (long long)r, (long long)cc, (long long)nrows, (long long)ncols);
            goto done;
        }
        ri[k] = (int32_t)(r - 1);
        ci[k] = (int32_t)(cc - 1);
        vals[k] = v;
        k++;
        infl__mtx_next_line(&c);
    }
    while (c.p < c.end) {
        if (*c.p == '%' || infl__mtx_at_eol(&c)) { infl__mtx_next_line(&c); continue; }
        st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: more entries than the %lld announced", path, (long long)c.line,
                         (long long)nnz);
        goto done;
    }
    if (owned_text) {
        infl__free(ctx, *owned_text);
        *owned_text = NULL;
    }
    st = infl_sparse_from_triplets(ctx, (int32_t)nrows, (int32_t)ncols, nnz, ri, ci, vals, is_symmetric, out);
    goto done;
bad_entry:
    st = infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: entry must be 'ROW COL%s'", path, (long long)c.line,
                     is_pattern ? "" : " VALUE");
done:
    infl__free(ctx, ri);
    infl__free(ctx, ci);
    infl__free(ctx, vals);
    return st;
}

infl_status infl_sparse_write_mtx(infl_ctx *ctx, const char *path, const infl_sparse *a) {
    infl__buf b;
    int32_t j;
    int64_t p, count = 0;
    infl_status st;
    if (!ctx || !path || !a) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "mtx: bad arguments");
    for (j = 0; j < a->num_cols; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++)
            if (!a->symmetric || a->row_index[p] >= j) count++;
    infl__buf_init(&b, ctx);
    infl__buf_printf(&b, "%%%%MatrixMarket matrix coordinate real %s\n", a->symmetric ? "symmetric" : "general");
    infl__buf_printf(&b, "%d %d %lld\n", (int)a->num_rows, (int)a->num_cols, (long long)count);
    for (j = 0; j < a->num_cols; j++)
        for (p = a->col_ptr[j]; p < a->col_ptr[j + 1]; p++) {
            if (a->symmetric && a->row_index[p] < j) continue;
            infl__buf_printf(&b, "%d %d ", (int)a->row_index[p] + 1, (int)j + 1);
            infl__buf_double(&b, a->values[p]);
            infl__buf_append(&b, "\n", 1);
        }
    st = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return st;
}
