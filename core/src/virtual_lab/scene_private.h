/* scene_private.h — private: the pieces the scene renderer's files share
 * (vlab_scene.h is the public face). A scene owns its camera, the rendered
 * workshop background, a depth buffer for the frame being drawn, the
 * per-pixel viewing rays and a table of sensor noise.
 */
#ifndef AD_VLAB_SCENE_PRIVATE_H
#define AD_VLAB_SCENE_PRIVATE_H

#include <stdint.h>

#include "armdyn/vlab_scene.h"

#define AD_SCENE_CELL 8          /* px, side of a keep-clear cell */
#define AD_SCENE_NOISE_TABLE 262144 /* > 3 × the widest row */

struct AdVlabScene {
  AdVlabCamera cam;
  AdVlabSceneOptions opt;
  int w, h;
  float *ray;                 /* w × h × 2: undistorted normalised (x, y) of each pixel centre */
  unsigned char *background;  /* 3 × w × h, made on the first frame */
  int background_ready;
  unsigned char *clear;       /* keep-clear cells, (w / CELL + 1) × (h / CELL + 1) */
  int cw, ch;
  float *depth;               /* w × h, m along the optical axis; INFINITY where nothing */
  unsigned char *still;       /* 3 × w × h: background + what never moves (cube, trunk, legs) */
  float *still_depth;         /* w × h, its depth */
  int still_ready;
  signed char *noise;         /* AD_SCENE_NOISE_TABLE normals of sd noise_sigma, grey levels */
  AdVlabBallTruth cube_truth[AD_VLAB_CUBE_POINTS];
};

/* A colour with components 0 … 1. */
typedef struct {
  double r, g, b;
} AdRgb;

static inline AdRgb ad_rgb(double r, double g, double b)
{
  AdRgb c = {r, g, b};
  return c;
}
static inline AdRgb ad_rgb_scale(AdRgb c, double s) { return ad_rgb(c.r * s, c.g * s, c.b * s); }
static inline AdRgb ad_rgb_mix(AdRgb a, AdRgb b, double t)
{
  return ad_rgb(a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b));
}

/* ---- scene_texture.c: hashing, value noise, lighting ---------------- */
uint64_t ad_scene_hash(uint64_t x);
/* Uniform in [0, 1) from a hash of (seed, i, j). */
double ad_scene_hash01(uint64_t seed, int64_t i, int64_t j);
/* Smooth value noise in [0, 1] on a unit lattice; fbm: `octaves` octaves,
 * each twice the frequency and half the amplitude. */
double ad_scene_value_noise(uint64_t seed, double x, double y);
double ad_scene_fbm(uint64_t seed, double x, double y, int octaves);
/* Lambert + ambient shading of a lab-frame unit normal under the
 * workshop's key light; the specular term of a view direction. */
double ad_scene_diffuse(AdVec3 n_lab);
double ad_scene_specular(AdVec3 n_lab, AdVec3 view_lab, double power);
/* The lab-frame direction of pixel (i, j)'s ray (not unit; camera z = 1). */
AdVec3 ad_scene_ray(const AdVlabScene *sc, int i, int j);
/* Writes c (0 … 1, clipped) into pixel p blended by alpha. */
void ad_scene_put(unsigned char *p, AdRgb c, double alpha);

/* ---- scene_background.c --------------------------------------------- */
/* Ray-casts the workshop (room, furniture, clutter, distractors) into
 * sc->background. */
void ad_scene_make_background(AdVlabScene *sc);

/* ---- scene_shapes.c: the moving content ----------------------------- */
/* A limb: a tube through n axis points (m, lab) of radii r_m, drawn as
 * shaded round-cone pieces with depth. */
void ad_scene_draw_tube(AdVlabScene *sc, AdImageRGB *img, const AdVec3 *axis, const double *r_m,
                        int n, AdRgb albedo, double shine);
/* An ellipsoid of semi-axes (m) along the columns of R_lab_local about
 * centre (m, lab), ray-cast with depth. hair: the part whose normal points
 * up more than that cosine gets the colour `top` (1 or more: none). */
void ad_scene_draw_ellipsoid(AdVlabScene *sc, AdImageRGB *img, AdVec3 centre, AdMat3 R_lab_local,
                             AdVec3 semi_m, AdRgb albedo, double hair, AdRgb top);
/* A retro-reflective ball of radius r_m at X, blurred along the path
 * prev → X → next (NULL: still) by the shutter; returns its truth. What is
 * less than mount_m in front of the ball's surface does not hide it (the
 * rods a cube ball is mounted on, fixed behind it). */
AdVlabBallTruth ad_scene_draw_ball(AdVlabScene *sc, AdImageRGB *img, AdVec3 X, double r_m,
                                   const AdVec3 *prev, const AdVec3 *next, double mount_m);

/* ---- scene_subject.c / scene_cube.c ---------------------------------- */
/* The subject's trunk, head and legs (still), and its arm at `angle`. */
void ad_scene_draw_body(AdVlabScene *sc, AdImageRGB *img);
AdStatus ad_scene_draw_arm(AdVlabScene *sc, AdImageRGB *img, const double *angle, AdError *err);
void ad_scene_draw_cube(AdVlabScene *sc, AdImageRGB *img);

#endif
