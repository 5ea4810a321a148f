/* test_sync.c — camera synchronisation (sync.h) against known offsets:
 * a synthetic hand clap in two noisy tracks at different sample rates and
 * gains, B starting a known number of frames later (or earlier); one
 * recording of several takes, a clap in each; a flash
 * in two brightness series with sub-frame phases; silence and noise give
 * errors or a low confidence; bad input. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "armdyn/sync.h"

/* A track of dur_s at rate with noise and a clap (decaying noise burst,
 * 40 ms) at t_clap (s; NaN: none), plus a quieter second sound (a
 * footstep) at t_step. */
static float *track(size_t *n, double rate, double dur_s, double t_clap, double t_step,
                    double gain, double noise, AdRng *rng)
{
  *n = (size_t)(rate * dur_s);
  float *x = malloc(*n * sizeof *x);
  for (size_t i = 0; i < *n; i++) {
    double t = (double)i / rate, s = noise * ad_rng_gauss(rng);
    if (isfinite(t_clap) && t >= t_clap && t < t_clap + 0.04)
      s += 0.8 * exp(-(t - t_clap) / 0.008) * ad_rng_gauss(rng);
    if (isfinite(t_step) && t >= t_step && t < t_step + 0.06)
      s += 0.1 * exp(-(t - t_step) / 0.02) * ad_rng_gauss(rng);
    x[i] = (float)(gain * s);
  }
  return x;
}

static void test_audio_offsets(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 21);
  const double fps[] = {30.0, 60.0, 25.0};
  const double d_frames[] = {7.0, -12.0, 0.0, 3.4, 150.0};
  AdSyncOptions o = ad_sync_default_options();
  double worst = 0;
  /* ARMDYN_TRACK_QUICK=1 (valgrind, 2.6 s a case there): one offset per
   * frame rate and the 5 s one, 4 of the 15 cases. */
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int fi = 0; fi < 3; fi++)
    for (int di = 0; di < 5; di++) {
      if (quick && di != fi + 1 && !(fi == 0 && di == 4))
        continue;
      double d_s = d_frames[di] / fps[fi], t_a = 7.5;
      size_t na, nb;
      /* A at 48 kHz, B at 44.1 kHz, half the gain, more noise. */
      float *a = track(&na, 48000, 10.0, t_a, 3.0, 1.0, 0.01, &rng);
      float *b = track(&nb, 44100, 9.0, t_a - d_s, 3.0 - d_s, 0.5, 0.02, &rng);
      AdSyncResult r;
      AdError err;
      AD_CHECK_MSG(ad_sync_audio(&r, a, na, 48000, b, nb, 44100, fps[fi], &o, &err) == AD_OK,
                   "%s", err.message);
      AD_CHECK_MSG(r.offset_frames_rounded == lround(d_frames[di]),
                   "%g fps: %ld frames, want %g", fps[fi], r.offset_frames_rounded,
                   d_frames[di]);
      AD_CHECK_ABS(r.offset_s, d_s, 0.002);
      worst = fmax(worst, fabs(r.offset_frames - d_frames[di]));
      AD_CHECK_MSG(r.confidence > 0.4, "confidence %g", r.confidence); /* a footstep too */
      free(a);
      free(b);
    }
  printf("  audio: worst sub-frame error %.3f frames\n", worst);
  AD_CHECK(worst < 0.1);
}

/* One camera left recording over several takes (video_join.c's sessions):
 * a clap in each take, the loudest in a different take in each track, and
 * each clap's time in B off the true offset by up to 2.5 ms (every joined
 * take's sound re-encoded: within 2 ms of its frame in each file). The
 * three claps agree within a few hops; the one pairing of the two loud
 * claps at a wrong lag must not win over them. */
static void add_clap(float *x, size_t n, double rate, double t_clap, double amp, AdRng *rng)
{
  for (size_t i = (size_t)(t_clap * rate); i < n && (double)i / rate < t_clap + 0.04; i++)
    x[i] += (float)(amp * exp(-((double)i / rate - t_clap) / 0.008) * ad_rng_gauss(rng));
}

static void test_audio_takes(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 5);
  const double fps = 60.0, d_s = 7.0 / fps;
  const double t_a[3] = {0.133, 0.500, 3.417}, amp_a[3] = {1.0, 0.35, 0.35};
  const double amp_b[3] = {0.35, 0.35, 1.0};
  const double jitter[4][3] = {{-0.0020, 0.0020, -0.0010}, {0.0025, -0.0015, 0.0},
                               {0.0010, -0.0025, 0.0020}, {0.0, 0.0, 0.0}};
  /* ARMDYN_TRACK_QUICK=1 (valgrind): the set the old peak got wrong by 190 frames. */
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  for (int k = quick ? 2 : 0; k < (quick ? 3 : 4); k++) {
    size_t na, nb;
    float *a = track(&na, 48000, 7.7, NAN, NAN, 1.0, 0.005, &rng);
    float *b = track(&nb, 48000, 7.7, NAN, NAN, 1.0, 0.005, &rng);
    for (int c = 0; c < 3; c++) {
      add_clap(a, na, 48000, t_a[c], amp_a[c], &rng);
      add_clap(b, nb, 48000, t_a[c] - d_s + jitter[k][c], amp_b[c], &rng);
    }
    AdSyncResult r;
    AdError err;
    AD_CHECK_MSG(ad_sync_audio(&r, a, na, 48000, b, nb, 48000, fps, NULL, &err) == AD_OK, "%s",
                 err.message);
    AD_CHECK_MSG(r.offset_frames_rounded == 7, "jitter set %d: %ld frames (%.2f), want 7; "
                 "confidence %.2f", k, r.offset_frames_rounded, r.offset_frames, r.confidence);
    AD_CHECK_ABS(r.offset_s, d_s, 0.003);
    AD_CHECK_MSG(r.confidence > 0.4, "jitter set %d: confidence %.2f", k, r.confidence);
    free(a);
    free(b);
  }
}

static void test_audio_without_clap(void)
{
  /* Noise only: no onset stands out, or none that agrees. (One sound in
   * each track at unrelated times would be aligned with confidence: the
   * method cannot know they differ.) */
  AdRng rng;
  ad_rng_seed(&rng, 5);
  size_t na, nb;
  float *a = track(&na, 16000, 6.0, NAN, NAN, 1.0, 0.02, &rng);
  float *b = track(&nb, 16000, 6.0, NAN, NAN, 1.0, 0.02, &rng);
  AdSyncResult r = {0};
  AdStatus st = ad_sync_audio(&r, a, na, 16000, b, nb, 16000, 30, NULL, NULL);
  AD_CHECK(st == AD_OK || st == AD_ERR_DEGENERATE);
  printf("  audio without a clap: status %d, confidence %.2f\n", (int)st, r.confidence);
  AD_CHECK(st != AD_OK || r.confidence < 0.3);
  /* Silence: no onset at all. */
  memset(b, 0, nb * sizeof *b);
  AdError err;
  AD_CHECK(ad_sync_audio(&r, a, na, 16000, b, nb, 16000, 30, NULL, &err) == AD_ERR_DEGENERATE);
  AD_CHECK(strstr(err.message, "B") != NULL);
  /* Bad input. */
  a[100] = NAN;
  AD_CHECK(ad_sync_audio(&r, a, na, 16000, b, nb, 16000, 30, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "sample 100") != NULL);
  AD_CHECK(ad_sync_audio(&r, a, 100, 16000, b, nb, 16000, 30, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_sync_audio(&r, a, na, 500, b, nb, 16000, 30, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_sync_audio(&r, a, na, 16000, b, nb, 16000, 0, NULL, &err) == AD_ERR_BAD_INPUT);
  free(a);
  free(b);
}

/* Brightness of n frames lit from time tau (frames) on by h, each frame
 * integrating over [f, f + 1). */
static double *flash_series(size_t n, double tau, double h, double noise, AdRng *rng)
{
  double *b = malloc(n * sizeof *b);
  for (size_t f = 0; f < n; f++) {
    double lit = (double)f + 1 - tau;
    lit = lit < 0 ? 0 : lit > 1 ? 1 : lit;
    b[f] = 60 + 3 * sin(0.1 * (double)f) + h * lit + noise * ad_rng_gauss(rng);
  }
  return b;
}

static void test_flash_offsets(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 8);
  const double d[] = {5.0, -3.0, 0.0, 2.6, 17.25};
  const double phase[] = {0.0, 0.3, 0.75};
  double worst = 0;
  for (int di = 0; di < 5; di++)
    for (int pi = 0; pi < 3; pi++) {
      double ta = 40.0 + phase[pi], tb = ta - d[di];
      double *a = flash_series(120, ta, 80, 0.5, &rng), *b = flash_series(100, tb, 50, 0.5, &rng);
      AdSyncResult r;
      AdError err;
      AD_CHECK_MSG(ad_sync_flash(&r, a, 120, b, 100, 30.0, &err) == AD_OK, "%s", err.message);
      AD_CHECK_MSG(r.offset_frames_rounded == lround(d[di]), "%ld frames, want %g",
                   r.offset_frames_rounded, d[di]);
      worst = fmax(worst, fabs(r.offset_frames - d[di]));
      AD_CHECK_ABS(r.offset_s, r.offset_frames / 30.0, 1e-12);
      AD_CHECK(r.confidence > 0.5);
      double f = 0, c = 0;
      AD_CHECK(ad_sync_flash_find(&f, &c, a, 120, NULL) == AD_OK);
      AD_CHECK_ABS(f, ta, 0.05);
      free(a);
      free(b);
    }
  printf("  flash: worst sub-frame error %.3f frames\n", worst);
  AD_CHECK(worst < 0.05);
  /* No flash: only noise, low confidence or none. */
  double *n = flash_series(80, 1e9, 0, 1.0, &rng);
  double f = 0, c = 1;
  AdStatus st = ad_sync_flash_find(&f, &c, n, 80, NULL);
  AD_CHECK(st == AD_ERR_DEGENERATE || c < 0.3);
  n[7] = INFINITY;
  AdError err;
  AD_CHECK(ad_sync_flash_find(&f, &c, n, 80, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "frame 7") != NULL);
  AD_CHECK(ad_sync_flash_find(&f, &c, n, 2, &err) == AD_ERR_BAD_INPUT);
  free(n);
  AdImage8 *img = ad_image8_new(4, 2, 10);
  img->pixels[0] = 90;
  AD_CHECK_ABS(ad_sync_frame_brightness(img), 20.0, 1e-12);
  ad_image8_free(img);
}

int main(void)
{
  AD_TEST_RUN(test_audio_offsets);
  AD_TEST_RUN(test_audio_takes);
  AD_TEST_RUN(test_audio_without_clap);
  AD_TEST_RUN(test_flash_offsets);
  return ad_test_finish();
}
