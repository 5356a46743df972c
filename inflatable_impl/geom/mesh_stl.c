/* geom — STL reader, ascii and binary. Binary is recognised by its size
   (84 + 50 * count bytes) even when the 80-byte header starts with "solid", as real
   files do. STL repeats vertices per facet: they are welded when exactly equal
   (-0 and +0 count as equal). */
#include "geom_mesh.h"
#include <math.h>
#include <string.h>

typedef struct infl__stl_weld {
    int32_t *table;   /* vertex index or -1 */
    size_t cap;       /* power of two */
} infl__stl_weld;

static uint64_t infl__stl_hash(const double *p) {
    uint64_t h = 1469598103934665603ull, bits;
    int k;
    for (k = 0; k < 3; k++) {
        double v = p[k] == 0 ? 0.0 : p[k];
        memcpy(&bits, &v, 8);
        h = (h ^ bits) * 1099511628211ull;
        h ^= h >> 29;
    }
    return h;
}

static infl_status infl__stl_weld_grow(infl__mesh_builder *b, infl__stl_weld *w, size_t need) {
    size_t cap = w->cap ? w->cap : 1024, i;
    int32_t *table;
    if (2 * need <= w->cap) return INFL_OK;
    while (cap < 2 * need) cap *= 2;
    table = INFL__NEW(b->ctx, int32_t, cap);
    if (!table) return infl__mb_oom(b);
    for (i = 0; i < cap; i++) table[i] = -1;
    for (i = 0; i < b->num_vertices; i++) {
        size_t k = (size_t)infl__stl_hash(b->positions + 3 * i) & (cap - 1);
        while (table[k] >= 0) k = (k + 1) & (cap - 1);
        table[k] = (int32_t)i;
    }
    infl__free(b->ctx, w->table);
    w->table = table;
    w->cap = cap;
    return INFL_OK;
}

/* index of the vertex at p (new or existing) into *index */
static infl_status infl__stl_weld_vertex(infl__mesh_builder *b, infl__stl_weld *w, const double *p, int64_t where, int32_t *index) {
    size_t k;
    infl_status s = infl__stl_weld_grow(b, w, b->num_vertices + 1);
    if (s) return s;
    k = (size_t)infl__stl_hash(p) & (w->cap - 1);
    while (w->table[k] >= 0) {
        const double *q = b->positions + 3 * (size_t)w->table[k];
        if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
            *index = w->table[k];
            return INFL_OK;
        }
        k = (k + 1) & (w->cap - 1);
    }
    if ((s = infl__mb_vertex(b, p[0], p[1], p[2], where)) != INFL_OK) return s;
    w->table[k] = (int32_t)(b->num_vertices - 1);
    *index = w->table[k];
    return INFL_OK;
}

static infl_status infl__stl_binary(infl__mesh_builder *b, infl__stl_weld *w, const unsigned char *data, size_t size, uint32_t count) {
    uint32_t f;
    infl_status s;
    (void)size;
    b->where_is_offset = 1;
    if ((s = infl__mb_reserve_vertices(b, (size_t)count / 2 + 3)) != INFL_OK) return s;
    if ((s = infl__stl_weld_grow(b, w, (size_t)count / 2 + 3)) != INFL_OK) return s;
    for (f = 0; f < count; f++) {
        const unsigned char *rec = data + 84 + 50 * (size_t)f;
        int c;
        if ((s = infl__mb_begin_polygon(b, (int64_t)(rec - data))) != INFL_OK) return s;
        for (c = 0; c < 3; c++) {
            double p[3];
            int k;
            int32_t index;
            for (k = 0; k < 3; k++) {
                const unsigned char *q = rec + 12 + 12 * c + 4 * k;
                uint32_t bits = (uint32_t)q[0] | (uint32_t)q[1] << 8 | (uint32_t)q[2] << 16 | (uint32_t)q[3] << 24;
                float v;
                memcpy(&v, &bits, 4);
                p[k] = v;
            }
            if ((s = infl__stl_weld_vertex(b, w, p, (int64_t)(rec + 12 + 12 * c - data), &index)) != INFL_OK) return s;
            if ((s = infl__mb_index(b, index)) != INFL_OK) return s;
        }
        if ((s = infl__mb_end_polygon(b)) != INFL_OK) return s;
        if ((f & 0xfffff) == 0xfffff && (s = infl__progress(b->ctx, "read stl", (double)f / count)) != INFL_OK) return s;
    }
    return INFL_OK;
}

static int infl__stl_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

static infl_status infl__stl_ascii(infl__mesh_builder *b, infl__stl_weld *w, const char *data, size_t size) {
    const char *p = data, *end = data + size;
    int64_t line = 1, facet_line = 0;
    int in_facet = 0, corners = 0;
    infl_status s;
    if (memchr(data, 0, size)) {
        const char *z = (const char *)memchr(data, 0, size);
        int64_t l = 1;
        for (p = data; p < z; p++) l += *p == '\n';
        return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: binary data (NUL byte) in an ascii STL file", b->name, (long long)l);
    }
    while (p < end) {
        const char *word;
        size_t n;
        while (p < end && infl__stl_space(*p)) line += *p++ == '\n';
        if (p >= end) break;
        word = p;
        while (p < end && !infl__stl_space(*p)) p++;
        n = (size_t)(p - word);
        if ((n == 5 && memcmp(word, "solid", 5) == 0) || (n == 8 && memcmp(word, "endsolid", 8) == 0)) {
            while (p < end && *p != '\n') p++; /* the solid's name */
        } else if (n == 5 && memcmp(word, "facet", 5) == 0) {
            if (in_facet) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: facet inside a facet", b->name, (long long)line);
            in_facet = 1;
            corners = 0;
            facet_line = line;
            if ((s = infl__mb_begin_polygon(b, line)) != INFL_OK) return s;
            while (p < end && *p != '\n') p++; /* "normal nx ny nz": normals are recomputed from the vertices */
        } else if (n == 6 && memcmp(word, "vertex", 6) == 0) {
            double v[3];
            int k;
            int32_t index;
            if (!in_facet) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: vertex outside a facet", b->name, (long long)line);
            for (k = 0; k < 3; k++) {
                size_t m;
                while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) p++;
                m = infl__parse_double(p, end, &v[k]);
                if (m == 0 || (p + m < end && !infl__stl_space(p[m])))
                    return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: vertex coordinate %d: not a number", b->name, (long long)line, k + 1);
                p += m;
            }
            if ((s = infl__stl_weld_vertex(b, w, v, line, &index)) != INFL_OK) return s;
            if ((s = infl__mb_index(b, index)) != INFL_OK) return s;
            corners++;
        } else if (n == 7 && memcmp(word, "endloop", 7) == 0) {
        } else if (n == 5 && memcmp(word, "outer", 5) == 0) {
        } else if (n == 4 && memcmp(word, "loop", 4) == 0) {
        } else if (n == 8 && memcmp(word, "endfacet", 8) == 0) {
            if (!in_facet) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: endfacet without facet", b->name, (long long)line);
            if (corners < 3)
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: facet with %d vertices", b->name, (long long)facet_line, corners);
            if ((s = infl__mb_end_polygon(b)) != INFL_OK) return s;
            in_facet = 0;
        } else {
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: unexpected '%.*s'", b->name, (long long)line, (int)(n > 30 ? 30 : n), word);
        }
    }
    if (in_facet) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: file ends inside a facet", b->name, (long long)facet_line);
    return INFL_OK;
}

static infl_status infl__stl_read(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                  const infl_mesh_read_opts *opts, infl_mesh *out) {
    infl__mesh_builder b;
    infl__stl_weld w;
    infl_status s;
    const char *p = data;
    int starts_solid;
    uint32_t count = 0;
    infl__mb_init(&b, ctx, name, opts);
    memset(&w, 0, sizeof w);
    while (p < data + size && infl__stl_space(*p)) p++;
    starts_solid = (size_t)(data + size - p) >= 5 && memcmp(p, "solid", 5) == 0;
    if (size >= 84) {
        const unsigned char *u = (const unsigned char *)data + 80;
        count = (uint32_t)u[0] | (uint32_t)u[1] << 8 | (uint32_t)u[2] << 16 | (uint32_t)u[3] << 24;
    }
    if (size >= 84 && (uint64_t)size == 84 + 50 * (uint64_t)count) {
        s = infl__stl_binary(&b, &w, (const unsigned char *)data, size, count);
    } else if (starts_solid) {
        s = infl__stl_ascii(&b, &w, data, size);
    } else if (size < 84) {
        s = infl__error(ctx, INFL_ERR_PARSE, "%s: %zu bytes: too short for a binary STL and not an ascii one", name, size);
    } else if ((uint64_t)size > 84 + 50 * (uint64_t)count) { /* trailing bytes after the facets: tolerated */
        s = infl__stl_binary(&b, &w, (const unsigned char *)data, size, count);
    } else {
        s = infl__error(ctx, INFL_ERR_PARSE, "%s: byte offset 80: binary STL header says %u triangles (%llu bytes), the file has %zu bytes",
                        name, count, (unsigned long long)(84 + 50 * (uint64_t)count), size);
    }
    if (s == INFL_OK) s = infl__mb_finish(&b, out);
    infl__free(ctx, w.table);
    infl__mb_free(&b);
    return s;
}
