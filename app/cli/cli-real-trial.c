/* cli-real-trial.c — `armdyn-cli analyse` options for real marker trials
 * (issue 10; cli-real-trial.h): the moving or fixed shoulder, a measured
 * hand load and a held mass, the lab's axes and a time window, and the
 * summary lines and warnings that report them.
 *
 * Pipeline position: CLI front end of ad_analysis_run (analysis.h).
 */
#include "cli.h"
#include "cli-real-trial.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int parse_num(const char *s, double *v)
{
  char *end;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && isfinite(*v);
}

int ad_cli_real_trial_option(const char *opt, const char *v, AdAnalysisOptions *o,
                             AdCliRealTrial *rt, int *ok)
{
  if (strcmp(opt, "--shoulder") == 0)
    *ok = ad_shoulder_mode_parse(v, &o->shoulder) == AD_OK;
  else if (strcmp(opt, "--hand-load") == 0)
    *ok = (rt->hand_load_path = v)[0] != '\0';
  else if (strcmp(opt, "--hand-mass") == 0)
    *ok = parse_num(v, &o->hand_load.mass_kg) && o->hand_load.mass_kg >= 0 &&
          o->hand_load.mass_kg <= 50;
  else if (strcmp(opt, "--up") == 0)
    *ok = ad_axis_dir_parse(v, &o->axes.up) == AD_OK;
  else if (strcmp(opt, "--forward") == 0)
    *ok = ad_axis_dir_parse(v, &o->axes.forward) == AD_OK;
  else if (strcmp(opt, "--from") == 0)
    *ok = parse_num(v, &o->from_s);
  else if (strcmp(opt, "--to") == 0)
    *ok = parse_num(v, &o->to_s);
  else
    return 0;
  return 1;
}

int ad_cli_real_trial_load(const char *cmd, AdCliRealTrial *rt, AdAnalysisOptions *o)
{
  if (!rt->hand_load_path)
    return 0;
  AdError err;
  ad_error_clear(&err);
  if (ad_hand_load_read(&rt->hand_load, rt->hand_load_path, &err) != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    return 1;
  }
  o->hand_series = rt->hand_load;
  return 0;
}

void ad_cli_real_trial_clear(AdCliRealTrial *rt)
{
  ad_hand_load_free(rt->hand_load);
  rt->hand_load = NULL;
}

static void warn(FILE *out, const char *cmd, const char *msg)
{
  /* TRANSLATORS: a warning of the analysis */
  fprintf(out, _("warning: %s\n"), msg);
  fprintf(stderr, "armdyn-cli %s: ", cmd);
  fprintf(stderr, _("warning: %s\n"), msg);
}

void ad_cli_real_trial_report(FILE *out, const char *cmd, const AdAnalysis *a,
                              const AdAnalysisOptions *o, const AdCliRealTrial *rt)
{
  const char *sho = o->protocol.name[AD_MK_SHOULDER];
  if (a->shoulder == AD_SHOULDER_MOVING) {
    double vmax = 0.0;
    for (size_t f = 0; f < a->n_frames; f++)
      if (a->valid[f])
        vmax = fmax(vmax, a->shoulder_speed[f]);
    /* TRANSLATORS: the shoulder marker's name, its largest distance from the static
       trial's shoulder centre (mm) and its peak speed (m/s) */
    fprintf(out, _("shoulder: moving with marker %s, up to %.1f mm from the static centre, "
                   "peak speed %.3f m/s\n"),
            sho, a->shoulder_excursion_m * 1e3, vmax);
    if (a->n_shoulder_missing > 0)
      /* TRANSLATORS: frames excluded, the shoulder marker's name */
      fprintf(out, _("%zu frames excluded: shoulder marker %s missing\n"), a->n_shoulder_missing,
              sho);
  } else if (a->shoulder_marker_missing) {
    /* TRANSLATORS: the shoulder marker's name */
    fprintf(out, _("shoulder: fixed (marker %s is not followed in the dynamic trial)\n"), sho);
  } else {
    fprintf(out, "%s\n", _("shoulder: fixed (--shoulder fixed, the paper's model)"));
  }
  /* TRANSLATORS: the lab axes, e.g. "+z" and "+x" */
  fprintf(out, _("lab axes: up %s, forward %s\n"), ad_axis_dir_name(o->axes.up),
          ad_axis_dir_name(o->axes.forward));
  if (a->first_frame > 0 || isfinite(o->from_s) || isfinite(o->to_s))
    /* TRANSLATORS: the analysed time window, seconds */
    fprintf(out, _("time window: %.3f to %.3f s\n"), a->time_s[0], a->time_s[a->n_frames - 1]);
  if (o->hand_load.mass_kg > 0.0)
    /* TRANSLATORS: the mass held in the hand, kg */
    fprintf(out, _("held mass: %.3f kg at the hand end\n"), o->hand_load.mass_kg);
  if (rt->hand_load) {
    /* TRANSLATORS: the load file and its time span in seconds */
    fprintf(out, _("hand load: %s, %.3f to %.3f s\n"), rt->hand_load_path, rt->hand_load->t[0],
            rt->hand_load->t[rt->hand_load->n - 1]);
  }
  char msg[512];
  if (rt->hand_load && a->n_load_outside > 0) {
    /* TRANSLATORS: frames, the load file */
    snprintf(msg, sizeof msg, _("%zu analysed frames lie outside the time span of %s: no load "
                                "applied there"),
             a->n_load_outside, rt->hand_load_path);
    warn(out, cmd, msg);
  }
  if (a->arm_not_hanging) {
    /* TRANSLATORS: an angle in degrees; --up and --forward are options */
    snprintf(msg, sizeof msg, _("in the static trial the arm is %.0f° from hanging down (more "
                                "than 30°): check --up and --forward"),
             a->arm_from_up_deg);
    warn(out, cmd, msg);
  }
  if (a->medial_wrong) {
    /* TRANSLATORS: the side, "right" or "left" (the option's value, not translated) */
    snprintf(msg, sizeof msg, _("the static trial's medial directions contradict --side %s: "
                                "check --side and --forward"),
             o->side == AD_SIDE_LEFT ? "left" : "right");
    warn(out, cmd, msg);
  }
  if (a->static_short) {
    /* TRANSLATORS: the static trial's length in seconds and frames, then the shortest length
       advised in seconds (twice) */
    snprintf(msg, sizeof msg, _("the static trial is %.2f s long (%d frames), under the %.0f s "
                                "advised: its noise turns the arm's axes, which moves some of "
                                "the abduction moment into shoulder flexion; record the static "
                                "posture for at least %.0f s"),
             a->static_s, a->static_trial.n_frames, AD_STATIC_MIN_S, AD_STATIC_MIN_S);
    warn(out, cmd, msg);
  }
}

void ad_cli_real_trial_info(AdCliRealTrialInfo *out, const AdAnalysis *a)
{
  memset(out, 0, sizeof *out);
  out->shoulder = a->shoulder;
  out->marker_missing = a->shoulder_marker_missing;
  out->excursion_m = a->shoulder_excursion_m;
  for (size_t f = 0; f < a->n_frames; f++)
    if (a->valid[f])
      out->peak_speed_m_s = fmax(out->peak_speed_m_s, a->shoulder_speed[f]);
  out->arm_from_up_deg = a->arm_from_up_deg;
  out->arm_not_hanging = a->arm_not_hanging;
  out->medial_wrong = a->medial_wrong;
  out->n_load_outside = a->n_load_outside;
  out->static_s = a->static_s;
  out->static_short = a->static_short;
}

void ad_cli_real_trial_json(JsonBuilder *b, const AdCliRealTrialInfo *r)
{
  json_builder_set_member_name(b, "shoulder");
  json_builder_begin_object(b);
  json_builder_set_member_name(b, "model");
  json_builder_add_string_value(b, ad_shoulder_mode_name(r->shoulder));
  json_builder_set_member_name(b, "marker_followed");
  json_builder_add_boolean_value(b, r->shoulder == AD_SHOULDER_MOVING);
  json_builder_set_member_name(b, "excursion_m");
  json_builder_add_double_value(b, r->excursion_m);
  json_builder_set_member_name(b, "peak_speed_m_s");
  json_builder_add_double_value(b, r->peak_speed_m_s);
  json_builder_end_object(b);
  json_builder_set_member_name(b, "lab_checks");
  json_builder_begin_object(b);
  json_builder_set_member_name(b, "arm_from_up_deg");
  json_builder_add_double_value(b, r->arm_from_up_deg);
  json_builder_set_member_name(b, "n_load_outside_frames");
  json_builder_add_int_value(b, (gint64)r->n_load_outside);
  json_builder_set_member_name(b, "static_s");
  json_builder_add_double_value(b, r->static_s);
  json_builder_end_object(b);
  json_builder_set_member_name(b, "warnings");
  json_builder_begin_array(b);
  if (r->arm_not_hanging)
    json_builder_add_string_value(b, "arm_not_hanging");
  if (r->medial_wrong)
    json_builder_add_string_value(b, "medial_contradicts_side");
  if (r->n_load_outside > 0)
    json_builder_add_string_value(b, "load_outside_span");
  if (r->static_short)
    json_builder_add_string_value(b, "static_trial_short");
  json_builder_end_array(b);
}

const char *ad_cli_real_trial_usage(void)
{
  return _("         [--shoulder moving|fixed]  the shoulder centre follows its marker "
           "(default) or stays fixed\n"
           "         [--hand-load F.csv]  force (and moment) on the hand over time: columns "
           "t,Fx_N,Fy_N,Fz_N\n"
           "                        [,Mx_Nm,My_Nm,Mz_Nm] [,px_m,py_m,pz_m], lab frame\n"
           "         [--hand-mass KG]  an object of that mass held in the hand\n"
           "         [--up +z|-z|+y|-y|+x|-x] [--forward ...]  the lab's up axis and the "
           "subject's facing (+z, +x)\n"
           "         [--from S] [--to S]  analyse only this time window of the dynamic trial\n");
}
