/* Circular pillow (two discs of radius a welded at the rim) against its
   axisymmetric equilibrium computed here independently: a 1D finite-element
   meridian (r(S), z(S)), S the rest radius, meridional stretch |(r', z')|, hoop
   stretch r / S, the same relaxed density, pressure work on the exact volume of
   revolution of each segment, solved by a dense damped Newton. */
#include "../harness.h"
#include "sim/sim.h"
#include "sim_test_meshes.h"

#define TEST_PW_N 120
static const double TEST_PW_K = 300 * 0.075 / 6;

typedef struct test_pw_problem { double a, p; } test_pw_problem;

/* unknowns u = (r_1..r_N, z_0..z_{N-1}); r_0 = 0, z_N = 0 */
static void test_pw_unpack(const double *u, double *r, double *z) {
    r[0] = 0;
    for (int i = 1; i <= TEST_PW_N; i++) r[i] = u[i - 1];
    for (int i = 0; i < TEST_PW_N; i++) z[i] = u[TEST_PW_N + i];
    z[TEST_PW_N] = 0;
}

/* energy of both sheets and gradient wrt (r, z) nodes */
static double test_pw_energy(const test_pw_problem *pb, const double *u, double *grad, double *volume) {
    double r[TEST_PW_N + 1], z[TEST_PW_N + 1], gr[TEST_PW_N + 1], gz[TEST_PW_N + 1];
    test_pw_unpack(u, r, z);
    memset(gr, 0, sizeof gr);
    memset(gz, 0, sizeof gz);
    double ds = pb->a / TEST_PW_N, e = 0, vol = 0;
    for (int i = 0; i < TEST_PW_N; i++) {
        double smid = (i + 0.5) * ds, dr = r[i + 1] - r[i], dz = z[i + 1] - z[i];
        double lm2 = (dr * dr + dz * dz) / (ds * ds), rm = 0.5 * (r[i] + r[i + 1]), lh2 = rm * rm / (smid * smid);
        double c[3] = { lm2, 0, lh2 };
        infl__sim_psi ps;
        infl__sim_psi_eval(c, TEST_PW_K, 1e-8, 1, &ps);
        double w = 2 * 2 * M_PI * smid * ds; /* two sheets, ring area */
        e += w * ps.psi;
        double dlm = w * ps.dpsi[0], dlh = w * ps.dpsi[2];
        gr[i] += dlm * (-2 * dr / (ds * ds)) + dlh * (rm / (smid * smid));
        gr[i + 1] += dlm * (2 * dr / (ds * ds)) + dlh * (rm / (smid * smid));
        gz[i] += dlm * (-2 * dz / (ds * ds));
        gz[i + 1] += dlm * (2 * dz / (ds * ds));
        /* volume under the segment (top half), times 2 for the bottom */
        double A = r[i], B = z[i], C = r[i + 1], D = z[i + 1];
        double q = 2 * A * B + A * D + B * C + 2 * C * D;
        double v = 2 * (M_PI / 3) * (C - A) * q;
        vol += v;
        e -= pb->p * v;
        double f = -pb->p * 2 * (M_PI / 3);
        gr[i] += f * (-q + (C - A) * (2 * B + D));
        gz[i] += f * (C - A) * (2 * A + C);
        gr[i + 1] += f * (q + (C - A) * (B + 2 * D));
        gz[i + 1] += f * (C - A) * (A + 2 * C);
    }
    if (grad) {
        for (int i = 1; i <= TEST_PW_N; i++) grad[i - 1] = gr[i];
        for (int i = 0; i < TEST_PW_N; i++) grad[TEST_PW_N + i] = gz[i];
    }
    if (volume) *volume = vol;
    return e;
}

/* dense damped Newton (FD Hessian of the analytic gradient, shifted Cholesky, Armijo) */
static int test_pw_solve(const test_pw_problem *pb, double *u, double *gnorm_out) {
    enum { N = 2 * TEST_PW_N };
    static double h[N * N], l[N * N];
    double g[N], gp[N], d[N], ut[N];
    double e = test_pw_energy(pb, u, g, NULL);
    for (int it = 0; it < 200; it++) {
        double gn = 0;
        for (int i = 0; i < N; i++) gn += g[i] * g[i];
        gn = sqrt(gn);
        *gnorm_out = gn;
        if (getenv("PW_TRACE")) fprintf(stderr, "1d newton %d E %.15g |g| %.3e\n", it, e, gn);
        if (gn < 1e-9 * pb->p * pb->a * pb->a) return 1;
        for (int j = 0; j < N; j++) {
            double step = 1e-7 * (1 + fabs(u[j]));
            memcpy(ut, u, sizeof ut);
            ut[j] += step;
            test_pw_energy(pb, ut, gp, NULL);
            for (int i = 0; i < N; i++) h[i * N + j] = (gp[i] - g[i]) / step;
        }
        for (int i = 0; i < N; i++)
            for (int j = 0; j < i; j++) h[i * N + j] = h[j * N + i] = 0.5 * (h[i * N + j] + h[j * N + i]);
        double dmean = 0;
        for (int i = 0; i < N; i++) dmean += fabs(h[i * N + i]) / N;
        for (double tau = 0;; tau = tau == 0 ? 1e-8 : tau * 4) {
            int ok = 1;
            for (int i = 0; i < N && ok; i++)
                for (int j = 0; j <= i; j++) {
                    double s = h[i * N + j] + (i == j ? tau * dmean : 0);
                    for (int k = 0; k < j; k++) s -= l[i * N + k] * l[j * N + k];
                    if (i == j) {
                        if (!(s > 0)) { ok = 0; break; }
                        l[i * N + i] = sqrt(s);
                    } else {
                        l[i * N + j] = s / l[j * N + j];
                    }
                }
            if (ok) break;
            if (tau > 1e10) return 0;
        }
        for (int i = 0; i < N; i++) {
            double s = -g[i];
            for (int k = 0; k < i; k++) s -= l[i * N + k] * d[k];
            d[i] = s / l[i * N + i];
        }
        for (int i = N - 1; i >= 0; i--) {
            double s = d[i];
            for (int k = i + 1; k < N; k++) s -= l[k * N + i] * d[k];
            d[i] = s / l[i * N + i];
        }
        double slope = 0;
        for (int i = 0; i < N; i++) slope += g[i] * d[i];
        double alpha = 1, en = e;
        for (int bt = 0; bt < 40; bt++, alpha *= 0.5) {
            for (int i = 0; i < N; i++) ut[i] = u[i] + alpha * d[i];
            en = test_pw_energy(pb, ut, NULL, NULL);
            if (en <= e + 1e-4 * alpha * slope || fabs(en - e) < 1e-14 * fabs(e)) break;
        }
        memcpy(u, ut, sizeof ut);
        e = test_pw_energy(pb, u, g, NULL);
    }
    return 0;
}

static void test_pillow_1d_gradient(void) {
    test_pw_problem pb = { 10, 0.05 };
    double u[2 * TEST_PW_N], g[2 * TEST_PW_N], up[2 * TEST_PW_N];
    for (int i = 1; i <= TEST_PW_N; i++) u[i - 1] = 0.85 * 10.0 * i / TEST_PW_N * (1 + 0.1 * sin(i));
    for (int i = 0; i < TEST_PW_N; i++) u[TEST_PW_N + i] = 3 * (1 - pow((double)i / TEST_PW_N, 2));
    test_pw_energy(&pb, u, g, NULL);
    for (int j = 0; j < 2 * TEST_PW_N; j += 7) {
        memcpy(up, u, sizeof up);
        up[j] += 1e-5;
        double ep = test_pw_energy(&pb, up, NULL, NULL);
        up[j] -= 2e-5;
        double em = test_pw_energy(&pb, up, NULL, NULL);
        CHECK_MSG(fabs((ep - em) / 2e-5 - g[j]) <= 1e-6 * (1 + fabs(g[j])), "j %d fd %.10g g %.10g", j, (ep - em) / 2e-5, g[j]);
    }
}

static void test_pillow_vs_axisymmetric(void) {
    double a = 10, p_kpa = 50;
    test_pw_problem pb = { a, p_kpa * 1e-3 };
    double u[2 * TEST_PW_N], gn = 0;
    for (int i = 1; i <= TEST_PW_N; i++) u[i - 1] = 0.8 * a * i / TEST_PW_N;
    for (int i = 0; i < TEST_PW_N; i++) u[TEST_PW_N + i] = 0.4 * a * (1 - pow((double)i / TEST_PW_N, 2));
    REQUIRE(test_pw_solve(&pb, u, &gn));
    double r[TEST_PW_N + 1], z[TEST_PW_N + 1], vol1d;
    test_pw_unpack(u, r, z);
    test_pw_energy(&pb, u, NULL, &vol1d);
    double height1d = 2 * z[0], rim1d = r[TEST_PW_N];

    test_grid g = test_disc_make(a, 14);
    infl_mesh m;
    memset(&m, 0, sizeof m);
    m.num_vertices = g.nv;
    m.num_triangles = g.nt;
    m.vertices = g.xyz;
    m.triangles = g.tris; /* no "fused" attribute: the boundary (rim) is fused */
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_sim_opts o;
    infl_sim_defaults(&o);
    o.pressure_kpa = p_kpa;
    infl_sim_result res;
    infl_status st = infl_sheet_simulate(ctx, &m, &o, &res);
    CHECK_MSG(st == INFL_OK, "%s: %s", infl_status_string(st), infl_ctx_message(ctx));
    REQUIRE(res.top);
    CHECK(res.converged && res.gradient_rel <= 1e-9);
    double height = sqrt(pow(res.top[0] - res.bottom[0], 2) + pow(res.top[1] - res.bottom[1], 2) +
                         pow(res.top[2] - res.bottom[2], 2));
    /* rim radius about the rim centroid */
    double cx = 0, cy = 0, cz = 0, rim = 0;
    int nrim = 6 * 14, first = g.nv - nrim;
    for (int v = first; v < g.nv; v++) { cx += res.top[3 * v]; cy += res.top[3 * v + 1]; cz += res.top[3 * v + 2]; }
    cx /= nrim; cy /= nrim; cz /= nrim;
    for (int v = first; v < g.nv; v++)
        rim += sqrt(pow(res.top[3 * v] - cx, 2) + pow(res.top[3 * v + 1] - cy, 2) + pow(res.top[3 * v + 2] - cz, 2)) / nrim;
    printf("    pillow a=%g p=%g kPa: height %.4f (1D %.4f), rim %.4f (1D %.4f), volume %.2f (1D %.2f), %d iterations\n",
           a, p_kpa, height, height1d, rim, rim1d, res.volume, vol1d, res.iterations);
    CHECK_NEAR(height, height1d, 0.01 * height1d);
    CHECK_NEAR(rim, rim1d, 0.01 * rim1d);
    CHECK_NEAR(res.volume, vol1d, 0.02 * vol1d);
    /* wrinkles near the rim (hoop compression), taut at the centre */
    int wrinkled = 0;
    for (int t = 0; t < res.num_triangles; t++) wrinkled += res.tension_top[t] == INFL_SIM_WRINKLED;
    CHECK(wrinkled > 0);
    CHECK(res.max_strain > 0);
    infl_sim_result_free(ctx, &res);
    test_grid_free(&g);
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_pillow_1d_gradient),
    TEST(test_pillow_vs_axisymmetric),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
