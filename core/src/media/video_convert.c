/* video_convert.c — decoded pictures (any libav pixel format) to the
 * caller's RGB24 (AdImageRGB) or 8-bit grey (AdImage8) frame through
 * libswscale, with the colour matrix and range the picture declares
 * (BT.601 when it declares none). Same size, no scaling. */
#include "media_private.h"

#include <libavutil/pixdesc.h>

static int sws_space(enum AVColorSpace cs)
{
  switch (cs) {
  case AVCOL_SPC_BT709: return SWS_CS_ITU709;
  case AVCOL_SPC_FCC: return SWS_CS_FCC;
  case AVCOL_SPC_SMPTE240M: return SWS_CS_SMPTE240M;
  case AVCOL_SPC_BT2020_NCL:
  case AVCOL_SPC_BT2020_CL: return SWS_CS_BT2020;
  default: return SWS_CS_ITU601;
  }
}

static AdStatus convert(AdVideo *v, struct SwsContext **ctx, const AVFrame *f,
                        enum AVPixelFormat dst_fmt, unsigned char *dst, int dst_w, int dst_h,
                        int bytes_per_px, AdError *err)
{
  if (dst_w != f->width || dst_h != f->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%s: the frame is %d × %d px, the image given %d × %d", v->path,
                        f->width, f->height, dst_w, dst_h);
  *ctx = sws_getCachedContext(*ctx, f->width, f->height, (enum AVPixelFormat)f->format,
                              dst_w, dst_h, dst_fmt, SWS_BILINEAR, NULL, NULL, NULL);
  if (!*ctx)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot convert pixel format %s", v->path,
                        av_get_pix_fmt_name((enum AVPixelFormat)f->format));
  const AVPixFmtDescriptor *d = av_pix_fmt_desc_get((enum AVPixelFormat)f->format);
  if (d && !(d->flags & AV_PIX_FMT_FLAG_RGB)) {
    int full = f->color_range == AVCOL_RANGE_JPEG || f->format == AV_PIX_FMT_YUVJ420P ||
               f->format == AV_PIX_FMT_YUVJ422P || f->format == AV_PIX_FMT_YUVJ444P;
    sws_setColorspaceDetails(*ctx, sws_getCoefficients(sws_space(f->colorspace)), full,
                             sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
  }
  uint8_t *planes[4] = {dst, NULL, NULL, NULL};
  int strides[4] = {dst_w * bytes_per_px, 0, 0, 0};
  int h = sws_scale(*ctx, (const uint8_t *const *)f->data, f->linesize, 0, f->height, planes,
                    strides);
  if (h != dst_h)
    return ad_error_set(err, AD_ERR_PARSE, "%s: pixel conversion failed", v->path);
  return AD_OK;
}

AdStatus ad_media_convert_rgb(AdVideo *v, const AVFrame *f, AdImageRGB *out, AdError *err)
{
  if (!out || !out->pixels)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no image to decode into", v->path);
  return convert(v, &v->sws, f, AV_PIX_FMT_RGB24, out->pixels, out->width, out->height, 3,
                 err);
}

AdStatus ad_media_convert_grey(AdVideo *v, const AVFrame *f, AdImage8 *out, AdError *err)
{
  if (!out || !out->pixels)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no image to decode into", v->path);
  return convert(v, &v->sws_grey, f, AV_PIX_FMT_GRAY8, out->pixels, out->width, out->height,
                 1, err);
}
