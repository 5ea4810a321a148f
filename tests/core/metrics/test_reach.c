/* test_reach.c — reach speed, phases, speed peaks and SPARC against
 * analytic truth: a minimum-jerk reach x = D (10τ³ − 15τ⁴ + 6τ⁵) has its
 * peak speed 1.875 D/T at τ = ½ and crosses 5 % of it where
 * 30 τ²(1 − τ)² = 0.05 · 1.875; a Gaussian speed profile has the Gaussian
 * magnitude spectrum exp(−2π²σ²f²), whose arc length is integrated here
 * by quadrature; SPARC's invariance to amplitude and duration; the
 * statistics and work of signals known in closed form; gaps.
 */
#include "ad_test.h"

#include "armdyn/metrics.h"

#define MAXN 4000

/* Minimum-jerk reach from a to b during [t0, t0 + T], at rest outside. */
static AdVec3 minjerk(AdVec3 a, AdVec3 b, double t0, double T, double t)
{
  double u = (t - t0) / T;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  double s = u * u * u * (10 - 15 * u + 6 * u * u);
  return ad_v3_add(a, ad_v3_scale(ad_v3_sub(b, a), s));
}

/* τ where the minimum-jerk speed is `frac` of its peak (first half). */
static double tau_at(double frac)
{
  double c = sqrt(frac * 1.875 / 30.0); /* τ(1 − τ) */
  return 0.5 * (1.0 - sqrt(1.0 - 4.0 * c));
}

static void test_minimum_jerk(void)
{
  static const double rates[] = {50, 60, 100, 240};
  static const double dist[] = {0.15, 0.4, 0.7};
  static const double dur[] = {0.5, 1.0, 2.2};
  static double t[MAXN];
  static AdVec3 h[MAXN];
  for (int r = 0; r < 4; r++)
    for (int d = 0; d < 3; d++)
      for (int k = 0; k < 3; k++) {
        double fs = rates[r], D = dist[d], T = dur[k], t0 = 0.8;
        size_t n = (size_t)((t0 + T + 1.0) * fs);
        AdVec3 a = ad_v3(0.2, -0.1, -0.3);
        AdVec3 b = ad_v3_add(a, ad_v3_scale(ad_v3_unit(ad_v3(0.8, 0.3 * d, 0.5 - k)), D));
        for (size_t i = 0; i < n; i++) {
          t[i] = 0.013 + (double)i / fs;
          h[i] = minjerk(a, b, t0, T, t[i]);
        }
        AdMetricsInput in = {0};
        in.n_frames = n;
        in.time_s = t;
        in.hand = h;
        AdTrialMetrics m;
        AD_CHECK(ad_metrics_trial(&m, &in, NULL, NULL) == AD_OK);
        /* The documented threshold: 5 % of the peak, at least 0.02 m/s. */
        double vpk = 1.875 * D / T, tau = tau_at(fmax(0.05 * vpk, 0.02) / vpk);
        AD_CHECK(m.n_phases == 1);
        /* The samples straddle the peak (half a sample off at most: −2h²
         * relative, h = 1/(fs T)) and central differences add −(8/3)h². */
        double h2 = 1.0 / (fs * T);
        AD_CHECK(m.peak_hand_speed_m_s <= vpk);
        AD_CHECK_REL(m.peak_hand_speed_m_s, vpk, 4.7 * h2 * h2 + 1e-9, 0);
        AD_CHECK_ABS(m.movement_time_s, T * (1 - 2 * tau), 0.5 / fs);
        AD_CHECK_ABS(m.time_to_peak_speed_s, T * (0.5 - tau), 0.75 / fs);
        AD_CHECK_ABS(m.t_peak_hand_speed_s, t0 + T / 2, 0.5 / fs + 1e-9);
        AD_CHECK(m.n_speed_peaks == 1);
        AD_CHECK_ABS(m.speed_threshold_m_s, fmax(0.05 * m.peak_hand_speed_m_s, 0.02), 1e-12);
        /* Path length inside the phase: the distance between the crossings. */
        double s_in = 1 - 2 * (tau * tau * tau * (10 - 15 * tau + 6 * tau * tau));
        AD_CHECK_REL(m.phase[0].path_length_m, D * s_in, 0.02, 0);
        AD_CHECK_REL(m.trial.path_length_m, D, 5e-3, 0);
        AD_CHECK(m.sparc < -1.0 && m.sparc > -2.5);
      }
}

static void test_two_phases_and_peaks(void)
{
  /* Reach out, rest 1 s, come back in two overlapping submovements. */
  static double t[MAXN];
  static AdVec3 h[MAXN];
  double fs = 100;
  size_t n = 600;
  AdVec3 a = ad_v3(0, 0, 0), b = ad_v3(0.4, 0, 0), c = ad_v3(0.2, 0.05, 0);
  for (size_t i = 0; i < n; i++) {
    t[i] = (double)i / fs;
    AdVec3 p = minjerk(a, b, 0.5, 1.0, t[i]);
    if (t[i] > 2.5) /* b → c, then c → a starting 0.6 s later */
      p = ad_v3_add(minjerk(b, c, 2.5, 0.8, t[i]), ad_v3_sub(minjerk(c, a, 3.1, 0.8, t[i]), c));
    h[i] = p;
  }
  AdMetricsInput in = {0};
  in.n_frames = n;
  in.time_s = t;
  in.hand = h;
  AdTrialMetrics m;
  AD_CHECK(ad_metrics_trial(&m, &in, NULL, NULL) == AD_OK);
  AD_CHECK(m.n_phases == 2);
  AD_CHECK(m.primary == 0 || m.primary == 1);
  if (m.n_phases == 2) {
    AD_CHECK(m.phase[0].end_s < 1.6 && m.phase[1].start_s > 2.5);
    AD_CHECK(m.phase[0].n_speed_peaks == 1);
    AD_CHECK(m.phase[1].n_speed_peaks == 2);
    /* The compound movement is less smooth. */
    AD_CHECK(m.phase[1].sparc < m.phase[0].sparc);
  }
  /* A gap in the middle of the first reach: the speed there is unknown,
   * not interpolated; the phase is cut in two or the figures skip it. */
  unsigned char valid[600];
  for (size_t i = 0; i < n; i++)
    valid[i] = !(i >= 95 && i <= 105);
  in.valid = valid;
  AD_CHECK(ad_metrics_trial(&m, &in, NULL, NULL) == AD_OK);
  AD_CHECK(m.n_valid == n - 11);
  for (size_t p = 0; p < m.n_phases; p++)
    AD_CHECK(!(m.phase[p].t_peak_speed_s > 0.945 && m.phase[p].t_peak_speed_s < 1.055));
}

/* Arc length of exp(−2π²σ²f²) on [0, fc] with the axis divided by fc. */
static double gauss_arc(double sigma, double fc)
{
  int N = 200000;
  double sum = 0.0, h = fc / N, k = 2 * AD_PI * AD_PI * sigma * sigma;
  for (int i = 0; i <= N; i++) {
    double f = i * h, d = -2 * k * f * exp(-k * f * f);
    double g = sqrt(1.0 / (fc * fc) + d * d);
    sum += (i == 0 || i == N ? 0.5 : 1.0) * g;
  }
  return sum * h;
}

static void test_sparc_gaussian(void)
{
  static const double sigmas[] = {0.02, 0.05, 0.1, 0.25};
  static const double rates[] = {60, 100, 200};
  static double v[MAXN], work[1 << 17];
  for (int s = 0; s < 4; s++)
    for (int r = 0; r < 3; r++) {
      double sig = sigmas[s], fs = rates[r];
      size_t n = (size_t)(12 * sig * fs) + 1;
      for (size_t i = 0; i < n; i++) {
        double tt = (double)i / fs - 6 * sig;
        v[i] = 0.8 * exp(-tt * tt / (2 * sig * sig));
      }
      AD_CHECK(ad_sparc_work_size(n, 4) <= sizeof work / sizeof work[0]);
      double got = ad_sparc(v, n, fs, 10.0, 0.05, 4, work);
      /* The cut-off: the last spectral line ≤ 10 Hz above 0.05. */
      size_t N = 16; /* 2^(ceil(log2 n) + 4) */
      while (N < 16 * n)
        N *= 2;
      double df = fs / (double)N;
      double fc_true = sqrt(log(20.0) / (2 * AD_PI * AD_PI * sig * sig));
      double fc = fc_true > 10.0 ? floor(10.0 / df + 1e-9) * df : floor(fc_true / df) * df;
      double want = -gauss_arc(sig, fc);
      AD_CHECK_REL(got, want, 2e-4, 0);
    }
}

static void test_sparc_invariance(void)
{
  /* Minimum-jerk speed profiles of any amplitude and duration have the
   * same SPARC (the spectrum is normalised and the axis scaled by f_c),
   * as long as the cut-off stays below 10 Hz. */
  static double v[MAXN], work[1 << 17];
  double ref = NAN;
  static const double T[] = {0.6, 1.0, 1.7};
  static const double A[] = {0.1, 1.0, 3.0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double fs = 100;
      size_t n = (size_t)(T[i] * fs) + 1;
      for (size_t k = 0; k < n; k++) {
        double u = (double)k / (double)(n - 1);
        v[k] = A[j] * 30 * u * u * (1 - u) * (1 - u) / T[i];
      }
      double s = ad_sparc(v, n, fs, 10.0, 0.05, 4, work);
      if (isnan(ref))
        ref = s;
      AD_CHECK_REL(s, ref, 5e-3, 0);
      AD_CHECK_MSG(s < -1.395 && s > -1.41, "%g", s); /* −1.400 to −1.406 for minimum jerk */
    }
  AD_CHECK(isnan(ad_sparc(v, 5, 100, 10, 0.05, 4, work)));
}

static void test_stats_and_work(void)
{
  /* Frames with a sinusoidal elbow moment M = 2 sin(ωt) and a flexion rate
   * of cos(ωt): power 2 sin cos = sin(2ωt); its positive work over one
   * period of M is 2 × ∫ over half a period of sin(2ωt)⁺ = 2/ω. */
  static double t[MAXN], ang[MAXN * 7], rate[MAXN * 7], mom[MAXN * 7], tor[MAXN * 7];
  static unsigned char valid[MAXN];
  double w = 2 * AD_PI, fs = 1000;
  size_t n = 1001;
  for (size_t i = 0; i < n; i++) {
    t[i] = (double)i / fs;
    for (int k = 0; k < 7; k++) {
      ang[i * 7 + k] = rate[i * 7 + k] = mom[i * 7 + k] = 0;
      tor[i * 7 + k] = k == 3 ? 1.0 + t[i] : 0.0;
    }
    ang[i * 7 + AD_JA_ELBOW_FLEXION] = sin(w * t[i]) / w;
    rate[i * 7 + AD_JA_ELBOW_FLEXION] = cos(w * t[i]);
    mom[i * 7 + AD_MOM_ELBOW_FLEXION] = 2 * sin(w * t[i]);
    valid[i] = 1;
  }
  valid[500] = 0; /* an excluded frame in the middle, with a wild value */
  tor[500 * 7 + 3] = 1e9;
  AdMetricsInput in = {0};
  in.n_frames = n;
  in.time_s = t;
  in.valid = valid;
  in.angle = ang;
  in.angle_rate = rate;
  in.moment = mom;
  in.torque = tor;
  AdTrialMetrics m;
  AD_CHECK(ad_metrics_trial(&m, &in, NULL, NULL) == AD_OK);
  const AdPhaseMetrics *p = &m.trial;
  AD_CHECK_ABS(p->moment[AD_MOM_ELBOW_FLEXION].max, 2.0, 1e-5);
  AD_CHECK_ABS(p->moment[AD_MOM_ELBOW_FLEXION].t_max_s, 0.25, 1e-9);
  AD_CHECK_ABS(p->moment[AD_MOM_ELBOW_FLEXION].min, -2.0, 1e-5);
  AD_CHECK_ABS(p->moment[AD_MOM_ELBOW_FLEXION].rms, sqrt(2.0), 2e-3);
  AD_CHECK_ABS(p->torque[3].max, 2.0, 1e-12); /* the excluded frame is not a peak */
  AD_CHECK_ABS(p->torque[3].peak, 2.0, 1e-12);
  AD_CHECK(p->torque[3].n == n - 1);
  AD_CHECK_ABS(p->angle[AD_JA_ELBOW_FLEXION].max - p->angle[AD_JA_ELBOW_FLEXION].min, 2 / w,
               1e-5);
  AD_CHECK_ABS(p->power[AD_POW_ELBOW_FLEXION].max, 1.0, 1e-5);
  AD_CHECK_ABS(p->work_pos_J[AD_POW_ELBOW_FLEXION], 2 / w, 2e-3);
  AD_CHECK_ABS(p->work_neg_J[AD_POW_ELBOW_FLEXION], -2 / w, 2e-3);
  AD_CHECK_ABS(p->work_net_J[AD_POW_ELBOW_FLEXION], 0.0, 2e-3);
  AD_CHECK_ABS(p->work_net_J[AD_POW_PRONATION], 0.0, 1e-12);
  /* No hand: no phases, NaN reach figures, not an error. */
  AD_CHECK(m.n_phases == 0 && isnan(m.peak_hand_speed_m_s));
  /* Bad time: an error naming the frame. */
  t[10] = t[9];
  AdError err;
  AD_CHECK(ad_metrics_trial(&m, &in, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(err.frame == 10 && strstr(err.message, "frame 10") != NULL);
}

int main(void)
{
  AD_TEST_RUN(test_minimum_jerk);
  AD_TEST_RUN(test_two_phases_and_peaks);
  AD_TEST_RUN(test_sparc_gaussian);
  AD_TEST_RUN(test_sparc_invariance);
  AD_TEST_RUN(test_stats_and_work);
  return ad_test_finish();
}
