/* SPDX-License-Identifier: BSD-3-Clause */
/* A minimal streaming JSON writer: numbers with 17 significant digits (they
 * read back bit-exact), non-finite numbers as null, strings escaped. */
#include <math.h>
#include <stdio.h>

#include "cli.h"

static void epi_json_indent(epi_json *j)
{
    int i;
    fputc('\n', j->f);
    for (i = 0; i < j->depth; i++)
        fputs("  ", j->f);
}

static void epi_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c == '\n')
            fputs("\\n", f);
        else if (c == '\t')
            fputs("\\t", f);
        else if (c < 0x20 || c == 0x7f)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

/* Separator, indentation and key of the next member or element. */
static void epi_json_member(epi_json *j, const char *key)
{
    if (!j->first[j->depth])
        fputc(',', j->f);
    j->first[j->depth] = 0;
    epi_json_indent(j);
    if (key != NULL) {
        epi_json_string(j->f, key);
        fputs(": ", j->f);
    }
}

static void epi_json_open(epi_json *j, const char *key, char c)
{
    epi_json_member(j, key);
    fputc(c, j->f);
    if (j->depth < 31)
        j->depth++;
    j->first[j->depth] = 1;
}

static void epi_json_close(epi_json *j, char c)
{
    int empty = j->first[j->depth];
    if (j->depth > 0)
        j->depth--;
    if (!empty)
        epi_json_indent(j);
    fputc(c, j->f);
}

void epi_json_begin(epi_json *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    j->first[0] = 1;
    fputc('{', f);
    j->depth = 1;
    j->first[1] = 1;
}

void epi_json_end(epi_json *j)
{
    epi_json_close(j, '}');
    fputc('\n', j->f);
}

void epi_json_key(epi_json *j, const char *key) { epi_json_member(j, key); }
void epi_json_obj(epi_json *j, const char *key) { epi_json_open(j, key, '{'); }
void epi_json_obj_end(epi_json *j) { epi_json_close(j, '}'); }
void epi_json_arr(epi_json *j, const char *key) { epi_json_open(j, key, '['); }
void epi_json_arr_end(epi_json *j) { epi_json_close(j, ']'); }

static void epi_json_raw_num(FILE *f, double v)
{
    if (!isfinite(v))
        fputs("null", f);
    else if (v == floor(v) && fabs(v) < 1e15)
        fprintf(f, "%.0f", v);
    else
        fprintf(f, "%.17g", v);
}

void epi_json_num(epi_json *j, const char *key, double v)
{
    epi_json_member(j, key);
    epi_json_raw_num(j->f, v);
}

void epi_json_int(epi_json *j, const char *key, long v)
{
    epi_json_member(j, key);
    fprintf(j->f, "%ld", v);
}

void epi_json_bool(epi_json *j, const char *key, int v)
{
    epi_json_member(j, key);
    fputs(v ? "true" : "false", j->f);
}

void epi_json_str(epi_json *j, const char *key, const char *s)
{
    epi_json_member(j, key);
    if (s == NULL)
        fputs("null", j->f);
    else
        epi_json_string(j->f, s);
}

void epi_json_name(epi_json *j, const char *key, const char *name)
{
    char buf[64];
    size_t i;
    for (i = 0; name[i] != '\0' && i + 1 < sizeof buf; i++)
        buf[i] = name[i] == '_' ? '-' : name[i];
    buf[i] = '\0';
    epi_json_str(j, key, buf);
}

void epi_json_null(epi_json *j, const char *key)
{
    epi_json_member(j, key);
    fputs("null", j->f);
}

/* Matrices on one line per row: compact, and still one value per entry. */
void epi_json_mat(epi_json *j, const char *key, const double *m, int rows, int cols)
{
    int r, c;
    epi_json_open(j, key, '[');
    for (r = 0; r < rows; r++) {
        epi_json_member(j, NULL);
        fputc('[', j->f);
        for (c = 0; c < cols; c++) {
            if (c)
                fputs(", ", j->f);
            epi_json_raw_num(j->f, m[r * cols + c]);
        }
        fputc(']', j->f);
    }
    epi_json_close(j, ']');
}

void epi_json_vec(epi_json *j, const char *key, const double *v, size_t n)
{
    size_t i;
    epi_json_member(j, key);
    fputc('[', j->f);
    for (i = 0; i < n; i++) {
        if (i)
            fputs(i % 8 ? ", " : ",\n    ", j->f);
        epi_json_raw_num(j->f, v[i]);
    }
    fputc(']', j->f);
}

void epi_json_status(epi_json *j, const char *key, epi_status s, const char *detail)
{
    epi_json_obj(j, key);
    epi_json_int(j, "code", s);
    epi_json_str(j, "name", epi_status_name(s));
    epi_json_str(j, "kind", s == 0 ? "ok" : s > 0 ? "warning" : "failure");
    epi_json_str(j, "message", epi_status_message(s));
    epi_json_str(j, "detail", detail != NULL ? detail : "");
    epi_json_str(j, "advice", epi_cli_status_advice(s));
    epi_json_obj_end(j);
}

void epi_json_mask(epi_json *j, const char *key, const unsigned char *mask, size_t n)
{
    size_t i;
    epi_json_member(j, key);
    fputc('[', j->f);
    for (i = 0; i < n; i++) {
        if (i)
            fputs(i % 32 ? ", " : ",\n    ", j->f);
        fputc(mask[i] ? '1' : '0', j->f);
    }
    fputc(']', j->f);
}
