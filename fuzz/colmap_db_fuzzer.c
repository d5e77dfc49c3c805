/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: the COLMAP database reader of epipolar colmap-verify
 * (tools/io/colmap_db.c). The first byte chooses:
 *   0: the rest is a whole database file: written to a temporary file,
 *      opened, read (with and without overwrite) and closed;
 *   1: a keypoint blob: rows and cols from the next 2 x 4 bytes (signed),
 *      the blob is the rest;
 *   2: a match blob: rows, cols, n1, n2 from the next 4 x 4 bytes;
 *   3: a camera row: model and prior_focal_length from the next 2 x 4
 *      bytes (signed), the params blob is the rest.
 *
 * Properties: open and read return 0 or -1, -1 with a terminated,
 * non-empty message; on 0 every pair's matches index existing keypoints
 * and every keypoint is finite; a parser returns 0 with an array that
 * holds exactly what the blob says (finite keypoints, match indices below
 * n1, n2), or -1 with a message and no array; the camera parser returns
 * 1 with a K of positive finite focal lengths, finite principal point and
 * last row (0, 0, 1), 0 with K untouched, or -1 with a message and K
 * untouched. A database is never written
 * (the harness checks that the file is byte-identical afterwards).
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, write, close */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "colmap_db.h"
#include "fuzz_input.h"

static int32_t take_i32(const uint8_t **d, size_t *n)
{
    int32_t v = 0;
    if (*n >= 4) {
        memcpy(&v, *d, 4);
        *d += 4;
        *n -= 4;
    }
    return v;
}

static void check_db(const epi_colmap_db *db, int rc)
{
    size_t i, k;
    EPI_FZ_ASSERT(rc == 0 || rc == -1, "rc %d", rc);
    if (rc < 0) {
        EPI_FZ_ASSERT(memchr(db->err, '\0', sizeof db->err) != NULL && db->err[0] != '\0', "message");
        return;
    }
    for (i = 0; i < db->n_images; i++)
        for (k = 0; k < 2 * db->images[i].n; k++)
            EPI_FZ_ASSERT(isfinite(db->images[i].xy[k]), "keypoint not finite");
    for (i = 0; i < db->n_pairs; i++) {
        const epi_colmap_pair *p = &db->pairs[i];
        EPI_FZ_ASSERT(p->im1 != NULL && p->im2 != NULL && p->n > 0, "pair without images");
        for (k = 0; k < p->n; k++)
            EPI_FZ_ASSERT(p->m[2 * k] < p->im1->n && p->m[2 * k + 1] < p->im2->n, "match beyond keypoints");
    }
}

static void fuzz_file(const uint8_t *data, size_t size)
{
    char path[] = "/tmp/epi-colmap-fuzz-XXXXXX";
    int fd = mkstemp(path), pass;
    unsigned char *back;
    FILE *f;
    EPI_FZ_ASSERT(fd >= 0, "mkstemp");
    EPI_FZ_ASSERT(write(fd, data, size) == (ssize_t)size, "write");
    close(fd);
    for (pass = 0; pass < 2; pass++) {
        epi_colmap_db db;
        int rc = epi_colmap_open(&db, path, 0);
        if (rc == 0)
            rc = epi_colmap_read(&db, pass);
        check_db(&db, rc);
        epi_colmap_close(&db);
    }
    back = (unsigned char *)malloc(size + 1);
    f = fopen(path, "rb");
    EPI_FZ_ASSERT(back != NULL && f != NULL, "reopen");
    EPI_FZ_ASSERT(fread(back, 1, size + 1, f) == size && (size == 0 || memcmp(back, data, size) == 0),
                  "the database was changed by reading it");
    fclose(f);
    free(back);
    remove(path);
}

static void fuzz_keypoints(const uint8_t *d, size_t n)
{
    int64_t rows = take_i32(&d, &n), cols = take_i32(&d, &n);
    double *xy = (double *)1;
    char err[256];
    int rc = epi_colmap_parse_keypoints(rows, cols, d, n, &xy, err, sizeof err);
    if (rc == 0) {
        int64_t i;
        EPI_FZ_ASSERT(xy != NULL && (uint64_t)n == (uint64_t)rows * (uint64_t)(rows ? cols : 0) * 4, "size");
        for (i = 0; i < 2 * rows; i++)
            EPI_FZ_ASSERT(isfinite(xy[i]), "not finite");
        free(xy);
    } else {
        EPI_FZ_ASSERT(rc == -1 && xy == NULL && err[0] != '\0', "failure contract");
    }
}

static void fuzz_matches(const uint8_t *d, size_t n)
{
    int64_t rows = take_i32(&d, &n), cols = take_i32(&d, &n);
    size_t n1 = (uint32_t)take_i32(&d, &n), n2 = (uint32_t)take_i32(&d, &n);
    uint32_t *m = (uint32_t *)1;
    char err[256];
    int rc = epi_colmap_parse_matches(rows, cols, d, n, n1, n2, &m, err, sizeof err);
    if (rc == 0) {
        int64_t i;
        EPI_FZ_ASSERT(m != NULL && (uint64_t)n == (uint64_t)rows * 8u, "size");
        for (i = 0; i < rows; i++)
            EPI_FZ_ASSERT(m[2 * i] < n1 && m[2 * i + 1] < n2, "index");
        free(m);
    } else {
        EPI_FZ_ASSERT(rc == -1 && m == NULL && err[0] != '\0', "failure contract");
    }
}

static void fuzz_camera(const uint8_t *d, size_t n)
{
    int64_t model = take_i32(&d, &n), prior = take_i32(&d, &n);
    double K[9], K0[9];
    char err[256] = "";
    int rc, i;
    for (i = 0; i < 9; i++)
        K[i] = K0[i] = -7.0;
    rc = epi_colmap_parse_camera(model, d, n, prior, K, err, sizeof err);
    EPI_FZ_ASSERT(rc >= -1 && rc <= 1, "rc %d", rc);
    if (rc == 1) {
        EPI_FZ_ASSERT(K[0] > 0 && K[4] > 0 && isfinite(K[0]) && isfinite(K[4]) && isfinite(K[2]) && isfinite(K[5]),
                      "K");
        EPI_FZ_ASSERT(K[6] == 0 && K[7] == 0 && K[8] == 1 && K[3] == 0, "last row");
    } else {
        EPI_FZ_ASSERT(memcmp(K, K0, sizeof K) == 0, "K touched");
        EPI_FZ_ASSERT(rc == 0 || err[0] != '\0', "message");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    switch (data[0] % 4) {
    case 0:
        fuzz_file(data + 1, size - 1);
        break;
    case 1:
        fuzz_keypoints(data + 1, size - 1);
        break;
    case 2:
        fuzz_matches(data + 1, size - 1);
        break;
    default:
        fuzz_camera(data + 1, size - 1);
        break;
    }
    return 0;
}
