/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: sequences of parameter calls (set, get, bounds) on an
 * epi_fmat and an epi_recon handle, checked against a shadow model built
 * only from the library's parameter query (param_query.h):
 *   - epi_*_param_bounds gives lo <= hi for the documented keys, the same
 *     answer every time, and EPI_E_INVALID_ARG for any other key;
 *   - set succeeds exactly when the key is known, lo <= value <= hi and
 *     (for integer parameters) the value is an integer; then get returns
 *     the value bit for bit; on failure the old value is kept and the
 *     handle has a message;
 *   - the defaults of a fresh handle lie inside the bounds;
 *   - NULL handles and NULL outputs give EPI_E_INVALID_ARG;
 *   - epi_*_param_info agrees with the bounds, its default is valid, the
 *     keys enumerate in order, an ENUM's choices are accepted by set;
 *   - now and then the fmat handle estimates F on a small fixed problem
 *     with the current parameters: the status is documented, F is valid,
 *     and a fresh handle given the same parameters returns bit-identical F.
 * Operations are read from the tail of the input; the front holds raw
 * doubles used as values.
 */
#include "fuzz_input.h"
#include "param_query.h"

#define MAXP 32

static const epi_status estimate_statuses[] = {
    EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_E_INVALID_ARG, EPI_E_DEGENERATE, EPI_E_NUMERICAL
};

/* keys that are not parameters of either handle */
static const int bad_keys[] = { 0, -1, 99, 110, 119, 127, 149, 200, 299, 317, 399, 1000, 1999,
                                -2147483647 - 1, 2147483647 };

/* values worth trying against any bound */
static double interesting(uint32_t k)
{
    switch (k % 16) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return 1.0;
    case 3: return -1.0;
    case 4: return 0.5;
    case 5: return NAN;
    case 6: return INFINITY;
    case 7: return -INFINITY;
    case 8: return 1e-16;
    case 9: return 1e15;
    case 10: return 4.9406564584124654e-324; /* smallest denormal */
    case 11: return 1.7976931348623157e308;
    case 12: return 100000.0;
    case 13: return 9007199254740991.0;      /* 2^53 - 1 */
    case 14: return 9007199254740992.0;      /* 2^53 */
    default: return 1e-300;
    }
}

/* a small, noisy, general problem */
static void problem(double *x1, double *x2, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double X = -1.0 + 0.23 * (double)(i % 9), Y = -1.0 + 0.29 * (double)(i / 9);
        double Z = 6.0 + (X < 0 ? X : -X) + 0.01 * (double)((i * 7) % 5);
        double Xr = 0.97 * X + 0.24 * Z - 1.0, Zr = -0.24 * X + 0.97 * Z + 0.3;
        x1[2 * i] = 300.0 + 800.0 * X / Z;
        x1[2 * i + 1] = 300.0 + 800.0 * Y / Z;
        x2[2 * i] = 300.0 + 800.0 * Xr / Zr + 0.3 * (double)((i * 5) % 3 - 1);
        x2[2 * i + 1] = 300.0 + 800.0 * (Y + 0.05) / Zr;
    }
}

typedef struct side {
    int recon; /* 0 epi_fmat, 1 epi_recon: the side of epi_specs */
    const epi_param_spec *spec;
    size_t count;
    double model[MAXP], lo[MAXP], hi[MAXP];
    epi_fmat *f;  /* one of the two is set */
    epi_recon *r;
} side;

static epi_status p_set(side *s, int key, double v)
{
    return s->f ? epi_fmat_set_param(s->f, (epi_fmat_param)key, v) : epi_recon_set_param(s->r, (epi_recon_param)key, v);
}

static epi_status p_get(const side *s, int key, double *v)
{
    return s->f ? epi_fmat_get_param(s->f, (epi_fmat_param)key, v)
                : epi_recon_get_param(s->r, (epi_recon_param)key, v);
}

static epi_status p_bounds(const side *s, int key, double *lo, double *hi)
{
    return s->f ? epi_fmat_param_bounds((epi_fmat_param)key, lo, hi)
                : epi_recon_param_bounds((epi_recon_param)key, lo, hi);
}

static epi_status p_info(const side *s, int key, const char **name, int *kind, double *def, double *lo, double *hi)
{
    return s->f ? epi_fmat_param_info((epi_fmat_param)key, name, kind, def, lo, hi, NULL)
                : epi_recon_param_info((epi_recon_param)key, name, kind, def, lo, hi, NULL);
}

static epi_status p_choice(const side *s, int key, size_t index, const char **name, double *value)
{
    return s->f ? epi_fmat_param_choice((epi_fmat_param)key, index, name, value, NULL)
                : epi_recon_param_choice((epi_recon_param)key, index, name, value, NULL);
}

/* the query of parameter idx agrees with the bounds and with set_param */
static void check_query(side *s, size_t idx, uint32_t pick)
{
    const char *name = NULL, *cname = NULL;
    int kind = -1, key = s->spec[idx].key, k2 = 0;
    double def = NAN, lo = NAN, hi = NAN, cv = NAN;
    size_t c, nc = 0;
    EPI_FZ_ASSERT(p_info(s, key, &name, &kind, &def, &lo, &hi) == EPI_OK, "info of %s", s->spec[idx].name);
    EPI_FZ_ASSERT(p_info(s, key, NULL, NULL, NULL, NULL, NULL) == EPI_OK, "info with NULL outputs");
    EPI_FZ_ASSERT(name != NULL && kind == s->spec[idx].kind, "info of %s: kind %d", s->spec[idx].name, kind);
    EPI_FZ_ASSERT(epi_fz_same_bits(&lo, &s->lo[idx], 1) && epi_fz_same_bits(&hi, &s->hi[idx], 1),
                  "info bounds of %s differ from param_bounds", name);
    EPI_FZ_ASSERT(epi_spec_valid_value(s->recon, &s->spec[idx], def, lo, hi), "default of %s = %g", name, def);
    EPI_FZ_ASSERT((s->f ? epi_fmat_param_key(idx, &k2) : epi_recon_param_key(idx, &k2)) == EPI_OK && k2 == key,
                  "key %zu", idx);
    EPI_FZ_ASSERT((s->f ? epi_fmat_param_key(s->count + pick % 4, &k2) : epi_recon_param_key(s->count + pick % 4, &k2)) ==
                      EPI_E_INVALID_ARG,
                  "key past the end");
    while (p_choice(s, key, nc, NULL, NULL) == EPI_OK && nc < 1000)
        nc++;
    EPI_FZ_ASSERT((kind == EPI_PARAM_ENUM) == (nc > 0), "%s: kind %d with %zu choices", name, kind, nc);
    if (nc == 0)
        return;
    c = pick % nc;
    EPI_FZ_ASSERT(p_choice(s, key, c, &cname, &cv) == EPI_OK && cname != NULL, "choice %zu of %s", c, name);
    EPI_FZ_ASSERT(p_set(s, key, cv) == EPI_OK, "choice %s of %s rejected", cname, name);
    s->model[idx] = cv;
}

static const char *p_message(const side *s)
{
    return s->f ? epi_fmat_last_message(s->f) : epi_recon_last_message(s->r);
}

static void init_side(side *s)
{
    size_t k;
    for (k = 0; k < s->count; k++) {
        int key = s->spec[k].key;
        EPI_FZ_ASSERT(p_bounds(s, key, &s->lo[k], &s->hi[k]) == EPI_OK, "bounds of %s", s->spec[k].name);
        EPI_FZ_ASSERT(s->lo[k] <= s->hi[k], "%s: lo %g > hi %g", s->spec[k].name, s->lo[k], s->hi[k]);
        EPI_FZ_ASSERT(p_get(s, key, &s->model[k]) == EPI_OK, "get %s", s->spec[k].name);
        EPI_FZ_ASSERT(epi_spec_valid_value(s->recon, &s->spec[k], s->model[k], s->lo[k], s->hi[k]),
                      "default of %s = %g is not a valid value", s->spec[k].name, s->model[k]);
    }
}

/* estimate on the fmat side with its current parameters, and again on a
 * fresh handle with the same parameters */
static void estimate_twice(const side *s, const double *x1, const double *x2, size_t n)
{
    double F1[9], F2[9];
    epi_status s1, s2;
    epi_fmat *e2;
    size_t j;
    for (j = 0; j < s->count; j++) {
        int key = s->spec[j].key;
        double v = s->model[j];
        /* a long loop or a long robust search proves nothing more here */
        if ((key == EPI_FMAT_MAX_ITER && v > 200) || (key == EPI_FMAT_ROBUST_MAX_TRIALS && v > 2000) ||
            (key == EPI_FMAT_TOL && v < 1e-14))
            return;
    }
    s1 = epi_fmat_estimate(s->f, x1, x2, n, F1);
    EPI_FZ_ASSERT(epi_fz_status_in(s1, estimate_statuses, EPI_FZ_COUNT(estimate_statuses)), "estimate gave %d (%s)",
                  s1, epi_fmat_last_message(s->f));
    e2 = epi_fmat_create();
    EPI_FZ_ASSERT(e2 != NULL, "create");
    for (j = 0; j < s->count; j++)
        EPI_FZ_ASSERT(epi_fmat_set_param(e2, (epi_fmat_param)s->spec[j].key, s->model[j]) == EPI_OK,
                      "the model's value of %s is rejected", s->spec[j].name);
    s2 = epi_fmat_estimate(e2, x1, x2, n, F2);
    EPI_FZ_ASSERT(s1 == s2, "status %d then %d", s1, s2);
    if (s1 >= 0) {
        epi_fz_check_F(F1);
        EPI_FZ_ASSERT(epi_fz_same_bits(F1, F2, 9), "F differs between handles");
    }
    epi_fmat_free(e2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static side sides[2];
    double x1[2 * 40], x2[2 * 40];
    epi_fz p;
    int ops = 0, h;
    size_t k;

    memset(sides, 0, sizeof sides);
    sides[0].spec = epi_fmat_param_spec;
    sides[0].count = EPI_NFMAT_PARAMS;
    sides[0].f = epi_fmat_create();
    sides[1].recon = 1;
    sides[1].spec = epi_recon_param_spec;
    sides[1].count = EPI_NRECON_PARAMS;
    sides[1].r = epi_recon_create();
    EPI_FZ_ASSERT(sides[0].f != NULL && sides[1].r != NULL, "create returned NULL");
    init_side(&sides[0]);
    init_side(&sides[1]);
    problem(x1, x2, 40);
    epi_fz_init(&p, data, size);

    while (p.size > 0 && ops++ < 256) {
        side *s = &sides[epi_fz_range(&p, 0, 1)];
        int op = (int)epi_fz_range(&p, 0, 7);
        size_t idx = epi_fz_range(&p, 0, (uint32_t)s->count - 1);
        int key = s->spec[idx].key, integer = s->spec[idx].integer;
        double v = 0, a = 0, b = 0;
        epi_status st;
        switch (op) {
        case 0: /* set a value derived from the bounds */
        case 1: {
            double lo = s->lo[idx], hi = s->hi[idx];
            switch (epi_fz_range(&p, 0, 7)) {
            case 0: v = lo; break;
            case 1: v = hi; break;
            case 2: v = nextafter(lo, -INFINITY); break;
            case 3: v = nextafter(hi, INFINITY); break;
            case 4: v = nextafter(lo, INFINITY); break;
            case 5: v = nextafter(hi, -INFINITY); break;
            case 6: v = interesting(epi_fz_range(&p, 0, 255)); break;
            default: v = lo + (hi - lo) * (epi_fz_range(&p, 0, 65535) / 65535.0); break;
            }
            if (op == 1 && integer)
                v = floor(v);
            goto do_set;
        }
        case 2: /* set a raw double */
            v = epi_fz_front_double(&p);
        do_set:
            st = p_set(s, key, v);
            if (epi_spec_valid_value(s->recon, &s->spec[idx], v, s->lo[idx], s->hi[idx])) {
                EPI_FZ_ASSERT(st == EPI_OK, "set %s = %.17g gave %d", s->spec[idx].name, v, st);
                s->model[idx] = v;
            } else {
                EPI_FZ_ASSERT(st == EPI_E_INVALID_ARG, "set %s = %.17g gave %d", s->spec[idx].name, v, st);
                EPI_FZ_ASSERT(p_message(s)[0] != '\0', "no message for a rejected value");
            }
            break;
        case 3: /* get and compare with the model */
            st = p_get(s, key, &v);
            EPI_FZ_ASSERT(st == EPI_OK, "get %s gave %d", s->spec[idx].name, st);
            EPI_FZ_ASSERT(epi_fz_same_bits(&v, &s->model[idx], 1), "%s: %.17g, model %.17g", s->spec[idx].name, v,
                          s->model[idx]);
            EPI_FZ_ASSERT(p_get(s, key, NULL) == EPI_E_INVALID_ARG, "NULL value_out");
            EPI_FZ_ASSERT((s->f ? epi_fmat_get_param(NULL, (epi_fmat_param)key, &v)
                                : epi_recon_get_param(NULL, (epi_recon_param)key, &v)) == EPI_E_INVALID_ARG,
                          "NULL handle");
            break;
        case 4: /* bounds are constant */
            st = p_bounds(s, key, &a, &b);
            EPI_FZ_ASSERT(st == EPI_OK && epi_fz_same_bits(&a, &s->lo[idx], 1) && epi_fz_same_bits(&b, &s->hi[idx], 1),
                          "bounds of %s changed", s->spec[idx].name);
            EPI_FZ_ASSERT(p_bounds(s, key, NULL, &b) == EPI_E_INVALID_ARG, "NULL lo");
            EPI_FZ_ASSERT(p_bounds(s, key, &a, NULL) == EPI_E_INVALID_ARG, "NULL hi");
            EPI_FZ_ASSERT((s->f ? epi_fmat_set_param(NULL, (epi_fmat_param)key, s->model[idx])
                                : epi_recon_set_param(NULL, (epi_recon_param)key, s->model[idx])) == EPI_E_INVALID_ARG,
                          "NULL set");
            break;
        case 5: { /* an unknown key: rejected everywhere, the model is unchanged */
            int bad = bad_keys[epi_fz_range(&p, 0, (uint32_t)EPI_FZ_COUNT(bad_keys) - 1)];
            v = 7.0;
            EPI_FZ_ASSERT(p_set(s, bad, 1.0) == EPI_E_INVALID_ARG, "set bad key %d", bad);
            EPI_FZ_ASSERT(p_get(s, bad, &v) == EPI_E_INVALID_ARG && v == 7.0, "get bad key %d", bad);
            EPI_FZ_ASSERT(p_bounds(s, bad, &a, &b) == EPI_E_INVALID_ARG, "bounds of bad key %d", bad);
            EPI_FZ_ASSERT(p_info(s, bad, NULL, NULL, NULL, NULL, NULL) == EPI_E_INVALID_ARG, "info of bad key %d", bad);
            EPI_FZ_ASSERT(p_choice(s, bad, 0, NULL, NULL) == EPI_E_INVALID_ARG, "choice of bad key %d", bad);
            if (bad < 200 || bad >= 500) /* also not a result key */
                EPI_FZ_ASSERT((s->f ? epi_fmat_get_info(s->f, (epi_fmat_info)bad, &v)
                                    : epi_recon_get_info(s->r, (epi_recon_info)bad, &v)) == EPI_E_INVALID_ARG,
                              "info of bad key %d", bad);
            break;
        }
        case 6: /* the query */
            check_query(s, idx, epi_fz_range(&p, 0, 255));
            break;
        default:
            if (s->f != NULL)
                estimate_twice(s, x1, x2, 40);
            break;
        }
    }
    /* the model and the handles agree at the end */
    for (h = 0; h < 2; h++)
        for (k = 0; k < sides[h].count; k++) {
            double v = 0;
            p_get(&sides[h], sides[h].spec[k].key, &v);
            EPI_FZ_ASSERT(epi_fz_same_bits(&v, &sides[h].model[k], 1), "%s differs from the model",
                          sides[h].spec[k].name);
        }
    epi_fmat_free(sides[0].f);
    epi_recon_free(sides[1].r);
    return 0;
}
