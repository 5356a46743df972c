/* Shared validity checks of 2D meshes for the geom CDT / refinement tests
   (exact predicates of the library). */
#ifndef TEST_CDT_CHECK_H
#define TEST_CDT_CHECK_H
#include "../harness.h"
#include "geom/geom.h"
#include <stdint.h>

typedef struct cdt_check_result {
    int ccw_ok, manifold_ok, delaunay_ok, constrained_boundary_ok;
    long long euler;        /* V - E + F */
    double area;
    double min_angle, mean_min_angle;
    int bad_orient, non_delaunay;
} cdt_check_result;

static inline int cdt_check_cmp_u64(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* key of undirected edge */
static inline uint64_t cdt_check_key(int32_t a, int32_t b) {
    uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
    return ((uint64_t)lo << 32) | hi;
}

static inline int cdt_check_is_constrained(const uint64_t *ckeys, int32_t nc, uint64_t key) {
    int32_t lo = 0, hi = nc - 1;
    while (lo <= hi) {
        int32_t mid = (lo + hi) / 2;
        if (ckeys[mid] == key) return 1;
        if (ckeys[mid] < key) lo = mid + 1; else hi = mid - 1;
    }
    return 0;
}

/* Checks CCW, manifoldness, local Delaunay of unconstrained interior edges (exact
   incircle), that every boundary edge is constrained, area, Euler characteristic. */
static inline cdt_check_result cdt_check_mesh(const infl__mesh2d *m) {
    cdt_check_result r;
    int32_t nt = m->num_triangles, t, i;
    uint64_t *keys = (uint64_t *)malloc(sizeof(uint64_t) * 3 * (size_t)(nt ? nt : 1));
    uint64_t *ckeys = (uint64_t *)malloc(sizeof(uint64_t) * (size_t)(m->num_edges ? m->num_edges : 1));
    /* directed half-edge table: (a<<32|b) -> triangle */
    uint64_t *half = (uint64_t *)malloc(sizeof(uint64_t) * 3 * (size_t)(nt ? nt : 1));
    long long E = 0;
    double sum = 0;
    memset(&r, 0, sizeof r);
    r.ccw_ok = r.manifold_ok = r.delaunay_ok = r.constrained_boundary_ok = 1;
    r.min_angle = 180;
    for (i = 0; i < m->num_edges; i++) ckeys[i] = cdt_check_key(m->edges[2 * i], m->edges[2 * i + 1]);
    qsort(ckeys, (size_t)m->num_edges, sizeof *ckeys, cdt_check_cmp_u64);
    for (t = 0; t < nt; t++) {
        const int32_t *v = m->tri + 3 * t;
        const double *a = m->xy + 2 * v[0], *b = m->xy + 2 * v[1], *c = m->xy + 2 * v[2];
        double ang;
        if (infl__orient2d(a, b, c) <= 0) { r.ccw_ok = 0; r.bad_orient++; }
        r.area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        ang = infl__tri_min_angle_deg(a, b, c);
        sum += ang;
        if (ang < r.min_angle) r.min_angle = ang;
        for (i = 0; i < 3; i++) {
            keys[3 * t + i] = cdt_check_key(v[(i + 1) % 3], v[(i + 2) % 3]);
            half[3 * t + i] = ((uint64_t)(uint32_t)v[(i + 1) % 3] << 32) | (uint32_t)v[(i + 2) % 3];
        }
    }
    r.mean_min_angle = nt ? sum / nt : 0;
    /* sort half edges with triangle/corner payload: pack index separately */
    {
        typedef struct { uint64_t k; int32_t tc; } he;
        he *H = (he *)malloc(sizeof(he) * 3 * (size_t)(nt ? nt : 1));
        size_t n = 3 * (size_t)nt, j;
        for (j = 0; j < n; j++) { H[j].k = half[j]; H[j].tc = (int32_t)j; }
        qsort(H, n, sizeof(he), cdt_check_cmp_u64); /* first member is the key */
        for (j = 1; j < n; j++)
            if (H[j].k == H[j - 1].k) r.manifold_ok = 0; /* same directed edge twice */
        for (j = 0; j < n; j++) {
            uint32_t a = (uint32_t)(H[j].k >> 32), b = (uint32_t)H[j].k;
            uint64_t twin = ((uint64_t)b << 32) | a;
            size_t lo = 0, hi = n;
            int found = 0;
            while (lo < hi) {
                size_t mid = (lo + hi) / 2;
                if (H[mid].k < twin) lo = mid + 1; else hi = mid;
            }
            if (lo < n && H[lo].k == twin) found = 1;
            if (!found) {
                if (!cdt_check_is_constrained(ckeys, m->num_edges, cdt_check_key((int32_t)a, (int32_t)b)))
                    r.constrained_boundary_ok = 0;
                E += 2; /* boundary edge counted once (halved below) */
            } else {
                E += 1;
                if (a < b && !cdt_check_is_constrained(ckeys, m->num_edges, cdt_check_key((int32_t)a, (int32_t)b))) {
                    int32_t t1 = H[j].tc / 3, c1 = H[j].tc % 3, t2 = H[lo].tc / 3, c2 = H[lo].tc % 3;
                    const int32_t *v = m->tri + 3 * t1;
                    int32_t d = m->tri[3 * t2 + c2];
                    (void)c1;
                    if (infl__incircle(m->xy + 2 * v[0], m->xy + 2 * v[1], m->xy + 2 * v[2], m->xy + 2 * d) > 0) {
                        r.delaunay_ok = 0;
                        r.non_delaunay++;
                    }
                }
            }
        }
        free(H);
    }
    r.euler = (long long)m->num_vertices - E / 2 + nt;
    free(keys);
    free(ckeys);
    free(half);
    return r;
}

/* Every input segment a..b is the union of constrained mesh edges on it. */
static inline int cdt_check_segment_covered(const infl__mesh2d *m, const double *a, const double *b) {
    double dx = b[0] - a[0], dy = b[1] - a[1], L = sqrt(dx * dx + dy * dy), sum = 0;
    int32_t i;
    for (i = 0; i < m->num_edges; i++) {
        const double *p = m->xy + 2 * m->edges[2 * i], *q = m->xy + 2 * m->edges[2 * i + 1];
        double dp = fabs((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / L, dq = fabs((q[0] - a[0]) * dy - (q[1] - a[1]) * dx) / L;
        double tp = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (L * L), tq = ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (L * L);
        if (dp <= 1e-9 * L && dq <= 1e-9 * L && tp >= -1e-12 && tp <= 1 + 1e-12 && tq >= -1e-12 && tq <= 1 + 1e-12)
            sum += hypot(q[0] - p[0], q[1] - p[1]);
    }
    return fabs(sum - L) <= 1e-9 * L;
}
#endif
