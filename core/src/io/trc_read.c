/* trc_read.c — reading TRC marker files (see armdyn/trc.h, a stable API):
 * the door through which reconstructed or imported 3D markers enter the
 * analysis. Coordinates are converted to metres here (and written back
 * from metres in trc_write.c) and nowhere else.
 *
 * The reader is lenient where real files differ (CRLF, commas instead of
 * tabs throughout the file, trailing tabs,
 * blank lines, names padded with spaces or separated by one tab instead
 * of three, rows that stop early at a missing marker, rows carrying an
 * unnamed trajectory after the last named marker) and strict where a
 * silent guess could corrupt a trial (row count against NumFrames, units,
 * non-numbers, a marker name used twice, a last row cut short without its
 * end of line): those are errors naming the line.
 *
 * The lines are cut into fields, and the header's keys, units and marker
 * names looked up, by trc_fields.c.
 */
#include "armdyn/trc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "textfile.h"
#include "trc_fields.h"

typedef struct {
  const char *name; /* file name for messages */
  AdError *err;
  char sep;         /* field separator: '\t' or ',' */
} Ctx;

static AdStatus parse_lines(char *text, Ctx *c, AdTrc **out)
{
  Fields fl = {0};
  char **names = NULL;
  AdTrc *t = NULL;
  AdStatus st = AD_OK;
  char *cursor = text;
  long lineno = 0;
  char *line;
  size_t text_len = strlen(text);
  /* A file cut short ends without an end of line (read before the lines
   * are cut in place). */
  int unterminated = text_len > 0 && text[text_len - 1] != '\n';

  /* Skip a UTF-8 byte order mark. */
  if ((unsigned char)cursor[0] == 0xEF && (unsigned char)cursor[1] == 0xBB &&
      (unsigned char)cursor[2] == 0xBF)
    cursor += 3;

  line = ad_io_next_line(&cursor);
  lineno = 1;
  if (!line || (ad_io_is_blank(line) && *cursor == '\0')) {
    st = ad_io_parse_error(c->err, c->name, 0, "the file is empty: not a TRC file");
    goto done;
  }
  if (strncmp(line, "PathFileType", 12) != 0) {
    st = ad_io_parse_error(c->err, c->name, 1,
                           "not a TRC file: the first line must start with 'PathFileType'");
    goto done;
  }

  /* The separator: tabs, as written by Motion Analysis and OpenSim, or
   * commas; any other is refused by name. */
  char after = line[12];
  if (after == ',')
    c->sep = ',';
  else if (after == ';' || after == '|') {
    st = ad_io_parse_error(c->err, c->name, 1,
                           "fields are separated by '%c': a TRC file separates them by tabs "
                           "(or commas)",
                           after);
    goto done;
  }

  /* Lines 2 and 3: the keys and their values. */
  char *keys_line = ad_io_next_line(&cursor);
  char *vals_line = keys_line ? ad_io_next_line(&cursor) : NULL;
  if (!vals_line) {
    st = ad_io_parse_error(
        c->err, c->name, keys_line ? 2 : 1,
        "the file ends inside the header (line 3, the values of DataRate, NumFrames, "
        "NumMarkers, Units …, is missing)");
    goto done;
  }
  Fields keys = {0};
  if (ad_trc_split_tabs(&keys, keys_line, c->sep) != 0 || ad_trc_split_tabs(&fl, vals_line, c->sep) != 0) {
    free(keys.f);
    st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
    goto done;
  }
  long k_rate = ad_trc_find_key(&keys, "DataRate"), k_cam = ad_trc_find_key(&keys, "CameraRate");
  long k_frames = ad_trc_find_key(&keys, "NumFrames"), k_markers = ad_trc_find_key(&keys, "NumMarkers");
  long k_units = ad_trc_find_key(&keys, "Units");
  const char *missing = k_rate < 0 ? "DataRate" : k_frames < 0 ? "NumFrames"
                      : k_markers < 0 ? "NumMarkers" : k_units < 0 ? "Units" : NULL;
  free(keys.f);
  if (missing) {
    st = ad_io_parse_error(c->err, c->name, 2, "header key '%s' is missing", missing);
    goto done;
  }
  long maxk = k_rate > k_frames ? k_rate : k_frames;
  maxk = maxk > k_markers ? maxk : k_markers;
  maxk = maxk > k_units ? maxk : k_units;
  maxk = maxk > k_cam ? maxk : k_cam;
  if ((long)fl.n <= maxk) {
    st = ad_io_parse_error(c->err, c->name, 3, "fewer header values than header keys on line 2");
    goto done;
  }
  double rate = 0.0, cam_rate = 0.0;
  long n_frames = 0, n_markers = 0;
  if (ad_io_parse_double(fl.f[k_rate], &rate) != 0 || rate <= 0.0) {
    st = ad_io_parse_error(c->err, c->name, 3, "DataRate '%s' is not a positive number",
                           fl.f[k_rate]);
    goto done;
  }
  cam_rate = rate;
  if (k_cam >= 0 && (ad_io_parse_double(fl.f[k_cam], &cam_rate) != 0 || cam_rate <= 0.0)) {
    st = ad_io_parse_error(c->err, c->name, 3, "CameraRate '%s' is not a positive number",
                           fl.f[k_cam]);
    goto done;
  }
  if (ad_io_parse_long(fl.f[k_frames], &n_frames) != 0 || n_frames < 0) {
    st = ad_io_parse_error(c->err, c->name, 3, "NumFrames '%s' is not a count of frames",
                           fl.f[k_frames]);
    goto done;
  }
  if (ad_io_parse_long(fl.f[k_markers], &n_markers) != 0 || n_markers <= 0) {
    st = ad_io_parse_error(c->err, c->name, 3, "NumMarkers '%s' is not a positive count of markers",
                           fl.f[k_markers]);
    goto done;
  }
  double scale = ad_trc_unit_scale(fl.f[k_units]);
  if (scale == 0.0) {
    st = ad_io_parse_error(c->err, c->name, 3, "Units '%s' is not one of mm, cm, m", fl.f[k_units]);
    goto done;
  }
  /* Each frame needs at least a line of its own, each marker a name: a
   * header promising more than the file can hold is corrupt (and must
   * not make us allocate it). */
  if ((size_t)n_frames > text_len / 2 || (size_t)n_markers > text_len / 2) {
    st = ad_io_parse_error(c->err, c->name, 3,
                           "NumFrames or NumMarkers is larger than the file can hold");
    goto done;
  }

  /* Line 4: Frame# Time and the marker names. */
  line = ad_io_next_line(&cursor);
  lineno = 4;
  if (!line) {
    st = ad_io_parse_error(c->err, c->name, 3,
                           "the file ends inside the header (line 4, 'Frame#  Time' and the marker "
                           "names, is missing)");
    goto done;
  }
  if (ad_trc_split_tabs(&fl, line, c->sep) != 0) {
    st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
    goto done;
  }
  if (fl.n < 2 || strcmp(fl.f[0], "Frame#") != 0 || strcasecmp(fl.f[1], "Time") != 0) {
    st = ad_io_parse_error(c->err, c->name, 4, "expected 'Frame#', 'Time' and the marker names");
    goto done;
  }
  t = ad_trc_new((size_t)n_frames, (size_t)n_markers, rate);
  names = malloc((size_t)n_markers * sizeof *names);
  if (!t || !names) {
    st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
    goto done;
  }
  t->camera_rate_hz = cam_rate;
  if (ad_trc_collect_names(&fl, (size_t)n_markers, names) != 0) {
    st = ad_io_parse_error(c->err, c->name, 4, "the marker names do not match NumMarkers = %ld",
                           n_markers);
    goto done;
  }
  for (size_t m = 0; m < (size_t)n_markers; m++) {
    AdStatus ns = ad_trc_set_name(t, m, names[m]);
    if (ns == AD_ERR_BAD_INPUT) {
      st = ad_io_parse_error(c->err, c->name, 4,
                             "the name of marker %zu contains a control character", m + 1);
      goto done;
    }
    if (ns != AD_OK) {
      st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
      goto done;
    }
  }
  /* Later stages find markers by name: a second marker of the same name
   * would be shadowed by the first without a word. */
  size_t d1 = 0, d2 = 0;
  int nomem = 0;
  if (ad_io_find_duplicate(t->names, t->n_markers, &d1, &d2, &nomem)) {
    st = ad_io_parse_error(c->err, c->name, 4,
                           "marker name '%s' is used twice (markers %zu and %zu)", t->names[d1],
                           d1 + 1, d2 + 1);
    goto done;
  }
  if (nomem) {
    st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
    goto done;
  }

  /* Line 5 (X1 Y1 Z1 …) and the rows. */
  size_t row = 0;
  int labels_seen = 0;
  while ((line = ad_io_next_line(&cursor)) != NULL) {
    lineno++;
    if (ad_io_is_blank(line))
      continue;
    if (ad_trc_split_tabs(&fl, line, c->sep) != 0) {
      st = ad_error_set(c->err, AD_ERR_NOMEM, "%s: out of memory", c->name);
      goto done;
    }
    long frame_no = 0;
    if (!labels_seen && row == 0 && ad_io_parse_long(fl.f[0], &frame_no) != 0) {
      labels_seen = 1; /* the X1 Y1 Z1 … line */
      continue;
    }
    labels_seen = 1;
    if (row == t->n_frames) {
      st = ad_io_parse_error(c->err, c->name, lineno, "more data rows than NumFrames = %ld",
                             n_frames);
      goto done;
    }
    if (ad_io_parse_long(fl.f[0], &frame_no) != 0) {
      st = ad_io_parse_error(c->err, c->name, lineno, "Frame# '%s' is not an integer", fl.f[0]);
      goto done;
    }
    double time = 0.0;
    if (fl.n < 2 || ad_io_parse_double(fl.f[1], &time) != 0) {
      st = ad_io_parse_error(c->err, c->name, lineno, "Time '%s' is not a number",
                             fl.n < 2 ? "" : fl.f[1]);
      goto done;
    }
    /* Fields beyond 2 + 3 × NumMarkers belong to no named marker (some
     * exporters leave an unlabelled trajectory there): ignored. */
    t->frame[row] = frame_no;
    t->time_s[row] = time;
    for (size_t m = 0; m < (size_t)n_markers; m++) {
      double v[3];
      int present = 1;
      for (int a = 0; a < 3; a++) {
        size_t k = 2 + 3 * m + (size_t)a;
        const char *s = k < fl.n ? fl.f[k] : "";
        if (s[0] == '\0' || strcasecmp(s, "nan") == 0) {
          present = 0;
          continue;
        }
        if (ad_io_parse_double(s, &v[a]) != 0) {
          st = ad_io_parse_error(c->err, c->name, lineno,
                                 "field %zu ('%s', %c of marker %s) is not a number", k + 1, s,
                                 "XYZ"[a], t -> names[m]);
          if (c->err)
            c->err->column = (long)k + 1;
          goto done;
        }
      }
      if (present)
        ad_trc_set_point(t, row, m, ad_v3(v[0] * scale, v[1] * scale, v[2] * scale));
    }
    /* A row may stop early at a missing marker, but not the unterminated
     * last line of a file: there the rest was lost, and its last number
     * may be cut too. */
    if (unterminated && *cursor == '\0' && fl.n < 2 + 3 * (size_t)n_markers) {
      st = ad_io_parse_error(c->err, c->name, lineno,
                             "the last row stops after field %zu without an end of line: the "
                             "file seems cut short",
                             fl.n);
      goto done;
    }
    row++;
  }
  if (row < t->n_frames) {
    st = ad_io_parse_error(c->err, c->name, lineno,
                           "the file ends after %zu data rows but NumFrames = %ld (truncated?)",
                           row, n_frames);
    goto done;
  }

done:
  free(fl.f);
  free(names);
  if (st != AD_OK) {
    ad_trc_free(t);
    return st;
  }
  *out = t;
  return AD_OK;
}

AdStatus ad_trc_parse(const char *text, const char *name, AdTrc **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  char *copy = ad_io_copy_text(text);
  if (!copy)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  Ctx c = {name, err, '\t'};
  AdStatus st = parse_lines(copy, &c, out);
  free(copy);
  return st;
}

AdStatus ad_trc_read(const char *path, AdTrc **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  char *text = NULL;
  AdStatus st = ad_io_read_text(path, &text, NULL, err);
  if (st != AD_OK)
    return st;
  Ctx c = {path, err, '\t'};
  st = parse_lines(text, &c, out);
  free(text);
  return st;
}
