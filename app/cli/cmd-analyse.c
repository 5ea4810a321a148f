/* cmd-analyse.c — `armdyn-cli analyse`: a dynamic trial's markers and the
 * static trial → joint torques, joint angles and the hand's path (issue 4).
 *
 *   armdyn-cli analyse --markers dyn.trc --static static.trc --mass KG
 *       --height M [--anthropometry dempster|clauser|deleva|paper]
 *       [--sex male|female] [--side right|left] [--kinematics raw|consistent|rts]
 *       [--cutoff HZ] [--smoother spline|butterworth] [--spline cubic|quintic]
 *       [--max-gap FRAMES] [--protocol FILE] --out torques.csv
 *       [--summary S.json [--controls FILE.csv] [--age YEARS] [--norms DIR]]
 *       [--shoulder moving|fixed] [--hand-load F.csv] [--hand-mass KG]
 *       [--up ±x|±y|±z] [--forward ±x|±y|±z] [--from S] [--to S]
 *       [--uncertainty N [--seed S] [--sources LIST] [--marker-noise MM]
 *        [--uncertainty-method mc|linear]]
 *   armdyn-cli analyse --trial ID --static-trial ID --mass KG --height M ...
 *       a trial of the store instead of files (cli-stored-trial.c): its
 *       digitised points reconstructed with the session's calibration (or
 *       its imported markers), its protocol; the bands then also carry the
 *       calibration's error.
 *
 * torques.csv: t, the torque columns of `invdyn` (T10x1 … T32z2, N·m, and
 * rcond), valid, near_singular, the 7 joint angles in degrees, the hand end
 * position (m, lab frame) and speed (m/s), the shoulder centre's position
 * (m, lab frame) and speed (m/s), the clinical net joint moments
 * (N·m, joint_moments.h), and each segment's marker residual (mm, empty in
 * a filled gap), and excluded_reason (issue 10: why the frame was
 * excluded, cli-exclusions.c; empty when analysed), and with the protocol's
 * thorax markers the shoulder's angles relative to the thorax. Excluded frames have
 * empty cells and valid = 0; stdout lists the excluded stretches.
 *
 * S.json (issue 13): the metrics of the trial (cli-summary-json.c) — phases,
 * reach speed, workspace, peak moments as % of the norm for --sex and
 * --age, and with --controls the car-control check. With --trial the
 * metrics' peaks are stored with the analysis too. The real-trial options
 * (moving shoulder, hand load and mass, lab axes, window) are
 * cli-real-trial.c's. --uncertainty (issue 16, cli-uncertainty.c): 95 %
 * bands as columns <name>_lo, <name>_hi after the others, and in S.json.
 */
#include "cli.h"
#include "cli-db.h"
#include "cli-exclusions.h"
#include "cli-real-trial.h"
#include "cli-summary.h"
#include "cli-markers.h"
#include "cli-stored-trial.h"
#include "cli-torques-csv.h"
#include "cli-uncertainty.h"

#include "armdyn/analysis.h"
#include "armdyn/forward_kinematics.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
  fprintf(f, "%s",
          _("usage: armdyn-cli analyse --markers dyn.trc --static static.trc --mass KG "
            "--height M\n"
            "         [--anthropometry dempster|clauser|deleva|paper] [--sex male|female]\n"
            "         [--side right|left] [--kinematics raw|consistent|rts] [--cutoff HZ]\n"
            "         [--smoother spline|butterworth] [--spline cubic|quintic]\n"
            "         [--max-gap FRAMES] [--protocol FILE] --out torques.csv\n"
            "         [--trial ID]   also save the results with trial ID of the database\n"
            "         [--summary S.json]  also write the trial's metrics as JSON\n"
            "         [--controls FILE.csv] [--age YEARS] [--norms DIR]  car controls to check,\n"
            "                        the patient's age and the normative tables for S.json\n"));
  fprintf(f, "%s",
          _("         --kinematics: rts, the joint-space Kalman smoother, is the default;\n"
            "                        consistent smooths the joint angles (the paper's path),\n"
            "                        raw smooths the markers\n"));
  fprintf(f, "%s", ad_cli_real_trial_usage());
  fprintf(f, "%s",
          _("         [--neutral anatomical|static]  angles from the model's zero or relative\n"
            "                        to the static trial's posture\n"));
  ad_cli_unc_usage(f);
  fprintf(f, "%s",
          _("       armdyn-cli analyse --trial ID --static-trial ID --mass KG --height M\n"
            "                        --out torques.csv [the options above]\n"
            "                        trials of the database instead of files: digitised\n"
            "                        points reconstructed with the session's calibration (or\n"
            "                        imported markers), the trial's protocol; --uncertainty\n"
            "                        then also carries the calibration's error\n"));
  fprintf(f, "%s",
          _("         [--map map.csv]  rename the files' markers (name_in_file,protocol_marker);\n"
            "                        --markers and --static may be C3D or TRC files\n"));
}

static int parse_double(const char *s, double *v)
{
  char *end;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && isfinite(*v);
}

int ad_cli_analyse(const AdCliGlobal *g, int argc, char **argv)
{
  const char *cmd = "analyse";
  gint64 trial_id = 0;  /* --trial: also save in the store */
  gint64 static_id = 0; /* --static-trial: with --trial and no files, the trials from the store */
  const char *markers = NULL, *stat = NULL, *outp = NULL, *protocol = NULL;
  const char *map = NULL; /* --map map.csv: the files' marker names → protocol (cli-markers.c) */
  AdAnalysisOptions o = ad_analysis_default_options();
  double mass = NAN, height = NAN;
  int smoother_bw = 0;
  double cutoff = 0.0;
  const char *summary = NULL;
  AdCliSummaryOptions so = {NULL, NULL, AD_SEX_MALE, NAN, AD_SIDE_RIGHT};
  AdCliRealTrial rt = {NULL, NULL};
  AdCliUncOptions uo;
  ad_cli_unc_options_init(&uo);
  for (int i = 1; i < argc; i++) {
    const char *opt = argv[i];
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    const char *v = ad_cli_value(cmd, argc, argv, &i);
    if (!v) {
      usage(stderr);
      return 2;
    }
    int ok = 1;
    if (ad_cli_real_trial_option(opt, v, &o, &rt, &ok) || ad_cli_unc_parse(opt, v, &uo, &ok))
      ;
    else if (strcmp(opt, "--markers") == 0)
      markers = v;
    else if (strcmp(opt, "--static") == 0)
      stat = v;
    else if (strcmp(opt, "--map") == 0)
      map = v;
    else if (strcmp(opt, "--out") == 0)
      outp = v;
    else if (strcmp(opt, "--trial") == 0 || strcmp(opt, "--static-trial") == 0) {
      char *end;
      gint64 *id = strcmp(opt, "--trial") == 0 ? &trial_id : &static_id;
      *id = g_ascii_strtoll(v, &end, 10);
      ok = *v && *end == '\0' && *id > 0;
    } else if (strcmp(opt, "--protocol") == 0)
      protocol = v;
    else if (strcmp(opt, "--summary") == 0)
      summary = v;
    else if (strcmp(opt, "--controls") == 0)
      so.controls_path = v;
    else if (strcmp(opt, "--norms") == 0)
      so.norms_dir = v;
    else if (strcmp(opt, "--age") == 0)
      ok = parse_double(v, &so.age_years) && so.age_years > 0 && so.age_years < 130;
    else if (strcmp(opt, "--mass") == 0)
      ok = parse_double(v, &mass) && mass > 0;
    else if (strcmp(opt, "--height") == 0)
      ok = parse_double(v, &height) && height > 0;
    else if (strcmp(opt, "--cutoff") == 0)
      ok = parse_double(v, &cutoff) && cutoff > 0;
    else if (strcmp(opt, "--anthropometry") == 0)
      ok = ad_anthro_method_parse(v, &o.anthropometry, NULL) == AD_OK;
    else if (strcmp(opt, "--sex") == 0)
      ok = strcmp(v, "male") == 0 ? (o.sex = AD_SEX_MALE, 1)
           : strcmp(v, "female") == 0 ? (o.sex = AD_SEX_FEMALE, 1) : 0;
    else if (strcmp(opt, "--side") == 0)
      ok = strcmp(v, "right") == 0 ? (o.side = AD_SIDE_RIGHT, 1)
           : strcmp(v, "left") == 0 ? (o.side = AD_SIDE_LEFT, 1) : 0;
    else if (strcmp(opt, "--kinematics") == 0)
      ok = strcmp(v, "consistent") == 0 ? (o.path = AD_KIN_CONSISTENT, 1)
           : strcmp(v, "raw") == 0 ? (o.path = AD_KIN_RAW, 1)
           : strcmp(v, "rts") == 0 ? (o.path = AD_KIN_RTS, 1) : 0;
    else if (strcmp(opt, "--smoother") == 0)
      ok = strcmp(v, "spline") == 0 ? (smoother_bw = 0, 1)
           : strcmp(v, "butterworth") == 0 ? (smoother_bw = 1, 1) : 0;
    else if (strcmp(opt, "--spline") == 0)
      ok = strcmp(v, "cubic") == 0 ? (o.smooth.spline_m = 2, 1)
           : strcmp(v, "quintic") == 0 ? (o.smooth.spline_m = 3, 1) : 0;
    else if (strcmp(opt, "--neutral") == 0)
      ok = strcmp(v, "anatomical") == 0 ? (o.neutral = AD_NEUTRAL_ANATOMICAL, 1)
           : strcmp(v, "static") == 0 ? (o.neutral = AD_NEUTRAL_STATIC, 1) : 0;
    else if (strcmp(opt, "--max-gap") == 0) {
      char *end;
      long k = strtol(v, &end, 10);
      ok = *v && *end == '\0' && k >= 0 && k < 100000;
      o.smooth.max_gap_frames = (int)k;
    } else {
      ad_cli_error(cmd, _("unknown option %s"), opt);
      usage(stderr);
      return 2;
    }
    if (!ok) {
      ad_cli_error(cmd, _("invalid value '%s' for %s"), v, opt);
      return 2;
    }
  }
  int stored = static_id > 0; /* the trials from the store */
  if (stored && (markers || stat || map || !trial_id)) {
    ad_cli_error(cmd, "%s", _("--static-trial takes the trials from the database: give --trial "
                              "and no --markers, --static or --map"));
    return 2;
  }
  if ((!stored && (!markers || !stat)) || !outp || isnan(mass) || isnan(height)) {
    ad_cli_error(cmd, "%s", _("--markers, --static, --mass, --height and --out are required"));
    usage(stderr);
    return 2;
  }
  if (smoother_bw && cutoff == 0.0) {
    ad_cli_error(cmd, "%s", _("--smoother butterworth needs --cutoff HZ"));
    return 2;
  }
  if ((uo.sources || !isnan(uo.marker_noise_mm)) && uo.n_samples == 0) {
    ad_cli_error(cmd, "%s", _("--sources and --marker-noise need --uncertainty N"));
    return 2;
  }
  if (uo.method_given && uo.n_samples == 0) {
    ad_cli_error(cmd, "%s", _("--uncertainty-method needs --uncertainty N"));
    return 2;
  }
  if ((so.controls_path || so.norms_dir || !isnan(so.age_years)) && !summary) {
    ad_cli_error(cmd, "%s", _("--controls, --age and --norms need --summary S.json"));
    return 2;
  }
  o.mass_kg = mass;
  o.height_m = height;
  if (cutoff > 0.0) {
    o.smooth.method = smoother_bw ? AD_SMOOTH_BUTTERWORTH : AD_SMOOTH_SPLINE_CUTOFF;
    o.smooth.cutoff_hz = cutoff;
  }
  AdError err;
  ad_error_clear(&err);
  if (protocol && ad_protocol_read(&o.protocol, protocol, &err) != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    return 1;
  }
  if (ad_cli_real_trial_load(cmd, &rt, &o) != 0)
    return 1;
  AdTrc *st = NULL, *dy = NULL;
  AdCliStoredTrial db_trials;
  memset(&db_trials, 0, sizeof db_trials);
  char dy_name[64], st_name[64];
  if (stored) {
    /* the trials' names in the messages below */
    g_snprintf(dy_name, sizeof dy_name, _("trial %lld"), (long long)trial_id);
    g_snprintf(st_name, sizeof st_name, _("trial %lld"), (long long)static_id);
    markers = dy_name;
    stat = st_name;
    if (ad_cli_stored_trial_load(g, cmd, trial_id, static_id, protocol != NULL, &o, &db_trials,
                                 &st, &dy) != 0) {
      ad_cli_stored_trial_clear(&db_trials);
      ad_cli_real_trial_clear(&rt);
      return 1;
    }
  } else if (ad_cli_markers_load(cmd, stat, map, &st) != 0) {
    /* C3D or TRC, by content */
    ad_cli_real_trial_clear(&rt);
    return 1;
  }
  if (!stored && ad_cli_markers_load(cmd, markers, map, &dy) != 0) {
    ad_trc_free(st);
    ad_cli_real_trial_clear(&rt);
    return 1;
  }
  /* The cut-off's upper limit depends on the dynamic trial's rate: check
   * it here as the option error it is (the smoothers' limit, smooth.h). */
  if (cutoff > 0.0 && !(cutoff < 0.4 * dy->rate_hz)) {
    /* TRANSLATORS: the cut-off limit and the trial's sample rate, in hertz */
    ad_cli_error(cmd, _("invalid value '%g' for --cutoff: must be below %g Hz (0.4 x the %g Hz "
                        "rate of %s)"),
                 cutoff, 0.4 * dy->rate_hz, dy->rate_hz, markers);
    ad_trc_free(st);
    ad_trc_free(dy);
    ad_cli_stored_trial_clear(&db_trials);
    ad_cli_real_trial_clear(&rt);
    return 2;
  }
  AdAnalysis *a = NULL;
  AdStatus status = ad_analysis_run(&a, st, dy, &o, &err);
  AdUncResult *unc = NULL;
  if (status == AD_OK && uo.n_samples > 0) {
    int urc = stored ? ad_cli_stored_trial_unc_run(&unc, cmd, &uo, &db_trials, a, st, dy, &o)
                     : ad_cli_unc_run(&unc, cmd, &uo, a, st, dy, &o);
    if (urc != 0) {
      ad_cli_real_trial_clear(&rt);
      ad_analysis_free(a);
      ad_trc_free(st);
      ad_trc_free(dy);
      ad_cli_stored_trial_clear(&db_trials);
      return urc;
    }
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_cli_stored_trial_clear(&db_trials);
  if (status != AD_OK) {
    ad_cli_real_trial_clear(&rt);
    /* Name the file the problem is in: the static trial's own messages say
     * so; the anthropometry's are about --mass/--height, no file's, except
     * a segment length, which the static trial measured. */
    if (strncmp(err.message, "anthropometry", 13) == 0 && !strstr(err.message, "length")) {
      ad_cli_error(cmd, "%s", err.message);
      return 1;
    }
    const char *file = strncmp(err.message, "static trial", 12) == 0 ||
                               strncmp(err.message, "anthropometry", 13) == 0
                           ? stat
                           : markers;
    ad_cli_error(cmd, "%s: %s", file, err.message);
    return 1;
  }
  if (!ad_cli_torques_csv_write(outp, a, unc)) {
    ad_cli_error(cmd, _("%s: cannot write the file"), outp);
    ad_unc_free(unc);
    ad_cli_real_trial_clear(&rt);
    ad_analysis_free(a);
    return 1;
  }
  int n_sing = 0;
  for (size_t i = 0; i < a->n_frames; i++)
    n_sing += a->near_singular[i];
  const AdStaticTrial *s = &a->static_trial;
  /* TRANSLATORS: segment lengths in metres and the valgus angle in degrees */
  printf(_("static trial: upper arm %.3f m, forearm %.3f m, hand %.3f m, valgus angle %.1f°\n"),
         s->length_m[0], s->length_m[1], s->length_m[2], s->alpha_rad * 180.0 / AD_PI);
  ad_cli_static_conventions(stdout, a);
  /* TRANSLATORS: the smoothing cut-off range in hertz */
  printf(_("smoothing: effective cut-off %.1f–%.1f Hz\n"), a->kin->cutoff_min_hz,
         a->kin->cutoff_max_hz);
  if (a->n_rejected > 0)
    printf(_("%zu segment-frames with collinear markers treated as missing\n"), a->n_rejected);
  printf(_("%d of %zu frames analysed, %zu excluded, %d near-singular; written to %s\n"),
         a->n_valid, a->n_frames, a->n_frames - (size_t)a->n_valid, n_sing, outp);
  ad_cli_real_trial_report(stdout, cmd, a, &o, &rt);
  ad_cli_real_trial_clear(&rt);
  ad_cli_exclusions_print(stdout, a);
  AdCliSummary sum;
  memset(&sum, 0, sizeof sum);
  if (summary) {
    so.sex = o.sex;
    so.side = o.side;
    int src = ad_cli_summary_compute(&sum, cmd, a, &so);
    sum.unc = unc; /* the bands go into S.json too */
    sum.unc_opt = &uo;
    if (src != 0 || (summary && ad_cli_summary_write_json(&sum, cmd, summary) != 0)) {
      ad_cli_summary_clear(&sum);
      ad_unc_free(unc);
      ad_analysis_free(a);
      return 1;
    }
    /* TRANSLATORS: the JSON file of the trial's metrics */
    printf(_("metrics written to %s\n"), summary);
  }
  int rc = trial_id ? ad_cli_db_store_analysis(g, cmd, trial_id, a, unc, argc, argv) : 0;
  ad_cli_summary_clear(&sum);
  ad_unc_free(unc);
  ad_analysis_free(a);
  return rc;
}
