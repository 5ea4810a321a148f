/* bench_vlab_video.c — how long the virtual lab's videos take to make
 * (issue 11, the demo's ≤ 5 s): rendering a frame of the workshop with the
 * seated subject and its markers (the background once per camera, then
 * every frame), at 640 × 480 and 1920 × 1080, and filming + encoding a 4 s
 * dynamic take with both cameras per codec. Process CPU time and wall time
 * (the machine may be shared). Prints figures; not a test. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "armdyn/vlab_video.h"

static double now(clockid_t id)
{
  struct timespec t;
  clock_gettime(id, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void bench_render(AdVlabResolution res, const AdVlabTrial *t)
{
  AdVlabCamera cam;
  ad_vlab_camera_default(&cam, 0, res, 1);
  AdVlabSceneOptions o = ad_vlab_scene_default_options();
  o.content = AD_VLAB_SCENE_SUBJECT;
  o.subject = t->subject;
  AdVlabScene *sc = NULL;
  AdError err;
  if (ad_vlab_scene_new(&sc, &cam, &o, &err) != AD_OK) {
    printf("%s\n", err.message);
    return;
  }
  AdImageRGB *img = ad_image_rgb_new(cam.width_px, cam.height_px, 0);
  double rad[9];
  for (int k = 0; k < 9; k++)
    rad[k] = ad_vlab_marker_radius(AD_MK_DYNAMIC + k);
  double c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  AdVlabSceneFrame fr = {t->angle, t->markers, rad, 9, t->markers, t->markers + 9, 1};
  ad_vlab_scene_render(sc, img, &fr, NULL, &err);
  double c1 = now(CLOCK_PROCESS_CPUTIME_ID);
  size_t n = t->n_frames - 2;
  for (size_t f = 1; f <= n; f++) {
    AdVlabSceneFrame g = {t->angle + 7 * f, t->markers + 9 * f, rad, 9, t->markers + 9 * (f - 1),
                          t->markers + 9 * (f + 1), f};
    ad_vlab_scene_render(sc, img, &g, NULL, &err);
  }
  double c2 = now(CLOCK_PROCESS_CPUTIME_ID);
  printf("render %4dx%-4d: first frame (rays, workshop, still body) %6.1f ms, then %5.2f ms "
         "per frame (%zu frames)\n",
         cam.width_px, cam.height_px, 1e3 * (c1 - c0), 1e3 * (c2 - c1) / n, n);
  ad_image_rgb_free(img);
  ad_vlab_scene_free(sc);
}

static void bench_take(const AdVlabTrial *t, AdVideoCodec codec, const char *ext, int audio)
{
  if (!ad_video_codec_available(codec))
    return;
  AdVlabCamera cams[2];
  for (int c = 0; c < 2; c++)
    ad_vlab_camera_default(&cams[c], c, AD_VLAB_VGA, 0);
  AdVlabFilmOptions fo = ad_vlab_film_default_options();
  AdVlabVideoOptions vo = ad_vlab_video_default_options();
  vo.codec = codec;
  vo.audio_rate_hz = audio ? 48000 : 0;
  char p0[64], p1[64];
  snprintf(p0, sizeof p0, "/tmp/armdyn-bench-vlab-1.%s", ext);
  snprintf(p1, sizeof p1, "/tmp/armdyn-bench-vlab-2.%s", ext);
  const char *const paths[2] = {p0, p1};
  AdError err;
  double c0 = now(CLOCK_PROCESS_CPUTIME_ID), w0 = now(CLOCK_MONOTONIC);
  AdStatus st = ad_vlab_video_write(paths, AD_VLAB_TAKE_DYNAMIC, t, cams, &fo, &vo, NULL, &err);
  double c1 = now(CLOCK_PROCESS_CPUTIME_ID), w1 = now(CLOCK_MONOTONIC);
  long frames = 2 * ad_vlab_film_frames(AD_VLAB_TAKE_DYNAMIC, t, &fo);
  if (st != AD_OK)
    printf("%s\n", err.message);
  else
    printf("film + encode, dynamic take, 2 x %ld VGA frames, %-13s %s: %5.2f s CPU (%.2f ms "
           "per frame), %5.2f s wall\n",
           frames / 2, ad_vlab_video_codec_name(codec), audio ? "+ sound" : "silent ",
           c1 - c0, 1e3 * (c1 - c0) / frames, w1 - w0);
  remove(p0);
  remove(p1);
}

int main(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion m;
  AdVlabTrial *t = NULL;
  AdError err;
  if (ad_motion_lift(&m, s.model.alpha, 4.0, &err) != AD_OK ||
      ad_vlab_trial_new(&t, &s, &m, 60.0, 240, 30, &err) != AD_OK) {
    printf("%s\n", err.message);
    return 1;
  }
  bench_render(AD_VLAB_VGA, t);
  bench_render(AD_VLAB_HD, t);
  bench_take(t, AD_VIDEO_CODEC_H264, "mp4", 1);
  bench_take(t, AD_VIDEO_CODEC_H264, "mp4", 0);
  bench_take(t, AD_VIDEO_CODEC_MPEG4, "mkv", 1);
  bench_take(t, AD_VIDEO_CODEC_MJPEG, "avi", 1);
  ad_vlab_trial_free(t);
  return 0;
}
