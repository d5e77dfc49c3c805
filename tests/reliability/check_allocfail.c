/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Allocation failure, SQLite style: for every public entry point and for
 * every k, the k-th allocation request fails (once, and in a second pass
 * that one and every later one). The call must then
 *   - return EPI_E_NO_MEMORY (create: NULL),
 *   - leave every output untouched (sentinels) and the handle without a
 *     result, and keep the handle usable: the same call without failures
 *     gives the reference result bit for bit,
 *   - leak nothing: the allocator's live count returns to zero (and
 *     LeakSanitizer agrees in the ASan build),
 * and once k exceeds the number of allocations the call makes, the call
 * must give the reference result. Needs an EPI_TESTING build (the failure
 * injector in src/core/alloc.c) and links the static library.
 */
#include <stdio.h>
#include <stdlib.h>

#include "internal.h"
#include "planar.h"
#include "rel_util.h"

enum {
    S_FMAT_CREATE, S_FMAT_ESTIMATE, S_FMAT_RESULTS, S_KCR, S_SAMPSON, S_SEVEN,
    S_RECON_CREATE, S_RECON_SETUP, S_RECON_RUN, S_RECON_RESULTS,
    S_FOCAL, S_MOTION, S_TRI_OPT, S_TRI_PTS, S_FROM_POSE,
    S_RECON_CAMERAS, /* epi_recon_set_cameras, then the run */
    S_EMAT_CREATE, S_EMAT_ESTIMATE, S_EMAT_RESERVE, S_HMAT_CREATE, S_HMAT_ESTIMATE, S_HMAT_RESERVE
};

typedef struct ctx {
    int scenario, variant;
    epi_fmat *e;
    epi_recon *r;
    epi_emat *em;
    epi_hmat *hm;
    double out[2048];     /* every output of the call, sentinel-filled */
    unsigned char mask[512];
} ctx;

static epi_synth_scene sc;
static double nx1[1024], nx2[1024];
static epi_planar_scene ps; /* for epi_hmat */
static double px1[1024], px2[1024];
static const int robust_modes[4] = { 0, 1, 2, 4 }; /* NONE, RANSAC, MSAC, LO_RANSAC of emat and hmat */

static void data(void)
{
    epi_synth_rng r;
    size_t k;
    /* a general (not fixating) camera pair: every focal method succeeds */
    const double rot[3] = { 0.1, -0.3, 0.05 }, t[3] = { -1, 0.3, 0.4 };
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    epi_synth_project(&sc, rot, t);
    epi_synth_seed(&r, 21);
    epi_synth_noisy(&sc, &r, 0.5, nx1, nx2);
    for (k = 0; k < sc.n; k += 6) /* outliers for the robust variants */
        nx2[2 * k] += 60.0;
    {
        const double prot[3] = { 0.05, -0.1, 0.02 }, pt[3] = { 0.3, 0.05, 0.1 };
        epi_planar_make(&ps, &r, 200, 30.0, prot, pt, 800.0);
        for (k = 0; k < 2 * ps.n; k++) {
            px1[k] = ps.x1[k] + 0.5 * epi_synth_gauss(&r);
            px2[k] = ps.x2[k] + 0.5 * epi_synth_gauss(&r);
        }
        for (k = 0; k < ps.n; k += 7)
            px2[2 * k + 1] -= 45.0;
    }
}

/* camera matrices of the sphere scene, for epi_emat */
static void cameras(double K1[9], double K2[9])
{
    memset(K1, 0, 9 * sizeof(double));
    memset(K2, 0, 9 * sizeof(double));
    K1[0] = K1[4] = sc.f1;
    K1[2] = sc.pp1[0];
    K1[5] = sc.pp1[1];
    K2[0] = K2[4] = sc.f2;
    K2[2] = sc.pp2[0];
    K2[5] = sc.pp2[1];
    K1[8] = K2[8] = 1.0;
}

/* outside the measured call: create handles, fill outputs */
static void prepare(ctx *c)
{
    rel_fill(c->out, REL_COUNT(c->out));
    memset(c->mask, 0xAA, sizeof c->mask);
    c->e = NULL;
    c->r = NULL;
    c->em = NULL;
    c->hm = NULL;
    switch (c->scenario) {
    case S_FMAT_ESTIMATE:
    case S_FMAT_RESULTS:
        c->e = epi_fmat_create();
        ck_assert_ptr_nonnull(c->e);
        epi_fmat_set_param(c->e, EPI_FMAT_METHOD, c->variant % 9);
        epi_fmat_set_param(c->e, EPI_FMAT_ROBUST, c->variant / 9);
        epi_fmat_set_param(c->e, EPI_FMAT_ROBUST_MAX_TRIALS, 200);
        if (c->scenario == S_FMAT_RESULTS) {
            double F[9];
            ck_assert_int_ge(epi_fmat_estimate(c->e, nx1, nx2, sc.n, F), 0);
        }
        break;
    case S_RECON_SETUP:
    case S_RECON_RUN:
    case S_RECON_RESULTS:
        c->r = epi_recon_create();
        ck_assert_ptr_nonnull(c->r);
        if (c->scenario != S_RECON_SETUP) {
            epi_recon_set_principal_points(c->r, sc.pp1, sc.pp2);
            epi_recon_set_param(c->r, EPI_RECON_FOCAL_METHOD, c->variant % 5);
            epi_recon_set_param(c->r, EPI_RECON_F1, sc.f1);
            epi_recon_set_param(c->r, EPI_RECON_F2, sc.f2);
            epi_recon_set_param(c->r, EPI_RECON_FMAT_METHOD, c->variant / 5 ? EPI_FMAT_METHOD_EFNS
                                                                            : EPI_FMAT_METHOD_GOLD_STANDARD);
            epi_recon_set_param(c->r, EPI_RECON_SCALE, c->variant % 3);
        }
        if (c->scenario == S_RECON_RESULTS)
            ck_assert_int_ge(epi_recon_run(c->r, sc.x1, sc.x2, sc.n), 0);
        break;
    case S_RECON_CAMERAS:
        c->r = epi_recon_create();
        ck_assert_ptr_nonnull(c->r);
        break;
    case S_EMAT_ESTIMATE:
    case S_EMAT_RESERVE:
        c->em = epi_emat_create();
        ck_assert_ptr_nonnull(c->em);
        epi_emat_set_param(c->em, EPI_EMAT_ROBUST, robust_modes[c->variant]);
        epi_emat_set_param(c->em, EPI_EMAT_ROBUST_MAX_TRIALS, 200);
        break;
    case S_HMAT_ESTIMATE:
    case S_HMAT_RESERVE:
        c->hm = epi_hmat_create();
        ck_assert_ptr_nonnull(c->hm);
        epi_hmat_set_param(c->hm, EPI_HMAT_METHOD, c->variant % 3);
        epi_hmat_set_param(c->hm, EPI_HMAT_ROBUST, robust_modes[c->variant / 3]);
        epi_hmat_set_param(c->hm, EPI_HMAT_ROBUST_MAX_TRIALS, 200);
        break;
    default:
        break;
    }
}

/* the measured call(s); every output goes to c->out / c->mask */
static epi_status call(ctx *c)
{
    double *o = c->out;
    epi_status st;
    int count = 0;
    switch (c->scenario) {
    case S_FMAT_CREATE:
        c->e = epi_fmat_create();
        return c->e == NULL ? EPI_E_NO_MEMORY : EPI_OK;
    case S_FMAT_ESTIMATE:
        return epi_fmat_estimate(c->e, nx1, nx2, sc.n, o);
    case S_FMAT_RESULTS: {
        int k;
        for (k = 0; k < 16; k++) /* some keys have no value for some methods: NO_RESULT */
            o[100 + k] = epi_fmat_get_info(c->e, (epi_fmat_info)(EPI_FMAT_INFO_RESIDUAL + k), o + k);
        EPI_TRY(epi_fmat_covariance(c->e, o + 16));
        return epi_fmat_inliers(c->e, c->mask, sc.n);
    }
    case S_KCR:
        return epi_kcr_bound(sc.x1, sc.x2, sc.n, sc.F, 0.5, o);
    case S_SAMPSON:
        return epi_sampson_errors(sc.F, nx1, nx2, sc.n, o);
    case S_SEVEN:
        st = epi_seven_point(nx1, nx2, o, &count);
        o[27] = count;
        return st;
    case S_RECON_CREATE:
        c->r = epi_recon_create();
        return c->r == NULL ? EPI_E_NO_MEMORY : EPI_OK;
    case S_RECON_SETUP: {
        const double Rc[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, tc[3] = { 1, 2, 3 };
        EPI_TRY(epi_recon_set_principal_points(c->r, sc.pp1, sc.pp2));
        EPI_TRY(epi_recon_set_image_size(c->r, 640, 480));
        EPI_TRY(epi_recon_get_principal_points(c->r, o, o + 2));
        EPI_TRY(epi_recon_set_world_frame(c->r, Rc, tc));
        return epi_recon_set_param(c->r, EPI_RECON_MAX_ITER, 50);
    }
    case S_RECON_RUN:
        return epi_recon_run(c->r, nx1, nx2, sc.n);
    case S_RECON_RESULTS: {
        int k;
        for (k = 0; k < 14; k++)
            EPI_TRY(epi_recon_get_info(c->r, (epi_recon_info)(EPI_RECON_INFO_F1 + k), o + k));
        EPI_TRY(epi_recon_fundamental(c->r, o + 14));
        EPI_TRY(epi_recon_pose(c->r, o + 23, o + 32));
        EPI_TRY(epi_recon_points(c->r, o + 40, sc.n));
        EPI_TRY(epi_recon_corrected_points(c->r, o + 400, o + 700, sc.n));
        EPI_TRY(epi_recon_errors(c->r, o + 1000, sc.n));
        EPI_TRY(epi_recon_inliers(c->r, c->mask, sc.n));
        return epi_recon_in_front(c->r, c->mask, sc.n);
    }
    case S_FOCAL:
        if (c->variant == 0)
            return epi_focal_free(sc.F, sc.pp1, sc.pp2, NULL, o, o + 2);
        if (c->variant == 1)
            return epi_focal_equalised(sc.F, sc.pp1, sc.pp2, NULL, o, o + 2);
        return epi_focal_fixed(sc.F, sc.pp1, sc.pp2, NULL, o, o + 2);
    case S_MOTION: {
        const double f[2] = { sc.f1, sc.f2 };
        return epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, nx1, nx2, sc.n, o, o + 9);
    }
    case S_TRI_OPT:
        return epi_triangulate_optimal(sc.F, nx1, nx2, sc.n, o, o + 2 * sc.n, o + 4 * sc.n, o + 5 * sc.n);
    case S_TRI_PTS: {
        const double f[2] = { sc.f1, sc.f2 };
        return epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, nx1, nx2, sc.n, o, c->mask);
    }
    case S_FROM_POSE: {
        const double f[2] = { sc.f1, sc.f2 };
        return epi_fundamental_from_pose(sc.R, sc.t, f, sc.pp1, sc.pp2, o);
    }
    case S_RECON_CAMERAS: {
        /* non-square pixels and skew (variant 1) or the ideal camera (0) */
        const double K1[9] = { sc.f1, c->variant ? 4.0 : 0.0, sc.pp1[0], 0, sc.f1 * (c->variant ? 0.97 : 1.0),
                               sc.pp1[1], 0, 0, 1 };
        const double K2[9] = { sc.f2, c->variant ? -9.0 : 0.0, sc.pp2[0], 0, sc.f2, sc.pp2[1], 0, 0, 1 };
        EPI_TRY(epi_recon_set_cameras(c->r, K1, K2));
        if (c->variant) /* and the robust path: E, H and the model choice */
            EPI_TRY(epi_recon_set_param(c->r, EPI_RECON_ROBUST, EPI_RECON_ROBUST_LO_RANSAC));
        return epi_recon_run(c->r, nx1, nx2, sc.n);
    }
    case S_EMAT_CREATE:
        c->em = epi_emat_create();
        return c->em == NULL ? EPI_E_NO_MEMORY : EPI_OK;
    case S_EMAT_RESERVE: /* pre-sized: the estimate then allocates nothing */
    case S_EMAT_ESTIMATE: {
        double K1[9], K2[9];
        if (c->scenario == S_EMAT_RESERVE)
            EPI_TRY(epi_emat_reserve(c->em, sc.n));
        cameras(K1, K2);
        st = epi_emat_estimate(c->em, nx1, nx2, sc.n, K1, K2, o);
        if (st < 0)
            return st;
        EPI_TRY(epi_emat_pose(c->em, o + 9, o + 18));
        EPI_TRY(epi_emat_get_info(c->em, EPI_EMAT_INFO_RESIDUAL, o + 21));
        EPI_TRY(epi_emat_inliers(c->em, c->mask, sc.n));
        return st;
    }
    case S_HMAT_CREATE:
        c->hm = epi_hmat_create();
        return c->hm == NULL ? EPI_E_NO_MEMORY : EPI_OK;
    case S_HMAT_RESERVE:
    case S_HMAT_ESTIMATE:
        if (c->scenario == S_HMAT_RESERVE)
            EPI_TRY(epi_hmat_reserve(c->hm, ps.n));
        st = epi_hmat_estimate(c->hm, px1, px2, ps.n, o);
        if (st < 0)
            return st;
        EPI_TRY(epi_hmat_covariance(c->hm, o + 9));
        EPI_TRY(epi_hmat_get_info(c->hm, EPI_HMAT_INFO_RESIDUAL, o + 90));
        EPI_TRY(epi_hmat_inliers(c->hm, c->mask, ps.n));
        return st;
    default:
        return EPI_E_INVALID_ARG;
    }
}

/* after a failed call: nothing written, no result kept */
static void check_failed_state(ctx *c)
{
    size_t k;
    ck_assert_msg(rel_untouched(c->out, REL_COUNT(c->out)), "scenario %d/%d wrote an output on failure",
                  c->scenario, c->variant);
    for (k = 0; k < sizeof c->mask; k++)
        ck_assert_msg(c->mask[k] == 0xAA, "scenario %d wrote a mask on failure", c->scenario);
    if (c->scenario == S_FMAT_ESTIMATE) {
        double v;
        ck_assert_int_eq(epi_fmat_get_info(c->e, EPI_FMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
        ck_assert_str_ne(epi_fmat_last_message(c->e), "");
    }
    if (c->scenario == S_EMAT_ESTIMATE || c->scenario == S_EMAT_RESERVE) {
        double v;
        ck_assert_int_eq(epi_emat_get_info(c->em, EPI_EMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
        ck_assert_str_ne(epi_emat_last_message(c->em), "");
    }
    if (c->scenario == S_HMAT_ESTIMATE || c->scenario == S_HMAT_RESERVE) {
        double v;
        ck_assert_int_eq(epi_hmat_get_info(c->hm, EPI_HMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
        ck_assert_str_ne(epi_hmat_last_message(c->hm), "");
    }
    if (c->scenario == S_RECON_RUN || c->scenario == S_RECON_CAMERAS) {
        double v;
        ck_assert_int_eq(epi_recon_get_info(c->r, EPI_RECON_INFO_F1, &v), EPI_E_NO_RESULT);
        ck_assert_str_ne(epi_recon_last_message(c->r), "");
    }
}

static void cleanup(ctx *c)
{
    epi_fmat_free(c->e);
    epi_recon_free(c->r);
    epi_emat_free(c->em);
    epi_hmat_free(c->hm);
    c->e = NULL;
    c->r = NULL;
    c->em = NULL;
    c->hm = NULL;
}

static void alloc_loop(int scenario, int variant)
{
    static ctx ref, c;
    epi_status ref_st, st;
    long k, ref_calls;
    int persistent;

    data();
    ck_assert_int_eq(epi__test_alloc_live(), 0);
    /* the reference: no failure */
    memset(&ref, 0, sizeof ref);
    ref.scenario = scenario;
    ref.variant = variant;
    prepare(&ref);
    epi__test_alloc_arm(0, 0);
    ref_st = call(&ref);
    ref_calls = epi__test_alloc_calls();
    cleanup(&ref);
    ck_assert_msg(epi__test_alloc_live() == 0, "scenario %d/%d leaks %ld blocks without any failure", scenario,
                  variant, epi__test_alloc_live());

    for (persistent = 0; persistent <= 1; persistent++)
        for (k = 1;; k++) {
            long injected;
            memset(&c, 0, sizeof c);
            c.scenario = scenario;
            c.variant = variant;
            prepare(&c);
            epi__test_alloc_arm(k, persistent);
            st = call(&c);
            injected = epi__test_alloc_failed();
            epi__test_alloc_arm(0, 0);
            if (injected == 0) { /* k is past the last allocation: the normal result */
                ck_assert_msg(st == ref_st, "scenario %d/%d: %d without failures, reference %d", scenario, variant,
                              st, ref_st);
                ck_assert(memcmp(c.out, ref.out, sizeof c.out) == 0 && memcmp(c.mask, ref.mask, sizeof c.mask) == 0);
                cleanup(&c);
                ck_assert_int_eq(epi__test_alloc_live(), 0);
                break;
            }
            ck_assert_msg(st == EPI_E_NO_MEMORY, "scenario %d/%d: allocation %ld failed (%s), status %d", scenario,
                          variant, k, persistent ? "and all later" : "once", st);
            check_failed_state(&c);
            /* the handle still works, and gives the reference result */
            if (scenario != S_FMAT_CREATE && scenario != S_RECON_CREATE && scenario != S_EMAT_CREATE &&
                scenario != S_HMAT_CREATE) {
                rel_fill(c.out, REL_COUNT(c.out));
                memset(c.mask, 0xAA, sizeof c.mask);
                st = call(&c);
                ck_assert_msg(st == ref_st, "scenario %d/%d: after the failure the call gives %d, reference %d",
                              scenario, variant, st, ref_st);
                ck_assert_msg(memcmp(c.out, ref.out, sizeof c.out) == 0, "scenario %d/%d: result differs after an "
                              "allocation failure", scenario, variant);
            }
            cleanup(&c);
            ck_assert_msg(epi__test_alloc_live() == 0, "scenario %d/%d: %ld blocks leaked after failing allocation %ld",
                          scenario, variant, epi__test_alloc_live(), k);
            ck_assert_msg(k <= ref_calls + 1, "scenario %d: more failures than allocations", scenario);
        }
    printf("alloc-fail: scenario %d variant %d: %ld allocation(s), status %d\n", scenario, variant, ref_calls, ref_st);
}

START_TEST(fmat_create) { alloc_loop(S_FMAT_CREATE, 0); }
END_TEST
START_TEST(fmat_estimate) { alloc_loop(S_FMAT_ESTIMATE, _i); } /* method + 9 * robust */
END_TEST
START_TEST(fmat_results) { alloc_loop(S_FMAT_RESULTS, _i); }
END_TEST
START_TEST(kcr) { alloc_loop(S_KCR, 0); }
END_TEST
START_TEST(sampson) { alloc_loop(S_SAMPSON, 0); }
END_TEST
START_TEST(seven_point) { alloc_loop(S_SEVEN, 0); }
END_TEST
START_TEST(recon_create) { alloc_loop(S_RECON_CREATE, 0); }
END_TEST
START_TEST(recon_setup) { alloc_loop(S_RECON_SETUP, 0); }
END_TEST
START_TEST(recon_run) { alloc_loop(S_RECON_RUN, _i); } /* focal method + 5 * (F by EFNS) */
END_TEST
START_TEST(recon_results) { alloc_loop(S_RECON_RESULTS, _i); }
END_TEST
START_TEST(focal) { alloc_loop(S_FOCAL, _i); }
END_TEST
START_TEST(motion) { alloc_loop(S_MOTION, 0); }
END_TEST
START_TEST(triangulate_optimal) { alloc_loop(S_TRI_OPT, 0); }
END_TEST
START_TEST(triangulate_points) { alloc_loop(S_TRI_PTS, 0); }
END_TEST
START_TEST(from_pose) { alloc_loop(S_FROM_POSE, 0); }
END_TEST
START_TEST(recon_cameras) { alloc_loop(S_RECON_CAMERAS, _i); }
END_TEST
START_TEST(emat_create) { alloc_loop(S_EMAT_CREATE, 0); }
END_TEST
START_TEST(emat_estimate) { alloc_loop(S_EMAT_ESTIMATE, _i); } /* robust_modes[_i] */
END_TEST
START_TEST(emat_reserve) { alloc_loop(S_EMAT_RESERVE, _i); }
END_TEST
START_TEST(hmat_create) { alloc_loop(S_HMAT_CREATE, 0); }
END_TEST
START_TEST(hmat_estimate) { alloc_loop(S_HMAT_ESTIMATE, _i); } /* method + 3 * robust mode */
END_TEST
START_TEST(hmat_reserve) { alloc_loop(S_HMAT_RESERVE, _i); }
END_TEST

/* The batch call (threads = 1: the injector is per thread). A failure
 * while setting up fails the call with nothing written; a failure inside a
 * pair fails that pair only (EPI_E_NO_MEMORY in status_out, its outputs
 * untouched) and the others give the reference bit for bit. Nothing leaks. */
#define BP 3
static epi_status batch_run(epi_fmat *e, size_t np, size_t m, double *F, epi_status *st, unsigned char *mask, double *res)
{
    static double bx1[2 * 512 * BP], bx2[2 * 512 * BP];
    size_t off[BP + 1], k;
    for (k = 0; k < np; k++) {
        memcpy(bx1 + 2 * m * k, nx1, 2 * m * sizeof(double));
        memcpy(bx2 + 2 * m * k, nx2, 2 * m * sizeof(double));
        off[k] = m * k;
    }
    off[np] = m * np;
    return epi_fmat_estimate_batch(e, bx1, bx2, off, np, 1, F, st, mask, res);
}

START_TEST(fmat_batch)
{
    static double F0[9 * BP], r0[BP], F[9 * BP], r[BP];
    static unsigned char m0[512 * BP], mk[512 * BP];
    epi_status s0[BP], sk[BP], st;
    size_t m;
    epi_fmat *e;
    long k;
    int persistent;
    size_t p;
    data();
    m = sc.n;
    e = epi_fmat_create();
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC), EPI_OK);
    epi__test_alloc_arm(0, 0);
    ck_assert_int_eq(batch_run(e, BP, m, F0, s0, m0, r0), EPI_OK);
    for (p = 0; p < BP; p++)
        ck_assert_int_ge(s0[p], 0);
    for (persistent = 0; persistent <= 1; persistent++)
        for (k = 1;; k++) {
            long injected;
            rel_fill(F, 9 * BP);
            rel_fill(r, BP);
            memset(mk, 0xAA, sizeof mk);
            memset(sk, 0x55, sizeof sk);
            epi__test_alloc_arm(k, persistent);
            st = batch_run(e, BP, m, F, sk, mk, r);
            injected = epi__test_alloc_failed();
            epi__test_alloc_arm(0, 0);
            if (st == EPI_E_NO_MEMORY) {
                ck_assert(rel_untouched(F, 9 * BP) && rel_untouched(r, BP) && mk[0] == 0xAA);
                ck_assert(((unsigned char *)sk)[0] == 0x55);
                continue;
            }
            ck_assert_int_eq(st, EPI_OK);
            for (p = 0; p < BP; p++) {
                if (sk[p] == EPI_E_NO_MEMORY) {
                    ck_assert(rel_untouched(F + 9 * p, 9) && rel_untouched(r + p, 1) && mk[p * m] == 0xAA);
                    continue;
                }
                ck_assert_int_eq(sk[p], s0[p]);
                ck_assert(memcmp(F + 9 * p, F0 + 9 * p, 9 * sizeof(double)) == 0 && r[p] == r0[p]);
                ck_assert(memcmp(mk + p * m, m0 + p * m, m) == 0);
            }
            if (injected == 0)
                break;
        }
    epi_fmat_free(e);
    ck_assert_int_eq(epi__test_alloc_live(), 0);
    printf("alloc-fail: batch of %d pairs\n", BP);
}
END_TEST

START_TEST(injector_works)
{
    /* the injector itself: without it every test above would pass vacuously */
    epi_fmat *e;
    epi__test_alloc_arm(1, 0);
    e = epi_fmat_create();
    ck_assert_ptr_null(e);
    ck_assert_int_eq(epi__test_alloc_failed(), 1);
    ck_assert_int_eq(epi__test_alloc_calls(), 1);
    e = epi_fmat_create(); /* one-shot: the second request succeeds */
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(epi__test_alloc_live(), 1);
    epi_fmat_free(e);
    ck_assert_int_eq(epi__test_alloc_live(), 0);
    epi__test_alloc_arm(0, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("allocfail");
    TCase *tc = tcase_create("allocfail");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, injector_works);
    tcase_add_test(tc, fmat_create);
    tcase_add_loop_test(tc, fmat_estimate, 0, 9 * 5);
    tcase_add_loop_test(tc, fmat_results, 0, 9 * 5);
    tcase_add_test(tc, kcr);
    tcase_add_test(tc, sampson);
    tcase_add_test(tc, seven_point);
    tcase_add_test(tc, recon_create);
    tcase_add_test(tc, recon_setup);
    tcase_add_loop_test(tc, recon_run, 0, 10);
    tcase_add_loop_test(tc, recon_results, 0, 10);
    tcase_add_loop_test(tc, focal, 0, 3);
    tcase_add_test(tc, motion);
    tcase_add_test(tc, triangulate_optimal);
    tcase_add_test(tc, triangulate_points);
    tcase_add_test(tc, from_pose);
    tcase_add_test(tc, fmat_batch);
    tcase_add_loop_test(tc, recon_cameras, 0, 2);
    tcase_add_test(tc, emat_create);
    tcase_add_loop_test(tc, emat_estimate, 0, 4);
    tcase_add_loop_test(tc, emat_reserve, 0, 4);
    tcase_add_test(tc, hmat_create);
    tcase_add_loop_test(tc, hmat_estimate, 0, 12);
    tcase_add_loop_test(tc, hmat_reserve, 0, 12);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
