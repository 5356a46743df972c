/* homog — public part: periodic homogenization of one unit cell given its mesh.
   Included by inflatable.h; do not include directly. (doc/homogenization.md)

   A cell is a rectangle of the plane meshed with triangles; the mesh is periodic
   (the node layouts of opposite sides match) and carries fused flags (vertices
   where the top and bottom sheets are welded; hole rims are fused). The cell is
   inflated as one period of an infinite tiling (paper §5): the equilibrium gives
   the macroscopic contraction S = [s1 s3; s3 s2]; the stiffness analysis (§6)
   gives the stretching tensor C^s (eq. 7) and the bending coefficients q (eq. 8). */

/* A periodic cell mesh (input; mm). */
typedef struct infl_cell_mesh {
    int32_t num_vertices, num_triangles;
    double *rest_positions;   /* xy, 2 per vertex, mm */
    int32_t *triangles;       /* 3 per triangle, counter-clockwise */
    uint8_t *fused;           /* per vertex: 1 = top and bottom welded here (may be NULL: none) */
    double rect[4];           /* the cell: xmin, ymin, xmax, ymax (mm); its sides are the period */
} infl_cell_mesh;
/* The mesh covers the rectangle (boundary vertices of opposite sides matching) or any other
   fundamental domain of the lattice spanned by the rectangle's sides that reaches past it by
   less than a period (e.g. zigzag sides along the edges of a triangular grid, as an exactly
   three-fold symmetric mesh needs); then its boundary vertices are matched by the lattice
   translations. */
void infl_cell_mesh_free(infl_ctx *ctx, infl_cell_mesh *mesh);

typedef struct infl_homog_opts {
    double cell_size_mm;      /* h, the pattern's design square (half the 2h x 2h cell); default 5 */
    double pressure_kpa;      /* p; default 300 kPa (the reference: p = 0.3 MPa at h = 5 mm, E = 300, t = 0.075) */
    double pi;                /* > 0: the dimensionless pressure p h / (E t), overrides pressure_kpa; default 0 */
    double young_mpa;         /* E; default 300 */
    double thickness_mm;      /* t; default 0.075 */
    double resolution;        /* target mesh edge length as a fraction of h (pattern meshing); default 1/25 */
    double grad_tol;          /* Newton: stop when |grad| of the nondimensional energy <= grad_tol; default 1e-10 */
    int32_t max_newton_iterations; /* per stage; default 200 */
    int32_t compute_stiffness;     /* 1 (default): C^s, q and the restart test of §6.3; 0: equilibrium only */
    int32_t allow_bending;         /* 1 (default): a negative k_b restarts along that direction (§6.3) */
    int32_t wall_tension_field;    /* 1 (default, as the reference code): the tension-field relaxation also
                                      applies in fused regions; 0: fused regions (strips) resist compression */
    int32_t stable_equilibrium;    /* 1 (default): a planar equilibrium whose u block has a negative eigenvalue
                                      (a saddle; below -1e-7 mean|diag|) is left along that mode to a stable
                                      planar equilibrium before the stiffness analysis, and a shifted stiffness
                                      (mechanisms, saddles kept) shifts modulo rigid translations (gauge invariant);
                                      0: the behaviour before both (saddles kept, shift on the pinned unknowns) */
} infl_homog_opts;
void infl_homog_opts_defaults(infl_homog_opts *opts);

/* Units of the result: s dimensionless; Cs in N/mm (energy per unit inflated area
   per unit strain^2; Voigt order xx, yy, xy with engineering shear, i.e. the s3
   derivatives are halved as in the reference code); q, kb in N*mm (energy per
   unit inflated area per unit curvature^2, curvature in 1/mm), k_b(a) =
   sum_i q[i] cos(a)^(4-i) sin(a)^i with a the principal curvature direction;
   ks in N/mm. */
typedef struct infl_homog_result {
    double s[2];              /* s1, s2 */
    double s3;
    double Cs[9];             /* 3x3 row-major, Voigt (xx, yy, xy) */
    double q[5];              /* q0..q4 of paper eq. (8) */
    double kb_min, kb_max;    /* over 1000 directions in [0, pi) */
    double ks_min, ks_max;    /* directional Young's modulus 1/(d d : C^-1 : d d) over 1000 directions */
    double volume;            /* enclosed volume of the cell, mm^3 */
    double energy;            /* equilibrium total potential (membrane - pressure work) per unit rest cell area, N/mm */
    double pi;                /* p h / (E t) */
    int32_t planar;           /* 1: planar equilibrium (stiffness valid); 0: the cell buckled (kappa != 0) */
    int32_t restarted;        /* 1: a negative k_b restarted the solve (§6.3) */
    int32_t newton_iterations;/* all stages */
    double seconds;
    /* added fields */
    double kappa, alpha;      /* bending state of the equilibrium (1/mm, rad); 0 when planar */
    double volume_per_area;   /* volume / rest cell area, mm */
    double pressure_kpa;      /* the pressure used */
    int32_t num_vertices;     /* vertices of the cell mesh (per sheet) */
    double cell_rect[4];      /* the homogenized cell, mm */
    int32_t shifted;          /* 1: the u block at the equilibrium was not positive definite (a
                                 (near-)mechanism, or a saddle kept); the stiffness used the smallest positive shift
                                 (applied modulo rigid translations) */
    int32_t escaped;          /* number of escapes from unstable planar equilibria (stable_equilibrium) */
    double min_eigenvalue;    /* the lowest eigenvalue of the u block at the first planar equilibrium, relative
                                 to its mean |diagonal| (0 when positive definite; computed with compute_stiffness and
                                 stable_equilibrium) */
} infl_homog_result;

/* Homogenize one periodic cell mesh. opts NULL: defaults. Reentrant (one context
   per thread). On failure *result is zeroed. */
infl_status infl_homogenize_mesh(infl_ctx *ctx, const infl_cell_mesh *mesh, const infl_homog_opts *opts,
                                 infl_homog_result *result);
/* k_b(alpha) from the coefficients q (paper eq. 8). */
double infl_homog_bending_stiffness(const double q[5], double alpha);
/* k_s(d) = 1 / (d d : C^-1 : d d), d = (cos beta, sin beta), C Voigt with engineering shear. */
double infl_homog_stretching_stiffness(const double Cs[9], double beta);
