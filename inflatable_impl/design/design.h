/* design — internal interface other modules may use: the halfedge topology the
   design stage builds for a target mesh, triangle frames and helpers shared by
   the flattening, overlap and stripe files. */
#ifndef INFL_DESIGN_H
#define INFL_DESIGN_H
#include "../core/core.h"
#include "../linalg/linalg.h"
#include <math.h>
#include <string.h>

#define INFL__DESIGN_PI 3.14159265358979323846

/* Halfedge h = 3 f + k of triangle f runs from corner k to corner (k+1) % 3.
   twin[h] is the opposite halfedge or -1 on the boundary. */
typedef struct infl__design_topology {
    int32_t num_vertices, num_triangles, num_edges;
    int32_t *twin;          /* 3 T */
    int32_t *edge_of;       /* 3 T: edge index of each halfedge */
    int32_t *edge_vertices; /* 2 E: (a, b) with a < b */
    int32_t *edge_halfedge; /* 2 E: the (one or two) halfedges; -1 when missing */
    int32_t *vertex_halfedge; /* V: an outgoing halfedge; for boundary vertices the clockwise-most one
                                 (its twin is -1), -1 for unused vertices */
    uint8_t *vertex_on_boundary; /* V */
    int32_t num_boundary_loops;
    int32_t *loop_start;    /* num_boundary_loops + 1: offsets into loop_halfedges */
    int32_t *loop_halfedges; /* boundary halfedges in loop order (the loop runs along them) */
    int32_t num_components;
    int32_t *triangle_component; /* T */
} infl__design_topology;

/* Builds the topology; fails with INFL_ERR_INVALID_ARGUMENT naming the element when the
   mesh is not an oriented 2-manifold (with or without boundary). */
infl_status infl__design_topology_build(infl_ctx *ctx, const infl_mesh *mesh, infl__design_topology *topo);
void infl__design_topology_free(infl_ctx *ctx, infl__design_topology *topo);
/* values of the one-component vertex attribute of this name ("fused", "boundary", "curve"
   of a sheet mesh), or NULL */
const double *infl__design_vertex_attribute(const infl_mesh *mesh, const char *name);

static inline int32_t infl__design_next(int32_t h) { return (h % 3 == 2) ? h - 2 : h + 1; }
static inline int32_t infl__design_prev(int32_t h) { return (h % 3 == 0) ? h + 2 : h - 1; }
static inline int32_t infl__design_tail(const int32_t *tri, int32_t h) { return tri[h]; }
static inline int32_t infl__design_head(const int32_t *tri, int32_t h) { return tri[infl__design_next(h)]; }

/* Orthonormal tangent basis of triangle t: b0 along edge 01, b1 = n x b0 (n the
   right-hand normal). Local 2D corner coordinates p2d (3 x 2) and the gradients of
   the barycentric functions in that basis, grad (2 x 3 row-major: grad[0..2] the
   x-components, grad[3..5] the y-components). Returns the area (0 if degenerate). */
double infl__design_triangle_frame(const double *vertices, const int32_t *tri, int32_t t,
                                   double basis[6], double grad[6]);

/* Jacobian (2x2 row-major) of the flat map uv restricted to triangle t, in the
   triangle's tangent basis: J = [grad u ; grad v]. */
void infl__design_triangle_jacobian(const double *uv, const int32_t *tri, int32_t t,
                                    const double grad[6], double jac[4]);

/* Cholesky helper: factor a symmetric lower-stored matrix (analyze + factor). */
infl_status infl__design_factor(infl_ctx *ctx, const infl_sparse *a, double shift, infl_cholesky **out);

/* Signed SVD J = U diag(s) V^T, U and V rotations, s[0] >= |s[1]|, s[1] < 0 iff det J < 0,
   trigonometry-free (flatten_local_global.c). */
void infl__design_svd2_rot(const double j[4], double u[4], double s[2], double v[4]);

/* The repair energy (flatten_repair.c): sum_t A_t [dist^2(sigma_t, H) + w b(det J_t / (c det_t))],
   b(y) = ln^2(y)/2 for y < 1; gradient into g (2 num_g entries, zeroed first). */
double infl__design_fit_barrier_energy(const infl_mesh *mesh, const double *area, const double *grad,
                                       const double *target_det, const infl_stretch_hull *hull,
                                       double barrier_weight, double barrier_fraction, const double *x,
                                       double *g, int32_t num_g);

/* Hull projection (flatten_local_global.c): closest point of a convex polygon. */
void infl__design_hull_project(const double *points, int32_t n, const double p[2], double out[2]);


/* ---- discrete connection on a triangle mesh (connection.c), after Knöppel et al.
   2013/2015: every outgoing direction at a vertex has an angular coordinate (cumulative
   corner angles, rescaled to sum 2 pi at interior vertices); a tangent angle phi at the
   tail of halfedge h is phi + rho[h] at its head. */
typedef struct infl__design_connection {
    infl__design_topology topo;
    int32_t num_vertices, num_triangles;
    double *angle_tail;    /* 3T: angle of direction tail->head at the tail */
    double *angle_head;    /* 3T: angle of direction head->tail at the head */
    double *rho;           /* 3T: transport angle along the halfedge */
    double *cot;           /* 3T: cotangent of the corner opposite the halfedge */
    double *length;        /* 3T: edge length */
    double *vertex_area;   /* V: barycentric area */
    double *vertex_normal; /* 3V */
    double *angle_sum;     /* V: sum of corner angles */
    double *holonomy;      /* T: wrap(sum rho) in (-pi, pi] */
} infl__design_connection;

infl_status infl__design_connection_build(infl_ctx *ctx, const infl_mesh *mesh, infl__design_connection *c);
void infl__design_connection_free(infl_ctx *ctx, infl__design_connection *c);
double infl__design_wrap_pi(double a); /* to (-pi, pi] */
/* Angular coordinate at vertex v of the tangent line through 3D vector x (mod pi).
   Returns 0 (writes nothing) when x has no tangential part. */
int infl__design_line_angle_at_vertex(const infl__design_connection *c, const infl_mesh *mesh, int32_t v,
                                      const double x[3], double *angle);
/* Per-vertex line angles (mod pi, angular coordinates) from a field of the given
   infl_field_kind, plus `rotate`. */
infl_status infl__design_field_to_vertex_angles(infl_ctx *ctx, const infl__design_connection *c,
                                                const infl_mesh *mesh, int kind, const double *field,
                                                double rotate, double *angles);
/* 2 x line-field index of triangle t for per-vertex line angles (0, +-1, ...). */
int32_t infl__design_line_field_branch(const infl__design_connection *c, const int32_t *tri, int32_t t,
                                       const double *angles);

/* Smallest eigenpair of A x = mu B x (A symmetric lower-stored, PSD after the shift
   already added to its diagonal; B diagonal > 0) by inverse iteration on one Cholesky
   factor; stops when ||A x - mu B x||_{B^-1} <= tol * max_i(A_ii / B_i). */
typedef struct infl__design_eigen_result {
    double eigenvalue, residual;
    int iterations, converged;
} infl__design_eigen_result;
infl_status infl__design_smallest_eigen(infl_ctx *ctx, const infl_sparse *a, const double *b, int max_iter,
                                        double tol, uint64_t seed, double *x, infl__design_eigen_result *res);


/* ---- full-scale shape optimization (shape_opt.c) */
typedef struct infl__sopt infl__sopt;
typedef struct infl__sopt_params {
    double young_mpa, thickness_mm, pressure_kpa;
    double fit_weight;        /* target springs of the equilibrium, N/mm^3 */
    double design_scale;      /* mm per unit design variable */
    double mu_collapse, mu_smooth; /* weights of the collapse barrier and the smoothness, mm^2 */
    int newton_max_iter;
    double newton_tolerance;
} infl__sopt_params;
/* rest: the sheet mesh (fused marks); start_top/bottom: an equilibrium of it (3 per
   vertex); targets: per vertex the target point of each fused vertex (3 per vertex). */
infl_status infl__sopt_create(infl_ctx *ctx, const infl_mesh *rest, const infl__sopt_params *p, const double *start_top,
                              const double *start_bottom, const double *targets, infl__sopt **out);
void infl__sopt_free(infl__sopt *o);
int32_t infl__sopt_num_variables(const infl__sopt *o);
void infl__sopt_initial(const infl__sopt *o, double *z);
/* objective at scaled design variables z; grad may be NULL; INFINITY when the design
   collapses or its equilibrium fails */
double infl__sopt_evaluate(infl__sopt *o, const double *z, double *grad);
infl_status infl__sopt_best(infl__sopt *o, const double *z, double *rest_xy, double *top, double *bottom);
void infl__sopt_stats(const infl__sopt *o, int *evaluations, int *equilibrium_failures, int *newton_iterations);
/* fit points of the shape optimization (fit_targets.c) */
typedef struct infl__fit_targets {
    const infl_mesh_bvh *bvh;    /* the target's */
    double *rim;                 /* the target's boundary edges, 6 doubles each */
    int32_t num_rim;
} infl__fit_targets;
infl_status infl__fit_targets_init(infl_ctx *ctx, const infl_mesh *target, const infl_mesh_bvh *bvh, infl__fit_targets *f);
void infl__fit_targets_free(infl_ctx *ctx, infl__fit_targets *f);
void infl__fit_targets_point(const infl__fit_targets *f, int on_outline, const double q[3], double out[3]);
/* the curves moved with the rest deformation old_sheet -> new_xy (2 per vertex), with the
   old mesh's fused vertices that split their segments (within tol) inserted; cell: grid
   size for the search, about the mesh edge length (curve_follow.c) */
infl_status infl__curves_follow(infl_ctx *ctx, const infl_mesh *old_sheet, const double *fused, const double *new_xy,
                                double cell, double tol, infl_curve_set *curves);
/* rigid alignment to the target (flow_fit.c): Kabsch fit p -> q; x -> R x + t; the fit to
   seeds refined by `rounds` closest-point steps; fused vertices' mean / max distance to the
   target over the diagonal; the mean shift of fused vertices between two states */
void infl__flow_rigid_fit(int32_t n, const double *p, const double *q, double r[9], double t[3]);
void infl__flow_apply(const double r[9], const double t[3], int32_t n, const double *in, double *out);
infl_status infl__flow_align(infl_ctx *ctx, const infl_mesh_bvh *target_bvh, int32_t n, const double *p, const double *q,
                             int rounds, double r[9], double t[3]);
void infl__flow_error(const infl_mesh_bvh *target_bvh, int32_t nv, const double *fused, const double *top, double diagonal,
                      double *mean_rel, double *max_rel);
int32_t infl__flow_gather_fused(int32_t nv, const double *fused, const double *pos, double *out);
double infl__flow_shift(int32_t nv, const double *fused, const double *held, const double *pos);
/* the flow's equilibrium options (flow_shape_opt.c): opts->sim with the design's material and
   pressure, this start, springs of this weight toward targets (0: free), max_iter > 0
   replacing opts->sim's */
void infl__flow_sim_opts(const infl_design_opts *opts, const infl_design_result *out, const double *start_top,
                         const double *start_bottom, double weight, const double *targets, int max_iter,
                         infl_sim_opts *so);
/* stage (vi) of infl_design (flow_remesh_check.c) */
infl_status infl__flow_remesh_check(infl_ctx *ctx, const infl_mesh_bvh *target_bvh, const infl_design_opts *opts,
                                    infl_design_result *out);
/* stage (iv) of infl_design (flow_shape_opt.c) */
infl_status infl__flow_shape_optimize(infl_ctx *ctx, const infl_mesh *target, const infl_mesh_bvh *target_bvh,
                                      const infl_design_opts *opts, double fit_weight, const double *fused,
                                      infl_design_result *out);

#endif
