/* The CSV reader: columns by name, and errors that name file, line, column. */
#include "ad_test.h"
#include "armdyn/csv.h"

static void test_reads_by_name(void)
{
  AdCsv *csv = NULL;
  AdError err;
  AD_CHECK(ad_csv_parse("# comment\nt, b ,\"a,c\"\n1,2,3\n\n4,5e-1,\"x\"\"y\"\r\n", "k.csv", &csv, &err) == AD_OK);
  AD_CHECK(ad_csv_n_rows(csv) == 2 && ad_csv_n_cols(csv) == 3);
  AD_CHECK(ad_csv_find(csv, "b") == 1);
  AD_CHECK(ad_csv_find(csv, "a,c") == 2);
  AD_CHECK(ad_csv_find(csv, "zz") == -1);
  double v = 0;
  AD_CHECK(ad_csv_double(csv, 1, 1, &v, &err) == AD_OK);
  AD_CHECK_ABS(v, 0.5, 0);
  AD_CHECK(strcmp(ad_csv_text(csv, 1, 2), "x\"y") == 0);
  AD_CHECK(ad_csv_line(csv, 1) == 5);
  AD_CHECK(ad_csv_double(csv, 1, 2, &v, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "k.csv:5: column 3") != NULL, "%s", err.message);
  AD_CHECK(err.line == 5 && err.column == 3);
  int col;
  AD_CHECK(ad_csv_require(csv, "e0_1", &col, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "k.csv:2: missing column 'e0_1'") != NULL, "%s", err.message);
  ad_csv_free(csv);
}

static void test_rejects_bad_files(void)
{
  AdCsv *csv = NULL;
  AdError err;
  AD_CHECK(ad_csv_parse("", "e.csv", &csv, &err) == AD_ERR_PARSE && csv == NULL);
  AD_CHECK(ad_csv_parse("a,b\n1\n", "f.csv", &csv, &err) == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, "f.csv:2:") != NULL, "%s", err.message);
  AD_CHECK(ad_csv_parse("a\n\"open\n", "q.csv", &csv, &err) == AD_ERR_PARSE);
  AD_CHECK(ad_csv_parse("a,b\nnan,1\n", "n.csv", &csv, &err) == AD_OK);
  double v;
  AD_CHECK(ad_csv_double(csv, 0, 0, &v, &err) == AD_ERR_PARSE);
  AD_CHECK(ad_csv_double(csv, 0, 1, &v, &err) == AD_OK && v == 1.0);
  ad_csv_free(csv);
  /* A subnormal is a number; an overflow is not. */
  AD_CHECK(ad_csv_parse("a,b\n1e-320,1e999\n", "s.csv", &csv, &err) == AD_OK);
  AD_CHECK(ad_csv_double(csv, 0, 0, &v, &err) == AD_OK && v > 0.0 && v < 1e-300);
  AD_CHECK(ad_csv_double(csv, 0, 1, &v, &err) == AD_ERR_PARSE);
  ad_csv_free(csv);
  AD_CHECK(ad_csv_read("/nonexistent/k.csv", &csv, &err) == AD_ERR_IO);
  AD_CHECK(strstr(err.message, "/nonexistent/k.csv") != NULL);
}

int main(void)
{
  AD_TEST_RUN(test_reads_by_name);
  AD_TEST_RUN(test_rejects_bad_files);
  return ad_test_finish();
}
