/* design — public part: dehomogenization (paper §8.2): from the coarsened fields on
   the flat sheet to a network of fusing curves and holes. Included by design_public.h. */

typedef struct infl_dehom_opts {
    double cell_size_mm;        /* h of the pattern's design square on the sheet (> 0) */
    double merge_tolerance;     /* end points closer than this fraction of h join, default 0.04 */
    double segment_fraction;    /* pattern curves sampled at this fraction of h, default 1/25 */
    double min_length_fraction; /* open fusing curves shorter than this fraction of h are dropped, default 0.1 */
    infl_stripe_opts stripes;
    double curve_spacing_fraction; /* fusing curves and holes resampled by arc length at this fraction of h
                                      (the sheet mesh follows their points), default 0.1 */
} infl_dehom_opts;
void infl_dehom_defaults(infl_dehom_opts *opts);

typedef struct infl_dehom_info {
    int32_t triangles_used, triangles_skipped;  /* skipped: stripe singularities (branch, zero) */
    int32_t pieces;                             /* clipped pieces before merging */
    int32_t fuse_curves, hole_curves, open_hole_pieces_dropped, short_curves_dropped;
    double fuse_length_mm;
    double seconds_stripes, seconds_extract;
} infl_dehom_info;

/* Fusing curves of a flat sheet: two orthogonal stripe patterns aligned with the
   per-vertex frame angle (periods 2h and 2h*aspect) serve as texture coordinates into
   the family's mirrored 2x2 cell; each triangle's image is intersected with the cell's
   curves at the parameters sampled at its centre, the pieces mapped back and merged
   (paper §8.2, Fig. 12). out: the sheet's outline (outer boundary, CCW), its holes
   (inner boundaries and closed pattern holes), and the fusing curves. */
infl_status infl_dehomogenize(infl_ctx *ctx, const infl_mesh *flat, const double *vertex_params,
                              const double *vertex_frame_angle, const infl_pattern_family *family,
                              const infl_dehom_opts *opts, infl_curve_set *out, infl_dehom_info *info);
