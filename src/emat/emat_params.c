/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The parameter table of epi_emat, instantiated from emat_params.def, and
 * the public parameter functions over it: lookup, bounds, checks (NaN,
 * bounds, integers, enum membership), introspection.
 */
#include <math.h>

#include "emat_handle.h"

enum { EPI__KIND_REAL = 0, EPI__KIND_INTEGER = 1, EPI__KIND_ENUM = 2, EPI__KIND_FLAG = 3 };

typedef struct epi__emat_row {
    int key, kind;
    const char *name;
    double def, lo, hi;
    const char *doc;
} epi__emat_row;

typedef struct epi__emat_choice_row {
    int key;
    double value;
    const char *name, *doc;
} epi__emat_choice_row;

#define EPI_PARAM_ENUM(key, name, def, doc) { key, EPI__KIND_ENUM, name, def, 0, 0, doc },
#define EPI_PARAM_FLAG(key, name, def, doc) { key, EPI__KIND_FLAG, name, def, 0, 1, doc },
#define EPI_PARAM_INT(key, name, def, lo, hi, doc) { key, EPI__KIND_INTEGER, name, def, lo, hi, doc },
#define EPI_PARAM_REAL(key, name, def, lo, hi, doc) { key, EPI__KIND_REAL, name, def, lo, hi, doc },
#define EPI_CHOICE(key, value, name, doc)
static const epi__emat_row epi__emat_rows[] = {
#include "emat_params.def"
};
#undef EPI_PARAM_ENUM
#undef EPI_PARAM_FLAG
#undef EPI_PARAM_INT
#undef EPI_PARAM_REAL
#undef EPI_CHOICE

#define EPI_PARAM_ENUM(key, name, def, doc)
#define EPI_PARAM_FLAG(key, name, def, doc)
#define EPI_PARAM_INT(key, name, def, lo, hi, doc)
#define EPI_PARAM_REAL(key, name, def, lo, hi, doc)
#define EPI_CHOICE(key, value, name, doc) { key, value, name, doc },
static const epi__emat_choice_row epi__emat_choices[] = {
#include "emat_params.def"
};
#undef EPI_PARAM_ENUM
#undef EPI_PARAM_FLAG
#undef EPI_PARAM_INT
#undef EPI_PARAM_REAL
#undef EPI_CHOICE

#define EPI__NROWS (sizeof epi__emat_rows / sizeof epi__emat_rows[0])
#define EPI__NCHOICES (sizeof epi__emat_choices / sizeof epi__emat_choices[0])

/* the compile-time size of the handle's array must hold the table */
typedef char epi__emat_param_size_check[EPI__NROWS <= EPI__EMAT_NPARAM ? 1 : -1];

int epi__emat_param_index(int key)
{
    size_t i;
    for (i = 0; i < EPI__NROWS; i++)
        if (epi__emat_rows[i].key == key)
            return (int)i;
    return -1;
}

void epi__emat_param_defaults(double *values)
{
    size_t i;
    for (i = 0; i < EPI__NROWS; i++)
        values[i] = epi__emat_rows[i].def;
}

static void epi__emat_enum_bounds(int key, double *lo, double *hi)
{
    size_t i;
    int first = 1;
    for (i = 0; i < EPI__NCHOICES; i++)
        if (epi__emat_choices[i].key == key) {
            if (first || epi__emat_choices[i].value < *lo)
                *lo = epi__emat_choices[i].value;
            if (first || epi__emat_choices[i].value > *hi)
                *hi = epi__emat_choices[i].value;
            first = 0;
        }
}

static void epi__emat_bounds_of(int row, double *lo, double *hi)
{
    *lo = epi__emat_rows[row].lo;
    *hi = epi__emat_rows[row].hi;
    if (epi__emat_rows[row].kind == EPI__KIND_ENUM)
        epi__emat_enum_bounds(epi__emat_rows[row].key, lo, hi);
}

epi_status epi__emat_param_set(double *values, int key, double value, epi__msg *msg)
{
    const int row = epi__emat_param_index(key);
    double lo, hi;
    size_t i;
    int found = 0;
    EPI_FAIL_IF(row < 0, msg, EPI_E_INVALID_ARG, "unknown epi_emat parameter %d", key);
    EPI_FAIL_IF(isnan(value), msg, EPI_E_INVALID_ARG, "%s: NaN is not a value", epi__emat_rows[row].name);
    epi__emat_bounds_of(row, &lo, &hi);
    EPI_FAIL_IF(!(value >= lo && value <= hi), msg, EPI_E_INVALID_ARG, "%s = %g is outside [%g, %g]",
                epi__emat_rows[row].name, value, lo, hi);
    if (epi__emat_rows[row].kind != EPI__KIND_REAL)
        EPI_FAIL_IF(!epi__is_integer(value), msg, EPI_E_INVALID_ARG, "%s must be an integer, got %g",
                    epi__emat_rows[row].name, value);
    if (epi__emat_rows[row].kind == EPI__KIND_ENUM) {
        for (i = 0; i < EPI__NCHOICES; i++)
            if (epi__emat_choices[i].key == key && epi__emat_choices[i].value == value)
                found = 1;
        EPI_FAIL_IF(!found, msg, EPI_E_INVALID_ARG, "%s = %g is not one of its choices (none 0, ransac 1, "
                    "msac 2, lo_ransac 4)", epi__emat_rows[row].name, value);
    }
    values[row] = value;
    return EPI_OK;
}

epi_status epi_emat_param_bounds(epi_emat_param p, double *lo_out, double *hi_out)
{
    const int row = epi__emat_param_index((int)p);
    double lo, hi;
    if (row < 0 || lo_out == NULL || hi_out == NULL)
        return EPI_E_INVALID_ARG;
    epi__emat_bounds_of(row, &lo, &hi);
    *lo_out = lo;
    *hi_out = hi;
    return EPI_OK;
}

size_t epi_emat_param_count(void) { return EPI__NROWS; }

epi_status epi_emat_param_key(size_t index, int *key_out)
{
    if (key_out == NULL || index >= EPI__NROWS)
        return EPI_E_INVALID_ARG;
    *key_out = epi__emat_rows[index].key;
    return EPI_OK;
}

epi_status epi_emat_param_info(epi_emat_param p, const char **name_out, int *kind_out, double *default_out,
                               double *lo_out, double *hi_out, const char **doc_out)
{
    const int row = epi__emat_param_index((int)p);
    double lo, hi;
    if (row < 0)
        return EPI_E_INVALID_ARG;
    epi__emat_bounds_of(row, &lo, &hi);
    if (name_out != NULL)
        *name_out = epi__emat_rows[row].name;
    if (kind_out != NULL)
        *kind_out = epi__emat_rows[row].kind;
    if (default_out != NULL)
        *default_out = epi__emat_rows[row].def;
    if (lo_out != NULL)
        *lo_out = lo;
    if (hi_out != NULL)
        *hi_out = hi;
    if (doc_out != NULL)
        *doc_out = epi__emat_rows[row].doc;
    return EPI_OK;
}

epi_status epi_emat_param_choice(epi_emat_param p, size_t index, const char **name_out, double *value_out,
                                 const char **doc_out)
{
    size_t i, k = 0;
    for (i = 0; i < EPI__NCHOICES; i++)
        if (epi__emat_choices[i].key == (int)p) {
            if (k == index) {
                if (name_out != NULL)
                    *name_out = epi__emat_choices[i].name;
                if (value_out != NULL)
                    *value_out = epi__emat_choices[i].value;
                if (doc_out != NULL)
                    *doc_out = epi__emat_choices[i].doc;
                return EPI_OK;
            }
            k++;
        }
    return EPI_E_INVALID_ARG;
}
