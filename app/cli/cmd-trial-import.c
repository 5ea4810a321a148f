/* cmd-trial-import.c — `armdyn-cli trial import --session ID --kind
 * static|dynamic --markers FILE [--map map.csv] [--label TEXT]`: a marker
 * trial recorded by a motion-capture system (C3D or TRC, chosen by
 * content) becomes a trial of the session with its 3D markers in the store
 * (ad-trial-markers.h), analysed by the application's Analyse without
 * digitising. Prints the new trial's id. */
#include "cli-db.h"
#include "cli-trial-import.h"

#include <string.h>

#include "armdyn/markers.h"

#define CMD "trial"

gint64 ad_cli_protocol_store(AdDb *db, const char *path, GError **error)
{
  AdProtocol p;
  AdError err;
  if (ad_protocol_read(&p, path, &err) != AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s", err.message);
    return 0;
  }
  g_autofree gchar *base = g_path_get_basename(path);
  if (g_str_has_suffix(base, ".csv") && strlen(base) > 4)
    base[strlen(base) - 4] = '\0';
  return ad_marker_protocol_store(db, base, &p, error);
}

int ad_cli_trial_import(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--session", NULL, FALSE}, {"--kind", NULL, FALSE},
                  {"--markers", NULL, FALSE}, {"--map", NULL, FALSE},
                  {"--label", NULL, FALSE},   {"--protocol", NULL, FALSE}};
  int rc = ad_cli_parse(CMD, argc, argv, 2, o, G_N_ELEMENTS(o), NULL, 0, NULL, 0, NULL);
  if (rc)
    return rc;
  if (!o[0].seen || !o[1].seen || !o[2].seen) {
    ad_cli_error(CMD, "%s", _("import: --session, --kind and --markers are required (see --help)"));
    return 2;
  }
  gint64 session_id = 0;
  if (!ad_cli_parse_id(CMD, "--session", o[0].value, &session_id))
    return 2;
  AdTrialKind kind;
  if (strcmp(o[1].value, "static") == 0) {
    kind = AD_TRIAL_STATIC;
  } else if (strcmp(o[1].value, "dynamic") == 0) {
    kind = AD_TRIAL_DYNAMIC;
  } else {
    ad_cli_error(CMD, _("--kind: '%s' is not static or dynamic"), o[1].value);
    return 2;
  }
  const char *path = o[2].value;
  AdTrc *trc = NULL;
  AdMarkersFormat fmt = AD_MARKERS_UNKNOWN;
  AdError err;
  if (ad_markers_read(path, &trc, &fmt, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    return 1;
  }
  /* The names the file gives, kept beside the protocol's. */
  GPtrArray *in_file = g_ptr_array_new_with_free_func(g_free);
  for (size_t m = 0; m < trc->n_markers; m++)
    g_ptr_array_add(in_file, g_strdup(trc->names[m]));
  rc = 0;
  if (o[3].seen) {
    AdMarkerMap *map = NULL;
    if (ad_marker_map_read(o[3].value, &map, &err) != AD_OK ||
        ad_marker_map_apply(map, trc, path, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      rc = 1;
    }
    ad_marker_map_free(map);
  }
  AdDb *db = rc == 0 ? ad_cli_db_open(CMD, g, AD_DB_OPEN_DEFAULT) : NULL;
  if (rc == 0 && !db)
    rc = 1;
  if (db) {
    GError *e = NULL;
    gchar *abs = g_canonicalize_filename(path, NULL);
    /* the trial and its protocol (--protocol) in one transaction */
    gboolean ok = ad_db_transaction_begin(db, &e);
    gint64 pid = ok && o[5].seen ? ad_cli_protocol_store(db, o[5].value, &e) : 0;
    ok = ok && (!o[5].seen || pid > 0);
    gint64 id = ok ? ad_trial_import_markers(db, session_id, kind, o[4].seen ? o[4].value : NULL,
                                             trc, (const char *const *)in_file->pdata, abs,
                                             fmt == AD_MARKERS_C3D ? "c3d" : "trc", &e)
                   : 0;
    ok = id > 0 && (!o[5].seen || ad_trial_set_protocol(db, id, pid, &e));
    if (!ad_db_transaction_end(db, ok, ok ? &e : NULL) || !ok)
      id = 0;
    g_free(abs);
    if (id <= 0) {
      rc = ad_cli_db_fail(CMD, db, NULL, e);
    } else {
      printf("%lld\n", (long long)id);
      /* TRANSLATORS: on stderr after the new trial's id: frames, markers, rate, file */
      fprintf(stderr, _("imported %zu frames of %zu markers at %g Hz from %s\n"), trc->n_frames,
              trc->n_markers, trc->rate_hz, path);
    }
    g_clear_error(&e);
    ad_db_close(db);
  }
  g_ptr_array_unref(in_file);
  ad_trc_free(trc);
  return rc;
}
