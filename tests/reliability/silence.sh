#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: silence.sh LIBRARY.so LIBRARY.a CONTROL_EXE INSTRUMENTED [TESTING]
#
# The library must be silent and must never end the process:
#  1. libepipolar.so imports none of the functions that print, exit or
#     abort (deny list), and nothing outside an allow list at all: libm,
#     memory and string functions, vsnprintf (messages go into the handle),
#     the pthread calls of epi_fmat_estimate_batch (create, join, mutex),
#     malloc/free, and the LAPACKE *_work routines;
#  2. it calls LAPACK only through the *_work entry points (they neither
#     allocate nor print; the high-level LAPACKE_* ones allocate and report
#     errors through LAPACKE_xerbla, which prints);
#  3. malloc/calloc/realloc/free are referenced by src/core/alloc.c only:
#     every allocation goes through the one internal allocator;
#  4. the library has no writable global or static data (.data, .bss and
#     their thread-local forms; .data.rel.ro is read-only after relocation):
#     there is no global mutable state (EPI_TESTING builds may hold the
#     failure injector's thread-local epi__t_* counters);
#  5. the same scan finds fprintf/exit in CONTROL_EXE (a Check test, which
#     prints): the scan itself works.
# Instrumented builds (sanitizers, coverage) import their runtimes and are
# skipped (exit 77): the check is for the library as shipped.
set -eu
so=$1 archive=$2 control=$3 instrumented=${4:-0} testing=${5:-0}
if [ "$instrumented" = 1 ]; then
  echo "instrumented build: skipped (run in the normal build)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

deny='^(printf|vprintf|fprintf|vfprintf|dprintf|vdprintf|puts|fputs|putc|fputc|putchar|putchar_unlocked|fwrite|perror|psignal|err|errx|warn|warnx|error|syslog|vsyslog|write|writev|abort|exit|_exit|_Exit|quick_exit|atexit|at_quick_exit|raise|kill|signal|sigaction|longjmp|siglongjmp|__assert_fail|__assert_perror_fail|__stack_chk_fail|__fortify_fail|__printf_chk|__fprintf_chk|__vprintf_chk|__vfprintf_chk|__dprintf_chk|__puts_chk|stdout|stderr|stdin|fopen|fopen64|freopen|fclose|fflush|getenv|setenv|system|popen|xerbla_|LAPACKE_xerbla)$'
allow='^(LAPACKE_[a-z0-9]+_work|pthread_create|pthread_join|pthread_mutex_init|pthread_mutex_destroy|pthread_mutex_lock|pthread_mutex_unlock|malloc|free|calloc|realloc|memset|memcpy|memmove|memcmp|bcmp|memchr|strlen|strnlen|strcmp|strncmp|strchr|strrchr|strncpy|vsnprintf|snprintf|__vsnprintf_chk|__snprintf_chk|__memcpy_chk|__memset_chk|__memmove_chk|sqrt|cbrt|hypot|pow|exp|exp2|expm1|log|log2|log10|log1p|sin|cos|tan|sincos|asin|acos|atan|atan2|sinh|cosh|tanh|fabs|floor|ceil|round|lround|trunc|fmod|remainder|copysign|nextafter|frexp|ldexp|scalbn|fmin|fmax|fma|__isnan|__isinf|__finite|__fpclassify|__signbit)$'
# weak references (w) belong to the toolchain's start-up code
nm -D --undefined-only "$so" | awk '$1 == "U" {print $2}' | sed 's/@.*//' | sort -u > "$tmp/imports"
grep -E "$deny" "$tmp/imports" > "$tmp/denied" || true
grep -Ev "$allow" "$tmp/imports" > "$tmp/unknown" || true
if [ -s "$tmp/denied" ]; then
  echo "FAIL: $so imports functions that print, exit or abort:"; sed 's/^/  /' "$tmp/denied"; status=1
fi
if [ -s "$tmp/unknown" ]; then
  echo "FAIL: $so imports functions outside the allow list (extend it only for silent functions):"
  sed 's/^/  /' "$tmp/unknown"; status=1
fi
grep '^LAPACKE_' "$tmp/imports" | grep -v '_work$' > "$tmp/lapacke_high" || true
if [ -s "$tmp/lapacke_high" ]; then
  echo "FAIL: high-level LAPACKE routines (they allocate and may print):"; sed 's/^/  /' "$tmp/lapacke_high"
  status=1
fi

# members of the static library that reference an allocation function
nm -A --undefined-only "$archive" 2>/dev/null | awk '{print $1, $NF}' \
  | grep -E ' (malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|strdup|strndup)$' \
  | sed -E 's/^[^:]*:([^:]*):.* /\1 /' | awk '{print $1}' | sort -u > "$tmp/allocators"
if grep -v '^alloc\.c\.o$' "$tmp/allocators" > "$tmp/bad_alloc"; then
  echo "FAIL: allocation outside src/core/alloc.c:"; sed 's/^/  /' "$tmp/bad_alloc"; status=1
fi
if ! grep -q '^alloc\.c\.o$' "$tmp/allocators"; then
  echo "FAIL: the allocation scan found no allocator at all (alloc.c.o); the scan is broken"; status=1
fi

# writable data: symbols in .data/.bss/.tdata/.tbss (not .data.rel.ro), and COMMON
objdump -t "$archive" | awk 'NF >= 5 && ($4 ~ /^\.(data|bss|tdata|tbss)/ || $4 == "*COM*") && $4 !~ /^\.data\.rel\.ro/ {print $4, $NF}' \
  | grep -v ' \.' > "$tmp/writable" || true
if [ "$testing" = 1 ]; then
  grep -v ' epi__t_' "$tmp/writable" > "$tmp/writable2" || true
  mv "$tmp/writable2" "$tmp/writable"
fi
if [ -s "$tmp/writable" ]; then
  echo "FAIL: writable global or static data (global mutable state):"; sed 's/^/  /' "$tmp/writable"; status=1
fi

# the scan detects what it must reject
nm -D --undefined-only "$control" | awk '$1 == "U" {print $2}' | sed 's/@.*//' | grep -Eq "$deny" || {
  echo "FAIL: the deny list finds nothing in $control, which prints: the scan is broken"; status=1; }

if [ "$status" -eq 0 ]; then
  echo "silence: $(wc -l < "$tmp/imports") imports, all allowed; LAPACKE *_work only; allocation only in alloc.c;"
  echo "         no writable static data"
  sed 's/^/  /' "$tmp/imports"
fi
exit $status
