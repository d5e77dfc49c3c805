// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Map;
import java.util.Random;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.EnumSource;

/**
 * Robust reconstruction and the uncertain-focal options from Java: the robust search with known
 * cameras among mismatches, the shared-focal search, focal priors, the focal-model evidence, and
 * bad values. Scenes: random points 4..10 units ahead, camera 2 turned and moved sideways, Gaussian
 * pixel noise, a share of the image-2 points replaced by uniform points of a 640 x 480 image.
 */
class RobustReconstructionTest {
  private static final double[][] K1 = {{820, 2.5, 310}, {0, 790, 245}, {0, 0, 1}};
  private static final double[][] K2 = {{700, -1.5, 330}, {0, 735, 228}, {0, 0, 1}};
  private static final double F_SHARED = 900;
  private static final double[][] K_SHARED = {{F_SHARED, 0, 320}, {0, F_SHARED, 240}, {0, 0, 1}};

  /** A scene: the observations, the truth and which correspondences are mismatches. */
  private static final class Scene {
    final double[][] x1;
    final double[][] x2;
    final double[][] r;
    final double[] t;
    final boolean[] bad;

    Scene(double[][] x1, double[][] x2, double[][] r, double[] t, boolean[] bad) {
      this.x1 = x1;
      this.x2 = x2;
      this.r = r;
      this.t = t;
      this.bad = bad;
    }

    int nBad() {
      int k = 0;
      for (boolean b : bad) {
        k += b ? 1 : 0;
      }
      return k;
    }
  }

  /** The rotation of {@code degrees} about {@code axis} (Rodrigues). */
  private static double[][] rotation(double[] axis, double degrees) {
    double n = Math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double[] a = {axis[0] / n, axis[1] / n, axis[2] / n};
    double th = Math.toRadians(degrees);
    double c = Math.cos(th);
    double s = Math.sin(th);
    double[][] k = {{0, -a[2], a[1]}, {a[2], 0, -a[0]}, {-a[1], a[0], 0}};
    double[][] r = new double[3][3];
    for (int i = 0; i < 3; i++) {
      for (int j = 0; j < 3; j++) {
        double kk = 0;
        for (int m = 0; m < 3; m++) {
          kk += k[i][m] * k[m][j];
        }
        r[i][j] = (i == j ? 1 : 0) + s * k[i][j] + (1 - c) * kk;
      }
    }
    return r;
  }

  /**
   * The rotation of camera 2 at {@code c} (camera-1 coordinates) looking at {@code target}, y
   * down: its rows are camera 2's axes in camera 1's frame; t = -R c.
   */
  private static double[][] lookAt(double[] c, double[] target) {
    double[] z = unit(new double[] {target[0] - c[0], target[1] - c[1], target[2] - c[2]});
    double[] x = unit(cross(new double[] {0, 1, 0}, z));
    return new double[][] {x, cross(z, x), z};
  }

  private static double[] cross(double[] a, double[] b) {
    return new double[] {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }

  private static double[] unit(double[] a) {
    double n = Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return new double[] {a[0] / n, a[1] / n, a[2] / n};
  }

  private static double[] minusRc(double[][] r, double[] c) {
    double[] t = new double[3];
    for (int a = 0; a < 3; a++) {
      t[a] = -(r[a][0] * c[0] + r[a][1] * c[1] + r[a][2] * c[2]);
    }
    return t;
  }

  private static double[] project(double[][] k, double[] x) {
    double u = x[0] / x[2];
    double v = x[1] / x[2];
    return new double[] {k[0][0] * u + k[0][1] * v + k[0][2], k[1][1] * v + k[1][2]};
  }

  /** n points seen by cameras k1, k2 (X2 = R X1 + t, |t| = 1), noise sigma px, a share of mismatches. */
  private static Scene scene(int n, double outliers, double sigma, long seed, double[][] k1, double[][] k2,
      double[][] r, double[] t0) {
    Random g = new Random(seed);
    double tn = Math.sqrt(t0[0] * t0[0] + t0[1] * t0[1] + t0[2] * t0[2]);
    double[] t = {t0[0] / tn, t0[1] / tn, t0[2] / tn};
    double[][] x1 = new double[n][];
    double[][] x2 = new double[n][];
    for (int i = 0; i < n; i++) {
      double[] x = {-2 + 4 * g.nextDouble(), -1.5 + 3 * g.nextDouble(), 4 + 6 * g.nextDouble()};
      double[] y = new double[3];
      for (int a = 0; a < 3; a++) {
        y[a] = r[a][0] * x[0] + r[a][1] * x[1] + r[a][2] * x[2] + t[a];
      }
      x1[i] = project(k1, x);
      x2[i] = project(k2, y);
      for (int a = 0; a < 2; a++) {
        x1[i][a] += sigma * g.nextGaussian();
        x2[i][a] += sigma * g.nextGaussian();
      }
    }
    boolean[] bad = new boolean[n];
    for (int k = 0; k < (int) (outliers * n); ) {
      int i = g.nextInt(n);
      if (!bad[i]) {
        bad[i] = true;
        x2[i] = new double[] {640 * g.nextDouble(), 480 * g.nextDouble()};
        k++;
      }
    }
    return new Scene(x1, x2, r, t, bad);
  }

  private static Scene calibrated(long seed) {
    return scene(300, 0.3, 0.5, seed, K1, K2, rotation(new double[] {0.2, 1, -0.1}, 12),
        new double[] {-0.9, 0.1, 0.25});
  }

  /** Camera 2 beside camera 1, turned towards the scene but not at a point of camera 1's axis (fixating). */
  private static final double[] C2 = {2.5, 0.3, 0.4};
  private static final double[][] R_TURNED = lookAt(C2, new double[] {0.8, -0.6, 7});
  private static final double[] T_TURNED = minusRc(R_TURNED, C2);

  private static Scene shared(long seed) {
    return scene(200, 0.4, 0.5, seed, K_SHARED, K_SHARED, R_TURNED, T_TURNED);
  }

  /** The angle of A^T B, degrees. */
  private static double rotDeg(double[][] a, double[][] b) {
    double tr = 0;
    for (int i = 0; i < 3; i++) {
      for (int k = 0; k < 3; k++) {
        tr += a[k][i] * b[k][i];
      }
    }
    return Math.toDegrees(Math.acos(Math.max(-1, Math.min(1, (tr - 1) / 2))));
  }

  private static double angleDeg(double[] a, double[] b) {
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return Math.toDegrees(Math.acos(Math.min(1, Math.abs(d))));
  }

  /** {inliers among the good correspondences, inliers among the mismatches}. */
  private static int[] count(boolean[] mask, boolean[] bad) {
    int[] c = new int[2];
    for (int i = 0; i < mask.length; i++) {
      if (mask[i]) {
        c[bad[i] ? 1 : 0]++;
      }
    }
    return c;
  }

  @ParameterizedTest
  @EnumSource(value = ReconRobust.class, names = {"RANSAC", "MSAC", "LO_RANSAC"})
  void knownCamerasRejectTheMismatches(ReconRobust robust) {
    Scene s = calibrated(2);
    int nGood = s.bad.length - s.nBad();
    try (Reconstruction rec = new Reconstruction().setCameras(K1, K2).setRobust(robust).setRobustThreshold(2)
            .setSeed(1);
        Reconstruction plain = new Reconstruction().setCameras(K1, K2)) {
      assertEquals(robust, rec.getRobust());
      assertEquals(2, rec.getRobustThreshold(), 0);
      ReconstructionResult r = rec.run(s.x1, s.x2);
      boolean[] m = r.getInliers();
      int[] c = count(m, s.bad);
      assertTrue(c[1] <= 3, c[1] + " mismatches kept");
      assertTrue(c[0] >= 0.95 * nGood, c[0] + " of " + nGood + " true correspondences kept");
      assertEquals(c[0] + c[1], r.getInlierCount());
      assertEquals(ReconModel.ESSENTIAL, r.getModel());
      assertEquals(ReconModel.ESSENTIAL, r.getModelSelected().orElseThrow()); // GRIC: not a plane
      assertEquals(2, r.getRobustThreshold(), 0);
      assertTrue(r.getTrials() > 0);
      assertTrue(r.getEpipolarInlierCount() >= r.getInlierCount());
      double[][] x = r.getPoints();
      double[] err = r.getErrors();
      for (int i = 0; i < m.length; i++) {
        assertEquals(!m[i], Double.isNaN(x[i][0]) && Double.isNaN(x[i][2]), "point " + i);
        assertEquals(!m[i], Double.isNaN(err[i]), "error " + i);
      }
      double rot = rotDeg(r.getR(), s.r);
      assertTrue(rot < 0.2, "rotation error " + rot + " deg");
      assertTrue(angleDeg(r.getT(), s.t) < 1, "translation error " + angleDeg(r.getT(), s.t) + " deg");
      // the mismatches spoil the plain fit, which uses every correspondence
      ReconstructionResult p = plain.run(s.x1, s.x2);
      assertTrue(rotDeg(p.getR(), s.r) > 5 * rot, "plain fit " + rotDeg(p.getR(), s.r) + " deg");
      assertEquals(s.bad.length, p.getInlierCount());
      assertEquals(0, p.getRobustThreshold(), 0);
      assertEquals(0, p.getTrials());
      assertTrue(p.getModelSelected().isEmpty());
      for (boolean b : p.getInliers()) {
        assertTrue(b);
      }
    }
  }

  private static Reconstruction sharedFocal() {
    return new Reconstruction().setPrincipalPoint(320, 240).setFocalMethod(FocalMethod.EQUALISED)
        .setRobust(ReconRobust.LO_RANSAC);
  }

  @Test
  void theSharedFocalSearchRecoversTheFocalLength() {
    Scene s = shared(3);
    int nGood = s.bad.length - s.nBad();
    try (Reconstruction rec = sharedFocal().setRobustFocal(ReconRobustFocal.SHARED)) {
      assertEquals(ReconRobustFocal.SHARED, rec.getRobustFocal());
      ReconstructionResult r = rec.run(s.x1, s.x2);
      assertEquals(r.getF1(), r.getF2(), 0);
      double rel = Math.abs(r.getF1() - F_SHARED) / F_SHARED;
      assertTrue(rel < 0.03, "f = " + r.getF1() + " +- " + r.getF1Sd());
      assertTrue(Math.abs(r.getF1() - F_SHARED) < 4 * r.getF1Sd(), "f = " + r.getF1() + " +- " + r.getF1Sd());
      assertTrue(r.getF1Sd() > 0 && r.getF1Sd() < 0.05 * F_SHARED);
      assertTrue(rotDeg(r.getR(), s.r) < 0.5, "rotation error " + rotDeg(r.getR(), s.r) + " deg");
      int[] c = count(r.getInliers(), s.bad);
      assertTrue(c[1] <= 3, c[1] + " mismatches kept");
      assertTrue(c[0] >= 0.95 * nGood, c[0] + " of " + nGood + " true correspondences kept");
      assertEquals(ReconModel.FUNDAMENTAL, r.getModel());
      // the shared search's threshold is automatic (3 x the noise level), not F's 3 px default
      assertNotEquals(3.0, r.getRobustThreshold());
      assertTrue(r.getRobustThreshold() > 0 && r.getTrials() >= 1000);
      assertTrue(r.isFocalMl());
      double[][] cov = r.getFocalCovariance();
      assertEquals(r.getF1Sd() * r.getF1Sd(), cov[0][0], 1e-9 * cov[0][0]);
      assertEquals(cov[0][1], cov[1][0], 0);

      // a tight prior on the shared focal length pulls the robust estimate to it
      ReconstructionResult p = rec.setFocalPriors(860, 0.5, 860, 0.5).run(s.x1, s.x2);
      assertEquals(860, p.getF1(), 1.0);
      assertTrue(p.getF1Sd() <= 0.5 + 1e-9, "sd = " + p.getF1Sd());
      rec.clearFocalPriors();

      // AUTO takes the shared search for EQUALISED: the same answer
      ReconstructionResult a = rec.setRobustFocal(ReconRobustFocal.AUTO).run(s.x1, s.x2);
      assertEquals(r.getF1(), a.getF1(), 0);
      assertArrayEquals(r.getInliers(), a.getInliers());
      // FUNDAMENTAL forces the 7-point F search, whose threshold defaults to 3 px
      ReconstructionResult f7 = rec.setRobustFocal(ReconRobustFocal.FUNDAMENTAL).run(s.x1, s.x2);
      assertEquals(3.0, f7.getRobustThreshold(), 0);
    }
  }

  @Test
  void theSameRobustReconstructionsAsTheCApi() throws Exception {
    Reference ref = Reference.run("robust");
    double[] x1 = ref.get("x1");
    double[] x2 = ref.get("x2");
    try (Reconstruction known = new Reconstruction().setPrincipalPoint(300, 300).setFocalLengths(800, 800)
            .setRobust(ReconRobust.LO_RANSAC);
        Reconstruction shared = new Reconstruction().setPrincipalPoint(300, 300)
            .setFocalMethod(FocalMethod.EQUALISED).setRobust(ReconRobust.LO_RANSAC)
            .setRobustFocal(ReconRobustFocal.SHARED)) {
      ReconstructionResult k = known.run(x1, x2);
      Reference.assertReconSameAsC(ref, "recon.known", k);
      ReconstructionResult s = shared.run(x1, x2);
      Reference.assertReconSameAsC(ref, "recon.shared", s);
      // the C record has outliers: the comparison covered NaN rows and a mask with false entries
      assertTrue(k.getInlierCount() < x1.length / 2 && s.getInlierCount() < x1.length / 2);
      double[][] rTrue = Points.matrix(ref.get("R_true"), 3, 3);
      assertTrue(rotDeg(k.getR(), rTrue) < 0.5, "rotation error " + rotDeg(k.getR(), rTrue) + " deg");
    }
  }

  @Test
  void theRobustFocalEnumIsTheLibrarysTable() {
    Parameter p = Parameter.find(Reconstruction.parameters(), "robust_focal");
    Map<String, Double> choices = p.choices();
    assertEquals(ReconRobustFocal.values().length, choices.size());
    for (ReconRobustFocal c : ReconRobustFocal.values()) {
      assertEquals(c.value(), choices.get(c.name().toLowerCase(java.util.Locale.ROOT)), 0, c.name());
    }
    assertEquals(ReconRobustFocal.AUTO.value(), p.defaultValue(), 0);
    try (Reconstruction rec = new Reconstruction()) {
      assertEquals(ReconRobustFocal.AUTO, rec.getRobustFocal());
      assertEquals(ReconRobust.NONE, rec.getRobust());
      rec.set("robust_focal", "shared");
      assertEquals(ReconRobustFocal.SHARED, rec.getRobustFocal());
    }
  }

  /** One camera, f = 800, no mismatches: the focal length by the f1 = f2 model. */
  private static Scene equalFocal(double f1, double f2, double sigma, long seed) {
    double[][] k1 = {{f1, 0, 320}, {0, f1, 240}, {0, 0, 1}};
    double[][] k2 = {{f2, 0, 320}, {0, f2, 240}, {0, 0, 1}};
    return scene(100, 0, sigma, seed, k1, k2, R_TURNED, T_TURNED);
  }

  @Test
  void aFocalPriorPullsTheEstimate() {
    Scene s = equalFocal(800, 800, 0.3, 9);
    try (Reconstruction rec = new Reconstruction().setPrincipalPoint(320, 240)
        .setFocalMethod(FocalMethod.EQUALISED)) {
      ReconstructionResult free = rec.run(s.x1, s.x2);
      double f = free.getF1();
      double sd = free.getF1Sd();
      assertTrue(sd > 0 && Math.abs(f - 800) < 4 * sd, "f = " + f + " +- " + sd);
      // a tight prior far from the data wins
      rec.setFocalPrior1(700, 0.01);
      assertArrayEquals(new double[] {700, 0.01}, rec.getFocalPrior1(), 0);
      ReconstructionResult tight = rec.run(s.x1, s.x2);
      assertTrue(Math.abs(tight.getF1() - 700) < 0.1, "f = " + tight.getF1());
      assertTrue(tight.getF1Sd() <= 0.011, "sd = " + tight.getF1Sd());
      assertTrue(tight.isFocalMl());
      // a prior as wide as the data's sd, 2 sd away: the MAP estimate half-way, its sd smaller
      rec.setFocalPrior1(f + 2 * sd, sd);
      ReconstructionResult mid = rec.run(s.x1, s.x2);
      assertEquals(f + sd, mid.getF1(), 0.2 * sd);
      assertTrue(mid.getF1Sd() < 0.8 * sd, "sd = " + mid.getF1Sd() + " against " + sd);
      // without a prior the estimate is back
      ReconstructionResult again = rec.clearFocalPriors().run(s.x1, s.x2);
      assertEquals(f, again.getF1(), 1e-9 * f);
      assertArrayEquals(new double[] {0, 0}, rec.getFocalPrior2(), 0);
    }
  }

  @Test
  void aPriorWithZeroSdIsAKnownFocalLength() {
    Scene s = equalFocal(800, 1000, 0.5, 10);
    try (Reconstruction rec = new Reconstruction().setPrincipalPoint(320, 240).setFocalMethod(FocalMethod.FREE)
        .setFocalPriors(800, 0, 0, 0)) {
      ReconstructionResult r = rec.run(s.x1, s.x2);
      assertEquals(800, r.getF1(), 0);
      assertEquals(0, r.getF1Sd(), 0);
      assertTrue(r.isFocalMl());
      assertTrue(r.getF2Sd() > 0 && r.getF2Sd() < 50, "sd2 = " + r.getF2Sd());
      assertTrue(Math.abs(r.getF2() - 1000) < 4 * r.getF2Sd(), "f2 = " + r.getF2() + " +- " + r.getF2Sd());
    }
  }

  @Test
  void theFocalModelEvidenceAndTheAmbiguityWarning() {
    Scene s = equalFocal(800, 800, 0.2, 5);
    try (Reconstruction rec = new Reconstruction().setPrincipalPoint(320, 240)) {
      assertEquals(FocalMethod.AUTO, rec.getFocalMethod());
      assertEquals(FocalCriterion.MDL, rec.getFocalCriterion());
      ReconstructionResult r = rec.run(s.x1, s.x2);
      assertNotEquals(FocalMethod.FREE, r.getFocalMethodUsed());
      // the evidence: the f1 = f2 model won by the smaller criterion value
      assertTrue(r.getFocalCriterionEqual() > 0 && r.getFocalCriterionFree() > 0);
      assertTrue(r.getFocalCriterionEqual() <= r.getFocalCriterionFree());
      assertTrue(r.getFocalLikelihoodRatio() >= 0);
      assertEquals(r.getF1(), r.getFocalEqual(), 0);
      double[] free = r.getFocalFree();
      assertTrue(Math.abs(free[0] - 800) < 0.1 * 800 && Math.abs(free[1] - 800) < 0.1 * 800,
          free[0] + ", " + free[1]);
      // with a zero tolerance every choice is undecided; the sd is widened by
      // d^2 - v (d = f_free - f, v = sd_free^2 - sd_noise^2) where that is
      // positive, and only then is the result ambiguous
      rec.setFocalAmbiguityZ(0);
      int widened = 0;
      int quiet = 0;
      for (long seed = 5; seed < 45 && (widened == 0 || quiet == 0); seed++) {
        Scene t = equalFocal(800, 800, 0.2, seed);
        ReconstructionResult fr = rec.setFocalMethod(FocalMethod.FREE).run(t.x1, t.x2);
        ReconstructionResult amb = rec.setFocalMethod(FocalMethod.AUTO).run(t.x1, t.x2);
        double f = amb.getF1();
        double[] ff = amb.getFocalFree();
        double[] sd = {amb.getF1Sd(), amb.getF2Sd()};
        double[] sdn = {amb.getF1SdNoise(), amb.getF2SdNoise()};
        double[] sdf = {fr.getF1Sd(), fr.getF2Sd()};
        assertEquals(fr.getF1(), ff[0], 0);
        assertEquals(fr.getF2(), ff[1], 0);
        boolean any = false;
        for (int k = 0; k < 2; k++) {
          double d = ff[k] - f;
          double excess = d * d - Math.max(sdf[k] * sdf[k] - sdn[k] * sdn[k], 0);
          if (excess > 1e-12 * f * f) {
            any = true;
            assertEquals(sd[k] * sd[k], sdn[k] * sdn[k] + excess, 1e-9 * sd[k] * sd[k]);
          } else {
            assertEquals(sdn[k], sd[k], 0);
          }
        }
        assertEquals(any, amb.isFocalAmbiguous());
        if (any) {
          assertEquals(StatusCode.W_FOCAL_AMBIGUOUS, amb.getStatusCode());
          assertTrue(amb.getWarning() != null && !amb.getWarning().isEmpty());
          widened++;
        } else {
          quiet++;
        }
      }
      assertTrue(widened > 0 && quiet > 0, widened + " widened, " + quiet + " not");
      // f1 = f2 imposed on cameras 8% apart: kept, and rejected by the data
      Scene u = equalFocal(800, 864, 0.2, 5);
      ReconstructionResult imp = rec.setFocalMethod(FocalMethod.EQUALISED).run(u.x1, u.x2);
      assertEquals(StatusCode.W_FOCAL_MODEL_REJECTED, imp.getStatusCode(), imp.getWarning());
      assertTrue(imp.isFocalModelRejected());
      assertFalse(imp.isFocalAmbiguous());
      assertEquals(imp.getF1(), imp.getF2(), 0);
      assertTrue(imp.getFocalCriterionEqual() > imp.getFocalCriterionFree());
      assertTrue(imp.getF1Sd() > imp.getF1SdNoise());
      // the free method reports no model evidence
      ReconstructionResult fr = rec.setFocalMethod(FocalMethod.FREE).run(s.x1, s.x2);
      assertEquals(FocalMethod.FREE, fr.getFocalMethodUsed());
      assertFalse(fr.isFocalAmbiguous());
      assertEquals(0, fr.getFocalCriterionFree(), 0);
    }
  }

  @Test
  void badValuesThrowTheLibrarysErrorAndKeepTheOldOnes() {
    try (Reconstruction rec = new Reconstruction().setFocalPriors(800, 50, 900, 60)) {
      EpipolarException e = assertThrows(EpipolarException.class, () -> rec.setFocalPrior1(750, -1));
      assertEquals(StatusCode.E_INVALID_ARG.value(), e.getStatus());
      // the library's message names the parameter, its range and the value
      assertTrue(e.getMessage().contains("focal_prior_sd1") && e.getMessage().contains("-1"), e.getMessage());
      assertArrayEquals(new double[] {800, 50}, rec.getFocalPrior1(), 0);
      assertThrows(EpipolarException.class, () -> rec.setFocalPriors(700, 10, 700, Double.NaN));
      assertArrayEquals(new double[] {800, 50}, rec.getFocalPrior1(), 0);
      assertArrayEquals(new double[] {900, 60}, rec.getFocalPrior2(), 0);
      assertThrows(EpipolarException.class, () -> rec.setFocalPrior2(-900, 10));
      assertArrayEquals(new double[] {900, 60}, rec.getFocalPrior2(), 0);

      EpipolarException t = assertThrows(EpipolarException.class, () -> rec.setRobustThreshold(-1));
      assertEquals(StatusCode.E_INVALID_ARG.value(), t.getStatus());
      assertThrows(EpipolarException.class, () -> rec.setRobustThreshold(Double.POSITIVE_INFINITY));
      assertThrows(EpipolarException.class, () -> rec.setRobustConfidence(1.5));
      assertThrows(EpipolarException.class, () -> rec.setRobustMaxTrials(0));
      assertThrows(EpipolarException.class, () -> rec.setSeed(-1));
      assertThrows(EpipolarException.class, () -> rec.setFocalAmbiguityZ(-1));
      assertEquals(0, rec.getRobustThreshold(), 0);

      // out-of-range choices: by key the library refuses them, by name or C value Java does
      EpipolarException r = assertThrows(EpipolarException.class, () -> rec.set(ReconParam.ROBUST_FOCAL, 7));
      assertEquals(StatusCode.E_INVALID_ARG.value(), r.getStatus());
      assertThrows(EpipolarException.class, () -> rec.set(ReconParam.ROBUST, 4));
      assertEquals(ReconRobustFocal.AUTO, rec.getRobustFocal());
      assertThrows(IllegalArgumentException.class, () -> rec.set("robust_focal", "sharred"));
      assertThrows(IllegalArgumentException.class, () -> ReconRobustFocal.of(7));
      assertThrows(NullPointerException.class, () -> rec.setRobustFocal(null));
      assertThrows(NullPointerException.class, () -> rec.setRobust(null));
    }
  }
}
