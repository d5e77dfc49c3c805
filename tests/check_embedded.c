/* SPDX-License-Identifier: BSD-3-Clause */
/* Caller-supplied allocators (docs/embedded.md): every handle is created on
 * a counting arena and every public entry point is called; all memory comes
 * from the arena (with glibc, malloc itself is interposed here and must not
 * be called at all, by the library, LAPACK or libc on its behalf), the peak
 * stays within epi_*_memory_bound(N) for N = 8, 100, 1000, and a reserved
 * handle makes no allocation in 1000 further calls. */
#define _POSIX_C_SOURCE 200809L /* pthread_attr_setstack */
#include <check.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "synth.h"
#include "testutil.h"

/* Check's own asserts allocate (they record the location), so the watched
 * windows below record failures here and assert after the window. */
static char fail_msg[512];
static int fail_count;
#define REQUIRE(cond, ...) \
    do { \
        if (!(cond) && fail_count++ == 0) \
            snprintf(fail_msg, sizeof fail_msg, __VA_ARGS__); \
    } while (0)
#define OK(expr) REQUIRE((expr) == EPI_OK, "line %d: %s", __LINE__, #expr)
#define NONNEG(expr) REQUIRE((expr) >= 0, "line %d: %s", __LINE__, #expr)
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

/* ------------------------------------------------------------ the scene */

#define NMAX 1000

static double X1[2 * NMAX], X2[2 * NMAX], T1[2 * NMAX], T2[2 * NMAX];
static epi_synth_scene sc;

/* n points in a box in front of both cameras of a general scene; T* true, X* with 0.5 px noise */
static void make_scene(size_t n)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, 600.0);
    epi_synth_seed(&r, 12345u + n);
    for (i = 0; i < n; i++) {
        double P[3], Q[3];
        int k;
        P[0] = 2.0 * epi_synth_uniform(&r) - 1.0;
        P[1] = 2.0 * epi_synth_uniform(&r) - 1.0;
        P[2] = 4.0 + 2.0 * epi_synth_uniform(&r);
        for (k = 0; k < 3; k++)
            Q[k] = sc.R[3 * k] * P[0] + sc.R[3 * k + 1] * P[1] + sc.R[3 * k + 2] * P[2] + sc.t[k];
        T1[2 * i] = sc.pp1[0] + sc.f1 * P[0] / P[2];
        T1[2 * i + 1] = sc.pp1[1] + sc.f1 * P[1] / P[2];
        T2[2 * i] = sc.pp2[0] + sc.f2 * Q[0] / Q[2];
        T2[2 * i + 1] = sc.pp2[1] + sc.f2 * Q[1] / Q[2];
        X1[2 * i] = T1[2 * i] + 0.5 * epi_synth_gauss(&r);
        X1[2 * i + 1] = T1[2 * i + 1] + 0.5 * epi_synth_gauss(&r);
        X2[2 * i] = T2[2 * i] + 0.5 * epi_synth_gauss(&r);
        X2[2 * i + 1] = T2[2 * i + 1] + 0.5 * epi_synth_gauss(&r);
    }
    for (i = 0; i < n; i += 10) { /* 10% outliers for the robust methods */
        X2[2 * i] += 37.0;
        X2[2 * i + 1] -= 23.0;
    }
}

/* ------------------------------------------------------------ every entry point */

static double out[9 * NMAX];
static unsigned char mask[NMAX];

static void fmat_calls(epi_fmat *e, size_t n, int method, int robust)
{
    double F[9], v, lo, hi, cov[81];
    epi_status st;
    OK(epi_fmat_set_param(e, EPI_FMAT_METHOD, method));
    OK(epi_fmat_set_param(e, EPI_FMAT_ROBUST, robust));
    OK(epi_fmat_get_param(e, EPI_FMAT_METHOD, &v));
    OK(epi_fmat_param_bounds(EPI_FMAT_METHOD, &lo, &hi));
    st = epi_fmat_estimate(e, robust ? X1 : T1, robust ? X2 : T2, n, F);
    REQUIRE(st >= 0, "method %d robust %d n %zu: %s", method, robust, n, epi_fmat_last_message(e));
    OK(epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &v));
    OK(epi_fmat_covariance(e, cov));
    OK(epi_fmat_inliers(e, mask, n));
    (void)epi_fmat_last_message(e);
}

static void utility_calls(size_t n)
{
    double f[2] = { sc.f1, sc.f2 }, fe, sd, R[9], t[3], E;
    int count;
    OK(epi_kcr_bound(T1, T2, n, sc.F, 0.5, out));
    OK(epi_sampson_errors(sc.F, X1, X2, n, out));
    OK(epi_seven_point(T1, T2, out, &count));
    (void)epi_focal_free(sc.F, sc.pp1, sc.pp2, NULL, out, NULL);
    (void)epi_focal_equalised(sc.F, sc.pp1, sc.pp2, NULL, &fe, &sd);
    (void)epi_focal_fixed(sc.F, sc.pp1, sc.pp2, NULL, &fe, &sd);
    OK(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, T1, T2, n, R, t));
    NONNEG(epi_triangulate_optimal(sc.F, X1, X2, n, out, out + 2 * n, out + 4 * n, &E));
    NONNEG(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, T1, T2, n, out, mask));
    OK(epi_fundamental_from_pose(sc.R, sc.t, f, sc.pp1, sc.pp2, out));
    (void)epi_status_message(EPI_E_NO_MEMORY);
    (void)epi_version_string();
    (void)epi_version_number();
}

static void recon_calls(epi_recon *r, size_t n, int focal, int fmethod)
{
    double v, lo, hi, pp1[2], pp2[2], F[9], R[9], t[3];
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, z[3] = { 0, 0, 0 };
    epi_status st;
    OK(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, focal));
    OK(epi_recon_set_param(r, EPI_RECON_FMAT_METHOD, fmethod));
    OK(epi_recon_set_param(r, EPI_RECON_F1, sc.f1));
    OK(epi_recon_set_param(r, EPI_RECON_F2, sc.f2));
    OK(epi_recon_get_param(r, EPI_RECON_FOCAL_METHOD, &v));
    OK(epi_recon_param_bounds(EPI_RECON_FOCAL_METHOD, &lo, &hi));
    OK(epi_recon_set_image_size(r, 600, 600));
    OK(epi_recon_set_principal_points(r, sc.pp1, sc.pp2));
    OK(epi_recon_get_principal_points(r, pp1, pp2));
    OK(epi_recon_set_world_frame(r, I, z));
    st = epi_recon_run(r, T1, T2, n);
    REQUIRE(st >= 0, "recon focal %d F %d n %zu: %s", focal, fmethod, n, epi_recon_last_message(r));
    OK(epi_recon_get_info(r, EPI_RECON_INFO_F1, &v));
    OK(epi_recon_fundamental(r, F));
    OK(epi_recon_pose(r, R, t));
    OK(epi_recon_points(r, out, n));
    OK(epi_recon_corrected_points(r, out, out + 2 * n, n));
    OK(epi_recon_errors(r, out, n));
    OK(epi_recon_in_front(r, mask, n));
    (void)epi_recon_last_message(r);
}

static const size_t sizes[3] = { 8, 100, 1000 };

/* every method x robust setting (a subset at N = 1000), every entry point */
START_TEST(fmat_arena)
{
    const size_t n = sizes[_i];
    arena a;
    epi_fmat *e;
    int method, robust;
    make_scene(n);
    arena_init(&a);
    sys_calls = 0;
    watching = 1;
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    if (e == NULL) {
        watching = 0;
        ck_abort_msg("cannot create the handle on the arena");
    }
    for (robust = 0; robust <= EPI_FMAT_ROBUST_LO_RANSAC; robust++)
        for (method = 0; method <= EPI_FMAT_METHOD_GOLD_STANDARD; method++) {
            if (n > 100 && method != EPI_FMAT_METHOD_EFNS && method != EPI_FMAT_METHOD_GOLD_STANDARD)
                continue;
            if (n < 50 && robust != 0) /* 8 points with outliers: no consensus to find */
                continue;
            fmat_calls(e, n, method, robust);
        }
    utility_calls(n);
    epi_fmat_free(e);
    watching = 0;
    CHECK_NO_FAILURE();
    printf("fmat  N = %4zu: peak %7zu bytes, bound %7zu, %ld allocations, %ld malloc calls%s\n", n, a.peak,
           epi_fmat_memory_bound(n), a.allocs, sys_calls, INTERPOSED ? "" : " (not counted: no interposition)");
    ck_assert_int_eq(sys_calls, 0);
    ck_assert_msg(a.peak <= epi_fmat_memory_bound(n), "peak %zu > bound %zu", a.peak, epi_fmat_memory_bound(n));
    ck_assert_msg(a.peak > epi_fmat_memory_bound(n) / 2, "the bound %zu is loose (peak %zu)",
                  epi_fmat_memory_bound(n), a.peak);
    ck_assert_int_eq(a.live, 0);
    ck_assert_int_eq(a.allocs, a.frees);
}
END_TEST

START_TEST(recon_arena)
{
    const size_t n = sizes[_i];
    arena a;
    epi_recon *r;
    int focal;
    make_scene(n);
    arena_init(&a);
    sys_calls = 0;
    watching = 1;
    r = epi_recon_create_with_allocator(arena_alloc, arena_free, &a);
    if (r == NULL) {
        watching = 0;
        ck_abort_msg("cannot create the handle on the arena");
    }
    for (focal = 0; focal <= EPI_FOCAL_KNOWN; focal++)
        recon_calls(r, n, focal, focal == EPI_FOCAL_FREE ? EPI_FMAT_METHOD_EFNS : EPI_FMAT_METHOD_GOLD_STANDARD);
    epi_recon_free(r);
    watching = 0;
    CHECK_NO_FAILURE();
    printf("recon N = %4zu: peak %7zu bytes, bound %7zu, %ld allocations, %ld malloc calls\n", n, a.peak,
           epi_recon_memory_bound(n), a.allocs, sys_calls);
    ck_assert_int_eq(sys_calls, 0);
    ck_assert_msg(a.peak <= epi_recon_memory_bound(n), "peak %zu > bound %zu", a.peak, epi_recon_memory_bound(n));
    ck_assert_msg(a.peak > epi_recon_memory_bound(n) / 2, "the bound %zu is loose (peak %zu)",
                  epi_recon_memory_bound(n), a.peak);
    ck_assert_int_eq(a.live, 0);
}
END_TEST

/* reserve once, then 1000 calls of every kind with n <= N: no allocation */
START_TEST(reserved_steady_state)
{
    const size_t n = 100;
    arena a;
    epi_fmat *e;
    epi_recon *r;
    long before;
    int k;
    make_scene(n);
    arena_init(&a);
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    r = epi_recon_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_ptr_nonnull(e);
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_fmat_reserve(e, n), EPI_OK);
    ck_assert_int_eq(epi_recon_reserve(r, n), EPI_OK);
    before = a.allocs;
    sys_calls = 0;
    watching = 1;
    for (k = 0; k < 1000; k++) {
        size_t m = n - (size_t)(k % 3) * 40; /* 100, 60, 20 points */
        if (k % 10 == 9)
            recon_calls(r, m, k % 5, (k / 10) % 9);
        else if (k % 10 == 8)
            utility_calls(m);
        else
            fmat_calls(e, m, k % 9, (k / 9) % 5);
    }
    watching = 0;
    CHECK_NO_FAILURE();
    printf("reserved N = %zu: %ld allocations and %ld malloc calls in 1000 calls (peak %zu bytes, bounds %zu + %zu)\n",
           n, a.allocs - before, sys_calls, a.peak, epi_fmat_memory_bound(n), epi_recon_memory_bound(n));
    ck_assert_int_eq(a.allocs - before, 0);
    ck_assert_int_eq(sys_calls, 0);
    epi_fmat_free(e);
    epi_recon_free(r);
    ck_assert_int_eq(a.live, 0);
}
END_TEST

/* the arena is really used, and refusing memory is a clean failure */
START_TEST(arena_limits)
{
    arena a;
    epi_fmat *e;
    double F[9];
    make_scene(100);
    ck_assert_ptr_null(epi_fmat_create_with_allocator(NULL, arena_free, &a));
    ck_assert_ptr_null(epi_recon_create_with_allocator(arena_alloc, NULL, &a));
    arena_init(&a);
    a.cap = epi_fmat_memory_bound(0) + HDR; /* room for the handle only */
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(a.allocs, 1);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, T1, T2, 100, F), EPI_E_NO_MEMORY);
    ck_assert_int_eq(epi_fmat_reserve(e, 100), EPI_E_NO_MEMORY);
    ck_assert_int_eq(epi_fmat_reserve(e, SIZE_MAX / 2), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, T1, T2, 100, F), EPI_OK); /* EFNS needs no workspace */
    epi_fmat_free(e);
    ck_assert_int_eq(a.live, 0);
    printf("handles alone: epi_fmat %zu bytes, epi_recon %zu bytes (memory_bound(0))\n", epi_fmat_memory_bound(0),
           epi_recon_memory_bound(0));
    ck_assert_int_eq(epi_fmat_memory_bound(SIZE_MAX / 2), 0);
    ck_assert_int_eq(epi_recon_memory_bound(SIZE_MAX / 2), 0);
    /* near the largest n the checks accept, the sums overflow: 0, never a wrapped value */
    ck_assert_int_eq(epi_fmat_memory_bound(SIZE_MAX / 64), 0);
    ck_assert_int_eq(epi_recon_memory_bound(SIZE_MAX / 64), 0);
    ck_assert_uint_ge(epi_fmat_memory_bound(SIZE_MAX / 256), 124 * (SIZE_MAX / 256));
    ck_assert_uint_ge(epi_recon_memory_bound(SIZE_MAX / 256), 177 * (SIZE_MAX / 256));
    arena_init(&a);
    e = epi_fmat_create_with_allocator(arena_alloc, arena_free, &a);
    ck_assert_int_eq(epi_fmat_reserve(e, SIZE_MAX / 64), EPI_E_NO_MEMORY); /* the arena refuses */
    epi_fmat_free(e);
    ck_assert_int_eq(a.live, 0);
    ck_assert_int_eq(epi_fmat_reserve(NULL, 8), EPI_E_INVALID_ARG);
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
 * docs/embedded.md asks for a 32 KiB stack: this is the check. */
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
    double cov[81];
    switch (j->what) {
    case 0: /* every method with LO-RANSAC, then without robust estimation */
        e = epi_fmat_create();
        if (e != NULL) {
            int m;
            for (m = 0; m <= EPI_FMAT_METHOD_GOLD_STANDARD; m++) {
                fmat_calls(e, j->n, m, EPI_FMAT_ROBUST_LO_RANSAC);
                fmat_calls(e, j->n, m, EPI_FMAT_ROBUST_NONE);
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
                recon_calls(r, j->n, f, EPI_FMAT_METHOD_GOLD_STANDARD);
        }
        epi_recon_free(r);
        break;
    default:
        utility_calls(j->n);
        break;
    }
    return NULL;
}

START_TEST(stack_measured)
{
    static const char *names[3] = { "epi_fmat_* (every method, robust and not)", "epi_recon_* (every focal method)",
                                    "the functions without a handle" };
    stack_job j;
    pthread_attr_t at;
    pthread_t th;
    size_t used, k;
    make_scene(100);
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
    tcase_add_loop_test(tc, fmat_arena, 0, 3);
    tcase_add_loop_test(tc, recon_arena, 0, 3);
    tcase_add_test(tc, reserved_steady_state);
    tcase_add_test(tc, arena_limits);
    tcase_add_loop_test(tc, stack_measured, 0, 3);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
