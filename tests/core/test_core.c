/* tests of core: context, allocator hooks, messages, progress, thread pool, numbers. */
#include "../harness.h"
#include "core/core.h"
#include <locale.h>

/* ---- a counting allocator that knows every block it handed out */
typedef struct counting_alloc {
    void *blocks[4096];
    int count, mallocs, frees, foreign;
} counting_alloc;

static void *count_malloc(void *user, size_t size) {
    counting_alloc *a = (counting_alloc *)user;
    void *p = malloc(size);
    if (p && a->count < 4096) a->blocks[a->count++] = p;
    a->mallocs++;
    return p;
}
static int count_find(counting_alloc *a, void *p) {
    int i;
    for (i = 0; i < a->count; i++)
        if (a->blocks[i] == p) return i;
    return -1;
}
static void *count_realloc(void *user, void *ptr, size_t size) {
    counting_alloc *a = (counting_alloc *)user;
    int i;
    void *p;
    if (!ptr) return count_malloc(user, size);
    i = count_find(a, ptr);
    if (i < 0) { a->foreign++; return NULL; }
    p = realloc(ptr, size);
    if (p) a->blocks[i] = p;
    return p;
}
static void count_free(void *user, void *ptr) {
    counting_alloc *a = (counting_alloc *)user;
    int i = count_find(a, ptr);
    if (i < 0) { a->foreign++; return; }
    free(ptr);
    a->blocks[i] = a->blocks[--a->count];
    a->frees++;
}

static void sum_range(void *user, int64_t begin, int64_t end, int worker) {
    int64_t *sums = (int64_t *)user, i, s = 0;
    for (i = begin; i < end; i++) s += i;
    __atomic_add_fetch(&sums[0], s, __ATOMIC_RELAXED);
    __atomic_add_fetch(&sums[1 + worker], end - begin, __ATOMIC_RELAXED);
}

static void test_allocator_hooks_see_everything(void) {
    static counting_alloc a;
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    int64_t sums[9] = {0};
    memset(&a, 0, sizeof a);
    infl_ctx_config_defaults(&cfg);
    cfg.malloc_fn = count_malloc;
    cfg.realloc_fn = count_realloc;
    cfg.free_fn = count_free;
    cfg.alloc_user = &a;
    cfg.num_threads = 4;
    CHECK_OK(infl_ctx_create(&ctx, &cfg));
    REQUIRE(ctx != NULL);
    {
        void *p = infl_malloc(ctx, 100);
        p = infl_realloc(ctx, p, 10000);
        infl_free(ctx, p);
    }
    infl__parallel_for(ctx, 100000, 16, sum_range, sums); /* creates the pool */
    CHECK(sums[0] == (int64_t)100000 * 99999 / 2);
    infl_ctx_destroy(ctx);
    CHECK(a.count == 0);
    CHECK(a.foreign == 0);
    CHECK(a.mallocs == a.frees);
    CHECK(a.mallocs >= 3);
}

static void test_partial_hooks_rejected(void) {
    infl_ctx_config cfg;
    infl_ctx *ctx = (infl_ctx *)&cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.malloc_fn = count_malloc;
    CHECK_STATUS(infl_ctx_create(&ctx, &cfg), INFL_ERR_INVALID_ARGUMENT);
    CHECK(ctx == NULL);
    CHECK_STATUS(infl_ctx_create(NULL, NULL), INFL_ERR_INVALID_ARGUMENT);
}

static void test_status_and_version(void) {
    int s;
    char expect[32];
    for (s = INFL_OK; s <= INFL_ERR_INTERNAL; s++) CHECK(strlen(infl_status_string((infl_status)s)) > 1);
    CHECK(strcmp(infl_status_string((infl_status)999), "unknown status") == 0);
    snprintf(expect, sizeof expect, "%d.%d.%d", INFL_VERSION_MAJOR, INFL_VERSION_MINOR, INFL_VERSION_PATCH);
    CHECK(strcmp(infl_version_string(), expect) == 0);
}

static void test_messages(void) {
    infl_ctx *ctx = NULL;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    CHECK(strcmp(infl_ctx_message(ctx), "") == 0);
    CHECK_STATUS(infl__error(ctx, INFL_ERR_PARSE, "%s:%d: bad %s", "a.obj", 12, "index"), INFL_ERR_PARSE);
    CHECK(strcmp(infl_ctx_message(ctx), "a.obj:12: bad index") == 0);
    infl_ctx_destroy(ctx);
}

static int cancel_after(void *user, const char *stage, double fraction) {
    int *calls = (int *)user;
    (void)stage;
    (void)fraction;
    return ++*calls >= 3;
}

static void test_progress_cancels(void) {
    infl_ctx *ctx = NULL;
    int calls = 0, i;
    infl_status s = INFL_OK;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    CHECK_OK(infl__progress(ctx, "x", 0.5)); /* no callback: fine */
    infl_ctx_set_progress(ctx, cancel_after, &calls);
    for (i = 0; i < 10 && s == INFL_OK; i++) s = infl__progress(ctx, "stage", i / 10.0);
    CHECK_STATUS(s, INFL_ERR_CANCELLED);
    CHECK(calls == 3);
    CHECK(strstr(infl_ctx_message(ctx), "cancelled") != NULL);
    infl_ctx_destroy(ctx);
}

static void task_square(void *user, int64_t index, int worker) {
    int64_t *out = (int64_t *)user;
    (void)worker;
    out[index] = index * index;
}

static void nested_range(void *user, int64_t begin, int64_t end, int worker);
typedef struct nested_arg { infl_ctx *ctx; int64_t total; } nested_arg;
static void inner_count(void *user, int64_t begin, int64_t end, int worker) {
    (void)worker;
    __atomic_add_fetch((int64_t *)user, end - begin, __ATOMIC_RELAXED);
}
static void nested_range(void *user, int64_t begin, int64_t end, int worker) {
    nested_arg *a = (nested_arg *)user;
    (void)worker;
    for (; begin < end; begin++) infl__parallel_for(a->ctx, 10, 1, inner_count, &a->total);
}

static void test_thread_pool(void) {
    infl_ctx_config cfg;
    infl_ctx *ctx = NULL;
    int64_t sums[9], squares[1000];
    int round, i;
    nested_arg na;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 3;
    CHECK_OK(infl_ctx_create(&ctx, &cfg));
    CHECK(infl_ctx_num_threads(ctx) == 3);
    for (round = 0; round < 200; round++) {
        memset(sums, 0, sizeof sums);
        infl__parallel_for(ctx, 10007, 1, sum_range, sums);
        CHECK(sums[0] == (int64_t)10007 * 10006 / 2);
        CHECK(sums[1] + sums[2] + sums[3] == 10007);
    }
    infl__parallel_tasks(ctx, 1000, task_square, squares);
    for (i = 0; i < 1000; i++) CHECK(squares[i] == (int64_t)i * i);
    na.ctx = ctx;
    na.total = 0;
    infl__parallel_for(ctx, 50, 1, nested_range, &na); /* nested regions run inline */
    CHECK(na.total == 500);
    infl_ctx_destroy(ctx);
}

static void test_parse_double(void) {
    static const char *texts[] = {"0", "1", "-2.5", "3.14159265358979323846", "1e300", "1.7976931348623157e308",
                                  "2.2250738585072014e-308", "4.9406564584124654e-324", "123456789012345678901234",
                                  ".5", "5.", "-0", "0.1", "1e-5", "6.02214076e23", "9007199254740993",
                                  "0.000000000000000000000000000001234", "1E+2", "2.0000000000000004"};
    size_t k;
    for (k = 0; k < sizeof texts / sizeof texts[0]; k++) {
        double v = -1;
        size_t n = infl__parse_double(texts[k], NULL, &v);
        CHECK_MSG(n == strlen(texts[k]), "consumed %zu of '%s'", n, texts[k]);
        CHECK_MSG(v == strtod(texts[k], NULL), "'%s' -> %.17g, strtod %.17g", texts[k], v, strtod(texts[k], NULL));
    }
    {
        double v = 0;
        CHECK(infl__parse_double("1e", NULL, &v) == 1 && v == 1.0);
        CHECK(infl__parse_double("e5", NULL, &v) == 0);
        CHECK(infl__parse_double(".", NULL, &v) == 0);
        CHECK(infl__parse_double("-", NULL, &v) == 0);
        CHECK(infl__parse_double("nan", NULL, &v) == 3 && v != v);
        CHECK(infl__parse_double("-Inf", NULL, &v) == 4 && v < -1e308);
        CHECK(infl__parse_double("1e999", NULL, &v) == 5 && v > 1e308);
        CHECK(infl__parse_double("1e-999", NULL, &v) == 6 && v == 0);
        CHECK(infl__parse_double("12345", "12345" + 3, &v) == 3 && v == 123.0);
        CHECK(infl__parse_double("1,5", NULL, &v) == 1 && v == 1.0);
    }
}

static void test_random_round_trip(void) {
    infl__rng rng;
    int k, bad = 0;
    infl__rng_seed(&rng, 42);
    for (k = 0; k < 200000; k++) {
        double v, back = 0;
        char buf[64];
        uint64_t bits = infl__rng_next(&rng);
        memcpy(&v, &bits, sizeof v);
        if (v != v || isinf(v)) continue;
        infl__format_double(buf, sizeof buf, v);
        infl__parse_double(buf, NULL, &back);
        if (back != v) bad++; /* our own parser reads back what we print */
    }
    CHECK_MSG(bad == 0, "%d values did not round-trip", bad);
}

static void test_fixed_format(void) {
    char buf[64];
    infl__format_fixed(buf, sizeof buf, 1.23456, 3);
    CHECK(strcmp(buf, "1.235") == 0);
    infl__format_fixed(buf, sizeof buf, -0.0001, 3);
    CHECK(strcmp(buf, "0.000") == 0);
    infl__format_fixed(buf, sizeof buf, -12.5, 0);
    CHECK(strcmp(buf, "-13") == 0);
    infl__format_fixed(buf, sizeof buf, 1560.0, 2);
    CHECK(strcmp(buf, "1560.00") == 0);
    infl__format_fixed(buf, sizeof buf, 0.05, 1);
    CHECK(strcmp(buf, "0.1") == 0);
    CHECK(infl__format_fixed(buf, 4, 12345.0, 2) == -1);
}

static void test_numbers_ignore_comma_locale(void) {
    const char *locales[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8"};
    size_t k;
    char buf[64];
    double v = 0;
    for (k = 0; k < sizeof locales / sizeof locales[0]; k++)
        if (setlocale(LC_NUMERIC, locales[k])) break;
    /* whichever locale we got (a comma one if installed), the output uses '.' */
    infl__format_double(buf, sizeof buf, 0.5);
    CHECK(strcmp(buf, "0.5") == 0);
    infl__format_fixed(buf, sizeof buf, 2.25, 2);
    CHECK(strcmp(buf, "2.25") == 0);
    CHECK(infl__parse_double("2.75", NULL, &v) == 4 && v == 2.75);
    setlocale(LC_NUMERIC, "C");
}

static void test_text_buffer_and_files(void) {
    infl_ctx *ctx = NULL;
    infl__buf b;
    char path[256], *data = NULL;
    size_t size = 0;
    CHECK_OK(infl_ctx_create(&ctx, NULL));
    infl__buf_init(&b, ctx);
    infl__buf_puts(&b, "v ");
    infl__buf_double(&b, 0.1);
    infl__buf_puts(&b, " ");
    infl__buf_fixed(&b, 2.0, 3);
    infl__buf_printf(&b, " %d\n", 7);
    CHECK(strcmp(b.data, "v 0.1 2.000 7\n") == 0);
    infl_test_path(path, sizeof path, "core_buf.txt");
    CHECK_OK(infl__buf_write_file(&b, path));
    CHECK_OK(infl__read_file(ctx, path, 0, &data, &size));
    CHECK(size == b.len && memcmp(data, b.data, size) == 0);
    infl__free(ctx, data);
    CHECK_STATUS(infl__read_file(ctx, path, 4, &data, &size), INFL_ERR_IO);
    CHECK(data == NULL);
    CHECK_STATUS(infl__read_file(ctx, "/nonexistent/file.obj", 0, &data, &size), INFL_ERR_IO);
    CHECK(strstr(infl_ctx_message(ctx), "/nonexistent/file.obj") != NULL);
    CHECK_STATUS(infl__write_file(ctx, "/nonexistent/dir/x.txt", "a", 1), INFL_ERR_IO);
    infl__buf_free(&b);
    infl_ctx_destroy(ctx);
}

static void test_extension(void) {
    char ext[16];
    infl__file_extension("dir.v2/Mesh.OBJ", ext, sizeof ext);
    CHECK(strcmp(ext, "obj") == 0);
    infl__file_extension("dir.v2/mesh", ext, sizeof ext);
    CHECK(strcmp(ext, "") == 0);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_allocator_hooks_see_everything), TEST(test_partial_hooks_rejected),
        TEST(test_status_and_version), TEST(test_messages), TEST(test_progress_cancels),
        TEST(test_thread_pool), TEST(test_parse_double), TEST(test_random_round_trip),
        TEST(test_fixed_format), TEST(test_numbers_ignore_comma_locale),
        TEST(test_text_buffer_and_files), TEST(test_extension),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
