/* ad-patient-page.c — the patient's details and the list of sessions.
 *
 * Reads through the store API only; the window owns the store and tells
 * the page which patient to show (after a change it calls load again).
 */
#include "config.h"

#include "ad-patient-page.h"

#include "ad-format.h"

#include <glib/gi18n.h>

struct _AdPatientPage {
  GtkScrolledWindow parent_instance;
  GtkLabel *name_label;
  GtkLabel *summary_label;
  GtkGrid *details_grid;
  GtkListBox *session_list;
  AdPatient *patient; /* owned */
  guint n_sessions;
};

G_DEFINE_FINAL_TYPE(AdPatientPage, ad_patient_page, GTK_TYPE_SCROLLED_WINDOW)

enum { SIGNAL_SESSION_ACTIVATED, SIGNAL_SESSION_DELETE, N_SIGNALS };
static guint signals[N_SIGNALS];

/* Two label/value pairs per row, so the details fit in a glance; a
 * `wide` value (notes) takes a whole row of its own. */
static void add_detail(GtkGrid *grid, int *index, const char *label, const char *value,
                       gboolean wide)
{
  if (wide && *index % 2)
    (*index)++;
  int row = *index / 2, col = (*index % 2) * 2;
  GtkWidget *l = gtk_label_new(label);
  gtk_label_set_xalign(GTK_LABEL(l), 1.0);
  gtk_widget_set_valign(l, GTK_ALIGN_START);
  gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
  GtkWidget *v = gtk_label_new(value && *value ? value : "—");
  gtk_label_set_xalign(GTK_LABEL(v), 0.0);
  gtk_label_set_selectable(GTK_LABEL(v), TRUE);
  gtk_widget_set_can_focus(v, FALSE);
  gtk_widget_set_hexpand(v, TRUE);
  if (wide) {
    gtk_label_set_line_wrap(GTK_LABEL(v), TRUE);
    gtk_label_set_width_chars(GTK_LABEL(v), 60);
    gtk_label_set_max_width_chars(GTK_LABEL(v), 100);
  } else {
    gtk_label_set_ellipsize(GTK_LABEL(v), PANGO_ELLIPSIZE_END);
    gtk_widget_set_tooltip_text(v, value);
  }
  gtk_grid_attach(grid, l, col, row, 1, 1);
  gtk_grid_attach(grid, v, col + 1, row, wide ? 3 : 1, 1);
  gtk_widget_show(l);
  gtk_widget_show(v);
  *index += wide ? 2 : 1;
}

static void on_delete_clicked(GtkButton *button, AdPatientPage *self)
{
  const gint64 *id = g_object_get_data(G_OBJECT(button), "ad-session-id");
  if (id)
    g_signal_emit(self, signals[SIGNAL_SESSION_DELETE], 0, *id);
}

static GtkWidget *session_row(AdPatientPage *self, const AdSession *s)
{
  GtkWidget *row = gtk_list_box_row_new();
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 18);
  g_object_set(box, "margin-start", 18, "margin-end", 12, "margin-top", 10, "margin-bottom", 10,
               NULL);
  g_autofree char *date = ad_format_date(s->date);
  GtkWidget *date_label = gtk_label_new(date);
  gtk_label_set_xalign(GTK_LABEL(date_label), 0.0);
  gtk_label_set_width_chars(GTK_LABEL(date_label), 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(date_label), "ad-heading");

  GtkWidget *text = gtk_box_new(GTK_ORIENTATION_VERTICAL, 2);
  gtk_widget_set_hexpand(text, TRUE);
  GtkWidget *goal = gtk_label_new(s->goal && *s->goal ? s->goal : _("No goal recorded"));
  gtk_label_set_xalign(GTK_LABEL(goal), 0.0);
  gtk_label_set_ellipsize(GTK_LABEL(goal), PANGO_ELLIPSIZE_END);
  g_autoptr(GString) where = g_string_new(NULL);
  if (s->vehicle && *s->vehicle)
    g_string_append(where, s->vehicle);
  if (s->technician && *s->technician) {
    if (where->len)
      g_string_append(where, " · ");
    g_string_append(where, s->technician);
  }
  if (s->workshop && *s->workshop) {
    if (where->len)
      g_string_append(where, " · ");
    g_string_append(where, s->workshop);
  }
  GtkWidget *sub = gtk_label_new(where->str);
  gtk_label_set_xalign(GTK_LABEL(sub), 0.0);
  gtk_label_set_ellipsize(GTK_LABEL(sub), PANGO_ELLIPSIZE_END);
  GtkStyleContext *ctx = gtk_widget_get_style_context(sub);
  gtk_style_context_add_class(ctx, "dim-label");
  gtk_style_context_add_class(ctx, "ad-caption");
  gtk_box_pack_start(GTK_BOX(text), goal, FALSE, FALSE, 0);
  if (where->len)
    gtk_box_pack_start(GTK_BOX(text), sub, FALSE, FALSE, 0);

  GtkWidget *arrow = gtk_image_new_from_icon_name("go-next-symbolic", GTK_ICON_SIZE_BUTTON);
  GtkWidget *trash = gtk_button_new_from_icon_name("user-trash-symbolic", GTK_ICON_SIZE_BUTTON);
  gtk_button_set_relief(GTK_BUTTON(trash), GTK_RELIEF_NONE);
  gtk_widget_set_valign(trash, GTK_ALIGN_CENTER);
  gtk_widget_set_tooltip_text(trash, _("Delete this session…"));
  gint64 *trash_id = g_new(gint64, 1);
  *trash_id = s->id;
  g_object_set_data_full(G_OBJECT(trash), "ad-session-id", trash_id, g_free);
  g_signal_connect(trash, "clicked", G_CALLBACK(on_delete_clicked), self);
  gtk_box_pack_start(GTK_BOX(box), date_label, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), text, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(box), arrow, FALSE, FALSE, 0);
  gtk_box_pack_end(GTK_BOX(box), trash, FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(row), box);
  gint64 *id = g_new(gint64, 1);
  *id = s->id;
  g_object_set_data_full(G_OBJECT(row), "ad-session-id", id, g_free);
  /* Translators: accessible name of a session row; %s is its date. */
  g_autofree char *acc = g_strdup_printf(_("Session of %s"), date);
  atk_object_set_name(gtk_widget_get_accessible(row), acc);
  /* Translators: accessible name of a session's delete button; %s is its date. */
  g_autofree char *acc_del = g_strdup_printf(_("Delete the session of %s"), date);
  atk_object_set_name(gtk_widget_get_accessible(trash), acc_del);
  gtk_widget_show_all(row);
  return row;
}

gboolean ad_patient_page_load(AdPatientPage *self, AdDb *db, gint64 id, GError **error)
{
  g_return_val_if_fail(AD_IS_PATIENT_PAGE(self), FALSE);
  AdPatient *p = ad_patient_get(db, id, error);
  if (!p)
    return FALSE;
  g_autoptr(GPtrArray) sessions = ad_session_list(db, id, error);
  if (!sessions) {
    ad_patient_free(p);
    return FALSE;
  }
  ad_patient_free(self->patient);
  self->patient = p;

  gtk_label_set_text(self->name_label, p->name);
  g_autofree char *birth = ad_format_date(p->birth_date);
  int age = ad_age_years(p->birth_date);
  g_autofree char *summary = ad_format_patient_summary(p->sex, birth, age);
  gtk_label_set_text(self->summary_label, summary);

  GList *children = gtk_container_get_children(GTK_CONTAINER(self->details_grid));
  for (GList *l = children; l; l = l->next)
    gtk_widget_destroy(l->data);
  g_list_free(children);
  g_autofree char *mass = ad_format_mass(p->mass_kg);
  g_autofree char *height = ad_format_height(p->height_m);
  g_autofree char *consent_date = ad_format_date(p->consent_date);
  /* Translators: consent recorded, with its date. */
  g_autofree char *consent = p->consent ? g_strdup_printf(_("Given on %s"), consent_date)
                                        : g_strdup(_("Not recorded"));
  int i = 0;
  GtkGrid *g = self->details_grid;
  add_detail(g, &i, _("Body mass"), mass, FALSE);
  add_detail(g, &i, _("Height"), height, FALSE);
  add_detail(g, &i, _("Dominant side"), ad_side_label(p->dominant_side), FALSE);
  add_detail(g, &i, _("Affected side"), ad_side_label(p->affected_side), FALSE);
  add_detail(g, &i, _("Record number"), p->code, FALSE);
  add_detail(g, &i, _("Consent"), consent, FALSE);
  add_detail(g, &i, _("Diagnosis"), p->diagnosis, TRUE);
  add_detail(g, &i, _("Notes"), p->notes, TRUE);

  children = gtk_container_get_children(GTK_CONTAINER(self->session_list));
  for (GList *l = children; l; l = l->next)
    gtk_widget_destroy(l->data);
  g_list_free(children);
  for (guint k = 0; k < sessions->len; k++)
    gtk_container_add(GTK_CONTAINER(self->session_list), session_row(self, sessions->pdata[k]));
  self->n_sessions = sessions->len;
  return TRUE;
}

const AdPatient *ad_patient_page_get_patient(AdPatientPage *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_PAGE(self), NULL);
  return self->patient;
}

guint ad_patient_page_get_n_sessions(AdPatientPage *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_PAGE(self), 0);
  return self->n_sessions;
}

static void on_session_row_activated(AdPatientPage *self, GtkListBoxRow *row, GtkListBox *box)
{
  const gint64 *id = g_object_get_data(G_OBJECT(row), "ad-session-id");
  if (id)
    g_signal_emit(self, signals[SIGNAL_SESSION_ACTIVATED], 0, *id);
}

static void ad_patient_page_finalize(GObject *object)
{
  AdPatientPage *self = AD_PATIENT_PAGE(object);
  ad_patient_free(self->patient);
  G_OBJECT_CLASS(ad_patient_page_parent_class)->finalize(object);
}

static void ad_patient_page_class_init(AdPatientPageClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->finalize = ad_patient_page_finalize;
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-patient-page.ui");
  gtk_widget_class_bind_template_child(wc, AdPatientPage, name_label);
  gtk_widget_class_bind_template_child(wc, AdPatientPage, summary_label);
  gtk_widget_class_bind_template_child(wc, AdPatientPage, details_grid);
  gtk_widget_class_bind_template_child(wc, AdPatientPage, session_list);
  gtk_widget_class_bind_template_callback(wc, on_session_row_activated);
  signals[SIGNAL_SESSION_DELETE] =
      g_signal_new("session-delete-requested", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0,
                   NULL, NULL, NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
  signals[SIGNAL_SESSION_ACTIVATED] =
      g_signal_new("session-activated", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL,
                   NULL, NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
}

static void ad_patient_page_init(AdPatientPage *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
}

GtkWidget *ad_patient_page_new(void)
{
  return g_object_new(AD_TYPE_PATIENT_PAGE, NULL);
}
