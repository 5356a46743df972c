/* bench_bvh — closest-point queries on meshes of 1e3 .. 1e6 triangles (query cost should
   grow like log n), and OBJ / PLY reading and writing of the largest mesh.
   Usage: bench_bvh [--max N] [--queries Q] [--tmp DIR]. One JSON object per line. */
#include "inflatable.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* process CPU time: the machine may be shared, and CPU time is what the code costs */
static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double height(double x, double y) { return 0.1 * sin(9 * x) * cos(7 * y); }

static double next_uniform(uint64_t *state) { /* xorshift64 */
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    return (double)(*state >> 11) / 9007199254740992.0;
}

/* bumpy height field on a k x k grid: 2 k^2 triangles in [0,1]^2 x [-0.1, 0.1] */
static int make_mesh(infl_ctx *ctx, int k, infl_mesh *m) {
    int i, j, w = k + 1, f = 0;
    memset(m, 0, sizeof *m);
    m->num_vertices = w * w;
    m->num_triangles = 2 * k * k;
    m->vertices = (double *)infl_malloc(ctx, sizeof(double) * 3 * (size_t)m->num_vertices);
    m->triangles = (int32_t *)infl_malloc(ctx, sizeof(int32_t) * 3 * (size_t)m->num_triangles);
    if (!m->vertices || !m->triangles) return 0;
    for (j = 0; j < w; j++)
        for (i = 0; i < w; i++) {
            double x = (double)i / k, y = (double)j / k, *p = m->vertices + 3 * ((size_t)j * w + i);
            p[0] = x;
            p[1] = y;
            p[2] = height(x, y);
        }
    for (j = 0; j < k; j++)
        for (i = 0; i < k; i++) {
            int32_t a = j * w + i, *t = m->triangles + 6 * (size_t)f++;
            t[0] = a; t[1] = a + 1; t[2] = a + w + 1;
            t[3] = a; t[4] = a + w + 1; t[5] = a + w;
        }
    return 1;
}

int main(int argc, char **argv) {
    infl_ctx *ctx = NULL;
    long max_tris = 1000000, queries = 200000, q;
    const char *tmp = "/tmp";
    int a, k;
    double prev_query_us[2] = {0, 0};
    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--max") == 0 && a + 1 < argc) max_tris = atol(argv[++a]);
        else if (strcmp(argv[a], "--queries") == 0 && a + 1 < argc) queries = atol(argv[++a]);
        else if (strcmp(argv[a], "--tmp") == 0 && a + 1 < argc) tmp = argv[++a];
        else {
            fprintf(stderr, "usage: bench_bvh [--max N] [--queries Q] [--tmp DIR]\n");
            return 2;
        }
    }
    if (infl_ctx_create(&ctx, NULL) != INFL_OK) return 1;
    for (k = 1; k <= 6; k++) {
        long target = 1;
        int grid, e;
        infl_mesh m;
        infl_mesh_bvh *bvh = NULL;
        double t0, build_s, query_s, checksum = 0;
        uint64_t state = 12345;
        for (e = 0; e < k; e++) target *= 10;
        (void)checksum;
        if (target < 1000) continue;
        if (target > max_tris) break;
        grid = (int)floor(sqrt((double)target / 2.0) + 0.5);
        if (!make_mesh(ctx, grid, &m)) return 1;
        t0 = now();
        if (infl_mesh_bvh_build(ctx, &m, &bvh) != INFL_OK) {
            fprintf(stderr, "%s\n", infl_ctx_message(ctx));
            return 1;
        }
        build_s = now() - t0;
        {
            /* near: within two edge lengths of the surface (cost ~ log n); box: anywhere in the
               bounding box grown by 10% (far points see a patch of the surface, cost ~ sqrt n) */
            static const char *cases[] = {"near_surface", "bounding_box"};
            int c;
            for (c = 0; c < 2; c++) {
                double h = 1.0 / grid;
                checksum = 0;
                t0 = now();
                for (q = 0; q < queries; q++) {
                    double p[3];
                    infl_closest_point cp;
                    if (c == 0) {
                        p[0] = next_uniform(&state);
                        p[1] = next_uniform(&state);
                        p[2] = height(p[0], p[1]) + 2 * h * (2 * next_uniform(&state) - 1);
                    } else {
                        p[0] = -0.1 + 1.2 * next_uniform(&state);
                        p[1] = -0.1 + 1.2 * next_uniform(&state);
                        p[2] = -0.3 + 0.6 * next_uniform(&state);
                    }
                    infl_mesh_bvh_closest(bvh, p, &cp);
                    checksum += cp.distance;
                }
                query_s = now() - t0;
                printf("{\"bench\": \"bvh\", \"case\": \"%s\", \"n\": %d, \"vertices\": %d, \"build_cpu_s\": %.4f, "
                       "\"queries\": %ld, \"query_cpu_us\": %.4f, \"query_us_over_log2n\": %.5f, \"ratio_to_previous_size\": %.3f, "
                       "\"mean_distance\": %.6g}\n",
                       cases[c], m.num_triangles, m.num_vertices, build_s, queries, 1e6 * query_s / (double)queries,
                       1e6 * query_s / (double)queries / log2((double)m.num_triangles),
                       prev_query_us[c] > 0 ? 1e6 * query_s / (double)queries / prev_query_us[c] : 0.0, checksum / (double)queries);
                fflush(stdout);
                prev_query_us[c] = 1e6 * query_s / (double)queries;
            }
        }
        infl_mesh_bvh_free(ctx, bvh);
        if (target == max_tris || k == 6) { /* file formats on the largest mesh */
            static const char *exts[] = {"obj", "ply"};
            int x;
            for (x = 0; x < 2; x++) {
                char path[1024];
                infl_mesh back;
                double write_s, read_s;
                FILE *f;
                long bytes = 0;
                snprintf(path, sizeof path, "%s/infl_bench_bvh.%s", tmp, exts[x]);
                t0 = now();
                if (infl_mesh_write(ctx, path, &m) != INFL_OK) {
                    fprintf(stderr, "%s\n", infl_ctx_message(ctx));
                    return 1;
                }
                write_s = now() - t0;
                t0 = now();
                if (infl_mesh_read(ctx, path, &back) != INFL_OK) {
                    fprintf(stderr, "%s\n", infl_ctx_message(ctx));
                    return 1;
                }
                read_s = now() - t0;
                f = fopen(path, "rb");
                if (f) {
                    fseek(f, 0, SEEK_END);
                    bytes = ftell(f);
                    fclose(f);
                }
                printf("{\"bench\": \"mesh_io\", \"case\": \"%s_ascii\", \"n\": %d, \"vertices\": %d, \"bytes\": %ld, "
                       "\"write_cpu_s\": %.3f, \"read_cpu_s\": %.3f, \"read_mb_s\": %.1f, \"same\": %s}\n",
                       exts[x], m.num_triangles, m.num_vertices, bytes, write_s, read_s, (double)bytes / 1e6 / read_s,
                       back.num_triangles == m.num_triangles &&
                               memcmp(back.vertices, m.vertices, sizeof(double) * 3 * (size_t)m.num_vertices) == 0
                           ? "true"
                           : "false");
                fflush(stdout);
                infl_mesh_free(ctx, &back);
                remove(path);
            }
        }
        infl_mesh_free(ctx, &m);
    }
    infl_ctx_destroy(ctx);
    return 0;
}
