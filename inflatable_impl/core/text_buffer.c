/* core — growable text buffer for writers, and atomic file output. */
#include "core.h"
#include <string.h>

void infl__buf_init(infl__buf *b, infl_ctx *ctx) {
    memset(b, 0, sizeof *b);
    b->ctx = ctx;
}

void infl__buf_free(infl__buf *b) {
    infl__free(b->ctx, b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

void infl__buf_append(infl__buf *b, const char *s, size_t n) {
    if (b->failed) return;
    if (!infl__grow(b->ctx, (void **)&b->data, 1, &b->cap, b->len + n + 1)) {
        b->failed = 1;
        return;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = 0;
}

void infl__buf_puts(infl__buf *b, const char *s) { infl__buf_append(b, s, strlen(s)); }

void infl__buf_printf(infl__buf *b, const char *fmt, ...) {
    char small[512];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) { b->failed = 1; return; }
    if ((size_t)n < sizeof small) { infl__buf_append(b, small, (size_t)n); return; }
    if (b->failed || !infl__grow(b->ctx, (void **)&b->data, 1, &b->cap, b->len + (size_t)n + 1)) {
        b->failed = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

void infl__buf_double(infl__buf *b, double v) {
    char tmp[64];
    int n = infl__format_double(tmp, sizeof tmp, v);
    if (n > 0) infl__buf_append(b, tmp, (size_t)n);
}

void infl__buf_fixed(infl__buf *b, double v, int decimals) {
    char tmp[64];
    int n = infl__format_fixed(tmp, sizeof tmp, v, decimals);
    if (n > 0) infl__buf_append(b, tmp, (size_t)n);
    else b->failed = 1;
}

infl_status infl__buf_write_file(infl__buf *b, const char *path) {
    if (b->failed) return infl__no_memory(b->ctx, path);
    return infl__write_file(b->ctx, path, b->data ? b->data : "", b->len);
}
