/* cholesky_peer FILE.mtx [--case NAME] [--order default|amd|metis|nesdis] — the CHOLMOD peer of bench_cholesky
   (SuiteSparse from Debian, compiled by bench/cholesky_peer.sh; never part of
   the library). Supernodal LL^T, CHOLMOD's default ordering strategy; prints
   the same JSON fields: factor_s is the best of 3, solve_s of 10 (the first
   numeric factorization includes first-touch allocation on both sides). */
#include <suitesparse/cholmod.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>

static double peer_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
/* peak resident memory of the process, MB */
static double peer_rss_mb(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0;
}
/* process CPU time: stable when the machine is shared (one thread: = busy time) */
static double peer_now_cpu(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    cholmod_common cm;
    cholmod_sparse *A;
    cholmod_factor *L;
    cholmod_dense *b, *x = NULL, *r;
    FILE *f;
    const char *path = NULL, *case_name = NULL, *ordname, *order = "default";
    double t0, t_analyze, best_factor = INFINITY, best_solve = INFINITY, best_factor_cpu = INFINITY, best_solve_cpu = INFINITY, c0, one[2] = {1, 0}, mone[2] = {-1, 0};
    double res, nb, analyze_cpu, rss_read, rss_analyze, rss_factor;
    int i, rep;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--case") && i + 1 < argc) case_name = argv[++i];
        else if (!strcmp(argv[i], "--order") && i + 1 < argc) order = argv[++i];
        else path = argv[i];
    }
    if (!path) { fprintf(stderr, "usage: %s FILE.mtx [--case NAME]\n", argv[0]); return 2; }
    if (!case_name) { case_name = strrchr(path, '/'); case_name = case_name ? case_name + 1 : path; }
    f = fopen(path, "r");
    if (!f) { perror(path); return 1; }
    cholmod_start(&cm);
    cm.supernodal = CHOLMOD_SUPERNODAL;
    if (strcmp(order, "default")) { /* one method only: amd, metis or nesdis */
        cm.nmethods = 1;
        cm.method[0].ordering = !strcmp(order, "amd") ? CHOLMOD_AMD : !strcmp(order, "metis") ? CHOLMOD_METIS : CHOLMOD_NESDIS;
        cm.postorder = 1;
    }
    A = cholmod_read_sparse(f, &cm);
    fclose(f);
    if (!A) { fprintf(stderr, "cholmod_read_sparse failed\n"); return 1; }
    if (A->stype == 0) { /* general file: use its lower triangle as symmetric */
        cholmod_sparse *T = cholmod_copy(A, -1, 1, &cm);
        cholmod_free_sparse(&A, &cm);
        A = T;
    }
    rss_read = peer_rss_mb();
    t0 = peer_now();
    c0 = peer_now_cpu();
    L = cholmod_analyze(A, &cm);
    t_analyze = peer_now() - t0;
    analyze_cpu = peer_now_cpu() - c0;
    if (!L) { fprintf(stderr, "cholmod_analyze failed\n"); return 1; }
    rss_analyze = peer_rss_mb();
    for (rep = 0; rep < 3; rep++) {
        t0 = peer_now();
        c0 = peer_now_cpu();
        cholmod_factorize(A, L, &cm);
        t0 = peer_now() - t0;
        c0 = peer_now_cpu() - c0;
        if (c0 < best_factor_cpu) best_factor_cpu = c0;
        if (cm.status != CHOLMOD_OK) { fprintf(stderr, "cholmod_factorize status %d\n", cm.status); return 1; }
        if (t0 < best_factor) best_factor = t0;
    }
    rss_factor = peer_rss_mb();
    b = cholmod_ones(A->nrow, 1, A->xtype, &cm);
    for (rep = 0; rep < 10; rep++) {
        if (x) cholmod_free_dense(&x, &cm);
        t0 = peer_now();
        c0 = peer_now_cpu();
        x = cholmod_solve(CHOLMOD_A, L, b, &cm);
        t0 = peer_now() - t0;
        c0 = peer_now_cpu() - c0;
        if (c0 < best_solve_cpu) best_solve_cpu = c0;
        if (t0 < best_solve) best_solve = t0;
    }
    r = cholmod_copy_dense(b, &cm);
    cholmod_sdmult(A, 0, mone, one, x, r, &cm);
    res = cholmod_norm_dense(r, 2, &cm);
    nb = cholmod_norm_dense(b, 2, &cm);
    switch (cm.method[cm.selected].ordering) {
    case CHOLMOD_AMD: ordname = "amd"; break;
    case CHOLMOD_METIS: ordname = "metis"; break;
    case CHOLMOD_NESDIS: ordname = "nesdis"; break;
    case CHOLMOD_NATURAL: ordname = "natural"; break;
    default: ordname = "other"; break;
    }
    printf("{\"bench\":\"cholesky\",\"case\":\"%s\",\"solver\":\"cholmod\",\"threads\":1,\"n\":%d,\"nnz_a\":%ld,"
           "\"nnz_l\":%.0f,\"nnz_l_stored\":%ld,\"supernodes\":%ld,\"flops\":%.6e,\"ordering\":\"%s\","
           "\"analyze_s\":%.6f,\"factor_s\":%.6f,\"solve_s\":%.6f,\"analyze_cpu_s\":%.6f,\"factor_cpu_s\":%.6f,\"solve_cpu_s\":%.6f,\"residual\":%.3e,\"max_rss_mb\":%.1f,"
           "\"rss_read_mb\":%.1f,\"rss_analyze_mb\":%.1f,\"rss_factor_mb\":%.1f}\n",
           case_name, (int)A->nrow, (long)cholmod_nnz(A, &cm), cm.lnz, (long)L->xsize, (long)L->nsuper, cm.fl, ordname,
           t_analyze, best_factor, best_solve, analyze_cpu, best_factor_cpu, best_solve_cpu, res / nb, peer_rss_mb(),
           rss_read, rss_analyze, rss_factor);
    cholmod_free_dense(&r, &cm);
    cholmod_free_dense(&x, &cm);
    cholmod_free_dense(&b, &cm);
    cholmod_free_factor(&L, &cm);
    cholmod_free_sparse(&A, &cm);
    cholmod_finish(&cm);
    return 0;
}
