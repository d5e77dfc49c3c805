/*
 * The estimators of 000 (Kanatani & Sugaya 2008), in the papers'
 * representation (kernels.h). Each works on a unit 9-vector u in place:
 * iterative ones start from the u they are given. None of them allocates;
 * only the Gold Standard needs per-point state, which its caller provides.
 */
#ifndef EPI_FMAT_METHODS_H
#define EPI_FMAT_METHODS_H

#include "../kernels/kernels.h"

typedef struct epi__opts {
    int max_iter;   /* iteration limit of every loop */
    double tol;     /* convergence threshold on |u' - u| */
    int solver;     /* enum epi_fmat_solver */
} epi__opts;

typedef struct epi__iterinfo {
    int iterations; /* of the last loop run */
    int converged;  /* 1 or 0 */
} epi__iterinfo;

/* Closed-form initial values (unconstrained): LS, eqs. (39)-(40), and Taubin. */
epi_status epi__fmat_taubin(epi__msg *msg, const epi__data *d, double u[9]);  /* eqs. (41)-(46) */
/** LS also tests the rank of the data: EPI_E_DEGENERATE when they leave F
 *  undetermined. ls_eval_out (may be NULL) receives the 9 eigenvalues of
 *  M_LS / (n f0^4), ascending. */
epi_status epi__fmat_ls_checked(epi__msg *msg, const epi__data *d, double u[9], double ls_eval_out[9]);

/* Homography test (homography.c): planar scene or pure rotation. */
int epi__fmat_homography_screen(const double ls_eval[9]);
epi_status epi__fmat_homography_residual(const epi__data *d, double *J_H);
int epi__fmat_prefers_homography(double J_F, double J_H, size_t n);

/* Unconstrained ML (section 3.2). */
epi_status epi__fmat_fns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_heiv(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_pgn(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
/** The solver chosen by o->solver. */
epi_status epi__fmat_ml(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);

/* A posteriori rank correction (section 3.1). */
epi_status epi__fmat_svd_correct(epi__msg *msg, double u[9]);
epi_status epi__fmat_optimal_correct(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                     epi__iterinfo *it);

/* Internal and external access (sections 4, 5). */
epi_status epi__fmat_lm7(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_cfns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_efns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);

/** Gold Standard (section 7): EFNS-based bundle adjustment. @p d->tilde must
 *  be NULL; @p tilde is 4n doubles of scratch that receives the final
 *  corrections. *E_out: reprojection error (eq. 71) in px^2;
 *  *method_out: EPI_FMAT_METHOD_GOLD_STANDARD, or the fallback used. */
epi_status epi__fmat_gold_standard(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                   epi__iterinfo *it, double *tilde, double *E_out, int *method_out);

/** |a - b| after flipping b to the sign of a. */
double epi__u_distance(const double a[9], const double b[9]);
/** Flip u to the hemisphere of ref. */
void epi__u_align(double u[9], const double ref[9]);

#endif /* EPI_FMAT_METHODS_H */
