/* Where the bands' width comes from, against the truth (issue 16):
 * bench-unc-cause, on the virtual-lab trials of the coverage test
 * (unc_test.h: 3D markers, known isotropic noise σ on the dynamic and the
 * static markers). The true error of the analysis is split by the source
 * that made it, each part measured against the virtual lab:
 *   - markers: A(noisy dynamic, TRUE static) − truth, against the band of
 *     the markers source alone about that analysis (spread + the
 *     smoothing's bias term);
 *   - static: A(noisy dynamic, noisy static) − A(noisy dynamic, TRUE
 *     static), against the band of the static source alone;
 *   - both: A(noisy, noisy) − truth, against the band of both (the
 *     coverage test's).
 * Per component: the coverage of each part by its band, the part's RMS
 * error and the band's RMS SD (so a band that is too wide shows which
 * source makes it so), the part's mean error over the realisations (the
 * true bias) and the variance share of each source in the combined band.
 * A benchmark, not a test: it prints figures (README "Uncertainty";
 * `ninja -C build benchmarks`). ARMDYN_UNC_CAUSE_REPS realisations per
 * condition (default 16, the coverage test's seeds), ARMDYN_UNC_CAUSE_ONLY=m
 * one motion (0 lift, 1 reach, 2 sideways, 7 or 11), ARMDYN_UNC_CAUSE_SIGMA=mm one noise
 * level, ARMDYN_UNC_CAUSE_LINEAR=1 the first-order method,
 * ARMDYN_UNC_CAUSE_BOTH=1 only the combined band (the coverage test's, three
 * times faster), ARMDYN_UNC_CAUSE_COMP=j component j per 0.5 s,
 * ARMDYN_UNC_CAUSE_PRONATION=1 the pronation's GCV choice (below);
 * ARMDYN_UNC_PATH=consistent|rts the kinematics (unc_test.h; default: the
 * analysis'). Measured:
 * README "Uncertainty" (why T21x2 over-covered). */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_test.h"
#include "unc_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { P_MARKERS, P_STATIC, P_BOTH, NP };
static const char *const pname[NP] = {"markers", "static", "both"};

typedef struct {
  int in[7], n[7];
  double e2[7], sd2[7];
} Part;

/* Per frame and component of each part: the sum of the errors' squares,
 * of the bands' variances, and the frames inside (for the time bins). */
static double *fe2, *fsd2;
static int *fin;

static AdUncMethod method = AD_UNC_METHOD_MC;
static const double *fe2_base; /* esum of the condition: offsets into fe2 */

/* Adds a part's frames: err = analysis − its truth, sd its band's. */
static void part_add(Part *p, const AdAnalysis *a, const double *val, const double *ref,
                     const AdUncResult *r, double *esum, int *ecnt)
{
  for (size_t f = 0; f < a->n_frames; f++)
    for (int j = 0; a->valid[f] && j < 7; j++) {
      size_t i = f * AD_UNC_N_SERIES + (size_t)(AD_UNC_SERIES_TORQUE + j);
      double e = val[f * AD_NTORQUE + (size_t)j] - ref[f * 7 + (size_t)j];
      double sd = r->sd[i];
      if (!isfinite(e) || !isfinite(sd))
        continue;
      p->in[j] += fabs(e) <= 1.959964 * sd;
      p->n[j]++;
      p->e2[j] += e * e;
      p->sd2[j] += sd * sd;
      size_t o = (size_t)(esum - fe2_base) + f * 7 + (size_t)j;
      fe2[o] += e * e;
      fsd2[o] += sd * sd;
      fin[o] += fabs(e) <= 1.959964 * sd;
      esum[f * 7 + (size_t)j] += e;
      ecnt[f * 7 + (size_t)j]++;
    }
}

static AdUncResult *bands(const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                          const AdAnalysisOptions *o, unsigned sources, int rep)
{
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 60;
  u.method = method;
  u.seed = 7 + (uint64_t)rep;
  u.sources = sources;
  u.sensitivity_samples = 0;
  AdUncResult *r = NULL;
  AdError err;
  AD_CHECK_MSG(ad_unc_run(&r, a, st, dy, o, &u, &err) == AD_OK, "%s", err.message);
  return r;
}

static void run_case(const char *label, int motion, double sigma_m, int n_rep)
{
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  Part part[NP];
  memset(part, 0, sizeof part);
  size_t nn = t->n_frames * 7;
  double *esum = calloc(nn * NP + 1, sizeof(double));
  int *ecnt = calloc(nn * NP + 1, sizeof(int));
  fe2 = calloc(nn * NP + 1, sizeof(double));
  fsd2 = calloc(nn * NP + 1, sizeof(double));
  fin = calloc(nn * NP + 1, sizeof(int));
  fe2_base = esum;
  if (!fe2 || !fsd2 || !fin) {
    free(esum);
    esum = NULL;
  }
  double *mtorque = malloc(sizeof(double) * (t->n_frames * AD_NTORQUE + 1));
  for (int rep = 0; esum && ecnt && mtorque && rep < n_rep; rep++) {
    AdRng rng0;
    ad_rng_seed(&rng0, 1u);
    AdTrc *st, *dy;
    unc_realisation(&st, &dy, t, motion, sigma_m, rep);
    AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng0, 60.0);
    AdAnalysisOptions o = unc_analysis_options();
    AdAnalysis *a = NULL, *am = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    AD_CHECK_MSG(ad_analysis_run(&am, st0, dy, &o, &err) == AD_OK, "%s", err.message);
    if (a && am && a->n_frames == t->n_frames && am->n_frames == t->n_frames) {
      int both_only = getenv("ARMDYN_UNC_CAUSE_BOTH") != NULL;
      AdUncResult *rm = both_only ? NULL : bands(am, st0, dy, &o, AD_UNC_MARKERS, rep);
      AdUncResult *rs = both_only ? NULL : bands(a, st, dy, &o, AD_UNC_STATIC, rep);
      AdUncResult *rb = bands(a, st, dy, &o, AD_UNC_MARKERS | AD_UNC_STATIC, rep);
      /* am's torques as a 7-column truth for the static part. */
      for (size_t f = 0; f < t->n_frames; f++)
        for (int j = 0; j < 7; j++)
          mtorque[f * 7 + (size_t)j] = am->valid[f] ? am->torque[f * AD_NTORQUE + (size_t)j]
                                                    : (double)NAN;
      if (rm)
        part_add(&part[P_MARKERS], am, am->torque, t->torque, rm, esum, ecnt);
      if (rs)
        part_add(&part[P_STATIC], a, a->torque, mtorque, rs, esum + nn, ecnt + nn);
      if (rb)
        part_add(&part[P_BOTH], a, a->torque, t->torque, rb, esum + 2 * nn, ecnt + 2 * nn);
      ad_unc_free(rm);
      ad_unc_free(rs);
      ad_unc_free(rb);
    }
    ad_analysis_free(a);
    ad_analysis_free(am);
    ad_trc_free(st);
    ad_trc_free(st0);
    ad_trc_free(dy);
  }
  for (int p = 0; esum && ecnt && p < NP; p++) {
    printf("%-9s %.0f mm %-7s: coverage %% / RMS error / band SD / true SD / true bias (N.m)",
           label, sigma_m * 1e3, pname[p]);
    for (int j = 0; j < 7; j++) {
      Part *q = &part[p];
      double b2 = 0.0, v = 0.0;
      int nf = 0;
      for (size_t f = 0; f < t->n_frames; f++) {
        size_t o = (size_t)p * nn + f * 7 + (size_t)j;
        int c = ecnt[o];
        if (c < 2)
          continue;
        double m = esum[o] / c, var = (fe2[o] - c * m * m) / (c - 1);
        b2 += m * m - var / c;
        v += var;
        nf++;
      }
      if (q->n[j] > 0 && nf > 0)
        printf("  %s %.1f/%.4f/%.4f/%.4f/%.4f", unc_tnames[j], 100.0 * q->in[j] / q->n[j],
               sqrt(q->e2[j] / q->n[j]), sqrt(q->sd2[j] / q->n[j]), sqrt(v / nf),
               sqrt(fmax(b2 / nf, 0.0)));
    }
    printf("\n");
  }
  /* ARMDYN_UNC_CAUSE_COMP=j: component j of the markers part in 12 time
   * bins: coverage, true SD, true bias and band SD. */
  const char *cs = getenv("ARMDYN_UNC_CAUSE_COMP");
  for (int j = cs ? atoi(cs) : -1; esum && j >= 0 && j < 7; j = 7) {
    size_t nb = t->n_frames / 12;
    /* With ARMDYN_UNC_CAUSE_BOTH the combined band's part (the only one run). */
    size_t po = getenv("ARMDYN_UNC_CAUSE_BOTH") ? (size_t)P_BOTH * nn : 0;
    printf("%s, %s part, per 0.5 s: coverage %% / true SD / true bias / band SD\n",
           unc_tnames[j], po ? "both" : "markers");
    for (size_t b = 0; b < 12; b++) {
      double b2 = 0.0, v = 0.0, sd2 = 0.0;
      int nf = 0, cin = 0, cn = 0;
      for (size_t f = b * nb; f < (b + 1) * nb; f++) {
        size_t o = po + f * 7 + (size_t)j;
        int c = ecnt[o];
        if (c < 2)
          continue;
        double m = esum[o] / c, var = (fe2[o] - c * m * m) / (c - 1);
        b2 += m * m - var / c;
        v += var;
        sd2 += fsd2[o] / c;
        cin += fin[o];
        cn += c;
        nf++;
      }
      if (nf > 0)
        printf("  %4.1f s %5.1f %.4f %.4f %.4f\n", (double)(b * nb) / 60.0, 100.0 * cin / cn,
               sqrt(v / nf), sqrt(fmax(b2 / nf, 0.0)), sqrt(sd2 / nf));
    }
  }
  free(esum);
  free(ecnt);
  free(fe2);
  free(fsd2);
  free(fin);
  free(mtorque);
  ad_vlab_trial_free(t);
}

/* ARMDYN_UNC_CAUSE_PRONATION=1: the pronation smoothing's GCV cut-off of
 * the data (x + e, over the realisations) against that of the bootstrap's
 * samples (Sy + e′ about each realisation's smoothed markers), and the
 * markers' cut-off range: is the samples' smoothing chosen as the data's? */
static void pronation_choice(int motion, double sigma_m, int n_rep, int n_draw)
{
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  double ld = 0.0, ld2 = 0.0, lb = 0.0, lb2 = 0.0, md = 0.0, mb = 0.0;
  int nd = 0, nb = 0, nc2 = 0;
  double lc = 0.0, lc2 = 0.0;
  for (int rep = 0; rep < n_rep; rep++) {
    AdRng rng;
    ad_rng_seed(&rng, 1000u + (unsigned)motion * 97u + (unsigned)(sigma_m * 1e4) * 13u +
                          (unsigned)rep);
    AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma_m, &rng, 60.0);
    AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
    AdAnalysisOptions o = unc_analysis_options();
    AdPronationProbe probe = {NULL, NULL, NULL, NAN, NULL};
    o.smooth.pronation_probe = &probe;
    AdAnalysis *a = NULL;
    if (ad_analysis_run(&a, st, dy, &o, &err) == AD_OK && probe.cutoff_hz > 0.0) {
      ld += log(probe.cutoff_hz);
      ld2 += log(probe.cutoff_hz) * log(probe.cutoff_hz);
      md += a->kin->cutoff_min_hz;
      nd++;
    }
    ad_analysis_free(a);
    AdTrc *base = ad_unc_trc_clone(dy), *z = ad_unc_trc_clone(dy);
    double sig = 0.0;
    size_t nc = dy->n_frames * dy->n_markers * 3;
    if (base && z) {
      memcpy(base->xyz_m, dy->xyz_m, sizeof(double) * nc);
      ad_unc_smooth_markers(&sig, base, NULL, NULL, dy, &o.protocol, &o.smooth, &err);
    }
    size_t n = dy->n_frames;
    double *pd = malloc(sizeof(double) * 5 * (n + 1)), *spd = pd + n + 1, *pb = spd + n + 1;
    double *pz = pb + n + 1, *pin = pz + n + 1;
    unsigned char *pres = malloc(2 * (n + 1)), *val = pres + n + 1;
    AdSmoother *w = ad_smoother_new(n);
    /* the data's refit pronation and its smoothing at the data's cut-off */
    probe.sig_out = pd;
    AdAnalysis *a0 = NULL;
    double fcd = NAN;
    if (ad_analysis_run(&a0, st, dy, &o, &err) == AD_OK)
      fcd = probe.cutoff_hz;
    ad_analysis_free(a0);
    for (size_t f = 0; f < n; f++)
      pres[f] = isfinite(pd[f]);
    AdSmoothOptions so = o.smooth;
    so.method = AD_SMOOTH_SPLINE_CUTOFF;
    so.cutoff_hz = fcd;
    so.pronation_probe = NULL;
    for (size_t f = 0; f < n; f++)
      pz[f] = pres[f] ? pd[f] : 0.0;
    ad_smooth(w, &so, 60.0, n, pz, pres, spd, NULL, NULL, val, NULL, NULL);
    probe.sig_out = pb;
    a0 = NULL;
    if (base)
      ad_analysis_run(&a0, st, base, &o, &err);
    ad_analysis_free(a0);
    for (int k = 0; base && z && k < n_draw; k++) {
      for (size_t i = 0; i < nc; i++)
        z->xyz_m[i] = base->xyz_m[i] + sig * ad_rng_gauss(&rng);
      probe.cutoff_hz = NAN;
      probe.sig_out = pz;
      probe.sig_in = NULL;
      AdAnalysis *b = NULL;
      if (ad_analysis_run(&b, st, z, &o, &err) == AD_OK && probe.cutoff_hz > 0.0) {
        lb += log(probe.cutoff_hz);
        lb2 += log(probe.cutoff_hz) * log(probe.cutoff_hz);
        mb += b->kin->cutoff_min_hz;
        nb++;
      }
      ad_analysis_free(b);
      /* the same draw, its refit's noise about the base's refit added to
       * the data's pronation smoothed at the data's cut-off */
      for (size_t f = 0; f < n; f++)
        pin[f] = pz[f] - pb[f] + spd[f];
      probe.sig_in = pin;
      probe.sig_out = NULL;
      b = NULL;
      if (ad_analysis_run(&b, st, z, &o, &err) == AD_OK && probe.cutoff_hz > 0.0) {
        lc += log(probe.cutoff_hz);
        lc2 += log(probe.cutoff_hz) * log(probe.cutoff_hz);
        nc2++;
      }
      probe.sig_in = NULL;
      ad_analysis_free(b);
    }
    ad_smoother_free(w);
    free(pd);
    free(pres);
    probe.sig_out = NULL;
    ad_trc_free(base);
    ad_trc_free(z);
    ad_trc_free(st);
    ad_trc_free(dy);
  }
  if (nd > 1 && nb > 1)
    printf("motion %d, %.0f mm: pronation cut-off, data %.3f Hz (ln SD %.2f, %d), samples %.3f Hz "
           "(ln SD %.2f, %d); lowest marker cut-off data %.2f, samples %.2f Hz\n",
           motion, sigma_m * 1e3, exp(ld / nd), sqrt(fmax(ld2 / nd - (ld / nd) * (ld / nd), 0.0)),
           nd, exp(lb / nb), sqrt(fmax(lb2 / nb - (lb / nb) * (lb / nb), 0.0)), nb, md / nd,
           mb / nb);
  if (nc2 > 1)
    printf("   samples with the pronation's own base: %.3f Hz (ln SD %.2f, %d)\n", exp(lc / nc2),
           sqrt(fmax(lc2 / nc2 - (lc / nc2) * (lc / nc2), 0.0)), nc2);
  ad_vlab_trial_free(t);
}

static void pronation_case(const char *label, int motion, double sigma_m, int n_rep)
{
  (void)label;
  pronation_choice(motion, sigma_m, n_rep, 8);
}

int main(void)
{
  int n_rep = 16;
  const char *e = getenv("ARMDYN_UNC_CAUSE_REPS");
  if (e && atoi(e) > 0)
    n_rep = atoi(e);
  if (getenv("ARMDYN_UNC_CAUSE_LINEAR"))
    method = AD_UNC_METHOD_LINEAR;
  printf("method: %s, %d realisations per condition\n",
         method == AD_UNC_METHOD_LINEAR ? "first order" : "Monte Carlo (60 samples)", n_rep);
  unc_each_condition(getenv("ARMDYN_UNC_CAUSE_ONLY"), getenv("ARMDYN_UNC_CAUSE_SIGMA"), n_rep,
                     getenv("ARMDYN_UNC_CAUSE_PRONATION") ? pronation_case : run_case);
  return ad_test_finish();
}
