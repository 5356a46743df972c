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
