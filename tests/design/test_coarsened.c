/* tests of the coarsened design (paper §8.1): closed-form bending integral against
   quadrature, Jacobian terms and objective gradients against finite differences,
   and the full optimization on developable and doubly curved targets. */
#include "../harness.h"
#include "design/design.h"
#include "design/coarsened.h"

static const double PI = 3.14159265358979323846;

static void test_bend_basis_matches_quadrature(void) {
    infl__rng rng;
    int trial;
    infl__rng_seed(&rng, 11);
    for (trial = 0; trial < 20; trial++) {
        double s[4], th = PI * infl__rng_uniform(&rng), rot[2], g[5], quad[5] = {0, 0, 0, 0, 0};
        int i, n;
        s[0] = infl__rng_normal(&rng);
        s[1] = s[2] = infl__rng_normal(&rng);
        s[3] = infl__rng_normal(&rng);
        rot[0] = cos(2 * th);
        rot[1] = sin(2 * th);
        infl__coarse_bend_basis(s, rot, g, NULL);
        for (n = 0; n < 4000; n++) {
            double al = 2 * PI * (n + 0.5) / 4000, c = cos(th + al), sn = sin(th + al);
            /* direction cos(al) v1 + sin(al) v2 with v1 = (cos th, sin th) */
            double kappa = s[0] * c * c + 2 * s[1] * c * sn + s[3] * sn * sn;
            for (i = 0; i < 5; i++) quad[i] += kappa * kappa * pow(cos(al), 4 - i) * pow(sin(al), i) * (2 * PI / 4000);
        }
        for (i = 0; i < 5; i++) CHECK_NEAR(g[i], quad[i], 1e-9 * (1 + fabs(quad[i])));
    }
}

static void test_bend_basis_derivative(void) {
    double s[4] = {0.7, -0.3, -0.3, 0.2}, th = 0.4, e = 1e-6, g[5], dg[5][2], gp[5], gm[5];
    double rot[2] = {cos(2 * th), sin(2 * th)}, rp[2], rm[2];
    int i, k;
    infl__coarse_bend_basis(s, rot, g, dg);
    for (k = 0; k < 2; k++) {
        memcpy(rp, rot, sizeof rot);
        memcpy(rm, rot, sizeof rot);
        rp[k] += e;
        rm[k] -= e;
        infl__coarse_bend_basis(s, rp, gp, NULL);
        infl__coarse_bend_basis(s, rm, gm, NULL);
        for (i = 0; i < 5; i++) CHECK_NEAR(dg[i][k], (gp[i] - gm[i]) / (2 * e), 1e-7);
    }
}

static void test_jacobian_terms(void) {
    infl__rng rng;
    int trial;
    infl__rng_seed(&rng, 5);
    for (trial = 0; trial < 50; trial++) {
        double j[4], e = 1e-7;
        infl__coarse_jterms t;
        int o, k;
        for (k = 0; k < 4; k++) j[k] = infl__rng_normal(&rng) + (k == 0 || k == 3 ? 2.0 : 0.0);
        infl__coarse_jacobian_terms(j, &t);
        /* reconstruct J = R(phi) diag(sigma) R(theta)^T */
        {
            double phi = 0.5 * atan2(t.frame[1], t.frame[0]), th = 0.5 * atan2(t.rot[1], t.rot[0]);
            double u[4] = {cos(phi), -sin(phi), sin(phi), cos(phi)}, v[4] = {cos(th), -sin(th), sin(th), cos(th)};
            double r[4];
            int a, b;
            for (a = 0; a < 2; a++)
                for (b = 0; b < 2; b++) r[2 * a + b] = u[2 * a] * t.sigma[0] * v[2 * b] + u[2 * a + 1] * t.sigma[1] * v[2 * b + 1];
            /* half angles are defined up to pi: both factors flip together */
            for (k = 0; k < 4; k++) CHECK_NEAR(fabs(r[k]), fabs(j[k]), 1e-12);
            CHECK_NEAR(t.sigma[0] * t.sigma[1], j[0] * j[3] - j[1] * j[2], 1e-12);
            CHECK(t.sigma[0] >= fabs(t.sigma[1]));
        }
        for (k = 0; k < 4; k++) {
            double jp[4], jm[4], vp[6], vm[6];
            infl__coarse_jterms tp, tm;
            memcpy(jp, j, sizeof j);
            memcpy(jm, j, sizeof j);
            jp[k] += e;
            jm[k] -= e;
            infl__coarse_jacobian_terms(jp, &tp);
            infl__coarse_jacobian_terms(jm, &tm);
            vp[0] = tp.sigma[0]; vp[1] = tp.sigma[1]; vp[2] = tp.frame[0]; vp[3] = tp.frame[1]; vp[4] = tp.rot[0]; vp[5] = tp.rot[1];
            vm[0] = tm.sigma[0]; vm[1] = tm.sigma[1]; vm[2] = tm.frame[0]; vm[3] = tm.frame[1]; vm[4] = tm.rot[0]; vm[5] = tm.rot[1];
            for (o = 0; o < 6; o++) CHECK_NEAR(t.d[o][k], (vp[o] - vm[o]) / (2 * e), 1e-6);
        }
    }
}

/* ---- test targets and a synthetic one-parameter family */
static void grid_patch(infl_ctx *ctx, int n, int kind, double size, infl_mesh *m) {
    int i, j, t = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = (n + 1) * (n + 1);
    m->num_triangles = 2 * n * n;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double x = size * ((double)i / n - 0.5), y = size * ((double)j / n - 0.5), *p = m->vertices + 3 * (j * (n + 1) + i);
            double jitter = 0.13 * size / n * sin(12.9898 * i + 78.233 * j);
            if (i > 0 && i < n && j > 0 && j < n) { x += jitter; y -= 0.7 * jitter; }
            if (kind == 0) { /* cylinder of radius 2 size around the y axis */
                double r = 2 * size;
                p[0] = r * sin(x / r); p[1] = y; p[2] = r * cos(x / r) - r;
            } else if (kind == 1) { /* spherical cap of radius 1.2 size */
                double r = 1.2 * size, rr = sqrt(x * x + y * y), ang = rr / r, sc = rr > 0 ? r * sin(ang) / rr : 1;
                p[0] = x * sc; p[1] = y * sc; p[2] = r * cos(ang) - r;
            } else { p[0] = x; p[1] = y; p[2] = 0; }
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            m->triangles[3 * t] = a; m->triangles[3 * t + 1] = b; m->triangles[3 * t + 2] = d; t++;
            m->triangles[3 * t] = a; m->triangles[3 * t + 1] = d; m->triangles[3 * t + 2] = c; t++;
        }
}

/* s1 = 1/(1 + 0.5 p) (so 1/s1 = 1 + 0.5 p), s2 = 1; bending q0 = 1 + p, q2 = 0.3, q4 = 2 - p */
static infl_material_model *synthetic_model_ex(infl_ctx *ctx, int crossing) {
    infl_database db;
    infl_material_model *m = NULL;
    int k;
    memset(&db, 0, sizeof db);
    snprintf(db.family, sizeof db.family, "synthetic");
    db.num_params = 1;
    db.lower[0] = 0;
    db.upper[0] = 1;
    db.counts[0] = 11;
    db.num_samples = 11;
    db.shard_count = 1;
    db.young_mpa = 300; db.thickness_mm = 0.075; db.cell_size_mm = 5; db.pressure_kpa = 300;
    db.pi = 0.3 * 5 / (300 * 0.075);
    db.samples = (infl_db_sample *)infl_malloc(ctx, sizeof(infl_db_sample) * 11);
    memset(db.samples, 0, sizeof(infl_db_sample) * 11);
    for (k = 0; k < 11; k++) {
        double p = k / 10.0;
        infl_db_sample *s = &db.samples[k];
        s->s[0] = 1.0 / (1 + 0.5 * p);
        s->s[1] = crossing ? 1.0 / (1 + 0.8 * p * p) : 1.0; /* crossing: 1/s2 > 1/s1 beyond p = 0.625 */
        s->cs[0] = 10; s->cs[1] = 20; s->cs[2] = 3; s->cs[3] = 4;
        s->q[0] = 1 + p; s->q[1] = 0.3; s->q[2] = 2 - p;
        s->flags = INFL_DB_PLANAR;
    }
    if (infl_material_model_create(ctx, &db, &m) != INFL_OK) m = NULL;
    infl_database_free(ctx, &db);
    return m;
}

static infl_material_model *synthetic_model(infl_ctx *ctx) { return synthetic_model_ex(ctx, 0); }

static void test_objective_gradient(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_material_model *model;
    infl_coarsened_opts opts;
    infl_coarsened_result r;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    grid_patch(ctx, 5, 1, 100.0, &target);
    model = synthetic_model_ex(ctx, 1); /* the turned-cell branch is exercised too */
    REQUIRE(model != NULL);
    infl_coarsened_defaults(&opts);
    opts.max_iterations = 3;
    opts.continuation_steps = 0;
    opts.bend_weight = 0.3;
    opts.orientation_weight = 0.2;
    opts.smoothness_weight = 0.1;
    CHECK_OK(infl_coarsened_design(ctx, &target, model, &opts, &r));
    {
        /* finite differences of the objective at the (generic) end point */
        infl__coarse_problem pb;
        infl_curvature curv;
        infl_flat_frames fr;
        int32_t *dual = NULL;
        double *w = NULL, *x, *g, e = 1e-6;
        size_t n = 2 * (size_t)target.num_vertices + (size_t)target.num_triangles, k;
        memset(&pb, 0, sizeof pb);
        CHECK_OK(infl_curvature_compute(ctx, &target, NULL, &curv));
        CHECK_OK(infl_flat_frames_compute(ctx, &target, r.flat_positions, NULL, 0, &fr, NULL));
        CHECK_OK(infl__coarse_dual_edges_idt(ctx, &target, &dual, &w, &pb.num_dual_edges));
        pb.target = &target; pb.nv = target.num_vertices; pb.nt = target.num_triangles; pb.np = 1;
        pb.area = fr.area; pb.grad_basis = fr.grad_basis; pb.shape = curv.triangle_shape_operator;
        for (k = 0; k < (size_t)pb.nt; k++) pb.total_area += fr.area[k];
        pb.model = model; pb.param_scale[0] = 1; pb.bend_scale = 1e-4; pb.dual_edges = dual; pb.dual_weight = w;
        pb.w_bend = 0.5; pb.w_phi = 0.3; pb.w_s = 0.2; pb.optimize_uv = 1; pb.frame_eps = 0.05;
        pb.scratch_terms = (infl__coarse_jterms *)infl_malloc(ctx, sizeof(infl__coarse_jterms) * (size_t)pb.nt);
        pb.scratch_dframe = (double *)infl_malloc(ctx, sizeof(double) * 2 * (size_t)pb.nt);
        pb.scratch_swap = (uint8_t *)infl_malloc(ctx, (size_t)pb.nt);
        x = (double *)malloc(sizeof(double) * n);
        g = (double *)malloc(sizeof(double) * n);
        memcpy(x, r.flat_positions, sizeof(double) * 2 * (size_t)pb.nv);
        /* parameters on both sides of the crossing at 0.625, away from it */
        for (k = 0; k < (size_t)pb.nt; k++) x[2 * (size_t)pb.nv + k] = (k % 2 ? 0.7 : 0.2) + 0.2 * fabs(sin(3.7 * (double)k));
        infl__coarse_objective(&pb, x, g);
        for (k = 0; k < n; k += 3) {
            double xp, xm, fp, fm, save = x[k];
            x[k] = save + e; fp = infl__coarse_objective(&pb, x, NULL);
            x[k] = save - e; fm = infl__coarse_objective(&pb, x, NULL);
            x[k] = save;
            xp = (fp - fm) / (2 * e);
            xm = g[k];
            CHECK_MSG(fabs(xp - xm) <= 1e-6 * (1 + fabs(xp)), "variable %zu: fd %.10g, grad %.10g", k, xp, xm);
        }
        free(x);
        free(g);
        infl_free(ctx, pb.scratch_terms);
        infl_free(ctx, pb.scratch_dframe);
        infl_free(ctx, pb.scratch_swap);
        infl_free(ctx, dual);
        infl_free(ctx, w);
        infl_curvature_free(ctx, &curv);
        infl_flat_frames_free(ctx, &fr);
    }
    infl_coarsened_result_free(ctx, &r);
    infl_material_model_free(ctx, model);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

/* sum_ij w_ij (c_i - c_j)^2 of c = a.x at the barycentres against |a|^2 area: the IDT
   cotangent weights integrate a linear field exactly over the dual mesh (a flat region
   slightly smaller than the sheet), so they are isotropic; the simple weights are not. */
static double dual_energy(const infl_mesh *m, const int32_t *e, const double *w, int32_t ne, const double a[2]) {
    double sum = 0;
    int32_t k;
    for (k = 0; k < ne; k++) {
        double c[2] = {0, 0};
        int s, v;
        for (s = 0; s < 2; s++)
            for (v = 0; v < 3; v++) {
                const double *p = m->vertices + 3 * (size_t)m->triangles[3 * (size_t)e[2 * k + s] + v];
                c[s] += (a[0] * p[0] + a[1] * p[1]) / 3.0;
            }
        sum += w[k] * (c[0] - c[1]) * (c[0] - c[1]);
    }
    return sum;
}

static void test_dual_weights_linear_field(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    int32_t *e_idt = NULL, *e_sim = NULL, n_idt = 0, n_sim = 0, k, nonadjacent = 0;
    double *w_idt = NULL, *w_sim = NULL, size = 100, area = size * size, err_idt = 0, err_sim = 0, ref = -1;
    int d;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    grid_patch(ctx, 16, 2, size, &target); /* planar, jittered interior vertices */
    CHECK_OK(infl__coarse_dual_edges_idt(ctx, &target, &e_idt, &w_idt, &n_idt));
    CHECK_OK(infl__coarse_dual_edges(ctx, &target, &e_sim, &w_sim, &n_sim));
    REQUIRE(n_idt > 0 && n_sim > 0);
    for (k = 0; k < n_idt; k++) {
        int32_t a = e_idt[2 * k], b = e_idt[2 * k + 1], s, t, shared = 0;
        CHECK(a >= 0 && a < b && b < target.num_triangles); /* one weight per unordered pair: symmetric */
        CHECK_MSG(w_idt[k] > 0 && isfinite(w_idt[k]), "pair %d: w %.3g", (int)k, w_idt[k]);
        for (s = 0; s < 3; s++)
            for (t = 0; t < 3; t++) shared += target.triangles[3 * a + s] == target.triangles[3 * b + t];
        nonadjacent += shared < 2;
    }
    for (k = 0; k < n_sim; k++) CHECK(w_sim[k] >= 0);
    for (d = 0; d < 8; d++) {
        double ang = 3.14159265358979323846 * d / 8, a[2] = {2 * cos(ang), 2 * sin(ang)};
        double ei = dual_energy(&target, e_idt, w_idt, n_idt, a) / (4 * area);
        double es = dual_energy(&target, e_sim, w_sim, n_sim, a) / (4 * area);
        if (ref < 0) ref = ei;
        CHECK_NEAR(ei, ref, 1e-9); /* exact for linear fields: independent of the direction */
        err_idt = fmax(err_idt, fabs(ei - 1));
        err_sim = fmax(err_sim, fabs(es - 1));
    }
    CHECK_MSG(err_idt < 0.15, "IDT: sum w (dc)^2 / (|a|^2 area) off by %.3g", err_idt);
    CHECK_MSG(err_idt <= err_sim, "IDT error %.3g, simple %.3g", err_idt, err_sim);
    printf("    16x16 jittered grid: worst relative error IDT %.4f (%d pairs, %d not adjacent), simple %.4f (%d pairs)\n",
           err_idt, (int)n_idt, (int)nonadjacent, err_sim, (int)n_sim);
    infl_free(ctx, e_idt);
    infl_free(ctx, w_idt);
    infl_free(ctx, e_sim);
    infl_free(ctx, w_sim);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

static void test_developable_fits_exactly(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_material_model *model;
    infl_coarsened_result r;
    int32_t t;
    double pmax = 0;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    grid_patch(ctx, 12, 0, 200.0, &target);
    model = synthetic_model(ctx);
    CHECK_OK(infl_coarsened_design(ctx, &target, model, NULL, &r));
    CHECK_MSG(r.fit_energy < 1e-8, "E_fit %.3g", r.fit_energy);
    for (t = 0; t < r.num_triangles; t++) pmax = fmax(pmax, r.triangle_params[t]);
    CHECK_MSG(pmax < 1e-2, "uniform pattern expected (p = 0), max p %.3g", pmax);
    CHECK(r.overlap.overlapping == 0);
    infl_coarsened_result_free(ctx, &r);
    infl_material_model_free(ctx, model);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

static void test_cap_needs_varying_contraction(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_material_model *model;
    infl_coarsened_opts opts;
    infl_coarsened_result r;
    infl_flat_frames fr;
    int32_t t;
    double smin = INFINITY, smax = 0;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    grid_patch(ctx, 12, 1, 200.0, &target);
    model = synthetic_model(ctx);
    infl_coarsened_defaults(&opts);
    opts.bend_weight = 0;
    CHECK_OK(infl_coarsened_design(ctx, &target, model, &opts, &r));
    for (t = 0; t < r.num_triangles; t++) CHECK(r.triangle_params[t] >= 0 && r.triangle_params[t] <= 1); /* bounds */
    /* Gauss: no uniform stretch reproduces a sphere's metric, so the flat map's
       larger singular value must vary over the sheet */
    CHECK_OK(infl_flat_frames_compute(ctx, &target, r.flat_positions, NULL, 0, &fr, NULL));
    for (t = 0; t < r.num_triangles; t++) {
        double s1 = fmax(fr.sigma[2 * t], fr.sigma[2 * t + 1]);
        smin = fmin(smin, s1);
        smax = fmax(smax, s1);
    }
    CHECK_MSG(smax - smin > 0.02, "sigma1 in [%.4g, %.4g]", smin, smax);
    CHECK_MSG(r.fit_energy < r.fit_energy_initial, "E_fit %.3g after vs %.3g at the start (local-global map, nearest samples)",
              r.fit_energy, r.fit_energy_initial);
    CHECK_MSG(r.fit_error_rms < 0.02, "rms stretch mismatch %.3g", r.fit_error_rms);
    printf("    cap: E_fit %.3g (start %.3g), rms %.3g, sigma1 in [%.4g, %.4g], %d iterations\n", r.fit_energy,
           r.fit_energy_initial, r.fit_error_rms, smin, smax, r.iterations);
    infl_flat_frames_free(ctx, &fr);
    /* deterministic */
    {
        infl_coarsened_result r2;
        CHECK_OK(infl_coarsened_design(ctx, &target, model, &opts, &r2));
        CHECK(memcmp(r.flat_positions, r2.flat_positions, sizeof(double) * 2 * (size_t)r.num_vertices) == 0);
        infl_coarsened_result_free(ctx, &r2);
    }
    infl_coarsened_result_free(ctx, &r);
    infl_material_model_free(ctx, model);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

/* nx x ny grid over w x h mm (interior vertices jittered): kind 0 = dome of height
   depth (elliptic paraboloid, 0 at the corners), 1 = saddle z = (x^2 - y^2) depth / (w/2)^2 */
static void grid_rect(infl_ctx *ctx, int nx, int ny, double w, double h, double depth, int kind, infl_mesh *m) {
    int i, j, t = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = (nx + 1) * (ny + 1);
    m->num_triangles = 2 * nx * ny;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            double x = w * ((double)i / nx - 0.5), y = h * ((double)j / ny - 0.5), *p = m->vertices + 3 * (j * (nx + 1) + i);
            double jitter = 0.13 * w / nx * sin(12.9898 * i + 78.233 * j), u, v;
            if (i > 0 && i < nx && j > 0 && j < ny) { x += jitter; y -= 0.7 * jitter; }
            u = 2 * x / w;
            v = 2 * y / h;
            p[0] = x;
            p[1] = y;
            p[2] = kind == 0 ? depth * (1 - 0.5 * (u * u + v * v)) : depth * (u * u - (2 * y / w) * (2 * y / w));
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            m->triangles[3 * t] = a; m->triangles[3 * t + 1] = b; m->triangles[3 * t + 2] = d; t++;
            m->triangles[3 * t] = a; m->triangles[3 * t + 1] = d; m->triangles[3 * t + 2] = c; t++;
        }
}

static void test_saddle_needs_varying_contraction(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_material_model *model;
    infl_coarsened_opts opts;
    infl_coarsened_result r;
    infl_flat_frames fr;
    int32_t t;
    double smin = INFINITY, smax = 0;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    grid_rect(ctx, 12, 12, 200, 200, 15, 1, &target); /* K = -(2 * 15 / 100^2)^2 at the centre */
    model = synthetic_model(ctx);
    REQUIRE(model != NULL);
    infl_coarsened_defaults(&opts);
    opts.bend_weight = 0;
    CHECK_OK(infl_coarsened_design(ctx, &target, model, &opts, &r));
    for (t = 0; t < r.num_triangles; t++) CHECK(r.triangle_params[t] >= 0 && r.triangle_params[t] <= 1); /* bounds */
    /* Gauss: K < 0 is no uniform stretch of the plane either */
    CHECK_OK(infl_flat_frames_compute(ctx, &target, r.flat_positions, NULL, 0, &fr, NULL));
    for (t = 0; t < r.num_triangles; t++) {
        double s1 = fmax(fr.sigma[2 * t], fr.sigma[2 * t + 1]);
        smin = fmin(smin, s1);
        smax = fmax(smax, s1);
    }
    CHECK_MSG(smax - smin > 0.02, "sigma1 in [%.4g, %.4g]", smin, smax);
    CHECK_MSG(r.fit_energy < r.fit_energy_initial, "E_fit %.3g after vs %.3g at the start", r.fit_energy,
              r.fit_energy_initial);
    CHECK_MSG(r.fit_error_rms < 0.02, "rms stretch mismatch %.3g", r.fit_error_rms);
    CHECK(r.overlap.overlapping == 0);
    printf("    saddle: E_fit %.3g (start %.3g), rms %.3g, sigma1 in [%.4g, %.4g], %d iterations\n", r.fit_energy,
           r.fit_energy_initial, r.fit_error_rms, smin, smax, r.iterations);
    infl_flat_frames_free(ctx, &fr);
    {
        infl_coarsened_result r2; /* the simple dual-edge weights still work */
        opts.dual_weights = 1;
        CHECK_OK(infl_coarsened_design(ctx, &target, model, &opts, &r2));
        CHECK_MSG(r2.fit_energy < r2.fit_energy_initial && r2.fit_error_rms < 0.02, "simple weights: E_fit %.3g, start %.3g",
                  r2.fit_energy, r2.fit_energy_initial);
        infl_coarsened_result_free(ctx, &r2);
    }
    infl_coarsened_result_free(ctx, &r);
    infl_material_model_free(ctx, model);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

/* the built-in cosine family's database on a small dome, default options */
static void test_dome_with_builtin_cosine(void) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_material_model *model = NULL;
    infl_coarsened_result r, r2;
    const infl_database *db = infl_database_builtin("cosine");
    double lo[3], hi[3];
    int32_t t;
    int k, np, inside = 1;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    REQUIRE(db != NULL);
    CHECK_OK(infl_material_model_create(ctx, db, &model));
    REQUIRE(model != NULL);
    np = infl_material_model_num_params(model);
    infl_material_model_bounds(model, lo, hi);
    grid_rect(ctx, 14, 10, 300, 200, 40, 0, &target);
    CHECK_OK(infl_coarsened_design(ctx, &target, model, NULL, &r));
    for (t = 0; t < r.num_triangles; t++)
        for (k = 0; k < np; k++) {
            double p = r.triangle_params[(size_t)t * np + k];
            if (!(p >= lo[k] && p <= hi[k])) inside = 0;
        }
    CHECK_MSG(inside, "parameters outside the usable box");
    CHECK_MSG(r.fit_energy < r.fit_energy_initial, "E_fit %.3g after vs %.3g at the start", r.fit_energy,
              r.fit_energy_initial);
    /* one parameter: the reachable reciprocal stretches are a curve, not the hull the
       local-global map fits; the joint optimization moves the sheet onto it */
    CHECK_MSG(r.fit_error_rms < 0.005, "rms stretch mismatch %.3g", r.fit_error_rms);
    /* w_b E_bend has a large constant part (the dome's curvature); neither term may
       outweigh the fit improvement it competes with */
    CHECK_MSG(r.bend_energy < r.fit_energy_initial && r.reg_energy < r.fit_energy_initial,
              "E_fit %.3g (start %.3g), w_b E_bend %.3g, E_reg %.3g", r.fit_energy, r.fit_energy_initial, r.bend_energy,
              r.reg_energy);
    printf("    dome (cosine db): E_fit %.3g (start %.3g, local-global %.3g), rms %.4g, bend %.3g, reg %.3g, %d iterations, %.2f s\n",
           r.fit_energy, r.fit_energy_initial, r.fit_energy_local_global, r.fit_error_rms, r.bend_energy, r.reg_energy,
           r.iterations, r.seconds_flatten + r.seconds_optimize);
    CHECK_OK(infl_coarsened_design(ctx, &target, model, NULL, &r2)); /* deterministic */
    CHECK(memcmp(r.flat_positions, r2.flat_positions, sizeof(double) * 2 * (size_t)r.num_vertices) == 0);
    CHECK(memcmp(r.triangle_params, r2.triangle_params, sizeof(double) * (size_t)np * r.num_triangles) == 0);
    infl_coarsened_result_free(ctx, &r2);
    infl_coarsened_result_free(ctx, &r);
    infl_material_model_free(ctx, model);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_bend_basis_matches_quadrature), TEST(test_bend_basis_derivative), TEST(test_jacobian_terms),
        TEST(test_objective_gradient), TEST(test_dual_weights_linear_field), TEST(test_developable_fits_exactly), TEST(test_cap_needs_varying_contraction),
        TEST(test_saddle_needs_varying_contraction), TEST(test_dome_with_builtin_cosine),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
