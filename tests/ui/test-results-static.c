/* test-results-static.c — the Results screen's warning on a short static
 * trial (issue 9) under Xvfb. A session whose static trial is 30 frames at
 * 60 Hz (0.5 s) shows, above "Frames not analysed", the warning with the
 * length worked out here (0.50 s, 30 frames, under the 2 s advised); once
 * a newer static trial of 150 frames (2.5 s) is the session's latest (the
 * one Analyse uses), the screen loaded again shows no warning; a static
 * trial of 120 frames at 60 Hz (exactly 2 s) is not warned either. The
 * lab checks' warnings (arm not hanging, medial directions against the
 * side) on the screen and in the report: see lab_warning_case. */
#include "config.h"

#include "ad-report-doc.h"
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

static void analysed_with(AdDb *db, gint64 tid, const char *parameters)
{
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ui_test_add_analysis(db, tid, parameters, RATE, 60, &error) > 0, "%s",
               error ? error->message : "");
}

static void analysed(AdDb *db, gint64 tid)
{
  analysed_with(db, tid, "--test\n");
}

/* A new empty store `name` in `tmp`, NULL (a failed check) when it cannot be made. */
static AdDb *new_store(const char *tmp, const char *name)
{
  g_autofree char *path = g_build_filename(tmp, name, NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  return db;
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
  g_autoptr(GError) error = NULL;
  AdDb *db = new_store(tmp, "r.db");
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
  /* the report's name of the trial: its kind (the session's only static
   * trial) and its name */
  (void)s1;
  const char *name = "Static trial: short static";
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
  (void)s3;
  /* two static trials now: each named by its place among them */
  AD_CHECK_MSG(!warning(screen, "Static trial 1: short static") &&
                   !warning(screen, "Static trial 2: long static"),
               "warned on a 2.5 s static");
  /* exactly 2 s: not warned */
  gint64 s4 = add_trial(db, session, AD_TRIAL_STATIC, "two seconds", 120);
  ad_step_screen_unload(AD_STEP_SCREEN(screen));
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  ui_test_spin_for(0.3);
  (void)s4;
  AD_CHECK_MSG(!warning(screen, "Static trial 3: two seconds"), "warned on a 2.0 s static");
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

/* The lab checks (look5): a dynamic trial whose stored analysis says the
 * arm did not hang in the static trial (47.25° from up) or that the medial
 * directions contradict the side — as db's ad_analysis_record_from_run
 * keeps `analyse`'s checks — shows the warning on the Results screen when
 * that trial is shown, and the report's measurement quality lists it; a
 * trial whose checks passed (8°, no codes) shows none. `code` is the
 * analysis's warning, `words` what the English message must say. */
static void lab_warning_case(const char *code, const char *const *words)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-results-lab-XXXXXX", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = new_store(tmp, "r.db");
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Lab Axes", "1970-01-01", AD_SEX_FEMALE, 60, 1.65,
                                       NULL);
  gint64 session = ui_test_add_session(db, patient, "2026-12-17", NULL);
  add_trial(db, session, AD_TRIAL_STATIC, "static", 150); /* 2.5 s: no short-static warning */
  gint64 bad = add_trial(db, session, AD_TRIAL_DYNAMIC, "reach", 60);
  gint64 good = add_trial(db, session, AD_TRIAL_DYNAMIC, "turn", 60);
  g_autofree char *params = g_strdup_printf("--test\nlab-check-arm-from-up-deg=%s\n"
                                            "lab-check-warnings=%s\n",
                                            "47.25", code);
  analysed_with(db, bad, params);
  analysed_with(db, good, "--test\nlab-check-arm-from-up-deg=8\n");
  GtkWidget *screen = ad_results_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1180, 960);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  /* The screen and the report name a trial alike (look13): its kind and
   * place among the session's dynamic trials, then its name. */
  const char *bad_name = "Dynamic trial 1: reach", *good_name = "Dynamic trial 2: turn";
  const char *bad_report = bad_name, *good_report = good_name;
  for (int pass = 0; pass < 2; pass++) {
    AD_CHECK(ad_results_screen_show_trial(AD_RESULTS_SCREEN(screen), pass ? good : bad));
    ui_test_spin_for(0.3);
    GtkWidget *l = warning(screen, bad_name);
    if (pass) {
      AD_CHECK_MSG(!l && !warning(screen, good_name), "%s: warned on a trial whose checks passed",
                   code);
      continue;
    }
    AD_CHECK_MSG(l != NULL, "%s: no warning on the Results screen", code);
    const char *text = l ? gtk_label_get_text(GTK_LABEL(l)) : "";
    for (const char *const *w = words; *w; w++)
      AD_CHECK_MSG(strstr(text, *w) != NULL, "%s: the screen says '%s', not '%s'", code, text, *w);
    printf("%s on the screen: %s\n", code, text);
  }
  /* The report's measurement quality: the same warning for the same trial
   * (the PDF read back by poppler's pdftotext, white space collapsed). */
  gint64 ids[2] = {bad, good};
  g_autoptr(AdReportDoc) doc = ad_report_doc_load(db, session, ids, 2, NULL, &error);
  AD_CHECK_MSG(doc != NULL, "%s", error ? error->message : "");
  g_autofree char *pdf = g_build_filename(tmp, "report.pdf", NULL);
  g_autofree char *out = NULL;
  const char *argv[] = {"pdftotext", pdf, "-", NULL};
  g_autofree char *pdftotext = g_find_program_in_path("pdftotext");
  if (!pdftotext) {
    printf("report not checked: pdftotext (poppler-utils) is not installed\n");
  } else if (doc && ad_report_doc_write_pdf(doc, pdf, &error) &&
             g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, &out, NULL,
                          NULL, &error)) {
    g_auto(GStrv) parts = g_strsplit_set(out, " \n\t\f", -1);
    g_autofree char *flat = g_strjoinv(" ", parts);
    g_autofree char *first = g_strdup_printf("%s: %s", bad_report, words[0]);
    AD_CHECK_MSG(strstr(flat, first) != NULL, "%s: the report does not say '%s'", code, first);
    for (const char *const *w = words; *w; w++)
      AD_CHECK_MSG(strstr(flat, *w) != NULL, "%s: the report does not say '%s'", code, *w);
    g_autofree char *other = g_strdup_printf("%s: in the static", good_report);
    g_autofree char *other2 = g_strdup_printf("%s: the medial", good_report);
    AD_CHECK_MSG(!strstr(flat, other) && !strstr(flat, other2), "%s: warned on %s", code,
                 good_report);
  } else {
    AD_CHECK_MSG(FALSE, "the report: %s", error ? error->message : "no document");
  }
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

static void test_arm_not_hanging(void)
{
  static const char *const words[] = {"in the static trial the arm is 47° from hanging down "
                                      "(more than 30°)", "Lab axis up", NULL};
  lab_warning_case("arm_not_hanging", words);
}

static void test_medial_wrong(void)
{
  static const char *const words[] = {"the medial directions of the static trial contradict "
                                      "the analysed side", "Subject faces", NULL};
  lab_warning_case("medial_contradicts_side", words);
}

/* The report's comparison (§5) while the patient's earlier session has a
 * trial of the same kind digitised but not analysed: it says so, not that
 * there is none (look18); once analysed, that session is compared. */
static void test_compare_not_analysed(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-results-compare-XXXXXX", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = new_store(tmp, "c.db");
  if (!db)
    return;
  gint64 patient = ui_test_add_patient(db, "Two Visits", "1970-01-01", AD_SEX_FEMALE, 60, 1.65,
                                       NULL);
  gint64 before = ui_test_add_session(db, patient, "2026-11-02", NULL);
  gint64 old_reach = add_trial(db, before, AD_TRIAL_DYNAMIC, "reach", 60);
  gint64 now = ui_test_add_session(db, patient, "2026-12-17", NULL);
  add_trial(db, now, AD_TRIAL_STATIC, "static", 150);
  analysed(db, add_trial(db, now, AD_TRIAL_DYNAMIC, "reach", 60));
  g_autofree char *pdftotext = g_find_program_in_path("pdftotext");
  if (!pdftotext) {
    printf("comparison not checked: pdftotext (poppler-utils) is not installed\n");
    ad_db_close(db);
    ui_test_remove_tree(tmp);
    return;
  }
  for (int pass = 0; pass < 2; pass++) {
    if (pass == 1)
      analysed(db, old_reach);
    g_autoptr(AdReportDoc) doc = ad_report_doc_load(db, now, NULL, 0, NULL, &error);
    AD_CHECK_MSG(doc != NULL, "%s", error ? error->message : "");
    g_autofree char *pdf = g_build_filename(tmp, "report.pdf", NULL);
    g_autofree char *out = NULL;
    const char *argv[] = {"pdftotext", pdf, "-", NULL};
    AD_CHECK_MSG(doc && ad_report_doc_write_pdf(doc, pdf, &error) &&
                     g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL,
                                  &out, NULL, NULL, &error),
                 "%s", error ? error->message : "no document");
    g_auto(GStrv) parts = g_strsplit_set(out ? out : "", " \n\t\f", -1);
    g_autofree char *flat = g_strjoinv(" ", parts);
    const char *none = "There is no earlier session";
    const char *later = "not analysed yet";
    AD_CHECK_MSG(!strstr(flat, none), "pass %d: the report says '%s'", pass, none);
    AD_CHECK_MSG((strstr(flat, later) != NULL) == (pass == 0), "pass %d: '%s' %s", pass, later,
                 pass == 0 ? "not said" : "said after the analysis");
    if (pass == 1)
      AD_CHECK_MSG(strstr(flat, "This session") != NULL, "no comparison table");
  }
  ad_db_close(db);
  ui_test_remove_tree(tmp);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  setlocale(LC_ALL, "");
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_static_warning);
  AD_TEST_RUN(test_arm_not_hanging);
  AD_TEST_RUN(test_medial_wrong);
  AD_TEST_RUN(test_compare_not_analysed);
  return ad_test_finish();
}
