/* gen_matrices KIND VERTICES_PER_SIDE SEED OUT.mtx — test matrices of the
   project's kind for the Cholesky benchmark (standalone; no library needed).
   KIND: p1     P1 Laplacian + 1e-3 mass on a jittered square grid, each square
                split along a random diagonal (unstructured-like 2D mesh);
         membrane  3 unknowns per vertex: edge-spring membrane stiffness
                k (d d^T + 0.05 I) on a jittered torus (closed 3D surface), + 1e-3 I.
   Vertices are numbered in random order. Lower triangle, symmetric. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t gen_state;
static double gen_uniform(void) {
    gen_state = gen_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(gen_state >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct { int32_t r, c; double v; } gen_entry;
static gen_entry *gen_e;
static size_t gen_n, gen_cap;
static void gen_add(int32_t r, int32_t c, double v) {
    if (r < c) { int32_t t = r; r = c; c = t; }
    if (gen_n == gen_cap) {
        gen_cap = gen_cap ? 2 * gen_cap : 1 << 20;
        gen_e = (gen_entry *)realloc(gen_e, gen_cap * sizeof *gen_e);
        if (!gen_e) exit(1);
    }
    gen_e[gen_n].r = r;
    gen_e[gen_n].c = c;
    gen_e[gen_n].v = v;
    gen_n++;
}
static int gen_cmp(const void *x, const void *y) {
    const gen_entry *a = (const gen_entry *)x, *b = (const gen_entry *)y;
    if (a->c != b->c) return a->c < b->c ? -1 : 1;
    if (a->r != b->r) return a->r < b->r ? -1 : 1;
    return 0;
}

int main(int argc, char **argv) {
    int k, membrane, i, j, t, nv, dof;
    int32_t *lab;
    double *pos;
    FILE *f;
    size_t p, w;
    if (argc != 5) {
        fprintf(stderr, "usage: %s p1|membrane VERTICES_PER_SIDE SEED OUT.mtx\n", argv[0]);
        return 2;
    }
    membrane = !strcmp(argv[1], "membrane");
    k = atoi(argv[2]);
    gen_state = (uint64_t)atoll(argv[3]) * 2654435761ULL + 1;
    if (k < 3) return 2;
    nv = k * k;
    dof = membrane ? 3 : 1;
    lab = (int32_t *)malloc(sizeof(int32_t) * (size_t)nv);
    pos = (double *)malloc(sizeof(double) * 3 * (size_t)nv);
    for (i = 0; i < nv; i++) lab[i] = i;
    for (i = nv - 1; i > 0; i--) {
        int r = (int)(gen_uniform() * (i + 1)), tmp = lab[i];
        if (r > i) r = i;
        lab[i] = lab[r];
        lab[r] = tmp;
    }
    for (j = 0; j < k; j++)
        for (i = 0; i < k; i++) {
            double u = i + 0.35 * (gen_uniform() - 0.5), v = j + 0.35 * (gen_uniform() - 0.5);
            double *x = pos + 3 * (size_t)(j * k + i);
            if (membrane) { /* torus, R = 3, r = 1 */
                double a = 2 * M_PI * u / k, b = 2 * M_PI * v / k;
                x[0] = (3 + cos(b)) * cos(a);
                x[1] = (3 + cos(b)) * sin(a);
                x[2] = sin(b);
            } else {
                x[0] = u / k;
                x[1] = v / k;
                x[2] = 0;
            }
        }
    /* quads (periodic on the torus) */
    for (j = 0; j < (membrane ? k : k - 1); j++)
        for (i = 0; i < (membrane ? k : k - 1); i++) {
            int q[4] = {j * k + i, j * k + (i + 1) % k, ((j + 1) % k) * k + (i + 1) % k, ((j + 1) % k) * k + i};
            int tri[2][3];
            if (gen_uniform() < 0.5) {
                int a0[3] = {q[0], q[1], q[2]}, a1[3] = {q[0], q[2], q[3]};
                memcpy(tri[0], a0, sizeof a0);
                memcpy(tri[1], a1, sizeof a1);
            } else {
                int a0[3] = {q[0], q[1], q[3]}, a1[3] = {q[1], q[2], q[3]};
                memcpy(tri[0], a0, sizeof a0);
                memcpy(tri[1], a1, sizeof a1);
            }
            for (t = 0; t < 2; t++) {
                int e;
                for (e = 0; e < 3; e++) {
                    int va = tri[t][e], vb = tri[t][(e + 1) % 3], vc = tri[t][(e + 2) % 3];
                    const double *pa = pos + 3 * (size_t)va, *pb = pos + 3 * (size_t)vb, *pc = pos + 3 * (size_t)vc;
                    double d[3], ea[3], eb[3], len2 = 0, cot, cr[3], crn, dt;
                    int x, y;
                    for (x = 0; x < 3; x++) {
                        d[x] = pb[x] - pa[x];
                        ea[x] = pa[x] - pc[x];
                        eb[x] = pb[x] - pc[x];
                        len2 += d[x] * d[x];
                    }
                    cr[0] = ea[1] * eb[2] - ea[2] * eb[1];
                    cr[1] = ea[2] * eb[0] - ea[0] * eb[2];
                    cr[2] = ea[0] * eb[1] - ea[1] * eb[0];
                    crn = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
                    dt = ea[0] * eb[0] + ea[1] * eb[1] + ea[2] * eb[2];
                    cot = dt / crn; /* cotangent of the angle at vc */
                    if (!membrane) {
                        double wgt = 0.5 * fabs(cot) + 1e-3;
                        int32_t A = lab[va], B = lab[vb];
                        gen_add(A, B, -wgt);
                        gen_add(A, A, wgt);
                        gen_add(B, B, wgt);
                    } else {
                        double kk = 1.0;
                        for (x = 0; x < 3; x++)
                            for (y = 0; y < 3; y++) {
                                double v = kk * (d[x] * d[y] / len2 + (x == y ? 0.05 : 0.0));
                                int32_t A = 3 * lab[va] + x, B = 3 * lab[vb] + y, Ay = 3 * lab[va] + y, Bx = 3 * lab[vb] + x;
                                if (A >= Ay) gen_add(A, Ay, v);
                                if (Bx >= B) gen_add(Bx, B, v);
                                gen_add(A, B, -v);
                            }
                    }
                }
            }
        }
    for (i = 0; i < nv * dof; i++) gen_add(i, i, 1e-2);
    qsort(gen_e, gen_n, sizeof *gen_e, gen_cmp);
    for (p = 0, w = 0; p < gen_n; p++) {
        if (w > 0 && gen_e[w - 1].r == gen_e[p].r && gen_e[w - 1].c == gen_e[p].c) gen_e[w - 1].v += gen_e[p].v;
        else gen_e[w++] = gen_e[p];
    }
    f = fopen(argv[4], "w");
    if (!f) return 1;
    fprintf(f, "%%%%MatrixMarket matrix coordinate real symmetric\n%d %d %zu\n", nv * dof, nv * dof, w);
    for (p = 0; p < w; p++) fprintf(f, "%d %d %.17g\n", gen_e[p].r + 1, gen_e[p].c + 1, gen_e[p].v);
    fclose(f);
    return 0;
}
