/* scene_subject.c — the seated subject of a virtual-lab trial: the right
 * arm of vlab_trial.h posed by forward kinematics (skin-coloured tubes for
 * the upper arm and forearm under a short shirt sleeve, ellipsoids for the
 * palm and the fingers, a tube for the thumb), and around it the trunk,
 * neck, head and legs on a stool. The segments' radii leave every protocol
 * marker's ball (ad_vlab_marker_radius) outside the skin, so the balls sit
 * on the surface and are hidden only by depth order. */
#include "scene_private.h"

#include <math.h>

#include "armdyn/forward_kinematics.h"

static const AdRgb skin = {0.76, 0.57, 0.46};

/* n points along body b's x axis from its proximal joint (s = 0) towards
 * the distal one, at distances s[k] (m) and radii r[k]. */
static void limb(AdVlabScene *sc, AdImageRGB *img, const AdFkResult *fk, int b, AdVec3 prox,
                 const double *s, const double *r, int n, AdRgb col)
{
  AdVec3 axis = ad_m3_col(fk->R[b], 0); /* towards the proximal joint */
  AdVec3 p[8];
  for (int k = 0; k < n && k < 8; k++)
    p[k] = ad_v3_sub(prox, ad_v3_scale(axis, s[k]));
  ad_scene_draw_tube(sc, img, p, r, n, col, 0.10);
}

static AdVec3 body_point(const AdFkResult *fk, int b, AdVec3 local)
{
  return ad_v3_add(ad_q_pos(fk->q, b), ad_m3_mul_v(fk->R[b], local));
}

static void draw_hand(AdVlabScene *sc, AdImageRGB *img, const AdFkResult *fk)
{
  AdMat3 R = fk->R[AD_BODY_HAND];
  /* Palm from the wrist (x = +a3) to the knuckles (x = −b3); fingers beyond. */
  ad_scene_draw_ellipsoid(sc, img, body_point(fk, AD_BODY_HAND, ad_v3(-0.006, 0, 0)), R,
                          ad_v3(0.050, 0.036, 0.012), skin, 2.0, skin);
  ad_scene_draw_ellipsoid(sc, img, body_point(fk, AD_BODY_HAND, ad_v3(-0.080, 0.002, 0.003)), R,
                          ad_v3(0.048, 0.034, 0.010), ad_rgb_scale(skin, 0.97), 2.0, skin);
  /* The thumb along the palm's front, clear of MC2, HA1 and HA2. */
  AdVec3 thumb[3] = {body_point(fk, AD_BODY_HAND, ad_v3(0.000, -0.024, -0.014)),
                     body_point(fk, AD_BODY_HAND, ad_v3(-0.025, -0.028, -0.026)),
                     body_point(fk, AD_BODY_HAND, ad_v3(-0.047, -0.020, -0.032))};
  const double tr[3] = {0.011, 0.010, 0.008};
  ad_scene_draw_tube(sc, img, thumb, tr, 3, skin, 0.1);
}

/* The body that does not move: trunk, neck, head, legs, around the
 * shoulder centre S (the subject faces +X, the right arm at −Y). */
void ad_scene_draw_body(AdVlabScene *sc, AdImageRGB *img)
{
  AdVec3 S = sc->opt.subject.model.shoulder_centre;
  const AdRgb shirt = {0.15, 0.34, 0.40}, jeans = {0.17, 0.21, 0.33}, shoe = {0.11, 0.10, 0.09};
  const AdRgb hair = {0.20, 0.13, 0.09};
  AdVec3 T = ad_v3_add(S, ad_v3(-0.07, 0.20, 0.0)); /* top of the trunk's axis */
  /* Tubes are straight or end in round caps: a bent polyline would show a
   * step at each bend. */
  AdVec3 trunk[4] = {ad_v3_add(T, ad_v3(0, 0, -0.50)), ad_v3_add(T, ad_v3(0, 0, -0.30)),
                     ad_v3_add(T, ad_v3(0, 0, -0.12)), T};
  const double tr[4] = {0.14, 0.125, 0.14, 0.12};
  ad_scene_draw_tube(sc, img, trunk, tr, 4, shirt, 0.05);
  /* From the trunk towards the right shoulder, short of the SHO marker. */
  AdVec3 sh[2] = {ad_v3_add(S, ad_v3(-0.05, 0.13, -0.02)), ad_v3_add(S, ad_v3(-0.02, 0.085, -0.025))};
  const double shr[2] = {0.075, 0.05};
  ad_scene_draw_tube(sc, img, sh, shr, 2, shirt, 0.05);
  AdVec3 neck[2] = {ad_v3_add(T, ad_v3(0, 0, 0.05)), ad_v3_add(T, ad_v3(0.01, 0, 0.14))};
  const double nr[2] = {0.055, 0.05};
  ad_scene_draw_tube(sc, img, neck, nr, 2, skin, 0.05);
  ad_scene_draw_ellipsoid(sc, img, ad_v3_add(T, ad_v3(0.015, 0, 0.25)), ad_m3_identity(),
                          ad_v3(0.10, 0.085, 0.115), skin, 0.35, hair);
  /* The left arm, resting on the left thigh (beyond the trunk from both
   * cameras: it hides none of the right arm's markers). */
  AdVec3 la[3] = {ad_v3_add(T, ad_v3(0.0, 0.17, -0.03)), ad_v3_add(T, ad_v3(0.03, 0.20, -0.29)),
                  ad_v3_add(T, ad_v3(0.30, 0.12, -0.38))};
  const double lar[3] = {0.042, 0.032, 0.024};
  AdVec3 sleeve[2] = {la[0], ad_v3_add(T, ad_v3(0.01, 0.18, -0.12))};
  const double slr[2] = {0.046, 0.043};
  ad_scene_draw_tube(sc, img, la, lar, 2, skin, 0.05);
  ad_scene_draw_tube(sc, img, la + 1, lar + 1, 2, skin, 0.05);
  ad_scene_draw_tube(sc, img, sleeve, slr, 2, shirt, 0.05);
  ad_scene_draw_ellipsoid(sc, img, ad_v3_add(T, ad_v3(0.37, 0.11, -0.385)), ad_m3_identity(),
                          ad_v3(0.07, 0.035, 0.014), skin, 2.0, skin);
  for (int side = 0; side < 2; side++) {
    double y = T.y + (side ? 0.09 : -0.075);
    double zs = T.z - 0.47; /* thigh axis height */
    AdVec3 leg[3] = {ad_v3(T.x + 0.03, y, zs), ad_v3(T.x + 0.46, y, zs + 0.03),
                     ad_v3(T.x + 0.49, y, 0.10)};
    const double lr[3] = {0.072, 0.052, 0.038};
    ad_scene_draw_tube(sc, img, leg, lr, 2, jeans, 0.05);
    ad_scene_draw_tube(sc, img, leg + 1, lr + 1, 2, jeans, 0.05);
    ad_scene_draw_ellipsoid(sc, img, ad_v3(T.x + 0.55, y, 0.045), ad_m3_identity(),
                            ad_v3(0.12, 0.045, 0.045), shoe, 2.0, shoe);
  }
}

AdStatus ad_scene_draw_arm(AdVlabScene *sc, AdImageRGB *img, const double *angle, AdError *err)
{
  const AdVlabSubject *s = &sc->opt.subject;
  AdJointState js = {{0}, {0}, {0}};
  for (int k = 0; k < AD_N_JOINT_ANGLES; k++)
    js.angle[k] = angle[k];
  AdFkResult fk;
  AdStatus st = ad_fk_solve(&s->model, &js, &fk, err);
  if (st != AD_OK)
    return st;
  const double L1 = s->model.body[0].a + s->model.body[0].b;
  const double L2 = s->model.body[1].a + s->model.body[1].b;
  /* Upper arm: a sleeve, then skin; radii at the markers UA1–3 (5.8, 11.8,
   * 18.8 cm) and at the elbow keep their balls outside. */
  const double us[3] = {0.05, 0.085, 0.10}, ur[3] = {0.0375, 0.0375, 0.037};
  const double as[4] = {0.095, 0.125, 0.19, L1}, ar[4] = {0.0355, 0.035, 0.031, 0.023};
  const double fs[5] = {0.0, 0.054, 0.124, 0.194, L2}, fr[5] = {0.022, 0.029, 0.028, 0.024, 0.0175};
  const AdRgb shirt = {0.15, 0.34, 0.40};
  limb(sc, img, &fk, AD_BODY_ARM, fk.point[AD_FK_SHOULDER], us, ur, 3, shirt);
  limb(sc, img, &fk, AD_BODY_ARM, fk.point[AD_FK_SHOULDER], as, ar, 4, skin);
  limb(sc, img, &fk, AD_BODY_FOREARM, fk.point[AD_FK_ELBOW], fs, fr, 5, skin);
  draw_hand(sc, img, &fk);
  return AD_OK;
}
