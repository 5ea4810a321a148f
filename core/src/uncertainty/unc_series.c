/* unc_series.c — the names and values the uncertainty stage puts bands on
 * (the 22 series of uncertainty.h), its sources' names, its defaults, and
 * the marker noise estimated from the data.
 *
 * Pipeline position: helpers of the uncertainty stage (monte_carlo.c).
 */
#include "armdyn/uncertainty.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/workspace.h"
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const source_names[AD_UNC_N_SOURCES] = {"markers", "calibration", "static",
                                                           "anthropometry"};

const char *ad_unc_source_name(int index)
{
  return index >= 0 && index < AD_UNC_N_SOURCES ? source_names[index] : NULL;
}

AdStatus ad_unc_sources_parse(const char *list, unsigned *bits, AdError *err)
{
  *bits = 0;
  const char *p = list;
  while (p && *p) {
    const char *comma = strchr(p, ',');
    size_t len = comma ? (size_t)(comma - p) : strlen(p);
    int found = -1;
    for (int k = 0; k < AD_UNC_N_SOURCES; k++)
      if (strlen(source_names[k]) == len && strncmp(p, source_names[k], len) == 0)
        found = k;
    if (found < 0)
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "unknown uncertainty source '%.*s' (markers, calibration, static, "
                          "anthropometry)",
                          (int)len, p);
    *bits |= 1u << found;
    p = comma ? comma + 1 : NULL;
  }
  if (*bits == 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "no uncertainty source given");
  return AD_OK;
}

double ad_unc_series_value(const AdAnalysis *a, size_t f, int k)
{
  if (f >= a->n_frames || !a->valid[f] || k < 0 || k >= AD_UNC_N_SERIES)
    return NAN;
  if (k < AD_UNC_SERIES_MOMENT)
    return a->torque[f * AD_NTORQUE + (size_t)k];
  if (k < AD_UNC_SERIES_ANGLE) {
    const AdJointMoments *m = &a->moments[f];
    const double v[7] = {m->shoulder_flexion, m->shoulder_abduction, m->shoulder_int_rotation,
                         m->elbow_flexion,    m->elbow_pronation,    m->wrist_flexion,
                         m->wrist_radial_dev};
    return v[k - AD_UNC_SERIES_MOMENT];
  }
  if (k < AD_UNC_SERIES_HAND_SPEED)
    return a->angle[f * AD_N_JOINT_ANGLES + (size_t)(k - AD_UNC_SERIES_ANGLE)];
  return a->hand_speed[f];
}

/* The volume of the hull of p's points where use is 1 (NULL: all); NaN
 * when it cannot be built. */
static double hull_volume(const AdVec3 *p, const unsigned char *use, size_t n)
{
  AdHull *h = NULL;
  double v = NAN;
  if (ad_hull_build(&h, p, use, n, NULL) == AD_OK)
    v = h->volume_m3;
  ad_hull_free(h);
  return v;
}

double ad_unc_workspace_volume(const AdAnalysis *a, const unsigned char *frames)
{
  unsigned char *use = malloc(a->n_frames + 1);
  if (!use)
    return NAN;
  for (size_t f = 0; f < a->n_frames; f++)
    use[f] = a->valid[f] && (!frames || frames[f]);
  double v = hull_volume(a->hand_lab, use, a->n_frames);
  free(use);
  return v;
}

AdUncHulls *ad_unc_hulls_new(const AdAnalysis *nominal, const unsigned char *frames,
                             double *peaks)
{
  size_t cap = 0;
  for (size_t f = 0; f < nominal->n_frames; f++)
    cap += !frames || frames[f];
  AdUncHulls *h = calloc(1, sizeof *h);
  if (!h)
    return NULL;
  h->cap = cap;
  h->peaks = peaks;
  h->pts = malloc(sizeof(AdVec3) * (cap * AD_UNC_HULL_SAMPLES + 1));
  h->n = malloc(sizeof(int) * AD_UNC_HULL_SAMPLES);
  if (!h->pts || !h->n) {
    ad_unc_hulls_free(h);
    return NULL;
  }
  for (int i = 0; i < AD_UNC_HULL_SAMPLES; i++)
    h->n[i] = -1;
  return h;
}

void ad_unc_hulls_free(AdUncHulls *h)
{
  if (!h)
    return;
  free(h->pts);
  free(h->n);
  free(h);
}

/* The points ad_unc_workspace_volume gives the hull, in the same order
 * (ad_hull_build keeps the finite ones of them, so the same volume). */
void ad_unc_hulls_keep(AdUncHulls *h, const AdAnalysis *a, const unsigned char *frames, int i)
{
  AdVec3 *p = h->pts + (size_t)i * h->cap;
  int m = 0;
  for (size_t f = 0; f < a->n_frames && (size_t)m < h->cap; f++)
    if (a->valid[f] && (!frames || frames[f]))
      p[m++] = a->hand_lab[f];
  h->n[i] = m;
}

static void hull_task(void *arg, int i)
{
  AdUncHulls *h = arg;
  h->peaks[(size_t)i * AD_UNC_STRIDE + 2 * NS] =
      hull_volume(h->pts + (size_t)i * h->cap, NULL, (size_t)h->n[i]);
}

int ad_unc_hull_tasks(AdUncTask *t, AdUncHulls *h)
{
  int n = 0;
  for (int i = 0; h && i < AD_UNC_HULL_SAMPLES; i++)
    if (h->n[i] >= 0)
      t[n++] = (AdUncTask){hull_task, h, i};
  return n;
}

unsigned char *ad_unc_hull_frames(const AdAnalysis *a, double depth_m)
{
  AdHull *h = NULL;
  if (ad_hull_build(&h, a->hand_lab, a->valid, a->n_frames, NULL) != AD_OK)
    return NULL;
  unsigned char *m = malloc(a->n_frames + 1);
  for (size_t f = 0; m && f < a->n_frames; f++)
    m[f] = a->valid[f] && ad_hull_margin(h, a->hand_lab[f]) < depth_m;
  ad_hull_free(h);
  return m;
}

AdUncOptions ad_unc_default_options(void)
{
  AdUncOptions o;
  memset(&o, 0, sizeof o);
  o.n_samples = 200;
  o.seed = 1;
  o.sources = AD_UNC_MARKERS | AD_UNC_STATIC | AD_UNC_ANTHROPOMETRY;
  o.spread = ad_anthro_spread_default();
  o.n_threads = 2;
  o.level = 0.95;
  o.method = AD_UNC_METHOD_MC;
  /* issue 16: the linearised samples (rts_gains.c, rts_levels.c: 16 pilots and their
   * whole ÷ linear variance ratio), half the instructions of whole samples (setting 1) and
   * as well calibrated: 64 realisations of the 10 RTS conditions, 70 of 70 components within
   * 90–98 % (README "Uncertainty") */
  o.rts_nominal_levels = 3;
  return o;
}

void ad_unc_free(AdUncResult *r)
{
  if (!r)
    return;
  free(r->lo);
  free(r->hi);
  free(r->sd);
  free(r);
}

/* The smoothed values s (valid where `valid`) smoothed once more with the
 * smoothing the data got (GCV's choice as a fixed cut-off), into `twice`'s
 * coordinate i·3 + c for the frames both smoothings kept. */
static void smooth_again(AdTrc *twice, size_t m, int c, AdSmoother *w, const AdSmoothOptions *smooth,
                         const AdSmoothReport *rep, double rate_hz, size_t n, const double *s,
                         const unsigned char *valid, double *s2, unsigned char *valid2)
{
  AdSmoothOptions o2 = *smooth;
  if (o2.method == AD_SMOOTH_SPLINE_GCV) {
    o2.method = AD_SMOOTH_SPLINE_CUTOFF;
    o2.cutoff_hz = rep->cutoff_hz;
  }
  AdSmoothReport rep2;
  if (!(o2.cutoff_hz > 0.0 && o2.cutoff_hz < 0.4 * rate_hz) ||
      ad_smooth(w, &o2, rate_hz, n, s, valid, s2, NULL, NULL, valid2, &rep2, NULL) != AD_OK)
    return;
  for (size_t f = 0; f < n; f++)
    if (valid[f] && valid2[f])
      twice->xyz_m[(f * twice->n_markers + m) * 3 + (size_t)c] = s2[f];
}

AdStatus ad_unc_smooth_markers(double *sigma_m, AdTrc *smoothed, AdTrc *twice, double *cutoff_hz,
                               const AdTrc *trc, const AdProtocol *p, const AdSmoothOptions *smooth,
                               AdError *err)
{
  size_t n = trc->n_frames;
  for (size_t i = 0; cutoff_hz && i < trc->n_markers * 3; i++)
    cutoff_hz[i] = NAN;
  AdSmoother *w = ad_smoother_new(n < 4 ? 4 : n);
  double *y = malloc(sizeof(double) * (n + 1)), *s = malloc(sizeof(double) * (n + 1));
  double *s2 = malloc(sizeof(double) * (n + 1));
  unsigned char *present = malloc(n + 1), *valid = malloc(n + 1), *valid2 = malloc(n + 1);
  AdStatus st = AD_OK;
  if (!w || !y || !s || !s2 || !present || !valid || !valid2) {
    st = ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
    goto done;
  }
  double rss = 0.0, dof_left = 0.0;
  /* The 9 dynamic markers, and the shoulder marker when the dynamic trial
   * follows it (the moving shoulder, moving_base.h). */
  for (int r = AD_MK_SHOULDER; r < AD_MK_N_ROLES; r++) {
    if (r > AD_MK_SHOULDER && r < AD_MK_DYNAMIC)
      continue;
    int m = ad_trc_find(trc, p->name[r]);
    if (m < 0 && r == AD_MK_SHOULDER)
      continue;
    if (m < 0) {
      st = ad_error_set(err, AD_ERR_BAD_INPUT, "marker %s is not in the dynamic trial",
                        p->name[r]);
      goto done;
    }
    for (int c = 0; c < 3; c++) {
      size_t n_present = 0;
      for (size_t f = 0; f < n; f++) {
        size_t i = f * trc->n_markers + (size_t)m;
        present[f] = trc->valid[i] && isfinite(trc->xyz_m[i * 3 + (size_t)c]);
        y[f] = present[f] ? trc->xyz_m[i * 3 + (size_t)c] : 0.0;
        n_present += present[f];
      }
      AdSmoothReport rep;
      if (ad_smooth(w, smooth, trc->rate_hz, n, y, present, s, NULL, NULL, valid, &rep, NULL) !=
          AD_OK)
        continue;
      size_t used = 0;
      for (size_t f = 0; f < n; f++)
        if (present[f] && valid[f]) {
          rss += (y[f] - s[f]) * (y[f] - s[f]);
          used++;
          if (smoothed)
            smoothed->xyz_m[(f * trc->n_markers + (size_t)m) * 3 + (size_t)c] = s[f];
        }
      if (cutoff_hz)
        cutoff_hz[(size_t)m * 3 + (size_t)c] = rep.cutoff_hz;
      if (twice)
        smooth_again(twice, (size_t)m, c, w, smooth, &rep, trc->rate_hz, n, s, valid, s2, valid2);
      /* tr(I − A) of the runs: the longest run's dof scaled to all of them. */
      double dof = rep.dof > 0.0 && rep.n_runs > 1 ? rep.dof * (double)used / (double)n_present
                                                    : rep.dof;
      if ((double)used > dof)
        dof_left += (double)used - dof;
    }
  }
  if (!(dof_left > 0.0)) {
    st = ad_error_set(err, AD_ERR_DEGENERATE,
                      "cannot estimate the marker noise: no dynamic marker could be smoothed");
    goto done;
  }
  *sigma_m = sqrt(rss / dof_left);
done:
  ad_smoother_free(w);
  free(y);
  free(s);
  free(s2);
  free(present);
  free(valid);
  free(valid2);
  return st;
}

AdStatus ad_unc_estimate_marker_noise(double *sigma_m, const AdTrc *trc, const AdProtocol *p,
                                      const AdSmoothOptions *smooth, AdError *err)
{
  return ad_unc_smooth_markers(sigma_m, NULL, NULL, NULL, trc, p, smooth, err);
}
