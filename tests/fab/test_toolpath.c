/* Toolpath planning: pruning and merging counts and locations, teardrops, inlet gap,
   placement (rotation search, out-of-bounds message), ordering against an independent
   nearest-neighbour tour and a long exhaustive 2-opt run, determinism. */
#include "../harness.h"
#include "fab/fab.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

/* ---- curve sets built in code (caller frees with free_set) */
typedef struct set_builder {
    infl_curve_set set;
    int cap;
} set_builder;

static void add_curve(set_builder *b, int kind, int closed, const double *xy, int n) {
    infl_curve *c;
    if (b->set.num_curves == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 16;
        b->set.curves = realloc(b->set.curves, sizeof(infl_curve) * (size_t)b->cap);
    }
    c = &b->set.curves[b->set.num_curves++];
    c->kind = kind;
    c->closed = closed;
    c->num_points = n;
    c->points = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    memcpy(c->points, xy, sizeof(double) * 2 * (size_t)n);
}

static void add_rect(set_builder *b, int kind, double x0, double y0, double x1, double y1) {
    double xy[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
    add_curve(b, kind, 1, xy, 4);
}

static void add_segment(set_builder *b, double x0, double y0, double x1, double y1) {
    double xy[4] = {x0, y0, x1, y1};
    add_curve(b, INFL_CURVE_FUSE, 0, xy, 2);
}

static void add_circle(set_builder *b, int kind, double cx, double cy, double r, int n) {
    double *xy = malloc(sizeof(double) * 2 * (size_t)n);
    int k;
    for (k = 0; k < n; k++) {
        xy[2 * k] = cx + r * cos(6.283185307179586 * k / n);
        xy[2 * k + 1] = cy + r * sin(6.283185307179586 * k / n);
    }
    add_curve(b, kind, 1, xy, n);
    free(xy);
}

static void free_set(set_builder *b) {
    int k;
    for (k = 0; k < b->set.num_curves; k++) free(b->set.curves[k].points);
    free(b->set.curves);
    memset(b, 0, sizeof *b);
}

static double dist(const double *a, const double *b) { return hypot(a[0] - b[0], a[1] - b[1]); }

/* travel of the toolpath recomputed from its paths: home -> each weld -> home */
static double recompute_travel(const infl_toolpath *tp) {
    double cur[2] = {0, 0}, s = 0, home[2] = {0, 0};
    int k;
    for (k = 0; k < tp->num_paths; k++) {
        const infl_weld_path *p = &tp->paths[k];
        s += dist(cur, p->points);
        cur[0] = p->points[2 * p->num_points - 2];
        cur[1] = p->points[2 * p->num_points - 1];
    }
    return s + dist(cur, home);
}

static double path_len(const infl_weld_path *p) {
    double s = 0;
    int j;
    for (j = 0; j + 1 < p->num_points; j++) s += dist(p->points + 2 * j, p->points + 2 * j + 2);
    return s;
}

static void test_defaults(void) {
    infl_toolpath_opts o;
    infl_toolpath_defaults(&o);
    CHECK(o.feed_mm_min == 2000.0 && o.power_w == 18.0 && o.bed_width_mm == 1560.0 && o.bed_height_mm == 2487.0);
    CHECK(o.weld_width_mm == 2.3 && o.dialect == INFL_GCODE_GRBL && o.teardrops == 1);
    CHECK(infl__fab_s_value(&o) == 1000.0);
    o.dialect = INFL_GCODE_MARLIN;
    CHECK(infl__fab_s_value(&o) == 255.0);
    o.power_w = 9.0;
    o.s_max = 1000.0;
    CHECK(infl__fab_s_value(&o) == 500.0);
    o.s_max = 1.0; /* a 0..1 scale keeps three decimals */
    o.power_w = 10.0;
    CHECK(infl__fab_s_value(&o) == 0.556);
}

static void test_prune_and_merge_report(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    int k, nfuse = 0;
    REQUIRE(ctx);
    add_rect(&b, INFL_CURVE_OUTLINE, 0, 0, 400, 300);
    add_segment(&b, 50, 50, 350, 50);     /* long fusing line */
    add_segment(&b, 100, 51, 200, 51);    /* 1 mm beside it: merged away completely */
    add_segment(&b, 300, 150, 303, 150);  /* 3 mm < 6.9 mm: pruned */
    add_segment(&b, 20, 100, 380, 100);   /* long line... */
    add_segment(&b, 20, 101.5, 150, 101.5); /* ...with a near-coincident piece along its first part */
    add_segment(&b, 200, 120, 200, 280);  /* crossing nothing: kept whole */
    add_segment(&b, 250, 60, 250, 200);   /* perpendicular T onto y=50's neighbourhood: not merged */
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.num_pruned == 1);
    REQUIRE(tp.pruned_locations);
    /* pruned location in the sheet frame: the short segment's midpoint */
    CHECK_NEAR(tp.pruned_locations[0], 301.5, 1e-9);
    CHECK_NEAR(tp.pruned_locations[1], 150.0, 1e-9);
    CHECK(tp.num_merged == 2);
    REQUIRE(tp.merged_locations);
    {
        /* longer curves are processed first: the y=101.5 piece, then the 1 mm neighbour */
        int a = tp.merged_locations[1] > 100.0 ? 0 : 1, c = 1 - a;
        CHECK_NEAR(tp.merged_locations[2 * c], 150.0, 1.0); /* the 1 mm neighbour, its midpoint */
        CHECK_NEAR(tp.merged_locations[2 * c + 1], 51.0, 1e-9);
        CHECK_NEAR(tp.merged_locations[2 * a], 85.0, 2.0); /* the covered part of y=101.5 */
        CHECK_NEAR(tp.merged_locations[2 * a + 1], 101.5, 1e-9);
    }
    for (k = 0; k < tp.num_paths; k++) nfuse += tp.paths[k].kind == INFL_CURVE_FUSE;
    CHECK(nfuse == 4); /* y=50, y=100, x=200, x=250; the y=101.5 piece is gone (beyond 150 nothing left) */
    CHECK(tp.num_paths == 5);
    /* weld length: outline 1400 + 300 + 360 + 160 + 140 */
    CHECK_NEAR(tp.weld_length_mm, 1400 + 300 + 360 + 160 + 140, 1e-6);
    CHECK_NEAR(tp.travel_length_mm, recompute_travel(&tp), 1e-6);
    CHECK(tp.travel_length_mm <= tp.nearest_neighbour_travel_mm + 1e-9);
    CHECK_NEAR(tp.estimated_seconds, 60 * (tp.weld_length_mm / 2000 + tp.travel_length_mm / 6000), 1e-9);
    CHECK(tp.rotation_deg == 0.0);
    CHECK_NEAR(tp.bounds_mm[0], 10.0, 1e-9);
    CHECK_NEAR(tp.bounds_mm[1], 10.0, 1e-9);
    CHECK_NEAR(tp.bounds_mm[2], 410.0, 1e-9);
    CHECK_NEAR(tp.bounds_mm[3], 310.0, 1e-9);
    infl_toolpath_free(ctx, &tp);
    CHECK(tp.paths == NULL && tp.num_paths == 0);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_partial_merge_keeps_rest(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    int k, found = 0;
    REQUIRE(ctx);
    add_segment(&b, 0, 0, 200, 0);
    add_segment(&b, 100, 1.0, 300, 1.0); /* overlaps the first for x in [100, 200] */
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    o.optimize_order = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.num_merged == 1);
    CHECK(tp.num_paths == 2);
    for (k = 0; k < tp.num_paths; k++) {
        double len = path_len(&tp.paths[k]);
        if (fabs(len - 200.0) < 1e-9) continue;
        found = 1;
        CHECK_NEAR(len, 100.0, 1.2); /* what is left of the second: x in [~200, 300] */
    }
    CHECK(found);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_teardrops(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    const infl_weld_path *p;
    int j;
    double maxd = 0, minx = 1e9, maxx = -1e9;
    REQUIRE(ctx);
    add_segment(&b, 100, 100, 200, 100); /* both ends free */
    add_segment(&b, 100, 200, 200, 200);
    add_segment(&b, 150, 202, 150, 260); /* its lower end touches the line y=200: no teardrop there */
    add_segment(&b, 230, 100, 300, 100); /* its right end is 4 mm from the next line: the drop would touch it */
    add_segment(&b, 304, 80, 304, 120);
    infl_toolpath_defaults(&o);
    o.optimize_order = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.num_teardrops == 5 + 1 + 2);
    REQUIRE(tp.num_paths == 5);
    CHECK_NEAR(tp.paths[3].points[2 * tp.paths[3].num_points - 2] - tp.offset_mm[0], 300.0, 1e-9);
    CHECK_NEAR(tp.paths[3].points[2 * tp.paths[3].num_points - 4] - tp.offset_mm[0], 230.0, 1e-9); /* no loop */
    p = &tp.paths[0];
    /* the weld still starts and ends at the segment's ends, loops added around them */
    CHECK_NEAR(p->points[0] - tp.offset_mm[0], 100.0, 1e-9);
    CHECK_NEAR(p->points[2 * p->num_points - 2] - tp.offset_mm[0], 200.0, 1e-9);
    for (j = 0; j < p->num_points; j++) {
        double x = p->points[2 * j] - tp.offset_mm[0], y = p->points[2 * j + 1] - tp.offset_mm[1];
        if (fabs(y - 100.0) > maxd) maxd = fabs(y - 100.0);
        if (x < minx) minx = x;
        if (x > maxx) maxx = x;
    }
    /* teardrop of centre-line width 2.3 mm: circle radius 1.15 centred 2.3 mm beyond the end */
    CHECK_NEAR(maxd, 1.15, 1e-9);
    CHECK_NEAR(minx, 100.0 - 3.45, 1e-9);
    CHECK_NEAR(maxx, 200.0 + 3.45, 1e-9);
    /* weld length = 100 + 2 x (two tangents 2 sqrt(3) r + arc of 240 deg) */
    CHECK_NEAR(path_len(p), 100.0 + 2 * (2 * sqrt(3.0) * 1.15 + 1.15 * 4.18879020478639), 0.06); /* arc as 16 chords */
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_inlet_gap(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    REQUIRE(ctx);
    add_rect(&b, INFL_CURVE_OUTLINE, 0, 0, 100, 100);
    infl_toolpath_defaults(&o);
    o.inlet_gap_mm = 12.0;
    o.inlet_position = 0.125; /* middle of the bottom edge */
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    REQUIRE(tp.num_paths == 1);
    CHECK(tp.num_inlet_gaps == 1);
    CHECK(tp.paths[0].closed == 0);
    CHECK_NEAR(tp.weld_length_mm, 400.0 - 12.0, 1e-9);
    {
        const infl_weld_path *p = &tp.paths[0];
        double a[2] = {p->points[0] - tp.offset_mm[0], p->points[1] - tp.offset_mm[1]};
        double z[2] = {p->points[2 * p->num_points - 2] - tp.offset_mm[0], p->points[2 * p->num_points - 1] - tp.offset_mm[1]};
        CHECK_NEAR(fabs(a[0] - z[0]), 12.0, 1e-9);
        CHECK_NEAR(a[1], 0.0, 1e-9);
        CHECK_NEAR(z[1], 0.0, 1e-9);
        CHECK_NEAR(0.5 * (a[0] + z[0]), 50.0, 1e-9);
    }
    infl_toolpath_free(ctx, &tp);
    o.inlet_gap_mm = 500.0;
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_INVALID_ARGUMENT);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_placement_rotates_to_fit(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    int k, j;
    REQUIRE(ctx);
    /* 2400 x 1000 sheet: does not fit 1560 wide unless turned by 90 degrees */
    add_rect(&b, INFL_CURVE_OUTLINE, 0, 0, 2400, 1000);
    add_segment(&b, 100, 500, 2300, 500);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK_NEAR(tp.rotation_deg, 90.0, 1e-9);
    CHECK_NEAR(tp.bounds_mm[2] - tp.bounds_mm[0], 1000.0, 1e-6);
    CHECK_NEAR(tp.bounds_mm[3] - tp.bounds_mm[1], 2400.0, 1e-6);
    for (k = 0; k < tp.num_paths; k++)
        for (j = 0; j < tp.paths[k].num_points; j++) {
            const double *q = tp.paths[k].points + 2 * j;
            CHECK(q[0] >= 10.0 - 1e-9 && q[0] <= 1550.0 + 1e-9 && q[1] >= 10.0 - 1e-9 && q[1] <= 2477.0 + 1e-9);
        }
    infl_toolpath_free(ctx, &tp);
    /* a diagonal strip only fits rotated by some angle between the axes */
    free_set(&b);
    {
        double c = cos(0.6), s = sin(0.6), L = 2700, wdt = 200, xy[8];
        xy[0] = 0; xy[1] = 0;
        xy[2] = L * c; xy[3] = L * s;
        xy[4] = L * c - wdt * s; xy[5] = L * s + wdt * c;
        xy[6] = -wdt * s; xy[7] = wdt * c;
        add_curve(&b, INFL_CURVE_OUTLINE, 1, xy, 4);
    }
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.rotation_deg != 0.0);
    CHECK(tp.bounds_mm[2] <= 1550.0 + 1e-9 && tp.bounds_mm[3] <= 2477.0 + 1e-9);
    CHECK_NEAR(tp.weld_length_mm, 2 * (2700 + 200), 1e-6);
    infl_toolpath_free(ctx, &tp);
    /* without rotation it does not fit */
    o.rotate = 0;
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_OUT_OF_BOUNDS);
    CHECK(tp.paths == NULL && tp.num_paths == 0);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_too_large_fails_cleanly(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    const char *msg;
    REQUIRE(ctx);
    add_rect(&b, INFL_CURVE_OUTLINE, 0, 0, 2000, 3000);
    infl_toolpath_defaults(&o);
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_OUT_OF_BOUNDS);
    CHECK(tp.paths == NULL && tp.num_paths == 0 && tp.pruned_locations == NULL);
    msg = infl_ctx_message(ctx);
    /* 2000 x 3000 at 0 deg: 460 mm too wide and 533 mm too long for 1540 x 2467 */
    CHECK_MSG(strstr(msg, "2000.0 x 3000.0") != NULL, "message: %s", msg);
    CHECK_MSG(strstr(msg, "460.0 mm in X and 533.0 mm in Y") != NULL, "message: %s", msg);
    /* bad options and curves are errors with the field named, not crashes */
    o.feed_mm_min = -5;
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "feed_mm_min") != NULL);
    infl_toolpath_defaults(&o);
    b.set.curves[0].points[3] = NAN;
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "curve 0 point 1") != NULL);
    b.set.curves[0].kind = 7;
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &tp), INFL_ERR_INVALID_ARGUMENT);
    CHECK_STATUS(infl_toolpath_plan(ctx, NULL, &o, &tp), INFL_ERR_INVALID_ARGUMENT);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

/* ---- ordering against independent references */

typedef struct ref_weld {
    int closed, n;
    const double *xy;
} ref_weld;

typedef struct ref_tour {
    int m;
    int *t, *rev, *start; /* per position */
    const ref_weld *w;
} ref_tour;

static const double *ref_entry(const ref_tour *r, int k) {
    const ref_weld *w = &r->w[r->t[k]];
    if (w->closed) return w->xy + 2 * r->start[k];
    return r->rev[k] ? w->xy + 2 * (w->n - 1) : w->xy;
}
static const double *ref_exit(const ref_tour *r, int k) {
    const ref_weld *w = &r->w[r->t[k]];
    if (w->closed) return w->xy + 2 * r->start[k];
    return r->rev[k] ? w->xy : w->xy + 2 * (w->n - 1);
}
static double ref_cost(const ref_tour *r) {
    static const double home[2] = {0, 0};
    double s = 0;
    const double *cur = home;
    int k;
    for (k = 0; k < r->m; k++) {
        s += dist(cur, ref_entry(r, k));
        cur = ref_exit(r, k);
    }
    return s + dist(cur, home);
}

/* plain O(n^2) nearest neighbour over every entry candidate */
static void ref_nearest(ref_tour *r) {
    double cur[2] = {0, 0};
    char *used = calloc((size_t)r->m, 1);
    int k, i, v;
    for (k = 0; k < r->m; k++) {
        double best = 1e300;
        int bi = -1, bv = 0;
        for (i = 0; i < r->m; i++) {
            const ref_weld *w = &r->w[i];
            if (used[i]) continue;
            for (v = 0; v < (w->closed ? w->n : 2); v++) {
                int vv = w->closed ? v : (v ? w->n - 1 : 0);
                double d = dist(cur, w->xy + 2 * vv);
                if (d < best) { best = d; bi = i; bv = vv; }
            }
        }
        used[bi] = 1;
        r->t[k] = bi;
        r->rev[k] = !r->w[bi].closed && bv != 0;
        r->start[k] = r->w[bi].closed ? bv : 0;
        memcpy(cur, ref_exit(r, k), sizeof cur);
    }
    free(used);
}

/* exhaustive 2-opt (every pair) + best direction / start, to convergence */
static void ref_two_opt(ref_tour *r) {
    int improved = 1, i, j, k, rounds = 0;
    while (improved && rounds++ < 1000) {
        double before = ref_cost(r);
        improved = 0;
        for (i = 0; i < r->m; i++)
            for (j = i; j < r->m; j++) {
                static const double home[2] = {0, 0};
                const double *a = i ? ref_exit(r, i - 1) : home, *b = j + 1 < r->m ? ref_entry(r, j + 1) : home;
                double gain = dist(a, ref_entry(r, i)) + dist(ref_exit(r, j), b) - dist(a, ref_exit(r, j)) -
                              dist(ref_entry(r, i), b);
                if (gain > 1e-9) {
                    int x = i, y = j;
                    while (x < y) {
                        int t = r->t[x], rv = r->rev[x], st = r->start[x];
                        r->t[x] = r->t[y]; r->rev[x] = r->rev[y]; r->start[x] = r->start[y];
                        r->t[y] = t; r->rev[y] = rv; r->start[y] = st;
                        x++; y--;
                    }
                    for (k = i; k <= j; k++) r->rev[k] ^= 1;
                }
            }
        for (k = 0; k < r->m; k++) {
            static const double home[2] = {0, 0};
            const ref_weld *w = &r->w[r->t[k]];
            const double *a = k ? ref_exit(r, k - 1) : home, *b = k + 1 < r->m ? ref_entry(r, k + 1) : home;
            if (!w->closed) {
                double c0 = dist(a, ref_entry(r, k)) + dist(ref_exit(r, k), b);
                r->rev[k] ^= 1;
                if (dist(a, ref_entry(r, k)) + dist(ref_exit(r, k), b) >= c0 - 1e-9) r->rev[k] ^= 1;
            } else {
                int v, bv = r->start[k];
                double bc = dist(a, w->xy + 2 * bv) + dist(w->xy + 2 * bv, b);
                for (v = 0; v < w->n; v++) {
                    double c = dist(a, w->xy + 2 * v) + dist(w->xy + 2 * v, b);
                    if (c < bc - 1e-9) { bc = c; bv = v; }
                }
                r->start[k] = bv;
            }
        }
        if (ref_cost(r) < before - 1e-9) improved = 1;
    }
}

static void random_instance(set_builder *b, uint64_t seed, int segments, int loops) {
    infl__rng rng;
    int k;
    infl__rng_seed(&rng, seed);
    for (k = 0; k < segments; k++) {
        double x = 20 + 960 * infl__rng_uniform(&rng), y = 20 + 960 * infl__rng_uniform(&rng);
        double a = 6.283185307179586 * infl__rng_uniform(&rng), l = 8 + 40 * infl__rng_uniform(&rng);
        add_segment(b, x, y, x + l * cos(a), y + l * sin(a));
    }
    for (k = 0; k < loops; k++)
        add_circle(b, INFL_CURVE_HOLE, 40 + 920 * infl__rng_uniform(&rng), 40 + 920 * infl__rng_uniform(&rng),
                   5 + 10 * infl__rng_uniform(&rng), 24);
}

static void test_order_vs_references(void) {
    infl_ctx *ctx = new_ctx();
    uint64_t seed;
    double worst_ratio = 0.0;
    REQUIRE(ctx);
    for (seed = 1; seed <= 6; seed++) {
        set_builder b = {{0, NULL}, 0};
        infl_toolpath_opts o;
        infl_toolpath tp;
        ref_tour r;
        ref_weld *w;
        double nn, opt, ours;
        int k, n = seed <= 3 ? 60 : 250;
        random_instance(&b, seed, n, n / 10);
        infl_toolpath_defaults(&o);
        o.teardrops = 0;
        o.merge_distance_mm = 0;
        o.min_curve_length_mm = 0;
        CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
        REQUIRE(tp.num_paths == b.set.num_curves);
        ours = recompute_travel(&tp);
        CHECK_NEAR(ours, tp.travel_length_mm, 1e-6);
        /* the references on the same welds (bed frame), as an unordered set */
        w = calloc((size_t)tp.num_paths, sizeof *w);
        r.m = tp.num_paths;
        r.t = calloc((size_t)r.m, sizeof(int));
        r.rev = calloc((size_t)r.m, sizeof(int));
        r.start = calloc((size_t)r.m, sizeof(int));
        r.w = w;
        for (k = 0; k < tp.num_paths; k++) {
            w[k].closed = tp.paths[k].closed;
            w[k].n = tp.paths[k].closed ? tp.paths[k].num_points - 1 : tp.paths[k].num_points;
            w[k].xy = tp.paths[k].points;
        }
        ref_nearest(&r);
        nn = ref_cost(&r);
        ref_two_opt(&r);
        opt = ref_cost(&r);
        CHECK_MSG(ours <= nn + 1e-6, "seed %d: travel %.3f > nearest neighbour %.3f", (int)seed, ours, nn);
        CHECK_MSG(ours <= 1.05 * opt, "seed %d: travel %.3f > 1.05 x exhaustive 2-opt %.3f", (int)seed, ours, opt);
        CHECK_NEAR(tp.nearest_neighbour_travel_mm, nn, 1e-6 * nn); /* same greedy rule */
        if (ours / opt > worst_ratio) worst_ratio = ours / opt;
        printf("    seed %d n %d: nn %.1f, 2-opt %.1f, ours %.1f (%.3f)\n", (int)seed, r.m, nn, opt, ours, ours / opt);
        free(w);
        free(r.t);
        free(r.rev);
        free(r.start);
        infl_toolpath_free(ctx, &tp);
        free_set(&b);
    }
    CHECK(worst_ratio > 0.0);
    infl_ctx_destroy(ctx);
}

static void test_input_order_kept_when_asked(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    int k;
    REQUIRE(ctx);
    random_instance(&b, 99, 30, 0);
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    o.optimize_order = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    REQUIRE(tp.num_paths == 30);
    for (k = 0; k < 30; k++) {
        CHECK(tp.paths[k].source == k);
        CHECK_NEAR(tp.paths[k].points[0] - tp.offset_mm[0], b.set.curves[k].points[0], 1e-9);
    }
    CHECK(tp.travel_length_mm == tp.nearest_neighbour_travel_mm);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static int cancel_progress(void *user, const char *stage, double f) {
    (void)user; (void)stage; (void)f;
    return 1;
}

static void test_deterministic_and_cancel(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath t1, t2;
    int k;
    REQUIRE(ctx);
    random_instance(&b, 7, 200, 20);
    add_rect(&b, INFL_CURVE_OUTLINE, 0, 0, 1000, 1000);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &t1));
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &t2));
    REQUIRE(t1.num_paths == t2.num_paths);
    for (k = 0; k < t1.num_paths; k++) {
        REQUIRE(t1.paths[k].num_points == t2.paths[k].num_points);
        CHECK(memcmp(t1.paths[k].points, t2.paths[k].points, sizeof(double) * 2 * (size_t)t1.paths[k].num_points) == 0);
    }
    CHECK(t1.travel_length_mm == t2.travel_length_mm && t1.num_merged == t2.num_merged && t1.num_pruned == t2.num_pruned);
    infl_toolpath_free(ctx, &t1);
    infl_toolpath_free(ctx, &t2);
    infl_ctx_set_progress(ctx, cancel_progress, NULL);
    CHECK_STATUS(infl_toolpath_plan(ctx, &b.set, &o, &t1), INFL_ERR_CANCELLED);
    CHECK(t1.paths == NULL);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_degenerate_curves(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    double one[2] = {50, 50}, same[6] = {60, 60, 60, 60, 60, 60}, two_closed[4] = {10, 10, 40, 10};
    double hairpin[6] = {100, 100, 200, 100, 100, 101};
    int k;
    REQUIRE(ctx);
    add_curve(&b, INFL_CURVE_FUSE, 0, one, 0);        /* no points */
    add_curve(&b, INFL_CURVE_FUSE, 0, one, 1);        /* one point */
    add_curve(&b, INFL_CURVE_FUSE, 1, same, 3);       /* all points equal */
    add_curve(&b, INFL_CURVE_HOLE, 1, two_closed, 2); /* "closed" with two points: welded as a segment */
    add_curve(&b, INFL_CURVE_FUSE, 0, hairpin, 3);    /* folds back 1 mm beside itself: not merged with itself */
    add_circle(&b, INFL_CURVE_HOLE, 300, 300, 20, 48);
    add_circle(&b, INFL_CURVE_HOLE, 300, 300, 20, 48); /* the same hole twice: one weld */
    infl_toolpath_defaults(&o);
    o.inlet_gap_mm = 10; /* no outline: no gap, no error */
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.num_inlet_gaps == 0);
    CHECK(tp.num_pruned == 2); /* the one-point and the all-equal curve; the empty one is ignored */
    CHECK(tp.num_teardrops == 0); /* the hairpin's ends touch its own weld */
    CHECK(tp.num_merged == 1);
    CHECK(tp.num_paths == 3);
    for (k = 0; k < tp.num_paths; k++) {
        CHECK(tp.paths[k].num_points >= 2);
        if (tp.paths[k].source == 4) CHECK_NEAR(path_len(&tp.paths[k]), 100 + hypot(100, 1), 1e-9);
    }
    CHECK_NEAR(tp.travel_length_mm, recompute_travel(&tp), 1e-6);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_mirror(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    const infl_weld_path *p;
    REQUIRE(ctx);
    add_segment(&b, 0, 0, 100, 0);
    add_segment(&b, 0, 0, 0, 50); /* an L: mirrored, the short arm points down, then placed */
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    o.merge_distance_mm = 0;
    o.optimize_order = 0;
    o.mirror_y = 1;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    REQUIRE(tp.num_paths == 2);
    p = &tp.paths[1];
    /* y -> -y, then the box starts at the margin: the arm runs from y = 60 down to 10 */
    CHECK_NEAR(p->points[1], 60.0, 1e-9);
    CHECK_NEAR(p->points[3], 10.0, 1e-9);
    CHECK_NEAR(tp.paths[0].points[1], 60.0, 1e-9);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_shallow_crossing_keeps_seal(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    double th = 15.0 * 3.14159265358979323846 / 180.0, removed;
    int k;
    REQUIRE(ctx);
    add_segment(&b, 0, 100, 400, 100); /* the longer weld is kept */
    add_segment(&b, 200 - 150 * cos(th), 100 - 150 * sin(th), 200 + 150 * cos(th), 100 + 150 * sin(th)); /* crosses it at 15 deg */
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK(tp.num_merged == 1);
    REQUIRE(tp.num_paths == 3);
    removed = 300.0;
    for (k = 0; k < tp.num_paths; k++)
        if (tp.paths[k].source == 1) removed -= path_len(&tp.paths[k]);
    /* only where it runs inside the other band (|offset| < 1.15 mm): 2 x 1.15 / sin 15 = 8.9 mm,
       give or take a sample (1.15 mm) at each end; not the 17.8 mm of the whole 2.3 mm zone */
    CHECK_NEAR(removed, 2 * 1.15 / sin(th), 2.4);
    CHECK_NEAR(tp.merged_locations[0], 200.0, 1.2);
    CHECK_NEAR(tp.merged_locations[1], 100.0, 0.4);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_defaults),
        TEST(test_prune_and_merge_report),
        TEST(test_partial_merge_keeps_rest),
        TEST(test_teardrops),
        TEST(test_inlet_gap),
        TEST(test_placement_rotates_to_fit),
        TEST(test_too_large_fails_cleanly),
        TEST(test_order_vs_references),
        TEST(test_input_order_kept_when_asked),
        TEST(test_deterministic_and_cancel),
        TEST(test_degenerate_curves),
        TEST(test_mirror),
        TEST(test_shallow_crossing_keeps_seal),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
