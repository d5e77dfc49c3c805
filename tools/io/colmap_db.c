/* SPDX-License-Identifier: BSD-3-Clause */
/* Reading and writing a COLMAP database with libsqlite3 (colmap_db.h). */
#include "colmap_db.h"

#include <math.h>
#include <sqlite3.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

#define DBFAIL(db, ...) fail((db)->err, sizeof (db)->err, __VA_ARGS__)

int epi_colmap_parse_keypoints(int64_t rows, int64_t cols, const void *blob, size_t len, double **xy_out,
                               char *err, size_t errlen)
{
    const unsigned char *b = (const unsigned char *)blob;
    double *xy;
    int64_t i;
    *xy_out = NULL;
    if (rows < 0 || rows > EPI_COLMAP_MAX_ROWS)
        return fail(err, errlen, "rows = %lld is outside [0, %ld]", (long long)rows, EPI_COLMAP_MAX_ROWS);
    if (rows > 0 && cols != 2 && cols != 4 && cols != 6)
        return fail(err, errlen, "cols = %lld (COLMAP keypoints have 2, 4 or 6 columns)", (long long)cols);
    if (rows == 0)
        cols = 0;
    if ((uint64_t)len != (uint64_t)rows * (uint64_t)cols * 4u)
        return fail(err, errlen, "the blob has %zu bytes, %lld x %lld float32 need %llu", len, (long long)rows,
                    (long long)cols, (unsigned long long)rows * (unsigned long long)cols * 4u);
    xy = (double *)malloc(rows > 0 ? (size_t)rows * 2 * sizeof(double) : 1);
    if (xy == NULL)
        return fail(err, errlen, "out of memory for %lld keypoints", (long long)rows);
    for (i = 0; i < rows; i++) {
        float v[2];
        memcpy(v, b + (size_t)i * (size_t)cols * 4, sizeof v); /* little-endian, as COLMAP writes it */
        if (!isfinite(v[0]) || !isfinite(v[1])) {
            free(xy);
            return fail(err, errlen, "keypoint %lld is not finite", (long long)i);
        }
        xy[2 * i] = v[0];
        xy[2 * i + 1] = v[1];
    }
    *xy_out = xy;
    return 0;
}

int epi_colmap_parse_matches(int64_t rows, int64_t cols, const void *blob, size_t len, size_t n1, size_t n2,
                             uint32_t **m_out, char *err, size_t errlen)
{
    uint32_t *m;
    int64_t i;
    *m_out = NULL;
    if (rows < 0 || rows > EPI_COLMAP_MAX_ROWS)
        return fail(err, errlen, "rows = %lld is outside [0, %ld]", (long long)rows, EPI_COLMAP_MAX_ROWS);
    if (rows > 0 && cols != 2)
        return fail(err, errlen, "cols = %lld, must be 2", (long long)cols);
    if ((uint64_t)len != (uint64_t)rows * 8u)
        return fail(err, errlen, "the blob has %zu bytes, %lld x 2 uint32 need %llu", len, (long long)rows,
                    (unsigned long long)rows * 8u);
    m = (uint32_t *)malloc(rows > 0 ? (size_t)rows * 2 * sizeof(uint32_t) : 1);
    if (m == NULL)
        return fail(err, errlen, "out of memory for %lld matches", (long long)rows);
    if (rows > 0)
        memcpy(m, blob, len);
    for (i = 0; i < rows; i++)
        if (m[2 * i] >= n1 || m[2 * i + 1] >= n2) {
            const unsigned a = m[2 * i], b = m[2 * i + 1];
            free(m);
            return fail(err, errlen, "match %lld (%u, %u) is beyond the keypoints (%zu and %zu)", (long long)i, a,
                        b, n1, n2);
        }
    *m_out = m;
    return 0;
}

/* parameter count of COLMAP's pinhole-type camera models (CameraModelId 0-4)
 * and whether fx = fy (one focal length first); the principal point follows */
static const struct {
    int nparams, one_focal;
} pinhole_models[] = { { 3, 1 }, { 4, 0 }, { 4, 1 }, { 5, 1 }, { 8, 0 } };

int epi_colmap_parse_camera(int64_t model, const void *params, size_t len, int64_t prior_focal_length,
                            double K_out[9], char *err, size_t errlen)
{
    double v[8], K[9] = { 0 };
    int np, i, nf;
    if (prior_focal_length == 0 || model < 0 || model >= (int64_t)(sizeof pinhole_models / sizeof pinhole_models[0]))
        return 0; /* F, as for a camera of unknown intrinsics */
    np = pinhole_models[model].nparams;
    nf = pinhole_models[model].one_focal ? 1 : 2;
    if (len != (size_t)np * sizeof(double))
        return fail(err, errlen, "params blob has %zu bytes, camera model %lld needs %d float64", len,
                    (long long)model, np);
    memcpy(v, params, len);
    for (i = 0; i < nf + 2; i++)
        if (!isfinite(v[i]) || (i < nf && !(v[i] > 0)))
            return fail(err, errlen, "params[%d] = %g: %s", i, v[i],
                        i < nf ? "a focal length must be positive and finite" : "the principal point must be finite");
    K[0] = v[0];
    K[4] = v[nf - 1];
    K[2] = v[nf];
    K[5] = v[nf + 1];
    K[8] = 1.0;
    memcpy(K_out, K, sizeof K);
    return 1;
}

/* ------------------------------------------------------------------ schema */

static const char *const required[][10] = {
    { "images", "image_id", "camera_id", NULL },
    { "cameras", "camera_id", "model", "width", "height", "params", "prior_focal_length", NULL },
    { "keypoints", "image_id", "rows", "cols", "data", NULL },
    { "matches", "pair_id", "rows", "cols", "data", NULL },
    { "two_view_geometries", "pair_id", "rows", "cols", "data", "config", "F", "E", "H" },
};

static int check_schema(epi_colmap_db *db)
{
    sqlite3 *s = (sqlite3 *)db->sql;
    size_t t;
    for (t = 0; t < sizeof required / sizeof required[0]; t++) {
        int c, ntab = 0;
        char q[128];
        sqlite3_stmt *st;
        snprintf(q, sizeof q, "PRAGMA table_info(%s)", required[t][0]);
        if (sqlite3_prepare_v2(s, q, -1, &st, NULL) != SQLITE_OK)
            return DBFAIL(db, "cannot read the schema: %s", sqlite3_errmsg(s));
        while (sqlite3_step(st) == SQLITE_ROW)
            ntab++;
        if (ntab == 0) {
            sqlite3_finalize(st);
            return DBFAIL(db, "no table '%s': not a COLMAP database", required[t][0]);
        }
        for (c = 1; c < 10 && required[t][c] != NULL; c++) {
            int found = 0;
            sqlite3_reset(st);
            while (sqlite3_step(st) == SQLITE_ROW)
                found |= sqlite3_stricmp((const char *)sqlite3_column_text(st, 1), required[t][c]) == 0;
            if (!found) {
                sqlite3_finalize(st);
                return DBFAIL(db, "table '%s' lacks the column '%s'", required[t][0], required[t][c]);
            }
        }
        sqlite3_finalize(st);
    }
    return 0;
}

int epi_colmap_open(epi_colmap_db *db, const char *path, int timeout_ms)
{
    sqlite3 *s = NULL;
    int rc;
    memset(db, 0, sizeof *db);
    rc = sqlite3_open_v2(path, &s, SQLITE_OPEN_READWRITE, NULL); /* never creates a file */
    if (rc != SQLITE_OK) {
        DBFAIL(db, "%s: cannot open for writing: %s", path, s ? sqlite3_errmsg(s) : sqlite3_errstr(rc));
        sqlite3_close(s);
        return -1;
    }
    db->sql = s;
    sqlite3_busy_timeout(s, timeout_ms);
    if (sqlite3_db_readonly(s, "main") == 1)
        return DBFAIL(db, "%s: read-only: cannot write two_view_geometries", path);
    if (sqlite3_exec(s, "SELECT count(*) FROM sqlite_master", NULL, NULL, NULL) != SQLITE_OK)
        return DBFAIL(db, "%s: not an SQLite database or cannot be read: %s", path, sqlite3_errmsg(s));
    if (check_schema(db) < 0)
        return -1;
    /* fail now, before any work, when the file cannot be written */
    if (sqlite3_exec(s, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
        return DBFAIL(db, "%s: cannot write: %s", path, sqlite3_errmsg(s));
    sqlite3_exec(s, "ROLLBACK", NULL, NULL, NULL);
    return 0;
}

/* ------------------------------------------------------------------ read */

static const epi_colmap_image *find_image(const epi_colmap_db *db, int64_t id)
{
    size_t lo = 0, hi = db->n_images; /* images are read in image_id order */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (db->images[mid].image_id < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < db->n_images && db->images[lo].image_id == id ? &db->images[lo] : NULL;
}

static int count_rows(epi_colmap_db *db, const char *table, size_t *n)
{
    sqlite3 *s = (sqlite3 *)db->sql;
    sqlite3_stmt *st;
    char q[96];
    snprintf(q, sizeof q, "SELECT count(*) FROM %s", table);
    if (sqlite3_prepare_v2(s, q, -1, &st, NULL) != SQLITE_OK || sqlite3_step(st) != SQLITE_ROW) {
        sqlite3_finalize(st);
        return DBFAIL(db, "cannot count %s: %s", table, sqlite3_errmsg(s));
    }
    *n = (size_t)sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return 0;
}

/* integer column check: COLMAP's columns are INTEGER; anything else is refused */
static int int_col(epi_colmap_db *db, sqlite3_stmt *st, int c, const char *what, int64_t *v)
{
    if (sqlite3_column_type(st, c) != SQLITE_INTEGER)
        return DBFAIL(db, "%s is not an integer", what);
    *v = sqlite3_column_int64(st, c);
    return 0;
}

static int blob_col(epi_colmap_db *db, sqlite3_stmt *st, int c, const char *what, const void **p, size_t *len)
{
    int type = sqlite3_column_type(st, c);
    if (type != SQLITE_BLOB && type != SQLITE_NULL)
        return DBFAIL(db, "%s is not a BLOB", what);
    *p = sqlite3_column_blob(st, c);
    *len = (size_t)sqlite3_column_bytes(st, c);
    return 0;
}

/* the camera of a keypoints row (columns 5-8); an image without a camera row is uncalibrated */
static int read_camera(epi_colmap_db *db, sqlite3_stmt *st, epi_colmap_image *im)
{
    int64_t model = 0, prior = 0;
    const void *blob = NULL;
    size_t len = 0;
    char what[96], err[256];
    int rc;
    if (sqlite3_column_type(st, 5) == SQLITE_NULL)
        return 0;
    snprintf(what, sizeof what, "camera %lld of image %lld", (long long)sqlite3_column_int64(st, 5),
             (long long)im->image_id);
    if (int_col(db, st, 6, what, &model) < 0 || int_col(db, st, 8, what, &prior) < 0 ||
        blob_col(db, st, 7, what, &blob, &len) < 0)
        return -1;
    rc = epi_colmap_parse_camera(model, blob, len, prior, im->K, err, sizeof err);
    if (rc < 0) {
        free(im->xy);
        im->xy = NULL;
        return DBFAIL(db, "%s: %s", what, err);
    }
    im->calibrated = rc;
    return 0;
}

static int read_keypoints(epi_colmap_db *db)
{
    sqlite3 *s = (sqlite3 *)db->sql;
    sqlite3_stmt *st;
    size_t cap;
    int rc = 0;
    char what[96];
    if (count_rows(db, "keypoints", &cap) < 0)
        return -1;
    db->images = (epi_colmap_image *)calloc(cap > 0 ? cap : 1, sizeof *db->images);
    if (db->images == NULL)
        return DBFAIL(db, "out of memory for %zu images", cap);
    if (sqlite3_prepare_v2(s,
                           "SELECT k.image_id, k.rows, k.cols, k.data, i.image_id, c.camera_id, c.model, c.params, "
                           "c.prior_focal_length FROM keypoints k LEFT JOIN images i ON i.image_id = k.image_id "
                           "LEFT JOIN cameras c ON c.camera_id = i.camera_id ORDER BY k.image_id",
                           -1, &st, NULL) != SQLITE_OK)
        return DBFAIL(db, "cannot read keypoints: %s", sqlite3_errmsg(s));
    while (rc == 0 && db->n_images < cap && sqlite3_step(st) == SQLITE_ROW) {
        epi_colmap_image *im = &db->images[db->n_images];
        int64_t rows = 0, cols = 0;
        const void *blob = NULL;
        size_t len = 0;
        char err[256];
        snprintf(what, sizeof what, "keypoints of image %lld", (long long)sqlite3_column_int64(st, 0));
        if (int_col(db, st, 0, what, &im->image_id) < 0 || int_col(db, st, 1, what, &rows) < 0 ||
            int_col(db, st, 2, what, &cols) < 0 || blob_col(db, st, 3, what, &blob, &len) < 0)
            rc = -1;
        else if (sqlite3_column_type(st, 4) == SQLITE_NULL)
            rc = DBFAIL(db, "%s: no such image", what);
        else if (epi_colmap_parse_keypoints(rows, cols, blob, len, &im->xy, err, sizeof err) < 0)
            rc = DBFAIL(db, "%s: %s", what, err);
        else if (read_camera(db, st, im) < 0) {
            free(im->xy); /* not counted in n_images: epi_colmap_close would not free it */
            im->xy = NULL;
            rc = -1;
        } else {
            im->n = (size_t)rows;
            db->n_images++;
        }
    }
    sqlite3_finalize(st);
    return rc;
}

static int already_verified(epi_colmap_db *db, sqlite3_stmt *q, int64_t pair_id)
{
    int found;
    sqlite3_reset(q);
    sqlite3_bind_int64(q, 1, pair_id);
    found = sqlite3_step(q) == SQLITE_ROW;
    (void)db;
    return found;
}

static int read_one_match(epi_colmap_db *db, sqlite3_stmt *st, sqlite3_stmt *q, int overwrite)
{
    int64_t pair_id = 0, rows = 0, cols = 0, id2;
    const void *blob = NULL;
    size_t len = 0;
    char what[96], err[256];
    epi_colmap_pair *p = &db->pairs[db->n_pairs];
    snprintf(what, sizeof what, "matches of pair %lld", (long long)sqlite3_column_int64(st, 0));
    if (int_col(db, st, 0, what, &pair_id) < 0 || int_col(db, st, 1, what, &rows) < 0 ||
        int_col(db, st, 2, what, &cols) < 0 || blob_col(db, st, 3, what, &blob, &len) < 0)
        return -1;
    if (pair_id < 0)
        return DBFAIL(db, "%s: negative pair_id", what);
    id2 = pair_id % EPI_COLMAP_MAX_IMAGE_ID;
    p->pair_id = pair_id;
    p->im1 = find_image(db, (pair_id - id2) / EPI_COLMAP_MAX_IMAGE_ID);
    p->im2 = find_image(db, id2);
    if (rows > 0 && (p->im1 == NULL || p->im2 == NULL))
        return DBFAIL(db, "%s: images %lld and %lld must both have keypoints", what,
                      (long long)((pair_id - id2) / EPI_COLMAP_MAX_IMAGE_ID), (long long)id2);
    if (epi_colmap_parse_matches(rows, cols, blob, len, p->im1 ? p->im1->n : 0, p->im2 ? p->im2->n : 0, &p->m, err,
                                 sizeof err) < 0)
        return DBFAIL(db, "%s: %s", what, err);
    p->n = (size_t)rows;
    if (rows == 0 || (!overwrite && already_verified(db, q, pair_id))) {
        db->n_skipped += rows > 0;
        free(p->m);
        p->m = NULL;
        return 0;
    }
    db->n_pairs++;
    return 0;
}

int epi_colmap_read(epi_colmap_db *db, int overwrite)
{
    sqlite3 *s = (sqlite3 *)db->sql;
    sqlite3_stmt *st, *q;
    int rc = 0;
    if (read_keypoints(db) < 0 || count_rows(db, "matches", &db->n_matched) < 0)
        return -1;
    db->pairs = (epi_colmap_pair *)calloc(db->n_matched > 0 ? db->n_matched : 1, sizeof *db->pairs);
    if (db->pairs == NULL)
        return DBFAIL(db, "out of memory for %zu pairs", db->n_matched);
    if (sqlite3_prepare_v2(s, "SELECT pair_id, rows, cols, data FROM matches ORDER BY pair_id", -1, &st, NULL) !=
        SQLITE_OK)
        return DBFAIL(db, "cannot read matches: %s", sqlite3_errmsg(s));
    if (sqlite3_prepare_v2(s, "SELECT 1 FROM two_view_geometries WHERE pair_id = ?", -1, &q, NULL) != SQLITE_OK) {
        sqlite3_finalize(st);
        return DBFAIL(db, "cannot read two_view_geometries: %s", sqlite3_errmsg(s));
    }
    while (rc == 0 && db->n_pairs < db->n_matched && sqlite3_step(st) == SQLITE_ROW)
        rc = read_one_match(db, st, q, overwrite);
    sqlite3_finalize(st);
    sqlite3_finalize(q);
    return rc;
}

/* ------------------------------------------------------------------ write */

static int write_one(epi_colmap_db *db, sqlite3_stmt *ins, const epi_colmap_pair *p, const epi_colmap_geometry *g)
{
    uint32_t *inl = NULL;
    size_t i, k = 0;
    int rc;
    if (g->config != EPI_COLMAP_CONFIG_DEGENERATE && g->n_inliers > 0) {
        inl = (uint32_t *)malloc(2 * g->n_inliers * sizeof(uint32_t));
        if (inl == NULL)
            return DBFAIL(db, "out of memory");
        for (i = 0; i < p->n && k < g->n_inliers; i++)
            if (g->mask[i]) {
                inl[2 * k] = p->m[2 * i];
                inl[2 * k + 1] = p->m[2 * i + 1];
                k++;
            }
    }
    sqlite3_reset(ins);
    sqlite3_bind_int64(ins, 1, p->pair_id);
    sqlite3_bind_int64(ins, 2, (sqlite3_int64)k);
    sqlite3_bind_int(ins, 3, 2);
    if (k > 0)
        sqlite3_bind_blob(ins, 4, inl, (int)(2 * k * sizeof(uint32_t)), SQLITE_TRANSIENT);
    else
        sqlite3_bind_zeroblob(ins, 4, 0);
    sqlite3_bind_int(ins, 5, g->config);
    if (g->config != EPI_COLMAP_CONFIG_DEGENERATE && g->has_F)
        sqlite3_bind_blob(ins, 6, g->F, (int)sizeof g->F, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(ins, 6);
    if (g->config != EPI_COLMAP_CONFIG_DEGENERATE && g->has_E)
        sqlite3_bind_blob(ins, 7, g->E, (int)sizeof g->E, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(ins, 7);
    if (g->config != EPI_COLMAP_CONFIG_DEGENERATE && g->has_H)
        sqlite3_bind_blob(ins, 8, g->H, (int)sizeof g->H, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(ins, 8);
    rc = sqlite3_step(ins);
    free(inl);
    return rc == SQLITE_DONE ? 0 : DBFAIL(db, "cannot write pair %lld: %s", (long long)p->pair_id,
                                          sqlite3_errmsg((sqlite3 *)db->sql));
}

int epi_colmap_write(epi_colmap_db *db, size_t first, size_t count, const epi_colmap_geometry *g)
{
    sqlite3 *s = (sqlite3 *)db->sql;
    sqlite3_stmt *ins;
    size_t k;
    int rc = 0;
    if (sqlite3_exec(s, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
        return DBFAIL(db, "cannot write: %s", sqlite3_errmsg(s));
    if (sqlite3_prepare_v2(s,
                           "INSERT OR REPLACE INTO two_view_geometries (pair_id, rows, cols, data, config, F, E, H) "
                           "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                           -1, &ins, NULL) != SQLITE_OK) {
        DBFAIL(db, "cannot write two_view_geometries: %s", sqlite3_errmsg(s));
        sqlite3_exec(s, "ROLLBACK", NULL, NULL, NULL);
        return -1;
    }
    for (k = 0; rc == 0 && k < count; k++)
        rc = write_one(db, ins, &db->pairs[first + k], &g[k]);
    sqlite3_finalize(ins);
    if (rc == 0 && sqlite3_exec(s, "COMMIT", NULL, NULL, NULL) != SQLITE_OK)
        rc = DBFAIL(db, "cannot commit: %s", sqlite3_errmsg(s));
    if (rc != 0)
        sqlite3_exec(s, "ROLLBACK", NULL, NULL, NULL);
    return rc;
}

void epi_colmap_close(epi_colmap_db *db)
{
    size_t i;
    for (i = 0; i < db->n_images; i++)
        free(db->images[i].xy);
    for (i = 0; i < db->n_pairs; i++)
        free(db->pairs[i].m);
    free(db->images);
    free(db->pairs);
    sqlite3_close((sqlite3 *)db->sql);
    db->images = NULL;
    db->pairs = NULL;
    db->sql = NULL;
    db->n_images = db->n_pairs = 0;
}
