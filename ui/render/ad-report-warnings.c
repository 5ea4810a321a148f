/* ad-report-warnings.c — the warnings about the static trial that the
 * report's measurement quality and the Results screen give in words
 * (ad-report-model.h): a static trial too short (AD_STATIC_MIN_S), and the
 * lab checks `armdyn-cli analyse` warns of (lab_axes.h), kept by the
 * analysis in its parameters (db ad_analysis_record_from_run). */
#include "config.h"

#include "ad-report-model.h"

#include "ad-report-format.h"

#include "armdyn/analysis.h"
#include "armdyn/lab_axes.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

gchar *ad_report_static_warning(const AdReportTrial *r, const char *name)
{
  const AdTrial *t = r ? r->trial : NULL;
  if (!t || t->kind != AD_TRIAL_STATIC || !(t->frame_rate_hz > 0.0))
    return NULL;
  int frames = r->static_frames > 0 ? r->static_frames : t->frame_count;
  double len_s = frames / t->frame_rate_hz;
  if (len_s >= AD_STATIC_MIN_S)
    return NULL;
  g_autofree gchar *len = ad_report_number(len_s, 2);
  /* Translators: trial name, its length in s (a number already formatted) and frames, then
     the shortest length advised in s (twice) */
  return g_strdup_printf(_("%s: the static trial is %s s long (%d frames), under the %.0f s "
                           "advised: its noise turns the arm's axes, which moves some of the "
                           "abduction moment into shoulder flexion. Record the static posture "
                           "for at least %.0f s."),
                         name, len, frames, AD_STATIC_MIN_S, AD_STATIC_MIN_S);
}

/* The value of the parameters' line "key=…", or NULL (g_free). */
static gchar *record_parameter(const AdAnalysisRecord *a, const char *key)
{
  if (!a || !a->parameters)
    return NULL;
  size_t n = strlen(key);
  g_auto(GStrv) lines = g_strsplit(a->parameters, "\n", -1);
  for (char **l = lines; *l; l++)
    if (strncmp(*l, key, n) == 0 && (*l)[n] == '=')
      return g_strdup(*l + n + 1);
  return NULL;
}

GPtrArray *ad_report_lab_warnings(const AdAnalysisRecord *a, const char *name)
{
  GPtrArray *out = g_ptr_array_new_with_free_func(g_free);
  g_autofree gchar *codes = record_parameter(a, "lab-check-warnings");
  if (!codes)
    return out;
  g_auto(GStrv) code = g_strsplit(codes, ",", -1);
  if (g_strv_contains((const char *const *)code, "arm_not_hanging")) {
    g_autofree gchar *deg_text = record_parameter(a, "lab-check-arm-from-up-deg");
    double deg = deg_text ? g_ascii_strtod(deg_text, NULL) : (double)NAN;
    g_autofree gchar *deg_s = ad_report_number(deg, 0);
    g_autofree gchar *limit = ad_report_number(AD_LAB_HANG_MAX_DEG, 0);
    g_ptr_array_add(out,
                    /* Translators: trial name, the static arm's angle from hanging down
                       and the limit, degrees (numbers already formatted) */
                    g_strdup_printf(_("%s: in the static trial the arm is %s° from hanging "
                                      "down (more than %s°): the lab's axes are probably set "
                                      "wrong. Check \"Lab axis up\" and \"Subject faces\" in "
                                      "the trial's Analysis Settings, then analyse again."),
                                    name, deg_s, limit));
  }
  if (g_strv_contains((const char *const *)code, "medial_contradicts_side"))
    g_ptr_array_add(out,
                    /* Translators: trial name */
                    g_strdup_printf(_("%s: the medial directions of the static trial "
                                      "contradict the analysed side: check the patient's "
                                      "affected side (or, if none, dominant side) and "
                                      "\"Subject faces\" in the trial's Analysis Settings, "
                                      "then analyse again."),
                                    name));
  return out;
}
