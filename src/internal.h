/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Internal declarations shared between the library's source files.
 * Never installed. Everything here is hidden by -fvisibility=hidden; names
 * are epi__<module>_<verb> (double underscore: not public API).
 */
#ifndef EPI_INTERNAL_H
#define EPI_INTERNAL_H

#include <stddef.h>
#include "epipolar.h"

#if defined(__GNUC__)
#  define EPI__PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#  define EPI__UNUSED __attribute__((unused))
#else
#  define EPI__PRINTF(fmt, args)
#  define EPI__UNUSED
#endif

/* ---------------------------------------------------------------------
 * Messages: a fixed buffer inside each handle, so that reporting
 * out-of-memory can never itself fail.
 * --------------------------------------------------------------------- */

#define EPI__MSG_SIZE 256
typedef struct epi__msg {
    char text[EPI__MSG_SIZE];
} epi__msg;

/** Write a formatted message (NULL msg allowed) and return @p code. */
epi_status epi__fail(epi__msg *msg, epi_status code, const char *fmt, ...) EPI__PRINTF(3, 4);
/** Clear the message. */
void epi__msg_clear(epi__msg *msg);

#define EPI_FAIL_IF(cond, msg, code, ...) \
    do { if (cond) return epi__fail((msg), (code), __VA_ARGS__); } while (0)
#define EPI_TRY(expr) \
    do { epi_status epi__s_ = (expr); if (epi__s_ < 0) return epi__s_; } while (0)

/* ---------------------------------------------------------------------
 * Allocation: every allocation of the library goes through these, with the
 * allocator of the handle that asks. Test builds inject failures here.
 * --------------------------------------------------------------------- */

typedef struct epi__allocator {
    void *(*alloc)(void *ctx, size_t size);
    void (*release)(void *ctx, void *ptr);
    void *ctx;
} epi__allocator;

/** The allocator that uses malloc/free. */
extern const epi__allocator epi__default_allocator;
/** Allocate count * size bytes; NULL on overflow or failure. */
void *epi__alloc_array(const epi__allocator *a, size_t count, size_t size);
void epi__release(const epi__allocator *a, void *ptr);

/** Fill @p out with the caller's allocator of a *_create_with_allocator
 *  call. @return EPI_E_INVALID_ARG when alloc_fn or free_fn is NULL. */
epi_status epi__allocator_make(epi__allocator *out, void *(*alloc_fn)(void *user, size_t size),
                               void (*free_fn)(void *user, void *ptr), void *user);

/* ---------------------------------------------------------------------
 * Workspace: scratch memory a handle keeps between calls (workspace.c).
 * A call reserves what it needs first (one allocation from the handle's
 * allocator, only when the workspace must grow), then takes its buffers
 * from epi__ws_allocator(): slices of the workspace, returned in reverse
 * order (LIFO), so that steady-state calls allocate nothing. A request
 * the workspace cannot hold goes to the handle's allocator.
 *
 * The pattern of every handle (fmat_handle.c, recon_handle.c):
 *   struct epi_x { epi__allocator alloc; epi__workspace ws; ... };
 *   new(a):   x = epi__alloc_array(a, 1, sizeof *x); x->alloc = *a;
 *             epi__ws_init(&x->ws, &x->alloc);
 *   epi_x_create(void) = new(&epi__default_allocator);
 *   epi_x_create_with_allocator(alloc_fn, free_fn, user) =
 *             epi__allocator_make(&a, ...) then new(&a);
 *   a call:   epi__ws_reserve(&x->ws, bytes of this call) first, then
 *             epi__alloc_array(epi__ws_allocator(&x->ws), ...) / epi__release;
 *   epi_x_reserve(x, n): epi__ws_reserve for the largest call with n points;
 *   epi_x_free: epi__ws_free(&x->ws), then release x with x->alloc.
 * --------------------------------------------------------------------- */

#define EPI__WS_ALIGN 16
typedef struct epi__workspace {
    const epi__allocator *parent; /* the handle's allocator */
    epi__allocator slices;        /* hands out slices of buf */
    unsigned char *buf;
    size_t cap, used;
} epi__workspace;

/** Bytes a slice of count * size bytes takes (rounded up to EPI__WS_ALIGN);
 *  SIZE_MAX on overflow. Sum these to size a reserve. */
size_t epi__ws_bytes(size_t count, size_t size);
/** a + b, or SIZE_MAX when it overflows (sums of epi__ws_bytes). */
size_t epi__size_add(size_t a, size_t b);
/** An empty workspace over @p parent (which must outlive it). */
void epi__ws_init(epi__workspace *ws, const epi__allocator *parent);
/** Grow the workspace to at least @p bytes (no slice may be live).
 *  @return EPI_OK or EPI_E_NO_MEMORY (the workspace is then empty). */
epi_status epi__ws_reserve(epi__workspace *ws, size_t bytes);
/** The allocator that hands out slices of the workspace. */
const epi__allocator *epi__ws_allocator(const epi__workspace *ws);
/** Release the workspace to its parent allocator. */
void epi__ws_free(epi__workspace *ws);
/** Grow a handle's inlier mask to at least @p n bytes: the old block is
 *  released first, so the peak is the new size only. @return EPI_OK, or
 *  EPI_E_NO_MEMORY with *mask NULL and *cap 0. */
epi_status epi__mask_grow(const epi__allocator *a, unsigned char **mask, size_t *cap, size_t n);

/* ---------------------------------------------------------------------
 * Handles built on other handles' allocators (recon owns an fmat).
 * --------------------------------------------------------------------- */

/** epi_fmat_create with allocator @p a (copied into the handle). */
epi_fmat *epi__fmat_new(const epi__allocator *a);
/** Pre-size @p est for n correspondences: robust = 0 leaves out what only
 *  robust estimation needs. @return EPI_OK, EPI_E_OVERFLOW, EPI_E_NO_MEMORY. */
epi_status epi__fmat_reserve(epi_fmat *est, size_t n, int robust);
/** Bytes an fmat handle holds at most for calls with up to n points
 *  (without robust estimation when robust = 0); 0 on overflow. */
size_t epi__fmat_memory_bound(size_t n, int robust);

#ifdef EPI_TESTING
/* Test builds only (cmake -DEPI_TESTING=ON; tests link epipolar_static).
 * State is per thread. arm(k, 0) makes the k-th allocation request from
 * now fail, arm(k, 1) that one and every later one, arm(0, 0) none; each
 * arm resets the call counter. live counts blocks not yet released. */
void epi__test_alloc_arm(long k, int persistent);
long epi__test_alloc_calls(void);
long epi__test_alloc_failed(void);
long epi__test_alloc_live(void);
#endif

/* ---------------------------------------------------------------------
 * Argument checks shared by the public entry points.
 * --------------------------------------------------------------------- */

/** 1 if all @p count values are finite. */
int epi__all_finite(const double *v, size_t count);
/** 1 if the byte ranges [a, a+na) and [b, b+nb) overlap. */
int epi__overlaps(const void *a, size_t na, const void *b, size_t nb);
/** Checks x1, x2 (2n doubles each) and n: NULL, n < 8, overflow, NaN/Inf. */
epi_status epi__check_points(epi__msg *msg, const double *x1, const double *x2, size_t n);
/** 1 if v is an integer value. */
int epi__is_integer(double v);

/* ---------------------------------------------------------------------
 * Random sampling (core/rng.c) for hypothesise-and-verify estimators. The
 * state belongs to the caller's handle: no global state.
 * --------------------------------------------------------------------- */

#include <stdint.h>

/** Next 64 random bits (splitmix64). */
uint64_t epi__rng_next(uint64_t *s);
/** Seed the state (one output is discarded to decorrelate neighbouring seeds). */
void epi__rng_seed(uint64_t *s, uint64_t seed);
/** Uniform in [0, n), n >= 1, without modulo bias. */
size_t epi__rng_below(uint64_t *s, size_t n);
/** k distinct uniform indices of [0, n) into idx (k <= n), in draw order. */
void epi__rng_distinct(uint64_t *s, size_t n, size_t k, size_t *idx);
/** Random permutation of v[0..n), n >= 1 (Fisher-Yates). */
void epi__rng_shuffle(uint64_t *s, size_t *v, size_t n);
/** Samples of size m needed to draw one free of outliers with probability
 *  @p confidence at inlier fraction w: log(1 - confidence) / log(1 - w^m),
 *  rounded up (0 when w >= 1, HUGE_VAL when it cannot be reached). */
double epi__trials_needed(double confidence, double w, int m);

#endif /* EPI_INTERNAL_H */
