// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.Collections;
import java.util.EnumMap;
import java.util.EnumSet;
import java.util.Map;
import java.util.NoSuchElementException;
import java.util.Optional;
import java.util.OptionalDouble;
import java.util.Set;

/**
 * The result of {@link Reconstruction#run}: focal lengths with their standard deviations, the
 * pose {@code X2 = R X1 + t}, the 3-D points and the per-point diagnostics. Immutable; arrays are
 * returned as copies.
 */
public final class ReconstructionResult {
  private final int status;
  private final String warning;
  private final Map<ReconInfo, Double> info;
  private final double[] f;
  private final double[] r;
  private final double[] t;
  private final double[] points;
  private final double[] corrected1;
  private final double[] corrected2;
  private final double[] errors;
  private final boolean[] inFront;
  private final boolean[] inliers;

  ReconstructionResult(int status, String warning, EnumMap<ReconInfo, Double> info, double[] f,
      double[] r, double[] t, double[] points, double[] corrected1, double[] corrected2,
      double[] errors, boolean[] inFront, boolean[] inliers) {
    this.status = status;
    this.warning = warning;
    this.info = Collections.unmodifiableMap(info);
    this.f = f;
    this.r = r;
    this.t = t;
    this.points = points;
    this.corrected1 = corrected1;
    this.corrected2 = corrected2;
    this.errors = errors;
    this.inFront = inFront;
    this.inliers = inliers;
  }

  /** @return 0, or the most serious warning (W_FOCAL_UNCERTAIN, W_POINTS_BEHIND, ...). */
  public int getStatus() {
    return status;
  }

  public StatusCode getStatusCode() {
    return StatusCode.of(status);
  }

  public boolean hasWarning() {
    return status > 0;
  }

  /** @return the library's message for the warning, or null. */
  public String getWarning() {
    return warning;
  }

  /** @return every warning raised (the bits of {@link ReconInfo#WARNINGS}). */
  public Set<StatusCode> getWarnings() {
    long bits = (long) info(ReconInfo.WARNINGS);
    EnumSet<StatusCode> set = EnumSet.noneOf(StatusCode.class);
    for (StatusCode c : StatusCode.values()) {
      if (c.value() > 0 && (bits & (1L << (c.value() - 1))) != 0) {
        set.add(c);
      }
    }
    return set;
  }

  public boolean hasInfo(ReconInfo key) {
    return info.containsKey(key);
  }

  /**
   * @return the value of {@code key} as the C API reports it
   * @throws NoSuchElementException if this result has none
   */
  public double info(ReconInfo key) {
    Double v = info.get(key);
    if (v == null) {
      throw new NoSuchElementException("this result has no " + key);
    }
    return v;
  }

  public OptionalDouble findInfo(ReconInfo key) {
    Double v = info.get(key);
    return v == null ? OptionalDouble.empty() : OptionalDouble.of(v);
  }

  /** @return the focal length of camera 1, px. */
  public double getF1() {
    return info(ReconInfo.F1);
  }

  /** @return the focal length of camera 2, px. */
  public double getF2() {
    return info(ReconInfo.F2);
  }

  /** @return the standard deviation of f1, px (0 for known focal lengths). */
  public double getF1Sd() {
    return info(ReconInfo.F1_SD);
  }

  /** @return the standard deviation of f2, px. */
  public double getF2Sd() {
    return info(ReconInfo.F2_SD);
  }

  /** @return the focal method used (for AUTO: the winner). */
  public FocalMethod getFocalMethodUsed() {
    return FocalMethod.of((int) info(ReconInfo.FOCAL_METHOD_USED));
  }

  /** @return the total reprojection error E of eq. (4.52), px^2. */
  public double getReprojectionError() {
    return info(ReconInfo.REPROJECTION_ERROR);
  }

  public int getN() {
    return (int) info(ReconInfo.N);
  }

  /** @return the number of points in front of both cameras. */
  public int getNInFront() {
    return (int) info(ReconInfo.N_IN_FRONT);
  }

  /** @return |t| of the output. */
  public double getScale() {
    return info(ReconInfo.SCALE);
  }

  /** @return the model the answer came from (E, F, a homography or a rotation). @since 1.1 */
  public ReconModel getModel() {
    return ReconModel.of((int) info(ReconInfo.MODEL));
  }

  /**
   * @return the number of correspondences the pipeline ran on: the robust search's inliers (n
   *     without robust estimation), the true entries of {@link #getInliers}
   * @since 1.1
   */
  public int getInlierCount() {
    return (int) info(ReconInfo.INLIERS);
  }

  /** @return the inliers of the robust E or F search (n without robust estimation). @since 1.1 */
  public int getEpipolarInlierCount() {
    return (int) info(ReconInfo.EPIPOLAR_INLIERS);
  }

  /** @return the samples the robust epipolar search drew (0 without robust estimation). @since 1.1 */
  public int getTrials() {
    return (int) info(ReconInfo.TRIALS);
  }

  /** @return the inlier threshold the robust search used, px (0 without robust estimation). @since 1.1 */
  public double getRobustThreshold() {
    return info(ReconInfo.ROBUST_THRESHOLD);
  }

  /**
   * @return the model the robust search's GRIC selection chose between the epipolar model and a
   *     homography; empty without the selection
   * @since 1.1
   */
  public Optional<ReconModel> getModelSelected() {
    int m = (int) info(ReconInfo.MODEL_SELECTED);
    return m < 0 ? Optional.empty() : Optional.of(ReconModel.of(m));
  }

  /**
   * @return true if the focal lengths are the joint maximum-likelihood (with priors: MAP)
   *     estimate of the focal lengths and the pose, false for the closed form
   * @since 1.1
   */
  public boolean isFocalMl() {
    return info(ReconInfo.FOCAL_ML) == 1;
  }

  /**
   * @return true if W_FOCAL_AMBIGUOUS was raised: AUTO chose f1 = f2 while the data do not tell
   *     the free model apart (a free focal length beyond focal_ambiguity_z combined sd, or the
   *     free focal lengths not measured at all); the sd is then widened ({@link #getF1Sd} against
   *     {@link #getF1SdNoise})
   * @since 1.1
   */
  public boolean isFocalAmbiguous() {
    return getWarnings().contains(StatusCode.W_FOCAL_AMBIGUOUS);
  }

  /**
   * @return true if W_FOCAL_MODEL_REJECTED was raised: f1 = f2 was imposed (EQUALISED, FIXED)
   *     but the free focal lengths fit the data better; the f1 = f2 estimate is returned with a
   *     widened sd
   * @since 1.1
   */
  public boolean isFocalModelRejected() {
    return getWarnings().contains(StatusCode.W_FOCAL_MODEL_REJECTED);
  }

  /** @return true if W_FOCAL_UNCERTAIN was raised (a relative sd above focal_sd_warn). @since 1.1 */
  public boolean isFocalUncertain() {
    return getWarnings().contains(StatusCode.W_FOCAL_UNCERTAIN);
  }

  /**
   * @return the criterion value (geometric MDL or AIC) of the free focal-length model, px^2;
   *     with {@link #getFocalCriterionEqual} the evidence of the AUTO choice, the smaller wins (0
   *     for the other focal methods)
   * @since 1.1
   */
  public double getFocalCriterionFree() {
    return info(ReconInfo.FOCAL_CRITERION_FREE);
  }

  /** @return the criterion value of the f1 = f2 model, px^2 (0 but for AUTO). @since 1.1 */
  public double getFocalCriterionEqual() {
    return info(ReconInfo.FOCAL_CRITERION_EQUAL);
  }

  /**
   * @return (E_equal - E_free) / sigma^2, the likelihood-ratio statistic of f1 = f2 against the
   *     free model (about chi^2 with 1 degree of freedom when f1 = f2)
   * @since 1.1
   */
  public double getFocalLikelihoodRatio() {
    return info(ReconInfo.FOCAL_LR);
  }

  /** @return {f1, f2} px of the free model (AUTO; 0 where it failed). @since 1.1 */
  public double[] getFocalFree() {
    return new double[] {info(ReconInfo.FOCAL_F1_FREE), info(ReconInfo.FOCAL_F2_FREE)};
  }

  /** @return f px of the f1 = f2 model (AUTO; 0 where it failed). @since 1.1 */
  public double getFocalEqual() {
    return info(ReconInfo.FOCAL_F_EQUAL);
  }

  /** @return the sd of f1 from the noise alone, px ({@link #getF1Sd} may be widened). @since 1.1 */
  public double getF1SdNoise() {
    return info(ReconInfo.FOCAL_F1_SD_NOISE);
  }

  /** @return the sd of f2 from the noise alone, px. @since 1.1 */
  public double getF2SdNoise() {
    return info(ReconInfo.FOCAL_F2_SD_NOISE);
  }

  /**
   * @return the covariance of (f1, f2), double[2][2] px^2: {{sd1^2, cov12}, {cov12, sd2^2}}
   *     (with f1 = f2 every entry is sd1^2)
   * @since 1.1
   */
  public double[][] getFocalCovariance() {
    double s1 = getF1Sd();
    double s2 = getF2Sd();
    double c = info(ReconInfo.FOCAL_COV12);
    return new double[][] {{s1 * s1, c}, {c, s2 * s2}};
  }

  /** @return the F of the F step as double[3][3] (x2^T F x1 = 0, unit norm). */
  public double[][] getFundamental() {
    return Points.matrix(f, 3, 3);
  }

  public double[] getFundamentalRowMajor() {
    return f.clone();
  }

  /** @return the rotation R of X2 = R X1 + t, double[3][3]. */
  public double[][] getR() {
    return Points.matrix(r, 3, 3);
  }

  public double[] getRRowMajor() {
    return r.clone();
  }

  /** @return the translation t of X2 = R X1 + t. */
  public double[] getT() {
    return t.clone();
  }

  /** @return the 3-D points, double[n][3], in camera-1 (or world) coordinates. */
  public double[][] getPoints() {
    return Points.matrix(points, points.length / 3, 3);
  }

  /** @return the 3-D points as 3n doubles (X, Y, Z per point). */
  public double[] getPointsFlat() {
    return points.clone();
  }

  /** @return the optimally corrected points of image 1, double[n][2] px. */
  public double[][] getCorrectedPoints1() {
    return Points.matrix(corrected1, corrected1.length / 2, 2);
  }

  /** @return the optimally corrected points of image 2, double[n][2] px. */
  public double[][] getCorrectedPoints2() {
    return Points.matrix(corrected2, corrected2.length / 2, 2);
  }

  /** @return the reprojection error of each point, eq. (4.51), px^2. */
  public double[] getErrors() {
    return errors.clone();
  }

  /** @return for each point, whether it lies in front of both cameras. */
  public boolean[] getInFront() {
    return inFront.clone();
  }

  /**
   * @return for each correspondence, whether the reconstruction used it: false for an outlier of
   *     the robust search (its point, corrected points and error are NaN); all true without
   *     robust estimation
   */
  public boolean[] getInliers() {
    return inliers.clone();
  }

  @Override
  public String toString() {
    return "ReconstructionResult[status=" + status + ", f1=" + getF1() + " +- " + getF1Sd()
        + ", f2=" + getF2() + " +- " + getF2Sd() + ", n=" + getN() + ", inFront=" + getNInFront()
        + (warning != null ? ", warning=" + warning : "") + "]";
  }
}
