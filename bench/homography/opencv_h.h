/* SPDX-License-Identifier: BSD-3-Clause */
/* OpenCV's homography estimators in the same process (C interface to
 * opencv_h.cpp; built only when libopencv-dev is found). */
#ifndef EPI_BENCH_OPENCV_H_H
#define EPI_BENCH_OPENCV_H_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** findHomography with method 0, LMEDS, RANSAC or USAC_MAGSAC (which = 0..3),
 *  reprojection threshold thr px. @return 0 on success (H row-major). */
int epi_bench_cv_find_homography(int which, const double *x1, const double *x2, size_t n, double thr,
                                 double H_out[9]);
/** decomposeHomographyMat: up to 4 solutions (R 9, t 3, n 3 each); returns their number. */
int epi_bench_cv_decompose(const double H[9], const double K[9], double R_out[36], double t_out[12],
                           double n_out[12]);
const char *epi_bench_cv_version(void);

#ifdef __cplusplus
}
#endif

#endif
