/* The K.csv reader of invdyn: columns by name in any order, round trip
 * through the writer, and errors naming file, line and column. */
#include "ad_test.h"
#include "armdyn/kinematics_csv.h"

#include <stdio.h>

/* A one-frame K.csv with the columns reversed; value of column j (in the
 * reference order: t, q, qd, qdd) is given by val(j). */
static double val(int j) { return j == 0 ? 0.5 : 0.01 * j; }

static void build(char *buf, size_t size, int skip_col, const char *cell_override, int ocol,
                  double enorm)
{
  char names[64][16];
  snprintf(names[0], 16, "t");
  for (int o = 0; o < 3; o++)
    for (int i = 0; i < 21; i++)
      ad_kinematics_column_name(names[1 + o * 21 + i], 16, o, i / 7, i % 7);
  size_t n = 0;
  int first = 1;
  for (int j = 63; j >= 0; j--) {
    if (j == skip_col)
      continue;
    n += (size_t)snprintf(buf + n, size - n, "%s%s", first ? "" : ",", names[j]);
    first = 0;
  }
  n += (size_t)snprintf(buf + n, size - n, ",extra\n");
  first = 1;
  for (int j = 63; j >= 0; j--) {
    if (j == skip_col)
      continue;
    double v = val(j);
    int eul = j >= 1 && j <= 21 && ((j - 1) % 7) >= 3;
    if (eul) /* Euler parameters: (enorm, 0, 0, 0) for every body */
      v = ((j - 1) % 7) == 3 ? enorm : 0.0;
    if (j == ocol)
      n += (size_t)snprintf(buf + n, size - n, "%s%s", first ? "" : ",", cell_override);
    else
      n += (size_t)snprintf(buf + n, size - n, "%s%.17g", first ? "" : ",", v);
    first = 0;
  }
  snprintf(buf + n, size - n, ",zz\n");
}

static void test_reads_by_name(void)
{
  static char buf[8192];
  build(buf, sizeof buf, -1, NULL, -1, 1.0);
  AdKinematics *k = NULL;
  AdError err;
  AD_CHECK_MSG(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_OK, "%s", err.message);
  if (!k)
    return;
  AD_CHECK(k->n_frames == 1 && k->line[0] == 2);
  AD_CHECK(k->t[0] == 0.5);
  AD_CHECK(k->q[0] == val(1) && k->q[3] == 1.0 && k->q[4] == 0.0);
  AD_CHECK(k->qd[20] == val(1 + 21 + 20) && k->qdd[0] == val(43));
  /* round trip */
  char path[] = "/tmp/armdyn-kcsv-XXXXXX";
  int fd = mkstemp(path);
  AD_CHECK(fd >= 0);
  if (fd >= 0) {
    fclose(fdopen(fd, "w"));
    AD_CHECK(ad_kinematics_csv_write(path, k, &err) == AD_OK);
    AdKinematics *k2 = NULL;
    AD_CHECK(ad_kinematics_csv_read(path, &k2, &err) == AD_OK);
    if (k2) {
      AD_CHECK(memcmp(k->q, k2->q, sizeof(double) * 21) == 0);
      AD_CHECK(memcmp(k->qdd, k2->qdd, sizeof(double) * 21) == 0);
    }
    ad_kinematics_free(k2);
    remove(path);
  }
  ad_kinematics_free(k);
}

static void test_errors(void)
{
  static char buf[8192];
  AdKinematics *k = NULL;
  AdError err;
  /* missing column e2d_3 (reference index 1 + 21 + 19) */
  build(buf, sizeof buf, 1 + 21 + 19, NULL, -1, 1.0);
  AD_CHECK(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_ERR_PARSE && !k);
  AD_CHECK_MSG(strstr(err.message, "k.csv:1: missing column 'e2d_3'") != NULL, "%s", err.message);
  /* a non-number in x_2 (reference index 8; file column 64 − 8 = 56) */
  build(buf, sizeof buf, -1, "abc", 8, 1.0);
  AD_CHECK(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "k.csv:2: column 56 (x_2)") != NULL, "%s", err.message);
  AD_CHECK(err.line == 2 && err.column == 56);
  build(buf, sizeof buf, -1, "nan", 8, 1.0);
  AD_CHECK(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "k.csv:2: column 56 (x_2)") != NULL, "%s", err.message);
  /* Euler parameters of norm 1.01; e0_1 is reference index 4, file column 60 */
  build(buf, sizeof buf, -1, NULL, -1, 1.01);
  AD_CHECK(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "k.csv:2: column 60 (e0_1)") != NULL, "%s", err.message);
  AD_CHECK(err.line == 2 && err.column == 60);
  /* within the tolerance */
  build(buf, sizeof buf, -1, NULL, -1, 1.0009);
  AD_CHECK(ad_kinematics_csv_parse(buf, "k.csv", &k, &err) == AD_OK);
  ad_kinematics_free(k);
  k = NULL;
  AD_CHECK(ad_kinematics_csv_parse("t\n", "h.csv", &k, &err) == AD_ERR_PARSE);
  AD_CHECK(ad_kinematics_csv_read("/nonexistent/K.csv", &k, &err) == AD_ERR_IO);
}

int main(void)
{
  AD_TEST_RUN(test_reads_by_name);
  AD_TEST_RUN(test_errors);
  return ad_test_finish();
}
