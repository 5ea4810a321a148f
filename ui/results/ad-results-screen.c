/* ad-results-screen.c — the Results screen (see ad-results-screen.h).
 * Lays out the plot views and tables that ad-results-data.c and
 * ad-results-tables.c fill from the store; computes nothing itself.
 */
#include "config.h"

#include "ad-results-screen.h"

#include "ad-results-compare.h"
#include "ad-results-data.h"
#include "ad-results-sensitivity.h"
#include "ad-results-tables.h"

#include "ad-report-format.h"
#include "ad-report-norms.h"
#include "ad-session-state.h"

#include <glib/gi18n.h>
#include <math.h>

enum { PLOT_ANGLES, PLOT_MOMENTS, PLOT_SPEED, PLOT_WORKSPACE, PLOT_THORAX, N_PLOTS };
static const AdArmPlotKind plot_kind[N_PLOTS] = {AD_ARM_PLOT_ANGLES, AD_ARM_PLOT_MOMENTS,
                                                 AD_ARM_PLOT_SPEED, AD_ARM_PLOT_WORKSPACE,
                                                 AD_ARM_PLOT_THORAX};

struct _AdResultsScreen {
  GtkBox parent_instance;
  GtkStack *stack;          /* "empty" | "results" */
  GtkLabel *empty_text;     /* what to do next: digitise, or press Analyse */
  GtkStack *views;          /* "trial" | "compare" */
  GtkComboBoxText *trial_combo;
  AdPlotView *plot[N_PLOTS];
  AdResultsCompare compare;
  AdResultsTables tables;
  AdResultsSensitivity sensitivity;
  AdDb *db;                 /* transfer none, between load and unload */
  gint64 session_id;
  GPtrArray *trials;        /* of AdResultsTrial*: this session's */
  GPtrArray *patient_trials;/* of AdResultsTrial*: every session's, loaded on demand */
  GPtrArray *controls;      /* of AdReportControl*: the session's car controls, or NULL */
  gint64 trial_id;
  AdSex sex;                /* the patient's, for the norms */
  int age_years;            /* at the session, < 0 unknown */
  double cursor_t_s;
  gboolean filling;         /* the trial list is being refilled */
  char *signature;          /* ad_results_signature() at the last load */
};

static void step_screen_iface_init(AdStepScreenInterface *iface);
static void update_empty_text(AdResultsScreen *self);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdResultsScreen, ad_results_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

enum { PROP_0, PROP_CURSOR_TIME, PROP_TRIAL_ID, N_PROPS };
static GParamSpec *props[N_PROPS];

static const AdResultsTrial *find_trial(GPtrArray *a, gint64 id)
{
  for (guint i = 0; a && i < a->len; i++)
    if (((AdResultsTrial *)g_ptr_array_index(a, i))->trial_id == id)
      return g_ptr_array_index(a, i);
  return NULL;
}

/* ---- compare ---------------------------------------------------------- */

static void refresh_compare(AdResultsScreen *self)
{
  const AdResultsTrial *current = find_trial(self->trials, self->trial_id);
  if (!current)
    return;
  if (ad_results_compare_wants_patient(&self->compare) && !self->patient_trials && self->db) {
    g_autoptr(GError) error = NULL;
    self->patient_trials = ad_results_load(self->db, self->session_id, TRUE, &error);
    if (!self->patient_trials)
      g_warning("results: %s", error->message);
  }
  ad_results_compare_refresh(&self->compare, &self->tables, current, self->trials,
                             self->patient_trials);
}

/* ---- one trial -------------------------------------------------------- */

gboolean ad_results_screen_show_trial(AdResultsScreen *self, gint64 trial_id)
{
  g_return_val_if_fail(AD_IS_RESULTS_SCREEN(self), FALSE);
  const AdResultsTrial *t = find_trial(self->trials, trial_id);
  if (!t)
    return FALSE;
  if (self->trial_id != trial_id) {
    self->trial_id = trial_id;
    g_autofree char *id = g_strdup_printf("%" G_GINT64_FORMAT, trial_id);
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->trial_combo), id);
    for (int p = 0; p < N_PLOTS; p++)
      if (ad_results_fill_plot(self->plot[p], plot_kind[p], t->rec) == AD_ARM_PLOT_MOMENTS)
        ad_results_add_norm_bands(self->plot[p], t->rec, self->sex, self->age_years);
    ad_results_add_controls(self->plot[PLOT_WORKSPACE], t->rec, self->controls);
    /* the thorax plot only when the protocol had thorax markers (issue 10) */
    gboolean thorax = ad_results_series(t->rec, "shoulder_flexion_thorax") != NULL;
    gtk_widget_set_visible(GTK_WIDGET(self->plot[PLOT_THORAX]), thorax);
    gtk_container_child_set(GTK_CONTAINER(gtk_widget_get_parent(GTK_WIDGET(self->plot[PLOT_SPEED]))),
                            GTK_WIDGET(self->plot[PLOT_SPEED]), "width", thorax ? 1 : 2, NULL);
    ad_results_tables_fill(&self->tables, t->rec, self->sex, self->age_years);
    ad_results_sensitivity_fill(&self->sensitivity, t->rec);
    ad_results_tables_fill_exclusions(&self->tables, self->db, t->rec);
    refresh_compare(self);
    g_object_notify_by_pspec(G_OBJECT(self), props[PROP_TRIAL_ID]);
  }
  return TRUE;
}

gint64 ad_results_screen_get_trial_id(AdResultsScreen *self)
{
  g_return_val_if_fail(AD_IS_RESULTS_SCREEN(self), 0);
  return self->trial_id;
}

double ad_results_screen_get_frame_rate(AdResultsScreen *self)
{
  g_return_val_if_fail(AD_IS_RESULTS_SCREEN(self), 0);
  const AdResultsTrial *t = find_trial(self->trials, self->trial_id);
  const AdSeries *s = t ? ad_results_series(t->rec, "hand_speed") : NULL;
  if (!s && t && t->rec->series->len > 0)
    s = g_ptr_array_index(t->rec->series, 0);
  return s && s->rate_hz > 0 ? s->rate_hz : 0;
}

static void on_trial_changed(GtkComboBox *combo, AdResultsScreen *self)
{
  const char *id = gtk_combo_box_get_active_id(combo);
  if (id && !self->filling)
    ad_results_screen_show_trial(self, g_ascii_strtoll(id, NULL, 10));
}

static void on_compare_changed(GtkComboBox *combo, AdResultsScreen *self)
{
  refresh_compare(self);
}

/* ---- load / unload ---------------------------------------------------- */

static void clear(AdResultsScreen *self)
{
  g_clear_pointer(&self->trials, g_ptr_array_unref);
  g_clear_pointer(&self->patient_trials, g_ptr_array_unref);
  g_clear_pointer(&self->controls, g_ptr_array_unref);
  self->trial_id = 0;
  self->filling = TRUE;
  gtk_combo_box_text_remove_all(self->trial_combo);
  self->filling = FALSE;
  for (int p = 0; p < N_PLOTS; p++)
    ad_plot_view_clear(self->plot[p]);
  ad_plot_view_clear(self->compare.plot);
  ad_results_tables_clear(&self->tables);
}

static gboolean load(AdStepScreen *screen, AdDb *db, gint64 session_id, GError **error)
{
  AdResultsScreen *self = AD_RESULTS_SCREEN(screen);
  clear(self);
  self->db = db;
  self->session_id = session_id;
  self->trials = ad_results_load(db, session_id, FALSE, error);
  if (!self->trials)
    return FALSE;
  g_free(self->signature);
  self->signature = ad_results_signature(db, session_id);
  self->filling = TRUE;
  for (guint i = 0; i < self->trials->len; i++) {
    const AdResultsTrial *t = g_ptr_array_index(self->trials, i);
    g_autofree char *id = g_strdup_printf("%" G_GINT64_FORMAT, t->trial_id);
    gtk_combo_box_text_append(self->trial_combo, id, t->label);
  }
  self->filling = FALSE;
  gboolean any = self->trials->len > 0;
  gtk_stack_set_visible_child_name(self->stack, any ? "results" : "empty");
  if (!any)
    update_empty_text(self);
  /* The patient (norms by sex and age) and the session's car controls
   * (what the arm produced in every analysed trial against what each
   * control needs: ad-report-norms.c through core controls.h). */
  g_autoptr(AdSession) session = ad_session_get(db, session_id, NULL);
  g_autoptr(AdPatient) patient = session ? ad_patient_get(db, session->patient_id, NULL) : NULL;
  self->sex = patient ? patient->sex : AD_SEX_MALE;
  self->age_years = patient && session ? ad_report_age_years(patient->birth_date, session->date)
                                       : -1;
  if (any) {
    g_autoptr(GError) model_error = NULL;
    g_autoptr(AdReportModel) model = ad_report_model_load(db, session_id, NULL, 0, &model_error);
    const char *why = NULL;
    g_autofree gchar *library = NULL;
    self->controls = model ? ad_report_controls_evaluate(model, &library, &why) : NULL;
    ad_results_tables_fill_controls(&self->tables, self->controls,
                                    model ? why : model_error->message);
  }
  if (any)
    ad_results_screen_show_trial(
        self, ((AdResultsTrial *)g_ptr_array_index(self->trials, 0))->trial_id);
  return TRUE;
}

static void unload(AdStepScreen *screen)
{
  AdResultsScreen *self = AD_RESULTS_SCREEN(screen);
  clear(self);
  self->db = NULL;
  self->session_id = 0;
  g_clear_pointer(&self->signature, g_free);
  gtk_stack_set_visible_child_name(self->stack, "empty");
  update_empty_text(self);
}

/* After something was analysed (the window's Analyse, or the CLI on the
 * same store), when the store changed or the screen is shown again: the
 * screen reads the session again, on the trial it showed. */
void ad_results_screen_refresh(AdResultsScreen *self)
{
  g_return_if_fail(AD_IS_RESULTS_SCREEN(self));
  if (!self->db || !self->session_id)
    return;
  g_autofree char *sig = ad_results_signature(self->db, self->session_id);
  if (!sig || g_strcmp0(sig, self->signature) == 0)
    return;
  gint64 keep = self->trial_id;
  g_autoptr(GError) error = NULL;
  if (!load(AD_STEP_SCREEN(self), self->db, self->session_id, &error)) {
    g_warning("results: %s", error->message);
    return;
  }
  if (keep)
    ad_results_screen_show_trial(self, keep);
}

static void on_map(GtkWidget *w, gpointer data)
{
  AdResultsScreen *self = AD_RESULTS_SCREEN(w);
  ad_results_screen_refresh(self);
  /* Points digitised since: the empty state may now say "press Analyse". */
  if (self->db && !g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "empty"))
    update_empty_text(self);
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = load;
  iface->unload = unload;
}

/* ---- cursor ----------------------------------------------------------- */

double ad_results_screen_get_cursor_time(AdResultsScreen *self)
{
  g_return_val_if_fail(AD_IS_RESULTS_SCREEN(self), NAN);
  return self->cursor_t_s;
}

void ad_results_screen_set_cursor_time(AdResultsScreen *self, double t_s)
{
  g_return_if_fail(AD_IS_RESULTS_SCREEN(self));
  if (self->cursor_t_s == t_s || (isnan(self->cursor_t_s) && isnan(t_s)))
    return;
  self->cursor_t_s = t_s;
  g_object_notify_by_pspec(G_OBJECT(self), props[PROP_CURSOR_TIME]);
}

void ad_results_screen_show_view(AdResultsScreen *self, const char *view)
{
  g_return_if_fail(AD_IS_RESULTS_SCREEN(self));
  gtk_stack_set_visible_child_name(self->views, view);
}

static void get_property(GObject *o, guint id, GValue *v, GParamSpec *ps)
{
  AdResultsScreen *self = AD_RESULTS_SCREEN(o);
  switch (id) {
  case PROP_CURSOR_TIME:
    g_value_set_double(v, isnan(self->cursor_t_s) ? AD_NO_CURSOR : self->cursor_t_s);
    break;
  case PROP_TRIAL_ID:
    g_value_set_int64(v, self->trial_id);
    break;
  default:
    G_OBJECT_WARN_INVALID_PROPERTY_ID(o, id, ps);
  }
}

static void set_property(GObject *o, guint id, const GValue *v, GParamSpec *ps)
{
  if (id == PROP_CURSOR_TIME)
    ad_results_screen_set_cursor_time(AD_RESULTS_SCREEN(o), g_value_get_double(v) <= AD_NO_CURSOR ? (double)NAN : g_value_get_double(v));
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID(o, id, ps);
}

static void dispose(GObject *o)
{
  AdResultsScreen *self = AD_RESULTS_SCREEN(o);
  g_clear_pointer(&self->trials, g_ptr_array_unref);
  g_clear_pointer(&self->patient_trials, g_ptr_array_unref);
  g_clear_pointer(&self->controls, g_ptr_array_unref);
  G_OBJECT_CLASS(ad_results_screen_parent_class)->dispose(o);
}

static void finalize(GObject *o)
{
  g_free(AD_RESULTS_SCREEN(o)->signature);
  ad_results_tables_free(&AD_RESULTS_SCREEN(o)->tables);
  G_OBJECT_CLASS(ad_results_screen_parent_class)->finalize(o);
}

static void ad_results_screen_class_init(AdResultsScreenClass *klass)
{
  GObjectClass *oc = G_OBJECT_CLASS(klass);
  oc->dispose = dispose;
  oc->finalize = finalize;
  oc->get_property = get_property;
  oc->set_property = set_property;
  props[PROP_CURSOR_TIME] = g_param_spec_double(
      "cursor-time", "Cursor time", "Time cursor shared by the plots, s; -G_MAXDOUBLE for none",
      -G_MAXDOUBLE, G_MAXDOUBLE, AD_NO_CURSOR,
      G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  props[PROP_TRIAL_ID] = g_param_spec_int64("trial-id", "Trial id", "The trial shown, 0 for none",
                                            0, G_MAXINT64, 0,
                                            G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  g_object_class_install_properties(oc, N_PROPS, props);
  gtk_widget_class_set_css_name(GTK_WIDGET_CLASS(klass), "results");
}

/* ---- building --------------------------------------------------------- */

#define EMPTY_TODO                                                                        \
  N_("Digitise the static trial and at least one dynamic trial, then analyse them: the "  \
     "plots of joint angles, moments, hand speed and workspace, and the peak values, "   \
     "appear here.")
#define EMPTY_READY                                                                       \
  N_("Everything is calibrated and digitised: press Analyse. The plots of joint angles, " \
     "moments, hand speed and workspace, and the peak values, then appear here.")

/* The empty state says what is left: digitising, or only Analyse. */
static void update_empty_text(AdResultsScreen *self)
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
  /* issue 10: the frames left out and why, under the peaks they bear on */
  gtk_grid_attach(GTK_GRID(grid), ad_results_tables_exclusion_widget(&self->tables), 0, 3, 2, 1);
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
  g_signal_connect(self->compare.quantity, "changed", G_CALLBACK(on_compare_changed), self);
  g_signal_connect(self->compare.scope, "changed", G_CALLBACK(on_compare_changed), self);
  return view;
}

static void ad_results_screen_init(AdResultsScreen *self)
{
  self->cursor_t_s = NAN;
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
  g_signal_connect(self->trial_combo, "changed", G_CALLBACK(on_trial_changed), self);
  gtk_container_add(GTK_CONTAINER(bar),
                    ad_results_labelled(_("T_rial"), GTK_WIDGET(self->trial_combo)));
  gtk_box_pack_end(GTK_BOX(bar), switcher, FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(results), bar);
  gtk_widget_set_vexpand(GTK_WIDGET(self->views), TRUE);
  gtk_container_add(GTK_CONTAINER(results), GTK_WIDGET(self->views));
  gtk_stack_add_named(self->stack, results, "results");
  gtk_container_add(GTK_CONTAINER(self), GTK_WIDGET(self->stack));
  gtk_widget_show_all(GTK_WIDGET(self->stack));
  gtk_stack_set_visible_child_name(self->stack, "empty");
  /* Visible like a template's root: the session page's stack shows it. */
  gtk_widget_show(GTK_WIDGET(self));
  g_signal_connect(self, "map", G_CALLBACK(on_map), NULL);
}

GtkWidget *ad_results_screen_new(void)
{
  return g_object_new(AD_TYPE_RESULTS_SCREEN, NULL);
}
