/* scene.c — a virtual-lab camera's frames (vlab_scene.h): the scene
 * object (camera, rays, background, depth buffer, noise table), the frame
 * loop — background, cube or subject, markers with their truth, sensor
 * noise. */
#include "scene_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/protocol.h"
#include "armdyn/rng.h"

AdVlabSceneOptions ad_vlab_scene_default_options(void)
{
  AdVlabSceneOptions o;
  memset(&o, 0, sizeof o);
  o.content = AD_VLAB_SCENE_CUBE;
  o.cube_side_m = 1.0;
  ad_vlab_subject_default(&o.subject, ad_v3(0.3, 0.5, 0.9));
  o.seed = 1;
  o.noise_sigma = 2.0;
  o.shutter = 0.3;
  return o;
}

double ad_vlab_marker_radius(int role)
{
  switch (role) {
  case AD_MK_SHOULDER: return 0.010;
  case AD_MK_ELBOW_LAT: case AD_MK_ELBOW_MED: return 0.008;
  case AD_MK_WRIST_RAD: case AD_MK_WRIST_ULN: case AD_MK_HAND_RAD: case AD_MK_HAND_ULN:
    return 0.007;
  default: break;
  }
  if (role >= AD_MK_DYNAMIC && role < AD_MK_DYNAMIC + 3)
    return 0.010;
  if (role >= AD_MK_DYNAMIC + 3 && role < AD_MK_DYNAMIC + 6)
    return 0.009;
  return 0.0065;
}

void ad_vlab_scene_free(AdVlabScene *sc)
{
  if (!sc)
    return;
  free(sc->ray);
  free(sc->background);
  free(sc->clear);
  free(sc->depth);
  free(sc->noise);
  free(sc->still);
  free(sc->still_depth);
  free(sc);
}

AdStatus ad_vlab_scene_new(AdVlabScene **out, const AdVlabCamera *cam,
                           const AdVlabSceneOptions *opt, AdError *err)
{
  *out = NULL;
  if (cam->width_px < 16 || cam->height_px < 16 || cam->width_px > 8192 ||
      cam->height_px > 8192 || !(opt->noise_sigma >= 0 && opt->noise_sigma <= 50) ||
      !(opt->shutter >= 0 && opt->shutter <= 1) ||
      (opt->content == AD_VLAB_SCENE_CUBE && !(opt->cube_side_m > 0 && opt->cube_side_m < 10)))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "virtual scene: image %d x %d px, noise %g, shutter %g or cube side %g m "
                        "out of range",
                        cam->width_px, cam->height_px, opt->noise_sigma, opt->shutter,
                        opt->cube_side_m);
  AdVlabScene *sc = calloc(1, sizeof *sc);
  if (!sc)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  sc->cam = *cam;
  sc->opt = *opt;
  sc->w = cam->width_px;
  sc->h = cam->height_px;
  sc->cw = sc->w / AD_SCENE_CELL + 1;
  sc->ch = sc->h / AD_SCENE_CELL + 1;
  size_t np = (size_t)sc->w * (size_t)sc->h;
  sc->ray = malloc(sizeof(float) * 2 * np);
  sc->background = malloc(3 * np);
  sc->clear = calloc((size_t)sc->cw * (size_t)sc->ch, 1);
  sc->depth = malloc(sizeof(float) * np);
  sc->noise = malloc(AD_SCENE_NOISE_TABLE);
  sc->still = malloc(3 * np);
  sc->still_depth = malloc(sizeof(float) * np);
  if (!sc->ray || !sc->background || !sc->clear || !sc->depth || !sc->noise || !sc->still ||
      !sc->still_depth) {
    ad_vlab_scene_free(sc);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for a %d x %d scene", sc->w, sc->h);
  }
  /* Each pixel centre's ray through the lens (the inverse of its model). */
  for (int j = 0; j < sc->h; j++)
    for (int i = 0; i < sc->w; i++) {
      double ui, vi;
      if (ad_vlab_undistort(cam, i + 0.5, j + 0.5, &ui, &vi) != 0) {
        ui = i + 0.5;
        vi = j + 0.5;
      }
      float *r = sc->ray + 2 * ((size_t)j * (size_t)sc->w + (size_t)i);
      r[0] = (float)((ui - cam->cx_px) / cam->fx_px);
      r[1] = (float)((vi - cam->cy_px) / cam->fy_px);
    }
  AdRng rng;
  ad_rng_seed(&rng, opt->seed ^ 0x5EED0F5E11502ull);
  for (int k = 0; k < AD_SCENE_NOISE_TABLE; k++) {
    double g = opt->noise_sigma * ad_rng_gauss(&rng);
    sc->noise[k] = (signed char)(g < -127 ? -127 : g > 127 ? 127 : lround(g));
  }
  for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++)
    sc->cube_truth[k] = (AdVlabBallTruth){NAN, NAN, 0.0};
  *out = sc;
  return AD_OK;
}

void ad_vlab_scene_keep_clear(AdVlabScene *sc, double u, double v, double clear_px)
{
  if (sc->background_ready || !isfinite(u) || !isfinite(v) || !(clear_px >= 0))
    return;
  double c = AD_SCENE_CELL;
  int i0 = (int)fmax(0, floor((u - clear_px) / c)), i1 = (int)fmin(sc->cw - 1, floor((u + clear_px) / c));
  int j0 = (int)fmax(0, floor((v - clear_px) / c)), j1 = (int)fmin(sc->ch - 1, floor((v + clear_px) / c));
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++)
      sc->clear[(size_t)j * (size_t)sc->cw + (size_t)i] = 1;
}

/* Sensor noise: Gaussian, whole grey levels, from the table at a random
 * offset per row (a contiguous run, so the loop vectorises). */
static void add_noise(AdVlabScene *sc, AdImageRGB *img, uint64_t seed)
{
  if (!(sc->opt.noise_sigma > 0))
    return;
  AdRng rng;
  ad_rng_seed(&rng, seed ^ 0xA0761D6478BD642Full);
  size_t row = 3 * (size_t)sc->w, span = AD_SCENE_NOISE_TABLE - row;
  for (int j = 0; j < sc->h; j++) {
    const signed char *nz = sc->noise + (size_t)(ad_rng_next(&rng) >> 11) % span;
    unsigned char *p = img->pixels + (size_t)j * row;
    for (size_t i = 0; i < row; i++) {
      int x = p[i] + nz[i];
      p[i] = (unsigned char)(x < 0 ? 0 : x > 255 ? 255 : x);
    }
  }
}

/* The background with what never moves, and its depth, made once. */
static void make_still(AdVlabScene *sc, AdImageRGB *img)
{
  size_t np = (size_t)sc->w * (size_t)sc->h;
  ad_scene_make_background(sc);
  memcpy(img->pixels, sc->background, 3 * np);
  for (size_t k = 0; k < np; k++)
    sc->depth[k] = INFINITY;
  if (sc->opt.content == AD_VLAB_SCENE_CUBE)
    ad_scene_draw_cube(sc, img);
  if (sc->opt.content == AD_VLAB_SCENE_SUBJECT)
    ad_scene_draw_body(sc, img);
  memcpy(sc->still, img->pixels, 3 * np);
  memcpy(sc->still_depth, sc->depth, sizeof(float) * np);
  sc->still_ready = 1;
  sc->background_ready = 1;
}

AdStatus ad_vlab_scene_render(AdVlabScene *sc, AdImageRGB *img, const AdVlabSceneFrame *fr,
                              AdVlabBallTruth *truth, AdError *err)
{
  if (img->width != sc->w || img->height != sc->h)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "virtual scene: the image is %d x %d px, the camera's %d x %d",
                        img->width, img->height, sc->w, sc->h);
  if (sc->opt.content == AD_VLAB_SCENE_SUBJECT && !fr->angle)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "virtual scene: the subject's joint angles are "
                                               "missing");
  if (!sc->still_ready)
    make_still(sc, img);
  size_t np = (size_t)sc->w * (size_t)sc->h;
  memcpy(img->pixels, sc->still, 3 * np);
  memcpy(sc->depth, sc->still_depth, sizeof(float) * np);
  if (sc->opt.content == AD_VLAB_SCENE_SUBJECT) {
    AdStatus st = ad_scene_draw_arm(sc, img, fr->angle, err);
    if (st != AD_OK)
      return st;
  }
  /* Nearest first, so that a ball hides those behind it. */
  size_t order[64];
  size_t nm = 0;
  for (size_t k = 0; k < fr->n_markers; k++) {
    if (nm == 64) {
      if (truth)
        truth[k] = (AdVlabBallTruth){NAN, NAN, 0.0};
      continue;
    }
    double z = ad_vlab_depth(&sc->cam, fr->markers[k]);
    size_t p = nm++;
    while (p > 0 && ad_vlab_depth(&sc->cam, fr->markers[order[p - 1]]) > z) {
      order[p] = order[p - 1];
      p--;
    }
    order[p] = k;
  }
  for (size_t n = 0; n < nm; n++) {
    size_t m = order[n];
    AdVlabBallTruth t =
        ad_scene_draw_ball(sc, img, fr->markers[m], fr->radius_m[m],
                           fr->markers_prev ? &fr->markers_prev[m] : NULL,
                           fr->markers_next ? &fr->markers_next[m] : NULL, 0.0);
    if (truth)
      truth[m] = t;
  }
  add_noise(sc, img, fr->noise_seed);
  return AD_OK;
}

void ad_vlab_scene_cube_truth(const AdVlabScene *sc, AdVlabBallTruth truth[AD_VLAB_CUBE_POINTS])
{
  memcpy(truth, sc->cube_truth, sizeof sc->cube_truth);
}
