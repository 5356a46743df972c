/* Embedding example: a target surface (OBJ, PLY, STL or OFF, mm) to a laser
   welding program, with the built-in cosine database.
     design_to_gcode TARGET.obj OUT.gcode [CELL_MM [SHAPE_OPT_ITERATIONS]] */
#include "../inflatable.h"
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    infl_ctx *ctx = NULL;
    infl_mesh target;
    infl_design_opts opts;
    infl_design_result design;
    infl_toolpath_opts tp_opts;
    infl_toolpath toolpath;
    infl_status st;
    if (argc < 3) { fprintf(stderr, "usage: %s TARGET.obj OUT.gcode [CELL_MM [SHAPE_OPT_ITERATIONS]]\n", argv[0]); return 2; }
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    st = infl_mesh_read(ctx, argv[1], &target);
    if (st == INFL_OK) {
        infl_design_defaults(&opts);                 /* cosine family, built-in database */
        if (argc > 3) opts.cell_size_mm = atof(argv[3]);
        if (argc > 4) opts.shape_opt_iterations = atoi(argv[4]); /* default 40 */
        st = infl_design(ctx, &target, &opts, &design);
        if (st == INFL_OK) {
            infl_toolpath_defaults(&tp_opts);         /* 1560 x 2487 mm bed, 18 W, 2000 mm/min */
            st = infl_toolpath_plan(ctx, &design.curves, &tp_opts, &toolpath);
            if (st == INFL_OK) {
                st = infl_toolpath_write_gcode(ctx, argv[2], &toolpath);
                printf("%s: weld %.0f mm, shape error max %.2f%% of the diagonal, inflate to %.0f kPa\n", argv[2],
                       toolpath.weld_length_mm, 100 * design.shape_error_max_rel, design.pressure_kpa);
                infl_toolpath_free(ctx, &toolpath);
            }
            infl_design_result_free(ctx, &design);
        }
        infl_mesh_free(ctx, &target);
    }
    if (st != INFL_OK) fprintf(stderr, "%s: %s\n", infl_status_string(st), infl_ctx_message(ctx));
    infl_ctx_destroy(ctx);
    return st == INFL_OK ? 0 : 1;
}
