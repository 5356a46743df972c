/* tests of the sparse matrices: triplet assembly, fixed-pattern re-assembly,
   mat-vec, Matrix Market read/write and its error messages. */
#include "../harness.h"
#include "linalg/linalg.h"
#include "linalg/sparse.h"

static infl_ctx *sp_ctx(void) {
    infl_ctx *ctx = NULL;
    return infl_ctx_create(&ctx, NULL) == INFL_OK ? ctx : NULL;
}

static void test_triplets_sum_duplicates_and_sort(void) {
    infl_ctx *ctx = sp_ctx();
    int32_t r[] = {2, 0, 2, 1, 0, 2};
    int32_t c[] = {0, 0, 0, 1, 2, 2};
    double v[] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
    infl_sparse a;
    REQUIRE(ctx);
    CHECK_OK(infl_sparse_from_triplets(ctx, 3, 3, 6, r, c, v, 0, &a));
    CHECK(a.col_ptr[3] == 5);
    CHECK(a.row_index[0] == 0 && a.row_index[1] == 2); /* sorted in the column */
    CHECK(a.values[0] == 2.0 && a.values[1] == 4.0);  /* 1 + 3 summed */
    CHECK(a.row_index[3] == 0 && a.values[3] == 5.0);
    infl_sparse_free(ctx, &a);
    /* symmetric: (0,2) goes to (2,0) and sums with the other two */
    CHECK_OK(infl_sparse_from_triplets(ctx, 3, 3, 6, r, c, v, 1, &a));
    CHECK(a.symmetric == 1);
    CHECK(a.col_ptr[1] == 2);
    CHECK(a.row_index[1] == 2 && a.values[1] == 9.0);
    CHECK(a.col_ptr[3] == 4);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

static void test_triplets_reject_out_of_range(void) {
    infl_ctx *ctx = sp_ctx();
    int32_t r[] = {0, 3}, c[] = {0, 1};
    double v[] = {1, 1};
    infl_sparse a;
    REQUIRE(ctx);
    CHECK_STATUS(infl_sparse_from_triplets(ctx, 3, 3, 2, r, c, v, 0, &a), INFL_ERR_OUT_OF_BOUNDS);
    CHECK(a.col_ptr == NULL);
    CHECK(strstr(infl_ctx_message(ctx), "triplet 1") != NULL);
    CHECK_STATUS(infl_sparse_from_triplets(ctx, 3, 2, 0, r, c, v, 1, &a), INFL_ERR_INVALID_ARGUMENT);
    infl_ctx_destroy(ctx);
}

/* the slot map reproduces from_triplets for new values, and matvec matches a
   dense product of the symmetric completion */
static void test_pattern_assemble_and_matvec(void) {
    infl_ctx *ctx = sp_ctx();
    infl__rng rng;
    int32_t n = 40, m = 300, k, i, j;
    int32_t *r = malloc(sizeof(int32_t) * (size_t)m), *c = malloc(sizeof(int32_t) * (size_t)m);
    double *v = malloc(sizeof(double) * (size_t)m), dense[40 * 40], x[40], y[40], y2[40];
    int64_t *slot = malloc(sizeof(int64_t) * (size_t)m);
    infl_sparse a, b;
    int sym;
    REQUIRE(ctx);
    infl__rng_seed(&rng, 1);
    for (sym = 0; sym < 2; sym++) {
        for (k = 0; k < m; k++) {
            r[k] = (int32_t)(infl__rng_next(&rng) % (uint64_t)n);
            c[k] = (int32_t)(infl__rng_next(&rng) % (uint64_t)n);
            v[k] = infl__rng_normal(&rng);
        }
        CHECK_OK(infl_sparse_pattern_from_triplets(ctx, n, n, m, r, c, sym, &a, slot));
        infl_sparse_assemble(&a, m, slot, v);
        CHECK_OK(infl_sparse_from_triplets(ctx, n, n, m, r, c, v, sym, &b));
        REQUIRE(a.col_ptr[n] == b.col_ptr[n]);
        for (k = 0; k < (int32_t)a.col_ptr[n]; k++) {
            CHECK(a.row_index[k] == b.row_index[k]);
            CHECK_NEAR(a.values[k], b.values[k], 1e-15);
        }
        /* re-assembly with other values replaces the old ones */
        for (k = 0; k < m; k++) v[k] *= 2.0;
        infl_sparse_assemble(&a, m, slot, v);
        for (k = 0; k < (int32_t)a.col_ptr[n]; k++) CHECK_NEAR(a.values[k], 2.0 * b.values[k], 1e-14);
        memset(dense, 0, sizeof dense);
        for (k = 0; k < m; k++) {
            int32_t rr = r[k], cc = c[k];
            if (sym) {
                dense[cc * n + rr] += v[k];
                if (rr != cc) dense[rr * n + cc] += v[k];
            } else dense[cc * n + rr] += v[k];
        }
        for (i = 0; i < n; i++) x[i] = infl__rng_normal(&rng);
        infl_sparse_matvec(&a, x, y);
        for (i = 0; i < n; i++) {
            y2[i] = 0.0;
            for (j = 0; j < n; j++) y2[i] += dense[j * n + i] * x[j];
            CHECK_NEAR(y[i], y2[i], 1e-12);
        }
        infl_sparse_free(ctx, &a);
        infl_sparse_free(ctx, &b);
    }
    free(r); free(c); free(v); free(slot);
    infl_ctx_destroy(ctx);
}

static int write_text(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    if (!f) return 0;
    fputs(text, f);
    fclose(f);
    return 1;
}

static void test_mtx_roundtrip(void) {
    infl_ctx *ctx = sp_ctx();
    char path[512];
    int32_t r[] = {0, 1, 2, 2, 1}, c[] = {0, 0, 1, 2, 1};
    double v[] = {4.0, -1.0 / 3.0, 1e-300, 3.5e10, 2.0};
    infl_sparse a, b;
    int sym;
    REQUIRE(ctx);
    infl_test_path(path, sizeof path, "roundtrip.mtx");
    for (sym = 0; sym < 2; sym++) {
        int64_t k;
        CHECK_OK(infl_sparse_from_triplets(ctx, 3, 3, 5, r, c, v, sym, &a));
        CHECK_OK(infl_sparse_write_mtx(ctx, path, &a));
        CHECK_OK(infl_sparse_read_mtx(ctx, path, &b));
        CHECK(b.symmetric == sym);
        REQUIRE(b.col_ptr && b.col_ptr[3] == a.col_ptr[3]);
        for (k = 0; k < a.col_ptr[3]; k++) {
            CHECK(a.row_index[k] == b.row_index[k]);
            CHECK(a.values[k] == b.values[k]); /* round-trip text */
        }
        infl_sparse_free(ctx, &a);
        infl_sparse_free(ctx, &b);
    }
    infl_ctx_destroy(ctx);
}

static void test_mtx_pattern_integer_upper_and_comments(void) {
    infl_ctx *ctx = sp_ctx();
    char path[512];
    infl_sparse a;
    REQUIRE(ctx);
    infl_test_path(path, sizeof path, "pattern.mtx");
    REQUIRE(write_text(path, "%%MatrixMarket matrix coordinate pattern symmetric\n% a comment\n\n3 3 3\n1 1\n1 3\n% mid\n3 3\n"));
    CHECK_OK(infl_sparse_read_mtx(ctx, path, &a));
    CHECK(a.symmetric == 1 && a.col_ptr[3] == 3);
    CHECK(a.row_index[1] == 2 && a.values[1] == 1.0); /* upper entry stored as lower */
    infl_sparse_free(ctx, &a);
    REQUIRE(write_text(path, "%%MatrixMarket MATRIX Coordinate Integer General\r\n2 2 2\r\n1 1 7\r\n2 1 -3\r\n"));
    CHECK_OK(infl_sparse_read_mtx(ctx, path, &a));
    CHECK(a.symmetric == 0 && a.values[0] == 7.0 && a.values[1] == -3.0);
    infl_sparse_free(ctx, &a);
    infl_ctx_destroy(ctx);
}

static void check_parse_error(infl_ctx *ctx, const char *text, infl_status want, const char *needle) {
    char path[512];
    infl_sparse a;
    infl_test_path(path, sizeof path, "bad.mtx");
    REQUIRE(write_text(path, text));
    CHECK_STATUS(infl_sparse_read_mtx(ctx, path, &a), want);
    CHECK(a.col_ptr == NULL);
    CHECK_MSG(strstr(infl_ctx_message(ctx), needle) != NULL, "message '%s' lacks '%s'", infl_ctx_message(ctx), needle);
}

static void test_mtx_errors_name_the_line(void) {
    infl_ctx *ctx = sp_ctx();
    REQUIRE(ctx);
    check_parse_error(ctx, "hello\n", INFL_ERR_PARSE, ":1:");
    check_parse_error(ctx, "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n", INFL_ERR_UNSUPPORTED, "coordinate");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate complex general\n", INFL_ERR_UNSUPPORTED, "complex");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n% c\n2 x 2\n", INFL_ERR_PARSE, ":3:");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1.0\n1 2 oops\n", INFL_ERR_PARSE, ":4:");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1.0\n3 1 1.0\n", INFL_ERR_PARSE, ":4:");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1.0\n2 2 1\n", INFL_ERR_PARSE, "2 of 3");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1.0\n2 2 1\n", INFL_ERR_PARSE, ":4:");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real symmetric\n2 3 0\n", INFL_ERR_PARSE, ":2:");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 999999999\n1 1 1\n", INFL_ERR_PARSE, "999999999");
    check_parse_error(ctx, "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1.0 5\n", INFL_ERR_PARSE, ":3:");
    {
        infl_sparse a;
        CHECK_STATUS(infl_sparse_read_mtx(ctx, "/nonexistent/dir/x.mtx", &a), INFL_ERR_IO);
    }
    infl_ctx_destroy(ctx);
}

static const infl_test TESTS[] = {
    TEST(test_triplets_sum_duplicates_and_sort),
    TEST(test_triplets_reject_out_of_range),
    TEST(test_pattern_assemble_and_matvec),
    TEST(test_mtx_roundtrip),
    TEST(test_mtx_pattern_integer_upper_and_comments),
    TEST(test_mtx_errors_name_the_line),
};

int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
