/* control_points.c — pairs a view's clicks with the cube's control points
 * by id (see control_points.h): the step where a wrong id is caught
 * before it bends a calibration. */
#include "armdyn/control_points.h"

#include <string.h>

static int excluded(const char *id, const char *const *exclude, size_t n_exclude)
{
  for (size_t k = 0; k < n_exclude; k++)
    if (strcmp(id, exclude[k]) == 0)
      return 1;
  return 0;
}

AdStatus ad_control_match(AdVec3 *X, double *uv, size_t *cube_index, size_t *n,
                          const AdPointTable *cube, const AdPointTable *view,
                          const char *const *exclude, size_t n_exclude, AdError *err)
{
  ad_error_clear(err);
  *n = 0;
  if (cube->dim != 3 || view->dim != 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s, %s: a cube (X, Y, Z) and a view (u, v) are needed",
                        cube->name, view->name);
  for (size_t k = 0; k < n_exclude; k++)
    if (ad_point_table_find(cube, exclude[k]) < 0)
      return ad_error_set(err, AD_ERR_BAD_INPUT, "excluded point '%s' is not in the cube %s",
                          exclude[k], cube->name);
  size_t m = 0;
  for (size_t i = 0; i < view->n; i++) {
    long c = ad_point_table_find(cube, view->ids[i]);
    if (c < 0) {
      AdStatus st = ad_error_set(err, AD_ERR_BAD_INPUT, "%s:%ld: point '%s' is not in the cube %s",
                                 view->name, view->lines[i], view->ids[i], cube->name);
      if (err)
        err->line = view->lines[i];
      return st;
    }
    if (excluded(view->ids[i], exclude, n_exclude))
      continue;
    const double *p = cube->xyz + 3 * (size_t)c;
    X[m] = ad_v3(p[0], p[1], p[2]);
    uv[2 * m] = view->xyz[2 * i];
    uv[2 * m + 1] = view->xyz[2 * i + 1];
    if (cube_index)
      cube_index[m] = (size_t)c;
    m++;
  }
  *n = m;
  return AD_OK;
}
