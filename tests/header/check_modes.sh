#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: check_modes.sh INCLUDE_DIR WORK_DIR
#
# include/epipolar.h compiles, warnings as errors, in every language mode a
# C or C++ caller may use: C89 (-std=c89 -pedantic: no // comments, no
# stdint types, size_t from <stddef.h>), C99, C11, C++98 and C++17, with
# gcc, clang, g++ and clang++ (a compiler that is absent is skipped and
# named). The translation unit calls every public function, so each
# declaration is checked against a caller in that mode; it is compiled and
# linked against nothing (-c only). Exit 77 when no compiler is found.
set -eu
inc=$1 work=$2
mkdir -p "$work"
hdr="$inc/epipolar.h"

status=0
# the header itself: what C89 and small toolchains may lack
if grep -n '//' "$hdr" | grep -v 'http' ; then
  echo "FAIL: // comments in $hdr (not C89)"; status=1
fi
if grep -nE 'stdint\.h|inttypes\.h|\b(u?int(8|16|32|64)_t|u?intptr_t|long long|_Bool|bool)\b' "$hdr"; then
  echo "FAIL: $hdr uses a type a C89 caller may not have"; status=1
fi

# one caller of every EPI_API function, in C89 (declarations first, no //)
src_c="$work/caller.c"
{
  echo '#include "epipolar.h"'
  echo 'static void *my_alloc(void *user, size_t size) { (void)user; (void)size; return 0; }'
  echo 'static void my_free(void *user, void *ptr) { (void)user; (void)ptr; }'
  echo 'int epi_modes_caller(void);'
  echo 'int epi_modes_caller(void)'
  echo '{'
  echo '    double d[81], F[27], E[90]; unsigned char m[8]; int c = 0, k = 0; size_t n = 8, off[2] = {0, 8};'
  echo '    const char *cs = 0; epi_status st[1];'
  echo '    epi_emat *em = epi_emat_create();'
  echo '    epi_hmat *hm = epi_hmat_create();'
  echo '    epi_fmat *e = epi_fmat_create_with_allocator(my_alloc, my_free, 0);'
  echo '    epi_recon *r = epi_recon_create_with_allocator(my_alloc, my_free, 0);'
  echo '    epi_status s = epi_fmat_estimate(e, d, d, n, F);'
  echo '    s += epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS);'
  echo '    s += epi_fmat_get_param(e, EPI_FMAT_ROBUST, d);'
  echo '    s += epi_fmat_param_bounds(EPI_FMAT_TOL, d, d + 1);'
  echo '    s += epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, d);'
  echo '    s += epi_fmat_covariance(e, d);'
  echo '    s += epi_fmat_inliers(e, m, n);'
  echo '    s += epi_fmat_reserve(e, n);'
  echo '    s += (int)epi_fmat_memory_bound(n) + (int)epi_recon_memory_bound(n);'
  echo '    s += epi_kcr_bound(d, d, n, F, 1.0, d);'
  echo '    s += epi_sampson_errors(F, d, d, n, d);'
  echo '    s += epi_seven_point(d, d, F, &c);'
  echo '    s += epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_AUTO);'
  echo '    s += epi_recon_get_param(r, EPI_RECON_F1, d);'
  echo '    s += epi_recon_param_bounds(EPI_RECON_F2, d, d + 1);'
  echo '    s += epi_recon_set_principal_points(r, d, d + 2);'
  echo '    s += epi_recon_set_image_size(r, 640.0, 480.0);'
  echo '    s += epi_recon_get_principal_points(r, d, d + 2);'
  echo '    s += epi_recon_set_world_frame(r, d, d + 9);'
  echo '    s += epi_recon_reserve(r, n);'
  echo '    s += epi_recon_run(r, d, d, n);'
  echo '    s += epi_recon_get_info(r, EPI_RECON_INFO_F1, d);'
  echo '    s += epi_recon_fundamental(r, d);'
  echo '    s += epi_recon_pose(r, d, d + 9);'
  echo '    s += epi_recon_points(r, d, n);'
  echo '    s += epi_recon_corrected_points(r, d, d + 16, n);'
  echo '    s += epi_recon_errors(r, d, n);'
  echo '    s += epi_recon_in_front(r, m, n);'
  echo '    s += epi_recon_inliers(r, m, n);'
  echo '    s += epi_focal_free(F, d, d + 2, 0, d, d + 2);'
  echo '    s += epi_focal_equalised(F, d, d + 2, 0, d, d + 1);'
  echo '    s += epi_focal_fixed(F, d, d + 2, 0, d, d + 1);'
  echo '    s += epi_motion_from_fmat(F, d, d + 2, d + 4, d, d, n, d, d + 9);'
  echo '    s += epi_triangulate_optimal(F, d, d, n, d, d, d, d);'
  echo '    s += epi_triangulate_points(d, d + 9, d + 12, d + 14, d + 16, d, d, n, d, m);'
  echo '    s += epi_fundamental_from_pose(d, d + 9, d + 12, d + 14, d + 16, F);'
  echo '    c += epi_version_number() + EPI_VERSION_NUMBER;'
  echo '    c += (epi_status_message(s)[0] + epi_version_string()[0] + epi_fmat_last_message(e)[0] +'
  echo '          epi_recon_last_message(r)[0]);'
  echo '    epi_recon_free(r);'
  echo '    epi_fmat_free(e);'
  echo '    epi_fmat_free(epi_fmat_create());'
  echo '    s += epi_emat_set_param(em, EPI_EMAT_ROBUST, EPI_EMAT_ROBUST_NONE);'
  echo '    s += epi_emat_get_param(em, EPI_EMAT_ROBUST, d);'
  echo '    s += epi_emat_param_bounds(EPI_EMAT_ROBUST_THRESHOLD, d, d + 1);'
  echo '    s += epi_emat_param_key(0, &k) + (int)epi_emat_param_count();'
  echo '    s += epi_emat_param_info(EPI_EMAT_ROBUST, &cs, &k, d, d, d, &cs);'
  echo '    s += epi_emat_param_choice(EPI_EMAT_ROBUST, 0, &cs, d, &cs);'
  echo '    s += epi_emat_estimate(em, d, d, n, d, d + 9, F);'
  echo '    s += epi_emat_get_info(em, EPI_EMAT_INFO_RESIDUAL, d);'
  echo '    s += epi_emat_pose(em, d, d + 9);'
  echo '    s += epi_emat_inliers(em, m, n);'
  echo '    s += epi_emat_covariance(em, d);'
  echo '    s += epi_emat_kcr_bound(d, d, n, d, d + 9, d + 18, d + 27, 1.0, d + 36);'
  echo '    s += epi_five_point(d, d + 10, E, &k);'
  echo '    s += epi_hmat_set_param(hm, EPI_HMAT_METHOD, EPI_HMAT_METHOD_DLT);'
  echo '    s += epi_hmat_get_param(hm, EPI_HMAT_METHOD, d);'
  echo '    s += epi_hmat_param_bounds(EPI_HMAT_METHOD, d, d + 1);'
  echo '    s += epi_hmat_param_key(0, &k) + (int)epi_hmat_param_count();'
  echo '    s += epi_hmat_param_info(EPI_HMAT_METHOD, &cs, &k, d, d, d, &cs);'
  echo '    s += epi_hmat_param_choice(EPI_HMAT_METHOD, 0, &cs, d, &cs);'
  echo '    s += epi_hmat_estimate(hm, d, d, n, F);'
  echo '    s += epi_hmat_get_info(hm, EPI_HMAT_INFO_RESIDUAL, d);'
  echo '    s += epi_hmat_covariance(hm, d);'
  echo '    s += epi_hmat_inliers(hm, m, n);'
  echo '    s += epi_hmat_kcr_bound(d, d, n, F, 1.0, d);'
  echo '    s += epi_hmat_decompose(F, d, d + 9, d, d, n, E, E + 18, E + 24, &k);'
  echo '    s += epi_hmat_rotation(F, d, d + 9, E);'
  echo '    s += epi_hmat_rotation_focal(d, d, n, d, d, d + 1, E);'
  echo '    s += epi_hmat_fit_rotation(d, d, n, d, d + 9, E);'
  echo '    s += epi_model_select(d, d, n, F, 7, F, 1.0, &k, E);'
  echo '    s += epi_emat_reserve(em, n) + epi_hmat_reserve(hm, n);'
  echo '    s += (int)epi_emat_memory_bound(n) + (int)epi_hmat_memory_bound(n);'
  echo '    epi_emat_free(epi_emat_create_with_allocator(my_alloc, my_free, 0));'
  echo '    epi_hmat_free(epi_hmat_create_with_allocator(my_alloc, my_free, 0));'
  echo '    s += epi_fmat_param_key(0, &k) + (int)epi_fmat_param_count();'
  echo '    s += epi_fmat_param_info(EPI_FMAT_METHOD, &cs, &k, d, d, d, &cs);'
  echo '    s += epi_fmat_param_choice(EPI_FMAT_METHOD, 0, &cs, d, &cs);'
  echo '    s += epi_fmat_estimate_batch(e, d, d, off, 1, 1, F, st, m, d);'
  echo '    s += epi_recon_param_key(0, &k) + (int)epi_recon_param_count();'
  echo '    s += epi_recon_param_info(EPI_RECON_F1, &cs, &k, d, d, d, &cs);'
  echo '    s += epi_recon_param_choice(EPI_RECON_FOCAL_METHOD, 0, &cs, d, &cs);'
  echo '    s += epi_recon_set_cameras(r, d, d + 9);'
  echo '    c += epi_status_name(s)[0] + epi_emat_last_message(em)[0] + epi_hmat_last_message(hm)[0];'
  echo '    epi_hmat_free(hm);'
  echo '    epi_emat_free(em);'
  echo '    epi_recon_free(epi_recon_create());'
  echo '    return s + c;'
  echo '}'
} > "$src_c"
cp "$src_c" "$work/caller.cpp"

# every EPI_API function is called (a new one must be added above)
missing=$(grep -oE 'EPI_API [^(]*[ *](epi_[a-z0-9_]+)\(' "$hdr" | sed -E 's/.*[ *](epi_[a-z0-9_]+)\($/\1/' | sort -u |
          while read -r f; do grep -q "$f(" "$src_c" || echo "$f"; done | tr '\n' ' ')
if [ -n "$missing" ]; then
  echo "FAIL: the caller does not call: $missing (add them to tests/header/check_modes.sh)"; status=1
fi

warn="-Wall -Wextra -pedantic -Werror"
ran=0
for cc in gcc clang g++ clang++; do
  if ! command -v "$cc" >/dev/null 2>&1; then
    echo "skip: $cc not found"
    continue
  fi
  case "$cc" in
    *++) modes="c++98 c++17" src="$work/caller.cpp" extra="" ;;
    *)   modes="c89 c99 c11" src="$src_c" extra="-Wstrict-prototypes -Wmissing-prototypes" ;;
  esac
  for std in $modes; do
    # shellcheck disable=SC2086
    if "$cc" -std="$std" $warn $extra -I"$inc" -c "$src" -o "$work/caller-$cc-$std.o" 2> "$work/err"; then
      echo "ok:   $cc -std=$std $warn"
      ran=$((ran + 1))
    else
      echo "FAIL: $cc -std=$std $warn"; sed 's/^/  /' "$work/err"; status=1
    fi
  done
done
if [ "$ran" -eq 0 ] && [ "$status" -eq 0 ]; then
  echo "no compiler found: skipped"; exit 77
fi
exit $status
