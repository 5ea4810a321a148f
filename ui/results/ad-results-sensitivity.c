/* ad-results-sensitivity.c — the Results screen's sensitivity table (see
 * ad-results-sensitivity.h): one row per result, the shares in per cent
 * through one translatable format (Italian gets its decimal comma).
 */
#include "config.h"

#include "ad-results-sensitivity.h"

#include "ad-report-format.h"
#include "ad-report-sensitivity.h"

#include <glib/gi18n.h>
#include <math.h>

enum { SEN_RESULT, SEN_SOURCE0, SEN_DOMINANT = SEN_SOURCE0 + AD_SENSITIVITY_N_SOURCES, SEN_N };

void ad_results_sensitivity_init(AdResultsSensitivity *s)
{
  s->rows = gtk_list_store_new(SEN_N, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING,
                               G_TYPE_STRING, G_TYPE_STRING);
  GtkWidget *view = gtk_tree_view_new_with_model(GTK_TREE_MODEL(s->rows));
  g_object_unref(s->rows);
  for (int c = 0; c < SEN_N; c++) {
    GtkCellRenderer *r = gtk_cell_renderer_text_new();
    gboolean numeric = c >= SEN_SOURCE0 && c < SEN_DOMINANT;
    if (numeric)
      g_object_set(r, "xalign", 1.0, NULL);
    const char *title = c == SEN_RESULT     ? _("Result")
                        : c == SEN_DOMINANT ? _("Dominant input")
                                            : ad_sensitivity_source_label(c - SEN_SOURCE0);
    GtkTreeViewColumn *col = gtk_tree_view_column_new_with_attributes(title, r, "text", c, NULL);
    gtk_tree_view_column_set_expand(col, !numeric);
    gtk_tree_view_append_column(GTK_TREE_VIEW(view), col);
  }
  atk_object_set_name(gtk_widget_get_accessible(view), _("Sources of uncertainty"));
  GtkWidget *scroll = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(scroll), GTK_SHADOW_IN);
  /* As tall as its rows, as the peak table: the wheel scrolls the page
   * (in 200 px it scrolled by itself, 15 rows on the demo, half a row cut). */
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(scroll), GTK_POLICY_AUTOMATIC,
                                 GTK_POLICY_NEVER);
  gtk_scrolled_window_set_propagate_natural_height(GTK_SCROLLED_WINDOW(scroll), TRUE);
  gtk_container_add(GTK_CONTAINER(scroll), view);

  GtkWidget *none = gtk_label_new(
      _("This analysis has no uncertainty table: analyse the trial again to see which input "
        "(markers, calibration, static trial or anthropometry) dominates each result's "
        "uncertainty."));
  gtk_label_set_line_wrap(GTK_LABEL(none), TRUE);
  gtk_label_set_xalign(GTK_LABEL(none), 0);
  gtk_widget_set_valign(none, GTK_ALIGN_START);
  gtk_style_context_add_class(gtk_widget_get_style_context(none), "dim-label");
  s->stack = GTK_STACK(gtk_stack_new());
  /* The note alone takes its own height, not the table's. */
  gtk_stack_set_vhomogeneous(s->stack, FALSE);
  gtk_stack_add_named(s->stack, none, "none");
  gtk_stack_add_named(s->stack, scroll, "table");

  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  GtkWidget *l = gtk_label_new(NULL);
  g_autofree char *markup =
      g_markup_printf_escaped("<b>%s</b>", _("What the uncertainty comes from"));
  gtk_label_set_markup(GTK_LABEL(l), markup);
  gtk_label_set_xalign(GTK_LABEL(l), 0);
  gtk_container_add(GTK_CONTAINER(box), l);
  gtk_container_add(GTK_CONTAINER(box), GTK_WIDGET(s->stack));
  s->widget = box;
}

void ad_results_sensitivity_fill(AdResultsSensitivity *s, const AdAnalysisRecord *r)
{
  gtk_list_store_clear(s->rows);
  size_t n = 0;
  const char *const *names = ad_sensitivity_series(&n);
  int rows = 0;
  for (size_t k = 0; r && k < n; k++) {
    double sh[AD_SENSITIVITY_N_SOURCES];
    if (!ad_sensitivity_get(r, names[k], sh))
      continue;
    const char *label = ad_report_quantity_label(names[k]);
    GtkTreeIter it;
    gtk_list_store_append(s->rows, &it);
    gtk_list_store_set(s->rows, &it, SEN_RESULT, label ? label : names[k], SEN_DOMINANT,
                       ad_sensitivity_source_label(ad_sensitivity_dominant(sh)), -1);
    for (int c = 0; c < AD_SENSITIVITY_N_SOURCES; c++) {
      g_autofree gchar *num = ad_report_number(100.0 * sh[c], 0);
      /* Translators: a share of a result's variance, in per cent */
      g_autofree gchar *cell = isfinite(sh[c]) ? g_strdup_printf(_("%s %%"), num) : g_strdup("—");
      gtk_list_store_set(s->rows, &it, SEN_SOURCE0 + c, cell, -1);
    }
    rows++;
  }
  gtk_stack_set_visible_child_name(s->stack, rows ? "table" : "none");
}
