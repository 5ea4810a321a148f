/* tracker_reacquire_predict.c — stage 1 of re-acquisition
 * (tracker_reacquire.c): where a searching marker is predicted in this
 * view.
 *
 * Where it sits: ad_trk_reacquire predicts each dormant marker from its
 * cluster mates TRACKED in this frame (ad_trk_rigid_predict: the offset
 * from their mean when all were last clean, or their images' turn and
 * scale since then; from the next segment's markers when none of its own
 * is seen), then, with stereo, from the other camera's ray and the mates'
 * 3D distances (tracker_stereo_rigid.c), which may give two places: the
 * one with a blob is kept (ad_trk_one_place). The neighbouring segment in
 * 3D (tracker_next3d.c) is tried where the ray does not fix it. */
#include <math.h>

#include "tracker_internal.h"

int ad_trk_rigid_predict(const AdTracker *t, size_t i, const AdTrackPoint *out, double *u,
                         double *v, double *s)
{
  if (!t->clusters || t->m[i].cluster < 0)
    return 0;
  int anchor[AD_TRK_MAX_ANCHORS], n_anchor = 0;
  double now_uv[2 * AD_TRK_MAX_ANCHORS];
  for (size_t j = 0; j < t->n && n_anchor < AD_TRK_MAX_ANCHORS; j++)
    if (j != i && t->m[j].cluster == t->m[i].cluster && t->m[j].active &&
        out[j].state == AD_TRACK_TRACKED && isfinite(out[j].u_px) && isfinite(out[j].v_px)) {
      anchor[n_anchor] = (int)j;
      now_uv[2 * n_anchor] = out[j].u_px, now_uv[2 * n_anchor + 1] = out[j].v_px;
      n_anchor++;
    }
  /* None of its own segment's markers seen: the next segment's (the
   * joint between them moves little against the segment's size). */
  int next = n_anchor == 0;
  for (int dc = -1; n_anchor == 0 && dc <= 1; dc += 2)
    for (size_t j = 0; j < t->n && n_anchor < AD_TRK_MAX_ANCHORS; j++)
      if (t->m[j].cluster == t->m[i].cluster + dc && t->m[j].active &&
          out[j].state == AD_TRACK_TRACKED && isfinite(out[j].u_px) && isfinite(out[j].v_px)) {
        anchor[n_anchor] = (int)j;
        now_uv[2 * n_anchor] = out[j].u_px, now_uv[2 * n_anchor + 1] = out[j].v_px;
        n_anchor++;
      }
  if (n_anchor == 0 || !ad_trk_predict(t, i, anchor, n_anchor, now_uv, u, v, s))
    return 0;
  /* Long after the marker was last seen, the segment's turn and scale in
   * the image since then matter more than the offset's old velocity. */
  for (long r = t->step - 1; n_anchor >= 2 && r > t->step - AD_TRK_HIST + 6 && r >= 1; r--) {
    double ou, ov;
    if (!ad_trk_offset_at(t, i, anchor, n_anchor, r, &ou, &ov))
      continue;
    if (t->step - r > (long)AD_TRK_RIGID_VEL_FRAMES)
      ad_trk_similarity_at(t, i, anchor, n_anchor, r, t->step, now_uv, u, v);
    break;
  }
  return next ? 2 : 1;
}

/* Of two places of the stereo prediction (uv: 2 × 2 px, ± s), the one
 * with a blob within the gate: 1 (moved to uv[0, 1]), 0 when neither
 * has one, -1 when both have. */
int ad_trk_one_place(AdTracker *t, const AdImage8 *img, double *uv, double s)
{
  double g = fmin(fmax(2.0 * s, 1.5 * t->scale), 3.0 * t->scale);
  int with = -1;
  for (int k = 0; k < 2; k++) {
    size_t nd = ad_blob_detect(t->det, MAX_DET, img, uv[2 * k], uv[2 * k + 1], g, &t->o.blob,
                               &t->scratch);
    int any = 0;
    for (size_t j = 0; j < nd && j < MAX_DET; j++)
      any = any || hypot(t->det[j].u_px - uv[2 * k], t->det[j].v_px - uv[2 * k + 1]) <= g;
    if (any && with >= 0)
      return -1;
    if (any)
      with = k;
  }
  if (with < 0)
    return 0;
  uv[0] = uv[2 * with], uv[1] = uv[2 * with + 1];
  return 1;
}
