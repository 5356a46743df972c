/* geom — public part: triangle meshes, file formats, closest points.
   Included by inflatable.h; do not include directly. */

typedef enum infl_attr_domain { INFL_ATTR_VERTEX = 0, INFL_ATTR_FACE = 1 } infl_attr_domain;

/* A named per-vertex or per-face attribute ("fused", "hole_rim", "param", ...). */
typedef struct infl_mesh_attribute {
    char name[32];
    int32_t domain;        /* infl_attr_domain */
    int32_t components;    /* values per element, >= 1 */
    double *values;        /* components * (num_vertices or num_triangles) */
} infl_mesh_attribute;

typedef struct {
    int32_t num_vertices, num_triangles;
    double *vertices;      /* xyz, 3 per vertex, mm */
    int32_t *triangles;    /* 3 per triangle, counter-clockwise */
    /* optional attributes (all may be 0 / NULL) */
    int32_t num_attributes;
    infl_mesh_attribute *attributes;
    int32_t num_groups;    /* OBJ g/o groups */
    char **group_names;    /* num_groups strings */
    int32_t *face_group;   /* per triangle group index, or NULL */
} infl_mesh;

infl_status infl_mesh_read(infl_ctx *ctx, const char *path, infl_mesh *out);   /* OBJ, PLY, STL, OFF */
infl_status infl_mesh_write(infl_ctx *ctx, const char *path, const infl_mesh *mesh); /* OBJ, PLY by extension */
void infl_mesh_free(infl_ctx *ctx, infl_mesh *mesh);


/* ---- reading with options, reading from memory (doc/mesh.md has the format details) */
typedef enum infl_mesh_format {
    INFL_MESH_FORMAT_AUTO = 0,  /* by extension, else by content */
    INFL_MESH_FORMAT_OBJ = 1,
    INFL_MESH_FORMAT_PLY = 2,
    INFL_MESH_FORMAT_STL = 3,
    INFL_MESH_FORMAT_OFF = 4
} infl_mesh_format;

typedef struct infl_mesh_read_opts {
    int32_t format;            /* infl_mesh_format; default AUTO */
    int32_t drop_degenerate;   /* 1: drop degenerate triangles (repeated index or zero area); default 0 */
    int32_t read_attributes;   /* 1: PLY extra scalar properties and OBJ "# attr" blocks become attributes; default 1 */
    size_t max_bytes;          /* refuse larger files; 0 = 2 GiB (default) */
} infl_mesh_read_opts;

void infl_mesh_read_opts_defaults(infl_mesh_read_opts *opts);
infl_status infl_mesh_read_ex(infl_ctx *ctx, const char *path, const infl_mesh_read_opts *opts /* NULL: defaults */,
                              infl_mesh *out);
/* format_hint: "obj", "ply", "stl", "off" or NULL (detect from content). Messages name "<memory>". */
infl_status infl_mesh_read_memory(infl_ctx *ctx, const void *data, size_t size, const char *format_hint,
                                  infl_mesh *out);
infl_status infl_mesh_read_memory_ex(infl_ctx *ctx, const void *data, size_t size, const char *format_hint,
                                     const infl_mesh_read_opts *opts /* NULL: defaults */, infl_mesh *out);
/* Deep copy (attributes and groups included). */
infl_status infl_mesh_copy(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh *out);

/* ---- validation: counts what is wrong; INFL_OK unless the mesh itself is unusable
   (negative counts, NULL arrays, indices out of range: INFL_ERR_INVALID_ARGUMENT naming the triangle). */
typedef struct infl_mesh_report {
    int32_t num_vertices, num_triangles;
    int32_t num_edges;                   /* undirected edges */
    int32_t num_unused_vertices;         /* referenced by no triangle */
    int32_t num_degenerate_faces;        /* repeated index or zero area */
    int32_t first_degenerate_face;       /* -1 if none */
    int32_t num_nonmanifold_edges;       /* edges shared by more than two triangles */
    int32_t nonmanifold_edge[2];         /* vertices of the first one, -1 if none */
    int32_t num_nonmanifold_vertices;    /* triangles around the vertex form more than one fan */
    int32_t nonmanifold_vertex;          /* first one, -1 if none */
    int32_t num_orientation_flips;       /* two-triangle edges traversed in the same direction by both */
    int32_t flipped_edge[2];             /* vertices of the first one, -1 if none */
    int32_t num_boundary_edges;
    int32_t num_boundary_loops;
    int32_t num_components;              /* connected through shared vertices; unused vertices not counted */
    int32_t euler_characteristic;        /* V - E + F over used vertices */
    int32_t is_closed_manifold;          /* no boundary, manifold, consistently oriented, no degenerate face */
} infl_mesh_report;
infl_status infl_mesh_check(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh_report *report);
/* One line per finding ("3 non-manifold edges, first (4, 9)" ...) into buf; returns the length. */
int infl_mesh_report_format(const infl_mesh_report *report, char *buf, size_t cap);

/* ---- closest points on a triangle mesh (a BVH; the mesh is copied, so it may change afterwards) */
typedef struct infl_mesh_bvh infl_mesh_bvh;
typedef struct infl_closest_point {
    double point[3];        /* closest point on the surface */
    double distance;        /* Euclidean distance to the query */
    int32_t face;           /* triangle holding the point, -1 for an empty mesh */
    double bary[3];         /* point = sum bary[i] * vertex(triangles[3 face + i]) */
    int32_t on_boundary;    /* 1: the point lies on a boundary edge or a boundary vertex */
    int32_t vertex;         /* the point is this vertex (bary has a 1), else -1 */
    int32_t edge[2];        /* the point lies on this edge (interior of it), else -1 -1 */
} infl_closest_point;
infl_status infl_mesh_bvh_build(infl_ctx *ctx, const infl_mesh *mesh, infl_mesh_bvh **out);
void infl_mesh_bvh_free(infl_ctx *ctx, infl_mesh_bvh *bvh);
void infl_mesh_bvh_closest(const infl_mesh_bvh *bvh, const double query[3], infl_closest_point *out);

/* ---- closest points on a set of 3D polylines */
typedef struct infl_polyline_bvh infl_polyline_bvh;
typedef struct infl_polyline_closest {
    double point[3];
    double distance;
    int32_t polyline;       /* index of the polyline, -1 if there is none */
    int32_t segment;        /* segment i joins points i and i+1 (of a closed polyline: the last joins back to 0) */
    double t;               /* point = (1-t) p_i + t p_{i+1} */
} infl_polyline_closest;
/* num_polylines polylines; polyline k has points offsets[k] .. offsets[k+1]-1 of points (xyz);
   closed may be NULL (all open). */
infl_status infl_polyline_bvh_build(infl_ctx *ctx, int32_t num_polylines, const int32_t *offsets,
                                    const double *points, const int32_t *closed, infl_polyline_bvh **out);
void infl_polyline_bvh_free(infl_ctx *ctx, infl_polyline_bvh *bvh);
void infl_polyline_bvh_closest(const infl_polyline_bvh *bvh, const double query[3], infl_polyline_closest *out);
