/* test-trials-one-action.c — a trial page has one suggested (blue) action,
 * Analyse in the header bar (UI.md): the page itself shows none. It had a
 * blue Digitise… on every row (look11's tour: three blue buttons on the
 * Dynamic trials page of a session of two trials). The rows' Digitise…
 * buttons are counted too, so the check cannot pass on an empty page.
 */
#include "config.h"
#include "ad-step-screen.h"
#include "ad-trials-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"
#include <glib/gi18n.h>
#include <gtk/gtk.h>

typedef struct {
  int suggested, digitise;
} Count;

static void count(GtkWidget *w, gpointer data)
{
  Count *c = data;
  if (!gtk_widget_get_mapped(w))
    return;
  if (gtk_style_context_has_class(gtk_widget_get_style_context(w), "suggested-action"))
    c->suggested++;
  if (GTK_IS_BUTTON(w) && g_strcmp0(gtk_button_get_label(GTK_BUTTON(w)), _("_Digitise…")) == 0)
    c->digitise++;
  if (GTK_IS_CONTAINER(w))
    gtk_container_forall(GTK_CONTAINER(w), count, data);
}

static void page(AdDb *db, gint64 session_id, AdTrialKind kind, int want_rows)
{
  GtkWidget *w = ad_trials_screen_new(kind);
  GtkWidget *win = ui_test_window_with(w, 1366, 768);
  GError *error = NULL;
  AD_CHECK_MSG(ad_step_screen_load(AD_STEP_SCREEN(w), db, session_id, &error), "%s",
               error ? error->message : "");
  g_clear_error(&error);
  ui_test_spin_for(0.3);
  Count c = {0, 0};
  count(win, &c);
  printf("# %s page: %d Digitise… buttons, %d suggested actions\n",
         kind == AD_TRIAL_STATIC ? "static" : "dynamic", c.digitise, c.suggested);
  AD_CHECK_MSG(c.digitise == want_rows, "%d Digitise… buttons, want one per trial (%d)",
               c.digitise, want_rows);
  AD_CHECK_MSG(c.suggested == 0, "%d suggested actions on the page: its one is Analyse, in the "
               "header bar", c.suggested);
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  g_autofree char *dir = g_dir_make_tmp("armdyn-one-action-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(dir, "store.db", NULL);
  gint64 cam[2], trial = 0;
  gboolean ok = FALSE;
  AdDb *db = ui_test_make_trial_store(path, "One Action", 60, cam, &trial, &ok);
  AD_CHECK(db && ok);
  if (db && ok) {
    GError *error = NULL;
    g_autoptr(AdTrial) t = ad_trial_get(db, trial, &error);
    AD_CHECK(t != NULL);
    gint64 session = t ? t->session_id : 0;
    AD_CHECK(ui_test_add_trial(db, session, AD_TRIAL_DYNAMIC, "reach forward", 60, 60, &error) > 0);
    AD_CHECK(ui_test_add_trial(db, session, AD_TRIAL_DYNAMIC, "reach up", 60, 60, &error) > 0);
    AD_CHECK(ui_test_add_trial(db, session, AD_TRIAL_STATIC, "standing", 60, 60, &error) > 0);
    g_clear_error(&error);
    int first_static = t && t->kind == AD_TRIAL_STATIC;
    page(db, session, AD_TRIAL_DYNAMIC, 2 + !first_static);
    page(db, session, AD_TRIAL_STATIC, 1 + first_static);
  }
  if (db)
    ad_db_close(db);
  ui_test_remove_tree(dir);
  return ad_test_finish();
}
