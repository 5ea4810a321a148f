/* test_anthropometry.c — anthropometry against the paper's Table II, hand
 * calculations from the published fractions, and bad input. (The public
 * BSP tables are checked by test_anthropometry_tables.c.)
 *
 * Tolerances against Table II (65 kg, 1.74 m, Table II's lengths), for
 * Dempster/Winter: CoM offsets ≤ 1 mm (Table II is rounded to the mm and
 * REFERENCE §0.3 says the CoM positions match), masses ≤ 2 %, transverse
 * and longitudinal inertias ≤ 5 % (the paper's Dempster radii are not
 * published; 1–4.4 % is what the published radii give).
 */
#include "ad_test.h"

#include "armdyn/anthropometry.h"

/* Table II of the paper, typed from the paper. */
static const double tab2[3][6] = {
  {1.85, 0.118, 0.151, 0.42e-2, 1.40e-2, 1.40e-2},
  {1.05, 0.114, 0.151, 2.05e-3, 6.85e-3, 6.85e-3},
  {0.39, 0.039, 0.038, 1.28e-4, 2.13e-4, 2.13e-4},
};

static AdAnthroInput paper_subject(void)
{
  AdAnthroInput in = {65.0, 1.74, AD_SEX_MALE,
                      {tab2[0][1] + tab2[0][2], tab2[1][1] + tab2[1][2], tab2[2][1] + tab2[2][2]}};
  return in;
}

static void test_paper_preset_is_table2(void)
{
  AdSegmentParams p[3];
  AdError err;
  ad_error_clear(&err);
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_PAPER, NULL, &err) == AD_OK);
  for (int s = 0; s < 3; s++) {
    AD_CHECK(p[s].mass == tab2[s][0]);
    AD_CHECK(p[s].a == tab2[s][1]);
    AD_CHECK(p[s].b == tab2[s][2]);
    AD_CHECK(p[s].Jxx == tab2[s][3]);
    AD_CHECK(p[s].Jyy == tab2[s][4]);
    AD_CHECK(p[s].Jzz == tab2[s][5]);
  }
  /* Given an input, the preset still checks it. */
  AdAnthroInput bad = paper_subject();
  bad.mass_kg = -1.0;
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_PAPER, &bad, &err) == AD_ERR_BAD_INPUT);
}

static void test_dempster_matches_table2(void)
{
  AdAnthroInput in = paper_subject();
  AdSegmentParams p[3];
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DEMPSTER_WINTER, &in, NULL) == AD_OK);
  for (int s = 0; s < 3; s++) {
    AD_CHECK_REL(p[s].mass, tab2[s][0], 0.02, 0.0);
    AD_CHECK_ABS(p[s].a, tab2[s][1], 1e-3);
    AD_CHECK_ABS(p[s].b, tab2[s][2], 1e-3);
    AD_CHECK_ABS(p[s].a + p[s].b, tab2[s][1] + tab2[s][2], 1e-15);
    AD_CHECK_REL(p[s].Jxx, tab2[s][3], 0.05, 0.0);
    AD_CHECK_REL(p[s].Jyy, tab2[s][4], 0.05, 0.0);
    AD_CHECK_REL(p[s].Jzz, tab2[s][5], 0.05, 0.0);
  }
}

/* Hand calculation from Winter's Table 4.1 numbers (typed here, not read
 * from the code) for the forearm of a 80 kg subject with L = 0.30 m. */
static void test_dempster_hand_calculation(void)
{
  AdAnthroInput in = {80.0, 1.80, AD_SEX_FEMALE, {0.33, 0.30, 0.09}};
  AdSegmentParams p[3];
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DEMPSTER_WINTER, &in, NULL) == AD_OK);
  AD_CHECK_REL(p[1].mass, 1.28, 1e-14, 0.0);                  /* 0.016 · 80 */
  AD_CHECK_REL(p[1].a, 0.129, 1e-14, 0.0);                    /* 0.430 · 0.30 */
  AD_CHECK_REL(p[1].b, 0.171, 1e-14, 0.0);
  AD_CHECK_REL(p[1].Jyy, 1.28 * 0.0909 * 0.0909, 1e-13, 0.0); /* (0.303 · 0.30)² */
  AD_CHECK_REL(p[1].Jzz, p[1].Jyy, 1e-15, 0.0);
  AD_CHECK_REL(p[1].Jxx, 0.30 * 1.28 * 0.0909 * 0.0909, 1e-13, 0.0);
  AD_CHECK_REL(p[2].Jxx, 0.60 * 0.48 * pow(0.297 * 0.09, 2), 1e-13, 0.0);
  AD_CHECK_REL(p[0].mass, 2.24, 1e-14, 0.0);                  /* 0.028 · 80 */
  AD_CHECK_REL(p[0].a, 0.436 * 0.33, 1e-14, 0.0);
}

static void test_de_leva_and_clauser(void)
{
  AdAnthroInput in = paper_subject();
  AdSegmentParams p[3], f[3];
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DE_LEVA, &in, NULL) == AD_OK);
  /* de Leva male upper arm: 2.71 %, CoM 57.72 %, r_trans 26.9 %, r_sag 28.5 %, r_long 15.8 %. */
  AD_CHECK_REL(p[0].mass, 0.0271 * 65.0, 1e-14, 0.0);
  AD_CHECK_REL(p[0].a, 0.5772 * 0.269, 1e-14, 0.0);
  AD_CHECK_REL(p[0].Jyy, 0.0271 * 65.0 * pow(0.269 * 0.269, 2), 1e-13, 0.0);
  AD_CHECK_REL(p[0].Jzz, 0.0271 * 65.0 * pow(0.285 * 0.269, 2), 1e-13, 0.0);
  AD_CHECK_REL(p[0].Jxx, 0.0271 * 65.0 * pow(0.158 * 0.269, 2), 1e-13, 0.0);
  /* The sagittal radius (about antero-posterior z) exceeds the transverse one. */
  for (int s = 0; s < 3; s++)
    AD_CHECK(p[s].Jzz > p[s].Jyy && p[s].Jxx < p[s].Jyy);
  in.sex = AD_SEX_FEMALE;
  AD_CHECK(ad_anthropometry_compute(f, AD_ANTHRO_DE_LEVA, &in, NULL) == AD_OK);
  AD_CHECK_REL(f[2].mass, 0.0056 * 65.0, 1e-14, 0.0);
  AD_CHECK_REL(f[2].a, 0.7474 * 0.077, 1e-14, 0.0);
  AD_CHECK_REL(f[1].Jxx, 0.0138 * 65.0 * pow(0.094 * 0.265, 2), 1e-13, 0.0);

  in.sex = AD_SEX_MALE;
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_CLAUSER, &in, NULL) == AD_OK);
  AD_CHECK_REL(p[0].mass, 0.0263 * 65.0, 1e-14, 0.0);
  AD_CHECK_REL(p[1].a, 0.3896 * 0.265, 1e-14, 0.0);
  /* Hand: 18.02 % of wrist→fingertip, that length = L3 · 0.790 / 0.3624. */
  AD_CHECK_REL(p[2].a, 0.1802 * 0.077 * 0.790 / 0.3624, 1e-13, 0.0);
  AD_CHECK(p[2].a > 0.0 && p[2].b > 0.0);
  /* Clauser's mass fractions do not reproduce Table II (REFERENCE §0.3):
   * the upper arm is ≥ 7 % lighter. */
  AD_CHECK(p[0].mass < 0.93 * tab2[0][0]);
}

/* Lengths derived from height: de Leva's Table 1 means. */
static void test_lengths_from_height(void)
{
  AdAnthroInput in = {65.0, 1.74, AD_SEX_MALE, {0.0, 0.0, 0.0}};
  AdSegmentParams p[3];
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DEMPSTER_WINTER, &in, NULL) == AD_OK);
  const double expect_mm[3] = {281.7, 268.9, 86.2};
  for (int s = 0; s < 3; s++) {
    AD_CHECK_REL(p[s].a + p[s].b, expect_mm[s] / 1741.0 * 1.74, 1e-14, 0.0);
    /* The paper's subject (same height) is within 15 % of the population mean. */
    AD_CHECK_REL(p[s].a + p[s].b, tab2[s][1] + tab2[s][2], 0.15, 0.0);
  }
  /* One measured length, the others from height. */
  in.length_m[1] = 0.25;
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DEMPSTER_WINTER, &in, NULL) == AD_OK);
  AD_CHECK_REL(p[1].a + p[1].b, 0.25, 1e-15, 0.0);
  AD_CHECK_REL(p[0].a + p[0].b, 281.7 / 1741.0 * 1.74, 1e-14, 0.0);
  in.sex = AD_SEX_FEMALE;
  in.height_m = 1.60;
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DE_LEVA, &in, NULL) == AD_OK);
  AD_CHECK_REL(p[2].a + p[2].b, 78.0 / 1735.0 * 1.60, 1e-14, 0.0);
  /* Scaling: inertia ∝ m L². */
  AdSegmentParams q[3];
  AdAnthroInput in2 = in;
  in2.mass_kg = 2.0 * in.mass_kg;
  in2.height_m = 1.2 * in.height_m;
  AD_CHECK(ad_anthropometry_compute(q, AD_ANTHRO_DE_LEVA, &in2, NULL) == AD_OK);
  AD_CHECK_REL(q[0].Jyy, p[0].Jyy * 2.0 * 1.44, 1e-13, 0.0);
}

static int has(const AdError *e, const char *word) { return strstr(e->message, word) != NULL; }

static void test_bad_input(void)
{
  AdSegmentParams p[3];
  AdError err;
  const AdAnthroInput good = paper_subject();
  struct { AdAnthroInput in; const char *word; } cases[] = {
    {good, "mass"}, {good, "mass"}, {good, "mass"}, {good, "height"}, {good, "height"},
    {good, "height"}, {good, "forearm length"}, {good, "hand length"}, {good, "upper arm length"},
    {good, "sex"},
  };
  cases[0].in.mass_kg = 0.0;
  cases[1].in.mass_kg = NAN;
  cases[2].in.mass_kg = -3.0;
  cases[3].in.height_m = 0.4;
  cases[4].in.height_m = 2.6;
  cases[5].in.height_m = INFINITY;
  cases[6].in.length_m[1] = -0.2;
  cases[7].in.length_m[2] = NAN;
  cases[8].in.length_m[0] = 3.0;
  cases[9].in.sex = (AdSex)7;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
    for (int m = AD_ANTHRO_PAPER; m < AD_ANTHRO_N_METHODS; m++) {
      ad_error_clear(&err);
      AdStatus st = ad_anthropometry_compute(p, (AdAnthroMethod)m, &cases[i].in, &err);
      AD_CHECK_MSG(st == AD_ERR_BAD_INPUT && has(&err, cases[i].word),
                   "case %zu method %d: status %d, message '%s'", i, m, (int)st, err.message);
    }
  AD_CHECK(ad_anthropometry_compute(p, AD_ANTHRO_DE_LEVA, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_anthropometry_compute(p, (AdAnthroMethod)42, &good, &err) == AD_ERR_RANGE);
  AdAnthroMethod m;
  AD_CHECK(ad_anthro_method_parse("deleva", &m, NULL) == AD_OK && m == AD_ANTHRO_DE_LEVA);
  AD_CHECK(ad_anthro_method_parse("clauser", &m, NULL) == AD_OK && m == AD_ANTHRO_CLAUSER);
  AD_CHECK(ad_anthro_method_parse("paper", &m, NULL) == AD_OK && m == AD_ANTHRO_PAPER);
  AD_CHECK(ad_anthro_method_parse("zatsiorsky", &m, &err) == AD_ERR_BAD_INPUT &&
           has(&err, "zatsiorsky"));
  for (int k = 0; k < AD_ANTHRO_N_METHODS; k++)
    AD_CHECK(ad_anthro_method_parse(ad_anthro_method_name((AdAnthroMethod)k), &m, NULL) == AD_OK &&
             m == (AdAnthroMethod)k);
}

/* The comparison table of the README: every method vs Table II for 65 kg,
 * 1.74 m with Table II's lengths. Printed, and bounded so that a changed
 * constant shows up. */
static void test_comparison_table(void)
{
  static const char *const seg[3] = {"upper arm", "forearm", "hand"};
  AdAnthroInput in = paper_subject();
  /* Worst relative mass error and worst CoM error (m) allowed per method. */
  const double mass_bound[AD_ANTHRO_N_METHODS] = {0.0, 0.02, 0.09, 0.13};
  const double com_bound[AD_ANTHRO_N_METHODS] = {0.0, 0.001, 0.03, 0.04};
  printf("method     segment    m(kg)  dm%%    a(m)   da(mm)  Jxx      dJxx%%  Jyy      dJyy%%  Jzz      dJzz%%\n");
  for (int m = AD_ANTHRO_PAPER; m < AD_ANTHRO_N_METHODS; m++) {
    AdSegmentParams p[3];
    AD_CHECK(ad_anthropometry_compute(p, (AdAnthroMethod)m, &in, NULL) == AD_OK);
    for (int s = 0; s < 3; s++) {
      double dm = 100.0 * (p[s].mass / tab2[s][0] - 1.0);
      double da = 1000.0 * (p[s].a - tab2[s][1]);
      double dx = 100.0 * (p[s].Jxx / tab2[s][3] - 1.0);
      double dy = 100.0 * (p[s].Jyy / tab2[s][4] - 1.0);
      double dz = 100.0 * (p[s].Jzz / tab2[s][5] - 1.0);
      printf("%-10s %-10s %5.3f %+5.1f  %5.4f %+6.1f  %.3e %+6.1f  %.3e %+6.1f  %.3e %+6.1f\n",
             ad_anthro_method_name((AdAnthroMethod)m), seg[s], p[s].mass, dm, p[s].a, da, p[s].Jxx,
             dx, p[s].Jyy, dy, p[s].Jzz, dz);
      AD_CHECK_MSG(fabs(dm) <= 100.0 * mass_bound[m] + 1e-9, "%s %s mass", ad_anthro_method_name((AdAnthroMethod)m), seg[s]);
      AD_CHECK_MSG(fabs(da) <= 1000.0 * com_bound[m] + 1e-9, "%s %s CoM", ad_anthro_method_name((AdAnthroMethod)m), seg[s]);
    }
  }
}

int main(void)
{
  AD_TEST_RUN(test_paper_preset_is_table2);
  AD_TEST_RUN(test_dempster_matches_table2);
  AD_TEST_RUN(test_dempster_hand_calculation);
  AD_TEST_RUN(test_de_leva_and_clauser);
  AD_TEST_RUN(test_lengths_from_height);
  AD_TEST_RUN(test_bad_input);
  AD_TEST_RUN(test_comparison_table);
  return ad_test_finish();
}
