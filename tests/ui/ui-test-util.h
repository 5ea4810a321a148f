/* ui-test-util.h — what the C tests of the GUI (tests/ui/test-*.c) share:
 * their start (an X display, Italian, gettext and GTK), running the main
 * loop for a while or until something holds, finding a widget in a tree by
 * type, accessible name or any test, a synthetic click or key, a shown
 * window holding a widget, a patient, a session and a trial put in a store
 * (or a store with two cameras and a trial, and a digitiser model of it),
 * drawn videos, a static trial open on the Digitiser screen, and removing a
 * test's temporary folder. Test code only, linked into those tests; it
 * makes no checks of its own (AD_CHECK counts per test file). */
#ifndef ARMDYN_UI_TEST_UTIL_H
#define ARMDYN_UI_TEST_UTIL_H

#include "ad-digitiser-model.h"
#include "ad-digitiser-screen.h"
#include "ad-digitiser-track.h"
#include "armdyn-db.h"
#include "armdyn/dlt.h"
#include "armdyn/media.h"

#include <gtk/gtk.h>

/* Whether there is an X display; without one, says SKIP (the caller
 * returns 77). */
gboolean ui_test_have_display(void);

/* Asks for Italian messages (LANGUAGE=it) when the Italian catalogue is
 * built ($ARMDYN_LOCALEDIR/it/LC_MESSAGES/armdyn.mo); FALSE, and SKIP said
 * (the caller returns 77), when it is not. */
gboolean ui_test_italian(void);

/* The locale from the environment, the gettext domain bound
 * ($ARMDYN_LOCALEDIR, else LOCALEDIR), GTK started for tests (with no
 * arguments of its own: `argv0` only), then the locale set again
 * (gtk_test_init sets the C one, where gettext ignores LANGUAGE). */
void ui_test_gtk_init(const char *argv0);

/* Runs the default main context for `s` seconds (sleeping 1 ms when idle). */
void ui_test_spin_for(double s);

/* Runs it until done(data) or `max_s` seconds have passed. */
void ui_test_spin_until(gboolean (*done)(gpointer), gpointer data, double max_s);

/* A shown top-level window of default size `width` × `height` holding
 * `child`. */
GtkWidget *ui_test_window_with(GtkWidget *child, int width, int height);

/* The first widget, `w` or a descendant (depth first), for which
 * match(widget, data) holds; NULL when none. */
GtkWidget *ui_test_find(GtkWidget *w, gboolean (*match)(GtkWidget *, gconstpointer),
                        gconstpointer data);

/* The first of type `type` whose accessible name is `name` (NULL: any
 * name). */
GtkWidget *ui_test_find_typed(GtkWidget *w, GType type, const char *name);

/* The first, of any type, whose accessible name is `name`. */
GtkWidget *ui_test_find_by_name(GtkWidget *w, const char *name);

/* The last visible toplevel window of `type` (a dialog shown by the code
 * under test), or NULL. */
GtkWidget *ui_test_visible_toplevel(GType type);

/* A primary-button press and release at (x, y) of `w`'s window, sent to
 * `w` directly (no pointer moves). */
void ui_test_click(GtkWidget *w, double x, double y);

/* A patient with these fields (the rest left empty) added to the store;
 * its id, 0 when the store refused it (error set). */
gint64 ui_test_add_patient(AdDb *db, const char *name, const char *birth_date, AdSex sex,
                           double mass_kg, double height_m, GError **error);

/* A session of `patient_id` on `date` added to the store; its id, or 0. */
gint64 ui_test_add_session(AdDb *db, gint64 patient_id, const char *date, GError **error);

/* A trial of `session` (kind, label, frame rate, frame count) added to the
 * store; its id, or 0. */
gint64 ui_test_add_trial(AdDb *db, gint64 session_id, AdTrialKind kind, const char *label,
                         double rate_hz, int frame_count, GError **error);

/* An analysis of trial `trial_id` stored with these `parameters` (the
 * analysis's options, one a line), its engine "test" and two series of
 * `frames` frames at `rate_hz` (elbow_flexion in rad, hand_speed in m/s:
 * half a sine); its id, or 0 (error set). For screens that only need an
 * analysis to be there. */
gint64 ui_test_add_analysis(AdDb *db, gint64 trial_id, const char *parameters, double rate_hz,
                            int frames, GError **error);

/* A new store at `path` holding one patient named `patient` (born
 * 1980-05-17, female, 60 kg, 1.70 m), a session of 2026-01-01 with cameras
 * 0 and 1 (their ids in `cam_id`) and a 60 Hz trial of `frame_count` frames
 * (its id in `trial_id`); `ok` says whether the patient, session and trial
 * were all added. */
AdDb *ui_test_make_trial_store(const char *path, const char *patient, int frame_count,
                               gint64 cam_id[2], gint64 *trial_id, gboolean *ok);

/* Removes `dir` and everything below it. */
void ui_test_remove_tree(const char *dir);

/* How much of pixel (i, j) — spanning [i, i + 1] × [j, j + 1] — a disc of
 * radius r centred at (cu, cv) covers, from 4 × 4 samples: 0 to 1. For the
 * tests' drawn videos. */
double ui_test_disc_cover(int i, int j, double cu, double cv, double r);

/* A pinhole camera at (cx, 0, 0) turned by `yaw` about the y axis towards
 * the scene, focal length 300 px, principal point at the centre of a
 * width × height image: its 11 DLT parameters. For the drawn videos. */
void ui_test_pinhole_camera(AdDltCamera *cam, double cx, double yaw, int width, int height);

/* A 60 Hz MJPEG writer (quality 1) of width × height frames at `path`, for
 * the drawn videos; NULL if it cannot be opened. */
AdVideoWriter *ui_test_mjpeg_writer(const char *path, int width, int height);

/* Pixel (i, j)'s grey level in frame `frame` of a drawn video. */
typedef double (*UiTestGreyFunc)(int frame, int i, int j, gpointer data);

/* A drawn video at `path` (ui_test_mjpeg_writer's): `n_frames` frames of
 * width × height whose pixel (i, j) is grey(frame, i, j, data), clamped to
 * 0–255 and truncated. grey is asked frame by frame, row by row (j), left
 * to right (i). FALSE when it could not be written (said on stderr). */
gboolean ui_test_write_video(const char *path, int width, int height, int n_frames,
                             UiTestGreyFunc grey, gpointer data);

/* A digitiser model of the trial of a new store at `path`
 * (ui_test_make_trial_store's, `frame_count` frames) over the default
 * protocol's markers marker_index[0 … n_markers − 1]; the store in `*db`.
 * NULL when the store or the model could not be made (said on stderr). */
AdDigitiserModel *ui_test_make_model(const char *path, int frame_count, int n_markers,
                                     const int *marker_index, AdDb **db);

/* Runs the tracking job `job` (ownership taken) in this thread: *edits
 * gets every edit it made, in order (a new GArray of AdDigEdit, also when
 * the run failed; g_array_unref). FALSE when it failed, why in error. */
gboolean ui_test_track_run(AdDigTrackJob *job, GArray **edits, GError **error);

/* A key press on the window `win` (the digitiser listens on its toplevel). */
void ui_test_press_key(GtkWidget *win, guint keyval, GdkModifierType state);

/* A static trial `label` of session 1 (60 Hz, `frame_count` frames, the
 * default marker protocol, camera c's video `videos[c]` on camera
 * `cam_id[c]`) added to `db` and opened in a new digitiser screen in a
 * 1400 × 900 window (`*win`); the screen, or NULL (the failure checked). */
AdDigitiserScreen *ui_test_open_static_trial(AdDb *db, const gint64 cam_id[2],
                                             char *const videos[2], int frame_count,
                                             const char *label, GtkWidget **win);

/* A static trial open on the Digitiser screen, for the tests that drive it. */
typedef struct {
  char *dir;       /* the temporary folder everything is in */
  char *videos[2]; /* camera c's video */
  AdDb *db;
  gint64 cam_id[2];
  GtkWidget *win; /* the 1400 × 900 window holding the screen */
  AdDigitiserScreen *ds;
} UiTestStaticTrial;

/* In a new temporary folder (test-dig-NAME-XXXXXX): the same drawn video
 * (ui_test_write_video) for both cameras, a store (ui_test_make_trial_store)
 * and a static trial `name` of them opened (ui_test_open_static_trial).
 * TRUE when t->ds is open with its model; else FALSE, said on stderr. */
gboolean ui_test_static_trial_open(UiTestStaticTrial *t, const char *name, int width, int height,
                                   int n_frames, UiTestGreyFunc grey, gpointer data);

/* Destroys the window, closes the store, removes the folder. */
void ui_test_static_trial_close(UiTestStaticTrial *t);

#endif
