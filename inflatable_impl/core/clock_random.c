/* core — monotonic clock and a small deterministic random generator
   (xoshiro256** seeded by splitmix64; Blackman & Vigna 2018). */
#include "core.h"
#include <math.h>
#include <time.h>

double infl__seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t infl__splitmix(uint64_t *x) {
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void infl__rng_seed(infl__rng *r, uint64_t seed) {
    int i;
    for (i = 0; i < 4; i++) r->s[i] = infl__splitmix(&seed);
}

static uint64_t infl__rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t infl__rng_next(infl__rng *r) {
    uint64_t *s = r->s;
    uint64_t result = infl__rotl(s[1] * 5u, 7) * 9u;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = infl__rotl(s[3], 45);
    return result;
}

double infl__rng_uniform(infl__rng *r) { return (double)(infl__rng_next(r) >> 11) * (1.0 / 9007199254740992.0); }

double infl__rng_normal(infl__rng *r) {
    double u1 = infl__rng_uniform(r), u2 = infl__rng_uniform(r);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
