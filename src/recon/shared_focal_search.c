/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The robust search of one camera with an unknown focal length (f1 = f2,
 * principal points known): every hypothesis has the model's 6 degrees of
 * freedom. A sample of 7 correspondences gives up to three F (the 7-point
 * solver of src/fmat, in the frame centred at the principal points and
 * divided by the points' RMS radius s); each gives the shared focal length
 * of the fixed focal length method (001 eqs. 4.34-4.39), a hypothesis
 * with an imaginary focal length or one outside [EPI__SF_FMIN, EPI__SF_FMAX]
 * x s being dropped; E = K^T F K is projected onto the essential matrices
 * (singular values 1, 1, 0) and the hypothesis (f, E) is scored by the
 * Sampson distances in pixels of K2^-T E K1^-1 with the cost rules of
 * the 5-point search (src/emat/robust_e.c: RANSAC, MSAC, and a point
 * within the threshold but behind a camera costing as an outlier). So a
 * 7-DOF F that a mismatch bent is judged by the 6-DOF model it implies,
 * which rejects what F alone would accept: on scenes dominated by one
 * plane a mismatch off the plane is fitted by F's spare degree of freedom.
 * LO-RANSAC refits each sample beating the best raw score on its inliers
 * by the least squares of (f, R, t) (shared_focal_refine.c). With the
 * automatic threshold the search starts at EPI__SF_AUTO_START px and is
 * repeated at 3 x the noise level under its best hypothesis
 * (src/emat/noise_e.c) until that settles within a factor EPI__SF_SETTLE.
 * The best hypothesis is finally refitted on its inliers while the inlier
 * set changes.
 */
#include "../emat/emat.h"
#include "../fmat/methods.h"
#include "shared_focal.h"

#define EPI__SF_SAMPLE 7
#define EPI__SF_FMIN 0.05     /* plausible f / s: a field of view below about 175 degrees */
#define EPI__SF_FMAX 200.0    /* ... and above about 0.5 degree */
#define EPI__SF_LO_ROUNDS 2   /* refits of a new best */
#define EPI__SF_LO_ITER 8     /* Levenberg-Marquardt steps in each */
#define EPI__SF_LO_SLACK 1.1  /* a sample within this factor of the best raw score is refitted too */
#define EPI__SF_AUTO_START 1.0 /* px */
#define EPI__SF_AUTO_LO 0.25  /* px: the automatic threshold stays within [LO, HI] */
#define EPI__SF_AUTO_HI 20.0
#define EPI__SF_SETTLE 1.25
#define EPI__SF_ROUNDS 4      /* searches at most */
#define EPI__SF_REFITS 3      /* final refits while the inlier set changes */
/* Samples drawn at least in each search (at most robust_max_trials): on
 * plane-dominated pairs most all-inlier samples fix nothing off the plane,
 * and with f unknown a depth-reversed pose (t nearly opposite, f 20-40%
 * off, every point in front) scores close to the true one, so the
 * confidence bound stops long before the best hypothesis is found
 * (bench/focal/realpairs_focal.py: the pose accuracy on the real pairs
 * still grows from 5000 to 10000 samples). */
#define EPI__SF_MIN_TRIALS 10000.0

typedef struct epi__sf_state {
    const double *x1, *x2;
    size_t n;
    const double *pp1, *pp2;
    double s;              /* RMS radius of the centred points, px */
    double *q;             /* 4n: centred points / s for the 7-point solver (q1 2n, q2 2n) */
    double *y;             /* 4n: normalised points K^-1 x for the current f */
    double f_y;            /* the f of y (0: none) */
    double Ki1[9], Ki2[9]; /* K^-1 of the current f */
    epi__emat_search es;   /* the cost rules and their scratch */
    size_t *idx;
    int max_iter;
} epi__sf_state;

size_t epi__sf_memory(size_t n)
{
    size_t b = epi__ws_bytes(8 * n, sizeof(double));
    b = epi__size_add(b, epi__ws_bytes(n, sizeof(size_t)));
    return epi__size_add(b, epi__ws_bytes(2 * n, 1));
}

/* the cameras of f; y recomputed when the cheirality is asked */
static void epi__sf_use(epi__sf_state *st, double f, int need_y)
{
    double K[9];
    size_t i;
    epi__camera_ideal(f, st->pp1, K);
    (void)epi__emat_kinv(K, st->Ki1);
    epi__camera_ideal(f, st->pp2, K);
    (void)epi__emat_kinv(K, st->Ki2);
    if (!need_y || st->f_y == f)
        return;
    for (i = 0; i < st->n; i++) {
        st->y[2 * i] = (st->x1[2 * i] - st->pp1[0]) / f;
        st->y[2 * i + 1] = (st->x1[2 * i + 1] - st->pp1[1]) / f;
        st->y[2 * st->n + 2 * i] = (st->x2[2 * i] - st->pp2[0]) / f;
        st->y[2 * st->n + 2 * i + 1] = (st->x2[2 * i + 1] - st->pp2[1]) / f;
    }
    st->f_y = f;
}

/* cost of (f, E) under the search's rules, stopped above bound */
static double epi__sf_score(epi__sf_state *st, double f, const double E[9], double bound)
{
    double c;
    epi__sf_use(st, f, 0);
    c = epi__emat_cost(&st->es, E, bound);
    if (!(c < bound))
        return c;
    epi__sf_use(st, f, 1);
    return epi__emat_cost_front(&st->es, E, bound);
}

/* the hypothesis of a 7-point G (centred frame / s): f in px and the
 * projected E. @return 0, or -1 (no plausible real focal length) */
static int epi__sf_hypothesis(const epi__sf_state *st, const double G[9], double *f, double E[9])
{
    static const double zero[2] = { 0.0, 0.0 };
    const epi__degen dg = { EPI__DEGEN_Z_DEFAULT, EPI__DEGEN_TOL_DEFAULT };
    double g[2], U[9], sv[3], V[9], D[9];
    int i, j;
    if (epi__focal_compute(NULL, EPI_FOCAL_FIXED, G, zero, zero, NULL, 1.0, &dg, g, NULL) != EPI_OK ||
        !(g[0] >= EPI__SF_FMIN && g[0] <= EPI__SF_FMAX))
        return -1;
    /* E = diag(g, g, 1) G diag(g, g, 1) in the centred frame / s */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            D[3 * i + j] = G[3 * i + j] * (i < 2 ? g[0] : 1.0) * (j < 2 ? g[0] : 1.0);
    if (epi__la_svd3(D, U, sv, V) != EPI_OK || !(sv[1] > 0.0))
        return -1;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            E[3 * i + j] = U[3 * i] * V[3 * j] + U[3 * i + 1] * V[3 * j + 1];
    *f = g[0] * st->s;
    return 0;
}

/* LO: refit (f, E) on its inliers, keep what scores better */
static void epi__sf_local(epi__sf_state *st, double *f, double E[9], double *cost)
{
    int round;
    for (round = 0; round < EPI__SF_LO_ROUNDS; round++) {
        epi__sf_problem pb;
        double R[9], t[3], J, fn = *f, En[9], cn;
        size_t m, front;
        epi__sf_use(st, *f, 1);
        m = epi__emat_inliers_of(st->x1, st->x2, st->n, st->Ki1, st->Ki2, E, st->es.t2, st->es.mask, st->idx);
        if (m < 8 || epi__emat_pose_select(E, st->y, st->y + 2 * st->n, st->n, st->es.mask, R, t, &front) != 0)
            return;
        pb.x1 = st->x1; pb.x2 = st->x2; pb.pp1 = st->pp1; pb.pp2 = st->pp2; pb.idx = st->idx; pb.m = m;
        if (epi__sf_refine(&pb, EPI__SF_LO_ITER, &fn, R, t, &J) != EPI_OK || !(fn >= EPI__SF_FMIN * st->s) ||
            !(fn <= EPI__SF_FMAX * st->s))
            return;
        epi__emat_e_from_pose(R, t, En);
        (void)epi__normalize9(En);
        cn = epi__sf_score(st, fn, En, *cost);
        if (!(cn < *cost))
            return;
        *f = fn;
        memcpy(E, En, sizeof En);
        *cost = cn;
    }
}

/* Wald's sequential test of a hypothesis (Chum & Matas 2008, as in
 * src/fmat/robust/score.c): points in a fixed scrambled order, the
 * likelihood ratio of "bad" (a point is within the threshold with
 * probability EPI__SF_SPRT_DELTA) over "good" (probability eps, the best's
 * inlier share) updated per point; the hypothesis is dropped once it
 * exceeds EPI__SF_SPRT_A, a good one with probability about 1 / A.
 * @return 1 to score the hypothesis, 0 to drop it. */
#define EPI__SF_SPRT_A 1000.0
#define EPI__SF_SPRT_DELTA 0.05
#define EPI__SF_SPRT_STRIDE 7919 /* a prime: i -> (j * STRIDE) mod n visits every point when n is not its multiple */
/* The step of that order: STRIDE mod n, or 1 when n is a multiple of
 * STRIDE (or STRIDE of n), by subtraction: a run-time division pulls
 * libgcc's division routines, which can raise SIGFPE, into the library on
 * 32-bit ARM (the silence check of tests/reliability). */
static size_t epi__sf_sprt_step(size_t n)
{
    size_t r;
    if (n == 0)
        return 1;
    if (n > EPI__SF_SPRT_STRIDE) {
        for (r = n; r >= EPI__SF_SPRT_STRIDE; r -= EPI__SF_SPRT_STRIDE) /* n mod STRIDE */
            ;
        return r == 0 ? 1 : EPI__SF_SPRT_STRIDE;
    }
    for (r = EPI__SF_SPRT_STRIDE; r >= n; r -= n) /* STRIDE mod n */
        ;
    return r == 0 ? 1 : r;
}

static int epi__sf_sprt(const epi__sf_state *st, double f, const double E[9], double eps)
{
    double F[9], lam = 1.0, up, down;
    size_t j, i = 0, step = epi__sf_sprt_step(st->n);
    if (!(eps > EPI__SF_SPRT_DELTA) || eps >= 1.0)
        return 1;
    up = (1.0 - EPI__SF_SPRT_DELTA) / (1.0 - eps);
    down = EPI__SF_SPRT_DELTA / eps;
    {
        double K[9], Ki1[9], Ki2[9];
        epi__camera_ideal(f, st->pp1, K);
        (void)epi__emat_kinv(K, Ki1);
        epi__camera_ideal(f, st->pp2, K);
        (void)epi__emat_kinv(K, Ki2);
        epi__emat_f_from_e(E, Ki1, Ki2, F);
    }
    for (j = 0; j < st->n; j++) {
        lam *= epi__emat_sampson2(F, st->x1 + 2 * i, st->x2 + 2 * i) <= st->es.t2 ? down : up;
        if (lam > EPI__SF_SPRT_A)
            return 0;
        i += step;
        if (i >= st->n)
            i -= st->n;
    }
    return 1;
}

/* one search at the squared threshold st->es.t2 */
static epi_status epi__sf_run(epi__sf_state *st, double least, double *f_out, double E_out[9], long *trials_out)
{
    const int lo = st->es.kind == EPI_EMAT_ROBUST_LO_RANSAC;
    double best = HUGE_VAL, raw = HUGE_VAL, needed = st->es.max_trials, fbest = 0.0, Ebest[9], eps = 0.0;
    long trials = 0;
    while (((double)trials < needed || (double)trials < least) && (double)trials < st->es.max_trials) {
        size_t smp[EPI__SF_SAMPLE];
        double q1[2 * EPI__SF_SAMPLE], q2[2 * EPI__SF_SAMPLE], G[27], Ec[9], fc = 0.0,
               bound = lo ? EPI__SF_LO_SLACK * raw : best;
        int k, count, have = 0;
        epi__rng_distinct(st->es.rng, st->n, EPI__SF_SAMPLE, smp);
        trials++;
        for (k = 0; k < EPI__SF_SAMPLE; k++) {
            memcpy(q1 + 2 * k, st->q + 2 * smp[k], 2 * sizeof(double));
            memcpy(q2 + 2 * k, st->q + 2 * st->n + 2 * smp[k], 2 * sizeof(double));
        }
        count = epi__seven_point_solve(q1, q2, G);
        for (k = 0; k < count; k++) {
            double f, E[9], c;
            if (epi__sf_hypothesis(st, G + 9 * k, &f, E) != 0 || !epi__sf_sprt(st, f, E, eps))
                continue;
            c = epi__sf_score(st, f, E, bound);
            if (c < bound) {
                bound = c;
                fc = f;
                memcpy(Ec, E, sizeof Ec);
                have = 1;
            }
        }
        if (!have)
            continue;
        {
            double c = bound;
            if (lo) {
                if (bound < raw)
                    raw = bound;
                epi__sf_local(st, &fc, Ec, &c);
            }
            if (c < best) {
                size_t m;
                best = c;
                fbest = fc;
                memcpy(Ebest, Ec, sizeof Ebest);
                epi__sf_use(st, fbest, 0);
                m = epi__emat_inliers_of(st->x1, st->x2, st->n, st->Ki1, st->Ki2, Ebest, st->es.t2, st->es.mask,
                                         NULL);
                eps = (double)m / (double)st->n;
                needed = epi__trials_needed(st->es.confidence, eps, EPI__SF_SAMPLE);
            }
        }
    }
    *trials_out = trials;
    if (!(fbest > 0.0))
        return EPI_E_DEGENERATE;
    *f_out = fbest;
    memcpy(E_out, Ebest, sizeof Ebest);
    return EPI_OK;
}

static double epi__sf_clamp(double v) { return v < EPI__SF_AUTO_LO ? EPI__SF_AUTO_LO : (v > EPI__SF_AUTO_HI ? EPI__SF_AUTO_HI : v); }

/* the searches of the automatic threshold (one with a given threshold);
 * *thr ends as the threshold used */
static epi_status epi__sf_search_auto(epi__sf_state *st, double least, double *thr, double *f, double E[9],
                                      double *trials)
{
    const int automatic = *thr == 0.0;
    int round, widened = 0;
    epi_status s = EPI_OK;
    *trials = 0.0;
    if (automatic)
        *thr = EPI__SF_AUTO_START;
    for (round = 0; round < EPI__SF_ROUNDS; round++) {
        long k = 0;
        int few = 0;
        double tn;
        st->es.t2 = *thr * *thr;
        s = epi__sf_run(st, least, f, E, &k);
        *trials += (double)k;
        if (s != EPI_OK || !automatic)
            return s;
        epi__sf_use(st, *f, 0);
        tn = 3.0 * epi__emat_noise_level(st->x1, st->x2, st->n, st->Ki1, st->Ki2, E, *thr, &few);
        if (few && !widened) { /* too few points within the threshold to measure: widen it once */
            tn = 2.0 * *thr;
            widened = 1;
        } else if (few) {
            return s; /* a handful of inliers: keep this threshold */
        }
        tn = epi__sf_clamp(tn);
        if (tn <= EPI__SF_SETTLE * *thr && tn * EPI__SF_SETTLE >= *thr) {
            *thr = tn;
            st->es.t2 = tn * tn;
            return s;
        }
        *thr = tn;
    }
    st->es.t2 = *thr * *thr;
    return s;
}

/* the inliers of (f, R, t): within the threshold and in front; @return their number */
static size_t epi__sf_inliers(epi__sf_state *st, double f, const double R[9], const double t[3], unsigned char *mask)
{
    double E[9];
    size_t i, m = 0;
    epi__emat_e_from_pose(R, t, E);
    epi__sf_use(st, f, 1);
    (void)epi__emat_inliers_of(st->x1, st->x2, st->n, st->Ki1, st->Ki2, E, st->es.t2, mask, NULL);
    for (i = 0; i < st->n; i++) {
        mask[i] = (unsigned char)(mask[i] && epi__emat_in_front(R, t, st->y + 2 * i, st->y + 2 * st->n + 2 * i));
        m += mask[i];
    }
    return m;
}

/* the final refits of the best hypothesis on its inliers while they change */
static void epi__sf_final(epi__sf_state *st, unsigned char *mask, epi__sf_result *res)
{
    unsigned char *m2 = st->es.mask;
    size_t m = epi__sf_inliers(st, res->f, res->R, res->t, mask), m0 = m;
    int r;
    for (r = 0; r < EPI__SF_REFITS; r++) {
        epi__sf_problem pb;
        double f = res->f, R[9], t[3], J;
        size_t i, j = 0, mn;
        int same = 1;
        for (i = 0; i < st->n; i++)
            if (mask[i])
                st->idx[j++] = i;
        pb.x1 = st->x1; pb.x2 = st->x2; pb.pp1 = st->pp1; pb.pp2 = st->pp2; pb.idx = st->idx; pb.m = m;
        memcpy(R, res->R, sizeof R);
        memcpy(t, res->t, sizeof t);
        if (m < 8 || epi__sf_refine(&pb, st->max_iter, &f, R, t, &J) != EPI_OK ||
            !(f >= EPI__SF_FMIN * st->s && f <= EPI__SF_FMAX * st->s))
            break;
        mn = epi__sf_inliers(st, f, R, t, m2);
        if (2 * mn < m0) /* a refit that loses half of the search's inliers is not trusted */
            break;
        res->f = f;
        memcpy(res->R, R, sizeof R);
        memcpy(res->t, t, sizeof t);
        for (i = 0; i < st->n; i++)
            same &= m2[i] == mask[i];
        memcpy(mask, m2, st->n);
        m = mn;
        if (same)
            break;
    }
    res->inliers = m;
}

epi_status epi__sf_search(epi__msg *msg, const epi__allocator *a, const epi__recon_robust_config *rc,
                          const double *x1, const double *x2, size_t n, const double pp1[2], const double pp2[2],
                          int max_iter, unsigned char *mask, epi__sf_result *res)
{
    epi__sf_state st;
    uint64_t rng;
    double *buf, ss = 0.0, thr = rc->threshold, f = 0.0, E[9];
    size_t i, front;
    epi_status s;
    memset(&st, 0, sizeof st);
    buf = (double *)epi__alloc_array(a, n, 8 * sizeof(double) + sizeof(size_t) + 2);
    EPI_FAIL_IF(buf == NULL, msg, EPI_E_NO_MEMORY, "shared-focal search: cannot allocate buffers for %zu points", n);
    st.x1 = x1; st.x2 = x2; st.n = n; st.pp1 = pp1; st.pp2 = pp2; st.max_iter = max_iter;
    st.q = buf;
    st.y = buf + 4 * n;
    st.idx = (size_t *)(void *)(buf + 8 * n);
    for (i = 0; i < n; i++) {
        double a1 = x1[2 * i] - pp1[0], b1 = x1[2 * i + 1] - pp1[1];
        double a2 = x2[2 * i] - pp2[0], b2 = x2[2 * i + 1] - pp2[1];
        ss += a1 * a1 + b1 * b1 + a2 * a2 + b2 * b2;
    }
    st.s = sqrt(ss / (2.0 * (double)n));
    if (!(st.s > 0.0) || !isfinite(st.s))
        st.s = 1.0;
    for (i = 0; i < n; i++) {
        st.q[2 * i] = (x1[2 * i] - pp1[0]) / st.s;
        st.q[2 * i + 1] = (x1[2 * i + 1] - pp1[1]) / st.s;
        st.q[2 * n + 2 * i] = (x2[2 * i] - pp2[0]) / st.s;
        st.q[2 * n + 2 * i + 1] = (x2[2 * i + 1] - pp2[1]) / st.s;
    }
    st.es.x1 = x1; st.es.x2 = x2; st.es.y1 = st.y; st.es.y2 = st.y + 2 * n; st.es.n = n;
    st.es.Ki1 = st.Ki1; st.es.Ki2 = st.Ki2;
    st.es.kind = rc->kind == EPI_RECON_ROBUST_LO_RANSAC ? EPI_EMAT_ROBUST_LO_RANSAC : rc->kind;
    st.es.confidence = rc->confidence;
    st.es.max_trials = rc->max_trials;
    st.es.max_iter = max_iter;
    st.es.tol = 1e-10;
    epi__rng_seed(&rng, (uint64_t)rc->seed);
    st.es.rng = &rng;
    st.es.idx = st.idx;
    st.es.mask = (unsigned char *)(void *)(st.idx + n);
    s = epi__sf_search_auto(&st, EPI__SF_MIN_TRIALS, &thr, &f, E, &res->trials);
    if (s != EPI_OK) {
        epi__release(a, buf);
        return epi__fail(msg, EPI_E_DEGENERATE,
                         "shared-focal search: no sample of 7 out of %.0f gave a plausible real focal length",
                         res->trials);
    }
    res->f = f;
    res->t_used = thr;
    epi__sf_use(&st, f, 1);
    (void)epi__emat_inliers_of(x1, x2, n, st.Ki1, st.Ki2, E, st.es.t2, st.es.mask, NULL);
    if (epi__emat_pose_select(E, st.y, st.y + 2 * n, n, st.es.mask, res->R, res->t, &front) != 0) {
        epi__release(a, buf);
        return epi__fail(msg, EPI_E_DEGENERATE, "shared-focal search: its best E has no pose");
    }
    epi__sf_final(&st, mask, res);
    epi__sf_use(&st, res->f, 0);
    epi__emat_e_from_pose(res->R, res->t, E);
    {
        int few = 0;
        res->sigma = epi__emat_noise_level(x1, x2, n, st.Ki1, st.Ki2, E, thr / 3.0, &few);
    }
    epi__sf_fmat(res->f, pp1, pp2, res->R, res->t, res->F);
    epi__release(a, buf);
    return EPI_OK;
}
