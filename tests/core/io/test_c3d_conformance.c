/* test_c3d_conformance.c — the C3D reader against the BTKData conformance
 * suite in $ARMDYN_CONFORMANCE_DATA/c3d/btk, with the values BTK's own
 * reader tests assert (see shared/data/README.md): labels, rates, counts,
 * point coordinates and residuals at given frames, analog samples and
 * events, for each processor type (Intel, DEC, MIPS) and for integer and
 * float data. Skips (77) when the folder is not configured.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ad_test.h"
#include "armdyn/c3d.h"
#include "armdyn/markers.h"

static AdC3d *read_conf(const char *rel)
{
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, rel))
    return NULL;
  AdC3d *c = NULL;
  AdError err;
  AdStatus st = ad_c3d_read(path, &c, &err);
  AD_CHECK_MSG(st == AD_OK, "%s: %s", rel, err.message);
  return c;
}

/* Point m at frame f in mm (the files' unit). */
static double mm(const AdC3d *c, size_t f, size_t m, int a)
{
  return c->xyz_m[(f * c->n_points + m) * 3 + (size_t)a] * 1e3;
}

static void test_sample01_all_processors(void)
{
  const char *files[] = {"Eb015pi", "Eb015pr", "Eb015vi", "Eb015vr", "Eb015si", "Eb015sr"};
  const AdC3dProcessor proc[] = {AD_C3D_INTEL, AD_C3D_INTEL, AD_C3D_DEC,
                                 AD_C3D_DEC,   AD_C3D_MIPS,  AD_C3D_MIPS};
  AdC3d *ref = NULL;
  for (int i = 0; i < 6; i++) {
    char rel[128];
    snprintf(rel, sizeof rel, "c3d/btk/sample01/%s.c3d", files[i]);
    AdC3d *c = read_conf(rel);
    if (!c)
      return;
    AD_CHECK_MSG(c->processor == proc[i], "%s processor %d", files[i], (int)c->processor);
    AD_CHECK(c->is_float == (i % 2 == 1));
    AD_CHECK_ABS(c->point_rate_hz, 50.0, 1e-9);
    AD_CHECK(c->n_points == 26);
    AD_CHECK(c->n_analog == 16);
    AD_CHECK_ABS(c->analog_rate_hz, 200.0, 1e-9);
    AD_CHECK_ABS(fabs(c->point_scale), 0.08333, 1e-5);
    AD_CHECK(strcmp(c->labels[0], "RFT1") == 0);
    AD_CHECK_MSG(strcmp(c->descriptions[9], "DISTAL FOOT") == 0, "%s", c->descriptions[9]);
    AD_CHECK(strcmp(c->analog_labels[15], "CH16") == 0);
    AD_CHECK_ABS(mm(c, 8, 0, 0), 250.4166, 1e-3);
    AD_CHECK_ABS(mm(c, 16, 17, 0), 285.0, 1e-3);
    AD_CHECK_ABS(mm(c, 16, 17, 1), 222.4166, 1e-3);
    AD_CHECK_ABS(mm(c, 16, 17, 2), 564.4166, 1e-3);
    AD_CHECK_ABS(c->residual[0], 1.3333, 1e-3);
    AD_CHECK_ABS(c->analog[0], -26.6599, 1e-3);
    AD_CHECK_ABS(c->analog[16], -25.8, 1e-3);
    AD_CHECK(c->n_events == 3);
    if (c->n_events == 3) {
      const char *lab[] = {"RIC", "RHS", "RTO"};
      const double t[] = {2.72, 5.40, 7.32};
      for (int e = 0; e < 3; e++) {
        AD_CHECK(strcmp(c->events[e].label, lab[e]) == 0);
        AD_CHECK_ABS(c->events[e].time_s, t[e], 1e-5);
      }
    }
    /* The six files hold the same data: every point equal to the Intel
     * integer file within the integer resolution (POINT:SCALE). */
    if (!ref) {
      ref = c;
      continue;
    }
    AD_CHECK(c->n_frames == ref->n_frames);
    double worst = 0.0, worst_a = 0.0;
    size_t gaps_differ = 0;
    for (size_t k = 0; c->n_frames == ref->n_frames && k < c->n_frames * c->n_points; k++) {
      if ((c->residual[k] < 0) != (ref->residual[k] < 0)) {
        gaps_differ++;
        continue;
      }
      for (int a = 0; a < 3 && ref->residual[k] >= 0; a++) {
        double d = fabs(c->xyz_m[3 * k + (size_t)a] - ref->xyz_m[3 * k + (size_t)a]) * 1e3;
        worst = d > worst ? d : worst;
      }
    }
    for (size_t k = 0; c->n_frames == ref->n_frames && k < c->n_frames * 16 * 4; k++) {
      double d = fabs(c->analog[k] - ref->analog[k]);
      worst_a = d > worst_a ? d : worst_a;
    }
    AD_CHECK(gaps_differ == 0);
    AD_CHECK_MSG(worst <= 0.0834, "%s: points differ by %g mm", files[i], worst);
    AD_CHECK_MSG(worst_a <= 1e-3, "%s: analog differs by %g", files[i], worst_a);
    ad_c3d_free(c);
  }
  ad_c3d_free(ref);
}

static void test_sample02(void)
{
  const char *files[] = {"DEC_INT.C3D", "Dec_real.c3d", "pc_int.c3d",
                         "pc_real.c3d", "sgi_int.c3d", "sgi_real.c3d"};
  const double y[] = {523.8418, 523.8417, 523.5606, 523.8417, 523.5606, 523.8417};
  for (int i = 0; i < 6; i++) {
    char rel[128];
    snprintf(rel, sizeof rel, "c3d/btk/sample02/%s", files[i]);
    AdC3d *c = read_conf(rel);
    if (!c)
      return;
    AD_CHECK_ABS(c->point_rate_hz, 50.0, 1e-9);
    AD_CHECK(c->n_points == 36);
    AD_CHECK(c->n_frames == 89);
    AD_CHECK(c->n_analog == 16);
    AD_CHECK_ABS(c->analog_rate_hz, 200.0, 1e-9);
    AD_CHECK(strcmp(c->labels[3], "RSK1") == 0);
    AD_CHECK_MSG(fabs(mm(c, 16, 3, 1) - y[i]) < 2e-4, "%s: y %.5f", files[i], mm(c, 16, 3, 1));
    if (i == 0) {
      AD_CHECK_ABS(mm(c, 16, 3, 0), 384.0944, 2e-4);
      AD_CHECK_ABS(mm(c, 16, 3, 2), 311.2683, 2e-4);
    }
    ad_c3d_free(c);
  }
}

/* The header pointers must be followed: same data as Eb015pi. */
static void test_sample08_pointers(void)
{
  AdC3d *ref = read_conf("c3d/btk/sample01/Eb015pi.c3d");
  if (!ref)
    return;
  const char *files[] = {"TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"};
  for (int i = 0; i < 4; i++) {
    char rel[128];
    snprintf(rel, sizeof rel, "c3d/btk/sample08/%s.c3d", files[i]);
    AdC3d *c = read_conf(rel);
    if (!c)
      continue;
    AD_CHECK(c->n_frames == ref->n_frames && c->n_points == ref->n_points);
    int same = c->n_frames == ref->n_frames && c->n_points == ref->n_points;
    for (size_t k = 0; same && k < c->n_frames * c->n_points; k++)
      if (c->residual[k] != ref->residual[k] ||
          (ref->residual[k] >= 0 && memcmp(c->xyz_m + 3 * k, ref->xyz_m + 3 * k, 24) != 0))
        same = 0;
    AD_CHECK_MSG(same, "%s differs from Eb015pi", files[i]);
    AD_CHECK(strcmp(c->labels[0], "RFT1") == 0);
    AD_CHECK(c->n_events == ref->n_events);
    ad_c3d_free(c);
  }
  ad_c3d_free(ref);
}

static void test_rates_counts(void)
{
  struct {
    const char *rel;
    double rate;
    size_t points, frames, analog;
  } s[] = {
      {"c3d/btk/sample13/Dance.c3d", 65.05, 40, 499, 8},
      {"c3d/btk/sample13/golfswing.c3d", 107.53, 29, 514, 8},
      {"c3d/btk/sample20/phasespace_sample.c3d", 30.0, 40, 701, 0},
  };
  for (size_t i = 0; i < sizeof s / sizeof s[0]; i++) {
    AdC3d *c = read_conf(s[i].rel);
    if (!c)
      return;
    AD_CHECK_MSG(fabs(c->point_rate_hz - s[i].rate) < 5e-3, "%s %g", s[i].rel, c->point_rate_hz);
    AD_CHECK_MSG(c->n_points == s[i].points, "%s %zu", s[i].rel, c->n_points);
    AD_CHECK_MSG(c->n_frames == s[i].frames, "%s %zu", s[i].rel, c->n_frames);
    if (i < 2)
      AD_CHECK_MSG(c->n_analog == s[i].analog, "%s %zu", s[i].rel, c->n_analog);
    else
      AD_CHECK(c->n_analog == 0);
    ad_c3d_free(c);
  }
  /* sample20 has no POINT:LABELS: the marker block names them P1 … */
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, "c3d/btk/sample20/phasespace_sample.c3d"))
    return;
  AdTrc *t = NULL;
  AdError err;
  AdMarkersFormat fmt;
  AD_CHECK(ad_markers_read(path, &t, &fmt, &err) == AD_OK && fmt == AD_MARKERS_C3D);
  if (t) {
    AD_CHECK(t->n_markers == 40 && t->n_frames == 701);
    AD_CHECK(strcmp(t->names[39], "P40") == 0);
    AD_CHECK_ABS(t->time_s[700], 700.0 / 30.0, 1e-9);
  }
  ad_trc_free(t);
}

static void test_kinarm_events(void)
{
  AdC3d *c = read_conf("c3d/btk/sample22/BKINtechnologies.c3d");
  if (!c)
    return;
  AD_CHECK_ABS(c->point_rate_hz, 1000.0, 1e-9);
  AD_CHECK(strcmp(c->units, "m") == 0);
  AD_CHECK(c->n_events == 2);
  if (c->n_events == 2) {
    AD_CHECK(strcmp(c->events[0].label, "STAY_CENTRE") == 0);
    AD_CHECK_ABS(c->events[0].time_s, 0.0, 1e-6);
    AD_CHECK(strcmp(c->events[1].label, "TARGET_ON") == 0);
    AD_CHECK_ABS(c->events[1].time_s, 1.6140, 1e-4);
  }
  /* The hand moves in the robot's plane (z = 0), inside an arm's reach. */
  int plausible = 1;
  for (size_t f = 0; f < c->n_frames; f++)
    for (size_t m = 0; m < c->n_points; m++)
      if (c->residual[f * c->n_points + m] >= 0 &&
          (fabs(c->xyz_m[(f * c->n_points + m) * 3 + 2]) > 1e-9 ||
           fabs(c->xyz_m[(f * c->n_points + m) * 3]) > 1.5))
        plausible = 0;
  AD_CHECK(plausible);
  ad_c3d_free(c);
}

static void test_broken_files_fail_cleanly(void)
{
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, "c3d/btk/sample18/bad_parameter_section.c3d"))
    return;
  AdC3d *c = NULL;
  AdError err;
  AdStatus st = ad_c3d_read(path, &c, &err);
  AD_CHECK(st == AD_ERR_PARSE && c == NULL);
  /* the reason, precisely: EVENT:LABELS (6 labels of 32 characters from
   * byte 5578) runs into the data, which start at block 12 (byte 5632, as
   * the header and POINT:DATA_START say) while the parameter section
   * declares 12 blocks from block 2: "Foot Strike", "Foot Off", then the
   * first frame's bytes, then a bogus group (the one BTK's readme names) */
  AD_CHECK_MSG(strstr(err.message, "bad_parameter_section.c3d") &&
                   strstr(err.message, "parameter section") &&
                   strstr(err.message, "EVENT:LABELS (byte 5564, 192 bytes)") &&
                   strstr(err.message, "start of the data at block 12 (byte 5632)") &&
                   strstr(err.message, "declares 12 blocks from block 2"),
               "%s", err.message);
  /* sample21: rates in the parameters are wrong, yet the file is read
   * (the data layout follows the header). */
  c = read_conf("c3d/btk/sample21/sample21.c3d");
  if (c) {
    AD_CHECK(c->n_points == 14 && c->n_frames > 0);
    AD_CHECK(strcmp(c->labels[0], "LASI") == 0);
  }
  ad_c3d_free(c);
}

int main(void)
{
  if (!ad_test_conformance_dir()) {
    printf("SKIP: ARMDYN_CONFORMANCE_DATA is not set; the C3D conformance suite is not checked\n");
    return AD_TEST_SKIP;
  }
  AD_TEST_RUN(test_sample01_all_processors);
  AD_TEST_RUN(test_sample02);
  AD_TEST_RUN(test_sample08_pointers);
  AD_TEST_RUN(test_rates_counts);
  AD_TEST_RUN(test_kinarm_events);
  AD_TEST_RUN(test_broken_files_fail_cleanly);
  return ad_test_finish();
}
