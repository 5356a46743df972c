/* geom — triangulation of the polygons of OBJ / PLY / OFF faces.
   Convex polygons (and anything above 64 corners, or without a usable plane) are
   fanned from corner 0; non-convex ones are ear-clipped in the plane of their Newell
   normal, so every triangle keeps the polygon's orientation. */
#include "geom_mesh.h"
#include <math.h>

#define INFL__TRI_EAR_MAX 64

static double infl__tri_cross2(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* p strictly inside or on the boundary of triangle abc (counter-clockwise) */
static int infl__tri_in_triangle(const double *p, const double *a, const double *b, const double *c) {
    return infl__tri_cross2(a, b, p) >= 0 && infl__tri_cross2(b, c, p) >= 0 && infl__tri_cross2(c, a, p) >= 0;
}

static void infl__tri_fan(const int32_t *idx, int32_t n, int32_t *tris) {
    int32_t k;
    for (k = 0; k + 2 < n; k++) {
        tris[3 * k] = idx[0];
        tris[3 * k + 1] = idx[k + 1];
        tris[3 * k + 2] = idx[k + 2];
    }
}

/* Writes n - 2 triangles. Returns 1 if ear clipping was used. */
int infl__mesh_triangulate_polygon(const double *positions, const int32_t *idx, int32_t n, int32_t *tris) {
    double normal[3] = {0, 0, 0}, uv[INFL__TRI_EAR_MAX][2];
    int32_t prev[INFL__TRI_EAR_MAX], next[INFL__TRI_EAR_MAX], k, drop = 0, u, v, remaining, cur, out = 0, guard;
    int convex = 1;
    if (n == 3) {
        tris[0] = idx[0];
        tris[1] = idx[1];
        tris[2] = idx[2];
        return 0;
    }
    if (n > INFL__TRI_EAR_MAX) {
        infl__tri_fan(idx, n, tris);
        return 0;
    }
    for (k = 0; k < n; k++) { /* Newell's normal */
        const double *p = positions + 3 * (size_t)idx[k], *q = positions + 3 * (size_t)idx[(k + 1) % n];
        normal[0] += (p[1] - q[1]) * (p[2] + q[2]);
        normal[1] += (p[2] - q[2]) * (p[0] + q[0]);
        normal[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    if (fabs(normal[1]) > fabs(normal[drop])) drop = 1;
    if (fabs(normal[2]) > fabs(normal[drop])) drop = 2;
    if (!(fabs(normal[drop]) > 0)) {
        infl__tri_fan(idx, n, tris);
        return 0;
    }
    u = (drop + 1) % 3;
    v = (drop + 2) % 3;
    if (normal[drop] < 0) { int32_t t = u; u = v; v = t; } /* keep counter-clockwise in (u, v) */
    for (k = 0; k < n; k++) {
        const double *p = positions + 3 * (size_t)idx[k];
        uv[k][0] = p[u];
        uv[k][1] = p[v];
    }
    for (k = 0; k < n && convex; k++)
        if (infl__tri_cross2(uv[(k + n - 1) % n], uv[k], uv[(k + 1) % n]) < 0) convex = 0;
    if (convex) {
        infl__tri_fan(idx, n, tris);
        return 0;
    }
    for (k = 0; k < n; k++) {
        prev[k] = (k + n - 1) % n;
        next[k] = (k + 1) % n;
    }
    remaining = n;
    cur = 0;
    guard = 0;
    while (remaining > 3) {
        int32_t a = prev[cur], c = next[cur], is_ear = 0;
        if (infl__tri_cross2(uv[a], uv[cur], uv[c]) > 0) {
            int32_t w = next[c];
            is_ear = 1;
            for (; w != a; w = next[w]) {
                if (infl__tri_in_triangle(uv[w], uv[a], uv[cur], uv[c]) &&
                    !(uv[w][0] == uv[a][0] && uv[w][1] == uv[a][1]) && !(uv[w][0] == uv[c][0] && uv[w][1] == uv[c][1])) {
                    is_ear = 0;
                    break;
                }
            }
        }
        if (is_ear || guard > remaining) { /* no ear in a full pass (self-overlapping): clip anyway */
            tris[3 * out] = idx[a];
            tris[3 * out + 1] = idx[cur];
            tris[3 * out + 2] = idx[c];
            out++;
            next[a] = c;
            prev[c] = a;
            remaining--;
            cur = c;
            guard = 0;
        } else {
            cur = c;
            guard++;
        }
    }
    tris[3 * out] = idx[prev[cur]];
    tris[3 * out + 1] = idx[cur];
    tris[3 * out + 2] = idx[next[cur]];
    return 1;
}
