/* cli-db.h — what the database commands of armdyn-cli share: opening the
 * store named by --db / ARMDYN_DB / the default, reporting a GError the
 * CLI way, option tables and CSV output. */
#ifndef ARMDYN_CLI_DB_H
#define ARMDYN_CLI_DB_H

#include "cli.h"

#include "armdyn-db.h"

#include <stdio.h>

/* Opens the store for `command`; prints the error and returns NULL on
 * failure. */
AdDb *ad_cli_db_open(const char *command, const AdCliGlobal *g, AdDbOpenFlags flags);

/* Prints "armdyn-cli COMMAND: FILE: reason" (the file only when the
 * message does not already start with it) and returns the exit status:
 * 1 for every store error (bad input, damaged file, busy…). */
int ad_cli_db_fail(const char *command, AdDb *db, const char *path, GError *error);

/* A named option with a string value; `seen` tells whether it was given. */
typedef struct {
  const char *name;  /* "--mass" */
  const char *value; /* points into argv */
  gboolean seen;
} AdCliOpt;

/* Parses argv[first..] against opts (values) and flags (booleans, may be
 * NULL); positional arguments go to `positional` (up to max_positional).
 * Returns 0, or 2 after printing a usage error. */
int ad_cli_parse(const char *command, int argc, char **argv, int first, AdCliOpt *opts,
                 gsize n_opts, AdCliOpt *flags, gsize n_flags, const char **positional,
                 int max_positional, int *n_positional);

/* Strict number parsing for options: FALSE (after a usage message) when
 * `text` is not entirely a number. */
gboolean ad_cli_parse_double(const char *command, const char *option, const char *text,
                             double *out);
gboolean ad_cli_parse_id(const char *command, const char *what, const char *text, gint64 *out);

/* CSV (RFC 4180): fields quoted when they hold a comma, quote or line
 * break; NULL is an empty field. `last` ends the record. */
void ad_cli_csv_field(FILE *out, const char *text, gboolean last);

#endif
