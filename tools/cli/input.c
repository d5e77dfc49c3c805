/* SPDX-License-Identifier: BSD-3-Clause */
/* Loading correspondences: a text file, standard input, or VGG data. */
#define _POSIX_C_SOURCE 200809L /* stat, S_ISDIR */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "corr_text.h"
#include "vgg.h"

/* Read a whole stream into a malloc'd buffer. @return 0, -1 read error, -2 OOM. */
static int epi_cli_slurp(FILE *f, char **buf_out, size_t *len_out)
{
    char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t ncap = cap ? 2 * cap : 65536;
            char *nb = ncap > cap ? (char *)realloc(buf, ncap) : NULL;
            if (nb == NULL) {
                free(buf);
                return -2;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        free(buf);
        return -1;
    }
    *buf_out = buf;
    *len_out = len;
    return 0;
}

void epi_cli_input_free(epi_cli_input *in)
{
    if (in == NULL)
        return;
    free(in->x1);
    free(in->x2);
    memset(in, 0, sizeof *in);
}

/* Malformed lines past the first EPI_CORR_MAX_ERRORS are not listed one by
 * one (a million-line file with a fifth column would print a million
 * lines): they are counted by kind, the message with its quoted field
 * contents left out. */
#define EPI_CLI_REST_KINDS 6
#define EPI_CLI_KIND_SIZE 160

typedef struct epi_cli_rest {
    char kind[EPI_CLI_REST_KINDS][EPI_CLI_KIND_SIZE];
    size_t count[EPI_CLI_REST_KINDS];
    size_t kinds, total, other; /* other: lines of kinds beyond the table */
} epi_cli_rest;

/* msg without the contents of "..." */
static void epi_cli_error_kind(const char *msg, char *kind, size_t size)
{
    size_t k = 0;
    int quoted = 0;
    for (; *msg != '\0' && k + 4 < size; msg++) {
        if (*msg == '"') {
            quoted = !quoted;
            if (quoted) {
                memcpy(kind + k, "\"...", 4);
                k += 4;
                continue;
            }
        }
        if (!quoted)
            kind[k++] = *msg;
    }
    kind[k] = '\0';
}

static void epi_cli_rest_add(epi_cli_rest *r, const char *msg)
{
    char kind[EPI_CLI_KIND_SIZE];
    size_t i;
    epi_cli_error_kind(msg, kind, sizeof kind);
    r->total++;
    for (i = 0; i < r->kinds; i++)
        if (strcmp(r->kind[i], kind) == 0) {
            r->count[i]++;
            return;
        }
    if (r->kinds == EPI_CLI_REST_KINDS) {
        r->other++;
        return;
    }
    memcpy(r->kind[r->kinds], kind, sizeof kind);
    r->count[r->kinds++] = 1;
}

/* 1234567 -> "1,234,567" */
static const char *epi_cli_grouped(size_t v, char buf[32])
{
    char tmp[32];
    int len = snprintf(tmp, sizeof tmp, "%zu", v), i, k = 0;
    for (i = 0; i < len; i++) {
        if (i > 0 && (len - i) % 3 == 0)
            buf[k++] = ',';
        buf[k++] = tmp[i];
    }
    buf[k] = '\0';
    return buf;
}

/* The header has been decided by then, so a line alone that parses as a
 * "header" (no number at all) is malformed here. */
static void epi_cli_report_rest(const char *name, const char *buf, size_t len, size_t after_line)
{
    size_t pos = 0, lineno = 0, i;
    char g[32];
    epi_cli_rest r;
    memset(&r, 0, sizeof r);
    while (pos < len) {
        const char *s = buf + pos, *nl = (const char *)memchr(s, '\n', len - pos);
        size_t l = nl ? (size_t)(nl - s) : len - pos;
        pos += l + (nl ? 1 : 0);
        if (++lineno <= after_line)
            continue;
        {
            epi_corr_set one;
            epi_corr_report r1;
            int rc = epi_corr_parse(s, l, &one, &r1);
            if (rc == EPI_CORR_OK)
                epi_corr_free(&one);
            else if (rc == EPI_CORR_E_SYNTAX && r1.n_stored > 0)
                epi_cli_rest_add(&r, r1.err[0].msg);
            else if (rc == EPI_CORR_E_EMPTY && r1.has_header)
                epi_cli_rest_add(&r, "no number on the line (only the first line may be a header)");
        }
    }
    if (r.total == 0)
        return;
    fprintf(stderr, "%s: ... and %s more malformed line%s:\n", name, epi_cli_grouped(r.total, g),
            r.total == 1 ? "" : "s");
    for (i = 0; i < r.kinds; i++)
        fprintf(stderr, "%s:   %s with: %s\n", name, epi_cli_grouped(r.count[i], g), r.kind[i]);
    if (r.other > 0)
        fprintf(stderr, "%s:   %s of other kinds\n", name, epi_cli_grouped(r.other, g));
}

static int epi_cli_load_text(const char *file, epi_cli_input *in)
{
    int is_stdin = strcmp(file, "-") == 0, rc;
    const char *name = is_stdin ? "<stdin>" : file;
    FILE *f;
    struct stat sb;
    char *buf = NULL;
    size_t len = 0, i;
    int read_errno;
    epi_corr_set set;
    epi_corr_report rep;
    if (!is_stdin && stat(file, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        epi_cli_error("%s is a directory; give a file of correspondences (x1 y1 x2 y2 per line), or --vgg %s "
                      "--views I,J for the VGG multi-view layout",
                      file, file);
        return EPI_EXIT_INPUT;
    }
    f = is_stdin ? stdin : fopen(file, "rb");
    if (f == NULL) {
        epi_cli_error("cannot open %s: %s", file, strerror(errno));
        return EPI_EXIT_INPUT;
    }
    errno = 0;
    rc = epi_cli_slurp(f, &buf, &len);
    read_errno = errno;
    if (!is_stdin)
        fclose(f);
    if (rc < 0) {
        epi_cli_error("cannot read %s: %s", name,
                      rc == -2 ? "out of memory" : read_errno != 0 ? strerror(read_errno) : "read error");
        return EPI_EXIT_INPUT;
    }
    rc = epi_corr_parse(buf, len, &set, &rep);
    if (rc != EPI_CORR_OK) {
        for (i = 0; i < rep.n_stored; i++)
            fprintf(stderr, "%s:%zu: %s\n", name, rep.err[i].line, rep.err[i].msg);
        if (rep.n_errors > rep.n_stored)
            epi_cli_report_rest(name, buf, len, rep.err[rep.n_stored - 1].line);
    }
    free(buf);
    if (rc != EPI_CORR_OK) {
        if (rc == EPI_CORR_E_SYNTAX)
            epi_cli_error("%s: %zu malformed line%s; nothing was computed (expected \"x1 y1 x2 y2\" per line, "
                          "whitespace or comma separated, # comments)",
                          name, rep.n_errors, rep.n_errors == 1 ? "" : "s");
        else
            epi_cli_error("%s: %s", name, epi_corr_code_message(rc));
        return EPI_EXIT_INPUT;
    }
    in->n = set.n;
    in->x1 = set.x1;
    in->x2 = set.x2;
    free(set.line);
    snprintf(in->source, sizeof in->source, "%s", is_stdin ? "standard input" : file);
    return 0;
}

int epi_cli_load_input(const epi_cli_opts *o, epi_cli_input *in)
{
    memset(in, 0, sizeof *in);
    if (o->vgg_dir != NULL && o->file != NULL) {
        epi_cli_error("give either a FILE or --vgg DIR, not both");
        return EPI_EXIT_USAGE;
    }
    if (o->vgg_dir != NULL) {
        epi_vgg_pair p;
        char err[512];
        int vi = o->have_views ? o->view_i : 0, vj = o->have_views ? o->view_j : 1;
        if (epi_vgg_load_pair(o->vgg_dir, vi, vj, &p, err, sizeof err) < 0) {
            epi_cli_error("%s", err);
            return EPI_EXIT_INPUT;
        }
        in->n = p.n;
        in->x1 = p.x1;
        in->x2 = p.x2;
        free(p.track);
        in->is_vgg = 1;
        in->has_P = p.has_P;
        memcpy(in->P1, p.P1, sizeof in->P1);
        memcpy(in->P2, p.P2, sizeof in->P2);
        snprintf(in->source, sizeof in->source, "%s, views %d,%d", o->vgg_dir, vi, vj);
        if (epi_vgg_image_path(o->vgg_dir, vi, in->image1, sizeof in->image1) < 0)
            in->image1[0] = '\0';
        if (epi_vgg_image_path(o->vgg_dir, vj, in->image2, sizeof in->image2) < 0)
            in->image2[0] = '\0';
        if (in->n == 0) {
            epi_cli_error("%s: the two views share no point", in->source);
            epi_cli_input_free(in);
            return EPI_EXIT_INPUT;
        }
        return 0;
    }
    if (o->have_views) {
        epi_cli_error("--views needs --vgg DIR");
        return EPI_EXIT_USAGE;
    }
    if (o->file == NULL) {
        epi_cli_error("no input: give a FILE (\"-\" for standard input) or --vgg DIR --views I,J");
        return EPI_EXIT_USAGE;
    }
    {
        char what[160];
        int rc;
        snprintf(what, sizeof what, "reading %s", strcmp(o->file, "-") == 0 ? "standard input" : o->file);
        epi_cli_progress_start(o->quiet, what);
        rc = epi_cli_load_text(o->file, in);
        epi_cli_progress_stage("estimating");
        return rc;
    }
}
