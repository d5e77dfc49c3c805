/* SPDX-License-Identifier: BSD-3-Clause */
/* --K1 / --K2 of epipolar reconstruct: a camera matrix from the command line
 * ("fx,fy,cx,cy[,skew]") or from a file (the 9 entries of K row by row, or
 * the same 4 or 5 numbers). The library judges the matrix itself
 * (epi_recon_set_cameras: EPI_E_INVALID_CAMERA). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define EPI_CLI_K_FILE_MAX 4096 /* bytes: a camera file is a few lines */

/* Numbers separated by commas or white space, '#' to the end of a line a
 * comment. @return their count (at most cap), -1 on anything else. */
static int epi_cli_numbers(const char *s, double *v, int cap)
{
    int k = 0;
    for (;;) {
        char *end;
        double x;
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n' || *s == ',' || *s == '#') {
            if (*s == '#')
                while (*s && *s != '\n')
                    s++;
            else
                s++;
        }
        if (*s == '\0')
            return k;
        if (k >= cap)
            return -1;
        errno = 0;
        x = strtod(s, &end);
        if (end == s || errno == ERANGE || !isfinite(x))
            return -1;
        if (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n' && *end != ',' && *end != '#')
            return -1;
        v[k++] = x;
        s = end;
    }
}

static int epi_cli_camera_from(const double *v, int k, double K[9])
{
    memset(K, 0, 9 * sizeof(double));
    if (k == 9) {
        memcpy(K, v, 9 * sizeof(double));
        return 0;
    }
    if (k != 4 && k != 5)
        return -1;
    K[0] = v[0];
    K[4] = v[1];
    K[2] = v[2];
    K[5] = v[3];
    K[1] = k == 5 ? v[4] : 0.0;
    K[8] = 1.0;
    return 0;
}

int epi_cli_camera_parse(const char *val, double K_out[9], char *err, size_t errlen)
{
    double v[10], K[9];
    char buf[EPI_CLI_K_FILE_MAX + 1];
    size_t len;
    FILE *f;
    int k;
    if (strchr(val, ',') != NULL && (k = epi_cli_numbers(val, v, 10)) >= 0) {
        if (k != 4 && k != 5) {
            snprintf(err, errlen, "expected fx,fy,cx,cy[,skew] in pixels, got %d numbers", k);
            return -1;
        }
        epi_cli_camera_from(v, k, K_out);
        return 0;
    }
    f = fopen(val, "rb");
    if (f == NULL) {
        snprintf(err, errlen, "neither fx,fy,cx,cy[,skew] nor a readable file: %s", strerror(errno));
        return -1;
    }
    len = fread(buf, 1, sizeof buf, f);
    fclose(f);
    if (len > EPI_CLI_K_FILE_MAX || memchr(buf, '\0', len) != NULL) {
        snprintf(err, errlen, "the file is not a camera matrix (binary, or over %d bytes)", EPI_CLI_K_FILE_MAX);
        return -1;
    }
    buf[len] = '\0';
    k = epi_cli_numbers(buf, v, 10);
    if (k < 0 || epi_cli_camera_from(v, k, K) < 0) {
        snprintf(err, errlen, "the file must hold the 9 entries of K row by row (or fx fy cx cy [skew]), "
                 "as decimal numbers");
        return -1;
    }
    memcpy(K_out, K, sizeof K);
    return 0;
}

int epi_cli_cameras_check(const epi_cli_opts *o)
{
    if (o->has_K[1] && !o->has_K[0]) {
        epi_cli_error("--K2 needs --K1 (--K1 alone is the camera of both images)");
        return EPI_EXIT_USAGE;
    }
    if (o->has_K[0] && (o->n_focal > 0 || o->focal_method >= 0 || o->n_pp > 0 || o->n_size > 0)) {
        epi_cli_error("--K1/--K2 give the focal lengths and principal points; they cannot be combined with "
                      "--focal, --focal-method, --principal-point or --image-size");
        return EPI_EXIT_USAGE;
    }
    return 0;
}

static const double *epi_cli_K2(const epi_cli_opts *o) { return o->has_K[1] ? o->K + 9 : o->K; }

int epi_cli_cameras_apply(const epi_cli_opts *o, epi_recon *rec, double pp1_out[2], double pp2_out[2])
{
    const double *K2 = epi_cli_K2(o);
    epi_status st;
    if (!o->has_K[0])
        return 0;
    st = epi_recon_set_cameras(rec, o->K, K2);
    if (st < 0) {
        epi_cli_error("--K1/--K2: %s [%s]", epi_recon_last_message(rec), epi_status_name(st));
        return EPI_EXIT_USAGE;
    }
    pp1_out[0] = o->K[2];
    pp1_out[1] = o->K[5];
    pp2_out[0] = K2[2];
    pp2_out[1] = K2[5];
    return 0;
}

void epi_cli_cameras_json(epi_json *j, const epi_cli_opts *o)
{
    if (!o->has_K[0])
        return;
    epi_json_mat(j, "K1", o->K, 3, 3);
    epi_json_mat(j, "K2", epi_cli_K2(o), 3, 3);
}
