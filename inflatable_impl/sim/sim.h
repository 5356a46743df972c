/* sim — internal interface other modules may use: the membrane energy density,
   the sheet model (top/bottom variable map with shared fused vertices), the
   assembled inflation energy with gradient and fixed-pattern Hessian, and the
   Newton equilibrium driver. Units: mm, MPa (N/mm^2), N. */
#ifndef INFL_SIM_H
#define INFL_SIM_H
#include "../core/core.h"
#include "../linalg/linalg.h"

#define INFL__SIM_PI 3.14159265358979323846

/* tension states (per triangle and sheet) */
enum { INFL_SIM_SLACK = 0, INFL_SIM_WRINKLED = 1, INFL_SIM_TAUT = 2 };

/* ---- membrane energy density (membrane_energy.c) */
typedef struct infl__sim_psi {
    double lambda[2];  /* eigenvalues of C, lambda[0] >= lambda[1] */
    double q[4];       /* eigenvectors as columns */
    double gap, det, k, eps;
    int state;
    double psi;
    double dpsi[3];    /* d psi / dC (xx, xy, yy) of the symmetric matrix */
} infl__sim_psi;
void infl__sim_psi_eval(const double c[3], double k, double eps, int tension_field, infl__sim_psi *out);
void infl__sim_psi_hessian_apply(const infl__sim_psi *p, const double c[3], const double dc[3], double out[3]);
double infl__sim_membrane_triangle(const double x[9], const double g[6], double area, double k, double eps,
                                   int tension_field, double grad[9], double *hess, int *state,
                                   double *strain);
/* The same with only the Hessian entries of row >= column written (the assembly's) */
double infl__sim_membrane_triangle_lower(const double x[9], const double g[6], double area, double k, double eps,
                                         int tension_field, double grad[9], double *hess, int *state,
                                         double *strain);
double infl__sim_rest_gradients(const double p0[2], const double p1[2], const double p2[2], double g[6]);

/* ---- signed tetrahedron volume det(x0, x1, x2) / 6 with gradient and Hessian (volume.c) */
double infl__sim_tet_volume(const double x[9], double grad[9], double *hess /* 81 or NULL */);

/* ---- sheet model (sheet_model.c) */
typedef struct infl__sim_sheet {
    int32_t num_vertices, num_triangles;
    double *rest;            /* 2 per vertex */
    int32_t *triangles;      /* 3 per triangle, CCW */
    uint8_t *fused;          /* per vertex (fused, hole rim, or on the mesh boundary) */
    uint8_t *boundary;       /* per vertex: on a boundary edge of the rest mesh */
    uint8_t *wall;           /* per triangle: all three vertices fused (no air) */
    int32_t *reduced[2];     /* [sheet][vertex] -> reduced vertex (sheet 0 top, 1 bottom) */
    int32_t num_reduced;     /* variables = 3 * num_reduced */
    double *grad_lambda;     /* 6 per triangle */
    double *area;            /* rest area per triangle */
    double total_area;
    int32_t *triangle_index; /* per triangle: its index in the caller's mesh (triangles are
                                renumbered in variable order; NULL on patch sheets) */
} infl__sim_sheet;
/* fused: per vertex flags or NULL (then only the boundary is fused). */
infl_status infl__sim_sheet_create(infl_ctx *ctx, int32_t num_vertices, const double *xyz, int32_t num_triangles,
                                   const int32_t *triangles, const uint8_t *fused, infl__sim_sheet *out);
void infl__sim_sheet_free(infl_ctx *ctx, infl__sim_sheet *sheet);
/* Fused flags of a mesh: attributes "fused" or "hole_rim" (vertex domain, non-zero). NULL if none. */
uint8_t *infl__sim_mesh_fused_flags(infl_ctx *ctx, const infl_mesh *mesh, int *found);
/* x (3 * num_reduced) from per-sheet positions and back. */
void infl__sim_sheet_gather(const infl__sim_sheet *s, const double *top, const double *bottom, double *x);
void infl__sim_sheet_scatter(const infl__sim_sheet *s, const double *x, double *top, double *bottom);

/* ---- assembled energy (sheet_energy.c) */
typedef struct infl__sim_params {
    double k;              /* E t / 6, N/mm */
    double eps;            /* relaxed stiffness, default 1e-8 */
    int tension_field;     /* default 1 */
    int wall_tension_field;/* 1: relaxation also in wall (fused-region) triangles (reference default) */
    double pressure;       /* MPa */
    double gravity[3];     /* weight per rest sheet area (both sheets together), N/mm^2, as a vector */
    int mirror;            /* 1: the bottom sheet is the reflection z -> -z of the top: only the top
                              elements are evaluated, their energy, volume, gradient and Hessian
                              doubled; the bottom copies of non-fused vertices are fixed (set them
                              with infl__sim_mirror_bottom). Needs gravity[2] == 0 and fused z held. */
} infl__sim_params;
/* note: initialize with infl__sim_params_defaults, then set fields */
void infl__sim_params_defaults(infl__sim_params *p);

typedef struct infl__sim_energy {
    infl_ctx *ctx;
    const infl__sim_sheet *sheet;
    infl__sim_params params;
    int64_t num_elements;      /* 2 * triangles (sheet-triangles) */
    /* per element scratch */
    double *elem_energy, *elem_volume, *elem_grad; /* 1, 1, 9 per element */
    double *elem_hess;          /* 45 per element (its six 3x3 vertex blocks, sheet_assembly.c) */
    int8_t *elem_state;
    double *elem_strain;
    /* gradient gather: for each reduced vertex the list of (element * 9 + 3 * local vertex) */
    int64_t *grad_ptr;
    int64_t *grad_src;
    /* Hessian on free variables */
    int32_t num_free;
    int32_t *free_index;       /* variable -> free index or -1 */
    int64_t *free_var;         /* free index -> variable (num_free, increasing) */
    infl_sparse hessian;       /* symmetric lower pattern over free variables */
    /* Hessian gather (sheet_assembly.c): per vertex block the list of element blocks
       (4 * value offset + 2 * diagonal + transposed), the 9 output positions (-1: not stored), and the
       stored entries no element reaches */
    int64_t hess_blocks, *hess_ptr, *hess_src, *hess_out;
    int64_t hess_orphans, *hess_orphan;
    int have_pattern;
    infl_cholesky *chol;       /* the Newton solves' analysis (and factor) of the Hessian pattern,
                                  kept across solves on this energy; freed with it */
    /* optional target attraction (inverse-design-reference §4.2), not owned: per reduced
       vertex a spring coefficient c_i (N/mm, 0 = none) and an anchor P_i (3 values);
       adds  sum_i c_i |x_i - P_i|^2 / 2  to the potential */
    const double *fit_coef, *fit_target;
    /* last evaluation */
    double elastic_energy, volume, gravity_work, fit_energy;
    /* mirror mode: per variable weight of the convergence norm (1/2 on non-fused top variables,
       1 on fused ones) so that the norm equals the full two-sheet model's; NULL otherwise */
    double *norm_weight;
} infl__sim_energy;
/* Mirror mode: bottom copies of non-fused vertices := reflection of the top copies. */
void infl__sim_mirror_bottom(const infl__sim_sheet *s, double *x);

infl_status infl__sim_energy_init(infl_ctx *ctx, infl__sim_energy *e, const infl__sim_sheet *sheet,
                                  const infl__sim_params *params, const uint8_t *fixed /* per variable or NULL */);
void infl__sim_energy_free(infl__sim_energy *e);
/* Total potential E = sum A psi - p V - gravity work; grad (3 * num_reduced) may be NULL. */
#ifdef INFL__SIM_TRACE
extern double infl__sim_trace_eval_seconds; /* energy evaluations: time and count (trace builds) */
extern long infl__sim_trace_evals;
#endif
double infl__sim_energy_eval(infl__sim_energy *e, const double *x, double *grad);
/* Hessian over the free variables into e->hessian (values; pattern built on the first call). */
infl_status infl__sim_energy_hessian(infl__sim_energy *e, const double *x);
/* Both in one element pass: Hessian values, the potential (*value) and grad (non-NULL). */
infl_status infl__sim_energy_hessian_grad(infl__sim_energy *e, const double *x, double *grad, double *value);
/* Enclosed volume of x (air triangles of both sheets). */
double infl__sim_volume(const infl__sim_sheet *s, const double *x);

/* ---- equilibrium (equilibrium.c) */
typedef struct infl__sim_newton_opts {
    int max_iter;
    double tolerance;          /* ||g_free|| <= tol * ||pressure + gravity force|| */
    int verbose;
    int negative_curvature;    /* 1: add the negative-curvature direction after a shifted factorization */
    int saddle_check;          /* 1: a point passing the gradient test whose last Hessian needed a shift
                                  (or was never factored) is checked: when the Hessian there has a negative
                                  curvature direction, Newton leaves along it instead of stopping */
} infl__sim_newton_opts;
/* Patch solves (local_solve.c): Newton on the vertices carrying the bulk of the residual */
typedef struct infl__sim_local_opts {
    double trigger;            /* try a patch solve when |g|/F is below this (e.g. 0.1) */
    double trigger_low;        /* ... and not below this (e.g. 1e-3: the final Newton steps are global) */
    double share;              /* seed: the largest-force vertices carrying this share of |g|^2 */
    double share_fallback;     /* the share when that patch exceeds max_fraction (0: none) */
    int rings;                 /* grown by this many rings of neighbours */
    double max_fraction;       /* no patch solve when the patch has more than this fraction of the vertices */
    double max_fraction_fallback; /* the same for the fallback share */
    double reduce;             /* patch target: |g_patch| <= reduce * |g| */
    int max_iter;              /* patch Newton iterations */
    int cg_max_iter;           /* the patch driver's cg_max_iter */
    int negative_curvature;
} infl__sim_local_opts;
/* CG options of infl__sim_newton_cg (0 = off) */
typedef struct infl__sim_newton_cg_opts {
    int cg_max_iter;           /* > 0: after a factorization shifted above the damping level, CG on
                                  (H + lm s I) d = -g preconditioned by it (newton_cg.c), at most this many iterations */
    int reuse_max_iter;        /* > 0: first try CG with the last factor (no new factorization) for at
                                  most this many iterations; factor when it does not converge */
    double cg_rtol;            /* relative residual of both CG solves (0: 1e-3) */
    double cg_radius;          /* CG steps at most this multiple of the shifted step's length (0: 10) */
    double abs_tolerance;      /* > 0: converged when the force norm is below this (instead of tolerance * F) */
    const infl__sim_local_opts *local; /* patch solves (NULL: none) */
    int one_pass;              /* 1: after a step, the Hessian, gradient and energy from one element pass */
    int ordering;              /* the Cholesky's fill-reducing ordering (infl_ordering; 0: AUTO) */
} infl__sim_newton_cg_opts;
typedef struct infl__sim_newton_stats {
    int iterations, converged, failed_factorizations, curvature_steps;
    int factorizations;        /* all numeric factorizations, failed ones included */
    double gradient_rel, energy;
    double assembly_seconds, factor_seconds, solve_seconds;
    int64_t nnz_l;
    int cg_iterations;         /* CG iterations (matrix-vector products with H), both uses */
    int reused_factors;        /* Newton steps solved with an earlier factor (no factorization) */
    int patch_solves, patch_iterations, patch_factorizations; /* patch solves and their Newton work */
    int ordering_used;         /* the Hessian factor's infl_ordering */
    int saddle_escapes;        /* steps that left a stationary point along negative curvature */
    int check_factorizations;  /* factorizations of the saddle checks, failed ones excluded (they count in
                                  failed_factorizations): factorizations = iterations + failed + these */
    int unbounded;             /* 1: stopped because the volume passed the bound no equilibrium
                                  reaches (the sheet inflates without bound) */
} infl__sim_newton_stats;
infl_status infl__sim_local_solve(infl__sim_energy *e, double *x, const double *g, const infl__sim_local_opts *lo,
                                  double tol_abs, infl__sim_newton_stats *patch_stats, int32_t *patch_vertices,
                                  int *did);
/* PCG on (H + shift I) d = b with a Cholesky factor as the preconditioner (newton_cg.c);
   work 4 n; status 0 converged (||r|| <= rtol ||b||), 1 iteration limit, 2 non-positive curvature */
infl_status infl__sim_pcg(infl_ctx *ctx, const infl_sparse *h, double shift, const infl_cholesky *chol,
                          const double *b, double rtol, int max_it, double radius_factor, double *d, double *work,
                          int *out_iters, int *out_status, double *out_rel);
infl_status infl__sim_newton(infl__sim_energy *e, double *x, const infl__sim_newton_opts *opts,
                             infl__sim_newton_stats *stats);
/* The same with the CG options (cg NULL: off, i.e. infl__sim_newton). */
infl_status infl__sim_newton_cg(infl__sim_energy *e, double *x, const infl__sim_newton_opts *opts,
                                const infl__sim_newton_cg_opts *cg, infl__sim_newton_stats *stats);
/* A start: top +z, bottom -z bump shaped like circular tubes of the local channel width
   (scale 1: the circular cross-section); contract = 1 also moves the sheet in-plane as the
   tubes would (least-squares fit of the tube model's in-plane contraction). mean_width (may
   be NULL): twice the mean half-width D over the vertices with air, the sheet's typical
   channel width (the load continuation's length scale). */
infl_status infl__sim_initial_bump(infl_ctx *ctx, const infl__sim_sheet *s, double scale, int contract, double *x,
                                   double *mean_width);
/* Target springs of the public fit_weight / fit_targets options (sim_api.c):
   coef (num_reduced) and anchor (3 * num_reduced). */
void infl__sim_fit_springs(const infl__sim_sheet *s, double fit_weight, const double *targets, double *coef,
                           double *anchor);
/* Rigid-motion pins (6 variables) into fixed (per variable). */
void infl__sim_rigid_pins(const infl__sim_sheet *s, const double *x, uint8_t *fixed);

#endif
