// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.Collections;
import java.util.EnumMap;
import java.util.Map;
import java.util.NoSuchElementException;
import java.util.OptionalDouble;

/**
 * The result of {@link FundamentalEstimator#estimate}: F and everything the library reports about
 * it. Immutable; arrays are returned as copies.
 */
public final class FundamentalResult {
  private final double[] f;
  private final int status;
  private final String warning;
  private final Map<FmatInfo, Double> info;
  private final double[] covariance;
  private final boolean[] inliers;

  FundamentalResult(double[] f, int status, String warning, EnumMap<FmatInfo, Double> info,
      double[] cov, boolean[] inliers) {
    this.f = f;
    this.status = status;
    this.warning = warning;
    this.info = Collections.unmodifiableMap(info);
    this.covariance = cov;
    this.inliers = inliers;
  }

  /** @return F as double[3][3]: x2^T F x1 = 0, unit Frobenius norm, rank 2. */
  public double[][] getF() {
    return Points.matrix(f, 3, 3);
  }

  /** @return F as 9 doubles, row-major (the C layout). */
  public double[] getFRowMajor() {
    return f.clone();
  }

  /** @return the status: 0, or a warning such as W_NOT_CONVERGED (1) or W_HOMOGRAPHY (2). */
  public int getStatus() {
    return status;
  }

  public StatusCode getStatusCode() {
    return StatusCode.of(status);
  }

  public boolean hasWarning() {
    return status > 0;
  }

  /** @return the library's message for a warning, or null if there was none. */
  public String getWarning() {
    return warning;
  }

  /**
   * @return whether this result has a value for {@code key} (the C API reports some only for
   *     some methods or options, e.g. ROBUST_SCORE only with robust estimation)
   */
  public boolean hasInfo(FmatInfo key) {
    return info.containsKey(key);
  }

  /**
   * @return the value of {@code key}, as the C API reports it (a double)
   * @throws NoSuchElementException if this result has none ({@link #hasInfo})
   */
  public double info(FmatInfo key) {
    Double v = info.get(key);
    if (v == null) {
      throw new NoSuchElementException("this result has no " + key);
    }
    return v;
  }

  /** @return the value of {@code key}, or empty if this result has none. */
  public OptionalDouble findInfo(FmatInfo key) {
    Double v = info.get(key);
    return v == null ? OptionalDouble.empty() : OptionalDouble.of(v);
  }

  /** @return the Sampson error sum J of eq. (14), px^2. */
  public double getResidual() {
    return info(FmatInfo.RESIDUAL);
  }

  /** @return the reprojection error of eq. (71), px^2, when the library computed it. */
  public OptionalDouble getReprojectionError() {
    return findInfo(FmatInfo.REPROJECTION_ERROR);
  }

  /** @return the noise estimate sqrt(J / (N - 7)), px. */
  public double getSigma() {
    return info(FmatInfo.SIGMA);
  }

  public int getIterations() {
    return (int) info(FmatInfo.ITERATIONS);
  }

  public boolean isConverged() {
    return info(FmatInfo.CONVERGED) != 0;
  }

  /** @return the method that produced F (for HYBRID: the winner). */
  public FmatMethod getMethodUsed() {
    return FmatMethod.of((int) info(FmatInfo.METHOD_USED));
  }

  /** @return the number of correspondences. */
  public int getN() {
    return (int) info(FmatInfo.N);
  }

  /** @return the scale f0 actually used, px. */
  public double getF0() {
    return info(FmatInfo.F0);
  }

  /**
   * @return the first-order covariance of the unit-norm F, 9 x 9, indexed like the row-major
   *     entries of F (rank 7)
   */
  public double[][] getCovariance() {
    return Points.matrix(covariance, 9, 9);
  }

  /**
   * @return for each correspondence, whether it is an inlier of F (all true without robust
   *     estimation)
   */
  public boolean[] getInliers() {
    return inliers.clone();
  }

  /** @return the number of inliers. */
  public int getInlierCount() {
    return (int) info(FmatInfo.INLIERS);
  }

  @Override
  public String toString() {
    return "FundamentalResult[status=" + status + ", residual=" + getResidual() + ", sigma="
        + getSigma() + ", iterations=" + getIterations() + ", converged=" + isConverged()
        + (warning != null ? ", warning=" + warning : "") + "]";
  }
}
