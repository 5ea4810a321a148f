/* ad-report-norms.c — % of norm and car controls for the report, through
 * the core metrics (ad-report-norms.h). The subject model is read back
 * from the analysis' "model=" parameter line (app/cli/cli-db-store.c
 * writes it: 3 × (mass, a, b, Jxx, Jyy, Jzz), alpha, gravity xyz,
 * shoulder centre xyz in the analysis frame, the same in the lab frame); the capacity is what the stored
 * clinical moments show the patient produced.
 */
#include "config.h"

#include "ad-report-norms.h"

#include "ad-report-control-band.h"

#include "ad-report-format.h"

#include "armdyn/controls.h"
#include "armdyn/metrics.h"
#include "armdyn/norms.h"
#include "armdyn/workspace.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

static const char *const moment_series[AD_N_MOMENTS] = {
    "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
    "elbow_flexion_moment",    "elbow_pronation_moment",    "wrist_flexion_moment",
    "wrist_radial_dev_moment"};

const char *ad_report_moment_label(int k)
{
  static const char *const labels[AD_N_MOMENTS] = {
      NC_("report", "shoulder flexion"), NC_("report", "shoulder abduction"), NC_("report", "shoulder internal rotation"),
      NC_("report", "elbow flexion"),    NC_("report", "forearm pronation"),  NC_("report", "wrist flexion"),
      NC_("report", "wrist radial deviation")};
  return k >= 0 && k < AD_N_MOMENTS ? g_dpgettext2(NULL, "report", labels[k]) : "—";
}

/* The data folder (see the header). */
static gchar *data_path(const char *relative)
{
  const char *env = g_getenv("ARMDYN_DATA_DIR");
  const char *dirs[] = {env, PKGDATADIR, SOURCE_DATADIR};
  for (size_t i = 0; i < G_N_ELEMENTS(dirs); i++) {
    if (!dirs[i] || !*dirs[i])
      continue;
    gchar *p = g_build_filename(dirs[i], relative, NULL);
    if (g_file_test(p, G_FILE_TEST_EXISTS))
      return p;
    g_free(p);
  }
  return NULL;
}

/* The norms, read once per process (the files do not change under us). */
static const AdNormTable *norms(void)
{
  static gsize once = 0;
  static AdNormTable *table = NULL;
  if (g_once_init_enter(&once)) {
    g_autofree gchar *dir = data_path("norms");
    if (dir && ad_norms_read(&table, dir, NULL) != AD_OK)
      table = NULL;
    g_once_init_leave(&once, 1);
  }
  return table;
}

void ad_report_norm_for_peak(AdReportNorm *out, const char *peak_name, double value, AdSex sex,
                             int age_years)
{
  memset(out, 0, sizeof *out);
  out->percent = NAN;
  out->mean_Nm = NAN;
  out->sd_Nm = NAN;
  g_autofree gchar *key = ad_report_peak_key(peak_name);
  const char *name = key;
  int k = -1;
  for (int i = 0; i < AD_N_MOMENTS; i++)
    if (strcmp(name, moment_series[i]) == 0)
      k = i;
  if (k < 0) {
    out->reason = g_str_has_prefix(name, "T")
                      ? _("a torque component: see the moment of the same joint")
                      : C_("report", "not a strength");
    return;
  }
  const AdNormTable *t = norms();
  if (!t) {
    out->reason = _("the table of norms is not installed");
    return;
  }
  AdNormValue nv;
  ad_norms_lookup(&nv, t, k, value >= 0 ? +1 : -1, sex, age_years >= 0 ? age_years : (double)NAN);
  if (!nv.found) {
    out->reason = C_("report", "no published norm");
    return;
  }
  out->found = TRUE;
  out->mean_Nm = nv.mean_Nm;
  out->sd_Nm = nv.sd_Nm;
  out->percent = ad_norms_percent(value, &nv);
  g_strlcpy(out->source, nv.source, sizeof out->source);
  /* A noise-level peak's % is no measurement ("0 % of norm" read as no
   * strength at all), and its sign does not say the direction. */
  out->below_floor = !(fabs(value) >= ad_control_default_options().min_demand_Nm);
  if (out->below_floor)
    out->percent = NAN;
}

const char *ad_report_floor_text(void)
{
  /* Translators: instead of a % of norm for a peak moment under 0.05 N·m
   * (noise level) */
  return _("below the measurable floor");
}

gboolean ad_report_norm_band(const AdReportNorm *n, double peak, double *lo, double *hi,
                             gboolean *has_sd)
{
  gboolean sd = n->found && isfinite(n->sd_Nm) && n->sd_Nm > 0;
  if (has_sd)
    *has_sd = sd;
  if (!n->found || !isfinite(n->mean_Nm) || !isfinite(peak) ||
      !(fabs(peak) >= ad_control_default_options().min_demand_Nm))
    return FALSE;
  double half = sd ? n->sd_Nm : 0.015 * n->mean_Nm, sign = peak < 0 ? -1 : 1;
  *lo = sign * n->mean_Nm - half;
  *hi = sign * n->mean_Nm + half;
  return TRUE;
}

gchar *ad_report_norm_legend(const char *label)
{
  /* Translators: the legend of a normative band on a plot: the moment */
  return g_strdup_printf(_("norm: %s"), label);
}

/* ---- car controls --------------------------------------------------- */

static gboolean parse_model(const char *parameters, AdModel *m, gboolean *left, AdVec3 *lab)
{
  if (!parameters)
    return FALSE;
  const char *line = strstr(parameters, "model=");
  if (!line || (line != parameters && line[-1] != '\n'))
    return FALSE;
  *left = strstr(parameters, "--side=left") != NULL;
  double v[28];
  const char *p = line + 6;
  for (int i = 0; i < 28; i++) {
    char *end;
    v[i] = g_ascii_strtod(p, &end);
    if (end == p || !isfinite(v[i]))
      return FALSE;
    p = end;
  }
  AdBodyParams b[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++)
    b[i] = (AdBodyParams){v[6 * i], v[6 * i + 1], v[6 * i + 2],
                          v[6 * i + 3], v[6 * i + 4], v[6 * i + 5]};
  *lab = ad_v3(v[25], v[26], v[27]);
  return ad_model_init(m, b, v[18], ad_v3(v[19], v[20], v[21]), ad_v3(v[22], v[23], v[24]),
                       NULL) == AD_OK;
}

gboolean ad_report_shoulder_lab(const AdAnalysisRecord *a, double xyz[3])
{
  AdModel model;
  gboolean left;
  AdVec3 lab;
  if (!parse_model(a->parameters, &model, &left, &lab))
    return FALSE;
  xyz[0] = lab.x;
  xyz[1] = lab.y;
  xyz[2] = lab.z;
  return TRUE;
}

static void control_free(gpointer data)
{
  AdReportControl *c = data;
  g_free(c->label);
  g_free(c);
}

/* The hand path of one trial relative to its shoulder (lab axes), the
 * trial's moments added to the capacity. */
static void add_trial(const AdReportTrial *t, AdVec3 shoulder_lab, GArray *pts, AdCapacity *cap)
{
  const AdAnalysisRecord *a = t->analysis;
  const AdSeries *h[3] = {ad_report_find_series(a, "hand_x"), ad_report_find_series(a, "hand_y"),
                          ad_report_find_series(a, "hand_z")};
  const AdSeries *valid = ad_report_find_series(a, "T10x1");
  if (h[0] && h[1] && h[2]) {
    gsize n = MIN(h[0]->n_samples, MIN(h[1]->n_samples, h[2]->n_samples));
    for (gsize i = 0; i < n; i++) {
      if (valid && i < valid->n_samples && !isfinite(valid->samples[i]))
        continue;
      AdVec3 p = ad_v3(h[0]->samples[i] - shoulder_lab.x, h[1]->samples[i] - shoulder_lab.y,
                       h[2]->samples[i] - shoulder_lab.z);
      if (isfinite(p.x) && isfinite(p.y) && isfinite(p.z))
        g_array_append_val(pts, p);
    }
  }
  const AdSeries *ms[AD_N_MOMENTS];
  gsize n = G_MAXSIZE;
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    ms[k] = ad_report_find_series(a, moment_series[k]);
    n = ms[k] ? MIN(n, ms[k]->n_samples) : 0;
  }
  if (n == 0 || n == G_MAXSIZE)
    return;
  double *mom = g_new(double, n * AD_N_MOMENTS);
  unsigned char *ok = g_new(unsigned char, n);
  for (gsize i = 0; i < n; i++) {
    ok[i] = 1;
    for (int k = 0; k < AD_N_MOMENTS; k++) {
      mom[i * AD_N_MOMENTS + (gsize)k] = ms[k]->samples[i];
      ok[i] &= isfinite(ms[k]->samples[i]) ? 1 : 0;
    }
  }
  ad_capacity_add(cap, mom, ok, n);
  g_free(mom);
  g_free(ok);
}

gchar *ad_report_controls_other_arm(GPtrArray *controls)
{
  guint n = 0;
  gboolean left = FALSE;
  for (guint i = 0; controls && i < controls->len; i++) {
    const AdReportControl *c = controls->pdata[i];
    n += c->other_arm;
    left = left || (c->other_arm && c->left);
  }
  if (n == 0)
    return NULL;
  return g_strdup_printf(
      left
          /* Translators: "4 controls are for the left hand …" */
          ? ngettext("%u control is for the left hand: the left arm was not measured in these "
                     "trials, so it is not checked here.",
                     "%u controls are for the left hand: the left arm was not measured in these "
                     "trials, so they are not checked here.",
                     n)
          : ngettext("%u control is for the right hand: the right arm was not measured in these "
                     "trials, so it is not checked here.",
                     "%u controls are for the right hand: the right arm was not measured in "
                     "these trials, so they are not checked here.",
                     n),
      n);
}

GPtrArray *ad_report_controls_evaluate(const AdReportModel *m, gchar **library, const char **why)
{
  *library = NULL;
  AdModel model;
  AdVec3 shoulder;
  gboolean left = FALSE, have_model = FALSE;
  for (guint i = 0; i < m->trials->len && !have_model; i++)
    have_model = parse_model(((AdReportTrial *)m->trials->pdata[i])->analysis->parameters, &model,
                             &left, &shoulder);
  if (!have_model) {
    *why = _("the analyses of this session do not hold the subject model that the check needs: "
             "analyse the trials again with this version of ArmDyn");
    return NULL;
  }
  g_autofree gchar *path = data_path("controls/compact-car.csv");
  AdControlTable *controls = NULL;
  if (!path || ad_controls_read(&controls, path, NULL) != AD_OK) {
    *why = _("the library of car controls is not installed");
    return NULL;
  }
  g_autoptr(GArray) pts = g_array_new(FALSE, FALSE, sizeof(AdVec3));
  AdCapacity cap;
  ad_capacity_clear(&cap);
  for (guint i = 0; i < m->trials->len; i++)
    add_trial(m->trials->pdata[i], shoulder, pts, &cap);
  AdHull *hull = NULL;
  if (pts->len >= 4 &&
      ad_hull_build(&hull, (const AdVec3 *)(void *)pts->data, NULL, pts->len, NULL) != AD_OK)
    hull = NULL;
  AdControlOptions opt = ad_control_default_options();
  opt.side = left ? AD_SIDE_LEFT : AD_SIDE_RIGHT;
  int age = ad_report_age_years(m->patient->birth_date, m->session->date);
  GPtrArray *out = g_ptr_array_new_with_free_func(control_free);
  for (size_t i = 0; i < controls->n; i++) {
    if (!ad_control_for_side(&controls->control[i], opt.side)) {
      /* The other hand's control: this arm's reach says nothing of it. */
      AdReportControl *c = g_new0(AdReportControl, 1);
      c->label = ad_report_data_text(controls->control[i].label);
      c->other_arm = TRUE;
      c->left = !left;
      c->margin_mm = c->ratio = c->ratio_lo = c->ratio_hi = c->demand_Nm = c->capacity_Nm = NAN;
      c->limiting = -1;
      g_ptr_array_add(out, c);
      continue;
    }
    AdControlDemand d;
    AdStatus st = ad_control_evaluate(&d, &model, &controls->control[i], &opt, hull, &cap,
                                      norms(), m->patient->sex, age >= 0 ? age : (double)NAN, NULL);
    AdReportControl *c = g_new0(AdReportControl, 1);
    c->label = ad_report_data_text(controls->control[i].label);
    c->reachable = d.reachable;
    c->in_arm_range = d.in_arm_range;
    c->target_cm[0] = 100.0 * d.target_m.x;
    c->target_cm[1] = 100.0 * d.target_m.y;
    c->target_cm[2] = 100.0 * d.target_m.z;
    c->margin_mm = d.margin_mm;
    c->failed = st != AD_OK;
    c->limiting = st == AD_OK ? d.limiting : -1;
    c->ratio = c->limiting >= 0 ? d.limiting_ratio : (double)NAN;
    c->demand_Nm = c->limiting >= 0 ? fabs(d.demand_Nm[c->limiting]) : (double)NAN;
    c->capacity_Nm = c->limiting >= 0 ? d.capacity_Nm[c->limiting] : (double)NAN;
    c->ratio_lo = c->ratio_hi = NAN;
    if (c->limiting >= 0)
      ad_report_control_band(c, m, moment_series[c->limiting], &d, &model, &controls->control[i],
                             &opt);
    g_ptr_array_add(out, c);
  }
  ad_hull_free(hull);
  ad_controls_free(controls);
  *library = g_path_get_basename(path);
  return out;
}
