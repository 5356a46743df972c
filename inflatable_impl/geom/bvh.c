/* geom — bounding-volume hierarchy over axis-aligned boxes: median split on the
   longest axis of the primitive centroids (balanced, depth about log2(n / 4)), leaves
   of up to 4 primitives; and the closest-point kernels for triangles and segments. */
#include "geom_mesh.h"
#include <math.h>
#include <string.h>

#define INFL__BVH_LEAF 4

void infl__bvh_free(infl_ctx *ctx, infl__bvh *bvh) {
    if (!bvh) return;
    infl__free(ctx, bvh->nodes);
    infl__free(ctx, bvh->prims);
    memset(bvh, 0, sizeof *bvh);
}

/* reorder prims[lo, hi) so that the element of rank k (by key[3 id]) is at k, smaller before, larger after */
static void infl__bvh_select(int32_t *prims, const double *key, int32_t lo, int32_t hi, int32_t k) {
    while (hi - lo > 1) {
        int32_t mid = lo + (hi - lo) / 2, lt = lo, gt = hi - 1, i = lo;
        double a = key[3 * (size_t)prims[lo]], b = key[3 * (size_t)prims[mid]], c = key[3 * (size_t)prims[hi - 1]], pivot;
        pivot = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b)); /* median of three */
        while (i <= gt) { /* three-way partition: [lo,lt) < pivot, [lt,gt] == pivot, (gt,hi) > pivot */
            double x = key[3 * (size_t)prims[i]];
            if (x < pivot) {
                int32_t t = prims[i]; prims[i] = prims[lt]; prims[lt] = t;
                lt++;
                i++;
            } else if (x > pivot) {
                int32_t t = prims[i]; prims[i] = prims[gt]; prims[gt] = t;
                gt--;
            } else {
                i++;
            }
        }
        if (k < lt) hi = lt;
        else if (k > gt) lo = gt + 1;
        else return;
    }
}

infl_status infl__bvh_build(infl_ctx *ctx, int32_t n, const double *boxes, infl__bvh *out) {
    double *centroid = NULL;
    int32_t *stack = NULL, top = 0, i;
    memset(out, 0, sizeof *out);
    if (n < 0) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "BVH: negative primitive count");
    out->num_prims = n;
    out->prims = INFL__NEW(ctx, int32_t, (size_t)n + 1);
    out->nodes = INFL__NEW(ctx, infl__bvh_node, 2 * (size_t)n + 1);
    centroid = INFL__NEW(ctx, double, 3 * (size_t)n + 1);
    stack = INFL__NEW(ctx, int32_t, 2 * (size_t)n + 2);
    if (!out->prims || !out->nodes || !centroid || !stack) {
        infl__free(ctx, centroid);
        infl__free(ctx, stack);
        infl__bvh_free(ctx, out);
        return infl__no_memory(ctx, "BVH");
    }
    for (i = 0; i < n; i++) {
        int k;
        out->prims[i] = i;
        for (k = 0; k < 3; k++) centroid[3 * (size_t)i + k] = 0.5 * (boxes[6 * (size_t)i + k] + boxes[6 * (size_t)i + 3 + k]);
    }
    /* root */
    out->num_nodes = 1;
    out->nodes[0].first = 0;
    out->nodes[0].count = n;
    out->nodes[0].left = -1;
    stack[top++] = 0;
    while (top > 0) {
        int32_t ni = stack[--top], first, count, k, axis = 0, half;
        infl__bvh_node *node = &out->nodes[ni];
        double clo[3] = {INFINITY, INFINITY, INFINITY}, chi[3] = {-INFINITY, -INFINITY, -INFINITY};
        first = node->first;
        count = node->count;
        for (k = 0; k < 3; k++) {
            node->lo[k] = INFINITY;
            node->hi[k] = -INFINITY;
        }
        for (i = first; i < first + count; i++) {
            const double *b = boxes + 6 * (size_t)out->prims[i], *c = centroid + 3 * (size_t)out->prims[i];
            for (k = 0; k < 3; k++) {
                if (b[k] < node->lo[k]) node->lo[k] = b[k];
                if (b[3 + k] > node->hi[k]) node->hi[k] = b[3 + k];
                if (c[k] < clo[k]) clo[k] = c[k];
                if (c[k] > chi[k]) chi[k] = c[k];
            }
        }
        if (count <= INFL__BVH_LEAF) continue;
        for (k = 1; k < 3; k++)
            if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
        half = first + count / 2;
        infl__bvh_select(out->prims, centroid + axis, first, first + count, half);
        node->left = out->num_nodes;
        out->nodes[out->num_nodes].first = first;
        out->nodes[out->num_nodes].count = half - first;
        out->nodes[out->num_nodes].left = -1;
        out->nodes[out->num_nodes + 1].first = half;
        out->nodes[out->num_nodes + 1].count = first + count - half;
        out->nodes[out->num_nodes + 1].left = -1;
        stack[top++] = out->num_nodes;
        stack[top++] = out->num_nodes + 1;
        out->num_nodes += 2;
    }
    infl__free(ctx, centroid);
    infl__free(ctx, stack);
    return INFL_OK;
}

double infl__bvh_box_dist2(const infl__bvh_node *node, const double p[3]) {
    double d2 = 0;
    int k;
    for (k = 0; k < 3; k++) {
        double d = p[k] < node->lo[k] ? node->lo[k] - p[k] : (p[k] > node->hi[k] ? p[k] - node->hi[k] : 0.0);
        d2 += d * d;
    }
    return d2;
}

static double infl__bvh_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double infl__closest_point_segment(const double p[3], const double a[3], const double b[3], double point[3]) {
    double ab[3], ap[3], len2, t;
    int k;
    for (k = 0; k < 3; k++) {
        ab[k] = b[k] - a[k];
        ap[k] = p[k] - a[k];
    }
    len2 = infl__bvh_dot(ab, ab);
    t = len2 > 0 ? infl__bvh_dot(ap, ab) / len2 : 0.0;
    if (!(t > 0)) t = 0;
    if (t > 1) t = 1;
    for (k = 0; k < 3; k++) point[k] = t == 1 ? b[k] : a[k] + t * ab[k];
    return t;
}

/* Voronoi regions of the triangle (vertex, edge, face) by the signs of the projections
   (the classic closest-point-on-triangle test). Degenerate triangles: the nearest of
   the three edges. */
int infl__closest_point_triangle(const double p[3], const double a[3], const double b[3], const double c[3],
                                 double point[3], double bary[3]) {
    double ab[3], ac[3], ap[3], bp[3], cp[3], d1, d2, d3, d4, d5, d6, va, vb, vc, v, w, denom;
    int k;
    for (k = 0; k < 3; k++) {
        ab[k] = b[k] - a[k];
        ac[k] = c[k] - a[k];
        ap[k] = p[k] - a[k];
        bp[k] = p[k] - b[k];
        cp[k] = p[k] - c[k];
    }
    d1 = infl__bvh_dot(ab, ap);
    d2 = infl__bvh_dot(ac, ap);
    d3 = infl__bvh_dot(ab, bp);
    d4 = infl__bvh_dot(ac, bp);
    d5 = infl__bvh_dot(ab, cp);
    d6 = infl__bvh_dot(ac, cp);
    vc = d1 * d4 - d3 * d2;
    vb = d5 * d2 - d1 * d6;
    va = d3 * d6 - d5 * d4;
    if (!(va + vb + vc > 0)) { /* degenerate: nearest of the three edges */
        double q[3][3], t[3], dist[3];
        int e, best = 0;
        t[0] = infl__closest_point_segment(p, a, b, q[0]);
        t[1] = infl__closest_point_segment(p, b, c, q[1]);
        t[2] = infl__closest_point_segment(p, c, a, q[2]);
        for (e = 0; e < 3; e++) {
            double d[3];
            for (k = 0; k < 3; k++) d[k] = p[k] - q[e][k];
            dist[e] = infl__bvh_dot(d, d);
            if (dist[e] < dist[best]) best = e;
        }
        for (k = 0; k < 3; k++) point[k] = q[best][k];
        bary[0] = bary[1] = bary[2] = 0;
        bary[best] = 1 - t[best];
        bary[(best + 1) % 3] = t[best];
        if (t[best] == 0) return 1 + best;
        if (t[best] == 1) return 1 + (best + 1) % 3;
        return 4 + best;
    }
    if (d1 <= 0 && d2 <= 0) {
        memcpy(point, a, 3 * sizeof(double));
        bary[0] = 1; bary[1] = 0; bary[2] = 0;
        return 1;
    }
    if (d3 >= 0 && d4 <= d3) {
        memcpy(point, b, 3 * sizeof(double));
        bary[0] = 0; bary[1] = 1; bary[2] = 0;
        return 2;
    }
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        v = d1 / (d1 - d3);
        for (k = 0; k < 3; k++) point[k] = a[k] + v * ab[k];
        bary[0] = 1 - v; bary[1] = v; bary[2] = 0;
        return 4;
    }
    if (d6 >= 0 && d5 <= d6) {
        memcpy(point, c, 3 * sizeof(double));
        bary[0] = 0; bary[1] = 0; bary[2] = 1;
        return 3;
    }
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        w = d2 / (d2 - d6);
        for (k = 0; k < 3; k++) point[k] = a[k] + w * ac[k];
        bary[0] = 1 - w; bary[1] = 0; bary[2] = w;
        return 6;
    }
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (k = 0; k < 3; k++) point[k] = b[k] + w * (c[k] - b[k]);
        bary[0] = 0; bary[1] = 1 - w; bary[2] = w;
        return 5;
    }
    denom = 1.0 / (va + vb + vc);
    v = vb * denom;
    w = vc * denom;
    for (k = 0; k < 3; k++) point[k] = a[k] + v * ab[k] + w * ac[k];
    bary[0] = 1 - v - w; bary[1] = v; bary[2] = w;
    return 0;
}
