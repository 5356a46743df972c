/* sim — signed tetrahedron volume against the origin, V = det(x0, x1, x2) / 6
   (homogenization-reference §2): summed over the top sheet (+) and the bottom
   sheet (-) of every air triangle it is the enclosed volume of the closed
   surface. Exact gradient and Hessian (no closed-surface assumption). */
#include "sim.h"

double infl__sim_tet_volume(const double x[9], double grad[9], double *hess) {
    const double *a = x, *b = x + 3, *c = x + 6;
    double bc[3] = { b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0] };
    double vol = (a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]) / 6.0;
    if (grad) {
        double ca[3] = { c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2], c[0] * a[1] - c[1] * a[0] };
        double ab[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
        for (int i = 0; i < 3; i++) {
            grad[i] = bc[i] / 6.0;
            grad[3 + i] = ca[i] / 6.0;
            grad[6 + i] = ab[i] / 6.0;
        }
    }
    if (hess) {
        for (int i = 0; i < 81; i++) hess[i] = 0;
        /* d^2 V / dx_p dx_q = -[x_r]_x / 6 for (p, q, r) cyclic; transpose for anticyclic */
        for (int p = 0; p < 3; p++) {
            int q = (p + 1) % 3, r = (p + 2) % 3;
            const double *xr = x + 3 * r;
            double m[9] = { 0, -xr[2], xr[1], xr[2], 0, -xr[0], -xr[1], xr[0], 0 }; /* [x_r]_x */
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    hess[(3 * p + i) * 9 + 3 * q + j] = -m[3 * i + j] / 6.0;
                    hess[(3 * q + j) * 9 + 3 * p + i] = -m[3 * i + j] / 6.0;
                }
        }
    }
    return vol;
}
