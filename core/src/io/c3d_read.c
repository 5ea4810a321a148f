/* c3d_read.c — reading C3D files (armdyn/c3d.h): the header, the points and
 * analog samples of the data section, the events; the parameter section is
 * parsed by c3d_param.c. Every count read from the file is checked against
 * the size of the buffer before anything is allocated or read, so a broken
 * file is an error that names the section, never a read outside the buffer.
 *
 * The labels, descriptions and events are read by c3d_labels.c, the
 * points and analog samples of the data section by c3d_data.c.
 *
 * Header (block 1, 16-bit words, c3d.org user guide ch. 2): word 1 = the
 * parameter block and 0x50, 2 = points, 3 = analog samples per frame (all
 * channels), 4/5 = first/last frame, 7–8 = POINT:SCALE, 9 = DATA_START,
 * 10 = analog samples per channel per frame, 11–12 = frame rate, 150 =
 * 12345 with 4-character event labels, 151 = number of events, 153–188 =
 * their times, 199–234 = their labels.
 */
#include "armdyn/c3d.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "c3d_priv.h"


AdStatus ad_c3d_fail(Reader *r, const char *section, const char *fmt, const char *why)
{
  return ad_error_set(r->err, AD_ERR_PARSE, "%s: C3D %s: %s%s", r->name, section, fmt,
                      why ? why : "");
}

AdStatus ad_c3d_nomem(Reader *r)
{
  return ad_error_set(r->err, AD_ERR_NOMEM, "%s: out of memory", r->name);
}

int ad_c3d_sniff(const unsigned char *bytes, size_t len)
{
  return len >= 2 && bytes[1] == 0x50 && bytes[0] >= 2;
}

void ad_c3d_free(AdC3d *c)
{
  if (!c)
    return;
  /* Each string table is one allocation (read_strings). */
  free(c->labels);
  free(c->descriptions);
  free(c->analog_labels);
  free(c->xyz_m);
  free(c->residual);
  free(c->analog);
  free(c->events);
  free(c);
}

double ad_c3d_num_or(Reader *r, const char *group, const char *name, size_t i, int uns,
                     double dflt)
{
  const C3dParam *p = ad_c3d_param(&r->ps, group, name);
  double v;
  if (p && ad_c3d_param_num(&r->ps, p, i, uns, &v) == 0 && isfinite(v))
    return v;
  return dflt;
}

/* A count or block number: a whole number in [0, 2^32), else dflt (a float
 * parameter may hold anything; casting it unchecked would be undefined). */
double ad_c3d_count_or(Reader *r, const char *group, const char *name, size_t i, double dflt)
{
  double v = ad_c3d_num_or(r, group, name, i, 1, dflt);
  return v >= 0.0 && v < 4294967296.0 && v == floor(v) ? v : dflt;
}

static double units_scale(const char *u)
{
  if (u[0] == '\0' || strcasecmp(u, "mm") == 0)
    return 1e-3;
  if (strcasecmp(u, "cm") == 0)
    return 1e-2;
  if (strcasecmp(u, "m") == 0)
    return 1.0;
  return 0.0;
}

/* TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD: two 16-bit words each, low
 * word first, for recordings longer than the header's 65535 frames. */
static int trial_field(Reader *r, const char *name, double *v)
{
  const C3dParam *p = ad_c3d_param(&r->ps, "TRIAL", name);
  double lo, hi;
  if (!p || p->type != 2 || ad_c3d_param_num(&r->ps, p, 0, 1, &lo) != 0)
    return -1;
  if (ad_c3d_param_num(&r->ps, p, 1, 1, &hi) != 0)
    hi = 0.0;
  *v = lo + 65536.0 * hi;
  return 0;
}

static AdStatus parse(Reader *r)
{
  char why[400];
  if (r->len < C3D_BLOCK)
    return ad_c3d_fail(r, "header", "the file is shorter than one 512-byte block: not a C3D file",
                NULL);
  if (!ad_c3d_sniff(r->b, r->len))
    return ad_c3d_fail(r, "header", "byte 2 is not 0x50 or the parameter pointer is below block 2: "
                "not a C3D file", NULL);
  size_t pblock = r->b[0];
  size_t pstart = (pblock - 1) * C3D_BLOCK;
  if (pstart + 4 > r->len) {
    snprintf(why, sizeof why, "the parameter section (block %zu) is beyond the end of the file",
             pblock);
    return ad_c3d_fail(r, "header", "", why);
  }
  int proc = r->b[pstart + 3];
  if (proc != AD_C3D_INTEL && proc != AD_C3D_DEC && proc != AD_C3D_MIPS) {
    snprintf(why, sizeof why, "unknown processor type %d (84 Intel, 85 DEC, 86 MIPS)", proc);
    return ad_c3d_fail(r, "parameter section", "", why);
  }
  AdC3d *c = calloc(1, sizeof *c);
  if (!c)
    return ad_c3d_nomem(r);
  r->c = c;
  c->processor = (AdC3dProcessor)proc;
  /* Records are followed to the data section (when it comes after) or the
   * end of the file; the block count (byte 3) is often too small. */
  size_t hdr_data = ad_c3d_u16(c->processor, r->b + 16);
  size_t pend = hdr_data > pblock && (hdr_data - 1) * C3D_BLOCK < r->len
                    ? (hdr_data - 1) * C3D_BLOCK : r->len;
  size_t declared = pstart + r->b[pstart + 2] * C3D_BLOCK;
  int rc = ad_c3d_params_parse(&r->ps, c->processor, r->b, pstart, declared < pend ? declared : pend,
                               pend, why, sizeof why);
  if (rc == -2)
    return ad_c3d_nomem(r);
  if (rc != 0 && declared > pend && pend < r->len) {
    /* sample18: the records run into the data (its first frame's bytes read
     * as a parameter's characters and a bogus group) */
    size_t n = strlen(why);
    snprintf(why + n, sizeof why - n, "; the section declares %d blocks from block %zu, past "
             "the start of the data at block %zu (byte %zu): parameters and data overlap",
             r->b[pstart + 2], pblock, hdr_data, pend);
  }
  if (rc != 0)
    return ad_c3d_fail(r, "parameter section", "", why);

  const unsigned char *h = r->b;
  size_t hdr_points = ad_c3d_u16(proc, h + 2);
  size_t analog_total = ad_c3d_u16(proc, h + 4);
  size_t first = ad_c3d_u16(proc, h + 6), last = ad_c3d_u16(proc, h + 8);
  double hscale = (double)ad_c3d_f32(proc, h + 12);
  size_t data_block = ad_c3d_u16(proc, h + 16);
  size_t hdr_apf = ad_c3d_u16(proc, h + 18);
  double rate = (double)ad_c3d_f32(proc, h + 20);

  c->n_points = hdr_points;
  c->point_scale = ad_c3d_num_or(r, "POINT", "SCALE", 0, 0, hscale);
  if (!(fabs(c->point_scale) > 0.0) || !isfinite(c->point_scale))
    c->point_scale = hscale;
  if (!isfinite(c->point_scale) || c->point_scale == 0.0)
    return ad_c3d_fail(r, "header", "POINT:SCALE is zero or not a number", NULL);
  c->is_float = c->point_scale < 0.0;
  if (!(rate > 0.0) || !isfinite(rate))
    rate = ad_c3d_num_or(r, "POINT", "RATE", 0, 0, 0.0);
  if (!(rate > 0.0) || !isfinite(rate))
    return ad_c3d_fail(r, "header", "the frame rate is not a positive number", NULL);
  c->point_rate_hz = rate;
  const C3dParam *pu = ad_c3d_param(&r->ps, "POINT", "UNITS");
  if (!pu || ad_c3d_param_str(pu, 0, c->units, sizeof c->units) != 0)
    snprintf(c->units, sizeof c->units, "mm");
  c->units_to_m = units_scale(c->units);
  if (c->units_to_m == 0.0) {
    snprintf(why, sizeof why, "POINT:UNITS '%s' is not one of mm, cm, m", c->units);
    return ad_c3d_fail(r, "parameter section", "", why);
  }
  if (data_block == 0)
    data_block = (size_t)ad_c3d_count_or(r, "POINT", "DATA_START", 0, 0.0);
  if (data_block == 0)
    return ad_c3d_fail(r, "header", "DATA_START is 0", NULL);

  /* Frames: the header's 16-bit numbers, extended by TRIAL:ACTUAL_* for
   * longer recordings (POINT:FRAMES, an unsigned word, says the same). */
  size_t n = last >= first ? last - first + 1 : 0;
  double ts, te;
  if (trial_field(r, "ACTUAL_START_FIELD", &ts) == 0 &&
      trial_field(r, "ACTUAL_END_FIELD", &te) == 0 && te >= ts && ts >= 1 && te - ts + 1 > (double)n) {
    first = (size_t)ts;
    n = (size_t)(te - ts + 1);
  }
  if (last < first && n == 0) {
    double pfr = ad_c3d_count_or(r, "POINT", "FRAMES", 0, 0.0);
    if (pfr > 0)
      n = (size_t)pfr;
  }
  c->first_frame = first;
  c->n_frames = n;

  double used = ad_c3d_count_or(r, "ANALOG", "USED", 0, 0.0);
  size_t apf = hdr_apf;
  if (used > 65535.0) {
    snprintf(why, sizeof why, "ANALOG:USED = %.0f channels is more than a file holds", used);
    return ad_c3d_fail(r, "parameter section", "", why);
  }
  if (used >= 1.0) {
    c->n_analog = (size_t)used;
    if (analog_total % c->n_analog != 0) {
      snprintf(why, sizeof why, "%zu analog samples per frame do not divide among ANALOG:USED = %zu "
               "channels", analog_total, c->n_analog);
      return ad_c3d_fail(r, "header", "", why);
    }
    apf = analog_total / c->n_analog;
  } else if (analog_total > 0) {
    if (apf == 0 || analog_total % apf != 0) {
      snprintf(why, sizeof why, "%zu analog samples per frame and %zu per channel do not fit",
               analog_total, apf);
      return ad_c3d_fail(r, "header", "", why);
    }
    c->n_analog = analog_total / apf;
  } else {
    apf = 0;
  }
  c->analog_per_frame = c->n_analog ? apf : 0;
  c->analog_rate_hz = rate * (double)c->analog_per_frame;

  /* The data first: it checks the counts against the file's size. */
  AdStatus st = ad_c3d_read_data(r, data_block, analog_total);
  if (st != AD_OK)
    return st;
  if (ad_c3d_read_strings(r, "POINT", "LABELS", c->n_points, &c->labels) != 0 ||
      ad_c3d_read_strings(r, "POINT", "DESCRIPTIONS", c->n_points, &c->descriptions) != 0 ||
      ad_c3d_read_strings(r, "ANALOG", "LABELS", c->n_analog, &c->analog_labels) != 0)
    return ad_c3d_nomem(r);
  return ad_c3d_read_events(r);
}

AdStatus ad_c3d_parse(const unsigned char *bytes, size_t len, const char *name, AdC3d **out,
                      AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  Reader r = {bytes, len, name, err, {AD_C3D_INTEL, NULL, 0}, NULL};
  AdStatus st = parse(&r);
  ad_c3d_params_free(&r.ps);
  if (st != AD_OK) {
    ad_c3d_free(r.c);
    return st;
  }
  *out = r.c;
  return AD_OK;
}

AdStatus ad_c3d_read(const char *path, AdC3d **out, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open the file", path);
  /* One allocation of the file's size (a 10-minute recording is ~100 MB),
   * grown only if the file grows while it is read. */
  struct stat sb;
  size_t cap = fstat(fileno(f), &sb) == 0 && sb.st_size > 0 ? (size_t)sb.st_size + 1 : 1u << 16;
  unsigned char *buf = malloc(cap);
  size_t len = 0;
  while (buf) {
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (len < cap)
      break;
    unsigned char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb, cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (!buf)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  if (bad) {
    free(buf);
    return ad_error_set(err, AD_ERR_IO, "%s: cannot read the file", path);
  }
  AdStatus st = ad_c3d_parse(buf, len, path, out, err);
  free(buf);
  return st;
}
