// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import java.util.Random;
import org.junit.jupiter.api.Test;

/** epi_hmat through the generated raw handle (HmatHandle): x2 ~ H x1. */
class HomographyTest {
  private static final double[] H_TRUE = {1.02, 0.03, 12, -0.02, 0.98, -7, 1e-5, 2e-5, 1};

  private static double[][] scene(int n, double noise, long seed) {
    Random r = new Random(seed);
    double[] x1 = new double[2 * n];
    double[] x2 = new double[2 * n];
    for (int i = 0; i < n; i++) {
      double x = 50 + 500 * r.nextDouble();
      double y = 50 + 500 * r.nextDouble();
      double w = H_TRUE[6] * x + H_TRUE[7] * y + H_TRUE[8];
      x1[2 * i] = x + noise * r.nextGaussian();
      x1[2 * i + 1] = y + noise * r.nextGaussian();
      x2[2 * i] = (H_TRUE[0] * x + H_TRUE[1] * y + H_TRUE[2]) / w + noise * r.nextGaussian();
      x2[2 * i + 1] = (H_TRUE[3] * x + H_TRUE[4] * y + H_TRUE[5]) / w + noise * r.nextGaussian();
    }
    return new double[][] {x1, x2};
  }

  private static double distanceToTruth(double[] H) {
    double n = 0;
    for (double v : H_TRUE) {
      n += v * v;
    }
    n = Math.sqrt(n);
    double d = 0;
    for (int k = 0; k < 9; k++) {
      d += (H[k] - H_TRUE[k] / n) * (H[k] - H_TRUE[k] / n);
    }
    return Math.sqrt(d);
  }

  @Test
  void noiseFreePointsGiveTheTrueH() {
    double[][] s = scene(30, 0, 1);
    for (HmatMethod m : HmatMethod.values()) {
      try (HmatHandle h = new HmatHandle()) {
        h.setParam(HmatParam.METHOD, m.value());
        double[] H = new double[9];
        assertEquals(0, h.estimate(s[0], s[1], H));
        assertTrue(distanceToTruth(H) < 1e-9, m + ": " + Arrays.toString(H));
      }
    }
  }

  @Test
  void robustEstimationMarksTheOutliers() {
    double[][] s = scene(100, 0.5, 2);
    for (int i = 0; i < 20; i++) {
      s[1][2 * i] += 80;
    }
    try (HmatHandle h = new HmatHandle()) {
      h.setParam(HmatParam.ROBUST, HmatRobust.LO_RANSAC.value());
      double[] H = new double[9];
      assertEquals(0, h.estimate(s[0], s[1], H));
      boolean[] mask = new boolean[100];
      h.inliers(mask);
      for (int i = 0; i < 100; i++) {
        assertEquals(i >= 20, mask[i], "point " + i);
      }
      double[] cov = new double[81];
      h.covariance(cov);
      assertTrue(cov[0] >= 0);
    }
  }

  @Test
  void badInputIsAnException() {
    double[][] s = scene(3, 0, 3);
    try (HmatHandle h = new HmatHandle()) {
      double[] H = new double[9];
      Arrays.fill(H, 42.0);
      EpipolarException e = assertThrows(EpipolarException.class, () -> h.estimate(s[0], s[1], H));
      assertEquals(StatusCode.E_TOO_FEW_POINTS, e.getStatusCode());
      assertTrue(Arrays.stream(H).allMatch(v -> v == 42.0));
    }
  }
}
