/* test_norms.c — % of norm by hand from the shipped tables (data/norms/):
 * a man of 25 against Delp's wrist figures as printed; the sex factor
 * when only men were measured; the age curve (25 → 75 y: 71.5 %, linear);
 * a row of the patient's own sex wins over the factor; "no norm" where
 * none exists; the percentage; bad files named with line and column.
 */
#include "ad_test.h"

#include "armdyn/metrics.h"
#include "armdyn/norms.h"

#include <stdio.h>
#include <unistd.h>

static void test_lookup(void)
{
  AdNormTable *t = NULL;
  AdError err;
  AD_CHECK_MSG(ad_norms_read(&t, AD_SOURCE_DATADIR "/norms", &err) == AD_OK, "%s", err.message);
  if (!t)
    return;
  AdNormValue v;
  ad_norms_lookup(&v, t, AD_MOM_WRIST_FLEXION, +1, AD_SEX_MALE, 25);
  AD_CHECK(v.found);
  AD_CHECK_ABS(v.mean_Nm, 12.2, 1e-12);
  AD_CHECK_ABS(v.sd_Nm, 3.7, 1e-12);
  AD_CHECK(strstr(v.source, "Delp") != NULL);
  AD_CHECK_ABS(ad_norms_percent(6.1, &v), 50.0, 1e-9);
  AD_CHECK_ABS(ad_norms_percent(-6.1, &v), 50.0, 1e-9); /* magnitudes */
  ad_norms_lookup(&v, t, AD_MOM_WRIST_FLEXION, -1, AD_SEX_MALE, 25);
  AD_CHECK_ABS(v.mean_Nm, 7.1, 1e-12); /* extension */
  /* A woman: Delp measured men only; wrist factor = the "all" 0.57. */
  ad_norms_lookup(&v, t, AD_MOM_WRIST_RADIAL_DEV, -1, AD_SEX_FEMALE, 25);
  AD_CHECK(v.found && v.estimate);
  AD_CHECK_ABS(v.mean_Nm, 9.5 * 0.57, 1e-12);
  AD_CHECK_ABS(v.sd_Nm, 2.2 * 0.57, 1e-12);
  AD_CHECK_ABS(v.sex_factor, 0.57, 1e-12);
  /* Age: 75 y → 0.715; 50 y → halfway, 0.8575; 20 y → 1 (held); 90 → held. */
  static const double ages[] = {75, 50, 20, 90};
  static const double f[] = {0.715, 0.8575, 1.0, 0.715};
  for (int i = 0; i < 4; i++) {
    ad_norms_lookup(&v, t, AD_MOM_WRIST_FLEXION, +1, AD_SEX_MALE, ages[i]);
    AD_CHECK_ABS(v.mean_Nm, 12.2 * f[i], 1e-12);
    AD_CHECK_ABS(v.age_factor, f[i], 1e-12);
  }
  /* Both factors: a woman of 50, wrist flexion: 12.2 × 0.57 × 0.8575. */
  ad_norms_lookup(&v, t, AD_MOM_WRIST_FLEXION, +1, AD_SEX_FEMALE, 50);
  AD_CHECK_ABS(v.mean_Nm, 12.2 * 0.57 * 0.8575, 1e-12);
  AD_CHECK_ABS(ad_norms_percent(3.0, &v), 100.0 * 3.0 / (12.2 * 0.57 * 0.8575), 1e-9);
  /* Shoulder adduction: the women's own row wins (28.8), no sex factor. */
  ad_norms_lookup(&v, t, AD_MOM_SHOULDER_ABDUCTION, -1, AD_SEX_FEMALE, 25);
  AD_CHECK_ABS(v.mean_Nm, 28.8, 1e-12);
  AD_CHECK_ABS(v.sex_factor, 1.0, 0);
  AD_CHECK(isnan(v.sd_Nm)); /* the spread is not given */
  ad_norms_lookup(&v, t, AD_MOM_SHOULDER_ABDUCTION, +1, AD_SEX_MALE, NAN);
  AD_CHECK_ABS(v.mean_Nm, 24.0, 1e-12); /* derived 2:1, marked as an estimate */
  AD_CHECK(v.estimate);
  AD_CHECK_ABS(v.age_factor, 1.0, 0); /* age unknown: none applied */
  /* Pronation: sexes pooled ("any"), no sex factor. */
  ad_norms_lookup(&v, t, AD_MOM_ELBOW_PRONATION, +1, AD_SEX_FEMALE, 25);
  AD_CHECK_ABS(v.mean_Nm, 3.36, 1e-12);
  /* No norm: shoulder flexion, elbow flexion. */
  ad_norms_lookup(&v, t, AD_MOM_SHOULDER_FLEXION, +1, AD_SEX_MALE, 25);
  AD_CHECK(!v.found && isnan(ad_norms_percent(10.0, &v)));
  ad_norms_lookup(&v, t, AD_MOM_ELBOW_FLEXION, -1, AD_SEX_FEMALE, 40);
  AD_CHECK(!v.found);
  ad_norms_lookup(&v, NULL, AD_MOM_WRIST_FLEXION, +1, AD_SEX_MALE, 25);
  AD_CHECK(!v.found);
  /* Every row names its source. */
  for (size_t i = 0; i < t->n_rows; i++)
    AD_CHECK(strlen(t->row[i].source) > 10);
  ad_norms_free(t);
}

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  AD_CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static void test_bad_files(void)
{
  char dir[] = "/tmp/armdyn-norms-XXXXXX";
  AD_CHECK(mkdtemp(dir) != NULL);
  char path[256];
  snprintf(path, sizeof path, "%s/isometric.csv", dir);
  static const char *const bad[] = {
      "moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate,source\n"
      "elbow_flex,+,male,25,10,1,10,0,x\n",
      "moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate,source\n"
      "elbow_flexion,up,male,25,10,1,10,0,x\n",
      "moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate,source\n"
      "elbow_flexion,+,male,25,-3,1,10,0,x\n",
      "moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate,source\n"
      "elbow_flexion,+,male,25,10,1,10,0,\n",
      "moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate\n"
      "elbow_flexion,+,male,25,10,1,10,0\n"};
  static const char *const why[] = {"not a clinical moment", "not + or -", "positive",
                                    "source", "source"};
  for (int i = 0; i < 5; i++) {
    write_file(path, bad[i]);
    AdNormTable *t = NULL;
    AdError err;
    ad_error_clear(&err);
    AD_CHECK(ad_norms_read(&t, dir, &err) != AD_OK);
    AD_CHECK(t == NULL);
    AD_CHECK_MSG(strstr(err.message, "isometric.csv") && strstr(err.message, why[i]), "%s",
                 err.message);
    if (i < 4)
      AD_CHECK_MSG(strstr(err.message, ":2:") != NULL, "%s", err.message);
  }
  AdNormTable *t = NULL;
  AdError err;
  AD_CHECK(ad_norms_read(&t, "/nonexistent-armdyn", &err) == AD_ERR_IO);
  remove(path);
  rmdir(dir);
}

int main(void)
{
  AD_TEST_RUN(test_lookup);
  AD_TEST_RUN(test_bad_files);
  return ad_test_finish();
}
