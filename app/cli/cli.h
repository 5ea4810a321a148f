/* cli.h — armdyn-cli: every workflow step as a command.
 *
 * Each command lives in its own file cmd-<name>.c and has the signature of
 * AdCliCommandFn: argv[0] is the command name; it returns the process exit
 * status (0 success, 1 bad input or failure, 2 usage error) and writes
 * errors to stderr as "armdyn-cli <command>: <file>:<line>: <reason>".
 */
#ifndef ARMDYN_CLI_H
#define ARMDYN_CLI_H

#include <libintl.h>

/* Every message a person reads goes through gettext (po/). */
#define _(s) gettext(s)
#define N_(s) (s)

typedef struct {
  const char *db_path; /* --db FILE or ARMDYN_DB, NULL for the default */
} AdCliGlobal;

typedef int (*AdCliCommandFn)(const AdCliGlobal *g, int argc, char **argv);

/* Command implementations (one per cmd-*.c). */
/* core-dynamics */
int ad_cli_demo(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_invdyn(const AdCliGlobal *g, int argc, char **argv);

/* calibrate-reconstruct */
int ad_cli_calibrate(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_reconstruct(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_synth_cameras(const AdCliGlobal *g, int argc, char **argv);

/* motion-analysis */
int ad_cli_analyse(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_synth(const AdCliGlobal *g, int argc, char **argv);

/* database */
int ad_cli_patient(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_session(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_backup(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_restore(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_check(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_trial(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_audit(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_demo_db(const AdCliGlobal *g, int argc, char **argv);

/* video-tracking */
int ad_cli_video(const AdCliGlobal *g, int argc, char **argv);
int ad_cli_track(const AdCliGlobal *g, int argc, char **argv);
/* `track` with two videos (cmd-track-pair.c): both cameras tracked together. */
int ad_cli_track_pair(const char *const video[2], const char *const seed[2],
                      const char *const out[2], const char *calib_path, long offset, long from,
                      long to, int backward);
int ad_cli_sync(const AdCliGlobal *g, int argc, char **argv);

/* report */
int ad_cli_report(const AdCliGlobal *g, int argc, char **argv);

/* results */
int ad_cli_plot(const AdCliGlobal *g, int argc, char **argv);

/* formats */
int ad_cli_convert(const AdCliGlobal *g, int argc, char **argv);


/* Shared helpers (cli-util.c). */
void ad_cli_error(const char *command, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Returns the value following option `name` at argv[*i] (advancing *i), or
 * NULL after printing a usage error when it is missing. */
const char *ad_cli_value(const char *command, int argc, char **argv, int *i);

#endif
