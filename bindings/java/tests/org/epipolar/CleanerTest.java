// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.nio.file.Paths;
import org.junit.jupiter.api.Test;

/**
 * An estimator or reconstruction that is never closed is freed by the Cleaner once unreachable
 * (the class comments promise it): the process's resident memory stays bounded while 100000 of
 * each are abandoned, whose C handles alone (1.35 + 2.25 kB) would take about 360 MB if none were
 * freed.
 */
class CleanerTest {
  private static final Path STATUS = Paths.get("/proc/self/status");

  private static long residentKb() throws IOException {
    for (String line : Files.readAllLines(STATUS)) {
      if (line.startsWith("VmRSS:")) {
        return Long.parseLong(line.replaceAll("[^0-9]", ""));
      }
    }
    throw new IOException("no VmRSS in " + STATUS);
  }

  private static void abandon(int n) throws InterruptedException {
    for (int i = 1; i <= n; i++) {
      new FundamentalEstimator().setMethod(FmatMethod.LS);
      new Reconstruction();
      if (i % 10000 == 0) { // the objects are small: ask for collections, let the Cleaner run
        System.gc();
        Thread.sleep(10);
      }
    }
    System.gc();
    Thread.sleep(200);
  }

  @Test
  void abandonedHandlesAreFreed() throws Exception {
    assumeTrue(Files.isReadable(STATUS), "needs " + STATUS);
    abandon(10000); // warm-up: JIT, heap, the Cleaner thread
    long before = residentKb();
    abandon(100000);
    long grown = residentKb() - before;
    assertTrue(grown < 120 * 1024, "resident memory grew by " + grown + " kB");
  }
}
