/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * libepipolar - experimental API.
 *
 * Declarations here carry no stability promise (docs/api-stability.md):
 * they may change or disappear in any release, including a patch release.
 * Their symbols live in the version node LIBEPIPOLAR_EXPERIMENTAL of
 * src/libepipolar.map, which abi/check.sh does not compare. A program opts
 * in by defining EPI_EXPERIMENTAL before including this header.
 *
 * There are no experimental functions at present.
 */
#ifndef EPIPOLAR_EXPERIMENTAL_H
#define EPIPOLAR_EXPERIMENTAL_H

#ifndef EPI_EXPERIMENTAL
#  error "epipolar_experimental.h: define EPI_EXPERIMENTAL to use the experimental API (docs/api-stability.md)"
#endif

#include "epipolar.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif /* EPIPOLAR_EXPERIMENTAL_H */
