/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/accuracy: the accuracy experiment of 000 section 6 (Figs. 8-12, 14-15).
 *
 * For the two planar grids (Fig. 3) and the spherical grid (Fig. 9), 600 x 600
 * px, focal length 1200 px, and sigma = 0.25 ... 3 px, it adds Gaussian noise
 * to the true projections, estimates F with every method (library defaults),
 * and prints the RMS error D of eq. (70) divided by the KCR lower bound
 * D_KCR = sqrt(trace of eq. 12), both in the paper's parametrisation
 * (paper_frame.h). Every method sees the same noisy data in each trial.
 *
 * The scenes are bench/paper_scene.h; --synth uses those of
 * tests/support/synth.c instead (their second image lies partly outside the
 * 600 x 600 frame). --ours also prints the ratios in the library's own
 * parametrisation (unit-norm pixel F, bound straight from epi_kcr_bound);
 * docs/benchmarks.md compares the two. A "Check:" line per scene states
 * the criteria of the issue that asked for this benchmark.
 *
 * Not a test: it only prints (tests/check_accuracy.c guards the ordering).
 * Usage: accuracy [--trials N] [--scene planes|sphere|both] [--sigma-max S]
 *                 [--sigma-step S] [--seed N] [--ours] [--synth]
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "paper_frame.h"
#include "paper_scene.h"
#include "synth.h"

#define NMETH 10
/* paper_frame: also run in the paper's frame (origin at the image centre,
 * f0 = 600) instead of the library's default (centroids, RMS f0). Only LS
 * and Taubin depend on the frame; the paper's LS is in its frame. */
static const struct {
    int id;
    const char *name;
    int paper_frame;
} methods[NMETH] = {
    { EPI_FMAT_METHOD_LS, "LS", 0 },
    { EPI_FMAT_METHOD_LS, "LS (paper frame)", 1 },
    { EPI_FMAT_METHOD_TAUBIN, "TAUBIN", 0 },
    { EPI_FMAT_METHOD_ML_SVD, "ML_SVD", 0 },
    { EPI_FMAT_METHOD_ML_OPTIMAL, "ML_OPTIMAL", 0 },
    { EPI_FMAT_METHOD_LM7, "LM7", 0 },
    { EPI_FMAT_METHOD_CFNS, "CFNS", 0 },
    { EPI_FMAT_METHOD_EFNS, "EFNS", 0 },
    { EPI_FMAT_METHOD_HYBRID, "HYBRID", 0 },
    { EPI_FMAT_METHOD_GOLD_STANDARD, "GOLD_STANDARD", 0 },
};

#define MAXSIG 64

/* accumulated over the trials of one (scene, sigma, method) */
typedef struct cell {
    double s2[2], s4[2]; /* sum of ||P_U u_hat||^2 and of its square; [0] paper, [1] ours */
    long ok, warn, fail, other_used, used_lm7;
    long warn_code[8]; /* by warning status 1..7 */
} cell;

typedef struct options {
    long trials;
    int scene; /* -1 both */
    double sigma_max, sigma_step;
    unsigned long seed;
    int ours, synth;
} options;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(void)
{
    fprintf(stderr, "usage: accuracy [--trials N] [--scene planes|sphere|both] [--sigma-max S] "
                    "[--sigma-step S] [--seed N] [--ours] [--synth]\n");
    exit(2);
}

static void parse(int argc, char **argv, options *o)
{
    int i;
    o->trials = 2000;
    o->scene = -1;
    o->sigma_max = 3.0;
    o->sigma_step = 0.25;
    o->seed = 20080101ul;
    o->ours = 0;
    o->synth = 0;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--ours") == 0 || strcmp(a, "--synth") == 0) {
            *(a[2] == 'o' ? &o->ours : &o->synth) = 1;
            continue;
        }
        if (v == NULL)
            usage();
        if (strcmp(a, "--trials") == 0)
            o->trials = strtol(v, NULL, 10);
        else if (strcmp(a, "--scene") == 0)
            o->scene = strcmp(v, "planes") == 0 ? EPI_SYNTH_TWO_PLANES
                       : strcmp(v, "sphere") == 0 ? EPI_SYNTH_SPHERE
                       : strcmp(v, "both") == 0   ? -1
                                                  : -2;
        else if (strcmp(a, "--sigma-max") == 0)
            o->sigma_max = strtod(v, NULL);
        else if (strcmp(a, "--sigma-step") == 0)
            o->sigma_step = strtod(v, NULL);
        else if (strcmp(a, "--seed") == 0)
            o->seed = strtoul(v, NULL, 10);
        else
            usage();
        i++;
    }
    if (o->trials < 2 || o->scene == -2 || !(o->sigma_step > 0.0) || !(o->sigma_max >= o->sigma_step) ||
        (int)(o->sigma_max / o->sigma_step + 0.5) > MAXSIG)
        usage();
}

/* D / D_KCR and the standard error of D / D_KCR of one cell, parametrisation p */
static double cell_ratio(const cell *c, int p, double dkcr, double *se_out)
{
    double m2, v2, D;
    if (c->ok < 2) {
        *se_out = 0.0;
        return NAN;
    }
    m2 = c->s2[p] / (double)c->ok;
    v2 = (c->s4[p] / (double)c->ok - m2 * m2) / (double)(c->ok - 1); /* variance of the mean of ||.||^2 */
    D = sqrt(m2);
    *se_out = (D > 0.0 && v2 > 0.0) ? sqrt(v2) / (2.0 * D) / dkcr : 0.0; /* delta method */
    return D / dkcr;
}

static void print_table(const char *title, const char *param, int nsig, const double *sig, const double *dkcr,
                        cell (*cells)[NMETH], int p, long trials)
{
    int s, m, w;
    long nfail[NMETH] = { 0 }, nwarn[NMETH] = { 0 }, ncode[NMETH][8];
    double maxse = 0.0, se;
    memset(ncode, 0, sizeof ncode);
    printf("\n%s, D / D_KCR, %ld trials per sigma, %s\n\n", title, trials, param);
    printf("| sigma px | D_KCR |");
    for (m = 0; m < NMETH; m++)
        printf(" %s |", methods[m].name);
    printf("\n|---:|---:|");
    for (m = 0; m < NMETH; m++)
        printf("---:|");
    printf("\n");
    for (s = 0; s < nsig; s++) {
        printf("| %g | %.3g |", sig[s], dkcr[s]);
        for (m = 0; m < NMETH; m++) {
            const cell *c = &cells[s][m];
            double r = cell_ratio(c, p, dkcr[s], &se);
            if (se > maxse)
                maxse = se;
            nfail[m] += c->fail;
            nwarn[m] += c->warn;
            for (w = 0; w < 8; w++)
                ncode[m][w] += c->warn_code[w];
            if (c->ok < 2)
                printf(" failed |");
            else
                printf(" %.3f%s |", r, c->fail > 0 ? "*" : "");
        }
        printf("\n");
    }
    printf("\nLargest standard error of a ratio (delta method): %.3f.\n", maxse);
    for (m = 0; m < NMETH; m++)
        if (nfail[m] > 0 || nwarn[m] > 0) {
            printf("%s: of %ld estimates %ld failed (status < 0; '*': D over the others), %ld warned", methods[m].name,
                   trials * nsig, nfail[m], nwarn[m]);
            for (w = 0; w < 8; w++)
                if (ncode[m][w] > 0)
                    printf(" (%ld: %s)", ncode[m][w], epi_status_message(w));
            printf(".\n");
        }
}

int main(int argc, char **argv)
{
    static cell cells[2][MAXSIG][NMETH];
    static double x1[2 * 512], x2[2 * 512];
    options o;
    epi_fmat *h[NMETH];
    const epi_bench_frame fr = epi_bench_paper_frame();
    double sig[MAXSIG], dkcr[2][2][MAXSIG]; /* [scene][param][sigma] */
    int nsig, kinds[2], nk = 0, k, s, m;
    double t0 = now_s(), maxdiff = 0.0;

    parse(argc, argv, &o);
    nsig = (int)(o.sigma_max / o.sigma_step + 0.5);
    for (s = 0; s < nsig; s++)
        sig[s] = o.sigma_step * (s + 1);
    if (o.scene == -1 || o.scene == EPI_SYNTH_TWO_PLANES)
        kinds[nk++] = EPI_SYNTH_TWO_PLANES;
    if (o.scene == -1 || o.scene == EPI_SYNTH_SPHERE)
        kinds[nk++] = EPI_SYNTH_SPHERE;
    for (m = 0; m < NMETH; m++) {
        h[m] = epi_fmat_create();
        if (h[m] == NULL || epi_fmat_set_param(h[m], EPI_FMAT_METHOD, methods[m].id) != EPI_OK ||
            (methods[m].paper_frame &&
             (epi_fmat_set_param(h[m], EPI_FMAT_CENTERING, EPI_FMAT_CENTER_GIVEN) != EPI_OK ||
              epi_fmat_set_param(h[m], EPI_FMAT_CENTER_X, fr.cx) != EPI_OK ||
              epi_fmat_set_param(h[m], EPI_FMAT_CENTER_Y, fr.cy) != EPI_OK ||
              epi_fmat_set_param(h[m], EPI_FMAT_F0, fr.f0) != EPI_OK))) {
            fprintf(stderr, "accuracy: cannot create an estimator\n");
            return 1;
        }
    }
    printf("# libepipolar %s: accuracy of every method against the KCR lower bound (000 section 6)\n",
           epi_version_string());
    printf("Library defaults for every method (iterative ones start from Taubin; tol 1e-10, max_iter 100;\n"
           "HYBRID = LM7 from ML_OPTIMAL vs EFNS). Noise: N(0, sigma^2) on every coordinate, seed %lu.\n",
           o.seed);

    for (k = 0; k < nk; k++) {
        static epi_synth_scene ss;
        static epi_bench_pscene ps;
        double C[81], Cu[81], u_true[9], lo1[2], hi1[2], lo2[2], hi2[2];
        const double *X1, *X2, *Ftrue;
        size_t n, i;
        epi_status st;
        if (o.synth) {
            epi_synth_make(&ss, kinds[k], 1200.0);
            n = ss.n;
            X1 = ss.x1;
            X2 = ss.x2;
            Ftrue = ss.F;
        } else {
            epi_bench_pscene_make(&ps, kinds[k] == EPI_SYNTH_TWO_PLANES ? EPI_BENCH_PLANES : EPI_BENCH_SPHERE);
            n = ps.n;
            X1 = ps.x1;
            X2 = ps.x2;
            Ftrue = ps.F;
        }
        lo1[0] = lo1[1] = lo2[0] = lo2[1] = HUGE_VAL;
        hi1[0] = hi1[1] = hi2[0] = hi2[1] = -HUGE_VAL;
        for (i = 0; i < 2 * n; i++) {
            lo1[i % 2] = fmin(lo1[i % 2], X1[i]);
            hi1[i % 2] = fmax(hi1[i % 2], X1[i]);
            lo2[i % 2] = fmin(lo2[i % 2], X2[i]);
            hi2[i % 2] = fmax(hi2[i % 2], X2[i]);
        }
        /* the bound is sigma^2 times the bound at sigma = 1 */
        st = epi_kcr_bound(X1, X2, n, Ftrue, 1.0, C);
        if (st != EPI_OK) {
            fprintf(stderr, "accuracy: epi_kcr_bound failed: %s\n", epi_status_message(st));
            return 1;
        }
        epi_bench_paper_cov(&fr, Ftrue, C, Cu);
        epi_bench_paper_u(&fr, Ftrue, u_true);
        for (s = 0; s < nsig; s++) {
            epi_synth_rng rng;
            long t;
            dkcr[k][0][s] = sig[s] * sqrt(epi_bench_trace9(Cu));
            dkcr[k][1][s] = sig[s] * sqrt(epi_bench_trace9(C));
            epi_synth_seed(&rng, o.seed + 1000003ul * (unsigned long)(kinds[k] * MAXSIG + s));
            for (t = 0; t < o.trials; t++) {
                for (i = 0; i < 2 * n; i++) {
                    x1[i] = X1[i] + sig[s] * epi_synth_gauss(&rng);
                    x2[i] = X2[i] + sig[s] * epi_synth_gauss(&rng);
                }
                for (m = 0; m < NMETH; m++) {
                    cell *c = &cells[k][s][m];
                    double F[9], uh[9], e[2], used = -1.0;
                    int p;
                    st = epi_fmat_estimate(h[m], x1, x2, n, F);
                    if (st < 0) {
                        c->fail++;
                        continue;
                    }
                    if (st > 0) {
                        c->warn++;
                        c->warn_code[st < 8 ? st : 0]++;
                    }
                    epi_fmat_get_info(h[m], EPI_FMAT_INFO_METHOD_USED, &used);
                    if ((int)used != methods[m].id)
                        c->other_used++;
                    if ((int)used == EPI_FMAT_METHOD_LM7)
                        c->used_lm7++;
                    epi_bench_paper_u(&fr, F, uh);
                    e[0] = epi_bench_tangent_err2(u_true, uh);
                    e[1] = epi_bench_tangent_err2(Ftrue, F);
                    for (p = 0; p < 2; p++) {
                        c->s2[p] += e[p];
                        c->s4[p] += e[p] * e[p];
                    }
                    c->ok++;
                }
            }
        }
        {
            char title[160];
            snprintf(title, sizeof title, "## %s, N = %zu (%s)",
                     kinds[k] == EPI_SYNTH_TWO_PLANES ? "Two planar grids (000 Fig. 3)"
                                                      : "Spherical grid (000 Fig. 9)",
                     n, o.synth ? "tests/support/synth.c" : "bench/paper_scene.h");
            printf("\nPoints span x %.0f..%.0f, y %.0f..%.0f px in image 1 and x %.0f..%.0f, y %.0f..%.0f px in "
                   "image 2.\n", lo1[0], hi1[0], lo1[1], hi1[1], lo2[0], hi2[0], lo2[1], hi2[1]);
            print_table(title,
                        "paper parametrisation u = N[T^-T F^T T^-1], origin (300, 300), f0 = 600",
                        nsig, sig, dkcr[k][0], cells[k], 0, o.trials);
            if (o.ours)
                print_table(title, "library parametrisation (unit-norm pixel F, x2^T F x1 = 0)", nsig, sig,
                            dkcr[k][1], cells[k], 1, o.trials);
            for (s = 0; s < nsig; s++)
                for (m = 0; m < NMETH; m++) {
                    double se, a = cell_ratio(&cells[k][s][m], 0, dkcr[k][0][s], &se);
                    double b = cell_ratio(&cells[k][s][m], 1, dkcr[k][1][s], &se);
                    if (isfinite(a) && isfinite(b) && fabs(a - b) > maxdiff)
                        maxdiff = fabs(a - b);
                }
            { /* the criteria of the issue that asked for this benchmark */
                double lo = HUGE_VAL, hi = -HUGE_VAL, se, ls1 = NAN, mlo_last = NAN;
                int ok_methods[3] = { EPI_FMAT_METHOD_EFNS, EPI_FMAT_METHOD_HYBRID, EPI_FMAT_METHOD_GOLD_STANDARD };
                for (s = 0; s < nsig; s++)
                    for (m = 0; m < NMETH; m++) {
                        double r = cell_ratio(&cells[k][s][m], 0, dkcr[k][0][s], &se);
                        int j;
                        for (j = 0; j < 3; j++)
                            if (methods[m].id == ok_methods[j] && sig[s] <= 2.0 + 1e-9) {
                                lo = fmin(lo, r);
                                hi = fmax(hi, r);
                            }
                        if (methods[m].id == EPI_FMAT_METHOD_LS && !methods[m].paper_frame &&
                            fabs(sig[s] - 1.0) < 1e-9)
                            ls1 = r;
                        if (methods[m].id == EPI_FMAT_METHOD_ML_OPTIMAL && s == nsig - 1)
                            mlo_last = r;
                    }
                printf("Check: EFNS, HYBRID, GOLD_STANDARD for sigma <= 2 in [%.3f, %.3f] (wanted within [0.95, 1.07]: "
                       "%s); LS at sigma = 1: %.3f; ML_OPTIMAL at sigma = %g: %.3f.\n",
                       lo, hi, lo >= 0.95 && hi <= 1.07 ? "yes" : "NO", ls1, sig[nsig - 1], mlo_last);
            }
            for (m = 0; m < NMETH; m++) {
                long used = 0, tot = 0;
                for (s = 0; s < nsig; s++) {
                    used += methods[m].id == EPI_FMAT_METHOD_HYBRID ? cells[k][s][m].used_lm7
                                                                    : cells[k][s][m].other_used;
                    tot += cells[k][s][m].ok;
                }
                if (methods[m].id == EPI_FMAT_METHOD_HYBRID)
                    printf("HYBRID chose LM7 in %.1f%% and EFNS in %.1f%% of the estimates (000 Fig. 13).\n",
                           100.0 * (double)used / (double)tot, 100.0 * (1.0 - (double)used / (double)tot));
                else if (used > 0)
                    printf("%s: another method produced F (METHOD_USED) in %ld of %ld estimates.\n",
                           methods[m].name, used, tot);
            }
        }
        fflush(stdout);
    }
    if (o.ours)
        printf("\nLargest |D/D_KCR(paper) - D/D_KCR(library parametrisation)| over all cells: %.3f\n", maxdiff);
    printf("Elapsed: %.1f s\n", now_s() - t0);
    for (m = 0; m < NMETH; m++)
        epi_fmat_free(h[m]);
    return 0;
}
