/* tests of core/numbers.c: infl__parse_double is correctly rounded (bit-equal to glibc's
   strtod in the C locale, which is correctly rounded) on random 17-digit and shortest
   representations, midpoints between doubles (exact, just above, just below, normal and
   subnormal), 800-digit inputs, and the famous hard cases. */
#include "../harness.h"
#include "core/core.h"
#include <float.h>

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* parses text with ours and strtod; counts and shows mismatches */
static int check_text(const char *text, int *shown) {
    double ours = -12345.0, ref = strtod(text, NULL);
    size_t n = infl__parse_double(text, NULL, &ours);
    if (n != strlen(text) || !same_bits(ours, ref)) {
        if ((*shown)++ < 5)
            fprintf(stderr, "    '%.80s%s' (%zu chars): ours %.17g (consumed %zu), strtod %.17g\n", text,
                    strlen(text) > 80 ? "..." : "", strlen(text), ours, n, ref);
        return 1;
    }
    return 0;
}

static double random_double(infl__rng *rng) {
    for (;;) {
        uint64_t bits = infl__rng_next(rng);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v)) return v;
    }
}

static void test_random_17_digits(void) {
    infl__rng rng;
    int k, bad = 0, shown = 0;
    char buf[64];
    infl__rng_seed(&rng, 2024);
    for (k = 0; k < 1000000; k++) {
        snprintf(buf, sizeof buf, "%.17g", random_double(&rng));
        bad += check_text(buf, &shown);
    }
    CHECK_MSG(bad == 0, "%d of 10^6 %%.17g texts differ from strtod", bad);
}

static void test_random_shortest(void) {
    infl__rng rng;
    int k, bad = 0, shown = 0;
    char buf[64];
    infl__rng_seed(&rng, 77);
    for (k = 0; k < 1000000; k++) {
        double v = random_double(&rng);
        if (k % 2) v = ldexp((double)(infl__rng_next(&rng) >> 11), -(int)(infl__rng_next(&rng) % 80)); /* "nice" numbers too */
        infl__format_double(buf, sizeof buf, v);
        bad += check_text(buf, &shown);
    }
    CHECK_MSG(bad == 0, "%d of 10^6 shortest texts differ from strtod", bad);
}

/* decimal digits of random magnitudes, 1..25 digits, exponents over the whole range */
static void test_random_decimal_texts(void) {
    infl__rng rng;
    int k, bad = 0, shown = 0;
    char buf[128];
    infl__rng_seed(&rng, 5);
    for (k = 0; k < 300000; k++) {
        int digits = 1 + (int)(infl__rng_next(&rng) % 25), i, len = 0;
        for (i = 0; i < digits; i++) {
            buf[len++] = (char)('0' + infl__rng_next(&rng) % 10);
            if (i == 0 && digits > 1) buf[len++] = '.';
        }
        snprintf(buf + len, sizeof buf - (size_t)len, "e%d", (int)(infl__rng_next(&rng) % 660) - 345);
        bad += check_text(buf, &shown);
    }
    CHECK_MSG(bad == 0, "%d random decimal texts differ from strtod", bad);
}

/* the midpoint between x and the next double, exactly (long double holds it: 54 bits) */
static void midpoint_texts(double x, int *bad, int *shown) {
    static char buf[1400];
    long double mid = ((long double)x + (long double)nextafter(x, INFINITY)) / 2;
    char *e;
    int len = snprintf(buf, sizeof buf, "%.1100Le", mid); /* glibc prints the exact value */
    if (len <= 0 || (size_t)len >= sizeof buf) return;
    *bad += check_text(buf, shown);                       /* exact tie: to even */
    e = strchr(buf, 'e');
    if (!e) return;
    {
        /* just above: a 1 in the last mantissa digit (beyond the 800 digits we keep) */
        char *last = e - 1;
        char save = *last;
        *last = '1';
        *bad += check_text(buf, shown);
        *last = save;
    }
    {
        /* just below: drop digits after 30 significant ones when the rest is nonzero */
        static char cut[200];
        const char *p;
        int nonzero = 0;
        for (p = buf + 32; p < e; p++) nonzero |= *p != '0';
        if (nonzero) {
            snprintf(cut, sizeof cut, "%.32s%s", buf, e);
            *bad += check_text(cut, shown);
        }
    }
}

static void test_midpoints(void) {
    infl__rng rng;
    int k, bad = 0, shown = 0;
    infl__rng_seed(&rng, 99);
    for (k = 0; k < 3000; k++) midpoint_texts(fabs(random_double(&rng)), &bad, &shown);
    for (k = 0; k < 1000; k++) /* subnormals and the normal/subnormal border */
        midpoint_texts(ldexp((double)(infl__rng_next(&rng) % (1ull << 52)), -1074), &bad, &shown);
    midpoint_texts(DBL_MIN, &bad, &shown);
    midpoint_texts(nextafter(DBL_MIN, 0), &bad, &shown);
    midpoint_texts(DBL_MAX, &bad, &shown); /* the midpoint to 2^1024: ties to even = infinity */
    midpoint_texts(0.0, &bad, &shown);
    midpoint_texts(1.0, &bad, &shown);
    midpoint_texts(9007199254740992.0, &bad, &shown);
    CHECK_MSG(bad == 0, "%d midpoint texts differ from strtod", bad);
}

static void test_800_digit_inputs(void) {
    static char buf[1000];
    infl__rng rng;
    int k, bad = 0, shown = 0;
    infl__rng_seed(&rng, 800);
    for (k = 0; k < 400; k++) {
        int len = 0, i, n = 700 + (int)(infl__rng_next(&rng) % 150);
        if (k % 3 == 0) buf[len++] = '-';
        for (i = 0; i < n; i++) {
            buf[len++] = (char)('0' + infl__rng_next(&rng) % 10);
            if (i == 0) buf[len++] = '.';
        }
        snprintf(buf + len, sizeof buf - (size_t)len, "e%d", (int)(infl__rng_next(&rng) % 640) - 325);
        bad += check_text(buf, &shown);
    }
    /* 0.000...0001234... with 760 leading zeros: subnormal territory and below */
    for (k = 300; k < 360; k++) {
        int len, i;
        len = snprintf(buf, sizeof buf, "0.");
        for (i = 0; i < k; i++) buf[len++] = '0';
        for (i = 0; i < 400; i++) buf[len++] = (char)('1' + i % 9);
        buf[len] = 0;
        bad += check_text(buf, &shown);
    }
    CHECK_MSG(bad == 0, "%d long texts differ from strtod", bad);
}

static void test_hard_cases(void) {
    static const char *texts[] = {
        "9007199254740993", "9007199254740995", "9007199254740993.0000000000000000000001",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "2.2250738585072014e-308",
        "4.9406564584124654e-324", "2.4703282292062327e-324", "2.4703282292062328e-324",
        "2.47032822920623272088e-324", "7.4109846876186982e-324", "1.7976931348623157e308",
        "1.7976931348623158e308", "1.7976931348623159e308", "1.797693134862315807e308", "1.797693134862315708e308",
        "0.1", "0.3", "1e23", "8.589973e9", "3.4028234663852886e38", "1.00000000000000011102230246251565404236316680908203125",
        "1.00000000000000011102230246251565404236316680908203124", "1.00000000000000011102230246251565404236316680908203126",
        "123456789012345678901234567890", "1e-400", "1e400", "0.0000000000000000000000000000000000000001e40",
        "179769313486231580793728971405303415079934132710037826936173778980444968292764750946649017977587207096330286416692887910946555547851940402630657488671505820681908902000708383676273854845817711531764475730270069855571366959622842914819860834936475292719074168444365510704342711559699508093042880177904174497791.9999999999999999999999999999999999999999999999999999999999999999999999",
        "179769313486231580793728971405303415079934132710037826936173778980444968292764750946649017977587207096330286416692887910946555547851940402630657488671505820681908902000708383676273854845817711531764475730270069855571366959622842914819860834936475292719074168444365510704342711559699508093042880177904174497792",
    };
    size_t k;
    int bad = 0, shown = 0;
    for (k = 0; k < sizeof texts / sizeof texts[0]; k++) bad += check_text(texts[k], &shown);
    CHECK_MSG(bad == 0, "%d hard cases differ from strtod", bad);
    {
        double v = 0;
        CHECK(infl__parse_double("9007199254740993", NULL, &v) == 16 && v == 9007199254740992.0);
        CHECK(infl__parse_double("1.5e3x", NULL, &v) == 5 && v == 1500.0);
        CHECK(infl__parse_double("123456789", "123456789" + 4, &v) == 4 && v == 1234.0);
        CHECK(infl__parse_double("-0.0", NULL, &v) == 4 && v == 0 && signbit(v));
    }
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_random_17_digits), TEST(test_random_shortest), TEST(test_random_decimal_texts),
        TEST(test_midpoints), TEST(test_800_digit_inputs), TEST(test_hard_cases),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
