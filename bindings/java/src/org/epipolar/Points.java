// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.Objects;

/** Argument checks and conversions shared by the idiomatic classes. */
final class Points {
  private Points() {}

  /**
   * @return the n x 2 array {@code x} as 2n interleaved doubles
   * @throws NullPointerException if {@code x} or a row is null
   * @throws IllegalArgumentException if a row does not hold exactly (x, y)
   */
  static double[] flatten(double[][] x, String name) {
    Objects.requireNonNull(x, name + " must not be null");
    double[] flat = new double[2 * x.length];
    for (int i = 0; i < x.length; i++) {
      double[] row = x[i];
      if (row == null) {
        throw new NullPointerException(name + "[" + i + "] must not be null");
      }
      if (row.length != 2) {
        throw new IllegalArgumentException(
            name + "[" + i + "] has " + row.length + " values; each point is (x, y)");
      }
      flat[2 * i] = row[0];
      flat[2 * i + 1] = row[1];
    }
    return flat;
  }

  /** Checks two interleaved point arrays: not null, same even length. */
  static void checkPairs(double[] x1, double[] x2) {
    Objects.requireNonNull(x1, "x1 must not be null");
    Objects.requireNonNull(x2, "x2 must not be null");
    if (x1.length != x2.length) {
      throw new IllegalArgumentException(
          "x1 and x2 must hold the same number of points (" + x1.length + " and " + x2.length
              + " doubles)");
    }
    if (x1.length % 2 != 0) {
      throw new IllegalArgumentException(
          "x1 and x2 hold interleaved (x, y) pairs: their length must be even, got " + x1.length);
    }
  }

  static double[][] matrix(double[] rowMajor, int rows, int cols) {
    double[][] m = new double[rows][cols];
    for (int r = 0; r < rows; r++) {
      System.arraycopy(rowMajor, r * cols, m[r], 0, cols);
    }
    return m;
  }
}
