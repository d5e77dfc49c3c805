/* SPDX-License-Identifier: BSD-3-Clause */
/* bench/speed's section on minimal solvers (speed_minimal.c). */
#ifndef EPI_BENCH_SPEED_MINIMAL_H
#define EPI_BENCH_SPEED_MINIMAL_H

/** Print "## Minimal solvers": microseconds per epi_five_point and per
 *  epi_seven_point call and, when use_cv, per OpenCV five-point solve. */
void epi_bench_minimal_section(int rounds, int use_cv);

#endif
