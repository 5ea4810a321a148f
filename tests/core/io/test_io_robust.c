/* Corrupted TRC and calib.ini texts (seeded random byte changes, cuts and
 * insertions of a valid file) never crash the parsers, never leave a
 * half-built object behind, and every failure says what is wrong: the
 * "nothing crashes" of bad input, checked under ASan/UBSan and valgrind. */
#include "ad_test.h"
#include "armdyn/calib_io.h"
#include "armdyn/rng.h"
#include "armdyn/trc.h"

static const char trc_text[] =
  "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
  "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\n"
  "60\t60\t3\t2\tmm\t60\n"
  "Frame#\tTime\tA\t\t\tB\t\t\n"
  "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
  "\n"
  "1\t0.0\t1\t2\t3\t4\t5\t6\n"
  "2\t0.016667\t1.5\t2\t3\t\t\t\n"
  "3\t0.033333\t1\t-2e1\t3\t4\t5\t6\n";

static const char ini_text[] =
  "[calibration]\nformat = armdyn-dlt 1\ncameras = 1\nrms_3d_mm = 1.5\n"
  "[camera 1]\nL1 = 1\nL2 = 2\nL3 = 3\nL4 = 4\nL5 = 5\nL6 = 6\nL7 = 7\nL8 = 8\n"
  "L9 = 0.1\nL10 = 0.2\nL11 = 0.3\nL12 = 1e-7\nu0_px = 320\nv0_px = 240\n";

static const char alphabet[] = "\t\n\r =[]#;-+.eE0123456789aXmnNF\x01\xff";

/* A mutated copy of text in buf (NUL-terminated). */
static void mutate(char *buf, size_t cap, const char *text, AdRng *rng)
{
  size_t n = strlen(text);
  memcpy(buf, text, n + 1);
  int edits = 1 + (int)(ad_rng_uniform(rng) * 4);
  for (int e = 0; e < edits; e++) {
    size_t len = strlen(buf);
    size_t at = len ? (size_t)(ad_rng_uniform(rng) * (double)len) : 0;
    double kind = ad_rng_uniform(rng);
    char ch = alphabet[(size_t)(ad_rng_uniform(rng) * (sizeof alphabet - 1))];
    if (kind < 0.4 && len) {
      buf[at] = ch; /* replace */
    } else if (kind < 0.6) {
      buf[at] = '\0'; /* cut */
    } else if (kind < 0.8 && len + 2 < cap) {
      memmove(buf + at + 1, buf + at, len - at + 1); /* insert */
      buf[at] = ch;
    } else if (len) {
      memmove(buf + at, buf + at + 1, len - at); /* delete */
    }
  }
}

static void test_trc_never_crashes(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 2024);
  char buf[sizeof trc_text + 64];
  int ok = 0, bad = 0, silent = 0;
  for (int i = 0; i < 3000; i++) {
    mutate(buf, sizeof buf, trc_text, &rng);
    AdTrc *t = (AdTrc *)1;
    AdError err;
    AdStatus st = ad_trc_parse(buf, "m.trc", &t, &err);
    if (st == AD_OK) {
      ok++;
      /* A parsed block is consistent: valid ⇔ finite, every name set. */
      for (size_t f = 0; f < t->n_frames; f++)
        for (size_t m = 0; m < t->n_markers; m++)
          if (ad_trc_is_valid(t, f, m) != ad_v3_isfinite(ad_trc_point(t, f, m)))
            silent++;
      for (size_t m = 0; m < t->n_markers; m++)
        if (!t->names[m])
          silent++;
      ad_trc_free(t);
    } else {
      bad++;
      if (t != NULL || st != AD_ERR_PARSE || strncmp(err.message, "m.trc", 5) != 0) {
        silent++;
        fprintf(stderr, "status %d, message '%s'\n", (int)st, err.message);
      }
    }
  }
  printf("TRC: %d parsed, %d refused\n", ok, bad);
  AD_CHECK(ok > 100 && bad > 100);
  AD_CHECK_MSG(silent == 0, "%d inconsistent results", silent);
}

static void test_ini_never_crashes(void)
{
  AdRng rng;
  ad_rng_seed(&rng, 7);
  char buf[sizeof ini_text + 64];
  int ok = 0, bad = 0, silent = 0;
  for (int i = 0; i < 3000; i++) {
    mutate(buf, sizeof buf, ini_text, &rng);
    AdCalib c;
    AdError err;
    AdStatus st = ad_calib_parse(buf, "m.ini", &c, &err);
    if (st == AD_OK) {
      ok++;
      if (c.n_cameras < 1 || c.n_cameras > AD_CALIB_MAX_CAMERAS)
        silent++;
      for (size_t k = 0; k < c.n_cameras; k++)
        for (int j = 0; j < 11; j++)
          if (!isfinite(c.cameras[k].L[j]))
            silent++;
    } else {
      bad++;
      if (st != AD_ERR_PARSE || strncmp(err.message, "m.ini", 5) != 0)
        silent++;
    }
  }
  printf("calib.ini: %d parsed, %d refused\n", ok, bad);
  AD_CHECK(ok > 100 && bad > 100);
  AD_CHECK_MSG(silent == 0, "%d inconsistent results", silent);
}

int main(void)
{
  AD_TEST_RUN(test_trc_never_crashes);
  AD_TEST_RUN(test_ini_never_crashes);
  return ad_test_finish();
}
