/* ad-demo.c — the demo store: a few invented patients with sessions, so
 * the application has something to show on first start ("open the demo
 * database") and the tests and screenshots have fixed content. The first
 * patient's two sessions have the virtual lab's videos (written to
 * <database file>-videos/): the first is calibrated, digitised and ready
 * to analyse, the second has the videos only — the technician's
 * walkthrough from two videos to a report.
 */
#include "ad-db-private.h"
#include "ad-demo-lab.h"
#include "ad-patient.h"
#include "ad-session.h"

#include <glib/gstdio.h>

typedef struct {
  const char *name, *code, *birth;
  AdSex sex;
  double mass_kg, height_m;
  AdPatientSide dominant, affected;
  const char *diagnosis;
} DemoPatient;

typedef struct {
  int patient; /* index in demo_patients */
  const char *date, *workshop, *technician, *vehicle, *goal;
} DemoSession;

static const DemoPatient demo_patients[] = {
  {"Demo Giulia Ferrari", "DEMO-001", "1978-04-12", AD_SEX_FEMALE, 62.0, 1.66, AD_PATIENT_SIDE_RIGHT,
   AD_PATIENT_SIDE_RIGHT, "Right brachial plexus injury (C5-C6), 2019"},
  {"Demo José Muñoz", "DEMO-002", "1990-11-03", AD_SEX_MALE, 81.5, 1.79, AD_PATIENT_SIDE_LEFT,
   AD_PATIENT_SIDE_LEFT, "Left hemiparesis after stroke"},
  {"Demo Zoë Lindqvist-Ødegård", "DEMO-003", "1965-07-28", AD_SEX_FEMALE, 70.2, 1.71,
   AD_PATIENT_SIDE_RIGHT, AD_PATIENT_SIDE_BOTH, "Rheumatoid arthritis, both shoulders"},
};

static const DemoSession demo_sessions[] = {
  {0, "2025-03-10", "Officina Mobilità Torino", "L. Bianchi", "Fiat Panda 2021",
   "steering and the gear lever with the right arm"},
  {0, "2025-09-22", "Officina Mobilità Torino", "L. Bianchi", "Fiat Panda 2021",
   "check after physiotherapy"},
  {1, "2025-06-05", "Officina Mobilità Torino", "M. Conti", "Renault Kangoo",
   "hand control for the brake"},
  {2, "2025-10-14", "Officina Mobilità Torino", "L. Bianchi", "Toyota Yaris",
   "reach of the gear lever and the steering wheel"},
};

int ad_db_add_demo(AdDb *db, GError **error)
{
  gint64 ids[G_N_ELEMENTS(demo_patients)] = {0};
  const char *path = ad_db_get_path(db);
  if (!path || !*path || g_str_has_prefix(path, ":memory:")) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("The demo needs a database file: its videos are written beside it."));
    return -1;
  }
  /* The videos first (the slow part), outside the transaction. */
  AdDemoVideos videos;
  if (!ad_demo_videos_make(&videos, path, error))
    return -1;
  if (!ad_db_begin(db, error)) {
    ad_demo_videos_clear(&videos);
    return -1;
  }
  gboolean ok = TRUE;
  for (gsize i = 0; ok && i < G_N_ELEMENTS(demo_patients); i++) {
    const DemoPatient *d = &demo_patients[i];
    g_autoptr(AdPatient) p = ad_patient_new();
    p->name = g_strdup(d->name);
    p->code = g_strdup(d->code);
    p->birth_date = g_strdup(d->birth);
    p->sex = d->sex;
    p->mass_kg = d->mass_kg;
    p->height_m = d->height_m;
    p->dominant_side = d->dominant;
    p->affected_side = d->affected;
    p->diagnosis = g_strdup(d->diagnosis);
    p->notes = g_strdup(_("Invented patient of the demo database."));
    p->consent = TRUE;
    p->consent_date = g_strdup("2025-01-15");
    ids[i] = ad_patient_add(db, p, error);
    ok = ids[i] > 0;
  }
  for (gsize i = 0; ok && i < G_N_ELEMENTS(demo_sessions); i++) {
    const DemoSession *d = &demo_sessions[i];
    g_autoptr(AdSession) s = ad_session_new();
    s->patient_id = ids[d->patient];
    s->date = g_strdup(d->date);
    s->workshop = g_strdup(d->workshop);
    s->technician = g_strdup(d->technician);
    s->vehicle = g_strdup(d->vehicle);
    s->goal = g_strdup(d->goal);
    if (i == 1)
      /* TRANSLATORS: %s is the folder of the demo's videos */
      s->notes = g_strdup_printf(_("Filmed, not yet measured: calibrate each camera on its cube "
                                   "video (cube-cam1.mp4, cube-cam2.mp4 in %s), then digitise "
                                   "or track the trials' videos."),
                                 videos.dir);
    gint64 sid = ad_session_add(db, s, error);
    ok = sid > 0;
    /* The first patient's sessions have the recordings: digitised in the
     * first, the videos only in the second. */
    if (ok && i < 2)
      ok = ad_demo_add_measurements(db, sid, &videos, i == 0, error);
  }
  ad_demo_videos_clear(&videos);
  if (!ad_db_end(db, ok, error))
    return -1;
  return (int)G_N_ELEMENTS(demo_patients);
}

gboolean ad_db_create_demo(const char *path, GError **error)
{
  if (g_file_test(path, G_FILE_TEST_EXISTS)) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s already exists; the demo database is only written to a new file."), path);
    return FALSE;
  }
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, error);
  if (!db)
    return FALSE;
  gboolean ok = ad_db_add_demo(db, error) > 0;
  ad_db_close(db);
  if (!ok) /* no half-made demo left behind: the next attempt can start afresh */
    g_unlink(path);
  return ok;
}
