/* The end-to-end check of the inverse design on a dome and a saddle (the
   bench_design targets: 1521 vertices on [-150, 150]^2 mm, cell 40 mm): the whole flow
   (coarsened design, stripes, extraction, sheet mesh, inflation, 40 iterations of the
   full-scale shape optimization in 3 rounds, springs released) must reach
   shape_error_mean_rel <= 0.25% and shape_error_max_rel <= 1% on its free equilibrium.
   Sheet edges h/6 (8.9k / 9.2k-vertex sheets; the library default h/10 doubles the time).
   Each case takes 2.5-3 minutes of one core, so it is skipped in the sanitizer build
   (test_design_release runs the same stages there on a small sheet). */
#ifndef INFL_DESIGN_END_TO_END_H
#define INFL_DESIGN_END_TO_END_H
#include "../harness.h"
#include "design_test_meshes.h"

static inline void design_e2e_run(int saddle) {
#if defined(__SANITIZE_ADDRESS__)
    (void)saddle;
    printf("    skipped under the sanitizers (minutes of Newton solves; the plain build runs it)\n");
#else
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1; /* make test runs two test programs at a time */
    REQUIRE(infl_ctx_create(&ctx, &cfg) == INFL_OK);
    infl_mesh target;
    REQUIRE(tm_grid(ctx, 38, 38, -150, 150, -150, 150, &target));
    for (int32_t v = 0; v < target.num_vertices; v++) {
        double *p = target.vertices + 3 * v, x = p[0], y = p[1];
        p[2] = saddle ? (x * x - y * y) / 600.0 : 60 * (1 - 0.5 * (x * x + y * y) / (150.0 * 150.0));
    }
    infl_design_opts o;
    infl_design_defaults(&o);
    o.cell_size_mm = 40;
    o.mesh_edge_fraction = 1.0 / 6;
    o.remesh_check = 0;
    infl_design_result r;
    infl_status st = infl_design(ctx, &target, &o, &r);
    CHECK_MSG(st == INFL_OK, "%s", infl_ctx_message(ctx));
    if (st == INFL_OK) {
        printf("    %s: %d-vertex sheet, %d iterations: mean %.4f%% max %.4f%% (before %.4f%% / %.4f%%), released %d\n",
               saddle ? "saddle" : "dome", (int)r.sheet.num_vertices, r.shape_opt_iterations,
               100 * r.shape_error_mean_rel, 100 * r.shape_error_max_rel, 100 * r.shape_error_mean_rel_before,
               100 * r.shape_error_max_rel_before, r.released);
        CHECK(r.sheet.num_vertices > 5000 && r.released && r.sim.converged);
        CHECK(r.shape_error_mean_rel <= 0.0025);
        CHECK(r.shape_error_max_rel <= 0.01);
        CHECK(r.shape_error_max_rel < r.shape_error_max_rel_before && r.shape_error_mean_rel < r.shape_error_mean_rel_before);
        infl_design_result_free(ctx, &r);
    }
    infl_mesh_free(ctx, &target);
    infl_ctx_destroy(ctx);
#endif
}
#endif
