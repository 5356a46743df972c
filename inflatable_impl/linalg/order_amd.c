/* linalg — approximate minimum degree ordering (placeholder: natural). */
#include "sparse.h"
infl_status infl__order_amd(infl_ctx *ctx, const infl__graph *g, int32_t *perm) {
    int32_t k;
    (void)ctx;
    for (k = 0; k < g->n; k++) perm[k] = k;
    return INFL_OK;
}
