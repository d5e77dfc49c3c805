/* SPDX-License-Identifier: BSD-3-Clause */
/* Focal lengths by maximum likelihood and AUTO's model selection
 * (src/recon/focal_ml.c, focal_select.c): AUTO picks the true model, the
 * joint refinement lowers the reprojection error, its sd matches the Monte
 * Carlo spread, an undecided choice warns and widens the sd, priors and a
 * known focal length act as documented. Scene: tests/support/synth.c's
 * random box, camera 2 beside camera 1 and turned towards the scene. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "epipolar.h"
#include "synth.h"

static epi_synth_scene sc;
static double y1[2 * 512], y2[2 * 512];

/* the random box with focal lengths f1, f2 (synth.c's pose) */
static void scene(double f1, double f2)
{
    double t[3];
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, f1);
    memcpy(t, sc.t, sizeof t);
    sc.f2 = f2;
    epi_synth_project(&sc, epi_synth_rot2, t);
}

static double info(const epi_recon *r, epi_recon_info k)
{
    double v = NAN;
    ck_assert_int_eq(epi_recon_get_info(r, k, &v), EPI_OK);
    return v;
}

static epi_recon *recon(int method, int ml)
{
    epi_recon *r = epi_recon_create();
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_principal_points(r, sc.pp1, sc.pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, method), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_ML, ml), EPI_OK);
    return r;
}

static void noisy(epi_synth_rng *g, double sigma)
{
    epi_synth_noisy(&sc, g, sigma, y1, y2);
}

static int has_warning(const epi_recon *r, int w)
{
    return ((int)info(r, EPI_RECON_INFO_WARNINGS) >> (w - 1)) & 1;
}

START_TEST(auto_picks_the_true_model)
{
    /* _i = 0: f1 = f2; 1: f2 = 1.25 f1. Geometric MDL: the equal model is
     * rejected by chance with probability ~1e-3, the 25% difference is far
     * beyond the noise at sigma = 0.5 px */
    const int equal = _i == 0;
    epi_synth_rng g;
    epi_recon *r;
    int k, right = 0, ran = 0;
    scene(800, equal ? 800 : 1000);
    r = recon(EPI_FOCAL_AUTO, 1);
    epi_synth_seed(&g, 7 + (uint64_t)_i);
    for (k = 0; k < 40; k++) {
        double used, cf, ce, lr;
        noisy(&g, 0.5);
        if (epi_recon_run(r, y1, y2, sc.n) < 0)
            continue;
        ran++;
        used = info(r, EPI_RECON_INFO_FOCAL_METHOD_USED);
        cf = info(r, EPI_RECON_INFO_FOCAL_CRITERION_FREE);
        ce = info(r, EPI_RECON_INFO_FOCAL_CRITERION_EQUAL);
        lr = info(r, EPI_RECON_INFO_FOCAL_LR);
        /* the evidence is in the result and decides the choice */
        ck_assert(cf > 0 && ce > 0);
        ck_assert_int_eq(used == EPI_FOCAL_FREE, cf < ce);
        ck_assert_double_ge(lr, -1e-6); /* the equal model cannot fit better than the free one */
        right += equal ? used != EPI_FOCAL_FREE : used == EPI_FOCAL_FREE;
    }
    ck_assert_int_ge(ran, 38);
    ck_assert_msg(right >= ran - 1, "AUTO picked the true model in %d of %d trials", right, ran);
    epi_recon_free(r);
}
END_TEST

START_TEST(joint_ml_lowers_the_reprojection_error)
{
    epi_synth_rng g;
    epi_recon *a, *b;
    int k;
    scene(800, 800);
    a = recon(EPI_FOCAL_EQUALISED, 0);
    b = recon(EPI_FOCAL_EQUALISED, 1);
    epi_synth_seed(&g, 3);
    for (k = 0; k < 5; k++) {
        double Ea, Eb;
        noisy(&g, 1.0);
        ck_assert_int_ge(epi_recon_run(a, y1, y2, sc.n), 0);
        ck_assert_int_ge(epi_recon_run(b, y1, y2, sc.n), 0);
        Ea = info(a, EPI_RECON_INFO_REPROJECTION_ERROR);
        Eb = info(b, EPI_RECON_INFO_REPROJECTION_ERROR);
        ck_assert_double_le(Eb, Ea * (1 + 1e-9));
        ck_assert(info(a, EPI_RECON_INFO_FOCAL_ML) == 0 && info(b, EPI_RECON_INFO_FOCAL_ML) == 1);
        ck_assert(info(b, EPI_RECON_INFO_F1) == info(b, EPI_RECON_INFO_F2));
        /* f1 = f2: the covariance of f1, f2 is the variance */
        ck_assert_double_eq_tol(info(b, EPI_RECON_INFO_FOCAL_COV12),
                                info(b, EPI_RECON_INFO_F1_SD) * info(b, EPI_RECON_INFO_F1_SD),
                                1e-9 * info(b, EPI_RECON_INFO_FOCAL_COV12));
    }
    epi_recon_free(a);
    epi_recon_free(b);
}
END_TEST

START_TEST(joint_ml_sd_matches_monte_carlo)
{
    epi_synth_rng g;
    epi_recon *r;
    double se = 0, sv = 0;
    int k, ok = 0;
    scene(800, 800);
    r = recon(EPI_FOCAL_EQUALISED, 1);
    epi_synth_seed(&g, 11);
    for (k = 0; k < 150; k++) {
        double e, s;
        noisy(&g, 0.2); /* sd ~4% of f: the first-order regime */
        if (epi_recon_run(r, y1, y2, sc.n) < 0)
            continue;
        ok++;
        e = info(r, EPI_RECON_INFO_F1) - 800;
        s = info(r, EPI_RECON_INFO_F1_SD);
        se += e * e;
        sv += s * s;
    }
    ck_assert_int_ge(ok, 145);
    printf("joint ML: RMS focal error %.3f px, RMS reported sd %.3f px (ratio %.3f)\n", sqrt(se / ok), sqrt(sv / ok),
           sqrt(sv / se));
    /* 150 trials: the Monte Carlo RMS itself is uncertain by ~6% */
    ck_assert_double_le(fabs(sqrt(sv / se) - 1), 0.2);
    epi_recon_free(r);
}
END_TEST

/* the free method's estimate and sd on the same data (AUTO's free
 * hypothesis is that closed form) */
static void free_estimate(const double *a, const double *b, double f[2], double sd[2])
{
    epi_recon *r = recon(EPI_FOCAL_FREE, 1);
    ck_assert_int_ge(epi_recon_run(r, a, b, sc.n), 0);
    f[0] = info(r, EPI_RECON_INFO_F1);
    f[1] = info(r, EPI_RECON_INFO_F2);
    sd[0] = info(r, EPI_RECON_INFO_F1_SD);
    sd[1] = info(r, EPI_RECON_INFO_F2_SD);
    epi_recon_free(r);
}

/* AUTO's sd on the last run against the rule of focal_select.c: widened
 * by d^2 - v, d = f_free - f, v = sd_free^2 - sd_noise^2, when positive;
 * returns how many of the two were widened */
static int check_widening(const epi_recon *r, const double *a, const double *b)
{
    static const epi_recon_info fk[2] = { EPI_RECON_INFO_F1, EPI_RECON_INFO_F2 };
    static const epi_recon_info sk[2] = { EPI_RECON_INFO_F1_SD, EPI_RECON_INFO_F2_SD };
    static const epi_recon_info nk[2] = { EPI_RECON_INFO_FOCAL_F1_SD_NOISE, EPI_RECON_INFO_FOCAL_F2_SD_NOISE };
    static const epi_recon_info ffk[2] = { EPI_RECON_INFO_FOCAL_F1_FREE, EPI_RECON_INFO_FOCAL_F2_FREE };
    double ff[2], sdf[2];
    int k, widened = 0;
    free_estimate(a, b, ff, sdf);
    for (k = 0; k < 2; k++) {
        double f = info(r, fk[k]), sd = info(r, sk[k]), sdn = info(r, nk[k]), d = ff[k] - f;
        double excess = d * d - fmax(sdf[k] * sdf[k] - sdn * sdn, 0.0);
        ck_assert(ff[k] == info(r, ffk[k]));
        if (excess > 1e-12 * f * f) {
            widened++;
            ck_assert_double_eq_tol(sd * sd, sdn * sdn + excess, 1e-9 * sd * sd);
        } else {
            ck_assert(sd == sdn);
        }
    }
    return widened;
}

START_TEST(undecided_choice_warns_and_widens)
{
    epi_synth_rng g;
    epi_recon *r;
    epi_status st;
    int trial, widened = 0, quiet = 0;
    scene(800, 800);
    r = recon(EPI_FOCAL_AUTO, 1);
    /* noise-free: the models agree, nothing to warn about */
    ck_assert_int_eq(epi_recon_run(r, sc.x1, sc.x2, sc.n), EPI_OK);
    ck_assert(!has_warning(r, EPI_W_FOCAL_AMBIGUOUS));
    /* a zero tolerance makes every choice undecided; the noise then
     * explains some disagreements (no widening, no warning) and not others */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_AMBIGUITY_Z, 0), EPI_OK);
    epi_synth_seed(&g, 5);
    for (trial = 0; trial < 40 && (widened == 0 || quiet == 0); trial++) {
        int w;
        noisy(&g, 0.2);
        st = epi_recon_run(r, y1, y2, sc.n);
        ck_assert_int_ge(st, 0);
        ck_assert(info(r, EPI_RECON_INFO_FOCAL_METHOD_USED) != EPI_FOCAL_FREE);
        ck_assert(info(r, EPI_RECON_INFO_F1) == info(r, EPI_RECON_INFO_FOCAL_F_EQUAL));
        w = check_widening(r, y1, y2);
        ck_assert_int_eq(has_warning(r, EPI_W_FOCAL_AMBIGUOUS), w > 0);
        if (w > 0)
            ck_assert_msg(st == EPI_W_FOCAL_AMBIGUOUS, "status %d: %s", st, epi_recon_last_message(r));
        widened += w > 0;
        quiet += w == 0;
    }
    ck_assert_int_gt(widened, 0);
    ck_assert_int_gt(quiet, 0);
    /* f2 = 1.0075 f1: LR about 9, between AIC's 2 and MDL's 14, so f1 = f2
     * is kept while its f has moved by more than the noise explains: the
     * default tolerance warns and widens */
    scene(800, 806);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_AMBIGUITY_Z, 2), EPI_OK);
    noisy(&g, 0.2);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st == EPI_W_FOCAL_AMBIGUOUS, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert(info(r, EPI_RECON_INFO_FOCAL_METHOD_USED) != EPI_FOCAL_FREE);
    ck_assert_int_gt(check_widening(r, y1, y2), 0);
    ck_assert_double_gt(info(r, EPI_RECON_INFO_F1_SD), 1.2 * info(r, EPI_RECON_INFO_FOCAL_F1_SD_NOISE));
    epi_recon_free(r);
}
END_TEST

START_TEST(priors_and_a_known_focal_length)
{
    epi_synth_rng g;
    epi_recon *r;
    double f_free, sd;
    epi_synth_seed(&g, 9);
    /* one known focal length: f1 = 800 exactly, f2 estimated (6 DOF) */
    scene(800, 1000);
    noisy(&g, 0.5);
    r = recon(EPI_FOCAL_FREE, 1);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F1, 800), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, sc.n), 0);
    ck_assert(info(r, EPI_RECON_INFO_F1) == 800);
    ck_assert(info(r, EPI_RECON_INFO_F1_SD) == 0);
    ck_assert(info(r, EPI_RECON_INFO_FOCAL_ML) == 1);
    sd = info(r, EPI_RECON_INFO_F2_SD);
    ck_assert(sd > 0 && sd < 50);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F2) - 1000), 4 * sd);
    epi_recon_free(r);

    /* f1 = f2 = 800: a tight wrong prior wins, a vague one changes nothing */
    scene(800, 800);
    noisy(&g, 0.2);
    r = recon(EPI_FOCAL_EQUALISED, 1);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, sc.n), 0);
    f_free = info(r, EPI_RECON_INFO_F1);
    sd = info(r, EPI_RECON_INFO_F1_SD);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F1, 700), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, 0.01), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, sc.n), 0);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) - 700), 0.1);
    ck_assert_double_le(info(r, EPI_RECON_INFO_F1_SD), 0.011); /* the posterior sd <= the prior's */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, 1e6), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, sc.n), 0);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) - f_free), 0.01 * sd);
    /* a prior as wide as the data's sd: the posterior is between, its sd smaller */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F1, f_free + 2 * sd), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, sd), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, sc.n), 0);
    ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) - (f_free + sd)), 0.2 * sd);
    ck_assert_double_le(info(r, EPI_RECON_INFO_F1_SD), 0.8 * sd);
    epi_recon_free(r);
}
END_TEST

/* the random box, f = 800, camera 2 at distance dist from the point
 * (0, 0, 10) that camera 1's optical axis meets, in the direction
 * (sin 0.35, 0, -cos 0.35), turned by 0.35 rad about y (so aimed at that
 * point) and tilted by tilt rad about x */
static void facing_scene(double dist, double tilt)
{
    const double th = 0.35, rot[3] = { tilt, th, 0 };
    double C[3] = { dist * sin(th), 0, 10 - dist * cos(th) }, R[9], t[3];
    int a;
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, 800);
    epi_synth_project(&sc, rot, C); /* for R only */
    memcpy(R, sc.R, sizeof R);
    for (a = 0; a < 3; a++)
        t[a] = -(R[3 * a] * C[0] + R[3 * a + 1] * C[1] + R[3 * a + 2] * C[2]);
    epi_synth_project(&sc, rot, t);
}

START_TEST(prior_starts_where_the_closed_form_fails)
{
    /* fixating, not isosceles: camera 2 at distance 6 from the point that
     * camera 1's axis meets, aimed at it. The free and equalised closed
     * forms fail (EPI_E_FIXATING); with priors the joint MAP estimate
     * starts at their means */
    double f, sd;
    epi_synth_rng g;
    epi_recon *r;
    epi_status st;
    facing_scene(6, 0);
    epi_synth_seed(&g, 21);
    noisy(&g, 0.3);
    r = recon(EPI_FOCAL_EQUALISED, 1);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st == EPI_E_FIXATING, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F1, 900), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, 160), EPI_OK);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st >= 0, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert(info(r, EPI_RECON_INFO_FOCAL_ML) == 1);
    f = info(r, EPI_RECON_INFO_F1);
    sd = info(r, EPI_RECON_INFO_F1_SD);
    printf("fixating with a prior 900 +- 160: f = %.1f +- %.1f (truth 800)\n", f, sd);
    ck_assert(sd > 0 && sd <= 160);
    ck_assert_double_le(fabs(f - 800), 3 * sd);
    epi_recon_free(r);
}
END_TEST

START_TEST(imposed_f1_f2_kept_and_tested)
{
    /* EQUALISED imposes f1 = f2: the estimate stays the f1 = f2 one, and
     * AUTO's criterion says whether the data reject it */
    epi_synth_rng g;
    epi_recon *r;
    epi_status st;
    int seed, rejected = 0, ambiguous = 0;
    const int wr = 1 << (EPI_W_FOCAL_MODEL_REJECTED - 1);
    scene(800, 864); /* f2 = 1.08 f1: the free model wins by far */
    r = recon(EPI_FOCAL_EQUALISED, 1);
    epi_synth_seed(&g, 5);
    noisy(&g, 0.2);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st == EPI_W_FOCAL_MODEL_REJECTED, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert_ptr_nonnull(strstr(epi_recon_last_message(r), "imposed"));
    ck_assert(has_warning(r, EPI_W_FOCAL_MODEL_REJECTED));
    ck_assert(!has_warning(r, EPI_W_FOCAL_AMBIGUOUS));
    ck_assert(info(r, EPI_RECON_INFO_FOCAL_METHOD_USED) == EPI_FOCAL_EQUALISED);
    ck_assert(info(r, EPI_RECON_INFO_F1) == info(r, EPI_RECON_INFO_F2));
    ck_assert(info(r, EPI_RECON_INFO_F1) == info(r, EPI_RECON_INFO_FOCAL_F_EQUAL));
    ck_assert_double_gt(info(r, EPI_RECON_INFO_FOCAL_CRITERION_EQUAL), info(r, EPI_RECON_INFO_FOCAL_CRITERION_FREE));
    ck_assert_double_gt(info(r, EPI_RECON_INFO_FOCAL_LR), 14);
    ck_assert_int_gt(check_widening(r, y1, y2), 0);
    /* f1 = f2 true: the imposed model stands (LR > 2 alone is no ambiguity
     * for it, unlike for AUTO) */
    scene(800, 800);
    for (seed = 0; seed < 20; seed++) {
        epi_synth_seed(&g, 100 + (unsigned)seed);
        noisy(&g, 0.2);
        st = epi_recon_run(r, y1, y2, sc.n);
        ck_assert_msg(st >= 0, "status %d: %s", st, epi_recon_last_message(r));
        rejected += ((int)info(r, EPI_RECON_INFO_WARNINGS) & wr) != 0;
        ambiguous += has_warning(r, EPI_W_FOCAL_AMBIGUOUS);
        ck_assert_double_le(fabs(info(r, EPI_RECON_INFO_F1) - 800), 4 * info(r, EPI_RECON_INFO_F1_SD));
    }
    printf("f1 = f2 imposed on 20 f1 = f2 scenes: %d rejected, %d ambiguous\n", rejected, ambiguous);
    ck_assert_int_eq(rejected, 0);
    ck_assert_int_le(ambiguous, 2);
    epi_recon_free(r);
}
END_TEST

START_TEST(auto_warns_when_the_free_focal_lengths_are_unmeasured)
{
    epi_synth_rng g;
    epi_recon *r;
    epi_status st;
    double f, sd;
    /* near-fixating: camera 2 at distance 16, aimed 0.01 rad above the
     * point where the axes would meet (bench/focal's scene "fixating") */
    epi_synth_seed(&g, 31);
    facing_scene(16, 0.01);
    noisy(&g, 0.3);
    double f_free, sd_free;
    /* nothing in these data measures f1 and f2 apart */
    r = recon(EPI_FOCAL_FREE, 1);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_int_ge(st, 0);
    f_free = info(r, EPI_RECON_INFO_F1);
    sd_free = info(r, EPI_RECON_INFO_F1_SD);
    ck_assert_double_gt(sd_free, 0.1 * f_free);
    epi_recon_free(r);
    /* AUTO keeps f1 = f2: the answer rests on the assumption, and says so;
     * its sd is the one that holds if f1 = f2 */
    r = recon(EPI_FOCAL_AUTO, 1);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st == EPI_W_FOCAL_AMBIGUOUS, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert_ptr_nonnull(strstr(epi_recon_last_message(r), "rests on the assumption"));
    ck_assert(info(r, EPI_RECON_INFO_FOCAL_METHOD_USED) != EPI_FOCAL_FREE);
    ck_assert(info(r, EPI_RECON_INFO_F1_SD) == info(r, EPI_RECON_INFO_FOCAL_F1_SD_NOISE));
    f = info(r, EPI_RECON_INFO_F1);
    sd = info(r, EPI_RECON_INFO_F1_SD);
    epi_recon_free(r);
    /* the user who knows f1 = f2 gets the same f and sd, without a warning */
    r = recon(EPI_FOCAL_EQUALISED, 1);
    st = epi_recon_run(r, y1, y2, sc.n);
    ck_assert_msg(st == EPI_OK, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert(info(r, EPI_RECON_INFO_F1) == f && info(r, EPI_RECON_INFO_F1_SD) == sd);
    printf("near-fixating, f1 = f2 imposed: f = %.1f +- %.1f (truth 800)\n", f, sd);
    ck_assert_double_le(fabs(f - 800), 3 * sd);
    ck_assert_double_le(sd, 0.02 * f);
    epi_recon_free(r);
}
END_TEST

START_TEST(new_keys_and_bounds)
{
    epi_recon *r = epi_recon_create();
    double v;
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, -1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_CRITERION, 2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_CRITERION, EPI_GEOMETRIC_AIC), EPI_OK);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_LR, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_get_info(r, (epi_recon_info)439, &v), EPI_E_INVALID_ARG);
    ck_assert_str_eq(epi_status_name(EPI_W_FOCAL_AMBIGUOUS), "EPI_W_FOCAL_AMBIGUOUS");
    ck_assert_str_eq(epi_status_name(EPI_W_FOCAL_MODEL_REJECTED), "EPI_W_FOCAL_MODEL_REJECTED");
    epi_recon_free(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("focal_ml");
    TCase *tc = tcase_create("core");
    SRunner *sr;
    int nf;
    tcase_set_timeout(tc, 300);
    tcase_add_loop_test(tc, auto_picks_the_true_model, 0, 2);
    tcase_add_test(tc, joint_ml_lowers_the_reprojection_error);
    tcase_add_test(tc, joint_ml_sd_matches_monte_carlo);
    tcase_add_test(tc, undecided_choice_warns_and_widens);
    tcase_add_test(tc, priors_and_a_known_focal_length);
    tcase_add_test(tc, prior_starts_where_the_closed_form_fails);
    tcase_add_test(tc, imposed_f1_f2_kept_and_tested);
    tcase_add_test(tc, auto_warns_when_the_free_focal_lengths_are_unmeasured);
    tcase_add_test(tc, new_keys_and_bounds);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? 0 : 1;
}
