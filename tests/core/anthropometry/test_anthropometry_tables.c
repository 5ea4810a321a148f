/* test_anthropometry_tables.c — conformance: the constants of
 * anthropometry.c against the public body-segment-parameter tables in
 * $ARMDYN_CONFORMANCE_DATA/anthropometry (Dempster via Winter, de Leva male
 * and female, as tabulated in the BMC course material). Skips (77) when the
 * variable is unset.
 */
#include "ad_test.h"

#include "armdyn/anthropometry.h"

#include <errno.h>

/* Finds the row whose first field (trimmed) is `segment` and returns its
 * fields in f (up to nf), or 0 when absent. */
static int table_row(const char *path, const char *segment, char f[][32], int nf)
{
  FILE *fp = fopen(path, "r");
  if (!fp)
    return -1;
  char line[1024];
  int found = 0;
  while (!found && fgets(line, sizeof line, fp)) {
    int n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(line, "\t\r\n", &save); tok && n < nf; tok = strtok_r(NULL, "\t\r\n", &save)) {
      while (*tok == ' ')
        tok++;
      size_t len = strlen(tok);
      while (len > 0 && tok[len - 1] == ' ')
        tok[--len] = '\0';
      snprintf(f[n++], 32, "%s", tok);
    }
    if (n > 0 && strcmp(f[0], segment) == 0)
      found = n;
  }
  fclose(fp);
  return found;
}

static double num(const char *s)
{
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  return (end == s || errno) ? (double)NAN : v;
}

static void test_tables(const char *dir)
{
  char path[1024];
  char f[16][32];
  static const char *const dw_names[3] = {"Upper arm", "Forearm", "Hand"};
  snprintf(path, sizeof path, "%s/anthropometry/BSP_DempsterWinter.txt", dir);
  for (int s = 0; s < 3; s++) {
    /* Segment Definition Mass CMprox CMdist RgCM Rgprox Rgdist */
    int n = table_row(path, dw_names[s], f, 16);
    AD_CHECK_MSG(n >= 6, "%s: row %s (got %d fields)", path, dw_names[s], n);
    if (n < 6)
      return;
    AdAnthroFractions fr;
    AD_CHECK(ad_anthro_fractions(&fr, AD_ANTHRO_DEMPSTER_WINTER, AD_SEX_MALE, s) == AD_OK);
    AD_CHECK_ABS(fr.mass, num(f[2]), 1e-12);
    AD_CHECK_ABS(fr.com_prox, num(f[3]), 1e-12);
    AD_CHECK_ABS(fr.rg_trans, num(f[5]), 1e-12);
    AD_CHECK_ABS(fr.rg_sag, num(f[5]), 1e-12);
  }
  static const char *const files[2] = {"BSPmale_ZdeLeva.txt", "BSPfemale_ZdeLeva.txt"};
  static const char *const dl_names[3] = {"Upper arm", "Forearm", "Hand"};
  static const char *const dl_ends[3] = {"SJC-EJC", "EJC-WJC", "WJC-MET3"};
  for (int sex = 0; sex < 2; sex++) {
    snprintf(path, sizeof path, "%s/anthropometry/%s", dir, files[sex]);
    for (int s = 0; s < 3; s++) {
      /* Segment Endpoints Mass CMLong RgSag RgTrans RgLong */
      int n = table_row(path, dl_names[s], f, 16);
      AD_CHECK_MSG(n >= 7, "%s: row %s", path, dl_names[s]);
      if (n < 7)
        return;
      AD_CHECK_MSG(strcmp(f[1], dl_ends[s]) == 0, "%s: %s endpoints %s", path, dl_names[s], f[1]);
      AdAnthroFractions fr;
      AD_CHECK(ad_anthro_fractions(&fr, AD_ANTHRO_DE_LEVA, (AdSex)sex, s) == AD_OK);
      AD_CHECK_ABS(fr.mass, num(f[2]), 1e-12);
      AD_CHECK_ABS(fr.com_prox, num(f[3]), 1e-12);
      AD_CHECK_ABS(fr.rg_sag, num(f[4]), 1e-12);
      AD_CHECK_ABS(fr.rg_trans, num(f[5]), 1e-12);
      AD_CHECK_ABS(fr.rg_long, num(f[6]), 1e-12);
    }
  }
}

int main(void)
{
  char buf[1024];
  if (!ad_test_conformance_path(buf, sizeof buf, "anthropometry"))
    return AD_TEST_SKIP;
  test_tables(ad_test_conformance_dir());
  printf("%s anthropometry tables\n", ad_test_failed_checks ? "FAIL" : "ok  ");
  return ad_test_finish();
}
