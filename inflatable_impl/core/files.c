/* core — whole-file reading with limits, atomic writing, extensions. */
#include "core.h"
#include <errno.h>
#include <string.h>
#include <stdio.h>

infl_status infl__read_file(infl_ctx *ctx, const char *path, size_t max_bytes, char **data, size_t *size) {
    FILE *f;
    char *buf = NULL;
    size_t cap = 0, len = 0;
    *data = NULL;
    *size = 0;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "no file name given");
    if (max_bytes == 0) max_bytes = (size_t)1 << 31;
    f = fopen(path, "rb");
    if (!f) return infl__error(ctx, INFL_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    for (;;) {
        size_t got;
        if (!infl__grow(ctx, (void **)&buf, 1, &cap, len + 65536 + 1)) {
            fclose(f);
            infl__free(ctx, buf);
            return infl__no_memory(ctx, path);
        }
        got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
        if (len > max_bytes) {
            fclose(f);
            infl__free(ctx, buf);
            return infl__error(ctx, INFL_ERR_IO, "%s: file larger than the limit of %zu bytes", path, max_bytes);
        }
        if (got == 0) break;
    }
    if (ferror(f)) {
        fclose(f);
        infl__free(ctx, buf);
        return infl__error(ctx, INFL_ERR_IO, "%s: read error", path);
    }
    fclose(f);
    buf[len] = 0;
    *data = buf;
    *size = len;
    return INFL_OK;
}

infl_status infl__write_file(infl_ctx *ctx, const char *path, const void *data, size_t size) {
    char tmp[4096];
    FILE *f;
    int n;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "no file name given");
    n = snprintf(tmp, sizeof tmp, "%s.tmp-infl", path);
    if (n < 0 || (size_t)n >= sizeof tmp) return infl__error(ctx, INFL_ERR_IO, "%s: path too long", path);
    f = fopen(tmp, "wb");
    if (!f) return infl__error(ctx, INFL_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    if ((size && fwrite(data, 1, size, f) != size) || fflush(f) != 0) {
        fclose(f);
        remove(tmp);
        return infl__error(ctx, INFL_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    }
    if (fclose(f) != 0) {
        remove(tmp);
        return infl__error(ctx, INFL_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    }
    if (rename(tmp, path) != 0) {
        remove(tmp);
        return infl__error(ctx, INFL_ERR_IO, "%s: cannot replace: %s", path, strerror(errno));
    }
    return INFL_OK;
}

void infl__file_extension(const char *path, char *ext, size_t cap) {
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    size_t i = 0;
    if (cap == 0) return;
    ext[0] = 0;
    if (!dot || (slash && dot < slash)) return;
    dot++;
    while (dot[i] && i + 1 < cap) {
        char c = dot[i];
        ext[i] = (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
        i++;
    }
    ext[i] = 0;
}
