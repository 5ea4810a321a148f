/* cmd-synth-video.c — the videos of `armdyn-cli synth --video` (issue 11):
 * the virtual trial's three takes filmed by both cameras and encoded
 * (vlab_video.h), each with the truth of its markers:
 *
 *   cube-cam1.mp4, cube-cam2.mp4        the calibration cube (26 balls)
 *   static-cam1.mp4, static-cam2.mp4    the static trial (16 markers)
 *   dynamic-cam1.mp4, dynamic-cam2.mp4  the dynamic trial (9 markers)
 *   cam1.mp4, cam2.mp4                  each camera's whole session: the
 *                                       three takes joined (media.h's
 *                                       ad_video_join), as a camera left
 *                                       recording films them
 *   <take>-camK-truth.csv               frame,marker,u,v,visible per take
 *   videos.csv                          each video's frames, rate, codec, the
 *                                       frame showing trial frame 0, the clap
 *                                       frame and camera 2's delay
 */
#include "cli.h"
#include "cli-synth.h"

#include <stdio.h>
#include <stdlib.h>

#include "armdyn/protocol.h"
#include "armdyn/vlab_video.h"

static const char *const take_name[3] = {"cube", "static", "dynamic"};

int ad_cli_synth_videos(const char *cmd, const char *dir, const AdVlabTrial *trial,
                        const AdVlabCamera cams[2], unsigned long long seed)
{
  AdVlabFilmOptions film = ad_vlab_film_default_options();
  film.seed = seed;
  AdVlabVideoOptions vo = ad_vlab_video_default_options();
  int codec = ad_vlab_video_codec();
  if (codec < 0) {
    ad_cli_error(cmd, "%s", _("this FFmpeg has no H.264, MPEG-4 or MJPEG encoder: no videos"));
    return 1;
  }
  AdProtocol p = ad_protocol_default();
  char cube_names[AD_VLAB_CUBE_POINTS][16];
  const char *names[AD_VLAB_CUBE_POINTS];
  char path[2][4096], tpath[4096];
  snprintf(tpath, sizeof tpath, "%s/videos.csv", dir);
  FILE *idx = fopen(tpath, "w");
  if (!idx) {
    ad_cli_error(cmd, _("%s: cannot write the file"), tpath);
    return 1;
  }
  fprintf(idx, "file,camera,take,frames,rate_hz,width,height,codec,trial_frame0,clap_frame,"
               "delay_frames\n");
  int status = 0;
  long take_frames[3] = {0, 0, 0};
  for (int t = 0; t < 3 && status == 0; t++) {
    AdVlabTake take = (AdVlabTake)t;
    long frames = ad_vlab_film_frames(take, trial, &film);
    take_frames[t] = frames;
    int nm = ad_vlab_film_markers(take);
    for (int m = 0; m < nm; m++) {
      if (take == AD_VLAB_TAKE_CUBE) {
        snprintf(cube_names[m], sizeof cube_names[m], "%d", m + 1);
        names[m] = cube_names[m];
      } else {
        names[m] = p.name[take == AD_VLAB_TAKE_STATIC ? m : AD_MK_DYNAMIC + m];
      }
    }
    AdVlabBallTruth *truth = malloc(sizeof *truth * 2 * (size_t)frames * (size_t)nm);
    if (!truth) {
      ad_cli_error(cmd, "%s", _("out of memory"));
      status = 1;
      break;
    }
    for (int c = 0; c < 2; c++)
      snprintf(path[c], sizeof path[c], "%s/%s-cam%d.mp4", dir, take_name[t], c + 1);
    const char *const paths[2] = {path[0], path[1]};
    AdError err;
    ad_error_clear(&err);
    if (ad_vlab_video_write(paths, take, trial, cams, &film, &vo, truth, &err) != AD_OK) {
      ad_cli_error(cmd, "%s", err.message);
      status = 1;
    }
    for (int c = 0; c < 2 && status == 0; c++) {
      snprintf(tpath, sizeof tpath, "%s/%s-cam%d-truth.csv", dir, take_name[t], c + 1);
      if (ad_vlab_truth_write_csv(tpath, truth + (size_t)c * (size_t)frames * (size_t)nm, frames,
                                  nm, names, &err) != AD_OK) {
        ad_cli_error(cmd, "%s", err.message);
        status = 1;
        break;
      }
      fprintf(idx, "%s-cam%d.mp4,%d,%s,%ld,%g,%d,%d,%s,%d,%d,%d\n", take_name[t], c + 1, c + 1,
              take_name[t], frames, trial->rate_hz, cams[c].width_px, cams[c].height_px,
              ad_vlab_video_codec_name((AdVideoCodec)codec),
              film.lead_frames - (c ? film.delay_frames : 0),
              film.clap_frame - (c ? film.delay_frames : 0), c ? film.delay_frames : 0);
    }
    free(truth);
  }
  /* each camera's session: cube, static, dynamic in one file */
  AdError jerr;
  ad_error_clear(&jerr);
  if (status == 0 && ad_vlab_video_join_sessions(dir, &jerr) != AD_OK) {
    ad_cli_error(cmd, "%s", jerr.message);
    status = 1;
  }
  for (int c = 0; c < 2 && status == 0; c++) {
    int d = c ? film.delay_frames : 0;
    fprintf(idx, "cam%d.mp4,%d,session,%ld,%g,%d,%d,%s,%ld,%d,%d\n", c + 1, c + 1,
            take_frames[0] + take_frames[1] + take_frames[2], trial->rate_hz, cams[c].width_px,
            cams[c].height_px, ad_vlab_video_codec_name((AdVideoCodec)codec),
            take_frames[0] + take_frames[1] + film.lead_frames - d, film.clap_frame - d, d);
  }
  if (fclose(idx) != 0 && status == 0) {
    ad_cli_error(cmd, _("%s: cannot write the file"), "videos.csv");
    status = 1;
  }
  if (status == 0)
    /* TRANSLATORS: the codec name, the delay in frames */
    printf(_("videos (%s): cube, static and dynamic takes of both cameras and each camera's "
             "whole session (cam1.mp4, cam2.mp4), camera 2 started %d frames later\n"),
           ad_vlab_video_codec_name((AdVideoCodec)codec), film.delay_frames);
  return status;
}
