// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.BeforeEach;
import org.junit.jupiter.api.Test;

/**
 * Bad input from Java: a clear exception each time, never a JVM crash (the test JVM runs with
 * -Xcheck:jni, and ctest fails on its warnings), outputs untouched, handles closable twice.
 */
class BadInputTest {
  private static double[] x1;
  private static double[] x2;
  private FundamentalEstimator est;

  @BeforeAll
  static void points() throws Exception {
    Reference ref = Reference.run("planes");
    x1 = ref.get("x1");
    x2 = ref.get("x2");
  }

  @BeforeEach
  void open() {
    est = new FundamentalEstimator();
  }

  @AfterEach
  void close() {
    est.close();
  }

  private static EpipolarException assertStatus(StatusCode code, Runnable r) {
    EpipolarException e = assertThrows(EpipolarException.class, r::run);
    assertEquals(code, e.getStatusCode(), e.toString());
    assertEquals(code.value(), e.getStatus());
    assertFalse(e.getMessage().isEmpty());
    return e;
  }

  @Test
  void nullArrays() {
    NullPointerException e = assertThrows(NullPointerException.class, () -> est.estimate(null, x2));
    assertTrue(e.getMessage().contains("x1"), e.getMessage());
    e = assertThrows(NullPointerException.class, () -> est.estimate(x1, (double[]) null));
    assertTrue(e.getMessage().contains("x2"), e.getMessage());
    double[][] rows = Reference.rows(x1);
    rows[3] = null;
    e = assertThrows(NullPointerException.class, () -> est.estimate(rows, Reference.rows(x2)));
    assertTrue(e.getMessage().contains("x1[3]"), e.getMessage());
    assertThrows(NullPointerException.class, () -> est.estimate((double[][]) null, null));
  }

  @Test
  void raggedAndMismatchedArrays() {
    double[][] rows = Reference.rows(x1);
    rows[5] = new double[] {1, 2, 3};
    IllegalArgumentException e =
        assertThrows(IllegalArgumentException.class, () -> est.estimate(rows, Reference.rows(x2)));
    assertTrue(e.getMessage().contains("x1[5]"), e.getMessage());
    rows[5] = new double[] {1};
    assertThrows(IllegalArgumentException.class, () -> est.estimate(rows, Reference.rows(x2)));
    assertThrows(
        IllegalArgumentException.class, () -> est.estimate(x1, Arrays.copyOf(x2, x2.length - 2)));
    assertThrows(
        IllegalArgumentException.class,
        () -> est.estimate(Arrays.copyOf(x1, 17), Arrays.copyOf(x2, 17)));
  }

  @Test
  void nonFiniteValues() {
    for (double bad : new double[] {Double.NaN, Double.POSITIVE_INFINITY, Double.NEGATIVE_INFINITY}) {
      double[] y = x2.clone();
      y[11] = bad;
      EpipolarException e = assertStatus(StatusCode.E_NONFINITE, () -> est.estimate(x1, y));
      assertTrue(e.getMessage().length() > 10, e.getMessage());
    }
  }

  @Test
  void tooFewPoints() {
    for (int n : new int[] {0, 1, 7}) {
      double[] a = Arrays.copyOf(x1, 2 * n);
      double[] b = Arrays.copyOf(x2, 2 * n);
      assertStatus(StatusCode.E_TOO_FEW_POINTS, () -> est.estimate(a, b));
    }
    // eight is enough for the 8-point method
    est.setMethod(FmatMethod.LS);
    assertEquals(8, est.estimate(Arrays.copyOf(x1, 16), Arrays.copyOf(x2, 16)).getN());
  }

  @Test
  void degenerateData() {
    double[] same = new double[40];
    Arrays.fill(same, 100.0);
    EpipolarException e = assertThrows(EpipolarException.class, () -> est.estimate(same, same));
    assertTrue(e.getStatus() < 0);
    assertFalse(e.getMessage().isEmpty());
  }

  @Test
  void badParameterKeepsTheOldValue() {
    est.setF0(500);
    assertStatus(StatusCode.E_INVALID_ARG, () -> est.setF0(-1));
    assertStatus(StatusCode.E_INVALID_ARG, () -> est.setF0(Double.NaN));
    assertEquals(500, est.getF0(), 0);
    assertStatus(StatusCode.E_INVALID_ARG, () -> est.set(FmatParam.MAX_ITER, 2.5));
    assertThrows(NullPointerException.class, () -> est.setMethod(null));
    assertThrows(IllegalArgumentException.class, () -> FmatMethod.of(12345));
  }

  @Test
  void closingTwiceIsHarmlessAndUseAfterCloseThrows() {
    FundamentalEstimator e = new FundamentalEstimator();
    e.close();
    e.close();
    assertThrows(IllegalStateException.class, () -> e.estimate(x1, x2));
    assertThrows(IllegalStateException.class, () -> e.setF0(1));
    FmatHandle h = new FmatHandle();
    h.close();
    h.close();
    assertTrue(h.isClosed());
    double[] F = new double[9];
    Arrays.fill(F, 42.0);
    // a closed raw handle passes NULL: the library refuses it, nothing crashes
    assertStatus(StatusCode.E_INVALID_ARG, () -> h.estimate(x1, x2, F));
    assertTrue(Arrays.stream(F).allMatch(v -> v == 42.0));
  }

  @Test
  void rawLayerChecksShapesAndLeavesOutputsUntouched() {
    try (FmatHandle h = new FmatHandle()) {
      double[] F = new double[9];
      Arrays.fill(F, 42.0);
      double[] sentinel = F.clone();
      // null arrays reach C as NULL and the library says so
      assertStatus(StatusCode.E_INVALID_ARG, () -> h.estimate(null, x2, F));
      assertStatus(StatusCode.E_INVALID_ARG, () -> h.estimate(x1, x2, null));
      // shapes the count cannot come from
      assertThrows(IllegalArgumentException.class, () -> h.estimate(x1, Arrays.copyOf(x2, 21), F));
      assertThrows(IllegalArgumentException.class, () -> h.estimate(Arrays.copyOf(x1, 20), x2, F));
      assertThrows(IllegalArgumentException.class, () -> h.estimate(x1, x2, new double[8]));
      // failures in C
      double[] y = x2.clone();
      y[0] = Double.NaN;
      assertStatus(StatusCode.E_NONFINITE, () -> h.estimate(x1, y, F));
      assertArrayEquals(sentinel, F, 0.0);
      assertStatus(StatusCode.E_NO_RESULT, () -> h.getInfo(FmatInfo.RESIDUAL, new double[1]));
      assertStatus(StatusCode.E_NO_RESULT, () -> h.covariance(new double[81]));
      assertThrows(IllegalArgumentException.class, () -> h.getInfo(FmatInfo.RESIDUAL, new double[0]));
      // the handle still works after all that
      assertEquals(0, h.estimate(x1, x2, F));
      double[] err = new double[x1.length / 2 + 1];
      assertThrows(IllegalArgumentException.class, () -> Epipolar.sampsonErrors(F, x1, x2, err));
    }
  }

  @Test
  void anArrayWhoseLengthCannotBeCheckedNeverReachesC() {
    // epi_seven_point reads 7 points from x1 and x2: a shorter Java array must be refused
    // before C runs (whether the header gives the size as x1[14] or not at all)
    double[] F = new double[27];
    int[] count = new int[1];
    assertThrows(
        IllegalArgumentException.class,
        () -> Epipolar.sevenPoint(new double[4], new double[4], F, count));
    assertEquals(0, count[0]);
  }

  @Test
  void manyFailuresInARow() {
    // every failing call releases what it took (run under -Xcheck:jni)
    double[] y = x2.clone();
    y[3] = Double.NaN;
    for (int i = 0; i < 2000; i++) {
      assertThrows(EpipolarException.class, () -> est.estimate(x1, y));
    }
    assertEquals(x1.length / 2, est.estimate(x1, x2).getN());
  }
}
