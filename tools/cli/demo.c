/* SPDX-License-Identifier: BSD-3-Clause */
/* epipolar demo: the papers' two-planar-grids scene, every method side by
 * side against the KCR lower bound, then the reconstruction. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define EPI_DEMO_NMETHODS 9
static const int epi_demo_methods[EPI_DEMO_NMETHODS] = {
    EPI_FMAT_METHOD_LS,   EPI_FMAT_METHOD_TAUBIN, EPI_FMAT_METHOD_ML_SVD, EPI_FMAT_METHOD_ML_OPTIMAL,
    EPI_FMAT_METHOD_LM7,  EPI_FMAT_METHOD_CFNS,   EPI_FMAT_METHOD_EFNS,   EPI_FMAT_METHOD_HYBRID,
    EPI_FMAT_METHOD_GOLD_STANDARD
};

typedef struct epi_demo_row {
    epi_status st;
    double F[9], J, err, ratio, iters;
    double sum_err2, time; /* over all runs */
    int runs, failures;
    /* --outliers: the shown sample's inliers, and how many of them are intact / mismatches */
    unsigned char mask[256];
    size_t inliers, intact_in, false_in;
} epi_demo_row;

static void epi_demo_noise(const epi_demo_scene *s, epi_demo_rng *r, double sigma, double *x1, double *x2)
{
    size_t i;
    for (i = 0; i < 2 * s->n; i++) {
        x1[i] = s->x1[i] + sigma * epi_demo_gauss(r);
        x2[i] = s->x2[i] + sigma * epi_demo_gauss(r);
    }
}

/* --outliers: the second point of each flagged correspondence replaced by a
 * uniform point of image 2, a mismatch as feature matching makes them. */
static void epi_demo_mismatch(const epi_demo_scene *s, epi_demo_rng *r, const unsigned char *bad, double *x2)
{
    size_t i;
    for (i = 0; i < s->n; i++)
        if (bad[i]) {
            x2[2 * i] = s->size[0] * epi_demo_uniform(r);
            x2[2 * i + 1] = s->size[1] * epi_demo_uniform(r);
        }
}

/* One estimate with one method; timing around the call only. */
static epi_status epi_demo_run(epi_fmat *e, const double *x1, const double *x2, size_t n, double F[9], double *J,
                               double *iters, double *dt)
{
    double t0 = epi_cli_now();
    epi_status st = epi_fmat_estimate(e, x1, x2, n, F);
    *dt = epi_cli_now() - t0;
    if (st >= 0) {
        epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, J);
        epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, iters);
    }
    return st;
}

static int epi_demo_write_points(const char *path, const epi_demo_scene *s, const double *x1, const double *x2,
                                 double sigma, unsigned long seed, const unsigned char *bad, size_t n_bad)
{
    FILE *f = fopen(path, "w");
    size_t i;
    int rc;
    if (f == NULL) {
        epi_cli_error("cannot write %s", path);
        return -1;
    }
    fprintf(f, "# epipolar demo: two planar grids, 600x600 px, f = 1200 px, principal point (300, 300)\n");
    fprintf(f, "# Gaussian noise sigma = %g px, seed %lu; %zu correspondences\n", sigma, seed, s->n);
    fprintf(f, "# true F (x2^T F x1 = 0): %.12g %.12g %.12g  %.12g %.12g %.12g  %.12g %.12g %.12g\n", s->F[0],
            s->F[1], s->F[2], s->F[3], s->F[4], s->F[5], s->F[6], s->F[7], s->F[8]);
    if (n_bad > 0) {
        fprintf(f, "# %zu correspondences are mismatches (the second point uniform in image 2), 0-based:", n_bad);
        for (i = 0; i < s->n; i++)
            if (bad[i])
                fprintf(f, " %zu", i);
        fprintf(f, "\n");
    }
    fprintf(f, "x1 y1 x2 y2\n");
    for (i = 0; i < s->n; i++)
        fprintf(f, "%.6f %.6f %.6f %.6f\n", x1[2 * i], x1[2 * i + 1], x2[2 * i], x2[2 * i + 1]);
    rc = ferror(f) ? -1 : 0;
    if (fclose(f) != 0 || rc < 0) {
        epi_cli_error("cannot write %s", path);
        return -1;
    }
    return 0;
}

int epi_cli_demo(const epi_cli_opts *o)
{
    static epi_demo_scene s;
    static double x1[2 * 256], x2[2 * 256], tx1[2 * 256], tx2[2 * 256];
    static double ix1[2 * 256], ix2[2 * 256]; /* intact (true) points for the bound; then the inliers */
    static unsigned char bad[256];           /* --outliers: the mismatched correspondences */
    static size_t index[256];                /* input correspondence of each reconstructed inlier */
    static epi_demo_row row[EPI_DEMO_NMETHODS];
    epi_fmat *e[EPI_DEMO_NMETHODS];
    epi_demo_rng rng;
    double kcr[81], D = 0.0;
    const char *txt = "epipolar-demo.txt", *svg = o->svg ? o->svg : "epipolar-demo.svg";
    const char *ply = o->ply ? o->ply : "epipolar-demo.ply";
    int m, t, k, rc = 0, show = !o->json && !o->quiet, best = -1, have_rec = 0;
    double rot_err = NAN, t_err = NAN, known_rot_err = NAN, known_t_err = NAN;
    const double *F_plot;
    const double *rx1 = x1, *rx2 = x2; /* what is reconstructed: all points, or the inliers */
    size_t n_bad = 0, n_intact, n_rec, i;
    double threshold = 3.0 * o->sigma; /* keeps 99.7% of the intact points (docs/robust.md) */
    epi_cli_recon_result rec;
    epi_status st;

    epi_demo_scene_make(&s);
    epi_demo_rng_seed(&rng, o->seed);
    epi_demo_noise(&s, &rng, o->sigma, x1, x2);
    /* --outliers: the same correspondences are mismatched in every trial (so
     * that the bound stays that of the intact ones); drawn after the noise,
     * which is then the same as without them */
    memset(bad, 0, sizeof bad);
    if (o->outliers > 0) {
        size_t order[256], j, tmp;
        n_bad = (size_t)floor(o->outliers * (double)s.n + 0.5);
        for (i = 0; i < s.n; i++)
            order[i] = i;
        for (i = 0; i < n_bad; i++) { /* partial Fisher-Yates shuffle */
            j = i + (size_t)(epi_demo_uniform(&rng) * (double)(s.n - i));
            if (j >= s.n)
                j = s.n - 1;
            tmp = order[i];
            order[i] = order[j];
            order[j] = tmp;
            bad[order[i]] = 1;
        }
        epi_demo_mismatch(&s, &rng, bad, x2);
    }
    n_intact = 0;
    for (i = 0; i < s.n; i++)
        if (!bad[i]) {
            memcpy(ix1 + 2 * n_intact, s.x1 + 2 * i, 2 * sizeof(double));
            memcpy(ix2 + 2 * n_intact, s.x2 + 2 * i, 2 * sizeof(double));
            n_intact++;
        }

    /* the bound: sqrt(trace) of the KCR covariance at the truth (eq. 70),
     * over the intact correspondences: the best a method that knew which
     * ones are mismatched could do */
    st = epi_kcr_bound(ix1, ix2, n_intact, s.F, o->sigma, kcr);
    if (st != EPI_OK) {
        epi_cli_error("KCR bound: %s", epi_status_message(st));
        return EPI_EXIT_FAILED;
    }
    for (k = 0; k < 9; k++)
        D += kcr[10 * k];
    D = sqrt(D);

    memset(row, 0, sizeof row);
    for (m = 0; m < EPI_DEMO_NMETHODS; m++) {
        e[m] = epi_fmat_create();
        if (e[m] == NULL || epi_fmat_set_param(e[m], EPI_FMAT_METHOD, epi_demo_methods[m]) != EPI_OK ||
            (n_bad > 0 && (epi_fmat_set_param(e[m], EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC) != EPI_OK ||
                           epi_fmat_set_param(e[m], EPI_FMAT_ROBUST_THRESHOLD, threshold) != EPI_OK ||
                           epi_fmat_set_param(e[m], EPI_FMAT_SEED, (double)o->seed) != EPI_OK))) {
            epi_cli_error("out of memory");
            while (m >= 0)
                epi_fmat_free(e[m--]);
            return EPI_EXIT_FAILED;
        }
    }
    /* the shown sample */
    for (m = 0; m < EPI_DEMO_NMETHODS; m++) {
        epi_demo_row *r = &row[m];
        double dt;
        r->st = epi_demo_run(e[m], x1, x2, s.n, r->F, &r->J, &r->iters, &dt);
        r->time += dt;
        r->runs++;
        if (r->st >= 0) {
            r->err = epi_cli_fmat_error(r->F, s.F);
            r->ratio = r->err / D;
            r->sum_err2 += r->err * r->err;
            if (n_bad > 0 && epi_fmat_inliers(e[m], r->mask, s.n) == EPI_OK)
                for (i = 0; i < s.n; i++) {
                    r->inliers += r->mask[i] != 0;
                    r->intact_in += r->mask[i] && !bad[i];
                    r->false_in += r->mask[i] && bad[i];
                }
        } else {
            r->failures++;
        }
    }
    /* repeated trials for the RMS column: fresh noise from the same stream */
    for (t = 0; t < o->trials; t++) {
        epi_demo_noise(&s, &rng, o->sigma, tx1, tx2);
        if (n_bad > 0)
            epi_demo_mismatch(&s, &rng, bad, tx2);
        for (m = 0; m < EPI_DEMO_NMETHODS; m++) {
            double F[9], J, it, dt;
            epi_status ts = epi_demo_run(e[m], tx1, tx2, s.n, F, &J, &it, &dt);
            row[m].time += dt;
            row[m].runs++;
            if (ts >= 0) {
                double er = epi_cli_fmat_error(F, s.F);
                row[m].sum_err2 += er * er;
            } else {
                row[m].failures++;
            }
        }
    }
    for (m = 0; m < EPI_DEMO_NMETHODS; m++)
        epi_fmat_free(e[m]);
    for (m = 0; m < EPI_DEMO_NMETHODS; m++)
        if (row[m].st >= 0 && (best < 0 || epi_demo_methods[m] == EPI_FMAT_METHOD_EFNS))
            best = m;

    if (show) {
        printf("epipolar demo: two planar grids (Kanatani & Sugaya 2008, Fig. 3)\n");
        printf("  %zu points, 600x600 px images, f = 1200 px, noise sigma = %g px (seed %lu)\n", s.n, o->sigma,
               o->seed);
        if (n_bad > 0)
            printf("  %zu of them mismatched (--outliers %g): every method runs inside LO-RANSAC (threshold %g px,\n"
                   "  seed %lu) and is fitted to the inliers it finds; the bound is that of the %zu intact ones\n",
                   n_bad, o->outliers, threshold, o->seed, n_intact);
        printf("  KCR lower bound D_KCR = sqrt(tr V_KCR[F]) = %.4g; expected residual (N-7) sigma^2 = %.4g px^2\n\n",
               D, (double)(n_intact - 7) * o->sigma * o->sigma);
        printf("  %-20s %8s %12s %11s %8s %9s %9s", "method", "status", "residual J", "|dF| truth", "/KCR",
               o->trials > 0 ? "RMS/KCR" : "", "ms/call");
        if (n_bad > 0)
            printf(" %7s %6s", "intact", "false");
        printf("\n  %-20s %8s %12s %11s %8s %9s %9s", "", "", "px^2", "", "", "", "");
        if (n_bad > 0)
            printf(" %7s %6s", "inliers", "in");
        printf("\n");
        for (m = 0; m < EPI_DEMO_NMETHODS; m++) {
            const epi_demo_row *r = &row[m];
            int ok = r->runs - r->failures;
            char rms[32];
            if (o->trials > 0 && ok > 0)
                snprintf(rms, sizeof rms, "%.3f", sqrt(r->sum_err2 / ok) / D);
            else
                snprintf(rms, sizeof rms, "%s", o->trials > 0 ? "-" : "");
            if (r->st >= 0)
                printf("  %-20s %8s %12.4f %11.3e %8.3f %9s %9.3f", epi_cli_method_title(epi_demo_methods[m]),
                       r->st == 0 ? "ok" : "warning", r->J, r->err, r->ratio, rms, 1e3 * r->time / r->runs);
            else
                printf("  %-20s %8s %12s %11s %8s %9s %9.3f", epi_cli_method_title(epi_demo_methods[m]), "FAILED",
                       "-", "-", "-", rms, 1e3 * r->time / r->runs);
            if (n_bad > 0 && r->st >= 0)
                printf(" %7zu %6zu", r->intact_in, r->false_in);
            else if (n_bad > 0)
                printf(" %7s %6s", "-", "-");
            printf("\n");
        }
        printf("\n  |dF| truth: distance of F from the true F in the tangent space of det F = 0 (eq. 70);\n");
        printf("  /KCR: that distance over D_KCR for this sample");
        if (o->trials > 0)
            printf("; RMS/KCR: the RMS over %d trials over D_KCR\n  (1 is the best any unbiased method can do)",
                   o->trials + 1);
        printf(".\n");
        if (n_bad > 0)
            printf("  intact inliers: intact correspondences (of %zu) among the inliers; false in: mismatches among\n"
                   "  them (of %zu), for the shown sample.\n",
                   n_intact, n_bad);
    }
    /* with mismatches the reconstruction gets the inliers of the EFNS row */
    n_rec = s.n;
    if (n_bad > 0 && best >= 0) {
        n_rec = 0;
        for (i = 0; i < s.n; i++)
            if (row[best].mask[i]) {
                memcpy(ix1 + 2 * n_rec, x1 + 2 * i, 2 * sizeof(double));
                memcpy(ix2 + 2 * n_rec, x2 + 2 * i, 2 * sizeof(double));
                index[n_rec++] = i;
            }
        rx1 = ix1;
        rx2 = ix2;
    }

    /* the reconstruction of the shown sample, with the true principal point */
    {
        epi_cli_opts ro = *o;
        ro.method = ro.focal_method = -1;
        ro.max_iter = ro.tol = ro.baseline = ro.focal_sd_warn = -1.0;
        ro.n_focal = 0;
        ro.robust = -1; /* the demo's own robust step chose rx1, rx2 */
        if (epi_cli_recon_compute(&ro, rx1, rx2, n_rec, s.pp, s.pp, &rec, NULL) != 0)
            rc = EPI_EXIT_FAILED;
        else
            have_rec = 1;
    }
    if (have_rec && rec.st >= 0) {
        double tn = sqrt(rec.t[0] * rec.t[0] + rec.t[1] * rec.t[1] + rec.t[2] * rec.t[2]), tu[3];
        for (k = 0; k < 3; k++)
            tu[k] = rec.t[k] / tn;
        rot_err = epi_cli_rotation_angle_between(rec.R, s.R);
        t_err = epi_cli_angle_between(tu, s.t);
    }
    if (show && have_rec) {
        printf("\nReconstruction (the whole pipeline on the same sample, principal point (300, 300)");
        if (n_rec < s.n)
            printf(",\n  the %zu inliers of %s", n_rec, epi_cli_method_title(epi_demo_methods[best]));
        printf("):\n");
        if (rec.st < 0) {
            printf("  FAILED: %s [%s]\n  what to do: %s\n", rec.detail[0] ? rec.detail : epi_status_message(rec.st),
                   epi_status_name(rec.st), epi_cli_status_advice(rec.st));
        } else {
            double ax[3], ang;
            printf("Status         %s (%s)\n", epi_status_message(rec.st), epi_status_name(rec.st));
            epi_cli_recon_print(stdout, &rec);
            epi_cli_axis_angle(s.R, ax, &ang);
            printf("Truth          f1 = f2 = %.0f px; R = %.4f deg about (%.4f, %.4f, %.4f);\n", s.f, ang, ax[0],
                   ax[1], ax[2]);
            printf("               the estimate's R is %.3f deg and the direction of t %.3f deg from the truth\n",
                   rot_err, t_err);
        }
    }
    /* the same with the focal length known: how much the focal estimate costs */
    if (have_rec && rec.st >= 0) {
        epi_cli_opts ko = *o;
        epi_cli_recon_result kr;
        ko.method = ko.focal_method = -1;
        ko.max_iter = ko.tol = ko.baseline = ko.focal_sd_warn = -1.0;
        ko.n_focal = 2;
        ko.focal[0] = ko.focal[1] = s.f;
        ko.robust = -1;
        if (epi_cli_recon_compute(&ko, rx1, rx2, n_rec, s.pp, s.pp, &kr, NULL) == 0 && kr.st >= 0) {
            double tn = sqrt(kr.t[0] * kr.t[0] + kr.t[1] * kr.t[1] + kr.t[2] * kr.t[2]), tu[3];
            for (k = 0; k < 3; k++)
                tu[k] = kr.t[k] / tn;
            known_rot_err = epi_cli_rotation_angle_between(kr.R, s.R);
            known_t_err = epi_cli_angle_between(tu, s.t);
            if (show)
                printf("Known focal    with --focal %.0f: R is %.3f deg and t %.3f deg from the truth, E = %.6g px^2\n",
                       s.f, known_rot_err, known_t_err, kr.E);
        }
        epi_cli_recon_result_free(&kr); /* compute always initialises kr */
    }

    /* the files */
    if (epi_demo_write_points(txt, &s, x1, x2, o->sigma, o->seed, bad, n_bad) < 0)
        rc = EPI_EXIT_OUTPUT;
    if (have_rec && rec.st >= 0) {
        int *front = (int *)malloc(n_rec * sizeof(int) + 1);
        if (front == NULL || rec.front == NULL) {
            rc = EPI_EXIT_FAILED;
        } else {
            for (i = 0; i < n_rec; i++)
                front[i] = rec.front[i];
            if (epi_cli_write_ply(ply, rec.X, n_rec, front, n_rec < s.n ? index : NULL, rec.R, rec.t,
                                  "epipolar demo: two planar grids, unit baseline") < 0)
                rc = EPI_EXIT_OUTPUT;
        }
        free(front);
    }
    F_plot = (have_rec && rec.st >= 0) ? rec.F : (best >= 0 ? row[best].F : NULL);
    if (F_plot != NULL) {
        epi_cli_input in;
        epi_cli_opts so = *o;
        char sub[256];
        memset(&in, 0, sizeof in);
        in.n = s.n;
        in.x1 = x1;
        in.x2 = x2;
        snprintf(in.source, sizeof in.source, "demo");
        so.svg = svg;
        so.n_size = 1;
        so.size[0] = so.size[2] = s.size[0];
        so.size[1] = so.size[3] = s.size[1];
        so.image1 = so.image2 = NULL;
        if (F_plot == rec.F)
            snprintf(sub, sizeof sub, "%s F of the reconstruction, %zu points, sigma = %g px, residual J = %.4g px^2",
                     epi_cli_method_title((int)rec.fmat_method), n_rec, o->sigma, rec.J);
        else
            snprintf(sub, sizeof sub, "%s, %zu points, sigma = %g px, residual J = %.4g px^2",
                     epi_cli_method_title(epi_demo_methods[best]), s.n, o->sigma, row[best].J);
        if (epi_cli_svg_for(&so, &in, F_plot, (n_bad > 0 && best >= 0) ? row[best].mask : NULL,
                            "epipolar demo: two planar grids, 600x600 px, f = 1200 px", sub) != 0)
            rc = EPI_EXIT_OUTPUT;
    }
    if (o->json) {
        epi_json j;
        epi_json_begin(&j, stdout);
        epi_json_str(&j, "tool", "epipolar");
        epi_json_str(&j, "version", epi_version_string());
        epi_json_str(&j, "command", "demo");
        epi_json_obj(&j, "scene");
        epi_json_str(&j, "name", "two planar grids");
        epi_json_int(&j, "n", (long)s.n);
        epi_json_vec(&j, "image_size", s.size, 2);
        epi_json_num(&j, "focal_length", s.f);
        epi_json_vec(&j, "principal_point", s.pp, 2);
        epi_json_num(&j, "sigma", o->sigma);
        epi_json_int(&j, "seed", (long)o->seed);
        epi_json_mat(&j, "F_true", s.F, 3, 3);
        epi_json_mat(&j, "R_true", s.R, 3, 3);
        epi_json_vec(&j, "t_true", s.t, 3);
        if (n_bad > 0) {
            epi_json_num(&j, "outliers", o->outliers);
            epi_json_arr(&j, "mismatched");
            for (i = 0; i < s.n; i++)
                if (bad[i])
                    epi_json_int(&j, NULL, (long)i);
            epi_json_arr_end(&j);
        }
        epi_json_obj_end(&j);
        if (n_bad > 0) {
            epi_json_obj(&j, "robust");
            epi_json_name(&j, "method", epi_cli_robust_name(EPI_FMAT_ROBUST_LO_RANSAC));
            epi_json_num(&j, "threshold", threshold);
            epi_json_int(&j, "seed", (long)o->seed);
            epi_json_obj_end(&j);
        }
        epi_json_num(&j, "kcr_bound", D);
        epi_json_int(&j, "trials", o->trials + 1);
        epi_json_arr(&j, "methods");
        for (m = 0; m < EPI_DEMO_NMETHODS; m++) {
            const epi_demo_row *r = &row[m];
            int ok = r->runs - r->failures;
            epi_json_obj(&j, NULL);
            epi_json_name(&j, "method", epi_cli_method_name(epi_demo_methods[m]));
            epi_json_status(&j, "status", r->st, NULL);
            if (r->st >= 0) {
                epi_json_mat(&j, "F", r->F, 3, 3);
                epi_json_num(&j, "residual", r->J);
                epi_json_num(&j, "iterations", r->iters);
                epi_json_num(&j, "error", r->err);
                epi_json_num(&j, "kcr_ratio", r->ratio);
                if (n_bad > 0) {
                    epi_json_int(&j, "inliers", (long)r->inliers);
                    epi_json_int(&j, "intact_inliers", (long)r->intact_in);
                    epi_json_int(&j, "false_inliers", (long)r->false_in);
                    epi_json_mask(&j, "inlier_mask", r->mask, s.n);
                }
            }
            epi_json_num(&j, "rms_kcr_ratio", ok > 0 ? sqrt(r->sum_err2 / ok) / D : NAN);
            epi_json_int(&j, "failures", r->failures);
            epi_json_num(&j, "seconds_per_call", r->time / r->runs);
            epi_json_obj_end(&j);
        }
        epi_json_arr_end(&j);
        if (have_rec) {
            epi_json_obj(&j, "reconstruction");
            epi_json_status(&j, "status", rec.st, rec.detail);
            if (n_bad > 0) /* the EFNS row's inliers */
                epi_json_int(&j, "n_points", (long)n_rec);
            if (rec.st >= 0) {
                epi_json_name(&j, "fmat_method", epi_cli_method_name((int)rec.fmat_method));
                epi_json_mat(&j, "F", rec.F, 3, 3);
                epi_json_obj(&j, "focal");
                epi_json_name(&j, "method_used", epi_cli_focal_name((int)rec.focal_used));
                epi_json_num(&j, "f1", rec.f1);
                epi_json_num(&j, "f2", rec.f2);
                epi_json_num(&j, "f1_sd", rec.f1_sd);
                epi_json_num(&j, "f2_sd", rec.f2_sd);
                epi_json_obj_end(&j);
                epi_json_mat(&j, "R", rec.R, 3, 3);
                epi_json_obj(&j, "axis_angle");
                epi_json_vec(&j, "axis", rec.axis, 3);
                epi_json_num(&j, "degrees", rec.angle);
                epi_json_obj_end(&j);
                epi_json_vec(&j, "t", rec.t, 3);
                epi_json_num(&j, "reprojection_error", rec.E);
                epi_json_int(&j, "n_in_front", (long)rec.n_front);
                epi_json_num(&j, "rotation_error_deg", rot_err);
                epi_json_num(&j, "translation_error_deg", t_err);
                epi_json_num(&j, "seconds", rec.seconds);
                epi_json_obj(&j, "known_focal");
                epi_json_num(&j, "focal", s.f);
                epi_json_num(&j, "rotation_error_deg", known_rot_err);
                epi_json_num(&j, "translation_error_deg", known_t_err);
                epi_json_obj_end(&j);
            }
            epi_json_obj_end(&j);
        }
        epi_json_obj(&j, "files");
        epi_json_str(&j, "points", txt);
        epi_json_str(&j, "svg", svg);
        if (have_rec && rec.st >= 0)
            epi_json_str(&j, "ply", ply);
        else
            epi_json_null(&j, "ply");
        epi_json_obj_end(&j);
        epi_json_end(&j);
    }
    if (show) {
        printf("\nWrote %s (the noisy correspondences), %s (epipolar lines)", txt, svg);
        if (have_rec && rec.st >= 0)
            printf(" and %s (3-D points and cameras)", ply);
        printf(".\n");
    }
    if (have_rec)
        epi_cli_recon_result_free(&rec);
    if (have_rec && rec.st < 0 && rc == 0)
        rc = EPI_EXIT_FAILED;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        epi_cli_error("cannot write to standard output");
        return EPI_EXIT_OUTPUT;
    }
    return rc;
}
