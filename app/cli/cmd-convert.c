/* cmd-convert.c — `armdyn-cli convert --in FILE --out FILE [--map map.csv]`:
 * marker trials between C3D and TRC (the input's format read from its
 * content, the output's from its extension; a C3D's events are kept when
 * the output is a C3D), and an analysis' torque CSV (`analyse --out`) to
 * OpenSim files: .mot with the joint angles (degrees), .sto with the
 * torques of eq. 30 and the clinical joint moments (N·m).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "armdyn/c3d.h"
#include "armdyn/csv.h"
#include "armdyn/markers.h"
#include "armdyn/mot.h"
#include "cli-markers.h"
#include "cli.h"

#define CMD "convert"

static void usage(FILE *f)
{
  fputs(_("usage: armdyn-cli convert --in FILE --out FILE [--map map.csv]\n"
          "  markers: C3D or TRC in (read by content), .c3d or .trc out (by extension);\n"
          "           --map renames the markers (name_in_file,protocol_marker)\n"
          "  results: the torque CSV of 'analyse --out' in, .mot (joint angles, degrees)\n"
          "           or .sto (torques and clinical joint moments, N·m) out\n"),
        f);
}

static const char *ext(const char *path)
{
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  return dot && (!slash || dot > slash) ? dot + 1 : "";
}

static int convert_markers(const char *in, const char *out, const char *map)
{
  const char *e = ext(out);
  int to_c3d = strcasecmp(e, "c3d") == 0;
  if (!to_c3d && strcasecmp(e, "trc") != 0) {
    ad_cli_error(CMD, _("%s: a marker file is written as .c3d or .trc"), out);
    return 2;
  }
  AdTrc *t = NULL;
  if (ad_cli_markers_load(CMD, in, map, &t) != 0)
    return 1;
  AdError err;
  AdStatus st;
  size_t n_events = 0;
  if (to_c3d) {
    /* Keep the events of a C3D input. */
    AdC3d *c = NULL;
    AdError e2;
    if (ad_c3d_read(in, &c, &e2) != AD_OK)
      c = NULL;
    n_events = c ? c->n_events : 0;
    st = ad_c3d_write(out, t, c ? c->events : NULL, n_events > 255 ? 255 : n_events, &err);
    ad_c3d_free(c);
  } else {
    st = ad_trc_write(out, t, "mm", &err);
  }
  if (st != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    ad_trc_free(t);
    return 1;
  }
  /* TRANSLATORS: frames, markers, events and the file written */
  printf(_("%zu frames of %zu markers and %zu events written to %s\n"), t->n_frames,
         t->n_markers, n_events, out);
  ad_trc_free(t);
  return 0;
}

static int is_torque(const char *h)
{
  static const char *const t[] = {"T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"};
  for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
    if (strcmp(h, t[i]) == 0)
      return 1;
  size_t n = strlen(h);
  return n > 3 && strcmp(h + n - 3, "_Nm") == 0;
}

static int is_angle(const char *h)
{
  size_t n = strlen(h);
  return n > 4 && strcmp(h + n - 4, "_deg") == 0;
}

static int convert_results(const char *in, const char *out)
{
  const char *e = ext(out);
  int mot = strcasecmp(e, "mot") == 0;
  if (!mot && strcasecmp(e, "sto") != 0) {
    ad_cli_error(CMD, _("%s: a results file is written as .mot or .sto (or give a C3D or TRC "
                        "file to --in)"),
                 out);
    return 2;
  }
  AdCsv *csv = NULL;
  AdError err;
  if (ad_csv_read(in, &csv, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    return 1;
  }
  int tcol = -1;
  if (ad_csv_require(csv, "t", &tcol, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    ad_csv_free(csv);
    return 1;
  }
  size_t nr = ad_csv_n_rows(csv), nc = ad_csv_n_cols(csv), k = 0;
  const char **names = malloc(nc * sizeof *names);
  size_t *cols = malloc(nc * sizeof *cols);
  double *time = malloc((nr ? nr : 1) * sizeof *time);
  double *data = malloc((nr ? nr : 1) * nc * sizeof *data);
  int rc = 0;
  if (!names || !cols || !time || !data) {
    ad_cli_error(CMD, "%s", _("out of memory"));
    rc = 1;
    goto done;
  }
  for (size_t c = 0; c < nc; c++) {
    const char *h = ad_csv_header(csv, c);
    if (mot ? is_angle(h) : is_torque(h)) {
      names[k] = h;
      cols[k++] = c;
    }
  }
  if (k == 0) {
    ad_cli_error(CMD, mot ? _("%s: no joint-angle column (…_deg): not a torque CSV of 'analyse'")
                          : _("%s: no torque column (T10x1 … or …_Nm): not a torque CSV of "
                              "'analyse'"),
                 in);
    rc = 1;
    goto done;
  }
  for (size_t r = 0; r < nr && rc == 0; r++) {
    if (ad_csv_double(csv, r, (size_t)tcol, &time[r], &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      rc = 1;
    }
    for (size_t j = 0; j < k && rc == 0; j++) {
      const char *s = ad_csv_text(csv, r, cols[j]);
      if (!s || !*s)
        data[r * k + j] = NAN; /* a frame the analysis excluded */
      else if (ad_csv_double(csv, r, cols[j], &data[r * k + j], &err) != AD_OK) {
        ad_cli_error(CMD, "%s", err.message);
        rc = 1;
      }
    }
  }
  if (rc == 0 &&
      ad_mot_write(out, mot ? "ArmDyn joint angles" : "ArmDyn joint torques and moments", mot,
                   time, nr, names, data, k, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    rc = 1;
  }
  if (rc == 0)
    /* TRANSLATORS: rows, columns and the file written */
    printf(_("%zu rows of %zu columns written to %s\n"), nr, k, out);
done:
  free(names);
  free(cols);
  free(time);
  free(data);
  ad_csv_free(csv);
  return rc;
}

int ad_cli_convert(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  const char *in = NULL, *out = NULL, *map = NULL;
  for (int i = 1; i < argc; i++) {
    const char *opt = argv[i];
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    const char *v = ad_cli_value(CMD, argc, argv, &i);
    if (!v)
      return 2;
    if (strcmp(opt, "--in") == 0)
      in = v;
    else if (strcmp(opt, "--out") == 0)
      out = v;
    else if (strcmp(opt, "--map") == 0)
      map = v;
    else {
      ad_cli_error(CMD, _("unknown option %s"), opt);
      usage(stderr);
      return 2;
    }
  }
  if (!in || !out) {
    ad_cli_error(CMD, "%s", _("--in and --out are required"));
    usage(stderr);
    return 2;
  }
  FILE *f = fopen(in, "rb");
  if (!f) {
    ad_cli_error(CMD, _("%s: cannot open the file"), in);
    return 1;
  }
  unsigned char head[16];
  size_t n = fread(head, 1, sizeof head, f);
  fclose(f);
  /* A marker file in, or a marker file asked for (the reader then says what
   * the input is not: empty, neither C3D nor TRC). */
  const char *oe = ext(out);
  if (ad_markers_sniff(head, n) != AD_MARKERS_UNKNOWN || strcasecmp(oe, "c3d") == 0 ||
      strcasecmp(oe, "trc") == 0)
    return convert_markers(in, out, map);
  if (map) {
    ad_cli_error(CMD, "%s", _("--map applies to marker files (C3D or TRC) only"));
    return 2;
  }
  return convert_results(in, out);
}
