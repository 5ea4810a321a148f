/* test-results-other-arm.c — the Results screen's car controls leave out
 * the controls for the hand of the arm NOT analysed (the library's "arm"
 * column; ad-report-norms.c marks them other_arm) and say them in one line
 * under the table, never as "not reached" (look11: the left hand's
 * steering grips at −327 mm, "○ not reached yet", for a right arm). A
 * matrix built here: the other hand left, right, or none; 0, 1 or 3 of
 * its controls; each with a limiting joint, so a wrong row would be
 * charted too.
 */
#include "config.h"

#include "ad-report-norms.h"
#include "ad-results-tables.h"
#include "ad_test.h"

#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <math.h>
#include <string.h>

static void control_free(gpointer p)
{
  AdReportControl *c = p;
  g_free(c->label);
  g_free(c);
}

static AdReportControl *control(const char *label, gboolean other, gboolean left)
{
  AdReportControl *c = g_new0(AdReportControl, 1);
  c->label = g_strdup(label);
  c->in_arm_range = TRUE;
  c->margin_mm = other ? (double)NAN : -327;
  c->limiting = other ? -1 : 0;
  c->ratio = other ? (double)NAN : 0.5;
  c->demand_Nm = other ? (double)NAN : 2.0;
  c->capacity_Nm = other ? (double)NAN : 4.0;
  c->other_arm = other;
  c->left = left;
  return c;
}

static void check_case(gboolean left, int n_other)
{
  AdResultsTables t;
  ad_results_tables_init(&t);
  GtkWidget *w = ad_results_tables_control_widget(&t);
  g_object_ref_sink(w);
  GPtrArray *cs = g_ptr_array_new_with_free_func(control_free);
  const int n_own = 2;
  /* the other hand's interleaved with this arm's, as in the library */
  for (int i = 0, own = 0, other = 0; i < n_own + n_other; i++) {
    gboolean is_other = other < n_other && (own == n_own || i % 2 == 1);
    g_autofree char *label = g_strdup_printf("%s %d", is_other ? "other" : "own",
                                             is_other ? other++ : own++);
    g_ptr_array_add(cs, control(label, is_other, left));
  }
  ad_results_tables_fill_controls(&t, cs, NULL);
  GtkTreeModel *m = GTK_TREE_MODEL(t.controls);
  int rows = gtk_tree_model_iter_n_children(m, NULL);
  AD_CHECK_MSG(rows == n_own, "%s, %d other: %d rows, want this arm's %d",
               left ? "left" : "right", n_other, rows, n_own);
  GtkTreeIter it;
  for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok; ok = gtk_tree_model_iter_next(m, &it)) {
    g_autofree char *name = NULL, *reach = NULL;
    gtk_tree_model_get(m, &it, 0, &name, 1, &reach, -1);
    AD_CHECK_MSG(g_str_has_prefix(name, "own"), "row %s (%s): the other hand's in the table",
                 name, reach);
  }
  AD_CHECK_MSG(t.demand_names->len == (guint)n_own, "%u charted, want %d", t.demand_names->len,
               n_own);
  const char *said = gtk_label_get_text(t.control_other);
  gboolean shown = gtk_widget_get_visible(GTK_WIDGET(t.control_other));
  if (n_other == 0) {
    AD_CHECK_MSG(!shown, "a line for no other-hand control: %s", said);
  } else {
    g_autofree char *count = g_strdup_printf("%d control", n_other);
    const char *hand = left ? "left hand" : "right hand";
    AD_CHECK_MSG(shown && g_str_has_prefix(said, count) && strstr(said, hand) &&
                     strstr(said, "not measured") && !strstr(said, "not reached"),
                 "%d for the %s: '%s' (%s)", n_other, hand, said, shown ? "shown" : "hidden");
  }
  g_ptr_array_unref(cs);
  ad_results_tables_free(&t);
  g_object_unref(w);
}

static void test_other_arm(void)
{
  static const int counts[] = {0, 1, 3};
  for (int left = 0; left < 2; left++)
    for (gsize k = 0; k < G_N_ELEMENTS(counts); k++)
      check_case(left, counts[k]);
}

int main(int argc, char **argv)
{
  if (!g_getenv("DISPLAY")) {
    printf("SKIP: no X display (run under xvfb-run)\n");
    return 77;
  }
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_other_arm);
  return ad_test_finish();
}
