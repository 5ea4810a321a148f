/* The window's Analyse (db ad_trial_analyse) stores uncertainty bands
 * (issue 16): on the demo store's calibrated, digitised session, the
 * record holds "<name>_lo" and "<name>_hi" beside every torque, clinical
 * moment, joint angle and the hand speed, with the value's unit and
 * sampling, each band holding its value and of positive width where the
 * frame is analysed (the results screen and the report shade them). */
#include "db-test.h"
#include "demo_store.h"

#include "ad-camera.h"
#include "ad-points.h"
#include "ad-trial-analyse.h"
#include "armdyn-db.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const AdSeries *series(const AdAnalysisRecord *r, const char *name)
{
  for (guint i = 0; i < r->series->len; i++)
    if (strcmp(((AdSeries *)r->series->pdata[i])->name, name) == 0)
      return r->series->pdata[i];
  return NULL;
}

/* The stored bands of series v's largest and smallest value ("max <name>",
 * "min <name>", schema 11): their nominal is that value over the analysed
 * frames (those with a frame band: the hand speed's series keeps the
 * others), and their band holds it. How much wider than the frame band at
 * the peak's frame it is gets printed (the README's figure), not asserted:
 * the Monte Carlo decides. */
static void check_extreme_bands(const AdAnalysisRecord *r, const AdSeries *v, const AdSeries *lo,
                                const AdSeries *hi)
{
  for (int sign = 1; sign >= -1; sign -= 2) {
    double best = NAN;
    gsize at = 0;
    for (gsize i = 0; i < v->n_samples; i++)
      if (isfinite(v->samples[i]) && isfinite(lo->samples[i]) &&
          (isnan(best) || sign * v->samples[i] > sign * best)) {
        best = v->samples[i];
        at = i;
      }
    g_autofree gchar *name = g_strdup_printf("%s %s", sign > 0 ? "max" : "min", v->name);
    const AdBand *b = ad_analysis_record_band(r, name);
    AD_CHECK_MSG(b != NULL, "no band %s", name);
    if (!b)
      continue;
    AD_CHECK_MSG(b->value == best, "%s: nominal %.17g, the series' %.17g", name, b->value, best);
    AD_CHECK_MSG(b->lo <= b->value && b->value <= b->hi && b->hi > b->lo, "%s: [%g, %g] of %g",
                 name, b->lo, b->hi, b->value);
    AD_CHECK(strcmp(b->unit, v->unit) == 0);
    printf("# %s: peak band %.4g wide, the frame's %.4g (x%.2f)\n", name, b->hi - b->lo,
             hi->samples[at] - lo->samples[at],
             (b->hi - b->lo) / (hi->samples[at] - lo->samples[at]));
  }
}

/* One demo store for both tests (making it is most of their time); the
 * second test changes its points, so it runs last. */
static gchar *demo_path;

static void test_analyse_stores_bands(void)
{
  static const char *const names[] = {
      "T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2",
      "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
      "elbow_flexion_moment", "elbow_pronation_moment", "wrist_flexion_moment",
      "wrist_radial_dev_moment", "shoulder_flexion", "shoulder_abduction",
      "shoulder_rotation", "elbow_flexion", "pronation", "wrist_flexion", "wrist_deviation",
      "hand_speed"};
  GError *err = NULL;
  AdDb *db = ad_db_open(demo_path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 st_id = 0, dy_id = 0;
  db_test_demo_trials(db, &st_id, &dy_id);
  AD_CHECK(st_id && dy_id);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  /* Every series banded whatever the count: 30 samples (ARMDYN_UNC_SAMPLES),
   * and the parameters say so; test_video_sources analyses with the 200. */
  g_setenv("ARMDYN_UNC_SAMPLES", "30", TRUE);
  gint64 id = ad_trial_analyse(db, dy_id, st_id, &o, "--mass=65\n", NULL, NULL, &err);
  g_unsetenv("ARMDYN_UNC_SAMPLES");
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdAnalysisRecord *rec = id > 0 ? ad_analysis_get(db, id, NULL) : NULL;
  AD_CHECK(rec != NULL);
  AD_CHECK_MSG(rec && rec->parameters && strstr(rec->parameters, "uncertainty-samples=30\n"),
               "the parameters do not say 30 samples");
  for (size_t k = 0; rec && k < G_N_ELEMENTS(names); k++) {
    g_autofree gchar *nlo = g_strdup_printf("%s_lo", names[k]);
    g_autofree gchar *nhi = g_strdup_printf("%s_hi", names[k]);
    const AdSeries *v = series(rec, names[k]), *lo = series(rec, nlo), *hi = series(rec, nhi);
    AD_CHECK_MSG(v && lo && hi, "%s: series or band missing", names[k]);
    if (!v || !lo || !hi)
      continue;
    AD_CHECK(lo->n_samples == v->n_samples && hi->n_samples == v->n_samples);
    AD_CHECK(strcmp(lo->unit, v->unit) == 0 && strcmp(hi->unit, v->unit) == 0);
    AD_CHECK(fabs(lo->t0_s - v->t0_s) < 1e-12 && fabs(lo->rate_hz - v->rate_hz) < 1e-12);
    int holds = 1, wide = 0, n = 0;
    for (gsize i = 0; i < v->n_samples && i < lo->n_samples && i < hi->n_samples; i++) {
      double x = v->samples[i];
      if (!isfinite(x) || !isfinite(lo->samples[i]))
        continue;
      n++;
      holds &= lo->samples[i] <= x + 1e-12 && x - 1e-12 <= hi->samples[i];
      wide += hi->samples[i] > lo->samples[i];
    }
    AD_CHECK_MSG(n > 0 && holds && wide == n, "%s: %d frames, holds %d, wide %d", names[k], n,
                 holds, wide);
    check_extreme_bands(rec, v, lo, hi);
  }
  /* The peaks of the record have theirs (schema 11): every torque's,
   * moment's and the hand speed's peak, and the workspace volume. */
  int banded = 0;
  for (guint i = 0; rec && i < rec->peaks->len; i++) {
    const AdPeak *p = &g_array_index(rec->peaks, AdPeak, i);
    gboolean wants = g_str_has_prefix(p->name, "peak ") || strcmp(p->name, "workspace volume") == 0;
    const AdBand *b = ad_analysis_record_peak_band(rec, p);
    AD_CHECK_MSG(!wants || (b && b->lo <= p->value && p->value <= b->hi && strcmp(b->unit, p->unit) == 0),
                 "peak %s: no band holding it", p->name);
    banded += b != NULL;
  }
  AD_CHECK_MSG(banded == 16, "%d peaks banded, not 7 torques + 7 moments + hand speed + volume",
               banded);
  if (rec)
    ad_analysis_record_free(rec);
  ad_db_close(db);
}

/* The value of "key=" in the record's parameters, or NULL. */
static gchar *param(const AdAnalysisRecord *r, const char *key)
{
  g_auto(GStrv) lines = g_strsplit(r->parameters ? r->parameters : "", "\n", -1);
  size_t n = strlen(key);
  for (char **l = lines; *l; l++)
    if (strncmp(*l, key, n) == 0 && (*l)[n] == '=')
      return g_strdup(*l + n + 1);
  return NULL;
}

/* Median band width (hi − lo) of series `name`; every band holds its value. */
static double median_width(const AdAnalysisRecord *r, const char *name, gboolean *holds)
{
  g_autofree gchar *nlo = g_strdup_printf("%s_lo", name);
  g_autofree gchar *nhi = g_strdup_printf("%s_hi", name);
  const AdSeries *v = series(r, name), *lo = series(r, nlo), *hi = series(r, nhi);
  if (!v || !lo || !hi)
    return NAN;
  double *w = g_new(double, v->n_samples + 1);
  size_t n = 0;
  for (gsize i = 0; i < v->n_samples && i < lo->n_samples && i < hi->n_samples; i++) {
    if (!isfinite(v->samples[i]) || !isfinite(lo->samples[i]))
      continue;
    *holds &= lo->samples[i] <= v->samples[i] + 1e-12 && v->samples[i] - 1e-12 <= hi->samples[i];
    w[n++] = hi->samples[i] - lo->samples[i];
  }
  for (size_t i = 1; i < n; i++) /* insertion sort: a few hundred frames */
    for (size_t j = i; j > 0 && w[j - 1] > w[j]; j--) {
      double x = w[j];
      w[j] = w[j - 1];
      w[j - 1] = x;
    }
  double m = n ? w[n / 2] : (double)NAN;
  g_free(w);
  return m;
}

/* Adds N(0, sigma²) px to both coordinates of every visible stored point
 * of trial `trial_id` (all cameras). */
static void add_pixel_noise(AdDb *db, gint64 session_id, gint64 trial_id, double sigma, GRand *g)
{
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session_id, NULL);
  for (guint c = 0; cams && c < cams->len; c++) {
    gint64 cam = ((AdCamera *)cams->pdata[c])->id;
    GArray *pts = ad_points_get(db, trial_id, cam, NULL);
    AD_CHECK(pts != NULL);
    for (guint i = 0; pts && i < pts->len; i++) {
      AdPoint *q = &g_array_index(pts, AdPoint, i);
      if (q->occluded)
        continue;
      for (int k = 0; k < 2; k++) { /* Box–Muller */
        double u1 = g_rand_double_range(g, 1e-12, 1.0), u2 = g_rand_double(g);
        double z = sqrt(-2.0 * log(u1)) * cos(2.0 * G_PI * u2);
        if (k == 0)
          q->u_px += sigma * z;
        else
          q->v_px += sigma * z;
      }
    }
    AD_CHECK(pts && ad_points_set_many(db, trial_id, cam, (AdPoint *)pts->data, pts->len, NULL));
    if (pts)
      g_array_unref(pts);
  }
}

/* A digitised session gets the video sources (issue 16): the bands come
 * from markers (pixel noise measured on the points), calibration (each DLT
 * re-drawn from its clicks), static trial and anthropometry; the pixel
 * noise is the points' reprojection residual, so adding σ_add px of noise
 * to every stored point raises it to √(σ₀² + σ_add²) (independent noises
 * add in variance; the reconstruction takes 3 of each marker-frame's
 * 2·cameras degrees of freedom, which the estimate accounts for), and every
 * band gets wider. The sensitivity table is stored with its four shares
 * summing to 1. */
static void test_video_sources(void)
{
  static const char *const names[] = {"T10x1", "T10y1", "T12y1", "T21x2",
                                      "shoulder_flexion_moment", "elbow_flexion_moment",
                                      "shoulder_flexion", "elbow_flexion", "wrist_flexion",
                                      "hand_speed"};
  GError *err = NULL;
  AdDb *db = ad_db_open(demo_path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 st_id = 0, dy_id = 0;
  db_test_demo_trials(db, &st_id, &dy_id);
  g_autoptr(AdTrial) trial = ad_trial_get(db, dy_id, NULL);
  AD_CHECK(trial != NULL);
  if (!trial) {
    ad_db_close(db);
    return;
  }
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  AdAnalysisRecord *rec[2] = {NULL, NULL};
  double sigma_px[2] = {NAN, NAN};
  const double add_px = 2.0;
  GRand *g = g_rand_new_with_seed(16);
  for (int run = 0; run < 2; run++) {
    if (run == 1) {
      add_pixel_noise(db, trial->session_id, st_id, add_px, g);
      add_pixel_noise(db, trial->session_id, dy_id, add_px, g);
    }
    gint64 t0 = g_get_monotonic_time();
    gint64 id = ad_trial_analyse(db, dy_id, st_id, &o, "--mass=65\n", NULL, NULL, &err);
    printf("run %d: analysis with bands %.2f s\n", run, (double)(g_get_monotonic_time() - t0) / 1e6);
    AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
    g_clear_error(&err);
    rec[run] = id > 0 ? ad_analysis_get(db, id, NULL) : NULL;
    AD_CHECK(rec[run] != NULL);
    if (!rec[run])
      continue;
    g_autofree gchar *src = param(rec[run], "uncertainty-sources");
    AD_CHECK_MSG(src && strcmp(src, "markers,calibration,static,anthropometry") == 0,
                 "sources %s", src ? src : "(none)");
    g_autofree gchar *px = param(rec[run], "uncertainty-pixel-noise-px");
    g_autofree gchar *cal = param(rec[run], "uncertainty-calibration-residual-px");
    AD_CHECK_MSG(px && cal, "no pixel noise or calibration residual in the parameters");
    sigma_px[run] = px ? g_ascii_strtod(px, NULL) : (double)NAN;
    printf("run %d: pixel noise %s px, calibration residual %s px\n", run, px ? px : "?",
           cal ? cal : "?");
    for (size_t k = 0; k < G_N_ELEMENTS(names); k++) {
      g_autofree gchar *key = g_strdup_printf("uncertainty-share-%s", names[k]);
      g_autofree gchar *sh = param(rec[run], key);
      AD_CHECK_MSG(sh != NULL, "%s: no sensitivity", names[k]);
      double sum = 0.0;
      char *p = sh;
      for (int s = 0; sh && s < AD_UNC_N_SOURCES; s++) {
        double v = g_ascii_strtod(p, &p);
        AD_CHECK_MSG(isfinite(v) && v >= 0.0 && v <= 1.0, "%s: share %d = %g", names[k], s, v);
        sum += v;
      }
      if (sh)
        AD_CHECK_MSG(fabs(sum - 1.0) < 0.01, "%s: shares sum to %g", names[k], sum);
    }
  }
  g_rand_free(g);
  AD_CHECK_MSG(isfinite(sigma_px[0]) && sigma_px[0] > 0.0 && sigma_px[0] < add_px,
               "demo pixel noise %g px", sigma_px[0]);
  AD_CHECK_REL(sigma_px[1], sqrt(sigma_px[0] * sigma_px[0] + add_px * add_px), 0.15, 0.0);
  for (size_t k = 0; rec[0] && rec[1] && k < G_N_ELEMENTS(names); k++) {
    gboolean holds = TRUE;
    double w0 = median_width(rec[0], names[k], &holds), w1 = median_width(rec[1], names[k], &holds);
    printf("%-26s median band width %.4g -> %.4g\n", names[k], w0, w1);
    AD_CHECK_MSG(holds, "%s: a band does not hold its value", names[k]);
    AD_CHECK_MSG(isfinite(w0) && w0 > 0.0 && w1 > w0, "%s: width %g -> %g with %.1f px more noise",
                 names[k], w0, w1, add_px);
  }
  for (int run = 0; run < 2; run++)
    if (rec[run])
      ad_analysis_record_free(rec[run]);
  ad_db_close(db);
}

int main(void)
{
  GError *err = NULL;
  demo_path = db_test_path("bands.db");
  gint64 t0 = g_get_monotonic_time();
  AD_CHECK_MSG(ad_test_demo_store(demo_path, &err), "%s", err ? err->message : "");
  printf("demo store made in %.2f s\n", (double)(g_get_monotonic_time() - t0) / 1e6);
  g_clear_error(&err);
  AD_TEST_RUN(test_analyse_stores_bands);
  AD_TEST_RUN(test_video_sources);
  g_free(demo_path);
  return ad_test_finish();
}
