/* scene_background.c — the workshop behind the virtual lab's subject or
 * cube, ray-cast once per scene along each pixel's ray through the lens: a
 * room (painted walls with a darker lower band, concrete floor with a mat,
 * stains and a safety line, ceiling lights), clutter on the walls laid out
 * from the seed (posters, a pegboard, shelves with boxes, a door, a
 * window, a whiteboard, a cabinet), a stool, a workbench and boxes, soft
 * contact shadows, and a few blob-like distractors — small bright and
 * dark discs — kept away from the image paths the caller marked
 * (ad_vlab_scene_keep_clear). Vignetting and a slight lens softness last.
 *
 * Furniture stands where it cannot come between a default camera and the
 * subject (beyond y = 1.4 m or x = −1.2 m), since the subject is drawn
 * over the background. */
#include "scene_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ROOM_X0 -2.4
#define ROOM_X1 5.6
#define ROOM_Y0 -4.6
#define ROOM_Y1 2.8
#define ROOM_Z1 3.0
#define MAX_ITEMS 24
#define MAX_DOTS 48
#define MAX_BOXES 16

enum { IT_POSTER, IT_PEGBOARD, IT_SHELF, IT_DOOR, IT_WINDOW, IT_BOARD, IT_CABINET, IT_RED };

typedef struct {
  int kind;
  double s0, s1, z0, z1; /* m, along the wall and up */
  AdRgb col;
  uint64_t seed;
} Item;

typedef struct {
  int wall;          /* 0 x = X0, 1 y = Y1, 2 x = X1, 3 y = Y0, 4 floor */
  double s, z, r;    /* m: centre on the wall (s, z) or floor (x, y), radius */
  AdRgb col;
} Dot;

typedef struct {
  AdVec3 lo, hi;
  AdRgb col;
} Box;

typedef struct {
  Item item[4][MAX_ITEMS];
  int n_item[4];
  Dot dot[MAX_DOTS];
  int n_dot;
  Box box[MAX_BOXES];
  int n_box;
  AdVec3 shadow[3]; /* floor contact shadows (x, y, radius) */
  int n_shadow;
} Layout;

static double rnd(uint64_t *state)
{
  *state = ad_scene_hash(*state);
  return (double)(*state >> 11) * 0x1.0p-53;
}

static AdVec3 wall_point(int wall, double s, double z)
{
  switch (wall) {
  case 0: return ad_v3(ROOM_X0, s, z);
  case 1: return ad_v3(s, ROOM_Y1, z);
  case 2: return ad_v3(ROOM_X1, s, z);
  case 3: return ad_v3(s, ROOM_Y0, z);
  default: return ad_v3(s, z, 0.0);
  }
}

/* A disc is allowed when its image lies in no keep-clear cell. */
static int dot_clear(const AdVlabScene *sc, const Dot *d)
{
  double u, v;
  if (ad_vlab_project(&sc->cam, wall_point(d->wall, d->s, d->z), &u, &v) != 0)
    return 0;
  if (u < 0 || v < 0 || u >= sc->w || v >= sc->h)
    return 1;
  int i = (int)(u / AD_SCENE_CELL), j = (int)(v / AD_SCENE_CELL);
  for (int b = j - 1; b <= j + 1; b++)
    for (int a = i - 1; a <= i + 1; a++)
      if (a >= 0 && b >= 0 && a < sc->cw && b < sc->ch && sc->clear[(size_t)b * (size_t)sc->cw + (size_t)a])
        return 0;
  return 1;
}

static void add_box(Layout *L, AdVec3 lo, AdVec3 hi, AdRgb col)
{
  if (L->n_box < MAX_BOXES)
    L->box[L->n_box++] = (Box){lo, hi, col};
}

static void make_layout(const AdVlabScene *sc, Layout *L)
{
  memset(L, 0, sizeof *L);
  uint64_t st = ad_scene_hash(sc->opt.seed * 0x9E37u + 17);
  static const double extent[4][2] = {{ROOM_Y0, ROOM_Y1}, {ROOM_X0, ROOM_X1}, {ROOM_Y0, ROOM_Y1},
                                      {ROOM_X0, ROOM_X1}};
  for (int w = 0; w < 4; w++) {
    double s = extent[w][0] + 0.2 + 0.6 * rnd(&st);
    while (s < extent[w][1] - 0.6 && L->n_item[w] < MAX_ITEMS) {
      Item it;
      it.kind = (int)(rnd(&st) * 8.0);
      it.seed = ad_scene_hash(st);
      double wd = 0.4 + 1.0 * rnd(&st), z0 = 0.9 + 0.6 * rnd(&st), ht = 0.4 + 0.7 * rnd(&st);
      if (it.kind == IT_DOOR) { wd = 0.9; z0 = 0.0; ht = 2.05; }
      if (it.kind == IT_SHELF) { wd = 1.0 + 0.6 * rnd(&st); z0 = 0.0; ht = 1.9; }
      if (it.kind == IT_CABINET) { wd = 0.8; z0 = 0.0; ht = 1.1 + 0.3 * rnd(&st); }
      if (it.kind == IT_RED) { wd = 0.18; z0 = 0.5; ht = 0.45; }
      if (it.kind == IT_WINDOW) { z0 = 1.0; ht = 1.1; wd = 1.2; }
      it.s0 = s;
      it.s1 = fmin(s + wd, extent[w][1] - 0.1);
      it.z0 = z0;
      it.z1 = fmin(z0 + ht, ROOM_Z1 - 0.2);
      it.col = ad_rgb(0.25 + 0.7 * rnd(&st), 0.25 + 0.6 * rnd(&st), 0.2 + 0.6 * rnd(&st));
      L->item[w][L->n_item[w]++] = it;
      s = it.s1 + 0.15 + 0.9 * rnd(&st);
    }
  }
  /* Distractors: bright stickers, bolts and washers, dark hooks and holes. */
  for (int tries = 0; tries < 400 && L->n_dot < MAX_DOTS; tries++) {
    Dot d;
    d.wall = (int)(rnd(&st) * 5.0);
    d.s = d.wall == 4 ? -1.5 + 6.0 * rnd(&st) : -4.0 + 9.0 * rnd(&st);
    d.z = d.wall == 4 ? -3.0 + 5.5 * rnd(&st) : 0.3 + 2.2 * rnd(&st);
    d.r = 0.008 + 0.014 * rnd(&st);
    double lv = rnd(&st) < 0.6 ? 0.93 + 0.06 * rnd(&st) : 0.08 + 0.1 * rnd(&st);
    d.col = ad_rgb(lv, lv, lv * 0.98);
    if (d.wall == 4 && fabs(d.s - 0.5) < 1.0 && fabs(d.z - 0.5) < 1.0)
      continue; /* not under the subject or the cube */
    if (dot_clear(sc, &d))
      L->dot[L->n_dot++] = d;
  }
  /* A stool under the subject (or pushed aside for the calibration). */
  AdVec3 S = sc->opt.subject.model.shoulder_centre;
  double sx = S.x - 0.07, sy = S.y + 0.22;
  if (sc->opt.content != AD_VLAB_SCENE_SUBJECT) {
    sx = 1.7;
    sy = 1.75;
  }
  AdRgb seat = ad_rgb(0.11, 0.11, 0.12), metal = ad_rgb(0.55, 0.56, 0.58);
  add_box(L, ad_v3(sx - 0.18, sy - 0.14, 0.30), ad_v3(sx + 0.20, sy + 0.14, 0.35), seat);
  for (int k = 0; k < 4; k++) {
    double x = sx + (k & 1 ? 0.15 : -0.14), y = sy + (k & 2 ? 0.10 : -0.10);
    add_box(L, ad_v3(x - 0.015, y - 0.015, 0.0), ad_v3(x + 0.015, y + 0.015, 0.30), metal);
  }
  L->shadow[L->n_shadow++] = ad_v3(sx, sy, 0.35);
  if (sc->opt.content == AD_VLAB_SCENE_CUBE)
    L->shadow[L->n_shadow++] = ad_v3(0.5 * sc->opt.cube_side_m, 0.5 * sc->opt.cube_side_m,
                                     0.75 * sc->opt.cube_side_m);
  /* A workbench along the far wall, cardboard boxes on the floor. */
  AdRgb wood = ad_rgb(0.55, 0.40, 0.25), card = ad_rgb(0.62, 0.47, 0.30);
  add_box(L, ad_v3(-1.6, 2.05, 0.85), ad_v3(0.6, 2.75, 0.90), wood);
  add_box(L, ad_v3(-1.55, 2.1, 0.0), ad_v3(-1.49, 2.16, 0.85), metal);
  add_box(L, ad_v3(0.49, 2.1, 0.0), ad_v3(0.55, 2.16, 0.85), metal);
  add_box(L, ad_v3(-1.2, 2.3, 0.90), ad_v3(-0.75, 2.65, 1.12), ad_rgb(0.72, 0.12, 0.10));
  add_box(L, ad_v3(2.6, 2.0, 0.0), ad_v3(3.2, 2.6, 0.45), card);
  add_box(L, ad_v3(2.7, 2.1, 0.45), ad_v3(3.1, 2.5, 0.75), ad_rgb_scale(card, 0.85));
  add_box(L, ad_v3(-2.3, -0.4, 0.0), ad_v3(-1.7, 0.3, 0.6), ad_rgb(0.35, 0.38, 0.42));
}

static AdRgb item_colour(const Item *it, double s, double z, int *hit)
{
  double u = (s - it->s0) / (it->s1 - it->s0), v = (z - it->z0) / (it->z1 - it->z0);
  *hit = u >= 0 && u <= 1 && v >= 0 && v <= 1;
  if (!*hit)
    return ad_rgb(0, 0, 0);
  double frame = fmin(fmin(s - it->s0, it->s1 - s), fmin(z - it->z0, it->z1 - z));
  switch (it->kind) {
  case IT_POSTER: {
    if (frame < 0.015)
      return ad_rgb(0.9, 0.9, 0.88);
    if (v > 0.72 && v < 0.9)
      return ad_rgb_scale(it->col, 0.35);
    if (v < 0.6 && fmod(v * 14.0, 1.0) < 0.35 && u > 0.08 && u < 0.92)
      return ad_rgb(0.15, 0.15, 0.17);
    return ad_rgb_mix(it->col, ad_rgb(0.9, 0.88, 0.8), 0.35 * ad_scene_fbm(it->seed, u * 4, v * 4, 2));
  }
  case IT_PEGBOARD: {
    double hs = fmod(s - it->s0, 0.025) - 0.0125, hz = fmod(z - it->z0, 0.025) - 0.0125;
    if (hs * hs + hz * hz < 0.0035 * 0.0035)
      return ad_rgb(0.12, 0.09, 0.07);
    if (fabs(u - 0.3) < 0.02 && v > 0.3 && v < 0.75)
      return ad_rgb(0.3, 0.3, 0.32); /* a hanging tool */
    if (fabs(u - 0.62) < 0.05 && v > 0.5 && v < 0.62)
      return ad_rgb(0.7, 0.15, 0.1);
    return ad_rgb(0.62, 0.48, 0.32);
  }
  case IT_SHELF: {
    double level = fmod(z - it->z0, 0.45);
    if (frame < 0.03)
      return ad_rgb(0.25, 0.3, 0.45);
    if (level < 0.03)
      return ad_rgb(0.5, 0.5, 0.52);
    double cell = floor((s - it->s0) / 0.23), row = floor((z - it->z0) / 0.45);
    double h = ad_scene_hash01(it->seed, (int64_t)cell, (int64_t)row);
    if (level < 0.06 + 0.3 * h && fmod(s - it->s0, 0.23) > 0.02)
      return ad_rgb(0.3 + 0.5 * h, 0.25 + 0.4 * ad_scene_hash01(it->seed + 1, (int64_t)cell, (int64_t)row),
                    0.2 + 0.3 * (1 - h));
    return ad_rgb(0.18, 0.18, 0.2);
  }
  case IT_DOOR:
    if (frame < 0.05)
      return ad_rgb(0.85, 0.85, 0.82);
    return ad_rgb_scale(ad_rgb(0.48, 0.32, 0.19), 0.8 + 0.35 * ad_scene_fbm(it->seed, s * 40, z * 1.5, 3));
  case IT_WINDOW:
    if (frame < 0.05 || fabs(u - 0.5) < 0.02 || fabs(v - 0.5) < 0.025)
      return ad_rgb(0.78, 0.78, 0.76);
    return ad_rgb(0.93 + 0.05 * v, 0.95 + 0.04 * v, 0.98);
  case IT_BOARD: {
    if (frame < 0.02)
      return ad_rgb(0.6, 0.6, 0.62);
    double y = 0.5 + 0.3 * sin(u * 17.0 + it->seed % 7) * sin(u * 5.0);
    if (fabs(v - y) < 0.012 || (fabs(v - 0.8) < 0.01 && u < 0.6))
      return (it->seed & 1) ? ad_rgb(0.1, 0.2, 0.6) : ad_rgb(0.6, 0.1, 0.1);
    return ad_rgb(0.92, 0.92, 0.91);
  }
  case IT_CABINET:
    if (fmod(z - it->z0, 0.27) < 0.012 || frame < 0.015)
      return ad_rgb(0.25, 0.26, 0.28);
    if (fabs(u - 0.5) < 0.12 && fabs(fmod(z - it->z0, 0.27) - 0.2) < 0.012)
      return ad_rgb(0.7, 0.7, 0.72);
    return ad_rgb(0.46, 0.5, 0.54);
  default:
    return ad_rgb(0.74, 0.1, 0.07);
  }
}

static AdRgb wall_colour(const AdVlabScene *sc, const Layout *L, int w, double s, double z)
{
  for (int k = 0; k < L->n_item[w]; k++) {
    int hit;
    AdRgb c = item_colour(&L->item[w][k], s, z, &hit);
    if (hit)
      return c;
  }
  double n = ad_scene_fbm(sc->opt.seed + 101 + (uint64_t)w, s * 1.3, z * 1.3, 3);
  double grain = 0.03 * (ad_scene_hash01(sc->opt.seed, (int64_t)floor(s * 300), (int64_t)floor(z * 300)) - 0.5);
  if (z < 0.10)
    return ad_rgb(0.2, 0.2, 0.21);
  AdRgb base = z < 1.0 ? ad_rgb(0.50, 0.56, 0.58) : (w & 1 ? ad_rgb(0.76, 0.73, 0.66) : ad_rgb(0.70, 0.72, 0.68));
  return ad_rgb_scale(base, 0.9 + 0.18 * n + grain);
}

static AdRgb floor_colour(const AdVlabScene *sc, const Layout *L, double x, double y)
{
  double n = ad_scene_fbm(sc->opt.seed + 7, x * 1.7, y * 1.7, 4);
  AdRgb c = ad_rgb_scale(ad_rgb(0.47, 0.46, 0.43), 0.8 + 0.35 * n);
  double stain = ad_scene_fbm(sc->opt.seed + 9, x * 0.8, y * 0.8, 3);
  if (stain > 0.62)
    c = ad_rgb_scale(c, 1.0 - 1.2 * (stain - 0.62));
  if (x > -0.5 && x < 1.3 && y > -0.2 && y < 1.3) /* a ribbed rubber mat */
    c = ad_rgb_scale(ad_rgb(0.16, 0.16, 0.17), 0.85 + 0.3 * (fmod((x + 10.0) * 40.0, 1.0) < 0.5));
  if (fabs(y - 1.6) < 0.04) /* a yellow and black safety line */
    c = fmod(x + y + 10.0, 0.3) < 0.15 ? ad_rgb(0.85, 0.7, 0.1) : ad_rgb(0.1, 0.1, 0.1);
  for (int k = 0; k < L->n_shadow; k++) {
    double dx = x - L->shadow[k].x, dy = y - L->shadow[k].y, r = L->shadow[k].z;
    c = ad_rgb_scale(c, 1.0 - 0.45 * exp(-(dx * dx + dy * dy) / (r * r)));
  }
  return c;
}

/* Entry distance of a ray into a box and its normal axis; INFINITY if none. */
static double box_hit(const Box *b, AdVec3 o, AdVec3 d, int *axis)
{
  double t0 = 0.0, t1 = INFINITY;
  double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  double lo[3] = {b->lo.x, b->lo.y, b->lo.z}, hi[3] = {b->hi.x, b->hi.y, b->hi.z};
  *axis = 0;
  for (int a = 0; a < 3; a++) {
    if (fabs(dd[a]) < 1e-12) {
      if (oo[a] < lo[a] || oo[a] > hi[a])
        return INFINITY;
      continue;
    }
    double ta = (lo[a] - oo[a]) / dd[a], tb = (hi[a] - oo[a]) / dd[a];
    if (ta > tb) { double x = ta; ta = tb; tb = x; }
    if (ta > t0) { t0 = ta; *axis = a; }
    t1 = fmin(t1, tb);
    if (t0 > t1)
      return INFINITY;
  }
  return t0 > 0 ? t0 : (double)INFINITY;
}

static AdRgb shade_point(const AdVlabScene *sc, const Layout *L, AdVec3 o, AdVec3 d)
{
  double tx = d.x > 0 ? (ROOM_X1 - o.x) / d.x : (ROOM_X0 - o.x) / d.x;
  double ty = d.y > 0 ? (ROOM_Y1 - o.y) / d.y : (ROOM_Y0 - o.y) / d.y;
  double tz = d.z > 0 ? (ROOM_Z1 - o.z) / d.z : -o.z / d.z;
  double t = fmin(tx, fmin(ty, tz));
  int bi = -1, axis = 0;
  for (int k = 0; k < L->n_box; k++) {
    int a;
    double tb = box_hit(&L->box[k], o, d, &a);
    if (tb < t) {
      t = tb;
      bi = k;
      axis = a;
    }
  }
  AdVec3 p = ad_v3_add(o, ad_v3_scale(d, t));
  if (bi >= 0) {
    double dn[3] = {d.x, d.y, d.z};
    AdVec3 n = ad_v3(axis == 0 ? -copysign(1, dn[0]) : 0, axis == 1 ? -copysign(1, dn[1]) : 0,
                     axis == 2 ? -copysign(1, dn[2]) : 0);
    double tex = 0.92 + 0.16 * ad_scene_fbm(sc->opt.seed + 3, (p.x + p.y) * 6, p.z * 6, 2);
    return ad_rgb_scale(L->box[bi].col, ad_scene_diffuse(n) * tex);
  }
  AdRgb c;
  int wall;
  double ds, dz;
  if (t == tz && d.z < 0) {
    c = floor_colour(sc, L, p.x, p.y);
    wall = 4;
    ds = p.x;
    dz = p.y;
  } else if (t == tz) {
    double fx = fmod(p.x + 20.0, 2.4), fy = fmod(p.y + 20.0, 1.6);
    c = fx < 1.25 && fy < 0.12 ? ad_rgb(1.0, 1.0, 0.98) : ad_rgb(0.72, 0.72, 0.70);
    return c;
  } else {
    wall = t == tx ? (d.x < 0 ? 0 : 2) : (d.y > 0 ? 1 : 3);
    ds = wall == 0 || wall == 2 ? p.y : p.x;
    dz = p.z;
    c = wall_colour(sc, L, wall, ds, dz);
    /* Light falls off away from the lamps above the subject. */
    double r2 = (p.x - 0.5) * (p.x - 0.5) + (p.y - 0.3) * (p.y - 0.3);
    c = ad_rgb_scale(c, 1.05 - 0.012 * r2 - 0.06 * fabs(p.z - 1.6));
  }
  for (int k = 0; k < L->n_dot; k++) {
    const Dot *dt = &L->dot[k];
    if (dt->wall != wall)
      continue;
    double dd = hypot(ds - dt->s, dz - dt->z);
    if (dd < dt->r)
      c = ad_rgb_mix(dt->col, ad_rgb_scale(dt->col, 0.85), dd / dt->r);
  }
  return c;
}

void ad_scene_make_background(AdVlabScene *sc)
{
  Layout *L = malloc(sizeof *L);
  float *tmp = malloc(sizeof(float) * 3 * (size_t)sc->w * (size_t)sc->h);
  if (!L || !tmp) { /* a plain grey wall rather than nothing */
    memset(sc->background, 110, 3 * (size_t)sc->w * (size_t)sc->h);
    free(L);
    free(tmp);
    return;
  }
  make_layout(sc, L);
  if (sc->opt.plain) {
    memset(sc->background, 96, 3 * (size_t)sc->w * (size_t)sc->h);
    free(L);
    free(tmp);
    return;
  }
  double half_diag2 = 0.25 * ((double)sc->w * sc->w + (double)sc->h * sc->h);
  for (int j = 0; j < sc->h; j++)
    for (int i = 0; i < sc->w; i++) {
      AdRgb c = shade_point(sc, L, sc->cam.centre_m, ad_scene_ray(sc, i, j));
      double du = i + 0.5 - 0.5 * sc->w, dv = j + 0.5 - 0.5 * sc->h;
      c = ad_rgb_scale(c, 1.0 - 0.30 * (du * du + dv * dv) / half_diag2);
      float *t = tmp + 3 * ((size_t)j * (size_t)sc->w + (size_t)i);
      t[0] = (float)c.r;
      t[1] = (float)c.g;
      t[2] = (float)c.b;
    }
  /* Lens softness: a [1 2 1]/4 blur along rows, then columns. */
  size_t W = (size_t)sc->w, H = (size_t)sc->h;
  for (size_t j = 0; j < H; j++)
    for (size_t i = 0; i < W; i++)
      for (int ch = 0; ch < 3; ch++) {
        size_t a = i > 0 ? i - 1 : i, b = i + 1 < W ? i + 1 : i;
        double v = 0.25 * (double)tmp[3 * (j * W + a) + ch] +
                   0.5 * (double)tmp[3 * (j * W + i) + ch] + 0.25 * (double)tmp[3 * (j * W + b) + ch];
        sc->background[3 * (j * W + i) + ch] = (unsigned char)(v <= 0 ? 0 : v >= 1 ? 255 : (int)(255 * v + 0.5));
      }
  for (size_t i = 0; i < W; i++)
    for (int ch = 0; ch < 3; ch++) {
      double prev = sc->background[3 * i + ch];
      for (size_t j = 0; j < H; j++) {
        double cur = sc->background[3 * (j * W + i) + ch];
        double next = j + 1 < H ? sc->background[3 * ((j + 1) * W + i) + ch] : cur;
        sc->background[3 * (j * W + i) + ch] = (unsigned char)(0.25 * prev + 0.5 * cur + 0.25 * next + 0.5);
        prev = cur;
      }
    }
  free(L);
  free(tmp);
}
