/* fab — DXF writer (ASCII, AutoCAD R2000 / AC1015 group codes from the Autodesk DXF
   reference): HEADER ($ACADVER, $INSUNITS = 4 millimetres, $MEASUREMENT = 1 metric,
   $EXTMIN/$EXTMAX), a LAYER table (OUTLINE, FUSE, HOLE), and one LWPOLYLINE per curve
   (90 vertex count, 70 flag 1 = closed, 10/20 per vertex). Numbers: shortest
   round-trip decimals, '.' in every locale. */
#include "fab.h"
#include <string.h>

static void infl__fab_dxf_pair(infl__buf *b, int code, const char *value) {
    infl__buf_printf(b, "%3d\n%s\n", code, value);
}
static void infl__fab_dxf_num(infl__buf *b, int code, double v) {
    infl__buf_printf(b, "%3d\n", code);
    infl__buf_double(b, v);
    infl__buf_puts(b, "\n");
}
static void infl__fab_dxf_int(infl__buf *b, int code, long v) { infl__buf_printf(b, "%3d\n%ld\n", code, v); }

static void infl__fab_dxf_build(const infl_curve_set *curves, infl__buf *b) {
    static const char *layer[3] = {"OUTLINE", "FUSE", "HOLE"};
    static const int colour[3] = {7, 1, 5};
    double box[4] = {1e300, 1e300, -1e300, -1e300};
    long handle = 0x100;
    int32_t c, k;
    char h[32];
    for (c = 0; c < curves->num_curves; c++)
        for (k = 0; k < curves->curves[c].num_points; k++) {
            const double *q = curves->curves[c].points + 2 * k;
            if (q[0] < box[0]) box[0] = q[0];
            if (q[1] < box[1]) box[1] = q[1];
            if (q[0] > box[2]) box[2] = q[0];
            if (q[1] > box[3]) box[3] = q[1];
        }
    if (box[0] > box[2]) box[0] = box[1] = box[2] = box[3] = 0.0;
    infl__fab_dxf_pair(b, 999, "inflatable sheet curves, millimetres");
    infl__fab_dxf_pair(b, 0, "SECTION");
    infl__fab_dxf_pair(b, 2, "HEADER");
    infl__fab_dxf_pair(b, 9, "$ACADVER");
    infl__fab_dxf_pair(b, 1, "AC1015");
    infl__fab_dxf_pair(b, 9, "$INSUNITS");
    infl__fab_dxf_int(b, 70, 4);
    infl__fab_dxf_pair(b, 9, "$MEASUREMENT");
    infl__fab_dxf_int(b, 70, 1);
    infl__fab_dxf_pair(b, 9, "$EXTMIN");
    infl__fab_dxf_num(b, 10, box[0]);
    infl__fab_dxf_num(b, 20, box[1]);
    infl__fab_dxf_num(b, 30, 0.0);
    infl__fab_dxf_pair(b, 9, "$EXTMAX");
    infl__fab_dxf_num(b, 10, box[2]);
    infl__fab_dxf_num(b, 20, box[3]);
    infl__fab_dxf_num(b, 30, 0.0);
    infl__fab_dxf_pair(b, 0, "ENDSEC");
    infl__fab_dxf_pair(b, 0, "SECTION");
    infl__fab_dxf_pair(b, 2, "TABLES");
    infl__fab_dxf_pair(b, 0, "TABLE");
    infl__fab_dxf_pair(b, 2, "LAYER");
    infl__fab_dxf_pair(b, 5, "2");
    infl__fab_dxf_pair(b, 100, "AcDbSymbolTable");
    infl__fab_dxf_int(b, 70, 3);
    for (k = 0; k < 3; k++) {
        infl__fab_dxf_pair(b, 0, "LAYER");
        snprintf(h, sizeof h, "%lX", (unsigned long)(0x10 + k));
        infl__fab_dxf_pair(b, 5, h);
        infl__fab_dxf_pair(b, 100, "AcDbSymbolTableRecord");
        infl__fab_dxf_pair(b, 100, "AcDbLayerTableRecord");
        infl__fab_dxf_pair(b, 2, layer[k]);
        infl__fab_dxf_int(b, 70, 0);
        infl__fab_dxf_int(b, 62, colour[k]);
        infl__fab_dxf_pair(b, 6, "CONTINUOUS");
    }
    infl__fab_dxf_pair(b, 0, "ENDTAB");
    infl__fab_dxf_pair(b, 0, "ENDSEC");
    infl__fab_dxf_pair(b, 0, "SECTION");
    infl__fab_dxf_pair(b, 2, "ENTITIES");
    for (c = 0; c < curves->num_curves; c++) {
        const infl_curve *cv = &curves->curves[c];
        int kind = cv->kind >= 0 && cv->kind <= 2 ? (int)cv->kind : 1;
        if (cv->num_points < 1) continue;
        infl__fab_dxf_pair(b, 0, "LWPOLYLINE");
        snprintf(h, sizeof h, "%lX", (unsigned long)handle++);
        infl__fab_dxf_pair(b, 5, h);
        infl__fab_dxf_pair(b, 100, "AcDbEntity");
        infl__fab_dxf_pair(b, 8, layer[kind]);
        infl__fab_dxf_pair(b, 100, "AcDbPolyline");
        infl__fab_dxf_int(b, 90, (long)cv->num_points);
        infl__fab_dxf_int(b, 70, cv->closed ? 1 : 0);
        infl__fab_dxf_num(b, 43, 0.0);
        for (k = 0; k < cv->num_points; k++) {
            infl__fab_dxf_num(b, 10, cv->points[2 * k]);
            infl__fab_dxf_num(b, 20, cv->points[2 * k + 1]);
        }
    }
    infl__fab_dxf_pair(b, 0, "ENDSEC");
    infl__fab_dxf_pair(b, 0, "EOF");
}

infl_status infl_sheet_dxf_write_to(infl_ctx *ctx, const infl_curve_set *curves, infl_write_fn write, void *user) {
    infl__buf b;
    infl_status st;
    if (!write) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "dxf: write callback is NULL");
    if ((st = infl__fab_check_curves(ctx, curves, "dxf")) != INFL_OK) return st;
    infl__buf_init(&b, ctx);
    infl__fab_dxf_build(curves, &b);
    if (b.failed) st = infl__no_memory(ctx, "dxf");
    else if (write(user, b.data, b.len) != 0) st = infl__error(ctx, INFL_ERR_IO, "dxf: the write callback failed");
    infl__buf_free(&b);
    return st;
}

infl_status infl_sheet_dxf_write(infl_ctx *ctx, const char *path, const infl_curve_set *curves) {
    infl__buf b;
    infl_status st;
    if (!path) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "dxf: path is NULL");
    if ((st = infl__fab_check_curves(ctx, curves, "dxf")) != INFL_OK) return st;
    infl__buf_init(&b, ctx);
    infl__fab_dxf_build(curves, &b);
    st = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return st;
}
