#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The reliability gates (docs/reliability.md), run by .ci/run after
# .ci/test.sh, which has built $BUILD_DIR (default build) and run every test
# there (fuzz corpus replay with gcc, bad-input matrix, silence check).
#
#   abi        abi/selftest.sh, then abi/check.sh against the baseline
#   silence    libepipolar.so imports nothing that prints or exits (normal build)
#   replay     the fuzz corpora through the gcc replay drivers (normal build)
#   asan       gcc ASan+UBSan (-fno-sanitize-recover) build with EPI_TESTING:
#              the whole C test suite, the corpus replay included
#   matrix     the bad-input matrix, in the ASan build
#   allocfail  the allocation-failure loop, in the ASan build (LeakSanitizer)
#   fuzz       clang build of the libFuzzer targets (ASan+UBSan); each runs for
#              FUZZ_SECONDS (60), two at a time
#   tsan       gcc TSan build: 8 threads = 1 thread, bit for bit; the batch call's workers
# (gcc links its sanitizer runtimes into shared libraries too; clang would
# need -shared-libasan for libepipolar.so, which links with --no-undefined.
# The fuzz targets link the static library, so clang builds only them.)
#
# Installs nothing beyond .ci/deps.sh. One timing line per stage; a failed
# stage does not stop the others; the script fails if any stage failed. Set
# RELIABILITY_STAGES="abi asan ..." to run a subset. (Inside the stage
# functions every step ends in "|| return 1": bash ignores set -e in
# functions whose status is tested.)
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
cd "$top"
bash .ci/deps.sh
BUILD=${BUILD_DIR:-build}
ASAN=${BUILD}-asan
FUZZ=${BUILD}-fuzz
TSAN=${BUILD}-tsan
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
STAGES=${RELIABILITY_STAGES:-"abi silence replay asan matrix allocfail fuzz tsan"}
JOBS=$(nproc)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
export CK_DEFAULT_TIMEOUT=600
t_all=$(date +%s)

want() { case " $STAGES " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
stage() { # name, command...
  local name=$1 t0 rc
  shift
  t0=$(date +%s)
  echo "=== reliability: $name"
  set +e
  "$@"
  rc=$?
  set -e
  printf '=== reliability: %-10s %s in %4d s\n' "$name" "$([ $rc -eq 0 ] && echo ok || echo FAILED)" \
    $(( $(date +%s) - t0 ))
  return $rc
}

need_build() {
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEPI_WERROR=ON > /dev/null || return 1
  fi
  cmake --build "$BUILD" -j"$JOBS" > /dev/null || return 1
}

asan_build() {
  CC=gcc cmake -S . -B "$ASAN" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEPI_WERROR=ON \
    -DEPI_SANITIZE=address,undefined -DEPI_TESTING=ON \
    -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF -DEPI_BUILD_BENCH=OFF > /dev/null || return 1
  cmake --build "$ASAN" -j"$JOBS" > "$ASAN.build.log" 2>&1 || { tail -n 40 "$ASAN.build.log"; return 1; }
}

fuzz_targets() {
  local f
  for f in fuzz/*_fuzzer.c; do basename "$f" .c; done
}

fuzz_build() {
  CC=clang cmake -S . -B "$FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEPI_WERROR=ON \
    -DEPI_SANITIZE=address,undefined -DEPI_FUZZ_ENGINE=libfuzzer \
    -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF -DEPI_BUILD_BENCH=OFF > /dev/null || return 1
  # shellcheck disable=SC2046
  cmake --build "$FUZZ" -j"$JOBS" --target $(fuzz_targets) > "$FUZZ.build.log" 2>&1 \
    || { tail -n 40 "$FUZZ.build.log"; return 1; }
}

abi_gate() {
  sh abi/selftest.sh || return 1
  sh abi/check.sh "$BUILD" || return 1
}

silence_gate() {
  ctest --test-dir "$BUILD" --output-on-failure -R '^rel_(silence|lapack_silent)$'
}

replay_gate() {
  ctest --test-dir "$BUILD" --output-on-failure -R '^fuzz_replay_'
}

asan_suite() {
  asan_build || return 1
  # the consumer test builds an uninstrumented program against the installed
  # (instrumented) library: not meaningful here; the matrix and the
  # allocation loop are their own stages below; the Python and Java
  # bindings are not built (an instrumented library cannot be loaded
  # into an uninstrumented interpreter)
  ctest --test-dir "$ASAN" --output-on-failure -j"$JOBS" -E '^(consumer|rel_matrix_.*|rel_recon_.*|rel_allocfail)$'
}

matrix_gate() {
  [ -f "$ASAN/CMakeCache.txt" ] || asan_build || return 1
  ctest --test-dir "$ASAN" --output-on-failure -j"$JOBS" -R '^rel_(matrix|recon)_'
}

allocfail_gate() {
  [ -f "$ASAN/CMakeCache.txt" ] || asan_build || return 1
  ctest --test-dir "$ASAN" --output-on-failure -R '^rel_allocfail$'
}

fuzz_one() { # target
  local t=$1 work="$FUZZ/fuzz-run/$1"
  local rc=0 runs cov
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  # new inputs go to the scratch corpus (first directory); fuzz/corpora is read only
  "$FUZZ/fuzz/${t}_fuzzer" -max_total_time="$FUZZ_SECONDS" -max_len=16448 -timeout=60 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" "fuzz/corpora/$t" > "$work/log" 2>&1 \
    || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -n 1)
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$work/log" | tail -n 1)
  if [ $rc -eq 0 ]; then
    echo "fuzz $t: ${runs:-?} executions, $cov, no finding"
  else
    echo "fuzz $t: FAILED (exit $rc) - findings in $work/artifacts (add each as fuzz/corpora/$t/regress-*):"
    ls "$work/artifacts"
    tail -n 40 "$work/log"
  fi
  return $rc
}

fuzz_gate() {
  fuzz_build || return 1
  local targets=() t pids=() rc=0 i
  for t in $(fuzz_targets); do
    targets+=("${t%_fuzzer}")
  done
  # two at a time: the machine has two cores
  for ((i = 0; i < ${#targets[@]}; i += 2)); do
    pids=()
    fuzz_one "${targets[$i]}" & pids+=($!)
    if [ $((i + 1)) -lt ${#targets[@]} ]; then
      fuzz_one "${targets[$((i + 1))]}" & pids+=($!)
    fi
    for p in "${pids[@]}"; do wait "$p" || rc=1; done
  done
  return $rc
}

tsan_gate() {
  CC=gcc cmake -S . -B "$TSAN" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEPI_WERROR=ON -DEPI_SANITIZE=thread \
    -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF -DEPI_BUILD_BENCH=OFF -DEPI_BUILD_TOOLS=OFF > /dev/null || return 1
  cmake --build "$TSAN" -j"$JOBS" --target check_rel_threads check_batch check_rel_batch > /dev/null || return 1
  # ... and the worker threads of epi_fmat_estimate_batch
  ctest --test-dir "$TSAN" --output-on-failure -R '^(rel_threads|check_batch|rel_matrix_batch)'
}

failed=()
if want abi || want silence || want replay; then
  stage build need_build || failed+=(build)
fi
want abi && { stage abi abi_gate || failed+=(abi); }
want silence && { stage silence silence_gate || failed+=(silence); }
want replay && { stage replay replay_gate || failed+=(replay); }
want asan && { stage asan asan_suite || failed+=(asan); }
want matrix && { stage matrix matrix_gate || failed+=(matrix); }
want allocfail && { stage allocfail allocfail_gate || failed+=(allocfail); }
want fuzz && { stage fuzz fuzz_gate || failed+=(fuzz); }
want tsan && { stage tsan tsan_gate || failed+=(tsan); }

echo "=== reliability: total $(( $(date +%s) - t_all )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "=== reliability: FAILED stages: ${failed[*]}"
  exit 1
fi
echo "=== reliability: all gates passed"
