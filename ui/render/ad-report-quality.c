/* ad-report-quality.c — the counts and words about a trial's measurement
 * quality in the report's material (ad-report-model.h): the calibration's
 * verdict, the smoothing and options in words, frames without a result or
 * near-singular, and the points by source. Worked out once when the
 * material is gathered (ad-report-model.c), so that the sections only
 * format them.
 */
#include "config.h"

#include "ad-report-model-private.h"

#include "ad-point-views.h"
#include "ad-report-format.h"

#include "armdyn/analysis.h"
#include "armdyn/invdyn.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

AdReportVerdict ad_report_calibration_verdict(double error_3d_mm)
{
  if (!isfinite(error_3d_mm))
    return AD_REPORT_VERDICT_UNKNOWN;
  if (error_3d_mm <= AD_REPORT_CALIB_GOOD_MM)
    return AD_REPORT_VERDICT_GOOD;
  if (error_3d_mm <= AD_REPORT_CALIB_ACCEPTABLE_MM)
    return AD_REPORT_VERDICT_ACCEPTABLE;
  return AD_REPORT_VERDICT_RECALIBRATE;
}

const AdSeries *ad_report_find_series(const AdAnalysisRecord *a, const char *name)
{
  if (!a)
    return NULL;
  for (guint i = 0; i < a->series->len; i++) {
    const AdSeries *s = a->series->pdata[i];
    if (g_strcmp0(s->name, name) == 0)
      return s;
  }
  return NULL;
}

/* The value of option `key` in an analysis' "key=value" lines, or NULL;
 * a flag without a value gives "". */
gchar *ad_report_parameter(const char *parameters, const char *key)
{
  if (!parameters)
    return NULL;
  g_auto(GStrv) lines = g_strsplit(parameters, "\n", -1);
  size_t n = strlen(key);
  for (char **l = lines; *l; l++) {
    if (strncmp(*l, key, n) == 0 && ((*l)[n] == '=' || (*l)[n] == '\0'))
      return g_strdup((*l)[n] == '=' ? *l + n + 1 : "");
  }
  return NULL;
}

/* The largest distance (m) of the stored shoulder centre from its first
 * position, NAN when the analysis holds no shoulder path. */
static double shoulder_excursion_m(const AdAnalysisRecord *a)
{
  const AdSeries *c[3] = {ad_report_find_series(a, "shoulder_x"),
                          ad_report_find_series(a, "shoulder_y"),
                          ad_report_find_series(a, "shoulder_z")};
  if (!c[0] || !c[1] || !c[2])
    return NAN;
  gsize n = MIN(c[0]->n_samples, MIN(c[1]->n_samples, c[2]->n_samples));
  double first[3] = {NAN, NAN, NAN}, worst = NAN;
  for (gsize i = 0; i < n; i++) {
    double p[3] = {c[0]->samples[i], c[1]->samples[i], c[2]->samples[i]};
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
      continue;
    if (!isfinite(first[0]))
      memcpy(first, p, sizeof first), worst = 0;
    worst = fmax(worst, sqrt((p[0] - first[0]) * (p[0] - first[0]) +
                             (p[1] - first[1]) * (p[1] - first[1]) +
                             (p[2] - first[2]) * (p[2] - first[2])));
  }
  return worst;
}

/* The shoulder model the numbers came from. The options say what was
 * asked (the window stores --shoulder=moving, the command line's default
 * too); the stored shoulder path says what was used: a dynamic trial that
 * does not follow the shoulder's marker (the demo's, digitised without
 * SHO) keeps the paper's fixed centre, as `analyse` prints. */
static void describe_shoulder(AdReportTrial *t, const char *params)
{
  double moved = shoulder_excursion_m(t->analysis);
  if (!isfinite(moved))
    return;
  g_autofree gchar *asked = ad_report_parameter(params, "--shoulder");
  gboolean fixed = !(moved > 1e-9);
  g_autofree gchar *mm = ad_report_number(1000 * moved, 1);
  t->shoulder =
      !fixed ? g_strdup_printf(
                   /* Translators: the shoulder model of an analysis; %s mm is how far the
                    * shoulder centre moved from where it was at the trial's first frame */
                   _("shoulder: moving with its marker, up to %s mm from where it was at the "
                     "trial's start"),
                   mm)
      : g_strcmp0(asked, "fixed") == 0
          ? g_strdup(_("shoulder: fixed at its centre in the static trial (the paper's model, "
                       "as asked)"))
          : g_strdup(_("shoulder: fixed at its centre in the static trial (the paper's model), "
                       "not moving as asked: the dynamic trial does not follow the shoulder's "
                       "marker"));
}

/* The smoothing in words and the options that change the numbers, from
 * the options the analysis was run with (cli-db-store.c keeps them). */
void ad_report_describe_options(AdReportTrial *t)
{
  const char *params = t->analysis->parameters;
  g_autofree gchar *cutoff = ad_report_parameter(params, "--cutoff");
  g_autofree gchar *smoother = ad_report_parameter(params, "--smoother");
  g_autofree gchar *spline = ad_report_parameter(params, "--spline");
  g_autofree gchar *kinematics = ad_report_parameter(params, "--kinematics");
  if (g_strcmp0(kinematics, "rts") == 0) {
    /* The joint-space smoother: no spline or filter on the markers. */
    t->smoothing = cutoff && *cutoff
                       /* Translators: %s is a frequency as typed, e.g. "6" */
                       ? g_strdup_printf(_("fixed cut-off at %s Hz, joint-space Kalman smoother"),
                                         cutoff)
                       : g_strdup(_("joint-space Kalman smoother, cut-offs chosen "
                                    "automatically from the data"));
  } else if (cutoff && *cutoff) {
    gboolean bw = g_strcmp0(smoother, "butterworth") == 0;
    t->smoothing = g_strdup_printf(
        bw ? _("fixed cut-off at %s Hz, zero-lag Butterworth filter")
           /* Translators: %s is a frequency as typed, e.g. "15" */
           : _("fixed cut-off at %s Hz, smoothing spline"),
        cutoff);
  } else {
    t->smoothing = g_strdup(g_strcmp0(spline, "cubic") == 0
                                ? _("cubic spline, cut-off chosen automatically from the data")
                                : _("quintic spline, cut-off chosen automatically from the data"));
  }
  g_autofree gchar *effective = ad_report_parameter(params, "cutoff-effective-hz");
  double lo, hi;
  char *end;
  if (effective && (lo = g_ascii_strtod(effective, &end), end != effective) &&
      (hi = g_ascii_strtod(end, NULL), isfinite(lo) && isfinite(hi))) {
    g_autofree gchar *l = ad_report_number(lo, 1), *h = ad_report_number(hi, 1);
    /* The joint-space smoother's are one per joint coordinate, the lowest
     * that of a joint that hardly moved (0.2 Hz, its search's floor): "the
     * effective cut-off 0.2 Hz" read as the whole movement smoothed so. */
    gchar *s = g_strcmp0(kinematics, "rts") == 0
                   /* Translators: the smoothing in words, then the range of the
                    * joint-space smoother's cut-offs, one per joint coordinate, Hz */
                   ? g_strdup_printf(_("%s (equivalent cut-off of each joint coordinate "
                                       "between %s and %s Hz)"),
                                     t->smoothing, l, h)
                   /* Translators: the smoothing in words, then the range of the
                    * effective cut-off frequencies, Hz */
                   : g_strdup_printf(_("%s (effective cut-off %s–%s Hz)"), t->smoothing, l, h);
    g_free(t->smoothing);
    t->smoothing = s;
  }
  static const char *const keys[] = {"--anthropometry", "--kinematics", "--sex", "--side",
                                     "--cutoff", "--smoother", "--spline", "--max-gap",
                                     "--neutral", "shoulder-centre"};
  GString *s = g_string_new(NULL);
  for (size_t k = 0; k < G_N_ELEMENTS(keys); k++) {
    g_autofree gchar *v = ad_report_parameter(params, keys[k]);
    if (!v)
      continue;
    g_string_append_printf(s, "%s%s%s%s", s->len ? " " : "", keys[k], *v ? " " : "", v);
  }
  t->options = g_string_free(s, FALSE);
  t->settings = ad_report_settings_words(params);
  describe_shoulder(t, params);
}

/* Frames without a result and frames flagged near-singular, from the
 * analysis' series (excluded frames are NAN in every torque). */
void ad_report_count_frames(AdReportTrial *t)
{
  const AdSeries *torque = ad_report_find_series(t->analysis, "T10x1");
  const AdSeries *rcond = ad_report_find_series(t->analysis, "rcond");
  const AdSeries *flag = ad_report_find_series(t->analysis, "near_singular");
  if (!torque && t->analysis->series->len > 0)
    torque = t->analysis->series->pdata[0];
  if (!torque)
    return;
  t->frames = (int)torque->n_samples;
  for (gsize i = 0; i < torque->n_samples; i++) {
    gboolean valid = isfinite(torque->samples[i]);
    if (!valid)
      t->excluded++;
    if (flag && i < flag->n_samples)
      t->near_singular += flag->samples[i] > 0.5;
    else if (valid && rcond && i < rcond->n_samples && isfinite(rcond->samples[i]))
      /* The stricter of the two solvers' bars (invdyn.h). */
      t->near_singular += rcond->samples[i] < AD_INVDYN_RCOND_MIN_FAST;
  }
}

gboolean ad_report_count_points(AdDb *db, AdReportTrial *t, const GPtrArray *cameras,
                                GError **error)
{
  g_autoptr(AdMarkerProtocol) protocol =
      t->trial->protocol_id ? ad_marker_protocol_get(db, t->trial->protocol_id, error)
                            : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!protocol)
    return FALSE;
  for (guint i = 0; i < protocol->markers->len; i++) {
    const AdProtocolMarker *mk = &g_array_index(protocol->markers, AdProtocolMarker, i);
    if (t->trial->kind == AD_TRIAL_STATIC || mk->dynamic)
      t->n_markers++;
  }
  AdReportPointCounts *c = &t->points;
  for (guint k = 0; k < cameras->len; k++) {
    const AdReportCamera *cam = cameras->pdata[k];
    g_autoptr(GArray) pts = ad_points_get(db, t->trial->id, cam->camera->id, error);
    if (!pts)
      return FALSE;
    for (guint i = 0; i < pts->len; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      if (p->occluded)
        c->occluded++;
      else if (p->source == AD_POINT_MANUAL)
        c->manual++;
      else if (p->source == AD_POINT_TRACKED)
        c->tracked++;
      else
        c->predicted++;
    }
  }
  /* static trial (issue 9): the fewest frames of two views over the markers digitised at
   * all (as the static trial's average counts them, static_trial.c) */
  if (t->trial->kind == AD_TRIAL_STATIC) {
    guint nm = protocol->markers->len;
    g_autofree gint64 *ids = g_new(gint64, cameras->len + 1);
    for (guint k = 0; k < cameras->len; k++)
      ids[k] = ((const AdReportCamera *)cameras->pdata[k])->camera->id;
    g_autofree int *two = g_new(int, nm + 1);
    g_autofree gboolean *any = g_new(gboolean, nm + 1);
    if (!ad_point_views_count(db, t->trial->id, ids, cameras->len, protocol,
                              t->trial->frame_count, two, any, error))
      return FALSE;
    for (guint m = 0; m < nm; m++)
      if (any[m] && (t->static_frames == 0 || two[m] < t->static_frames))
        t->static_frames = two[m];
  }
  c->expected = (gint64)t->trial->frame_count * t->n_markers * (gint64)cameras->len;
  gint64 have = c->manual + c->tracked + c->predicted + c->occluded;
  c->missing = c->expected > have ? c->expected - have : 0;
  return TRUE;
}
