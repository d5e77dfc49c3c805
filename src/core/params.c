/* SPDX-License-Identifier: BSD-3-Clause */
/* The parameter engine (params.h): checks and queries over a handle's
 * declarative parameter table. */
#include <math.h>
#include <stdio.h>

#include "params.h"

int epi__param_index(const epi__param_table *t, int key)
{
    size_t i;
    for (i = 0; i < t->count; i++)
        if (t->defs[i].key == key)
            return (int)i;
    return -1;
}

size_t epi__param_count(const epi__param_table *t) { return t->count; }

void epi__param_defaults(const epi__param_table *t, double *values)
{
    size_t i;
    for (i = 0; i < t->count; i++)
        values[i] = t->defs[i].def;
}

/* 1 if @p value is a choice of ENUM parameter @p key */
static int epi__param_is_choice(const epi__param_table *t, int key, double value)
{
    size_t i;
    for (i = 0; i < t->nchoices; i++)
        if (t->choices[i].key == key && (double)t->choices[i].value == value)
            return 1;
    return 0;
}

/* bounds of row @p d: given for INTEGER and REAL, 0..1 for FLAG, the
 * smallest and largest choice for ENUM */
static void epi__param_range(const epi__param_table *t, const epi__param_def *d, double *lo, double *hi)
{
    size_t i;
    int any = 0;
    *lo = d->lo;
    *hi = d->hi;
    if (d->kind != EPI_PARAM_ENUM)
        return;
    for (i = 0; i < t->nchoices; i++) {
        double v = (double)t->choices[i].value;
        if (t->choices[i].key != d->key)
            continue;
        if (!any || v < *lo)
            *lo = v;
        if (!any || v > *hi)
            *hi = v;
        any = 1;
    }
}

/* the choices of an ENUM parameter as "a, b or c" into buf */
static void epi__param_choice_list(const epi__param_table *t, int key, char *buf, size_t size)
{
    size_t i, len = 0, k = 0, total = 0;
    buf[0] = '\0';
    for (i = 0; i < t->nchoices; i++)
        total += t->choices[i].key == key;
    for (i = 0; i < t->nchoices && len + 1 < size; i++) {
        int w;
        if (t->choices[i].key != key)
            continue;
        w = snprintf(buf + len, size - len, "%s\"%s\"", k == 0 ? "" : (k + 1 == total ? " or " : ", "),
                     t->choices[i].name);
        if (w < 0)
            break;
        len += (size_t)w;
        k++;
    }
}

epi_status epi__param_set(const epi__param_table *t, double *values, int key, double value, epi__msg *msg)
{
    int k = epi__param_index(t, key);
    const epi__param_def *d;
    double lo, hi;
    EPI_FAIL_IF(k < 0, msg, EPI_E_INVALID_ARG, "unknown parameter: the key is not one of this estimator's parameters");
    d = &t->defs[k];
    epi__param_range(t, d, &lo, &hi);
    if (d->kind == EPI_PARAM_ENUM) {
        if (!epi__param_is_choice(t, key, value)) {
            char list[EPI__MSG_SIZE];
            epi__param_choice_list(t, key, list, sizeof list);
            return epi__fail(msg, EPI_E_INVALID_ARG, "%s must be one of %s (values %g..%g), got %g", d->name,
                             list, lo, hi, value);
        }
    } else if (d->kind == EPI_PARAM_FLAG) {
        EPI_FAIL_IF(value != 0.0 && value != 1.0, msg, EPI_E_INVALID_ARG, "%s is a flag: 0 or 1, got %g",
                    d->name, value);
    } else {
        EPI_FAIL_IF(!(value >= lo && value <= hi), msg, EPI_E_INVALID_ARG, "%s must lie in [%g, %g], got %g",
                    d->name, lo, hi, value);
        EPI_FAIL_IF(d->kind == EPI_PARAM_INTEGER && !epi__is_integer(value), msg, EPI_E_INVALID_ARG,
                    "%s must be an integer, got %g", d->name, value);
    }
    values[k] = value;
    return EPI_OK;
}

epi_status epi__param_get(const epi__param_table *t, const double *values, int key, double *value_out)
{
    int k = epi__param_index(t, key);
    if (k < 0 || value_out == NULL)
        return EPI_E_INVALID_ARG;
    *value_out = values[k];
    return EPI_OK;
}

epi_status epi__param_bounds(const epi__param_table *t, int key, double *lo_out, double *hi_out)
{
    int k = epi__param_index(t, key);
    double lo, hi;
    if (k < 0 || lo_out == NULL || hi_out == NULL)
        return EPI_E_INVALID_ARG;
    epi__param_range(t, &t->defs[k], &lo, &hi);
    *lo_out = lo;
    *hi_out = hi;
    return EPI_OK;
}

epi_status epi__param_info(const epi__param_table *t, int key, const char **name_out, int *kind_out,
                           double *default_out, double *lo_out, double *hi_out, const char **doc_out)
{
    int k = epi__param_index(t, key);
    const epi__param_def *d;
    double lo, hi;
    if (k < 0)
        return EPI_E_INVALID_ARG;
    d = &t->defs[k];
    epi__param_range(t, d, &lo, &hi);
    if (name_out != NULL)
        *name_out = d->name;
    if (kind_out != NULL)
        *kind_out = d->kind;
    if (default_out != NULL)
        *default_out = d->def;
    if (lo_out != NULL)
        *lo_out = lo;
    if (hi_out != NULL)
        *hi_out = hi;
    if (doc_out != NULL)
        *doc_out = d->doc;
    return EPI_OK;
}

epi_status epi__param_key(const epi__param_table *t, size_t index, int *key_out)
{
    if (key_out == NULL || index >= t->count)
        return EPI_E_INVALID_ARG;
    *key_out = t->defs[index].key;
    return EPI_OK;
}

epi_status epi__param_choice(const epi__param_table *t, int key, size_t index, const char **name_out,
                             double *value_out, const char **doc_out)
{
    size_t i, k = 0;
    if (epi__param_index(t, key) < 0)
        return EPI_E_INVALID_ARG;
    for (i = 0; i < t->nchoices; i++) {
        if (t->choices[i].key != key)
            continue;
        if (k++ != index)
            continue;
        if (name_out != NULL)
            *name_out = t->choices[i].name;
        if (value_out != NULL)
            *value_out = (double)t->choices[i].value;
        if (doc_out != NULL)
            *doc_out = t->choices[i].doc;
        return EPI_OK;
    }
    return EPI_E_INVALID_ARG;
}

const char *epi__param_choice_name(const epi__param_table *t, int key, double value)
{
    size_t i;
    for (i = 0; i < t->nchoices; i++)
        if (t->choices[i].key == key && (double)t->choices[i].value == value)
            return t->choices[i].name;
    return NULL;
}
