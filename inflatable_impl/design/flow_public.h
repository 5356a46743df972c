/* design — public part: the whole design flow (paper §8): target surface to the
   fusing curves, the sheet mesh, its simulated inflation in the target's frame and
   the shape error. Included by design_public.h. */

typedef struct infl_design_opts {
    const char *family;              /* pattern family, default "cosine" */
    const infl_database *database;   /* NULL: the family's built-in database */
    double cell_size_mm;             /* h on the sheet; 0 (default): the target's bounding-box diagonal / 24 */
    double young_mpa, thickness_mm;  /* sheet material, defaults 300 MPa, 0.075 mm */
    double pressure_kpa;             /* 0 (default): from the database's Pi at this cell size; otherwise it
                                        must match (INFL_ERR_INVALID_ARGUMENT names the pressure that does) */
    double mesh_edge_fraction;       /* sheet mesh edge length / h, default 1/10 */
    double start_offset_fraction;    /* start of the inflation: sheets offset by this fraction of h along the
                                        target normal, default 0.15 */
    infl_coarsened_opts coarsened;
    infl_dehom_opts dehom;           /* its cell_size_mm is set from cell_size_mm */
    infl_sim_opts sim;               /* its pressure is set as above */
    double fit_weight_rel;           /* target-attracted inflation: springs of fit_weight = fit_weight_rel * E t / h^2
                                        (N/mm^3) pull the fused vertices toward their target points, default 1e-2.
                                        They remove the rigid motions and the near-mechanisms of the sheet (tubes
                                        hinge about their fusing lines), so the equilibrium converges; their force is
                                        fit_weight * distance, i.e. vanishes as the fit improves. 0: rigid-motion pins
                                        (no shape optimization then) */
    int shape_opt_iterations;        /* L-BFGS-B iterations of the full-scale shape optimization, default 40; 0: off */
    int shape_opt_rounds;            /* rounds (closest target points refreshed between rounds), default 3 */
    double shape_opt_weight_decay;   /* the springs' weight is multiplied by this after each round, and the
                                        equilibrium re-solved at the new weight: a continuation toward the free
                                        equilibrium (the last round of the default runs at 1/100 of fit_weight),
                                        in (0, 1], default 0.1 */
    int release_springs;             /* 1 (default): after the shape optimization, release the springs and solve the
                                        free equilibrium (rigid-motion pins) from the attracted one; inflated.obj and
                                        shape_error_* are then that free equilibrium's, i.e. what re-simulating the
                                        sheet gives. 0: report the target-attracted equilibrium */
    int release_max_iter;            /* Newton iterations of the free equilibrium, default 400 (0: sim.max_iter) */
    int remesh_check;                /* 1 (default): stage (vi), the re-simulation check: the final curves re-meshed as
                                        `inflatable simulate curves.svg` meshes them (same mesher, edge length and merge
                                        tolerance), the design's state transferred as start, the free equilibrium
                                        solved (at most release_max_iter steps) and measured: shape_error_*_remeshed */
    int flat_start_check;            /* 1 (default): with remesh_check, the re-meshed curves also inflated from the
                                        automatic (flat) start, as `inflatable simulate curves.svg` does by default
                                        and as a fabricated sheet inflates: shape_error_*_flat_start (at most
                                        flat_start_max_iter Newton steps, default 600) */
    int flat_start_max_iter;
} infl_design_opts;
void infl_design_defaults(infl_design_opts *opts);

/* Stage times, seconds (report.json "seconds") */
typedef struct infl_design_seconds {
    double flatten, coarsened, stripes, extract, mesh, simulate, shape_opt, toolpath;
    double release;                  /* the free equilibrium of stage (v) */
    double remesh_check;             /* stage (vi), the flat-start check included */
} infl_design_seconds;

typedef struct infl_design_result {
    char family[32];
    double cell_size_mm, pressure_kpa, pi, bbox_diagonal_mm;
    infl_coarsened_result coarsened;
    infl_mesh flat;                  /* the flat sheet over the target's triangles (attributes param, frame_angle) */
    infl_curve_set curves;           /* outline, holes and fusing curves on the sheet (mm) */
    infl_dehom_info dehom;
    infl_mesh sheet;                 /* rest mesh of the sheet (z = 0) with the "fused" mark */
    double mesh_max_edge_mm, mesh_merge_tol_mm; /* the sheet mesh options used (infl_sheet_mesh_opts) */
    infl_sim_result sim;             /* the inflated equilibrium (simulation frame) */
    double *inflated_top, *inflated_bottom; /* 3 per sheet vertex, in the target's frame */
    double shape_error_mean_rel, shape_error_max_rel;  /* fused vertices' distance to the target / bbox diagonal */
    double shape_error_mean_rel_before, shape_error_max_rel_before; /* before the shape optimization */
    int shape_opt_iterations;        /* 0: not run */
    int shape_opt_evaluations;       /* objective evaluations (each an equilibrium solve) */
    int shape_opt_newton_iterations; /* Newton iterations of those equilibria, summed */
    int shape_opt_unconverged;       /* evaluations whose equilibrium stopped at its iteration cap */
    /* stage (v): with released = 1, sim and shape_error_* are the free equilibrium's */
    int released;
    double shape_error_mean_rel_attracted, shape_error_max_rel_attracted; /* the target-attracted equilibrium */
    int attracted_iterations;        /* Newton iterations of the attracted equilibrium (all solves) */
    double attracted_gradient_rel;
    /* stage (vi), the re-simulation check (remeshed = 1 when it ran; 0 also when the curves could
       not be re-meshed, the design itself then stands): the free equilibrium of the
       re-meshed curves, aligned like shape_error_*; it differs from shape_error_* by how much the
       free shape moves with the triangulation (doc/design.md) */
    int remeshed;
    double shape_error_mean_rel_remeshed, shape_error_max_rel_remeshed;
    int32_t remeshed_vertices;
    int remeshed_iterations, remeshed_converged;
    infl_design_seconds seconds;
    /* the flat-start check (flat_start_check; flat_started = 1 when it ran): the re-meshed curves'
       equilibrium from the automatic start, aligned like the re-mesh check or as its mirror image
       (top and bottom swapped), whichever fits better */
    int flat_started, flat_start_iterations, flat_start_converged, flat_start_mirrored;
    double shape_error_mean_rel_flat_start, shape_error_max_rel_flat_start;
    double release_shift_mean_rel;   /* stage (v): mean distance the fused vertices moved in the release (attracted
                                        to free state, both in the target's frame) / bbox diagonal */
} infl_design_result;
void infl_design_result_free(infl_ctx *ctx, infl_design_result *r);

/* Runs flattening, coarsened optimization, dehomogenization, sheet meshing and the
   inflation (progress per stage; cancellable). */
infl_status infl_design(infl_ctx *ctx, const infl_mesh *target, const infl_design_opts *opts,
                        infl_design_result *out);

/* The built-in demo target: a doubly curved canopy of about 600 x 400 mm on an
   (nx x ny)-cell grid (the demo uses 40 x 28). */
infl_status infl_demo_target(infl_ctx *ctx, int32_t nx, int32_t ny, infl_mesh *out);

/* preview.png: the inflated mid-surface coloured by distance to the target (blue 0, red at
   1% of the bounding-box diagonal) beside another image (the welding toolpath rendered by
   infl_toolpath_render; may be NULL). */
infl_status infl_design_write_preview_png(infl_ctx *ctx, const char *path, const infl_mesh *target,
                                          const infl_design_result *r, const infl_image *beside);
