/* ad-results-compare.c — the Compare view of the Results screen (see
 * ad-results-compare.h): which trials, which quantity; the drawing is
 * ad-results-data.c's, the table ad-results-tables.c's.
 */
#include "config.h"

#include "ad-results-compare.h"

#include <glib/gi18n.h>
#include <stdio.h>

GtkWidget *ad_results_labelled(const char *label, GtkWidget *w)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  GtkWidget *l = gtk_label_new_with_mnemonic(label);
  gtk_label_set_mnemonic_widget(GTK_LABEL(l), w);
  gtk_container_add(GTK_CONTAINER(box), l);
  gtk_container_add(GTK_CONTAINER(box), w);
  atk_object_set_name(gtk_widget_get_accessible(w), gtk_label_get_text(GTK_LABEL(l)));
  return box;
}

GtkWidget *ad_results_compare_build(AdResultsCompare *c, AdPlotView *plot,
                                    AdResultsTables *tables)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  g_object_set(box, "margin", 12, NULL);
  GtkWidget *bar = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 18);
  c->quantity = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  AdArmPlotKind kinds[3] = {AD_ARM_PLOT_MOMENTS, AD_ARM_PLOT_ANGLES, AD_ARM_PLOT_SPEED};
  for (int j = 0; j < 3; j++) {
    gsize nq;
    const AdArmQuantity *q = ad_arm_plot_quantities(kinds[j], &nq);
    AdPlot p = ad_arm_plot_new(kinds[j]);
    for (gsize i = 0; i < nq; i++) {
      g_autofree char *id = g_strdup_printf("%d:%d", (int)kinds[j], (int)i);
      /* TRANSLATORS: a quantity to compare, e.g. "Elbow flexion — Net joint moments" */
      g_autofree char *text = nq > 1 ? g_strdup_printf(_("%s — %s"), ad_arm_label(&q[i]), p.title)
                                     : g_strdup(ad_arm_label(&q[i]));
      gtk_combo_box_text_append(c->quantity, id, text);
    }
  }
  gtk_combo_box_set_active(GTK_COMBO_BOX(c->quantity), 3); /* elbow flexion moment */
  c->scope = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  gtk_combo_box_text_append(c->scope, "session", _("Trials of this session"));
  gtk_combo_box_text_append(c->scope, "patient", _("This trial in every session"));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(c->scope), "session");
  gtk_container_add(GTK_CONTAINER(bar), ad_results_labelled(_("_Quantity"), GTK_WIDGET(c->quantity)));
  gtk_container_add(GTK_CONTAINER(bar), ad_results_labelled(_("_Trials"), GTK_WIDGET(c->scope)));
  c->plot = plot;
  gtk_widget_set_vexpand(GTK_WIDGET(plot), TRUE);
  gtk_container_add(GTK_CONTAINER(box), bar);
  gtk_container_add(GTK_CONTAINER(box), GTK_WIDGET(plot));
  gtk_container_add(GTK_CONTAINER(box), ad_results_tables_compare_widget(tables));
  return box;
}

gboolean ad_results_compare_wants_patient(const AdResultsCompare *c)
{
  return g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(c->scope)), "patient") == 0;
}

void ad_results_compare_refresh(AdResultsCompare *c, AdResultsTables *tables,
                                const AdResultsTrial *current, GPtrArray *session_trials,
                                GPtrArray *patient_trials)
{
  const char *qid = gtk_combo_box_get_active_id(GTK_COMBO_BOX(c->quantity));
  int k = 0, i = 0;
  if (!qid || !current || sscanf(qid, "%d:%d", &k, &i) != 2)
    return;
  gsize nq;
  const AdArmQuantity *q = ad_arm_plot_quantities((AdArmPlotKind)k, &nq);
  if (i < 0 || (gsize)i >= nq)
    return;
  gboolean same_kind = ad_results_compare_wants_patient(c);
  GPtrArray *source = same_kind ? patient_trials : session_trials;
  g_autoptr(GPtrArray) chosen = g_ptr_array_new();
  for (guint j = 0; source && j < source->len; j++) {
    AdResultsTrial *t = g_ptr_array_index(source, j);
    if (!same_kind || g_strcmp0(t->kind_key, current->kind_key) == 0)
      g_ptr_array_add(chosen, t);
  }
  ad_results_fill_compare(c->plot, (AdArmPlotKind)k, &q[i], chosen);
  ad_results_tables_fill_compare(tables, &q[i], chosen);
}
