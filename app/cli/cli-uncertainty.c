/* cli-uncertainty.c — the CLI side of the uncertainty stage (see
 * cli-uncertainty.h): options, printing, band columns and JSON.
 *
 * Column names are those of torques.csv (cmd-analyse.c) with _lo and _hi
 * appended; angles in degrees as there, the rest in SI units.
 */
#include "cli.h"
#include "cli-torques-csv.h"
#include "cli-uncertainty.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const columns[AD_UNC_N_SERIES] = {
    "T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2", AD_CLI_MOMENT_COLUMNS,
    AD_CLI_ANGLE_COLUMNS, "hand_speed_m_s"};

/* Series unit (SI) → column unit. */
static double scale(int k)
{
  return k >= AD_UNC_SERIES_ANGLE && k < AD_UNC_SERIES_HAND_SPEED ? 180.0 / AD_PI : 1.0;
}

void ad_cli_unc_options_init(AdCliUncOptions *u)
{
  u->n_samples = 0;
  u->seed = 1;
  u->sources = NULL;
  u->marker_noise_mm = NAN;
  u->method = AD_UNC_METHOD_MC;
  u->method_given = 0;
}

void ad_cli_unc_usage(FILE *f)
{
  fprintf(f, "%s",
          _("         [--uncertainty N]  95 % bands from N Monte Carlo samples (2 to 100000)\n"
            "         [--seed S]  their random seed (default 1: the same bands every run)\n"
            "         [--sources markers,calibration,static,anthropometry]  the errors\n"
            "                        to propagate (default: all the input allows;\n"
            "                        calibration with --trial and --static-trial)\n"
            "         [--marker-noise MM]  marker noise per coordinate (default: estimated\n"
            "                        from the data)\n"));
  fprintf(f, "%s",
          _("         [--uncertainty-method mc|linear]  the marker noise's spread by Monte\n"
            "                        Carlo (default), or to first order (faster; the other\n"
            "                        errors and the smoothing's bias from 50 samples)\n"));
}

int ad_cli_unc_parse(const char *opt, const char *v, AdCliUncOptions *u, int *ok)
{
  char *end;
  if (strcmp(opt, "--uncertainty") == 0) {
    long n = strtol(v, &end, 10);
    *ok = *v && *end == '\0' && n >= 2 && n <= 100000;
    u->n_samples = (int)n;
  } else if (strcmp(opt, "--seed") == 0) {
    u->seed = g_ascii_strtoull(v, &end, 10);
    *ok = *v && *end == '\0' && v[0] != '-';
  } else if (strcmp(opt, "--sources") == 0) {
    u->sources = v;
    *ok = 1;
  } else if (strcmp(opt, "--uncertainty-method") == 0) {
    *ok = strcmp(v, "mc") == 0 || strcmp(v, "linear") == 0;
    u->method = strcmp(v, "linear") == 0 ? AD_UNC_METHOD_LINEAR : AD_UNC_METHOD_MC;
    u->method_given = 1;
  } else if (strcmp(opt, "--marker-noise") == 0) {
    u->marker_noise_mm = strtod(v, &end);
    *ok = *v && *end == '\0' && isfinite(u->marker_noise_mm) && u->marker_noise_mm > 0.0 &&
          u->marker_noise_mm < 100.0;
  } else {
    return 0;
  }
  return 1;
}

int ad_cli_unc_options(const char *cmd, const AdCliUncOptions *u, int video, AdUncOptions *uo)
{
  *uo = ad_unc_default_options();
  AdError err;
  ad_error_clear(&err);
  uo->n_samples = u->n_samples;
  uo->seed = u->seed;
  uo->method = u->method;
  uo->sensitivity_samples = u->n_samples / 4 > 20 ? u->n_samples / 4 : 20;
  if (video)
    uo->sources |= AD_UNC_CALIBRATION; /* all that the input allows */
  if (u->sources && ad_unc_sources_parse(u->sources, &uo->sources, &err) != AD_OK) {
    ad_cli_error(cmd, _("invalid value '%s' for --sources: %s"), u->sources, err.message);
    return 2;
  }
  if ((uo->sources & AD_UNC_CALIBRATION) && !video) {
    ad_cli_error(cmd, "%s",
                 _("--sources calibration: 3D marker input (TRC) has no calibration; use "
                   "markers, static, anthropometry"));
    return 2;
  }
  if (!isnan(u->marker_noise_mm)) {
    if (video) {
      ad_cli_error(cmd, "%s",
                   _("--marker-noise: digitised trials' noise is measured on their points, "
                     "in pixels"));
      return 2;
    }
    uo->marker_noise_m = u->marker_noise_mm * 1e-3;
  }
  return 0;
}

int ad_cli_unc_run(AdUncResult **out, const char *cmd, const AdCliUncOptions *u,
                   const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                   const AdAnalysisOptions *o)
{
  AdUncOptions uo;
  int rc = ad_cli_unc_options(cmd, u, 0, &uo);
  if (rc)
    return rc;
  AdError err;
  ad_error_clear(&err);
  if (ad_unc_run(out, a, st, dy, o, &uo, &err) != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    return 1;
  }
  ad_cli_unc_print(*out, u);
  return 0;
}

void ad_cli_unc_print(const AdUncResult *r, const AdCliUncOptions *u)
{
  char list[128] = "";
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    if (r->sources & (1u << s)) {
      if (list[0])
        g_strlcat(list, ", ", sizeof list);
      g_strlcat(list, ad_unc_source_name(s), sizeof list);
    }
  if (r->method == AD_UNC_METHOD_LINEAR)
    /* TRANSLATORS: samples, failed samples, the seed, the list of sources */
    printf(_("uncertainty: the marker noise to first order, the rest and the smoothing's bias "
             "from %d Monte Carlo samples (%d failed), seed %llu, sources %s; 95 %% bands\n"),
           r->n_samples, r->n_failed, (unsigned long long)u->seed, list);
  else
    /* TRANSLATORS: samples, failed samples, the seed, the list of sources */
    printf(_("uncertainty: %d Monte Carlo samples (%d failed), seed %llu, sources %s; 95 %% "
             "bands\n"),
           r->n_samples, r->n_failed, (unsigned long long)u->seed, list);
  if ((r->sources & AD_UNC_MARKERS) && r->n_cams > 0 && r->sigma_px[0] == r->sigma_px[1]) {
    /* Two cameras leave one degree of freedom per point, shared by both:
     * the residual gives one figure for the pair (ad-trial-unc.c). */
    /* TRANSLATORS: the digitisation noise, in pixels, one figure for both cameras */
    printf(_("pixel noise: %.2f px per coordinate in each camera, pooled over the cameras "
             "from the points' reprojection residual\n"),
           r->sigma_px[0]);
  } else if ((r->sources & AD_UNC_MARKERS) && r->n_cams > 0) {
    /* TRANSLATORS: the digitisation noise of the first two cameras, in pixels */
    printf(_("pixel noise: %.2f px (camera 1), %.2f px (camera 2) per coordinate, from the "
             "points' reprojection residual\n"),
           r->sigma_px[0], r->sigma_px[1]);
  } else if (r->sources & AD_UNC_MARKERS) {
    if (r->marker_noise_estimated)
      /* TRANSLATORS: the marker noise and the fit residual, in millimetres */
      printf(_("marker noise: %.2f mm per coordinate, estimated from the smoothing residuals "
               "(segment-fit residual %.2f mm RMS); --marker-noise MM sets it\n"),
             r->marker_noise_m * 1e3, r->fit_residual_m * 1e3);
    else
      printf(_("marker noise: %.2f mm per coordinate, as given\n"), r->marker_noise_m * 1e3);
  }
  if (r->sources & AD_UNC_CALIBRATION)
    /* TRANSLATORS: the calibration fit's residual of the first two cameras, in pixels */
    printf(_("calibration: each camera's DLT re-drawn from its cube clicks (fit residual "
             "%.2f px, %.2f px)\n"),
           r->calib_sigma_px[0], r->calib_sigma_px[1]);
  if (r->sources & AD_UNC_STATIC)
    printf(_("static trial: %.2f mm per coordinate and frame, from its frame-to-frame "
             "scatter\n"),
           r->static_noise_m * 1e3);
  printf("%s", _("sensitivity (share of each result's variance by source):\n"));
  printf("  %-28s", _("result"));
  /* the calibration's column only when it was run */
  unsigned shown = r->sources & AD_UNC_CALIBRATION ? ~0u : ~(unsigned)AD_UNC_CALIBRATION;
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    if (shown & (1u << s))
      printf(" %14s", ad_unc_source_name(s));
  printf("  %s\n", _("dominant"));
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    printf("  %-28s", columns[k]);
    for (int s = 0; s < AD_UNC_N_SOURCES; s++) {
      if (!(shown & (1u << s)))
        continue;
      if (isfinite(r->share[s][k]))
        printf(" %12.0f %%", 100.0 * r->share[s][k]);
      else
        printf(" %14s", "-");
    }
    printf("  %s\n", r->dominant[k] >= 0 ? ad_unc_source_name(r->dominant[k]) : "-");
  }
}

void ad_cli_unc_csv_header(FILE *f)
{
  for (int k = 0; k < AD_UNC_N_SERIES; k++)
    fprintf(f, ",%s_lo,%s_hi", columns[k], columns[k]);
}

void ad_cli_unc_csv_row(FILE *f, const AdUncResult *u, size_t frame)
{
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    size_t i = frame * AD_UNC_N_SERIES + (size_t)k;
    if (frame < u->n_frames && isfinite(u->lo[i]) && isfinite(u->hi[i]))
      fprintf(f, ",%.9g,%.9g", u->lo[i] * scale(k), u->hi[i] * scale(k));
    else
      fprintf(f, ",,");
  }
}

static void num(JsonBuilder *b, const char *key, double v)
{
  json_builder_set_member_name(b, key);
  if (isfinite(v))
    json_builder_add_double_value(b, v);
  else
    json_builder_add_null_value(b);
}

void ad_cli_unc_json(JsonBuilder *b, const AdUncResult *u, const AdCliUncOptions *opt)
{
  json_builder_set_member_name(b, "uncertainty");
  json_builder_begin_object(b);
  json_builder_set_member_name(b, "method");
  json_builder_add_string_value(b, u->method == AD_UNC_METHOD_LINEAR ? "linear" : "mc");
  json_builder_set_member_name(b, "samples");
  json_builder_add_int_value(b, u->n_samples);
  json_builder_set_member_name(b, "failed");
  json_builder_add_int_value(b, u->n_failed);
  json_builder_set_member_name(b, "seed");
  json_builder_add_int_value(b, (gint64)opt->seed);
  num(b, "level", 0.95);
  json_builder_set_member_name(b, "sources");
  json_builder_begin_array(b);
  for (int s = 0; s < AD_UNC_N_SOURCES; s++)
    if (u->sources & (1u << s))
      json_builder_add_string_value(b, ad_unc_source_name(s));
  json_builder_end_array(b);
  num(b, "marker_noise_mm", u->marker_noise_m * 1e3);
  json_builder_set_member_name(b, "marker_noise_estimated");
  json_builder_add_boolean_value(b, u->marker_noise_estimated != 0);
  num(b, "static_noise_mm", u->static_noise_m * 1e3);
  num(b, "fit_residual_mm", u->fit_residual_m * 1e3);
  json_builder_set_member_name(b, "workspace_volume_cm3");
  json_builder_begin_object(b);
  num(b, "value", u->workspace_volume.value * 1e6);
  num(b, "lo", u->workspace_volume.lo * 1e6);
  num(b, "hi", u->workspace_volume.hi * 1e6);
  json_builder_end_object(b);
  /* Peak bands of every series, in its column's unit. */
  json_builder_set_member_name(b, "peaks");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    double c = scale(k);
    json_builder_set_member_name(b, columns[k]);
    json_builder_begin_object(b);
    num(b, "max", u->peak_max[k].value * c);
    num(b, "max_lo", u->peak_max[k].lo * c);
    num(b, "max_hi", u->peak_max[k].hi * c);
    num(b, "min", u->peak_min[k].value * c);
    num(b, "min_lo", u->peak_min[k].lo * c);
    num(b, "min_hi", u->peak_min[k].hi * c);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
  json_builder_set_member_name(b, "sensitivity");
  json_builder_begin_object(b);
  for (int k = 0; k < AD_UNC_N_SERIES; k++) {
    json_builder_set_member_name(b, columns[k]);
    json_builder_begin_object(b);
    for (int s = 0; s < AD_UNC_N_SOURCES; s++)
      if (isfinite(u->share[s][k]))
        num(b, ad_unc_source_name(s), u->share[s][k]);
    json_builder_set_member_name(b, "dominant");
    if (u->dominant[k] >= 0)
      json_builder_add_string_value(b, ad_unc_source_name(u->dominant[k]));
    else
      json_builder_add_null_value(b);
    json_builder_end_object(b);
  }
  json_builder_end_object(b);
  json_builder_end_object(b);
}
