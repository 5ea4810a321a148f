/* cmd-calibrate.c — `armdyn-cli calibrate`: DLT calibration of each camera
 * from the cube's control points clicked in its view, the per-camera
 * residuals, the 3D error of the control points (the figure that says
 * whether the calibration is good enough), and calib.ini for every later
 * command. Workflow step 3 (DESIGN §1). */
#include "cli.h"
#include "cli-db.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/calib_io.h"
#include "armdyn/calib_solve.h"
#include "armdyn/control_points.h"
#include "armdyn/dlt.h"
#include "armdyn/points_io.h"

#define CMD "calibrate"
#define MAX_EXCLUDE 256

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli calibrate --cube CUBE.csv --view cam1.csv [--view cam2.csv …]\n"
            "                            --out calib.ini [OPTIONS]\n"
            "\n"
            "  --cube FILE        control points: id,X,Y,Z (metres)\n"
            "  --view FILE        one per camera, in camera order: id,u,v (pixels, origin top-left)\n"
            "  --out FILE         calibration written for reconstruct and the other commands\n"
            "  --distortion       also estimate lens distortion (2 radial + 2 decentring terms)\n"
            "  --radial N         number of radial distortion terms, 0 to 3 (default 0)\n"
            "  --decentring       estimate the 2 decentring distortion terms\n"
            "  --exclude ID       leave control point ID out (all cameras); CAM:ID for camera CAM only\n"
            "  --method M         normalised (default) or plain linear least squares\n"
            "  --points           print the residual of every point\n"
            "  --session ID       also save the cameras, the cube and the calibrations in\n"
            "                     session ID of the database (--db, ARMDYN_DB)\n"));
}

typedef struct {
  const char *id;
  int camera; /* 0 = every camera, else 1-based */
} Exclusion;

static const char *verdict(double rms_mm)
{
  /* Traffic light of UI.md. */
  switch (ad_calib_verdict(rms_mm)) {
  case AD_CALIB_GOOD:
    return _("good (at most 2 mm)");
  case AD_CALIB_ACCEPTABLE:
    return _("acceptable (at most 5 mm)");
  case AD_CALIB_RECALIBRATE:
  default:
    return _("recalibrate (more than 5 mm)");
  }
}

int ad_cli_calibrate(const AdCliGlobal *g, int argc, char **argv)
{
  const char *cube_path = NULL, *out_path = NULL;
  gint64 session_id = 0; /* --session: also save in the store */
  const char *views[AD_CALIB_MAX_CAMERAS];
  size_t n_views = 0, n_excl = 0;
  Exclusion excl[MAX_EXCLUDE];
  AdDltOptions opt = ad_dlt_default_options();
  int list_points = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *v = NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--cube") == 0) {
      if (!(cube_path = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(a, "--out") == 0) {
      if (!(out_path = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(a, "--view") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (n_views == AD_CALIB_MAX_CAMERAS) {
        ad_cli_error(CMD, _("at most %d views"), AD_CALIB_MAX_CAMERAS);
        return 2;
      }
      views[n_views++] = v;
    } else if (strcmp(a, "--distortion") == 0) {
      opt.n_radial = 2;
      opt.decentring = 1;
    } else if (strcmp(a, "--no-distortion") == 0) {
      opt.n_radial = 0;
      opt.decentring = 0;
    } else if (strcmp(a, "--decentring") == 0) {
      opt.decentring = 1;
    } else if (strcmp(a, "--radial") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (strlen(v) != 1 || v[0] < '0' || v[0] > '3') {
        ad_cli_error(CMD, _("--radial %s: 0, 1, 2 or 3 terms"), v);
        return 2;
      }
      opt.n_radial = v[0] - '0';
    } else if (strcmp(a, "--method") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (strcmp(v, "normalised") == 0 || strcmp(v, "normalized") == 0) {
        opt.method = AD_DLT_NORMALISED;
      } else if (strcmp(v, "plain") == 0) {
        opt.method = AD_DLT_PLAIN;
      } else {
        ad_cli_error(CMD, _("--method %s: normalised or plain"), v);
        return 2;
      }
    } else if (strcmp(a, "--exclude") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (n_excl == MAX_EXCLUDE) {
        ad_cli_error(CMD, _("at most %d --exclude options"), MAX_EXCLUDE);
        return 2;
      }
      Exclusion e = {v, 0};
      const char *colon = strchr(v, ':');
      if (colon) {
        char *end = NULL;
        long cam = strtol(v, &end, 10);
        if (end != colon || cam < 1 || cam > AD_CALIB_MAX_CAMERAS || colon[1] == '\0') {
          ad_cli_error(CMD, _("--exclude %s: ID, or CAMERA:ID with CAMERA from 1"), v);
          return 2;
        }
        e.camera = (int)cam;
        e.id = colon + 1;
      }
      excl[n_excl++] = e;
    } else if (strcmp(a, "--session") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || !ad_cli_parse_id(CMD, "--session", v, &session_id))
        return 2;
    } else if (strcmp(a, "--points") == 0) {
      list_points = 1;
    } else {
      ad_cli_error(CMD, _("unknown option %s"), a);
      usage(stderr);
      return 2;
    }
  }
  if (!cube_path || n_views == 0 || !out_path) {
    ad_cli_error(CMD, "%s", _("--cube, at least one --view and --out are required"));
    usage(stderr);
    return 2;
  }
  for (size_t k = 0; k < n_excl; k++)
    if (excl[k].camera > (int)n_views) {
      ad_cli_error(CMD, _("--exclude %d:%s: there are only %zu views"), excl[k].camera, excl[k].id,
                   n_views);
      return 2;
    }

  int status = 1;
  AdError err;
  AdPointTable *cube = NULL;
  AdPointTable *view[AD_CALIB_MAX_CAMERAS] = {0};
  AdVec3 *X = NULL;
  double *uv = NULL, *uv_all = NULL, *res_all = NULL, *err3d = NULL;
  size_t *idx = NULL;
  AdCalib calib;
  ad_calib_init(&calib);
  if (ad_cube_read(cube_path, &cube, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  size_t nc = cube->n;
  X = malloc(nc * sizeof *X);
  uv = malloc(nc * 2 * sizeof *uv);
  idx = malloc(nc * sizeof *idx);
  uv_all = malloc(nc * n_views * 2 * sizeof *uv_all);
  res_all = malloc(nc * n_views * sizeof *res_all);
  err3d = malloc(nc * sizeof *err3d);
  if (!X || !uv || !idx || !uv_all || !res_all || !err3d) {
    ad_cli_error(CMD, "%s", _("out of memory"));
    goto done;
  }
  for (size_t i = 0; i < nc * n_views * 2; i++)
    uv_all[i] = NAN;

  /* Each view's clicks, paired with the cube by id, into the cube-order
   * table that the calibration assistant fills too (calib_solve.h). */
  for (size_t c = 0; c < n_views; c++) {
    if (ad_view_read(views[c], &view[c], &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
    const char *ex[MAX_EXCLUDE];
    size_t nex = 0;
    for (size_t k = 0; k < n_excl; k++)
      if (excl[k].camera == 0 || excl[k].camera == (int)c + 1)
        ex[nex++] = excl[k].id;
    size_t n = 0;
    if (view[c]->n > nc) {
      /* Unique ids, more than the cube has: some are not in the cube, and
       * ad_control_match names the first; it needs room for all of them. */
      AdVec3 *X2 = realloc(X, view[c]->n * sizeof *X);
      if (X2)
        X = X2;
      double *uv2 = X2 ? realloc(uv, view[c]->n * 2 * sizeof *uv) : NULL;
      if (uv2)
        uv = uv2;
      size_t *idx2 = uv2 ? realloc(idx, view[c]->n * sizeof *idx) : NULL;
      if (idx2)
        idx = idx2;
      if (!idx2) {
        ad_cli_error(CMD, "%s", _("out of memory"));
        goto done;
      }
    }
    if (ad_control_match(X, uv, idx, &n, cube, view[c], ex, nex, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
    for (size_t i = 0; i < n; i++) {
      uv_all[(idx[i] * n_views + c) * 2] = uv[2 * i];
      uv_all[(idx[i] * n_views + c) * 2 + 1] = uv[2 * i + 1];
    }
    snprintf(calib.view[c], sizeof calib.view[c], "%s", views[c]);
  }
  AdCalibSolveReport rep;
  if (ad_calib_solve(&calib, res_all, err3d, &rep, cube->xyz, nc, uv_all, n_views, &opt, &err) !=
      AD_OK) {
    if (rep.failed_camera < n_views)
      ad_cli_error(CMD, "%s: %s", views[rep.failed_camera], err.message);
    else
      ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  for (size_t c = 0; c < n_views; c++)
    /* TRANSLATORS: camera number, view file, points, RMS and largest residual in pixels, point id */
    printf(_("camera %zu (%s): %zu points, RMS %.2f px, max %.2f px (point %s)\n"), c + 1,
           views[c], rep.n_used[c], rep.rms_px[c], rep.max_px[c], cube->ids[rep.worst[c]]);
  snprintf(calib.cube, sizeof calib.cube, "%s", cube_path);

  if (rep.has_3d) {
    /* TRANSLATORS: RMS, mean and largest 3D error in millimetres, the worst point's id, the verdict */
    printf(_("3D error of the %zu control points: RMS %.2f mm, mean %.2f mm, max %.2f mm (point %s): "
             "%s\n"),
           rep.n_3d, 1e3 * rep.rms_3d_m, 1e3 * rep.mean_3d_m, 1e3 * rep.max_3d_m,
           cube->ids[rep.worst_3d], verdict(1e3 * rep.rms_3d_m));
  } else {
    printf("%s", _("3D error of the control points: needs two calibrated cameras\n"));
  }
  if (list_points) {
    printf("%s", _("point"));
    for (size_t c = 0; c < n_views; c++)
      printf(_("\tcamera %zu px"), c + 1);
    printf("%s", n_views >= 2 ? _("\t3D mm\n") : "\n");
    for (size_t i = 0; i < nc; i++) {
      printf("%s", cube->ids[i]);
      for (size_t c = 0; c < n_views; c++) {
        double r = res_all[i * n_views + c];
        if (isfinite(r))
          printf("\t%.2f", r);
        else
          printf("\t-");
      }
      if (n_views >= 2) {
        if (isfinite(err3d[i]))
          printf("\t%.2f", 1e3 * err3d[i]);
        else
          printf("\t-");
      }
      printf("\n");
    }
  }
  if (ad_calib_write(out_path, &calib, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  if (session_id &&
      ad_cli_db_store_calibration(g, CMD, session_id, &calib, cube_path, cube, uv_all, res_all))
    goto done;
  status = 0;
done:
  for (size_t c = 0; c < n_views; c++)
    ad_point_table_free(view[c]);
  ad_point_table_free(cube);
  free(X);
  free(uv);
  free(idx);
  free(uv_all);
  free(res_all);
  free(err3d);
  return status;
}
