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
 * the shared one -- the reported sd is widened by the model error the
 * disagreement d = f_free - f_eq measures, and the pipeline warns with
 * EPI_W_FOCAL_AMBIGUOUS. If the free model holds, f_free is unbiased and
 * f_eq off by a bias b; to first order d = b + e with e of variance
 * v = sd_free^2 - sd_eq^2 (the variance of Hausman's test, e having mean
 * 0 whichever model holds). So d^2 - v is the unbiased estimate of b^2,
 * and the widened sd, sqrt(sd_eq^2 + d^2 - v), that of the RMS error of
 * f_eq if the free model holds; a disagreement within what the noise
 * explains (d^2 <= v) widens nothing and warns of nothing. When f1 = f2
 * holds, LR > 2 in 16% of the cases: the warning is a statement about the
 * data, not an error.
 *
 * Unmeasured. Near the free model's degeneracy (optical axes nearly
 * intersecting, bench/focal's scene "fixating") f1 = f2 is measured to 1%
 * while the free focal lengths are tens of percent off or have no answer
 * (EPI_E_FIXATING), and their first-order sd no longer describes them.
 * Then nothing in the data tests f1 = f2: when the cameras differ by 30%
 * the f1 = f2 answer is 15-35% off at a 1% sd. So when AUTO keeps f1 = f2
 * and the free method failed or a free focal length's relative sd exceeds
 * sd_max (the pipeline's focal_sd_warn), it warns with
 * EPI_W_FOCAL_AMBIGUOUS that the answer rests on the assumption; its sd is
 * left as the one that holds if f1 = f2, since no measured disagreement
 * says by how much to widen it.
 *
 * Imposed f1 = f2 (EQUALISED, FIXED): the user's model is kept, and the
 * same comparison tells whether the data contradict it. When the
 * criterion prefers the free model the data reject f1 = f2
 * (EPI_W_FOCAL_MODEL_REJECTED), and the sd is widened by the same rule.
 * A measured free focal length beyond amb_z combined sd is an ambiguity
 * as above; an unmeasured free model says nothing against f1 = f2, and
 * LR > 2 alone is no ambiguity either: it happens in 16% of the cases when
 * f1 = f2 holds, and the user who imposes f1 = f2 knows something the data
 * do not say. The price: a wrong assertion that the data contradict only
 * weakly goes unwarned (Merton I (0,1): 7% off, 20 noise sd, LR 3.8; AUTO
 * warns).
 */
#include "recon.h"

/* the sd of f1 = f2 widened by the model error f_free - f_eq measures,
 * where the noise does not explain it (header comment). @return how many
 * of the two were widened */
static int epi__focal_widen(const epi__focal_hyp *eq, const epi__focal_hyp *fr, double sd[2])
{
    int k, widened = 0;
    for (k = 0; k < 2; k++) {
        double d = fr->f[k] - eq->f[k], floor = 1e-6 * eq->f[k];
        double v = fr->sd[k] * fr->sd[k] - eq->sd[k] * eq->sd[k], excess;
        if (isnan(v)) /* no sd of the free estimate: it tells nothing */
            v = INFINITY;
        excess = d * d - fmax(v, 0.0);
        sd[k] = eq->sd[k];
        if (excess > floor * floor) { /* noise-free data agree to rounding, not to sd = 0 */
            widened++;
            sd[k] = sqrt(eq->sd[k] * eq->sd[k] + excess);
        }
    }
    return widened;
}

int epi__focal_select(const epi__focal_hyp *h, int nh, size_t n, double L, int criterion, double amb_z,
                      int imposed, double sd_max, epi__focal_choice *out)
{
    int k, ifree = -1, ieq = -1, measured, undecided;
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
    out->best = ieq >= 0 ? ieq : ifree;
    out->sd[0] = out->sd_noise[0] = h[out->best].sd[0];
    out->sd[1] = out->sd_noise[1] = h[out->best].sd[1];
    if (ieq < 0)
        return 0;
    if (ifree < 0) { /* the free model has no answer: AUTO's f1 = f2 rests on the assumption alone */
        out->ambiguous = out->unmeasured = !imposed;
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
    if (imposed && out->best == ifree) {
        out->best = ieq;
        out->rejected = 1;
    }
    out->sd[0] = out->sd_noise[0] = h[out->best].sd[0];
    out->sd[1] = out->sd_noise[1] = h[out->best].sd[1];
    if (out->best != ieq)
        return 0;
    /* f1 = f2 kept. Measured: the free focal lengths' relative sd is at
     * most sd_max. Undecided: AUTO's own choice that geometric AIC
     * (LR > 2) would have made the other way, or a measured free focal
     * length beyond amb_z combined sd */
    measured = 1;
    for (k = 0; k < 2; k++)
        if (!(h[ifree].sd[k] <= sd_max * h[ifree].f[k]))
            measured = 0;
    undecided = out->rejected || (!imposed && criterion != EPI_GEOMETRIC_AIC && out->lr > 2.0);
    for (k = 0; k < 2 && measured; k++) {
        double df = h[ifree].f[k] - h[ieq].f[k];
        double sc = sqrt(h[ifree].sd[k] * h[ifree].sd[k] + h[ieq].sd[k] * h[ieq].sd[k]);
        if (fabs(df) > amb_z * sc)
            undecided = 1;
    }
    out->unmeasured = !imposed && !measured;
    if (out->unmeasured)
        out->ambiguous = 1; /* nothing measures the model error: the sd holds if f1 = f2 */
    else if (undecided && epi__focal_widen(&h[ieq], &h[ifree], out->sd) > 0)
        out->ambiguous = !out->rejected;
    return 0;
}
