/* sim — public part: inflation of a sheet with fusing curves (paper §4).
   Included by inflatable.h; do not include directly. See doc/simulation.md.

   The sheet is a planar rest mesh (z = 0, mm, counter-clockwise triangles) with a
   per-vertex attribute "fused" (non-zero: the top and bottom sheets are welded
   there; "hole_rim" counts as fused too; every mesh-boundary vertex is fused).
   Triangles with three fused vertices are fused regions (no air). Two copies of the
   mesh (top, bottom) share the variables of fused vertices; the equilibrium
   minimizes  sum A psi(C) - p V - (weight work)  with the tension-field relaxed
   incompressible neo-Hookean membrane psi = k (tr C + 1/det C - 3), k = E t / 6. */

typedef struct infl_sim_opts {
    double pressure_kpa;        /* default 50 */
    double young_mpa;           /* default 300 */
    double thickness_mm;        /* default 0.075 */
    double gravity;             /* weight per rest sheet area (both sheets), N/mm^2; default 0 */
    double gravity_direction[3];/* default (0, 0, -1); normalized internally */
    int fix_outline;            /* 1: mesh-boundary vertices held at their rest position (or at
                                   start_top's when a start is given)
                                   (default 0: six rigid-motion pins) */
    int max_iter;               /* Newton iterations, default 200 */
    double tolerance;           /* converged when ||g_free||_2 <= tolerance * ||pressure + weight
                                   forces||_2 (at the start); default 1e-9 */
    /* optional */
    const double *start_top;    /* 3 per rest vertex: initial top positions (NULL: automatic start) */
    const double *start_bottom; /* 3 per rest vertex (needed with start_top; fused vertices use top's) */
    const uint8_t *fixed_vertices; /* per rest vertex, non-zero = held (both sheets) at its rest
                                   position, or at start_top's when a start is given */
    int tension_field;          /* default 1 (0: plain neo-Hookean, compression resisted) */
    double relaxed_stiffness_eps; /* default 1e-8 (Hessian-only regularization, times k) */
    double start_bump;          /* automatic start: height of the tube-shaped bump relative to a
                                   circular cross-section of the local channel width; default 1 */
    int planar_fused;           /* 1: hold the z of every fused vertex at its start value (the
                                   top/bottom mirror-symmetric solution; removes the folding
                                   instability of long fusing lines, for studies of cross-sections);
                                   default 0 */
    int wall_tension_field;     /* 1 (default, as the reference code): the tension-field relaxation
                                   also applies in fused regions (triangles with three fused
                                   vertices); 0: fused regions are plain neo-Hookean, i.e. they
                                   resist compression (finite-width fused strips otherwise
                                   carry no load and may shrink freely) */
    int start_contract;         /* automatic start: 1 (default) also contracts the sheet in-plane
                                   as circular tubes would (one Laplacian solve); 0: flat in-plane */
    /* target-attracted inflation (inverse-design-reference §4.2): springs pull each fused
       vertex i toward fit_targets[3i..3i+2] with stiffness fit_weight * A_i (A_i its
       barycentric rest area), adding  fit_weight/2 sum_i A_i |x_i - P_i|^2  to the potential.
       A tiny weight (the design flow uses about 1e-5 of the membrane stiffness scale) removes
       the rigid motions and the near-null modes without biasing the shape measurably; the
       rigid-motion pins are then not used. Default 0 (off); non-fused vertices and NaN
       targets are ignored. */
    double fit_weight;          /* N/mm^3 */
    int negative_curvature;     /* 1 (default): when the Hessian is indefinite, the Newton step also
                                   follows the most negative curvature direction (a few inverse
                                   iterations with the shifted factor), and a point that passes the
                                   gradient test but whose Hessian is indefinite (a saddle, such as the
                                   mirror-symmetric state of a sheet that buckles) is left along that
                                   direction instead of being returned; 0: shifted Newton only */
    const double *fit_targets;  /* 3 per rest vertex */
    int mirror_solve;           /* with planar_fused, no weight along z and no target springs:
                                   1 (default) solves for the top sheet only, the bottom being its
                                   mirror image z -> -z (half the unknowns, no antisymmetric modes;
                                   the same equilibrium when the two-sheet solution is symmetric,
                                   as measured on the channel sheets); 0: both sheets free */
    int newton_cg_iter;         /* > 0: when the Hessian needed a shift above Newton's damping level,
                                   the step solves the damped Newton system by conjugate gradients
                                   preconditioned with the shifted factor (at most this many
                                   iterations, at most 10x the shifted step's length; recovers the
                                   soft modes the shift suppresses); 0: the shifted step;
                                   -1 (default): 10 in mirror solves, 0 otherwise */
    int factor_reuse_iter;      /* > 0: each step first tries CG with the last factor (at most this many
                                   iterations) and factors only when that does not converge;
                                   0 (default): off */
    int patch_solves;           /* 1: when 1e-3 <= |g|/F < 0.1 and the vertices carrying 99% (else
                                   90%) of |g|^2, grown by 3 rings, are at most 20% of the sheet,
                                   Newton runs on that patch first (the rest held) until its force
                                   norm is 5% of |g|; 0: off; -1 (default): on in mirror solves,
                                   off otherwise */
    int ordering;               /* fill-reducing ordering of the Newton Hessian's Cholesky factor
                                   (infl_ordering: AMD or NESTED_DISSECTION); default AUTO (the one
                                   with fewer predicted flops; both are computed). A coarse-to-fine
                                   solve passes the coarse level's ordering_used to the fine one. */
    int load_continuation;      /* automatic start only (no start_top, no target springs): when the
                                   load Pi = p w / (E t) is below 0.01 (w: the sheet's mean channel
                                   width, twice the start model's mean half-width), first the
                                   equilibrium at Pi = 0.02 (pressure and weight scaled together,
                                   tolerance 1e-6), then p from there. At low loads the tube start's
                                   misfit, which does not scale with p, swamps the pressure forces
                                   (doc/simulation.md: a 26k channel sheet at 10 kPa did not converge
                                   in 200 steps). -1 (default): that rule; 0: off */
} infl_sim_opts;

typedef struct infl_sim_result {
    int32_t num_vertices, num_triangles;
    double *top, *bottom;       /* deformed positions, 3 per rest vertex, rest vertex order */
    double energy;              /* total potential at equilibrium (N mm): elastic - p V - weight work
                                   (+ the target springs' energy when fit_weight > 0) */
    double elastic_energy;      /* N mm */
    double volume;              /* enclosed volume, mm^3 */
    int iterations;             /* Newton iterations (both levels of a load continuation) */
    int converged;              /* 1: gradient test held */
    double gradient_rel;        /* ||g_free|| / ||pressure + weight forces|| at the end */
    double max_strain;          /* max over triangles and sheets of sqrt(lambda1) - 1 */
    double seconds;             /* wall time of infl_sheet_simulate */
    double assembly_seconds, factor_seconds, solve_seconds; /* Newton split */
    double *strain_top, *strain_bottom;   /* per triangle, sqrt(lambda1) - 1 */
    int8_t *tension_top, *tension_bottom; /* per triangle: 0 slack, 1 wrinkled, 2 taut */
    int32_t num_variables;      /* 3 * (vertices + non-fused vertices) */
    double fit_energy;          /* the target springs' part of energy (0 without fit_weight) */
    int factorizations;         /* Newton's numeric factorizations, failed (indefinite) ones included */
    int failed_factorizations;  /* factorizations that found the shifted Hessian indefinite */
    int cg_iterations;          /* CG iterations of newton_cg_iter / factor_reuse_iter */
    int reused_factors;         /* Newton steps solved with an earlier factor (no factorization) */
    int patch_solves, patch_iterations, patch_factorizations; /* patch_solves: solves, their Newton work */
    int ordering_used;          /* infl_ordering of the Newton Hessian's factor (AMD or NESTED_DISSECTION) */
    double continuation_pressure_kpa; /* the load continuation's first pressure (0: none) */
    int continuation_iterations;      /* its Newton iterations (included in iterations) */
    int saddle_escapes;         /* times Newton met the gradient test at a saddle and left it along
                                   negative curvature (negative_curvature) */
    int check_factorizations;   /* factorizations of those saddle checks (the gradient test held where the
                                   last Hessian needed a shift): factorizations = iterations +
                                   failed_factorizations + check_factorizations */
} infl_sim_result;

void infl_sim_defaults(infl_sim_opts *opts);
/* Inflate the sheet. On INFL_ERR_NOT_CONVERGED the result is still filled (last iterate,
   converged = 0). Other failures leave the result empty. */
infl_status infl_sheet_simulate(infl_ctx *ctx, const infl_mesh *rest, const infl_sim_opts *opts,
                                infl_sim_result *result);
void infl_sim_result_free(infl_ctx *ctx, infl_sim_result *result);
/* OBJ with groups `g top` and `g bottom`, each with the rest mesh's vertex count and
   order (top vertices 1..n, bottom n+1..2n; bottom faces reversed so normals point out). */
infl_status infl_sim_write_obj(infl_ctx *ctx, const char *path, const infl_mesh *rest,
                               const infl_sim_result *result);
/* Volume enclosed by given top/bottom positions of a rest mesh (same conventions). */
infl_status infl_sheet_volume(infl_ctx *ctx, const infl_mesh *rest, const double *top,
                              const double *bottom, double *volume);

/* Transfer an inflated state to another rest mesh of the same sheet (coarse-to-fine starts):
   each vertex of dst is located in a triangle of src's rest mesh and gets the barycentric
   interpolation of its top and bottom positions (nearest triangle, clamped, outside src).
   Pass the result as start_top / start_bottom (dst vertex order, 3 per vertex each). */
infl_status infl_sim_transfer(infl_ctx *ctx, const infl_mesh *src, const double *src_top, const double *src_bottom,
                              const infl_mesh *dst, double *dst_top, double *dst_bottom);
