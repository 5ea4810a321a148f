/* ad-digitiser-hold.h — the still runs of H (hold) and of Enter on a
 * position to review, read in a worker thread so that the window keeps
 * drawing (the demo's static trial: ≈ 3 s of frames in all).
 *
 * Where it sits: the Digitiser's H / Enter (ad-digitiser-actions.c) fill
 * a job with the markers to carry — a snapshot of their cells, so the
 * worker never reads the model — and run it; each marker's run is
 * ad_dig_still_carry_open (ad-digitiser-still.c), so the edits are those
 * of the synchronous call, in the same order. The caller applies them on
 * its own thread as one undo step.
 */
#ifndef AD_DIGITISER_HOLD_H
#define AD_DIGITISER_HOLD_H

#include "ad-digitiser-model.h"

#include <gio/gio.h>

G_BEGIN_DECLS

typedef struct AdDigHoldJob AdDigHoldJob;

/* A job over model m's frames from `from` the way `direction` (+1 / −1);
 * paths[c] (NULL: camera c carries nothing) and sync_offset[c] as for
 * ad_dig_still_carry. */
AdDigHoldJob *ad_dig_hold_job_new(const AdDigitiserModel *m, const char *const paths[2],
                                  const int sync_offset[2], int from, int direction);
/* Marker slot k of camera c, placed at (u_px, v_px) in frame `from`. */
void ad_dig_hold_job_add(AdDigHoldJob *job, const AdDigitiserModel *m, int c, int k,
                         double u_px, double v_px);
/* The same for a point the technician placed by hand (H on a static
 * trial): also carried where it is hidden — on another marker's ball or
 * off every ball — while a ball within 16 px of it stays (still.h). */
void ad_dig_hold_job_add_by_hand(AdDigHoldJob *job, const AdDigitiserModel *m, int c, int k,
                                 double u_px, double v_px);
guint ad_dig_hold_job_n_markers(const AdDigHoldJob *job);
/* The markers done so far, 0 … 1 (any thread). */
double ad_dig_hold_job_progress(AdDigHoldJob *job);
void ad_dig_hold_job_free(AdDigHoldJob *job);

/* Runs the job (taken) in a thread; done on the calling thread's main
 * context. */
void ad_dig_hold_run_async(AdDigHoldJob *job, GCancellable *cancel, GAsyncReadyCallback done,
                           gpointer user);
/* The edits (AdDigEdit) or NULL with error (G_IO_ERROR_CANCELLED when
 * cancelled: then nothing is to be applied). *warning (may be NULL) gets
 * the first frame that could not be read (g_free it): the runs found
 * before it are kept, as in ad_dig_still_carry. */
GArray *ad_dig_hold_run_finish(GAsyncResult *res, char **warning, GError **error);
/* The same on this thread (the job is not taken). */
GArray *ad_dig_hold_run_sync(AdDigHoldJob *job, GCancellable *cancel, char **warning,
                             GError **error);

G_END_DECLS

#endif
