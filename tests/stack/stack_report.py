#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Worst-case stack use of every public entry point of libepipolar.

Usage: stack_report.py --header include/epipolar.h --budget BYTES OBJDIR...

OBJDIR holds the library's objects compiled by gcc >= 10 with
-fstack-usage -fcallgraph-info=su (tests/CMakeLists.txt builds them as the
object library epi_stack_objects, with the build's own flags). Each .ci file
is the call graph of one translation unit, with the frame size of each
function; inlined functions are part of their caller's frame. The worst
stack of an entry point is the largest sum of frames along any call chain
from it (the graph must be acyclic: the library is not recursive). Calls
through function pointers are resolved by the table INDIRECT below (by the
file that makes them); an indirect call it does not list fails the check. Functions outside the
library (LAPACK, libm, memcpy, vsnprintf, a caller's allocator) are listed
but not counted: their frames belong to the platform (docs/embedded.md).

Fails (exit 1) when an entry point exceeds BYTES, a frame is dynamic (a VLA
or alloca), the call graph has a cycle, or an indirect call is unknown.
"""
import argparse
import glob
import os
import re
import sys

# Indirect calls by the source file that makes them (which function of the
# file makes the call depends on inlining, so the file is the key):
# the possible targets. A caller's allocator is outside the library.
ALLOCATORS = ["epi__malloc_cb", "epi__free_cb", "epi__ws_slice_alloc", "epi__ws_slice_release"]
INDIRECT = {
    "alloc.c": ALLOCATORS,                            # the handle's allocator: malloc/free or the workspace
    "workspace.c": ["epi__malloc_cb", "epi__free_cb"],  # the workspace's parent (or a caller's allocator)
    "convert.c": ["epi__F_to_u_raw", "epi__u_to_F_raw"],  # the maps of the covariance propagation
    "homography_diagnosis.c": ["epi__model_general", "epi__model_rotation"],  # src/recon: the homography models
    "robust.c": ["epi__fmat_fit_cb"],                 # the refits of robust estimation (src/fmat/robust/): fit.c's fit
    "score.c": ["epi__fmat_fit_cb"],
    "refit.c": ["epi__fmat_fit_cb"],
}

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"( shape : ellipse)?')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')


def base(name):
    """Function name without file prefix and gcc clone suffixes."""
    name = name.rsplit(":", 1)[-1]
    return re.sub(r"\.(part|isra|constprop|cold|lto_priv)(\.\d+)?", "", name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--header", required=True)
    ap.add_argument("--budget", type=int, required=True)
    ap.add_argument("--flags", default="", help="compiler and flags, for the report")
    ap.add_argument("objdirs", nargs="+")
    a = ap.parse_args()

    frames = {}     # node title -> (bytes, kind)
    home = {}       # node title -> source file name
    edges = {}      # node title -> set of target titles
    external = set()
    by_name = {}    # base name -> [titles defined in the library]
    files = []
    for d in a.objdirs:
        files += glob.glob(os.path.join(d, "**", "*.ci"), recursive=True)
    if not files:
        print("no .ci files under %s: build epi_stack_objects first" % " ".join(a.objdirs))
        return 1
    for f in sorted(files):
        text = open(f).read()
        for m in NODE.finditer(text):
            title, label, ellipse = m.group(1), m.group(2), m.group(3)
            fm = FRAME.search(label)
            if ellipse or not fm:
                external.add(title)
                continue
            frames[title] = (int(fm.group(1)), fm.group(2))
            home[title] = os.path.basename(f)[:-len(".ci")].replace(".c.o", ".c").replace(".o", "")
            by_name.setdefault(base(title), []).append(title)
            edges.setdefault(title, set())
        for m in EDGE.finditer(text):
            edges.setdefault(m.group(1), set()).add(m.group(2))

    status = 0
    # a call to a global name resolves to its definition in another file
    def resolve(t):
        if t in frames:
            return [t]
        if t == "__indirect_call":
            return []
        return [x for x in by_name.get(t, []) if ":" not in x] or ([] if t in external else [])

    graph = {}
    for src, tgts in edges.items():
        if src not in frames:
            continue
        out = set()
        for t in tgts:
            if t == "__indirect_call":
                targets = INDIRECT.get(home[src])
                if targets is None:
                    print("FAIL: %s (%s) makes an indirect call that INDIRECT does not resolve" %
                          (base(src), home[src]))
                    status = 1
                    continue
                for name in targets:
                    found = by_name.get(name, [])
                    if not found:
                        print("FAIL: indirect target %s of %s not found" % (name, base(src)))
                        status = 1
                    out.update(found)
            else:
                out.update(resolve(t))
        graph[src] = out

    for t, (b, kind) in frames.items():
        if kind == "dynamic":
            print("FAIL: %s has a dynamic stack frame (a VLA or alloca)" % base(t))
            status = 1

    worst = {}   # title -> (bytes, chain)
    onstack = set()

    def visit(t):
        if t in worst:
            return worst[t]
        if t in onstack:
            raise RecursionError(t)
        onstack.add(t)
        best = (0, [])
        for c in graph.get(t, ()):
            r = visit(c)
            if r[0] > best[0]:
                best = r
        onstack.discard(t)
        worst[t] = (frames[t][0] + best[0], [t] + best[1])
        return worst[t]

    public = sorted(set(re.findall(r"EPI_API [^(]*?[ *](epi_[a-z0-9_]+)\(", open(a.header).read())))
    print("stack use of the public entry points: library frames only (LAPACK, libm, libc and a caller's")
    print("allocator not counted); %s; budget %d bytes" % (a.flags or "gcc -fstack-usage", a.budget))
    print("%-34s %11s %6s  %s" % ("entry point", "worst stack", "depth", "largest frame on that chain"))
    rows = []
    for p in public:
        if p not in frames:
            print("FAIL: %s has no node in the call graph" % p)
            status = 1
            continue
        try:
            b, chain = visit(p)
        except RecursionError as e:
            print("FAIL: recursion through %s" % base(str(e)))
            return 1
        big = max(chain, key=lambda t: frames[t][0])
        rows.append((p, b, chain))
        flag = "" if b <= a.budget else "  OVER BUDGET"
        print("%-34s %9d B %6d  %s %d B%s" % (p, b, len(chain), base(big), frames[big][0], flag))
        if b > a.budget:
            status = 1
    p, b, chain = max(rows, key=lambda r: r[1])
    print("deepest chain (%s, %d bytes):" % (p, b))
    print("  " + " > ".join("%s %d" % (base(t), frames[t][0]) for t in chain))
    largest = max(frames, key=lambda t: frames[t][0])
    print("largest frame of the library: %s %d B; %d functions, none recursive%s" %
          (base(largest), frames[largest][0], len(frames),
           "" if status else "; all within the budget"))
    return status


if __name__ == "__main__":
    sys.exit(main())
