/* norms.h — normative maximal isometric joint moments, for "% of norm".
 *
 * Pipeline position: metrics (after the analysis), read by the summary,
 * the results screen, the report and the car-control check (controls.h).
 *
 * Data (data/norms/, REFERENCE §6; every row names its source):
 *  isometric.csv   moment,direction,sex,age_ref_y,mean_Nm,sd_Nm,n_subjects,estimate,source
 *    moment     a clinical moment name (metrics.h: shoulder_flexion …)
 *    direction  "+" (the moment's positive sense: flexion, abduction,
 *               internal rotation, pronation, radial deviation) or "-"
 *    sex        male | female | any
 *    age_ref_y  the age the value stands for (years; the sample's mean or
 *               the young-adult reference)
 *    mean_Nm    > 0, the magnitude; sd_Nm may be empty (spread not given)
 *    estimate   0 measured as given by the source, 1 derived/estimated
 *    A moment and direction with no row has NO NORM: the lookup says so
 *    (found = 0) and nothing is invented.
 *  factors.csv     kind,joint,sex,age_y,value,estimate,source
 *    kind "sex":  value = female / male ratio for `joint` (shoulder, elbow,
 *                 forearm, wrist or all), used when no row of the
 *                 patient's sex exists (age_y empty);
 *    kind "age":  points (age_y, value) of a relative-strength curve
 *                 (1 at the reference), interpolated linearly and held
 *                 constant beyond its ends; the norm is scaled by
 *                 curve(patient age) / curve(age_ref_y).
 * Joint of a moment: shoulder_* → shoulder, elbow_flexion → elbow,
 * elbow_pronation → forearm, wrist_* → wrist. A row for the patient's sex
 * wins over "any", which wins over the other sex (scaled by the factor).
 * Lines starting with '#' are comments.
 */
#ifndef ARMDYN_NORMS_H
#define ARMDYN_NORMS_H

#include <stddef.h>

#include "armdyn/anthropometry.h"
#include "armdyn/status.h"

#define AD_NORM_TEXT 256

typedef enum { AD_NORM_SEX_MALE = 0, AD_NORM_SEX_FEMALE, AD_NORM_SEX_ANY } AdNormSex;

typedef struct {
  int moment;         /* AD_MOM_* */
  int direction;      /* +1 or −1 */
  AdNormSex sex;
  double age_ref_y;   /* years */
  double mean_Nm;     /* N·m, > 0 */
  double sd_Nm;       /* N·m, NaN when not given */
  int n_subjects;     /* 0 when not given */
  int estimate;
  char source[AD_NORM_TEXT];
} AdNormRow;

typedef struct {
  int kind;           /* 0 sex, 1 age */
  int joint;          /* 0 shoulder, 1 elbow, 2 forearm, 3 wrist, 4 all */
  double age_y;       /* years (age curve); NaN for a sex factor */
  double value;
  int estimate;
  char source[AD_NORM_TEXT];
} AdNormFactor;

/* Owned by the caller: ad_norms_read → ad_norms_free. */
typedef struct {
  size_t n_rows;
  AdNormRow *row;
  size_t n_factors;
  AdNormFactor *factor;
} AdNormTable;

/* Reads dir/isometric.csv and dir/factors.csv (factors.csv optional).
 * AD_ERR_IO naming the file; AD_ERR_PARSE naming file, line and column;
 * AD_ERR_NOMEM. */
AdStatus ad_norms_read(AdNormTable **out, const char *dir, AdError *err);
void ad_norms_free(AdNormTable *t); /* NULL accepted */

/* The norm that applies to one patient. */
typedef struct {
  int found;          /* 0: no norm for this moment and direction */
  double mean_Nm;     /* N·m, scaled for sex and age */
  double sd_Nm;       /* N·m, scaled likewise; NaN when the source gives none */
  double sex_factor;  /* applied (1 when the row's sex is the patient's or "any") */
  double age_factor;  /* applied */
  int estimate;       /* 1 when the row or a factor applied is an estimate */
  char source[AD_NORM_TEXT * 2]; /* the row's source, then the factors' ("; "-joined) */
} AdNormValue;

/* The norm for moment (AD_MOM_*) in direction (+1/−1) for a patient of
 * sex and age (years; NaN = unknown: no age factor). t may be NULL (no
 * norm). Never fails. */
void ad_norms_lookup(AdNormValue *out, const AdNormTable *t, int moment, int direction, AdSex sex,
                     double age_years);

/* 100 |value| / norm mean, % ; NaN when there is no norm or value is NaN.
 * The direction of value must be that of the norm (the caller looks the
 * norm up with the sign of value). */
double ad_norms_percent(double value_Nm, const AdNormValue *norm);

#endif
