/* bench_database: sampling a family's material database (issue 8 targets: the whole
   cosine database in <= 2 min on 2 cores; elliptic holes <= 30 min). Reports wall
   and CPU time (getrusage of the process: all threads), per-sample time, the
   failure / non-planar / restarted counts and the usable parameter box after masking.
   With --file it reads database files (shards are merged) instead of sampling, for
   runs made with `inflatable database` (CPU time then comes from the shell's `time`).
   One JSON object per line.
   Usage: bench_database [--family cosine] [--grid 50] [-j 2]
          bench_database --file A.db [--file B.db ...] */
#include "../inflatable.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double bench_db_cpu_seconds(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

static double bench_db_wall_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* counts, solver statistics, usable box; wall/cpu < 0: not measured here */
static void bench_db_report(infl_ctx *ctx, const infl_database *db, int threads, double wall, double cpu) {
    int64_t k, present = 0, failed = 0, nonplanar = 0, restarted = 0, iters = 0, max_iters = 0;
    double solver = 0, max_solver = 0, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    infl_material_model *model = NULL;
    int j, have_model;
    for (k = 0; k < db->num_samples; k++) {
        const infl_db_sample *s = &db->samples[k];
        if (s->flags & INFL_DB_MISSING) continue;
        present++;
        solver += s->seconds;
        if (s->seconds > max_solver) max_solver = s->seconds;
        iters += s->newton_iterations;
        if (s->newton_iterations > max_iters) max_iters = s->newton_iterations;
        if (s->flags & INFL_DB_FAILED) failed++;
        else if (!(s->flags & INFL_DB_PLANAR)) nonplanar++;
        if (s->flags & INFL_DB_RESTARTED) restarted++;
    }
    have_model = infl_material_model_create(ctx, db, &model) == INFL_OK;
    if (have_model) infl_material_model_bounds(model, lo, hi);
    printf("{\"bench\":\"database\",\"case\":\"%s\",\"n\":%lld,\"grid\":[", db->family, (long long)present);
    for (j = 0; j < db->num_params; j++) printf("%s%d", j ? "," : "", (int)db->counts[j]);
    printf("],\"threads\":%d", threads);
    if (wall >= 0) printf(",\"wall_s\":%.2f,\"cpu_s\":%.2f,\"cpu_per_sample_s\":%.3f", wall, cpu, present ? cpu / (double)present : 0.0);
    printf(",\"solver_wall_per_sample_s\":%.3f,\"solver_wall_max_s\":%.2f,\"newton_mean\":%.1f,\"newton_max\":%lld,"
           "\"failed\":%lld,\"non_planar\":%lld,\"restarted\":%lld,\"missing\":%lld",
           present ? solver / (double)present : 0.0, max_solver, present ? (double)iters / (double)present : 0.0,
           (long long)max_iters, (long long)failed, (long long)nonplanar, (long long)restarted,
           (long long)(db->num_samples - present));
    printf(",\"sampled_box\":[");
    for (j = 0; j < db->num_params; j++) printf("%s[%.6g,%.6g]", j ? "," : "", db->lower[j], db->upper[j]);
    printf("],\"usable_box\":");
    if (!have_model) printf("null");
    else {
        printf("[");
        for (j = 0; j < db->num_params; j++) printf("%s[%.6g,%.6g]", j ? "," : "", lo[j], hi[j]);
        printf("]");
    }
    if (wall >= 0 && !strcmp(db->family, "cosine")) printf(",\"target_wall_s\":120");
    if (wall >= 0 && !strcmp(db->family, "elliptic_holes")) printf(",\"target_wall_s\":1800");
    printf("}\n");
    fflush(stdout);
    infl_material_model_free(ctx, model);
}

int main(int argc, char **argv) {
    const char *family = "cosine", *grid = "50", *files[256];
    int threads = 2, nfiles = 0, i;
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    infl_status st;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--family") == 0 && i + 1 < argc) family = argv[++i];
        else if (strcmp(argv[i], "--grid") == 0 && i + 1 < argc) grid = argv[++i];
        else if (strcmp(argv[i], "-j") == 0 && i + 1 < argc) threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--file") == 0 && i + 1 < argc && nfiles < 256) files[nfiles++] = argv[++i];
        else {
            fprintf(stderr, "usage: bench_database [--family F] [--grid N[,N,N]] [-j T] | --file DB ...\n");
            return 2;
        }
    }
    if (threads < 1) threads = 1;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = threads;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return 1;
    if (nfiles > 0) {
        static infl_database parts[256];
        infl_database merged;
        for (i = 0; i < nfiles; i++) {
            st = infl_database_read(ctx, files[i], &parts[i]);
            if (st != INFL_OK) {
                printf("{\"bench\":\"database\",\"case\":\"%s\",\"error\":\"%s\"}\n", files[i], infl_ctx_message(ctx));
                return 1;
            }
        }
        st = infl_database_merge(ctx, parts, nfiles, &merged);
        for (i = 0; i < nfiles; i++) infl_database_free(ctx, &parts[i]);
        if (st != INFL_OK) {
            printf("{\"bench\":\"database\",\"case\":\"merge\",\"error\":\"%s\"}\n", infl_ctx_message(ctx));
            return 1;
        }
        bench_db_report(ctx, &merged, 0, -1, -1);
        infl_database_free(ctx, &merged);
    } else {
        infl_db_sample_opts opts;
        infl_database db;
        double w0, c0;
        int n = 0;
        const char *s = grid;
        infl_db_sample_defaults(&opts);
        while (*s && n < 3) {
            opts.counts[n++] = atoi(s);
            while (*s && *s != ',') s++;
            if (*s == ',') s++;
        }
        for (i = n; i < 3 && n > 0; i++) opts.counts[i] = opts.counts[n - 1];
        w0 = bench_db_wall_seconds();
        c0 = bench_db_cpu_seconds();
        st = infl_database_sample(ctx, family, &opts, &db);
        if (st != INFL_OK) {
            printf("{\"bench\":\"database\",\"case\":\"%s\",\"error\":\"%s\"}\n", family, infl_ctx_message(ctx));
            infl_ctx_destroy(ctx);
            return 1;
        }
        bench_db_report(ctx, &db, threads, bench_db_wall_seconds() - w0, bench_db_cpu_seconds() - c0);
        infl_database_free(ctx, &db);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
