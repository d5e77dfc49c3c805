/*
 * Instantiates a parameter table from an X-macro file (params.h explains
 * the engine). The including file defines:
 *   EPI__PARAM_DEF      the .def file, a string literal relative to src/ ("fmat/fmat_params.def")
 *   EPI__PARAM_TABLE    the name of the table (a static const epi__param_table)
 *   EPI__PARAM_HANDLE   the handle's name for messages ("epi_fmat")
 *   EPI__PARAM_PUBLIC   optional: the public prefix (epi_fmat); then the table's
 *                       public static queries are defined here:
 *                       <prefix>_param_bounds, _param_count, _param_key,
 *                       _param_info and _param_choice (epipolar.h)
 * Row macros of a .def file:
 *   EPI_PARAM_ENUM(key, "name", default, "doc")        one of its EPI_CHOICE values
 *   EPI_PARAM_FLAG(key, "name", default, "doc")        0 or 1
 *   EPI_PARAM_INT(key, "name", default, lo, hi, "doc")  an integer in [lo, hi]
 *   EPI_PARAM_REAL(key, "name", default, lo, hi, "doc") a real in [lo, hi]
 *   EPI_CHOICE(key, value, "name", "doc")              a named value of ENUM key
 * (no include guard: included once per table)
 */
#include "params.h"

#define EPI__PT_CAT2(a, b) a##b
#define EPI__PT_CAT(a, b) EPI__PT_CAT2(a, b)

static const epi__param_def EPI__PT_CAT(EPI__PARAM_TABLE, _defs)[] = {
#define EPI_PARAM_ENUM(k, n, d, doc) { k, n, EPI_PARAM_ENUM, d, 0, 0, doc },
#define EPI_PARAM_FLAG(k, n, d, doc) { k, n, EPI_PARAM_FLAG, d, 0, 1, doc },
#define EPI_PARAM_INT(k, n, d, lo, hi, doc) { k, n, EPI_PARAM_INTEGER, d, lo, hi, doc },
#define EPI_PARAM_REAL(k, n, d, lo, hi, doc) { k, n, EPI_PARAM_REAL, d, lo, hi, doc },
#define EPI_CHOICE(k, v, n, doc)
#include EPI__PARAM_DEF
#undef EPI_PARAM_ENUM
#undef EPI_PARAM_FLAG
#undef EPI_PARAM_INT
#undef EPI_PARAM_REAL
#undef EPI_CHOICE
};

static const epi__param_choice_def EPI__PT_CAT(EPI__PARAM_TABLE, _choices)[] = {
#define EPI_PARAM_ENUM(k, n, d, doc)
#define EPI_PARAM_FLAG(k, n, d, doc)
#define EPI_PARAM_INT(k, n, d, lo, hi, doc)
#define EPI_PARAM_REAL(k, n, d, lo, hi, doc)
#define EPI_CHOICE(k, v, n, doc) { k, v, n, doc },
#include EPI__PARAM_DEF
    { 0, 0, NULL, NULL } /* end (a table without choices stays valid C) */
#undef EPI_PARAM_ENUM
#undef EPI_PARAM_FLAG
#undef EPI_PARAM_INT
#undef EPI_PARAM_REAL
#undef EPI_CHOICE
};

static const epi__param_table EPI__PARAM_TABLE = {
    EPI__PARAM_HANDLE,
    EPI__PT_CAT(EPI__PARAM_TABLE, _defs),
    sizeof EPI__PT_CAT(EPI__PARAM_TABLE, _defs) / sizeof EPI__PT_CAT(EPI__PARAM_TABLE, _defs)[0],
    EPI__PT_CAT(EPI__PARAM_TABLE, _choices),
    sizeof EPI__PT_CAT(EPI__PARAM_TABLE, _choices) / sizeof EPI__PT_CAT(EPI__PARAM_TABLE, _choices)[0] - 1,
};

#ifdef EPI__PARAM_PUBLIC
#define EPI__PT_FN(suffix) EPI__PT_CAT(EPI__PARAM_PUBLIC, suffix)
#define EPI__PT_KEY EPI__PT_FN(_param) /* the public enum type: epi_fmat_param */

epi_status EPI__PT_FN(_param_bounds)(EPI__PT_KEY p, double *lo_out, double *hi_out)
{
    return epi__param_bounds(&EPI__PARAM_TABLE, (int)p, lo_out, hi_out);
}

size_t EPI__PT_FN(_param_count)(void) { return epi__param_count(&EPI__PARAM_TABLE); }

epi_status EPI__PT_FN(_param_key)(size_t index, int *key_out)
{
    return epi__param_key(&EPI__PARAM_TABLE, index, key_out);
}

epi_status EPI__PT_FN(_param_info)(EPI__PT_KEY p, const char **name_out, int *kind_out, double *default_out,
                                   double *lo_out, double *hi_out, const char **doc_out)
{
    return epi__param_info(&EPI__PARAM_TABLE, (int)p, name_out, kind_out, default_out, lo_out, hi_out, doc_out);
}

epi_status EPI__PT_FN(_param_choice)(EPI__PT_KEY p, size_t index, const char **name_out, double *value_out,
                                     const char **doc_out)
{
    return epi__param_choice(&EPI__PARAM_TABLE, (int)p, index, name_out, value_out, doc_out);
}

#undef EPI__PT_KEY
#undef EPI__PT_FN
#endif

#undef EPI__PT_CAT
#undef EPI__PT_CAT2
