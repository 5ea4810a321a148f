/* unc_fixed.c — the parts of an uncertainty run that are not its band's
 * samples, on all of the run's threads (issue 16: 1000 samples in ≤ 1 s
 * on 2 cores). Before, they ran on one thread while the other waited:
 * the RTS noise levels' analysis (rts_levels.c) before the samples, and
 * after them the analysis of the base (smoothing_bias.c), the RTS bias
 * term's analysis of the data (rts_bias.c) and the first block's thread
 * made every workspace hull (the first AD_UNC_HULL_SAMPLES samples).
 * Now the levels' analysis runs on a thread of its own while the markers
 * are smoothed (it needs only the trials and the options), and the others
 * are tasks of one pool (unc_pool.c) with the bias term's draws. Each task
 * writes its own outputs, so the results are the same bits as before, on
 * any number of threads. Measured: README "Uncertainty".
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <stdlib.h>
#include <string.h>
#include <threads.h>

static int levels_thread(void *arg)
{
  AdUncLevelsJob *j = arg;
  j->ok = ad_unc_rts_levels(j->lv, j->st, j->dy, j->nf, &j->aopt, j->mode, j->gains);
  return 0;
}

void ad_unc_levels_start(AdUncLevelsJob *j, AdRtsLevels *lv, const AdTrc *st, const AdTrc *dy,
                         size_t nf, const AdAnalysisOptions *aopt, int mode, AdRtsGains *gains,
                         int n_threads)
{
  memset(j, 0, sizeof *j);
  j->lv = lv;
  j->st = st;
  j->dy = dy;
  j->nf = nf;
  j->aopt = *aopt;
  j->mode = mode;
  j->gains = gains;
  /* not the caller's smoothing workspace: the caller smooths meanwhile */
  j->aopt.smooth.workspace = NULL;
  j->started = n_threads >= 2 && thrd_create(&j->th, levels_thread, j) == thrd_success;
}

int ad_unc_levels_join(AdUncLevelsJob *j)
{
  if (j->joined)
    return j->ok;
  if (j->started)
    thrd_join(j->th, NULL);
  else
    levels_thread(j);
  j->joined = 1;
  return j->ok;
}

typedef struct {
  double *d, *volume;
  const AdUncBlock *proto;
  const AdTrc *base;
  size_t nf;
  AdStatus status;
} ShiftJob;

static void shift_task(void *arg, int j)
{
  (void)j;
  ShiftJob *s = arg;
  AdAnalysisOptions o = *s->proto->aopt;
  o.smooth.workspace = NULL; /* the pool's other tasks run meanwhile */
  AdUncBlock pb = *s->proto;
  pb.aopt = &o;
  s->status = ad_unc_base_shift(s->d, s->volume, &pb, s->base, s->nf);
}

AdStatus ad_unc_fixed_terms(double *d1, double *base_volume, double *rb2, AdUncHulls *hulls,
                            const AdUncBlock *proto, const AdTrc *base, size_t nf)
{
  AdUncTask t[2 + AD_UNC_RTS_DRAWS + AD_UNC_HULL_SAMPLES];
  int n = 0;
  ShiftJob sj = {d1, base_volume, proto, base, nf, AD_OK};
  if (d1)
    t[n++] = (AdUncTask){shift_task, &sj, 0};
  AdUncRtsBias rb;
  AdStatus st_rb = rb2 ? ad_unc_rts_bias_begin(&rb, proto, base, nf) : AD_OK;
  if (rb2 && st_rb == AD_OK)
    n += ad_unc_rts_bias_tasks(t + n, &rb);
  /* the analyses first: the hulls, many and small, fill the ends */
  n += ad_unc_hull_tasks(t + n, hulls);
  ad_unc_pool_run(t, n, proto->uopt->n_threads);
  if (rb2 && st_rb == AD_OK)
    st_rb = ad_unc_rts_bias_end(rb2, &rb);
  return sj.status != AD_OK ? sj.status : st_rb;
}
