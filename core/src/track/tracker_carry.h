/* tracker_carry.h — private to core/src/track: a segment's markers carried
 * by the other camera's rays and the segment's learnt 3D distances, shared
 * by tracker_carry.c (some mates fixed, seen in both views) and
 * tracker_carry_segment.c (none: the whole segment lost in this view). */
#ifndef ARMDYN_TRACK_TRACKER_CARRY_H
#define ARMDYN_TRACK_TRACKER_CARRY_H

#include "tracker_internal.h"

#define CARRY_MAX 4          /* carried markers of a segment */
#define CARRY_MAX_FIXED 8
#define CARRY_RAY_PX 1.0     /* px at 640 × 480: a fixed mate's reprojection RMS */
#define CARRY_SPREAD_PX 1.5  /* px at 640 × 480: a carried depth's spread in the image */
#define CARRY_OWN_PX 2.0     /* px at 640 × 480: from its own UNCERTAIN position */
#define CARRY_MIN_CHECKS 1
#define CARRY_PRED_PX 2.0    /* px at 640 × 480: two places, the one at the prediction */

typedef struct {
  size_t i;
  AdVec3 C, d;          /* the other view's ray */
  int n_root;
  double s[2], sig[2];  /* depths along it, their image spread (px) */
  double uv[2][2];      /* their images in this view */
  int usable[2];        /* its image qualifies: spread, own position, a blob there */
  int wide[2];          /* all but its spread (≤ twice the bar): checked, not carried */
  int pick;
} Carried;

typedef struct {
  const AdTracker *t;
  Carried cr[CARRY_MAX];
  int n_cr;
  size_t fixed[CARRY_MAX_FIXED];
  AdVec3 Xf[CARRY_MAX_FIXED];
  int n_fixed;
  int two_rays; /* the other view has two of its markers only: a carried marker is held by
                   its distance to the anchor alone (tracker_carry_segment.c) */
} Segment;

/* The 3D point of carried marker a at its root r (m, lab). */
AdVec3 ad_trk_carry_point(const Carried *a, int r);
/* Carried marker c's depths from the fixed mate of g whose sphere its ray
 * crosses most steeply, their images here and whether each is usable
 * (spread, own position, a blob there); the number of depths, 0 none. */
int ad_trk_carry_images(const Segment *g, AdTracker *t, const AdImage8 *img,
                        const AdTrackPoint *out, Carried *c);
/* A blob in this view within its radius + 0.5 px × scale of (u, v). */
int ad_trk_carry_blob_at(AdTracker *t, const AdImage8 *img, double u, double v);
/* Segment g of camera k (fixed mates and their points set, each carried
 * marker's ray set): the one placement of its carried markers (their
 * pick, images in uv), 1; 0 when none, or several that differ and the
 * markers' predictions here do not tell them apart (tracker_carry.c).
 * partial: a marker whose image is wide (spread up to twice the bar) may
 * take part, its distances checked, as long as one marker is usable; only
 * the usable ones are carried (usable[pick]); and of two places, the one
 * nearer the predictions is taken on a looser rule (see the code). */
int ad_trk_carry_place(Segment *g, AdTracker *t, const AdImage8 *img, const AdTrackPoint *out,
                       int partial);
/* Segment g with no fixed mate: each carried marker's image here in at, 1;
 * 0 when the segment cannot be placed one way only
 * (tracker_carry_segment.c). */
int ad_trk_carry_anchored(const Segment *g, AdTracker *t, const AdImage8 *img,
                          const AdTrackPoint *out, const AdTrackPoint *other, double at[][2]);

#endif
