// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;

/** Reconstruction from Java against the C API, on the two-planes scene (f = 1200 px). */
class ReconstructionTest {
  private static Reference ref;
  private static double[] x1;
  private static double[] x2;

  @BeforeAll
  static void computeReference() throws Exception {
    ref = Reference.run("planes");
    x1 = ref.get("x1");
    x2 = ref.get("x2");
  }

  private static Reconstruction known() {
    return new Reconstruction().setPrincipalPoint(300, 300).setFocalLengths(1200, 1200);
  }

  @Test
  void knownFocalLengthsSameAsTheCApi() {
    try (Reconstruction rec = known()) {
      ReconstructionResult r = rec.run(Reference.rows(x1), Reference.rows(x2));
      Reference.assertReconSameAsC(ref, "recon.known", r);
      assertEquals(1200, r.getF1(), 0);
      assertEquals(1200, r.getF2(), 0);
      assertEquals(FocalMethod.KNOWN, r.getFocalMethodUsed());
      assertTrue(r.getWarnings().isEmpty());
    }
  }

  @Test
  void poseIsARotationAndAUnitTranslation() {
    try (Reconstruction rec = known()) {
      ReconstructionResult r = rec.run(x1, x2);
      double[][] R = r.getR();
      for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
          double dot = 0;
          for (int k = 0; k < 3; k++) {
            dot += R[i][k] * R[j][k];
          }
          assertEquals(i == j ? 1.0 : 0.0, dot, 1e-12);
        }
      }
      double[] t = r.getT();
      assertEquals(1.0, Math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), 1e-12);
      // the corrected points are the projections of the 3-D points (X2 = R X1 + t)
      double[][] X = r.getPoints();
      double[][] c1 = r.getCorrectedPoints1();
      double[][] c2 = r.getCorrectedPoints2();
      for (int i = 0; i < X.length; i++) {
        assertEquals(c1[i][0], 300 + 1200 * X[i][0] / X[i][2], 1e-6);
        assertEquals(c1[i][1], 300 + 1200 * X[i][1] / X[i][2], 1e-6);
        double[] Y = new double[3];
        for (int a = 0; a < 3; a++) {
          Y[a] = R[a][0] * X[i][0] + R[a][1] * X[i][1] + R[a][2] * X[i][2] + t[a];
        }
        assertEquals(c2[i][0], 300 + 1200 * Y[0] / Y[2], 1e-6);
        assertEquals(c2[i][1], 300 + 1200 * Y[1] / Y[2], 1e-6);
      }
      assertEquals(X.length, r.getNInFront());
      // the corrected points meet the epipolar constraint of the pose's F (raw C function)
      double[] F = new double[9];
      assertEquals(0, Epipolar.fundamentalFromPose(r.getRRowMajor(), t, new double[] {1200, 1200},
          new double[] {300, 300}, new double[] {300, 300}, F));
      for (int i = 0; i < c1.length; i++) {
        double[] p1 = {c1[i][0], c1[i][1], 1};
        double[] p2 = {c2[i][0], c2[i][1], 1};
        double e = 0;
        for (int a = 0; a < 3; a++) {
          for (int k = 0; k < 3; k++) {
            e += p2[a] * F[3 * a + k] * p1[k];
          }
        }
        assertEquals(0.0, e, 1e-9, "x2c^T F x1c of point " + i);
      }
    }
  }

  @Test
  void rawTriangulationMatchesThePipeline() {
    try (Reconstruction rec = known()) {
      ReconstructionResult r = rec.run(x1, x2);
      double[] F = new double[9];
      Epipolar.fundamentalFromPose(r.getRRowMajor(), r.getT(), new double[] {1200, 1200},
          new double[] {300, 300}, new double[] {300, 300}, F);
      int n = x1.length / 2;
      double[] c1 = new double[2 * n];
      double[] c2 = new double[2 * n];
      double[] err = new double[n];
      double[] total = new double[1];
      assertTrue(Epipolar.triangulateOptimal(F, x1, x2, c1, c2, err, total) >= 0);
      Reference.assertAbs(Reference.flat(r.getCorrectedPoints1()), c1, 1e-6, "corrected x1");
      Reference.assertAbs(Reference.flat(r.getCorrectedPoints2()), c2, 1e-6, "corrected x2");
      double sum = 0;
      for (double e : err) {
        sum += e;
      }
      assertEquals(total[0], sum, 1e-9 * sum);
      // optional outputs may be null; an output of the wrong length is refused
      double[] total2 = new double[1];
      assertTrue(Epipolar.triangulateOptimal(F, x1, x2, null, null, null, total2) >= 0);
      assertEquals(total[0], total2[0], 0.0);
      assertThrows(IllegalArgumentException.class,
          () -> Epipolar.triangulateOptimal(F, x1, x2, new double[2 * n - 2], null, null, null));
    }
  }

  @Test
  void baselineScalesTheOutput() {
    try (Reconstruction unit = known();
        Reconstruction scaled = known().setBaseline(2.5)) {
      ReconstructionResult a = unit.run(x1, x2);
      ReconstructionResult b = scaled.run(x1, x2);
      assertEquals(2.5, b.getScale(), 1e-12);
      double[] pa = a.getPointsFlat();
      double[] pb = b.getPointsFlat();
      for (int i = 0; i < pa.length; i++) {
        assertEquals(2.5 * pa[i], pb[i], 1e-9 * Math.abs(pb[i]) + 1e-12);
      }
    }
  }

  @Test
  void autoFocalLengthsSameAsTheCApi() {
    try (Reconstruction rec = new Reconstruction().setPrincipalPoint(300, 300)) {
      int status = (int) ref.scalar("recon.auto.status");
      if (status < 0) {
        EpipolarException e = assertThrows(EpipolarException.class, () -> rec.run(x1, x2));
        assertEquals(status, e.getStatus());
        assertEquals(ref.message("recon.auto.msg"), e.getMessage());
      } else {
        Reference.assertReconSameAsC(ref, "recon.auto", rec.run(x1, x2));
      }
    }
  }

  @Test
  void failureThrowsTheLibrarysAdvice() {
    // an exact homography (every point shifted by the same amount): F is not
    // determined, and the pipeline must say so rather than return a result
    double[] y2 = new double[x1.length];
    for (int i = 0; i < x1.length; i += 2) {
      y2[i] = x1[i] + 17.0;
      y2[i + 1] = x1[i + 1] - 5.0;
    }
    try (Reconstruction rec = new Reconstruction().setPrincipalPoint(300, 300)) {
      EpipolarException e = assertThrows(EpipolarException.class, () -> rec.run(x1, y2));
      assertTrue(e.getStatus() < 0);
      assertFalse(e.getMessage().isEmpty());
      // the handle holds no result now, and still works
      assertThrows(EpipolarException.class, () -> rec.getHandle().fundamental(new double[9]));
      rec.setFocalLengths(1200, 1200);
      assertEquals(x1.length / 2, rec.run(x1, x2).getN());
    }
  }

  @Test
  void principalPointsAndParameters() {
    try (Reconstruction rec = new Reconstruction()) {
      EpipolarException e = assertThrows(EpipolarException.class, () -> rec.run(x1, x2));
      assertEquals(StatusCode.E_NO_PRINCIPAL_POINT, e.getStatusCode());
      assertEquals(StatusCode.E_NO_PRINCIPAL_POINT,
          assertThrows(EpipolarException.class, rec::getPrincipalPoints).getStatusCode());
      rec.setImageSize(601, 401);
      assertArrayEquals(new double[] {300, 200}, rec.getPrincipalPoints()[0], 0);
      rec.setPrincipalPoints(new double[] {1, 2}, new double[] {3, 4});
      assertArrayEquals(new double[] {3, 4}, rec.getPrincipalPoints()[1], 0);
      rec.setFocalMethod(FocalMethod.FIXED).setFmatMethod(FmatMethod.EFNS).setMaxIterations(20);
      assertEquals(FocalMethod.FIXED, rec.getFocalMethod());
      assertEquals(FmatMethod.EFNS, rec.getFmatMethod());
      assertEquals(20, rec.get(ReconParam.MAX_ITER), 0);
      assertEquals(StatusCode.E_INVALID_ARG,
          assertThrows(EpipolarException.class, () -> rec.setBaseline(-1)).getStatusCode());
      assertThrows(IllegalArgumentException.class, () -> rec.setPrincipalPoints(new double[3], new double[2]));
      assertThrows(NullPointerException.class, () -> rec.setPrincipalPoints(null, new double[2]));
      double[] b = Reconstruction.bounds(ReconParam.FOCAL_METHOD);
      assertEquals(FocalMethod.AUTO.value(), b[0], 0);
      assertEquals(FocalMethod.KNOWN.value(), b[1], 0);
    }
  }

  @Test
  void worldFrame() {
    double c = Math.cos(0.3);
    double s = Math.sin(0.3);
    double[][] rc = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
    double[] tc = {1, 2, 3};
    try (Reconstruction a = known();
        Reconstruction b = known().setWorldFrame(rc, tc)) {
      double[][] p = a.run(x1, x2).getPoints();
      double[][] q = b.run(x1, x2).getPoints();
      for (int i = 0; i < p.length; i++) {
        for (int k = 0; k < 3; k++) {
          double w = rc[k][0] * p[i][0] + rc[k][1] * p[i][1] + rc[k][2] * p[i][2] + tc[k];
          assertEquals(w, q[i][k], 1e-9);
        }
      }
      b.setWorldFrame(null, null);
      assertArrayEquals(p[0], b.run(x1, x2).getPoints()[0], 1e-12);
      double[][] notRotation = {{2, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      assertThrows(EpipolarException.class, () -> b.setWorldFrame(notRotation, tc));
    }
  }

  @Test
  void badInput() {
    try (Reconstruction rec = known()) {
      assertThrows(NullPointerException.class, () -> rec.run((double[]) null, x2));
      double[][] rows = Reference.rows(x1);
      rows[2] = new double[] {1, 2, 3};
      assertThrows(IllegalArgumentException.class, () -> rec.run(rows, Reference.rows(x2)));
      double[] y = x1.clone();
      y[4] = Double.NaN;
      assertEquals(StatusCode.E_NONFINITE,
          assertThrows(EpipolarException.class, () -> rec.run(y, x2)).getStatusCode());
      assertEquals(StatusCode.E_TOO_FEW_POINTS,
          assertThrows(EpipolarException.class,
              () -> rec.run(Arrays.copyOf(x1, 14), Arrays.copyOf(x2, 14))).getStatusCode());
      // raw getters check their n against the run's
      rec.run(x1, x2);
      assertEquals(StatusCode.E_INVALID_ARG,
          assertThrows(EpipolarException.class, () -> rec.getHandle().points(new double[3 * 5]))
              .getStatusCode());
      assertThrows(IllegalArgumentException.class, () -> rec.getHandle().points(new double[4]));
    }
    Reconstruction r = new Reconstruction();
    r.close();
    r.close();
    assertThrows(IllegalStateException.class, () -> r.run(x1, x2));
    assertFalse(new ReconHandle().isClosed());
  }
}
