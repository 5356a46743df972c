/* The project's own test harness (no framework).
 *
 *   static void test_something(void) { CHECK(x == 1); CHECK_NEAR(a, b, 1e-12); }
 *   ...
 *   static const infl_test TESTS[] = { TEST(test_something), ... };
 *   int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
 *
 * A test fails when any check in it fails (the rest of the test still runs unless
 * REQUIRE is used). `prog FILTER` runs the tests whose name contains FILTER. The
 * last line is "N passed, N failed" (tests/run_tests.sh adds up all programs). */
#ifndef INFL_TEST_HARNESS_H
#define INFL_TEST_HARNESS_H
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>

typedef struct infl_test {
    const char *name;
    void (*fn)(void);
} infl_test;

#define TEST(fn) { #fn, fn }
#define TEST_COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int infl_test_failures_ = 0;
static jmp_buf infl_test_abort_;

static inline void infl_test_fail_(const char *file, int line, const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "    %s:%d: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    infl_test_failures_++;
}

#define CHECK(cond) \
    do { if (!(cond)) infl_test_fail_(__FILE__, __LINE__, "check failed: %s", #cond); } while (0)
#define CHECK_MSG(cond, ...) \
    do { if (!(cond)) infl_test_fail_(__FILE__, __LINE__, __VA_ARGS__); } while (0)
#define REQUIRE(cond) \
    do { if (!(cond)) { infl_test_fail_(__FILE__, __LINE__, "required: %s", #cond); longjmp(infl_test_abort_, 1); } } while (0)
#define CHECK_NEAR(a, b, tol) \
    do { double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol); \
         if (!(fabs(a_ - b_) <= t_)) infl_test_fail_(__FILE__, __LINE__, "%s = %.17g, %s = %.17g, |diff| %.3g > %.3g", \
             #a, a_, #b, b_, fabs(a_ - b_), t_); } while (0)
/* relative: |a-b| <= tol * max(|a|,|b|,1e-300) */
#define CHECK_REL(a, b, tol) \
    do { double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol); \
         double s_ = fabs(a_) > fabs(b_) ? fabs(a_) : fabs(b_); \
         if (!(fabs(a_ - b_) <= t_ * (s_ > 1e-300 ? s_ : 1e-300))) infl_test_fail_(__FILE__, __LINE__, \
             "%s = %.17g, %s = %.17g, rel diff %.3g > %.3g", #a, a_, #b, b_, fabs(a_ - b_) / (s_ > 1e-300 ? s_ : 1e-300), t_); } while (0)
#define CHECK_STATUS(expr, expected) \
    do { int s_ = (int)(expr); if (s_ != (int)(expected)) infl_test_fail_(__FILE__, __LINE__, \
         "%s returned %d (%s), expected %s", #expr, s_, infl_status_string((infl_status)s_), #expected); } while (0)
#define CHECK_OK(expr) CHECK_STATUS(expr, INFL_OK)

/* A scratch directory for tests that write files: build/test-tmp/<prog> */
static const char *infl_test_tmpdir_ = "build/test-tmp";
static inline void infl_test_path(char *out, size_t cap, const char *name) {
    snprintf(out, cap, "%s/%s", infl_test_tmpdir_, name);
}

static inline int infl_test_main(int argc, char **argv, const infl_test *tests, int count) {
    const char *filter = argc > 1 ? argv[1] : NULL;
    volatile int passed = 0, failed = 0, i;
    const char *tmp = getenv("INFL_TEST_TMP");
    if (tmp && *tmp) infl_test_tmpdir_ = tmp;
    else { mkdir("build", 0777); mkdir(infl_test_tmpdir_, 0777); }
    for (i = 0; i < count; i++) {
        struct timespec t0, t1;
        double secs;
        if (filter && !strstr(tests[i].name, filter)) continue;
        infl_test_failures_ = 0;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        if (setjmp(infl_test_abort_) == 0) tests[i].fn();
        clock_gettime(CLOCK_MONOTONIC, &t1);
        secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        if (infl_test_failures_ == 0) {
            passed++;
            printf("  ok    %-50s %8.3fs\n", tests[i].name, secs);
        } else {
            failed++;
            printf("  FAIL  %-50s %8.3fs (%d checks)\n", tests[i].name, secs, infl_test_failures_);
        }
        fflush(stdout);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
#endif
