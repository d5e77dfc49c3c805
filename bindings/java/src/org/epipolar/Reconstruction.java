// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.EnumMap;
import java.util.Objects;

/**
 * Two-view reconstruction (libepipolar's {@code epi_recon}): from n &ge; 8 correspondences to the
 * focal lengths, the relative pose and the 3-D points.
 *
 * <p>The pipeline: F (default Gold Standard), focal lengths, motion, optimal triangulation, 3-D
 * points, cheirality, scale. Cameras are ideal pinholes with known principal points (required:
 * {@link #setPrincipalPoints} or {@link #setImageSize}). The pose maps camera-1 to camera-2
 * coordinates, {@code X2 = R X1 + t}, camera frame x right, y down, z forward; |t| = 1 unless a
 * scale is set.
 *
 * <pre>{@code
 * try (Reconstruction rec = new Reconstruction().setImageSize(1024, 768)) {
 *   ReconstructionResult r = rec.run(x1, x2);
 *   double f1 = r.getF1(), sd1 = r.getF1Sd();
 *   double[][] R = r.getR(), X = r.getPoints();
 * }
 * }</pre>
 *
 * Failures, including each degenerate configuration of the chapter's section 4.6 (E_SYMMETRIC,
 * E_PLANAR_SCENE, ...), throw {@link EpipolarException} with the library's advice. Not
 * thread-safe; close it (try-with-resources), or a cleaner frees it once unreachable.
 */
public final class Reconstruction implements AutoCloseable {
  private final ReconHandle handle = new ReconHandle();

  /** A handle with the library's defaults (AUTO focal lengths, Gold Standard F, |t| = 1). */
  public Reconstruction() {}

  private ReconHandle handle() {
    if (handle.isClosed()) {
      throw new IllegalStateException("this Reconstruction is closed");
    }
    return handle;
  }

  /** Sets any parameter; out of range throws E_INVALID_ARG and keeps the old value. */
  public Reconstruction set(ReconParam p, double value) {
    handle().setParam(Objects.requireNonNull(p, "p"), value);
    return this;
  }

  public double get(ReconParam p) {
    double[] v = new double[1];
    handle().getParam(Objects.requireNonNull(p, "p"), v);
    return v[0];
  }

  /** @return the inclusive bounds {lo, hi} of parameter {@code p}. */
  public static double[] bounds(ReconParam p) {
    double[] lo = new double[1];
    double[] hi = new double[1];
    ReconHandle.paramBounds(Objects.requireNonNull(p, "p"), lo, hi);
    return new double[] {lo[0], hi[0]};
  }

  /** @return the parameters of the reconstruction as the library reports them, in header order. */
  public static java.util.List<Parameter> parameters() {
    return Parameter.RECON;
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
  public Reconstruction set(String name, Object value) {
    Parameter p = Parameter.find(Parameter.RECON, name);
    return set(ReconParam.of(p.key()), p.encode(value));
  }

  /**
   * @param name the parameter's name
   * @return its value: a choice name (ENUM), Boolean (FLAG), Long (INTEGER) or Double
   */
  public Object get(String name) {
    Parameter p = Parameter.find(Parameter.RECON, name);
    return p.decode(get(ReconParam.of(p.key())));
  }

  /** The principal points (px) of image 1 and image 2, each {x, y}. */
  public Reconstruction setPrincipalPoints(double[] pp1, double[] pp2) {
    handle().setPrincipalPoints(point(pp1, "pp1"), point(pp2, "pp2"));
    return this;
  }

  /** The same principal point (x, y) px for both images. */
  public Reconstruction setPrincipalPoint(double x, double y) {
    return setPrincipalPoints(new double[] {x, y}, new double[] {x, y});
  }

  /** Both principal points at the centre ((w - 1) / 2, (h - 1) / 2) of a w x h px image. */
  public Reconstruction setImageSize(double width, double height) {
    handle().setImageSize(width, height);
    return this;
  }

  /** @return {pp1, pp2}; throws E_NO_PRINCIPAL_POINT if they were never set. */
  public double[][] getPrincipalPoints() {
    double[] pp1 = new double[2];
    double[] pp2 = new double[2];
    handle().getPrincipalPoints(pp1, pp2);
    return new double[][] {pp1, pp2};
  }

  /**
   * The camera matrices of image 1 and image 2, each double[3][3] {{fx, s, cx}, {0, fy, cy}, {0,
   * 0, 1}} px (OpenCV's cameraMatrix): the calibrated case with real cameras (non-square pixels,
   * skew). While set they override the focal method, the focal lengths and the principal points
   * (the pose is refined on the reprojection error in these images' pixels). Pass nulls to unset
   * them. A matrix the library refuses throws E_INVALID_CAMERA and keeps the old cameras.
   *
   * @since 1.1
   */
  public Reconstruction setCameras(double[][] k1, double[][] k2) {
    if (k1 == null && k2 == null) {
      handle().setCameras(null, null);
      return this;
    }
    handle().setCameras(matrix3(k1, "k1"), matrix3(k2, "k2"));
    return this;
  }

  /** How the focal lengths are found (default AUTO). */
  public Reconstruction setFocalMethod(FocalMethod m) {
    return set(ReconParam.FOCAL_METHOD, Objects.requireNonNull(m, "method").value());
  }

  public FocalMethod getFocalMethod() {
    return FocalMethod.of((int) get(ReconParam.FOCAL_METHOD));
  }

  /** Known focal lengths f1, f2 (px): the calibrated case; sets the focal method KNOWN. */
  public Reconstruction setFocalLengths(double f1, double f2) {
    set(ReconParam.F1, f1);
    set(ReconParam.F2, f2);
    return setFocalMethod(FocalMethod.KNOWN);
  }

  /**
   * The robust search that runs before the pipeline (default NONE: every correspondence is used).
   * With cameras ({@link #setCameras}) or known focal lengths it is the 5-point E search; with the
   * focal lengths unknown the 7-point F search or the shared-focal search ({@link
   * #setRobustFocal}). The pipeline then runs on the search's inliers ({@link
   * ReconstructionResult#getInliers}).
   *
   * @since 1.1
   */
  public Reconstruction setRobust(ReconRobust r) {
    return set(ReconParam.ROBUST, Objects.requireNonNull(r, "robust").value());
  }

  /** @since 1.1 */
  public ReconRobust getRobust() {
    return ReconRobust.of((int) get(ReconParam.ROBUST));
  }

  /**
   * The inlier threshold of the robust search on the Sampson distance, px; 0 (the default) is
   * the search's own (automatic for the E search and the shared-focal search). The threshold
   * used is {@link ReconstructionResult#getRobustThreshold}.
   *
   * @since 1.1
   */
  public Reconstruction setRobustThreshold(double px) {
    return set(ReconParam.ROBUST_THRESHOLD, px);
  }

  /** @since 1.1 */
  public double getRobustThreshold() {
    return get(ReconParam.ROBUST_THRESHOLD);
  }

  /** The probability of drawing one outlier-free sample (default 0.999). @since 1.1 */
  public Reconstruction setRobustConfidence(double p) {
    return set(ReconParam.ROBUST_CONFIDENCE, p);
  }

  /** The number of samples the robust search draws at most (default 10000). @since 1.1 */
  public Reconstruction setRobustMaxTrials(int n) {
    return set(ReconParam.ROBUST_MAX_TRIALS, n);
  }

  /** The seed of the robust searches (default 0; the same seed gives the same result). @since 1.1 */
  public Reconstruction setSeed(long seed) {
    return set(ReconParam.SEED, seed);
  }

  /**
   * With a robust search and the focal lengths unknown, the model searched (default AUTO: the
   * shared-focal search when the focal method assumes f1 = f2, EQUALISED or FIXED, else the
   * 7-point F search).
   *
   * @since 1.1
   */
  public Reconstruction setRobustFocal(ReconRobustFocal m) {
    return set(ReconParam.ROBUST_FOCAL, Objects.requireNonNull(m, "robustFocal").value());
  }

  /** @since 1.1 */
  public ReconRobustFocal getRobustFocal() {
    return ReconRobustFocal.of((int) get(ReconParam.ROBUST_FOCAL));
  }

  /** The model-selection criterion of the AUTO focal method (default MDL). @since 1.1 */
  public Reconstruction setFocalCriterion(FocalCriterion c) {
    return set(ReconParam.FOCAL_CRITERION, Objects.requireNonNull(c, "criterion").value());
  }

  /** @since 1.1 */
  public FocalCriterion getFocalCriterion() {
    return FocalCriterion.of((int) get(ReconParam.FOCAL_CRITERION));
  }

  /**
   * Whether the focal length(s) and the pose are refined jointly by the reprojection error (the
   * f1 = f2 model, one known focal length, priors; default true) or come from the closed form.
   *
   * @since 1.1
   */
  public Reconstruction setFocalMl(boolean on) {
    return set(ReconParam.FOCAL_ML, on ? 1 : 0);
  }

  /** @since 1.1 */
  public boolean isFocalMl() {
    return get(ReconParam.FOCAL_ML) != 0;
  }

  /**
   * f1 = f2 chosen while a free focal length differs from it by more than {@code z} combined
   * standard deviations raises W_FOCAL_AMBIGUOUS and widens the sd by the part of the disagreement
   * the noise does not explain (default 2).
   *
   * @since 1.1
   */
  public Reconstruction setFocalAmbiguityZ(double z) {
    return set(ReconParam.FOCAL_AMBIGUITY_Z, z);
  }

  /**
   * A Gaussian prior on f1 (e.g. from EXIF): mean {@code f} and standard deviation {@code sd},
   * px; the focal lengths are then the MAP estimate. {@code sd} 0 with {@code f} &gt; 0: f1 is
   * known exactly (the one-known-focal model); {@code f} 0: no prior. A value the library refuses
   * (negative, not finite) throws E_INVALID_ARG and keeps the old prior.
   *
   * @since 1.1
   */
  public Reconstruction setFocalPrior1(double f, double sd) {
    return setTogether(new ReconParam[] {ReconParam.FOCAL_PRIOR_F1, ReconParam.FOCAL_PRIOR_SD1}, f, sd);
  }

  /** The prior on f2, as {@link #setFocalPrior1}. @since 1.1 */
  public Reconstruction setFocalPrior2(double f, double sd) {
    return setTogether(new ReconParam[] {ReconParam.FOCAL_PRIOR_F2, ReconParam.FOCAL_PRIOR_SD2}, f, sd);
  }

  /** Priors on both focal lengths, as {@link #setFocalPrior1}; all four values or none are set. @since 1.1 */
  public Reconstruction setFocalPriors(double f1, double sd1, double f2, double sd2) {
    return setTogether(new ReconParam[] {ReconParam.FOCAL_PRIOR_F1, ReconParam.FOCAL_PRIOR_SD1,
        ReconParam.FOCAL_PRIOR_F2, ReconParam.FOCAL_PRIOR_SD2}, f1, sd1, f2, sd2);
  }

  /** No prior on either focal length (the default). @since 1.1 */
  public Reconstruction clearFocalPriors() {
    return setFocalPriors(0, 0, 0, 0);
  }

  /** @return {mean, sd} px of the prior on f1 ({0, 0}: none). @since 1.1 */
  public double[] getFocalPrior1() {
    return new double[] {get(ReconParam.FOCAL_PRIOR_F1), get(ReconParam.FOCAL_PRIOR_SD1)};
  }

  /** @return {mean, sd} px of the prior on f2 ({0, 0}: none). @since 1.1 */
  public double[] getFocalPrior2() {
    return new double[] {get(ReconParam.FOCAL_PRIOR_F2), get(ReconParam.FOCAL_PRIOR_SD2)};
  }

  /** Sets the parameters in order; if the library refuses one, restores those already set and rethrows. */
  private Reconstruction setTogether(ReconParam[] keys, double... values) {
    double[] old = new double[keys.length];
    for (int i = 0; i < keys.length; i++) {
      old[i] = get(keys[i]);
    }
    for (int i = 0; i < keys.length; i++) {
      try {
        set(keys[i], values[i]);
      } catch (RuntimeException e) {
        for (int j = 0; j < i; j++) {
          set(keys[j], old[j]);
        }
        throw e;
      }
    }
    return this;
  }

  /** The method of the F step (default GOLD_STANDARD). */
  public Reconstruction setFmatMethod(FmatMethod m) {
    return set(ReconParam.FMAT_METHOD, Objects.requireNonNull(m, "method").value());
  }

  public FmatMethod getFmatMethod() {
    return FmatMethod.of((int) get(ReconParam.FMAT_METHOD));
  }

  public Reconstruction setMaxIterations(int n) {
    return set(ReconParam.MAX_ITER, n);
  }

  public Reconstruction setTolerance(double tol) {
    return set(ReconParam.TOL, tol);
  }

  /** Output scale: |t| = 1 (the default). */
  public Reconstruction setUnitScale() {
    return set(ReconParam.SCALE, ReconScale.UNIT.value());
  }

  /** Output scale: |t| = {@code baseline}. */
  public Reconstruction setBaseline(double baseline) {
    set(ReconParam.BASELINE, baseline);
    return set(ReconParam.SCALE, ReconScale.BASELINE.value());
  }

  /** Output scale: |X_i - X_j| = {@code distance} for the points i and j (0-based). */
  public Reconstruction setDistance(int i, int j, double distance) {
    set(ReconParam.POINT_I, i);
    set(ReconParam.POINT_J, j);
    set(ReconParam.DISTANCE, distance);
    return set(ReconParam.SCALE, ReconScale.DISTANCE.value());
  }

  /**
   * Outputs the points in a world frame: X_world = Rc X1 + tc (Rc a rotation, double[3][3]).
   * Pass nulls to return to camera-1 coordinates.
   */
  public Reconstruction setWorldFrame(double[][] rc, double[] tc) {
    if (rc == null && tc == null) {
      handle().setWorldFrame(null, null);
      return this;
    }
    Objects.requireNonNull(rc, "rc");
    Objects.requireNonNull(tc, "tc");
    if (tc.length != 3) {
      throw new IllegalArgumentException("tc must hold 3 values");
    }
    handle().setWorldFrame(matrix3(rc, "rc"), tc);
    return this;
  }

  /**
   * Runs the pipeline on n correspondences given as rows (x, y) px.
   *
   * @throws NullPointerException if an array or a row is null
   * @throws IllegalArgumentException if a row is not (x, y) or the counts differ
   * @throws EpipolarException if the library fails (the handle then holds no result)
   */
  public ReconstructionResult run(double[][] x1, double[][] x2) {
    return run(Points.flatten(x1, "x1"), Points.flatten(x2, "x2"));
  }

  /** Runs the pipeline on 2n interleaved doubles per image. @see #run(double[][], double[][]) */
  public ReconstructionResult run(double[] x1, double[] x2) {
    Points.checkPairs(x1, x2);
    ReconHandle h = handle();
    int n = x1.length / 2;
    int status = h.run(x1, x2);
    String warning = status > 0 ? h.lastMessage() : null;
    EnumMap<ReconInfo, Double> info = new EnumMap<>(ReconInfo.class);
    double[] v = new double[1];
    for (ReconInfo key : ReconInfo.values()) {
      try {
        h.getInfo(key, v);
        info.put(key, v[0]);
      } catch (EpipolarException e) {
        if (e.getStatus() != StatusCode.E_NO_RESULT.value()) {
          throw e;
        }
      }
    }
    double[] F = new double[9];
    double[] R = new double[9];
    double[] t = new double[3];
    double[] X = new double[3 * n];
    double[] c1 = new double[2 * n];
    double[] c2 = new double[2 * n];
    double[] err = new double[n];
    boolean[] front = new boolean[n];
    h.fundamental(F);
    h.pose(R, t);
    h.points(X);
    h.correctedPoints(c1, c2);
    h.errors(err);
    h.inFront(front);
    boolean[] inliers = new boolean[n];
    h.inliers(inliers);
    return new ReconstructionResult(status, warning, info, F, R, t, X, c1, c2, err, front, inliers);
  }

  @Override
  public void close() {
    handle.close();
  }

  /** @return the generated handle, for the C API's functions not wrapped here. */
  public ReconHandle getHandle() {
    return handle();
  }

  /** A double[3][3] as its 9 row-major entries. */
  private static double[] matrix3(double[][] m, String name) {
    Objects.requireNonNull(m, name);
    if (m.length != 3) {
      throw new IllegalArgumentException(name + " must be 3 x 3, got " + m.length + " rows");
    }
    double[] r = new double[9];
    for (int i = 0; i < 3; i++) {
      if (m[i] == null || m[i].length != 3) {
        throw new IllegalArgumentException(name + "[" + i + "] must hold 3 values");
      }
      System.arraycopy(m[i], 0, r, 3 * i, 3);
    }
    return r;
  }

  private static double[] point(double[] p, String name) {
    Objects.requireNonNull(p, name + " must not be null");
    if (p.length != 2) {
      throw new IllegalArgumentException(name + " must be {x, y}, got " + p.length + " values");
    }
    return p;
  }
}
