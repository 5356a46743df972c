/* homog — internal interface other modules may use (and the tests).

   Nondimensional units inside: lengths in h (the pattern's cell size), energies
   in k = E t / 6 per unit area; the pressure is p~ = p h / k = 6 Pi.
   Variables of a cell: x = [u (3 per fluctuation node) | s1 s2 s3 kappa alpha]. */
#ifndef INFL_HOMOG_H
#define INFL_HOMOG_H
#include "../core/core.h"
#include "../linalg/linalg.h"

#define INFL__HOMOG_NM 5        /* macro variables */
#define INFL__HOMOG_S1 0
#define INFL__HOMOG_S2 1
#define INFL__HOMOG_S3 2
#define INFL__HOMOG_KAPPA 3
#define INFL__HOMOG_ALPHA 4

/* ---- membrane element (tension-field neo-Hookean, k = 1; notes §1) */
/* psi(C) for C = [c00 c01; c01 c11]; dpsi = dpsi/dC (symmetric, 3 values c00 c01 c11),
   state 0 slack, 1 wrinkled, 2 taut. */
double infl__homog_psi(const double c[3], double dpsi_dc[3], int *state);
/* Energy of one triangle: area * psi(F^T F), F = [x1-x0, x2-x0] Dinv. x: 9 values.
   grad (9) and hess (81, row-major) may be NULL. */
double infl__homog_triangle_energy(const double x[9], const double dinv[4], double area, double *grad,
                                   double *hess);
/* tension_field 0: plain neo-Hookean (NaN for det C <= 0) */
double infl__homog_triangle_energy_ex(const double x[9], const double dinv[4], double area, int tension_field,
                                      double *grad, double *hess);

/* ---- bending map (paper eq. 3-4 in closed form, stable for small kappa t)
   v = (x, y, h, kappa, alpha): xhat = (x, y, 0) + D d + Q e_z with d = (cos a, sin a)
   the principal curvature direction, t = d . (x, y). jac 3x5 row-major, hess 3 x (5x5). */
void infl__homog_bend(const double v[5], double xhat[3], double *jac, double *hess);

/* ---- the cell */
/* One diagonal block of the u block in the eigenspaces of the sheet exchange (homog_symmetry.c) */
typedef struct infl__homog_reduced {
    int32_t n;               /* unknowns */
    int32_t *dof;            /* per u unknown (3 nu): its reduced unknown or -1 */
    double *coef;            /* per u unknown: the basis weight (+-1, +-1/sqrt 2) */
    infl_sparse a;           /* lower; P^T H_uu P */
    int64_t *slot;           /* per stored entry of the u block (huu): slot in a, or -1 */
    double *tcoef;           /* per stored entry: weight */
    infl_cholesky *chol;     /* analysed on first use */
} infl__homog_reduced;

/* The gauge-invariant shift of the stiffness (homog_stiffness.c): the factor holds A = H_p + shift I on
   the pinned unknowns; the shift that does not depend on the pinned node is shift (I - T T^T) (T the
   orthonormal rigid translations, pinned rows zero), i.e. B = A - U U^T with U = sqrt(shift) T, solved
   by the Woodbury formula with Z = A^-1 U and the Cholesky factor of K = I - U^T Z. One per solve
   space: the full u block, or the two blocks of the sheet exchange. */
typedef struct infl__homog_transfix {
    int32_t n;               /* unknowns of the space */
    int k;                   /* columns of U (0: no shift, plain A) */
    double *u, *z;           /* n x k, column-major */
    double kl[9];            /* Cholesky factor of K (k x k, row-major lower) */
} infl__homog_transfix;

/* CPU time (clock()) and counts per phase of one homogenization */
typedef struct infl__homog_prof {
    double assemble_s, energy_s, factor_s, solve_s;
    int32_t assemblies, energies, factorizations, failed_factorizations, solves;
} infl__homog_prof;
double infl__homog_cpu_seconds(void);

typedef struct infl__homog_cell {
    int32_t nv;              /* mesh vertices */
    int32_t nt;              /* mesh triangles */
    int32_t nu;              /* fluctuation nodes */
    int32_t nvars;           /* 3 nu + 5 */
    double *rest;            /* 2 nv, rest positions in h units, centred on the cell centre */
    int32_t *tris;           /* 3 nt */
    double *tri_dinv;        /* 4 nt */
    double *tri_area;        /* nt */
    uint8_t *fused;          /* nv, OR over periodic classes */
    int32_t *node_of;        /* 2 nv: fluctuation node of sheet vertex (top i, bottom nv + i) */
    int32_t num_caps;        /* periodic end-cap triangles (sheet vertex indices) */
    int32_t *caps;           /* 3 num_caps */
    int32_t pin_node;        /* pinned fluctuation node */
    double area0;            /* rest cell area (h^2) */
    double size[2];          /* rest cell sides (h units) */
    double h_mm;             /* unit length */
    double pressure;         /* p~ = p h / k */
    /* Hessian layout */
    infl_sparse huu;         /* lower, 3 nu */
    int64_t num_trip;
    int64_t *slot;           /* per triplet */
    int64_t *elem_trip;      /* per element (nt sheet-top, nt sheet-bottom, caps, nodes): first triplet */
    /* scratch per sheet vertex */
    double *xhat;            /* 3 * 2nv */
    double *jac;             /* 24 * 2nv: d xhat / d (u3, s1 s2 s3 kappa alpha) */
    double *bhess;           /* 75 * 2nv */
    double *vgrad;           /* 3 * 2nv: dE / d xhat */
    double *trip_val;        /* num_trip */
    infl_cholesky *chol;     /* analysis of the u block (lazily), reused by every solve */
    double *hum_buf;         /* 3nu x 5 */
    double sym_penalty;      /* > 0: add mu |antisymmetric part|^2 / 2 to the u block (solver only) */
    double last_stiffness_shift; /* shift of the last stiffness factorization */
    int wall_tension_field;  /* 1 (reference): TFT also in fused regions (3 fused vertices); 0: plain NH there */
    infl__homog_prof prof;   /* CPU seconds and counts per phase (INFL_HOMOG_DEBUG prints them) */
    int has_reduced;         /* the pin is fused: reduced[0] (symmetric) and reduced[1] (antisymmetric) exist */
    infl__homog_reduced reduced[2];
    int stiff_blocks;        /* the stiffness factorization is of the two blocks (symmetric state, kappa = 0) */
    infl__homog_transfix tfix[3]; /* the gauge-invariant stiffness shift: [0] full u block, [1], [2] the blocks */
    int shift_modulo_translations; /* 1 (default): the stiffness shift is gauge invariant (tfix); 0: tau I on the
                                      pinned unknowns (before homog2; opts.stable_equilibrium = 0) */
    int stiff_factor_ready;  /* the stiffness factorization (at last_stiffness_shift) is of the u block at the
                                state the stability check just analysed (infl__homog_unstable_mode); any
                                Newton solve clears it */
} infl__homog_cell;

/* Build from a mesh (mm): periodic identification, nodes, caps, pin, Hessian pattern. */
infl_status infl__homog_cell_init(infl_ctx *ctx, infl__homog_cell *cell, const infl_cell_mesh *mesh,
                                  double h_mm, double pressure_nd);
void infl__homog_cell_free(infl_ctx *ctx, infl__homog_cell *cell);
/* Identity start: s = (1,1,0), u = 0, kappa = alpha = 0. */
void infl__homog_cell_start(const infl__homog_cell *cell, double *x);
/* Start with the sheets lifted by +-slope * distance to the fused set (a tent). */
infl_status infl__homog_cell_start_inflated(infl_ctx *ctx, const infl__homog_cell *cell, double *x, double slope);

/* Dense part of the cell Hessian. */
typedef struct infl__homog_hess {
    double *hum;             /* 3nu x 5, column-major (column m holds d2E/du dm_m) */
    double hmm[25];
} infl__homog_hess;

/* Energy per unit rest area (nondimensional) at x; grad (nvars) and, when hess != NULL,
   the Hessian (cell->huu values + hess). Returns NaN outside the domain. */
double infl__homog_cell_energy(infl__homog_cell *cell, const double *x, double *grad, infl__homog_hess *hess);
/* Enclosed volume (h^3) and membrane energy / pressure work parts. */
double infl__homog_cell_volume(infl__homog_cell *cell, const double *x);
/* Full dense Hessian (tests only; nvars^2). */
infl_status infl__homog_cell_dense_hessian(infl_ctx *ctx, infl__homog_cell *cell, const double *x, double *h);

/* ---- the blocks of the sheet-exchange symmetry (valid at symmetric states with kappa = 0) */
infl_status infl__homog_reduced_init(infl_ctx *ctx, infl__homog_cell *c, int which);
void infl__homog_reduced_free(infl_ctx *ctx, infl__homog_reduced *r);
/* values from the assembled u block (after infl__homog_apply_pin or not: pin rows map to nothing) */
void infl__homog_reduced_assemble(infl__homog_cell *c, int which);
void infl__homog_reduced_project(const infl__homog_cell *c, int which, int ncols, const double *x, double *y);
void infl__homog_reduced_expand_add(const infl__homog_cell *c, int which, const double *y, double *x);
infl_status infl__homog_reduced_factor(infl_ctx *ctx, infl__homog_cell *c, int which, double shift);
infl_status infl__homog_reduced_solve(infl_ctx *ctx, infl__homog_cell *c, int which, int nrhs, const double *b,
                                      double *x);

/* ---- solver and stiffness */
typedef struct infl__homog_solve_opts {
    uint8_t fixed_macro[INFL__HOMOG_NM];
    double grad_tol;
    int max_iterations;
    int top_bottom_symmetric; /* project every iterate onto the states symmetric under the
                                 exchange of the sheets (z -> -z); planar stage only */
    double max_stretch_change; /* > 0: stop (not converged) as soon as s1, s2 or s3 moved farther
                                  than this from the start (the escape from a saddle) */
} infl__homog_solve_opts;
/* The projection (keeps the pinned node where it is). */
void infl__homog_symmetrize(const infl__homog_cell *cell, double *x);
/* x is symmetric under the exchange of the sheets (to 1e-12) */
int infl__homog_is_symmetric(const infl__homog_cell *cell, const double *x);
typedef struct infl__homog_solve_info {
    int iterations;
    int factorizations;
    int converged;
    double grad_norm;
    double energy;
} infl__homog_solve_info;
/* Newton on the cell (pin node and fixed macro variables held). */
infl_status infl__homog_solve(infl_ctx *ctx, infl__homog_cell *cell, double *x, const infl__homog_solve_opts *opts,
                              infl__homog_solve_info *info);

/* Stretching tensor (eq. 7, u relaxed; kappa, alpha fixed), d2E* / dS2 per unit inflated area,
   in the (s1, s2, s3) variables (no Voigt halving). Bending k_b(alpha_i) for the given angles
   (eq. 7 with S and u relaxed). At a planar equilibrium. */
/* reuse_factor: the cell still holds the stiffness factorization of the u block at this x
   (infl__homog_bending_samples just ran at the same x) */
infl_status infl__homog_stretch_tensor(infl_ctx *ctx, infl__homog_cell *cell, const double *x, int reuse_factor,
                                       double c[9]);
infl_status infl__homog_bending_samples(infl_ctx *ctx, infl__homog_cell *cell, const double *x, int count,
                                        const double *alphas, double *kb);
/* Pin the pinned node in the assembled u block: rows/columns zero, diagonal 1; hum rows zero. */
void infl__homog_apply_pin(infl__homog_cell *cell, infl__homog_hess *hess);
/* Factor the pinned u block (+ shift I), analysing on first use. */
infl_status infl__homog_factor(infl_ctx *ctx, infl__homog_cell *cell, double shift);
/* Solve with that factorization (n x nrhs column-major; x may equal b). */
infl_status infl__homog_chol_solve(infl_ctx *ctx, infl__homog_cell *cell, int nrhs, const double *b, double *x);
/* Stability of the state x (kappa = 0): the most negative eigenvalue of the pinned u block
   relative to its mean |diagonal| (*lambda = 0 when positive definite) and its eigenvector
   (mode, 3 nu, max |.| = 1; zero when positive definite). homog_stability.c */
infl_status infl__homog_unstable_mode(infl_ctx *ctx, infl__homog_cell *cell, const double *x, double *lambda,
                                      double *mode);
/* Mean height of the inflated sheets (lumped area weights, both sheets) -> 0 (§5.1.3; at kappa = 0
   the reparametrization only shifts u3). */
void infl__homog_center_height(const infl__homog_cell *cell, double *x);
/* A planar equilibrium x that is a saddle: follow its most negative mode with an unrestricted Newton
   solve (kappa, alpha held; base: the planar stage's options) to a stable state nearby, at most 3
   times (homog_stability.c). *lambda0: the lowest relative eigenvalue at the first state; escapes and
   iterations are added to. */
infl_status infl__homog_stabilize(infl_ctx *ctx, infl__homog_cell *cell, double *x, const infl__homog_solve_opts *base,
                                  double *lambda0, int32_t *escapes, int32_t *iterations);
/* q from k_b at alpha_i = i pi / 5 + shift (exact 5x5 solve, eq. 8). */
int infl__homog_fit_q(const double *alphas, const double *kb, double q[5]);

#endif
