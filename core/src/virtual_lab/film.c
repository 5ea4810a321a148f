/* film.c — the virtual lab's recordings (vlab_film.h): the timeline of a
 * take (lead-in with the clap, the trial, a tail; camera 2 started late),
 * the two cameras' scenes rendered frame by frame into a sink, the truth of
 * every ball, and the truth CSV. The encoder that usually is the sink lives
 * in vlab_video.c (media). */
#include "armdyn/vlab_film.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdVlabFilmOptions ad_vlab_film_default_options(void)
{
  AdVlabFilmOptions o;
  memset(&o, 0, sizeof o);
  o.lead_frames = 30;
  o.clap_frame = 15;
  o.delay_frames = 7;
  o.tail_frames = 10;
  o.cube_frames = 30;
  o.noise_sigma = 2.0;
  o.shutter = 0.3;
  o.seed = 1;
  return o;
}

static long take_frames(AdVlabTake take, const AdVlabTrial *trial, const AdVlabFilmOptions *opt)
{
  if (take == AD_VLAB_TAKE_CUBE)
    return opt->cube_frames;
  if (!trial)
    return 0;
  return (long)(take == AD_VLAB_TAKE_STATIC ? trial->n_static : trial->n_frames);
}

long ad_vlab_film_frames(AdVlabTake take, const AdVlabTrial *trial, const AdVlabFilmOptions *opt)
{
  return opt->lead_frames + take_frames(take, trial, opt) + opt->tail_frames;
}

int ad_vlab_film_markers(AdVlabTake take)
{
  return take == AD_VLAB_TAKE_CUBE ? AD_VLAB_CUBE_POINTS
         : take == AD_VLAB_TAKE_STATIC ? AD_MK_N_ROLES : 9;
}

/* The balls of trial frame f (clamped to the trial). */
static const AdVec3 *balls_at(AdVlabTake take, const AdVlabTrial *t, long f)
{
  if (take == AD_VLAB_TAKE_STATIC) {
    f = f < 0 ? 0 : f >= (long)t->n_static ? (long)t->n_static - 1 : f;
    return t->static_markers + (size_t)f * AD_MK_N_ROLES;
  }
  f = f < 0 ? 0 : f >= (long)t->n_frames ? (long)t->n_frames - 1 : f;
  return t->markers + (size_t)f * 9;
}

static const double *angles_at(AdVlabTake take, const AdVlabTrial *t, long f)
{
  if (take == AD_VLAB_TAKE_STATIC)
    return t->subject.static_angle;
  f = f < 0 ? 0 : f >= (long)t->n_frames ? (long)t->n_frames - 1 : f;
  return t->angle + (size_t)f * AD_N_JOINT_ANGLES;
}

AdStatus ad_vlab_film(AdVlabTake take, const AdVlabTrial *trial, const AdVlabCamera cams[2],
                      const AdVlabFilmOptions *opt, AdVlabFilmSink sink, void *user,
                      AdVlabBallTruth *truth, AdError *err)
{
  if ((take != AD_VLAB_TAKE_CUBE && !trial) || opt->delay_frames < 0 ||
      opt->lead_frames < opt->delay_frames || opt->clap_frame < opt->delay_frames ||
      opt->clap_frame >= opt->lead_frames || opt->tail_frames < 0 || opt->cube_frames < 1 ||
      cams[0].width_px != cams[1].width_px || cams[0].height_px != cams[1].height_px)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "virtual filming: a trial is needed, and 0 <= delay (%d) <= clap (%d) < "
                        "lead (%d) frames, the cameras of one size",
                        opt->delay_frames, opt->clap_frame, opt->lead_frames);
  long n_video = ad_vlab_film_frames(take, trial, opt), n = take_frames(take, trial, opt);
  int nm = ad_vlab_film_markers(take);
  AdVlabSceneOptions so = ad_vlab_scene_default_options();
  so.content = take == AD_VLAB_TAKE_CUBE ? AD_VLAB_SCENE_CUBE : AD_VLAB_SCENE_SUBJECT;
  if (trial)
    so.subject = trial->subject;
  so.seed = opt->seed;
  so.noise_sigma = opt->noise_sigma;
  so.shutter = opt->shutter;
  AdVlabScene *sc[2] = {NULL, NULL};
  /* The frame has a little slack after its last pixel: libswscale's SIMD
   * reads up to 16 bytes past the end of the picture it converts. */
  AdImageRGB frame = {cams[0].width_px, cams[0].height_px, NULL}, *img = &frame;
  frame.pixels = calloc(3 * (size_t)frame.width * (size_t)frame.height + 64, 1);
  AdStatus st = frame.pixels ? AD_OK : ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  for (int c = 0; c < 2 && st == AD_OK; c++)
    st = ad_vlab_scene_new(&sc[c], &cams[c], &so, err);
  double radius[AD_MK_N_ROLES];
  for (int m = 0; m < nm && take != AD_VLAB_TAKE_CUBE; m++)
    radius[m] = ad_vlab_marker_radius(take == AD_VLAB_TAKE_STATIC ? m : AD_MK_DYNAMIC + m);
  /* Distractors stay clear of every marker's image path. */
  for (int c = 0; c < 2 && st == AD_OK; c++) {
    AdVec3 cube[AD_VLAB_CUBE_POINTS];
    int ids[AD_VLAB_CUBE_POINTS];
    ad_vlab_cube_points(cube, ids, 1.0);
    for (long f = 0; f < (take == AD_VLAB_TAKE_CUBE ? 1 : n); f++)
      for (int m = 0; m < nm; m++) {
        double u, v;
        AdVec3 X = take == AD_VLAB_TAKE_CUBE ? cube[m] : balls_at(take, trial, f)[m];
        if (ad_vlab_project(&cams[c], X, &u, &v) == 0)
          ad_vlab_scene_keep_clear(sc[c], u, v, 24.0);
      }
  }
  AdVlabBallTruth one[AD_VLAB_CUBE_POINTS];
  for (long k = 0; k < n_video && st == AD_OK; k++)
    for (int c = 0; c < 2 && st == AD_OK; c++) {
      long s = k + (c == 1 ? opt->delay_frames : 0), f = s - opt->lead_frames;
      AdVlabSceneFrame fr;
      memset(&fr, 0, sizeof fr);
      fr.noise_seed = opt->seed * 1000003u + (uint64_t)s * 2u + (uint64_t)c;
      if (take != AD_VLAB_TAKE_CUBE) {
        fr.angle = angles_at(take, trial, f);
        fr.markers = balls_at(take, trial, f);
        fr.markers_prev = balls_at(take, trial, f - 1);
        fr.markers_next = balls_at(take, trial, f + 1);
        fr.radius_m = radius;
        fr.n_markers = (size_t)nm;
      }
      st = ad_vlab_scene_render(sc[c], img, &fr, one, err);
      if (st == AD_OK && take == AD_VLAB_TAKE_CUBE)
        ad_vlab_scene_cube_truth(sc[c], one);
      if (st == AD_OK && truth)
        memcpy(truth + ((size_t)c * (size_t)n_video + (size_t)k) * (size_t)nm, one,
               sizeof(AdVlabBallTruth) * (size_t)nm);
      if (st == AD_OK)
        st = sink(user, c, k, img, err);
    }
  (void)n;
  ad_vlab_scene_free(sc[0]);
  ad_vlab_scene_free(sc[1]);
  free(frame.pixels);
  return st;
}

AdStatus ad_vlab_truth_write_csv(const char *path, const AdVlabBallTruth *truth, long frames,
                                 int markers, const char *const *names, AdError *err)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot create the file", path);
  fprintf(f, "frame,marker,u,v,visible\n");
  for (long k = 0; k < frames; k++)
    for (int m = 0; m < markers; m++) {
      const AdVlabBallTruth *t = &truth[(size_t)k * (size_t)markers + (size_t)m];
      if (isfinite(t->u_px) && isfinite(t->v_px))
        fprintf(f, "%ld,%s,%.4f,%.4f,%d\n", k, names[m], t->u_px, t->v_px,
                t->seen >= AD_VLAB_VISIBLE_FRACTION);
      else
        fprintf(f, "%ld,%s,,,0\n", k, names[m]);
    }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot write the file", path);
  return AD_OK;
}
