// SPDX-License-Identifier: BSD-3-Clause
import org.epipolar.EpipolarException;
import org.epipolar.FmatMethod;
import org.epipolar.FundamentalEstimator;
import org.epipolar.FundamentalResult;
import org.epipolar.Reconstruction;
import org.epipolar.ReconstructionResult;

import java.util.Locale;
import java.util.Random;

/**
 * libepipolar from Java: two planar grids seen by two cameras, with 1 px of noise. Every method
 * for the fundamental matrix, then a reconstruction (focal lengths, pose, 3-D points).
 *
 * <pre>
 * java -cp epipolar.jar:epipolar-example.jar FundamentalExample
 * </pre>
 */
public final class FundamentalExample {
  private FundamentalExample() {}

  public static void main(String[] args) {
    double[][][] pts = scene(1.0, new Random(1));
    double[][] x1 = pts[0];
    double[][] x2 = pts[1];
    System.out.printf(Locale.ROOT, "%d correspondences, noise 1 px%n", x1.length);
    System.out.printf(Locale.ROOT, "%-14s %12s %8s %6s%n", "method", "residual", "sigma", "iter");

    try (FundamentalEstimator est = new FundamentalEstimator()) {
      for (FmatMethod m : FmatMethod.values()) {
        FundamentalResult r = est.setMethod(m).estimate(x1, x2);
        System.out.printf(Locale.ROOT, "%-14s %12.4f %8.4f %6d%s%n", m, r.getResidual(), r.getSigma(),
            r.getIterations(), r.hasWarning() ? "  warning: " + r.getWarning() : "");
      }
      FundamentalResult best = est.setMethod(FmatMethod.EFNS).estimate(x1, x2);
      System.out.println("F = ");
      for (double[] row : best.getF()) {
        System.out.printf(Locale.ROOT, "  [% .9e % .9e % .9e]%n", row[0], row[1], row[2]);
      }
    } // try-with-resources frees the C handle here

    try (Reconstruction rec = new Reconstruction().setImageSize(601, 601)) {
      try { // focal lengths from F alone (section 4.5 of the chapter)
        ReconstructionResult auto = rec.run(x1, x2);
        System.out.printf(Locale.ROOT, "focal lengths from F (%s): f1 = %.1f +- %.1f px, f2 = %.1f +- %.1f px%n",
            auto.getFocalMethodUsed(), auto.getF1(), auto.getF1Sd(), auto.getF2(), auto.getF2Sd());
        if (auto.hasWarning()) { // the result is valid, but read the library's caveat
          System.out.println("  warning (" + auto.getStatusCode() + "): " + auto.getWarning());
        }
      } catch (EpipolarException e) {
        // a degenerate set-up (e.g. cameras fixating symmetrically): the library says what to do
        System.out.println("focal lengths from F failed (" + e.getStatusCode() + "): " + e.getMessage());
      }
      ReconstructionResult r = rec.setFocalLengths(1200, 1200).run(x1, x2);
      double[] t = r.getT();
      System.out.printf(Locale.ROOT, "known f = 1200 px: t = (%.4f, %.4f, %.4f), %d of %d points in front,"
          + " reprojection error %.3f px^2%n", t[0], t[1], t[2], r.getNInFront(), r.getN(),
          r.getReprojectionError());
      double[] X = r.getPoints()[0];
      System.out.printf(Locale.ROOT, "first point X = (%.4f, %.4f, %.4f) (|t| = 1)%n", X[0], X[1], X[2]);
    }
  }

  /**
   * Two planar grids meeting at a vertical edge about 10 m ahead; camera 2 moved 2.5 m to the
   * side and turned back towards them. f = 1200 px, 600 x 600 px images.
   *
   * @return {x1, x2}, each double[n][2] in pixels
   */
  static double[][][] scene(double sigma, Random rnd) {
    double f = 1200;
    double c = 300;
    double th = -0.25; // rotation about the y axis
    double[] centre2 = {2.5, 0.2, 0.4};
    double[][] x1 = new double[100][];
    double[][] x2 = new double[100][];
    int n = 0;
    for (int i = 0; i < 10; i++) {
      for (int j = 0; j < 10; j++) {
        double u = -0.85 + 0.17 * i;
        double[] X = {0.8 * u, -1.0 + 0.21 * j, 10.0 - 0.6 * Math.abs(u)};
        // camera 2: X2 = R (X - C2), R about y
        double dx = X[0] - centre2[0];
        double dy = X[1] - centre2[1];
        double dz = X[2] - centre2[2];
        double[] Y = {Math.cos(th) * dx + Math.sin(th) * dz, dy, -Math.sin(th) * dx + Math.cos(th) * dz};
        x1[n] = new double[] {c + f * X[0] / X[2] + sigma * rnd.nextGaussian(),
                              c + f * X[1] / X[2] + sigma * rnd.nextGaussian()};
        x2[n] = new double[] {c + f * Y[0] / Y[2] + sigma * rnd.nextGaussian(),
                              c + f * Y[1] / Y[2] + sigma * rnd.nextGaussian()};
        n++;
      }
    }
    return new double[][][] {x1, x2};
  }
}
