/* design — stage (vi) of the design flow: the re-simulation check. The design's own
   sheet mesh is the one the shape optimization fitted; a user (or a checker) who
   re-simulates curves.svg gets a fresh mesh of the same curves. Here the final curves
   are meshed exactly as `inflatable simulate curves.svg` meshes them (the same curves:
   the SVG writer's decimals read back to the same doubles; the same max edge and merge
   tolerance, which curves.svg carries as hints), the design's inflated state is
   transferred onto that mesh as the start, and the free equilibrium (rigid-motion pins)
   is solved and measured like shape_error_*. The difference to shape_error_* is how far
   the free shape moves with the triangulation (doc/design.md, "Re-simulating"). The
   flat-start check then inflates the same mesh from the automatic start. */
#include "design.h"
#include <math.h>
#include <string.h>

/* The final curves meshed as `inflatable simulate curves.svg` meshes them, and the
   design's inflated state (target frame) carried over by rest position: *top, *bottom
   (3 per new vertex, caller frees). */
static infl_status infl__flow_remesh_state(infl_ctx *ctx, const infl_design_result *out, infl_mesh *mesh, double **top,
                                           double **bottom) {
    infl_sheet_mesh_opts mo;
    infl_status st;
    *top = *bottom = NULL;
    memset(mesh, 0, sizeof *mesh);
    infl_sheet_mesh_defaults(&mo);
    mo.max_edge_length = out->mesh_max_edge_mm;
    mo.merge_tol = out->mesh_merge_tol_mm;
    st = infl_sheet_mesh(ctx, &out->curves, &mo, mesh);
    if (st != INFL_OK) return st;
    *top = INFL__NEW(ctx, double, 3 * (size_t)mesh->num_vertices);
    *bottom = INFL__NEW(ctx, double, 3 * (size_t)mesh->num_vertices);
    if (!*top || !*bottom) st = infl__no_memory(ctx, "design: re-mesh");
    else st = infl_sim_transfer(ctx, &out->sheet, out->inflated_top, out->inflated_bottom, mesh, *top, *bottom);
    if (st != INFL_OK) {
        infl__free(ctx, *top);
        infl__free(ctx, *bottom);
        *top = *bottom = NULL;
        infl_mesh_free(ctx, mesh);
    }
    return st;
}

/* The flat-start check: the re-meshed sheet inflated from the automatic start, as
   `inflatable simulate curves.svg` and a fabricated sheet start. Its frame and its side are
   arbitrary: the fit to the design's fused points (fused_start, packed) is tried for the
   state and for its mirror image (z -> -z: the sheets swapped, an equilibrium as well) and
   the better one is kept. */
static infl_status infl__flow_flat_start_check(infl_ctx *ctx, const infl_mesh_bvh *target_bvh,
                                               const infl_design_opts *opts, const infl_mesh *mesh,
                                               const double *fused_start, infl_design_result *out) {
    int32_t nv = mesh->num_vertices;
    const double *fused = infl__design_vertex_attribute(mesh, "fused");
    double *pos = INFL__NEW(ctx, double, 3 * (size_t)nv), *packed = INFL__NEW(ctx, double, 3 * (size_t)nv);
    double *aligned = INFL__NEW(ctx, double, 3 * (size_t)nv);
    infl_sim_opts so;
    infl_sim_result r;
    infl_status st = INFL_OK;
    memset(&r, 0, sizeof r);
    if (!pos || !packed || !aligned) { st = infl__no_memory(ctx, "design: flat-start check"); goto done; }
    infl__flow_sim_opts(opts, out, NULL, NULL, 0, NULL, opts->flat_start_max_iter > 0 ? opts->flat_start_max_iter : 600,
                        &so);
    st = infl_sheet_simulate(ctx, mesh, &so, &r);
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK; /* reported through flat_start_converged */
    if (st != INFL_OK) goto done;
    for (int mirror = 0; mirror < 2; mirror++) {
        double rot[9], t[3], mean, mx;
        memcpy(pos, r.top, 3 * sizeof(double) * (size_t)nv);
        if (mirror)
            for (int32_t v = 0; v < nv; v++) pos[3 * (size_t)v + 2] = -pos[3 * (size_t)v + 2];
        int32_t nf = infl__flow_gather_fused(nv, fused, pos, packed);
        st = infl__flow_align(ctx, target_bvh, nf, packed, fused_start, 8, rot, t);
        if (st != INFL_OK) goto done;
        infl__flow_apply(rot, t, nv, pos, aligned);
        infl__flow_error(target_bvh, nv, fused, aligned, out->bbox_diagonal_mm, &mean, &mx);
        if (mirror == 0 || mean < out->shape_error_mean_rel_flat_start) {
            out->shape_error_mean_rel_flat_start = mean;
            out->shape_error_max_rel_flat_start = mx;
            out->flat_start_mirrored = mirror;
        }
    }
    out->flat_started = 1;
    out->flat_start_iterations = r.iterations;
    out->flat_start_converged = r.converged;
done:
    infl_sim_result_free(ctx, &r);
    infl__free(ctx, pos);
    infl__free(ctx, packed);
    infl__free(ctx, aligned);
    return st;
}

infl_status infl__flow_remesh_check(infl_ctx *ctx, const infl_mesh_bvh *target_bvh, const infl_design_opts *opts,
                                    infl_design_result *out) {
    infl_mesh mesh;
    infl_sim_opts so;
    infl_sim_result r;
    double *start = NULL, *start_bottom = NULL, *fused_start = NULL, *fused_sim = NULL, *aligned = NULL;
    double rot[9], t[3];
    const double *fused;
    int32_t nv, nf;
    infl_status st;
    memset(&r, 0, sizeof r);
    st = infl__flow_remesh_state(ctx, out, &mesh, &start, &start_bottom);
    if (st != INFL_OK) return st;
    nv = mesh.num_vertices;
    fused = infl__design_vertex_attribute(&mesh, "fused");
    fused_start = INFL__NEW(ctx, double, 3 * (size_t)nv);
    fused_sim = INFL__NEW(ctx, double, 3 * (size_t)nv);
    aligned = INFL__NEW(ctx, double, 3 * (size_t)nv);
    if (!fused_start || !fused_sim || !aligned) {
        st = infl__no_memory(ctx, "design: re-mesh check");
        goto done;
    }
    infl__flow_sim_opts(opts, out, start, start_bottom, 0, NULL, opts->release_max_iter, &so);
    st = infl_sheet_simulate(ctx, &mesh, &so, &r);
    if (st == INFL_ERR_NOT_CONVERGED) st = INFL_OK; /* reported through remeshed_converged */
    if (st != INFL_OK) goto done;
    /* aligned to the target like the design's free state: seeded by the start's fused
       points (the equilibrium moves little from there), refined by closest points */
    (void)infl__flow_gather_fused(nv, fused, start, fused_start);
    nf = infl__flow_gather_fused(nv, fused, r.top, fused_sim);
    if (nf < 3) {
        st = infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "design: re-mesh check: the re-meshed sheet has %d fused vertices",
                         (int)nf);
        goto done;
    }
    st = infl__flow_align(ctx, target_bvh, nf, fused_sim, fused_start, 8, rot, t);
    if (st != INFL_OK) goto done;
    infl__flow_apply(rot, t, nv, r.top, aligned);
    infl__flow_error(target_bvh, nv, fused, aligned, out->bbox_diagonal_mm, &out->shape_error_mean_rel_remeshed,
                     &out->shape_error_max_rel_remeshed);
    out->remeshed = 1;
    out->remeshed_vertices = nv;
    out->remeshed_iterations = r.iterations;
    out->remeshed_converged = r.converged;
    if (opts->flat_start_check) st = infl__flow_flat_start_check(ctx, target_bvh, opts, &mesh, fused_start, out);
done:
    infl_sim_result_free(ctx, &r);
    infl_mesh_free(ctx, &mesh);
    infl__free(ctx, start);
    infl__free(ctx, start_bottom);
    infl__free(ctx, fused_start);
    infl__free(ctx, fused_sim);
    infl__free(ctx, aligned);
    return st;
}
