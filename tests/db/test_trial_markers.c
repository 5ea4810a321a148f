/* test_trial_markers.c — imported 3D markers in the store (schema step
 * "v8", issue 15): a static and a dynamic trial imported into a session
 * with no cameras, no calibration and no digitised points; the markers read
 * back bit for bit (gaps stay gaps, names in the file kept); ad_trial_analyse
 * runs on them (as the window's Analyse does) and stores the same torques
 * ad_analysis_run gives on the files; with the conformance arm-trial those
 * torques match its truth within 0.01 % of their range; deleting the trial
 * takes its markers along; a damaged track is refused naming the trial;
 * reconstruction without calibrated cameras names the session by its day.
 */
#include "db-test.h"

#include <math.h>
#include <string.h>

#include "ad-db-private.h"
#include "armdyn/csv.h"
#include "armdyn/markers.h"

static AdDb *db;
static gint64 session_id;

static AdTrc *block(size_t nf)
{
  /* Not an arm: only storage is checked with it. */
  AdTrc *t = ad_trc_new(nf, 3, 100.0);
  const char *names[] = {"UA1", "UA2", "FA1"};
  for (size_t m = 0; m < 3; m++) {
    ad_trc_set_name(t, m, names[m]);
    for (size_t f = 0; f < nf; f++)
      if ((f + m) % 11 != 0)
        ad_trc_set_point(t, f, m, ad_v3(0.1 * (double)f, -1.0 / (double)(m + 3), 1e-9 * (double)f));
  }
  return t;
}

static void test_round_trip_and_delete(void)
{
  AdTrc *t = block(50);
  const char *in_file[] = {"R.Acromion", "R.Humerus", "R.Ulna"};
  GError *e = NULL;
  gint64 id = ad_trial_import_markers(db, session_id, AD_TRIAL_DYNAMIC, "reach", t, in_file,
                                      "/nonexistent/reach.c3d", "c3d", &e);
  AD_CHECK_MSG(id > 0, "%s", e ? e->message : "");
  g_clear_error(&e);
  AdTrial *tr = ad_trial_get(db, id, NULL);
  AD_CHECK(tr && tr->frame_count == 50 && tr->frame_rate_hz == 100.0 && tr->kind == AD_TRIAL_DYNAMIC);
  AD_CHECK(tr && tr->notes && strstr(tr->notes, "reach.c3d"));
  ad_trial_free(tr);
  gboolean found = FALSE;
  AdTrc *back = ad_trial_markers_get(db, id, &found, &e);
  AD_CHECK(back && found);
  if (back) {
    AD_CHECK(back->n_frames == 50 && back->n_markers == 3 && back->rate_hz == 100.0);
    AD_CHECK(memcmp(back->valid, t->valid, 150) == 0);
    int same = 1;
    for (size_t k = 0; k < 450; k++)
      if (t->valid[k / 3] && memcmp(&back->xyz_m[k], &t->xyz_m[k], 8) != 0)
        same = 0;
    AD_CHECK(same);
    AD_CHECK(strcmp(back->names[2], "FA1") == 0);
  }
  ad_trc_free(back);
  gint64 n = 0;
  AD_CHECK(ad_db_count(db, "SELECT count(*) FROM trial_marker_tracks WHERE trial_id = ?1 AND"
                           " name_in_file = 'R.Ulna' AND label = 'FA1'", id, &n, NULL, "") && n == 1);
  /* A trial without imported markers: none, no error. */
  AdTrial *plain = ad_trial_new();
  plain->session_id = session_id;
  plain->kind = AD_TRIAL_STATIC;
  plain->frame_rate_hz = 60;
  plain->label = g_strdup("standing");
  gint64 pid = ad_trial_add(db, plain, NULL);
  ad_trial_free(plain);
  back = ad_trial_markers_get(db, pid, &found, &e);
  AD_CHECK(!back && !found && !e);
  /* Nor digitised points: its reconstruction is refused naming the trial
   * as the screens do (the only static trial, its label), not by the
   * store's id ("trial 2 has no digitised points.", look20). */
  AdCalib none;
  memset(&none, 0, sizeof none);
  AD_CHECK(ad_trial_reconstruct(db, pid, &none, &e) == NULL);
  AD_CHECK_MSG(e && strcmp(e->message, "Static trial: standing has no digitised points.") == 0,
               "%s", e ? e->message : "no error");
  g_clear_error(&e);
  /* A damaged track (the CHECK on its length bypassed by a new count). */
  AD_CHECK(ad_db_exec(db, "UPDATE trial_markers SET frame_count = 49", NULL, ""));
  back = ad_trial_markers_get(db, id, &found, &e);
  AD_CHECK_MSG(!back && e && strstr(e->message, "damaged"), "%s", e ? e->message : "none");
  g_clear_error(&e);
  /* Delete: the tracks go too. */
  AD_CHECK(ad_trial_delete(db, id, NULL));
  AD_CHECK(ad_db_count(db, "SELECT count(*) FROM trial_marker_tracks WHERE trial_id = ?1", id, &n,
                       NULL, "") && n == 0);
  /* No frames: refused. */
  AdTrc *empty = ad_trc_new(0, 1, 60.0);
  ad_trc_set_name(empty, 0, "A");
  AD_CHECK(ad_trial_import_markers(db, session_id, AD_TRIAL_STATIC, NULL, empty, NULL, "e.trc",
                                   "trc", &e) == 0 && e);
  g_clear_error(&e);
  ad_trc_free(empty);
  ad_trc_free(t);
}

static void analyse_pair(const char *static_path, const char *dyn_path, const char *truth_path)
{
  AdTrc *st = NULL, *dy = NULL;
  AdError err;
  AD_CHECK(ad_markers_read(static_path, &st, NULL, &err) == AD_OK);
  AD_CHECK(ad_markers_read(dyn_path, &dy, NULL, &err) == AD_OK);
  if (!st || !dy) {
    ad_trc_free(st);
    ad_trc_free(dy);
    return;
  }
  GError *e = NULL;
  gint64 sid = ad_trial_import_markers(db, session_id, AD_TRIAL_STATIC, "static", st, NULL,
                                       static_path, "trc", &e);
  gint64 did = ad_trial_import_markers(db, session_id, AD_TRIAL_DYNAMIC, "dynamic", dy, NULL,
                                       dyn_path, "trc", &e);
  AD_CHECK_MSG(sid > 0 && did > 0, "%s", e ? e->message : "");
  g_clear_error(&e);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  gint64 aid = ad_trial_analyse(db, did, sid, &o, "test", NULL, NULL, &e);
  AD_CHECK_MSG(aid > 0, "analyse imported trials: %s", e ? e->message : "");
  g_clear_error(&e);
  AdAnalysis *a = NULL;
  AD_CHECK(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK);
  AdAnalysisRecord *r = aid > 0 ? ad_analysis_get(db, aid, NULL) : NULL;
  AD_CHECK(r != NULL);
  if (r && a) {
    const AdSeries *s = NULL;
    for (guint i = 0; i < r->series->len; i++)
      if (strcmp(((AdSeries *)r->series->pdata[i])->name, "T12y1") == 0)
        s = r->series->pdata[i];
    AD_CHECK(s && s->n_samples == a->n_frames);
    size_t differ = 0;
    for (size_t i = 0; s && i < s->n_samples; i++) {
      double want = a->valid[i] ? a->torque[i * AD_NTORQUE + 3] : (double)NAN;
      if (!(s->samples[i] == want || (isnan(want) && isnan(s->samples[i]))))
        differ++;
    }
    AD_CHECK_MSG(differ == 0, "%zu frames differ from ad_analysis_run on the files", differ);
    if (truth_path && s) {
      AdCsv *csv = NULL;
      AD_CHECK(ad_csv_read(truth_path, &csv, &err) == AD_OK);
      int col = csv ? ad_csv_find(csv, "T12y1") : -1;
      double lo = INFINITY, hi = -INFINITY, sq = 0;
      size_t n = 0;
      for (size_t i = 0; col >= 0 && i < ad_csv_n_rows(csv) && i < s->n_samples; i++) {
        double v, t;
        ad_csv_double(csv, i, (size_t)col, &v, &err);
        ad_csv_double(csv, i, 0, &t, &err);
        lo = v < lo ? v : lo, hi = v > hi ? v : hi;
        if (t >= 0.5 && t <= 5.5 && isfinite(s->samples[i])) {
          sq += (s->samples[i] - v) * (s->samples[i] - v);
          n++;
        }
      }
      double rms_pct = n ? 100.0 * sqrt(sq / (double)n) / (hi - lo) : (double)INFINITY;
      printf("imported arm-trial, analysed from the store: T12y1 RMS %.5f %% of range\n", rms_pct);
      AD_CHECK(rms_pct < 0.01);
      ad_csv_free(csv);
    }
  }
  ad_analysis_record_free(r);
  ad_analysis_free(a);
  /* A static trial with its markers missing in every frame: the error
   * names the analysed trial by its title, with its label, as the screens
   * do — not by the store's id ("trial 6: static trial: marker SHO…"). */
  for (size_t f = 0; f < st->n_frames; f++)
    for (size_t m = 0; m < st->n_markers; m++)
      ad_trc_set_missing(st, f, m);
  gint64 blank = ad_trial_import_markers(db, session_id, AD_TRIAL_STATIC, "blank", st, NULL,
                                         static_path, "trc", &e);
  AD_CHECK_MSG(blank > 0, "%s", e ? e->message : "");
  g_clear_error(&e);
  AD_CHECK(ad_trial_analyse(db, did, blank, &o, "test", NULL, NULL, &e) == 0 && e);
  g_autofree gchar *by_id = g_strdup_printf("trial %lld", (long long)did);
  AD_CHECK_MSG(e && strstr(e->message, "Dynamic trial") && strstr(e->message, ": dynamic — ") &&
                   strstr(e->message, "missing in every frame") && !strstr(e->message, by_id),
               "%s", e ? e->message : "no error");
  g_clear_error(&e);
  ad_trc_free(st);
  ad_trc_free(dy);
}

static void test_analyse_imported(void)
{
  /* A trial of the virtual lab through the CLI's files is in tests/cli;
   * here the conformance arm-trial, whose truth torques are known. */
  const char *dir = ad_test_conformance_dir();
  if (!dir) {
    printf("SKIP (part): ARMDYN_CONFORMANCE_DATA is not set: vectors/arm-trial not analysed\n");
    return;
  }
  gchar *s = g_build_filename(dir, "vectors", "arm-trial", "static.trc", NULL);
  gchar *d = g_build_filename(dir, "vectors", "arm-trial", "dyn.trc", NULL);
  gchar *t = g_build_filename(dir, "vectors", "arm-trial", "truth_torques.csv", NULL);
  analyse_pair(s, d, t);
  g_free(s);
  g_free(d);
  g_free(t);
}

/* Reconstruction's calibration errors name the session by its day, as the
 * trial errors name the trial by its title — not the store's id ("camera 1
 * of session 1 is not calibrated", look21). */
static void test_calib_errors_name_the_day(void)
{
  AdCalib calib;
  GError *e = NULL;
  g_autofree gchar *by_id = g_strdup_printf("session %lld", (long long)session_id);
  AD_CHECK(!ad_session_load_calib(db, session_id, &calib, &e));
  printf("no camera: %s\n", e ? e->message : "(no error)");
  AD_CHECK_MSG(e && strstr(e->message, "2024-03-03") && !strstr(e->message, by_id), "%s",
               e ? e->message : "no error");
  g_clear_error(&e);
  AdCamera *cam = ad_camera_new();
  cam->session_id = session_id;
  cam->camera_index = 0;
  AD_CHECK(ad_camera_add(db, cam, NULL) > 0);
  ad_camera_free(cam);
  AD_CHECK(!ad_session_load_calib(db, session_id, &calib, &e));
  printf("a camera not calibrated: %s\n", e ? e->message : "(no error)");
  AD_CHECK_MSG(e && strstr(e->message, "camera 1 of the session of 2024-03-03") &&
                   !strstr(e->message, by_id), "%s", e ? e->message : "no error");
  g_clear_error(&e);
}

int main(void)
{
  gchar *path = db_test_path("markers.db");
  GError *e = NULL;
  db = ad_db_open(path, AD_DB_OPEN_CREATE, &e);
  g_free(path);
  if (!db) {
    fprintf(stderr, "cannot open the store: %s\n", e ? e->message : "?");
    return 1;
  }
  AdPatient *p = db_test_patient("Imported Ivo");
  gint64 pid = ad_patient_add(db, p, NULL);
  ad_patient_free(p);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup("2024-03-03");
  session_id = ad_session_add(db, s, NULL);
  ad_session_free(s);
  AD_TEST_RUN(test_round_trip_and_delete);
  AD_TEST_RUN(test_analyse_imported);
  AD_TEST_RUN(test_calib_errors_name_the_day);
  ad_db_close(db);
  db_test_cleanup();
  return ad_test_finish();
}
