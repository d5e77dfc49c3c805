/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Shared helpers of the fuzz targets: a data producer that takes choices
 * (method, parameters, flags) from the END of the input and bulk data (raw
 * doubles) from the FRONT, so that mutating the payload does not shift the
 * choices and vice versa; property assertions that always abort; the
 * documented status sets used to check every returned status.
 *
 * Used by the libFuzzer targets and by the standalone replay driver alike;
 * fuzz/make_seeds.c writes inputs in the same layout (epi_fz_put_*).
 */
#ifndef EPI_FUZZ_INPUT_H
#define EPI_FUZZ_INPUT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "epipolar.h"

/* A violated property is a finding: print where and abort, so that both
 * libFuzzer and the replay driver report it as a crash. */
#define EPI_FZ_ASSERT(cond, ...)                                                             \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "%s:%d: property violated: %s: ", __FILE__, __LINE__, #cond);   \
            fprintf(stderr, __VA_ARGS__);                                                    \
            fprintf(stderr, "\n");                                                           \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

typedef struct epi_fz {
    const uint8_t *data;
    size_t size; /* bytes not yet consumed: data[0 .. size) */
} epi_fz;

static inline void epi_fz_init(epi_fz *p, const uint8_t *data, size_t size)
{
    p->data = data;
    p->size = size;
}

/** An integer in [lo, hi] from the tail (as few bytes as the range needs;
 *  lo when the input is exhausted). */
static inline uint32_t epi_fz_range(epi_fz *p, uint32_t lo, uint32_t hi)
{
    uint64_t range = (uint64_t)hi - lo, acc = 0;
    uint32_t used = 0;
    if (range == 0)
        return lo;
    while (p->size > 0 && (range >> (8 * used)) != 0 && used < 4) {
        acc = (acc << 8) | p->data[p->size - 1];
        p->size--;
        used++;
    }
    return lo + (uint32_t)(acc % (range + 1));
}

/** 8 raw bytes from the tail as a double (0 when fewer remain). */
static inline double epi_fz_tail_double(epi_fz *p)
{
    double v = 0.0;
    if (p->size >= 8) {
        memcpy(&v, p->data + p->size - 8, 8);
        p->size -= 8;
    }
    return v;
}

/** 8 raw bytes from the front as a double (0 when fewer remain). */
static inline double epi_fz_front_double(epi_fz *p)
{
    double v = 0.0;
    if (p->size >= 8) {
        memcpy(&v, p->data, 8);
        p->data += 8;
        p->size -= 8;
    }
    return v;
}

/* ------------------------------------------------------------ writing seeds */

/* A seed is built as: payload (front) then the tail choices in REVERSE
 * order of consumption, each as the bytes epi_fz_range would read. */
typedef struct epi_fz_out {
    uint8_t buf[65536];
    size_t size;
    uint8_t tail[256];
    size_t tail_size; /* tail[0] is consumed first, i.e. written last */
} epi_fz_out;

static inline void epi_fz_put_double(epi_fz_out *o, double v)
{
    if (o->size + 8 <= sizeof o->buf) {
        memcpy(o->buf + o->size, &v, 8);
        o->size += 8;
    }
}

/** Record the choice value in [lo, hi] the way epi_fz_range reads it. */
static inline void epi_fz_put_range(epi_fz_out *o, uint32_t lo, uint32_t hi, uint32_t value)
{
    uint64_t range = (uint64_t)hi - lo, v = (uint64_t)value - lo;
    uint32_t used = 0, k;
    uint8_t bytes[4];
    if (range == 0)
        return;
    while ((range >> (8 * used)) != 0 && used < 4)
        used++;
    /* epi_fz_range reads big-endian from the end backwards: the first byte
     * it reads is the most significant */
    for (k = 0; k < used; k++)
        bytes[k] = (uint8_t)(v >> (8 * (used - 1 - k)));
    for (k = 0; k < used && o->tail_size < sizeof o->tail; k++)
        o->tail[o->tail_size++] = bytes[k];
}

static inline void epi_fz_put_tail_double(epi_fz_out *o, double v)
{
    uint8_t b[8];
    int k;
    memcpy(b, &v, 8);
    /* epi_fz_tail_double takes the last 8 bytes in memory order */
    for (k = 7; k >= 0 && o->tail_size < sizeof o->tail; k--)
        o->tail[o->tail_size++] = b[k];
}

/** Write payload + tail to @p path. @return 0 or -1. */
static inline int epi_fz_write(const epi_fz_out *o, const char *path)
{
    FILE *f = fopen(path, "wb");
    size_t k;
    if (f == NULL)
        return -1;
    fwrite(o->buf, 1, o->size, f);
    for (k = o->tail_size; k > 0; k--)
        fputc(o->tail[k - 1], f);
    return fclose(f) == 0 ? 0 : -1;
}

/* ------------------------------------------------------------ properties */

/** 1 if s is one of the @p count statuses in @p set. */
static inline int epi_fz_status_in(epi_status s, const epi_status *set, size_t count)
{
    size_t k;
    for (k = 0; k < count; k++)
        if (set[k] == s)
            return 1;
    return 0;
}

#define EPI_FZ_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/** The message of a handle must be a terminated string of the fixed size. */
static inline int epi_fz_message_ok(const char *m)
{
    return m != NULL && memchr(m, '\0', 256) != NULL;
}

static inline int epi_fz_all_finite(const double *v, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (!isfinite(v[k]))
            return 0;
    return 1;
}

/** Properties every returned F must have: finite, unit Frobenius norm,
 *  det F ~ 0 (rank <= 2; det = s1 s2 s3 <= s3 for unit norm), and the
 *  documented sign (the entry of largest magnitude is positive). */
static inline void epi_fz_check_F(const double F[9])
{
    double nrm = 0.0, det, big = 0.0;
    int k;
    EPI_FZ_ASSERT(epi_fz_all_finite(F, 9), "F has a non-finite entry");
    for (k = 0; k < 9; k++) {
        nrm += F[k] * F[k];
        if (fabs(F[k]) > fabs(big))
            big = F[k];
    }
    EPI_FZ_ASSERT(fabs(sqrt(nrm) - 1.0) <= 1e-12, "|F| = %.17g", sqrt(nrm));
    det = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
          F[2] * (F[3] * F[7] - F[4] * F[6]);
    EPI_FZ_ASSERT(fabs(det) <= 1e-12, "det F = %.17g", det);
    EPI_FZ_ASSERT(big > 0.0, "largest entry %.17g is not positive", big);
}

static inline int epi_fz_same_bits(const double *a, const double *b, size_t n)
{
    if (n == 0) /* memcmp must not see NULL, even for 0 bytes */
        return 1;
    return memcmp(a, b, n * sizeof(double)) == 0;
}

/* A recognisable sentinel for untouched outputs (a signalling-free NaN
 * payload would compare unequal to itself; compare bits instead). */
#define EPI_FZ_SENTINEL (-12345.678)

static inline void epi_fz_fill(double *v, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++)
        v[k] = EPI_FZ_SENTINEL;
}

static inline int epi_fz_untouched(const double *v, size_t n)
{
    const double s = EPI_FZ_SENTINEL;
    size_t k;
    for (k = 0; k < n; k++)
        if (memcmp(&v[k], &s, sizeof s) != 0)
            return 0;
    return 1;
}

#endif /* EPI_FUZZ_INPUT_H */
