/* db — the smooth material model of a family: splines s(p), C^s(p), q(p) fitted to
   the usable samples (paper §7), the usable parameter box, and the hull of the
   reciprocal stretches (1/s1, 1/s2) for the local-global flattening (§8.1.1). */
#include "db.h"
#include <math.h>
#include <string.h>

struct infl_material_model {
    infl__db_spline spline;
    int32_t num_params;
    double lower[INFL_DB_MAX_PARAMS], upper[INFL_DB_MAX_PARAMS];
    int32_t hull_count;
    double *hull_xy;
};

static int infl__db_usable(const infl_db_sample *s) {
    return !(s->flags & (INFL_DB_FAILED | INFL_DB_MISSING)) && (s->flags & INFL_DB_PLANAR);
}

static int64_t infl__db_node(const infl_database *db, const int32_t *i) {
    int64_t node = 0, mul = 1;
    int k;
    for (k = 0; k < db->num_params; k++) {
        node += (int64_t)i[k] * mul;
        mul *= db->counts[k];
    }
    return node;
}

/* Count unusable samples in the box [lo, hi] restricted to index `fixed` on axis
   `axis` (axis < 0: the whole box). */
static int64_t infl__db_bad_in(const infl_database *db, const int32_t *lo, const int32_t *hi, int axis, int32_t fixed) {
    int32_t i[3] = {0, 0, 0}, a[3], b[3];
    int64_t bad = 0;
    int k, d = db->num_params;
    for (k = 0; k < 3; k++) {
        a[k] = k < d ? lo[k] : 0;
        b[k] = k < d ? hi[k] : 0;
    }
    if (axis >= 0) a[axis] = b[axis] = fixed;
    for (i[2] = a[2]; i[2] <= b[2]; i[2]++)
        for (i[1] = a[1]; i[1] <= b[1]; i[1]++)
            for (i[0] = a[0]; i[0] <= b[0]; i[0]++)
                if (!infl__db_usable(&db->samples[infl__db_node(db, i)])) bad++;
    return bad;
}

/* Shrink the box greedily: drop the face with the largest share of unusable
   samples until none is left. 1D: this keeps a longest run only if the bad samples
   lie at the ends; so for 1D we search the longest run directly. */
static int infl__db_usable_box(const infl_database *db, int32_t *lo, int32_t *hi) {
    int k, d = db->num_params;
    for (k = 0; k < d; k++) {
        lo[k] = 0;
        hi[k] = db->counts[k] - 1;
    }
    if (d == 1) {
        int32_t best_a = 0, best_len = 0, a = 0, i;
        for (i = 0; i <= db->counts[0]; i++) {
            int ok = i < db->counts[0] && infl__db_usable(&db->samples[i]);
            if (!ok) {
                if (i - a > best_len) { best_len = i - a; best_a = a; }
                a = i + 1;
            }
        }
        if (best_len == 0) return 0;
        lo[0] = best_a;
        hi[0] = best_a + best_len - 1;
        return 1;
    }
    while (infl__db_bad_in(db, lo, hi, -1, 0) > 0) {
        int best_axis = -1, best_side = 0;
        double best_share = -1;
        for (k = 0; k < d; k++) {
            int side;
            int64_t face = 1;
            int j;
            if (lo[k] == hi[k]) continue;
            for (j = 0; j < d; j++)
                if (j != k) face *= hi[j] - lo[j] + 1;
            for (side = 0; side < 2; side++) {
                double share = (double)infl__db_bad_in(db, lo, hi, k, side ? hi[k] : lo[k]) / (double)face;
                if (share > best_share) { best_share = share; best_axis = k; best_side = side; }
            }
        }
        if (best_axis < 0) return 0; /* a single sample left and it is bad */
        if (best_side) hi[best_axis]--;
        else lo[best_axis]++;
    }
    return 1;
}

infl_status infl_material_model_create(infl_ctx *ctx, const infl_database *db, infl_material_model **out) {
    infl_material_model *m;
    int32_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, counts[3], i[3], k;
    int64_t nodes = 1, n;
    double *values, *points;
    infl_status st;
    int d;
    if (!ctx || !db || !out) return INFL_ERR_INVALID_ARGUMENT;
    *out = NULL;
    d = db->num_params;
    if (d < 1 || d > INFL_DB_MAX_PARAMS || !db->samples)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "material model: empty database");
    if (!infl__db_usable_box(db, lo, hi))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                           "material model: database '%s' has no usable (planar, solved) sample", db->family);
    for (k = 0; k < d; k++) {
        counts[k] = hi[k] - lo[k] + 1;
        nodes *= counts[k];
    }
    m = INFL__NEW(ctx, infl_material_model, 1);
    values = INFL__NEW(ctx, double, (size_t)nodes * INFL_DB_NUM_COEFFS);
    points = INFL__NEW(ctx, double, (size_t)nodes * 4);
    if (!m || !values || !points) {
        infl__free(ctx, m);
        infl__free(ctx, values);
        infl__free(ctx, points);
        return infl__no_memory(ctx, "material model");
    }
    m->num_params = d;
    for (k = 0; k < d; k++) {
        m->lower[k] = infl_database_param_value(db, k, lo[k]);
        m->upper[k] = infl_database_param_value(db, k, hi[k]);
    }
    for (n = 0; n < nodes; n++) {
        int64_t r = n;
        const infl_db_sample *s;
        double *v = values + n * INFL_DB_NUM_COEFFS;
        memset(i, 0, sizeof i);
        for (k = 0; k < d; k++) {
            i[k] = lo[k] + (int32_t)(r % counts[k]);
            r /= counts[k];
        }
        s = &db->samples[infl__db_node(db, i)];
        v[0] = s->s[0]; v[1] = s->s[1];
        v[2] = s->cs[0]; v[3] = s->cs[1]; v[4] = s->cs[2]; v[5] = s->cs[3];
        v[6] = s->q[0]; v[7] = s->q[1]; v[8] = s->q[2];
        /* the cell turned by 90 degrees swaps the stretches */
        points[4 * n + 0] = 1.0 / s->s[0];
        points[4 * n + 1] = 1.0 / s->s[1];
        points[4 * n + 2] = 1.0 / s->s[1];
        points[4 * n + 3] = 1.0 / s->s[0];
    }
    st = infl__db_spline_fit(ctx, d, counts, m->lower, m->upper, INFL_DB_NUM_COEFFS, values, &m->spline);
    if (st == INFL_OK) {
        m->hull_xy = INFL__NEW(ctx, double, (size_t)nodes * 4);
        if (!m->hull_xy) st = infl__no_memory(ctx, "material model hull");
        else {
            m->hull_count = infl_convex_hull_2d(ctx, points, (int32_t)(2 * nodes), m->hull_xy);
            if (m->hull_count < 0) st = infl__no_memory(ctx, "material model hull");
        }
    }
    infl__free(ctx, values);
    infl__free(ctx, points);
    if (st != INFL_OK) {
        infl_material_model_free(ctx, m);
        return st;
    }
    *out = m;
    return INFL_OK;
}

void infl_material_model_free(infl_ctx *ctx, infl_material_model *m) {
    if (!ctx || !m) return;
    infl__db_spline_free(ctx, &m->spline);
    infl__free(ctx, m->hull_xy);
    infl__free(ctx, m);
}

int infl_material_model_num_params(const infl_material_model *m) { return m ? m->num_params : 0; }

void infl_material_model_bounds(const infl_material_model *m, double *lower, double *upper) {
    int k;
    for (k = 0; k < m->num_params; k++) {
        if (lower) lower[k] = m->lower[k];
        if (upper) upper[k] = m->upper[k];
    }
}

void infl_material_model_eval(const infl_material_model *m, const double *p, double *values, double *grad,
                              double *hess) {
    infl__db_spline_eval(&m->spline, p, values, grad, hess);
}

int32_t infl_material_model_hull(const infl_material_model *m, const double **xy) {
    if (xy) *xy = m->hull_xy;
    return m->hull_count;
}
