/* cli-summary-json.c — S.json of `armdyn-cli analyse --summary` (issue 13
 * contract), written with json-glib: phases, reach speed, workspace,
 * peaks of the clinical moments with % of norm and the norm's source,
 * torques, angle ranges, joint work, and per car control: reachable,
 * margin, demand per joint, capacity ratio, limiting joint.
 *
 * Units are in the key names (_s, _m, _Nm, _cm3, _deg, _J, _W, _mm).
 * A number that does not exist (no phase, no norm, a ratio against a
 * moment never produced) is null, never a made-up value.
 */
#include "cli-summary.h"
#include "cli-exclusions.h"
#include "cli-uncertainty.h"

#include "cli.h"

#include "config.h"

#include <json-glib/json-glib.h>
#include <math.h>

#define RAD2DEG (180.0 / AD_PI)

static void num(JsonBuilder *b, const char *key, double v)
{
  json_builder_set_member_name(b, key);
  if (isfinite(v))
    json_builder_add_double_value(b, v);
  else
    json_builder_add_null_value(b);
}

static void text(JsonBuilder *b, const char *key, const char *v)
{
  json_builder_set_member_name(b, key);
  if (v)
    json_builder_add_string_value(b, v);
  else
    json_builder_add_null_value(b);
}

static void boolean(JsonBuilder *b, const char *key, gboolean v)
{
  json_builder_set_member_name(b, key);
  json_builder_add_boolean_value(b, v);
}

static void integer(JsonBuilder *b, const char *key, gint64 v)
{
  json_builder_set_member_name(b, key);
  json_builder_add_int_value(b, v);
}

static void phase(JsonBuilder *b, const AdPhaseMetrics *p)
{
  json_builder_begin_object(b);
  num(b, "start_s", p->start_s);
  num(b, "end_s", p->end_s);
  num(b, "duration_s", p->duration_s);
  num(b, "peak_speed_m_s", p->peak_speed_m_s);
  num(b, "t_peak_speed_s", p->t_peak_speed_s);
  num(b, "time_to_peak_s", p->time_to_peak_s);
  num(b, "path_length_m", p->path_length_m);
  integer(b, "n_speed_peaks", p->n_speed_peaks);
  num(b, "sparc", p->sparc);
  json_builder_set_member_name(b, "peak_moments_Nm");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_N_MOMENTS; k++)
    num(b, ad_moment_name(k), p->moment[k].peak);
  json_builder_end_object(b);
  json_builder_end_object(b);
}

static void peaks(JsonBuilder *b, const AdCliSummary *s)
{
  json_builder_set_member_name(b, "peaks");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    const AdSignalStats *p = &s->metrics.trial.moment[k];
    const AdNormValue *nv = &s->norm[k];
    json_builder_set_member_name(b, ad_moment_name(k));
    json_builder_begin_object(b);
    num(b, "value_Nm", p->peak);
    num(b, "time_s", p->t_peak_s);
    num(b, "max_Nm", p->max);
    num(b, "t_max_s", p->t_max_s);
    num(b, "min_Nm", p->min);
    num(b, "t_min_s", p->t_min_s);
    num(b, "rms_Nm", p->rms);
    num(b, "percent_of_norm", s->percent_of_norm[k]);
    num(b, "norm_mean_Nm", nv->found ? nv->mean_Nm : (double)NAN);
    num(b, "norm_sd_Nm", nv->found ? nv->sd_Nm : (double)NAN);
    text(b, "norm_source", nv->found ? nv->source : "no norm");
    boolean(b, "norm_estimate", nv->found && nv->estimate);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
}

static void trial_signals(JsonBuilder *b, const AdPhaseMetrics *t)
{
  json_builder_set_member_name(b, "torques");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_NTORQUE; k++) {
    json_builder_set_member_name(b, ad_torque_name(k));
    json_builder_begin_object(b);
    num(b, "peak_Nm", t->torque[k].peak);
    num(b, "time_s", t->torque[k].t_peak_s);
    num(b, "rms_Nm", t->torque[k].rms);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
  json_builder_set_member_name(b, "angles");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_N_JOINT_ANGLES; k++) {
    json_builder_set_member_name(b, ad_angle_name(k));
    json_builder_begin_object(b);
    num(b, "min_deg", t->angle[k].min * RAD2DEG);
    num(b, "max_deg", t->angle[k].max * RAD2DEG);
    num(b, "range_deg", (t->angle[k].max - t->angle[k].min) * RAD2DEG);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
  json_builder_set_member_name(b, "joint_power");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_N_POWERS; k++) {
    json_builder_set_member_name(b, ad_power_name(k));
    json_builder_begin_object(b);
    num(b, "peak_W", t->power[k].peak);
    num(b, "time_s", t->power[k].t_peak_s);
    num(b, "work_positive_J", t->work_pos_J[k]);
    num(b, "work_negative_J", t->work_neg_J[k]);
    num(b, "work_net_J", t->work_net_J[k]);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
}

static void workspace(JsonBuilder *b, const AdCliSummary *s)
{
  const AdWorkspaceMetrics *w = &s->workspace;
  int ok = s->have_workspace;
  num(b, "workspace_volume_cm3", ok ? w->volume_m3 * 1e6 : (double)NAN);
  num(b, "workspace_area_cm2", ok ? w->area_m2 * 1e4 : (double)NAN);
  num(b, "reach_max_m", ok ? w->reach_max_m : (double)NAN);
  json_builder_set_member_name(b, "reach_by_direction_m");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_WS_N_DIRECTIONS; k++)
    num(b, ad_workspace_direction_name(k), ok ? w->reach_m[k] : (double)NAN);
  json_builder_end_object(b);
  static const char *const planes[AD_N_PLANES] = {"sagittal", "frontal", "transverse"};
  json_builder_set_member_name(b, "planes");
  json_builder_begin_object(b);
  for (int p = 0; p < AD_N_PLANES; p++) {
    json_builder_set_member_name(b, planes[p]);
    json_builder_begin_object(b);
    num(b, "area_cm2", ok ? w->plane[p].area_m2 * 1e4 : (double)NAN);
    const char *keys[4] = {"u_min_m", "u_max_m", "v_min_m", "v_max_m"};
    double v[4] = {w->plane[p].xy_min[0], w->plane[p].xy_max[0], w->plane[p].xy_min[1],
                   w->plane[p].xy_max[1]};
    for (int i = 0; i < 4; i++)
      num(b, keys[i], ok ? v[i] : (double)NAN);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
}

static void per_moment(JsonBuilder *b, const char *key, const double *v)
{
  json_builder_set_member_name(b, key);
  json_builder_begin_object(b);
  for (int k = 0; k < AD_N_MOMENTS; k++)
    num(b, ad_moment_name(k), v[k]);
  json_builder_end_object(b);
}

/* With --uncertainty: the band of the ratio (null ends when unknown; an
 * unbounded upper end, the capacity's lower end below the counting floor,
 * is null with capacity_ratio_hi_unbounded true). */
static void control_band(JsonBuilder *b, const AdCliSummary *s, size_t i)
{
  AdControlBand band;
  AdError err;
  ad_error_clear(&err);
  int got = ad_cli_summary_control_band(&band, s, i, &err);
  if (got == 0)
    return;
  if (got < 0) {
    /* Not fatal: the nominal figures stand; the band is unknown. */
    g_printerr("armdyn-cli: %s\n", err.message);
    for (int k = 0; k < AD_N_MOMENTS; k++)
      band.ratio[k].lo = band.ratio[k].hi = NAN;
    band.limiting.lo = band.limiting.hi = NAN;
  }
  double lo[AD_N_MOMENTS], hi[AD_N_MOMENTS];
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    lo[k] = band.ratio[k].lo;
    hi[k] = band.ratio[k].hi;
  }
  num(b, "capacity_ratio_lo", band.limiting.lo);
  num(b, "capacity_ratio_hi", band.limiting.hi);
  boolean(b, "capacity_ratio_hi_unbounded", isinf(band.limiting.hi));
  per_moment(b, "capacity_ratio_by_joint_lo", lo);
  per_moment(b, "capacity_ratio_by_joint_hi", hi);
}

static void controls(JsonBuilder *b, const AdCliSummary *s)
{
  json_builder_set_member_name(b, "controls");
  json_builder_begin_array(b);
  for (size_t i = 0; s->controls && i < s->controls->n; i++) {
    const AdControl *c = &s->controls->control[i];
    const AdControlDemand *d = &s->demand[i];
    json_builder_begin_object(b);
    text(b, "name", c->name);
    text(b, "label", c->label);
    text(b, "arm", c->arm == AD_SIDE_LEFT ? "left" : c->arm == AD_SIDE_RIGHT ? "right" : NULL);
    /* For the hand of the arm not analysed: not measured, nothing else
     * (a verdict would read as a finding on this arm). */
    gboolean measured = ad_control_for_side(c, s->opt.side);
    boolean(b, "measured", measured);
    if (!measured) {
      boolean(b, "estimate", c->estimate);
      text(b, "source", c->source);
      json_builder_end_object(b);
      continue;
    }
    boolean(b, "reachable", d->reachable);
    boolean(b, "in_arm_range", d->in_arm_range);
    num(b, "margin_mm", d->margin_mm);
    num(b, "distance_m", d->distance_m);
    /* The patient's reach in the control's direction (the workspace's
     * 26 directions), beside the hull's verdict. */
    int dir = -1;
    double best = -2.0;
    for (int k = 0; s->have_workspace && d->distance_m > 0 && k < AD_WS_N_DIRECTIONS; k++) {
      double cosine = ad_v3_dot(s->workspace.direction[k], d->target_m) / d->distance_m;
      if (cosine > best) {
        best = cosine;
        dir = k;
      }
    }
    text(b, "direction", dir >= 0 ? ad_workspace_direction_name(dir) : NULL);
    num(b, "reach_in_direction_m", dir >= 0 ? s->workspace.reach_m[dir] : (double)NAN);
    num(b, "posture_error_mm", d->posture_error_m * 1e3);
    double deg[AD_N_JOINT_ANGLES];
    for (int k = 0; k < AD_N_JOINT_ANGLES; k++)
      deg[k] = d->angle_rad[k] * RAD2DEG;
    json_builder_set_member_name(b, "posture_deg");
    json_builder_begin_object(b);
    for (int k = 0; k < AD_N_JOINT_ANGLES; k++)
      num(b, ad_angle_name(k), deg[k]);
    json_builder_end_object(b);
    per_moment(b, "demand_Nm", d->demand_Nm);
    per_moment(b, "capacity_Nm", d->capacity_Nm);
    per_moment(b, "capacity_ratio_by_joint", d->capacity_ratio);
    per_moment(b, "demand_percent_of_norm", d->percent_of_norm);
    num(b, "capacity_ratio", d->limiting_ratio);
    control_band(b, s, i);
    text(b, "limiting_joint", d->limiting >= 0 ? ad_moment_name(d->limiting) : NULL);
    /* ∞: the limiting moment was never produced in the trial. */
    boolean(b, "limiting_never_produced", d->limiting >= 0 && isinf(d->limiting_ratio));
    json_builder_set_member_name(b, "never_produced");
    json_builder_begin_array(b);
    for (int k = 0; k < AD_N_MOMENTS; k++)
      if (isinf(d->capacity_ratio[k]))
        json_builder_add_string_value(b, ad_moment_name(k));
    json_builder_end_array(b);
    boolean(b, "estimate", c->estimate);
    text(b, "source", c->source);
    json_builder_end_object(b);
  }
  json_builder_end_array(b);
}

int ad_cli_summary_write_json(const AdCliSummary *s, const char *cmd, const char *path)
{
  const AdTrialMetrics *m = &s->metrics;
  JsonBuilder *b = json_builder_new();
  json_builder_begin_object(b);
  text(b, "engine_version", "armdyn " PACKAGE_VERSION);
  integer(b, "n_frames", (gint64)m->n_frames);
  integer(b, "n_valid", (gint64)m->n_valid);
  text(b, "sex", s->opt.sex == AD_SEX_FEMALE ? "female" : "male");
  num(b, "age_years", s->opt.age_years);
  text(b, "side", s->opt.side == AD_SIDE_LEFT ? "left" : "right");
  /* The workspace's origin: the static trial's shoulder centre, lab frame. */
  json_builder_set_member_name(b, "shoulder_lab_m");
  json_builder_begin_array(b);
  json_builder_add_double_value(b, s->shoulder_lab.x);
  json_builder_add_double_value(b, s->shoulder_lab.y);
  json_builder_add_double_value(b, s->shoulder_lab.z);
  json_builder_end_array(b);
  num(b, "speed_threshold_m_s", m->speed_threshold_m_s);
  json_builder_set_member_name(b, "phases");
  json_builder_begin_array(b);
  for (size_t p = 0; p < m->n_phases; p++)
    phase(b, &m->phase[p]);
  json_builder_end_array(b);
  json_builder_set_member_name(b, "primary_phase");
  if (m->primary >= 0)
    json_builder_add_int_value(b, m->primary);
  else
    json_builder_add_null_value(b);
  num(b, "peak_hand_speed_m_s", m->peak_hand_speed_m_s);
  num(b, "t_peak_hand_speed_s", m->t_peak_hand_speed_s);
  num(b, "movement_time_s", m->movement_time_s);
  num(b, "time_to_peak_speed_s", m->time_to_peak_speed_s);
  json_builder_set_member_name(b, "n_speed_peaks");
  if (m->primary >= 0)
    json_builder_add_int_value(b, m->n_speed_peaks);
  else
    json_builder_add_null_value(b);
  num(b, "sparc", m->sparc);
  workspace(b, s);
  peaks(b, s);
  trial_signals(b, &m->trial);
  text(b, "norms_dir", s->norms_dir);
  text(b, "controls_file", s->opt.controls_path);
  controls(b, s);
  if (s->analysis)
    ad_cli_exclusions_json(b, s->analysis);
  ad_cli_real_trial_json(b, &s->real);
  if (s->unc)
    ad_cli_unc_json(b, s->unc, s->unc_opt);
  json_builder_end_object(b);
  JsonGenerator *gen = json_generator_new();
  JsonNode *root = json_builder_get_root(b);
  json_generator_set_root(gen, root);
  json_generator_set_pretty(gen, TRUE);
  GError *error = NULL;
  gboolean ok = json_generator_to_file(gen, path, &error);
  if (!ok) {
    ad_cli_error(cmd, _("%s: cannot write the file: %s"), path, error->message);
    g_error_free(error);
  }
  json_node_unref(root);
  g_object_unref(gen);
  g_object_unref(b);
  return ok ? 0 : 1;
}
