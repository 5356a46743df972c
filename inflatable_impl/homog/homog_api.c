/* homog — the public entry points: options, infl_homogenize_mesh, helpers. */
#include "homog.h"
#include <math.h>
#include <string.h>

void infl_cell_mesh_free(infl_ctx *ctx, infl_cell_mesh *mesh) {
    if (!mesh) return;
    infl__free(ctx, mesh->rest_positions);
    infl__free(ctx, mesh->triangles);
    infl__free(ctx, mesh->fused);
    memset(mesh, 0, sizeof *mesh);
}

void infl_homog_opts_defaults(infl_homog_opts *o) {
    memset(o, 0, sizeof *o);
    o->cell_size_mm = 5.0;
    o->pressure_kpa = 300.0;
    o->pi = 0.0;
    o->young_mpa = 300.0;
    o->thickness_mm = 0.075;
    o->resolution = 1.0 / 25.0;
    o->grad_tol = 1e-10;
    o->max_newton_iterations = 200;
    o->compute_stiffness = 1;
    o->allow_bending = 1;
}
