/* ad-window-levels.c — the main window's levels and its header bar.
 *
 * Which level of UI.md the window shows (welcome, patients, a patient, a
 * session), moving between them, and what the header bar says and offers
 * on each: titles, the back button, the one primary (suggested) action
 * and which win.* actions are enabled.
 * Part of AdWindow (ad-window.c; ad-window-private.h).
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-format.h"
#include "ad-message.h"
#include "ad-report-screen.h"

#include <glib/gi18n.h>

void ad_window_enable(AdWindow *self, const char *name, gboolean on)
{
  GAction *a = g_action_map_lookup_action(G_ACTION_MAP(self), name);
  if (a)
    g_simple_action_set_enabled(G_SIMPLE_ACTION(a), on);
}

static void set_primary(AdWindow *self, const char *label, const char *action,
                        const char *tooltip)
{
  gtk_widget_set_visible(GTK_WIDGET(self->primary_button), label != NULL);
  if (!label)
    return;
  gtk_button_set_label(self->primary_button, label);
  gtk_actionable_set_action_name(GTK_ACTIONABLE(self->primary_button), action);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->primary_button), tooltip);
  /* suggested, but for Analyse once the session is analysed (ad_window_update_analyse) */
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->primary_button)),
                              "suggested-action");
}

static void set_titles(AdWindow *self, const char *title, const char *subtitle)
{
  /* The window manager's title too (xdotool finds windows by it). */
  gtk_window_set_title(GTK_WINDOW(self), title);
  gtk_header_bar_set_title(self->header_bar, title);
  gtk_header_bar_set_subtitle(self->header_bar, subtitle);
}

void ad_window_update_header(AdWindow *self)
{
  const char *level = gtk_stack_get_visible_child_name(self->stack);
  gboolean have_db = self->db != NULL;
  gboolean patients = g_strcmp0(level, "patients") == 0;
  gboolean patient = g_strcmp0(level, "patient") == 0;
  gboolean session = g_strcmp0(level, "session") == 0;

  gtk_widget_set_visible(self->back_button, patient || session);
  gtk_widget_set_visible(self->saved_label, session);
  ad_window_enable(self, "go-back", patient || session);
  ad_window_enable(self, "new-patient", have_db);
  ad_window_enable(self, "search", have_db);
  ad_window_enable(self, "check-database", have_db);
  ad_window_enable(self, "edit-patient", patient);
  ad_window_enable(self, "delete-patient", patient);
  ad_window_enable(self, "new-session", patient);
  ad_window_enable(self, "edit-session", session);

  if (patients) {
    g_autofree char *base = g_path_get_basename(ad_db_get_path(self->db));
    set_titles(self, _("Patients"), base);
    set_primary(self, _("_New Patient"), "win.new-patient", _("Add a patient (Ctrl+N)"));
  } else if (patient) {
    const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
    guint n = ad_patient_page_get_n_sessions(self->patient_page);
    g_autofree char *sub = g_strdup_printf(ngettext("%u session", "%u sessions", n), n);
    set_titles(self, p ? p->name : _("Patient"), sub);
    set_primary(self, _("New _Session"), "win.new-session",
                _("Start a session with this patient (Ctrl+Shift+N)"));
  } else if (session) {
    const AdSession *s = ad_session_page_get_session(self->session_page);
    const AdPatient *p = ad_session_page_get_patient(self->session_page);
    g_autofree char *date = s ? ad_format_date(s->date) : g_strdup("");
    /* Translators: header bar subtitle of a session; %s is its date. */
    g_autofree char *sub = g_strdup_printf(_("Session of %s"), date);
    set_titles(self, p ? p->name : _("Session"), sub);
    /* report: on the Report step the primary action is Export PDF…. */
    GtkWidget *report = ad_session_page_get_step_widget(self->session_page, AD_STEP_REPORT);
    if (ad_session_page_get_current_step(self->session_page) == AD_STEP_REPORT &&
        AD_IS_REPORT_SCREEN(report)) {
      set_primary(self, _("E_xport PDF…"), "win.export-report",
                  _("Write the report as a PDF file"));
      ad_window_enable(self, "export-report",
             ad_report_screen_get_n_pages(AD_REPORT_SCREEN(report)) > 0);
    } else {
      set_primary(self, _("_Analyse"), "win.analyse",
                  _("Calibrate the cameras and digitise a trial first"));
      ad_window_update_analyse(self);
    }
  } else {
    set_titles(self, "ArmDyn", NULL);
    set_primary(self, NULL, NULL, NULL);
  }
}

const char *ad_window_get_level(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return gtk_stack_get_visible_child_name(self->stack);
}

/* After a page's load: shows `level`, or (when `error` is set) the error
 * titled `title`, staying where the window is. */
static gboolean show_loaded(AdWindow *self, gboolean loaded, const GError *error,
                            const char *title, const char *level)
{
  if (!loaded) {
    if (error)
      ad_show_error(GTK_WINDOW(self), title, error);
    return FALSE;
  }
  gtk_stack_set_visible_child_name(self->stack, level);
  ad_window_update_header(self);
  return TRUE;
}

gboolean ad_window_show_patient(AdWindow *self, gint64 patient_id)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), FALSE);
  g_autoptr(GError) error = NULL;
  gboolean loaded =
      self->db && ad_patient_page_load(self->patient_page, self->db, patient_id, &error);
  return show_loaded(self, loaded, error, _("Cannot Show the Patient"), "patient");
}

gboolean ad_window_show_session(AdWindow *self, gint64 session_id)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), FALSE);
  g_autoptr(GError) error = NULL;
  gboolean loaded =
      self->db && ad_session_page_load(self->session_page, self->db, session_id, &error);
  return show_loaded(self, loaded, error, _("Cannot Show the Session"), "session");
}

void ad_window_go_back(AdWindow *self)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  const char *level = gtk_stack_get_visible_child_name(self->stack);
  if (g_strcmp0(level, "session") == 0) {
    const AdSession *s = ad_session_page_get_session(self->session_page);
    if (s)
      ad_window_show_patient(self, s->patient_id);
    else
      gtk_stack_set_visible_child_name(self->stack, "patients");
  } else if (g_strcmp0(level, "patient") == 0) {
    /* The patient may have changed: the list shows it as it is now, with
     * the keyboard on the patient just left. */
    const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
    gint64 id = p ? p->id : 0;
    ad_patient_list_refresh(self->patient_list, NULL);
    gtk_stack_set_visible_child_name(self->stack, "patients");
    if (id > 0)
      ad_patient_list_focus_patient(self->patient_list, id);
  }
  ad_window_update_header(self);
}
