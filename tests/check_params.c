/* SPDX-License-Identifier: BSD-3-Clause */
/* The parameter queries of every handle (epi_<h>_param_count, _key, _info,
 * _choice) against the handle's own set_param / get_param / param_bounds:
 * what the library reports is what it enforces. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "epipolar.h"

/* one handle's API behind int keys */
typedef struct handle_api {
    const char *name;
    void *(*create)(void);
    void (*destroy)(void *h);
    size_t (*count)(void);
    epi_status (*key)(size_t index, int *key_out);
    epi_status (*info)(int key, const char **name, int *kind, double *def, double *lo, double *hi, const char **doc);
    epi_status (*choice)(int key, size_t index, const char **name, double *value, const char **doc);
    epi_status (*bounds)(int key, double *lo, double *hi);
    epi_status (*set)(void *h, int key, double v);
    epi_status (*get)(void *h, int key, double *v);
} handle_api;

static void *fm_create(void) { return epi_fmat_create(); }
static void fm_destroy(void *h) { epi_fmat_free(h); }
static epi_status fm_info(int k, const char **n, int *kd, double *d, double *lo, double *hi, const char **doc)
{
    return epi_fmat_param_info((epi_fmat_param)k, n, kd, d, lo, hi, doc);
}
static epi_status fm_choice(int k, size_t i, const char **n, double *v, const char **doc)
{
    return epi_fmat_param_choice((epi_fmat_param)k, i, n, v, doc);
}
static epi_status fm_bounds(int k, double *lo, double *hi) { return epi_fmat_param_bounds((epi_fmat_param)k, lo, hi); }
static epi_status fm_set(void *h, int k, double v) { return epi_fmat_set_param(h, (epi_fmat_param)k, v); }
static epi_status fm_get(void *h, int k, double *v) { return epi_fmat_get_param(h, (epi_fmat_param)k, v); }

static void *rc_create(void) { return epi_recon_create(); }
static void rc_destroy(void *h) { epi_recon_free(h); }
static epi_status rc_info(int k, const char **n, int *kd, double *d, double *lo, double *hi, const char **doc)
{
    return epi_recon_param_info((epi_recon_param)k, n, kd, d, lo, hi, doc);
}
static epi_status rc_choice(int k, size_t i, const char **n, double *v, const char **doc)
{
    return epi_recon_param_choice((epi_recon_param)k, i, n, v, doc);
}
static epi_status rc_bounds(int k, double *lo, double *hi)
{
    return epi_recon_param_bounds((epi_recon_param)k, lo, hi);
}
static epi_status rc_set(void *h, int k, double v) { return epi_recon_set_param(h, (epi_recon_param)k, v); }
static epi_status rc_get(void *h, int k, double *v) { return epi_recon_get_param(h, (epi_recon_param)k, v); }

static const handle_api apis[] = {
    { "epi_fmat", fm_create, fm_destroy, epi_fmat_param_count, epi_fmat_param_key, fm_info, fm_choice, fm_bounds,
      fm_set, fm_get },
    { "epi_recon", rc_create, rc_destroy, epi_recon_param_count, epi_recon_param_key, rc_info, rc_choice,
      rc_bounds, rc_set, rc_get },
};
#define NAPIS ((int)(sizeof apis / sizeof apis[0]))

static int is_snake(const char *s)
{
    size_t i, n = strlen(s);
    if (n == 0 || !(s[0] >= 'a' && s[0] <= 'z') || s[n - 1] == '_')
        return 0;
    for (i = 0; i < n; i++)
        if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= '0' && s[i] <= '9') || s[i] == '_') ||
            (s[i] == '_' && s[i + 1] == '_'))
            return 0;
    return 1;
}

static size_t nchoices(const handle_api *a, int key)
{
    size_t c = 0;
    while (a->choice(key, c, NULL, NULL, NULL) == EPI_OK)
        c++;
    return c;
}

/* every key: info succeeds; unique lower_snake_case name; bounds agree with
 * param_bounds; the default is accepted and is what a new handle holds */
START_TEST(info_every_key)
{
    const handle_api *a = &apis[_i];
    size_t i, j, n = a->count();
    void *h = a->create();
    ck_assert_ptr_nonnull(h);
    ck_assert_uint_gt(n, 0);
    for (i = 0; i < n; i++) {
        const char *name, *doc, *name2;
        int key, key2, kind;
        double def, lo, hi, blo, bhi, cur;
        ck_assert_int_eq(a->key(i, &key), EPI_OK);
        ck_assert_int_eq(a->info(key, &name, &kind, &def, &lo, &hi, &doc), EPI_OK);
        ck_assert_msg(is_snake(name), "%s key %d: name '%s' is not lower_snake_case", a->name, key, name);
        ck_assert_msg(doc != NULL && doc[0] != '\0', "%s %s: no doc", a->name, name);
        ck_assert_msg(kind >= EPI_PARAM_REAL && kind <= EPI_PARAM_FLAG, "%s %s: kind %d", a->name, name, kind);
        for (j = 0; j < i; j++) {
            ck_assert_int_eq(a->key(j, &key2), EPI_OK);
            ck_assert_int_ne(key, key2);
            ck_assert_int_eq(a->info(key2, &name2, NULL, NULL, NULL, NULL, NULL), EPI_OK);
            ck_assert_msg(strcmp(name, name2) != 0, "%s: name '%s' twice", a->name, name);
        }
        ck_assert_int_eq(a->bounds(key, &blo, &bhi), EPI_OK);
        ck_assert_msg(blo == lo && bhi == hi, "%s %s: info bounds [%g, %g], param_bounds [%g, %g]", a->name, name, lo,
                      hi, blo, bhi);
        ck_assert_msg(def >= lo && def <= hi, "%s %s: default %g outside [%g, %g]", a->name, name, def, lo, hi);
        ck_assert_int_eq(a->get(h, key, &cur), EPI_OK);
        ck_assert_msg(cur == def, "%s %s: a new handle holds %g, the default is %g", a->name, name, cur, def);
        ck_assert_int_eq(a->set(h, key, def), EPI_OK);
        if (kind == EPI_PARAM_FLAG)
            ck_assert(lo == 0 && hi == 1);
        if (kind != EPI_PARAM_ENUM)
            ck_assert_uint_eq(nchoices(a, key), 0);
    }
    a->destroy(h);
}
END_TEST

/* set_param enforces the kind the query reports */
START_TEST(kind_enforced)
{
    const handle_api *a = &apis[_i];
    size_t i, n = a->count();
    void *h = a->create();
    ck_assert_ptr_nonnull(h);
    for (i = 0; i < n; i++) {
        const char *name;
        int key, kind;
        double lo, hi, before, after, v;
        ck_assert_int_eq(a->key(i, &key), EPI_OK);
        ck_assert_int_eq(a->info(key, &name, &kind, NULL, &lo, &hi, NULL), EPI_OK);
        ck_assert_int_eq(a->get(h, key, &before), EPI_OK);
        ck_assert_int_eq(a->set(h, key, NAN), EPI_E_INVALID_ARG);
        ck_assert_int_eq(a->set(h, key, hi + fmax(1.0, fabs(hi))), EPI_E_INVALID_ARG);
        ck_assert_int_eq(a->set(h, key, lo - fmax(1.0, fabs(lo))), EPI_E_INVALID_ARG);
        if (kind != EPI_PARAM_REAL) {
            /* a non-integer inside the bounds */
            v = lo + 0.5;
            ck_assert_msg(a->set(h, key, v) == EPI_E_INVALID_ARG, "%s %s (kind %d) accepted %g", a->name, name,
                          kind, v);
        }
        if (kind == EPI_PARAM_FLAG) {
            ck_assert_int_eq(a->set(h, key, 2), EPI_E_INVALID_ARG);
            ck_assert_int_eq(a->set(h, key, 0), EPI_OK);
            ck_assert_int_eq(a->set(h, key, 1), EPI_OK);
        }
        if (kind == EPI_PARAM_ENUM) {
            double x;
            for (x = lo; x <= hi; x += 1.0) {
                size_t c, nc = nchoices(a, key);
                int member = 0;
                for (c = 0; c < nc; c++) {
                    double cv;
                    ck_assert_int_eq(a->choice(key, c, NULL, &cv, NULL), EPI_OK);
                    member |= cv == x;
                }
                ck_assert_int_eq(a->set(h, key, x), member ? EPI_OK : EPI_E_INVALID_ARG);
            }
        }
        if (kind == EPI_PARAM_REAL && hi > lo) {
            v = lo + 0.5 * (hi - lo);
            ck_assert_int_eq(a->set(h, key, v), EPI_OK);
            ck_assert_int_eq(a->get(h, key, &after), EPI_OK);
            ck_assert(after == v);
        }
        /* a rejected value leaves the parameter as it was */
        ck_assert_int_eq(a->set(h, key, before), EPI_OK);
        ck_assert_int_eq(a->set(h, key, NAN), EPI_E_INVALID_ARG);
        ck_assert_int_eq(a->get(h, key, &after), EPI_OK);
        ck_assert(after == before);
    }
    a->destroy(h);
}
END_TEST

/* choices: unique snake-case names, distinct values spanning the bounds,
 * each accepted by set_param and read back */
START_TEST(choices_enumerate)
{
    const handle_api *a = &apis[_i];
    size_t i, n = a->count();
    void *h = a->create();
    ck_assert_ptr_nonnull(h);
    for (i = 0; i < n; i++) {
        const char *name;
        int key, kind;
        double lo, hi, vmin = HUGE_VAL, vmax = -HUGE_VAL;
        size_t c, d, nc;
        ck_assert_int_eq(a->key(i, &key), EPI_OK);
        ck_assert_int_eq(a->info(key, &name, &kind, NULL, &lo, &hi, NULL), EPI_OK);
        nc = nchoices(a, key);
        if (kind != EPI_PARAM_ENUM) {
            ck_assert_int_eq(a->choice(key, 0, NULL, NULL, NULL), EPI_E_INVALID_ARG);
            continue;
        }
        ck_assert_msg(nc >= 2, "%s %s: %zu choices", a->name, name, nc);
        for (c = 0; c < nc; c++) {
            const char *cn, *cdoc;
            double cv, got;
            ck_assert_int_eq(a->choice(key, c, &cn, &cv, &cdoc), EPI_OK);
            ck_assert_msg(is_snake(cn), "%s %s: choice '%s'", a->name, name, cn);
            ck_assert(cdoc != NULL && cdoc[0] != '\0');
            for (d = 0; d < c; d++) {
                const char *dn;
                double dv;
                ck_assert_int_eq(a->choice(key, d, &dn, &dv, NULL), EPI_OK);
                ck_assert_msg(strcmp(cn, dn) != 0 && cv != dv, "%s %s: choices '%s' and '%s'", a->name, name, cn,
                              dn);
            }
            vmin = fmin(vmin, cv);
            vmax = fmax(vmax, cv);
            ck_assert_int_eq(a->set(h, key, cv), EPI_OK);
            ck_assert_int_eq(a->get(h, key, &got), EPI_OK);
            ck_assert(got == cv);
        }
        ck_assert_msg(vmin == lo && vmax == hi, "%s %s: choices span [%g, %g], bounds [%g, %g]", a->name, name,
                      vmin, vmax, lo, hi);
        ck_assert_int_eq(a->choice(key, nc, NULL, NULL, NULL), EPI_E_INVALID_ARG);
        ck_assert_int_eq(a->choice(key, (size_t)-1, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    }
    a->destroy(h);
}
END_TEST

/* unknown keys, index past the end, NULL outputs */
START_TEST(bad_queries)
{
    const handle_api *a = &apis[_i];
    const int unknown[] = { -1, 0, 99, 150, 199, 200, 299, 399, 400, 1000, 1 << 30 };
    size_t i, n = a->count();
    int key = 12345, first;
    const char *name = "untouched";
    double v = 42;
    for (i = 0; i < sizeof unknown / sizeof unknown[0]; i++) {
        if (a->info(unknown[i], NULL, NULL, NULL, NULL, NULL, NULL) == EPI_OK)
            continue; /* a key of this handle (the list serves both) */
        ck_assert_int_eq(a->info(unknown[i], &name, NULL, &v, NULL, NULL, NULL), EPI_E_INVALID_ARG);
        ck_assert_int_eq(a->choice(unknown[i], 0, &name, &v, NULL), EPI_E_INVALID_ARG);
        ck_assert_str_eq(name, "untouched");
        ck_assert(v == 42);
    }
    ck_assert_int_eq(a->key(n, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(a->key((size_t)-1, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(key, 12345);
    ck_assert_int_eq(a->key(0, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(a->key(0, &first), EPI_OK);
    ck_assert_int_eq(a->info(first, NULL, NULL, NULL, NULL, NULL, NULL), EPI_OK);
}
END_TEST

/* the two handles' key ranges do not overlap (PARAMS: 100.., 300..) */
START_TEST(handles_disjoint)
{
    size_t i, n = epi_fmat_param_count();
    for (i = 0; i < n; i++) {
        int key;
        ck_assert_int_eq(epi_fmat_param_key(i, &key), EPI_OK);
        ck_assert(key >= 100 && key < 200);
        ck_assert_int_eq(epi_recon_param_info((epi_recon_param)key, NULL, NULL, NULL, NULL, NULL, NULL),
                         EPI_E_INVALID_ARG);
    }
    n = epi_recon_param_count();
    for (i = 0; i < n; i++) {
        int key;
        ck_assert_int_eq(epi_recon_param_key(i, &key), EPI_OK);
        ck_assert(key >= 300 && key < 400);
    }
}
END_TEST

/* epi_status_name: the C name of every status, and a fixed text otherwise */
START_TEST(status_names)
{
    int s;
    ck_assert_str_eq(epi_status_name(EPI_OK), "EPI_OK");
    ck_assert_str_eq(epi_status_name(EPI_E_DEGENERATE), "EPI_E_DEGENERATE");
    ck_assert_str_eq(epi_status_name(EPI_W_UNREFINED), "EPI_W_UNREFINED");
    ck_assert_str_eq(epi_status_name(EPI_E_INVALID_CAMERA), "EPI_E_INVALID_CAMERA");
    ck_assert_str_eq(epi_status_name(1000), "EPI_W_UNKNOWN");
    ck_assert_str_eq(epi_status_name(-1000), "EPI_E_UNKNOWN");
    for (s = -100; s <= 100; s++) {
        const char *name = epi_status_name(s), *msg = epi_status_message(s);
        int known = strcmp(msg, "unknown status") != 0;
        ck_assert_ptr_nonnull(name);
        ck_assert_msg(known == (strstr(name, "_UNKNOWN") == NULL), "status %d: name %s, message %s", s, name, msg);
        if (known)
            ck_assert_msg(strncmp(name, s == 0 ? "EPI_OK" : s > 0 ? "EPI_W_" : "EPI_E_", s == 0 ? 6 : 6) == 0,
                          "status %d named %s", s, name);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("params");
    TCase *tc = tcase_create("query");
    SRunner *sr;
    int failed;
    tcase_add_loop_test(tc, info_every_key, 0, NAPIS);
    tcase_add_loop_test(tc, kind_enforced, 0, NAPIS);
    tcase_add_loop_test(tc, choices_enumerate, 0, NAPIS);
    tcase_add_loop_test(tc, bad_queries, 0, NAPIS);
    tcase_add_test(tc, handles_disjoint);
    tcase_add_test(tc, status_names);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
