/* test_comma_locale.c — the files of core/src/io are read and written with
 * a decimal point whatever the process' LC_NUMERIC. The GUI runs under the
 * user's locale; under it_IT.UTF-8 (decimal comma) strtod stopped at the
 * '.' of "0.5" (the cube CSV was refused: "'0.5' is not a number") and
 * fprintf wrote "0,5". Here LC_NUMERIC is a comma locale (it_IT.UTF-8, or
 * another one that is generated) and every reader gets the hand-typed
 * values of small files, and every writer writes '.' and reads back the
 * same doubles. Skips (77) when no comma locale is generated. */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ad_test.h"
#include "armdyn/calib_io.h"
#include "armdyn/csv.h"
#include "armdyn/kinematics_csv.h"
#include "armdyn/mot.h"
#include "armdyn/points_io.h"
#include "armdyn/trc.h"

static char tmp_path[64];

static const char *fresh_path(void)
{
  snprintf(tmp_path, sizeof tmp_path, "/tmp/armdyn-comma-XXXXXX");
  int fd = mkstemp(tmp_path);
  if (fd >= 0)
    close(fd);
  return tmp_path;
}

/* The file's text (static buffer). */
static const char *slurp(const char *path)
{
  static char buf[1 << 16];
  buf[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f)
    return buf;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* 1 when some character of a number in text is a ',' between two digits
 * ("0,5"): a number written with the locale's comma. */
static int has_decimal_comma(const char *text)
{
  for (const char *p = text; *p; p++)
    if (*p == ',' && p > text && p[-1] >= '0' && p[-1] <= '9' && p[1] >= '0' && p[1] <= '9')
      return 1;
  return 0;
}

static void test_cube_and_csv(void)
{
  AdPointTable *t = NULL;
  AdError err;
  AD_CHECK_MSG(ad_cube_parse("id,X,Y,Z\n1,0.5,-0.25,1.125e-3\n2,0,0.75,2.5\n", "cube.csv", &t,
                             &err) == AD_OK,
               "%s", err.message);
  if (t) {
    AD_CHECK(t->n == 2);
    AD_CHECK(t->xyz[0] == 0.5 && t->xyz[1] == -0.25 && t->xyz[2] == 1.125e-3);
    AD_CHECK(t->xyz[3] == 0.0 && t->xyz[4] == 0.75 && t->xyz[5] == 2.5);
  }
  ad_point_table_free(t);
  /* The shipped 1 m cube: its line 8 is the one the window refused. */
  AD_CHECK_MSG(ad_cube_read(ARMDYN_SOURCE_DIR "/data/cubes/cube-1m.csv", &t, &err) == AD_OK, "%s",
               err.message);
  if (t) {
    int halves = 0;
    for (size_t i = 0; i < t->n * 3; i++)
      halves += t->xyz[i] == 0.5;
    AD_CHECK_MSG(halves > 0, "no coordinate of 0.5 m in the 1 m cube (%zu points)", t->n);
  }
  ad_point_table_free(t);
  AdCsv *csv = NULL;
  AD_CHECK(ad_csv_parse("a,b\n3.75,-1e-2\n", "x.csv", &csv, &err) == AD_OK);
  double a = 0, b = 0;
  AD_CHECK(csv && ad_csv_double(csv, 0, 0, &a, &err) == AD_OK && a == 3.75);
  AD_CHECK(csv && ad_csv_double(csv, 0, 1, &b, &err) == AD_OK && b == -0.01);
  ad_csv_free(csv);
}

static void test_calib_ini(void)
{
  AdCalib c;
  ad_calib_init(&c);
  c.n_cameras = 2;
  for (size_t k = 0; k < 2; k++) {
    for (int i = 0; i < 11; i++)
      c.cameras[k].L[i] = ((double)i + 0.5) / (7.0 + (double)k);
    c.rms_px[k] = 0.25 + 0.5 * (double)k;
    c.n_points[k] = 26;
  }
  c.rms_3d_m = 0.00052;
  const char *path = fresh_path();
  AdError err;
  AD_CHECK_MSG(ad_calib_write(path, &c, &err) == AD_OK, "%s", err.message);
  const char *text = slurp(path);
  AD_CHECK_MSG(strstr(text, "rms_px = 0.25\n") && strstr(text, "rms_px = 0.75\n"),
               "calib.ini: %.300s", text);
  AD_CHECK_MSG(!has_decimal_comma(text), "calib.ini written with a decimal comma: %.300s", text);
  AdCalib r;
  AD_CHECK_MSG(ad_calib_read(path, &r, &err) == AD_OK, "%s", err.message);
  AD_CHECK(r.n_cameras == 2);
  for (size_t k = 0; k < 2 && r.n_cameras == 2; k++) {
    AD_CHECK(memcmp(r.cameras[k].L, c.cameras[k].L, sizeof c.cameras[k].L) == 0);
    AD_CHECK(r.rms_px[k] == c.rms_px[k]);
  }
  AD_CHECK(r.rms_3d_m == 0.00052);
  /* A hand-written file. */
  AD_CHECK(ad_calib_parse("[calibration]\ncameras = 1\n[camera 1]\nrms_px = 0.61\nL1 = 1.5\n"
                          "L2 = 0\nL3 = 0\nL4 = 320.25\nL5 = 0\nL6 = 1.5\nL7 = 0\nL8 = 240.5\n"
                          "L9 = 0\nL10 = 0\nL11 = 0.001\n",
                          "calib.ini", &r, &err) == AD_OK);
  AD_CHECK(r.rms_px[0] == 0.61 && r.cameras[0].L[3] == 320.25 && r.cameras[0].L[10] == 0.001);
  remove(path);
}

static void test_trc(void)
{
  AdTrc *trc = ad_trc_new(3, 2, 60.0);
  AD_CHECK(trc != NULL);
  if (!trc)
    return;
  ad_trc_set_name(trc, 0, "ACR");
  ad_trc_set_name(trc, 1, "EL");
  for (size_t f = 0; f < 3; f++) {
    ad_trc_set_point(trc, f, 0, (AdVec3){0.5 + 0.125 * (double)f, -0.25, 1.0});
    ad_trc_set_point(trc, f, 1, (AdVec3){0.0625, 0.375, 1.5});
  }
  const char *path = fresh_path();
  AdError err;
  AD_CHECK_MSG(ad_trc_write(path, trc, "mm", &err) == AD_OK, "%s", err.message);
  const char *text = slurp(path);
  AD_CHECK_MSG(strstr(text, "\t500.") && strstr(text, "\t62.5"), "TRC: %.400s", text);
  AD_CHECK_MSG(!has_decimal_comma(text), "TRC written with a decimal comma: %.400s", text);
  AdTrc *r = NULL;
  AD_CHECK_MSG(ad_trc_read(path, &r, &err) == AD_OK, "%s", err.message);
  if (r) {
    AD_CHECK(r->n_frames == 3 && r->n_markers == 2 && r->rate_hz == 60.0);
    for (size_t i = 0; i < 3 * 2 * 3; i++)
      AD_CHECK_ABS(r->xyz_m[i], trc->xyz_m[i], 1e-9);
    AD_CHECK_ABS(r->time_s[2], 2.0 / 60.0, 1e-6);
  }
  ad_trc_free(r);
  ad_trc_free(trc);
  remove(path);
}

static void test_kinematics_and_mot(void)
{
  AdKinematics *k = ad_kinematics_new(2);
  AD_CHECK(k != NULL);
  if (!k)
    return;
  for (size_t f = 0; f < 2; f++) {
    k->t[f] = 0.5 * (double)f;
    for (int b = 0; b < 3; b++) {
      double *q = k->q + f * 21 + (size_t)b * 7;
      q[0] = 0.125 * (double)(b + 1);
      q[3] = 1.0; /* unit Euler parameters */
      k->qd[f * 21 + (size_t)b * 7] = -0.75;
      k->qdd[f * 21 + (size_t)b * 7 + 1] = 2.5;
    }
  }
  const char *path = fresh_path();
  AdError err;
  AD_CHECK_MSG(ad_kinematics_csv_write(path, k, &err) == AD_OK, "%s", err.message);
  /* A CSV: a decimal comma would add fields; every row has 64. */
  const char *csv = slurp(path);
  for (const char *line = csv; *line;) {
    int commas = 0;
    const char *p = line;
    for (; *p && *p != '\n'; p++)
      commas += *p == ',';
    AD_CHECK_MSG(commas == 63, "K.csv row with %d fields: %.80s", commas + 1, line);
    line = *p ? p + 1 : p;
  }
  AD_CHECK(strstr(csv, "\n0.5,0.125,") != NULL);
  AdKinematics *r = NULL;
  AD_CHECK_MSG(ad_kinematics_csv_read(path, &r, &err) == AD_OK, "%s", err.message);
  if (r) {
    AD_CHECK(r->n_frames == 2 && r->t[1] == 0.5);
    AD_CHECK(memcmp(r->q, k->q, 2 * 21 * sizeof *k->q) == 0);
    AD_CHECK(memcmp(r->qd, k->qd, 2 * 21 * sizeof *k->qd) == 0);
    AD_CHECK(memcmp(r->qdd, k->qdd, 2 * 21 * sizeof *k->qdd) == 0);
  }
  ad_kinematics_free(r);
  ad_kinematics_free(k);
  const double time[2] = {0.0, 0.25};
  const char *names[1] = {"elbow_flexion_deg"};
  const double data[2] = {10.5, -1.25};
  AD_CHECK(ad_mot_write(path, "angles", 1, time, 2, names, data, 1, &err) == AD_OK);
  const char *text = slurp(path);
  AD_CHECK_MSG(strstr(text, "0.25000000\t-1.25\n") && strstr(text, "\t10.5\n"), "MOT: %s", text);
  AD_CHECK_MSG(!has_decimal_comma(text), "MOT written with a decimal comma: %s", text);
  remove(path);
}

int main(void)
{
  static const char *const commas[] = {"it_IT.UTF-8", "it_IT.utf8", "de_DE.UTF-8", "fr_FR.UTF-8",
                                        "es_ES.UTF-8", "nl_NL.UTF-8"};
  const char *got = NULL;
  for (size_t i = 0; i < sizeof commas / sizeof *commas && !got; i++)
    got = setlocale(LC_NUMERIC, commas[i]);
  if (!got || strcmp(localeconv()->decimal_point, ",") != 0) {
    printf("SKIP: no locale with a decimal comma is generated (it_IT.UTF-8: locale-gen; "
           "scripts/deps.sh generates it)\n");
    return AD_TEST_SKIP;
  }
  char probe[16];
  snprintf(probe, sizeof probe, "%.1f", 0.5);
  printf("LC_NUMERIC=%s: printf writes %s\n", got, probe);
  AD_CHECK(strcmp(probe, "0,5") == 0); /* the locale really is in force */
  AD_TEST_RUN(test_cube_and_csv);
  AD_TEST_RUN(test_calib_ini);
  AD_TEST_RUN(test_trc);
  AD_TEST_RUN(test_kinematics_and_mot);
  return ad_test_finish();
}
