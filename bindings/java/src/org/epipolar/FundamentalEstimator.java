// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.EnumMap;
import java.util.Objects;

/**
 * Estimates the fundamental matrix F from point correspondences (libepipolar's {@code epi_fmat}).
 *
 * <p>F satisfies {@code x2^T F x1 = 0} for homogeneous pixel coordinates (x, y, 1): the OpenCV /
 * Hartley-Zisserman convention; it has unit Frobenius norm and rank 2. Points are pixels, given
 * either as {@code double[n][2]} or as 2n interleaved doubles (x0, y0, x1, y1, ...).
 *
 * <pre>{@code
 * try (FundamentalEstimator est = new FundamentalEstimator().setMethod(FmatMethod.EFNS)) {
 *   FundamentalResult r = est.estimate(x1, x2);
 *   double[][] F = r.getF();
 * }
 * }</pre>
 *
 * Options are sticky; each setter returns {@code this}. Any parameter of the C API, including
 * ones added after this class was written, is reachable with {@link #set(FmatParam, double)}.
 * Failures throw {@link EpipolarException} with the library's message. An estimator is not
 * thread-safe: use one per thread. {@link #close()} frees the C handle at once (a second close
 * does nothing); an estimator that is never closed is freed by a cleaner once unreachable.
 */
public final class FundamentalEstimator implements AutoCloseable {
  private final FmatHandle handle = new FmatHandle();

  /** An estimator with the library's defaults (EFNS from Taubin, automatic f0). */
  public FundamentalEstimator() {}

  private FmatHandle handle() {
    if (handle.isClosed()) {
      throw new IllegalStateException("this FundamentalEstimator is closed");
    }
    return handle;
  }

  /**
   * Sets any parameter.
   *
   * @throws EpipolarException (E_INVALID_ARG) if the value is outside {@link #bounds(FmatParam)}
   *     or not an integer where one is needed; the old value is kept
   */
  public FundamentalEstimator set(FmatParam p, double value) {
    handle().setParam(Objects.requireNonNull(p, "p"), value);
    return this;
  }

  /** @return the current value of parameter {@code p}. */
  public double get(FmatParam p) {
    double[] v = new double[1];
    handle().getParam(Objects.requireNonNull(p, "p"), v);
    return v[0];
  }

  /** @return the inclusive bounds {lo, hi} of parameter {@code p}. */
  public static double[] bounds(FmatParam p) {
    double[] lo = new double[1];
    double[] hi = new double[1];
    FmatHandle.paramBounds(Objects.requireNonNull(p, "p"), lo, hi);
    return new double[] {lo[0], hi[0]};
  }

  /** @return the parameters of the estimator as the library reports them, in header order. */
  public static java.util.List<Parameter> parameters() {
    return Parameter.FMAT;
  }

  /**
   * Set a parameter by its library name ("max_iter", "method"; '-' and '_' alike): a choice name for an
   * ENUM ("gold-standard"), a Boolean for a FLAG, a number otherwise.
   *
   * @param name the parameter's name
   * @param value a String, Boolean or Number
   * @return this
   * @throws IllegalArgumentException for an unknown name or a value of the wrong type
   * @throws EpipolarException (EPI_E_INVALID_ARG) for a value the library rejects
   */
  public FundamentalEstimator set(String name, Object value) {
    Parameter p = Parameter.find(Parameter.FMAT, name);
    return set(FmatParam.of(p.key()), p.encode(value));
  }

  /**
   * @param name the parameter's name
   * @return its value: a choice name (ENUM), Boolean (FLAG), Long (INTEGER) or Double
   */
  public Object get(String name) {
    Parameter p = Parameter.find(Parameter.FMAT, name);
    return p.decode(get(FmatParam.of(p.key())));
  }

  /** The estimation method (default EFNS). */
  public FundamentalEstimator setMethod(FmatMethod m) {
    return set(FmatParam.METHOD, Objects.requireNonNull(m, "method").value());
  }

  public FmatMethod getMethod() {
    return FmatMethod.of((int) get(FmatParam.METHOD));
  }

  /** The initial value of the iterative methods (default TAUBIN). */
  public FundamentalEstimator setInit(FmatInit init) {
    return set(FmatParam.INIT, Objects.requireNonNull(init, "init").value());
  }

  public FmatInit getInit() {
    return FmatInit.of((int) get(FmatParam.INIT));
  }

  /** The unconstrained-ML solver of ML_SVD, ML_OPTIMAL and the Gold-Standard fallback. */
  public FundamentalEstimator setMlSolver(FmatSolver s) {
    return set(FmatParam.ML_SOLVER, Objects.requireNonNull(s, "solver").value());
  }

  public FmatSolver getMlSolver() {
    return FmatSolver.of((int) get(FmatParam.ML_SOLVER));
  }

  /** The scale f0 in px; 0 (the default) chooses it from the points. */
  public FundamentalEstimator setF0(double f0) {
    return set(FmatParam.F0, f0);
  }

  public double getF0() {
    return get(FmatParam.F0);
  }

  /** The iteration limit of every loop (default 100). */
  public FundamentalEstimator setMaxIterations(int n) {
    return set(FmatParam.MAX_ITER, n);
  }

  public int getMaxIterations() {
    return (int) get(FmatParam.MAX_ITER);
  }

  /** Convergence threshold on the update of the unit-norm F (default 1e-10). */
  public FundamentalEstimator setTolerance(double tol) {
    return set(FmatParam.TOL, tol);
  }

  public double getTolerance() {
    return get(FmatParam.TOL);
  }

  /** The internal coordinate origin: each image's centroid (default). */
  public FundamentalEstimator setCentering(FmatCentering c) {
    return set(FmatParam.CENTERING, Objects.requireNonNull(c, "centering").value());
  }

  public FmatCentering getCentering() {
    return FmatCentering.of((int) get(FmatParam.CENTERING));
  }

  /** Centres both images at (x, y) px: sets centering GIVEN. */
  public FundamentalEstimator setCenter(double x, double y) {
    set(FmatParam.CENTER_X, x);
    set(FmatParam.CENTER_Y, y);
    return setCentering(FmatCentering.GIVEN);
  }

  /** Whether a homography explaining the data is reported as a warning (default true). */
  public FundamentalEstimator setHomographyCheck(boolean on) {
    return set(FmatParam.HOMOGRAPHY_CHECK, on ? 1 : 0);
  }

  public boolean getHomographyCheck() {
    return get(FmatParam.HOMOGRAPHY_CHECK) != 0;
  }

  /** Robust estimation against outliers (default NONE; LO_RANSAC is the recommended one). */
  public FundamentalEstimator setRobust(FmatRobust r) {
    return set(FmatParam.ROBUST, Objects.requireNonNull(r, "robust").value());
  }

  public FmatRobust getRobust() {
    return FmatRobust.of((int) get(FmatParam.ROBUST));
  }

  /** The inlier threshold on the Sampson distance, px (default 3). */
  public FundamentalEstimator setRobustThreshold(double px) {
    return set(FmatParam.ROBUST_THRESHOLD, px);
  }

  /** The seed of the handle's random generator (same seed and data, same result). */
  public FundamentalEstimator setSeed(long seed) {
    return set(FmatParam.SEED, seed);
  }

  /**
   * Estimates F from n correspondences given as rows (x, y).
   *
   * @param x1 the points of image 1, {@code double[n][2]} px
   * @param x2 the corresponding points of image 2
   * @throws NullPointerException if an array or a row is null
   * @throws IllegalArgumentException if a row is not (x, y) or the counts differ
   * @throws EpipolarException if the library fails: E_TOO_FEW_POINTS (n &lt; 8), E_NONFINITE
   *     (NaN or infinity), E_DEGENERATE, ...
   */
  public FundamentalResult estimate(double[][] x1, double[][] x2) {
    return estimate(Points.flatten(x1, "x1"), Points.flatten(x2, "x2"));
  }

  /**
   * Estimates F from n correspondences given as 2n interleaved doubles each.
   *
   * @see #estimate(double[][], double[][])
   */
  public FundamentalResult estimate(double[] x1, double[] x2) {
    Points.checkPairs(x1, x2);
    FmatHandle h = handle();
    double[] F = new double[9];
    int status = h.estimate(x1, x2, F);
    String warning = status > 0 ? h.lastMessage() : null;
    EnumMap<FmatInfo, Double> info = new EnumMap<>(FmatInfo.class);
    double[] v = new double[1];
    for (FmatInfo key : FmatInfo.values()) {
      try {
        h.getInfo(key, v);
        info.put(key, v[0]);
      } catch (EpipolarException e) {
        if (e.getStatus() != StatusCode.E_NO_RESULT.value()) {
          throw e;
        } // a value this result does not have (e.g. ROBUST_SCORE without robust estimation)
      }
    }
    double[] cov = new double[81];
    h.covariance(cov);
    boolean[] inliers = new boolean[x1.length / 2];
    h.inliers(inliers);
    return new FundamentalResult(F, status, warning, info, cov, inliers);
  }

  /** Frees the C handle; later calls do nothing. */
  @Override
  public void close() {
    handle.close();
  }

  /** @return the generated handle, for the C API's functions not wrapped here. */
  public FmatHandle getHandle() {
    return handle();
  }
}
