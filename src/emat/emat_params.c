/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The parameter table of epi_emat, instantiated from emat_params.def by
 * the parameter engine (core/param_table.inc), and the public parameter
 * functions over it.
 */
#include "emat_handle.h"

#define EPI__PARAM_DEF "emat/emat_params.def" /* relative to src/ */
#define EPI__PARAM_TABLE epi__emat_param_table
#define EPI__PARAM_HANDLE "epi_emat"
#include "../core/param_table.inc"

/* the compile-time size of the handle's array must hold the table */
typedef char epi__emat_param_size_check[sizeof epi__emat_param_table_defs / sizeof epi__emat_param_table_defs[0] <=
                                                EPI__EMAT_NPARAM
                                            ? 1
                                            : -1];

int epi__emat_param_index(int key) { return epi__param_index(&epi__emat_param_table, key); }

void epi__emat_param_defaults(double *values) { epi__param_defaults(&epi__emat_param_table, values); }

epi_status epi__emat_param_set(double *values, int key, double value, epi__msg *msg)
{
    return epi__param_set(&epi__emat_param_table, values, key, value, msg);
}

epi_status epi_emat_param_bounds(epi_emat_param p, double *lo_out, double *hi_out)
{
    return epi__param_bounds(&epi__emat_param_table, (int)p, lo_out, hi_out);
}

size_t epi_emat_param_count(void) { return epi__param_count(&epi__emat_param_table); }

epi_status epi_emat_param_key(size_t index, int *key_out)
{
    return epi__param_key(&epi__emat_param_table, index, key_out);
}

epi_status epi_emat_param_info(epi_emat_param p, const char **name_out, int *kind_out, double *default_out,
                               double *lo_out, double *hi_out, const char **doc_out)
{
    return epi__param_info(&epi__emat_param_table, (int)p, name_out, kind_out, default_out, lo_out, hi_out,
                           doc_out);
}

epi_status epi_emat_param_choice(epi_emat_param p, size_t index, const char **name_out, double *value_out,
                                 const char **doc_out)
{
    return epi__param_choice(&epi__emat_param_table, (int)p, index, name_out, value_out, doc_out);
}
