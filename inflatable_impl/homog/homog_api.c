/* homog — the public entry points: options, infl_homogenize_mesh, helpers. */
#include "homog.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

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
    o->wall_tension_field = 1;
    o->stable_equilibrium = 1;
}

double infl_homog_bending_stiffness(const double q[5], double alpha) {
    double c = cos(alpha), s = sin(alpha);
    return q[0] * c * c * c * c + q[1] * c * c * c * s + q[2] * c * c * s * s + q[3] * c * s * s * s + q[4] * s * s * s * s;
}

double infl_homog_stretching_stiffness(const double cs[9], double beta) {
    double c = cos(beta), s = sin(beta), sig[3] = {c * c, s * s, c * s}, inv[9], det, v = 0.0;
    int i, j;
    det = cs[0] * (cs[4] * cs[8] - cs[5] * cs[7]) - cs[1] * (cs[3] * cs[8] - cs[5] * cs[6]) +
          cs[2] * (cs[3] * cs[7] - cs[4] * cs[6]);
    if (det == 0.0) return 0.0;
    inv[0] = (cs[4] * cs[8] - cs[5] * cs[7]) / det;
    inv[1] = (cs[2] * cs[7] - cs[1] * cs[8]) / det;
    inv[2] = (cs[1] * cs[5] - cs[2] * cs[4]) / det;
    inv[3] = (cs[5] * cs[6] - cs[3] * cs[8]) / det;
    inv[4] = (cs[0] * cs[8] - cs[2] * cs[6]) / det;
    inv[5] = (cs[2] * cs[3] - cs[0] * cs[5]) / det;
    inv[6] = (cs[3] * cs[7] - cs[4] * cs[6]) / det;
    inv[7] = (cs[1] * cs[6] - cs[0] * cs[7]) / det;
    inv[8] = (cs[0] * cs[4] - cs[1] * cs[3]) / det;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) v += sig[i] * inv[3 * i + j] * sig[j];
    return v != 0.0 ? 1.0 / v : INFINITY;
}

#define INFL__HAPI_NPROFILE 1000
#define INFL__HAPI_PI_CONTINUE 0.03
/* k_b below -1e-3 k_b,max is buckling (§6.3); above, round-off or a (near-)mechanism such as the
   hinge lines of straight tubes and pillows (k_b ~ -1e-5 .. -5e-4 k_b,max from discretization) */
#define INFL__HAPI_BUCKLE_REL 1e-3
infl_status infl_homogenize_mesh(infl_ctx *ctx, const infl_cell_mesh *mesh, const infl_homog_opts *opts_in,
                                 infl_homog_result *result) {
    infl_homog_opts opts;
    infl__homog_cell cell;
    infl__homog_solve_opts so;
    infl__homog_solve_info si;
    infl_homog_result r;
    double t0 = infl__seconds(), cpu0 = infl__homog_cpu_seconds(), cpu_init = 0.0, pi, kstiff, h, *x = NULL;
    infl_status st;
    int nu3, i, attempt;
    if (!result) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "homogenize: result is NULL");
    memset(result, 0, sizeof *result);
    if (opts_in) opts = *opts_in;
    else infl_homog_opts_defaults(&opts);
    h = opts.cell_size_mm;
    if (!(h > 0) || !(opts.young_mpa > 0) || !(opts.thickness_mm > 0) || !isfinite(h))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "homogenize: cell size %g mm, Young's modulus %g MPa, thickness %g mm must be positive", h,
                           opts.young_mpa, opts.thickness_mm);
    pi = opts.pi > 0 ? opts.pi : opts.pressure_kpa * 1e-3 * h / (opts.young_mpa * opts.thickness_mm);
    if (!(pi > 0) || !(pi < 10))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "homogenize: dimensionless pressure p h / (E t) = %g out of (0, 10)", pi);
    if (opts.max_newton_iterations < 1) opts.max_newton_iterations = 200;
    if (!(opts.grad_tol > 0)) opts.grad_tol = 1e-10;
    memset(&r, 0, sizeof r);
    r.pi = pi;
    r.pressure_kpa = pi * opts.young_mpa * opts.thickness_mm / h * 1e3;
    kstiff = opts.young_mpa * opts.thickness_mm / 6.0; /* N/mm */
    st = infl__homog_cell_init(ctx, &cell, mesh, h, 6.0 * pi);
    if (st) return st;
    cpu_init = infl__homog_cpu_seconds() - cpu0;
    cell.wall_tension_field = opts.wall_tension_field;
    cell.shift_modulo_translations = opts.stable_equilibrium != 0;
    nu3 = 3 * cell.nu;
    x = INFL__NEW(ctx, double, cell.nvars);
    if (!x) { st = infl__no_memory(ctx, "homogenize"); goto done; }
    st = infl__homog_cell_start_inflated(ctx, &cell, x, 0.5);
    if (st) goto done;
    memset(&so, 0, sizeof so);
    so.grad_tol = opts.grad_tol;
    so.max_iterations = opts.max_newton_iterations;
    r.planar = 1;
    for (attempt = 0; attempt < 3; attempt++) {
        double alphas[5], kb[5], kmin = INFINITY, kmax = -INFINITY, amin = 0.0;
        /* stage 1: planar equilibrium (kappa, alpha held) */
        so.fixed_macro[INFL__HOMOG_KAPPA] = 1;
        so.fixed_macro[INFL__HOMOG_ALPHA] = 1;
        so.top_bottom_symmetric = 1;
        x[nu3 + INFL__HOMOG_KAPPA] = 0.0;
        if (attempt == 0 && pi < INFL__HAPI_PI_CONTINUE) {
            /* small pressures: continuation from Pi = 0.05 (the flat start is far from the
               nearly inextensible equilibrium and the slack Hessian is nearly singular) */
            double pc = 0.05;
            while (pc > pi) {
                cell.pressure = 6.0 * pc;
                st = infl__homog_solve(ctx, &cell, x, &so, &si);
                r.newton_iterations += si.iterations;
                if (st) goto done;
                pc /= 3.0;
            }
            cell.pressure = 6.0 * pi;
        }
        st = infl__homog_solve(ctx, &cell, x, &so, &si);
        r.newton_iterations += si.iterations;
        if (st) goto done;
        if (!si.converged) {
            st = infl__error(ctx, INFL_ERR_NOT_CONVERGED,
                             "homogenize: Newton did not converge in %d iterations (|grad| %g)", so.max_iterations,
                             si.grad_norm);
            goto done;
        }
        if (!opts.compute_stiffness) break;
        infl__homog_center_height(&cell, x);
        if (opts.stable_equilibrium) {
            double lambda0 = 0.0;
            st = infl__homog_stabilize(ctx, &cell, x, &so, &lambda0, &r.escaped, &r.newton_iterations);
            if (st) goto done;
            if (attempt == 0) r.min_eigenvalue = lambda0;
        }
        if (getenv("INFL_HOMOG_DEBUG"))
            fprintf(stderr, "homog cpu before stiffness: %.3f s; factor %.3f s (%d)\n", infl__homog_cpu_seconds() - cpu0,
                    cell.prof.factor_s, (int)cell.prof.factorizations);
        /* bending at alpha_i = i pi / 5 (+ 0.1 pi per retry) -> q (eq. 8) */
        for (i = 0; i < 5; i++) alphas[i] = i * M_PI / 5.0;
        st = infl__homog_bending_samples(ctx, &cell, x, 5, alphas, kb);
        if (st) goto done;
        if (!infl__homog_fit_q(alphas, kb, r.q)) { st = infl__error(ctx, INFL_ERR_INTERNAL, "homogenize: q fit"); goto done; }
        for (i = 0; i < INFL__HAPI_NPROFILE; i++) {
            double a = M_PI * i / INFL__HAPI_NPROFILE, k = infl_homog_bending_stiffness(r.q, a);
            if (k < kmin) { kmin = k; amin = a; }
            if (k > kmax) kmax = k;
        }
        if (getenv("INFL_HOMOG_DEBUG")) fprintf(stderr, "homog: kb samples %g %g %g %g %g  kmin %g kmax %g s %g %g\n", kb[0], kb[1], kb[2], kb[3], kb[4], kmin, kmax, x[nu3], x[nu3 + 1]);
        if (kmin < -INFL__HAPI_BUCKLE_REL * fabs(kmax) && opts.allow_bending) {
            /* §6.3: a negative k_b reveals a buckling direction: restart along it */
            r.restarted = 1;
            x[nu3 + INFL__HOMOG_ALPHA] = amin;
            x[nu3 + INFL__HOMOG_KAPPA] = 0.5;
            so.fixed_macro[INFL__HOMOG_KAPPA] = 0;
            so.fixed_macro[INFL__HOMOG_ALPHA] = 0;
            so.top_bottom_symmetric = 0;
            st = infl__homog_solve(ctx, &cell, x, &so, &si);
            r.newton_iterations += si.iterations;
            if (st) goto done;
            if (fabs(x[nu3 + INFL__HOMOG_KAPPA]) > 1e-7 * h) {
                r.planar = 0;
                break;
            }
            continue; /* back to a planar equilibrium: solve and analyse again */
        }
        {
            double c[9];
            st = infl__homog_stretch_tensor(ctx, &cell, x, 1, c);
            if (st) goto done;
            for (i = 0; i < 9; i++) {
                int a = i / 3, b = i % 3;
                r.Cs[i] = kstiff * c[i] * (a == 2 ? 0.5 : 1.0) * (b == 2 ? 0.5 : 1.0);
            }
        }
        r.shifted = cell.last_stiffness_shift > 0;
        for (i = 0; i < 5; i++) r.q[i] *= kstiff * h * h;
        r.kb_min = kmin * kstiff * h * h;
        r.kb_max = kmax * kstiff * h * h;
        r.ks_min = INFINITY;
        r.ks_max = -INFINITY;
        for (i = 0; i < INFL__HAPI_NPROFILE; i++) {
            double k = infl_homog_stretching_stiffness(r.Cs, M_PI * i / INFL__HAPI_NPROFILE);
            if (k < r.ks_min) r.ks_min = k;
            if (k > r.ks_max) r.ks_max = k;
        }
        break;
    }
    if (attempt == 3) {
        st = infl__error(ctx, INFL_ERR_NOT_CONVERGED, "homogenize: negative bending stiffness persists after restarts");
        goto done;
    }
    r.s[0] = x[nu3 + INFL__HOMOG_S1];
    r.s[1] = x[nu3 + INFL__HOMOG_S2];
    r.s3 = x[nu3 + INFL__HOMOG_S3];
    r.kappa = x[nu3 + INFL__HOMOG_KAPPA] / h;
    r.alpha = x[nu3 + INFL__HOMOG_ALPHA];
    r.energy = kstiff * infl__homog_cell_energy(&cell, x, NULL, NULL);
    r.volume = infl__homog_cell_volume(&cell, x) * h * h * h;
    r.volume_per_area = r.volume / (cell.area0 * h * h);
    r.num_vertices = cell.nv;
    memcpy(r.cell_rect, mesh->rect, sizeof r.cell_rect);
    if (!r.planar) {
        for (i = 0; i < 9; i++) r.Cs[i] = NAN;
        for (i = 0; i < 5; i++) r.q[i] = NAN;
        r.kb_min = r.kb_max = r.ks_min = r.ks_max = NAN;
    }
    r.seconds = infl__seconds() - t0;
    if (getenv("INFL_HOMOG_DEBUG")) {
        const infl__homog_prof *pf = &cell.prof;
        fprintf(stderr,
                "homog cpu: total %.3f s (cell init %.3f); assemble %.3f s (%d), energy %.3f s (%d), factor %.3f s (%d, %d "
                "failed), solve %.3f s (%d rhs)\n",
                infl__homog_cpu_seconds() - cpu0, cpu_init, pf->assemble_s, (int)pf->assemblies, pf->energy_s,
                (int)pf->energies, pf->factor_s, (int)pf->factorizations, (int)pf->failed_factorizations, pf->solve_s,
                (int)pf->solves);
    }
    *result = r;
done:
    infl__free(ctx, x);
    infl__homog_cell_free(ctx, &cell);
    return st;
}
