/* tests of db: splines (interpolation, 4th-order convergence, derivatives), hull,
   file format (round trip, corrupt files), sampling driver (shards, merge, cancel). */
#include "../harness.h"
#include "db/db.h"

static infl_ctx *new_ctx(int threads) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = threads;
    infl_ctx_create(&ctx, &cfg);
    return ctx;
}

/* a smooth test function of up to 3 parameters, 2 outputs */
static void smooth_fn(const double *p, int d, double *v) {
    double x = p[0], y = d > 1 ? p[1] : 0.3, z = d > 2 ? p[2] : 0.7;
    v[0] = sin(1.3 * x) * cos(0.7 * y) + exp(0.4 * z);
    v[1] = 1.0 / (1.5 + x * y) + z * z * x;
}

static infl_status fit_smooth(infl_ctx *ctx, int d, int n, infl__db_spline *s) {
    int32_t counts[3] = {n, n, n};
    double lo[3] = {-0.5, 0.1, 0.0}, hi[3] = {1.0, 1.2, 0.8};
    int64_t nodes = 1, k;
    double *vals;
    int j;
    infl_status st;
    for (j = 0; j < d; j++) nodes *= n;
    vals = (double *)malloc(sizeof(double) * 2 * (size_t)nodes);
    for (k = 0; k < nodes; k++) {
        double p[3];
        int64_t r = k;
        for (j = 0; j < d; j++) {
            p[j] = lo[j] + (hi[j] - lo[j]) * (double)(r % n) / (n - 1);
            r /= n;
        }
        smooth_fn(p, d, vals + 2 * k);
    }
    st = infl__db_spline_fit(ctx, d, counts, lo, hi, 2, vals, s);
    free(vals);
    return st;
}

static double max_error(const infl__db_spline *s, int d) {
    double err = 0;
    int k, j;
    infl__rng rng;
    infl__rng_seed(&rng, 7);
    for (k = 0; k < 2000; k++) {
        double p[3], v[2], w[2];
        double lo[3] = {-0.5, 0.1, 0.0}, hi[3] = {1.0, 1.2, 0.8};
        for (j = 0; j < d; j++) p[j] = lo[j] + (hi[j] - lo[j]) * infl__rng_uniform(&rng);
        infl__db_spline_eval(s, p, v, NULL, NULL);
        smooth_fn(p, d, w);
        for (j = 0; j < 2; j++) err = fmax(err, fabs(v[j] - w[j]));
    }
    return err;
}

static void test_spline_interpolates_nodes(void) {
    infl_ctx *ctx = new_ctx(1);
    int d;
    for (d = 1; d <= 3; d++) {
        infl__db_spline s;
        int32_t i0, i1;
        REQUIRE(fit_smooth(ctx, d, 6, &s) == INFL_OK);
        for (i0 = 0; i0 < 6; i0++)
            for (i1 = 0; i1 < (d > 1 ? 6 : 1); i1++) {
                double p[3] = {-0.5 + 1.5 * i0 / 5.0, 0.1 + 1.1 * i1 / 5.0, 0.8}, v[2], w[2];
                infl__db_spline_eval(&s, p, v, NULL, NULL);
                smooth_fn(p, d, w);
                CHECK_NEAR(v[0], w[0], 1e-12);
                CHECK_NEAR(v[1], w[1], 1e-12);
            }
        infl__db_spline_free(ctx, &s);
    }
    infl_ctx_destroy(ctx);
}

static void test_spline_fourth_order(void) {
    infl_ctx *ctx = new_ctx(1);
    int d;
    for (d = 1; d <= 3; d++) {
        infl__db_spline a, b;
        double ea, eb, rate;
        int n = d == 3 ? 13 : 12;
        REQUIRE(fit_smooth(ctx, d, n, &a) == INFL_OK);
        REQUIRE(fit_smooth(ctx, d, 2 * n - 1, &b) == INFL_OK);
        ea = max_error(&a, d);
        eb = max_error(&b, d);
        rate = log(ea / eb) / log(2.0);
        CHECK_MSG(rate > 3.4, "d=%d: errors %.3g -> %.3g, rate %.2f (want ~4)", d, ea, eb, rate);
        infl__db_spline_free(ctx, &a);
        infl__db_spline_free(ctx, &b);
    }
    infl_ctx_destroy(ctx);
}

static void test_spline_derivatives(void) {
    infl_ctx *ctx = new_ctx(1);
    int d;
    for (d = 1; d <= 3; d++) {
        infl__db_spline s;
        double p[3] = {0.234, 0.567, 0.345}, v[2], g[6], h[18];
        int c, k, l;
        REQUIRE(fit_smooth(ctx, d, 7, &s) == INFL_OK);
        infl__db_spline_eval(&s, p, v, g, h);
        for (k = 0; k < d; k++) {
            double pp[3], pm[3], vp[2], vm[2], gp[6], gm[6], e = 1e-6;
            memcpy(pp, p, sizeof p);
            memcpy(pm, p, sizeof p);
            pp[k] += e;
            pm[k] -= e;
            infl__db_spline_eval(&s, pp, vp, gp, NULL);
            infl__db_spline_eval(&s, pm, vm, gm, NULL);
            for (c = 0; c < 2; c++) {
                CHECK_NEAR(g[c * d + k], (vp[c] - vm[c]) / (2 * e), 1e-7);
                for (l = 0; l < d; l++) CHECK_NEAR(h[(c * d + l) * d + k], (gp[c * d + l] - gm[c * d + l]) / (2 * e), 1e-6);
            }
        }
        infl__db_spline_free(ctx, &s);
    }
    infl_ctx_destroy(ctx);
}

static void test_small_grids(void) {
    infl_ctx *ctx = new_ctx(1);
    int n;
    for (n = 1; n <= 4; n++) {
        /* a quadratic is reproduced exactly by 3+ points (not-a-knot / parabola) */
        int32_t counts[1] = {n};
        double lo[1] = {0}, hi[1] = {n > 1 ? 2.0 : 0.0}, vals[4], v, g;
        infl__db_spline s;
        int i;
        for (i = 0; i < n; i++) {
            double x = n > 1 ? 2.0 * i / (n - 1) : 0;
            vals[i] = 1 + 2 * x - 0.5 * x * x;
        }
        REQUIRE(infl__db_spline_fit(ctx, 1, counts, lo, hi, 1, vals, &s) == INFL_OK);
        {
            double x = n > 1 ? 0.77 : 0.0;
            infl__db_spline_eval(&s, &x, &v, &g, NULL);
            if (n >= 3) {
                CHECK_NEAR(v, 1 + 2 * x - 0.5 * x * x, 1e-12);
                CHECK_NEAR(g, 2 - x, 1e-12);
            } else if (n == 1) {
                CHECK_NEAR(v, 1.0, 0);
                CHECK_NEAR(g, 0.0, 0);
            }
        }
        infl__db_spline_free(ctx, &s);
    }
    infl_ctx_destroy(ctx);
}

static void test_hull_and_projection(void) {
    infl_ctx *ctx = new_ctx(1);
    double pts[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5, 0.2, 0.7, 1, 0.5, 0, 0};
    double hull[16], px, py;
    int32_t m = infl_convex_hull_2d(ctx, pts, 8, hull);
    CHECK(m == 4);
    /* counter-clockwise */
    {
        double area = 0;
        int i;
        for (i = 0; i < m; i++) area += hull[2 * i] * hull[2 * ((i + 1) % m) + 1] - hull[2 * ((i + 1) % m)] * hull[2 * i + 1];
        CHECK_NEAR(area / 2, 1.0, 1e-15);
    }
    CHECK(infl_convex_polygon_project(hull, m, 0.3, 0.4, &px, &py) == 1 && px == 0.3 && py == 0.4);
    CHECK(infl_convex_polygon_project(hull, m, 2.0, 0.5, &px, &py) == 0);
    CHECK_NEAR(px, 1.0, 1e-15);
    CHECK_NEAR(py, 0.5, 1e-15);
    infl_convex_polygon_project(hull, m, -1.0, -2.0, &px, &py);
    CHECK_NEAR(px, 0.0, 1e-15);
    CHECK_NEAR(py, 0.0, 1e-15);
    infl_ctx_destroy(ctx);
}

/* synthetic sampler: smooth "properties" of p; fails where p0 > 0.85 */
static infl_status synthetic_sampler(void *user, infl_ctx *ctx, const double *p, infl_db_sample *out) {
    (void)user;
    if (p[0] > 0.85) return infl__error(ctx, INFL_ERR_NOT_CONVERGED, "synthetic failure");
    out->s[0] = 0.64 + 0.2 * p[0];
    out->s[1] = 1.0 - 0.3 * p[0] * p[0];
    out->cs[0] = 10 + p[0]; out->cs[1] = 20; out->cs[2] = 3; out->cs[3] = 4 + p[0];
    out->q[0] = 1 + p[0]; out->q[1] = 0.5; out->q[2] = 2 - p[0];
    out->flags = INFL_DB_PLANAR;
    out->newton_iterations = 7;
    out->seconds = 0.001;
    return INFL_OK;
}

static void make_header(infl_database *db, int n) {
    memset(db, 0, sizeof *db);
    snprintf(db->family, sizeof db->family, "synthetic");
    db->num_params = 1;
    snprintf(db->param_names[0], sizeof db->param_names[0], "A");
    db->lower[0] = 0;
    db->upper[0] = 0.9;
    db->counts[0] = n;
    db->young_mpa = 300;
    db->thickness_mm = 0.075;
    db->cell_size_mm = 5;
    db->pressure_kpa = 300;
    db->pi = 0.3 * 5 / (300 * 0.075);
    db->shard_count = 1;
    db->num_samples = n;
}

static void test_sampling_shards_merge_and_files(void) {
    infl_ctx *ctx = new_ctx(2);
    infl_database full, parts[3], merged, back;
    char path[256];
    int i;
    make_header(&full, 31);
    full.samples = (infl_db_sample *)infl_malloc(ctx, sizeof(infl_db_sample) * 31);
    CHECK_OK(infl__db_sample_grid(ctx, &full, 0, synthetic_sampler, NULL));
    CHECK(full.samples[30].flags == INFL_DB_FAILED);
    CHECK(full.samples[3].flags == INFL_DB_PLANAR);
    for (i = 0; i < 3; i++) {
        make_header(&parts[i], 31);
        parts[i].shard_index = i;
        parts[i].shard_count = 3;
        parts[i].samples = (infl_db_sample *)infl_malloc(ctx, sizeof(infl_db_sample) * 31);
        CHECK_OK(infl__db_sample_grid(ctx, &parts[i], 0, synthetic_sampler, NULL));
        /* shards go through files */
        snprintf(path, sizeof path, "build/test-tmp/db_shard%d.txt", i);
        CHECK_OK(infl_database_write(ctx, path, &parts[i]));
        infl_database_free(ctx, &parts[i]);
        CHECK_OK(infl_database_read(ctx, path, &parts[i]));
    }
    CHECK(parts[1].samples[0].flags == INFL_DB_MISSING && !(parts[1].samples[1].flags & INFL_DB_MISSING));
    CHECK_OK(infl_database_merge(ctx, parts, 3, &merged));
    CHECK(merged.shard_count == 1);
    infl_test_path(path, sizeof path, "db_full.txt");
    CHECK_OK(infl_database_write(ctx, path, &full));
    CHECK_OK(infl_database_read(ctx, path, &back));
    for (i = 0; i < 31; i++) {
        CHECK(memcmp(&back.samples[i], &merged.samples[i], sizeof(infl_db_sample)) == 0);
        CHECK(back.samples[i].s[0] == full.samples[i].s[0]);
    }
    /* model: the failed tail is masked, the box shrinks */
    {
        infl_material_model *m = NULL;
        double lo, hi, v[9];
        double p = 0.5;
        CHECK_OK(infl_material_model_create(ctx, &back, &m));
        REQUIRE(m != NULL);
        infl_material_model_bounds(m, &lo, &hi);
        CHECK_NEAR(lo, 0.0, 0);
        CHECK_NEAR(hi, 0.84, 1e-12);
        infl_material_model_eval(m, &p, v, NULL, NULL);
        CHECK_NEAR(v[0], 0.74, 1e-12);
        CHECK_NEAR(v[1], 1.0 - 0.075, 1e-12);
        CHECK_NEAR(v[8], 1.5, 1e-12);
        CHECK(infl_material_model_hull(m, NULL) >= 3);
        infl_material_model_free(ctx, m);
    }
    infl_database_free(ctx, &full);
    infl_database_free(ctx, &merged);
    infl_database_free(ctx, &back);
    for (i = 0; i < 3; i++) infl_database_free(ctx, &parts[i]);
    infl_ctx_destroy(ctx);
}

static int cancel_now(void *user, const char *stage, double f) {
    (void)user;
    (void)stage;
    return f > 0.2;
}

static void test_sampling_cancel(void) {
    infl_ctx *ctx = new_ctx(1);
    infl_database db;
    make_header(&db, 40);
    db.samples = (infl_db_sample *)infl_malloc(ctx, sizeof(infl_db_sample) * 40);
    infl_ctx_set_progress(ctx, cancel_now, NULL);
    CHECK_STATUS(infl__db_sample_grid(ctx, &db, 0, synthetic_sampler, NULL), INFL_ERR_CANCELLED);
    infl_database_free(ctx, &db);
    infl_ctx_destroy(ctx);
}

static void test_corrupt_files(void) {
    static const char *cases[][2] = {
        {"", "empty"},
        {"hello\n", "not an inflatable"},
        {"inflatable-database 2\n", "version"},
        {"inflatable-database 1\nfamily x\nparams 4\n", "1, 2 or 3"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 -3\n", "count"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.5\n", "pi does not"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 2\n"
         "0 1 1 1 1 1 1 1 1 1 1 3 0.1\n", "truncated"},
        {"inflatable-database 1\nfamily x\nparams 2\nparam A 0 1 3000\nparam B 0 1 3000\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 4000000\n", "larger"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 1\n"
         "0 nan 1 1 1 1 1 1 1 1 1 3 0.1\nend\n", "stretch"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 1\n"
         "0 1 1 nan 1 1 1 1 1 1 1 3 0.1\nend\n", "planar"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 1\n"
         "0 1 1 nan 1 1 1 1 1 1 1 3 0.1\nend\n", "planar"},
        {"inflatable-database 1\nfamily x\nparams 1\nparam A 0 1 3\nmaterial 300 0.075 5 300\npi 0.066666666666666666\n"
         "shard 0 1\ncolumns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds\nsamples 2\n"
         "1 1 1 1 1 1 1 1 1 1 1 3 0.1\n0 1 1 1 1 1 1 1 1 1 1 3 0.1\nend\n", "increase"},
    };
    infl_ctx *ctx = new_ctx(1);
    size_t k;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        infl_database db;
        infl_status st = infl_database_read_memory(ctx, cases[k][0], strlen(cases[k][0]), "t.db", &db);
        CHECK_STATUS(st, INFL_ERR_PARSE);
        CHECK_MSG(strstr(infl_ctx_message(ctx), cases[k][1]) != NULL, "case %zu: message '%s' lacks '%s'", k,
                  infl_ctx_message(ctx), cases[k][1]);
        CHECK_MSG(strstr(infl_ctx_message(ctx), "t.db") != NULL, "message names the file: %s", infl_ctx_message(ctx));
        CHECK(db.samples == NULL);
    }
    infl_ctx_destroy(ctx);
}

static void test_plot_png(void) {
    infl_ctx *ctx = new_ctx(1);
    infl_database db;
    char path[256], *data = NULL;
    size_t size = 0;
    make_header(&db, 12);
    db.samples = (infl_db_sample *)infl_malloc(ctx, sizeof(infl_db_sample) * 12);
    CHECK_OK(infl__db_sample_grid(ctx, &db, 0, synthetic_sampler, NULL));
    infl_test_path(path, sizeof path, "db_plot.png");
    CHECK_OK(infl_database_plot(ctx, &db, path));
    CHECK_OK(infl__read_file(ctx, path, 0, &data, &size));
    CHECK(size > 1000 && memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0);
    infl__free(ctx, data);
    /* a non-planar sample without stiffnesses (NaN, as in the built-in data) is left
       out: the plot of the rest is the same file */
    {
        char *with_nan = NULL;
        size_t with_nan_size = 0;
        db.samples[3].flags = INFL_DB_RESTARTED;
        db.samples[3].cs[0] = db.samples[3].q[0] = NAN;
        db.samples[3].s[0] = 7.0; /* far outside: would change the axes if drawn */
        CHECK_OK(infl_database_plot(ctx, &db, path));
        CHECK_OK(infl__read_file(ctx, path, 0, &with_nan, &with_nan_size));
        db.samples[3].flags = INFL_DB_FAILED;
        CHECK_OK(infl_database_plot(ctx, &db, path));
        CHECK_OK(infl__read_file(ctx, path, 0, &data, &size));
        CHECK(with_nan_size == size && with_nan && data && memcmp(with_nan, data, size) == 0);
        infl__free(ctx, with_nan);
        infl__free(ctx, data);
    }
    /* nothing solved: a clear error, no file */
    {
        int k;
        for (k = 0; k < 12; k++) db.samples[k].flags = INFL_DB_FAILED;
        infl_test_path(path, sizeof path, "db_plot_none.png");
        remove(path);
        CHECK_STATUS(infl_database_plot(ctx, &db, path), INFL_ERR_INVALID_ARGUMENT);
        CHECK(fopen(path, "rb") == NULL);
    }
    infl_database_free(ctx, &db);
    infl_ctx_destroy(ctx);
}

static void test_scaling(void) {
    infl_ctx *ctx = new_ctx(1);
    infl_database db;
    make_header(&db, 2);
    /* Pi = 0.3 MPa * 5 mm / (300 MPa * 0.075 mm) = 0.0667; at L = 10 mm: p = 150 kPa */
    CHECK_NEAR(infl_database_pressure_for_cell_size(&db, 10.0, 300, 0.075), 150.0, 1e-9);
    CHECK_OK(infl_database_check_scaling(ctx, &db, 10.0, 150.0, 300, 0.075, 1e-6));
    CHECK_STATUS(infl_database_check_scaling(ctx, &db, 10.0, 300.0, 300, 0.075, 1e-6), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "150 kPa") != NULL);
    infl_ctx_destroy(ctx);
}

/* The built-in cosine, dash and elliptic-hole data equal a fresh run of the same
   samples (a few of each grid, to stay fast; make builtin-db regenerates them all). */
static void test_builtin_equals_fresh_run(void) {
    const infl_database *db = infl_database_builtin("cosine");
    const infl_pattern_family *fam = infl_pattern_family_find("cosine");
    infl_ctx *ctx = new_ctx(1);
    static const int32_t picks[] = {0, 13, 31}; /* 13 buckles: non-planar in the data */
    size_t k;
    REQUIRE(db != NULL && fam != NULL);
    CHECK(db->num_params == 1 && db->counts[0] == 50 && db->num_samples == 50);
    CHECK(infl_database_builtin("no_such_family") == NULL);
    for (k = 0; k < sizeof picks / sizeof picks[0]; k++) {
        infl_homog_opts o;
        infl_homog_result r;
        double a = infl_database_param_value(db, 0, picks[k]);
        const infl_db_sample *s = &db->samples[picks[k]];
        infl_homog_opts_defaults(&o);
        o.cell_size_mm = db->cell_size_mm;
        o.pressure_kpa = db->pressure_kpa;
        o.young_mpa = db->young_mpa;
        o.thickness_mm = db->thickness_mm;
        CHECK_OK(infl_homogenize_cell(ctx, fam, &a, &o, &r));
        CHECK(r.planar == !!(s->flags & INFL_DB_PLANAR));
        CHECK_REL(r.s[0], s->s[0], 1e-9);
        CHECK_REL(r.s[1], s->s[1], 1e-9);
        if (!r.planar) continue;
        CHECK_REL(r.Cs[0], s->cs[0], 1e-9);
        CHECK_REL(r.Cs[8], s->cs[3], 1e-9);
        CHECK_REL(r.q[0], s->q[0], 1e-7);
        CHECK_REL(r.q[4], s->q[2], 1e-9);
    }
    /* dash (2 parameters): one interior sample */
    {
        const infl_database *dd = infl_database_builtin("dash");
        const infl_pattern_family *df = infl_pattern_family_find("dash");
        infl_homog_opts o;
        infl_homog_result r;
        double p[2];
        REQUIRE(dd != NULL && df != NULL);
        CHECK(dd->num_params == 2 && dd->counts[0] == 10 && dd->counts[1] == 9);
        p[0] = infl_database_param_value(dd, 0, 5);
        p[1] = infl_database_param_value(dd, 1, 4);
        infl_homog_opts_defaults(&o);
        CHECK_OK(infl_homogenize_cell(ctx, df, p, &o, &r));
        CHECK(r.planar == !!(dd->samples[5 + 10 * 4].flags & INFL_DB_PLANAR));
        CHECK_REL(r.s[0], dd->samples[5 + 10 * 4].s[0], 1e-9);
        CHECK_REL(r.s[1], dd->samples[5 + 10 * 4].s[1], 1e-9);
    }
    /* elliptic holes (3 parameters, the paper's 14 x 9 x 6 grid): two of the fastest
       planar samples, all nine coefficients */
    {
        const infl_database *de = infl_database_builtin("elliptic_holes");
        const infl_pattern_family *ef = infl_pattern_family_find("elliptic_holes");
        static const int32_t epicks[] = {253, 504};
        REQUIRE(de != NULL && ef != NULL);
        CHECK(de->num_params == 3 && de->counts[0] == 14 && de->counts[1] == 9 && de->counts[2] == 6);
        CHECK(de->num_samples == 756);
        for (k = 0; k < sizeof epicks / sizeof epicks[0]; k++) {
            const infl_db_sample *s = &de->samples[epicks[k]];
            infl_homog_opts o;
            infl_homog_result r;
            double p[3];
            int32_t j, rest = epicks[k];
            for (j = 0; j < 3; j++) {
                p[j] = infl_database_param_value(de, j, rest % de->counts[j]);
                rest /= de->counts[j];
            }
            infl_homog_opts_defaults(&o);
            o.cell_size_mm = de->cell_size_mm;
            o.pressure_kpa = de->pressure_kpa;
            o.young_mpa = de->young_mpa;
            o.thickness_mm = de->thickness_mm;
            CHECK_OK(infl_homogenize_cell(ctx, ef, p, &o, &r));
            CHECK(s->flags == INFL_DB_PLANAR && r.planar);
            CHECK_REL(r.s[0], s->s[0], 1e-9);
            CHECK_REL(r.s[1], s->s[1], 1e-9);
            CHECK_REL(r.Cs[0], s->cs[0], 1e-9);
            CHECK_REL(r.Cs[4], s->cs[1], 1e-9);
            CHECK_REL(r.Cs[1], s->cs[2], 1e-7);
            CHECK_REL(r.Cs[8], s->cs[3], 1e-9);
            CHECK_REL(r.q[0], s->q[0], 1e-7);
            CHECK_REL(r.q[2], s->q[1], 1e-9);
            CHECK_REL(r.q[4], s->q[2], 1e-9);
        }
    }
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_spline_interpolates_nodes), TEST(test_spline_fourth_order), TEST(test_spline_derivatives),
        TEST(test_small_grids), TEST(test_hull_and_projection), TEST(test_sampling_shards_merge_and_files),
        TEST(test_sampling_cancel), TEST(test_corrupt_files), TEST(test_plot_png), TEST(test_scaling),
        TEST(test_builtin_equals_fresh_run),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
