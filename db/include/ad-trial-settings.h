/* ad-trial-settings.h — a trial's settings for real marker trials (issue
 * 10, schema v7): the mass held in the hand, a measured hand-load file,
 * the moving or fixed shoulder, the lab's axes and a time window; what the
 * GUI's trial dialog edits and its Analyse applies (ad-trial-analyse.h).
 * A trial without stored settings has the defaults. */
#ifndef AD_TRIAL_SETTINGS_H
#define AD_TRIAL_SETTINGS_H

#include "ad-db.h"

#include "armdyn/analysis.h"

/* Where the shoulder centre comes from (schema v9): as the trial's
 * protocol says (its shoulder_method), or the acromion marker, or SCoRE
 * from the dynamic trial (core shoulder_centre.h). */
typedef enum {
  AD_TRIAL_CENTRE_PROTOCOL = 0,
  AD_TRIAL_CENTRE_ACROMION,
  AD_TRIAL_CENTRE_SCORE
} AdTrialShoulderCentre;

/* "protocol", "acromion", "score"; parse: FALSE for another word. */
const char *ad_trial_centre_name(AdTrialShoulderCentre c);
gboolean ad_trial_centre_parse(const char *s, AdTrialShoulderCentre *out);

typedef struct {
  double hand_mass_kg;      /* kg, 0 … 50 (0 = nothing held) */
  gchar *hand_load_path;    /* a hand-load CSV (hand_load.h) or NULL */
  gchar *hand_load_sha256;  /* its digest when chosen, or NULL */
  AdShoulderMode shoulder;  /* default moving */
  AdLabAxes axes;           /* default +z up, +x forward */
  double from_s, to_s;      /* s; NAN = the trial's start / end */
  AdNeutral neutral;        /* schema v9: default anatomical (`--neutral`) */
  AdTrialShoulderCentre shoulder_centre; /* schema v9: default as the protocol says */
} AdTrialSettings;

/* The defaults (no load, moving shoulder, +z/+x, the whole trial). */
void ad_trial_settings_init(AdTrialSettings *s);
/* Frees the strings and resets to the defaults. */
void ad_trial_settings_clear(AdTrialSettings *s);
/* 1 when s holds the defaults. */
gboolean ad_trial_settings_is_default(const AdTrialSettings *s);

/* The trial's settings (the defaults when none are stored); FALSE with
 * error (NOT_FOUND for an unknown trial). out is initialised either way. */
gboolean ad_trial_settings_get(AdDb *db, gint64 trial_id, AdTrialSettings *out, GError **error);

/* Stores the trial's settings (audited as an update of the trial, detail
 * "settings"). INVALID for a mass outside 0–50 kg, parallel axes, an
 * empty window or a non-finite number; NOT_FOUND for an unknown trial. */
gboolean ad_trial_settings_set(AdDb *db, gint64 trial_id, const AdTrialSettings *s,
                               GError **error);

/* Puts s into o (hand mass, shoulder, axes, window, neutral; the shoulder
 * centre's method into o->protocol, so set the protocol first) and reads the load
 * file into *load (NULL when none; ad_hand_load_free), setting
 * o->hand_series. FALSE with error naming the file and line. */
gboolean ad_trial_settings_apply(const AdTrialSettings *s, AdAnalysisOptions *o,
                                 AdHandLoad **load, GError **error);

/* The settings as an analysis's parameter lines, the CLI's options:
 * "--shoulder=moving\n--up=+z\n--forward=+x\n" and, when set,
 * "--hand-mass=…", "--hand-load=…", "--from=…", "--to=…", "--neutral=static",
 * "shoulder-centre=acromion|score" (g_free). */
gchar *ad_trial_settings_describe(const AdTrialSettings *s);

#endif
