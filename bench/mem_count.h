/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Heap accounting for bench/speed: malloc, calloc, realloc and free are
 * defined in the executable (so the shared library's calls land here) and
 * forwarded to glibc's __libc_* implementations. Only calls made between
 * epi_mem_begin() and epi_mem_end() are counted. Linux/glibc only; not built
 * with sanitizers (they own malloc).
 */
#ifndef EPI_BENCH_MEM_COUNT_H
#define EPI_BENCH_MEM_COUNT_H

#include <stddef.h>

typedef struct epi_mem_stats {
    size_t allocations; /* malloc/calloc/realloc calls that returned memory */
    size_t bytes;       /* total usable bytes they returned */
    size_t peak;        /* largest (allocated - freed) inside the window, bytes */
} epi_mem_stats;

void epi_mem_begin(void);
void epi_mem_end(epi_mem_stats *out);

#endif
