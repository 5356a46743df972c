/* sim — Newton on a patch of the sheet (the tail of the channel sheets).

   On the channel sheets the last Newton iterations settle the compressed outline seam:
   after the global shape has converged, 95-100% of every step lies within 15 mm of the
   outline and moves a few dozen wrinkled/slack elements between tension states per step
   (doc/simulation.md). Each of those steps costs a factorization of the whole sheet.
   When the residual force is concentrated, the same Newton driver runs on a patch: the
   vertices carrying the bulk of |g|^2, grown by a few rings of neighbours, free; every
   other variable held; only the elements touching the patch evaluated (the potential
   of the others is constant, so the patch energy decreases exactly as the total does).
   The patch sheet keeps the global variable numbering, so it works on x in place. */
#include "sim.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct infl__simloc_key { double value; int32_t vertex; } infl__simloc_key;

static int infl__simloc_key_desc(const void *pa, const void *pb) {
    const infl__simloc_key *a = (const infl__simloc_key *)pa, *b = (const infl__simloc_key *)pb;
    if (a->value != b->value) return a->value < b->value ? 1 : -1;
    return (a->vertex > b->vertex) - (a->vertex < b->vertex);
}

/* Patch of s: the triangles with a vertex in `in`, their vertices renumbered, the global
   reduced numbering kept (num_reduced as s). */
static infl_status infl__simloc_patch_sheet(infl_ctx *ctx, const infl__sim_sheet *s, const uint8_t *in,
                                            int32_t *local, infl__sim_sheet *out) {
    memset(out, 0, sizeof *out);
    int32_t nt = 0, nv = 0;
    for (int32_t v = 0; v < s->num_vertices; v++) local[v] = -1;
    for (int32_t t = 0; t < s->num_triangles; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        if (!(in[tri[0]] || in[tri[1]] || in[tri[2]])) continue;
        nt++;
        for (int a = 0; a < 3; a++)
            if (local[tri[a]] < 0) local[tri[a]] = nv++;
    }
    out->num_vertices = nv;
    out->num_triangles = nt;
    out->num_reduced = s->num_reduced;
    out->rest = INFL__NEW(ctx, double, 2 * (size_t)nv);
    out->triangles = INFL__NEW(ctx, int32_t, 3 * (size_t)nt);
    out->fused = INFL__NEW(ctx, uint8_t, (size_t)nv);
    out->boundary = INFL__NEW(ctx, uint8_t, (size_t)nv);
    out->wall = INFL__NEW(ctx, uint8_t, (size_t)nt);
    out->reduced[0] = INFL__NEW(ctx, int32_t, (size_t)nv);
    out->reduced[1] = INFL__NEW(ctx, int32_t, (size_t)nv);
    out->grad_lambda = INFL__NEW(ctx, double, 6 * (size_t)nt);
    out->area = INFL__NEW(ctx, double, (size_t)nt);
    if (!out->rest || !out->triangles || !out->fused || !out->boundary || !out->wall || !out->reduced[0] ||
        !out->reduced[1] || !out->grad_lambda || !out->area) {
        infl__sim_sheet_free(ctx, out);
        return infl__no_memory(ctx, "Newton patch");
    }
    for (int32_t v = 0; v < s->num_vertices; v++) {
        int32_t u = local[v];
        if (u < 0) continue;
        out->rest[2 * u] = s->rest[2 * v];
        out->rest[2 * u + 1] = s->rest[2 * v + 1];
        out->fused[u] = s->fused[v];
        out->boundary[u] = s->boundary[v];
        out->reduced[0][u] = s->reduced[0][v];
        out->reduced[1][u] = s->reduced[1][v];
    }
    int32_t k = 0;
    for (int32_t t = 0; t < s->num_triangles; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        if (!(in[tri[0]] || in[tri[1]] || in[tri[2]])) continue;
        for (int a = 0; a < 3; a++) out->triangles[3 * k + a] = local[tri[a]];
        out->wall[k] = s->wall[t];
        memcpy(out->grad_lambda + 6 * (int64_t)k, s->grad_lambda + 6 * (int64_t)t, 6 * sizeof(double));
        out->area[k] = s->area[t];
        out->total_area += s->area[t];
        k++;
    }
    return INFL_OK;
}

/* One patch solve at x (gradient g of e at x). *did = 0 when the residual is not
   concentrated (the patch would exceed max_fraction of the vertices); otherwise x holds the
   patch solution (energy never higher) and *did = 1. tol_abs: the patch's force norm target. */
infl_status infl__sim_local_solve(infl__sim_energy *e, double *x, const double *g, const infl__sim_local_opts *lo,
                                  double tol_abs, infl__sim_newton_stats *patch_stats, int32_t *patch_vertices,
                                  int *did) {
    infl_ctx *ctx = e->ctx;
    const infl__sim_sheet *s = e->sheet;
    int32_t nv = s->num_vertices;
    int64_t nvar = 3 * (int64_t)s->num_reduced;
    *did = 0;
    *patch_vertices = 0;
    memset(patch_stats, 0, sizeof *patch_stats);
    if (e->fit_coef) return INFL_OK; /* springs: not supported on patches */
    infl__simloc_key *key = INFL__NEW(ctx, infl__simloc_key, (size_t)nv);
    uint8_t *in = INFL__NEW(ctx, uint8_t, (size_t)nv), *next = INFL__NEW(ctx, uint8_t, (size_t)nv);
    int32_t *local = INFL__NEW(ctx, int32_t, (size_t)nv);
    uint8_t *fixed = INFL__NEW(ctx, uint8_t, (size_t)nvar);
    infl__sim_sheet patch;
    memset(&patch, 0, sizeof patch);
    infl__sim_energy pe;
    memset(&pe, 0, sizeof pe);
    infl_status st = INFL_OK;
    if (!key || !in || !next || !local || !fixed) { st = infl__no_memory(ctx, "Newton patch"); goto done; }
    /* per-vertex squared force (the convergence norm's weights) */
    double total = 0;
    for (int32_t v = 0; v < nv; v++) {
        double sum = 0;
        for (int sh = 0; sh < 2; sh++) {
            if (sh == 1 && s->fused[v]) break;
            for (int c = 0; c < 3; c++) {
                int64_t i = 3 * (int64_t)s->reduced[sh][v] + c;
                if (e->free_index[i] < 0) continue;
                sum += (e->norm_weight ? e->norm_weight[i] : 1.0) * g[i] * g[i];
            }
        }
        key[v].value = sum;
        key[v].vertex = v;
        total += sum;
    }
    if (!(total > 0)) goto done;
    /* only vertices above tau can be picked: those below sum to at most nv tau = half of
       the smallest remainder 1 - share, so the largest ones reach the share first (the
       same selection as sorting all, at a fraction of the sort) */
    double tau = (1 - fmax(lo->share, lo->share_fallback)) * total / (2.0 * nv);
    int32_t nkey = 0;
    for (int32_t v = 0; v < nv; v++)
        if (key[v].value >= tau) key[nkey++] = key[v];
    qsort(key, (size_t)nkey, sizeof *key, infl__simloc_key_desc);
    /* the seed share: lo->share, or lo->share_fallback when that patch is too large (on the
       28k channel sheet 99% of |g|^2 makes the better patches; on the 128k sheet such a patch
       spans most of the seam and only 90% fits, within max_fraction_fallback: larger 90%
       patches there did not converge in 50 iterations and turned the patches off) */
    int32_t count = 0;
    double limit = lo->max_fraction;
    for (int attempt = 0; attempt < 2; attempt++) {
        double share = attempt == 0 ? lo->share : lo->share_fallback;
        if (attempt == 1 && !(share > 0 && share < lo->share)) break;
        memset(in, 0, (size_t)nv);
        double acc = 0;
        for (int32_t i = 0; i < nkey && acc < share * total; i++) {
            in[key[i].vertex] = 1;
            acc += key[i].value;
        }
        /* grow by rings of neighbours */
        for (int r = 0; r < lo->rings; r++) {
            memcpy(next, in, (size_t)nv);
            for (int32_t t = 0; t < s->num_triangles; t++) {
                const int32_t *tri = s->triangles + 3 * t;
                if (in[tri[0]] || in[tri[1]] || in[tri[2]]) next[tri[0]] = next[tri[1]] = next[tri[2]] = 1;
            }
            memcpy(in, next, (size_t)nv);
        }
        count = 0;
        for (int32_t v = 0; v < nv; v++) count += in[v];
        limit = attempt == 0 ? lo->max_fraction : lo->max_fraction_fallback;
        if (count <= limit * nv) break;
    }
    *patch_vertices = count;
    if (count > limit * nv) goto done;
    st = infl__simloc_patch_sheet(ctx, s, in, local, &patch);
    if (st != INFL_OK) goto done;
    /* free: the globally free variables of patch vertices */
    memset(fixed, 1, (size_t)nvar);
    for (int32_t v = 0; v < nv; v++) {
        if (!in[v]) continue;
        for (int sh = 0; sh < 2; sh++)
            for (int c = 0; c < 3; c++) {
                int64_t i = 3 * (int64_t)s->reduced[sh][v] + c;
                if (e->free_index[i] >= 0) fixed[i] = 0;
            }
    }
    st = infl__sim_energy_init(ctx, &pe, &patch, &e->params, fixed);
    if (st != INFL_OK) goto done;
    if (pe.num_free == 0) goto done;
    infl__sim_newton_opts no = { lo->max_iter, 1, 0, lo->negative_curvature, 0 };
    /* AMD alone: the patches are strips along the seam, where nested dissection (which AUTO
       also computes, serially) does not win (on the 128k channel sheet AUTO picked AMD
       for all but two patches) */
    infl__sim_newton_cg_opts co = { lo->cg_max_iter, 0, 0, 0, tol_abs, NULL, 1, INFL_ORDER_AMD };
    /* the patch driver works on x in place; it accepts only energy decreases */
    st = infl__sim_newton_cg(&pe, x, &no, &co, patch_stats);
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK; /* a failed patch is a (smaller) decrease, still valid */
    if (st != INFL_OK) goto done;
    *did = 1;
done:
    infl__sim_energy_free(&pe);
    infl__sim_sheet_free(ctx, &patch);
    infl__free(ctx, key);
    infl__free(ctx, in);
    infl__free(ctx, next);
    infl__free(ctx, local);
    infl__free(ctx, fixed);
    return st;
}
