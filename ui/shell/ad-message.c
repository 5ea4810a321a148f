/* ad-message.c — modal error messages and destructive confirmations. */
#include "config.h"

#include "ad-message.h"

#include <glib/gi18n.h>

GtkWidget *ad_show_error(GtkWindow *parent, const char *title, const GError *error)
{
  GtkWidget *dialog = gtk_message_dialog_new(parent, GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                             GTK_MESSAGE_ERROR, GTK_BUTTONS_CLOSE, "%s", title);
  gtk_window_set_title(GTK_WINDOW(dialog), title);
  if (error)
    gtk_message_dialog_format_secondary_text(GTK_MESSAGE_DIALOG(dialog), "%s", error->message);
  g_signal_connect(dialog, "response", G_CALLBACK(gtk_widget_destroy), NULL);
  gtk_widget_show(dialog);
  return dialog;
}

typedef struct {
  AdConfirmFunc callback;
  gpointer user_data;
} Confirm;

static void on_confirm_response(GtkDialog *dialog, int response, gpointer user_data)
{
  Confirm *c = user_data;
  gtk_widget_destroy(GTK_WIDGET(dialog));
  c->callback(response == GTK_RESPONSE_ACCEPT, c->user_data);
  g_free(c);
}

void ad_confirm_destructive(GtkWindow *parent, const char *question, const char *detail,
                            const char *action_label, AdConfirmFunc callback,
                            gpointer user_data)
{
  GtkWidget *dialog = gtk_message_dialog_new(parent, GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                             GTK_MESSAGE_WARNING, GTK_BUTTONS_NONE, "%s", question);
  gtk_window_set_title(GTK_WINDOW(dialog), question);
  if (detail && *detail)
    gtk_message_dialog_format_secondary_text(GTK_MESSAGE_DIALOG(dialog), "%s", detail);
  gtk_dialog_add_button(GTK_DIALOG(dialog), _("_Cancel"), GTK_RESPONSE_CANCEL);
  GtkWidget *button = gtk_dialog_add_button(GTK_DIALOG(dialog), action_label, GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(button), "destructive-action");
  gtk_dialog_set_default_response(GTK_DIALOG(dialog), GTK_RESPONSE_CANCEL);
  Confirm *c = g_new0(Confirm, 1);
  c->callback = callback;
  c->user_data = user_data;
  g_signal_connect(dialog, "response", G_CALLBACK(on_confirm_response), c);
  gtk_widget_show(dialog);
}
