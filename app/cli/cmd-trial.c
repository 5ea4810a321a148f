/* cmd-trial.c — `armdyn-cli trial add|list|show`: the static and dynamic
 * trials of a session in the store, with their videos (path and SHA-256),
 * so that `reconstruct --trial` and `analyse --trial` have somewhere to
 * read from and write to. */
#include "cli-db.h"
#include "cli-trial-import.h"

#include <string.h>

#define CMD "trial"
#define MAX_VIDEOS 16

static void usage(FILE *out)
{
  fputs(_("usage: armdyn-cli [--db FILE] trial add --session ID --kind static|dynamic --rate HZ\n"
          "                 [--frames N] [--label TEXT] [--notes TEXT]\n"
          "                 [--video FILE[@OFFSET]]…   one per camera, in camera order; the\n"
          "                                            file's SHA-256 is stored with it\n"
          "       armdyn-cli trial list --session ID [--csv]\n"
          "'add' prints the new trial's id. Cameras 1, 2, … of the session are created when\n"
          "missing. OFFSET is the video frame showing trial frame 0 (default 0).\n"),
        out);
  fputs(_("       armdyn-cli trial import --session ID --kind static|dynamic --markers FILE\n"
          "                 [--map map.csv] [--label TEXT]\n"
          "'import' stores the 3D markers of a C3D or TRC file (read by content) as a new\n"
          "trial and prints its id; the map renames the file's markers\n"
          "(name_in_file,protocol_marker). Such a trial is analysed without digitising.\n"),
        out);
  fputs(_("--protocol FILE (add, import): the trial's marker protocol (role,marker as for\n"
          "'analyse --protocol': 3–32 markers per segment, thorax, shoulder_method), stored\n"
          "under the file's name; default the store's armdyn-default.\n"),
        out);
}

static int cmd_add(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--session", NULL, FALSE}, {"--kind", NULL, FALSE}, {"--rate", NULL, FALSE},
                  {"--frames", NULL, FALSE},  {"--label", NULL, FALSE}, {"--notes", NULL, FALSE},
                  {"--protocol", NULL, FALSE}};
  const char *videos[MAX_VIDEOS];
  int n_videos = 0;
  /* --video repeats: take those out first, parse the rest. */
  char **rest = g_new0(char *, (gsize)argc + 1);
  int n_rest = 0;
  for (int i = 0; i < argc; i++) {
    if (strcmp(argv[i], "--video") == 0) {
      const char *v = ad_cli_value(CMD, argc, argv, &i);
      if (!v || n_videos == MAX_VIDEOS) {
        if (v)
          ad_cli_error(CMD, _("at most %d videos"), MAX_VIDEOS);
        g_free(rest);
        return 2;
      }
      videos[n_videos++] = v;
    } else {
      rest[n_rest++] = argv[i];
    }
  }
  int rc = ad_cli_parse(CMD, n_rest, rest, 2, o, G_N_ELEMENTS(o), NULL, 0, NULL, 0, NULL);
  g_free(rest);
  if (rc)
    return rc;
  if (!o[0].seen || !o[1].seen || !o[2].seen) {
    ad_cli_error(CMD, _("add: --session, --kind and --rate are required (see --help)"));
    return 2;
  }
  g_autoptr(AdTrial) t = ad_trial_new();
  if (!ad_cli_parse_id(CMD, "--session", o[0].value, &t->session_id))
    return 2;
  if (strcmp(o[1].value, "static") == 0) {
    t->kind = AD_TRIAL_STATIC;
  } else if (strcmp(o[1].value, "dynamic") == 0) {
    t->kind = AD_TRIAL_DYNAMIC;
  } else {
    ad_cli_error(CMD, _("--kind: '%s' is not static or dynamic"), o[1].value);
    return 2;
  }
  if (!ad_cli_parse_double(CMD, "--rate", o[2].value, &t->frame_rate_hz))
    return 2;
  if (o[3].seen) {
    /* A whole number: 2.5 is not silently made 2, nor 1e12 an overflow. */
    guint64 frames = 0;
    if (!g_ascii_string_to_unsigned(o[3].value, 10, 0, G_MAXINT, &frames, NULL)) {
      ad_cli_error(CMD, _("--frames: '%s' is not a whole number of frames (0 to %d)"),
                   o[3].value, G_MAXINT);
      return 2;
    }
    t->frame_count = (int)frames;
  }
  t->label = o[4].seen ? g_strdup(o[4].value) : NULL;
  t->notes = o[5].seen ? g_strdup(o[5].value) : NULL;
  AdDb *db = ad_cli_db_open(CMD, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  AdMarkerProtocol *proto = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  t->protocol_id = proto ? proto->id : 0;
  ad_marker_protocol_free(proto);
  gboolean ok = ad_db_transaction_begin(db, &err);
  if (ok && o[6].seen)
    ok = (t->protocol_id = ad_cli_protocol_store(db, o[6].value, &err)) > 0;
  for (int c = 0; ok && c < n_videos; c++) {
    gchar *path = g_strdup(videos[c]);
    int offset = 0;
    char *at = strrchr(path, '@');
    if (at && at[1]) {
      char *end = NULL;
      long v = strtol(at + 1, &end, 10);
      if (*end == '\0') {
        *at = '\0';
        offset = (int)v;
      }
    }
    gchar *hash = ad_file_sha256(path, &err);
    gint64 cam = hash ? ad_cli_db_camera(db, t->session_id, c, path, &err) : 0;
    ok = cam > 0;
    if (ok)
      ad_trial_add_video(t, cam, path, hash, offset);
    g_free(hash);
    g_free(path);
  }
  gint64 id = ok ? ad_trial_add(db, t, &err) : 0;
  ok = ad_db_transaction_end(db, id > 0, &err) && id > 0;
  if (!ok)
    rc = ad_cli_db_fail(CMD, db, NULL, err);
  else
    printf("%lld\n", (long long)id);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

static int cmd_list(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--session", NULL, FALSE}};
  AdCliOpt f[] = {{"--csv", NULL, FALSE}};
  int rc = ad_cli_parse(CMD, argc, argv, 2, o, 1, f, 1, NULL, 0, NULL);
  if (rc)
    return rc;
  gint64 sid = 0;
  if (!o[0].seen) {
    ad_cli_error(CMD, _("list: --session is required (see --help)"));
    return 2;
  }
  if (!ad_cli_parse_id(CMD, "--session", o[0].value, &sid))
    return 2;
  AdDb *db = ad_cli_db_open(CMD, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  /* An unknown session is an error, not an empty list: a typo must show. */
  AdSession *session = ad_session_get(db, sid, &err);
  GPtrArray *list = session ? ad_trial_list(db, sid, &err) : NULL;
  ad_session_free(session);
  if (!list) {
    rc = ad_cli_db_fail(CMD, db, NULL, err);
  } else {
    if (f[0].seen)
      puts("id,session_id,kind,label,frame_rate_hz,frame_count,points,analyses,videos");
    else if (list->len == 0)
      puts(_("No trials."));
    for (guint i = 0; i < list->len; i++) {
      const AdTrial *t = list->pdata[i];
      gint64 points = ad_points_count(db, t->id, NULL);
      GPtrArray *an = ad_analysis_list(db, t->id, NULL);
      guint n_an = an ? an->len : 0;
      if (an)
        g_ptr_array_unref(an);
      GString *vids = g_string_new(NULL);
      for (guint k = 0; k < t->videos->len; k++)
        g_string_append_printf(vids, "%s%s", k ? " " : "",
                               g_array_index(t->videos, AdTrialVideo, k).video_path);
      if (f[0].seen) {
        char num[4][32];
        g_snprintf(num[0], 32, "%lld", (long long)t->id);
        g_snprintf(num[1], 32, "%lld", (long long)t->session_id);
        g_ascii_dtostr(num[2], 32, t->frame_rate_hz);
        g_snprintf(num[3], 32, "%d", t->frame_count);
        ad_cli_csv_field(stdout, num[0], FALSE);
        ad_cli_csv_field(stdout, num[1], FALSE);
        ad_cli_csv_field(stdout, t->kind == AD_TRIAL_STATIC ? "static" : "dynamic", FALSE);
        ad_cli_csv_field(stdout, t->label, FALSE);
        ad_cli_csv_field(stdout, num[2], FALSE);
        ad_cli_csv_field(stdout, num[3], FALSE);
        printf("%lld,%u,", (long long)points, n_an);
        ad_cli_csv_field(stdout, vids->str, TRUE);
      } else {
        /* TRANSLATORS: id, kind, frame rate in Hz, frames, digitised points, analyses, label */
        printf(_("%6lld  %-7s  %.2f Hz  %d frames  %lld points  %u analyses  %s\n"),
               (long long)t->id, t->kind == AD_TRIAL_STATIC ? _("static") : _("dynamic"),
               t->frame_rate_hz, t->frame_count, (long long)points, n_an,
               t->label ? t->label : "");
      }
      g_string_free(vids, TRUE);
    }
    g_ptr_array_unref(list);
  }
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

int ad_cli_trial(const AdCliGlobal *g, int argc, char **argv)
{
  static const AdCliSubcommand subs[] = {
    {"add", cmd_add},
    {"list", cmd_list},
    {"import", ad_cli_trial_import}, /* formats: cmd-trial-import.c */
  };
  return ad_cli_dispatch(CMD, g, argc, argv, subs, G_N_ELEMENTS(subs), usage);
}
