/* The band of a car control's demand / capacity (control_band.c):
 *  1. capacity only (no anthropometry): a hand-built control and peak
 *     bands, the band by hand — r·exp(±z·sd/c), sd = (hi − lo)/2z of the
 *     peak in the demand's direction (a decoy band in the other direction),
 *     ∞ upper end when the capacity's lower end is below 0.05 N·m, the
 *     never-produced moment's lower end from the peak's upper end, NaN
 *     where the ratio is NaN, the limiting joint's band;
 *  2. the demand's spread: no control force, the wrist held straight, so
 *     the elbow's demand is the weight of forearm and hand on levers along
 *     the forearm: M ∝ m2·a2 + m3·(L2 + a3). Its relative sd by the chain
 *     rule from the spread table (mass and CoM of both segments, with the
 *     products' second-order terms) against the draws': within 10 % at the
 *     default count, 5 % at 2000 (argument "converge"); the combined band's log half-width
 *     against z·√(sc² + sd²) within 10 % (fails if either sd is dropped);
 *  3. counts: n_draws reported, fewer than 2 refused, none without the
 *     anthropometric source.
 * About 260 posture solves (2300 with "converge"): 0.02 / 0.14 s. */
#include "ad_test.h"
#include "armdyn/uncertainty.h"

#include <math.h>
#include <string.h>

static const double Z95 = 1.959963984540054; /* Φ⁻¹(0.975) */

static AdUncScalar band(double v, double lo, double hi)
{
  return (AdUncScalar){v, lo, hi};
}

static void test_capacity_only(void)
{
  AdControlOptions opt = ad_control_default_options();
  AdUncOptions uo = ad_unc_default_options();
  AdUncResult r;
  memset(&r, 0, sizeof r);
  r.sources = AD_UNC_MARKERS;
  AdControlDemand d;
  memset(&d, 0, sizeof d);
  const int S = AD_UNC_SERIES_MOMENT;
  /* k = 3: demand +10, capacity 20 ± 2 (z·sd/c = 0.1). Decoy below. */
  d.demand_Nm[3] = 10.0;
  d.capacity_Nm[3] = 20.0;
  d.capacity_ratio[3] = 0.5;
  r.peak_max[S + 3] = band(20.0, 18.0, 22.0);
  r.peak_min[S + 3] = band(-20.0, -30.0, -10.0);
  /* k = 0: demand −6, capacity 12 from peak_min −12 ± 2.4 (z·sd/c = 0.2). */
  d.demand_Nm[0] = -6.0;
  d.capacity_Nm[0] = 12.0;
  d.capacity_ratio[0] = 0.5;
  r.peak_min[S + 0] = band(-12.0, -14.4, -9.6);
  r.peak_max[S + 0] = band(12.0, 6.0, 18.0);
  /* k = 1: capacity 1 ± 1: lower end 0 < 0.05, so the upper end ∞. */
  d.demand_Nm[1] = 5.0;
  d.capacity_Nm[1] = 1.0;
  d.capacity_ratio[1] = 5.0;
  r.peak_max[S + 1] = band(1.0, 0.0, 2.0);
  /* k = 2: demand below the floor: NaN. */
  d.demand_Nm[2] = 0.01;
  d.capacity_ratio[2] = NAN;
  r.peak_max[S + 2] = band(3.0, 2.0, 4.0);
  /* k = 4: never produced (ratio ∞); the peak's upper end 0.5 N·m. */
  d.demand_Nm[4] = 2.0;
  d.capacity_Nm[4] = 0.0;
  d.capacity_ratio[4] = INFINITY;
  r.peak_max[S + 4] = band(0.0, -0.5, 0.5);
  /* k = 5: never produced, peak's upper end below the floor: [∞, ∞]. */
  d.demand_Nm[5] = -1.0;
  d.capacity_ratio[5] = INFINITY;
  r.peak_min[S + 5] = band(0.5, 0.2, 0.8);
  /* k = 6: unknown peak band: NaN band. */
  d.demand_Nm[6] = 1.0;
  d.capacity_Nm[6] = 4.0;
  d.capacity_ratio[6] = 0.25;
  r.peak_max[S + 6] = band(4.0, NAN, NAN);
  d.limiting = 3;
  d.limiting_ratio = 0.5;
  AdControl c;
  memset(&c, 0, sizeof c);
  AdModel m;
  ad_model_paper(&m);
  AdControlBand b;
  AdError err;
  AD_CHECK(ad_control_band(&b, &d, &m, &c, &opt, &r, &uo, 64, &err) == AD_OK);
  AD_CHECK(b.n_draws == 0);
  AD_CHECK_REL(b.ratio[3].lo, 0.5 * exp(-0.1), 1e-12, 0);
  AD_CHECK_REL(b.ratio[3].hi, 0.5 * exp(0.1), 1e-12, 0);
  AD_CHECK_REL(b.ratio[3].value, 0.5, 1e-15, 0);
  AD_CHECK_REL(b.capacity_rel_sd[3], 0.1 / Z95, 1e-9, 0);
  AD_CHECK_REL(b.ratio[0].lo, 0.5 * exp(-0.2), 1e-12, 0);
  AD_CHECK_REL(b.ratio[0].hi, 0.5 * exp(0.2), 1e-12, 0);
  AD_CHECK_REL(b.ratio[1].lo, 5.0 * exp(-1.0), 1e-12, 0);
  AD_CHECK(isinf(b.ratio[1].hi));
  AD_CHECK(isnan(b.ratio[2].value) && isnan(b.ratio[2].lo) && isnan(b.ratio[2].hi));
  AD_CHECK_REL(b.ratio[4].lo, 2.0 / 0.5, 1e-12, 0);
  AD_CHECK(isinf(b.ratio[4].hi));
  AD_CHECK(isinf(b.ratio[5].lo) && isinf(b.ratio[5].hi));
  AD_CHECK(isnan(b.ratio[6].lo) && isnan(b.ratio[6].hi));
  AD_CHECK(b.limiting.lo == b.ratio[3].lo && b.limiting.hi == b.ratio[3].hi);
}

/* Relative sd of M = g·u·(m2·a2 + m3·(L2 + a3)) by the chain rule: each
 * factor's independent Gaussian term, plus the products' (x·y) terms. */
static double hand_rel_sd(const AdModel *m, const AdAnthroSpread *s)
{
  double m2 = m->body[1].mass, m3 = m->body[2].mass;
  double L2 = m->body[1].a + m->body[1].b, L3 = m->body[2].a + m->body[2].b;
  double a2 = m->body[1].a, a3 = m->body[2].a;
  double M = m2 * a2 + m3 * (L2 + a3);
  double t[6] = {m2 * a2 * s->mass_rel_sd[1],
                 m2 * L2 * s->com_sd[1],
                 m3 * (L2 + a3) * s->mass_rel_sd[2],
                 m3 * L3 * s->com_sd[2],
                 m2 * L2 * s->mass_rel_sd[1] * s->com_sd[1],
                 m3 * L3 * s->mass_rel_sd[2] * s->com_sd[2]};
  double v = 0.0;
  for (int i = 0; i < 6; i++)
    v += t[i] * t[i];
  return sqrt(v) / M;
}

/* 1 for the convergence check (argument "converge": 2000 draws, suite
 * slow, so not under valgrind, 9 s there). */
static int converge;

static void test_demand_spread(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdControlOptions opt = ad_control_default_options();
  /* The wrist held straight: hand in line with the forearm. */
  opt.sigma_rad[5] = opt.sigma_rad[6] = 1e-4;
  AdControl c;
  memset(&c, 0, sizeof c);
  strcpy(c.name, "test");
  c.arm = -1;
  /* Shoulder-relative (0.35, 0, −0.15) m for the right arm. */
  c.pos_m = ad_v3(0.35, -opt.shoulder_half_width_m, -0.15);
  AdCapacity cap;
  ad_capacity_clear(&cap);
  for (int k = 0; k < AD_N_MOMENTS; k++)
    cap.pos_Nm[k] = cap.neg_Nm[k] = 20.0;
  AdControlDemand d;
  AdError err;
  AdStatus st = ad_control_evaluate(&d, &m, &c, &opt, NULL, &cap, NULL, AD_SEX_MALE, 40, &err);
  AD_CHECK(st == AD_OK);
  AD_CHECK(d.posture_error_m < 1e-3);
  AD_CHECK(fabs(d.angle_rad[5]) < 1e-3 && fabs(d.angle_rad[6]) < 1e-3);
  const int E = AD_MOM_ELBOW_FLEXION;
  AD_CHECK(fabs(d.demand_Nm[E]) > 1.0);
  AdUncResult r;
  memset(&r, 0, sizeof r);
  r.sources = AD_UNC_MARKERS | AD_UNC_ANTHROPOMETRY;
  /* Capacity 20 ± 3 N·m: z·sc = 0.15, of the demand's order. */
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    r.peak_max[AD_UNC_SERIES_MOMENT + k] = band(20.0, 17.0, 23.0);
    r.peak_min[AD_UNC_SERIES_MOMENT + k] = band(-20.0, -23.0, -17.0);
  }
  AdUncOptions uo = ad_unc_default_options();
  uo.seed = 11;
  double want = hand_rel_sd(&m, &uo.spread);
  AdControlBand b;
  AD_CHECK(ad_control_band(&b, &d, &m, &c, &opt, &r, &uo, AD_CONTROL_BAND_DRAWS, &err) == AD_OK);
  AD_CHECK(b.n_draws == AD_CONTROL_BAND_DRAWS);
  printf("elbow demand %.3f N·m: rel sd %d draws %.4f, by hand %.4f\n", d.demand_Nm[E],
         b.n_draws, b.demand_rel_sd[E], want);
  AD_CHECK_REL(b.demand_rel_sd[E], want, 0.10, 0);
  double half = log(b.ratio[E].hi / b.ratio[E].value);
  double sc = 3.0 / Z95 / 20.0;
  AD_CHECK_REL(half, Z95 * hypot(sc, want), 0.10, 0);
  AD_CHECK_REL(log(b.ratio[E].value / b.ratio[E].lo), half, 1e-9, 0);
  if (converge) {
    AD_CHECK(ad_control_band(&b, &d, &m, &c, &opt, &r, &uo, 2000, &err) == AD_OK);
    AD_CHECK(b.n_draws == 2000);
    printf("rel sd 2000 draws %.4f\n", b.demand_rel_sd[E]);
    AD_CHECK_REL(b.demand_rel_sd[E], want, 0.05, 0);
  }
  /* Counts. */
  AD_CHECK(ad_control_band(&b, &d, &m, &c, &opt, &r, &uo, 1, &err) == AD_ERR_BAD_INPUT);
  r.sources = AD_UNC_MARKERS;
  AD_CHECK(ad_control_band(&b, &d, &m, &c, &opt, &r, &uo, 1, &err) == AD_OK);
  AD_CHECK(b.n_draws == 0 && b.demand_rel_sd[E] == 0.0);
  AD_CHECK_REL(log(b.ratio[E].hi / b.ratio[E].value), Z95 * sc, 1e-9, 0);
}

int main(int argc, char **argv)
{
  converge = argc > 1 && strcmp(argv[1], "converge") == 0;
  AD_TEST_RUN(test_capacity_only);
  AD_TEST_RUN(test_demand_spread);
  return ad_test_finish();
}
