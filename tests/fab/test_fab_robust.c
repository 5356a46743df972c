/* Robustness: a few hundred random, often hostile curve sets and option sets (empty,
   one-point, duplicate and NaN points, huge coordinates, copies of curves, tiny and
   huge weld widths, small beds, every dialect). Every call must return a status, never
   crash or hang; on success the program must pass the G-code checker and the other
   writers must work; on failure the output must be empty. */
#include "../harness.h"
#include "fab/fab.h"
#include "gcode_check.h"

static int append_bytes(void *user, const void *data, size_t size) {
    infl__buf *b = (infl__buf *)user;
    infl__buf_append(b, (const char *)data, size);
    return b->failed;
}

static int discard(void *user, const void *data, size_t size) {
    (void)data;
    *(size_t *)user += size;
    return 0;
}

static double pick_coord(infl__rng *r, double scale, int hostile) {
    uint64_t u = infl__rng_next(r) % 1000;
    if (hostile && u < 3) return NAN;
    if (hostile && u < 6) return 1e8 * (infl__rng_uniform(r) - 0.5);
    if (u < 10) return (double)(int)(scale * infl__rng_uniform(r)); /* integer grid: many duplicates */
    return scale * infl__rng_uniform(r);
}

static void test_random_inputs(void) {
    infl_ctx *ctx = NULL;
    infl__rng r;
    int iter, ok = 0, failed = 0;
    REQUIRE(infl_ctx_create(&ctx, NULL) == INFL_OK);
    infl__rng_seed(&r, 2026);
    for (iter = 0; iter < 120; iter++) {
        infl_curve curves[24];
        double pts[24][2 * 24];
        infl_curve_set set;
        infl_toolpath_opts o;
        infl_toolpath tp;
        infl_status st;
        int nc = (int)(infl__rng_next(&r) % 24), k, j;
        double scale = iter % 7 == 0 ? 3000.0 : 400.0;
        int hostile = iter % 5 == 0;
        for (k = 0; k < nc; k++) {
            int n = (int)(infl__rng_next(&r) % 24);
            uint64_t mode = infl__rng_next(&r) % 10;
            curves[k].kind = (int32_t)(infl__rng_next(&r) % 3);
            if (hostile && infl__rng_next(&r) % 50 == 0) curves[k].kind = 9; /* invalid */
            curves[k].closed = (int32_t)(infl__rng_next(&r) % 2);
            curves[k].num_points = n;
            curves[k].points = pts[k];
            for (j = 0; j < n; j++) {
                if (mode == 0 && k > 0 && j < curves[k - 1].num_points) { /* a copy, 0.5 mm off */
                    pts[k][2 * j] = pts[k - 1][2 * j] + 0.5;
                    pts[k][2 * j + 1] = pts[k - 1][2 * j + 1];
                } else if (mode == 1 && j > 0) { /* a polyline wandering in small steps */
                    pts[k][2 * j] = pts[k][2 * j - 2] + 5.0 * (infl__rng_uniform(&r) - 0.3);
                    pts[k][2 * j + 1] = pts[k][2 * j - 1] + 5.0 * (infl__rng_uniform(&r) - 0.5);
                } else {
                    pts[k][2 * j] = pick_coord(&r, scale, hostile);
                    pts[k][2 * j + 1] = pick_coord(&r, scale, hostile);
                }
            }
        }
        set.num_curves = nc;
        set.curves = curves;
        infl_toolpath_defaults(&o);
        o.dialect = (int)(infl__rng_next(&r) % 3);
        o.teardrops = (int)(infl__rng_next(&r) % 2);
        o.air_assist = (int)(infl__rng_next(&r) % 2);
        o.optimize_order = infl__rng_next(&r) % 5 != 0;
        o.mirror_y = (int)(infl__rng_next(&r) % 2);
        if (infl__rng_next(&r) % 3 == 0) o.weld_width_mm = 0.5 + 5.5 * infl__rng_uniform(&r);
        if (infl__rng_next(&r) % 4 == 0) o.inlet_gap_mm = 50.0 * infl__rng_uniform(&r);
        if (infl__rng_next(&r) % 4 == 0) {
            o.bed_width_mm = 200 + 800 * infl__rng_uniform(&r);
            o.bed_height_mm = 200 + 800 * infl__rng_uniform(&r);
        }
        if (infl__rng_next(&r) % 10 == 0) o.rotation_steps = 8;
        st = infl_toolpath_plan(ctx, &set, &o, &tp);
        if (st != INFL_OK) {
            CHECK(st == INFL_ERR_INVALID_ARGUMENT || st == INFL_ERR_OUT_OF_BOUNDS);
            CHECK(tp.num_paths == 0 && tp.paths == NULL);
            CHECK(infl_ctx_message(ctx)[0] != 0);
            failed++;
            continue;
        }
        ok++;
        {
            infl__buf b;
            gcheck c;
            infl_curve_set placed;
            infl_image img;
            size_t bytes = 0;
            infl__buf_init(&b, ctx);
            CHECK_OK(infl_toolpath_write_gcode_to(ctx, &tp, append_bytes, &b));
            REQUIRE(b.data);
            memset(&c, 0, sizeof c);
            c.dialect = o.dialect;
            c.expect_s = infl__fab_s_value(&o);
            c.expect_f = o.feed_mm_min;
            c.bed_w = o.bed_width_mm;
            c.bed_h = o.bed_height_mm;
            c.margin = o.margin_mm;
            c.air = o.air_assist;
            check_program(&c, b.data);
            CHECK_MSG(c.errors == 0, "iteration %d", iter);
            CHECK(tp.travel_length_mm <= tp.nearest_neighbour_travel_mm + 1e-6);
            infl__buf_free(&b);
            CHECK_OK(infl_toolpath_curves(ctx, &tp, &placed));
            CHECK_OK(infl_sheet_svg_write_to(ctx, &placed, discard, &bytes));
            CHECK_OK(infl_sheet_dxf_write_to(ctx, &placed, discard, &bytes));
            for (k = 0; k < placed.num_curves; k++) infl_free(ctx, placed.curves[k].points);
            infl_free(ctx, placed.curves);
            CHECK_OK(infl_toolpath_render(ctx, &tp, 64, &img));
            infl_image_free(ctx, &img);
        }
        infl_toolpath_free(ctx, &tp);
    }
    printf("    %d planned, %d refused\n", ok, failed);
    CHECK(ok > 40 && failed > 15); /* both paths exercised */
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {TEST(test_random_inputs)};
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
