/* c3d_data.c — the data section of a C3D file (armdyn/c3d.h): every
 * frame's points (integer or float, POINT:SCALE, the residual word) in
 * metres, and the analog samples scaled by ANALOG:GEN_SCALE, SCALE and
 * OFFSET. DATA_START and the frame count, points and analog samples read
 * from the header are checked against the file's length before anything
 * is allocated or read.
 *
 * Pipeline position: called by the parser of c3d_read.c once the header
 * and the parameter section (c3d_param.c) have been read.
 */
#include "armdyn/c3d.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "c3d_priv.h"

static int host_is_little_endian(void)
{
  const uint32_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b == 1;
}

/* The points of frame f from Intel float data at d; returns the end. */
static const unsigned char *intel_float_points(AdC3d *c, size_t f, const unsigned char *d)
{
  double um = c->units_to_m, ps = fabs(c->point_scale);
  double *p = c->xyz_m + f * c->n_points * 3;
  double *res = c->residual + f * c->n_points;
  for (size_t m = 0; m < c->n_points; m++, d += 16, p += 3) {
    float v[4];
    memcpy(v, d, 16);
    float w = v[3];
    if (!(w >= 0.0f && w < 32768.0f) || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
      p[0] = p[1] = p[2] = NAN;
      res[m] = -1.0;
    } else {
      p[0] = (double)v[0] * um, p[1] = (double)v[1] * um, p[2] = (double)v[2] * um;
      res[m] = (double)((int)w & 0xff) * ps;
    }
  }
  return d;
}

AdStatus ad_c3d_read_data(Reader *r, size_t data_block, size_t analog_total)
{
  AdC3d *c = r->c;
  size_t word = c->is_float ? 4 : 2;
  size_t frame_words = c->n_points * 4 + analog_total;
  size_t off = (data_block - 1) * C3D_BLOCK;
  char why[160];
  if (off >= r->len && c->n_frames > 0) {
    snprintf(why, sizeof why, "DATA_START block %zu is beyond the end of the file (%zu bytes)",
             data_block, r->len);
    return ad_c3d_fail(r, "data section", "", why);
  }
  size_t avail = r->len > off ? r->len - off : 0;
  if (frame_words > 0 && c->n_frames > avail / (frame_words * word)) {
    snprintf(why, sizeof why,
             "%zu frames of %zu points and %zu analog samples need %zu bytes from block %zu, "
             "the file has %zu",
             c->n_frames, c->n_points, analog_total, c->n_frames * frame_words * word, data_block,
             avail);
    return ad_c3d_fail(r, "data section", "", why);
  }
  size_t np = c->n_frames * c->n_points;
  size_t na = c->n_frames * analog_total;
  c->xyz_m = malloc((np ? np : 1) * 3 * sizeof *c->xyz_m);
  c->residual = malloc((np ? np : 1) * sizeof *c->residual);
  c->analog = malloc((na ? na : 1) * sizeof *c->analog);
  if (!c->xyz_m || !c->residual || !c->analog)
    return ad_c3d_nomem(r);
  double *scale = malloc((c->n_analog ? c->n_analog : 1) * sizeof *scale);
  double *offset = malloc((c->n_analog ? c->n_analog : 1) * sizeof *offset);
  if (!scale || !offset) {
    free(scale);
    free(offset);
    return ad_c3d_nomem(r);
  }
  double gen = ad_c3d_num_or(r, "ANALOG", "GEN_SCALE", 0, 0, 1.0);
  char fmt[16] = "";
  const C3dParam *pf = ad_c3d_param(&r->ps, "ANALOG", "FORMAT");
  if (pf)
    ad_c3d_param_str(pf, 0, fmt, sizeof fmt);
  int uns = strcasecmp(fmt, "UNSIGNED") == 0;
  /* Looked up once: a header may claim 65535 channels. */
  const C3dParam *psc = ad_c3d_param(&r->ps, "ANALOG", "SCALE");
  const C3dParam *pof = ad_c3d_param(&r->ps, "ANALOG", "OFFSET");
  for (size_t ch = 0; ch < c->n_analog; ch++) {
    double v;
    scale[ch] = (psc && ad_c3d_param_num(&r->ps, psc, ch, 0, &v) == 0 && isfinite(v) ? v : 1.0) *
                gen;
    offset[ch] = pof && ad_c3d_param_num(&r->ps, pof, ch, uns, &v) == 0 && isfinite(v) ? v : 0.0;
  }
  if (frame_words == 0) { /* nothing stored per frame: nothing to read */
    free(scale);
    free(offset);
    return AD_OK;
  }
  double ps = fabs(c->point_scale);
  double um = c->units_to_m;
  AdC3dProcessor pr = c->processor;
  const unsigned char *d = r->b + off;
  int fast = pr == AD_C3D_INTEL && c->is_float && host_is_little_endian();
  for (size_t f = 0; f < c->n_frames; f++) {
    if (fast) {
      /* The common case (and the writer's): little-endian IEEE floats,
       * copied in one go per point (the host is little-endian IEEE: the
       * general path below assembles the bytes for any host). */
      d = intel_float_points(c, f, d);
    }
    for (size_t m = fast ? c->n_points : 0; m < c->n_points;
         m++, d += 4 * word) {
      double x, y, z, w;
      if (c->is_float) {
        x = (double)ad_c3d_f32(pr, d);
        y = (double)ad_c3d_f32(pr, d + 4);
        z = (double)ad_c3d_f32(pr, d + 8);
        float fw = ad_c3d_f32(pr, d + 12);
        w = isfinite(fw) && fabsf(fw) < 32768.0f ? (double)(int16_t)(int)fw : -1.0;
      } else {
        x = (double)(int16_t)ad_c3d_u16(pr, d) * ps;
        y = (double)(int16_t)ad_c3d_u16(pr, d + 2) * ps;
        z = (double)(int16_t)ad_c3d_u16(pr, d + 4) * ps;
        w = (double)(int16_t)ad_c3d_u16(pr, d + 6);
      }
      double *p = c->xyz_m + (f * c->n_points + m) * 3;
      if (w < 0.0 || !isfinite(x) || !isfinite(y) || !isfinite(z)) {
        p[0] = p[1] = p[2] = NAN;
        c->residual[f * c->n_points + m] = -1.0;
      } else {
        p[0] = x * um, p[1] = y * um, p[2] = z * um;
        c->residual[f * c->n_points + m] = (double)((int)w & 0xff) * ps;
      }
    }
    double *a = c->analog + f * analog_total;
    for (size_t k = 0; k < analog_total; k++, d += word) {
      double raw;
      if (c->is_float)
        raw = (double)ad_c3d_f32(pr, d);
      else if (uns)
        raw = (double)ad_c3d_u16(pr, d);
      else
        raw = (double)(int16_t)ad_c3d_u16(pr, d);
      size_t ch = c->n_analog ? k % c->n_analog : 0;
      a[k] = c->n_analog ? (raw - offset[ch]) * scale[ch] : raw;
    }
  }
  free(scale);
  free(offset);
  return AD_OK;
}
