/* sim — gathering the element gradients and Hessians into the global vectors.

   Every element (triangle, sheet) couples three vertices; its 9x9 Hessian is six 3x3
   vertex blocks (a, b), a >= b. Contributions are gathered, not scattered: each global
   vertex block (R, C), R >= C, has the list of element blocks that land on it (in
   element order), and its 9 (diagonal: 6) entries are summed from that list with
   compensated sums, each block by one thread. One index per source block instead of one
   per entry, and the 9 sums of a block are independent (instruction-level parallelism).
   The sums run in element order, so the result is bitwise that of one list per entry.
   The gradient is gathered the same way per vertex (3 components per source).

   Element Hessian storage (45 doubles, block order): diagonal blocks (a, a) hold their
   lower triangle (c >= d) row by row, 6 values; off-diagonal blocks (a > b) hold the
   full 3x3 block H[3a + c][3b + d] row by row, 9 values:
     (0,0) 0..5 | (1,0) 6..14 | (1,1) 15..20 | (2,0) 21..29 | (2,1) 30..38 | (2,2) 39..44 */
#include "sim.h"
#include <string.h>

/* local block (a >= b) -> its offset in the element's 45 values, and its number 0..5 */
static const int infl__simasm_block_offset[3][3] = { { 0, -1, -1 }, { 6, 15, -1 }, { 21, 30, 39 } };
static inline int infl__simasm_block_id(int a, int b) { return a * (a + 1) / 2 + b; }

/* The element's Hessian into block order: mult (hm - ps vh) with hm the membrane's 9x9
   (row-major, only row >= column read) and, for an air triangle (ps = pressure * sheet
   sign), vh the signed tetrahedron's Hessian (volume.c), taken from x here: zero diagonal
   blocks, and d^2 V / dx_p dx_q = -[x_r]_x / 6 for (p, q, r) cyclic (its transpose for
   anticyclic). The same numbers as building vh in full and subtracting it entry by entry. */
static void infl__simasm_pack_element(const double *hm, const double *x, int air, double ps, double mult, double *h) {
    for (int a = 0; a < 3; a++)
        for (int b = 0; b <= a; b++) {
            const double *blk = hm + 9 * (3 * a) + 3 * b; /* H[3a][3b] */
            if (a == b) {
                for (int c = 0; c < 3; c++)
                    for (int d = 0; d <= c; d++) *h++ = mult * blk[9 * c + d]; /* (vh's diagonal blocks are 0) */
                continue;
            }
            /* lower block (a, b): (p, q) = (b, a) cyclic when a = b + 1, else (a, b) = (2, 0)
               is cyclic itself; r is the third vertex */
            const double *xr = x + 3 * (3 - a - b);
            double m[9] = { 0, -xr[2], xr[1], xr[2], 0, -xr[0], -xr[1], xr[0], 0 }; /* [x_r]_x */
            int transposed = a == b + 1;
            for (int c = 0; c < 3; c++)
                for (int d = 0; d < 3; d++) {
                    double v = blk[9 * c + d];
                    if (air) v -= ps * (-(transposed ? m[3 * d + c] : m[3 * c + d]) / 6.0);
                    *h++ = mult * v;
                }
        }
}

/* Knuth's TwoSum: the exact rounding error of s + x without a branch (the same error as
   the Neumaier branch of infl__sd_ksum_add, so the same sums) */
static inline void infl__simasm_add(double *sum, double *comp, double x) {
    double t = *sum + x, z = t - *sum;
    *comp += (*sum - (t - z)) + (x - z);
    *sum = t;
}

typedef struct infl__simasm_job {
    const int64_t *ptr, *src, *out;
    const double *values;
    double *dest;
} infl__simasm_job;

/* Hessian blocks [begin, end): src = 4 * (element offset) + 2 * diagonal + transposed
   (a diagonal block has 6 values, an off-diagonal one 9) */
static void infl__simasm_hessian_range(void *user, int64_t begin, int64_t end, int worker) {
    (void)worker;
    const infl__simasm_job *job = (const infl__simasm_job *)user;
    for (int64_t b = begin; b < end; b++) {
        double sum[9] = { 0 }, comp[9] = { 0 };
        for (int64_t k = job->ptr[b]; k < job->ptr[b + 1]; k++) {
            int64_t s = job->src[k];
            const double *v = job->values + (s >> 2);
            if (s & 1)
                for (int c = 0; c < 3; c++)
                    for (int d = 0; d < 3; d++) infl__simasm_add(&sum[3 * c + d], &comp[3 * c + d], v[3 * d + c]);
            else
                for (int i = 0, m = s & 2 ? 6 : 9; i < m; i++) infl__simasm_add(&sum[i], &comp[i], v[i]);
        }
        const int64_t *out = job->out + 9 * b;
        for (int i = 0; i < 9; i++)
            if (out[i] >= 0) job->dest[out[i]] = sum[i] + comp[i];
    }
}

/* gradient per vertex [begin, end): src = element * 9 + 3 * local vertex */
static void infl__simasm_gradient_range(void *user, int64_t begin, int64_t end, int worker) {
    (void)worker;
    const infl__simasm_job *job = (const infl__simasm_job *)user;
    for (int64_t r = begin; r < end; r++) {
        double sum[3] = { 0 }, comp[3] = { 0 };
        for (int64_t k = job->ptr[r]; k < job->ptr[r + 1]; k++) {
            const double *v = job->values + job->src[k];
            for (int c = 0; c < 3; c++) infl__simasm_add(&sum[c], &comp[c], v[c]);
        }
        for (int c = 0; c < 3; c++) job->dest[3 * r + c] = sum[c] + comp[c];
    }
}

/* reduced vertex of element el, local vertex a */
static inline int32_t infl__simasm_vertex(const infl__sim_energy *e, int64_t el, int a) {
    const infl__sim_sheet *s = e->sheet;
    int64_t t = e->params.mirror ? el : el >> 1;
    int sheet = e->params.mirror ? 0 : (int)(el & 1);
    return s->reduced[sheet][s->triangles[3 * t + a]];
}

/* per reduced vertex, the list of (element * 9 + 3 * local vertex), in element order */
static infl_status infl__simasm_build_gradient(infl__sim_energy *e) {
    infl_ctx *ctx = e->ctx;
    int64_t ne = e->num_elements, nr = e->sheet->num_reduced;
    e->grad_ptr = INFL__NEW(ctx, int64_t, (size_t)nr + 1);
    e->grad_src = INFL__NEW(ctx, int64_t, 3 * (size_t)(ne > 0 ? ne : 1));
    int64_t *cursor = INFL__NEW(ctx, int64_t, (size_t)nr + 1);
    if (!e->grad_ptr || !e->grad_src || !cursor) {
        infl__free(ctx, cursor);
        return infl__no_memory(ctx, "sheet energy");
    }
    for (int64_t el = 0; el < ne; el++)
        for (int a = 0; a < 3; a++) e->grad_ptr[infl__simasm_vertex(e, el, a) + 1]++;
    for (int64_t r = 0; r < nr; r++) e->grad_ptr[r + 1] += e->grad_ptr[r];
    memcpy(cursor, e->grad_ptr, sizeof(int64_t) * (size_t)(nr + 1));
    for (int64_t el = 0; el < ne; el++)
        for (int a = 0; a < 3; a++) e->grad_src[cursor[infl__simasm_vertex(e, el, a)]++] = 9 * el + 3 * a;
    infl__free(ctx, cursor);
    return INFL_OK;
}

static void infl__simasm_gather_gradient(infl__sim_energy *e, double *grad) {
    infl__simasm_job job = { e->grad_ptr, e->grad_src, NULL, e->elem_grad, grad };
    infl__parallel_for(e->ctx, e->sheet->num_reduced, 512, infl__simasm_gradient_range, &job);
}

/* block column C of the vertex-block pattern holds the diagonal block (C, C) (rows sorted:
   it comes first); a vertex without elements has none */
static int infl__simasm_has_diag(const infl_sparse *bpat, int32_t C) {
    int64_t q0 = bpat->col_ptr[C];
    return bpat->col_ptr[C + 1] > q0 && bpat->row_index[q0] == C;
}

/* The fixed Hessian pattern over the free variables and the block gather lists. The
   vertex blocks (R, C), R >= C, of all elements come first (a pattern over the reduced
   vertices); the scalar lower pattern follows from it: column (C, d) holds the free rows
   of block (C, C) at or below d, then the free rows of every block (R, C), R > C, in
   order; a free variable of a vertex without elements keeps its diagonal entry. */
static infl_status infl__simasm_build_hessian(infl__sim_energy *e) {
    infl_ctx *ctx = e->ctx;
    int64_t ne = e->num_elements;
    int32_t nr = e->sheet->num_reduced, nf = e->num_free;
    const int32_t *fi = e->free_index;
    infl_status st = INFL_OK;
    int32_t *rows = NULL, *cols = NULL;
    int64_t *bslot = NULL, *bout = NULL, *cursor = NULL, *renum = NULL;
    infl_sparse bpat, *h = &e->hessian;
    memset(&bpat, 0, sizeof bpat);
    rows = INFL__NEW(ctx, int32_t, 6 * (size_t)ne + 1);
    cols = INFL__NEW(ctx, int32_t, 6 * (size_t)ne + 1);
    bslot = INFL__NEW(ctx, int64_t, 6 * (size_t)ne + 1);
    if (!rows || !cols || !bslot) { st = infl__no_memory(ctx, "Hessian pattern"); goto done; }
    /* the vertex-block pattern: block number of each element block */
    int64_t n = 0;
    for (int64_t el = 0; el < ne; el++) {
        int32_t r[3];
        for (int a = 0; a < 3; a++) r[a] = infl__simasm_vertex(e, el, a);
        if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: triangle %lld repeats a vertex",
                             (long long)(e->params.mirror ? el : el >> 1));
            goto done;
        }
        for (int a = 0; a < 3; a++)
            for (int b = 0; b <= a; b++, n++) {
                rows[n] = r[a];
                cols[n] = r[b];
            }
    }
    st = infl_sparse_pattern_from_triplets(ctx, nr, nr, 6 * ne, rows, cols, 1, &bpat, bslot);
    if (st != INFL_OK) goto done;
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    rows = cols = NULL;
    int64_t nblocks = bpat.col_ptr[nr];
    /* scalar column counts */
    memset(h, 0, sizeof *h);
    h->num_rows = h->num_cols = nf;
    h->symmetric = 1;
    h->col_ptr = INFL__NEW(ctx, int64_t, (size_t)nf + 1);
    if (!h->col_ptr) { st = infl__no_memory(ctx, "Hessian pattern"); goto done; }
    e->have_pattern = 1;
    int64_t norphan = 0; /* free variables without elements: their diagonal alone */
    for (int32_t C = 0; C < nr; C++) {
        int64_t q0 = bpat.col_ptr[C], q1 = bpat.col_ptr[C + 1];
        int has_diag = infl__simasm_has_diag(&bpat, C);
        int64_t below = 0;
        for (int64_t q = q0 + has_diag; q < q1; q++)
            for (int c = 0; c < 3; c++) below += fi[3 * (int64_t)bpat.row_index[q] + c] >= 0;
        for (int d = 0; d < 3; d++) {
            int32_t j = fi[3 * (int64_t)C + d];
            if (j < 0) continue;
            int64_t cnt = below + 1; /* the diagonal */
            if (has_diag)
                for (int c = d + 1; c < 3; c++) cnt += fi[3 * (int64_t)C + c] >= 0;
            else
                norphan++;
            h->col_ptr[j + 1] = cnt;
        }
    }
    for (int32_t j = 0; j < nf; j++) h->col_ptr[j + 1] += h->col_ptr[j];
    int64_t nnz = h->col_ptr[nf];
    h->row_index = INFL__NEW(ctx, int32_t, (size_t)nnz + 1);
    h->values = INFL__NEW(ctx, double, (size_t)nnz + 1);
    bout = INFL__NEW(ctx, int64_t, 9 * (size_t)nblocks + 1);
    renum = INFL__NEW(ctx, int64_t, (size_t)nblocks + 1);
    e->hess_orphans = norphan;
    e->hess_orphan = INFL__NEW(ctx, int64_t, (size_t)norphan + 1);
    if (!h->row_index || !h->values || !bout || !renum || !e->hess_orphan) {
        st = infl__no_memory(ctx, "Hessian pattern");
        goto done;
    }
    for (int64_t i = 0; i < 9 * nblocks; i++) bout[i] = -1;
    /* rows and the output position of every free block entry, column by column; the
       diagonals of free variables without elements are zeroed at each gather */
    norphan = 0;
    for (int32_t C = 0; C < nr; C++) {
        int64_t q0 = bpat.col_ptr[C], q1 = bpat.col_ptr[C + 1];
        int has_diag = infl__simasm_has_diag(&bpat, C);
        for (int d = 0; d < 3; d++) {
            int32_t j = fi[3 * (int64_t)C + d];
            if (j < 0) continue;
            int64_t pos = h->col_ptr[j];
            if (!has_diag) {
                h->row_index[pos] = j;
                e->hess_orphan[norphan++] = pos;
                continue;
            }
            for (int64_t q = q0; q < q1; q++) {
                int32_t R = bpat.row_index[q];
                for (int c = R == C ? d : 0; c < 3; c++) {
                    int32_t i = fi[3 * (int64_t)R + c];
                    if (i < 0) continue;
                    h->row_index[pos] = i;
                    bout[9 * q + (R == C ? c * (c + 1) / 2 + d : 3 * c + d)] = pos++;
                }
            }
        }
    }
    /* live blocks (some entry free), renumbered in order; their source lists */
    int64_t nlive = 0;
    for (int64_t b = 0; b < nblocks; b++) {
        int live = 0;
        for (int i = 0; i < 9; i++) live |= bout[9 * b + i] >= 0;
        renum[b] = live ? nlive : -1;
        if (live) {
            memmove(bout + 9 * nlive, bout + 9 * b, 9 * sizeof(int64_t));
            nlive++;
        }
    }
    e->hess_blocks = nlive;
    e->hess_out = bout;
    bout = NULL;
    e->hess_ptr = INFL__NEW(ctx, int64_t, (size_t)nlive + 1);
    cursor = INFL__NEW(ctx, int64_t, (size_t)nlive + 1);
    if (!e->hess_ptr || !cursor) { st = infl__no_memory(ctx, "Hessian gather"); goto done; }
    for (int64_t k = 0; k < 6 * ne; k++)
        if (renum[bslot[k]] >= 0) e->hess_ptr[renum[bslot[k]] + 1]++;
    for (int64_t b = 0; b < nlive; b++) e->hess_ptr[b + 1] += e->hess_ptr[b];
    e->hess_src = INFL__NEW(ctx, int64_t, (size_t)e->hess_ptr[nlive] + 1);
    if (!e->hess_src) { st = infl__no_memory(ctx, "Hessian gather"); goto done; }
    memcpy(cursor, e->hess_ptr, sizeof(int64_t) * (size_t)(nlive + 1));
    for (int64_t el = 0; el < ne; el++) {
        int32_t r[3];
        for (int a = 0; a < 3; a++) r[a] = infl__simasm_vertex(e, el, a);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b <= a; b++) {
                int64_t blk = renum[bslot[6 * el + infl__simasm_block_id(a, b)]];
                if (blk < 0) continue;
                int transposed = a != b && r[a] < r[b];
                e->hess_src[cursor[blk]++] = 4 * (45 * el + infl__simasm_block_offset[a][b]) + 2 * (a == b) + transposed;
            }
    }
done:
    infl_sparse_free(ctx, &bpat);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, bslot);
    infl__free(ctx, bout);
    infl__free(ctx, cursor);
    infl__free(ctx, renum);
    return st;
}

static void infl__simasm_gather_hessian(infl__sim_energy *e) {
    infl__simasm_job job = { e->hess_ptr, e->hess_src, e->hess_out, e->elem_hess, e->hessian.values };
    infl__parallel_for(e->ctx, e->hess_blocks, 256, infl__simasm_hessian_range, &job);
    for (int64_t i = 0; i < e->hess_orphans; i++) e->hessian.values[e->hess_orphan[i]] = 0;
}
