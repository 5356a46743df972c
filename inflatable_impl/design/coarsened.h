/* design — coarsened design optimization (paper §8.1, eq. 9–13): internal interface. */
#ifndef INFL_COARSENED_H
#define INFL_COARSENED_H
#include "../core/core.h"

/* Quantities of a flattening Jacobian and their derivatives wrt J (row-major). */
typedef struct infl__coarse_jterms {
    double sigma[2];   /* singular values, sigma1 >= |sigma2| (sigma2 < 0: flipped) */
    double frame[2];   /* (cos 2phi, sin 2phi): U e0 = pattern axis 1 in the sheet */
    double rot[2];     /* (cos 2theta, sin 2theta): V e0 = pattern axis 1 on the surface */
    double d[6][4];    /* d(sigma1, sigma2, frame0, frame1, rot0, rot1) / dJ */
    int isotropic;     /* sigma1 == sigma2: frame and rot undefined (derivatives 0) */
} infl__coarse_jterms;
void infl__coarse_jacobian_terms(const double j[4], infl__coarse_jterms *t);

/* g_i of the bending integral (eq. 11) for the shape operator S (2x2 row-major, same
   basis as J) seen from the pattern frame rotated by rot; dg_drot may be NULL. */
void infl__coarse_bend_basis(const double shape[4], const double rot[2], double g[5], double dg_drot[5][2]);

/* The coarsened objective E_flat = E_fit + w_b E_bend + E_reg (eq. 9–12) over
   x = [uv (2V, only when optimize_uv) | p (np per triangle)]. */
typedef struct infl__coarse_problem {
    const infl_mesh *target;
    int32_t nv, nt, np;
    const double *area;          /* T, 3D areas */
    const double *grad_basis;    /* 6 T */
    const double *shape;         /* 4 T, shape operator in the triangle basis */
    double total_area;
    const infl_material_model *model;
    double param_scale[3];       /* 1 / (upper - lower) of the usable box */
    uint8_t *scratch_swap;       /* T: 1 where 1/s1 < 1/s2 (the cell is turned by 90 degrees) */
    double bend_scale;           /* 1 / (q_ref kappa_ref^2): E_bend dimensionless */
    int32_t num_dual_edges;
    const int32_t *dual_edges;   /* 2 per edge: adjacent triangles */
    const double *dual_weight;   /* IDT cotangent weights, or |shared edge| / |barycentre distance| */
    double w_bend, w_phi, w_s;
    int optimize_uv;
    const double *fixed_uv;      /* 2V, used when !optimize_uv */
    infl__coarse_jterms *scratch_terms; /* T */
    double *scratch_dframe;      /* 2 T */
    /* last evaluation's parts */
    double last_fit, last_bend, last_reg;
    /* the orientation term uses m c with m = mu^2 / (mu^2 + frame_eps^2), mu = (sigma1 - sigma2)/2:
       smooth where J becomes isotropic (c undefined, dc/dJ ~ 1/mu); 0 = plain c */
    double frame_eps;
} infl__coarse_problem;
double infl__coarse_objective(void *user, const double *x, double *grad);
/* Pairs of triangles sharing an edge, weighted |edge| / |barycentre distance|. */
infl_status infl__coarse_dual_edges(infl_ctx *ctx, const infl_mesh *m, int32_t **edges, double **weights,
                                    int32_t *count);
/* E_reg stencil on the intrinsic Delaunay triangulation of the barycentric dual mesh
   (Panetta et al. 2021): positive cotangent weights over pairs of dual vertices
   (triangles; the pairs need not share an edge). Same output convention. */
infl_status infl__coarse_dual_edges_idt(infl_ctx *ctx, const infl_mesh *m, int32_t **edges, double **weights,
                                        int32_t *count);
#endif
