/* Stage (v) of the design flow: the springs released. On a small canopy design the
   result's equilibrium is the free one (no spring energy), inflated_top is a rigid motion
   of it, the reported shape error is the distance of those fused vertices to the target
   (recomputed here independently), and the target-attracted error is kept beside it. */
#include "../harness.h"
#include "../../inflatable.h"
#include <math.h>
#include <string.h>

static const double *test_rel_fused(const infl_mesh *m) {
    for (int32_t k = 0; k < m->num_attributes; k++)
        if (!strcmp(m->attributes[k].name, "fused")) return m->attributes[k].values;
    return NULL;
}

static void test_release_reports_the_free_equilibrium(void) {
    infl_ctx *ctx = NULL;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl_mesh target;
    CHECK_OK(infl_demo_target(ctx, 12, 8, &target));
    infl_design_opts o;
    infl_design_defaults(&o);
    o.cell_size_mm = 100;
    o.mesh_edge_fraction = 1.0 / 6.0; /* coarser than the default: a short test */
    o.shape_opt_iterations = 1;
    o.shape_opt_rounds = 1;
    o.release_max_iter = 60;
    infl_design_result r;
    CHECK_OK(infl_design(ctx, &target, &o, &r));
    CHECK(r.released == 1);
    CHECK(r.sim.fit_energy == 0);
    CHECK(isfinite(r.shape_error_mean_rel_attracted) && r.shape_error_max_rel_attracted >= r.shape_error_mean_rel_attracted);
    /* the release shift bounds the change of the mean error (triangle inequality per
       fused vertex: |d(x_free, T) - d(x_held, T)| <= |x_free - x_held|); a released sheet moves */
    CHECK(r.release_shift_mean_rel > 0 && r.release_shift_mean_rel < 0.1);
    CHECK(fabs(r.shape_error_mean_rel - r.shape_error_mean_rel_attracted) <= r.release_shift_mean_rel * (1 + 1e-12));
    const double *fused = test_rel_fused(&r.sheet);
    REQUIRE(fused);
    /* inflated_top = R sim.top + t: pairwise distances kept */
    int32_t nv = r.sheet.num_vertices, a = 0, b = nv / 2, c = nv - 1;
    int32_t pairs[3][2] = {{a, b}, {b, c}, {a, c}};
    for (int k = 0; k < 3; k++) {
        double d0 = 0, d1 = 0;
        for (int e = 0; e < 3; e++) {
            double u = r.sim.top[3 * pairs[k][0] + e] - r.sim.top[3 * pairs[k][1] + e];
            double w = r.inflated_top[3 * pairs[k][0] + e] - r.inflated_top[3 * pairs[k][1] + e];
            d0 += u * u;
            d1 += w * w;
        }
        CHECK_REL(sqrt(d1), sqrt(d0), 1e-9);
    }
    /* the reported error is that of the written inflated sheet */
    infl_mesh_bvh *bvh = NULL;
    CHECK_OK(infl_mesh_bvh_build(ctx, &target, &bvh));
    double sum = 0, mx = 0;
    int32_t n = 0;
    for (int32_t v = 0; v < nv; v++) {
        if (fused[v] == 0) continue;
        infl_closest_point cp;
        infl_mesh_bvh_closest(bvh, r.inflated_top + 3 * (size_t)v, &cp);
        sum += cp.distance;
        mx = fmax(mx, cp.distance);
        n++;
    }
    REQUIRE(n > 0);
    CHECK_REL(r.shape_error_mean_rel, sum / n / r.bbox_diagonal_mm, 1e-9);
    CHECK_REL(r.shape_error_max_rel, mx / r.bbox_diagonal_mm, 1e-9);
    /* the written curves pass through every fused vertex of the optimized sheet (the
       mesher's split points moved on their own), so re-meshing curves.svg gives that sheet */
    double worst = 0;
    for (int32_t v = 0; v < nv; v++) {
        if (fused[v] == 0) continue;
        const double *p = r.sheet.vertices + 3 * (size_t)v;
        double best = INFINITY;
        for (int32_t ci = 0; ci < r.curves.num_curves; ci++) {
            const infl_curve *cv = &r.curves.curves[ci];
            int32_t ns = cv->closed ? cv->num_points : cv->num_points - 1;
            for (int32_t i = 0; i < ns; i++) {
                const double *p0 = cv->points + 2 * (size_t)i, *p1 = cv->points + 2 * (size_t)((i + 1) % cv->num_points);
                double dx = p1[0] - p0[0], dy = p1[1] - p0[1], l2 = dx * dx + dy * dy;
                double t = l2 > 0 ? ((p[0] - p0[0]) * dx + (p[1] - p0[1]) * dy) / l2 : 0;
                t = fmin(1, fmax(0, t));
                best = fmin(best, hypot(p0[0] + t * dx - p[0], p0[1] + t * dy - p[1]));
            }
        }
        worst = fmax(worst, best);
    }
    CHECK_MSG(worst < 1e-6 * r.bbox_diagonal_mm, "a fused vertex lies %.3g mm off the written curves", worst);
    /* the sheet is placed in the positive quadrant (the SVG viewBox starts at 0 0) */
    double lo[2] = {INFINITY, INFINITY};
    for (int32_t ci = 0; ci < r.curves.num_curves; ci++)
        for (int32_t i = 0; i < r.curves.curves[ci].num_points; i++)
            for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], r.curves.curves[ci].points[2 * (size_t)i + k]);
    CHECK_NEAR(lo[0], 5.0, 1e-9);
    CHECK_NEAR(lo[1], 5.0, 1e-9);
    /* stage (vi) meshed what `inflatable simulate curves.svg` meshes: the SVG written with
       its hints and read back gives a mesh of the same size; the check's figures are a
       measured free equilibrium of that mesh */
    REQUIRE(r.remeshed == 1);
    {
        char path[512];
        infl_sheet_info info = {r.mesh_max_edge_mm, r.mesh_merge_tol_mm, r.pressure_kpa}, back;
        infl_curve_set cs;
        infl_sheet_mesh_opts mo;
        infl_mesh m;
        infl_test_path(path, sizeof path, "release_curves.svg");
        CHECK_OK(infl_sheet_svg_write_info(ctx, path, &r.curves, &info));
        CHECK_OK(infl_sheet_svg_read_info(ctx, path, &cs, &back));
        infl_sheet_mesh_defaults(&mo);
        mo.max_edge_length = back.max_edge_mm;
        mo.merge_tol = back.merge_tol_mm;
        CHECK_OK(infl_sheet_mesh(ctx, &cs, &mo, &m));
        CHECK(m.num_vertices == r.remeshed_vertices);
        /* the flat-start check is that mesh inflated from the automatic start, with the
           design's simulation options: an independent solve takes the same steps */
        REQUIRE(r.flat_started == 1);
        infl_sim_opts so = o.sim;
        so.pressure_kpa = r.pressure_kpa;
        so.young_mpa = o.young_mpa;
        so.thickness_mm = o.thickness_mm;
        so.max_iter = o.flat_start_max_iter;
        infl_sim_result fr;
        infl_status fst = infl_sheet_simulate(ctx, &m, &so, &fr);
        CHECK(fst == INFL_OK || fst == INFL_ERR_NOT_CONVERGED);
        CHECK(fr.iterations == r.flat_start_iterations && fr.converged == r.flat_start_converged);
        printf("    flat-start check: %d steps, converged %d, %.3f%% / %.3f%%%s\n", r.flat_start_iterations,
               r.flat_start_converged, 100 * r.shape_error_mean_rel_flat_start, 100 * r.shape_error_max_rel_flat_start,
               r.flat_start_mirrored ? " (mirror image)" : "");
        CHECK(isfinite(r.shape_error_mean_rel_flat_start) && r.shape_error_mean_rel_flat_start > 0);
        CHECK(r.shape_error_max_rel_flat_start >= r.shape_error_mean_rel_flat_start &&
              r.shape_error_max_rel_flat_start < 0.2);
        infl_sim_result_free(ctx, &fr);
        infl_mesh_free(ctx, &m);
        infl_curve_set_free(ctx, &cs);
    }
    CHECK(r.remeshed_iterations > 0);
    CHECK(isfinite(r.shape_error_mean_rel_remeshed) && r.shape_error_mean_rel_remeshed > 0);
    CHECK(r.shape_error_max_rel_remeshed >= r.shape_error_mean_rel_remeshed);
    CHECK(r.shape_error_max_rel_remeshed < 0.2);
    infl_mesh_bvh_free(ctx, bvh);
    infl_design_result_free(ctx, &r);
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_release_reports_the_free_equilibrium),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
