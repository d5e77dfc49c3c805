/* SPDX-License-Identifier: BSD-3-Clause */
/* The demo's scene: two planar grids meeting at a vertical edge, seen by
 * two 600 x 600 px cameras with f = 1200 px, as in the simulations of
 * Kanatani & Sugaya (2008), Fig. 3. The tool's own generator: the test
 * support code is not part of the installed tool. */
#include <math.h>
#include <string.h>

#include "cli.h"

void epi_demo_rng_seed(epi_demo_rng *r, unsigned long seed)
{
    r->s = (unsigned long long)seed ^ 0x6A09E667F3BCC909ull;
}

/* xorshift64* (Vigna): small, fast, and the same numbers everywhere */
static unsigned long long epi_demo_next(epi_demo_rng *r)
{
    if (r->s == 0)
        r->s = 0x6A09E667F3BCC909ull;
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 0x2545F4914F6CDD1Dull;
}

double epi_demo_uniform(epi_demo_rng *r)
{
    return ((double)(epi_demo_next(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0); /* (0, 1) */
}

double epi_demo_gauss(epi_demo_rng *r)
{
    /* Box-Muller; one of the pair is enough here */
    double u = epi_demo_uniform(r), v = epi_demo_uniform(r);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

static void epi_demo_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void epi_demo_unit(double a[3])
{
    double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
}

void epi_demo_scene_make(epi_demo_scene *s)
{
    /* camera 2: centre C2 (camera-1 frame), looking at T, rolled slightly.
     * T is off camera 1's optical axis, so the two axes do not meet (a
     * fixating pair would make the focal lengths inseparable, 001 4.6). */
    const double C2[3] = { 6.0, -2.0, 3.0 }, T[3] = { 0.3, 0.3, 10.5 }, roll = 0.06, down[3] = { 0, 1, 0 };
    double x[3], y[3], z[3], Rl[9], Rroll[9], Kinv[9], E[9], M[9], F[9], tx[9], nrm = 0.0, big = 0.0, tn;
    int i, j, a, b, c;
    size_t n = 0;
    memset(s, 0, sizeof *s);
    s->f = 1200.0;
    s->pp[0] = s->pp[1] = 300.0;
    s->size[0] = s->size[1] = 600.0;
    /* a convex vertical edge at x = 0, 9 units ahead; each wing is a 7 x 9
     * grid receding at about 37 degrees */
    for (i = -6; i <= 6; i++)
        for (j = 0; j < 9; j++) {
            double u = 0.36 * i, *X = s->X + 3 * n;
            X[0] = u;
            X[1] = -1.6 + 0.4 * j;
            X[2] = 9.0 + 0.75 * fabs(u);
            n++;
        }
    s->n = n;
    /* look-at rotation: rows are camera 2's axes in camera-1 coordinates */
    for (a = 0; a < 3; a++)
        z[a] = T[a] - C2[a];
    epi_demo_unit(z);
    epi_demo_cross(down, z, x);
    epi_demo_unit(x);
    epi_demo_cross(z, x, y);
    for (a = 0; a < 3; a++) {
        Rl[a] = x[a];
        Rl[3 + a] = y[a];
        Rl[6 + a] = z[a];
    }
    {
        double ax[3] = { 0, 0, 1 };
        epi_cli_rotation(ax, roll, Rroll);
    }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += Rroll[3 * a + c] * Rl[3 * c + b];
            s->R[3 * a + b] = acc;
        }
    /* X2 = R (X1 - C2) = R X1 + t; then scale the scene so that |t| = 1 */
    for (a = 0; a < 3; a++)
        s->t[a] = -(s->R[3 * a] * C2[0] + s->R[3 * a + 1] * C2[1] + s->R[3 * a + 2] * C2[2]);
    tn = sqrt(s->t[0] * s->t[0] + s->t[1] * s->t[1] + s->t[2] * s->t[2]);
    for (a = 0; a < 3; a++)
        s->t[a] /= tn;
    for (i = 0; i < (int)(3 * n); i++)
        s->X[i] /= tn;
    for (i = 0; i < (int)n; i++) {
        const double *X = s->X + 3 * i;
        double Y[3];
        for (a = 0; a < 3; a++)
            Y[a] = s->R[3 * a] * X[0] + s->R[3 * a + 1] * X[1] + s->R[3 * a + 2] * X[2] + s->t[a];
        s->x1[2 * i] = s->pp[0] + s->f * X[0] / X[2];
        s->x1[2 * i + 1] = s->pp[1] + s->f * X[1] / X[2];
        s->x2[2 * i] = s->pp[0] + s->f * Y[0] / Y[2];
        s->x2[2 * i + 1] = s->pp[1] + s->f * Y[1] / Y[2];
    }
    /* F = K^-T [t]x R K^-1 (x2^T F x1 = 0), unit norm, largest entry positive */
    memset(tx, 0, sizeof tx);
    tx[1] = -s->t[2];
    tx[2] = s->t[1];
    tx[3] = s->t[2];
    tx[5] = -s->t[0];
    tx[6] = -s->t[1];
    tx[7] = s->t[0];
    memset(Kinv, 0, sizeof Kinv);
    Kinv[0] = Kinv[4] = 1.0 / s->f;
    Kinv[2] = -s->pp[0] / s->f;
    Kinv[5] = -s->pp[1] / s->f;
    Kinv[8] = 1.0;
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
                acc += E[3 * a + c] * Kinv[3 * c + b];
            M[3 * a + b] = acc;
        }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += Kinv[3 * c + a] * M[3 * c + b];
            F[3 * a + b] = acc;
        }
    for (a = 0; a < 9; a++)
        nrm += F[a] * F[a];
    nrm = sqrt(nrm);
    for (a = 0; a < 9; a++) {
        s->F[a] = F[a] / nrm;
        if (fabs(s->F[a]) > fabs(big))
            big = s->F[a];
    }
    if (big < 0)
        for (a = 0; a < 9; a++)
            s->F[a] = -s->F[a];
}
