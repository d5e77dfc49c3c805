/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The parameters of both handles as the library reports them
 * (epi_<handle>_param_count, _key, _info, _choice): key, kind and name, for
 * the fuzz targets and tests/reliability. Nothing here is a second list:
 * tests/check_params.c checks that the query agrees with what set_param
 * enforces, and these targets check every call against the query.
 */
#ifndef EPI_PARAM_QUERY_H
#define EPI_PARAM_QUERY_H

#include <math.h>

#include "epipolar.h"

#define EPI_SPEC_MAX 64

typedef struct epi_param_spec {
    int key;
    int kind;    /* enum epi_param_kind */
    int integer; /* 1 if only integer values are valid (every kind but REAL) */
    const char *name;
} epi_param_spec;

typedef struct epi_param_specs {
    size_t count;
    epi_param_spec p[EPI_SPEC_MAX];
} epi_param_specs;

/* the table of epi_fmat (recon = 0) or epi_recon, read once */
static inline const epi_param_specs *epi_specs(int recon)
{
    static epi_param_specs t[2];
    static int loaded[2];
    if (!loaded[recon]) {
        size_t i, n = recon ? epi_recon_param_count() : epi_fmat_param_count();
        epi_param_specs *s = &t[recon];
        s->count = 0;
        for (i = 0; i < n && i < EPI_SPEC_MAX; i++) {
            epi_param_spec *ps = &s->p[s->count];
            int key;
            if ((recon ? epi_recon_param_key(i, &key) : epi_fmat_param_key(i, &key)) != EPI_OK)
                break;
            ps->key = key;
            if ((recon ? epi_recon_param_info((epi_recon_param)key, &ps->name, &ps->kind, NULL, NULL, NULL, NULL)
                       : epi_fmat_param_info((epi_fmat_param)key, &ps->name, &ps->kind, NULL, NULL, NULL, NULL)) !=
                EPI_OK)
                break;
            ps->integer = ps->kind != EPI_PARAM_REAL;
            s->count++;
        }
        loaded[recon] = 1;
    }
    return &t[recon];
}

#define epi_fmat_param_spec (epi_specs(0)->p)
#define EPI_NFMAT_PARAMS (epi_specs(0)->count)
#define epi_recon_param_spec (epi_specs(1)->p)
#define EPI_NRECON_PARAMS (epi_specs(1)->count)

static inline int epi_spec_integer(const epi_param_spec *spec, size_t count, int key)
{
    size_t k;
    for (k = 0; k < count; k++)
        if (spec[k].key == key)
            return spec[k].integer;
    return 0;
}

/* 1 if v is a choice of the ENUM parameter key of epi_fmat (recon = 0) or epi_recon */
static inline int epi_spec_is_choice(int recon, int key, double v)
{
    size_t c;
    double cv;
    for (c = 0; (recon ? epi_recon_param_choice((epi_recon_param)key, c, NULL, &cv, NULL)
                       : epi_fmat_param_choice((epi_fmat_param)key, c, NULL, &cv, NULL)) == EPI_OK;
         c++)
        if (cv == v)
            return 1;
    return 0;
}

/* Valid-value rule of the query: inside the bounds, an integer for every
 * kind but REAL, a choice for an ENUM (NaN is outside every bound). */
static inline int epi_spec_valid_value(int recon, const epi_param_spec *ps, double v, double lo, double hi)
{
    if (!(v >= lo && v <= hi) || (ps->integer && floor(v) != v))
        return 0;
    return ps->kind != EPI_PARAM_ENUM || epi_spec_is_choice(recon, ps->key, v);
}

#endif
