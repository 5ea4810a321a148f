/* linear_choice.c — the first-order method's draws of the marker noise
 * (linear_bands.c describes the model) and the GCV choice that a sample
 * would make on each: every draw's raw noise, and the cut-off GCV picks
 * for each dynamic marker coordinate on the base (the smoothed markers)
 * plus that noise, as the Monte Carlo's samples do (monte_carlo.c). The
 * first order is taken about the median of those choices, not about the
 * data's own: on reach at 3 mm one coordinate's data chose 2.1 Hz where
 * the samples choose 0.8 Hz (ln ratio −0.97 ± 0.78), and its weight
 * fc⁻⁵ in the acceleration fit then differs 100-fold.
 *
 * Pipeline position: the uncertainty stage, called by linear_bands.c.
 */
#include "linear_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ad_unc_lin_noise(const LinCtx *cx, int d, double *y, unsigned char *pk)
{
  const AdUncBlock *proto = cx->proto;
  const AdTrc *dy = proto->dy;
  size_t n = cx->n;
  AdRng rng;
  ad_rng_seed(&rng, proto->uopt->seed ^ (0x6c696e6561720000ull +
                                         0x9e3779b97f4a7c15ull * (uint64_t)(d + 1)));
  for (int k = 0; k < 9; k++) {
    if (cx->mk[k] < 0)
      continue;
    size_t m = (size_t)cx->mk[k];
    unsigned char *pr = pk + (size_t)k * n;
    for (size_t f = 0; f < n; f++) {
      size_t i = f * dy->n_markers + m;
      pr[f] = dy->valid[i] && isfinite(dy->xyz_m[i * 3]);
    }
    double *yk = y + (size_t)(3 * k) * n;
    for (size_t q = 0; q < 3 * n; q++)
      yk[q] = pr[q % n] ? proto->sigma * ad_rng_gauss(&rng) : 0.0;
  }
}

/* lfc (27): ln of GCV's choice for each coordinate on the base plus the
 * noise y (27 × n; present flags pk, 9 × n); markers with the same flags
 * smoothed in one call, as the kinematics do (marker_smoothing.c). */
static AdStatus draw_choice(const LinCtx *cx, double *lfc, const double *y,
                            const unsigned char *pk, double *yb, double *sb,
                            unsigned char *validb, AdSmoother *w)
{
  const AdUncBlock *proto = cx->proto;
  const AdTrc *dy = proto->dy, *base = proto->dy_base ? proto->dy_base : dy;
  size_t n = cx->n;
  for (int k = 0; k < 9; k++) {
    size_t m = (size_t)cx->mk[k];
    for (size_t q = 0; q < 3 * n; q++) {
      size_t f = q % n, i = (size_t)(3 * k) * n + q;
      yb[i] = pk[(size_t)k * n + f] ? base->xyz_m[(f * dy->n_markers + m) * 3 + q / n] + y[i]
                                    : 0.0;
    }
  }
  int same = 1;
  for (int k = 1; k < 9 && same; k++)
    same = memcmp(pk, pk + (size_t)k * n, n) == 0;
  int per = same ? 27 : 3;
  AdSmoothReport rep[27];
  for (int g = 0; g < 27; g += per)
    if (ad_smooth_many(w, &proto->aopt->smooth, dy->rate_hz, n, (size_t)per, yb + (size_t)g * n,
                       pk + (size_t)(g / 3) * n, sb + (size_t)g * n, NULL, NULL, validb,
                       rep + g, NULL) != AD_OK)
      return AD_ERR_DEGENERATE;
  for (int c = 0; c < 27; c++)
    lfc[c] = rep[c].cutoff_hz > 0.0 ? log(rep[c].cutoff_hz) : log(cx->fc[c]);
  return AD_OK;
}

static int choices_job(void *arg)
{
  LinJob *jb = arg;
  LinCtx *cx = jb->cx;
  size_t n = cx->n;
  double *buf = malloc(sizeof(double) * (81 * n + 1));
  unsigned char *pk = malloc(10 * n + 1);
  AdSmoother *w = ad_smoother_new(n);
  AdStatus status = buf && pk && w ? AD_OK : AD_ERR_NOMEM;
  for (int d = jb->t; status == AD_OK && d < cx->n_draws; d += jb->n_threads) {
    ad_unc_lin_noise(cx, d, buf, pk);
    status = draw_choice(cx, cx->lfc + (size_t)d * 27, buf, pk, buf + 27 * n, buf + 54 * n,
                         pk + 9 * n, w);
  }
  free(buf);
  free(pk);
  ad_smoother_free(w);
  jb->status = status;
  return 0;
}

static int cmp_double(const void *x, const void *y)
{
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

AdStatus ad_unc_lin_choices(LinCtx *cx, LinJob *jobs, int nt)
{
  AdStatus st = ad_unc_lin_run_threads(jobs, nt, choices_job);
  double *v = malloc(sizeof(double) * ((size_t)cx->n_draws + 1));
  if (st == AD_OK && !v)
    st = AD_ERR_NOMEM;
  for (int c = 0; st == AD_OK && c < 27; c++) {
    for (int d = 0; d < cx->n_draws; d++)
      v[d] = cx->lfc[(size_t)d * 27 + (size_t)c];
    qsort(v, (size_t)cx->n_draws, sizeof *v, cmp_double);
    double med = 0.5 * (v[(cx->n_draws - 1) / 2] + v[cx->n_draws / 2]);
    double fc = exp(med);
    if (fc > 0.0 && fc < 0.4 * cx->proto->dy->rate_hz)
      cx->fc[c] = fc;
  }
  free(v);
  return st;
}
