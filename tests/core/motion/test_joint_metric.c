/* test_joint_metric.c — the accuracy matrix's per-joint torque error
 * (tests/joint_metric.h, issue 9): hand-calculated cases, and the virtual
 * lab's net joint moments by the Newton–Euler oracle against its eq. 30
 * torques.
 *  1. A shoulder flexion component of 0.01 N·m range beside a joint moment
 *     whose vector range (diameter) is 13 N·m (the 5-12-13 triangle): an
 *     error of 0.026 N·m is 260 % of the component's own range and exactly
 *     0.2 % of the joint's — the case of the sideways reach.
 *  2. A joint whose moment keeps one direction: the diameter is the
 *     component's range, and the two measures agree (1 %).
 *  3. Frames outside the window do not count; an invalid one inside does
 *     (infinite error).
 *  4. The virtual lab's lift: oracle torques equal the trial's to 1e-9 N·m;
 *     the shoulder's net moment in arm coordinates equals T10; its
 *     diameter is at least its largest component range and at most √3
 *     times it. */
#include "joint_metric.h"

#include "armdyn/motions.h"

#include <stdio.h>

static int failures;

static void check(int ok, const char *what, double got, double want)
{
  if (!ok) {
    fprintf(stderr, "FAIL %s: got %.15g, want %.15g\n", what, got, want);
    failures++;
  }
}

static void hand_cases(void)
{
  enum { N = 4 };
  static const AdVec3 shoulder[N] = {{0, 0, 0}, {3, 4, 0}, {0, 0, 12}, {0, 0, 6}};
  static const double s[N] = {-1.0, 2.0, 0.5, 1.0};
  AdVec3 net[N * 3];
  double truth[N * 7], est[N * 7], pct[7];
  unsigned char use[N] = {1, 1, 1, 1};
  AdVec3 u = ad_v3_unit(ad_v3(1, -2, 2));
  for (int f = 0; f < N; f++) {
    net[3 * f] = shoulder[f];
    net[3 * f + 1] = ad_v3_scale(u, s[f]); /* elbow: along u only */
    net[3 * f + 2] = ad_v3(0, 0, 0.1 * f);  /* wrist: diameter 0.3 */
    for (int j = 0; j < 7; j++)
      truth[7 * f + j] = 0.0;
    truth[7 * f + 1] = f % 2 ? 0.01 : 0.0; /* T10y1: range 0.01 N·m */
    truth[7 * f + 3] = s[f];               /* T12y1: range 3 N·m */
    for (int j = 0; j < 7; j++)
      est[7 * f + j] = truth[7 * f + j];
    est[7 * f + 1] += 0.026;
    est[7 * f + 3] += f % 2 ? 0.03 : -0.03;
  }
  check(fabs(jm_diameter(shoulder, N) - 13.0) < 1e-12, "diameter of the 5-12-13 points",
        jm_diameter(shoulder, N), 13.0);
  jm_error(pct, est, truth, net, use, N);
  /* the own-range measure of T10y1: 0.026 / 0.01 = 260 %; per joint 0.2 % */
  check(fabs(pct[1] - 0.2) < 1e-12, "T10y1 per joint", pct[1], 0.2);
  check(fabs(pct[3] - 1.0) < 1e-12, "T12y1 per joint (= own range, 0.03 / 3)", pct[3], 1.0);
  check(pct[0] == 0.0 && pct[5] == 0.0, "exact components", pct[0], 0.0);
  /* 3: a wild frame outside the window, then an invalid one inside */
  est[7 * 2 + 1] = 1e6;
  use[2] = 0;
  jm_error(pct, est, truth, net, use, N);
  check(fabs(pct[1] - 0.2) < 1e-12, "frame outside the window ignored", pct[1], 0.2);
  est[7 * 1 + 6] = NAN;
  jm_error(pct, est, truth, net, use, N);
  check(isinf(pct[6]), "invalid frame inside the window", pct[6], HUGE_VAL);
}

static void vlab_case(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdVlabTrial *t = NULL;
  if (ad_motion_lift(&mo, s.model.alpha, 2.0, NULL) != AD_OK ||
      ad_vlab_trial_new(&t, &s, &mo, 60.0, 120, 5, NULL) != AD_OK) {
    fprintf(stderr, "FAIL: no virtual-lab trial\n");
    failures++;
    return;
  }
  double dt;
  AdVec3 *net = jm_truth_moments(t, &dt);
  check(net && dt < 1e-9, "Newton-Euler torques against the trial's eq. 30 (N m)", dt, 1e-9);
  /* the shoulder's net moment in arm coordinates is T10 itself */
  double dm = 0.0;
  for (size_t f = 0; net && f < t->n_frames; f++) {
    const double *T = t->torque + f * 7;
    dm = fmax(dm, ad_v3_norm(ad_v3_sub(net[3 * f], ad_v3(T[0], T[1], T[2]))));
  }
  check(net && dm < 1e-9, "shoulder net moment in arm coordinates = T10 (N m)", dm, 1e-9);
  if (net) {
    AdVec3 *sh = malloc(sizeof(AdVec3) * t->n_frames);
    double big = 0.0;
    for (int j = 0; j < 3; j++) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (size_t f = 0; f < t->n_frames; f++) {
        lo = fmin(lo, t->torque[f * 7 + (size_t)j]);
        hi = fmax(hi, t->torque[f * 7 + (size_t)j]);
      }
      big = fmax(big, hi - lo);
    }
    for (size_t f = 0; sh && f < t->n_frames; f++)
      sh[f] = net[3 * f];
    double d = sh ? jm_diameter(sh, t->n_frames) : 0.0;
    check(d >= big * (1 - 1e-12) && d <= sqrt(3.0) * big, "shoulder diameter vs ranges", d, big);
    free(sh);
  }
  free(net);
  ad_vlab_trial_free(t);
}

int main(void)
{
  hand_cases();
  vlab_case();
  if (failures)
    return 1;
  printf("joint metric: ok\n");
  return 0;
}
