/* still_write.c — one frame as a still image (media.h): PNG through
 * libav's PNG encoder, or the plain PPM/PGM writers of core/src/io; the
 * format follows the extension. Used by `armdyn-cli video frame`. */
#include "media_private.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *extension(const char *path)
{
  const char *dot = path ? strrchr(path, '.') : NULL;
  return dot ? dot + 1 : "";
}

static AdStatus write_png(const char *path, const unsigned char *pixels, int width, int height,
                          enum AVPixelFormat fmt, int bytes_per_px, AdError *err)
{
  ad_media_quiet();
  const AVCodec *codec = avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (!codec)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: this FFmpeg has no PNG encoder", path);
  AVCodecContext *c = avcodec_alloc_context3(codec);
  AVFrame *f = av_frame_alloc();
  AVPacket *pkt = av_packet_alloc();
  AdStatus s = AD_OK;
  char buf[128];
  int rc = 0;
  if (!c || !f || !pkt) {
    s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
    goto out;
  }
  c->width = width;
  c->height = height;
  c->pix_fmt = fmt;
  c->time_base = (AVRational){1, 25};
  f->format = fmt;
  f->width = width;
  f->height = height;
  if ((rc = avcodec_open2(c, codec, NULL)) < 0 || (rc = av_frame_get_buffer(f, 0)) < 0) {
    s = ad_error_set(err, AD_ERR_PARSE, "%s: cannot set up the PNG encoder: %s", path,
                     ad_media_strerror(rc, buf, sizeof buf));
    goto out;
  }
  for (int y = 0; y < height; y++)
    memcpy(f->data[0] + (size_t)y * (size_t)f->linesize[0],
           pixels + (size_t)y * (size_t)width * (size_t)bytes_per_px,
           (size_t)width * (size_t)bytes_per_px);
  if ((rc = avcodec_send_frame(c, f)) < 0 || (rc = avcodec_receive_packet(c, pkt)) < 0) {
    s = ad_error_set(err, AD_ERR_PARSE, "%s: PNG encoding failed: %s", path,
                     ad_media_strerror(rc, buf, sizeof buf));
    goto out;
  }
  FILE *fp = fopen(path, "wb");
  if (!fp) {
    s = ad_error_set(err, AD_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    goto out;
  }
  size_t n = fwrite(pkt->data, 1, (size_t)pkt->size, fp);
  int bad = ferror(fp) || n != (size_t)pkt->size;
  if (fclose(fp) != 0 || bad)
    s = ad_error_set(err, AD_ERR_IO, "%s: write error (disk full?)", path);
out:
  av_packet_free(&pkt);
  av_frame_free(&f);
  avcodec_free_context(&c);
  return s;
}

AdStatus ad_still_write_rgb(const char *path, const AdImageRGB *img, AdError *err)
{
  ad_error_clear(err);
  const char *ext = extension(path);
  if (strcasecmp(ext, "png") == 0)
    return write_png(path, img->pixels, img->width, img->height, AV_PIX_FMT_RGB24, 3, err);
  if (strcasecmp(ext, "ppm") == 0)
    return ad_ppm_write(path, img, err);
  if (strcasecmp(ext, "pgm") == 0) {
    AdImage8 *g = ad_image8_new(img->width, img->height, 0);
    if (!g)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
    AdStatus s = ad_image_rgb_to_grey(g, img, err);
    if (s == AD_OK)
      s = ad_pgm_write(path, g, err);
    ad_image8_free(g);
    return s;
  }
  return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: unknown image extension (.png, .ppm or .pgm)",
                      path ? path : "(null)");
}

AdStatus ad_still_write_grey(const char *path, const AdImage8 *img, AdError *err)
{
  ad_error_clear(err);
  const char *ext = extension(path);
  if (strcasecmp(ext, "png") == 0)
    return write_png(path, img->pixels, img->width, img->height, AV_PIX_FMT_GRAY8, 1, err);
  if (strcasecmp(ext, "pgm") == 0)
    return ad_pgm_write(path, img, err);
  if (strcasecmp(ext, "ppm") == 0) {
    AdImageRGB *c = ad_image_rgb_new(img->width, img->height, 0);
    if (!c)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
    size_t n = (size_t)img->width * (size_t)img->height;
    for (size_t i = 0; i < n; i++)
      c->pixels[3 * i] = c->pixels[3 * i + 1] = c->pixels[3 * i + 2] = img->pixels[i];
    AdStatus s = ad_ppm_write(path, c, err);
    ad_image_rgb_free(c);
    return s;
  }
  return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: unknown image extension (.png, .ppm or .pgm)",
                      path ? path : "(null)");
}
