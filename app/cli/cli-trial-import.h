/* cli-trial-import.h — `armdyn-cli trial import` (cmd-trial-import.c). */
#ifndef ARMDYN_CLI_TRIAL_IMPORT_H
#define ARMDYN_CLI_TRIAL_IMPORT_H

#include "cli.h"

int ad_cli_trial_import(const AdCliGlobal *g, int argc, char **argv);

/* `--protocol FILE` of `trial add` and `trial import` (issue 10): the
 * protocol file (role,marker; 3–32 markers per segment, thorax,
 * shoulder_method) stored under its file name without ".csv"
 * (ad_marker_protocol_store); its id, or 0 with error naming the file
 * and line. */
gint64 ad_cli_protocol_store(AdDb *db, const char *path, GError **error);

#endif
