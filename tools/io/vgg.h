/*
 * Reader of the Oxford VGG multi-view layout (as in ../shared/data):
 * per-view corner files "x y" per line, an n-view track file with one
 * column per view holding a 0-based corner index or '*' / -1 when missing,
 * and optional 3x4 camera matrices. Two layouts are recognised:
 *   DIR/2D/00K.corners, DIR/2D/nview-corners, DIR/2D/00K.P   (K = view + 1)
 *   DIR/2D/house.00K.corners, DIR/2D/house.nview-corners, DIR/3D/house.00K.P (K = view)
 * Uses only the C library and the public conventions (interleaved x, y).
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

#endif
