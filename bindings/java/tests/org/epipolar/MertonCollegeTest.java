// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assumptions.assumeTrue;

import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.EnumSource;

/**
 * VGG merton_college_1, views 0 and 1 (../shared/data, system property epipolar.test.data):
 * Java gives the same F, residual and covariance, and the same reconstruction (every focal
 * method), as the C API. Skipped without the data.
 */
class MertonCollegeTest {
  private static Reference ref;

  @BeforeAll
  static void computeReference() throws Exception {
    String data = System.getProperty("epipolar.test.data", "../shared/data");
    ref = Reference.run("merton", data + "/merton_college_1");
    assumeTrue(ref != null, "no merton_college_1 data in " + data);
  }

  @ParameterizedTest
  @EnumSource(FmatMethod.class)
  void sameAsTheCApi(FmatMethod m) {
    try (FundamentalEstimator est = new FundamentalEstimator().setMethod(m)) {
      FundamentalResult r = est.estimate(Reference.rows(ref.get("x1")), Reference.rows(ref.get("x2")));
      Reference.assertSameAsC(ref, "fmat." + m.value(), r);
    }
  }

  @ParameterizedTest
  @EnumSource(FocalMethod.class)
  void sameReconstructionAsTheCApi(FocalMethod m) {
    try (Reconstruction rec = new Reconstruction().setImageSize(1024, 768)) {
      String prefix = "recon." + m.value();
      if (m == FocalMethod.KNOWN) {
        rec.setFocalLengths(1100, 1100);
        prefix = "recon.known";
      } else {
        rec.setFocalMethod(m);
      }
      ReconstructionResult r = rec.run(ref.get("x1"), ref.get("x2"));
      Reference.assertReconSameAsC(ref, prefix, r);
    }
  }
}
