/* ad-patient-list.c — the patient list of the Patients level.
 *
 * A GtkTreeView over a GtkListStore that is refilled from the store on
 * every search or sort change: the store does the accent-folded matching
 * and the ordering (indexed), the view only shows at most
 * AD_PATIENT_LIST_MAX_ROWS rows, so a search among 100 000 patients stays
 * within the 50 ms of DESIGN §6 (tests/bench/bench-app-startup.c measures).
 */
#include "config.h"

#include "ad-patient-list.h"

#include "ad-format.h"

#include <glib/gi18n.h>

enum { COL_ID, COL_NAME, COL_BIRTH, COL_LAST_SESSION, COL_DIAGNOSIS, COL_CODE };

struct _AdPatientList {
  GtkBox parent_instance;
  GtkSearchEntry *search_entry;
  GtkLabel *count_label;
  GtkStack *stack;
  GtkTreeView *tree;
  GtkListStore *store;
  GtkTreeViewColumn *name_column, *code_column, *birth_column, *session_column,
      *diagnosis_column;
  GtkLabel *no_result_label;

  AdDb *db; /* not owned */
  AdPatientSort sort;
  gboolean descending;
  gboolean setting_text; /* set_search_text refreshes by itself */
};

G_DEFINE_FINAL_TYPE(AdPatientList, ad_patient_list, GTK_TYPE_BOX)

enum { SIGNAL_PATIENT_ACTIVATED, N_SIGNALS };
static guint signals[N_SIGNALS];

static GtkTreeViewColumn *column_for_sort(AdPatientList *self, AdPatientSort sort)
{
  switch (sort) {
  case AD_PATIENT_SORT_ID:
    return self->code_column;
  case AD_PATIENT_SORT_BIRTH_DATE:
    return self->birth_column;
  case AD_PATIENT_SORT_LAST_SESSION:
    return self->session_column;
  case AD_PATIENT_SORT_DIAGNOSIS:
    return self->diagnosis_column;
  case AD_PATIENT_SORT_NAME:
  case AD_PATIENT_SORT_UPDATED:
  default:
    return self->name_column;
  }
}

static void show_sort_indicator(AdPatientList *self)
{
  GtkTreeViewColumn *cols[] = {self->name_column, self->code_column, self->birth_column,
                               self->session_column, self->diagnosis_column};
  GtkTreeViewColumn *active = column_for_sort(self, self->sort);
  for (size_t i = 0; i < G_N_ELEMENTS(cols); i++) {
    gtk_tree_view_column_set_sort_indicator(cols[i], cols[i] == active);
    if (cols[i] == active)
      gtk_tree_view_column_set_sort_order(cols[i], self->descending ? GTK_SORT_DESCENDING
                                                                    : GTK_SORT_ASCENDING);
  }
}

gboolean ad_patient_list_refresh(AdPatientList *self, GError **error)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), FALSE);
  const char *text = gtk_entry_get_text(GTK_ENTRY(self->search_entry));
  gtk_tree_view_set_model(self->tree, NULL);
  gtk_list_store_clear(self->store);
  if (!self->db) {
    gtk_tree_view_set_model(self->tree, GTK_TREE_MODEL(self->store));
    gtk_label_set_text(self->count_label, "");
    return TRUE;
  }

  g_autoptr(GError) local = NULL;
  g_autoptr(GPtrArray) rows = ad_patient_search(self->db, text, self->sort, self->descending,
                                                AD_PATIENT_LIST_MAX_ROWS + 1, &local);
  if (!rows) {
    gtk_tree_view_set_model(self->tree, GTK_TREE_MODEL(self->store));
    g_autofree char *msg = g_strdup_printf(_("The search failed: %s"), local->message);
    gtk_label_set_text(self->count_label, msg);
    g_propagate_error(error, g_steal_pointer(&local));
    return FALSE;
  }

  guint shown = MIN(rows->len, AD_PATIENT_LIST_MAX_ROWS);
  for (guint i = 0; i < shown; i++) {
    const AdPatient *p = rows->pdata[i];
    g_autofree char *birth = ad_format_date(p->birth_date);
    g_autofree char *last = p->last_session_date ? ad_format_date(p->last_session_date)
                                                 : g_strdup(_("None"));
    gtk_list_store_insert_with_values(self->store, NULL, -1, COL_ID, p->id, COL_NAME, p->name,
                                      COL_BIRTH, birth, COL_LAST_SESSION, last, COL_DIAGNOSIS,
                                      p->diagnosis ? p->diagnosis : "", COL_CODE,
                                      p->code ? p->code : "", -1);
  }
  gtk_tree_view_set_model(self->tree, GTK_TREE_MODEL(self->store));
  /* Setting the model again clears the columns' sort arrows. */
  show_sort_indicator(self);

  g_autofree char *count = NULL;
  if (rows->len > AD_PATIENT_LIST_MAX_ROWS)
    count = g_strdup_printf(_("The first %u patients — type to narrow the search"), shown);
  else if (*text)
    count = g_strdup_printf(ngettext("%u patient matches", "%u patients match", shown), shown);
  else
    count = g_strdup_printf(ngettext("%u patient", "%u patients", shown), shown);
  gtk_label_set_text(self->count_label, count);

  if (shown > 0) {
    gtk_stack_set_visible_child_name(self->stack, "list");
  } else if (*text) {
    /* Translators: %s is what was typed in the search entry. */
    g_autofree char *msg = g_strdup_printf(_("No patient matches “%s”"), text);
    gtk_label_set_text(self->no_result_label, msg);
    gtk_label_set_text(self->count_label, "");
    gtk_stack_set_visible_child_name(self->stack, "no-results");
  } else {
    gtk_stack_set_visible_child_name(self->stack, "empty");
    gtk_label_set_text(self->count_label, "");
  }
  /* Nothing to search in an empty store. */
  gtk_widget_set_sensitive(GTK_WIDGET(self->search_entry), shown > 0 || *text);
  return TRUE;
}

void ad_patient_list_set_db(AdPatientList *self, AdDb *db)
{
  g_return_if_fail(AD_IS_PATIENT_LIST(self));
  self->db = db;
  ad_patient_list_refresh(self, NULL);
}

static void on_search_changed(AdPatientList *self, GtkSearchEntry *entry)
{
  if (self->setting_text)
    return;
  ad_patient_list_refresh(self, NULL);
}

static void emit_activated(AdPatientList *self, GtkTreeIter *iter)
{
  gint64 id = 0;
  gtk_tree_model_get(GTK_TREE_MODEL(self->store), iter, COL_ID, &id, -1);
  g_signal_emit(self, signals[SIGNAL_PATIENT_ACTIVATED], 0, id);
}

/* Enter in the search entry opens the selected patient, or the first. */
static void on_search_activate(AdPatientList *self, GtkSearchEntry *entry)
{
  /* The entry's typing delay may not have run yet: search now. */
  ad_patient_list_refresh(self, NULL);
  GtkTreeIter iter;
  if (gtk_tree_model_get_iter_first(GTK_TREE_MODEL(self->store), &iter))
    emit_activated(self, &iter);
}

/* Down in the search entry goes to the first row of the list. */
static gboolean on_search_key(AdPatientList *self, GdkEventKey *event, GtkSearchEntry *entry)
{
  if (event->keyval != GDK_KEY_Down && event->keyval != GDK_KEY_KP_Down)
    return GDK_EVENT_PROPAGATE;
  /* The entry's typing delay may not have run yet: search now. */
  ad_patient_list_refresh(self, NULL);
  GtkTreeIter iter;
  if (!gtk_tree_model_get_iter_first(GTK_TREE_MODEL(self->store), &iter))
    return GDK_EVENT_PROPAGATE;
  g_autoptr(GtkTreePath) path = gtk_tree_path_new_first();
  gtk_tree_view_set_cursor(self->tree, path, NULL, FALSE);
  gtk_widget_grab_focus(GTK_WIDGET(self->tree));
  return GDK_EVENT_STOP;
}

static void on_search_stop(AdPatientList *self, GtkSearchEntry *entry)
{
  gtk_entry_set_text(GTK_ENTRY(entry), "");
}

static void on_row_activated(AdPatientList *self, GtkTreePath *path, GtkTreeViewColumn *column,
                             GtkTreeView *tree)
{
  GtkTreeIter iter;
  if (gtk_tree_model_get_iter(GTK_TREE_MODEL(self->store), &iter, path))
    emit_activated(self, &iter);
}

static void on_column_clicked(AdPatientList *self, GtkTreeViewColumn *column)
{
  AdPatientSort sort = AD_PATIENT_SORT_NAME;
  if (column == self->code_column)
    sort = AD_PATIENT_SORT_ID;
  else if (column == self->birth_column)
    sort = AD_PATIENT_SORT_BIRTH_DATE;
  else if (column == self->session_column)
    sort = AD_PATIENT_SORT_LAST_SESSION;
  else if (column == self->diagnosis_column)
    sort = AD_PATIENT_SORT_DIAGNOSIS;
  gboolean descending = sort == self->sort ? !self->descending : FALSE;
  /* Latest sessions first is what one wants on the first click. */
  if (sort != self->sort && sort == AD_PATIENT_SORT_LAST_SESSION)
    descending = TRUE;
  ad_patient_list_set_sort(self, sort, descending);
}

void ad_patient_list_set_sort(AdPatientList *self, AdPatientSort sort, gboolean descending)
{
  g_return_if_fail(AD_IS_PATIENT_LIST(self));
  self->sort = sort;
  self->descending = descending;
  show_sort_indicator(self);
  ad_patient_list_refresh(self, NULL);
}

gboolean ad_patient_list_handle_key(AdPatientList *self, GdkEvent *event)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), GDK_EVENT_PROPAGATE);
  if (gtk_widget_has_focus(GTK_WIDGET(self->search_entry)))
    return GDK_EVENT_PROPAGATE;
  gboolean handled = gtk_search_entry_handle_event(self->search_entry, event);
  if (handled == GDK_EVENT_STOP) {
    gtk_widget_grab_focus(GTK_WIDGET(self->search_entry));
    gtk_editable_set_position(GTK_EDITABLE(self->search_entry), -1);
  }
  return handled;
}

void ad_patient_list_focus_search(AdPatientList *self)
{
  g_return_if_fail(AD_IS_PATIENT_LIST(self));
  gtk_widget_grab_focus(GTK_WIDGET(self->search_entry));
}

void ad_patient_list_set_search_text(AdPatientList *self, const char *text)
{
  g_return_if_fail(AD_IS_PATIENT_LIST(self));
  self->setting_text = TRUE;
  gtk_entry_set_text(GTK_ENTRY(self->search_entry), text ? text : "");
  self->setting_text = FALSE;
  ad_patient_list_refresh(self, NULL);
}

guint ad_patient_list_get_n_rows(AdPatientList *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), 0);
  return (guint)gtk_tree_model_iter_n_children(GTK_TREE_MODEL(self->store), NULL);
}

gint64 ad_patient_list_get_row_id(AdPatientList *self, guint i)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), 0);
  GtkTreeIter iter;
  gint64 id = 0;
  if (gtk_tree_model_iter_nth_child(GTK_TREE_MODEL(self->store), &iter, NULL, (int)i))
    gtk_tree_model_get(GTK_TREE_MODEL(self->store), &iter, COL_ID, &id, -1);
  return id;
}

gboolean ad_patient_list_focus_patient(AdPatientList *self, gint64 id)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), FALSE);
  GtkTreeModel *model = GTK_TREE_MODEL(self->store);
  GtkTreeIter iter;
  for (gboolean ok = gtk_tree_model_get_iter_first(model, &iter); ok;
       ok = gtk_tree_model_iter_next(model, &iter)) {
    gint64 row_id = 0;
    gtk_tree_model_get(model, &iter, COL_ID, &row_id, -1);
    if (row_id != id)
      continue;
    g_autoptr(GtkTreePath) path = gtk_tree_model_get_path(model, &iter);
    gtk_tree_view_set_cursor(self->tree, path, NULL, FALSE);
    gtk_tree_view_scroll_to_cell(self->tree, path, NULL, FALSE, 0.0f, 0.0f);
    gtk_widget_grab_focus(GTK_WIDGET(self->tree));
    return TRUE;
  }
  return FALSE;
}

gint64 ad_patient_list_get_cursor_id(AdPatientList *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), 0);
  g_autoptr(GtkTreePath) path = NULL;
  gtk_tree_view_get_cursor(self->tree, &path, NULL);
  GtkTreeIter iter;
  gint64 id = 0;
  if (path && gtk_tree_model_get_iter(GTK_TREE_MODEL(self->store), &iter, path))
    gtk_tree_model_get(GTK_TREE_MODEL(self->store), &iter, COL_ID, &id, -1);
  return id;
}

char *ad_patient_list_get_row_name(AdPatientList *self, guint i)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), NULL);
  GtkTreeIter iter;
  char *name = NULL;
  if (gtk_tree_model_iter_nth_child(GTK_TREE_MODEL(self->store), &iter, NULL, (int)i))
    gtk_tree_model_get(GTK_TREE_MODEL(self->store), &iter, COL_NAME, &name, -1);
  return name;
}

const char *ad_patient_list_get_state(AdPatientList *self)
{
  g_return_val_if_fail(AD_IS_PATIENT_LIST(self), NULL);
  return gtk_stack_get_visible_child_name(self->stack);
}

static void ad_patient_list_class_init(AdPatientListClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-patient-list.ui");
#define BIND(name) gtk_widget_class_bind_template_child(wc, AdPatientList, name)
  BIND(search_entry);
  BIND(count_label);
  BIND(stack);
  BIND(tree);
  BIND(store);
  BIND(name_column);
  BIND(code_column);
  BIND(birth_column);
  BIND(session_column);
  BIND(diagnosis_column);
  BIND(no_result_label);
#undef BIND
  gtk_widget_class_bind_template_callback(wc, on_search_changed);
  gtk_widget_class_bind_template_callback(wc, on_search_activate);
  gtk_widget_class_bind_template_callback(wc, on_search_stop);
  gtk_widget_class_bind_template_callback(wc, on_search_key);
  gtk_widget_class_bind_template_callback(wc, on_row_activated);
  gtk_widget_class_bind_template_callback(wc, on_column_clicked);

  signals[SIGNAL_PATIENT_ACTIVATED] =
      g_signal_new("patient-activated", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL,
                   NULL, NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
}

static void ad_patient_list_init(AdPatientList *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
  self->sort = AD_PATIENT_SORT_NAME;
  show_sort_indicator(self);
  gtk_stack_set_visible_child_name(self->stack, "empty");
}

GtkWidget *ad_patient_list_new(void)
{
  return g_object_new(AD_TYPE_PATIENT_LIST, NULL);
}
