/* bench_mesh2d — 2D constrained Delaunay and quality refinement.
 *
 *   build/bench_mesh2d                 all cases (JSON lines)
 *   build/bench_mesh2d --case NAME     one case: dt_random_1e5, dt_random_1e6, square_hole_q20/q30/q33_a4e-6,
 *                                      square_hole_q30_a1e-6, square_hole_h0.003, square_hole_h0.0014
 *   build/bench_mesh2d --quality F.msh min / mean minimum angle of a Gmsh ASCII .msh (v2 or v4) triangle mesh
 *   build/bench_mesh2d --square-hole THETA AREA H NAME   one custom run of the square_hole geometry
 *   build/bench_mesh2d --geo F.geo H   write the square-with-hole geometry as a Gmsh .geo with size H
 *
 * Geometry "square_hole": unit square with a circular hole of radius 0.25 at the centre,
 * 400 segments (as in shared notes kernels-reference §d.3). "h" cases use a uniform target
 * edge length (max edge length h; the curves resampled at h), the same size field Gmsh
 * gets in bench/mesh2d_peer.sh. Times: best of 3, wall and process CPU (the machine is shared). */
#include "../inflatable.h"
#include "../inflatable_impl/geom/geom.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NSEG 400

static double cpu_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void square_hole_curves(infl_curve_set *cs, infl_curve *c, double *sq, double *circ) {
    int i;
    sq[0] = 0; sq[1] = 0; sq[2] = 1; sq[3] = 0; sq[4] = 1; sq[5] = 1; sq[6] = 0; sq[7] = 1;
    for (i = 0; i < NSEG; i++) {
        double a = 6.283185307179586 * i / NSEG;
        circ[2 * i] = 0.5 + 0.25 * cos(a);
        circ[2 * i + 1] = 0.5 + 0.25 * sin(a);
    }
    c[0].kind = INFL_CURVE_OUTLINE; c[0].closed = 1; c[0].num_points = 4; c[0].points = sq;
    c[1].kind = INFL_CURVE_HOLE; c[1].closed = 1; c[1].num_points = NSEG; c[1].points = circ;
    cs->num_curves = 2;
    cs->curves = c;
}

static int run_sheet(const char *name, double theta, double area, double h) {
    infl_ctx *ctx = NULL;
    infl_curve_set cs;
    infl_curve c[2];
    double sq[8], circ[2 * NSEG], w0, c0, w, cpu;
    infl_sheet_mesh_opts o;
    infl_sheet_mesh_info info;
    infl_mesh m;
    infl_status st;
    infl_ctx_config cfg;
    int rep;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg)) return 1;
    square_hole_curves(&cs, c, sq, circ);
    infl_sheet_mesh_defaults(&o);
    o.min_angle_deg = theta;
    o.max_area = area;
    o.max_edge_length = h;
    w = cpu = 1e300;
    for (rep = 0; rep < 3; rep++) { /* best of 3 (shared machine) */
        double wr, cr;
        if (rep) infl_mesh_free(ctx, &m);
        w0 = infl__seconds();
        c0 = cpu_seconds();
        st = infl_sheet_mesh_ex(ctx, &cs, &o, &m, &info);
        wr = infl__seconds() - w0;
        cr = cpu_seconds() - c0;
        if (wr < w) w = wr;
        if (cr < cpu) cpu = cr;
        if (st) break;
    }
    if (st) {
        fprintf(stderr, "%s: %s\n", name, infl_ctx_message(ctx));
        infl_ctx_destroy(ctx);
        return 1;
    }
    printf("{\"bench\":\"mesh2d\",\"case\":\"%s\",\"n\":%d,\"triangles\":%d,\"vertices\":%d,\"min_angle_req\":%g,"
           "\"max_area\":%g,\"h\":%g,\"seconds\":%.4f,\"cpu_seconds\":%.4f,\"mtri_per_s\":%.3f,\"mtri_per_cpu_s\":%.3f,"
           "\"min_angle\":%.3f,\"mean_min_angle\":%.3f,\"steiner\":%lld}\n",
           name, m.num_triangles, m.num_triangles, m.num_vertices, theta, area, h, w, cpu, m.num_triangles / w / 1e6,
           m.num_triangles / cpu / 1e6, info.min_angle_deg, info.mean_min_angle_deg, (long long)info.steiner);
    fflush(stdout);
    infl_mesh_free(ctx, &m);
    infl_ctx_destroy(ctx);
    return 0;
}

static int run_dt(const char *name, int n) {
    infl_ctx *ctx = NULL;
    infl__rng rng;
    double *pts = (double *)malloc(sizeof(double) * 2 * (size_t)n), w0, c0, w, cpu;
    infl__pslg in;
    infl__cdt c;
    int i, rep;
    int32_t t, nt = 0;
    if (!pts || infl_ctx_create(&ctx, NULL)) return 1;
    infl__rng_seed(&rng, 1);
    for (i = 0; i < 2 * n; i++) pts[i] = infl__rng_uniform(&rng);
    memset(&in, 0, sizeof in);
    memset(&c, 0, sizeof c);
    in.num_points = n;
    in.points = pts;
    w = cpu = 1e300;
    for (rep = 0; rep < 3; rep++) { /* best of 3 (shared machine) */
        double wr, cr;
        if (rep) infl__cdt_free(&c);
        memset(&c, 0, sizeof c);
        w0 = infl__seconds();
        c0 = cpu_seconds();
        if (infl__cdt_build(ctx, &in, &c)) { fprintf(stderr, "%s: %s\n", name, infl_ctx_message(ctx)); return 1; }
        wr = infl__seconds() - w0;
        cr = cpu_seconds() - c0;
        if (wr < w) w = wr;
        if (cr < cpu) cpu = cr;
    }
    for (t = 0; t < c.nt; t++) nt += !c.tdead[t];
    printf("{\"bench\":\"mesh2d\",\"case\":\"%s\",\"n\":%d,\"triangles\":%d,\"seconds\":%.4f,\"cpu_seconds\":%.4f,"
           "\"mtri_per_s\":%.3f,\"mtri_per_cpu_s\":%.3f,\"triangle16_dc_seconds\":%s}\n",
           name, n, nt, w, cpu, nt / w / 1e6, nt / cpu / 1e6, n == 1000000 ? "1.25" : n == 100000 ? "0.115" : "null");
    fflush(stdout);
    infl__cdt_free(&c);
    free(pts);
    infl_ctx_destroy(ctx);
    return 0;
}

/* min / mean minimum angle of a Gmsh ASCII mesh (triangles only) */
static int quality(const char *path) {
    FILE *f = fopen(path, "r");
    char line[4096];
    double *xy = NULL, mn = 180, sum = 0;
    long nnodes = 0, ntri = 0, maxtag = 0;
    int section = 0, v4 = 0;
    long *tagmap = NULL;
    if (!f) { fprintf(stderr, "cannot open %s\n", path); return 1; }
    /* first pass: nodes */
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "$MeshFormat", 11)) { if (fgets(line, sizeof line, f)) v4 = atof(line) >= 4.0; continue; }
        if (!strncmp(line, "$Nodes", 6)) { section = 1; break; }
    }
    if (section != 1) { fclose(f); return 1; }
    if (!v4) {
        long i, n;
        if (!fgets(line, sizeof line, f)) return 1;
        n = atol(line);
        xy = (double *)malloc(sizeof(double) * 2 * (size_t)(n + 1));
        tagmap = (long *)calloc((size_t)(n * 4 + 16), sizeof(long));
        for (i = 0; i < n && fgets(line, sizeof line, f); i++) {
            long tag;
            double x, y, z;
            if (sscanf(line, "%ld %lf %lf %lf", &tag, &x, &y, &z) != 4) break;
            if (tag < n * 4 + 16) tagmap[tag] = i;
            xy[2 * i] = x; xy[2 * i + 1] = y;
        }
        nnodes = n;
        maxtag = n * 4 + 16;
    } else {
        long blocks, total, mint, maxt, b, k = 0;
        if (!fgets(line, sizeof line, f)) return 1;
        sscanf(line, "%ld %ld %ld %ld", &blocks, &total, &mint, &maxt);
        xy = (double *)malloc(sizeof(double) * 2 * (size_t)(total + 1));
        tagmap = (long *)calloc((size_t)(maxt + 2), sizeof(long));
        maxtag = maxt + 2;
        for (b = 0; b < blocks; b++) {
            long dim, ent, par, nb, i;
            long *tags;
            if (!fgets(line, sizeof line, f)) break;
            sscanf(line, "%ld %ld %ld %ld", &dim, &ent, &par, &nb);
            tags = (long *)malloc(sizeof(long) * (size_t)(nb + 1));
            for (i = 0; i < nb && fgets(line, sizeof line, f); i++) tags[i] = atol(line);
            for (i = 0; i < nb && fgets(line, sizeof line, f); i++) {
                double x, y, z;
                sscanf(line, "%lf %lf %lf", &x, &y, &z);
                xy[2 * k] = x; xy[2 * k + 1] = y;
                if (tags[i] < maxtag) tagmap[tags[i]] = k;
                k++;
            }
            free(tags);
        }
        nnodes = k;
    }
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "$Elements", 9)) break;
    if (!v4) {
        long n, i;
        if (!fgets(line, sizeof line, f)) return 1;
        n = atol(line);
        for (i = 0; i < n && fgets(line, sizeof line, f); i++) {
            long tag, type, ntags, a[16];
            int off = 0, cnt, j;
            char *p = line;
            if (sscanf(p, "%ld %ld %ld%n", &tag, &type, &ntags, &off) != 3 || type != 2) continue;
            p += off;
            for (j = 0; j < ntags; j++) { strtol(p, &p, 10); }
            for (cnt = 0; cnt < 3; cnt++) a[cnt] = strtol(p, &p, 10);
            {
                const double *A = xy + 2 * tagmap[a[0]], *B = xy + 2 * tagmap[a[1]], *C = xy + 2 * tagmap[a[2]];
                double ang = infl__tri_min_angle_deg(A, B, C);
                if (ang < mn) mn = ang;
                sum += ang;
                ntri++;
            }
        }
    } else {
        long blocks, b;
        if (!fgets(line, sizeof line, f)) return 1;
        blocks = atol(line);
        for (b = 0; b < blocks; b++) {
            long dim, ent, type, nb, i;
            if (!fgets(line, sizeof line, f)) break;
            sscanf(line, "%ld %ld %ld %ld", &dim, &ent, &type, &nb);
            for (i = 0; i < nb && fgets(line, sizeof line, f); i++) {
                long tag, a0, a1, a2;
                if (type != 2) continue;
                if (sscanf(line, "%ld %ld %ld %ld", &tag, &a0, &a1, &a2) != 4) continue;
                if (a0 >= maxtag || a1 >= maxtag || a2 >= maxtag) continue;
                {
                    const double *A = xy + 2 * tagmap[a0], *B = xy + 2 * tagmap[a1], *C = xy + 2 * tagmap[a2];
                    double ang = infl__tri_min_angle_deg(A, B, C);
                    if (ang < mn) mn = ang;
                    sum += ang;
                    ntri++;
                }
            }
        }
    }
    fclose(f);
    printf("{\"file\":\"%s\",\"nodes\":%ld,\"triangles\":%ld,\"min_angle\":%.3f,\"mean_min_angle\":%.3f}\n", path, nnodes, ntri,
           ntri ? mn : 0, ntri ? sum / (double)ntri : 0);
    free(xy);
    free(tagmap);
    return 0;
}

static int write_geo(const char *path, double h) {
    FILE *f = fopen(path, "w");
    int i;
    if (!f) return 1;
    fprintf(f, "// unit square with a circular hole r = 0.25, %d segments (bench_mesh2d square_hole)\n", NSEG);
    fprintf(f, "h = %.17g;\n", h);
    fprintf(f, "Point(1) = {0, 0, 0, h};\nPoint(2) = {1, 0, 0, h};\nPoint(3) = {1, 1, 0, h};\nPoint(4) = {0, 1, 0, h};\n");
    fprintf(f, "Line(1) = {1, 2};\nLine(2) = {2, 3};\nLine(3) = {3, 4};\nLine(4) = {4, 1};\n");
    for (i = 0; i < NSEG; i++) {
        double a = 6.283185307179586 * i / NSEG;
        fprintf(f, "Point(%d) = {%.17g, %.17g, 0, h};\n", 10 + i, 0.5 + 0.25 * cos(a), 0.5 + 0.25 * sin(a));
    }
    for (i = 0; i < NSEG; i++) fprintf(f, "Line(%d) = {%d, %d};\n", 10 + i, 10 + i, 10 + (i + 1) % NSEG);
    fprintf(f, "Curve Loop(1) = {1, 2, 3, 4};\nCurve Loop(2) = {");
    for (i = 0; i < NSEG; i++) fprintf(f, "%s%d", i ? ", " : "", 10 + i);
    fprintf(f, "};\nPlane Surface(1) = {1, 2};\n");
    fprintf(f, "Mesh.CharacteristicLengthMin = h;\nMesh.CharacteristicLengthMax = h;\n");
    fprintf(f, "Mesh.CharacteristicLengthFromPoints = 1;\nMesh.CharacteristicLengthExtendFromBoundary = 1;\n");
    fclose(f);
    return 0;
}

int main(int argc, char **argv) {
    const char *only = NULL;
    int rc = 0;
    if (argc >= 3 && !strcmp(argv[1], "--quality")) return quality(argv[2]);
    if (argc >= 4 && !strcmp(argv[1], "--geo")) return write_geo(argv[2], atof(argv[3]));
    if (argc >= 3 && !strcmp(argv[1], "--case")) only = argv[2];
    if (argc >= 6 && !strcmp(argv[1], "--square-hole")) return run_sheet(argv[5], atof(argv[2]), atof(argv[3]), atof(argv[4]));
#define CASE(name, call) if (!only || !strcmp(only, name)) rc |= call
    CASE("dt_random_1e5", run_dt("dt_random_1e5", 100000));
    CASE("dt_random_1e6", run_dt("dt_random_1e6", 1000000));
    CASE("square_hole_q20_a4e-6", run_sheet("square_hole_q20_a4e-6", 20, 4e-6, 0));
    CASE("square_hole_q30_a4e-6", run_sheet("square_hole_q30_a4e-6", 30, 4e-6, 0));
    CASE("square_hole_q33_a4e-6", run_sheet("square_hole_q33_a4e-6", 33, 4e-6, 0));
    CASE("square_hole_q30_a1e-6", run_sheet("square_hole_q30_a1e-6", 30, 1e-6, 0));
    CASE("square_hole_h0.003", run_sheet("square_hole_h0.003", 28, 0, 0.003));
    CASE("square_hole_h0.0014", run_sheet("square_hole_h0.0014", 28, 0, 0.0014));
    return rc;
}
