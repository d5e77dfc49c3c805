/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/focal: focal lengths from two uncalibrated views
 * (docs/reconstruction.md, "What the focal length can be measured from").
 *
 * Methods (epi_recon, principal points known): the closed forms of 001
 * section 4.4 (free, equalised, fixed; focal_ml = 0), the joint maximum
 * likelihood of the f1 = f2 model (equalised start, focal_ml = 1) and AUTO
 * (the geometric-MDL choice between free and f1 = f2, focal_ml = 1).
 *
 * synth: three scene families; noise N(0, sigma^2) on every coordinate.
 * "papers": the two planar grids (Fig. 3) or the sphere (Fig. 9) of
 * tests/support/synth.c, at random, camera 2 at its pose (the geometry is
 * fixed, only the noise varies). The other two: 1280 x 960 px, N points in
 * a box filling the view of camera 1 at distance 10, camera 2 at 20-35
 * degrees around the box, random roll. "generic":
 * camera 2 at distance 10 from the box centre, its optical axis aimed
 * 1-2 units off it (not fixating); "fixating": camera 2 at distance 16,
 * aimed within 0.2 units of the box centre, so that the optical axes
 * nearly meet (the free model's degeneracy, not the equal-focal one's,
 * which needs equal distances). For each (f, sigma, f2/f1): per method
 * the RMS relative focal error, the first-order bound (the reported noise
 * sd, FOCAL_F*_SD_NOISE, rescaled to the true sigma, RMS), the reported
 * sd's and the noise sd's RMS over the Monte Carlo RMS, the same over the
 * answers without a focal warning, the median error, the share of
 * answers with a warning and of those without one but more than 3 sd
 * off, and for AUTO how often it picks the true model (f1 = f2 or free)
 * among the trials where it succeeded; for f1 = f2 scenes the median
 * errors of the closed forms over the joint ML's.
 *
 * vgg: every pair of Merton I and Model House with >= 20 common tracks,
 * each image first mapped to the ideal square-pixel camera of its ground
 * truth (x <- K_ideal K^-1 x, f = sqrt(fx fy)); per pair and method the
 * focal errors, whether the truth is within 3 reported sd, and whether a
 * warning (EPI_W_FOCAL_UNCERTAIN, _AMBIGUOUS or _MODEL_REJECTED, or an
 * answer through a homography) says the focal length is unreliable;
 * medians per method. --save DIR writes each pair
 * (points, principal points, truth, our Gold Standard F) for
 * bench/focal/run_poselib.py.
 *
 * Usage: focal [synth] [vgg] [--trials T] [--n N] [--save DIR] [--scene generic|fixating|papers]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "synth.h"
#include "vgg.h"
#include "vgg_truth.h"

#define MAXN 512
#define NMETH 5 /* synthetic scenes: the methods without a prior */
#define NMETH_VGG 6

typedef struct method {
    const char *name;
    int focal_method, ml;
    int prior; /* 1: AUTO with a Gaussian prior per camera, mean 1.1 f_true, sd 0.2 f_true (an EXIF-like guess) */
} method;

enum { M_FREE, M_EQUALISED, M_FIXED, M_JOINT_ML }; /* indices into methods[] */
static const method methods[NMETH_VGG] = {
    { "free", EPI_FOCAL_FREE, 0, 0 },     { "equalised", EPI_FOCAL_EQUALISED, 0, 0 },
    { "fixed", EPI_FOCAL_FIXED, 0, 0 },   { "joint-ML", EPI_FOCAL_EQUALISED, 1, 0 },
    { "auto", EPI_FOCAL_AUTO, 1, 0 },     { "auto+prior", EPI_FOCAL_AUTO, 1, 1 },
};

typedef struct outcome {
    epi_status st;
    double f[2], sd[2], sdn[2], sigma, used, warnings, F[9], lr;
} outcome;

static void run_method(epi_recon *r, const method *m, const double *x1, const double *x2, size_t n,
                       const double ftrue[2], outcome *o)
{
    memset(o, 0, sizeof *o);
    epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, m->focal_method);
    epi_recon_set_param(r, EPI_RECON_FOCAL_ML, m->ml);
    epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F1, m->prior ? 1.1 * ftrue[0] : 0.0);
    epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD1, m->prior ? 0.2 * ftrue[0] : 0.0);
    epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_F2, m->prior ? 1.1 * ftrue[1] : 0.0);
    epi_recon_set_param(r, EPI_RECON_FOCAL_PRIOR_SD2, m->prior ? 0.2 * ftrue[1] : 0.0);
    o->st = epi_recon_run(r, x1, x2, n);
    if (o->st < 0)
        return;
    epi_recon_get_info(r, EPI_RECON_INFO_F1, &o->f[0]);
    epi_recon_get_info(r, EPI_RECON_INFO_F2, &o->f[1]);
    epi_recon_get_info(r, EPI_RECON_INFO_F1_SD, &o->sd[0]);
    epi_recon_get_info(r, EPI_RECON_INFO_F2_SD, &o->sd[1]);
    epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_F1_SD_NOISE, &o->sdn[0]);
    epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_F2_SD_NOISE, &o->sdn[1]);
    epi_recon_get_info(r, EPI_RECON_INFO_SIGMA, &o->sigma);
    epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_METHOD_USED, &o->used);
    epi_recon_get_info(r, EPI_RECON_INFO_WARNINGS, &o->warnings);
    epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_LR, &o->lr);
    epi_recon_fundamental(r, o->F);
}

/* answered through the homography (a planar scene or a pure rotation):
 * the focal length then rests on that model */
static int via_homography(const outcome *o)
{
    int w = (int)o->warnings;
    return (w & (1 << (EPI_W_PLANAR_SCENE - 1))) || (w & (1 << (EPI_W_PURE_ROTATION - 1)));
}

/* a warning that the focal length is unreliable or rests on a model */
static int warned(const outcome *o)
{
    int w = (int)o->warnings;
    return (w & (1 << (EPI_W_FOCAL_UNCERTAIN - 1))) || (w & (1 << (EPI_W_FOCAL_AMBIGUOUS - 1))) ||
           (w & (1 << (EPI_W_FOCAL_MODEL_REJECTED - 1))) || via_homography(o);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ------------------------------------------------------------- scenes */

#define IMG_W 1280.0
#define IMG_H 960.0
#define DIST 10.0

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalise3(double v[3])
{
    double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= s;
    v[1] /= s;
    v[2] /= s;
}

static int project(const double R[9], const double t[3], double f, const double pp[2], const double X[3], double x[2])
{
    double Y[3];
    int k;
    for (k = 0; k < 3; k++)
        Y[k] = R[3 * k] * X[0] + R[3 * k + 1] * X[1] + R[3 * k + 2] * X[2] + t[k];
    if (Y[2] <= 0.0)
        return 0;
    x[0] = pp[0] + f * Y[0] / Y[2];
    x[1] = pp[1] + f * Y[1] / Y[2];
    return x[0] >= 0.0 && x[0] < IMG_W && x[1] >= 0.0 && x[1] < IMG_H;
}

/* The scene families (header comment): camera 2's distance from the box
 * centre in units of DIST and the range of its aim's offset from that
 * centre (so from camera 1's optical axis), in units of DIST. */
enum { SCENE_GENERIC, SCENE_FIXATING, SCENE_PAPERS, NSCENES };
static const struct { const char *name; double radius, off_min, off_max; } scenes[NSCENES] = {
    { "generic", 1.0, 0.1, 0.2 },
    { "fixating", 1.6, 0.0, 0.02 },
    { "papers", 0.0, 0.0, 0.0 }, /* tests/support/synth.c's scenes, not these parameters */
};

/* the papers' scenes (tests/support/synth.c): the two planar grids of Fig. 3
 * or the sphere of Fig. 9, at random, 600 x 600 px, principal point
 * (300, 300), camera 2 at synth.c's pose with focal length f2; noise-free.
 * @return the number of points */
static size_t make_papers_scene(epi_synth_rng *g, double f1, double f2, double *x1, double *x2)
{
    static epi_synth_scene s; /* large: not on the stack */
    double t[3];
    epi_synth_make(&s, epi_synth_uniform(g) < 0.5 ? EPI_SYNTH_TWO_PLANES : EPI_SYNTH_SPHERE, f1);
    memcpy(t, s.t, sizeof t);
    s.f2 = f2;
    epi_synth_project(&s, epi_synth_rot2, t);
    memcpy(x1, s.x1, 2 * s.n * sizeof(double));
    memcpy(x2, s.x2, 2 * s.n * sizeof(double));
    return s.n;
}

/* one scene of a family; x1, x2 noise-free. @return the number of points */
static size_t make_scene(epi_synth_rng *g, int scene, double f1, double f2, size_t n, double *x1, double *x2)
{
    const double pp[2] = { IMG_W / 2, IMG_H / 2 }, I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, zero[3] = { 0, 0, 0 };
    const double deg = 3.14159265358979323846 / 180.0, rad = scenes[scene].radius * DIST;
    double th = (20.0 + 15.0 * epi_synth_uniform(g)) * deg * (epi_synth_uniform(g) < 0.5 ? -1 : 1);
    double off = (scenes[scene].off_min + (scenes[scene].off_max - scenes[scene].off_min) * epi_synth_uniform(g)) *
                 DIST * (epi_synth_uniform(g) < 0.5 ? -1 : 1);
    double roll = (epi_synth_uniform(g) - 0.5) * 0.6, C[3], z[3], xa[3], ya[3], up[3] = { 0, 1, 0 }, R[9], t[3];
    double hw = 0.8 * DIST * (IMG_W / 2) / f1, hh = 0.8 * DIST * (IMG_H / 2) / f1;
    size_t i = 0;
    int k, tries = 0;
    if (scene == SCENE_PAPERS)
        return make_papers_scene(g, f1, f2, x1, x2);
    C[0] = rad * sin(th);
    C[1] = 0.0;
    C[2] = DIST - rad * cos(th);
    z[0] = -C[0];
    z[1] = off - C[1];
    z[2] = DIST - C[2];
    normalise3(z);
    cross3(up, z, xa);
    normalise3(xa);
    cross3(z, xa, ya);
    for (k = 0; k < 3; k++) { /* rows: camera axes rolled by roll */
        R[k] = cos(roll) * xa[k] + sin(roll) * ya[k];
        R[3 + k] = -sin(roll) * xa[k] + cos(roll) * ya[k];
        R[6 + k] = z[k];
    }
    for (k = 0; k < 3; k++)
        t[k] = -(R[3 * k] * C[0] + R[3 * k + 1] * C[1] + R[3 * k + 2] * C[2]);
    while (i < n && tries++ < 100000) {
        double X[3];
        X[0] = (2 * epi_synth_uniform(g) - 1) * hw;
        X[1] = (2 * epi_synth_uniform(g) - 1) * hh;
        X[2] = DIST + (2 * epi_synth_uniform(g) - 1) * hw;
        if (project(I, zero, f1, pp, X, x1 + 2 * i) && project(R, t, f2, pp, X, x2 + 2 * i))
            i++;
    }
    return i;
}

/* ------------------------------------------------------------- synth */

typedef struct acc {
    double se, sd2, sdn2, bound2, se_quiet, sd2_quiet, *abs, cpu;
    size_t m, ok, warned, via_h, missed, picked, runs, nd_ok, nd_picked;
} acc;

static void synth(int scene, int trials, size_t n)
{
    static const double fs[3] = { 600, 1500, 3000 }, sigmas[3] = { 0.5, 1, 2 }, ratios[2] = { 1.0, 1.3 };
    const int papers = scene == SCENE_PAPERS;
    const double pp[2] = { papers ? 300.0 : IMG_W / 2, papers ? 300.0 : IMG_H / 2 };
    double *x1 = malloc(2 * MAXN * sizeof(double)), *x2 = malloc(2 * MAXN * sizeof(double));
    double *y1 = malloc(2 * MAXN * sizeof(double)), *y2 = malloc(2 * MAXN * sizeof(double));
    epi_recon *r = epi_recon_create();
    int a, b, c, k, tr;
    if (!x1 || !x2 || !y1 || !y2 || !r) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    epi_recon_set_principal_points(r, pp, pp);
    if (papers)
        printf("synthetic scenes 'papers' (the two planar grids of Fig. 3 or the sphere of Fig. 9, at random; camera 2 "
               "at tests/support/synth.c's pose): %d trials, 95 or 99 points, principal point (300, 300) known\n",
               trials);
    else
        printf("synthetic scenes '%s' (camera 2 at %.1f x the distance of camera 1 from the box, aimed %.2f-%.2f x "
               "it off the box centre): %d trials, n = %zu, image %.0f x %.0f px, principal point known\n",
               scenes[scene].name, scenes[scene].radius, scenes[scene].off_min, scenes[scene].off_max, trials, n,
               IMG_W, IMG_H);
    printf("pick%%: AUTO chose the true model (f1 = f2 or free), in the trials it answered; pick-nd%%: in the "
           "non-degenerate ones (the free method's sd < 10%% of f), their count in parentheses\n");
    printf("sd/rms: the reported sd's RMS over the Monte Carlo RMS; sdn/rms: the same for the noise part "
           "(FOCAL_F*_SD_NOISE: before widening); quiet: the sd/rms of the answers without a focal warning "
           "(uncertain, ambiguous, model rejected, or the answer through a homography: planar scene, pure "
           "rotation), warn%%: the share with one, H%%: through a homography, miss%%: the share without a "
           "warning but more than 3 sd off\n");
    printf("ms: CPU time of one epi_recon_run (this machine, shared: compare methods within a run)\n");
    printf("%6s %5s %5s %-10s %8s %8s %8s %8s %8s %8s %6s %6s %6s %6s %6s %7s %7s\n", "f1", "sigma", "f2/f1",
           "method", "rms%", "bound%", "sd/rms", "sdn/rms", "quiet", "median%", "ok%", "warn%", "H%", "miss%", "ms",
           "pick%", "pick-nd%");
    for (a = 0; a < 3; a++)
        for (c = 0; c < 2; c++)
            for (b = 0; b < 3; b++) {
                acc ac[NMETH];
                double med[NMETH];
                epi_synth_rng g;
                memset(ac, 0, sizeof ac);
                for (k = 0; k < NMETH; k++)
                    ac[k].abs = malloc(2 * (size_t)trials * sizeof(double));
                epi_synth_seed(&g, 10000u * (unsigned)scene + 1000u + 100u * (unsigned)a + 10u * (unsigned)c +
                                       (unsigned)b);
                for (tr = 0; tr < trials; tr++) {
                    double f1 = fs[a], f2 = fs[a] * ratios[c];
                    int nondegenerate = 0; /* the free method answers with sd < 10% for both */
                    size_t i, m = make_scene(&g, scene, f1, f2, n, x1, x2);
                    for (i = 0; i < 2 * m; i++) {
                        y1[i] = x1[i] + sigmas[b] * epi_synth_gauss(&g);
                        y2[i] = x2[i] + sigmas[b] * epi_synth_gauss(&g);
                    }
                    for (k = 0; k < NMETH; k++) {
                        outcome o;
                        const double ft[2] = { f1, f2 };
                        int j, nf = (methods[k].focal_method == EPI_FOCAL_FREE || c == 0) ? 2 : 0;
                        clock_t t0 = clock();
                        run_method(r, &methods[k], y1, y2, m, ft, &o);
                        ac[k].cpu += (double)(clock() - t0) / CLOCKS_PER_SEC;
                        ac[k].runs++;
                        if (o.st < 0)
                            continue;
                        ac[k].ok++;
                        ac[k].warned += warned(&o) != 0;
                        ac[k].via_h += via_homography(&o) != 0;
                        if (k == 0)
                            nondegenerate = o.sd[0] < 0.1 * o.f[0] && o.sd[1] < 0.1 * o.f[1];
                        if (methods[k].focal_method == EPI_FOCAL_AUTO) {
                            int eq = o.used != EPI_FOCAL_FREE, right = (c == 0) ? eq : !eq;
                            ac[k].picked += right;
                            ac[k].nd_ok += nondegenerate;
                            ac[k].nd_picked += nondegenerate && right;
                            nf = 2;
                        }
                        /* the f1 = f2 models have no error to report on unequal scenes */
                        for (j = 0; j < nf; j++)
                            if (!warned(&o) && fabs(o.f[j] - ft[j]) > 3.0 * o.sd[j]) {
                                ac[k].missed++;
                                break;
                            }
                        for (j = 0; j < nf; j++) {
                            double e = o.f[j] / ft[j] - 1.0, s = o.sd[j] / ft[j], sn = o.sdn[j] / ft[j];
                            if (!isfinite(s))
                                s = 1e3;
                            if (!isfinite(sn))
                                sn = 1e3;
                            ac[k].se += e * e;
                            ac[k].sd2 += s * s;
                            ac[k].sdn2 += sn * sn;
                            if (!warned(&o)) {
                                ac[k].se_quiet += e * e;
                                ac[k].sd2_quiet += s * s;
                            }
                            ac[k].bound2 += o.sigma > 0 ? sn * sn * sigmas[b] * sigmas[b] / (o.sigma * o.sigma) : 0;
                            ac[k].abs[ac[k].m++] = fabs(e);
                        }
                    }
                }
                for (k = 0; k < NMETH; k++) {
                    double m = (double)ac[k].m;
                    med[k] = NAN;
                    if (ac[k].m == 0) {
                        printf("%6.0f %5.1f %5.2f %-10s %8s %8s %8s %8s %8s %8s %6.1f\n", fs[a], sigmas[b],
                               ratios[c], methods[k].name, "-", "-", "-", "-", "-", "-",
                               100.0 * (double)ac[k].ok / (double)ac[k].runs);
                    } else {
                        printf("%6.0f %5.1f %5.2f %-10s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %6.1f %6.1f %6.1f %6.2f "
                               "%6.2f",
                               fs[a],
                               sigmas[b], ratios[c], methods[k].name, 100 * sqrt(ac[k].se / m),
                               100 * sqrt(ac[k].bound2 / m), sqrt(ac[k].sd2 / ac[k].se), sqrt(ac[k].sdn2 / ac[k].se),
                               ac[k].se_quiet > 0 ? sqrt(ac[k].sd2_quiet / ac[k].se_quiet) : NAN,
                               100 * (med[k] = median(ac[k].abs, ac[k].m)),
                               100.0 * (double)ac[k].ok / (double)ac[k].runs,
                               100.0 * (double)ac[k].warned / (double)ac[k].ok,
                               100.0 * (double)ac[k].via_h / (double)ac[k].ok,
                               100.0 * (double)ac[k].missed / (double)ac[k].ok, 1e3 * ac[k].cpu / (double)ac[k].runs);
                        if (methods[k].focal_method == EPI_FOCAL_AUTO)
                            printf(" %7.1f %7.1f (%zu)",
                                   ac[k].ok ? 100.0 * (double)ac[k].picked / (double)ac[k].ok : 0.0,
                                   ac[k].nd_ok ? 100.0 * (double)ac[k].nd_picked / (double)ac[k].nd_ok : 0.0,
                                   ac[k].nd_ok);
                        printf("\n");
                    }
                    free(ac[k].abs);
                }
                if (c == 0) /* f1 = f2: the joint ML against the closed forms from F */
                    printf("%6.0f %5.1f %5.2f median error of the closed forms / joint-ML: free %.2f, equalised %.2f, "
                           "fixed %.2f\n",
                           fs[a], sigmas[b], ratios[c], med[M_FREE] / med[M_JOINT_ML],
                           med[M_EQUALISED] / med[M_JOINT_ML],
                           med[M_FIXED] / med[M_JOINT_ML]);
                fflush(stdout);
            }
    epi_recon_free(r);
    free(x1);
    free(x2);
    free(y1);
    free(y2);
}

/* --------------------------------------------------------------- vgg */

static void save_pair(const char *dir, const char *set, int vi, int vj, const double *x1, const double *x2, size_t n,
                      const double pp1[2], const double pp2[2], const double ft[2], const double F[9])
{
    char path[1200];
    FILE *fp;
    size_t i;
    snprintf(path, sizeof path, "%s/%s_%d_%d.txt", dir, set, vi, vj);
    fp = fopen(path, "w");
    if (fp == NULL) {
        fprintf(stderr, "cannot write %s\n", path);
        return;
    }
    fprintf(fp, "# pp1x pp1y pp2x pp2y f1 f2 n, then F (9, x2^T F x1 = 0), then n lines x1 y1 x2 y2\n");
    fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g %zu\n", pp1[0], pp1[1], pp2[0], pp2[1], ft[0], ft[1], n);
    for (i = 0; i < 9; i++)
        fprintf(fp, "%.17g%c", F[i], i == 8 ? '\n' : ' ');
    for (i = 0; i < n; i++)
        fprintf(fp, "%.17g %.17g %.17g %.17g\n", x1[2 * i], x1[2 * i + 1], x2[2 * i], x2[2 * i + 1]);
    fclose(fp);
}

static void vgg(const char *save)
{
    static const struct { const char *set; int views, mirror; } sets[2] = {
        { "merton_college_1", 3, 0 }, { "model_house", 10, 1 } };
    double *err[NMETH_VGG], *serr[2][NMETH_VGG];
    size_t nerr[NMETH_VGG] = { 0 }, covered[NMETH_VGG] = { 0 }, nruns[NMETH_VGG] = { 0 }, npairs = 0;
    size_t nserr[2][NMETH_VGG] = { { 0 } };
    int s, vi, vj, k;
    for (k = 0; k < NMETH_VGG; k++) {
        err[k] = malloc(2 * 64 * sizeof(double));
        serr[0][k] = malloc(2 * 64 * sizeof(double));
        serr[1][k] = malloc(2 * 64 * sizeof(double));
    }
    printf("VGG pairs, each image mapped to its ideal square-pixel camera; per method: e1, e2 = focal errors (%%), "
           "z = max |error| / sd, W = a focal warning\n");
    for (s = 0; s < 2; s++)
        for (vi = 0; vi < sets[s].views; vi++)
            for (vj = vi + 1; vj < sets[s].views; vj++) {
                char dir[1024], msg[512];
                epi_vgg_pair p;
                gt_cam ca, cb;
                double *P3 = NULL, ft[2];
                size_t n3 = 0;
                epi_recon *r;
                snprintf(dir, sizeof dir, "%s/%s", EPI_SHARED_DATA, sets[s].set);
                if (epi_vgg_load_pair(dir, vi, vj, &p, msg, sizeof msg) != 0)
                    continue;
                if (p.n < 20 || !p.has_P || epi_vgg_load_points3d(dir, &P3, &n3, msg, sizeof msg) != 0 ||
                    gt_from_P(p.P1, sets[s].mirror, P3 + 3 * p.track[0], &ca) != 0 ||
                    gt_from_P(p.P2, sets[s].mirror, P3 + 3 * p.track[0], &cb) != 0) {
                    free(P3);
                    epi_vgg_free(&p);
                    continue;
                }
                free(P3);
                to_ideal(&ca, p.x1, p.n);
                to_ideal(&cb, p.x2, p.n);
                {
                    const double pp1[2] = { ca.K[2], ca.K[5] }, pp2[2] = { cb.K[2], cb.K[5] };
                    ft[0] = gt_focal(&ca);
                    ft[1] = gt_focal(&cb);
                    r = epi_recon_create();
                    epi_recon_set_principal_points(r, pp1, pp2);
                    printf("%s (%d,%d) n %3zu:", sets[s].set, vi, vj, p.n);
                    npairs++;
                    for (k = 0; k < NMETH_VGG; k++) {
                        outcome o;
                        run_method(r, &methods[k], p.x1, p.x2, p.n, ft, &o);
                        nruns[k]++;
                        if (o.st < 0) {
                            printf(" | %s fail %d", methods[k].name, o.st);
                            continue;
                        }
                        {
                            double e1 = o.f[0] / ft[0] - 1, e2 = o.f[1] / ft[1] - 1;
                            double z = fmax(fabs(o.f[0] - ft[0]) / o.sd[0], fabs(o.f[1] - ft[1]) / o.sd[1]);
                            int w = warned(&o);
                            err[k][nerr[k]++] = fabs(e1);
                            err[k][nerr[k]++] = fabs(e2);
                            serr[s][k][nserr[s][k]++] = fabs(e1);
                            serr[s][k][nserr[s][k]++] = fabs(e2);
                            covered[k] += (z <= 3.0 || w);
                            printf(" | %s %+.1f %+.1f z %.1f%s", methods[k].name, 100 * e1, 100 * e2, z,
                                   w ? " W" : "");
                            if (methods[k].focal_method == EPI_FOCAL_AUTO)
                                printf(" LR %.3g %s", o.lr, o.used == EPI_FOCAL_FREE ? "free" : "equal");
                        }
                    }
                    printf("\n");
                    if (save != NULL) { /* the Gold Standard F of the F step, for PoseLib's F-based methods */
                        epi_fmat *fm = epi_fmat_create();
                        double F[9];
                        if (fm != NULL && epi_fmat_set_param(fm, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD) == 0 &&
                            epi_fmat_estimate(fm, p.x1, p.x2, p.n, F) >= 0)
                            save_pair(save, sets[s].set, vi, vj, p.x1, p.x2, p.n, pp1, pp2, ft, F);
                        epi_fmat_free(fm);
                    }
                    epi_recon_free(r);
                }
                epi_vgg_free(&p);
            }
    printf("%zu pairs; medians over both cameras of the pairs a method answered\n%-10s %9s %9s %9s %9s %14s\n",
           npairs, "method", "median%", "Merton%", "House%", "ok", "3sd-or-warn");
    for (k = 0; k < NMETH_VGG; k++) {
        size_t ok = nerr[k] / 2;
        printf("%-10s %9.2f %9.2f %9.2f %5zu/%-3zu %8zu/%-3zu\n", methods[k].name, 100 * median(err[k], nerr[k]),
               100 * median(serr[0][k], nserr[0][k]), 100 * median(serr[1][k], nserr[1][k]), ok, nruns[k], covered[k],
               ok);
        free(err[k]);
        free(serr[0][k]);
        free(serr[1][k]);
    }
}

int main(int argc, char **argv)
{
    int trials = 200, do_synth = 0, do_vgg = 0, scene = -1, i, k;
    size_t n = 100;
    const char *save = NULL;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "synth") == 0)
            do_synth = 1;
        else if (strcmp(argv[i], "vgg") == 0)
            do_vgg = 1;
        else if (strcmp(argv[i], "--trials") == 0 && i + 1 < argc)
            trials = atoi(argv[++i]);
        else if (strcmp(argv[i], "--n") == 0 && i + 1 < argc)
            n = (size_t)atoi(argv[++i]);
        else if (strcmp(argv[i], "--save") == 0 && i + 1 < argc)
            save = argv[++i];
        else if (strcmp(argv[i], "--scene") == 0 && i + 1 < argc) {
            for (scene = NSCENES - 1; scene >= 0 && strcmp(argv[i + 1], scenes[scene].name) != 0; scene--)
                ;
            if (scene < 0)
                break;
            i++;
        } else {
            fprintf(stderr, "usage: focal [synth] [vgg] [--trials T] [--n N] [--save DIR] "
                            "[--scene generic|fixating|papers]\n");
            return 2;
        }
    }
    if (i < argc) {
        fprintf(stderr, "focal: --scene generic, fixating or papers\n");
        return 2;
    }
    if (trials < 1 || n < 8 || n > MAXN) {
        fprintf(stderr, "focal: --trials >= 1, 8 <= --n <= %d\n", MAXN);
        return 2;
    }
    if (!do_synth && !do_vgg)
        do_synth = do_vgg = 1;
    if (do_vgg)
        vgg(save);
    if (do_synth)
        for (k = 0; k < NSCENES; k++)
            if (scene < 0 || scene == k)
                synth(k, trials, n);
    return 0;
}
