/* db-probe.c — reads and prepares stores for the GUI tests, through the
 * db API only (never the GUI's code), so a test can tell what the
 * application really wrote.
 *
 *   db-probe demo PATH          make a demo store at PATH (with its videos in
 *                               PATH-videos). With $ARMDYN_DEMO_TEMPLATE_DIR
 *                               set (the UI tests), the store is made once per
 *                               build there and copied (tests/demo_store.c)
 *   db-probe find PATH TEXT     one line per patient matching TEXT:
 *                               name|birth|sex|mass_kg|height_m|sessions
 *   db-probe calib PATH SESSION the latest calibration of each camera:
 *                               camera|index|w|h|image|frame|n_params|rms_px|error_3d_mm|L1..L16
 *                               then one line per point:
 *                               point|index|u|v|residual|excluded   (%.17g)
 *   db-probe trials PATH SESSION one line per trial: id|kind|label|analyses
 *   db-probe series PATH TRIAL NAME  the newest analysis's series NAME, one
 *                               sample a line (%.17g, "nan" for a gap)
 *   db-probe trial-markers PATH SESSION one line per trial:
 *                               trial|id|kind|frames|label|protocol markers
 *                               (index:label:dynamic,…)
 *   db-probe points PATH TRIAL  every digitised point of the trial:
 *                               point|camera index|marker|frame|u|v|source|occluded
 *   db-probe uncertain PATH TRIAL the positions stored for review (schema 6):
 *                               uncertain|camera index|marker|frame|u|v
 *   db-probe cells PATH TRIAL   both lists in one run (points, then uncertain)
 *   db-probe videos PATH TRIAL  one line per video of the trial:
 *                               video|camera index|sync offset (frames)|path
 *   db-probe drafts PATH SESSION the calibration clicks kept before a calibration:
 *                               draft|camera index|image|frame|points
 *                               then draft-point|index|u|v|excluded   (%.17g)
 *   db-probe serve PATH         the store opened once; then one request a line
 *                               of stdin, any of the above but demo without
 *                               the PATH ("cells 3"; words separated by
 *                               spaces, none holding one), answered as above and
 *                               ended by a line end|STATUS (0: done, 1: failed,
 *                               said on stderr; 2: not a request). Every
 *                               request reads the store's latest committed
 *                               state (no read transaction stays open between
 *                               requests); it writes nothing. Ends at EOF.
 */
#include "armdyn-db.h"
#include "demo_store.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what, GError *error)
{
  fprintf(stderr, "db-probe: %s: %s\n", what, error ? error->message : "failed");
  g_clear_error(&error);
  return 1;
}

static int probe_find(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(GPtrArray) rows =
      ad_patient_search(db, argv[3], AD_PATIENT_SORT_NAME, FALSE, 0, &error);
  if (!rows)
    return fail("search", error);
  for (guint i = 0; i < rows->len; i++) {
    const AdPatient *p = rows->pdata[i];
    g_autoptr(GPtrArray) sessions = ad_session_list(db, p->id, &error);
    if (!sessions)
      return fail("sessions", error);
    printf("%s|%s|%s|%.2f|%.2f|%u\n", p->name, p->birth_date, ad_sex_to_string(p->sex), p->mass_kg,
           p->height_m, sessions->len);
  }
  return 0;
}

static int probe_calib(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(GPtrArray) cams = ad_camera_list(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!cams)
    return fail("cameras", error);
  for (guint c = 0; c < cams->len; c++) {
    const AdCamera *cam = cams->pdata[c];
    g_autoptr(AdCalibration) k = ad_calibration_latest(db, cam->id, &error);
    if (!k)
      return fail("calibration", error);
    printf("camera|%d|%d|%d|%s|%d|%d|%.17g|%.17g", cam->camera_index, cam->width_px,
           cam->height_px, k->image_path ? k->image_path : "", k->image_frame, k->n_params,
           k->rms_residual_px, k->error_3d_mm);
    for (int j = 0; j < AD_DLT_MAX_PARAMS; j++)
      printf("|%.17g", j < k->n_params ? k->dlt[j] : 0.0);
    printf("\n");
    for (guint i = 0; k->points && i < k->points->len; i++) {
      const AdCalibrationPoint *p = &g_array_index(k->points, AdCalibrationPoint, i);
      printf("point|%d|%.17g|%.17g|%.17g|%d\n", p->point_index, p->u_px, p->v_px,
             p->residual_px, p->excluded ? 1 : 0);
    }
  }
  return 0;
}

static int probe_trials(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(GPtrArray) trials = ad_trial_list(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!trials)
    return fail("trials", error);
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    g_autoptr(GPtrArray) an = ad_analysis_list(db, t->id, &error);
    if (!an)
      return fail("analyses", error);
    printf("%lld|%s|%s|%u\n", (long long)t->id, t->kind == AD_TRIAL_STATIC ? "static" : "dynamic",
           t->label ? t->label : "", an->len);
  }
  return 0;
}

static int probe_series(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(GPtrArray) an = ad_analysis_list(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!an || an->len == 0)
    return fail("analyses", error);
  g_autoptr(AdAnalysisRecord) r =
      ad_analysis_get(db, ((AdAnalysisRecord *)an->pdata[0])->id, &error);
  if (!r)
    return fail("analysis", error);
  for (guint i = 0; i < r->series->len; i++) {
    const AdSeries *s = r->series->pdata[i];
    if (strcmp(s->name, argv[4]) != 0)
      continue;
    for (gsize k = 0; k < s->n_samples; k++)
      printf("%.17g\n", s->samples[k]);
    return 0;
  }
  fprintf(stderr, "db-probe: no series %s\n", argv[4]);
  return 1;
}

static int probe_trial_markers(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(GPtrArray) trials = ad_trial_list(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!trials)
    return fail("trials", error);
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    g_autoptr(AdMarkerProtocol) p = ad_marker_protocol_get(db, t->protocol_id, &error);
    if (!p)
      return fail("protocol", error);
    printf("trial|%" G_GINT64_FORMAT "|%s|%d|%s|", t->id,
           t->kind == AD_TRIAL_STATIC ? "static" : "dynamic", t->frame_count,
           t->label ? t->label : "");
    for (guint k = 0; k < p->markers->len; k++) {
      const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, k);
      printf("%s%d:%s:%d", k ? "," : "", m->index, m->label, m->dynamic ? 1 : 0);
    }
    printf("\n");
  }
  return 0;
}

/* The digitised points of the trial, camera by camera: every point
 * (ad_points_get), or only those stored for review (ad_points_get_all,
 * uncertain). */
static int print_points(AdDb *db, char **argv, gboolean uncertain, gboolean both)
{
  GError *error = NULL;
  g_autoptr(AdTrial) t = ad_trial_get(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!t)
    return fail("trial", error);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, t->session_id, &error);
  if (!cams)
    return fail("cameras", error);
  for (guint c = 0; c < cams->len; c++) {
    const AdCamera *cam = cams->pdata[c];
    g_autoptr(GArray) pts = uncertain || both ? ad_points_get_all(db, t->id, cam->id, &error)
                                              : ad_points_get(db, t->id, cam->id, &error);
    if (!pts)
      return fail("points", error);
    for (guint i = 0; i < pts->len; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      if (both && p->uncertain)
        continue;
      if (!uncertain)
        printf("point|%d|%d|%d|%.17g|%.17g|%s|%d\n", cam->camera_index, p->marker_index,
               p->frame, p->u_px, p->v_px, ad_point_source_to_string(p->source),
               p->occluded ? 1 : 0);
      else if (p->uncertain)
        printf("uncertain|%d|%d|%d|%.17g|%.17g\n", cam->camera_index, p->marker_index,
               p->frame, p->u_px, p->v_px);
    }
  }
  return both ? print_points(db, argv, TRUE, FALSE) : 0;
}

static int probe_points(AdDb *db, char **argv)
{
  return print_points(db, argv, FALSE, FALSE);
}

static int probe_uncertain(AdDb *db, char **argv)
{
  return print_points(db, argv, TRUE, FALSE);
}

static int probe_videos(AdDb *db, char **argv)
{
  GError *error = NULL;
  g_autoptr(AdTrial) t = ad_trial_get(db, g_ascii_strtoll(argv[3], NULL, 10), &error);
  if (!t)
    return fail("trial", error);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, t->session_id, &error);
  if (!cams)
    return fail("cameras", error);
  for (guint i = 0; t->videos && i < t->videos->len; i++) {
    const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, i);
    for (guint c = 0; c < cams->len; c++) {
      const AdCamera *cam = cams->pdata[c];
      if (cam->id == v->camera_id)
        printf("video|%d|%d|%s\n", cam->camera_index, v->sync_offset_frames, v->video_path);
    }
  }
  return 0;
}

static int probe_cells(AdDb *db, char **argv)
{
  return print_points(db, argv, FALSE, TRUE);
}

static int probe_drafts(AdDb *db, char **argv)
{
  GError *error = NULL;
  for (int c = 0; c < 2; c++) {
    g_autoptr(AdCalibrationDraft) d =
        ad_calibration_draft_get(db, g_ascii_strtoll(argv[3], NULL, 10), c, &error);
    if (!d && error)
      return fail("drafts", error);
    if (!d)
      continue;
    printf("draft|%d|%s|%d|%u\n", c, d->image_path ? d->image_path : "", d->image_frame,
           d->points->len);
    for (guint i = 0; i < d->points->len; i++) {
      const AdCalibrationPoint *p = &g_array_index(d->points, AdCalibrationPoint, i);
      printf("draft-point|%d|%.17g|%.17g|%d\n", p->point_index, p->u_px, p->v_px,
             p->excluded ? 1 : 0);
    }
  }
  return 0;
}

/* The subcommands that read an existing store: name, argc, what runs. */
static const struct {
  const char *name;
  int argc;
  int (*run)(AdDb *db, char **argv);
} probes[] = {
  {"find", 4, probe_find},
  {"calib", 4, probe_calib},
  {"trials", 4, probe_trials},
  {"series", 5, probe_series},
  {"trial-markers", 4, probe_trial_markers},
  {"points", 4, probe_points},
  {"uncertain", 4, probe_uncertain},
  {"cells", 4, probe_cells},
  {"videos", 4, probe_videos},
  {"drafts", 4, probe_drafts},
};

/* The probe named argv[1] with argc arguments, or NULL. */
static int (*find_probe(int argc, char **argv))(AdDb *, char **)
{
  for (gsize i = 0; argc > 1 && i < G_N_ELEMENTS(probes); i++)
    if (argc == probes[i].argc && strcmp(argv[1], probes[i].name) == 0)
      return probes[i].run;
  return NULL;
}

/* serve: each line "NAME ARG…" run as "db-probe NAME PATH ARG…" on the one
 * open store. */
static int serve(const char *path)
{
  GError *error = NULL;
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  if (!db)
    return fail("open", error);
  char line[4096];
  while (fgets(line, sizeof line, stdin)) {
    g_auto(GStrv) words = g_strsplit_set(g_strstrip(line), " \t", -1);
    int n = (int)g_strv_length(words);
    /* argv as the one-shot call's: db-probe NAME PATH ARG… */
    g_autofree char **argv = g_new0(char *, n + 2);
    argv[0] = (char *)"db-probe";
    argv[1] = n > 0 ? words[0] : (char *)"";
    argv[2] = (char *)path;
    for (int k = 1; k < n; k++)
      argv[k + 2] = words[k];
    int (*run)(AdDb *, char **) = find_probe(n + 2, argv);
    int status = run ? run(db, argv) : 2;
    if (!run)
      fprintf(stderr, "db-probe serve: not a request: %s\n", line);
    printf("end|%d\n", status);
    fflush(stdout);
  }
  return 0;
}

int main(int argc, char **argv)
{
  GError *error = NULL;
  if (argc == 3 && strcmp(argv[1], "demo") == 0) {
    if (!ad_test_demo_store(argv[2], &error))
      return fail("demo", error);
    return 0;
  }
  if (argc == 3 && strcmp(argv[1], "serve") == 0)
    return serve(argv[2]);
  int (*run)(AdDb *, char **) = find_probe(argc, argv);
  if (run) {
    g_autoptr(AdDb) db = ad_db_open(argv[2], AD_DB_OPEN_DEFAULT, &error);
    if (!db)
      return fail("open", error);
    return run(db, argv);
  }
  fprintf(stderr, "usage: db-probe demo PATH | find PATH TEXT | calib PATH SESSION | "
                  "trials PATH SESSION | series PATH TRIAL NAME | trial-markers PATH SESSION | "
                  "points PATH TRIAL | uncertain PATH TRIAL | cells PATH TRIAL | "
                  "videos PATH TRIAL | drafts PATH SESSION | serve PATH\n");
  return 2;
}
