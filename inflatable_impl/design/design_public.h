/* design — public part: target validation, curvature, LSCM, anisotropic
   local-global flattening against a hull of reciprocal stretches, self-overlap
   check and repair of the flattening, smoothest line fields and stripe patterns.
   Included by inflatable.h; do not include directly.

   Conventions. The target is a triangle mesh in mm, counter-clockwise triangles
   (right-hand normals). A flattening f maps it to the plane; per triangle t its
   Jacobian J_t = grad f (2x2) is expressed in the triangle's tangent basis
   (b0 along edge 01, b1 = n x b0). J = U diag(sigma) V^T; the pattern's axis 1 maps
   to sheet direction U e0 (angle frame_angle from the sheet x axis) and to surface
   direction B V e0. A pattern with principal stretches (s1, s2) fits a triangle when
   sigma = (1/s1, 1/s2) (paper eq. 10). */

/* ---------------------------------------------------------------- target check */
typedef struct infl_target_info {
    int32_t num_vertices, num_triangles, num_edges;
    int32_t num_boundary_loops;     /* 1 for a disk, 1 + holes */
    int32_t num_boundary_edges;
    int32_t euler_characteristic;   /* V - E + F */
    int32_t genus;                  /* (2 - chi - loops) / 2 */
    int32_t outer_loop;             /* index of the longest boundary loop */
    double area, bbox_diagonal;
} infl_target_info;

/* Validates a design target: finite coordinates, indices in range, no degenerate or
   zero-area triangles, every vertex used, edge-manifold, vertex-manifold, consistently
   oriented, one connected component, with boundary, genus 0 (a disk or a disk with
   holes). Otherwise INFL_ERR_INVALID_ARGUMENT with a message naming the vertex, edge or
   triangle. info may be NULL. */
infl_status infl_target_check(infl_ctx *ctx, const infl_mesh *target, infl_target_info *info);

/* ---------------------------------------------------------------- curvature */
typedef struct infl_curvature_opts {
    int rings;           /* neighbourhood of the per-vertex quadric fit, default 2 */
} infl_curvature_opts;
void infl_curvature_defaults(infl_curvature_opts *opts);

/* Sign: curvature is positive where the surface bends away from its normal (a sphere
   with outward normals has k1 = k2 = +1/R). */
typedef struct infl_curvature {
    int32_t num_vertices, num_triangles;
    double *vertex_normal;          /* 3 V, unit */
    double *vertex_k;               /* 2 V: k1 >= k2 */
    double *vertex_dir;             /* 6 V: unit d1 (xyz), d2 (xyz) */
    double *triangle_shape_operator; /* 4 T: 2x2 symmetric, in the triangle's tangent basis */
    double *triangle_k;             /* 2 T: k1 >= k2 (eigenvalues of the averaged operator) */
    double *triangle_dir;           /* 6 T: unit d1, d2 in 3D (in the triangle plane) */
} infl_curvature;

/* Per-vertex shape operator by a quadric fit (Panozzo et al. 2010), averaged onto
   each triangle and eigen-decomposed (paper §8.1.2). */
infl_status infl_curvature_compute(infl_ctx *ctx, const infl_mesh *mesh, const infl_curvature_opts *opts,
                                   infl_curvature *out);
void infl_curvature_free(infl_ctx *ctx, infl_curvature *c);

/* ---------------------------------------------------------------- LSCM */
typedef struct infl_lscm_opts {
    int32_t pin[2];        /* vertices held at (0,0) and (|p1 - p0|, 0); -1: automatic
                              (two boundary vertices far apart), default -1, -1 */
    int rescale_area;      /* 1 (default): scale so the flat area fits the 3D area (least squares
                              over triangles) and centre at the origin */
} infl_lscm_opts;
void infl_lscm_defaults(infl_lscm_opts *opts);
/* Least-squares conformal map (Lévy et al. 2002) of a disk-like mesh (with holes).
   uv: caller array of 2 V. */
infl_status infl_lscm(infl_ctx *ctx, const infl_mesh *mesh, const infl_lscm_opts *opts, double *uv);

/* ---------------------------------------------------------------- flattening */
/* Convex polygon of admissible reciprocal stretches (1/s1, 1/s2): num_points vertices
   (x = 1/s1, y = 1/s2) in either orientation; 1 point or 2 (a segment) are allowed. */
typedef struct infl_stretch_hull {
    int32_t num_points;
    const double *points;  /* 2 per point */
} infl_stretch_hull;

/* Closest point of the hull to p (the projection of the local step). */
infl_status infl_stretch_hull_project(infl_ctx *ctx, const infl_stretch_hull *hull, const double p[2],
                                      double out[2]);

typedef struct infl_flatten_opts {
    int max_iterations;       /* local-global iterations, default 1000 */
    double tolerance;         /* stop when E_{k-1} - E_k <= tolerance * E_k (+1e-15 |M|), default 1e-9 */
    const double *initial_uv; /* 2 V start; NULL: LSCM */
    infl_lscm_opts lscm;
    int allow_axis_swap;      /* 1 (default): the pattern's axis 1 may go to either singular direction */
    int check_overlap;        /* 1 (default): report flips and boundary self-intersections */
    int repair_overlap;       /* 1 (default): remove a detected overlap (see infl_flat_repair) */
    int anderson_memory;      /* Anderson acceleration of the iteration, guarded by the energy
                                 (0 = plain local-global), default 5, at most 8 */
} infl_flatten_opts;
void infl_flatten_defaults(infl_flatten_opts *opts);

/* Per-triangle quantities of a flat map: what the coarsened optimization needs. */
typedef struct infl_flat_frames {
    int32_t num_triangles;
    double *area;             /* T: 3D areas */
    double *basis;            /* 6 T: b0 xyz, b1 xyz */
    double *grad_basis;       /* 6 T: barycentric gradients in the basis (2x3: x row, y row) */
    double *jacobian;         /* 4 T: row-major 2x2 */
    double *u;                /* 4 T: U (row-major, columns = sheet directions of pattern axes 1, 2) */
    double *v;                /* 4 T: V (row-major, columns = basis coordinates of surface directions) */
    double *sigma;            /* 2 T: singular values paired with pattern axes 1, 2 (sigma_2 < 0: flipped) */
    double *target_sigma;     /* 2 T: projection onto the hull = (1/s1, 1/s2) */
    double *frame_angle;      /* T: angle of U e0 from the sheet x axis, in (-pi/2, pi/2] */
    double *surface_dir;      /* 3 T: unit 3D direction B V e0 of pattern axis 1 */
    double *fit_error;        /* T: (sigma1 - t1)^2 + (sigma2 - t2)^2 */
} infl_flat_frames;
void infl_flat_frames_free(infl_ctx *ctx, infl_flat_frames *f);
/* Evaluates the frames of a flat map uv (2 V) against a hull (NULL hull: targets =
   sigma, fit_error = 0). E_fit of eq. (10) is returned in *fit_energy (may be NULL). */
infl_status infl_flat_frames_compute(infl_ctx *ctx, const infl_mesh *target, const double *uv,
                                     const infl_stretch_hull *hull, int allow_axis_swap,
                                     infl_flat_frames *out, double *fit_energy);

typedef struct infl_overlap_report {
    int32_t flipped_triangles;          /* det J <= 0 */
    int32_t boundary_intersections;     /* pairs of crossing flat boundary edges */
    int32_t first_flipped;              /* a triangle index, or -1 */
    int32_t first_crossing[2];          /* two boundary edges (as halfedges 3t+k), or -1 */
    int overlapping;                    /* 1 when either count is non-zero */
} infl_overlap_report;
/* Global self-overlap test of a flat map: flipped triangles and crossings of the flat
   boundary (for a disk with holes a locally injective map with a non-crossing boundary
   is globally injective). */
infl_status infl_flat_overlap_check(infl_ctx *ctx, const infl_mesh *target, const double *uv,
                                    infl_overlap_report *report);

typedef struct infl_repair_opts {
    int max_iterations;        /* default 500 */
    double separation;         /* boundary barrier range as a fraction of the mean edge length, default 0.25 */
} infl_repair_opts;
void infl_repair_defaults(infl_repair_opts *opts);
/* Removes overlap: from an injective start (Tutte embedding of the target with holes
   filled, boundary on a circle), minimizes the local-global fit energy to the given
   targets M_t = U diag(target) V^T plus barriers against flips and boundary contact,
   with a line search that never leaves the injective set. uv (2 V) in: the
   overlapping map (used for the targets); out: an injective map. */
infl_status infl_flat_repair(infl_ctx *ctx, const infl_mesh *target, const infl_stretch_hull *hull,
                             const infl_repair_opts *opts, double *uv, infl_overlap_report *after);

typedef struct infl_flatten_result {
    int32_t num_vertices, num_triangles;
    double *flat_positions;   /* 2 V, mm */
    infl_flat_frames frames;  /* at flat_positions */
    double fit_energy;        /* E_fit, eq. (10) */
    double fit_energy_initial;/* at the start (LSCM) */
    int iterations, converged;
    infl_overlap_report overlap_before, overlap_after; /* zero when not checked */
    int repaired;
    double seconds;
} infl_flatten_result;
/* Anisotropic local-global flattening (paper §8.1.1): local step = per-triangle SVD with
   the singular values projected onto the hull (rotations kept), global step = two
   Poisson solves with one prefactored cotangent Laplacian. */
infl_status infl_flatten(infl_ctx *ctx, const infl_mesh *target, const infl_stretch_hull *hull,
                         const infl_flatten_opts *opts, infl_flatten_result *out);
void infl_flatten_result_free(infl_ctx *ctx, infl_flatten_result *r);

/* ---------------------------------------------------------------- line fields, stripes */
typedef enum infl_field_kind {
    INFL_FIELD_VERTEX_ANGLE = 0,   /* 1 per vertex: angle from the x axis (meshes in the xy plane) */
    INFL_FIELD_VERTEX_VECTOR = 1,  /* 3 per vertex: any vector, projected to the tangent plane */
    INFL_FIELD_TRIANGLE_ANGLE = 2, /* 1 per triangle (xy-plane meshes), averaged to vertices as a line field */
    INFL_FIELD_TRIANGLE_VECTOR = 3 /* 3 per triangle */
} infl_field_kind;

typedef struct infl_line_field_opts {
    int align_boundary;     /* 1 (default): boundary vertices fixed to the boundary tangent */
    int max_iterations;     /* inverse iterations when no boundary is fixed, default 300 */
    double tolerance;       /* residual test (as in infl_stripe_opts), default 1e-7 */
    uint64_t seed;          /* default 1234567 */
} infl_line_field_opts;
void infl_line_field_defaults(infl_line_field_opts *opts);
/* Smoothest line field (Knöppel et al. 2013, n = 2): 3 per vertex unit tangent vectors. */
infl_status infl_line_field_smoothest(infl_ctx *ctx, const infl_mesh *mesh, const infl_line_field_opts *opts,
                                      double *vertex_vectors);

typedef struct infl_stripe_opts {
    int field_kind;               /* infl_field_kind, default INFL_FIELD_VERTEX_ANGLE */
    double rotate;                /* radians added to the field (pi/2: the orthogonal family), default 0 */
    const double *vertex_frequency; /* optional per-vertex frequency (cycles per unit length) */
    int max_iterations;           /* inverse iterations, default 300 */
    double tolerance;             /* residual ||A x - mu B x||_{B^-1} <= tolerance * max_i(A_ii/B_ii), default 1e-8 */
    uint64_t seed;                /* start vector, default 1234567 */
    int spread_zeros;             /* 1 (default): spread a zero's 2 pi n jump over the corners (as Knöppel) */
} infl_stripe_opts;
void infl_stripe_defaults(infl_stripe_opts *opts);

typedef enum infl_singularity_kind {
    INFL_SINGULARITY_BRANCH = 0,  /* the line field turns by a half (index +-1/2): triangle of a branch point */
    INFL_SINGULARITY_ZERO = 1     /* psi vanishes: a stripe ends or forks (index n) */
} infl_singularity_kind;
typedef struct infl_singularity {
    int32_t triangle;
    int32_t kind;                 /* infl_singularity_kind */
    double index;                 /* +-0.5 (branch) or integer n (zero) */
} infl_singularity;

typedef struct infl_stripe_result {
    int32_t num_triangles;
    double *corner_coords;        /* 3 T: phase (radians) at corner k of triangle t; level sets
                                     0 mod 2 pi are the stripes, spacing 1/frequency */
    int32_t *triangle_branch;     /* T: line-field index of the triangle times 2 (0 regular, +-1 branch) */
    int32_t *triangle_zero;       /* T: winding n of psi around the triangle (0 regular) */
    int32_t num_singularities;
    infl_singularity *singularities;
    double branch_index_sum;      /* sum of branch indices (= Euler characteristic for a field tangent to
                                     the boundary) */
    double eigenvalue, residual;  /* Rayleigh quotient and relative residual at the end */
    int iterations, converged;
    double *vertex_psi;           /* 2 V: unit complex psi per vertex */
} infl_stripe_result;
/* Stripe pattern (Knöppel, Crane, Pinkall, Schröder 2015) on any triangle mesh (planar or
   a surface) with a line field: the phase alpha has grad alpha ~ 2 pi frequency X. */
infl_status infl_stripes(infl_ctx *ctx, const infl_mesh *mesh, const double *field, double frequency,
                         const infl_stripe_opts *opts, infl_stripe_result *out);
void infl_stripe_result_free(infl_ctx *ctx, infl_stripe_result *r);
/* Two orthogonal patterns (field and field + pi/2) at the same frequency: the texture
   coordinates of a reflection-symmetric cell. */
infl_status infl_stripes_pair(infl_ctx *ctx, const infl_mesh *mesh, const double *field, double frequency,
                              const infl_stripe_opts *opts, infl_stripe_result *first,
                              infl_stripe_result *second);

/* the coarsened design optimization (paper §8.1) */
#include "coarsened_public.h"

/* dehomogenization (paper §8.2) */
#include "dehom_public.h"

/* the whole design flow */
#include "flow_public.h"
