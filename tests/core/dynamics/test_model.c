/* The arm model as data: the paper's Table II preset and the geometry of
 * DESIGN §3, and validation of every parameter. */
#include "ad_test.h"
#include "armdyn/model.h"

static void test_paper(void)
{
  AdModel m;
  ad_model_paper(&m);
  AD_CHECK(ad_model_validate(&m, NULL) == AD_OK);
  /* Table II */
  AD_CHECK(m.body[0].mass == 1.85 && m.body[1].mass == 1.05 && m.body[2].mass == 0.39);
  AD_CHECK(m.body[0].a == 0.118 && m.body[0].b == 0.151);
  AD_CHECK(m.body[1].a == 0.114 && m.body[1].b == 0.151);
  AD_CHECK(m.body[2].a == 0.039 && m.body[2].b == 0.038);
  AD_CHECK(m.body[0].Jxx == 0.42e-2 && m.body[0].Jyy == 1.40e-2 && m.body[0].Jzz == 1.40e-2);
  AD_CHECK(m.body[1].Jxx == 2.05e-3 && m.body[1].Jyy == 6.85e-3 && m.body[1].Jzz == 6.85e-3);
  AD_CHECK(m.body[2].Jxx == 1.28e-4 && m.body[2].Jyy == 2.13e-4 && m.body[2].Jzz == 2.13e-4);
  AD_CHECK_ABS(ad_model_total_mass(&m), 3.29, 1e-15);
  /* geometry of DESIGN §3 */
  AD_CHECK(m.shoulder_arm.x == 0.118 && m.elbow_arm.x == -0.151);
  AD_CHECK(m.elbow_forearm.x == 0.114 && m.wrist_forearm.x == -0.151 && m.wrist_hand.x == 0.039);
  AD_CHECK(m.g12.y == 1.0 && m.f22.x == 1.0 && m.g23.y == 1.0 && m.h23.z == 1.0 && m.h33.z == 1.0);
  AD_CHECK_ABS(m.alpha * 180.0 / AD_PI, 95.0, 1e-12);
  AD_CHECK_ABS(m.cos_alpha, -0.087155742747658, 1e-14);
  AD_CHECK(m.gravity.z == -9.81 && m.gravity.x == 0.0 && m.gravity.y == 0.0);
  AD_CHECK(ad_v3_norm(m.shoulder_centre) == 0.0);
}

static void test_validation(void)
{
  AdBodyParams b[3];
  for (int i = 0; i < 3; i++)
    b[i] = ad_model_paper_body(i);
  AdModel m;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, 0, -9.8), ad_v3(0.1, 0.2, 1.4), &err) == AD_OK);
  AD_CHECK(m.shoulder_centre.z == 1.4 && m.cos_alpha == cos(1.6));

  b[1].mass = -1.0;
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, 0, -9.8), ad_v3(0, 0, 0), &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "forearm mass") != NULL, "%s", err.message);
  b[1] = ad_model_paper_body(1);
  b[2].b = NAN;
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, 0, -9.8), ad_v3(0, 0, 0), &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "hand lengths") != NULL, "%s", err.message);
  b[2] = ad_model_paper_body(2);
  b[0].Jxx = 0.03; /* > Jyy + Jzz: no rigid body has it */
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, 0, -9.8), ad_v3(0, 0, 0), &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "triangle") != NULL, "%s", err.message);
  b[0].Jxx = 0.0;
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, 0, -9.8), ad_v3(0, 0, 0), &err) == AD_ERR_BAD_INPUT);
  b[0] = ad_model_paper_body(0);
  AD_CHECK(ad_model_init(&m, b, 0.0, ad_v3(0, 0, -9.8), ad_v3(0, 0, 0), &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "valgus") != NULL, "%s", err.message);
  AD_CHECK(ad_model_init(&m, b, 1.6, ad_v3(0, INFINITY, -9.8), ad_v3(0, 0, 0), &err) ==
           AD_ERR_BAD_INPUT);

  /* edited fields are checked again */
  ad_model_paper(&m);
  m.g12 = ad_v3(0, 2, 0);
  AD_CHECK(ad_model_validate(&m, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "g12") != NULL, "%s", err.message);
  ad_model_paper(&m);
  m.h23 = ad_v3(0, 1, 0); /* parallel to g23 */
  AD_CHECK(ad_model_validate(&m, &err) == AD_ERR_BAD_INPUT);
  ad_model_paper(&m);
  m.alpha = 1.0; /* cos_alpha no longer matches */
  AD_CHECK(ad_model_validate(&m, &err) == AD_ERR_BAD_INPUT);
}

int main(void)
{
  AD_TEST_RUN(test_paper);
  AD_TEST_RUN(test_validation);
  return ad_test_finish();
}
