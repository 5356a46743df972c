/* core — decimal numbers in and out, independent of the C locale (a comma
   locale must not change a G-code, OBJ or JSON file). */
#include "core.h"
#include <float.h>
#include <math.h>
#include <string.h>

static int infl__lower(int c) { return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c; }

/* case-insensitive prefix match of word at p (bounded by end) */
static size_t infl__match_word(const char *p, const char *end, const char *word) {
    size_t i = 0;
    for (; word[i]; i++) {
        if ((end && p + i >= end) || !p[i] || infl__lower((unsigned char)p[i]) != word[i]) return 0;
    }
    return i;
}

/* 10^e for 0 <= e <= 4951 in long double by binary powers (exact for e <= 27). */
static long double infl__pow10l(int e) {
    static const long double powers[] = {1e1L, 1e2L, 1e4L, 1e8L, 1e16L, 1e32L, 1e64L,
                                          1e128L, 1e256L, 1e512L, 1e1024L, 1e2048L, 1e4096L};
    long double r = 1.0L;
    int k = 0;
    unsigned u = (unsigned)(e < 0 ? -e : e);
    while (u && k < 13) {
        if (u & 1u) r *= powers[k];
        u >>= 1;
        k++;
    }
    return r;
}

/* ---- big integers for the exact comparison (little-endian 32-bit limbs). 4200 bits are
   the most the comparison below needs (800 digits times 2^1462); 320 limbs leave room. */
#define INFL__BIG_LIMBS 320
typedef struct infl__big {
    int n;
    uint32_t limb[INFL__BIG_LIMBS];
} infl__big;

static void infl__big_set(infl__big *a, uint64_t v) {
    a->n = 0;
    while (v) {
        a->limb[a->n++] = (uint32_t)v;
        v >>= 32;
    }
}

/* a = a * m + add; returns 0 on overflow of the fixed size */
static int infl__big_muladd(infl__big *a, uint32_t m, uint32_t add) {
    uint64_t carry = add;
    int i;
    for (i = 0; i < a->n; i++) {
        uint64_t t = (uint64_t)a->limb[i] * m + carry;
        a->limb[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry) {
        if (a->n >= INFL__BIG_LIMBS) return 0;
        a->limb[a->n++] = (uint32_t)carry;
    }
    return 1;
}

static int infl__big_mul_pow5(infl__big *a, int e) {
    static const uint32_t pow5[] = {1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u, 390625u, 1953125u,
                                    9765625u, 48828125u, 244140625u, 1220703125u};
    while (e >= 13) {
        if (!infl__big_muladd(a, pow5[13], 0)) return 0;
        e -= 13;
    }
    return e ? infl__big_muladd(a, pow5[e], 0) : 1;
}

static int infl__big_shl(infl__big *a, int bits) {
    int words = bits / 32, shift = bits % 32, i;
    if (a->n == 0 || bits == 0) return 1;
    if (a->n + words + 1 > INFL__BIG_LIMBS) return 0;
    a->limb[a->n] = 0;
    for (i = a->n; i >= 0; i--) {
        uint32_t hi = a->limb[i] << shift, lo = (shift && i > 0) ? a->limb[i - 1] >> (32 - shift) : 0;
        a->limb[i + words] = hi | lo;
    }
    for (i = 0; i < words; i++) a->limb[i] = 0;
    a->n += words + 1;
    while (a->n > 0 && a->limb[a->n - 1] == 0) a->n--;
    return 1;
}

static int infl__big_cmp(const infl__big *a, const infl__big *b) {
    int i;
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (i = a->n - 1; i >= 0; i--)
        if (a->limb[i] != b->limb[i]) return a->limb[i] < b->limb[i] ? -1 : 1;
    return 0;
}

/* The decimal number of the digits in [begin, end) (one '.' allowed) times 10^exp10_text,
   compared exactly with the midpoint (2m + 1) 2^(k-1) of m 2^k and (m + 1) 2^k; returns the
   correctly rounded m (or m + 1), ties to even. At most 800 significant digits are used;
   any nonzero digit after them acts as a trailing 1 (the midpoints of doubles have fewer
   than 770 significant digits, so this never changes the comparison). */
static uint64_t infl__bigcomp(const char *begin, const char *end, long exp10_text, uint64_t m, int k) {
    infl__big lhs, rhs;
    const char *p;
    int taken = 0, started = 0, sticky = 0, after_point = 0, cmp, ok = 1;
    long e = exp10_text;
    lhs.n = 0;
    for (p = begin; p < end; p++) {
        int d;
        if (*p == '.') { after_point = 1; continue; }
        d = *p - '0';
        if (!started && d == 0) {
            if (after_point) e--;
            continue;
        }
        started = 1;
        if (taken < 800) {
            ok &= infl__big_muladd(&lhs, 10, (uint32_t)d);
            taken++;
            if (after_point) e--;
        } else {
            if (d) sticky = 1;
            if (!after_point) e++;
        }
    }
    if (sticky) {
        ok &= infl__big_muladd(&lhs, 10, 1);
        e--;
    }
    /* lhs * 10^e  vs  (2m + 1) * 2^(k-1) */
    infl__big_set(&rhs, 2 * m + 1);
    {
        long two_l = e, two_r = (long)k - 1;
        if (e > 0) ok &= infl__big_mul_pow5(&lhs, (int)e);
        else if (e < 0) ok &= infl__big_mul_pow5(&rhs, (int)-e);
        if (two_l > two_r) ok &= infl__big_shl(&lhs, (int)(two_l - two_r));
        else if (two_r > two_l) ok &= infl__big_shl(&rhs, (int)(two_r - two_l));
    }
    if (!ok) return m; /* cannot happen within the ranges the caller passes */
    cmp = infl__big_cmp(&lhs, &rhs);
    if (cmp > 0 || (cmp == 0 && (m & 1))) return m + 1;
    return m;
}

size_t infl__parse_double(const char *s, const char *end, double *out) {
    static const double exact[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char *p = s, *digits_begin, *digits_end;
    int negative = 0, digits = 0, significant = 0, truncated = 0;
    uint64_t mantissa = 0;
    long exp10 = 0, exp_text = 0;
    double value;
#define INFL__AT_END(q) ((end && (q) >= end) || !*(q))
    if (INFL__AT_END(p)) return 0;
    if (*p == '+' || *p == '-') {
        negative = (*p == '-');
        p++;
    }
    if (!INFL__AT_END(p) && (*p == 'i' || *p == 'I' || *p == 'n' || *p == 'N')) {
        size_t n;
        if ((n = infl__match_word(p, end, "infinity")) || (n = infl__match_word(p, end, "inf"))) {
            *out = negative ? -HUGE_VAL : HUGE_VAL;
            return (size_t)(p - s) + n;
        }
        if ((n = infl__match_word(p, end, "nan"))) {
            *out = NAN;
            return (size_t)(p - s) + n;
        }
        return 0;
    }
    digits_begin = p;
    while (!INFL__AT_END(p) && *p >= '0' && *p <= '9') {
        digits++;
        if (mantissa == 0 && *p == '0') { p++; continue; }
        if (significant < 19) {
            mantissa = mantissa * 10u + (uint64_t)(*p - '0');
            significant++;
        } else {
            if (*p != '0') truncated = 1;
            exp10++;
        }
        p++;
    }
    if (!INFL__AT_END(p) && *p == '.') {
        p++;
        while (!INFL__AT_END(p) && *p >= '0' && *p <= '9') {
            digits++;
            if (mantissa == 0 && *p == '0') { exp10--; p++; continue; }
            if (significant < 19) {
                mantissa = mantissa * 10u + (uint64_t)(*p - '0');
                significant++;
                exp10--;
            } else if (*p != '0') {
                truncated = 1;
            }
            p++;
        }
    }
    if (digits == 0) return 0;
    digits_end = p;
    if (!INFL__AT_END(p) && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int eneg = 0;
        long e = 0;
        if (!INFL__AT_END(q) && (*q == '+' || *q == '-')) {
            eneg = (*q == '-');
            q++;
        }
        if (!INFL__AT_END(q) && *q >= '0' && *q <= '9') {
            while (!INFL__AT_END(q) && *q >= '0' && *q <= '9') {
                if (e < 100000) e = e * 10 + (*q - '0');
                q++;
            }
            exp_text = eneg ? -e : e;
            exp10 += exp_text;
            p = q;
        }
    }
#undef INFL__AT_END
    if (mantissa == 0) {
        value = 0.0;
    } else if (!truncated && mantissa <= (1ull << 53) && exp10 >= -22 && exp10 <= 22) {
        /* exact operands, one rounding: correctly rounded */
        value = (double)mantissa;
        value = exp10 < 0 ? value / exact[-exp10] : value * exact[exp10];
    } else if (exp10 + significant > 310) {
        value = HUGE_VAL;
    } else if (exp10 + significant < -330) {
        value = 0.0;
    } else {
        /* approximation in long double with an error bound; only when it falls too
           close to a midpoint between two doubles is the exact comparison needed */
        long double v = (long double)mantissa, r, frac, slack;
        int e2, q;
        int units = 2 + (exp10 > 27 || exp10 < -27 ? 40 : 0) + (truncated ? 40 : 0); /* bound in 2^-64, doubled */
        v = exp10 < 0 ? v / infl__pow10l((int)-exp10) : v * infl__pow10l((int)exp10);
        frexpl(v, &e2);
        q = e2 - 53;
        if (q < -1074) q = -1074;
        r = ldexpl(v, -q);
        frac = r - floorl(r);
        slack = r * (long double)units * 0x1p-64L;
        if (LDBL_MANT_DIG >= 64 && fabsl(frac - 0.5L) > slack) {
            value = (double)v;
        } else {
            uint64_t m = (uint64_t)floorl(r);
            m = infl__bigcomp(digits_begin, digits_end, exp_text, m, q);
            value = ldexp((double)m, q);
        }
    }
    *out = negative ? -value : value;
    return (size_t)(p - s);
}

size_t infl__parse_int64(const char *s, const char *end, int64_t *out) {
    const char *p = s;
    int negative = 0;
    uint64_t v = 0;
    size_t n = 0;
    if ((end && p >= end) || !*p) return 0;
    if (*p == '+' || *p == '-') {
        negative = (*p == '-');
        p++;
    }
    while (!((end && p >= end) || !*p) && *p >= '0' && *p <= '9') {
        if (v > (uint64_t)INT64_MAX / 10u) return 0;
        v = v * 10u + (uint64_t)(*p - '0');
        if (v > (uint64_t)INT64_MAX + (uint64_t)negative) return 0;
        p++;
        n++;
    }
    if (n == 0) return 0;
    *out = negative ? (int64_t)(0 - v) : (int64_t)v;
    return (size_t)(p - s);
}

/* Replace whatever decimal separator the C locale put into a printf result by '.'. */
static int infl__normalize_decimal(char *buf) {
    char *r = buf, *w = buf;
    int seen_point = 0;
    for (; *r; r++) {
        char c = *r;
        if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == 'e' || c == 'E' || c == 'n' ||
            c == 'a' || c == 'i' || c == 'f') {
            *w++ = c;
        } else if (!seen_point) {
            *w++ = '.';
            seen_point = 1;
            /* skip further bytes of a multi-byte separator */
            while (r[1] && !((r[1] >= '0' && r[1] <= '9') || r[1] == 'e' || r[1] == 'E')) r++;
        }
    }
    *w = 0;
    return (int)(w - buf);
}

int infl__format_double(char *buf, size_t cap, double value) {
    char tmp[64];
    int precision, len = 0;
    if (value != value) { len = snprintf(tmp, sizeof tmp, "nan"); }
    else if (isinf(value)) { len = snprintf(tmp, sizeof tmp, value < 0 ? "-inf" : "inf"); }
    else if (value == 0) { len = snprintf(tmp, sizeof tmp, signbit(value) ? "-0" : "0"); }
    else {
        for (precision = 15; precision <= 17; precision++) {
            double back = 0;
            snprintf(tmp, sizeof tmp, "%.*g", precision, value);
            len = infl__normalize_decimal(tmp);
            infl__parse_double(tmp, NULL, &back);
            if (back == value) break;
        }
    }
    if ((size_t)len + 1 > cap) {
        if (cap) buf[0] = 0;
        return -1;
    }
    memcpy(buf, tmp, (size_t)len + 1);
    return len;
}

int infl__format_fixed(char *buf, size_t cap, double value, int decimals) {
    char tmp[400];
    int len;
    if (decimals < 0) decimals = 0;
    if (decimals > 12) decimals = 12;
    if (value != value || isinf(value)) return infl__format_double(buf, cap, value);
    {
        double scale = 1.0, scaled;
        int i;
        for (i = 0; i < decimals; i++) scale *= 10.0;
        scaled = value * scale;
        if (fabs(scaled) < 9.0e18) {
            long long q = llround(scaled);
            unsigned long long a = (unsigned long long)(q < 0 ? -q : q);
            unsigned long long ip, fp, s = (unsigned long long)scale;
            char digits[32];
            ip = a / s;
            fp = a % s;
            len = snprintf(tmp, sizeof tmp, "%s%llu", q < 0 ? "-" : "", ip);
            if (decimals > 0) {
                snprintf(digits, sizeof digits, "%0*llu", decimals, fp);
                len += snprintf(tmp + len, sizeof tmp - (size_t)len, ".%s", digits);
            }
        } else {
            snprintf(tmp, sizeof tmp, "%.*f", decimals, value);
            len = infl__normalize_decimal(tmp);
        }
    }
    if ((size_t)len + 1 > cap) {
        if (cap) buf[0] = 0;
        return -1;
    }
    memcpy(buf, tmp, (size_t)len + 1);
    return len;
}

int infl_format_double(char *buf, size_t cap, double value) { return infl__format_double(buf, cap, value); }
size_t infl_parse_double(const char *text, double *out) { return text && out ? infl__parse_double(text, NULL, out) : 0; }
