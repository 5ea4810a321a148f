/* ad-trial.c — trials of a session and their videos (path, SHA-256 of the
 * content, sync offset), saved together in one transaction.
 */
#include "ad-db-private.h"
#include "ad-trial.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static void video_clear(gpointer data)
{
  AdTrialVideo *v = data;
  g_free(v->video_path);
  g_free(v->video_sha256);
}

AdTrial *ad_trial_new(void)
{
  AdTrial *t = g_new0(AdTrial, 1);
  t->kind = AD_TRIAL_DYNAMIC;
  t->videos = g_array_new(FALSE, TRUE, sizeof(AdTrialVideo));
  g_array_set_clear_func(t->videos, video_clear);
  return t;
}

void ad_trial_free(AdTrial *t)
{
  if (!t)
    return;
  g_free(t->label);
  g_free(t->notes);
  g_free(t->created_at);
  if (t->videos)
    g_array_unref(t->videos);
  g_free(t);
}

void ad_trial_add_video(AdTrial *t, gint64 camera_id, const char *path, const char *sha256,
                        int sync_offset_frames)
{
  AdTrialVideo v = {camera_id, g_strdup(path), g_strdup(sha256), sync_offset_frames};
  g_array_append_val(t->videos, v);
}

static gboolean is_sha256(const char *s)
{
  if (!s || strlen(s) != 64)
    return FALSE;
  for (const char *c = s; *c; c++)
    if (!g_ascii_isdigit(*c) && !(*c >= 'a' && *c <= 'f'))
      return FALSE;
  return TRUE;
}

static gboolean validate_trial(const AdTrial *t, GError **error)
{
  if (t->kind != AD_TRIAL_STATIC && t->kind != AD_TRIAL_DYNAMIC) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Trial kind must be static or dynamic."));
    return FALSE;
  }
  if (!ad_db_check_finite_range(t->frame_rate_hz, 1.0, 100000.0, _("Frame rate"), "Hz", error))
    return FALSE;
  if (t->frame_count < 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Frame count cannot be negative."));
    return FALSE;
  }
  if (!ad_db_check_text(t->label, FALSE, _("Trial label"), error) ||
      !ad_db_check_text(t->notes, FALSE, _("Notes"), error))
    return FALSE;
  for (guint i = 0; t->videos && i < t->videos->len; i++) {
    const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, i);
    if (!ad_db_check_text(v->video_path, TRUE, _("Video file"), error))
      return FALSE;
    if (v->video_sha256 && !is_sha256(v->video_sha256)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Video hash of %s must be 64 lower-case hexadecimal digits (SHA-256)."),
                  v->video_path);
      return FALSE;
    }
  }
  return TRUE;
}

guint ad_trial_place(const AdTrial *t, const GPtrArray *session_trials, gboolean *only_of_kind)
{
  g_return_val_if_fail(t != NULL, 0);
  guint number = 0, of_kind = 0;
  for (guint i = 0; session_trials && i < session_trials->len; i++) {
    const AdTrial *o = session_trials->pdata[i];
    if (!o || o->kind != t->kind)
      continue;
    of_kind++;
    if (o->id == t->id && number == 0)
      number = of_kind;
  }
  if (only_of_kind)
    *only_of_kind = number > 0 && of_kind == 1;
  return number;
}

gchar *ad_trial_kind_place(AdTrialKind kind, guint number, gboolean only_of_kind)
{
  if (kind == AD_TRIAL_STATIC && (only_of_kind || number == 0))
    return g_strdup(C_("trial", "Static trial"));
  if (number == 0)
    return g_strdup(C_("trial", "Dynamic trial"));
  /* Translators: a trial's place among the session's trials of its kind,
   * as the trial pages list them */
  return g_strdup_printf(kind == AD_TRIAL_STATIC ? C_("trial", "Static trial %u")
                                                 : C_("trial", "Dynamic trial %u"),
                         number);
}

gchar *ad_trial_title_at(const AdTrial *t, guint number, gboolean only_of_kind)
{
  g_return_val_if_fail(t != NULL, NULL);
  g_autofree gchar *place = ad_trial_kind_place(t->kind, number, only_of_kind);
  g_autofree gchar *trimmed = t->label ? g_strstrip(g_strdup(t->label)) : NULL;
  if (!trimmed || !*trimmed)
    return g_steal_pointer(&place);
  /* Translators: a trial's kind and place ("Dynamic trial 2"), its name */
  return g_strdup_printf(C_("trial", "%s: %s"), place, t->label);
}

gchar *ad_trial_title(const AdTrial *t, const GPtrArray *session_trials)
{
  g_return_val_if_fail(t != NULL, NULL);
  gboolean only = FALSE;
  guint number = ad_trial_place(t, session_trials, &only);
  return ad_trial_title_at(t, number, only);
}

gint64 ad_trial_add(AdDb *db, AdTrial *t, GError **error)
{
  if (!validate_trial(t, error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  gchar *now = ad_db_now_utc();
  sqlite3_stmt *st = ad_db_stmt(db,
      "INSERT INTO trials (session_id, kind, label, protocol_id, frame_rate_hz, frame_count,"
      " notes, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)", error);
  gboolean ok = st != NULL;
  gint64 id = 0;
  if (ok) {
    sqlite3_bind_int64(st, 1, t->session_id);
    ad_db_bind_text(st, 2, t->kind == AD_TRIAL_STATIC ? "static" : "dynamic");
    ad_db_bind_text(st, 3, t->label);
    if (t->protocol_id > 0)
      sqlite3_bind_int64(st, 4, t->protocol_id);
    sqlite3_bind_double(st, 5, t->frame_rate_hz);
    sqlite3_bind_int(st, 6, t->frame_count);
    ad_db_bind_text(st, 7, t->notes);
    ad_db_bind_text(st, 8, now);
    ok = ad_db_step_done(db, st, error, _("adding the trial"));
  }
  if (ok)
    id = sqlite3_last_insert_rowid(db->conn);
  for (guint i = 0; ok && i < t->videos->len; i++) {
    const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, i);
    /* The camera must be one of the trial's session. */
    st = ad_db_stmt(db, "INSERT INTO trial_videos (trial_id, camera_id, video_path, video_sha256,"
                        " sync_offset_frames) SELECT ?1, c.id, ?3, ?4, ?5 FROM cameras c"
                        " WHERE c.id = ?2 AND c.session_id = ?6", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      sqlite3_bind_int64(st, 2, v->camera_id);
      ad_db_bind_text(st, 3, v->video_path);
      ad_db_bind_text(st, 4, v->video_sha256);
      sqlite3_bind_int(st, 5, v->sync_offset_frames);
      sqlite3_bind_int64(st, 6, t->session_id);
      ok = ad_db_step_done(db, st, error, _("adding the trial's video"));
    }
    if (ok && sqlite3_changes(db->conn) != 1) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Video %s: camera %lld is not a camera of session %lld."), v->video_path,
                  (long long)v->camera_id, (long long)t->session_id);
      ok = FALSE;
    }
  }
  if (ok)
    ok = ad_db_audit(db, "insert", "trial", id, NULL, error);
  g_free(now);
  if (!ad_db_end(db, ok, error))
    return 0;
  t->id = id;
  return id;
}

static gboolean load_videos(AdDb *db, AdTrial *t, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT v.camera_id, v.video_path, v.video_sha256,"
                                    " v.sync_offset_frames FROM trial_videos v"
                                    " JOIN cameras c ON c.id = v.camera_id"
                                    " WHERE v.trial_id = ?1 ORDER BY c.camera_index", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, t->id);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdTrialVideo v = {sqlite3_column_int64(st, 0), ad_db_column_text(st, 1),
                      ad_db_column_text(st, 2), sqlite3_column_int(st, 3)};
    g_array_append_val(t->videos, v);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("reading the trial's videos"));
  return TRUE;
}

#define TRIAL_COLUMNS \
  "id, session_id, kind, label, protocol_id, frame_rate_hz, frame_count, notes, created_at"

static AdTrial *trial_from_row(sqlite3_stmt *st)
{
  AdTrial *t = ad_trial_new();
  t->id = sqlite3_column_int64(st, 0);
  t->session_id = sqlite3_column_int64(st, 1);
  t->kind = g_strcmp0((const char *)sqlite3_column_text(st, 2), "static") == 0 ? AD_TRIAL_STATIC
                                                                                : AD_TRIAL_DYNAMIC;
  t->label = ad_db_column_text(st, 3);
  t->protocol_id = sqlite3_column_int64(st, 4);
  t->frame_rate_hz = sqlite3_column_double(st, 5);
  t->frame_count = sqlite3_column_int(st, 6);
  t->notes = ad_db_column_text(st, 7);
  t->created_at = ad_db_column_text(st, 8);
  return t;
}

AdTrial *ad_trial_get(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT " TRIAL_COLUMNS " FROM trials WHERE id = ?1", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  AdTrial *t = NULL;
  if (rc == SQLITE_ROW)
    t = trial_from_row(st);
  else if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no trial %lld."),
                (long long)id);
  else
    ad_db_fail(db, error, _("reading the trial"));
  sqlite3_reset(st);
  if (t && !load_videos(db, t, error))
    g_clear_pointer(&t, ad_trial_free);
  return t;
}

GPtrArray *ad_trial_list(AdDb *db, gint64 session_id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT " TRIAL_COLUMNS " FROM trials WHERE session_id = ?1"
                                    " ORDER BY id", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, session_id);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_trial_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    g_ptr_array_add(out, trial_from_row(st));
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("listing the trials"));
    g_ptr_array_unref(out);
    return NULL;
  }
  for (guint i = 0; i < out->len; i++)
    if (!load_videos(db, out->pdata[i], error)) {
      g_ptr_array_unref(out);
      return NULL;
    }
  return out;
}

gboolean ad_trial_delete(AdDb *db, gint64 id, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  sqlite3_stmt *st = ad_db_stmt(db, "DELETE FROM trials WHERE id = ?1", error);
  gboolean ok = st != NULL;
  if (ok) {
    sqlite3_bind_int64(st, 1, id);
    ok = ad_db_step_done(db, st, error, _("deleting the trial"));
  }
  if (ok && sqlite3_changes(db->conn) != 1) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no trial %lld."),
                (long long)id);
    ok = FALSE;
  }
  if (ok)
    ok = ad_db_audit(db, "delete", "trial", id, NULL, error);
  return ad_db_end(db, ok, error);
}

gboolean ad_trial_relink_video(AdDb *db, gint64 trial_id, gint64 camera_id, const char *path,
                               const char *sha256, GError **error)
{
  if (!path || !*path) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s", _("The video path is empty."));
    return FALSE;
  }
  if (!ad_db_begin(db, error))
    return FALSE;
  sqlite3_stmt *st = ad_db_stmt(db,
      "UPDATE trial_videos SET video_path = ?3, video_sha256 = ?4"
      " WHERE trial_id = ?1 AND camera_id = ?2", error);
  gboolean ok = st != NULL;
  if (ok) {
    sqlite3_bind_int64(st, 1, trial_id);
    sqlite3_bind_int64(st, 2, camera_id);
    ad_db_bind_text(st, 3, path);
    ad_db_bind_text(st, 4, sha256);
    ok = ad_db_step_done(db, st, error, _("relinking the video"));
  }
  if (ok && sqlite3_changes(db->conn) != 1) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND,
                _("Trial %lld has no video of camera %lld."), (long long)trial_id,
                (long long)camera_id);
    ok = FALSE;
  }
  if (ok)
    ok = ad_db_audit(db, "update", "trial", trial_id, NULL, error);
  return ad_db_end(db, ok, error);
}

gchar *ad_file_sha256(const char *path, GError **error)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    int saved = errno;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: cannot read: %s."), path,
                g_strerror(saved));
    return NULL;
  }
  GChecksum *sum = g_checksum_new(G_CHECKSUM_SHA256);
  guchar buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0)
    g_checksum_update(sum, buf, (gssize)n);
  gboolean bad = ferror(f) != 0;
  fclose(f);
  gchar *hex = bad ? NULL : g_strdup(g_checksum_get_string(sum));
  g_checksum_free(sum);
  if (bad)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: read error."), path);
  return hex;
}
