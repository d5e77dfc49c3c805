/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Counting wrappers for the LAPACKE entry points, defined in the speed
 * executable. The shared library's calls to liblapacke bind to these first
 * (ELF symbol interposition: the executable comes first in the global
 * lookup scope); each wrapper counts and forwards to the real function found
 * with dlsym(RTLD_NEXT). Counters are process-global: the benchmark is
 * single-threaded.
 */
#ifndef EPI_BENCH_LAPACK_COUNT_H
#define EPI_BENCH_LAPACK_COUNT_H

enum {
    EPI_LA_DSYEV, EPI_LA_DSYEVD, EPI_LA_DSYEVR, EPI_LA_DSYGV, EPI_LA_DSYGVD,
    EPI_LA_DGESVD, EPI_LA_DGESDD, EPI_LA_DGESV, EPI_LA_DSBEV, EPI_LA_DPOTRF, EPI_LA_NKIND
};
#define EPI_LA_MAXN 16 /* orders above are counted in bucket 0 */

typedef struct epi_la_counts {
    unsigned long calls[EPI_LA_NKIND];
    unsigned long by_order[EPI_LA_NKIND][EPI_LA_MAXN + 1]; /* by matrix order n (rows for gesvd) */
    double seconds[EPI_LA_NKIND];                          /* only while epi_la_timing is set */
} epi_la_counts;

extern epi_la_counts epi_la_count;
extern int epi_la_timing;

void epi_la_reset(void);
const char *epi_la_kind_name(int kind);
/** Total calls of the eigen-solvers (dsyev*, dsygv*). */
unsigned long epi_la_eig_calls(const epi_la_counts *c);
/** The file of the LAPACK that dsyev_ resolves to (after symlinks), or "?". */
const char *epi_la_library(char *buf, unsigned long size);
/** "OpenBLAS <config>, <n> thread(s)" when OpenBLAS is loaded, else "not OpenBLAS". */
const char *epi_la_blas(char *buf, unsigned long size);
/** 1 if the wrappers have seen at least one call since the start. */
int epi_la_active(void);

#endif
