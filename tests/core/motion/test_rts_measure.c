/* test_rts_measure.c — the rts kinematics' per-frame fits (rts_measure.c,
 * issue 9) against the least-squares optimum found here. rts_measure's
 * Gauss–Newton fit stops early (on the step, on what the last two steps'
 * contraction leaves) and keeps J over some iterations (the chord); with
 * exact markers none of that engages, so the data here are noisy: 1 mm
 * and 3 mm per coordinate on the dynamic markers, clusters of 2 cm radius,
 * one marker missing in some frames (fitted from the previous frame's
 * pose), two of the hand's in others (not fitted: the next fit restarts
 * from the segments' SVD poses), a fast sideways reach to 90° of abduction
 * (0.4 s) and a forward reach, 2 s at 60 Hz each.
 *
 * The truth: for every fitted frame, a Gauss–Newton fit of the same model
 * to the same markers written here — the chain's markers and their
 * Jacobian (kin_pose, kin_markers) evaluated at every iteration, the full
 * step solved by ad_la_spd_solve, from rts_measure's pose until the step
 * is below 1e-12. Then the difference d of rts_measure's pose from the
 * optimum (the arm's turn in ground, the 4 angles) in the fit's own
 * standard deviations, dᵀ JᵀJ d / σ² (σ the markers' noise; the same as Δzᵀ info Δz
 * with info = Tᵀ JᵀJ T / σ² to first order), must be
 * ≤ 0.15² in every frame (review 2, finding 1). Measured: worst 0.052,
 * median 0.0035–0.0061 standard deviations until the eleventh speed round
 * (2026-12-18); since (the start from the last 3 fits, RTS_FIT_LEFT 0.03)
 * worst 0.085 (3 mm), median 0.0031–0.0085; J never
 * evaluated again (RTS_FIT_CHORD, RTS_FIT_CHORD_RAD 1e9) 0.45–1.43 worst;
 * the stop on what is left 1e5 times looser (RTS_FIT_LEFT 1e3) 0.23–0.25
 * at 3 mm (0.04–0.13 at 1 mm). About 0.01 s. */
#include "ad_test.h"
#include "kin_internal.h"
#include "motion_lab.h"
#include "rts_internal.h"

#include "armdyn/linalg.h"
#include "armdyn/motions.h"
#include "armdyn/rng.h"

#include <stdlib.h>
#include <string.h>

/* The full Gauss–Newton fit of the model to the present markers mk from
 * (e1, th) (in place): every iteration the markers and their Jacobian in
 * the chain's velocity coordinates (kin_markers: small rotations of the arm
 * about the ground axes, then the 4 angles; checked against finite
 * differences in test_kinematics_chain), the full step solved by
 * ad_la_spd_solve, until it is below 1e-12 (central differences in z were
 * tried first: their rounding, 1e-16 / 1e-6 on J, leaves steps of 1e-10).
 * info: JᵀJ at the optimum. Returns the iterations, −1 when it does not
 * settle within 60. */
static int reference_fit(AdQuat *e1, double th[4], double info[KIN_NV * KIN_NV], const AdModel *m,
                         const AdStaticTrial *st, const AdVec3 *mk, const unsigned char *pr)
{
  for (int it = 0; it < 60; it++) {
    KinPose p;
    AdVec3 pred[AD_N_DYN_MARKERS];
    double jac[KIN_NS * KIN_NV], res[KIN_NS];
    kin_pose(&p, m, *e1, th);
    kin_markers(pred, jac, &p, m, st);
    for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
      AdVec3 d = ad_v3_sub(mk[i], pred[i]);
      double v[3] = {d.x, d.y, d.z};
      for (int c = 0; c < 3; c++) {
        res[3 * i + c] = pr[i] ? v[c] : 0.0;
        if (!pr[i])
          for (int j = 0; j < KIN_NV; j++)
            jac[(3 * i + c) * KIN_NV + j] = 0.0;
      }
    }
    double a[KIN_NV * KIN_NV], g[KIN_NV];
    for (int j = 0; j < KIN_NV; j++) {
      g[j] = 0.0;
      for (int r = 0; r < KIN_NS; r++)
        g[j] += jac[r * KIN_NV + j] * res[r];
      for (int k = 0; k < KIN_NV; k++) {
        double s = 0.0;
        for (int r = 0; r < KIN_NS; r++)
          s += jac[r * KIN_NV + j] * jac[r * KIN_NV + k];
        a[j * KIN_NV + k] = s;
      }
    }
    memcpy(info, a, sizeof a);
    if (ad_la_spd_solve(a, KIN_NV, g, 1) != AD_OK)
      return -1;
    double norm = 0.0;
    for (int j = 0; j < KIN_NV; j++)
      norm = fmax(norm, fabs(g[j]));
    *e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3(g[0], g[1], g[2])), *e1);
    ad_quat_normalize(e1);
    for (int j = 0; j < 4; j++)
      th[j] += g[3 + j];
    if (norm < 1e-12)
      return it + 1;
  }
  return -1;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void one(const char *what, int sideways, double sigma_m, size_t n_frames, uint64_t seed)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0, 0, 0));
  static const double r2[3] = {0.02, 0.02, 0.02};
  ml_cluster_layout(&s, r2);
  AdMotion mo;
  AdStatus ok = AD_OK;
  if (sideways)
    ml_motion_sideways(&mo, (double)n_frames / 60.0, 0.2, 0.4, 0.3);
  else
    ok = ad_motion_reach(&mo, &s.model,
                         ad_v3_add(s.model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)),
                         (double)n_frames / 60.0, NULL);
  AdVlabTrial *t = NULL;
  AD_CHECK(ok == AD_OK && ad_vlab_trial_new(&t, &s, &mo, 60.0, n_frames, 10, NULL) == AD_OK);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, seed);
  AdProtocol pc = ad_protocol_default();
  AdTrc *st_trc = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, NULL, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, n_frames, AD_N_DYN_MARKERS, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
  AdStaticTrial st;
  AdMarkerTrial *mt = NULL;
  AD_CHECK(st_trc && dy && ad_static_trial_build(&st, st_trc, &pc, AD_SIDE_RIGHT, NULL) == AD_OK &&
           ad_marker_trial_from_trc(&mt, dy, &pc, &st, NULL) == AD_OK);
  RtsMeas *z = malloc(sizeof *z * n_frames);
  double *dist = malloc(sizeof *dist * n_frames);
  AD_CHECK(z && dist);
  if (mt && z && dist) {
    /* A marker missing in every 5th frame (each segment and marker in turn), in runs of 1–2. */
    int n_missing = 0;
    for (size_t f = 3; f < n_frames; f += 5) {
      mt->present[f * AD_N_DYN_MARKERS + (f / 5) % AD_N_DYN_MARKERS] = 0;
      if (f % 2 && f + 1 < n_frames)
        mt->present[(f + 1) * AD_N_DYN_MARKERS + (f / 5) % AD_N_DYN_MARKERS] = 0;
      n_missing++;
    }
    /* Two of the hand's markers missing in every 7th frame: not fitted, the next frame's fit
     * then starts from the segments' SVD poses (or, with a marker missing there too, one
     * frame later). */
    int n_out = 0;
    for (size_t f = 10; f < n_frames; f += 7, n_out++)
      mt->present[f * AD_N_DYN_MARKERS + 6] = mt->present[f * AD_N_DYN_MARKERS + 7] = 0;
    AdQuat e_ref;
    double sigma2;
    long n_fit = rts_measure(z, &e_ref, &sigma2, &s.model, &st, mt);
    size_t n_d = 0, n_partial = 0;
    int bad_ref = 0;
    for (size_t f = 0; f < n_frames; f++) {
      if (!z[f].have)
        continue;
      const unsigned char *pr = mt->present + f * AD_N_DYN_MARKERS;
      int all = 1;
      for (int i = 0; i < AD_N_DYN_MARKERS; i++)
        all &= pr[i] != 0;
      n_partial += !all;
      /* rts_measure's pose: the arm's orientation Exp(φ) e_ref, the angles */
      AdQuat e_fit =
          ad_quat_mul(ad_quat_from_rotvec(ad_v3(z[f].z[0], z[f].z[1], z[f].z[2])), e_ref);
      ad_quat_normalize(&e_fit);
      AdQuat e_opt = e_fit;
      double th[4], info[KIN_NV * KIN_NV];
      memcpy(th, z[f].z + 3, sizeof th);
      if (reference_fit(&e_opt, th, info, &s.model, &st, mt->pos + f * AD_N_DYN_MARKERS, pr) < 0) {
        bad_ref++;
        continue;
      }
      /* the difference in the same coordinates: the turn from the optimum (ground), the angles */
      AdVec3 w = ad_quat_log(ad_quat_mul(e_fit, ad_quat_conj(e_opt)));
      double d[KIN_NV] = {w.x, w.y, w.z}, q = 0.0;
      for (int j = 0; j < 4; j++)
        d[3 + j] = z[f].z[3 + j] - th[j];
      for (int j = 0; j < KIN_NV; j++)
        for (int k = 0; k < KIN_NV; k++)
          q += d[j] * info[j * KIN_NV + k] * d[k];
      dist[n_d++] = sqrt(fmax(q, 0.0) / (sigma_m * sigma_m));
    }
    double worst = 0.0;
    for (size_t i = 0; i < n_d; i++)
      worst = fmax(worst, dist[i]);
    qsort(dist, n_d, sizeof *dist, cmp_double);
    double median = n_d ? dist[n_d / 2] : 0.0;
    printf("%s: %ld of %zu frames fitted (%zu with a marker missing), marker noise %.3f mm;\n  "
           "distance from the optimum: worst %.4f, median %.5f standard deviations\n",
           what, n_fit, n_frames, n_partial, 1e3 * sqrt(sigma2), worst, median);
    AD_CHECK_MSG(n_fit >= (long)n_frames - 2 * n_out - 2 && 2 * n_partial >= (size_t)n_missing,
                 "%s: %ld fitted, %zu with a marker missing", what, n_fit, n_partial);
    AD_CHECK_MSG(fabs(sqrt(sigma2) / sigma_m - 1.0) < 0.1, "%s: marker noise %.3f mm", what,
                 1e3 * sqrt(sigma2));
    AD_CHECK_MSG(bad_ref == 0, "%s: the reference fit did not settle in %d frames", what, bad_ref);
    AD_CHECK_MSG(worst <= 0.15, "%s: a fit %.4f standard deviations from the optimum", what, worst);
  }
  free(z);
  free(dist);
  ad_marker_trial_free(mt);
  ad_trc_free(st_trc);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

int main(void)
{
  one("sideways reach to 90 deg in 0.4 s, 1 mm, 2 cm", 1, 1e-3, 120, 4711u);
  one("forward reach, 1 mm, 2 cm", 0, 1e-3, 120, 815u);
  one("sideways reach to 90 deg in 0.4 s, 3 mm, 2 cm", 1, 3e-3, 120, 4712u);
  one("forward reach, 3 mm, 2 cm", 0, 3e-3, 120, 816u);
  return ad_test_finish();
}
