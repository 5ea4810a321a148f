/* ad-results-screen-build.c — the Results screen's widgets: the empty
 * state (what is left to do), the trial view (plots, peaks, frames left
 * out, workspace, car controls, sensitivity) and the comparison view,
 * under the trial list and the Trial | Compare switcher.
 * Part of AdResultsScreen (ad-results-screen.c; ad-results-screen-private.h).
 */
#include "config.h"

#include "ad-results-screen-private.h"

#include "ad-session-state.h"

#include <glib/gi18n.h>

#define EMPTY_TODO                                                                        \
  N_("Digitise the static trial and at least one dynamic trial, then analyse them: the "  \
     "plots of joint angles, moments, hand speed and workspace, and the peak values, "   \
     "appear here.")
#define EMPTY_READY                                                                       \
  N_("Everything is calibrated and digitised: press Analyse. The plots of joint angles, " \
     "moments, hand speed and workspace, and the peak values, then appear here.")

/* The empty state says what is left: digitising, or only Analyse. */
void ad_results_screen_update_empty_text(AdResultsScreen *self)
{
  gboolean ready = self->db && self->session_id &&
                   ad_session_state_ready_to_analyse(self->db, self->session_id);
  gtk_label_set_text(self->empty_text, _(ready ? EMPTY_READY : EMPTY_TODO));
}

static GtkWidget *empty_state(AdResultsScreen *self)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  gtk_widget_set_valign(box, GTK_ALIGN_CENTER);
  gtk_widget_set_halign(box, GTK_ALIGN_CENTER);
  GtkWidget *icon = gtk_image_new_from_icon_name("applications-science-symbolic",
                                                 GTK_ICON_SIZE_DIALOG);
  gtk_image_set_pixel_size(GTK_IMAGE(icon), 96);
  gtk_style_context_add_class(gtk_widget_get_style_context(icon), "dim-label");
  GtkWidget *title = gtk_label_new(NULL);
  g_autofree char *markup =
      g_markup_printf_escaped("<span size='x-large' weight='bold'>%s</span>",
                              _("No analysis yet"));
  gtk_label_set_markup(GTK_LABEL(title), markup);
  GtkWidget *text = gtk_label_new(_(EMPTY_TODO));
  self->empty_text = GTK_LABEL(text);
  gtk_label_set_line_wrap(GTK_LABEL(text), TRUE);
  gtk_label_set_max_width_chars(GTK_LABEL(text), 60);
  gtk_label_set_justify(GTK_LABEL(text), GTK_JUSTIFY_CENTER);
  gtk_style_context_add_class(gtk_widget_get_style_context(text), "dim-label");
  gtk_container_add(GTK_CONTAINER(box), icon);
  gtk_container_add(GTK_CONTAINER(box), title);
  gtk_container_add(GTK_CONTAINER(box), text);
  atk_object_set_name(gtk_widget_get_accessible(box), _("No analysis yet"));
  return box;
}

static AdPlotView *new_plot(AdResultsScreen *self, const char *name, int height)
{
  AdPlotView *v = AD_PLOT_VIEW(ad_plot_view_new());
  gtk_widget_set_size_request(GTK_WIDGET(v), 380, height);
  gtk_widget_set_hexpand(GTK_WIDGET(v), TRUE);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(v)), name);
  g_object_bind_property(self, "cursor-time", v, "cursor-time",
                         G_BINDING_BIDIRECTIONAL | G_BINDING_SYNC_CREATE);
  return v;
}

static GtkWidget *trial_view(AdResultsScreen *self)
{
  GtkWidget *grid = gtk_grid_new();
  gtk_grid_set_row_spacing(GTK_GRID(grid), 12);
  gtk_grid_set_column_spacing(GTK_GRID(grid), 12);
  g_object_set(grid, "margin", 12, NULL);
  self->plot[PLOT_ANGLES] = new_plot(self, _("Joint angles plot"), 300);
  self->plot[PLOT_MOMENTS] = new_plot(self, _("Net joint moments plot"), 300);
  self->plot[PLOT_SPEED] = new_plot(self, _("Hand speed plot"), 300);
  self->plot[PLOT_WORKSPACE] = new_plot(self, _("Workspace plot"), 360);
  self->plot[PLOT_THORAX] = new_plot(self, _("Shoulder angles relative to the thorax plot"), 300);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->plot[PLOT_ANGLES]), 0, 0, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->plot[PLOT_MOMENTS]), 1, 0, 1, 1);
  /* The peak table on its own row, the whole width: beside the speed plot
   * its last columns (norm, source) were cut off at 1580 px (acceptance L5). */
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->plot[PLOT_SPEED]), 0, 1, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->plot[PLOT_THORAX]), 1, 1, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), ad_results_tables_peak_widget(&self->tables), 0, 2, 2, 1);
  /* issue 10: the frames left out and why, under the peaks they bear on; issue 9: above
   * them the warning on a short static trial (the report's measurement quality says it too) */
  GtkWidget *quality = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  self->static_warning = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_xalign(self->static_warning, 0);
  gtk_label_set_line_wrap(self->static_warning, TRUE);
  gtk_widget_set_no_show_all(GTK_WIDGET(self->static_warning), TRUE);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->static_warning)),
                              "warning");
  gtk_container_add(GTK_CONTAINER(quality), GTK_WIDGET(self->static_warning));
  self->lab_warning = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_xalign(self->lab_warning, 0);
  gtk_label_set_line_wrap(self->lab_warning, TRUE);
  gtk_widget_set_no_show_all(GTK_WIDGET(self->lab_warning), TRUE);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->lab_warning)),
                              "warning");
  gtk_container_add(GTK_CONTAINER(quality), GTK_WIDGET(self->lab_warning));
  gtk_container_add(GTK_CONTAINER(quality), ad_results_tables_exclusion_widget(&self->tables));
  gtk_grid_attach(GTK_GRID(grid), quality, 0, 3, 2, 1);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->plot[PLOT_WORKSPACE]), 0, 4, 2, 1);
  gtk_grid_attach(GTK_GRID(grid), ad_results_tables_control_widget(&self->tables), 0, 5, 2, 1);
  gtk_grid_attach(GTK_GRID(grid), self->sensitivity.widget, 0, 6, 2, 1);
  GtkWidget *scroll = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(scroll), GTK_POLICY_NEVER,
                                 GTK_POLICY_AUTOMATIC);
  gtk_container_add(GTK_CONTAINER(scroll), grid);
  return scroll;
}

static GtkWidget *compare_view(AdResultsScreen *self)
{
  AdPlotView *plot = new_plot(self, _("Comparison plot"), 340);
  GtkWidget *view = ad_results_compare_build(&self->compare, plot, &self->tables);
  g_signal_connect(self->compare.quantity, "changed", G_CALLBACK(ad_results_screen_on_compare_changed), self);
  g_signal_connect(self->compare.scope, "changed", G_CALLBACK(ad_results_screen_on_compare_changed), self);
  return view;
}

/* Makes the screen's widgets (called once, from the instance init). */
void ad_results_screen_build(AdResultsScreen *self)
{
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  ad_results_tables_init(&self->tables);
  ad_results_sensitivity_init(&self->sensitivity);
  self->stack = GTK_STACK(gtk_stack_new());
  gtk_widget_set_vexpand(GTK_WIDGET(self->stack), TRUE);
  gtk_stack_add_named(self->stack, empty_state(self), "empty");

  GtkWidget *results = gtk_box_new(GTK_ORIENTATION_VERTICAL, 0);
  GtkWidget *bar = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 18);
  g_object_set(bar, "margin-start", 12, "margin-end", 12, "margin-top", 12, NULL);
  self->views = GTK_STACK(gtk_stack_new());
  gtk_stack_set_transition_type(self->views, GTK_STACK_TRANSITION_TYPE_CROSSFADE);
  gtk_stack_add_titled(self->views, trial_view(self), "trial", _("Trial"));
  gtk_stack_add_titled(self->views, compare_view(self), "compare", _("Compare"));
  GtkWidget *switcher = gtk_stack_switcher_new();
  gtk_stack_switcher_set_stack(GTK_STACK_SWITCHER(switcher), self->views);
  self->trial_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  g_signal_connect(self->trial_combo, "changed", G_CALLBACK(ad_results_screen_on_trial_changed), self);
  gtk_container_add(GTK_CONTAINER(bar),
                    ad_results_labelled(_("T_rial"), GTK_WIDGET(self->trial_combo)));
  gtk_box_pack_end(GTK_BOX(bar), switcher, FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(results), bar);
  /* A line under the pinned bar: the page scrolls under it. Without one
   * the bar seemed to cover a heading the scroll had half passed ("Car
   * controls" cut in half right under the Trial menu, look6's tour). */
  GtkWidget *line = gtk_separator_new(GTK_ORIENTATION_HORIZONTAL);
  gtk_widget_set_margin_top(line, 8);
  gtk_widget_set_name(line, "results-bar-line");
  gtk_container_add(GTK_CONTAINER(results), line);
  gtk_widget_set_vexpand(GTK_WIDGET(self->views), TRUE);
  gtk_container_add(GTK_CONTAINER(results), GTK_WIDGET(self->views));
  gtk_stack_add_named(self->stack, results, "results");
  gtk_container_add(GTK_CONTAINER(self), GTK_WIDGET(self->stack));
  gtk_widget_show_all(GTK_WIDGET(self->stack));
  gtk_stack_set_visible_child_name(self->stack, "empty");
  /* Visible like a template's root: the session page's stack shows it. */
  gtk_widget_show(GTK_WIDGET(self));
}
