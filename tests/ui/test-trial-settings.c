/* test-trial-settings.c — a dynamic trial's Analysis Settings dialog
 * (ui/trials/ad-trial-settings-dialog.c, issue 10) under Xvfb, against the
 * store: it opens on the defaults; an unreadable load file is refused
 * naming the file and line; parallel axes and an empty window keep Save
 * insensitive, saying why; Save stores exactly what was shown (read back
 * through ad_trial_settings_get), and a new dialog shows the stored
 * settings, the angles' zero and the shoulder centre's method (v9)
 * included. */
#include "config.h"

#include "ad-trial-settings-dialog.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>

static gint64 a_trial(AdDb *db)
{
  gint64 pid = ui_test_add_patient(db, "Settings Dialog", "1980-05-17", AD_SEX_FEMALE, 60.0, 1.65,
                                   NULL);
  gint64 sid = ui_test_add_session(db, pid, "2026-12-16", NULL);
  AdTrial *t = ad_trial_new();
  t->session_id = sid;
  t->kind = AD_TRIAL_DYNAMIC;
  t->frame_rate_hz = 100.0;
  t->frame_count = 600;
  gint64 tid = ad_trial_add(db, t, NULL);
  ad_trial_free(t);
  return tid;
}

static gboolean same(const AdTrialSettings *a, const AdTrialSettings *b)
{
  return a->hand_mass_kg == b->hand_mass_kg && g_strcmp0(a->hand_load_path, b->hand_load_path) == 0 &&
         a->shoulder == b->shoulder && a->axes.up == b->axes.up &&
         a->neutral == b->neutral && a->shoulder_centre == b->shoulder_centre &&
         a->axes.forward == b->axes.forward &&
         ((isnan(a->from_s) && isnan(b->from_s)) || fabs(a->from_s - b->from_s) < 1e-9) &&
         ((isnan(a->to_s) && isnan(b->to_s)) || fabs(a->to_s - b->to_s) < 1e-9);
}

static void test_dialog(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-settings-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "s.db", NULL);
  g_autofree char *good = g_build_filename(tmp, "handle.csv", NULL);
  g_autofree char *bad = g_build_filename(tmp, "bad.csv", NULL);
  g_file_set_contents(good, "t,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm\n0,0,0,-20,0,0,0\n6,0,0,-20,0,0,0\n",
                      -1, NULL);
  g_file_set_contents(bad, "t,Fx_N,Fy_N,Fz_N\n0,0,0,-20\n1,0,oops,-20\n", -1, NULL);
  GError *error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 tid = a_trial(db);
  AD_CHECK(tid > 0);
  AdTrialSettingsDialog *d = AD_TRIAL_SETTINGS_DIALOG(ad_trial_settings_dialog_new(NULL, db, tid));
  g_object_ref_sink(d);
  AdTrialSettings got, want;
  ad_trial_settings_init(&want);
  ad_trial_settings_dialog_get(d, &got);
  AD_CHECK(same(&got, &want));
  ad_trial_settings_clear(&got);
  /* an unreadable file */
  AD_CHECK(!ad_trial_settings_dialog_set_load_file(d, bad));
  g_autofree char *where = g_strdup_printf("%s:3", bad);
  AD_CHECK_MSG(strstr(ad_trial_settings_dialog_get_message(d), where), "%s",
               ad_trial_settings_dialog_get_message(d));
  ad_trial_settings_dialog_get(d, &got);
  AD_CHECK(got.hand_load_path == NULL);
  ad_trial_settings_clear(&got);
  /* parallel axes, then an empty window: no Save */
  want.axes.up = AD_AXIS_PX;
  want.axes.forward = AD_AXIS_NX;
  ad_trial_settings_dialog_set(d, &want);
  AD_CHECK(!ad_trial_settings_dialog_save(d));
  AD_CHECK(strstr(ad_trial_settings_dialog_get_message(d), "axes") != NULL);
  want.axes = ad_lab_axes_default();
  want.from_s = 3.0;
  want.to_s = 2.0;
  ad_trial_settings_dialog_set(d, &want);
  AD_CHECK(!ad_trial_settings_dialog_save(d));
  AD_CHECK(strstr(ad_trial_settings_dialog_get_message(d), "window") != NULL);
  /* a full set, saved */
  want.hand_mass_kg = 1.5;
  want.hand_load_path = g_strdup(good);
  want.shoulder = AD_SHOULDER_FIXED;
  want.neutral = AD_NEUTRAL_STATIC;
  want.shoulder_centre = AD_TRIAL_CENTRE_SCORE;
  want.axes.up = AD_AXIS_PY;
  want.axes.forward = AD_AXIS_NZ;
  want.from_s = 0.5;
  want.to_s = 4.0;
  ad_trial_settings_dialog_set(d, &want);
  ad_trial_settings_dialog_get(d, &got);
  AD_CHECK(same(&got, &want) && got.hand_load_sha256 && strlen(got.hand_load_sha256) == 64);
  ad_trial_settings_clear(&got);
  AD_CHECK_MSG(ad_trial_settings_dialog_save(d), "%s", ad_trial_settings_dialog_get_message(d));
  g_object_unref(d);
  AD_CHECK(ad_trial_settings_get(db, tid, &got, NULL));
  AD_CHECK(same(&got, &want));
  ad_trial_settings_clear(&got);
  /* a new dialog shows them */
  d = AD_TRIAL_SETTINGS_DIALOG(ad_trial_settings_dialog_new(NULL, db, tid));
  g_object_ref_sink(d);
  ad_trial_settings_dialog_get(d, &got);
  AD_CHECK(same(&got, &want));
  ad_trial_settings_clear(&got);
  gtk_widget_destroy(GTK_WIDGET(d));
  g_object_unref(d);
  ad_trial_settings_clear(&want);
  ad_db_close(db);
  g_unlink(good);
  g_unlink(bad);
  g_unlink(path);
  g_autofree char *wal = g_strdup_printf("%s-wal", path), *shm = g_strdup_printf("%s-shm", path);
  g_unlink(wal);
  g_unlink(shm);
  g_rmdir(tmp);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_dialog);
  return ad_test_finish();
}
