/* cmd-demo.c — `armdyn-cli demo`: a short worked example of the engine.
 * The paper's lift-and-lower movement (virtual lab, motions.h) goes through
 * the forward kinematics (consistent q, q̇, q̈) and eq. 30 (invdyn.h); the
 * demo prints the model (Table II), the peak torques with their times, and
 * a hand calculation of the static pose at the top that the numbers must
 * match. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "armdyn/forward_kinematics.h"
#include "armdyn/invdyn.h"
#include "armdyn/joint_moments.h"
#include "armdyn/motions.h"

#define DEMO_RATE_HZ 60.0
#define DEMO_DURATION_S 4.0
#define DEMO_FRAMES 241 /* 4 s at 60 Hz, both ends included */

static const char *const torque_names[AD_NTORQUE] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                                     "T21x2", "T32y2", "T32z2"};

typedef struct {
  double value; /* the signed value of largest magnitude */
  double t;     /* s, when it occurs */
} Peak;

static void peak_update(Peak *p, double v, double t)
{
  if (fabs(v) > fabs(p->value)) {
    p->value = v;
    p->t = t;
  }
}

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli demo\n\n"
            "Prints a worked example: the paper's lift-and-lower movement of its\n"
            "reference arm through forward kinematics and inverse dynamics (eq. 30).\n"));
}

static void print_model(const AdModel *m)
{
  static const char *const names[AD_N_BODIES] = {N_("arm"), N_("forearm"), N_("hand")};
  /* TRANSLATORS: α is the elbow valgus angle, g the gravity. */
  printf(_("Model: the paper's Table II (65 kg, 1.74 m male subject), valgus angle "
           "%.1f°, gravity %.2f m/s² downwards.\n"),
         m->alpha * 180.0 / AD_PI, ad_v3_norm(m->gravity));
  printf("%s", _("  body        a (m)   b (m)   m (kg)  Jxx (kg·m²)  Jyy (kg·m²)  Jzz (kg·m²)\n"));
  for (int i = 0; i < AD_N_BODIES; i++) {
    const AdBodyParams *b = &m->body[i];
    printf("  %d %-9s %6.3f  %6.3f  %6.2f   %9.3e    %9.3e    %9.3e\n", i + 1, _(names[i]), b->a,
           b->b, b->mass, b->Jxx, b->Jyy, b->Jzz);
  }
}

int ad_cli_demo(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    }
    ad_cli_error("demo", _("unknown option %s"), argv[i]);
    usage(stderr);
    return 2;
  }

  AdModel m;
  ad_model_paper(&m);
  AdMotion mo;
  AdError err;
  ad_error_clear(&err);
  if (ad_motion_lift(&mo, m.alpha, DEMO_DURATION_S, &err) != AD_OK) {
    ad_cli_error("demo", "%s", err.message);
    return 1;
  }

  Peak torque[AD_NTORQUE] = {{0}};
  Peak sh_flex = {0}, el_flex = {0}, hand_speed = {0};
  double rcond_min = INFINITY;
  int flagged = 0;
  const double t_top = mo.t_start + mo.t_move + 0.5 * mo.t_hold;
  AdJointMoments top;
  memset(&top, 0, sizeof top);
  for (int k = 0; k < DEMO_FRAMES; k++) {
    double t = k / DEMO_RATE_HZ;
    AdJointState js;
    AdFkResult fk;
    AdInvdynResult id;
    AdStatus st = ad_motion_eval(&mo, t, &js, &err);
    if (st == AD_OK)
      st = ad_fk_solve(&m, &js, &fk, &err);
    if (st == AD_OK)
      st = ad_invdyn_frame(&id, &m, NULL, AD_SOLVER_FAST, fk.q, fk.qd, fk.qdd, &err);
    if (st != AD_OK) {
      ad_cli_error("demo", _("frame %d: %s"), k, err.message);
      return 1;
    }
    AdJointMoments jm;
    ad_joint_moments(&jm, &m, fk.q, &id);
    for (int c = 0; c < AD_NTORQUE; c++)
      peak_update(&torque[c], id.torque[c], t);
    peak_update(&sh_flex, jm.shoulder_flexion, t);
    peak_update(&el_flex, jm.elbow_flexion, t);
    peak_update(&hand_speed, ad_v3_norm(fk.point_vel[AD_FK_HAND_END]), t);
    rcond_min = fmin(rcond_min, id.rcond);
    flagged += id.near_singular;
    if (fabs(t - t_top) < 0.5 / DEMO_RATE_HZ)
      top = jm;
  }

  printf("%s", _("ArmDyn demo: inverse dynamics of the paper's lift-and-lower movement\n\n"));
  print_model(&m);
  printf(_("\nMotion: %.1f s at %.0f Hz (%d frames). From rest (arm hanging, elbow extended) the arm\n"
           "is raised forward to horizontal while the elbow flexes to 90° (forearm and hand vertical),\n"
           "held for %.1f s, and lowered back to rest. The joint angles are minimum-jerk curves; the\n"
           "forward kinematics turns them into q, q̇, q̈ that satisfy the 14 constraints exactly, and\n"
           "eq. 30 gives the 7 torque components of every frame.\n"),
         DEMO_DURATION_S, DEMO_RATE_HZ, DEMO_FRAMES, mo.t_hold);

  printf("%s", _("\nPeak torque components (eq. 27; moments on the arm from the trunk, and between\n"
                 "the segments, in the proximal body's axes):\n"));
  for (int c = 0; c < AD_NTORQUE; c++)
    /* TRANSLATORS: a torque component name, its peak in N·m and the time in s. */
    printf(_("  %-6s %+8.3f N·m at t = %.2f s\n"), torque_names[c], torque[c].value, torque[c].t);
  printf("%s", _("\nClinical net moments (on the distal segment, flexion positive):\n"));
  printf(_("  peak shoulder flexion moment: %.3f N·m at t = %.2f s\n"), sh_flex.value, sh_flex.t);
  printf(_("  peak elbow flexion moment: %.3f N·m at t = %.2f s\n"), el_flex.value, el_flex.t);
  printf(_("  peak hand speed: %.2f m/s at t = %.2f s\n"), hand_speed.value, hand_speed.t);
  printf(_("  smallest reciprocal condition number of eq. 30: %.3f (%d frames flagged)\n"), rcond_min,
         flagged);

  const AdBodyParams *b = m.body;
  double L1 = b[0].a + b[0].b;
  double gz = ad_v3_norm(m.gravity);
  double hand_calc = gz * (b[0].mass * b[0].a + (b[1].mass + b[2].mass) * L1);
  printf(_("\nCheck by hand, at the top (t = %.2f s, at rest): the forearm and hand stand vertically\n"
           "above the elbow, so the shoulder carries the arm's weight at its CoM (a1 = %.3f m) and the\n"
           "forearm's and hand's at the elbow (L1 = %.3f m):\n"),
         t_top, b[0].a, L1);
  printf(_("  g (m1 a1 + (m2 + m3) L1) = %.2f × (%.2f × %.3f + %.2f × %.3f) = %.3f N·m\n"), gz,
         b[0].mass, b[0].a, b[1].mass + b[2].mass, L1, hand_calc);
  /* Moment on the arm about the ground's lateral axis −Y (flexion sense). */
  double about_lateral = -top.net[0].y;
  printf(_("  eq. 30 gives a shoulder moment of %.3f N·m about the lateral axis there, and %.3f N·m\n"
           "  at the elbow (zero: the weights above it act through the joint centre). The clinical\n"
           "  flexion component, %.3f N·m, is about the arm's own flexion axis, which the humerus\n"
           "  has rolled by %.1f° (the rotation that brings the forearm to the vertical despite the\n"
           "  valgus angle): %.3f × cos %.1f° = %.3f N·m.\n"),
         about_lateral, top.elbow_flexion, top.shoulder_flexion,
         fabs(mo.target[AD_JA_SHOULDER_ROTATION]) * 180.0 / AD_PI, hand_calc,
         fabs(mo.target[AD_JA_SHOULDER_ROTATION]) * 180.0 / AD_PI,
         hand_calc * cos(mo.target[AD_JA_SHOULDER_ROTATION]));
  printf("%s",
         _("The peak shoulder moment is this static one: the movement is slow, and when the arm\n"
           "accelerates upwards it is still low, where gravity's lever arm is short. The elbow\n"
           "works hardest half-way, when the forearm is near horizontal. T12y1 and T21x2 are\n"
           "oblique components along axes 95° apart, not projections; the clinical moments\n"
           "project them on the anatomical axes.\n"));
  return 0;
}
