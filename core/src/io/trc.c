/* trc.c — the AdTrc block of marker trajectories (see armdyn/trc.h, a
 * stable API): allocation, names, points and gaps. Reading and writing the
 * TRC text format are trc_read.c and trc_write.c. */
#include "armdyn/trc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "textfile.h"

AdTrc *ad_trc_new(size_t n_frames, size_t n_markers, double rate_hz)
{
  if (n_markers == 0 || !isfinite(rate_hz) || rate_hz <= 0.0)
    return NULL;
  if (n_frames > ((size_t)-1) / (n_markers * 3 * sizeof(double) + 1))
    return NULL;
  AdTrc *t = calloc(1, sizeof *t);
  if (!t)
    return NULL;
  t->n_frames = n_frames;
  t->n_markers = n_markers;
  t->rate_hz = rate_hz;
  t->camera_rate_hz = rate_hz;
  size_t nf = n_frames ? n_frames : 1; /* malloc(0) may return NULL */
  t->names = calloc(n_markers, sizeof *t->names);
  t->frame = malloc(nf * sizeof *t->frame);
  t->time_s = malloc(nf * sizeof *t->time_s);
  t->xyz_m = malloc(nf * n_markers * 3 * sizeof *t->xyz_m);
  t->valid = calloc(nf * n_markers, 1);
  if (!t->names || !t->frame || !t->time_s || !t->xyz_m || !t->valid) {
    ad_trc_free(t);
    return NULL;
  }
  for (size_t f = 0; f < n_frames; f++) {
    t->frame[f] = (long)f + 1;
    t->time_s[f] = (double)f / rate_hz;
  }
  for (size_t i = 0; i < n_frames * n_markers * 3; i++)
    t->xyz_m[i] = NAN;
  return t;
}

void ad_trc_free(AdTrc *trc)
{
  if (!trc)
    return;
  if (trc->names)
    for (size_t m = 0; m < trc->n_markers; m++)
      free(trc->names[m]);
  free(trc->names);
  free(trc->frame);
  free(trc->time_s);
  free(trc->xyz_m);
  free(trc->valid);
  free(trc);
}

AdStatus ad_trc_set_name(AdTrc *trc, size_t m, const char *name)
{
  AD_ASSERT(trc && m < trc->n_markers && name);
  if (name[0] == '\0' || strpbrk(name, "\t\r\n"))
    return AD_ERR_BAD_INPUT;
  char *copy = ad_io_copy_text(name);
  if (!copy)
    return AD_ERR_NOMEM;
  free(trc->names[m]);
  trc->names[m] = copy;
  return AD_OK;
}

int ad_trc_find(const AdTrc *trc, const char *name)
{
  for (size_t m = 0; m < trc->n_markers; m++)
    if (trc->names[m] && strcmp(trc->names[m], name) == 0)
      return (int)m;
  return -1;
}

void ad_trc_set_point(AdTrc *trc, size_t f, size_t m, AdVec3 p)
{
  AD_ASSERT(trc && f < trc->n_frames && m < trc->n_markers);
  if (!ad_v3_isfinite(p)) {
    ad_trc_set_missing(trc, f, m);
    return;
  }
  double *d = trc->xyz_m + (f * trc->n_markers + m) * 3;
  d[0] = p.x;
  d[1] = p.y;
  d[2] = p.z;
  trc->valid[f * trc->n_markers + m] = 1;
}

void ad_trc_set_missing(AdTrc *trc, size_t f, size_t m)
{
  AD_ASSERT(trc && f < trc->n_frames && m < trc->n_markers);
  double *d = trc->xyz_m + (f * trc->n_markers + m) * 3;
  d[0] = d[1] = d[2] = NAN;
  trc->valid[f * trc->n_markers + m] = 0;
}
