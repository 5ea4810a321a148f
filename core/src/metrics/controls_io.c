/* controls_io.c — reading a car-control library (data/controls/, the
 * columns of controls.h) with errors naming file, line and column.
 *
 * Pipeline position: metrics, the car-control check (controls.h).
 */
#include "armdyn/controls.h"

#include "armdyn/csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ad_controls_free(AdControlTable *t)
{
  if (!t)
    return;
  free(t->control);
  free(t);
}

static int good_name(const char *s)
{
  if (!*s || strlen(s) >= AD_CONTROL_NAME)
    return 0;
  for (; *s; s++)
    if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_'))
      return 0;
  return 1;
}

enum { C_NAME, C_LABEL, C_X, C_Y, C_Z, C_F, C_DX, C_DY, C_DZ, C_M, C_AX, C_AY, C_AZ, C_EST,
       C_SRC, C_N };

int ad_control_for_side(const AdControl *c, AdSide side)
{
  return c->arm < 0 || c->arm == (int)side;
}

static AdStatus read_row(AdControl *c, const AdCsv *csv, size_t r, const int col[C_N],
                         int arm_col, AdError *err)
{
  memset(c, 0, sizeof *c);
  c->arm = -1;
  if (arm_col >= 0) {
    const char *arm = ad_csv_text(csv, r, (size_t)arm_col);
    if (strcmp(arm, "right") == 0)
      c->arm = AD_SIDE_RIGHT;
    else if (strcmp(arm, "left") == 0)
      c->arm = AD_SIDE_LEFT;
    else if (arm[0])
      return ad_csv_cell_error(csv, r, (size_t)arm_col, err,
                               "is not right, left or empty (either hand)");
  }
  const char *name = ad_csv_text(csv, r, (size_t)col[C_NAME]);
  if (!good_name(name))
    return ad_csv_cell_error(csv, r, (size_t)col[C_NAME], err,
                             "is not a name of lower-case letters, digits and _");
  snprintf(c->name, sizeof c->name, "%s", name);
  snprintf(c->label, sizeof c->label, "%s", ad_csv_text(csv, r, (size_t)col[C_LABEL]));
  snprintf(c->source, sizeof c->source, "%s", ad_csv_text(csv, r, (size_t)col[C_SRC]));
  if (!c->source[0])
    return ad_csv_cell_error(csv, r, (size_t)col[C_SRC], err,
                             "is empty: every control must name its source");
  double v[C_N];
  for (int k = C_X; k <= C_AZ; k++) {
    AdStatus st = ad_csv_double(csv, r, (size_t)col[k], &v[k], err);
    if (st != AD_OK)
      return st;
  }
  const char *est = ad_csv_text(csv, r, (size_t)col[C_EST]);
  if (strcmp(est, "0") != 0 && strcmp(est, "1") != 0)
    return ad_csv_cell_error(csv, r, (size_t)col[C_EST], err, "is not 0 or 1");
  c->estimate = est[0] == '1';
  if (v[C_F] < 0)
    return ad_csv_cell_error(csv, r, (size_t)col[C_F], err,
                             "is negative (give the magnitude; the direction says where)");
  if (v[C_M] < 0)
    return ad_csv_cell_error(csv, r, (size_t)col[C_M], err,
                             "is negative (give the magnitude; the axis says where)");
  AdVec3 dir = ad_v3(v[C_DX], v[C_DY], v[C_DZ]), axis = ad_v3(v[C_AX], v[C_AY], v[C_AZ]);
  if (v[C_F] > 0 && !(ad_v3_norm(dir) > 1e-9))
    return ad_csv_cell_error(csv, r, (size_t)col[C_DX], err,
                             "starts a zero direction for a non-zero force");
  if (v[C_M] > 0 && !(ad_v3_norm(axis) > 1e-9))
    return ad_csv_cell_error(csv, r, (size_t)col[C_AX], err,
                             "starts a zero axis for a non-zero moment");
  c->pos_m = ad_v3(v[C_X] * 1e-3, v[C_Y] * 1e-3, v[C_Z] * 1e-3);
  c->force_N = v[C_F] > 0 ? ad_v3_scale(ad_v3_unit(dir), v[C_F]) : ad_v3(0, 0, 0);
  c->moment_Nm = v[C_M] > 0 ? ad_v3_scale(ad_v3_unit(axis), v[C_M]) : ad_v3(0, 0, 0);
  c->line = ad_csv_line(csv, r);
  return AD_OK;
}

AdStatus ad_controls_read(AdControlTable **out, const char *path, AdError *err)
{
  *out = NULL;
  static const char *const names[C_N] = {"name",   "label",  "x_mm",   "y_mm",     "z_mm",
                                         "force_N", "dir_x", "dir_y",  "dir_z",    "moment_Nm",
                                         "axis_x", "axis_y", "axis_z", "estimate", "source"};
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_read(path, &csv, err);
  if (st != AD_OK)
    return st;
  int col[C_N];
  for (int k = 0; k < C_N && st == AD_OK; k++)
    st = ad_csv_require(csv, names[k], &col[k], err);
  int arm_col = ad_csv_find(csv, "arm"); /* optional */
  size_t n = ad_csv_n_rows(csv);
  AdControlTable *t = calloc(1, sizeof *t);
  if (st == AD_OK && (!t || !(t->control = calloc(n ? n : 1, sizeof *t->control))))
    st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  if (st == AD_OK && n == 0)
    st = ad_error_set(err, AD_ERR_PARSE, "%s: no control in the file", path);
  for (size_t r = 0; st == AD_OK && r < n; r++) {
    st = read_row(&t->control[r], csv, r, col, arm_col, err);
    for (size_t q = 0; st == AD_OK && q < r; q++)
      if (strcmp(t->control[q].name, t->control[r].name) == 0)
        st = ad_csv_cell_error(csv, r, (size_t)col[C_NAME], err, "is a duplicate name");
    if (st == AD_OK)
      t->n++;
  }
  ad_csv_free(csv);
  if (st != AD_OK) {
    ad_controls_free(t);
    return st;
  }
  *out = t;
  return AD_OK;
}
