/* anthropometry.h — body-segment parameters of the arm model from a
 * patient's body mass, height, sex and (optionally) measured segment lengths.
 *
 * Pipeline position: the static trial (DESIGN §1, step 4). Its output, one
 * AdSegmentParams per body (1 upper arm, 2 forearm, 3 hand), is what the arm
 * model is built from (mass, CoM offsets a and b, principal inertias in the
 * body frame of DESIGN §3: x along the long axis pointing to the proximal
 * joint, y the flexion axis, z = x × y, origin at the centre of mass).
 *
 * Segment length L = a + b is always joint centre to joint centre (shoulder
 * → elbow, elbow → wrist, wrist → hand end = mid(MC2, MC5)), as in the
 * paper's Table II, whatever the endpoints of the source table were.
 *
 * Methods (REFERENCE §0.3, §5):
 * - AD_ANTHRO_PAPER: the paper's Table II, exactly (65 kg, 1.74 m male).
 * - AD_ANTHRO_DEMPSTER_WINTER: Dempster's cadaver fractions as tabulated by
 *   Winter (mass, CoM from the proximal joint, radius of gyration about the
 *   CoM). Dempster gives one transverse radius; the longitudinal inertia is
 *   0.30 × transverse for the upper arm and forearm and 0.60 × for the hand
 *   (the ratios the paper's Table II implies).
 * - AD_ANTHRO_CLAUSER: Clauser, McConville & Young 1969 mass fractions and
 *   CoM positions. Clauser 1969 measured no inertia: radii of gyration are
 *   Dempster's (as above). The hand CoM is given by Clauser as a fraction of
 *   the wrist-to-fingertip length, taken as L3 / 0.459: the ratio of de
 *   Leva's wrist→3rd-metacarpal to wrist→3rd-fingertip lengths implied by
 *   its two hand CoM fractions (0.3624 / 0.790 male, 0.3427 / 0.7474 female).
 * - AD_ANTHRO_DE_LEVA: de Leva 1996 (Zatsiorsky–Seluyanov adjusted), male or
 *   female by `sex`; three radii of gyration: sagittal (about the
 *   antero-posterior axis, body z), transverse (about the medio-lateral
 *   axis, body y) and longitudinal (body x). De Leva's endpoints differ from
 *   Dempster's (hand to the 3rd metacarpal head, CoM of the upper arm from
 *   the shoulder joint centre located differently): its fractions are
 *   applied to our joint-centre lengths as they are, so its CoM positions
 *   differ from Table II by design.
 *
 * Lengths not measured (length_m[i] == 0) are derived from height with the
 * fractions of de Leva 1996, Table 1 (mean segment lengths of its reference
 * population over its mean stature, by sex): see ad_anthro_length_fraction.
 *
 * All functions are pure and thread-safe.
 */
#ifndef ARMDYN_ANTHROPOMETRY_H
#define ARMDYN_ANTHROPOMETRY_H

#include "armdyn/model.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  AD_ANTHRO_PAPER = 0,
  AD_ANTHRO_DEMPSTER_WINTER,
  AD_ANTHRO_CLAUSER,
  AD_ANTHRO_DE_LEVA,
  AD_ANTHRO_N_METHODS
} AdAnthroMethod;

typedef enum { AD_SEX_MALE = 0, AD_SEX_FEMALE } AdSex;

/* Segment indices (body i of the paper is index i − 1). */
enum { AD_SEG_UPPER_ARM = 0, AD_SEG_FOREARM = 1, AD_SEG_HAND = 2, AD_N_SEGMENTS = 3 };

/* What the technician enters or the static trial measures. */
typedef struct {
  double mass_kg;     /* whole-body mass, kg, > 0 and ≤ 400 */
  double height_m;    /* stature, m, 0.5 … 2.5 */
  AdSex sex;          /* selects de Leva's male or female table */
  double length_m[3]; /* measured joint-centre lengths a + b, m, per segment;
                         0 = not measured (derived from height), else 0.02 … 1 */
} AdAnthroInput;

/* Inertial and geometric parameters of one body (DESIGN §3 body frame):
 * the model's AdBodyParams (mass kg; a, b m; Jxx, Jyy, Jzz kg·m² about the
 * CoM), so the output feeds ad_model_init() directly. */
typedef AdBodyParams AdSegmentParams;

/* Dimensionless constants of one method for one segment, as the source
 * tabulates them (for the conformance test against the published tables). */
typedef struct {
  double mass;      /* segment mass / body mass */
  double com_prox;  /* CoM distance from the proximal joint / segment length */
  double rg_trans;  /* radius of gyration about y through the CoM / length */
  double rg_sag;    /* radius of gyration about z through the CoM / length */
  double rg_long;   /* radius of gyration about x through the CoM / length */
  double long_ratio;/* Jxx / Jyy when rg_long is derived (Dempster, Clauser), else 0 */
} AdAnthroFractions;

/* The fractions of `method` (not AD_ANTHRO_PAPER) for segment `seg`
 * (0 … 2) and `sex` (used by de Leva only). Returns AD_ERR_RANGE for an
 * unknown method or segment, AD_OK otherwise. For Clauser's hand, com_prox
 * is the published fraction of the wrist-to-fingertip length. */
AdStatus ad_anthro_fractions(AdAnthroFractions *out, AdAnthroMethod method, AdSex sex, int seg);

/* Joint-centre length of segment `seg` as a fraction of stature used when
 * it is not measured (de Leva 1996, Table 1). 0 for an unknown segment. */
double ad_anthro_length_fraction(AdSex sex, int seg);

/* Computes the three bodies' parameters.
 * out: 3 entries (upper arm, forearm, hand), written on success only.
 * in: may be NULL for AD_ANTHRO_PAPER (which ignores it; when given it is
 *     still checked). For the other methods it is required.
 * Returns AD_OK; AD_ERR_BAD_INPUT (message naming the field) for a mass,
 * height or length that is not finite or out of range, or an unknown sex;
 * AD_ERR_RANGE for an unknown method. */
AdStatus ad_anthropometry_compute(AdSegmentParams out[3], AdAnthroMethod method,
                                  const AdAnthroInput *in, AdError *err);

/* "paper", "dempster", "clauser", "deleva"; NULL for an unknown method. */
const char *ad_anthro_method_name(AdAnthroMethod method);
/* Parses the names above (and "winter", "de-leva"); AD_ERR_BAD_INPUT otherwise. */
AdStatus ad_anthro_method_parse(const char *name, AdAnthroMethod *method, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
