/* markers_read.c — a marker trial from a C3D or a TRC file, chosen by the
 * file's content (armdyn/markers.h), and the conversion of a C3D's points
 * into the AdTrc block the analysis works on (armdyn/c3d.h).
 */
#include "armdyn/markers.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/c3d.h"
#include "textfile.h"

AdMarkersFormat ad_markers_sniff(const unsigned char *bytes, size_t len)
{
  size_t skip = len >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF ? 3 : 0;
  if (len - skip >= 12 && memcmp(bytes + skip, "PathFileType", 12) == 0)
    return AD_MARKERS_TRC;
  if (ad_c3d_sniff(bytes, len))
    return AD_MARKERS_C3D;
  return AD_MARKERS_UNKNOWN;
}

static char *const *sort_names; /* qsort has no user pointer; one call at a time */

static int cmp_by_name(const void *a, const void *b)
{
  size_t i = *(const size_t *)a, j = *(const size_t *)b;
  int c = strcmp(sort_names[i], sort_names[j]);
  return c ? c : (i > j) - (i < j);
}

/* Renames every point of a label that several points share to "label (k)",
 * k = 1, 2, … in point order. */
static AdStatus number_shared_labels(AdTrc *t)
{
  size_t n = t->n_markers;
  size_t *ix = malloc(n * sizeof *ix);
  if (!ix)
    return AD_ERR_NOMEM;
  for (size_t i = 0; i < n; i++)
    ix[i] = i;
  sort_names = t->names;
  qsort(ix, n, sizeof *ix, cmp_by_name);
  AdStatus st = AD_OK;
  for (size_t a = 0; a < n && st == AD_OK;) {
    size_t b = a + 1;
    while (b < n && strcmp(t->names[ix[a]], t->names[ix[b]]) == 0)
      b++;
    if (b - a > 1) {
      size_t len = strlen(t->names[ix[a]]) + 24;
      char *base = malloc(len), *buf = malloc(len);
      if (!base || !buf)
        st = AD_ERR_NOMEM;
      else
        snprintf(base, len, "%s", t->names[ix[a]]);
      for (size_t k = a; k < b && st == AD_OK; k++) { /* ix[a … b) rise: point order */
        snprintf(buf, len, "%s (%zu)", base, k - a + 1);
        st = ad_trc_set_name(t, ix[k], buf);
      }
      free(base);
      free(buf);
    }
    a = b;
  }
  free(ix);
  return st;
}

AdStatus ad_c3d_to_trc(const AdC3d *c, const char *name, AdTrc **out, AdError *err)
{
  *out = NULL;
  if (c->n_points == 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: the C3D file has no 3D points", name);
  AdTrc *t = ad_trc_new(c->n_frames, c->n_points, c->point_rate_hz);
  if (!t)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  for (size_t m = 0; m < c->n_points; m++) {
    char buf[32];
    const char *label = c->labels[m];
    if (label[0] == '\0') {
      snprintf(buf, sizeof buf, "P%zu", m + 1);
      label = buf;
    }
    if (ad_trc_set_name(t, m, label) != AD_OK) {
      ad_trc_free(t);
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
    }
  }
  /* Later stages find markers by name (O(n log n): a file may have 65535).
   * Points sharing a label (other systems write them: BTK's sample21 has
   * two 'RANK') are all renamed "RANK (1)", "RANK (2)", … in point order,
   * so that a map or protocol naming 'RANK' finds none of them — never the
   * first one silently — and the user picks one by its new name. */
  if (number_shared_labels(t) != AD_OK) {
    ad_trc_free(t);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name);
  }
  size_t d1 = 0, d2 = 0;
  int nomem = 0;
  if (ad_io_find_duplicate(t->names, t->n_markers, &d1, &d2, &nomem) || nomem) {
    AdStatus st = nomem ? ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", name)
                        : ad_error_set(err, AD_ERR_PARSE,
                                       "%s: C3D parameter section: POINT:LABELS gives the label "
                                       "'%s' to points %zu and %zu",
                                       name, t->names[d1], d1 + 1, d2 + 1);
    ad_trc_free(t);
    return st;
  }
  memcpy(t->xyz_m, c->xyz_m, c->n_frames * c->n_points * 3 * sizeof *t->xyz_m);
  for (size_t f = 0; f < c->n_frames; f++) {
    t->frame[f] = (long)(c->first_frame + f);
    for (size_t m = 0; m < c->n_points; m++) {
      size_t i = f * c->n_points + m;
      t->valid[i] = c->residual[i] >= 0.0;
    }
  }
  *out = t;
  return AD_OK;
}

AdStatus ad_markers_read(const char *path, AdTrc **out, AdMarkersFormat *format, AdError *err)
{
  ad_error_clear(err);
  *out = NULL;
  if (format)
    *format = AD_MARKERS_UNKNOWN;
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot open the file", path);
  unsigned char head[16];
  size_t n = fread(head, 1, sizeof head, f);
  fclose(f);
  AdMarkersFormat fmt = ad_markers_sniff(head, n);
  if (format)
    *format = fmt;
  if (fmt == AD_MARKERS_TRC)
    return ad_trc_read(path, out, err);
  if (n == 0)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: the file is empty (a C3D or TRC marker file was expected)", path);
  if (fmt == AD_MARKERS_UNKNOWN)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: neither a C3D file (second byte 0x50) nor a TRC file (first line "
                        "'PathFileType …')",
                        path);
  AdC3d *c = NULL;
  AdStatus st = ad_c3d_read(path, &c, err);
  if (st != AD_OK)
    return st;
  st = ad_c3d_to_trc(c, path, out, err);
  ad_c3d_free(c);
  return st;
}
