/* ad-trial-markers.h — a trial's 3D markers imported from a C3D or TRC
 * file (issue 15, schema step "v8"): a recording of a marker system
 * becomes a static or dynamic trial of a session that is analysed without
 * digitising. `armdyn-cli trial import` and the application's import
 * dialog (ui/trials/ad-trial-import-dialog.c) call ad_trial_import_markers;
 * ad_trial_analyse takes a trial's markers from ad_trial_markers_3d, which
 * gives the imported markers when there are, else reconstructs them from
 * the digitised points.
 */
#ifndef AD_TRIAL_MARKERS_H
#define AD_TRIAL_MARKERS_H

#include "ad-db.h"
#include "ad-trial.h"

#include "armdyn/calib_io.h"
#include "armdyn/trc.h"

G_BEGIN_DECLS

/* A new trial of session `session_id` (kind, label may be NULL; the
 * default marker protocol; the rate and frame count of trc) holding the
 * markers of trc, named as trc names them (the protocol labels, after any
 * mapping); names_in_file (may be NULL: the same) are the names the file
 * gave them. source_format is "c3d" or "trc"; the file's SHA-256 is
 * stored when it can be read. One transaction; returns the trial id, or 0
 * with error (AD_DB_ERROR_INVALID for no frames, a rate that is not > 0). */
gint64 ad_trial_import_markers(AdDb *db, gint64 session_id, AdTrialKind kind, const char *label,
                               const AdTrc *trc, const char *const *names_in_file,
                               const char *source_path, const char *source_format,
                               GError **error);

/* The imported markers of trial `trial_id` (ad_trc_free), frames numbered
 * 1 … at the stored rate, time 0 at the first. NULL with *found FALSE and
 * no error when the trial has none; NULL with error on failure. */
AdTrc *ad_trial_markers_get(AdDb *db, gint64 trial_id, gboolean *found, GError **error);

/* TRUE in *out when trial `trial_id` has imported markers (cheap: no
 * samples read). FALSE with error on failure. */
gboolean ad_trial_has_markers(AdDb *db, gint64 trial_id, gboolean *out, GError **error);

/* TRUE in *out when session `session_id` has trials and every one has
 * imported markers: then no camera needs calibrating. */
gboolean ad_session_markers_imported(AdDb *db, gint64 session_id, gboolean *out,
                                     GError **error);

/* The 3D markers ad_trial_analyse works on: the imported markers of trial
 * t when it has them, else its digitised points reconstructed with the
 * session's calibration, loaded into *calib on first need (*calib_loaded
 * says whether it was). uv_out (may be NULL): the 2D observations the
 * reconstruction used (ad_trial_reconstruct_uv; g_free), NULL for imported
 * markers. NULL with error. */
AdTrc *ad_trial_markers_3d(AdDb *db, const AdTrial *t, AdCalib *calib, gboolean *calib_loaded,
                           double **uv_out, GError **error);

G_END_DECLS

#endif
