/* test-widgets.c — the GUI's widgets on their real templates (gtk_test_init,
 * under Xvfb): the patient dialog's inline validation, the worker bar
 * (progress, result, Cancel, the main loop never blocked), the patient
 * list's search/sort/empty states against a store filled here, the session
 * workspace, the window's levels and actions, and the preferences bound to
 * GSettings. Expected values are the inputs the test itself wrote (names,
 * birth dates) and the limits of UI.md ("between 20 and 250 kg"), never
 * output of the code under test captured earlier.
 * Writes dialog-invalid-mass.png and window-patients.png as artefacts.
 */
#include "config.h"

#include "ad-application.h"
#include "ad-format.h"
#include "ad-patient-dialog.h"
#include "ad-patient-list.h"
#include "ad-preferences.h"
#include "ad-session-dialog.h"
#include "ad-session-page.h"
#include "ad-session-state.h"
#include "ad-settings.h"
#include "ad-video-view.h"
#include "ad-window.h"
#include "ad-worker-bar.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gstdio.h>
#include <sqlite3.h>
#include <gtk/gtk.h>
#include <math.h>

static char *tmp_dir;

/* ---- helpers ------------------------------------------------------------ */

static void set_entry(GtkWidget *root, const char *name, const char *text)
{
  GtkWidget *e = ui_test_find_by_name(root, name);
  AD_CHECK_MSG(GTK_IS_ENTRY(e), "no entry named %s", name);
  if (GTK_IS_ENTRY(e))
    gtk_entry_set_text(GTK_ENTRY(e), text);
}

static void set_combo(GtkWidget *root, const char *name, const char *id)
{
  GtkWidget *c = ui_test_find_by_name(root, name);
  AD_CHECK_MSG(GTK_IS_COMBO_BOX(c), "no combo named %s", name);
  if (GTK_IS_COMBO_BOX(c))
    gtk_combo_box_set_active_id(GTK_COMBO_BOX(c), id);
}

static void write_png(GtkWidget *w, const char *file)
{
  int width = gtk_widget_get_allocated_width(w), height = gtk_widget_get_allocated_height(w);
  if (width <= 1 || height <= 1)
    return;
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(w, cr);
  cairo_destroy(cr);
  const char *dir = g_getenv("ARTEFACTS");
  g_autofree char *path = g_build_filename(dir ? dir : ".", file, NULL);
  AD_CHECK(cairo_surface_write_to_png(s, path) == CAIRO_STATUS_SUCCESS);
  cairo_surface_destroy(s);
}

static AdPatient *make_patient(const char *name, const char *birth, double mass, double height)
{
  AdPatient *p = ad_patient_new();
  p->name = g_strdup(name);
  p->birth_date = g_strdup(birth);
  p->sex = AD_SEX_FEMALE;
  p->mass_kg = mass;
  p->height_m = height;
  return p;
}

static AdDb *new_store(const char *file)
{
  g_autofree char *path = g_build_filename(tmp_dir, file, NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  return db;
}

/* ---- formatting ----------------------------------------------------------- */

/* WCAG 2 relative luminance and contrast ratio of two colours. */
static double luminance(const GdkRGBA *c)
{
  double v[3] = {c->red, c->green, c->blue};
  for (int i = 0; i < 3; i++)
    v[i] = v[i] <= 0.04045 ? v[i] / 12.92 : pow((v[i] + 0.055) / 1.055, 2.4);
  return 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
}

static double contrast(const GdkRGBA *a, const GdkRGBA *b)
{
  double la = luminance(a), lb = luminance(b);
  return (fmax(la, lb) + 0.05) / (fmin(la, lb) + 0.05);
}

/* A verdict-coloured label (the digitiser's "⚠ 8.6 mm") on a selected list
 * row is as legible as the row's own text: the orange on the selection's
 * blue was 1.8:1. Checked for the three verdict classes. */
static void test_verdict_on_selection(void)
{
  /* No 150 ms transition to the selection's colours: read the end state. */
  GtkSettings *settings = gtk_settings_get_default();
  gboolean animations = FALSE;
  g_object_get(settings, "gtk-enable-animations", &animations, NULL);
  g_object_set(settings, "gtk-enable-animations", FALSE, NULL);
  GtkWidget *win = gtk_offscreen_window_new();
  GtkWidget *list = gtk_list_box_new();
  gtk_list_box_set_selection_mode(GTK_LIST_BOX(list), GTK_SELECTION_BROWSE);
  const char *cls[] = {"ad-good", "ad-acceptable", "ad-bad"};
  GtkWidget *labels[G_N_ELEMENTS(cls)], *plain = gtk_label_new("UA1");
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_container_add(GTK_CONTAINER(box), plain);
  for (gsize k = 0; k < G_N_ELEMENTS(cls); k++) {
    labels[k] = gtk_label_new("⚠ 8.6 mm");
    gtk_style_context_add_class(gtk_widget_get_style_context(labels[k]), cls[k]);
    gtk_container_add(GTK_CONTAINER(box), labels[k]);
  }
  GtkWidget *row = gtk_list_box_row_new();
  gtk_container_add(GTK_CONTAINER(row), box);
  gtk_container_add(GTK_CONTAINER(list), row);
  gtk_container_add(GTK_CONTAINER(list), gtk_label_new("UA2"));
  gtk_container_add(GTK_CONTAINER(win), list);
  gtk_widget_show_all(win);
  gtk_list_box_select_row(GTK_LIST_BOX(list), GTK_LIST_BOX_ROW(row));
  ui_test_spin_for(0.1);
  GtkStyleContext *rc = gtk_widget_get_style_context(row);
  AD_CHECK(gtk_widget_get_state_flags(row) & GTK_STATE_FLAG_SELECTED);
  GdkRGBA *bg = NULL, fg;
  gtk_style_context_get(rc, gtk_style_context_get_state(rc), "background-color", &bg, NULL);
  gtk_style_context_get_color(gtk_widget_get_style_context(plain),
                              gtk_style_context_get_state(gtk_widget_get_style_context(plain)),
                              &fg);
  double want = fmin(4.5, contrast(&fg, bg));
  AD_CHECK_MSG(want >= 3, "the theme's selected text is %.2f:1 on its selection", want);
  for (gsize k = 0; k < G_N_ELEMENTS(cls); k++) {
    GtkStyleContext *c = gtk_widget_get_style_context(labels[k]);
    GdkRGBA col;
    gtk_style_context_get_color(c, gtk_style_context_get_state(c), &col);
    double got = contrast(&col, bg);
    AD_CHECK_MSG(got >= want - 0.01, ".%s on a selected row: %.2f:1, the row's text %.2f:1",
                 cls[k], got, want);
  }
  gdk_rgba_free(bg);
  gtk_widget_destroy(win);
  g_object_set(settings, "gtk-enable-animations", animations, NULL);
}

/* The video view's message ("No video") sits in the middle of the view
 * (it was drawn right of the middle by half the spare width of its
 * layout: 169 px right of the middle in a 494 px view). Three widths. */
static void test_video_message_centred(void)
{
  const int widths[] = {300, 494, 900}, height = 380;
  for (gsize k = 0; k < G_N_ELEMENTS(widths); k++) {
    GtkWidget *win = gtk_offscreen_window_new();
    GtkWidget *view = ad_video_view_new();
    gtk_widget_set_size_request(view, widths[k], height);
    gtk_container_add(GTK_CONTAINER(win), view);
    gtk_widget_show_all(win);
    ui_test_spin_for(0.05);
    int w = gtk_widget_get_allocated_width(view), h = gtk_widget_get_allocated_height(view);
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *cr = cairo_create(s);
    gtk_widget_draw(view, cr);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    const guint8 *d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s), x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++) {
        guint32 p = ((const guint32 *)(const void *)(d + (gsize)y * (gsize)stride))[x];
        if (((p >> 8) & 0xff) > 0x80) { /* the light grey text on the dark view */
          x0 = MIN(x0, x);
          x1 = MAX(x1, x);
          y0 = MIN(y0, y);
          y1 = MAX(y1, y);
        }
      }
    cairo_surface_destroy(s);
    AD_CHECK_MSG(x1 > x0, "%d px wide view: no message drawn", w);
    double cx = 0.5 * (x0 + x1 + 1), cy = 0.5 * (y0 + y1 + 1);
    AD_CHECK_MSG(fabs(cx - 0.5 * w) <= 3 && fabs(cy - 0.5 * h) <= 3,
                 "%d×%d view: the message's middle at (%.1f, %.1f)", w, h, cx, cy);
    gtk_widget_destroy(win);
  }
}

static void test_format(void)
{
  /* English shows ISO dates (the Italian catalogue gives %d/%m/%Y). */
  g_autofree char *a = ad_format_date("1958-03-12");
  AD_CHECK_MSG(g_strcmp0(a, "1958-03-12") == 0, "%s", a);
  g_autofree char *b = ad_format_date("1971-02-30");
  AD_CHECK(g_strcmp0(b, "1971-02-30") == 0); /* not a day: shown as given */
  g_autofree char *c = ad_format_date(NULL);
  AD_CHECK(g_strcmp0(c, "—") == 0);
  /* Age: 40 on the 40th birthday, 39 the day before. */
  g_autoptr(GDateTime) now = g_date_time_new_now_local();
  g_autoptr(GDateTime) born = g_date_time_add_years(now, -40);
  g_autoptr(GDateTime) born_late = g_date_time_add_days(born, 1);
  g_autofree char *iso40 = g_date_time_format(born, "%Y-%m-%d");
  g_autofree char *iso39 = g_date_time_format(born_late, "%Y-%m-%d");
  AD_CHECK_MSG(ad_age_years(iso40) == 40, "%s: %d", iso40, ad_age_years(iso40));
  AD_CHECK_MSG(ad_age_years(iso39) == 39, "%s: %d", iso39, ad_age_years(iso39));
  AD_CHECK(ad_age_years("garbage") == -1);
  /* The line under a patient's name: one sentence per sex, singular at 1. */
  g_autofree char *f48 = ad_format_patient_summary(AD_SEX_FEMALE, "1978-04-12", 48);
  AD_CHECK_MSG(g_strcmp0(f48, "Female · born 1978-04-12, 48 years old") == 0, "%s", f48);
  g_autofree char *m1 = ad_format_patient_summary(AD_SEX_MALE, "2025-01-02", 1);
  AD_CHECK_MSG(g_strcmp0(m1, "Male · born 2025-01-02, 1 year old") == 0, "%s", m1);
  g_autofree char *mx = ad_format_patient_summary(AD_SEX_MALE, "—", -1);
  AD_CHECK_MSG(g_strcmp0(mx, "Male · born —") == 0, "%s", mx);
  double v = 0;
  AD_CHECK(ad_parse_number(" 72,5 ", &v) && v == 72.5);
  AD_CHECK(ad_parse_number("1.68", &v) && v == 1.68);
  AD_CHECK(!ad_parse_number("72kg", &v) && !ad_parse_number("", &v) && !ad_parse_number("nan", &v));
}

/* ---- the patient dialog ------------------------------------------------- */

static void fill_valid(GtkWidget *d)
{
  set_entry(d, "Name", "Anna Bianchi");
  set_entry(d, "Birth date", "1971-05-20");
  set_combo(d, "Sex", "F");
  set_entry(d, "Body mass", "64.5");
  set_entry(d, "Height", "1.66");
}

static gboolean label_is(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && g_strcmp0(gtk_label_get_text(GTK_LABEL(w)), text) == 0;
}

static void test_dialog_fresh_form(void)
{
  AdPatientDialog *d = ad_patient_dialog_new(NULL, NULL);
  /* Nothing typed yet: Save waits, but no field shouts. */
  AD_CHECK(!ad_patient_dialog_is_valid(d));
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_NAME) == NULL);
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_MASS) == NULL);
  AD_CHECK_MSG(g_strcmp0(gtk_window_get_title(GTK_WINDOW(d)), "New Patient") == 0, "%s",
               gtk_window_get_title(GTK_WINDOW(d)));
  GtkWidget *save = gtk_dialog_get_widget_for_response(GTK_DIALOG(d), GTK_RESPONSE_ACCEPT);
  AD_CHECK(save && !gtk_widget_get_sensitive(save));
  /* ...and says why: the blank Sex choice has a quiet hint from the start,
   * and the insensitive Save button's tooltip names what is missing. */
  const char *sex = ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_SEX);
  AD_CHECK_MSG(sex && strstr(sex, "Choose the sex"), "sex hint: %s", sex ? sex : "(none)");
  /* Quiet: dimmed, not in the error colour (it showed in faded red). */
  GtkWidget *hint = sex ? ui_test_find(GTK_WIDGET(d), label_is, sex) : NULL;
  AD_CHECK(hint != NULL);
  if (hint) {
    GtkStyleContext *hc = gtk_widget_get_style_context(hint);
    AD_CHECK(gtk_style_context_has_class(hc, "dim-label"));
    AD_CHECK(!gtk_style_context_has_class(hc, "ad-field-error"));
  }
  g_autofree char *why = save ? gtk_widget_get_tooltip_text(save) : NULL;
  AD_CHECK_MSG(why && g_str_has_prefix(why, "Not ready to save: "), "save tooltip: %s",
               why ? why : "(none)");
  /* Once everything is valid, Save has no such tooltip and Sex no hint. */
  fill_valid(GTK_WIDGET(d));
  AD_CHECK(ad_patient_dialog_is_valid(d));
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_SEX) == NULL);
  g_autofree char *none = gtk_widget_get_tooltip_text(save);
  AD_CHECK_MSG(none == NULL, "tooltip of a valid form: %s", none);
  gtk_widget_destroy(GTK_WIDGET(d));
}

static void test_dialog_refuses_invalid_mass(void)
{
  AdPatientDialog *d = ad_patient_dialog_new(NULL, NULL);
  GtkWidget *w = GTK_WIDGET(d);
  gtk_widget_show(w);
  fill_valid(w);
  GtkWidget *save = gtk_dialog_get_widget_for_response(GTK_DIALOG(d), GTK_RESPONSE_ACCEPT);
  AD_CHECK(ad_patient_dialog_is_valid(d));
  AD_CHECK(gtk_widget_get_sensitive(save));

  set_entry(w, "Body mass", "500");
  AD_CHECK(!ad_patient_dialog_is_valid(d));
  AD_CHECK(!gtk_widget_get_sensitive(save));
  const char *msg = ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_MASS);
  /* UI.md: "Body mass must be between 20 and 250 kg". */
  AD_CHECK_MSG(msg && g_str_has_prefix(msg, "Body mass must be between 20 and 250 kg"), "%s",
               msg ? msg : "(none)");
  GtkWidget *mass = ui_test_find_by_name(w, "Body mass");
  AD_CHECK(mass && gtk_style_context_has_class(gtk_widget_get_style_context(mass), "error"));
  GtkWidget *line = msg ? ui_test_find(GTK_WIDGET(d), label_is, msg) : NULL;
  AD_CHECK(line && gtk_style_context_has_class(gtk_widget_get_style_context(line),
                                               "ad-field-error"));
  /* The other fields stay clean. */
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_NAME) == NULL);
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_HEIGHT) == NULL);

  /* The message sits right under the mass field. */
  ui_test_spin_for(0.3);
  GtkAllocation ma, la;
  gtk_widget_get_allocation(mass, &ma);
  GtkWidget *label = NULL;
  {
    GList *stack = g_list_prepend(NULL, w);
    while (stack && !label) {
      GtkWidget *x = stack->data;
      stack = g_list_delete_link(stack, stack);
      if (GTK_IS_LABEL(x) && g_strcmp0(gtk_label_get_text(GTK_LABEL(x)), msg) == 0)
        label = x;
      else if (GTK_IS_CONTAINER(x)) {
        GList *c = gtk_container_get_children(GTK_CONTAINER(x));
        stack = g_list_concat(c, stack);
      }
    }
    g_list_free(stack);
  }
  AD_CHECK(label != NULL && gtk_widget_get_visible(label));
  if (label) {
    int lx, ly, mx, my;
    gtk_widget_translate_coordinates(label, w, 0, 0, &lx, &ly);
    gtk_widget_translate_coordinates(mass, w, 0, 0, &mx, &my);
    gtk_widget_get_allocation(label, &la);
    AD_CHECK_MSG(ly >= my + ma.height && ly <= my + ma.height + 24, "label y %d, field %d+%d", ly,
                 my, ma.height);
    AD_CHECK_ABS(lx, mx, 1);
  }
  write_png(w, "dialog-invalid-mass.png");

  /* Not a number at all, then too light, then a decimal comma. */
  set_entry(w, "Body mass", "heavy");
  msg = ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_MASS);
  AD_CHECK(msg && strstr(msg, "number") != NULL);
  set_entry(w, "Body mass", "19.9");
  AD_CHECK(!ad_patient_dialog_is_valid(d));
  set_entry(w, "Body mass", "72,5");
  AD_CHECK(ad_patient_dialog_is_valid(d));
  AD_CHECK(gtk_widget_get_sensitive(save));
  g_autoptr(AdPatient) p = ad_patient_dialog_get_patient(d);
  AD_CHECK_ABS(p->mass_kg, 72.5, 1e-12);
  AD_CHECK_ABS(p->height_m, 1.66, 1e-12);
  AD_CHECK(g_strcmp0(p->name, "Anna Bianchi") == 0);
  AD_CHECK(p->sex == AD_SEX_FEMALE);
  gtk_widget_destroy(w);
}

static void test_dialog_other_fields(void)
{
  AdPatientDialog *d = ad_patient_dialog_new(NULL, NULL);
  GtkWidget *w = GTK_WIDGET(d);
  gtk_widget_show(w);
  fill_valid(w);
  AD_CHECK(ad_patient_dialog_is_valid(d));
  set_entry(w, "Height", "3.10");
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_HEIGHT) != NULL);
  set_entry(w, "Height", "1.66");
  set_entry(w, "Birth date", "2999-01-01");
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_BIRTH_DATE) != NULL);
  AD_CHECK(!ad_patient_dialog_is_valid(d));
  set_entry(w, "Birth date", "1971-02-30");
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_BIRTH_DATE) != NULL);
  set_entry(w, "Birth date", "1971-05-20");
  /* The calendar button opens on the typed date; a chosen day is written
   * back in the window's date format (ISO in English). */
  GtkWidget *cal_button = ui_test_find_by_name(w, "Choose the birth date");
  AD_CHECK(GTK_IS_MENU_BUTTON(cal_button));
  if (GTK_IS_MENU_BUTTON(cal_button)) {
    gtk_toggle_button_set_active(GTK_TOGGLE_BUTTON(cal_button), TRUE);
    GtkWidget *pop = GTK_WIDGET(gtk_menu_button_get_popover(GTK_MENU_BUTTON(cal_button)));
    GtkCalendar *cal = GTK_CALENDAR(gtk_bin_get_child(GTK_BIN(pop)));
    guint y, m, dd;
    gtk_calendar_get_date(cal, &y, &m, &dd);
    AD_CHECK(y == 1971 && m == 4 && dd == 20);
    gtk_calendar_select_month(cal, 1, 1969);
    gtk_calendar_select_day(cal, 28);
    g_signal_emit_by_name(cal, "day-selected-double-click");
    GtkWidget *birth = ui_test_find_by_name(w, "Birth date");
    AD_CHECK(g_strcmp0(gtk_entry_get_text(GTK_ENTRY(birth)), "1969-02-28") == 0);
    gtk_toggle_button_set_active(GTK_TOGGLE_BUTTON(cal_button), FALSE);
  }
  set_entry(w, "Name", "");
  AD_CHECK(ad_patient_dialog_get_field_error(d, AD_PATIENT_FIELD_NAME) != NULL);
  AD_CHECK(!ad_patient_dialog_is_valid(d));
  set_entry(w, "Name", "Anna Bianchi");
  AD_CHECK(ad_patient_dialog_is_valid(d));
  gtk_widget_destroy(w);

  /* Editing pre-fills every field and keeps the id. */
  g_autoptr(AdPatient) p = make_patient("Luca Verdi", "1980-01-31", 81.0, 1.79);
  p->id = 42;
  p->sex = AD_SEX_MALE;
  p->affected_side = AD_PATIENT_SIDE_LEFT;
  d = ad_patient_dialog_new(NULL, p);
  AD_CHECK(ad_patient_dialog_is_valid(d));
  AD_CHECK(g_strcmp0(gtk_window_get_title(GTK_WINDOW(d)), "Edit Patient") == 0);
  g_autoptr(AdPatient) q = ad_patient_dialog_get_patient(d);
  AD_CHECK(q->id == 42);
  AD_CHECK(g_strcmp0(q->name, "Luca Verdi") == 0 && g_strcmp0(q->birth_date, "1980-01-31") == 0);
  AD_CHECK(q->sex == AD_SEX_MALE && q->affected_side == AD_PATIENT_SIDE_LEFT);
  AD_CHECK_ABS(q->mass_kg, 81.0, 1e-12);
  AD_CHECK_ABS(q->height_m, 1.79, 1e-12);
  gtk_widget_destroy(GTK_WIDGET(d));
}

/* ---- the worker bar ------------------------------------------------------ */

typedef struct {
  gint release;  /* atomic: the test saw the progress */
  gint steps;    /* atomic: steps done by the job */
  gboolean done; /* callback ran */
  gpointer result;
  GError *error;
} JobState;

static gpointer counting_job(AdJob *job, gpointer data, GError **error)
{
  JobState *st = data;
  ad_job_set_progress(job, 0.5, "half way");
  /* Wait until the main thread has shown the progress (at most 5 s). */
  for (int i = 0; i < 5000 && !g_atomic_int_get(&st->release); i++)
    g_usleep(1000);
  /* release 1: finish after 21 steps; release 2: run until cancelled. */
  for (int i = 0; i < 2000; i++) {
    if (ad_job_is_cancelled(job))
      return ad_job_return_cancelled(error);
    g_atomic_int_inc(&st->steps);
    g_usleep(500);
    if (i >= 20 && g_atomic_int_get(&st->release) != 2)
      break;
  }
  int *r = g_new(int, 1);
  *r = g_atomic_int_get(&st->steps);
  return r;
}

static void job_finished(GObject *source, GAsyncResult *res, gpointer user_data)
{
  JobState *st = user_data;
  st->result = ad_worker_bar_finish(AD_WORKER_BAR(source), res, &st->error);
  st->done = TRUE;
}

static gboolean is_done(gpointer p)
{
  return ((JobState *)p)->done;
}

typedef struct {
  AdWorkerBar *bar;
  double target;
} FractionWait;

static gboolean fraction_reached(gpointer p)
{
  FractionWait *f = p;
  return ad_worker_bar_get_fraction(f->bar) >= f->target - 1e-9;
}

static gboolean count_tick(gpointer p)
{
  (*(int *)p)++;
  return G_SOURCE_CONTINUE;
}

static void test_worker_bar(void)
{
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  AdWorkerBar *bar = AD_WORKER_BAR(ad_worker_bar_new());
  gtk_container_add(GTK_CONTAINER(win), GTK_WIDGET(bar));
  gtk_widget_show_all(win);

  /* A job that finishes: progress shown, result delivered, bar hidden. */
  JobState st = {0};
  int ticks = 0;
  guint tick = g_timeout_add(10, count_tick, &ticks);
  AD_CHECK(ad_worker_bar_run(bar, "Counting", counting_job, &st, NULL, g_free, job_finished, &st));
  AD_CHECK(ad_worker_bar_is_busy(bar));
  AD_CHECK(gtk_revealer_get_reveal_child(GTK_REVEALER(bar)));
  /* One job at a time. */
  JobState other = {0};
  AD_CHECK(!ad_worker_bar_run(bar, "Other", counting_job, &other, NULL, g_free, job_finished,
                              &other));
  FractionWait fw = {bar, 0.5};
  ui_test_spin_until(fraction_reached, &fw, 5.0);
  AD_CHECK_ABS(ad_worker_bar_get_fraction(bar), 0.5, 1e-9);
  g_atomic_int_set(&st.release, 1);
  ui_test_spin_until(is_done, &st, 10.0);
  AD_CHECK(st.done && st.result != NULL && st.error == NULL);
  if (st.result)
    AD_CHECK(*(int *)st.result >= 21);
  g_free(st.result);
  AD_CHECK(!ad_worker_bar_is_busy(bar));
  AD_CHECK(!gtk_revealer_get_reveal_child(GTK_REVEALER(bar)));
  /* The main loop ran all along (the 10 ms timer kept ticking). */
  AD_CHECK_MSG(ticks >= 2, "%d ticks", ticks);

  /* A job that is cancelled: G_IO_ERROR_CANCELLED, and no result. */
  JobState c = {0};
  AD_CHECK(ad_worker_bar_run(bar, "Endless", counting_job, &c, NULL, g_free, job_finished, &c));
  g_atomic_int_set(&c.release, 2);
  ui_test_spin_for(0.05);
  ad_worker_bar_cancel(bar);
  ui_test_spin_until(is_done, &c, 10.0);
  AD_CHECK(c.done && c.result == NULL);
  AD_CHECK(g_error_matches(c.error, G_IO_ERROR, G_IO_ERROR_CANCELLED));
  AD_CHECK_MSG(g_atomic_int_get(&c.steps) < 2000, "the job ran to its end: %d steps",
               g_atomic_int_get(&c.steps));
  g_clear_error(&c.error);
  g_source_remove(tick);
  gtk_widget_destroy(win);
}

/* ---- the patient list ---------------------------------------------------- */

static const struct {
  const char *name, *birth;
} people[] = {
    {"Émile Zola", "1950-04-02"},
    {"José Muñoz", "1990-11-03"},
    {"Anna Bianchi", "1971-05-20"},
    {"Jörg Müller", "1962-08-15"},
    {"Zoë Lindqvist", "1985-01-09"},
};

static void test_patient_list(void)
{
  AdDb *db = new_store("list.db");
  AdPatientList *list = AD_PATIENT_LIST(ad_patient_list_new());
  g_object_ref_sink(list);
  ad_patient_list_set_db(list, db);
  AD_CHECK(g_strcmp0(ad_patient_list_get_state(list), "empty") == 0);
  AD_CHECK(ad_patient_list_get_n_rows(list) == 0);

  for (size_t i = 0; i < G_N_ELEMENTS(people); i++) {
    g_autoptr(AdPatient) p = make_patient(people[i].name, people[i].birth, 70.0, 1.70);
    g_autoptr(GError) error = NULL;
    AD_CHECK_MSG(ad_patient_add(db, p, &error) > 0, "%s", error ? error->message : "");
  }
  AD_CHECK(ad_patient_list_refresh(list, NULL));
  AD_CHECK(g_strcmp0(ad_patient_list_get_state(list), "list") == 0);
  AD_CHECK(ad_patient_list_get_n_rows(list) == G_N_ELEMENTS(people));

  /* By name (the default), accent-blind: Anna, Émile, Jörg, José, Zoë. */
  const char *by_name[] = {"Anna Bianchi", "Émile Zola", "Jörg Müller", "José Muñoz",
                           "Zoë Lindqvist"};
  for (guint i = 0; i < G_N_ELEMENTS(by_name); i++) {
    g_autofree char *n = ad_patient_list_get_row_name(list, i);
    AD_CHECK_MSG(g_strcmp0(n, by_name[i]) == 0, "row %u: %s, expected %s", i, n, by_name[i]);
  }
  /* By birth date, oldest first, then newest first. */
  const char *by_birth[] = {"Émile Zola", "Jörg Müller", "Anna Bianchi", "Zoë Lindqvist",
                            "José Muñoz"};
  ad_patient_list_set_sort(list, AD_PATIENT_SORT_BIRTH_DATE, FALSE);
  for (guint i = 0; i < G_N_ELEMENTS(by_birth); i++) {
    g_autofree char *n = ad_patient_list_get_row_name(list, i);
    AD_CHECK_MSG(g_strcmp0(n, by_birth[i]) == 0, "row %u: %s, expected %s", i, n, by_birth[i]);
  }
  ad_patient_list_set_sort(list, AD_PATIENT_SORT_BIRTH_DATE, TRUE);
  {
    g_autofree char *n = ad_patient_list_get_row_name(list, 0);
    AD_CHECK(g_strcmp0(n, "José Muñoz") == 0);
  }
  ad_patient_list_set_sort(list, AD_PATIENT_SORT_NAME, FALSE);

  /* Search ignores case and accents, over name words. */
  const struct {
    const char *text, *expect;
  } searches[] = {{"jose", "José Muñoz"}, {"MULLER", "Jörg Müller"}, {"emile", "Émile Zola"},
                  {"zoe lind", "Zoë Lindqvist"}, {"Muñoz", "José Muñoz"}};
  for (size_t i = 0; i < G_N_ELEMENTS(searches); i++) {
    ad_patient_list_set_search_text(list, searches[i].text);
    AD_CHECK_MSG(ad_patient_list_get_n_rows(list) == 1, "'%s': %u rows", searches[i].text,
                 ad_patient_list_get_n_rows(list));
    g_autofree char *n = ad_patient_list_get_row_name(list, 0);
    AD_CHECK_MSG(g_strcmp0(n, searches[i].expect) == 0, "'%s' found %s", searches[i].text, n);
  }
  ad_patient_list_set_search_text(list, "nobody here");
  AD_CHECK(ad_patient_list_get_n_rows(list) == 0);
  AD_CHECK(g_strcmp0(ad_patient_list_get_state(list), "no-results") == 0);
  ad_patient_list_set_search_text(list, "");
  AD_CHECK(ad_patient_list_get_n_rows(list) == G_N_ELEMENTS(people));

  ad_patient_list_set_db(list, NULL);
  g_object_unref(list);
  ad_db_close(db);
}

/* ---- the session workspace ------------------------------------------------ */

static void test_session_page(void)
{
  AdDb *db = new_store("session.db");
  g_autoptr(AdPatient) p = make_patient("Anna Bianchi", "1971-05-20", 64.5, 1.66);
  AD_CHECK(ad_patient_add(db, p, NULL) > 0);
  g_autoptr(AdSession) s = ad_session_new();
  s->patient_id = p->id;
  s->date = g_strdup("2024-03-01");
  s->goal = g_strdup("steering with the left arm");
  g_autoptr(GError) error = NULL;
  AD_CHECK_MSG(ad_session_add(db, s, &error) > 0, "%s", error ? error->message : "");

  AdSessionPage *page = AD_SESSION_PAGE(ad_session_page_new());
  g_object_ref_sink(page);
  AD_CHECK(ad_session_page_load(page, db, s->id, NULL));
  AD_CHECK(ad_session_page_get_session(page)->id == s->id);
  AD_CHECK(g_strcmp0(ad_session_page_get_patient(page)->name, "Anna Bianchi") == 0);
  const char *names[AD_N_STEPS] = {"Calibration", "Static trial", "Dynamic trials", "Analysis",
                                   "Report"};
  for (int i = 0; i < AD_N_STEPS; i++) {
    AD_CHECK(g_strcmp0(ad_session_step_name((AdSessionStep)i), names[i]) == 0);
    AD_CHECK(ad_session_page_get_step_state(page, (AdSessionStep)i) == AD_STEP_STATE_TODO);
    /* Every row can be found by a screen reader with its state. */
    g_autofree char *prefix = g_strdup_printf("%s: To do.", names[i]);
    GtkWidget *row = NULL;
    GList *stack = g_list_prepend(NULL, page);
    while (stack && !row) {
      GtkWidget *x = stack->data;
      stack = g_list_delete_link(stack, stack);
      const char *n = atk_object_get_name(gtk_widget_get_accessible(x));
      if (GTK_IS_LIST_BOX_ROW(x) && n && g_str_has_prefix(n, prefix))
        row = x;
      else if (GTK_IS_CONTAINER(x))
        stack = g_list_concat(gtk_container_get_children(GTK_CONTAINER(x)), stack);
    }
    g_list_free(stack);
    AD_CHECK_MSG(row != NULL, "no row '%s…'", prefix);
  }
  AD_CHECK(ad_session_page_get_current_step(page) == AD_STEP_CALIBRATION);
  ad_session_page_set_step_state(page, AD_STEP_CALIBRATION, AD_STEP_STATE_ATTENTION,
                                 "camera 2: 3D error 6.1 mm");
  AD_CHECK(ad_session_page_get_step_state(page, AD_STEP_CALIBRATION) == AD_STEP_STATE_ATTENTION);
  ad_session_page_show_step(page, AD_STEP_REPORT);
  AD_CHECK(ad_session_page_get_current_step(page) == AD_STEP_REPORT);
  GtkWidget *screen = gtk_label_new("the report screen");
  ad_session_page_set_step_widget(page, AD_STEP_REPORT, screen);
  AD_CHECK(ad_session_page_get_current_step(page) == AD_STEP_REPORT);

  /* The states follow what the store holds. Two cameras, camera 2 with a
   * 3D error of 6.1 mm (> 5 mm): the calibration needs attention and says
   * which camera and why. */
  gint64 cam[2];
  for (int i = 0; i < 2; i++) {
    g_autoptr(AdCamera) c = ad_camera_new();
    c->session_id = s->id;
    c->camera_index = i;
    cam[i] = ad_camera_add(db, c, &error);
    AD_CHECK_MSG(cam[i] > 0, "%s", error ? error->message : "");
    g_clear_error(&error);
  }
  const double err_mm[2][2] = {{1.2, 6.1}, {1.2, 1.8}};
  AdStepStatus st[AD_N_STEPS] = {{AD_STEP_STATE_TODO, NULL}};
  AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
  AD_CHECK(st[AD_STEP_CALIBRATION].state == AD_STEP_STATE_TODO);
  AD_CHECK(g_strcmp0(st[AD_STEP_CALIBRATION].reason, "No camera calibrated yet") == 0);
  for (int round = 0; round < 2; round++) {
    for (int i = 0; i < 2; i++) {
      g_autoptr(AdCalibration) k = ad_calibration_new();
      k->camera_id = cam[i];
      k->image_frame = -1;
      k->n_params = 11;
      for (int j = 0; j < 11; j++)
        k->dlt[j] = 1.0 + j;
      k->rms_residual_px = 0.4;
      k->error_3d_mm = err_mm[round][i];
      AD_CHECK_MSG(ad_calibration_add(db, k, &error) > 0, "%s", error ? error->message : "");
      g_clear_error(&error);
    }
    AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
    if (round == 0) {
      AD_CHECK(st[AD_STEP_CALIBRATION].state == AD_STEP_STATE_ATTENTION);
      AD_CHECK_MSG(g_strcmp0(st[AD_STEP_CALIBRATION].reason, "camera 2: 3D error 6.1 mm") == 0,
                   "%s", st[AD_STEP_CALIBRATION].reason);
    } else {
      /* Recalibrated: the latest calibration counts. */
      AD_CHECK(st[AD_STEP_CALIBRATION].state == AD_STEP_STATE_DONE);
      AD_CHECK_MSG(g_strcmp0(st[AD_STEP_CALIBRATION].reason,
                             "2 cameras, 3D error up to 1.80 mm") == 0,
                   "%s", st[AD_STEP_CALIBRATION].reason);
    }
  }
  AD_CHECK(st[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_TODO);
  AD_CHECK(st[AD_STEP_ANALYSIS].state == AD_STEP_STATE_TODO);
  /* A static and two dynamic trials, one of them analysed. */
  gint64 dyn[2] = {0, 0}, trial_ids[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++) {
    g_autoptr(AdTrial) t = ad_trial_new();
    t->session_id = s->id;
    t->kind = i == 0 ? AD_TRIAL_STATIC : AD_TRIAL_DYNAMIC;
    t->frame_rate_hz = 60.0;
    t->frame_count = 600;
    for (int c = 0; c < 2; c++) /* filmed: the digitiser has work to do */
      ad_trial_add_video(t, cam[c], c == 0 ? "/videos/cam1.mp4" : "/videos/cam2.mp4", NULL, 0);
    gint64 tid = ad_trial_add(db, t, &error);
    AD_CHECK_MSG(tid > 0, "%s", error ? error->message : "");
    g_clear_error(&error);
    trial_ids[i] = tid;
    if (i > 0)
      dyn[i - 1] = tid;
  }
  /* Videos only (no digitised point yet, as the demo's second session):
   * the trial steps are still to do and say why. */
  AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
  AD_CHECK(st[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_TODO);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_STATIC_TRIAL].reason, "Videos only: digitise it") == 0, "%s",
               st[AD_STEP_STATIC_TRIAL].reason);
  AD_CHECK(st[AD_STEP_DYNAMIC_TRIALS].state == AD_STEP_STATE_TODO);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_DYNAMIC_TRIALS].reason, "0 of 2 trials digitised") == 0, "%s",
               st[AD_STEP_DYNAMIC_TRIALS].reason);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_ANALYSIS].reason, "Needs the trials digitised") == 0, "%s",
               st[AD_STEP_ANALYSIS].reason);
  /* One point in camera 1 of the static trial and of the first dynamic
   * trial: 1 of 2 digitised, and the analysis can start. */
  for (int i = 0; i < 2; i++) {
    AdPoint pt = {.marker_index = 0, .frame = 0, .u_px = 320.0, .v_px = 240.0,
                  .source = AD_POINT_MANUAL};
    AD_CHECK_MSG(ad_points_set(db, trial_ids[i], cam[0], &pt, &error), "%s",
                 error ? error->message : "");
  }
  AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
  /* One click of 16 markers × 600 frames × 2 cameras is not a digitised
   * static trial: it needs attention and says how little is done (it said
   * "✓ Recorded"). The analysis cannot start yet: no static marker is in
   * two cameras, and the static trial's markers are averaged over the
   * frames where they are (core pose/static_trial.c), so it would fail
   * ("Ready to analyse" was said, and Analyse then failed). Partly
   * digitised trials still do not stop Analyse: the fills below. */
  AD_CHECK(st[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_ATTENTION);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_STATIC_TRIAL].reason, "Under 1 % of the positions digitised") == 0,
               "%s", st[AD_STEP_STATIC_TRIAL].reason);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_DYNAMIC_TRIALS].reason, "1 of 2 trials digitised") == 0, "%s",
               st[AD_STEP_DYNAMIC_TRIALS].reason);
  AD_CHECK_MSG(st[AD_STEP_ANALYSIS].state == AD_STEP_STATE_ATTENTION &&
                   g_str_has_prefix(st[AD_STEP_ANALYSIS].reason, "Static trial: place ") &&
                   g_str_has_suffix(st[AD_STEP_ANALYSIS].reason, " in two cameras first"),
               "%s", st[AD_STEP_ANALYSIS].reason);
  AD_CHECK(!ad_session_state_ready_to_analyse(db, s->id));
  /* look18's case: every static marker in both cameras but SHO; then SHO
   * in camera 1 only; then in both: only then is the session ready. */
  {
    g_autoptr(AdMarkerProtocol) proto =
        ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
    int sho = -1;
    for (guint i = 0; proto && i < proto->markers->len; i++)
      if (g_strcmp0(g_array_index(proto->markers, AdProtocolMarker, i).label, "SHO") == 0)
        sho = g_array_index(proto->markers, AdProtocolMarker, i).index;
    AD_CHECK(sho >= 0 && sho < 16);
    const char *want[3] = {"Static trial: place SHO in two cameras first",
                           "Static trial: place SHO in two cameras first", "Ready to analyse"};
    for (int step = 0; step < 3; step++) {
      g_autoptr(GArray) pts = g_array_new(FALSE, FALSE, sizeof(AdPoint));
      for (int m = 0; m < 16; m++)
        for (int f = 0; f < 5; f++) {
          AdPoint pt = {.marker_index = m, .frame = f, .u_px = 100.0 + m, .v_px = 100.0 + f,
                        .source = AD_POINT_MANUAL};
          if (m != sho || step > 0)
            g_array_append_val(pts, pt);
        }
      for (int c = 0; c < 2; c++) {
        g_autoptr(GArray) mine = g_array_new(FALSE, FALSE, sizeof(AdPoint));
        for (guint i = 0; i < pts->len; i++)
          if (g_array_index(pts, AdPoint, i).marker_index != sho || c == 0 || step == 2)
            g_array_append_val(mine, g_array_index(pts, AdPoint, i));
        AD_CHECK_MSG(ad_points_set_many(db, trial_ids[0], cam[c],
                                        (const AdPoint *)(void *)mine->data, mine->len, &error),
                     "%s", error ? error->message : "");
      }
      AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
      AD_CHECK_MSG(g_strcmp0(st[AD_STEP_ANALYSIS].reason, want[step]) == 0, "step %d: '%s'", step,
                   st[AD_STEP_ANALYSIS].reason);
      AD_CHECK_MSG((st[AD_STEP_ANALYSIS].state == AD_STEP_STATE_TODO) == (step == 2) &&
                       ad_session_state_ready_to_analyse(db, s->id) == (step == 2),
                   "step %d: state %d", step, st[AD_STEP_ANALYSIS].state);
    }
  }
  {
    AdPoint pt = {.marker_index = 0, .frame = 0, .u_px = 320.0, .v_px = 240.0,
                  .source = AD_POINT_MANUAL};
    AD_CHECK_MSG(ad_points_set(db, trial_ids[2], cam[0], &pt, &error), "%s",
                 error ? error->message : "");
  }
  /* Frames 0…k−1 of markers 0…n−1 in both cameras: the static trial (16
   * markers) at 50 % and 100 %, dynamic 1 (9 markers) in full, dynamic 2
   * at 89 % (under the 90 % bar) and then 90.2 %. */
  struct { int trial, markers, frames; const char *static_reason, *dyn_reason; } fills[] = {
      {0, 16, 300, "50 % of the positions digitised", "0 of 2 trials fully digitised"},
      {0, 16, 600, "Digitised", "0 of 2 trials fully digitised"},
      {1, 9, 600, "Digitised", "1 of 2 trials fully digitised"},
      {2, 9, 534, "Digitised", "1 of 2 trials fully digitised"},
      {2, 9, 541, "Digitised", "2 trials digitised"},
  };
  for (gsize k = 0; k < G_N_ELEMENTS(fills); k++) {
    g_autoptr(GArray) pts = g_array_new(FALSE, FALSE, sizeof(AdPoint));
    for (int m = 0; m < fills[k].markers; m++)
      for (int f = 0; f < fills[k].frames; f++) {
        AdPoint pt = {.marker_index = m, .frame = f, .u_px = 100.0 + m, .v_px = 100.0 + f % 300,
                      .source = AD_POINT_TRACKED};
        g_array_append_val(pts, pt);
      }
    for (int c = 0; c < 2; c++)
      AD_CHECK_MSG(ad_points_set_many(db, trial_ids[fills[k].trial], cam[c],
                                      (const AdPoint *)(void *)pts->data, pts->len, &error),
                   "%s", error ? error->message : "");
    AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
    gboolean full = g_str_has_prefix(fills[k].static_reason, "Digitised");
    AD_CHECK_MSG(st[AD_STEP_STATIC_TRIAL].state ==
                         (full ? AD_STEP_STATE_DONE : AD_STEP_STATE_ATTENTION) &&
                     g_strcmp0(st[AD_STEP_STATIC_TRIAL].reason, fills[k].static_reason) == 0,
                 "fill %zu: static trial '%s', want '%s'", k, st[AD_STEP_STATIC_TRIAL].reason,
                 fills[k].static_reason);
    AD_CHECK_MSG(g_strcmp0(st[AD_STEP_DYNAMIC_TRIALS].reason, fills[k].dyn_reason) == 0,
                 "fill %zu: dynamic trials '%s', want '%s'", k, st[AD_STEP_DYNAMIC_TRIALS].reason,
                 fills[k].dyn_reason);
    /* Partly digitised trials need attention but do not stop Analyse (the
     * header bar's button stayed insensitive beside "Ready to analyse"). */
    AD_CHECK_MSG(ad_session_state_can_analyse(st[AD_STEP_CALIBRATION].state,
                                              st[AD_STEP_STATIC_TRIAL].state,
                                              st[AD_STEP_DYNAMIC_TRIALS].state),
                 "fill %zu: Analyse not possible", k);
  }
  AD_CHECK(!ad_session_state_can_analyse(AD_STEP_STATE_ATTENTION, AD_STEP_STATE_DONE,
                                         AD_STEP_STATE_DONE));
  AD_CHECK(!ad_session_state_can_analyse(AD_STEP_STATE_DONE, AD_STEP_STATE_TODO,
                                         AD_STEP_STATE_ATTENTION));
  AD_CHECK(!ad_session_state_can_analyse(AD_STEP_STATE_DONE, AD_STEP_STATE_ATTENTION,
                                         AD_STEP_STATE_TODO));
  {
    g_autoptr(AdAnalysisRecord) a = ad_analysis_record_new();
    a->trial_id = dyn[0];
    a->parameters = g_strdup("cutoff_hz=15");
    a->engine_version = g_strdup("test");
    AD_CHECK_MSG(ad_analysis_add(db, a, &error) > 0, "%s", error ? error->message : "");
    g_clear_error(&error);
  }
  AD_CHECK(ad_session_state_compute(db, s->id, st, NULL));
  AD_CHECK(st[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_DONE);
  AD_CHECK(st[AD_STEP_DYNAMIC_TRIALS].state == AD_STEP_STATE_DONE);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_DYNAMIC_TRIALS].reason, "2 trials digitised") == 0, "%s",
               st[AD_STEP_DYNAMIC_TRIALS].reason);
  AD_CHECK(st[AD_STEP_ANALYSIS].state == AD_STEP_STATE_TODO);
  AD_CHECK_MSG(g_strcmp0(st[AD_STEP_ANALYSIS].reason, "1 of 2 trials analysed") == 0, "%s",
               st[AD_STEP_ANALYSIS].reason);
  AD_CHECK(st[AD_STEP_REPORT].state == AD_STEP_STATE_TODO);
  /* The page shows the first step not done: the analysis. */
  AD_CHECK(ad_session_page_load(page, db, s->id, NULL));
  AD_CHECK(ad_session_page_get_step_state(page, AD_STEP_CALIBRATION) == AD_STEP_STATE_DONE);
  AD_CHECK(ad_session_page_get_current_step(page) == AD_STEP_ANALYSIS);

  /* A session whose trials have neither videos nor imported 3D markers
   * (made with `armdyn-cli trial add` and nothing else): nothing is
   * digitised, so the steps are still to do and say why (they said
   * "✓ Digitised" and "✓ 1 trial digitised"). */
  g_autoptr(AdSession) s2 = ad_session_new();
  s2->patient_id = p->id;
  s2->date = g_strdup("2024-04-01");
  AD_CHECK_MSG(ad_session_add(db, s2, &error) > 0, "%s", error ? error->message : "");
  for (int i = 0; i < 3; i++) {
    g_autoptr(AdTrial) t = ad_trial_new();
    t->session_id = s2->id;
    t->kind = i == 0 ? AD_TRIAL_STATIC : AD_TRIAL_DYNAMIC;
    t->frame_rate_hz = 60.0;
    t->frame_count = 600;
    AD_CHECK_MSG(ad_trial_add(db, t, &error) > 0, "%s", error ? error->message : "");
    g_clear_error(&error);
  }
  AD_CHECK(ad_session_state_compute(db, s2->id, st, NULL));
  AD_CHECK_MSG(st[AD_STEP_STATIC_TRIAL].state == AD_STEP_STATE_TODO &&
                   g_strcmp0(st[AD_STEP_STATIC_TRIAL].reason, "No videos or 3D markers yet") == 0,
               "empty static trial: '%s'", st[AD_STEP_STATIC_TRIAL].reason);
  AD_CHECK_MSG(st[AD_STEP_DYNAMIC_TRIALS].state == AD_STEP_STATE_TODO &&
                   g_strcmp0(st[AD_STEP_DYNAMIC_TRIALS].reason,
                             "2 trials have no videos or 3D markers") == 0,
               "empty dynamic trials: '%s'", st[AD_STEP_DYNAMIC_TRIALS].reason);
  AD_CHECK(!ad_session_state_can_analyse(AD_STEP_STATE_DONE, st[AD_STEP_STATIC_TRIAL].state,
                                         st[AD_STEP_DYNAMIC_TRIALS].state));
  ad_step_status_clear(st);
  g_object_unref(page);
  ad_db_close(db);
}

/* ---- the window, through the application ----------------------------------- */

typedef struct {
  AdWindow *win;
  const char *level;
} LevelWait;

static gboolean level_reached(gpointer p)
{
  LevelWait *w = p;
  return g_strcmp0(ad_window_get_level(w->win), w->level) == 0 &&
         !ad_worker_bar_is_busy(ad_window_get_worker_bar(w->win));
}

/* The last visible message dialog (error or confirmation), or NULL; their
 * number in `*n` when `n` is not NULL. */
static GtkWidget *visible_message_dialog(int *n)
{
  GtkWidget *found = NULL;
  int count = 0;
  GList *tops = gtk_window_list_toplevels();
  for (GList *l = tops; l; l = l->next)
    if (GTK_IS_MESSAGE_DIALOG(l->data) && gtk_widget_get_visible(l->data)) {
      found = l->data;
      count++;
    }
  g_list_free(tops);
  if (n)
    *n = count;
  return found;
}

static gboolean worker_idle(gpointer p)
{
  return !ad_worker_bar_is_busy(ad_window_get_worker_bar(p));
}

static GtkWidget *visible_session_dialog(void)
{
  return ui_test_visible_toplevel(AD_TYPE_SESSION_DIALOG);
}

/* Session editing in the window (issue 12): Edit Session… (Ctrl+E at this
 * level) opens the form filled in; what is saved is what was typed, and
 * the recommendations, which the form does not show, stay as they were. */
static void edit_session_in_window(AdWindow *win, gint64 session_id)
{
  AdDb *db = ad_window_get_db(win);
  g_autoptr(AdSession) before = ad_session_get(db, session_id, NULL);
  AD_CHECK(before != NULL);
  if (!before)
    return;
  g_free(before->recommendations);
  before->recommendations = g_strdup("Power steering; spinner knob on the left.");
  AD_CHECK(ad_session_update(db, before, NULL));
  AD_CHECK(g_action_group_get_action_enabled(G_ACTION_GROUP(win), "edit-session"));
  AD_CHECK(!g_action_group_get_action_enabled(G_ACTION_GROUP(win), "edit-patient"));
  g_auto(GStrv) acts = gtk_application_get_actions_for_accel(
      gtk_window_get_application(GTK_WINDOW(win)), "<Primary>e");
  AD_CHECK(acts && g_strv_contains((const char *const *)acts, "win.edit-session"));
  g_action_group_activate_action(G_ACTION_GROUP(win), "edit-session", NULL);
  GtkWidget *d = visible_session_dialog();
  AD_CHECK_MSG(d != NULL, "no Edit Session dialog");
  if (!d)
    return;
  AD_CHECK(g_strcmp0(gtk_window_get_title(GTK_WINDOW(d)), "Edit Session") == 0);
  GtkWidget *date = ui_test_find_by_name(d, "Session date");
  AD_CHECK(GTK_IS_ENTRY(date) && g_strcmp0(gtk_entry_get_text(GTK_ENTRY(date)), before->date) == 0);
  set_entry(d, "Goal", "steering with the left arm");
  set_entry(d, "Vehicle", "Fiat Doblò, automatic");
  set_entry(d, "Session date", "2024-03-02");
  GtkWidget *notes = ui_test_find_by_name(d, "Session notes");
  AD_CHECK(GTK_IS_TEXT_VIEW(notes));
  if (GTK_IS_TEXT_VIEW(notes))
    gtk_text_buffer_set_text(gtk_text_view_get_buffer(GTK_TEXT_VIEW(notes)),
                             "Tired after the second trial.\nRetest in 3 months.", -1);
  AD_CHECK(ad_session_dialog_is_valid(AD_SESSION_DIALOG(d)));
  /* A date in the future is refused inline, as in the New Session form. */
  set_entry(d, "Session date", "2999-01-01");
  AD_CHECK(!ad_session_dialog_is_valid(AD_SESSION_DIALOG(d)));
  set_entry(d, "Session date", "2024-03-02");
  gtk_dialog_response(GTK_DIALOG(d), GTK_RESPONSE_ACCEPT);
  ui_test_spin_for(0.1);
  AD_CHECK(visible_session_dialog() == NULL);
  g_autoptr(AdSession) after = ad_session_get(db, session_id, NULL);
  AD_CHECK(after && g_strcmp0(after->goal, "steering with the left arm") == 0 &&
           g_strcmp0(after->vehicle, "Fiat Doblò, automatic") == 0 &&
           g_strcmp0(after->date, "2024-03-02") == 0 &&
           g_strcmp0(after->notes, "Tired after the second trial.\nRetest in 3 months.") == 0 &&
           g_strcmp0(after->recommendations, before->recommendations) == 0 &&
           after->patient_id == before->patient_id);
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "session") == 0);
  const char *sub = gtk_header_bar_get_subtitle(GTK_HEADER_BAR(gtk_window_get_titlebar(GTK_WINDOW(win))));
  g_autofree char *shown = ad_format_date("2024-03-02");
  AD_CHECK_MSG(sub && strstr(sub, shown), "subtitle after the edit: %s", sub ? sub : "");
  /* The rest of the test knows the session by its first date. */
  g_free(after->date);
  after->date = g_strdup(before->date);
  AD_CHECK(ad_session_update(db, after, NULL));
}

/* The New Session form proposes the technician of the last session
 * created, not the login name (look3: "root" + typing = "rootL. Bianchi"),
 * and selects it when the field takes the focus, so that typing replaces
 * it. Nothing proposed on a fresh install. */
static void send_char(GtkWidget *w, guint keyval, const char *text)
{
  GdkEvent *key = gdk_event_new(GDK_KEY_PRESS);
  key->key.window = g_object_ref(gtk_widget_get_window(w));
  key->key.keyval = keyval;
  key->key.string = g_strdup(text);
  key->key.length = (gint)strlen(text);
  gdk_event_set_device(key, gdk_seat_get_keyboard(gdk_display_get_default_seat(
                                gtk_widget_get_display(w))));
  gtk_widget_event(w, key);
  gdk_event_free(key);
}

static void focus_in(GtkWidget *w)
{
  gtk_widget_grab_focus(w);
  GdkEvent *fe = gdk_event_new(GDK_FOCUS_CHANGE);
  fe->focus_change.type = GDK_FOCUS_CHANGE;
  fe->focus_change.in = TRUE;
  fe->focus_change.window = g_object_ref(gtk_widget_get_window(w));
  gtk_widget_send_focus_change(w, fe);
  gdk_event_free(fe);
}

static void new_session_in_window(AdWindow *win, gint64 patient_id, GSettings *settings)
{
  AdDb *db = ad_window_get_db(win);
  for (int round = 0; round < 2; round++) {
    g_action_group_activate_action(G_ACTION_GROUP(win), "new-session", NULL);
    GtkWidget *d = visible_session_dialog();
    AD_CHECK_MSG(d != NULL, "no New Session dialog (round %d)", round);
    if (!d)
      return;
    GtkWidget *tech = ui_test_find_by_name(d, "Technician");
    AD_CHECK(GTK_IS_ENTRY(tech));
    if (!GTK_IS_ENTRY(tech))
      return;
    ui_test_spin_for(0.1);
    /* The patient's car and workshop as in the latest session (they were
     * empty: typed again for every session). */
    g_autoptr(GPtrArray) earlier = ad_session_list(db, patient_id, NULL);
    const AdSession *latest = earlier && earlier->len ? earlier->pdata[0] : NULL;
    AD_CHECK(latest && latest->vehicle && *latest->vehicle);
    GtkWidget *car = ui_test_find_by_name(d, "Vehicle");
    AD_CHECK_MSG(GTK_IS_ENTRY(car) && latest &&
                     g_strcmp0(gtk_entry_get_text(GTK_ENTRY(car)), latest->vehicle) == 0,
                 "round %d: vehicle '%s', the latest session's '%s'", round,
                 GTK_IS_ENTRY(car) ? gtk_entry_get_text(GTK_ENTRY(car)) : "?",
                 latest ? latest->vehicle : "?");
    g_autofree char *pref_ws = g_settings_get_string(settings, AD_SETTINGS_WORKSHOP_NAME);
    const char *want_ws = pref_ws && *pref_ws ? pref_ws : latest ? latest->workshop : NULL;
    GtkWidget *ws = ui_test_find_by_name(d, "Workshop");
    AD_CHECK_MSG(GTK_IS_ENTRY(ws) && g_strcmp0(gtk_entry_get_text(GTK_ENTRY(ws)),
                                               want_ws ? want_ws : "") == 0,
                 "round %d: workshop '%s', want '%s'", round,
                 GTK_IS_ENTRY(ws) ? gtk_entry_get_text(GTK_ENTRY(ws)) : "?", want_ws ? want_ws : "");
    const char *shown = gtk_entry_get_text(GTK_ENTRY(tech));
    if (round == 0) {
      /* Fresh settings: nothing proposed, whatever the login's name. */
      AD_CHECK_MSG(*shown == '\0', "technician prefilled with '%s'", shown);
      gtk_entry_set_text(GTK_ENTRY(tech), "L. Bianchi");
      set_entry(d, "Goal", "technician prefill check");
      AD_CHECK(ad_session_dialog_is_valid(AD_SESSION_DIALOG(d)));
      gtk_dialog_response(GTK_DIALOG(d), GTK_RESPONSE_ACCEPT);
      ui_test_spin_for(0.1);
      AD_CHECK(visible_session_dialog() == NULL);
      g_autofree char *last = g_settings_get_string(settings, AD_SETTINGS_LAST_TECHNICIAN);
      AD_CHECK_MSG(g_strcmp0(last, "L. Bianchi") == 0, "last technician '%s'", last);
      /* The session made for the check goes: the test counts them later. */
      g_autoptr(GPtrArray) all = ad_session_list(db, patient_id, NULL);
      for (guint i = 0; all && i < all->len; i++) {
        AdSession *s = all->pdata[i];
        if (g_strcmp0(s->goal, "technician prefill check") == 0) {
          AD_CHECK(g_strcmp0(s->technician, "L. Bianchi") == 0);
          AD_CHECK(ad_session_delete(db, s->id, NULL));
        }
      }
      AD_CHECK(ad_window_show_patient(win, patient_id));
    } else {
      AD_CHECK_MSG(g_strcmp0(shown, "L. Bianchi") == 0, "technician prefilled with '%s'", shown);
      /* A mouse click in the field (the review's case): the click places
       * the cursor after focus-in, the selection must survive it. */
      gtk_window_present(GTK_WINDOW(d));
      ui_test_spin_for(0.2);
      int cx = 0, cy = 0;
      gtk_widget_translate_coordinates(tech, d, 12, gtk_widget_get_allocated_height(tech) / 2, &cx,
                                       &cy);
      GdkWindow *dw = gtk_widget_get_window(d);
      gboolean clicked = gdk_test_simulate_button(dw, cx, cy, 1, 0, GDK_BUTTON_PRESS) &&
                         gdk_test_simulate_button(dw, cx, cy, 1, 0, GDK_BUTTON_RELEASE);
      ui_test_spin_for(0.3);
      int ca = -1, cb = -1;
      gboolean csel = gtk_editable_get_selection_bounds(GTK_EDITABLE(tech), &ca, &cb);
      if (clicked) /* XTest present (Xvfb has it) */
        AD_CHECK_MSG(gtk_widget_has_focus(tech) && csel && ca == 0 &&
                         cb == (int)g_utf8_strlen("L. Bianchi", -1),
                     "after a click: focus %d, selection %d..%d", gtk_widget_has_focus(tech), ca,
                     cb);
      else
        printf("note: no XTest, the click in the Technician field is not checked\n");
      focus_in(tech);
      ui_test_spin_for(0.1);
      int a = -1, b = -1;
      gboolean sel = gtk_editable_get_selection_bounds(GTK_EDITABLE(tech), &a, &b);
      AD_CHECK_MSG(sel && a == 0 && b == (int)g_utf8_strlen("L. Bianchi", -1),
                   "selection %d..%d on focus", a, b);
      send_char(tech, GDK_KEY_M, "M");
      AD_CHECK_MSG(g_strcmp0(gtk_entry_get_text(GTK_ENTRY(tech)), "M") == 0,
                   "typing gave '%s'", gtk_entry_get_text(GTK_ENTRY(tech)));
      gtk_widget_destroy(d);
    }
  }
}

static void test_window(void)
{
  AdApplication *app = ad_application_new();
  AD_CHECK(app != NULL);
  if (!app)
    return;
  g_application_set_flags(G_APPLICATION(app),
                          G_APPLICATION_HANDLES_OPEN | G_APPLICATION_NON_UNIQUE);
  AD_CHECK(g_application_register(G_APPLICATION(app), NULL, NULL));

  /* Accelerators of UI.md. */
  g_auto(GStrv) acc = gtk_application_get_accels_for_action(GTK_APPLICATION(app),
                                                            "win.new-patient");
  AD_CHECK(acc && acc[0] && g_strcmp0(acc[0], "<Primary>n") == 0);
  g_auto(GStrv) back = gtk_application_get_accels_for_action(GTK_APPLICATION(app), "win.go-back");
  AD_CHECK(back && back[0] && g_strcmp0(back[0], "<Alt>Left") == 0);
  g_auto(GStrv) search = gtk_application_get_accels_for_action(GTK_APPLICATION(app), "win.search");
  AD_CHECK(search && search[0] && g_strcmp0(search[0], "<Primary>f") == 0);

  AdWindow *win = ad_window_new(app);
  gtk_widget_show(GTK_WIDGET(win));
  AD_CHECK(g_action_group_has_action(G_ACTION_GROUP(win), "show-help-overlay"));
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "welcome") == 0);
  AD_CHECK(!g_action_group_get_action_enabled(G_ACTION_GROUP(win), "new-patient"));
  AD_CHECK(!gtk_widget_get_visible(GTK_WIDGET(ad_window_get_worker_bar(win))) ||
           !gtk_revealer_get_reveal_child(GTK_REVEALER(ad_window_get_worker_bar(win))));

  /* A file that is not a database, opened with nothing else open: an
   * error dialog says why (issue 6), the file is not taken, no crash. */
  g_autofree char *foreign = g_build_filename(tmp_dir, "foreign.db", NULL);
  AD_CHECK(g_file_set_contents(foreign, "Patient list exported from another program\n"
                               "Rossi;Mario;1950-01-01\n", -1, NULL));
  {
    g_autoptr(GFile) ffile = g_file_new_for_path(foreign);
    /* The welcome page's buttons are insensitive while a file is opened
     * (or the demo made) under the worker bar, and come back after. */
    GtkWidget *demo_button =
        ui_test_find_typed(GTK_WIDGET(win), GTK_TYPE_BUTTON, "Open the Demo Database");
    AD_CHECK(demo_button && gtk_widget_is_sensitive(demo_button));
    ad_window_open_file(win, ffile);
    AD_CHECK_MSG(demo_button && !gtk_widget_is_sensitive(demo_button),
                 "the welcome page's buttons are offered while the file is opened");
    ui_test_spin_for(0.1);
    ui_test_spin_until(worker_idle, win, 10.0);
    AD_CHECK(demo_button && gtk_widget_is_sensitive(demo_button));
    AD_CHECK(g_strcmp0(ad_window_get_level(win), "welcome") == 0);
    AD_CHECK(ad_window_get_db(win) == NULL);
    int n_dialogs = 0;
    GtkWidget *dialog = visible_message_dialog(&n_dialogs);
    AD_CHECK_MSG(n_dialogs == 1, "%d message dialogs", n_dialogs);
    if (dialog)
      gtk_widget_destroy(dialog);
  }

  /* A file that opens (the quick check passes) but whose full check,
   * run in the background once the list is shown, finds a dangling
   * reference: the window says so and closes the file. */
  g_autofree char *dangling = g_build_filename(tmp_dir, "dangling.db", NULL);
  {
    g_autoptr(AdDb) db = ad_db_open(dangling, AD_DB_OPEN_CREATE, NULL);
    g_autoptr(AdPatient) p = make_patient("Dino Dangling", "1960-01-01", 70.0, 1.70);
    AD_CHECK(db && ad_patient_add(db, p, NULL) > 0);
  }
  {
    sqlite3 *c = NULL;
    AD_CHECK(sqlite3_open(dangling, &c) == SQLITE_OK);
    AD_CHECK(sqlite3_exec(c,
        "PRAGMA foreign_keys = OFF;"
        "INSERT INTO sessions (patient_id, session_date, created_at, updated_at)"
        " VALUES (999, '2024-01-01', '2024-01-01T00:00:00Z', '2024-01-01T00:00:00Z');",
        NULL, NULL, NULL) == SQLITE_OK);
    sqlite3_close(c);
  }
  {
    g_autoptr(GFile) dfile = g_file_new_for_path(dangling);
    ad_window_open_file(win, dfile);
    ui_test_spin_for(0.1);
    ui_test_spin_until(worker_idle, win, 10.0);
    ui_test_spin_for(0.1);
    ui_test_spin_until(worker_idle, win, 10.0);
    int n_dialogs = 0;
    GtkWidget *dialog = visible_message_dialog(&n_dialogs);
    AD_CHECK_MSG(n_dialogs == 1, "%d message dialogs after the background check", n_dialogs);
    AD_CHECK_MSG(ad_window_get_db(win) == NULL, "a file with problems stays open");
    if (dialog) {
      g_autofree char *secondary = NULL;
      g_object_get(dialog, "secondary-text", &secondary, NULL);
      AD_CHECK_MSG(secondary && strstr(secondary, dangling) && strstr(secondary, "closed"),
                   "%s", secondary ? secondary : "(none)");
      gtk_widget_destroy(dialog);
    }
  }

  /* A store with one patient and a session, opened as a file. */
  g_autofree char *path = g_build_filename(tmp_dir, "window.db", NULL);
  {
    g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
    g_autoptr(AdPatient) p = make_patient("Anna Bianchi", "1971-05-20", 64.5, 1.66);
    AD_CHECK(db && ad_patient_add(db, p, NULL) > 0);
    g_autoptr(AdSession) s = ad_session_new();
    s->patient_id = p->id;
    s->date = g_strdup("2024-03-01");
    AD_CHECK(ad_session_add(db, s, NULL) > 0);
    g_autoptr(AdSession) s2 = ad_session_new();
    s2->patient_id = p->id;
    s2->date = g_strdup("2024-05-02");
    AD_CHECK(ad_session_add(db, s2, NULL) > 0);
  }
  g_autoptr(GFile) file = g_file_new_for_path(path);
  ad_window_open_file(win, file);
  LevelWait lw = {win, "patients"};
  ui_test_spin_until(level_reached, &lw, 10.0);
  AD_CHECK_MSG(g_strcmp0(ad_window_get_level(win), "patients") == 0, "level %s",
               ad_window_get_level(win));
  AD_CHECK(ad_window_get_db(win) != NULL);
  AD_CHECK(g_action_group_get_action_enabled(G_ACTION_GROUP(win), "new-patient"));
  AD_CHECK(ad_patient_list_get_n_rows(ad_window_get_patient_list(win)) == 1);
  AD_CHECK(g_strcmp0(gtk_window_get_title(GTK_WINDOW(win)), "Patients") == 0);
  /* The list's columns scroll instead of widening the window: the window
   * fits half of a 1366 px laptop screen (GNOME side-by-side tiling). */
  {
    int min_w = 0, nat_w = 0;
    gtk_widget_get_preferred_width(GTK_WIDGET(win), &min_w, &nat_w);
    AD_CHECK_MSG(min_w <= 683, "the patients window is at least %d px wide", min_w);
  }
  /* The file is now the most recent database. */
  GSettings *settings = ad_application_get_settings(app);
  g_auto(GStrv) recent = g_settings_get_strv(settings, AD_SETTINGS_RECENT_DATABASES);
  AD_CHECK(recent[0] && g_strcmp0(recent[0], path) == 0);
  AD_CHECK(!g_settings_get_boolean(settings, AD_SETTINGS_FIRST_RUN));
  ui_test_spin_for(0.3);
  write_png(GTK_WIDGET(win), "window-patients.png");

  /* Check Database runs in the worker and reports in a notification. */
  g_action_group_activate_action(G_ACTION_GROUP(win), "check-database", NULL);
  AD_CHECK(ad_worker_bar_is_busy(ad_window_get_worker_bar(win)));
  ui_test_spin_until(level_reached, &lw, 10.0);
  AD_CHECK_MSG(g_strcmp0(ad_window_get_notification(win), "Database checked: no problem found") ==
                   0,
               "%s", ad_window_get_notification(win));

  /* Down the levels and back up with the actions. */
  gint64 id = ad_patient_list_get_row_id(ad_window_get_patient_list(win), 0);
  AD_CHECK(ad_window_show_patient(win, id));
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "patient") == 0);
  AD_CHECK(g_strcmp0(gtk_window_get_title(GTK_WINDOW(win)), "Anna Bianchi") == 0);
  AD_CHECK(g_action_group_get_action_enabled(G_ACTION_GROUP(win), "delete-patient"));
  g_autoptr(GPtrArray) sessions = ad_session_list(ad_window_get_db(win), id, NULL);
  AD_CHECK(sessions && sessions->len == 2);
  AD_CHECK(ad_window_show_session(win, ((AdSession *)sessions->pdata[0])->id));
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "session") == 0);
  AD_CHECK(!g_action_group_get_action_enabled(G_ACTION_GROUP(win), "analyse"));
  ui_test_spin_for(0.3);
  write_png(GTK_WIDGET(win), "window-session.png");
  edit_session_in_window(win, ((AdSession *)sessions->pdata[0])->id);
  g_action_group_activate_action(G_ACTION_GROUP(win), "go-back", NULL);
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "patient") == 0);
  new_session_in_window(win, id, ad_application_get_settings(app));
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "patient") == 0);
  g_action_group_activate_action(G_ACTION_GROUP(win), "go-back", NULL);
  AD_CHECK(g_strcmp0(ad_window_get_level(win), "patients") == 0);
  AD_CHECK(!g_action_group_get_action_enabled(G_ACTION_GROUP(win), "go-back"));
  /* Back on the list, the keyboard is on the patient just left (Enter
   * opens it again, arrows move on), not lost. */
  AD_CHECK_MSG(ad_patient_list_get_cursor_id(ad_window_get_patient_list(win)) == id,
               "cursor on %" G_GINT64_FORMAT ", not %" G_GINT64_FORMAT,
               ad_patient_list_get_cursor_id(ad_window_get_patient_list(win)), id);

  /* Preferences write GSettings through their widgets. */
  AdPreferences *prefs = ad_preferences_new(GTK_WINDOW(win), settings);
  GtkWidget *cut = ui_test_find_by_name(GTK_WIDGET(prefs), "Default cut-off frequency in hertz");
  AD_CHECK(GTK_IS_SPIN_BUTTON(cut));
  if (GTK_IS_SPIN_BUTTON(cut)) {
    AD_CHECK_ABS(gtk_spin_button_get_value(GTK_SPIN_BUTTON(cut)), 15.0, 1e-12);
    gtk_spin_button_set_value(GTK_SPIN_BUTTON(cut), 10.0);
    AD_CHECK_ABS(g_settings_get_double(settings, AD_SETTINGS_CUTOFF_HZ), 10.0, 1e-12);
  }
  gtk_widget_destroy(GTK_WIDGET(prefs));

  /* A session's delete button asks first; Cancel keeps it, Delete removes
   * it and the page lists the one left. */
  for (int attempt = 0; attempt < 2; attempt++) {
    AD_CHECK(ad_window_show_patient(win, id));
    GtkWidget *del = ui_test_find_by_name(GTK_WIDGET(win), "Delete the session of 2024-05-02");
    AD_CHECK(GTK_IS_BUTTON(del));
    if (!GTK_IS_BUTTON(del))
      break;
    gtk_button_clicked(GTK_BUTTON(del));
    GtkWidget *confirm = visible_message_dialog(NULL);
    AD_CHECK(confirm != NULL);
    if (!confirm)
      break;
    g_autofree char *primary = NULL, *secondary = NULL;
    g_object_get(confirm, "text", &primary, "secondary-text", &secondary, NULL);
    AD_CHECK_MSG(g_strcmp0(primary, "Delete the session of 2024-05-02?") == 0, "%s", primary);
    AD_CHECK_MSG(g_strcmp0(secondary, "The session holds nothing yet. This cannot be undone.") ==
                     0,
                 "%s", secondary);
    gtk_dialog_response(GTK_DIALOG(confirm), attempt == 0 ? GTK_RESPONSE_CANCEL
                                                          : GTK_RESPONSE_ACCEPT);
    g_autoptr(GPtrArray) left = ad_session_list(ad_window_get_db(win), id, NULL);
    AD_CHECK(left && left->len == (attempt == 0 ? 2u : 1u));
  }
  AD_CHECK(g_strcmp0(gtk_window_get_title(GTK_WINDOW(win)), "Anna Bianchi") == 0);

  /* Delete asks first and names what goes with the patient (1 session);
   * Cancel keeps everything, Delete removes the patient and its session. */
  for (int attempt = 0; attempt < 2; attempt++) {
    AD_CHECK(ad_window_show_patient(win, id));
    g_action_group_activate_action(G_ACTION_GROUP(win), "delete-patient", NULL);
    GtkWidget *confirm = visible_message_dialog(NULL);
    AD_CHECK(confirm != NULL);
    if (!confirm)
      break;
    g_autofree char *primary = NULL, *secondary = NULL;
    g_object_get(confirm, "text", &primary, "secondary-text", &secondary, NULL);
    AD_CHECK_MSG(g_strcmp0(primary, "Delete “Anna Bianchi”?") == 0, "%s", primary);
    AD_CHECK_MSG(secondary && strstr(secondary, "1 session") != NULL, "%s", secondary);
    gtk_dialog_response(GTK_DIALOG(confirm), attempt == 0 ? GTK_RESPONSE_CANCEL
                                                          : GTK_RESPONSE_ACCEPT);
    g_autoptr(GError) gerr = NULL;
    g_autoptr(AdPatient) still = ad_patient_get(ad_window_get_db(win), id, &gerr);
    if (attempt == 0) {
      AD_CHECK(still != NULL);
    } else {
      AD_CHECK(still == NULL && g_error_matches(gerr, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
      AD_CHECK(g_strcmp0(ad_window_get_level(win), "patients") == 0);
      AD_CHECK(g_strcmp0(ad_patient_list_get_state(ad_window_get_patient_list(win)), "empty") ==
               0);
    }
  }

  /* The demo database: made on first use under the data folder, its
   * patients are the documented "Demo …" ones. */
  g_action_group_activate_action(G_ACTION_GROUP(app), "open-demo", NULL);
  /* The demo renders its videos on first use: seconds, more on a busy machine. */
  ui_test_spin_until(level_reached, &lw, 120.0);
  g_autofree char *demo = ad_window_demo_path();
  AD_CHECK(g_str_has_prefix(demo, tmp_dir));
  AD_CHECK(g_file_test(demo, G_FILE_TEST_IS_REGULAR));
  AD_CHECK(g_strcmp0(ad_db_get_path(ad_window_get_db(win)), demo) == 0);
  guint n_demo = ad_patient_list_get_n_rows(ad_window_get_patient_list(win));
  AD_CHECK(n_demo >= 2);
  for (guint i = 0; i < n_demo; i++) {
    g_autofree char *n = ad_patient_list_get_row_name(ad_window_get_patient_list(win), i);
    AD_CHECK_MSG(g_str_has_prefix(n, "Demo "), "%s", n);
  }
  /* Start an Empty Database: the default file, created for its owner only. */
  g_action_group_activate_action(G_ACTION_GROUP(win), "open-default", NULL);
  ui_test_spin_until(level_reached, &lw, 15.0);
  g_autofree char *def = ad_db_default_path();
  AD_CHECK(g_strcmp0(ad_db_get_path(ad_window_get_db(win)), def) == 0);
  GStatBuf sb;
  AD_CHECK(g_stat(def, &sb) == 0 && (sb.st_mode & 0777) == 0600);
  AD_CHECK(g_strcmp0(ad_patient_list_get_state(ad_window_get_patient_list(win)), "empty") == 0);
  /* Both are in the recent databases now, the latest first. */
  g_auto(GStrv) recent2 = g_settings_get_strv(settings, AD_SETTINGS_RECENT_DATABASES);
  AD_CHECK(recent2[0] && g_strcmp0(recent2[0], def) == 0);
  AD_CHECK(recent2[0] && recent2[1] && g_strcmp0(recent2[1], demo) == 0);

  /* Type-to-search: a letter typed on the list starts the search. */
  ad_patient_list_set_search_text(ad_window_get_patient_list(win), "");
  GdkEvent *key = gdk_event_new(GDK_KEY_PRESS);
  key->key.window = g_object_ref(gtk_widget_get_window(GTK_WIDGET(win)));
  key->key.keyval = GDK_KEY_q;
  key->key.string = g_strdup("q");
  key->key.length = 1;
  gdk_event_set_device(key, gdk_seat_get_keyboard(gdk_display_get_default_seat(
                                gtk_widget_get_display(GTK_WIDGET(win)))));
  AD_CHECK(ad_patient_list_handle_key(ad_window_get_patient_list(win), key) == GDK_EVENT_STOP);
  gdk_event_free(key);

  gtk_widget_destroy(GTK_WIDGET(win));
  g_object_unref(app);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  /* Nothing of the user's is read or written (recent files, stores). */
  tmp_dir = g_dir_make_tmp("armdyn-ui-XXXXXX", NULL);
  g_autofree char *data_home = g_build_filename(tmp_dir, "data", NULL);
  g_autofree char *config_home = g_build_filename(tmp_dir, "config", NULL);
  g_setenv("XDG_DATA_HOME", data_home, TRUE);
  g_setenv("XDG_CONFIG_HOME", config_home, TRUE);
  g_unsetenv("ARMDYN_DB");
  gtk_test_init(&argc, &argv, NULL);
  ad_application_load_style();
  AD_TEST_RUN(test_format);
  AD_TEST_RUN(test_verdict_on_selection);
  AD_TEST_RUN(test_video_message_centred);
  AD_TEST_RUN(test_dialog_fresh_form);
  AD_TEST_RUN(test_dialog_refuses_invalid_mass);
  AD_TEST_RUN(test_dialog_other_fields);
  AD_TEST_RUN(test_worker_bar);
  AD_TEST_RUN(test_patient_list);
  AD_TEST_RUN(test_session_page);
  AD_TEST_RUN(test_window);
  ui_test_remove_tree(tmp_dir);
  g_free(tmp_dir);
  return ad_test_finish();
}
