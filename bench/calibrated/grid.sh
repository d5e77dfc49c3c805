#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The grid of docs/calibrated.md: bench/calibrated on N = 100 and 1000,
# 0-70% mismatches, sigma = 0.5, 1, 2 px, then PoseLib on the saved scenes.
# Each configuration is one process (they run JOBS at a time, default 2);
# every time is the thread CPU time of the call, so the processes do not
# distort one another's ratios. Output: DIR/*.txt, one table per command,
# DIR/all.txt, all of them in order, and DIR/summary.txt (summary.py: one
# line per configuration, ours against each peer), printed at the end.
#
# Usage: bench/calibrated/grid.sh BUILD DIR [JOBS]
#   BUILD: the build tree (BUILD/bench/calibrated/calibrated); DIR: output.
# Trials: 500 per cell; 2000 for the refit against the bound. About 45
# minutes with 2 jobs on 2 cores.
set -eu
build=$1
out=$2
jobs=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
bin=$build/bench/calibrated/calibrated
mkdir -p "$out"
cmds="$out/commands"
: > "$cmds"
# one command per sigma and group of cells, the longest (70% mismatches,
# N = 1000 with mismatches) one cell each so that the jobs finish together
for s in 0.5 1 2; do
    echo "s$s-o0 --trials 500 --kcr-trials 2000 --n 100 --outliers 0 --sigma $s" >> "$cmds"
    echo "s$s-mis --trials 500 --n 100 --outliers 0.1,0.3,0.5 --sigma $s" >> "$cmds"
    echo "s$s-o70 --trials 500 --n 100 --outliers 0.7 --sigma $s" >> "$cmds"
    for o in 0.1 0.3 0.5; do
        echo "n1000-s$s-o$o --trials 500 --n 1000 --outliers $o --sigma $s" >> "$cmds"
    done
    echo "n1000-s$s-o70 --trials 500 --n 1000 --outliers 0.7 --sigma $s" >> "$cmds"
done
echo "n1000-o0 --trials 500 --kcr-trials 2000 --n 1000 --outliers 0 --sigma 0.5,1,2" >> "$cmds"
# one line per job: NAME ARGS...; each job saves its scenes in DIR/NAME
while read -r name args; do
    echo "$name $args"
done < "$cmds" | xargs -P "$jobs" -L 1 sh -c 'name=$1; shift; mkdir -p "$0/$name";
    OPENBLAS_NUM_THREADS=1 "'"$bin"'" "$@" --save "$0/$name" > "$0/$name.txt";
    python3 "'"$here"'/run_poselib.py" "$0/$name" > "$0/$name.poselib.txt"' "$out"
: > "$out/all.txt"
while read -r name args; do
    { echo "calibrated $args"; cat "$out/$name.txt"; echo; echo "run_poselib.py on its scenes:";
      cat "$out/$name.poselib.txt"; echo; } >> "$out/all.txt"
done < "$cmds"
while read -r name args; do
    echo "$out/$name.txt" "$out/$name.poselib.txt"
done < "$cmds" | xargs python3 "$here/summary.py" > "$out/summary.txt"
cat "$out/all.txt" "$out/summary.txt"
