/* The TRC reader and writer: units to metres, gaps as NaN with a validity
 * mask, clear errors, and the public BTK samples and the arm-trial vectors
 * (values quoted in shared/data/README, asserted by BTK's own tests). */
#include "ad_test.h"
#include "armdyn/trc.h"

#include <unistd.h>

static const char small_trc[] =
  "PathFileType\t4\t(X/Y/Z)\tsmall.trc\r\n"
  "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\r\n"
  "50.00\t100.00\t3\t2\tmm\t50.00\r\n"
  "Frame#\tTime\t A \t\t\tB two\t\t\t\r\n"
  "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n"
  "\r\n"
  "1\t0.00\t1000\t-20.5\t3e2\t\t\t\t\r\n"
  "2\t0.02\t1\t2\t3\t4\t5\tNaN\r\n"
  "3\t0.04\t7\t8\t9\r\n";

static void test_parse_units_and_gaps(void)
{
  AdTrc *t = NULL;
  AdError err;
  AD_CHECK(ad_trc_parse(small_trc, "small.trc", &t, &err) == AD_OK);
  if (!t) {
    fprintf(stderr, "%s\n", err.message);
    return;
  }
  AD_CHECK(t->n_frames == 3 && t->n_markers == 2);
  AD_CHECK_ABS(t->rate_hz, 50.0, 0);
  AD_CHECK_ABS(t->camera_rate_hz, 100.0, 0);
  AD_CHECK(strcmp(t->names[0], "A") == 0 && strcmp(t->names[1], "B two") == 0);
  AD_CHECK(ad_trc_find(t, "B two") == 1 && ad_trc_find(t, "C") == -1);
  AdVec3 a0 = ad_trc_point(t, 0, 0);
  AD_CHECK_ABS(a0.x, 1.0, 1e-15);   /* 1000 mm */
  AD_CHECK_ABS(a0.y, -0.0205, 1e-15);
  AD_CHECK_ABS(a0.z, 0.3, 1e-15);
  AD_CHECK(ad_trc_is_valid(t, 0, 0) && !ad_trc_is_valid(t, 0, 1));
  AD_CHECK(isnan(ad_trc_point(t, 0, 1).x));
  /* A NaN in one coordinate makes the whole marker missing. */
  AD_CHECK(!ad_trc_is_valid(t, 1, 1) && isnan(ad_trc_point(t, 1, 1).x));
  /* A row that stops after marker A: B is a gap. */
  AD_CHECK(ad_trc_is_valid(t, 2, 0) && !ad_trc_is_valid(t, 2, 1));
  AD_CHECK_ABS(ad_trc_point(t, 2, 0).y, 0.008, 1e-15);
  AD_CHECK(t->frame[2] == 3);
  AD_CHECK_ABS(t->time_s[1], 0.02, 1e-15);
  ad_trc_free(t);

  /* A subnormal value is a number (strtod's underflow ERANGE), as in the
   * CSV reader; an overflow is not (below). */
  const char tiny_trc[] = "PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\t"
                          "NumMarkers\tUnits\n60\t60\t1\t1\tm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n"
                          "1\t0\t1e-310\t-1.5\t2\n";
  AD_CHECK_MSG(ad_trc_parse(tiny_trc, "t.trc", &t, &err) == AD_OK, "%s", err.message);
  if (t) {
    AD_CHECK(ad_trc_is_valid(t, 0, 0) && ad_trc_point(t, 0, 0).x > 0.0);
    ad_trc_free(t);
  }

  /* Metres are kept as they are. */
  const char m_trc[] = "PathFileType\t4\t(X/Y/Z)\tm.trc\nDataRate\tCameraRate\tNumFrames\t"
                       "NumMarkers\tUnits\n60\t60\t1\t1\tm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n"
                       "1\t0\t0.25\t-1.5\t2\n";
  AD_CHECK(ad_trc_parse(m_trc, "m.trc", &t, &err) == AD_OK);
  if (t) {
    AD_CHECK_ABS(ad_trc_point(t, 0, 0).y, -1.5, 0);
    ad_trc_free(t);
  }
}

static void expect_error(const char *text, const char *needle)
{
  AdTrc *t = (AdTrc *)1;
  AdError err;
  AdStatus st = ad_trc_parse(text, "bad.trc", &t, &err);
  AD_CHECK_MSG(st == AD_ERR_PARSE, "status %d for text starting %.40s", (int)st, text);
  AD_CHECK(t == NULL);
  AD_CHECK_MSG(strstr(err.message, needle) != NULL, "message '%s' lacks '%s'", err.message,
               needle);
}

static void test_errors_name_line_and_reason(void)
{
  const char *head = "PathFileType\t4\t(X/Y/Z)\tb\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n";
  char buf[1024];
  expect_error("", "empty");
  expect_error("hello\n", "bad.trc:1: not a TRC file");
  expect_error("PathFileType\t4\nDataRate\tNumFrames\n", "bad.trc:2: the file ends inside the header");
  snprintf(buf, sizeof buf, "%s60\t60\t1\t1\tinch\nFrame#\tTime\tP\n1\t0\t1\t2\t3\n", head);
  expect_error(buf, "bad.trc:3: Units 'inch'");
  snprintf(buf, sizeof buf, "%s60\t60\t1\t1\tmm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n1\t0\t1\tx2\t3\n", head);
  expect_error(buf, "bad.trc:6: field 4 ('x2', Y of marker P) is not a number");
  snprintf(buf, sizeof buf, "%s60\t60\t1\t1\tmm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n1\t0\t1\t1e999\t3\n", head);
  expect_error(buf, "bad.trc:6: field 4 ('1e999', Y of marker P) is not a number");
  snprintf(buf, sizeof buf, "%s60\t60\t3\t1\tmm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n", head);
  expect_error(buf, "ends after 1 data rows but NumFrames = 3");
  snprintf(buf, sizeof buf, "%s60\t60\t1\t1\tmm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.1\t1\t2\t3\n", head);
  expect_error(buf, "bad.trc:7: more data rows than NumFrames = 1");
  snprintf(buf, sizeof buf, "%s60\t60\t1\t2\tmm\nFrame#\tTime\tP\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n", head);
  expect_error(buf, "bad.trc:4: the marker names do not match NumMarkers = 2");
  /* A file cut inside its last row (disk full, interrupted copy): the row
   * stops early and has no end of line. With its end of line, the same
   * short row is a legitimate gap. */
  const char *two = "60\t60\t2\t2\tmm\nFrame#\tTime\tP\t\t\tQ\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                    "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.0167\t1\t2\t3\t4";
  snprintf(buf, sizeof buf, "%s%s", head, two);
  expect_error(buf, "bad.trc:7: the last row stops after field 6 without an end of line");
  snprintf(buf, sizeof buf, "%s%s\n", head, two);
  AdTrc *cut = NULL;
  AdError cut_err;
  AD_CHECK_MSG(ad_trc_parse(buf, "ok.trc", &cut, &cut_err) == AD_OK, "%s", cut_err.message);
  if (cut) {
    AD_CHECK(ad_trc_is_valid(cut, 1, 0) && !ad_trc_is_valid(cut, 1, 1));
    ad_trc_free(cut);
  }
  snprintf(buf, sizeof buf, "%s-60\t60\t1\t1\tmm\nFrame#\tTime\tP\n1\t0\t1\t2\t3\n", head);
  expect_error(buf, "DataRate '-60'");
  snprintf(buf, sizeof buf, "%s60\t60\t99999999\t1\tmm\nFrame#\tTime\tP\n1\t0\t1\t2\t3\n", head);
  expect_error(buf, "larger than the file can hold");
  expect_error("PathFileType\t4\nDataRate\tUnits\n60\tmm\n", "header key 'NumFrames' is missing");
  /* Two markers of one name: every later stage finds markers by name, so
   * the second would be silently shadowed by the first. */
  snprintf(buf, sizeof buf, "%s60\t60\t1\t3\tmm\nFrame#\tTime\tP\t\t\tQ\t\t\tP\n\t\tX1\tY1\tZ1\n"
           "1\t0\t1\t2\t3\t4\t5\t6\t7\t8\t9\n", head);
  expect_error(buf, "bad.trc:4: marker name 'P' is used twice (markers 1 and 3)");

  AdTrc *t = NULL;
  AdError err;
  AD_CHECK(ad_trc_read("/nonexistent/x.trc", &t, &err) == AD_ERR_IO);
  AD_CHECK(strstr(err.message, "/nonexistent/x.trc") != NULL);
}

static void test_write_then_read(void)
{
  AdTrc *t = ad_trc_new(4, 3, 60.0);
  AD_CHECK(t != NULL);
  if (!t)
    return;
  AD_CHECK(ad_trc_set_name(t, 0, "UA1") == AD_OK);
  AD_CHECK(ad_trc_set_name(t, 1, "UA2") == AD_OK);
  AD_CHECK(ad_trc_set_name(t, 2, "bad\tname") == AD_ERR_BAD_INPUT);
  char path[] = "/tmp/armdyn-trc-XXXXXX";
  int fd = mkstemp(path);
  AD_CHECK(fd >= 0);
  close(fd);
  AdError err;
  /* A nameless marker cannot be written. */
  AD_CHECK(ad_trc_write(path, t, "mm", &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "marker 3 has no name") != NULL);
  AD_CHECK(ad_trc_set_name(t, 2, "HA3") == AD_OK);
  for (size_t f = 0; f < 4; f++)
    for (size_t m = 0; m < 3; m++)
      ad_trc_set_point(t, f, m, ad_v3(0.1234567 * (double)f - (double)m, 1.0 / 3.0, -2.5e-3 * (double)m));
  ad_trc_set_missing(t, 1, 2);
  ad_trc_set_point(t, 3, 0, ad_v3(NAN, 0, 0));
  AD_CHECK(!ad_trc_is_valid(t, 3, 0) && isnan(ad_trc_point(t, 3, 0).y));
  AD_CHECK(ad_trc_write(path, t, "furlong", &err) == AD_ERR_BAD_INPUT);
  const char *units[] = {"mm", "m"};
  for (int u = 0; u < 2; u++) {
    AD_CHECK(ad_trc_write(path, t, units[u], &err) == AD_OK);
    AdTrc *r = NULL;
    AD_CHECK_MSG(ad_trc_read(path, &r, &err) == AD_OK, "%s", err.message);
    if (!r)
      continue;
    AD_CHECK(r->n_frames == 4 && r->n_markers == 3);
    AD_CHECK_ABS(r->rate_hz, 60.0, 0);
    AD_CHECK(strcmp(r->names[2], "HA3") == 0);
    for (size_t f = 0; f < 4; f++) {
      AD_CHECK_ABS(r->time_s[f], (double)f / 60.0, 1e-6);
      AD_CHECK(r->frame[f] == (long)f + 1);
      for (size_t m = 0; m < 3; m++) {
        AD_CHECK(ad_trc_is_valid(r, f, m) == ad_trc_is_valid(t, f, m));
        if (!ad_trc_is_valid(t, f, m))
          continue;
        AdVec3 d = ad_v3_sub(ad_trc_point(r, f, m), ad_trc_point(t, f, m));
        AD_CHECK(ad_v3_norm(d) < 1e-9); /* nanometre resolution */
      }
    }
    ad_trc_free(r);
  }
  AD_CHECK(ad_trc_write("/nonexistent/dir/x.trc", t, "mm", &err) == AD_ERR_IO);
  remove(path);
  ad_trc_free(t);
  ad_trc_free(NULL);
  AD_CHECK(ad_trc_new(1, 0, 60) == NULL && ad_trc_new(1, 1, 0) == NULL);
}

static AdTrc *read_conf(const char *rel)
{
  char path[4096];
  if (!ad_test_conformance_path(path, sizeof path, rel))
    return NULL;
  AdTrc *t = NULL;
  AdError err;
  AdStatus st = ad_trc_read(path, &t, &err);
  AD_CHECK_MSG(st == AD_OK, "%s: %s", rel, err.message);
  return t;
}

/* BTK's upstream assertions on its samples (frames and points from 0). */
static void test_btk_samples(void)
{
  AdTrc *t = read_conf("trc/btk/MOTEK/T.trc");
  if (t) {
    AD_CHECK_ABS(t->rate_hz, 30.0, 0);
    AD_CHECK(t->n_markers == 41 && t->n_frames == 89);
    AD_CHECK(strcmp(t->names[1], "LBHD") == 0);
    AD_CHECK_ABS(ad_trc_point(t, 3, 1).x, -171.03949e-3, 1e-12);
    ad_trc_free(t);
  }
  t = read_conf("trc/btk/MOTEK/ballet_reduced.trc");
  if (t) {
    AD_CHECK(t->n_markers == 41);
    AD_CHECK_ABS(ad_trc_point(t, 82, 40).z, -112.24601e-3, 1e-12);
    ad_trc_free(t);
  }
  t = read_conf("trc/btk/Knee.trc");
  if (t) {
    AD_CHECK_ABS(t->rate_hz, 200.0, 0);
    AD_CHECK(t->n_markers == 71 && t->n_frames == 200);
    AD_CHECK_ABS(ad_trc_point(t, 83, 1).x, 301.65476e-3, 1e-12);
    /* Names padded with spaces are trimmed. */
    AD_CHECK(ad_trc_find(t, "genou1_NewMarker3") == 3);
    /* Its gaps are empty fields: marker 38 from the first frame on,
     * marker 50 in every frame. */
    AD_CHECK(!ad_trc_is_valid(t, 0, 38) && isnan(ad_trc_point(t, 0, 38).z));
    int seen50 = 0, seen0 = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      seen50 += ad_trc_is_valid(t, f, 50);
      seen0 += ad_trc_is_valid(t, f, 0);
    }
    AD_CHECK(seen50 == 0 && seen0 == 200);
    ad_trc_free(t);
  }
  t = read_conf("trc/btk/UpperLimbStatic.trc");
  if (t) {
    AD_CHECK_ABS(t->rate_hz, 100.0, 0);
    AD_CHECK(t->n_markers == 34 && t->n_frames == 146);
    AD_CHECK(ad_trc_find(t, "R.Epi.Lat") >= 0 && ad_trc_find(t, "L.D2M1") == 33);
    /* Line 131 (frame 124) carries an unnamed 35th and 36th trajectory
     * after L.D2M1 (fields 105–110, with a gap): they are ignored and the
     * named markers are intact. */
    AD_CHECK(ad_trc_is_valid(t, 124, 33));
    AD_CHECK_ABS(ad_trc_point(t, 124, 33).z, 1056.16956e-3, 1e-12);
    ad_trc_free(t);
  }

  char path[4096];
  const char *rels[] = {"trc/btk/Empty.trc", "trc/btk/Truncated.trc"};
  const char *needles[] = {"Empty.trc: the file is empty", "Truncated.trc:2: the file ends inside the header"};
  for (int i = 0; i < 2; i++) {
    if (!ad_test_conformance_path(path, sizeof path, rels[i]))
      continue;
    AdError err;
    AD_CHECK(ad_trc_read(path, &t, &err) == AD_ERR_PARSE && t == NULL);
    AD_CHECK_MSG(strstr(err.message, needles[i]) != NULL, "%s", err.message);
  }
}

/* The arm-trial vectors: every segment carries 3 markers on a rigid body,
 * so their distances must stay constant over the whole trial (to the
 * 1e-5 mm rounding of the file) — a check independent of the reader. */
static void test_arm_trial(void)
{
  AdTrc *d = read_conf("vectors/arm-trial/dyn.trc");
  if (d) {
    AD_CHECK(d->n_frames == 360 && d->n_markers == 9);
    AD_CHECK_ABS(d->rate_hz, 60.0, 0);
    const char *names[] = {"UA1", "UA2", "UA3", "FA1", "FA2", "FA3", "HA1", "HA2", "HA3"};
    for (int m = 0; m < 9; m++)
      AD_CHECK(ad_trc_find(d, names[m]) == m);
    AD_CHECK_ABS(d->time_s[359], 359.0 / 60.0, 1e-5);
    double worst = 0;
    for (size_t s = 0; s < 3; s++)
      for (size_t i = 0; i < 3; i++) {
        size_t a = 3 * s + i, b = 3 * s + (i + 1) % 3;
        double l0 = ad_v3_norm(ad_v3_sub(ad_trc_point(d, 0, a), ad_trc_point(d, 0, b)));
        AD_CHECK(l0 > 0.02 && l0 < 0.3); /* metres, not millimetres */
        for (size_t f = 0; f < d->n_frames; f++) {
          AD_CHECK(ad_trc_is_valid(d, f, a));
          double l = ad_v3_norm(ad_v3_sub(ad_trc_point(d, f, a), ad_trc_point(d, f, b)));
          if (fabs(l - l0) > worst)
            worst = fabs(l - l0);
        }
      }
    AD_CHECK_MSG(worst < 1e-7, "marker distances vary by %g m", worst);
    ad_trc_free(d);
  }
  AdTrc *s = read_conf("vectors/arm-trial/static.trc");
  if (s) {
    AD_CHECK(s->n_frames == 30 && s->n_markers == 16);
    int sho = ad_trc_find(s, "SHO"), ell = ad_trc_find(s, "ELL"), elm = ad_trc_find(s, "ELM");
    AD_CHECK(sho == 0 && ell > 0 && elm > 0);
    if (sho == 0 && ell > 0 && elm > 0) {
      AdVec3 p = ad_trc_point(s, 0, (size_t)sho);
      AD_CHECK(ad_v3_norm(p) == 0.0); /* shoulder at the origin */
      /* epicondyles 64 mm apart, 269 mm below the shoulder */
      AdVec3 l = ad_trc_point(s, 0, (size_t)ell), m = ad_trc_point(s, 0, (size_t)elm);
      AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(l, m)), 0.064, 1e-9);
      AD_CHECK_ABS(l.z, -0.269, 1e-9);
    }
    ad_trc_free(s);
  }
}

int main(void)
{
  AD_TEST_RUN(test_parse_units_and_gaps);
  AD_TEST_RUN(test_errors_name_line_and_reason);
  AD_TEST_RUN(test_write_then_read);
  AD_TEST_RUN(test_btk_samples);
  AD_TEST_RUN(test_arm_trial);
  return ad_test_finish();
}
