/* test-digitiser-width.c — the digitiser fits the window on a 1366 × 768
 * laptop screen in every language (look7, 2026-12-17; look6 checked a
 * 1600 px screen: 1390 px in English, 1502 in Italian, the bar over the
 * views the widest part — Track Backward and Occluded are now icons). In Italian its toolbar
 * ("Traccia all'indietro", "Mantieni fermi", the trial menu fixed at
 * 260 px) asked for more than the room left beside the session sidebar:
 * the window grew past the screen's right edge, the marker list's
 * "Residuo 3D", the frame counter and the window's close button were cut
 * off, and the window stayed that wide on the Report screen too.
 *
 * Checked under Xvfb, in English and (with --italian) with the Italian
 * catalogue: the minimum width of each digitiser screen (static and
 * dynamic) plus the minimum width of the session page's sidebar, is at most the 1366 px of a
 * laptop's screen (the workshop's is 1600 px: the width the README's
 * quick start and the e2e tests give the window), and each digitiser's
 * minimum height at that width within its 768 px. The sidebar is measured here on a real session
 * page; the budget is the screen's, not a figure read from the code.
 * Then the session page's minimum height on every step (Calibration,
 * Static, Dynamic, Results, Report) at 1366 px wide: within 768 px less
 * the header bar (laptop: the homogeneous step stack gave every step the
 * Calibration screen's 771 px, 788 in Italian).
 */
#include "config.h"

#include "ad-application.h"
#include "ad-digitiser-private.h" /* the marker list, the current marker */
#include "ad-digitiser-screen.h"
#include "ad-session-page.h"
#include "ad-trial-step.h"
#include "armdyn-db.h"
#include "ad_test.h"
#include "ui-test-util.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <locale.h>
#include <string.h>

static gboolean italian;

static gboolean label_is(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && g_strcmp0(gtk_label_get_text(GTK_LABEL(w)), text) == 0;
}
static const char *probe_path; /* db-probe, which makes the demo store */

#define SCREEN_W 1366 /* a laptop's screen (look7; look6 checked 1600) */
#define SCREEN_H 768
#define WINDOW_FRAME_W 40 /* px of the screen's width a window's frame may take */

static int min_width(GtkWidget *w)
{
  int min = 0, nat = 0;
  gtk_widget_get_preferred_width(w, &min, &nat);
  return min;
}

/* The minimum height at width w. */
static int min_height_for(GtkWidget *wd, int w)
{
  int min = 0, nat = 0;
  gtk_widget_get_preferred_height_for_width(wd, w, &min, &nat);
  return min;
}

static gboolean is_combo(GtkWidget *w, gconstpointer unused)
{
  (void)unused;
  return GTK_IS_COMBO_BOX(w) && gtk_widget_get_mapped(w);
}

/* The trial menu of `dig` at the window's size now: its trial's name read
 * whole (a combo box shows its natural width when it has it; at 1366 px
 * it read "Dynamic trial 1: lift forward to hori…", look15). */
static void check_trial_menu(GtkWidget *dig, const char *what)
{
  GtkWidget *combo = ui_test_find(dig, is_combo, NULL);
  AD_CHECK_MSG(combo != NULL, "%s: no trial menu", what);
  if (!combo)
    return;
  int min = 0, nat = 0;
  gtk_widget_get_preferred_width(combo, &min, &nat);
  int got = gtk_widget_get_allocated_width(combo);
  printf("%s (%s): the trial menu is %d px wide, its name needs %d px\n", what,
         italian ? "it" : "en", got, nat);
  AD_CHECK_MSG(got >= nat, "%s (%s): the trial menu is %d px wide, its trial's name needs %d px",
               what, italian ? "it" : "en", got, nat);
}

/* Every marker made current in turn (as a click or Tab goes on to the
 * next): its row in the marker list shows whole in the list's scroller.
 * At 1366 × 768 the static trial's list shows 8 of its 16 rows and the
 * list stayed at the top, so the ninth marker on was out of sight (look20;
 * the technician could not see which marker a click would place). */
static void check_rows_show(AdDigitiserScreen *dig, const char *what)
{
  GtkWidget *list = GTK_WIDGET(dig->marker_list);
  GtkWidget *sc = gtk_widget_get_ancestor(list, GTK_TYPE_SCROLLED_WINDOW);
  AD_CHECK_MSG(sc != NULL, "%s: the marker list has no scroller", what);
  if (!sc)
    return;
  int hidden = 0, first_hidden = -1, n = dig->n_markers;
  for (int k = 0; k < n; k++) {
    ad_dig_set_marker(dig, k);
    ui_test_spin_for(0.02);
    GtkWidget *row = GTK_WIDGET(gtk_list_box_get_row_at_index(dig->marker_list, k));
    int y = -1;
    gboolean ok = row && gtk_widget_translate_coordinates(row, sc, 0, 0, NULL, &y);
    int h = row ? gtk_widget_get_allocated_height(row) : 0;
    if (!ok || y < 0 || y + h > gtk_widget_get_allocated_height(sc)) {
      if (first_hidden < 0)
        first_hidden = k;
      hidden++;
    }
  }
  printf("%s (%s): %d markers, %d current rows out of sight in a %d px list\n", what,
         italian ? "it" : "en", n, hidden, gtk_widget_get_allocated_height(sc));
  AD_CHECK_MSG(n > 0 && hidden == 0, "%s (%s): %d of %d markers' rows out of sight when current "
               "(the first: marker %d)", what, italian ? "it" : "en", hidden, n, first_hidden + 1);
  ad_dig_set_marker(dig, 0);
}

/* At 1366 × 768 the video keeps most of the digitiser's height: each
 * camera's view at least half of the screen's, the timeline at most a fifth
 * (look21: the static trial's 16 strips of 14 px took 232 px and left the
 * views 255 of the screen's 668). */
static void check_video_height(AdDigitiserScreen *dig, const char *what)
{
  int hd = gtk_widget_get_allocated_height(GTK_WIDGET(dig));
  int hv = gtk_widget_get_allocated_height(GTK_WIDGET(dig->view[0]));
  int ht = gtk_widget_get_allocated_height(GTK_WIDGET(dig->timeline));
  printf("%s (%s): at %d px of height the views are %d px, the timeline %d px (%d strips)\n",
         what, italian ? "it" : "en", hd, hv, ht, dig->n_markers);
  AD_CHECK_MSG(2 * hv >= hd, "%s (%s): the views are %d px of the digitiser's %d px", what,
               italian ? "it" : "en", hv, hd);
  AD_CHECK_MSG(5 * ht <= hd, "%s (%s): the timeline is %d px of the digitiser's %d px", what,
               italian ? "it" : "en", ht, hd);
}

static gboolean is_stack(GtkWidget *w, gconstpointer unused)
{
  (void)unused;
  return GTK_IS_STACK(w);
}

/* The sidebar's share of the session page's minimum width: the page's
 * minimum less that of its stack of step screens. */
static int sidebar_width(GtkWidget *page)
{
  GtkWidget *stack = ui_test_find(page, is_stack, NULL); /* the first GtkStack */
  AD_CHECK(stack != NULL);
  return min_width(page) - (stack ? min_width(stack) : 0);
}

/* The window's content on the demo's first session (db-probe demo: its
 * real videos, calibrated cameras and digitised trials), each digitiser
 * opened on its trial: its minimum width. */
static void test_fits(void)
{
  g_autofree char *dir = g_dir_make_tmp("armdyn-width-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(dir, "demo.db", NULL);
  const char *argv[] = {probe_path, "demo", path, NULL};
  int status = -1;
  GError *error = NULL;
  AD_CHECK_MSG(g_spawn_sync(NULL, (char **)argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL, NULL, NULL,
                            NULL, NULL, &status, &error) && status == 0,
               "db-probe demo: %s", error ? error->message : "failed");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 1200, 800);
  AdSessionPage *page = AD_SESSION_PAGE(ad_session_page_new());
  gtk_container_add(GTK_CONTAINER(win), GTK_WIDGET(page));
  gtk_widget_show_all(win);
  AD_CHECK_MSG(ad_session_page_load(page, db, 1, &error), "%s", error ? error->message : "");
  int side = sidebar_width(GTK_WIDGET(page));
  AD_CHECK_MSG(side > 100, "the sidebar measured %d px", side);
  g_autoptr(GPtrArray) trials = ad_trial_list(db, 1, &error);
  AD_CHECK(trials && trials->len >= 2);
  const AdSessionStep steps[2] = {AD_STEP_STATIC_TRIAL, AD_STEP_DYNAMIC_TRIALS};
  for (int k = 0; trials && k < 2; k++) {
    GtkWidget *step = ad_session_page_get_step_widget(page, steps[k]);
    AdDigitiserScreen *dig = AD_DIGITISER_SCREEN(ad_trial_step_get_digitiser(AD_TRIAL_STEP(step)));
    gint64 id = 0;
    for (guint i = 0; i < trials->len && !id; i++) {
      const AdTrial *t = trials->pdata[i];
      if ((t->kind == AD_TRIAL_STATIC) == (k == 0))
        id = t->id;
    }
    ad_session_page_show_step(page, steps[k]);
    gtk_stack_set_visible_child(GTK_STACK(step), GTK_WIDGET(dig));
    AD_CHECK_MSG(ad_digitiser_screen_open_trial(dig, id, &error), "%s",
                 error ? error->message : "");
    g_clear_error(&error);
    ui_test_spin_for(1.0);
    int w = min_width(GTK_WIDGET(page));
    const char *what = k ? "dynamic" : "static";
    /* Its height at that width: within a 768 px screen less the window's
     * header bar (~50 px); the whole page on every step is checked below. */
    int hd = min_height_for(GTK_WIDGET(dig), SCREEN_W - side);
    printf("%s digitiser (%s): %d px tall at %d px wide (%d px at 1600 px)\n", what,
           italian ? "it" : "en", hd, SCREEN_W - side, min_height_for(GTK_WIDGET(dig), 1600 - side));
    AD_CHECK_MSG(hd <= SCREEN_H - 50, "%s digitiser (%s): %d px tall, more than a %d px screen holds",
                 what, italian ? "it" : "en", hd, SCREEN_H);
    printf("%s digitiser (%s): the session page needs %d px (sidebar %d px; screen %d px)\n", what,
           italian ? "it" : "en", w, side, SCREEN_W);
    AD_CHECK_MSG(w <= SCREEN_W, "%s digitiser (%s): the session page needs %d px, more than the %d px screen",
                 what, italian ? "it" : "en", w, SCREEN_W);
    /* The page as wide as the laptop's screen: the trial's name whole. */
    gtk_window_resize(GTK_WINDOW(win), SCREEN_W, SCREEN_H - 50);
    ui_test_spin_for(0.3);
    check_trial_menu(GTK_WIDGET(dig), what);
    check_rows_show(dig, what);
    check_video_height(dig, what);
    /* the keys' line under the views read whole (Italian: "… Ctrl+1/2: un…"),
     * in a window narrower than the screen by its frame: look16's real
     * window was 1336 px wide on the 1366 px screen, and the old line
     * ("Clic: posiziona · …") is cut below 1350 px but fitted this test's
     * 1366 px window (1004 of its row's 1010 px; look18) */
    gtk_window_resize(GTK_WINDOW(win), SCREEN_W - WINDOW_FRAME_W, SCREEN_H - 50);
    ui_test_spin_for(0.3);
    GtkWidget *keys = ui_test_find(
        GTK_WIDGET(dig), label_is,
        _("Enter: accept the ring · Tab: next marker · ←/→: frame · Ctrl+1/2: one view"));
    AD_CHECK_MSG(keys && !pango_layout_is_ellipsized(gtk_label_get_layout(GTK_LABEL(keys))),
                 "%s (%s): the keys' line is %s", what, italian ? "it" : "en",
                 keys ? "cut" : "not there");
    gtk_window_resize(GTK_WINDOW(win), 1200, 800);
  }
  /* Every step: the session page's minimum height at the screen's width
   * within the screen less the window's header bar. (The step stack was
   * homogeneous: the Calibration screen's two cards, 771 px with the
   * page's margins, set the height of every step — laptop, 2026-12-17.) */
  static const struct {
    AdSessionStep step;
    const char *name;
  } all[] = {{AD_STEP_CALIBRATION, "Calibration"},
             {AD_STEP_STATIC_TRIAL, "Static"},
             {AD_STEP_DYNAMIC_TRIALS, "Dynamic"},
             {AD_STEP_ANALYSIS, "Results"},
             {AD_STEP_REPORT, "Report"}};
  for (gsize k = 0; k < G_N_ELEMENTS(all); k++) {
    ad_session_page_show_step(page, all[k].step);
    ui_test_spin_for(0.3); /* past the stack's 200 ms crossfade */
    int h = min_height_for(GTK_WIDGET(page), SCREEN_W);
    printf("%s step (%s): the session page needs %d px of height at %d px wide\n", all[k].name,
           italian ? "it" : "en", h, SCREEN_W);
    AD_CHECK_MSG(h <= SCREEN_H - 50, "%s step (%s): the session page needs %d px of height, "
                 "more than a %d px screen holds below the header bar",
                 all[k].name, italian ? "it" : "en", h, SCREEN_H);
  }
  /* The sidebar's longest reasons are read whole (they were cut with
   * "…" in Italian, the analysis' "Richiede una prova statica e una
   * dinam…"), and the page still fits the screen's height. */
  g_autofree char *cams = g_strdup_printf(_("%u of %u cameras calibrated; two are needed"), 1u, 2u);
  const char *longest[AD_N_STEPS] = {_("Not needed: the trials' 3D markers were imported"),
                                     _("Under 1 % of the positions digitised"), cams,
                                     _("Needs a static and a dynamic trial"),
                                     _("Needs an analysis")};
  for (int k = 0; k < AD_N_STEPS; k++)
    ad_session_page_set_step_state(page, (AdSessionStep)k, AD_STEP_STATE_TODO, longest[k]);
  ui_test_spin_for(0.3);
  for (int k = 0; k < AD_N_STEPS; k++) {
    GtkWidget *l = ui_test_find(GTK_WIDGET(page), label_is, longest[k]);
    AD_CHECK_MSG(l != NULL, "no sidebar label '%s'", longest[k]);
    AD_CHECK_MSG(l && !pango_layout_is_ellipsized(gtk_label_get_layout(GTK_LABEL(l))),
                 "sidebar (%s): '%s' is cut short", italian ? "it" : "en", longest[k]);
  }
  ad_session_page_show_step(page, AD_STEP_CALIBRATION);
  ui_test_spin_for(0.3);
  int hs = min_height_for(GTK_WIDGET(page), SCREEN_W);
  AD_CHECK_MSG(hs <= SCREEN_H - 50, "with the longest reasons (%s) the page needs %d px of height",
               italian ? "it" : "en", hs);
  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(dir);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--italian") == 0)
      italian = TRUE;
    else if (strcmp(argv[i], "--probe") == 0 && i + 1 < argc)
      probe_path = argv[++i];
  if (!probe_path) {
    printf("usage: test-digitiser-width --probe DB_PROBE [--italian]\n");
    return 2;
  }
  if (italian) {
    if (!ui_test_italian())
      return 77;
  }
  ui_test_gtk_init(argv[0]);
  ad_application_load_style();
  AD_TEST_RUN(test_fits);
  return ad_test_finish();
}
