# SPDX-License-Identifier: BSD-3-Clause
"""The CLI's progress line: an input that takes more than a second shows
"epipolar: reading ... (N.N s)" on stderr when stderr is a terminal (a
pseudo-terminal here), and nothing with --quiet or when stderr is a pipe.
The slow input is standard input fed by a producer that pauses 1.6 s.

    progress_test.py --exe build/tools/epipolar
"""
import argparse
import math
import os
import pty
import random
import subprocess
import sys
import time


def points(n=60, seed=3):
    """Exact projections of a general two-view scene (f = 800 px), 4 columns."""
    rnd = random.Random(seed)
    a = math.radians(10.0)
    rows = []
    for _ in range(n):
        X = (rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(4, 8))
        Y = (math.cos(a) * X[0] + math.sin(a) * X[2] - 1.0, X[1] + 0.1, -math.sin(a) * X[0] + math.cos(a) * X[2] + 0.2)
        p = [320 + 800 * X[0] / X[2], 240 + 800 * X[1] / X[2], 320 + 800 * Y[0] / Y[2], 240 + 800 * Y[1] / Y[2]]
        rows.append(" ".join("%.6f" % (v + rnd.gauss(0, 0.3)) for v in p))
    return ("\n".join(rows) + "\n").encode()


def run(exe, extra, tty, pause=1.6):
    """Run `epipolar fundamental - EXTRA` with stdin fed slowly; stderr on a
    pseudo-terminal when tty. Returns (exit code, stdout, stderr bytes)."""
    if tty:
        master, slave = pty.openpty()
        err = slave
    else:
        err = subprocess.PIPE
    p = subprocess.Popen([exe, "fundamental", "-"] + extra, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=err)
    time.sleep(pause)
    out, errb = p.communicate(points())
    if tty:
        os.close(slave)
        chunks = []
        while True:
            try:
                c = os.read(master, 4096)
            except OSError:  # EIO: the terminal's other end is closed
                break
            if not c:
                break
            chunks.append(c)
        os.close(master)
        errb = b"".join(chunks)
    return p.returncode, out, errb or b""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    args = ap.parse_args()
    failures = []

    rc, out, err = run(args.exe, [], tty=True)
    text = err.decode("utf-8", "replace")
    print("terminal: exit %d, stderr %r" % (rc, text[-120:]))
    if rc != 0 or b"Sigma" not in out:
        failures.append("the run on a terminal failed (exit %d)" % rc)
    if "epipolar: reading standard input (1." not in text:
        failures.append("no progress line on the terminal after 1 s")
    if not text.endswith("\r\033[K"):
        failures.append("the progress line is not erased before the results")

    rc, out, err = run(args.exe, ["--quiet"], tty=True)
    print("terminal --quiet: exit %d, stderr %r" % (rc, err[-120:]))
    if rc != 0 or b"epipolar: reading" in err:
        failures.append("--quiet printed a progress line (or failed)")

    rc, out, err = run(args.exe, [], tty=False)
    print("pipe: exit %d, stderr %r" % (rc, err[-120:]))
    if rc != 0 or b"epipolar: reading" in err:
        failures.append("a progress line went to a pipe (or the run failed)")

    rc, out, err = run(args.exe, [], tty=True, pause=0.0)
    print("fast input on a terminal: exit %d, stderr %r" % (rc, err[-120:]))
    if rc != 0 or b"epipolar: reading" in err:
        failures.append("an input faster than a second showed a progress line")

    for f in failures:
        print("FAIL: " + f)
    print("progress line: %d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
