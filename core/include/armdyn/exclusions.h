/* exclusions.h — why frames of an analysis were excluded (issue 10): per
 * stretch of consecutive excluded frames with one cause, which segment or
 * markers and why (a gap, collinear markers, a rigid-fit residual, a
 * stretch too short to smooth, the model fit, eq. 30).
 *
 * Pipeline position: after inverse dynamics, at the end of
 * ad_analysis_run; the CLI prints the stretches in its summary, writes
 * them to --summary JSON and, frame by frame, to the torque CSV's
 * excluded_reason column.
 *
 * The cause of an excluded frame is the first that holds of: a segment
 * (arm, forearm, hand in that order) whose markers failed the check of
 * segment_check.h in that frame (its code); a segment whose run of checked
 * frames around it is shorter than the smoother's min_run_frames (the
 * smoother drops such runs); the kinematics left it out although the
 * markers were fine (the model could not be fitted); the kinematics were
 * fine and eq. 30 was not solved.
 */
#ifndef ARMDYN_EXCLUSIONS_H
#define ARMDYN_EXCLUSIONS_H

#include <stddef.h>

#include "armdyn/protocol.h"
#include "armdyn/segment_check.h"

typedef enum {
  AD_EXCL_GAP = AD_SEG_GAP,             /* markers missing (see AdSegCode) */
  AD_EXCL_COLLINEAR = AD_SEG_COLLINEAR, /* the markers seen lie on a line */
  AD_EXCL_RESIDUAL = AD_SEG_RESIDUAL,   /* the markers do not fit rigidly */
  AD_EXCL_SHORT_RUN,                    /* too few frames between gaps to smooth */
  AD_EXCL_MODEL_FIT,                    /* markers fine, the arm model does not fit them */
  AD_EXCL_DYNAMICS                      /* kinematics fine, eq. 30 not solved */
} AdExclCode;

/* One stretch of excluded frames with one cause. */
typedef struct {
  size_t first, last; /* frames, inclusive */
  int code;           /* AdExclCode */
  int segment;        /* 0 arm, 1 forearm, 2 hand; −1 for MODEL_FIT and DYNAMICS */
  uint32_t missing;   /* GAP: the segment's markers missing in some frame of the stretch
                         (bit k = marker k, protocol order) */
  int min_seen;       /* GAP: fewest of its markers seen in a frame of the stretch */
  int n_markers;      /* the segment's markers (protocol), 0 for −1 */
  double value_m;     /* RESIDUAL: largest RMS fit residual, m; MODEL_FIT: largest distance
                         of the arm's shoulder point (rigid fit of its markers) from the static
                         shoulder centre, m; NaN otherwise */
} AdExclusion;

/* Explains the frames with valid[f] = 0. kin_valid: the kinematics'
 * valid flags; check: n_frames × 3 (segment_check.h); mt: the marker
 * trial the kinematics saw (for MODEL_FIT's shoulder distance); min_run:
 * the smoother's min_run_frames. *out (malloc, free()) holds *n_out
 * stretches in frame order (NULL when none). AD_ERR_NOMEM. */
AdStatus ad_exclusions_find(AdExclusion **out, size_t *n_out, const unsigned char *valid,
                            const unsigned char *kin_valid, const AdSegCheck *check,
                            const AdMarkerTrial *mt, const AdStaticTrial *st, int min_run,
                            size_t n_frames, AdError *err);

/* "gap", "collinear", "fit_residual", "short_run", "model_fit", "dynamics". */
const char *ad_exclusion_code_name(int code);

/* "arm", "forearm", "hand", or "" for −1. */
const char *ad_exclusion_segment_token(int segment);

/* The stretch's cause as one line of text (no comma or quote of its own;
 * marker names are copied as they are):
 * "gap hand: HA2 HA3 missing (2 of 4 seen)", "collinear forearm",
 * "fit_residual arm: 14.2 mm", "short_run hand", "model_fit: shoulder
 * point 131 mm from its static place", "dynamics". */
void ad_exclusion_format(char *buf, size_t size, const AdExclusion *e, const AdProtocol *p);

/* A buffer that holds any stretch's text (every marker of a segment
 * missing, each name of the longest length), ad_exclusion_format's or a
 * sentence of the CLI. */
#define AD_EXCLUSION_TEXT_MAX (AD_SEG_MARKERS_MAX * AD_MARKER_NAME_MAX + 256)

#endif
