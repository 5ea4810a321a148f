/* ad-trial-import-dialog.c — the Import Markers dialog (see the header).
 * The file is read by core (ad_markers_read) in a GTask; the mapping rows
 * are the protocol's markers (all of them for a static trial, the dynamic
 * ones for a dynamic trial), each a combo of the file's labels. */
#include "config.h"

#include "ad-trial-import-dialog.h"

#include "armdyn/markers.h"

#include "ad-format.h"

#include <glib/gi18n.h>

struct _AdTrialImportDialog {
  GtkDialog parent_instance;
  AdDb *db;
  gint64 session_id;
  AdTrialKind kind;
  char *path;
  AdTrc *trc;               /* the file's markers, NULL until read */
  AdMarkersFormat format;
  GPtrArray *protocol;      /* gchar* protocol labels, in order */
  GPtrArray *combos;        /* GtkComboBoxText*, one per protocol label */
  GtkFileChooserButton *chooser;
  GtkEntry *label_entry;
  GtkGrid *grid;
  GtkLabel *status;
  GtkWidget *import_button;
  GCancellable *cancel;
  gint64 added;
};

G_DEFINE_FINAL_TYPE(AdTrialImportDialog, ad_trial_import_dialog, GTK_TYPE_DIALOG)

enum { SIG_ADDED, N_SIGNALS };
static guint signals[N_SIGNALS];

static guint n_mapped(AdTrialImportDialog *self)
{
  guint n = 0;
  for (guint i = 0; i < self->combos->len; i++)
    n += gtk_combo_box_get_active(GTK_COMBO_BOX(self->combos->pdata[i])) > 0;
  return n;
}

static void update(AdTrialImportDialog *self)
{
  gtk_widget_set_sensitive(self->import_button,
                           self->trc && !self->cancel && n_mapped(self) > 0);
}

static void fill_mapping(AdTrialImportDialog *self)
{
  GList *children = gtk_container_get_children(GTK_CONTAINER(self->grid));
  for (GList *l = children; l; l = l->next)
    gtk_widget_destroy(l->data);
  g_list_free(children);
  g_ptr_array_set_size(self->combos, 0);
  GtkWidget *h1 = gtk_label_new(_("Protocol marker"));
  GtkWidget *h2 = gtk_label_new(_("Marker in the file"));
  gtk_label_set_xalign(GTK_LABEL(h1), 0.0);
  gtk_label_set_xalign(GTK_LABEL(h2), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(h1), "dim-label");
  gtk_style_context_add_class(gtk_widget_get_style_context(h2), "dim-label");
  gtk_grid_attach(self->grid, h1, 0, 0, 1, 1);
  gtk_grid_attach(self->grid, h2, 1, 0, 1, 1);
  for (guint i = 0; self->trc && i < self->protocol->len; i++) {
    const char *want = self->protocol->pdata[i];
    GtkWidget *l = gtk_label_new(want);
    gtk_label_set_xalign(GTK_LABEL(l), 0.0);
    GtkWidget *c = gtk_combo_box_text_new();
    gtk_combo_box_text_append_text(GTK_COMBO_BOX_TEXT(c), _("(not in the file)"));
    int active = 0;
    for (size_t m = 0; m < self->trc->n_markers; m++) {
      gtk_combo_box_text_append_text(GTK_COMBO_BOX_TEXT(c), self->trc->names[m]);
      if ((active == 0 && g_ascii_strcasecmp(self->trc->names[m], want) == 0) ||
          strcmp(self->trc->names[m], want) == 0)
        active = (int)m + 1;
    }
    gtk_combo_box_set_active(GTK_COMBO_BOX(c), active);
    /* Translators: accessible name of a mapping combo: the protocol marker */
    g_autofree char *an = g_strdup_printf(_("Marker in the file for %s"), want);
    atk_object_set_name(gtk_widget_get_accessible(c), an);
    g_signal_connect_swapped(c, "changed", G_CALLBACK(update), self);
    gtk_grid_attach(self->grid, l, 0, (int)i + 1, 1, 1);
    gtk_grid_attach(self->grid, c, 1, (int)i + 1, 1, 1);
    g_ptr_array_add(self->combos, c);
  }
  gtk_widget_show_all(GTK_WIDGET(self->grid));
}

typedef struct {
  AdTrc *trc;
  AdMarkersFormat format;
  char *error;
} ReadResult;

static void read_result_free(gpointer p)
{
  ReadResult *r = p;
  ad_trc_free(r->trc);
  g_free(r->error);
  g_free(r);
}

static void read_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  ReadResult *r = g_new0(ReadResult, 1);
  AdError err;
  if (ad_markers_read(data, &r->trc, &r->format, &err) != AD_OK)
    r->error = g_strdup(err.message);
  g_task_return_pointer(task, r, read_result_free);
}

static void on_read(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialImportDialog *self = AD_TRIAL_IMPORT_DIALOG(obj);
  g_clear_object(&self->cancel);
  ReadResult *r = g_task_propagate_pointer(G_TASK(res), NULL);
  ad_trc_free(self->trc);
  self->trc = r ? r->trc : NULL;
  self->format = r ? r->format : AD_MARKERS_UNKNOWN;
  if (r)
    r->trc = NULL;
  if (self->trc) {
    g_autofree char *hz = ad_format_number(self->trc->rate_hz, 2);
    /* Translators: what an imported file holds: frames, markers, rate (the
     * number with the decimal separator), format */
    g_autofree char *s = g_strdup_printf(
        _("%zu frames of %zu markers at %s Hz (%s). Choose the file's marker for each "
          "protocol marker."),
        self->trc->n_frames, self->trc->n_markers, hz,
        self->format == AD_MARKERS_C3D ? "C3D" : "TRC");
    gtk_label_set_text(self->status, s);
  } else {
    gtk_label_set_text(self->status, r && r->error ? r->error : _("The file could not be read."));
  }
  if (r)
    read_result_free(r);
  fill_mapping(self);
  update(self);
}

void ad_trial_import_dialog_set_file(AdTrialImportDialog *self, const char *path)
{
  g_return_if_fail(AD_IS_TRIAL_IMPORT_DIALOG(self) && path);
  if (self->cancel)
    g_cancellable_cancel(self->cancel);
  g_clear_object(&self->cancel);
  g_free(self->path);
  self->path = g_strdup(path);
  g_clear_pointer(&self->trc, ad_trc_free);
  fill_mapping(self);
  gtk_label_set_text(self->status, _("Reading the file…"));
  self->cancel = g_cancellable_new();
  GTask *task = g_task_new(self, self->cancel, on_read, NULL);
  g_task_set_task_data(task, g_strdup(path), g_free);
  g_task_run_in_thread(task, read_thread);
  g_object_unref(task);
  update(self);
}

static void on_file_set(GtkFileChooserButton *b, AdTrialImportDialog *self)
{
  g_autofree char *path = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(b));
  if (path)
    ad_trial_import_dialog_set_file(self, path);
}

gboolean ad_trial_import_dialog_is_busy(AdTrialImportDialog *self)
{
  return self->cancel != NULL;
}

const char *ad_trial_import_dialog_get_status(AdTrialImportDialog *self)
{
  return gtk_label_get_text(self->status);
}

gboolean ad_trial_import_dialog_map(AdTrialImportDialog *self, const char *protocol_marker,
                                    const char *name_in_file)
{
  for (guint i = 0; self->trc && i < self->protocol->len; i++) {
    if (strcmp(self->protocol->pdata[i], protocol_marker) != 0)
      continue;
    int k = name_in_file ? ad_trc_find(self->trc, name_in_file) : -1;
    if (name_in_file && k < 0)
      return FALSE;
    gtk_combo_box_set_active(GTK_COMBO_BOX(self->combos->pdata[i]), k + 1);
    return TRUE;
  }
  return FALSE;
}

gint64 ad_trial_import_dialog_import(AdTrialImportDialog *self)
{
  guint n = n_mapped(self);
  if (!self->trc || self->cancel || n == 0)
    return 0;
  AdTrc *out = ad_trc_new(self->trc->n_frames, n, self->trc->rate_hz);
  const char **in_file = g_new0(const char *, n);
  guint k = 0;
  gboolean twice = FALSE;
  for (guint i = 0; out && i < self->combos->len; i++) {
    int a = gtk_combo_box_get_active(GTK_COMBO_BOX(self->combos->pdata[i]));
    if (a <= 0)
      continue;
    size_t m = (size_t)a - 1;
    for (guint j = 0; j < k; j++)
      twice = twice || strcmp(in_file[j], self->trc->names[m]) == 0;
    in_file[k] = self->trc->names[m];
    ad_trc_set_name(out, k, self->protocol->pdata[i]);
    for (size_t f = 0; f < out->n_frames; f++)
      if (ad_trc_is_valid(self->trc, f, m))
        ad_trc_set_point(out, f, k, ad_trc_point(self->trc, f, m));
    k++;
  }
  gint64 id = 0;
  if (twice) {
    gtk_label_set_text(self->status, _("A marker of the file is chosen for two protocol markers."));
  } else if (out) {
    GError *error = NULL;
    const char *label = gtk_entry_get_text(self->label_entry);
    id = ad_trial_import_markers(self->db, self->session_id, self->kind,
                                 label && *label ? label : NULL, out, in_file, self->path,
                                 self->format == AD_MARKERS_C3D ? "c3d" : "trc", &error);
    if (!id) {
      gtk_label_set_text(self->status, error ? error->message : _("The trial was not stored."));
      g_clear_error(&error);
    }
  }
  g_free(in_file);
  ad_trc_free(out);
  if (id) {
    self->added = id;
    g_signal_emit(self, signals[SIG_ADDED], 0, id);
    gtk_widget_destroy(GTK_WIDGET(self));
  }
  return id;
}

static void on_response(GtkDialog *d, int response, gpointer user)
{
  AdTrialImportDialog *self = AD_TRIAL_IMPORT_DIALOG(d);
  if (response == GTK_RESPONSE_ACCEPT)
    ad_trial_import_dialog_import(self);
  else
    gtk_widget_destroy(GTK_WIDGET(d));
}

static void ad_trial_import_dialog_dispose(GObject *object)
{
  AdTrialImportDialog *self = AD_TRIAL_IMPORT_DIALOG(object);
  if (self->cancel)
    g_cancellable_cancel(self->cancel);
  g_clear_object(&self->cancel);
  g_clear_pointer(&self->trc, ad_trc_free);
  g_clear_pointer(&self->path, g_free);
  g_clear_pointer(&self->protocol, g_ptr_array_unref);
  g_clear_pointer(&self->combos, g_ptr_array_unref);
  G_OBJECT_CLASS(ad_trial_import_dialog_parent_class)->dispose(object);
}

static void ad_trial_import_dialog_class_init(AdTrialImportDialogClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_trial_import_dialog_dispose;
  signals[SIG_ADDED] = g_signal_new("trial-added", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST,
                                    0, NULL, NULL, NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
}

static void ad_trial_import_dialog_init(AdTrialImportDialog *self)
{
  self->protocol = g_ptr_array_new_with_free_func(g_free);
  self->combos = g_ptr_array_new();
}

GtkWidget *ad_trial_import_dialog_new(GtkWindow *parent, AdDb *db, gint64 session_id,
                                      AdTrialKind kind)
{
  AdTrialImportDialog *self =
      g_object_new(AD_TYPE_TRIAL_IMPORT_DIALOG, "use-header-bar", TRUE, "modal", TRUE,
                   "transient-for", parent, "destroy-with-parent", TRUE,
                   "title", kind == AD_TRIAL_STATIC ? _("Import a Static Trial")
                                                     : _("Import a Dynamic Trial"),
                   NULL);
  self->db = db;
  self->session_id = session_id;
  self->kind = kind;
  AdMarkerProtocol *p = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  for (guint i = 0; p && i < p->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
    if (kind == AD_TRIAL_STATIC || m->dynamic)
      g_ptr_array_add(self->protocol, g_strdup(m->label));
  }
  ad_marker_protocol_free(p);
  gtk_dialog_add_button(GTK_DIALOG(self), _("_Cancel"), GTK_RESPONSE_CANCEL);
  self->import_button = gtk_dialog_add_button(GTK_DIALOG(self), _("_Import"),
                                              GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->import_button),
                              "suggested-action");
  GtkWidget *box = gtk_dialog_get_content_area(GTK_DIALOG(self));
  gtk_box_set_spacing(GTK_BOX(box), 12);
  g_object_set(box, "margin", 18, NULL);
  GtkWidget *help = gtk_label_new(_("A trial recorded by a marker system, as a C3D or TRC file: "
                                    "its 3D markers are stored and analysed without digitising."));
  gtk_label_set_line_wrap(GTK_LABEL(help), TRUE);
  gtk_label_set_max_width_chars(GTK_LABEL(help), 60);
  gtk_label_set_xalign(GTK_LABEL(help), 0.0);
  gtk_box_pack_start(GTK_BOX(box), help, FALSE, FALSE, 0);
  GtkWidget *form = gtk_grid_new();
  gtk_grid_set_row_spacing(GTK_GRID(form), 6);
  gtk_grid_set_column_spacing(GTK_GRID(form), 12);
  GtkWidget *fl = gtk_label_new_with_mnemonic(_("_File"));
  gtk_label_set_xalign(GTK_LABEL(fl), 1.0);
  self->chooser = GTK_FILE_CHOOSER_BUTTON(
      gtk_file_chooser_button_new(_("Choose a C3D or TRC File"), GTK_FILE_CHOOSER_ACTION_OPEN));
  GtkFileFilter *ff = gtk_file_filter_new();
  gtk_file_filter_set_name(ff, _("Marker files (C3D, TRC)"));
  gtk_file_filter_add_pattern(ff, "*.[cC]3[dD]");
  gtk_file_filter_add_pattern(ff, "*.[tT][rR][cC]");
  gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(self->chooser), ff);
  GtkFileFilter *all = gtk_file_filter_new();
  gtk_file_filter_set_name(all, _("All files"));
  gtk_file_filter_add_pattern(all, "*");
  gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(self->chooser), all);
  gtk_widget_set_hexpand(GTK_WIDGET(self->chooser), TRUE);
  gtk_label_set_mnemonic_widget(GTK_LABEL(fl), GTK_WIDGET(self->chooser));
  g_signal_connect(self->chooser, "file-set", G_CALLBACK(on_file_set), self);
  GtkWidget *ll = gtk_label_new_with_mnemonic(_("_Name"));
  gtk_label_set_xalign(GTK_LABEL(ll), 1.0);
  self->label_entry = GTK_ENTRY(gtk_entry_new());
  gtk_entry_set_placeholder_text(self->label_entry, _("e.g. reach forward 1"));
  gtk_label_set_mnemonic_widget(GTK_LABEL(ll), GTK_WIDGET(self->label_entry));
  gtk_grid_attach(GTK_GRID(form), fl, 0, 0, 1, 1);
  gtk_grid_attach(GTK_GRID(form), GTK_WIDGET(self->chooser), 1, 0, 1, 1);
  gtk_grid_attach(GTK_GRID(form), ll, 0, 1, 1, 1);
  gtk_grid_attach(GTK_GRID(form), GTK_WIDGET(self->label_entry), 1, 1, 1, 1);
  gtk_box_pack_start(GTK_BOX(box), form, FALSE, FALSE, 0);
  self->status = GTK_LABEL(gtk_label_new(_("Choose the file.")));
  gtk_label_set_line_wrap(self->status, TRUE);
  gtk_label_set_max_width_chars(self->status, 60);
  gtk_label_set_xalign(self->status, 0.0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->status), FALSE, FALSE, 0);
  self->grid = GTK_GRID(gtk_grid_new());
  gtk_grid_set_row_spacing(self->grid, 4);
  gtk_grid_set_column_spacing(self->grid, 12);
  GtkWidget *sw = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(sw), GTK_POLICY_NEVER, GTK_POLICY_AUTOMATIC);
  gtk_scrolled_window_set_min_content_height(GTK_SCROLLED_WINDOW(sw), 240);
  gtk_container_add(GTK_CONTAINER(sw), GTK_WIDGET(self->grid));
  gtk_box_pack_start(GTK_BOX(box), sw, TRUE, TRUE, 0);
  g_signal_connect(self, "response", G_CALLBACK(on_response), NULL);
  gtk_widget_show_all(box);
  update(self);
  return GTK_WIDGET(self);
}
