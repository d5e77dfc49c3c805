/* SPDX-License-Identifier: BSD-3-Clause */
/* Ground truth of the VGG sets (vgg_truth.h). */
#include <math.h>
#include <string.h>

#include "vgg_truth.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }


/* P (3x4, row-major) = lambda K [R | t], K upper triangular with positive
 * diagonal and K33 = 1, the sign of lambda chosen so that the world point
 * Xw has positive depth. RQ by Gram-Schmidt on the rows from the bottom.
 * @return 0, or -1 if R is not a proper rotation. */
int gt_from_P(const double P[12], int mirror, const double Xw[3], gt_cam *c)
{
    double M[9], p4[3], lam, w, r1[3], r2[3], r3[3], det, X[3];
    int i;
    for (i = 0; i < 3; i++) {
        M[3 * i] = P[4 * i]; M[3 * i + 1] = P[4 * i + 1]; M[3 * i + 2] = P[4 * i + 2];
        p4[i] = P[4 * i + 3];
        X[i] = mirror ? -Xw[i] : Xw[i];
    }
    if (mirror)
        for (i = 0; i < 9; i++)
            M[i] = -M[i];
    w = dot3(M + 6, X) + p4[2];
    lam = sqrt(dot3(M + 6, M + 6)) * (w > 0 ? 1 : -1);
    for (i = 0; i < 9; i++)
        M[i] /= lam;
    for (i = 0; i < 3; i++)
        p4[i] /= lam;
    memset(c->K, 0, sizeof c->K);
    c->K[8] = 1;
    for (i = 0; i < 3; i++)
        r3[i] = M[6 + i];
    c->K[5] = dot3(M + 3, r3);
    for (i = 0; i < 3; i++)
        r2[i] = M[3 + i] - c->K[5] * r3[i];
    c->K[4] = sqrt(dot3(r2, r2));
    for (i = 0; i < 3; i++)
        r2[i] /= c->K[4];
    c->K[2] = dot3(M, r3);
    c->K[1] = dot3(M, r2);
    for (i = 0; i < 3; i++)
        r1[i] = M[i] - c->K[2] * r3[i] - c->K[1] * r2[i];
    c->K[0] = sqrt(dot3(r1, r1));
    for (i = 0; i < 3; i++) {
        r1[i] /= c->K[0];
        c->R[i] = r1[i]; c->R[3 + i] = r2[i]; c->R[6 + i] = r3[i];
    }
    c->t[2] = p4[2];
    c->t[1] = (p4[1] - c->K[5] * c->t[2]) / c->K[4];
    c->t[0] = (p4[0] - c->K[1] * c->t[1] - c->K[2] * c->t[2]) / c->K[0];
    det = r1[0] * (r2[1] * r3[2] - r2[2] * r3[1]) - r1[1] * (r2[0] * r3[2] - r2[2] * r3[0]) +
          r1[2] * (r2[0] * r3[1] - r2[1] * r3[0]);
    return det > 0 ? 0 : -1;
}

double gt_focal(const gt_cam *c) { return sqrt(c->K[0] * c->K[4]); }

/* X2 = R X1 + t between the two ground-truth cameras, |t| = 1 */
void gt_relative(const gt_cam *a, const gt_cam *b, double R[9], double t[3])
{
    int i, j, k;
    double n;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++)
                s += b->R[3 * i + k] * a->R[3 * j + k];
            R[3 * i + j] = s;
        }
    for (i = 0; i < 3; i++)
        t[i] = b->t[i] - dot3(R + 3 * i, a->t);
    n = sqrt(dot3(t, t));
    for (i = 0; i < 3; i++)
        t[i] /= n;
}

/* map image points to the ideal camera of the same focal length */
void to_ideal(const gt_cam *c, double *x, size_t n)
{
    double f = gt_focal(c);
    size_t i;
    for (i = 0; i < n; i++) {
        double yn = (x[2 * i + 1] - c->K[5]) / c->K[4];
        double xn = (x[2 * i] - c->K[2] - c->K[1] * yn) / c->K[0];
        x[2 * i] = c->K[2] + f * xn;
        x[2 * i + 1] = c->K[5] + f * yn;
    }
}

