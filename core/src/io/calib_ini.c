/* calib_ini.c — reading and writing calib.ini (see calib_io.h) with a tiny
 * INI parser of our own (the core has no GLib). Written by `calibrate`,
 * read by every command that turns pixels into metres. */
#include "armdyn/calib_io.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "textfile.h"

void ad_calib_init(AdCalib *calib)
{
  memset(calib, 0, sizeof *calib);
  for (size_t k = 0; k < AD_CALIB_MAX_CAMERAS; k++)
    calib->rms_px[k] = NAN;
  calib->rms_3d_m = calib->mean_3d_m = calib->max_3d_m = NAN;
}

static void put_name(FILE *f, const char *key, const char *value)
{
  if (value[0])
    fprintf(f, "%s = %s\n", key, value);
}

static void put_mm(FILE *f, const char *key, double m)
{
  if (isfinite(m))
    ad_io_fprintf(f, "%s = %.17g\n", key, m * 1e3);
}

AdStatus ad_calib_write(const char *path, const AdCalib *calib, AdError *err)
{
  ad_error_clear(err);
  if (calib->n_cameras == 0 || calib->n_cameras > AD_CALIB_MAX_CAMERAS)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: %zu cameras (1 to %d can be written)", path,
                        calib->n_cameras, AD_CALIB_MAX_CAMERAS);
  for (size_t k = 0; k < calib->n_cameras; k++) {
    const AdDltCamera *c = &calib->cameras[k];
    for (int i = 0; i < 11; i++)
      if (!isfinite(c->L[i]))
        return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: camera %zu: L%d is not finite", path, k + 1,
                            i + 1);
    for (int i = 0; i < 5; i++)
      if (!isfinite(c->dist[i]))
        return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: camera %zu: L%d is not finite", path, k + 1,
                            i + 12);
  }
  FILE *f = fopen(path, "w");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fprintf(f, "# ArmDyn camera calibration: DLT parameters per camera.\n"
             "# L1..L11 map lab metres to pixels (origin top-left, v down);\n"
             "# L12..L14 radial, L15..L16 decentring lens-distortion terms (0 = not used).\n"
             "[calibration]\nformat = armdyn-dlt 1\ncameras = %zu\n", calib->n_cameras);
  put_name(f, "cube", calib->cube);
  put_mm(f, "rms_3d_mm", calib->rms_3d_m);
  put_mm(f, "mean_3d_mm", calib->mean_3d_m);
  put_mm(f, "max_3d_mm", calib->max_3d_m);
  for (size_t k = 0; k < calib->n_cameras; k++) {
    fprintf(f, "\n[camera %zu]\n", k + 1);
    put_name(f, "view", calib->view[k]);
    if (calib->n_points[k])
      fprintf(f, "points = %zu\n", calib->n_points[k]);
    if (isfinite(calib->rms_px[k]))
      ad_io_fprintf(f, "rms_px = %.17g\n", calib->rms_px[k]);
    for (int i = 0; i < 11; i++)
      ad_io_fprintf(f, "L%d = %.17g\n", i + 1, calib->cameras[k].L[i]);
    for (int i = 0; i < 5; i++)
      ad_io_fprintf(f, "L%d = %.17g\n", i + 12, calib->cameras[k].dist[i]);
    if (calib->cameras[k].has_centre)
      ad_io_fprintf(f, "u0_px = %.17g\nv0_px = %.17g\n", calib->cameras[k].centre_px[0],
              calib->cameras[k].centre_px[1]);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: write error (disk full?)", path);
  return AD_OK;
}

/* ---- reading ---------------------------------------------------------- */

static char *trim(char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    s[--n] = '\0';
  return s;
}

/* Keys seen per section, to refuse duplicates and find missing L's. */
enum { KEY_L = 0, KEY_VIEW = 16, KEY_POINTS, KEY_RMS, KEY_U0, KEY_V0, N_CAM_KEYS };
enum { KEY_FORMAT = 0, KEY_CAMERAS, KEY_CUBE, KEY_RMS3D, KEY_MEAN3D, KEY_MAX3D, N_CAL_KEYS };

static AdStatus parse_text(char *text, const char *name, AdCalib *calib, AdError *err)
{
  ad_calib_init(calib);
  long cal_seen[N_CAL_KEYS] = {0};
  long cam_seen[AD_CALIB_MAX_CAMERAS][N_CAM_KEYS];
  memset(cam_seen, 0, sizeof cam_seen);
  long section_line[AD_CALIB_MAX_CAMERAS] = {0};
  int in_cal = 0, cam = -1, any_cal = 0, in_other = 0;
  long cameras = -1;
  char *cursor = text, *line;
  long lineno = 0;
  while ((line = ad_io_next_line(&cursor)) != NULL) {
    lineno++;
    char *s = trim(line);
    if (*s == '\0' || *s == '#' || *s == ';')
      continue;
    if (*s == '[') {
      char *end = strchr(s, ']');
      if (!end || *trim(end + 1) != '\0')
        return ad_io_parse_error(err, name, lineno, "malformed section header '%s'", s);
      *end = '\0';
      char *sec = trim(s + 1);
      in_cal = in_other = 0;
      cam = -1;
      long k = 0;
      if (strcmp(sec, "calibration") == 0) {
        if (any_cal)
          return ad_io_parse_error(err, name, lineno, "section [calibration] appears twice");
        in_cal = any_cal = 1;
      } else if (strncmp(sec, "camera", 6) == 0 && (sec[6] == ' ' || sec[6] == '\t')) {
        if (ad_io_parse_long(sec + 7, &k) != 0 || k < 1 || k > AD_CALIB_MAX_CAMERAS)
          return ad_io_parse_error(err, name, lineno, "[%s]: cameras are numbered 1 to %d", sec,
                                   AD_CALIB_MAX_CAMERAS);
        cam = (int)k - 1;
        if (section_line[cam])
          return ad_io_parse_error(err, name, lineno, "[camera %ld] appears twice (also line %ld)",
                                   k, section_line[cam]);
        section_line[cam] = lineno;
      } else {
        in_other = 1; /* sections of later versions or other tools: kept out */
      }
      continue;
    }
    char *eq = strchr(s, '=');
    if (!eq)
      return ad_io_parse_error(err, name, lineno,
                               "expected 'key = value' or a [section], found '%s'", s);
    *eq = '\0';
    char *key = trim(s), *val = trim(eq + 1);
    if (in_other)
      continue;
    if (!in_cal && cam < 0)
      return ad_io_parse_error(err, name, lineno, "'%s' comes before any [section]", key);
    double x = 0.0;
    long iv = 0;
    if (in_cal) {
      static const char *keys[N_CAL_KEYS] = {"format", "cameras", "cube", "rms_3d_mm",
                                             "mean_3d_mm", "max_3d_mm"};
      int k = -1;
      for (int i = 0; i < N_CAL_KEYS; i++)
        if (strcmp(key, keys[i]) == 0)
          k = i;
      if (k < 0)
        continue; /* unknown keys are for newer versions */
      if (cal_seen[k])
        return ad_io_parse_error(err, name, lineno, "'%s' is given twice (also line %ld)", key,
                                 cal_seen[k]);
      cal_seen[k] = lineno;
      switch (k) {
      case KEY_FORMAT:
        if (strncmp(val, "armdyn-dlt", 10) != 0)
          return ad_io_parse_error(err, name, lineno,
                                   "format '%s' is not an ArmDyn DLT calibration", val);
        break;
      case KEY_CAMERAS:
        if (ad_io_parse_long(val, &iv) != 0 || iv < 1 || iv > AD_CALIB_MAX_CAMERAS)
          return ad_io_parse_error(err, name, lineno,
                                   "cameras = '%s': a number from 1 to %d is expected", val,
                                   AD_CALIB_MAX_CAMERAS);
        cameras = iv;
        break;
      case KEY_CUBE:
        snprintf(calib->cube, sizeof calib->cube, "%s", val);
        break;
      default:
        if (ad_io_parse_double(val, &x) != 0 || x < 0)
          return ad_io_parse_error(err, name, lineno, "%s = '%s' is not a distance in mm", key,
                                   val);
        if (k == KEY_RMS3D)
          calib->rms_3d_m = x * 1e-3;
        else if (k == KEY_MEAN3D)
          calib->mean_3d_m = x * 1e-3;
        else
          calib->max_3d_m = x * 1e-3;
      }
      continue;
    }
    int k = -1;
    if (key[0] == 'L' && ad_io_parse_long(key + 1, &iv) == 0 && iv >= 1 && iv <= 16 &&
        key[1] != ' ' && key[1] != '+')
      k = KEY_L + (int)iv - 1;
    else if (strcmp(key, "view") == 0)
      k = KEY_VIEW;
    else if (strcmp(key, "points") == 0)
      k = KEY_POINTS;
    else if (strcmp(key, "rms_px") == 0)
      k = KEY_RMS;
    else if (strcmp(key, "u0_px") == 0)
      k = KEY_U0;
    else if (strcmp(key, "v0_px") == 0)
      k = KEY_V0;
    if (k < 0)
      continue;
    if (cam_seen[cam][k])
      return ad_io_parse_error(err, name, lineno,
                               "[camera %d]: '%s' is given twice (also line %ld)", cam + 1, key,
                               cam_seen[cam][k]);
    cam_seen[cam][k] = lineno;
    if (k == KEY_VIEW) {
      snprintf(calib->view[cam], sizeof calib->view[cam], "%s", val);
    } else if (k == KEY_POINTS) {
      if (ad_io_parse_long(val, &iv) != 0 || iv < 0)
        return ad_io_parse_error(err, name, lineno, "points = '%s' is not a count", val);
      calib->n_points[cam] = (size_t)iv;
    } else {
      if (ad_io_parse_double(val, &x) != 0)
        return ad_io_parse_error(err, name, lineno, "%s = '%s' is not a finite number", key, val);
      if (k == KEY_RMS)
        calib->rms_px[cam] = x;
      else if (k == KEY_U0 || k == KEY_V0)
        calib->cameras[cam].centre_px[k - KEY_U0] = x;
      else if (k < 11)
        calib->cameras[cam].L[k] = x;
      else
        calib->cameras[cam].dist[k - 11] = x;
    }
  }
  if (!any_cal)
    return ad_io_parse_error(err, name, 0,
                             "no [calibration] section: not an ArmDyn calibration file");
  if (cameras < 0)
    return ad_io_parse_error(err, name, cal_seen[KEY_FORMAT], "[calibration] lacks 'cameras'");
  for (int c = 0; c < AD_CALIB_MAX_CAMERAS; c++) {
    if (c >= cameras) {
      if (section_line[c])
        return ad_io_parse_error(err, name, section_line[c], "[camera %d] but cameras = %ld", c + 1,
                                 cameras);
      continue;
    }
    if (!section_line[c])
      return ad_io_parse_error(err, name, 0, "cameras = %ld but there is no [camera %d]", cameras,
                               c + 1);
    for (int i = 0; i < 11; i++)
      if (!cam_seen[c][KEY_L + i])
        return ad_io_parse_error(err, name, section_line[c], "[camera %d] lacks L%d", c + 1, i + 1);
    if (!cam_seen[c][KEY_U0] != !cam_seen[c][KEY_V0])
      return ad_io_parse_error(err, name, section_line[c],
                               "[camera %d]: u0_px and v0_px go together", c + 1);
    calib->cameras[c].has_centre = cam_seen[c][KEY_U0] != 0;
  }
  calib->n_cameras = (size_t)cameras;
  return AD_OK;
}

AdStatus ad_calib_parse(const char *text, const char *name, AdCalib *calib, AdError *err)
{
  ad_error_clear(err);
  char *copy = ad_io_copy_text(text);
  if (!copy)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  AdStatus st = parse_text(copy, name, calib, err);
  free(copy);
  return st;
}

AdStatus ad_calib_read(const char *path, AdCalib *calib, AdError *err)
{
  ad_error_clear(err);
  char *text = NULL;
  AdStatus st = ad_io_read_text(path, &text, NULL, err);
  if (st != AD_OK)
    return st;
  st = parse_text(text, path, calib, err);
  free(text);
  return st;
}
