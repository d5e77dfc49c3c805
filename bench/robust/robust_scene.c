/* SPDX-License-Identifier: BSD-3-Clause */
#include "robust_scene.h"
#include "synth.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void epi_rs_seed(epi_rs_rng *r, uint64_t seed) { r->s = seed ^ 0x6A09E667F3BCC909ull; }

static uint64_t epi_rs_next(epi_rs_rng *r)
{
    /* splitmix64 */
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double epi_rs_uniform(epi_rs_rng *r) { return (double)(epi_rs_next(r) >> 11) * (1.0 / 9007199254740992.0); }

double epi_rs_gauss(epi_rs_rng *r)
{
    double u1 = epi_rs_uniform(r), u2 = epi_rs_uniform(r);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

int epi_rs_alloc(epi_rs_data *d, size_t n)
{
    memset(d, 0, sizeof *d);
    d->n = n;
    d->x1 = (double *)malloc(8 * n * sizeof(double));
    d->is_inlier = (unsigned char *)malloc(n);
    if (d->x1 == NULL || d->is_inlier == NULL) {
        epi_rs_free(d);
        return -1;
    }
    d->x2 = d->x1 + 2 * n;
    d->t1 = d->x2 + 2 * n;
    d->t2 = d->t1 + 2 * n;
    return 0;
}

void epi_rs_free(epi_rs_data *d)
{
    free(d->x1);
    free(d->is_inlier);
    memset(d, 0, sizeof *d);
}

/* the fixed set-up: X2 = R X1 + t and F = K^-T [t]x R K^-1 */
static void epi_rs_setup(double R[9], double t[3], double F[9])
{
    const double w[3] = { 0.03, -0.28, 0.02 }, C2[3] = { 3.0, 0.2, 0.5 };
    const double f = 800.0, cx = 0.5 * (EPI_RS_WIDTH - 1.0), cy = 0.5 * (EPI_RS_HEIGHT - 1.0);
    double Ki[9] = { 1.0 / f, 0, -cx / f, 0, 1.0 / f, -cy / f, 0, 0, 1 }, E[9], tx[9], M[9], nrm = 0, big = 0;
    int a, b, c;
    epi_synth_rotation(w, R);
    for (a = 0; a < 3; a++)
        t[a] = -(R[3 * a] * C2[0] + R[3 * a + 1] * C2[1] + R[3 * a + 2] * C2[2]);
    memset(tx, 0, sizeof tx);
    tx[1] = -t[2]; tx[2] = t[1]; tx[3] = t[2]; tx[5] = -t[0]; tx[6] = -t[1]; tx[7] = t[0];
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            E[3 * a + b] = 0;
            for (c = 0; c < 3; c++)
                E[3 * a + b] += tx[3 * a + c] * R[3 * c + b];
        }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            M[3 * a + b] = 0;
            for (c = 0; c < 3; c++)
                M[3 * a + b] += E[3 * a + c] * Ki[3 * c + b];
        }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            F[3 * a + b] = 0;
            for (c = 0; c < 3; c++)
                F[3 * a + b] += Ki[3 * c + a] * M[3 * c + b];
            nrm += F[3 * a + b] * F[3 * a + b];
        }
    nrm = sqrt(nrm);
    for (a = 0; a < 9; a++) {
        F[a] /= nrm;
        if (fabs(F[a]) > fabs(big))
            big = F[a];
    }
    if (big < 0)
        for (a = 0; a < 9; a++)
            F[a] = -F[a];
}

static int epi_rs_project(const double R[9], const double t[3], const double X[3], double p1[2], double p2[2])
{
    const double f = 800.0, cx = 0.5 * (EPI_RS_WIDTH - 1.0), cy = 0.5 * (EPI_RS_HEIGHT - 1.0);
    double Y[3];
    int a;
    for (a = 0; a < 3; a++)
        Y[a] = R[3 * a] * X[0] + R[3 * a + 1] * X[1] + R[3 * a + 2] * X[2] + t[a];
    if (X[2] <= 0.1 || Y[2] <= 0.1)
        return 0;
    p1[0] = cx + f * X[0] / X[2];
    p1[1] = cy + f * X[1] / X[2];
    p2[0] = cx + f * Y[0] / Y[2];
    p2[1] = cy + f * Y[1] / Y[2];
    return p1[0] >= 0 && p1[0] <= EPI_RS_WIDTH - 1 && p1[1] >= 0 && p1[1] <= EPI_RS_HEIGHT - 1 && p2[0] >= 0 &&
           p2[0] <= EPI_RS_WIDTH - 1 && p2[1] >= 0 && p2[1] <= EPI_RS_HEIGHT - 1;
}

void epi_rs_make(epi_rs_data *d, double outlier_ratio, double sigma, double plane_fraction, epi_rs_rng *r)
{
    double R[9], t[3];
    size_t n = d->n, n_out = (size_t)floor(outlier_ratio * (double)n + 0.5), i, k;
    size_t n_plane;
    if (n_out > n)
        n_out = n;
    d->n_in = n - n_out;
    n_plane = (size_t)floor(plane_fraction * (double)d->n_in + 0.5);
    epi_rs_setup(R, t, d->F);
    /* random labels: a partial Fisher-Yates shuffle of the positions */
    for (i = 0; i < n; i++)
        d->is_inlier[i] = i < d->n_in;
    for (i = n; i > 1; i--) {
        size_t j = (size_t)(epi_rs_uniform(r) * (double)i);
        unsigned char tmp = d->is_inlier[i - 1];
        d->is_inlier[i - 1] = d->is_inlier[j];
        d->is_inlier[j] = tmp;
    }
    for (i = 0, k = 0; i < n; i++) {
        double *p1 = d->t1 + 2 * i, *p2 = d->t2 + 2 * i;
        if (d->is_inlier[i]) {
            double X[3];
            do {
                X[0] = -5.0 + 10.0 * epi_rs_uniform(r);
                X[1] = -3.8 + 7.6 * epi_rs_uniform(r);
                X[2] = (k < n_plane) ? 7.0 + 0.1 * X[0] : 6.0 + 8.0 * epi_rs_uniform(r);
            } while (!epi_rs_project(R, t, X, p1, p2));
            k++;
            d->x1[2 * i] = p1[0] + sigma * epi_rs_gauss(r);
            d->x1[2 * i + 1] = p1[1] + sigma * epi_rs_gauss(r);
            d->x2[2 * i] = p2[0] + sigma * epi_rs_gauss(r);
            d->x2[2 * i + 1] = p2[1] + sigma * epi_rs_gauss(r);
        } else {
            d->x1[2 * i] = p1[0] = epi_rs_uniform(r) * (EPI_RS_WIDTH - 1.0);
            d->x1[2 * i + 1] = p1[1] = epi_rs_uniform(r) * (EPI_RS_HEIGHT - 1.0);
            d->x2[2 * i] = p2[0] = epi_rs_uniform(r) * (EPI_RS_WIDTH - 1.0);
            d->x2[2 * i + 1] = p2[1] = epi_rs_uniform(r) * (EPI_RS_HEIGHT - 1.0);
        }
    }
}

void epi_rs_inliers(const epi_rs_data *d, double *t1, double *t2, double *o1, double *o2)
{
    size_t i, m = 0;
    int c;
    for (i = 0; i < d->n; i++)
        if (d->is_inlier[i]) {
            for (c = 0; c < 2; c++) {
                if (t1 != NULL)
                    t1[2 * m + c] = d->t1[2 * i + c];
                if (t2 != NULL)
                    t2[2 * m + c] = d->t2[2 * i + c];
                if (o1 != NULL)
                    o1[2 * m + c] = d->x1[2 * i + c];
                if (o2 != NULL)
                    o2[2 * m + c] = d->x2[2 * i + c];
            }
            m++;
        }
}

/* P (s F_hat - F) into e; @return its squared norm */
static double epi_rs_tangent_err(const double F[9], const double F_hat[9], double e_out[9])
{
    double c[9], v[9], nc = 0, pu = 0, pc = 0, dot = 0, s = 0;
    int i;
    /* cofactor matrix of F: the gradient of det F */
    c[0] = F[4] * F[8] - F[5] * F[7]; c[1] = F[5] * F[6] - F[3] * F[8]; c[2] = F[3] * F[7] - F[4] * F[6];
    c[3] = F[2] * F[7] - F[1] * F[8]; c[4] = F[0] * F[8] - F[2] * F[6]; c[5] = F[1] * F[6] - F[0] * F[7];
    c[6] = F[1] * F[5] - F[2] * F[4]; c[7] = F[2] * F[3] - F[0] * F[5]; c[8] = F[0] * F[4] - F[1] * F[3];
    for (i = 0; i < 9; i++) {
        nc += c[i] * c[i];
        dot += F[i] * F_hat[i];
    }
    nc = sqrt(nc);
    for (i = 0; i < 9; i++) {
        c[i] /= nc;
        v[i] = (dot < 0 ? -F_hat[i] : F_hat[i]) - F[i];
    }
    for (i = 0; i < 9; i++) {
        pu += F[i] * v[i];
        pc += c[i] * v[i];
    }
    for (i = 0; i < 9; i++) {
        e_out[i] = v[i] - pu * F[i] - pc * c[i];
        s += e_out[i] * e_out[i];
    }
    return s;
}

double epi_rs_tangent_err2(const double F[9], const double F_hat[9])
{
    double e[9];
    return epi_rs_tangent_err(F, F_hat, e);
}

double epi_rs_kcr_mahalanobis2(const double F[9], const double *t1, const double *t2, size_t n_in, double sigma,
                               const double F_hat[9])
{
    double e[9], m = 0.0;
    size_t i;
    epi_rs_tangent_err(F, F_hat, e);
    for (i = 0; i < n_in; i++) {
        const double p1[3] = { t1[2 * i], t1[2 * i + 1], 1.0 }, p2[3] = { t2[2 * i], t2[2 * i + 1], 1.0 };
        double r = 0.0, l[3], k[2], w;
        int a, b;
        for (a = 0; a < 3; a++) {
            l[a] = F[3 * a] * p1[0] + F[3 * a + 1] * p1[1] + F[3 * a + 2];
            for (b = 0; b < 3; b++)
                r += p2[a] * p1[b] * e[3 * a + b]; /* (x2 (x) x1, e) */
        }
        k[0] = F[0] * p2[0] + F[3] * p2[1] + F[6];
        k[1] = F[1] * p2[0] + F[4] * p2[1] + F[7];
        w = l[0] * l[0] + l[1] * l[1] + k[0] * k[0] + k[1] * k[1];
        m += r * r / w;
    }
    return m / (sigma * sigma);
}
