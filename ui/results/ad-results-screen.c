/* ad-results-screen.c — the Results screen (see ad-results-screen.h):
 * loading a session, showing a trial or the comparison, the cursor.
 * ad-results-screen-build.c lays out the plot views and tables that
 * ad-results-data.c and ad-results-tables.c fill from the store; the
 * screen computes nothing itself.
 */
#include "config.h"

#include "ad-results-screen-private.h"

#include "ad-report-format.h"
#include "ad-report-norms.h"
#include "ad-report-sections.h"

#include <glib/gi18n.h>
#include <math.h>

static const AdArmPlotKind plot_kind[N_PLOTS] = {AD_ARM_PLOT_ANGLES, AD_ARM_PLOT_MOMENTS,
                                                 AD_ARM_PLOT_SPEED, AD_ARM_PLOT_WORKSPACE,
                                                 AD_ARM_PLOT_THORAX};

static void step_screen_iface_init(AdStepScreenInterface *iface);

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

/* The shown analysis's lab checks, as the report words them. */
static void show_lab_warnings(AdResultsScreen *self, const AdResultsTrial *t)
{
  /* The trial as the Trial menu names it. */
  g_autofree gchar *name = g_markup_escape_text(t->label, -1);
  g_autoptr(GPtrArray) w = ad_report_lab_warnings(t->rec, name);
  g_ptr_array_add(w, NULL);
  g_autofree gchar *text = g_strjoinv("\n", (gchar **)w->pdata);
  gtk_label_set_markup(self->lab_warning, text); /* name is escaped */
  gtk_widget_set_visible(GTK_WIDGET(self->lab_warning), w->len > 1);
}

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
    show_lab_warnings(self, t);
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

void ad_results_screen_on_trial_changed(GtkComboBox *combo, AdResultsScreen *self)
{
  const char *id = gtk_combo_box_get_active_id(combo);
  if (id && !self->filling)
    ad_results_screen_show_trial(self, g_ascii_strtoll(id, NULL, 10));
}

void ad_results_screen_on_compare_changed(GtkComboBox *combo, AdResultsScreen *self)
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
  gtk_widget_set_visible(GTK_WIDGET(self->static_warning), FALSE);
  gtk_widget_set_visible(GTK_WIDGET(self->lab_warning), FALSE);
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
    ad_results_screen_update_empty_text(self);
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
    /* the static trial the analysis used: the session's latest (ad-analyse-job.c) */
    const AdReportTrial *st =
        model && model->statics->len ? model->statics->pdata[model->statics->len - 1] : NULL;
    g_autofree gchar *name = st ? ad_report_trial_name(st) : NULL;
    g_autofree gchar *warning = st ? ad_report_static_warning(st, name) : NULL;
    gtk_label_set_markup(self->static_warning, warning ? warning : ""); /* name is escaped */
    gtk_widget_set_visible(GTK_WIDGET(self->static_warning), warning != NULL);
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
  ad_results_screen_update_empty_text(self);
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
    ad_results_screen_update_empty_text(self);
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

static void ad_results_screen_init(AdResultsScreen *self)
{
  self->cursor_t_s = NAN;
  ad_results_screen_build(self);
  g_signal_connect(self, "map", G_CALLBACK(on_map), NULL);
}

GtkWidget *ad_results_screen_new(void)
{
  return g_object_new(AD_TYPE_RESULTS_SCREEN, NULL);
}
