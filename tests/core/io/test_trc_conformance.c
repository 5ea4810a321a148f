/* test_trc_conformance.c — the TRC reader on other systems' TRC files, the
 * BTKData conformance suite in $ARMDYN_CONFORMANCE_DATA/trc/btk (MOTEK,
 * Knee, UpperLimbStatic: rates, marker and frame counts, and coordinates at
 * given frames as BTK's own reader tests assert them; see
 * shared/data/README.md), and its two broken files refused with the file
 * and the reason. The whole files, read as the CLI's convert and trial
 * import read them (cli-conformance-markers runs those in the normal build;
 * this test is the memory-checked runs' reading of them). Skips (77) when
 * the folder is not configured.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ad_test.h"
#include "armdyn/trc.h"

typedef struct {
  const char *rel;
  double rate_hz;
  size_t n_markers, n_frames;
  size_t f, m; /* a coordinate BTK asserts (0-based row, marker, axis), mm */
  int axis;
  double mm;
} TrcCase;

static void test_files(void)
{
  static const TrcCase cases[] = {
      {"trc/btk/MOTEK/T.trc", 30, 41, 89, 3, 1, 0, -171.03949},
      {"trc/btk/MOTEK/ballet_reduced.trc", 30, 41, 100, 82, 40, 2, -112.24601},
      {"trc/btk/Knee.trc", 200, 71, 200, 83, 1, 0, 301.65476},
      {"trc/btk/UpperLimbStatic.trc", 100, 34, 146, 0, 0, -1, 0.0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const TrcCase *c = &cases[i];
    char path[4096];
    if (!ad_test_conformance_path(path, sizeof path, c->rel))
      return;
    AdTrc *t = NULL;
    AdError err;
    AdStatus st = ad_trc_read(path, &t, &err);
    AD_CHECK_MSG(st == AD_OK && t, "%s: %s", c->rel, st == AD_OK ? "" : err.message);
    if (!t)
      continue;
    AD_CHECK_MSG(fabs(t->rate_hz - c->rate_hz) < 0.01 && t->n_markers == c->n_markers &&
                     t->n_frames == c->n_frames,
                 "%s: %.3f Hz, %zu markers, %zu frames (BTK: %g, %zu, %zu)", c->rel, t->rate_hz,
                 t->n_markers, t->n_frames, c->rate_hz, c->n_markers, c->n_frames);
    for (size_t m = 0; m < t->n_markers; m++)
      AD_CHECK_MSG(t->names[m] && t->names[m][0], "%s: marker %zu has no name", c->rel, m);
    if (c->axis >= 0 && c->f < t->n_frames && c->m < t->n_markers) {
      double got = t->xyz_m[(c->f * t->n_markers + c->m) * 3 + (size_t)c->axis] * 1e3;
      AD_CHECK_MSG(fabs(got - c->mm) <= 1e-4, "%s: marker %zu frame %zu axis %d = %.5f mm, BTK %.5f",
                   c->rel, c->m, c->f, c->axis, got, c->mm);
    }
    /* every present coordinate finite, every missing one NaN */
    size_t bad = 0;
    for (size_t k = 0; k < t->n_frames * t->n_markers; k++)
      for (int a = 0; a < 3; a++)
        bad += t->valid[k] ? !isfinite(t->xyz_m[k * 3 + (size_t)a]) : !isnan(t->xyz_m[k * 3 + (size_t)a]);
    AD_CHECK_MSG(bad == 0, "%s: %zu coordinates disagree with their validity flag", c->rel, bad);
    ad_trc_free(t);
  }
}

static void test_broken_files(void)
{
  static const char *const rel[2] = {"trc/btk/Empty.trc", "trc/btk/Truncated.trc"};
  static const char *const why[2] = {"empty", "ends inside the header"};
  for (int i = 0; i < 2; i++) {
    char path[4096];
    if (!ad_test_conformance_path(path, sizeof path, rel[i]))
      return;
    AdTrc *t = NULL;
    AdError err;
    AdStatus st = ad_trc_read(path, &t, &err);
    AD_CHECK_MSG(st != AD_OK && !t && strstr(err.message, path) && strstr(err.message, why[i]),
                 "%s: status %d, %s", rel[i], (int)st, st == AD_OK ? "read" : err.message);
    ad_trc_free(t);
  }
}

int main(void)
{
  if (!ad_test_conformance_dir()) {
    printf("SKIP: ARMDYN_CONFORMANCE_DATA is not set; the TRC conformance files are not checked\n");
    return AD_TEST_SKIP;
  }
  AD_TEST_RUN(test_files);
  AD_TEST_RUN(test_broken_files);
  return ad_test_finish();
}
