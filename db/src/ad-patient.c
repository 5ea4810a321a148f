/* ad-patient.c — the patient aggregate in the store: insert, update,
 * delete (with everything it owns), list and accent-insensitive search.
 * The value itself (new, copy, free, validation) is in ad-patient-value.c.
 * The search key column is kept by this module only (ad_text_fold).
 */
#include "ad-db-private.h"
#include "ad-patient.h"


#define PATIENT_COLUMNS                                                          \
  "p.id, p.name, p.code, p.birth_date, p.sex, p.mass_kg, p.height_m,"            \
  " p.dominant_side, p.affected_side, p.diagnosis, p.notes, p.consent,"          \
  " p.consent_date, p.created_at, p.updated_at,"                                 \
  " p.last_session_date AS last_session"

/* ---- rows -------------------------------------------------------------- */

static gchar *search_key(const AdPatient *p)
{
  gchar *n = ad_text_fold(p->name);
  gchar *c = ad_text_fold(p->code);
  gchar *key = g_strconcat(n, "\n", c, NULL);
  g_free(n);
  g_free(c);
  return key;
}

static AdPatientSide side_from_column(sqlite3_stmt *st, int col)
{
  AdPatientSide s = AD_PATIENT_SIDE_UNSPECIFIED;
  ad_side_from_string((const char *)sqlite3_column_text(st, col), &s);
  return s;
}

static AdPatient *patient_from_row(sqlite3_stmt *st)
{
  AdPatient *p = ad_patient_new();
  p->id = sqlite3_column_int64(st, 0);
  p->name = ad_db_column_text(st, 1);
  p->code = ad_db_column_text(st, 2);
  p->birth_date = ad_db_column_text(st, 3);
  if (!ad_sex_from_string((const char *)sqlite3_column_text(st, 4), &p->sex))
    p->sex = AD_SEX_FEMALE; /* unreachable: CHECK (sex IN ('F', 'M')) */
  p->mass_kg = sqlite3_column_double(st, 5);
  p->height_m = sqlite3_column_double(st, 6);
  p->dominant_side = side_from_column(st, 7);
  p->affected_side = side_from_column(st, 8);
  p->diagnosis = ad_db_column_text(st, 9);
  p->notes = ad_db_column_text(st, 10);
  p->consent = sqlite3_column_int(st, 11) != 0;
  p->consent_date = ad_db_column_text(st, 12);
  p->created_at = ad_db_column_text(st, 13);
  p->updated_at = ad_db_column_text(st, 14);
  p->last_session_date = ad_db_column_text(st, 15);
  return p;
}

/* Binds the editable fields as ?1..?13 (same order in INSERT and UPDATE). */
static void bind_fields(sqlite3_stmt *st, const AdPatient *p, const char *key, const char *now)
{
  ad_db_bind_text(st, 1, p->name);
  ad_db_bind_text(st, 2, p->code && *p->code ? p->code : NULL);
  ad_db_bind_text(st, 3, key);
  ad_db_bind_text(st, 4, p->birth_date);
  ad_db_bind_text(st, 5, ad_sex_to_string(p->sex));
  sqlite3_bind_double(st, 6, p->mass_kg);
  sqlite3_bind_double(st, 7, p->height_m);
  ad_db_bind_text(st, 8, p->dominant_side ? ad_side_to_string(p->dominant_side) : NULL);
  ad_db_bind_text(st, 9, p->affected_side ? ad_side_to_string(p->affected_side) : NULL);
  ad_db_bind_text(st, 10, p->diagnosis);
  ad_db_bind_text(st, 11, p->notes);
  sqlite3_bind_int(st, 12, p->consent ? 1 : 0);
  ad_db_bind_text(st, 13, p->consent_date && *p->consent_date ? p->consent_date : NULL);
  ad_db_bind_text(st, 14, now);
}

static AdPatient *get_row(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT " PATIENT_COLUMNS " FROM patients p WHERE p.id = ?1",
                                error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  AdPatient *p = NULL;
  if (rc == SQLITE_ROW)
    p = patient_from_row(st);
  else if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no patient %lld."),
                (long long)id);
  else
    ad_db_fail(db, error, _("reading the patient"));
  sqlite3_reset(st);
  return p;
}

/* Copies the store-made fields of `from` into `to`. */
static void take_read_only(AdPatient *to, AdPatient *from)
{
  g_free(to->created_at);
  g_free(to->updated_at);
  g_free(to->last_session_date);
  to->created_at = g_steal_pointer(&from->created_at);
  to->updated_at = g_steal_pointer(&from->updated_at);
  to->last_session_date = g_steal_pointer(&from->last_session_date);
}

gint64 ad_patient_add(AdDb *db, AdPatient *p, GError **error)
{
  if (!ad_patient_validate(p, NULL, error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  gchar *key = search_key(p);
  gchar *now = ad_db_now_utc();
  gint64 id = 0;
  sqlite3_stmt *st = ad_db_stmt(db,
      "INSERT INTO patients (name, code, search_key, birth_date, sex, mass_kg, height_m,"
      " dominant_side, affected_side, diagnosis, notes, consent, consent_date,"
      " created_at, updated_at)"
      " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?14)", error);
  gboolean ok = st != NULL;
  if (ok) {
    bind_fields(st, p, key, now);
    ok = ad_db_step_done(db, st, error, _("adding the patient"));
  }
  if (ok) {
    id = sqlite3_last_insert_rowid(db->conn);
    ok = ad_db_audit(db, "insert", "patient", id, NULL, error);
  }
  g_free(key);
  g_free(now);
  if (!ad_db_end(db, ok, error))
    return 0;
  p->id = id;
  AdPatient *stored = get_row(db, id, NULL);
  if (stored) {
    take_read_only(p, stored);
    ad_patient_free(stored);
  }
  return id;
}

/* The columns whose value changes, for the audit log ("mass_kg,notes"). */
static gchar *changed_columns(const AdPatient *a, const AdPatient *b)
{
  GString *c = g_string_new(NULL);
  ad_db_note_change(c, g_strcmp0(a->name, b->name) != 0, "name");
  ad_db_note_change(c, g_strcmp0(a->code, b->code && *b->code ? b->code : NULL) != 0, "code");
  ad_db_note_change(c, g_strcmp0(a->birth_date, b->birth_date) != 0, "birth_date");
  ad_db_note_change(c, a->sex != b->sex, "sex");
  ad_db_note_change(c, a->mass_kg != b->mass_kg, "mass_kg");
  ad_db_note_change(c, a->height_m != b->height_m, "height_m");
  ad_db_note_change(c, a->dominant_side != b->dominant_side, "dominant_side");
  ad_db_note_change(c, a->affected_side != b->affected_side, "affected_side");
  ad_db_note_change(c, g_strcmp0(a->diagnosis, b->diagnosis) != 0, "diagnosis");
  ad_db_note_change(c, g_strcmp0(a->notes, b->notes) != 0, "notes");
  ad_db_note_change(c, a->consent != b->consent, "consent");
  ad_db_note_change(c, g_strcmp0(a->consent_date, b->consent_date && *b->consent_date ? b->consent_date : NULL) != 0,
              "consent_date");
  return g_string_free(c, FALSE);
}

gboolean ad_patient_update(AdDb *db, AdPatient *p, GError **error)
{
  if (!ad_patient_validate(p, NULL, error))
    return FALSE;
  if (!ad_db_begin(db, error))
    return FALSE;
  AdPatient *old = get_row(db, p->id, error);
  gboolean ok = old != NULL;
  if (ok) {
    gchar *changed = changed_columns(old, p);
    if (*changed) {
      gchar *key = search_key(p);
      gchar *now = ad_db_now_utc();
      sqlite3_stmt *st = ad_db_stmt(db,
          "UPDATE patients SET name = ?1, code = ?2, search_key = ?3, birth_date = ?4,"
          " sex = ?5, mass_kg = ?6, height_m = ?7, dominant_side = ?8, affected_side = ?9,"
          " diagnosis = ?10, notes = ?11, consent = ?12, consent_date = ?13, updated_at = ?14"
          " WHERE id = ?15", error);
      ok = st != NULL;
      if (ok) {
        bind_fields(st, p, key, now);
        sqlite3_bind_int64(st, 15, p->id);
        ok = ad_db_step_done(db, st, error, _("saving the patient"));
      }
      if (ok)
        ok = ad_db_audit(db, "update", "patient", p->id, changed, error);
      g_free(key);
      g_free(now);
    }
    g_free(changed);
  }
  ad_patient_free(old);
  if (!ad_db_end(db, ok, error))
    return FALSE;
  AdPatient *stored = get_row(db, p->id, NULL);
  if (stored) {
    take_read_only(p, stored);
    ad_patient_free(stored);
  }
  return TRUE;
}

AdPatient *ad_patient_get(AdDb *db, gint64 id, GError **error)
{
  return get_row(db, id, error);
}

gboolean ad_patient_delete(AdDb *db, gint64 id, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  AdDbCounts c;
  gboolean ok = ad_patient_count_contents(db, id, &c, error);
  if (ok) {
    sqlite3_stmt *st = ad_db_stmt(db, "DELETE FROM patients WHERE id = ?1", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      ok = ad_db_step_done(db, st, error, _("deleting the patient"));
    }
  }
  if (ok) {
    /* The audit keeps what went, in the words of the confirmation. */
    gchar *what = ad_db_counts_describe(&c);
    ok = ad_db_audit(db, "delete", "patient", id, *what ? what : NULL, error);
    g_free(what);
  }
  return ad_db_end(db, ok, error);
}

static gboolean count_one(AdDb *db, const char *sql, gint64 id, gint64 *out, GError **error)
{
  return ad_db_count(db, sql, id, out, error, _("counting what the patient holds"));
}

gboolean ad_patient_count_contents(AdDb *db, gint64 id, AdDbCounts *c, GError **error)
{
  memset(c, 0, sizeof *c);
  gint64 exists = 0;
  if (!count_one(db, "SELECT count(*) FROM patients WHERE id = ?1", id, &exists, error))
    return FALSE;
  if (!exists) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no patient %lld."),
                (long long)id);
    return FALSE;
  }
  return count_one(db, "SELECT count(*) FROM sessions WHERE patient_id = ?1", id, &c->sessions,
                   error) &&
         count_one(db, "SELECT count(*) FROM calibrations k JOIN cameras c ON k.camera_id = c.id"
                       " JOIN sessions s ON c.session_id = s.id WHERE s.patient_id = ?1",
                   id, &c->calibrations, error) &&
         count_one(db, "SELECT count(*) FROM trials t JOIN sessions s ON t.session_id = s.id"
                       " WHERE s.patient_id = ?1", id, &c->trials, error) &&
         count_one(db, "SELECT count(*) FROM points x JOIN trials t ON x.trial_id = t.id"
                       " JOIN sessions s ON t.session_id = s.id WHERE s.patient_id = ?1",
                   id, &c->points, error) &&
         count_one(db, "SELECT count(*) FROM analyses a JOIN trials t ON a.trial_id = t.id"
                       " JOIN sessions s ON t.session_id = s.id WHERE s.patient_id = ?1",
                   id, &c->analyses, error) &&
         count_one(db, "SELECT count(*) FROM reports r JOIN sessions s ON r.session_id = s.id"
                       " WHERE s.patient_id = ?1", id, &c->reports, error);
}

gint64 ad_patient_count(AdDb *db, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT count(*) FROM patients", error);
  if (!st)
    return -1;
  gint64 n = -1;
  if (sqlite3_step(st) == SQLITE_ROW)
    n = sqlite3_column_int64(st, 0);
  else
    ad_db_fail(db, error, _("counting the patients"));
  sqlite3_reset(st);
  return n;
}

/* ---- list and search --------------------------------------------------- */

static const char *order_clause(AdPatientSort sort, gboolean desc)
{
  switch (sort) {
  case AD_PATIENT_SORT_ID:
    return desc ? "p.id DESC" : "p.id";
  case AD_PATIENT_SORT_BIRTH_DATE:
    return desc ? "p.birth_date DESC, p.id DESC" : "p.birth_date, p.id";
  case AD_PATIENT_SORT_LAST_SESSION:
    /* Patients without a session go last either way. */
    return desc ? "p.last_session_date IS NULL, p.last_session_date DESC, p.id DESC"
                : "p.last_session_date IS NULL, p.last_session_date, p.id";
  case AD_PATIENT_SORT_DIAGNOSIS:
    return desc ? "p.diagnosis IS NULL, p.diagnosis COLLATE NOCASE DESC, p.id DESC"
                : "p.diagnosis IS NULL, p.diagnosis COLLATE NOCASE, p.id";
  case AD_PATIENT_SORT_UPDATED:
    return desc ? "p.updated_at DESC, p.id DESC" : "p.updated_at, p.id";
  case AD_PATIENT_SORT_NAME:
  default:
    return desc ? "p.search_key DESC, p.id DESC" : "p.search_key, p.id";
  }
}

#define SEARCH_WORDS 8

GPtrArray *ad_patient_search(AdDb *db, const char *text, AdPatientSort sort, gboolean descending,
                             guint limit, GError **error)
{
  /* One cached statement per ordering; the interned text keeps the cache
   * key alive. */
  gchar *sql = g_strdup_printf(
      "SELECT " PATIENT_COLUMNS " FROM patients p"
      " WHERE (instr(p.search_key, ?1) AND instr(p.search_key, ?2) AND instr(p.search_key, ?3)"
      " AND instr(p.search_key, ?4) AND instr(p.search_key, ?5) AND instr(p.search_key, ?6)"
      " AND instr(p.search_key, ?7) AND instr(p.search_key, ?8)) OR p.id = ?9"
      " ORDER BY %s LIMIT ?10", order_clause(sort, descending));
  sqlite3_stmt *st = ad_db_stmt(db, g_intern_string(sql), error);
  g_free(sql);
  if (!st)
    return NULL;
  gchar *folded = ad_text_fold(text);
  gchar **words = g_strsplit_set(g_strstrip(folded), " \t\n\r", -1);
  int w = 0;
  /* Words beyond the eighth are ignored: eight already single anyone out. */
  for (gchar **q = words; *q && w < SEARCH_WORDS; q++)
    if (**q)
      ad_db_bind_text(st, ++w, *q);
  /* Only punctuation typed ("%", "'"): it matches nobody, not everybody. */
  gchar *typed = g_strstrip(g_strdup(text ? text : ""));
  if (w == 0 && *typed)
    ad_db_bind_text(st, ++w, "\n\n");
  g_free(typed);
  for (int i = w + 1; i <= SEARCH_WORDS; i++)
    ad_db_bind_text(st, i, "");
  /* A number also finds the patient with that id. */
  gchar *trimmed = g_strstrip(g_strdup(text ? text : ""));
  gchar *end = NULL;
  gint64 id = g_ascii_strtoll(trimmed, &end, 10);
  if (*trimmed && g_ascii_isdigit(*trimmed) && *end == '\0' && id > 0)
    sqlite3_bind_int64(st, 9, id);
  else
    sqlite3_bind_null(st, 9);
  g_free(trimmed);
  sqlite3_bind_int64(st, 10, limit ? (gint64)limit : -1);
  g_strfreev(words);
  g_free(folded);

  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_patient_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    g_ptr_array_add(out, patient_from_row(st));
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("searching the patients"));
    g_ptr_array_unref(out);
    out = NULL;
  }
  sqlite3_reset(st);
  return out;
}

GPtrArray *ad_patient_list(AdDb *db, AdPatientSort sort, gboolean descending, guint limit,
                           GError **error)
{
  return ad_patient_search(db, "", sort, descending, limit, error);
}
