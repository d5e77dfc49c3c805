/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epi_fmat_estimate_batch: many independent F problems in one call.
 *
 * Each worker owns a clone of the caller's handle whose allocations come
 * from a few reusable blocks (the arena below), so that once a worker has
 * seen its largest pair nothing more is allocated. Workers take chunks of
 * pairs from a shared counter. Pair k's result depends only on its data,
 * the parameters and k (its seed is (seed + k) mod 2^53), so which worker
 * takes which pair changes nothing: results are bit-identical for every
 * worker count.
 */
#include <stdint.h>
#include <string.h>

#ifdef EPI_HAVE_PTHREADS
#  include <pthread.h>
#endif

#include "batch.h"

#define EPI__ARENA_SLOTS 8   /* a handle, its mask, robust scratch, Gold-Standard corrections: 4 live at most */
#define EPI__BATCH_CHUNK 4   /* pairs taken at a time: small, pairs vary in cost */
#define EPI__SEED_MASK ((((uint64_t)1) << 53) - 1) /* EPI_FMAT_SEED holds integers below 2^53 */

/* ---------------------------------------------------------------------
 * Arena: blocks kept after release and handed out again to any request
 * they can hold (the smallest that fits).
 * --------------------------------------------------------------------- */

typedef struct epi__arena_block {
    void *p;
    size_t cap;
    int used;
} epi__arena_block;

typedef struct epi__arena {
    const epi__allocator *parent;
    epi__arena_block b[EPI__ARENA_SLOTS];
} epi__arena;

static void *epi__arena_alloc(void *ctx, size_t size)
{
    epi__arena *a = (epi__arena *)ctx;
    int i, best = -1, spare = -1;
    for (i = 0; i < EPI__ARENA_SLOTS; i++) {
        const epi__arena_block *b = &a->b[i];
        if (b->used)
            continue;
        if (b->p != NULL && b->cap >= size && (best < 0 || b->cap < a->b[best].cap))
            best = i;
        /* a slot to (re)fill: an empty one, else the smallest free block */
        if (spare < 0 || (a->b[spare].p != NULL && (b->p == NULL || b->cap < a->b[spare].cap)))
            spare = i;
    }
    if (best < 0) {
        epi__arena_block *b;
        if (spare < 0)
            return NULL;
        b = &a->b[spare];
        epi__release(a->parent, b->p);
        b->cap = 0;
        b->p = epi__alloc_array(a->parent, size, 1);
        if (b->p == NULL)
            return NULL;
        b->cap = size;
        best = spare;
    }
    a->b[best].used = 1;
    return a->b[best].p;
}

static void epi__arena_release(void *ctx, void *ptr)
{
    epi__arena *a = (epi__arena *)ctx;
    int i;
    for (i = 0; i < EPI__ARENA_SLOTS; i++)
        if (a->b[i].p == ptr)
            a->b[i].used = 0;
}

static void epi__arena_destroy(epi__arena *a)
{
    int i;
    for (i = 0; i < EPI__ARENA_SLOTS; i++) {
        epi__release(a->parent, a->b[i].p);
        a->b[i].p = NULL;
        a->b[i].cap = 0;
    }
}

/* ---------------------------------------------------------------------
 * Workers
 * --------------------------------------------------------------------- */

typedef struct epi__batch_job {
    const double *x1, *x2;
    const size_t *off;
    size_t npairs;
    double *F;
    epi_status *st;
    unsigned char *mask;
    double *res;
    uint64_t seed;
    int threaded;
#ifdef EPI_HAVE_PTHREADS
    pthread_mutex_t lock;
#endif
    size_t next; /* first pair not yet taken */
} epi__batch_job;

typedef struct epi__batch_worker {
    epi__batch_job *job;
    epi__arena arena;
    epi_fmat *h;
    size_t nfail, nwarn;
    size_t first_fail; /* npairs: none */
    epi__msg first_msg;
} epi__batch_worker;

/* the pointer of a pair with no correspondences when x1, x2 are NULL */
static const double epi__no_points[2] = { 0.0, 0.0 };

static int epi__batch_take(epi__batch_job *j, size_t *begin, size_t *end)
{
    int more;
#ifdef EPI_HAVE_PTHREADS
    if (j->threaded)
        pthread_mutex_lock(&j->lock);
#endif
    *begin = j->next;
    more = *begin < j->npairs;
    if (more) {
        *end = j->npairs - *begin > EPI__BATCH_CHUNK ? *begin + EPI__BATCH_CHUNK : j->npairs;
        j->next = *end;
    }
#ifdef EPI_HAVE_PTHREADS
    if (j->threaded)
        pthread_mutex_unlock(&j->lock);
#endif
    return more;
}

static void epi__batch_pair(epi__batch_worker *w, size_t k)
{
    const epi__batch_job *j = w->job;
    const size_t o = j->off[k], m = j->off[k + 1] - o;
    const double *p1 = j->x1 != NULL ? j->x1 + 2 * o : epi__no_points;
    const double *p2 = j->x2 != NULL ? j->x2 + 2 * o : epi__no_points;
    double F[9], r;
    epi_status s = epi_fmat_set_param(w->h, EPI_FMAT_SEED, (double)((j->seed + (uint64_t)k) & EPI__SEED_MASK));
    if (s >= 0)
        s = epi_fmat_estimate(w->h, p1, p2, m, F);
    if (s >= 0) {
        memcpy(j->F + 9 * k, F, sizeof F);
        if (j->mask != NULL)
            (void)epi_fmat_inliers(w->h, j->mask + o, m);
        if (j->res != NULL && epi_fmat_get_info(w->h, EPI_FMAT_INFO_RESIDUAL, &r) == EPI_OK)
            j->res[k] = r;
        w->nwarn += s > 0;
    } else {
        w->nfail++;
        if (k < w->first_fail) { /* workers take pairs in increasing order */
            w->first_fail = k;
            (void)epi__fail(&w->first_msg, s, "%s", epi_fmat_last_message(w->h));
        }
    }
    j->st[k] = s;
}

static void *epi__batch_run(void *arg)
{
    epi__batch_worker *w = (epi__batch_worker *)arg;
    size_t b, e, k;
    while (epi__batch_take(w->job, &b, &e))
        for (k = b; k < e; k++)
            epi__batch_pair(w, k);
    return NULL;
}

/* ---------------------------------------------------------------------
 * The entry point
 * --------------------------------------------------------------------- */

/* outputs against inputs and against each other */
static int epi__batch_aliased(const void *const *p, const size_t *len, int nout, int nall)
{
    int a, b;
    for (a = 0; a < nout; a++)
        for (b = a + 1; b < nall; b++)
            if (epi__overlaps(p[a], len[a], p[b], len[b]))
                return 1;
    return 0;
}

static epi_status epi__batch_check(epi__msg *msg, const double *x1, const double *x2, const size_t *offsets,
                                   size_t npairs, int threads, const double *F_out, const epi_status *status_out,
                                   const unsigned char *mask_out, const double *residual_out)
{
    size_t k, total;
    const void *p[7];
    size_t len[7];
    EPI_FAIL_IF(offsets == NULL || F_out == NULL || status_out == NULL, msg, EPI_E_INVALID_ARG,
                "offsets, F_out and status_out must not be NULL");
    EPI_FAIL_IF(threads < 0 || threads > EPI_BATCH_MAX_THREADS, msg, EPI_E_INVALID_ARG,
                "threads = %d is outside [0, %d]", threads, EPI_BATCH_MAX_THREADS);
    /* 9 doubles of F per pair; npairs + 1 offsets */
    EPI_FAIL_IF(npairs > SIZE_MAX / (9 * sizeof(double)) - 1, msg, EPI_E_OVERFLOW,
                "npairs = %zu: array sizes overflow", npairs);
    EPI_FAIL_IF(offsets[0] != 0, msg, EPI_E_INVALID_ARG, "offsets[0] = %zu, must be 0", offsets[0]);
    for (k = 0; k < npairs; k++)
        EPI_FAIL_IF(offsets[k + 1] < offsets[k], msg, EPI_E_INVALID_ARG,
                    "offsets decrease at pair %zu (%zu, then %zu): pairs would overlap", k, offsets[k],
                    offsets[k + 1]);
    total = offsets[npairs];
    /* the bound of a single estimate (epi__check_points) */
    EPI_FAIL_IF(total > SIZE_MAX / (8 * sizeof(double)), msg, EPI_E_OVERFLOW,
                "offsets[npairs] = %zu correspondences: array sizes overflow", total);
    EPI_FAIL_IF(total > 0 && (x1 == NULL || x2 == NULL), msg, EPI_E_INVALID_ARG,
                "x1 and x2 must not be NULL (%zu correspondences)", total);
    p[0] = F_out;
    len[0] = 9 * npairs * sizeof(double);
    p[1] = status_out;
    len[1] = npairs * sizeof(epi_status);
    p[2] = mask_out;
    len[2] = total;
    p[3] = residual_out;
    len[3] = npairs * sizeof(double);
    p[4] = x1;
    len[4] = 2 * total * sizeof(double);
    p[5] = x2;
    len[5] = 2 * total * sizeof(double);
    p[6] = offsets;
    len[6] = (npairs + 1) * sizeof(size_t);
    EPI_FAIL_IF(epi__batch_aliased(p, len, 4, 7), msg, EPI_E_ALIASING,
                "an output (F_out, status_out, mask_out, residual_out) overlaps an input or another output");
    return EPI_OK;
}

/* Set up to nw workers; returns how many were (0: out of memory). */
static size_t epi__batch_setup(const epi_fmat *est, epi__batch_worker *ws, size_t nw, epi__batch_job *job)
{
    size_t i;
    for (i = 0; i < nw; i++) {
        epi__batch_worker *w = &ws[i];
        epi__allocator a;
        memset(w, 0, sizeof *w);
        w->job = job;
        w->arena.parent = epi__fmat_allocator(est);
        w->first_fail = job->npairs;
        a.alloc = epi__arena_alloc;
        a.release = epi__arena_release;
        a.ctx = &w->arena;
        w->h = epi__fmat_clone(est, &a);
        if (w->h == NULL) {
            epi__arena_destroy(&w->arena);
            break;
        }
    }
    return i;
}

/* Run the workers: ws[0] on the calling thread, the others on threads
 * started here (as many as could be started). */
static void epi__batch_execute(const epi__allocator *al, epi__batch_worker *ws, size_t nw, epi__batch_job *job)
{
#ifdef EPI_HAVE_PTHREADS
    pthread_t *tid = nw > 1 ? (pthread_t *)epi__alloc_array(al, nw, sizeof(pthread_t)) : NULL;
    size_t started = 1, i;
    if (tid != NULL && pthread_mutex_init(&job->lock, NULL) == 0) {
        job->threaded = 1;
        for (; started < nw; started++)
            if (pthread_create(&tid[started], NULL, epi__batch_run, &ws[started]) != 0)
                break;
    }
    (void)epi__batch_run(&ws[0]);
    for (i = 1; i < started; i++)
        (void)pthread_join(tid[i], NULL);
    if (job->threaded)
        (void)pthread_mutex_destroy(&job->lock);
    epi__release(al, tid);
#else
    (void)al;
    (void)nw;
    (void)epi__batch_run(&ws[0]);
#endif
}

epi_status epi_fmat_estimate_batch(epi_fmat *est, const double *x1, const double *x2, const size_t *offsets,
                                   size_t npairs, int threads, double *F_out, epi_status *status_out,
                                   unsigned char *mask_out, double *residual_out)
{
    epi__msg *msg;
    const epi__allocator *al;
    epi__batch_job job;
    epi__batch_worker *ws;
    size_t nw, i, nfail = 0, nwarn = 0, first = npairs, wfirst = 0;
    double seed;

    if (est == NULL)
        return EPI_E_INVALID_ARG;
    msg = epi__fmat_reset(est);
    EPI_TRY(epi__batch_check(msg, x1, x2, offsets, npairs, threads, F_out, status_out, mask_out, residual_out));
    if (npairs == 0)
        return EPI_OK;
    al = epi__fmat_allocator(est);
    (void)epi_fmat_get_param(est, EPI_FMAT_SEED, &seed);
    memset(&job, 0, sizeof job);
    job.x1 = x1;
    job.x2 = x2;
    job.off = offsets;
    job.npairs = npairs;
    job.F = F_out;
    job.st = status_out;
    job.mask = mask_out;
    job.res = residual_out;
    job.seed = (uint64_t)seed;
    nw = threads > 1 ? (size_t)threads : 1;
    if (nw > (npairs + EPI__BATCH_CHUNK - 1) / EPI__BATCH_CHUNK)
        nw = (npairs + EPI__BATCH_CHUNK - 1) / EPI__BATCH_CHUNK;
    ws = (epi__batch_worker *)epi__alloc_array(al, nw, sizeof(epi__batch_worker));
    EPI_FAIL_IF(ws == NULL, msg, EPI_E_NO_MEMORY, "cannot allocate %zu batch workers", nw);
    nw = epi__batch_setup(est, ws, nw, &job);
    if (nw == 0) {
        epi__release(al, ws);
        return epi__fail(msg, EPI_E_NO_MEMORY, "cannot allocate a batch worker's handle");
    }
    epi__batch_execute(al, ws, nw, &job);
    for (i = 0; i < nw; i++) {
        nfail += ws[i].nfail;
        nwarn += ws[i].nwarn;
        if (ws[i].first_fail < first) {
            first = ws[i].first_fail;
            wfirst = i;
        }
    }
    if (nfail > 0)
        (void)epi__fail(msg, EPI_OK, "%zu of %zu pairs failed, %zu warned; the first failure, pair %zu (status %d): %s",
                        nfail, npairs, nwarn, first, (int)status_out[first], ws[wfirst].first_msg.text);
    else if (nwarn > 0)
        (void)epi__fail(msg, EPI_OK, "%zu of %zu pairs warned (status_out); none failed", nwarn, npairs);
    for (i = 0; i < nw; i++) {
        epi_fmat_free(ws[i].h);
        epi__arena_destroy(&ws[i].arena);
    }
    epi__release(al, ws);
    return EPI_OK;
}
