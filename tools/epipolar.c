/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar - command-line front end of libepipolar: estimate a fundamental
 * matrix, reconstruct two views, or run the built-in demo. Uses only the
 * public API (epipolar.h). The manual page is tools/epipolar.1.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Which subcommands accept an option. */
enum { C_F = 1, C_R = 2, C_D = 4, C_ALL = 7 };

typedef struct epi_cli_optdef {
    const char *name;
    int takes_value;
    int commands;
} epi_cli_optdef;

static const epi_cli_optdef epi_cli_optdefs[] = {
    { "method", 1, C_F | C_R },
    { "init", 1, C_F },
    { "solver", 1, C_F },
    { "f0", 1, C_F },
    { "max-iter", 1, C_F | C_R },
    { "tol", 1, C_F | C_R },
    { "no-homography-check", 0, C_F },
    { "robust", 1, C_F | C_R },
    { "threshold", 1, C_F | C_R },
    { "confidence", 1, C_F | C_R },
    { "max-trials", 1, C_F | C_R },
    { "no-degeneracy-check", 0, C_F | C_R },
    { "inliers", 1, C_F | C_R },
    { "vgg", 1, C_F | C_R },
    { "views", 1, C_F | C_R },
    { "principal-point", 1, C_R },
    { "image-size", 1, C_F | C_R },
    { "focal", 1, C_R },
    { "focal-method", 1, C_R },
    { "K1", 1, C_R },
    { "K2", 1, C_R },
    { "baseline", 1, C_R },
    { "focal-sd-warn", 1, C_R },
    { "focal-prior", 1, C_R },
    { "robust-focal", 1, C_R },
    { "sigma", 1, C_D },
    { "seed", 1, C_ALL },
    { "trials", 1, C_D },
    { "outliers", 1, C_D },
    { "json", 0, C_ALL },
    { "per-point", 0, C_F | C_R },
    { "ply", 1, C_R | C_D },
    { "svg", 1, C_ALL },
    { "image1", 1, C_F | C_R },
    { "image2", 1, C_F | C_R },
    { "svg-lines", 1, C_ALL },
    { "embed-images", 0, C_F | C_R },
    { "quiet", 0, C_ALL },
};

/* ---------------------------------------------------------------- value parsers */

static int epi_cli_parse_double(const char *s, double *v)
{
    char *end;
    double x;
    if (s == NULL || *s == '\0')
        return -1;
    errno = 0;
    x = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(x))
        return -1;
    *v = x;
    return 0;
}

/* "a,b,..." (or with 'x' for sizes) into up to cap doubles. @return count or -1. */
static int epi_cli_parse_list(const char *s, char sep2, double *v, int cap)
{
    char buf[256], *p, *tok;
    int k = 0;
    if (s == NULL || strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    p = buf;
    for (;;) {
        char *q = p;
        while (*q && *q != ',' && *q != sep2)
            q++;
        tok = p;
        if (k >= cap)
            return -1;
        if (*q == '\0') {
            if (epi_cli_parse_double(tok, &v[k++]) < 0)
                return -1;
            return k;
        }
        *q = '\0';
        if (epi_cli_parse_double(tok, &v[k++]) < 0)
            return -1;
        p = q + 1;
    }
}

static int epi_cli_parse_int(const char *s, long lo, long hi, long *v)
{
    double d;
    if (epi_cli_parse_double(s, &d) < 0 || d != floor(d) || d < (double)lo || d > (double)hi)
        return -1;
    *v = (long)d;
    return 0;
}

static int epi_cli_bad_value(const char *opt, const char *val, const char *want)
{
    epi_cli_error("--%s '%s': %s", opt, val, want);
    return EPI_EXIT_USAGE;
}

/* A parameter of robust estimation: a number, then the library's own range
 * check (epi_fmat_param_bounds), so that the message gives its bounds. */
static int epi_cli_set_robust(const char *name, const char *val, epi_fmat_param p, double *out)
{
    char opt[80];
    double v;
    if (epi_cli_parse_double(val, &v) < 0)
        return epi_cli_bad_value(name, val, "expected a number");
    snprintf(opt, sizeof opt, "--%s", name);
    if (epi_cli_check_fmat_param(opt, p, v) != 0)
        return EPI_EXIT_USAGE;
    *out = v;
    return 0;
}

/* Apply one option of command cmd. @return 0 or an exit code. */
static int epi_cli_set(epi_cli_opts *o, int cmd, const char *name, const char *val)
{
    double v[4];
    long l;
    int k;
    if (strcmp(name, "method") == 0) {
        if ((o->method = epi_cli_method_parse(val)) < 0)
            return epi_cli_bad_value(name, val,
                                     "expected ls, taubin, ml-svd, ml-optimal, lm7, cfns, efns, hybrid or gold-standard");
    } else if (strcmp(name, "init") == 0) {
        if ((o->init = epi_cli_init_parse(val)) < 0)
            return epi_cli_bad_value(name, val, "expected ls, taubin or ml-optimal");
    } else if (strcmp(name, "solver") == 0) {
        if ((o->solver = epi_cli_solver_parse(val)) < 0)
            return epi_cli_bad_value(name, val, "expected fns, heiv or pgn");
    } else if (strcmp(name, "f0") == 0) {
        if (epi_cli_parse_double(val, &o->f0) < 0 || o->f0 < 0)
            return epi_cli_bad_value(name, val, "expected a number >= 0 (0 = automatic)");
    } else if (strcmp(name, "max-iter") == 0) {
        if (epi_cli_parse_int(val, 1, 1000000000L, &l) < 0)
            return epi_cli_bad_value(name, val, "expected a positive integer");
        o->max_iter = (double)l;
    } else if (strcmp(name, "tol") == 0) {
        if (epi_cli_parse_double(val, &o->tol) < 0 || !(o->tol > 0))
            return epi_cli_bad_value(name, val, "expected a positive number");
    } else if (strcmp(name, "no-homography-check") == 0) {
        o->homography_check = 0;
    } else if (strcmp(name, "robust") == 0) {
        if ((o->robust = epi_cli_robust_parse(val)) < 0)
            return epi_cli_bad_value(name, val, "expected none, ransac, msac, lmeds or lo-ransac");
    } else if (strcmp(name, "threshold") == 0) {
        return epi_cli_set_robust(name, val, EPI_FMAT_ROBUST_THRESHOLD, &o->threshold);
    } else if (strcmp(name, "confidence") == 0) {
        return epi_cli_set_robust(name, val, EPI_FMAT_ROBUST_CONFIDENCE, &o->confidence);
    } else if (strcmp(name, "max-trials") == 0) {
        return epi_cli_set_robust(name, val, EPI_FMAT_ROBUST_MAX_TRIALS, &o->max_trials);
    } else if (strcmp(name, "no-degeneracy-check") == 0) {
        o->degeneracy_check = 0;
    } else if (strcmp(name, "inliers") == 0) {
        o->inliers = val;
    } else if (strcmp(name, "seed") == 0 && cmd != C_D) {
        /* the seed of robust sampling; demo's --seed (below) is that of its noise */
        return epi_cli_set_robust(name, val, EPI_FMAT_SEED, &o->fmat_seed);
    } else if (strcmp(name, "vgg") == 0) {
        o->vgg_dir = val;
    } else if (strcmp(name, "views") == 0) {
        if (epi_cli_parse_list(val, ',', v, 2) != 2 || v[0] != floor(v[0]) || v[1] != floor(v[1]) || v[0] < 0 ||
            v[1] < 0 || v[0] > 9999 || v[1] > 9999 || v[0] == v[1])
            return epi_cli_bad_value(name, val, "expected two different 0-based view numbers I,J");
        o->view_i = (int)v[0];
        o->view_j = (int)v[1];
        o->have_views = 1;
    } else if (strcmp(name, "principal-point") == 0) {
        k = epi_cli_parse_list(val, ',', v, 4);
        if (k != 2 && k != 4)
            return epi_cli_bad_value(name, val, "expected CX,CY or CX1,CY1,CX2,CY2 in pixels");
        memcpy(o->pp, v, (size_t)k * sizeof(double));
        if (k == 2) {
            o->pp[2] = v[0];
            o->pp[3] = v[1];
        }
        o->n_pp = k / 2;
    } else if (strcmp(name, "image-size") == 0) {
        k = epi_cli_parse_list(val, 'x', v, 4);
        if ((k != 2 && k != 4) || !(v[0] > 0 && v[1] > 0) || (k == 4 && !(v[2] > 0 && v[3] > 0)))
            return epi_cli_bad_value(name, val, "expected WxH or W1xH1,W2xH2 in pixels");
        memcpy(o->size, v, (size_t)k * sizeof(double));
        if (k == 2) {
            o->size[2] = v[0];
            o->size[3] = v[1];
        }
        o->n_size = k / 2;
    } else if (strcmp(name, "focal") == 0) {
        k = epi_cli_parse_list(val, ',', v, 2);
        if (k < 1 || !(v[0] > 0) || (k == 2 && !(v[1] > 0)))
            return epi_cli_bad_value(name, val, "expected F or F1,F2 in pixels (positive)");
        o->focal[0] = v[0];
        o->focal[1] = k == 2 ? v[1] : v[0];
        o->n_focal = k;
    } else if (strcmp(name, "K1") == 0 || strcmp(name, "K2") == 0) {
        char why[300];
        int w = name[1] - '1';
        if (epi_cli_camera_parse(val, o->K + 9 * w, why, sizeof why) < 0)
            return epi_cli_bad_value(name, val, why);
        o->has_K[w] = 1;
    } else if (strcmp(name, "focal-method") == 0) {
        if ((o->focal_method = epi_cli_focal_parse(val)) < 0)
            return epi_cli_bad_value(name, val, "expected auto, free, equalised, fixed or known");
    } else if (strcmp(name, "baseline") == 0) {
        if (epi_cli_parse_double(val, &o->baseline) < 0 || !(o->baseline > 0))
            return epi_cli_bad_value(name, val, "expected a positive length");
    } else if (strcmp(name, "focal-prior") == 0) {
        double p[5];
        k = epi_cli_parse_list(val, ',', p, 5);
        if ((k != 2 && k != 4) || !(p[0] > 0) || !(p[1] >= 0) || (k == 4 && (!(p[2] > 0) || !(p[3] >= 0))))
            return epi_cli_bad_value(name, val, "expected F,SD or F1,SD1,F2,SD2 in pixels (F > 0, SD >= 0)");
        o->prior[0] = p[0];
        o->prior[1] = p[1];
        o->prior[2] = k == 4 ? p[2] : p[0];
        o->prior[3] = k == 4 ? p[3] : p[1];
        o->n_prior = k;
    } else if (strcmp(name, "robust-focal") == 0) {
        char why[400];
        const char *reason;
        int key;
        if (epi_cli_param_option("epi_recon", "robust_focal", val, &key, &o->robust_focal, why, sizeof why) < 0) {
            reason = strstr(why, ": "); /* the library's text without its "--option: " */
            return epi_cli_bad_value(name, val, reason != NULL ? reason + 2 : why);
        }
    } else if (strcmp(name, "focal-sd-warn") == 0) {
        if (epi_cli_parse_double(val, &o->focal_sd_warn) < 0 || !(o->focal_sd_warn > 0))
            return epi_cli_bad_value(name, val, "expected a positive ratio");
    } else if (strcmp(name, "sigma") == 0) {
        if (epi_cli_parse_double(val, &o->sigma) < 0 || !(o->sigma > 0) || o->sigma > 50)
            return epi_cli_bad_value(name, val, "expected a noise level in (0, 50] px");
    } else if (strcmp(name, "seed") == 0) {
        if (epi_cli_parse_int(val, 0, 2147483647L, &l) < 0)
            return epi_cli_bad_value(name, val, "expected an integer in 0..2147483647");
        o->seed = (unsigned long)l;
    } else if (strcmp(name, "trials") == 0) {
        if (epi_cli_parse_int(val, 0, 100000L, &l) < 0)
            return epi_cli_bad_value(name, val, "expected an integer in 0..100000");
        o->trials = (int)l;
    } else if (strcmp(name, "outliers") == 0) {
        /* beyond 60% every trial needs tens of thousands of samples: minutes for the table */
        if (epi_cli_parse_double(val, &o->outliers) < 0 || o->outliers < 0 || o->outliers > 0.6)
            return epi_cli_bad_value(name, val, "expected a fraction in [0, 0.6]");
    } else if (strcmp(name, "json") == 0) {
        o->json = 1;
    } else if (strcmp(name, "per-point") == 0) {
        o->per_point = 1;
    } else if (strcmp(name, "ply") == 0) {
        o->ply = val;
    } else if (strcmp(name, "svg") == 0) {
        o->svg = val;
    } else if (strcmp(name, "image1") == 0) {
        o->image1 = val;
    } else if (strcmp(name, "image2") == 0) {
        o->image2 = val;
    } else if (strcmp(name, "svg-lines") == 0) {
        if (epi_cli_parse_int(val, 0, 1000000L, &l) < 0)
            return epi_cli_bad_value(name, val, "expected an integer >= 0 (0 = all)");
        o->svg_lines = (int)l;
    } else if (strcmp(name, "embed-images") == 0) {
        o->embed_images = 1;
    } else if (strcmp(name, "quiet") == 0) {
        o->quiet = 1;
    }
    return 0;
}

static void epi_cli_defaults(epi_cli_opts *o)
{
    memset(o, 0, sizeof *o);
    o->method = o->init = o->solver = o->focal_method = -1;
    o->robust_focal = -1.0;
    o->f0 = o->max_iter = o->tol = o->focal_sd_warn = -1.0;
    o->homography_check = -1;
    o->robust = o->degeneracy_check = -1;
    o->threshold = o->confidence = o->max_trials = o->fmat_seed = -1.0;
    o->sigma = 1.0;
    o->seed = 2008;
    o->trials = 300;
    o->svg_lines = -1;
}

static int epi_cli_print(const char *text)
{
    fputs(text, stdout);
    return fflush(stdout) == 0 && !ferror(stdout) ? EPI_EXIT_OK : EPI_EXIT_OUTPUT;
}

int main(int argc, char **argv)
{
    epi_cli_opts o;
    int cmd, i, only_positional = 0, rc;
    const char *help;
    epi_cli_defaults(&o);
    if (argc < 2) {
        fputs(epi_cli_usage, stderr);
        fputs("Run 'epipolar --help' for more.\n", stderr);
        return EPI_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        if (argc > 2 && strcmp(argv[1], "help") == 0) {
            if (strcmp(argv[2], "fundamental") == 0)
                return epi_cli_print(epi_cli_help_fundamental);
            if (strcmp(argv[2], "reconstruct") == 0)
                return epi_cli_print(epi_cli_help_reconstruct);
            if (strcmp(argv[2], "demo") == 0)
                return epi_cli_print(epi_cli_help_demo);
        }
        fputs(epi_cli_usage, stdout);
        fputc('\n', stdout);
        return epi_cli_print(epi_cli_help_main);
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("epipolar %d.%d.%d (libepipolar %s)\n", EPI_VERSION_MAJOR, EPI_VERSION_MINOR, EPI_VERSION_PATCH,
               epi_version_string());
        return epi_cli_print("Kanatani-Sugaya fundamental matrix and two-view reconstruction.\n");
    }
    if (strcmp(argv[1], "colmap-verify") == 0)
        return epi_cli_colmap_verify(argc - 2, argv + 2);
    if (strcmp(argv[1], "essential") == 0)
        return epi_cli_essential(argc - 1, argv + 1);
    if (strcmp(argv[1], "homography") == 0)
        return epi_cli_homography(argc - 1, argv + 1);
    if (strcmp(argv[1], "params") == 0)
        return epi_cli_params(argc, argv);
    if (strcmp(argv[1], "fundamental") == 0) {
        cmd = C_F;
        help = epi_cli_help_fundamental;
    } else if (strcmp(argv[1], "reconstruct") == 0) {
        cmd = C_R;
        help = epi_cli_help_reconstruct;
    } else if (strcmp(argv[1], "demo") == 0) {
        cmd = C_D;
        help = epi_cli_help_demo;
    } else {
        static const char *const commands[] = { "fundamental", "reconstruct", "demo",       "params",
                                                "colmap-verify", "essential", "homography" };
        const char *near = epi_cli_closest(argv[1], commands, sizeof commands / sizeof commands[0]);
        if (near != NULL)
            epi_cli_error("unknown command '%s'; did you mean '%s'?", argv[1], near);
        else
            epi_cli_error("unknown command '%s' (expected fundamental, reconstruct or demo)", argv[1]);
        fputs(epi_cli_usage, stderr);
        return EPI_EXIT_USAGE;
    }
    for (i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!only_positional && (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0))
            return epi_cli_print(help);
    }
    for (i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!only_positional && strcmp(a, "--") == 0) {
            only_positional = 1;
        } else if (!only_positional && a[0] == '-' && a[1] == '-') {
            char name[64];
            const char *eq = strchr(a + 2, '='), *val = NULL;
            size_t len = eq ? (size_t)(eq - a - 2) : strlen(a + 2), k;
            const epi_cli_optdef *d = NULL;
            if (len >= sizeof name) {
                epi_cli_error("unknown option '%s'", a);
                return EPI_EXIT_USAGE;
            }
            memcpy(name, a + 2, len);
            name[len] = '\0';
            for (k = 0; k < sizeof epi_cli_optdefs / sizeof epi_cli_optdefs[0]; k++)
                if (strcmp(epi_cli_optdefs[k].name, name) == 0)
                    d = &epi_cli_optdefs[k];
            if (d == NULL) {
                const char *names[sizeof epi_cli_optdefs / sizeof epi_cli_optdefs[0]];
                const char *near;
                size_t m = 0;
                for (k = 0; k < sizeof epi_cli_optdefs / sizeof epi_cli_optdefs[0]; k++)
                    if (epi_cli_optdefs[k].commands & cmd)
                        names[m++] = epi_cli_optdefs[k].name;
                near = epi_cli_closest(name, names, m);
                if (near != NULL)
                    epi_cli_error("unknown option '--%s'; did you mean '--%s'? (see 'epipolar %s --help')", name,
                                  near, argv[1]);
                else
                    epi_cli_error("unknown option '--%s'; see 'epipolar %s --help'", name, argv[1]);
                return EPI_EXIT_USAGE;
            }
            if (!(d->commands & cmd)) {
                epi_cli_error("option '--%s' does not apply to '%s'", name, argv[1]);
                return EPI_EXIT_USAGE;
            }
            if (d->takes_value) {
                if (eq)
                    val = eq + 1;
                else if (i + 1 < argc)
                    val = argv[++i];
                else {
                    epi_cli_error("option '--%s' needs a value", name);
                    return EPI_EXIT_USAGE;
                }
            } else if (eq) {
                epi_cli_error("option '--%s' takes no value", name);
                return EPI_EXIT_USAGE;
            }
            rc = epi_cli_set(&o, cmd, name, val);
            if (rc != 0)
                return rc;
        } else if (!only_positional && a[0] == '-' && a[1] != '\0') {
            epi_cli_error("unknown option '%s'; options are spelt --name", a);
            return EPI_EXIT_USAGE;
        } else {
            if (cmd == C_D) {
                epi_cli_error("'demo' takes no input file ('%s')", a);
                return EPI_EXIT_USAGE;
            }
            if (o.file != NULL) {
                epi_cli_error("more than one input file ('%s' and '%s')", o.file, a);
                return EPI_EXIT_USAGE;
            }
            o.file = a;
        }
    }
    /* the parameters of robust estimation mean nothing without it: say so
     * rather than ignore them */
    if (cmd != C_D && o.robust <= 0) {
        const char *lonely = o.threshold >= 0       ? "--threshold"
                             : o.confidence >= 0    ? "--confidence"
                             : o.max_trials >= 0    ? "--max-trials"
                             : o.fmat_seed >= 0     ? "--seed"
                             : o.degeneracy_check == 0 ? "--no-degeneracy-check"
                                                       : NULL;
        if (lonely != NULL) {
            epi_cli_error("%s applies to robust estimation only: add --robust ransac, msac, lmeds or lo-ransac",
                          lonely);
            return EPI_EXIT_USAGE;
        }
    }
    if (cmd == C_F)
        rc = epi_cli_fundamental(&o);
    else if (cmd == C_R)
        rc = epi_cli_reconstruct(&o);
    else
        rc = epi_cli_demo(&o);
    epi_cli_progress_stop();
    return rc;
}
