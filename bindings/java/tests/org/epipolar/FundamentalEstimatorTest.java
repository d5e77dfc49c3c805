// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.EnumSource;

/** The Java binding against the C API on the two-planes scene (tests/support/synth.c). */
class FundamentalEstimatorTest {
  private static Reference ref;
  private static double[] x1;
  private static double[] x2;

  @BeforeAll
  static void computeReference() throws Exception {
    ref = Reference.run("planes");
    assertNotNull(ref, "the two-planes scene needs no data");
    x1 = ref.get("x1");
    x2 = ref.get("x2");
  }

  @ParameterizedTest
  @EnumSource(FmatMethod.class)
  void sameAsTheCApi(FmatMethod m) {
    try (FundamentalEstimator est = new FundamentalEstimator().setMethod(m)) {
      FundamentalResult flat = est.estimate(x1, x2);
      Reference.assertSameAsC(ref, "fmat." + m.value(), flat);
      // rows in, same numbers out
      FundamentalResult rows = est.estimate(Reference.rows(x1), Reference.rows(x2));
      assertArrayEquals(flat.getFRowMajor(), rows.getFRowMajor(), 0.0);
      assertEquals(flat.getResidual(), rows.getResidual(), 0.0);
    }
  }

  @ParameterizedTest
  @EnumSource(FmatMethod.class)
  void noiseFreePointsGiveTheTrueF(FmatMethod m) {
    try (FundamentalEstimator est = new FundamentalEstimator().setMethod(m)) {
      FundamentalResult r = est.estimate(ref.get("exact.x1"), ref.get("exact.x2"));
      Reference.assertAbs(ref.get("F_true"), r.getFRowMajor(), 1e-9, m + ": F vs true F");
      Reference.assertSameAsC(ref, "fmat.exact." + m.value(), r);
      assertTrue(r.isConverged());
    }
  }

  @Test
  void resultIsAUnitNormRankTwoMatrix() {
    try (FundamentalEstimator est = new FundamentalEstimator()) {
      FundamentalResult r = est.estimate(x1, x2);
      double[][] F = r.getF();
      assertEquals(3, F.length);
      double norm = 0;
      for (double[] row : F) {
        assertEquals(3, row.length);
        for (double v : row) {
          norm += v * v;
        }
      }
      assertEquals(1.0, norm, 1e-12);
      double det =
          F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1])
              - F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0])
              + F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
      assertEquals(0.0, det, 1e-12);
      assertEquals(x1.length / 2, r.getN());
      assertEquals(FmatMethod.EFNS, r.getMethodUsed());
      assertEquals(StatusCode.OK, r.getStatusCode());
      assertEquals(9, r.getCovariance().length);
    }
  }

  @Test
  void warningIsReadableFromTheResult() {
    try (FundamentalEstimator est =
        new FundamentalEstimator().setMethod(FmatMethod.EFNS).setMaxIterations(1)) {
      FundamentalResult r = est.estimate(x1, x2);
      assertTrue(r.hasWarning());
      assertEquals(StatusCode.W_NOT_CONVERGED, r.getStatusCode());
      assertFalse(r.isConverged());
      assertFalse(r.getWarning().isEmpty());
      Reference.assertSameAsC(ref, "fmat.warn", r);
    }
  }

  @Test
  void robustEstimationFindsTheOutliersLikeC() {
    double[] y2 = ref.get("robust.x2");
    try (FundamentalEstimator est =
        new FundamentalEstimator().setRobust(FmatRobust.LO_RANSAC).setSeed(1)) {
      FundamentalResult r = est.estimate(x1, y2);
      Reference.assertSameAsC(ref, "fmat.robust", r);
      boolean[] in = r.getInliers();
      double[] c = ref.get("fmat.robust.inliers");
      int count = 0;
      for (int i = 0; i < in.length; i++) {
        assertEquals(c[i] != 0, in[i], "inlier " + i);
        if (i % 9 == 0) {
          assertFalse(in[i], "moved correspondence " + i + " is an outlier");
        }
        count += in[i] ? 1 : 0;
      }
      assertEquals(count, r.getInlierCount());
    }
  }

  @Test
  void sampsonErrorsSumToTheResidual() {
    try (FundamentalEstimator est = new FundamentalEstimator()) {
      FundamentalResult r = est.estimate(x1, x2);
      double[] err = new double[x1.length / 2];
      assertEquals(0, Epipolar.sampsonErrors(r.getFRowMajor(), x1, x2, err));
      double sum = 0;
      for (double e : err) {
        assertTrue(e >= 0);
        sum += e;
      }
      assertEquals(r.getResidual(), sum, 1e-9 * r.getResidual());
    }
  }

  @Test
  void rawHandleGivesTheSameF() {
    try (FmatHandle h = new FmatHandle();
        FundamentalEstimator est = new FundamentalEstimator()) {
      double[] F = new double[9];
      assertEquals(0, h.estimate(x1, x2, F));
      assertArrayEquals(est.estimate(x1, x2).getFRowMajor(), F, 0.0);
      double[] v = new double[1];
      h.getInfo(FmatInfo.N, v);
      assertEquals(x1.length / 2, v[0]);
    }
  }

  @Test
  void settersRoundTrip() {
    try (FundamentalEstimator est = new FundamentalEstimator()) {
      assertEquals(FmatMethod.EFNS, est.getMethod());
      assertEquals(FmatInit.TAUBIN, est.getInit());
      est.setMethod(FmatMethod.LM7)
          .setInit(FmatInit.ML_OPTIMAL)
          .setMlSolver(FmatSolver.HEIV)
          .setF0(600)
          .setMaxIterations(50)
          .setTolerance(1e-8)
          .setCenter(300, 200)
          .setHomographyCheck(false);
      assertEquals(FmatMethod.LM7, est.getMethod());
      assertEquals(FmatInit.ML_OPTIMAL, est.getInit());
      assertEquals(FmatSolver.HEIV, est.getMlSolver());
      assertEquals(600, est.getF0(), 0);
      assertEquals(50, est.getMaxIterations());
      assertEquals(1e-8, est.getTolerance(), 0);
      assertEquals(FmatCentering.GIVEN, est.getCentering());
      assertEquals(300, est.get(FmatParam.CENTER_X), 0);
      assertEquals(200, est.get(FmatParam.CENTER_Y), 0);
      assertFalse(est.getHomographyCheck());
      double[] b = FundamentalEstimator.bounds(FmatParam.METHOD);
      assertEquals(FmatMethod.LS.value(), b[0], 0);
      assertEquals(FmatMethod.GOLD_STANDARD.value(), b[1], 0);
    }
  }

  @Test
  void versionAndMessagesComeFromTheLibrary() {
    assertEquals(
        Epipolar.VERSION_MAJOR + "." + Epipolar.VERSION_MINOR + "." + Epipolar.VERSION_PATCH,
        Epipolar.versionString());
    assertEquals(Epipolar.VERSION_NUMBER, Epipolar.versionNumber());
    for (StatusCode c : StatusCode.values()) {
      String m = Epipolar.statusMessage(c.value());
      assertNotNull(m);
      assertFalse(m.isEmpty(), c + " has no message");
    }
  }
}
