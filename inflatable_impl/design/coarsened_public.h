/* design — public part: the coarsened design optimization (paper §8.1, eq. 9–13).
   Included by design_public.h. */

typedef struct infl_coarsened_opts {
    double bend_weight;          /* w_b of eq. (9) (E_bend made dimensionless by q_ref kappa_ref^2), default 1e-5 (E_fit of good designs is 1e-5..1e-3) */
    double orientation_weight;   /* w_phi of eq. (12), default 1e-6 */
    double smoothness_weight;    /* w_s of eq. (12) (parameters in units of the usable box), default 1e-6 */
    int continuation_steps;      /* regularization starts 10^steps times larger, /10 per stage; default 2 */
    int max_iterations;          /* L-BFGS-B iterations per stage, default 300 */
    infl_flatten_opts flatten;   /* the local-global initialization */
    int init_grid;               /* samples per parameter of the initial per-triangle fit, default 24 */
    int dual_weights;            /* E_reg stencil: 0 = cotangent weights of the intrinsic Delaunay triangulation of the
                                    barycentric dual mesh (default), 1 = |shared edge| / |barycentre distance| over adjacent triangles */
    double frame_isotropy;       /* eps of the orientation term: frames of nearly isotropic stretches (sigma1 - sigma2 ~ 2 eps)
                                    count with weight mu^2/(mu^2 + eps^2), mu = (sigma1 - sigma2)/2; default 0.02, 0 = plain eq. (12) */
} infl_coarsened_opts;
void infl_coarsened_defaults(infl_coarsened_opts *opts);

typedef struct infl_coarsened_result {
    int32_t num_vertices, num_triangles, num_params;
    double *flat_positions;        /* 2 V, mm: the sheet */
    double *triangle_params;       /* np T, inside the model's usable box */
    double *triangle_frame_angle;  /* T: angle of the pattern's axis 1 from the sheet x axis */
    double *vertex_params;         /* np V: area-weighted averages */
    double *vertex_frame_angle;    /* V: circular means (of 2 phi, halved) */
    double fit_energy, bend_energy, reg_energy;   /* at the end (eq. 10, 11 scaled, 12) */
    double fit_energy_local_global;               /* E_fit of the local-global map against the hull */
    double fit_energy_initial;                    /* E_fit of that map with the initial (nearest-sample) parameters */
    double fit_error_rms;          /* sqrt(2 E_fit): RMS stretch mismatch */
    int iterations, evaluations;
    infl_overlap_report overlap;   /* of the final flattening */
    double seconds_flatten, seconds_optimize;
} infl_coarsened_result;
void infl_coarsened_result_free(infl_ctx *ctx, infl_coarsened_result *r);

/* From a target surface and a family's material model: flattening, pattern
   parameters and orientations (local-global initialization, then L-BFGS-B on p with
   the flattening fixed, then jointly, with weight continuation). Progress "coarsened". */
infl_status infl_coarsened_design(infl_ctx *ctx, const infl_mesh *target, const infl_material_model *model,
                                  const infl_coarsened_opts *opts, infl_coarsened_result *out);
/* The flattened sheet as a mesh (z = 0) with per-vertex attributes "param" (np)
   and "frame_angle" (1): what flat.obj holds. */
infl_status infl_coarsened_flat_mesh(infl_ctx *ctx, const infl_mesh *target, const infl_coarsened_result *r,
                                     infl_mesh *out);
