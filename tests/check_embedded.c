/* SPDX-License-Identifier: BSD-3-Clause */
/* Caller-supplied allocators (docs/embedded.md): each of the four handles is
 * created on a counting arena and every public entry point is called
 * (tests/embedded/calls.c); all memory comes from the arena (with glibc,
 * malloc itself is interposed here and must not be called at all, by the
 * library, LAPACK or libc on its behalf), the peak stays within
 * epi_*_memory_bound(N) for N = 8, 100, 1000, and a reserved handle makes no
 * allocation in 1000 further calls. */
#define _POSIX_C_SOURCE 200809L /* pthread_attr_setstack */
#include <check.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "calls.h"

#define fail_msg emb_fail_msg
#define fail_count emb_fail_count
#define CHECK_NO_FAILURE() ck_assert_msg(fail_count == 0, "%d failures, the first: %s", fail_count, fail_msg)

/* ------------------------------------------------------------ the arena */

#define ARENA_BYTES (16u << 20)
#define HDR 16 /* a size header before each block keeps malloc's alignment */

typedef struct arena {
    unsigned char *mem;
    size_t cap, top;
    long allocs, frees;
    size_t live, peak;
} arena;

static union {
    unsigned char b[ARENA_BYTES];
    double align;
} arena_mem;

static void *arena_alloc(void *user, size_t size)
{
    arena *a = (arena *)user;
    size_t need = HDR + (size + HDR - 1) / HDR * HDR;
    unsigned char *p;
    if (size == 0 || need > a->cap - a->top)
        return NULL;
    p = a->mem + a->top;
    memcpy(p, &size, sizeof size);
    a->top += need;
    a->allocs++;
    a->live += size;
    if (a->live > a->peak)
        a->peak = a->live;
    return p + HDR;
}

static void arena_free(void *user, void *ptr)
{
    arena *a = (arena *)user;
    unsigned char *p = (unsigned char *)ptr - HDR;
    size_t size;
    REQUIRE(p >= a->mem && p < a->mem + a->top, "free of a block the arena did not allocate");
    if (!(p >= a->mem && p < a->mem + a->top))
        return;
    memcpy(&size, p, sizeof size);
    a->frees++;
    a->live -= size;
    if (p + HDR + (size + HDR - 1) / HDR * HDR == a->mem + a->top)
        a->top = (size_t)(p - a->mem); /* the last block: reclaimed */
}

static void arena_init(arena *a)
{
    memset(a, 0, sizeof *a);
    a->mem = arena_mem.b;
    a->cap = sizeof arena_mem.b;
}

/* ------------------------------------------------------------ the system heap
 * With glibc, this executable's malloc family interposes libc's for the whole
 * process (the shared library, LAPACK, libc itself), counting the calls made
 * while `watching`. Sanitizer builds keep their own allocator (and have
 * larger stack frames: the measured stack is not checked there). */
#if defined(__has_feature)
#  if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#    define SANITIZED 1
#  endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#  define SANITIZED 1
#endif

static int watching;
static long sys_calls;

#if defined(__GLIBC__) && !defined(SANITIZED)
#  define INTERPOSED 1
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void __libc_free(void *p);
void *malloc(size_t size);
void *calloc(size_t n, size_t size);
void *realloc(void *p, size_t size);
void free(void *p);
void *malloc(size_t size) { sys_calls += watching; return __libc_malloc(size); }
void *calloc(size_t n, size_t size) { sys_calls += watching; return __libc_calloc(n, size); }
void *realloc(void *p, size_t size) { sys_calls += watching; return __libc_realloc(p, size); }
void free(void *p) { sys_calls += watching && p != NULL; __libc_free(p); }
#else
#  define INTERPOSED 0
#endif

/* The arena bytes for a handle of emat's or hmat's shape at n points: three
 * blocks, the handle (bound(0)), the mask (n) and the workspace (the rest of
 * the bound, a multiple of 16), each with its header and rounding. */
#define R16(x) (((x) + HDR - 1) / HDR * HDR)
static size_t arena_need(size_t (*bound)(size_t), size_t n)
{
    size_t h = bound(0);
    if (n == 0)
        return HDR + R16(h);
    return 3 * HDR + R16(h) + R16(n) + (bound(n) - h - n);
}

/* ------------------------------------------------------------ the handles */

/* Each handle as the tests see it: create on the arena, free, the bound,
 * pre-size, and every setting of every entry point at n points. */
typedef struct handle_kind {
    const char *name;
    void *(*create)(arena *a);
    void (*destroy)(void *h);
    size_t (*bound)(size_t n);
    epi_status (*reserve)(void *h, size_t n);
    void (*all)(void *h, size_t n);
} handle_kind;

static void *fmat_new(arena *a) { return epi_fmat_create_with_allocator(arena_alloc, arena_free, a); }
static void *recon_new(arena *a) { return epi_recon_create_with_allocator(arena_alloc, arena_free, a); }
static void *emat_new(arena *a) { return epi_emat_create_with_allocator(arena_alloc, arena_free, a); }
static void *hmat_new(arena *a) { return epi_hmat_create_with_allocator(arena_alloc, arena_free, a); }
static void fmat_del(void *h) { epi_fmat_free((epi_fmat *)h); }
static void recon_del(void *h) { epi_recon_free((epi_recon *)h); }
static void emat_del(void *h) { epi_emat_free((epi_emat *)h); }
static void hmat_del(void *h) { epi_hmat_free((epi_hmat *)h); }
static epi_status fmat_res(void *h, size_t n) { return epi_fmat_reserve((epi_fmat *)h, n); }
static epi_status recon_res(void *h, size_t n) { return epi_recon_reserve((epi_recon *)h, n); }
static epi_status emat_res(void *h, size_t n) { return epi_emat_reserve((epi_emat *)h, n); }
static epi_status hmat_res(void *h, size_t n) { return epi_hmat_reserve((epi_hmat *)h, n); }
static void fmat_all(void *h, size_t n) { emb_fmat_all((epi_fmat *)h, n); }
static void recon_all(void *h, size_t n) { emb_recon_all((epi_recon *)h, n); }
static void emat_all(void *h, size_t n) { emb_emat_all((epi_emat *)h, n); }
static void hmat_all(void *h, size_t n) { emb_hmat_all((epi_hmat *)h, n); }

#define NKINDS 4
static const handle_kind kinds[NKINDS] = {
    { "fmat ", fmat_new, fmat_del, epi_fmat_memory_bound, fmat_res, fmat_all },
    { "recon", recon_new, recon_del, epi_recon_memory_bound, recon_res, recon_all },
    { "emat ", emat_new, emat_del, epi_emat_memory_bound, emat_res, emat_all },
    { "hmat ", hmat_new, hmat_del, epi_hmat_memory_bound, hmat_res, hmat_all },
};

static const size_t sizes[3] = { 8, 100, 1000 };

/* handle _i / 3 at N = sizes[_i % 3]: every setting of every entry point
 * (a subset of the F methods at N = 1000), then the functions without a
 * handle, which must take nothing */
START_TEST(handle_arena)
{
    const handle_kind *hk = &kinds[_i / 3];
    const size_t n = sizes[_i % 3];
    arena a;
    void *h;
    emb_make_scenes(n);
    arena_init(&a);
    sys_calls = 0;
    watching = 1;
    h = hk->create(&a);
    if (h == NULL) {
        watching = 0;
        ck_abort_msg("cannot create the %s handle on the arena", hk->name);
    }
    hk->all(h, n);
    if (hk->all == recon_all)
        emb_recon_robust_calls((epi_recon *)h, n);
    emb_utility_calls(n);
    hk->destroy(h);
    watching = 0;
    CHECK_NO_FAILURE();
    printf("%s N = %4zu: peak %7zu bytes, bound %7zu, %ld allocations, %ld malloc calls%s\n", hk->name, n, a.peak,
           hk->bound(n), a.allocs, sys_calls, INTERPOSED ? "" : " (not counted: no interposition)");
    ck_assert_int_eq(sys_calls, 0);
    ck_assert_msg(a.peak <= hk->bound(n), "%s: peak %zu > bound %zu", hk->name, a.peak, hk->bound(n));
    ck_assert_msg(a.peak > hk->bound(n) / 2, "%s: the bound %zu is loose (peak %zu)", hk->name, hk->bound(n),
                  a.peak);
    ck_assert_int_eq(a.live, 0);
    ck_assert_int_eq(a.allocs, a.frees);
}
END_TEST

/* epi_fmat_estimate_batch (threads = 1: the arena is not thread-safe) takes
 * its workers from the handle's allocator and nothing from malloc; each
 * worker's blocks (at most 8, each within epi_fmat_memory_bound of the
 * largest pair) are released before it returns */
START_TEST(batch_arena)
{
    static double B1[2 * 3 * 100], B2[2 * 3 * 100], F[27], res[3];
    static unsigned char bm[300];
    static const size_t off[4] = { 0, 100, 140, 300 }; /* pairs of 100, 40 and 160 points */
    epi_status st[3], bst;
    size_t k, bound;
    arena a;
    epi_fmat *e;
    emb_make_scenes(300);
    memcpy(B1, emb_X1, sizeof B1);
    memcpy(B2, emb_X2, sizeof B2);
    arena_init(&a);
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC), EPI_OK);
    sys_calls = 0;
    watching = 1;
    bst = epi_fmat_estimate_batch(e, B1, B2, off, 3, 1, F, st, bm, res);
    watching = 0;
    ck_assert_int_eq(bst, EPI_OK);
    for (k = 0; k < 3; k++)
        ck_assert_int_ge(st[k], 0);
    bound = epi_fmat_memory_bound(0) + 1024 + 8 * epi_fmat_memory_bound(160);
    printf("batch of 3 pairs (100, 40, 160 points), 1 worker: peak %zu bytes, %ld allocations, %ld malloc calls; "
           "handle + 1 KiB + 8 x epi_fmat_memory_bound(160) = %zu\n", a.peak, a.allocs, sys_calls, bound);
    ck_assert_int_eq(sys_calls, 0);
    ck_assert_uint_le(a.peak, bound);
    ck_assert_uint_gt(a.peak, epi_fmat_memory_bound(160)); /* the worker's memory is the arena's */
    epi_fmat_free(e);
    ck_assert_int_eq(a.live, 0);
    ck_assert_int_eq(a.allocs, a.frees);
}
END_TEST

/* reserve once, then 1000 calls of every kind with n <= N: no allocation */
START_TEST(reserved_steady_state)
{
    const size_t n = 100;
    arena a;
    void *h[NKINDS];
    long before;
    int k;
    emb_make_scenes(n);
    arena_init(&a);
    for (k = 0; k < NKINDS; k++) {
        h[k] = kinds[k].create(&a);
        ck_assert_ptr_nonnull(h[k]);
        ck_assert_int_eq(kinds[k].reserve(h[k], n), EPI_OK);
    }
    before = a.allocs;
    sys_calls = 0;
    watching = 1;
    for (k = 0; k < 1000; k++) {
        size_t m = n - (size_t)(k % 3) * 40; /* 100, 60, 20 points */
        if (k % 10 == 9)
            emb_recon_calls((epi_recon *)h[1], m, k % 5, (k / 10) % 9);
        else if (k % 10 == 8)
            emb_utility_calls(m);
        else if (k % 10 == 7)
            emb_emat_calls((epi_emat *)h[2], m, (k / 10) % 3 == 2 ? EPI_EMAT_ROBUST_LO_RANSAC : (k / 10) % 3);
        else if (k % 10 == 6)
            emb_hmat_calls((epi_hmat *)h[3], m, (k / 10) % 3, (k / 30) % 3 == 2 ? EPI_HMAT_ROBUST_LO_RANSAC
                                                                                : (k / 30) % 3);
        else
            emb_fmat_calls((epi_fmat *)h[0], m, k % 9, (k / 9) % 5);
    }
    watching = 0;
    CHECK_NO_FAILURE();
    printf("reserved N = %zu: %ld allocations and %ld malloc calls in 1000 calls (peak %zu bytes, bounds %zu + %zu + "
           "%zu + %zu)\n", n, a.allocs - before, sys_calls, a.peak, epi_fmat_memory_bound(n),
           epi_recon_memory_bound(n), epi_emat_memory_bound(n), epi_hmat_memory_bound(n));
    ck_assert_int_eq(a.allocs - before, 0);
    ck_assert_int_eq(sys_calls, 0);
    for (k = 0; k < NKINDS; k++)
        kinds[k].destroy(h[k]);
    ck_assert_int_eq(a.live, 0);
}
END_TEST

/* the arena is really used, and refusing memory is a clean failure */
START_TEST(arena_limits)
{
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    arena a;
    epi_fmat *e;
    epi_emat *em;
    epi_hmat *hm;
    double F[9], out81[81];
    int k;
    emb_make_scenes(100);
    ck_assert_ptr_null(epi_fmat_create_with_allocator(NULL, arena_free, &a));
    ck_assert_ptr_null(epi_recon_create_with_allocator(arena_alloc, NULL, &a));
    ck_assert_ptr_null(epi_emat_create_with_allocator(NULL, arena_free, &a));
    ck_assert_ptr_null(epi_hmat_create_with_allocator(arena_alloc, NULL, &a));
    arena_init(&a);
    a.cap = epi_fmat_memory_bound(0) + HDR; /* room for the handle only */
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(a.allocs, 1);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, emb_T1, emb_T2, 100, F), EPI_E_NO_MEMORY);
    ck_assert_int_eq(epi_fmat_reserve(e, 100), EPI_E_NO_MEMORY);
    ck_assert_int_eq(epi_fmat_reserve(e, SIZE_MAX / 2), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, emb_T1, emb_T2, 100, F), EPI_OK); /* EFNS needs no workspace */
    epi_fmat_free(e);
    ck_assert_int_eq(a.live, 0);
    /* emat and hmat: room for the handle only, then for all of N = 100 but one byte */
    for (k = 0; k < 2; k++) {
        arena_init(&a);
        a.cap = k ? arena_need(epi_emat_memory_bound, 100) - 1 : arena_need(epi_emat_memory_bound, 0);
        em = epi_emat_create_with_allocator(arena_alloc, arena_free, &a);
        ck_assert_ptr_nonnull(em);
        ck_assert_int_eq(epi_emat_estimate(em, emb_T1, emb_T2, 100, I, I, F), EPI_E_NO_MEMORY);
        ck_assert_str_ne(epi_emat_last_message(em), "");
        ck_assert_int_eq(epi_emat_reserve(em, 100), EPI_E_NO_MEMORY);
        ck_assert_int_eq(epi_emat_pose(em, F, F), EPI_E_NO_RESULT);
        epi_emat_free(em);
        ck_assert_int_eq(a.live, 0);
        arena_init(&a);
        a.cap = k ? arena_need(epi_hmat_memory_bound, 100) - 1 : arena_need(epi_hmat_memory_bound, 0);
        hm = epi_hmat_create_with_allocator(arena_alloc, arena_free, &a);
        ck_assert_ptr_nonnull(hm);
        ck_assert_int_eq(epi_hmat_estimate(hm, emb_T1, emb_T2, 100, F), EPI_E_NO_MEMORY);
        ck_assert_int_eq(epi_hmat_reserve(hm, 100), EPI_E_NO_MEMORY);
        ck_assert_int_eq(epi_hmat_covariance(hm, out81), EPI_E_NO_RESULT);
        epi_hmat_free(hm);
        ck_assert_int_eq(a.live, 0);
    }
    /* exactly the bound (plus the arena's headers and rounding): enough */
    arena_init(&a);
    a.cap = arena_need(epi_emat_memory_bound, 100);
    em = epi_emat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_int_eq(epi_emat_reserve(em, 100), EPI_OK);
    ck_assert_int_eq(epi_emat_reserve(em, SIZE_MAX / 2), EPI_E_OVERFLOW);
    epi_emat_free(em);
    arena_init(&a);
    a.cap = arena_need(epi_hmat_memory_bound, 100);
    hm = epi_hmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_int_eq(epi_hmat_reserve(hm, 100), EPI_OK);
    ck_assert_int_eq(epi_hmat_reserve(hm, SIZE_MAX / 2), EPI_E_OVERFLOW);
    epi_hmat_free(hm);
    ck_assert_int_eq(a.live, 0);
    printf("handles alone: epi_fmat %zu bytes, epi_recon %zu, epi_emat %zu, epi_hmat %zu (memory_bound(0))\n",
           epi_fmat_memory_bound(0), epi_recon_memory_bound(0), epi_emat_memory_bound(0), epi_hmat_memory_bound(0));
    ck_assert_int_eq(epi_fmat_memory_bound(SIZE_MAX / 2), 0);
    ck_assert_int_eq(epi_recon_memory_bound(SIZE_MAX / 2), 0);
    ck_assert_int_eq(epi_emat_memory_bound(SIZE_MAX / 2), 0);
    ck_assert_int_eq(epi_hmat_memory_bound(SIZE_MAX / 2), 0);
    /* near the largest n the checks accept, the sums overflow: 0, never a wrapped value */
    ck_assert_int_eq(epi_fmat_memory_bound(SIZE_MAX / 64), 0);
    ck_assert_int_eq(epi_recon_memory_bound(SIZE_MAX / 64), 0);
    ck_assert_int_eq(epi_hmat_memory_bound(SIZE_MAX / 64), 0);
    /* emat: 8n doubles (normalised points, the Gold Standard's corrections), n indices, 2n bytes and the
     * n-byte mask */
    ck_assert_int_eq(epi_emat_memory_bound(SIZE_MAX / 64), 0);
    ck_assert_uint_ge(epi_emat_memory_bound(SIZE_MAX / 128), (67 + sizeof(size_t)) * (SIZE_MAX / 128));
    ck_assert_uint_ge(epi_fmat_memory_bound(SIZE_MAX / 256), 124 * (SIZE_MAX / 256));
    /* recon: its own 177 bytes a point, the robust run's 98 and a search handle's */
    ck_assert_int_eq(epi_recon_memory_bound(SIZE_MAX / 256), 0);
    ck_assert_uint_ge(epi_recon_memory_bound(SIZE_MAX / 1024), 275 * (SIZE_MAX / 1024));
    ck_assert_uint_ge(epi_hmat_memory_bound(SIZE_MAX / 256), 65 * (SIZE_MAX / 256));
    arena_init(&a);
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_int_eq(epi_fmat_reserve(e, SIZE_MAX / 64), EPI_E_NO_MEMORY); /* the arena refuses */
    epi_fmat_free(e);
    ck_assert_int_eq(a.live, 0);
    ck_assert_int_eq(epi_fmat_reserve(NULL, 8), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_reserve(NULL, 8), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_reserve(NULL, 8), EPI_E_INVALID_ARG);
    /* the interposition sees the default allocator: the zero counts above are not vacuous */
    sys_calls = 0;
    watching = 1;
    e = epi_fmat_create();
    epi_fmat_free(e);
    watching = 0;
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(sys_calls, INTERPOSED ? 2 : 0);
    ck_assert_int_eq(epi_recon_reserve(NULL, 8), EPI_E_INVALID_ARG);
}
END_TEST

/* ------------------------------------------------------------ measured stack
 * Each heavy entry point runs on a thread whose stack is painted first; the
 * deepest byte it changed is its whole stack use, LAPACK and libc included
 * (tests/stack/stack_report.py bounds the library's own frames statically).
 * docs/embedded.md asks for a 32 KiB stack for a thread that calls the
 * library: this is the check. */
#define STACK_BYTES (256u << 10)
#define STACK_ASKED (32u << 10)
static union {
    unsigned char b[STACK_BYTES];
    double align;
} stack_mem;

typedef struct stack_job {
    int what;
    size_t n;
} stack_job;

static void *stack_run(void *arg)
{
    const stack_job *j = (const stack_job *)arg;
    epi_fmat *e;
    epi_recon *r;
    epi_emat *em;
    epi_hmat *hm;
    double cov[81];
    switch (j->what) {
    case 0: /* every method with LO-RANSAC, then without robust estimation */
        e = epi_fmat_create();
        if (e != NULL) {
            int m;
            for (m = 0; m <= EPI_FMAT_METHOD_GOLD_STANDARD; m++) {
                emb_fmat_calls(e, j->n, m, EPI_FMAT_ROBUST_LO_RANSAC);
                emb_fmat_calls(e, j->n, m, EPI_FMAT_ROBUST_NONE);
                OK(epi_fmat_covariance(e, cov));
            }
        }
        epi_fmat_free(e);
        break;
    case 1:
        r = epi_recon_create();
        if (r != NULL) {
            int f;
            for (f = 0; f <= EPI_FOCAL_KNOWN; f++)
                emb_recon_calls(r, j->n, f, EPI_FMAT_METHOD_GOLD_STANDARD);
        }
        epi_recon_free(r);
        break;
    case 2:
        em = epi_emat_create();
        if (em != NULL)
            emb_emat_all(em, j->n);
        epi_emat_free(em);
        break;
    case 3:
        hm = epi_hmat_create();
        if (hm != NULL)
            emb_hmat_all(hm, j->n);
        epi_hmat_free(hm);
        break;
    default:
        emb_utility_calls(j->n);
        break;
    }
    return NULL;
}

START_TEST(stack_measured)
{
    static const char *names[5] = { "epi_fmat_* (every method, robust and not)", "epi_recon_* (every focal method)",
                                    "epi_emat_* (every robust mode)", "epi_hmat_* (every method and robust mode)",
                                    "the functions without a handle" };
    stack_job j;
    pthread_attr_t at;
    pthread_t th;
    size_t used, k;
    emb_make_scenes(100);
    j.what = _i;
    j.n = 100;
    memset(stack_mem.b, 0xA5, sizeof stack_mem.b);
    ck_assert_int_eq(pthread_attr_init(&at), 0);
    ck_assert_int_eq(pthread_attr_setstack(&at, stack_mem.b, sizeof stack_mem.b), 0);
    ck_assert_int_eq(pthread_create(&th, &at, stack_run, &j), 0);
    ck_assert_int_eq(pthread_join(th, NULL), 0);
    pthread_attr_destroy(&at);
    CHECK_NO_FAILURE();
    for (k = 0; k < sizeof stack_mem.b && stack_mem.b[k] == 0xA5; k++) /* the stack grows down */
        ;
    used = sizeof stack_mem.b - k;
    printf("stack measured: %-42s %6zu bytes (thread start, LAPACK and libc included)\n", names[_i], used);
#ifdef SANITIZED
    used = 0; /* sanitizers enlarge every frame: the budget is for the library as shipped */
#endif
    ck_assert_msg(used <= STACK_ASKED, "%s used %zu bytes of stack, docs/embedded.md asks for %u", names[_i], used,
                  STACK_ASKED);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("embedded");
    TCase *tc = tcase_create("allocators");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 600);
    tcase_add_loop_test(tc, handle_arena, 0, 3 * NKINDS);
    tcase_add_test(tc, batch_arena);
    tcase_add_test(tc, reserved_steady_state);
    tcase_add_test(tc, arena_limits);
    tcase_add_loop_test(tc, stack_measured, 0, 5);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
