/* SPDX-License-Identifier: BSD-3-Clause */
/* epipolar params: every handle's parameters as the library reports them
 * (epi_<handle>_param_info / _param_choice); with --markdown, the text of
 * docs/parameters.md (a ctest compares the two). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

typedef struct epi_cli_handle_params {
    const char *handle;
    size_t (*count)(void);
    epi_status (*key)(size_t index, int *key_out);
    epi_status (*info)(int key, const char **name, int *kind, double *def, double *lo, double *hi, const char **doc);
    epi_status (*choice)(int key, size_t index, const char **name, double *value, const char **doc);
} epi_cli_handle_params;

/* the public queries take their handle's key enum: adapt them to int keys */
static epi_status epi_cli_fmat_info(int key, const char **name, int *kind, double *def, double *lo, double *hi,
                                    const char **doc)
{
    return epi_fmat_param_info((epi_fmat_param)key, name, kind, def, lo, hi, doc);
}
static epi_status epi_cli_fmat_choice(int key, size_t index, const char **name, double *value, const char **doc)
{
    return epi_fmat_param_choice((epi_fmat_param)key, index, name, value, doc);
}
static epi_status epi_cli_recon_info(int key, const char **name, int *kind, double *def, double *lo, double *hi,
                                     const char **doc)
{
    return epi_recon_param_info((epi_recon_param)key, name, kind, def, lo, hi, doc);
}
static epi_status epi_cli_recon_choice(int key, size_t index, const char **name, double *value, const char **doc)
{
    return epi_recon_param_choice((epi_recon_param)key, index, name, value, doc);
}

static epi_status epi_cli_emat_info(int key, const char **name, int *kind, double *def, double *lo, double *hi,
                                    const char **doc)
{
    return epi_emat_param_info((epi_emat_param)key, name, kind, def, lo, hi, doc);
}
static epi_status epi_cli_emat_choice(int key, size_t index, const char **name, double *value, const char **doc)
{
    return epi_emat_param_choice((epi_emat_param)key, index, name, value, doc);
}
static epi_status epi_cli_hmat_info(int key, const char **name, int *kind, double *def, double *lo, double *hi,
                                    const char **doc)
{
    return epi_hmat_param_info((epi_hmat_param)key, name, kind, def, lo, hi, doc);
}
static epi_status epi_cli_hmat_choice(int key, size_t index, const char **name, double *value, const char **doc)
{
    return epi_hmat_param_choice((epi_hmat_param)key, index, name, value, doc);
}

static const epi_cli_handle_params epi_cli_handles[] = {
    { "epi_fmat", epi_fmat_param_count, epi_fmat_param_key, epi_cli_fmat_info, epi_cli_fmat_choice },
    { "epi_recon", epi_recon_param_count, epi_recon_param_key, epi_cli_recon_info, epi_cli_recon_choice },
    { "epi_emat", epi_emat_param_count, epi_emat_param_key, epi_cli_emat_info, epi_cli_emat_choice },
    { "epi_hmat", epi_hmat_param_count, epi_hmat_param_key, epi_cli_hmat_info, epi_cli_hmat_choice },
};

static const char *epi_cli_kind_name(int kind)
{
    switch (kind) {
    case EPI_PARAM_REAL: return "real";
    case EPI_PARAM_INTEGER: return "integer";
    case EPI_PARAM_ENUM: return "enum";
    case EPI_PARAM_FLAG: return "flag";
    default: return "?";
    }
}

/* the shortest of %.15g and %.17g that reads back as v */
static void epi_cli_num(char *buf, size_t size, double v)
{
    snprintf(buf, size, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, size, "%.17g", v);
}

/* the value of an ENUM parameter by its choice name, any other by %.17g */
static void epi_cli_value(char *buf, size_t size, const epi_cli_handle_params *h, int key, int kind, double v)
{
    const char *name;
    double value;
    size_t i;
    if (kind == EPI_PARAM_ENUM)
        for (i = 0; h->choice(key, i, &name, &value, NULL) == EPI_OK; i++)
            if (value == v) {
                snprintf(buf, size, "%s", name);
                return;
            }
    epi_cli_num(buf, size, v);
}

static void epi_cli_params_text(const epi_cli_handle_params *h)
{
    size_t i, c, n = h->count();
    printf("%s (%zu parameters)\n", h->handle, n);
    for (i = 0; i < n; i++) {
        const char *name, *doc, *cname, *cdoc;
        int key, kind;
        double def, lo, hi, cv;
        char dv[64], lv[32], hv[32];
        if (h->key(i, &key) != EPI_OK || h->info(key, &name, &kind, &def, &lo, &hi, &doc) != EPI_OK)
            continue;
        epi_cli_value(dv, sizeof dv, h, key, kind, def);
        epi_cli_num(lv, sizeof lv, lo);
        epi_cli_num(hv, sizeof hv, hi);
        printf("  %-24s %-7s default %s", name, epi_cli_kind_name(kind), dv);
        if (kind == EPI_PARAM_REAL || kind == EPI_PARAM_INTEGER)
            printf(", [%s, %s]", lv, hv);
        printf("\n      %s\n", doc);
        for (c = 0; h->choice(key, c, &cname, &cv, &cdoc) == EPI_OK; c++)
            printf("      %-16s (%g) %s\n", cname, cv, cdoc);
    }
}

/* a table cell: '|' escaped */
static void epi_cli_md(const char *text)
{
    for (; *text; text++) {
        if (*text == '|')
            putchar('\\');
        putchar(*text);
    }
}

static void epi_cli_params_markdown(const epi_cli_handle_params *h)
{
    size_t i, c, n = h->count();
    printf("## %s\n\n", h->handle);
    printf("| name | kind | default | bounds | meaning |\n|---|---|---|---|---|\n");
    for (i = 0; i < n; i++) {
        const char *name, *doc;
        int key, kind;
        double def, lo, hi;
        char dv[64], lv[32], hv[32];
        if (h->key(i, &key) != EPI_OK || h->info(key, &name, &kind, &def, &lo, &hi, &doc) != EPI_OK)
            continue;
        epi_cli_value(dv, sizeof dv, h, key, kind, def);
        epi_cli_num(lv, sizeof lv, lo);
        epi_cli_num(hv, sizeof hv, hi);
        printf("| `%s` | %s | `%s` | ", name, epi_cli_kind_name(kind), dv);
        if (kind == EPI_PARAM_REAL || kind == EPI_PARAM_INTEGER)
            printf("[%s, %s]", lv, hv);
        else if (kind == EPI_PARAM_FLAG)
            printf("0, 1");
        else
            printf("choices below");
        printf(" | ");
        epi_cli_md(doc);
        printf(" |\n");
    }
    for (i = 0; i < n; i++) {
        const char *name, *cname, *cdoc;
        int key, kind;
        double cv;
        if (h->key(i, &key) != EPI_OK || h->info(key, &name, &kind, NULL, NULL, NULL, NULL) != EPI_OK ||
            kind != EPI_PARAM_ENUM)
            continue;
        printf("\nChoices of `%s`:\n\n| choice | value | meaning |\n|---|---|---|\n", name);
        for (c = 0; h->choice(key, c, &cname, &cv, &cdoc) == EPI_OK; c++)
        {
            printf("| `%s` | %g | ", cname, cv);
            epi_cli_md(cdoc);
            printf(" |\n");
        }
    }
    printf("\n");
}

int epi_cli_params(int argc, char **argv)
{
    size_t h;
    int markdown = 0, i;
    for (i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--markdown") == 0) {
            markdown = 1;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: epipolar params [--markdown]\n\n"
                   "Every parameter of the library's handles as the library reports it: name\n"
                   "(the options are spelt --name, '-' and '_' alike), kind, default, bounds,\n"
                   "choices and meaning. --markdown prints docs/parameters.md.\n");
            return 0;
        } else {
            epi_cli_error("params: unknown argument '%s' (expected --markdown)", argv[i]);
            return EPI_EXIT_USAGE;
        }
    }
    if (markdown)
        printf("# Parameters\n\n"
               "<!-- printed by `epipolar params --markdown`; a ctest checks that this file equals it -->\n\n"
               "Every parameter of every handle, as the library reports it\n"
               "(`epi_<handle>_param_info`, `epi_<handle>_param_choice`). Each is a double set with\n"
               "`epi_<handle>_set_param`; the bindings and the command line use the names below\n"
               "(the command line writes `--max-iter` and accepts `-` and `_` alike, also in choice names).\n"
               "Kinds: `real` a real within the bounds, `integer` an integer within the bounds,\n"
               "`enum` one of the choices, `flag` 0 or 1.\n\n");
    for (h = 0; h < sizeof epi_cli_handles / sizeof epi_cli_handles[0]; h++) {
        if (markdown)
            epi_cli_params_markdown(&epi_cli_handles[h]);
        else
            epi_cli_params_text(&epi_cli_handles[h]);
    }
    return fflush(stdout) == 0 ? 0 : EPI_EXIT_OUTPUT;
}

/* A command-line option of the estimator commands from the library's
 * table: --NAME is the parameter NAME ('-' or '_'), or robust_NAME; an
 * ENUM takes its choice names, a FLAG 0 or 1, the others a number within
 * the table's bounds. */
int epi_cli_param_option(const char *handle, const char *option, const char *value, int *key_out, double *value_out,
                         char *err, size_t errlen)
{
    const epi_cli_handle_params *h = NULL;
    size_t i, c, n;
    char robust[80];
    snprintf(robust, sizeof robust, "robust_%s", option);
    for (i = 0; i < sizeof epi_cli_handles / sizeof epi_cli_handles[0]; i++)
        if (strcmp(epi_cli_handles[i].handle, handle) == 0)
            h = &epi_cli_handles[i];
    if (h == NULL)
        return -1;
    n = h->count();
    for (i = 0; i < n; i++) {
        const char *name, *cname;
        int key, kind;
        double lo, hi, v, cv;
        char *end = NULL, list[512] = "";
        if (h->key(i, &key) != EPI_OK || h->info(key, &name, &kind, NULL, &lo, &hi, NULL) != EPI_OK ||
            !(epi_cli_same(name, option) || epi_cli_same(name, robust)))
            continue;
        if (kind == EPI_PARAM_ENUM) {
            for (c = 0; h->choice(key, c, &cname, &cv, NULL) == EPI_OK; c++) {
                if (epi_cli_same(cname, value)) {
                    *key_out = key;
                    *value_out = cv;
                    return 0;
                }
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", c ? ", " : "", cname);
            }
            snprintf(err, errlen, "--%s: unknown value '%s' (expected %s)", option, value, list);
            return -1;
        }
        v = strtod(value, &end);
        if (end == value || *end != '\0' || !(v >= lo && v <= hi) ||
            (kind == EPI_PARAM_FLAG && v != 0.0 && v != 1.0)) {
            snprintf(err, errlen, "--%s: bad value '%s' (%s, in [%g, %g])", option, value,
                     epi_cli_kind_name(kind), lo, hi);
            return -1;
        }
        *key_out = key;
        *value_out = v;
        return 0;
    }
    snprintf(err, errlen, "unknown option '--%s'", option);
    return -1;
}

void epi_cli_params_print(const char *handle)
{
    size_t i;
    for (i = 0; i < sizeof epi_cli_handles / sizeof epi_cli_handles[0]; i++)
        if (strcmp(epi_cli_handles[i].handle, handle) == 0)
            epi_cli_params_text(&epi_cli_handles[i]);
}
