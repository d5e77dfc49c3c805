/* SPDX-License-Identifier: BSD-3-Clause */
#include "vgg.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- pure parsers */

typedef struct epi_vgg_buf {
    double *v;
    size_t n, cap;
} epi_vgg_buf;

static int epi_vgg_push(epi_vgg_buf *b, double x)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        double *v;
        if (cap > SIZE_MAX / sizeof(double))
            return -1;
        v = (double *)realloc(b->v, cap * sizeof(double));
        if (v == NULL)
            return -1;
        b->v = v;
        b->cap = cap;
    }
    b->v[b->n++] = x;
    return 0;
}

static int epi_vgg_digit(char c) { return c >= '0' && c <= '9'; }

/* Length of the decimal number [+-](d+[.d*] | .d+)[(e|E)[+-]d+] at s (at
 * most len bytes), 0 if there is none. Checked by hand so that strtod never
 * sees hexadecimal, "inf" or "nan" and never reads past the buffer. */
static size_t epi_vgg_decimal(const char *s, size_t len)
{
    size_t i = 0, mant = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < len && epi_vgg_digit(s[i])) {
        i++;
        mant++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && epi_vgg_digit(s[i])) {
            i++;
            mant++;
        }
    }
    if (mant == 0)
        return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1, ex = 0;
        if (j < len && (s[j] == '+' || s[j] == '-'))
            j++;
        while (j < len && epi_vgg_digit(s[j])) {
            j++;
            ex++;
        }
        if (ex > 0)
            i = j;
    }
    return i;
}

static int epi_vgg_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

void epi_vgg_table_free(epi_vgg_table *t)
{
    if (t == NULL)
        return;
    free(t->v);
    memset(t, 0, sizeof *t);
}

int epi_vgg_parse_table(const char *buf, size_t len, const char *name, epi_vgg_table *out, char *err,
                        size_t errlen)
{
    epi_vgg_buf b = { 0 };
    size_t pos = 0, lineno = 0, cols = 0;
    if (name == NULL)
        name = "input";
    memset(out, 0, sizeof *out);
    if (buf == NULL && len > 0) {
        snprintf(err, errlen, "%s: no buffer", name);
        return -1;
    }
    while (pos < len) {
        const char *s = buf + pos, *nl = (const char *)memchr(s, '\n', len - pos);
        size_t l = nl ? (size_t)(nl - s) : len - pos, i = 0, c = 0;
        pos += l + (nl ? 1 : 0);
        lineno++;
        for (;;) {
            double x;
            size_t k;
            while (i < l && epi_vgg_space(s[i]))
                i++;
            if (i == l)
                break;
            if (s[i] == '*') {
                x = -1.0;
                k = 1;
            } else {
                char tmp[401];
                k = epi_vgg_decimal(s + i, l - i);
                if (k == 0 || k >= sizeof tmp) {
                    snprintf(err, errlen, "%s:%zu: column %zu is not a number", name, lineno, c + 1);
                    goto fail;
                }
                memcpy(tmp, s + i, k);
                tmp[k] = '\0';
                x = strtod(tmp, NULL);
                if (!isfinite(x)) {
                    snprintf(err, errlen, "%s:%zu: column %zu is out of range", name, lineno, c + 1);
                    goto fail;
                }
            }
            if (i + k < l && !epi_vgg_space(s[i + k])) {
                snprintf(err, errlen, "%s:%zu: column %zu is not a number", name, lineno, c + 1);
                goto fail;
            }
            i += k;
            if (epi_vgg_push(&b, x) < 0) {
                snprintf(err, errlen, "%s: out of memory", name);
                goto fail;
            }
            c++;
        }
        if (c == 0)
            continue;
        if (cols == 0)
            cols = c;
        else if (c != cols) {
            snprintf(err, errlen, "%s:%zu: %zu columns, expected %zu as on the first line", name, lineno, c, cols);
            goto fail;
        }
    }
    out->v = b.v;
    out->cols = cols;
    out->rows = cols ? b.n / cols : 0;
    return 0;
fail:
    free(b.v);
    return -1;
}

void epi_vgg_free(epi_vgg_pair *p)
{
    if (p == NULL)
        return;
    free(p->x1);
    free(p->x2);
    free(p->track);
    memset(p, 0, sizeof *p);
}

int epi_vgg_pair_from_tables(const epi_vgg_table *tr, const epi_vgg_table *c1, const epi_vgg_table *c2,
                             int vi, int vj, const char *tname, epi_vgg_pair *out, char *err, size_t errlen)
{
    size_t r, k = 0;
    if (tname == NULL)
        tname = "tracks";
    memset(out, 0, sizeof *out);
    if (tr == NULL || c1 == NULL || c2 == NULL) {
        snprintf(err, errlen, "%s: missing table", tname);
        return -1;
    }
    if (vi < 0 || vj < 0 || (size_t)vi >= tr->cols || (size_t)vj >= tr->cols || vi == vj) {
        snprintf(err, errlen, "views %d,%d: need two different views in 0..%zu", vi, vj,
                 tr->cols ? tr->cols - 1 : 0);
        return -1;
    }
    if ((c1->rows > 0 && c1->cols != 2) || (c2->rows > 0 && c2->cols != 2)) {
        snprintf(err, errlen, "corner files must have 2 columns (x y), found %zu and %zu", c1->cols, c2->cols);
        return -1;
    }
    out->x1 = (double *)malloc(2 * tr->rows * sizeof(double) + 1);
    out->x2 = (double *)malloc(2 * tr->rows * sizeof(double) + 1);
    out->track = (size_t *)malloc(tr->rows * sizeof(size_t) + 1);
    if (out->x1 == NULL || out->x2 == NULL || out->track == NULL) {
        snprintf(err, errlen, "out of memory");
        epi_vgg_free(out);
        return -1;
    }
    for (r = 0; r < tr->rows; r++) {
        double a = tr->v[r * tr->cols + (size_t)vi], b = tr->v[r * tr->cols + (size_t)vj];
        size_t ia, ib;
        if (a != floor(a) || b != floor(b) || a < -1.0 || b < -1.0) {
            snprintf(err, errlen, "%s: track row %zu: entries must be corner indices, '*' or -1", tname, r + 1);
            epi_vgg_free(out);
            return -1;
        }
        if (a < 0 || b < 0)
            continue;
        if (a >= (double)c1->rows || b >= (double)c2->rows) {
            snprintf(err, errlen, "%s: track row %zu refers to a missing corner (%.0f of %zu, %.0f of %zu)", tname,
                     r + 1, a, c1->rows, b, c2->rows);
            epi_vgg_free(out);
            return -1;
        }
        ia = (size_t)a;
        ib = (size_t)b;
        out->x1[2 * k] = c1->v[2 * ia];
        out->x1[2 * k + 1] = c1->v[2 * ia + 1];
        out->x2[2 * k] = c2->v[2 * ib];
        out->x2[2 * k + 1] = c2->v[2 * ib + 1];
        out->track[k] = r;
        k++;
    }
    out->n = k;
    return 0;
}

/* ---------------------------------------------------------------- files */

/* Read a whole file into a malloc'd buffer. */
static int epi_vgg_slurp(const char *path, char **buf_out, size_t *len_out, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (f == NULL) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t ncap = cap ? 2 * cap : 65536;
            char *nb = (char *)realloc(buf, ncap);
            if (nb == NULL) {
                snprintf(err, errlen, "%s: out of memory", path);
                free(buf);
                fclose(f);
                return -1;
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
        snprintf(err, errlen, "%s: read error", path);
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    *buf_out = buf;
    *len_out = len;
    return 0;
}

static int epi_vgg_read_table(const char *path, epi_vgg_table *t, char *err, size_t errlen)
{
    char *buf = NULL;
    size_t len = 0;
    int rc;
    memset(t, 0, sizeof *t);
    if (epi_vgg_slurp(path, &buf, &len, err, errlen) < 0)
        return -1;
    rc = epi_vgg_parse_table(buf, len, path, t, err, errlen);
    free(buf);
    return rc;
}

static int epi_vgg_exists(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return 0;
    fclose(f);
    return 1;
}

/* Layout: 0 = Merton style, 1 = house style; -1 unknown */
static int epi_vgg_layout(const char *dir, char *track, size_t len)
{
    snprintf(track, len, "%s/2D/nview-corners", dir);
    if (epi_vgg_exists(track))
        return 0;
    snprintf(track, len, "%s/2D/house.nview-corners", dir);
    if (epi_vgg_exists(track))
        return 1;
    return -1;
}

static void epi_vgg_view_path(const char *dir, int layout, int view, const char *what, char *out, size_t len)
{
    if (layout == 0)
        snprintf(out, len, "%s/2D/%03d.%s", dir, view + 1, what);
    else if (strcmp(what, "P") == 0)
        snprintf(out, len, "%s/3D/house.%03d.P", dir, view);
    else
        snprintf(out, len, "%s/2D/house.%03d.%s", dir, view, what);
}

int epi_vgg_image_path(const char *dir, int view, char *out, size_t len)
{
    static const char *const ext[2] = { "jpg", "png" };
    char tmp[4096];
    int layout, e;
    if (dir == NULL || out == NULL || view < 0 || view > 998)
        return -1;
    layout = epi_vgg_layout(dir, tmp, sizeof tmp);
    for (e = 0; e < 2; e++) {
        if (layout == 1)
            snprintf(tmp, sizeof tmp, "%s/images/house.%03d.%s", dir, view, ext[1 - e]);
        else
            snprintf(tmp, sizeof tmp, "%s/images/%03d.%s", dir, view + 1, ext[e]);
        if (epi_vgg_exists(tmp) && strlen(tmp) < len) {
            memcpy(out, tmp, strlen(tmp) + 1);
            return 0;
        }
    }
    return -1;
}

int epi_vgg_load_pair(const char *dir, int vi, int vj, epi_vgg_pair *out, char *err, size_t errlen)
{
    char path[4096], tpath[4096];
    epi_vgg_table tr = { 0 }, c1 = { 0 }, c2 = { 0 }, P = { 0 };
    int layout, rc = -1, v;
    memset(out, 0, sizeof *out);
    layout = epi_vgg_layout(dir, tpath, sizeof tpath);
    if (layout < 0) {
        snprintf(err, errlen, "%s: no 2D/nview-corners or 2D/house.nview-corners file (not a VGG multi-view folder)",
                 dir);
        return -1;
    }
    if (epi_vgg_read_table(tpath, &tr, err, errlen) < 0)
        goto done;
    if (vi < 0 || vj < 0 || (size_t)vi >= tr.cols || (size_t)vj >= tr.cols || vi == vj) {
        snprintf(err, errlen, "views %d,%d: need two different views in 0..%zu", vi, vj, tr.cols ? tr.cols - 1 : 0);
        goto done;
    }
    epi_vgg_view_path(dir, layout, vi, "corners", path, sizeof path);
    if (epi_vgg_read_table(path, &c1, err, errlen) < 0)
        goto done;
    epi_vgg_view_path(dir, layout, vj, "corners", path, sizeof path);
    if (epi_vgg_read_table(path, &c2, err, errlen) < 0)
        goto done;
    if (epi_vgg_pair_from_tables(&tr, &c1, &c2, vi, vj, tpath, out, err, errlen) < 0)
        goto done;
    /* camera matrices are optional: a missing or malformed one clears has_P */
    out->has_P = 1;
    for (v = 0; v < 2 && out->has_P; v++) {
        char perr[256];
        epi_vgg_view_path(dir, layout, v == 0 ? vi : vj, "P", path, sizeof path);
        if (!epi_vgg_exists(path) || epi_vgg_read_table(path, &P, perr, sizeof perr) < 0 || P.rows * P.cols != 12)
            out->has_P = 0;
        else
            memcpy(v == 0 ? out->P1 : out->P2, P.v, 12 * sizeof(double));
        epi_vgg_table_free(&P);
    }
    rc = 0;
done:
    epi_vgg_table_free(&tr);
    epi_vgg_table_free(&c1);
    epi_vgg_table_free(&c2);
    if (rc < 0)
        epi_vgg_free(out);
    return rc;
}

int epi_vgg_load_points3d(const char *dir, double **X_out, size_t *n_out, char *err, size_t errlen)
{
    char path[4096];
    epi_vgg_table t;
    snprintf(path, sizeof path, "%s/3D/p3d", dir);
    if (!epi_vgg_exists(path))
        snprintf(path, sizeof path, "%s/3D/house.p3d", dir);
    if (epi_vgg_read_table(path, &t, err, errlen) < 0)
        return -1;
    if (t.cols != 3) {
        snprintf(err, errlen, "%s: expected 3 columns", path);
        epi_vgg_table_free(&t);
        return -1;
    }
    *X_out = t.v;
    *n_out = t.rows;
    return 0;
}
