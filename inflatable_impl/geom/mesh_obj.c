/* geom — Wavefront OBJ: reader and writer.
   Reads v (x y z [w]), f with v, v/vt, v//vn, v/vt/vn and negative (relative) indices,
   n-gons (triangulated), g/o groups (face groups), comments, CRLF, backslash line
   continuation; vt/vn/l/s/usemtl/... are skipped. Our own comment conventions, which
   other programs ignore: "#g NAME" lists the group names in order, and
   "# attr NAME vertex|face COMPONENTS" followed by "#a" lines of values holds an attribute. */
#include "geom_mesh.h"
#include <string.h>

typedef struct infl__obj_reader {
    infl__mesh_builder *b;
    int64_t line;
    int64_t num_texcoords, num_normals;
    int32_t current_attr;      /* attribute the "#a" lines fill, -1 none */
    int read_attributes;
} infl__obj_reader;

static int infl__obj_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }

static const char *infl__obj_skip(const char *p, const char *end) {
    while (p < end && infl__obj_space(*p)) p++;
    return p;
}

/* integer index of a face corner; 0 if none parsed */
static size_t infl__obj_int(const char *p, const char *end, int64_t *out) {
    const char *q = p;
    int neg = 0;
    int64_t v = 0;
    if (q < end && (*q == '-' || *q == '+')) neg = (*q++ == '-');
    if (q >= end || *q < '0' || *q > '9') return 0;
    while (q < end && *q >= '0' && *q <= '9') {
        if (v < ((int64_t)1 << 40)) v = v * 10 + (*q - '0');
        q++;
    }
    *out = neg ? -v : v;
    return (size_t)(q - p);
}

static infl_status infl__obj_face(infl__obj_reader *r, const char *p, const char *end) {
    infl__mesh_builder *b = r->b;
    infl_status s = infl__mb_begin_polygon(b, r->line);
    int32_t corner = 0;
    if (s) return s;
    for (;;) {
        int64_t vi, other;
        size_t n;
        int part;
        p = infl__obj_skip(p, end);
        if (p >= end) break;
        n = infl__obj_int(p, end, &vi);
        if (n == 0) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: expected a vertex index", b->name, (long long)r->line, corner + 1);
        p += n;
        if (vi == 0) return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: vertex index 0 (indices start at 1)", b->name, (long long)r->line, corner + 1);
        if (vi < 0) {
            if (-vi > (int64_t)b->num_vertices)
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: relative index %lld but only %zu vertices so far",
                                   b->name, (long long)r->line, corner + 1, (long long)vi, b->num_vertices);
            vi = (int64_t)b->num_vertices + vi + 1;
        }
        if (vi > (int64_t)INT32_MAX)
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: vertex index %lld out of range", b->name, (long long)r->line, corner + 1, (long long)vi);
        for (part = 0; part < 2 && p < end && *p == '/'; part++) { /* /vt and /vn */
            p++;
            n = infl__obj_int(p, end, &other);
            if (n == 0) {
                if (part == 0 && p < end && *p == '/') continue; /* v//vn */
                if (p >= end || infl__obj_space(*p)) break;
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: bad %s index", b->name, (long long)r->line, corner + 1, part ? "normal" : "texture");
            }
            p += n;
            if (other == 0 || (other < 0 && -other > (part ? r->num_normals : r->num_texcoords)))
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: %s index %lld out of range", b->name,
                                   (long long)r->line, corner + 1, part ? "normal" : "texture", (long long)other);
        }
        if (p < end && !infl__obj_space(*p))
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: face corner %d: unexpected character '%c'", b->name,
                               (long long)r->line, corner + 1, (*p >= 32 && *p < 127) ? *p : '?');
        s = infl__mb_index(b, (int32_t)(vi - 1));
        if (s) return s;
        corner++;
    }
    return infl__mb_end_polygon(b);
}

static infl_status infl__obj_numbers(infl__obj_reader *r, const char *p, const char *end, double *v, int want, int *got) {
    int k = 0;
    for (;;) {
        size_t n;
        double x;
        p = infl__obj_skip(p, end);
        if (p >= end) break;
        n = infl__parse_double(p, end, &x);
        if (n == 0 || (p + n < end && !infl__obj_space(p[n])))
            return infl__error(r->b->ctx, INFL_ERR_PARSE, "%s:%lld: number %d: cannot read '%.*s'", r->b->name, (long long)r->line,
                               k + 1, (int)((end - p) > 20 ? 20 : (end - p)), p);
        if (k < want) v[k] = x;
        k++;
        p += n;
    }
    *got = k;
    return INFL_OK;
}

static int infl__obj_keyword(const char *p, const char *end, const char *kw) {
    size_t n = strlen(kw);
    return (size_t)(end - p) >= n && memcmp(p, kw, n) == 0 && ((size_t)(end - p) == n || infl__obj_space(p[n]));
}

/* trimmed rest of the line */
static void infl__obj_rest(const char *p, const char *end, const char **s, size_t *n) {
    p = infl__obj_skip(p, end);
    while (end > p && infl__obj_space(end[-1])) end--;
    *s = p;
    *n = (size_t)(end - p);
}

static infl_status infl__obj_comment(infl__obj_reader *r, const char *p, const char *end) {
    infl__mesh_builder *b = r->b;
    const char *s;
    size_t n;
    if (infl__obj_keyword(p, end, "#g")) {
        infl__obj_rest(p + 2, end, &s, &n);
        if (n && infl__mb_group(b, s, n) < 0) return INFL_ERR_NO_MEMORY;
    } else if (infl__obj_keyword(p, end, "#a")) {
        if (r->current_attr >= 0) {
            double v[1];
            int got;
            const char *q = p + 2;
            for (;;) {
                size_t k;
                q = infl__obj_skip(q, end);
                if (q >= end) break;
                k = infl__parse_double(q, end, v);
                if (k == 0 || (q + k < end && !infl__obj_space(q[k])))
                    return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: attribute value: cannot read '%.*s'", b->name,
                                       (long long)r->line, (int)((end - q) > 20 ? 20 : (end - q)), q);
                if (infl__mb_attr_value(b, r->current_attr, v[0])) return INFL_ERR_NO_MEMORY;
                q += k;
            }
            (void)got;
        }
    } else if (r->read_attributes && (size_t)(end - p) > 7 && memcmp(p, "# attr", 6) == 0 && infl__obj_space(p[6])) {
        /* # attr NAME vertex|face COMPONENTS */
        const char *q = infl__obj_skip(p + 6, end), *name = q, *dom;
        size_t name_len, dom_len;
        int64_t components = 0;
        int32_t domain;
        while (q < end && !infl__obj_space(*q)) q++;
        name_len = (size_t)(q - name);
        q = infl__obj_skip(q, end);
        dom = q;
        while (q < end && !infl__obj_space(*q)) q++;
        dom_len = (size_t)(q - dom);
        q = infl__obj_skip(q, end);
        if (dom_len == 6 && memcmp(dom, "vertex", 6) == 0) domain = INFL_ATTR_VERTEX;
        else if (dom_len == 4 && memcmp(dom, "face", 4) == 0) domain = INFL_ATTR_FACE;
        else return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: attribute '%.*s': domain must be vertex or face", b->name,
                                (long long)r->line, (int)(name_len > 31 ? 31 : name_len), name);
        if (infl__parse_int64(q, end, &components) == 0 || components < 1 || components > 64)
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: attribute '%.*s': component count must be 1..64", b->name,
                               (long long)r->line, (int)(name_len > 31 ? 31 : name_len), name);
        r->current_attr = infl__mb_add_attr(b, name, name_len, domain, (int32_t)components);
        if (r->current_attr == -1) return INFL_ERR_NO_MEMORY;
        if (r->current_attr == -2)
            return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: attribute name must have 1..31 characters", b->name, (long long)r->line);
    }
    return INFL_OK;
}

static infl_status infl__obj_line(infl__obj_reader *r, const char *p, const char *end) {
    infl__mesh_builder *b = r->b;
    p = infl__obj_skip(p, end);
    if (p >= end) return INFL_OK;
    if (memchr(p, 0, (size_t)(end - p)))
        return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: binary data (NUL byte) in a text file", b->name, (long long)r->line);
    switch (p[0]) {
    case '#': return infl__obj_comment(r, p, end);
    case 'v':
        if (infl__obj_keyword(p, end, "v")) {
            double xyz[3];
            int got = 0;
            infl_status s = infl__obj_numbers(r, p + 1, end, xyz, 3, &got);
            if (s) return s;
            if (got < 3)
                return infl__error(b->ctx, INFL_ERR_PARSE, "%s:%lld: vertex with %d coordinates (3 needed)", b->name, (long long)r->line, got);
            return infl__mb_vertex(b, xyz[0], xyz[1], xyz[2], r->line);
        }
        if (infl__obj_keyword(p, end, "vt")) r->num_texcoords++;
        else if (infl__obj_keyword(p, end, "vn")) r->num_normals++;
        return INFL_OK;
    case 'f':
        if (infl__obj_keyword(p, end, "f")) return infl__obj_face(r, p + 1, end);
        return INFL_OK;
    case 'g': case 'o':
        if (infl__obj_keyword(p, end, "g") || infl__obj_keyword(p, end, "o")) {
            const char *s;
            size_t n;
            infl__obj_rest(p + 1, end, &s, &n);
            if (n == 0) { s = "default"; n = 7; }
            b->current_group = infl__mb_group(b, s, n);
            if (b->current_group < 0) return INFL_ERR_NO_MEMORY;
        }
        return INFL_OK;
    default: return INFL_OK; /* vp, l, p, s, usemtl, mtllib, curves: not meshes */
    }
}

static infl_status infl__obj_read(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                  const infl_mesh_read_opts *opts, infl_mesh *out) {
    infl__mesh_builder b;
    infl__obj_reader r;
    const char *p = data, *end = data + size;
    char *joined = NULL;          /* lines joined by backslash continuation */
    size_t joined_cap = 0;
    infl_status s = INFL_OK;
    infl__mb_init(&b, ctx, name, opts);
    b.index_base = 1;
    memset(&r, 0, sizeof r);
    r.b = &b;
    r.current_attr = -1;
    r.read_attributes = opts ? opts->read_attributes : 1;
    r.line = 0;
    /* a rough guess of the vertex count saves regrowing: never more than the file can hold */
    if (size / 16 > 0 && (s = infl__mb_reserve_vertices(&b, size / 64 + 1)) != INFL_OK) goto done;
    while (p < end) {
        const char *eol = (const char *)memchr(p, '\n', (size_t)(end - p)), *line_end;
        const char *next;
        int64_t first_line = ++r.line;
        if (!eol) eol = end;
        next = eol < end ? eol + 1 : end;
        line_end = eol;
        if (line_end > p && line_end[-1] == '\r') line_end--;
        if (line_end > p && line_end[-1] == '\\') { /* continuation: join into a scratch buffer */
            size_t len = 0;
            for (;;) {
                size_t piece = (size_t)(line_end - p) - ((line_end > p && line_end[-1] == '\\') ? 1 : 0);
                int cont = line_end > p && line_end[-1] == '\\';
                if (!infl__grow(ctx, (void **)&joined, 1, &joined_cap, len + piece + 2)) { s = infl__no_memory(ctx, name); goto done; }
                memcpy(joined + len, p, piece);
                len += piece;
                joined[len++] = ' ';
                p = next;
                if (!cont || p >= end) break;
                r.line++;
                eol = (const char *)memchr(p, '\n', (size_t)(end - p));
                if (!eol) eol = end;
                next = eol < end ? eol + 1 : end;
                line_end = eol;
                if (line_end > p && line_end[-1] == '\r') line_end--;
            }
            {
                int64_t last_line = r.line;
                r.line = first_line;
                s = infl__obj_line(&r, joined, joined + len);
                r.line = last_line;
            }
        } else {
            s = infl__obj_line(&r, p, line_end);
            p = next;
        }
        if (s) goto done;
        if ((r.line & 0xfffff) == 0 && (s = infl__progress(ctx, "read obj", (double)(p - data) / (double)size)) != INFL_OK) goto done;
    }
    s = infl__mb_finish(&b, out);
done:
    infl__free(ctx, joined);
    infl__mb_free(&b);
    return s;
}

static void infl__obj_put_name(infl__buf *o, const char *name) {
    const char *p;
    if (!*name) { infl__buf_puts(o, "_"); return; }
    for (p = name; *p; p++) {
        char c = (unsigned char)*p < 32 ? '_' : *p;
        infl__buf_append(o, &c, 1);
    }
}

infl_status infl__mesh_write_obj(infl_ctx *ctx, const infl_mesh *mesh, infl__buf *o) {
    int32_t i, g = -1;
    infl_status s = infl__mesh_validate_arrays(ctx, mesh, "OBJ writer");
    if (s) return s;
    for (i = 0; i < mesh->num_attributes; i++) { /* "# attr NAME ..." needs one word */
        const char *n = mesh->attributes[i].name;
        if (!*n || strpbrk(n, " \t\r\n\v\f"))
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "OBJ writer: attribute name '%s' must be one word", n);
    }
    infl__buf_printf(o, "# inflatable %s OBJ: %d vertices, %d triangles\n", infl_version_string(), mesh->num_vertices,
                     mesh->num_triangles);
    for (i = 0; i < mesh->num_groups; i++) {
        infl__buf_puts(o, "#g ");
        infl__obj_put_name(o, mesh->group_names[i]);
        infl__buf_puts(o, "\n");
    }
    for (i = 0; i < mesh->num_vertices; i++) {
        const double *v = mesh->vertices + 3 * (size_t)i;
        infl__buf_puts(o, "v ");
        infl__buf_double(o, v[0]);
        infl__buf_puts(o, " ");
        infl__buf_double(o, v[1]);
        infl__buf_puts(o, " ");
        infl__buf_double(o, v[2]);
        infl__buf_puts(o, "\n");
    }
    for (i = 0; i < mesh->num_triangles; i++) {
        const int32_t *t = mesh->triangles + 3 * (size_t)i;
        if (mesh->face_group && mesh->face_group[i] != g) {
            g = mesh->face_group[i];
            infl__buf_puts(o, "g ");
            infl__obj_put_name(o, mesh->group_names[g]);
            infl__buf_puts(o, "\n");
        }
        infl__buf_printf(o, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    for (i = 0; i < mesh->num_attributes; i++) {
        const infl_mesh_attribute *a = &mesh->attributes[i];
        size_t n = (size_t)(a->domain == INFL_ATTR_VERTEX ? mesh->num_vertices : mesh->num_triangles), e;
        int32_t c;
        infl__buf_printf(o, "# attr %s %s %d\n", a->name, a->domain == INFL_ATTR_VERTEX ? "vertex" : "face", a->components);
        for (e = 0; e < n; e++) {
            infl__buf_puts(o, "#a");
            for (c = 0; c < a->components; c++) {
                infl__buf_puts(o, " ");
                infl__buf_double(o, a->values[e * (size_t)a->components + (size_t)c]);
            }
            infl__buf_puts(o, "\n");
        }
    }
    if (o->failed) return infl__no_memory(ctx, "OBJ writer");
    return INFL_OK;
}
