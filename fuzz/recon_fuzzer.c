/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: two-view reconstruction, the epi_recon handle and the
 * building blocks (focal lengths, motion, triangulation, F from a pose).
 *
 * The last byte chooses the mode:
 *   0  building blocks on RAW doubles: F, principal points, a covariance
 *      (NULL or a rank-1 PSD matrix), focal lengths, R, t, points;
 *   1  building blocks on a CAMERA PAIR decoded from the payload (rotation
 *      vector, translation, focal lengths, principal points, points in
 *      front of both cameras), so that F = epi_fundamental_from_pose is a
 *      true F and the pipeline's consistency can be checked;
 *   2  the epi_recon handle: points (raw doubles, or the camera pair's
 *      projections plus int16 noise), principal points or image size,
 *      focal method, F method, scale, options from the tail.
 *
 * Properties: every status is documented for its function; failures leave
 * every output untouched (sentinels) and the handle without a result;
 * successes give finite outputs: f > 0, R a rotation, |t| = 1 (building
 * blocks) or = INFO_SCALE (handle), F unit-norm of rank 2, errors >= 0,
 * in_front in {0, 1} summing to INFO_N_IN_FRONT; F from a pose satisfies
 * the epipolar equation of the pose's projections, and the pose recovered
 * from it reproduces it; a second fresh handle gives bit-identical results.
 */
#include "fuzz_input.h"
#include "param_query.h"

#define MAXN 512

#include "fuzz_geometry.h" /* epi_fz_rotation, epi_fz_check_rotation */

static const epi_status focal_free_st[] = { EPI_OK, EPI_E_INVALID_ARG, EPI_E_NONFINITE, EPI_E_NUMERICAL,
                                            EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING, EPI_E_SYMMETRIC,
                                            EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA, EPI_E_ALIASING };
static const epi_status focal_fixed_st[] = { EPI_OK, EPI_E_INVALID_ARG, EPI_E_NONFINITE, EPI_E_NUMERICAL,
                                             EPI_E_FOCAL_IMAGINARY, EPI_E_SYMMETRIC, EPI_E_PURE_TRANSLATION,
                                             EPI_E_ALIASING };
static const epi_status motion_st[] = { EPI_OK, EPI_E_INVALID_ARG, EPI_E_NONFINITE, EPI_E_OVERFLOW,
                                        EPI_E_NUMERICAL, EPI_E_ALIASING, EPI_E_DEGENERATE };
static const epi_status tri_opt_st[] = { EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG, EPI_E_NONFINITE,
                                         EPI_E_OVERFLOW, EPI_E_ALIASING, EPI_E_NUMERICAL };
static const epi_status tri_pts_st[] = { EPI_OK, EPI_W_POINTS_BEHIND, EPI_E_INVALID_ARG, EPI_E_NONFINITE,
                                         EPI_E_OVERFLOW, EPI_E_ALIASING, EPI_E_NUMERICAL };
static const epi_status from_pose_st[] = { EPI_OK, EPI_E_INVALID_ARG, EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_NUMERICAL };
static const epi_status run_st[] = {
    EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_W_FOCAL_UNCERTAIN, EPI_W_POINTS_BEHIND,
    EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_NO_MEMORY, EPI_E_NUMERICAL,
    EPI_E_DEGENERATE, EPI_E_NO_PRINCIPAL_POINT, EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING, EPI_E_SYMMETRIC,
    EPI_E_PURE_ROTATION, EPI_E_PLANAR_SCENE, EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA,
    EPI_W_PLANAR_SCENE, EPI_W_PURE_ROTATION, EPI_W_FOCAL_AMBIGUOUS, EPI_W_FOCAL_MODEL_REJECTED
};

#define IN(st, set) epi_fz_status_in((st), (set), EPI_FZ_COUNT(set))

static double x1[2 * MAXN], x2[2 * MAXN], X[3 * MAXN];

/* ---------------------------------------------------------------- helpers */

static double norm3(const double *t) { return sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]); }

/* |x2^T F x1| relative to |F| |x1| |x2| (homogeneous pixels) */
static double epipolar_residual(const double *F, const double *a, const double *b)
{
    double p1[3] = { a[0], a[1], 1 }, p2[3] = { b[0], b[1], 1 }, r = 0, nF = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            r += p2[i] * F[3 * i + j] * p1[j];
            nF += F[3 * i + j] * F[3 * i + j];
        }
    return fabs(r) / (sqrt(nF) * norm3(p1) * norm3(p2));
}

/* ---------------------------------------------------------------- building blocks */

typedef struct blocks_in {
    double F[9], pp1[2], pp2[2], f[2], R[9], t[3];
    const double *cov;
    size_t n;
    int true_pose; /* 1: F, R, t, f, pp are a real camera pair, points in front */
} blocks_in;

static void check_blocks(const blocks_in *in)
{
    static const char *names[6] = { "focal_free", "focal_equalised", "focal_fixed", "motion", "tri_optimal",
                                    "tri_points" };
    epi_status sts[6];
    double fo[2], sd[2], f1, s1, R[9], t[3], Fp[9], c1[2 * MAXN], c2[2 * MAXN], err[MAXN], E, Xo[3 * MAXN];
    unsigned char front[MAXN];
    epi_status st;
    size_t k;

    /* focal lengths */
    epi_fz_fill(fo, 2);
    epi_fz_fill(sd, 2);
    st = epi_focal_free(in->F, in->pp1, in->pp2, in->cov, fo, sd);
    sts[0] = st;
    EPI_FZ_ASSERT(IN(st, focal_free_st), "epi_focal_free returned %d", st);
    if (st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(fo, 2) && epi_fz_untouched(sd, 2), "focal_free wrote on failure");
    } else {
        EPI_FZ_ASSERT(isfinite(fo[0]) && isfinite(fo[1]) && fo[0] > 0 && fo[1] > 0, "f = %g %g", fo[0], fo[1]);
        /* +Inf is how the library says the propagation failed (focal.c) */
        if (in->cov != NULL)
            EPI_FZ_ASSERT(sd[0] >= 0 && sd[1] >= 0, "sd = %g %g", sd[0], sd[1]);
        else
            EPI_FZ_ASSERT(epi_fz_untouched(sd, 2), "sd written without a covariance");
    }
    epi_fz_fill(&f1, 1);
    epi_fz_fill(&s1, 1);
    st = epi_focal_equalised(in->F, in->pp1, in->pp2, in->cov, &f1, &s1);
    sts[1] = st;
    EPI_FZ_ASSERT(IN(st, focal_free_st), "epi_focal_equalised returned %d", st);
    if (st < 0)
        EPI_FZ_ASSERT(epi_fz_untouched(&f1, 1) && epi_fz_untouched(&s1, 1), "focal_equalised wrote on failure");
    else
        EPI_FZ_ASSERT(isfinite(f1) && f1 > 0 && (in->cov == NULL || s1 >= 0), "f = %g, sd = %g", f1, s1);
    epi_fz_fill(&f1, 1);
    epi_fz_fill(&s1, 1);
    st = epi_focal_fixed(in->F, in->pp1, in->pp2, in->cov, &f1, &s1);
    sts[2] = st;
    EPI_FZ_ASSERT(IN(st, focal_fixed_st), "epi_focal_fixed returned %d", st);
    if (st < 0)
        EPI_FZ_ASSERT(epi_fz_untouched(&f1, 1) && epi_fz_untouched(&s1, 1), "focal_fixed wrote on failure");
    else
        EPI_FZ_ASSERT(isfinite(f1) && f1 > 0, "f = %g", f1);

    /* motion */
    epi_fz_fill(R, 9);
    epi_fz_fill(t, 3);
    st = epi_motion_from_fmat(in->F, in->f, in->pp1, in->pp2, x1, x2, in->n, R, t);
    sts[3] = st;
    EPI_FZ_ASSERT(IN(st, motion_st), "epi_motion_from_fmat returned %d", st);
    if (st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(R, 9) && epi_fz_untouched(t, 3), "motion wrote on failure");
    } else {
        epi_fz_check_rotation(R);
        EPI_FZ_ASSERT(fabs(norm3(t) - 1) <= 1e-12, "|t| = %.17g", norm3(t));
        if (in->true_pose) {
            /* the pose reproduces F, and is the true one (points in front) */
            double tn = norm3(in->t), dR = 0, dt = 0;
            int i;
            epi_fz_fill(Fp, 9);
            EPI_FZ_ASSERT(epi_fundamental_from_pose(R, t, in->f, in->pp1, in->pp2, Fp) == EPI_OK, "from_pose");
            for (i = 0; i < 9; i++) {
                dR = fmax(dR, fabs(R[i] - in->R[i]));
                dt = fmax(dt, i < 3 ? fabs(t[i] - in->t[i] / tn) : 0);
            }
            EPI_FZ_ASSERT(dR <= 1e-6 && dt <= 1e-6, "recovered pose differs: |dR| %g, |dt| %g", dR, dt);
        }
    }

    /* optimal triangulation */
    epi_fz_fill(c1, 2 * in->n);
    epi_fz_fill(c2, 2 * in->n);
    epi_fz_fill(err, in->n);
    epi_fz_fill(&E, 1);
    st = epi_triangulate_optimal(in->F, x1, x2, in->n, c1, c2, err, &E);
    sts[4] = st;
    EPI_FZ_ASSERT(IN(st, tri_opt_st), "epi_triangulate_optimal returned %d", st);
    if (st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(c1, 2 * in->n) && epi_fz_untouched(c2, 2 * in->n) &&
                          epi_fz_untouched(err, in->n) && epi_fz_untouched(&E, 1),
                      "triangulate_optimal wrote on failure");
    } else {
        double sum = 0;
        EPI_FZ_ASSERT(epi_fz_all_finite(c1, 2 * in->n) && epi_fz_all_finite(c2, 2 * in->n), "corrected not finite");
        for (k = 0; k < in->n; k++) {
            EPI_FZ_ASSERT(isfinite(err[k]) && err[k] >= 0, "E_%zu = %g", k, err[k]);
            sum += err[k];
        }
        EPI_FZ_ASSERT(isfinite(E) && E >= 0, "E = %g", E);
        EPI_FZ_ASSERT(fabs(E - sum) <= 1e-9 * (E + sum) + 1e-300, "E = %.17g, sum of E_alpha = %.17g", E, sum);
        if (in->true_pose && st == EPI_OK)
            for (k = 0; k < in->n; k++)
                EPI_FZ_ASSERT(epipolar_residual(in->F, c1 + 2 * k, c2 + 2 * k) <= 1e-9,
                              "corrected point %zu is off the epipolar line (%g)", k,
                              epipolar_residual(in->F, c1 + 2 * k, c2 + 2 * k));
    }

    /* 3-D points */
    epi_fz_fill(Xo, 3 * in->n);
    memset(front, 0xAA, in->n);
    st = epi_triangulate_points(in->R, in->t, in->f, in->pp1, in->pp2, x1, x2, in->n, Xo, front);
    sts[5] = st;
    EPI_FZ_ASSERT(IN(st, tri_pts_st), "epi_triangulate_points returned %d", st);
    if (st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(Xo, 3 * in->n), "triangulate_points wrote X on failure");
        for (k = 0; k < in->n; k++)
            EPI_FZ_ASSERT(front[k] == 0xAA, "triangulate_points wrote in_front on failure");
    } else {
        int behind = 0;
        EPI_FZ_ASSERT(epi_fz_all_finite(Xo, 3 * in->n), "X not finite");
        for (k = 0; k < in->n; k++) {
            EPI_FZ_ASSERT(front[k] == 0 || front[k] == 1, "in_front[%zu] = %d", k, front[k]);
            behind |= front[k] == 0;
        }
        EPI_FZ_ASSERT((st == EPI_W_POINTS_BEHIND) == behind, "status %d but %s point behind", st, behind ? "a" : "no");
    }

    if (getenv("EPI_FUZZ_VERBOSE") != NULL) {
        int q;
        fprintf(stderr, "  blocks (n %zu, true pose %d):", in->n, in->true_pose);
        for (q = 0; q < 6; q++)
            fprintf(stderr, " %s %d", names[q], sts[q]);
        fprintf(stderr, "\n");
    }
    /* F from the pose */
    epi_fz_fill(Fp, 9);
    st = epi_fundamental_from_pose(in->R, in->t, in->f, in->pp1, in->pp2, Fp);
    EPI_FZ_ASSERT(IN(st, from_pose_st), "epi_fundamental_from_pose returned %d", st);
    if (st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(Fp, 9), "from_pose wrote on failure");
    } else {
        epi_fz_check_F(Fp);
        if (in->true_pose)
            for (k = 0; k < in->n; k++)
                EPI_FZ_ASSERT(epipolar_residual(Fp, x1 + 2 * k, x2 + 2 * k) <= 1e-9,
                              "projection %zu violates x2^T F x1 = 0 (%g)", k, epipolar_residual(Fp, x1 + 2 * k, x2 + 2 * k));
    }
}

/* A camera pair from the payload, all values in sane ranges: the points lie
 * 2..12 units in front of camera 1 and in front of camera 2. */
static size_t camera_pair(epi_fz *p, blocks_in *in, size_t max_n)
{
    double w[3], C[3];
    size_t n = 0, tries = 0;
    int i;
    /* centred so that 0 (no rotation, a translation along one axis) is exact */
    for (i = 0; i < 3; i++)
        w[i] = ((double)epi_fz_range(p, 0, 65536) - 32768.0) / 32768.0 * 0.6;
    for (i = 0; i < 3; i++)
        C[i] = ((double)epi_fz_range(p, 0, 65536) - 32768.0) / 32768.0 * 2.0;
    epi_fz_rotation(w, in->R);
    for (i = 0; i < 3; i++) /* t = -R C */
        in->t[i] = -(in->R[3 * i] * C[0] + in->R[3 * i + 1] * C[1] + in->R[3 * i + 2] * C[2]);
    in->f[0] = 100.0 + (double)epi_fz_range(p, 0, 4000);
    in->f[1] = epi_fz_range(p, 0, 1) ? in->f[0] : 100.0 + (double)epi_fz_range(p, 0, 4000);
    in->pp1[0] = (double)epi_fz_range(p, 0, 1000);
    in->pp1[1] = (double)epi_fz_range(p, 0, 1000);
    in->pp2[0] = epi_fz_range(p, 0, 1) ? in->pp1[0] : (double)epi_fz_range(p, 0, 1000);
    in->pp2[1] = in->pp1[1];
    while (n < max_n && p->size >= 6 && tries++ < 4 * max_n) {
        uint16_t q[3];
        double P[3], Q[3];
        memcpy(q, p->data, 6);
        p->data += 6;
        p->size -= 6;
        P[0] = (q[0] / 65535.0 - 0.5) * 8.0;
        P[1] = (q[1] / 65535.0 - 0.5) * 8.0;
        P[2] = 2.0 + 10.0 * (q[2] / 65535.0);
        for (i = 0; i < 3; i++)
            Q[i] = in->R[3 * i] * P[0] + in->R[3 * i + 1] * P[1] + in->R[3 * i + 2] * P[2] + in->t[i];
        if (Q[2] < 0.5)
            continue; /* behind or too close to camera 2 */
        memcpy(X + 3 * n, P, sizeof P);
        x1[2 * n] = in->pp1[0] + in->f[0] * P[0] / P[2];
        x1[2 * n + 1] = in->pp1[1] + in->f[0] * P[1] / P[2];
        x2[2 * n] = in->pp2[0] + in->f[1] * Q[0] / Q[2];
        x2[2 * n + 1] = in->pp2[1] + in->f[1] * Q[1] / Q[2];
        n++;
    }
    return n;
}

/* ---------------------------------------------------------------- handle */

typedef struct setting {
    int key;
    double value;
} setting;

typedef struct run_out {
    epi_status st;
    double info[16], F[9], R[9], t[3];
    double *X, *c1, *c2, *err;
    unsigned char *front, *inl;
} run_out;

static void run_handle(const setting *s, size_t ns, int pp_kind, const double *pp, size_t n, run_out *o)
{
    epi_recon *r = epi_recon_create();
    double v, model = -1;
    size_t k;
    int key;
    EPI_FZ_ASSERT(r != NULL, "epi_recon_create returned NULL");
    for (k = 0; k < ns; k++) {
        double lo, hi, before, after;
        const epi_param_spec *ps = NULL;
        size_t j;
        epi_status st;
        for (j = 0; j < EPI_NRECON_PARAMS; j++)
            if (epi_recon_param_spec[j].key == s[k].key)
                ps = &epi_recon_param_spec[j];
        EPI_FZ_ASSERT(ps != NULL, "key %d is not a parameter of epi_recon", s[k].key);
        EPI_FZ_ASSERT(epi_recon_param_bounds((epi_recon_param)s[k].key, &lo, &hi) == EPI_OK, "bounds %d", s[k].key);
        epi_recon_get_param(r, (epi_recon_param)s[k].key, &before);
        st = epi_recon_set_param(r, (epi_recon_param)s[k].key, s[k].value);
        epi_recon_get_param(r, (epi_recon_param)s[k].key, &after);
        if (epi_spec_valid_value(1, ps, s[k].value, lo, hi))
            EPI_FZ_ASSERT(st == EPI_OK && after == s[k].value, "set %d = %.17g: %d", s[k].key, s[k].value, st);
        else
            EPI_FZ_ASSERT(st == EPI_E_INVALID_ARG && epi_fz_same_bits(&before, &after, 1), "set %d = %.17g: %d",
                          s[k].key, s[k].value, st);
    }
    if (pp_kind == 1) {
        epi_status st = epi_recon_set_principal_points(r, pp, pp + 2);
        EPI_FZ_ASSERT(st == EPI_OK || (st == EPI_E_NONFINITE && !epi_fz_all_finite(pp, 4)), "set pp: %d", st);
    } else if (pp_kind == 2) {
        epi_status st = epi_recon_set_image_size(r, pp[0], pp[1]);
        EPI_FZ_ASSERT(st == EPI_OK || st == EPI_E_INVALID_ARG, "set image size: %d", st);
        EPI_FZ_ASSERT(st == EPI_OK || !(pp[0] > 0 && pp[1] > 0 && isfinite(pp[0]) && isfinite(pp[1])),
                      "image size %g x %g refused", pp[0], pp[1]);
    }
    o->st = epi_recon_run(r, x1, x2, n);
    EPI_FZ_ASSERT(IN(o->st, run_st), "epi_recon_run returned %d (%s)", o->st, epi_recon_last_message(r));
    EPI_FZ_ASSERT(epi_fz_message_ok(epi_recon_last_message(r)), "message");
    EPI_FZ_ASSERT(o->st == EPI_OK || epi_recon_last_message(r)[0] != '\0', "status %d without a message", o->st);

    epi_fz_fill(o->info, 16);
    for (key = EPI_RECON_INFO_F1; key <= EPI_RECON_INFO_FMAT_RESIDUAL; key++) {
        epi_status st = epi_recon_get_info(r, (epi_recon_info)key, &o->info[key - EPI_RECON_INFO_F1]);
        EPI_FZ_ASSERT(st == (o->st < 0 ? EPI_E_NO_RESULT : EPI_OK), "info %d: %d after %d", key, st, o->st);
    }
    epi_fz_fill(o->F, 9);
    epi_fz_fill(o->R, 9);
    epi_fz_fill(o->t, 3);
    epi_fz_fill(o->X, 3 * n);
    epi_fz_fill(o->c1, 2 * n);
    epi_fz_fill(o->c2, 2 * n);
    epi_fz_fill(o->err, n);
    memset(o->front, 0xAA, n);
    if (o->st < 0) {
        EPI_FZ_ASSERT(epi_fz_untouched(o->info, 16), "info written after failure");
        EPI_FZ_ASSERT(epi_recon_fundamental(r, o->F) == EPI_E_NO_RESULT, "F after failure");
        EPI_FZ_ASSERT(epi_recon_pose(r, o->R, o->t) == EPI_E_NO_RESULT, "pose after failure");
        {
            epi_status pst = epi_recon_points(r, o->X, n);
            EPI_FZ_ASSERT(pst == EPI_E_NO_RESULT || pst == EPI_E_INVALID_ARG, "points after failure: %d", pst);
        }
        EPI_FZ_ASSERT(epi_fz_untouched(o->F, 9) && epi_fz_untouched(o->R, 9) && epi_fz_untouched(o->t, 3) &&
                          epi_fz_untouched(o->X, 3 * n),
                      "outputs written after failure");
    } else {
        double scale = o->info[EPI_RECON_INFO_SCALE - EPI_RECON_INFO_F1];
        size_t in_front = 0;
        for (k = 0; k < 14; k++) /* all finite, but the focal sd (402, 403) may be +Inf */
            EPI_FZ_ASSERT(isfinite(o->info[k]) || ((k == 2 || k == 3) && o->info[k] == INFINITY),
                          "info %zu = %g", 400 + k, o->info[k]);
        EPI_FZ_ASSERT(o->info[0] > 0 && o->info[1] > 0, "f = %g %g", o->info[0], o->info[1]);
        EPI_FZ_ASSERT(o->info[2] >= 0 && o->info[3] >= 0, "sd = %g %g", o->info[2], o->info[3]); /* may be +Inf */
        EPI_FZ_ASSERT(o->info[EPI_RECON_INFO_N - EPI_RECON_INFO_F1] == (double)n, "N");
        EPI_FZ_ASSERT(o->info[EPI_RECON_INFO_REPROJECTION_ERROR - EPI_RECON_INFO_F1] >= 0, "E");
        EPI_FZ_ASSERT(epi_recon_fundamental(r, o->F) == EPI_OK, "F");
        EPI_FZ_ASSERT(epi_recon_get_info(r, EPI_RECON_INFO_MODEL, &model) == EPI_OK, "model");
        if (model == EPI_RECON_MODEL_ROTATION) /* no epipolar geometry: F = 0, t = 0 */
            EPI_FZ_ASSERT(o->F[0] == 0 && o->F[4] == 0 && o->F[8] == 0, "F of a rotation");
        else
            epi_fz_check_F(o->F);
        EPI_FZ_ASSERT(epi_recon_pose(r, o->R, o->t) == EPI_OK, "pose");
        epi_fz_check_rotation(o->R);
        EPI_FZ_ASSERT(fabs(norm3(o->t) - scale) <= 1e-9 * scale, "|t| = %.17g, INFO_SCALE = %.17g", norm3(o->t), scale);
        EPI_FZ_ASSERT(epi_recon_points(r, o->X, n) == EPI_OK, "points");
        EPI_FZ_ASSERT(epi_recon_points(r, o->X, n + 1) == EPI_E_INVALID_ARG, "points with another n");
        EPI_FZ_ASSERT(epi_recon_corrected_points(r, o->c1, o->c2, n) == EPI_OK, "corrected points");
        EPI_FZ_ASSERT(epi_recon_errors(r, o->err, n) == EPI_OK, "errors");
        EPI_FZ_ASSERT(epi_recon_in_front(r, o->front, n) == EPI_OK, "in_front");
        EPI_FZ_ASSERT(epi_recon_inliers(r, o->inl, n) == EPI_OK, "inliers");
        EPI_FZ_ASSERT(epi_recon_inliers(r, o->inl, n + 1) == EPI_E_INVALID_ARG, "inliers with another n");
        for (k = 0; k < n; k++) { /* an inlier's row is finite; an outlier's (robust on) NaN, not in front */
            int in = o->inl[k] == 1, rows_finite = epi_fz_all_finite(o->X + 3 * k, 3) &&
                epi_fz_all_finite(o->c1 + 2 * k, 2) && epi_fz_all_finite(o->c2 + 2 * k, 2);
            EPI_FZ_ASSERT(o->inl[k] <= 1, "inliers[%zu] = %d", k, o->inl[k]);
            EPI_FZ_ASSERT(in ? rows_finite && isfinite(o->err[k]) && o->err[k] >= 0
                             : isnan(o->X[3 * k]) && isnan(o->c1[2 * k]) && isnan(o->err[k]) && o->front[k] == 0,
                          "row %zu (inlier %d): X %g, error %g", k, in, o->X[3 * k], o->err[k]);
            EPI_FZ_ASSERT(o->front[k] <= 1, "in_front[%zu] = %d", k, o->front[k]);
            in_front += o->front[k];
        }
        EPI_FZ_ASSERT((double)in_front == o->info[EPI_RECON_INFO_N_IN_FRONT - EPI_RECON_INFO_F1],
                      "%zu in front, INFO_N_IN_FRONT = %g", in_front, o->info[EPI_RECON_INFO_N_IN_FRONT - EPI_RECON_INFO_F1]);
    }
    v = 0;
    EPI_FZ_ASSERT(epi_recon_get_info(r, (epi_recon_info)(EPI_RECON_INFO_F1 - 1), &v) == EPI_E_INVALID_ARG, "bad key");
    epi_recon_free(r);
}

/* ---------------------------------------------------------------- entry */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static double cov[81], Xa[3 * MAXN], Xb[3 * MAXN], ca1[2 * MAXN], ca2[2 * MAXN], cb1[2 * MAXN], cb2[2 * MAXN];
    static double ea[MAXN], eb[MAXN];
    static unsigned char fa[MAXN], fb[MAXN], ia[MAXN], ib[MAXN];
    blocks_in in;
    epi_fz p;
    int mode, i;
    size_t k;

    epi_fz_init(&p, data, size);
    mode = (int)epi_fz_range(&p, 0, 2);
    memset(&in, 0, sizeof in);

    if (mode == 0) {
        double w[9];
        int with_cov = (int)epi_fz_range(&p, 0, 1);
        for (i = 0; i < 9; i++)
            in.F[i] = epi_fz_front_double(&p);
        in.pp1[0] = epi_fz_front_double(&p);
        in.pp1[1] = epi_fz_front_double(&p);
        in.pp2[0] = epi_fz_front_double(&p);
        in.pp2[1] = epi_fz_front_double(&p);
        in.f[0] = epi_fz_front_double(&p);
        in.f[1] = epi_fz_front_double(&p);
        for (i = 0; i < 9; i++)
            in.R[i] = epi_fz_front_double(&p);
        for (i = 0; i < 3; i++)
            in.t[i] = epi_fz_front_double(&p);
        if (with_cov) {
            for (i = 0; i < 9; i++)
                w[i] = epi_fz_front_double(&p);
            for (i = 0; i < 81; i++)
                cov[i] = w[i / 9] * w[i % 9];
            in.cov = cov;
        }
        in.n = p.size / 32;
        if (in.n > 64)
            in.n = 64;
        for (k = 0; k < in.n; k++) {
            memcpy(x1 + 2 * k, p.data + 32 * k, 16);
            memcpy(x2 + 2 * k, p.data + 32 * k + 16, 16);
        }
        check_blocks(&in);
        return 0;
    }
    if (mode == 1) {
        double Fs[9];
        in.n = camera_pair(&p, &in, 64);
        in.true_pose = 1;
        if (epi_fundamental_from_pose(in.R, in.t, in.f, in.pp1, in.pp2, Fs) != EPI_OK || in.n == 0)
            return 0;
        memcpy(in.F, Fs, sizeof Fs);
        check_blocks(&in);
        return 0;
    }

    /* mode 2: the handle */
    {
        setting s[8];
        size_t ns = 0, n;
        int pp_kind, src, extra;
        double pp[4];
        run_out a, b;
        blocks_in cam;
        s[ns].key = EPI_RECON_FOCAL_METHOD; s[ns++].value = epi_fz_range(&p, 0, 4);
        s[ns].key = EPI_RECON_FMAT_METHOD; s[ns++].value = epi_fz_range(&p, 0, 8);
        /* the Gold Standard step is O(MAX_ITER^2 n) in the worst case */
        s[ns].key = EPI_RECON_MAX_ITER; s[ns++].value = 1 + epi_fz_range(&p, 0, 39);
        s[ns].key = EPI_RECON_ROBUST; s[ns++].value = epi_fz_range(&p, 0, 3); /* none .. lo_ransac */
        pp_kind = (int)epi_fz_range(&p, 0, 2); /* none, points, image size */
        src = (int)epi_fz_range(&p, 0, 1);      /* raw doubles or a camera pair */
        extra = (int)epi_fz_range(&p, 0, 3);
        while (extra-- > 0) {
            size_t idx = epi_fz_range(&p, 0, (uint32_t)EPI_NRECON_PARAMS - 1);
            int key = epi_recon_param_spec[idx].key;
            double lo, hi, v;
            epi_recon_param_bounds((epi_recon_param)key, &lo, &hi);
            switch (epi_fz_range(&p, 0, 3)) {
            case 0: v = lo; break;
            case 1: v = epi_recon_param_spec[idx].integer ? floor(lo + (hi < lo + 10 ? hi - lo : 10) *
                                                                        (epi_fz_range(&p, 0, 255) / 255.0))
                                                          : lo + (hi - lo) * (epi_fz_range(&p, 0, 65535) / 65535.0);
                    break;
            case 2: v = nextafter(hi, INFINITY); break;
            default: v = epi_fz_tail_double(&p); break;
            }
            if (key == EPI_RECON_MAX_ITER || key == EPI_RECON_FMAT_METHOD)
                continue; /* keep the cost bounded (see above) */
            s[ns].key = key;
            s[ns++].value = v;
        }
        if (src == 0) {
            for (i = 0; i < 4; i++)
                pp[i] = epi_fz_front_double(&p);
            n = p.size / 32;
            if (n > MAXN)
                n = MAXN;
            for (k = 0; k < n; k++) {
                memcpy(x1 + 2 * k, p.data + 32 * k, 16);
                memcpy(x2 + 2 * k, p.data + 32 * k + 16, 16);
            }
        } else {
            memset(&cam, 0, sizeof cam);
            n = camera_pair(&p, &cam, 256);
            pp[0] = cam.pp1[0]; pp[1] = cam.pp1[1]; pp[2] = cam.pp2[0]; pp[3] = cam.pp2[1];
            if (pp_kind == 2) { /* an image whose centre is the principal point */
                pp[0] = 2 * cam.pp1[0] + 1;
                pp[1] = 2 * cam.pp1[1] + 1;
            }
            for (k = 0; k < n && p.size >= 2; k++) { /* int16 noise, 1/64 px */
                int16_t q;
                memcpy(&q, p.data, 2);
                p.data += 2;
                p.size -= 2;
                x2[2 * k + (k & 1)] += q / 64.0;
            }
        }
        a.X = Xa; a.c1 = ca1; a.c2 = ca2; a.err = ea; a.front = fa; a.inl = ia;
        b.X = Xb; b.c1 = cb1; b.c2 = cb2; b.err = eb; b.front = fb; b.inl = ib;
        run_handle(s, ns, pp_kind, pp, n, &a);
        if (getenv("EPI_FUZZ_VERBOSE") != NULL)
            fprintf(stderr, "  handle: focal %g fmat %g iter %g pp %d src %d extra %zu n %zu -> %d\n", s[0].value,
                    s[1].value, s[2].value, pp_kind, src, ns - 3, n, a.st);
        if (pp_kind == 0 && n >= 8 && epi_fz_all_finite(x1, 2 * n) && epi_fz_all_finite(x2, 2 * n))
            EPI_FZ_ASSERT(a.st == EPI_E_NO_PRINCIPAL_POINT || a.st == EPI_E_INVALID_ARG,
                          "no principal points, status %d", a.st);
        run_handle(s, ns, pp_kind, pp, n, &b);
        EPI_FZ_ASSERT(a.st == b.st, "status %d then %d", a.st, b.st);
        EPI_FZ_ASSERT(epi_fz_same_bits(a.info, b.info, 16) && epi_fz_same_bits(a.F, b.F, 9) &&
                          epi_fz_same_bits(a.R, b.R, 9) && epi_fz_same_bits(a.t, b.t, 3) &&
                          epi_fz_same_bits(a.X, b.X, 3 * n) && epi_fz_same_bits(a.err, b.err, n) &&
                          memcmp(a.front, b.front, n) == 0 && memcmp(a.inl, b.inl, n) == 0,
                      "two fresh handles disagree");
    }
    return 0;
}
