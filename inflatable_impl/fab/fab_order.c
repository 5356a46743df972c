/* fab — welding order: a travelling-salesman tour over the welds, from the home
   position back to it, where each open weld may run either way and each closed weld
   may start at any of its vertices (the laser travels to a weld's entry and leaves
   from its exit; the weld itself is fixed length).
   1. greedy nearest neighbour (a grid over the candidate entry points);
   2. local search until no move improves: 2-opt (reverse a run of welds, which flips
      every open weld in it), Or-opt (move a run of 1-3 welds elsewhere, either way
      round), and a per-weld pass choosing direction / start vertex between its
      neighbours. 2-opt and Or-opt try only the K nearest welds of each weld.
   Every move is applied only when it shortens the tour by more than 1e-9 mm, so the
   result is never longer than the greedy tour. "Don't look" bits (Bentley 1992) skip
   welds whose neighbourhood has not changed since a scan found nothing. */
#include "fab.h"
#include <math.h>
#include <string.h>

#define INFL__FAB_K 12
#define INFL__FAB_MAX_REPS 32
#define INFL__FAB_MAX_ROUNDS 200

typedef struct infl__fab_tsp {
    const infl__fab_paths *ps;
    double home[2];
    int32_t m;           /* welds */
    int32_t *t;          /* t[0] = t[m+1] = -1 (home), t[1..m] weld index */
    int32_t *pos;        /* pos[weld] = position in t */
    int32_t *rev, *start;/* per weld */
    int32_t *nbr;        /* K per weld, -1 padded; nbr of home at index m */
    unsigned char *look2, *look_or; /* "don't look" bits: 0 once a scan found no move, 1 after a change nearby */
} infl__fab_tsp;

/* a move changed the edges at position k: look at the weld there again */
static void infl__fab_wake(infl__fab_tsp *s, int32_t k) {
    int32_t w;
    if (k < 0 || k > s->m + 1) return;
    w = s->t[k] < 0 ? s->m : s->t[k];
    s->look2[w] = 1;
    s->look_or[w] = 1;
}

static const double *infl__fab_entry(const infl__fab_tsp *s, int32_t k) {
    int32_t w = s->t[k];
    const infl__fab_path *p;
    if (w < 0) return s->home;
    p = &s->ps->p[w];
    if (p->closed) return p->xy + 2 * s->start[w];
    return s->rev[w] ? p->xy + 2 * (p->n - 1) : p->xy;
}

static const double *infl__fab_exit(const infl__fab_tsp *s, int32_t k) {
    int32_t w = s->t[k];
    const infl__fab_path *p;
    if (w < 0) return s->home;
    p = &s->ps->p[w];
    if (p->closed) return p->xy + 2 * s->start[w];
    return s->rev[w] ? p->xy : p->xy + 2 * (p->n - 1);
}

/* sqrt is correctly rounded (IEEE 754) where hypot is not: same tour on every platform */
static double infl__fab_d(const double *a, const double *b) {
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return sqrt(dx * dx + dy * dy);
}

/* ---- candidate points in a grid (greedy and neighbour lists) */
typedef struct infl__fab_pgrid {
    double x0, y0, cell;
    int32_t nx, ny;
    int32_t *cell_start; /* CSR over cells */
    int32_t *pt_weld;    /* per point: weld */
    int32_t *pt_vertex;  /* per point: vertex of the weld */
    int32_t *alive;      /* per cell: points of unvisited welds */
} infl__fab_pgrid;

static int32_t infl__fab_pg_cell(const infl__fab_pgrid *g, const double *p, int32_t *ci, int32_t *cj) {
    double fx = floor((p[0] - g->x0) / g->cell), fy = floor((p[1] - g->y0) / g->cell);
    *ci = fx < 0 ? 0 : (fx >= g->nx ? g->nx - 1 : (int32_t)fx);
    *cj = fy < 0 ? 0 : (fy >= g->ny ? g->ny - 1 : (int32_t)fy);
    return *cj * g->nx + *ci;
}

/* representative vertices of a weld: both ends (open) or up to MAX_REPS vertices (closed) */
static int32_t infl__fab_reps(const infl__fab_path *p, int32_t *v, int all_closed) {
    int32_t k, n = 0, step;
    if (!p->closed) {
        v[0] = 0;
        v[1] = p->n - 1;
        return p->n > 1 ? 2 : 1;
    }
    if (all_closed) return -1; /* caller iterates every vertex */
    step = (p->n + INFL__FAB_MAX_REPS - 1) / INFL__FAB_MAX_REPS;
    if (step < 1) step = 1;
    for (k = 0; k < p->n && n < INFL__FAB_MAX_REPS; k += step) v[n++] = k;
    return n;
}

static infl_status infl__fab_pg_build(infl_ctx *ctx, const infl__fab_paths *ps, const double *home, infl__fab_pgrid *g) {
    double bbox[4] = {home[0], home[1], home[0], home[1]}, area;
    int32_t w, k, total = 0, cells, *fill;
    memset(g, 0, sizeof *g);
    for (w = 0; w < ps->n; w++) {
        const infl__fab_path *p = &ps->p[w];
        total += p->closed ? p->n : 2;
        for (k = 0; k < p->n; k++) {
            const double *q = p->xy + 2 * k;
            if (q[0] < bbox[0]) bbox[0] = q[0];
            if (q[1] < bbox[1]) bbox[1] = q[1];
            if (q[0] > bbox[2]) bbox[2] = q[0];
            if (q[1] > bbox[3]) bbox[3] = q[1];
        }
    }
    area = (bbox[2] - bbox[0] + 1.0) * (bbox[3] - bbox[1] + 1.0);
    g->cell = sqrt(area * 2.0 / (total > 0 ? total : 1));
    if (!(g->cell > 0.0)) g->cell = 1.0;
    g->x0 = bbox[0];
    g->y0 = bbox[1];
    g->nx = (int32_t)((bbox[2] - bbox[0]) / g->cell) + 1;
    g->ny = (int32_t)((bbox[3] - bbox[1]) / g->cell) + 1;
    cells = g->nx * g->ny;
    g->cell_start = INFL__NEW(ctx, int32_t, (size_t)cells + 1);
    g->alive = INFL__NEW(ctx, int32_t, (size_t)cells);
    g->pt_weld = INFL__NEW(ctx, int32_t, (size_t)total + 1);
    g->pt_vertex = INFL__NEW(ctx, int32_t, (size_t)total + 1);
    fill = INFL__NEW(ctx, int32_t, (size_t)cells);
    if (!g->cell_start || !g->alive || !g->pt_weld || !g->pt_vertex || !fill) {
        infl__free(ctx, fill);
        return infl__no_memory(ctx, "toolpath order grid");
    }
    for (w = 0; w < ps->n; w++) {
        const infl__fab_path *p = &ps->p[w];
        int32_t cnt = p->closed ? p->n : 2, ci, cj;
        for (k = 0; k < cnt; k++) {
            int32_t v = p->closed ? k : (k ? p->n - 1 : 0);
            g->alive[infl__fab_pg_cell(g, p->xy + 2 * v, &ci, &cj)]++;
        }
    }
    for (k = 0; k < cells; k++) g->cell_start[k + 1] = g->cell_start[k] + g->alive[k];
    for (w = 0; w < ps->n; w++) {
        const infl__fab_path *p = &ps->p[w];
        int32_t cnt = p->closed ? p->n : 2, ci, cj;
        for (k = 0; k < cnt; k++) {
            int32_t v = p->closed ? k : (k ? p->n - 1 : 0), c = infl__fab_pg_cell(g, p->xy + 2 * v, &ci, &cj);
            int32_t slot = g->cell_start[c] + fill[c]++;
            g->pt_weld[slot] = w;
            g->pt_vertex[slot] = v;
        }
    }
    infl__free(ctx, fill);
    return INFL_OK;
}

static void infl__fab_pg_free(infl_ctx *ctx, infl__fab_pgrid *g) {
    infl__free(ctx, g->cell_start);
    infl__free(ctx, g->alive);
    infl__free(ctx, g->pt_weld);
    infl__free(ctx, g->pt_vertex);
}

/* nearest point of a weld not yet visited; returns its weld or -1 */
static int32_t infl__fab_pg_nearest(const infl__fab_pgrid *g, const infl__fab_paths *ps, const unsigned char *visited,
                                    const double *q, int32_t *vertex) {
    int32_t ci, cj, r, best = -1, rmax = g->nx > g->ny ? g->nx : g->ny;
    double bd = 1e300;
    infl__fab_pg_cell(g, q, &ci, &cj);
    for (r = 0; r <= rmax; r++) {
        int32_t i, j;
        if (best >= 0 && bd <= (r - 1) * g->cell) break;
        for (j = cj - r; j <= cj + r; j++) {
            if (j < 0 || j >= g->ny) continue;
            for (i = ci - r; i <= ci + r; i++) {
                int32_t c, s;
                if (i < 0 || i >= g->nx) continue;
                if (j != cj - r && j != cj + r && i != ci - r && i != ci + r) continue; /* ring only */
                c = j * g->nx + i;
                if (!g->alive[c]) continue;
                for (s = g->cell_start[c]; s < g->cell_start[c + 1]; s++) {
                    int32_t w = g->pt_weld[s];
                    double d;
                    if (visited[w]) continue;
                    d = infl__fab_d(q, ps->p[w].xy + 2 * g->pt_vertex[s]);
                    if (d < bd || (d == bd && (w < best || (w == best && g->pt_vertex[s] < *vertex)))) {
                        bd = d;
                        best = w;
                        *vertex = g->pt_vertex[s];
                    }
                }
            }
        }
    }
    return best;
}

static void infl__fab_pg_kill(infl__fab_pgrid *g, const infl__fab_path *p) {
    int32_t cnt = p->closed ? p->n : 2, k, ci, cj;
    for (k = 0; k < cnt; k++) {
        int32_t v = p->closed ? k : (k ? p->n - 1 : 0);
        g->alive[infl__fab_pg_cell(g, p->xy + 2 * v, &ci, &cj)]--;
    }
}

/* K nearest other welds of the points q[0..nq): kept sorted in (dist, weld) */
static void infl__fab_knn(const infl__fab_pgrid *g, const infl__fab_paths *ps, const double *q, int32_t nq, int32_t self,
                          int32_t *out) {
    double bd[INFL__FAB_K];
    int32_t bw[INFL__FAB_K], cnt = 0, a, k;
    for (a = 0; a < nq; a++) {
        int32_t ci, cj, r, rmax = g->nx > g->ny ? g->nx : g->ny;
        infl__fab_pg_cell(g, q + 2 * a, &ci, &cj);
        for (r = 0; r <= rmax; r++) {
            int32_t i, j;
            if (cnt == INFL__FAB_K && bd[cnt - 1] <= (r - 1) * g->cell) break;
            for (j = cj - r; j <= cj + r; j++) {
                if (j < 0 || j >= g->ny) continue;
                for (i = ci - r; i <= ci + r; i++) {
                    int32_t c, s;
                    if (i < 0 || i >= g->nx) continue;
                    if (j != cj - r && j != cj + r && i != ci - r && i != ci + r) continue;
                    c = j * g->nx + i;
                    for (s = g->cell_start[c]; s < g->cell_start[c + 1]; s++) {
                        int32_t w = g->pt_weld[s], dup = -1;
                        double d;
                        if (w == self) continue;
                        d = infl__fab_d(q + 2 * a, ps->p[w].xy + 2 * g->pt_vertex[s]);
                        for (k = 0; k < cnt; k++)
                            if (bw[k] == w) { dup = k; break; }
                        if (dup >= 0) {
                            if (d >= bd[dup]) continue;
                            for (k = dup; k + 1 < cnt; k++) { bd[k] = bd[k + 1]; bw[k] = bw[k + 1]; }
                            cnt--;
                        }
                        if (cnt == INFL__FAB_K && (d > bd[cnt - 1] || (d == bd[cnt - 1] && w > bw[cnt - 1]))) continue;
                        if (cnt < INFL__FAB_K) cnt++;
                        for (k = cnt - 1; k > 0 && (bd[k - 1] > d || (bd[k - 1] == d && bw[k - 1] > w)); k--) {
                            bd[k] = bd[k - 1];
                            bw[k] = bw[k - 1];
                        }
                        bd[k] = d;
                        bw[k] = w;
                    }
                }
            }
        }
    }
    for (k = 0; k < INFL__FAB_K; k++) out[k] = k < cnt ? bw[k] : -1;
}

/* ---- local search moves */

static void infl__fab_reverse(infl__fab_tsp *s, int32_t a, int32_t b) {
    while (a < b) {
        int32_t x = s->t[a];
        s->t[a] = s->t[b];
        s->t[b] = x;
        s->pos[s->t[a]] = a;
        s->pos[s->t[b]] = b;
        s->rev[s->t[a]] ^= 1;
        s->rev[s->t[b]] ^= 1;
        a++;
        b--;
    }
    if (a == b) s->rev[s->t[a]] ^= 1;
}

/* gain of reversing t[a..b], 1 <= a <= b <= m */
static double infl__fab_gain_2opt(const infl__fab_tsp *s, int32_t a, int32_t b) {
    const double *xa = infl__fab_exit(s, a - 1), *ea = infl__fab_entry(s, a), *xb = infl__fab_exit(s, b),
                 *eb = infl__fab_entry(s, b + 1);
    return infl__fab_d(xa, ea) + infl__fab_d(xb, eb) - infl__fab_d(xa, xb) - infl__fab_d(ea, eb);
}

static int infl__fab_try_2opt(infl__fab_tsp *s, int32_t a, int32_t b) {
    if (a < 1 || b > s->m || a > b) return 0;
    if (infl__fab_gain_2opt(s, a, b) > 1e-9) {
        infl__fab_reverse(s, a, b);
        infl__fab_wake(s, a - 1);
        infl__fab_wake(s, a);
        infl__fab_wake(s, b);
        infl__fab_wake(s, b + 1);
        return 1;
    }
    return 0;
}

static int infl__fab_pass_2opt(infl__fab_tsp *s) {
    int32_t i, k, improved = 0;
    for (i = 0; i <= s->m; i++) {
        int32_t w = s->t[i], wi = w < 0 ? s->m : w, *nb = s->nbr + (size_t)INFL__FAB_K * (size_t)wi, hit = 0;
        if (!s->look2[wi]) continue;
        for (k = 0; k < INFL__FAB_K && nb[k] >= 0; k++) {
            int32_t j = s->pos[nb[k]];
            if (j == i) continue;
            /* X(i)-X(j) adjacent, or E(i)-E(j) adjacent */
            hit = j > i ? infl__fab_try_2opt(s, i + 1, j) : infl__fab_try_2opt(s, j + 1, i);
            if (!hit && i >= 1) hit = j > i ? infl__fab_try_2opt(s, i, j - 1) : infl__fab_try_2opt(s, j, i - 1);
            if (hit) { improved = 1; break; }
        }
        if (!hit) s->look2[wi] = 0;
    }
    return improved;
}

/* move t[a..b] to between positions p and p+1 (p < a-1 or p > b), reversed if flip */
static void infl__fab_move(infl__fab_tsp *s, int32_t a, int32_t b, int32_t p, int flip) {
    int32_t len = b - a + 1, seg[3], k;
    for (k = 0; k < len; k++) seg[k] = s->t[a + k];
    if (p > b) {
        for (k = b + 1; k <= p; k++) s->t[k - len] = s->t[k];
        p -= len;
    } else {
        for (k = a - 1; k > p; k--) s->t[k + len] = s->t[k];
    }
    for (k = 0; k < len; k++) {
        int32_t w = flip ? seg[len - 1 - k] : seg[k];
        s->t[p + 1 + k] = w;
        if (flip) s->rev[w] ^= 1;
    }
    {
        int32_t lo = a < p + 1 ? a : p + 1, hi = b > p + len ? b : p + len;
        for (k = lo - 1 < 1 ? 1 : lo - 1; k <= hi + 1 && k <= s->m; k++) s->pos[s->t[k]] = k;
    }
}

static int infl__fab_try_oropt(infl__fab_tsp *s, int32_t a, int32_t b, int32_t p) {
    const double *xa, *ea, *xb, *eb, *xp, *ep;
    double removal, fwd, bwd;
    if (a < 1 || b > s->m || (p >= a - 1 && p <= b) || p < 0 || p > s->m) return 0;
    xa = infl__fab_exit(s, a - 1);
    ea = infl__fab_entry(s, a);
    xb = infl__fab_exit(s, b);
    eb = infl__fab_entry(s, b + 1);
    xp = infl__fab_exit(s, p);
    ep = infl__fab_entry(s, p + 1);
    removal = infl__fab_d(xa, ea) + infl__fab_d(xb, eb) - infl__fab_d(xa, eb);
    fwd = infl__fab_d(xp, ea) + infl__fab_d(xb, ep) - infl__fab_d(xp, ep);
    bwd = infl__fab_d(xp, xb) + infl__fab_d(ea, ep) - infl__fab_d(xp, ep);
    if (removal - fwd > 1e-9 || removal - bwd > 1e-9) {
        int flip = !(removal - fwd > 1e-9 && fwd <= bwd);
        int32_t k, j;
        infl__fab_wake(s, a - 1); /* old neighbours of the run and of the gap it goes to */
        infl__fab_wake(s, b + 1);
        infl__fab_wake(s, p);
        infl__fab_wake(s, p + 1);
        infl__fab_move(s, a, b, p, flip);
        j = p < a ? p + 1 : p - (b - a); /* where the run now starts */
        for (k = j - 1; k <= j + (b - a) + 1; k++) infl__fab_wake(s, k);
        for (k = a - 1; k <= a + 1; k++) infl__fab_wake(s, k); /* around the closed gap */
        return 1;
    }
    return 0;
}

static int infl__fab_pass_oropt(infl__fab_tsp *s) {
    int32_t a, len, k, improved = 0;
    for (a = 1; a <= s->m; a++) {
        int32_t wa = s->t[a], any = 0;
        if (!s->look_or[wa]) continue;
        for (len = 1; len <= 3; len++) {
            int32_t b = a + len - 1, end, hit = 0;
            if (b > s->m) break;
            for (end = 0; end < 2 && !hit; end++) {
                int32_t w = s->t[end ? b : a], *nb = s->nbr + (size_t)INFL__FAB_K * (size_t)w;
                for (k = 0; k < INFL__FAB_K && nb[k] >= 0 && !hit; k++) {
                    int32_t j = s->pos[nb[k]];
                    hit = infl__fab_try_oropt(s, a, b, j) || infl__fab_try_oropt(s, a, b, j - 1);
                }
            }
            if (hit) improved = any = 1;
        }
        if (!any) s->look_or[wa] = 0;
    }
    return improved;
}

/* direction of open welds / start vertex of closed ones between fixed neighbours */
static int infl__fab_pass_ends(infl__fab_tsp *s) {
    int32_t k, improved = 0;
    for (k = 1; k <= s->m; k++) {
        int32_t w = s->t[k], v, bestv;
        const infl__fab_path *p = &s->ps->p[w];
        const double *P = infl__fab_exit(s, k - 1), *N = infl__fab_entry(s, k + 1);
        double cur = infl__fab_d(P, infl__fab_entry(s, k)) + infl__fab_d(infl__fab_exit(s, k), N), best;
        if (!p->closed) {
            double alt;
            s->rev[w] ^= 1;
            alt = infl__fab_d(P, infl__fab_entry(s, k)) + infl__fab_d(infl__fab_exit(s, k), N);
            if (alt < cur - 1e-9) {
                improved = 1;
                infl__fab_wake(s, k - 1);
                infl__fab_wake(s, k);
                infl__fab_wake(s, k + 1);
            } else {
                s->rev[w] ^= 1;
            }
            continue;
        }
        best = cur;
        bestv = s->start[w];
        for (v = 0; v < p->n; v++) {
            double c = infl__fab_d(P, p->xy + 2 * v) + infl__fab_d(p->xy + 2 * v, N);
            if (c < best - 1e-9) {
                best = c;
                bestv = v;
            }
        }
        if (bestv != s->start[w]) {
            s->start[w] = bestv;
            improved = 1;
            infl__fab_wake(s, k - 1);
            infl__fab_wake(s, k);
            infl__fab_wake(s, k + 1);
        }
    }
    return improved;
}

double infl__fab_tour_travel(const infl__fab_paths *ps, const double *home, const infl__fab_tour *tour) {
    double sum = 0.0, cur[2];
    int32_t k;
    cur[0] = home[0];
    cur[1] = home[1];
    for (k = 0; k < ps->n; k++) {
        const infl__fab_path *p = &ps->p[tour->order[k]];
        const double *e, *x;
        if (p->closed) e = x = p->xy + 2 * tour->start[k];
        else if (tour->reversed[k]) { e = p->xy + 2 * (p->n - 1); x = p->xy; }
        else { e = p->xy; x = p->xy + 2 * (p->n - 1); }
        sum += infl__fab_d(cur, e);
        cur[0] = x[0];
        cur[1] = x[1];
    }
    return sum + infl__fab_d(cur, home);
}

void infl__fab_tour_free(infl_ctx *ctx, infl__fab_tour *tour) {
    infl__free(ctx, tour->order);
    infl__free(ctx, tour->reversed);
    infl__free(ctx, tour->start);
    memset(tour, 0, sizeof *tour);
}

infl_status infl__fab_order(infl_ctx *ctx, const infl__fab_paths *ps, const double *home, int optimize,
                            infl__fab_tour *tour) {
    infl__fab_tsp s;
    infl__fab_pgrid g;
    unsigned char *visited = NULL;
    int32_t m = ps->n, k, round;
    infl_status st = INFL_OK;
    memset(tour, 0, sizeof *tour);
    memset(&s, 0, sizeof s);
    memset(&g, 0, sizeof g);
    s.ps = ps;
    s.home[0] = home[0];
    s.home[1] = home[1];
    s.m = m;
    tour->order = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    tour->reversed = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    tour->start = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    s.t = INFL__NEW(ctx, int32_t, (size_t)m + 2);
    s.pos = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    s.rev = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    s.start = INFL__NEW(ctx, int32_t, (size_t)m + 1);
    visited = INFL__NEW(ctx, unsigned char, (size_t)m + 1);
    if (!tour->order || !tour->reversed || !tour->start || !s.t || !s.pos || !s.rev || !s.start || !visited) {
        st = infl__no_memory(ctx, "toolpath order");
        goto done;
    }
    s.t[0] = s.t[m + 1] = -1;
    if (!optimize || m == 0) {
        for (k = 0; k < m; k++) s.t[k + 1] = k;
    } else {
        /* 1. greedy nearest neighbour from home */
        double cur[2];
        if ((st = infl__fab_pg_build(ctx, ps, home, &g)) != INFL_OK) goto done;
        cur[0] = home[0];
        cur[1] = home[1];
        for (k = 0; k < m; k++) {
            int32_t v = 0, w = infl__fab_pg_nearest(&g, ps, visited, cur, &v);
            const infl__fab_path *p;
            if (w < 0) {
                st = infl__error(ctx, INFL_ERR_INTERNAL, "toolpath order: no weld left at step %d", (int)k);
                goto done;
            }
            p = &ps->p[w];
            visited[w] = 1;
            infl__fab_pg_kill(&g, p);
            s.t[k + 1] = w;
            if (p->closed) s.start[w] = v;
            else s.rev[w] = v != 0;
            memcpy(cur, p->closed ? p->xy + 2 * v : (v ? p->xy : p->xy + 2 * (p->n - 1)), sizeof cur);
        }
    }
    for (k = 1; k <= m; k++) s.pos[s.t[k]] = k;
    for (k = 0; k < m; k++) {
        tour->order[k] = s.t[k + 1];
        tour->reversed[k] = s.rev[s.t[k + 1]];
        tour->start[k] = s.start[s.t[k + 1]];
    }
    tour->nn_travel = infl__fab_tour_travel(ps, home, tour);
    if (optimize && m > 1) {
        /* 2. neighbour lists, then local search */
        int32_t reps[INFL__FAB_MAX_REPS];
        double q[2 * INFL__FAB_MAX_REPS];
        s.nbr = INFL__NEW(ctx, int32_t, (size_t)INFL__FAB_K * ((size_t)m + 1));
        s.look2 = INFL__NEW(ctx, unsigned char, (size_t)m + 1);
        s.look_or = INFL__NEW(ctx, unsigned char, (size_t)m + 1);
        if (!s.nbr || !s.look2 || !s.look_or) {
            st = infl__no_memory(ctx, "toolpath neighbours");
            goto done;
        }
        for (k = 0; k < m; k++) {
            int32_t nr = infl__fab_reps(&ps->p[k], reps, 0), r;
            for (r = 0; r < nr; r++) memcpy(q + 2 * r, ps->p[k].xy + 2 * reps[r], 2 * sizeof(double));
            infl__fab_knn(&g, ps, q, nr, k, s.nbr + (size_t)INFL__FAB_K * (size_t)k);
        }
        infl__fab_knn(&g, ps, home, 1, -1, s.nbr + (size_t)INFL__FAB_K * (size_t)m);
        memset(s.look2, 1, (size_t)m + 1);
        memset(s.look_or, 1, (size_t)m + 1);
        for (round = 0; round < INFL__FAB_MAX_ROUNDS; round++) {
            int improved = 0;
            if ((st = infl__progress(ctx, "toolpath", (double)round / INFL__FAB_MAX_ROUNDS)) != INFL_OK) goto done;
            improved |= infl__fab_pass_2opt(&s);
            improved |= infl__fab_pass_oropt(&s);
            improved |= infl__fab_pass_ends(&s);
            if (!improved) break;
        }
        for (k = 0; k < m; k++) {
            tour->order[k] = s.t[k + 1];
            tour->reversed[k] = s.rev[s.t[k + 1]];
            tour->start[k] = s.start[s.t[k + 1]];
        }
    }
    tour->travel = infl__fab_tour_travel(ps, home, tour);
done:
    if (optimize) infl__fab_pg_free(ctx, &g);
    infl__free(ctx, visited);
    infl__free(ctx, s.t);
    infl__free(ctx, s.pos);
    infl__free(ctx, s.rev);
    infl__free(ctx, s.start);
    infl__free(ctx, s.nbr);
    infl__free(ctx, s.look2);
    infl__free(ctx, s.look_or);
    if (st != INFL_OK) infl__fab_tour_free(ctx, tour);
    return st;
}
