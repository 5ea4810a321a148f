/* ad-session-state.c — each workflow step's state from the store.
 *
 * The rules follow DESIGN §1 and UI.md: a session needs at least two
 * calibrated cameras (3D reconstruction uses two views), a calibration
 * whose 3D error exceeds AD_CALIBRATION_ACCEPTABLE_MM needs attention, a
 * static trial, at least one dynamic trial, an analysis of every dynamic
 * trial and a report. A trial with videos counts as done once it has
 * digitised points (with its videos only it still needs the digitiser), and the
 * analysis is ready only then; while less than AD_DIGITISED_ENOUGH of its
 * markers' positions (markers × frames × cameras) hold a point, the step
 * needs attention and says how much is done (one click made it "done").
 * A later step that waits for an earlier one says so. The words keep the
 * stages apart: recorded (videos chosen), digitised (points stored),
 * imported (3D markers from a file), analysed. A trial with neither videos
 * nor imported markers is empty: still to do, and it says so.
 */
#include "config.h"

#include "ad-session-state.h"

#include "ad-format.h"
#include "ad-point-views.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

void ad_step_status_clear(AdStepStatus status[AD_N_STEPS])
{
  for (int i = 0; i < AD_N_STEPS; i++)
    g_clear_pointer(&status[i].reason, g_free);
}

static void set(AdStepStatus *s, AdStepState state, char *reason)
{
  s->state = state;
  g_free(s->reason);
  s->reason = reason;
}

static gboolean calibration_state(AdDb *db, gint64 session_id, AdStepStatus *s, GError **error)
{
  g_autoptr(GPtrArray) cameras = ad_camera_list(db, session_id, error);
  if (!cameras)
    return FALSE;
  guint calibrated = 0;
  double worst_mm = -1.0; /* largest known 3D error, mm; < 0 while none is known */
  for (guint i = 0; i < cameras->len; i++) {
    const AdCamera *c = cameras->pdata[i];
    g_autoptr(GError) local = NULL;
    g_autoptr(AdCalibration) k = ad_calibration_latest(db, c->id, &local);
    if (!k) {
      if (!g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND)) {
        g_propagate_error(error, g_steal_pointer(&local));
        return FALSE;
      }
      continue;
    }
    calibrated++;
    if (isfinite(k->error_3d_mm) && k->error_3d_mm > AD_CALIBRATION_ACCEPTABLE_MM) {
      g_autofree char *mm = ad_format_number(k->error_3d_mm, 1);
      /* Translators: a calibration that needs redoing; "%d" is the camera
       * number (from 1), "%s mm" its 3D error (the number already with
       * the language's decimal separator). */
      set(s, AD_STEP_STATE_ATTENTION,
          g_strdup_printf(_("camera %d: 3D error %s mm"), c->camera_index + 1, mm));
      return TRUE;
    }
    if (isfinite(k->error_3d_mm) && (worst_mm < 0 || k->error_3d_mm > worst_mm))
      worst_mm = k->error_3d_mm;
  }
  if (calibrated == 0)
    set(s, AD_STEP_STATE_TODO, g_strdup(_("No camera calibrated yet")));
  else if (calibrated < 2 || calibrated < cameras->len)
    set(s, AD_STEP_STATE_TODO,
        /* Translators: %u of %u cameras calibrated. */
        g_strdup_printf(_("%u of %u cameras calibrated; two are needed"), calibrated,
                        MAX(cameras->len, 2u)));
  else if (worst_mm < 0)
    set(s, AD_STEP_STATE_DONE,
        g_strdup_printf(ngettext("%u camera calibrated", "%u cameras calibrated", calibrated),
                        calibrated));
  else {
    g_autofree char *mm = ad_format_number(worst_mm, 2);
    set(s, AD_STEP_STATE_DONE,
        /* Translators: all cameras calibrated; "%s mm" is the largest 3D
         * error (the number already with the decimal separator). */
        g_strdup_printf(ngettext("%u camera, 3D error up to %s mm",
                                 "%u cameras, 3D error up to %s mm", calibrated),
                        calibrated, mm));
  }
  return TRUE;
}

/* Share of the positions to digitise held by a trial with videos. */
#define AD_DIGITISED_ENOUGH 0.9

/* The share (0…1) of video trial t's marker positions — the markers its
 * kind digitises (all for a static trial, the dynamic ones otherwise, as
 * the digitiser lists them) × frames × videos — that hold one of its
 * n_points points; 1 when there is nothing to count (no videos, frames or
 * protocol). */
static double digitised_share(AdDb *db, const AdTrial *t, gint64 n_points)
{
  if (!t->videos || t->videos->len == 0 || t->frame_count <= 0)
    return 1.0;
  g_autoptr(AdMarkerProtocol) p =
      t->protocol_id > 0 ? ad_marker_protocol_get(db, t->protocol_id, NULL)
                         : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  if (!p)
    return 1.0;
  guint n_markers = 0;
  for (guint i = 0; i < p->markers->len; i++)
    n_markers += t->kind == AD_TRIAL_STATIC || g_array_index(p->markers, AdProtocolMarker, i).dynamic;
  double all = (double)n_markers * t->frame_count * t->videos->len;
  return all > 0 ? MIN(1.0, (double)n_points / all) : 1.0;
}

/* The label of the first marker of static trial t (a static trial
 * digitises every marker of its protocol) that no frame holds in two of
 * its cameras — measured points only, as reconstruction reads them
 * (ad_points_get leaves the uncertain ones out; hidden ones do not count)
 * — or NULL when each has such a frame or nothing can be told (fewer than
 * two videos, no protocol). Such a marker makes the analysis fail ("is
 * missing in every frame", core pose/static_trial.c), so the session is
 * not ready (look18 read "Ready to analyse" with SHO never placed). */
static char *static_marker_missing(AdDb *db, const AdTrial *t)
{
  if (!t->videos || t->videos->len < 2 || t->frame_count <= 0)
    return NULL;
  g_autoptr(AdMarkerProtocol) p =
      t->protocol_id > 0 ? ad_marker_protocol_get(db, t->protocol_id, NULL)
                         : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  if (!p || p->markers->len == 0)
    return NULL;
  g_autofree gint64 *cams = g_new(gint64, t->videos->len);
  for (guint v = 0; v < t->videos->len; v++)
    cams[v] = g_array_index(t->videos, AdTrialVideo, v).camera_id;
  g_autofree int *two = g_new(int, p->markers->len);
  if (!ad_point_views_count(db, t->id, cams, t->videos->len, p, t->frame_count, two, NULL, NULL))
    return NULL;
  for (guint i = 0; i < p->markers->len; i++)
    if (two[i] == 0)
      return g_strdup(g_array_index(p->markers, AdProtocolMarker, i).label);
  return NULL;
}

/* "63 % of the positions digitised" (never "0 %" for a started trial). */
static char *share_text(double share)
{
  if (share < 0.01)
    /* xgettext:no-c-format */
    return g_strdup(_("Under 1 % of the positions digitised"));
  /* Translators: how much of a trial's markers' positions hold a point. */
  return g_strdup_printf(_("%.0f %% of the positions digitised"), floor(100.0 * share));
}

gboolean ad_session_state_can_analyse(AdStepState calibration, AdStepState static_trial,
                                      AdStepState dynamic_trials)
{
  return calibration == AD_STEP_STATE_DONE && static_trial != AD_STEP_STATE_TODO &&
         dynamic_trials != AD_STEP_STATE_TODO;
}

static gboolean compute(AdDb *db, gint64 session_id, AdStepStatus out[AD_N_STEPS],
                        gboolean *ready, GError **error)
{
  g_return_val_if_fail(db != NULL, FALSE);
  AdStepStatus st[AD_N_STEPS] = {{AD_STEP_STATE_TODO, NULL}};
  if (!calibration_state(db, session_id, &st[AD_STEP_CALIBRATION], error))
    return FALSE;
  gboolean calibrated = st[AD_STEP_CALIBRATION].state == AD_STEP_STATE_DONE;
  /* formats: trials whose 3D markers were imported (C3D/TRC) need none. */
  gboolean imported = FALSE;
  if (!calibrated && ad_session_markers_imported(db, session_id, &imported, NULL) && imported) {
    set(&st[AD_STEP_CALIBRATION], AD_STEP_STATE_DONE,
        g_strdup(_("Not needed: the trials' 3D markers were imported")));
    calibrated = TRUE;
  }

  g_autoptr(GPtrArray) trials = ad_trial_list(db, session_id, error);
  if (!trials) {
    ad_step_status_clear(st);
    return FALSE;
  }
  guint n_static = 0, n_dynamic = 0, n_analysed = 0;
  guint static_digitised = 0, dynamic_digitised = 0; /* trials with points */
  guint static_imported = 0, dynamic_imported = 0;   /* of those, 3D markers from a file */
  double static_share = 1.0, dynamic_share = 1.0;     /* the least digitised one's */
  guint dynamic_partial = 0;                          /* started, under the bar */
  guint static_empty = 0, dynamic_empty = 0;          /* neither videos nor 3D markers */
  g_autofree char *missing = NULL;       /* the latest static trial's marker never */
  g_autofree char *missing_trial = NULL; /* in two cameras, and that trial's title */
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    gint64 n_points = ad_points_count(db, t->id, error);
    if (n_points < 0) {
      ad_step_status_clear(st);
      return FALSE;
    }
    /* A trial without videos has nothing to digitise: it is done when its
     * 3D markers came from a file (or it holds points, stored without
     * their videos), and empty otherwise. */
    gboolean from_file = FALSE, empty = FALSE;
    if (!t->videos || t->videos->len == 0) {
      if (!ad_trial_has_markers(db, t->id, &from_file, error)) {
        ad_step_status_clear(st);
        return FALSE;
      }
      if (from_file)
        n_points = MAX(n_points, 1);
      empty = n_points == 0;
    }
    double share = n_points > 0 ? digitised_share(db, t, n_points) : 0.0;
    if (t->kind == AD_TRIAL_STATIC) {
      n_static++;
      static_empty += empty;
      static_digitised += n_points > 0;
      static_imported += from_file;
      if (n_points > 0)
        static_share = MIN(static_share, share);
      /* the latest static trial is the one analysed (ad-analyse-job.c) */
      g_clear_pointer(&missing, g_free);
      g_clear_pointer(&missing_trial, g_free);
      if (n_points > 0 && !from_file && (missing = static_marker_missing(db, t)))
        missing_trial = ad_trial_title(t, trials);
      continue;
    }
    n_dynamic++;
    dynamic_empty += empty;
    dynamic_digitised += n_points > 0;
    dynamic_imported += from_file;
    if (n_points > 0 && share < AD_DIGITISED_ENOUGH) {
      dynamic_partial++;
      dynamic_share = MIN(dynamic_share, share);
    }
    g_autoptr(GPtrArray) analyses = ad_analysis_list(db, t->id, error);
    if (!analyses) {
      ad_step_status_clear(st);
      return FALSE;
    }
    if (analyses->len > 0)
      n_analysed++;
  }
  g_autoptr(GPtrArray) reports = ad_report_list(db, session_id, error);
  if (!reports) {
    ad_step_status_clear(st);
    return FALSE;
  }

  if (static_digitised > 0 && static_share < AD_DIGITISED_ENOUGH)
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_ATTENTION, share_text(static_share));
  else if (missing)
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_ATTENTION,
        /* Translators: %s is a marker's label ("SHO"): no frame of the
         * static trial has it placed in two cameras. */
        g_strdup_printf(_("%s is not placed in two cameras in any frame"), missing));
  else if (static_digitised > 0 && static_imported == static_digitised)
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_DONE, g_strdup(_("3D markers imported")));
  else if (static_digitised > 0)
    /* Translators: the static trial's markers are placed in its videos
     * ("recorded" would only mean that its videos were chosen). */
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_DONE, g_strdup(_("Digitised")));
  else if (n_static > 0 && static_empty == n_static)
    /* Translators: the static trial was made without videos and without
     * a C3D/TRC file: there is nothing to digitise or analyse yet. */
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_TODO, g_strdup(_("No videos or 3D markers yet")));
  else if (n_static > 0)
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_TODO, g_strdup(_("Videos only: digitise it")));
  else
    set(&st[AD_STEP_STATIC_TRIAL], AD_STEP_STATE_TODO,
        g_strdup(calibrated ? _("No static trial yet") : _("Waits for the calibration")));

  if (dynamic_empty > 0)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_TODO,
        /* Translators: dynamic trials made without videos and without a
         * C3D/TRC file (nothing to digitise or analyse). */
        g_strdup_printf(ngettext("%u trial has no videos or 3D markers",
                                 "%u trials have no videos or 3D markers", dynamic_empty),
                        dynamic_empty));
  else if (n_dynamic > 0 && dynamic_digitised < n_dynamic)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_TODO,
        /* Translators: dynamic trials with digitised points, of all of them. */
        g_strdup_printf(_("%u of %u trials digitised"), dynamic_digitised, n_dynamic));
  else if (n_dynamic == 1 && dynamic_partial == 1)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_ATTENTION, share_text(dynamic_share));
  else if (dynamic_partial > 0)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_ATTENTION,
        /* Translators: dynamic trials digitised in full (90 % of their
         * markers' positions or more), of all of them. */
        g_strdup_printf(_("%u of %u trials fully digitised"), n_dynamic - dynamic_partial,
                        n_dynamic));
  else if (n_dynamic > 0 && dynamic_imported == 0)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_DONE,
        /* Translators: every dynamic trial's markers are placed in its videos. */
        g_strdup_printf(ngettext("%u trial digitised", "%u trials digitised", n_dynamic),
                        n_dynamic));
  else if (n_dynamic > 0 && dynamic_imported == n_dynamic)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_DONE,
        /* Translators: every dynamic trial's 3D markers came from a C3D or TRC file. */
        g_strdup_printf(ngettext("%u trial imported", "%u trials imported", n_dynamic),
                        n_dynamic));
  else if (n_dynamic > 0)
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_DONE,
        /* Translators: dynamic trials digitised in the window, then those
         * whose 3D markers came from a file. */
        g_strdup_printf(_("%u digitised, %u imported"), n_dynamic - dynamic_imported,
                        dynamic_imported));
  else
    set(&st[AD_STEP_DYNAMIC_TRIALS], AD_STEP_STATE_TODO, g_strdup(_("No trial recorded yet")));

  if (n_dynamic > 0 && n_analysed == n_dynamic)
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_DONE,
        g_strdup_printf(ngettext("%u trial analysed", "%u trials analysed", n_analysed),
                        n_analysed));
  else if (n_analysed > 0)
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_TODO,
        /* Translators: some of the dynamic trials are analysed. */
        g_strdup_printf(_("%u of %u trials analysed"), n_analysed, n_dynamic));
  else if (calibrated && static_digitised > 0 && dynamic_digitised > 0 && missing)
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_ATTENTION,
        /* Translators: the first %s is the static trial's title ("Static
         * trial"), the second a marker's label ("SHO"); the analysis
         * cannot start until that marker is placed. */
        g_strdup_printf(_("%s: place %s in two cameras first"), missing_trial, missing));
  else if (calibrated && static_digitised > 0 && dynamic_digitised > 0)
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_TODO, g_strdup(_("Ready to analyse")));
  else if (n_static > 0 && n_dynamic > 0)
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_TODO,
        g_strdup(calibrated ? _("Needs the trials digitised") : _("Waits for the calibration")));
  else
    set(&st[AD_STEP_ANALYSIS], AD_STEP_STATE_TODO,
        g_strdup(_("Needs a static and a dynamic trial")));

  if (ready)
    *ready = calibrated && static_digitised > 0 && dynamic_digitised > 0 && !missing;

  if (reports->len > 0) {
    const AdReport *r = reports->pdata[reports->len - 1];
    g_autofree char *date = NULL;
    if (r->created_at && strlen(r->created_at) >= 10) {
      g_autofree char *day = g_strndup(r->created_at, 10);
      date = ad_format_date(day);
    }
    set(&st[AD_STEP_REPORT], AD_STEP_STATE_DONE,
        /* Translators: %s is the date the report was made. */
        date ? g_strdup_printf(_("Made on %s"), date) : g_strdup(_("Made")));
  } else {
    set(&st[AD_STEP_REPORT], AD_STEP_STATE_TODO,
        g_strdup(st[AD_STEP_ANALYSIS].state == AD_STEP_STATE_DONE ? _("Ready to write")
                                                                   : _("Needs an analysis")));
  }
  for (int i = 0; i < AD_N_STEPS; i++) {
    g_free(out[i].reason);
    out[i] = st[i];
  }
  return TRUE;
}

gboolean ad_session_state_compute(AdDb *db, gint64 session_id, AdStepStatus out[AD_N_STEPS],
                                  GError **error)
{
  return compute(db, session_id, out, NULL, error);
}

gboolean ad_session_state_ready_to_analyse(AdDb *db, gint64 session_id)
{
  AdStepStatus st[AD_N_STEPS] = {{AD_STEP_STATE_TODO, NULL}};
  gboolean ready = FALSE;
  if (!compute(db, session_id, st, &ready, NULL))
    return FALSE;
  ad_step_status_clear(st);
  return ready;
}
