/* track_scene.h — rendered tracking scenes with realistic difficulty, for
 * the tracker's tests and benchmark (header-only test support, not part of
 * the product).
 *
 * A virtual-lab trial (vlab_trial.h) gives the 9 dynamic markers' true 3D
 * paths (all, or a subset: arm_mask); two extra markers cross each other
 * in camera 0's view. The occluded marker is an index of the scene's
 * markers (arm markers kept, in protocol order, then the pair). Each
 * frame of a camera (vlab_cameras.h) is drawn here, independently of the
 * product's renderer: a background gradient, static clutter blobs (some
 * as bright and round as markers), skin-grey limb segments under the
 * markers, the markers as spheres of finite size with a soft (blurred)
 * edge and motion blur over half a frame's exposure, an occluder that
 * slides across one marker in camera 0's view (or covers its whole segment: occ_segment;
 * in both views: occ_both),
 * Gaussian sensor noise, 8-bit quantisation.
 * The truth of each marker-frame is its projected centre (px, u = 0.5 at
 * the centre of the first column) and whether it is fully visible and
 * apart from everything else (the frames the ≥ 98 % goal counts), partly
 * hidden or touching another blob, or hidden.
 */
#ifndef ARMDYN_TESTS_TRACK_SCENE_H
#define ARMDYN_TESTS_TRACK_SCENE_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/image.h"
#include "armdyn/motions.h"
#include "armdyn/rng.h"
#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_trial.h"
#include "armdyn/vlab_render.h"

#define TS_MAX_MARKERS 11
#define TS_MAX_CLUTTER 64
#define TS_NOISE_TABLE (1u << 20)

enum { TS_VISIBLE = 0, TS_NEAR, TS_HIDDEN };

typedef struct {
  AdVlabResolution res;
  int distorted;
  AdMotionKind motion;
  size_t n_frames;
  double marker_radius_m; /* m */
  double noise_sigma;     /* grey levels */
  double edge_px;         /* width of the blurred edge, px */
  int n_clutter;
  int occluded;           /* marker slid over by the occluder (-1: none) */
  long occ_from, occ_frames;
  int occ_segment;        /* 1: the occluder covers the occluded marker's whole segment, still
                             against it (an arm passing in front of the forearm) */
  int occ_both;           /* 1: in both cameras' views (the segment lost in both at once) */
  int crossing;           /* 1: add the crossing pair */
  unsigned arm_mask;      /* which of the 9 arm markers are drawn (bit i: protocol marker i) */
  int no_clusters;        /* 1: the tracker is not told which markers share a segment */
  int dim_marker;         /* marker drawn dimmer in camera dim_camera for dim_frames (-1: none) */
  int dim_camera;
  long dim_from, dim_frames;
  double dim_level;       /* its contrast there against the others' (0 … 1) */
  double dim_other_level; /* the same in the other camera at those frames (0: not drawn) */
  unsigned long long seed;
} TsConfig;

typedef struct {
  TsConfig c;
  AdVlabCamera cam[2];
  AdVlabTrial *trial;
  size_t n_markers;
  size_t n_arm;           /* the first n_arm markers are the arm's */
  int cluster[TS_MAX_MARKERS]; /* segment of each marker (0 upper arm, 1 forearm, 2 hand), -1 */
  AdVec3 *X;              /* n_frames × n_markers, m, lab */
  double clutter[2][TS_MAX_CLUTTER][4]; /* per camera: u, v, radius px, level */
  float *noise;           /* TS_NOISE_TABLE standard normal samples */
  float *buf;             /* width × height working image */
  float *cov;             /* width × height marker coverage of this frame */
  AdRng rng;
} TsScene;

static TsConfig ts_default_config(void)
{
  TsConfig c = {.res = AD_VLAB_VGA, .distorted = 0, .motion = AD_MOTION_REACH, .n_frames = 180,
                .marker_radius_m = 0.0125, .noise_sigma = 3.0, .edge_px = 1.5, .n_clutter = 30,
                .occluded = 4, .occ_from = 60, .occ_frames = 16, .crossing = 1, .arm_mask = 0x1ff,
                .dim_marker = -1, .dim_other_level = 1.0, .seed = 11};
  return c;
}

static void ts_free(TsScene *s)
{
  if (!s)
    return;
  ad_vlab_trial_free(s->trial);
  free(s->X);
  free(s->noise);
  free(s->buf);
  free(s->cov);
  free(s);
}

static TsScene *ts_new(const TsConfig *c)
{
  TsScene *s = calloc(1, sizeof *s);
  if (!s)
    return NULL;
  s->c = *c;
  ad_rng_seed(&s->rng, c->seed);
  for (int k = 0; k < 2; k++)
    ad_vlab_camera_default(&s->cam[k], k, c->res, c->distorted);
  AdVlabSubject sub;
  ad_vlab_subject_default(&sub, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  double dur = (double)c->n_frames / 60.0 + 0.1;
  AdStatus st = c->motion == AD_MOTION_LIFT ? ad_motion_lift(&mo, sub.model.alpha, dur, NULL)
                : c->motion == AD_MOTION_REACH
                    ? ad_motion_reach(&mo, &sub.model,
                                      ad_v3_add(sub.model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)),
                                      dur, NULL)
                    : ad_motion_random(&mo, c->seed, dur, NULL);
  if (st != AD_OK ||
      ad_vlab_trial_new(&s->trial, &sub, &mo, 60.0, c->n_frames, 1, NULL) != AD_OK) {
    ts_free(s);
    return NULL;
  }
  size_t n_arm = 0;
  for (int m = 0; m < 9; m++)
    n_arm += (c->arm_mask >> m) & 1u;
  s->n_markers = n_arm + (c->crossing ? 2 : 0);
  s->n_arm = n_arm;
  for (int m = 0, j = 0; m < 9; m++)
    if ((c->arm_mask >> m) & 1u)
      s->cluster[j++] = m / 3;
  for (size_t j = n_arm; j < s->n_markers; j++)
    s->cluster[j] = -1;
  s->X = malloc(c->n_frames * s->n_markers * sizeof *s->X);
  s->noise = malloc(TS_NOISE_TABLE * sizeof *s->noise);
  /* Twice the image: the second half is a dimmed marker's coverage. */
  s->buf = malloc(2 * (size_t)s->cam[0].width_px * (size_t)s->cam[0].height_px * sizeof *s->buf);
  s->cov = malloc((size_t)s->cam[0].width_px * (size_t)s->cam[0].height_px * sizeof *s->cov);
  if (!s->X || !s->noise || !s->buf || !s->cov) {
    ts_free(s);
    return NULL;
  }
  for (size_t i = 0; i < TS_NOISE_TABLE; i++)
    s->noise[i] = (float)ad_rng_gauss(&s->rng);
  /* The crossing pair: opposite swings across camera 0's view, 0.1 m apart
   * along its optical axis, so that they overlap there. */
  AdVec3 z0 = ad_v3(s->cam[0].R_cam_ground.m[2][0], s->cam[0].R_cam_ground.m[2][1],
                    s->cam[0].R_cam_ground.m[2][2]);
  AdVec3 x0 = ad_v3(s->cam[0].R_cam_ground.m[0][0], s->cam[0].R_cam_ground.m[0][1],
                    s->cam[0].R_cam_ground.m[0][2]);
  for (size_t f = 0; f < c->n_frames; f++) {
    size_t j = 0;
    for (int m = 0; m < 9; m++)
      if ((c->arm_mask >> m) & 1u)
        s->X[f * s->n_markers + j++] = s->trial->markers[f * 9 + m];
    if (c->crossing) {
      double t = (double)f / 60.0, sw = 0.3 * cos(2.0 * 3.14159265358979 * 0.4 * t);
      AdVec3 centre = ad_v3(0.55, 0.35, 0.55);
      s->X[f * s->n_markers + j] = ad_v3_add(centre, ad_v3_add(ad_v3_scale(x0, sw),
                                                               ad_v3_scale(z0, 0.05)));
      s->X[f * s->n_markers + j + 1] = ad_v3_add(centre, ad_v3_sub(ad_v3_scale(x0, -sw),
                                                                   ad_v3_scale(z0, 0.05)));
    }
  }
  for (int k = 0; k < 2; k++)
    for (int i = 0; i < c->n_clutter && i < TS_MAX_CLUTTER; i++) {
      double *q = s->clutter[k][i];
      q[0] = ad_rng_uniform(&s->rng) * s->cam[k].width_px;
      q[1] = ad_rng_uniform(&s->rng) * s->cam[k].height_px;
      q[2] = 1.5 + 5.0 * ad_rng_uniform(&s->rng);
      q[3] = 130 + 120 * ad_rng_uniform(&s->rng);
    }
  return s;
}

/* Marker m at frame f + dt (dt in frames, |dt| < 1), linear between frames. */
static AdVec3 ts_marker_at(const TsScene *s, size_t f, size_t m, double dt)
{
  const AdVec3 *X = s->X;
  size_t n = s->n_markers, nf = s->c.n_frames;
  size_t g = dt >= 0 ? (f + 1 < nf ? f + 1 : f) : (f > 0 ? f - 1 : f);
  AdVec3 a = X[f * n + m], b = X[g * n + m];
  return ad_v3_add(a, ad_v3_scale(ad_v3_sub(b, a), fabs(dt) * (g != f)));
}

static double ts_image_radius(const AdVlabCamera *cam, AdVec3 X, double r_m)
{
  double z = ad_vlab_depth(cam, X);
  return z > 0 ? 0.5 * (cam->fx_px + cam->fy_px) * r_m / z : 0.0;
}

/* A soft disc: blends buf towards level by its coverage (cov NULL), or
 * adds coverage × weight to cov. */
static void ts_disc(TsScene *s, float *cov_acc, int w, int h, double u, double v, double r,
                    double edge, double level, double weight)
{
  int i0 = (int)fmax(floor(u - r - edge - 1), 0), i1 = (int)fmin(ceil(u + r + edge + 1), w - 1);
  int j0 = (int)fmax(floor(v - r - edge - 1), 0), j1 = (int)fmin(ceil(v + r + edge + 1), h - 1);
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      double cov = 0;
      for (int b = 0; b < 4; b++)
        for (int a = 0; a < 4; a++) {
          double d = hypot(i + (a + 0.5) / 4 - u, j + (b + 0.5) / 4 - v);
          double x = (r + 0.5 * edge - d) / edge;
          cov += x <= 0 ? 0 : x >= 1 ? 1 : x;
        }
      cov *= weight / 16;
      size_t q = (size_t)j * (size_t)w + (size_t)i;
      if (cov_acc)
        cov_acc[q] += (float)cov;
      else
        s->buf[q] += (float)(cov * (level - (double)s->buf[q]));
    }
}

/* Distance from (u, v) to the segment a–b, px. */
static double ts_seg_dist(double u, double v, const double a[2], const double b[2])
{
  double dx = b[0] - a[0], dy = b[1] - a[1], L2 = dx * dx + dy * dy;
  double t = L2 > 0 ? ((u - a[0]) * dx + (v - a[1]) * dy) / L2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot(u - a[0] - t * dx, v - a[1] - t * dy);
}

/* The occluder's box at frame f (camera k): u0, v0, u1, v1; 0 when none. */
static int ts_occluder(const TsScene *s, int k, long f, double box[4])
{
  const TsConfig *c = &s->c;
  if ((k != 0 && !c->occ_both) || c->occluded < 0 || f < c->occ_from ||
      f >= c->occ_from + c->occ_frames)
    return 0; /* camera 0 only, like an arm passing in front of it */
  AdVec3 X = s->X[(size_t)f * s->n_markers + (size_t)c->occluded];
  double u, v;
  if (ad_vlab_project(&s->cam[k], X, &u, &v) != 0)
    return 0;
  double r = ts_image_radius(&s->cam[k], X, c->marker_radius_m) + c->edge_px;
  if (c->occ_segment) { /* the segment's markers' bounding box, 2 px beyond their discs */
    box[0] = box[1] = INFINITY, box[2] = box[3] = -INFINITY;
    for (size_t m = 0; m < s->n_markers; m++) {
      if (s->cluster[m] < 0 || s->cluster[m] != s->cluster[c->occluded])
        continue;
      AdVec3 Y = s->X[(size_t)f * s->n_markers + m];
      double um, vm;
      if (ad_vlab_project(&s->cam[k], Y, &um, &vm) != 0)
        return 0;
      double rm = ts_image_radius(&s->cam[k], Y, c->marker_radius_m) + c->edge_px + 2.0;
      box[0] = fmin(box[0], um - rm), box[1] = fmin(box[1], vm - rm);
      box[2] = fmax(box[2], um + rm), box[3] = fmax(box[3], vm + rm);
    }
    return 1;
  }
  double W = 3 * r + 4, H = 3 * r + 2;
  double prog = -1.0 + 2.0 * (double)(f - c->occ_from) / (double)(c->occ_frames - 1);
  double uo = u + prog * (0.5 * W + r + 1);
  box[0] = uo - 0.5 * W, box[1] = v - 0.5 * H, box[2] = uo + 0.5 * W, box[3] = v + 0.5 * H;
  return 1;
}

/* Renders frame f of camera k into img (the camera's size; NULL: the
 * truth only) and, when truth is not NULL, writes n_markers × 2 true
 * centres (px) and status. */
static void ts_render(TsScene *s, int k, long f, AdImage8 *img, double *truth, int *status)
{
  const AdVlabCamera *cam = &s->cam[k];
  const TsConfig *c = &s->c;
  int w = cam->width_px, h = cam->height_px;
  size_t n = s->n_markers;
  if (!img)
    goto truth_only;
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++)
      s->buf[(size_t)j * (size_t)w + (size_t)i] = (float)(30.0 + 30.0 * j / h + 10.0 * i / w);
  for (int i = 0; i < c->n_clutter && i < TS_MAX_CLUTTER; i++)
    ts_disc(s, NULL, w, h, s->clutter[k][i][0], s->clutter[k][i][1], s->clutter[k][i][2],
            c->edge_px, s->clutter[k][i][3], 1.0);
  /* Limb segments: shoulder → centroids of the arm, forearm and hand markers. */
  double joint[4][2];
  int joint_ok = ad_vlab_project(cam, s->trial->subject.model.shoulder_centre, &joint[0][0],
                                 &joint[0][1]) == 0;
  for (int seg = 0; seg < 3; seg++) {
    AdVec3 g = ad_v3(0, 0, 0);
    for (int q = 0; q < 3; q++)
      g = ad_v3_add(g, ad_v3_scale(s->trial->markers[(size_t)f * 9 + (size_t)(3 * seg + q)], 1.0 / 3));
    joint_ok &= ad_vlab_project(cam, g, &joint[seg + 1][0], &joint[seg + 1][1]) == 0;
  }
  if (joint_ok) {
    double width = 0.045 * 0.5 * (cam->fx_px + cam->fy_px) / 4.0;
    double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
    for (int q = 0; q < 4; q++) {
      bx0 = fmin(bx0, joint[q][0]), bx1 = fmax(bx1, joint[q][0]);
      by0 = fmin(by0, joint[q][1]), by1 = fmax(by1, joint[q][1]);
    }
    int j0 = (int)fmax(by0 - width - 2, 0), j1 = (int)fmin(by1 + width + 2, h);
    int i0 = (int)fmax(bx0 - width - 2, 0), i1 = (int)fmin(bx1 + width + 2, w);
    for (int j = j0; j < j1; j++)
      for (int i = i0; i < i1; i++) {
        double d = INFINITY;
        for (int seg = 0; seg < 3; seg++)
          d = fmin(d, ts_seg_dist(i + 0.5, j + 0.5, joint[seg], joint[seg + 1]));
        if (d < width + 1) {
          double cov = d < width ? 1.0 : width + 1 - d;
          float *p = &s->buf[(size_t)j * (size_t)w + (size_t)i];
          *p += (float)(cov * (115.0 - (double)*p));
        }
      }
  }
  /* Markers with motion blur: 5 sub-exposures over half a frame. */
  memset(s->cov, 0, (size_t)w * (size_t)h * sizeof *s->cov);
  for (size_t m = 0; m < n; m++) {
    if (ad_vlab_project(cam, s->X[(size_t)f * n + m], &(double){0}, &(double){0}) != 0)
      continue;
    double r = ts_image_radius(cam, s->X[(size_t)f * n + m], c->marker_radius_m);
    int dim = (int)m == c->dim_marker && f >= c->dim_from && f < c->dim_from + c->dim_frames &&
              (k == c->dim_camera || c->dim_other_level < 1.0);
    double level = k == c->dim_camera ? c->dim_level : c->dim_other_level;
    /* A dimmed marker: its own coverage, capped at dim_level. */
    float *acc = dim ? s->buf + (size_t)w * (size_t)h : s->cov;
    if (dim)
      memset(acc, 0, (size_t)w * (size_t)h * sizeof *acc);
    for (int e = 0; e < 5; e++) {
      double u, v;
      AdVec3 Y = ts_marker_at(s, (size_t)f, m, 0.125 * (e - 2));
      if (ad_vlab_project(cam, Y, &u, &v) == 0)
        ts_disc(s, acc, w, h, u, v, r, c->edge_px, 250.0, 0.2);
    }
    for (size_t p = 0; dim && p < (size_t)w * (size_t)h; p++)
      if (acc[p] > 0)
        s->cov[p] = fmaxf(s->cov[p], (acc[p] > 1 ? 1.0f : acc[p]) * (float)level);
  }
  for (size_t p = 0; p < (size_t)w * (size_t)h; p++)
    if (s->cov[p] > 0)
      s->buf[p] += (s->cov[p] > 1 ? 1.0f : s->cov[p]) * (250.0f - s->buf[p]);
  double obox[4] = {0, 0, 0, 0};
  if (ts_occluder(s, k, f, obox))
    for (int j = (int)fmax(obox[1], 0); j < (int)fmin(obox[3], h); j++)
      for (int i = (int)fmax(obox[0], 0); i < (int)fmin(obox[2], w); i++)
        s->buf[(size_t)j * (size_t)w + (size_t)i] = 75.0f;
  size_t off = ad_rng_next(&s->rng) % TS_NOISE_TABLE;
  for (size_t p = 0; p < (size_t)w * (size_t)h; p++) {
    double x = (double)s->buf[p] + c->noise_sigma * (double)s->noise[(off + p) % TS_NOISE_TABLE];
    img->pixels[p] = (unsigned char)(x < 0 ? 0 : x > 255 ? 255 : lround(x));
  }
truth_only:
  if (!truth)
    return;
  double uv[TS_MAX_MARKERS][3];
  for (size_t m = 0; m < n; m++) {
    AdVec3 X = s->X[(size_t)f * n + m];
    uv[m][0] = uv[m][1] = NAN;
    uv[m][2] = ts_image_radius(cam, X, c->marker_radius_m);
    ad_vlab_project(cam, X, &uv[m][0], &uv[m][1]);
  }
  double box[4] = {0, 0, 0, 0};
  int occ = ts_occluder(s, k, f, box);
  for (size_t m = 0; m < n; m++) {
    truth[2 * m] = uv[m][0], truth[2 * m + 1] = uv[m][1];
    double u = uv[m][0], v = uv[m][1], r = uv[m][2] + c->edge_px + 1.0;
    int st = TS_VISIBLE;
    if (!isfinite(u) || u - r < 0 || v - r < 0 || u + r > w || v + r > h)
      st = TS_HIDDEN;
    if (st == TS_VISIBLE && occ && u + r > box[0] && u - r < box[2] && v + r > box[1] &&
        v - r < box[3])
      st = u - r >= box[0] && u + r <= box[2] && v - r >= box[1] && v + r <= box[3] ? TS_HIDDEN
                                                                                   : TS_NEAR;
    for (size_t o = 0; o < n && st == TS_VISIBLE; o++)
      if (o != m && hypot(uv[o][0] - u, uv[o][1] - v) < r + uv[o][2] + c->edge_px + 3.0)
        st = TS_NEAR;
    for (int i = 0; i < c->n_clutter && i < TS_MAX_CLUTTER && st == TS_VISIBLE; i++)
      if (hypot(s->clutter[k][i][0] - u, s->clutter[k][i][1] - v) <
          r + s->clutter[k][i][2] + c->edge_px + 3.0)
        st = TS_NEAR;
    status[m] = st;
  }
}

#endif
