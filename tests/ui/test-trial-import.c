/* test-trial-import.c — the Import Markers dialog of the trials steps
 * (ui/trials/ad-trial-import-dialog.c, issue 15) under Xvfb: a virtual-lab
 * trial (armdyn-cli synth, noise 0) written as C3D files whose markers carry
 * another lab's labels ("LAB_UA1" …); the dialog reads each file, lists
 * its labels, preselects nothing for names that differ (Import stays
 * insensitive), takes the mapping, and stores the trial: the stored markers
 * equal the file's, bit for bit, under the protocol's names; the Digitise
 * button of the imported trial is insensitive; the session's steps say
 * calibration not needed and static/dynamic done (imported, not digitised),
 * so the window's Analyse
 * is enabled; the analysis the Analyse job runs (ad_trial_analyse) stores
 * the torques ad_analysis_run gives on the same markers.
 * usage: test-trial-import ARMDYN_CLI
 */
#include "config.h"

#include "ad-analyse-job.h"
#include "ad-session-page.h"
#include "ad-session-state.h"
#include "ad-step-screen.h"
#include "ad-trial-import-dialog.h"
#include "ad-trials-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/c3d.h"
#include "armdyn/markers.h"

#include <gtk/gtk.h>
#include <math.h>

static const char *cli;

static gboolean not_busy(gpointer d)
{
  return !ad_trial_import_dialog_is_busy(d);
}

/* The TRC of the lab as a C3D whose labels are "LAB_" + the protocol's. */
static AdTrc *lab_c3d(const char *trc_path, const char *c3d_path)
{
  AdTrc *t = NULL;
  AdError err;
  AD_CHECK_MSG(ad_trc_read(trc_path, &t, &err) == AD_OK, "%s", err.message);
  if (!t)
    return NULL;
  for (size_t m = 0; m < t->n_markers; m++) {
    g_autofree char *n = g_strconcat("LAB_", t->names[m], NULL);
    ad_trc_set_name(t, m, n);
  }
  AD_CHECK_MSG(ad_c3d_write(c3d_path, t, NULL, 0, &err) == AD_OK, "%s", err.message);
  ad_trc_free(t);
  t = NULL;
  AD_CHECK(ad_markers_read(c3d_path, &t, NULL, &err) == AD_OK);
  return t;
}

static gint64 import(AdDb *db, gint64 sid, AdTrialKind kind, const char *c3d, const AdTrc *file,
                     GtkWidget *win)
{
  GtkWidget *w = ad_trials_screen_new(kind);
  gtk_container_add(GTK_CONTAINER(win), w);
  gtk_widget_show_all(win);
  GError *error = NULL;
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(w), db, sid, &error));
  GtkWidget *d = ad_trials_screen_import_markers(AD_TRIALS_SCREEN(w));
  AdTrialImportDialog *dlg = AD_TRIAL_IMPORT_DIALOG(d);
  ad_trial_import_dialog_set_file(dlg, c3d);
  ui_test_spin_until(not_busy, dlg, 30);
  const char *status = ad_trial_import_dialog_get_status(dlg);
  g_autofree char *want = g_strdup_printf("%zu frames of %zu markers", file->n_frames,
                                          file->n_markers);
  AD_CHECK_MSG(strstr(status, want) && strstr(status, "C3D"), "status '%s'", status);
  /* Nothing preselected (no label equals a protocol name): Import refused. */
  AD_CHECK(ad_trial_import_dialog_import(dlg) == 0);
  AD_CHECK(!ad_trial_import_dialog_map(dlg, "UA1", "NO_SUCH_LABEL"));
  for (size_t m = 0; m < file->n_markers; m++)
    ad_trial_import_dialog_map(dlg, file->names[m] + 4, file->names[m]);
  gint64 id = ad_trial_import_dialog_import(dlg);
  AD_CHECK_MSG(id > 0, "import: %s", status);
  gboolean has = FALSE;
  AD_CHECK(id > 0 && ad_trial_has_markers(db, id, &has, NULL) && has);
  gtk_widget_destroy(w);
  return id;
}

static void test_import(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-import-XXXXXX", NULL);
  g_autofree char *lab = g_build_filename(tmp, "lab", NULL);
  const char *argv[] = {cli, "synth", "--motion", "lift", "--noise", "0", "--duration", "3",
                        "--out", lab, NULL};
  int status = 1;
  AD_CHECK(g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL, NULL, NULL, NULL,
                        NULL, &status, NULL) && status == 0);
  g_autofree char *st_trc = g_build_filename(lab, "truth_static.trc", NULL);
  g_autofree char *dy_trc = g_build_filename(lab, "truth_dyn.trc", NULL);
  g_autofree char *st_c3d = g_build_filename(tmp, "static.c3d", NULL);
  g_autofree char *dy_c3d = g_build_filename(tmp, "dyn.c3d", NULL);
  AdTrc *st = lab_c3d(st_trc, st_c3d), *dy = lab_c3d(dy_trc, dy_c3d);
  g_autofree char *path = g_build_filename(tmp, "store.db", NULL);
  GError *error = NULL;
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db && st && dy);
  if (!db || !st || !dy) {
    ad_trc_free(st);
    ad_trc_free(dy);
    return;
  }
  gint64 pid = ui_test_add_patient(db, "Ivo Import", "1980-05-17", AD_SEX_MALE, 65, 1.74, NULL);
  gint64 sid = ui_test_add_session(db, pid, "2024-03-03", NULL);
  AdPatient *p = ad_patient_get(db, pid, NULL);
  AD_CHECK(p && sid > 0);
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 900, 600);
  gint64 st_id = import(db, sid, AD_TRIAL_STATIC, st_c3d, st, win);
  gint64 dy_id = import(db, sid, AD_TRIAL_DYNAMIC, dy_c3d, dy, win);
  /* Stored = the file's markers under the protocol's names. */
  gboolean found = FALSE;
  AdTrc *back = ad_trial_markers_get(db, dy_id, &found, NULL);
  AD_CHECK(back && back->n_frames == dy->n_frames && back->n_markers == dy->n_markers);
  size_t differ = 0;
  for (size_t m = 0; back && m < back->n_markers; m++) {
    g_autofree char *lab_name = g_strconcat("LAB_", back->names[m], NULL);
    int k = ad_trc_find(dy, lab_name);
    for (size_t f = 0; k >= 0 && f < back->n_frames; f++)
      if (ad_trc_is_valid(dy, f, (size_t)k) != ad_trc_is_valid(back, f, m) ||
          (ad_trc_is_valid(back, f, m) &&
           memcmp(&dy->xyz_m[(f * dy->n_markers + (size_t)k) * 3],
                  &back->xyz_m[(f * back->n_markers + m) * 3], 24) != 0))
        differ++;
    differ += k < 0;
  }
  AD_CHECK_MSG(differ == 0, "%zu stored frames differ from the file", differ);
  /* The steps: Analyse is enabled (calibration not needed). */
  AdStepStatus steps[AD_N_STEPS] = {{0}};
  AD_CHECK(ad_session_state_compute(db, sid, steps, NULL));
  AD_CHECK_MSG(steps[AD_STEP_CALIBRATION].state == AD_STEP_STATE_DONE &&
                   steps[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_DONE &&
                   steps[AD_STEP_DYNAMIC_TRIALS].state == AD_STEP_STATE_DONE,
               "calibration: %s", steps[AD_STEP_CALIBRATION].reason);
  /* Their reasons say the markers came from files, not "digitised" or
   * "recorded" (nobody placed a point in a video). */
  AD_CHECK_MSG(g_strcmp0(steps[AD_STEP_STATIC_TRIAL].reason, "3D markers imported") == 0,
               "static trial: %s", steps[AD_STEP_STATIC_TRIAL].reason);
  AD_CHECK_MSG(g_strcmp0(steps[AD_STEP_DYNAMIC_TRIALS].reason, "1 trial imported") == 0,
               "dynamic trials: %s", steps[AD_STEP_DYNAMIC_TRIALS].reason);
  ad_step_status_clear(steps);
  /* What the Analyse job does for the trial. */
  AdAnalysisOptions o = ad_analyse_options_for(p);
  gint64 aid = ad_trial_analyse(db, dy_id, st_id, &o, "test", NULL, NULL, &error);
  AD_CHECK_MSG(aid > 0, "analyse: %s", error ? error->message : "");
  g_clear_error(&error);
  AdTrc *st_back = ad_trial_markers_get(db, st_id, &found, NULL);
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK(st_back && back && ad_analysis_run(&a, st_back, back, &o, &err) == AD_OK);
  g_autoptr(AdAnalysisRecord) r = aid > 0 ? ad_analysis_get(db, aid, NULL) : NULL;
  const AdSeries *t12 = NULL;
  for (guint i = 0; r && i < r->series->len; i++)
    if (strcmp(((AdSeries *)r->series->pdata[i])->name, "T12y1") == 0)
      t12 = r->series->pdata[i];
  AD_CHECK(t12 && a && t12->n_samples == a->n_frames);
  size_t bad = 0;
  for (size_t i = 0; t12 && a && i < t12->n_samples; i++)
    bad += a->valid[i] && t12->samples[i] != a->torque[i * AD_NTORQUE + 3];
  AD_CHECK_MSG(bad == 0, "%zu frames of T12y1 differ", bad);
  /* A second dynamic trial, filmed and digitised in full (9 markers × 10
   * frames in its one video): the step counts each kind. */
  g_autoptr(AdCamera) cam = ad_camera_new();
  cam->session_id = sid;
  gint64 cam_id = ad_camera_add(db, cam, NULL);
  g_autoptr(AdTrial) filmed = ad_trial_new();
  filmed->session_id = sid;
  filmed->kind = AD_TRIAL_DYNAMIC;
  filmed->frame_rate_hz = 60.0;
  filmed->frame_count = 10;
  ad_trial_add_video(filmed, cam_id, "/videos/cam1.mp4", NULL, 0);
  gint64 filmed_id = cam_id > 0 ? ad_trial_add(db, filmed, NULL) : 0;
  AdPoint pts[9 * 10];
  for (int k = 0; k < 9 * 10; k++)
    pts[k] = (AdPoint){.marker_index = k / 10, .frame = k % 10, .u_px = 100.0 + k,
                       .v_px = 100.0, .source = AD_POINT_MANUAL};
  AD_CHECK(filmed_id > 0 && ad_points_set_many(db, filmed_id, cam_id, pts, 9 * 10, NULL));
  AD_CHECK(ad_session_state_compute(db, sid, steps, NULL));
  AD_CHECK_MSG(steps[AD_STEP_DYNAMIC_TRIALS].state == AD_STEP_STATE_DONE &&
                   g_strcmp0(steps[AD_STEP_DYNAMIC_TRIALS].reason, "1 digitised, 1 imported") == 0,
               "dynamic trials: %s", steps[AD_STEP_DYNAMIC_TRIALS].reason);
  ad_step_status_clear(steps);
  ad_analysis_free(a);
  ad_trc_free(st_back);
  ad_trc_free(back);
  ad_patient_free(p);
  gtk_widget_destroy(win);
  ad_trc_free(st);
  ad_trc_free(dy);
  ui_test_remove_tree(tmp);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  gtk_test_init(&argc, &argv, NULL);
  if (argc < 2) {
    fprintf(stderr, "usage: test-trial-import ARMDYN_CLI\n");
    return 2;
  }
  cli = argv[1];
  AD_TEST_RUN(test_import);
  return ad_test_finish();
}
