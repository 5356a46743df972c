/* bench_cholesky FILE.mtx [--threads N] [--order auto|amd|nd|natural] [--case NAME]
   Reads a symmetric positive definite Matrix Market matrix (symmetric lower or
   general), analyses and factors it (one thread unless --threads), solves with
   b = ones and prints one JSON line: n, nnz_a, nnz_l, supernodes, order_s,
   symbolic_s, factor_s (best of 3 numeric factorizations), solve_s (best of 10),
   residual = ||Ax - b|| / ||b||, plus nnz_l_stored, flops, the ordering used and
   the process CPU times of analysis, factor and solve (best of 3 / 10; stable on a
   shared machine), the kernels the library was built with, the peak RSS after reading,
   analysis and factorization, and the size of the update stacks.
   Exit status 1 on a reported error (message on stderr), 2 on bad usage. */
#include "../inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>

/* the library's dense kernels: make BLAS=openblas compiles everything with INFL_USE_BLAS */
#if defined(INFL_USE_BLAS) && INFL_USE_BLAS
#define INFL__BENCH_KERNELS "openblas"
#else
#define INFL__BENCH_KERNELS "bundled"
#endif

static double bench_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
/* peak resident memory of the process, MB */
static double bench_rss_mb(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0;
}
/* process CPU time: stable when the machine is shared (one thread: = busy time) */
static double bench_now_cpu(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    const char *path = NULL, *case_name = NULL, *order_name = "auto";
    int threads = 1, i, rep;
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_sparse a;
    infl_cholesky *chol = NULL;
    infl_cholesky_opts opts;
    infl_cholesky_stats st;
    infl_status s;
    double best_factor = INFINITY, best_solve = INFINITY, best_factor_cpu = INFINITY, best_solve_cpu = INFINITY, c0, t0, res = 0.0, nb = 0.0;
    double *b, *x, *ax, rss_read = 0.0, rss_analyze = 0.0, rss_factor = 0.0, analyze_cpu = 0.0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--threads") && i + 1 < argc) threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--order") && i + 1 < argc) order_name = argv[++i];
        else if (!strcmp(argv[i], "--case") && i + 1 < argc) case_name = argv[++i];
        else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: %s FILE.mtx [--threads N] [--order auto|amd|nd|natural] [--case NAME]\n", argv[0]);
            return 2;
        } else path = argv[i];
    }
    if (!path || threads < 1) {
        fprintf(stderr, "usage: %s FILE.mtx [--threads N] [--order auto|amd|nd|natural] [--case NAME]\n", argv[0]);
        return 2;
    }
    if (!case_name) {
        case_name = strrchr(path, '/');
        case_name = case_name ? case_name + 1 : path;
    }
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = threads;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    s = infl_sparse_read_mtx(ctx, path, &a);
    if (s != INFL_OK) {
        fprintf(stderr, "%s\n", infl_ctx_message(ctx));
        return 1;
    }
    rss_read = bench_rss_mb();
    infl_cholesky_defaults(&opts);
    if (!strcmp(order_name, "amd")) opts.ordering = INFL_ORDER_AMD;
    else if (!strcmp(order_name, "nd")) opts.ordering = INFL_ORDER_NESTED_DISSECTION;
    else if (!strcmp(order_name, "natural")) opts.ordering = INFL_ORDER_NATURAL;
    else if (strcmp(order_name, "auto")) {
        fprintf(stderr, "unknown ordering '%s'\n", order_name);
        return 2;
    }
    opts.num_threads = threads;
    c0 = bench_now_cpu();
    s = infl_cholesky_analyze(ctx, &a, &opts, &chol);
    analyze_cpu = bench_now_cpu() - c0;
    if (s != INFL_OK) {
        fprintf(stderr, "%s\n", infl_ctx_message(ctx));
        return 1;
    }
    rss_analyze = bench_rss_mb();
    for (rep = 0; rep < 3; rep++) {
        t0 = bench_now();
        c0 = bench_now_cpu();
        s = infl_cholesky_factor(ctx, chol, &a, 0.0);
        if (s != INFL_OK) {
            fprintf(stderr, "%s\n", infl_ctx_message(ctx));
            return 1;
        }
        t0 = bench_now() - t0;
        c0 = bench_now_cpu() - c0;
        if (t0 < best_factor) best_factor = t0;
        if (c0 < best_factor_cpu) best_factor_cpu = c0;
    }
    rss_factor = bench_rss_mb();
    b = (double *)malloc(sizeof(double) * (size_t)a.num_rows);
    x = (double *)malloc(sizeof(double) * (size_t)a.num_rows);
    ax = (double *)malloc(sizeof(double) * (size_t)a.num_rows);
    if (!b || !x || !ax) return 1;
    for (i = 0; i < a.num_rows; i++) b[i] = 1.0;
    for (rep = 0; rep < 10; rep++) {
        t0 = bench_now();
        c0 = bench_now_cpu();
        s = infl_cholesky_solve(ctx, chol, 1, b, x);
        t0 = bench_now() - t0;
        c0 = bench_now_cpu() - c0;
        if (c0 < best_solve_cpu) best_solve_cpu = c0;
        if (s != INFL_OK) {
            fprintf(stderr, "%s\n", infl_ctx_message(ctx));
            return 1;
        }
        if (t0 < best_solve) best_solve = t0;
    }
    infl_sparse_matvec(&a, x, ax);
    for (i = 0; i < a.num_rows; i++) {
        res += (ax[i] - b[i]) * (ax[i] - b[i]);
        nb += b[i] * b[i];
    }
    infl_cholesky_get_stats(chol, &st);
    printf("{\"bench\":\"cholesky\",\"case\":\"%s\",\"solver\":\"inflatable\",\"kernels\":\"%s\",\"threads\":%d,\"n\":%d,\"nnz_a\":%lld,"
           "\"nnz_l\":%lld,\"nnz_l_stored\":%lld,\"supernodes\":%d,\"flops\":%.6e,\"ordering\":\"%s\","
           "\"order_s\":%.6f,\"symbolic_s\":%.6f,\"factor_s\":%.6f,\"solve_s\":%.6f,\"analyze_cpu_s\":%.6f,\"factor_cpu_s\":%.6f,\"solve_cpu_s\":%.6f,\"residual\":%.3e,\"max_rss_mb\":%.1f,"
           "\"rss_read_mb\":%.1f,\"rss_analyze_mb\":%.1f,\"rss_factor_mb\":%.1f,\"update_stack_mb\":%.1f}\n",
           case_name, INFL__BENCH_KERNELS, threads, (int)st.n, (long long)st.nnz_a, (long long)st.nnz_l, (long long)st.nnz_l_stored,
           (int)st.supernodes, st.flops,
           st.ordering_used == INFL_ORDER_AMD ? "amd" : st.ordering_used == INFL_ORDER_NESTED_DISSECTION ? "nd"
           : st.ordering_used == INFL_ORDER_NATURAL ? "natural" : "given",
           st.order_seconds, st.symbolic_seconds, best_factor, best_solve, analyze_cpu, best_factor_cpu, best_solve_cpu, sqrt(res / nb), bench_rss_mb(),
           rss_read, rss_analyze, rss_factor, (double)st.update_stack_entries * 8.0 / 1048576.0);
    free(b);
    free(x);
    free(ax);
    infl_cholesky_free(ctx, chol);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
    return 0;
}
