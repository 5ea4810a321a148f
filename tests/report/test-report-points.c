/* test-report-points.c — the cameras that see each static marker, counted
 * once in the store (db ad_point_views_count) for the session's readiness
 * and the report's "fewest frames of two views" (ad_report_count_points).
 *
 * Truth by hand: a protocol whose marker indices are 3, 5 and 9 (a
 * protocol's indices need not run 0, 1, 2…), a static trial of 30 frames
 * seen by two cameras: marker 3 in both cameras in all 30 frames, marker 5
 * in frames 0–19, marker 9 in frames 0–4 (and in camera 1 alone in 5–29,
 * hidden in camera 2 at frame 10, an uncertain offer at 11): 30, 20, 5
 * frames of two views, so the report's fewest is 5. The report's old count
 * sized its table by the protocol's length (3) and indexed it by marker
 * index: every point fell outside and the fewest read 0 ("none digitised").
 */
#include "ad-report-model-private.h"
#include "ad_test.h"

#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

enum { FRAMES = 30 };

static void add_point(AdDb *db, gint64 trial, gint64 cam, int marker, int frame, gboolean occluded,
                      gboolean uncertain)
{
  AdPoint p = {marker, frame, occluded ? (double)NAN : 100.0 + frame, occluded ? (double)NAN : 50.0,
               uncertain ? AD_POINT_TRACKED : AD_POINT_MANUAL, occluded, uncertain};
  GError *error = NULL;
  AD_CHECK_MSG(ad_points_set(db, trial, cam, &p, &error), "%s", error ? error->message : "");
  g_clear_error(&error);
}

static void test_counts(void)
{
  g_autofree char *dir = g_dir_make_tmp("armdyn-points-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(dir, "s.db", NULL);
  GError *error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  AdPatient *pa = ad_patient_new();
  pa->name = g_strdup("Points Test");
  pa->birth_date = g_strdup("1980-05-17");
  pa->sex = AD_SEX_FEMALE;
  pa->mass_kg = 60.0;
  pa->height_m = 1.65;
  gint64 pid = ad_patient_add(db, pa, &error);
  ad_patient_free(pa);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup("2026-12-16");
  gint64 sid = ad_session_add(db, s, &error);
  ad_session_free(s);
  AD_CHECK_MSG(sid > 0, "%s", error ? error->message : "");
  gint64 cams[2];
  for (int c = 0; c < 2; c++) {
    AdCamera *cam = ad_camera_new();
    cam->session_id = sid;
    cam->camera_index = c;
    cams[c] = ad_camera_add(db, cam, &error);
    ad_camera_free(cam);
  }
  AdMarkerProtocol *pr = ad_marker_protocol_new("sparse");
  ad_marker_protocol_add_marker(pr, 3, "A", AD_SEGMENT_TRUNK, FALSE);
  ad_marker_protocol_add_marker(pr, 5, "B", AD_SEGMENT_ARM, FALSE);
  ad_marker_protocol_add_marker(pr, 9, "C", AD_SEGMENT_ARM, FALSE);
  gint64 prid = ad_marker_protocol_add(db, pr, &error);
  ad_marker_protocol_free(pr);
  AD_CHECK_MSG(prid > 0, "%s", error ? error->message : "");
  AdTrial *t = ad_trial_new();
  t->session_id = sid;
  t->kind = AD_TRIAL_STATIC;
  t->protocol_id = prid;
  t->frame_rate_hz = 60.0;
  t->frame_count = FRAMES;
  gint64 tid = ad_trial_add(db, t, &error);
  ad_trial_free(t);
  AD_CHECK_MSG(tid > 0, "%s", error ? error->message : "");
  for (int f = 0; f < FRAMES; f++)
    for (int c = 0; c < 2; c++) {
      add_point(db, tid, cams[c], 3, f, FALSE, FALSE);
      if (f < 20)
        add_point(db, tid, cams[c], 5, f, FALSE, FALSE);
      if (f < 5 || c == 0)
        add_point(db, tid, cams[c], 9, f, FALSE, FALSE);
      else if (f == 10 || f == 11)
        add_point(db, tid, cams[c], 9, f, f == 10, f == 11);
    }

  /* the store's count, by the protocol's places */
  g_autoptr(AdMarkerProtocol) p = ad_marker_protocol_get(db, prid, &error);
  AD_CHECK(p != NULL && p->markers->len == 3);
  int two[3] = {-1, -1, -1};
  gboolean any[3] = {FALSE, FALSE, FALSE};
  AD_CHECK(p && ad_point_views_count(db, tid, cams, 2, p, FRAMES, two, any, &error));
  AD_CHECK_MSG(two[0] == 30 && two[1] == 20 && two[2] == 5, "two views: %d %d %d (30 20 5)",
               two[0], two[1], two[2]);
  AD_CHECK(any[0] && any[1] && any[2]);
  /* one camera: nothing in two views, all seen */
  AD_CHECK(p && ad_point_views_count(db, tid, cams, 1, p, FRAMES, two, any, &error));
  AD_CHECK(two[0] == 0 && two[1] == 0 && two[2] == 0 && any[0] && any[1] && any[2]);

  /* the report's fewest frames of two views */
  AdReportTrial rt;
  memset(&rt, 0, sizeof rt);
  rt.trial = ad_trial_get(db, tid, &error);
  g_autoptr(GPtrArray) cameras = g_ptr_array_new_with_free_func(g_free);
  for (int c = 0; c < 2; c++) {
    AdReportCamera *rc = g_new0(AdReportCamera, 1);
    rc->camera = ad_camera_get(db, cams[c], &error);
    g_ptr_array_add(cameras, rc);
  }
  AD_CHECK_MSG(rt.trial && ad_report_count_points(db, &rt, cameras, &error), "%s",
               error ? error->message : "");
  printf("report: %d markers, fewest frames of two views %d (truth 5), %lld manual, "
         "%lld occluded\n", rt.n_markers, rt.static_frames, (long long)rt.points.manual,
         (long long)rt.points.occluded);
  AD_CHECK_MSG(rt.static_frames == 5, "the report's fewest frames of two views: %d, not 5",
               rt.static_frames);
  AD_CHECK(rt.n_markers == 3);
  AD_CHECK(rt.points.manual == 2 * (30 + 20 + 5) + 25 && rt.points.occluded == 1);
  for (guint c = 0; c < cameras->len; c++)
    ad_camera_free(((AdReportCamera *)cameras->pdata[c])->camera);
  ad_trial_free(rt.trial);
  g_clear_error(&error);
  ad_db_close(db);
  g_unlink(path);
  g_autofree char *wal = g_strconcat(path, "-wal", NULL), *shm = g_strconcat(path, "-shm", NULL);
  g_unlink(wal);
  g_unlink(shm);
  g_rmdir(dir);
}

int main(void)
{
  AD_TEST_RUN(test_counts);
  return ad_test_finish();
}
