// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.io.File;
import java.io.IOException;
import java.io.InputStream;
import java.lang.ref.Cleaner;
import java.net.URISyntaxException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.nio.file.StandardCopyOption;
import java.security.CodeSource;
import java.util.ArrayList;
import java.util.List;
import java.util.Locale;

/**
 * Loads the JNI library (libepipolar_jni.so) once, from the first of:
 *
 * <ol>
 *   <li>the file named by the system property {@code epipolar.jni.library} or the environment
 *       variable {@code EPIPOLAR_JNI_LIBRARY};
 *   <li>the directory of epipolar.jar (the build tree puts both there);
 *   <li>the JNI directory of an installation, found relative to the installed jar (CMake writes
 *       that relative path into {@link NativeLibraryConfig});
 *   <li>the JNI library inside the jar ({@code org/epipolar/native/OS-ARCH/}, built for the
 *       platform the jar was built on and linked to the static libepipolar), copied to a
 *       temporary file that is deleted when the JVM exits;
 *   <li>{@code java.library.path} ({@code System.loadLibrary}).
 * </ol>
 *
 * An installed JNI library finds libepipolar.so through its RPATH. Also holds the one {@link Cleaner} of
 * the binding.
 */
final class NativeLibrary {
  /** Frees C handles that were never closed, once their Java object is unreachable. */
  static final Cleaner CLEANER = Cleaner.create();

  private static boolean loaded;

  private NativeLibrary() {}

  static synchronized void load() {
    if (loaded) {
      return;
    }
    List<String> tried = new ArrayList<>();
    String explicit = System.getProperty("epipolar.jni.library", System.getenv("EPIPOLAR_JNI_LIBRARY"));
    if (explicit != null && !explicit.isEmpty()) {
      System.load(new File(explicit).getAbsolutePath()); // asked for: fail loudly if it does not load
      loaded = true;
      return;
    }
    String file = System.mapLibraryName(NativeLibraryConfig.NAME);
    File jarDir = jarDirectory();
    if (jarDir != null) {
      for (File candidate :
          new File[] {
            new File(jarDir, file), new File(new File(jarDir, NativeLibraryConfig.JNI_DIR_FROM_JAR_DIR), file)
          }) {
        if (candidate.isFile()) {
          try {
            System.load(candidate.getAbsolutePath());
            loaded = true;
            return;
          } catch (UnsatisfiedLinkError e) {
            tried.add(candidate + ": " + e.getMessage());
          }
        } else {
          tried.add(candidate + ": no such file");
        }
      }
    }
    if (loadFromJar(file, tried)) {
      loaded = true;
      return;
    }
    try {
      System.loadLibrary(NativeLibraryConfig.NAME);
      loaded = true;
    } catch (UnsatisfiedLinkError e) {
      tried.add("java.library.path=" + System.getProperty("java.library.path") + ": " + e.getMessage());
      throw new UnsatisfiedLinkError(
          "cannot load " + file + " (set -Depipolar.jni.library=/path/to/" + file + "); tried: "
              + String.join("; ", tried));
    }
  }

  /** Copies the jar's JNI library for this platform to a temporary file and loads it. */
  private static boolean loadFromJar(String file, List<String> tried) {
    String resource = "/org/epipolar/native/" + platform() + "/" + file;
    try (InputStream in = NativeLibrary.class.getResourceAsStream(resource)) {
      if (in == null) {
        tried.add("jar:" + resource + ": not in the jar (it has " + NativeLibraryConfig.JAR_PLATFORM + ")");
        return false;
      }
      Path tmp = Files.createTempFile("epipolar_jni", "-" + file);
      tmp.toFile().deleteOnExit();
      Files.copy(in, tmp, StandardCopyOption.REPLACE_EXISTING);
      System.load(tmp.toAbsolutePath().toString());
      return true;
    } catch (IOException | UnsatisfiedLinkError | SecurityException e) {
      tried.add("jar:" + resource + ": " + e.getMessage());
      return false;
    }
  }

  /** @return os-arch in the jar's naming: linux-x86_64, linux-aarch64, ... */
  private static String platform() {
    String os = System.getProperty("os.name", "").toLowerCase(Locale.ROOT).replaceAll("\\s+", "");
    String arch = System.getProperty("os.arch", "").toLowerCase(Locale.ROOT);
    if (os.startsWith("macos")) {
      os = "darwin"; // CMake's name for it
    }
    if (arch.equals("amd64") || arch.equals("x86-64")) {
      arch = "x86_64";
    } else if (arch.equals("arm64")) {
      arch = "aarch64";
    }
    return os + "-" + arch;
  }

  /** @return the directory holding the jar (or class directory) of this class, or null. */
  private static File jarDirectory() {
    try {
      CodeSource src = NativeLibrary.class.getProtectionDomain().getCodeSource();
      if (src == null || src.getLocation() == null) {
        return null;
      }
      File f = new File(src.getLocation().toURI());
      return f.isDirectory() ? f : f.getParentFile();
    } catch (URISyntaxException | SecurityException | IllegalArgumentException e) {
      return null;
    }
  }
}
