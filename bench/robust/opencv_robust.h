/* SPDX-License-Identifier: BSD-3-Clause */
/* OpenCV's robust findFundamentalMat behind a C interface, for
 * bench/robust only (built when OpenCV is found). */
#ifndef EPI_BENCH_OPENCV_ROBUST_H
#define EPI_BENCH_OPENCV_ROBUST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The methods compared: FM_RANSAC, FM_LMEDS, USAC_DEFAULT, USAC_ACCURATE, USAC_MAGSAC. */
int epi_rb_cv_count(void);
const char *epi_rb_cv_name(int k);
const char *epi_rb_cv_version(void);
/** Run OpenCV sequentially (cv::setNumThreads(0)) and seed its generator. */
void epi_rb_cv_setup(unsigned long seed);
/** findFundamentalMat(x1, x2, method k, threshold px, confidence, max_iters, mask) on n interleaved
 *  double pixel pairs (CV_64FC2 views, no copy); x2^T F x1 = 0 as ours. F_out unit norm.
 *  mask_out (n bytes, may be NULL) receives OpenCV's inlier mask.
 *  @return 0, or -1 if OpenCV returned no 3x3 F or threw. */
int epi_rb_cv_find(int k, const double *x1, const double *x2, size_t n, double threshold, double confidence,
                   int max_iters, double F_out[9], unsigned char *mask_out);

#ifdef __cplusplus
}
#endif

#endif
