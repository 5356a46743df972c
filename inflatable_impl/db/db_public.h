/* db — public part: material databases (homogenized properties of a pattern
   family sampled on a parameter grid), their file format, smooth spline models of
   the properties, and the hull of achievable reciprocal stretches (paper §7,
   "Material Property Database"). Included by inflatable.h; do not include directly. */

#define INFL_DB_MAX_PARAMS 3
#define INFL_DB_FORMAT_VERSION 1

/* Sample flags */
#define INFL_DB_PLANAR 1      /* the equilibrium is planar (usable for design) */
#define INFL_DB_RESTARTED 2   /* negative bending stiffness found; restarted along it (§6.3) */
#define INFL_DB_FAILED 4      /* the cell solve failed; values are meaningless */
#define INFL_DB_MISSING 8     /* not computed (a shard holds only some samples) */

/* The nine orthotropic coefficients of a mirror-symmetric cell (paper §7) plus
   solver statistics. Stiffnesses per unit inflated area (MPa·mm = N/mm for
   stretching, N·mm for bending). */
typedef struct infl_db_sample {
    double s[2];          /* principal stretches s1 (x), s2 (y) */
    double cs[4];         /* C^s moduli C11, C22, C12, C33 (Voigt xx, yy, xy) */
    double q[3];          /* bending coefficients q0, q2, q4 (q1 = q3 = 0 by symmetry) */
    int32_t flags;        /* INFL_DB_* */
    int32_t newton_iterations;
    double seconds;
} infl_db_sample;

/* Number of model coefficients: s1, s2, C11, C22, C12, C33, q0, q2, q4 */
#define INFL_DB_NUM_COEFFS 9

typedef struct infl_database {
    char family[32];
    int32_t num_params;                         /* 1..3 */
    char param_names[INFL_DB_MAX_PARAMS][16];
    double lower[INFL_DB_MAX_PARAMS], upper[INFL_DB_MAX_PARAMS];
    int32_t counts[INFL_DB_MAX_PARAMS];         /* grid points per parameter (>= 1) */
    double young_mpa, thickness_mm, cell_size_mm, pressure_kpa;
    double pi;                                  /* dimensionless pressure p·h/(E·t) */
    int32_t shard_index, shard_count;           /* 0/1 for a complete database */
    int64_t num_samples;                        /* product of counts */
    infl_db_sample *samples;                    /* index i0 + n0*(i1 + n1*i2) */
} infl_database;

/* Parameter value of grid index i along parameter k. */
double infl_database_param_value(const infl_database *db, int k, int32_t i);

/* File format: see README / doc/database.md ("inflatable-database 1", text). */
infl_status infl_database_read(infl_ctx *ctx, const char *path, infl_database *out);
infl_status infl_database_read_memory(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                      infl_database *out);
infl_status infl_database_write(infl_ctx *ctx, const char *path, const infl_database *db);
void infl_database_free(infl_ctx *ctx, infl_database *db);
/* Join shards (or partial files) of one sampling run; headers must agree. The
   result holds every sample present in any part (INFL_DB_MISSING where none has it). */
infl_status infl_database_merge(infl_ctx *ctx, const infl_database *parts, int count, infl_database *out);

/* Pressure (kPa) that reproduces the database's Π at cell size cell_mm with the
   given material (young_mpa, thickness_mm): p = Π·E·t/L. */
double infl_database_pressure_for_cell_size(const infl_database *db, double cell_mm, double young_mpa,
                                            double thickness_mm);
/* INFL_OK if p·L/(E·t) matches the database's Π within rel_tol; otherwise
   INFL_ERR_INVALID_ARGUMENT with a message giving the pressure that would match. */
infl_status infl_database_check_scaling(infl_ctx *ctx, const infl_database *db, double cell_mm,
                                        double pressure_kpa, double young_mpa, double thickness_mm,
                                        double rel_tol);

/* The paper's Fig. 9 panels (reciprocal stretches with hull; min/max bending;
   min/max stretching stiffness) as a PNG. */
infl_status infl_database_plot(infl_ctx *ctx, const infl_database *db, const char *png_path);

/* ---- sampling */
typedef struct infl_db_sample_opts {
    int32_t counts[INFL_DB_MAX_PARAMS];   /* grid points per parameter (0: family default) */
    double lower[INFL_DB_MAX_PARAMS];     /* parameter bounds (NaN: the family's bounds) */
    double upper[INFL_DB_MAX_PARAMS];
    int32_t shard_index, shard_count;     /* compute samples k with k % count == index */
    int num_threads;                      /* 0: the context's */
    double cell_size_mm, pressure_kpa, young_mpa, thickness_mm;
    int resolution;                       /* mesh edges per cell side (0: homogenization default) */
} infl_db_sample_opts;
void infl_db_sample_defaults(infl_db_sample_opts *opts);
/* Homogenize every grid sample of a pattern family (progress "database",
   cancellable). Needs the homogenization stage. */
infl_status infl_database_sample(infl_ctx *ctx, const char *family, const infl_db_sample_opts *opts,
                                 infl_database *out);

/* Built-in databases compiled into the library (NULL if none for that family). */
const infl_database *infl_database_builtin(const char *family);

/* ---- smooth property model: tensor-product cubic splines (not-a-knot) */
typedef struct infl_material_model infl_material_model; /* opaque */
/* Fit splines to the usable (planar, not failed) samples. Failed or non-planar
   samples shrink the usable parameter box to the largest sub-grid without them;
   the box is reported by infl_material_model_bounds. */
infl_status infl_material_model_create(infl_ctx *ctx, const infl_database *db, infl_material_model **out);
void infl_material_model_free(infl_ctx *ctx, infl_material_model *model);
int infl_material_model_num_params(const infl_material_model *model);
/* Usable box (inside the sampled one). */
void infl_material_model_bounds(const infl_material_model *model, double *lower, double *upper);
/* Evaluate the 9 coefficients at p (s1, s2, C11, C22, C12, C33, q0, q2, q4) into
   values[9]; grad (may be NULL) gets d values[c] / d p[k] at grad[c*np + k];
   hess (may be NULL) gets d² values[c] / dp[k] dp[l] at hess[(c*np + k)*np + l]. */
void infl_material_model_eval(const infl_material_model *model, const double *p, double *values,
                              double *grad, double *hess);
/* Convex hull of the usable samples' reciprocal stretches (1/s1, 1/s2) and, when
   the model was built with swapped orientations allowed (always: a cell can be
   turned by 90°), of (1/s2, 1/s1). Counter-clockwise vertices, xy pairs. */
int32_t infl_material_model_hull(const infl_material_model *model, const double **xy);

/* Planar convex hull (Andrew's monotone chain) of n points; writes the hull
   counter-clockwise into hull_xy (capacity 2n doubles) and returns its size
   (-1: out of memory). Collinear boundary points are dropped. */
int32_t infl_convex_hull_2d(infl_ctx *ctx, const double *xy, int32_t n, double *hull_xy);
/* Closest point of a convex polygon (counter-clockwise, m vertices) to (x, y);
   returns 1 when (x, y) was inside (then the point itself). */
int infl_convex_polygon_project(const double *poly_xy, int32_t m, double x, double y, double *px, double *py);
