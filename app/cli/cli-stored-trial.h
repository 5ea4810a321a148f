/* cli-stored-trial.h — `armdyn-cli analyse --trial ID --static-trial ID`
 * without --markers/--static: the two trials' markers from the store (a
 * digitised trial's points reconstructed with its session's calibration, or
 * imported markers; db ad-trial-markers.h), the trial's marker protocol, and
 * the bands from every source that input allows — for digitised trials the
 * calibration's error too (db ad-trial-unc.h), which a marker file cannot
 * carry.
 */
#ifndef ARMDYN_CLI_STORED_TRIAL_H
#define ARMDYN_CLI_STORED_TRIAL_H

#include "cli-db.h"
#include "cli-uncertainty.h"

typedef struct {
  AdDb *db;
  gint64 session_id;
  AdCalib calib;
  gboolean have_calib;  /* the trials are digitised: calib holds the session's cameras */
  double *uv_s, *uv_d;  /* their 2D observations (frames × markers × cameras × 2 px) */
} AdCliStoredTrial;

/* Loads dynamic trial `trial_id` and static trial `static_id` (same session)
 * into *st and *dy; without --protocol (protocol_given 0) o->protocol is the
 * trial's. Exit status 0, or 1 after printing the error. */
int ad_cli_stored_trial_load(const AdCliGlobal *g, const char *cmd, gint64 trial_id,
                             gint64 static_id, int protocol_given, AdAnalysisOptions *o,
                             AdCliStoredTrial *s, AdTrc **st, AdTrc **dy);

/* The bands of analysis a of the loaded trials (ad_cli_unc_run's options and
 * printing); the sources default to all the input allows. */
int ad_cli_stored_trial_unc_run(AdUncResult **out, const char *cmd, const AdCliUncOptions *u,
                                const AdCliStoredTrial *s, const AdAnalysis *a,
                                const AdTrc *st, const AdTrc *dy, const AdAnalysisOptions *o);

void ad_cli_stored_trial_clear(AdCliStoredTrial *s);

#endif
