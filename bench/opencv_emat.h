/* SPDX-License-Identifier: BSD-3-Clause */
/* OpenCV's five-point solver behind a C interface, for bench/speed and
 * bench/calibrated only (built when OpenCV is found). */
#ifndef EPI_BENCH_OPENCV_EMAT_H
#define EPI_BENCH_OPENCV_EMAT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** OpenCV's five-point solver on exactly five normalised correspondences:
 *  findEssentialMat with the identity camera matrix on five points, which
 *  runs the solver once (its RANSAC returns the minimal solutions when n
 *  equals the sample size), the points as CV_64FC2 matrices over the
 *  caller's arrays. E_out: up to 10 row-major E. @return the number of
 *  solutions, or -1 if OpenCV failed or threw. */
int epi_bench_cv_five_point(const double *y1, const double *y2, double E_out[90]);

#ifdef __cplusplus
}
#endif

#endif
