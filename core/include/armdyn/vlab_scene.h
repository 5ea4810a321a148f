/* vlab_scene.h — colour frames of the virtual lab as a camera of
 * vlab_cameras.h sees them: a cluttered workshop (walls, floor, shelves,
 * posters, a chair, a few blob-like distractors), the calibration cube
 * (rods and white control-point balls) or the seated subject (shirt,
 * head, skin-coloured arm and hand) with retro-reflective markers, lit,
 * blurred, with sensor noise. The material of the `synth --video` files and
 * of the demo database's videos (DESIGN §5).
 *
 * Truth: every marker's image centre is the projection of its 3D centre
 * through the camera's lens (ad_vlab_project); the renderer draws each ball
 * as a radially symmetric bright disc around that point, so its intensity
 * centroid is the centre. Occlusions follow depth order (arm in front of a
 * marker, a marker on the far side of its own segment, a cube rod in front
 * of a ball); the truth says which fraction of each ball is seen.
 *
 * Pixels as in vlab_cameras.h: origin at the top-left corner, u right, v
 * down, u = i + 0.5 at the centre of column i. Deterministic for a given
 * seed. A scene is used by one thread at a time; scenes are independent.
 */
#ifndef ARMDYN_VLAB_SCENE_H
#define ARMDYN_VLAB_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "armdyn/image_rgb.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"
#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_trial.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the scene holds besides the workshop. */
typedef enum {
  AD_VLAB_SCENE_EMPTY = 0, /* the workshop only */
  AD_VLAB_SCENE_CUBE,      /* the calibration cube, side cube_side_m, at the lab origin */
  AD_VLAB_SCENE_SUBJECT    /* the seated subject of `subject` */
} AdVlabSceneContent;

typedef struct {
  AdVlabSceneContent content;
  double cube_side_m;        /* m (1 for the default cube) */
  AdVlabSubject subject;     /* the arm (for AD_VLAB_SCENE_SUBJECT) */
  uint64_t seed;             /* background layout and textures */
  double noise_sigma;        /* sensor noise: standard deviation, grey levels (0 … 50) */
  double shutter;            /* exposure / frame interval, 0 … 1: motion blur of the markers */
  int plain;                 /* 1: a uniform grey room instead of the workshop (tests) */
} AdVlabSceneOptions;

/* Cube, seed 1, noise 2 levels, shutter 0.3 (1/200 s at 60 Hz). */
AdVlabSceneOptions ad_vlab_scene_default_options(void);

/* Radius (m) of the ball of a protocol marker (role AD_MK_*): 10 mm on the
 * upper arm and shoulder, 9 mm on the forearm, 8 mm at the elbow, 7 mm at
 * the wrist and knuckles, 6.5 mm on the hand — sizes that fit on the
 * segments' skin. The cube's balls: AD_VLAB_CUBE_BALL_M. */
double ad_vlab_marker_radius(int role);
#define AD_VLAB_CUBE_BALL_M 0.012

typedef struct AdVlabScene AdVlabScene;

/* A scene for camera cam (copied). AD_ERR_BAD_INPUT (a size, noise or
 * shutter out of range), AD_ERR_NOMEM. */
AdStatus ad_vlab_scene_new(AdVlabScene **out, const AdVlabCamera *cam,
                           const AdVlabSceneOptions *opt, AdError *err);
void ad_vlab_scene_free(AdVlabScene *sc); /* NULL accepted */

/* Keeps the background's distractors (bright and dark blobs) at least
 * clear_px away from image point (u, v): call with the markers' image
 * paths before the first frame is rendered (later calls are ignored). */
void ad_vlab_scene_keep_clear(AdVlabScene *sc, double u, double v, double clear_px);

/* One frame's moving content. */
typedef struct {
  const double *angle;         /* AD_N_JOINT_ANGLES joint angles of the subject, rad
                                  (AD_VLAB_SCENE_SUBJECT), else NULL */
  const AdVec3 *markers;       /* n_markers ball centres, m, lab frame (NaN: none) */
  const double *radius_m;      /* n_markers ball radii, m */
  size_t n_markers;            /* at most 64 are drawn */
  const AdVec3 *markers_prev;  /* the same balls one frame earlier and later, for motion */
  const AdVec3 *markers_next;  /*   blur; NULL: still */
  uint64_t noise_seed;         /* this frame's sensor noise */
} AdVlabSceneFrame;

/* The truth of one ball in one frame. */
typedef struct {
  double u_px, v_px;  /* projected centre (NaN behind the camera) */
  double seen;        /* fraction of its disc visible, 0 … 1 (0 outside the image) */
} AdVlabBallTruth;

/* Renders a frame into img (its size must be the camera's) and fills
 * truth[n_markers] (NULL accepted). The cube's balls, when the scene has
 * the cube, are drawn before fr's markers and are not in truth (see
 * ad_vlab_scene_cube_truth). AD_ERR_BAD_INPUT for a wrong image size or a
 * missing angle array, errors of the forward kinematics. */
AdStatus ad_vlab_scene_render(AdVlabScene *sc, AdImageRGB *img, const AdVlabSceneFrame *fr,
                              AdVlabBallTruth *truth, AdError *err);

/* The truth of the cube's AD_VLAB_CUBE_POINTS balls (order of
 * ad_vlab_cube_points) as the last ad_vlab_scene_render drew them. */
void ad_vlab_scene_cube_truth(const AdVlabScene *sc, AdVlabBallTruth truth[AD_VLAB_CUBE_POINTS]);

/* A mono sound track: n samples at rate_hz of room noise with a hand clap
 * (a broadband burst, a few ms rise, ~30 ms decay) starting at clap_s;
 * samples in −1 … 1. Deterministic for the seed. */
void ad_vlab_clap_audio(float *samples, size_t n, double rate_hz, double clap_s, uint64_t seed);

#ifdef __cplusplus
}
#endif
#endif
