// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

/**
 * A failure status of libepipolar (a status &lt; 0), with the library's own message.
 *
 * <p>Thrown by every generated method whose C function failed; the outputs of that call are
 * untouched. Warnings (statuses &gt; 0) are not exceptions: they are returned, and the result
 * objects carry them ({@link FundamentalResult#getWarning()}).
 */
public class EpipolarException extends RuntimeException {
  private static final long serialVersionUID = 1L;

  private final int status;

  /**
   * @param status the C status (&lt; 0)
   * @param message the library's message
   */
  public EpipolarException(int status, String message) {
    super(message);
    this.status = status;
  }

  /** @return the C status, e.g. -20 for EPI_E_TOO_FEW_POINTS. */
  public int getStatus() {
    return status;
  }

  /** @return the status as a {@link StatusCode}, or null for a value this jar does not know. */
  public StatusCode getStatusCode() {
    for (StatusCode c : StatusCode.values()) {
      if (c.value() == status) {
        return c;
      }
    }
    return null;
  }

  @Override
  public String toString() {
    StatusCode c = getStatusCode();
    return getClass().getName() + " [" + (c != null ? c.name() : Integer.toString(status)) + "]: "
        + getMessage();
  }
}
