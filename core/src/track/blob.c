/* blob.c — circular marker blobs near a position (track.h, "snap to blob"
 * and every frame of the tracker).
 *
 * Method. In a square region around the search circle (grown by the
 * largest marker radius so that a blob at the circle's edge is whole):
 *  1. a first threshold: the region's 30th percentile (its background,
 *     whatever the markers) plus min_contrast; connected components
 *     (8-neighbours) above it;
 *  2. a component too large for a marker — a marker on skin, two markers
 *     touching, a lit patch — is split by thresholding it again halfway
 *     between its level and its peak (up to 4 levels, like a small MSER
 *     tree); a non-round one is split too, and so is one whose level
 *     mostly lies far below its peak (a small marker on a patch of skin
 *     that the region cuts round), kept whole only when no blob comes
 *     out of it;
 *  3. each kept component is measured against its own local background,
 *     the median of the ring 2 px outside it: centre = centroid of the
 *     levels above that background over the component dilated by 1 px
 *     (the blurred, anti-aliased edge belongs to the marker), radius of
 *     the flat disc with the same integrated contrast, circularity from
 *     the weighted second moments.
 * Quality = circularity score × contrast score × completeness (a blob cut
 * by the image border counts half). A dark polarity works on 255 − level.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "blob_detect.h"

#define MAX_DEPTH 4
#define PI 3.14159265358979323846

size_t ad_blob_region_pixels(double radius_px, const AdBlobOptions *o)
{
  size_t side = (size_t)ceil(2.0 * (radius_px + o->max_radius_px + 3.0)) + 3;
  return side * side;
}

AdStatus ad_blob_scratch_init(AdBlobScratch *s, size_t cap)
{
  s->cap = cap;
  s->label = malloc(cap * sizeof *s->label);
  s->pixels = malloc((MAX_DEPTH + 1) * cap * sizeof *s->pixels);
  s->ring = malloc(cap);
  if (!s->label || !s->pixels || !s->ring) {
    ad_blob_scratch_release(s);
    return AD_ERR_NOMEM;
  }
  return AD_OK;
}

void ad_blob_scratch_release(AdBlobScratch *s)
{
  free(s->label);
  free(s->pixels);
  free(s->ring);
  memset(s, 0, sizeof *s);
}

/* One detection: the region and where the blobs go. */
typedef struct {
  const AdImage8 *img;
  const AdBlobOptions *o;
  AdBlobScratch *s;
  int x0, y0, w, h;     /* region: image columns x0 … x0 + w − 1, rows y0 … */
  int dark;
  double cu, cv, r2;    /* search circle: centre (px) and radius² */
  double max_area;      /* px², above which a component is split */
  int stamp;            /* last component stamp used */
  AdBlob *out;
  size_t max_out, n;
} Ctx;

static inline int level(const Ctx *c, int x, int y)
{
  int p = c->img->pixels[(size_t)(y + c->y0) * (size_t)c->img->width + (size_t)(x + c->x0)];
  return c->dark ? 255 - p : p;
}

/* Grows the component of region pixel `seed` among pixels stamped `from`
 * (0: any unlabelled pixel) at level ≥ t, stamping them `to`; writes its
 * pixels to list and returns their count. */
static int grow(Ctx *c, int seed, int from, int t, int to, int *list)
{
  int n = 0;
  c->s->label[seed] = to;
  list[n++] = seed;
  for (int k = 0; k < n; k++) {
    int x = list[k] % c->w, y = list[k] / c->w;
    for (int dy = -1; dy <= 1; dy++)
      for (int dx = -1; dx <= 1; dx++) {
        int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= c->w || yy >= c->h)
          continue;
        int q = yy * c->w + xx;
        if (c->s->label[q] == from && level(c, xx, yy) >= t) {
          c->s->label[q] = to;
          list[n++] = q;
        }
      }
  }
  return n;
}

static int cmp_uchar(const void *a, const void *b)
{
  return (int)*(const unsigned char *)a - (int)*(const unsigned char *)b;
}

/* Measures the component list[0 … n) (stamped `st`); returns 1 when it is
 * a blob (appended when its centre is in the search circle), else 0. */
static int measure(Ctx *c, const int *list, int n, int st)
{
  int bx0 = c->w, by0 = c->h, bx1 = -1, by1 = -1, peak = 0;
  for (int k = 0; k < n; k++) {
    int x = list[k] % c->w, y = list[k] / c->w, l = level(c, x, y);
    bx0 = x < bx0 ? x : bx0, bx1 = x > bx1 ? x : bx1;
    by0 = y < by0 ? y : by0, by1 = y > by1 ? y : by1;
    peak = l > peak ? l : peak;
  }
  /* Background: median of the pixels at Chebyshev distance 2. */
  int nring = 0;
  for (int y = by0 - 2; y <= by1 + 2; y++)
    for (int x = bx0 - 2; x <= bx1 + 2; x++) {
      if (x < 0 || y < 0 || x >= c->w || y >= c->h || c->s->label[y * c->w + x] == st)
        continue;
      int d = 3; /* Chebyshev distance to the component, capped */
      for (int dy = -2; dy <= 2 && d > 1; dy++)
        for (int dx = -2; dx <= 2; dx++) {
          int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < c->w && yy < c->h && c->s->label[yy * c->w + xx] == st) {
            int dd = abs(dx) > abs(dy) ? abs(dx) : abs(dy);
            d = dd < d ? dd : d;
          }
        }
      if (d == 2 && (size_t)nring < c->s->cap)
        c->s->ring[nring++] = (unsigned char)level(c, x, y);
    }
  if (nring == 0)
    return 0;
  qsort(c->s->ring, (size_t)nring, 1, cmp_uchar);
  double bg = c->s->ring[nring / 2];
  double contrast = peak - bg;
  if (contrast < c->o->min_contrast)
    return 0;
  /* Weighted moments over the component dilated by one pixel. */
  double sw = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  int touches = 0;
  for (int y = by0 - 1; y <= by1 + 1; y++)
    for (int x = bx0 - 1; x <= bx1 + 1; x++) {
      if (x < 0 || y < 0 || x >= c->w || y >= c->h)
        continue;
      int in = 0;
      for (int dy = -1; dy <= 1 && !in; dy++)
        for (int dx = -1; dx <= 1 && !in; dx++) {
          int xx = x + dx, yy = y + dy;
          in = xx >= 0 && yy >= 0 && xx < c->w && yy < c->h && c->s->label[yy * c->w + xx] == st;
        }
      if (!in)
        continue;
      int gx = x + c->x0, gy = y + c->y0;
      if (gx == 0 || gy == 0 || gx == c->img->width - 1 || gy == c->img->height - 1)
        touches = 1;
      double wgt = level(c, x, y) - bg;
      if (wgt <= 0)
        continue;
      double pu = gx + 0.5, pv = gy + 0.5;
      sw += wgt, su += wgt * pu, sv += wgt * pv;
      suu += wgt * pu * pu, svv += wgt * pv * pv, suv += wgt * pu * pv;
    }
  if (!(sw > 0))
    return 0;
  double u = su / sw, v = sv / sw;
  double radius = sqrt(sw / (contrast * PI));
  if (radius < c->o->min_radius_px || radius > c->o->max_radius_px)
    return 0;
  double du = u - c->cu, dv = v - c->cv;
  if (du * du + dv * dv > c->r2)
    return 1; /* a blob, outside the circle */
  double m20 = suu / sw - u * u, m02 = svv / sw - v * v, m11 = suv / sw - u * v;
  double tr = 0.5 * (m20 + m02), det = sqrt(0.25 * (m20 - m02) * (m20 - m02) + m11 * m11);
  double lmax = tr + det, lmin = tr - det;
  double circ = lmax > 0 && lmin > 0 ? sqrt(lmin / lmax) : 0.0;
  if (c->n < c->max_out) {
    AdBlob *b = &c->out[c->n];
    b->u_px = u, b->v_px = v, b->radius_px = radius;
    b->contrast = contrast;
    b->background = c->dark ? 255.0 - bg : bg;
    b->circularity = circ;
    double qc = (circ - 0.4) / 0.5, qk = contrast / (3.0 * c->o->min_contrast);
    qc = qc < 0 ? 0 : qc > 1 ? 1 : qc;
    qk = qk > 1 ? 1 : qk;
    b->quality = qc * qk * (touches ? 0.5 : 1.0);
  }
  c->n++;
  return 1;
}

/* Round enough to be one marker? (circularity from unweighted moments of
 * the component, cheap.) */
static double shape_circularity(const Ctx *c, const int *list, int n)
{
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (int k = 0; k < n; k++) {
    double x = list[k] % c->w, y = (double)(list[k] / c->w);
    su += x, sv += y, suu += x * x, svv += y * y, suv += x * y;
  }
  double u = su / n, v = sv / n;
  double m20 = suu / n - u * u + 1.0 / 12, m02 = svv / n - v * v + 1.0 / 12, m11 = suv / n - u * v;
  double tr = 0.5 * (m20 + m02), det = sqrt(0.25 * (m20 - m02) * (m20 - m02) + m11 * m11);
  return tr - det > 0 ? sqrt((tr - det) / (tr + det)) : 0.0;
}

/* A component reaching into the search circle whose centre (unweighted)
 * lies outside it: a patch of skin with the sought marker on its edge
 * (the virtual lab's reach, camera 1: the hand's and the forearm's skin
 * one component of 561 px at the window's first threshold, HA1's ball on
 * it at the search centre, measured whole 18 px away; a window 2 px
 * wider moved the threshold and split it). What lies inside is looked
 * for in it, as in a non-round one. */
static int around_circle(const Ctx *c, const int *list, int n)
{
  double su = 0, sv = 0;
  int inside = 0;
  for (int k = 0; k < n; k++) {
    double x = list[k] % c->w + c->x0 + 0.5, y = list[k] / c->w + c->y0 + 0.5;
    su += x, sv += y;
    inside = inside || (x - c->cu) * (x - c->cu) + (y - c->cv) * (y - c->cv) <= c->r2;
  }
  double du = su / n - c->cu, dv = sv / n - c->cv;
  return inside && du * du + dv * dv > c->r2;
}

/* The component list[0 … n), stamped st, at threshold t: measured, or
 * split at a higher threshold. Returns the blobs it gave. */
static int component(Ctx *c, int *list, int n, int st, int t, int depth)
{
  if (n < 2)
    return 0;
  int peak = 0;
  double sum = 0;
  for (int k = 0; k < n; k++) {
    int l = level(c, list[k] % c->w, list[k] / c->w);
    peak = l > peak ? l : peak;
    sum += l;
  }
  int too_big = n > c->max_area;
  /* A bright core on a plateau (a small marker on skin cut round by the
     search region): most of the component sits well below its peak. */
  int cored = n >= 12 && sum / n - t < 0.3 * (peak - t);
  int not_round = !too_big && n >= 12 &&
                  (cored || shape_circularity(c, list, n) < 0.7 || around_circle(c, list, n));
  int t2 = t + (peak - t + 1) / 2;
  if ((too_big || not_round) && depth < MAX_DEPTH && peak - t2 >= c->o->min_contrast / 2) {
    size_t n_before = c->n;
    int found = 0;
    int *sub = list + c->s->cap; /* the next level of the stack */
    for (int k = 0; k < n; k++) {
      int p = list[k];
      if (c->s->label[p] != st || level(c, p % c->w, p / c->w) < t2)
        continue;
      int stc = ++c->stamp;
      int m = grow(c, p, st, t2, stc, sub);
      found += component(c, sub, m, stc, t2, depth + 1);
    }
    /* A non-round component with a blob inside (a marker on a skin patch,
     * a half-hidden marker's core) is that blob, not itself. */
    if (too_big || found >= 1)
      return found;
    c->n = n_before;
  }
  if (too_big)
    return 0;
  /* Re-stamp: children may have taken some of its pixels. */
  int st2 = ++c->stamp;
  for (int k = 0; k < n; k++)
    c->s->label[list[k]] = st2;
  return measure(c, list, n, st2);
}

size_t ad_blob_detect(AdBlob *out, size_t max_out, const AdImage8 *img, double u, double v,
                      double radius_px, const AdBlobOptions *o, AdBlobScratch *s)
{
  double grow_px = radius_px + o->max_radius_px + 3.0;
  double fx0 = fmax(floor(u - grow_px), 0.0), fx1 = fmin(floor(u + grow_px), img->width - 1.0);
  double fy0 = fmax(floor(v - grow_px), 0.0), fy1 = fmin(floor(v + grow_px), img->height - 1.0);
  if (!(fx0 <= fx1 && fy0 <= fy1))
    return 0;
  Ctx c = {.img = img, .o = o, .s = s, .x0 = (int)fx0, .y0 = (int)fy0,
           .w = (int)fx1 - (int)fx0 + 1, .h = (int)fy1 - (int)fy0 + 1,
           .dark = o->polarity == AD_BLOB_DARK, .cu = u, .cv = v, .r2 = radius_px * radius_px,
           .max_area = 1.3 * PI * (o->max_radius_px + 1.5) * (o->max_radius_px + 1.5),
           .out = out, .max_out = max_out};
  size_t np = (size_t)c.w * (size_t)c.h;
  AD_ASSERT(np <= s->cap);
  /* 30th percentile of the region: the first threshold's base. */
  size_t hist[256] = {0};
  for (int y = 0; y < c.h; y++)
    for (int x = 0; x < c.w; x++)
      hist[level(&c, x, y)]++;
  size_t acc = 0;
  int base = 0;
  while (base < 255 && (acc += hist[base]) < np * 3 / 10)
    base++;
  int t = base + (int)ceil(o->min_contrast);
  if (t > 255)
    return 0;
  memset(s->label, 0, np * sizeof *s->label);
  for (int y = 0; y < c.h; y++)
    for (int x = 0; x < c.w; x++) {
      int p = y * c.w + x;
      if (s->label[p] != 0 || level(&c, x, y) < t)
        continue;
      int st = ++c.stamp;
      int n = grow(&c, p, 0, t, st, s->pixels);
      component(&c, s->pixels, n, st, t, 0);
    }
  return c.n;
}
