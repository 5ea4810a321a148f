/* kinematics_csv.h — the K.csv kinematics file of `armdyn-cli invdyn`
 * (issue 2): one row per frame, columns found by name:
 *   t                                   s
 *   x_i, y_i, z_i                       m, CoM of body i in ground (i = 1..3)
 *   e0_i, e1_i, e2_i, e3_i              Euler parameters of body i (e0 scalar)
 *   xd_i … e3d_i                        first time derivatives (m/s, 1/s)
 *   xdd_i … e3dd_i                      second time derivatives (m/s², 1/s²)
 * 64 columns in all; other columns are ignored. Every cell must be a
 * finite number; each frame's Euler parameters must have a norm within
 * AD_INVDYN_EULER_NORM_TOL (1e-3) of 1. Errors name file, line and column.
 *
 * Pipeline position: file input of the inverse dynamics (invdyn.h); the
 * analysis pipeline passes arrays in memory instead.
 */
#ifndef ARMDYN_KINEMATICS_CSV_H
#define ARMDYN_KINEMATICS_CSV_H

#include <stddef.h>

#include "armdyn/model.h"
#include "armdyn/status.h"

typedef struct {
  size_t n_frames;
  double *t;   /* s, n_frames */
  double *q;   /* n_frames × 21, q layout of model.h */
  double *qd;  /* n_frames × 21 */
  double *qdd; /* n_frames × 21 */
  long *line;  /* 1-based file line of each frame (0 when not from a file) */
} AdKinematics;

/* Allocates a zeroed set of n frames (NULL when out of memory). */
AdKinematics *ad_kinematics_new(size_t n_frames);
void ad_kinematics_free(AdKinematics *k);

/* Name of column `coord` (0..6 = x y z e0 e1 e2 e3) of body `body` (0..2)
 * at derivative order `order` (0, 1, 2), e.g. "e2d_3". buf ≥ 8 chars. */
void ad_kinematics_column_name(char *buf, size_t size, int order, int body, int coord);

/* Reads K.csv. On success *out owns the frames (ad_kinematics_free).
 * AD_ERR_IO (cannot read), AD_ERR_PARSE (missing column, not a number,
 * NaN/Inf, empty file: message "file:line: column N (name): reason") or
 * AD_ERR_BAD_INPUT (Euler parameters far from unit length, naming the line
 * and the e0_i column). err->line and err->column are set when known. */
AdStatus ad_kinematics_csv_read(const char *path, AdKinematics **out, AdError *err);
/* The same from a NUL-terminated buffer; `name` is used in messages. */
AdStatus ad_kinematics_csv_parse(const char *text, const char *name, AdKinematics **out,
                                 AdError *err);

/* Writes k to path in the same format (full precision, %.17g). */
AdStatus ad_kinematics_csv_write(const char *path, const AdKinematics *k, AdError *err);

#endif
