/* patterns — public part: the pattern families (DESIGN §6), the curves of one
   cell at given parameters, the mirrored 2x2 cell, its periodic mesh, and
   infl_homogenize_cell. Included by inflatable.h; do not include directly.

   Geometry. A pattern is designed in one cell (the quadrant) of width h (the
   cell size) and height aspect * h (aspect 1, or sqrt(3) for three_star),
   centred at the origin: [-h/2, h/2] x [-aspect h/2, aspect h/2]. It is
   mirrored across its right and top sides into the 2x2 cell that is
   homogenized and tiled. The supercell is placed as [-h, h] x [-aspect h, aspect h]
   with the quadrant in the lower left ([-h, 0] x [-aspect h, 0]) and its mirror
   images across x = 0 and y = 0. */

/* A fused region: a closed polygon whose interior is welded (tubes with f > 0).
   A curve kind beside INFL_CURVE_OUTLINE / FUSE / HOLE. */
#define INFL_CURVE_FUSED_REGION 3

#define INFL_PATTERN_MAX_PARAMS 3
typedef struct infl_pattern_family {
    const char *name;                 /* "tubes", "cosine", "dash", "elliptic_holes", "voronoi", "three_star" */
    int32_t num_params;
    const char *param_names[INFL_PATTERN_MAX_PARAMS];
    double lower[INFL_PATTERN_MAX_PARAMS], upper[INFL_PATTERN_MAX_PARAMS]; /* inclusive bounds */
    double defaults[INFL_PATTERN_MAX_PARAMS];
    double aspect;                    /* cell height / width */
    int32_t integer_params;           /* 1: parameters are integers (voronoi seed) */
    const char *description;
} infl_pattern_family;

int infl_pattern_family_count(void);
const infl_pattern_family *infl_pattern_family_at(int index);      /* NULL out of range */
const infl_pattern_family *infl_pattern_family_find(const char *name); /* NULL if unknown */
/* INFL_ERR_OUT_OF_BOUNDS naming the parameter when params are outside the bounds or not finite. */
infl_status infl_pattern_check_params(infl_ctx *ctx, const infl_pattern_family *family, const double *params);

/* The curves of ONE cell (the quadrant, centred at the origin; mm): curve 0 is the
   cell rectangle (INFL_CURVE_OUTLINE, closed), then fusing polylines (INFL_CURVE_FUSE),
   hole polygons (INFL_CURVE_HOLE, rims fused) and fused regions (INFL_CURVE_FUSED_REGION).
   Curved pieces are sampled with segments of about segment_length (<= 0: cell_size / 25).
   Polylines are clipped to the cell. This is the function the dehomogenization uses. */
infl_status infl_pattern_cell_curves(infl_ctx *ctx, const infl_pattern_family *family, const double *params,
                                     double cell_size, double segment_length, infl_curve_set *out);
/* The mirrored 2x2 cell [-h, h] x [-aspect h, aspect h] (curve 0 its rectangle). */
infl_status infl_pattern_supercell_curves(infl_ctx *ctx, const infl_pattern_family *family, const double *params,
                                          double cell_size, double segment_length, infl_curve_set *out);
/* Periodic mesh of the mirrored 2x2 cell: the quadrant is meshed conforming to its
   curves (edge length resolution * cell_size, resolution <= 0: 1/25) and mirrored. */
infl_status infl_pattern_cell_mesh(infl_ctx *ctx, const infl_pattern_family *family, const double *params,
                                   double cell_size, double resolution, infl_cell_mesh *out);
/* Mesh the pattern (opts->cell_size_mm, opts->resolution) and homogenize it. */
infl_status infl_homogenize_cell(infl_ctx *ctx, const infl_pattern_family *family, const double *params,
                                 const infl_homog_opts *opts /* NULL: defaults */, infl_homog_result *result);
