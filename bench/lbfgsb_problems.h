/* Bound-constrained test problems for the L-BFGS-B benchmark, its SciPy peer (compiled
   into a shared library by bench/lbfgsb_peer.py, so both solvers see the same objective
   code) and tests/optim. Written from the problem descriptions:
   - MINPACK-2 (Averick, Carter, Moré, Xue 1992): elastic-plastic torsion (EPT),
     journal bearing (PJB), minimal surface with Enneper boundary data (MSA), each a
     piecewise-linear finite-element discretization on nx x ny interior grid points
     (two triangles per cell);
   - extended Rosenbrock (free, and with x_even in [-2, 2], x_odd in [1.5, 3]), the chained driver1 problem of the
     L-BFGS-B 3.0 distribution, box-constrained least squares, and a QP whose solution
     (about 60% of the variables on a bound) is known by construction.
   lbp_setup(name, n) allocates and fills a problem; n is rounded for grid problems. */
#ifndef LBFGSB_PROBLEMS_H
#define LBFGSB_PROBLEMS_H
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct lbp_problem {
    int kind, n, nx, ny;
    double hx, hy, param;
    double *x0, *lower, *upper;   /* lower/upper: +-INFINITY where unbounded */
    double *aux;                  /* boundary values, QP / LS data */
    double *xstar;                /* known solution (QP), else NULL */
} lbp_problem;

enum { LBP_TORSION, LBP_BEARING, LBP_MINSURF, LBP_ROSEN, LBP_ROSEN_BOUNDED, LBP_DRIVER1, LBP_BOXLS, LBP_QP };
static const char *const lbp_names[] = {"torsion", "bearing", "minsurf", "rosen_ext", "rosen_ext_bounded",
                                        "driver1", "boxls", "qp"};

static double lbp_hash01(uint64_t i) { /* deterministic uniform [0, 1) */
    uint64_t z = i * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Enneper's surface: the height over (x, y), from u + u v^2 - u^3/3 = x, -v - u^2 v + v^3/3 = y. */
static double lbp_enneper(double x, double y) {
    double u = x, v = -y;
    int it;
    for (it = 0; it < 50; it++) {
        double f1 = u + u * v * v - u * u * u / 3.0 - x, f2 = -v - u * u * v + v * v * v / 3.0 - y;
        double a = 1.0 + v * v - u * u, b = 2.0 * u * v, c = -2.0 * u * v, d = -1.0 - u * u + v * v;
        double det = a * d - b * c, du = (f1 * d - b * f2) / det, dv = (a * f2 - c * f1) / det;
        u -= du;
        v -= dv;
        if (fabs(du) + fabs(dv) < 1e-15) break;
    }
    return u * u - v * v;
}

/* value of grid point (i, j), i in [0, nx+1], j in [0, ny+1]; boundary from aux */
static double lbp_grid(const lbp_problem *p, const double *x, int i, int j) {
    if (i >= 1 && i <= p->nx && j >= 1 && j <= p->ny) return x[(j - 1) * p->nx + (i - 1)];
    if (!p->aux) return 0.0;
    return p->aux[j * (p->nx + 2) + i];
}
static void lbp_grid_add(const lbp_problem *p, double *g, int i, int j, double v) {
    if (i >= 1 && i <= p->nx && j >= 1 && j <= p->ny) g[(j - 1) * p->nx + (i - 1)] += v;
}

/* Triangle energies for the grid problems. Lower triangle of cell (i, j): vertices
   (i,j), (i+1,j), (i,j+1); upper: (i+1,j+1), (i,j+1), (i+1,j). */
static double lbp_grid_eval(const lbp_problem *p, const double *x, double *g) {
    int i, j, t, nx = p->nx, ny = p->ny;
    double hx = p->hx, hy = p->hy, area = 0.5 * hx * hy, f = 0.0;
    memset(g, 0, sizeof(double) * (size_t)p->n);
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++)
            for (t = 0; t < 2; t++) {
                int ai = t ? i + 1 : i, aj = t ? j + 1 : j;    /* right-angle vertex */
                int bi = t ? i : i + 1, bj = aj;                /* x neighbour */
                int ci = ai, cj = t ? j : j + 1;                /* y neighbour */
                double va = lbp_grid(p, x, ai, aj), vb = lbp_grid(p, x, bi, bj), vc = lbp_grid(p, x, ci, cj);
                double dx = (t ? va - vb : vb - va) / hx, dy = (t ? va - vc : vc - va) / hy;
                double ga, gb, gc, s;
                if (p->kind == LBP_MINSURF) {
                    double r = sqrt(1.0 + dx * dx + dy * dy);
                    f += area * r;
                    s = area / r;  /* d f / d(dx) = s dx */
                } else {
                    double w = 1.0;
                    if (p->kind == LBP_BEARING) {
                        double e = p->param, x1 = ai * hx, x2 = bi * hx, x3 = ci * hx;
                        w = (pow(1.0 + e * cos(x1), 3) + pow(1.0 + e * cos(x2), 3) + pow(1.0 + e * cos(x3), 3)) / 3.0;
                    }
                    f += area * 0.5 * w * (dx * dx + dy * dy);
                    s = area * w;
                }
                /* gradients of dx, dy w.r.t. the vertices */
                if (t) { ga = s * (dx / hx + dy / hy); gb = -s * dx / hx; gc = -s * dy / hy; }
                else { ga = -s * (dx / hx + dy / hy); gb = s * dx / hx; gc = s * dy / hy; }
                lbp_grid_add(p, g, ai, aj, ga);
                lbp_grid_add(p, g, bi, bj, gb);
                lbp_grid_add(p, g, ci, cj, gc);
            }
    if (p->kind == LBP_TORSION || p->kind == LBP_BEARING) {
        for (j = 1; j <= ny; j++)
            for (i = 1; i <= nx; i++) {
                double wl = p->kind == LBP_TORSION ? p->param : 0.1 * sin(i * hx);  /* c = 5; eps sin(xi1) */
                int k = (j - 1) * nx + (i - 1);
                f -= hx * hy * wl * x[k];
                g[k] -= hx * hy * wl;
            }
    }
    return f;
}

/* (A x)_i = 4 x_i - x_{i-1} - x_{i+1} + 0.5 x_{(7 i + 3) mod n} (rows of a square sparse A) */
static void lbp_ls_apply(int n, const double *x, double *y, int transpose) {
    int i;
    if (!transpose) {
        for (i = 0; i < n; i++)
            y[i] = 4.0 * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n ? x[i + 1] : 0.0) +
                   0.5 * x[(int)(((int64_t)7 * i + 3) % n)];
    } else {
        for (i = 0; i < n; i++) y[i] = 4.0 * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n ? x[i + 1] : 0.0);
        for (i = 0; i < n; i++) y[(int)(((int64_t)7 * i + 3) % n)] += 0.5 * x[i];
    }
}

static double lbp_eval(void *user, const double *x, double *g) {
    lbp_problem *p = (lbp_problem *)user;
    int n = p->n, i;
    double f = 0.0;
    switch (p->kind) {
    case LBP_TORSION: case LBP_BEARING: case LBP_MINSURF:
        return lbp_grid_eval(p, x, g);
    case LBP_ROSEN: case LBP_ROSEN_BOUNDED:
        for (i = 0; i + 1 < n; i += 2) {
            double t1 = x[i + 1] - x[i] * x[i], t2 = 1.0 - x[i];
            f += 100.0 * t1 * t1 + t2 * t2;
            g[i] = -400.0 * x[i] * t1 - 2.0 * t2;
            g[i + 1] = 200.0 * t1;
        }
        if (n % 2) g[n - 1] = 0.0;
        return f;
    case LBP_DRIVER1: {
        double t1, t2;
        f = 0.25 * (x[0] - 1.0) * (x[0] - 1.0);
        for (i = 1; i < n; i++) f += (x[i] - x[i - 1] * x[i - 1]) * (x[i] - x[i - 1] * x[i - 1]);
        f *= 4.0;
        if (n == 1) { g[0] = 2.0 * (x[0] - 1.0); return f; }
        t1 = x[1] - x[0] * x[0];
        g[0] = 2.0 * (x[0] - 1.0) - 16.0 * x[0] * t1;
        for (i = 1; i < n - 1; i++) {
            t2 = t1;
            t1 = x[i + 1] - x[i] * x[i];
            g[i] = 8.0 * t2 - 16.0 * x[i] * t1;
        }
        g[n - 1] = 8.0 * t1;
        return f;
    }
    case LBP_BOXLS: {
        double *r = p->aux, *b = p->aux + n;
        lbp_ls_apply(n, x, r, 0);
        for (i = 0; i < n; i++) { r[i] -= b[i]; f += 0.5 * r[i] * r[i]; }
        lbp_ls_apply(n, r, g, 1);
        return f;
    }
    case LBP_QP: {
        const double *d = p->aux, *q = p->aux + n;
        for (i = 0; i < n; i++) {
            double qx = (2.0 + d[i]) * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n ? x[i + 1] : 0.0);
            g[i] = qx - q[i];
            f += 0.5 * x[i] * qx - q[i] * x[i];
        }
        return f;
    }
    }
    return NAN;
}

static inline void lbp_free(lbp_problem *p) {
    free(p->x0); free(p->lower); free(p->upper); free(p->aux); free(p->xstar);
    memset(p, 0, sizeof *p);
}

/* Returns 0 on success, -1 for an unknown name. */
static int lbp_setup(lbp_problem *p, const char *name, int n_request) {
    int kind, n, i, j;
    memset(p, 0, sizeof *p);
    for (kind = 0; kind < (int)(sizeof lbp_names / sizeof lbp_names[0]); kind++)
        if (!strcmp(name, lbp_names[kind])) break;
    if (kind == (int)(sizeof lbp_names / sizeof lbp_names[0])) return -1;
    p->kind = kind;
    if (kind <= LBP_MINSURF) {
        p->nx = p->ny = (int)floor(sqrt((double)n_request) + 0.5);
        if (p->nx < 2) p->nx = p->ny = 2;
        n = p->nx * p->ny;
    } else {
        n = n_request < 1 ? 1 : n_request;
        if ((kind == LBP_ROSEN || kind == LBP_ROSEN_BOUNDED) && n % 2) n++;
    }
    p->n = n;
    p->x0 = (double *)malloc(sizeof(double) * (size_t)n);
    p->lower = (double *)malloc(sizeof(double) * (size_t)n);
    p->upper = (double *)malloc(sizeof(double) * (size_t)n);
    for (i = 0; i < n; i++) { p->lower[i] = -INFINITY; p->upper[i] = INFINITY; }
    switch (kind) {
    case LBP_TORSION:
        p->hx = 1.0 / (p->nx + 1);
        p->hy = 1.0 / (p->ny + 1);
        p->param = 5.0;
        for (j = 1; j <= p->ny; j++)
            for (i = 1; i <= p->nx; i++) {
                int k = (j - 1) * p->nx + (i - 1);
                double dxb = fmin(i, p->nx + 1 - i) * p->hx, dyb = fmin(j, p->ny + 1 - j) * p->hy;
                double dist = fmin(dxb, dyb);
                p->lower[k] = -dist;
                p->upper[k] = dist;
                p->x0[k] = dist;
            }
        break;
    case LBP_BEARING:
        p->hx = 2.0 * 3.14159265358979323846 / (p->nx + 1);
        p->hy = 20.0 / (p->ny + 1);   /* b = 10 */
        p->param = 0.1;               /* eccentricity */
        for (j = 1; j <= p->ny; j++)
            for (i = 1; i <= p->nx; i++) {
                int k = (j - 1) * p->nx + (i - 1);
                p->lower[k] = 0.0;
                p->x0[k] = fmax(sin(i * p->hx), 0.0);
            }
        break;
    case LBP_MINSURF: {
        int w = p->nx + 2;
        p->hx = 1.0 / (p->nx + 1);
        p->hy = 1.0 / (p->ny + 1);
        p->aux = (double *)calloc((size_t)w * (size_t)(p->ny + 2), sizeof(double));
        for (j = 0; j <= p->ny + 1; j++)
            for (i = 0; i <= p->nx + 1; i++)
                if (i == 0 || j == 0 || i == p->nx + 1 || j == p->ny + 1)
                    p->aux[j * w + i] = lbp_enneper(-0.5 + i * p->hx, -0.5 + j * p->hy);
        for (j = 1; j <= p->ny; j++)
            for (i = 1; i <= p->nx; i++) {
                /* start: mean of the linear interpolants between opposite sides */
                double tx = (double)i / (p->nx + 1), ty = (double)j / (p->ny + 1);
                double vx = (1 - tx) * p->aux[j * w] + tx * p->aux[j * w + p->nx + 1];
                double vy = (1 - ty) * p->aux[i] + ty * p->aux[(p->ny + 1) * w + i];
                p->x0[(j - 1) * p->nx + (i - 1)] = 0.5 * (vx + vy);
            }
        break;
    }
    case LBP_ROSEN: case LBP_ROSEN_BOUNDED:
        for (i = 0; i < n; i++) {
            p->x0[i] = i % 2 ? 1.0 : -1.2;
            if (kind == LBP_ROSEN_BOUNDED) {   /* x_odd in [1.5, 3] is active at the solution */
                p->lower[i] = i % 2 ? 1.5 : -2.0;
                p->upper[i] = i % 2 ? 3.0 : 2.0;
            }
        }
        break;
    case LBP_DRIVER1:
        for (i = 0; i < n; i++) {
            p->x0[i] = 3.0;
            p->lower[i] = i % 2 == 0 ? 1.0 : -100.0;
            p->upper[i] = 100.0;
        }
        break;
    case LBP_BOXLS: {
        double *xs = (double *)calloc((size_t)n, sizeof(double));
        p->aux = (double *)malloc(sizeof(double) * 2 * (size_t)n);
        /* b = A x_ref + noise with x_ref partly outside [0, 1]: about half the bounds active */
        for (i = 0; i < n; i++) xs[i] = 2.0 * lbp_hash01((uint64_t)i) - 0.5;
        lbp_ls_apply(n, xs, p->aux + n, 0);
        for (i = 0; i < n; i++) {
            p->aux[n + i] += 0.1 * (lbp_hash01((uint64_t)i + 7777777) - 0.5);
            p->lower[i] = 0.0;
            p->upper[i] = 1.0;
            p->x0[i] = 0.5;
        }
        free(xs);
        break;
    }
    case LBP_QP: {
        double *d, *q, *gs;
        p->aux = (double *)malloc(sizeof(double) * 2 * (size_t)n);
        p->xstar = (double *)malloc(sizeof(double) * (size_t)n);
        gs = (double *)malloc(sizeof(double) * (size_t)n);
        d = p->aux;
        q = p->aux + n;
        for (i = 0; i < n; i++) {
            double r = lbp_hash01((uint64_t)i + 12345);
            d[i] = 0.1 + (double)(i % 10) / 10.0;
            p->lower[i] = 0.0;
            p->upper[i] = 1.0;
            p->x0[i] = 0.5;
            if (r < 0.3) { p->xstar[i] = 0.0; gs[i] = 0.1 + lbp_hash01((uint64_t)i + 999); }        /* at lower, g > 0 */
            else if (r < 0.6) { p->xstar[i] = 1.0; gs[i] = -0.1 - lbp_hash01((uint64_t)i + 999); } /* at upper, g < 0 */
            else { p->xstar[i] = 0.1 + 0.8 * lbp_hash01((uint64_t)i + 555); gs[i] = 0.0; }
        }
        for (i = 0; i < n; i++) {
            double qx = (2.0 + d[i]) * p->xstar[i] - (i > 0 ? p->xstar[i - 1] : 0.0) - (i + 1 < n ? p->xstar[i + 1] : 0.0);
            q[i] = qx - gs[i];
        }
        free(gs);
        break;
    }
    }
    return 0;
}
#endif
