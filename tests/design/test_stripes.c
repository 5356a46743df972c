/* tests of design/stripes.c, line_field.c, connection.c: straight equally spaced
   stripes for a constant field (phase error), alignment of grad(alpha) with a varying
   field, Poincaré-Hopf for smoothest line fields on a sphere and on disks with holes,
   determinism, bad input. */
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

/* Face orientation of the phase: the coordinates of a triangle are relative to the
   line-field root at its corner 0, so a triangle may carry -alpha. sign_f = sign of
   grad(alpha_f) . d. */
static int face_sign(const infl_mesh *m, const infl_stripe_result *r, int32_t t, double dx, double dy) {
    const int32_t *c = m->triangles + 3 * t;
    const double *p0 = m->vertices + 3 * c[0], *p1 = m->vertices + 3 * c[1], *p2 = m->vertices + 3 * c[2];
    double a0 = r->corner_coords[3 * t], a1 = r->corner_coords[3 * t + 1], a2 = r->corner_coords[3 * t + 2];
    double e1x = p1[0] - p0[0], e1y = p1[1] - p0[1], e2x = p2[0] - p0[0], e2y = p2[1] - p0[1];
    double det = e1x * e2y - e1y * e2x;
    double gx = ((a1 - a0) * e2y - (a2 - a0) * e1y) / det, gy = ((a2 - a0) * e1x - (a1 - a0) * e2x) / det;
    return gx * dx + gy * dy >= 0 ? 1 : -1;
}

/* max over corners of |wrap(sign_f alpha - (nu d.x + c))| with c the circular mean offset */
static double phase_error(const infl_mesh *m, const infl_stripe_result *r, double nu, double angle) {
    double dx = cos(angle), dy = sin(angle), sc = 0, ss = 0, c, err = 0;
    int32_t t;
    int k;
    for (t = 0; t < m->num_triangles; t++) {
        int sg = face_sign(m, r, t, dx, dy);
        for (k = 0; k < 3; k++) {
            const double *p = m->vertices + 3 * m->triangles[3 * t + k];
            double d = sg * r->corner_coords[3 * t + k] - nu * (dx * p[0] + dy * p[1]);
            sc += cos(d);
            ss += sin(d);
        }
    }
    c = atan2(ss, sc);
    for (t = 0; t < m->num_triangles; t++) {
        int sg = face_sign(m, r, t, dx, dy);
        for (k = 0; k < 3; k++) {
            const double *p = m->vertices + 3 * m->triangles[3 * t + k];
            double d = infl__design_wrap_pi(sg * r->corner_coords[3 * t + k] - nu * (dx * p[0] + dy * p[1]) - c);
            err = fmax(err, fabs(d));
        }
    }
    return err;
}

static void test_constant_field_straight_stripes(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_stripe_result a, b;
    double *angle, freq = 2.0, phi0 = 0.3, nu = 2 * 3.141592653589793 * freq, ea, eb;
    int32_t v, t, zeros = 0, branches = 0;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 40, 40, 0, 1, 0, 1, &m)); /* h = period / 20 */
    angle = (double *)malloc(sizeof(double) * (size_t)m.num_vertices);
    for (v = 0; v < m.num_vertices; v++) angle[v] = phi0;
    CHECK_OK(infl_stripes_pair(ctx, &m, angle, freq, NULL, &a, &b));
    CHECK(a.converged && b.converged);
    for (t = 0; t < m.num_triangles; t++) {
        zeros += a.triangle_zero[t] != 0 || b.triangle_zero[t] != 0;
        branches += a.triangle_branch[t] != 0 || b.triangle_branch[t] != 0;
    }
    CHECK(zeros == 0 && branches == 0);
    CHECK(a.num_singularities == 0);
    ea = phase_error(&m, &a, nu, phi0);
    eb = phase_error(&m, &b, nu, phi0 + 0.5 * 3.141592653589793);
    CHECK_MSG(ea <= 1e-2, "phase error %g", ea);
    CHECK_MSG(eb <= 1e-2, "orthogonal phase error %g", eb);
    CHECK_MSG(a.eigenvalue < 1e-6 * nu * nu, "eigenvalue %g", a.eigenvalue);
    printf("    constant field: phase error %.2e / %.2e rad, %d / %d iterations, residual %.1e\n", ea, eb,
           a.iterations, b.iterations, a.residual);
    infl_stripe_result_free(ctx, &a);
    infl_stripe_result_free(ctx, &b);
    /* a deliberately coarse mesh still reproduces the exact linear phase */
    free(angle);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_varying_field_alignment(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_stripe_result r, r2;
    double *angle, freq = 4.0, sum = 0, sum_const = 0, worst90 = 1;
    double *sines = NULL;
    int32_t v, t, n = 0, bad = 0;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 60, 60, 0, 1, 0, 1, &m));
    angle = (double *)malloc(sizeof(double) * (size_t)m.num_vertices);
    sines = (double *)calloc((size_t)m.num_triangles, sizeof(double));
    for (v = 0; v < m.num_vertices; v++) angle[v] = 0.6 * m.vertices[3 * v] + 0.3 * m.vertices[3 * v + 1];
    CHECK_OK(infl_stripes(ctx, &m, angle, freq, NULL, &r));
    for (t = 0; t < m.num_triangles; t++) {
        const int32_t *c = m.triangles + 3 * t;
        const double *p0 = m.vertices + 3 * c[0], *p1 = m.vertices + 3 * c[1], *p2 = m.vertices + 3 * c[2];
        double a0 = r.corner_coords[3 * t], a1 = r.corner_coords[3 * t + 1], a2 = r.corner_coords[3 * t + 2];
        double e1x = p1[0] - p0[0], e1y = p1[1] - p0[1], e2x = p2[0] - p0[0], e2y = p2[1] - p0[1];
        double det = e1x * e2y - e1y * e2x, gx, gy, fa, fx, fy, g;
        if (r.triangle_zero[t] || r.triangle_branch[t]) continue;
        gx = ((a1 - a0) * e2y - (a2 - a0) * e1y) / det;
        gy = ((a2 - a0) * e1x - (a1 - a0) * e2x) / det;
        fa = (angle[c[0]] + angle[c[1]] + angle[c[2]]) / 3;
        fx = cos(fa);
        fy = sin(fa);
        g = sqrt(gx * gx + gy * gy);
        sines[n] = fabs(gx * fy - gy * fx) / g;
        sum += sines[n];
        sum_const += fabs(gx * sin(0.45) - gy * cos(0.45)) / g; /* vs the mean angle, a field it should not follow */
        n++;
    }
    /* the 90th percentile of |sin(angle(grad alpha, X))| */
    {
        int32_t i, j;
        for (i = 1; i < n; i++) { double x = sines[i]; for (j = i - 1; j >= 0 && sines[j] > x; j--) sines[j + 1] = sines[j]; sines[j + 1] = x; }
        worst90 = sines[(int32_t)(0.9 * n)];
        for (i = 0; i < n; i++) bad += sines[i] > 0.2;
    }
    /* the field has curl, so no phase follows it exactly (least squares leaves ~ curl L / 4) */
    CHECK_MSG(sum / n < 0.08, "mean misalignment %g", sum / n);
    CHECK_MSG(worst90 < 0.15, "90th percentile misalignment %g", worst90);
    CHECK_MSG(sum / n < 0.5 * sum_const / n, "follows the field %g vs constant %g", sum / n, sum_const / n);
    printf("    varying field: mean |sin| %.3e (vs constant field %.3e), 90%% %.3e, %d zeros, %d triangles > 0.2\n", sum / n, sum_const / n, worst90,
           r.num_singularities, bad);
    /* deterministic */
    CHECK_OK(infl_stripes(ctx, &m, angle, freq, NULL, &r2));
    CHECK(memcmp(r.corner_coords, r2.corner_coords, sizeof(double) * 3 * (size_t)m.num_triangles) == 0);
    infl_stripe_result_free(ctx, &r);
    infl_stripe_result_free(ctx, &r2);
    free(angle);
    free(sines);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static double branch_sum_of_smoothest(infl_ctx *ctx, const infl_mesh *m, int32_t *branches) {
    double *vec = (double *)calloc(3 * (size_t)m->num_vertices, sizeof(double)), s = -1000;
    infl_stripe_result r;
    infl_stripe_opts o;
    int32_t i;
    CHECK_OK(infl_line_field_smoothest(ctx, m, NULL, vec));
    infl_stripe_defaults(&o);
    o.field_kind = INFL_FIELD_VERTEX_VECTOR;
    CHECK_OK(infl_stripes(ctx, m, vec, 3.0, &o, &r));
    if (r.corner_coords) {
        s = r.branch_index_sum;
        *branches = 0;
        for (i = 0; i < r.num_singularities; i++)
            if (r.singularities[i].kind == INFL_SINGULARITY_BRANCH) {
                (*branches)++;
                CHECK(fabs(r.singularities[i].index) == 0.5);
            }
    }
    infl_stripe_result_free(ctx, &r);
    free(vec);
    return s;
}

static void test_poincare_hopf(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    int32_t branches = 0;
    double cx[2] = {0.3, 0.7}, cy[2] = {0.45, 0.55}, rad[2] = {0.13, 0.11}, s;
    REQUIRE(ctx);
    REQUIRE(tm_icosphere(ctx, 3, 1.0, &m));
    s = branch_sum_of_smoothest(ctx, &m, &branches);
    CHECK_MSG(s == 2, "sphere: index sum %g", s);
    CHECK(branches >= 4);
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_grid(ctx, 30, 30, 0, 1, 0, 1, &m));
    s = branch_sum_of_smoothest(ctx, &m, &branches);
    CHECK_MSG(s == 1, "disk: index sum %g", s);
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_disk_with_holes(ctx, 40, 1, cx, cy, rad, &m));
    s = branch_sum_of_smoothest(ctx, &m, &branches);
    CHECK_MSG(s == 0, "disk with a hole: index sum %g", s);
    infl_mesh_free(ctx, &m);
    REQUIRE(tm_disk_with_holes(ctx, 40, 2, cx, cy, rad, &m));
    s = branch_sum_of_smoothest(ctx, &m, &branches);
    CHECK_MSG(s == -1, "disk with two holes: index sum %g", s);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_stripes_on_curved_surface(void) {
    /* cylinder patch, field along the arc (x): stripes every 1/frequency of arc length */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_stripe_result r;
    infl_stripe_opts o;
    double *vec, radius = 1.0, freq = 2.0, err = 0, sc = 0, ss = 0, c;
    int *sg;
    int32_t v, t;
    int k;
    REQUIRE(ctx);
    REQUIRE(tm_cylinder_patch(ctx, 40, 1.0, radius, &m));
    vec = (double *)malloc(sizeof(double) * 3 * (size_t)m.num_vertices);
    for (v = 0; v < m.num_vertices; v++) {
        double s = asin(m.vertices[3 * v] / radius); /* arc angle */
        vec[3 * v] = cos(s); vec[3 * v + 1] = 0; vec[3 * v + 2] = -sin(s);
    }
    infl_stripe_defaults(&o);
    o.field_kind = INFL_FIELD_VERTEX_VECTOR;
    CHECK_OK(infl_stripes(ctx, &m, vec, freq, &o, &r));
    sg = (int *)malloc(sizeof(int) * (size_t)m.num_triangles);
    for (t = 0; t < m.num_triangles; t++) { /* orientation of the face's phase (see face_sign) */
        double dot = 0, a0 = r.corner_coords[3 * t], s0 = radius * asin(m.vertices[3 * m.triangles[3 * t]] / radius);
        for (k = 1; k < 3; k++)
            dot += (r.corner_coords[3 * t + k] - a0) * (radius * asin(m.vertices[3 * m.triangles[3 * t + k]] / radius) - s0);
        sg[t] = dot >= 0 ? 1 : -1;
    }
    for (t = 0; t < m.num_triangles; t++)
        for (k = 0; k < 3; k++) {
            double arc = radius * asin(m.vertices[3 * m.triangles[3 * t + k]] / radius);
            double d = sg[t] * r.corner_coords[3 * t + k] - 2 * 3.141592653589793 * freq * arc;
            sc += cos(d); ss += sin(d);
        }
    c = atan2(ss, sc);
    for (t = 0; t < m.num_triangles; t++)
        for (k = 0; k < 3; k++) {
            double arc = radius * asin(m.vertices[3 * m.triangles[3 * t + k]] / radius);
            double d = infl__design_wrap_pi(sg[t] * r.corner_coords[3 * t + k] - 2 * 3.141592653589793 * freq * arc - c);
            err = fmax(err, fabs(d));
        }
    free(sg);
    CHECK_MSG(err < 2e-2, "cylinder phase error %g", err);
    CHECK(r.num_singularities == 0);
    infl_stripe_result_free(ctx, &r);
    free(vec);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}


static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void test_varying_frequency_and_zeros(void) {
    /* frequency 3 in the lower half, 6 in the upper half (stripes across): they must fork (zeros of psi); the
       phase gradient follows the local frequency; spreading moves a zero's 2 pi n jump */
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_stripe_result r, r0;
    infl_stripe_opts o;
    double *angle, *freq, *gl, *gr;
    int32_t v, t, nl = 0, nr = 0, zeros = 0;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 60, 40, 0, 1.5, 0, 1, &m));
    angle = (double *)calloc((size_t)m.num_vertices, sizeof(double));
    freq = (double *)calloc((size_t)m.num_vertices, sizeof(double));
    gl = (double *)calloc((size_t)m.num_triangles, sizeof(double));
    gr = (double *)calloc((size_t)m.num_triangles, sizeof(double));
    for (v = 0; v < m.num_vertices; v++) freq[v] = m.vertices[3 * v + 1] < 0.5 ? 3.0 : 6.0;
    infl_stripe_defaults(&o);
    o.vertex_frequency = freq;
    CHECK_OK(infl_stripes(ctx, &m, angle, 1.0, &o, &r));
    o.spread_zeros = 0;
    CHECK_OK(infl_stripes(ctx, &m, angle, 1.0, &o, &r0));
    for (t = 0; t < m.num_triangles; t++) {
        const int32_t *c = m.triangles + 3 * t;
        const double *p0 = m.vertices + 3 * c[0], *p1 = m.vertices + 3 * c[1], *p2 = m.vertices + 3 * c[2];
        double a0 = r.corner_coords[3 * t], a1 = r.corner_coords[3 * t + 1], a2 = r.corner_coords[3 * t + 2];
        double e1x = p1[0] - p0[0], e1y = p1[1] - p0[1], e2x = p2[0] - p0[0], e2y = p2[1] - p0[1];
        double det = e1x * e2y - e1y * e2x, gx, gy, yc = (p0[1] + p1[1] + p2[1]) / 3;
        int n = r.triangle_zero[t];
        CHECK(r0.triangle_zero[t] == n);
        CHECK_NEAR(r.corner_coords[3 * t], r0.corner_coords[3 * t], 1e-12);
        CHECK_NEAR(r.corner_coords[3 * t + 1], r0.corner_coords[3 * t + 1] - 2 * 3.141592653589793 * n / 3.0, 1e-9);
        CHECK_NEAR(r.corner_coords[3 * t + 2], r0.corner_coords[3 * t + 2] - 4 * 3.141592653589793 * n / 3.0, 1e-9);
        if (n) { zeros++; continue; }
        gx = ((a1 - a0) * e2y - (a2 - a0) * e1y) / det;
        gy = ((a2 - a0) * e1x - (a1 - a0) * e2x) / det;
        if (yc < 0.3) gl[nl++] = sqrt(gx * gx + gy * gy);
        if (yc > 0.7) gr[nr++] = sqrt(gx * gx + gy * gy);
    }
    qsort(gl, (size_t)nl, sizeof(double), cmp_double);
    qsort(gr, (size_t)nr, sizeof(double), cmp_double);
    /* 4.5 more periods across the top than the bottom: about 4 or 5 forks */
    CHECK_MSG(zeros >= 3 && zeros <= 6, "%d zeros (the stripe count goes from 4.5 to 9)", zeros);
    CHECK_REL(gl[nl / 2], 2 * 3.141592653589793 * 3.0, 0.1);
    CHECK_REL(gr[nr / 2], 2 * 3.141592653589793 * 6.0, 0.1);
    printf("    frequency 3 | 6: median |grad alpha| %.2f | %.2f (2 pi f = %.2f | %.2f), %d zero triangles\n",
           gl[nl / 2], gr[nr / 2], 2 * 3.141592653589793 * 3, 2 * 3.141592653589793 * 6, zeros);
    infl_stripe_result_free(ctx, &r);
    infl_stripe_result_free(ctx, &r0);
    free(angle); free(freq); free(gl); free(gr);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static void test_bad_input(void) {
    infl_ctx *ctx = ctx_new();
    infl_mesh m;
    infl_stripe_result r;
    double angle[16];
    int i;
    REQUIRE(ctx);
    REQUIRE(tm_grid(ctx, 3, 3, 0, 1, 0, 1, &m));
    for (i = 0; i < 16; i++) angle[i] = 0;
    CHECK_STATUS(infl_stripes(ctx, &m, angle, 0.0, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK_STATUS(infl_stripes(ctx, &m, NULL, 1.0, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    angle[5] = NAN;
    CHECK_STATUS(infl_stripes(ctx, &m, angle, 1.0, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
    CHECK(strstr(infl_ctx_message(ctx), "vertex 5") != NULL);
    CHECK(r.corner_coords == NULL);
    angle[5] = 0;
    m.num_vertices = 17; /* an unused vertex */
    {
        double *grown = (double *)infl_realloc(ctx, m.vertices, sizeof(double) * 3 * 17);
        REQUIRE(grown);
        m.vertices = grown;
        grown[48] = grown[49] = grown[50] = 0;
    }
    {
        double angle17[17] = {0};
        CHECK_STATUS(infl_stripes(ctx, &m, angle17, 1.0, NULL, &r), INFL_ERR_INVALID_ARGUMENT);
        CHECK(strstr(infl_ctx_message(ctx), "vertex 16 is not used") != NULL);
    }
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_constant_field_straight_stripes),
    TEST(test_varying_field_alignment),
    TEST(test_poincare_hopf),
    TEST(test_stripes_on_curved_surface),
    TEST(test_varying_frequency_and_zeros),
    TEST(test_bad_input),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
