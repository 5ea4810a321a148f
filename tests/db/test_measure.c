/* test_measure.c — the measuring chain in the store: cameras and DLT
 * calibrations, trials with videos and content hashes, digitised points,
 * analyses with their series and peaks, reports, protocols and cubes as
 * data, the audit log, and what a session delete takes along. */
#include "db-test.h"

#include <math.h>

static AdDb *db;
static gint64 session_id, other_session_id, camera_ids[2], other_camera_id, trial_id;

static gint64 new_session(gint64 patient)
{
  AdSession *s = ad_session_new();
  s->patient_id = patient;
  s->date = g_strdup("2024-03-03");
  gint64 id = ad_session_add(db, s, NULL);
  ad_session_free(s);
  return id;
}

static gint64 new_camera(gint64 session, int index)
{
  AdCamera *c = ad_camera_new();
  c->session_id = session;
  c->camera_index = index;
  c->label = g_strdup(index ? "right" : "left");
  c->width_px = 1920;
  c->height_px = 1080;
  gint64 id = ad_camera_add(db, c, NULL);
  ad_camera_free(c);
  return id;
}

static void test_setup_and_cameras(void)
{
  gchar *path = db_test_path("measure.db");
  db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  g_free(path);
  AD_CHECK(db != NULL);
  if (!db)
    exit(1);
  AdPatient *p = db_test_patient("Measured Person");
  gint64 pid = ad_patient_add(db, p, NULL);
  ad_patient_free(p);
  session_id = new_session(pid);
  other_session_id = new_session(pid);
  camera_ids[0] = new_camera(session_id, 0);
  camera_ids[1] = new_camera(session_id, 1);
  other_camera_id = new_camera(other_session_id, 0);
  AD_CHECK(camera_ids[0] > 0 && camera_ids[1] > 0 && other_camera_id > 0);
  /* Same index twice in a session is refused. */
  GError *err = NULL;
  AdCamera *dup = ad_camera_new();
  dup->session_id = session_id;
  dup->camera_index = 1;
  AD_CHECK(ad_camera_add(db, dup, &err) == 0 && err != NULL);
  g_clear_error(&err);
  ad_camera_free(dup);
  GPtrArray *cams = ad_camera_list(db, session_id, NULL);
  AD_CHECK(cams && cams->len == 2 && ((AdCamera *)cams->pdata[1])->width_px == 1920 &&
           strcmp(((AdCamera *)cams->pdata[1])->label, "right") == 0);
  g_ptr_array_unref(cams);
}

static void test_calibration(void)
{
  AdCalibration *k = ad_calibration_new();
  k->camera_id = camera_ids[0];
  k->n_params = 16;
  for (int i = 0; i < 16; i++)
    k->dlt[i] = (i % 2 ? -1.0 : 1.0) * pow(10.0, i - 8) * (1.0 + 1.0 / 3.0);
  k->rms_residual_px = 0.42;
  k->error_3d_mm = 1.7;
  k->image_path = g_strdup("/videos/cube cam1 'a'.mp4");
  k->image_frame = 12;
  k->points = g_array_new(FALSE, FALSE, sizeof(AdCalibrationPoint));
  for (int i = 0; i < 26; i++) {
    AdCalibrationPoint cp = {i, 100.0 + i / 7.0, 900.0 - i / 3.0, i == 4 ? (double)NAN : 0.01 * i, i == 7};
    g_array_append_val(k->points, cp);
  }
  GError *err = NULL;
  gint64 id = ad_calibration_add(db, k, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdCalibration *b = ad_calibration_latest(db, camera_ids[0], NULL);
  AD_CHECK(b && b->id == id && b->n_params == 16);
  if (b) {
    for (int i = 0; i < 16; i++)
      AD_CHECK(b->dlt[i] == k->dlt[i]); /* bit-exact */
    AD_CHECK(b->rms_residual_px == 0.42 && b->error_3d_mm == 1.7 && b->image_frame == 12);
    AD_CHECK(strcmp(b->image_path, k->image_path) == 0);
    AD_CHECK(b->points && b->points->len == 26);
    if (b->points && b->points->len == 26) {
      AdCalibrationPoint *p4 = &g_array_index(b->points, AdCalibrationPoint, 4);
      AdCalibrationPoint *p7 = &g_array_index(b->points, AdCalibrationPoint, 7);
      AD_CHECK(isnan(p4->residual_px) && !p4->excluded && p7->excluded);
      AD_CHECK(p7->u_px == 100.0 + 7 / 7.0 && p7->v_px == 900.0 - 7 / 3.0);
    }
  }
  ad_calibration_free(b);
  /* A newer calibration becomes the latest; a bad one is refused whole. */
  k->n_params = 11;
  AD_CHECK(ad_calibration_add(db, k, NULL) > id);
  b = ad_calibration_latest(db, camera_ids[0], NULL);
  AD_CHECK(b && b->n_params == 11);
  ad_calibration_free(b);
  k->dlt[3] = NAN;
  AD_CHECK(ad_calibration_add(db, k, &err) == 0);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID) && strstr(err->message, "L4"));
  g_clear_error(&err);
  k->dlt[3] = 1.0;
  k->n_params = 12;
  AD_CHECK(ad_calibration_add(db, k, &err) == 0 && err);
  g_clear_error(&err);
  ad_calibration_free(k);
  AD_CHECK(ad_calibration_latest(db, camera_ids[1], &err) == NULL);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
}

static void test_trial_and_hash(void)
{
  /* SHA-256 of "abc" (FIPS 180-2 example). */
  gchar *video = db_test_path("video-abc.bin");
  g_file_set_contents(video, "abc", 3, NULL);
  GError *err = NULL;
  gchar *hash = ad_file_sha256(video, &err);
  AD_CHECK(hash && strcmp(hash, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0);
  AD_CHECK(ad_file_sha256("/nonexistent/video.mp4", &err) == NULL);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_IO));
  g_clear_error(&err);

  AdMarkerProtocol *proto = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  AD_CHECK(proto && proto->markers->len == 16);
  AdTrial *t = ad_trial_new();
  t->session_id = session_id;
  t->kind = AD_TRIAL_DYNAMIC;
  t->label = g_strdup("reach «forward» 1");
  t->protocol_id = proto ? proto->id : 0;
  t->frame_rate_hz = 59.94;
  t->frame_count = 600;
  ad_trial_add_video(t, camera_ids[0], video, hash, 0);
  ad_trial_add_video(t, camera_ids[1], "/videos/cam2.mp4", NULL, -3);
  trial_id = ad_trial_add(db, t, &err);
  AD_CHECK_MSG(trial_id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdTrial *b = ad_trial_get(db, trial_id, NULL);
  AD_CHECK(b && b->frame_rate_hz == 59.94 && b->frame_count == 600 && b->kind == AD_TRIAL_DYNAMIC);
  AD_CHECK(b && strcmp(b->label, t->label) == 0 && b->videos->len == 2);
  if (b && b->videos->len == 2) {
    AdTrialVideo *v0 = &g_array_index(b->videos, AdTrialVideo, 0);
    AdTrialVideo *v1 = &g_array_index(b->videos, AdTrialVideo, 1);
    AD_CHECK(v0->camera_id == camera_ids[0] && strcmp(v0->video_sha256, hash) == 0);
    AD_CHECK(v1->sync_offset_frames == -3 && v1->video_sha256 == NULL);
  }
  ad_trial_free(b);
  /* A video from another session's camera, a bad hash, a zero rate: refused. */
  AdTrial *bad = ad_trial_new();
  bad->session_id = session_id;
  bad->frame_rate_hz = 60.0;
  ad_trial_add_video(bad, other_camera_id, "/videos/x.mp4", NULL, 0);
  AD_CHECK(ad_trial_add(db, bad, &err) == 0 && g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&err);
  g_array_set_size(bad->videos, 0);
  ad_trial_add_video(bad, camera_ids[0], "/videos/x.mp4", "ABC", 0);
  AD_CHECK(ad_trial_add(db, bad, &err) == 0 && err && strstr(err->message, "SHA-256"));
  g_clear_error(&err);
  g_array_set_size(bad->videos, 0);
  bad->frame_rate_hz = 0.0;
  AD_CHECK(ad_trial_add(db, bad, &err) == 0 && err && strstr(err->message, "Frame rate"));
  g_clear_error(&err);
  GPtrArray *list = ad_trial_list(db, session_id, NULL);
  AD_CHECK(list && list->len == 1); /* nothing of the refused ones stayed */
  g_ptr_array_unref(list);
  ad_trial_free(bad);
  ad_trial_free(t);
  ad_marker_protocol_free(proto);
  g_free(hash);
  g_free(video);
}

static void test_points(void)
{
  GError *err = NULL;
  AdPoint p = {.marker_index = 4, .frame = 17, .u_px = 812.0625, .v_px = 433.5,
               .source = AD_POINT_MANUAL};
  AD_CHECK(ad_points_set(db, trial_id, camera_ids[0], &p, &err));
  g_clear_error(&err);
  /* A second click on the same marker and frame replaces the first. */
  p.u_px = 813.25;
  p.source = AD_POINT_PREDICTED;
  AD_CHECK(ad_points_set(db, trial_id, camera_ids[0], &p, NULL));
  AdPoint gap = {.marker_index = 4, .frame = 18, .u_px = NAN, .v_px = NAN,
                 .source = AD_POINT_TRACKED, .occluded = TRUE};
  AD_CHECK(ad_points_set(db, trial_id, camera_ids[0], &gap, NULL));
  GArray *got = ad_points_get(db, trial_id, camera_ids[0], NULL);
  AD_CHECK(got && got->len == 2);
  if (got && got->len == 2) {
    AdPoint *a = &g_array_index(got, AdPoint, 0), *b = &g_array_index(got, AdPoint, 1);
    AD_CHECK(a->frame == 17 && a->u_px == 813.25 && a->v_px == 433.5 &&
             a->source == AD_POINT_PREDICTED && !a->occluded);
    AD_CHECK(b->frame == 18 && b->occluded && isnan(b->u_px) && b->source == AD_POINT_TRACKED);
  }
  g_array_unref(got);
  /* Undo. */
  AD_CHECK(ad_points_remove(db, trial_id, camera_ids[0], 4, 18, NULL));
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 1);

  /* Refused: NaN without occlusion, negative frame, camera of another session. */
  AdPoint nan_pt = {.marker_index = 1, .frame = 1, .u_px = NAN, .v_px = 2.0};
  AD_CHECK(!ad_points_set(db, trial_id, camera_ids[0], &nan_pt, &err));
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&err);
  AdPoint neg = {.marker_index = 1, .frame = -1, .u_px = 1.0, .v_px = 2.0};
  AD_CHECK(!ad_points_set(db, trial_id, camera_ids[0], &neg, &err) && err);
  g_clear_error(&err);
  AdPoint ok_pt = {.marker_index = 1, .frame = 1, .u_px = 1.0, .v_px = 2.0};
  AD_CHECK(!ad_points_set(db, trial_id, other_camera_id, &ok_pt, &err));
  AD_CHECK(err && strstr(err->message, "same session"));
  g_clear_error(&err);

  /* Bulk tracking results: all or nothing. */
  AdPoint batch[300];
  for (int i = 0; i < 300; i++)
    batch[i] = (AdPoint){.marker_index = i % 9, .frame = 100 + i / 9, .u_px = i * 1.5,
                         .v_px = i * 0.75, .source = AD_POINT_TRACKED};
  AD_CHECK(ad_points_set_many(db, trial_id, camera_ids[1], batch, 300, NULL));
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 301);
  batch[150].u_px = INFINITY;
  for (int i = 0; i < 300; i++)
    batch[i].frame += 1000;
  AD_CHECK(!ad_points_set_many(db, trial_id, camera_ids[1], batch, 300, &err) && err);
  g_clear_error(&err);
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 301);
}

static void test_analysis(void)
{
  AdAnalysisRecord *a = ad_analysis_record_new();
  a->trial_id = trial_id;
  a->parameters = g_strdup("cutoff_hz=15\nmodel=paper\nkinematics=consistent");
  a->engine_version = g_strdup("armdyn 0.1.0");
  double torque[600];
  for (int i = 0; i < 600; i++)
    torque[i] = sin(i * 0.01) * 12.3456789;
  torque[250] = NAN; /* a gap */
  ad_analysis_record_add_series(a, "T12y1", "N.m", 0.5, 60.0, torque, 600);
  ad_analysis_record_add_series(a, "empty", "rad", 0.0, 60.0, NULL, 0);
  ad_analysis_record_add_peak(a, "peak elbow flexion torque", "N.m", 12.3, 2.25);
  ad_analysis_record_add_peak(a, "workspace volume", "m3", 0.081, NAN);
  GError *err = NULL;
  gint64 id = ad_analysis_add(db, a, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdAnalysisRecord *b = ad_analysis_get(db, id, NULL);
  AD_CHECK(b && b->series->len == 2 && b->peaks->len == 2);
  if (b && b->series->len == 2) {
    AdSeries *s = b->series->pdata[0]; /* ordered by name: "T12y1" < "empty" */
    AD_CHECK(strcmp(s->name, "T12y1") == 0 && strcmp(s->unit, "N.m") == 0 && s->n_samples == 600);
    AD_CHECK(s->t0_s == 0.5 && s->rate_hz == 60.0);
    int same = 0;
    for (int i = 0; i < 600; i++)
      same += i == 250 ? isnan(s->samples[i]) : s->samples[i] == torque[i];
    AD_CHECK(same == 600);
    AD_CHECK(((AdSeries *)b->series->pdata[1])->n_samples == 0);
    AdPeak *p0 = &g_array_index(b->peaks, AdPeak, 0), *p1 = &g_array_index(b->peaks, AdPeak, 1);
    AD_CHECK(p0->value == 12.3 && p0->at_s == 2.25 && isnan(p1->at_s));
  }
  ad_analysis_record_free(b);
  /* Duplicate series names are refused, and nothing is saved. */
  ad_analysis_record_add_series(a, "T12y1", "N.m", 0.0, 60.0, torque, 10);
  AD_CHECK(ad_analysis_add(db, a, &err) == 0 && err && strstr(err->message, "twice"));
  g_clear_error(&err);
  GPtrArray *list = ad_analysis_list(db, trial_id, NULL);
  AD_CHECK(list && list->len == 1);
  g_ptr_array_unref(list);
  ad_analysis_record_free(a);
}

static void test_report_protocol_cube(void)
{
  gchar *pdf = db_test_path("report.pdf");
  g_file_set_contents(pdf, "abc", 3, NULL);
  GError *err = NULL;
  gint64 rid = ad_report_add(db, session_id, pdf, &err);
  AD_CHECK_MSG(rid > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  GPtrArray *reports = ad_report_list(db, session_id, NULL);
  AD_CHECK(reports && reports->len == 1 &&
           strcmp(((AdReport *)reports->pdata[0])->file_sha256,
                  "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0);
  g_ptr_array_unref(reports);
  g_free(pdf);

  AdMarkerProtocol *def = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  AD_CHECK(def && def->markers->len == 16);
  if (def && def->markers->len == 16) {
    AdProtocolMarker *m0 = &g_array_index(def->markers, AdProtocolMarker, 0);
    AdProtocolMarker *m9 = &g_array_index(def->markers, AdProtocolMarker, 9);
    AD_CHECK(strcmp(m0->label, "UA1") == 0 && m0->dynamic && m0->segment == AD_SEGMENT_ARM);
    AD_CHECK(strcmp(m9->label, "SHO") == 0 && !m9->dynamic);
  }
  ad_marker_protocol_free(def);
  AdMarkerProtocol *p = ad_marker_protocol_new("two-markers");
  ad_marker_protocol_add_marker(p, 0, "A", AD_SEGMENT_HAND, TRUE);
  ad_marker_protocol_add_marker(p, 1, "A", AD_SEGMENT_HAND, TRUE);
  AD_CHECK(ad_marker_protocol_add(db, p, &err) == 0);
  AD_CHECK_MSG(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID), "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(ad_marker_protocol_get_by_name(db, "two-markers", NULL) == NULL);
  ad_marker_protocol_free(p);

  AdCubeDefinition *c = ad_cube_definition_new("cube-1m");
  for (int i = 0; i < 5; i++)
    ad_cube_definition_add_point(c, i, "P", i & 1, (i >> 1) & 1, (i >> 2) & 1);
  AD_CHECK(ad_cube_definition_add(db, c, &err) == 0 && err && strstr(err->message, "6"));
  g_clear_error(&err);
  for (int i = 5; i < 8; i++)
    ad_cube_definition_add_point(c, i, "P", i & 1, (i >> 1) & 1, (i >> 2) & 1);
  AD_CHECK(ad_cube_definition_add(db, c, NULL) > 0);
  AdCubeDefinition *b = ad_cube_definition_get_by_name(db, "cube-1m", NULL);
  AD_CHECK(b && b->points->len == 8 && g_array_index(b->points, AdCubePoint, 7).z_m == 1.0);
  ad_cube_definition_free(b);
  ad_cube_definition_free(c);
}

static void test_audit_and_session_delete(void)
{
  ad_db_set_actor(db, "technician «L. Bianchi»");
  AdSession *s = ad_session_get(db, session_id, NULL);
  g_free(s->notes);
  s->notes = g_strdup("edited");
  AD_CHECK(ad_session_update(db, s, NULL));
  ad_session_free(s);
  GPtrArray *log = ad_audit_list(db, "session", session_id, 0, NULL);
  AD_CHECK(log && log->len == 2);
  if (log && log->len == 2) {
    AdAuditEntry *e = log->pdata[0];
    AD_CHECK(strcmp(e->action, "update") == 0 && strcmp(e->actor, "technician «L. Bianchi»") == 0);
    AD_CHECK(strcmp(((AdAuditEntry *)log->pdata[1])->action, "insert") == 0);
  }
  g_ptr_array_unref(log);

  AdDbCounts c;
  AD_CHECK(ad_session_count_contents(db, session_id, &c, NULL));
  AD_CHECK(c.calibrations == 2 && c.trials == 1 && c.points == 301 && c.analyses == 1 &&
           c.reports == 1);
  gchar *what = ad_db_counts_describe(&c);
  AD_CHECK_MSG(strcmp(what, "2 calibrations, 1 trial, 301 digitised points, 1 analysis, 1 report") == 0,
               "'%s'", what);
  g_free(what);
  AD_CHECK(ad_session_delete(db, session_id, NULL));
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 0);
  AD_CHECK(ad_trial_get(db, trial_id, NULL) == NULL);
  AD_CHECK(ad_calibration_latest(db, camera_ids[0], NULL) == NULL);
  GPtrArray *cams = ad_camera_list(db, other_session_id, NULL);
  AD_CHECK(cams && cams->len == 1); /* the other session is untouched */
  g_ptr_array_unref(cams);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

int main(void)
{
  AD_TEST_RUN(test_setup_and_cameras);
  AD_TEST_RUN(test_calibration);
  AD_TEST_RUN(test_trial_and_hash);
  AD_TEST_RUN(test_points);
  AD_TEST_RUN(test_analysis);
  AD_TEST_RUN(test_report_protocol_cube);
  AD_TEST_RUN(test_audit_and_session_delete);
  db_test_cleanup();
  return ad_test_finish();
}
