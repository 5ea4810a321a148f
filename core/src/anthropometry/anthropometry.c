/* anthropometry.c — segment mass, CoM position and inertia of the three arm
 * bodies from body mass, height, sex and segment lengths (see
 * anthropometry.h for the methods and their sources).
 *
 * Pipeline position: static trial → these parameters → the arm model
 * (paper Table II is the reference these methods are compared against).
 *
 * For a segment of length L (joint centre to joint centre), mass fraction
 * μ, CoM fraction c from the proximal joint and radius-of-gyration fraction
 * ρ about an axis through the CoM:
 *   m = μ M,  a = c L,  b = (1 − c) L,  J = m (ρ L)².
 */
#include "armdyn/anthropometry.h"

#include <math.h>
#include <string.h>

static const char *const segment_names[AD_N_SEGMENTS] = {"upper arm", "forearm", "hand"};

/* Dempster via Winter (Biomechanics and Motor Control of Human Movement,
 * Table 4.1): mass, CoM from proximal, Rg about the CoM; longitudinal ratio
 * Jxx/Jtransverse (REFERENCE §0.3). */
static const AdAnthroFractions dempster[AD_N_SEGMENTS] = {
  {0.028, 0.436, 0.322, 0.322, 0.0, 0.30},
  {0.016, 0.430, 0.303, 0.303, 0.0, 0.30},
  {0.006, 0.506, 0.297, 0.297, 0.0, 0.60},
};

/* Clauser, McConville & Young 1969 (AMRL-TR-69-70): mass and CoM; hand CoM
 * as a fraction of the wrist-to-fingertip length. Radii from Dempster. */
static const double clauser_mass[AD_N_SEGMENTS] = {0.0263, 0.0161, 0.0065};
static const double clauser_com[AD_N_SEGMENTS] = {0.513, 0.3896, 0.1802};

/* de Leva 1996 (J Biomech 29:1223), Table 4: [male, female] mass, CoM from
 * the proximal endpoint, Rg sagittal / transverse / longitudinal. Endpoints:
 * SJC–EJC, EJC–WJC, WJC–MET3. */
static const AdAnthroFractions de_leva[2][AD_N_SEGMENTS] = {
  { /* male */
    {0.0271, 0.5772, 0.269, 0.285, 0.158, 0.0},
    {0.0162, 0.4574, 0.265, 0.276, 0.121, 0.0},
    {0.0061, 0.7900, 0.513, 0.628, 0.401, 0.0},
  },
  { /* female */
    {0.0255, 0.5754, 0.260, 0.278, 0.148, 0.0},
    {0.0138, 0.4559, 0.257, 0.261, 0.094, 0.0},
    {0.0056, 0.7474, 0.454, 0.531, 0.335, 0.0},
  },
};
/* de Leva's hand CoM from the wrist as a fraction of WJC–DAC3 ("Hand 2"),
 * used only to relate the wrist→MET3 and wrist→fingertip lengths. */
static const double de_leva_hand_com_dac3[2] = {0.3624, 0.3427};

/* de Leva 1996, Table 1: mean joint-centre segment lengths (mm) of the
 * reference population over its mean stature (mm): male 1741 mm, upper arm
 * 281.7, forearm 268.9, hand (WJC–MET3) 86.2; female 1735 mm, 275.1, 264.3,
 * 78.0. */
static const double length_fraction[2][AD_N_SEGMENTS] = {
  {281.7 / 1741.0, 268.9 / 1741.0, 86.2 / 1741.0},
  {275.1 / 1735.0, 264.3 / 1735.0, 78.0 / 1735.0},
};

double ad_anthro_length_fraction(AdSex sex, int seg)
{
  if ((sex != AD_SEX_MALE && sex != AD_SEX_FEMALE) || seg < 0 || seg >= AD_N_SEGMENTS)
    return 0.0;
  return length_fraction[sex][seg];
}

AdStatus ad_anthro_fractions(AdAnthroFractions *out, AdAnthroMethod method, AdSex sex, int seg)
{
  AD_ASSERT(out);
  if (seg < 0 || seg >= AD_N_SEGMENTS)
    return AD_ERR_RANGE;
  switch (method) {
  case AD_ANTHRO_DEMPSTER_WINTER:
    *out = dempster[seg];
    return AD_OK;
  case AD_ANTHRO_CLAUSER:
    *out = dempster[seg];
    out->mass = clauser_mass[seg];
    out->com_prox = clauser_com[seg];
    return AD_OK;
  case AD_ANTHRO_DE_LEVA:
    if (sex != AD_SEX_MALE && sex != AD_SEX_FEMALE)
      return AD_ERR_RANGE;
    *out = de_leva[sex][seg];
    return AD_OK;
  case AD_ANTHRO_PAPER:
  case AD_ANTHRO_N_METHODS:
    break;
  }
  return AD_ERR_RANGE;
}

static AdStatus check_input(const AdAnthroInput *in, AdError *err)
{
  if (!isfinite(in->mass_kg) || in->mass_kg <= 0.0 || in->mass_kg > 400.0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "anthropometry: body mass %g kg is not in (0, 400] kg", in->mass_kg);
  if (!isfinite(in->height_m) || in->height_m < 0.5 || in->height_m > 2.5)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "anthropometry: height %g m is not in [0.5, 2.5] m", in->height_m);
  if (in->sex != AD_SEX_MALE && in->sex != AD_SEX_FEMALE)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "anthropometry: sex %d is neither male nor female",
                        (int)in->sex);
  for (int s = 0; s < AD_N_SEGMENTS; s++) {
    double l = in->length_m[s];
    if (l == 0.0)
      continue;
    if (!isfinite(l) || l < 0.02 || l > 1.0)
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "anthropometry: %s length %g m is not in [0.02, 1] m (0 = not measured)",
                          segment_names[s], l);
  }
  return AD_OK;
}

static void segment_from_fractions(AdSegmentParams *p, const AdAnthroFractions *f,
                                   double body_mass, double length, double com_from_prox)
{
  p->mass = f->mass * body_mass;
  p->a = com_from_prox;
  p->b = length - com_from_prox;
  double ky = f->rg_trans * length, kz = f->rg_sag * length;
  p->Jyy = p->mass * ky * ky;
  p->Jzz = p->mass * kz * kz;
  if (f->long_ratio > 0.0) {
    p->Jxx = f->long_ratio * p->Jyy;
  } else {
    double kx = f->rg_long * length;
    p->Jxx = p->mass * kx * kx;
  }
}

AdStatus ad_anthropometry_compute(AdSegmentParams out[3], AdAnthroMethod method,
                                  const AdAnthroInput *in, AdError *err)
{
  AD_ASSERT(out);
  if (method < 0 || method >= AD_ANTHRO_N_METHODS)
    return ad_error_set(err, AD_ERR_RANGE, "anthropometry: unknown method %d", (int)method);
  if (!in) {
    if (method != AD_ANTHRO_PAPER)
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "anthropometry: method %s needs body mass, height and sex",
                          ad_anthro_method_name(method));
  } else {
    AdStatus st = check_input(in, err);
    if (st != AD_OK)
      return st;
  }
  if (method == AD_ANTHRO_PAPER) {
    /* Table II lives in one place: the model's paper preset */
    for (int s = 0; s < AD_N_SEGMENTS; s++)
      out[s] = ad_model_paper_body(s);
    return AD_OK;
  }

  AdSegmentParams res[AD_N_SEGMENTS];
  for (int s = 0; s < AD_N_SEGMENTS; s++) {
    double len = in->length_m[s] > 0.0 ? in->length_m[s]
                                       : length_fraction[in->sex][s] * in->height_m;
    AdAnthroFractions f;
    AdStatus st = ad_anthro_fractions(&f, method, in->sex, s);
    if (st != AD_OK)
      return ad_error_set(err, st, "anthropometry: no %s table for the %s",
                          ad_anthro_method_name(method), segment_names[s]);
    double com = f.com_prox * len;
    if (method == AD_ANTHRO_CLAUSER && s == AD_SEG_HAND) {
      /* Clauser's hand CoM is a fraction of the wrist-to-fingertip length. */
      double met3_over_dac3 = de_leva_hand_com_dac3[in->sex] / de_leva[in->sex][AD_SEG_HAND].com_prox;
      com = f.com_prox * len / met3_over_dac3;
    }
    segment_from_fractions(&res[s], &f, in->mass_kg, len, com);
  }
  memcpy(out, res, sizeof res);
  return AD_OK;
}

const char *ad_anthro_method_name(AdAnthroMethod method)
{
  switch (method) {
  case AD_ANTHRO_PAPER: return "paper";
  case AD_ANTHRO_DEMPSTER_WINTER: return "dempster";
  case AD_ANTHRO_CLAUSER: return "clauser";
  case AD_ANTHRO_DE_LEVA: return "deleva";
  case AD_ANTHRO_N_METHODS: break;
  }
  return NULL;
}

AdStatus ad_anthro_method_parse(const char *name, AdAnthroMethod *method, AdError *err)
{
  AD_ASSERT(method);
  static const struct { const char *name; AdAnthroMethod m; } names[] = {
    {"paper", AD_ANTHRO_PAPER},     {"dempster", AD_ANTHRO_DEMPSTER_WINTER},
    {"winter", AD_ANTHRO_DEMPSTER_WINTER}, {"clauser", AD_ANTHRO_CLAUSER},
    {"deleva", AD_ANTHRO_DE_LEVA},  {"de-leva", AD_ANTHRO_DE_LEVA},
  };
  if (name)
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
      if (strcmp(name, names[i].name) == 0) {
        *method = names[i].m;
        return AD_OK;
      }
  return ad_error_set(err, AD_ERR_BAD_INPUT,
                      "anthropometry: unknown method '%s' (paper, dempster, clauser or deleva)",
                      name ? name : "(null)");
}
