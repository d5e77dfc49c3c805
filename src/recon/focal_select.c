/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Model selection of EPI_FOCAL_AUTO: free focal lengths (F itself, 7
 * parameters) against f1 = f2 (6 parameters), on the reprojection error
 * E (4.52) each model reaches, and the uncertainty the choice leaves.
 *
 * Both models are 3-dimensional varieties in the 4-dimensional space of a
 * correspondence (codimension r = 1), so Kanatani's geometric criteria
 * (K. Kanatani, "Uncertainty modeling and model selection for geometric
 * inference", IEEE PAMI 26(10), 2004) read, for n points and p parameters,
 *   G-AIC = E + 2 (3n + p) sigma^2,
 *   G-MDL = E - (3n + p) sigma^2 log (sigma / L)^2,
 * with sigma^2 = E_free / (n - 7) estimated from the general model and L
 * the image scale. The 3n terms are common to both models; the decision is
 * E_eq - E_free against 2 sigma^2 (AIC) or 2 sigma^2 log (L / sigma) (MDL).
 * When f1 = f2 holds, (E_eq - E_free) / sigma^2 is chi^2(1) to first order,
 * so AIC rejects the true equal model 16% of the time and MDL (threshold
 * about 14 at L / sigma = 1000) 0.02% of the time; MDL is the default.
 *
 * Ambiguity. Imposing f1 = f2 when the true focal lengths differ by a
 * little moves the shared f along the direction the data determine worst:
 * on Merton I (ideal cameras) a true difference of 1-3% shifts it by
 * 6-25% while its noise sd is below 1% (bench/focal vgg). The sd of the
 * constrained model cannot see that error. So when f1 = f2 is chosen but
 * the evidence is undecided -- geometric AIC (LR > 2) would choose the
 * free model, or a free focal length lies beyond amb_z combined sd from
 * the shared one -- the reported sd is widened to cover the free
 * estimate, sqrt(sd_eq^2 + (f_free - f_eq)^2), and the pipeline warns
 * with EPI_W_FOCAL_AMBIGUOUS. When f1 = f2 holds, LR > 2 in 16% of the
 * cases: the warning is a statement about the data, not an error.
 */
#include "recon.h"

int epi__focal_select(const epi__focal_hyp *h, int nh, size_t n, double L, int criterion, double amb_z,
                      epi__focal_choice *out)
{
    int k, ifree = -1, ieq = -1;
    double s2, pen;
    memset(out, 0, sizeof *out);
    out->best = -1;
    for (k = 0; k < nh; k++) {
        if (!h[k].ok)
            continue;
        if (h[k].equal && (ieq < 0 || h[k].E < h[ieq].E))
            ieq = k;
        if (!h[k].equal && ifree < 0)
            ifree = k;
    }
    if (ieq < 0 && ifree < 0)
        return -1;
    if (ifree >= 0) {
        out->f_free[0] = h[ifree].f[0];
        out->f_free[1] = h[ifree].f[1];
    }
    if (ieq >= 0)
        out->f_equal = h[ieq].f[0];
    if (ieq < 0 || ifree < 0) { /* one model only: nothing to compare */
        out->best = ieq >= 0 ? ieq : ifree;
        out->sd[0] = out->sd_noise[0] = h[out->best].sd[0];
        out->sd[1] = out->sd_noise[1] = h[out->best].sd[1];
        return 0;
    }
    /* the noise level from the general model, floored for noise-free data */
    s2 = n > 7 ? h[ifree].E / (double)(n - 7) : 0.0;
    if (!(s2 > 1e-18 * L * L))
        s2 = 1e-18 * L * L;
    pen = criterion == EPI_GEOMETRIC_AIC ? 2.0 * s2 : s2 * log(L * L / s2);
    /* (3n + p) sigma^2 times 2 or log (L / sigma)^2: p = 7 and 6 */
    out->crit_free = h[ifree].E + (3.0 * (double)n + 7.0) * pen;
    out->crit_equal = h[ieq].E + (3.0 * (double)n + 6.0) * pen;
    out->lr = (h[ieq].E - h[ifree].E) / s2;
    out->best = out->crit_equal <= out->crit_free ? ieq : ifree;
    out->sd[0] = out->sd_noise[0] = h[out->best].sd[0];
    out->sd[1] = out->sd_noise[1] = h[out->best].sd[1];
    if (out->best == ieq) {
        /* undecided: geometric AIC (LR > 2) prefers the free model that
         * the chosen criterion rejected, or a free focal length lies
         * beyond amb_z combined sd; noise-free data agree to rounding,
         * not to sd = 0 */
        int undecided = criterion != EPI_GEOMETRIC_AIC && out->lr > 2.0;
        for (k = 0; k < 2; k++) {
            double df = h[ifree].f[k] - h[ieq].f[k];
            double sc = sqrt(h[ifree].sd[k] * h[ifree].sd[k] + h[ieq].sd[k] * h[ieq].sd[k]);
            if (fabs(df) > amb_z * sc)
                undecided = 1;
        }
        for (k = 0; k < 2 && undecided; k++) {
            double df = h[ifree].f[k] - h[ieq].f[k];
            if (fabs(df) > 1e-6 * h[ieq].f[k]) {
                out->ambiguous = 1;
                out->sd[k] = sqrt(h[ieq].sd[k] * h[ieq].sd[k] + df * df);
            }
        }
    }
    return 0;
}
