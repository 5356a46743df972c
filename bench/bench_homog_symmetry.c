/* bench_homog_symmetry: the measurements of doc/homogenization.md ("The benchmark cosine cell:
   an unstable planar state") on a mirrored cosine cell: exact mirror symmetry of the mesh,
   equivariance of the Hessian, symmetry of the planar (sheet-symmetric) equilibrium, the lowest
   eigenpairs of its pinned u block (symmetry classes, where they live, the energy along the
   lowest), the mirror-symmetric equilibrium, and the unrestricted Newton solve from the state
   perturbed along the mode. Internal API (homog.h). One JSON object per line.
   Usage: bench_homog_symmetry [--params A] [--resolution R] [--modes K] */
#include "../inflatable.h"
#include "../inflatable_impl/homog/homog.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct { double x, y; int32_t i; } bhs_key;
static int bhs_cmp(const void *a, const void *b) {
    const bhs_key *p = a, *q = b;
    if (p->x != q->x) return p->x < q->x ? -1 : 1;
    return p->y < q->y ? -1 : p->y > q->y;
}

typedef struct bhs {
    infl__homog_cell c;
    int32_t *nmap[2]; /* node maps of the mirrors x -> -x, y -> -y */
} bhs;

/* y = M v (u vectors): mirror ax flips that component and maps the nodes */
static void bhs_mirror(const bhs *b, int ax, const double *v, double *y) {
    int32_t n;
    for (n = 0; n < b->c.nu; n++) {
        int32_t m = b->nmap[ax][n];
        y[3 * m] = v[3 * n] * (ax == 0 ? -1 : 1);
        y[3 * m + 1] = v[3 * n + 1] * (ax == 1 ? -1 : 1);
        y[3 * m + 2] = v[3 * n + 2];
    }
}
/* the exchange of the sheets */
static void bhs_sheets(const bhs *b, const double *v, double *y) {
    int32_t i, nv = b->c.nv;
    for (i = 0; i < nv; i++) {
        int32_t t = b->c.node_of[i], s = b->c.node_of[nv + i];
        y[3 * s] = v[3 * t]; y[3 * s + 1] = v[3 * t + 1]; y[3 * s + 2] = -v[3 * t + 2];
        y[3 * t] = v[3 * s]; y[3 * t + 1] = v[3 * s + 1]; y[3 * t + 2] = -v[3 * s + 2];
    }
}
static void bhs_detrans(const bhs *b, double *v) {
    double t[3] = {0, 0, 0};
    int32_t n;
    int k;
    for (n = 0; n < b->c.nu; n++)
        for (k = 0; k < 3; k++) t[k] += v[3 * n + k];
    for (n = 0; n < b->c.nu; n++)
        for (k = 0; k < 3; k++) v[3 * n + k] -= t[k] / b->c.nu;
}
static double bhs_dot(const double *a, const double *b, int32_t n) {
    double s = 0;
    int32_t i;
    for (i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}
/* max |M u - u| modulo translations; with project, x <- (x + M x) / 2 */
static double bhs_asym(const bhs *b, int ax, double *x, int project) {
    int32_t i, nu3 = 3 * b->c.nu;
    double *v = malloc(sizeof(double) * (size_t)nu3), m = 0;
    bhs_mirror(b, ax, x, v);
    for (i = 0; i < nu3; i++) v[i] -= x[i];
    bhs_detrans(b, v);
    for (i = 0; i < nu3; i++) {
        if (fabs(v[i]) > m) m = fabs(v[i]);
        if (project) x[i] += 0.5 * v[i];
    }
    free(v);
    return m;
}
/* parity <M z, z> / <z, z> of z modulo translations; op 0, 1 mirrors, 2 sheets */
static double bhs_parity(const bhs *b, int op, const double *v) {
    int32_t nu3 = 3 * b->c.nu;
    double *z = malloc(sizeof(double) * (size_t)nu3), *w = malloc(sizeof(double) * (size_t)nu3), p;
    memcpy(z, v, sizeof(double) * (size_t)nu3);
    bhs_detrans(b, z);
    if (op < 2) bhs_mirror(b, op, z, w);
    else bhs_sheets(b, z, w);
    bhs_detrans(b, w);
    p = bhs_dot(w, z, nu3) / bhs_dot(z, z, nu3);
    free(z);
    free(w);
    return p;
}

int main(int argc, char **argv) {
    double a = 0.18367346938775508, res = 25, p[3] = {0, 0, 0}, *x, *xs, *v, *w, *ev = NULL, lam0 = 0;
    int modes = 3, i, ax, k;
    int32_t j, nu3, bad[2] = {0, 0};
    infl_ctx *ctx = NULL;
    infl_cell_mesh mesh;
    bhs b;
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    infl__homog_hess hs;
    bhs_key *keys;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--params") == 0 && i + 1 < argc) infl_parse_double(argv[++i], &a);
        else if (strcmp(argv[i], "--resolution") == 0 && i + 1 < argc) infl_parse_double(argv[++i], &res);
        else if (strcmp(argv[i], "--modes") == 0 && i + 1 < argc) modes = atoi(argv[++i]);
    }
    if (modes < 1 || modes > 8) modes = 3;
    p[0] = a;
    memset(&b, 0, sizeof b);
    if (infl_ctx_create(&ctx, NULL) ||
        infl_pattern_cell_mesh(ctx, infl_pattern_family_find("cosine"), p, 5.0, 1.0 / res, &mesh) ||
        infl__homog_cell_init(ctx, &b.c, &mesh, 5.0, 6.0 * (0.3 * 5 / (300 * 0.075)))) {
        printf("{\"bench\":\"homog_symmetry\",\"error\":\"%s\"}\n", ctx ? infl_ctx_message(ctx) : "context");
        return 1;
    }
    nu3 = 3 * b.c.nu;
    /* 1. the mesh: exact mirror images of the vertices (bitwise), fused flags */
    keys = malloc(sizeof *keys * (size_t)mesh.num_vertices);
    for (j = 0; j < mesh.num_vertices; j++) {
        keys[j].x = mesh.rest_positions[2 * j];
        keys[j].y = mesh.rest_positions[2 * j + 1];
        keys[j].i = j;
    }
    qsort(keys, (size_t)mesh.num_vertices, sizeof *keys, bhs_cmp);
    for (ax = 0; ax < 2; ax++) {
        b.nmap[ax] = malloc(sizeof(int32_t) * (size_t)b.c.nu);
        for (j = 0; j < mesh.num_vertices; j++) {
            bhs_key q = {ax == 0 ? -mesh.rest_positions[2 * j] : mesh.rest_positions[2 * j],
                         ax == 1 ? -mesh.rest_positions[2 * j + 1] : mesh.rest_positions[2 * j + 1], -1};
            bhs_key *r = bsearch(&q, keys, (size_t)mesh.num_vertices, sizeof q, bhs_cmp);
            int s;
            if (!r || mesh.fused[r->i] != mesh.fused[j]) { bad[ax]++; continue; }
            for (s = 0; s < 2; s++) b.nmap[ax][b.c.node_of[s * b.c.nv + j]] = b.c.node_of[s * b.c.nv + r->i];
        }
    }
    free(keys);
    if (bad[0] || bad[1]) {
        printf("{\"bench\":\"homog_symmetry\",\"case\":\"mesh\",\"n\":%d,\"vertices_without_image\":[%d,%d]}\n", (int)b.c.nv,
               (int)bad[0], (int)bad[1]);
        return 1;
    }
    x = calloc((size_t)b.c.nvars, sizeof(double));
    xs = calloc((size_t)b.c.nvars, sizeof(double));
    v = calloc((size_t)b.c.nvars, sizeof(double));
    w = calloc((size_t)b.c.nvars, sizeof(double));
    /* 2. the planar stage as infl_homogenize_mesh runs it */
    infl__homog_cell_start_inflated(ctx, &b.c, x, 0.5);
    memset(&so, 0, sizeof so);
    so.fixed_macro[INFL__HOMOG_KAPPA] = so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
    so.top_bottom_symmetric = 1;
    so.grad_tol = 1e-10;
    so.max_iterations = 200;
    infl__homog_solve(ctx, &b.c, x, &so, &si);
    /* the mirror-symmetric equilibrium: one Newton step, then the projection onto both mirrors */
    memcpy(xs, x, sizeof(double) * (size_t)b.c.nvars);
    {
        infl__homog_solve_opts s1 = so;
        infl__homog_solve_info i1;
        int steps;
        s1.max_iterations = 1;
        for (steps = 0; steps < 300; steps++) {
            bhs_asym(&b, 0, xs, 1);
            bhs_asym(&b, 1, xs, 1);
            xs[nu3 + INFL__HOMOG_S3] = 0.0;
            infl__homog_solve(ctx, &b.c, xs, &s1, &i1);
            if (i1.converged) break;
        }
        /* Hessian equivariance at that state, for a random vector */
        {
            double *r = malloc(sizeof(double) * (size_t)nu3), *hr = malloc(sizeof(double) * (size_t)nu3);
            double *mr = malloc(sizeof(double) * (size_t)nu3), *hmr = malloc(sizeof(double) * (size_t)nu3);
            double *mhr = malloc(sizeof(double) * (size_t)nu3), eq[3];
            hs.hum = b.c.hum_buf;
            infl__homog_cell_energy(&b.c, xs, NULL, &hs);
            srand(1);
            for (j = 0; j < nu3; j++) r[j] = rand() / (double)RAND_MAX - 0.5;
            infl_sparse_matvec(&b.c.huu, r, hr);
            for (k = 0; k < 3; k++) {
                double num = 0, den = 0;
                if (k < 2) bhs_mirror(&b, k, r, mr); else bhs_sheets(&b, r, mr);
                infl_sparse_matvec(&b.c.huu, mr, hmr);
                if (k < 2) bhs_mirror(&b, k, hr, mhr); else bhs_sheets(&b, hr, mhr);
                for (j = 0; j < nu3; j++) { num += (hmr[j] - mhr[j]) * (hmr[j] - mhr[j]); den += hr[j] * hr[j]; }
                eq[k] = sqrt(num / den);
            }
            printf("{\"bench\":\"homog_symmetry\",\"case\":\"symmetry\",\"A\":%.17g,\"resolution\":%g,\"n\":%d,"
                   "\"mesh_vertices_without_mirror_image\":[0,0],\"hessian_equivariance\":{\"mirror_x\":%.3g,\"mirror_y\":%.3g,"
                   "\"sheets\":%.3g},\"planar_stage\":{\"iterations\":%d,\"energy\":%.15g,\"s\":[%.9f,%.9f],"
                   "\"asymmetry_x\":%.3g,\"asymmetry_y\":%.3g},\"mirror_symmetric_equilibrium\":{\"converged\":%d,"
                   "\"energy\":%.15g,\"s\":[%.9f,%.9f]}}\n",
                   a, res, (int)b.c.nv, eq[0], eq[1], eq[2], si.iterations, si.energy, x[nu3], x[nu3 + 1], bhs_asym(&b, 0, x, 0),
                   bhs_asym(&b, 1, x, 0), i1.converged, i1.energy, xs[nu3], xs[nu3 + 1]);
            free(r); free(hr); free(mr); free(hmr); free(mhr);
        }
    }
    /* 3. the lowest eigenpairs of the pinned u block at both states (inverse iteration, deflation) */
    for (k = 0; k < 2; k++) {
        const double *xk = k == 0 ? x : xs;
        double scale = 0.0, shift = 0.0;
        int t, m, it;
        infl__homog_cell_energy(&b.c, xk, NULL, &hs);
        infl__homog_apply_pin(&b.c, &hs);
        for (j = 0; j < nu3; j++) scale += fabs(b.c.huu.values[b.c.huu.col_ptr[j]]);
        scale /= nu3;
        for (t = 0; t < 30; t++) {
            shift = t == 0 ? 0.0 : 1e-10 * pow(4.0, t - 1) * scale;
            if (infl__homog_factor(ctx, &b.c, 1.5 * shift) == INFL_OK) break;
        }
        free(ev);
        ev = calloc((size_t)modes * (size_t)nu3, sizeof(double));
        for (m = 0; m < modes; m++) {
            double *e = ev + (size_t)m * nu3, l = 0, nn;
            for (j = 0; j < nu3; j++) e[j] = rand() / (double)RAND_MAX - 0.5;
            for (it = 0; it <= 150; it++) {
                int q;
                for (q = 0; q < m; q++) {
                    double d = bhs_dot(ev + (size_t)q * nu3, e, nu3);
                    for (j = 0; j < nu3; j++) e[j] -= d * ev[(size_t)q * nu3 + j];
                }
                for (j = 3 * b.c.pin_node; j < 3 * b.c.pin_node + 3; j++) e[j] = 0;
                nn = sqrt(bhs_dot(e, e, nu3));
                for (j = 0; j < nu3; j++) e[j] /= nn;
                if (it == 150) break;
                infl__homog_chol_solve(ctx, &b.c, 1, e, e);
            }
            infl_sparse_matvec(&b.c.huu, e, w);
            l = bhs_dot(e, w, nu3);
            if (m == 0 && k == 0) lam0 = l;
            {
                /* where: wrinkled / taut triangles touched, fused share, relative in-plane vs common height */
                double amp[3] = {0, 0, 0}, fused = 0, tot = 0, rel = 0, com = 0;
                int32_t tt;
                for (j = 0; j < b.c.nv; j++) {
                    int32_t na = b.c.node_of[j], nb = b.c.node_of[b.c.nv + j];
                    double a2 = bhs_dot(e + 3 * na, e + 3 * na, 3) + (na != nb ? bhs_dot(e + 3 * nb, e + 3 * nb, 3) : 0.0);
                    tot += a2;
                    if (b.c.fused[j]) fused += a2;
                    if (na != nb) {
                        rel += 0.5 * ((e[3 * na] - e[3 * nb]) * (e[3 * na] - e[3 * nb]) + (e[3 * na + 1] - e[3 * nb + 1]) * (e[3 * na + 1] - e[3 * nb + 1]));
                        com += 0.5 * (e[3 * na + 2] + e[3 * nb + 2]) * (e[3 * na + 2] + e[3 * nb + 2]);
                    }
                }
                for (tt = 0; tt < b.c.nt; tt++) {
                    int s;
                    for (s = 0; s < 2; s++) {
                        double pos[9], f0[3], f1[3], cc[3], dp[3], a2 = 0;
                        const double *di = b.c.tri_dinv + 4 * tt;
                        int q, d, state;
                        for (q = 0; q < 3; q++) {
                            int32_t vtx = b.c.tris[3 * tt + q], n = b.c.node_of[s * b.c.nv + vtx];
                            const double *R = b.c.rest + 2 * vtx;
                            pos[3 * q] = xk[nu3] * R[0] + xk[nu3 + 2] * R[1] + xk[3 * n];
                            pos[3 * q + 1] = xk[nu3 + 2] * R[0] + xk[nu3 + 1] * R[1] + xk[3 * n + 1];
                            pos[3 * q + 2] = xk[3 * n + 2];
                            a2 += bhs_dot(e + 3 * n, e + 3 * n, 3);
                        }
                        for (d = 0; d < 3; d++) {
                            double e1 = pos[3 + d] - pos[d], e2 = pos[6 + d] - pos[d];
                            f0[d] = e1 * di[0] + e2 * di[2];
                            f1[d] = e1 * di[1] + e2 * di[3];
                        }
                        cc[0] = bhs_dot(f0, f0, 3); cc[1] = bhs_dot(f0, f1, 3); cc[2] = bhs_dot(f1, f1, 3);
                        infl__homog_psi(cc, dp, &state);
                        amp[state] += a2;
                    }
                }
                printf("{\"bench\":\"homog_symmetry\",\"case\":\"mode\",\"state\":\"%s\",\"n\":%d,\"index\":%d,\"eigenvalue\":%.6g,"
                       "\"relative\":%.4g,\"parity_mirror_x\":%.4f,\"parity_mirror_y\":%.4f,\"parity_sheets\":%.4f,"
                       "\"share_slack\":%.3f,\"share_wrinkled\":%.3f,\"share_taut\":%.3f,\"share_fused\":%.3f,"
                       "\"share_relative_in_plane\":%.3f,\"share_common_height\":%.3f}\n",
                       k == 0 ? "planar_stage" : "mirror_symmetric", (int)b.c.nv, m, l, l / scale, bhs_parity(&b, 0, e),
                       bhs_parity(&b, 1, e), bhs_parity(&b, 2, e), amp[0] / (amp[0] + amp[1] + amp[2]),
                       amp[1] / (amp[0] + amp[1] + amp[2]), amp[2] / (amp[0] + amp[1] + amp[2]), fused / tot, rel / tot, com / tot);
            }
        }
        if (k == 0) memcpy(v, ev, sizeof(double) * (size_t)nu3); /* the lowest mode of the planar stage */
    }
    /* 4. energy along the lowest mode, and Newton (no sheet symmetry, kappa held) from x + 0.01 v */
    {
        double e0 = infl__homog_cell_energy(&b.c, x, NULL, NULL), c2[3], eps[3] = {1e-4, 1e-3, 1e-2}, *xp = w;
        for (k = 0; k < 3; k++) {
            double ep, em;
            memcpy(xp, x, sizeof(double) * (size_t)b.c.nvars);
            for (j = 0; j < nu3; j++) xp[j] += eps[k] * v[j];
            ep = infl__homog_cell_energy(&b.c, xp, NULL, NULL);
            for (j = 0; j < nu3; j++) xp[j] -= 2 * eps[k] * v[j];
            em = infl__homog_cell_energy(&b.c, xp, NULL, NULL);
            c2[k] = (ep + em - 2 * e0) / (eps[k] * eps[k]);
        }
        memcpy(xp, x, sizeof(double) * (size_t)b.c.nvars);
        for (j = 0; j < nu3; j++) xp[j] += 1e-2 * v[j];
        so.top_bottom_symmetric = 0;
        so.max_iterations = 500;
        infl__homog_solve(ctx, &b.c, xp, &so, &si);
        {
            double zmax = 0, zm = 0, lam;
            for (j = 0; j < b.c.nv; j++) zm += 0.5 * (xp[3 * b.c.node_of[j] + 2] + xp[3 * b.c.node_of[b.c.nv + j] + 2]) / b.c.nv;
            for (j = 0; j < b.c.nv; j++) {
                double z = 0.5 * (xp[3 * b.c.node_of[j] + 2] + xp[3 * b.c.node_of[b.c.nv + j] + 2]) - zm;
                if (fabs(z) > zmax) zmax = fabs(z);
            }
            infl__homog_unstable_mode(ctx, &b.c, xp, &lam, v);
            printf("{\"bench\":\"homog_symmetry\",\"case\":\"escape\",\"n\":%d,\"eigenvalue\":%.6g,\"second_difference\":[%.6g,%.6g,%.6g],"
                   "\"newton_iterations\":%d,\"converged\":%d,\"energy_before\":%.15g,\"energy_after\":%.15g,\"s_after\":[%.9f,%.9f],"
                   "\"sheet_symmetric_after\":%d,\"mid_surface_height_max\":%.4g,\"asymmetry_x_after\":%.3g,\"asymmetry_y_after\":%.3g,"
                   "\"lowest_eigenvalue_after\":%.3g}\n",
                   (int)b.c.nv, lam0, c2[0], c2[1], c2[2], si.iterations, si.converged, e0, si.energy, xp[nu3], xp[nu3 + 1],
                   infl__homog_is_symmetric(&b.c, xp), zmax, bhs_asym(&b, 0, xp, 0), bhs_asym(&b, 1, xp, 0), lam);
        }
    }
    free(ev); free(x); free(xs); free(v); free(w);
    free(b.nmap[0]); free(b.nmap[1]);
    infl__homog_cell_free(ctx, &b.c);
    infl_cell_mesh_free(ctx, &mesh);
    infl_ctx_destroy(ctx);
    return 0;
}
