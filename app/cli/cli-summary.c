/* cli-summary.c — the metrics of one analysis for `analyse --summary`
 * and the store: trial metrics, workspace, % of norm of the peak moments,
 * the car controls (reachable, demand, capacity). See cli-summary.h.
 */
#include "cli-summary.h"

#include "cli-uncertainty.h"
#include "cli.h"

#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void ad_cli_summary_clear(AdCliSummary *s)
{
  ad_controls_free(s->controls);
  free(s->demand);
  memset(s, 0, sizeof *s);
}

static int is_dir(const char *p)
{
  struct stat st;
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* --norms, else $ARMDYN_DATA_DIR/norms, else the source tree's (an
 * uninstalled build), else the installed one. */
static void find_norms(char *out, size_t cap, const char *given)
{
  const char *env = getenv("ARMDYN_DATA_DIR");
  if (given)
    snprintf(out, cap, "%s", given);
  else if (env && *env)
    snprintf(out, cap, "%s/norms", env);
  else if (is_dir(SOURCE_DATADIR "/norms"))
    snprintf(out, cap, "%s", SOURCE_DATADIR "/norms");
  else
    snprintf(out, cap, "%s", PKGDATADIR "/norms");
}

static AdControlOptions control_options(AdSide side)
{
  AdControlOptions co = ad_control_default_options();
  co.side = side;
  return co;
}

int ad_cli_summary_control_band(AdControlBand *out, const AdCliSummary *s, size_t i,
                                AdError *err)
{
  if (!s->unc || !s->analysis || !s->demand)
    return 0;
  const AdCliUncOptions *u = s->unc_opt;
  AdUncOptions uo = ad_unc_default_options();
  uo.seed = u ? u->seed : uo.seed;
  AdControlOptions co = control_options(s->opt.side);
  AdStatus st = ad_control_band(out, &s->demand[i], &s->analysis->model, &s->controls->control[i],
                                &co, s->unc, &uo, AD_CONTROL_BAND_DRAWS, err);
  return st == AD_OK ? 1 : -1;
}

int ad_cli_summary_compute(AdCliSummary *s, const char *cmd, const AdAnalysis *a,
                           const AdCliSummaryOptions *opt)
{
  memset(s, 0, sizeof *s);
  s->opt = *opt;
  s->analysis = a;
  AdError err;
  ad_error_clear(&err);
  size_t n = a->n_frames;
  double *mom = g_new(double, n * AD_N_MOMENTS + 1);
  AdMetricsInput in;
  ad_metrics_input_from_analysis(&in, mom, a);
  AdMetricsOptions mo = ad_metrics_default_options();
  if (ad_metrics_trial(&s->metrics, &in, &mo, &err) != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    g_free(mom);
    return 1;
  }
  s->shoulder_lab = in.shoulder;
  ad_cli_real_trial_info(&s->real, a);
  AdWorkspaceTrial wt = {a->hand_lab, a->valid, n, in.shoulder};
  AdHull *hull = NULL;
  s->have_workspace = ad_workspace_metrics(&s->workspace, &hull, &wt, 1, NULL) == AD_OK;

  find_norms(s->norms_dir, sizeof s->norms_dir, opt->norms_dir);
  AdNormTable *norms = NULL;
  if (ad_norms_read(&norms, s->norms_dir, &err) != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    ad_hull_free(hull);
    g_free(mom);
    return 1;
  }
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    const AdSignalStats *p = &s->metrics.trial.moment[k];
    ad_norms_lookup(&s->norm[k], norms, k, p->peak >= 0 ? 1 : -1, opt->sex, opt->age_years);
    s->percent_of_norm[k] = ad_norms_percent(p->peak, &s->norm[k]);
  }
  int rc = 0;
  if (opt->controls_path) {
    if (ad_controls_read(&s->controls, opt->controls_path, &err) != AD_OK) {
      ad_cli_error(cmd, "%s", err.message);
      rc = 1;
    } else {
      AdCapacity cap;
      ad_capacity_clear(&cap);
      ad_capacity_add(&cap, mom, a->valid, n);
      AdControlOptions co = control_options(opt->side);
      s->demand = g_new0(AdControlDemand, s->controls->n);
      for (size_t i = 0; i < s->controls->n; i++) {
        /* The other hand's control is not scored (not measured; the
         * summary says so). */
        if (!ad_control_for_side(&s->controls->control[i], opt->side))
          continue;
        /* A posture that did not settle is still the best found: its
         * error is reported, so it is not a failure of the command. */
        AdStatus st = ad_control_evaluate(&s->demand[i], &a->model, &s->controls->control[i], &co,
                                          hull, &cap, norms, opt->sex, opt->age_years, &err);
        if (st != AD_OK && st != AD_ERR_NO_CONVERGE) {
          ad_cli_error(cmd, "%s:%ld: %s", opt->controls_path, s->controls->control[i].line,
                       err.message);
          rc = 1;
          break;
        }
      }
    }
  }
  ad_norms_free(norms);
  ad_hull_free(hull);
  g_free(mom);
  return rc;
}
