/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Internals of the epipolar command-line tool (not installed). The tool
 * uses only the public API of libepipolar (epipolar.h) and the C library.
 */
#ifndef EPI_CLI_H
#define EPI_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "epipolar.h"

/* Exit codes; the manual page (tools/epipolar.1) lists the same. */
enum {
    EPI_EXIT_OK = 0,      /* success, possibly with warnings (reported) */
    EPI_EXIT_FAILED = 1,  /* the computation failed (the library's status says why) */
    EPI_EXIT_USAGE = 2,   /* bad command line */
    EPI_EXIT_INPUT = 3,   /* input unreadable or malformed; nothing was computed */
    EPI_EXIT_OUTPUT = 4   /* an output file could not be written */
};

/* ---------------------------------------------------------------- options */

typedef struct epi_cli_opts {
    /* input */
    const char *file;     /* text file or "-" */
    const char *vgg_dir;  /* --vgg DIR */
    int view_i, view_j;   /* --views I,J */
    int have_views;
    /* fundamental matrix */
    int method;           /* enum epi_fmat_method, -1 = library default */
    int init;             /* enum epi_fmat_init, -1 = default */
    int solver;           /* enum epi_fmat_solver, -1 = default */
    double f0;            /* < 0: default */
    double max_iter;      /* < 0: default */
    double tol;           /* < 0: default */
    int homography_check; /* -1 default, 0 off */
    /* robust estimation (docs/robust.md); each < 0: not given, the library's default */
    int robust;           /* enum epi_fmat_robust */
    double threshold;     /* px, Sampson distance */
    double confidence;
    double max_trials;
    double fmat_seed;     /* --seed of fundamental and reconstruct (demo: seed) */
    int degeneracy_check; /* -1 default, 0 off */
    const char *inliers;  /* --inliers FILE: the mask, one "1"/"0" line per correspondence */
    /* reconstruction */
    int n_pp;             /* 0, 1 (both images) or 2 principal points given */
    double pp[4];         /* cx1, cy1, cx2, cy2 */
    int n_size;           /* 0, 1 or 2 image sizes given */
    double size[4];       /* w1, h1, w2, h2 */
    int n_focal;          /* 0, 1 or 2 known focal lengths */
    double focal[2];
    int focal_method;     /* enum epi_focal_method, -1 = default */
    int has_K[2];         /* --K1, --K2 given */
    double K[18];         /* K1, K2 row-major (--K1 alone: both images) */
    double baseline;      /* > 0: EPI_SCALE_BASELINE */
    double focal_sd_warn; /* < 0: default */
    int n_prior;          /* 0, 2 or 4 numbers of --focal-prior */
    double prior[4];      /* f1, sd1, f2, sd2, px (2 numbers: both cameras) */
    double robust_focal;  /* --robust-focal: enum epi_recon_robust_focal, -1 = unset */
    /* demo */
    double sigma;
    unsigned long seed;
    int trials;
    double outliers;      /* fraction of the correspondences made mismatches */
    /* outputs */
    int json;
    int per_point;        /* JSON: per-correspondence arrays too (--per-point) */
    const char *ply;
    const char *svg;
    const char *image1, *image2;
    int svg_lines;        /* epipolar lines drawn per image: -1 = automatic, 0 = all */
    int embed_images;     /* --embed-images: the photographs inside the SVG */
    int quiet;
} epi_cli_opts;

/* ---------------------------------------------------------------- input */

typedef struct epi_cli_input {
    size_t n;
    double *x1, *x2;     /* 2n each */
    char source[4200];   /* "FILE", "standard input" or "DIR views I,J" */
    int is_vgg;
    int has_P;           /* VGG camera matrices (ground truth) */
    double P1[12], P2[12];
    char image1[4200], image2[4200]; /* found next to VGG data ("" if none) */
} epi_cli_input;

/** Read the correspondences named by the options. Errors are printed to
 *  stderr (every malformed line with its number). @return 0 or an exit code. */
int epi_cli_load_input(const epi_cli_opts *o, epi_cli_input *in);
void epi_cli_input_free(epi_cli_input *in);

/* ---------------------------------------------------------------- names */

const char *epi_cli_method_name(int method);     /* the library's name: "efns", "gold_standard", ... */
const char *epi_cli_method_title(int method);    /* "EFNS", ... */
int epi_cli_method_parse(const char *s);         /* -1 if unknown */
const char *epi_cli_init_name(int init);
int epi_cli_init_parse(const char *s);
const char *epi_cli_solver_name(int solver);
int epi_cli_solver_parse(const char *s);
const char *epi_cli_robust_name(int r);          /* "lo_ransac", ... */
const char *epi_cli_robust_title(int r);         /* "LO-RANSAC", ... */
int epi_cli_robust_parse(const char *s);
const char *epi_cli_focal_name(int fm);
int epi_cli_focal_parse(const char *s);
/** 1 if a and b are equal ignoring case, with '_' and '-' the same ("ML_SVD" = "ml-svd"). */
int epi_cli_same(const char *a, const char *b);
/** What to do about status s, in plain words ("" if nothing to add). */
const char *epi_cli_status_advice(epi_status s);

/* ---------------------------------------------------------------- JSON */

typedef struct epi_json {
    FILE *f;
    int depth;
    int first[32];       /* no member written yet at this depth */
} epi_json;

void epi_json_begin(epi_json *j, FILE *f);       /* opens the top-level object */
void epi_json_end(epi_json *j);                  /* closes it, adds "\n" */
void epi_json_key(epi_json *j, const char *key); /* inside an object */
void epi_json_obj(epi_json *j, const char *key); /* key may be NULL inside arrays */
void epi_json_obj_end(epi_json *j);
void epi_json_arr(epi_json *j, const char *key);
void epi_json_arr_end(epi_json *j);
void epi_json_num(epi_json *j, const char *key, double v); /* non-finite -> null */
void epi_json_int(epi_json *j, const char *key, long v);
void epi_json_bool(epi_json *j, const char *key, int v);
void epi_json_str(epi_json *j, const char *key, const char *s); /* NULL -> null */
/** A library choice name in the command line's spelling ("gold_standard" -> "gold-standard"). */
void epi_json_name(epi_json *j, const char *key, const char *name);
void epi_json_null(epi_json *j, const char *key);
void epi_json_mat(epi_json *j, const char *key, const double *m, int rows, int cols);
void epi_json_vec(epi_json *j, const char *key, const double *v, size_t n);
void epi_json_status(epi_json *j, const char *key, epi_status s, const char *detail);
/** An array of 0/1 (mask[i] != 0), many to a line. */
void epi_json_mask(epi_json *j, const char *key, const unsigned char *mask, size_t n);

/* ---------------------------------------------------------------- geometry helpers */

void epi_cli_axis_angle(const double R[9], double axis_out[3], double *deg_out);
void epi_cli_rotation(const double axis[3], double rad, double R_out[9]);
double epi_cli_rotation_angle_between(const double Ra[9], const double Rb[9]); /* degrees */
double epi_cli_angle_between(const double a[3], const double b[3]);            /* degrees */
/** Distance of the unit-norm F from the true unit-norm F in the tangent
 *  space of the rank-2 unit sphere at the truth (the error whose RMS the
 *  KCR bound limits, eq. 70): sign aligned, components along F and along
 *  its cofactor removed. */
double epi_cli_fmat_error(const double F[9], const double F_true[9]);
double epi_cli_now(void); /* seconds, CLOCK_MONOTONIC */
/** P = K [R | t] (3x4, any scale and sign) into K (upper triangular,
 *  positive diagonal, K33 = 1), a rotation R and t. @return 0 or -1. */
int epi_cli_decompose_P(const double P[12], double K[9], double R[9], double t[3]);

/* ---------------------------------------------------------------- files */

/** Image size (width, height) read from a PNG or JPEG header.
 *  @return 0, or -1 if the file is not a PNG/JPEG we understand. */
int epi_cli_image_size(const char *path, double *w_out, double *h_out);
/** --K1 / --K2 value: "fx,fy,cx,cy[,skew]" or a file of the 9 entries of K.
 *  @return 0, or -1 with a message in err. (cameras.c) */
int epi_cli_camera_parse(const char *val, double K_out[9], char *err, size_t errlen);
/** Option conflicts of --K1/--K2. @return 0 or EPI_EXIT_USAGE (printed). */
int epi_cli_cameras_check(const epi_cli_opts *o);
/** With --K1: epi_recon_set_cameras (K2 = K1 without --K2) and the
 *  principal points of the cameras. @return 0 or EPI_EXIT_USAGE (printed). */
int epi_cli_cameras_apply(const epi_cli_opts *o, epi_recon *rec, double pp1_out[2], double pp2_out[2]);
/** "K1", "K2" of the JSON options, when given. */
void epi_cli_cameras_json(epi_json *j, const epi_cli_opts *o);

typedef struct epi_svg_data {
    size_t n;
    const double *x1, *x2;
    const double *F;        /* 9 */
    double size1[2], size2[2];
    const char *image1, *image2; /* NULL: draw the frames only */
    int embed_images;       /* 1: the images inside the SVG (base64 data URIs), 0: linked by path */
    int max_lines;          /* lines drawn per image; 0 = all */
    const unsigned char *inlier; /* n flags, or NULL (all inliers): outliers are drawn hollow, without lines */
    const char *title;
    const char *subtitle;
} epi_svg_data;

/** Write an epipolar-line plot of both images side by side.
 *  @return 0 or -1 (message printed). */
int epi_cli_write_svg(const char *path, const epi_svg_data *d);

/** Write the 3-D points and the two camera centres as ASCII PLY.
 *  front (optional, n) marks points in front of both cameras; index
 *  (optional, n) adds a vertex property input_index: the 0-based input
 *  correspondence of each point (-1 for the camera centres).
 *  @return 0 or -1 (message printed). */
int epi_cli_write_ply(const char *path, const double *X, size_t n, const int *front, const size_t *index,
                      const double R[9], const double t[3], const char *comment);

/* ---------------------------------------------------------------- demo scene */

typedef struct epi_demo_scene {
    size_t n;
    double X[3 * 256];   /* camera-1 coordinates */
    double x1[2 * 256], x2[2 * 256];
    double R[9], t[3];   /* X2 = R X1 + t, |t| = 1 */
    double f, pp[2], size[2];
    double F[9];         /* unit norm, x2^T F x1 = 0, largest entry positive */
} epi_demo_scene;

void epi_demo_scene_make(epi_demo_scene *s);
typedef struct epi_demo_rng {
    unsigned long long s;
} epi_demo_rng;
void epi_demo_rng_seed(epi_demo_rng *r, unsigned long seed);
double epi_demo_gauss(epi_demo_rng *r);
double epi_demo_uniform(epi_demo_rng *r); /* in (0, 1) */

/* ---------------------------------------------------------------- commands */

int epi_cli_fundamental(const epi_cli_opts *o);
int epi_cli_reconstruct(const epi_cli_opts *o);
int epi_cli_demo(const epi_cli_opts *o);
/** epipolar params [--markdown] (argv[1] is "params"). @return an exit code. */
int epi_cli_params(int argc, char **argv);
/** --OPTION VALUE of a handle ("epi_emat", "epi_hmat", ...) by the library's
 *  parameter table: OPTION is a parameter's name or that name without its
 *  "robust_" prefix; an ENUM value is a choice name. @return 0 (key and
 *  value written) or -1 with a message in err. (params.c) */
int epi_cli_param_option(const char *handle, const char *option, const char *value, int *key_out, double *value_out,
                         char *err, size_t errlen);
/** The parameters of one handle as `epipolar params` prints them (params.c). */
void epi_cli_params_print(const char *handle);
/** epipolar essential / homography (argv[0] is the command). @return an exit code. */
int epi_cli_essential(int argc, char **argv);
int epi_cli_homography(int argc, char **argv);
/** The usage lines and the main --help text (help.c). */
extern const char epi_cli_usage[];
extern const char epi_cli_help_main[];
/** The --help texts of fundamental, reconstruct and demo (help.c). */
extern const char epi_cli_help_fundamental[];
extern const char epi_cli_help_reconstruct[];
extern const char epi_cli_help_demo[];

/** Write the --svg plot for an input and its F (frames from --image-size,
 *  the images' own size, or the points' extent); inlier (NULL: all) marks
 *  the outliers of robust estimation. @return 0 or EPI_EXIT_OUTPUT. */
int epi_cli_svg_for(const epi_cli_opts *o, const epi_cli_input *in, const double F[9], const unsigned char *inlier,
                    const char *title, const char *subtitle);
/** Print a 3x3 matrix, one row per line, each line starting with indent. */
void epi_cli_print_mat(FILE *f, const char *indent, const double *m);

/* The reconstruction, as read back from an epi_recon handle. */
typedef struct epi_cli_recon_result {
    epi_status st;
    char detail[512];
    size_t n;
    double pp1[2], pp2[2];
    double focal_method, fmat_method; /* the handle's parameters */
    double F[9], R[9], t[3], axis[3], angle;
    double f1, f2, f1_sd, f2_sd, focal_used, E, n_front, scale, fmat_status, sigma, warnings, hres, J;
    double model; /* enum epi_recon_model (EPI_RECON_INFO_MODEL) */
    double t0, seconds;
    double *X;            /* 3n */
    double *err;          /* n, px^2 */
    unsigned char *front; /* n */
} epi_cli_recon_result;

struct epi_cli_robust;
/** Run the pipeline with the options' parameters; pp1/pp2 may be NULL (then
 *  the run fails with EPI_E_NO_PRINCIPAL_POINT). r->st holds the library's
 *  status. With rb non-NULL and --robust given, the handle's robust search
 *  runs first and rb gets its parameters and (on success) its results; the
 *  per-point arrays of r then hold n entries, NaN / 0 for the outliers.
 *  @return 0, or an exit code if the options are invalid. */
int epi_cli_recon_compute(const epi_cli_opts *o, const double *x1, const double *x2, size_t n, const double pp1[2],
                          const double pp2[2], epi_cli_recon_result *r, struct epi_cli_robust *rb);
void epi_cli_recon_result_free(epi_cli_recon_result *r);
/** The human-readable result block (focal lengths, R, t, errors, model;
 *  reconstruct_out.c). */
void epi_cli_recon_print(FILE *f, const epi_cli_recon_result *r);
/** "essential (known cameras)", ... for an enum epi_recon_model value. */
const char *epi_cli_model_name(int model);

/** Apply the fundamental-matrix options (robust ones included) to a handle.
 *  @return 0 or exit code. */
int epi_cli_apply_fmat_opts(epi_fmat *e, const epi_cli_opts *o);
/** Check a value against the library's range for parameter p; on failure
 *  print "OPT VALUE: why (allowed: lo to hi)". @return 0 or EPI_EXIT_USAGE. */
int epi_cli_check_fmat_param(const char *opt, epi_fmat_param p, double v);

/* Robust estimation as the tools report it: the parameters of the handle,
 * and after a successful estimate its results and inlier mask. */
typedef struct epi_cli_robust {
    int method;           /* enum epi_fmat_robust; NONE: the rest is unused */
    double threshold_param, confidence, max_trials, seed, degeneracy_check;
    int have_result;
    size_t n;
    double inliers, trials, score, threshold, degenerate_samples;
    int sample_size;      /* correspondences per sample: 7 (F), 5 (E) */
    int model_selected;   /* reconstruct: enum epi_recon_model GRIC chose, -1 without selection */
    unsigned char *mask;  /* n flags (owned) */
} epi_cli_robust;

/** Read the robust parameters of e (call before or after the estimate). */
void epi_cli_robust_params(const epi_fmat *e, epi_cli_robust *rb);
/** After a successful estimate of n correspondences: the results and the
 *  mask. @return 0 or EPI_EXIT_FAILED (message printed). */
int epi_cli_robust_results(const epi_fmat *e, size_t n, epi_cli_robust *rb);
void epi_cli_robust_free(epi_cli_robust *rb);
/* reconstruct --robust (reconstruct_robust.c): the reconstruction's own search. */
/** enum epi_recon_robust of an enum epi_fmat_robust value, -1 for LMedS. */
int epi_cli_recon_robust_method(int fmat_robust);
/** Usage errors of --robust in reconstruct. @return 0 or EPI_EXIT_USAGE (printed). */
int epi_cli_recon_robust_check(const epi_cli_opts *o);
/** The robust parameters of rec, reported under the name of fmat_robust. */
void epi_cli_recon_robust_params(const epi_recon *rec, int fmat_robust, epi_cli_robust *rb);
/** After a successful run on n correspondences: the search's results and
 *  the mask. @return 0 or EPI_EXIT_FAILED (message printed). */
int epi_cli_recon_robust_results(const epi_recon *rec, size_t n, epi_cli_robust *rb);
/** Keep the inliers' entries of r's per-point arrays, in input order;
 *  *index_out (owned): the input correspondence of each. @return 0 or EPI_EXIT_FAILED. */
int epi_cli_recon_keep_inliers(epi_cli_recon_result *r, const unsigned char *mask, size_t n, size_t **index_out);
/** "robust": {...} and "inlier_mask": [...] (nothing when robust is off). */
void epi_cli_robust_json(epi_json *j, const epi_cli_robust *rb, int per_point);
/** The text lines "Robust ..." (nothing when robust is off). */
void epi_cli_robust_print(FILE *f, const epi_cli_robust *rb, const char *uses);
/** After a failure with status st: what to do about it with robust estimation on. */
void epi_cli_robust_advice(FILE *f, const epi_cli_robust *rb, epi_status st);
/** Write the --inliers file: "1" or "0" per line (mask NULL: all "1").
 *  @return 0 or EPI_EXIT_OUTPUT (message printed). */
int epi_cli_write_mask(const char *path, const unsigned char *mask, size_t n);

/** Print "epipolar: " + message to stderr. */
/* progress.c: the progress line on stderr (a terminal only, not --quiet) */
void epi_cli_progress_start(int quiet, const char *what);
void epi_cli_progress_stage(const char *what);
void epi_cli_progress_stop(void);

void epi_cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/** The candidate closest to @p word (a typo of it), or NULL when none is
 *  close; '-' and '_' count as the same letter (suggest.c). */
const char *epi_cli_closest(const char *word, const char *const *candidates, size_t n);
void epi_cli_warn(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* ---------------------------------------------------------------- colmap-verify */

/** The colmap-verify command (colmap.c) on the arguments after its name;
 *  returns the exit code. Without SQLite at build time it says so. */
int epi_cli_colmap_verify(int argc, char **argv);

#endif
