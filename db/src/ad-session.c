/* ad-session.c — the session aggregate: one visit of a patient. Insert,
 * update, delete with what it owns, list per patient, counts.
 */
#include "ad-db-private.h"
#include "ad-patient.h"
#include "ad-session.h"

#include <string.h>

#define SESSION_COLUMNS                                                         \
  "id, patient_id, session_date, workshop, technician, vehicle, goal, notes,"   \
  " recommendations, created_at, updated_at"

AdSession *ad_session_new(void)
{
  return g_new0(AdSession, 1);
}

AdSession *ad_session_copy(const AdSession *s)
{
  AdSession *c = g_new(AdSession, 1);
  *c = *s;
  c->date = g_strdup(s->date);
  c->workshop = g_strdup(s->workshop);
  c->technician = g_strdup(s->technician);
  c->vehicle = g_strdup(s->vehicle);
  c->goal = g_strdup(s->goal);
  c->notes = g_strdup(s->notes);
  c->recommendations = g_strdup(s->recommendations);
  c->created_at = g_strdup(s->created_at);
  c->updated_at = g_strdup(s->updated_at);
  return c;
}

void ad_session_free(AdSession *s)
{
  if (!s)
    return;
  g_free(s->date);
  g_free(s->workshop);
  g_free(s->technician);
  g_free(s->vehicle);
  g_free(s->goal);
  g_free(s->notes);
  g_free(s->recommendations);
  g_free(s->created_at);
  g_free(s->updated_at);
  g_free(s);
}

gboolean ad_session_validate_field(const AdSession *s, AdSessionField field, GError **error)
{
  switch (field) {
  case AD_SESSION_FIELD_NONE:
    return TRUE;
  case AD_SESSION_FIELD_PATIENT:
    if (s->patient_id > 0)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Patient is required."));
    return FALSE;
  case AD_SESSION_FIELD_DATE:
    return ad_db_check_date(s->date, TRUE, TRUE, _("Session date"), error);
  case AD_SESSION_FIELD_WORKSHOP:
    return ad_db_check_text(s->workshop, FALSE, _("Workshop"), error);
  case AD_SESSION_FIELD_TECHNICIAN:
    return ad_db_check_text(s->technician, FALSE, _("Technician"), error);
  case AD_SESSION_FIELD_VEHICLE:
    return ad_db_check_text(s->vehicle, FALSE, _("Vehicle"), error);
  case AD_SESSION_FIELD_GOAL:
    return ad_db_check_text(s->goal, FALSE, _("Goal"), error);
  case AD_SESSION_FIELD_NOTES:
    return ad_db_check_text(s->notes, FALSE, _("Notes"), error);
  case AD_SESSION_FIELD_RECOMMENDATIONS:
    return ad_db_check_text(s->recommendations, FALSE, _("Recommendations"), error);
  }
  g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Unknown session field %d."), field);
  return FALSE;
}

gboolean ad_session_validate(const AdSession *s, AdSessionField *bad_field, GError **error)
{
  for (int f = AD_SESSION_FIELD_PATIENT; f <= AD_SESSION_FIELD_RECOMMENDATIONS; f++)
    if (!ad_session_validate_field(s, (AdSessionField)f, error)) {
      if (bad_field)
        *bad_field = (AdSessionField)f;
      return FALSE;
    }
  if (bad_field)
    *bad_field = AD_SESSION_FIELD_NONE;
  return TRUE;
}

static AdSession *session_from_row(sqlite3_stmt *st)
{
  AdSession *s = ad_session_new();
  s->id = sqlite3_column_int64(st, 0);
  s->patient_id = sqlite3_column_int64(st, 1);
  s->date = ad_db_column_text(st, 2);
  s->workshop = ad_db_column_text(st, 3);
  s->technician = ad_db_column_text(st, 4);
  s->vehicle = ad_db_column_text(st, 5);
  s->goal = ad_db_column_text(st, 6);
  s->notes = ad_db_column_text(st, 7);
  s->recommendations = ad_db_column_text(st, 8);
  s->created_at = ad_db_column_text(st, 9);
  s->updated_at = ad_db_column_text(st, 10);
  return s;
}

AdSession *ad_session_get(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT " SESSION_COLUMNS " FROM sessions WHERE id = ?1",
                                error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  AdSession *s = NULL;
  if (rc == SQLITE_ROW)
    s = session_from_row(st);
  else if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no session %lld."),
                (long long)id);
  else
    ad_db_fail(db, error, _("reading the session"));
  sqlite3_reset(st);
  return s;
}

/* The patient must exist and be born on or before the session date. */
static gboolean check_against_patient(AdDb *db, const AdSession *s, GError **error)
{
  GError *local = NULL;
  AdPatient *p = ad_patient_get(db, s->patient_id, &local);
  if (!p) {
    if (g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Patient: there is no patient %lld."), (long long)s->patient_id);
      g_error_free(local);
    } else {
      g_propagate_error(error, local);
    }
    return FALSE;
  }
  gboolean ok = strcmp(s->date, p->birth_date) >= 0;
  if (!ok)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Session date %s is before the patient's birth date %s."), s->date,
                p->birth_date);
  ad_patient_free(p);
  return ok;
}

static void bind_fields(sqlite3_stmt *st, const AdSession *s, const char *now)
{
  ad_db_bind_text(st, 1, s->date);
  ad_db_bind_text(st, 2, s->workshop);
  ad_db_bind_text(st, 3, s->technician);
  ad_db_bind_text(st, 4, s->vehicle);
  ad_db_bind_text(st, 5, s->goal);
  ad_db_bind_text(st, 6, s->notes);
  ad_db_bind_text(st, 7, s->recommendations);
  ad_db_bind_text(st, 8, now);
}

static void refresh_read_only(AdDb *db, AdSession *s)
{
  AdSession *stored = ad_session_get(db, s->id, NULL);
  if (!stored)
    return;
  g_free(s->created_at);
  g_free(s->updated_at);
  s->created_at = g_steal_pointer(&stored->created_at);
  s->updated_at = g_steal_pointer(&stored->updated_at);
  ad_session_free(stored);
}

gint64 ad_session_add(AdDb *db, AdSession *s, GError **error)
{
  if (!ad_session_validate(s, NULL, error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  gboolean ok = check_against_patient(db, s, error);
  gint64 id = 0;
  if (ok) {
    gchar *now = ad_db_now_utc();
    sqlite3_stmt *st = ad_db_stmt(db,
        "INSERT INTO sessions (session_date, workshop, technician, vehicle, goal, notes,"
        " recommendations, created_at, updated_at, patient_id)"
        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?8, ?9)", error);
    ok = st != NULL;
    if (ok) {
      bind_fields(st, s, now);
      sqlite3_bind_int64(st, 9, s->patient_id);
      ok = ad_db_step_done(db, st, error, _("adding the session"));
    }
    g_free(now);
  }
  if (ok) {
    id = sqlite3_last_insert_rowid(db->conn);
    gchar *detail = g_strdup_printf("patient %lld", (long long)s->patient_id);
    ok = ad_db_audit(db, "insert", "session", id, detail, error);
    g_free(detail);
  }
  if (!ad_db_end(db, ok, error))
    return 0;
  s->id = id;
  refresh_read_only(db, s);
  return id;
}

/* The columns whose value changes, for the audit log ("goal,notes"). */
static gchar *changed_columns(const AdSession *a, const AdSession *b)
{
  GString *c = g_string_new(NULL);
  ad_db_note_change(c, g_strcmp0(a->date, b->date) != 0, "session_date");
  ad_db_note_change(c, g_strcmp0(a->workshop, b->workshop) != 0, "workshop");
  ad_db_note_change(c, g_strcmp0(a->technician, b->technician) != 0, "technician");
  ad_db_note_change(c, g_strcmp0(a->vehicle, b->vehicle) != 0, "vehicle");
  ad_db_note_change(c, g_strcmp0(a->goal, b->goal) != 0, "goal");
  ad_db_note_change(c, g_strcmp0(a->notes, b->notes) != 0, "notes");
  ad_db_note_change(c, g_strcmp0(a->recommendations, b->recommendations) != 0,
                    "recommendations");
  return g_string_free(c, FALSE);
}

gboolean ad_session_update(AdDb *db, AdSession *s, GError **error)
{
  if (!ad_session_validate(s, NULL, error))
    return FALSE;
  if (!ad_db_begin(db, error))
    return FALSE;
  AdSession *old = ad_session_get(db, s->id, error);
  gboolean ok = old != NULL;
  if (ok && old->patient_id != s->patient_id) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Patient: a session cannot move to another patient."));
    ok = FALSE;
  }
  if (ok)
    ok = check_against_patient(db, s, error);
  /* Nothing changes: nothing is written, and the audit log stays true. */
  gchar *changed = ok ? changed_columns(old, s) : NULL;
  if (ok && *changed) {
    gchar *now = ad_db_now_utc();
    sqlite3_stmt *st = ad_db_stmt(db,
        "UPDATE sessions SET session_date = ?1, workshop = ?2, technician = ?3, vehicle = ?4,"
        " goal = ?5, notes = ?6, recommendations = ?7, updated_at = ?8 WHERE id = ?9", error);
    ok = st != NULL;
    if (ok) {
      bind_fields(st, s, now);
      sqlite3_bind_int64(st, 9, s->id);
      ok = ad_db_step_done(db, st, error, _("saving the session"));
    }
    g_free(now);
    if (ok)
      ok = ad_db_audit(db, "update", "session", s->id, changed, error);
  }
  g_free(changed);
  ad_session_free(old);
  if (!ad_db_end(db, ok, error))
    return FALSE;
  refresh_read_only(db, s);
  return TRUE;
}

static gboolean count_one(AdDb *db, const char *sql, gint64 id, gint64 *out, GError **error)
{
  return ad_db_count(db, sql, id, out, error, _("counting what the session holds"));
}

gboolean ad_session_count_contents(AdDb *db, gint64 id, AdDbCounts *c, GError **error)
{
  memset(c, 0, sizeof *c);
  gint64 exists = 0;
  if (!count_one(db, "SELECT count(*) FROM sessions WHERE id = ?1", id, &exists, error))
    return FALSE;
  if (!exists) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no session %lld."),
                (long long)id);
    return FALSE;
  }
  return count_one(db, "SELECT count(*) FROM calibrations k JOIN cameras c"
                       " ON k.camera_id = c.id WHERE c.session_id = ?1", id, &c->calibrations,
                   error) &&
         count_one(db, "SELECT count(*) FROM trials WHERE session_id = ?1", id, &c->trials,
                   error) &&
         count_one(db, "SELECT count(*) FROM points x JOIN trials t ON x.trial_id = t.id"
                       " WHERE t.session_id = ?1", id, &c->points, error) &&
         count_one(db, "SELECT count(*) FROM analyses a JOIN trials t ON a.trial_id = t.id"
                       " WHERE t.session_id = ?1", id, &c->analyses, error) &&
         count_one(db, "SELECT count(*) FROM reports WHERE session_id = ?1", id, &c->reports,
                   error);
}

gboolean ad_session_delete(AdDb *db, gint64 id, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  AdDbCounts c;
  gboolean ok = ad_session_count_contents(db, id, &c, error);
  if (ok) {
    sqlite3_stmt *st = ad_db_stmt(db, "DELETE FROM sessions WHERE id = ?1", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      ok = ad_db_step_done(db, st, error, _("deleting the session"));
    }
  }
  if (ok) {
    gchar *what = ad_db_counts_describe(&c);
    ok = ad_db_audit(db, "delete", "session", id, *what ? what : NULL, error);
    g_free(what);
  }
  return ad_db_end(db, ok, error);
}

GPtrArray *ad_session_list(AdDb *db, gint64 patient_id, GError **error)
{
  AdPatient *p = ad_patient_get(db, patient_id, error);
  if (!p)
    return NULL;
  ad_patient_free(p);
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT " SESSION_COLUMNS " FROM sessions"
                                    " WHERE patient_id = ?1"
                                    " ORDER BY session_date DESC, id DESC", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, patient_id);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_session_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    g_ptr_array_add(out, session_from_row(st));
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("listing the sessions"));
    g_ptr_array_unref(out);
    out = NULL;
  }
  sqlite3_reset(st);
  return out;
}
