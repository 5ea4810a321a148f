/* ad-session.h — sessions: one visit of a patient to the workshop
 * (DESIGN §1 step 2). A session belongs to one patient and owns its
 * cameras, calibrations, trials, analyses and reports (ad-trial.h …);
 * deleting it deletes them in one transaction.
 */
#ifndef AD_SESSION_H
#define AD_SESSION_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 id;            /* row id; 0 before ad_session_add() */
  gint64 patient_id;    /* owning patient, required */
  gchar *date;          /* "YYYY-MM-DD", not before the patient's birth, not in the future */
  gchar *workshop;      /* free text, may be NULL */
  gchar *technician;    /* free text, may be NULL */
  gchar *vehicle;       /* free text, may be NULL */
  gchar *goal;          /* e.g. "steering with left arm", may be NULL */
  gchar *notes;         /* free text, may be NULL */
  gchar *recommendations; /* the technician's recommendations for the report, may be NULL */
  /* Read-only, filled by the store: */
  gchar *created_at;    /* UTC "YYYY-MM-DDTHH:MM:SSZ" */
  gchar *updated_at;    /* UTC "YYYY-MM-DDTHH:MM:SSZ" */
} AdSession;

typedef enum {
  AD_SESSION_FIELD_NONE = 0,
  AD_SESSION_FIELD_PATIENT,
  AD_SESSION_FIELD_DATE,
  AD_SESSION_FIELD_WORKSHOP,
  AD_SESSION_FIELD_TECHNICIAN,
  AD_SESSION_FIELD_VEHICLE,
  AD_SESSION_FIELD_GOAL,
  AD_SESSION_FIELD_NOTES,
  AD_SESSION_FIELD_RECOMMENDATIONS
} AdSessionField;

AdSession *ad_session_new(void);
AdSession *ad_session_copy(const AdSession *s);
void ad_session_free(AdSession *s); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdSession, ad_session_free)

/* Checks one field without the store (the date against today only). */
gboolean ad_session_validate_field(const AdSession *s, AdSessionField field, GError **error);
gboolean ad_session_validate(const AdSession *s, AdSessionField *bad_field, GError **error);

/* Validates (also: the patient exists and was born on or before the
 * session date) and inserts; sets s->id. Returns the id or 0 with error. */
gint64 ad_session_add(AdDb *db, AdSession *s, GError **error);

/* Replaces the editable fields of row s->id (the patient cannot change). */
gboolean ad_session_update(AdDb *db, AdSession *s, GError **error);

AdSession *ad_session_get(AdDb *db, gint64 id, GError **error);

/* Deletes the session and what it owns, in one transaction. */
gboolean ad_session_delete(AdDb *db, gint64 id, GError **error);

/* What deleting the session would delete too (sessions count is 0). */
gboolean ad_session_count_contents(AdDb *db, gint64 id, AdDbCounts *counts, GError **error);

/* The sessions of a patient, latest date first (then latest id). Returns a
 * new array of AdSession* that frees its elements, or NULL with error
 * (AD_DB_ERROR_NOT_FOUND for an unknown patient). */
GPtrArray *ad_session_list(AdDb *db, gint64 patient_id, GError **error);

G_END_DECLS

#endif
