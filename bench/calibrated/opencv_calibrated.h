/* SPDX-License-Identifier: BSD-3-Clause */
/* OpenCV's findEssentialMat + recoverPose behind a C interface, for
 * bench/calibrated only (built when OpenCV is found). */
#ifndef EPI_BENCH_OPENCV_CALIBRATED_H
#define EPI_BENCH_OPENCV_CALIBRATED_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Make OpenCV run sequentially (cv::setNumThreads(0)), as our calls do. */
void epi_bench_cv_cal_sequential(void);

enum { EPI_BENCH_CV_RANSAC = 0, EPI_BENCH_CV_MAGSAC = 1 };

/** Pose from n normalised correspondences (y = K^-1 x, interleaved):
 *  findEssentialMat(y1, y2, I, method, 0.999, threshold) then recoverPose
 *  on its inliers. threshold in normalised units (px / focal length).
 *  @return 0, or -1 if OpenCV failed or threw. */
int epi_bench_cv_pose(const double *y1, const double *y2, size_t n, int method, double threshold,
                      double R_out[9], double t_out[3]);

#ifdef __cplusplus
}
#endif

#endif
