/* ad-digitiser-still.h — the still run after an accepted position: in a
 * trial where the arm is at rest (a static trial), a marker whose blob
 * stays where the technician has just confirmed it is carried over the
 * following frames with one Enter, instead of a click every few frames.
 *
 * Where it sits: called by the Digitiser's Enter (ad-digitiser-actions.c)
 * after a position to review was accepted, and by bench-digitiser's
 * simulated technician. It reads the video itself (core/track's blob
 * detection on the grey frame) and returns edits; the caller applies them
 * (ad_digitiser_model_apply), so they are one undo step with the Enter.
 *
 * Why: the tracker stops a still marker whose ball touches another one in
 * a view (in the demo's static trial HA1 in camera 2, WRR in both): the
 * merged blob is SHARED and of changed size (QUALITY), its centre 1.5 px
 * or more from either marker, and no rule of motion can split it when
 * nothing moves. The image can say that nothing moved: a frame is carried
 * when the blob under the ACCEPTED position (at `from`: the blob whose
 * centre is within its radius + 1 px of it) is still there — its centre
 * within AD_DIG_STILL_TOL_PX of where it was at `from`, its radius within
 * 10 % and its circularity within 0.05. The carried position is the
 * blob's centre when it is one clean ball (quality ≥ 0.5, as a click's
 * snap) within 2 px of the accepted position, else (a merged blob, or a
 * neighbour's ball) the accepted position moved by the blob's shift: the
 * marker keeps its place beside or in it. A blob another marker's point
 * of that frame lies on (within its radius + 1 px) is never taken as the
 * marker's own ball: a click 1–2 px off HA3, which merges with HA1 in the
 * demo's dynamic trial, was carried on HA1's centre, 3.2–4.2 px off. The anchor is that
 * one frame (never the last carried one), so there is no drift. A marker
 * that moves, a ball coming to touch it or leaving it, a marker hidden
 * (the blob shrinks or goes) all end the run at once. It also ends at a
 * frame that already holds a stored point (manual, tracked, accepted,
 * occluded) and at the end of the trial; T then goes on from there.
 */
#ifndef AD_DIGITISER_STILL_H
#define AD_DIGITISER_STILL_H

#include "ad-digitiser-model.h"

#include "armdyn/media.h"

#include <gio/gio.h>

G_BEGIN_DECLS

#define AD_DIG_STILL_TOL_PX 0.5 /* px: how far the blob may move from where it was at `from` */

/* Appends to `edits` (AdDigEdit) one TRACKED edit for each frame after
 * `from` (direction +1 / −1) that carries marker slot k of camera c,
 * anchored at (u_px, v_px) — the position just accepted or clicked at
 * `from`. cache: camera c's video, trial frame f is its frame f +
 * sync_offset. Returns how many edits were appended; −1 with error when
 * a frame could not be read (the edits found before it are kept). */
int ad_dig_still_carry(const AdDigitiserModel *m, AdFrameCache *cache, int sync_offset, int c,
                       int k, int from, int direction, double u_px, double v_px, GArray *edits,
                       GError **error);

/* The same from a snapshot of the marker's cells: open[f] is 1 where
 * frame f of slot k, camera c holds nothing stored yet (empty or to
 * review), for nf frames — what a worker thread reads instead of the
 * model (ad-digitiser-hold.c). cancel (may be NULL) is looked at before
 * each frame: −1 with G_IO_ERROR_CANCELLED. hand: the point was placed by
 * hand (H on a static trial): when it lies on another marker's ball or
 * off every ball (hidden), it is carried at its place, moved by the shift
 * of the first of the balls within 16 px of it (up to 6) whose centre
 * stays within 1 px of where it was at `from`, instead of not at all. */
int ad_dig_still_carry_open(const guint8 *open, int nf, AdFrameCache *cache, int sync_offset,
                            int c, int k, int from, int direction, double u_px, double v_px,
                            const double *taken_uv, int n_taken, gboolean hand, GArray *edits,
                            GCancellable *cancel, GError **error);
/* That snapshot of the model (g_free it). */
guint8 *ad_dig_still_open_frames(const AdDigitiserModel *m, int c, int k);

G_END_DECLS

#endif
