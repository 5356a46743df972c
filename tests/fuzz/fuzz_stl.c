/* Fuzz target: the STL reader (infl_mesh_read_memory), then the checker on
   what it returns, and a second read that drops degenerate faces. Public API only. */
#include "inflatable.h"
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_mesh mesh;
    infl_mesh_read_opts opts;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 0;
    if (infl_mesh_read_memory(ctx, data, size, "stl", &mesh) == INFL_OK) {
        infl_mesh_report report;
        infl_mesh_bvh *bvh = NULL;
        char text[512];
        if (infl_mesh_check(ctx, &mesh, &report) == INFL_OK) infl_mesh_report_format(&report, text, sizeof text);
        if (infl_mesh_bvh_build(ctx, &mesh, &bvh) == INFL_OK) {
            double q[3] = {0.25, -0.5, 1.0};
            infl_closest_point cp;
            infl_mesh_bvh_closest(bvh, q, &cp);
            infl_mesh_bvh_free(ctx, bvh);
        }
        infl_mesh_free(ctx, &mesh);
    } else if (strlen(infl_ctx_message(ctx)) == 0) {
        __builtin_trap(); /* every failure must say what was wrong */
    }
    infl_mesh_read_opts_defaults(&opts);
    opts.drop_degenerate = 1;
    if (infl_mesh_read_memory_ex(ctx, data, size, "stl", &opts, &mesh) == INFL_OK) infl_mesh_free(ctx, &mesh);
    infl_ctx_destroy(ctx);
    return 0;
}
