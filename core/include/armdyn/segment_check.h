/* segment_check.h — a dynamic trial's markers, segment by segment: any
 * number (3 … AD_SEG_MARKERS_MAX, 32) per segment reduced to the 3 the
 * kinematics follows, and per frame and segment whether (and why not) the
 * segment's pose is known (issue 10).
 *
 * Pipeline position: between reading the dynamic TRC file and either
 * kinematics path (ad_marker_trial_from_trc of kinematics.h is this with no
 * check kept); the checks later explain the excluded frames
 * (exclusions.h).
 *
 * Method. A segment with 3 markers passes them on as measured (a missing
 * one is a gap of that marker's signal, filled by the smoother when short;
 * 3 collinear ones are set missing). A segment with more markers: per
 * frame, the weighted rigid fit (pose.h; weight 1 for a marker seen, 0 for
 * a gap) of all the markers seen to their static positions gives the pose,
 * and the 3 followed markers (protocol.h, AdStaticTrial.followed) are
 * passed on at their fitted places R a + d — so a gap of one marker does
 * not make a gap while 3 others are seen. With 4 or more seen and an RMS
 * residual above AD_POSE_OUTLIER_TRIGGER_M, the fit is repeated leaving
 * each marker out; when the best of those fits is within the trigger and
 * the marker left out lies more than AD_POSE_MAX_RESIDUAL_M from its
 * fitted place, that marker is an outlier (a swap, a ghost, a marker
 * knocked off) and the frame uses the fit without it (outlier bit of the
 * check). Fewer than 3 seen, collinear ones
 * (AD_POSE_MIN_SPREAD_M) or an RMS fit residual above
 * AD_POSE_MAX_RESIDUAL_M (a swapped or ghost marker, a loose cluster) make
 * the segment missing in that frame.
 */
#ifndef ARMDYN_SEGMENT_CHECK_H
#define ARMDYN_SEGMENT_CHECK_H

#include <stdint.h>

#include "armdyn/kinematics.h"

/* Largest RMS rigid-fit residual (m) of a segment with more than 3
 * markers: 10 mm. */
#define AD_POSE_MAX_RESIDUAL_M 0.010
/* RMS residual (m) above which a segment with 4 or more markers seen is
 * refitted leaving each out in turn: 3 mm. */
#define AD_POSE_OUTLIER_TRIGGER_M 0.003

typedef enum {
  AD_SEG_OK = 0,     /* the segment's pose is known from its markers */
  AD_SEG_GAP,        /* markers missing: for 3 markers any, for more fewer than 3 seen */
  AD_SEG_COLLINEAR,  /* the markers seen lie on a line */
  AD_SEG_RESIDUAL    /* more than 3 markers that do not fit rigidly */
} AdSegCode;

/* One segment in one frame. */
typedef struct {
  unsigned char code;   /* AdSegCode */
  unsigned char n_seen; /* markers present */
  uint32_t missing;     /* bit k set: the segment's marker k (protocol order) missing */
  uint32_t outlier;     /* bit k set: marker k seen but left out as an outlier */
  double residual_m;    /* m, RMS rigid-fit residual (more than 3 markers), else NaN */
} AdSegCheck;

/* Picks every segment's markers (ad_protocol_marker) out of trc into the
 * analysis frame of st and reduces them to the 3 followed ones (above).
 * check: NULL, or trc->n_frames × 3 entries filled (frame f, segment s at
 * 3 f + s). AD_ERR_BAD_INPUT naming the marker when the file lacks one or
 * has fewer than 8 frames; AD_ERR_NOMEM. */
AdStatus ad_marker_trial_checked(AdMarkerTrial **out, AdSegCheck *check, const AdTrc *trc,
                                 const AdProtocol *p, const AdStaticTrial *st, AdError *err);

#endif
