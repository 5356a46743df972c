/* db — the database file: a versioned, line-oriented text format that any
   platform reads identically (numbers in shortest round-trip decimal, '.' always).

     inflatable-database 1
     family cosine
     params 1
     param A 0 0.9 50                 name, lower, upper, count (one line per parameter)
     material 300 0.075 5 300         young_mpa thickness_mm cell_size_mm pressure_kpa
     pi 0.066666666666666666
     shard 0 1                        index count
     columns index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds
     samples 50                       number of sample lines that follow
     0 0.6366 1.0002 ...              one line per present sample, increasing index
     ...
     end

   Comment lines start with '#'. The reader checks every field and reports
   "name:line: what". */
#include "db.h"
#include <math.h>
#include <string.h>

static const char *const infl__db_columns =
    "index s1 s2 C11 C22 C12 C33 q0 q2 q4 flags newton_iterations seconds";

double infl_database_param_value(const infl_database *db, int k, int32_t i) {
    if (!db || k < 0 || k >= db->num_params) return NAN;
    if (db->counts[k] <= 1) return db->lower[k];
    return db->lower[k] + (db->upper[k] - db->lower[k]) * (double)i / (double)(db->counts[k] - 1);
}

void infl_database_free(infl_ctx *ctx, infl_database *db) {
    if (!db) return;
    if (ctx) infl__free(ctx, db->samples);
    memset(db, 0, sizeof *db);
}

/* ---- reader */
typedef struct infl__db_reader {
    infl_ctx *ctx;
    const char *name;
    const char *p, *end;
    int line;
    const char *line_start, *line_end;
} infl__db_reader;

/* Advance to the next non-empty, non-comment line; 0 at end of data. */
static int infl__db_next_line(infl__db_reader *r) {
    while (r->p < r->end) {
        const char *s = r->p, *e = s;
        while (e < r->end && *e != '\n') e++;
        r->p = e < r->end ? e + 1 : e;
        r->line++;
        while (s < e && (*s == ' ' || *s == '\t')) s++;
        while (e > s && (e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t')) e--;
        if (s == e || *s == '#') continue;
        r->line_start = s;
        r->line_end = e;
        return 1;
    }
    return 0;
}

static infl_status infl__db_fail(infl__db_reader *r, const char *what) {
    return infl__error(r->ctx, INFL_ERR_PARSE, "%s:%d: %s", r->name, r->line, what);
}

/* Next whitespace-separated token of the current line. */
static int infl__db_token(infl__db_reader *r, const char **tok, size_t *len) {
    const char *s = r->line_start;
    while (s < r->line_end && (*s == ' ' || *s == '\t')) s++;
    if (s >= r->line_end) return 0;
    *tok = s;
    while (s < r->line_end && *s != ' ' && *s != '\t') s++;
    *len = (size_t)(s - *tok);
    r->line_start = s;
    return 1;
}

static int infl__db_keyword(infl__db_reader *r, const char *word) {
    const char *tok;
    size_t len;
    if (!infl__db_token(r, &tok, &len)) return 0;
    return len == strlen(word) && memcmp(tok, word, len) == 0;
}

static int infl__db_number(infl__db_reader *r, double *v) {
    const char *tok;
    size_t len;
    if (!infl__db_token(r, &tok, &len)) return 0;
    if (infl__parse_double(tok, tok + len, v) != len) return 0;
    return 1;
}

static int infl__db_finite(infl__db_reader *r, double *v) { return infl__db_number(r, v) && isfinite(*v); }

static int infl__db_int(infl__db_reader *r, int64_t *v) {
    const char *tok;
    size_t len;
    if (!infl__db_token(r, &tok, &len)) return 0;
    return infl__parse_int64(tok, tok + len, v) == len;
}

static int infl__db_line_done(infl__db_reader *r) {
    const char *tok;
    size_t len;
    return !infl__db_token(r, &tok, &len);
}

static int infl__db_word(infl__db_reader *r, char *out, size_t cap) {
    const char *tok;
    size_t len, i;
    if (!infl__db_token(r, &tok, &len) || len + 1 > cap) return 0;
    for (i = 0; i < len; i++) {
        char c = tok[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
            return 0;
        out[i] = c;
    }
    out[len] = 0;
    return 1;
}

static infl_status infl__db_parse_header(infl__db_reader *r, infl_database *db) {
    int64_t v = 0;
    int k;
    double total = 1.0;
    if (!infl__db_next_line(r)) return infl__error(r->ctx, INFL_ERR_PARSE, "%s: empty file", r->name);
    if (!infl__db_keyword(r, "inflatable-database")) return infl__db_fail(r, "not an inflatable database (first line)");
    if (!infl__db_int(r, &v) || !infl__db_line_done(r)) return infl__db_fail(r, "bad format version");
    if (v != INFL_DB_FORMAT_VERSION) return infl__db_fail(r, "unsupported format version");
    if (!infl__db_next_line(r) || !infl__db_keyword(r, "family") || !infl__db_word(r, db->family, sizeof db->family) ||
        !infl__db_line_done(r))
        return infl__db_fail(r, "expected 'family NAME' (letters, digits, _ and -; at most 31)");
    if (!infl__db_next_line(r) || !infl__db_keyword(r, "params") || !infl__db_int(r, &v) || !infl__db_line_done(r))
        return infl__db_fail(r, "expected 'params N'");
    if (v < 1 || v > INFL_DB_MAX_PARAMS) return infl__db_fail(r, "number of parameters must be 1, 2 or 3");
    db->num_params = (int32_t)v;
    for (k = 0; k < db->num_params; k++) {
        int64_t count = 0;
        if (!infl__db_next_line(r) || !infl__db_keyword(r, "param") ||
            !infl__db_word(r, db->param_names[k], sizeof db->param_names[k]) ||
            !infl__db_finite(r, &db->lower[k]) || !infl__db_finite(r, &db->upper[k]) ||
            !infl__db_int(r, &count) || !infl__db_line_done(r))
            return infl__db_fail(r, "expected 'param NAME LOWER UPPER COUNT'");
        if (count < 1 || count > 100000) return infl__db_fail(r, "parameter grid count must be in 1..100000");
        if (!(db->upper[k] > db->lower[k]) && !(count == 1 && db->upper[k] == db->lower[k]))
            return infl__db_fail(r, "parameter upper bound must exceed the lower bound");
        db->counts[k] = (int32_t)count;
        total *= (double)count;
    }
    if (total > 1e7) return infl__db_fail(r, "parameter grid larger than 10^7 samples");
    db->num_samples = (int64_t)total;
    if (!infl__db_next_line(r) || !infl__db_keyword(r, "material") || !infl__db_finite(r, &db->young_mpa) ||
        !infl__db_finite(r, &db->thickness_mm) || !infl__db_finite(r, &db->cell_size_mm) ||
        !infl__db_finite(r, &db->pressure_kpa) || !infl__db_line_done(r))
        return infl__db_fail(r, "expected 'material YOUNG_MPA THICKNESS_MM CELL_SIZE_MM PRESSURE_KPA'");
    if (!(db->young_mpa > 0 && db->thickness_mm > 0 && db->cell_size_mm > 0 && db->pressure_kpa > 0))
        return infl__db_fail(r, "material constants must be positive");
    if (!infl__db_next_line(r) || !infl__db_keyword(r, "pi") || !infl__db_finite(r, &db->pi) || !infl__db_line_done(r))
        return infl__db_fail(r, "expected 'pi VALUE'");
    {
        double expect = db->pressure_kpa * 1e-3 * db->cell_size_mm / (db->young_mpa * db->thickness_mm);
        if (!(fabs(db->pi - expect) <= 1e-9 * fabs(expect)))
            return infl__db_fail(r, "pi does not equal p*h/(E*t) of the material line");
    }
    {
        int64_t index = 0, count = 0;
        if (!infl__db_next_line(r) || !infl__db_keyword(r, "shard") || !infl__db_int(r, &index) ||
            !infl__db_int(r, &count) || !infl__db_line_done(r))
            return infl__db_fail(r, "expected 'shard INDEX COUNT'");
        if (count < 1 || count > 1000000 || index < 0 || index >= count) return infl__db_fail(r, "bad shard numbers");
        db->shard_index = (int32_t)index;
        db->shard_count = (int32_t)count;
    }
    if (!infl__db_next_line(r) || !infl__db_keyword(r, "columns"))
        return infl__db_fail(r, "expected the 'columns' line");
    while (r->line_start < r->line_end && (*r->line_start == ' ' || *r->line_start == '\t')) r->line_start++;
    if ((size_t)(r->line_end - r->line_start) != strlen(infl__db_columns) ||
        memcmp(r->line_start, infl__db_columns, strlen(infl__db_columns)) != 0)
        return infl__db_fail(r, "unexpected column list (this reader knows format 1's columns only)");
    return INFL_OK;
}

static infl_status infl__db_parse_sample(infl__db_reader *r, infl_database *db, int64_t *last_index) {
    int64_t index = 0, flags = 0, iters = 0;
    infl_db_sample *s;
    int c;
    if (!infl__db_int(r, &index)) return infl__db_fail(r, "expected a sample index");
    if (index < 0 || index >= db->num_samples) return infl__db_fail(r, "sample index out of the grid");
    if (index <= *last_index) return infl__db_fail(r, "sample indices must increase");
    *last_index = index;
    s = &db->samples[index];
    for (c = 0; c < 2; c++)
        if (!infl__db_number(r, &s->s[c])) return infl__db_fail(r, "bad stretch value");
    for (c = 0; c < 4; c++)
        if (!infl__db_number(r, &s->cs[c])) return infl__db_fail(r, "bad stretching modulus");
    for (c = 0; c < 3; c++)
        if (!infl__db_number(r, &s->q[c])) return infl__db_fail(r, "bad bending coefficient");
    if (!infl__db_int(r, &flags) || flags < 0 || flags > 7) return infl__db_fail(r, "bad flags (0..7)");
    if (!infl__db_int(r, &iters) || iters < 0 || iters > 100000000) return infl__db_fail(r, "bad iteration count");
    if (!infl__db_number(r, &s->seconds) || !(s->seconds >= 0) || !isfinite(s->seconds))
        return infl__db_fail(r, "bad seconds");
    if (!infl__db_line_done(r)) return infl__db_fail(r, "extra fields after a sample");
    s->flags = (int32_t)flags;
    s->newton_iterations = (int32_t)iters;
    if (!(s->flags & INFL_DB_FAILED)) {
        for (c = 0; c < 2; c++)
            if (!(s->s[c] > 0) || !isfinite(s->s[c])) return infl__db_fail(r, "stretch must be positive unless failed");
    }
    if (s->flags & INFL_DB_PLANAR) { /* stiffnesses exist only for planar equilibria */
        for (c = 0; c < 4; c++)
            if (!isfinite(s->cs[c])) return infl__db_fail(r, "non-finite modulus in a planar sample");
        for (c = 0; c < 3; c++)
            if (!isfinite(s->q[c])) return infl__db_fail(r, "non-finite bending coefficient in a planar sample");
    }
    return INFL_OK;
}

infl_status infl_database_read_memory(infl_ctx *ctx, const char *data, size_t size, const char *name,
                                      infl_database *out) {
    infl__db_reader r;
    infl_database db;
    infl_status st;
    int64_t count = 0, k, last = -1;
    if (!ctx || !out || (!data && size)) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    memset(&db, 0, sizeof db);
    memset(&r, 0, sizeof r);
    r.ctx = ctx;
    r.name = name ? name : "<memory>";
    r.p = data ? data : "";
    r.end = r.p + size;
    if (memchr(r.p, 0, size)) return infl__error(ctx, INFL_ERR_PARSE, "%s: binary data (NUL byte) in a text database", r.name);
    st = infl__db_parse_header(&r, &db);
    if (st != INFL_OK) return st;
    if (!infl__db_next_line(&r) || !infl__db_keyword(&r, "samples") || !infl__db_int(&r, &count) ||
        !infl__db_line_done(&r))
        return infl__db_fail(&r, "expected 'samples N'");
    if (count < 0 || count > db.num_samples) return infl__db_fail(&r, "more samples than grid points");
    /* each sample line has at least 26 characters: refuse counts the file cannot hold */
    if ((double)count * 26.0 > (double)(r.end - r.p) + 26.0) return infl__db_fail(&r, "sample count larger than the file");
    db.samples = INFL__NEW(ctx, infl_db_sample, db.num_samples);
    if (!db.samples) return infl__no_memory(ctx, r.name);
    for (k = 0; k < db.num_samples; k++) db.samples[k].flags = INFL_DB_MISSING;
    for (k = 0; k < count; k++) {
        if (!infl__db_next_line(&r)) {
            st = infl__error(ctx, INFL_ERR_PARSE, "%s:%d: truncated: %lld of %lld samples", r.name, r.line,
                             (long long)k, (long long)count);
            goto fail;
        }
        st = infl__db_parse_sample(&r, &db, &last);
        if (st != INFL_OK) goto fail;
    }
    if (!infl__db_next_line(&r) || !infl__db_keyword(&r, "end") || !infl__db_line_done(&r)) {
        st = infl__db_fail(&r, "expected 'end' after the samples (truncated or extra lines)");
        goto fail;
    }
    if (infl__db_next_line(&r)) {
        st = infl__db_fail(&r, "data after 'end'");
        goto fail;
    }
    *out = db;
    return INFL_OK;
fail:
    infl__free(ctx, db.samples);
    return st;
}

infl_status infl_database_read(infl_ctx *ctx, const char *path, infl_database *out) {
    char *data = NULL;
    size_t size = 0;
    infl_status st;
    if (!ctx || !path || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    st = infl__read_file(ctx, path, (size_t)1 << 30, &data, &size);
    if (st != INFL_OK) return st;
    st = infl_database_read_memory(ctx, data, size, path, out);
    infl__free(ctx, data);
    return st;
}

/* ---- writer */
static infl_status infl__db_validate(infl_ctx *ctx, const infl_database *db) {
    int k;
    int64_t total = 1;
    if (db->num_params < 1 || db->num_params > INFL_DB_MAX_PARAMS)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: num_params must be 1..3");
    for (k = 0; k < db->num_params; k++) {
        if (db->counts[k] < 1) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: grid count < 1");
        total *= db->counts[k];
    }
    if (total != db->num_samples || !db->samples)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: num_samples does not match the grid");
    if (!db->family[0]) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: no family name");
    if (db->shard_count < 1 || db->shard_index < 0 || db->shard_index >= db->shard_count)
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database: bad shard numbers");
    return INFL_OK;
}

infl_status infl_database_write(infl_ctx *ctx, const char *path, const infl_database *db) {
    infl__buf b;
    infl_status st;
    int64_t k, present = 0;
    int p, c;
    if (!ctx || !path || !db) return INFL_ERR_INVALID_ARGUMENT;
    st = infl__db_validate(ctx, db);
    if (st != INFL_OK) return st;
    infl__buf_init(&b, ctx);
    infl__buf_printf(&b, "inflatable-database %d\nfamily %s\nparams %d\n", INFL_DB_FORMAT_VERSION, db->family,
                     (int)db->num_params);
    for (p = 0; p < db->num_params; p++) {
        infl__buf_printf(&b, "param %s ", db->param_names[p][0] ? db->param_names[p] : "p");
        infl__buf_double(&b, db->lower[p]);
        infl__buf_puts(&b, " ");
        infl__buf_double(&b, db->upper[p]);
        infl__buf_printf(&b, " %d\n", (int)db->counts[p]);
    }
    infl__buf_puts(&b, "material ");
    infl__buf_double(&b, db->young_mpa);
    infl__buf_puts(&b, " ");
    infl__buf_double(&b, db->thickness_mm);
    infl__buf_puts(&b, " ");
    infl__buf_double(&b, db->cell_size_mm);
    infl__buf_puts(&b, " ");
    infl__buf_double(&b, db->pressure_kpa);
    infl__buf_puts(&b, "\npi ");
    infl__buf_double(&b, db->pi);
    infl__buf_printf(&b, "\nshard %d %d\ncolumns %s\n", (int)db->shard_index, (int)db->shard_count, infl__db_columns);
    for (k = 0; k < db->num_samples; k++)
        if (!(db->samples[k].flags & INFL_DB_MISSING)) present++;
    infl__buf_printf(&b, "samples %lld\n", (long long)present);
    for (k = 0; k < db->num_samples; k++) {
        const infl_db_sample *s = &db->samples[k];
        const double *vals[3] = {s->s, s->cs, s->q};
        const int lens[3] = {2, 4, 3};
        int g;
        if (s->flags & INFL_DB_MISSING) continue;
        infl__buf_printf(&b, "%lld", (long long)k);
        for (g = 0; g < 3; g++)
            for (c = 0; c < lens[g]; c++) {
                infl__buf_puts(&b, " ");
                infl__buf_double(&b, vals[g][c]);
            }
        infl__buf_printf(&b, " %d %d ", (int)(s->flags & 7), (int)s->newton_iterations);
        infl__buf_fixed(&b, s->seconds, 3);
        infl__buf_puts(&b, "\n");
    }
    infl__buf_puts(&b, "end\n");
    st = infl__buf_write_file(&b, path);
    infl__buf_free(&b);
    return st;
}

/* ---- merging shards */
infl_status infl_database_merge(infl_ctx *ctx, const infl_database *parts, int count, infl_database *out) {
    infl_database db;
    int i, k;
    int64_t s;
    if (!ctx || !parts || count < 1 || !out) return INFL_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    for (i = 0; i < count; i++) {
        const infl_database *a = &parts[0], *b = &parts[i];
        infl_status st = infl__db_validate(ctx, b);
        if (st != INFL_OK) return st;
        if (strcmp(a->family, b->family) != 0 || a->num_params != b->num_params || a->young_mpa != b->young_mpa ||
            a->thickness_mm != b->thickness_mm || a->cell_size_mm != b->cell_size_mm ||
            a->pressure_kpa != b->pressure_kpa)
            return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database merge: part %d has another family or material", i);
        for (k = 0; k < a->num_params; k++)
            if (a->counts[k] != b->counts[k] || a->lower[k] != b->lower[k] || a->upper[k] != b->upper[k] ||
                strcmp(a->param_names[k], b->param_names[k]) != 0)
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "database merge: part %d has another parameter grid", i);
    }
    db = parts[0];
    db.shard_index = 0;
    db.shard_count = 1;
    db.samples = INFL__NEW(ctx, infl_db_sample, db.num_samples);
    if (!db.samples) return infl__no_memory(ctx, "database merge");
    for (s = 0; s < db.num_samples; s++) db.samples[s].flags = INFL_DB_MISSING;
    for (i = 0; i < count; i++)
        for (s = 0; s < db.num_samples; s++) {
            const infl_db_sample *src = &parts[i].samples[s];
            if (src->flags & INFL_DB_MISSING) continue;
            if (!(db.samples[s].flags & INFL_DB_MISSING) && memcmp(&db.samples[s], src, sizeof *src) != 0) {
                infl__free(ctx, db.samples);
                return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                                   "database merge: sample %lld differs between parts", (long long)s);
            }
            db.samples[s] = *src;
        }
    *out = db;
    return INFL_OK;
}

double infl_database_pressure_for_cell_size(const infl_database *db, double cell_mm, double young_mpa,
                                            double thickness_mm) {
    if (!db || !(cell_mm > 0)) return NAN;
    return db->pi * young_mpa * thickness_mm / cell_mm * 1e3; /* MPa -> kPa */
}

infl_status infl_database_check_scaling(infl_ctx *ctx, const infl_database *db, double cell_mm,
                                        double pressure_kpa, double young_mpa, double thickness_mm,
                                        double rel_tol) {
    double pi, want;
    if (!ctx || !db || !(cell_mm > 0) || !(young_mpa > 0) || !(thickness_mm > 0))
        return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "scaling check: cell size and material must be positive");
    pi = pressure_kpa * 1e-3 * cell_mm / (young_mpa * thickness_mm);
    if (fabs(pi - db->pi) <= rel_tol * db->pi) return INFL_OK;
    want = infl_database_pressure_for_cell_size(db, cell_mm, young_mpa, thickness_mm);
    return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT,
                       "pressure %.4g kPa at cell size %.4g mm gives p*L/(E*t) = %.5g, but the '%s' database was "
                       "computed at %.5g: use %.4g kPa for this cell size (or cell size %.4g mm for this pressure)",
                       pressure_kpa, cell_mm, pi, db->family, db->pi, want,
                       db->pi * young_mpa * thickness_mm / (pressure_kpa * 1e-3));
}
