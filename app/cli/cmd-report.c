/* cmd-report.c — `armdyn-cli report`: the printed report of a session as a
 * PDF (issue 14), headless, drawn by the same renderer as the Report
 * screen (ui/render/ad-report-doc.h), and recorded in the store's
 * `reports` table with its SHA-256.
 *
 * The same store, options and date printed give the same PDF byte for
 * byte: the date printed (footer and PDF creation date) is now, or
 * SOURCE_DATE_EPOCH when set (reproducible-builds convention).
 */
#include "cli-db.h"

#include "ad-report-doc.h"

#include <errno.h>
#include <locale.h>
#include <stdlib.h>
#include <string.h>

#define CMD "report"
#define MAX_TRIALS 64

static void usage(FILE *out)
{
  fputs(_("usage: armdyn-cli [--db FILE] report --session ID --out FILE.pdf [--lang en|it]\n"
          "                 [--trial ID]… [--workshop NAME] [--address TEXT] [--logo FILE]\n"
          "The report of the session's analysed dynamic trials (or of the trials given) on A4\n"
          "pages, in English or Italian, recorded in the database with its SHA-256.\n"
          "--workshop, --address and --logo make the page header (default: the session's\n"
          "workshop, no address, no logo). SOURCE_DATE_EPOCH sets the date printed.\n"),
        out);
}

/* Switches the catalogue of the messages to `lang` ("en" or "it"). */
static gboolean set_language(const char *lang)
{
  if (strcmp(lang, "en") != 0 && strcmp(lang, "it") != 0) {
    ad_cli_error(CMD, _("--lang must be en or it, not '%s'"), lang);
    return FALSE;
  }
  /* gettext ignores LANGUAGE in the plain C locale: use C.UTF-8 there. */
  const char *cur = setlocale(LC_MESSAGES, NULL);
  if (!cur || strcmp(cur, "C") == 0 || strcmp(cur, "POSIX") == 0)
    setlocale(LC_MESSAGES, "C.UTF-8");
  g_setenv("LANGUAGE", lang, TRUE);
  /* Re-setting the domain drops gettext's cache of translations. */
  textdomain(textdomain(NULL));
  /* A probe string of the report: untranslated means no Italian catalogue. */
  if (strcmp(lang, "it") == 0 && strcmp(gettext("Page %u of %u"), "Page %u of %u") == 0)
    fprintf(stderr, "%s",
            _("armdyn-cli report: warning: the Italian catalogue is not installed: the report "
              "is in English\n"));
  return TRUE;
}

static gint64 printed_at(void)
{
  const char *epoch = g_getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch)
    return -1;
  char *end;
  errno = 0;
  long long v = strtoll(epoch, &end, 10);
  if (errno || *end || v < 0) {
    ad_cli_error(CMD, _("SOURCE_DATE_EPOCH is not a number of seconds: '%s' (ignored)"), epoch);
    return -1;
  }
  return (gint64)v;
}

int ad_cli_report(const AdCliGlobal *g, int argc, char **argv)
{
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    }
  AdCliOpt o[] = {{"--session", NULL, FALSE},  {"--out", NULL, FALSE},
                  {"--lang", NULL, FALSE},     {"--workshop", NULL, FALSE},
                  {"--address", NULL, FALSE},  {"--logo", NULL, FALSE}};
  gint64 trials[MAX_TRIALS];
  gsize n_trials = 0;
  /* --trial repeats: take those out first, parse the rest. */
  g_autofree char **rest = g_new0(char *, (gsize)argc + 1);
  int n_rest = 0;
  for (int i = 0; i < argc; i++) {
    if (i > 0 && strcmp(argv[i], "--trial") == 0) {
      const char *v = ad_cli_value(CMD, argc, argv, &i);
      if (!v)
        return 2;
      if (n_trials == MAX_TRIALS) {
        ad_cli_error(CMD, _("at most %d trials"), MAX_TRIALS);
        return 2;
      }
      if (!ad_cli_parse_id(CMD, "--trial", v, &trials[n_trials++]))
        return 2;
    } else {
      rest[n_rest++] = argv[i];
    }
  }
  int rc = ad_cli_parse(CMD, n_rest, rest, 1, o, G_N_ELEMENTS(o), NULL, 0, NULL, 0, NULL);
  if (rc) {
    usage(stderr);
    return rc;
  }
  if (!o[0].seen || !o[1].seen) {
    ad_cli_error(CMD, _("--session and --out are required (see --help)"));
    return 2;
  }
  gint64 session_id;
  if (!ad_cli_parse_id(CMD, "--session", o[0].value, &session_id))
    return 2;
  if (o[2].seen && !set_language(o[2].value))
    return 2;

  AdDb *db = ad_cli_db_open(CMD, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  AdReportOptions opt = {o[3].value, o[4].value, o[5].value, printed_at()};
  GError *err = NULL;
  AdReportDoc *doc = ad_report_doc_load(db, session_id, trials, n_trials, &opt, &err);
  if (!doc) {
    rc = ad_cli_db_fail(CMD, db, NULL, err);
    g_clear_error(&err);
    ad_db_close(db);
    return rc;
  }
  const GPtrArray *warnings = ad_report_doc_warnings(doc);
  for (guint i = 0; i < warnings->len; i++)
    /* Translators: a warning of armdyn-cli report */
    fprintf(stderr, _("armdyn-cli %s: warning: %s\n"), CMD, (const char *)warnings->pdata[i]);
  gint64 report_id = 0;
  if (ad_report_doc_write_pdf(doc, o[1].value, &err))
    report_id = ad_report_add(db, session_id, o[1].value, &err);
  if (!report_id) {
    rc = ad_cli_db_fail(CMD, db, o[1].value, err);
  } else {
    guint n = ad_report_doc_n_pages(doc);
    /* Translators: file, number of pages, report id, session id */
    printf(ngettext("wrote %s (%u page), report %lld of session %lld\n",
                    "wrote %s (%u pages), report %lld of session %lld\n", n),
           o[1].value, n, (long long)report_id, (long long)session_id);
  }
  g_clear_error(&err);
  ad_report_doc_free(doc);
  ad_db_close(db);
  return rc;
}
