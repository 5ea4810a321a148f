/* bench_kinematics_matrix_means.c — issue 9's bar measured on means over
 * noise draws: bench-kinematics-matrix --means DRAWS [--quick]
 * [--static-frames N]. For every condition of the accuracy matrix
 * (bench_kinematics_matrix.c: 23 motions × clusters 2/3/5 cm × 2 s/10 s,
 * noise 0.5/1/2 px through the cameras and 1/3 mm in 3D) it analyses DRAWS
 * noise draws (draw 0 is the matrix's own draw) with the default, raw,
 * angle-smoothing and rts paths and takes, per path and torque component,
 * the mean over the draws of the RMS error in % of the component's own
 * range. A loss is a mean of the default above 1.1 × the better mean of
 * raw and angle smoothing; it is counted "sure" when also the paired
 * difference default − 1.1 × better is above twice its standard error.
 * Printed per noise model: the spread (per-draw ratio default / better:
 * median and 90th percentile of its coefficient of variation, the draws
 * that give that ratio a standard error of 0.03), the losses with half the
 * draws and with all of them, by component, motion kind, length and the
 * component's true range (and its share of its joint's net-moment range,
 * joint_metric.h); rts against the same bar; then the worst mean of the
 * default and of rts under both measures (DESIGN §6), and how often rts's
 * is the higher. MEANS_EXACT_STATIC=1: every static trial without noise
 * (an experiment: how much of the worst cases is the static trial's frame
 * error). With MEANS_LIST=1 every loss, and every condition-
 * component where rts's mean is above 1.1 × the default's, is listed on
 * stderr. Not a test: it prints figures. */
#include "armdyn/analysis.h"
#include "bench_kinematics_matrix_cells.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NP = 4, NMOT = 23, NCOND = NMOT * 3 * 2, NNOISE = 5 };
static const AdKinPath paths[NP] = {AD_KIN_CONSISTENT, AD_KIN_RAW, AD_KIN_ANGLE_SMOOTHING,
                                    AD_KIN_RTS};
static const char *const noise_name[NNOISE] = {"0.5 px", "1 px", "2 px", "1 mm", "3 mm"};
static const char *const kind_name[5] = {"Cardan", "rot-vec", "lift", "reach", "sideways"};
/* true range bands of a component, N·m */
static const double band_lo[4] = {0.0, 0.1, 0.5, 2.0};

typedef struct {
  int k, ri, li, ok;
  double range[7]; /* N·m */
  double share[7]; /* range / its joint's net-moment range */
} Cond;

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static int kind_of(int k) { return k < 10 ? 0 : k < 20 ? 1 : k - 18; }

static int band_of(double r)
{
  int b = 0;
  while (b < 3 && r >= band_lo[b + 1])
    b++;
  return b;
}

/* One draw of condition (k, ri, li) at noise ni: own-range errors of the
 * four paths into e[p·7 + j], the joint measure of the default into je[0..7)
 * and of rts into je[7..14). */
static int one_draw(double e[NP * 7], double je[14], const AdVlabTrial *t, int ni, int k, int ri,
                    int li, int d)
{
  static const double noise[NNOISE] = {0.5, 1.0, 2.0, 1.0, 3.0};
  AdRng rng;
  ad_rng_seed(&rng, 1000u + (uint64_t)(100 * ni + 10 * ri + li) + (uint64_t)k * 7919u +
                        (uint64_t)d * 1000003u);
  AdTrc *st, *dy;
  mc_measure(&st, &dy, t, noise[ni], ni < 3, &rng);
  if (st && getenv("MEANS_EXACT_STATIC")) { /* experiment: the static trial without noise */
    ad_trc_free(st);
    st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  }
  int ok = st && dy;
  for (int p = 0; p < NP; p++) {
    AdAnalysisOptions o = ad_analysis_default_options();
    o.mass_kg = 65.0;
    o.height_m = 1.74;
    o.anthropometry = AD_ANTHRO_PAPER;
    o.path = paths[p];
    AdAnalysis *a = NULL;
    if (ok && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
      ml_torque_error(e + p * 7, a, t);
      if ((p == 0 || p == 3) && !jm_torque_error(je + (p ? 7 : 0), a, t))
        ok = 0;
      ad_analysis_free(a);
    } else
      for (int j = 0; j < 7; j++)
        e[p * 7 + j] = HUGE_VAL;
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  return ok;
}

/* Counts of one noise model over its conditions with the first n draws. */
typedef struct {
  int comps, lose, sure, rts_lose;
  int by_j[7], by_kind[5], by_len[2], by_band[4], comps_band[4], by_share[3], comps_share[3];
  int lose_vs_as, big_lose, big_comps; /* the better was angle smoothing; range >= floor */
  double worst, worst_big;
} Count;

static double mean_of(const double *x, int n)
{
  double s = 0.0;
  for (int d = 0; d < n; d++)
    s += x[d];
  return s / n;
}

/* e: [cond][p][j][draw], draws per entry */
static void count(Count *c, const double *e, const Cond *cond, int nc, int draws, int n,
                  double floor_nm)
{
  memset(c, 0, sizeof *c);
  for (int ci = 0; ci < nc; ci++) {
    if (!cond[ci].ok)
      continue;
    for (int j = 0; j < 7; j++) {
      const double *x[NP];
      double m[NP];
      for (int p = 0; p < NP; p++) {
        x[p] = e + (((size_t)ci * NP + (size_t)p) * 7 + (size_t)j) * (size_t)draws;
        m[p] = mean_of(x[p], n);
      }
      int bp = m[1] <= m[2] ? 1 : 2;
      double ratio = m[0] / m[bp];
      int b = band_of(cond[ci].range[j]);
      double sh = cond[ci].share[j];
      int si = sh < 0.1 ? 0 : sh < 0.3 ? 1 : 2;
      int big = cond[ci].range[j] >= floor_nm;
      c->comps++;
      c->comps_band[b]++;
      c->comps_share[si]++;
      c->big_comps += big;
      c->worst = fmax(c->worst, ratio);
      if (big)
        c->worst_big = fmax(c->worst_big, ratio);
      c->rts_lose += m[3] > 1.1 * m[bp];
      if (!(ratio > 1.1))
        continue;
      c->lose++;
      c->by_j[j]++;
      c->by_kind[kind_of(cond[ci].k)]++;
      c->by_len[cond[ci].li]++;
      c->by_band[b]++;
      c->by_share[si]++;
      c->lose_vs_as += bp == 2;
      c->big_lose += big;
      /* paired: default − 1.1 × better, mean against its standard error */
      double s = 0.0, s2 = 0.0;
      for (int d = 0; d < n; d++) {
        double v = x[0][d] - 1.1 * x[bp][d];
        s += v;
        s2 += v * v;
      }
      double mu = s / n, sd = sqrt(fmax(s2 / n - mu * mu, 0.0) * n / fmax(n - 1, 1));
      c->sure += n > 1 && mu > 2.0 * sd / sqrt((double)n);
    }
  }
}

int mc_means_experiment(int draws, int quick)
{
  static const double radii[3] = {0.02, 0.03, 0.05};
  static const double lengths[2] = {2.0, 10.0};
  static const int quick_mot[4] = {0, 12, 20, 22};
  const double floor_nm = 0.5;
  int nmot = quick ? 4 : NMOT, nc = nmot * 6;
  size_t per = (size_t)NCOND * NP * 7 * (size_t)draws;
  double *e = malloc(sizeof(double) * per * NNOISE);
  /* joint measure: [noise][cond][default, rts][j][draw] */
  double *je = malloc(sizeof(double) * (size_t)NCOND * 14 * (size_t)draws * NNOISE);
  Cond *cond = calloc((size_t)NCOND * NNOISE, sizeof *cond);
  if (!e || !je || !cond) {
    free(e);
    free(je);
    free(cond);
    return 1;
  }
  printf("# issue 9's bar on means over %d noise draws per condition; static trials of %zu "
         "frames (%.2f s)%s\n",
         draws, mc_static_frames, (double)mc_static_frames / 60.0, quick ? "; --quick" : "");
  for (int mi = 0; mi < nmot; mi++)
    for (int ri = 0; ri < 3; ri++)
      for (int li = 0; li < 2; li++) {
        int k = quick ? quick_mot[mi] : mi, ci = (mi * 3 + ri) * 2 + li;
        AdVlabSubject s;
        mc_subject(&s, radii[ri]);
        const char *name = "";
        AdVlabTrial *t = mc_matrix_trial(&s, k, lengths[li], &name);
        for (int ni = 0; ni < NNOISE; ni++) {
          Cond *c = &cond[ni * NCOND + ci];
          c->k = k;
          c->ri = ri;
          c->li = li;
          c->ok = t != NULL;
          if (!t)
            continue;
          ml_torque_range(c->range, t);
          for (int d = 0; d < draws; d++) {
            double ed[NP * 7], jd[14];
            c->ok &= one_draw(ed, jd, t, ni, k, ri, li, d);
            for (int p = 0; p < NP; p++)
              for (int j = 0; j < 7; j++)
                e[(size_t)ni * per +
                  (((size_t)ci * NP + (size_t)p) * 7 + (size_t)j) * (size_t)draws + (size_t)d] =
                    ed[p * 7 + j];
            for (int j = 0; j < 14; j++)
              je[(((size_t)ni * NCOND + (size_t)ci) * 14 + (size_t)j) * (size_t)draws +
                 (size_t)d] = jd[j];
            for (int j = 0; j < 7; j++) {
              if (d == 0)
                c->share[j] = jd[j] / ed[j];
            }
          }
        }
        ad_vlab_trial_free(t);
      }
  /* the spread of the per-draw ratio default / better (better by mean) */
  printf("\n## spread of one draw's ratio default / better of raw and angle smoothing\n\n"
         "| noise | CV median | CV 90th pct | draws for SE 0.03 (median / 90th) |\n"
         "|---|---|---|---|\n");
  double *cv = malloc(sizeof(double) * (size_t)nc * 7);
  for (int ni = 0; cv && ni < NNOISE; ni++) {
    int ncv = 0;
    for (int ci = 0; ci < nc; ci++) {
      const Cond *c = &cond[ni * NCOND + ci];
      if (!c->ok || draws < 2)
        continue;
      for (int j = 0; j < 7; j++) {
        const double *x[3];
        for (int p = 0; p < 3; p++)
          x[p] = e + (size_t)ni * per +
                 (((size_t)ci * NP + (size_t)p) * 7 + (size_t)j) * (size_t)draws;
        int bp = mean_of(x[1], draws) <= mean_of(x[2], draws) ? 1 : 2;
        double s = 0.0, s2 = 0.0;
        for (int d = 0; d < draws; d++) {
          double r = x[0][d] / x[bp][d];
          s += r;
          s2 += r * r;
        }
        double mu = s / draws;
        cv[ncv++] = sqrt(fmax(s2 / draws - mu * mu, 0.0) * draws / (draws - 1)) / mu;
      }
    }
    if (!ncv)
      continue;
    qsort(cv, (size_t)ncv, sizeof *cv, cmpd);
    double c50 = cv[ncv / 2], c90 = cv[(ncv * 9) / 10];
    printf("| %s | %.3f | %.3f | %.0f / %.0f |\n", noise_name[ni], c50, c90,
           ceil(c50 * c50 / 0.0009), ceil(c90 * c90 / 0.0009));
  }
  free(cv);
  printf("\n## losses: mean default > 1.1 x the better mean of raw and angle smoothing "
         "(\"sure\": paired difference > 2 SE)\n\n"
         "| noise | draws | losses of comps (sure) | range >= %.1f N m (worst ratio) | vs angle "
         "smoothing | rts > 1.1 x better | worst ratio |\n|---|---|---|---|---|---|---|\n",
         floor_nm);
  Count cnt[NNOISE];
  for (int ni = 0; ni < NNOISE; ni++)
    for (int half = 1; half >= 0; half--) {
      int n = half ? (draws + 1) / 2 : draws;
      if (half && n == draws)
        continue;
      Count c;
      count(&c, e + (size_t)ni * per, cond + ni * NCOND, nc, draws, n, floor_nm);
      printf("| %s | %d | %d of %d (%d) | %d of %d (%.2f) | %d | %d | %.2f |\n", noise_name[ni],
             n, c.lose, c.comps, c.sure, c.big_lose, c.big_comps, c.worst_big, c.lose_vs_as,
             c.rts_lose, c.worst);
      if (!half)
        cnt[ni] = c;
    }
  printf("\n## the losses (all %d draws) by component, motion kind, length\n\n| noise |", draws);
  for (int j = 0; j < 7; j++)
    printf(" %s |", mc_tnames[j]);
  for (int q = 0; q < 5; q++)
    printf(" %s |", kind_name[q]);
  printf(" 2 s | 10 s |\n|---|");
  for (int q = 0; q < 14; q++)
    printf("---|");
  printf("\n");
  for (int ni = 0; ni < NNOISE; ni++) {
    printf("| %s |", noise_name[ni]);
    for (int j = 0; j < 7; j++)
      printf(" %d |", cnt[ni].by_j[j]);
    for (int q = 0; q < 5; q++)
      printf(" %d |", cnt[ni].by_kind[q]);
    printf(" %d | %d |\n", cnt[ni].by_len[0], cnt[ni].by_len[1]);
  }
  printf("\n## the losses by the component's true range (N m) and by its share of its joint's "
         "net-moment range\n\n| noise | < 0.1 | 0.1-0.5 | 0.5-2 | >= 2 | share < 0.1 | "
         "0.1-0.3 | >= 0.3 |\n|---|---|---|---|---|---|---|---|\n");
  for (int ni = 0; ni < NNOISE; ni++) {
    printf("| %s |", noise_name[ni]);
    for (int b = 0; b < 4; b++)
      printf(" %d of %d |", cnt[ni].by_band[b], cnt[ni].comps_band[b]);
    for (int b = 0; b < 3; b++)
      printf(" %d of %d |", cnt[ni].by_share[b], cnt[ni].comps_share[b]);
    printf("\n");
  }
  if (getenv("MEANS_LIST"))
    for (int ni = 0; ni < NNOISE; ni++)
      for (int ci = 0; ci < nc; ci++) {
        const Cond *c = &cond[ni * NCOND + ci];
        for (int j = 0; c->ok && j < 7; j++) {
          double m[NP];
          for (int p = 0; p < NP; p++)
            m[p] = mean_of(e + (size_t)ni * per +
                               (((size_t)ci * NP + (size_t)p) * 7 + (size_t)j) * (size_t)draws,
                           draws);
          double best = fmin(m[1], m[2]);
          if (m[0] > 1.1 * best)
            fprintf(stderr,
                    "%s: %s %d, %.0f cm, %.0f s, %s: default %.3f raw %.3f angle %.3f rts %.3f "
                    "(x%.2f), range %.3f N m, share %.3f\n",
                    noise_name[ni], kind_name[kind_of(c->k)], c->k, radii[c->ri] * 100.0,
                    lengths[c->li], mc_tnames[j], m[0], m[1], m[2], m[3], m[0] / best,
                    c->range[j], c->share[j]);
        }
      }
  /* DESIGN §6 at 0.5 px: the default's and rts's worst means, both measures;
   * then how often rts's is above the default's, and where. */
  printf("\n## the worst mean over %d draws (its condition), default and rts, both measures\n\n",
         draws);
  mc_table_head("| noise | measure | lengths | path |", 4);
  int worse[NNOISE][2][2] = {{{0}}}; /* rts's worst mean above the default's */
  for (int ni = 0; ni < NNOISE; ni++)
    for (int mt = 0; mt < 2; mt++)
      for (int lsel = 0; lsel < 2; lsel++) {
        double wv[2][7];
        for (int w = 0; w < 2; w++) {
          printf("| %s | %s | %s | %s |", noise_name[ni], mt ? "joint" : "own range",
                 lsel ? "10 s" : "all", w ? "rts" : "default");
          for (int j = 0; j < 7; j++) {
            double wm = 0.0;
            int wc = -1;
            for (int ci = 0; ci < nc; ci++) {
              const Cond *c = &cond[ni * NCOND + ci];
              if (!c->ok || (lsel && c->li == 0))
                continue;
              const double *x =
                  mt ? je + (((size_t)ni * NCOND + (size_t)ci) * 14 + (size_t)(7 * w + j)) *
                                (size_t)draws
                     : e + (size_t)ni * per +
                           ((size_t)ci * NP * 7 + (size_t)(w ? 3 * 7 + j : j)) * (size_t)draws;
              double m = mean_of(x, draws);
              if (m > wm) {
                wm = m;
                wc = ci;
              }
            }
            wv[w][j] = wm;
            if (wc < 0)
              printf(" - |");
            else
              printf(" %.2f (%s %.0f/%.0f) |", wm, kind_name[kind_of(cond[ni * NCOND + wc].k)],
                     radii[cond[ni * NCOND + wc].ri] * 100.0, lengths[cond[ni * NCOND + wc].li]);
          }
          printf("\n");
        }
        for (int j = 0; j < 7; j++)
          worse[ni][mt][lsel] += wv[1][j] > wv[0][j];
      }
  printf("\n## rts against the default on means: worst-mean entries where rts's is higher (of 7 "
         "per noise), and condition-components where rts's mean > 1.1 x the default's\n\n"
         "| noise | own range, all | own range, 10 s | joint, all | joint, 10 s | comps rts > "
         "1.1 x default (own range) | of which 2 s | of which lift/reach/sideways |\n"
         "|---|---|---|---|---|---|---|---|\n");
  for (int ni = 0; ni < NNOISE; ni++) {
    int nw = 0, n2 = 0, nk = 0;
    for (int ci = 0; ci < nc; ci++) {
      const Cond *c = &cond[ni * NCOND + ci];
      for (int j = 0; c->ok && j < 7; j++) {
        const double *x0 = e + (size_t)ni * per + ((size_t)ci * NP * 7 + (size_t)j) * (size_t)draws;
        double m0 = mean_of(x0, draws), m3 = mean_of(x0 + (size_t)21 * (size_t)draws, draws);
        if (m3 > 1.1 * m0) {
          nw++;
          n2 += c->li == 0;
          nk += kind_of(c->k) >= 2;
          if (getenv("MEANS_LIST"))
            fprintf(stderr, "rts worse, %s: %s %d, %.0f cm, %.0f s, %s: default %.3f rts %.3f\n",
                    noise_name[ni], kind_name[kind_of(c->k)], c->k, radii[c->ri] * 100.0,
                    lengths[c->li], mc_tnames[j], m0, m3);
        }
      }
    }
    printf("| %s | %d | %d | %d | %d | %d | %d | %d |\n", noise_name[ni], worse[ni][0][0],
           worse[ni][0][1], worse[ni][1][0], worse[ni][1][1], nw, n2, nk);
  }
  free(e);
  free(je);
  free(cond);
  return 0;
}
