/* score.c — the shoulder centre by SCoRE (Ehrig et al. 2006) from a
 * trial's arm (and thorax) marker motions; see shoulder_centre.h.
 *
 * Pipeline position: between the static trial and its rebuild with the
 * functional centre (static_trial.c), before the marker trial.
 */
#include "armdyn/linalg.h"
#include "armdyn/pose.h"
#include "armdyn/segment_check.h"
#include "armdyn/shoulder_centre.h"

#include <math.h>
#include <stdlib.h>

AdStatus ad_score_centre(AdScoreResult *out, const AdMat3 *R_parent, const AdVec3 *d_parent,
                         const AdMat3 *R_child, const AdVec3 *d_child, size_t n, AdError *err)
{
  AD_ASSERT(out && R_child && d_child);
  if (n < 10)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "SCoRE: %zu frames, at least 10 needed", n);
  double m[36] = {0}, v[6] = {0};
  for (size_t t = 0; t < n; t++) {
    AdMat3 rp = R_parent ? R_parent[t] : ad_m3_identity();
    AdVec3 dp = d_parent ? d_parent[t] : ad_v3(0, 0, 0);
    double a[3][6], b[3];
    AdVec3 bb = ad_v3_sub(d_child[t], dp);
    b[0] = bb.x, b[1] = bb.y, b[2] = bb.z;
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        a[r][c] = rp.m[r][c];
        a[r][c + 3] = -R_child[t].m[r][c];
      }
    for (int i = 0; i < 6; i++) {
      for (int j = 0; j < 6; j++)
        for (int r = 0; r < 3; r++)
          m[6 * i + j] += a[r][i] * a[r][j];
      for (int r = 0; r < 3; r++)
        v[i] += a[r][i] * b[r];
    }
  }
  double e[36], w[6];
  for (int i = 0; i < 36; i++)
    e[i] = m[i] / (double)n;
  if (ad_la_sym_eig(w, e, 6) != AD_OK)
    return ad_error_set(err, AD_ERR_NO_CONVERGE, "SCoRE: the eigenvalues failed");
  out->min_eigen = w[0];
  if (!(w[0] >= AD_SCORE_MIN_EIGEN))
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "SCoRE: the arm does not turn enough about every axis to locate the "
                        "shoulder centre (smallest eigenvalue %.2g, at least %.2g needed)",
                        w[0], AD_SCORE_MIN_EIGEN);
  if (ad_la_spd_solve(m, 6, v, 1) != AD_OK)
    return ad_error_set(err, AD_ERR_SINGULAR, "SCoRE: the normal equations are singular");
  out->centre_parent = ad_v3(v[0], v[1], v[2]);
  out->centre_child = ad_v3(v[3], v[4], v[5]);
  double ss = 0.0;
  for (size_t t = 0; t < n; t++) {
    AdMat3 rp = R_parent ? R_parent[t] : ad_m3_identity();
    AdVec3 dp = d_parent ? d_parent[t] : ad_v3(0, 0, 0);
    AdVec3 pp = ad_v3_add(ad_m3_mul_v(rp, out->centre_parent), dp);
    AdVec3 pc = ad_v3_add(ad_m3_mul_v(R_child[t], out->centre_child), d_child[t]);
    AdVec3 dd = ad_v3_sub(pp, pc);
    ss += ad_v3_dot(dd, dd);
  }
  out->rms_m = sqrt(ss / (double)n);
  out->n_frames = n;
  return AD_OK;
}

/* Static (mean) lab positions of markers names[0..n) in trc; 0 when one is
 * missing (err says which). */
static int static_places(AdVec3 *out, const AdTrc *trc, const char *const *names, int n,
                         AdError *err)
{
  for (int k = 0; k < n; k++) {
    int i = ad_trc_find(trc, names[k]);
    AdVec3 sum = ad_v3(0, 0, 0);
    int c = 0;
    for (size_t f = 0; i >= 0 && f < trc->n_frames; f++)
      if (ad_trc_is_valid(trc, f, (size_t)i)) {
        sum = ad_v3_add(sum, ad_trc_point(trc, f, (size_t)i));
        c++;
      }
    if (c == 0) {
      ad_error_set(err, AD_ERR_BAD_INPUT, "static trial: marker %s is %s", names[k],
                   i < 0 ? "not in the file" : "missing in every frame");
      return 0;
    }
    out[k] = ad_v3_scale(sum, 1.0 / c);
  }
  return 1;
}

/* Indices of names in the dynamic trial; 0 when one is missing. */
static int dynamic_indices(int *idx, const AdTrc *trc, const char *const *names, int n,
                           AdError *err)
{
  for (int k = 0; k < n; k++)
    if ((idx[k] = ad_trc_find(trc, names[k])) < 0) {
      ad_error_set(err, AD_ERR_BAD_INPUT, "dynamic trial: marker %s is not in the file",
                   names[k]);
      return 0;
    }
  return 1;
}

/* The rigid motion of one cluster in frame f; 0 when it cannot be fitted. */
static int cluster_motion(AdMat3 *R, AdVec3 *d, const AdTrc *trc, size_t f, const int *idx,
                          const AdVec3 *ref, int n)
{
  AdVec3 obs[AD_SEG_MARKERS_MAX];
  double w[AD_SEG_MARKERS_MAX];
  for (int k = 0; k < n; k++) {
    int seen = ad_trc_is_valid(trc, f, (size_t)idx[k]);
    obs[k] = seen ? ad_trc_point(trc, f, (size_t)idx[k]) : ad_v3(0, 0, 0);
    w[k] = seen;
  }
  AdRigidFit fit;
  if (ad_pose_rigid_fit_weighted(&fit, ref, obs, w, (size_t)n, AD_POSE_MIN_SPREAD_M, NULL) !=
          AD_OK ||
      fit.rms_m > AD_POSE_MAX_RESIDUAL_M)
    return 0;
  *R = fit.R;
  *d = fit.d;
  return 1;
}

AdStatus ad_score_trial(AdScoreResult *out, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                        const AdProtocol *p, AdError *err)
{
  const char *arm[AD_SEG_MARKERS_MAX], *thx[AD_THX_N];
  int n_arm = ad_protocol_n_markers(p, 0), n_thx = p->have_thorax ? AD_THX_N : 0;
  for (int k = 0; k < n_arm; k++)
    arm[k] = ad_protocol_marker(p, 0, k);
  for (int k = 0; k < n_thx; k++)
    thx[k] = p->thorax[k];
  AdVec3 ref_arm[AD_SEG_MARKERS_MAX], ref_thx[AD_THX_N], ref_sho;
  int ia[AD_SEG_MARKERS_MAX], it[AD_THX_N];
  const char *sho = p->name[AD_MK_SHOULDER];
  if (!static_places(ref_arm, static_trc, arm, n_arm, err) ||
      !static_places(ref_thx, static_trc, thx, n_thx, err) ||
      !static_places(&ref_sho, static_trc, &sho, 1, err) ||
      !dynamic_indices(ia, dynamic_trc, arm, n_arm, err) ||
      !dynamic_indices(it, dynamic_trc, thx, n_thx, err))
    return err ? err->status : AD_ERR_BAD_INPUT;
  /* Without a thorax, the acromion marker followed in the dynamic trial
   * carries the parent by its displacement (a shoulder girdle that
   * translates); without it either, the lab is the parent. */
  int i_sho = n_thx ? -1 : ad_trc_find(dynamic_trc, sho);
  size_t n = dynamic_trc->n_frames, used = 0;
  /* A column never seen (the application's reconstruction of a dynamic
   * trial where SHO was digitised only in the static trial) is no marker. */
  size_t n_sho = 0;
  for (size_t f = 0; i_sho >= 0 && f < n; f++)
    n_sho += (size_t)ad_trc_is_valid(dynamic_trc, f, (size_t)i_sho);
  if (n_sho == 0)
    i_sho = -1;
  AdMat3 *rc = malloc(sizeof *rc * (n + 1)), *rp = malloc(sizeof *rp * (n + 1));
  AdVec3 *dc = malloc(sizeof *dc * (n + 1)), *dp = malloc(sizeof *dp * (n + 1));
  AdStatus status = AD_OK;
  if (!rc || !rp || !dc || !dp)
    status = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  for (size_t f = 0; status == AD_OK && f < n; f++) {
    if (!cluster_motion(&rc[used], &dc[used], dynamic_trc, f, ia, ref_arm, n_arm))
      continue;
    if (n_thx && !cluster_motion(&rp[used], &dp[used], dynamic_trc, f, it, ref_thx, n_thx))
      continue;
    if (i_sho >= 0) {
      if (!ad_trc_is_valid(dynamic_trc, f, (size_t)i_sho))
        continue;
      rp[used] = ad_m3_identity();
      dp[used] = ad_v3_sub(ad_trc_point(dynamic_trc, f, (size_t)i_sho), ref_sho);
    }
    used++;
  }
  int parent = n_thx || i_sho >= 0;
  if (status == AD_OK)
    status = ad_score_centre(out, parent ? rp : NULL, parent ? dp : NULL, rc, dc, used, err);
  out->parent = n_thx ? AD_SCORE_PARENT_THORAX : i_sho >= 0 ? AD_SCORE_PARENT_ACROMION
                                                             : AD_SCORE_PARENT_LAB;
  free(rc);
  free(rp);
  free(dc);
  free(dp);
  return status;
}
