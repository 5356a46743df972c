/* G-code: our programs parsed back by an independent mini-interpreter that checks every
   rule of DESIGN §5 (units, absolute, plane, feed mode, laser off on every rapid, on
   only while welding at the welding feed and power, every point inside the bed, M2
   at the end with the laser off, lines <= 80 ASCII characters), the weld and travel
   lengths against the toolpath's statistics, byte-identical output (repeat, file vs
   callback, comma locale), and LinuxCNC's rs274 interpreter on every dialect. */
#include "../harness.h"
#include "fab/fab.h"
#include <locale.h>
#include <ctype.h>

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

typedef struct set_builder {
    infl_curve_set set;
    int cap;
} set_builder;

static void add_curve(set_builder *b, int kind, int closed, const double *xy, int n) {
    infl_curve *c;
    if (b->set.num_curves == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 16;
        b->set.curves = realloc(b->set.curves, sizeof(infl_curve) * (size_t)b->cap);
    }
    c = &b->set.curves[b->set.num_curves++];
    c->kind = kind;
    c->closed = closed;
    c->num_points = n;
    c->points = malloc(sizeof(double) * 2 * (size_t)n);
    memcpy(c->points, xy, sizeof(double) * 2 * (size_t)n);
}

static void free_set(set_builder *b) {
    int k;
    for (k = 0; k < b->set.num_curves; k++) free(b->set.curves[k].points);
    free(b->set.curves);
    memset(b, 0, sizeof *b);
}

/* a sheet: outline 600 x 400 (mm), two holes, wavy fusing curves, dashes (teardrops) */
static void sample_sheet(set_builder *b, uint64_t seed) {
    double xy[2 * 200];
    infl__rng rng;
    int k, j;
    infl__rng_seed(&rng, seed);
    {
        double o[8] = {0, 0, 600, 0, 600, 400, 0, 400};
        add_curve(b, INFL_CURVE_OUTLINE, 1, o, 4);
    }
    for (k = 0; k < 2; k++) {
        for (j = 0; j < 40; j++) {
            xy[2 * j] = 150 + 300 * k + 30 * cos(6.283185307179586 * j / 40);
            xy[2 * j + 1] = 300 + 20 * sin(6.283185307179586 * j / 40);
        }
        add_curve(b, INFL_CURVE_HOLE, 1, xy, 40);
    }
    for (k = 0; k < 8; k++) {
        for (j = 0; j < 100; j++) {
            xy[2 * j] = 20 + 5.6 * j;
            xy[2 * j + 1] = 30 + 25 * k + 6 * sin(0.1 * j + k);
        }
        add_curve(b, INFL_CURVE_FUSE, 0, xy, 100);
    }
    for (k = 0; k < 40; k++) {
        double x = 30 + 540 * infl__rng_uniform(&rng), y = 240 + 20 * infl__rng_uniform(&rng);
        double d[4] = {x, y, x + 15, y + 3};
        add_curve(b, INFL_CURVE_FUSE, 0, d, 2);
    }
}

#include "gcode_check.h"

static int append_bytes(void *user, const void *data, size_t size) {
    infl__buf *b = (infl__buf *)user;
    infl__buf_append(b, (const char *)data, size);
    return b->failed;
}

static char *read_text(const char *path) {
    FILE *f = fopen(path, "rb");
    long n;
    char *s;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    s = malloc((size_t)n + 1);
    if (fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

static void run_checker(const infl_toolpath *tp, const char *text) {
    gcheck c;
    memset(&c, 0, sizeof c);
    c.dialect = tp->opts.dialect;
    c.expect_s = infl__fab_s_value(&tp->opts);
    c.expect_f = tp->opts.feed_mm_min;
    c.bed_w = tp->opts.bed_width_mm;
    c.bed_h = tp->opts.bed_height_mm;
    c.margin = tp->opts.margin_mm;
    c.air = tp->opts.air_assist;
    check_program(&c, text);
    CHECK(c.errors == 0);
    CHECK(c.g0 == tp->num_paths + 1);
    /* coordinates rounded to 1e-3 mm: each move is off by at most 1.5e-3 mm */
    CHECK_NEAR(c.weld, tp->weld_length_mm, 1.5e-3 * (c.g1 + 1));
    CHECK_NEAR(c.travel, tp->travel_length_mm, 1.5e-3 * (c.g0 + 1));
    CHECK(c.x == 0.0 && c.y == 0.0);
}

static void test_rules_every_dialect(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    int dialect;
    REQUIRE(ctx);
    sample_sheet(&b, 3);
    for (dialect = 0; dialect < 3; dialect++) {
        infl_toolpath_opts o;
        infl_toolpath tp;
        infl__buf mem;
        char path[512], *file;
        infl_toolpath_defaults(&o);
        o.dialect = dialect;
        o.air_assist = dialect == 1;
        o.power_w = dialect == 2 ? 9.0 : 18.0;
        CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
        CHECK(tp.num_teardrops > 0);
        infl__buf_init(&mem, ctx);
        CHECK_OK(infl_toolpath_write_gcode_to(ctx, &tp, append_bytes, &mem));
        snprintf(path, sizeof path, "gcode_rules_%d.gcode", dialect);
        {
            char full[600];
            infl_test_path(full, sizeof full, path);
            CHECK_OK(infl_toolpath_write_gcode(ctx, full, &tp));
            file = read_text(full);
        }
        REQUIRE(file && mem.data);
        CHECK(strcmp(file, mem.data) == 0);
        run_checker(&tp, mem.data);
        if (dialect == 0) CHECK(strstr(mem.data, "$32=1") != NULL && strstr(mem.data, "\nM4 S1000\n") != NULL);
        if (dialect == 1) CHECK(strstr(mem.data, "(inflatable") == mem.data && strstr(mem.data, "\nM3 S1000\n") != NULL);
        if (dialect == 2) CHECK(strstr(mem.data, "\nM3 S128\n") != NULL); /* 9 W of 18 W on 0..255, whole steps */
        free(file);
        infl__buf_free(&mem);
        infl_toolpath_free(ctx, &tp);
    }
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_byte_identical(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath t1, t2;
    infl__buf m1, m2, m3;
    REQUIRE(ctx);
    sample_sheet(&b, 11);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &t1));
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &t2));
    infl__buf_init(&m1, ctx);
    infl__buf_init(&m2, ctx);
    infl__buf_init(&m3, ctx);
    CHECK_OK(infl_toolpath_write_gcode_to(ctx, &t1, append_bytes, &m1));
    CHECK_OK(infl_toolpath_write_gcode_to(ctx, &t2, append_bytes, &m2));
    REQUIRE(m1.data && m2.data);
    CHECK(m1.len == m2.len && memcmp(m1.data, m2.data, m1.len) == 0);
    /* a comma locale changes nothing */
    if (setlocale(LC_ALL, "de_DE.UTF-8") || setlocale(LC_ALL, "de_DE.utf8") || setlocale(LC_ALL, "fr_FR.UTF-8")) {
        CHECK_OK(infl_toolpath_write_gcode_to(ctx, &t1, append_bytes, &m3));
        REQUIRE(m3.data);
        CHECK(m3.len == m1.len && memcmp(m3.data, m1.data, m1.len) == 0);
        setlocale(LC_ALL, "C");
    } else {
        printf("    note: no comma locale installed; locale check skipped\n");
    }
    infl__buf_free(&m1);
    infl__buf_free(&m2);
    infl__buf_free(&m3);
    infl_toolpath_free(ctx, &t1);
    infl_toolpath_free(ctx, &t2);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static int refuse(void *user, const void *data, size_t size) {
    (void)user; (void)data; (void)size;
    return 1;
}

static void test_outside_bed_fails_before_writing(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    char path[512];
    FILE *f;
    REQUIRE(ctx);
    sample_sheet(&b, 5);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    CHECK_STATUS(infl_toolpath_write_gcode_to(ctx, &tp, refuse, NULL), INFL_ERR_IO);
    tp.paths[2].points[1] = -0.5; /* a caller-edited toolpath off the bed */
    infl_test_path(path, sizeof path, "gcode_outside.gcode");
    remove(path);
    CHECK_STATUS(infl_toolpath_write_gcode(ctx, path, &tp), INFL_ERR_OUT_OF_BOUNDS);
    CHECK(strstr(infl_ctx_message(ctx), "weld 2 point 0") != NULL);
    f = fopen(path, "rb");
    CHECK(f == NULL);
    if (f) fclose(f);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_empty_toolpath(void) {
    infl_ctx *ctx = new_ctx();
    infl_curve_set none = {0, NULL};
    infl_toolpath_opts o;
    infl_toolpath tp;
    infl__buf m;
    REQUIRE(ctx);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &none, &o, &tp));
    CHECK(tp.num_paths == 0 && tp.weld_length_mm == 0 && tp.travel_length_mm == 0);
    infl__buf_init(&m, ctx);
    CHECK_OK(infl_toolpath_write_gcode_to(ctx, &tp, append_bytes, &m));
    REQUIRE(m.data);
    CHECK(strstr(m.data, "\nM2\n") != NULL && strstr(m.data, "\nG1 ") == NULL && strstr(m.data, "\nG0 X0.000 Y0.000\n") != NULL);
    infl__buf_free(&m);
    infl_toolpath_free(ctx, &tp);
    infl_ctx_destroy(ctx);
}

/* ---- LinuxCNC's interpreter */
static int have_rs274(void) {
    if (system("command -v rs274 >/dev/null 2>&1") == 0) return 1;
    if (getenv("CI") && strcmp(getenv("CI"), "true") == 0) {
        CHECK_MSG(0, "rs274 (Debian package linuxcnc-uspace) is missing in CI; .ci/install.d/fab.sh installs it");
    } else {
        printf("    note: rs274 not installed (apt-get install linuxcnc-uspace); LinuxCNC check skipped\n");
    }
    return 0;
}

/* canonical output: no traverse while the spindle (laser) is on, every point in the bed */
static void check_canon(const char *canon, double W, double H, int *feeds, int *traverses) {
    const char *p = canon;
    int on = 0, end = 0;
    *feeds = *traverses = 0;
    while ((p = strstr(p, "N..... ")) != NULL) {
        const char *cmd = p + 7;
        p = cmd;
        if (!strncmp(cmd, "START_SPINDLE", 13)) on = 1;
        else if (!strncmp(cmd, "STOP_SPINDLE_TURNING", 20)) on = 0;
        else if (!strncmp(cmd, "PROGRAM_END", 11)) { end = 1; CHECK(!on); }
        else if (!strncmp(cmd, "STRAIGHT_TRAVERSE(", 18) || !strncmp(cmd, "STRAIGHT_FEED(", 14)) {
            int trav = cmd[9] == 'T';
            double x = 0, y = 0;
            const char *args = strchr(cmd, '(') + 1;
            x = strtod(args, (char **)&args);
            if (*args == ',') args++;
            y = strtod(args, NULL);
            CHECK_MSG(x >= 0 && x <= W && y >= 0 && y <= H, "rs274: point (%g, %g) outside the bed", x, y);
            if (trav) {
                (*traverses)++;
                CHECK_MSG(!on, "rs274: STRAIGHT_TRAVERSE while the laser is on");
            } else {
                (*feeds)++;
                CHECK_MSG(on, "rs274: STRAIGHT_FEED with the laser off");
            }
        } else if (!strncmp(cmd, "ARC_FEED", 8)) {
            CHECK_MSG(0, "rs274: unexpected arc");
        }
    }
    CHECK(end);
}

static void test_linuxcnc_rs274_accepts(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    int dialect;
    REQUIRE(ctx);
    if (!have_rs274()) { infl_ctx_destroy(ctx); return; }
    sample_sheet(&b, 8);
    for (dialect = 0; dialect < 3; dialect++) {
        infl_toolpath_opts o;
        infl_toolpath tp;
        char gpath[512], cpath[512], cmd[1500], name[64], *canon;
        int feeds, traverses, rc;
        infl_toolpath_defaults(&o);
        o.dialect = dialect;
        o.air_assist = dialect == 0;
        CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
        snprintf(name, sizeof name, "rs274_%d.ngc", dialect);
        infl_test_path(gpath, sizeof gpath, name);
        snprintf(name, sizeof name, "rs274_%d.canon", dialect);
        infl_test_path(cpath, sizeof cpath, name);
        CHECK_OK(infl_toolpath_write_gcode(ctx, gpath, &tp));
        snprintf(cmd, sizeof cmd, "rs274 -g %s > %s 2>&1 < /dev/null", gpath, cpath);
        rc = system(cmd);
        canon = read_text(cpath);
        REQUIRE(canon);
        CHECK_MSG(rc == 0, "rs274 rejected %s:\n%.2000s", gpath, canon);
        check_canon(canon, o.bed_width_mm, o.bed_height_mm, &feeds, &traverses);
        CHECK(traverses == tp.num_paths + 1);
        CHECK(feeds > tp.num_paths);
        free(canon);
        infl_toolpath_free(ctx, &tp);
    }
    free_set(&b);
    infl_ctx_destroy(ctx);
}

static void test_frame_program(void) {
    infl_ctx *ctx = new_ctx();
    set_builder b = {{0, NULL}, 0};
    infl_toolpath_opts o;
    infl_toolpath tp;
    infl__buf m;
    gcheck c;
    char path[512], cmd[1200];
    REQUIRE(ctx);
    sample_sheet(&b, 4);
    infl_toolpath_defaults(&o);
    CHECK_OK(infl_toolpath_plan(ctx, &b.set, &o, &tp));
    infl__buf_init(&m, ctx);
    CHECK_OK(infl_toolpath_write_frame_gcode_to(ctx, &tp, append_bytes, &m));
    REQUIRE(m.data);
    memset(&c, 0, sizeof c);
    c.dialect = o.dialect;
    c.expect_s = infl__fab_s_value(&o);
    c.expect_f = o.feed_mm_min;
    c.bed_w = o.bed_width_mm;
    c.bed_h = o.bed_height_mm;
    c.margin = o.margin_mm;
    check_program(&c, m.data);
    CHECK(c.errors == 0);
    CHECK(c.g1 == 0 && c.g0 == 6);
    /* the frame's perimeter plus the legs from and back to home */
    CHECK_NEAR(c.travel, 2 * (tp.bounds_mm[2] - tp.bounds_mm[0] + tp.bounds_mm[3] - tp.bounds_mm[1]) +
                             2 * hypot(tp.bounds_mm[0], tp.bounds_mm[1]), 1e-2);
    CHECK(strstr(m.data, "M3") == NULL && strstr(m.data, "M4") == NULL);
    infl_test_path(path, sizeof path, "frame.ngc");
    CHECK_OK(infl_toolpath_write_frame_gcode(ctx, path, &tp));
    if (system("command -v rs274 >/dev/null 2>&1") == 0) {
        snprintf(cmd, sizeof cmd, "rs274 -g %s > %s.canon 2>&1 < /dev/null", path, path);
        CHECK(system(cmd) == 0);
    }
    infl__buf_free(&m);
    infl_toolpath_free(ctx, &tp);
    free_set(&b);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_rules_every_dialect),
        TEST(test_byte_identical),
        TEST(test_outside_bed_fails_before_writing),
        TEST(test_empty_toolpath),
        TEST(test_linuxcnc_rs274_accepts),
        TEST(test_frame_program),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
