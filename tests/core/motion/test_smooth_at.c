/* ad_smooth_many_at (core/src/smooth/smooth_run.c): several signals, each
 * smoothed at its own given cut-off (the Monte Carlo's samples at the
 * nominal's cut-offs, uncertainty.h fixed_smoothing). Checked against
 * independent truths: the −3 dB gain of a sinusoid at each signal's own
 * cut-off (smooth.h's convention), and one ad_smooth call per signal at
 * SPLINE_CUTOFF (the one-signal routines, not the lanes), for the cubic and
 * the quintic, 1 to 6 signals (the lanes of 4 and a signal left alone),
 * with and without gaps; bad cut-offs refused naming the signal. */
#include "ad_test.h"
#include "armdyn/smooth.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

enum { N = 600, S = 6 };
static const double RATE = 60.0;

/* Each signal a sinusoid at its own cut-off: the smoothed amplitude away
 * from the ends must be 1/√2 of the input's. */
static void test_gain_at_each_cutoff(void)
{
  static double y[S * N], s[S * N];
  double fc[S] = {2.0, 3.5, 5.0, 6.5, 8.0, 4.2};
  for (int k = 0; k < S; k++)
    for (int i = 0; i < N; i++)
      y[k * N + i] = sin(2.0 * PI * fc[k] * i / RATE);
  AdSmoother *w = ad_smoother_new(N);
  for (int v = 0; v < 4; v++) {
    /* Both spline methods: the given cut-offs override opt->cutoff_hz. */
    int m = 2 + v % 2;
    AdSmoothOptions o = ad_smooth_default_options();
    o.spline_m = m;
    if (v >= 2) {
      o.method = AD_SMOOTH_SPLINE_CUTOFF;
      o.cutoff_hz = 12.0;
    }
    AdSmoothReport rep[S];
    AD_CHECK(ad_smooth_many_at(w, &o, fc, RATE, N, S, y, NULL, s, NULL, NULL, NULL, rep, NULL) ==
             AD_OK);
    for (int k = 0; k < S; k++) {
      double amp = 0.0;
      for (int i = N / 4; i < 3 * N / 4; i++)
        amp = fmax(amp, fabs(s[k * N + i]));
      AD_CHECK_MSG(fabs(amp - sqrt(0.5)) < 0.01, "M = %d signal %d (%.1f Hz): gain %.4f", m, k,
                   fc[k], amp);
      AD_CHECK_REL(rep[k].cutoff_hz, fc[k], 1e-9, 0);
      AD_CHECK(isnan(rep[k].dof));
    }
  }
  ad_smoother_free(w);
}

/* The same numbers as one ad_smooth per signal at SPLINE_CUTOFF. */
static void test_equals_one_signal_at_a_time(void)
{
  static double y[S * N], s1[S * N], d1[S * N], a1[S * N], s2[N], d2[N], a2[N];
  unsigned char present[N], v1[N], v2[N];
  double fc[S] = {3.1, 5.7, 4.4, 9.0, 2.6, 6.3};
  for (int gaps = 0; gaps < 2; gaps++) {
    for (int i = 0; i < N; i++) {
      present[i] = !gaps || (!(i >= 100 && i < 106) && !(i >= 300 && i < 330));
      for (int k = 0; k < S; k++)
        y[k * N + i] = sin(0.03 * i * (k + 1)) + 0.002 * cos(1.7 * i * (k + 2));
    }
    AdSmoother *w = ad_smoother_new(N);
    for (int m = 2; m <= 3; m++)
      for (int ns = 1; ns <= S; ns++) {
        AdSmoothOptions o = ad_smooth_default_options();
        o.spline_m = m;
        AD_CHECK(ad_smooth_many_at(w, &o, fc, RATE, N, (size_t)ns, y, present, s1, d1, a1, v1,
                                   NULL, NULL) == AD_OK);
        double worst = 0.0;
        int flags = 0;
        for (int k = 0; k < ns; k++) {
          AdSmoothOptions c = o;
          c.method = AD_SMOOTH_SPLINE_CUTOFF;
          c.cutoff_hz = fc[k];
          AD_CHECK(ad_smooth(w, &c, RATE, N, y + k * N, present, s2, d2, a2, v2, NULL, NULL) ==
                   AD_OK);
          for (int i = 0; i < N; i++) {
            flags += v1[i] != v2[i];
            if (v2[i])
              worst = fmax(worst, fabs(s1[k * N + i] - s2[i]) + fabs(d1[k * N + i] - d2[i]) +
                                      fabs(a1[k * N + i] - a2[i]) / 100.0);
            else
              flags += !isnan(s1[k * N + i]);
          }
        }
        AD_CHECK(flags == 0);
        AD_CHECK_MSG(worst < 1e-9, "gaps %d M = %d, %d signals: %g", gaps, m, ns, worst);
      }
    ad_smoother_free(w);
  }
}

static void test_bad_cutoffs(void)
{
  static double y[2 * N], s[2 * N];
  for (int i = 0; i < 2 * N; i++)
    y[i] = sin(0.01 * i);
  AdSmoother *w = ad_smoother_new(N);
  AdSmoothOptions o = ad_smooth_default_options();
  AdError err;
  double bad[3][2] = {{4.0, 0.0}, {4.0, 24.0}, {4.0, NAN}};
  for (int b = 0; b < 3; b++) {
    memset(&err, 0, sizeof err);
    AD_CHECK(ad_smooth_many_at(w, &o, bad[b], RATE, N, 2, y, NULL, s, NULL, NULL, NULL, NULL,
                               &err) == AD_ERR_BAD_INPUT);
    AD_CHECK_MSG(strstr(err.message, "signal 2") != NULL, "%s", err.message);
  }
  double good[2] = {4.0, 5.0};
  o.method = AD_SMOOTH_BUTTERWORTH;
  AD_CHECK(ad_smooth_many_at(w, &o, good, RATE, N, 2, y, NULL, s, NULL, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
  ad_smoother_free(w);
}

int main(void)
{
  AD_TEST_RUN(test_gain_at_each_cutoff);
  AD_TEST_RUN(test_equals_one_signal_at_a_time);
  AD_TEST_RUN(test_bad_cutoffs);
  return ad_test_finish();
}
