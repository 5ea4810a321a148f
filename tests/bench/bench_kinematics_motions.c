/* bench_kinematics_motions.c — the accuracy matrix's motions as
 * virtual-lab trials (the random motions on the Cardan angles and on the
 * arm's rotation vector, the paper's lift, a forward reach, a sideways
 * reach to 90° of abduction), their static trial's length, the torque
 * components' names, a trial's measurement and a table's head, shared by
 * bench-kinematics-matrix and bench-kinematics-matrix-cells (declared in
 * bench_kinematics_matrix_cells.h). Benchmark support, not part of the
 * product. */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/motions.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const mc_tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                  "T21x2", "T32y2", "T32z2"};

void mc_table_head(const char *lead, int n_lead)
{
  printf("%s", lead);
  for (int j = 0; j < 7; j++)
    printf(" %s |", mc_tnames[j]);
  printf("\n|");
  for (int j = 0; j < n_lead + 7; j++)
    printf("---|");
  printf("\n");
}

size_t mc_static_frames = 120;

void mc_measure(AdTrc **st, AdTrc **dy, const AdVlabTrial *t, double noise, int pixels,
                AdRng *rng)
{
  if (pixels) {
    AdVlabCamera cams[2];
    AdDltCamera dlt[2];
    ml_cameras(cams);
    ml_calibrate(dlt, cams, noise, rng);
    *st = ml_reconstruct(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, dlt, cams, noise, rng,
                         60.0, NULL);
    *dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, noise, rng, 60.0,
                         NULL);
  } else {
    *st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, rng, 60.0);
    *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, noise * 1e-3, rng, 60.0);
  }
}

int mc_set_static(AdVlabTrial *t, size_t n)
{
  if (!t || n == 0)
    return 0;
  AdVec3 *sm = malloc(sizeof(AdVec3) * n * AD_MK_N_ROLES);
  if (!sm)
    return 0;
  /* the static pose is the same in every frame (ad_vlab_trial_new) */
  for (size_t i = 0; i < n; i++)
    memcpy(sm + i * AD_MK_N_ROLES, t->static_markers, sizeof(AdVec3) * AD_MK_N_ROLES);
  free(t->static_markers);
  t->static_markers = sm;
  t->n_static = n;
  return 1;
}

/* Motion k of the matrix for a trial of dur seconds, with pad seconds of
 * rest added before and after it (point-to-point motions only). */
AdVlabTrial *mc_trial(const AdVlabSubject *s, int k, double dur, double pad)
{
  size_t n = (size_t)((dur + 2.0 * pad) * 60.0 + 0.5);
  AdMotion mo;
  AdVlabTrial *t = NULL;
  if (k == 20)
    ad_motion_lift(&mo, s->model.alpha, dur, NULL);
  else if (k == 21) {
    if (ad_motion_reach(&mo, &s->model,
                        ad_v3_add(s->model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)), dur,
                        NULL) != AD_OK)
      return NULL;
  } else {
    memset(&mo, 0, sizeof mo);
    mo.kind = AD_MOTION_REACH;
    mo.duration = dur;
    mo.t_start = 0.1 * dur;
    mo.t_move = 0.35 * dur;
    mo.t_hold = 0.1 * dur;
    mo.target[AD_JA_SHOULDER_ABDUCTION] = AD_PI / 2;
    mo.target[AD_JA_ELBOW_FLEXION] = 30.0 * AD_PI / 180.0;
    mo.target[AD_JA_PRONATION] = 30.0 * AD_PI / 180.0;
  }
  mo.duration += 2.0 * pad;
  mo.t_start += pad;
  if (ad_vlab_trial_new(&t, s, &mo, 60.0, n, mc_static_frames, NULL) != AD_OK)
    return NULL;
  return t;
}

AdVlabTrial *mc_matrix_trial(const AdVlabSubject *s, int k, double dur, const char **name)
{
  static const char *const ptp[3] = {"lift", "reach", "sideways reach to 90 deg"};
  size_t n = (size_t)(dur * 60.0 + 0.5);
  if (k >= 20) {
    *name = ptp[k - 20];
    return mc_trial(s, k, dur, 0.0);
  }
  AdVlabTrial *t = NULL;
  if (k >= 10) {
    *name = "random (rotation vector)";
    MlForeign g;
    ml_foreign_make(&g, s, (uint64_t)(k + 1), dur);
    t = ml_foreign_trial(s, &g, 60.0, n);
  } else {
    *name = "random (Cardan)";
    AdMotion mo;
    ad_motion_random(&mo, (uint64_t)(k + 1), dur, NULL);
    if (ad_vlab_trial_new(&t, s, &mo, 60.0, n, 30, NULL) != AD_OK)
      return NULL;
  }
  if (t && !mc_set_static(t, mc_static_frames)) {
    ad_vlab_trial_free(t);
    return NULL;
  }
  return t;
}

void mc_subject(AdVlabSubject *s, double radius_m)
{
  ad_vlab_subject_default(s, ad_v3(0.3, 0.5, 0.9));
  double r3[3] = {radius_m, radius_m, radius_m};
  ml_cluster_layout(s, r3);
}
