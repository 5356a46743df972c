/* geom — public part: planar geometry, polylines, sheet curves, 2D meshing.
   Included by inflatable.h; do not include directly. */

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
/* Simulation hints a sheet file may carry on its root element (a design's curves.svg
   does): data-max-edge-mm and data-merge-tol-mm (the sheet mesh options the design
   simulated with: infl_sheet_mesh_opts max_edge_length, merge_tol) and data-pressure-kpa
   (its inflation pressure). 0 = absent. */
typedef struct infl_sheet_info {
    double max_edge_mm;
    double merge_tol_mm;
    double pressure_kpa;
} infl_sheet_info;
/* infl_sheet_svg_read that also returns the hints (info may be NULL); a hint that is not a
   positive number is an INFL_ERR_PARSE naming the attribute. */
infl_status infl_sheet_svg_read_info(infl_ctx *ctx, const char *path, infl_curve_set *out, infl_sheet_info *info);
/* In-memory variant of infl_sheet_svg_read (messages name "<memory>"). */
infl_status infl_sheet_svg_parse(infl_ctx *ctx, const char *text, size_t size, infl_curve_set *out);

/* Quality triangle mesh of a sheet: conforming to the outline, the fusing curves
   and the hole outlines (curves may cross: they are split at the crossings).
   Output: vertices (x, y, 0) in mm, counter-clockwise triangles, and per-vertex
   attributes "fused" (1 on fusing curves, the outline and hole rims), "hole_rim",
   "boundary" (outline), "curve" (index of a curve through the vertex, else -1). */
typedef struct infl_sheet_mesh_opts {
    double min_angle_deg;    /* default 28; at most 34 (33 is the practical limit) */
    double max_area;         /* mm^2; 0: none */
    double max_edge_length;  /* mm; 0: none; curves are also resampled at this spacing */
    double merge_tol;        /* mm: points closer than this merge (default 1e-6) */
    int64_t max_steiner;     /* refinement cap (default 20e6): INFL_ERR_NOT_CONVERGED past it */
    int keep_slivers;        /* 0 (default): an edge between two curve vertices that is not a curve
                                segment is split by a free vertex, so that no triangle has all three
                                vertices on curves (it would be welded in the simulation); 1: keep */
} infl_sheet_mesh_opts;
typedef struct infl_sheet_mesh_info {
    int32_t merged_points;       /* near-duplicate input points merged */
    int32_t split_at_vertex;     /* curve pieces split where they passed through a vertex */
    int32_t crossings;           /* crossing curve pairs split at the intersection */
    int32_t small_input_angles;  /* triangles left below min_angle at sharp input corners */
    int64_t steiner;             /* points added by refinement */
    double min_angle_deg, mean_min_angle_deg;
    double seconds;
} infl_sheet_mesh_info;
void infl_sheet_mesh_defaults(infl_sheet_mesh_opts *opts);
infl_status infl_sheet_mesh(infl_ctx *ctx, const infl_curve_set *curves, const infl_sheet_mesh_opts *opts,
                            infl_mesh *out);
/* Same, also filling info (may be NULL). */
infl_status infl_sheet_mesh_ex(infl_ctx *ctx, const infl_curve_set *curves, const infl_sheet_mesh_opts *opts,
                               infl_mesh *out, infl_sheet_mesh_info *info);
