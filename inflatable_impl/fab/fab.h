/* fab — internal interface other modules may use (and the module's own parts). */
#ifndef INFL_FAB_H
#define INFL_FAB_H
#include "../core/core.h"
#include "../geom/geom.h"

/* A working polyline: closed ones do not repeat their first point. */
typedef struct infl__fab_path {
    int32_t kind, source, closed, n;
    double *xy;
} infl__fab_path;

typedef struct infl__fab_paths {
    int32_t n;
    size_t cap;
    infl__fab_path *p;
} infl__fab_paths;

/* locations (xy pairs) reported by a preparation step */
typedef struct infl__fab_points {
    int32_t n;
    size_t cap;
    double *xy;
} infl__fab_points;

/* fab_geom.c: polylines. Lengths use sqrt (correctly rounded), not hypot, so
   results are identical on every platform. */
double infl__fab_hypot(double dx, double dy);
double infl__fab_length(const double *xy, int32_t n, int closed);
void infl__fab_paths_free(infl_ctx *ctx, infl__fab_paths *ps);
infl_status infl__fab_paths_push(infl_ctx *ctx, infl__fab_paths *ps, int32_t kind, int32_t source, int32_t closed,
                                 const double *xy, int32_t n);
infl_status infl__fab_points_push(infl_ctx *ctx, infl__fab_points *pts, double x, double y);
/* Sub-polyline between arclengths s0 < s1 (closed: s may run past the length and wrap). */
infl_status infl__fab_extract(infl_ctx *ctx, const double *xy, int32_t n, int closed, double s0, double s1,
                              double **out, int32_t *out_n);
/* Point at arclength s. */
void infl__fab_point_at(const double *xy, int32_t n, int closed, double s, double *p);
/* Distance from p to segment ab and the projection parameter t (unclamped). */
double infl__fab_seg_dist(const double *p, const double *a, const double *b, double *t);

/* fab_prepare.c */
infl_status infl__fab_load(infl_ctx *ctx, const infl_curve_set *curves, const infl_toolpath_opts *o, infl__fab_paths *out);
infl_status infl__fab_inlet_gap(infl_ctx *ctx, infl__fab_paths *ps, const infl_toolpath_opts *o, int32_t *count);
infl_status infl__fab_prune(infl_ctx *ctx, infl__fab_paths *ps, double min_length, infl__fab_points *where);
infl_status infl__fab_merge(infl_ctx *ctx, infl__fab_paths *ps, double distance, infl__fab_points *where);
infl_status infl__fab_teardrops(infl_ctx *ctx, infl__fab_paths *ps, double size, double weld_width, int32_t *count);

/* fab_grid.c: uniform grid of short segments for proximity queries */
typedef struct infl__fab_grid {
    infl_ctx *ctx;
    double x0, y0, cell;
    int32_t nx, ny;
    int32_t *head;        /* per cell: first entry or -1 */
    int32_t *next;        /* per entry */
    double *seg;          /* per entry: x0 y0 x1 y1 */
    int32_t *owner;       /* per entry: path index */
    size_t count, cap;
} infl__fab_grid;
infl_status infl__fab_grid_init(infl__fab_grid *g, infl_ctx *ctx, const double *bbox, double cell);
infl_status infl__fab_grid_add_path(infl__fab_grid *g, const double *xy, int32_t n, int closed, int32_t owner);
void infl__fab_grid_free(infl__fab_grid *g);
/* Visit every entry whose cell is within r of p: fn returns non-zero to stop (then 1 is returned). */
int infl__fab_grid_near(const infl__fab_grid *g, const double *p, double r,
                        int (*fn)(void *user, const double *seg, int32_t owner), void *user);

/* fab_place.c: rotation (deg) and offset putting the paths inside the bed; transforms ps. */
infl_status infl__fab_place(infl_ctx *ctx, infl__fab_paths *ps, const infl_toolpath_opts *o, double *rotation_deg,
                            double *offset);

/* fab_order.c: welding order. order[k] = path index, reversed[k] (open paths) and
   start[k] (closed paths: vertex where the weld starts). Travel from and back to home. */
typedef struct infl__fab_tour {
    int32_t *order, *reversed, *start;
    double travel, nn_travel;
} infl__fab_tour;
infl_status infl__fab_order(infl_ctx *ctx, const infl__fab_paths *ps, const double *home, int optimize,
                            infl__fab_tour *tour);
void infl__fab_tour_free(infl_ctx *ctx, infl__fab_tour *tour);
double infl__fab_tour_travel(const infl__fab_paths *ps, const double *home, const infl__fab_tour *tour);

/* fab_gcode.c */
double infl__fab_s_value(const infl_toolpath_opts *o);
#endif
