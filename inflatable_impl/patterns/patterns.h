/* patterns — internal interface other modules may use. */
#ifndef INFL_PATTERNS_H
#define INFL_PATTERNS_H
#include "../core/core.h"
#include "../geom/geom.h"
#include "../homog/homog.h"

/* curve set under construction */
typedef struct infl__pat_curves {
    infl_ctx *ctx;
    infl_curve_set *set;
    size_t cap;
    int failed;
} infl__pat_curves;
/* append a curve (copies the points); returns 0 on no memory */
int infl__pat_add(infl__pat_curves *b, int kind, int closed, int32_t n, const double *xy);
/* append the part of segment p-q inside the rectangle r = (x0,y0,x1,y1) */
int infl__pat_add_clipped_segment(infl__pat_curves *b, const double *p, const double *q, const double *r);
/* Voronoi family: the shrunk edges of the periodic Voronoi diagram of 5 points
   (seeded) in the cell [-h/2,h/2]^2, clipped to the cell (wrapped pieces included). */
int infl__pat_voronoi(infl__pat_curves *b, uint64_t seed, double h);
#endif
