/* ad-patient.h — patients: who is measured (DESIGN §1 step 1).
 *
 * The patient aggregate: identity, birth date, sex, body mass, height,
 * dominant and affected side, diagnosis, notes, consent. A patient owns its
 * sessions (ad-session.h); deleting a patient deletes them with it, in one
 * transaction. Text is stored exactly as given (any valid UTF-8, no length
 * limit below 1 MB). Every change is written to the audit log.
 */
#ifndef AD_PATIENT_H
#define AD_PATIENT_H

#include "ad-db.h"

#include "armdyn/anthropometry.h"

G_BEGIN_DECLS

/* AdSex (AD_SEX_MALE, AD_SEX_FEMALE) is the core's, so that a patient's
 * sex goes to the anthropometry as it is. */

/* "F" or "M" (the CLI's and the file's letters). */
const char *ad_sex_to_string(AdSex sex);
/* Parses "F"/"M" (case-insensitive); FALSE for anything else. */
gboolean ad_sex_from_string(const char *text, AdSex *sex);

typedef enum {
  AD_PATIENT_SIDE_UNSPECIFIED = 0, /* not recorded (NULL in the file) */
  AD_PATIENT_SIDE_LEFT,
  AD_PATIENT_SIDE_RIGHT,
  AD_PATIENT_SIDE_BOTH, /* affected side only */
  AD_PATIENT_SIDE_NONE  /* affected side only: no impaired side */
} AdPatientSide;

/* "left", "right", "both", "none", or "" for unspecified. Never NULL. */
const char *ad_side_to_string(AdPatientSide side);
/* Parses the strings above (case-insensitive; "" and NULL give
 * AD_PATIENT_SIDE_UNSPECIFIED). Returns FALSE for anything else. */
gboolean ad_side_from_string(const char *text, AdPatientSide *side);

/* Limits of the validation (the UI shows them in its messages). */
#define AD_PATIENT_MASS_MIN_KG 20.0
#define AD_PATIENT_MASS_MAX_KG 250.0
#define AD_PATIENT_HEIGHT_MIN_M 0.50
#define AD_PATIENT_HEIGHT_MAX_M 2.50
#define AD_TEXT_MAX_BYTES (1024 * 1024)

typedef struct {
  gint64 id;           /* row id; 0 before ad_patient_add() */
  gchar *name;         /* full name as given, UTF-8, required */
  gchar *code;         /* workshop's own record number, may be NULL */
  gchar *birth_date;   /* ISO 8601 "YYYY-MM-DD", not in the future, required */
  AdSex sex;           /* required */
  double mass_kg;      /* body mass, kg, AD_PATIENT_MASS_MIN_KG..MAX */
  double height_m;     /* standing height, m, AD_PATIENT_HEIGHT_MIN_M..MAX */
  AdPatientSide dominant_side; /* LEFT, RIGHT or UNSPECIFIED */
  AdPatientSide affected_side; /* LEFT, RIGHT, BOTH, NONE or UNSPECIFIED */
  gchar *diagnosis;    /* free text, may be NULL */
  gchar *notes;        /* free text, may be NULL */
  gboolean consent;    /* informed consent to store and use the data */
  gchar *consent_date; /* "YYYY-MM-DD" or NULL; required when consent is TRUE */
  /* Read-only, filled by the store: */
  gchar *created_at;   /* UTC "YYYY-MM-DDTHH:MM:SSZ" */
  gchar *updated_at;   /* UTC "YYYY-MM-DDTHH:MM:SSZ" */
  gchar *last_session_date; /* date of the latest session, NULL when none */
} AdPatient;

/* Fields, for validation errors that the UI shows beside the field. */
typedef enum {
  AD_PATIENT_FIELD_NONE = 0,
  AD_PATIENT_FIELD_NAME,
  AD_PATIENT_FIELD_CODE,
  AD_PATIENT_FIELD_BIRTH_DATE,
  AD_PATIENT_FIELD_SEX,
  AD_PATIENT_FIELD_MASS,
  AD_PATIENT_FIELD_HEIGHT,
  AD_PATIENT_FIELD_DOMINANT_SIDE,
  AD_PATIENT_FIELD_AFFECTED_SIDE,
  AD_PATIENT_FIELD_DIAGNOSIS,
  AD_PATIENT_FIELD_NOTES,
  AD_PATIENT_FIELD_CONSENT
} AdPatientField;

/* A zeroed patient (AD_SEX_FEMALE, sides unspecified). Free with ad_patient_free. */
AdPatient *ad_patient_new(void);
AdPatient *ad_patient_copy(const AdPatient *p);
void ad_patient_free(AdPatient *p); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdPatient, ad_patient_free)

/* Checks one field (AD_DB_ERROR_INVALID with a sentence naming the field,
 * e.g. "Body mass must be between 20 and 250 kg."), so a form can check
 * each field as it is typed. Dates are compared with today's local date. */
gboolean ad_patient_validate_field(const AdPatient *p, AdPatientField field, GError **error);

/* Checks every field; on failure `bad_field` (may be NULL) receives the
 * first field in error. */
gboolean ad_patient_validate(const AdPatient *p, AdPatientField *bad_field, GError **error);

/* Validates and inserts p; sets p->id and the read-only fields. Returns
 * the new id, or 0 with error (AD_DB_ERROR_INVALID, …). */
gint64 ad_patient_add(AdDb *db, AdPatient *p, GError **error);

/* Validates and replaces every editable field of the row p->id
 * (AD_DB_ERROR_NOT_FOUND when it does not exist); refreshes p's read-only
 * fields. */
gboolean ad_patient_update(AdDb *db, AdPatient *p, GError **error);

/* The patient `id`, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdPatient *ad_patient_get(AdDb *db, gint64 id, GError **error);

/* Deletes the patient and everything it owns (sessions, trials, points…)
 * in one transaction. */
gboolean ad_patient_delete(AdDb *db, gint64 id, GError **error);

/* What deleting the patient would delete too (for "2 sessions, 7 trials"). */
gboolean ad_patient_count_contents(AdDb *db, gint64 id, AdDbCounts *counts, GError **error);

/* Number of patients in the store, or -1 with error. */
gint64 ad_patient_count(AdDb *db, GError **error);

typedef enum {
  AD_PATIENT_SORT_NAME = 0,    /* folded name (accent/case-insensitive), then id */
  AD_PATIENT_SORT_ID,
  AD_PATIENT_SORT_BIRTH_DATE,
  AD_PATIENT_SORT_LAST_SESSION, /* patients without sessions last */
  AD_PATIENT_SORT_DIAGNOSIS,
  AD_PATIENT_SORT_UPDATED
} AdPatientSort;

/* Every patient, sorted; `descending` reverses the order. `limit` 0 means
 * no limit. Returns a new array of AdPatient* that frees its elements
 * (g_ptr_array_unref), or NULL with error. */
GPtrArray *ad_patient_list(AdDb *db, AdPatientSort sort, gboolean descending, guint limit,
                           GError **error);

/* Patients whose name or record number contains every word of `text`,
 * ignoring case and accents ("jose" finds "José", "MULLER" finds
 * "Müller"), or whose id equals `text` when it is a number. Empty text
 * lists everyone. Same ordering and result as ad_patient_list(). */
GPtrArray *ad_patient_search(AdDb *db, const char *text, AdPatientSort sort, gboolean descending,
                             guint limit, GError **error);

/* The search key of a text: Unicode-decomposed, combining marks removed,
 * a few letters without decomposition mapped (ø→o, ł→l, æ→ae, ß→ss…),
 * case-folded. This is what the store keeps beside each name. g_free it. */
gchar *ad_text_fold(const char *text);

G_END_DECLS

#endif
