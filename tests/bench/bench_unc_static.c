/* bench-unc-static — the static trial's part of the bands, step by step
 * (issue 16): is each quantity that the static trial measures spread as
 * much under the Monte Carlo's static samples as across realisations of
 * the static trial itself?
 *
 * On the coverage test's virtual-lab trials (unc_test.h: 30 static frames,
 * isotropic noise σ per coordinate), for each of D realisations of the
 * dynamic trial, K realisations of the static trial (the truth: their
 * spread is what a static trial's error does, the dynamic trial held) and,
 * about each of the first J of those, M samples as the Monte Carlo makes
 * them (mc_samples.c: every static frame's coordinates + N(0, σ_s²), σ_s
 * the trial's own scatter, ad_unc_static_scatter; the dynamic trial the
 * data's; the nominal's RTS levels, AdUncOptions.rts_nominal_levels).
 * Per step, the truth's SD (pooled over the D dynamic trials), the
 * samples' SD (pooled over the D × J), their ratio, and the mean error
 * of each (truth: the K realisations' mean less the exact static trial's
 * value; samples: their mean shift from the analysis of their base):
 *   - the static trial (ad_static_trial_build): the shoulder centre in the
 *     lab, the elbow, wrist and hand centres, the 3 segment lengths, α,
 *     the 3 anatomical frames (small rotation from the exact trial's, rad)
 *     and the 9 followed markers' offsets on their segments;
 *   - the analysis: the RTS kinematics' 7 equivalent cut-offs (recorded),
 *     the 7 joint angles and the 7 torques per frame (RMS over frames).
 * A benchmark, not a test: it prints figures (README "Uncertainty").
 * ARMDYN_UNC_STATIC_ONLY=m the motion (0 lift, 1 reach (default), 2
 * sideways, 7, 11), ARMDYN_UNC_STATIC_SIGMA=mm (3), ARMDYN_UNC_STATIC_DKJM=
 * D,K,J,M (4,64,8,60: README "Uncertainty", 17 s CPU), ARMDYN_UNC_PATH,
 * ARMDYN_UNC_RTS_LEVELS (unc_test.h). */
#include "ad_test.h"
#include "armdyn/kinematics.h"
#include "armdyn/pose.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The static trial's scalars: shoulder centre (lab) 3, elbow/wrist/hand
 * centres 9, lengths 3, α 1, frames 9, offsets 27. */
enum { G_ORIGIN, G_JOINTS, G_LENGTHS, G_ALPHA, G_AXES, G_OFFSETS, NG };
static const char *const gname[NG] = {"shoulder centre (lab)", "elbow, wrist, hand centres",
                                      "segment lengths", "valgus angle",
                                      "anatomical frames (rad)", "marker offsets"};
static const int gsize[NG] = {3, 9, 3, 1, 9, 27};
#define NSC 52
/* Per frame: joint angles (rad) and torques (N·m); then the 7 cut-offs. */
#define NSER 14

typedef struct {
  double s1, s2; /* sums of the values */
  int n;
} Acc;

static void acc_add(Acc *a, double v)
{
  if (!isfinite(v))
    return;
  a->s1 += v;
  a->s2 += v * v;
  a->n++;
}

static double acc_var(const Acc *a)
{
  if (a->n < 2)
    return NAN;
  double m = a->s1 / a->n;
  return fmax((a->s2 - a->n * m * m) / (a->n - 1), 0.0);
}

static void static_scalars(double *x, const AdStaticTrial *s, const AdStaticTrial *ref)
{
  int i = 0;
  x[i++] = s->origin_lab.x, x[i++] = s->origin_lab.y, x[i++] = s->origin_lab.z;
  for (int j = 1; j < 4; j++)
    x[i++] = s->joint[j].x, x[i++] = s->joint[j].y, x[i++] = s->joint[j].z;
  for (int j = 0; j < 3; j++)
    x[i++] = s->length_m[j];
  x[i++] = s->alpha_rad;
  for (int j = 0; j < 3; j++) {
    /* the small rotation R_refᵀ R, as a vector */
    AdMat3 d = ad_m3_mul(ad_m3_transpose(ref->R_ground_anat[j]), s->R_ground_anat[j]);
    x[i++] = 0.5 * (d.m[2][1] - d.m[1][2]);
    x[i++] = 0.5 * (d.m[0][2] - d.m[2][0]);
    x[i++] = 0.5 * (d.m[1][0] - d.m[0][1]);
  }
  for (int j = 0; j < 3; j++)
    for (int k = 0; k < 3; k++)
      x[i++] = s->marker_anat[j][k].x, x[i++] = s->marker_anat[j][k].y,
      x[i++] = s->marker_anat[j][k].z;
}

/* ser (nf × NSER) from analysis a; NaN where not valid. */
static void series(double *ser, const AdAnalysis *a, size_t nf)
{
  for (size_t f = 0; f < nf; f++)
    for (int j = 0; j < 7; j++) {
      int ok = f < a->n_frames && a->valid[f];
      ser[f * NSER + (size_t)j] = ok ? a->kin->theta[f * 7 + (size_t)j] : (double)NAN;
      ser[f * NSER + 7 + (size_t)j] = ok ? a->torque[f * AD_NTORQUE + (size_t)j] : (double)NAN;
    }
}

/* The pooled SD of nv accumulators' variances (mean variance's root). */
typedef struct {
  double v, b2; /* summed variance, summed squared mean error */
  int n, nb;
} Pool;

static void pool_add(Pool *p, double var, double bias2)
{
  if (isfinite(var)) {
    p->v += var;
    p->n++;
  }
  if (isfinite(bias2)) {
    p->b2 += bias2;
    p->nb++;
  }
}

static double pool_sd(const Pool *p)
{
  return p->n > 0 ? sqrt(p->v / p->n) : (double)NAN;
}

static double pool_bias(const Pool *p)
{
  return p->nb > 0 ? sqrt(fmax(p->b2 / p->nb, 0.0)) : (double)NAN;
}

/* Into p[j] (j < stride), for each of n rows of acc: its variance and its
 * mean's squared shift from ref (less the mean's own variance). */
static void pool_accs(Pool *p, const Acc *acc, const double *ref, size_t n, int stride)
{
  for (size_t f = 0; f < n; f++)
    for (int j = 0; j < stride; j++) {
      const Acc *q = &acc[f * (size_t)stride + (size_t)j];
      double mb = q->n ? q->s1 / q->n - ref[f * (size_t)stride + (size_t)j] : (double)NAN;
      pool_add(&p[j], acc_var(q), q->n > 1 ? mb * mb - acc_var(q) / q->n : (double)NAN);
    }
}

static void run(int motion, double sigma, int D, int K, int J, int M)
{
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  size_t nf = t->n_frames;
  AdAnalysisOptions o = unc_analysis_options();
  int lv_mode = unc_rts_levels(ad_unc_default_options().rts_nominal_levels);
  AdRng rng0;
  ad_rng_seed(&rng0, 1u);
  AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng0, 60.0);
  AdStaticTrial ref;
  AD_CHECK(ad_static_trial_build(&ref, st0, &o.protocol, o.side, &err) == AD_OK);
  /* truth and samples, per scalar / frame-series / cut-off */
  Pool pt_sc[NSC], ps_sc[NSC], pt_se[NSER], ps_se[NSER], pt_fc[7], ps_fc[7];
  memset(pt_sc, 0, sizeof pt_sc), memset(ps_sc, 0, sizeof ps_sc);
  memset(pt_se, 0, sizeof pt_se), memset(ps_se, 0, sizeof ps_se);
  memset(pt_fc, 0, sizeof pt_fc), memset(ps_fc, 0, sizeof ps_fc);
  double sig_s = 0.0;
  int n_sig = 0;
  double *ser = malloc(sizeof(double) * (nf * NSER + 1));
  double *ser0 = malloc(sizeof(double) * (nf * NSER + 1));
  double *serb = malloc(sizeof(double) * (nf * NSER + 1));
  Acc *at = calloc(nf * NSER + 1, sizeof(Acc)), *as = calloc(nf * NSER + 1, sizeof(Acc));
  for (int d = 0; ser && ser0 && serb && at && as && d < D; d++) {
    AdRng rng;
    ad_rng_seed(&rng, 1000u + (unsigned)motion * 97u + (unsigned)(sigma * 1e4) * 13u +
                          (unsigned)d);
    AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma, &rng, 60.0);
    AdAnalysis *a0 = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a0, st0, dy, &o, &err) == AD_OK, "%s", err.message);
    if (!a0) {
      ad_trc_free(dy);
      continue;
    }
    series(ser0, a0, nf);
    AdRtsLevels lv0 = {0, {0}, {0}, {0}, NULL, 0};
    ad_unc_rts_levels(&lv0, st0, dy, nf, &o, 1, NULL);
    Acc asc[NSC], afc[7];
    memset(asc, 0, sizeof asc), memset(afc, 0, sizeof afc);
    memset(at, 0, sizeof(Acc) * nf * NSER);
    for (int k = 0; k < K; k++) {
      AdRng rs;
      ad_rng_seed(&rs, 5000u + 7919u * (unsigned)d + (unsigned)k);
      AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma, &rs, 60.0);
      AdStaticTrial sk;
      double x[NSC];
      if (ad_static_trial_build(&sk, st, &o.protocol, o.side, &err) == AD_OK) {
        static_scalars(x, &sk, &ref);
        for (int i = 0; i < NSC; i++)
          acc_add(&asc[i], x[i]);
      }
      AdAnalysis *a = NULL;
      AdRtsLevels lv = {0, {0}, {0}, {0}, NULL, 0};
      o.smooth.rts_levels = o.path == AD_KIN_RTS ? &lv : NULL;
      if (ad_analysis_run(&a, st, dy, &o, &err) == AD_OK) {
        series(ser, a, nf);
        for (size_t i = 0; i < nf * NSER; i++)
          acc_add(&at[i], ser[i]);
        for (int j = 0; lv.have && j < 7; j++)
          acc_add(&afc[j], lv.fc[j]);
      }
      o.smooth.rts_levels = NULL;
      /* The samples about this static trial, as mc_samples.c makes them. */
      if (k < J && a) {
        double ss = ad_unc_static_scatter(st, &o.protocol);
        sig_s += ss * ss;
        n_sig++;
        AdRtsLevels lvn = {0, {0}, {0}, {0}, NULL, 0};
        int use_lv = ad_unc_rts_levels(&lvn, st, dy, nf, &o, lv_mode, NULL);
        Acc bsc[NSC], bfc[7];
        memset(bsc, 0, sizeof bsc), memset(bfc, 0, sizeof bfc);
        memset(as, 0, sizeof(Acc) * nf * NSER);
        series(serb, a, nf);
        AdTrc *sm = ad_unc_trc_clone(st);
        for (int m = 0; sm && m < M; m++) {
          AdRng rm;
          ad_rng_seed(&rm, 7u ^ (0x9e3779b97f4a7c15ull * (uint64_t)(m + 1 + 1000 * k)));
          size_t nc = st->n_frames * st->n_markers;
          for (size_t i = 0; i < nc * 3; i++)
            sm->xyz_m[i] = st->xyz_m[i] + ss * ad_rng_gauss(&rm);
          AdStaticTrial sb;
          if (ad_static_trial_build(&sb, sm, &o.protocol, o.side, &err) == AD_OK) {
            static_scalars(x, &sb, &ref);
            for (int i = 0; i < NSC; i++)
              acc_add(&bsc[i], x[i]);
          }
          AdRtsLevels lvm = {0, {0}, {0}, {0}, NULL, 0};
          o.smooth.rts_levels = use_lv ? &lvn : o.path == AD_KIN_RTS ? &lvm : NULL;
          AdAnalysis *b = NULL;
          if (ad_analysis_run(&b, sm, dy, &o, &err) == AD_OK) {
            series(ser, b, nf);
            for (size_t i = 0; i < nf * NSER; i++)
              acc_add(&as[i], ser[i]);
            for (int j = 0; !use_lv && lvm.have && j < 7; j++)
              acc_add(&bfc[j], lvm.fc[j]);
          }
          o.smooth.rts_levels = NULL;
          ad_analysis_free(b);
        }
        ad_trc_free(sm);
        free(lvn.qw);
        /* samples: variance, and the mean shift from their base */
        static_scalars(x, &sk, &ref);
        pool_accs(ps_sc, bsc, x, 1, NSC);
        for (int j = 0; j < 7; j++)
          pool_add(&ps_fc[j], acc_var(&bfc[j]), NAN);
        pool_accs(ps_se, as, serb, nf, NSER);
      }
      ad_analysis_free(a);
      ad_trc_free(st);
    }
    /* truth: variance over the K, and the mean error from the exact trial */
    double x0[NSC];
    static_scalars(x0, &ref, &ref);
    pool_accs(pt_sc, asc, x0, 1, NSC);
    for (int j = 0; j < 7; j++)
      pool_add(&pt_fc[j], acc_var(&afc[j]),
               afc[j].n ? pow(afc[j].s1 / afc[j].n - lv0.fc[j], 2) : (double)NAN);
    pool_accs(pt_se, at, ser0, nf, NSER);
    ad_analysis_free(a0);
    ad_trc_free(dy);
  }
  printf("motion %d, %.1f mm, %s, levels %d: %d dynamic trials x %d static (truth), %d x %d "
         "samples each; sigma_s/sigma %.3f\n",
         motion, sigma * 1e3, o.path == AD_KIN_RTS ? "rts" : "consistent", lv_mode, D, K, J, M,
         n_sig ? sqrt(sig_s / n_sig) / sigma : (double)NAN);
  printf("%-28s %12s %12s %7s %12s %12s\n", "step", "truth SD", "samples SD", "ratio",
         "truth bias", "samples bias");
  int i0 = 0;
  for (int g = 0; g < NG; g++) {
    double vt = 0.0, vs = 0.0, bt = 0.0, bs = 0.0, rmin = HUGE_VAL, rmax = 0.0;
    for (int i = i0; i < i0 + gsize[g]; i++) {
      double a = pool_sd(&pt_sc[i]), b = pool_sd(&ps_sc[i]);
      vt += a * a, vs += b * b;
      bt += pow(pool_bias(&pt_sc[i]), 2), bs += pow(pool_bias(&ps_sc[i]), 2);
      if (a > 1e-12) {
        rmin = fmin(rmin, b / a);
        rmax = fmax(rmax, b / a);
      }
    }
    int n = gsize[g];
    printf("%-28s %12.3g %12.3g %7.3f %12.3g %12.3g  (per scalar %.2f-%.2f)\n", gname[g],
           sqrt(vt / n), sqrt(vs / n), sqrt(vs / vt), sqrt(bt / n), sqrt(bs / n), rmin, rmax);
    i0 += gsize[g];
  }
  for (int j = 0; j < 7; j++)
    printf("cut-off %d (Hz)%14s %12.3g %12.3g %7.3f %12.3g\n", j, "", pool_sd(&pt_fc[j]),
           pool_sd(&ps_fc[j]), pool_sd(&ps_fc[j]) / pool_sd(&pt_fc[j]), pool_bias(&pt_fc[j]));
  for (int j = 0; j < NSER; j++)
    printf("%-6s %d %-19s %12.4g %12.4g %7.3f %12.4g %12.4g\n", j < 7 ? "angle" : unc_tnames[j - 7],
           j % 7, j < 7 ? "(rad, RMS frames)" : "(N.m)",
           pool_sd(&pt_se[j]), pool_sd(&ps_se[j]), pool_sd(&ps_se[j]) / pool_sd(&pt_se[j]),
           pool_bias(&pt_se[j]), pool_bias(&ps_se[j]));
  free(ser);
  free(ser0);
  free(serb);
  free(at);
  free(as);
  ad_trc_free(st0);
  ad_vlab_trial_free(t);
}

int main(void)
{
  int motion = 1, D = 4, K = 64, J = 8, M = 60;
  double sigma = 3e-3;
  const char *e = getenv("ARMDYN_UNC_STATIC_ONLY");
  if (e)
    motion = atoi(e);
  if ((e = getenv("ARMDYN_UNC_STATIC_SIGMA")))
    sigma = atof(e) * 1e-3;
  if ((e = getenv("ARMDYN_UNC_STATIC_DKJM")))
    sscanf(e, "%d,%d,%d,%d", &D, &K, &J, &M);
  if (D < 1 || K < 2 || J < 0 || J > K || M < 2 || !(sigma > 0.0)) {
    fprintf(stderr, "bench-unc-static: bad ARMDYN_UNC_STATIC_* settings\n");
    return 2;
  }
  run(motion, sigma, D, K, J, M);
  return ad_test_finish();
}
