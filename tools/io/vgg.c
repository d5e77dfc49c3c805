#include "vgg.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct epi_vgg_buf {
    double *v;
    size_t n, cap;
} epi_vgg_buf;

static int epi_vgg_push(epi_vgg_buf *b, double x)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        double *v = (double *)realloc(b->v, cap * sizeof(double));
        if (v == NULL)
            return -1;
        b->v = v;
        b->cap = cap;
    }
    b->v[b->n++] = x;
    return 0;
}

/* Read every whitespace-separated number of a file; '*' becomes -1. */
static int epi_vgg_read_numbers(const char *path, epi_vgg_buf *b, size_t *cols, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t lineno = 0;
    *cols = 0;
    if (f == NULL) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = line, *end;
        size_t c = 0;
        lineno++;
        for (;;) {
            double x;
            while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
                p++;
            if (*p == '\0')
                break;
            if (*p == '*') {
                x = -1.0;
                p++;
            } else {
                x = strtod(p, &end);
                if (end == p) {
                    snprintf(err, errlen, "%s:%zu: not a number", path, lineno);
                    fclose(f);
                    return -1;
                }
                p = end;
            }
            if (epi_vgg_push(b, x) < 0) {
                snprintf(err, errlen, "out of memory");
                fclose(f);
                return -1;
            }
            c++;
        }
        if (c == 0)
            continue;
        if (*cols == 0)
            *cols = c;
        else if (c != *cols) {
            snprintf(err, errlen, "%s:%zu: %zu columns, expected %zu", path, lineno, c, *cols);
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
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

void epi_vgg_free(epi_vgg_pair *p)
{
    if (p == NULL)
        return;
    free(p->x1);
    free(p->x2);
    free(p->track);
    memset(p, 0, sizeof *p);
}

int epi_vgg_load_pair(const char *dir, int vi, int vj, epi_vgg_pair *out, char *err, size_t errlen)
{
    char path[4096], tpath[4096];
    epi_vgg_buf tr = { 0 }, c1 = { 0 }, c2 = { 0 }, P = { 0 };
    size_t cols, cc, rows, r, k = 0;
    int layout, rc = -1;
    memset(out, 0, sizeof *out);
    layout = epi_vgg_layout(dir, tpath, sizeof tpath);
    if (layout < 0) {
        snprintf(err, errlen, "%s: no nview-corners file (not a VGG multi-view folder)", dir);
        return -1;
    }
    if (epi_vgg_read_numbers(tpath, &tr, &cols, err, errlen) < 0)
        goto done;
    if (vi < 0 || vj < 0 || (size_t)vi >= cols || (size_t)vj >= cols || vi == vj) {
        snprintf(err, errlen, "views %d,%d: need two different views in 0..%zu", vi, vj, cols ? cols - 1 : 0);
        goto done;
    }
    epi_vgg_view_path(dir, layout, vi, "corners", path, sizeof path);
    if (epi_vgg_read_numbers(path, &c1, &cc, err, errlen) < 0)
        goto done;
    epi_vgg_view_path(dir, layout, vj, "corners", path, sizeof path);
    if (epi_vgg_read_numbers(path, &c2, &cc, err, errlen) < 0)
        goto done;
    rows = tr.n / cols;
    out->x1 = (double *)malloc(2 * rows * sizeof(double) + 1);
    out->x2 = (double *)malloc(2 * rows * sizeof(double) + 1);
    out->track = (size_t *)malloc(rows * sizeof(size_t) + 1);
    if (out->x1 == NULL || out->x2 == NULL || out->track == NULL) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    for (r = 0; r < rows; r++) {
        double a = tr.v[r * cols + (size_t)vi], b = tr.v[r * cols + (size_t)vj];
        size_t ia, ib;
        if (a < 0 || b < 0)
            continue;
        ia = (size_t)a;
        ib = (size_t)b;
        if (2 * ia + 1 >= c1.n || 2 * ib + 1 >= c2.n) {
            snprintf(err, errlen, "%s: track row %zu refers to a missing corner", tpath, r + 1);
            goto done;
        }
        out->x1[2 * k] = c1.v[2 * ia];
        out->x1[2 * k + 1] = c1.v[2 * ia + 1];
        out->x2[2 * k] = c2.v[2 * ib];
        out->x2[2 * k + 1] = c2.v[2 * ib + 1];
        out->track[k] = r;
        k++;
    }
    out->n = k;
    out->has_P = 1;
    {
        int v;
        for (v = 0; v < 2 && out->has_P; v++) {
            epi_vgg_view_path(dir, layout, v == 0 ? vi : vj, "P", path, sizeof path);
            P.n = 0;
            if (!epi_vgg_exists(path) || epi_vgg_read_numbers(path, &P, &cc, err, errlen) < 0 || P.n != 12)
                out->has_P = 0;
            else
                memcpy(v == 0 ? out->P1 : out->P2, P.v, 12 * sizeof(double));
        }
    }
    rc = 0;
done:
    free(tr.v);
    free(c1.v);
    free(c2.v);
    free(P.v);
    if (rc < 0)
        epi_vgg_free(out);
    return rc;
}

int epi_vgg_load_points3d(const char *dir, double **X_out, size_t *n_out, char *err, size_t errlen)
{
    char path[4096];
    epi_vgg_buf b = { 0 };
    size_t cols;
    snprintf(path, sizeof path, "%s/3D/p3d", dir);
    if (!epi_vgg_exists(path))
        snprintf(path, sizeof path, "%s/3D/house.p3d", dir);
    if (epi_vgg_read_numbers(path, &b, &cols, err, errlen) < 0) {
        free(b.v);
        return -1;
    }
    if (cols != 3) {
        snprintf(err, errlen, "%s: expected 3 columns", path);
        free(b.v);
        return -1;
    }
    *X_out = b.v;
    *n_out = b.n / 3;
    return 0;
}
