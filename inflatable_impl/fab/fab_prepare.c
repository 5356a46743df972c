/* fab — preparing the welds (DESIGN §5): load and check the curves, open the inlet
   gap in the outline seam, prune curves shorter than the minimum, merge pieces that
   run alongside a longer weld closer than the weld width, and add teardrops at free
   open ends of fusing curves (paper §9, Fig. 19: stress concentrates at weld ends). */
#include "fab.h"
#include <math.h>
#include <string.h>

infl_status infl__fab_load(infl_ctx *ctx, const infl_curve_set *curves, const infl_toolpath_opts *o, infl__fab_paths *out) {
    int32_t c, k;
    double *tmp = NULL;
    size_t tmp_cap = 0;
    infl_status st = INFL_OK;
    memset(out, 0, sizeof *out);
    if (!curves || curves->num_curves < 0 || (curves->num_curves > 0 && !curves->curves))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: curve set is NULL or malformed");
    for (c = 0; c < curves->num_curves; c++) {
        const infl_curve *cv = &curves->curves[c];
        int32_t m = 0;
        if (cv->kind < INFL_CURVE_OUTLINE || cv->kind > INFL_CURVE_HOLE) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: curve %d has kind %d (0 outline, 1 fuse, 2 hole)",
                             (int)c, (int)cv->kind);
            break;
        }
        if (cv->num_points < 0 || (cv->num_points > 0 && !cv->points)) {
            st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: curve %d has %d points and no array", (int)c,
                             (int)cv->num_points);
            break;
        }
        if (!infl__grow(ctx, (void **)&tmp, 2 * sizeof(double), &tmp_cap, (size_t)cv->num_points + 1)) {
            st = infl__no_memory(ctx, "toolpath curve");
            break;
        }
        for (k = 0; k < cv->num_points; k++) {
            double x = cv->points[2 * k], y = cv->points[2 * k + 1];
            if (!(fabs(x) < 1e9) || !(fabs(y) < 1e9)) {
                st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: curve %d point %d is (%g, %g), not a finite mm value",
                                 (int)c, (int)k, x, y);
                break;
            }
            /* drop points that repeat the previous one (closer than max_segment_mm) */
            if (m > 0 && infl__fab_hypot(x - tmp[2 * m - 2], y - tmp[2 * m - 1]) <= o->max_segment_mm) continue;
            tmp[2 * m] = x;
            tmp[2 * m + 1] = y;
            m++;
        }
        if (st != INFL_OK) break;
        if (m == 0) continue; /* no points: nothing to weld or report */
        if (cv->closed && m > 2 && infl__fab_hypot(tmp[0] - tmp[2 * m - 2], tmp[1] - tmp[2 * m - 1]) <= o->max_segment_mm) m--;
        if ((st = infl__fab_paths_push(ctx, out, cv->kind, c, cv->closed && m > 2, tmp, m)) != INFL_OK) break;
    }
    infl__free(ctx, tmp);
    if (st != INFL_OK) infl__fab_paths_free(ctx, out);
    return st;
}

infl_status infl__fab_inlet_gap(infl_ctx *ctx, infl__fab_paths *ps, const infl_toolpath_opts *o, int32_t *count) {
    int32_t k;
    *count = 0;
    if (!(o->inlet_gap_mm > 0.0)) return INFL_OK;
    for (k = 0; k < ps->n; k++) {
        infl__fab_path *p = &ps->p[k];
        double L, centre, *piece = NULL;
        int32_t m = 0;
        infl_status st;
        if (p->kind != INFL_CURVE_OUTLINE || !p->closed) continue;
        L = infl__fab_length(p->xy, p->n, 1);
        if (o->inlet_gap_mm >= L)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: inlet gap %g mm is not shorter than the outline (%g mm)",
                               o->inlet_gap_mm, L);
        centre = L * (o->inlet_position - floor(o->inlet_position));
        /* the seam runs from the gap's far side around to its near side */
        st = infl__fab_extract(ctx, p->xy, p->n, 1, centre + 0.5 * o->inlet_gap_mm, centre + L - 0.5 * o->inlet_gap_mm, &piece, &m);
        if (st != INFL_OK) return st;
        infl__free(ctx, p->xy);
        p->xy = piece;
        p->n = m;
        p->closed = 0;
        *count = 1;
        break; /* one inlet, in the first outline */
    }
    return INFL_OK;
}

infl_status infl__fab_prune(infl_ctx *ctx, infl__fab_paths *ps, double min_length, infl__fab_points *where) {
    int32_t k, kept = 0;
    for (k = 0; k < ps->n; k++) {
        infl__fab_path *p = &ps->p[k];
        double L = infl__fab_length(p->xy, p->n, p->closed);
        if (p->n >= 1 && (L >= min_length || p->kind == INFL_CURVE_OUTLINE) && !(p->n < 2)) {
            ps->p[kept++] = *p;
            continue;
        }
        if (p->n >= 1) {
            double mid[2];
            infl_status st;
            infl__fab_point_at(p->xy, p->n, p->closed, 0.5 * L, mid);
            if ((st = infl__fab_points_push(ctx, where, mid[0], mid[1])) != INFL_OK) {
                int32_t j;
                for (j = k; j < ps->n; j++) ps->p[kept++] = ps->p[j];
                ps->n = kept;
                return st;
            }
        }
        infl__free(ctx, p->xy);
    }
    ps->n = kept;
    return INFL_OK;
}

/* ---- merging */

typedef struct infl__fab_cover_query {
    const double *p, *dir; /* sample point and unit tangent */
    double distance;
    unsigned char cls;     /* 0 clear, 1 near (< distance), 2 core (< distance / 2) */
} infl__fab_cover_query;

/* near: a weld segment within the distance, seen perpendicularly (projection inside
   it), running within 30 degrees of the sample's direction; core: within half of it
   (inside the other weld's band when the distance is the weld width) */
static int infl__fab_cover_visit(void *user, const double *seg, int32_t owner) {
    infl__fab_cover_query *q = (infl__fab_cover_query *)user;
    double t, d = infl__fab_seg_dist(q->p, seg, seg + 2, &t), dx = seg[2] - seg[0], dy = seg[3] - seg[1], l = infl__fab_hypot(dx, dy);
    (void)owner;
    if (!(d < q->distance) || t < 0.0 || t > 1.0 || l <= 0.0) return 0;
    if (fabs(dx * q->dir[0] + dy * q->dir[1]) < 0.8660254037844386 * l) return 0;
    if (d < 0.5 * q->distance) {
        q->cls = 2;
        return 1;
    }
    q->cls = 1;
    return 0;
}

/* A run of near samples that reaches into the other weld's band (has core samples) is
   a shallow crossing or a tangential approach: only its core is removed, so the rest
   still meets the other band and no gap opens. A run that stays between half the
   distance and the distance is a near-coincident parallel piece: removed whole. */
static void infl__fab_refine_runs(unsigned char *cls, int32_t n, int closed) {
    int32_t first = 0, r = 0, k;
    if (closed) {
        while (first < n && cls[first]) first++;
        if (first == n) { /* covered all round */
            int core = 0;
            for (k = 0; k < n; k++) core |= cls[k] == 2;
            if (core)
                for (k = 0; k < n; k++) cls[k] = cls[k] == 2;
            return;
        }
    }
    while (r < n) {
        int32_t run = 0, core = 0;
        if (!cls[(first + r) % n]) { r++; continue; }
        while (r + run < n && cls[(first + r + run) % n]) {
            core |= cls[(first + r + run) % n] == 2;
            run++;
        }
        for (k = 0; k < run; k++) {
            unsigned char *c = &cls[(first + r + k) % n];
            *c = core ? (unsigned char)(*c == 2) : (unsigned char)1;
        }
        r += run;
    }
}

static int infl__fab_cmp_length_desc(const void *a, const void *b, const double *len) {
    int32_t i = *(const int32_t *)a, j = *(const int32_t *)b;
    if (len[i] != len[j]) return len[i] > len[j] ? -1 : 1;
    return i < j ? -1 : (i > j);
}

/* insertion-free stable sort of indices by decreasing length (merge sort) */
static void infl__fab_sort_by_length(int32_t *idx, int32_t *scratch, int32_t n, const double *len) {
    int32_t width, i;
    for (width = 1; width < n; width *= 2) {
        for (i = 0; i < n; i += 2 * width) {
            int32_t a = i, am = i + width < n ? i + width : n, b = am, bm = i + 2 * width < n ? i + 2 * width : n, o = i;
            while (a < am && b < bm) scratch[o++] = infl__fab_cmp_length_desc(&idx[b], &idx[a], len) < 0 ? idx[b++] : idx[a++];
            while (a < am) scratch[o++] = idx[a++];
            while (b < bm) scratch[o++] = idx[b++];
        }
        memcpy(idx, scratch, sizeof(int32_t) * (size_t)n);
    }
}

infl_status infl__fab_merge(infl_ctx *ctx, infl__fab_paths *ps, double distance, infl__fab_points *where) {
    infl__fab_paths out;
    infl__fab_grid grid;
    double bbox[4] = {1e300, 1e300, -1e300, -1e300}, *len = NULL, h;
    int32_t *idx = NULL, *scratch = NULL, k, c;
    unsigned char *covered = NULL;
    size_t covered_cap = 0;
    infl_status st = INFL_OK;
    if (!(distance > 0.0) || ps->n == 0) return INFL_OK;
    memset(&out, 0, sizeof out);
    for (k = 0; k < ps->n; k++)
        for (c = 0; c < ps->p[k].n; c++) {
            const double *q = ps->p[k].xy + 2 * c;
            if (q[0] < bbox[0]) bbox[0] = q[0];
            if (q[1] < bbox[1]) bbox[1] = q[1];
            if (q[0] > bbox[2]) bbox[2] = q[0];
            if (q[1] > bbox[3]) bbox[3] = q[1];
        }
    if ((st = infl__fab_grid_init(&grid, ctx, bbox, 2.0 * distance)) != INFL_OK) return st; /* queries: 3 x 3 cells */
    len = INFL__NEW(ctx, double, (size_t)ps->n);
    idx = INFL__NEW(ctx, int32_t, (size_t)ps->n);
    scratch = INFL__NEW(ctx, int32_t, (size_t)ps->n);
    if (!len || !idx || !scratch) {
        st = infl__no_memory(ctx, "toolpath merge");
        goto done;
    }
    for (k = 0; k < ps->n; k++) {
        len[k] = infl__fab_length(ps->p[k].xy, ps->p[k].n, ps->p[k].closed);
        idx[k] = k;
    }
    infl__fab_sort_by_length(idx, scratch, ps->n, len);
    h = 0.5 * distance; /* sample spacing along each curve */
    for (c = 0; c < ps->n && st == INFL_OK; c++) {
        const infl__fab_path *p = &ps->p[idx[c]];
        int32_t segs = p->closed ? p->n : p->n - 1, ns = 0, s, any = 0, all = 1;
        double L = len[idx[c]], acc = 0.0;
        /* samples at arclengths (s + 0.5) * step */
        int32_t nsamples = (int32_t)ceil(L / h);
        double step;
        if (nsamples < 1) nsamples = 1;
        if (nsamples > 50000000) nsamples = 50000000;
        step = L / nsamples;
        if (!infl__grow(ctx, (void **)&covered, 1, &covered_cap, (size_t)nsamples)) {
            st = infl__no_memory(ctx, "toolpath merge");
            break;
        }
        memset(covered, 0, (size_t)nsamples);
        for (k = 0; k < segs && L > 0.0; k++) {
            const double *a = p->xy + 2 * k, *b = p->xy + 2 * ((k + 1) % p->n);
            double l = infl__fab_hypot(b[0] - a[0], b[1] - a[1]), dir[2];
            if (l <= 0.0) continue;
            dir[0] = (b[0] - a[0]) / l;
            dir[1] = (b[1] - a[1]) / l;
            while (ns < nsamples && (ns + 0.5) * step <= acc + l + 1e-12) {
                double t = ((ns + 0.5) * step - acc) / l, q[2];
                infl__fab_cover_query cq;
                q[0] = a[0] + t * (b[0] - a[0]);
                q[1] = a[1] + t * (b[1] - a[1]);
                cq.p = q;
                cq.dir = dir;
                cq.distance = distance;
                cq.cls = 0;
                infl__fab_grid_near(&grid, q, distance, infl__fab_cover_visit, &cq);
                covered[ns] = cq.cls;
                ns++;
            }
            acc += l;
        }
        infl__fab_refine_runs(covered, nsamples, p->closed);
        for (s = 0; s < nsamples; s++) {
            if (covered[s]) any = 1;
            else all = 0;
        }
        if (!any) {
            st = infl__fab_paths_push(ctx, &out, p->kind, p->source, p->closed, p->xy, p->n);
            if (st == INFL_OK) st = infl__fab_grid_add_path(&grid, p->xy, p->n, p->closed, out.n - 1);
            continue;
        }
        if (all) {
            double mid[2];
            infl__fab_point_at(p->xy, p->n, p->closed, 0.5 * L, mid);
            st = infl__fab_points_push(ctx, where, mid[0], mid[1]);
            continue;
        }
        {
            /* runs of uncovered samples become pieces; runs of covered ones are reported.
               Closed curves: start the scan at a covered sample so no run wraps. */
            int32_t first = 0, r;
            if (p->closed)
                while (!covered[first]) first++;
            r = 0;
            while (r < nsamples && st == INFL_OK) {
                int32_t s0 = (first + r) % nsamples, run = 0;
                unsigned char v = covered[s0];
                while (r + run < nsamples && covered[(first + r + run) % nsamples] == v) run++;
                {
                    double a0 = (double)(first + r) * step, a1 = (double)(first + r + run) * step; /* sample cells */
                    if (!p->closed) { a0 = (double)r * step; a1 = (double)(r + run) * step; }
                    if (v) {
                        double mid[2];
                        infl__fab_point_at(p->xy, p->n, p->closed, fmod(0.5 * (a0 + a1), L), mid);
                        st = infl__fab_points_push(ctx, where, mid[0], mid[1]);
                    } else {
                        double *piece = NULL;
                        int32_t m = 0;
                        st = infl__fab_extract(ctx, p->xy, p->n, p->closed, a0, a1, &piece, &m);
                        if (st == INFL_OK) st = infl__fab_paths_push(ctx, &out, p->kind, p->source, 0, piece, m);
                        if (st == INFL_OK) st = infl__fab_grid_add_path(&grid, piece, m, 0, out.n - 1);
                        infl__free(ctx, piece);
                    }
                }
                r += run;
            }
        }
    }
done:
    infl__fab_grid_free(&grid);
    infl__free(ctx, len);
    infl__free(ctx, idx);
    infl__free(ctx, scratch);
    infl__free(ctx, covered);
    if (st != INFL_OK) {
        infl__fab_paths_free(ctx, &out);
        return st;
    }
    {
        /* back to input order (pieces of one curve stay in arclength order): stable
           insertion by source, nearly sorted already */
        int32_t i, j;
        for (i = 1; i < out.n; i++) {
            infl__fab_path x = out.p[i];
            for (j = i - 1; j >= 0 && out.p[j].source > x.source; j--) out.p[j + 1] = out.p[j];
            out.p[j + 1] = x;
        }
    }
    infl__fab_paths_free(ctx, ps);
    *ps = out;
    return INFL_OK;
}

/* ---- teardrops */

typedef struct infl__fab_free_query {
    const double *p;
    double r;
    int32_t self;
} infl__fab_free_query;

/* does the path come back within r of its end point `side` (0 first, 1 last), more
   than 2r of arclength away from that end (a hairpin, a spiral)? */
static int infl__fab_self_near(const infl__fab_path *p, int side, double r) {
    const double *e = side ? p->xy + 2 * (p->n - 1) : p->xy;
    double along = 0.0;
    int32_t k;
    for (k = 0; k + 1 < p->n; k++) {
        int32_t i = side ? p->n - 1 - k : k, j = side ? i - 1 : i + 1;
        const double *a = p->xy + 2 * i, *b = p->xy + 2 * j;
        double l = infl__fab_hypot(b[0] - a[0], b[1] - a[1]);
        if (along + l > 2.0 * r) {
            double t0 = along >= 2.0 * r ? 0.0 : (2.0 * r - along) / l, q[2];
            q[0] = a[0] + t0 * (b[0] - a[0]);
            q[1] = a[1] + t0 * (b[1] - a[1]);
            if (infl__fab_seg_dist(e, q, b, NULL) < r) return 1;
        }
        along += l;
    }
    return 0;
}

static int infl__fab_free_visit(void *user, const double *seg, int32_t owner) {
    infl__fab_free_query *q = (infl__fab_free_query *)user;
    if (owner == q->self) return 0;
    return infl__fab_seg_dist(q->p, seg, seg + 2, NULL) < q->r;
}

/* Loop at end point e with outward unit tangent t: a circle of radius r centred at
   e + 2r t, reached along its two tangents from e (half-angle 30 deg) — a teardrop.
   Writes e, the tangent point, the far arc, the other tangent point (not e again). */
static int32_t infl__fab_teardrop_points(const double *e, const double *t, double r, double *out) {
    double c[2], m = 0;
    int32_t k, steps = 16, n = 0;
    c[0] = e[0] + 2.0 * r * t[0];
    c[1] = e[1] + 2.0 * r * t[1];
    out[n++] = e[0];
    out[n++] = e[1];
    for (k = 0; k <= steps; k++) {
        /* angle from the direction c -> e, 60 deg .. 300 deg counter-clockwise */
        double a = (60.0 + 240.0 * k / steps) * 3.14159265358979323846 / 180.0, ca = cos(a), sa = sin(a);
        double ux = -t[0], uy = -t[1];
        out[n++] = c[0] + r * (ca * ux - sa * uy);
        out[n++] = c[1] + r * (sa * ux + ca * uy);
    }
    (void)m;
    return n / 2;
}

infl_status infl__fab_teardrops(infl_ctx *ctx, infl__fab_paths *ps, double size, double weld_width, int32_t *count) {
    infl__fab_grid grid;
    double bbox[4] = {1e300, 1e300, -1e300, -1e300};
    int32_t k, c;
    infl_status st;
    *count = 0;
    if (!(size > 0.0) || ps->n == 0) return INFL_OK;
    for (k = 0; k < ps->n; k++)
        for (c = 0; c < ps->p[k].n; c++) {
            const double *q = ps->p[k].xy + 2 * c;
            if (q[0] < bbox[0]) bbox[0] = q[0];
            if (q[1] < bbox[1]) bbox[1] = q[1];
            if (q[0] > bbox[2]) bbox[2] = q[0];
            if (q[1] > bbox[3]) bbox[3] = q[1];
        }
    if ((st = infl__fab_grid_init(&grid, ctx, bbox, weld_width > 0 ? weld_width : 1.0)) != INFL_OK) return st;
    for (k = 0; k < ps->n && st == INFL_OK; k++) st = infl__fab_grid_add_path(&grid, ps->p[k].xy, ps->p[k].n, ps->p[k].closed, k);
    for (k = 0; k < ps->n && st == INFL_OK; k++) {
        infl__fab_path *p = &ps->p[k];
        int end_free[2] = {0, 0}, side;
        double loops[2][2 * 20];
        int32_t nl[2] = {0, 0}, total, m;
        double *xy;
        if (p->kind != INFL_CURVE_FUSE || p->closed || p->n < 2) continue;
        for (side = 0; side < 2; side++) {
            const double *e = side ? p->xy + 2 * (p->n - 1) : p->xy;
            const double *q = side ? p->xy + 2 * (p->n - 2) : p->xy + 2;
            infl__fab_free_query fq;
            double t[2], l = infl__fab_hypot(e[0] - q[0], e[1] - q[1]);
            fq.p = e;
            fq.r = weld_width;
            fq.self = k;
            end_free[side] = !infl__fab_grid_near(&grid, e, weld_width, infl__fab_free_visit, &fq) && l > 0.0 &&
                             !infl__fab_self_near(p, side, weld_width);
            if (!end_free[side]) continue;
            t[0] = (e[0] - q[0]) / l;
            t[1] = (e[1] - q[1]) / l;
            {
                /* the drop's circle (centre e + 2r t) must keep clear of other welds, or it
                   would join them (and close a channel): then no teardrop */
                double centre[2];
                centre[0] = e[0] + size * t[0];
                centre[1] = e[1] + size * t[1];
                fq.p = centre;
                fq.r = 0.5 * size + weld_width;
                if (infl__fab_grid_near(&grid, centre, fq.r, infl__fab_free_visit, &fq)) continue;
            }
            nl[side] = infl__fab_teardrop_points(e, t, 0.5 * size, loops[side]);
        }
        if (!nl[0] && !nl[1]) continue;
        total = p->n + nl[0] + nl[1];
        xy = INFL__NEW(ctx, double, 2 * (size_t)total);
        if (!xy) {
            st = infl__no_memory(ctx, "teardrops");
            break;
        }
        m = 0;
        if (nl[0]) { /* start: loop reversed so it ends back at the first point */
            int32_t j;
            for (j = nl[0] - 1; j >= 1; j--) {
                xy[2 * m] = loops[0][2 * j];
                xy[2 * m + 1] = loops[0][2 * j + 1];
                m++;
            }
            /* the loop reversed starts at its last arc point; begin at e instead */
            memmove(xy + 2, xy, sizeof(double) * 2 * (size_t)m);
            xy[0] = p->xy[0];
            xy[1] = p->xy[1];
            m++;
        }
        memcpy(xy + 2 * m, p->xy, sizeof(double) * 2 * (size_t)p->n);
        m += p->n;
        if (nl[1]) {
            int32_t j;
            for (j = 1; j < nl[1]; j++) {
                xy[2 * m] = loops[1][2 * j];
                xy[2 * m + 1] = loops[1][2 * j + 1];
                m++;
            }
            xy[2 * m] = p->xy[2 * (p->n - 1)];
            xy[2 * m + 1] = p->xy[2 * (p->n - 1) + 1];
            m++;
        }
        infl__free(ctx, p->xy);
        p->xy = xy;
        p->n = m;
        *count += (nl[0] > 0) + (nl[1] > 0);
    }
    infl__fab_grid_free(&grid);
    return st;
}
