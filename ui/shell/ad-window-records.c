/* ad-window-records.c — the main window's patient and session actions.
 *
 * win.new-patient, win.edit-patient, win.delete-patient, win.search,
 * win.new-session and win.edit-session: the form dialogs, what they save
 * in the window's AdDb, and the confirmation before a patient is deleted.
 * Part of AdWindow (ad-window.c holds the rest; ad-window-private.h the struct).
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-message.h"
#include "ad-patient-dialog.h"
#include "ad-session-dialog.h"
#include "ad-settings.h"

#include <glib/gi18n.h>

/* ---- patient actions ---------------------------------------------------- */

/* TRUE when the form dialog was accepted (Save); otherwise closes it. */
static gboolean dialog_accepted(GtkDialog *dialog, int response)
{
  if (response == GTK_RESPONSE_ACCEPT)
    return TRUE;
  gtk_widget_destroy(GTK_WIDGET(dialog));
  return FALSE;
}

static void on_patient_dialog_response(GtkDialog *dialog, int response, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(user_data);
  if (!dialog_accepted(dialog, response))
    return;
  AdPatientDialog *pd = AD_PATIENT_DIALOG(dialog);
  if (!ad_patient_dialog_is_valid(pd) || !self->db)
    return; /* Enter on an invalid form: the messages already say why */
  g_autoptr(AdPatient) p = ad_patient_dialog_get_patient(pd);
  g_autoptr(GError) error = NULL;
  gboolean is_new = p->id == 0;
  gboolean ok = is_new ? ad_patient_add(self->db, p, &error) > 0
                       : ad_patient_update(self->db, p, &error);
  if (!ok) {
    AdPatientField bad = AD_PATIENT_FIELD_NONE;
    if (g_error_matches(error, AD_DB_ERROR, AD_DB_ERROR_INVALID) &&
        !ad_patient_validate(p, &bad, NULL) && bad != AD_PATIENT_FIELD_NONE)
      ad_patient_dialog_set_field_error(pd, bad, error->message);
    else
      ad_show_error(GTK_WINDOW(dialog), _("Cannot Save the Patient"), error);
    return; /* the form stays open with what was typed */
  }
  gtk_widget_destroy(GTK_WIDGET(dialog));
  ad_patient_list_refresh(self->patient_list, NULL);
  /* Translators: in-app notification; %s is the patient's name. */
  g_autofree char *msg = g_strdup_printf(is_new ? _("Patient “%s” added") : _("Patient “%s” saved"),
                                         p->name);
  ad_window_notify(self, msg);
  ad_window_show_patient(self, p->id);
}

static void on_new_patient(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  AdPatientDialog *dialog = ad_patient_dialog_new(GTK_WINDOW(self), NULL);
  g_signal_connect(dialog, "response", G_CALLBACK(on_patient_dialog_response), self);
  gtk_window_present(GTK_WINDOW(dialog));
}

static void on_edit_patient(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
  if (!p)
    return;
  AdPatientDialog *dialog = ad_patient_dialog_new(GTK_WINDOW(self), p);
  g_signal_connect(dialog, "response", G_CALLBACK(on_patient_dialog_response), self);
  gtk_window_present(GTK_WINDOW(dialog));
}

typedef struct {
  AdWindow *window;
  gint64 id;
  char *name;
} DeleteRequest;

static void on_delete_confirmed(gboolean confirmed, gpointer user_data)
{
  DeleteRequest *r = user_data;
  if (confirmed && r->window->db) {
    g_autoptr(GError) error = NULL;
    if (ad_patient_delete(r->window->db, r->id, &error)) {
      gtk_stack_set_visible_child_name(r->window->stack, "patients");
      ad_patient_list_refresh(r->window->patient_list, NULL);
      ad_window_update_header(r->window);
      /* Translators: in-app notification; %s is the patient's name. */
      g_autofree char *msg = g_strdup_printf(_("Patient “%s” deleted"), r->name);
      ad_window_notify(r->window, msg);
    } else {
      ad_show_error(GTK_WINDOW(r->window), _("Cannot Delete the Patient"), error);
    }
  }
  g_object_unref(r->window);
  g_free(r->name);
  g_free(r);
}

static void on_delete_patient(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
  if (!p || !self->db)
    return;
  AdDbCounts counts = {0};
  g_autoptr(GError) error = NULL;
  if (!ad_patient_count_contents(self->db, p->id, &counts, &error)) {
    ad_show_error(GTK_WINDOW(self), _("Cannot Delete the Patient"), error);
    return;
  }
  g_autofree char *what = ad_db_counts_describe(&counts);
  /* Translators: %s is the patient's name. */
  g_autofree char *question = g_strdup_printf(_("Delete “%s”?"), p->name);
  /* Translators: %s lists what goes with the patient, e.g. "2 sessions, 7 trials". */
  g_autofree char *detail =
      what && *what ? g_strdup_printf(_("Deleted with the patient: %s. This cannot be undone."),
                                      what)
                    : g_strdup(_("The patient has no sessions. This cannot be undone."));
  DeleteRequest *r = g_new0(DeleteRequest, 1);
  r->window = g_object_ref(self);
  r->id = p->id;
  r->name = g_strdup(p->name);
  ad_confirm_destructive(GTK_WINDOW(self), question, detail, _("_Delete"), on_delete_confirmed, r);
}

static void on_search(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  if (!self->db)
    return;
  if (g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "patients") != 0) {
    gtk_stack_set_visible_child_name(self->stack, "patients");
    ad_window_update_header(self);
  }
  ad_patient_list_focus_search(self->patient_list);
}

/* ---- session actions ---------------------------------------------------- */

static void on_session_dialog_response(GtkDialog *dialog, int response, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(user_data);
  if (!dialog_accepted(dialog, response))
    return;
  AdSessionDialog *sd = AD_SESSION_DIALOG(dialog);
  if (!ad_session_dialog_is_valid(sd) || !self->db)
    return;
  g_autoptr(AdSession) s = ad_session_dialog_get_session(sd);
  g_autoptr(GError) error = NULL;
  if (ad_session_add(self->db, s, &error) <= 0) {
    ad_show_error(GTK_WINDOW(dialog), _("Cannot Create the Session"), error);
    return;
  }
  g_settings_set_string(self->settings, AD_SETTINGS_LAST_TECHNICIAN,
                        s->technician ? s->technician : "");
  gtk_widget_destroy(GTK_WIDGET(dialog));
  ad_window_show_session(self, s->id);
}

static void on_new_session(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
  if (!p)
    return;
  g_autofree char *workshop = g_settings_get_string(self->settings, AD_SETTINGS_WORKSHOP_NAME);
  g_autofree char *technician =
      g_settings_get_string(self->settings, AD_SETTINGS_LAST_TECHNICIAN);
  /* The patient's car and, without a workshop in the preferences, the
   * workshop: as in the latest session (they were typed again each time). */
  g_autoptr(GPtrArray) earlier = self->db ? ad_session_list(self->db, p->id, NULL) : NULL;
  const AdSession *latest = earlier && earlier->len > 0 ? earlier->pdata[0] : NULL;
  if ((!workshop || !*workshop) && latest && latest->workshop && *latest->workshop) {
    g_free(workshop);
    workshop = g_strdup(latest->workshop);
  }
  const char *vehicle = latest && latest->vehicle && *latest->vehicle ? latest->vehicle : NULL;
  AdSessionDialog *dialog = ad_session_dialog_new(GTK_WINDOW(self), p->id,
                                                  workshop && *workshop ? workshop : NULL,
                                                  technician && *technician ? technician : NULL,
                                                  vehicle);
  g_signal_connect(dialog, "response", G_CALLBACK(on_session_dialog_response), self);
  gtk_window_present(GTK_WINDOW(dialog));
}

static void on_edit_session_response(GtkDialog *dialog, int response, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(user_data);
  if (!dialog_accepted(dialog, response))
    return;
  AdSessionDialog *sd = AD_SESSION_DIALOG(dialog);
  if (!ad_session_dialog_is_valid(sd) || !self->db)
    return;
  g_autoptr(AdSession) form = ad_session_dialog_get_session(sd);
  g_autoptr(GError) error = NULL;
  /* Only the form's fields change: what another screen saved meanwhile
   * (the report's recommendations) is read again, not overwritten. */
  g_autoptr(AdSession) s = ad_session_get(self->db, form->id, &error);
  if (s) {
#define TAKE(field) g_free(s->field), s->field = g_steal_pointer(&form->field)
    TAKE(date);
    TAKE(goal);
    TAKE(vehicle);
    TAKE(technician);
    TAKE(workshop);
    TAKE(notes);
#undef TAKE
  }
  if (!s || !ad_session_update(self->db, s, &error)) {
    ad_show_error(GTK_WINDOW(dialog), _("Cannot Save the Session"), error);
    return;
  }
  gtk_widget_destroy(GTK_WIDGET(dialog));
  /* The titles, the steps and the screens show the session as saved. */
  AdSessionStep step = ad_session_page_get_current_step(self->session_page);
  if (ad_window_show_session(self, s->id))
    ad_session_page_show_step(self->session_page, step);
}

static void on_edit_session(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  const AdSession *s = ad_session_page_get_session(self->session_page);
  if (!s || g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "session") != 0)
    return;
  g_autoptr(GError) error = NULL;
  g_autoptr(AdSession) now = ad_session_get(self->db, s->id, &error);
  if (!now) {
    ad_show_error(GTK_WINDOW(self), _("Cannot Show the Session"), error);
    return;
  }
  AdSessionDialog *dialog = ad_session_dialog_new_edit(GTK_WINDOW(self), now);
  g_signal_connect(dialog, "response", G_CALLBACK(on_edit_session_response), self);
  gtk_window_present(GTK_WINDOW(dialog));
}

static const GActionEntry record_entries[] = {
    {.name = "new-patient", .activate = on_new_patient},
    {.name = "edit-patient", .activate = on_edit_patient},
    {.name = "delete-patient", .activate = on_delete_patient},
    {.name = "search", .activate = on_search},
    {.name = "new-session", .activate = on_new_session},
    {.name = "edit-session", .activate = on_edit_session},
};

void ad_window_add_record_actions(AdWindow *self)
{
  g_action_map_add_action_entries(G_ACTION_MAP(self), record_entries,
                                  G_N_ELEMENTS(record_entries), self);
}
