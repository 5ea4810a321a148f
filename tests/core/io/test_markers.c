/* test_markers.c — marker trials chosen by content (C3D or TRC whatever the
 * extension), TRC files with commas instead of tabs, and the marker-name
 * mapping file (`name_in_file,protocol_marker`): parsing, errors naming the
 * line, renaming, and refusals (unknown name, two markers one name).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ad_test.h"
#include "armdyn/c3d.h"
#include "armdyn/markers.h"

static const char *TAB_TRC =
    "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
    "OrigNumFrames\n"
    "100\t100\t3\t2\tmm\t100\t1\t3\n"
    "Frame#\tTime\tRSHO\t\t\tLELB\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "\n"
    "1\t0.00\t10.5\t20\t30\t-1\t-2\t-3\n"
    "2\t0.01\t11.5\t21\t31\t\t\t\n"
    "3\t0.02\t12.5\t22\t32\t-1.5\t-2.5\t-3.5\n";

static char *commas(const char *s)
{
  char *c = strdup(s);
  for (char *p = c; *p; p++)
    if (*p == '\t')
      *p = ',';
  return c;
}

static void test_trc_commas(void)
{
  AdTrc *a = NULL, *b = NULL;
  AdError err;
  char *csv = commas(TAB_TRC);
  AD_CHECK(ad_trc_parse(TAB_TRC, "tab.trc", &a, &err) == AD_OK);
  AD_CHECK_MSG(ad_trc_parse(csv, "comma.trc", &b, &err) == AD_OK, "%s", err.message);
  if (a && b) {
    AD_CHECK(b->n_frames == 3 && b->n_markers == 2);
    AD_CHECK(strcmp(b->names[1], "LELB") == 0);
    AD_CHECK(!ad_trc_is_valid(b, 1, 1) && ad_trc_is_valid(b, 2, 1));
    AD_CHECK_ABS(ad_trc_point(b, 2, 1).z, -3.5e-3, 1e-15);
    AD_CHECK(memcmp(a->valid, b->valid, 6) == 0);
    for (size_t k = 0; k < 18; k++)
      AD_CHECK(a->xyz_m[k] == b->xyz_m[k] || (isnan(a->xyz_m[k]) && isnan(b->xyz_m[k])));
  }
  ad_trc_free(a);
  ad_trc_free(b);
  for (char *p = csv; *p; p++)
    if (*p == ',')
      *p = ';';
  AD_CHECK(ad_trc_parse(csv, "semi.trc", &b, &err) == AD_ERR_PARSE && !b);
  AD_CHECK_MSG(strstr(err.message, "semi.trc:1") && strstr(err.message, "';'"), "%s",
               err.message);
  free(csv);
}

static void test_by_content(void)
{
  char dir[] = "/tmp/armdyn-markers-XXXXXX";
  if (!mkdtemp(dir))
    return;
  char trc_as_c3d[128], c3d_as_trc[128];
  snprintf(trc_as_c3d, sizeof trc_as_c3d, "%s/really-trc.c3d", dir);
  snprintf(c3d_as_trc, sizeof c3d_as_trc, "%s/really-c3d.trc", dir);
  FILE *f = fopen(trc_as_c3d, "w");
  fputs(TAB_TRC, f);
  fclose(f);
  AdTrc *t = NULL, *u = NULL;
  AdError err;
  AdMarkersFormat fmt = AD_MARKERS_UNKNOWN;
  AD_CHECK(ad_markers_read(trc_as_c3d, &t, &fmt, &err) == AD_OK && fmt == AD_MARKERS_TRC);
  AD_CHECK(t && ad_c3d_write(c3d_as_trc, t, NULL, 0, &err) == AD_OK);
  AD_CHECK(ad_markers_read(c3d_as_trc, &u, &fmt, &err) == AD_OK && fmt == AD_MARKERS_C3D);
  if (u) {
    AD_CHECK(u->n_frames == 3 && strcmp(u->names[0], "RSHO") == 0);
    AD_CHECK_ABS(ad_trc_point(u, 0, 0).x, 10.5e-3, 1e-9);
    AD_CHECK(!ad_trc_is_valid(u, 1, 1));
  }
  ad_trc_free(t);
  ad_trc_free(u);
  remove(trc_as_c3d);
  remove(c3d_as_trc);
  rmdir(dir);
}

/* Replaces every 4-byte `from` in the file by `to` (a label in the C3D's
 * parameter section); returns how many. */
static int patch_file(const char *path, const char *from, const char *to)
{
  FILE *f = fopen(path, "r+b");
  if (!f)
    return 0;
  unsigned char buf[8192];
  size_t n = fread(buf, 1, sizeof buf, f);
  int hits = 0;
  for (size_t i = 0; i + 4 <= n; i++)
    if (memcmp(buf + i, from, 4) == 0) {
      memcpy(buf + i, to, 4);
      hits++;
    }
  rewind(f);
  fwrite(buf, 1, n, f);
  fclose(f);
  return hits;
}

/* Points of a C3D sharing a label (BTK's sample21 has two 'RANK'): all kept,
 * numbered "MKA (1)", "MKA (2)", … in point order with their own data, so
 * that nothing named 'MKA' shadows the others; when a numbered name is
 * already taken, the file is refused naming the two points. */
static void test_shared_c3d_labels(void)
{
  char dir[] = "/tmp/armdyn-markers-XXXXXX";
  if (!mkdtemp(dir))
    return;
  char path[128];
  snprintf(path, sizeof path, "%s/shared.c3d", dir);
  const char *names[] = {"MKA_", "MKB_", "MKC_", "MKD_"};
  AdTrc *t = ad_trc_new(2, 4, 100.0), *u = NULL;
  for (size_t m = 0; m < 4; m++) {
    ad_trc_set_name(t, m, names[m]);
    for (size_t f = 0; f < 2; f++) {
      ad_trc_set_point(t, f, m, (AdVec3){0.1 * (double)m, 0.01 * (double)f, 0.5});
    }
  }
  AdError err;
  AD_CHECK(ad_c3d_write(path, t, NULL, 0, &err) == AD_OK);
  AD_CHECK(patch_file(path, "MKB_", "MKA_") == 1 && patch_file(path, "MKD_", "MKA_") == 1);
  AD_CHECK_MSG(ad_markers_read(path, &u, NULL, &err) == AD_OK, "%s", err.message);
  if (u && u->n_markers == 4) {
    const char *want[] = {"MKA_ (1)", "MKA_ (2)", "MKC_", "MKA_ (3)"};
    for (size_t m = 0; m < 4; m++) {
      AD_CHECK_MSG(strcmp(u->names[m], want[m]) == 0, "point %zu: '%s'", m + 1, u->names[m]);
      AD_CHECK_ABS(ad_trc_point(u, 1, m).x, 0.1 * (double)m, 1e-6);
      AD_CHECK_ABS(ad_trc_point(u, 1, m).y, 0.01, 1e-6);
    }
  }
  ad_trc_free(u);
  u = NULL;
  /* "MKA_ (2)" exists already: two points would share it */
  ad_trc_set_name(t, 2, "MKA_ (2)");
  AD_CHECK(ad_c3d_write(path, t, NULL, 0, &err) == AD_OK);
  AD_CHECK(patch_file(path, "MKB_", "MKA_") == 1);
  AD_CHECK(ad_markers_read(path, &u, NULL, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "shared.c3d") && strstr(err.message, "'MKA_ (2)'") &&
                   strstr(err.message, "points 2 and 3"),
               "%s", err.message);
  ad_trc_free(u);
  ad_trc_free(t);
  remove(path);
  rmdir(dir);
}

static void test_map_parse(void)
{
  AdMarkerMap *m = NULL;
  AdError err;
  AD_CHECK(ad_marker_map_parse("name_in_file,protocol_marker\n# lab A\n\nR.Shoulder, SH\n"
                               "\"R.Elbow\",EL\r\n",
                               "map.csv", &m, &err) == AD_OK);
  if (m) {
    AD_CHECK(m->n == 2);
    AD_CHECK(strcmp(m->from[0], "R.Shoulder") == 0 && strcmp(m->to[0], "SH") == 0);
    AD_CHECK(strcmp(m->from[1], "R.Elbow") == 0 && strcmp(m->to[1], "EL") == 0);
  }
  ad_marker_map_free(m);
  struct {
    const char *text;
    long line;
    const char *why;
  } bad[] = {
      {"a,b\nc\n", 2, "two fields"},
      {"a,b\nc,d,e\n", 2, "two fields"},
      {"a,b\n,d\n", 2, "empty"},
      {"a,b\nc,d\na,e\n", 3, "twice"},
      {"a,b\nc,b\n", 2, "'b'"},
      {"name_in_file,protocol_marker\n", 0, "no marker"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    m = NULL;
    AD_CHECK(ad_marker_map_parse(bad[i].text, "m.csv", &m, &err) == AD_ERR_PARSE && !m);
    AD_CHECK_MSG(err.line == (bad[i].line ? bad[i].line : -1) && strstr(err.message, bad[i].why),
                 "case %zu: line %ld '%s'", i, err.line, err.message);
  }
}

static void test_map_apply(void)
{
  AdTrc *t = NULL;
  AdMarkerMap *m = NULL;
  AdError err;
  AD_CHECK(ad_trc_parse(TAB_TRC, "x.trc", &t, &err) == AD_OK);
  if (!t)
    return;
  AD_CHECK(ad_marker_map_parse("LELB,EL\n", "m.csv", &m, &err) == AD_OK);
  AD_CHECK(ad_marker_map_apply(m, t, "x.trc", &err) == AD_OK);
  AD_CHECK(strcmp(t->names[0], "RSHO") == 0 && strcmp(t->names[1], "EL") == 0);
  AD_CHECK(ad_trc_find(t, "EL") == 1);
  ad_marker_map_free(m);
  /* A map naming none of the file's markers: refused, the labels listed. */
  AD_CHECK(ad_marker_map_parse("NOPE,WR\nNADA,SH\n", "m.csv", &m, &err) == AD_OK);
  AD_CHECK(ad_marker_map_apply(m, t, "x.trc", &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "'NOPE'") && strstr(err.message, "RSHO, EL"), "%s",
               err.message);
  AD_CHECK(strcmp(t->names[0], "RSHO") == 0);
  ad_marker_map_free(m);
  /* Names the file lacks are skipped when others apply. */
  AD_CHECK(ad_marker_map_parse("NOPE,WR\nEL,ELB\n", "m.csv", &m, &err) == AD_OK);
  AD_CHECK(ad_marker_map_apply(m, t, "x.trc", &err) == AD_OK);
  AD_CHECK(strcmp(t->names[1], "ELB") == 0 && strcmp(t->names[0], "RSHO") == 0);
  ad_marker_map_free(m);
  /* Two markers would get one name. */
  AD_CHECK(ad_marker_map_parse("RSHO,ELB\n", "m.csv", &m, &err) == AD_OK);
  AD_CHECK(ad_marker_map_apply(m, t, "x.trc", &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "both"), "%s", err.message);
  AD_CHECK(strcmp(t->names[0], "RSHO") == 0);
  ad_marker_map_free(m);
  ad_trc_free(t);
}

int main(void)
{
  AD_TEST_RUN(test_trc_commas);
  AD_TEST_RUN(test_by_content);
  AD_TEST_RUN(test_shared_c3d_labels);
  AD_TEST_RUN(test_map_parse);
  AD_TEST_RUN(test_map_apply);
  return ad_test_finish();
}
