/* scene_audio.c — the sound track of a virtual-lab video: room noise (a
 * low mains hum and broadband hiss) and one hand clap, a broadband burst
 * with a 1 ms rise and a 30 ms decay, starting at a known time so that two
 * cameras' videos can be synchronised by it (issue 11). See vlab_scene.h. */
#include "armdyn/vlab_scene.h"

#include <math.h>

#include "armdyn/rng.h"

void ad_vlab_clap_audio(float *samples, size_t n, double rate_hz, double clap_s, uint64_t seed)
{
  AdRng rng;
  ad_rng_seed(&rng, seed ^ 0xC1A9C1A9ull);
  const double two_pi = 6.283185307179586476925;
  double lp = 0.0; /* a one-pole low-pass colours the clap's noise a little */
  for (size_t k = 0; k < n; k++) {
    double t = (double)k / rate_hz;
    double x = 0.004 * sin(two_pi * 50.0 * t) + 0.003 * ad_rng_gauss(&rng);
    double tc = t - clap_s;
    if (tc >= 0 && tc < 0.25) {
      double env = (tc < 0.001 ? tc / 0.001 : 1.0) * exp(-tc / 0.030);
      lp += 0.6 * (ad_rng_gauss(&rng) - lp);
      x += 0.55 * env * lp;
    }
    samples[k] = (float)(x < -1 ? -1 : x > 1 ? 1 : x);
  }
}
