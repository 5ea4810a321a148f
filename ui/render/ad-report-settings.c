/* ad-report-settings.c — the options an analysis was run with, in words
 * for the report's reader ("sex: female, right arm, kinematics: smoothed
 * in joint space"), in the report's language. The footer printed the
 * command-line options themselves ("--sex female --side right"), English
 * in an Italian report; the exact options stay in the quality section for
 * whoever re-runs the analysis (ad-report-sections.c). Part of the report
 * model (ad-report-model.h); the options' names and values are those of
 * `armdyn-cli analyse` (app/cli/cmd-analyse.c), as the store keeps them.
 */
#include "config.h"

#include "ad-report-model.h"

#include <glib/gi18n.h>
#include <string.h>

typedef struct {
  const char *value; /* as stored */
  const char *words; /* N_(), or NULL: the value as stored */
} Word;

typedef struct {
  const char *key;
  const char *label; /* N_(), or NULL: the value's words alone */
  gboolean hz;       /* the value is a frequency in Hz */
  Word words[4];
} Setting;

static const Setting settings[] = {
    /* Translators: the body-segment table an analysis used (Dempster, de Leva…) */
    {"--anthropometry", N_("body-segment table"), FALSE,
     {{"dempster", NULL}, {"clauser", NULL}, {"deleva", N_("de Leva")},
      /* Translators: the body-segment table of the paper the method follows */
      {"paper", N_("the paper's Table II")}}},
    /* Translators: the patient's sex as an analysis option: female or male */
    {"--sex", N_("sex"), FALSE, {{"female", N_("female")}, {"male", N_("male")}}},
    {"--side", NULL, FALSE, {{"right", N_("right arm")}, {"left", N_("left arm")}}},
    /* Translators: how the joint angles were computed from the markers */
    {"--kinematics", N_("kinematics"), FALSE,
     {{"raw", N_("marker by marker")},
      {"consistent", N_("consistent segment lengths")},
      {"rts", N_("joint-space smoothing")}}},
    /* Translators: a fixed smoothing frequency follows, e.g. "15 Hz" */
    {"--cutoff", N_("fixed cut-off"), TRUE, {{NULL, NULL}}},
    {"--smoother", NULL, FALSE, {{"spline", N_("smoothing spline")},
                                 {"butterworth", N_("Butterworth filter")}}},
    {"--spline", NULL, FALSE, {{"cubic", N_("cubic spline")}, {"quintic", N_("quintic spline")}}},
    /* Translators: the longest gap in a marker's trajectory filled, a number of frames follows */
    {"--max-gap", N_("longest gap filled (frames)"), FALSE, {{NULL, NULL}}},
    {"--neutral", NULL, FALSE, {{"anatomical", N_("angles from the model's zero")},
                                {"static", N_("angles from the static posture")}}},
    /* Translators: how the shoulder centre was found (acromion, score…) follows */
    {"shoulder-centre", N_("shoulder centre"), FALSE, {{NULL, NULL}}},
};

gchar *ad_report_settings_words(const char *parameters)
{
  GString *s = g_string_new(NULL);
  for (gsize k = 0; k < G_N_ELEMENTS(settings); k++) {
    const Setting *st = &settings[k];
    g_autofree gchar *v = ad_report_parameter(parameters, st->key);
    if (!v || !*v)
      continue;
    const char *words = v;
    for (gsize i = 0; i < G_N_ELEMENTS(st->words) && st->words[i].value; i++)
      if (strcmp(st->words[i].value, v) == 0 && st->words[i].words)
        words = _(st->words[i].words);
    /* Translators: a frequency as typed and its unit, e.g. "15 Hz" */
    g_autofree gchar *value = st->hz ? g_strdup_printf(_("%s Hz"), words) : g_strdup(words);
    /* Translators: an analysis setting and its value, e.g. "sex: female" */
    g_autofree gchar *item = st->label ? g_strdup_printf(_("%s: %s"), _(st->label), value)
                                       : g_strdup(value);
    if (s->len)
      /* Translators: between two settings of an analysis in the footer */
      g_string_append(s, _(", "));
    g_string_append(s, item);
  }
  return g_string_free(s, FALSE);
}
