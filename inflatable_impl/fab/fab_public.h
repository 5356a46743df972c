/* fab — public part. Included by inflatable.h; do not include directly.
 *
 * From sheet curves (outline, fusing curves, holes; mm) to a laser welding program:
 *   infl_toolpath_plan    prune short curves, merge near-coincident parallel pieces,
 *                         teardrops at free open ends (paper §9, Fig. 19), inlet gap,
 *                         place (rotate + translate) on the bed, order to keep travel short;
 *   infl_toolpath_write_gcode[_to]   G-code (grbl, linuxcnc, marlin);
 *   infl_toolpath_render / write_preview_png   picture of welds and travel moves;
 *   infl_sheet_svg_write, infl_sheet_dxf_write   curves as SVG / DXF (mm).
 * Coordinates: the sheet curves' frame is mapped to the bed by a rotation about the
 * origin followed by a translation (mirrored first only if opts.mirror_y); bed X along
 * its width, Y along its height, origin at the bed corner. Defaults are the paper's machine (DESIGN §5). */

typedef enum infl_gcode_dialect {
    INFL_GCODE_GRBL = 0,     /* Grbl 1.1 laser mode ($32=1), M4 dynamic power, S 0..$30 */
    INFL_GCODE_LINUXCNC = 1, /* LinuxCNC (rs274ngc), laser on the spindle: M3 S, parenthesis comments */
    INFL_GCODE_MARLIN = 2    /* Marlin LASER_FEATURE: M3 S 0..255 */
} infl_gcode_dialect;

typedef struct infl_toolpath_opts {
    double feed_mm_min;          /* welding feed, default 2000 */
    double rapid_mm_min;         /* rapid speed used for the time estimate only, default 6000 */
    double power_w;              /* welding power, default 18 */
    double max_power_w;          /* laser power at the full S value, default 18 */
    double s_max;                /* S value of max_power_w; <= 0: the dialect's (grbl and linuxcnc 1000, marlin 255) */
    double bed_width_mm;         /* X extent, default 1560 */
    double bed_height_mm;        /* Y extent, default 2487 */
    double margin_mm;            /* kept free along the bed's edges, default 10 */
    double weld_width_mm;        /* default 2.3 */
    double min_curve_length_mm;  /* shorter curves are pruned; < 0: 3 x weld width (default) */
    double merge_distance_mm;    /* parallel pieces closer than this merge; < 0: weld width (default); 0: off */
    int teardrops;               /* 1 (default): teardrop loops at free open ends of fusing curves */
    double teardrop_size_mm;     /* width of the teardrop's centre line; < 0: the weld width (default: a filled
                                    drop twice the weld width wide) */
    double inlet_gap_mm;         /* gap left open in the outline seam for the air inlet; 0 (default): none */
    double inlet_position;       /* where the gap is centred, fraction of the outline's length from its first point */
    int rotate;                  /* 0: keep the sheet's orientation; 1 (default): search angles when it does not fit */
    int rotation_steps;          /* angles tried in [0, 180 deg), default 720 */
    int optimize_order;          /* 1 (default): order, direction and start points minimize travel; 0: input order */
    int dialect;                 /* infl_gcode_dialect, default grbl */
    int air_assist;              /* 1: M8 at the start, M9 at the end; default 0 */
    int decimals;                /* decimals of coordinates, default 3 */
    double max_segment_mm;       /* points closer than this to the previous one are dropped; default 0.01 */
    int mirror_y;                /* 1: mirror the sheet (y -> -y) before placing it, for curves drawn in a y-down
                                    frame (SVG editors) to come out as drawn; default 0 (coordinates as they are) */
} infl_toolpath_opts;

void infl_toolpath_defaults(infl_toolpath_opts *opts);

/* One weld in welding order, in bed coordinates. points[0] is where the laser starts;
   a closed loop repeats its first point at the end. */
typedef struct infl_weld_path {
    int32_t kind;       /* infl_curve_kind of the source curve */
    int32_t source;     /* index of the source curve in the input set */
    int32_t closed;
    int32_t num_points;
    double *points;     /* xy pairs, mm */
} infl_weld_path;

typedef struct infl_toolpath {
    int32_t num_paths;
    infl_weld_path *paths;          /* welding order */
    double weld_length_mm;          /* laser on */
    double travel_length_mm;        /* laser off, from the origin through every weld back to the origin */
    double estimated_seconds;       /* weld/feed + travel/rapid (constant speeds; no acceleration) */
    double nearest_neighbour_travel_mm; /* travel of the greedy tour before improvement (equal if not optimized) */
    int32_t num_pruned;             /* curves (or pieces left by merging) shorter than the minimum */
    int32_t num_merged;             /* pieces removed because another weld already runs alongside */
    int32_t num_teardrops;
    int32_t num_inlet_gaps;
    double *pruned_locations;       /* xy per pruned curve (its midpoint), sheet frame */
    double *merged_locations;       /* xy per merged piece (its midpoint), sheet frame */
    double rotation_deg;            /* sheet frame -> bed: (mirror if opts.mirror_y,) rotate by this (ccw) ... */
    double offset_mm[2];            /* ... then translate by this */
    double bounds_mm[4];            /* xmin, ymin, xmax, ymax of every weld point on the bed */
    infl_toolpath_opts opts;        /* the options used (the writers read them) */
} infl_toolpath;

/* Plans the toolpath. INFL_ERR_OUT_OF_BOUNDS when the sheet does not fit the bed at any
   angle tried (the message gives the size needed and by how much it is too large);
   INFL_ERR_INVALID_ARGUMENT for bad curves or options (the message names the curve). */
infl_status infl_toolpath_plan(infl_ctx *ctx, const infl_curve_set *curves, const infl_toolpath_opts *opts,
                               infl_toolpath *out);
void infl_toolpath_free(infl_ctx *ctx, infl_toolpath *toolpath);

/* G-code of the toolpath in its options' dialect. Lines end with "\n", are at most
   80 characters, ASCII, numbers with '.' whatever the C locale; the same toolpath
   always gives the same bytes. */
infl_status infl_toolpath_write_gcode(infl_ctx *ctx, const char *path, const infl_toolpath *toolpath);
infl_status infl_toolpath_write_gcode_to(infl_ctx *ctx, const infl_toolpath *toolpath, infl_write_fn write, void *user);

/* Frame program: the head traces the welds' bounding box with rapid moves, laser off
   (M5 before every move), to check the placement before welding; same dialect and
   header rules as the weld program. */
infl_status infl_toolpath_write_frame_gcode(infl_ctx *ctx, const char *path, const infl_toolpath *toolpath);
infl_status infl_toolpath_write_frame_gcode_to(infl_ctx *ctx, const infl_toolpath *toolpath, infl_write_fn write,
                                               void *user);

/* The welds as curves in bed coordinates (kind kept; closed loops not repeated). */
infl_status infl_toolpath_curves(infl_ctx *ctx, const infl_toolpath *toolpath, infl_curve_set *out);

/* Picture of the bed seen from above (origin bottom left): welds at their width (outline
   dark grey, fusing curves red, hole rims violet), travel moves as thin blue lines, the
   margin in grey. max_side_px: larger image side (default 1024 when <= 0). */
infl_status infl_toolpath_render(infl_ctx *ctx, const infl_toolpath *toolpath, int max_side_px, infl_image *out);
infl_status infl_toolpath_write_preview_png(infl_ctx *ctx, const char *path, const infl_toolpath *toolpath,
                                            int max_side_px);

/* Write curves in the SVG sheet format (mm, viewBox in mm). */
infl_status infl_sheet_svg_write(infl_ctx *ctx, const char *path, const infl_curve_set *curves);
/* The same with simulation hints on the root element (infl_sheet_info; NULL or 0 fields: none). */
infl_status infl_sheet_svg_write_info(infl_ctx *ctx, const char *path, const infl_curve_set *curves,
                                      const infl_sheet_info *info);
infl_status infl_sheet_svg_write_to(infl_ctx *ctx, const infl_curve_set *curves, infl_write_fn write, void *user);
/* DXF (AutoCAD R2000 ASCII, $INSUNITS = 4 mm): one LWPOLYLINE per curve on layer
   OUTLINE, FUSE or HOLE. */
infl_status infl_sheet_dxf_write(infl_ctx *ctx, const char *path, const infl_curve_set *curves);
infl_status infl_sheet_dxf_write_to(infl_ctx *ctx, const infl_curve_set *curves, infl_write_fn write, void *user);
