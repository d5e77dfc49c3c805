/* SPDX-License-Identifier: BSD-3-Clause */
/* Output files: the SVG epipolar-line plot and the PLY point cloud; and the
 * image-size sniffing (PNG/JPEG headers) that the plot uses. */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

/* ---------------------------------------------------------------- image size */

static unsigned epi_cli_be16(const unsigned char *p) { return ((unsigned)p[0] << 8) | p[1]; }
static unsigned long epi_cli_be32(const unsigned char *p)
{
    return ((unsigned long)p[0] << 24) | ((unsigned long)p[1] << 16) | ((unsigned long)p[2] << 8) | p[3];
}

int epi_cli_image_size(const char *path, double *w_out, double *h_out)
{
    FILE *f = fopen(path, "rb");
    unsigned char h[32];
    int rc = -1;
    if (f == NULL)
        return -1;
    if (fread(h, 1, 24, f) == 24) {
        if (memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && memcmp(h + 12, "IHDR", 4) == 0) {
            *w_out = (double)epi_cli_be32(h + 16);
            *h_out = (double)epi_cli_be32(h + 20);
            rc = 0;
        } else if (h[0] == 0xFF && h[1] == 0xD8) {
            /* walk the JPEG segments up to a start-of-frame marker */
            long pos = 2;
            int guard = 0;
            while (rc < 0 && guard++ < 10000) {
                unsigned char m[9];
                unsigned len;
                if (fseek(f, pos, SEEK_SET) != 0 || fread(m, 1, 4, f) != 4 || m[0] != 0xFF)
                    break;
                if (m[1] == 0xFF) { /* fill byte */
                    pos++;
                    continue;
                }
                if (m[1] == 0x01 || (m[1] >= 0xD0 && m[1] <= 0xD7)) { /* no length */
                    pos += 2;
                    continue;
                }
                len = epi_cli_be16(m + 2);
                if (len < 2)
                    break;
                if (m[1] >= 0xC0 && m[1] <= 0xCF && m[1] != 0xC4 && m[1] != 0xC8 && m[1] != 0xCC) {
                    if (fread(m + 4, 1, 5, f) != 5)
                        break;
                    *h_out = (double)epi_cli_be16(m + 5);
                    *w_out = (double)epi_cli_be16(m + 7);
                    rc = (*w_out > 0 && *h_out > 0) ? 0 : -1;
                    break;
                }
                pos += 2 + (long)len;
            }
        }
    }
    fclose(f);
    return rc;
}

/* ---------------------------------------------------------------- SVG */

static void epi_cli_xml_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default:
            if ((unsigned char)*s >= 0x20)
                fputc(*s, f);
        }
    }
}

/* A URL reference: unreserved characters and '/' as they are, the rest
 * percent-encoded (also makes it safe inside an XML attribute). */
static void epi_cli_url(FILE *f, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' || c == '.' ||
            c == '-' || c == '_' || c == '~')
            fputc(c, f);
        else
            fprintf(f, "%%%02X", c);
    }
}

/* The reference to write for image @p img in an SVG at @p svg: relative to
 * the SVG's folder (so the two can move together), or absolute (file://)
 * if a canonical path cannot be found. */
/* The image file as a data URI ("data:image/png;base64,..."), so that the
 * SVG renders wherever it is moved. @return 0, or -1 (not readable, not a
 * PNG or JPEG, or out of memory: the caller links the file instead). */
static int epi_cli_embed_image(FILE *f, const char *img)
{
    static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    FILE *in = fopen(img, "rb");
    unsigned char buf[3 * 1024];
    const char *mime = NULL;
    size_t got, i;
    int first = 1;
    if (in == NULL)
        return -1;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0) {
        if (first) {
            if (got >= 8 && memcmp(buf, "\x89PNG\r\n\x1a\n", 8) == 0)
                mime = "image/png";
            else if (got >= 3 && buf[0] == 0xFF && buf[1] == 0xD8 && buf[2] == 0xFF)
                mime = "image/jpeg";
            if (mime == NULL) {
                fclose(in);
                return -1;
            }
            fprintf(f, "data:%s;base64,", mime);
            first = 0;
        }
        /* full buffers are a multiple of 3 bytes: padding only at the end */
        for (i = 0; i < got; i += 3) {
            unsigned v = (unsigned)buf[i] << 16;
            size_t left = got - i;
            if (left > 1)
                v |= (unsigned)buf[i + 1] << 8;
            if (left > 2)
                v |= buf[i + 2];
            fputc(b64[(v >> 18) & 63], f);
            fputc(b64[(v >> 12) & 63], f);
            fputc(left > 1 ? b64[(v >> 6) & 63] : '=', f);
            fputc(left > 2 ? b64[v & 63] : '=', f);
        }
    }
    fclose(in);
    return first ? -1 : 0;
}

/* 1 if @p img starts like a PNG or JPEG file */
static int epi_cli_is_embeddable(const char *img)
{
    unsigned char head[8];
    FILE *in = fopen(img, "rb");
    size_t got;
    if (in == NULL)
        return 0;
    got = fread(head, 1, sizeof head, in);
    fclose(in);
    return (got == 8 && memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0) ||
           (got >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF);
}

static void epi_cli_image_ref(const char *svg, const char *img, char *out, size_t cap)
{
    char dir[PATH_MAX], rdir[PATH_MAX], rimg[PATH_MAX];
    const char *slash = strrchr(svg, '/');
    size_t k = 0, common = 0, i;
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else if (slash == svg)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - svg), svg);
    if (realpath(img, rimg) == NULL) {
        snprintf(out, cap, "%s", img);
        return;
    }
    if (realpath(dir, rdir) == NULL) {
        snprintf(out, cap, "file://%s", rimg);
        return;
    }
    /* longest common prefix ending at a path separator */
    for (i = 0; rdir[i] && rdir[i] == rimg[i]; i++)
        if (rdir[i] == '/')
            common = i;
    if (rdir[i] == '\0' && rimg[i] == '/')
        common = i;
    if (strcmp(rdir, "/") == 0)
        common = 0;
    out[0] = '\0';
    /* one "../" per folder of rdir below the common prefix */
    for (i = common; rdir[i]; i++)
        if (rdir[i] == '/' && rdir[i + 1] != '\0' && k + 4 < cap) {
            memcpy(out + k, "../", 4);
            k += 3;
        }
    snprintf(out + k, cap - k, "%s", rimg + common + 1);
}

/* Clip the line a x + b y + c = 0 to [0, w] x [0, h]. @return 1 if visible. */
static int epi_cli_clip_line(const double l[3], double w, double h, double *p)
{
    double pts[8];
    int k = 0, i;
    if (fabs(l[1]) > 1e-300) {
        double y0 = -l[2] / l[1], yw = -(l[0] * w + l[2]) / l[1];
        if (y0 >= 0 && y0 <= h) { pts[2 * k] = 0; pts[2 * k + 1] = y0; k++; }
        if (yw >= 0 && yw <= h) { pts[2 * k] = w; pts[2 * k + 1] = yw; k++; }
    }
    if (fabs(l[0]) > 1e-300) {
        double x0 = -l[2] / l[0], xh = -(l[1] * h + l[2]) / l[0];
        if (x0 >= 0 && x0 <= w) { pts[2 * k] = x0; pts[2 * k + 1] = 0; k++; }
        if (xh >= 0 && xh <= w) { pts[2 * k] = xh; pts[2 * k + 1] = h; k++; }
    }
    if (k < 2)
        return 0;
    /* the two points farthest apart (corners may appear twice) */
    {
        double best = -1;
        int a, b;
        for (a = 0; a < k; a++)
            for (b = a + 1; b < k; b++) {
                double dx = pts[2 * a] - pts[2 * b], dy = pts[2 * a + 1] - pts[2 * b + 1];
                if (dx * dx + dy * dy > best) {
                    best = dx * dx + dy * dy;
                    p[0] = pts[2 * a]; p[1] = pts[2 * a + 1]; p[2] = pts[2 * b]; p[3] = pts[2 * b + 1];
                }
            }
    }
    for (i = 0; i < 4; i++)
        if (!isfinite(p[i]))
            return 0;
    return 1;
}

/* Green (0) - yellow (0.5) - red (1). */
static void epi_cli_colour(double t, char *out, size_t cap)
{
    int r, g;
    if (!(t >= 0))
        t = 0;
    if (t > 1)
        t = 1;
    r = t < 0.5 ? (int)(510 * t) : 255;
    g = t < 0.5 ? 200 : (int)(200 * 2 * (1 - t));
    snprintf(out, cap, "#%02x%02x30", r, g);
}

static int epi_cli_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

int epi_cli_write_svg(const char *path, const epi_svg_data *d)
{
    /* one more legend line for the outliers of robust estimation */
    const double gap = 24, top = 78, bottom = d->inlier != NULL ? 58 : 40, margin = 12;
    double W = margin + d->size1[0] + gap + d->size2[0] + margin;
    double H = top + (d->size1[1] > d->size2[1] ? d->size1[1] : d->size2[1]) + bottom;
    double *err = NULL, *sorted = NULL, scale, median = 0;
    size_t n_in = 0, n_out;
    /* marks grow with the image so that they stay visible when it is shown whole */
    double big = d->size1[0] > d->size2[0] ? d->size1[0] : d->size2[0], u = big > 600 ? big / 600 : 1.0;
    size_t i, step;
    int panel, rc;
    FILE *f;
    if (d->n == 0)
        return -1;
    err = (double *)malloc(d->n * sizeof(double));
    sorted = (double *)malloc(d->n * sizeof(double));
    if (err == NULL || sorted == NULL || epi_sampson_errors(d->F, d->x1, d->x2, d->n, err) != EPI_OK) {
        free(err);
        free(sorted);
        epi_cli_error("%s: cannot compute the residuals for the plot", path);
        return -1;
    }
    /* Sampson distance, px; the colour scale from the inliers alone (the
     * outliers' distances say nothing about the noise) */
    for (i = 0; i < d->n; i++) {
        err[i] = sqrt(err[i] > 0 ? err[i] : 0);
        if (d->inlier == NULL || d->inlier[i])
            sorted[n_in++] = err[i];
    }
    n_out = d->n - n_in;
    if (n_in == 0) { /* no inlier: scale by all points */
        memcpy(sorted, err, d->n * sizeof(double));
        n_in = d->n;
    }
    qsort(sorted, n_in, sizeof(double), epi_cli_cmp_double);
    median = sorted[n_in / 2];
    free(sorted);
    /* red at 3 robust standard deviations (median |z| = 0.6745 sigma), at least 0.5 px */
    scale = 3.0 * median / 0.6745;
    if (scale < 0.5)
        scale = 0.5;
    f = fopen(path, "w");
    if (f == NULL) {
        epi_cli_error("cannot write %s: %s", path, strerror(errno));
        free(err);
        return -1;
    }
    step = (d->max_lines > 0 && d->n > (size_t)d->max_lines) ? (d->n + (size_t)d->max_lines - 1) / (size_t)d->max_lines
                                                             : 1;
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
            "width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n",
            W, H, W, H);
    fprintf(f, "<!-- written by epipolar %s: points, their epipolar lines (x2^T F x1 = 0), and the Sampson "
               "distance of each correspondence as its colour -->\n",
            epi_version_string());
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"#ffffff\"/>\n");
    fprintf(f, "<text x=\"%.0f\" y=\"24\" font-family=\"sans-serif\" font-size=\"17\" fill=\"#222\">", margin);
    epi_cli_xml_text(f, d->title ? d->title : "epipolar");
    fprintf(f, "</text>\n<text x=\"%.0f\" y=\"46\" font-family=\"sans-serif\" font-size=\"13\" fill=\"#444\">",
            margin);
    epi_cli_xml_text(f, d->subtitle ? d->subtitle : "");
    fprintf(f, "</text>\n");
    for (panel = 0; panel < 2; panel++) {
        const double *sz = panel == 0 ? d->size1 : d->size2;
        const char *img = panel == 0 ? d->image1 : d->image2;
        double ox = panel == 0 ? margin : margin + d->size1[0] + gap;
        fprintf(f, "<defs><clipPath id=\"clip%d\"><rect width=\"%.6g\" height=\"%.6g\"/></clipPath></defs>\n", panel + 1,
                sz[0], sz[1]);
        fprintf(f, "<g id=\"image%d\" transform=\"translate(%.6g %.6g)\">\n", panel + 1, ox, top);
        if (img != NULL && d->embed_images && epi_cli_is_embeddable(img)) {
            /* xlink:href only: renderers of SVG 1.1 and 2 both read it */
            fprintf(f,
                    "<image x=\"0\" y=\"0\" width=\"%.6g\" height=\"%.6g\" preserveAspectRatio=\"none\" "
                    "xlink:href=\"",
                    sz[0], sz[1]);
            epi_cli_embed_image(f, img);
            fprintf(f, "\"/>\n");
        } else if (img != NULL) {
            char ref[3 * PATH_MAX];
            if (d->embed_images)
                epi_cli_warn("%s: not a PNG or JPEG file that can be read; linked, not embedded", img);
            epi_cli_image_ref(path, img, ref, sizeof ref);
            fprintf(f, "<image x=\"0\" y=\"0\" width=\"%.6g\" height=\"%.6g\" preserveAspectRatio=\"none\" href=\"",
                    sz[0], sz[1]);
            epi_cli_url(f, ref);
            fprintf(f, "\" xlink:href=\"");
            epi_cli_url(f, ref);
            fprintf(f, "\"/>\n");
        } else {
            fprintf(f, "<rect width=\"%.6g\" height=\"%.6g\" fill=\"#f4f4f4\"/>\n", sz[0], sz[1]);
        }
        fprintf(f, "<g clip-path=\"url(#clip%d)\" stroke-width=\"%.2f\" stroke-opacity=\"0.85\">\n", panel + 1,
                1.2 * u);
        for (i = 0; i < d->n; i += step) {
            const double *F = d->F, *p = panel == 0 ? d->x2 + 2 * i : d->x1 + 2 * i;
            double l[3], seg[4] = { 0.0, 0.0, 0.0, 0.0 };
            char col[16];
            if (d->inlier != NULL && !d->inlier[i])
                continue; /* an outlier's line would only clutter the plot */
            if (panel == 0) { /* line in image 1: F^T x2 */
                l[0] = F[0] * p[0] + F[3] * p[1] + F[6];
                l[1] = F[1] * p[0] + F[4] * p[1] + F[7];
                l[2] = F[2] * p[0] + F[5] * p[1] + F[8];
            } else { /* line in image 2: F x1 */
                l[0] = F[0] * p[0] + F[1] * p[1] + F[2];
                l[1] = F[3] * p[0] + F[4] * p[1] + F[5];
                l[2] = F[6] * p[0] + F[7] * p[1] + F[8];
            }
            if (!epi_cli_clip_line(l, sz[0], sz[1], seg))
                continue;
            epi_cli_colour(err[i] / scale, col, sizeof col);
            fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\"/>\n", seg[0], seg[1],
                    seg[2], seg[3], col);
        }
        fprintf(f, "</g>\n<g stroke=\"#000\" stroke-width=\"%.2f\">\n", 0.8 * u);
        for (i = 0; i < d->n; i++) {
            const double *p = panel == 0 ? d->x1 + 2 * i : d->x2 + 2 * i;
            char col[16];
            if (d->inlier != NULL && !d->inlier[i]) {
                /* hollow and dark red: visible over any image, and told apart from a red inlier */
                fprintf(f,
                        "<circle class=\"outlier\" cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"none\" stroke=\"#a00000\" "
                        "stroke-width=\"%.2f\"><title>#%zu: %.3g px, outlier</title></circle>\n",
                        p[0], p[1], 3.2 * u, 1.4 * u, i + 1, err[i]);
                continue;
            }
            epi_cli_colour(err[i] / scale, col, sizeof col);
            fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"><title>#%zu: %.3g px</title></circle>\n",
                    p[0], p[1], ((i % step) == 0 ? 3.2 : 2.2) * u, col, i + 1, err[i]);
        }
        fprintf(f, "</g>\n<rect width=\"%.6g\" height=\"%.6g\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\"/>\n",
                sz[0], sz[1]);
        fprintf(f, "<text x=\"2\" y=\"-8\" font-family=\"sans-serif\" font-size=\"13\" fill=\"#222\">image %d%s",
                panel + 1, img ? ": " : "");
        if (img)
            epi_cli_xml_text(f, img);
        fprintf(f, "</text>\n</g>\n");
    }
    /* legend: the colour scale and what the lines are */
    {
        double y = H - bottom + 24, x = margin;
        int k;
        fprintf(f, "<g font-family=\"sans-serif\" font-size=\"12\" fill=\"#222\">\n");
        fprintf(f, "<text x=\"%.0f\" y=\"%.0f\">Sampson distance:</text>\n", x, y);
        for (k = 0; k <= 10; k++) {
            char col[16];
            epi_cli_colour(k / 10.0, col, sizeof col);
            fprintf(f, "<rect x=\"%.0f\" y=\"%.0f\" width=\"14\" height=\"12\" fill=\"%s\"/>\n", x + 118 + 14 * k,
                    y - 10, col);
        }
        fprintf(f, "<text x=\"%.0f\" y=\"%.0f\">0 to %.2f px and more (median %.3f px%s). Lines: the epipolar line of "
                   "the corresponding point%s.</text>\n",
                x + 118 + 14 * 11 + 6, y, scale, median, d->inlier ? " of the inliers" : "",
                step > 1 ? " (a subset; every point is drawn)" : "");
        if (d->inlier != NULL)
            fprintf(f, "<text x=\"%.0f\" y=\"%.0f\">Hollow dark-red circles: the %zu outliers of robust estimation "
                       "(no lines drawn).</text>\n",
                    x, y + 16, n_out);
        fprintf(f, "</g>\n");
    }
    fprintf(f, "</svg>\n");
    free(err);
    rc = ferror(f) ? -1 : 0;
    if (fclose(f) != 0)
        rc = -1;
    if (rc < 0)
        epi_cli_error("cannot write %s", path);
    return rc;
}

/* ---------------------------------------------------------------- PLY */

int epi_cli_write_ply(const char *path, const double *X, size_t n, const int *front, const size_t *index,
                      const double R[9], const double t[3], const char *comment)
{
    FILE *f = fopen(path, "w");
    double C2[3];
    size_t i;
    int k, rc;
    if (f == NULL) {
        epi_cli_error("cannot write %s: %s", path, strerror(errno));
        return -1;
    }
    /* centre of camera 2 in camera-1 coordinates: X2 = R X1 + t = 0 */
    for (k = 0; k < 3; k++)
        C2[k] = -(R[k] * t[0] + R[3 + k] * t[1] + R[6 + k] * t[2]);
    fprintf(f, "ply\nformat ascii 1.0\n");
    fprintf(f, "comment written by epipolar %s\n", epi_version_string());
    if (comment != NULL)
        fprintf(f, "comment %s\n", comment);
    fprintf(f, "comment camera-1 frame: x right, y down, z forward; X2 = R X1 + t\n");
    fprintf(f, "comment vertices 0..%zu: points (grey: in front of both cameras, red: behind one);"
               " vertex %zu: camera 1 centre (green); vertex %zu: camera 2 centre (blue)\n",
            n ? n - 1 : 0, n, n + 1);
    if (index != NULL)
        fprintf(f, "comment the inliers only; input_index: the 0-based input correspondence of each point "
                   "(-1: a camera centre)\n");
    fprintf(f, "element vertex %zu\n", n + 2);
    fprintf(f, "property float x\nproperty float y\nproperty float z\n");
    fprintf(f, "property uchar red\nproperty uchar green\nproperty uchar blue\n");
    if (index != NULL)
        fprintf(f, "property int input_index\n");
    fprintf(f, "end_header\n");
    for (i = 0; i < n; i++) {
        int ok = front == NULL || front[i];
        fprintf(f, "%.9g %.9g %.9g %s", X[3 * i], X[3 * i + 1], X[3 * i + 2], ok ? "200 200 200" : "230 40 40");
        if (index != NULL)
            fprintf(f, " %zu", index[i]);
        fputc('\n', f);
    }
    fprintf(f, "0 0 0 40 220 40%s\n", index != NULL ? " -1" : "");
    fprintf(f, "%.9g %.9g %.9g 60 110 255%s\n", C2[0], C2[1], C2[2], index != NULL ? " -1" : "");
    rc = ferror(f) ? -1 : 0;
    if (fclose(f) != 0)
        rc = -1;
    if (rc < 0)
        epi_cli_error("cannot write %s", path);
    return rc;
}
