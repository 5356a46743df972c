/* Fuzz target: the SVG sheet reader and, for inputs that parse, the sheet mesher
   with a small Steiner cap (public API only). */
#include "../../inflatable.h"
#include <stdint.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    infl_ctx *ctx = NULL;
    infl_curve_set cs;
    if (size > (1u << 20)) return 0;
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 0;
    infl_ctx_set_progress(ctx, NULL, NULL);
    if (infl_sheet_svg_parse(ctx, (const char *)data, size, &cs) == INFL_OK) {
        infl_sheet_mesh_opts o;
        infl_mesh m;
        infl_sheet_mesh_defaults(&o);
        o.max_steiner = 20000;
        if (infl_sheet_mesh(ctx, &cs, &o, &m) == INFL_OK) infl_mesh_free(ctx, &m);
        infl_curve_set_free(ctx, &cs);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
