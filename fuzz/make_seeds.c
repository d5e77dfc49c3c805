/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Writes the seed corpora of the fuzz targets from synthetic data
 * (tests/support/synth): make_seeds OUTDIR [TARGET...] creates
 * OUTDIR/<target>/seed-<name> in the layouts the targets read (fuzz_input.h).
 * Run through fuzz/make_corpora.sh; the output is committed in
 * fuzz/corpora/. Regression inputs (regress-*) are never written here.
 */
#define _POSIX_C_SOURCE 200809L /* mkdir */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_input.h"
#include "param_query.h"
#include "synth.h"

static const char *outdir;
static int failures;

static void ensure_dir(const char *path)
{
    if (mkdir(path, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "cannot create %s\n", path);
        failures++;
    }
}

static void emit(const char *target, const char *name, const epi_fz_out *o)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", outdir, target);
    ensure_dir(path);
    snprintf(path, sizeof path, "%s/%s/seed-%s", outdir, target, name);
    if (epi_fz_write(o, path) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        failures++;
    }
}

/* ------------------------------------------------------------ fmat_estimate */

typedef struct fmat_seed {
    int method, init, solver, mode, shape;
    int nextra;
    int key[3], how[3];     /* how: 0 inside (frac), 1 boundary (which), 2 raw */
    uint32_t arg[3];
    double raw[3];
} fmat_seed;

static size_t spec_index(int key)
{
    size_t k;
    for (k = 0; k < EPI_NFMAT_PARAMS; k++)
        if (epi_fmat_param_spec[k].key == key)
            return k;
    return 0;
}

static void fmat_tail(epi_fz_out *o, const fmat_seed *s)
{
    int k;
    epi_fz_put_range(o, 0, 8, (uint32_t)s->method);
    epi_fz_put_range(o, 0, 2, (uint32_t)s->init);
    epi_fz_put_range(o, 0, 2, (uint32_t)s->solver);
    epi_fz_put_range(o, 0, 2, (uint32_t)s->mode);
    epi_fz_put_range(o, 0, 3, (uint32_t)s->nextra);
    for (k = 0; k < s->nextra; k++) {
        epi_fz_put_range(o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, (uint32_t)spec_index(s->key[k]));
        epi_fz_put_range(o, 0, 2, (uint32_t)s->how[k]);
        if (s->how[k] == 0)
            epi_fz_put_range(o, 0, 65535, s->arg[k]);
        else if (s->how[k] == 1)
            epi_fz_put_range(o, 0, 3, s->arg[k]);
        else
            epi_fz_put_tail_double(o, s->raw[k]);
    }
    epi_fz_put_range(o, 0, 15, (uint32_t)s->shape);
    if (s->shape == 9)
        epi_fz_put_range(o, 0, 255, 3);
}

static void fmat_emit(const char *name, const fmat_seed *s, const double *x1, const double *x2, size_t n)
{
    static epi_fz_out o;
    size_t i;
    memset(&o, 0, sizeof o);
    for (i = 0; i < n; i++) {
        if (s->mode == 0) {
            epi_fz_put_double(&o, x1[2 * i]);
            epi_fz_put_double(&o, x1[2 * i + 1]);
            epi_fz_put_double(&o, x2[2 * i]);
            epi_fz_put_double(&o, x2[2 * i + 1]);
        } else if (s->mode == 1) {
            const double v[4] = { x1[2 * i], x1[2 * i + 1], x2[2 * i], x2[2 * i + 1] };
            int c;
            for (c = 0; c < 4; c++) {
                double q = (v[c] - 300.0) * 16.0;
                int16_t w = (int16_t)(q > 32767 ? 32767 : q < -32768 ? -32768 : q);
                memcpy(o.buf + o.size, &w, 2);
                o.size += 2;
            }
        } else {
            const double v[4] = { x1[2 * i], x1[2 * i + 1], x2[2 * i], x2[2 * i + 1] };
            int c;
            for (c = 0; c < 4; c++) {
                float f = (float)v[c];
                memcpy(o.buf + o.size, &f, 4);
                o.size += 4;
            }
        }
    }
    fmat_tail(&o, s);
    emit("fmat_estimate", name, &o);
}

static void make_fmat_seeds(void)
{
    static const char *kinds[3] = { "planes", "sphere", "random" };
    static const char *methods[9] = { "ls", "taubin", "mlsvd", "mlopt", "lm7", "cfns", "efns", "hybrid", "gold" };
    static epi_synth_scene sc;
    static double x1[2 * 512], x2[2 * 512];
    fmat_seed s;
    epi_synth_rng r;
    char name[128];
    int kind, m, k;
    size_t i;

    /* every method on every scene, exact and with 1 px noise */
    for (kind = 0; kind < 3; kind++)
        for (m = 0; m < 9; m++)
            for (k = 0; k < 2; k++) {
                memset(&s, 0, sizeof s);
                s.method = m;
                s.init = 1;
                epi_synth_make(&sc, kind, 1200.0);
                epi_synth_seed(&r, (uint64_t)(100 * kind + 10 * m + k));
                epi_synth_noisy(&sc, &r, k ? 1.0 : 0.0, x1, x2);
                snprintf(name, sizeof name, "%s-%s-s%d", kinds[kind], methods[m], k);
                fmat_emit(name, &s, x1, x2, sc.n);
            }

    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    epi_synth_seed(&r, 7);
    epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    /* initial values and ML solvers */
    for (m = 2; m <= 5; m++)
        for (k = 0; k < 3; k++) {
            memset(&s, 0, sizeof s);
            s.method = m;
            s.init = (m < 4 && k == 2) ? 1 : k;
            s.solver = k;
            snprintf(name, sizeof name, "sphere-%s-init%d-solver%d", methods[m], s.init, s.solver);
            fmat_emit(name, &s, x1, x2, sc.n);
        }
    /* parameters at their bounds: MAX_ITER = 1 (not converged), TOL = 1,
     * a given centre and f0 */
    memset(&s, 0, sizeof s);
    s.method = EPI_FMAT_METHOD_EFNS;
    s.init = 1;
    s.nextra = 1;
    s.key[0] = EPI_FMAT_MAX_ITER; s.how[0] = 1; s.arg[0] = 0;
    fmat_emit("sphere-efns-maxiter1", &s, x1, x2, sc.n);
    s.method = EPI_FMAT_METHOD_GOLD_STANDARD;
    fmat_emit("sphere-gold-maxiter1", &s, x1, x2, sc.n);
    s.key[0] = EPI_FMAT_TOL; s.arg[0] = 1;
    fmat_emit("sphere-gold-tol1", &s, x1, x2, sc.n);
    s.method = EPI_FMAT_METHOD_HYBRID;
    s.nextra = 3;
    s.key[0] = EPI_FMAT_CENTERING; s.how[0] = 1; s.arg[0] = 1;
    s.key[1] = EPI_FMAT_CENTER_X; s.how[1] = 2; s.raw[1] = 250.0;
    s.key[2] = EPI_FMAT_F0; s.how[2] = 2; s.raw[2] = 600.0;
    fmat_emit("sphere-hybrid-centre-f0", &s, x1, x2, sc.n);
    s.method = EPI_FMAT_METHOD_LM7;
    s.nextra = 2;
    s.key[0] = EPI_FMAT_F0; s.how[0] = 2; s.raw[0] = 1e15;
    s.key[1] = EPI_FMAT_HOMOGRAPHY_CHECK; s.how[1] = 1; s.arg[1] = 0;
    fmat_emit("sphere-lm7-f0max", &s, x1, x2, sc.n);

    /* robust estimation on 20% outliers, each mode */
    {
        epi_synth_scene so;
        epi_synth_make(&so, EPI_SYNTH_TWO_PLANES, 1200.0);
        epi_synth_seed(&r, 77);
        epi_synth_noisy(&so, &r, 0.5, x1, x2);
        for (i = 0; i < so.n; i += 5)
            x2[2 * i] += 40.0 + 10.0 * (double)(i % 7);
        for (k = 1; k <= 4; k++) {
            memset(&s, 0, sizeof s);
            s.method = EPI_FMAT_METHOD_EFNS;
            s.init = 1;
            s.nextra = 2;
            s.key[0] = EPI_FMAT_ROBUST; s.how[0] = 2; s.raw[0] = k;
            s.key[1] = EPI_FMAT_SEED; s.how[1] = 2; s.raw[1] = 11;
            snprintf(name, sizeof name, "planes-outliers-robust%d", k);
            fmat_emit(name, &s, x1, x2, so.n);
        }
    }

    /* payload modes */
    memset(&s, 0, sizeof s);
    s.method = EPI_FMAT_METHOD_EFNS;
    s.init = 1;
    s.mode = 1;
    fmat_emit("sphere-efns-int16", &s, x1, x2, sc.n);
    s.mode = 2;
    fmat_emit("sphere-efns-float", &s, x1, x2, sc.n);
    /* call shapes: short n, huge n, NULL arguments, aliasing */
    s.mode = 0;
    for (k = 9; k <= 15; k++) {
        s.shape = k;
        snprintf(name, sizeof name, "sphere-efns-shape%d", k);
        fmat_emit(name, &s, x1, x2, sc.n);
    }
    s.shape = 0;

    /* the bad-input matrix's rows, as fuzz seeds */
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    for (i = 0; i < sc.n; i++) { /* all points identical */
        x1[2 * i] = x1[2 * i + 1] = 100.0;
        x2[2 * i] = x2[2 * i + 1] = 200.0;
    }
    fmat_emit("identical", &s, x1, x2, sc.n);
    for (i = 0; i < sc.n; i++) { /* on a line in each image */
        x1[2 * i] = 10.0 + 3.0 * (double)i;
        x1[2 * i + 1] = 20.0 + 2.0 * (double)i;
        x2[2 * i] = 30.0 - 1.0 * (double)i;
        x2[2 * i + 1] = 5.0 + 4.0 * (double)i;
    }
    fmat_emit("collinear", &s, x1, x2, sc.n);
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    memcpy(x1, sc.x1, sizeof(double) * 2 * sc.n);
    memcpy(x2, sc.x2, sizeof(double) * 2 * sc.n);
    x1[5] = NAN;
    fmat_emit("nan-x1", &s, x1, x2, sc.n);
    x1[5] = sc.x1[5];
    x2[8] = -INFINITY;
    fmat_emit("inf-x2", &s, x1, x2, sc.n);
    x2[8] = sc.x2[8];
    x1[3] = 4.9406564584124654e-324;
    x2[3] = 1.7976931348623157e308;
    fmat_emit("denormal-huge", &s, x1, x2, sc.n);
    fmat_emit("n7", &s, sc.x1, sc.x2, 7);
    fmat_emit("n8", &s, sc.x1, sc.x2, 8);
    for (i = 0; i < 2 * sc.n; i++) {
        x1[i] = sc.x1[i] * (1e8 / 600.0);
        x2[i] = sc.x2[i] * (1e8 / 600.0);
    }
    fmat_emit("scale-1e8", &s, x1, x2, sc.n);
    for (i = 0; i < 2 * sc.n; i++) {
        x1[i] = sc.x1[i] * (1e-8 / 600.0);
        x2[i] = sc.x2[i] * (1e-8 / 600.0);
    }
    fmat_emit("scale-1e-8", &s, x1, x2, sc.n);
    epi_synth_seed(&r, 3);
    epi_synth_noisy(&sc, &r, 0.1, x1, x2);
    for (i = 0; i < 2 * sc.n; i++) {
        x1[i] = 1e6 + x1[i] / 600.0;
        x2[i] = 1e6 + x2[i] / 600.0;
    }
    fmat_emit("offset-1e6-subpixel", &s, x1, x2, sc.n);
    for (i = 0; i < sc.n; i++) { /* every correspondence twice */
        memcpy(x1 + 4 * i, sc.x1 + 2 * i, 2 * sizeof(double));
        memcpy(x1 + 4 * i + 2, sc.x1 + 2 * i, 2 * sizeof(double));
        memcpy(x2 + 4 * i, sc.x2 + 2 * i, 2 * sizeof(double));
        memcpy(x2 + 4 * i + 2, sc.x2 + 2 * i, 2 * sizeof(double));
    }
    fmat_emit("duplicated", &s, x1, x2, 2 * sc.n);
    {
        /* one plane of the scene only, and a pure rotation */
        const double rot[3] = { 0.01, 0.2, -0.02 }, t0[3] = { 0, 0, 0 };
        size_t np = 0;
        epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
        for (i = 0; i < sc.n; i++)
            if (sc.X[3 * i] < 0) {
                memcpy(x1 + 2 * np, sc.x1 + 2 * i, 2 * sizeof(double));
                memcpy(x2 + 2 * np, sc.x2 + 2 * i, 2 * sizeof(double));
                np++;
            }
        fmat_emit("planar", &s, x1, x2, np);
        epi_synth_project(&sc, rot, t0);
        fmat_emit("rotation", &s, sc.x1, sc.x2, sc.n);
    }
}

/* ------------------------------------------------------------ params */

static void make_params_seeds(void)
{
    static epi_fz_out o;
    int side, key, how;
    const int count[2] = { (int)EPI_NFMAT_PARAMS, (int)EPI_NRECON_PARAMS };
    /* for every key of both handles: each boundary form with a get, a
     * bounds query, an unknown key, a raw value, an estimate */
    for (side = 0; side < 2; side++)
        for (key = 0; key < count[side]; key++) {
            char name[64];
            memset(&o, 0, sizeof o);
            for (how = 0; how < 6; how++) {
                epi_fz_put_range(&o, 0, 1, (uint32_t)side);
                epi_fz_put_range(&o, 0, 6, 0); /* set from the bounds */
                epi_fz_put_range(&o, 0, (uint32_t)count[side] - 1, (uint32_t)key);
                epi_fz_put_range(&o, 0, 7, (uint32_t)how);
                epi_fz_put_range(&o, 0, 1, (uint32_t)side);
                epi_fz_put_range(&o, 0, 6, 3); /* get */
                epi_fz_put_range(&o, 0, (uint32_t)count[side] - 1, (uint32_t)key);
            }
            epi_fz_put_range(&o, 0, 1, (uint32_t)side);
            epi_fz_put_range(&o, 0, 6, 4); /* bounds */
            epi_fz_put_range(&o, 0, (uint32_t)count[side] - 1, (uint32_t)key);
            epi_fz_put_range(&o, 0, 1, (uint32_t)side);
            epi_fz_put_range(&o, 0, 6, 5); /* unknown key */
            epi_fz_put_range(&o, 0, (uint32_t)count[side] - 1, 0);
            epi_fz_put_range(&o, 0, 14, (uint32_t)(key % 15));
            epi_fz_put_range(&o, 0, 1, (uint32_t)side);
            epi_fz_put_range(&o, 0, 6, 2); /* a raw value from the front */
            epi_fz_put_range(&o, 0, (uint32_t)count[side] - 1, (uint32_t)key);
            epi_fz_put_double(&o, 1.0);
            epi_fz_put_range(&o, 0, 1, 0);
            epi_fz_put_range(&o, 0, 6, 6); /* estimate */
            epi_fz_put_range(&o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, 0);
            snprintf(name, sizeof name, "%s-%s", side ? "recon" : "fmat",
                     side ? epi_recon_param_spec[key].name : epi_fmat_param_spec[key].name);
            emit("params", name, &o);
        }
    /* every method and every robust mode, estimated */
    memset(&o, 0, sizeof o);
    for (key = 0; key <= 8; key++) {
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 6, 2);
        epi_fz_put_range(&o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, 0);
        epi_fz_put_double(&o, (double)key);
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 6, 6);
        epi_fz_put_range(&o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, 0);
    }
    emit("params", "methods", &o);
    memset(&o, 0, sizeof o);
    for (key = 0; key <= 4; key++) {
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 6, 2);
        epi_fz_put_range(&o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, (uint32_t)spec_index(EPI_FMAT_ROBUST));
        epi_fz_put_double(&o, (double)key);
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 6, 6);
        epi_fz_put_range(&o, 0, (uint32_t)EPI_NFMAT_PARAMS - 1, 0);
    }
    emit("params", "robust", &o);
}

/* ------------------------------------------------------------ recon */

/* the tail of recon_fuzzer.c's camera_pair, then n point records */
static void recon_camera(epi_fz_out *o, const double w[3], const double C[3], int f0, int f1, int ppx, int ppy,
                         size_t n, epi_synth_rng *r)
{
    size_t i;
    int k;
    for (k = 0; k < 3; k++)
        epi_fz_put_range(o, 0, 65536, (uint32_t)floor(w[k] / 0.6 * 32768.0 + 32768.5));
    for (k = 0; k < 3; k++)
        epi_fz_put_range(o, 0, 65536, (uint32_t)floor(C[k] / 2.0 * 32768.0 + 32768.5));
    epi_fz_put_range(o, 0, 4000, (uint32_t)(f0 - 100));
    epi_fz_put_range(o, 0, 1, f1 == f0);
    if (f1 != f0)
        epi_fz_put_range(o, 0, 4000, (uint32_t)(f1 - 100));
    epi_fz_put_range(o, 0, 1000, (uint32_t)ppx);
    epi_fz_put_range(o, 0, 1000, (uint32_t)ppy);
    epi_fz_put_range(o, 0, 1, 1); /* pp2 = pp1 */
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            uint16_t q = (uint16_t)(65535.0 * epi_synth_uniform(r));
            memcpy(o->buf + o->size, &q, 2);
            o->size += 2;
        }
}

static void make_recon_seeds(void)
{
    static epi_synth_scene sc;
    static epi_fz_out o;
    static const char *focal[5] = { "auto", "free", "equalised", "fixed", "known" };
    const double w0[3] = { 0.02, -0.25, 0.03 }, C0[3] = { 1.8, 0.2, 0.4 };
    const double w_fix[3] = { 0.0, -0.3, 0.0 }, C_adv[3] = { 0.0, 0.0, 1.5 }, C_tr[3] = { 1.5, 0, 0 }, wz[3] = { 0 };
    epi_synth_rng r;
    char name[64];
    size_t i;
    int m, k;

    /* mode 0: raw values of a real scene, with and without a covariance */
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    for (k = 0; k < 2; k++) {
        memset(&o, 0, sizeof o);
        for (i = 0; i < 9; i++)
            epi_fz_put_double(&o, sc.F[i]);
        epi_fz_put_double(&o, sc.pp1[0]); epi_fz_put_double(&o, sc.pp1[1]);
        epi_fz_put_double(&o, sc.pp2[0]); epi_fz_put_double(&o, sc.pp2[1]);
        epi_fz_put_double(&o, sc.f1); epi_fz_put_double(&o, sc.f2);
        for (i = 0; i < 9; i++)
            epi_fz_put_double(&o, sc.R[i]);
        for (i = 0; i < 3; i++)
            epi_fz_put_double(&o, sc.t[i]);
        if (k)
            for (i = 0; i < 9; i++)
                epi_fz_put_double(&o, 1e-4 * sc.F[i]);
        for (i = 0; i < 40; i++) {
            epi_fz_put_double(&o, sc.x1[2 * i]); epi_fz_put_double(&o, sc.x1[2 * i + 1]);
            epi_fz_put_double(&o, sc.x2[2 * i]); epi_fz_put_double(&o, sc.x2[2 * i + 1]);
        }
        epi_fz_put_range(&o, 0, 2, 0);
        epi_fz_put_range(&o, 0, 1, (uint32_t)k);
        emit("recon", k ? "raw-scene-cov" : "raw-scene", &o);
    }
    /* mode 1: camera pairs, general and near each degenerate configuration */
    {
        const double *ws[5] = { w0, w_fix, wz, wz, w0 }, *Cs[5] = { C0, C0, C_adv, C_tr, C0 };
        static const char *names[5] = { "pair-general", "pair-fixating", "pair-advancing", "pair-translation",
                                        "pair-f-differ" };
        for (k = 0; k < 5; k++) {
            memset(&o, 0, sizeof o);
            epi_synth_seed(&r, (uint64_t)(50 + k));
            epi_fz_put_range(&o, 0, 2, 1);
            recon_camera(&o, ws[k], Cs[k], 1200, k == 4 ? 900 : 1200, 300, 300, 60, &r);
            emit("recon", names[k], &o);
        }
    }
    /* mode 2: the handle, each focal method, on a camera pair with noise */
    for (m = 0; m < 5; m++)
        for (k = 0; k < 2; k++) {
            memset(&o, 0, sizeof o);
            epi_synth_seed(&r, (uint64_t)(70 + 2 * m + k));
            epi_fz_put_range(&o, 0, 2, 2);
            epi_fz_put_range(&o, 0, 4, (uint32_t)m);
            epi_fz_put_range(&o, 0, 8, k ? EPI_FMAT_METHOD_EFNS : EPI_FMAT_METHOD_GOLD_STANDARD);
            epi_fz_put_range(&o, 0, 39, 29);
            epi_fz_put_range(&o, 0, 2, 1 + (uint32_t)k); /* principal points, or image size */
            epi_fz_put_range(&o, 0, 1, 1);               /* camera pair */
            if (m == 4) { /* known focal lengths */
                epi_fz_put_range(&o, 0, 3, 2);
                epi_fz_put_range(&o, 0, (uint32_t)EPI_NRECON_PARAMS - 1, 1); /* EPI_RECON_F1 */
                epi_fz_put_range(&o, 0, 3, 3);
                epi_fz_put_tail_double(&o, 1200.0);
                epi_fz_put_range(&o, 0, (uint32_t)EPI_NRECON_PARAMS - 1, 2); /* EPI_RECON_F2 */
                epi_fz_put_range(&o, 0, 3, 3);
                epi_fz_put_tail_double(&o, 1200.0);
            } else {
                epi_fz_put_range(&o, 0, 3, 1);
                epi_fz_put_range(&o, 0, (uint32_t)EPI_NRECON_PARAMS - 1, 6); /* EPI_RECON_SCALE */
                epi_fz_put_range(&o, 0, 3, 3);
                epi_fz_put_tail_double(&o, (double)(m % 3));
            }
            recon_camera(&o, w0, C0, 1200, 1200, 300, 300, 80, &r);
            for (i = 0; i < 80; i++) {
                int16_t q = (int16_t)(32.0 * epi_synth_gauss(&r)); /* 0.5 px */
                memcpy(o.buf + o.size, &q, 2);
                o.size += 2;
            }
            snprintf(name, sizeof name, "handle-%s-%s", focal[m], k ? "efns-size" : "gold-pp");
            emit("recon", name, &o);
        }
    /* mode 2 on raw synthetic points, with and without principal points */
    for (k = 0; k < 2; k++) {
        memset(&o, 0, sizeof o);
        epi_fz_put_range(&o, 0, 2, 2);
        epi_fz_put_range(&o, 0, 4, 0);
        epi_fz_put_range(&o, 0, 8, EPI_FMAT_METHOD_EFNS);
        epi_fz_put_range(&o, 0, 39, 39);
        epi_fz_put_range(&o, 0, 2, (uint32_t)k);
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 3, 0);
        epi_fz_put_double(&o, sc.pp1[0]); epi_fz_put_double(&o, sc.pp1[1]);
        epi_fz_put_double(&o, sc.pp2[0]); epi_fz_put_double(&o, sc.pp2[1]);
        for (i = 0; i < sc.n; i++) {
            epi_fz_put_double(&o, sc.x1[2 * i]); epi_fz_put_double(&o, sc.x1[2 * i + 1]);
            epi_fz_put_double(&o, sc.x2[2 * i]); epi_fz_put_double(&o, sc.x2[2 * i + 1]);
        }
        emit("recon", k ? "handle-raw-pp" : "handle-raw-no-pp", &o);
    }
}

/* ------------------------------------------------------------ cameras */

/* cameras_fuzzer.c's decode_camera: fx, fy/fx, skew, principal point */
static void cameras_put_camera(epi_fz_out *o, int fx, double aspect, int skew, int cx, int cy)
{
    epi_fz_put_range(o, 0, 4000, (uint32_t)(fx - 100));
    epi_fz_put_range(o, 0, 400, (uint32_t)floor((aspect - 0.8) / 0.001 + 0.5));
    epi_fz_put_range(o, 0, 100, (uint32_t)(skew + 50));
    epi_fz_put_range(o, 0, 1000, (uint32_t)cx);
    epi_fz_put_range(o, 0, 1000, (uint32_t)cy);
}

static void make_cameras_seeds(void)
{
    static epi_synth_scene sc;
    static epi_fz_out o;
    static const char *names[4] = { "decoded-skew-aspect", "decoded-square", "decoded-one-camera",
                                    "decoded-over-noisy" };
    const double w0[3] = { 0.02, -0.25, 0.03 }, C0[3] = { 1.8, 0.2, 0.4 };
    epi_synth_rng r;
    size_t i;
    int k, c;
    /* mode 1: real cameras and a camera pair, with and without noise */
    for (k = 0; k < 4; k++) {
        memset(&o, 0, sizeof o);
        epi_synth_seed(&r, (uint64_t)(90 + k));
        epi_fz_put_range(&o, 0, 1, 1);
        epi_fz_put_range(&o, 0, 1, k == 3);
        epi_fz_put_range(&o, 0, 9, 9);
        cameras_put_camera(&o, 1100, k == 1 ? 1.0 : 0.97, k == 1 ? 0 : 12, 450, 350);
        epi_fz_put_range(&o, 0, 1, k == 2);
        if (k != 2)
            cameras_put_camera(&o, 1000, k == 1 ? 1.0 : 1.03, k == 1 ? 0 : -7, 430, 370);
        epi_fz_put_range(&o, 0, 64 - 8, 60 - 8); /* 60 points */
        for (c = 0; c < 3; c++)
            epi_fz_put_range(&o, 0, 65536, (uint32_t)floor(w0[c] / 0.6 * 32768.0 + 32768.5));
        for (c = 0; c < 3; c++)
            epi_fz_put_range(&o, 0, 65536, (uint32_t)floor(C0[c] / 2.0 * 32768.0 + 32768.5));
        for (i = 0; i < 3 * 60; i++) {
            uint16_t q = (uint16_t)(65535.0 * epi_synth_uniform(&r));
            memcpy(o.buf + o.size, &q, 2);
            o.size += 2;
        }
        if (k == 3)
            for (i = 0; i < 2 * 60; i++) {
                int16_t q = (int16_t)(20.0 * epi_synth_gauss(&r));
                memcpy(o.buf + o.size, &q, 2);
                o.size += 2;
            }
        emit("cameras", names[k], &o);
    }
    /* mode 0: raw matrices, valid and refused, on the sphere scene */
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    for (k = 0; k < 3; k++) {
        double K[9] = { sc.f1, 0, sc.pp1[0], 0, sc.f1, sc.pp1[1], 0, 0, 1 };
        memset(&o, 0, sizeof o);
        if (k == 1)
            K[8] = 2.0; /* last row not (0, 0, 1) */
        if (k == 2)
            K[4] = NAN;
        for (c = 0; c < 2; c++)
            for (i = 0; i < 9; i++)
                epi_fz_put_double(&o, K[i]);
        for (i = 0; i < sc.n; i++) {
            epi_fz_put_double(&o, sc.x1[2 * i]); epi_fz_put_double(&o, sc.x1[2 * i + 1]);
            epi_fz_put_double(&o, sc.x2[2 * i]); epi_fz_put_double(&o, sc.x2[2 * i + 1]);
        }
        epi_fz_put_range(&o, 0, 1, 0);
        epi_fz_put_range(&o, 0, 1, k > 0);
        epi_fz_put_range(&o, 0, 9, 9);
        emit("cameras", k == 0 ? "raw-square" : (k == 1 ? "raw-last-row" : "raw-nan"), &o);
    }
}

/* ------------------------------------------------------------ io */

static void io_emit_text(const char *name, int which, const char *text)
{
    static epi_fz_out o;
    memset(&o, 0, sizeof o);
    memcpy(o.buf, text, strlen(text));
    o.size = strlen(text);
    epi_fz_put_range(&o, 0, 2, (uint32_t)which);
    emit("io", name, &o);
}

static void make_io_seeds(void)
{
    static epi_synth_scene sc;
    static char text[65536], t1[16384], t2[16384], t3[16384];
    static epi_fz_out o;
    size_t i, pos = 0, p1 = 0, p2 = 0, p3 = 0;
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    /* corr_text: the plain format, then its variants */
    for (i = 0; i < 30; i++)
        pos += (size_t)snprintf(text + pos, sizeof text - pos, "%.6f %.6f %.6f %.6f\n", sc.x1[2 * i],
                                sc.x1[2 * i + 1], sc.x2[2 * i], sc.x2[2 * i + 1]);
    io_emit_text("corr-plain", 0, text);
    pos = (size_t)snprintf(text, sizeof text, "x1,y1,x2,y2\r\n");
    for (i = 0; i < 12; i++)
        pos += (size_t)snprintf(text + pos, sizeof text - pos, "%.17g, %.17g,%.3e ,\t%g\r\n", sc.x1[2 * i],
                                sc.x1[2 * i + 1], sc.x2[2 * i], sc.x2[2 * i + 1]);
    io_emit_text("corr-csv-crlf-header", 0, text);
    io_emit_text("corr-comments", 0,
                 "# two views\n\n  1 2 3 4   # first\n\t-5.5 +6 .7 8.e1\n# end\n9 10 11 12");
    io_emit_text("corr-errors", 0, "1 2 3\n1,,2,3,4\nnan 1 2 3\n0x10 1 2 3\n1e999 1 2 3\ninf 2 3 4\n,1 2 3 4\n");
    io_emit_text("corr-empty-header", 0, "u v u' v'\n# nothing\n");
    /* vgg: one corner table, one track table */
    pos = 0;
    for (i = 0; i < 20; i++)
        pos += (size_t)snprintf(text + pos, sizeof text - pos, "%.3f %.3f\n", sc.x1[2 * i], sc.x1[2 * i + 1]);
    io_emit_text("vgg-corners", 1, text);
    io_emit_text("vgg-tracks", 1, "0 * 2\n1 3 *\n* 0 1\n\n4 -1 0\n");
    io_emit_text("vgg-errors", 1, "1 2\n3\n");
    /* vgg pair: tracks (views 0..2), corners of view 0 and view 1 */
    for (i = 0; i < 20; i++) {
        if (i % 5 == 3)
            p1 += (size_t)snprintf(t1 + p1, sizeof t1 - p1, "%zu * %zu\n", i, i);
        else
            p1 += (size_t)snprintf(t1 + p1, sizeof t1 - p1, "%zu %zu *\n", i, 19 - i);
        p2 += (size_t)snprintf(t2 + p2, sizeof t2 - p2, "%.3f %.3f\n", sc.x1[2 * i], sc.x1[2 * i + 1]);
        p3 += (size_t)snprintf(t3 + p3, sizeof t3 - p3, "%.3f %.3f\n", sc.x2[2 * (19 - i)], sc.x2[2 * (19 - i) + 1]);
    }
    memset(&o, 0, sizeof o);
    memcpy(o.buf, t1, p1);
    memcpy(o.buf + p1, t2, p2);
    memcpy(o.buf + p1 + p2, t3, p3);
    o.size = p1 + p2 + p3;
    epi_fz_put_range(&o, 0, 2, 2);
    epi_fz_put_range(&o, 0, 65535, (uint32_t)p1);
    epi_fz_put_range(&o, 0, 65535, (uint32_t)p2);
    epi_fz_put_range(&o, 0, 7, 1); /* view 0 */
    epi_fz_put_range(&o, 0, 7, 2); /* view 1 */
    emit("io", "vgg-pair", &o);
}

int main(int argc, char **argv)
{
    int k, all = argc < 3;
    if (argc < 2) {
        fprintf(stderr, "usage: %s OUTDIR [fmat_estimate|params|io|recon|cameras ...]\n", argv[0]);
        return 2;
    }
    outdir = argv[1];
    ensure_dir(outdir);
    for (k = 2; k < argc || all; k++) {
        const char *t = all ? "" : argv[k];
        if (all || strcmp(t, "fmat_estimate") == 0)
            make_fmat_seeds();
        if (all || strcmp(t, "params") == 0)
            make_params_seeds();
        if (all || strcmp(t, "io") == 0)
            make_io_seeds();
        if (all || strcmp(t, "recon") == 0)
            make_recon_seeds();
        if (all || strcmp(t, "cameras") == 0)
            make_cameras_seeds();
        if (all)
            break;
    }
    return failures ? 1 : 0;
}
