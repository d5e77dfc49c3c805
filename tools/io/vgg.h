/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Reader of the Oxford VGG multi-view layout (as in ../shared/data):
 * per-view corner files "x y" per line, an n-view track file with one
 * column per view holding a 0-based corner index or '*' / -1 when missing,
 * and optional 3x4 camera matrices. Two layouts are recognised:
 *   DIR/2D/00K.corners, DIR/2D/nview-corners, DIR/2D/00K.P   (K = view + 1)
 *   DIR/2D/house.00K.corners, DIR/2D/house.nview-corners, DIR/3D/house.00K.P (K = view)
 * Uses only the C library and the public conventions (interleaved x, y).
 *
 * Two levels: the file loaders (epi_vgg_load_*) read files and call the
 * pure buffer parsers (epi_vgg_parse_table, epi_vgg_pair_from_tables),
 * which read only the bytes they are given, never print and never exit;
 * a fuzz target can call those directly. Errors are "FILE:LINE: what".
 */
#ifndef EPI_TOOLS_VGG_H
#define EPI_TOOLS_VGG_H

#include <stddef.h>

typedef struct epi_vgg_pair {
    size_t n;       /* correspondences */
    double *x1;     /* 2n doubles, view i */
    double *x2;     /* 2n doubles, view j */
    size_t *track;  /* n: row of the track file (= line of the 3-D point file) */
    int has_P;      /* 1 if both camera matrices were read */
    double P1[12], P2[12]; /* row-major 3x4 */
} epi_vgg_pair;

/** Load the correspondences between views vi and vj (0-based columns).
 *  @return 0 on success; otherwise -1 and a message in err (size errlen). */
int epi_vgg_load_pair(const char *dir, int vi, int vj, epi_vgg_pair *out, char *err, size_t errlen);
void epi_vgg_free(epi_vgg_pair *p);
/** Load the 3-D points file (DIR/3D/p3d or DIR/3D/house.p3d): 3 doubles per
 *  row. @return 0 or -1. */
int epi_vgg_load_points3d(const char *dir, double **X_out, size_t *n_out, char *err, size_t errlen);

/** Path of the image of view @p view (0-based) if one exists:
 *  DIR/images/00K.{jpg,png} (K = view + 1) or DIR/images/house.00K.{png,jpg}.
 *  @return 0 and the path in out, or -1 if there is none. */
int epi_vgg_image_path(const char *dir, int view, char *out, size_t len);

/* ---------------------------------------------------------------- pure parsers */

/** A table of numbers: rows x cols doubles, row-major; '*' is stored as -1. */
typedef struct epi_vgg_table {
    double *v;
    size_t rows, cols;
} epi_vgg_table;

/** Parse whitespace-separated numbers ('*' allowed) from @p len bytes (no
 *  terminator needed). Blank lines are skipped; every other line must have
 *  the column count of the first one; nan/inf, hexadecimal and anything
 *  that is not a decimal number are errors. @p name prefixes messages.
 *  @return 0 and the table (free with epi_vgg_table_free), or -1 with the
 *  first error in err ("name:LINE: what") and *out empty. */
int epi_vgg_parse_table(const char *buf, size_t len, const char *name, epi_vgg_table *out, char *err,
                        size_t errlen);
void epi_vgg_table_free(epi_vgg_table *t);

/** Build the correspondences of views vi, vj from a track table (one column
 *  per view, entries 0-based corner rows or -1) and the two corner tables
 *  (2 columns, x y). Entries must be integers, -1 or a valid corner row.
 *  Camera matrices are not touched (has_P = 0).
 *  @return 0, or -1 with a message ("name:LINE: what", name = tracks_name). */
int epi_vgg_pair_from_tables(const epi_vgg_table *tracks, const epi_vgg_table *c1, const epi_vgg_table *c2,
                             int vi, int vj, const char *tracks_name, epi_vgg_pair *out, char *err,
                             size_t errlen);

#endif
