/* ad-trial.h — static and dynamic trials of a session (DESIGN §1 steps
 * 4-5): frame rate, frame count, and one video per camera by path and
 * content hash with its synchronisation offset.
 */
#ifndef AD_TRIAL_H
#define AD_TRIAL_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef enum {
  AD_TRIAL_STATIC = 0,
  AD_TRIAL_DYNAMIC
} AdTrialKind;

typedef struct {
  gint64 camera_id;        /* camera of the same session */
  gchar *video_path;       /* as given (absolute preferred) */
  gchar *video_sha256;     /* 64 lower-case hex digits, or NULL when not hashed */
  int sync_offset_frames;  /* frame of this video that shows trial frame 0 */
} AdTrialVideo;

typedef struct {
  gint64 id;               /* row id; 0 before ad_trial_add() */
  gint64 session_id;
  AdTrialKind kind;
  gchar *label;            /* e.g. "reach forward 1", may be NULL */
  gint64 protocol_id;      /* marker protocol (ad-protocol.h), 0 for none */
  double frame_rate_hz;    /* > 0 */
  int frame_count;         /* frames in the trial, >= 0 */
  gchar *notes;            /* may be NULL */
  gchar *created_at;       /* read-only, UTC */
  GArray *videos;          /* of AdTrialVideo (elements freed with the trial), may be NULL */
} AdTrial;

AdTrial *ad_trial_new(void);
void ad_trial_free(AdTrial *t); /* NULL accepted; frees the videos' strings */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdTrial, ad_trial_free)

/* Appends a video (strings copied). */
void ad_trial_add_video(AdTrial *t, gint64 camera_id, const char *path, const char *sha256,
                        int sync_offset_frames);

/* A trial's place in its session: its number among the session's trials
 * of its kind, from 1, in `session_trials`' order (ad_trial_list's: the
 * order the trial pages and the report list them), found by id; 0 when it
 * is not there. `only_of_kind` (may be NULL): the session has no other
 * trial of its kind. */
guint ad_trial_place(const AdTrial *t, const GPtrArray *session_trials, gboolean *only_of_kind);
/* The trial's name on every screen and in the report (transfer full): its
 * kind and place — "Static trial" for a session's only one, else "Static
 * trial 2", "Dynamic trial 1" — then its label when it has one (not blank):
 * "Dynamic trial 1: reach forward". Never the store's id (ids run across
 * sessions: look11 read "Trial 3" and "Trial 4" for a session's two). */
gchar *ad_trial_title_at(const AdTrial *t, guint number, gboolean only_of_kind);
/* ad_trial_title_at() at the trial's place in `session_trials`. */
gchar *ad_trial_title(const AdTrial *t, const GPtrArray *session_trials);
/* The kind and place alone ("Dynamic trial 1"), for where the label is
 * said apart (transfer full). */
gchar *ad_trial_kind_place(AdTrialKind kind, guint number, gboolean only_of_kind);

/* Validates and inserts the trial with its videos in one transaction. */
gint64 ad_trial_add(AdDb *db, AdTrial *t, GError **error);
AdTrial *ad_trial_get(AdDb *db, gint64 id, GError **error);
/* Trials of a session in creation order: new array of AdTrial*. */
GPtrArray *ad_trial_list(AdDb *db, gint64 session_id, GError **error);
/* Deletes the trial with its points and analyses in one transaction. */
gboolean ad_trial_delete(AdDb *db, gint64 id, GError **error);

/* Points the video of camera `camera_id` of trial `trial_id` at `path`
 * with content hash `sha256` (a moved video found again; NULL sha256 when
 * not hashed). AD_DB_ERROR_NOT_FOUND when the trial has no such video. */
gboolean ad_trial_relink_video(AdDb *db, gint64 trial_id, gint64 camera_id, const char *path,
                               const char *sha256, GError **error);
/* SHA-256 of a file's content as 64 hex digits (g_free), or NULL with
 * AD_DB_ERROR_IO. Reads the file in blocks: fine for large videos. */
gchar *ad_file_sha256(const char *path, GError **error);

G_END_DECLS

#endif
