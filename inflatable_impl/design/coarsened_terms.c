/* design — per-triangle terms of the coarsened objective (paper eq. 9–12) as
   explicit functions of the flattening Jacobian J (2x2, triangle tangent basis).

   Split J into its similarity and anti-similarity parts,
       a = (J11+J22)/2, b = (J21-J12)/2, c = (J11-J22)/2, d = (J12+J21)/2,
       rho = |(a,b)|, mu = |(c,d)|.
   With J = R(phi) diag(sigma1, sigma2) R(theta)^T (U = R(phi), V = R(theta)):
       sigma1 = rho + mu, sigma2 = rho - mu,
       (cos 2phi, sin 2phi)     = (a c - b d, b c + a d) / (rho mu),
       (cos 2theta, sin 2theta) = (a c + b d, a d - b c) / (rho mu).
   So every quantity of the objective is a rational function of J, singular only
   where mu = 0 (isotropic J: the frame is undefined) or rho = 0.

   Bending integral (eq. 11): in the pattern frame (v1, v2) = columns of V the normal
   curvature is kappa(alpha) = a_S + P cos 2alpha - Q sin 2alpha, with a_S = tr(S)/2,
       P =  P_S cos 2theta + Q_S sin 2theta,  Q = P_S sin 2theta - Q_S cos 2theta,
       P_S = (S11 - S22)/2, Q_S = S12   (S the shape operator in the same basis).
   Expanding k_b(alpha) = sum_i q_i cos^(4-i) sin^i (eq. 8) and kappa^2 in Fourier
   series, int_0^{2pi} kappa^2 k_b dalpha = sum_i q_i g_i with
       g_i = 2 pi C0_i (a_S^2 + (P^2+Q^2)/2) + 2 pi a_S (P C2c_i - Q C2s_i)
             + (pi/2) ((P^2 - Q^2) C4c_i - 2 P Q C4s_i),
   C.._i the Fourier coefficients of cos^(4-i) sin^i (our derivation; checked
   against quadrature in tests/design/test_coarsened.c). */
#include "design.h"
#include "coarsened.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Fourier coefficients of cos^(4-i) sin^i: constant, cos2, sin2, cos4, sin4 */
static const double infl__coarse_fourier[5][5] = {
    {0.375, 0.5, 0.0, 0.125, 0.0},    /* c^4 */
    {0.0, 0.0, 0.25, 0.0, 0.125},     /* c^3 s */
    {0.125, 0.0, 0.0, -0.125, 0.0},   /* c^2 s^2 */
    {0.0, 0.0, 0.25, 0.0, -0.125},    /* c s^3 */
    {0.375, -0.5, 0.0, 0.125, 0.0},   /* s^4 */
};

void infl__coarse_jacobian_terms(const double j[4], infl__coarse_jterms *t) {
    /* d(a,b,c,d)/dJ, J row-major (J11, J12, J21, J22) */
    static const double dabcd[4][4] = {{0.5, 0, 0, 0.5}, {0, -0.5, 0.5, 0}, {0.5, 0, 0, -0.5}, {0, 0.5, 0.5, 0}};
    double a = 0.5 * (j[0] + j[3]), b = 0.5 * (j[2] - j[1]), c = 0.5 * (j[0] - j[3]), d = 0.5 * (j[1] + j[2]);
    double rho = sqrt(a * a + b * b), mu = sqrt(c * c + d * d);
    double ah, bh, ch, dh, dah[4] = {0, 0, 0, 0}, dbh[4] = {0, 0, 0, 0}, dch[4] = {0, 0, 0, 0}, ddh[4] = {0, 0, 0, 0};
    double r_abcd[6][4]; /* outputs wrt (a,b,c,d) */
    int k, o;
    memset(t, 0, sizeof *t);
    t->sigma[0] = rho + mu;
    t->sigma[1] = rho - mu;
    t->isotropic = !(mu > 1e-12 * (rho > 0 ? rho : 1));
    if (rho > 0) {
        ah = a / rho;
        bh = b / rho;
        /* d(ah, bh)/d(a, b) */
        dah[0] = b * b / (rho * rho * rho); dah[1] = -a * b / (rho * rho * rho);
        dbh[0] = -a * b / (rho * rho * rho); dbh[1] = a * a / (rho * rho * rho);
    } else {
        ah = 1;
        bh = 0;
    }
    if (!t->isotropic) {
        ch = c / mu;
        dh = d / mu;
        dch[2] = d * d / (mu * mu * mu); dch[3] = -c * d / (mu * mu * mu);
        ddh[2] = -c * d / (mu * mu * mu); ddh[3] = c * c / (mu * mu * mu);
    } else {
        ch = 1;
        dh = 0;
    }
    t->frame[0] = ah * ch - bh * dh;   /* cos 2phi */
    t->frame[1] = bh * ch + ah * dh;   /* sin 2phi */
    t->rot[0] = ah * ch + bh * dh;     /* cos 2theta */
    t->rot[1] = ah * dh - bh * ch;     /* sin 2theta */
    for (k = 0; k < 4; k++) {
        r_abcd[0][k] = (rho > 0 ? (k == 0 ? ah : k == 1 ? bh : 0) : 0) + (!t->isotropic ? (k == 2 ? ch : k == 3 ? dh : 0) : 0);
        r_abcd[1][k] = (rho > 0 ? (k == 0 ? ah : k == 1 ? bh : 0) : 0) - (!t->isotropic ? (k == 2 ? ch : k == 3 ? dh : 0) : 0);
        r_abcd[2][k] = dah[k] * ch + ah * dch[k] - dbh[k] * dh - bh * ddh[k];
        r_abcd[3][k] = dbh[k] * ch + bh * dch[k] + dah[k] * dh + ah * ddh[k];
        r_abcd[4][k] = dah[k] * ch + ah * dch[k] + dbh[k] * dh + bh * ddh[k];
        r_abcd[5][k] = dah[k] * dh + ah * ddh[k] - dbh[k] * ch - bh * dch[k];
    }
    for (o = 0; o < 6; o++)
        for (k = 0; k < 4; k++) {
            double s = 0;
            int m;
            for (m = 0; m < 4; m++) s += r_abcd[o][m] * dabcd[m][k];
            t->d[o][k] = s;
        }
}

void infl__coarse_bend_basis(const double shape[4], const double rot[2], double g[5], double dg_drot[5][2]) {
    double as = 0.5 * (shape[0] + shape[3]), ps = 0.5 * (shape[0] - shape[3]), qs = 0.5 * (shape[1] + shape[2]);
    double P = ps * rot[0] + qs * rot[1], Q = ps * rot[1] - qs * rot[0];
    double dP[2] = {ps, qs}, dQ[2] = {-qs, ps};
    int i, k;
    const double pi = 3.14159265358979323846;
    for (i = 0; i < 5; i++) {
        const double *cf = infl__coarse_fourier[i];
        double gP, gQ;
        g[i] = 2 * pi * cf[0] * (as * as + 0.5 * (P * P + Q * Q)) + 2 * pi * as * (P * cf[1] - Q * cf[2]) +
               0.5 * pi * ((P * P - Q * Q) * cf[3] - 2 * P * Q * cf[4]);
        gP = 2 * pi * cf[0] * P + 2 * pi * as * cf[1] + 0.5 * pi * (2 * P * cf[3] - 2 * Q * cf[4]);
        gQ = 2 * pi * cf[0] * Q - 2 * pi * as * cf[2] + 0.5 * pi * (-2 * Q * cf[3] - 2 * P * cf[4]);
        if (dg_drot)
            for (k = 0; k < 2; k++) dg_drot[i][k] = gP * dP[k] + gQ * dQ[k];
    }
}

/* ---- E_reg stencil on an intrinsic Delaunay triangulation of the barycentric dual
   (paper eq. 12; Panetta et al. 2021, "DualMeshIDT"). Dual vertices are the triangle
   barycentres; each interior vertex contributes its ring polygon (barycentres of its
   incident triangles in CCW order), triangulated as a zig-zag strip. The polygons
   glue into one triangle mesh over the dual vertices with intrinsic edge lengths
   |barycentre distance| (3D). Edge flips make it intrinsically Delaunay: an interior
   edge is flipped while cot(alpha) + cot(beta) < 0 (alpha, beta opposite it); the new
   length is the diagonal of the two triangles laid out in the plane. The weights are
   the cotangent weights w_ij = (cot alpha + cot beta)/2 (one cot at the boundary), so
   sum_ij w_ij (c_i - c_j)^2 = int |grad c|^2 dA for c linear on the dual triangles;
   negative boundary weights are dropped. After flips, pairs of triangles that do not
   share an edge may carry a weight. */
typedef struct infl__coarse_idt {
    int32_t *vert; /* 3F: tail vertex of halfedge h = 3 f + k */
    int32_t *twin; /* 3F: opposite halfedge or -1 (dual boundary) */
    double *len;   /* 3F: intrinsic length, equal on twins */
    int32_t nf;
} infl__coarse_idt;

typedef struct infl__coarse_hkey {
    int32_t a, b, h;
} infl__coarse_hkey;

static int infl__coarse_hkey_cmp(const void *x, const void *y) {
    const infl__coarse_hkey *e = (const infl__coarse_hkey *)x, *f = (const infl__coarse_hkey *)y;
    if (e->a != f->a) return e->a < f->a ? -1 : 1;
    if (e->b != f->b) return e->b < f->b ? -1 : 1;
    return e->h < f->h ? -1 : e->h > f->h;
}

/* cot of the angle opposite halfedge h in its face */
static double infl__coarse_idt_cot(const infl__coarse_idt *d, int32_t h) {
    int32_t f = h / 3, k = h % 3;
    double a = d->len[h], b = d->len[3 * f + (k + 1) % 3], c = d->len[3 * f + (k + 2) % 3];
    double s = 0.5 * (a + b + c), area2 = s * (s - a) * (s - b) * (s - c);
    if (!(area2 > 0)) return 0; /* degenerate dual triangle: no weight */
    return (b * b + c * c - a * a) / (4 * sqrt(area2));
}

/* Flip the edge of halfedge h (interior). Faces f0 = (i, j, k), f1 = (j, i, l) become
   (k, l, j) and (l, k, i). Returns 0 when the quad is degenerate (no flip). */
static int infl__coarse_idt_flip(infl__coarse_idt *d, int32_t h) {
    int32_t t = d->twin[h], f0 = h / 3, f1 = t / 3, h1, h2, t1, t2, i, j, k, l, s;
    int32_t nv[6], ntw[6];
    double nl[6], lij, lik, ljk, lil, ljl, kx, ky, lx, ly, newlen;
    if (f0 == f1) return 0;
    h1 = 3 * f0 + (h % 3 + 1) % 3;
    h2 = 3 * f0 + (h % 3 + 2) % 3;
    t1 = 3 * f1 + (t % 3 + 1) % 3;
    t2 = 3 * f1 + (t % 3 + 2) % 3;
    i = d->vert[h]; j = d->vert[h1]; k = d->vert[h2]; l = d->vert[t2];
    if (k == l) return 0;
    lij = d->len[h]; ljk = d->len[h1]; lik = d->len[h2]; lil = d->len[t1]; ljl = d->len[t2];
    /* layout: i = (0,0), j = (lij, 0), k above, l below */
    kx = (lij * lij + lik * lik - ljk * ljk) / (2 * lij);
    ky = sqrt(fmax(lik * lik - kx * kx, 0));
    lx = (lij * lij + lil * lil - ljl * ljl) / (2 * lij);
    ly = -sqrt(fmax(lil * lil - lx * lx, 0));
    newlen = sqrt((kx - lx) * (kx - lx) + (ky - ly) * (ky - ly));
    if (!(newlen > 0) || !(ky > 0) || !(ly < 0)) return 0;
    /* f0 = (k->l new, l->j old t2, j->k old h1); f1 = (l->k new, k->i old h2, i->l old t1) */
    nv[0] = k; ntw[0] = 3 * f1; nl[0] = newlen;
    nv[1] = l; ntw[1] = d->twin[t2]; nl[1] = ljl;
    nv[2] = j; ntw[2] = d->twin[h1]; nl[2] = ljk;
    nv[3] = l; ntw[3] = 3 * f0; nl[3] = newlen;
    nv[4] = k; ntw[4] = d->twin[h2]; nl[4] = lik;
    nv[5] = i; ntw[5] = d->twin[t1]; nl[5] = lil;
    for (s = 0; s < 6; s++) {
        int32_t slot = s < 3 ? 3 * f0 + s : 3 * f1 + (s - 3);
        d->vert[slot] = nv[s];
        d->twin[slot] = ntw[s];
        d->len[slot] = nl[s];
        if (ntw[s] >= 0 && s != 0 && s != 3) d->twin[ntw[s]] = slot;
    }
    return 1;
}

infl_status infl__coarse_dual_edges_idt(infl_ctx *ctx, const infl_mesh *m, int32_t **edges, double **weights,
                                        int32_t *count) {
    int32_t nt = m->num_triangles, nv = m->num_vertices, t, v, k, nf = 0, n = 0, nh;
    int32_t *start = NULL, *ring_t = NULL, *ring_a = NULL, *ring_b = NULL, *fill = NULL, *poly = NULL, *stack = NULL;
    uint8_t *queued = NULL;
    double *bary = NULL;
    infl__coarse_hkey *keys = NULL;
    infl__coarse_idt d;
    infl_status st = INFL_OK;
    size_t top = 0, h, budget;
    memset(&d, 0, sizeof d);
    *edges = NULL;
    *weights = NULL;
    *count = 0;
    start = INFL__NEW(ctx, int32_t, (size_t)nv + 1);
    fill = INFL__NEW(ctx, int32_t, (size_t)nv + 1);
    ring_t = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    ring_a = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    ring_b = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    poly = INFL__NEW(ctx, int32_t, 3 * (size_t)nt + 1);
    bary = INFL__NEW(ctx, double, 3 * (size_t)nt);
    d.vert = INFL__NEW(ctx, int32_t, 9 * (size_t)nt);
    d.twin = INFL__NEW(ctx, int32_t, 9 * (size_t)nt);
    d.len = INFL__NEW(ctx, double, 9 * (size_t)nt);
    if (!start || !fill || !ring_t || !ring_a || !ring_b || !poly || !bary || !d.vert || !d.twin || !d.len) {
        st = infl__no_memory(ctx, "coarsened design: dual mesh");
        goto done;
    }
    for (t = 0; t < nt; t++)
        for (k = 0; k < 3; k++) {
            int32_t vi = m->triangles[3 * t + k];
            int c;
            start[vi + 1]++;
            for (c = 0; c < 3; c++) bary[3 * (size_t)t + c] += m->vertices[3 * (size_t)vi + c] / 3.0;
        }
    for (v = 0; v < nv; v++) start[v + 1] += start[v];
    for (t = 0; t < nt; t++)
        for (k = 0; k < 3; k++) {
            int32_t vi = m->triangles[3 * t + k], s = start[vi] + fill[vi]++;
            ring_t[s] = t;
            ring_a[s] = m->triangles[3 * t + (k + 1) % 3];
            ring_b[s] = m->triangles[3 * t + (k + 2) % 3];
        }
    /* ring polygons of interior vertices, zig-zag triangulated */
    for (v = 0; v < nv; v++) {
        int32_t deg = start[v + 1] - start[v], cur = start[v], len = 0, s, e, side = 0;
        if (deg < 3) continue;
        while (len < deg) {
            int32_t next = -1, q;
            poly[len++] = ring_t[cur];
            for (q = start[v]; q < start[v + 1]; q++)
                if (ring_a[q] == ring_b[cur]) { next = q; break; }
            if (next < 0) break;
            cur = next;
            if (cur == start[v]) break;
        }
        if (len != deg || cur != start[v]) continue; /* boundary or non-manifold vertex */
        for (s = 0, e = deg - 1; e - s >= 2; side ^= 1) {
            int32_t tri[3], c;
            if (!side) { tri[0] = poly[s]; tri[1] = poly[s + 1]; tri[2] = poly[e]; s++; }
            else { tri[0] = poly[s]; tri[1] = poly[e - 1]; tri[2] = poly[e]; e--; }
            for (c = 0; c < 3; c++) {
                const double *pa = bary + 3 * (size_t)tri[c], *pb = bary + 3 * (size_t)tri[(c + 1) % 3];
                d.vert[3 * nf + c] = tri[c];
                d.len[3 * nf + c] = sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                         (pa[2] - pb[2]) * (pa[2] - pb[2]));
                d.twin[3 * nf + c] = -1;
            }
            nf++;
        }
    }
    d.nf = nf;
    nh = 3 * nf;
    /* twins: exactly two opposite halfedges per key */
    keys = INFL__NEW(ctx, infl__coarse_hkey, (size_t)nh + 1);
    queued = INFL__NEW(ctx, uint8_t, (size_t)nh + 1);
    stack = INFL__NEW(ctx, int32_t, (size_t)nh + 1);
    *edges = INFL__NEW(ctx, int32_t, 2 * (size_t)nh + 2);
    *weights = INFL__NEW(ctx, double, (size_t)nh + 1);
    if (!keys || !queued || !stack || !*edges || !*weights) {
        st = infl__no_memory(ctx, "coarsened design: dual mesh");
        goto done;
    }
    for (k = 0; k < nh; k++) {
        int32_t a = d.vert[k], b = d.vert[3 * (k / 3) + (k % 3 + 1) % 3];
        keys[k].a = a < b ? a : b;
        keys[k].b = a < b ? b : a;
        keys[k].h = k;
    }
    qsort(keys, (size_t)nh, sizeof *keys, infl__coarse_hkey_cmp);
    for (k = 0; k < nh;) {
        int32_t e = k;
        while (e < nh && keys[e].a == keys[k].a && keys[e].b == keys[k].b) e++;
        if (e - k == 2 && d.vert[keys[k].h] != d.vert[keys[k + 1].h]) {
            d.twin[keys[k].h] = keys[k + 1].h;
            d.twin[keys[k + 1].h] = keys[k].h;
        }
        k = e;
    }
    /* Delaunay flips (a budget guards against cycling on degenerate input) */
    for (h = 0; h < (size_t)nh; h++)
        if (d.twin[h] >= 0 && (int32_t)h < d.twin[h]) { stack[top++] = (int32_t)h; queued[h] = 1; }
    budget = 50 * (size_t)nh + 100;
    while (top > 0 && budget-- > 0) {
        int32_t e = stack[--top], f0, f1, q;
        queued[e] = 0;
        if (d.twin[e] < 0) continue;
        if (infl__coarse_idt_cot(&d, e) + infl__coarse_idt_cot(&d, d.twin[e]) >= -1e-12) continue;
        if (!infl__coarse_idt_flip(&d, e)) continue;
        f0 = e / 3;
        f1 = d.twin[3 * f0] / 3;
        queued[3 * f0] = queued[3 * f1] = 0;
        for (q = 1; q < 3; q++) {
            int32_t o[2] = {3 * f0 + q, 3 * f1 + q}, c;
            for (c = 0; c < 2; c++) {
                int32_t x = o[c], y = d.twin[x], r = y >= 0 && y < x ? y : x;
                if (d.twin[r] >= 0 && !queued[r] && !queued[d.twin[r]]) { stack[top++] = r; queued[r] = 1; }
            }
        }
    }
    /* cotangent weights, one per dual edge */
    for (k = 0; k < nh; k++) {
        int32_t tw = d.twin[k], a = d.vert[k], b = d.vert[3 * (k / 3) + (k % 3 + 1) % 3];
        double w;
        if (tw >= 0 && tw < k) continue;
        w = 0.5 * (infl__coarse_idt_cot(&d, k) + (tw >= 0 ? infl__coarse_idt_cot(&d, tw) : 0));
        if (!(w > 0) || a == b) continue;
        (*edges)[2 * n] = a < b ? a : b;
        (*edges)[2 * n + 1] = a < b ? b : a;
        (*weights)[n] = w;
        n++;
    }
    *count = n;
done:
    if (st != INFL_OK) {
        infl__free(ctx, *edges);
        infl__free(ctx, *weights);
        *edges = NULL;
        *weights = NULL;
    }
    infl__free(ctx, start);
    infl__free(ctx, fill);
    infl__free(ctx, ring_t);
    infl__free(ctx, ring_a);
    infl__free(ctx, ring_b);
    infl__free(ctx, poly);
    infl__free(ctx, bary);
    infl__free(ctx, keys);
    infl__free(ctx, queued);
    infl__free(ctx, stack);
    infl__free(ctx, d.vert);
    infl__free(ctx, d.twin);
    infl__free(ctx, d.len);
    return st;
}
