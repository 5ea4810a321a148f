/* norms.c — normative maximal isometric moments: reading data/norms/ and
 * the lookup for one patient's sex and age (norms.h).
 *
 * Pipeline position: metrics; used by the summary ("% of norm") and the
 * car-control check.
 */
#include "armdyn/norms.h"

#include "armdyn/csv.h"
#include "armdyn/metrics.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ad_norms_free(AdNormTable *t)
{
  if (!t)
    return;
  free(t->row);
  free(t->factor);
  free(t);
}

/* A number, or NaN for an empty cell. */
static AdStatus opt_double(const AdCsv *csv, size_t row, int col, double *v, AdError *err)
{
  if (ad_csv_text(csv, row, (size_t)col)[0] == '\0') {
    *v = NAN;
    return AD_OK;
  }
  return ad_csv_double(csv, row, (size_t)col, v, err);
}

static AdStatus parse_sex(const AdCsv *csv, size_t row, int col, AdNormSex *sex, AdError *err)
{
  const char *s = ad_csv_text(csv, row, (size_t)col);
  if (strcmp(s, "male") == 0)
    *sex = AD_NORM_SEX_MALE;
  else if (strcmp(s, "female") == 0)
    *sex = AD_NORM_SEX_FEMALE;
  else if (strcmp(s, "any") == 0)
    *sex = AD_NORM_SEX_ANY;
  else
    return ad_csv_cell_error(csv, row, (size_t)col, err, "is not male, female or any");
  return AD_OK;
}

static AdStatus parse_flag(const AdCsv *csv, size_t row, int col, int *flag, AdError *err)
{
  const char *s = ad_csv_text(csv, row, (size_t)col);
  if (strcmp(s, "0") != 0 && strcmp(s, "1") != 0)
    return ad_csv_cell_error(csv, row, (size_t)col, err, "is not 0 or 1");
  *flag = s[0] == '1';
  return AD_OK;
}

static void copy_text(char *dst, size_t cap, const char *src)
{
  snprintf(dst, cap, "%s", src);
}

static AdStatus read_rows(AdNormTable *t, const char *path, AdError *err)
{
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_read(path, &csv, err);
  if (st != AD_OK)
    return st;
  static const char *const cols[] = {"moment", "direction", "sex",      "age_ref_y", "mean_Nm",
                                     "sd_Nm",  "n_subjects", "estimate", "source"};
  int c[9];
  for (int k = 0; k < 9 && st == AD_OK; k++)
    st = ad_csv_require(csv, cols[k], &c[k], err);
  size_t n = ad_csv_n_rows(csv);
  if (st == AD_OK && !(t->row = calloc(n ? n : 1, sizeof *t->row)))
    st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  for (size_t r = 0; st == AD_OK && r < n; r++) {
    AdNormRow *row = &t->row[r];
    row->moment = ad_moment_index(ad_csv_text(csv, r, (size_t)c[0]));
    if (row->moment < 0) {
      st = ad_csv_cell_error(csv, r, (size_t)c[0], err, "is not a clinical moment name");
      break;
    }
    const char *d = ad_csv_text(csv, r, (size_t)c[1]);
    if (strcmp(d, "+") != 0 && strcmp(d, "-") != 0) {
      st = ad_csv_cell_error(csv, r, (size_t)c[1], err, "is not + or -");
      break;
    }
    row->direction = d[0] == '+' ? 1 : -1;
    long ns = 0;
    if ((st = parse_sex(csv, r, c[2], &row->sex, err)) != AD_OK ||
        (st = ad_csv_double(csv, r, (size_t)c[3], &row->age_ref_y, err)) != AD_OK ||
        (st = ad_csv_double(csv, r, (size_t)c[4], &row->mean_Nm, err)) != AD_OK ||
        (st = opt_double(csv, r, c[5], &row->sd_Nm, err)) != AD_OK ||
        (ad_csv_text(csv, r, (size_t)c[6])[0] &&
         (st = ad_csv_long(csv, r, (size_t)c[6], &ns, err)) != AD_OK) ||
        (st = parse_flag(csv, r, c[7], &row->estimate, err)) != AD_OK)
      break;
    if (!(row->mean_Nm > 0)) {
      st = ad_csv_cell_error(csv, r, (size_t)c[4], err, "must be a positive magnitude");
      break;
    }
    if (ad_csv_text(csv, r, (size_t)c[8])[0] == '\0') {
      st = ad_csv_cell_error(csv, r, (size_t)c[8], err,
                             "is empty: every norm must name its source");
      break;
    }
    row->n_subjects = (int)ns;
    copy_text(row->source, sizeof row->source, ad_csv_text(csv, r, (size_t)c[8]));
    t->n_rows++;
  }
  ad_csv_free(csv);
  return st;
}

static int joint_of_name(const char *s)
{
  static const char *const j[] = {"shoulder", "elbow", "forearm", "wrist", "all"};
  for (int k = 0; k < 5; k++)
    if (strcmp(s, j[k]) == 0)
      return k;
  return -1;
}

static AdStatus read_factors(AdNormTable *t, const char *path, AdError *err)
{
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_read(path, &csv, err);
  if (st != AD_OK)
    return st;
  static const char *const cols[] = {"kind", "joint", "sex", "age_y", "value", "estimate",
                                     "source"};
  int c[7];
  for (int k = 0; k < 7 && st == AD_OK; k++)
    st = ad_csv_require(csv, cols[k], &c[k], err);
  size_t n = ad_csv_n_rows(csv);
  if (st == AD_OK && !(t->factor = calloc(n ? n : 1, sizeof *t->factor)))
    st = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  for (size_t r = 0; st == AD_OK && r < n; r++) {
    AdNormFactor *f = &t->factor[r];
    const char *kind = ad_csv_text(csv, r, (size_t)c[0]);
    f->kind = strcmp(kind, "sex") == 0 ? 0 : strcmp(kind, "age") == 0 ? 1 : -1;
    if (f->kind < 0) {
      st = ad_csv_cell_error(csv, r, (size_t)c[0], err, "is not sex or age");
      break;
    }
    f->joint = joint_of_name(ad_csv_text(csv, r, (size_t)c[1]));
    if (f->joint < 0) {
      st = ad_csv_cell_error(csv, r, (size_t)c[1], err,
                             "is not shoulder, elbow, forearm, wrist or all");
      break;
    }
    if ((st = opt_double(csv, r, c[3], &f->age_y, err)) != AD_OK ||
        (st = ad_csv_double(csv, r, (size_t)c[4], &f->value, err)) != AD_OK ||
        (st = parse_flag(csv, r, c[5], &f->estimate, err)) != AD_OK)
      break;
    if (f->kind == 1 && !isfinite(f->age_y)) {
      st = ad_csv_cell_error(csv, r, (size_t)c[3], err, "is empty: an age factor needs its age");
      break;
    }
    if (!(f->value > 0)) {
      st = ad_csv_cell_error(csv, r, (size_t)c[4], err, "must be positive");
      break;
    }
    copy_text(f->source, sizeof f->source, ad_csv_text(csv, r, (size_t)c[6]));
    t->n_factors++;
  }
  ad_csv_free(csv);
  return st;
}

AdStatus ad_norms_read(AdNormTable **out, const char *dir, AdError *err)
{
  *out = NULL;
  AdNormTable *t = calloc(1, sizeof *t);
  if (!t)
    return ad_error_set(err, AD_ERR_NOMEM, "norms: out of memory");
  char path[4096];
  snprintf(path, sizeof path, "%s/isometric.csv", dir);
  AdStatus st = read_rows(t, path, err);
  if (st == AD_OK) {
    snprintf(path, sizeof path, "%s/factors.csv", dir);
    FILE *f = fopen(path, "r");
    if (f) {
      fclose(f);
      st = read_factors(t, path, err);
    }
  }
  if (st != AD_OK) {
    ad_norms_free(t);
    return st;
  }
  *out = t;
  return AD_OK;
}

static int joint_of_moment(int moment)
{
  if (moment <= AD_MOM_SHOULDER_INT_ROTATION)
    return 0;
  if (moment == AD_MOM_ELBOW_FLEXION)
    return 1;
  if (moment == AD_MOM_ELBOW_PRONATION)
    return 2;
  return 3;
}

/* The relative-strength curve of the joint at age (1 without points),
 * and the first source used. */
static double age_curve(const AdNormTable *t, int joint, double age, const AdNormFactor **src)
{
  /* The joint's own points, else those of "all". */
  int use = -1;
  for (size_t i = 0; i < t->n_factors; i++)
    if (t->factor[i].kind == 1 && t->factor[i].joint == joint)
      use = joint;
  if (use < 0)
    use = 4;
  const AdNormFactor *lo = NULL, *hi = NULL;
  for (size_t i = 0; i < t->n_factors; i++) {
    const AdNormFactor *f = &t->factor[i];
    if (f->kind != 1 || f->joint != use)
      continue;
    if (f->age_y <= age && (!lo || f->age_y > lo->age_y))
      lo = f;
    if (f->age_y >= age && (!hi || f->age_y < hi->age_y))
      hi = f;
  }
  if (!lo && !hi)
    return 1.0;
  *src = hi ? hi : lo; /* the point that carries the decline to this age */
  if (!lo)
    return hi->value;
  if (!hi || hi->age_y == lo->age_y)
    return lo->value;
  double u = (age - lo->age_y) / (hi->age_y - lo->age_y);
  return lo->value + u * (hi->value - lo->value);
}

static const AdNormFactor *sex_factor(const AdNormTable *t, int joint)
{
  const AdNormFactor *all = NULL;
  for (size_t i = 0; i < t->n_factors; i++) {
    const AdNormFactor *f = &t->factor[i];
    if (f->kind == 0 && f->joint == joint)
      return f;
    if (f->kind == 0 && f->joint == 4)
      all = f;
  }
  return all;
}

static void append(char *dst, size_t cap, const char *text)
{
  size_t len = strlen(dst);
  if (len + 3 < cap && text[0])
    snprintf(dst + len, cap - len, "%s%s", len ? "; " : "", text);
}

void ad_norms_lookup(AdNormValue *out, const AdNormTable *t, int moment, int direction, AdSex sex,
                     double age_years)
{
  memset(out, 0, sizeof *out);
  out->mean_Nm = out->sd_Nm = NAN;
  out->sex_factor = out->age_factor = 1.0;
  if (!t)
    return;
  AdNormSex want = sex == AD_SEX_FEMALE ? AD_NORM_SEX_FEMALE : AD_NORM_SEX_MALE;
  const AdNormRow *best = NULL;
  int best_rank = 9;
  for (size_t i = 0; i < t->n_rows; i++) {
    const AdNormRow *r = &t->row[i];
    if (r->moment != moment || r->direction != (direction >= 0 ? 1 : -1))
      continue;
    int rank = r->sex == want ? 0 : r->sex == AD_NORM_SEX_ANY ? 1 : 2;
    if (rank < best_rank) {
      best = r;
      best_rank = rank;
    }
  }
  if (!best)
    return; /* no norm: say so, invent nothing */
  int joint = joint_of_moment(moment);
  out->found = 1;
  out->estimate = best->estimate;
  append(out->source, sizeof out->source, best->source);
  if (best_rank == 2) {
    const AdNormFactor *f = sex_factor(t, joint);
    if (!f) {
      out->found = 0; /* another sex's norm with no factor to carry it over */
      out->source[0] = '\0';
      return;
    }
    out->sex_factor = want == AD_NORM_SEX_FEMALE ? f->value : 1.0 / f->value;
    out->estimate |= f->estimate;
    append(out->source, sizeof out->source, f->source);
  }
  if (isfinite(age_years)) {
    const AdNormFactor *sa = NULL, *sb = NULL;
    double ca = age_curve(t, joint, age_years, &sa), cb = age_curve(t, joint, best->age_ref_y, &sb);
    out->age_factor = ca / cb;
    if (sa) {
      out->estimate |= sa->estimate;
      append(out->source, sizeof out->source, sa->source);
    }
  }
  double k = out->sex_factor * out->age_factor;
  out->mean_Nm = best->mean_Nm * k;
  out->sd_Nm = best->sd_Nm * k;
}

double ad_norms_percent(double value_Nm, const AdNormValue *norm)
{
  if (!norm || !norm->found || !isfinite(value_Nm) || !(norm->mean_Nm > 0))
    return NAN;
  return 100.0 * fabs(value_Nm) / norm->mean_Nm;
}
