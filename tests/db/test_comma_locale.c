/* test_comma_locale.c — the store's texts hold numbers with a decimal
 * point whatever LC_NUMERIC (the window runs under the user's locale; on
 * it_IT.UTF-8 printf writes "0,5"): a trial's settings as the analysis
 * records them ("--hand-mass=0.5", as the CLI's options), the uncertainty
 * parameters of a record (ad_analysis_record_describe_bands), and the
 * limits in a range message follow the language. LC_NUMERIC
 * is a comma locale here (skips, 77, when none is generated). */
#include "db-test.h"

#include "ad-db-private.h"
#include "ad-trial-analyse.h"
#include "ad-trial-settings.h"

#include <locale.h>
#include <math.h>

static void test_settings_text(void)
{
  AdTrialSettings s;
  ad_trial_settings_init(&s);
  s.hand_mass_kg = 0.5;
  s.from_s = 1.25;
  s.to_s = 2.75;
  g_autofree gchar *text = ad_trial_settings_describe(&s);
  AD_CHECK_MSG(strstr(text, "\n--hand-mass=0.5\n--from=1.25\n--to=2.75\n") != NULL, "%s", text);
  /* What the CLI's option parser (strtod in the C locale) reads back. */
  const char *m = strstr(text, "--hand-mass=");
  AD_CHECK(m && g_ascii_strtod(m + 12, NULL) == 0.5);
  ad_trial_settings_clear(&s);
}

static void test_band_parameters(void)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  AdUncResult *u = g_new0(AdUncResult, 1);
  u->n_samples = 200;
  u->sources = 1u;
  u->n_cams = 2;
  u->sigma_px[0] = 0.5;
  u->sigma_px[1] = 0.75;
  u->calib_sigma_px[0] = 0.25;
  u->calib_sigma_px[1] = 1.5;
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    for (int k = 0; k < AD_UNC_N_SERIES; k++)
      u->share[s][k] = s == 0 ? 0.875 : (double)NAN;
  ad_analysis_record_describe_bands(r, u);
  const char *p = r->parameters;
  AD_CHECK_MSG(strstr(p, "uncertainty-pixel-noise-px=0.5 0.75\n") != NULL, "%s", p);
  AD_CHECK_MSG(strstr(p, "uncertainty-calibration-residual-px=0.25 1.5\n") != NULL, "%s", p);
  AD_CHECK_MSG(strstr(p, "=0.875 nan") != NULL, "%.400s", p);
  AD_CHECK_MSG(strstr(p, "0,") == NULL, "a decimal comma in %.400s", p);
  g_free(u);
}

/* A range message's limits follow the language (English here: a point),
 * not LC_NUMERIC (printf's %g wrote "0,5"). */
static void test_range_message(void)
{
  GError *err = NULL;
  AD_CHECK(!ad_db_check_finite_range(3.0, 0.5, 2.5, "Height", "m", &err));
  AD_CHECK_MSG(err && strcmp(err->message, "Height must be between 0.5 and 2.5 m.") == 0, "%s",
               err ? err->message : "no error");
  g_clear_error(&err);
}

int main(void)
{
  static const char *const commas[] = {"it_IT.UTF-8", "it_IT.utf8", "de_DE.UTF-8", "fr_FR.UTF-8"};
  const char *got = NULL;
  for (size_t i = 0; i < G_N_ELEMENTS(commas) && !got; i++)
    got = setlocale(LC_NUMERIC, commas[i]);
  if (!got || strcmp(localeconv()->decimal_point, ",") != 0) {
    printf("SKIP: no locale with a decimal comma is generated (it_IT.UTF-8: locale-gen; "
           "scripts/deps.sh generates it)\n");
    return AD_TEST_SKIP;
  }
  g_autofree gchar *probe = g_strdup_printf("%.2f", 0.25);
  printf("LC_NUMERIC=%s: g_strdup_printf writes %s\n", got, probe);
  AD_CHECK(strcmp(probe, "0,25") == 0); /* the locale really is in force */
  AD_TEST_RUN(test_settings_text);
  AD_TEST_RUN(test_band_parameters);
  AD_TEST_RUN(test_range_message);
  db_test_cleanup();
  return ad_test_finish();
}
