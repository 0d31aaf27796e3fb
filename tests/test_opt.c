/*
 * The option tables (host_sim/io/opt.h) and the model's settings table
 * (host_sim/lib/simopts.h): every row's default is a value the row takes
 * and gives today's defaults; every word, range end and nonsense value
 * does what the row says; a name shared by msisim and libsvcvv is one row;
 * --help and the tab-separated table show every row.
 */
#include <stdlib.h>
#include <string.h>

#include "../firmware/app.h"
#include "../host_sim/io/opt.h"
#include "../host_sim/lib/simopts.h"
#include "harness.h"

typedef struct {
    int i;
    long l;
    double d;
    const char *t;
    short s;
} rec_t;

static const opt_word_t abc[] = {{"a", 5}, {"b", -3}, {"c", 7}, {NULL, 0}};

static const opt_t demo[] = {
    {.name = "w", .type = OPT_WORD, .words = abc, .def = "b", OPT_AT(rec_t, i), .scope = 1},
    {.name = "n", .type = OPT_INT, .lo = 0, .hi = 0x7FC, .def = "17", OPT_AT(rec_t, l), .scope = 1},
    {.name = "r", .type = OPT_REAL, .lo = -1, .hi = 2.5, .def = "0.25", OPT_AT(rec_t, d), .scope = 2},
    {.name = "x", .type = OPT_REAL, .def = "-1e9", .unit = "s", OPT_AT(rec_t, d), .scope = 4},
    {.name = "t", .type = OPT_TEXT, .def = "hello", OPT_AT(rec_t, t), .scope = 1},
    {.name = "s", .type = OPT_INT, .lo = -5, .hi = 5, .def = "-4", OPT_AT(rec_t, s), .scope = 1},
    {.name = "f", .type = OPT_FLAG, .lo = 9, OPT_AT(rec_t, i), .scope = 1},
    {.name = NULL},
};

static int set(const opt_t *o, void *base, const char *v, char *msg)
{
    return opt_set(o, base, v, msg, 256);
}

static void test_machinery(void)
{
    rec_t r;
    char msg[256], what[256];
    memset(&r, 0, sizeof r);
    opt_defaults(demo, &r, 1u);
    CHECK(r.i == -3 && r.l == 17 && r.d == 0 && !strcmp(r.t, "hello") && r.s == -4,
          "defaults of scope 1: %d %ld %g %s %d", r.i, r.l, r.d, r.t, r.s);
    opt_defaults(demo, &r, 2u);
    CHECK(r.d == 0.25, "default of scope 2: %g", r.d);
    CHECK(opt_find(demo, "r", 1u) == NULL && opt_find(demo, "r", 2u) == &demo[2] &&
              opt_find(demo, "zz", ~0u) == NULL,
          "opt_find by scope");
    CHECK(set(&demo[0], &r, "c", msg) == 0 && r.i == 7, "word c: %d", r.i);
    CHECK(set(&demo[0], &r, "d", msg) == -1 && !strcmp(msg, "'d' is not a, b or c") && r.i == 7,
          "word d: %s", msg);
    CHECK(set(&demo[1], &r, "0x7FC", msg) == 0 && r.l == 0x7FC, "int 0x7FC: %ld", r.l);
    CHECK(set(&demo[1], &r, "2044.5", msg) == -1 && !strcmp(msg, "'2044.5' is not an integer 0..2044"),
          "int 2044.5: %s", msg);
    CHECK(set(&demo[1], &r, "2045", msg) == -1 && r.l == 0x7FC, "int 2045");
    CHECK(set(&demo[1], &r, "", msg) == -1 && set(&demo[1], &r, "3 ", msg) == -1, "int empty, trailing");
    CHECK(set(&demo[5], &r, "-5", msg) == 0 && r.s == -5 && set(&demo[5], &r, "6", msg) == -1,
          "short field: %d", r.s);
    CHECK(set(&demo[2], &r, "2.5", msg) == 0 && r.d == 2.5 && set(&demo[2], &r, "-1", msg) == 0 &&
              r.d == -1,
          "real range ends");
    CHECK(set(&demo[2], &r, "2.5000001", msg) == -1 && !strcmp(msg, "'2.5000001' is not a number in [-1, 2.5]"),
          "real above: %s", msg);
    CHECK(set(&demo[2], &r, "nan", msg) == -1 && set(&demo[2], &r, "1e-400", msg) == -1 &&
              set(&demo[3], &r, "inf", msg) == -1 && !strcmp(msg, "'inf' is not a number"),
          "real nan, underflow, inf: %s", msg);
    CHECK(set(&demo[3], &r, "-1e300", msg) == 0 && r.d == -1e300, "real without range");
    CHECK(set(&demo[6], &r, NULL, msg) == 0 && r.i == 9, "flag: %d", r.i);
    CHECK(opt_check(&demo[0], "a", msg, sizeof msg) == 0 && opt_check(&demo[0], "q", msg, sizeof msg) == -1 &&
              opt_check(&demo[4], "anything", msg, sizeof msg) == 0,
          "opt_check");
    opt_what(&demo[3], what, sizeof what);
    CHECK(!strcmp(what, "a number"), "what: %s", what);
}

/* Every row of the model's table. */
static void test_simopts(void)
{
    const opt_t *o, *p;
    char msg[256];
    int n_lib = 0;
    for (o = simopts; o->name; o++) {
        simopts_t s;
        simopts_default(&s, "t");
        CHECK(o->help && *o->help, "%s: help", o->name);
        CHECK(o->scope & (SIMOPT_CLI | SIMOPT_LIB), "%s: in msisim or libsvcvv", o->name);
        CHECK(o->off + o->size <= sizeof s, "%s: field inside simopts_t", o->name);
        for (p = o + 1; p->name; p++) {
            CHECK(strcmp(o->name, p->name) || !(o->scope & p->scope), "%s: twice in one scope",
                  o->name);
        }
        if (o->type == OPT_FLAG) {
            CHECK(!(o->scope & SIMOPT_LIB), "%s: libsvcvv takes values, not flags", o->name);
            continue;
        }
        CHECK(o->def && opt_check(o, o->def, msg, sizeof msg) == 0, "%s: default '%s' taken",
              o->name, o->def ? o->def : "(none)");
        if (o->scope & SIMOPT_CLI) { /* one row for both spellings */
            CHECK(opt_find(simopts, o->name, SIMOPT_LIB) == o || !(o->scope & SIMOPT_LIB) ||
                      opt_find(simopts, o->name, SIMOPT_LIB) == NULL,
                  "%s: msisim and libsvcvv rows differ", o->name);
        }
        n_lib += (o->scope & SIMOPT_LIB) != 0;
        CHECK(set(o, &s, "nonsense", msg) == -1 && !strncmp(msg, "'nonsense' is not ", 18),
              "%s nonsense: %s", o->name, msg);
        if (o->type == OPT_WORD) {
            int k;
            for (k = 0; o->words[k].word; k++) {
                int v;
                CHECK(set(o, &s, o->words[k].word, msg) == 0, "%s %s", o->name, o->words[k].word);
                memcpy(&v, (char *)&s + o->off, sizeof v);
                CHECK(v == o->words[k].value, "%s %s: %d", o->name, o->words[k].word, v);
            }
        } else if (o->type == OPT_INT || o->type == OPT_REAL) {
            char lo[64], hi[64], out[64];
            snprintf(lo, sizeof lo, "%.17g", o->lo);
            snprintf(hi, sizeof hi, "%.17g", o->hi);
            snprintf(out, sizeof out, "%.17g", o->hi + (o->type == OPT_INT ? 1 : 1e-9));
            CHECK(set(o, &s, lo, msg) == 0 && set(o, &s, hi, msg) == 0 && set(o, &s, out, msg) == -1,
                  "%s range %s..%s, %s out", o->name, lo, hi, out);
        }
    }
    CHECK(n_lib == 21, "libsvcvv options: %d", n_lib); /* 14, max-gap, gap (issue 25), k-vc, k-vvc (issue 26),
                                                         * vvp-method, vp3d-decimate, camera-intrinsics (issue 22) */
    {
        simopts_t s;
        engine_opts_t e;
        imu_stream_opts_t so;
        simopts_default(&s, "prog");
        engine_opts_default(&e);
        imu_stream_opts_default(&so);
        CHECK(s.engine == ENGINE_FIXED && s.eo.hill_n == e.hill_n && s.eo.gravity == e.gravity &&
                  s.eo.cf_alpha == e.cf_alpha && s.eo.vv_scale == e.vv_scale &&
                  s.eo.k_vc == e.k_vc && s.eo.k_vvc == e.k_vvc && e.k_vc == 2.5 && e.k_vvc == 2.5,
              "model defaults as engine_opts_default");
        CHECK(s.decimate == 2 && s.border == VVP_BORDER_INTERIOR && s.vvp_kernel == VVP_KERNEL_SOBEL &&
                  s.vvp_bins == VVP_BINS_ROUND && s.no_camera_vv == APP_NOCAM_VV_NA && s.camera == 0,
              "VVP and camera defaults");
        CHECK(s.so.resample == 1 && s.so.strict == 0 && s.so.gravity_check == 1 &&
                  !strcmp(s.so.prog, "prog") && s.so.gyro_csv == so.gyro_csv,
              "import defaults: resample %d strict %d gravity_check %d", s.so.resample, s.so.strict,
              s.so.gravity_check);
    }
}

/* --help and --help-table name every row of the scope. */
static void test_help(void)
{
    static const unsigned scopes[] = {SIMOPT_CLI, SIMOPT_LIB, SIMOPT_STUDY};
    size_t k;
    for (k = 0; k < sizeof scopes / sizeof scopes[0]; k++) {
        char *buf = NULL, *tbuf = NULL, pat[64];
        size_t len = 0, tlen = 0;
        FILE *f = open_memstream(&buf, &len), *t = open_memstream(&tbuf, &tlen);
        const opt_t *o;
        int lines = 0, rows = 0;
        const char *c;
        opt_help(f, simopts, scopes[k]);
        opt_table(t, simopts, scopes[k], 1);
        fclose(f);
        fclose(t);
        {
            int col = 0, longest = 0;
            for (c = buf; *c; c++) {
                col = *c == '\n' ? 0 : col + 1;
                longest = col > longest ? col : longest;
            }
            CHECK(longest <= 79, "help of scope %u: a line of %d characters", scopes[k], longest);
        }
        for (c = tbuf; *c; c++) {
            lines += *c == '\n';
        }
        for (o = simopts; o->name; o++) {
            if (o->scope & scopes[k]) {
                rows++;
                snprintf(pat, sizeof pat, "  --%s ", o->name);
                CHECK(strstr(buf, pat) || (o->type == OPT_FLAG && strstr(buf, pat)),
                      "help of scope %u lacks --%s", scopes[k], o->name);
                snprintf(pat, sizeof pat, "\n%s\t", o->name);
                CHECK(strstr(tbuf, pat) != NULL, "table of scope %u lacks %s", scopes[k], o->name);
            }
        }
        CHECK(lines == rows + 1, "table: %d lines for %d rows", lines, rows);
        free(buf);
        free(tbuf);
    }
}

int main(void)
{
    test_machinery();
    test_simopts();
    test_help();
    return th_done("test_opt");
}
