/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The library's small LAPACK calls (9x9 and smaller) must not use a BLAS
 * thread pool: the work runs in the calling thread only. Measured as the
 * CPU time of the whole process against that of the calling thread over
 * many estimates (LS, TAUBIN, EFNS, GOLD_STANDARD at N = 100): a pool that
 * takes part, or whose workers spin while waiting, adds process time that
 * the calling thread does not see. Prints which BLAS/LAPACK is loaded and,
 * for comparison, the same ratio for a plain 9x9 dsyev (not asserted: it
 * depends on the BLAS build; OpenBLAS 0.3.21's pthreads build runs dsyev's
 * dsymv calls on its pool).
 *
 * Usage: lapack_threads [--expect-openblas]  (exit 77 when OpenBLAS was
 * expected but is not the loaded BLAS)
 */
#define _GNU_SOURCE /* dladdr, RTLD_DEFAULT */
#include <dlfcn.h>
#include <lapacke.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "synth.h"

static double cpu(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The OpenBLAS query functions are looked up at run time: they are not in LAPACKE */
static int openblas_threads(char *config, size_t size)
{
    char *(*get_config)(void);
    int (*get_threads)(void);
    *(void **)(&get_config) = dlsym(RTLD_DEFAULT, "openblas_get_config");
    *(void **)(&get_threads) = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
    if (get_config == NULL || get_threads == NULL) {
        snprintf(config, size, "not OpenBLAS");
        return 0;
    }
    snprintf(config, size, "%s", get_config());
    return get_threads();
}

int main(int argc, char **argv)
{
    static const int methods[4] = { EPI_FMAT_METHOD_LS, EPI_FMAT_METHOD_TAUBIN, EPI_FMAT_METHOD_EFNS,
                                    EPI_FMAT_METHOD_GOLD_STANDARD };
    epi_synth_scene sc;
    epi_synth_rng r;
    double x1[2 * 512], x2[2 * 512], F[9], p0, t0, p1, t1, ratio, ctrl;
    char config[256], path[1024] = "?";
    Dl_info info;
    void *sym = dlsym(RTLD_DEFAULT, "dsbev_");
    int expect_openblas = argc > 1 && strcmp(argv[1], "--expect-openblas") == 0;
    int threads = openblas_threads(config, sizeof config), k, m, failures = 0;
    epi_fmat *h;

    if (sym != NULL && dladdr(sym, &info) != 0 && info.dli_fname != NULL)
        snprintf(path, sizeof path, "%s", info.dli_fname);
    printf("LAPACK: %s; BLAS: %s", path, config);
    if (threads > 0)
        printf(", %d thread(s)", threads);
    printf("\n");
    if (expect_openblas && threads == 0) {
        printf("OpenBLAS is not the loaded BLAS: skipped\n");
        return 77;
    }
    h = epi_fmat_create(); /* after the skip: LeakSanitizer checks the skipped run too */
    if (h == NULL)
        return 1;
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, 1200.0);
    epi_synth_seed(&r, 19);
    epi_synth_noisy(&sc, &r, 1.0, x1, x2);

    p0 = cpu(CLOCK_PROCESS_CPUTIME_ID);
    t0 = cpu(CLOCK_THREAD_CPUTIME_ID);
    for (k = 0; k < 100; k++)
        for (m = 0; m < 4; m++)
            if (epi_fmat_set_param(h, EPI_FMAT_METHOD, methods[m]) != EPI_OK ||
                epi_fmat_estimate(h, x1, x2, sc.n, F) < 0)
                failures++;
    t1 = cpu(CLOCK_THREAD_CPUTIME_ID);
    p1 = cpu(CLOCK_PROCESS_CPUTIME_ID);
    epi_fmat_free(h);
    ratio = (p1 - p0) / (t1 - t0);
    printf("400 estimates: calling thread %.1f ms CPU, whole process %.1f ms CPU: ratio %.3f\n", 1e3 * (t1 - t0),
           1e3 * (p1 - p0), ratio);

    { /* the control: dsyev on a 9x9 matrix in the same process */
        double A[81], a[81], w[9], work[34 * 9];
        int i, j;
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                A[9 * i + j] = (i == j ? 10.0 : 0.0) + 1.0 / (1.0 + i + j);
        p0 = cpu(CLOCK_PROCESS_CPUTIME_ID);
        t0 = cpu(CLOCK_THREAD_CPUTIME_ID);
        for (k = 0; k < 2000; k++) {
            memcpy(a, A, sizeof a);
            LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', 9, a, 9, w, work, 34 * 9);
        }
        t1 = cpu(CLOCK_THREAD_CPUTIME_ID);
        p1 = cpu(CLOCK_PROCESS_CPUTIME_ID);
        ctrl = (p1 - p0) / (t1 - t0);
        printf("control, 2000 x dsyev 9x9 called directly: %.2f us per call in the calling thread, ratio %.3f\n",
               1e6 * (t1 - t0) / 2000.0, ctrl);
    }
    if (failures > 0) {
        printf("FAIL: %d estimates failed\n", failures);
        return 1;
    }
    /* 10 % and 2 ms of slack for the clock reads and the process's other
     * (idle) threads; a pool that works or spins doubles the ratio */
    if ((p1 - p0 >= 0.0) && ratio > 1.10 && (ratio - 1.0) * (t1 - t0) > 0.002) {
        printf("FAIL: the estimates used CPU time outside the calling thread (ratio %.3f)\n", ratio);
        return 1;
    }
    printf("ok: the library's LAPACK calls ran in the calling thread\n");
    return 0;
}
