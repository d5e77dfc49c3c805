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
#define EPI__PARAM_PUBLIC epi_emat /* defines epi_emat_param_bounds, _count, _key, _info, _choice */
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

