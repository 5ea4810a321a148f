/* db-test.h — helpers of the db tests: a fresh temporary folder per
 * program (removed at the end), and a valid patient to start from. */
#ifndef DB_TEST_H
#define DB_TEST_H

#include "ad_test.h"
#include "ad-trial-analyse.h"
#include "armdyn-db.h"

#include <glib/gstdio.h>

static gchar *db_test_dir;

/* A path inside the temporary folder (g_free). */
static inline gchar *db_test_path(const char *name)
{
  if (!db_test_dir)
    db_test_dir = g_dir_make_tmp("armdyn-db-test-XXXXXX", NULL);
  return g_build_filename(db_test_dir, name, NULL);
}

static inline void db_test_cleanup(void)
{
  if (!db_test_dir)
    return;
  GDir *d = g_dir_open(db_test_dir, 0, NULL);
  const char *n;
  while (d && (n = g_dir_read_name(d))) {
    gchar *p = g_build_filename(db_test_dir, n, NULL);
    GDir *sub = g_file_test(p, G_FILE_TEST_IS_DIR) ? g_dir_open(p, 0, NULL) : NULL;
    const char *m; /* a folder such as the demo's videos, one level deep */
    while (sub && (m = g_dir_read_name(sub))) {
      gchar *q = g_build_filename(p, m, NULL);
      g_unlink(q);
      g_free(q);
    }
    if (sub) {
      g_dir_close(sub);
      g_rmdir(p);
    } else {
      g_unlink(p);
    }
    g_free(p);
  }
  if (d)
    g_dir_close(d);
  g_rmdir(db_test_dir);
  g_clear_pointer(&db_test_dir, g_free);
}

static inline AdPatient *db_test_patient(const char *name)
{
  AdPatient *p = ad_patient_new();
  p->name = g_strdup(name);
  p->birth_date = g_strdup("1980-05-17");
  p->sex = AD_SEX_MALE;
  p->mass_kg = 75.5;
  p->height_m = 1.78;
  return p;
}

/* A dynamic trial at 100 Hz of frame_count frames (0: unknown) in a new
 * session (2026-12-16) of a new patient named `name`; its id, 0 when any
 * of the three could not be stored. */
static inline gint64 db_test_dynamic_trial(AdDb *db, const char *name, int frame_count)
{
  AdPatient *p = db_test_patient(name);
  gint64 pid = ad_patient_add(db, p, NULL);
  ad_patient_free(p);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup("2026-12-16");
  gint64 sid = pid > 0 ? ad_session_add(db, s, NULL) : 0;
  ad_session_free(s);
  AdTrial *t = ad_trial_new();
  t->session_id = sid;
  t->kind = AD_TRIAL_DYNAMIC;
  t->frame_rate_hz = 100.0;
  t->frame_count = frame_count;
  gint64 tid = sid > 0 ? ad_trial_add(db, t, NULL) : 0;
  ad_trial_free(t);
  return tid;
}

static inline gboolean db_test_files_equal(const char *a, const char *b)
{
  gchar *ca = NULL, *cb = NULL;
  gsize na = 0, nb = 0;
  gboolean ok = g_file_get_contents(a, &ca, &na, NULL) && g_file_get_contents(b, &cb, &nb, NULL) &&
                na == nb && memcmp(ca, cb, na) == 0;
  g_free(ca);
  g_free(cb);
  return ok;
}

/* The static and dynamic trial of the demo's calibrated session (the
 * first session with two trials and a calibration); 0 when none. */
static inline void db_test_demo_trials(AdDb *db, gint64 *st_id, gint64 *dy_id)
{
  GPtrArray *r = ad_patient_search(db, "", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
  *st_id = *dy_id = 0;
  for (guint i = 0; r && i < r->len && !*dy_id; i++) {
    GPtrArray *ss = ad_session_list(db, ((AdPatient *)r->pdata[i])->id, NULL);
    for (guint j = 0; ss && j < ss->len && !*dy_id; j++) {
      GPtrArray *tr = ad_trial_list(db, ((AdSession *)ss->pdata[j])->id, NULL);
      AdCalib calib;
      if (tr && tr->len == 2 &&
          ad_session_load_calib(db, ((AdSession *)ss->pdata[j])->id, &calib, NULL)) {
        *st_id = ((AdTrial *)tr->pdata[0])->id;
        *dy_id = ((AdTrial *)tr->pdata[1])->id;
      }
      if (tr)
        g_ptr_array_unref(tr);
    }
    if (ss)
      g_ptr_array_unref(ss);
  }
  if (r)
    g_ptr_array_unref(r);
}

#endif
