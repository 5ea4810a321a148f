/* workspace.c — the AdSmoother workspace (smoother.h): its buffers for
 * signals of up to n_max samples, allocated once and shared by every
 * smoothing call of an analysis (smooth.c, spline.c, spline_bspline.c,
 * spline_lanes.c, butterworth.c).
 */
#include "armdyn/smooth.h"
#include "smoother.h"

#include <stdlib.h>

AdSmoother *ad_smoother_new(size_t n_max)
{
  if (n_max < 4)
    n_max = 4;
  AdSmoother *w = calloc(1, sizeof *w);
  if (!w)
    return NULL;
  w->n_max = n_max;
  double **one[] = {&w->h, &w->rhs, &w->t, &w->y, &w->g, &w->gam, &w->fill, &w->bs_key_t};
  double **three[] = {&w->ab, &w->qq, &w->sb, &w->pad_a, &w->pad_b};
  double **band[] = {&w->bs_val, &w->bs_d1, &w->bs_d2, &w->bs_btb,
                     &w->bs_om,  &w->bs_fac, &w->bs_inv};
  size_t nb = n_max + 2 * SM_MAX_DEGREE;
  int ok = 1;
  for (size_t i = 0; i < sizeof one / sizeof one[0]; i++)
    ok &= (*one[i] = malloc(sizeof(double) * n_max)) != NULL;
  for (size_t i = 0; i < sizeof three / sizeof three[0]; i++)
    ok &= (*three[i] = malloc(sizeof(double) * 3 * n_max)) != NULL;
  for (size_t i = 0; i < sizeof band / sizeof band[0]; i++)
    ok &= (*band[i] = malloc(sizeof(double) * SM_BW * nb)) != NULL;
  ok &= (w->bs_tau = malloc(sizeof(double) * (nb + SM_BW))) != NULL;
  ok &= (w->bs_coef = malloc(sizeof(double) * nb)) != NULL;
  ok &= (w->bs_span = malloc(sizeof(size_t) * n_max)) != NULL;
  ok &= (w->bs_fac4 = malloc(sizeof(double) * SM_BW * SM_LANES * nb)) != NULL;
  ok &= (w->bs_coef4 = malloc(sizeof(double) * SM_LANES * nb)) != NULL;
  ok &= (w->bs_y4 = malloc(sizeof(double) * SM_LANES * n_max)) != NULL;
  if (!ok) {
    ad_smoother_free(w);
    return NULL;
  }
  return w;
}

size_t ad_smoother_capacity(const AdSmoother *w)
{
  return w ? w->n_max : 0;
}

void ad_smoother_free(AdSmoother *w)
{
  if (!w)
    return;
  double *all[] = {w->h,      w->rhs,    w->t,      w->y,     w->g,      w->gam,
                   w->fill,   w->ab,     w->qq,     w->sb,    w->pad_a,  w->pad_b,
                   w->bs_val, w->bs_d1,  w->bs_d2,  w->bs_btb, w->bs_om, w->bs_fac,
                   w->bs_inv, w->bs_tau, w->bs_coef, w->bs_fac4, w->bs_coef4,
                   w->bs_y4,  w->bs_key_t};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
    free(all[i]);
  free(w->bs_span);
  free(w->gcv_buf);
  for (int i = 0; i < SM_FAC_CACHE; i++)
    free(w->bs_fc[i]);
  free(w);
}
