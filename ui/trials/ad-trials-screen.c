/* ad-trials-screen.c — the session's trials of one kind and their videos
 * (see the header). The SHA-256 checks run in a GTask when a session is
 * loaded; the rows (ad-trials-row.c) say what was found. */
#include "config.h"

#include "ad-trials-screen-private.h"

#include "ad-step-screen.h"
#include "ad-trial-dialog.h"
#include "ad-trial-import-dialog.h"
#include "ad-trial-videos.h"

#include <glib/gi18n.h>

static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdTrialsScreen, ad_trials_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

enum { SIG_DIGITISE_TRIAL, N_SIGNALS };
static guint signals[N_SIGNALS];

static void fill(AdTrialsScreen *self)
{
  GList *children = gtk_container_get_children(GTK_CONTAINER(self->list));
  for (GList *l = children; l; l = l->next)
    gtk_widget_destroy(l->data);
  g_list_free(children);
  guint ci = 0, problems = 0;
  for (guint i = 0; self->trials && i < self->trials->len; i++)
    gtk_container_add(GTK_CONTAINER(self->list), ad_trials_screen_row(self, self->trials->pdata[i], &ci));
  for (guint i = 0; self->checks && i < self->checks->len; i++) {
    AdVideoCheck c = g_array_index(self->checks, AdVideoCheck, i);
    problems += c == AD_VIDEO_MISSING || c == AD_VIDEO_CHANGED;
  }
  gtk_stack_set_visible_child_name(self->stack,
                                   self->trials && self->trials->len ? "list" : "empty");
  g_autofree char *s =
      !self->checks ? g_strdup(_("Checking the videos…"))
      : problems    ? g_strdup_printf(ngettext("%u video is missing or changed",
                                               "%u videos are missing or changed", problems),
                                      problems)
                    : g_strdup("");
  gtk_label_set_text(self->summary, s);
}

static void check_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  g_task_return_pointer(task, ad_trial_videos_check(data), (GDestroyNotify)g_array_unref);
}

static void on_checked(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialsScreen *self = AD_TRIALS_SCREEN(obj);
  g_clear_object(&self->checking);
  self->checks = g_task_propagate_pointer(G_TASK(res), NULL);
  fill(self);
}

static gboolean screen_load(AdStepScreen *screen, AdDb *db, gint64 session_id, GError **error)
{
  AdTrialsScreen *self = AD_TRIALS_SCREEN(screen);
  if (self->checking)
    g_cancellable_cancel(self->checking);
  g_clear_object(&self->checking);
  g_autoptr(GPtrArray) all = ad_trial_list(db, session_id, error);
  if (!all)
    return FALSE;
  self->db = db;
  self->session_id = session_id;
  g_clear_pointer(&self->trials, g_ptr_array_unref);
  g_clear_pointer(&self->checks, g_array_unref);
  self->trials = g_ptr_array_new_with_free_func((GDestroyNotify)ad_trial_free);
  for (guint i = 0; i < all->len; i++)
    if (((AdTrial *)all->pdata[i])->kind == self->kind)
      g_ptr_array_add(self->trials, ad_trial_get(db, ((AdTrial *)all->pdata[i])->id, NULL));
  for (guint i = self->trials->len; i-- > 0;)
    if (!self->trials->pdata[i])
      g_ptr_array_remove_index(self->trials, i);
  /* The checks read whole videos: a worker, with copies of the trials. */
  GPtrArray *copy = g_ptr_array_new_with_free_func((GDestroyNotify)ad_trial_free);
  for (guint i = 0; i < self->trials->len; i++)
    g_ptr_array_add(copy, ad_trial_get(db, ((AdTrial *)self->trials->pdata[i])->id, NULL));
  self->checking = g_cancellable_new();
  GTask *task = g_task_new(self, self->checking, on_checked, NULL);
  g_task_set_task_data(task, copy, (GDestroyNotify)g_ptr_array_unref);
  g_task_run_in_thread(task, check_thread);
  g_object_unref(task);
  fill(self);
  return TRUE;
}

static void screen_unload(AdStepScreen *screen)
{
  AdTrialsScreen *self = AD_TRIALS_SCREEN(screen);
  if (self->checking)
    g_cancellable_cancel(self->checking);
  g_clear_object(&self->checking);
  self->db = NULL;
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

gboolean ad_trials_screen_is_checking(AdTrialsScreen *self)
{
  return self->checking != NULL;
}

char *ad_trials_screen_get_problems(AdTrialsScreen *self)
{
  GString *s = g_string_new(NULL);
  guint ci = 0;
  for (guint i = 0; self->trials && i < self->trials->len; i++) {
    const AdTrial *t = self->trials->pdata[i];
    for (guint k = 0; t->videos && k < t->videos->len; k++, ci++) {
      AdVideoCheck c = self->checks && ci < self->checks->len
                           ? g_array_index(self->checks, AdVideoCheck, ci)
                           : AD_VIDEO_OK;
      if (c == AD_VIDEO_MISSING || c == AD_VIDEO_CHANGED)
        g_string_append_printf(s, "%s|camera %u|%s\n", t->label ? t->label : "", k + 1,
                               c == AD_VIDEO_MISSING ? "missing" : "changed");
    }
  }
  return g_string_free(s, FALSE);
}

static void on_added(AdTrialsScreen *self, gint64 id)
{
  ad_step_screen_store_changed(AD_STEP_SCREEN(self));
  if (self->db)
    ad_step_screen_load(AD_STEP_SCREEN(self), self->db, self->session_id, NULL);
}

GtkWidget *ad_trials_screen_add_trial(AdTrialsScreen *self)
{
  g_return_val_if_fail(AD_IS_TRIALS_SCREEN(self) && self->db, NULL);
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkWidget *dlg = ad_trial_dialog_new(GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL, self->db,
                                       self->session_id, self->kind);
  g_signal_connect_object(dlg, "trial-added", G_CALLBACK(on_added), self, G_CONNECT_SWAPPED);
  gtk_widget_show(dlg);
  return dlg;
}

GtkWidget *ad_trials_screen_import_markers(AdTrialsScreen *self)
{
  g_return_val_if_fail(AD_IS_TRIALS_SCREEN(self) && self->db, NULL);
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkWidget *dlg = ad_trial_import_dialog_new(GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
                                              self->db, self->session_id, self->kind);
  g_signal_connect_object(dlg, "trial-added", G_CALLBACK(on_added), self, G_CONNECT_SWAPPED);
  gtk_widget_show(dlg);
  return dlg;
}

static void on_import_clicked(AdTrialsScreen *self)
{
  if (self->db)
    ad_trials_screen_import_markers(self);
}

/* Two videos dropped on the screen open Add Trial with them (one goes to
 * camera 1). */
static void on_drag_data(GtkWidget *w, GdkDragContext *ctx, int x, int y, GtkSelectionData *data,
                         guint info, guint time, AdTrialsScreen *self)
{
  g_auto(GStrv) uris = gtk_selection_data_get_uris(data);
  int n = 0;
  if (uris && self->db) {
    GtkWidget *dlg = ad_trials_screen_add_trial(self);
    n = ad_trial_dialog_drop_uris(AD_TRIAL_DIALOG(dlg), 0, (const char *const *)uris);
  }
  gtk_drag_finish(ctx, n > 0, FALSE, time);
}

static void on_add_clicked(AdTrialsScreen *self)
{
  if (self->db)
    ad_trials_screen_add_trial(self);
}

static void ad_trials_screen_dispose(GObject *object)
{
  AdTrialsScreen *self = AD_TRIALS_SCREEN(object);
  if (self->checking)
    g_cancellable_cancel(self->checking);
  g_clear_object(&self->checking);
  g_clear_pointer(&self->trials, g_ptr_array_unref);
  g_clear_pointer(&self->checks, g_array_unref);
  G_OBJECT_CLASS(ad_trials_screen_parent_class)->dispose(object);
}

static void ad_trials_screen_class_init(AdTrialsScreenClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_trials_screen_dispose;
  /* Digitise… of a trial (gint64 trial id): the digitiser opens it. */
  signals[SIG_DIGITISE_TRIAL] =
      g_signal_new("digitise-trial", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
}

static void ad_trials_screen_init(AdTrialsScreen *self)
{
}

static void build(AdTrialsScreen *self)
{
  gboolean st = self->kind == AD_TRIAL_STATIC;
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  gtk_box_set_spacing(GTK_BOX(self), 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self)), "ad-screen");
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  GtkWidget *text = gtk_box_new(GTK_ORIENTATION_VERTICAL, 2);
  GtkWidget *title = gtk_label_new(st ? _("Static trial") : _("Dynamic trials"));
  gtk_style_context_add_class(gtk_widget_get_style_context(title), "ad-subtitle");
  GtkWidget *help = gtk_label_new(
      st ? _("The patient at rest with every marker on, filmed by both cameras.")
         : _("Each movement filmed by both cameras; the offset between the two videos is "
             "found from the sound, from one event marked in both, or typed."));
  gtk_label_set_line_wrap(GTK_LABEL(help), TRUE);
  gtk_label_set_xalign(GTK_LABEL(title), 0.0);
  gtk_label_set_xalign(GTK_LABEL(help), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(help), "dim-label");
  gtk_box_pack_start(GTK_BOX(text), title, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(text), help, FALSE, FALSE, 0);
  GtkWidget *add = gtk_button_new_with_mnemonic(_("_Add Trial…"));
  gtk_widget_set_valign(add, GTK_ALIGN_START);
  g_signal_connect_swapped(add, "clicked", G_CALLBACK(on_add_clicked), self);
  gtk_box_pack_start(GTK_BOX(head), text, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), add, FALSE, FALSE, 0);
  /* formats: a marker system's trial (C3D/TRC) instead of videos. */
  GtkWidget *imp = gtk_button_new_with_mnemonic(_("_Import Markers…"));
  gtk_widget_set_valign(imp, GTK_ALIGN_START);
  gtk_widget_set_tooltip_text(imp, _("A C3D or TRC file of a marker system: no videos, no "
                                     "digitising"));
  g_signal_connect_swapped(imp, "clicked", G_CALLBACK(on_import_clicked), self);
  gtk_box_pack_end(GTK_BOX(head), imp, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(self), head, FALSE, FALSE, 0);
  self->summary = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_xalign(self->summary, 0.0);
  gtk_box_pack_start(GTK_BOX(self), GTK_WIDGET(self->summary), FALSE, FALSE, 0);
  self->stack = GTK_STACK(gtk_stack_new());
  self->list = GTK_LIST_BOX(gtk_list_box_new());
  gtk_list_box_set_selection_mode(self->list, GTK_SELECTION_NONE);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->list)), _("Trials"));
  GtkWidget *frame = gtk_frame_new(NULL);
  gtk_widget_set_valign(frame, GTK_ALIGN_START);
  gtk_container_add(GTK_CONTAINER(frame), GTK_WIDGET(self->list));
  GtkWidget *sw = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(sw), GTK_POLICY_NEVER, GTK_POLICY_AUTOMATIC);
  gtk_container_add(GTK_CONTAINER(sw), frame);
  gtk_stack_add_named(self->stack, sw, "list");
  GtkWidget *empty = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  gtk_widget_set_valign(empty, GTK_ALIGN_CENTER);
  GtkWidget *icon = gtk_image_new_from_icon_name(st ? "find-location-symbolic"
                                                    : "camera-video-symbolic",
                                                 GTK_ICON_SIZE_DIALOG);
  gtk_image_set_pixel_size(GTK_IMAGE(icon), 96);
  gtk_style_context_add_class(gtk_widget_get_style_context(icon), "dim-label");
  GtkWidget *el = gtk_label_new(
      _("No trial yet — add one by choosing the video of each camera, or drop the two videos "
        "here."));
  gtk_style_context_add_class(gtk_widget_get_style_context(el), "dim-label");
  gtk_box_pack_start(GTK_BOX(empty), icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(empty), el, FALSE, FALSE, 0);
  gtk_stack_add_named(self->stack, empty, "empty");
  gtk_box_pack_start(GTK_BOX(self), GTK_WIDGET(self->stack), TRUE, TRUE, 0);
  static const GtkTargetEntry uri_target = {(char *)"text/uri-list", 0, 0};
  gtk_drag_dest_set(GTK_WIDGET(self), GTK_DEST_DEFAULT_ALL, &uri_target, 1, GDK_ACTION_COPY);
  g_signal_connect(self, "drag-data-received", G_CALLBACK(on_drag_data), self);
  gtk_widget_show_all(GTK_WIDGET(self));
  gtk_stack_set_visible_child_name(self->stack, "empty");
}

GtkWidget *ad_trials_screen_new(AdTrialKind kind)
{
  AdTrialsScreen *self = g_object_new(AD_TYPE_TRIALS_SCREEN, NULL);
  self->kind = kind;
  build(self);
  return GTK_WIDGET(self);
}

GtkWidget *ad_static_trials_screen_new(void)
{
  return ad_trials_screen_new(AD_TRIAL_STATIC);
}

GtkWidget *ad_dynamic_trials_screen_new(void)
{
  return ad_trials_screen_new(AD_TRIAL_DYNAMIC);
}
