/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Real roots of a cubic, the one solver of the library: the 7-point
 * constraint det(P + t Q) = 0 (seven_point.c) and the fixed focal length
 * equation K'(xi) = 0 of 001 eq. (4.36) (focal.c).
 *
 * The critical points of p split the real line (within Fujiwara's bound on
 * the roots) into pieces on which p is monotone; each piece whose ends
 * differ in sign holds one root, found by Newton's method kept inside the
 * piece (a step that would leave it bisects instead), so the iteration
 * cannot diverge or jump to another root. The closed form (Cardano or the
 * trigonometric form) gives the usual start and Newton then takes a step
 * or two. When the coefficients differ by many orders of magnitude (the
 * leading one near zero at a fixating configuration, (k, F k)^4), the
 * closed form loses the small roots to cancellation and its estimates fall
 * outside their pieces: the iteration then starts from the end where
 * p p'' > 0 (Fourier's condition: on a piece of constant concavity the
 * iterates approach the root from one side without overshooting), and
 * still finds each root to the last bits.
 */
#include <float.h>

#include "linalg.h"

/* Newton steps per root at most: each halves the bracket at worst, and from
 * Fujiwara's bound the iterates converge in a handful */
#define EPI__POLY_MAX_STEPS 200

static double epi__p3(const double p[4], double x) { return ((p[3] * x + p[2]) * x + p[1]) * x + p[0]; }
static double epi__dp3(const double p[4], double x) { return (3.0 * p[3] * x + 2.0 * p[2]) * x + p[1]; }
static double epi__ddp3(const double p[4], double x) { return 6.0 * p[3] * x + 2.0 * p[2]; }

/* A closer start than the far end x of a piece, from its other end e.
 * With h = |x - e| and s the direction from e to x, the cubic's Taylor
 * series at e is exact: p(e + s h) = p(e) + s p'(e) h + p''(e) h^2 / 2 +
 * s p3 h^3. When every non-zero term has the sign opposite to p(e) (the
 * outer pieces, beyond the last critical point or the inflection point),
 * each term alone reaches -p(e) at its own h_k = (|p(e)| / |c_k|)^(1/k),
 * and the smallest h_k is still at or beyond the root, on the side where
 * Fourier's condition holds: Newton's iterates start there instead of at
 * Fujiwara's bound, and take a few steps instead of a long linear phase. */
static void epi__p3_start(const double p[4], double e, double fe, double *x, double *fx)
{
    const double s = *x > e ? 1.0 : -1.0;
    const double c1 = s * epi__dp3(p, e), c2 = 0.5 * epi__ddp3(p, e), c3 = s * p[3];
    const double need = fabs(fe);
    double h = fabs(*x - e), xs, fs;
    if (fe == 0.0 || c1 * fe > 0.0 || c2 * fe > 0.0 || c3 * fe > 0.0)
        return; /* a term works against the others: no such bound */
    if (c1 != 0.0 && need / fabs(c1) < h)
        h = need / fabs(c1);
    if (c2 != 0.0 && sqrt(need / fabs(c2)) < h)
        h = sqrt(need / fabs(c2));
    if (cbrt(need / fabs(c3)) < h)
        h = cbrt(need / fabs(c3));
    xs = e + s * h;
    if (!(s > 0.0 ? xs < *x && xs > e : xs > *x && xs < e))
        return;
    fs = epi__p3(p, xs);
    if (fs * fe < 0.0) { /* beyond the root, as it must be up to rounding */
        *x = xs;
        *fx = fs;
    }
}

/* Estimates of the real roots of p (p[3] > 0) in closed form: in the
 * depressed form x = s - b/3, s^3 + P s + Q = 0, Cardano's formula (one
 * real root) or the trigonometric form (three, s_k = 2 sqrt(-P/3) cos(phi
 * - 2 pi k / 3), the cosines expanded in cos phi and sin phi). Rounding
 * can spoil them (see above): they only start the iteration in the piece
 * they fall in. @return their number. */
static int epi__p3_estimates(const double p[4], double est[3])
{
    const double sqrt3 = 1.7320508075688772;
    const double inv3 = 1.0 / p[3];
    const double b = p[2] * inv3, cc = p[1] * inv3, d = p[0] * inv3;
    const double b3 = b * (1.0 / 3.0);
    const double p3 = (cc - b * b3) * (1.0 / 3.0);          /* P / 3 */
    const double hq = b3 * (b3 * b3 - 0.5 * cc) + 0.5 * d; /* Q / 2 */
    const double disc = hq * hq + p3 * p3 * p3;            /* Q^2/4 + P^3/27 */
    if (disc > 0.0 || p3 >= 0.0) {
        const double sd = sqrt(disc > 0.0 ? disc : 0.0);
        const double A = -cbrt(hq >= 0.0 ? hq + sd : hq - sd); /* no cancellation */
        const double B = A != 0.0 ? -p3 / A : 0.0;
        est[0] = A + B - b3;
        return 1;
    }
    {
        const double sq = sqrt(-p3), sq3 = sq * sq * sq;
        double arg = -hq / sq3, phi, cs, sn;
        if (arg > 1.0)
            arg = 1.0;
        if (arg < -1.0)
            arg = -1.0;
        phi = acos(arg) * (1.0 / 3.0);
        cs = cos(phi);
        sn = sin(phi);
        est[0] = 2.0 * sq * cs - b3;
        est[1] = sq * (sqrt3 * sn - cs) - b3;
        est[2] = sq * (-sqrt3 * sn - cs) - b3;
        return 3;
    }
}

/* the root of p on [a, b], where p is monotone, fa = p(a), fb = p(b) of
 * opposite signs (neither zero) */
/* x, fx: the start of the iteration on [a, b] without an estimate: cut the
 * piece at the inflection point when it holds it, then Fourier's end,
 * brought closer by epi__p3_start */
static void epi__p3_fourier(const double p[4], double *a, double *b, double *fa, double *fb, double *x, double *fx)
{
    const double xi = -p[2] / (3.0 * p[3]); /* inflection point */
    if (*a < xi && xi < *b) { /* keep the half of constant concavity that holds the root */
        double fi = epi__p3(p, xi);
        if (fi == 0.0) {
            *x = xi;
            *fx = 0.0;
            return;
        }
        if ((fi < 0.0) == (*fa < 0.0)) {
            *a = xi;
            *fa = fi;
        } else {
            *b = xi;
            *fb = fi;
        }
    }
    *x = *fa * epi__ddp3(p, *a) > 0.0 ? *a : *b; /* Fourier's condition */
    *fx = *x == *a ? *fa : *fb;
    epi__p3_start(p, *x == *a ? *b : *a, *x == *a ? *fb : *fa, x, fx);
}

/* the root of p on [a, b], where p is monotone, fa = p(a), fb = p(b) of
 * opposite signs (neither zero); est[0..nest): closed-form estimates */
static double epi__p3_root(const double p[4], double a, double b, double fa, double fb, const double *est, int nest)
{
    double x = 0.0, fx = 0.0;
    int k, started = 0;
    for (k = 0; k < nest && !started; k++) /* an estimate inside the piece starts the iteration */
        if (est[k] > a && est[k] < b) {
            x = est[k];
            fx = epi__p3(p, x);
            started = 1;
        }
    if (!started)
        epi__p3_fourier(p, &a, &b, &fa, &fb, &x, &fx);
    for (k = 0; k < EPI__POLY_MAX_STEPS; k++) {
        double step, xn;
        if (fx == 0.0)
            return x;
        if ((fx < 0.0) == (fa < 0.0)) /* shrink the bracket */
            a = x;
        else
            b = x;
        if (!(a < b))
            break;
        step = fx / epi__dp3(p, x);
        xn = x - step;
        if (fabs(step) <= 2.0 * DBL_EPSILON * fabs(x)) /* converged: the step is rounding */
            return xn >= a && xn <= b ? xn : x;
        if (!(xn > a && xn < b)) /* outside the piece (or not finite): bisect */
            xn = 0.5 * (a + b);
        x = xn;
        fx = epi__p3(p, x);
    }
    return x;
}

int epi__poly3_roots(const double c[4], double r[3])
{
    double p[4], bound = 0.0, cp[4], disc, est[3];
    int i, m = 0, npts = 2, nest;
    if (!(c[3] != 0.0) || !epi__all_finite(c, 4))
        return 0;
    for (i = 0; i < 4; i++) /* leading coefficient positive: the same roots */
        p[i] = c[3] > 0.0 ? c[i] : -c[i];
    {
        /* Fujiwara's bound: |root| <= 2 max(|p2/p3|, |p1/p3|^(1/2), |p0/(2 p3)|^(1/3)) */
        const double b2 = fabs(p[2] / p[3]), b1 = sqrt(fabs(p[1] / p[3])), b0 = cbrt(fabs(p[0] / (2.0 * p[3])));
        bound = 2.0 * (b2 > b1 ? (b2 > b0 ? b2 : b0) : (b1 > b0 ? b1 : b0));
        if (!isfinite(bound))
            return 0;
    }
    nest = epi__p3_estimates(p, est);
    cp[0] = -bound;
    disc = p[2] * p[2] - 3.0 * p[3] * p[1]; /* of the derivative 3 p3 x^2 + 2 p2 x + p1 */
    if (disc > 0.0) {
        /* its roots without cancellation: q = -(p2 + sgn(p2) sqrt(disc)), x = q / (3 p3) and p1 / q */
        const double q = -(p[2] + (p[2] >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
        const double x1 = q / (3.0 * p[3]), x2 = (q != 0.0) ? p[1] / q : x1;
        cp[1] = x1 < x2 ? x1 : x2;
        cp[2] = x1 < x2 ? x2 : x1;
        npts = 4;
    }
    cp[npts - 1] = bound;
    for (i = 0; i + 1 < npts; i++) {
        const double a = cp[i], b = cp[i + 1];
        double fa, fb, x;
        if (b < a)
            continue;
        fa = epi__p3(p, a);
        fb = epi__p3(p, b);
        if (!((fa <= 0.0 && fb >= 0.0) || (fa >= 0.0 && fb <= 0.0)))
            continue;
        x = fa == 0.0 ? a : (fb == 0.0 ? b : epi__p3_root(p, a, b, fa, fb, est, nest));
        if (m == 0 || x > r[m - 1])
            r[m++] = x; /* a root at a shared end point counts once */
        if (m == 3)
            break;
    }
    return m;
}
