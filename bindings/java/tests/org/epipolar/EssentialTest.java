// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Random;
import org.junit.jupiter.api.Test;

/**
 * The essential-matrix estimator (epi_emat) and the 5-point solver from Java, through the
 * SWIG classes EmatHandle and Epipolar: exact pose, mismatches rejected, the covariance and
 * the KCR bound, bad cameras and too few points as exceptions with outputs untouched.
 */
class EssentialTest {
  private static final double[] K1 = {820, 2.5, 310, 0, 790, 245, 0, 0, 1};
  private static final double[] K2 = {700, -1.5, 330, 0, 735, 228, 0, 0, 1};

  /** Rotation of 0.2 rad about (0.3, 1, -0.2), t = (-0.9, 0.1, 0.3) normalised. */
  private static final double[] R;
  private static final double[] T;

  static {
    double[] a = {0.3, 1.0, -0.2};
    double na = Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double th = 0.2;
    double c = Math.cos(th);
    double s = Math.sin(th);
    double v = 1 - c;
    double x = a[0] / na;
    double y = a[1] / na;
    double z = a[2] / na;
    R = new double[] {
      c + x * x * v, x * y * v - z * s, x * z * v + y * s,
      y * x * v + z * s, c + y * y * v, y * z * v - x * s,
      z * x * v - y * s, z * y * v + x * s, c + z * z * v
    };
    double nt = Math.sqrt(0.81 + 0.01 + 0.09);
    T = new double[] {-0.9 / nt, 0.1 / nt, 0.3 / nt};
  }

  /** n correspondences in pixels: [x1, x2, trueX1, trueX2]; mismatches in x2. */
  private static double[][] scene(int n, double outliers, double sigma, long seed) {
    Random r = new Random(seed);
    double[] x1 = new double[2 * n];
    double[] x2 = new double[2 * n];
    double[] t1 = new double[2 * n];
    double[] t2 = new double[2 * n];
    for (int i = 0; i < n; i++) {
      double[] p = {r.nextDouble() * 4 - 2, r.nextDouble() * 3 - 1.5, 4 + 5 * r.nextDouble()};
      double[] q = new double[3];
      for (int k = 0; k < 3; k++) {
        q[k] = R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2] + T[k];
      }
      t1[2 * i] = K1[0] * p[0] / p[2] + K1[1] * p[1] / p[2] + K1[2];
      t1[2 * i + 1] = K1[4] * p[1] / p[2] + K1[5];
      t2[2 * i] = K2[0] * q[0] / q[2] + K2[1] * q[1] / q[2] + K2[2];
      t2[2 * i + 1] = K2[4] * q[1] / q[2] + K2[5];
      x1[2 * i] = t1[2 * i] + sigma * r.nextGaussian();
      x1[2 * i + 1] = t1[2 * i + 1] + sigma * r.nextGaussian();
      boolean bad = r.nextDouble() < outliers;
      x2[2 * i] = bad ? 640 * r.nextDouble() : t2[2 * i] + sigma * r.nextGaussian();
      x2[2 * i + 1] = bad ? 480 * r.nextDouble() : t2[2 * i + 1] + sigma * r.nextGaussian();
    }
    return new double[][] {x1, x2, t1, t2};
  }

  /** Frobenius norm of a - b (the angle from the trace has a floor of 2e-8 in doubles). */
  private static double rotationError(double[] a, double[] b) {
    double d = 0;
    for (int i = 0; i < 9; i++) {
      d += (a[i] - b[i]) * (a[i] - b[i]);
    }
    return Math.sqrt(d);
  }

  @Test
  void exactPoseWithMismatches() {
    double[][] s = scene(120, 0.4, 0.0, 1);
    try (EmatHandle h = new EmatHandle()) {
      double[] e = new double[9];
      double[] rr = new double[9];
      double[] tt = new double[3];
      assertEquals(0, h.estimate(s[0], s[1], K1, K2, e));
      assertEquals(0, h.pose(rr, tt));
      assertTrue(rotationError(rr, R) < 1e-8, "rotation error " + rotationError(rr, R));
      assertArrayEquals(T, tt, 1e-8);
      boolean[] mask = new boolean[120];
      assertEquals(0, h.inliers(mask));
      double[] v = new double[1];
      assertEquals(0, h.getInfo(EmatInfo.ROBUST_THRESHOLD, v));
      assertEquals(0.1, v[0]); // noise-free: the automatic threshold at its minimum, ROBUST_THRESHOLD_MIN
    }
  }

  @Test
  void covarianceNearTheBound() {
    double[][] s = scene(200, 0.0, 1.0, 2);
    try (EmatHandle h = new EmatHandle()) {
      h.setParam(EmatParam.ROBUST, EmatRobust.NONE.value());
      double[] e = new double[9];
      assertEquals(0, h.estimate(s[0], s[1], K1, K2, e));
      double[] cov = new double[36];
      double[] kcr = new double[36];
      assertEquals(0, h.covariance(cov));
      assertEquals(0, EmatHandle.kcrBound(s[2], s[3], K1, K2, R, T, 1.0, kcr));
      double tc = 0;
      double tk = 0;
      for (int i = 0; i < 6; i++) {
        tc += cov[7 * i];
        tk += kcr[7 * i];
      }
      assertTrue(tc > 0.7 * tk && tc < 1.4 * tk, tc + " vs " + tk);
    }
  }

  @Test
  void badInput() {
    double[][] s = scene(20, 0.0, 0.5, 3);
    double[] bad = K1.clone();
    bad[8] = 2;
    double[] e = {7, 7, 7, 7, 7, 7, 7, 7, 7};
    try (EmatHandle h = new EmatHandle()) {
      EpipolarException ex =
          assertThrows(EpipolarException.class, () -> h.estimate(s[0], s[1], bad, K2, e));
      assertEquals(StatusCode.E_INVALID_CAMERA, ex.getStatusCode());
      double[] few = new double[8];
      ex = assertThrows(EpipolarException.class, () -> h.estimate(few, few, K1, K2, e));
      assertEquals(StatusCode.E_TOO_FEW_POINTS, ex.getStatusCode());
      assertArrayEquals(new double[] {7, 7, 7, 7, 7, 7, 7, 7, 7}, e);
      assertThrows(EpipolarException.class, () -> h.setParam(EmatParam.ROBUST, 3));
    }
  }

  @Test
  void fivePointSolver() {
    double[][] s = scene(5, 0.0, 0.0, 4);
    double[] y1 = new double[10];
    double[] y2 = new double[10];
    for (int i = 0; i < 5; i++) {
      y1[2 * i + 1] = (s[0][2 * i + 1] - K1[5]) / K1[4];
      y1[2 * i] = (s[0][2 * i] - K1[2] - K1[1] * y1[2 * i + 1]) / K1[0];
      y2[2 * i + 1] = (s[1][2 * i + 1] - K2[5]) / K2[4];
      y2[2 * i] = (s[1][2 * i] - K2[2] - K2[1] * y2[2 * i + 1]) / K2[0];
    }
    double[] es = new double[90];
    int[] count = new int[1];
    assertEquals(0, Epipolar.fivePoint(y1, y2, es, count));
    assertTrue(count[0] >= 1 && count[0] <= 10);
  }
}
