// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.HashSet;
import java.util.Set;
import org.junit.jupiter.api.Test;

/** Options by name, from the library's parameter query. */
class ParameterTest {
  @Test
  void everyFmatParameterAsTheLibraryReportsIt() {
    Set<String> names = new HashSet<>();
    try (FundamentalEstimator est = new FundamentalEstimator()) {
      for (Parameter p : FundamentalEstimator.parameters()) {
        assertTrue(names.add(p.name()), p.name());
        assertTrue(p.name().matches("[a-z][a-z0-9_]*"), p.name());
        FmatParam key = FmatParam.of(p.key());
        assertArrayEquals(new double[] {p.lo(), p.hi()}, FundamentalEstimator.bounds(key), 0.0);
        assertEquals(p.defaultValue(), est.get(key), 0.0, p.name());
        assertEquals(p.kind() == ParamKind.ENUM, !p.choices().isEmpty(), p.name());
        est.set(p.name(), est.get(p.name())); // a value read back is accepted
      }
    }
    assertEquals(FmatParam.values().length, names.size());
  }

  @Test
  void everyReconParameterAsTheLibraryReportsIt() {
    try (Reconstruction rec = new Reconstruction()) {
      for (Parameter p : Reconstruction.parameters()) {
        ReconParam key = ReconParam.of(p.key());
        assertArrayEquals(new double[] {p.lo(), p.hi()}, Reconstruction.bounds(key), 0.0);
        assertEquals(p.defaultValue(), rec.get(key), 0.0, p.name());
        rec.set(p.name(), rec.get(p.name()));
      }
    }
    assertEquals(ReconParam.values().length, Reconstruction.parameters().size());
  }

  @Test
  void valuesByKind() {
    try (FundamentalEstimator est = new FundamentalEstimator();
        Reconstruction rec = new Reconstruction()) {
      est.set("method", "gold-standard").set("robust", "LO_RANSAC").set("max-iter", 7);
      assertEquals(FmatMethod.GOLD_STANDARD, est.getMethod());
      assertEquals("gold_standard", est.get("method"));
      assertEquals("lo_ransac", est.get("robust"));
      assertEquals(7L, est.get("max_iter"));
      est.set("homography_check", false);
      assertEquals(Boolean.FALSE, est.get("homography_check"));
      assertFalse(est.getHomographyCheck());
      rec.set("refine_pose", false).set("focal_method", "fixed").set("baseline", 2.5);
      assertEquals(Boolean.FALSE, rec.get("refine_pose"));
      assertEquals(FocalMethod.FIXED, rec.getFocalMethod());
      assertEquals(2.5, rec.get("baseline"));
      assertThrows(IllegalArgumentException.class, () -> est.set("method", "no-such-method"));
      assertThrows(IllegalArgumentException.class, () -> est.set("max_iter", true));
      assertThrows(IllegalArgumentException.class, () -> est.set("max_iterations", 5));
      EpipolarException e = assertThrows(EpipolarException.class, () -> est.set("max_iter", 7.5));
      assertEquals(StatusCode.E_INVALID_ARG.value(), e.getStatus());
      assertEquals(7L, est.get("max_iter")); // the old value is kept
    }
  }
}
