/* cli-db.c — helpers of the database commands (see cli-db.h). */
#include "cli-db.h"

#include <string.h>

AdDb *ad_cli_db_open(const char *command, const AdCliGlobal *g, AdDbOpenFlags flags)
{
  gchar *path = ad_db_resolve_path(g->db_path);
  if (!(flags & AD_DB_OPEN_CREATE) && !g_file_test(path, G_FILE_TEST_EXISTS)) {
    /* Reading never creates a file: a mistyped --db must not look like an
     * empty store. */
    ad_cli_error(command, _("%s: no database there yet — check --db or ARMDYN_DB; "
                            "'armdyn-cli patient add' creates one"), path);
    g_free(path);
    return NULL;
  }
  GError *err = NULL;
  AdDb *db = ad_db_open(path, flags, &err);
  if (!db)
    ad_cli_db_fail(command, NULL, path, err);
  g_clear_error(&err);
  g_free(path);
  return db;
}

int ad_cli_dispatch(const char *command, const AdCliGlobal *g, int argc, char **argv,
                    const AdCliSubcommand *subs, gsize n_subs, void (*usage)(FILE *out))
{
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0) {
      usage(stdout);
      return 0;
    }
  for (gsize i = 0; i < n_subs; i++)
    if (strcmp(argv[1], subs[i].name) == 0)
      return subs[i].fn(g, argc, argv);
  ad_cli_error(command, _("unknown subcommand '%s' (see --help)"), argv[1]);
  return 2;
}

int ad_cli_db_fail(const char *command, AdDb *db, const char *path, GError *error)
{
  const char *file = db ? ad_db_get_path(db) : path;
  const char *msg = error ? error->message : _("unknown error");
  if (file && !g_str_has_prefix(msg, file))
    ad_cli_error(command, "%s: %s", file, msg);
  else
    ad_cli_error(command, "%s", msg);
  return 1;
}

static AdCliOpt *find_opt(AdCliOpt *opts, gsize n, const char *name)
{
  for (gsize i = 0; i < n; i++)
    if (strcmp(opts[i].name, name) == 0)
      return &opts[i];
  return NULL;
}

int ad_cli_parse(const char *command, int argc, char **argv, int first, AdCliOpt *opts,
                 gsize n_opts, AdCliOpt *flags, gsize n_flags, const char **positional,
                 int max_positional, int *n_positional)
{
  int np = 0;
  for (int i = first; i < argc; i++) {
    const char *a = argv[i];
    if (a[0] == '-' && a[1] == '-' && a[2]) {
      AdCliOpt *o = find_opt(opts, n_opts, a);
      if (o) {
        const char *v = ad_cli_value(command, argc, argv, &i);
        if (!v)
          return 2;
        o->value = v;
        o->seen = TRUE;
        continue;
      }
      AdCliOpt *f = flags ? find_opt(flags, n_flags, a) : NULL;
      if (f) {
        f->seen = TRUE;
        continue;
      }
      ad_cli_error(command, _("unknown option %s (see --help)"), a);
      return 2;
    }
    if (np >= max_positional) {
      ad_cli_error(command, _("unexpected argument '%s' (see --help)"), a);
      return 2;
    }
    positional[np++] = a;
  }
  if (n_positional)
    *n_positional = np;
  return 0;
}

gboolean ad_cli_parse_double(const char *command, const char *option, const char *text,
                             double *out)
{
  gchar *end = NULL;
  double v = g_ascii_strtod(text, &end);
  if (!*text || *end) {
    ad_cli_error(command, _("%s: '%s' is not a number"), option, text);
    return FALSE;
  }
  *out = v;
  return TRUE;
}

gboolean ad_cli_parse_id(const char *command, const char *what, const char *text, gint64 *out)
{
  gchar *end = NULL;
  gint64 v = g_ascii_strtoll(text, &end, 10);
  if (!*text || *end || v <= 0) {
    ad_cli_error(command, _("%s: '%s' is not an id (a positive whole number)"), what, text);
    return FALSE;
  }
  *out = v;
  return TRUE;
}

void ad_cli_csv_field(FILE *out, const char *text, gboolean last)
{
  if (text && strpbrk(text, ",\"\r\n")) {
    fputc('"', out);
    for (const char *c = text; *c; c++) {
      if (*c == '"')
        fputc('"', out);
      fputc(*c, out);
    }
    fputc('"', out);
  } else if (text) {
    fputs(text, out);
  }
  fputc(last ? '\n' : ',', out);
}
