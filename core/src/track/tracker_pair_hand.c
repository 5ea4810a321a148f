/* tracker_pair_hand.c — the handedness of a segment's three markers,
 * learnt against references while they are seen in both views: step 4 of
 * the two views' joint search (tracker_pair_joint.c, its top comment).
 *
 * h = n̂·(R − X̄)/|R − X̄|, n = (X_2 − X_1) × (X_3 − X_1), X̄ their
 * centroid, against each reference R: camera 1's centre, camera 2's, a
 * neighbour's centroid (the previous segment's; the next one's for the
 * first segment; its markers all seen in both views), and the
 * segment's joint centres with the previous and the next segment
 * (tracker_joint_centre.c). A joint centre is a point fixed in the
 * segment's own frame, so h against it does not change however the
 * segment moves (against a camera's centre it may flip): it tells the
 * segment's balls found on their spheres about that centre from their
 * mirror image through a plane containing it, which keeps every distance.
 * A sign is learnt every frame the cluster is all seen in both views and
 * settled after ≥ 10 frames with never the other sign and |h| ≥ 0.2 (the
 * centre must lie off the plane of the segment's balls).
 * Two labels swapped in both views turn n over: a frame all seen whose h
 * turned over against ≥ 2 references at once, clearly (below), marks the
 * two balls whose swap keeps the learnt distances (ad_trk_hand_flip makes
 * them UNCERTAIN) until a frame all seen says otherwise (random lab seed
 * 13: HA2 and HA3, 136 rows 5.6–10.9 px off, doc/tracking.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stereo_help.h"
#include "tracker_internal.h"

#define CHIR_FRAMES 10.0
#define CHIR_N 4 /* per reference: frames +, frames -, least |h|, last h not doubted */
#define FLIP_H 0.3  /* |h| of a clear sign, before and after a flip */
#define FLIP_REFS 2 /* references flipped at once */

double ad_trk_handedness(AdVec3 X0, AdVec3 X1, AdVec3 X2, AdVec3 R)
{
  AdVec3 nrm = ad_v3_cross(ad_v3_sub(X1, X0), ad_v3_sub(X2, X0));
  AdVec3 c = ad_v3_scale(ad_v3_add(ad_v3_add(X0, X1), X2), 1.0 / 3.0), w = ad_v3_sub(R, c);
  double a = ad_v3_norm(nrm), b = ad_v3_norm(w);
  return a > 0 && b > 0 ? ad_v3_dot(nrm, w) / (a * b) : (double)NAN;
}

/* The centroid of cluster c's markers, all seen in both views (X_ok). */
static int centroid(const AdTracker *t, int c, AdVec3 *R)
{
  AdVec3 sum = {0, 0, 0};
  int n = 0;
  for (size_t j = 0; j < t->n; j++)
    if (t->m[j].cluster == c) {
      if (!t->m[j].X_ok)
        return 0;
      sum = ad_v3_add(sum, t->m[j].X_now);
      n++;
    }
  if (n == 0)
    return 0;
  *R = ad_v3_scale(sum, 1.0 / n);
  return 1;
}

/* The sign learnt in ch (frames +, frames -, least |h|): +1, -1, 0 while
 * not settled. */
static double settled(const double *ch)
{
  if (ch[0] >= CHIR_FRAMES && ch[1] == 0 && ch[2] >= 0.2)
    return 1.0;
  if (ch[1] >= CHIR_FRAMES && ch[0] == 0 && ch[2] >= 0.2)
    return -1.0;
  return 0.0;
}

/* Marks the two markers of cluster idx whose swap keeps its learnt
 * distances best (|d_ac − d_bc| least, c the third; all three when
 * they are not learnt), none when !flip. */
static void swapped_pair(AdTracker *t0, const size_t idx[3], int flip)
{
  double best = INFINITY;
  int pick = -1;
  for (int c = 0; c < 3 && flip; c++) {
    double da, db, tol;
    if (ad_trk_learnt_distance(t0, idx[(c + 1) % 3], idx[c], &da, &tol) &&
        ad_trk_learnt_distance(t0, idx[(c + 2) % 3], idx[c], &db, &tol) && fabs(da - db) < best)
      best = fabs(da - db), pick = c;
  }
  for (int k = 0; k < 3; k++)
    t0->flipped[idx[k]] = (unsigned char)(flip && k != pick);
}

int ad_trk_pair_hand(AdTracker *t0, int c, const size_t idx[3], AdVec3 R[AD_TRK_N_REF],
                     double sign[AD_TRK_N_REF])
{
  if (!t0->chir) {
    t0->chir = malloc(AD_TRK_N_REF * CHIR_N * t0->n * sizeof *t0->chir);
    t0->flipped = calloc(t0->n, 1);
    if (!t0->chir || !t0->flipped) {
      free(t0->chir), free(t0->flipped);
      t0->chir = NULL, t0->flipped = NULL;
      return 0;
    }
    for (size_t i = 0; i < AD_TRK_N_REF * t0->n; i++)
      t0->chir[CHIR_N * i] = t0->chir[CHIR_N * i + 1] = 0.0,
      t0->chir[CHIR_N * i + 2] = INFINITY, t0->chir[CHIR_N * i + 3] = (double)NAN;
  }
  double rad[3], tol[3];
  for (int r = 0; r < AD_TRK_N_REF; r++)
    R[r] = (AdVec3){0, 0, 0};
  int ref[AD_TRK_N_REF] = {ad_dlt_camera_centre(&t0->self, &R[0]) == AD_OK,
                           ad_dlt_camera_centre(&t0->other, &R[1]) == AD_OK,
                           centroid(t0, c > 0 ? c - 1 : c + 1, &R[2]),
                           ad_trk_joint_centre(t0, c, 0, &R[3], rad, tol),
                           ad_trk_joint_centre(t0, c, 1, &R[4], rad, tol)};
  /* This frame's h against each reference, where all three are seen in
   * both views, against the last one of a frame not doubted (ch[3]): a
   * flip against FLIP_REFS references at once, none keeping its sign (each
   * |h| ≥ FLIP_H, then and now), is two labels swapped; kept until a frame
   * all seen says otherwise, and not learnt (ad_trk_hand_flip). */
  int all = 1, agree = 0, against = 0;
  for (int k = 0; k < 3; k++)
    all = all && t0->m[idx[k]].X_ok;
  double h[AD_TRK_N_REF], *ch[AD_TRK_N_REF];
  for (int r = 0; r < AD_TRK_N_REF; r++) {
    ch[r] = &t0->chir[(AD_TRK_N_REF * idx[0] + (size_t)r) * CHIR_N];
    h[r] = all && ref[r] ? ad_trk_handedness(t0->m[idx[0]].X_now, t0->m[idx[1]].X_now,
                                             t0->m[idx[2]].X_now, R[r])
                         : (double)NAN;
    if (isfinite(h[r]) && isfinite(ch[r][3]) && fabs(h[r]) >= FLIP_H && fabs(ch[r][3]) >= FLIP_H)
      agree += h[r] * ch[r][3] > 0, against += h[r] * ch[r][3] < 0;
  }
  int flip = all && against >= FLIP_REFS && agree == 0;
  if (all)
    swapped_pair(t0, idx, flip);
  int n_settled = 0;
  for (int r = 0; r < AD_TRK_N_REF; r++) {
    if (!flip && isfinite(h[r])) {
      ch[r][h[r] > 0 ? 0 : 1] += 1.0;
      ch[r][2] = fmin(ch[r][2], fabs(h[r]));
      ch[r][3] = h[r];
    }
    sign[r] = ref[r] ? settled(ch[r]) : 0.0;
    n_settled += sign[r] != 0.0;
  }
  return n_settled;
}

void ad_trk_hand_flip(AdTracker *const t[2], AdTrackPoint *const out[2])
{
  if (!t[0]->flipped)
    return;
  for (size_t i = 0; i < t[0]->n; i++)
    for (int k = 0; k < 2 && t[0]->flipped[i]; k++)
      if (out[k][i].state == AD_TRACK_TRACKED && !(out[k][i].flags & AD_TRACK_FLAG_SEED)) {
        out[k][i].state = AD_TRACK_UNCERTAIN;
        out[k][i].flags = (out[k][i].flags & ~(unsigned)AD_TRACK_FLAG_CARRIED) |
                          AD_TRACK_FLAG_SHARED;
      }
}
