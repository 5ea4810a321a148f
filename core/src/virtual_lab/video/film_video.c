/* film_video.c — the virtual lab's takes encoded as video files
 * (vlab_video.h): ad_vlab_film's frames go to two media.h writers, one per
 * camera, each with its sound track (room noise and the clap) added frame
 * by frame so the muxer interleaves them. */
#include "armdyn/vlab_video.h"

#include <stdlib.h>

AdVlabVideoOptions ad_vlab_video_default_options(void)
{
  AdVlabVideoOptions o = {AD_VIDEO_CODEC_AUTO, 0, 30, 2, 48000};
  return o;
}

int ad_vlab_video_codec(void)
{
  static const AdVideoCodec order[3] = {AD_VIDEO_CODEC_H264, AD_VIDEO_CODEC_MPEG4,
                                        AD_VIDEO_CODEC_MJPEG};
  for (int k = 0; k < 3; k++)
    if (ad_video_codec_available(order[k]))
      return (int)order[k];
  return -1;
}

const char *ad_vlab_video_codec_name(AdVideoCodec codec)
{
  switch (codec) {
  case AD_VIDEO_CODEC_H264: return "H.264";
  case AD_VIDEO_CODEC_MPEG4: return "MPEG-4 part 2";
  case AD_VIDEO_CODEC_MJPEG: return "MJPEG";
  default: return "automatic";
  }
}

typedef struct {
  AdVideoWriter *w[2];
  float *audio[2];        /* each camera's whole track */
  long n_audio;
  double samples_per_frame;
} Sink;

static AdStatus to_writer(void *user, int camera, long frame, const AdImageRGB *img, AdError *err)
{
  Sink *s = user;
  AdStatus st = ad_video_writer_add_rgb(s->w[camera], img, err);
  if (st != AD_OK || !s->audio[camera])
    return st;
  long a = (long)(frame * s->samples_per_frame + 0.5);
  long b = (long)((frame + 1) * s->samples_per_frame + 0.5);
  if (b > s->n_audio)
    b = s->n_audio;
  return b > a ? ad_video_writer_add_audio(s->w[camera], s->audio[camera] + a, b - a, err) : AD_OK;
}

AdStatus ad_vlab_video_write(const char *const paths[2], AdVlabTake take,
                             const AdVlabTrial *trial, const AdVlabCamera cams[2],
                             const AdVlabFilmOptions *film, const AdVlabVideoOptions *opt,
                             AdVlabBallTruth *truth, AdError *err)
{
  int codec = opt->codec == AD_VIDEO_CODEC_AUTO ? ad_vlab_video_codec() : (int)opt->codec;
  if (codec < 0 || !ad_video_codec_available((AdVideoCodec)codec))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%s: this FFmpeg has no %s encoder (H.264, MPEG-4 part 2 or MJPEG "
                        "needed) to write the virtual lab's videos",
                        paths[0], codec < 0 ? "video" : ad_vlab_video_codec_name((AdVideoCodec)codec));
  double rate = trial ? trial->rate_hz : 60.0;
  AdVideoWriterOptions wo = ad_video_writer_default_options();
  wo.rate_hz = rate;
  wo.codec = (AdVideoCodec)codec;
  wo.gop = opt->gop > 0 ? opt->gop : 30;
  wo.max_b_frames = codec == AD_VIDEO_CODEC_MJPEG ? 0 : opt->max_b_frames;
  wo.quality = opt->quality > 0 ? opt->quality : codec == AD_VIDEO_CODEC_H264 ? 16 : 3;
  wo.audio_rate_hz = opt->audio_rate_hz;
  Sink s = {{NULL, NULL}, {NULL, NULL}, 0, 0.0};
  long frames = ad_vlab_film_frames(take, trial, film);
  AdStatus st = AD_OK;
  if (opt->audio_rate_hz > 0) {
    s.samples_per_frame = opt->audio_rate_hz / rate;
    s.n_audio = (long)(frames * s.samples_per_frame + 0.5);
    for (int c = 0; c < 2 && st == AD_OK; c++) {
      s.audio[c] = malloc(sizeof(float) * (size_t)s.n_audio);
      if (!s.audio[c]) {
        st = ad_error_set(err, AD_ERR_NOMEM, "out of memory for the sound tracks");
        break;
      }
      /* The clap at the start of scene frame clap_frame; camera 2's file
       * starts delay_frames into the scene. */
      double clap_s = (film->clap_frame - (c == 1 ? film->delay_frames : 0)) / rate;
      ad_vlab_clap_audio(s.audio[c], (size_t)s.n_audio, opt->audio_rate_hz, clap_s,
                         film->seed * 31u + (uint64_t)c);
    }
  }
  for (int c = 0; c < 2 && st == AD_OK; c++)
    st = ad_video_writer_open(paths[c], cams[c].width_px, cams[c].height_px, &wo, &s.w[c], err);
  if (st == AD_OK)
    st = ad_vlab_film(take, trial, cams, film, to_writer, &s, truth, err);
  for (int c = 0; c < 2; c++) {
    if (st == AD_OK)
      st = ad_video_writer_close(s.w[c], err);
    ad_video_writer_free(s.w[c]);
    free(s.audio[c]);
  }
  return st;
}
