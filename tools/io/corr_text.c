/* SPDX-License-Identifier: BSD-3-Clause */
/* Plain-text correspondence reader; the format is specified in corr_text.h. */
#include "corr_text.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A field is a span of the buffer: [s, s + len). */
typedef struct epi_corr_span {
    const char *s;
    size_t len;
} epi_corr_span;

/* Longest number accepted (digits included); a double needs at most ~770
 * significant digits to be exact, nobody writes pixel coordinates that long. */
#define EPI_CORR_MAX_NUMBER 400

static void epi_corr_add_error(epi_corr_report *rep, size_t line, const char *fmt, ...)
{
    if (rep->n_stored < EPI_CORR_MAX_ERRORS) {
        epi_corr_error *e = &rep->err[rep->n_stored++];
        va_list ap;
        e->line = line;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
    }
    rep->n_errors++;
}

static int epi_corr_is_digit(char c) { return c >= '0' && c <= '9'; }

/* Decimal syntax [+-](digits[.digits] | .digits)[(e|E)[+-]digits], the whole
 * span. Checked here so that strtod never sees hexadecimal, "inf" or "nan". */
static int epi_corr_is_decimal(const char *s, size_t len)
{
    size_t i = 0, mant = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < len && epi_corr_is_digit(s[i])) {
        i++;
        mant++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && epi_corr_is_digit(s[i])) {
            i++;
            mant++;
        }
    }
    if (mant == 0)
        return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t ex = 0;
        i++;
        if (i < len && (s[i] == '+' || s[i] == '-'))
            i++;
        while (i < len && epi_corr_is_digit(s[i])) {
            i++;
            ex++;
        }
        if (ex == 0)
            return 0;
    }
    return i == len;
}

/* 1 and *v set if the span is a finite decimal number; 0 if it is not a
 * number; -1 if it is one but too long or not finite as a double. */
static int epi_corr_number(epi_corr_span f, double *v)
{
    char tmp[EPI_CORR_MAX_NUMBER + 1];
    double x;
    if (!epi_corr_is_decimal(f.s, f.len))
        return 0;
    if (f.len > EPI_CORR_MAX_NUMBER)
        return -1;
    memcpy(tmp, f.s, f.len); /* strtod needs a terminator; the buffer has none */
    tmp[f.len] = '\0';
    x = strtod(tmp, NULL);
    if (!isfinite(x))
        return -1;
    *v = x;
    return 1;
}

/* Quote at most 24 bytes of a field for a message, replacing anything that
 * is not printable ASCII by '?', so messages stay one clean line. */
static void epi_corr_quote(epi_corr_span f, char *out, size_t cap)
{
    size_t i, k = 0, lim = f.len < 24 ? f.len : 24;
    for (i = 0; i < lim && k + 4 < cap; i++) {
        unsigned char c = (unsigned char)f.s[i];
        out[k++] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
    }
    if (f.len > lim && k + 4 < cap) {
        out[k++] = '.';
        out[k++] = '.';
        out[k++] = '.';
    }
    out[k] = '\0';
}

typedef struct epi_corr_fields {
    size_t count;         /* non-empty fields */
    epi_corr_span f[4];   /* the first four */
    int empty_field;      /* 1-based position of the first empty field, 0 if none */
    int bad_char;         /* 1-based column of the first control character, 0 if none */
    int any_number;       /* some field (of all, not only the first four) is a decimal number */
} epi_corr_fields;

static int epi_corr_is_blank(char c) { return c == ' ' || c == '\t'; }

/* Split one line (without its "\n", "\r" and comment) into fields. */
static void epi_corr_split(const char *s, size_t len, epi_corr_fields *fl)
{
    size_t i = 0;
    int expect_field = 0; /* a comma was just read */
    memset(fl, 0, sizeof *fl);
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if ((c < 0x20 && c != '\t') || c == 0x7f) {
            fl->bad_char = (int)(i < 0x7fffffff ? i + 1 : 0x7fffffff);
            return;
        }
    }
    i = 0;
    for (;;) {
        size_t start;
        while (i < len && epi_corr_is_blank(s[i]))
            i++;
        if (i == len) {
            if (expect_field && !fl->empty_field)
                fl->empty_field = (int)fl->count + 1;
            return;
        }
        if (s[i] == ',') {
            /* a comma with no field before it (leading, or ",,") */
            if ((expect_field || fl->count == 0) && !fl->empty_field)
                fl->empty_field = (int)fl->count + 1;
            expect_field = 1;
            i++;
            continue;
        }
        start = i;
        while (i < len && !epi_corr_is_blank(s[i]) && s[i] != ',')
            i++;
        if (fl->count < 4) {
            fl->f[fl->count].s = s + start;
            fl->f[fl->count].len = i - start;
        }
        if (epi_corr_is_decimal(s + start, i - start))
            fl->any_number = 1;
        fl->count++;
        expect_field = 0;
        /* the separator after a field: blanks, then optionally one comma */
        while (i < len && epi_corr_is_blank(s[i]))
            i++;
        if (i < len && s[i] == ',') {
            expect_field = 1;
            i++;
        }
    }
}

typedef struct epi_corr_grow {
    size_t cap;
    int failed; /* out of memory, or an error line seen: stop storing */
} epi_corr_grow;

static int epi_corr_reserve(epi_corr_set *out, epi_corr_grow *g)
{
    double *a, *b;
    size_t *l, cap;
    if (out->n < g->cap)
        return 0;
    cap = g->cap ? 2 * g->cap : 256;
    if (cap > SIZE_MAX / (2 * sizeof(double)))
        return -1;
    a = (double *)realloc(out->x1, 2 * cap * sizeof(double));
    if (a == NULL)
        return -1;
    out->x1 = a;
    b = (double *)realloc(out->x2, 2 * cap * sizeof(double));
    if (b == NULL)
        return -1;
    out->x2 = b;
    l = (size_t *)realloc(out->line, cap * sizeof(size_t));
    if (l == NULL)
        return -1;
    out->line = l;
    g->cap = cap;
    return 0;
}

void epi_corr_free(epi_corr_set *s)
{
    if (s == NULL)
        return;
    free(s->x1);
    free(s->x2);
    free(s->line);
    memset(s, 0, sizeof *s);
}

const char *epi_corr_code_message(int code)
{
    switch (code) {
    case EPI_CORR_OK:
        return "ok";
    case EPI_CORR_E_SYNTAX:
        return "malformed lines (nothing was read)";
    case EPI_CORR_E_EMPTY:
        return "no correspondences (the input is empty, or only a header and comments)";
    case EPI_CORR_E_NO_MEMORY:
        return "out of memory";
    case EPI_CORR_E_INVALID:
        return "invalid argument";
    default:
        return "unknown result";
    }
}

int epi_corr_parse(const char *buf, size_t len, epi_corr_set *out, epi_corr_report *rep)
{
    epi_corr_grow g = { 0, 0 };
    size_t pos = 0, lineno = 0;
    int seen_content = 0, nomem = 0;
    if (out == NULL || rep == NULL)
        return EPI_CORR_E_INVALID;
    memset(out, 0, sizeof *out);
    memset(rep, 0, sizeof *rep);
    if (buf == NULL && len > 0)
        return EPI_CORR_E_INVALID;
    /* a UTF-8 byte-order mark, as some spreadsheet exports write */
    if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB && (unsigned char)buf[2] == 0xBF)
        pos = 3;
    while (pos < len) {
        const char *s = buf + pos, *nl = (const char *)memchr(s, '\n', len - pos), *hash;
        size_t l = nl ? (size_t)(nl - s) : len - pos;
        epi_corr_fields fl;
        double v[4];
        int k, bad = 0;
        pos += l + (nl ? 1 : 0);
        lineno++;
        if (l > 0 && s[l - 1] == '\r')
            l--;
        hash = (const char *)memchr(s, '#', l);
        if (hash != NULL)
            l = (size_t)(hash - s);
        epi_corr_split(s, l, &fl);
        if (fl.bad_char) {
            epi_corr_add_error(rep, lineno, "control character (byte %d on the line); is this a text file?",
                               fl.bad_char);
            g.failed = 1;
            seen_content = 1;
            continue;
        }
        if (fl.count == 0 && !fl.empty_field)
            continue; /* blank or comment only */
        if (!seen_content) {
            seen_content = 1;
            if (!fl.any_number) {
                rep->has_header = 1;
                continue;
            }
        }
        if (fl.empty_field) {
            epi_corr_add_error(rep, lineno, "field %d is empty (a leading, trailing or doubled comma)",
                               fl.empty_field);
            g.failed = 1;
            continue;
        }
        if (fl.count != 4) {
            epi_corr_add_error(rep, lineno, "expected 4 numbers (x1 y1 x2 y2), found %zu field%s", fl.count,
                               fl.count == 1 ? "" : "s");
            g.failed = 1;
            continue;
        }
        for (k = 0; k < 4 && !bad; k++) {
            int r = epi_corr_number(fl.f[k], &v[k]);
            char q[32];
            if (r <= 0) {
                epi_corr_quote(fl.f[k], q, sizeof q);
                if (r == 0)
                    epi_corr_add_error(rep, lineno, "field %d \"%s\" is not a number", k + 1, q);
                else
                    epi_corr_add_error(rep, lineno, "field %d \"%s\" is out of range (not a finite double)",
                                       k + 1, q);
                bad = 1;
            }
        }
        if (bad) {
            g.failed = 1;
            continue;
        }
        if (g.failed)
            continue; /* keep scanning for more errors, store nothing */
        if (epi_corr_reserve(out, &g) < 0) {
            nomem = 1;
            g.failed = 1;
            continue;
        }
        out->x1[2 * out->n] = v[0];
        out->x1[2 * out->n + 1] = v[1];
        out->x2[2 * out->n] = v[2];
        out->x2[2 * out->n + 1] = v[3];
        out->line[out->n] = lineno;
        out->n++;
    }
    rep->n_lines = lineno;
    if (nomem) {
        epi_corr_free(out);
        return EPI_CORR_E_NO_MEMORY;
    }
    if (rep->n_errors > 0) {
        epi_corr_free(out);
        return EPI_CORR_E_SYNTAX;
    }
    if (out->n == 0) {
        epi_corr_free(out);
        return EPI_CORR_E_EMPTY;
    }
    return EPI_CORR_OK;
}
