/* tests of design/lscm.c, flatten_local_global.c, flatten_overlap.c: LSCM reproduces
   a planar mesh up to similarity; a developable cylinder patch flattens isometrically;
   a spherical cap and a saddle get non-uniform contraction inside the hull; the hull
   projection; determinism; overlap detection. */
#include "../harness.h"
#include "design/design.h"
#include "design_test_meshes.h"

static infl_ctx *ctx_new(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

static void test_hull_projection(void) {
    infl_ctx *ctx = ctx_new();
    double square[8] = {1, 1, 1.5, 1, 1.5, 1.5, 1, 1.5}, cw[8] = {1, 1, 1, 1.5, 1.5, 1.5, 1.5, 1};
    double seg[4] = {1, 1, 2, 1}, pt[2] = {1.2, 1.1}, out[2];
    double concave[8] = {1, 1, 2, 1, 1.2, 1.2, 1, 2}, negative[2] = {1, -1};
    infl_stretch_hull h = {4, square};
    double p_in[2] = {1.2, 1.3}, p_out[2] = {2, 1.2}, p_corner[2] = {0, 0};
    REQUIRE(ctx);
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_in, out));
    CHECK(out[0] == 1.2 && out[1] == 1.3);
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_out, out));
    CHECK_NEAR(out[0], 1.5, 1e-15);
    CHECK_NEAR(out[1], 1.2, 1e-15);
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_corner, out));
    CHECK(out[0] == 1 && out[1] == 1);
    h.points = cw;
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_in, out));
    CHECK(out[0] == 1.2 && out[1] == 1.3);
    h.num_points = 2;
    h.points = seg;
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_in, out));
    CHECK_NEAR(out[0], 1.2, 1e-15);
    CHECK_NEAR(out[1], 1, 1e-15);
    h.num_points = 1;
    h.points = pt;
    CHECK_OK(infl_stretch_hull_project(ctx, &h, p_in, out));
    CHECK(out[0] == 1.2 && out[1] == 1.1);
    h.num_points = 4;
    h.points = concave;
    CHECK_STATUS(infl_stretch_hull_project(ctx, &h, p_in, out), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "not convex") != NULL);
    h.num_points = 1;
    h.points = negative;
    CHECK_STATUS(infl_stretch_hull_project(ctx, &h, p_in, out), INFL_ERR_INVALID_ARGUMENT);
    h.num_points = 0;
    CHECK_STATUS(infl_stretch_hull_project(ctx, &h, p_in, out), INFL_ERR_INVALID_ARGUMENT);
    infl_ctx_destroy(ctx);
}

/* least-squares similarity z' = a z + b (complex) from p to q; returns the max residual */
static double similarity_residual(const double *p3, const double *uv, int32_t n) {
    double mpx = 0, mpy = 0, mqx = 0, mqy = 0, sre = 0, sim = 0, spp = 0, ar, ai, res = 0;
    int32_t i;
    for (i = 0; i < n; i++) { mpx += p3[3 * i] / n; mpy += p3[3 * i + 1] / n; mqx += uv[2 * i] / n; mqy += uv[2 * i + 1] / n; }
    for (i = 0; i < n; i++) {
        double px = p3[3 * i] - mpx, py = p3[3 * i + 1] - mpy, qx = uv[2 * i] - mqx, qy = uv[2 * i + 1] - mqy;
        sre += qx * px + qy * py;  /* Re(q conj p) */
        sim += qy * px - qx * py;  /* Im(q conj p) */
        spp += px * px + py * py;
    }
    ar = sre / spp;
    ai = sim / spp;
    for (i = 0; i < n; i++) {
        double px = p3[3 * i] - mpx, py = p3[3 * i + 1] - mpy, qx = uv[2 * i] - mqx, qy = uv[2 * i + 1] - mqy;
        double rx = ar * px - ai * py - qx, ry = ai * px + ar * py - qy;
        res = fmax(res, sqrt(rx * rx + ry * ry));
    }
    return res / sqrt(ar * ar + ai * ai);
}


static void test_svd2_rotations(void) {
    infl__rng rng;
    int trial;
    double worst = 0;
    infl__rng_seed(&rng, 11);
    for (trial = 0; trial < 2000; trial++) {
        double j[4], u[4], s[2], v[4], r[4], us[2], uu[4], vv[4];
        int k;
        for (k = 0; k < 4; k++) j[k] = 4 * infl__rng_uniform(&rng) - 2;
        if (trial % 7 == 0) { j[2] = -j[1]; j[3] = j[0]; }        /* conformal: s0 = s1 */
        if (trial % 11 == 0) { j[2] = j[1]; j[3] = -j[0]; }       /* anticonformal */
        infl__design_svd2_rot(j, u, s, v);
        for (k = 0; k < 4; k++) {
            int row = k / 2, col = k % 2;
            r[k] = u[2 * row] * s[0] * v[2 * col] + u[2 * row + 1] * s[1] * v[2 * col + 1];
            worst = fmax(worst, fabs(r[k] - j[k]));
        }
        CHECK_NEAR(u[0] * u[3] - u[1] * u[2], 1, 1e-12);
        CHECK_NEAR(v[0] * v[3] - v[1] * v[2], 1, 1e-12);
        CHECK(s[0] >= fabs(s[1]) - 1e-14);
        CHECK((s[1] < 0) == (j[0] * j[3] - j[1] * j[2] < 0) || fabs(s[1]) < 1e-12);
        infl__sd_svd2_signed(j, uu, us, vv);
        CHECK_NEAR(s[0], us[0], 1e-12);
        CHECK_NEAR(s[1], us[1], 1e-12);
    }
    CHECK_MSG(worst < 1e-12, "reconstruction error %g", worst);
}

static void test_lscm_planar_similarity(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double *uv;
    int32_t v;
    infl__rng rng;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 12, 9, 0, 3, 0, 2, &m));
    infl__rng_seed(&rng, 7);
    for (v = 0; v < m.num_vertices; v++) { /* jitter, then place in a tilted plane */
        double *p = m.vertices + 3 * v, x = p[0] + 0.05 * (infl__rng_uniform(&rng) - 0.5),
               y = p[1] + 0.05 * (infl__rng_uniform(&rng) - 0.5);
        p[0] = x; p[1] = y; p[2] = 0;
    }
    uv = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    CHECK_OK(infl_lscm(ctx, &m, NULL, uv));
    CHECK_MSG(similarity_residual(m.vertices, uv, m.num_vertices) < 1e-9, "residual %g",
              similarity_residual(m.vertices, uv, m.num_vertices));
    /* area rescale makes it an isometry: the flat area equals the 3D area */
    {
        double area = 0;
        int32_t t;
        for (t = 0; t < m.num_triangles; t++) {
            const double *a = uv + 2 * m.triangles[3 * t], *b = uv + 2 * m.triangles[3 * t + 1], *c = uv + 2 * m.triangles[3 * t + 2];
            area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        }
        CHECK_NEAR(area, 6.0, 0.02);
    }
    free(uv);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static double max_edge_length_error(const infl_mesh *m, const double *uv) {
    double e = 0;
    int32_t t;
    int k;
    for (t = 0; t < m->num_triangles; t++)
        for (k = 0; k < 3; k++) {
            int32_t a = m->triangles[3 * t + k], b = m->triangles[3 * t + (k + 1) % 3];
            const double *p = m->vertices + 3 * a, *q = m->vertices + 3 * b;
            double l3 = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
            double l2 = sqrt((uv[2 * a] - uv[2 * b]) * (uv[2 * a] - uv[2 * b]) + (uv[2 * a + 1] - uv[2 * b + 1]) * (uv[2 * a + 1] - uv[2 * b + 1]));
            e = fmax(e, fabs(l3 - l2) / l3);
        }
    return e;
}

static void test_developable_isometric(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double one[2] = {1, 1};
    infl_stretch_hull h = {1, one};
    infl_flatten_result r;
    int32_t t;
    REQUIRE(ctx);
    REQUIRE(tm_cylinder_patch(ctx, 20, 1.0, 0.8, &m));
    CHECK_OK(infl_flatten(ctx, &m, &h, NULL, &r));
    CHECK(r.converged);
    CHECK_MSG(r.fit_energy < 1e-20, "fit energy %g", r.fit_energy);
    CHECK_MSG(max_edge_length_error(&m, r.flat_positions) < 1e-9, "edge error %g",
              max_edge_length_error(&m, r.flat_positions));
    for (t = 0; t < m.num_triangles; t++) {
        CHECK_NEAR(r.frames.sigma[2 * t], 1, 1e-9);
        CHECK_NEAR(r.frames.sigma[2 * t + 1], 1, 1e-9);
    }
    CHECK(!r.overlap_before.overlapping);
    infl_flatten_result_free(ctx, &r);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void check_curved(const infl_mesh *m, infl_ctx *ctx, const char *name) {
    double square[8] = {1, 1, 1.4, 1, 1.4, 1.4, 1, 1.4};
    infl_stretch_hull h = {4, square};
    infl_flatten_result r, r2;
    double tmin = 1e9, tmax = -1e9;
    int32_t t;
    int inside = 1;
    CHECK_OK(infl_flatten(ctx, m, &h, NULL, &r));
    CHECK_MSG(r.fit_energy < r.fit_energy_initial, "%s: %g !< %g", name, r.fit_energy, r.fit_energy_initial);
    CHECK_MSG(r.fit_energy < 1e-12, "%s: E_fit %g (the hull admits an exact fit)", name, r.fit_energy);
    for (t = 0; t < m->num_triangles; t++) {
        int k;
        for (k = 0; k < 2; k++) {
            double s = r.frames.target_sigma[2 * t + k];
            if (!(s >= 1 - 1e-12 && s <= 1.4 + 1e-12)) inside = 0;
            tmin = fmin(tmin, s);
            tmax = fmax(tmax, s);
        }
    }
    CHECK_MSG(inside, "%s: targets outside the hull", name);
    CHECK_MSG(tmax - tmin > 0.05, "%s: contraction is uniform (%g .. %g)", name, tmin, tmax);
    CHECK(r.overlap_before.flipped_triangles == 0);
    /* deterministic */
    CHECK_OK(infl_flatten(ctx, m, &h, NULL, &r2));
    CHECK(r2.iterations == r.iterations);
    CHECK(memcmp(r.flat_positions, r2.flat_positions, sizeof(double) * 2 * (size_t)m->num_vertices) == 0);
    {
        /* the plain local-global iteration (no Anderson acceleration) reaches the same fit, slower */
        infl_flatten_opts o;
        infl_flatten_result r3;
        infl_flatten_defaults(&o);
        o.anderson_memory = 0;
        CHECK_OK(infl_flatten(ctx, m, &h, &o, &r3));
        CHECK_MSG(r3.fit_energy < 1e-12, "%s plain: E_fit %g", name, r3.fit_energy);
        CHECK(r3.iterations > r.iterations);
        printf("    %s: plain iteration %d iterations, E_fit %.3e\n", name, r3.iterations, r3.fit_energy);
        infl_flatten_result_free(ctx, &r3);
    }
    printf("    %s: E_fit %.3e (initial %.3e), %d iterations, targets %.3f .. %.3f, %.3f s\n", name, r.fit_energy,
           r.fit_energy_initial, r.iterations, tmin, tmax, r.seconds);
    infl_flatten_result_free(ctx, &r);
    infl_flatten_result_free(ctx, &r2);
}

static void test_spherical_cap_and_saddle(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    REQUIRE(ctx);
    REQUIRE(tm_spherical_cap(ctx, 20, 0.6, 1.0, &m));
    check_curved(&m, ctx, "cap");
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_paraboloid(ctx, 20, 1.0, 0.9, -0.9, &m));
    check_curved(&m, ctx, "saddle");
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_frames_and_overlap_check(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_flat_frames f;
    infl_overlap_report rep;
    double *uv, e;
    int32_t v;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 4, 4, 0, 1, 0, 1, &m));
    uv = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    for (v = 0; v < m.num_vertices; v++) { /* uv = diag(2, 0.5) x, rotated by 30 degrees */
        double x = 2 * m.vertices[3 * v], y = 0.5 * m.vertices[3 * v + 1], c = cos(0.5235987755982988), s = sin(0.5235987755982988);
        uv[2 * v] = c * x - s * y;
        uv[2 * v + 1] = s * x + c * y;
    }
    CHECK_OK(infl_flat_frames_compute(ctx, &m, uv, NULL, 0, &f, &e));
    CHECK_NEAR(f.sigma[0], 2, 1e-12);
    CHECK_NEAR(f.sigma[1], 0.5, 1e-12);
    CHECK_NEAR(f.frame_angle[0], 0.5235987755982988, 1e-12);
    CHECK_NEAR(e, 0, 1e-15);
    infl_flat_frames_free(ctx, &f);
    CHECK_OK(infl_flat_overlap_check(ctx, &m, uv, &rep));
    CHECK(!rep.overlapping);
    /* fold the right column over the left: flips and boundary crossings */
    for (v = 0; v < m.num_vertices; v++)
        if (m.vertices[3 * v] > 0.9) uv[2 * v] -= 3;
    CHECK_OK(infl_flat_overlap_check(ctx, &m, uv, &rep));
    CHECK(rep.overlapping);
    CHECK(rep.flipped_triangles > 0);
    CHECK(rep.boundary_intersections > 0);
    free(uv);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


/* an annular sector around the z axis with a wavy height: its near-isometric flattening
   turns by more than 2 pi, so the two ends overlap */
static void make_wavy_sector(infl_ctx *ctx, double amplitude, infl_mesh *m) {
    int32_t v;
    tm_grid(ctx, 4, 160, 1.0, 1.3, 0, 0.9 * 2 * 3.141592653589793, m);
    for (v = 0; v < m->num_vertices; v++) {
        double *p = m->vertices + 3 * v, r = p[0], th = p[1];
        p[0] = r * cos(th);
        p[1] = r * sin(th);
        p[2] = amplitude * (r - 1.0) * sin(5 * th);
    }
}

static void test_overlap_repair(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double one[2] = {1, 1};
    infl_stretch_hull h = {1, one};
    infl_flatten_result r;
    infl_flatten_opts o;
    REQUIRE(ctx);
    make_wavy_sector(ctx, 1.0, &m);
    infl_flatten_defaults(&o);
    o.repair_overlap = 0;
    CHECK_OK(infl_flatten(ctx, &m, &h, &o, &r));
    CHECK(r.overlap_before.overlapping);
    CHECK(r.overlap_before.boundary_intersections > 0);
    printf("    wavy sector: before repair %d flipped, %d boundary crossings, E_fit %.3e\n",
           r.overlap_before.flipped_triangles, r.overlap_before.boundary_intersections, r.fit_energy);
    infl_flatten_result_free(ctx, &r);
    CHECK_OK(infl_flatten(ctx, &m, &h, NULL, &r));
    CHECK(r.repaired);
    CHECK(r.overlap_before.overlapping);
    CHECK(!r.overlap_after.overlapping);
    CHECK(r.overlap_after.flipped_triangles == 0 && r.overlap_after.boundary_intersections == 0);
    {
        infl_overlap_report rep;
        CHECK_OK(infl_flat_overlap_check(ctx, &m, r.flat_positions, &rep));
        CHECK(!rep.overlapping);
    }
    printf("    wavy sector: after repair E_fit %.3e, %.3f s\n", r.fit_energy, r.seconds);
    CHECK(r.fit_energy < 0.05);
    infl_flatten_result_free(ctx, &r);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


static void test_repair_disk_with_holes(void) {
    /* planar square with two holes, a folded map in: the repair returns an injective map
       close to the isometry (hull {(1,1)}) */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double cx[2] = {0.3, 0.7}, cy[2] = {0.5, 0.5}, rad[2] = {0.12, 0.12}, one[2] = {1, 1}, e;
    infl_stretch_hull h = {1, one};
    infl_overlap_report before, after;
    infl_flat_frames f;
    double *uv;
    int32_t v;
    REQUIRE(ctx);
    REQUIRE(tm_disk_with_holes(ctx, 24, 2, cx, cy, rad, &m));
    uv = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    for (v = 0; v < m.num_vertices; v++) {
        double x = m.vertices[3 * v], y = m.vertices[3 * v + 1];
        uv[2 * v] = x > 0.8 ? 1.6 - x : x; /* fold the right strip back */
        uv[2 * v + 1] = y;
    }
    CHECK_OK(infl_flat_overlap_check(ctx, &m, uv, &before));
    CHECK(before.overlapping);
    CHECK_OK(infl_flat_repair(ctx, &m, &h, NULL, uv, &after));
    CHECK(!after.overlapping);
    CHECK_OK(infl_flat_frames_compute(ctx, &m, uv, &h, 1, &f, &e));
    CHECK_MSG(e < 1e-3, "E_fit after repair %g", e);
    printf("    disk with holes: %d flipped / %d crossings before, E_fit %.2e after\n", before.flipped_triangles,
           before.boundary_intersections, e);
    infl_flat_frames_free(ctx, &f);
    free(uv);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_hull_binds(void) {
    /* a spherical cap cannot be flattened isometrically: with the hull {(1,1)} E_fit > 0 */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double one[2] = {1, 1};
    infl_stretch_hull h = {1, one};
    infl_flatten_result r;
    int32_t t;
    REQUIRE(ctx);
    REQUIRE(tm_spherical_cap(ctx, 16, 0.6, 1.0, &m));
    CHECK_OK(infl_flatten(ctx, &m, &h, NULL, &r));
    CHECK(r.fit_energy > 1e-5);
    for (t = 0; t < m.num_triangles; t++) CHECK(r.frames.target_sigma[2 * t] == 1 && r.frames.target_sigma[2 * t + 1] == 1);
    infl_flatten_result_free(ctx, &r);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


static void test_repair_energy_gradient(void) {
    /* the repair energy (fit to the hull + collapse barrier) against central differences */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double square[8] = {1, 1, 1.3, 1, 1.3, 1.3, 1, 1.3};
    infl_stretch_hull h = {4, square};
    double *uv, *g, *gp, *area, *grad, *tdet, basis[6], worst = 0, scale = 0;
    int32_t v, t, i;
    infl__rng rng;
    REQUIRE(ctx);
    REQUIRE(tm_spherical_cap(ctx, 6, 0.6, 1.0, &m));
    uv = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    g = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    gp = (double *)calloc(2 * (size_t)m.num_vertices, sizeof(double));
    area = (double *)calloc((size_t)m.num_triangles, sizeof(double));
    grad = (double *)calloc(6 * (size_t)m.num_triangles, sizeof(double));
    tdet = (double *)calloc((size_t)m.num_triangles, sizeof(double));
    CHECK_OK(infl_lscm(ctx, &m, NULL, uv));
    infl__rng_seed(&rng, 5);
    for (v = 0; v < 2 * m.num_vertices; v++) uv[v] = 1.45 * uv[v] + 0.01 * (infl__rng_uniform(&rng) - 0.5);
    for (t = 0; t < m.num_triangles; t++) {
        area[t] = infl__design_triangle_frame(m.vertices, m.triangles, t, basis, grad + 6 * t);
        tdet[t] = (t % 3 == 0) ? 8.0 : 1.0; /* barrier active on every third triangle */
    }
    infl__design_fit_barrier_energy(&m, area, grad, tdet, &h, 1.0, 0.5, uv, g, m.num_vertices);
    for (i = 0; i < 2 * m.num_vertices; i++) scale = fmax(scale, fabs(g[i]));
    for (i = 0; i < 2 * m.num_vertices; i++) {
        double keep = uv[i], ep = 1e-6, fp, fm;
        uv[i] = keep + ep;
        fp = infl__design_fit_barrier_energy(&m, area, grad, tdet, &h, 1.0, 0.5, uv, gp, m.num_vertices);
        uv[i] = keep - ep;
        fm = infl__design_fit_barrier_energy(&m, area, grad, tdet, &h, 1.0, 0.5, uv, gp, m.num_vertices);
        uv[i] = keep;
        worst = fmax(worst, fabs((fp - fm) / (2 * ep) - g[i]));
    }
    CHECK_MSG(scale > 1e-3, "gradient scale %g", scale);
    CHECK_MSG(worst < 1e-6 * scale, "gradient error %g (scale %g)", worst, scale);
    free(uv); free(g); free(gp); free(area); free(grad); free(tdet);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static int cancel_after(void *user, const char *stage, double fraction) {
    int *calls = (int *)user;
    (void)stage;
    (void)fraction;
    return ++*calls > 2;
}

static void test_cancel(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double square[8] = {1, 1, 1.4, 1, 1.4, 1.4, 1, 1.4};
    infl_stretch_hull h = {4, square};
    infl_flatten_result r;
    infl_flatten_opts o;
    int calls = 0;
    REQUIRE(ctx);
    REQUIRE(tm_paraboloid(ctx, 20, 1.0, 0.9, -0.9, &m));
    infl_ctx_set_progress(ctx, cancel_after, &calls);
    infl_flatten_defaults(&o);
    o.tolerance = 0;
    o.max_iterations = 200;
    o.anderson_memory = 0; /* the plain iteration runs long enough to be cancelled */
    CHECK_STATUS(infl_flatten(ctx, &m, &h, &o, &r), INFL_ERR_CANCELLED);
    CHECK(r.flat_positions == NULL && r.frames.sigma == NULL);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_bad_input(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    double one[2] = {1, 1};
    infl_stretch_hull h = {1, one};
    infl_flatten_result r;
    infl_flatten_opts o;
    REQUIRE(ctx);
    REQUIRE(tm_icosphere(ctx, 1, 1, &m));
    CHECK_STATUS(infl_flatten(ctx, &m, &h, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(r.flat_positions == NULL);
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_grid(ctx, 3, 3, 0, 1, 0, 1, &m));
    infl_flatten_defaults(&o);
    o.tolerance = -1;
    CHECK_STATUS(infl_flatten(ctx, &m, &h, &o, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK_STATUS(infl_flatten(ctx, &m, NULL, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_hull_projection),
    TEST(test_svd2_rotations),
    TEST(test_lscm_planar_similarity),
    TEST(test_developable_isometric),
    TEST(test_spherical_cap_and_saddle),
    TEST(test_frames_and_overlap_check),
    TEST(test_overlap_repair),
    TEST(test_repair_disk_with_holes),
    TEST(test_hull_binds),
    TEST(test_repair_energy_gradient),
    TEST(test_cancel),
    TEST(test_bad_input),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
