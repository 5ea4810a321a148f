/* cli-exclusions.c — `analyse`: why frames were excluded, for people
 * (translated lines on stdout) and for programs (the JSON member and the
 * CSV column, in the core's tokens). See cli-exclusions.h.
 */
#include "cli-exclusions.h"

#include "cli.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

void ad_cli_thorax_cells(FILE *f, const AdAnalysis *a, size_t frame)
{
  if (a->thorax_angle && frame == SIZE_MAX)
    fprintf(f, ",shoulder_flexion_thorax_deg,shoulder_abduction_thorax_deg,"
               "shoulder_rotation_thorax_deg");
  for (int j = 0; a->thorax_angle && frame != SIZE_MAX && j < 3; j++) {
    double v = a->thorax_angle[3 * frame + (size_t)j];
    if (isfinite(v))
      fprintf(f, ",%.6f", v * 180.0 / AD_PI);
    else
      fprintf(f, ",");
  }
}

static const char *segment_label(int s)
{
  static const char *const names[3] = {N_("upper arm"), N_("forearm"), N_("hand")};
  return s >= 0 && s < 3 ? _(names[s]) : "";
}

/* The missing markers' names, space separated. */
static void missing_names(char *buf, size_t size, const AdExclusion *e, const AdProtocol *p)
{
  size_t len = 0;
  buf[0] = '\0';
  for (int k = 0; k < e->n_markers && len + 1 < size; k++)
    if (e->missing & (1u << k))
      len += (size_t)snprintf(buf + len, size - len, "%s%s", len ? " " : "",
                              ad_protocol_marker(p, e->segment, k));
}

static void sentence(char *buf, size_t size, const AdExclusion *e, const AdProtocol *p)
{
  char names[AD_SEG_MARKERS_MAX * AD_MARKER_NAME_MAX];
  switch (e->code) {
  case AD_EXCL_GAP:
    missing_names(names, sizeof names, e, p);
    /* TRANSLATORS: segment, marker names, markers seen, markers of the segment */
    snprintf(buf, size, _("%s: %s missing (%d of %d markers seen) for longer than a gap is filled"),
             segment_label(e->segment), names, e->min_seen, e->n_markers);
    break;
  case AD_EXCL_COLLINEAR:
    snprintf(buf, size, _("%s: the markers seen lie on a line"), segment_label(e->segment));
    break;
  case AD_EXCL_RESIDUAL:
    /* TRANSLATORS: segment, RMS residual and its limit in millimetres */
    snprintf(buf, size,
             _("%s: the markers do not fit rigidly (RMS residual %.1f mm, limit %.0f mm)"),
             segment_label(e->segment), e->value_m * 1e3, AD_POSE_MAX_RESIDUAL_M * 1e3);
    break;
  case AD_EXCL_SHORT_RUN:
    snprintf(buf, size, _("%s: too few frames between gaps to smooth"),
             segment_label(e->segment));
    break;
  case AD_EXCL_MODEL_FIT:
    if (isfinite(e->value_m))
      /* TRANSLATORS: a distance in millimetres */
      snprintf(buf, size,
               _("the arm model does not fit the markers (the arm's shoulder point is up to "
                 "%.0f mm from the static shoulder centre)"),
               e->value_m * 1e3);
    else
      snprintf(buf, size, "%s", _("the arm model does not fit the markers"));
    break;
  default:
    snprintf(buf, size, "%s", _("the equations of motion (eq. 30) could not be solved"));
  }
}

/* Frames where marker k of segment s was left out as an outlier. */
static size_t outlier_frames(const AdAnalysis *a, int s, int k)
{
  size_t n = 0;
  for (size_t f = 0; f < a->n_frames; f++)
    n += (a->seg_check[3 * f + (size_t)s].outlier >> k) & 1u;
  return n;
}

void ad_cli_exclusions_print(FILE *f, const AdAnalysis *a)
{
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < a->static_trial.n_seg_markers[s]; k++) {
      size_t n = outlier_frames(a, s, k);
      if (n > 0)
        /* TRANSLATORS: marker, segment, frames, the limit in millimetres */
        fprintf(f, _("  marker %s (%s) left out as an outlier in %zu frames (more than %.0f mm "
                     "from its place on the segment)\n"),
                ad_protocol_marker(&a->protocol, s, k), segment_label(s), n,
                AD_POSE_MAX_RESIDUAL_M * 1e3);
    }
  enum { SHOWN = 12 };
  for (size_t i = 0; i < a->n_exclusions && i < SHOWN; i++) {
    const AdExclusion *e = &a->exclusions[i];
    char why[AD_EXCLUSION_TEXT_MAX];
    sentence(why, sizeof why, e, &a->protocol);
    /* TRANSLATORS: first and last frame (1-based), their times in seconds, the reason */
    fprintf(f, _("  excluded frames %zu–%zu (%.3f–%.3f s): %s\n"), e->first + 1, e->last + 1,
            a->time_s[e->first], a->time_s[e->last], why);
  }
  if (a->n_exclusions > SHOWN)
    fprintf(f, _("  … and %zu more excluded stretches (see the excluded_reason column)\n"),
            a->n_exclusions - SHOWN);
}

static const char *score_parent_label(int parent)
{
  return parent == AD_SCORE_PARENT_THORAX     ? _("the thorax")
         : parent == AD_SCORE_PARENT_ACROMION ? _("the acromion marker's displacement")
                                              : _("the lab");
}

void ad_cli_static_conventions(FILE *f, const AdAnalysis *a)
{
  double alpha = a->static_trial.alpha_rad * 180.0 / AD_PI, carry = 90.0 - alpha;
  /* TRANSLATORS: the valgus angle and the carrying angle, degrees */
  fprintf(f,
          _("  valgus angle %.1f°: between the elbow's flexion axis (pointing medially) and the "
            "forearm's long axis (wrist to elbow); 90° = the forearm in line with the arm, below "
            "90° = valgus, above = varus, 180° = the forearm along the flexion axis with the "
            "wrist medial; here a carrying angle of %.1f° %s\n"),
          alpha, fabs(carry), carry >= 0.0 ? _("valgus") : _("varus"));
  if (a->protocol.shoulder_method == AD_SHOULDER_CENTRE_SCORE) {
    AdVec3 off = ad_v3_sub(a->static_trial.origin_lab, a->static_trial.acromion_lab);
    /* TRANSLATORS: the parent (the lab, …), frames used, distance in millimetres, acromion
       marker, RMS residual in millimetres */
    fprintf(f,
            _("  shoulder centre: SCoRE (Ehrig et al. 2006) relative to %s from %zu frames, "
              "%.1f mm from the acromion marker %s, RMS residual %.1f mm\n"),
            score_parent_label(a->score.parent), a->score.n_frames, ad_v3_norm(off) * 1e3,
            a->protocol.name[AD_MK_SHOULDER], a->score.rms_m * 1e3);
  }
  if (a->neutral != AD_NEUTRAL_STATIC)
    return;
  const double *s = a->static_angle, k = 180.0 / AD_PI;
  /* TRANSLATORS: the seven joint angles of the static posture, degrees */
  fprintf(f,
          _("  angles relative to the static posture (--neutral static); its angles: shoulder "
            "flexion %.1f°, abduction %.1f°, rotation %.1f°, elbow flexion %.1f°, pronation "
            "%.1f°, wrist flexion %.1f°, radial deviation %.1f°\n"),
          s[0] * k, s[1] * k, s[2] * k, s[3] * k, s[4] * k, s[5] * k, s[6] * k);
}

static void vec_member(JsonBuilder *b, const char *key, AdVec3 v)
{
  json_builder_set_member_name(b, key);
  json_builder_begin_array(b);
  json_builder_add_double_value(b, v.x);
  json_builder_add_double_value(b, v.y);
  json_builder_add_double_value(b, v.z);
  json_builder_end_array(b);
}

/* The static trial's conventions: shoulder centre, valgus, neutral. */
static void static_json(JsonBuilder *b, const AdAnalysis *a)
{
  const AdStaticTrial *st = &a->static_trial;
  json_builder_set_member_name(b, "static_trial");
  json_builder_begin_object(b);
  json_builder_set_member_name(b, "shoulder_method");
  json_builder_add_string_value(b, a->protocol.shoulder_method == AD_SHOULDER_CENTRE_SCORE ? "score"
                                                                                   : "acromion");
  vec_member(b, "shoulder_centre_lab_m", st->origin_lab);
  vec_member(b, "acromion_lab_m", st->acromion_lab);
  if (a->protocol.shoulder_method == AD_SHOULDER_CENTRE_SCORE) {
    json_builder_set_member_name(b, "score_frames");
    json_builder_add_int_value(b, (gint64)a->score.n_frames);
    json_builder_set_member_name(b, "score_parent");
    json_builder_add_string_value(b, a->score.parent == AD_SCORE_PARENT_THORAX     ? "thorax"
                                     : a->score.parent == AD_SCORE_PARENT_ACROMION ? "acromion"
                                                                                    : "lab");
    json_builder_set_member_name(b, "score_rms_mm");
    json_builder_add_double_value(b, a->score.rms_m * 1e3);
  }
  json_builder_set_member_name(b, "valgus_angle_deg");
  json_builder_add_double_value(b, st->alpha_rad * 180.0 / AD_PI);
  json_builder_set_member_name(b, "carrying_angle_valgus_deg");
  json_builder_add_double_value(b, 90.0 - st->alpha_rad * 180.0 / AD_PI);
  json_builder_set_member_name(b, "neutral");
  json_builder_add_string_value(b, a->neutral == AD_NEUTRAL_STATIC ? "static" : "anatomical");
  json_builder_end_object(b);
}

void ad_cli_exclusions_json(JsonBuilder *b, const AdAnalysis *a)
{
  static_json(b, a);
  json_builder_set_member_name(b, "exclusions");
  json_builder_begin_array(b);
  for (size_t i = 0; i < a->n_exclusions; i++) {
    const AdExclusion *e = &a->exclusions[i];
    char text[AD_EXCLUSION_TEXT_MAX];
    json_builder_begin_object(b);
    json_builder_set_member_name(b, "first_frame");
    json_builder_add_int_value(b, (gint64)e->first + 1);
    json_builder_set_member_name(b, "last_frame");
    json_builder_add_int_value(b, (gint64)e->last + 1);
    json_builder_set_member_name(b, "from_s");
    json_builder_add_double_value(b, a->time_s[e->first]);
    json_builder_set_member_name(b, "to_s");
    json_builder_add_double_value(b, a->time_s[e->last]);
    json_builder_set_member_name(b, "n_frames");
    json_builder_add_int_value(b, (gint64)(e->last - e->first + 1));
    json_builder_set_member_name(b, "reason");
    json_builder_add_string_value(b, ad_exclusion_code_name(e->code));
    json_builder_set_member_name(b, "segment");
    if (e->segment >= 0)
      json_builder_add_string_value(b, ad_exclusion_segment_token(e->segment));
    else
      json_builder_add_null_value(b);
    json_builder_set_member_name(b, "markers_missing");
    json_builder_begin_array(b);
    for (int k = 0; k < e->n_markers; k++)
      if (e->missing & (1u << k))
        json_builder_add_string_value(b, ad_protocol_marker(&a->protocol, e->segment, k));
    json_builder_end_array(b);
    if (e->code == AD_EXCL_GAP) {
      json_builder_set_member_name(b, "min_seen");
      json_builder_add_int_value(b, e->min_seen);
    }
    if (e->segment >= 0) {
      json_builder_set_member_name(b, "n_markers");
      json_builder_add_int_value(b, e->n_markers);
    }
    json_builder_set_member_name(b, "value_mm");
    if (isfinite(e->value_m))
      json_builder_add_double_value(b, e->value_m * 1e3);
    else
      json_builder_add_null_value(b);
    ad_exclusion_format(text, sizeof text, e, &a->protocol);
    json_builder_set_member_name(b, "text");
    json_builder_add_string_value(b, text);
    json_builder_end_object(b);
  }
  json_builder_end_array(b);
  json_builder_set_member_name(b, "outliers");
  json_builder_begin_array(b);
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < a->static_trial.n_seg_markers[s]; k++) {
      size_t n = outlier_frames(a, s, k);
      if (n == 0)
        continue;
      json_builder_begin_object(b);
      json_builder_set_member_name(b, "marker");
      json_builder_add_string_value(b, ad_protocol_marker(&a->protocol, s, k));
      json_builder_set_member_name(b, "segment");
      json_builder_add_string_value(b, ad_exclusion_segment_token(s));
      json_builder_set_member_name(b, "n_frames");
      json_builder_add_int_value(b, (gint64)n);
      json_builder_end_object(b);
    }
  json_builder_end_array(b);
}

void ad_cli_exclusions_cell(char *buf, size_t size, const AdAnalysis *a, size_t f,
                            size_t *cursor)
{
  buf[0] = '\0';
  while (*cursor < a->n_exclusions && a->exclusions[*cursor].last < f)
    (*cursor)++;
  if (!(*cursor < a->n_exclusions && a->exclusions[*cursor].first <= f))
    return;
  char text[AD_EXCLUSION_TEXT_MAX];
  ad_exclusion_format(text, sizeof text, &a->exclusions[*cursor], &a->protocol);
  if (!strpbrk(text, ",\"\r\n")) {
    snprintf(buf, size, "%s", text);
    return;
  }
  /* A marker name with a comma or quote (TRC names may have them): quoted. */
  size_t k = 0;
  buf[k++] = '"';
  for (const char *c = text; *c && k + 3 < size; c++) {
    if (*c == '"')
      buf[k++] = '"';
    buf[k++] = *c;
  }
  buf[k++] = '"';
  buf[k] = '\0';
}
