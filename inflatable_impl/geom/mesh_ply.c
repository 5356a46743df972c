/* geom — Stanford PLY reader (ascii, binary little and big endian) and ascii writer.
   Every type name of the format and its aliases; list properties with any count and
   index type; extra elements and list properties skipped; extra scalar properties of
   vertex and face elements become attributes (X_0, X_1, ... join into one attribute X
   with several components); "comment group NAME" lines with a face property
   "face_group" are the face groups. Counts in the header are checked against the
   bytes left before anything is reserved for them. */
#include "geom_mesh.h"
#include <math.h>
#include <string.h>

enum { INFL__PLY_ASCII = 0, INFL__PLY_LE = 1, INFL__PLY_BE = 2 };
enum { INFL__PLY_ROLE_SKIP = 0, INFL__PLY_ROLE_X, INFL__PLY_ROLE_Y, INFL__PLY_ROLE_Z, INFL__PLY_ROLE_INDICES,
       INFL__PLY_ROLE_GROUP, INFL__PLY_ROLE_ATTR };

typedef struct infl__ply_prop {
    char name[64];
    int type;           /* scalar type, or item type of a list */
    int count_type;     /* 0: scalar; else the list's count type */
    int role;
    int32_t attr;       /* builder attribute for ROLE_ATTR */
} infl__ply_prop;

typedef struct infl__ply_element {
    char name[64];
    uint64_t count;
    int32_t first_prop, num_props;
} infl__ply_element;

typedef struct infl__ply_reader {
    infl__mesh_builder *b;
    const char *data, *p, *end;
    int format;
    int64_t line;                   /* ascii data: current line */
    infl__ply_prop *props;
    size_t num_props, cap_props;
    infl__ply_element *elements;
    size_t num_elements, cap_elements;
    int32_t num_comment_groups;
} infl__ply_reader;

static const struct { const char *name; int type; int size; } infl__ply_types[] = {
    {"char", 1, 1}, {"int8", 1, 1}, {"uchar", 2, 1}, {"uint8", 2, 1}, {"short", 3, 2}, {"int16", 3, 2},
    {"ushort", 4, 2}, {"uint16", 4, 2}, {"int", 5, 4}, {"int32", 5, 4}, {"uint", 6, 4}, {"uint32", 6, 4},
    {"float", 7, 4}, {"float32", 7, 4}, {"double", 8, 8}, {"float64", 8, 8}};

static int infl__ply_type_size(int type) {
    static const int sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[type];
}

static int infl__ply_type(const char *s, size_t n) {
    size_t k;
    for (k = 0; k < sizeof infl__ply_types / sizeof infl__ply_types[0]; k++)
        if (strlen(infl__ply_types[k].name) == n && memcmp(infl__ply_types[k].name, s, n) == 0) return infl__ply_types[k].type;
    return 0;
}

static int infl__ply_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/* next whitespace-separated word of [*p, end) */
static size_t infl__ply_word(const char **p, const char *end, const char **word) {
    const char *q = *p;
    while (q < end && infl__ply_space(*q)) q++;
    *word = q;
    while (q < end && !infl__ply_space(*q)) q++;
    *p = q;
    return (size_t)(q - *word);
}

static int infl__ply_is(const char *w, size_t n, const char *lit) { return strlen(lit) == n && memcmp(w, lit, n) == 0; }

static infl_status infl__ply_header(infl__ply_reader *r) {
    infl__mesh_builder *b = r->b;
    infl_ctx *ctx = b->ctx;
    const char *p = r->data, *end = r->end;
    int64_t line = 0;
    int have_format = 0;
    for (;;) {
        const char *eol, *q, *w;
        size_t n;
        if (p >= end) return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: header ends without end_header", b->name, (long long)line);
        eol = (const char *)memchr(p, '\n', (size_t)(end - p));
        if (!eol) eol = end;
        line++;
        q = p;
        n = infl__ply_word(&q, eol, &w);
        if (memchr(p, 0, (size_t)(eol - p)))
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: binary data (NUL byte) in the header", b->name, (long long)line);
        if (line == 1) {
            if (!infl__ply_is(w, n, "ply")) return infl__error(ctx, INFL_ERR_PARSE, "%s:1: not a PLY file (no 'ply' line)", b->name);
        } else if (infl__ply_is(w, n, "format")) {
            n = infl__ply_word(&q, eol, &w);
            if (infl__ply_is(w, n, "ascii")) r->format = INFL__PLY_ASCII;
            else if (infl__ply_is(w, n, "binary_little_endian")) r->format = INFL__PLY_LE;
            else if (infl__ply_is(w, n, "binary_big_endian")) r->format = INFL__PLY_BE;
            else return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: unknown format '%.*s'", b->name, (long long)line, (int)(n > 40 ? 40 : n), w);
            have_format = 1;
        } else if (infl__ply_is(w, n, "comment") || infl__ply_is(w, n, "obj_info")) {
            const char *g;
            size_t gn = infl__ply_word(&q, eol, &g);
            if (infl__ply_is(w, n, "comment") && infl__ply_is(g, gn, "group")) {
                const char *e = eol;
                while (q < e && infl__ply_space(*q)) q++;
                while (e > q && infl__ply_space(e[-1])) e--;
                if (e > q) {
                    if (infl__mb_group(b, q, (size_t)(e - q)) < 0) return INFL_ERR_NO_MEMORY;
                    r->num_comment_groups = b->num_groups;
                }
            }
        } else if (infl__ply_is(w, n, "element")) {
            infl__ply_element *e;
            const char *cw;
            size_t cn;
            int64_t count = -1;
            if (!infl__grow(ctx, (void **)&r->elements, sizeof *r->elements, &r->cap_elements, r->num_elements + 1))
                return infl__no_memory(ctx, b->name);
            e = &r->elements[r->num_elements];
            memset(e, 0, sizeof *e);
            n = infl__ply_word(&q, eol, &w);
            memcpy(e->name, w, n < 63 ? n : 63);
            cn = infl__ply_word(&q, eol, &cw);
            if (n == 0 || cn == 0 || infl__parse_int64(cw, cw + cn, &count) != cn || count < 0)
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: element needs a name and a count", b->name, (long long)line);
            e->count = (uint64_t)count;
            e->first_prop = (int32_t)r->num_props;
            r->num_elements++;
        } else if (infl__ply_is(w, n, "property")) {
            infl__ply_prop *pr;
            if (r->num_elements == 0)
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: property before any element", b->name, (long long)line);
            if (!infl__grow(ctx, (void **)&r->props, sizeof *r->props, &r->cap_props, r->num_props + 1))
                return infl__no_memory(ctx, b->name);
            pr = &r->props[r->num_props];
            memset(pr, 0, sizeof *pr);
            n = infl__ply_word(&q, eol, &w);
            if (infl__ply_is(w, n, "list")) {
                n = infl__ply_word(&q, eol, &w);
                pr->count_type = infl__ply_type(w, n);
                if (!pr->count_type || pr->count_type >= 7)
                    return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: list count type '%.*s' is not an integer type", b->name,
                                       (long long)line, (int)(n > 40 ? 40 : n), w);
                n = infl__ply_word(&q, eol, &w);
            }
            pr->type = infl__ply_type(w, n);
            if (!pr->type)
                return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: unknown property type '%.*s'", b->name, (long long)line, (int)(n > 40 ? 40 : n), w);
            n = infl__ply_word(&q, eol, &w);
            if (n == 0) return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: property without a name", b->name, (long long)line);
            memcpy(pr->name, w, n < 63 ? n : 63);
            r->num_props++;
            r->elements[r->num_elements - 1].num_props++;
        } else if (infl__ply_is(w, n, "end_header")) {
            p = eol < end ? eol + 1 : end;
            break;
        } else if (n != 0) {
            return infl__error(ctx, INFL_ERR_PARSE, "%s:%lld: unknown header line '%.*s'", b->name, (long long)line, (int)(n > 40 ? 40 : n), w);
        }
        p = eol < end ? eol + 1 : end;
    }
    if (!have_format) return infl__error(ctx, INFL_ERR_PARSE, "%s: header has no format line", b->name);
    r->p = p;
    r->line = line + 1;
    return INFL_OK;
}

/* ---- reading one value */
static double infl__ply_decode(const unsigned char *q, int type, int big) {
    unsigned char t[8];
    int size = infl__ply_type_size(type), k;
    for (k = 0; k < size; k++) t[k] = big ? q[size - 1 - k] : q[k];
    switch (type) {
    case 1: { int8_t v; memcpy(&v, t, 1); return v; }
    case 2: { uint8_t v; memcpy(&v, t, 1); return v; }
    case 3: { int16_t v; memcpy(&v, t, 2); return v; }
    case 4: { uint16_t v; memcpy(&v, t, 2); return v; }
    case 5: { int32_t v; memcpy(&v, t, 4); return v; }
    case 6: { uint32_t v; memcpy(&v, t, 4); return v; }
    case 7: { float v; memcpy(&v, t, 4); return v; }
    default: { double v; memcpy(&v, t, 8); return v; }
    }
}

static infl_status infl__ply_value(infl__ply_reader *r, int type, const infl__ply_element *e, uint64_t item, double *out) {
    infl__mesh_builder *b = r->b;
    if (r->format == INFL__PLY_ASCII) {
        const char *q = r->p, *w;
        size_t n;
        for (;;) {
            while (q < r->end && infl__ply_space(*q)) q++;
            if (q < r->end && *q == '\n') { r->line++; q++; continue; }
            break;
        }
        w = q;
        while (q < r->end && !infl__ply_space(*q) && *q != '\n') q++;
        if (q == w)
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: file ends inside %s %llu", b->name, (long long)r->line, e->name,
                               (unsigned long long)item);
        n = infl__parse_double(w, q, out);
        if (n != (size_t)(q - w))
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: %s %llu: cannot read '%.*s' as a number", b->name, (long long)r->line,
                               e->name, (unsigned long long)item, (int)((q - w) > 20 ? 20 : (q - w)), w);
        if (type <= 6) { /* integer types take integers within range */
            static const double lo[] = {0, -128, 0, -32768, 0, -2147483648.0, 0};
            static const double hi[] = {0, 127, 255, 32767, 65535, 2147483647.0, 4294967295.0};
            if (!(*out >= lo[type] && *out <= hi[type] && *out == floor(*out)))
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: %s %llu: '%.*s' is not a valid integer of its type", b->name,
                                   (long long)r->line, e->name, (unsigned long long)item, (int)((q - w) > 20 ? 20 : (q - w)), w);
        }
        r->p = q;
    } else {
        int size = infl__ply_type_size(type);
        if ((size_t)(r->end - r->p) < (size_t)size)
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s: byte offset %lld: file ends inside %s %llu", b->name,
                               (long long)(r->p - r->data), e->name, (unsigned long long)item);
        *out = infl__ply_decode((const unsigned char *)r->p, type, r->format == INFL__PLY_BE);
        r->p += size;
    }
    return INFL_OK;
}

/* where the next item starts: its line (ascii, after skipping blank space) or byte offset */
static int64_t infl__ply_where(infl__ply_reader *r) {
    if (r->format != INFL__PLY_ASCII) return (int64_t)(r->p - r->data);
    while (r->p < r->end && (infl__ply_space(*r->p) || *r->p == '\n')) r->line += *r->p++ == '\n';
    return r->line;
}

/* roles and attributes of the vertex and face properties */
static infl_status infl__ply_assign_roles(infl__ply_reader *r, infl__ply_element *e, int is_vertex, int read_attributes) {
    infl__mesh_builder *b = r->b;
    int32_t k, first_list = -1, have_indices = 0;
    for (k = 0; k < e->num_props; k++) {
        infl__ply_prop *pr = &r->props[e->first_prop + k];
        pr->role = INFL__PLY_ROLE_SKIP;
        pr->attr = -1;
        if (is_vertex && !pr->count_type) {
            if (strcmp(pr->name, "x") == 0) pr->role = INFL__PLY_ROLE_X;
            else if (strcmp(pr->name, "y") == 0) pr->role = INFL__PLY_ROLE_Y;
            else if (strcmp(pr->name, "z") == 0) pr->role = INFL__PLY_ROLE_Z;
        }
        if (!is_vertex && pr->count_type) {
            if (first_list < 0) first_list = k;
            if (!have_indices && (strcmp(pr->name, "vertex_indices") == 0 || strcmp(pr->name, "vertex_index") == 0)) {
                pr->role = INFL__PLY_ROLE_INDICES;
                have_indices = 1;
            }
        }
        if (!is_vertex && !pr->count_type && r->num_comment_groups > 0 && strcmp(pr->name, "face_group") == 0)
            pr->role = INFL__PLY_ROLE_GROUP;
    }
    if (!is_vertex && !have_indices) {
        if (first_list < 0) return infl__error(b->ctx, INFL_ERR_PARSE, "%s: face element has no list of vertex indices", b->name);
        r->props[e->first_prop + first_list].role = INFL__PLY_ROLE_INDICES;
    }
    if (is_vertex) {
        static const char *axes[] = {"x", "y", "z"};
        int a;
        for (a = 0; a < 3; a++) {
            int found = 0;
            for (k = 0; k < e->num_props; k++) found |= r->props[e->first_prop + k].role == INFL__PLY_ROLE_X + a;
            if (!found) return infl__error(b->ctx, INFL_ERR_PARSE, "%s: vertex element has no property '%s'", b->name, axes[a]);
        }
    }
    if (!read_attributes) return INFL_OK;
    for (k = 0; k < e->num_props; k++) { /* remaining scalars: attributes; NAME_0, NAME_1, ... join */
        infl__ply_prop *pr = &r->props[e->first_prop + k];
        size_t len = strlen(pr->name);
        int32_t comps = 1, j, a;
        if (pr->role != INFL__PLY_ROLE_SKIP || pr->count_type) continue;
        if (len > 2 && strcmp(pr->name + len - 2, "_0") == 0) {
            for (j = k + 1; j < e->num_props; j++) {
                const infl__ply_prop *nx = &r->props[e->first_prop + j];
                char want[80];
                snprintf(want, sizeof want, "%.*s_%d", (int)(len - 2), pr->name, j - k);
                if (nx->role != INFL__PLY_ROLE_SKIP || nx->count_type || strcmp(nx->name, want) != 0) break;
                comps++;
            }
            if (comps > 1) len -= 2;
        }
        a = infl__mb_add_attr(b, pr->name, len, is_vertex ? INFL_ATTR_VERTEX : INFL_ATTR_FACE, comps);
        if (a == -1) return INFL_ERR_NO_MEMORY;
        if (a == -2) continue; /* name too long: skipped */
        for (j = 0; j < comps; j++) {
            r->props[e->first_prop + k + j].role = INFL__PLY_ROLE_ATTR;
            r->props[e->first_prop + k + j].attr = a;
        }
        k += comps - 1;
    }
    return INFL_OK;
}

static infl_status infl__ply_element_data(infl__ply_reader *r, infl__ply_element *e, int kind /* 0 other, 1 vertex, 2 face */) {
    infl__mesh_builder *b = r->b;
    uint64_t item;
    infl_status s;
    for (item = 0; item < e->count; item++) {
        double xyz[3] = {0, 0, 0};
        int32_t k;
        int64_t where = infl__ply_where(r);
        if (kind == 2 && (s = infl__mb_begin_polygon(b, where)) != INFL_OK) return s;
        for (k = 0; k < e->num_props; k++) {
            const infl__ply_prop *pr = &r->props[e->first_prop + k];
            double v;
            if ((s = infl__ply_value(r, pr->count_type ? pr->count_type : pr->type, e, item, &v)) != INFL_OK) return s;
            if (pr->count_type) {
                uint64_t count, j;
                int size = infl__ply_type_size(pr->type);
                if (v < 0)
                    return infl__error(b->ctx, INFL_ERR_PARSE, "%s: %s %llu: negative list length", b->name, e->name, (unsigned long long)item);
                count = (uint64_t)v;
                if (count > (uint64_t)(r->end - r->p) / (uint64_t)(r->format == INFL__PLY_ASCII ? 1 : size))
                    return infl__error(b->ctx, INFL_ERR_PARSE, r->format == INFL__PLY_ASCII ? "%s:%lld: %s %llu: list of %llu values is longer than the file"
                                                                                           : "%s: byte offset %lld: %s %llu: list of %llu values is longer than the file",
                                       b->name, (long long)infl__ply_where(r), e->name, (unsigned long long)item, (unsigned long long)count);
                for (j = 0; j < count; j++) {
                    if ((s = infl__ply_value(r, pr->type, e, item, &v)) != INFL_OK) return s;
                    if (pr->role == INFL__PLY_ROLE_INDICES) {
                        if (!(v >= 0 && v <= 2147483647.0 && v == floor(v)))
                            return infl__error(b->ctx, INFL_ERR_PARSE, r->format == INFL__PLY_ASCII ? "%s:%lld: face %llu: bad vertex index %.17g"
                                                                                                   : "%s: byte offset %lld: face %llu: bad vertex index %.17g",
                                               b->name, (long long)where, (unsigned long long)item, v);
                        if ((s = infl__mb_index(b, (int32_t)v)) != INFL_OK) return s;
                    }
                }
            } else if (pr->role >= INFL__PLY_ROLE_X && pr->role <= INFL__PLY_ROLE_Z) {
                xyz[pr->role - INFL__PLY_ROLE_X] = v;
            } else if (pr->role == INFL__PLY_ROLE_GROUP) {
                if (!(v >= 0 && v < r->num_comment_groups && v == floor(v)))
                    return infl__error(b->ctx, INFL_ERR_PARSE, "%s: face %llu: face_group %.17g out of range (0..%d)", b->name,
                                       (unsigned long long)item, v, r->num_comment_groups - 1);
                b->poly_group[b->num_polys] = (int32_t)v;
            } else if (pr->role == INFL__PLY_ROLE_ATTR) {
                if ((s = infl__mb_attr_value(b, pr->attr, v)) != INFL_OK) return s;
            }
        }
        if (kind == 1 && (s = infl__mb_vertex(b, xyz[0], xyz[1], xyz[2], where)) != INFL_OK) return s;
        if (kind == 2 && (s = infl__mb_end_polygon(b)) != INFL_OK) return s;
        if ((item & 0xfffff) == 0xfffff &&
            (s = infl__progress(b->ctx, "read ply", (double)(r->p - r->data) / (double)(r->end - r->data + 1))) != INFL_OK)
            return s;
    }
    return INFL_OK;
}

static infl_status infl__ply_read(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                  const infl_mesh_read_opts *opts, infl_mesh *out) {
    infl__mesh_builder b;
    infl__ply_reader r;
    infl_status s;
    size_t k;
    uint64_t min_bytes = 0;
    int seen_vertex = 0, seen_face = 0;
    infl__mb_init(&b, ctx, name, opts);
    memset(&r, 0, sizeof r);
    r.b = &b;
    r.data = data;
    r.end = data + size;
    if ((s = infl__ply_header(&r)) != INFL_OK) goto done;
    b.where_is_offset = r.format != INFL__PLY_ASCII;
    /* counts against the bytes left: every item needs at least its fixed-size part
       (binary) or one character and a separator per value (ascii) */
    for (k = 0; k < r.num_elements; k++) {
        const infl__ply_element *e = &r.elements[k];
        uint64_t per = 0;
        int32_t j;
        for (j = 0; j < e->num_props; j++) {
            const infl__ply_prop *pr = &r.props[e->first_prop + j];
            per += r.format == INFL__PLY_ASCII ? 2u : (uint64_t)infl__ply_type_size(pr->count_type ? pr->count_type : pr->type);
        }
        if (per == 0 && e->count > 0)
            { s = infl__error(ctx, INFL_ERR_PARSE, "%s: element '%s' has items but no properties", name, e->name); goto done; }
        if (per && e->count > ((uint64_t)(r.end - r.p) + 1) / per) {
            s = infl__error(ctx, INFL_ERR_PARSE, "%s: header says %llu %s items, but only %llu bytes follow the header", name,
                            (unsigned long long)e->count, e->name, (unsigned long long)(r.end - r.p));
            goto done;
        }
        min_bytes += e->count * per;
        if (min_bytes > (uint64_t)(r.end - r.p) + 1) {
            s = infl__error(ctx, INFL_ERR_PARSE, "%s: the header's element counts need at least %llu bytes, only %llu follow the header",
                            name, (unsigned long long)min_bytes, (unsigned long long)(r.end - r.p));
            goto done;
        }
        if (strcmp(e->name, "vertex") == 0 || strcmp(e->name, "face") == 0) {
            int is_vertex = e->name[0] == 'v';
            if ((is_vertex && seen_vertex) || (!is_vertex && seen_face))
                { s = infl__error(ctx, INFL_ERR_PARSE, "%s: element '%s' given twice", name, e->name); goto done; }
            if (e->count > (uint64_t)INT32_MAX)
                { s = infl__error(ctx, INFL_ERR_PARSE, "%s: too many %s items (%llu)", name, e->name, (unsigned long long)e->count); goto done; }
            if (is_vertex) seen_vertex = 1;
            else seen_face = 1;
            if ((s = infl__ply_assign_roles(&r, &r.elements[k], is_vertex, opts ? opts->read_attributes : 1)) != INFL_OK) goto done;
        }
    }
    if (!seen_vertex) { s = infl__error(ctx, INFL_ERR_PARSE, "%s: no vertex element", name); goto done; }
    if (!seen_face) { s = infl__error(ctx, INFL_ERR_PARSE, "%s: no face element", name); goto done; }
    for (k = 0; k < r.num_elements; k++) {
        infl__ply_element *e = &r.elements[k];
        int kind = strcmp(e->name, "vertex") == 0 ? 1 : strcmp(e->name, "face") == 0 ? 2 : 0;
        if (kind == 1 && (s = infl__mb_reserve_vertices(&b, (size_t)e->count)) != INFL_OK) goto done;
        if (kind == 2) { /* a face_group property: poly_group gets allocated, each face overwrites its entry */
            int32_t j;
            for (j = 0; j < e->num_props; j++)
                if (r.props[e->first_prop + j].role == INFL__PLY_ROLE_GROUP) b.current_group = 0;
        }
        if ((s = infl__ply_element_data(&r, e, kind)) != INFL_OK) goto done;
    }
    s = infl__mb_finish(&b, out);
done:
    infl__free(ctx, r.props);
    infl__free(ctx, r.elements);
    infl__mb_free(&b);
    return s;
}

static void infl__ply_put_attr_names(infl__buf *o, const infl_mesh *mesh, int32_t domain) {
    int32_t i, c;
    for (i = 0; i < mesh->num_attributes; i++) {
        const infl_mesh_attribute *a = &mesh->attributes[i];
        if (a->domain != domain) continue;
        if (a->components == 1) infl__buf_printf(o, "property double %s\n", a->name);
        else
            for (c = 0; c < a->components; c++) infl__buf_printf(o, "property double %s_%d\n", a->name, c);
    }
}

static void infl__ply_put_attr_values(infl__buf *o, const infl_mesh *mesh, int32_t domain, size_t element) {
    int32_t i, c;
    for (i = 0; i < mesh->num_attributes; i++) {
        const infl_mesh_attribute *a = &mesh->attributes[i];
        if (a->domain != domain) continue;
        for (c = 0; c < a->components; c++) {
            infl__buf_puts(o, " ");
            infl__buf_double(o, a->values[element * (size_t)a->components + (size_t)c]);
        }
    }
}

infl_status infl__mesh_write_ply(infl_ctx *ctx, const infl_mesh *mesh, infl__buf *o) {
    int32_t i;
    infl_status s = infl__mesh_validate_arrays(ctx, mesh, "PLY writer");
    if (s) return s;
    for (i = 0; i < mesh->num_attributes; i++) {
        const char *n = mesh->attributes[i].name;
        if (!*n || strpbrk(n, " \t\r\n") || strcmp(n, "x") == 0 || strcmp(n, "y") == 0 || strcmp(n, "z") == 0 ||
            strcmp(n, "face_group") == 0 || strcmp(n, "vertex_indices") == 0)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "PLY writer: attribute name '%s' cannot be a PLY property", n);
    }
    infl__buf_printf(o, "ply\nformat ascii 1.0\ncomment inflatable %s\n", infl_version_string());
    if (mesh->face_group) {
        for (i = 0; i < mesh->num_groups; i++) {
            const char *p;
            infl__buf_puts(o, "comment group ");
            for (p = mesh->group_names[i]; *p; p++) {
                char c = (unsigned char)*p < 32 ? '_' : *p;
                infl__buf_append(o, &c, 1);
            }
            if (!mesh->group_names[i][0]) infl__buf_puts(o, "_");
            infl__buf_puts(o, "\n");
        }
    }
    infl__buf_printf(o, "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n", mesh->num_vertices);
    infl__ply_put_attr_names(o, mesh, INFL_ATTR_VERTEX);
    infl__buf_printf(o, "element face %d\nproperty list uchar int vertex_indices\n", mesh->num_triangles);
    if (mesh->face_group && mesh->num_groups > 0) infl__buf_puts(o, "property int face_group\n");
    infl__ply_put_attr_names(o, mesh, INFL_ATTR_FACE);
    infl__buf_puts(o, "end_header\n");
    for (i = 0; i < mesh->num_vertices; i++) {
        const double *v = mesh->vertices + 3 * (size_t)i;
        infl__buf_double(o, v[0]);
        infl__buf_puts(o, " ");
        infl__buf_double(o, v[1]);
        infl__buf_puts(o, " ");
        infl__buf_double(o, v[2]);
        infl__ply_put_attr_values(o, mesh, INFL_ATTR_VERTEX, (size_t)i);
        infl__buf_puts(o, "\n");
    }
    for (i = 0; i < mesh->num_triangles; i++) {
        const int32_t *t = mesh->triangles + 3 * (size_t)i;
        infl__buf_printf(o, "3 %d %d %d", t[0], t[1], t[2]);
        if (mesh->face_group && mesh->num_groups > 0) infl__buf_printf(o, " %d", mesh->face_group[i]);
        infl__ply_put_attr_values(o, mesh, INFL_ATTR_FACE, (size_t)i);
        infl__buf_puts(o, "\n");
    }
    if (o->failed) return infl__no_memory(ctx, "PLY writer");
    return INFL_OK;
}
