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

