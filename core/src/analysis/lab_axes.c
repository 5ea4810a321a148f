/* lab_axes.c — a lab's axes into ArmDyn's, and the static trial's checks
 * of them (lab_axes.h).
 *
 * Pipeline position: the first stage of ad_analysis_run (the TRC blocks
 * rotated) and a check right after the static trial is built.
 */
#include "armdyn/lab_axes.h"
#include "armdyn/model.h"

#include <math.h>
#include <string.h>

static const char *const dir_names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

AdLabAxes ad_lab_axes_default(void)
{
  AdLabAxes a = {AD_AXIS_PZ, AD_AXIS_PX};
  return a;
}

AdStatus ad_axis_dir_parse(const char *s, AdAxisDir *dir)
{
  if (!s)
    return AD_ERR_BAD_INPUT;
  for (int d = 0; d < 6; d++)
    if (strcmp(s, dir_names[d]) == 0 || (d % 2 == 0 && strcmp(s, dir_names[d] + 1) == 0)) {
      *dir = (AdAxisDir)d;
      return AD_OK;
    }
  return AD_ERR_BAD_INPUT;
}

const char *ad_axis_dir_name(AdAxisDir dir)
{
  return (int)dir >= 0 && (int)dir < 6 ? dir_names[dir] : "?";
}

AdVec3 ad_axis_dir_vector(AdAxisDir dir)
{
  double s = (int)dir % 2 ? -1.0 : 1.0;
  int axis = (int)dir / 2;
  return ad_v3(axis == 0 ? s : 0.0, axis == 1 ? s : 0.0, axis == 2 ? s : 0.0);
}

AdStatus ad_lab_axes_rotation(AdMat3 *R, const AdLabAxes *axes, AdError *err)
{
  AdVec3 up = ad_axis_dir_vector(axes->up), fw = ad_axis_dir_vector(axes->forward);
  if ((int)axes->up / 2 == (int)axes->forward / 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "lab axes: up %s and forward %s are parallel (they must be two "
                        "different axes)",
                        ad_axis_dir_name(axes->up), ad_axis_dir_name(axes->forward));
  AdVec3 left = ad_v3_cross(up, fw);
  /* Rows are ArmDyn's axes in lab coordinates: R p gives their components. */
  *R = ad_m3_transpose(ad_m3_from_cols(fw, left, up));
  return AD_OK;
}

int ad_lab_axes_is_default(const AdLabAxes *axes)
{
  return axes->up == AD_AXIS_PZ && axes->forward == AD_AXIS_PX;
}

AdTrc *ad_trc_rotated(const AdTrc *trc, const AdMat3 *R, size_t first, size_t n)
{
  AD_ASSERT(first + n <= trc->n_frames);
  AdTrc *t = n > 0 ? ad_trc_new(n, trc->n_markers, trc->rate_hz) : NULL;
  if (!t)
    return NULL;
  t->camera_rate_hz = trc->camera_rate_hz;
  for (size_t m = 0; m < trc->n_markers; m++)
    if (trc->names[m] && ad_trc_set_name(t, m, trc->names[m]) != AD_OK) {
      ad_trc_free(t);
      return NULL;
    }
  for (size_t f = 0; f < n; f++) {
    t->frame[f] = trc->frame[first + f];
    t->time_s[f] = trc->time_s[first + f];
    for (size_t m = 0; m < trc->n_markers; m++)
      if (ad_trc_is_valid(trc, first + f, m)) {
        AdVec3 p = ad_trc_point(trc, first + f, m);
        ad_trc_set_point(t, f, m, R ? ad_m3_mul_v(*R, p) : p);
      }
  }
  return t;
}

size_t ad_trc_window(const AdTrc *trc, double from_s, double to_s, size_t *first)
{
  size_t n = 0;
  *first = 0;
  for (size_t f = 0; f < trc->n_frames; f++)
    if (trc->time_s[f] >= from_s && trc->time_s[f] <= to_s) {
      if (n == 0)
        *first = f;
      n++;
    } else if (n > 0) {
      break;
    }
  return n;
}

void ad_lab_axes_check(const AdStaticTrial *st, double *arm_from_up_deg, int *medial_wrong)
{
  /* The arm's anatomical x runs from the elbow to the shoulder centre;
   * its y is medial (ELM − ELL made orthogonal to x), analysis frame. */
  AdVec3 x = ad_m3_col(st->R_ground_anat[0], 0), y = ad_m3_col(st->R_ground_anat[0], 1);
  double c = x.z / fmax(ad_v3_norm(x), 1e-300);
  *arm_from_up_deg = acos(fmax(-1.0, fmin(1.0, c))) * 180.0 / AD_PI;
  /* Wrong only when clearly on the wrong side (over 3°): a medial direction across the
   * analysis y (arms rotated out of the lab's axes, which the arm's angle already warns of)
   * has y.y ≈ 0, whose sign is rounding (issue 9: it flipped with the static trial's length). */
  *medial_wrong = y.y < -0.05;
}
