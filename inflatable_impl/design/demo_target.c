/* design — the built-in demo target: a doubly curved canopy of about 600 x 400 mm
   (an elliptic dome, 70 mm high, slightly saddled along its long axis). */
#include "design.h"
#include <math.h>
#include <string.h>

infl_status infl_demo_target(infl_ctx *ctx, int32_t nx, int32_t ny, infl_mesh *out) {
    int32_t i, j, t = 0;
    const double a = 300.0, b = 200.0, height = 70.0;
    if (!ctx || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (nx < 2 || ny < 2 || nx > 2000 || ny > 2000)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "demo target: grid %d x %d out of range", (int)nx, (int)ny);
    out->vertices = INFL__NEW(ctx, double, 3 * (size_t)(nx + 1) * (size_t)(ny + 1));
    out->triangles = INFL__NEW(ctx, int32_t, 6 * (size_t)nx * (size_t)ny);
    if (!out->vertices || !out->triangles) {
        infl__free(ctx, out->vertices);
        infl__free(ctx, out->triangles);
        memset(out, 0, sizeof *out);
        return infl__no_memory(ctx, "demo target");
    }
    out->num_vertices = (nx + 1) * (ny + 1);
    out->num_triangles = 2 * nx * ny;
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            double u = 2.0 * i / nx - 1, w = 2.0 * j / ny - 1, *p = out->vertices + 3 * (size_t)(j * (nx + 1) + i);
            p[0] = a * u;
            p[1] = b * w;
            p[2] = height * (1 - 0.55 * u * u - 0.85 * w * w + 0.25 * u * u * w * w);
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int32_t v0 = j * (nx + 1) + i, v1 = v0 + 1, v2 = v0 + nx + 1, v3 = v2 + 1;
            int flip = (i + j) % 2; /* alternate diagonals: no preferred direction */
            if (!flip) {
                out->triangles[3 * t] = v0; out->triangles[3 * t + 1] = v1; out->triangles[3 * t + 2] = v3; t++;
                out->triangles[3 * t] = v0; out->triangles[3 * t + 1] = v3; out->triangles[3 * t + 2] = v2; t++;
            } else {
                out->triangles[3 * t] = v0; out->triangles[3 * t + 1] = v1; out->triangles[3 * t + 2] = v2; t++;
                out->triangles[3 * t] = v1; out->triangles[3 * t + 1] = v3; out->triangles[3 * t + 2] = v2; t++;
            }
        }
    return INFL_OK;
}
