/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Robust estimation, the outer loop: the points in a random order and in
 * the normalised frame, the search for the best hypothesis (search.c), the
 * refit on its inliers (refit.c), and the outputs. robust.h describes the
 * estimators and the stages.
 */
#include <string.h>

#include "robust.h"

void epi__robust_seed(uint64_t *state, uint64_t seed)
{
    epi__rng_seed(state, seed);
}

/* One scratch block: 9n doubles, the final fit's moments (off the stack:
 * the call chains of robust estimation are the library's deepest,
 * tests/stack), 2n indices, 4n bytes (n <= SIZE_MAX / 64
 * is checked by the caller; the handle's workspace is sized by the same
 * EPI__ROBUST_WORK_DOUBLES). @return the block, or NULL. */
static void *epi__rs_scratch(epi__rs *s, const epi__allocator *al)
{
    const size_t n = s->n;
    const size_t nd = EPI__ROBUST_WORK_DOUBLES(n);
    void *block = epi__alloc_array(al, nd, sizeof(double));
    if (block == NULL) {
        epi__fail(s->msg, EPI_E_NO_MEMORY, "cannot allocate the robust estimation's %zu doubles", nd);
        return NULL;
    }
    s->q = (double *)block;
    s->sel = s->q + 4 * n;
    s->xs1 = s->sel + n;
    s->xs2 = s->xs1 + 2 * n;
    s->mom = (epi__fit_moments *)(void *)(s->xs2 + 2 * n);
    s->off = (size_t *)(void *)((double *)(void *)s->mom + EPI__FIT_MOMENTS_DOUBLES);
    s->perm = s->off + n;
    s->m1 = (unsigned char *)(void *)(s->perm + n);
    s->m2 = s->m1 + n;
    s->m3 = s->m2 + n;
    s->m4 = s->m3 + n;
    return block;
}

/* The points in a random order (the sequential test and the early ends of
 * scoring must not see them in the caller's order), centred and divided
 * by f0. */
static void epi__rs_order(epi__rs *s)
{
    const epi__frame *fr = s->fr;
    size_t i;
    epi__robust_seed(s->rng, s->o->seed);
    for (i = 0; i < s->n; i++)
        s->perm[i] = i;
    epi__rng_shuffle(s->rng, s->perm, s->n);
    for (i = 0; i < s->n; i++) {
        const size_t j = s->perm[i];
        s->q[4 * i] = (s->x1[2 * j] - fr->c1x) / fr->f0;
        s->q[4 * i + 1] = (s->x1[2 * j + 1] - fr->c1y) / fr->f0;
        s->q[4 * i + 2] = (s->x2[2 * j] - fr->c2x) / fr->f0;
        s->q[4 * i + 3] = (s->x2[2 * j + 1] - fr->c2y) / fr->f0;
    }
}

epi_status epi__robust_estimate(epi__msg *msg, const epi__allocator *al, const epi__robust_opts *o,
                                const double *x1, const double *x2, size_t n, const epi__frame *fr,
                                epi__robust_fit_fn fit, void *ctx, uint64_t *rng, unsigned char *mask_out,
                                double F_out[9], epi__robust_info *info)
{
    /* the homography transfer is a 2-D residual of two noisy points: twice
     * the squared threshold of the 1-D Sampson distance */
    const double transfer_factor = 2.0;
    const int lmeds = o->kind == EPI_FMAT_ROBUST_LMEDS;
    epi__rs s;
    void *block;
    size_t i;
    double t2 = 0.0, F[9];
    epi_status st;

    memset(&s, 0, sizeof s);
    s.o = o;
    s.n = n;
    s.x1 = x1;
    s.x2 = x2;
    s.fr = fr;
    s.fit = fit;
    s.ctx = ctx;
    s.msg = msg;
    s.rng = rng;
    s.t2 = epi__sq(o->threshold / fr->f0);
    s.tH2 = transfer_factor * s.t2;
    EPI_FAIL_IF(!(s.t2 > 0.0) || !isfinite(s.t2), msg, EPI_E_INVALID_ARG,
                "robust_threshold = %g px is not usable with f0 = %g px", o->threshold, fr->f0);
    block = epi__rs_scratch(&s, al);
    if (block == NULL)
        return EPI_E_NO_MEMORY;
    epi__rs_order(&s);

    st = epi__rs_search(&s);
    if (st >= 0) {
        t2 = lmeds ? epi__lmeds_t2(n, s.score) : s.t2;
        st = epi__rs_refit(&s, t2, F);
    }
    if (st >= 0) {
        double score = epi__rs_score(&s, s.G, HUGE_VAL, NULL);
        for (i = 0; i < n; i++)
            mask_out[s.perm[i]] = s.m1[i];
        memcpy(F_out, F, sizeof F);
        info->inliers = s.count;
        info->trials = s.trials;
        info->degenerate = s.degenerate;
        info->threshold = lmeds ? sqrt(t2) * fr->f0 : o->threshold;
        /* the score of the returned F: RANSAC its inlier count, the others in px^2 */
        info->score = o->kind == EPI_FMAT_ROBUST_RANSAC ? (double)n - score : score * fr->f0 * fr->f0;
    }
    epi__release(al, block);
    return st;
}
