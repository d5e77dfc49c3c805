/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * What batch.c needs from the epi_fmat handle (fmat_handle.c) without
 * seeing its layout.
 */
#ifndef EPI_FMAT_BATCH_H
#define EPI_FMAT_BATCH_H

#include "../internal.h"

/** A new handle with the parameters of @p est and no result; it and
 *  everything it allocates come from @p a. NULL when out of memory. */
epi_fmat *epi__fmat_clone(const epi_fmat *est, const epi__allocator *a);
/** The allocator of @p est. */
const epi__allocator *epi__fmat_allocator(const epi_fmat *est);
/** Drop the result of @p est, clear its message and return it. */
epi__msg *epi__fmat_reset(epi_fmat *est);

#endif /* EPI_FMAT_BATCH_H */
