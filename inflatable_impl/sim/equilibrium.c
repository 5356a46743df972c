/* sim — equilibrium of the inflation potential: Newton's method with a shifted
   Cholesky for indefinite Hessians (inverse-design-reference §1.5: tau <- max(4 tau,
   beta), beta persisting and decaying), Armijo backtracking, a gradient fallback;
   plus the automatic start (tube-shaped bump) and the rigid-motion pins. */
#include "sim.h"
#include <math.h>
#include <string.h>

/* ---- automatic start: top +z, bottom -z, shaped like the circular tube of the local
   channel half-width D (flat distance to the nearest fused vertex d, D the largest d
   reached by steepest ascent): z = bump * R sin(pi d / (2 D)), R = 2 D / pi. */
typedef struct infl__sim_heap { int32_t *node; double *key; int32_t *pos; int32_t size; } infl__sim_heap;

static void infl__sim_heap_swap(infl__sim_heap *h, int32_t i, int32_t j) {
    int32_t a = h->node[i], b = h->node[j];
    h->node[i] = b; h->node[j] = a;
    h->pos[b] = i; h->pos[a] = j;
}
static void infl__sim_heap_up(infl__sim_heap *h, int32_t i) {
    while (i > 0) {
        int32_t p = (i - 1) / 2;
        if (h->key[h->node[p]] <= h->key[h->node[i]]) break;
        infl__sim_heap_swap(h, i, p);
        i = p;
    }
}
static void infl__sim_heap_down(infl__sim_heap *h, int32_t i) {
    for (;;) {
        int32_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < h->size && h->key[h->node[l]] < h->key[h->node[m]]) m = l;
        if (r < h->size && h->key[h->node[r]] < h->key[h->node[m]]) m = r;
        if (m == i) break;
        infl__sim_heap_swap(h, i, m);
        i = m;
    }
}

static int infl__sim_desc_cmp_key(const double *key, int32_t a, int32_t b) {
    return (key[a] < key[b]) - (key[a] > key[b]);
}

/* In-plane positions of the tube model: a flat distance d from the wall maps to the lateral
   offset R (1 - cos(d / R)), so the in-plane Jacobian contracts by c = sin(d / R) along the
   direction n of grad d. Least squares  sum_T A_T |grad u - (I - (1 - c) n n^T)|^2  (one
   scalar P1 Laplacian solve per coordinate), recentred on the rest centroid. */
static infl_status infl__sim_contracted_plane(infl_ctx *ctx, const infl__sim_sheet *s, const double *dist,
                                              const double *half, double *plane) {
    int32_t nv = s->num_vertices, nt = s->num_triangles;
    int64_t count = 9 * (int64_t)nt;
    int32_t *rows = INFL__NEW(ctx, int32_t, (size_t)count), *cols = INFL__NEW(ctx, int32_t, (size_t)count);
    double *vals = INFL__NEW(ctx, double, (size_t)count), *rhs = INFL__NEW(ctx, double, 2 * (size_t)nv);
    infl_sparse lap;
    memset(&lap, 0, sizeof lap);
    infl_cholesky *chol = NULL;
    infl_status st = INFL_OK;
    if (!rows || !cols || !vals || !rhs) { st = infl__no_memory(ctx, "initial state"); goto done; }
    for (int32_t t = 0; t < nt; t++) {
        const int32_t *tri = s->triangles + 3 * t;
        const double *g = s->grad_lambda + 6 * t;
        double area = s->area[t];
        double gd[2] = { 0, 0 }, dc = 0, hc = 0;
        for (int a = 0; a < 3; a++) {
            double d = isfinite(dist[tri[a]]) ? dist[tri[a]] : 0;
            gd[0] += g[a] * d;
            gd[1] += g[3 + a] * d;
            dc += d / 3;
            hc += half[tri[a]] / 3;
        }
        double len = hypot(gd[0], gd[1]), m[4] = { 1, 0, 0, 1 };
        if (len > 1e-12 && hc > 0) {
            double n0 = gd[0] / len, n1 = gd[1] / len;
            double r = 2 * hc / INFL__SIM_PI;
            double c = sin(fmin(dc / r, 0.5 * INFL__SIM_PI));
            m[0] -= (1 - c) * n0 * n0;
            m[1] -= (1 - c) * n0 * n1;
            m[2] -= (1 - c) * n1 * n0;
            m[3] -= (1 - c) * n1 * n1;
        }
        for (int a = 0; a < 3; a++) {
            for (int b = 0; b < 3; b++) {
                int64_t k = 9 * (int64_t)t + 3 * a + b;
                rows[k] = tri[a];
                cols[k] = tri[b];
                /* symmetric storage: each unordered pair once (the other order gets 0) */
                vals[k] = tri[a] >= tri[b] ? area * (g[a] * g[b] + g[3 + a] * g[3 + b]) : 0;
            }
            rhs[tri[a]] += area * (g[a] * m[0] + g[3 + a] * m[1]);
            rhs[nv + tri[a]] += area * (g[a] * m[2] + g[3 + a] * m[3]);
        }
    }
    st = infl_sparse_from_triplets(ctx, nv, nv, count, rows, cols, vals, 1, &lap);
    if (st != INFL_OK) goto done;
    st = infl_cholesky_analyze(ctx, &lap, NULL, &chol);
    if (st != INFL_OK) goto done;
    {
        double dmean = 0;
        for (int32_t j = 0; j < nv; j++) dmean += lap.values[lap.col_ptr[j]] / nv;
        st = infl_cholesky_factor(ctx, chol, &lap, 1e-9 * dmean); /* removes the translations */
        if (st != INFL_OK) goto done;
    }
    st = infl_cholesky_solve(ctx, chol, 2, rhs, rhs);
    if (st != INFL_OK) goto done;
    {
        double mean[2] = { 0, 0 }, rest_mean[2] = { 0, 0 };
        for (int32_t v = 0; v < nv; v++)
            for (int c = 0; c < 2; c++) {
                mean[c] += rhs[c * (int64_t)nv + v] / nv;
                rest_mean[c] += s->rest[2 * v + c] / nv;
            }
        for (int32_t v = 0; v < nv; v++)
            for (int c = 0; c < 2; c++) plane[2 * v + c] = rhs[c * (int64_t)nv + v] - mean[c] + rest_mean[c];
        for (int64_t i = 0; i < 2 * (int64_t)nv; i++)
            if (!isfinite(plane[i])) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "simulate: start state not finite"); goto done; }
    }
done:
    if (chol) infl_cholesky_free(ctx, chol);
    infl_sparse_free(ctx, &lap);
    infl__free(ctx, rows);
    infl__free(ctx, cols);
    infl__free(ctx, vals);
    infl__free(ctx, rhs);
    return st;
}

infl_status infl__sim_initial_bump(infl_ctx *ctx, const infl__sim_sheet *s, double scale, int contract, double *x,
                                   double *mean_width) {
    int32_t nv = s->num_vertices, nt = s->num_triangles;
    int64_t *adj_ptr = INFL__NEW(ctx, int64_t, (size_t)nv + 1);
    int32_t *adj = INFL__NEW(ctx, int32_t, 6 * (size_t)nt);
    double *dist = INFL__NEW(ctx, double, nv);
    double *half = INFL__NEW(ctx, double, nv);
    int32_t *node = INFL__NEW(ctx, int32_t, nv), *pos = INFL__NEW(ctx, int32_t, nv);
    infl_status st = INFL_OK;
    if (!adj_ptr || !adj || !dist || !half || !node || !pos) { st = infl__no_memory(ctx, "initial state"); goto done; }
    for (int32_t t = 0; t < nt; t++)
        for (int i = 0; i < 3; i++) adj_ptr[s->triangles[3 * t + i] + 1] += 2;
    for (int32_t v = 0; v < nv; v++) adj_ptr[v + 1] += adj_ptr[v];
    for (int32_t v = 0; v < nv; v++) pos[v] = (int32_t)adj_ptr[v]; /* cursor */
    for (int32_t t = 0; t < nt; t++)
        for (int i = 0; i < 3; i++) {
            int32_t a = s->triangles[3 * t + i];
            adj[pos[a]++] = s->triangles[3 * t + (i + 1) % 3];
            adj[pos[a]++] = s->triangles[3 * t + (i + 2) % 3];
        }
    /* Dijkstra from the fused vertices over rest edge lengths */
    infl__sim_heap h = { node, dist, pos, 0 };
    for (int32_t v = 0; v < nv; v++) {
        dist[v] = s->fused[v] ? 0 : INFINITY;
        pos[v] = -1;
    }
    for (int32_t v = 0; v < nv; v++) {
        node[h.size] = v;
        pos[v] = h.size++;
        infl__sim_heap_up(&h, pos[v]);
    }
    while (h.size > 0) {
        int32_t v = node[0];
        infl__sim_heap_swap(&h, 0, h.size - 1);
        h.size--;
        pos[v] = -2;
        if (h.size > 0) infl__sim_heap_down(&h, 0);
        if (!isfinite(dist[v])) continue;
        for (int64_t k = adj_ptr[v]; k < adj_ptr[v + 1]; k++) {
            int32_t w = adj[k];
            if (pos[w] < 0) continue;
            double dx = s->rest[2 * w] - s->rest[2 * v], dy = s->rest[2 * w + 1] - s->rest[2 * v + 1];
            double nd = dist[v] + sqrt(dx * dx + dy * dy);
            if (nd < dist[w]) {
                dist[w] = nd;
                infl__sim_heap_up(&h, pos[w]);
            }
        }
    }
    /* half-width by steepest ascent, vertices in decreasing distance (simple insertion
       into a sorted index list via a heap-free sort) */
    for (int32_t v = 0; v < nv; v++) node[v] = v;
    /* heapsort node[] by decreasing dist */
    {
        int32_t n = nv;
        for (int32_t i = n / 2 - 1; i >= 0; i--) {
            int32_t r = i;
            for (;;) {
                int32_t c = 2 * r + 1;
                if (c >= n) break;
                if (c + 1 < n && infl__sim_desc_cmp_key(dist, node[c + 1], node[c]) > 0) c++;
                if (infl__sim_desc_cmp_key(dist, node[c], node[r]) <= 0) break;
                int32_t tmp = node[c]; node[c] = node[r]; node[r] = tmp;
                r = c;
            }
        }
        for (int32_t end = n - 1; end > 0; end--) {
            int32_t tmp = node[0]; node[0] = node[end]; node[end] = tmp;
            int32_t r = 0;
            for (;;) {
                int32_t c = 2 * r + 1;
                if (c >= end) break;
                if (c + 1 < end && infl__sim_desc_cmp_key(dist, node[c + 1], node[c]) > 0) c++;
                if (infl__sim_desc_cmp_key(dist, node[c], node[r]) <= 0) break;
                tmp = node[c]; node[c] = node[r]; node[r] = tmp;
                r = c;
            }
        }
    }
    /* node[] is now in increasing "desc order" = decreasing distance */
    for (int32_t i = 0; i < nv; i++) {
        int32_t v = node[i];
        double best = dist[v];
        int32_t up = -1;
        for (int64_t k = adj_ptr[v]; k < adj_ptr[v + 1]; k++)
            if (dist[adj[k]] > best) { best = dist[adj[k]]; up = adj[k]; }
        half[v] = up >= 0 ? half[up] : dist[v];
        if (!isfinite(half[v])) half[v] = 0;
    }
    if (mean_width) {
        double sum = 0;
        int32_t cnt = 0;
        for (int32_t v = 0; v < nv; v++)
            if (!s->fused[v] && half[v] > 0) { sum += half[v]; cnt++; }
        *mean_width = cnt > 0 ? 2 * sum / cnt : 0;
    }
    double *plane = NULL;
    if (contract) {
        plane = INFL__NEW(ctx, double, 2 * (size_t)nv);
        if (!plane) { st = infl__no_memory(ctx, "initial state"); goto done; }
        st = infl__sim_contracted_plane(ctx, s, dist, half, plane);
        if (st != INFL_OK) { infl__free(ctx, plane); goto done; }
    }
    for (int32_t v = 0; v < nv; v++) {
        double z = 0;
        if (!s->fused[v] && half[v] > 0 && isfinite(dist[v])) {
            double r = 2 * half[v] / INFL__SIM_PI;
            z = scale * r * sin(0.5 * INFL__SIM_PI * fmin(dist[v] / half[v], 1.0));
        }
        for (int sheet = 0; sheet < 2; sheet++) {
            double *p = x + 3 * (int64_t)s->reduced[sheet][v];
            p[0] = plane ? plane[2 * v] : s->rest[2 * v];
            p[1] = plane ? plane[2 * v + 1] : s->rest[2 * v + 1];
            p[2] = s->fused[v] ? 0 : (sheet == 0 ? z : -z);
        }
    }
    infl__free(ctx, plane);
done:
    infl__free(ctx, adj_ptr);
    infl__free(ctx, adj);
    infl__free(ctx, dist);
    infl__free(ctx, half);
    infl__free(ctx, node);
    infl__free(ctx, pos);
    return st;
}

/* Six pins removing rigid motions: c (closest to the centroid) in x, y, z; p (far from c
   along x) in y and z; q (farthest from the line cp) in z. All on the top sheet. */
void infl__sim_rigid_pins(const infl__sim_sheet *s, const double *x, uint8_t *fixed) {
    (void)x;
    int32_t nv = s->num_vertices;
    double cx = 0, cy = 0;
    for (int32_t v = 0; v < nv; v++) { cx += s->rest[2 * v]; cy += s->rest[2 * v + 1]; }
    cx /= nv;
    cy /= nv;
    int32_t c = 0, p = -1, q = -1;
    double best = INFINITY;
    for (int32_t v = 0; v < nv; v++) {
        double d = hypot(s->rest[2 * v] - cx, s->rest[2 * v + 1] - cy);
        if (d < best) { best = d; c = v; }
    }
    double X0 = s->rest[2 * c], Y0 = s->rest[2 * c + 1];
    best = -INFINITY;
    for (int32_t v = 0; v < nv; v++) {
        double score = fabs(s->rest[2 * v] - X0) - 2 * fabs(s->rest[2 * v + 1] - Y0);
        if (v != c && fabs(s->rest[2 * v] - X0) > 0 && score > best) { best = score; p = v; }
    }
    if (p < 0) p = c == 0 ? 1 : 0;
    double ex = s->rest[2 * p] - X0, ey = s->rest[2 * p + 1] - Y0;
    best = -1;
    for (int32_t v = 0; v < nv; v++) {
        double area = fabs(ex * (s->rest[2 * v + 1] - Y0) - ey * (s->rest[2 * v] - X0));
        if (area > best) { best = area; q = v; }
    }
    int64_t rc = 3 * (int64_t)s->reduced[0][c], rp = 3 * (int64_t)s->reduced[0][p], rq = 3 * (int64_t)s->reduced[0][q];
    fixed[rc] = fixed[rc + 1] = fixed[rc + 2] = 1;
    fixed[rp + 1] = fixed[rp + 2] = 1;
    fixed[rq + 2] = 1;
}


#ifdef INFL__SIM_TRACE
/* trace diagnostics (developer build only): where the accepted step moves, how many
   elements switched tension state, the mirror asymmetry of the iterate (meaningless in
   mirror mode, where the bottom copies are only set after Newton) */
static void infl__sim_trace_step(const infl__sim_energy *e, const double *x, const double *dx, double alpha,
                                 int8_t *prev_state, int first) {
    const infl__sim_sheet *s = e->sheet;
    int32_t nv = s->num_vertices;
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int32_t v = 0; v < nv; v++) {
        xmin = fmin(xmin, s->rest[2 * v]); xmax = fmax(xmax, s->rest[2 * v]);
        ymin = fmin(ymin, s->rest[2 * v + 1]); ymax = fmax(ymax, s->rest[2 * v + 1]);
    }
    double band[3] = { 0, 0, 0 }, inplane = 0, normal = 0, big = 0, asym = 0;
    int32_t bigv = 0;
    for (int32_t v = 0; v < nv; v++) {
        double bd = fmin(fmin(s->rest[2 * v] - xmin, xmax - s->rest[2 * v]), fmin(s->rest[2 * v + 1] - ymin, ymax - s->rest[2 * v + 1]));
        int b = bd < 15 ? 0 : bd < 30 ? 1 : 2;
        for (int sh = 0; sh < 2; sh++) {
            if (sh == 1 && s->fused[v]) break;
            const double *d = dx + 3 * (int64_t)s->reduced[sh][v];
            double d2 = alpha * alpha * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            band[b] += d2;
            inplane += alpha * alpha * (d[0] * d[0] + d[1] * d[1]);
            normal += alpha * alpha * d[2] * d[2];
            if (d2 > big) { big = d2; bigv = v; }
        }
        if (!s->fused[v]) {
            const double *a = x + 3 * (int64_t)s->reduced[0][v], *c = x + 3 * (int64_t)s->reduced[1][v];
            asym = fmax(asym, fmax(fmax(fabs(a[0] - c[0]), fabs(a[1] - c[1])), fabs(a[2] + c[2])));
        }
    }
    int64_t flips = 0, count[3] = { 0, 0, 0 }, bandc[3][3] = { { 0 } };
    for (int64_t el = 0; el < e->num_elements; el++) {
        int st = e->elem_state[el];
        if (st >= 0 && st < 3) count[st]++;
        if (st >= 0 && st < 3 && el < s->num_triangles) {
            int32_t v0 = s->triangles[3 * el];
            double bd = fmin(fmin(s->rest[2 * v0] - xmin, xmax - s->rest[2 * v0]), fmin(s->rest[2 * v0 + 1] - ymin, ymax - s->rest[2 * v0 + 1]));
            bandc[bd < 15 ? 0 : bd < 30 ? 1 : 2][st]++;
        }
        if (!first && st != prev_state[el]) flips++;
        prev_state[el] = (int8_t)st;
    }
    double tot = band[0] + band[1] + band[2];
    fprintf(stderr, "   step |dx| %.3e max %.3e at (%.1f, %.1f)%s  share edge<15 %.2f 15-30 %.2f in %.2f  z %.2f  flips %lld  "
            "slack %lld wrinkled %lld taut %lld  asym %.2e\n", sqrt(tot), sqrt(big), s->rest[2 * bigv], s->rest[2 * bigv + 1],
            s->fused[bigv] ? " fused" : "", band[0] / tot, band[1] / tot, band[2] / tot, normal / (inplane + normal),
            (long long)flips, (long long)count[0], (long long)count[1], (long long)count[2], asym);
    fprintf(stderr, "   states by band (slack/wrinkled/taut): edge<15 %lld/%lld/%lld  15-30 %lld/%lld/%lld  in %lld/%lld/%lld\n",
            (long long)bandc[0][0], (long long)bandc[0][1], (long long)bandc[0][2], (long long)bandc[1][0], (long long)bandc[1][1],
            (long long)bandc[1][2], (long long)bandc[2][0], (long long)bandc[2][1], (long long)bandc[2][2]);
}
#endif

/* ---- Newton */
/* (the loops below visit the free variables only, in increasing order: a patch solve's
   driver works in the whole sheet's numbering, where most variables are held) */
static double infl__sim_free_dot(const infl__sim_energy *e, const double *a, const double *b) {
    infl__sd_ksum s = { 0, 0 };
    for (int32_t j = 0; j < e->num_free; j++) {
        int64_t i = e->free_var[j];
        infl__sd_ksum_add(&s, a[i] * b[i]);
    }
    return infl__sd_ksum_value(&s);
}

/* the convergence norm of a force vector (weighted in mirror mode: the full model's norm) */
static double infl__sim_force_norm(const infl__sim_energy *e, const double *a) {
    if (!e->norm_weight) return sqrt(infl__sim_free_dot(e, a, a));
    infl__sd_ksum s = { 0, 0 };
    for (int32_t j = 0; j < e->num_free; j++) {
        int64_t i = e->free_var[j];
        infl__sd_ksum_add(&s, e->norm_weight[i] * a[i] * a[i]);
    }
    return sqrt(infl__sd_ksum_value(&s));
}

infl_status infl__sim_newton(infl__sim_energy *e, double *x, const infl__sim_newton_opts *opts,
                             infl__sim_newton_stats *stats) {
    return infl__sim_newton_cg(e, x, opts, NULL, stats);
}

infl_status infl__sim_newton_cg(infl__sim_energy *e, double *x, const infl__sim_newton_opts *opts,
                                const infl__sim_newton_cg_opts *cg, infl__sim_newton_stats *stats) {
    infl_ctx *ctx = e->ctx;
    infl__sim_newton_cg_opts cgo = { 0, 0, 0, 0, 0, NULL, 0, 0 };
    if (cg) cgo = *cg;
    int64_t nvar = 3 * (int64_t)e->sheet->num_reduced;
    int32_t nf = e->num_free;
    memset(stats, 0, sizeof *stats);
    double *g = INFL__NEW(ctx, double, (size_t)nvar);
    double *gext = INFL__NEW(ctx, double, (size_t)nvar);
    double *xt = (double *)infl__alloc(ctx, sizeof(double) * (size_t)(nvar > 0 ? nvar : 1));
    double *step = INFL__NEW(ctx, double, (size_t)nvar);
    double *rhs = INFL__NEW(ctx, double, (size_t)(nf > 0 ? nf : 1));
    int use_cg = cgo.cg_max_iter > 0 || cgo.reuse_max_iter > 0;
    double *cg_d = use_cg ? INFL__NEW(ctx, double, (size_t)(nf > 0 ? nf : 1)) : NULL;
    double *cg_work = use_cg ? INFL__NEW(ctx, double, 4 * (size_t)(nf > 0 ? nf : 1)) : NULL;
    int have_factor = 0;
    double cg_rtol = cgo.cg_rtol > 0 ? cgo.cg_rtol : 1e-3;
    double cg_radius = cgo.cg_radius > 0 ? cgo.cg_radius : 10;
    infl_cholesky *chol = NULL;
    infl_status st = INFL_OK;
#ifdef INFL__SIM_TRACE
    int8_t *trace_state = NULL;
#endif
    if (!g || !gext || !xt || !step || !rhs || (use_cg && (!cg_d || !cg_work))) { st = infl__no_memory(ctx, "Newton"); goto done; }
    memcpy(xt, x, sizeof(double) * (size_t)nvar); /* trial points change the free variables only */
    if (nf == 0) { stats->converged = 1; stats->energy = infl__sim_energy_eval(e, x, NULL); goto done; }
    /* force scale: pressure and weight forces at the start */
    {
        infl__sim_energy ext = *e;
        ext.params.k = 0;
        (void)infl__sim_energy_eval(&ext, x, gext);
    }
    double force_scale = infl__sim_force_norm(e, gext);
    if (!(force_scale > 0)) force_scale = 1;
    double gtol = cgo.abs_tolerance > 0 ? cgo.abs_tolerance : opts->tolerance * force_scale;
    /* A volume above that of a sphere whose surface is both sheets stretched tenfold each way
       (isoperimetric: V <= S^1.5 / (6 sqrt(pi)), S = 2 * 100 * rest area) means the sheet
       inflates without bound: the pressure is above the neo-Hookean membrane's limit pressure
       (p w / (E t) between 0.56 and 0.67 on a sheet of 10 mm channels, doc/simulation.md) and
       the potential falls to -infinity. Newton stops there instead of running on. */
    double volume_bound, edge_scale;
    {
        double area = 0;
        for (int32_t t = 0; t < e->sheet->num_triangles; t++) area += e->sheet->area[t];
        volume_bound = pow(200 * area, 1.5) / (6 * sqrt(INFL__SIM_PI));
        /* the edge of an equilateral triangle of the mean area: a saddle escape's first move */
        edge_scale = e->sheet->num_triangles > 0 ? sqrt(4 * area / e->sheet->num_triangles / sqrt(3.0)) : 1;
    }
    int local_fail = 0, local_off = 0, hess_current = 0, patch_stall = 0;
    /* saddle check: last_pd = the last factorization succeeded unshifted (at the damping level
       <= 1e-8); verify = this iterate passed the gradient test and is being checked */
    int last_pd = 0, verify = 0;
    infl__sim_local_opts local_cur;
    memset(&local_cur, 0, sizeof local_cur);
    if (cgo.local) local_cur = *cgo.local;
    double patch_best = INFINITY;
    double beta = 1e-4, beta_min = 1e-10, tau = 0, lm = 0;
    int gd_fallbacks = 0;
    double last_alpha = 0;
    double prev_shift = 0; /* shift of the last successful factorization */
    double t_start = infl__seconds();
    double energy = infl__sim_energy_eval(e, x, g);
    if (!isfinite(energy)) { st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "simulate: energy at the start is not finite"); goto done; }
    for (int it = 0;; it++) {
        double gnorm = infl__sim_force_norm(e, g);
        stats->gradient_rel = gnorm / force_scale;
        stats->energy = energy;
        stats->iterations = it;
        if (opts->verbose)
            fprintf(stderr, "newton %3d  E %.12e  |g|/F %.3e  tau %.2e lm %.2e alpha %.3g  failed %d  %.2f s\n", it, energy,
                    gnorm / force_scale, tau, lm, last_alpha, stats->failed_factorizations, infl__seconds() - t_start);
        if (!(gnorm == gnorm)) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "simulate: NaN gradient"); goto done; }
        verify = 0;
        if (gnorm <= gtol) {
            if (!opts->saddle_check || last_pd) { stats->converged = 1; break; }
            verify = 1; /* one more factorization at this point decides */
        }
        if (fabs(e->volume) > volume_bound) { stats->unbounded = 1; break; }
        if (it >= opts->max_iter) {
            stats->converged = verify; /* (the gradient test holds; stability unknown) */
            break;
        }
        int patch_window = cgo.local && it > 0 && gnorm / force_scale < cgo.local->trigger &&
                           gnorm / force_scale >= cgo.local->trigger_low;
        if (patch_window && !local_off) {
            /* progress monitor: patches stop after 25 iterations in a row in the patch window that
               have not halved the best force norm seen there (a patch of a few chattering elements can otherwise
               cycle with the global step: the global step disturbs it, the patch restores it) */
            if (gnorm <= 0.5 * patch_best) {
                patch_best = gnorm;
                patch_stall = 0;
            } else if (++patch_stall >= 25) {
                local_off = 1;
            }
            patch_best = fmin(patch_best, gnorm);
        }
        if (patch_window && !local_off) { /* (the monitor may just have turned the patches off) */
            /* the residual may sit on a few elements (the seam): Newton on that patch first */
            int did = 0;
            int32_t pv = 0;
            infl__sim_newton_stats ps;
            double tp = infl__seconds();
            st = infl__sim_local_solve(e, x, g, &local_cur, fmax(0.5 * gtol, local_cur.reduce * gnorm), &ps, &pv, &did);
            if (st != INFL_OK) goto done;
            if (did) {
                stats->patch_solves++;
                stats->patch_iterations += ps.iterations;
                stats->patch_factorizations += ps.factorizations;
                stats->assembly_seconds += ps.assembly_seconds;
                stats->factor_seconds += ps.factor_seconds;
                stats->solve_seconds += ps.solve_seconds;
                energy = infl__sim_energy_eval(e, x, g);
                hess_current = 0;
                double gn = infl__sim_force_norm(e, g);
                if (opts->verbose)
                    fprintf(stderr, "   patch %d vertices: %d its, %d factorizations, |g|/F %.3e -> %.3e, E %.12e, %.3f s\n", (int)pv,
                            ps.iterations, ps.factorizations, gnorm / force_scale, gn / force_scale, energy, infl__seconds() - tp);
                if (gn > 0.5 * gnorm) {
                    /* a patch that did not halve |g|: the next patches are smaller (the large
                       99% patches of the 128k sheet do not converge in 50 iterations); three
                       failures in a row at the smallest size turn the patches off */
                    if (local_cur.max_fraction > local_cur.max_fraction_fallback) {
                        local_cur.max_fraction = fmax(0.5 * local_cur.max_fraction, local_cur.max_fraction_fallback);
                        local_fail = 0;
                    } else if (++local_fail >= 3) {
                        local_off = 1;
                    }
                } else {
                    local_fail = 0;
                }
                gnorm = gn;
                stats->gradient_rel = gnorm / force_scale;
                stats->energy = energy;
                if (!(gnorm == gnorm)) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "simulate: NaN gradient"); goto done; }
                if (gnorm <= gtol) {
                    if (!opts->saddle_check) { stats->converged = 1; break; }
                    verify = 1; /* the patch moved x: its Hessian is unknown */
                }
            } else if (opts->verbose) {
                fprintf(stderr, "   no patch (%d vertices)\n", (int)pv);
            }
        }
        {
            /* (patch solves run with an absolute tolerance and tolerance 1: no meaningful fraction,
               but the call stays a cancellation point) */
            double frac = fmin(1.0, -log10(fmax(gnorm / force_scale, 1e-300)) / -log10(opts->tolerance));
            st = infl__progress(ctx, "simulate", cgo.abs_tolerance > 0 || !(frac >= 0) ? 0.0 : frac);
        }
        if (st != INFL_OK) goto done;
        double t0 = infl__seconds();
        if (!hess_current) {
            st = infl__sim_energy_hessian(e, x);
            if (st != INFL_OK) goto done;
        }
        hess_current = 0;
        stats->assembly_seconds += infl__seconds() - t0;
        t0 = infl__seconds();
        if (!chol && e->chol) chol = e->chol; /* an earlier solve's analysis of the same pattern */
        if (!chol) {
            infl_cholesky_opts co;
            infl_cholesky_defaults(&co);
            co.ordering = cgo.ordering;
            st = infl_cholesky_analyze(ctx, &e->hessian, &co, &chol);
            if (st != INFL_OK) goto done;
            e->chol = chol; /* kept with the energy: the shape optimization solves again and again */
            stats->factor_seconds += infl__seconds() - t0;
        }
        /* diagonal scale */
        double dscale = 0;
        for (int32_t j = 0; j < nf; j++) dscale += fabs(e->hessian.values[e->hessian.col_ptr[j]]);
        dscale = dscale > 0 ? dscale / nf : 1;
        for (int32_t j = 0; j < nf; j++) rhs[j] = -g[e->free_var[j]];
        /* factor reuse: CG with the factor of an earlier iterate as the preconditioner; a
           new factorization only when it does not converge in reuse_max_iter iterations
           (or meets non-positive curvature) */
        int reused = 0;
        if (cgo.reuse_max_iter > 0 && have_factor && !verify) {
            int cg_it = 0, cg_st = 0;
            double cg_rel = 1;
            t0 = infl__seconds();
            st = infl__sim_pcg(ctx, &e->hessian, lm * dscale, chol, rhs, cg_rtol, cgo.reuse_max_iter, cg_radius, cg_d,
                               cg_work, &cg_it, &cg_st, &cg_rel);
            if (st != INFL_OK) goto done;
            stats->cg_iterations += cg_it;
            stats->solve_seconds += infl__seconds() - t0;
            if (opts->verbose) fprintf(stderr, "   reuse: cg %d its, status %d, rel %.2e\n", cg_it, cg_st, cg_rel);
            if (cg_st == 0) {
                reused = 1;
                stats->reused_factors++;
                memcpy(rhs, cg_d, sizeof(double) * (size_t)nf);
                tau = lm;
            }
        }
        if (!reused) {
            t0 = infl__seconds();
            /* damping: tau starts at the Levenberg-Marquardt level lm (raised after short steps,
               lowered after full ones); it damps the near-null hinge modes of fusing lines */
            tau = lm;
            /* warm shift: when the previous Hessian needed a shift above its damping level, start
               from half that shift instead of retrying lm (saves the failed factorization that
               retrying usually costs; measured -16% factorizations on three channel sheets) */
            if (prev_shift > lm && !verify) {
                tau = fmax(lm, prev_shift / 2);
                beta = fmax(tau / 2, beta_min);
            }
            if (verify) tau = fmin(fmax(lm, 1e-10), 1e-8);
            have_factor = 0;
            int first_try = 1;
            double tau_fail = 0;
            last_pd = 0;
            for (;;) {
                st = infl_cholesky_factor(ctx, chol, &e->hessian, tau * dscale);
                stats->factorizations++;
                if (st == INFL_OK) {
                    last_pd = first_try && tau <= 1e-8;
                    if (verify) stats->check_factorizations++; /* (one less if it becomes a step) */
                    break;
                }
                first_try = 0;
                tau_fail = tau;
                if (st != INFL_ERR_NOT_POSITIVE_DEFINITE) goto done;
                tau = fmax(4 * tau, beta);
                beta = fmax(tau / 2, beta_min);
                stats->failed_factorizations++;
                if (tau > 1e80) { st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "simulate: Hessian shift overflow"); goto done; }
            }
            have_factor = 1;
            if (tau == lm) beta = fmax(beta / 2, beta_min);
            prev_shift = tau;
            stats->factor_seconds += infl__seconds() - t0;
            if (verify && last_pd) { stats->converged = 1; break; } /* a minimum */
            if (verify && opts->negative_curvature) {
                /* indefinite at a stationary point: narrow the shift to within 20% of the
                   smallest eigenvalue's magnitude (bisection in log scale between the last
                   failed and the successful shift), so that the inverse iteration below finds
                   that eigenvector in a few steps; the ladder may have overshot by decades */
                double lo = tau_fail, hi = tau;
                while (hi > 1.2 * lo) {
                    double mid = sqrt(lo * hi);
                    st = infl_cholesky_factor(ctx, chol, &e->hessian, mid * dscale);
                    stats->factorizations++;
                    stats->check_factorizations++;
                    if (st == INFL_OK) hi = mid;
                    else if (st == INFL_ERR_NOT_POSITIVE_DEFINITE) lo = mid;
                    else goto done;
                }
                if (st != INFL_OK) {
                    st = infl_cholesky_factor(ctx, chol, &e->hessian, hi * dscale);
                    stats->factorizations++;
                    stats->check_factorizations++;
                    if (st != INFL_OK) goto done;
                }
                tau = prev_shift = hi;
            }
            t0 = infl__seconds();
            if (cgo.cg_max_iter > 0 && tau > lm) {
                /* undo the shift on the soft modes: CG on (H + lm s I) d = -g with the shifted factor */
                int cg_it = 0, cg_st = 0;
                double cg_rel = 1;
                st = infl__sim_pcg(ctx, &e->hessian, lm * dscale, chol, rhs, cg_rtol, cgo.cg_max_iter, cg_radius, cg_d,
                                   cg_work, &cg_it, &cg_st, &cg_rel);
                if (st != INFL_OK) goto done;
                stats->cg_iterations += cg_it;
                if (opts->verbose) fprintf(stderr, "   cg %d its, status %d, rel %.2e\n", cg_it, cg_st, cg_rel);
                memcpy(rhs, cg_d, sizeof(double) * (size_t)nf);
            } else {
                st = infl_cholesky_solve(ctx, chol, 1, rhs, rhs);
                if (st != INFL_OK) goto done;
            }
            stats->solve_seconds += infl__seconds() - t0;
        }
        for (int32_t j = 0; j < nf; j++) step[e->free_var[j]] = rhs[j]; /* (held variables stay 0) */
        int escape = 0; /* a saddle escape step (verify) */
        if (opts->negative_curvature && !reused && tau > 0 && (tau > lm || verify)) {
            /* the Hessian was indefinite: a few inverse iterations with the shifted factor
               find the most negative curvature direction v (its eigenvalue dominates
               (H + tau D)^-1); when v^T H v < 0 the step also moves along v, oriented
               downhill, with the Newton step's length (reference §1.5, negative-curvature
               step). The shifted Newton step alone stalls along such modes. */
            double *v = xt, *hv = gext;
            double vn = 0;
            for (int32_t j = 0; j < nf; j++) vn += rhs[j] * rhs[j];
            vn = sqrt(vn);
            if (vn > 0 || verify) {
                double *w = INFL__NEW(ctx, double, (size_t)nf);
                if (!w) { st = infl__no_memory(ctx, "Newton"); goto done; }
                /* (at an exactly stationary point a fixed scrambled start instead) */
                for (int32_t j = 0; j < nf; j++) w[j] = vn > 0 ? rhs[j] / vn : sin(1.0 + 7.3 * j);
                for (int rep = 0; rep < (verify ? 20 : 4) && st == INFL_OK; rep++) {
                    st = infl_cholesky_solve(ctx, chol, 1, w, w);
                    double n2 = 0;
                    for (int32_t j = 0; j < nf; j++) n2 += w[j] * w[j];
                    n2 = sqrt(n2);
                    if (!(n2 > 0)) break;
                    for (int32_t j = 0; j < nf; j++) w[j] /= n2;
                }
                if (st != INFL_OK) { infl__free(ctx, w); goto done; }
                infl_sparse_matvec(&e->hessian, w, hv);
                double curv = 0, gv = 0;
                for (int32_t j = 0; j < nf; j++) curv += w[j] * hv[j];
                for (int32_t j = 0; j < nf; j++) { /* (v only at the free variables: it is xt) */
                    int64_t i = e->free_var[j];
                    v[i] = w[j];
                    gv += g[i] * v[i];
                }
                if (opts->verbose) fprintf(stderr, "   curvature v^T H v / D = %.3e\n", curv / dscale);
                if (verify && curv < -1e-9 * dscale) {
                    /* a saddle: the Newton step is ~0 there; move along v alone, its largest
                       component first one edge length (halved below until the energy falls) */
                    double vmax = 0, sign = gv > 0 ? -1.0 : 1.0;
                    for (int32_t j = 0; j < nf; j++) vmax = fmax(vmax, fabs(w[j]));
                    for (int32_t j = 0; j < nf; j++) step[e->free_var[j]] = sign * edge_scale / vmax * w[j];
                    escape = 1;
                } else if (curv < 0) {
                    double len = sqrt(infl__sim_free_dot(e, step, step)), sign = gv > 0 ? -1.0 : 1.0;
                    for (int32_t j = 0; j < nf; j++) step[e->free_var[j]] += sign * len * v[e->free_var[j]];
                    stats->curvature_steps++;
                }
                infl__free(ctx, w);
            }
        }
        if (verify && !escape) { stats->converged = 1; break; } /* no direction of negative curvature found */
        double slope = infl__sim_free_dot(e, g, step);
        if (!(slope < 0) && !escape) {
            /* not a descent direction: steepest descent scaled like the Newton step */
            double sn = sqrt(infl__sim_free_dot(e, step, step)), gu = sqrt(infl__sim_free_dot(e, g, g));
            for (int32_t j = 0; j < nf; j++) step[e->free_var[j]] = -g[e->free_var[j]] * (sn / gu);
            slope = -sn * gu;
        }
        if (opts->verbose) {
            double big = 0;
            int32_t bv = 0;
            for (int32_t v = 0; v < e->sheet->num_vertices; v++) {
                const double *d = step + 3 * (int64_t)e->sheet->reduced[0][v];
                double m2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if (m2 > big) { big = m2; bv = v; }
            }
            fprintf(stderr, "   full step: |d| %.3e, max vertex move %.3e at (%.1f, %.1f)%s\n", sqrt(infl__sim_free_dot(e, step, step)),
                    sqrt(big), e->sheet->rest[2 * bv], e->sheet->rest[2 * bv + 1], e->sheet->fused[bv] ? " fused" : "");
        }
#ifdef INFL__SIM_TRACE
        double trace_dhd = 0, trace_slope = slope;
        if (opts->verbose) {
            double *dv = INFL__NEW(ctx, double, (size_t)nf), *hd = INFL__NEW(ctx, double, (size_t)nf);
            if (dv && hd) {
                for (int32_t j = 0; j < nf; j++) dv[j] = step[e->free_var[j]];
                infl_sparse_matvec(&e->hessian, dv, hd);
                for (int32_t j = 0; j < nf; j++) trace_dhd += dv[j] * hd[j];
            }
            infl__free(ctx, dv);
            infl__free(ctx, hd);
        }
        double trace_e0 = energy;
#endif
        /* backtracking Armijo */
        double alpha = 1, new_energy = energy;
        int accepted = 0;
        for (int bt = 0; bt < 40; bt++, alpha *= 0.5) {
            for (int32_t j = 0; j < nf; j++) xt[e->free_var[j]] = x[e->free_var[j]] + alpha * step[e->free_var[j]];
            new_energy = infl__sim_energy_eval(e, xt, NULL);
            if (!isfinite(new_energy)) continue;
            if (escape) { /* strictly downhill, or the saddle is taken as a minimum */
                if (new_energy < energy - 1e-14 * fabs(energy)) { accepted = 1; break; }
                continue;
            }
            if (new_energy <= energy + 1e-2 * alpha * slope) { accepted = 1; break; }
            if (fabs(1e-2 * alpha * slope) < 1e-12 * fabs(energy) && new_energy - energy < 1e-11 * fabs(energy)) {
                accepted = 1;
                break;
            }
        }
        if (escape) {
            if (!accepted) { stats->converged = 1; break; }
            stats->saddle_escapes++;
            stats->check_factorizations--; /* this check became a Newton step */
            if (opts->verbose) fprintf(stderr, "   saddle: left along negative curvature, dE %.3e\n", new_energy - energy);
        }
        if (!accepted) {
            if (++gd_fallbacks > 3) break;
            /* gradient step with the length of the Newton step */
            double sn = sqrt(infl__sim_free_dot(e, step, step));
            alpha = sn / sqrt(infl__sim_free_dot(e, g, g));
            for (int bt = 0; bt < 40 && !accepted; bt++, alpha *= 0.5) {
                for (int32_t j = 0; j < nf; j++) xt[e->free_var[j]] = x[e->free_var[j]] - alpha * g[e->free_var[j]];
                new_energy = infl__sim_energy_eval(e, xt, NULL);
                if (isfinite(new_energy) && new_energy < energy) accepted = 1;
            }
            if (!accepted) break;
        } else {
            gd_fallbacks = 0;
        }
        last_alpha = alpha;
        /* damping update: lm / 4 after a full step, x 4 after a cut one. With the CG direction
           (mirror solves) a gentler ladder: lm / 2 after a full step, kept after alpha = 1/2,
           x 4 below. The /4-x4 rule bounced between two levels every step in the seam
           phase (a full step, then a step cut to 1/2..1/64); measured on the 128k channel
           sheet coarse-to-fine: fine level 91 -> 69 iterations, 170 -> 137 s CPU; on the
           28k / 26k / 15k sheets 40/53/39 -> 45/61/51 iterations at about equal CPU
           (11.2/14.1/6.6 s against 12.7/14.4/5.9). */
        if (cgo.cg_max_iter > 0) {
            if (accepted && alpha == 1) lm = lm < 1e-9 ? 0 : lm / 2;
            else if (alpha >= 0.5) lm = fmax(lm, 1e-8);
            else lm = fmax(4 * lm, 1e-8);
        } else if (accepted && alpha == 1) {
            lm = lm < 1e-9 ? 0 : lm / 4;
        } else {
            lm = fmax(4 * lm, 1e-8);
        }
        for (int32_t j = 0; j < nf; j++) x[e->free_var[j]] = xt[e->free_var[j]]; /* (held ones agree) */
        if (cgo.one_pass) {
            /* the next iteration's Hessian with the gradient (one element pass instead of two;
               one Hessian too many at the end) */
            t0 = infl__seconds();
            st = infl__sim_energy_hessian_grad(e, x, g, &energy);
            if (st != INFL_OK) goto done;
            hess_current = 1;
            stats->assembly_seconds += infl__seconds() - t0;
        } else {
            energy = infl__sim_energy_eval(e, x, g);
        }
#ifdef INFL__SIM_TRACE
        if (opts->verbose) {
            double gd_new = infl__sim_free_dot(e, g, step);
            fprintf(stderr, "   secant: dHd %.4e  (g1-g0).d/alpha %.4e  ratio %.3f  dE %.4e predicted %.4e\n", trace_dhd,
                    (gd_new - trace_slope) / alpha, (gd_new - trace_slope) / alpha / trace_dhd, energy - trace_e0,
                    alpha * trace_slope + 0.5 * alpha * alpha * trace_dhd);
        }
        if (opts->verbose) {
            if (!trace_state) trace_state = INFL__NEW(ctx, int8_t, (size_t)e->num_elements);
            if (trace_state) infl__sim_trace_step(e, x, step, alpha, trace_state, it == 0);
        }
#endif
    }
#ifdef INFL__SIM_TRACE
    if (opts->verbose && cgo.abs_tolerance == 0)
        fprintf(stderr, "energy evaluations so far: %ld, %.2f s\n", infl__sim_trace_evals, infl__sim_trace_eval_seconds);
#endif
    if (chol) {
        infl_cholesky_stats cs;
        infl_cholesky_get_stats(chol, &cs);
        stats->nnz_l = cs.nnz_l;
        stats->ordering_used = cs.ordering_used;
    }
    /* leave the element data (states, strains) at the returned x */
    (void)infl__sim_energy_eval(e, x, g);
done:
#ifdef INFL__SIM_TRACE
    infl__free(ctx, trace_state);
#endif
    infl__free(ctx, g);
    infl__free(ctx, gext);
    infl__free(ctx, xt);
    infl__free(ctx, step);
    infl__free(ctx, rhs);
    infl__free(ctx, cg_d);
    infl__free(ctx, cg_work);
    return st;
}
