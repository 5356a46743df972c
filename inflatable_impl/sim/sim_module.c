/* sim — every file of the module (one translation unit per module). */
#include "sim.h"
#include "membrane_energy.c" /* tension-field neo-Hookean density and triangle element */
#include "volume.c"          /* signed tetrahedron volume, gradient, Hessian */
#include "sheet_model.c"     /* top/bottom variable map, fused vertices, walls */
#include "sheet_assembly.c"  /* gathering element gradients and Hessian blocks */
#include "sheet_energy.c"    /* assembled potential, gradient, fixed-pattern Hessian */
#include "newton_cg.c"       /* Newton direction by CG preconditioned with a shifted / earlier factor */
#include "equilibrium.c"
#include "local_solve.c"     /* Newton on a patch carrying the residual (the seam tail) */
#include "sim_api.c"         /* public API, result, inflated OBJ */
#include "sim_transfer.c"     /* coarse-to-fine transfer of an inflated state */
