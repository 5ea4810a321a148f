/* ui-test-util.c — start, main-loop, widget-finding, click, store, drawn-video and
 * clean-up helpers of the GUI's C tests (see ui-test-util.h). */
#include "config.h"

#include "ui-test-util.h"

#include "ad-digitiser-private.h"
#include "ad-step-screen.h"

#include <libintl.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <glib/gstdio.h>

gboolean ui_test_have_display(void)
{
  if (g_getenv("DISPLAY"))
    return TRUE;
  printf("SKIP: no X display (run under xvfb-run)\n");
  return FALSE;
}

gboolean ui_test_italian(void)
{
  const char *dir = g_getenv("ARMDYN_LOCALEDIR");
  g_autofree char *mo = g_build_filename(dir ? dir : ".", "it", "LC_MESSAGES", "armdyn.mo", NULL);
  if (!g_file_test(mo, G_FILE_TEST_EXISTS)) {
    printf("SKIP: the Italian catalogue is not built (%s)\n", mo);
    return FALSE;
  }
  g_setenv("LANGUAGE", "it", TRUE);
  return TRUE;
}

void ui_test_gtk_init(const char *argv0)
{
  setlocale(LC_ALL, "");
  const char *localedir = g_getenv("ARMDYN_LOCALEDIR");
  bindtextdomain(GETTEXT_PACKAGE, localedir && *localedir ? localedir : LOCALEDIR);
  bind_textdomain_codeset(GETTEXT_PACKAGE, "UTF-8");
  textdomain(GETTEXT_PACKAGE);
  int n = 1;
  char *args[] = {(char *)argv0, NULL};
  char **av = args;
  gtk_test_init(&n, &av, NULL);
  setlocale(LC_ALL, "");
}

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

GtkWidget *ui_test_visible_toplevel(GType type)
{
  GtkWidget *found = NULL;
  GList *all = gtk_window_list_toplevels();
  for (GList *l = all; l; l = l->next)
    if (g_type_is_a(G_OBJECT_TYPE(l->data), type) && gtk_widget_get_visible(l->data))
      found = l->data;
  g_list_free(all);
  return found;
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

gint64 ui_test_add_analysis(AdDb *db, gint64 trial_id, const char *parameters, double rate_hz,
                            int frames, GError **error)
{
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = trial_id;
  r->parameters = g_strdup(parameters);
  r->engine_version = g_strdup("test");
  g_autofree double *v = g_new(double, frames + 1);
  for (int i = 0; i < frames; i++)
    v[i] = sin(G_PI * i / rate_hz);
  ad_analysis_record_add_series(r, "elbow_flexion", "rad", 0, rate_hz, v, frames);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", 0, rate_hz, v, frames);
  return ad_analysis_add(db, r, error);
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
  /* The samples lie within 0.54 px of the pixel's centre: none inside when
   * the centre is farther than r + 1 from the disc's (most pixels). */
  if (!(fabs(i + 0.5 - cu) <= r + 1 && fabs(j + 0.5 - cv) <= r + 1))
    return 0;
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

/* A tracking job's chunk callback: the chunk's edits appended to the
 * GArray of AdDigEdit `user`. */
static gboolean collect_edits(const AdDigEdit *edits, gsize n, int reached, gpointer user)
{
  (void)reached;
  g_array_append_vals(user, edits, (guint)n);
  return TRUE;
}

gboolean ui_test_track_run(AdDigTrackJob *job, GArray **edits, GError **error)
{
  *edits = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  return ad_dig_track_run_sync(job, collect_edits, *edits, NULL, error) >= 0;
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

gboolean ui_test_write_video(const char *path, int width, int height, int n_frames,
                             UiTestGreyFunc grey, gpointer data)
{
  AdVideoWriter *w = ui_test_mjpeg_writer(path, width, height);
  if (!w) {
    g_printerr("ui_test_write_video: %s: cannot open\n", path);
    return FALSE;
  }
  AdError err = {0};
  AdImageRGB *img = ad_image_rgb_new(width, height, 0);
  gboolean ok = img != NULL;
  for (int f = 0; ok && f < n_frames; f++) {
    for (int j = 0; j < height; j++)
      for (int i = 0; i < width; i++) {
        double g = grey(f, i, j, data);
        unsigned char *p = &img->pixels[((size_t)j * (size_t)width + (size_t)i) * 3];
        p[0] = p[1] = p[2] = (unsigned char)CLAMP(g, 0, 255);
      }
    ok = ad_video_writer_add_rgb(w, img, &err) == AD_OK;
  }
  ok = ad_video_writer_close(w, &err) == AD_OK && ok;
  if (!ok)
    g_printerr("ui_test_write_video: %s: %s\n", path, err.message);
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  return ok;
}

AdDigitiserModel *ui_test_make_model(const char *path, int frame_count, int n_markers,
                                     const int *marker_index, AdDb **db)
{
  gint64 trial_id, cam_id[2];
  gboolean ok = FALSE;
  *db = ui_test_make_trial_store(path, "Model Test", frame_count, cam_id, &trial_id, &ok);
  AdDigitiserModel *m = NULL;
  if (*db && ok)
    m = ad_digitiser_model_new(*db, trial_id, cam_id, n_markers, marker_index, frame_count, NULL);
  if (!m)
    g_printerr("ui_test_make_model: %s: no %s\n", path, *db && ok ? "model" : "trial store");
  return m;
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

gboolean ui_test_static_trial_open(UiTestStaticTrial *t, const char *name, int width, int height,
                                   int n_frames, UiTestGreyFunc grey, gpointer data)
{
  memset(t, 0, sizeof *t);
  g_autofree char *tmpl = g_strdup_printf("test-dig-%s-XXXXXX", name);
  t->dir = g_dir_make_tmp(tmpl, NULL);
  if (!t->dir) {
    g_printerr("ui_test_static_trial_open: no temporary folder\n");
    return FALSE;
  }
  g_autofree char *store = g_strdup_printf("%s/%s.db", t->dir, name);
  for (int c = 0; c < 2; c++)
    t->videos[c] = g_strdup_printf("%s/%s%d.avi", t->dir, name, c + 1);
  if (!ui_test_write_video(t->videos[0], width, height, n_frames, grey, data) ||
      !ui_test_write_video(t->videos[1], width, height, n_frames, grey, data))
    return FALSE;
  gint64 unused;
  gboolean ok = FALSE;
  t->db = ui_test_make_trial_store(store, "Digitiser Test", n_frames, t->cam_id, &unused, &ok);
  if (!t->db || !ok) {
    g_printerr("ui_test_static_trial_open: %s: no trial store\n", store);
    return FALSE;
  }
  t->ds = ui_test_open_static_trial(t->db, t->cam_id, t->videos, n_frames, name, &t->win);
  return t->ds && t->ds->model;
}

void ui_test_static_trial_close(UiTestStaticTrial *t)
{
  if (t->win)
    gtk_widget_destroy(t->win);
  ad_db_close(t->db);
  if (t->dir)
    ui_test_remove_tree(t->dir);
  for (int c = 0; c < 2; c++)
    g_free(t->videos[c]);
  g_free(t->dir);
  memset(t, 0, sizeof *t);
}
