/* model.c — construction and validation of the arm model (see model.h).
 * The paper's preset is its Table II with the geometry of DESIGN §3. */
#include "armdyn/model.h"

static const char *const body_names[AD_N_BODIES] = {"arm", "forearm", "hand"};

AdBodyParams ad_model_paper_body(int i)
{
  /* Table II: a (m), b (m), m (kg), Jxx, Jyy, Jzz (kg·m²). */
  static const AdBodyParams table[AD_N_BODIES] = {
    {1.85, 0.118, 0.151, 0.42e-2, 1.40e-2, 1.40e-2},
    {1.05, 0.114, 0.151, 2.05e-3, 6.85e-3, 6.85e-3},
    {0.39, 0.039, 0.038, 1.28e-4, 2.13e-4, 2.13e-4},
  };
  AD_ASSERT(i >= 0 && i < AD_N_BODIES);
  return table[i];
}

static int finite3(AdVec3 v) { return ad_v3_isfinite(v); }

static AdStatus check_unit(AdVec3 v, const char *name, AdError *err)
{
  if (!finite3(v) || fabs(ad_v3_norm(v) - 1.0) > 1e-9)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: axis %s is not a unit vector", name);
  return AD_OK;
}

static AdStatus check_point(AdVec3 v, const char *name, AdError *err)
{
  if (!finite3(v))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: joint point %s is not finite", name);
  return AD_OK;
}

AdStatus ad_model_validate(const AdModel *m, AdError *err)
{
  AD_ASSERT(m);
  for (int i = 0; i < AD_N_BODIES; i++) {
    const AdBodyParams *b = &m->body[i];
    const char *n = body_names[i];
    if (!(isfinite(b->mass) && b->mass > 0.0))
      return ad_error_set(err, AD_ERR_BAD_INPUT, "model: %s mass %g kg must be finite and > 0", n, b->mass);
    if (!(isfinite(b->a) && b->a > 0.0) || !(isfinite(b->b) && b->b > 0.0))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "model: %s lengths a = %g m, b = %g m must be finite and > 0", n, b->a, b->b);
    double J[3] = {b->Jxx, b->Jyy, b->Jzz};
    for (int k = 0; k < 3; k++)
      if (!(isfinite(J[k]) && J[k] > 0.0))
        return ad_error_set(err, AD_ERR_BAD_INPUT,
                            "model: %s inertia component %d = %g kg·m² must be finite and > 0", n, k, J[k]);
    for (int k = 0; k < 3; k++) {
      double other = J[(k + 1) % 3] + J[(k + 2) % 3];
      if (J[k] > other * (1.0 + 1e-9))
        return ad_error_set(err, AD_ERR_BAD_INPUT,
                            "model: %s inertia (%g, %g, %g) kg·m² violates the triangle inequality",
                            n, J[0], J[1], J[2]);
    }
  }
  AdStatus st;
  if ((st = check_point(m->shoulder_arm, "shoulder_arm", err)) ||
      (st = check_point(m->elbow_arm, "elbow_arm", err)) ||
      (st = check_point(m->elbow_forearm, "elbow_forearm", err)) ||
      (st = check_point(m->wrist_forearm, "wrist_forearm", err)) ||
      (st = check_point(m->wrist_hand, "wrist_hand", err)) ||
      (st = check_unit(m->g12, "g12", err)) || (st = check_unit(m->f22, "f22", err)) ||
      (st = check_unit(m->g23, "g23", err)) || (st = check_unit(m->h23, "h23", err)) ||
      (st = check_unit(m->h33, "h33", err)))
    return st;
  if (fabs(ad_v3_dot(m->g23, m->h23)) > 1e-9)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: wrist axes g23 and h23 are not perpendicular");
  if (!(isfinite(m->alpha) && m->alpha > 0.0 && m->alpha < AD_PI))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: valgus angle %g rad must be in (0, pi)", m->alpha);
  if (fabs(m->cos_alpha - cos(m->alpha)) > 1e-12)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: cos_alpha does not match alpha");
  if (!finite3(m->gravity) || !finite3(m->shoulder_centre))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "model: gravity or shoulder centre is not finite");
  return AD_OK;
}

AdStatus ad_model_init(AdModel *m, const AdBodyParams bodies[AD_N_BODIES], double alpha,
                       AdVec3 gravity, AdVec3 shoulder_centre, AdError *err)
{
  AD_ASSERT(m && bodies);
  for (int i = 0; i < AD_N_BODIES; i++)
    m->body[i] = bodies[i];
  m->shoulder_arm = ad_v3(bodies[0].a, 0.0, 0.0);
  m->elbow_arm = ad_v3(-bodies[0].b, 0.0, 0.0);
  m->elbow_forearm = ad_v3(bodies[1].a, 0.0, 0.0);
  m->wrist_forearm = ad_v3(-bodies[1].b, 0.0, 0.0);
  m->wrist_hand = ad_v3(bodies[2].a, 0.0, 0.0);
  m->g12 = ad_v3(0.0, 1.0, 0.0);
  m->f22 = ad_v3(1.0, 0.0, 0.0);
  m->g23 = ad_v3(0.0, 1.0, 0.0);
  m->h23 = ad_v3(0.0, 0.0, 1.0);
  m->h33 = ad_v3(0.0, 0.0, 1.0);
  m->alpha = alpha;
  m->cos_alpha = cos(alpha);
  m->gravity = gravity;
  m->shoulder_centre = shoulder_centre;
  return ad_model_validate(m, err);
}

void ad_model_paper(AdModel *m)
{
  AdBodyParams b[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++)
    b[i] = ad_model_paper_body(i);
  AdStatus st = ad_model_init(m, b, 95.0 * AD_PI / 180.0, ad_v3(0.0, 0.0, -9.81),
                              ad_v3(0.0, 0.0, 0.0), NULL);
  AD_ASSERT(st == AD_OK);
  (void)st;
}

double ad_model_total_mass(const AdModel *m)
{
  return m->body[0].mass + m->body[1].mass + m->body[2].mass;
}
