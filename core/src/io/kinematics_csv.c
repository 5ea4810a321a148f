/* kinematics_csv.c — reading and writing the K.csv kinematics file of the
 * inverse dynamics (kinematics_csv.h), on top of the CSV reader (csv.h). */
#include "armdyn/kinematics_csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/csv.h"
#include "armdyn/invdyn.h"
#include "textfile.h"

static const char *const coord_names[7] = {"x", "y", "z", "e0", "e1", "e2", "e3"};
static const char *const order_suffix[3] = {"", "d", "dd"};

AdKinematics *ad_kinematics_new(size_t n)
{
  AdKinematics *k = calloc(1, sizeof *k);
  if (!k)
    return NULL;
  size_t m = n ? n : 1;
  k->n_frames = n;
  k->t = calloc(m, sizeof *k->t);
  k->q = calloc(m * AD_NQ, sizeof *k->q);
  k->qd = calloc(m * AD_NQ, sizeof *k->qd);
  k->qdd = calloc(m * AD_NQ, sizeof *k->qdd);
  k->line = calloc(m, sizeof *k->line);
  if (!k->t || !k->q || !k->qd || !k->qdd || !k->line) {
    ad_kinematics_free(k);
    return NULL;
  }
  return k;
}

void ad_kinematics_free(AdKinematics *k)
{
  if (!k)
    return;
  free(k->t);
  free(k->q);
  free(k->qd);
  free(k->qdd);
  free(k->line);
  free(k);
}

void ad_kinematics_column_name(char *buf, size_t size, int order, int body, int coord)
{
  AD_ASSERT(order >= 0 && order < 3 && body >= 0 && body < 3 && coord >= 0 && coord < 7);
  snprintf(buf, size, "%s%s_%d", coord_names[coord], order_suffix[order], body + 1);
}

static AdStatus from_csv(const AdCsv *csv, AdKinematics **out, AdError *err)
{
  int tcol, cols[3][AD_NQ];
  AdStatus st = ad_csv_require(csv, "t", &tcol, err);
  if (st != AD_OK)
    return st;
  for (int o = 0; o < 3; o++)
    for (int i = 0; i < AD_NQ; i++) {
      char name[16];
      ad_kinematics_column_name(name, sizeof name, o, i / 7, i % 7);
      if ((st = ad_csv_require(csv, name, &cols[o][i], err)) != AD_OK)
        return st;
    }
  size_t n = ad_csv_n_rows(csv);
  if (n == 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no frames after the header", ad_csv_name(csv));
  AdKinematics *k = ad_kinematics_new(n);
  if (!k)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", ad_csv_name(csv));
  for (size_t r = 0; r < n; r++) {
    k->line[r] = ad_csv_line(csv, r);
    if ((st = ad_csv_double(csv, r, (size_t)tcol, &k->t[r], err)) != AD_OK)
      goto fail;
    double *dst[3] = {k->q + r * AD_NQ, k->qd + r * AD_NQ, k->qdd + r * AD_NQ};
    for (int o = 0; o < 3; o++)
      for (int i = 0; i < AD_NQ; i++)
        if ((st = ad_csv_double(csv, r, (size_t)cols[o][i], &dst[o][i], err)) != AD_OK)
          goto fail;
    for (int b = 0; b < AD_N_BODIES; b++) {
      double nrm = ad_quat_norm(ad_q_eul(dst[0], b));
      if (!(fabs(nrm - 1.0) <= AD_INVDYN_EULER_NORM_TOL)) {
        int c = cols[0][AD_Q_EUL(b)];
        st = ad_error_set(err, AD_ERR_BAD_INPUT,
                          "%s:%ld: column %d (e0_%d): Euler parameters e0_%d..e3_%d have norm "
                          "%.6g, more than %g from 1",
                          ad_csv_name(csv), k->line[r], c + 1, b + 1, b + 1, b + 1, nrm,
                          AD_INVDYN_EULER_NORM_TOL);
        if (err) {
          err->line = k->line[r];
          err->column = c + 1;
        }
        goto fail;
      }
    }
  }
  *out = k;
  return AD_OK;
fail:
  ad_kinematics_free(k);
  return st;
}

AdStatus ad_kinematics_csv_parse(const char *text, const char *name, AdKinematics **out,
                                 AdError *err)
{
  AD_ASSERT(text && name && out);
  *out = NULL;
  ad_error_clear(err);
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_parse(text, name, &csv, err);
  if (st == AD_OK)
    st = from_csv(csv, out, err);
  ad_csv_free(csv);
  return st;
}

AdStatus ad_kinematics_csv_read(const char *path, AdKinematics **out, AdError *err)
{
  AD_ASSERT(path && out);
  *out = NULL;
  ad_error_clear(err);
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_read(path, &csv, err);
  if (st == AD_OK)
    st = from_csv(csv, out, err);
  ad_csv_free(csv);
  return st;
}

AdStatus ad_kinematics_csv_write(const char *path, const AdKinematics *k, AdError *err)
{
  AD_ASSERT(path && k);
  FILE *f = fopen(path, "w");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fputs("t", f);
  for (int o = 0; o < 3; o++)
    for (int i = 0; i < AD_NQ; i++) {
      char name[16];
      ad_kinematics_column_name(name, sizeof name, o, i / 7, i % 7);
      fprintf(f, ",%s", name);
    }
  fputc('\n', f);
  for (size_t r = 0; r < k->n_frames; r++) {
    ad_io_fprintf(f, "%.17g", k->t[r]);
    const double *src[3] = {k->q + r * AD_NQ, k->qd + r * AD_NQ, k->qdd + r * AD_NQ};
    for (int o = 0; o < 3; o++)
      for (int i = 0; i < AD_NQ; i++)
        ad_io_fprintf(f, ",%.17g", src[o][i]);
    fputc('\n', f);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: write error", path);
  return AD_OK;
}
