// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;

/** Camera matrices as input to the reconstruction (setCameras). */
class CamerasTest {
  private static final double[][] K1 = {{812, 6, 318}, {0, 786, 244}, {0, 0, 1}};
  private static final double[][] K2 = {{779, -11, 331}, {0, 801, 236}, {0, 0, 1}};
  // X2 = R X1 + t: a rotation of 0.2 rad about y, t sideways
  private static final double C = Math.cos(0.2);
  private static final double S = Math.sin(0.2);
  private static final double[][] R = {{C, 0, S}, {0, 1, 0}, {-S, 0, C}};
  private static final double[] T = {-0.98, 0.1, 0.17};

  private static double[] project(double[][] k, double[] x) {
    return new double[] {(k[0][0] * x[0] + k[0][1] * x[1]) / x[2] + k[0][2], k[1][1] * x[1] / x[2] + k[1][2]};
  }

  /** 60 points on a grid of a slanted surface 5..7 units ahead, seen by both cameras. */
  private static double[][][] scene() {
    double[][] x1 = new double[60][];
    double[][] x2 = new double[60][];
    double tn = Math.sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
    for (int i = 0; i < 60; i++) {
      double u = -1.2 + 0.3 * (i % 10);
      double v = -1.0 + 0.4 * (i / 10);
      double[] x = {u, v, 5 + 0.5 * u * u + 0.3 * v + 0.2 * Math.sin(3 * u * v)};
      double[] y = new double[3];
      for (int r = 0; r < 3; r++) {
        y[r] = R[r][0] * x[0] + R[r][1] * x[1] + R[r][2] * x[2] + T[r] / tn;
      }
      x1[i] = project(K1, x);
      x2[i] = project(K2, y);
    }
    return new double[][][] {x1, x2};
  }

  @Test
  void exactRecoveryWithSkewAndAspect() {
    double[][][] s = scene();
    try (Reconstruction rec = new Reconstruction().setFocalMethod(FocalMethod.FREE).setCameras(K1, K2)) {
      ReconstructionResult r = rec.run(s[0], s[1]);
      double[][] Re = r.getR();
      for (int i = 0; i < 3; i++) {
        assertArrayEquals(R[i], Re[i], 1e-9);
      }
      double tn = Math.sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
      double[] t = r.getT();
      for (int i = 0; i < 3; i++) {
        assertEquals(T[i] / tn, t[i], 1e-8);
      }
      assertEquals(FocalMethod.KNOWN, r.getFocalMethodUsed());
      assertEquals(812, r.getF1(), 0);
      assertTrue(r.getReprojectionError() < 1e-12);
    }
  }

  @Test
  void squareCamerasAreTheFocalLengthApi() {
    double[][][] s = scene();
    double[][] k = {{800, 0, 320}, {0, 800, 240}, {0, 0, 1}};
    try (Reconstruction a = new Reconstruction().setPrincipalPoint(320, 240).setFocalLengths(800, 800);
        Reconstruction b = new Reconstruction().setCameras(k, k)) {
      ReconstructionResult ra = a.run(s[0], s[1]);
      ReconstructionResult rb = b.run(s[0], s[1]);
      for (int i = 0; i < 3; i++) {
        assertArrayEquals(ra.getR()[i], rb.getR()[i], 0);
      }
      assertArrayEquals(ra.getT(), rb.getT(), 0);
      assertEquals(ra.getReprojectionError(), rb.getReprojectionError(), 0);
    }
  }

  @Test
  void badCamerasThrowAndKeepTheOldOnes() {
    double[][][] s = scene();
    try (Reconstruction rec = new Reconstruction().setCameras(K1, K2)) {
      double[][] bad = {{0, 0, 318}, {0, 786, 244}, {0, 0, 1}};
      EpipolarException e = assertThrows(EpipolarException.class, () -> rec.setCameras(bad, K2));
      assertEquals(StatusCode.E_INVALID_CAMERA.value(), e.getStatus());
      double[][] lastRow = {{812, 0, 318}, {0, 786, 244}, {0, 0, 2}};
      assertThrows(EpipolarException.class, () -> rec.setCameras(K1, lastRow));
      double[][] nan = {{812, 0, Double.NaN}, {0, 786, 244}, {0, 0, 1}};
      assertThrows(EpipolarException.class, () -> rec.setCameras(nan, K2));
      assertThrows(IllegalArgumentException.class, () -> rec.setCameras(new double[2][3], K2));
      assertThrows(IllegalArgumentException.class, () -> rec.setCameras(K1, new double[][] {{1, 2}, {3, 4}, {5, 6}}));
      assertThrows(NullPointerException.class, () -> rec.setCameras(K1, null));
      ReconstructionResult r = rec.run(s[0], s[1]); // the old cameras are kept
      assertArrayEquals(R[0], r.getR()[0], 1e-9);
      rec.setCameras(null, null);
      EpipolarException np = assertThrows(EpipolarException.class, () -> rec.run(s[0], s[1]));
      assertEquals(StatusCode.E_NO_PRINCIPAL_POINT.value(), np.getStatus());
    }
  }
}
