/* ad-patient-value.c — the AdPatient value in memory: new, copy, free and
 * the validation of each field (the form's messages and the store's
 * checks). Nothing here touches the connection: reading and writing
 * patients is in ad-patient.c.
 */
#include "ad-db-private.h"
#include "ad-patient.h"

#include <string.h>

AdPatient *ad_patient_new(void)
{
  AdPatient *p = g_new0(AdPatient, 1);
  p->sex = AD_SEX_FEMALE;
  return p;
}

AdPatient *ad_patient_copy(const AdPatient *p)
{
  AdPatient *c = g_new(AdPatient, 1);
  *c = *p;
  c->name = g_strdup(p->name);
  c->code = g_strdup(p->code);
  c->birth_date = g_strdup(p->birth_date);
  c->diagnosis = g_strdup(p->diagnosis);
  c->notes = g_strdup(p->notes);
  c->consent_date = g_strdup(p->consent_date);
  c->created_at = g_strdup(p->created_at);
  c->updated_at = g_strdup(p->updated_at);
  c->last_session_date = g_strdup(p->last_session_date);
  return c;
}

void ad_patient_free(AdPatient *p)
{
  if (!p)
    return;
  g_free(p->name);
  g_free(p->code);
  g_free(p->birth_date);
  g_free(p->diagnosis);
  g_free(p->notes);
  g_free(p->consent_date);
  g_free(p->created_at);
  g_free(p->updated_at);
  g_free(p->last_session_date);
  g_free(p);
}

/* ---- validation -------------------------------------------------------- */

gboolean ad_patient_validate_field(const AdPatient *p, AdPatientField field, GError **error)
{
  switch (field) {
  case AD_PATIENT_FIELD_NONE:
    return TRUE;
  case AD_PATIENT_FIELD_NAME:
    return ad_db_check_text(p->name, TRUE, _("Name"), error);
  case AD_PATIENT_FIELD_CODE:
    return ad_db_check_text(p->code, FALSE, _("Record number"), error);
  case AD_PATIENT_FIELD_BIRTH_DATE:
    if (!ad_db_check_date(p->birth_date, TRUE, TRUE, _("Birth date"), error))
      return FALSE;
    if (strcmp(p->birth_date, "1900-01-01") < 0) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Birth date must be in 1900 or later (got %s)."), p->birth_date);
      return FALSE;
    }
    return TRUE;
  case AD_PATIENT_FIELD_SEX:
    if (p->sex == AD_SEX_FEMALE || p->sex == AD_SEX_MALE)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Sex must be F or M."));
    return FALSE;
  case AD_PATIENT_FIELD_MASS:
    return ad_db_check_finite_range(p->mass_kg, AD_PATIENT_MASS_MIN_KG, AD_PATIENT_MASS_MAX_KG,
                                    _("Body mass"), "kg", error);
  case AD_PATIENT_FIELD_HEIGHT:
    return ad_db_check_finite_range(p->height_m, AD_PATIENT_HEIGHT_MIN_M,
                                    AD_PATIENT_HEIGHT_MAX_M, _("Height"), "m", error);
  case AD_PATIENT_FIELD_DOMINANT_SIDE:
    if (p->dominant_side == AD_PATIENT_SIDE_UNSPECIFIED || p->dominant_side == AD_PATIENT_SIDE_LEFT ||
        p->dominant_side == AD_PATIENT_SIDE_RIGHT)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Dominant side must be left or right."));
    return FALSE;
  case AD_PATIENT_FIELD_AFFECTED_SIDE:
    if (p->affected_side >= AD_PATIENT_SIDE_UNSPECIFIED && p->affected_side <= AD_PATIENT_SIDE_NONE)
      return TRUE;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Affected side must be left, right, both or none."));
    return FALSE;
  case AD_PATIENT_FIELD_DIAGNOSIS:
    return ad_db_check_text(p->diagnosis, FALSE, _("Diagnosis"), error);
  case AD_PATIENT_FIELD_NOTES:
    return ad_db_check_text(p->notes, FALSE, _("Notes"), error);
  case AD_PATIENT_FIELD_CONSENT:
    if (p->consent && (!p->consent_date || !*p->consent_date)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Consent date is required when consent is given."));
      return FALSE;
    }
    return ad_db_check_date(p->consent_date, FALSE, TRUE, _("Consent date"), error);
  }
  g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Unknown patient field %d."), field);
  return FALSE;
}

gboolean ad_patient_validate(const AdPatient *p, AdPatientField *bad_field, GError **error)
{
  for (int f = AD_PATIENT_FIELD_NAME; f <= AD_PATIENT_FIELD_CONSENT; f++)
    if (!ad_patient_validate_field(p, (AdPatientField)f, error)) {
      if (bad_field)
        *bad_field = (AdPatientField)f;
      return FALSE;
    }
  if (bad_field)
    *bad_field = AD_PATIENT_FIELD_NONE;
  return TRUE;
}
