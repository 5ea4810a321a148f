/* ad-trial-settings.c — a trial's real-trial settings (see the header):
 * the trial_settings row of schema v7 (v9: neutral, shoulder centre), read
 * with defaults, validated and written in one audited transaction, and
 * applied to the analysis options.
 *
 * Pipeline position: store side of the GUI's trial dialog and Analyse
 * (ad-trial-analyse.c applies them before ad_analysis_run). */
#include "ad-db-private.h"
#include "ad-trial-settings.h"

#include <math.h>

const char *ad_trial_centre_name(AdTrialShoulderCentre c)
{
  return c == AD_TRIAL_CENTRE_ACROMION ? "acromion" : c == AD_TRIAL_CENTRE_SCORE ? "score"
                                                                                 : "protocol";
}

gboolean ad_trial_centre_parse(const char *s, AdTrialShoulderCentre *out)
{
  for (int c = AD_TRIAL_CENTRE_PROTOCOL; c <= AD_TRIAL_CENTRE_SCORE; c++)
    if (g_strcmp0(s, ad_trial_centre_name((AdTrialShoulderCentre)c)) == 0) {
      *out = (AdTrialShoulderCentre)c;
      return TRUE;
    }
  return FALSE;
}

void ad_trial_settings_init(AdTrialSettings *s)
{
  memset(s, 0, sizeof *s);
  s->shoulder = AD_SHOULDER_MOVING;
  s->axes = ad_lab_axes_default();
  s->from_s = s->to_s = NAN;
}

void ad_trial_settings_clear(AdTrialSettings *s)
{
  g_free(s->hand_load_path);
  g_free(s->hand_load_sha256);
  ad_trial_settings_init(s);
}

gboolean ad_trial_settings_is_default(const AdTrialSettings *s)
{
  return s->hand_mass_kg == 0.0 && !s->hand_load_path && s->shoulder == AD_SHOULDER_MOVING &&
         ad_lab_axes_is_default(&s->axes) && isnan(s->from_s) && isnan(s->to_s) &&
         s->neutral == AD_NEUTRAL_ANATOMICAL && s->shoulder_centre == AD_TRIAL_CENTRE_PROTOCOL;
}

static gboolean trial_exists(AdDb *db, gint64 trial_id, GError **error)
{
  gint64 n = 0;
  if (!ad_db_count(db, "SELECT count(*) FROM trials WHERE id = ?1", trial_id, &n, error,
                   _("reading the trial")))
    return FALSE;
  if (n == 0)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no trial %lld."),
                (long long)trial_id);
  return n > 0;
}

static double column_or_nan(sqlite3_stmt *st, int col)
{
  return sqlite3_column_type(st, col) == SQLITE_NULL ? (double)NAN : sqlite3_column_double(st, col);
}

gboolean ad_trial_settings_get(AdDb *db, gint64 trial_id, AdTrialSettings *out, GError **error)
{
  ad_trial_settings_init(out);
  if (!trial_exists(db, trial_id, error))
    return FALSE;
  sqlite3_stmt *st = ad_db_stmt(db,
      "SELECT hand_mass_kg, hand_load_path, hand_load_sha256, shoulder, lab_up, lab_forward,"
      " from_s, to_s, neutral, shoulder_centre FROM trial_settings WHERE trial_id = ?1", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, trial_id);
  int rc = sqlite3_step(st);
  gboolean ok = rc == SQLITE_ROW || rc == SQLITE_DONE;
  if (rc == SQLITE_ROW) {
    out->hand_mass_kg = sqlite3_column_double(st, 0);
    out->hand_load_path = ad_db_column_text(st, 1);
    out->hand_load_sha256 = ad_db_column_text(st, 2);
    /* the schema's CHECKs keep these parseable */
    (void)ad_shoulder_mode_parse((const char *)sqlite3_column_text(st, 3), &out->shoulder);
    (void)ad_axis_dir_parse((const char *)sqlite3_column_text(st, 4), &out->axes.up);
    (void)ad_axis_dir_parse((const char *)sqlite3_column_text(st, 5), &out->axes.forward);
    out->from_s = column_or_nan(st, 6);
    out->to_s = column_or_nan(st, 7);
    out->neutral = g_strcmp0((const char *)sqlite3_column_text(st, 8), "static") == 0
                       ? AD_NEUTRAL_STATIC
                       : AD_NEUTRAL_ANATOMICAL;
    (void)ad_trial_centre_parse((const char *)sqlite3_column_text(st, 9), &out->shoulder_centre);
  } else if (!ok) {
    ad_db_fail(db, error, _("reading the trial's settings"));
  }
  sqlite3_reset(st);
  return ok;
}

static gboolean validate(const AdTrialSettings *s, GError **error)
{
  const char *why = NULL;
  if (!(s->hand_mass_kg >= 0.0 && s->hand_mass_kg <= 50.0))
    why = _("The mass held in the hand must be between 0 and 50 kg.");
  else if ((int)s->axes.up / 2 == (int)s->axes.forward / 2)
    why = _("The lab's up and forward axes must be two different axes.");
  else if (isinf(s->from_s) || isinf(s->to_s) ||
           (!isnan(s->from_s) && !isnan(s->to_s) && !(s->from_s < s->to_s)))
    why = _("The time window must end after it starts.");
  else if ((s->neutral != AD_NEUTRAL_ANATOMICAL && s->neutral != AD_NEUTRAL_STATIC) ||
           s->shoulder_centre < AD_TRIAL_CENTRE_PROTOCOL ||
           s->shoulder_centre > AD_TRIAL_CENTRE_SCORE)
    why = _("The angles' zero or the shoulder centre's method is unknown.");
  else if (s->hand_load_path && !*s->hand_load_path)
    why = _("The hand-load file name is empty.");
  if (why)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s", why);
  return why == NULL;
}

gboolean ad_trial_settings_set(AdDb *db, gint64 trial_id, const AdTrialSettings *s,
                               GError **error)
{
  if (!validate(s, error))
    return FALSE;
  if (!ad_db_begin(db, error))
    return FALSE;
  gboolean ok = trial_exists(db, trial_id, error);
  sqlite3_stmt *st = ok ? ad_db_stmt(db,
      "INSERT OR REPLACE INTO trial_settings (trial_id, hand_mass_kg, hand_load_path,"
      " hand_load_sha256, shoulder, lab_up, lab_forward, from_s, to_s, neutral,"
      " shoulder_centre) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)", error) : NULL;
  ok = st != NULL;
  if (ok) {
    sqlite3_bind_int64(st, 1, trial_id);
    sqlite3_bind_double(st, 2, s->hand_mass_kg);
    ad_db_bind_text(st, 3, s->hand_load_path);
    ad_db_bind_text(st, 4, s->hand_load_path ? s->hand_load_sha256 : NULL);
    ad_db_bind_text(st, 5, ad_shoulder_mode_name(s->shoulder));
    ad_db_bind_text(st, 6, ad_axis_dir_name(s->axes.up));
    ad_db_bind_text(st, 7, ad_axis_dir_name(s->axes.forward));
    ad_db_bind_double_or_null(st, 8, s->from_s);
    ad_db_bind_double_or_null(st, 9, s->to_s);
    ad_db_bind_text(st, 10, s->neutral == AD_NEUTRAL_STATIC ? "static" : "anatomical");
    ad_db_bind_text(st, 11, ad_trial_centre_name(s->shoulder_centre));
    ok = ad_db_step_done(db, st, error, _("saving the trial's settings"));
  }
  if (ok)
    ok = ad_db_audit(db, "update", "trial", trial_id, "settings", error);
  return ad_db_end(db, ok, error);
}

gboolean ad_trial_settings_apply(const AdTrialSettings *s, AdAnalysisOptions *o,
                                 AdHandLoad **load, GError **error)
{
  *load = NULL;
  o->hand_load.mass_kg = s->hand_mass_kg;
  o->shoulder = s->shoulder;
  o->axes = s->axes;
  o->from_s = isnan(s->from_s) ? -(double)INFINITY : s->from_s;
  o->to_s = isnan(s->to_s) ? (double)INFINITY : s->to_s;
  o->hand_series = NULL;
  o->neutral = s->neutral;
  if (s->shoulder_centre == AD_TRIAL_CENTRE_ACROMION)
    o->protocol.shoulder_method = AD_SHOULDER_CENTRE_ACROMION;
  else if (s->shoulder_centre == AD_TRIAL_CENTRE_SCORE)
    o->protocol.shoulder_method = AD_SHOULDER_CENTRE_SCORE;
  if (!s->hand_load_path)
    return TRUE;
  AdError err;
  ad_error_clear(&err);
  if (ad_hand_load_read(load, s->hand_load_path, &err) != AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s", err.message);
    return FALSE;
  }
  o->hand_series = *load;
  return TRUE;
}

gchar *ad_trial_settings_describe(const AdTrialSettings *s)
{
  GString *g = g_string_new(NULL);
  g_string_append_printf(g, "--shoulder=%s\n--up=%s\n--forward=%s\n",
                         ad_shoulder_mode_name(s->shoulder), ad_axis_dir_name(s->axes.up),
                         ad_axis_dir_name(s->axes.forward));
  if (s->hand_mass_kg > 0.0)
    ad_db_append_c(g, "--hand-mass=%.17g\n", s->hand_mass_kg);
  if (s->hand_load_path)
    g_string_append_printf(g, "--hand-load=%s\n", s->hand_load_path);
  if (!isnan(s->from_s))
    ad_db_append_c(g, "--from=%.17g\n", s->from_s);
  if (!isnan(s->to_s))
    ad_db_append_c(g, "--to=%.17g\n", s->to_s);
  if (s->neutral == AD_NEUTRAL_STATIC)
    g_string_append(g, "--neutral=static\n");
  if (s->shoulder_centre != AD_TRIAL_CENTRE_PROTOCOL)
    g_string_append_printf(g, "shoulder-centre=%s\n", ad_trial_centre_name(s->shoulder_centre));
  return g_string_free(g, FALSE);
}
