/* test-results-static.c — the Results screen's warning on a short static
 * trial (issue 9) under Xvfb. A session whose static trial is 30 frames at
 * 60 Hz (0.5 s) shows, above "Frames not analysed", the warning with the
 * length worked out here (0.50 s, 30 frames, under the 2 s advised); once
 * a newer static trial of 150 frames (2.5 s) is the session's latest (the
 * one Analyse uses), the screen loaded again shows no warning; a static
 * trial of 120 frames at 60 Hz (exactly 2 s) is not warned either. */
#include "config.h"

#include "ad-results-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <locale.h>
#include <math.h>
#include <string.h>

#define RATE 60.0

static gint64 add_trial(AdDb *db, gint64 session, AdTrialKind kind, const char *label, int frames)
{
  gint64 tid = ui_test_add_trial(db, session, kind, label, RATE, frames, NULL);
  AD_CHECK(tid > 0);
  return tid;
}

static void analysed(AdDb *db, gint64 tid)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = tid;
  r->parameters = g_strdup("--test\n");
  r->engine_version = g_strdup("test");
  double v[60];
  for (int i = 0; i < 60; i++)
    v[i] = sin(G_PI * i / RATE);
  ad_analysis_record_add_series(r, "elbow_flexion", "rad", 0, RATE, v, 60);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, RATE, v, 60);
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ad_analysis_add(db, r, &error) > 0, "%s", error ? error->message : "");
}

static gboolean is_warning(GtkWidget *w, gconstpointer prefix)
{
  return GTK_IS_LABEL(w) && g_str_has_prefix(gtk_label_get_text(GTK_LABEL(w)), prefix);
}

/* The visible label that says the static trial is short, or NULL. */
static GtkWidget *warning(GtkWidget *screen, const char *static_name)
{
  g_autofree char *prefix = g_strdup_printf("%s: ", static_name);
  GtkWidget *l = ui_test_find(screen, is_warning, prefix);
  return l && gtk_widget_get_mapped(l) ? l : NULL;
}

static void test_static_warning(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-results-static-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "r.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Static Length", "1970-01-01", AD_SEX_MALE, 70, 1.75,
                                       NULL);
  gint64 session = ui_test_add_session(db, patient, "2026-12-17", NULL);
  gint64 s1 = add_trial(db, session, AD_TRIAL_STATIC, "short static", 30);
  analysed(db, add_trial(db, session, AD_TRIAL_DYNAMIC, "reach", 60));
  GtkWidget *screen = ad_results_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1180, 960);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  ui_test_spin_for(0.3);
  /* the report's "Trial N: label" name */
  g_autofree char *name = g_strdup_printf(_("Trial %lld: %s"), (long long)s1, "short static");
  GtkWidget *l = warning(screen, name);
  AD_CHECK_MSG(l != NULL, "no warning for a 0.5 s static trial");
  if (l) {
    const char *text = gtk_label_get_text(GTK_LABEL(l));
    AD_CHECK_MSG(strstr(text, "0.50 s") && strstr(text, "30") && strstr(text, " 2 s"), "%s",
                 text);
    printf("warning shown: %s\n", text);
  }
  /* a newer static trial of 2.5 s: the latest, so no warning */
  gint64 s3 = add_trial(db, session, AD_TRIAL_STATIC, "long static", 150);
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  ui_test_spin_for(0.3);
  g_autofree char *name3 = g_strdup_printf(_("Trial %lld: %s"), (long long)s3, "long static");
  AD_CHECK_MSG(!warning(screen, name) && !warning(screen, name3), "warned on a 2.5 s static");
  /* exactly 2 s: not warned */
  gint64 s4 = add_trial(db, session, AD_TRIAL_STATIC, "two seconds", 120);
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  ui_test_spin_for(0.3);
  g_autofree char *name4 = g_strdup_printf(_("Trial %lld: %s"), (long long)s4, "two seconds");
  AD_CHECK_MSG(!warning(screen, name4), "warned on a 2.0 s static");
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

int main(int argc, char **argv)
{
  if (!g_getenv("DISPLAY")) {
    printf("SKIP: no X display (run under xvfb-run)\n");
    return 77;
  }
  setlocale(LC_ALL, "");
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_static_warning);
  return ad_test_finish();
}
