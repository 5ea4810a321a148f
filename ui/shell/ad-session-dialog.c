/* ad-session-dialog.c — a visit of the patient, new or edited, validated
 * inline. */
#include "config.h"

#include "ad-session-dialog.h"

#include "ad-date-field.h"
#include "ad-format.h"

#include <glib/gi18n.h>

struct _AdSessionDialog {
  GtkDialog parent_instance;
  GtkEntry *date_entry, *goal_entry, *vehicle_entry, *technician_entry, *workshop_entry;
  GtkLabel *date_error, *goal_error, *vehicle_error, *technician_error, *workshop_error;
  GtkTextView *notes_view;
  GtkWidget *save_button;
  gint64 patient_id;
  gboolean technician_prefilled; /* the field still holds the proposed name */
  guint select_idle;
  AdSession *original; /* the session edited (owned), NULL for a new one */
  gboolean valid;
};

G_DEFINE_FINAL_TYPE(AdSessionDialog, ad_session_dialog, GTK_TYPE_DIALOG)

static char *text_or_null(GtkEntry *e)
{
  const char *t = gtk_entry_get_text(e);
  return t && *t ? g_strdup(t) : NULL;
}

AdSession *ad_session_dialog_get_session(AdSessionDialog *self)
{
  g_return_val_if_fail(AD_IS_SESSION_DIALOG(self), NULL);
  /* An edit keeps what the form does not show (id, recommendations…). */
  AdSession *s = self->original ? ad_session_copy(self->original) : ad_session_new();
  s->patient_id = self->patient_id;
  g_free(s->date);
  g_free(s->goal);
  g_free(s->vehicle);
  g_free(s->technician);
  g_free(s->workshop);
  g_free(s->notes);
  s->date = ad_date_field_value(self->date_entry);
  s->goal = text_or_null(self->goal_entry);
  s->vehicle = text_or_null(self->vehicle_entry);
  s->technician = text_or_null(self->technician_entry);
  s->workshop = text_or_null(self->workshop_entry);
  GtkTextBuffer *buf = gtk_text_view_get_buffer(self->notes_view);
  GtkTextIter a, b;
  gtk_text_buffer_get_bounds(buf, &a, &b);
  s->notes = gtk_text_buffer_get_text(buf, &a, &b, FALSE);
  if (!*s->notes)
    g_clear_pointer(&s->notes, g_free);
  return s;
}

static void validate(AdSessionDialog *self)
{
  g_autoptr(AdSession) s = ad_session_dialog_get_session(self);
  const struct {
    AdSessionField field;
    GtkEntry *entry;
    GtkLabel *error;
  } fields[] = {
      {AD_SESSION_FIELD_DATE, self->date_entry, self->date_error},
      {AD_SESSION_FIELD_GOAL, self->goal_entry, self->goal_error},
      {AD_SESSION_FIELD_VEHICLE, self->vehicle_entry, self->vehicle_error},
      {AD_SESSION_FIELD_TECHNICIAN, self->technician_entry, self->technician_error},
      {AD_SESSION_FIELD_WORKSHOP, self->workshop_entry, self->workshop_error},
  };
  gboolean ok = TRUE;
  for (size_t i = 0; i < G_N_ELEMENTS(fields); i++) {
    g_autoptr(GError) error = NULL;
    GtkStyleContext *ctx = gtk_widget_get_style_context(GTK_WIDGET(fields[i].entry));
    /* The store's messages would write YYYY-MM-DD, in every language. */
    g_autofree char *msg = fields[i].field == AD_SESSION_FIELD_DATE
                               ? ad_date_field_problem(fields[i].entry, _("Session date"))
                               : NULL;
    if (msg) {
      ok = FALSE;
      gtk_label_set_text(fields[i].error, msg);
      gtk_widget_show(GTK_WIDGET(fields[i].error));
      gtk_style_context_add_class(ctx, "error");
    } else if (!ad_session_validate_field(s, fields[i].field, &error)) {
      ok = FALSE;
      gtk_label_set_text(fields[i].error, error ? error->message : _("This value is not valid."));
      gtk_widget_show(GTK_WIDGET(fields[i].error));
      gtk_style_context_add_class(ctx, "error");
    } else {
      gtk_widget_hide(GTK_WIDGET(fields[i].error));
      gtk_style_context_remove_class(ctx, "error");
    }
  }
  self->valid = ok;
  gtk_widget_set_sensitive(self->save_button, ok);
}

static void on_field_changed(AdSessionDialog *self, GtkEntry *entry)
{
  validate(self);
}

/* A click that gives the focus places the cursor after focus-in: the
 * selection is made once the click is handled, and only while the field
 * still holds the proposed name. */
static gboolean select_technician(gpointer user_data)
{
  AdSessionDialog *self = user_data;
  self->select_idle = 0;
  if (self->technician_prefilled && gtk_widget_has_focus(GTK_WIDGET(self->technician_entry)))
    gtk_editable_select_region(GTK_EDITABLE(self->technician_entry), 0, -1);
  return G_SOURCE_REMOVE;
}

static gboolean on_technician_focus_in(GtkWidget *entry, GdkEvent *event, gpointer user_data)
{
  AdSessionDialog *self = user_data;
  if (self->technician_prefilled && !self->select_idle)
    self->select_idle = g_idle_add(select_technician, self);
  return GDK_EVENT_PROPAGATE;
}

static void on_technician_changed(GtkEditable *entry, gpointer user_data)
{
  AD_SESSION_DIALOG(user_data)->technician_prefilled = FALSE;
}

static void ad_session_dialog_dispose(GObject *object)
{
  AdSessionDialog *self = AD_SESSION_DIALOG(object);
  if (self->select_idle)
    g_source_remove(self->select_idle);
  self->select_idle = 0;
  G_OBJECT_CLASS(ad_session_dialog_parent_class)->dispose(object);
}

static void ad_session_dialog_finalize(GObject *object)
{
  ad_session_free(AD_SESSION_DIALOG(object)->original);
  G_OBJECT_CLASS(ad_session_dialog_parent_class)->finalize(object);
}

static void ad_session_dialog_class_init(AdSessionDialogClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-session-dialog.ui");
#define BIND(name) gtk_widget_class_bind_template_child(wc, AdSessionDialog, name)
  BIND(date_entry);
  BIND(goal_entry);
  BIND(vehicle_entry);
  BIND(technician_entry);
  BIND(workshop_entry);
  BIND(date_error);
  BIND(goal_error);
  BIND(vehicle_error);
  BIND(technician_error);
  BIND(workshop_error);
  BIND(notes_view);
  BIND(save_button);
#undef BIND
  G_OBJECT_CLASS(klass)->dispose = ad_session_dialog_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_session_dialog_finalize;
  gtk_widget_class_bind_template_callback(wc, on_field_changed);
}

static void ad_session_dialog_init(AdSessionDialog *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
  g_autofree char *form = ad_date_placeholder();
  gtk_entry_set_placeholder_text(self->date_entry, form);
  gtk_dialog_set_default_response(GTK_DIALOG(self), GTK_RESPONSE_ACCEPT);
  g_signal_connect(self->technician_entry, "focus-in-event",
                   G_CALLBACK(on_technician_focus_in), self);
  g_signal_connect(self->technician_entry, "changed", G_CALLBACK(on_technician_changed), self);
}

AdSessionDialog *ad_session_dialog_new(GtkWindow *parent, gint64 patient_id,
                                       const char *workshop, const char *technician,
                                       const char *vehicle)
{
  AdSessionDialog *self = g_object_new(AD_TYPE_SESSION_DIALOG, "use-header-bar", TRUE,
                                       "transient-for", parent, "title", _("New Session"), NULL);
  self->patient_id = patient_id;
  ad_date_field_propose_today(self->date_entry);
  if (technician && *technician) {
    gtk_entry_set_text(self->technician_entry, technician);
    self->technician_prefilled = TRUE;
  }
  if (workshop)
    gtk_entry_set_text(self->workshop_entry, workshop);
  if (vehicle)
    gtk_entry_set_text(self->vehicle_entry, vehicle);
  validate(self);
  gtk_widget_grab_focus(GTK_WIDGET(self->goal_entry));
  return self;
}

static void set_text(GtkEntry *e, const char *text)
{
  gtk_entry_set_text(e, text ? text : "");
}

AdSessionDialog *ad_session_dialog_new_edit(GtkWindow *parent, const AdSession *session)
{
  g_return_val_if_fail(session != NULL && session->id > 0, NULL);
  AdSessionDialog *self = g_object_new(AD_TYPE_SESSION_DIALOG, "use-header-bar", TRUE,
                                       "transient-for", parent, "title", _("Edit Session"), NULL);
  self->original = ad_session_copy(session);
  self->patient_id = session->patient_id;
  g_autofree char *date = session->date && *session->date ? ad_format_date(session->date) : NULL;
  set_text(self->date_entry, date);
  set_text(self->goal_entry, session->goal);
  set_text(self->vehicle_entry, session->vehicle);
  set_text(self->technician_entry, session->technician);
  set_text(self->workshop_entry, session->workshop);
  gtk_text_buffer_set_text(gtk_text_view_get_buffer(self->notes_view),
                           session->notes ? session->notes : "", -1);
  gtk_button_set_label(GTK_BUTTON(self->save_button), _("_Save"));
  validate(self);
  gtk_widget_grab_focus(GTK_WIDGET(self->goal_entry));
  return self;
}

gboolean ad_session_dialog_is_valid(AdSessionDialog *self)
{
  g_return_val_if_fail(AD_IS_SESSION_DIALOG(self), FALSE);
  return self->valid;
}
