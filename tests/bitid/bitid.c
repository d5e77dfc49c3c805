/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Bit-identity fingerprint of the library's results: runs the public API
 * over a fixed set of synthetic scenes (tests/support/synth.c, fixed seeds),
 * methods and settings, and hashes the bytes of every double, status and
 * mask it returns with FNV-1a (64 bit). It prints one hash per section and
 * a total:
 *
 *   bitid fmat <16 hex>       all methods x scenes x settings: F, info, covariance
 *   bitid robust <16 hex>     RANSAC, MSAC, LMedS, LO-RANSAC among mismatches
 *   bitid recon <16 hex>      focal methods, scales, world frame, refinement,
 *                             and the failure statuses of degenerate scenes
 *   bitid utilities <16 hex>  the free functions of the public header
 *   bitid total <16 hex>
 *
 * A restructuring that claims to preserve behaviour must leave the total
 * unchanged; the ctest `bitid` compares it with tests/bitid/expected.txt.
 * Any other change of results updates that file in a commit of its own.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "epipolar.h"
#include "synth.h"

#define NMAX 512
#define FNV_OFFSET 0xcbf29ce484222325ULL
#define FNV_PRIME 0x100000001b3ULL

typedef struct hash {
    uint64_t h;
} hash;

static void h_init(hash *h) { h->h = FNV_OFFSET; }

static void h_bytes(hash *h, const void *p, size_t len)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < len; i++) {
        h->h ^= b[i];
        h->h *= FNV_PRIME;
    }
}

/* -v: one line per run (section, run number, status, hash so far), to find
 * the first run whose results differ between two builds */
static int verbose;

static void h_report(const char *section, const hash *h, int run, epi_status st)
{
    if (verbose)
        printf("  %s %d status %d %016llx\n", section, run, st, (unsigned long long)h->h);
}

static void h_int(hash *h, long v) { h_bytes(h, &v, sizeof v); }
static void h_doubles(hash *h, const double *v, size_t n) { h_bytes(h, v, n * sizeof *v); }

/* ------------------------------------------------------------- scenes */

enum { SC_PLANES, SC_SPHERE, SC_RANDOM, SC_ONE_PLANE, N_FMAT_SCENES };

/* the synth scene of the given kind; SC_ONE_PLANE flattens the random
 * points onto one tilted plane (the homography warning's case) */
static void make_scene(epi_synth_scene *s, int kind)
{
    double t[3];
    size_t i;
    if (kind == SC_PLANES)
        epi_synth_make(s, EPI_SYNTH_TWO_PLANES, 1200.0);
    else if (kind == SC_SPHERE)
        epi_synth_make(s, EPI_SYNTH_SPHERE, 1000.0);
    else
        epi_synth_make(s, EPI_SYNTH_RANDOM, 800.0);
    if (kind == SC_ONE_PLANE) {
        memcpy(t, s->t, sizeof t);
        for (i = 0; i < s->n; i++)
            s->X[3 * i + 2] = 4.0 + 0.3 * s->X[3 * i] - 0.2 * s->X[3 * i + 1];
        epi_synth_project(s, epi_synth_rot2, t);
    }
}

/* camera 2 at C (camera-1 frame) looking at P, rolled; the rows of R are its axes */
static void look_at(const double C[3], const double P[3], double roll, double R[9])
{
    double z[3], x[3], y[3], nz, nx, c = cos(roll), sn = sin(roll);
    int i;
    for (i = 0; i < 3; i++)
        z[i] = P[i] - C[i];
    nz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (i = 0; i < 3; i++)
        z[i] /= nz;
    x[0] = z[2]; x[1] = 0.0; x[2] = -z[0]; /* up (0, 1, 0) x z */
    nx = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= nx; x[2] /= nx;
    y[0] = z[1] * x[2] - z[2] * x[1]; y[1] = z[2] * x[0] - z[0] * x[2]; y[2] = z[0] * x[1] - z[1] * x[0];
    for (i = 0; i < 3; i++) {
        R[i] = c * x[i] + sn * y[i];
        R[3 + i] = -sn * x[i] + c * y[i];
        R[6 + i] = z[i];
    }
}

/* recon scenes: 100 points drawn with the synth generator (seed 99) in
 * [-3, 3]^2 x [8, 12] (or on a tilted plane), seen from camera 2 at C
 * looking at P (R = I when P is NULL); far moves the points away from the
 * baseline */
typedef struct rscene {
    size_t n;
    double x1[2 * NMAX], x2[2 * NMAX];
    double pp1[2], pp2[2], f1, f2;
} rscene;

static void make_rscene(rscene *rs, const double C[3], const double *P, double roll, double far, int planar)
{
    double R[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, t[3];
    epi_synth_rng r;
    size_t i;
    int a;
    if (P)
        look_at(C, P, roll, R);
    for (a = 0; a < 3; a++)
        t[a] = -(R[3 * a] * C[0] + R[3 * a + 1] * C[1] + R[3 * a + 2] * C[2]);
    rs->n = 100;
    rs->f1 = rs->f2 = 800.0;
    rs->pp1[0] = 310; rs->pp1[1] = 290;
    rs->pp2[0] = 295; rs->pp2[1] = 305;
    epi_synth_seed(&r, 99);
    for (i = 0; i < rs->n; i++) {
        double X[3], Y[3];
        X[0] = -3 + 6 * epi_synth_uniform(&r);
        X[1] = -3 + 6 * epi_synth_uniform(&r);
        X[2] = planar ? 10 + 0.3 * X[0] - 0.2 * X[1] : 8 + 4 * epi_synth_uniform(&r);
        for (a = 0; a < 3; a++)
            X[a] *= far;
        for (a = 0; a < 3; a++)
            Y[a] = R[3 * a] * X[0] + R[3 * a + 1] * X[1] + R[3 * a + 2] * X[2] + t[a];
        rs->x1[2 * i] = rs->pp1[0] + rs->f1 * X[0] / X[2];
        rs->x1[2 * i + 1] = rs->pp1[1] + rs->f1 * X[1] / X[2];
        rs->x2[2 * i] = rs->pp2[0] + rs->f2 * Y[0] / Y[2];
        rs->x2[2 * i + 1] = rs->pp2[1] + rs->f2 * Y[1] / Y[2];
    }
}

static void add_noise(size_t n, const double *x1, const double *x2, double sigma, uint64_t seed, double *o1,
                      double *o2)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_seed(&r, seed);
    for (i = 0; i < 2 * n; i++) {
        o1[i] = x1[i] + sigma * epi_synth_gauss(&r);
        o2[i] = x2[i] + sigma * epi_synth_gauss(&r);
    }
}

/* --------------------------------------------------------------- fmat */

static void hash_fmat_result(hash *h, epi_fmat *e, epi_status st, const double F[9], size_t n)
{
    double cov[81], v;
    static unsigned char mask[NMAX];
    int k;
    h_int(h, st);
    h_doubles(h, F, 9);
    for (k = EPI_FMAT_INFO_RESIDUAL; k <= EPI_FMAT_INFO_DEGENERATE_SAMPLES; k++) {
        epi_status s = epi_fmat_get_info(e, (epi_fmat_info)k, &v);
        h_int(h, s);
        if (s >= 0)
            h_doubles(h, &v, 1);
    }
    st = epi_fmat_covariance(e, cov);
    h_int(h, st);
    if (st >= 0)
        h_doubles(h, cov, 81);
    st = epi_fmat_inliers(e, mask, n);
    h_int(h, st);
    if (st >= 0)
        h_bytes(h, mask, n);
}

static uint64_t section_fmat(void)
{
    /* settings: { INIT, ML_SOLVER, CENTERING, F0, HOMOGRAPHY_CHECK, MAX_ITER } */
    static const double settings[][6] = {
        { EPI_FMAT_INIT_TAUBIN, EPI_FMAT_SOLVER_FNS, EPI_FMAT_CENTER_CENTROID, 0, 1, 100 },
        { EPI_FMAT_INIT_LS, EPI_FMAT_SOLVER_HEIV, EPI_FMAT_CENTER_GIVEN, 600, 1, 100 },
        { EPI_FMAT_INIT_ML_OPTIMAL, EPI_FMAT_SOLVER_PGN, EPI_FMAT_CENTER_CENTROID, 0, 0, 5 },
    };
    static const double sigmas[2] = { 0.5, 2.0 };
    static epi_synth_scene s;
    static double x1[2 * NMAX], x2[2 * NMAX];
    hash h;
    int sc, m, k, si, run = 0;
    h_init(&h);
    for (sc = 0; sc < N_FMAT_SCENES; sc++) {
        make_scene(&s, sc);
        for (si = 0; si < 2; si++) {
            epi_synth_rng r;
            epi_synth_seed(&r, 100 + 10 * (uint64_t)sc + (uint64_t)si);
            epi_synth_noisy(&s, &r, sigmas[si], x1, x2);
            for (m = EPI_FMAT_METHOD_LS; m <= EPI_FMAT_METHOD_GOLD_STANDARD; m++)
                for (k = 0; k < (int)(sizeof settings / sizeof settings[0]); k++) {
                    double F[9] = { 0 };
                    epi_fmat *e = epi_fmat_create();
                    epi_status st;
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_METHOD, m));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_INIT, settings[k][0]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ML_SOLVER, settings[k][1]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_CENTERING, settings[k][2]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_CENTER_X, 280));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_CENTER_Y, 320));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_F0, settings[k][3]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_HOMOGRAPHY_CHECK, settings[k][4]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_MAX_ITER, settings[k][5]));
                    st = epi_fmat_estimate(e, x1, x2, s.n, F);
                    hash_fmat_result(&h, e, st, F, s.n);
                    h_report("fmat", &h, run++, st);
                    epi_fmat_free(e);
                }
        }
    }
    return h.h;
}

/* ------------------------------------------------------------- robust */

/* n_out mismatches (uniform points of the 600 x 600 images) mixed into the
 * scene's noisy correspondences at random positions */
static size_t with_mismatches(const epi_synth_scene *s, size_t n_out, uint64_t seed, double *o1, double *o2)
{
    static double nx1[2 * NMAX], nx2[2 * NMAX];
    static unsigned char truth[NMAX];
    epi_synth_rng r;
    size_t i, j = 0, k = 0, n = s->n + n_out;
    epi_synth_seed(&r, seed);
    epi_synth_noisy(s, &r, 0.7, nx1, nx2);
    memset(truth, 1, n);
    while (k < n_out) {
        size_t p = (size_t)(epi_synth_uniform(&r) * (double)n);
        if (truth[p]) {
            truth[p] = 0;
            k++;
        }
    }
    for (i = 0; i < n; i++) {
        int c;
        if (truth[i]) {
            for (c = 0; c < 2; c++) {
                o1[2 * i + c] = nx1[2 * j + c];
                o2[2 * i + c] = nx2[2 * j + c];
            }
            j++;
        } else {
            for (c = 0; c < 2; c++) {
                o1[2 * i + c] = 600.0 * epi_synth_uniform(&r);
                o2[2 * i + c] = 600.0 * epi_synth_uniform(&r);
            }
        }
    }
    return n;
}

static uint64_t section_robust(void)
{
    static const int kinds[4] = { EPI_FMAT_ROBUST_RANSAC, EPI_FMAT_ROBUST_MSAC, EPI_FMAT_ROBUST_LMEDS,
                                  EPI_FMAT_ROBUST_LO_RANSAC };
    static const int scenes[3] = { SC_PLANES, SC_RANDOM, SC_SPHERE };
    static const size_t outliers[3] = { 40, 30, 15 };
    static epi_synth_scene s;
    static double x1[2 * NMAX], x2[2 * NMAX];
    hash h;
    int sc, k, deg, var, run = 0;
    h_init(&h);
    for (sc = 0; sc < 3; sc++) {
        make_scene(&s, scenes[sc]);
        for (var = 0; var < 2; var++) {
            size_t n = with_mismatches(&s, outliers[sc], 500 + 7 * (uint64_t)sc + (uint64_t)var, x1, x2);
            for (k = 0; k < 4; k++)
                for (deg = 0; deg < 2; deg++) {
                    double F[9] = { 0 };
                    epi_fmat *e = epi_fmat_create();
                    epi_status st;
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST, kinds[k]));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST_DEGENERACY_CHECK, deg));
                    h_int(&h, epi_fmat_set_param(e, EPI_FMAT_SEED, 17 + 3 * var));
                    if (var == 1) {
                        /* a fixed number of trials, another threshold and method */
                        h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST_ADAPTIVE, 0));
                        h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, 150));
                        h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST_THRESHOLD, 2.0));
                        h_int(&h, epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_LM7));
                    } else {
                        h_int(&h, epi_fmat_set_param(e, EPI_FMAT_ROBUST_CONFIDENCE, 0.995));
                    }
                    st = epi_fmat_estimate(e, x1, x2, n, F);
                    hash_fmat_result(&h, e, st, F, n);
                    h_report("robust", &h, run++, st);
                    epi_fmat_free(e);
                }
        }
    }
    return h.h;
}

/* -------------------------------------------------------------- recon */

static void hash_recon_result(hash *h, epi_recon *r, epi_status st, size_t n)
{
    static double X[3 * NMAX], c1[2 * NMAX], c2[2 * NMAX], err[NMAX];
    static unsigned char front[NMAX];
    double v, F[9], R[9], t[3], pp1[2], pp2[2];
    int k;
    h_int(h, st);
    for (k = EPI_RECON_INFO_F1; k <= EPI_RECON_INFO_FMAT_RESIDUAL; k++) {
        epi_status s = epi_recon_get_info(r, (epi_recon_info)k, &v);
        h_int(h, s);
        if (s >= 0)
            h_doubles(h, &v, 1);
    }
    st = epi_recon_fundamental(r, F);
    h_int(h, st);
    if (st >= 0)
        h_doubles(h, F, 9);
    st = epi_recon_pose(r, R, t);
    h_int(h, st);
    if (st >= 0) {
        h_doubles(h, R, 9);
        h_doubles(h, t, 3);
    }
    st = epi_recon_points(r, X, n);
    h_int(h, st);
    if (st >= 0)
        h_doubles(h, X, 3 * n);
    st = epi_recon_corrected_points(r, c1, c2, n);
    h_int(h, st);
    if (st >= 0) {
        h_doubles(h, c1, 2 * n);
        h_doubles(h, c2, 2 * n);
    }
    st = epi_recon_errors(r, err, n);
    h_int(h, st);
    if (st >= 0)
        h_doubles(h, err, n);
    st = epi_recon_in_front(r, front, n);
    h_int(h, st);
    if (st >= 0)
        h_bytes(h, front, n);
    st = epi_recon_get_principal_points(r, pp1, pp2);
    h_int(h, st);
    if (st >= 0) {
        h_doubles(h, pp1, 2);
        h_doubles(h, pp2, 2);
    }
}

static epi_recon *recon_handle(hash *h, const rscene *rs, int method)
{
    epi_recon *r = epi_recon_create();
    h_int(h, epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, method));
    h_int(h, epi_recon_set_principal_points(r, rs->pp1, rs->pp2));
    if (method == EPI_FOCAL_KNOWN) {
        h_int(h, epi_recon_set_param(r, EPI_RECON_F1, rs->f1 * 1.01));
        h_int(h, epi_recon_set_param(r, EPI_RECON_F2, rs->f2 * 0.99));
    }
    return r;
}

static uint64_t section_recon(void)
{
    static const double Rc[9] = { 0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6 }, tc[3] = { 1, -2, 0.5 };
    static rscene rs;
    static double n1[2 * NMAX], n2[2 * NMAX];
    hash h;
    int m, v, run = 0;
    h_init(&h);
    /* general scenes: every focal method x (scale mode, world frame, refinement) */
    for (v = 0; v < 4; v++) {
        double C[3] = { 3, -1, 1 }, P[3] = { 0.5, 1.5, 10 };
        if (v & 1) {
            C[0] = -2.5; C[1] = 0.8; C[2] = 1.5; P[0] = -0.5; P[1] = -1; P[2] = 9;
        }
        make_rscene(&rs, C, P, 0.1 * (v + 1), 1.0, 0);
        add_noise(rs.n, rs.x1, rs.x2, 0.5 + 0.25 * v, 900 + (uint64_t)v, n1, n2);
        for (m = EPI_FOCAL_AUTO; m <= EPI_FOCAL_KNOWN; m++) {
            epi_recon *r = recon_handle(&h, &rs, m);
            epi_status st;
            h_int(&h, epi_recon_set_param(r, EPI_RECON_SCALE, v % 3));
            h_int(&h, epi_recon_set_param(r, EPI_RECON_BASELINE, 2.5));
            h_int(&h, epi_recon_set_param(r, EPI_RECON_POINT_I, 3));
            h_int(&h, epi_recon_set_param(r, EPI_RECON_POINT_J, 11));
            h_int(&h, epi_recon_set_param(r, EPI_RECON_DISTANCE, 0.75));
            h_int(&h, epi_recon_set_param(r, EPI_RECON_REFINE_POSE, v < 2));
            if (v >= 2)
                h_int(&h, epi_recon_set_world_frame(r, Rc, tc));
            if (v == 3)
                h_int(&h, epi_recon_set_param(r, EPI_RECON_FMAT_METHOD, EPI_FMAT_METHOD_EFNS));
            st = epi_recon_run(r, n1, n2, rs.n);
            hash_recon_result(&h, r, st, rs.n);
            h_report("recon", &h, run++, st);
            epi_recon_free(r);
        }
    }
    /* degenerate scenes, noise-free and noisy: the failure statuses */
    for (v = 0; v < 6; v++) {
        double C[3] = { 0, 0, 0 }, P[3] = { 0, 0, 10 }, far = 1.0;
        int planar = 0, noisy;
        const double *Pp = P;
        switch (v) {
        case 0: C[0] = 2.5; C[1] = 0.4; C[2] = 3; break;                      /* fixating */
        case 1: C[0] = 10 * sin(0.3); C[2] = 10 - 10 * cos(0.3); break;       /* symmetric */
        case 2: C[0] = 1; C[1] = 0.2; C[2] = -0.1; Pp = NULL; break;          /* pure translation */
        case 3: C[0] = 2; C[1] = 0.3; C[2] = 0.5; P[0] = 0.3; P[1] = 1; planar = 1; break; /* planar */
        case 4: C[0] = 3; C[1] = -1; C[2] = 1; P[0] = 0.5; P[1] = 1.5; far = 1e4; break; /* far away */
        default: C[2] = 1.5; P[0] = 1; P[1] = 0.5; break;                     /* advancing: on camera 1's axis */
        }
        make_rscene(&rs, C, Pp, 0.1, far, planar);
        for (noisy = 0; noisy < 2; noisy++) {
            if (noisy)
                add_noise(rs.n, rs.x1, rs.x2, 0.5, 950 + (uint64_t)v, n1, n2);
            else {
                memcpy(n1, rs.x1, 2 * rs.n * sizeof(double));
                memcpy(n2, rs.x2, 2 * rs.n * sizeof(double));
            }
            for (m = EPI_FOCAL_AUTO; m <= EPI_FOCAL_KNOWN; m++) {
                epi_recon *r = recon_handle(&h, &rs, m);
                epi_status st = epi_recon_run(r, n1, n2, rs.n);
                hash_recon_result(&h, r, st, rs.n);
                h_report("recon", &h, run++, st);
                epi_recon_free(r);
            }
        }
    }
    return h.h;
}

/* ---------------------------------------------------------- utilities */

static uint64_t section_utilities(void)
{
    static epi_synth_scene s;
    static double x1[2 * NMAX], x2[2 * NMAX], c1[2 * NMAX], c2[2 * NMAX], err[NMAX], X[3 * NMAX];
    static unsigned char front[NMAX];
    hash h;
    int sc;
    h_init(&h);
    for (sc = 0; sc < N_FMAT_SCENES; sc++) {
        double F[9], F7[27], cov[81], f[2], sd[2], fe, sde, R[9], t[3], E, Fp[9];
        int count = -1;
        epi_status st;
        epi_synth_rng r;
        epi_fmat *e = epi_fmat_create();
        make_scene(&s, sc);
        epi_synth_seed(&r, 700 + (uint64_t)sc);
        epi_synth_noisy(&s, &r, 1.0, x1, x2);
        st = epi_fmat_estimate(e, x1, x2, s.n, F);
        h_int(&h, st);
        epi_fmat_free(e);

        st = epi_kcr_bound(x1, x2, s.n, F, 1.0, cov);
        h_int(&h, st);
        if (st >= 0)
            h_doubles(&h, cov, 81);
        st = epi_sampson_errors(F, x1, x2, s.n, err);
        h_int(&h, st);
        if (st >= 0)
            h_doubles(&h, err, s.n);
        st = epi_seven_point(x1 + 2 * 3 * sc, x2 + 2 * 3 * sc, F7, &count);
        h_int(&h, st);
        h_int(&h, count);
        if (st >= 0)
            h_doubles(&h, F7, 9 * (size_t)count);

        st = epi_focal_free(F, s.pp1, s.pp2, cov, f, sd);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, f, 2);
            h_doubles(&h, sd, 2);
        }
        st = epi_focal_free(F, s.pp1, s.pp2, NULL, f, NULL);
        h_int(&h, st);
        if (st >= 0)
            h_doubles(&h, f, 2);
        st = epi_focal_equalised(F, s.pp1, s.pp2, cov, &fe, &sde);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, &fe, 1);
            h_doubles(&h, &sde, 1);
        }
        st = epi_focal_fixed(F, s.pp1, s.pp2, cov, &fe, &sde);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, &fe, 1);
            h_doubles(&h, &sde, 1);
        }
        st = epi_focal_fixed(F, s.pp1, s.pp2, NULL, &fe, NULL);
        h_int(&h, st);
        if (st >= 0)
            h_doubles(&h, &fe, 1);

        f[0] = s.f1;
        f[1] = s.f2;
        st = epi_motion_from_fmat(F, f, s.pp1, s.pp2, x1, x2, s.n, R, t);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, R, 9);
            h_doubles(&h, t, 3);
        } else {
            memcpy(R, s.R, sizeof R);
            memcpy(t, s.t, sizeof t);
        }
        st = epi_triangulate_optimal(F, x1, x2, s.n, c1, c2, err, &E);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, c1, 2 * s.n);
            h_doubles(&h, c2, 2 * s.n);
            h_doubles(&h, err, s.n);
            h_doubles(&h, &E, 1);
        }
        st = epi_triangulate_points(R, t, f, s.pp1, s.pp2, x1, x2, s.n, X, front);
        h_int(&h, st);
        if (st >= 0) {
            h_doubles(&h, X, 3 * s.n);
            h_bytes(&h, front, s.n);
        }
        st = epi_fundamental_from_pose(s.R, s.t, f, s.pp1, s.pp2, Fp);
        h_int(&h, st);
        if (st >= 0)
            h_doubles(&h, Fp, 9);
        h_report("utilities", &h, sc, st);
    }
    return h.h;
}

int main(int argc, char **argv)
{
    static const char *names[4] = { "fmat", "robust", "recon", "utilities" };
    uint64_t v[4];
    hash total;
    int i;
    verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
    v[0] = section_fmat();
    v[1] = section_robust();
    v[2] = section_recon();
    v[3] = section_utilities();
    h_init(&total);
    for (i = 0; i < 4; i++) {
        printf("bitid %s %016llx\n", names[i], (unsigned long long)v[i]);
        h_bytes(&total, &v[i], sizeof v[i]);
    }
    printf("bitid total %016llx\n", (unsigned long long)total.h);
    return 0;
}
