/*
 * The homography x2 ~ H x1 at one correspondence, for the two places that
 * fit one: the planar-scene test of F estimation (src/fmat/homography.c,
 * in the kernels' frame) and the failure-mode diagnosis of reconstruction
 * (src/recon/homography.c, centred pixels over a common scale). With
 * homogeneous a = (x1, y1, w1) and b = (x2, y2, w2), b x (H a) = 0 has two
 * independent rows, the first two of the cross product:
 *     g1 = y2 (h3 . a) - w2 (h2 . a),   g2 = w2 (h1 . a) - x2 (h3 . a)
 * (h_i the rows of H). Their Sampson error is g^T (J J^T)^-1 g, J the
 * gradients of g with respect to (x1, y1, x2, y2).
 */
#include "kernels.h"

void epi__homography_rows(const double a[3], const double b[3], double rows[2][9])
{
    int k;
    for (k = 0; k < 3; k++) {
        rows[0][k] = 0.0;
        rows[0][3 + k] = -b[2] * a[k];
        rows[0][6 + k] = b[1] * a[k];
        rows[1][k] = b[2] * a[k];
        rows[1][3 + k] = 0.0;
        rows[1][6 + k] = -b[0] * a[k];
    }
}

void epi__homography_sampson_terms(const double H[9], const double a[3], const double b[3], double g[2],
                                   double C[3])
{
    const double p1 = H[0] * a[0] + H[1] * a[1] + H[2] * a[2];
    const double p2 = H[3] * a[0] + H[4] * a[1] + H[5] * a[2];
    const double p3 = H[6] * a[0] + H[7] * a[1] + H[8] * a[2];
    double j1[4], j2[4];
    int k;
    g[0] = -b[2] * p2 + b[1] * p3;
    g[1] = b[2] * p1 - b[0] * p3;
    j1[0] = -b[2] * H[3] + b[1] * H[6];
    j1[1] = -b[2] * H[4] + b[1] * H[7];
    j1[2] = 0.0;
    j1[3] = p3;
    j2[0] = b[2] * H[0] - b[0] * H[6];
    j2[1] = b[2] * H[1] - b[0] * H[7];
    j2[2] = -p3;
    j2[3] = 0.0;
    C[0] = C[1] = C[2] = 0.0;
    for (k = 0; k < 4; k++) {
        C[0] += j1[k] * j1[k];
        C[1] += j1[k] * j2[k];
        C[2] += j2[k] * j2[k];
    }
}
