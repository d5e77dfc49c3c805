/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: camera matrices as input to the reconstruction
 * (epi_recon_set_cameras, then epi_recon_run with the cameras).
 *
 * The last byte chooses the mode:
 *   0  RAW: the 18 doubles of K1, K2 and the points are raw doubles;
 *   1  DECODED: two real cameras (fx, fy / fx, skew, principal point) and a
 *      camera pair from the payload, the points projected through K1, K2
 *      plus int16 noise (1/64 px).
 * A tail choice may set the cameras on a handle that already holds valid
 * ones (a refused matrix must keep them).
 *
 * Properties: set_cameras returns OK or EPI_E_INVALID_CAMERA (INVALID_ARG
 * never, both matrices given), OK only for a finite, upper-triangular K
 * with last row (0, 0, 1) and fx, fy > 0, INVALID_CAMERA for any K that is
 * not; a refused matrix keeps the old cameras (the run equals that of a
 * handle given only the old ones); every run status is documented;
 * failures leave the handle without a result; successes are finite: R a
 * rotation, |t| = INFO_SCALE, focal method KNOWN with f1 = fx, f2 = fx',
 * errors >= 0; two fresh handles give bit-identical results.
 */
#include "fuzz_geometry.h"

#define MAXN 64

static const epi_status run_st[] = {
    EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_W_FOCAL_UNCERTAIN, EPI_W_POINTS_BEHIND,
    EPI_W_PLANAR_SCENE, EPI_W_PURE_ROTATION, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_NO_MEMORY, EPI_E_NUMERICAL,
    EPI_E_DEGENERATE, EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING, EPI_E_SYMMETRIC, EPI_E_PURE_ROTATION,
    EPI_E_PLANAR_SCENE, EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA
};

static double x1[2 * MAXN], x2[2 * MAXN];

typedef struct result {
    epi_status set_st, st;
    double info[14], R[9], t[3], X[3 * MAXN], err[MAXN];
} result;

static int structurally_valid(const double K[9])
{
    return epi_fz_all_finite(K, 9) && K[3] == 0.0 && K[6] == 0.0 && K[7] == 0.0 && K[8] == 1.0 && K[0] > 0.0 &&
           K[4] > 0.0;
}

static void decode_camera(epi_fz *p, double K[9])
{
    memset(K, 0, 9 * sizeof(double));
    K[0] = 100.0 + (double)epi_fz_range(p, 0, 4000);
    K[4] = K[0] * (0.8 + 0.001 * (double)epi_fz_range(p, 0, 400));
    K[1] = (double)epi_fz_range(p, 0, 100) - 50.0;
    K[2] = (double)epi_fz_range(p, 0, 1000);
    K[5] = (double)epi_fz_range(p, 0, 1000);
    K[8] = 1.0;
}

static void project(const double K[9], const double X[3], double *x)
{
    x[0] = (K[0] * X[0] + K[1] * X[1]) / X[2] + K[2];
    x[1] = K[4] * X[1] / X[2] + K[5];
}

/* a camera pair: points 2..12 units in front of camera 1 and in front of 2 */
static size_t decode_scene(epi_fz *p, const double K1[9], const double K2[9])
{
    double w[3], C[3], R[9], t[3];
    size_t n = 0, tries = 0, want = 8 + epi_fz_range(p, 0, MAXN - 8);
    int i;
    for (i = 0; i < 3; i++)
        w[i] = ((double)epi_fz_range(p, 0, 65536) - 32768.0) / 32768.0 * 0.6;
    for (i = 0; i < 3; i++)
        C[i] = ((double)epi_fz_range(p, 0, 65536) - 32768.0) / 32768.0 * 2.0;
    epi_fz_rotation(w, R);
    for (i = 0; i < 3; i++)
        t[i] = -(R[3 * i] * C[0] + R[3 * i + 1] * C[1] + R[3 * i + 2] * C[2]);
    while (n < want && p->size >= 6 && tries++ < 4 * want) {
        uint16_t q[3];
        double P[3], Q[3];
        memcpy(q, p->data, 6);
        p->data += 6;
        p->size -= 6;
        P[0] = (q[0] / 65535.0 - 0.5) * 8.0;
        P[1] = (q[1] / 65535.0 - 0.5) * 8.0;
        P[2] = 2.0 + 10.0 * (q[2] / 65535.0);
        for (i = 0; i < 3; i++)
            Q[i] = R[3 * i] * P[0] + R[3 * i + 1] * P[1] + R[3 * i + 2] * P[2] + t[i];
        if (Q[2] < 0.5)
            continue;
        project(K1, P, x1 + 2 * n);
        project(K2, Q, x2 + 2 * n);
        n++;
    }
    for (i = 0; (size_t)i < 2 * n && p->size >= 2; i++) { /* int16 noise, 1/64 px */
        int16_t q;
        memcpy(&q, p->data, 2);
        p->data += 2;
        p->size -= 2;
        (i & 1 ? x2 : x1)[i] += q / 64.0;
    }
    return n;
}

/* set (after @p first, if given) the cameras K1, K2, run, read everything */
static void run_one(const double *first, const double K1[9], const double K2[9], size_t n, int max_iter, result *o)
{
    epi_recon *r = epi_recon_create();
    size_t k;
    int key;
    EPI_FZ_ASSERT(r != NULL, "epi_recon_create returned NULL");
    EPI_FZ_ASSERT(epi_recon_set_param(r, EPI_RECON_MAX_ITER, max_iter) == EPI_OK, "MAX_ITER");
    if (first != NULL)
        EPI_FZ_ASSERT(epi_recon_set_cameras(r, first, first + 9) == EPI_OK, "valid cameras refused");
    o->set_st = epi_recon_set_cameras(r, K1, K2);
    EPI_FZ_ASSERT(o->set_st == EPI_OK || o->set_st == EPI_E_INVALID_CAMERA, "set_cameras returned %d", o->set_st);
    EPI_FZ_ASSERT(epi_fz_message_ok(epi_recon_last_message(r)), "message");
    if (o->set_st == EPI_OK)
        EPI_FZ_ASSERT(structurally_valid(K1) && structurally_valid(K2), "an invalid camera accepted");
    if (!structurally_valid(K1) || !structurally_valid(K2))
        EPI_FZ_ASSERT(o->set_st == EPI_E_INVALID_CAMERA, "an invalid camera: status %d", o->set_st);
    o->st = epi_recon_run(r, x1, x2, n);
    EPI_FZ_ASSERT(epi_fz_status_in(o->st, run_st, EPI_FZ_COUNT(run_st)) ||
                      (o->st == EPI_E_NO_PRINCIPAL_POINT && first == NULL && o->set_st < 0),
                  "epi_recon_run returned %d (%s)", o->st, epi_recon_last_message(r));
    epi_fz_fill(o->info, 14);
    epi_fz_fill(o->R, 9);
    epi_fz_fill(o->t, 3);
    epi_fz_fill(o->X, 3 * n);
    epi_fz_fill(o->err, n);
    for (key = EPI_RECON_INFO_F1; key <= EPI_RECON_INFO_FMAT_RESIDUAL; key++) {
        epi_status st = epi_recon_get_info(r, (epi_recon_info)key, &o->info[key - EPI_RECON_INFO_F1]);
        EPI_FZ_ASSERT(st == (o->st < 0 ? EPI_E_NO_RESULT : EPI_OK), "info %d: %d after %d", key, st, o->st);
    }
    if (o->st < 0) {
        EPI_FZ_ASSERT(epi_recon_pose(r, o->R, o->t) == EPI_E_NO_RESULT, "pose after failure");
        EPI_FZ_ASSERT(epi_fz_untouched(o->info, 14) && epi_fz_untouched(o->R, 9), "outputs written after failure");
    } else {
        const double *Kin1 = o->set_st == EPI_OK ? K1 : first, *Kin2 = o->set_st == EPI_OK ? K2 : first + 9;
        double scale = o->info[EPI_RECON_INFO_SCALE - EPI_RECON_INFO_F1], tn;
        EPI_FZ_ASSERT(o->info[EPI_RECON_INFO_FOCAL_METHOD_USED - EPI_RECON_INFO_F1] == EPI_FOCAL_KNOWN,
                      "focal method %g", o->info[EPI_RECON_INFO_FOCAL_METHOD_USED - EPI_RECON_INFO_F1]);
        EPI_FZ_ASSERT(o->info[0] == Kin1[0] && o->info[1] == Kin2[0], "f = %g %g, fx = %g %g", o->info[0],
                      o->info[1], Kin1[0], Kin2[0]);
        EPI_FZ_ASSERT(o->info[EPI_RECON_INFO_REPROJECTION_ERROR - EPI_RECON_INFO_F1] >= 0, "E");
        EPI_FZ_ASSERT(epi_recon_pose(r, o->R, o->t) == EPI_OK, "pose");
        epi_fz_check_rotation(o->R);
        tn = sqrt(o->t[0] * o->t[0] + o->t[1] * o->t[1] + o->t[2] * o->t[2]);
        EPI_FZ_ASSERT(fabs(tn - scale) <= 1e-9 * scale, "|t| = %.17g, INFO_SCALE = %.17g", tn, scale);
        EPI_FZ_ASSERT(epi_recon_points(r, o->X, n) == EPI_OK && epi_fz_all_finite(o->X, 3 * n), "points");
        EPI_FZ_ASSERT(epi_recon_errors(r, o->err, n) == EPI_OK, "errors");
        for (k = 0; k < n; k++)
            EPI_FZ_ASSERT(isfinite(o->err[k]) && o->err[k] >= 0, "error %zu = %g", k, o->err[k]);
    }
    epi_recon_free(r);
}

static int same(const result *a, const result *b, size_t n)
{
    return a->st == b->st && epi_fz_same_bits(a->info, b->info, 14) && epi_fz_same_bits(a->R, b->R, 9) &&
           epi_fz_same_bits(a->t, b->t, 3) && epi_fz_same_bits(a->X, b->X, 3 * n) &&
           epi_fz_same_bits(a->err, b->err, n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static result a, b, c;
    double K[18], good[18];
    epi_fz p;
    size_t n, k;
    int mode, over, max_iter, i;
    epi_fz_init(&p, data, size);
    mode = (int)epi_fz_range(&p, 0, 1);
    over = (int)epi_fz_range(&p, 0, 1); /* set over valid cameras */
    max_iter = 1 + (int)epi_fz_range(&p, 0, 9); /* the Gold Standard F step is O(MAX_ITER^2 n) */
    if (mode == 0) {
        for (i = 0; i < 18; i++)
            K[i] = epi_fz_front_double(&p);
        n = p.size / 32;
        if (n > MAXN)
            n = MAXN;
        for (k = 0; k < n; k++) {
            memcpy(x1 + 2 * k, p.data + 32 * k, 16);
            memcpy(x2 + 2 * k, p.data + 32 * k + 16, 16);
        }
    } else {
        decode_camera(&p, K);
        if (epi_fz_range(&p, 0, 1))
            memcpy(K + 9, K, 9 * sizeof(double)); /* one camera */
        else
            decode_camera(&p, K + 9);
        n = decode_scene(&p, K, K + 9);
    }
    /* valid cameras, for "over" and the reference of a refused setter */
    memset(good, 0, sizeof good);
    good[0] = good[4] = good[9] = good[13] = 800.0;
    good[2] = good[11] = 320.0;
    good[5] = good[14] = 240.0;
    good[8] = good[17] = 1.0;
    run_one(over ? good : NULL, K, K + 9, n, max_iter, &a);
    run_one(over ? good : NULL, K, K + 9, n, max_iter, &b);
    if (getenv("EPI_FUZZ_VERBOSE") != NULL)
        fprintf(stderr, "  cameras: mode %d over %d n %zu: set %d run %d\n", mode, over, n, a.set_st, a.st);
    EPI_FZ_ASSERT(a.set_st == b.set_st && same(&a, &b, n), "two fresh handles disagree");
    if (over && a.set_st < 0) {
        /* the refused matrices kept the old cameras: the run is theirs */
        run_one(NULL, good, good + 9, n, max_iter, &c);
        EPI_FZ_ASSERT(same(&a, &c, n), "a refused camera changed the cameras in force");
    }
    return 0;
}
