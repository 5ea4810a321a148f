/* test_lab_checks.c — an analysis run's lab checks of the static trial
 * (lab_axes.h: the arm not hanging, the medial directions against the
 * side), which `armdyn-cli analyse` prints as warnings, are kept in the
 * stored record's parameters for the Results screen and the report
 * (ad_report_lab_warnings): "lab-check-arm-from-up-deg=" with the angle
 * and "lab-check-warnings=" with the codes of the CLI's JSON, for each
 * combination of the two flags; none when neither is raised. */
#include "db-test.h"

#include "ad-trial-analyse.h"

#include <math.h>

static void run_case(int hanging_wrong, int medial_wrong, double deg, const char *want_codes)
{
  AdAnalysis *a = g_new0(AdAnalysis, 1); /* no frames: only the checks */
  a->rate_hz = 60.0;
  a->arm_from_up_deg = deg;
  a->arm_not_hanging = hanging_wrong;
  a->medial_wrong = medial_wrong;
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_from_run(a, 7, "--mass=70\n");
  const char *p = r ? r->parameters : "";
  g_autofree gchar *angle = g_strdup_printf("\nlab-check-arm-from-up-deg=%s\n", "47.25");
  AD_CHECK_MSG(deg != 47.25 || strstr(p, angle), "%s", p);
  if (want_codes) {
    g_autofree gchar *line = g_strdup_printf("\nlab-check-warnings=%s\n", want_codes);
    AD_CHECK_MSG(strstr(p, line) != NULL, "want %s in %s", want_codes, p);
  } else {
    AD_CHECK_MSG(strstr(p, "lab-check-warnings=") == NULL, "%s", p);
  }
  AD_CHECK(g_str_has_prefix(p, "--mass=70\n"));
  g_free(a);
}

static void test_codes(void)
{
  run_case(1, 0, 47.25, "arm_not_hanging");
  run_case(0, 1, 47.25, "medial_contradicts_side");
  run_case(1, 1, 47.25, "arm_not_hanging,medial_contradicts_side");
  run_case(0, 0, 47.25, NULL);
}

int main(void)
{
  AD_TEST_RUN(test_codes);
  db_test_cleanup();
  return ad_test_finish();
}
