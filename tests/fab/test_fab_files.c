/* SVG and DXF writers (read back: SVG by a small parser here, DXF by python3-ezdxf),
   the toolpath's curves, and the PNG preview (pixels where welds and travel moves
   are; the PNG decoded by python3's zlib). */
#include "../harness.h"
#include "fab/fab.h"

static infl_ctx *new_ctx(void) {
    infl_ctx *ctx = NULL;
    infl_ctx_config cfg;
    infl_ctx_config_defaults(&cfg);
    cfg.num_threads = 1;
    if (infl_ctx_create(&ctx, &cfg) != INFL_OK) return NULL;
    return ctx;
}

static double pts_outline[8] = {0, 0, 300.5, 0, 300.5, 200.25, 0, 200.25};
static double pts_fuse[6] = {10.125, 20.0, 150.0, 33.333333333333336, 290.0, 20.0};
static double pts_hole[8] = {100, 100, 120, 100, 120, 0.1 + 0.2 + 100, 100, 120};
static infl_curve curves3[3];
static infl_curve_set sample_set(void) {
    infl_curve_set s;
    curves3[0].kind = INFL_CURVE_OUTLINE; curves3[0].closed = 1; curves3[0].num_points = 4; curves3[0].points = pts_outline;
    curves3[1].kind = INFL_CURVE_FUSE; curves3[1].closed = 0; curves3[1].num_points = 3; curves3[1].points = pts_fuse;
    curves3[2].kind = INFL_CURVE_HOLE; curves3[2].closed = 1; curves3[2].num_points = 4; curves3[2].points = pts_hole;
    s.num_curves = 3;
    s.curves = curves3;
    return s;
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

static int append_bytes(void *user, const void *data, size_t size) {
    infl__buf *b = (infl__buf *)user;
    infl__buf_append(b, (const char *)data, size);
    return b->failed;
}

static void test_svg_writer(void) {
    infl_ctx *ctx = new_ctx();
    infl_curve_set s = sample_set();
    char path[512], *text, *p;
    infl__buf mem;
    int k = 0;
    REQUIRE(ctx);
    infl_test_path(path, sizeof path, "sheet.svg");
    CHECK_OK(infl_sheet_svg_write(ctx, path, &s));
    text = read_text(path);
    REQUIRE(text);
    infl__buf_init(&mem, ctx);
    CHECK_OK(infl_sheet_svg_write_to(ctx, &s, append_bytes, &mem));
    REQUIRE(mem.data);
    CHECK(strcmp(mem.data, text) == 0);
    /* viewBox from 0 0 to the largest coordinates + 5 mm, one user unit = 1 mm */
    CHECK(strstr(text, "width=\"305.500mm\" height=\"205.250mm\" viewBox=\"0.000 0.000 305.500 205.250\"") != NULL);
    /* the elements in order, with their class, and every number round-trips exactly */
    p = text;
    for (k = 0; k < 3; k++) {
        static const char *tag[3] = {"<polygon class=\"outline\"", "<polyline class=\"fuse\"", "<polygon class=\"hole\""};
        int j;
        p = strstr(p, tag[k]);
        REQUIRE(p);
        p = strstr(p, "points=\"");
        REQUIRE(p);
        p += 8;
        for (j = 0; j < 2 * curves3[k].num_points; j++) {
            double v;
            size_t n = infl_parse_double(p, &v);
            CHECK(n > 0 && v == curves3[k].points[j]);
            p += n;
            if (*p == ',' || *p == ' ' || *p == '\n') p++;
        }
        CHECK(*p == '"');
    }
    CHECK(strstr(text, "</svg>\n") != NULL);
    {
        /* the sheet reader (geom) gives back the same curves, numbers exact */
        infl_curve_set back;
        CHECK_OK(infl_sheet_svg_read(ctx, path, &back));
        REQUIRE(back.num_curves == 3);
        for (k = 0; k < 3; k++) {
            CHECK(back.curves[k].kind == curves3[k].kind && back.curves[k].closed == curves3[k].closed);
            REQUIRE(back.curves[k].num_points == curves3[k].num_points);
            CHECK(memcmp(back.curves[k].points, curves3[k].points, sizeof(double) * 2 * (size_t)curves3[k].num_points) == 0);
        }
        infl_curve_set_free(ctx, &back);
    }
    free(text);
    infl__buf_free(&mem);
    infl_ctx_destroy(ctx);
}

/* simulation hints on the root element: written, read back exactly, absent = 0, and a
   hint that is not a positive number is a parse error naming it */
static void test_svg_simulation_hints(void) {
    infl_ctx *ctx = new_ctx();
    infl_curve_set s = sample_set(), back;
    infl_sheet_info info = {5.0 / 3.0, 0.9, 49.614824416853196}, got;
    char path[512];
    REQUIRE(ctx);
    infl_test_path(path, sizeof path, "sheet_hints.svg");
    CHECK_OK(infl_sheet_svg_write_info(ctx, path, &s, &info));
    CHECK_OK(infl_sheet_svg_read_info(ctx, path, &back, &got));
    CHECK(back.num_curves == 3);
    CHECK(got.max_edge_mm == info.max_edge_mm && got.merge_tol_mm == info.merge_tol_mm &&
          got.pressure_kpa == info.pressure_kpa);
    infl_curve_set_free(ctx, &back);
    /* the plain writer carries none */
    CHECK_OK(infl_sheet_svg_write(ctx, path, &s));
    got.max_edge_mm = got.pressure_kpa = got.merge_tol_mm = 7;
    CHECK_OK(infl_sheet_svg_read_info(ctx, path, &back, &got));
    CHECK(got.max_edge_mm == 0 && got.merge_tol_mm == 0 && got.pressure_kpa == 0);
    infl_curve_set_free(ctx, &back);
    {
        static const char bad[] = "<svg xmlns=\"http://www.w3.org/2000/svg\" data-pressure-kpa=\"-3\">\n"
                                  "<polygon class=\"outline\" points=\"0,0 10,0 10,10\"/></svg>\n";
        FILE *f = fopen(path, "w");
        REQUIRE(f);
        fputs(bad, f);
        fclose(f);
        CHECK_STATUS(infl_sheet_svg_read_info(ctx, path, &back, &got), INFL_ERR_PARSE);
        CHECK_MSG(strstr(infl_ctx_message(ctx), "data-pressure-kpa") != NULL, "%s", infl_ctx_message(ctx));
        CHECK(back.num_curves == 0 && back.curves == NULL);
    }
    infl_ctx_destroy(ctx);
}

static int have_ezdxf(void) {
    if (system("/usr/bin/python3 -c 'import ezdxf' >/dev/null 2>&1") == 0) return 1;
    if (getenv("CI") && strcmp(getenv("CI"), "true") == 0)
        CHECK_MSG(0, "python3-ezdxf is missing in CI; .ci/install.d/fab.sh installs it");
    else
        printf("    note: python3-ezdxf not installed (apt-get install python3-ezdxf); DXF read-back skipped\n");
    return 0;
}

static void test_dxf_read_by_ezdxf(void) {
    infl_ctx *ctx = new_ctx();
    infl_curve_set s = sample_set();
    char path[512], exp_path[512], cmd[2048];
    static const char *layer[3] = {"OUTLINE", "FUSE", "HOLE"};
    infl__buf mem;
    char *text;
    FILE *f;
    int k, j;
    REQUIRE(ctx);
    infl_test_path(path, sizeof path, "sheet.dxf");
    infl_test_path(exp_path, sizeof exp_path, "sheet_dxf_expected.txt");
    CHECK_OK(infl_sheet_dxf_write(ctx, path, &s));
    text = read_text(path);
    REQUIRE(text);
    infl__buf_init(&mem, ctx);
    CHECK_OK(infl_sheet_dxf_write_to(ctx, &s, append_bytes, &mem));
    REQUIRE(mem.data);
    CHECK(strcmp(mem.data, text) == 0);
    CHECK(strstr(text, "$INSUNITS\n 70\n4\n") != NULL);
    CHECK(strstr(text, "LWPOLYLINE") != NULL);
    free(text);
    infl__buf_free(&mem);
    f = fopen(exp_path, "w");
    REQUIRE(f);
    for (k = 0; k < 3; k++) {
        fprintf(f, "%s %d %d", layer[curves3[k].kind], (int)curves3[k].closed, (int)curves3[k].num_points);
        for (j = 0; j < 2 * curves3[k].num_points; j++) fprintf(f, " %.17g", curves3[k].points[j]);
        fputc('\n', f);
    }
    fclose(f);
    if (have_ezdxf()) {
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 tests/fab/dxf_check.py %s %s", path, exp_path);
        CHECK_MSG(system(cmd) == 0, "ezdxf check failed: %s", cmd);
    }
    infl_ctx_destroy(ctx);
}

static void test_toolpath_curves_and_preview(void) {
    infl_ctx *ctx = new_ctx();
    infl_curve_set s = sample_set(), placed;
    infl_toolpath_opts o;
    infl_toolpath tp;
    infl_image img;
    char path[512], cmd[1024];
    int k;
    REQUIRE(ctx);
    infl_toolpath_defaults(&o);
    o.teardrops = 0;
    CHECK_OK(infl_toolpath_plan(ctx, &s, &o, &tp));
    REQUIRE(tp.num_paths == 3);
    CHECK_OK(infl_toolpath_curves(ctx, &tp, &placed));
    REQUIRE(placed.num_curves == 3);
    for (k = 0; k < 3; k++) {
        const infl_weld_path *w = &tp.paths[k];
        CHECK(placed.curves[k].num_points == (w->closed ? w->num_points - 1 : w->num_points));
        CHECK(placed.curves[k].kind == w->kind && placed.curves[k].closed == w->closed);
        CHECK(placed.curves[k].points[0] == w->points[0]);
        infl_free(ctx, placed.curves[k].points);
    }
    infl_free(ctx, placed.curves);
    /* preview: bed 1560 x 2487 at 500 px on the long side */
    CHECK_OK(infl_toolpath_render(ctx, &tp, 500, &img));
    CHECK(img.height == 500 && img.width == (int32_t)ceil(1560.0 * 500 / 2487));
    {
        double sc = 500.0 / 2487;
        /* the outline's bottom edge: bed y = 10 (offset), x in 10..310 */
        int px = (int)(160 * sc), py = (int)((2487 - 10) * sc);
        const uint8_t *q;
        int dy, darkest = 255;
        for (dy = -1; dy <= 1; dy++) {
            q = img.pixels + 4 * ((size_t)(py + dy) * (size_t)img.width + (size_t)px);
            if (q[0] < darkest) darkest = q[0];
        }
        CHECK_MSG(darkest < 100, "outline pixel value %d", darkest);
        /* margin band is grey, the inside white */
        q = img.pixels + 4 * ((size_t)(img.height / 2) * (size_t)img.width + 0);
        CHECK(q[0] == 0xe6 && q[1] == 0xe6 && q[2] == 0xe6);
        q = img.pixels + 4 * ((size_t)(img.height / 2) * (size_t)img.width + (size_t)(img.width / 2));
        CHECK(q[0] == 0xff && q[1] == 0xff && q[2] == 0xff);
        /* the travel from home (0,0) to the first weld: a blue-ish pixel near the corner */
        {
            const double *e = tp.paths[0].points;
            double t = 0.5;
            int bx = (int)(t * e[0] * sc), by = (int)((2487 - t * e[1]) * sc);
            q = img.pixels + 4 * ((size_t)by * (size_t)img.width + (size_t)bx);
            CHECK_MSG(q[2] > q[0] + 30, "travel pixel %d %d %d", q[0], q[1], q[2]);
        }
    }
    infl_image_free(ctx, &img);
    infl_test_path(path, sizeof path, "preview.png");
    CHECK_OK(infl_toolpath_write_preview_png(ctx, path, &tp, 300));
    snprintf(cmd, sizeof cmd,
             "python3 -c \"import zlib,struct,sys; d=open('%s','rb').read(); assert d[:8]==b'\\x89PNG\\r\\n\\x1a\\n'; "
             "w,h=struct.unpack('>II',d[16:24]); i=d.index(b'IDAT'); n=struct.unpack('>I',d[i-4:i])[0]; "
             "r=zlib.decompress(d[i+4:i+4+n]); assert len(r)==h*(4*w+1), len(r); assert (w,h)==(%d,300), (w,h)\"",
             path, (int)ceil(1560.0 * 300 / 2487));
    CHECK_MSG(system(cmd) == 0, "python3 could not decode the preview: %s", cmd);
    infl_toolpath_free(ctx, &tp);
    infl_ctx_destroy(ctx);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_svg_writer), TEST(test_svg_simulation_hints),
        TEST(test_dxf_read_by_ezdxf),
        TEST(test_toolpath_curves_and_preview),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
