/* SPDX-License-Identifier: BSD-3-Clause */
#define _GNU_SOURCE /* RTLD_NEXT, dladdr, realpath */
#include "lapack_count.h"

#include <dlfcn.h>
#include <lapacke.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

epi_la_counts epi_la_count;
int epi_la_timing;
static unsigned long epi_la_ever;

static const char *const epi_la_names[EPI_LA_NKIND] = { "dsyev", "dsyevd", "dsyevr", "dsygv",
                                                        "dsygvd", "dgesvd", "dgesdd", "dgesv",
                                                        "dsbev", "dpotrf" };

const char *epi_la_kind_name(int kind) { return kind >= 0 && kind < EPI_LA_NKIND ? epi_la_names[kind] : "?"; }

void epi_la_reset(void) { memset(&epi_la_count, 0, sizeof epi_la_count); }

unsigned long epi_la_eig_calls(const epi_la_counts *c)
{
    return c->calls[EPI_LA_DSYEV] + c->calls[EPI_LA_DSYEVD] + c->calls[EPI_LA_DSYEVR] + c->calls[EPI_LA_DSYGV] +
           c->calls[EPI_LA_DSYGVD] + c->calls[EPI_LA_DSBEV];
}

int epi_la_active(void) { return epi_la_ever > 0; }

static void *epi_la_real(const char *name)
{
    void *p = dlsym(RTLD_NEXT, name);
    if (p == NULL) {
        fprintf(stderr, "lapack_count: %s not found behind the wrapper\n", name);
        abort();
    }
    return p;
}

static double epi_la_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void epi_la_note(int kind, lapack_int n)
{
    epi_la_ever++;
    epi_la_count.calls[kind]++;
    epi_la_count.by_order[kind][(n >= 1 && n <= EPI_LA_MAXN) ? n : 0]++;
}

/* One wrapper per entry point: look the real function up once, count,
 * forward (timed only when asked, so that the timing runs pay one
 * increment per call and nothing else). */
#define EPI_LA_FORWARD(kind, order, name, call)                                  \
    do {                                                                         \
        static name##_fn real;                                                   \
        lapack_int r;                                                            \
        double t0 = 0.0;                                                         \
        if (real == NULL)                                                        \
            *(void **)(&real) = epi_la_real(#name);                              \
        epi_la_note(kind, order);                                                \
        if (epi_la_timing)                                                       \
            t0 = epi_la_now();                                                   \
        r = call;                                                                \
        if (epi_la_timing)                                                       \
            epi_la_count.seconds[kind] += epi_la_now() - t0;                     \
        return r;                                                                \
    } while (0)

typedef lapack_int (*LAPACKE_dsyev_work_fn)(int, char, char, lapack_int, double *, lapack_int, double *, double *,
                                            lapack_int);
lapack_int LAPACKE_dsyev_work(int matrix_layout, char jobz, char uplo, lapack_int n, double *a, lapack_int lda,
                              double *w, double *work, lapack_int lwork)
{
    EPI_LA_FORWARD(EPI_LA_DSYEV, n, LAPACKE_dsyev_work, real(matrix_layout, jobz, uplo, n, a, lda, w, work, lwork));
}

typedef lapack_int (*LAPACKE_dsyevd_work_fn)(int, char, char, lapack_int, double *, lapack_int, double *,
                                             double *, lapack_int, lapack_int *, lapack_int);
lapack_int LAPACKE_dsyevd_work(int matrix_layout, char jobz, char uplo, lapack_int n, double *a, lapack_int lda,
                               double *w, double *work, lapack_int lwork, lapack_int *iwork, lapack_int liwork)
{
    EPI_LA_FORWARD(EPI_LA_DSYEVD, n, LAPACKE_dsyevd_work,
                   real(matrix_layout, jobz, uplo, n, a, lda, w, work, lwork, iwork, liwork));
}

typedef lapack_int (*LAPACKE_dsyevr_work_fn)(int, char, char, char, lapack_int, double *, lapack_int, double,
                                             double, lapack_int, lapack_int, double, lapack_int *, double *,
                                             double *, lapack_int, lapack_int *, double *, lapack_int,
                                             lapack_int *, lapack_int);
lapack_int LAPACKE_dsyevr_work(int matrix_layout, char jobz, char range, char uplo, lapack_int n, double *a,
                               lapack_int lda, double vl, double vu, lapack_int il, lapack_int iu, double abstol,
                               lapack_int *m, double *w, double *z, lapack_int ldz, lapack_int *isuppz,
                               double *work, lapack_int lwork, lapack_int *iwork, lapack_int liwork)
{
    EPI_LA_FORWARD(EPI_LA_DSYEVR, n, LAPACKE_dsyevr_work,
                   real(matrix_layout, jobz, range, uplo, n, a, lda, vl, vu, il, iu, abstol, m, w, z, ldz,
                        isuppz, work, lwork, iwork, liwork));
}

typedef lapack_int (*LAPACKE_dsygv_work_fn)(int, lapack_int, char, char, lapack_int, double *, lapack_int,
                                            double *, lapack_int, double *, double *, lapack_int);
lapack_int LAPACKE_dsygv_work(int matrix_layout, lapack_int itype, char jobz, char uplo, lapack_int n, double *a,
                              lapack_int lda, double *b, lapack_int ldb, double *w, double *work, lapack_int lwork)
{
    EPI_LA_FORWARD(EPI_LA_DSYGV, n, LAPACKE_dsygv_work,
                   real(matrix_layout, itype, jobz, uplo, n, a, lda, b, ldb, w, work, lwork));
}

typedef lapack_int (*LAPACKE_dsygvd_work_fn)(int, lapack_int, char, char, lapack_int, double *, lapack_int,
                                             double *, lapack_int, double *, double *, lapack_int, lapack_int *,
                                             lapack_int);
lapack_int LAPACKE_dsygvd_work(int matrix_layout, lapack_int itype, char jobz, char uplo, lapack_int n, double *a,
                               lapack_int lda, double *b, lapack_int ldb, double *w, double *work, lapack_int lwork,
                               lapack_int *iwork, lapack_int liwork)
{
    EPI_LA_FORWARD(EPI_LA_DSYGVD, n, LAPACKE_dsygvd_work,
                   real(matrix_layout, itype, jobz, uplo, n, a, lda, b, ldb, w, work, lwork, iwork, liwork));
}

typedef lapack_int (*LAPACKE_dsbev_work_fn)(int, char, char, lapack_int, lapack_int, double *, lapack_int,
                                            double *, double *, lapack_int, double *);
lapack_int LAPACKE_dsbev_work(int matrix_layout, char jobz, char uplo, lapack_int n, lapack_int kd, double *ab,
                              lapack_int ldab, double *w, double *z, lapack_int ldz, double *work)
{
    EPI_LA_FORWARD(EPI_LA_DSBEV, n, LAPACKE_dsbev_work,
                   real(matrix_layout, jobz, uplo, n, kd, ab, ldab, w, z, ldz, work));
}
typedef lapack_int (*LAPACKE_dpotrf_work_fn)(int, char, lapack_int, double *, lapack_int);
lapack_int LAPACKE_dpotrf_work(int matrix_layout, char uplo, lapack_int n, double *a, lapack_int lda)
{
    EPI_LA_FORWARD(EPI_LA_DPOTRF, n, LAPACKE_dpotrf_work, real(matrix_layout, uplo, n, a, lda));
}
typedef lapack_int (*LAPACKE_dgesvd_work_fn)(int, char, char, lapack_int, lapack_int, double *, lapack_int,
                                             double *, double *, lapack_int, double *, lapack_int, double *,
                                             lapack_int);
lapack_int LAPACKE_dgesvd_work(int matrix_layout, char jobu, char jobvt, lapack_int m, lapack_int n, double *a,
                               lapack_int lda, double *s, double *u, lapack_int ldu, double *vt, lapack_int ldvt,
                               double *work, lapack_int lwork)
{
    EPI_LA_FORWARD(EPI_LA_DGESVD, m, LAPACKE_dgesvd_work,
                   real(matrix_layout, jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork));
}

typedef lapack_int (*LAPACKE_dgesdd_work_fn)(int, char, lapack_int, lapack_int, double *, lapack_int, double *,
                                             double *, lapack_int, double *, lapack_int, double *, lapack_int,
                                             lapack_int *);
lapack_int LAPACKE_dgesdd_work(int matrix_layout, char jobz, lapack_int m, lapack_int n, double *a, lapack_int lda,
                               double *s, double *u, lapack_int ldu, double *vt, lapack_int ldvt, double *work,
                               lapack_int lwork, lapack_int *iwork)
{
    EPI_LA_FORWARD(EPI_LA_DGESDD, m, LAPACKE_dgesdd_work,
                   real(matrix_layout, jobz, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork, iwork));
}

typedef lapack_int (*LAPACKE_dgesv_work_fn)(int, lapack_int, lapack_int, double *, lapack_int, lapack_int *,
                                            double *, lapack_int);
lapack_int LAPACKE_dgesv_work(int matrix_layout, lapack_int n, lapack_int nrhs, double *a, lapack_int lda,
                              lapack_int *ipiv, double *b, lapack_int ldb)
{
    EPI_LA_FORWARD(EPI_LA_DGESV, n, LAPACKE_dgesv_work, real(matrix_layout, n, nrhs, a, lda, ipiv, b, ldb));
}

const char *epi_la_library(char *buf, unsigned long size)
{
    Dl_info info;
    void *sym = dlsym(RTLD_DEFAULT, "dsyev_");
    char path[PATH_MAX];
    if (sym == NULL || dladdr(sym, &info) == 0 || info.dli_fname == NULL) {
        snprintf(buf, size, "?");
        return buf;
    }
    if (realpath(info.dli_fname, path) != NULL)
        snprintf(buf, size, "%s", path);
    else
        snprintf(buf, size, "%s", info.dli_fname);
    return buf;
}

const char *epi_la_blas(char *buf, unsigned long size)
{
    /* OpenBLAS's own queries, looked up at run time: they are not in LAPACKE */
    char *(*get_config)(void);
    int (*get_threads)(void);
    *(void **)(&get_config) = dlsym(RTLD_DEFAULT, "openblas_get_config");
    *(void **)(&get_threads) = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
    if (get_config == NULL || get_threads == NULL)
        snprintf(buf, size, "not OpenBLAS");
    else
        snprintf(buf, size, "%s, %d thread(s)", get_config(), get_threads());
    return buf;
}
