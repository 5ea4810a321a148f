/* ad-digitiser-screen.c — the Digitiser screen (see the header): the
 * type, the step-screen interface, moving to a frame or a marker. What the
 * model holds for the frame shown (overlays, marker list, timeline, review
 * line) is drawn by ad-digitiser-refresh.c. Its
 * widgets are built in ad-digitiser-layout.c, trials opened in
 * ad-digitiser-trial.c; clicks, keys, undo and tracking are in
 * ad-digitiser-actions.c. */
#include "config.h"

#include "ad-digitiser-private.h"

#include "ad-step-screen.h"

#include <glib/gi18n.h>
#include <math.h>


static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdDigitiserScreen, ad_digitiser_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

static guint frame_changed_signal;

AdMarkState ad_dig_mark_state(guint8 state)
{
  switch (state) {
  case AD_DIG_TRACKED:
    return AD_MARK_TRACKED;
  case AD_DIG_PREDICTED:
    return AD_MARK_PREDICTED;
  case AD_DIG_OCCLUDED:
    return AD_MARK_OCCLUDED;
  case AD_DIG_UNCERTAIN:
    return AD_MARK_UNCERTAIN;
  default:
    return AD_MARK_MANUAL;
  }
}

const char *ad_dig_state_text(guint8 state)
{
  switch (state) {
  case AD_DIG_MANUAL:
    return _("manual");
  case AD_DIG_TRACKED:
    return _("tracked");
  case AD_DIG_PREDICTED:
    return _("predicted");
  case AD_DIG_OCCLUDED:
    return _("occluded");
  case AD_DIG_UNCERTAIN:
    return _("to review");
  default:
    return _("not placed");
  }
}

void ad_dig_message(AdDigitiserScreen *self, GtkMessageType type, const char *text)
{
  self->click_refused = FALSE; /* whatever said it, the bar says something else now */
  if (!text) {
    gtk_widget_hide(GTK_WIDGET(self->info));
    return;
  }
  gtk_info_bar_set_message_type(self->info, type);
  gtk_label_set_text(self->info_label, text);
  gtk_widget_show(GTK_WIDGET(self->info));
}

void ad_dig_update_saved(AdDigitiserScreen *self)
{
  if (!self->model) {
    gtk_label_set_text(self->saved_label, "");
    return;
  }
  gsize n = ad_digitiser_model_n_stored(self->model);
  /* Translators: how many digitised points the store holds for the trial. */
  g_autofree char *t = g_strdup_printf(
      g_dngettext(GETTEXT_PACKAGE, "%zu point saved", "%zu points saved", n), (size_t)n);
  gtk_label_set_text(self->saved_label, t);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->saved_label),
                              _("Measured points of both cameras stored for this trial: "
                                "clicked, tracked, accepted or marked hidden. The positions "
                                "left for review are not counted."));
}

void ad_dig_show_frame(AdDigitiserScreen *self, int frame)
{
  if (!self->model)
    return;
  frame = CLAMP(frame, 0, self->n_frames - 1);
  gboolean changed = frame != self->frame;
  if (changed)
    self->direction = frame > self->frame ? 1 : -1;
  self->frame = frame;
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    if (ad_video_view_get_source(self->view[c]))
      ad_video_view_set_frame(self->view[c], (long)frame + self->sync_offset[c]);
  self->updating = TRUE;
  gtk_adjustment_set_value(self->frame_adj, frame);
  self->updating = FALSE;
  /* Translators: the frame shown, counted from 1, of the trial's frames. */
  g_autofree char *t = g_strdup_printf(_("Frame %d of %d"), frame + 1, self->n_frames);
  ad_dig_set_text(self->frame_label, t);
  ad_dig_refresh(self);
  if (changed) /* also when a trial opens (its frame was −1) */
    g_signal_emit(self, frame_changed_signal, 0, frame);
}

void ad_dig_set_marker(AdDigitiserScreen *self, int marker)
{
  if (!self->model || self->n_markers == 0)
    return;
  self->marker = ((marker % self->n_markers) + self->n_markers) % self->n_markers;
  ad_dig_refresh(self);
}

static void ad_digitiser_screen_init(AdDigitiserScreen *self)
{
  ad_dig_build(self);
}

static void ad_digitiser_screen_dispose(GObject *o)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(o);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  if (self->play_source) {
    g_source_remove(self->play_source);
    self->play_source = 0;
  }
  if (self->toplevel && self->key_handler)
    g_signal_handler_disconnect(self->toplevel, self->key_handler);
  self->key_handler = 0;
  self->toplevel = NULL;
  /* The children go with the parent's dispose: a second dispose must not
   * touch them. */
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    self->view[c] = NULL;
  self->marker_list = NULL;
  self->play = NULL;
  G_OBJECT_CLASS(ad_digitiser_screen_parent_class)->dispose(o);
}

static void ad_digitiser_screen_finalize(GObject *o)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(o);
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    g_array_unref(self->point_marker[c]);
  g_strfreev(self->labels);
  G_OBJECT_CLASS(ad_digitiser_screen_parent_class)->finalize(o);
}

/* The digitiser's keys reach it before the focused widget's: connected
 * to the window while the screen is in one. */
static void on_hierarchy(GtkWidget *w, GtkWidget *previous, gpointer data)
{
  (void)previous;
  (void)data;
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(w);
  GtkWidget *top = gtk_widget_get_toplevel(w);
  if (!gtk_widget_is_toplevel(top))
    top = NULL;
  if (top == self->toplevel)
    return;
  if (self->toplevel && self->key_handler)
    g_signal_handler_disconnect(self->toplevel, self->key_handler);
  self->key_handler = 0;
  self->toplevel = top;
  if (top)
    self->key_handler = g_signal_connect(top, "key-press-event", G_CALLBACK(ad_dig_on_key), self);
}

static void on_map(GtkWidget *w, gpointer data)
{
  (void)data;
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(w);
  if (self->db && !self->model && self->wanted_trial > 0) {
    GError *error = NULL;
    if (!ad_dig_open_trial(self, self->wanted_trial, &error)) {
      ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
      g_error_free(error);
    }
  }
}

static void ad_digitiser_screen_class_init(AdDigitiserScreenClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_digitiser_screen_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_digitiser_screen_finalize;
  /* The frame shown changed (int: the trial frame), or a trial opened. */
  frame_changed_signal =
      g_signal_new("frame-changed", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 1, G_TYPE_INT);
}

GtkWidget *ad_digitiser_screen_new(AdTrialKind kind)
{
  AdDigitiserScreen *self = g_object_new(AD_TYPE_DIGITISER_SCREEN, NULL);
  self->kind = kind;
  g_signal_connect(self, "hierarchy-changed", G_CALLBACK(on_hierarchy), NULL);
  g_signal_connect(self, "map", G_CALLBACK(on_map), NULL);
  return GTK_WIDGET(self);
}

GtkWidget *ad_digitiser_screen_new_static(void)
{
  return ad_digitiser_screen_new(AD_TRIAL_STATIC);
}

GtkWidget *ad_digitiser_screen_new_dynamic(void)
{
  return ad_digitiser_screen_new(AD_TRIAL_DYNAMIC);
}

/* ------------------------------------------------------------ step screen */

static gboolean screen_load(AdStepScreen *s, AdDb *db, gint64 session_id, GError **error)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(s);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  self->db = db;
  self->session_id = session_id;
  if (!ad_dig_fill_trials(self, error))
    return FALSE;
  if (gtk_widget_get_mapped(GTK_WIDGET(self)))
    on_map(GTK_WIDGET(self), NULL);
  return TRUE;
}

static void screen_unload(AdStepScreen *s)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(s);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  self->db = NULL;
  self->wanted_trial = 0;
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

gboolean ad_digitiser_screen_open_trial(AdDigitiserScreen *self, gint64 trial_id, GError **error)
{
  g_return_val_if_fail(AD_IS_DIGITISER_SCREEN(self) && self->db, FALSE);
  ad_dig_cancel_tracking(self, TRUE);
  return ad_dig_open_trial(self, trial_id, error);
}

void ad_digitiser_screen_set_frame(AdDigitiserScreen *self, int frame)
{
  ad_dig_show_frame(self, frame);
}

int ad_digitiser_screen_get_frame(AdDigitiserScreen *self)
{
  return self->model ? self->frame : -1;
}

gint64 ad_digitiser_screen_get_trial_id(AdDigitiserScreen *self)
{
  g_return_val_if_fail(AD_IS_DIGITISER_SCREEN(self), 0);
  return self->model ? self->trial_id : 0;
}

int ad_digitiser_screen_get_marker(AdDigitiserScreen *self)
{
  return self->marker;
}

void ad_digitiser_screen_add_to_header(AdDigitiserScreen *self, GtkWidget *widget)
{
  g_return_if_fail(AD_IS_DIGITISER_SCREEN(self) && GTK_IS_WIDGET(widget));
  gtk_box_pack_start(GTK_BOX(self->header), widget, FALSE, FALSE, 0);
  gtk_box_reorder_child(GTK_BOX(self->header), widget, 0);
  gtk_widget_set_margin_end(widget, 12);
  gtk_widget_show_all(widget);
}

GtkWidget *ad_digitiser_screen_get_view(AdDigitiserScreen *self, int camera)
{
  g_return_val_if_fail(camera >= 0 && camera < AD_DIG_N_CAMS, NULL);
  return GTK_WIDGET(self->view[camera]);
}
