/* inflatable database — sample a pattern family into a material database, join
   shards, plot a database (paper Fig. 9). */
#include "cli.h"
#include <string.h>

static const char *infl_cli_db_usage =
    "usage: inflatable database --family F --grid N[,N,N] [-j T] [--shard I/N] [--quiet] -o FILE\n"
    "       inflatable database merge A B ... -o FILE\n"
    "       inflatable database plot FILE -o FIG.png\n"
    "       inflatable database c-source FILE --name NAME -o OUT.c   (built-in data; make builtin-db)\n"
    "\n"
    "Samples the family's parameter box on a regular grid (N points per parameter),\n"
    "homogenizing each cell (see 'inflatable homogenize'), on T threads (default: all\n"
    "cores). --shard I/N computes only samples k with k % N == I, so N jobs of a cluster\n"
    "scheduler can share one grid; 'merge' joins their files. Options of the cell solve:\n"
    "  --cell-size MM (5)  --pressure KPA (300)  --young MPA (300)  --thickness MM (0.075)\n"
    "  --resolution N (edges per cell side, 25)\n";

static int infl_cli_db_merge(int argc, char **argv) {
    const char *out = NULL;
    infl_database parts[256], merged;
    int n = 0, i, rc = INFL_CLI_OK;
    infl_ctx *ctx;
    infl_status st;
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { fputs(infl_cli_db_usage, stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "-o", &out)) continue;
        if (argv[i][0] == '-') return infl_cli_usage_error("database merge", "unknown option '%s'", argv[i]);
        if (n >= 256) return infl_cli_usage_error("database merge", "at most 256 parts");
        n++;
    }
    if (!out || n == 0) return infl_cli_usage_error("database merge", "give the parts and -o FILE");
    ctx = infl_cli_context(1, 1);
    if (!ctx) return INFL_CLI_ERROR;
    n = 0;
    for (i = 1; i < argc; i++) {
        const char *v;
        if (infl_cli_opt(argc, argv, &i, "-o", &v)) continue;
        st = infl_database_read(ctx, argv[i], &parts[n]);
        if (st != INFL_OK) { rc = infl_cli_fail("database merge", ctx, st); goto done; }
        n++;
    }
    st = infl_database_merge(ctx, parts, n, &merged);
    if (st != INFL_OK) { rc = infl_cli_fail("database merge", ctx, st); goto done; }
    {
        int64_t k, missing = 0;
        for (k = 0; k < merged.num_samples; k++)
            if (merged.samples[k].flags & INFL_DB_MISSING) missing++;
        if (missing) fprintf(stderr, "inflatable database merge: warning: %lld of %lld samples missing\n",
                             (long long)missing, (long long)merged.num_samples);
    }
    st = infl_database_write(ctx, out, &merged);
    infl_database_free(ctx, &merged);
    if (st != INFL_OK) rc = infl_cli_fail("database merge", ctx, st);
done:
    for (i = 0; i < n; i++) infl_database_free(ctx, &parts[i]);
    infl_ctx_destroy(ctx);
    return rc;
}

static int infl_cli_db_plot(int argc, char **argv) {
    const char *out = NULL, *in = NULL;
    infl_database db;
    infl_ctx *ctx;
    infl_status st;
    int i;
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { fputs(infl_cli_db_usage, stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "-o", &out)) continue;
        if (argv[i][0] == '-' || in) return infl_cli_usage_error("database plot", "unexpected '%s'", argv[i]);
        in = argv[i];
    }
    if (!in || !out) return infl_cli_usage_error("database plot", "give FILE and -o FIG.png");
    ctx = infl_cli_context(1, 1);
    if (!ctx) return INFL_CLI_ERROR;
    st = infl_database_read(ctx, in, &db);
    if (st == INFL_OK) {
        st = infl_database_plot(ctx, &db, out);
        infl_database_free(ctx, &db);
    }
    if (st != INFL_OK) {
        int rc = infl_cli_fail("database plot", ctx, st);
        infl_ctx_destroy(ctx);
        return rc;
    }
    infl_ctx_destroy(ctx);
    return INFL_CLI_OK;
}

/* `database c-source FILE --name NAME -o OUT.c`: the database as C arrays for the
   library's built-in data (make builtin-db). Solver times are left out so that the
   file is byte-identical whenever the samples are. */
static void infl_cli_c_double(FILE *f, double v) {
    char buf[64];
    if (v != v) { fputs("NAN", f); return; }
    if (v > 1.7976931348623157e308 || v < -1.7976931348623157e308) { fputs(v > 0 ? "INFINITY" : "-INFINITY", f); return; }
    infl_format_double(buf, sizeof buf, v);
    if (!strchr(buf, '.') && !strchr(buf, 'e') && !strchr(buf, 'n') && !strchr(buf, 'i')) strcat(buf, ".0");
    fputs(buf, f);
}

static int infl_cli_db_c_source(int argc, char **argv) {
    const char *out = NULL, *in = NULL, *name = NULL;
    infl_database db;
    infl_ctx *ctx;
    infl_status st;
    FILE *f;
    int i, k;
    int64_t s;
    char tmp[4096];
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { fputs(infl_cli_db_usage, stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "-o", &out)) continue;
        if (infl_cli_opt(argc, argv, &i, "--name", &name)) continue;
        if (argv[i][0] == '-' || in) return infl_cli_usage_error("database c-source", "unexpected '%s'", argv[i]);
        in = argv[i];
    }
    if (!in || !out || !name) return infl_cli_usage_error("database c-source", "give FILE, --name NAME and -o OUT.c");
    for (k = 0; name[k]; k++)
        if (!((name[k] >= 'a' && name[k] <= 'z') || name[k] == '_' || (k && name[k] >= '0' && name[k] <= '9')))
            return infl_cli_usage_error("database c-source", "--name must be a C identifier in lower case");
    ctx = infl_cli_context(1, 1);
    if (!ctx) return INFL_CLI_ERROR;
    st = infl_database_read(ctx, in, &db);
    if (st != INFL_OK) {
        int rc = infl_cli_fail("database c-source", ctx, st);
        infl_ctx_destroy(ctx);
        return rc;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    f = fopen(tmp, "w");
    if (!f) {
        fprintf(stderr, "inflatable database c-source: cannot create %s\n", tmp);
        infl_database_free(ctx, &db);
        infl_ctx_destroy(ctx);
        return INFL_CLI_ERROR;
    }
    fprintf(f, "/* Built-in material database '%s' (generated by `make builtin-db`; do not edit).\n", db.family);
    fprintf(f, "   %lld samples of the family on a regular grid; see doc/database.md. */\n", (long long)db.num_samples);
    fprintf(f, "static const infl_db_sample infl__db_builtin_%s_samples[%lld] = {\n", name, (long long)db.num_samples);
    for (s = 0; s < db.num_samples; s++) {
        const infl_db_sample *x = &db.samples[s];
        fputs("    {{", f);
        infl_cli_c_double(f, x->s[0]); fputs(", ", f); infl_cli_c_double(f, x->s[1]); fputs("}, {", f);
        for (k = 0; k < 4; k++) { if (k) fputs(", ", f); infl_cli_c_double(f, x->cs[k]); }
        fputs("}, {", f);
        for (k = 0; k < 3; k++) { if (k) fputs(", ", f); infl_cli_c_double(f, x->q[k]); }
        fprintf(f, "}, %d, %d, 0.0},\n", (int)x->flags, (int)x->newton_iterations);
    }
    fprintf(f, "};\nstatic const infl_database infl__db_builtin_%s = {\n    \"%s\", %d, {", name, db.family, (int)db.num_params);
    for (k = 0; k < db.num_params; k++) fprintf(f, "%s\"%s\"", k ? ", " : "", db.param_names[k]);
    fputs("}, {", f);
    for (k = 0; k < db.num_params; k++) { if (k) fputs(", ", f); infl_cli_c_double(f, db.lower[k]); }
    fputs("}, {", f);
    for (k = 0; k < db.num_params; k++) { if (k) fputs(", ", f); infl_cli_c_double(f, db.upper[k]); }
    fputs("}, {", f);
    for (k = 0; k < db.num_params; k++) fprintf(f, "%s%d", k ? ", " : "", (int)db.counts[k]);
    fputs("},\n    ", f);
    infl_cli_c_double(f, db.young_mpa); fputs(", ", f);
    infl_cli_c_double(f, db.thickness_mm); fputs(", ", f);
    infl_cli_c_double(f, db.cell_size_mm); fputs(", ", f);
    infl_cli_c_double(f, db.pressure_kpa); fputs(", ", f);
    infl_cli_c_double(f, db.pi);
    fprintf(f, ", 0, 1, %lld, (infl_db_sample *)infl__db_builtin_%s_samples};\n", (long long)db.num_samples, name);
    infl_database_free(ctx, &db);
    infl_ctx_destroy(ctx);
    if (fclose(f) != 0 || rename(tmp, out) != 0) {
        fprintf(stderr, "inflatable database c-source: cannot write %s\n", out);
        remove(tmp);
        return INFL_CLI_ERROR;
    }
    return INFL_CLI_OK;
}

static int infl_cli_parse_list(const char *s, int *vals, int max) {
    int n = 0;
    while (*s && n < max) {
        char buf[32];
        size_t len = strcspn(s, ",");
        if (len == 0 || len >= sizeof buf) return 0;
        memcpy(buf, s, len);
        buf[len] = 0;
        if (!infl_cli_parse_int(buf, &vals[n]) || vals[n] < 1) return 0;
        n++;
        s += len;
        if (*s == ',') s++;
    }
    return *s ? 0 : n;
}

int infl_cmd_database(int argc, char **argv) {
    const char *family = NULL, *grid = NULL, *out = NULL, *v;
    infl_db_sample_opts opts;
    infl_database db;
    infl_ctx *ctx;
    infl_status st;
    int i, threads = 0, quiet = 0, counts[3] = {0, 0, 0}, n;
    double t0;
    if (argc >= 2 && strcmp(argv[1], "merge") == 0) return infl_cli_db_merge(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "plot") == 0) return infl_cli_db_plot(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "c-source") == 0) return infl_cli_db_c_source(argc - 1, argv + 1);
    infl_db_sample_defaults(&opts);
    for (i = 1; i < argc; i++) {
        if (infl_cli_is_help(argv[i])) { fputs(infl_cli_db_usage, stdout); return INFL_CLI_OK; }
        if (infl_cli_opt(argc, argv, &i, "--family", &family)) continue;
        if (infl_cli_opt(argc, argv, &i, "--grid", &grid)) continue;
        if (infl_cli_opt(argc, argv, &i, "-o", &out)) continue;
        if (strcmp(argv[i], "--quiet") == 0) { quiet = 1; continue; }
        if (infl_cli_opt(argc, argv, &i, "-j", &v)) {
            if (!infl_cli_parse_int(v, &threads) || threads < 1 || threads > 1024)
                return infl_cli_usage_error("database", "-j wants a thread count, got '%s'", v);
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--shard", &v)) {
            int a = -1, b = -1;
            char extra;
            if (sscanf(v, "%d/%d%c", &a, &b, &extra) != 2 || b < 1 || a < 0 || a >= b)
                return infl_cli_usage_error("database", "--shard wants I/N with 0 <= I < N, got '%s'", v);
            opts.shard_index = a;
            opts.shard_count = b;
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--cell-size", &v)) {
            if (!infl_cli_parse_double(v, &opts.cell_size_mm) || !(opts.cell_size_mm > 0))
                return infl_cli_usage_error("database", "bad --cell-size '%s'", v);
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--pressure", &v)) {
            if (!infl_cli_parse_double(v, &opts.pressure_kpa) || !(opts.pressure_kpa > 0))
                return infl_cli_usage_error("database", "bad --pressure '%s'", v);
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--young", &v)) {
            if (!infl_cli_parse_double(v, &opts.young_mpa) || !(opts.young_mpa > 0))
                return infl_cli_usage_error("database", "bad --young '%s'", v);
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--thickness", &v)) {
            if (!infl_cli_parse_double(v, &opts.thickness_mm) || !(opts.thickness_mm > 0))
                return infl_cli_usage_error("database", "bad --thickness '%s'", v);
            continue;
        }
        if (infl_cli_opt(argc, argv, &i, "--resolution", &v)) {
            if (!infl_cli_parse_int(v, &opts.resolution) || opts.resolution < 4)
                return infl_cli_usage_error("database", "bad --resolution '%s' (>= 4)", v);
            continue;
        }
        return infl_cli_usage_error("database", "unknown argument '%s'", argv[i]);
    }
    if (!family || !out) return infl_cli_usage_error("database", "--family and -o are required");
    if (grid) {
        n = infl_cli_parse_list(grid, counts, 3);
        if (n == 0) return infl_cli_usage_error("database", "--grid wants N[,N,N] with N >= 1, got '%s'", grid);
        for (i = 0; i < 3; i++) opts.counts[i] = counts[i < n ? i : n - 1];
    }
    ctx = infl_cli_context(quiet, threads);
    if (!ctx) return INFL_CLI_ERROR;
    t0 = 0;
    st = infl_database_sample(ctx, family, &opts, &db);
    infl_cli_progress_done();
    if (st == INFL_OK) {
        int64_t k, failed = 0, nonplanar = 0, restarted = 0, present = 0;
        double secs = 0;
        for (k = 0; k < db.num_samples; k++) {
            const infl_db_sample *s = &db.samples[k];
            if (s->flags & INFL_DB_MISSING) continue;
            present++;
            secs += s->seconds;
            if (s->flags & INFL_DB_FAILED) failed++;
            else if (!(s->flags & INFL_DB_PLANAR)) nonplanar++;
            if (s->flags & INFL_DB_RESTARTED) restarted++;
        }
        st = infl_database_write(ctx, out, &db);
        if (st == INFL_OK && !quiet)
            fprintf(stderr, "%s: %lld samples (%lld failed, %lld non-planar, %lld restarted), %.3f s per sample\n", out,
                    (long long)present, (long long)failed, (long long)nonplanar, (long long)restarted,
                    present ? secs / (double)present : 0.0);
        infl_database_free(ctx, &db);
    }
    (void)t0;
    if (st != INFL_OK) {
        int rc = infl_cli_fail("database", ctx, st);
        infl_ctx_destroy(ctx);
        return rc;
    }
    infl_ctx_destroy(ctx);
    return INFL_CLI_OK;
}
