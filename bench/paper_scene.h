/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The simulated scenes of 000 section 6: two planar grids meeting at an edge
 * (Fig. 3) and a grid on a sphere (Fig. 9), seen by two 600 x 600 px cameras
 * of focal length 1200 px, principal point at the frame centre, that look at
 * the scene from different angles. The grids fill most of both frames.
 * Public conventions: pixels, X2 = R X1 + t, x2^T F x1 = 0, F unit norm with
 * its largest entry positive.
 *
 * The papers give no coordinates, only the pictures: the layout here is ours
 * (grid spacing, angles and distance chosen so that every point is inside
 * both frames and the images look like Figs. 3 and 9).
 *
 * Header-only (static inline) so that bench/accuracy.c and the fast ctest
 * tests/check_accuracy.c use the same scenes.
 */
#ifndef EPI_BENCH_PAPER_SCENE_H
#define EPI_BENCH_PAPER_SCENE_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#define EPI_BENCH_SCENE_MAX 128

enum { EPI_BENCH_PLANES = 0, EPI_BENCH_SPHERE = 1 };

typedef struct epi_bench_pscene {
    size_t n;
    double x1[2 * EPI_BENCH_SCENE_MAX]; /* true projections, px */
    double x2[2 * EPI_BENCH_SCENE_MAX];
    double R[9], t[3]; /* X2 = R X1 + t, |t| = 1 */
    double F[9];       /* true F */
    double f, pp;      /* focal length and principal point (pp, pp), px */
} epi_bench_pscene;

/* World frame: x right, y down, z away from the cameras; the scene is
 * centred at the origin. A camera at distance dist, azimuth az and
 * elevation el (radians, elevation upwards) looks at the origin:
 * X_cam = Rc (X_world - C). */
static inline void epi_bench_camera(double dist, double az, double el, double Rc[9], double C[3])
{
    double z[3], x[3], y[3], nx;
    C[0] = dist * sin(az) * cos(el);
    C[1] = -dist * sin(el);
    C[2] = -dist * cos(az) * cos(el);
    z[0] = -C[0] / dist; z[1] = -C[1] / dist; z[2] = -C[2] / dist;
    /* x = N[down x z], y = z x x: x right, y down in the image */
    x[0] = 1.0 * z[2] - 0.0 * z[1];
    x[1] = 0.0 * z[0] - 0.0 * z[2];
    x[2] = 0.0 * z[1] - 1.0 * z[0];
    nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    x[0] /= nx; x[1] /= nx; x[2] /= nx;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    memcpy(Rc, x, 3 * sizeof(double));
    memcpy(Rc + 3, y, 3 * sizeof(double));
    memcpy(Rc + 6, z, 3 * sizeof(double));
}

static inline void epi_bench_to_camera(const double Rc[9], const double C[3], const double Xw[3], double Xc[3])
{
    int a;
    for (a = 0; a < 3; a++)
        Xc[a] = Rc[3 * a] * (Xw[0] - C[0]) + Rc[3 * a + 1] * (Xw[1] - C[1]) + Rc[3 * a + 2] * (Xw[2] - C[2]);
}

/** Build scene @p kind (EPI_BENCH_PLANES or EPI_BENCH_SPHERE). */
static inline void epi_bench_pscene_make(epi_bench_pscene *s, int kind)
{
    const double pi = 3.14159265358979323846, dist = 4.5;
    double R1[9], C1[3], R2[9], C2[3], Xw[EPI_BENCH_SCENE_MAX][3], tx[9], E[9], Ki[9], M[9], nrm, big = 0.0;
    size_t n = 0, i;
    int a, b, c, j, k;
    memset(s, 0, sizeof *s);
    s->f = 1200.0;
    s->pp = 300.0;
    if (kind == EPI_BENCH_PLANES) {
        /* two planes meeting at the vertical edge x = z = 0, which points
         * towards the cameras; each recedes at 30 degrees; 11 x 10 points */
        const double ca = cos(pi / 6.0), sa = sin(pi / 6.0);
        for (j = -5; j <= 5; j++)
            for (k = 0; k < 10; k++) {
                double sdist = 0.2 * j;
                Xw[n][0] = sdist * ca;
                Xw[n][1] = -0.9 + 0.2 * k;
                Xw[n][2] = fabs(sdist) * sa;
                n++;
            }
    } else {
        /* the half of a unit sphere that faces the cameras, a 9 x 9 grid in
         * longitude (-60..60 deg) and latitude (-50..50 deg) */
        for (j = -4; j <= 4; j++)
            for (k = -4; k <= 4; k++) {
                double lon = j * pi / 12.0, lat = k * 12.5 * pi / 180.0;
                Xw[n][0] = sin(lon) * cos(lat);
                Xw[n][1] = sin(lat);
                Xw[n][2] = -cos(lon) * cos(lat);
                n++;
            }
    }
    s->n = n;
    /* camera 1 from the left and a little above, camera 2 from the right */
    epi_bench_camera(dist, -10.0 * pi / 180.0, 2.0 * pi / 180.0, R1, C1);
    epi_bench_camera(dist, 12.0 * pi / 180.0, -3.0 * pi / 180.0, R2, C2);
    for (i = 0; i < n; i++) {
        double X1[3], X2[3];
        epi_bench_to_camera(R1, C1, Xw[i], X1);
        epi_bench_to_camera(R2, C2, Xw[i], X2);
        s->x1[2 * i] = s->pp + s->f * X1[0] / X1[2];
        s->x1[2 * i + 1] = s->pp + s->f * X1[1] / X1[2];
        s->x2[2 * i] = s->pp + s->f * X2[0] / X2[2];
        s->x2[2 * i + 1] = s->pp + s->f * X2[1] / X2[2];
    }
    /* X2 = R2 (Xw - C2) = R2 R1^T X1 + R2 (C1 - C2) */
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += R2[3 * a + c] * R1[3 * b + c];
            s->R[3 * a + b] = acc;
        }
    for (a = 0; a < 3; a++)
        s->t[a] = R2[3 * a] * (C1[0] - C2[0]) + R2[3 * a + 1] * (C1[1] - C2[1]) + R2[3 * a + 2] * (C1[2] - C2[2]);
    nrm = sqrt(s->t[0] * s->t[0] + s->t[1] * s->t[1] + s->t[2] * s->t[2]);
    for (a = 0; a < 3; a++)
        s->t[a] /= nrm;
    /* F = K^-T [t]x R K^-1 */
    memset(tx, 0, sizeof tx);
    tx[1] = -s->t[2]; tx[2] = s->t[1]; tx[3] = s->t[2]; tx[5] = -s->t[0]; tx[6] = -s->t[1]; tx[7] = s->t[0];
    memset(Ki, 0, sizeof Ki);
    Ki[0] = Ki[4] = 1.0 / s->f;
    Ki[2] = Ki[5] = -s->pp / s->f;
    Ki[8] = 1.0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += tx[3 * a + c] * s->R[3 * c + b];
            E[3 * a + b] = acc;
        }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += E[3 * a + c] * Ki[3 * c + b];
            M[3 * a + b] = acc;
        }
    nrm = 0.0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += Ki[3 * c + a] * M[3 * c + b];
            s->F[3 * a + b] = acc;
            nrm += acc * acc;
        }
    nrm = sqrt(nrm);
    for (a = 0; a < 9; a++) {
        s->F[a] /= nrm;
        if (fabs(s->F[a]) > fabs(big))
            big = s->F[a];
    }
    if (big < 0.0)
        for (a = 0; a < 9; a++)
            s->F[a] = -s->F[a];
}

/** Bounding box of the points of image @p img (1 or 2): lo[2], hi[2]. */
static inline void epi_bench_pscene_bbox(const epi_bench_pscene *s, int img, double lo[2], double hi[2])
{
    const double *x = img == 1 ? s->x1 : s->x2;
    size_t i;
    lo[0] = lo[1] = HUGE_VAL;
    hi[0] = hi[1] = -HUGE_VAL;
    for (i = 0; i < s->n; i++) {
        int a;
        for (a = 0; a < 2; a++) {
            if (x[2 * i + a] < lo[a])
                lo[a] = x[2 * i + a];
            if (x[2 * i + a] > hi[a])
                hi[a] = x[2 * i + a];
        }
    }
}

#endif /* EPI_BENCH_PAPER_SCENE_H */
