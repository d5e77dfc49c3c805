/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: the command-line tool's input readers (tools/io), on
 * arbitrary bytes. The last byte chooses the reader:
 *   0: epi_corr_parse, plain "x1 y1 x2 y2" text (corr_text.h);
 *   1: epi_vgg_parse_table, one VGG corner or track file (vgg.h);
 *   2: three VGG tables (tracks, corners of view i, corners of view j),
 *      split at two lengths taken from the tail, then
 *      epi_vgg_pair_from_tables for views chosen from the tail.
 * Each parser gets a heap copy of exactly its bytes (no terminator), so
 * ASan sees any read past the end.
 *
 * Properties:
 *   - corr: a known code; the report is consistent (n_stored =
 *     min(n_errors, EPI_CORR_MAX_ERRORS), n_lines = the number of lines,
 *     error lines within them, SYNTAX exactly when n_errors > 0); on
 *     success every number is finite, line numbers increase, and printing
 *     the set with %.17g and parsing it again gives the same doubles; on
 *     failure the set is empty; parsing twice gives the same result.
 *   - table: 0 or -1; on -1 the table is empty and the message is
 *     terminated and non-empty; on 0 every value is finite and the %.17g
 *     round trip gives the same table.
 *   - pair: every correspondence is the corner its track row names.
 */
#include "fuzz_input.h"

#include "corr_text.h"
#include "vgg.h"

static char *copy_of(const uint8_t *data, size_t len)
{
    char *b = (char *)malloc(len > 0 ? len : 1);
    EPI_FZ_ASSERT(b != NULL, "out of memory in the harness");
    if (len > 0)
        memcpy(b, data, len);
    return b;
}

/* ---------------------------------------------------------------- corr_text */

static void check_corr(const uint8_t *data, size_t len)
{
    static epi_corr_report rep, rep2;
    epi_corr_set set, set2;
    char *b = copy_of(data, len);
    size_t k, lines = 0;
    int code, code2;

    code = epi_corr_parse(len > 0 ? b : NULL, len, &set, &rep);
    if (getenv("EPI_FUZZ_VERBOSE") != NULL)
        fprintf(stderr, "  corr: code %d, n %zu, %zu errors, %zu lines\n", code, set.n, rep.n_errors, rep.n_lines);
    EPI_FZ_ASSERT(code == EPI_CORR_OK || code == EPI_CORR_E_SYNTAX || code == EPI_CORR_E_EMPTY ||
                      code == EPI_CORR_E_NO_MEMORY,
                  "epi_corr_parse returned %d", code);
    EPI_FZ_ASSERT(epi_corr_code_message(code) != NULL && epi_corr_code_message(code)[0] != '\0', "message");
    {
        /* a leading UTF-8 byte-order mark is skipped by the parser and is
         * not a line of its own (fuzz/corpora/io/regress-bom-only) */
        size_t start = (len >= 3 && (unsigned char)b[0] == 0xEF && (unsigned char)b[1] == 0xBB &&
                        (unsigned char)b[2] == 0xBF) ? 3 : 0;
        for (k = start; k < len; k++)
            lines += b[k] == '\n';
        if (len > start && b[len - 1] != '\n')
            lines++;
    }
    EPI_FZ_ASSERT(rep.n_lines == lines, "n_lines %zu, the buffer has %zu", rep.n_lines, lines);
    EPI_FZ_ASSERT(rep.n_stored == (rep.n_errors < EPI_CORR_MAX_ERRORS ? rep.n_errors : EPI_CORR_MAX_ERRORS),
                  "n_stored %zu for %zu errors", rep.n_stored, rep.n_errors);
    EPI_FZ_ASSERT((code == EPI_CORR_E_SYNTAX) == (rep.n_errors > 0), "code %d with %zu errors", code,
                  rep.n_errors);
    for (k = 0; k < rep.n_stored; k++) {
        EPI_FZ_ASSERT(memchr(rep.err[k].msg, '\0', sizeof rep.err[k].msg) != NULL, "error text not terminated");
        EPI_FZ_ASSERT(rep.err[k].msg[0] != '\0', "empty error text");
        EPI_FZ_ASSERT(rep.err[k].line <= rep.n_lines, "error on line %zu of %zu", rep.err[k].line, rep.n_lines);
    }
    if (code != EPI_CORR_OK) {
        EPI_FZ_ASSERT(set.n == 0 && set.x1 == NULL && set.x2 == NULL && set.line == NULL, "failure left a set");
    } else {
        static char out[1 << 20];
        size_t pos = 0;
        EPI_FZ_ASSERT(set.n > 0 && set.x1 != NULL && set.x2 != NULL && set.line != NULL, "empty success");
        EPI_FZ_ASSERT(epi_fz_all_finite(set.x1, 2 * set.n) && epi_fz_all_finite(set.x2, 2 * set.n), "non-finite");
        for (k = 0; k < set.n; k++) {
            EPI_FZ_ASSERT(set.line[k] >= 1 && set.line[k] <= rep.n_lines, "line %zu", set.line[k]);
            EPI_FZ_ASSERT(k == 0 || set.line[k] > set.line[k - 1], "line numbers do not increase");
        }
        /* round trip through the documented format */
        for (k = 0; k < set.n && pos + 128 < sizeof out; k++)
            pos += (size_t)snprintf(out + pos, sizeof out - pos, "%.17g %.17g,%.17g\t%.17g\n", set.x1[2 * k],
                                    set.x1[2 * k + 1], set.x2[2 * k], set.x2[2 * k + 1]);
        if (k == set.n) {
            code2 = epi_corr_parse(out, pos, &set2, &rep2);
            EPI_FZ_ASSERT(code2 == EPI_CORR_OK && set2.n == set.n, "round trip: code %d, n %zu of %zu", code2,
                          set2.n, set.n);
            EPI_FZ_ASSERT(epi_fz_same_bits(set.x1, set2.x1, 2 * set.n) && epi_fz_same_bits(set.x2, set2.x2, 2 * set.n),
                          "round trip changed a value");
            epi_corr_free(&set2);
        }
    }
    /* deterministic */
    code2 = epi_corr_parse(len > 0 ? b : NULL, len, &set2, &rep2);
    EPI_FZ_ASSERT(code2 == code && set2.n == set.n && rep2.n_errors == rep.n_errors, "second parse differs");
    if (code == EPI_CORR_OK)
        EPI_FZ_ASSERT(epi_fz_same_bits(set.x1, set2.x1, 2 * set.n) && epi_fz_same_bits(set.x2, set2.x2, 2 * set.n),
                      "second parse gives other values");
    epi_corr_free(&set2);
    epi_corr_free(&set);
    EPI_FZ_ASSERT(set.n == 0 && set.x1 == NULL, "epi_corr_free did not zero the set");
    epi_corr_free(NULL);
    free(b);
}

/* ---------------------------------------------------------------- vgg */

static int parse_table(const uint8_t *data, size_t len, epi_vgg_table *t)
{
    char err[256], *b = copy_of(data, len);
    int st;
    memset(err, 'X', sizeof err);
    st = epi_vgg_parse_table(len > 0 ? b : NULL, len, "fuzz", t, err, sizeof err);
    EPI_FZ_ASSERT(st == 0 || st == -1, "epi_vgg_parse_table returned %d", st);
    if (st != 0) {
        EPI_FZ_ASSERT(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0', "no terminated message");
        EPI_FZ_ASSERT(t->v == NULL && t->rows == 0 && t->cols == 0, "failure left a table");
    } else {
        EPI_FZ_ASSERT(t->rows == 0 || t->cols > 0, "rows without columns");
        EPI_FZ_ASSERT(t->rows * t->cols == 0 || t->v != NULL, "no values");
        EPI_FZ_ASSERT(epi_fz_all_finite(t->v, t->rows * t->cols), "non-finite value");
    }
    free(b);
    return st;
}

static void check_table_round_trip(const epi_vgg_table *t)
{
    static char out[1 << 20];
    size_t pos = 0, r, c;
    epi_vgg_table t2;
    char err[256];
    for (r = 0; r < t->rows && pos + 64 * t->cols + 8 < sizeof out; r++) {
        for (c = 0; c < t->cols; c++)
            pos += (size_t)snprintf(out + pos, sizeof out - pos, c ? " %.17g" : "%.17g", t->v[r * t->cols + c]);
        out[pos++] = '\n';
    }
    if (r < t->rows)
        return;
    EPI_FZ_ASSERT(epi_vgg_parse_table(out, pos, "round trip", &t2, err, sizeof err) == 0, "round trip: %s", err);
    EPI_FZ_ASSERT(t2.rows == t->rows && (t->rows == 0 || t2.cols == t->cols), "round trip shape");
    EPI_FZ_ASSERT(epi_fz_same_bits(t->v, t2.v, t->rows * t->cols), "round trip values");
    epi_vgg_table_free(&t2);
}

static void check_vgg_pair(const uint8_t *data, size_t size, epi_fz *p)
{
    size_t l1 = epi_fz_range(p, 0, 65535), l2 = epi_fz_range(p, 0, 65535);
    int vi = (int)epi_fz_range(p, 0, 7) - 1, vj = (int)epi_fz_range(p, 0, 7) - 1;
    epi_vgg_table tr, c1, c2;
    epi_vgg_pair pair;
    char err[256];
    size_t k, rest = p->size;
    int st;
    (void)data;
    (void)size;
    l1 = rest ? l1 % (rest + 1) : 0;
    l2 = (rest - l1) ? l2 % (rest - l1 + 1) : 0;
    if (parse_table(p->data, l1, &tr) != 0)
        return;
    if (parse_table(p->data + l1, l2, &c1) != 0) {
        epi_vgg_table_free(&tr);
        return;
    }
    if (parse_table(p->data + l1 + l2, rest - l1 - l2, &c2) != 0) {
        epi_vgg_table_free(&tr);
        epi_vgg_table_free(&c1);
        return;
    }
    memset(err, 'X', sizeof err);
    st = epi_vgg_pair_from_tables(&tr, &c1, &c2, vi, vj, "fuzz", &pair, err, sizeof err);
    if (getenv("EPI_FUZZ_VERBOSE") != NULL)
        fprintf(stderr, "  pair: %zux%zu tracks, views %d %d: %d, n %zu %s\n", tr.rows, tr.cols, vi, vj, st, pair.n,
                st ? err : "");
    EPI_FZ_ASSERT(st == 0 || st == -1, "epi_vgg_pair_from_tables returned %d", st);
    if (st != 0) {
        EPI_FZ_ASSERT(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0', "no terminated message");
        EPI_FZ_ASSERT(pair.n == 0 && pair.x1 == NULL && pair.x2 == NULL && pair.track == NULL, "failure left data");
    } else {
        EPI_FZ_ASSERT(pair.n <= tr.rows, "%zu correspondences from %zu tracks", pair.n, tr.rows);
        for (k = 0; k < pair.n; k++) {
            size_t row = pair.track[k], ia, ib;
            EPI_FZ_ASSERT(row < tr.rows && (k == 0 || row > pair.track[k - 1]), "track rows");
            ia = (size_t)tr.v[row * tr.cols + (size_t)vi];
            ib = (size_t)tr.v[row * tr.cols + (size_t)vj];
            EPI_FZ_ASSERT(ia < c1.rows && ib < c2.rows, "corner index out of range");
            EPI_FZ_ASSERT(epi_fz_same_bits(pair.x1 + 2 * k, c1.v + 2 * ia, 2) &&
                              epi_fz_same_bits(pair.x2 + 2 * k, c2.v + 2 * ib, 2),
                          "correspondence %zu is not the corner its track names", k);
        }
    }
    epi_vgg_free(&pair);
    epi_vgg_table_free(&tr);
    epi_vgg_table_free(&c1);
    epi_vgg_table_free(&c2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    epi_fz p;
    int which;
    epi_fz_init(&p, data, size);
    which = (int)epi_fz_range(&p, 0, 2);
    if (which == 0) {
        check_corr(p.data, p.size);
    } else if (which == 1) {
        epi_vgg_table t;
        if (parse_table(p.data, p.size, &t) == 0) {
            check_table_round_trip(&t);
            epi_vgg_table_free(&t);
        }
    } else {
        check_vgg_pair(data, size, &p);
    }
    return 0;
}
