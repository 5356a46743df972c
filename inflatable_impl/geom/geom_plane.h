/* geom — planar geometry: predicates, constrained Delaunay, refinement, periodic
   cells, polylines, SVG sheets (internal).

   Periodic unit cells (for homogenization) — the one call to use:

       infl__cell_mesh_opts o;  infl__cell_mesh_defaults(&o);
       o.x0 = -w/2; o.x1 = w/2; o.y0 = -h/2; o.y1 = h/2;   (or [0,w]x[0,h])
       o.target_edge = h_e;            edge length everywhere (mm)
       o.min_angle_deg = 28;           quality (<= 33)
       o.fuse = lines; o.num_fuse = n;    fusing polylines (open or closed; clipped to
                                          the cell; their points on a side (ends, or a
                                          curve running along a side) get a partner at
                                          the same coordinate on the opposite side)
       o.holes = polys; o.num_holes = m;  closed hole polygons (inside the cell)
       infl__mesh2d m;  status = infl__cell_mesh(ctx, &o, &m);
       ... m.xy (2 per vertex), m.tri (3 per triangle, CCW), m.vflags[v] & INFL__M2_FUSED,
           & INFL__M2_HOLE_RIM, m.periodic[v] = smallest index of the vertices identified
           with v by the periodicity (v itself if none; the four corners share one) ...
       infl__mesh2d_free(ctx, &m);

   Opposite sides carry identical vertex layouts: every left-side vertex (x0, y) has a
   right-side partner (x1, y) with exactly the same y, likewise bottom/top.
   Mirror construction: infl__mesh2d_mirror reflects a mesh across x = c or y = c and
   merges the vertices on the mirror line (exact match); infl__mesh2d_supercell tiles a
   periodic cell 2x2 with exact vertex matching.

   Lower layers: infl__cdt_build (PSLG -> constrained Delaunay, exterior/holes
   removed), infl__cdt_refine (Ruppert/Chew with off-centres), infl__cdt_extract. */
#ifndef INFL_GEOM_PLANE_H
#define INFL_GEOM_PLANE_H
#include "../core/core.h"

/* ---------------------------------------------------------- predicates */
/* > 0: a, b, c counter-clockwise; < 0 clockwise; 0 collinear. Sign exact. */
double infl__orient2d(const double *a, const double *b, const double *c);
/* > 0: d inside the circle through a, b, c (CCW); < 0 outside; 0 on. Sign exact. */
double infl__incircle(const double *a, const double *b, const double *c, const double *d);
int infl__orient2d_sign(const double *a, const double *b, const double *c);

/* ---------------------------------------------------------- 2D mesh (output) */
enum {
    INFL__M2_FUSED = 1,     /* on a fusing curve, the outline or a hole rim */
    INFL__M2_HOLE_RIM = 2,  /* on a hole outline */
    INFL__M2_BOUNDARY = 4,  /* on the outer outline (sheet) or the cell sides */
    INFL__M2_FUSE_CURVE = 8 /* on a fusing curve proper */
};
typedef struct infl__mesh2d {
    int32_t num_vertices, num_triangles;
    double *xy;            /* 2 per vertex */
    int32_t *tri;          /* 3 per triangle, counter-clockwise */
    uint8_t *vflags;       /* INFL__M2_* per vertex */
    int32_t *vcurve;       /* per vertex: id of an input curve through it, or -1 */
    int32_t *periodic;     /* per vertex representative (cells only; else NULL) */
    int32_t num_edges;     /* constrained edges (chains of input curves) */
    int32_t *edges;        /* 2 per edge */
    int32_t *edge_curve;   /* curve id per edge */
} infl__mesh2d;
void infl__mesh2d_free(infl_ctx *ctx, infl__mesh2d *m);

/* ---------------------------------------------------------- constrained Delaunay */
enum { INFL__CDT_V_SUPER = 0, INFL__CDT_V_INPUT = 1, INFL__CDT_V_SEGMENT = 2, INFL__CDT_V_FREE = 3 };

/* Planar straight-line graph. Region classification: a connected region between
   constrained edges is kept when inside(user, x, y) says 1 at an interior point of it
   (NULL: every region not touching the outer hull of the super-triangle is kept) and
   it contains no hole seed. */
typedef struct infl__pslg {
    int32_t num_points;
    const double *points;        /* 2 per point */
    int32_t num_segments;
    const int32_t *segments;     /* 2 per segment, point indices */
    const int32_t *segment_ids;  /* curve id per segment (NULL: segment index) */
    int32_t num_seeds;
    const double *seeds;         /* hole seeds, 2 per seed */
    int (*inside)(void *user, double x, double y);
    void *inside_user;
    double merge_tol;            /* points closer than this merge (default: 1e-10 * bbox) */
    int32_t *point_vertex;       /* optional output: triangulation vertex of each input point */
} infl__pslg;

typedef struct infl__cdt_report {
    int32_t merged_points;       /* input points merged into another (near duplicates) */
    int32_t split_at_vertex;     /* segments that passed through a vertex and were split */
    int32_t crossings;           /* crossing segment pairs split at an intersection */
    int32_t small_input_angles;  /* triangles left below the angle bound at input angles */
    int32_t unsplittable;        /* splits refused for lack of precision */
    int64_t steiner;             /* points inserted by refinement */
    double min_angle_deg, mean_min_angle_deg; /* of the final mesh */
    double seconds_build, seconds_refine;
} infl__cdt_report;

typedef struct infl__cdt {
    infl_ctx *ctx;
    int32_t nv; size_t cap_v;
    double *xy;
    uint8_t *vtype;
    int32_t *vtri;        /* a triangle incident to the vertex */
    int32_t *vseg;        /* input segment a SEGMENT vertex lies on (else -1) */
    int32_t *vdeg;        /* number of input segments ending at an INPUT vertex */
    int32_t *vpx, *vpy;   /* periodic partners across x and across y (or NULL) */
    int32_t nt; size_t cap_t;
    int32_t *tv;          /* 3 per triangle, CCW; edge i is opposite corner i */
    int32_t *tn;          /* 3 per triangle: 3*t'+i' of the twin edge, -1 none */
    int32_t *tc;          /* 3 per triangle: input segment index + 1 on constrained edges */
    uint8_t *tdead;       /* exterior, hole, or touching the super-triangle */
    int32_t *tstamp;      /* scratch marks */
    int32_t stamp;
    int32_t nseg; size_t cap_seg;
    int32_t *seg;         /* 3 per input segment after splitting: a, b, curve id */
    int32_t *seg_side;    /* cell side of an input segment: -1, 0 left, 1 right, 2 bottom, 3 top */
    double bbox[4];
    double tol;
    int32_t last_tri;
    uint64_t rng;
    infl__cdt_report report;
    /* periodic cell (refinement mirrors splits of side segments) */
    int periodic;
    double cell[4];       /* x0, y0, x1, y1 */
} infl__cdt;

infl_status infl__cdt_build(infl_ctx *ctx, const infl__pslg *in, infl__cdt *cdt);
void infl__cdt_free(infl__cdt *cdt);

typedef double (*infl__size_fn)(void *user, double x, double y);
typedef struct infl__refine_opts {
    double min_angle_deg;  /* default 28; 0 disables; at most 34 */
    double max_area;       /* 0: none */
    double max_edge;       /* 0: none (longest edge of a triangle) */
    infl__size_fn size;    /* target edge length h(x, y) (or NULL) */
    void *size_user;
    int64_t max_steiner;   /* cap on inserted points (default 50e6) -> INFL_ERR_NOT_CONVERGED */
    int offcenters;        /* 1 (default): Ungor off-centres; 0 circumcentres */
} infl__refine_opts;
void infl__refine_defaults(infl__refine_opts *o);
infl_status infl__cdt_refine(infl__cdt *cdt, const infl__refine_opts *opts);
/* Live triangles and their vertices into m (flags from the curve kinds: kind_of(id)
   returns INFL__M2_* flags for a curve id; NULL: 0). */
infl_status infl__cdt_extract(infl__cdt *cdt, uint8_t (*flags_of)(void *user, int32_t id), void *user,
                              infl__mesh2d *m);
/* Internal helpers also used by tests */
int infl__cdt_find_edge(const infl__cdt *cdt, int32_t u, int32_t v, int32_t *t, int32_t *i);
double infl__tri_min_angle_deg(const double *a, const double *b, const double *c);

/* ---------------------------------------------------------- periodic cells */
typedef struct infl__polyline {
    int32_t num_points;
    const double *xy;
    int32_t closed;
} infl__polyline;
typedef struct infl__cell_mesh_opts {
    double x0, y0, x1, y1;
    double target_edge;     /* default: min(w,h)/20 */
    double min_angle_deg;   /* default 28 */
    double merge_tol;       /* default 1e-9 * cell size */
    int32_t num_fuse;
    const infl__polyline *fuse;
    int32_t num_holes;
    const infl__polyline *holes;
    int64_t max_steiner;    /* default 20e6 */
    int32_t non_periodic;   /* 1: plain rectangle (each side its own layout, no map), e.g. a
                               quadrant to be mirrored with infl__mesh2d_mirror */
} infl__cell_mesh_opts;
void infl__cell_mesh_defaults(infl__cell_mesh_opts *o);
infl_status infl__cell_mesh(infl_ctx *ctx, const infl__cell_mesh_opts *o, infl__mesh2d *out);
/* Reflect m across x = c (axis 0) or y = c (axis 1) and join: vertices on the line are
   shared (exact coordinate match). Triangles of the copy are re-oriented CCW. */
infl_status infl__mesh2d_mirror(infl_ctx *ctx, const infl__mesh2d *m, int axis, double c, infl__mesh2d *out);
/* 2x2 tiling of a periodic cell [x0,x1]x[y0,y1] (exact vertex matching on shared sides). */
/* Periodic identification of a mesh of [x0,x1]x[y0,y1] by exact coordinates of the
   side vertices; INFL_ERR_INVALID_ARGUMENT when opposite layouts differ. */
infl_status infl__mesh2d_periodic_map(infl_ctx *ctx, infl__mesh2d *m, double x0, double y0, double x1, double y1);
infl_status infl__mesh2d_supercell(infl_ctx *ctx, const infl__mesh2d *m, double x0, double y0, double x1,
                                   double y1, infl__mesh2d *out);

/* ---------------------------------------------------------- polylines */
double infl__polyline_length(int32_t n, const double *xy, int closed);
double infl__polygon_signed_area(int32_t n, const double *xy);   /* > 0 CCW */
/* 1 inside, 0 outside (even-odd; points on the boundary: either) */
int infl__point_in_polygon(int32_t n, const double *xy, double x, double y);
/* Proper or touching intersection of segments ab, cd (exact predicates): 0 none,
   1 crossing at a single point (written to *t, *u and xy), 2 collinear overlap. */
int infl__segment_intersect(const double *a, const double *b, const double *c, const double *d, double *xy);
/* Resample at (about) spacing: keeps the end points and corners above corner_deg
   (<= 0: keep none but the ends). Returns count written to *out (caller frees). */
infl_status infl__polyline_resample(infl_ctx *ctx, int32_t n, const double *xy, int closed, double spacing,
                                    double corner_deg, int32_t *out_n, double **out_xy);
/* Douglas-Peucker: keep[] set to 1 for the points kept (ends always). */
infl_status infl__polyline_simplify(infl_ctx *ctx, int32_t n, const double *xy, double tol, uint8_t *keep);
/* Clip a polyline to a convex polygon (CCW, m vertices): the pieces inside are
   appended to *pieces (polylines). Triangles are convex polygons with m = 3. */
typedef struct infl__polyline_set {
    int32_t num;
    int32_t *start;        /* num+1 offsets into xy (points) */
    double *xy;
    size_t cap_pts, cap_lines;
} infl__polyline_set;
void infl__polyline_set_free(infl_ctx *ctx, infl__polyline_set *s);
infl_status infl__polyline_clip_convex(infl_ctx *ctx, int32_t n, const double *xy, int closed, int32_t m,
                                       const double *poly, infl__polyline_set *pieces);
/* Merge end points closer than tol into shared nodes: node[k] per end point
   (2 per polyline: start, end) gets a node index; nodes[] holds their positions
   (averaged). Returns the node count in *num_nodes. */
infl_status infl__polyline_network(infl_ctx *ctx, int32_t num, const infl__polyline *lines, double tol,
                                   int32_t *node, int32_t *num_nodes, double **nodes);

/* ---------------------------------------------------------- sheets */
/* In-memory SVG sheet reader (name is used in messages). */
infl_status infl__sheet_svg_parse(infl_ctx *ctx, const char *text, size_t size, const char *name,
                                  infl_curve_set *out, infl_sheet_info *info);
/* Check outline and hole curves for self-intersection; INFL_ERR_PARSE naming the curve. */
infl_status infl__sheet_check(infl_ctx *ctx, const infl_curve_set *cs, const char *name, const int32_t *lines);
#endif
