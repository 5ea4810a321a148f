/* cmd-reconstruct.c — `armdyn-cli reconstruct`: the 3D markers of a trial
 * from the tracks of its calibrated cameras, written as an OpenSim TRC
 * file in mm. Start of workflow step 6 (DESIGN §1); markers seen by fewer
 * than two cameras in a frame stay gaps. */
#include "cli.h"
#include "cli-db.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/calib_io.h"
#include "armdyn/points_io.h"
#include "armdyn/reconstruct.h"
#include "armdyn/trc.h"

#define CMD "reconstruct"

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli reconstruct --calib calib.ini --track cam1.csv --track cam2.csv …\n"
            "                              --out markers.trc [--rate HZ]\n"
            "\n"
            "  --calib FILE   the calibration written by calibrate\n"
            "  --track FILE   one per camera, in the calibration's camera order:\n"
            "                 frame,marker,u,v (frames from 0, a missing row is a gap)\n"
            "  --out FILE     3D markers, OpenSim TRC format, millimetres\n"
            "  --rate HZ      frame rate of the videos (default 60)\n"
            "  --trial ID     with --track: also save the tracks as the trial's digitised points;\n"
            "                 without --track: reconstruct the points digitised in the database,\n"
            "                 and without --calib with the session's calibrations there\n"));
}

/* Index of name in names[0..n), or -1. */
static long find_name(char *const *names, size_t n, const char *name)
{
  for (size_t i = 0; i < n; i++)
    if (strcmp(names[i], name) == 0)
      return (long)i;
  return -1;
}

int ad_cli_reconstruct(const AdCliGlobal *g, int argc, char **argv)
{
  const char *calib_path = NULL, *out_path = NULL;
  gint64 trial_id = 0; /* --trial: read/write the store */
  const char *tracks[AD_CALIB_MAX_CAMERAS];
  size_t n_tracks = 0;
  double rate = 60.0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--calib") == 0) {
      if (!(calib_path = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(a, "--out") == 0) {
      if (!(out_path = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(a, "--track") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (n_tracks == AD_CALIB_MAX_CAMERAS) {
        ad_cli_error(CMD, _("at most %d tracks"), AD_CALIB_MAX_CAMERAS);
        return 2;
      }
      tracks[n_tracks++] = v;
    } else if (strcmp(a, "--trial") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || !ad_cli_parse_id(CMD, "--trial", v, &trial_id))
        return 2;
    } else if (strcmp(a, "--rate") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      char *end = NULL;
      rate = strtod(v, &end);
      if (end == v || *end != '\0' || !isfinite(rate) || rate <= 0) {
        ad_cli_error(CMD, _("--rate %s: a frame rate in Hz, greater than 0"), v);
        return 2;
      }
    } else {
      ad_cli_error(CMD, _("unknown option %s"), a);
      usage(stderr);
      return 2;
    }
  }
  if ((!calib_path && !trial_id) || (n_tracks < 2 && !(trial_id && n_tracks == 0)) || !out_path) {
    ad_cli_error(CMD, "%s", _("--calib, at least two --track and --out are required"));
    usage(stderr);
    return 2;
  }

  int status = 1;
  AdError err;
  AdCalib calib;
  AdTrack *tr[AD_CALIB_MAX_CAMERAS] = {0};
  char **names = NULL;
  size_t n_names = 0;
  double *uv = NULL, *res = NULL;
  AdTrc *trc = NULL;
  /* With --trial, what no file gives comes from the store. */
  gboolean tracks_from_files = n_tracks > 0;
  if (trial_id && n_tracks == 0 &&
      ad_cli_db_load_tracks(g, CMD, trial_id, tr, AD_CALIB_MAX_CAMERAS, &n_tracks))
    goto done;
  if (!calib_path) {
    if (ad_cli_db_load_calibration(g, CMD, trial_id, &calib))
      goto done;
  } else if (ad_calib_read(calib_path, &calib, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  if (calib.n_cameras != n_tracks) {
    ad_cli_error(CMD, _("%s: %zu cameras are calibrated but %zu tracks were given (one per camera, "
                        "in order)"), calib_path ? calib_path : _("the database"),
                 calib.n_cameras, n_tracks);
    goto done;
  }
  size_t total_rows = 0;
  long max_frame = -1;
  for (size_t c = 0; c < n_tracks; c++) {
    if (!tr[c] && ad_track_read(tracks[c], &tr[c], &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
    total_rows += tr[c]->n;
    for (size_t r = 0; r < tr[c]->n; r++)
      if (tr[c]->frame[r] > max_frame)
        max_frame = tr[c]->frame[r];
  }
  if (trial_id && tracks_from_files && ad_cli_db_store_tracks(g, CMD, trial_id, tr, n_tracks))
    goto done;
  if (max_frame < 0) {
    ad_cli_error(CMD, "%s", _("the tracks hold no points"));
    goto done;
  }
  if ((size_t)max_frame > 10 * total_rows + 1000000) {
    ad_cli_error(CMD, _("frame %ld is implausibly far beyond the %zu tracked points"), max_frame,
                 total_rows);
    goto done;
  }
  /* Markers in order of first appearance: camera 1's, then new ones. */
  names = malloc(total_rows * sizeof *names);
  if (!names) {
    ad_cli_error(CMD, "%s", _("out of memory"));
    goto done;
  }
  for (size_t c = 0; c < n_tracks; c++)
    for (size_t r = 0; r < tr[c]->n; r++)
      if (find_name(names, n_names, tr[c]->marker[r]) < 0)
        names[n_names++] = tr[c]->marker[r];
  size_t nf = (size_t)max_frame + 1, nm = n_names;
  trc = ad_trc_new(nf, nm, rate);
  uv = malloc(nf * nm * n_tracks * 2 * sizeof *uv);
  res = malloc(nf * nm * sizeof *res);
  if (!trc || !uv || !res) {
    ad_cli_error(CMD, "%s", _("out of memory"));
    goto done;
  }
  for (size_t m = 0; m < nm; m++)
    if (ad_trc_set_name(trc, m, names[m]) != AD_OK) {
      ad_cli_error(CMD, _("marker name '%s' cannot be written to a TRC file"), names[m]);
      goto done;
    }
  for (size_t i = 0; i < nf * nm * n_tracks * 2; i++)
    uv[i] = NAN;
  for (size_t c = 0; c < n_tracks; c++)
    for (size_t r = 0; r < tr[c]->n; r++) {
      size_t f = (size_t)tr[c]->frame[r];
      size_t m = (size_t)find_name(names, nm, tr[c]->marker[r]);
      double *p = uv + ((f * nm + m) * n_tracks + c) * 2;
      p[0] = tr[c]->uv[2 * r];
      p[1] = tr[c]->uv[2 * r + 1];
    }
  size_t gaps = 0;
  if (ad_recon_trial(trc, res, &gaps, calib.cameras, n_tracks, uv, NULL, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  double s2 = 0.0, worst = 0.0;
  size_t n_ok = 0, wf = 0, wm = 0;
  for (size_t f = 0; f < nf; f++)
    for (size_t m = 0; m < nm; m++) {
      double r = res[f * nm + m];
      if (!isfinite(r))
        continue;
      s2 += r * r;
      n_ok++;
      if (r > worst) {
        worst = r;
        wf = f;
        wm = m;
      }
    }
  if (ad_trc_write(out_path, trc, "mm", &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  /* TRANSLATORS: markers, frames, rate in Hz, marker-frames reconstructed, total, gaps */
  printf(_("%zu markers, %zu frames at %g Hz: %zu of %zu marker-frames reconstructed, %zu gaps\n"),
         nm, nf, rate, n_ok, nf * nm, gaps);
  if (n_ok > 0)
    /* TRANSLATORS: RMS and largest reprojection residual in pixels, marker name, frame number */
    printf(_("residual: RMS %.2f px, max %.2f px (marker %s, frame %zu)\n"),
           sqrt(s2 / (double)n_ok), worst, names[wm], wf);
  printf(_("wrote %s\n"), out_path);
  status = 0;
done:
  for (size_t c = 0; c < n_tracks; c++)
    ad_track_free(tr[c]);
  free(names);
  free(uv);
  free(res);
  ad_trc_free(trc);
  return status;
}
