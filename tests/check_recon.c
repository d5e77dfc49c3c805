/* SPDX-License-Identifier: BSD-3-Clause */
/* Two-view reconstruction on the public API (issue 3): exact recovery for
 * every focal method, agreement of the building blocks with the handle and
 * with the ground truth, optimality of the triangulation, invariances,
 * scale and world frame, the failure modes of 001 section 4.6, the
 * standard deviation of the focal lengths (Monte Carlo), and bad input. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "synth.h"
#include "testutil.h"

#define NMAX 256

/* ------------------------------------------------------------ scenes */

typedef struct scene {
    size_t n;
    double X[3 * NMAX];        /* camera-1 coordinates, scaled so that |t| = 1 */
    double x1[2 * NMAX], x2[2 * NMAX];
    double R[9], t[3];         /* X2 = R X1 + t, |t| = 1 (0 for a pure rotation) */
    double f1, f2, pp1[2], pp2[2];
} scene;

enum {
    SC_GENERAL_A, SC_GENERAL_B, SC_GENERAL_C, /* general position */
    SC_FIXATING,      /* the optical axes meet at (0, 0, 10), not isosceles */
    SC_SYMMETRIC,     /* they meet, and the triangle is isosceles */
    SC_ADVANCING,     /* camera 2 on camera 1's optical axis, then rotated */
    SC_TRANSLATION,   /* R = I */
    SC_ROTATION,      /* t = 0 */
    SC_PLANAR,        /* all points on one plane, general motion */
    SC_FAR,           /* general motion, scene 10^4 times farther than the baseline */
    SC_NEAR_FIXATING  /* the optical axes pass 0.1 apart at 10 m: the free method is unstable */
};

/* camera 2 at C (camera-1 frame) looking at P, rolled: the rows of R are its axes */
static void look_at(const double C[3], const double P[3], double roll, double R[9])
{
    double z[3] = { P[0] - C[0], P[1] - C[1], P[2] - C[2] }, up[3] = { 0, 1, 0 }, x[3], y[3], nz, nx, c, s;
    int i;
    nz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (i = 0; i < 3; i++)
        z[i] /= nz;
    x[0] = up[1] * z[2] - up[2] * z[1]; x[1] = up[2] * z[0] - up[0] * z[2]; x[2] = up[0] * z[1] - up[1] * z[0];
    nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (i = 0; i < 3; i++)
        x[i] /= nx;
    y[0] = z[1] * x[2] - z[2] * x[1]; y[1] = z[2] * x[0] - z[0] * x[2]; y[2] = z[0] * x[1] - z[1] * x[0];
    c = cos(roll); s = sin(roll);
    for (i = 0; i < 3; i++) {
        R[i] = c * x[i] + s * y[i];
        R[3 + i] = -s * x[i] + c * y[i];
        R[6 + i] = z[i];
    }
}

static void scene_make(scene *s, int kind, double f1, double f2)
{
    double C[3] = { 0, 0, 0 }, P[3] = { 0, 0, 10 }, w[3] = { 0, 0, 0 }, tn, far = 1.0;
    epi_synth_rng r;
    size_t i;
    int a;
    memset(s, 0, sizeof *s);
    s->n = 100;
    s->f1 = f1;
    s->f2 = f2;
    s->pp1[0] = 310; s->pp1[1] = 290;
    s->pp2[0] = 295; s->pp2[1] = 305;
    switch (kind) {
    case SC_GENERAL_A: C[0] = 3; C[1] = -1; C[2] = 1; P[0] = 0.5; P[1] = 1.5; look_at(C, P, 0.1, s->R); break;
    case SC_GENERAL_B: C[0] = -2.5; C[1] = 0.8; C[2] = 1.5; P[0] = -0.5; P[1] = -1; P[2] = 9; look_at(C, P, -0.2, s->R); break;
    case SC_GENERAL_C: C[0] = 1.5; C[1] = 2; C[2] = -0.5; P[0] = 1; P[1] = -1; P[2] = 11; look_at(C, P, 0.3, s->R); break;
    case SC_FIXATING: C[0] = 2.5; C[1] = 0.4; C[2] = 3; look_at(C, P, 0.1, s->R); break;
    case SC_SYMMETRIC: C[0] = 10 * sin(0.3); C[2] = 10 - 10 * cos(0.3); look_at(C, P, 0.2, s->R); break;
    case SC_ADVANCING: C[2] = 1.5; w[0] = 0.05; w[1] = 0.2; w[2] = 0.1; epi_synth_rotation(w, s->R); break;
    case SC_TRANSLATION: C[0] = 1; C[1] = 0.2; C[2] = -0.1; epi_synth_rotation(w, s->R); break;
    case SC_ROTATION: w[0] = 0.02; w[1] = 0.1; w[2] = 0.05; epi_synth_rotation(w, s->R); break;
    case SC_PLANAR: C[0] = 2; C[1] = 0.3; C[2] = 0.5; P[0] = 0.3; P[1] = 1; look_at(C, P, 0.05, s->R); break;
    case SC_NEAR_FIXATING: C[0] = 2.5; C[1] = 0.4; C[2] = 3; P[1] = 0.1; look_at(C, P, 0.1, s->R); break;
    default: /* SC_FAR */ C[0] = 3; C[1] = -1; C[2] = 1; P[0] = 0.5; P[1] = 1.5; look_at(C, P, 0.1, s->R); far = 1e4; break;
    }
    for (a = 0; a < 3; a++) /* t = -R C */
        s->t[a] = -(s->R[3 * a] * C[0] + s->R[3 * a + 1] * C[1] + s->R[3 * a + 2] * C[2]);
    tn = sqrt(s->t[0] * s->t[0] + s->t[1] * s->t[1] + s->t[2] * s->t[2]);
    if (tn == 0.0)
        tn = 1.0;
    for (a = 0; a < 3; a++)
        s->t[a] /= tn;
    epi_synth_seed(&r, 99);
    for (i = 0; i < s->n; i++) {
        double *X = s->X + 3 * i, Y[3];
        X[0] = -3 + 6 * epi_synth_uniform(&r);
        X[1] = -3 + 6 * epi_synth_uniform(&r);
        X[2] = kind == SC_PLANAR ? 10 + 0.3 * X[0] - 0.2 * X[1] : 8 + 4 * epi_synth_uniform(&r);
        for (a = 0; a < 3; a++)
            X[a] *= far / tn;
        for (a = 0; a < 3; a++)
            Y[a] = s->R[3 * a] * X[0] + s->R[3 * a + 1] * X[1] + s->R[3 * a + 2] * X[2] + s->t[a];
        s->x1[2 * i] = s->pp1[0] + f1 * X[0] / X[2];
        s->x1[2 * i + 1] = s->pp1[1] + f1 * X[1] / X[2];
        s->x2[2 * i] = s->pp2[0] + f2 * Y[0] / Y[2];
        s->x2[2 * i + 1] = s->pp2[1] + f2 * Y[1] / Y[2];
    }
}

static void add_noise(const scene *s, double sigma, unsigned seed, double *n1, double *n2)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_seed(&r, seed);
    for (i = 0; i < 2 * s->n; i++) {
        n1[i] = s->x1[i] + sigma * epi_synth_gauss(&r);
        n2[i] = s->x2[i] + sigma * epi_synth_gauss(&r);
    }
}

/* ------------------------------------------------------------ metrics */

/* rotation angle between R and S: |R - S|_F = 2 sqrt(2) sin(theta / 2),
 * accurate for tiny angles (acos of the trace is not) */
static double rot_err(const double R[9], const double S[9])
{
    double d = 0;
    int i;
    for (i = 0; i < 9; i++)
        d += (R[i] - S[i]) * (R[i] - S[i]);
    d = sqrt(d) / (2 * sqrt(2.0));
    return 2 * asin(d < 1 ? d : 1);
}

static double dir_err(const double a[3], const double b[3])
{
    double c[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

static double max_abs_diff(const double *a, const double *b, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > m)
            m = fabs(a[i] - b[i]);
    return m;
}

static int epi_t_all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* finite and a rotation to 1e-6 */
static int epi_t_all_finite_rot(const double R[9])
{
    int i, j, k;
    if (!epi_t_all_finite(R, 9))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double d = 0;
            for (k = 0; k < 3; k++)
                d += R[3 * i + k] * R[3 * j + k];
            if (fabs(d - (i == j)) > 1e-6)
                return 0;
        }
    return 1;
}

static double info(const epi_recon *r, epi_recon_info k)
{
    double v = NAN;
    ck_assert_int_eq(epi_recon_get_info(r, k, &v), EPI_OK);
    return v;
}

static epi_recon *recon_for(const scene *s, int method)
{
    epi_recon *r = epi_recon_create();
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_principal_points(r, s->pp1, s->pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, method), EPI_OK);
    if (method == EPI_FOCAL_KNOWN) {
        ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F1, s->f1), EPI_OK);
        ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F2, s->f2), EPI_OK);
    }
    return r;
}

static void true_F(const scene *s, double F[9])
{
    double f[2] = { s->f1, s->f2 };
    ck_assert_int_eq(epi_fundamental_from_pose(s->R, s->t, f, s->pp1, s->pp2, F), EPI_OK);
}

static scene sc;
static double n1[2 * NMAX], n2[2 * NMAX], X[3 * NMAX], c1[2 * NMAX], c2[2 * NMAX], err[NMAX];
static unsigned char front[NMAX];

/* ---------------------------------------------------------------- core */

static const int recovery_methods[5] = { EPI_FOCAL_FREE, EPI_FOCAL_EQUALISED, EPI_FOCAL_FIXED, EPI_FOCAL_KNOWN,
                                         EPI_FOCAL_AUTO };

START_TEST(exact_recovery)
{
    /* _i runs over (general scene, focal method): issue 3, item 1 */
    int kind = SC_GENERAL_A + _i / 5, method = recovery_methods[_i % 5];
    double R[9], t[3], E, f2 = method == EPI_FOCAL_FREE ? 950.0 : 800.0, used;
    size_t i;
    epi_recon *r;
    scene_make(&sc, kind, 800.0, f2);
    r = recon_for(&sc, method);
    ck_assert_msg(epi_recon_run(r, sc.x1, sc.x2, sc.n) == EPI_OK, "scene %d method %d: %s", kind, method,
                  epi_recon_last_message(r));
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) / 800.0 - 1.0), 1e-6);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F2) / f2 - 1.0), 1e-6);
    used = info(r, EPI_RECON_INFO_FOCAL_METHOD_USED);
    if (method == EPI_FOCAL_AUTO)
        ck_assert(used == EPI_FOCAL_EQUALISED || used == EPI_FOCAL_FIXED);
    else
        ck_assert(used == method);
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    ck_assert_msg(rot_err(R, sc.R) <= 1e-8, "scene %d method %d: rotation error %g rad", kind, method,
                  rot_err(R, sc.R));
    ck_assert_msg(dir_err(t, sc.t) <= 1e-8, "scene %d method %d: t error %g rad", kind, method, dir_err(t, sc.t));
    ck_assert_double_eq_tol(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), 1.0, 1e-12);
    ck_assert(info(r, EPI_RECON_INFO_SCALE) == 1.0);
    ck_assert_int_eq(epi_recon_points(r, X, sc.n), EPI_OK);
    ck_assert_msg(max_abs_diff(X, sc.X, 3 * sc.n) <= 1e-8, "scene %d method %d: |X - X_true| = %g", kind, method,
                  max_abs_diff(X, sc.X, 3 * sc.n));
    /* noise-free points need no correction and all lie in front */
    ck_assert_int_eq(epi_recon_corrected_points(r, c1, c2, sc.n), EPI_OK);
    ck_assert_double_le(max_abs_diff(c1, sc.x1, 2 * sc.n), 1e-6);
    ck_assert_double_le(max_abs_diff(c2, sc.x2, 2 * sc.n), 1e-6);
    ck_assert_int_eq(epi_recon_errors(r, err, sc.n), EPI_OK);
    for (i = 0, E = 0; i < sc.n; i++)
        E += err[i];
    ck_assert_double_eq_tol(E, info(r, EPI_RECON_INFO_REPROJECTION_ERROR), 1e-12 + 1e-9 * E);
    ck_assert_double_le(E, 1e-10);
    ck_assert_int_eq(epi_recon_in_front(r, front, sc.n), EPI_OK);
    for (i = 0; i < sc.n; i++)
        ck_assert_int_eq(front[i], 1);
    ck_assert_double_eq(info(r, EPI_RECON_INFO_N_IN_FRONT), (double)sc.n);
    ck_assert_double_eq(info(r, EPI_RECON_INFO_WARNINGS), 0);
    if (method == EPI_FOCAL_KNOWN)
        ck_assert_double_eq(info(r, EPI_RECON_INFO_F1_SD), 0);
    epi_recon_free(r);
}
END_TEST

START_TEST(building_blocks_on_true_data)
{
    /* each step alone, on the true F, reproduces the ground truth */
    double F[9], f[2], f1, sd[2] = { -1, -1 }, R[9], t[3], fv[2] = { 800, 950 };
    unsigned char fr[NMAX];
    int kind = SC_GENERAL_A + _i;
    scene_make(&sc, kind, 800.0, 950.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, f, sd), EPI_OK);
    ck_assert_double_le(fabs(f[0] / 800 - 1), 1e-9);
    ck_assert_double_le(fabs(f[1] / 950 - 1), 1e-9);
    ck_assert(sd[0] == -1 && sd[1] == -1); /* no covariance: sd not written */
    ck_assert_int_eq(epi_motion_from_fmat(F, fv, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, R, t), EPI_OK);
    ck_assert_double_le(rot_err(R, sc.R), 1e-10);
    ck_assert_double_le(dir_err(t, sc.t), 1e-10);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, fv, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, X, fr), EPI_OK);
    ck_assert_double_le(max_abs_diff(X, sc.X, 3 * sc.n), 1e-9);
    /* equal focal lengths: all three methods */
    scene_make(&sc, kind, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_equalised(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_OK);
    ck_assert_double_le(fabs(f1 / 800 - 1), 1e-9);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_OK);
    ck_assert_double_le(fabs(f1 / 800 - 1), 1e-9);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, f, NULL), EPI_OK);
    ck_assert_double_le(fabs(f[0] / 800 - 1) + fabs(f[1] / 800 - 1), 1e-9);
}
END_TEST

START_TEST(building_blocks_agree_with_handle)
{
    /* with noise: the handle's F, focal lengths, pose and points are what
     * the plain functions give on the same inputs */
    double F[9], cov[81], f[2], sd[2], R[9], t[3], R2[9], t2[3], X2[3 * NMAX], E;
    epi_recon *r;
    epi_fmat *fm = epi_fmat_create();
    scene_make(&sc, SC_GENERAL_B, 800.0, 950.0);
    add_noise(&sc, 0.5, 3, n1, n2);
    r = recon_for(&sc, EPI_FOCAL_FREE);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    ck_assert_int_eq(epi_recon_fundamental(r, F), EPI_OK);
    epi_fmat_set_param(fm, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD);
    ck_assert_int_ge(epi_fmat_estimate(fm, n1, n2, sc.n, R2), 0); /* R2: scratch F */
    ck_assert_double_le(epi_t_fdist(F, R2), 1e-12);
    ck_assert_int_eq(epi_fmat_covariance(fm, cov), EPI_OK);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, cov, f, sd), EPI_OK);
    ck_assert_double_le(fabs(f[0] / info(r, EPI_RECON_INFO_F1) - 1), 1e-9);
    ck_assert_double_le(fabs(f[1] / info(r, EPI_RECON_INFO_F2) - 1), 1e-9);
    ck_assert_double_le(fabs(sd[0] / info(r, EPI_RECON_INFO_F1_SD) - 1), 1e-6);
    ck_assert_double_le(fabs(sd[1] / info(r, EPI_RECON_INFO_F2_SD) - 1), 1e-6);
    ck_assert_int_eq(epi_motion_from_fmat(F, f, sc.pp1, sc.pp2, n1, n2, sc.n, R, t), EPI_OK);
    ck_assert_int_eq(epi_recon_pose(r, R2, t2), EPI_OK);
    ck_assert_double_le(rot_err(R, R2), 1e-9);
    ck_assert_double_le(dir_err(t, t2), 1e-9);
    ck_assert_int_eq(epi_recon_corrected_points(r, c1, c2, sc.n), EPI_OK);
    ck_assert_int_ge(epi_triangulate_points(R, t, f, sc.pp1, sc.pp2, c1, c2, sc.n, X, NULL), 0);
    ck_assert_int_eq(epi_recon_points(r, X2, sc.n), EPI_OK);
    ck_assert_double_le(max_abs_diff(X, X2, 3 * sc.n), 1e-7);
    /* with the free focal lengths the triangulation is that of F itself: its
     * E is the Gold Standard's (4.5.2, second paragraph) */
    ck_assert_int_ge(epi_fmat_get_info(fm, EPI_FMAT_INFO_REPROJECTION_ERROR, &E), 0);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_REPROJECTION_ERROR) / E - 1), 1e-6);
    epi_fmat_free(fm);
    epi_recon_free(r);
}
END_TEST

START_TEST(triangulation_is_optimal)
{
    /* for a fixed F the corrected points satisfy the epipolar equation, the
     * correction is normal to the constraint (first-order optimality of
     * 4.43), E is the sum of the E_alpha, and it agrees to first order with
     * the Sampson error of the same F (an independent computation) */
    double F[9], E, J = 0, samp[NMAX], Es = 0;
    size_t i;
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    add_noise(&sc, 1.0, 11, n1, n2);
    true_F(&sc, F);
    ck_assert_int_eq(epi_triangulate_optimal(F, n1, n2, sc.n, c1, c2, err, &E), EPI_OK);
    ck_assert_int_eq(epi_sampson_errors(F, n1, n2, sc.n, samp), EPI_OK);
    for (i = 0; i < sc.n; i++) {
        const double p1[3] = { c1[2 * i], c1[2 * i + 1], 1 }, p2[3] = { c2[2 * i], c2[2 * i + 1], 1 };
        double Fp1[3], Ftp2[3], g[4], d[4], gn, dn, cosang, c;
        int a;
        for (a = 0; a < 3; a++) {
            Fp1[a] = F[3 * a] * p1[0] + F[3 * a + 1] * p1[1] + F[3 * a + 2];
            Ftp2[a] = F[a] * p2[0] + F[3 + a] * p2[1] + F[6 + a];
        }
        c = p2[0] * Fp1[0] + p2[1] * Fp1[1] + Fp1[2];
        ck_assert_double_le(fabs(c) / sqrt(Fp1[0] * Fp1[0] + Fp1[1] * Fp1[1]), 1e-9); /* px from the line */
        /* gradient of x2^T F x1 in (x1, y1, x2, y2) vs the displacement */
        g[0] = Ftp2[0]; g[1] = Ftp2[1]; g[2] = Fp1[0]; g[3] = Fp1[1];
        d[0] = n1[2 * i] - c1[2 * i]; d[1] = n1[2 * i + 1] - c1[2 * i + 1];
        d[2] = n2[2 * i] - c2[2 * i]; d[3] = n2[2 * i + 1] - c2[2 * i + 1];
        gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + g[3] * g[3]);
        dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
        ck_assert_double_eq_tol(dn * dn, err[i], 1e-9 * (1 + err[i]));
        cosang = fabs(g[0] * d[0] + g[1] * d[1] + g[2] * d[2] + g[3] * d[3]) / (gn * dn);
        ck_assert_double_ge(cosang, 1 - 1e-9);
        J += samp[i];
        Es += err[i];
    }
    ck_assert_double_eq_tol(Es, E, 1e-12 * E);
    ck_assert_double_le(fabs(E / J - 1), 1e-3);
    /* optimal correction of already corrected points changes nothing */
    ck_assert_int_eq(epi_triangulate_optimal(F, c1, c2, sc.n, n1, n2, err, &E), EPI_OK);
    ck_assert_double_le(E, 1e-16);
    ck_assert_double_le(max_abs_diff(n1, c1, 2 * sc.n), 1e-9);
}
END_TEST

START_TEST(triangulation_matches_gold_standard)
{
    /* the Gold Standard reports E of (000 eq. 71) for its F; the optimal
     * triangulation of that F gives the same value */
    double F[9], E_gs, E;
    epi_fmat *fm = epi_fmat_create();
    scene_make(&sc, SC_GENERAL_C, 800.0, 800.0);
    add_noise(&sc, 0.7, 5, n1, n2);
    epi_fmat_set_param(fm, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD);
    ck_assert_int_ge(epi_fmat_estimate(fm, n1, n2, sc.n, F), 0);
    ck_assert_int_ge(epi_fmat_get_info(fm, EPI_FMAT_INFO_REPROJECTION_ERROR, &E_gs), 0);
    ck_assert_int_eq(epi_triangulate_optimal(F, n1, n2, sc.n, NULL, NULL, NULL, &E), EPI_OK);
    ck_assert_double_le(fabs(E / E_gs - 1), 1e-6);
    epi_fmat_free(fm);
}
END_TEST

START_TEST(pose_refinement_minimises_E)
{
    /* with known focal lengths the refined pose has a reprojection error no
     * larger than the chapter's closed form, and closer to the truth on
     * average over seeds */
    double Er, Ec, R[9], t[3];
    int seed, better = 0;
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    for (seed = 1; seed <= 5; seed++) {
        epi_recon *a = recon_for(&sc, EPI_FOCAL_KNOWN), *b = recon_for(&sc, EPI_FOCAL_KNOWN);
        add_noise(&sc, 1.0, (unsigned)seed, n1, n2);
        ck_assert_int_eq(epi_recon_set_param(b, EPI_RECON_REFINE_POSE, 0), EPI_OK);
        ck_assert_int_ge(epi_recon_run(a, n1, n2, sc.n), 0);
        ck_assert_int_ge(epi_recon_run(b, n1, n2, sc.n), 0);
        Er = info(a, EPI_RECON_INFO_REPROJECTION_ERROR);
        Ec = info(b, EPI_RECON_INFO_REPROJECTION_ERROR);
        ck_assert_double_le(Er, Ec * (1 + 1e-12));
        epi_recon_pose(a, R, t);
        {
            double Rb[9], tb[3];
            epi_recon_pose(b, Rb, tb);
            better += rot_err(R, sc.R) + dir_err(t, sc.t) <= rot_err(Rb, sc.R) + dir_err(tb, sc.t);
        }
        epi_recon_free(a);
        epi_recon_free(b);
    }
    ck_assert_int_ge(better, 3);
}
END_TEST

/* ----------------------------------------------------------- invariance */

START_TEST(renumbering_invariance)
{
    double R[9], t[3], Rr[9], tr[3], Xr[3 * NMAX];
    size_t i, n;
    epi_recon *a, *b;
    scene_make(&sc, SC_GENERAL_B, 800.0, 800.0);
    add_noise(&sc, 0.5, 21, n1, n2);
    n = sc.n;
    for (i = 0; i < n; i++) { /* reversed order */
        c1[2 * i] = n1[2 * (n - 1 - i)]; c1[2 * i + 1] = n1[2 * (n - 1 - i) + 1];
        c2[2 * i] = n2[2 * (n - 1 - i)]; c2[2 * i + 1] = n2[2 * (n - 1 - i) + 1];
    }
    a = recon_for(&sc, EPI_FOCAL_AUTO);
    b = recon_for(&sc, EPI_FOCAL_AUTO);
    ck_assert_int_ge(epi_recon_run(a, n1, n2, n), 0);
    ck_assert_int_ge(epi_recon_run(b, c1, c2, n), 0);
    ck_assert_double_le(fabs(info(a, EPI_RECON_INFO_F1) / info(b, EPI_RECON_INFO_F1) - 1), 1e-7);
    epi_recon_pose(a, R, t);
    epi_recon_pose(b, Rr, tr);
    ck_assert_double_le(rot_err(R, Rr), 1e-8);
    ck_assert_double_le(dir_err(t, tr), 1e-8);
    epi_recon_points(a, X, n);
    epi_recon_points(b, Xr, n);
    for (i = 0; i < n; i++) {
        int k;
        for (k = 0; k < 3; k++)
            ck_assert_double_eq_tol(X[3 * i + k], Xr[3 * (n - 1 - i) + k], 1e-6);
    }
    epi_recon_free(a);
    epi_recon_free(b);
}
END_TEST

START_TEST(swapping_images_inverts_the_pose)
{
    /* images swapped: f1 <-> f2 and X1 = R^T X2 - R^T t */
    double R[9], t[3], Rs[9], ts[3], Rt[9], mt[3];
    int a, b;
    epi_recon *r, *s;
    scene_make(&sc, SC_GENERAL_C, 800.0, 950.0);
    add_noise(&sc, 0.3, 8, n1, n2);
    r = recon_for(&sc, EPI_FOCAL_FREE);
    s = epi_recon_create();
    epi_recon_set_principal_points(s, sc.pp2, sc.pp1);
    epi_recon_set_param(s, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_FREE);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    ck_assert_int_ge(epi_recon_run(s, n2, n1, sc.n), 0);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) / info(s, EPI_RECON_INFO_F2) - 1), 1e-6);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F2) / info(s, EPI_RECON_INFO_F1) - 1), 1e-6);
    epi_recon_pose(r, R, t);
    epi_recon_pose(s, Rs, ts);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            Rt[3 * a + b] = R[3 * b + a];
    for (a = 0; a < 3; a++)
        mt[a] = -(Rt[3 * a] * t[0] + Rt[3 * a + 1] * t[1] + Rt[3 * a + 2] * t[2]);
    ck_assert_double_le(rot_err(Rs, Rt), 1e-6);
    ck_assert_double_le(dir_err(ts, mt), 1e-6);
    epi_recon_free(r);
    epi_recon_free(s);
}
END_TEST

START_TEST(scale_and_world_frame)
{
    double R[9], t[3], Xu[3 * NMAX], Xb[3 * NMAX], Rc[9], tc[3] = { 1, -2, 3 }, w[3] = { 0.3, -0.2, 0.1 }, d, s;
    size_t i;
    int k;
    epi_recon *r;
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    add_noise(&sc, 0.5, 2, n1, n2);
    r = recon_for(&sc, EPI_FOCAL_FIXED);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    epi_recon_points(r, Xu, sc.n);
    /* baseline */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_SCALE, EPI_SCALE_BASELINE), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_BASELINE, 2.5), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    epi_recon_pose(r, R, t);
    ck_assert_double_eq_tol(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), 2.5, 1e-12);
    ck_assert_double_eq_tol(info(r, EPI_RECON_INFO_SCALE), 2.5, 1e-15);
    epi_recon_points(r, Xb, sc.n);
    for (i = 0; i < 3 * sc.n; i++)
        ck_assert_double_eq_tol(Xb[i], 2.5 * Xu[i], 1e-9 * (1 + fabs(Xb[i])));
    /* distance between points 3 and 17 (section 4.5.3) */
    epi_recon_set_param(r, EPI_RECON_SCALE, EPI_SCALE_DISTANCE);
    epi_recon_set_param(r, EPI_RECON_POINT_I, 3);
    epi_recon_set_param(r, EPI_RECON_POINT_J, 17);
    epi_recon_set_param(r, EPI_RECON_DISTANCE, 0.75);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    epi_recon_points(r, Xb, sc.n);
    for (k = 0, d = 0; k < 3; k++)
        d += (Xb[9 + k] - Xb[51 + k]) * (Xb[9 + k] - Xb[51 + k]);
    ck_assert_double_eq_tol(sqrt(d), 0.75, 1e-12);
    s = info(r, EPI_RECON_INFO_SCALE);
    epi_recon_pose(r, R, t);
    ck_assert_double_eq_tol(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), s, 1e-12);
    /* world frame, eq. (4.60): X_w = Rc X + tc; the pose stays relative */
    epi_synth_rotation(w, Rc);
    epi_recon_set_param(r, EPI_RECON_SCALE, EPI_SCALE_UNIT);
    ck_assert_int_eq(epi_recon_set_world_frame(r, Rc, tc), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    epi_recon_points(r, Xb, sc.n);
    for (i = 0; i < sc.n; i++)
        for (k = 0; k < 3; k++) {
            double e = Rc[3 * k] * Xu[3 * i] + Rc[3 * k + 1] * Xu[3 * i + 1] + Rc[3 * k + 2] * Xu[3 * i + 2] + tc[k];
            ck_assert_double_eq_tol(Xb[3 * i + k], e, 1e-9);
        }
    ck_assert_int_eq(epi_recon_set_world_frame(r, NULL, NULL), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    epi_recon_points(r, Xb, sc.n);
    ck_assert_double_le(max_abs_diff(Xb, Xu, 3 * sc.n), 1e-12);
    epi_recon_free(r);
}
END_TEST

/* ---------------------------------------------------- focal uncertainty */

START_TEST(focal_sd_monte_carlo)
{
    /* issue 3, item 4: over 1000 noisy trials the spread of f agrees with
     * the reported first-order standard deviation within 20% */
    const int methods[3] = { EPI_FOCAL_FREE, EPI_FOCAL_EQUALISED, EPI_FOCAL_FIXED };
    const int trials = 1000;
    int m = methods[_i], k, ok = 0;
    double s1 = 0, s2 = 0, v = 0, g1 = 0, g2 = 0, w = 0, mean, emp, rep;
    epi_synth_rng rng;
    epi_recon *r;
    scene_make(&sc, SC_GENERAL_A, 800.0, m == EPI_FOCAL_FREE ? 900.0 : 800.0);
    r = recon_for(&sc, m);
    epi_synth_seed(&rng, 1000 + (uint64_t)m);
    for (k = 0; k < trials; k++) {
        size_t i;
        double f, sd;
        for (i = 0; i < 2 * sc.n; i++) {
            n1[i] = sc.x1[i] + 1.0 * epi_synth_gauss(&rng);
            n2[i] = sc.x2[i] + 1.0 * epi_synth_gauss(&rng);
        }
        if (epi_recon_run(r, n1, n2, sc.n) < 0)
            continue;
        ok++;
        f = info(r, EPI_RECON_INFO_F1);
        sd = info(r, EPI_RECON_INFO_F1_SD);
        s1 += f; s2 += f * f; v += sd * sd;
        f = info(r, EPI_RECON_INFO_F2);
        sd = info(r, EPI_RECON_INFO_F2_SD);
        g1 += f; g2 += f * f; w += sd * sd;
    }
    ck_assert_int_ge(ok, trials - 5);
    mean = s1 / ok;
    emp = sqrt(s2 / ok - mean * mean);
    rep = sqrt(v / ok);
    printf("focal sd, method %d: f1 mean %.2f, empirical sd %.3f, reported %.3f (ratio %.3f)\n", m, mean, emp, rep,
           emp / rep);
    ck_assert_double_le(fabs(emp / rep - 1), 0.2);
    ck_assert_double_le(fabs(mean / 800 - 1), 3 * emp / 800 + 0.01); /* no gross bias */
    mean = g1 / ok;
    emp = sqrt(g2 / ok - mean * mean);
    rep = sqrt(w / ok);
    ck_assert_double_le(fabs(emp / rep - 1), 0.2);
    epi_recon_free(r);
}
END_TEST

START_TEST(focal_sd_scales_with_noise)
{
    /* first order: doubling the noise doubles the reported sd */
    double sd1, sd2;
    epi_recon *r;
    scene_make(&sc, SC_GENERAL_B, 800.0, 800.0);
    r = recon_for(&sc, EPI_FOCAL_FIXED);
    add_noise(&sc, 0.25, 4, n1, n2);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    sd1 = info(r, EPI_RECON_INFO_F1_SD);
    {   /* same noise pattern, twice as large */
        size_t i;
        for (i = 0; i < 2 * sc.n; i++) {
            n1[i] = sc.x1[i] + 2 * (n1[i] - sc.x1[i]);
            n2[i] = sc.x2[i] + 2 * (n2[i] - sc.x2[i]);
        }
    }
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    sd2 = info(r, EPI_RECON_INFO_F1_SD);
    ck_assert_double_gt(sd1, 0);
    ck_assert_double_le(fabs(sd2 / sd1 - 2), 0.1);
    epi_recon_free(r);
}
END_TEST

START_TEST(focal_uncertain_warns)
{
    /* near-fixating with noise: the free focal lengths are unstable and the
     * reconstruction says so; raising the level silences the warning */
    double wr;
    epi_recon *r;
    scene_make(&sc, SC_NEAR_FIXATING, 800.0, 800.0);
    add_noise(&sc, 1.0, 1, n1, n2);
    r = recon_for(&sc, EPI_FOCAL_FREE);
    ck_assert_int_eq(epi_recon_run(r, n1, n2, sc.n), EPI_W_FOCAL_UNCERTAIN);
    ck_assert(info(r, EPI_RECON_INFO_F1_SD) > 0.1 * info(r, EPI_RECON_INFO_F1) ||
              info(r, EPI_RECON_INFO_F2_SD) > 0.1 * info(r, EPI_RECON_INFO_F2));
    wr = info(r, EPI_RECON_INFO_WARNINGS);
    ck_assert((int)wr & (1 << (EPI_W_FOCAL_UNCERTAIN - 1)));
    ck_assert(strlen(epi_recon_last_message(r)) > 0);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_SD_WARN, 1e6), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, n1, n2, sc.n), 0);
    ck_assert(!((int)info(r, EPI_RECON_INFO_WARNINGS) & (1 << (EPI_W_FOCAL_UNCERTAIN - 1))));
    epi_recon_free(r);
}
END_TEST

/* ------------------------------------------------------- failure modes */

typedef struct failure_case {
    int kind;
    int expect[5]; /* by focal method AUTO, FREE, EQUALISED, FIXED, KNOWN; 0 = must succeed exactly */
} failure_case;

static const failure_case failure_cases[] = {
    /* AUTO answers f1 = f2 where the free focal lengths have no answer,
     * and warns that the answer rests on that assumption */
    { SC_FIXATING, { EPI_W_FOCAL_AMBIGUOUS, EPI_E_FIXATING, EPI_E_FIXATING, 0, 0 } },
    { SC_SYMMETRIC, { EPI_E_SYMMETRIC, EPI_E_SYMMETRIC, EPI_E_SYMMETRIC, EPI_E_SYMMETRIC, 0 } },
    { SC_ADVANCING, { EPI_W_FOCAL_AMBIGUOUS, EPI_E_ADVANCING_CAMERA, EPI_E_ADVANCING_CAMERA, 0, 0 } },
    { SC_TRANSLATION,
      { EPI_E_PURE_TRANSLATION, EPI_E_PURE_TRANSLATION, EPI_E_PURE_TRANSLATION, EPI_E_PURE_TRANSLATION, 0 } },
    /* answered through the homography (a warning), except where the focal
     * lengths cannot come from it: f1 != f2 (FREE), or any unknown f of a plane */
    { SC_ROTATION,
      { EPI_W_PURE_ROTATION, EPI_E_PURE_ROTATION, EPI_W_PURE_ROTATION, EPI_W_PURE_ROTATION, EPI_W_PURE_ROTATION } },
    { SC_PLANAR,
      { EPI_E_PLANAR_SCENE, EPI_E_PLANAR_SCENE, EPI_E_PLANAR_SCENE, EPI_E_PLANAR_SCENE, EPI_W_PLANAR_SCENE } },
};

/* the answer of a planar or rotation scene through the homography: the
 * model, the pose within tol of the truth, the plane normal; with
 * homography_answer = 0 the old refusal */
static void check_homography_answer(const scene *s, int method, const double *y1, const double *y2, epi_status st,
                                    double tol)
{
    double R[9], t[3], nv[3], F[9];
    epi_recon *r = recon_for(s, method);
    int rotation = st == EPI_W_PURE_ROTATION;
    ck_assert_int_eq(epi_recon_run(r, y1, y2, s->n), st);
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    ck_assert_double_le(rot_err(R, s->R), tol);
    ck_assert_double_eq(info(r, EPI_RECON_INFO_MODEL), rotation ? EPI_RECON_MODEL_ROTATION : EPI_RECON_MODEL_HOMOGRAPHY);
    ck_assert_int_ne((int)info(r, EPI_RECON_INFO_WARNINGS) & (1 << (st - 1)), 0);
    ck_assert_int_eq(epi_recon_fundamental(r, F), EPI_OK);
    if (rotation) {
        ck_assert(t[0] == 0 && t[1] == 0 && t[2] == 0);
        if (method != EPI_FOCAL_KNOWN)
            ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) / 800 - 1), 100 * tol);
    } else {
        nv[0] = info(r, EPI_RECON_INFO_PLANE_NX);
        nv[1] = info(r, EPI_RECON_INFO_PLANE_NY);
        nv[2] = info(r, EPI_RECON_INFO_PLANE_NZ);
        ck_assert_double_le(dir_err(t, s->t), 10 * tol);
        ck_assert_double_le(fabs(sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]) - 1), 1e-9);
        ck_assert_double_eq(info(r, EPI_RECON_INFO_N_IN_FRONT), s->n);
    }
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_HOMOGRAPHY_ANSWER, 0), EPI_OK);
    ck_assert_int_eq(epi_recon_run(r, y1, y2, s->n), rotation ? EPI_E_PURE_ROTATION : EPI_E_PLANAR_SCENE);
    epi_recon_free(r);
}
#define NFAIL (sizeof failure_cases / sizeof failure_cases[0])

/* a failed run presents nothing: every getter says EPI_E_NO_RESULT and
 * leaves its sentinel-filled output alone */
static void assert_no_result(const epi_recon *r, size_t n)
{
    double v = 42, R[9], t[3], F[9];
    epi_t_fill(R, 9, -7.0);
    epi_t_fill(t, 3, -7.0);
    epi_t_fill(F, 9, -7.0);
    epi_t_fill(X, 3 * n, -7.0);
    epi_t_fill(c1, 2 * n, -7.0);
    epi_t_fill(err, n, -7.0);
    memset(front, 7, n);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_F1, &v), EPI_E_NO_RESULT);
    ck_assert(v == 42);
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_fundamental(r, F), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_points(r, X, n), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_corrected_points(r, c1, c2, n), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_errors(r, err, n), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_in_front(r, front, n), EPI_E_NO_RESULT);
    ck_assert(epi_t_all_equal(R, 9, -7.0) && epi_t_all_equal(t, 3, -7.0) && epi_t_all_equal(F, 9, -7.0));
    ck_assert(epi_t_all_equal(X, 3 * n, -7.0) && epi_t_all_equal(c1, 2 * n, -7.0) &&
              epi_t_all_equal(err, n, -7.0));
    ck_assert_int_eq(front[0], 7);
}

START_TEST(failure_modes_noise_free)
{
    /* issue 3, item 2: _i runs over (case, focal method) */
    const failure_case *fc = &failure_cases[_i / 5];
    int method = _i % 5, expect = fc->expect[method], st;
    epi_recon *r;
    scene_make(&sc, fc->kind, 800.0, 800.0);
    r = recon_for(&sc, method);
    st = epi_recon_run(r, sc.x1, sc.x2, sc.n);
    if (expect == EPI_W_PURE_ROTATION || expect == EPI_W_PLANAR_SCENE) {
        check_homography_answer(&sc, method, sc.x1, sc.x2, expect, 1e-8);
    } else if (expect >= 0) {
        double R[9], t[3];
        ck_assert_msg(st == expect, "scene %d method %d: %d %s", fc->kind, method, st, epi_recon_last_message(r));
        ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) / 800 - 1), 1e-6);
        epi_recon_pose(r, R, t);
        ck_assert_double_le(rot_err(R, sc.R), 1e-8);
        ck_assert_double_le(dir_err(t, sc.t), 1e-8);
    } else {
        ck_assert_msg(st == expect, "scene %d method %d: got %d, expected %d (%s)", fc->kind, method, st, expect,
                      epi_recon_last_message(r));
        ck_assert(strlen(epi_recon_last_message(r)) > 20);
        ck_assert_str_ne(epi_status_message(st), "unknown status");
        assert_no_result(r, sc.n);
    }
    epi_recon_free(r);
}
END_TEST

START_TEST(failure_modes_with_noise)
{
    /* the same diagnoses at 0.5 px of noise, where nothing is exactly zero:
     * each quantity is compared with its own standard deviation */
    static const int cases[][3] = { /* scene, method, status */
        { SC_FIXATING, EPI_FOCAL_FREE, EPI_E_FIXATING },
        { SC_SYMMETRIC, EPI_FOCAL_FIXED, EPI_E_SYMMETRIC },
        { SC_ADVANCING, EPI_FOCAL_FREE, EPI_E_ADVANCING_CAMERA },
        { SC_TRANSLATION, EPI_FOCAL_FIXED, EPI_E_PURE_TRANSLATION },
        { SC_ROTATION, EPI_FOCAL_AUTO, EPI_W_PURE_ROTATION },
        { SC_FAR, EPI_FOCAL_AUTO, EPI_W_PURE_ROTATION },
        { SC_FAR, EPI_FOCAL_KNOWN, EPI_W_PURE_ROTATION },
        { SC_PLANAR, EPI_FOCAL_AUTO, EPI_E_PLANAR_SCENE },
        { SC_PLANAR, EPI_FOCAL_KNOWN, EPI_W_PLANAR_SCENE },
    };
    int seed, c = _i, st;
    for (seed = 1; seed <= 3; seed++) {
        epi_recon *r;
        scene_make(&sc, cases[c][0], 800.0, 800.0);
        add_noise(&sc, 0.5, (unsigned)(100 * c + seed), n1, n2);
        r = recon_for(&sc, cases[c][1]);
        st = epi_recon_run(r, n1, n2, sc.n);
        ck_assert_msg(st == cases[c][2], "scene %d method %d seed %d: got %d (%s)", cases[c][0], cases[c][1], seed, st,
                      epi_recon_last_message(r));
        if (st > 0) /* the pose through the homography, at 0.5 px: within 0.01 rad */
            check_homography_answer(&sc, cases[c][1], n1, n2, st, 1e-2);
        else
            assert_no_result(r, sc.n);
        epi_recon_free(r);
    }
}
END_TEST

START_TEST(focal_imaginary)
{
    /* wrong principal points make the square roots of (4.30) and (4.39)
     * imaginary for this camera pair */
    double F[9], f[2] = { -1, -1 }, f1 = -1, q1[2] = { 300, 450 }, q2[2] = { 300, 150 }, q[2] = { 300, -10 };
    epi_recon *r;
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_free(F, q1, q2, NULL, f, NULL), EPI_E_FOCAL_IMAGINARY);
    ck_assert(f[0] == -1 && f[1] == -1);
    ck_assert_int_eq(epi_focal_fixed(F, q, q, NULL, &f1, NULL), EPI_E_FOCAL_IMAGINARY);
    ck_assert(f1 == -1);
    r = recon_for(&sc, EPI_FOCAL_FREE);
    epi_recon_set_principal_points(r, q1, q2);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_FOCAL_IMAGINARY);
    assert_no_result(r, sc.n);
    epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_FIXED);
    epi_recon_set_principal_points(r, q, q);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_FOCAL_IMAGINARY);
    assert_no_result(r, sc.n);
    epi_recon_free(r);
}
END_TEST

START_TEST(focal_functions_diagnose)
{
    /* the plain focal functions on the true F of each configuration */
    double F[9], f[2], f1;
    scene_make(&sc, SC_FIXATING, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, f, NULL), EPI_E_FIXATING);
    ck_assert_int_eq(epi_focal_equalised(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_E_FIXATING);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_OK); /* eq. (4.37) */
    ck_assert_double_le(fabs(f1 / 800 - 1), 1e-9);
    scene_make(&sc, SC_SYMMETRIC, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_E_SYMMETRIC);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, f, NULL), EPI_E_SYMMETRIC);
    scene_make(&sc, SC_ADVANCING, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, f, NULL), EPI_E_ADVANCING_CAMERA);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_OK);
    ck_assert_double_le(fabs(f1 / 800 - 1), 1e-9);
    scene_make(&sc, SC_TRANSLATION, 800.0, 800.0);
    true_F(&sc, F);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_E_PURE_TRANSLATION);
    ck_assert_int_eq(epi_focal_equalised(F, sc.pp1, sc.pp2, NULL, &f1, NULL), EPI_E_PURE_TRANSLATION);
}
END_TEST

START_TEST(known_focal_survives_degenerate_focal_configurations)
{
    /* symmetric cameras and pure translation defeat every focal method but
     * are standard stereo: with the focal lengths given they reconstruct */
    const int kinds[2] = { SC_SYMMETRIC, SC_TRANSLATION };
    int k;
    for (k = 0; k < 2; k++) {
        double R[9], t[3];
        epi_recon *r;
        scene_make(&sc, kinds[k], 800.0, 800.0);
        add_noise(&sc, 0.3, 77, n1, n2);
        r = recon_for(&sc, EPI_FOCAL_KNOWN);
        ck_assert_int_eq(epi_recon_run(r, n1, n2, sc.n), EPI_OK);
        epi_recon_pose(r, R, t);
        ck_assert_double_le(rot_err(R, sc.R), 0.005);
        ck_assert_double_le(dir_err(t, sc.t), 0.02);
        epi_recon_free(r);
    }
}
END_TEST

/* -------------------------------------------------------------- limits */

START_TEST(param_limits)
{
    epi_recon *r = epi_recon_create();
    int k;
    double v, lo, hi;
    for (k = EPI_RECON_FOCAL_METHOD; k <= EPI_RECON_HOMOGRAPHY_ANSWER; k++) {
        ck_assert_int_eq(epi_recon_param_bounds((epi_recon_param)k, &lo, &hi), EPI_OK);
        ck_assert_int_eq(epi_recon_get_param(r, (epi_recon_param)k, &v), EPI_OK);
        ck_assert_msg(v >= lo && v <= hi, "param %d default %g outside [%g, %g]", k, v, lo, hi);
        ck_assert_int_eq(epi_recon_set_param(r, (epi_recon_param)k, hi + 1 + fabs(hi)), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_set_param(r, (epi_recon_param)k, NAN), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_get_param(r, (epi_recon_param)k, &lo), EPI_OK);
        ck_assert(lo == v); /* old value kept */
        ck_assert_int_eq(epi_recon_set_param(r, (epi_recon_param)k, v), EPI_OK);
    }
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, 1.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, (epi_recon_param)299, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, (epi_recon_param)317, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_param(r, (epi_recon_param)317, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_bounds((epi_recon_param)317, &lo, &hi), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_bounds(EPI_RECON_F1, NULL, &hi), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(NULL, EPI_RECON_F1, 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_param(NULL, EPI_RECON_F1, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_param(r, EPI_RECON_F1, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_info(r, (epi_recon_info)399, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_info(r, (epi_recon_info)418, &v), EPI_E_INVALID_ARG);
    ck_assert_ptr_nonnull(epi_recon_last_message(NULL));
    epi_recon_free(NULL);
    epi_recon_free(r);
}
END_TEST

START_TEST(setter_limits)
{
    epi_recon *r = epi_recon_create();
    double pp[2] = { 1, 2 }, bad[2] = { NAN, 0 }, a[2] = { -1, -1 }, b[2] = { -1, -1 }, Rc[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 },
           tc[3] = { 0, 0, 0 };
    ck_assert_int_eq(epi_recon_get_principal_points(r, a, b), EPI_E_NO_PRINCIPAL_POINT);
    ck_assert(a[0] == -1 && b[0] == -1);
    ck_assert_int_eq(epi_recon_set_principal_points(r, pp, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_principal_points(r, pp, bad), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_recon_get_principal_points(r, a, b), EPI_E_NO_PRINCIPAL_POINT);
    ck_assert_int_eq(epi_recon_set_image_size(r, 0, 100), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(r, 640, INFINITY), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(r, 640, 480), EPI_OK);
    ck_assert_int_eq(epi_recon_get_principal_points(r, a, b), EPI_OK);
    ck_assert(a[0] == 319.5 && a[1] == 239.5 && b[0] == 319.5 && b[1] == 239.5);
    ck_assert_int_eq(epi_recon_set_principal_points(r, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_recon_get_principal_points(r, a, b), EPI_E_NO_PRINCIPAL_POINT);
    ck_assert_int_eq(epi_recon_set_principal_points(NULL, pp, pp), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(NULL, 1, 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_principal_points(NULL, a, b), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_world_frame(r, Rc, NULL), EPI_E_INVALID_ARG);
    Rc[1] = 0.1; /* not orthonormal */
    ck_assert_int_eq(epi_recon_set_world_frame(r, Rc, tc), EPI_E_INVALID_ARG);
    Rc[1] = 0; Rc[8] = -1; /* a reflection */
    ck_assert_int_eq(epi_recon_set_world_frame(r, Rc, tc), EPI_E_INVALID_ARG);
    Rc[8] = 1; tc[0] = NAN;
    ck_assert_int_eq(epi_recon_set_world_frame(r, Rc, tc), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_recon_set_world_frame(NULL, NULL, NULL), EPI_E_INVALID_ARG);
    epi_recon_free(r);
}
END_TEST

START_TEST(run_limits)
{
    epi_recon *r;
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    r = epi_recon_create();
    assert_no_result(r, sc.n); /* before any run */
    ck_assert_int_eq(epi_recon_run(NULL, sc.x1, sc.x2, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_NO_PRINCIPAL_POINT);
    assert_no_result(r, sc.n);
    epi_recon_set_principal_points(r, sc.pp1, sc.pp2);
    ck_assert_int_eq(epi_recon_run(r, NULL, sc.x2, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, 7), EPI_E_TOO_FEW_POINTS);
    memcpy(n1, sc.x1, sizeof sc.x1);
    n1[13] = NAN;
    ck_assert_int_eq(epi_recon_run(r, n1, sc.x2, sc.n), EPI_E_NONFINITE);
    n1[13] = INFINITY;
    ck_assert_int_eq(epi_recon_run(r, sc.x1, n1, sc.n), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, (size_t)-1), EPI_E_OVERFLOW);
    epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_INVALID_ARG); /* F1, F2 unset */
    epi_recon_set_param(r, EPI_RECON_F1, 800);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_INVALID_ARG);
    epi_recon_set_param(r, EPI_RECON_F2, 800);
    epi_recon_set_param(r, EPI_RECON_SCALE, EPI_SCALE_DISTANCE);
    epi_recon_set_param(r, EPI_RECON_POINT_J, 100); /* = n */
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_INVALID_ARG);
    epi_recon_set_param(r, EPI_RECON_POINT_J, 0); /* = i */
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_E_INVALID_ARG);
    assert_no_result(r, sc.n);
    epi_recon_set_param(r, EPI_RECON_POINT_J, 5);
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_OK);
    ck_assert_str_eq(epi_recon_last_message(r), "");
    /* getters: NULL and a different n are refused and write nothing */
    epi_t_fill(X, 3 * sc.n, -7.0);
    ck_assert_int_eq(epi_recon_points(r, X, sc.n - 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_points(r, NULL, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_errors(r, err, sc.n + 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_in_front(r, NULL, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_corrected_points(r, c1, c1, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_pose(r, NULL, X), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_fundamental(NULL, X), EPI_E_INVALID_ARG);
    ck_assert(epi_t_all_equal(X, 3 * sc.n, -7.0));
    /* coincident points: no F and no homography is singled out */
    {
        size_t i;
        epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_AUTO);
        epi_recon_set_param(r, EPI_RECON_SCALE, EPI_SCALE_UNIT);
        for (i = 0; i < sc.n; i++) {
            n1[2 * i] = 10; n1[2 * i + 1] = 20;
            n2[2 * i] = 30; n2[2 * i + 1] = 40;
        }
        ck_assert_int_eq(epi_recon_run(r, n1, n2, sc.n), EPI_E_DEGENERATE);
        assert_no_result(r, sc.n);
        ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_OK);
    }
    /* a failure after a success removes the result */
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, 3), EPI_E_TOO_FEW_POINTS);
    assert_no_result(r, sc.n);
    epi_recon_free(r);
}
END_TEST

START_TEST(building_block_limits)
{
    double F[9], f[2] = { 800, 800 }, out[9], t[3], fo[2], one = -7, cov[81];
    unsigned char fr[NMAX];
    scene_make(&sc, SC_GENERAL_A, 800.0, 800.0);
    true_F(&sc, F);
    epi_t_fill(out, 9, -7.0);
    epi_t_fill(fo, 2, -7.0);
    epi_t_fill(cov, 81, 0.0);
    /* focal functions */
    ck_assert_int_eq(epi_focal_free(NULL, sc.pp1, sc.pp2, NULL, fo, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_free(F, NULL, sc.pp2, NULL, fo, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_fixed(F, sc.pp1, sc.pp2, NULL, F, NULL), EPI_E_ALIASING);
    ck_assert_int_eq(epi_focal_free(F, sc.pp1, sc.pp2, cov, fo, cov + 3), EPI_E_ALIASING);
    cov[4] = NAN;
    ck_assert_int_eq(epi_focal_equalised(F, sc.pp1, sc.pp2, cov, &one, NULL), EPI_E_NONFINITE);
    ck_assert(one == -7 && fo[0] == -7 && fo[1] == -7);
    epi_t_fill(out, 9, 0.0);
    ck_assert_int_eq(epi_focal_fixed(out, sc.pp1, sc.pp2, NULL, &one, NULL), EPI_E_INVALID_ARG); /* F = 0 */
    memcpy(out, F, sizeof F);
    out[2] = INFINITY;
    ck_assert_int_eq(epi_focal_free(out, sc.pp1, sc.pp2, NULL, fo, NULL), EPI_E_NONFINITE);
    ck_assert(fo[0] == -7);
    /* motion */
    epi_t_fill(out, 9, -7.0);
    epi_t_fill(t, 3, -7.0);
    ck_assert_int_eq(epi_motion_from_fmat(F, f, sc.pp1, sc.pp2, sc.x1, sc.x2, 0, out, t), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(F, NULL, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, out, t), EPI_E_INVALID_ARG);
    fo[0] = 0; fo[1] = 800;
    ck_assert_int_eq(epi_motion_from_fmat(F, fo, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, out, t), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(F, f, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, (double *)sc.x1 + 4, t),
                     EPI_E_ALIASING);
    memcpy(n1, sc.x1, sizeof sc.x1);
    n1[0] = NAN;
    ck_assert_int_eq(epi_motion_from_fmat(F, f, sc.pp1, sc.pp2, n1, sc.x2, sc.n, out, t), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_motion_from_fmat(F, f, sc.pp1, sc.pp2, sc.x1, sc.x2, (size_t)-1 / 2, out, t),
                     EPI_E_OVERFLOW);
    ck_assert(epi_t_all_equal(out, 9, -7.0) && epi_t_all_equal(t, 3, -7.0));
    /* optimal triangulation */
    epi_t_fill(c1, 2 * sc.n, -7.0);
    ck_assert_int_eq(epi_triangulate_optimal(NULL, sc.x1, sc.x2, sc.n, c1, c2, err, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_optimal(F, sc.x1, sc.x2, 0, c1, c2, err, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_optimal(F, n1, sc.x2, sc.n, c1, c2, err, NULL), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_triangulate_optimal(F, sc.x1, sc.x2, sc.n, c1, c1 + 3, err, NULL), EPI_E_ALIASING);
    ck_assert_int_eq(epi_triangulate_optimal(F, sc.x1, sc.x2, sc.n, sc.x1 + 2, NULL, NULL, NULL), EPI_E_ALIASING);
    ck_assert(epi_t_all_equal(c1, 2 * sc.n, -7.0));
    ck_assert_int_eq(epi_triangulate_optimal(F, sc.x1, sc.x2, 1, c1, NULL, NULL, NULL), EPI_OK); /* n = 1 works */
    /* 3-D points */
    epi_t_fill(X, 3 * sc.n, -7.0);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, NULL, fr),
                     EPI_E_INVALID_ARG);
    memcpy(out, sc.R, sizeof sc.R);
    out[0] += 0.01; /* not a rotation */
    ck_assert_int_eq(epi_triangulate_points(out, sc.t, f, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, X, fr),
                     EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, n1, sc.x2, sc.n, X, fr), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, X,
                                            (unsigned char *)X + 8), EPI_E_ALIASING);
    ck_assert(epi_t_all_equal(X, 3 * sc.n, -7.0));
    /* F from a pose */
    epi_t_fill(out, 9, -7.0);
    epi_t_fill(t, 3, 0.0);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, t, f, sc.pp1, sc.pp2, out), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, sc.t, NULL, sc.pp1, sc.pp2, out), EPI_E_INVALID_ARG);
    ck_assert(epi_t_all_equal(out, 9, -7.0));
    /* a point at infinity in one image (on the baseline) is flagged, not a crash */
    {
        double p1[2] = { sc.pp1[0], sc.pp1[1] }, p2[2], R0[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, tz[3] = { 0, 0, 1 };
        unsigned char fl = 7;
        p2[0] = sc.pp2[0]; p2[1] = sc.pp2[1];
        ck_assert_int_eq(epi_triangulate_points(R0, tz, f, sc.pp1, sc.pp2, p1, p2, 1, X, &fl), EPI_W_POINTS_BEHIND);
        ck_assert_int_eq(fl, 0);
        ck_assert(isfinite(X[0]) && isfinite(X[1]) && isfinite(X[2]));
    }
}
END_TEST

/* statuses the reconstruction may return */
static int known_status(epi_status st)
{
    static const int ok[] = { EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_W_FOCAL_UNCERTAIN,
                              EPI_W_POINTS_BEHIND, EPI_E_INVALID_ARG, EPI_E_NO_MEMORY, EPI_E_NONFINITE,
                              EPI_E_OVERFLOW, EPI_E_NUMERICAL, EPI_E_ALIASING, EPI_E_TOO_FEW_POINTS,
                              EPI_E_DEGENERATE, EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING, EPI_E_SYMMETRIC,
                              EPI_E_PURE_ROTATION, EPI_E_PLANAR_SCENE, EPI_E_PURE_TRANSLATION,
                              EPI_E_ADVANCING_CAMERA, EPI_W_PLANAR_SCENE, EPI_W_PURE_ROTATION,
                              EPI_W_FOCAL_AMBIGUOUS, EPI_W_FOCAL_MODEL_REJECTED };
    size_t k;
    for (k = 0; k < sizeof ok / sizeof ok[0]; k++)
        if (st == ok[k])
            return 1;
    return 0;
}

START_TEST(random_input_is_safe)
{
    /* garbage in (random F, points, scales over 12 orders of magnitude,
     * duplicated points): a known status, finite outputs on success,
     * untouched outputs on failure, never a crash */
    epi_synth_rng rng;
    int trial;
    epi_synth_seed(&rng, 4242);
    for (trial = 0; trial < 100; trial++) {
        double F[9], cov[81] = { 0 }, f[2] = { -7, -7 }, sd[2] = { -7, -7 }, f1 = -7, R[9], t[3], E = -7, pp[2];
        double scale = pow(10.0, -6 + 12 * epi_synth_uniform(&rng));
        size_t n = 8 + (size_t)(40 * epi_synth_uniform(&rng)), i;
        epi_status st;
        epi_recon *r;
        int k;
        for (k = 0; k < 9; k++)
            F[k] = epi_synth_gauss(&rng) * (epi_synth_uniform(&rng) < 0.2 ? 0 : 1);
        for (k = 0; k < 9; k++)
            cov[10 * k] = scale * epi_synth_uniform(&rng);
        pp[0] = scale * epi_synth_gauss(&rng);
        pp[1] = scale * epi_synth_gauss(&rng);
        for (i = 0; i < 2 * n; i++) {
            n1[i] = scale * epi_synth_gauss(&rng);
            n2[i] = (epi_synth_uniform(&rng) < 0.1) ? n1[i] : scale * epi_synth_gauss(&rng);
        }
        st = epi_focal_free(F, pp, pp, trial % 2 ? cov : NULL, f, sd);
        ck_assert(known_status(st));
        if (st >= 0)
            ck_assert(isfinite(f[0]) && isfinite(f[1]) && f[0] > 0 && f[1] > 0 && (trial % 2 == 0 || sd[0] >= 0));
        else
            ck_assert(f[0] == -7 && f[1] == -7 && sd[0] == -7);
        st = epi_focal_fixed(F, pp, pp, cov, &f1, NULL);
        ck_assert(known_status(st) && (st < 0 ? f1 == -7 : isfinite(f1) && f1 > 0));
        f[0] = scale * (0.01 + epi_synth_uniform(&rng));
        f[1] = f[0];
        epi_t_fill(R, 9, -7.0);
        st = epi_motion_from_fmat(F, f, pp, pp, n1, n2, n, R, t);
        ck_assert(known_status(st));
        ck_assert(st < 0 ? epi_t_all_equal(R, 9, -7.0) : epi_t_all_finite_rot(R));
        epi_t_fill(c1, 2 * n, -7.0);
        st = epi_triangulate_optimal(F, n1, n2, n, c1, c2, err, &E);
        ck_assert(known_status(st));
        ck_assert(st < 0 ? epi_t_all_equal(c1, 2 * n, -7.0) : isfinite(E) && E >= 0);
        r = epi_recon_create();
        epi_recon_set_principal_points(r, pp, pp);
        epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, trial % 5);
        epi_recon_set_param(r, EPI_RECON_F1, f[0]);
        epi_recon_set_param(r, EPI_RECON_F2, f[1]);
        st = epi_recon_run(r, n1, n2, n);
        ck_assert_msg(known_status(st), "trial %d: status %d", trial, st);
        if (st >= 0) {
            ck_assert_int_eq(epi_recon_points(r, X, n), EPI_OK);
            ck_assert(epi_t_all_finite(X, 3 * n));
            ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
            ck_assert(epi_t_all_finite_rot(R));
            ck_assert(isfinite(info(r, EPI_RECON_INFO_F1)) && info(r, EPI_RECON_INFO_F1) > 0);
        } else {
            assert_no_result(r, n);
        }
        epi_recon_free(r);
    }
}
END_TEST

static Suite *recon_suite(void)
{
    Suite *s = suite_create("recon");
    TCase *core = tcase_create("core"), *inv = tcase_create("invariance"), *sd = tcase_create("uncertainty");
    TCase *fail = tcase_create("failure_modes"), *lim = tcase_create("limits");
    tcase_add_loop_test(core, exact_recovery, 0, 15);
    tcase_add_loop_test(core, building_blocks_on_true_data, 0, 3);
    tcase_add_test(core, building_blocks_agree_with_handle);
    tcase_add_test(core, triangulation_is_optimal);
    tcase_add_test(core, triangulation_matches_gold_standard);
    tcase_add_test(core, pose_refinement_minimises_E);
    tcase_add_test(inv, renumbering_invariance);
    tcase_add_test(inv, swapping_images_inverts_the_pose);
    tcase_add_test(inv, scale_and_world_frame);
    tcase_add_loop_test(sd, focal_sd_monte_carlo, 0, 3);
    tcase_add_test(sd, focal_sd_scales_with_noise);
    tcase_add_test(sd, focal_uncertain_warns);
    tcase_set_timeout(sd, 300);
    tcase_add_loop_test(fail, failure_modes_noise_free, 0, (int)(5 * NFAIL));
    tcase_add_loop_test(fail, failure_modes_with_noise, 0, 9);
    tcase_add_test(fail, focal_imaginary);
    tcase_add_test(fail, focal_functions_diagnose);
    tcase_add_test(fail, known_focal_survives_degenerate_focal_configurations);
    tcase_add_test(lim, param_limits);
    tcase_add_test(lim, setter_limits);
    tcase_add_test(lim, run_limits);
    tcase_add_test(lim, building_block_limits);
    tcase_add_test(lim, random_input_is_safe);
    tcase_set_timeout(lim, 120);
    suite_add_tcase(s, core);
    suite_add_tcase(s, inv);
    suite_add_tcase(s, sd);
    suite_add_tcase(s, fail);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(recon_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
