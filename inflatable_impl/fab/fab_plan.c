/* fab — infl_toolpath_plan: check options, prepare the welds, place them on the bed,
   order them, and collect the statistics (DESIGN §5). */
#include "fab.h"
#include <math.h>
#include <string.h>

void infl_toolpath_defaults(infl_toolpath_opts *o) {
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->feed_mm_min = 2000.0;
    o->rapid_mm_min = 6000.0;
    o->power_w = 18.0;
    o->max_power_w = 18.0;
    o->s_max = 0.0;
    o->bed_width_mm = 1560.0;
    o->bed_height_mm = 2487.0;
    o->margin_mm = 10.0;
    o->weld_width_mm = 2.3;
    o->min_curve_length_mm = -1.0;
    o->merge_distance_mm = -1.0;
    o->teardrops = 1;
    o->teardrop_size_mm = -1.0;
    o->inlet_gap_mm = 0.0;
    o->inlet_position = 0.0;
    o->rotate = 1;
    o->rotation_steps = 720;
    o->optimize_order = 1;
    o->dialect = INFL_GCODE_GRBL;
    o->air_assist = 0;
    o->decimals = 3;
    o->max_segment_mm = 0.01;
}

static infl_status infl__fab_check_opts(infl_ctx *ctx, const infl_toolpath_opts *o) {
#define INFL__FAB_POS(field, lo, hi)                                                                                      \
    if (!(o->field >= (lo) && o->field <= (hi)))                                                                          \
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath option " #field " = %g outside %g .. %g", (double)o->field, \
                           (double)(lo), (double)(hi));
    INFL__FAB_POS(feed_mm_min, 1e-3, 1e6)
    INFL__FAB_POS(rapid_mm_min, 1e-3, 1e6)
    INFL__FAB_POS(power_w, 0.0, 1e6)
    INFL__FAB_POS(max_power_w, 1e-9, 1e6)
    INFL__FAB_POS(s_max, -1e9, 1e9)
    INFL__FAB_POS(bed_width_mm, 1e-3, 1e6)
    INFL__FAB_POS(bed_height_mm, 1e-3, 1e6)
    INFL__FAB_POS(margin_mm, 0.0, 1e6)
    INFL__FAB_POS(weld_width_mm, 1e-3, 1e3)
    INFL__FAB_POS(min_curve_length_mm, -1e9, 1e6)
    INFL__FAB_POS(merge_distance_mm, -1e9, 1e3)
    INFL__FAB_POS(teardrop_size_mm, -1e9, 1e3)
    INFL__FAB_POS(inlet_gap_mm, 0.0, 1e6)
    INFL__FAB_POS(inlet_position, -1e9, 1e9)
    INFL__FAB_POS(rotation_steps, 0, 100000)
    INFL__FAB_POS(dialect, 0, 2)
    INFL__FAB_POS(decimals, 0, 6)
    INFL__FAB_POS(max_segment_mm, 0.0, 10.0)
    INFL__FAB_POS(mirror_y, 0, 1)
#undef INFL__FAB_POS
    if (o->power_w > o->max_power_w)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: power %g W exceeds the laser's maximum %g W", o->power_w,
                           o->max_power_w);
    if (2.0 * o->margin_mm >= o->bed_width_mm || 2.0 * o->margin_mm >= o->bed_height_mm)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: margin %g mm leaves no room on the %g x %g mm bed",
                           o->margin_mm, o->bed_width_mm, o->bed_height_mm);
    return INFL_OK;
}

void infl_toolpath_free(infl_ctx *ctx, infl_toolpath *tp) {
    int32_t k;
    if (!tp) return;
    for (k = 0; k < tp->num_paths; k++) infl__free(ctx, tp->paths[k].points);
    infl__free(ctx, tp->paths);
    infl__free(ctx, tp->pruned_locations);
    infl__free(ctx, tp->merged_locations);
    memset(tp, 0, sizeof *tp);
}

infl_status infl_toolpath_plan(infl_ctx *ctx, const infl_curve_set *curves, const infl_toolpath_opts *opts,
                               infl_toolpath *out) {
    infl_toolpath_opts o;
    infl__fab_paths ps;
    infl__fab_points pruned, merged;
    infl__fab_tour tour;
    infl_toolpath tp;
    double home[2] = {0.0, 0.0}, min_len, merge_d, drop;
    int32_t k, j, inlets = 0, teardrops = 0;
    infl_status st;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath: output is NULL");
    memset(out, 0, sizeof *out);
    if (opts) o = *opts;
    else infl_toolpath_defaults(&o);
    if ((st = infl__fab_check_opts(ctx, &o)) != INFL_OK) return st;
    min_len = o.min_curve_length_mm < 0.0 ? 3.0 * o.weld_width_mm : o.min_curve_length_mm;
    merge_d = o.merge_distance_mm < 0.0 ? o.weld_width_mm : o.merge_distance_mm;
    drop = o.teardrop_size_mm < 0.0 ? o.weld_width_mm : o.teardrop_size_mm;
    memset(&pruned, 0, sizeof pruned);
    memset(&merged, 0, sizeof merged);
    memset(&tour, 0, sizeof tour);
    memset(&tp, 0, sizeof tp);
    if ((st = infl__fab_load(ctx, curves, &o, &ps)) != INFL_OK) return st;
    {
        /* a sheet wider than the bed's diagonal cannot fit at any angle: say so before
           the work that scales with its size (merging samples every weld width/2) */
        double box[4] = {1e300, 1e300, -1e300, -1e300}, diag;
        for (k = 0; k < ps.n; k++)
            for (j = 0; j < ps.p[k].n; j++) {
                const double *q = ps.p[k].xy + 2 * j;
                if (q[0] < box[0]) box[0] = q[0];
                if (q[1] < box[1]) box[1] = q[1];
                if (q[0] > box[2]) box[2] = q[0];
                if (q[1] > box[3]) box[3] = q[1];
            }
        diag = infl__fab_hypot(o.bed_width_mm - 2.0 * o.margin_mm, o.bed_height_mm - 2.0 * o.margin_mm);
        if (ps.n > 0 && (box[2] - box[0] > diag || box[3] - box[1] > diag)) {
            st = infl__fab_place(ctx, &ps, &o, &tp.rotation_deg, tp.offset_mm);
            if (st == INFL_OK) st = infl__error(ctx, INFL_ERR_INTERNAL, "toolpath: placement accepted an oversized sheet");
            goto fail;
        }
    }
    if ((st = infl__progress(ctx, "toolpath", 0.0)) != INFL_OK) goto fail;
    if ((st = infl__fab_inlet_gap(ctx, &ps, &o, &inlets)) != INFL_OK) goto fail;
    if ((st = infl__fab_prune(ctx, &ps, min_len, &pruned)) != INFL_OK) goto fail;
    if ((st = infl__fab_merge(ctx, &ps, merge_d, &merged)) != INFL_OK) goto fail;
    if ((st = infl__fab_prune(ctx, &ps, min_len, &pruned)) != INFL_OK) goto fail; /* pieces left by merging */
    if (o.teardrops && (st = infl__fab_teardrops(ctx, &ps, drop, o.weld_width_mm, &teardrops)) != INFL_OK) goto fail;
    if ((st = infl__fab_place(ctx, &ps, &o, &tp.rotation_deg, tp.offset_mm)) != INFL_OK) goto fail;
    if ((st = infl__fab_order(ctx, &ps, home, o.optimize_order, &tour)) != INFL_OK) goto fail;

    tp.paths = INFL__NEW(ctx, infl_weld_path, (size_t)ps.n + 1);
    if (!tp.paths) {
        st = infl__no_memory(ctx, "toolpath");
        goto fail;
    }
    tp.bounds_mm[0] = tp.bounds_mm[1] = 1e300;
    tp.bounds_mm[2] = tp.bounds_mm[3] = -1e300;
    for (k = 0; k < ps.n; k++) {
        const infl__fab_path *p = &ps.p[tour.order[k]];
        infl_weld_path *w = &tp.paths[k];
        int32_t n = p->closed ? p->n + 1 : p->n;
        w->points = INFL__NEW(ctx, double, 2 * (size_t)n);
        if (!w->points) {
            st = infl__no_memory(ctx, "toolpath points");
            tp.num_paths = k;
            goto fail;
        }
        tp.num_paths = k + 1;
        w->kind = p->kind;
        w->source = p->source;
        w->closed = p->closed;
        w->num_points = n;
        for (j = 0; j < n; j++) {
            int32_t v = p->closed ? (tour.start[k] + j) % p->n : (tour.reversed[k] ? p->n - 1 - j : j);
            double *q = w->points + 2 * j;
            q[0] = p->xy[2 * v];
            q[1] = p->xy[2 * v + 1];
            if (q[0] < tp.bounds_mm[0]) tp.bounds_mm[0] = q[0];
            if (q[1] < tp.bounds_mm[1]) tp.bounds_mm[1] = q[1];
            if (q[0] > tp.bounds_mm[2]) tp.bounds_mm[2] = q[0];
            if (q[1] > tp.bounds_mm[3]) tp.bounds_mm[3] = q[1];
        }
        tp.weld_length_mm += infl__fab_length(w->points, n, 0);
    }
    if (ps.n == 0) tp.bounds_mm[0] = tp.bounds_mm[1] = tp.bounds_mm[2] = tp.bounds_mm[3] = 0.0;
    tp.travel_length_mm = tour.travel;
    tp.nearest_neighbour_travel_mm = o.optimize_order ? tour.nn_travel : tour.travel;
    tp.estimated_seconds = 60.0 * (tp.weld_length_mm / o.feed_mm_min + tp.travel_length_mm / o.rapid_mm_min);
    tp.num_pruned = pruned.n;
    tp.num_merged = merged.n;
    tp.num_teardrops = teardrops;
    tp.num_inlet_gaps = inlets;
    tp.pruned_locations = pruned.xy;
    tp.merged_locations = merged.xy;
    pruned.xy = merged.xy = NULL;
    tp.opts = o;
    infl__fab_paths_free(ctx, &ps);
    infl__fab_tour_free(ctx, &tour);
    if ((st = infl__progress(ctx, "toolpath", 1.0)) != INFL_OK) {
        infl_toolpath_free(ctx, &tp);
        return st;
    }
    *out = tp;
    return INFL_OK;
fail:
    infl_toolpath_free(ctx, &tp);
    infl__fab_paths_free(ctx, &ps);
    infl__fab_tour_free(ctx, &tour);
    infl__free(ctx, pruned.xy);
    infl__free(ctx, merged.xy);
    return st;
}

infl_status infl_toolpath_curves(infl_ctx *ctx, const infl_toolpath *tp, infl_curve_set *out) {
    int32_t k;
    if (!out) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath curves: output is NULL");
    memset(out, 0, sizeof *out);
    if (!tp) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "toolpath curves: toolpath is NULL");
    out->curves = INFL__NEW(ctx, infl_curve, (size_t)tp->num_paths + 1);
    if (!out->curves) return infl__no_memory(ctx, "curves");
    for (k = 0; k < tp->num_paths; k++) {
        const infl_weld_path *w = &tp->paths[k];
        infl_curve *c = &out->curves[k];
        int32_t n = w->closed && w->num_points > 1 ? w->num_points - 1 : w->num_points;
        c->points = INFL__NEW(ctx, double, 2 * (size_t)(n > 0 ? n : 1));
        if (!c->points) {
            int32_t j;
            for (j = 0; j < k; j++) infl__free(ctx, out->curves[j].points);
            infl__free(ctx, out->curves);
            memset(out, 0, sizeof *out);
            return infl__no_memory(ctx, "curves");
        }
        memcpy(c->points, w->points, sizeof(double) * 2 * (size_t)n);
        c->kind = w->kind;
        c->closed = w->closed;
        c->num_points = n;
    }
    out->num_curves = tp->num_paths;
    return INFL_OK;
}
