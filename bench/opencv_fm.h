/* SPDX-License-Identifier: BSD-3-Clause */
/* OpenCV's findFundamentalMat(FM_8POINT) behind a C interface, for
 * bench/speed only (built when OpenCV is found). */
#ifndef EPI_BENCH_OPENCV_FM_H
#define EPI_BENCH_OPENCV_FM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** "4.6.0" etc. */
const char *epi_bench_cv_version(void);
/** Make OpenCV run sequentially (cv::setNumThreads(0)). */
void epi_bench_cv_sequential(void);
/** F from n interleaved double pixel pairs, passed to OpenCV without a copy
 *  (CV_64FC2 matrices over the caller's arrays). x2^T F x1 = 0 as ours.
 *  @return 0, or -1 if OpenCV failed or threw. */
int epi_bench_cv_8point_f64(const double *x1, const double *x2, size_t n, double F_out[9]);
/** The same with points already held as std::vector<cv::Point2f> (the usual
 *  OpenCV input); epi_bench_cv_prepare_f32 fills those vectors (untimed). */
void *epi_bench_cv_prepare_f32(const double *x1, const double *x2, size_t n);
int epi_bench_cv_8point_f32(void *prepared, double F_out[9]);
void epi_bench_cv_release_f32(void *prepared);

#ifdef __cplusplus
}
#endif

#endif
