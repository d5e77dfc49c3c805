/* SPDX-License-Identifier: BSD-3-Clause */
/* Ground-truth cameras of the VGG sets from their 3x4 matrices, for the
 * tests and benchmarks that compare with them. */
#ifndef EPI_VGG_TRUTH_H
#define EPI_VGG_TRUTH_H

#include <stddef.h>

typedef struct gt_cam {
    double K[9], R[9], t[3];
} gt_cam;

/** P (3x4, row-major) = lambda K [R | t], K upper triangular with positive
 *  diagonal and K33 = 1, the sign of lambda chosen so that the world point
 *  Xw has positive depth (mirror: the frame of Model House, P diag(-1, -1,
 *  -1, 1) with -Xw). @return 0, or -1 if R is not a proper rotation. */
int gt_from_P(const double P[12], int mirror, const double Xw[3], gt_cam *c);
/** sqrt(fx fy) of the camera. */
double gt_focal(const gt_cam *c);
/** X2 = R X1 + t between the two ground-truth cameras, |t| = 1. */
void gt_relative(const gt_cam *a, const gt_cam *b, double R[9], double t[3]);
/** Map image points to the ideal camera [f 0 cx; 0 f cy] of f = gt_focal:
 *  x <- K_ideal K^-1 x. */
void to_ideal(const gt_cam *c, double *x, size_t n);

#endif
