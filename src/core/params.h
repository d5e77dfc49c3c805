/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The parameter engine: every handle's parameters are one declarative
 * table (src/<module>/<module>_params.def, instantiated by
 * param_table.inc), from which set/get/bounds, the public info query and
 * the documentation are all derived. A parameter's name, kind, default,
 * bounds and one-line doc exist nowhere else.
 */
#ifndef EPI_CORE_PARAMS_H
#define EPI_CORE_PARAMS_H

#include "../internal.h"

/* one row of a .def file */
typedef struct epi__param_def {
    int key;
    const char *name; /* lower_snake_case: the spelling of every binding and of the CLI */
    int kind;         /* enum epi_param_kind */
    double def, lo, hi; /* lo, hi unused for ENUM (the choices give them) and FLAG (0, 1) */
    const char *doc;
} epi__param_def;

/* a named value of an ENUM parameter */
typedef struct epi__param_choice {
    int key; /* the parameter */
    int value;
    const char *name;
    const char *doc;
} epi__param_choice_def;

typedef struct epi__param_table {
    const char *handle; /* "epi_fmat", for messages */
    const epi__param_def *defs;
    size_t count;
    const epi__param_choice_def *choices;
    size_t nchoices;
} epi__param_table;

/** Row of @p key in the table, or -1 if the key is unknown. */
int epi__param_index(const epi__param_table *t, int key);
size_t epi__param_count(const epi__param_table *t);
/** values[row] = the default of each row. */
void epi__param_defaults(const epi__param_table *t, double *values);
/** Check @p value against the row of @p key (known key, not NaN, bounds,
 *  integer, member of the choices) and store it; the message names the
 *  parameter and what it accepts. On failure values[] is unchanged. */
epi_status epi__param_set(const epi__param_table *t, double *values, int key, double value, epi__msg *msg);
epi_status epi__param_get(const epi__param_table *t, const double *values, int key, double *value_out);
epi_status epi__param_bounds(const epi__param_table *t, int key, double *lo_out, double *hi_out);
/** Every output may be NULL. */
epi_status epi__param_info(const epi__param_table *t, int key, const char **name_out, int *kind_out,
                           double *default_out, double *lo_out, double *hi_out, const char **doc_out);
epi_status epi__param_key(const epi__param_table *t, size_t index, int *key_out);
/** The index-th choice of the ENUM parameter @p key; every output may be NULL. */
epi_status epi__param_choice(const epi__param_table *t, int key, size_t index, const char **name_out,
                             double *value_out, const char **doc_out);
/** Name of the choice @p value of the ENUM parameter @p key, or NULL. */
const char *epi__param_choice_name(const epi__param_table *t, int key, double value);

#endif /* EPI_CORE_PARAMS_H */
