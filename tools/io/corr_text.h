/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Reader of plain-text point correspondences, one "x1 y1 x2 y2" per line
 * (pixels; image-1 point, then the corresponding image-2 point).
 *
 * Format, exactly:
 *   - Lines end with "\n"; a "\r" before it (CRLF files) is ignored.
 *   - Fields are separated by spaces/tabs, or by a comma with optional
 *     spaces/tabs around it; both may be mixed. An empty field (two commas
 *     in a row, a leading or trailing comma) is an error.
 *   - "#" starts a comment that runs to the end of the line; blank and
 *     comment-only lines are skipped.
 *   - The first non-blank line may be a header: it is skipped when none of
 *     its fields is a number ("x1,y1,x2,y2", "u v u' v'").
 *   - Every other line must hold exactly 4 finite decimal numbers
 *     ([+-]digits[.digits][(e|E)[+-]digits], or starting with the point);
 *     hexadecimal, "nan", "inf" and numbers that overflow a double are
 *     errors, as are NUL bytes and other control characters.
 *
 * The parser is pure: it reads only the buffer it is given (which need not
 * be NUL-terminated), allocates only the output arrays, never prints and
 * never exits. It is all-or-nothing: if any line is malformed, nothing is
 * returned except the list of errors, so nothing is ever computed from a
 * half-read file. Uses only the C library. Numbers are converted with strtod,
 * so LC_NUMERIC must be "C" (the default of a program that never calls
 * setlocale); the syntax check itself does not depend on the locale.
 */
#ifndef EPI_TOOLS_CORR_TEXT_H
#define EPI_TOOLS_CORR_TEXT_H

#include <stddef.h>

/** Result codes of epi_corr_parse. */
enum epi_corr_code {
    EPI_CORR_OK = 0,
    EPI_CORR_E_SYNTAX = -1,    /* one or more malformed lines (see the report) */
    EPI_CORR_E_EMPTY = -2,     /* no correspondence at all (empty, header or comments only) */
    EPI_CORR_E_NO_MEMORY = -3, /* an allocation failed */
    EPI_CORR_E_INVALID = -4    /* NULL argument */
};

/** Errors kept with their text (the total is counted beyond that). */
#define EPI_CORR_MAX_ERRORS 20

typedef struct epi_corr_error {
    size_t line;    /* 1-based line number; 0 for errors not tied to a line */
    char msg[128];  /* e.g. "expected 4 numbers (x1 y1 x2 y2), found 3" */
} epi_corr_error;

typedef struct epi_corr_report {
    size_t n_errors;  /* malformed lines in total (may exceed n_stored) */
    size_t n_stored;  /* entries of err[] filled, min(n_errors, EPI_CORR_MAX_ERRORS) */
    size_t n_lines;   /* lines in the buffer (the last one may lack "\n") */
    int has_header;   /* 1 if a header line was skipped */
    epi_corr_error err[EPI_CORR_MAX_ERRORS];
} epi_corr_report;

typedef struct epi_corr_set {
    size_t n;      /* correspondences */
    double *x1;    /* 2n doubles: x, y of image 1, interleaved (malloc'd) */
    double *x2;    /* 2n doubles: x, y of image 2 (malloc'd) */
    size_t *line;  /* n: 1-based line number each correspondence came from (malloc'd) */
} epi_corr_set;

/** Parse @p len bytes at @p buf (may be NULL when len is 0).
 *  @param out  filled on EPI_CORR_OK (free with epi_corr_free); on any
 *              other result it is set to an empty set (n = 0, NULL arrays).
 *  @param rep  always filled (unless NULL is passed, which is invalid):
 *              line count, header flag, and every error with its line.
 *  @return an enum epi_corr_code value. */
int epi_corr_parse(const char *buf, size_t len, epi_corr_set *out, epi_corr_report *rep);

/** Free the arrays of a set and zero it. NULL is a no-op. */
void epi_corr_free(epi_corr_set *s);

/** A static English sentence for an epi_corr_code value. */
const char *epi_corr_code_message(int code);

#endif
