/* SPDX-License-Identifier: BSD-3-Clause */
/* epipolar fundamental: estimate F and print it with its accuracy. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* v as %g when that reads back exactly, else with all its digits (the
 * seed's upper bound 2^53 - 1 would print as 9.0072e+15). */
static const char *epi_cli_num(double v, char *buf, size_t cap)
{
    snprintf(buf, cap, "%g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, cap, "%.17g", v);
    return buf;
}

static int epi_cli_param_error(const char *opt, epi_fmat_param p, double v, const char *why)
{
    double lo = 0, hi = 0;
    char a[40], b[40], c[40];
    epi_fmat_param_bounds(p, &lo, &hi);
    epi_cli_error("%s %s: %s (allowed: %s to %s)", opt, epi_cli_num(v, a, sizeof a), why, epi_cli_num(lo, b, sizeof b),
                  epi_cli_num(hi, c, sizeof c));
    return EPI_EXIT_USAGE;
}

int epi_cli_check_fmat_param(const char *opt, epi_fmat_param p, double v)
{
    epi_fmat *e = epi_fmat_create();
    int rc = 0;
    if (e == NULL) {
        epi_cli_error("out of memory");
        return EPI_EXIT_FAILED;
    }
    /* the library's own check: its range and whether it must be an integer */
    if (epi_fmat_set_param(e, p, v) < 0)
        rc = epi_cli_param_error(opt, p, v, epi_fmat_last_message(e));
    epi_fmat_free(e);
    return rc;
}

int epi_cli_apply_fmat_opts(epi_fmat *e, const epi_cli_opts *o)
{
    struct {
        epi_fmat_param p;
        double v;
        const char *name;
    } set[13];
    int k = 0, i;
    if (o->method >= 0) { set[k].p = EPI_FMAT_METHOD; set[k].v = o->method; set[k++].name = "--method"; }
    if (o->init >= 0) { set[k].p = EPI_FMAT_INIT; set[k].v = o->init; set[k++].name = "--init"; }
    if (o->solver >= 0) { set[k].p = EPI_FMAT_ML_SOLVER; set[k].v = o->solver; set[k++].name = "--solver"; }
    if (o->f0 >= 0) { set[k].p = EPI_FMAT_F0; set[k].v = o->f0; set[k++].name = "--f0"; }
    if (o->max_iter > 0) { set[k].p = EPI_FMAT_MAX_ITER; set[k].v = o->max_iter; set[k++].name = "--max-iter"; }
    if (o->tol > 0) { set[k].p = EPI_FMAT_TOL; set[k].v = o->tol; set[k++].name = "--tol"; }
    if (o->homography_check == 0) {
        set[k].p = EPI_FMAT_HOMOGRAPHY_CHECK;
        set[k].v = 0;
        set[k++].name = "--no-homography-check";
    }
    if (o->robust >= 0) { set[k].p = EPI_FMAT_ROBUST; set[k].v = o->robust; set[k++].name = "--robust"; }
    if (o->threshold >= 0) {
        set[k].p = EPI_FMAT_ROBUST_THRESHOLD; set[k].v = o->threshold; set[k++].name = "--threshold";
    }
    if (o->confidence >= 0) {
        set[k].p = EPI_FMAT_ROBUST_CONFIDENCE; set[k].v = o->confidence; set[k++].name = "--confidence";
    }
    if (o->max_trials >= 0) {
        set[k].p = EPI_FMAT_ROBUST_MAX_TRIALS; set[k].v = o->max_trials; set[k++].name = "--max-trials";
    }
    if (o->fmat_seed >= 0) { set[k].p = EPI_FMAT_SEED; set[k].v = o->fmat_seed; set[k++].name = "--seed"; }
    if (o->degeneracy_check == 0) {
        set[k].p = EPI_FMAT_ROBUST_DEGENERACY_CHECK;
        set[k].v = 0;
        set[k++].name = "--no-degeneracy-check";
    }
    for (i = 0; i < k; i++)
        if (epi_fmat_set_param(e, set[i].p, set[i].v) < 0)
            return epi_cli_param_error(set[i].name, set[i].p, set[i].v, epi_fmat_last_message(e));
    return 0;
}

/* ---------------------------------------------------------------- robust estimation */

void epi_cli_robust_params(const epi_fmat *e, epi_cli_robust *rb)
{
    double m = 0;
    memset(rb, 0, sizeof *rb);
    epi_fmat_get_param(e, EPI_FMAT_ROBUST, &m);
    rb->method = (int)m;
    epi_fmat_get_param(e, EPI_FMAT_ROBUST_THRESHOLD, &rb->threshold_param);
    epi_fmat_get_param(e, EPI_FMAT_ROBUST_CONFIDENCE, &rb->confidence);
    epi_fmat_get_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, &rb->max_trials);
    epi_fmat_get_param(e, EPI_FMAT_SEED, &rb->seed);
    epi_fmat_get_param(e, EPI_FMAT_ROBUST_DEGENERACY_CHECK, &rb->degeneracy_check);
    rb->sample_size = 7;
    rb->model_selected = -1;
}

int epi_cli_robust_results(const epi_fmat *e, size_t n, epi_cli_robust *rb)
{
    free(rb->mask);
    rb->mask = (unsigned char *)malloc(n + 1);
    rb->n = n;
    rb->have_result = 0;
    if (rb->mask == NULL) {
        epi_cli_error("out of memory");
        return EPI_EXIT_FAILED;
    }
    if (epi_fmat_inliers(e, rb->mask, n) != EPI_OK ||
        epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &rb->inliers) != EPI_OK ||
        epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &rb->trials) != EPI_OK) {
        epi_cli_error("the estimate reported success but its inliers cannot be read: %s", epi_fmat_last_message(e));
        return EPI_EXIT_FAILED;
    }
    /* score and threshold exist only with robust estimation on */
    if (epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_SCORE, &rb->score) != EPI_OK)
        rb->score = NAN;
    if (epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_THRESHOLD, &rb->threshold) != EPI_OK)
        rb->threshold = NAN;
    if (epi_fmat_get_info(e, EPI_FMAT_INFO_DEGENERATE_SAMPLES, &rb->degenerate_samples) != EPI_OK)
        rb->degenerate_samples = NAN;
    rb->have_result = 1;
    return 0;
}

void epi_cli_robust_free(epi_cli_robust *rb)
{
    free(rb->mask);
    rb->mask = NULL;
    rb->have_result = 0;
}

/* What EPI_FMAT_INFO_ROBUST_SCORE measures for each method (docs/robust.md). */
static const char *epi_cli_score_kind(int method)
{
    switch (method) {
    case EPI_FMAT_ROBUST_RANSAC: return "inlier count";
    case EPI_FMAT_ROBUST_LMEDS: return "median of d^2, px^2";
    default: return "sum of min(d^2, t^2), px^2";
    }
}

void epi_cli_robust_json(epi_json *j, const epi_cli_robust *rb, int per_point)
{
    if (rb->method == EPI_FMAT_ROBUST_NONE)
        return;
    epi_json_obj(j, "robust");
    epi_json_name(j, "method", epi_cli_robust_name(rb->method));
    if (rb->have_result) {
        epi_json_int(j, "inliers", (long)rb->inliers);
        epi_json_int(j, "outliers", (long)rb->n - (long)rb->inliers);
        epi_json_int(j, "trials", (long)rb->trials);
        epi_json_num(j, "threshold", rb->threshold);
        epi_json_num(j, "score", rb->score);
        epi_json_str(j, "score_kind", epi_cli_score_kind(rb->method));
        epi_json_num(j, "degenerate_samples", rb->degenerate_samples);
        epi_json_int(j, "sample_size", rb->sample_size);
        if (rb->model_selected >= 0)
            epi_json_name(j, "model_selected", epi_cli_model_name(rb->model_selected));
    }
    epi_json_obj(j, "parameters");
    epi_json_num(j, "threshold", rb->threshold_param);
    epi_json_num(j, "confidence", rb->confidence);
    epi_json_num(j, "max_trials", rb->max_trials);
    epi_json_num(j, "seed", rb->seed);
    if (!isnan(rb->degeneracy_check))
        epi_json_bool(j, "degeneracy_check", rb->degeneracy_check != 0.0);
    epi_json_obj_end(j);
    epi_json_obj_end(j);
    if (rb->have_result && per_point)
        epi_json_mask(j, "inlier_mask", rb->mask, rb->n);
}

void epi_cli_robust_print(FILE *f, const epi_cli_robust *rb, const char *uses)
{
    if (rb->method == EPI_FMAT_ROBUST_NONE || !rb->have_result)
        return;
    fprintf(f, "Robust         %s: %.0f of %zu correspondences are inliers (%.1f%%), %zu outliers\n",
            epi_cli_robust_title(rb->method), rb->inliers, rb->n, rb->n ? 100.0 * rb->inliers / (double)rb->n : 0.0,
            rb->n - (size_t)rb->inliers);
    fprintf(f, "               %.0f trials of %d, threshold %.4g px (Sampson distance%s)", rb->trials,
            rb->sample_size, rb->threshold, rb->method == EPI_FMAT_ROBUST_LMEDS ? ", 2.5 robust sigma" : "");
    if (!isnan(rb->score))
        fprintf(f, ", score %.6g (%s)", rb->score, epi_cli_score_kind(rb->method));
    fputc('\n', f);
    if (rb->model_selected >= 0)
        fprintf(f, "               model chosen by GRIC: %s\n", epi_cli_model_name(rb->model_selected));
    if (uses != NULL)
        fprintf(f, "               %s\n", uses);
}

void epi_cli_robust_advice(FILE *f, const epi_cli_robust *rb, epi_status st)
{
    /* robust estimation fails with EPI_E_DEGENERATE when fewer than 8 points are inliers */
    if (rb->method != EPI_FMAT_ROBUST_NONE && st == EPI_E_DEGENERATE)
        fprintf(f, "  with --robust: if fewer than 8 correspondences were inliers, raise --threshold (about 3 times "
                   "the noise of the points, px) or check the matches.\n");
}

int epi_cli_write_mask(const char *path, const unsigned char *mask, size_t n)
{
    FILE *f = fopen(path, "w");
    size_t i;
    int rc;
    if (f == NULL) {
        epi_cli_error("cannot write %s: %s", path, strerror(errno));
        return EPI_EXIT_OUTPUT;
    }
    for (i = 0; i < n; i++)
        fputs(mask == NULL || mask[i] ? "1\n" : "0\n", f);
    rc = ferror(f) ? EPI_EXIT_OUTPUT : 0;
    if (fclose(f) != 0)
        rc = EPI_EXIT_OUTPUT;
    if (rc != 0)
        epi_cli_error("cannot write %s", path);
    return rc;
}

void epi_cli_print_mat(FILE *f, const char *indent, const double *m)
{
    int r;
    for (r = 0; r < 3; r++)
        fprintf(f, "%s[ %15.8e %15.8e %15.8e ]\n", indent, m[3 * r], m[3 * r + 1], m[3 * r + 2]);
}

int epi_cli_svg_for(const epi_cli_opts *o, const epi_cli_input *in, const double F[9], const unsigned char *inlier,
                    const char *title, const char *subtitle)
{
    epi_svg_data d;
    const char *img[2];
    int v;
    size_t i;
    memset(&d, 0, sizeof d);
    d.n = in->n;
    d.x1 = in->x1;
    d.x2 = in->x2;
    d.F = F;
    d.inlier = inlier;
    d.title = title;
    d.subtitle = subtitle;
    d.max_lines = o->svg_lines < 0 ? 60 : o->svg_lines;
    d.embed_images = o->embed_images;
    img[0] = o->image1 ? o->image1 : (in->image1[0] ? in->image1 : NULL);
    img[1] = o->image2 ? o->image2 : (in->image2[0] ? in->image2 : NULL);
    for (v = 0; v < 2; v++) {
        double *sz = v == 0 ? d.size1 : d.size2;
        const double *x = v == 0 ? in->x1 : in->x2;
        if (o->n_size > 0) {
            sz[0] = o->size[2 * v];
            sz[1] = o->size[2 * v + 1];
        } else if (img[v] == NULL || epi_cli_image_size(img[v], &sz[0], &sz[1]) < 0) {
            /* no size known: the points' extent, rounded up */
            double mx = 1, my = 1;
            if (img[v] != NULL)
                epi_cli_warn("%s: cannot read the image size (PNG or JPEG); give --image-size", img[v]);
            for (i = 0; i < in->n; i++) {
                if (x[2 * i] > mx)
                    mx = x[2 * i];
                if (x[2 * i + 1] > my)
                    my = x[2 * i + 1];
            }
            sz[0] = 10.0 * ceil(mx / 10.0 + 0.5);
            sz[1] = 10.0 * ceil(my / 10.0 + 0.5);
        }
    }
    d.image1 = img[0];
    d.image2 = img[1];
    return epi_cli_write_svg(o->svg, &d) < 0 ? EPI_EXIT_OUTPUT : 0;
}

typedef struct epi_cli_fres {
    double F[9], cov[81];
    double J, reproj, sigma, iters, conv, used, f0, rank, hres, hpref;
    double p_method, p_init, p_solver, p_f0, p_max_iter, p_tol, p_hcheck; /* the handle's parameters */
    int have_cov;
} epi_cli_fres;

static void epi_cli_get(const epi_fmat *e, epi_fmat_info k, double *v)
{
    if (epi_fmat_get_info(e, k, v) != EPI_OK)
        *v = NAN;
}

static void epi_cli_fmat_json(FILE *out, const epi_cli_input *in, epi_status st, const char *detail,
                              const epi_cli_fres *r, const double *err, const epi_cli_robust *rb, int per_point)
{
    epi_json j;
    epi_json_begin(&j, out);
    epi_json_str(&j, "tool", "epipolar");
    epi_json_str(&j, "version", epi_version_string());
    epi_json_str(&j, "command", "fundamental");
    epi_json_obj(&j, "input");
    epi_json_str(&j, "source", in->source);
    epi_json_str(&j, "format", in->is_vgg ? "vgg" : "text");
    epi_json_int(&j, "n", (long)in->n);
    epi_json_obj_end(&j);
    epi_json_obj(&j, "options");
    epi_json_name(&j, "method", epi_cli_method_name((int)r->p_method));
    epi_json_name(&j, "init", epi_cli_init_name((int)r->p_init));
    epi_json_name(&j, "solver", epi_cli_solver_name((int)r->p_solver));
    epi_json_num(&j, "f0", r->p_f0);
    epi_json_num(&j, "max_iter", r->p_max_iter);
    epi_json_num(&j, "tol", r->p_tol);
    epi_json_bool(&j, "homography_check", r->p_hcheck != 0.0);
    epi_json_obj_end(&j);
    epi_json_status(&j, "status", st, detail);
    epi_cli_robust_json(&j, rb, per_point);
    if (st >= 0) {
        double diag[9], sd[9];
        int k;
        for (k = 0; k < 9; k++) {
            diag[k] = r->cov[10 * k];
            sd[k] = sqrt(diag[k] > 0 ? diag[k] : 0.0);
        }
        epi_json_mat(&j, "F", r->F, 3, 3);
        epi_json_name(&j, "method_used", epi_cli_method_name((int)r->used));
        epi_json_num(&j, "residual", r->J);
        epi_json_num(&j, "sigma", r->sigma);
        epi_json_num(&j, "reprojection_error", r->reproj);
        epi_json_int(&j, "iterations", (long)r->iters);
        epi_json_bool(&j, "converged", r->conv == 1.0);
        epi_json_num(&j, "f0", r->f0);
        epi_json_num(&j, "rank_ratio", r->rank);
        epi_json_num(&j, "homography_residual", r->hres);
        epi_json_bool(&j, "homography_preferred", r->hpref == 1.0);
        if (r->have_cov) {
            epi_json_mat(&j, "covariance_diagonal", diag, 3, 3);
            epi_json_mat(&j, "standard_deviation", sd, 3, 3);
            epi_json_mat(&j, "covariance", r->cov, 9, 9);
        } else {
            epi_json_null(&j, "covariance_diagonal");
            epi_json_null(&j, "standard_deviation");
            epi_json_null(&j, "covariance");
        }
        if (err != NULL && per_point)
            epi_json_vec(&j, "sampson_errors", err, in->n);
    }
    epi_json_end(&j);
}

int epi_cli_fundamental(const epi_cli_opts *o)
{
    epi_cli_input in;
    epi_cli_fres r;
    epi_cli_robust rb;
    epi_fmat *e;
    epi_status st;
    double *err = NULL;
    int rc, robust;
    char detail[512];
    memset(&r, 0, sizeof r);
    memset(&rb, 0, sizeof rb);
    rc = epi_cli_load_input(o, &in);
    if (rc != 0)
        return rc;
    e = epi_fmat_create();
    if (e == NULL) {
        epi_cli_error("out of memory");
        epi_cli_input_free(&in);
        return EPI_EXIT_FAILED;
    }
    rc = epi_cli_apply_fmat_opts(e, o);
    if (rc != 0) {
        epi_fmat_free(e);
        epi_cli_input_free(&in);
        return rc;
    }
    epi_fmat_get_param(e, EPI_FMAT_METHOD, &r.p_method);
    epi_fmat_get_param(e, EPI_FMAT_INIT, &r.p_init);
    epi_fmat_get_param(e, EPI_FMAT_ML_SOLVER, &r.p_solver);
    epi_fmat_get_param(e, EPI_FMAT_F0, &r.p_f0);
    epi_fmat_get_param(e, EPI_FMAT_MAX_ITER, &r.p_max_iter);
    epi_fmat_get_param(e, EPI_FMAT_TOL, &r.p_tol);
    epi_fmat_get_param(e, EPI_FMAT_HOMOGRAPHY_CHECK, &r.p_hcheck);
    epi_cli_robust_params(e, &rb);
    robust = rb.method != EPI_FMAT_ROBUST_NONE;
    st = epi_fmat_estimate(e, in.x1, in.x2, in.n, r.F);
    epi_cli_progress_stop();
    snprintf(detail, sizeof detail, "%s", epi_fmat_last_message(e));
    if (st >= 0 && (rc = epi_cli_robust_results(e, in.n, &rb)) != 0) {
        epi_fmat_free(e);
        epi_cli_robust_free(&rb);
        epi_cli_input_free(&in);
        return rc;
    }
    if (st >= 0) {
        epi_cli_get(e, EPI_FMAT_INFO_RESIDUAL, &r.J);
        epi_cli_get(e, EPI_FMAT_INFO_REPROJECTION_ERROR, &r.reproj);
        epi_cli_get(e, EPI_FMAT_INFO_SIGMA, &r.sigma);
        epi_cli_get(e, EPI_FMAT_INFO_ITERATIONS, &r.iters);
        epi_cli_get(e, EPI_FMAT_INFO_CONVERGED, &r.conv);
        epi_cli_get(e, EPI_FMAT_INFO_METHOD_USED, &r.used);
        epi_cli_get(e, EPI_FMAT_INFO_F0, &r.f0);
        epi_cli_get(e, EPI_FMAT_INFO_RANK_RATIO, &r.rank);
        epi_cli_get(e, EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL, &r.hres);
        epi_cli_get(e, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &r.hpref);
        r.have_cov = epi_fmat_covariance(e, r.cov) == EPI_OK;
        err = (double *)malloc(in.n * sizeof(double));
        if (err != NULL && epi_sampson_errors(r.F, in.x1, in.x2, in.n, err) != EPI_OK) {
            free(err);
            err = NULL;
        }
    }
    epi_fmat_free(e);

    if (o->json)
        epi_cli_fmat_json(stdout, &in, st, detail, &r, err, &rb, o->per_point);
    if (st < 0) {
        epi_cli_error("%s: %s [%s]", in.source, detail[0] ? detail : epi_status_message(st),
                      epi_status_name(st));
        if (epi_cli_status_advice(st)[0])
            fprintf(stderr, "  what to do: %s\n", epi_cli_status_advice(st));
        epi_cli_robust_advice(stderr, &rb, st);
        free(err);
        epi_cli_robust_free(&rb);
        epi_cli_input_free(&in);
        return EPI_EXIT_FAILED;
    }
    if (st > 0) {
        epi_cli_warn("%s [%s]", detail[0] ? detail : epi_status_message(st), epi_status_name(st));
        if (epi_cli_status_advice(st)[0])
            fprintf(stderr, "  what to do: %s\n", epi_cli_status_advice(st));
    }
    if (!o->json && !o->quiet) {
        int k;
        double sd[9];
        printf("Input          %zu correspondences from %s\n", in.n, in.source);
        printf("Method         %s", epi_cli_method_title((int)r.used));
        if ((int)r.used != (int)r.p_method)
            printf(" (chosen by %s)", epi_cli_method_title((int)r.p_method));
        if (r.p_method == EPI_FMAT_METHOD_LM7 || r.p_method == EPI_FMAT_METHOD_CFNS ||
            r.p_method == EPI_FMAT_METHOD_EFNS)
            printf(", started from %s", epi_cli_method_title(r.p_init == EPI_FMAT_INIT_LS       ? EPI_FMAT_METHOD_LS
                                                              : r.p_init == EPI_FMAT_INIT_TAUBIN ? EPI_FMAT_METHOD_TAUBIN
                                                                                                  : EPI_FMAT_METHOD_ML_OPTIMAL));
        printf(", f0 = %.6g px%s\n", r.f0, o->f0 > 0 ? "" : " (automatic)");
        printf("Status         %s (%s)\n", epi_status_message(st), epi_status_name(st));
        epi_cli_robust_print(stdout, &rb, "F is fitted to the inliers alone");
        printf("Iterations     %.0f, %s\n", r.iters, r.conv == 1.0 ? "converged" : "NOT converged");
        printf("F              (x2^T F x1 = 0 in pixels, unit Frobenius norm)\n");
        epi_cli_print_mat(stdout, "               ", r.F);
        if (r.have_cov) {
            for (k = 0; k < 9; k++)
                sd[k] = sqrt(r.cov[10 * k] > 0 ? r.cov[10 * k] : 0.0);
            printf("Std. deviation (square roots of the covariance diagonal, laid out like F)\n");
            epi_cli_print_mat(stdout, "               ", sd);
        }
        {
            /* with robust estimation J and sigma are of the fit to the inliers */
            size_t used = robust ? (size_t)rb.inliers : in.n;
            printf("Residual J     %.6g px^2  (Sampson error sum%s, eq. 14; about (N-7) sigma^2 = %zu sigma^2)\n",
                   r.J, robust ? " over the inliers" : "", used > 7 ? used - 7 : 0);
        }
        printf("Sigma          %.6g px  (noise estimate sqrt(J / (N - 7)))\n", r.sigma);
        if (isfinite(r.reproj))
            printf("Reprojection   %.6g px^2  (reprojection error E, eq. 71)\n", r.reproj);
        printf("Rank ratio     %.3g  (sigma3 / sigma1 of F)\n", r.rank);
        if (r.hres > 0)
            printf("Homography     %s (its residual %.6g px^2)\n",
                   r.hpref == 1.0 ? "PREFERRED by the geometric AIC: F is poorly determined" : "not preferred", r.hres);
    }
    rc = 0;
    if (o->inliers != NULL) {
        rc = epi_cli_write_mask(o->inliers, rb.mask, in.n);
        if (rc == 0 && !o->json && !o->quiet)
            printf("Wrote          %s (the inlier mask)\n", o->inliers);
    }
    if (o->svg != NULL) {
        char title[4400], sub[256];
        int src;
        snprintf(title, sizeof title, "epipolar fundamental: %s", in.source);
        if (robust)
            snprintf(sub, sizeof sub, "%s on the %.0f of %zu inliers (%s), residual J = %.4g px^2, sigma = %.3g px",
                     epi_cli_method_title((int)r.used), rb.inliers, in.n, epi_cli_robust_title(rb.method), r.J,
                     r.sigma);
        else
            snprintf(sub, sizeof sub, "%s, %zu points, residual J = %.4g px^2, sigma = %.3g px",
                     epi_cli_method_title((int)r.used), in.n, r.J, r.sigma);
        src = epi_cli_svg_for(o, &in, r.F, robust ? rb.mask : NULL, title, sub);
        if (src == 0 && !o->json && !o->quiet)
            printf("Wrote          %s\n", o->svg);
        if (rc == 0)
            rc = src;
    }
    epi_cli_robust_free(&rb);
    free(err);
    epi_cli_input_free(&in);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        epi_cli_error("cannot write to standard output");
        return EPI_EXIT_OUTPUT;
    }
    return rc;
}
