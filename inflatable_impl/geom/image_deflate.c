/* geom — the checksums and the compressor PNG needs, written from the format
   specifications: CRC-32 (ISO 3309, PNG spec §5.5; reflected polynomial 0xEDB88320),
   Adler-32 (RFC 1950 §8.2), zlib stream (RFC 1950) holding either stored deflate
   blocks or one fixed-Huffman block (RFC 1951 §3.2.5-3.2.6) with greedy LZ77 matches
   from a hash chain over a 32 KiB window. No dependency. */
#include "geom_image.h"
#include <string.h>

uint32_t infl__png_crc32(uint32_t crc, const uint8_t *data, size_t n) {
    size_t k;
    int b;
    crc = ~crc;
    for (k = 0; k < n; k++) {
        crc ^= data[k];
        for (b = 0; b < 8; b++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

uint32_t infl__png_adler32(uint32_t adler, const uint8_t *data, size_t n) {
    uint32_t a = adler & 0xffffu, b = adler >> 16;
    while (n > 0) {
        size_t chunk = n < 5552 ? n : 5552, k; /* 5552: largest run without uint32 overflow (zlib's NMAX) */
        for (k = 0; k < chunk; k++) {
            a += data[k];
            b += a;
        }
        a %= 65521u;
        b %= 65521u;
        data += chunk;
        n -= chunk;
    }
    return (b << 16) | a;
}

typedef struct infl__deflate_out {
    infl__buf buf;
    uint32_t bits; /* pending bits, LSB first */
    int nbits;
} infl__deflate_out;

static void infl__deflate_bits(infl__deflate_out *o, uint32_t value, int n) {
    o->bits |= value << o->nbits;
    o->nbits += n;
    while (o->nbits >= 8) {
        char c = (char)(o->bits & 0xffu);
        infl__buf_append(&o->buf, &c, 1);
        o->bits >>= 8;
        o->nbits -= 8;
    }
}

/* Huffman codes are sent most significant bit first: reverse before packing. */
static void infl__deflate_code(infl__deflate_out *o, uint32_t code, int len) {
    uint32_t r = 0;
    int k;
    for (k = 0; k < len; k++) r |= ((code >> k) & 1u) << (len - 1 - k);
    infl__deflate_bits(o, r, len);
}

/* Fixed literal/length code of RFC 1951 §3.2.6. */
static void infl__deflate_litlen(infl__deflate_out *o, int sym) {
    if (sym < 144) infl__deflate_code(o, (uint32_t)(0x30 + sym), 8);
    else if (sym < 256) infl__deflate_code(o, (uint32_t)(0x190 + sym - 144), 9);
    else if (sym < 280) infl__deflate_code(o, (uint32_t)(sym - 256), 7);
    else infl__deflate_code(o, (uint32_t)(0xC0 + sym - 280), 8);
}

static const uint16_t infl__deflate_len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                     31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t infl__deflate_len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t infl__deflate_dist_base[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                                      33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                                      1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
static const uint8_t infl__deflate_dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

static void infl__deflate_match(infl__deflate_out *o, int len, int dist) {
    int c = 28, d = 29;
    while (infl__deflate_len_base[c] > len) c--;
    infl__deflate_litlen(o, 257 + c);
    infl__deflate_bits(o, (uint32_t)(len - infl__deflate_len_base[c]), infl__deflate_len_extra[c]);
    while (infl__deflate_dist_base[d] > dist) d--;
    infl__deflate_code(o, (uint32_t)d, 5);
    infl__deflate_bits(o, (uint32_t)(dist - infl__deflate_dist_base[d]), infl__deflate_dist_extra[d]);
}

#define INFL__DEFLATE_WINDOW 32768
#define INFL__DEFLATE_HASH_BITS 15
#define INFL__DEFLATE_MAX_CHAIN 48

static infl_status infl__deflate_fixed(infl_ctx *ctx, const uint8_t *data, size_t n, infl__deflate_out *o) {
    int32_t *head = INFL__NEW(ctx, int32_t, (size_t)1 << INFL__DEFLATE_HASH_BITS);
    int32_t *prev = INFL__NEW(ctx, int32_t, INFL__DEFLATE_WINDOW);
    size_t i = 0, k;
    if (!head || !prev) {
        infl__free(ctx, head);
        infl__free(ctx, prev);
        return infl__no_memory(ctx, "deflate tables");
    }
    for (k = 0; k < ((size_t)1 << INFL__DEFLATE_HASH_BITS); k++) head[k] = -1;
    infl__deflate_bits(o, 1u, 1); /* BFINAL */
    infl__deflate_bits(o, 1u, 2); /* BTYPE 01: fixed Huffman */
    while (i < n) {
        int best_len = 0, best_dist = 0;
        if (i + 2 < n) {
            uint32_t h = ((uint32_t)data[i] * 506832829u ^ (uint32_t)data[i + 1] * 2654435761u ^ (uint32_t)data[i + 2]) &
                         ((1u << INFL__DEFLATE_HASH_BITS) - 1u);
            int32_t cand = head[h];
            int chain = 0;
            size_t max_len = n - i < 258 ? n - i : 258;
            while (cand >= 0 && chain++ < INFL__DEFLATE_MAX_CHAIN) {
                size_t dist = i - (size_t)cand, l = 0;
                if (dist > INFL__DEFLATE_WINDOW) break;
                while (l < max_len && data[(size_t)cand + l] == data[i + l]) l++;
                if ((int)l > best_len) {
                    best_len = (int)l;
                    best_dist = (int)dist;
                    if (l == max_len) break;
                }
                {
                    int32_t nxt = prev[(size_t)cand % INFL__DEFLATE_WINDOW];
                    if (nxt >= cand) break; /* slot overwritten by a newer position */
                    cand = nxt;
                }
            }
            /* insert position i (and, after a match, the positions it covers) */
            {
                size_t end = best_len >= 3 ? i + (size_t)best_len : i + 1, p;
                for (p = i; p < end && p + 2 < n; p++) {
                    uint32_t hp = ((uint32_t)data[p] * 506832829u ^ (uint32_t)data[p + 1] * 2654435761u ^
                                   (uint32_t)data[p + 2]) &
                                  ((1u << INFL__DEFLATE_HASH_BITS) - 1u);
                    prev[p % INFL__DEFLATE_WINDOW] = head[hp];
                    head[hp] = (int32_t)p;
                }
            }
        }
        if (best_len >= 3) {
            infl__deflate_match(o, best_len, best_dist);
            i += (size_t)best_len;
        } else {
            infl__deflate_litlen(o, data[i]);
            i++;
        }
    }
    infl__deflate_litlen(o, 256); /* end of block */
    if (o->nbits > 0) infl__deflate_bits(o, 0u, 8 - o->nbits);
    infl__free(ctx, head);
    infl__free(ctx, prev);
    return INFL_OK;
}

infl_status infl__zlib_compress(infl_ctx *ctx, const uint8_t *data, size_t n, int compression, uint8_t **out,
                                size_t *out_size) {
    infl__deflate_out o;
    uint32_t adler = infl__png_adler32(1u, data, n);
    uint8_t trailer[4];
    *out = NULL;
    *out_size = 0;
    if (n > ((size_t)1 << 31)) return infl__error(ctx, INFL_ERR_INVALID_ARGUMENT, "zlib: %zu bytes is too large", n);
    memset(&o, 0, sizeof o);
    infl__buf_init(&o.buf, ctx);
    {
        /* CMF 0x78 (deflate, 32K window); FLG makes CMF*256+FLG a multiple of 31 */
        char hdr[2] = {(char)0x78, (char)0x01};
        infl__buf_append(&o.buf, hdr, 2);
    }
    if (compression <= 0) {
        size_t pos = 0;
        do {
            size_t len = n - pos < 65535 ? n - pos : 65535;
            uint8_t h[5];
            h[0] = (uint8_t)(pos + len >= n ? 1 : 0); /* BFINAL, BTYPE 00; byte aligned */
            h[1] = (uint8_t)(len & 0xffu);
            h[2] = (uint8_t)(len >> 8);
            h[3] = (uint8_t)(~len & 0xffu);
            h[4] = (uint8_t)((~len >> 8) & 0xffu);
            infl__buf_append(&o.buf, (const char *)h, 5);
            if (len) infl__buf_append(&o.buf, (const char *)data + pos, len);
            pos += len;
        } while (pos < n);
    } else {
        infl_status st = infl__deflate_fixed(ctx, data, n, &o);
        if (st != INFL_OK) {
            infl__buf_free(&o.buf);
            return st;
        }
    }
    trailer[0] = (uint8_t)(adler >> 24);
    trailer[1] = (uint8_t)(adler >> 16);
    trailer[2] = (uint8_t)(adler >> 8);
    trailer[3] = (uint8_t)adler;
    infl__buf_append(&o.buf, (const char *)trailer, 4);
    if (o.buf.failed) {
        infl__buf_free(&o.buf);
        return infl__no_memory(ctx, "zlib stream");
    }
    *out = (uint8_t *)o.buf.data;
    *out_size = o.buf.len;
    return INFL_OK;
}
