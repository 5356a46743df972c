/* geom — infl_mesh_read / infl_mesh_write: format by extension (or option), else by
   content; reading from memory; the options. */
#include "geom_mesh.h"
#include <string.h>

void infl_mesh_read_opts_defaults(infl_mesh_read_opts *opts) {
    if (!opts) return;
    memset(opts, 0, sizeof *opts);
    opts->format = INFL_MESH_FORMAT_AUTO;
    opts->drop_degenerate = 0;
    opts->read_attributes = 1;
    opts->max_bytes = 0;
}

static int infl__mesh_format_of_name(const char *ext) {
    if (!ext) return INFL_MESH_FORMAT_AUTO;
    if (strcmp(ext, "obj") == 0) return INFL_MESH_FORMAT_OBJ;
    if (strcmp(ext, "ply") == 0) return INFL_MESH_FORMAT_PLY;
    if (strcmp(ext, "stl") == 0) return INFL_MESH_FORMAT_STL;
    if (strcmp(ext, "off") == 0) return INFL_MESH_FORMAT_OFF;
    return INFL_MESH_FORMAT_AUTO;
}

/* guess from the content: PLY and OFF by their first word, binary STL by its size,
   ascii STL by "solid", OBJ otherwise */
static int infl__mesh_sniff(const char *data, size_t size) {
    const char *p = data, *end = data + size, *w;
    if (size >= 84) {
        const unsigned char *u = (const unsigned char *)data + 80;
        uint32_t count = (uint32_t)u[0] | (uint32_t)u[1] << 8 | (uint32_t)u[2] << 16 | (uint32_t)u[3] << 24;
        if ((uint64_t)size == 84 + 50 * (uint64_t)count) return INFL_MESH_FORMAT_STL;
    }
    for (;;) { /* skip blank lines and '#' comment lines */
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) p++;
        if (p < end && *p == '#') {
            while (p < end && *p != '\n') p++;
            continue;
        }
        break;
    }
    w = p;
    while (p < end && *p > ' ' && *p < 127) p++;
    if (p - w == 3 && memcmp(w, "ply", 3) == 0) return INFL_MESH_FORMAT_PLY;
    if (p - w >= 3 && p - w <= 6 && memcmp(p - 3, "OFF", 3) == 0) return INFL_MESH_FORMAT_OFF;
    if (p - w == 5 && memcmp(w, "solid", 5) == 0) return INFL_MESH_FORMAT_STL;
    return INFL_MESH_FORMAT_OBJ;
}

static infl_status infl__mesh_read_any(infl_ctx *ctx, const char *data, size_t size, int format, const char *name,
                                       const infl_mesh_read_opts *opts, infl_mesh *out) {
    infl_mesh_read_opts defaults;
    if (!opts) {
        infl_mesh_read_opts_defaults(&defaults);
        opts = &defaults;
    }
    if (size == 0) return infl__error(ctx, INFL_ERR_PARSE, "%s: empty file", name);
    if (format == INFL_MESH_FORMAT_AUTO) format = infl__mesh_sniff(data, size);
    switch (format) {
    case INFL_MESH_FORMAT_OBJ: return infl__obj_read(ctx, data, size, name, opts, out);
    case INFL_MESH_FORMAT_PLY: return infl__ply_read(ctx, data, size, name, opts, out);
    case INFL_MESH_FORMAT_STL: return infl__stl_read(ctx, data, size, name, opts, out);
    case INFL_MESH_FORMAT_OFF: return infl__off_read(ctx, data, size, name, opts, out);
    default: return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: unknown mesh format %d", name, format);
    }
}

infl_status infl_mesh_read_memory_ex(infl_ctx *ctx, const void *data, size_t size, const char *format_hint,
                                     const infl_mesh_read_opts *opts, infl_mesh *out) {
    int format = INFL_MESH_FORMAT_AUTO;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_read_memory: no output mesh");
    memset(out, 0, sizeof *out);
    if (!data && size) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_read_memory: no data");
    if (format_hint) {
        char ext[8];
        size_t k;
        for (k = 0; k + 1 < sizeof ext && format_hint[k]; k++)
            ext[k] = (format_hint[k] >= 'A' && format_hint[k] <= 'Z') ? (char)(format_hint[k] - 'A' + 'a') : format_hint[k];
        ext[k] = 0;
        format = infl__mesh_format_of_name(ext[0] == '.' ? ext + 1 : ext);
        if (format == INFL_MESH_FORMAT_AUTO && format_hint[0])
            return infl__error(ctx, INFL_ERR_UNSUPPORTED, "infl_mesh_read_memory: unknown format '%s'", format_hint);
    }
    if (opts && opts->format != INFL_MESH_FORMAT_AUTO) format = opts->format;
    return infl__mesh_read_any(ctx, (const char *)data, size, format, "<memory>", opts, out);
}

infl_status infl_mesh_read_memory(infl_ctx *ctx, const void *data, size_t size, const char *format_hint, infl_mesh *out) {
    return infl_mesh_read_memory_ex(ctx, data, size, format_hint, NULL, out);
}

infl_status infl_mesh_read_ex(infl_ctx *ctx, const char *path, const infl_mesh_read_opts *opts, infl_mesh *out) {
    char ext[16], *data = NULL;
    size_t size = 0;
    int format;
    infl_status s;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_read: no output mesh");
    memset(out, 0, sizeof *out);
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_read: no file name");
    s = infl__read_file(ctx, path, opts ? opts->max_bytes : 0, &data, &size);
    if (s) return s;
    infl__file_extension(path, ext, sizeof ext);
    format = opts && opts->format != INFL_MESH_FORMAT_AUTO ? opts->format : infl__mesh_format_of_name(ext);
    s = infl__mesh_read_any(ctx, data, size, format, path, opts, out);
    infl__free(ctx, data);
    return s;
}

infl_status infl_mesh_read(infl_ctx *ctx, const char *path, infl_mesh *out) { return infl_mesh_read_ex(ctx, path, NULL, out); }

infl_status infl_mesh_write(infl_ctx *ctx, const char *path, const infl_mesh *mesh) {
    char ext[16];
    infl__buf b;
    infl_status s;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_write: no file name");
    infl__file_extension(path, ext, sizeof ext);
    infl__buf_init(&b, ctx);
    if (strcmp(ext, "obj") == 0) s = infl__mesh_write_obj(ctx, mesh, &b);
    else if (strcmp(ext, "ply") == 0) s = infl__mesh_write_ply(ctx, mesh, &b);
    else s = infl__error(ctx, INFL_ERR_UNSUPPORTED, "%s: can write .obj and .ply, not '.%s'", path, ext);
    if (s == INFL_OK) s = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return s;
}
