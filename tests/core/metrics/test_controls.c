/* test_controls.c — the car-control check:
 *  - the shipped library reads, every row with a source;
 *  - posture: targets made by forward kinematics of known angles are
 *    reached to < 0.1 mm within the joint ranges; a target beyond the arm
 *    is not (the error is at least its excess over the arm's length);
 *  - demand: the change of the elbow and wrist moments caused by the
 *    control's force is −(∂p/∂θ_j) · f_hand, with ∂p/∂θ by finite
 *    differences of forward kinematics (virtual work, independent of the
 *    code's Jacobian and of eq. 30);
 *  - reachability against a cube workspace (margins by hand);
 *    demand / capacity and the limiting joint by hand;
 *  - a left arm at the mirrored control has the right arm's demands;
 *  - bad files are named with line and column.
 */
#include "ad_test.h"

#include "armdyn/controls.h"

#include <stdio.h>
#include <unistd.h>

#define DEG (AD_PI / 180.0)

static AdVec3 hand_at(const AdModel *m, const double ang[7])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, ang, sizeof js.angle);
  AdFkResult fk;
  AD_CHECK(ad_fk_solve(m, &js, &fk, NULL) == AD_OK);
  return fk.point[AD_FK_HAND_END];
}

static void test_library(void)
{
  AdControlTable *t = NULL;
  AdError err;
  AD_CHECK_MSG(ad_controls_read(&t, AD_SOURCE_DATADIR "/controls/compact-car.csv", &err) == AD_OK,
               "%s", err.message);
  if (!t)
    return;
  AD_CHECK(t->n >= 10);
  int found = 0;
  for (size_t i = 0; i < t->n; i++) {
    const AdControl *c = &t->control[i];
    AD_CHECK(strlen(c->source) > 10);
    /* The hand a control is for: as its label names it (the steering
     * grips), else either hand. */
    int arm = strstr(c->label, "left hand") ? AD_SIDE_LEFT
              : strstr(c->label, "right hand") ? AD_SIDE_RIGHT
                                                : -1;
    AD_CHECK_MSG(c->arm == arm, "%s: arm %d, label says %d", c->name, c->arm, arm);
    AD_CHECK(ad_control_for_side(c, AD_SIDE_RIGHT) == (arm != AD_SIDE_LEFT));
    AD_CHECK(ad_control_for_side(c, AD_SIDE_LEFT) == (arm != AD_SIDE_RIGHT));
    if (strcmp(c->name, "steering_power_right_grip_turn_right") == 0) {
      found = 1;
      AD_CHECK_ABS(ad_v3_norm(c->force_N), 15.3, 1e-12);
      AD_CHECK_ABS(c->pos_m.x, 0.440, 1e-12);
      AD_CHECK_ABS(c->pos_m.y, -0.165, 1e-12);
      AD_CHECK(c->estimate == 1);
    }
    if (strcmp(c->name, "ignition_key") == 0)
      AD_CHECK_ABS(c->moment_Nm.x, 0.5, 1e-12);
  }
  AD_CHECK(found);
  ad_controls_free(t);
}

static void test_posture(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdControlOptions o = ad_control_default_options();
  static const double cases[][7] = {{40, 20, 0, 60, 80, 0, 0},   {90, 10, -20, 30, 60, 10, 5},
                                    {10, 0, 30, 120, 20, -20, -10}, {60, 45, 10, 90, 100, 30, 10},
                                    {-20, 5, 0, 10, 90, 0, 0},   {120, 30, 40, 70, 40, -30, -20}};
  for (int k = 0; k < 6; k++) {
    double truth[7], ang[7];
    for (int j = 0; j < 7; j++)
      truth[j] = cases[k][j] * DEG;
    AdVec3 target = hand_at(&m, truth);
    memcpy(ang, o.comfort_rad, sizeof ang);
    double e;
    AD_CHECK(ad_control_posture(ang, &e, &m, target, &o) == AD_OK);
    AD_CHECK_MSG(e < 1e-4, "case %d: error %g m", k, e);
    AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(hand_at(&m, ang), target)), e, 1e-12);
    for (int j = 0; j < 7; j++)
      AD_CHECK(ang[j] >= o.lower_rad[j] - 1e-12 && ang[j] <= o.upper_rad[j] + 1e-12);
  }
  /* Out of reach: 1.5 m in front of the shoulder. */
  double L = 0;
  for (int i = 0; i < 3; i++)
    L += m.body[i].a + m.body[i].b;
  double ang[7], e;
  memcpy(ang, o.comfort_rad, sizeof ang);
  AD_CHECK(ad_control_posture(ang, &e, &m, ad_v3(1.5, 0, 0), &o) == AD_OK);
  AD_CHECK_MSG(e >= 1.5 - L - 1e-9, "error %g, excess %g", e, 1.5 - L);
  /* Every control of the library, with either arm: the posture settles
   * (out of reach too: then the arm stretches towards it). */
  AdControlTable *t = NULL;
  AD_CHECK(ad_controls_read(&t, AD_SOURCE_DATADIR "/controls/compact-car.csv", NULL) == AD_OK);
  for (int side = 0; t && side < 2; side++) {
    AdControlOptions os = o;
    os.side = side ? AD_SIDE_LEFT : AD_SIDE_RIGHT;
    for (size_t i = 0; i < t->n; i++) {
      AdControlDemand d;
      AdError err;
      AD_CHECK_MSG(ad_control_evaluate(&d, &m, &t->control[i], &os, NULL, NULL, NULL,
                                       AD_SEX_MALE, 40, &err) == AD_OK,
                   "%s, side %d: %s", t->control[i].name, side, err.message);
      AD_CHECK(d.posture_error_m < 1e-4 || d.distance_m > 0.6);
    }
  }
  ad_controls_free(t);
}

static void test_demand_virtual_work(void)
{
  AdModel m;
  ad_model_paper(&m);
  double ang[7] = {50 * DEG, 15 * DEG, -10 * DEG, 70 * DEG, 60 * DEG, 15 * DEG, -5 * DEG};
  static const AdVec3 forces[] = {{0, 0, -20}, {15, -5, 3}, {-4, 12, 8}};
  double t0[7], d0[7];
  AD_CHECK(ad_control_static_demand(t0, d0, &m, ang, ad_v3(0, 0, 0), ad_v3(0, 0, 0), NULL) ==
           AD_OK);
  for (int k = 0; k < 3; k++) {
    AdVec3 f = forces[k];
    double t[7], d[7];
    AD_CHECK(ad_control_static_demand(t, d, &m, ang, f, ad_v3(0, 0, 0), NULL) == AD_OK);
    static const int joint[4] = {AD_JA_ELBOW_FLEXION, AD_JA_PRONATION, AD_JA_WRIST_FLEXION,
                                 AD_JA_WRIST_DEVIATION};
    static const int mom[4] = {AD_MOM_ELBOW_FLEXION, AD_MOM_ELBOW_PRONATION, AD_MOM_WRIST_FLEXION,
                               AD_MOM_WRIST_RADIAL_DEV};
    for (int j = 0; j < 4; j++) {
      double h = 1e-6, ap[7], am[7];
      memcpy(ap, ang, sizeof ap);
      memcpy(am, ang, sizeof am);
      ap[joint[j]] += h;
      am[joint[j]] -= h;
      AdVec3 dp = ad_v3_scale(ad_v3_sub(hand_at(&m, ap), hand_at(&m, am)), 0.5 / h);
      AD_CHECK_ABS(d[mom[j]] - d0[mom[j]], -ad_v3_dot(dp, f), 1e-7);
    }
  }
}

static void test_evaluate(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdControlOptions o = ad_control_default_options();
  /* A cube workspace of half side 0.8 m around the shoulder. */
  AdVec3 pts[8];
  for (int i = 0; i < 8; i++)
    pts[i] = ad_v3(i & 1 ? 0.8 : -0.8, i & 2 ? 0.8 : -0.8, i & 4 ? 0.8 : -0.8);
  AdHull *hull = NULL;
  AD_CHECK(ad_hull_build(&hull, pts, NULL, 8, NULL) == AD_OK);
  AdControl c;
  memset(&c, 0, sizeof c);
  snprintf(c.name, sizeof c.name, "test");
  c.pos_m = ad_v3(0.35, -0.05, -0.25); /* driver frame */
  c.force_N = ad_v3(20, 0, 0);         /* the hand pushes forward */
  AdCapacity cap;
  ad_capacity_clear(&cap);
  double series[2 * 7] = {10, 12, 3, 8, 1.5, 2, 2, -15, -6, -4, -9, -2, -1.5, -3};
  ad_capacity_add(&cap, series, NULL, 2);
  AdControlDemand d;
  AdError err;
  AD_CHECK_MSG(ad_control_evaluate(&d, &m, &c, &o, hull, &cap, NULL, AD_SEX_MALE, 40, &err) ==
                   AD_OK,
               "%s", err.message);
  /* Right shoulder at y = −0.18: the target is (0.35, 0.13, −0.25). */
  AD_CHECK_ABS(d.target_m.y, 0.13, 1e-12);
  AD_CHECK_ABS(d.margin_mm, 1e3 * (0.8 - 0.35), 1e-9);
  AD_CHECK(d.reachable);
  AD_CHECK(d.posture_error_m < 1e-4);
  AD_CHECK(d.in_arm_range);
  double worst = -1;
  int lim = -1;
  for (int k = 0; k < 7; k++) {
    double dem = d.demand_Nm[k];
    double capk = dem >= 0 ? series[k] : -series[7 + k];
    AD_CHECK_ABS(d.capacity_Nm[k], capk, 1e-12);
    if (fabs(dem) < o.min_demand_Nm) {
      AD_CHECK(isnan(d.capacity_ratio[k]));
      continue;
    }
    AD_CHECK_REL(d.capacity_ratio[k], fabs(dem) / capk, 1e-12, 0);
    if (fabs(dem) / capk > worst) {
      worst = fabs(dem) / capk;
      lim = k;
    }
    AD_CHECK(isnan(d.percent_of_norm[k])); /* no norm table given */
  }
  AD_CHECK(d.limiting == lim);
  AD_CHECK_ABS(d.limiting_ratio, worst, 1e-12);
  /* Outside: 1.2 m ahead → margin −(1.2 − 0.8) m; never produced → ∞. */
  c.pos_m = ad_v3(1.2, -0.18, 0.0);
  ad_capacity_clear(&cap);
  ad_control_evaluate(&d, &m, &c, &o, hull, &cap, NULL, AD_SEX_MALE, 40, NULL);
  AD_CHECK_ABS(d.margin_mm, -400.0, 1e-9);
  AD_CHECK(!d.reachable);
  /* 1.2 m from the shoulder is beyond the paper arm's length (Table II:
   * Σ a + b of the three segments), whatever the posture. */
  double arm = 0;
  for (int b = 0; b < 3; b++)
    arm += m.body[b].a + m.body[b].b;
  AD_CHECK_MSG(arm < 1.0 && !d.in_arm_range, "arm %.3f m, in range %d", arm, d.in_arm_range);
  AD_CHECK(d.limiting >= 0 && isinf(d.limiting_ratio));
  int big = 0; /* all never produced: the largest demand limits */
  for (int k = 1; k < 7; k++)
    if (fabs(d.demand_Nm[k]) > fabs(d.demand_Nm[big]))
      big = k;
  AD_CHECK(d.limiting == big);
  /* Outside a small workspace (half side 0.2 m) but 0.45 m from the
   * shoulder: not shown reached, yet in the arm's range. */
  {
    AdVec3 small[8];
    for (int i = 0; i < 8; i++)
      small[i] = ad_v3(i & 1 ? 0.2 : -0.2, i & 2 ? 0.2 : -0.2, i & 4 ? 0.2 : -0.2);
    AdHull *h2 = NULL;
    AD_CHECK(ad_hull_build(&h2, small, NULL, 8, NULL) == AD_OK);
    c.pos_m = ad_v3(0.35, -0.05, -0.25);
    ad_control_evaluate(&d, &m, &c, &o, h2, NULL, NULL, AD_SEX_MALE, 40, NULL);
    AD_CHECK(!d.reachable && d.margin_mm < 0 && d.in_arm_range);
    ad_hull_free(h2);
    c.pos_m = ad_v3(1.2, -0.18, 0.0);
  }
  /* No hull: margin unknown, not reachable. */
  ad_control_evaluate(&d, &m, &c, &o, NULL, NULL, NULL, AD_SEX_MALE, 40, NULL);
  AD_CHECK(isnan(d.margin_mm) && !d.reachable && d.limiting == -1);
  ad_hull_free(hull);
}

static void test_left_mirror(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdControlOptions right = ad_control_default_options(), left = right;
  left.side = AD_SIDE_LEFT;
  AdControl c;
  memset(&c, 0, sizeof c);
  c.pos_m = ad_v3(0.40, -0.10, -0.20);
  c.force_N = ad_v3(5, -8, 12);
  c.moment_Nm = ad_v3(0.4, 0.3, -0.2);
  AdControl cm = c;
  cm.pos_m.y = -cm.pos_m.y;
  cm.force_N.y = -cm.force_N.y;
  cm.moment_Nm = ad_v3(-c.moment_Nm.x, c.moment_Nm.y, -c.moment_Nm.z);
  AdControlDemand a, b;
  AD_CHECK(ad_control_evaluate(&a, &m, &c, &right, NULL, NULL, NULL, AD_SEX_MALE, 40, NULL) ==
           AD_OK);
  AD_CHECK(ad_control_evaluate(&b, &m, &cm, &left, NULL, NULL, NULL, AD_SEX_MALE, 40, NULL) ==
           AD_OK);
  for (int k = 0; k < 7; k++) {
    AD_CHECK_ABS(a.demand_Nm[k], b.demand_Nm[k], 1e-9);
    AD_CHECK_ABS(a.angle_rad[k], b.angle_rad[k], 1e-9);
  }
  AD_CHECK_ABS(a.target_m.y, -b.target_m.y, 1e-12);
}

static void test_bad_files(void)
{
  static const char *const head =
      "name,label,x_mm,y_mm,z_mm,force_N,dir_x,dir_y,dir_z,moment_Nm,axis_x,axis_y,axis_z,"
      "estimate,source\n";
  static const char *const rows[] = {
      "ok,a,1,2,3,10,0,0,0,0,0,0,0,1,src\n",
      "Bad Name,a,1,2,3,10,1,0,0,0,0,0,0,1,src\n",
      "ok,a,1,2,3,10,1,0,0,0,0,0,0,2,src\n",
      "ok,a,1,2,x,10,1,0,0,0,0,0,0,1,src\n",
      "ok,a,1,2,3,10,1,0,0,0,0,0,0,1,src\nok,b,1,2,3,1,1,0,0,0,0,0,0,1,src\n",
      "ok,a,1,2,3,10,1,0,0,0,0,0,0,1,\n"};
  static const char *const why[] = {"zero direction", "lower-case", "0 or 1", "number",
                                    "duplicate", "source"};
  static const char *const where[] = {":2:", ":2:", ":2:", ":2:", ":3:", ":2:"};
  char path[] = "/tmp/armdyn-controls-XXXXXX";
  int fd = mkstemp(path);
  AD_CHECK(fd >= 0);
  close(fd);
  for (int i = 0; i < 6; i++) {
    FILE *f = fopen(path, "w");
    fputs(head, f);
    fputs(rows[i], f);
    fclose(f);
    AdControlTable *t = NULL;
    AdError err;
    ad_error_clear(&err);
    AD_CHECK(ad_controls_read(&t, path, &err) != AD_OK && t == NULL);
    AD_CHECK_MSG(strstr(err.message, why[i]) && strstr(err.message, where[i]), "%s",
                 err.message);
  }
  /* The optional "arm" column: right, left or empty, nothing else. */
  FILE *f = fopen(path, "w");
  fprintf(f, "%.*s,arm\nok,a,1,2,3,10,1,0,0,0,0,0,0,1,src,both\n", (int)strlen(head) - 1, head);
  fclose(f);
  AdControlTable *t = NULL;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK(ad_controls_read(&t, path, &err) != AD_OK && t == NULL);
  AD_CHECK_MSG(strstr(err.message, "right, left or empty") && strstr(err.message, ":2:"), "%s",
               err.message);
  remove(path);
}

int main(void)
{
  AD_TEST_RUN(test_library);
  AD_TEST_RUN(test_posture);
  AD_TEST_RUN(test_demand_virtual_work);
  AD_TEST_RUN(test_evaluate);
  AD_TEST_RUN(test_left_mirror);
  AD_TEST_RUN(test_bad_files);
  return ad_test_finish();
}
