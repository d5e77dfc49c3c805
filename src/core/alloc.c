/* SPDX-License-Identifier: BSD-3-Clause */
/* The one allocator of the library, and the allocation-failure injector of
 * test builds. */
#include <stdint.h>
#include <stdlib.h>

#include "../internal.h"

static void *epi__malloc_cb(void *ctx, size_t size)
{
    (void)ctx;
    return malloc(size);
}

static void epi__free_cb(void *ctx, void *ptr)
{
    (void)ctx;
    free(ptr);
}

const epi__allocator epi__default_allocator = { epi__malloc_cb, epi__free_cb, NULL };

#ifdef EPI_TESTING
/* Fault injection for the allocation-failure tests (tests/reliability).
 * Compiled only into EPI_TESTING builds, never into a release: the state is
 * thread-local, so concurrent tests in different threads do not see each
 * other's counters, and normal builds keep no mutable state at all. It sits
 * in epi__alloc_array, below every allocator, so a handle's own allocation
 * and every scratch buffer are counted, whichever allocator they use. */
#  if defined(__GNUC__)
#    define EPI__THREAD_LOCAL __thread
#  else
#    error "EPI_TESTING needs thread-local storage (__thread)"
#  endif
static EPI__THREAD_LOCAL long epi__t_fail_at;    /* 0 = off, k = fail the k-th call */
static EPI__THREAD_LOCAL int epi__t_persistent;  /* 1: also fail every later call */
static EPI__THREAD_LOCAL long epi__t_calls;      /* allocation requests since the last arm */
static EPI__THREAD_LOCAL long epi__t_failed;     /* requests refused by the injector */
static EPI__THREAD_LOCAL long epi__t_live;       /* blocks allocated and not yet released */

void epi__test_alloc_arm(long k, int persistent)
{
    epi__t_fail_at = k;
    epi__t_persistent = persistent;
    epi__t_calls = 0;
    epi__t_failed = 0;
}

long epi__test_alloc_calls(void) { return epi__t_calls; }
long epi__test_alloc_failed(void) { return epi__t_failed; }
long epi__test_alloc_live(void) { return epi__t_live; }

static int epi__test_alloc_should_fail(void)
{
    epi__t_calls++;
    if (epi__t_fail_at <= 0)
        return 0;
    if (epi__t_calls == epi__t_fail_at || (epi__t_persistent && epi__t_calls > epi__t_fail_at)) {
        epi__t_failed++;
        return 1;
    }
    return 0;
}
#endif

void *epi__alloc_array(const epi__allocator *a, size_t count, size_t size)
{
    void *p;
    if (a == NULL)
        a = &epi__default_allocator;
    if (count == 0 || size == 0 || count > SIZE_MAX / size)
        return NULL;
#ifdef EPI_TESTING
    if (epi__test_alloc_should_fail())
        return NULL;
#endif
    p = a->alloc(a->ctx, count * size);
#ifdef EPI_TESTING
    if (p != NULL)
        epi__t_live++;
#endif
    return p;
}

void epi__release(const epi__allocator *a, void *ptr)
{
    if (ptr == NULL)
        return;
    if (a == NULL)
        a = &epi__default_allocator;
#ifdef EPI_TESTING
    epi__t_live--;
#endif
    a->release(a->ctx, ptr);
}

epi_status epi__allocator_make(epi__allocator *out, void *(*alloc_fn)(void *user, size_t size),
                               void (*free_fn)(void *user, void *ptr), void *user)
{
    if (alloc_fn == NULL || free_fn == NULL)
        return EPI_E_INVALID_ARG;
    out->alloc = alloc_fn;
    out->release = free_fn;
    out->ctx = user;
    return EPI_OK;
}
