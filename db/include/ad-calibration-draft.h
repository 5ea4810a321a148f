/* ad-calibration-draft.h — the calibration assistant's clicks kept the
 * moment they are made (schema 6), before a camera has the 6 points a
 * calibration needs, so that killing the application loses no click.
 *
 * Where it sits: beside ad-calibration-save.h. The assistant saves the
 * draft of a camera after every click, drag, exclusion or undo; once both
 * cameras calibrate, ad_session_save_calibration() stores the calibration
 * and removes the session's drafts (a draft is therefore always newer than
 * the latest calibration). On opening, the assistant shows the draft when
 * there is one, else the latest calibration's clicks.
 *
 * A draft belongs to (session, camera index), not to a camera row: the
 * camera is made only when the calibration is saved.
 */
#ifndef AD_CALIBRATION_DRAFT_H
#define AD_CALIBRATION_DRAFT_H

#include "ad-camera.h"
#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 session_id;
  int camera_index;
  gchar *image_path; /* the video or picture clicked on, may be NULL */
  int image_frame;   /* frame of that video, -1 when none */
  gchar *updated_at; /* UTC "YYYY-MM-DDTHH:MM:SSZ" */
  GArray *points;    /* of AdCalibrationPoint (residual_px NaN), by point_index */
  GArray *skipped;   /* of int: points skipped (excluded without a click), ascending */
} AdCalibrationDraft;

void ad_calibration_draft_free(AdCalibrationDraft *d); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdCalibrationDraft, ad_calibration_draft_free)

/* Replaces the draft of (session, camera_index) in one durable
 * transaction: n_points cube points, uv[2 n] px with NaN where the point
 * is not clicked, excluded[n] (may be NULL: none); a point excluded
 * without a click is a skipped one (schema 10: kept in d->skipped). A draft without any
 * point is still kept (it records the video and frame chosen).
 * AD_DB_ERROR_NOT_FOUND for an unknown session, AD_DB_ERROR_INVALID for a
 * negative camera index or frame below -1. */
gboolean ad_calibration_draft_save(AdDb *db, gint64 session_id, int camera_index,
                                   const char *image_path, int image_frame, gsize n_points,
                                   const double *uv, const gboolean *excluded, GError **error);

/* The draft, or NULL: with error on failure, without when there is none. */
AdCalibrationDraft *ad_calibration_draft_get(AdDb *db, gint64 session_id, int camera_index,
                                             GError **error);

/* Removes every draft of the session (not an error when there is none). */
gboolean ad_calibration_draft_clear(AdDb *db, gint64 session_id, GError **error);

G_END_DECLS

#endif
