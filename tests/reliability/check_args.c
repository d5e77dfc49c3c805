/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The argument sweep: every handle-free entry point (and epi_fmat_estimate)
 * is described by its pointer arguments ("slots": input arrays of doubles,
 * outputs, optional ones), and every combination is tried mechanically:
 *   null   each required pointer NULL                  -> EPI_E_INVALID_ARG
 *   nan    NaN / +Inf / -Inf at the first and the last
 *          element of each input array                 -> EPI_E_NONFINITE
 *   alias  each output starting at (or ending inside)
 *          each input, and two outputs on one buffer   -> EPI_E_ALIASING
 * and after every failure each output is untouched and each input
 * unchanged. One Check test per (function, case): a gap names both.
 * Public API, shared library.
 */
#include <stdio.h>
#include <stdlib.h>

#include "rel_util.h"

enum { IN_D = 1, OUT = 2 };

#define MAXSLOT 10
#define PTS ((size_t)-2)
#define PER_N ((size_t)-1)
#define PER_3N ((size_t)-3)
#define ARENA 4096 /* doubles per slot: wrong writes stay inside the test's memory */

typedef struct slot {
    int kind;        /* IN_D or OUT */
    size_t count;    /* elements; PTS = 2n, PER_N = n, PER_3N = 3n */
    size_t elsize;   /* sizeof(double), sizeof(int) or 1 */
    int optional;    /* NULL is a valid value */
    const char *name;
} slot;

typedef struct fn {
    const char *name;
    int nslots;
    slot s[MAXSLOT];
    epi_status (*call)(void **p, size_t n);
} fn;

static epi_synth_scene sc;
static size_t N;
static double arena[MAXSLOT][ARENA], saved[MAXSLOT][ARENA];
static double Fsc[9], fsc[2];

/* ---------------------------------------------------------------- the calls */

static epi_status c_estimate(void **p, size_t n)
{
    epi_fmat *e = epi_fmat_create();
    epi_status st = epi_fmat_estimate(e, p[0], p[1], n, p[2]);
    epi_fmat_free(e);
    return st;
}
static epi_status c_kcr(void **p, size_t n) { return epi_kcr_bound(p[0], p[1], n, p[2], 0.5, p[3]); }
static epi_status c_sampson(void **p, size_t n) { return epi_sampson_errors(p[0], p[1], p[2], n, p[3]); }
static epi_status c_seven(void **p, size_t n)
{
    (void)n;
    return epi_seven_point(p[0], p[1], p[2], p[3]);
}
static epi_status c_focal_free(void **p, size_t n)
{
    (void)n;
    return epi_focal_free(p[0], p[1], p[2], p[3], p[4], p[5]);
}
static epi_status c_focal_eq(void **p, size_t n)
{
    (void)n;
    return epi_focal_equalised(p[0], p[1], p[2], p[3], p[4], p[5]);
}
static epi_status c_focal_fixed(void **p, size_t n)
{
    (void)n;
    return epi_focal_fixed(p[0], p[1], p[2], p[3], p[4], p[5]);
}
static epi_status c_motion(void **p, size_t n)
{
    return epi_motion_from_fmat(p[0], p[1], p[2], p[3], p[4], p[5], n, p[6], p[7]);
}
static epi_status c_tri_opt(void **p, size_t n)
{
    return epi_triangulate_optimal(p[0], p[1], p[2], n, p[3], p[4], p[5], p[6]);
}
static epi_status c_tri_pts(void **p, size_t n)
{
    return epi_triangulate_points(p[0], p[1], p[2], p[3], p[4], p[5], p[6], n, p[7], p[8]);
}
static epi_status c_from_pose(void **p, size_t n)
{
    (void)n;
    return epi_fundamental_from_pose(p[0], p[1], p[2], p[3], p[4], p[5]);
}

#define D sizeof(double)
static const fn fns[] = {
    { "epi_fmat_estimate", 3, { { IN_D, PTS, D, 0, "x1" }, { IN_D, PTS, D, 0, "x2" }, { OUT, 9, D, 0, "F_out" } },
      c_estimate },
    { "epi_kcr_bound", 4, { { IN_D, PTS, D, 0, "x1" }, { IN_D, PTS, D, 0, "x2" }, { IN_D, 9, D, 0, "F" },
                            { OUT, 81, D, 0, "cov_out" } }, c_kcr },
    { "epi_sampson_errors", 4, { { IN_D, 9, D, 0, "F" }, { IN_D, PTS, D, 0, "x1" }, { IN_D, PTS, D, 0, "x2" },
                                 { OUT, PER_N, D, 0, "err_out" } }, c_sampson },
    { "epi_seven_point", 4, { { IN_D, 14, D, 0, "x1" }, { IN_D, 14, D, 0, "x2" }, { OUT, 27, D, 0, "F_out" },
                              { OUT, 1, sizeof(int), 0, "count_out" } }, c_seven },
    { "epi_focal_free", 6, { { IN_D, 9, D, 0, "F" }, { IN_D, 2, D, 0, "pp1" }, { IN_D, 2, D, 0, "pp2" },
                             { IN_D, 81, D, 1, "cov_F" }, { OUT, 2, D, 0, "f_out" }, { OUT, 2, D, 1, "sd_out" } },
      c_focal_free },
    { "epi_focal_equalised", 6, { { IN_D, 9, D, 0, "F" }, { IN_D, 2, D, 0, "pp1" }, { IN_D, 2, D, 0, "pp2" },
                                  { IN_D, 81, D, 1, "cov_F" }, { OUT, 1, D, 0, "f_out" }, { OUT, 1, D, 1, "sd_out" } },
      c_focal_eq },
    { "epi_focal_fixed", 6, { { IN_D, 9, D, 0, "F" }, { IN_D, 2, D, 0, "pp1" }, { IN_D, 2, D, 0, "pp2" },
                              { IN_D, 81, D, 1, "cov_F" }, { OUT, 1, D, 0, "f_out" }, { OUT, 1, D, 1, "sd_out" } },
      c_focal_fixed },
    { "epi_motion_from_fmat", 8, { { IN_D, 9, D, 0, "F" }, { IN_D, 2, D, 0, "f" }, { IN_D, 2, D, 0, "pp1" },
                                   { IN_D, 2, D, 0, "pp2" }, { IN_D, PTS, D, 0, "x1" }, { IN_D, PTS, D, 0, "x2" },
                                   { OUT, 9, D, 0, "R_out" }, { OUT, 3, D, 0, "t_out" } }, c_motion },
    { "epi_triangulate_optimal", 7, { { IN_D, 9, D, 0, "F" }, { IN_D, PTS, D, 0, "x1" }, { IN_D, PTS, D, 0, "x2" },
                                      { OUT, PTS, D, 1, "x1_out" }, { OUT, PTS, D, 1, "x2_out" },
                                      { OUT, PER_N, D, 1, "err_out" }, { OUT, 1, D, 1, "E_out" } }, c_tri_opt },
    { "epi_triangulate_points", 9, { { IN_D, 9, D, 0, "R" }, { IN_D, 3, D, 0, "t" }, { IN_D, 2, D, 0, "f" },
                                     { IN_D, 2, D, 0, "pp1" }, { IN_D, 2, D, 0, "pp2" }, { IN_D, PTS, D, 0, "x1" },
                                     { IN_D, PTS, D, 0, "x2" }, { OUT, PER_3N, D, 0, "X_out" },
                                     { OUT, PER_N, 1, 1, "in_front_out" } }, c_tri_pts },
    { "epi_fundamental_from_pose", 6, { { IN_D, 9, D, 0, "R" }, { IN_D, 3, D, 0, "t" }, { IN_D, 2, D, 0, "f" },
                                        { IN_D, 2, D, 0, "pp1" }, { IN_D, 2, D, 0, "pp2" },
                                        { OUT, 9, D, 0, "F_out" } }, c_from_pose },
};
#undef D
#define NFN ((int)(sizeof fns / sizeof fns[0]))

static size_t slot_elems(const fn *f, int k)
{
    size_t c = f->s[k].count;
    return c == PTS ? 2 * N : c == PER_N ? N : c == PER_3N ? 3 * N : c;
}

static size_t slot_bytes(const fn *f, int k) { return slot_elems(f, k) * f->s[k].elsize; }

/* valid inputs for slot k, written into the arena */
static void fill_input(const fn *f, int k, double *v)
{
    const char *nm = f->s[k].name;
    if (f->call == c_seven) { /* 7 points in general position (not on one circle of the sphere) */
        static const size_t idx[7] = { 0, 13, 27, 40, 52, 66, 98 };
        const double *src = strcmp(nm, "x1") == 0 ? sc.x1 : sc.x2;
        int i;
        for (i = 0; i < 7; i++)
            memcpy(v + 2 * i, src + 2 * idx[i], 2 * sizeof(double));
    } else if (strcmp(nm, "x1") == 0)
        memcpy(v, sc.x1, slot_bytes(f, k));
    else if (strcmp(nm, "x2") == 0)
        memcpy(v, sc.x2, slot_bytes(f, k));
    else if (strcmp(nm, "F") == 0)
        memcpy(v, Fsc, sizeof Fsc);
    else if (strcmp(nm, "pp1") == 0)
        memcpy(v, sc.pp1, 2 * sizeof(double));
    else if (strcmp(nm, "pp2") == 0)
        memcpy(v, sc.pp2, 2 * sizeof(double));
    else if (strcmp(nm, "f") == 0)
        memcpy(v, fsc, sizeof fsc);
    else if (strcmp(nm, "R") == 0)
        memcpy(v, sc.R, 9 * sizeof(double));
    else if (strcmp(nm, "t") == 0)
        memcpy(v, sc.t, 3 * sizeof(double));
    else if (strcmp(nm, "cov_F") == 0) { /* a small positive semi-definite covariance */
        int i;
        for (i = 0; i < 81; i++)
            v[i] = (i % 10 == 0) ? 1e-24 : 0.0; /* sd 1e-12: far below the entries of F */
    }
}

static void prepare(const fn *f, void **p)
{
    int k;
    for (k = 0; k < f->nslots; k++) {
        rel_fill(arena[k], ARENA);
        if (f->s[k].kind == IN_D)
            fill_input(f, k, arena[k]);
        memcpy(saved[k], arena[k], sizeof arena[k]);
        p[k] = arena[k];
    }
}

/* every output still holds its sentinel, every input its value */
static void expect_untouched(const fn *f, const char *what)
{
    int k;
    for (k = 0; k < f->nslots; k++)
        ck_assert_msg(memcmp(saved[k], arena[k], sizeof arena[k]) == 0, "%s, %s: argument %s was written",
                      f->name, what, f->s[k].name);
}

/* ---------------------------------------------------------------- the sweep */

typedef struct sweep_case {
    int kind;   /* 0 null, 1 nan, 2 alias, 3 out-out alias */
    int a, b;   /* slots */
    int where;  /* nan: which value and position; alias: start or end */
} sweep_case;

static int list_cases(const fn *f, sweep_case *cs, int max)
{
    int n = 0, a, b, w;
    for (a = 0; a < f->nslots; a++)
        if (!f->s[a].optional && n < max)
            cs[n++] = (sweep_case){ 0, a, -1, 0 };
    for (a = 0; a < f->nslots; a++)
        if (f->s[a].kind == IN_D)
            for (w = 0; w < 6 && n < max; w++)
                cs[n++] = (sweep_case){ 1, a, -1, w };
    for (a = 0; a < f->nslots; a++)
        for (b = 0; b < f->nslots; b++)
            if (f->s[a].kind == OUT && f->s[b].kind == IN_D)
                for (w = 0; w < 2 && n < max; w++)
                    cs[n++] = (sweep_case){ 2, a, b, w };
    for (a = 0; a < f->nslots; a++)
        for (b = a + 1; b < f->nslots; b++)
            if (f->s[a].kind == OUT && f->s[b].kind == OUT && n < max)
                cs[n++] = (sweep_case){ 3, a, b, 0 };
    return n;
}

#define MAXCASES 160

static void run_case(const fn *f, const sweep_case *c)
{
    static const double bad[3] = { NAN, INFINITY, -INFINITY };
    void *p[MAXSLOT];
    char what[128];
    epi_status st, want;
    prepare(f, p);
    switch (c->kind) {
    case 0:
        p[c->a] = NULL;
        want = EPI_E_INVALID_ARG;
        snprintf(what, sizeof what, "%s = NULL", f->s[c->a].name);
        break;
    case 1: {
        size_t at = (c->where % 2) ? slot_elems(f, c->a) - 1 : 0;
        arena[c->a][at] = bad[c->where / 2];
        saved[c->a][at] = bad[c->where / 2];
        want = EPI_E_NONFINITE;
        snprintf(what, sizeof what, "%s[%zu] = %g", f->s[c->a].name, at, bad[c->where / 2]);
        break;
    }
    case 2: {
        /* the output begins at the input's first element, or its first
         * element is the input's last one */
        size_t off = c->where ? slot_elems(f, c->b) - 1 : 0;
        p[c->a] = arena[c->b] + off;
        want = EPI_E_ALIASING;
        snprintf(what, sizeof what, "%s at %s[%zu]", f->s[c->a].name, f->s[c->b].name, off);
        break;
    }
    default:
        p[c->b] = p[c->a];
        want = EPI_E_ALIASING;
        snprintf(what, sizeof what, "%s and %s on one buffer", f->s[c->a].name, f->s[c->b].name);
        break;
    }
    st = f->call(p, N);
    ck_assert_msg(st == want, "%s, %s: status %d, expected %d", f->name, what, st, want);
    expect_untouched(f, what);
}

static void setup(void)
{
    /* a general camera pair (not fixating), so that every call succeeds */
    const double rot[3] = { 0.1, -0.3, 0.05 }, t[3] = { -1, 0.3, 0.4 };
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    epi_synth_project(&sc, rot, t);
    N = 40;
    memcpy(Fsc, sc.F, sizeof Fsc);
    fsc[0] = sc.f1;
    fsc[1] = sc.f2;
}

START_TEST(reference_calls_succeed)
{
    /* without a bad argument every function succeeds: the sweep is not
     * comparing failures with failures */
    void *p[MAXSLOT];
    int k;
    for (k = 0; k < NFN; k++) {
        epi_status st;
        prepare(&fns[k], p);
        st = fns[k].call(p, N);
        ck_assert_msg(st >= 0, "%s with valid arguments: %d", fns[k].name, st);
    }
}
END_TEST

START_TEST(sweep)
{
    sweep_case cs[MAXCASES];
    const fn *f = &fns[_i / MAXCASES];
    int n = list_cases(f, cs, MAXCASES), c = _i % MAXCASES;
    ck_assert_msg(n < MAXCASES, "%s: more than %d cases", f->name, MAXCASES);
    if (c < n)
        run_case(f, &cs[c]);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("args");
    TCase *tc = tcase_create("args");
    SRunner *sr;
    int failed;
    tcase_add_unchecked_fixture(tc, setup, NULL);
    tcase_add_test(tc, reference_calls_succeed);
    tcase_add_loop_test(tc, sweep, 0, NFN * MAXCASES);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
