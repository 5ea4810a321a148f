/* ui-test-util.c — main-loop, widget-finding, click, store and clean-up helpers of the
 * GUI's C tests (see ui-test-util.h). */
#include "ui-test-util.h"

#include "ad-step-screen.h"

#include <math.h>
#include <string.h>
#include <glib/gstdio.h>

void ui_test_spin_for(double s)
{
  gint64 end = g_get_monotonic_time() + (gint64)(s * G_USEC_PER_SEC);
  while (g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(1000);
}

void ui_test_spin_until(gboolean (*done)(gpointer), gpointer data, double max_s)
{
  gint64 end = g_get_monotonic_time() + (gint64)(max_s * G_USEC_PER_SEC);
  while (!done(data) && g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(1000);
}

GtkWidget *ui_test_find(GtkWidget *w, gboolean (*match)(GtkWidget *, gconstpointer),
                        gconstpointer data)
{
  if (match(w, data))
    return w;
  if (!GTK_IS_CONTAINER(w))
    return NULL;
  GList *children = gtk_container_get_children(GTK_CONTAINER(w));
  GtkWidget *found = NULL;
  for (GList *l = children; l && !found; l = l->next)
    found = ui_test_find(l->data, match, data);
  g_list_free(children);
  return found;
}

typedef struct {
  GType type;
  const char *name;
} TypedName;

static gboolean is_typed_name(GtkWidget *w, gconstpointer data)
{
  const TypedName *t = data;
  if (!g_type_is_a(G_OBJECT_TYPE(w), t->type))
    return FALSE;
  if (!t->name)
    return TRUE;
  AtkObject *acc = gtk_widget_get_accessible(w);
  return acc && g_strcmp0(atk_object_get_name(acc), t->name) == 0;
}

GtkWidget *ui_test_find_typed(GtkWidget *w, GType type, const char *name)
{
  TypedName t = {type, name};
  return ui_test_find(w, is_typed_name, &t);
}

GtkWidget *ui_test_find_by_name(GtkWidget *w, const char *name)
{
  return ui_test_find_typed(w, GTK_TYPE_WIDGET, name);
}

void ui_test_click(GtkWidget *w, double x, double y)
{
  GdkEventType types[2] = {GDK_BUTTON_PRESS, GDK_BUTTON_RELEASE};
  for (int k = 0; k < 2; k++) {
    GdkEvent *ev = gdk_event_new(types[k]);
    ev->button.window = g_object_ref(gtk_widget_get_window(w));
    ev->button.x = x;
    ev->button.y = y;
    ev->button.button = GDK_BUTTON_PRIMARY;
    ev->button.time = GDK_CURRENT_TIME;
    gdk_event_set_device(ev, gdk_seat_get_pointer(gdk_display_get_default_seat(
                                 gtk_widget_get_display(w))));
    gtk_widget_event(w, ev);
    gdk_event_free(ev);
  }
}

gint64 ui_test_add_patient(AdDb *db, const char *name, const char *birth_date, AdSex sex,
                           double mass_kg, double height_m, GError **error)
{
  g_autoptr(AdPatient) p = ad_patient_new();
  p->name = g_strdup(name);
  p->birth_date = g_strdup(birth_date);
  p->sex = sex;
  p->mass_kg = mass_kg;
  p->height_m = height_m;
  return ad_patient_add(db, p, error);
}

gint64 ui_test_add_session(AdDb *db, gint64 patient_id, const char *date, GError **error)
{
  g_autoptr(AdSession) s = ad_session_new();
  s->patient_id = patient_id;
  s->date = g_strdup(date);
  return ad_session_add(db, s, error);
}

gint64 ui_test_add_trial(AdDb *db, gint64 session_id, AdTrialKind kind, const char *label,
                         double rate_hz, int frame_count, GError **error)
{
  g_autoptr(AdTrial) t = ad_trial_new();
  t->session_id = session_id;
  t->kind = kind;
  t->label = g_strdup(label);
  t->frame_rate_hz = rate_hz;
  t->frame_count = frame_count;
  return ad_trial_add(db, t, error);
}

GtkWidget *ui_test_window_with(GtkWidget *child, int width, int height)
{
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), width, height);
  gtk_container_add(GTK_CONTAINER(win), child);
  gtk_widget_show_all(win);
  return win;
}

AdDb *ui_test_make_trial_store(const char *path, const char *patient, int frame_count,
                               gint64 cam_id[2], gint64 *trial_id, gboolean *ok)
{
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  gint64 pid = ui_test_add_patient(db, patient, "1980-05-17", AD_SEX_FEMALE, 60, 1.7, NULL);
  gint64 sid = ui_test_add_session(db, pid, "2026-01-01", NULL);
  for (int c = 0; c < 2; c++) {
    AdCamera *cam = ad_camera_new();
    cam->session_id = sid;
    cam->camera_index = c;
    cam_id[c] = ad_camera_add(db, cam, NULL);
    ad_camera_free(cam);
  }
  AdTrial *t = ad_trial_new();
  t->session_id = sid;
  t->frame_rate_hz = 60;
  t->frame_count = frame_count;
  *trial_id = ad_trial_add(db, t, NULL);
  ad_trial_free(t);
  *ok = pid > 0 && sid > 0 && *trial_id > 0;
  return db;
}

void ui_test_remove_tree(const char *dir)
{
  GDir *d = g_dir_open(dir, 0, NULL);
  const char *name;
  while (d && (name = g_dir_read_name(d))) {
    g_autofree char *path = g_build_filename(dir, name, NULL);
    if (g_file_test(path, G_FILE_TEST_IS_DIR))
      ui_test_remove_tree(path);
    else
      g_unlink(path);
  }
  if (d)
    g_dir_close(d);
  g_rmdir(dir);
}

double ui_test_disc_cover(int i, int j, double cu, double cv, double r)
{
  int in = 0;
  for (int s = 0; s < 16; s++)
    in += hypot(i + (s % 4 + 0.5) / 4.0 - cu, j + (s / 4 + 0.5) / 4.0 - cv) <= r;
  return in / 16.0;
}

void ui_test_pinhole_camera(AdDltCamera *cam, double cx, double yaw, int width, int height)
{
  double c = cos(yaw), s = sin(yaw);
  double R[3][3] = {{c, 0, -s}, {0, 1, 0}, {s, 0, c}};
  double C[3] = {cx, 0, 0};
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = -(R[i][0] * C[0] + R[i][1] * C[1] + R[i][2] * C[2]);
  double K[3][3] = {{300, 0, width / 2.0}, {0, 300, height / 2.0}, {0, 0, 1}};
  double P[3][4];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 4; j++) {
      double a = 0;
      for (int k = 0; k < 3; k++)
        a += K[i][k] * (j < 3 ? R[k][j] : t[k]);
      P[i][j] = a;
    }
  memset(cam, 0, sizeof *cam);
  for (int j = 0; j < 4; j++) {
    cam->L[j] = P[0][j] / P[2][3];
    cam->L[4 + j] = P[1][j] / P[2][3];
  }
  for (int j = 0; j < 3; j++)
    cam->L[8 + j] = P[2][j] / P[2][3];
}

gboolean ui_test_collect_edits(const AdDigEdit *edits, gsize n, int reached, gpointer user)
{
  (void)reached;
  g_array_append_vals(user, edits, (guint)n);
  return TRUE;
}

AdVideoWriter *ui_test_mjpeg_writer(const char *path, int width, int height)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60;
  o.codec = AD_VIDEO_CODEC_MJPEG;
  o.quality = 1;
  AdVideoWriter *w = NULL;
  AdError err;
  return ad_video_writer_open(path, width, height, &o, &w, &err) == AD_OK ? w : NULL;
}

void ui_test_press_key(GtkWidget *win, guint keyval, GdkModifierType state)
{
  GdkEvent *ev = gdk_event_new(GDK_KEY_PRESS);
  ev->key.window = g_object_ref(gtk_widget_get_window(win));
  ev->key.keyval = keyval;
  ev->key.state = state;
  ev->key.time = GDK_CURRENT_TIME;
  gdk_event_set_device(ev, gdk_seat_get_keyboard(
                               gdk_display_get_default_seat(gtk_widget_get_display(win))));
  gtk_widget_event(win, ev);
  gdk_event_free(ev);
}

AdDigitiserScreen *ui_test_open_static_trial(AdDb *db, const gint64 cam_id[2],
                                             char *const videos[2], int frame_count,
                                             const char *label, GtkWidget **win)
{
  *win = NULL;
  AdMarkerProtocol *p = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  if (!p) {
    g_printerr("ui_test_open_static_trial: no marker protocol %s\n", AD_DEFAULT_PROTOCOL_NAME);
    return NULL;
  }
  AdTrial *t = ad_trial_new();
  t->session_id = 1;
  t->kind = AD_TRIAL_STATIC;
  t->label = g_strdup(label);
  t->protocol_id = p->id;
  t->frame_rate_hz = 60;
  t->frame_count = frame_count;
  for (int c = 0; c < 2; c++)
    ad_trial_add_video(t, cam_id[c], videos[c], NULL, 0);
  GError *error = NULL;
  gint64 trial = ad_trial_add(db, t, &error);
  ad_trial_free(t);
  ad_marker_protocol_free(p);
  GtkWidget *screen = NULL;
  if (trial > 0) {
    screen = ad_digitiser_screen_new(AD_TRIAL_STATIC);
    *win = ui_test_window_with(screen, 1400, 900);
  }
  gboolean opened = trial > 0 && ad_step_screen_load(AD_STEP_SCREEN(screen), db, 1, &error) &&
                    ad_digitiser_screen_open_trial(AD_DIGITISER_SCREEN(screen), trial, &error);
  if (!opened)
    g_printerr("ui_test_open_static_trial: %s\n", error ? error->message : "trial not added");
  g_clear_error(&error);
  return opened ? AD_DIGITISER_SCREEN(screen) : NULL;
}
