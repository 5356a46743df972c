/* geom — public part: triangle meshes and file formats, closest points,
   polylines, sheet curves, 2D constrained Delaunay meshing.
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

/* Sheet curves (the SVG sheet format of README): outline, fusing curves, holes; mm. */
typedef enum infl_curve_kind { INFL_CURVE_OUTLINE = 0, INFL_CURVE_FUSE = 1, INFL_CURVE_HOLE = 2 } infl_curve_kind;
typedef struct infl_curve {
    int32_t kind;          /* infl_curve_kind */
    int32_t closed;        /* 1: last point connects to the first (not repeated) */
    int32_t num_points;
    double *points;        /* xy pairs, mm */
} infl_curve;
typedef struct infl_curve_set {
    int32_t num_curves;
    infl_curve *curves;
} infl_curve_set;
void infl_curve_set_free(infl_ctx *ctx, infl_curve_set *curves);
infl_status infl_sheet_svg_read(infl_ctx *ctx, const char *path, infl_curve_set *out);
