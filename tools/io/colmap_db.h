/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * A COLMAP database (SQLite) as the input and output of geometric
 * verification: keypoints and raw matches in, two_view_geometries out.
 * The database is hostile input: everything is read and checked before
 * anything is written (tables and columns, blob sizes, counts, match
 * indices within the keypoints), and the rows are written in one
 * transaction, so a database that fails is left unchanged.
 *
 * COLMAP's formats: keypoints rows x cols float32 (cols 2, 4 or 6; x, y
 * first), matches rows x 2 uint32 keypoint indices, pair_id = image_id1 *
 * 2147483647 + image_id2 (image_id1 < image_id2); two_view_geometries F, E,
 * H as float64 3x3 row-major, config a TwoViewGeometry::ConfigurationType.
 */
#ifndef EPI_COLMAP_DB_H
#define EPI_COLMAP_DB_H

#include <stddef.h>
#include <stdint.h>

#define EPI_COLMAP_MAX_IMAGE_ID 2147483647LL
#define EPI_COLMAP_MAX_ROWS (1L << 26) /* rows of one keypoint or match blob */
/* COLMAP TwoViewGeometry::ConfigurationType values written here */
#define EPI_COLMAP_CONFIG_DEGENERATE 1
#define EPI_COLMAP_CONFIG_CALIBRATED 2
#define EPI_COLMAP_CONFIG_UNCALIBRATED 3
#define EPI_COLMAP_CONFIG_PLANAR 4
#define EPI_COLMAP_CONFIG_PLANAR_OR_PANORAMIC 6
#define EPI_COLMAP_CONFIG_PANORAMIC 5

typedef struct epi_colmap_image {
    int64_t image_id;
    size_t n;   /* keypoints */
    double *xy; /* 2n: x, y of each */
    int calibrated; /* 1: the camera has a prior focal length and a pinhole-type model; K holds it */
    double K[9];    /* row-major camera matrix (distortion ignored) when calibrated */
} epi_colmap_image;

typedef struct epi_colmap_pair {
    int64_t pair_id;
    const epi_colmap_image *im1, *im2;
    size_t n;    /* raw matches */
    uint32_t *m; /* 2n: keypoint index in image 1, in image 2 */
} epi_colmap_pair;

/* one row of two_view_geometries */
typedef struct epi_colmap_geometry {
    int config;
    size_t n_inliers;
    const unsigned char *mask; /* n of the pair: which raw matches are inliers (NULL when n_inliers = 0) */
    int has_F, has_E, has_H;   /* which of F, E, H are written (none when DEGENERATE) */
    double F[9];
    double E[9], H[9];
} epi_colmap_geometry;

typedef struct epi_colmap_db {
    void *sql; /* sqlite3 * */
    epi_colmap_image *images;
    size_t n_images;
    epi_colmap_pair *pairs; /* pairs with matches and no geometry yet (all with overwrite) */
    size_t n_pairs;
    size_t n_matched;  /* rows of the matches table */
    size_t n_skipped;  /* pairs that already had a geometry */
    char err[512];
} epi_colmap_db;

/** Open an existing database for reading and writing (never creates one),
 *  check its schema and that it can be written (not read-only, not locked
 *  within timeout_ms). @return 0, or -1 with db->err. */
int epi_colmap_open(epi_colmap_db *db, const char *path, int timeout_ms);
/** Read and check keypoints and matches. @return 0 or -1 (db->err). */
int epi_colmap_read(epi_colmap_db *db, int overwrite);
/** Write one geometry per pair (g[k] for db->pairs[first + k], k < count)
 *  in one transaction. @return 0, or -1 (db->err; nothing written). */
int epi_colmap_write(epi_colmap_db *db, size_t first, size_t count, const epi_colmap_geometry *g);
void epi_colmap_close(epi_colmap_db *db);

/* The checks of one blob (pure functions; the fuzz target calls them).
 * Each returns 0 and a malloc'ed array, or -1 with a message in err. */
int epi_colmap_parse_keypoints(int64_t rows, int64_t cols, const void *blob, size_t len, double **xy_out,
                               char *err, size_t errlen);
int epi_colmap_parse_matches(int64_t rows, int64_t cols, const void *blob, size_t len, size_t n1, size_t n2,
                             uint32_t **m_out, char *err, size_t errlen);
/* One row of the cameras table: model, params (float64 blob), prior_focal_length.
 * Pinhole-type models SIMPLE_PINHOLE (0), PINHOLE (1), SIMPLE_RADIAL (2),
 * RADIAL (3) and OPENCV (4) with a prior focal length give K (fx, fy, cx,
 * cy; the distortion parameters are ignored) and return 1; no prior focal
 * length or another model return 0 (F is estimated); a params blob of the
 * wrong size for its model, or non-finite or non-positive focal lengths,
 * non-finite principal points, with a prior focal length, return -1. */
int epi_colmap_parse_camera(int64_t model, const void *params, size_t len, int64_t prior_focal_length,
                            double K_out[9], char *err, size_t errlen);

#endif
