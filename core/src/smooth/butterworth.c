/* butterworth.c — 4th-order zero-lag Butterworth low-pass and the
 * central-difference derivatives of its output.
 *
 * Pipeline position: the alternative smoother of ad_smooth() (smooth.c),
 * the "plain pipeline" the GCV spline is compared with.
 *
 * Method (Winter 2009, REFERENCE §2): a 2nd-order Butterworth section run
 * forward and then backward has zero phase and the squared gain of the
 * section, i.e. 4th order. Its −3 dB point then falls below the design
 * frequency; designing at fc / C with C = (√2 − 1)^(1/4) ≈ 0.802 puts the
 * −3 dB point of the two passes at fc. Ends are padded by reflecting the
 * signal through its end values (2x₀ − x_k), which continues value and
 * slope, so the start-up transient falls in the padding.
 */
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>

/* One 2nd-order pass over p (len) into q, the first two outputs taken
 * equal to the inputs. */
static void section(double *q, const double *p, size_t len, int backward, const double c[5])
{
  for (size_t k = 0; k < len; k++) {
    size_t i = backward ? len - 1 - k : k;
    if (k < 2) {
      q[i] = p[i];
      continue;
    }
    size_t i1 = backward ? i + 1 : i - 1, i2 = backward ? i + 2 : i - 2;
    q[i] = c[0] * p[i] + c[1] * p[i1] + c[2] * p[i2] + c[3] * q[i1] + c[4] * q[i2];
  }
}

AdStatus ad_butterworth(AdSmoother *w, size_t n, const double *x, double rate_hz, double fc_hz,
                        double *y, double *yd, double *ydd)
{
  AD_ASSERT(w && x && y && n >= 2);
  if (!(rate_hz > 0.0) || !(fc_hz > 0.0) || !(fc_hz < 0.4 * rate_hz) || !isfinite(rate_hz))
    return AD_ERR_BAD_INPUT;
  const double corr = pow(SM_SQRT2 - 1.0, 0.25);
  double wc = tan(SM_PI * (fc_hz / corr) / rate_hz);
  double k1 = SM_SQRT2 * wc, k2 = wc * wc;
  double a0 = k2 / (1.0 + k1 + k2);
  double b1 = 2.0 * a0 * (1.0 / k2 - 1.0);
  double c[5] = {a0, 2.0 * a0, a0, b1, 1.0 - (4.0 * a0 + b1)};

  /* Three periods of the cut-off cover the transient of both passes. */
  size_t pad = (size_t)ceil(3.0 * rate_hz / fc_hz);
  if (pad > n - 1)
    pad = n - 1;
  size_t len = n + 2 * pad;
  AD_ASSERT(len <= 3 * w->n_max);
  double *p = w->pad_a, *q = w->pad_b;
  for (size_t i = 0; i < n; i++)
    p[pad + i] = x[i];
  for (size_t k = 1; k <= pad; k++) {
    p[pad - k] = 2.0 * x[0] - x[k];
    p[pad + n - 1 + k] = 2.0 * x[n - 1] - x[n - 1 - k];
  }
  section(q, p, len, 0, c);
  section(p, q, len, 1, c);
  double dt = 1.0 / rate_hz;
  for (size_t i = 0; i < n; i++) {
    size_t k = pad + i;
    y[i] = p[k];
    if (yd)
      yd[i] = (p[k + 1] - p[k - 1]) / (2.0 * dt);
    if (ydd)
      ydd[i] = (p[k + 1] - 2.0 * p[k] + p[k - 1]) / (dt * dt);
  }
  return AD_OK;
}
