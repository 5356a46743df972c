/* geom — the mesh every reader fills: growable vertices, polygons (CSR), groups and
   attributes; finishing checks the indices, triangulates the polygons and moves the
   arrays into an infl_mesh. Also infl_mesh_free / infl_mesh_copy. */
#include "geom_mesh.h"
#include <math.h>
#include <string.h>

typedef struct infl__mb_attr {
    infl_mesh_attribute attr;
    size_t len, cap;            /* values held */
} infl__mb_attr;

typedef struct infl__mesh_builder {
    infl_ctx *ctx;
    const char *name;           /* file name for messages */
    const infl_mesh_read_opts *opts;
    int index_base;             /* 1: indices printed 1-based in messages (OBJ) */
    int where_is_offset;        /* poly_where holds byte offsets (binary files), else line numbers */
    double *positions;          /* 3 per vertex */
    size_t num_vertices, cap_positions;
    int32_t *poly_indices;
    size_t num_indices, cap_indices;
    int64_t *poly_offsets;      /* num_polys + 1 */
    int64_t *poly_where;
    int32_t *poly_group;        /* allocated once a group exists */
    size_t num_polys, cap_polys, cap_groups_of_polys;
    char **group_names;
    int32_t num_groups;
    size_t cap_group_names;
    int32_t *group_hash;        /* open addressing, -1 empty */
    size_t group_hash_cap;
    int32_t current_group;      /* -1: none yet */
    infl__mb_attr *attrs;
    int32_t num_attrs;
    size_t cap_attrs;
} infl__mesh_builder;

static void infl__mb_init(infl__mesh_builder *b, infl_ctx *ctx, const char *name, const infl_mesh_read_opts *opts) {
    memset(b, 0, sizeof *b);
    b->ctx = ctx;
    b->name = name;
    b->opts = opts;
    b->current_group = -1;
}

static void infl__mb_free(infl__mesh_builder *b) {
    int32_t i;
    infl_ctx *ctx = b->ctx;
    infl__free(ctx, b->positions);
    infl__free(ctx, b->poly_indices);
    infl__free(ctx, b->poly_offsets);
    infl__free(ctx, b->poly_where);
    infl__free(ctx, b->poly_group);
    for (i = 0; i < b->num_groups; i++) infl__free(ctx, b->group_names[i]);
    infl__free(ctx, b->group_names);
    infl__free(ctx, b->group_hash);
    for (i = 0; i < b->num_attrs; i++) infl__free(ctx, b->attrs[i].attr.values);
    infl__free(ctx, b->attrs);
    memset(b, 0, sizeof *b);
}

static infl_status infl__mb_oom(infl__mesh_builder *b) { return infl__no_memory(b->ctx, b->name); }

static infl_status infl__mb_reserve_vertices(infl__mesh_builder *b, size_t n) {
    if (!infl__grow(b->ctx, (void **)&b->positions, sizeof(double), &b->cap_positions, 3 * n)) return infl__mb_oom(b);
    return INFL_OK;
}

static infl_status infl__mb_vertex(infl__mesh_builder *b, double x, double y, double z, int64_t where) {
    double *p;
    if (!(isfinite(x) && isfinite(y) && isfinite(z))) {
        return infl__error(b->ctx, INFL_ERR_PARSE, b->where_is_offset ? "%s: byte offset %lld: vertex %zu has a non-finite coordinate"
                                                                     : "%s:%lld: vertex %zu has a non-finite coordinate",
                           b->name, (long long)where, b->num_vertices + (size_t)b->index_base);
    }
    if (b->num_vertices >= (size_t)INT32_MAX)
        return infl__error(b->ctx, INFL_ERR_PARSE, "%s: more than 2^31 vertices", b->name);
    if (3 * (b->num_vertices + 1) > b->cap_positions &&
        !infl__grow(b->ctx, (void **)&b->positions, sizeof(double), &b->cap_positions, 3 * (b->num_vertices + 1)))
        return infl__mb_oom(b);
    p = b->positions + 3 * b->num_vertices++;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    return INFL_OK;
}

/* Begin a polygon; then infl__mb_index for each corner; then infl__mb_end_polygon. */
static infl_status infl__mb_begin_polygon(infl__mesh_builder *b, int64_t where) {
    if (b->num_polys + 2 > b->cap_polys) {
        size_t cap = b->cap_polys, cap2 = b->cap_polys;
        if (!infl__grow(b->ctx, (void **)&b->poly_offsets, sizeof(int64_t), &cap, b->num_polys + 2)) return infl__mb_oom(b);
        if (!infl__grow(b->ctx, (void **)&b->poly_where, sizeof(int64_t), &cap2, cap)) return infl__mb_oom(b);
        b->cap_polys = cap;
        if (b->poly_group) {
            size_t cap3 = b->cap_groups_of_polys;
            if (!infl__grow(b->ctx, (void **)&b->poly_group, sizeof(int32_t), &cap3, cap)) return infl__mb_oom(b);
            b->cap_groups_of_polys = cap3;
        }
    }
    if (b->current_group >= 0 && !b->poly_group) {
        size_t i;
        b->cap_groups_of_polys = 0;
        if (!infl__grow(b->ctx, (void **)&b->poly_group, sizeof(int32_t), &b->cap_groups_of_polys, b->cap_polys))
            return infl__mb_oom(b);
        for (i = 0; i < b->num_polys; i++) b->poly_group[i] = -1; /* fixed in finish: "default" group */
    }
    if (b->num_polys == 0) b->poly_offsets[0] = 0;
    b->poly_where[b->num_polys] = where;
    if (b->poly_group) b->poly_group[b->num_polys] = b->current_group;
    return INFL_OK;
}

static infl_status infl__mb_index(infl__mesh_builder *b, int32_t index) {
    if (b->num_indices + 1 > b->cap_indices &&
        !infl__grow(b->ctx, (void **)&b->poly_indices, sizeof(int32_t), &b->cap_indices, b->num_indices + 1))
        return infl__mb_oom(b);
    b->poly_indices[b->num_indices++] = index;
    return INFL_OK;
}

static infl_status infl__mb_end_polygon(infl__mesh_builder *b) {
    int64_t start = b->poly_offsets[b->num_polys];
    int64_t n = (int64_t)b->num_indices - start;
    if (n < 3) {
        infl_status s = infl__error(b->ctx, INFL_ERR_PARSE,
                                    b->where_is_offset ? "%s: byte offset %lld: face with %lld vertices (at least 3 needed)"
                                                       : "%s:%lld: face with %lld vertices (at least 3 needed)",
                                    b->name, (long long)b->poly_where[b->num_polys], (long long)n);
        return s;
    }
    if ((int64_t)b->num_indices > (int64_t)INT32_MAX)
        return infl__error(b->ctx, INFL_ERR_PARSE, "%s: more than 2^31 face corners", b->name);
    b->num_polys++;
    b->poly_offsets[b->num_polys] = (int64_t)b->num_indices;
    return INFL_OK;
}

static uint32_t infl__mb_hash(const char *s, size_t n) {
    uint32_t h = 2166136261u;
    size_t i;
    for (i = 0; i < n; i++) h = (h ^ (unsigned char)s[i]) * 16777619u;
    return h;
}

/* Group index of name[0..n), created if new; -1 on no memory (message set). */
static int32_t infl__mb_group(infl__mesh_builder *b, const char *name, size_t n) {
    size_t mask, k;
    if (2 * (size_t)(b->num_groups + 1) > b->group_hash_cap) {
        size_t cap = b->group_hash_cap ? 2 * b->group_hash_cap : 16, i;
        int32_t *table = INFL__NEW(b->ctx, int32_t, cap);
        int32_t g;
        if (!table) { infl__mb_oom(b); return -1; }
        for (i = 0; i < cap; i++) table[i] = -1;
        for (g = 0; g < b->num_groups; g++) {
            const char *gn = b->group_names[g];
            k = infl__mb_hash(gn, strlen(gn)) & (cap - 1);
            while (table[k] >= 0) k = (k + 1) & (cap - 1);
            table[k] = g;
        }
        infl__free(b->ctx, b->group_hash);
        b->group_hash = table;
        b->group_hash_cap = cap;
    }
    mask = b->group_hash_cap - 1;
    k = infl__mb_hash(name, n) & mask;
    while (b->group_hash[k] >= 0) {
        const char *gn = b->group_names[b->group_hash[k]];
        if (strlen(gn) == n && memcmp(gn, name, n) == 0) return b->group_hash[k];
        k = (k + 1) & mask;
    }
    if (!infl__grow(b->ctx, (void **)&b->group_names, sizeof(char *), &b->cap_group_names, (size_t)b->num_groups + 1)) {
        infl__mb_oom(b);
        return -1;
    }
    {
        char *copy = (char *)infl__alloc(b->ctx, n + 1);
        if (!copy) { infl__mb_oom(b); return -1; }
        memcpy(copy, name, n);
        copy[n] = 0;
        b->group_names[b->num_groups] = copy;
    }
    b->group_hash[k] = b->num_groups;
    return b->num_groups++;
}

/* New attribute (values appended with infl__mb_attr_value); returns its index or -1 (message set). */
static int32_t infl__mb_add_attr(infl__mesh_builder *b, const char *name, size_t n, int32_t domain, int32_t components) {
    infl__mb_attr *a;
    if (n == 0 || n >= sizeof(a->attr.name) || components < 1) return -2; /* not representable: caller skips */
    if (!infl__grow(b->ctx, (void **)&b->attrs, sizeof(infl__mb_attr), &b->cap_attrs, (size_t)b->num_attrs + 1)) {
        infl__mb_oom(b);
        return -1;
    }
    a = &b->attrs[b->num_attrs];
    memset(a, 0, sizeof *a);
    memcpy(a->attr.name, name, n);
    a->attr.name[n] = 0;
    a->attr.domain = domain;
    a->attr.components = components;
    return b->num_attrs++;
}

static infl_status infl__mb_attr_value(infl__mesh_builder *b, int32_t attr, double v) {
    infl__mb_attr *a = &b->attrs[attr];
    if (a->len + 1 > a->cap && !infl__grow(b->ctx, (void **)&a->attr.values, sizeof(double), &a->cap, a->len + 1))
        return infl__mb_oom(b);
    a->attr.values[a->len++] = v;
    return INFL_OK;
}

int infl__mesh_face_is_degenerate(const infl_mesh *mesh, int32_t f) {
    const int32_t *t = mesh->triangles + 3 * (size_t)f;
    const double *a, *b, *c;
    double e1[3], e2[3], e3[3], n[3], l1, l2, l3, lmax, area2;
    int k;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return 1;
    a = mesh->vertices + 3 * (size_t)t[0];
    b = mesh->vertices + 3 * (size_t)t[1];
    c = mesh->vertices + 3 * (size_t)t[2];
    for (k = 0; k < 3; k++) {
        e1[k] = b[k] - a[k];
        e2[k] = c[k] - a[k];
        e3[k] = c[k] - b[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    area2 = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    l1 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    l2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    l3 = e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2];
    lmax = l1 > l2 ? l1 : l2;
    lmax = lmax > l3 ? lmax : l3;
    return !(area2 > 2e-14 * lmax);
}

int infl__mesh_triangulate_polygon(const double *positions, const int32_t *idx, int32_t n, int32_t *tris);

/* Checks indices, triangulates, moves everything into out. */
static infl_status infl__mb_finish(infl__mesh_builder *b, infl_mesh *out) {
    infl_ctx *ctx = b->ctx;
    size_t p, num_tris = 0, t, kept;
    int32_t *tris = NULL, *face_group = NULL, *tri_poly = NULL, a;
    infl_mesh m;
    int need_default = 0;
    memset(&m, 0, sizeof m);
    if (b->num_polys == 0) return infl__error(ctx, INFL_ERR_PARSE, "%s: no faces", b->name);
    if (b->num_vertices == 0) return infl__error(ctx, INFL_ERR_PARSE, "%s: no vertices", b->name);
    for (p = 0; p < b->num_polys; p++) {
        int64_t i;
        for (i = b->poly_offsets[p]; i < b->poly_offsets[p + 1]; i++) {
            int32_t v = b->poly_indices[i];
            if (v < 0 || (size_t)v >= b->num_vertices) {
                return infl__error(ctx, INFL_ERR_PARSE,
                                   b->where_is_offset ? "%s: byte offset %lld: face %zu: vertex index %lld out of range (%d..%zu)"
                                                      : "%s:%lld: face %zu: vertex index %lld out of range (%d..%zu)",
                                   b->name, (long long)b->poly_where[p], p + (size_t)b->index_base,
                                   (long long)v + b->index_base, b->index_base, b->num_vertices - 1 + (size_t)b->index_base);
            }
        }
        num_tris += (size_t)(b->poly_offsets[p + 1] - b->poly_offsets[p] - 2);
    }
    if (num_tris > (size_t)INT32_MAX / 3) return infl__error(ctx, INFL_ERR_PARSE, "%s: too many triangles", b->name);
    for (a = 0; a < b->num_attrs; a++) {
        const infl__mb_attr *at = &b->attrs[a];
        size_t want = (size_t)at->attr.components * (at->attr.domain == INFL_ATTR_VERTEX ? b->num_vertices : b->num_polys);
        if (at->len != want)
            return infl__error(ctx, INFL_ERR_PARSE, "%s: attribute '%s' has %zu values, expected %zu", b->name,
                               at->attr.name, at->len, want);
    }
    tris = INFL__NEW(ctx, int32_t, 3 * num_tris);
    tri_poly = INFL__NEW(ctx, int32_t, num_tris);
    if (!tris || !tri_poly) goto oom;
    for (p = 0, t = 0; p < b->num_polys; p++) {
        int32_t n = (int32_t)(b->poly_offsets[p + 1] - b->poly_offsets[p]), k;
        infl__mesh_triangulate_polygon(b->positions, b->poly_indices + b->poly_offsets[p], n, tris + 3 * t);
        for (k = 0; k < n - 2; k++) tri_poly[t + (size_t)k] = (int32_t)p;
        t += (size_t)(n - 2);
    }
    m.num_vertices = (int32_t)b->num_vertices;
    m.num_triangles = (int32_t)num_tris;
    m.vertices = b->positions;
    m.triangles = tris;
    /* drop degenerate triangles if asked */
    kept = num_tris;
    if (b->opts && b->opts->drop_degenerate) {
        for (t = 0, kept = 0; t < num_tris; t++) {
            if (infl__mesh_face_is_degenerate(&m, (int32_t)t)) continue;
            memmove(tris + 3 * kept, tris + 3 * t, 3 * sizeof(int32_t));
            tri_poly[kept++] = tri_poly[t];
        }
        if (kept == 0) {
            infl__free(ctx, tris);
            infl__free(ctx, tri_poly);
            return infl__error(ctx, INFL_ERR_PARSE, "%s: every face is degenerate", b->name);
        }
        m.num_triangles = (int32_t)kept;
    }
    if (b->poly_group) {
        for (p = 0; p < b->num_polys; p++)
            if (b->poly_group[p] < 0) need_default = 1;
        if (need_default) {
            int32_t g = infl__mb_group(b, "default", 7);
            if (g < 0) goto oom;
            for (p = 0; p < b->num_polys; p++)
                if (b->poly_group[p] < 0) b->poly_group[p] = g;
        }
        face_group = INFL__NEW(ctx, int32_t, kept);
        if (!face_group) goto oom;
        for (t = 0; t < kept; t++) face_group[t] = b->poly_group[tri_poly[t]];
    }
    /* face attributes: one value set per polygon -> per triangle */
    for (a = 0; a < b->num_attrs; a++) {
        infl__mb_attr *at = &b->attrs[a];
        if (at->attr.domain == INFL_ATTR_FACE) {
            size_t c = (size_t)at->attr.components;
            double *v = INFL__NEW(ctx, double, c * kept + 1);
            if (!v) goto oom;
            for (t = 0; t < kept; t++) memcpy(v + c * t, at->attr.values + c * (size_t)tri_poly[t], c * sizeof(double));
            infl__free(ctx, at->attr.values);
            at->attr.values = v;
        } else if (!at->attr.values) {
            at->attr.values = INFL__NEW(ctx, double, 1);
            if (!at->attr.values) goto oom;
        }
    }
    if (b->num_attrs) {
        m.attributes = INFL__NEW(ctx, infl_mesh_attribute, b->num_attrs);
        if (!m.attributes) goto oom;
        for (a = 0; a < b->num_attrs; a++) {
            m.attributes[a] = b->attrs[a].attr;
            b->attrs[a].attr.values = NULL;
        }
        m.num_attributes = b->num_attrs;
    }
    if (b->num_groups) {
        m.num_groups = b->num_groups;
        m.group_names = b->group_names;
        m.face_group = face_group;
        b->group_names = NULL;
        b->num_groups = 0;
    } else {
        infl__free(ctx, face_group);
    }
    infl__free(ctx, tri_poly);
    if (kept < num_tris) {
        int32_t *shrunk = (int32_t *)infl__realloc(ctx, tris, 3 * kept * sizeof(int32_t));
        if (shrunk) m.triangles = shrunk;
    }
    b->positions = NULL;
    *out = m;
    return INFL_OK;
oom:
    infl__free(ctx, tris);
    infl__free(ctx, tri_poly);
    infl__free(ctx, face_group);
    return infl__mb_oom(b);
}

void infl_mesh_free(infl_ctx *ctx, infl_mesh *mesh) {
    int32_t i;
    if (!mesh) return;
    infl__free(ctx, mesh->vertices);
    infl__free(ctx, mesh->triangles);
    if (mesh->attributes)
        for (i = 0; i < mesh->num_attributes; i++) infl__free(ctx, mesh->attributes[i].values);
    infl__free(ctx, mesh->attributes);
    if (mesh->group_names)
        for (i = 0; i < mesh->num_groups; i++) infl__free(ctx, mesh->group_names[i]);
    infl__free(ctx, mesh->group_names);
    infl__free(ctx, mesh->face_group);
    memset(mesh, 0, sizeof *mesh);
}

infl_status infl__mesh_validate_arrays(infl_ctx *ctx, const infl_mesh *mesh, const char *what) {
    int32_t i;
    size_t k;
    if (!mesh) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: no mesh given", what);
    if (mesh->num_vertices < 0 || mesh->num_triangles < 0 || mesh->num_triangles > INT32_MAX / 3)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: negative or too large vertex or triangle count", what);
    if ((mesh->num_vertices && !mesh->vertices) || (mesh->num_triangles && !mesh->triangles))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: vertex or triangle array missing", what);
    for (k = 0; k < 3 * (size_t)mesh->num_triangles; k++) {
        int32_t v = mesh->triangles[k];
        if (v < 0 || v >= mesh->num_vertices)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: triangle %zu: vertex index %d out of range (0..%d)",
                               what, k / 3, v, mesh->num_vertices - 1);
    }
    if (mesh->num_attributes < 0 || (mesh->num_attributes && !mesh->attributes))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: bad attribute list", what);
    for (i = 0; i < mesh->num_attributes; i++) {
        const infl_mesh_attribute *a = &mesh->attributes[i];
        int32_t n = a->domain == INFL_ATTR_VERTEX ? mesh->num_vertices : mesh->num_triangles;
        if ((a->domain != INFL_ATTR_VERTEX && a->domain != INFL_ATTR_FACE) || a->components < 1 ||
            (n > 0 && !a->values) || memchr(a->name, 0, sizeof a->name) == NULL)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: attribute %d is malformed", what, i);
    }
    if (mesh->num_groups < 0 || (mesh->num_groups && !mesh->group_names))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: bad group list", what);
    for (i = 0; i < mesh->num_groups; i++)
        if (!mesh->group_names[i]) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: group %d has no name", what, i);
    if (mesh->face_group)
        for (i = 0; i < mesh->num_triangles; i++)
            if (mesh->face_group[i] < 0 || mesh->face_group[i] >= mesh->num_groups)
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "%s: triangle %d: group %d out of range (0..%d)", what,
                                   i, mesh->face_group[i], mesh->num_groups - 1);
    return INFL_OK;
}

infl_status infl_mesh_copy(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh *out) {
    infl_mesh m;
    int32_t i;
    infl_status s;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "infl_mesh_copy: no output");
    s = infl__mesh_validate_arrays(ctx, mesh, "infl_mesh_copy");
    if (s) return s;
    memset(&m, 0, sizeof m);
    m.num_vertices = mesh->num_vertices;
    m.num_triangles = mesh->num_triangles;
    m.vertices = INFL__NEW(ctx, double, 3 * (size_t)mesh->num_vertices + 1);
    m.triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)mesh->num_triangles + 1);
    if (!m.vertices || !m.triangles) goto oom;
    memcpy(m.vertices, mesh->vertices, 3 * (size_t)mesh->num_vertices * sizeof(double));
    memcpy(m.triangles, mesh->triangles, 3 * (size_t)mesh->num_triangles * sizeof(int32_t));
    if (mesh->num_attributes) {
        m.attributes = INFL__NEW(ctx, infl_mesh_attribute, mesh->num_attributes);
        if (!m.attributes) goto oom;
        m.num_attributes = mesh->num_attributes;
        for (i = 0; i < mesh->num_attributes; i++) {
            const infl_mesh_attribute *a = &mesh->attributes[i];
            size_t n = (size_t)a->components * (size_t)(a->domain == INFL_ATTR_VERTEX ? mesh->num_vertices : mesh->num_triangles);
            m.attributes[i] = *a;
            m.attributes[i].values = INFL__NEW(ctx, double, n + 1);
            if (!m.attributes[i].values) goto oom;
            if (n) memcpy(m.attributes[i].values, a->values, n * sizeof(double));
        }
    }
    if (mesh->num_groups) {
        m.group_names = INFL__NEW(ctx, char *, mesh->num_groups);
        if (!m.group_names) goto oom;
        m.num_groups = mesh->num_groups;
        for (i = 0; i < mesh->num_groups; i++) {
            size_t n = strlen(mesh->group_names[i]);
            m.group_names[i] = (char *)infl__alloc(ctx, n + 1);
            if (!m.group_names[i]) goto oom;
            memcpy(m.group_names[i], mesh->group_names[i], n + 1);
        }
    }
    if (mesh->face_group) {
        m.face_group = INFL__NEW(ctx, int32_t, (size_t)mesh->num_triangles + 1);
        if (!m.face_group) goto oom;
        memcpy(m.face_group, mesh->face_group, (size_t)mesh->num_triangles * sizeof(int32_t));
    }
    *out = m;
    return INFL_OK;
oom:
    infl_mesh_free(ctx, &m);
    return infl__no_memory(ctx, "mesh copy");
}
