/* L-BFGS-B benchmark on the problems of bench/lbfgsb_problems.h (MINPACK-2 torsion,
   journal bearing, minimal surface; extended Rosenbrock free and bounded; driver1;
   box least squares; a QP with ~60% active bounds).
     build/bench_lbfgsb                       the suite (n = 10 ... 1e6)
     build/bench_lbfgsb --quick               n <= 1e4 only
     build/bench_lbfgsb --case NAME --n N [--m M] [--warm] [--perturb K] [--trace]
   --warm solves the case three times in the process and reports the third solve (glibc
   then serves its workspace from memory the process touched before: no first-touch
   page faults; the second solve still grows the heap);
   --perturb K multiplies the start point by 1 - K 2^-52 (inwards for the grid problems;
   bench/lbfgsb_peer.py --noise does the same to SciPy's start); --trace prints f of
   every evaluation to stderr.
   One JSON line per case: f, evaluations, iterations, seconds, fn_seconds and the
   solver's own time per iteration (overhead_per_iter_s = (seconds - fn_seconds) /
   iterations, in CPU seconds of the calling thread). bench/lbfgsb_peer.py runs SciPy's Fortran L-BFGS-B on the same cases
   and prints both with the ratios. */
#include "inflatable.h"
#include "lbfgsb_problems.h"
#include <stdio.h>
#include <time.h>

/* CPU time of this thread: the machine is shared, so the overhead is measured in CPU
   seconds (wall seconds are printed as well). */
static double cpu_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
typedef struct timed { lbp_problem *p; double cpu; int trace, evals; } timed;
static double timed_eval(void *user, const double *x, double *g) {
    timed *t = (timed *)user;
    double t0 = cpu_now(), f = lbp_eval(t->p, x, g);
    t->cpu += cpu_now() - t0;
    if (t->trace) fprintf(stderr, "eval %d %.17g\n", t->evals, f);
    t->evals++;
    return f;
}
static int g_trace = 0, g_perturb = 0, g_warm = 0;

static int run_case(infl_ctx *ctx, const char *name, int n, int m) {
    lbp_problem p;
    infl_lbfgsb_opts o;
    infl_lbfgsb_result r;
    double *x, xerr = 0.0, cpu_total = 0.0, cpu_fn = 0.0;
    int i, k, active = 0;
    infl_status st;
    char fbuf[40], pbuf[40];
    if (lbp_setup(&p, name, n)) { fprintf(stderr, "unknown case %s\n", name); return 1; }
    x = (double *)malloc(sizeof(double) * (size_t)p.n);
    memcpy(x, p.x0, sizeof(double) * (size_t)p.n);
    if (g_perturb)
        for (i = 0; i < p.n; i++) x[i] *= 1.0 - g_perturb * 2.220446049250313e-16;
    infl_lbfgsb_defaults(&o);
    o.m = m;
    for (k = 0; g_warm && k < 2; k++) {   /* solves whose workspace the measured one reuses */
        timed tm0;
        memset(&tm0, 0, sizeof tm0);
        tm0.p = &p;
        (void)infl_lbfgsb(ctx, p.n, x, p.lower, p.upper, timed_eval, &tm0, &o, &r);
        memcpy(x, p.x0, sizeof(double) * (size_t)p.n);
        if (g_perturb)
            for (i = 0; i < p.n; i++) x[i] *= 1.0 - g_perturb * 2.220446049250313e-16;
    }
    {
        timed tm;
        double c0;
        tm.p = &p;
        tm.cpu = 0.0;
        tm.trace = g_trace;
        tm.evals = 0;
        c0 = cpu_now();
        st = infl_lbfgsb(ctx, p.n, x, p.lower, p.upper, timed_eval, &tm, &o, &r);
        cpu_total = cpu_now() - c0;
        cpu_fn = tm.cpu;
    }
    for (i = 0; i < p.n; i++) {
        active += x[i] == p.lower[i] || x[i] == p.upper[i];
        if (p.xstar) xerr = fmax(xerr, fabs(x[i] - p.xstar[i]));
    }
    snprintf(fbuf, sizeof fbuf, "%.17g", r.f);
    snprintf(pbuf, sizeof pbuf, "%.6g", r.proj_grad_norm);
    printf("{\"bench\": \"lbfgsb\", \"case\": \"%s\", \"n\": %d, \"m\": %d, \"status\": %d, \"f\": %s, "
           "\"proj_grad\": %s, \"evaluations\": %d, \"iterations\": %d, \"converged\": %d, \"stop_reason\": %d, "
           "\"restarts\": %d, \"skipped_updates\": %d, \"cauchy_segments\": %d, \"active_fraction\": %.4f, "
           "\"seconds\": %.6f, \"fn_seconds\": %.6f, \"cpu_seconds\": %.6f, \"fn_cpu_seconds\": %.6f, "
           "\"overhead_per_iter_s\": %.6g%s",
           name, p.n, m, (int)st, fbuf, pbuf, r.evaluations, r.iterations, r.converged, r.stop_reason,
           r.restarts, r.skipped_updates, r.cauchy_segments, (double)active / p.n, r.total_seconds,
           r.fn_seconds, cpu_total, cpu_fn, (cpu_total - cpu_fn) / (r.iterations > 0 ? r.iterations : 1),
           p.xstar ? ", \"max_error_to_known_solution\": " : "");
    if (p.xstar) printf("%.3g", xerr);
    printf("}\n");
    fflush(stdout);
    free(x);
    lbp_free(&p);
    return st != INFL_OK;
}

int main(int argc, char **argv) {
    static const char *const names[] = {"torsion", "bearing", "minsurf", "rosen_ext", "rosen_ext_bounded",
                                        "driver1", "boxls", "qp"};
    static const int sizes[] = {10, 100, 10000, 100000, 1000000};
    const char *one = NULL;
    int n = 0, m = 10, quick = 0, i, k, fails = 0;
    infl_ctx *ctx = NULL;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--case") && i + 1 < argc) one = argv[++i];
        else if (!strcmp(argv[i], "--n") && i + 1 < argc) n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--m") && i + 1 < argc) m = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--trace")) g_trace = 1;
        else if (!strcmp(argv[i], "--warm")) g_warm = 1;
        else if (!strcmp(argv[i], "--perturb") && i + 1 < argc) g_perturb = atoi(argv[++i]);
        else { fprintf(stderr, "usage: %s [--quick] [--case NAME --n N] [--m M] [--warm] [--perturb K] [--trace]\n", argv[0]); return 2; }
    }
    if (infl_ctx_create(&ctx, NULL)) return 1;
    if (one) {
        fails = run_case(ctx, one, n > 0 ? n : 1000, m);
    } else {
        for (k = 0; k < 5; k++)
            for (i = 0; i < 8; i++) {
                int nn = sizes[k];
                if (quick && nn > 10000) continue;
                if (nn > 100000 && i < 3) continue;   /* grid problems: up to 1e5 (iterations grow with the grid) */
                fails += run_case(ctx, names[i], nn, m);
            }
    }
    infl_ctx_destroy(ctx);
    return fails ? 1 : 0;
}
