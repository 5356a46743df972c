/* patterns — the Voronoi family (paper §7): the periodic Voronoi diagram of 5
   random points in the cell, each edge shrunk to 1/3 of its length about its
   midpoint so that the channels connect. Cells are built by clipping the
   square [p - h/2, p + h/2]^2 (the cell of p among its own images) by the
   bisectors with the 9 images of every other point (Sutherland-Hodgman with
   edge labels, so each Voronoi edge is kept once). */
#include "patterns.h"
#include <math.h>
#include <string.h>

#define INFL__VOR_N 5
#define INFL__VOR_MAXV 64

typedef struct infl__vor_poly {
    int n;
    double xy[2 * INFL__VOR_MAXV];
    int label[INFL__VOR_MAXV]; /* edge k (vertex k -> k+1): site * 9 + image offset index */
} infl__vor_poly;

/* keep the half-plane closer to p than to q; label of the new edge */
static void infl__vor_clip(infl__vor_poly *poly, const double *p, const double *q, int label) {
    infl__vor_poly out;
    double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]), nx = q[0] - p[0], ny = q[1] - p[1];
    int k;
    out.n = 0;
    for (k = 0; k < poly->n && out.n < INFL__VOR_MAXV - 2; k++) {
        const double *c = poly->xy + 2 * k, *d = poly->xy + 2 * ((k + 1) % poly->n);
        double fc = (c[0] - mx) * nx + (c[1] - my) * ny, fd = (d[0] - mx) * nx + (d[1] - my) * ny;
        int inc = fc <= 0, ind = fd <= 0;
        if (inc) {
            out.xy[2 * out.n] = c[0]; out.xy[2 * out.n + 1] = c[1]; out.label[out.n++] = poly->label[k];
        }
        if (inc != ind) {
            double t = fc / (fc - fd);
            out.xy[2 * out.n] = c[0] + t * (d[0] - c[0]);
            out.xy[2 * out.n + 1] = c[1] + t * (d[1] - c[1]);
            out.label[out.n++] = inc ? label : poly->label[k];
        }
    }
    *poly = out;
}

int infl__pat_voronoi(infl__pat_curves *b, uint64_t seed, double h) {
    double pts[2 * INFL__VOR_N], rect[4] = {-0.5 * h, -0.5 * h, 0.5 * h, 0.5 * h};
    infl__rng rng;
    int i, j, o, k;
    infl__rng_seed(&rng, seed);
    for (i = 0; i < INFL__VOR_N; i++) {
        pts[2 * i] = (infl__rng_uniform(&rng) - 0.5) * h;
        pts[2 * i + 1] = (infl__rng_uniform(&rng) - 0.5) * h;
    }
    for (i = 0; i < INFL__VOR_N; i++) {
        infl__vor_poly poly;
        const double *p = pts + 2 * i;
        /* the square cell of p among its own images; its edges carry the labels of those images */
        double sq[8] = {p[0] - 0.5 * h, p[1] - 0.5 * h, p[0] + 0.5 * h, p[1] - 0.5 * h,
                        p[0] + 0.5 * h, p[1] + 0.5 * h, p[0] - 0.5 * h, p[1] + 0.5 * h};
        int sq_off[4] = {1, 5, 7, 3}; /* offsets (dx,dy) index (dy+1)*3 + (dx+1): below, right, above, left */
        poly.n = 4;
        memcpy(poly.xy, sq, sizeof sq);
        for (k = 0; k < 4; k++) poly.label[k] = i * 9 + sq_off[k];
        for (j = 0; j < INFL__VOR_N; j++) {
            if (j == i) continue;
            for (o = 0; o < 9; o++) {
                double q[2] = {pts[2 * j] + (o % 3 - 1) * h, pts[2 * j + 1] + (o / 3 - 1) * h};
                infl__vor_clip(&poly, p, q, j * 9 + o);
            }
        }
        for (k = 0; k < poly.n; k++) {
            int lab = poly.label[k], js = lab / 9, off = lab % 9;
            const double *c = poly.xy + 2 * k, *d = poly.xy + 2 * ((k + 1) % poly.n);
            double len = hypot(d[0] - c[0], d[1] - c[1]), mid[2], half[2];
            int ox, oy;
            /* each edge once: from the cell of the lower site; between images of one site, the positive offset */
            if (js < i || (js == i && off < 4)) continue;
            if (len < 1e-6 * h) continue;
            mid[0] = 0.5 * (c[0] + d[0]); mid[1] = 0.5 * (c[1] + d[1]);
            half[0] = (d[0] - c[0]) / 6.0; half[1] = (d[1] - c[1]) / 6.0; /* 1/3 of the length */
            for (ox = -1; ox <= 1; ox++)
                for (oy = -1; oy <= 1; oy++) {
                    double a[2] = {mid[0] - half[0] + ox * h, mid[1] - half[1] + oy * h};
                    double e[2] = {mid[0] + half[0] + ox * h, mid[1] + half[1] + oy * h};
                    if (!infl__pat_add_clipped_segment(b, a, e, rect)) return 0;
                }
        }
    }
    return !b->failed;
}
